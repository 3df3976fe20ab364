#include "nav_common.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "exit_codes.hpp"
#include "latent/core/error.hpp"
#include "latent/nav/attitude.hpp"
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

// "lat,lon,h" → geodetic; UsageError (exit 1) naming the flag when it is not three finite
// numbers with |lat| < 90 and |lon| ≤ 360.
nav::Geodetic parse_origin(const std::string& text) {
  const auto parts = split_list(text);
  const auto bad = [&](const std::string& why) {
    return UsageError("--origin '" + text + "': " + why +
                      "; expected lat,lon,h in degrees, degrees, metres, e.g. "
                      "46.56906655,6.54108161,517.891");
  };
  if (parts.size() != 3) throw bad(fmt::format("{} value(s)", parts.size()));
  double v[3];
  for (int i = 0; i < 3; ++i) {
    std::size_t used = 0;
    try {
      v[i] = std::stod(parts[static_cast<std::size_t>(i)], &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != parts[static_cast<std::size_t>(i)].size() || !std::isfinite(v[i]))
      throw bad("'" + parts[static_cast<std::size_t>(i)] + "' is not a finite number");
  }
  if (!(std::abs(v[0]) < 90.0))
    throw bad(fmt::format("latitude {}° is not inside (−90°, 90°)", v[0]));
  if (!(std::abs(v[1]) <= 360.0))
    throw bad(fmt::format("longitude {}° is not inside [−360°, 360°]", v[1]));
  constexpr double deg = std::numbers::pi / 180.0;
  return {v[0] * deg, v[1] * deg, v[2]};
}

nav::TrajectoryReadOptions trajectory_read_options(const std::string& origin) {
  nav::TrajectoryReadOptions read;
  if (!origin.empty()) read.origin = parse_origin(origin);
  return read;
}

nav::NavState initial_state(const nav::Trajectory& tr) {
  const nav::TrajectoryInterpolant interp(tr);
  nav::NavState start;
  start.time_s = tr.time_s.front();
  start.position = tr.position.front();
  start.v_n = interp.velocity_n(start.time_s);
  start.q_nb = nav::q_nb_from_euler(tr.attitude.front());
  return start;
}

void set_initial_sigma(nav::LooselyCoupledOptions& filter, const std::string& text) {
  const Eigen::Vector3d sig =
      three_numbers("--initial-sigma", text, "position,velocity,attitude [m,m/s,deg]");
  if ((sig.array() < 0).any()) throw UsageError("--initial-sigma: expected values ≥ 0");
  filter.position_sigma_m = Eigen::Vector3d::Constant(sig[0]);
  filter.velocity_sigma_m_s = Eigen::Vector3d::Constant(sig[1]);
  filter.attitude_sigma_rad = Eigen::Vector3d::Constant(sig[2] * std::numbers::pi / 180.0);
}

namespace {

namespace fs = std::filesystem;

bool is_directory(const std::string& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

// A model directory's rate: summary.json's rate_hz, when the file is there.
double directory_rate(const std::string& flag, const fs::path& dir, double fallback) {
  const fs::path summary = dir / "summary.json";
  std::error_code ec;
  if (!fs::exists(summary, ec)) return fallback;
  std::ifstream in(summary);
  std::stringstream text;
  text << in.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object() || !j.contains("rate_hz") || !j["rate_hz"].is_number() ||
      !(j["rate_hz"].get<double>() > 0) || !std::isfinite(j["rate_hz"].get<double>()))
    throw InvalidArgument(fmt::format(
        "{} '{}': {} has no rate_hz > 0; expected the summary.json of latent imu -o (or remove "
        "it and give --model-rate)",
        flag, dir.string(), summary.string()));
  return j["rate_hz"].get<double>();
}

}  // namespace

std::vector<std::string> sensor_model_files(const std::string& spec) {
  std::vector<std::string> files;
  if (is_directory(spec)) {
    for (const char* f : {"gyro_models.txt", "accel_models.txt", "summary.json"}) {
      std::error_code ec;
      const fs::path p = fs::path(spec) / f;
      if (fs::exists(p, ec)) files.push_back(p.string());
    }
  } else {
    for (const auto& f : split_list(spec)) files.push_back(f);
  }
  return files;
}

SensorModels sensor_models(const std::string& flag, const std::string& spec,
                           double default_rate_hz) {
  SensorModels m;
  if (is_directory(spec)) {
    const fs::path dir(spec);
    m.name = (dir.filename().empty() ? dir.parent_path() : dir).filename().string();
    m.rate_hz = directory_rate(flag, dir, default_rate_hz);
    const fs::path g = dir / "gyro_models.txt", a = dir / "accel_models.txt";
    std::error_code ec;
    const bool has_g = fs::exists(g, ec), has_a = fs::exists(a, ec);
    if (!has_g && !has_a)
      throw InvalidArgument(fmt::format(
          "{} '{}': the directory holds neither gyro_models.txt nor accel_models.txt; expected a "
          "model directory as latent imu -o DIR writes it",
          flag, spec));
    if (has_g) m.gyro = axis_models(flag + " " + g.string(), "@" + g.string(), m.rate_hz);
    if (has_a) m.accel = axis_models(flag + " " + a.string(), "@" + a.string(), m.rate_hz);
    return m;
  }
  const auto parts = split_list(spec);
  if (parts.size() != 2) {
    std::error_code ec;
    if (parts.size() == 1 && !fs::exists(spec, ec))
      throw IoError(fmt::format("{} '{}': {}", flag, spec, std::strerror(ENOENT)));
    throw UsageError(fmt::format(
        "{} '{}': expected a model directory (latent imu -o DIR) or GYRO_FILE,ACCEL_FILE", flag,
        spec));
  }
  for (const auto& f : parts) require_input_file(f, flag);
  m.name = fs::path(parts[0]).stem().string();
  m.rate_hz = default_rate_hz;
  m.gyro = axis_models(flag + " " + parts[0], "@" + parts[0], m.rate_hz);
  m.accel = axis_models(flag + " " + parts[1], "@" + parts[1], m.rate_hz);
  return m;
}

}  // namespace latent::cli
