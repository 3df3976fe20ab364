#pragma once
// Factories of the concrete process types (one file each); registry.cpp maps codes to them.
#include <memory>

#include "latent/process/process.hpp"

namespace latent::process::detail {

std::unique_ptr<Process> make_white_noise();
std::unique_ptr<Process> make_quantisation_noise();
std::unique_ptr<Process> make_random_walk();
std::unique_ptr<Process> make_drift();
std::unique_ptr<Process> make_ar1();
std::unique_ptr<Process> make_gauss_markov();
std::unique_ptr<Process> make_ma1();
std::unique_ptr<Process> make_arma11();
std::unique_ptr<Process> make_random_constant();
std::unique_ptr<Process> make_bias_instability();
std::unique_ptr<Process> make_power_law();
std::unique_ptr<Process> make_flicker();
std::unique_ptr<Process> make_matern();

}  // namespace latent::process::detail
