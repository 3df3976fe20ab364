// Design matrix of the trajectory model on the full grid (MATHS §7, METHODS §2.1).
#include "latent/regression/design.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <Eigen/QR>

#include "latent/core/error.hpp"

namespace latent::regression {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

std::string epoch_name(const char* prefix, double mjd) {
  // "step_55285" or "step_58287.771": short and unique at the files' precision.
  std::string s = fmt::format("{}_{:.3f}", prefix, mjd);
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s;
}

}  // namespace

double Design::missing_fraction() const {
  return grid_mjd.empty()
             ? 0.0
             : 1.0 - static_cast<double>(n_observed) / static_cast<double>(grid_mjd.size());
}

TrajectoryModel assemble_trajectory(double t0, double t1, int seasonal,
                                    const std::vector<double>& user_steps,
                                    const std::vector<double>& header_offsets,
                                    const std::vector<StepSource>& file_steps,
                                    const PostSeismic* relaxation,
                                    std::vector<std::string>* dropped) {
  TrajectoryModel tm;
  tm.seasonal = seasonal;
  auto inside = [&](double e) { return e > t0 && e <= t1; };
  auto add_step = [&](double e) {
    for (double x : tm.steps_mjd)
      if (std::abs(x - e) < 1e-6) return;
    tm.steps_mjd.push_back(e);
  };
  for (double e : user_steps) add_step(e);
  for (double e : header_offsets) {
    if (inside(e)) {
      add_step(e);
    } else if (dropped) {
      dropped->push_back(fmt::format("header offset MJD {}", e));
    }
  }
  for (const auto& st : file_steps) {
    if (!inside(st.mjd)) {
      if (dropped)
        dropped->push_back(
            fmt::format("{} step MJD {}", st.earthquake ? "earthquake" : "equipment", st.mjd));
      continue;
    }
    add_step(st.mjd);
    if (relaxation && st.earthquake) {
      bool seen = false;
      for (const auto& p : tm.postseismic) seen |= std::abs(p.mjd - st.mjd) < 1e-6;
      if (!seen) tm.postseismic.push_back({st.mjd, relaxation->tau_days, relaxation->kind});
    }
  }
  return tm;
}

