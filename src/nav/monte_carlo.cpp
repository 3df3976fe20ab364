#include "latent/nav/monte_carlo.hpp"

#include <omp.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>

#include <fmt/format.h>

#include "latent/core/distributions.hpp"
#include "latent/core/error.hpp"
#include "latent/core/random.hpp"
#include "latent/nav/attitude.hpp"

namespace latent::nav {
namespace {

void check_truth(const std::vector<process::Model>& m, const char* what) {
  if (!m.empty() && m.size() != 3)
    throw InvalidArgument(fmt::format(
        "monte_carlo: {} truth model(s) for the {}, expected 3 (x, y, z) or none", m.size(), what));
  for (const auto& x : m)
    if (!x.has_values())
      throw InvalidArgument(
          fmt::format("monte_carlo: {} truth model \"{}\" has no values", what, x.to_string()));
}

// Per run and report epoch: what the reduction needs.
struct RunStats {
  std::vector<double> nees;
  std::vector<Eigen::Matrix<double, 9, 1>> err2;  // squared errors
  std::vector<Eigen::Vector3d> sigma_pos;
  std::vector<Eigen::Vector3i> covered;         // per group: axes inside ±1.96σ
  std::vector<double> drift_h2, drift_sigma_h;  // per outage
  bool failed = false;
  Status status = Status::ok;
  std::string message;
};

// Per-filter reduction over the runs, in run order (the same sums for any thread count).
template <typename InOutage>
MonteCarloResult reduce(const std::vector<RunStats>& stats, const EmulateResult& emu,
                        const std::vector<std::size_t>& report, const MonteCarloOptions& o,
                        const InOutage& in_outage) {
  MonteCarloResult res;
  res.runs = o.runs;
  for (const auto& st : stats)
    if (st.failed) {
      res.status = st.status;
      res.message = st.message;
      return res;
    }
  const double runs = o.runs;
  res.anees_band_lo = chi2_quantile(0.025, 9.0 * runs) / runs;
  res.anees_band_hi = chi2_quantile(0.975, 9.0 * runs) / runs;
  const double cov_half = 1.96 * std::sqrt(0.95 * 0.05 / (3.0 * runs));
  res.coverage_band_lo = 0.95 - cov_half;
  res.coverage_band_hi = 0.95 + cov_half;
  int inside = 0, counted = 0, inside_out = 0, counted_out = 0;
  for (std::size_t k = 0; k < report.size(); ++k) {
    MonteCarloEpoch ep;
    ep.time_s = emu.time_s[report[k]];
    ep.in_outage = in_outage(ep.time_s);
    Eigen::Matrix<double, 9, 1> e2 = Eigen::Matrix<double, 9, 1>::Zero();
    Eigen::Vector3d cov = Eigen::Vector3d::Zero();
    for (const auto& st : stats) {  // run order: the same sums for any thread count
      ep.anees += st.nees[k];
      e2 += st.err2[k];
      ep.mean_sigma_position_m += st.sigma_pos[k];
      cov += st.covered[k].cast<double>();
    }
    ep.anees /= runs;
    ep.rms_position_m = (e2.segment<3>(0) / runs).cwiseSqrt();
    ep.rms_velocity_m_s = (e2.segment<3>(3) / runs).cwiseSqrt();
    ep.rms_attitude_rad = (e2.segment<3>(6) / runs).cwiseSqrt();
    ep.mean_sigma_position_m /= runs;
    ep.coverage_position = cov[0] / (3 * runs);
    ep.coverage_velocity = cov[1] / (3 * runs);
    ep.coverage_attitude = cov[2] / (3 * runs);
    if (k > 0) {
      const bool in = ep.anees >= res.anees_band_lo && ep.anees <= res.anees_band_hi;
      inside += in;
      ++counted;
      if (ep.in_outage) {
        inside_out += in;
        ++counted_out;
      }
    }
    res.epochs.push_back(ep);
  }
  res.fraction_inside = counted > 0 ? static_cast<double>(inside) / counted : 0.0;
  res.fraction_inside_outage =
      counted_out > 0 ? static_cast<double>(inside_out) / counted_out : 0.0;
  for (std::size_t j = 0; j < o.outages.size(); ++j) {
    OutageDrift d{o.outages[j].first, o.outages[j].second, 0.0, 0.0};
    for (const auto& st : stats) {
      d.rms_horizontal_m += st.drift_h2[j];
      d.mean_sigma_horizontal_m += st.drift_sigma_h[j];
    }
    d.rms_horizontal_m = std::sqrt(d.rms_horizontal_m / runs);
    d.mean_sigma_horizontal_m /= runs;
    res.outages.push_back(d);
  }
  return res;
}

// One filter over one realisation; fills st (or its failure).
void run_filter(const EmulateResult& emu, const std::vector<std::vector<double>>& err,
                const NavState& start, const std::vector<Eigen::Vector3d>& gnss_noise,
                const std::vector<std::size_t>& fixes, const LooselyCoupledOptions& filter,
                double gnss_sigma_m, const Eigen::Matrix3d& R,
                const std::vector<std::size_t>& report, const std::vector<std::size_t>& drift_at,
                int r, RunStats& st) {
  try {
    const std::size_t n = emu.time_s.size();
    LooselyCoupledEkf ekf(start, filter);
    std::size_t next_report = 0, next_drift = 0, next_fix = 0;
    const auto observe = [&](std::size_t i) {
      const NavState& s = ekf.state();
      const NavState& t = emu.reference[i];
      Eigen::Matrix<double, 9, 1> e;
      e.segment<3>(0) = geodetic_to_ned(s.position, t.position);
      e.segment<3>(3) = s.v_n - t.v_n;
      e.segment<3>(6) = -rotation_vector(s.q_nb * t.q_nb.conjugate());
      const Eigen::Matrix<double, 9, 9> P = ekf.P().topLeftCorner<9, 9>();
      return std::pair{e, P};
    };
    for (std::size_t i = 0; i < n; ++i) {
      if (i > 0) {
        ImuIncrement inc = emu.increment(i);
        for (int k = 0; k < 3; ++k) {
          inc.dtheta_b[k] += err[static_cast<std::size_t>(k)][i] * inc.dt_s;
          inc.dv_b[k] += err[static_cast<std::size_t>(3 + k)][i] * inc.dt_s;
        }
        ekf.predict(inc);
      }
      if (next_fix < fixes.size() && fixes[next_fix] == i) {
        const NavState& truth_i = emu.reference[i];
        const Eigen::Vector3d antenna = truth_i.q_nb.toRotationMatrix() * filter.lever_arm_b +
                                        gnss_sigma_m * gnss_noise[next_fix];
        ++next_fix;
        const auto info = ekf.update_position(ned_to_geodetic(antenna, truth_i.position), R);
        if (info.status != Status::ok) {
          st.failed = true;
          st.status = info.status;
          st.message = fmt::format("run {}: GNSS update at {} s failed ({})", r, emu.time_s[i],
                                   "innovation covariance not positive definite");
          return;
        }
      }
      if (next_report < report.size() && report[next_report] == i) {
        const auto [e, P] = observe(i);
        st.nees.push_back(e.dot(P.ldlt().solve(e)));
        st.err2.push_back(e.cwiseAbs2());
        st.sigma_pos.push_back(P.diagonal().head<3>().cwiseMax(0).cwiseSqrt());
        Eigen::Vector3i cov = Eigen::Vector3i::Zero();
        for (int g = 0; g < 3; ++g)
          for (int k = 0; k < 3; ++k)
            cov[g] +=
                std::abs(e[3 * g + k]) <= 1.96 * std::sqrt(std::max(0.0, P(3 * g + k, 3 * g + k)));
        st.covered.push_back(cov);
        ++next_report;
      }
      while (next_drift < drift_at.size() && drift_at[next_drift] == i) {
        const auto [e, P] = observe(i);
        st.drift_h2.push_back(e.head<2>().squaredNorm());
        st.drift_sigma_h.push_back(std::sqrt(std::max(0.0, P(0, 0) + P(1, 1))));
        ++next_drift;
      }
    }
  } catch (const std::exception& ex) {
    st.failed = true;
    st.status = Status::numerical_failure;
    st.message = fmt::format("run {}: {}", r, ex.what());
  }
}

}  // namespace

MonteCarloResult monte_carlo(const Trajectory& trajectory, const EmulateOptions& imu_options,
                             const MonteCarloOptions& o) {
  return monte_carlo_compare(trajectory, imu_options, o, {{"filter", o.filter}}).front();
}

std::vector<MonteCarloResult> monte_carlo_compare(const Trajectory& trajectory,
                                                  const EmulateOptions& imu_options,
                                                  const MonteCarloOptions& o,
                                                  const std::vector<FilterUnderTest>& filters) {
  if (filters.empty()) throw InvalidArgument("monte_carlo_compare: no filter to run");
  const LooselyCoupledOptions& first = filters.front().options;
  for (const auto& f : filters)
    if (f.options.position_sigma_m != first.position_sigma_m ||
        f.options.velocity_sigma_m_s != first.velocity_sigma_m_s ||
        f.options.attitude_sigma_rad != first.attitude_sigma_rad ||
        f.options.lever_arm_b != first.lever_arm_b)
      throw InvalidArgument(fmt::format(
          "monte_carlo_compare: filter '{}' has another initial σ or lever arm than '{}'; the "
          "filters compared on the same realisations may differ in their sensor models only",
          f.name, filters.front().name));
  check_truth(o.truth_gyro_models, "gyroscopes");
  check_truth(o.truth_accel_models, "accelerometers");
  if (o.runs < 1)
    throw InvalidArgument(fmt::format("monte_carlo: runs = {}, expected ≥ 1", o.runs));
  for (const auto& [v, name] :
       {std::pair{o.gnss_rate_hz, "gnss_rate_hz"}, std::pair{o.gnss_sigma_m, "gnss_sigma_m"},
        std::pair{o.report_every_s, "report_every_s"}})
    if (!(std::isfinite(v) && v > 0))
      throw InvalidArgument(
          fmt::format("monte_carlo: {} = {}, expected a finite value > 0", name, v));
  const EmulateResult emu = emulate(trajectory, imu_options);
  const std::size_t n = emu.time_s.size();
  const double t0 = emu.time_s.front(), t1 = emu.time_s.back();
  for (const auto& [a, b] : o.outages)
    if (!(a <= b) || a < t0 || b > t1)
      throw InvalidArgument(fmt::format(
          "monte_carlo: outage [{}, {}] s, expected start ≤ end inside the run [{}, {}] s", a, b,
          t0, t1));
  const double rate = static_cast<double>(n - 1) / (t1 - t0);
  const auto& rec = o.noise_recording;
  if (!rec.empty()) {
    if (rec.size() != 6)
      throw InvalidArgument(
          fmt::format("monte_carlo: noise recording with {} column(s), expected 6 (gyro x, y, z, "
                      "accel x, y, z)",
                      rec.size()));
    for (const auto& c : rec)
      if (c.size() != rec[0].size() || c.size() < n - 1)
        throw InvalidArgument(fmt::format(
            "monte_carlo: noise recording columns of {} and {} samples; each run needs {} "
            "(equal lengths expected)",
            rec[0].size(), c.size(), n - 1));
  }
  const auto step_of = [&](double seconds) {
    return std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(seconds * rate)));
  };
  const std::size_t gnss_step = step_of(1.0 / o.gnss_rate_hz);
  const std::size_t report_step = step_of(o.report_every_s);
  const auto in_outage = [&](double t) {
    for (const auto& [a, b] : o.outages)
      if (t >= a - 1e-9 && t <= b + 1e-9) return true;
    return false;
  };
  std::vector<std::size_t> report;
  for (std::size_t i = 0; i < n; i += report_step) report.push_back(i);
  std::vector<std::size_t> drift_at;  // last IMU epoch with t ≤ end of each outage
  for (const auto& [a, b] : o.outages) {
    std::size_t i = 0;
    while (i + 1 < n && emu.time_s[i + 1] <= b + 1e-9) ++i;
    drift_at.push_back(i);
  }
  // The truth models are simulated one value per IMU sample: per-sample parameters at its rate.
  std::vector<process::Model> truth;
  for (const auto* set : {&o.truth_gyro_models, &o.truth_accel_models})
    for (const auto& m : *set) {
      truth.push_back(m);
      truth.back().set_rate_hz(rate);
    }
  const bool gyro_truth = !o.truth_gyro_models.empty();
  const bool accel_truth = !o.truth_accel_models.empty();
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity() * o.gnss_sigma_m * o.gnss_sigma_m;

  const auto started = std::chrono::steady_clock::now();
  const std::size_t nf = filters.size();
  std::vector<std::vector<RunStats>> stats(nf,
                                           std::vector<RunStats>(static_cast<std::size_t>(o.runs)));
  std::vector<std::size_t> fixes;  // IMU epochs with a GNSS fix
  for (std::size_t i = gnss_step; i < n; i += gnss_step)
    if (!in_outage(emu.time_s[i])) fixes.push_back(i);
  const int threads = o.threads > 0 ? o.threads : omp_get_max_threads();
  std::mutex progress_mutex;
  int done = 0;
