#include "latent/calibrate/imu_calibration.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/core.h>
#include <fmt/ranges.h>

#include "latent/core/distributions.hpp"
#include "latent/core/error.hpp"
#include "latent/core/units.hpp"
#include "latent/process/conversions.hpp"

namespace latent::calibrate {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kBiPlateau = 0.664;  // σ_min / B (IEEE 952), MATHS §3.4

// A datasheet quantity: SI value × factor = value in the datasheet unit.
struct Quantity {
  const char* quantity;
  const char* symbol;
  const char* unit;
  double factor;
};

// The datasheet spelling of each engineering quantity of the GMWM (by its engineering name).
std::optional<Quantity> datasheet_quantity(Sensor s, std::string_view name) {
  using namespace units;
  const bool g = s == Sensor::gyro;
  if (name == "noise_density")
    return g ? Quantity{"angle_random_walk", "N", "deg/√h", rad_to_deg * 60.0}
             : Quantity{"velocity_random_walk", "N", "m/s/√h", 60.0};
  if (name == "bias_instability")
    return g ? Quantity{"bias_instability", "B", "deg/h", rad_to_deg * 3600.0}
             : Quantity{"bias_instability", "B", "µg", 1e6 / g0};
  if (name == "rate_random_walk")
    return g ? Quantity{"rate_random_walk", "K", "deg/h/√h", rad_to_deg * 3600.0 * 60.0}
             : Quantity{"acceleration_random_walk", "K", "m/s²/√h", 60.0};
  if (name == "correlation_time") return Quantity{"correlation_time", "T_c", "s", 1.0};
  if (name == "quantisation")
    return g ? Quantity{"quantisation", "Q", "µrad", 1e6}
             : Quantity{"quantisation", "Q", "mm/s", 1e3};
  if (name == "rate_ramp")
    return g ? Quantity{"rate_ramp", "R", "deg/h²", rad_to_deg * 3600.0 * 3600.0}
             : Quantity{"rate_ramp", "R", "m/s²/h", 3600.0};
  return std::nullopt;
}

// The interval of a positive quantity v(θ̂) by the delta method on ln v, g = ∂ ln v/∂θ; parameters
// held for the intervals (NaN rows of Cov(θ̂)) count as fixed. NaN ends when it is not usable.
Interval log_delta_interval(double v, const Eigen::RowVectorXd& g, const gmwm::Fit& fit, double z) {
  Interval r{v, kNaN, kNaN};
  const auto p = fit.covariance.rows();
  if (p == 0 || p != g.size()) return r;
  const Eigen::MatrixXd cov =
      fit.covariance.unaryExpr([](double c) { return std::isfinite(c) ? c : 0.0; });
  const double var = (g * cov * g.transpose())(0, 0);
  if (!(var > 0.0) || !std::isfinite(var)) return r;
  r.low = v * std::exp(-z * std::sqrt(var));
  r.high = v * std::exp(z * std::sqrt(var));
  return r;
}

// The fitted model's own IEEE 952 bias instability: min of its AV on the cluster sizes m / 0.664.
Interval model_bias_instability(const gmwm::Fit& fit, const variance::AllanResult& allan,
                                double z) {
  const std::vector<double> m(allan.m.begin(), allan.m.end());
  if (m.empty()) return {kNaN, kNaN, kNaN};
  Eigen::MatrixXd J;
  const Eigen::VectorXd av = fit.model.allan_variance(m, &J);
  Eigen::Index k = 0;
  if (!(av.minCoeff(&k) > 0.0) || !av.allFinite()) return {kNaN, kNaN, kNaN};
  // ∂ ln σ / ∂θ = ∂AV/∂θ / (2 AV) at the minimum.
  return log_delta_interval(std::sqrt(av(k)) / kBiPlateau, J.row(k) / (2.0 * av(k)), fit, z);
}

}  // namespace

