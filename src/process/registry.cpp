// Code → factory, one line per process (ARCHITECTURE "one type per process").
#include "latent/process/registry.hpp"

#include <algorithm>
#include <cctype>

#include "latent/core/error.hpp"
#include "process/factories.hpp"

namespace latent::process {
namespace {

struct Entry {
  std::string_view code;
  std::unique_ptr<Process> (*make)();
};

constexpr Entry kRegistry[] = {
    {"WN", detail::make_white_noise},
    {"QN", detail::make_quantisation_noise},
    {"RW", detail::make_random_walk},
    {"DR", detail::make_drift},
    {"AR1", detail::make_ar1},
    {"GM", detail::make_gauss_markov},
    {"MA1", detail::make_ma1},
    {"ARMA11", detail::make_arma11},
    {"RC", detail::make_random_constant},
    {"BI", detail::make_bias_instability},
    {"PL", detail::make_power_law},
    {"FL", detail::make_flicker},
    {"MATERN", detail::make_matern},
};

bool iequal(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::toupper(static_cast<unsigned char>(x)) ==
                  std::toupper(static_cast<unsigned char>(y));
         });
}

}  // namespace

std::unique_ptr<Process> make_process(std::string_view code) {
  for (const auto& e : kRegistry) {
    if (iequal(e.code, code)) return e.make();
  }
  std::string known;
  for (const auto& e : kRegistry) {
    if (!known.empty()) known += ", ";
    known += e.code;
  }
  throw InvalidArgument("unknown process code '" + std::string(code) + "'; expected one of " +
                        known);
}

std::vector<std::string> known_process_codes() {
  std::vector<std::string> out;
  for (const auto& e : kRegistry) out.emplace_back(e.code);
  return out;
}

}  // namespace latent::process
