#pragma once
// Where the reference data of ../shared/data lives, for tests labelled "reference".
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include <gtest/gtest.h>

namespace latent::testing {

// LATENT_SHARED_DATA overrides the default (../shared/data beside the source tree).
inline std::optional<std::filesystem::path> shared_data_dir() {
  std::filesystem::path p;
  if (const char* env = std::getenv("LATENT_SHARED_DATA"); env != nullptr && *env != '\0') {
    p = env;
  } else {
    p = LATENT_SHARED_DATA_DEFAULT;
  }
  if (std::filesystem::is_directory(p)) return p;
  return std::nullopt;
}

inline std::filesystem::path source_dir() { return LATENT_SOURCE_DIR; }

}  // namespace latent::testing

// Skips the current test when ../shared/data is absent; otherwise declares `shared` (a path).
#define LATENT_REQUIRE_SHARED_DATA(shared)                         \
  const auto shared##_opt = ::latent::testing::shared_data_dir();  \
  if (!shared##_opt) GTEST_SKIP() << "../shared/data not present"; \
  const std::filesystem::path& shared = *shared##_opt
