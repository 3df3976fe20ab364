#pragma once
// Errors of the first tier (ARCHITECTURE.md "Errors, three tiers"): bad input at an API boundary.
// Algorithmic outcomes are a Status in a Result (status.hpp); internal invariants use
// LATENT_ASSERT.
#include <stdexcept>
#include <string>

namespace latent {

// Bad input: the message names the argument, the value and what was expected.
class InvalidArgument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A file could not be opened, read or written; or its content is malformed (then the message names
// the file, line, column and value).
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] void assertion_failed(const char* expr, const char* file, int line, const char* msg);

}  // namespace latent

// Internal invariant; violated only by a bug in latent. Active in every build type.
#define LATENT_ASSERT(expr, msg) \
  ((expr) ? static_cast<void>(0) : ::latent::assertion_failed(#expr, __FILE__, __LINE__, msg))