WhiteNoise white_noise_density(const gmwm::Fit& fit, double confidence) {
  WhiteNoise w;
  const double f = fit.rate_hz;
  const auto p = fit.theta.size();
  Eigen::RowVectorXd grad = Eigen::RowVectorXd::Zero(p);  // ∂S/∂θ
  double S = 0.0;
  bool any = false;
  for (std::size_t k = 0; k < fit.model.size(); ++k) {
    const auto& c = fit.model[k];
    const auto off = static_cast<Eigen::Index>(fit.model.parameter_offset(k));
    const std::string code(c.code());
    if (code == "WN") {
      S += c.values()(0) / f;  // N² = σ²/f
      grad(off) += 1.0 / f;
      any = true;
    } else if (const auto e = process::white_equivalent(c)) {
      // A GM (or AR1) faster than one sample: its long-run variance is what the Allan variance
      // sees at n ≫ T_c f samples (AV(n) → LRV/n = N²/τ with N² = LRV/f); the continuous PSD
      // 2σ²_gm/β is its limit for β ≪ f, and 20–42 % smaller at βΔt = 1.8–3.2.
      S += e->variance / f;
      grad(off) += e->gradient(0) / f;
      grad(off + 1) += e->gradient(1) / f;
      w.folded_white.push_back(k);
      any = true;
    }
  }
  if (!any || !(S > 0.0)) return w;
  w.found = true;
  const Interval i = log_delta_interval(std::sqrt(S), 0.5 * grad / S, fit,
                                        normal_quantile(0.5 + 0.5 * confidence));
  w.value = i.value, w.low = i.low, w.high = i.high;
  return w;
}

namespace {

void add_rows(const AxisCalibration& a, std::vector<DatasheetRow>& rows) {
  const auto& fit = a.selection.fit;
  auto readoff = [&](std::string_view name) -> std::optional<double> {
    for (const auto& r : a.readoffs)
      if (r.name == name) return r.value;
    return std::nullopt;
  };
  auto gmwm_value = [&](std::string_view name, std::string_view code) -> std::optional<Interval> {
    for (const auto& e : fit.engineering)
      if (e.name == name && fit.model[e.component].code() == code)
        return Interval{e.value, e.ci_low, e.ci_high};
    return std::nullopt;
  };
  auto scaled = [](std::optional<Interval> v, double f) {
    if (v) v->value *= f, v->low *= f, v->high *= f;
    return v;
  };
  auto row = [&](std::string_view name, std::optional<Interval> g, std::optional<double> al) {
    const auto q = datasheet_quantity(a.sensor, name);
    DatasheetRow r{a.column, q->quantity, q->symbol, q->unit, scaled(g, q->factor), std::nullopt};
    if (al) r.allan = *al * q->factor;
    rows.push_back(std::move(r));
  };
  const WhiteNoise wn = white_noise_density(fit, 1.0 - fit.settings.alpha);
  std::optional<Interval> nd;
  if (wn.found) nd = Interval{wn.value, wn.low, wn.high};
  row("noise_density", nd, readoff("noise_density"));
  std::optional<Interval> bi;
  if (std::isfinite(a.model_bias_instability.value)) bi = a.model_bias_instability;
  row("bias_instability", bi, readoff("bias_instability"));
  row("rate_random_walk", gmwm_value("rate_random_walk", "RW"), readoff("rate_random_walk"));
  if (auto q = gmwm_value("quantisation", "QN")) row("quantisation", q, std::nullopt);
  if (auto r = gmwm_value("rate_ramp", "DR")) row("rate_ramp", r, std::nullopt);
  // GM correlation times, shortest first.
  std::vector<Interval> tc;
  for (const auto& e : fit.engineering)
    if (e.name == "correlation_time" && fit.model[e.component].code() == "GM")
      tc.push_back({e.value, e.ci_low, e.ci_high});
  std::sort(tc.begin(), tc.end(),
            [](const Interval& x, const Interval& y) { return x.value < y.value; });
  for (const auto& t : tc) row("correlation_time", t, std::nullopt);
}

AxisCalibration calibrate_axis(const AxisInput& in, const process::Model& maximal,
                               const ImuCalibrationOptions& opt, std::size_t index) {
  const auto t0 = std::chrono::steady_clock::now();
  AxisCalibration a;
  a.column = in.series.name;
  a.sensor = in.sensor;
  a.axis = in.axis;
  a.unit = std::string(si_unit(in.sensor));
  const double confidence = 1.0 - opt.select.fit.alpha;
  if (opt.progress) opt.progress("allan", index, 0.0);
  variance::AllanOptions ao;
  ao.confidence = confidence;
  a.allan = variance::allan_variance(in.series.samples, in.series.rate_hz, ao);
  if (opt.progress) opt.progress("allan", index, 1.0);
  AllanCurve curve;
  curve.tau_s.assign(a.allan.tau_s.begin(), a.allan.tau_s.end());
  curve.adev.assign(a.allan.deviation.begin(), a.allan.deviation.end());
  curve.edf.assign(a.allan.edf.begin(), a.allan.edf.end());
  a.readoffs = ieee952_readoffs(curve, a.unit);
  a.slope_ranges = auto_slope_ranges(curve);
  for (const auto& r : a.slope_ranges)
    a.slopes.push_back(slope_estimate(std::span(&curve, 1), r, a.unit, confidence));
  gmwm::SelectOptions so = opt.select;
  if (opt.progress)
    so.fit.progress = [&](std::string_view stage, double f) {
      if (stage == "candidates") opt.progress("select", index, f);
    };
  a.selection = gmwm::select(in.series.view(), maximal, so);
  a.model_bias_instability =
      model_bias_instability(a.selection.fit, a.allan, normal_quantile(0.5 + 0.5 * confidence));
  a.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return a;
}

}  // namespace

