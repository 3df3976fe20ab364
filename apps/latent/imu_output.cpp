#include "imu_output.hpp"

#include <cmath>
#include <filesystem>

#include <fmt/core.h>

#include "cli_common.hpp"
#include "latent/core/error.hpp"
#include "latent/io/kalibr.hpp"
#include "latent/report/report.hpp"
#include "select_report.hpp"
#include "slope_json.hpp"
#include "text_table.hpp"

namespace latent::cli {
namespace {

namespace fs = std::filesystem;

nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

template <class V>
std::vector<double> to_vector(const V& v) {
  return std::vector<double>(v.begin(), v.end());
}

nlohmann::json allan_json(const variance::AllanResult& r) {
  return {{"type", "overlapping"},          {"cluster_samples", r.m},
          {"tau_s", to_vector(r.tau_s)},    {"adev", to_vector(r.deviation)},
          {"ci_low", to_vector(r.dev_low)}, {"ci_high", to_vector(r.dev_high)},
          {"edf", to_vector(r.edf)}};
}

nlohmann::json readoff_json(const calibrate::Readoff& r) {
  return {{"symbol", r.symbol}, {"name", r.name},   {"unit", r.unit},  {"tau_s", r.tau_s},
          {"adev", r.adev},     {"slope", r.slope}, {"value", r.value}};
}

nlohmann::json datasheet_json(const calibrate::DatasheetRow& r) {
  nlohmann::json j = {{"column", r.column}, {"quantity", r.quantity}, {"symbol", r.symbol},
                      {"unit", r.unit},     {"gmwm", nullptr},        {"allan", nullptr}};
  if (r.gmwm)
    j["gmwm"] = {{"value", finite_or_null(r.gmwm->value)},
                 {"ci_low", finite_or_null(r.gmwm->low)},
                 {"ci_high", finite_or_null(r.gmwm->high)}};
  if (r.allan) j["allan"] = finite_or_null(*r.allan);
  return j;
}

std::string csv_cell(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? exact(*v) : "";
}

std::string datasheet_csv(const std::vector<calibrate::DatasheetRow>& rows) {
  std::string s = "column,quantity,symbol,unit,gmwm,gmwm_ci_low,gmwm_ci_high,allan_ieee952\n";
  for (const auto& r : rows) {
    std::optional<double> v, lo, hi;
    if (r.gmwm) v = r.gmwm->value, lo = r.gmwm->low, hi = r.gmwm->high;
    s += fmt::format("{},{},{},{},{},{},{},{}\n", r.column, r.quantity, r.symbol, r.unit,
                     csv_cell(v), csv_cell(lo), csv_cell(hi), csv_cell(r.allan));
  }
  return s;
}

// A model file: one commented header, then the model (bare for one axis, named for a sensor).
std::string model_file(const std::string& header,
                       const std::vector<std::pair<std::string, std::string>>& lines) {
  std::string s = "# " + header + "\n";
  for (const auto& [name, text] : lines)
    s += (lines.size() > 1 ? name + ": " : std::string()) + text + "\n";
  return s;
}

std::string cell(const nlohmann::json& v) {
  return v.is_number() ? num(v.get<double>(), 5) : std::string("-");
}

}  // namespace

std::string model_file_name(const std::string& column) {
  std::string s = "model_";
  for (char c : column)
    s += std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' ? c : '_';
  return s + ".txt";
}

Plan output_plan(const ImuArgs& a, const std::vector<calibrate::AxisInput>& axes) {
  Plan p;
  if (a.out_dir.empty()) return p;
  for (const char* f : {"summary.json", "summary.csv", "imu.yaml", "gyro_models.txt",
                        "accel_models.txt", "report.html"})
    p.outputs.emplace_back("-o", (fs::path(a.out_dir) / f).string());
  for (const auto& ax : axes)
    p.outputs.emplace_back("-o", (fs::path(a.out_dir) / model_file_name(ax.series.name)).string());
  return p;
}

ImuResult make_result(const ImuArgs& a, const std::string& path,
                      const std::vector<calibrate::AxisInput>& axes,
                      const calibrate::ImuCalibration& cal, double read_s, double estimate_s) {
  ImuResult r;
  auto& j = r.summary;
  j["command"] = "imu";
  j["file"] = path;
  j["rate_hz"] = axes.front().series.rate_hz;
  j["n"] = axes.front().series.size();
  j["model"] = a.model;
  j["criterion"] = a.criterion;
  j["settings"] = gmwm_settings_json(a.g);
  j["warnings"] = cal.warnings;
  std::vector<std::pair<std::string, std::string>> gyro_lines, accel_lines;
  for (std::size_t i = 0; i < cal.axes.size(); ++i) {
    const auto& c = cal.axes[i];
    const Series& s = axes[i].series;
    nlohmann::json ja;
    ja["column"] = c.column;
    ja["sensor"] = std::string(calibrate::to_string(c.sensor));
    ja["axis"] = std::string(1, c.axis);
    ja["unit"] = c.unit;
    ja["allan"] = allan_json(c.allan);
    for (const auto& ro : c.readoffs) ja["readoffs"].push_back(readoff_json(ro));
    ja["slopes"] = nlohmann::json::array();
    for (const auto& e : c.slopes) ja["slopes"].push_back(slope_json(e));
    ja["selection"] = column_json(s, from_selection(s, c.selection));
    ja["model_bias_instability"] = {{"value", finite_or_null(c.model_bias_instability.value)},
                                    {"ci_low", finite_or_null(c.model_bias_instability.low)},
                                    {"ci_high", finite_or_null(c.model_bias_instability.high)},
                                    {"unit", c.unit}};
    ja["seconds"] = c.seconds;
    j["axes"].push_back(ja);
    const std::string text = c.selection.fit.model.to_string();
    (c.sensor == calibrate::Sensor::gyro ? gyro_lines : accel_lines).emplace_back(c.column, text);
    r.files.emplace_back(
        model_file_name(c.column),
        model_file(fmt::format("{} [{}] at {} Hz: {} selected by latent imu among the sub-models "
                               "of {} (per-sample parameters, GM beta in 1/s)",
                               c.column, c.unit, num(s.rate_hz, 8),
                               c.selection.candidates[c.selection.selected].text, a.model),
                   {{c.column, text}}));
  }
  j["datasheet"] = nlohmann::json::array();
  for (const auto& row : cal.datasheet) j["datasheet"].push_back(datasheet_json(row));
  const double rate = axes.front().series.rate_hz;
  auto sensor_file = [&](const char* name, const char* what, const auto& lines) {
    if (lines.empty()) return;
    r.files.emplace_back(name, model_file(fmt::format("{} axes x, y, z at {} Hz, selected by "
                                                      "latent imu (latent nav --{}-model @FILE)",
                                                      what, num(rate, 8), what),
                                          lines));
  };
  sensor_file("gyro_models.txt", "gyro", gyro_lines);
  sensor_file("accel_models.txt", "accel", accel_lines);
  if (auto k = calibrate::kalibr_export(cal)) {
    k->rostopic = a.rostopic;
    r.files.emplace_back("imu.yaml", io::kalibr_imu_yaml(*k));
    j["kalibr"] = {{"gyroscope_noise_density", k->gyroscope_noise_density},
                   {"gyroscope_random_walk", k->gyroscope_random_walk},
                   {"accelerometer_noise_density", k->accelerometer_noise_density},
                   {"accelerometer_random_walk", k->accelerometer_random_walk},
                   {"update_rate", k->update_rate},
                   {"notes", k->notes}};
  } else {
    j["kalibr"] = nullptr;
    r.notes.push_back(
        "no imu.yaml: Kalibr needs both gyroscope and accelerometer axes in the recording");
  }
  j["timings_s"] = {{"read", read_s}, {"estimate", estimate_s}};
  r.csv = datasheet_csv(cal.datasheet);
  r.files.emplace_back("summary.csv", r.csv);
  r.files.emplace_back("summary.json", j.dump(2) + "\n");
  if (!a.out_dir.empty() || !a.report.empty()) {
    r.report_html = report::render_html(j);
    r.files.emplace_back("report.html", r.report_html);
  }
  return r;
}

void write_files(const std::string& out_dir, const ImuResult& r) {
  write_directory(out_dir, r.files);
}

void print_result(const ImuArgs& a, const ImuResult& r) {
  const auto& j = r.summary;
  if (a.json) {
    fmt::print("{}\n", j.dump(2));
  } else if (a.csv) {
    fmt::print("{}", r.csv);
  } else if (!a.quiet) {
    fmt::print(
        "IMU calibration of {}: {} ax{}s, {} samples at {} Hz; maximal model {}, criterion {}\n",
        j["file"].get<std::string>(), j["axes"].size(), j["axes"].size() == 1 ? "i" : "e",
        j["n"].get<std::size_t>(), num(j["rate_hz"].get<double>(), 8), a.model, a.criterion);
    TextTable sel({"axis", "unit", "selected model", "candidates", "status", "J-test p"});
    for (const auto& ax : j["axes"]) {
      const auto& s = ax["selection"];
      const auto& jt = s["fit"]["j_test"];
      sel.add_row({ax["column"].get<std::string>(), ax["unit"].get<std::string>(),
                   s["selected"].get<std::string>(), std::to_string(s["candidates"].size()),
                   s["fit"]["status"].get<std::string>(),
                   jt["computed"].get<bool>() ? cell(jt["p_value"]) : "-"});
    }
    sel.print();
    fmt::print(
        "\nDatasheet: GMWM of the selected model with {} % intervals; Allan: IEEE 952 "
        "read-offs (N at τ = 1 s on the −½ line, B = flat minimum / 0.664, K at τ = 3 s "
        "on the +½ line)\n",
        num(100.0 * a.g.confidence, 4));
    TextTable t({"axis", "quantity", "symbol", "unit", "GMWM", "low", "high", "Allan"});
    for (const auto& row : j["datasheet"]) {
      const auto& g = row["gmwm"];
      t.add_row({row["column"].get<std::string>(), row["quantity"].get<std::string>(),
                 row["symbol"].get<std::string>(), row["unit"].get<std::string>(),
                 g.is_null() ? "-" : cell(g["value"]), g.is_null() ? "-" : cell(g["ci_low"]),
                 g.is_null() ? "-" : cell(g["ci_high"]), cell(row["allan"])});
    }
    t.print();
    for (const auto& n : r.notes) fmt::print("note: {}\n", n);
  }
  std::fflush(stdout);
  if (std::ferror(stdout)) throw IoError("cannot write standard output");
}

}  // namespace latent::cli
