#include "latent/nav/recorded_run.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "latent/core/error.hpp"
#include "latent/core/message.hpp"
#include "latent/nav/earth.hpp"

namespace latent::nav {

ImuSamples imu_from_rtklib(const RtklibImuLog& log, const RtklibTimeTag& tag,
                           const RtklibImuImport& import, double* seconds_per_tick) {
  const std::size_t n = log.tick_ms.size();
  if (n < 2)
    throw InvalidArgument("imu_from_rtklib: " + std::to_string(n) +
                          " IMU samples; expected at least 2");
  // Least squares t_host ≈ a + b·(tick − tick₀), centred for accuracy.
  const auto tick0 = log.tick_ms.front();
  double mx = 0, my = 0;
  std::vector<double> x(n), y(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = static_cast<double>(log.tick_ms[i] - tick0);
    y[i] = rtklib_time_at(tag, log.crlf_offset[i]) - tag.start_gpst_s;
    mx += x[i];
    my += y[i];
  }
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  const double b = sxx > 0 ? sxy / sxx : 0.0;
  if (!(std::abs(b - 1e-3) <= 1e-5))
    throw InvalidArgument("imu_from_rtklib: the IMU ticks against the time tag give " +
                          format_number(b * 1e3) +
                          " ms of GPST per tick; expected 1 (within 1 %): is the tag the IMU "
                          "log's, and the tick column in ms?");
  if (seconds_per_tick) *seconds_per_tick = b;
  const double a = my - b * mx;
  constexpr double deg = std::numbers::pi / 180.0;
  ImuSamples s;
  s.time_s.resize(n);
  s.gyro_rad_s.resize(n);
  s.accel_m_s2.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.time_s[i] = tag.start_gpst_s + a + b * x[i] + import.delay_s;
    s.gyro_rad_s[i] = import.C_bi * (log.gyro_deg_s[i] * deg);
    s.accel_m_s2[i] = import.C_bi * (log.accel_g[i] * standard_gravity_m_s2);
  }
  return s;
}

std::vector<GnssFix> gnss_from_rtklib(const std::vector<RtklibSolution>& solutions,
                                      const RtklibGnssImport& import) {
  constexpr double deg = std::numbers::pi / 180.0;
  std::vector<GnssFix> out;
  double last_bin = -1;
  for (const auto& s : solutions) {
    if (s.q > import.max_q) continue;
    if (import.rate_hz > 0) {
      const double bin = std::floor(s.gpst_s * import.rate_hz + 1e-9);
      if (bin == last_bin) continue;
      last_bin = bin;
    }
    GnssFix f;
    f.time_s = s.gpst_s;
    f.antenna = {s.lat_deg * deg, s.lon_deg * deg, s.height_m};
    if (s.velocity_neu)
      f.velocity_n =
          Eigen::Vector3d(s.velocity_neu->x(), s.velocity_neu->y(), -s.velocity_neu->z());
    out.push_back(f);
  }
  return out;
}

Alignment align_static_then_course(const ImuSamples& imu, const std::vector<GnssFix>& gnss,
                                   const AlignmentOptions& o) {
  auto speed = [](const GnssFix& f) { return f.velocity_n ? f.velocity_n->head<2>().norm() : 0.0; };
  // The lead-in ends at the first fix faster than static_speed (or without a velocity).
  std::size_t k = 0;
  while (k < gnss.size() && gnss[k].velocity_n && speed(gnss[k]) < o.static_speed_m_s) ++k;
  const double static_end =
      k < gnss.size() ? gnss[k].time_s : (imu.time_s.empty() ? 0.0 : imu.time_s.back());
  // Two passes (mean, then scatter about it): one pass of E[x²] − E[x]² loses the scatter of an
  // axis that carries 1 g to cancellation.
  const double static_start = gnss.empty() ? 0.0 : gnss.front().time_s;
  auto in_lead_in = [&](std::size_t i) {
    return imu.time_s[i] >= static_start && imu.time_s[i] <= static_end;
  };
  Eigen::Vector3d f = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
  std::size_t m = 0;
  for (std::size_t i = 0; i < imu.time_s.size() && imu.time_s[i] <= static_end; ++i) {
    if (!in_lead_in(i)) continue;
    f += imu.accel_m_s2[i];
    w += imu.gyro_rad_s[i];
    ++m;
  }
  if (m < 100)
    throw InvalidArgument("align_static_then_course: " + std::to_string(m) +
                          " IMU samples while the GNSS speed is below " +
                          format_number(o.static_speed_m_s) +
                          " m/s; expected at least 100 (the vehicle must start at rest, with "
                          "GNSS fixes that carry a velocity)");
  f /= static_cast<double>(m);
  w /= static_cast<double>(m);
  Eigen::Vector3d f2 = Eigen::Vector3d::Zero(), w2 = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < imu.time_s.size() && imu.time_s[i] <= static_end; ++i) {
    if (!in_lead_in(i)) continue;
    f2 += (imu.accel_m_s2[i] - f).cwiseAbs2();
    w2 += (imu.gyro_rad_s[i] - w).cwiseAbs2();
  }
  Alignment a;
  a.static_end_s = static_end;
  a.static_samples = m;
  a.levelled.roll_rad = std::atan2(-f.y(), -f.z());
  a.levelled.pitch_rad = std::atan2(f.x(), std::hypot(f.y(), f.z()));
  a.gyro_sd_rad_s = (w2 / static_cast<double>(m - 1)).cwiseSqrt();
  a.accel_sd_m_s2 = (f2 / static_cast<double>(m - 1)).cwiseSqrt();
  std::size_t j = k;
  while (j < gnss.size() && !(gnss[j].velocity_n && speed(gnss[j]) > o.moving_speed_m_s)) ++j;
  if (j == gnss.size())
    throw InvalidArgument("align_static_then_course: no GNSS fix with a speed above " +
                          format_number(o.moving_speed_m_s) +
                          " m/s after the lead-in; expected the vehicle to drive off");
  const GnssFix& g = gnss[j];
  Euler e = a.levelled;
  e.yaw_rad = std::atan2(g.velocity_n->y(), g.velocity_n->x());
  const Eigen::Matrix3d C_nb = C_nb_from_euler(e);
  a.state.time_s = g.time_s;
  a.state.q_nb = q_nb_from_euler(e);
  a.state.position = ned_to_geodetic(-C_nb * o.lever_arm_b, g.antenna);
  a.state.v_n = *g.velocity_n;
  // The lead-in's heading is taken as the drive-off one (the Earth rate's horizontal part, 5.6e-5
  // rad/s at 40°, is all it affects).
  a.gyro_bias_rad_s = w - C_nb.transpose() * omega_ie_n(a.state.position.lat_rad);
  return a;
}