ImuCalibration calibrate_imu(const std::vector<AxisInput>& axes,
                             const ImuCalibrationOptions& options) {
  if (axes.empty()) throw InvalidArgument("calibrate_imu: no gyro or accelerometer axis");
  if (!options.maximal_per_axis.empty() && options.maximal_per_axis.size() != axes.size())
    throw InvalidArgument(fmt::format("calibrate_imu: {} maximal models for {} axes",
                                      options.maximal_per_axis.size(), axes.size()));
  ImuCalibration c;
  for (std::size_t i = 0; i < axes.size(); ++i) {
    const auto& maximal =
        options.maximal_per_axis.empty() ? options.maximal : options.maximal_per_axis[i];
    try {
      c.axes.push_back(calibrate_axis(axes[i], maximal, options, i));
    } catch (const InvalidArgument& e) {
      throw InvalidArgument("column '" + axes[i].series.name + "': " + e.what());
    }
  }
  for (const auto& a : c.axes) add_rows(a, c.datasheet);
  // The two white-noise estimates measure one thing: a wide disagreement means the selected
  // model does not follow the Allan deviation where the white noise dominates.
  for (const auto& row : c.datasheet) {
    if (row.symbol != "N" || !row.gmwm || !row.allan || !(*row.allan > 0.0)) continue;
    const double r = row.gmwm->value / *row.allan;
    if (r >= 1.0 - kWhiteNoiseDisagreement && r <= 1.0 + kWhiteNoiseDisagreement) continue;
    c.warnings.push_back(fmt::format(
        "{}: the selected model's white-noise density N = {:.4g} {} is {:.0f} % {} the Allan "
        "read-off {:.4g}: the model does not follow the Allan deviation around τ = 1 s (the "
        "smallest scales weigh most in the fit); look at the fit in the report, or give --model",
        row.column, row.gmwm->value, row.unit, 100.0 * std::abs(r - 1.0),
        r > 1.0 ? "above" : "below", *row.allan));
  }
  return c;
}

