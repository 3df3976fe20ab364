#include "latent/calibrate/allan_slope.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/core.h>
#include <Eigen/Dense>
#include <boost/math/special_functions/trigamma.hpp>

#include "latent/core/distributions.hpp"
#include "latent/core/error.hpp"
#include "process/unit_text.hpp"

namespace latent::calibrate {
namespace {

namespace ut = process::detail;

constexpr double kBiPlateau = 0.664;  // σ_min / B of a flicker (IEEE 952), MATHS §3.4
constexpr std::array<SlopeTerm, 5> kTerms = {SlopeTerm::QN, SlopeTerm::WN, SlopeTerm::BI,
                                             SlopeTerm::RW, SlopeTerm::DR};

// Everything that differs between the terms (MATHS §3.4), indexed by SlopeTerm: σ = c τ^slope, the
// term's value is factor · exp(mean(ln σ − slope ln τ)); its name and symbol are the GMWM's.
struct TermInfo {
  const char* code;
  double slope;
  double factor;
  const char* name;
  const char* symbol;
  std::string (*unit)(std::string_view signal_unit);
};
const TermInfo& info(SlopeTerm t) {
  static const std::array<TermInfo, 5> kInfo = {{
      {"QN", -1.0, 1.0 / std::sqrt(3.0), "quantisation", "Q",
       [](std::string_view u) { return ut::times(u, "s"); }},
      {"WN", -0.5, 1.0, "noise_density", "N",
       [](std::string_view u) { return ut::per_sqrt_hz(u); }},
      {"BI", 0.0, 1.0 / kBiPlateau, "bias_instability", "B",
       [](std::string_view u) { return ut::plain(u); }},
      {"RW", 0.5, std::sqrt(3.0), "rate_random_walk", "K",
       [](std::string_view u) { return ut::times(u, "√Hz"); }},
      {"DR", 1.0, std::numbers::sqrt2, "rate_ramp", "R",
       [](std::string_view u) { return ut::per_second(u); }},
  }};
  return kInfo[static_cast<std::size_t>(t)];
}

std::string trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return std::string(s);
}

int parse_index(const std::string& s, const std::string& item) {
  int v = 0;
  std::size_t used = 0;
  try {
    v = std::stoi(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (s.empty() || used != s.size() || v < 1 || !std::isdigit(static_cast<unsigned char>(s[0])))
    throw InvalidArgument("--slopes item '" + item + "': '" + s +
                          "' is not a scale index (an integer ≥ 1)");
  return v;
}

// SD of ln σ̂ when σ̂²·edf/σ² ~ χ²_edf: ½ √ψ₁(edf/2).
double log_sd(double edf) { return 0.5 * std::sqrt(boost::math::trigamma(0.5 * edf)); }

}  // namespace

std::string_view to_string(SlopeTerm t) { return info(t).code; }
double log_slope(SlopeTerm t) { return info(t).slope; }

std::vector<SlopeRange> parse_slope_ranges(std::string_view text) {
  std::vector<SlopeRange> out;
  if (trim(text).empty())
    throw InvalidArgument("--slopes is empty: expected e.g. \"WN:1-14,RW:18-22\" or auto");
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    const std::string item = trim(text.substr(pos, comma - pos));
    pos = comma + 1;
    const std::size_t colon = item.find(':');
    if (colon == std::string::npos)
      throw InvalidArgument("--slopes item '" + item +
                            "': expected TERM:FIRST-LAST (e.g. WN:1-14), TERM one of QN, WN, BI, "
                            "RW, DR");
    const std::string term = trim(std::string_view(item).substr(0, colon));
    SlopeRange r;
    bool known = false;
    for (auto t : kTerms)
      if (term == to_string(t)) r.term = t, known = true;
    if (!known)
      throw InvalidArgument("--slopes item '" + item + "': unknown term '" + term +
                            "'; expected QN, WN, BI, RW or DR");
    const std::string span = trim(std::string_view(item).substr(colon + 1));
    const std::size_t dash = span.find('-');
    if (dash == std::string::npos) {
      r.first = r.last = parse_index(span, item);
    } else {
      r.first = parse_index(trim(std::string_view(span).substr(0, dash)), item);
      r.last = parse_index(trim(std::string_view(span).substr(dash + 1)), item);
    }
    if (r.first > r.last)
      throw InvalidArgument(
          fmt::format("--slopes item '{}': first scale {} > last scale {}", item, r.first, r.last));
    for (const auto& o : out)
      if (o.term == r.term) throw InvalidArgument("--slopes: term " + term + " given twice");
    out.push_back(r);
    if (comma == text.size()) break;
  }
  return out;
}

SlopeEstimate slope_estimate(std::span<const AllanCurve> curves, const SlopeRange& range,
                             std::string_view unit, double confidence) {
  if (curves.empty()) throw InvalidArgument("slope_estimate: no Allan deviation curve");
  if (!(confidence > 0.0 && confidence < 1.0))
    throw InvalidArgument(fmt::format("slope_estimate: confidence {} not in (0, 1)", confidence));
  const auto& grid = curves.front().tau_s;
  const auto n = static_cast<int>(grid.size());
  if (range.first < 1 || range.last > n || range.first > range.last)
    throw InvalidArgument(fmt::format("{}:{}-{}: the Allan deviation has scales 1..{} only",
                                      to_string(range.term), range.first, range.last, n));
  SlopeEstimate e;
  e.range = range;
  const TermInfo& ti = info(range.term);
  e.name = ti.name;
  e.symbol = ti.symbol;
  e.unit = ti.unit(unit);
  e.axes = static_cast<int>(curves.size());
  e.points = range.last - range.first + 1;
  const double c = log_slope(range.term);
  bool intervals = true;
  double sum = 0.0, var = 0.0;
  for (const auto& k : curves) {
    if (k.tau_s != grid || k.adev.size() != grid.size())
      throw InvalidArgument("slope_estimate: the curves to pool have different τ grids");
    intervals = intervals && k.edf.size() == grid.size();
    double axis_sum = 0.0, axis_sd = 0.0;
    double axis_min = std::numeric_limits<double>::infinity(), min_sd = 0.0;
    for (int j = range.first - 1; j < range.last; ++j) {
      const auto i = static_cast<std::size_t>(j);
      const double s = k.adev[i];
      if (!(std::isfinite(s) && s > 0.0))
        throw InvalidArgument(fmt::format("{} range: σ at scale {} (τ = {} s) is {}",
                                          to_string(range.term), j + 1, grid[i], s));
      axis_sum += std::log(s) - c * std::log(grid[i]);
      const double sd =
          intervals && k.edf[i] > 0.0 ? log_sd(k.edf[i]) : std::numeric_limits<double>::quiet_NaN();
      axis_sd += sd;
      if (s < axis_min) axis_min = s, min_sd = sd;
    }
    if (range.term == SlopeTerm::BI) {
      sum += std::log(axis_min);
      var += min_sd * min_sd;
    } else {
      sum += axis_sum / e.points;
      var += std::pow(axis_sd / e.points, 2);
    }
  }
  const double mean = sum / e.axes;
  e.value = ti.factor * std::exp(mean);
  const double sd = std::sqrt(var) / e.axes;
  if (intervals && std::isfinite(sd)) {
    const double z = normal_quantile(0.5 + 0.5 * confidence);
    e.ci_low = e.value * std::exp(-z * sd);
    e.ci_high = e.value * std::exp(z * sd);
  } else {
    e.ci_low = e.ci_high = std::numeric_limits<double>::quiet_NaN();
  }
  return e;
}

std::vector<SlopeRange> auto_slope_ranges(const AllanCurve& curve, double tolerance,
                                          int min_segments) {
  std::vector<SlopeRange> out;
  const std::size_t n = curve.tau_s.size();
  if (n < 2) return out;
  // Segment j joins scales j and j + 1 (0-based); its class is the term whose slope is nearest
  // within the tolerance, if any.
  std::vector<int> cls(n - 1, -1);
  for (std::size_t j = 0; j + 1 < n; ++j) {
    const double a = curve.adev[j], b = curve.adev[j + 1];
    if (!(a > 0.0 && b > 0.0 && std::isfinite(a) && std::isfinite(b))) continue;
    const double s = std::log(b / a) / std::log(curve.tau_s[j + 1] / curve.tau_s[j]);
    for (std::size_t t = 0; t < kTerms.size(); ++t)
      if (std::abs(s - log_slope(kTerms[t])) <= tolerance) cls[j] = static_cast<int>(t);
  }
  for (std::size_t t = 0; t < kTerms.size(); ++t) {
    if (kTerms[t] == SlopeTerm::BI) continue;
    int best_first = -1, best_len = 0;
    for (std::size_t j = 0; j < cls.size();) {
      if (cls[j] != static_cast<int>(t)) {
        ++j;
        continue;
      }
      std::size_t k = j;
      while (k < cls.size() && cls[k] == static_cast<int>(t)) ++k;
      const int len = static_cast<int>(k - j);
      if (len > best_len) best_len = len, best_first = static_cast<int>(j);
      j = k;
    }
    if (best_len >= min_segments)
      out.push_back({kTerms[t], best_first + 1, best_first + best_len + 1});
  }
  return out;
}

std::vector<Readoff> ieee952_readoffs(const AllanCurve& curve, std::string_view unit) {
  std::vector<Readoff> out;
  const std::size_t n = curve.tau_s.size();
  if (n == 0) return out;
  // The line σ = v (τ/τ_ref)^slope touching the curve from below: v = min_τ σ(τ) (τ_ref/τ)^slope.
  auto touching = [&](double slope, double tau_ref, const char* sym, const char* name,
                      std::string u) {
    Readoff r;
    r.symbol = sym, r.name = name, r.unit = std::move(u), r.slope = slope;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < n; ++j) {
      const double s = curve.adev[j];
      if (!(std::isfinite(s) && s > 0.0)) continue;
      const double v = s * std::pow(tau_ref / curve.tau_s[j], slope);
      if (v < best) best = v, r.tau_s = curve.tau_s[j], r.adev = s;
    }
    if (!std::isfinite(best)) return;
    r.value = best;
    out.push_back(r);
  };
  touching(-0.5, 1.0, "N", "noise_density", ut::per_sqrt_hz(unit));
  touching(0.0, 1.0, "B", "bias_instability", ut::plain(unit));
  if (!out.empty() && out.back().symbol == "B") out.back().value /= kBiPlateau;
  touching(0.5, 3.0, "K", "rate_random_walk", ut::times(unit, "√Hz"));
  return out;
}