ImuSamples imu_after(const ImuSamples& imu, double t, const Eigen::Vector3d& gyro_bias_rad_s) {
  ImuSamples s;
  for (std::size_t i = 0; i < imu.time_s.size(); ++i) {
    if (!(imu.time_s[i] > t)) continue;
    s.time_s.push_back(imu.time_s[i]);
    s.gyro_rad_s.push_back(imu.gyro_rad_s[i] - gyro_bias_rad_s);
    s.accel_m_s2.push_back(imu.accel_m_s2[i]);
  }
  return s;
}

std::vector<GnssFix> withhold(const std::vector<GnssFix>& gnss,
                              const std::vector<Outage>& outages) {
  std::vector<GnssFix> out;
  for (const auto& f : gnss) {
    const bool inside = std::any_of(outages.begin(), outages.end(), [&](const Outage& o) {
      return f.time_s >= o.start_s && f.time_s <= o.start_s + o.length_s;
    });
    if (!inside) out.push_back(f);
  }
  return out;
}

std::vector<OutageResult> compare_outages(const InsRunResult& run,
                                          const std::vector<GnssFix>& truth,
                                          const std::vector<Outage>& outages,
                                          const Eigen::Vector3d& lever_arm_b) {
  if (run.epochs.empty()) throw InvalidArgument("compare_outages: the run has no epochs");
  const double t0 = run.epochs.front().state.time_s, t1 = run.epochs.back().state.time_s;
  std::vector<OutageResult> out;
  for (const auto& o : outages) {
    if (o.start_s < t0 || o.start_s + o.length_s > t1 || !(o.length_s > 0))
      throw InvalidArgument("compare_outages: outage " + format_number(o.start_s) + " s + " +
                            format_number(o.length_s) + " s is not inside the run [" +
                            format_number(t0) + ", " + format_number(t1) + "] s");
    OutageResult r;
    r.outage = o;
    for (const auto& f : truth) {
      if (f.time_s < o.start_s || f.time_s > o.start_s + o.length_s) continue;
      // The epoch nearest to the fix.
      const auto it =
          std::lower_bound(run.epochs.begin(), run.epochs.end(), f.time_s,
                           [](const InsEpoch& e, double t) { return e.state.time_s < t; });
      auto best = it == run.epochs.end() ? std::prev(it) : it;
      if (best != run.epochs.begin() && std::abs(std::prev(best)->state.time_s - f.time_s) <
                                            std::abs(best->state.time_s - f.time_s))
        best = std::prev(best);
      const NavState& s = best->state;
      const Eigen::Vector3d dx =
          s.v_n * (f.time_s - s.time_s) + s.q_nb.toRotationMatrix() * lever_arm_b;
      OutageCheck c;
      c.time_s = f.time_s;
      c.error_ned = geodetic_to_ned(ned_to_geodetic(dx, s.position), f.antenna);
      c.sigma_ned = best->sigma.head<3>();
      r.max_horizontal_m = std::max(r.max_horizontal_m, c.error_ned.head<2>().norm());
      r.checks.push_back(c);
    }
    if (r.checks.empty())
      throw InvalidArgument("compare_outages: no withheld fix inside the outage at " +
                            format_number(o.start_s) + " s");
    const OutageCheck& last = r.checks.back();
    r.end_horizontal_m = last.error_ned.head<2>().norm();
    r.end_sigma_horizontal_m = last.sigma_ned.head<2>().norm();
    r.end_vertical_m = std::abs(last.error_ned.z());
    r.end_sigma_vertical_m = last.sigma_ned.z();
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace latent::nav
