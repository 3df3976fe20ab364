#pragma once
// The message of an expected exception, for tests that check what an error says.
#include <exception>
#include <string>

#include <gtest/gtest.h>

namespace latent::testing {

// Runs `f`, expects it to throw E, and returns the message (empty, with a test failure, when
// nothing or something else was thrown).
template <typename E, typename F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "unexpected exception type: " << e.what();
    return {};
  }
  ADD_FAILURE() << "no exception thrown";
  return {};
}

}  // namespace latent::testing