Design build_design(std::span<const double> mjd, std::span<const double> value,
                    const TrajectoryModel& model, double sampling_days, const std::string& unit) {
  if (mjd.size() != value.size())
    throw InvalidArgument(
        fmt::format("build_design: {} epochs but {} values", mjd.size(), value.size()));
  if (!(sampling_days > 0.0) || !std::isfinite(sampling_days))
    throw InvalidArgument(
        fmt::format("sampling period {} days: expected a positive number", sampling_days));
  if (model.seasonal < 0 || model.seasonal > 2)
    throw InvalidArgument(fmt::format(
        "seasonal order {}: expected 0 (none), 1 (annual) or 2 (annual and semi-annual)",
        model.seasonal));
  if (mjd.size() < 2) throw InvalidArgument("the series has fewer than 2 epochs");
  for (std::size_t i = 0; i < mjd.size(); ++i) {
    if (!std::isfinite(mjd[i]) || !std::isfinite(value[i]))
      throw InvalidArgument(
          fmt::format("epoch {} (MJD {}): value {} is not finite", i + 1, mjd[i], value[i]));
    if (i > 0 && !(mjd[i] > mjd[i - 1]))
      throw InvalidArgument(fmt::format(
          "epoch {} (MJD {}) does not follow epoch {} (MJD {}): epochs must increase strictly",
          i + 1, mjd[i], i, mjd[i - 1]));
  }
  Design d;
  d.sampling_days = sampling_days;
  const double t0 = mjd.front(), t1 = mjd.back();
  const auto n = static_cast<std::size_t>(std::llround((t1 - t0) / sampling_days)) + 1;
  if (n > 100'000'000)
    throw InvalidArgument(fmt::format(
        "the span MJD {} .. {} at {} days is {} grid points: too long", t0, t1, sampling_days, n));
  d.grid_mjd.resize(n);
  for (std::size_t k = 0; k < n; ++k) d.grid_mjd[k] = t0 + static_cast<double>(k) * sampling_days;
  d.observed.assign(n, 0);
  d.y = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < mjd.size(); ++i) {
    const double pos = (mjd[i] - t0) / sampling_days;
    const auto k = static_cast<std::size_t>(std::llround(pos));
    if (std::abs(pos - static_cast<double>(k)) > 0.01)
      throw InvalidArgument(fmt::format(
          "epoch {} (MJD {}) is not on the {}-day grid that starts at MJD {} (offset {} of a step)",
          i + 1, mjd[i], sampling_days, t0, pos - static_cast<double>(k)));
    if (d.observed[k])
      throw InvalidArgument(
          fmt::format("epoch {} (MJD {}) falls on the same grid day as the one "
                      "before it: duplicated epoch",
                      i + 1, mjd[i]));
    d.observed[k] = 1;
    d.y(static_cast<Eigen::Index>(k)) = value[i];
  }
  d.n_observed = mjd.size();
  d.t_ref_mjd = 0.5 * (t0 + t1);

  // Columns (names, units, generator).
  struct Column {
    std::string name, unit;
    std::vector<double> v;
  };
  std::vector<Column> cols;
  auto add = [&](std::string name, std::string u, auto f) {
    Column c{std::move(name), std::move(u), std::vector<double>(n)};
    for (std::size_t k = 0; k < n; ++k) c.v[k] = f(d.grid_mjd[k]);
    cols.push_back(std::move(c));
  };
  add("intercept", unit, [](double) { return 1.0; });
  add("trend", unit + "/day", [&](double t) { return t - d.t_ref_mjd; });
  static const char* kSeasonal[2][2] = {{"annual_sin", "annual_cos"},
                                        {"semiannual_sin", "semiannual_cos"}};
  for (int h = 1; h <= model.seasonal; ++h) {
    const double w = kTwoPi * h / model.year_days;
    add(kSeasonal[h - 1][0], unit, [w](double t) { return std::sin(w * t); });
    add(kSeasonal[h - 1][1], unit, [w](double t) { return std::cos(w * t); });
  }
  auto check_inside = [&](double e, const char* what) {
    if (!std::isfinite(e) || e <= t0 || e > t1)
      throw InvalidArgument(fmt::format(
          "{} at MJD {} is outside the span of the series (MJD {} .. {}]: it cannot be estimated",
          what, e, t0, t1));
  };
  std::vector<double> steps = model.steps_mjd;
  std::sort(steps.begin(), steps.end());
  for (std::size_t j = 0; j < steps.size(); ++j) {
    check_inside(steps[j], "the step");
    if (j > 0 && std::abs(steps[j] - steps[j - 1]) < 1e-6)
      throw InvalidArgument(fmt::format("the step at MJD {} is given twice", steps[j]));
    const double e = steps[j];
    add(epoch_name("step", e), unit, [e](double t) { return t > e - 1e-6 ? 1.0 : 0.0; });
  }
  for (const auto& ps : model.postseismic) {
    check_inside(ps.mjd, "the post-seismic term");
    if (!(ps.tau_days > 0.0) || !std::isfinite(ps.tau_days))
      throw InvalidArgument(
          fmt::format("post-seismic relaxation time {} days at MJD {}: expected a positive number",
                      ps.tau_days, ps.mjd));
    const double e = ps.mjd, tau = ps.tau_days;
    const bool lg = ps.kind == Relaxation::logarithmic;
    add(epoch_name(lg ? "log" : "exp", e) + fmt::format("_tau{:g}", tau), unit,
        [e, tau, lg](double t) {
          if (t <= e - 1e-6) return 0.0;
          const double dt = std::max(t - e, 0.0);
          return lg ? std::log1p(dt / tau) : -std::expm1(-dt / tau);
        });
  }
  const auto p = static_cast<Eigen::Index>(cols.size());
  if (d.n_observed < static_cast<std::size_t>(p) + 2)
    throw InvalidArgument(fmt::format(
        "{} observed epochs for {} regression coefficients: the series is too short (at least {} "
        "needed)",
        d.n_observed, p, p + 2));
  d.X = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), p);
  d.X_all.resize(static_cast<Eigen::Index>(n), p);
  for (Eigen::Index c = 0; c < p; ++c) {
    const auto& col = cols[static_cast<std::size_t>(c)];
    for (std::size_t k = 0; k < n; ++k) {
      d.X_all(static_cast<Eigen::Index>(k), c) = col.v[k];
      if (d.observed[k]) d.X(static_cast<Eigen::Index>(k), c) = col.v[k];
    }
    d.names.push_back(col.name);
    d.units.push_back(col.unit);
  }
  // Rank on the observed rows, on columns scaled to unit norm.
  Eigen::MatrixXd Xs = d.X;
  for (Eigen::Index c = 0; c < p; ++c) {
    const double nrm = Xs.col(c).norm();
    if (nrm > 0) Xs.col(c) /= nrm;
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Xs);
  qr.setThreshold(1e-10);
  if (qr.rank() < p)
    throw InvalidArgument(fmt::format(
        "the design has {} columns but rank {} on the observed days: some terms (steps inside the "
        "same gap, a seasonal term on less than a year) cannot be told apart",
        p, qr.rank()));
  return d;
}

}  // namespace latent::regression