AvLinearFit av_linear_fit(const AllanCurve& curve, std::string_view unit) {
  const auto n = static_cast<Eigen::Index>(curve.tau_s.size());
  constexpr int kT = 5;
  // Columns: 3/τ², 1/τ, 2 ln 2/π, τ/3, τ²/2 — coefficients Q², N², B², K², R².
  Eigen::MatrixXd X(n, kT);
  Eigen::VectorXd y(n), w(n);
  const bool edf = curve.edf.size() == curve.tau_s.size();
  for (Eigen::Index j = 0; j < n; ++j) {
    const auto i = static_cast<std::size_t>(j);
    const double t = curve.tau_s[i], av = curve.adev[i] * curve.adev[i];
    if (!(std::isfinite(av) && av > 0.0))
      throw InvalidArgument(
          fmt::format("AV fit: σ at scale {} (τ = {} s) is {}", j + 1, t, curve.adev[i]));
    X.row(j) << 3.0 / (t * t), 1.0 / t, 2.0 * std::numbers::ln2 / std::numbers::pi, t / 3.0,
        t * t / 2.0;
    y(j) = av;
    w(j) = (edf && curve.edf[i] > 0.0 ? curve.edf[i] / 2.0 : 1.0) / (av * av);
  }
  const Eigen::VectorXd sw = w.cwiseSqrt();
  AvLinearFit best;
  best.weighted_sse = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_c = Eigen::VectorXd::Zero(kT);
  // Every subset of terms with at least one: the feasible (all ≥ 0) one of least weighted SSE is
  // the non-negative least-squares solution.
  for (int mask = 1; mask < (1 << kT); ++mask) {
    std::vector<int> cols;
    for (int k = 0; k < kT; ++k)
      if (mask & (1 << k)) cols.push_back(k);
    if (static_cast<Eigen::Index>(cols.size()) > n) continue;
    Eigen::MatrixXd A(n, static_cast<Eigen::Index>(cols.size()));
    for (std::size_t k = 0; k < cols.size(); ++k)
      A.col(static_cast<Eigen::Index>(k)) = X.col(cols[k]).cwiseProduct(sw);
    // Column scaling: the terms differ by many decades over the τ range.
    const Eigen::VectorXd scale = A.colwise().norm().transpose();
    if ((scale.array() <= 0.0).any()) continue;
    const Eigen::MatrixXd As = A * scale.cwiseInverse().asDiagonal();
    const Eigen::VectorXd cs = As.colPivHouseholderQr().solve(y.cwiseProduct(sw));
    const Eigen::VectorXd c = cs.cwiseQuotient(scale);
    if ((c.array() < 0.0).any() || !c.allFinite()) continue;
    const double sse = (A * c - y.cwiseProduct(sw)).squaredNorm();
    if (sse < best.weighted_sse) {
      best.weighted_sse = sse;
      best_c.setZero();
      for (std::size_t k = 0; k < cols.size(); ++k) best_c(cols[k]) = c(static_cast<int>(k));
    }
  }
  // The columns carry the constants, so each coefficient is the square of its term's value.
  for (int k = 0; k < kT; ++k)
    if (best_c(k) > 0.0) {
      const TermInfo& ti = info(kTerms[static_cast<std::size_t>(k)]);  // columns in term order
      best.terms.push_back({ti.symbol, ti.unit(unit), std::sqrt(best_c(k))});
    }
  return best;
}

}  // namespace latent::calibrate
