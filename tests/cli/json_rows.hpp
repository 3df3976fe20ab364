#pragma once
// The element of a JSON array of rows whose "name" is `name` (a test failure if none): the
// coefficients, noise parameters, ... of the CLI's --json outputs.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace latent::testing {

inline const nlohmann::json& named(const nlohmann::json& rows, const std::string& name) {
  for (const auto& e : rows)
    if (e["name"] == name) return e;
  ADD_FAILURE() << "no entry " << name;
  static const nlohmann::json none = nlohmann::json::object();
  return none;
}

}  // namespace latent::testing
