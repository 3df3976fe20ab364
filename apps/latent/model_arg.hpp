#pragma once
// A model given on the command line: text, or @FILE holding the text (as written by --model-out).
#include <string>

#include "latent/process/model.hpp"

namespace latent::cli {

// Returns the model text of `arg`: the argument itself, or the content of FILE for "@FILE"
// (lines starting with '#' are comments; lines are joined with '+'-aware concatenation).
std::string model_text(const std::string& arg);
process::Model parse_model_arg(const std::string& arg);

}  // namespace latent::cli
