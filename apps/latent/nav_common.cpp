#include "nav_common.hpp"

#include <cmath>

#include <fmt/core.h>

#include "cli_common.hpp"
#include "exit_codes.hpp"
#include "latent/core/error.hpp"
#include "model_arg.hpp"

namespace latent::cli {

// "a,b,c" → three finite numbers, or UsageError naming the flag.
Eigen::Vector3d three_numbers(const std::string& flag, const std::string& text,
                              const std::string& expected) {
  const auto parts = split_list(text);
  Eigen::Vector3d v;
  bool ok = parts.size() == 3;
  for (std::size_t i = 0; ok && i < 3; ++i) {
    std::size_t used = 0;
    try {
      v[static_cast<Eigen::Index>(i)] = std::stod(parts[i], &used);
    } catch (const std::exception&) {
      used = 0;
    }
    ok = used != 0 && used == parts[i].size() && std::isfinite(v[static_cast<Eigen::Index>(i)]);
  }
  if (!ok) throw UsageError(flag + " '" + text + "': expected " + expected);
  return v;
}

// One model for the three axes, or one per axis (x, y, z in file order).
std::vector<process::Model> axis_models(const std::string& flag, const std::string& arg,
                                        double rate_hz) {
  if (arg.empty()) return {};
  const auto entries = model_texts(arg);
  if (entries.size() != 1 && entries.size() != 3)
    throw InvalidArgument(fmt::format(
        "{} '{}': {} model(s), expected 1 (for the three axes) or 3 (x, y, z): a model file for "
        "the wrong number of axes",
        flag, arg, entries.size()));
  std::vector<process::Model> m;
  for (int a = 0; a < 3; ++a) {
    process::Model model = parse_model_text(entries[entries.size() == 1 ? 0 : a].text);
    if (!model.has_values())
      throw InvalidArgument(fmt::format("{} '{}': every parameter needs a value", flag, arg));
    model.set_rate_hz(rate_hz);
    m.push_back(std::move(model));
  }
  return m;
}

}  // namespace latent::cli