#pragma omp parallel for num_threads(threads) schedule(dynamic)
  for (int r = 0; r < o.runs; ++r) {
    // The realisation: sensor errors per channel and sample, initial state, GNSS noise per fix.
    std::vector<std::vector<double>> err(6);
    NavState start = emu.reference[0];
    std::vector<Eigen::Vector3d> gnss_noise;
    std::string setup_error;
    try {
      Rng rng(o.seed, static_cast<std::uint64_t>(r));
      for (std::size_t c = 0; c < 6; ++c) {
        err[c].assign(n, 0.0);
        const bool has = c < 3 ? gyro_truth : accel_truth;
        const std::uint64_t s = rng();  // drawn for every channel: streams do not shift
        if (has) truth[gyro_truth ? c : c - 3].simulate(s, err[c]);
      }
      if (!rec.empty()) {
        // Window [w, w + n − 1) of the recording for samples 1 … n − 1, its mean removed.
        const std::size_t span = rec[0].size() - (n - 1);
        const auto w =
            std::min(span, static_cast<std::size_t>(rng.uniform() * static_cast<double>(span + 1)));
        for (std::size_t c = 0; c < 6; ++c) {
          double mean = 0;
          for (std::size_t i = 1; i < n; ++i) mean += rec[c][w + i - 1];
          mean /= static_cast<double>(n - 1);
          for (std::size_t i = 1; i < n; ++i) err[c][i] += rec[c][w + i - 1] - mean;
        }
      }
      if (o.draw_initial_errors) {
        Eigen::Vector3d dr, dv, psi;
        for (int k = 0; k < 3; ++k) {
          dr[k] = first.position_sigma_m[k] * rng.normal();
          dv[k] = first.velocity_sigma_m_s[k] * rng.normal();
          psi[k] = first.attitude_sigma_rad[k] * rng.normal();
        }
        start.position = ned_to_geodetic(dr, start.position);
        start.v_n += dv;
        start.q_nb = rotation_quaternion(-psi) * start.q_nb;
      }
      gnss_noise.reserve(fixes.size());
      for (std::size_t k = 0; k < fixes.size(); ++k) {
        const double x = rng.normal(), y = rng.normal(), z = rng.normal();
        gnss_noise.emplace_back(x, y, z);
      }
    } catch (const std::exception& ex) {
      setup_error = fmt::format("run {}: {}", r, ex.what());
    }
    for (std::size_t f = 0; f < nf; ++f) {
      RunStats& st = stats[f][static_cast<std::size_t>(r)];
      if (!setup_error.empty()) {
        st.failed = true;
        st.status = Status::numerical_failure;
        st.message = setup_error;
        continue;
      }
      run_filter(emu, err, start, gnss_noise, fixes, filters[f].options, o.gnss_sigma_m, R, report,
                 drift_at, r, st);
    }
    if (o.progress) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      o.progress(++done, o.runs);
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::vector<MonteCarloResult> out;
  for (std::size_t f = 0; f < nf; ++f) {
    out.push_back(reduce(stats[f], emu, report, o, in_outage));
    out.back().seconds = seconds;
  }
  return out;
}

}  // namespace latent::nav