std::optional<io::KalibrImu> kalibr_export(const ImuCalibration& c) {
  struct {
    io::KalibrImu imu;
  } k;
  bool gyro = false, accel = false;
  std::vector<std::string> folded, no_wn, white_folded;
  for (const auto& a : c.axes) {
    const auto& fit = a.selection.fit;
    double rw2 = 0.0;
    const WhiteNoise wn = white_noise_density(fit, 1.0 - fit.settings.alpha);
    const double nd = wn.found ? wn.value : 0.0;
    const bool has_wn = wn.found;
    if (!wn.folded_white.empty()) white_folded.push_back(a.column);
    for (const auto& e : fit.engineering) {
      const std::string code(fit.model[e.component].code());
      if (code == "RW" && e.name == "rate_random_walk") rw2 += e.value * e.value;
      if (code == "GM" && e.name == "driving_psd" &&
          std::find(wn.folded_white.begin(), wn.folded_white.end(), e.component) ==
              wn.folded_white.end()) {
        rw2 += e.value;
        folded.push_back(a.column);
      }
    }
    if (!has_wn) no_wn.push_back(a.column);
    auto& imu = k.imu;
    imu.update_rate = a.selection.fit.rate_hz;
    if (a.sensor == Sensor::gyro) {
      gyro = true;
      imu.gyroscope_noise_density = std::max(imu.gyroscope_noise_density, nd);
      imu.gyroscope_random_walk = std::max(imu.gyroscope_random_walk, std::sqrt(rw2));
    } else {
      accel = true;
      imu.accelerometer_noise_density = std::max(imu.accelerometer_noise_density, nd);
      imu.accelerometer_random_walk = std::max(imu.accelerometer_random_walk, std::sqrt(rw2));
    }
  }
  if (!gyro || !accel) return std::nullopt;
  folded.erase(std::unique(folded.begin(), folded.end()), folded.end());
  k.imu.notes.push_back(
      "From latent imu: each term is the largest over the three axes of a sensor.");
  k.imu.notes.push_back(
      "Kalibr's bias model is a random walk. The selected Gauss-Markov processes (bias "
      "instability) are");
  k.imu.notes.push_back(
      "folded into it by their driving noise: random_walk = sqrt(K^2 + sum 2*beta*sigma2_gm), "
      "exact for");
  k.imu.notes.push_back("lags much shorter than their correlation times and conservative beyond.");
  if (!folded.empty()) {
    std::string s = "Folded Gauss-Markov processes of:";
    for (const auto& f : folded) s += " " + f;
    k.imu.notes.push_back(s);
  }
  if (!white_folded.empty()) {
    k.imu.notes.push_back(
        "Gauss-Markov processes faster than one sample interval are white noise on every scale:");
    std::string s = "their density sqrt(2*sigma2_gm/beta) is in the noise density of:";
    for (const auto& f : white_folded) s += " " + f;
    k.imu.notes.push_back(s);
  }
  k.imu.notes.push_back(
      "Quantisation noise and drift, if selected, are not Kalibr terms: left out.");
  if (!no_wn.empty()) {
    std::string s = "No white noise selected (noise density 0) for:";
    for (const auto& f : no_wn) s += " " + f;
    k.imu.notes.push_back(s);
  }
  return k.imu;
}

std::vector<ImuAxis> choose_imu_axes(const std::vector<std::string>& names,
                                     const ImuColumnOptions& o) {
  if (o.gyro_columns.empty() && o.accel_columns.empty()) return detect_imu_axes(names);
  std::vector<ImuAxis> axes;
  auto add = [&](const std::vector<std::string>& cols, Sensor s, const std::string& option) {
    if (cols.size() > 3)
      throw InvalidArgument(fmt::format("{} {}: {} columns, expected at most three (x, y, z)",
                                        option, fmt::join(cols, ","), cols.size()));
    for (std::size_t k = 0; k < cols.size(); ++k) {
      std::size_t i = 0;
      while (i < names.size() && names[i] != cols[k]) ++i;
      if (i == names.size())
        throw InvalidArgument(fmt::format("{}: no column '{}' in the file (columns: {})", option,
                                          cols[k], fmt::join(names, ", ")));
      axes.push_back({s, static_cast<char>('x' + k), i});
    }
  };
  add(o.gyro_columns, Sensor::gyro, o.gyro_columns_name);
  add(o.accel_columns, Sensor::accel, o.accel_columns_name);
  return axes;
}

AxisInput si_axis_input(const Series& s, const ImuAxis& ax, const ImuColumnOptions& o,
                        const std::string& source) {
  const bool gyro = ax.sensor == Sensor::gyro;
  const std::string& given = gyro ? o.gyro_unit : o.accel_unit;
  const std::string unit = given.empty() ? s.unit : given;
  if (unit.empty())
    throw InvalidArgument(fmt::format(
        "{}: column '{}' has no unit in its header; give {} (e.g. {})", source, s.name,
        gyro ? o.gyro_unit_name : o.accel_unit_name, gyro ? "deg/s or rad/s" : "g or m/s^2"));
  double k = 0.0;
  try {
    k = si_factor(unit, ax.sensor);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(fmt::format("{}: column '{}': {}", source, s.name, e.what()));
  }
  AxisInput in;
  in.sensor = ax.sensor;
  in.axis = ax.axis;
  in.series.name = s.name;
  in.series.rate_hz = s.rate_hz;
  in.series.unit = std::string(si_unit(ax.sensor));
  in.series.samples.resize(s.samples.size());
  for (std::size_t i = 0; i < s.samples.size(); ++i) in.series.samples[i] = s.samples[i] * k;
  return in;
}

}  // namespace latent::calibrate
