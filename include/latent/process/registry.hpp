#pragma once
// Maps text codes ("WN", "GM", ...) to process factories. One line per process in registry.cpp.
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "latent/process/process.hpp"

namespace latent::process {

// Creates a process without values; throws InvalidArgument for an unknown code (listing known
// ones).
std::unique_ptr<Process> make_process(std::string_view code);
std::vector<std::string> known_process_codes();

}  // namespace latent::process
