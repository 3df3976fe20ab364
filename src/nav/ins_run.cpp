#include "latent/nav/ins_run.hpp"

#include <chrono>
#include <cmath>
#include <initializer_list>
#include <numbers>

#include <fmt/format.h>

#include "latent/core/error.hpp"
#include "latent/io/csv.hpp"
#include "latent/nav/trajectory.hpp"

namespace latent::nav {
namespace {

io::Table read(const std::filesystem::path& path) {
  io::CsvOptions csv;
  csv.header = io::HeaderMode::present;
  csv.require_finite = true;
  return io::read_table(path, csv);
}

// Index of the first of `names` present, or -1.
long find(const io::Table& t, std::initializer_list<const char*> names) {
  const auto all = t.names();
  for (const char* n : names)
    for (std::size_t i = 0; i < all.size(); ++i)
      if (all[i] == n) return static_cast<long>(i);
  return -1;
}

std::string listed(const io::Table& t) {
  std::string s;
  for (const auto& n : t.names()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

void check_increasing(const std::vector<double>& t, const std::string& source) {
  for (std::size_t i = 1; i < t.size(); ++i)
    if (!(t[i] > t[i - 1]))
      throw InvalidArgument(fmt::format(
          "{}: data row {}: time {} s does not increase (previous row {} s), expected strictly "
          "increasing time",
          source, i + 1, t[i], t[i - 1]));
}

}  // namespace

ImuSamples read_imu(const std::filesystem::path& path) {
  const io::Table t = read(path);
  const long it = find(t, {"time_s", "t_s"});
  const char* names[] = {"gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z"};
  long idx[6];
  bool ok = it >= 0;
  for (int c = 0; c < 6; ++c) ok = ok && (idx[c] = find(t, {names[c]})) >= 0;
  if (!ok)
    throw InvalidArgument(fmt::format(
        "{}: columns {}; expected time_s, gyro_x, gyro_y, gyro_z [rad/s], accel_x, accel_y, "
        "accel_z [m/s²] (as `latent nav emulate` writes them)",
        path.string(), listed(t)));
  ImuSamples s;
  s.time_s = t.columns[static_cast<std::size_t>(it)].values;
  check_increasing(s.time_s, path.string());
  const std::size_t n = s.time_s.size();
  if (n == 0) throw InvalidArgument(fmt::format("{}: no IMU samples", path.string()));
  s.gyro_rad_s.resize(n);
  s.accel_m_s2.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      s.gyro_rad_s[i][c] = t.columns[static_cast<std::size_t>(idx[c])].values[i];
      s.accel_m_s2[i][c] = t.columns[static_cast<std::size_t>(idx[3 + c])].values[i];
    }
  return s;
}

std::vector<GnssFix> read_gnss(const std::filesystem::path& path,
                               const std::optional<Geodetic>& origin) {
  const io::Table t = read(path);
  const long it = find(t, {"t_s", "time_s"});
  const long n1 = find(t, {"x_N_m"}), n2 = find(t, {"x_E_m"}), n3 = find(t, {"x_D_m"});
  const long e1 = find(t, {"lat_rad", "lat_deg"}), e2 = find(t, {"lon_rad", "lon_deg"}),
             e3 = find(t, {"alt_m", "h_m"});
  const bool ned = n1 >= 0 && n2 >= 0 && n3 >= 0;
  const bool ell = !ned && e1 >= 0 && e2 >= 0 && e3 >= 0;
  if (it < 0 || !(ned || ell))
    throw InvalidArgument(fmt::format(
        "{}: columns {}; expected t_s, x_N_m, x_E_m, x_D_m (NED) or t_s, lat_rad, lon_rad, alt_m",
        path.string(), listed(t)));
  const auto col = [&](long i) -> const std::vector<double>& {
    return t.columns[static_cast<std::size_t>(i)].values;
  };
  const double s1 = ell && t.names()[static_cast<std::size_t>(e1)].ends_with("_deg")
                        ? std::numbers::pi / 180
                        : 1.0;
  const double s2 = ell && t.names()[static_cast<std::size_t>(e2)].ends_with("_deg")
                        ? std::numbers::pi / 180
                        : 1.0;
  const Geodetic o = origin.value_or(course_origin);
  const long v1 = find(t, {"v_N_m_s"}), v2 = find(t, {"v_E_m_s"}), v3 = find(t, {"v_D_m_s"});
  const int v_count = (v1 >= 0) + (v2 >= 0) + (v3 >= 0);
  if (v_count != 0 && v_count != 3)
    throw InvalidArgument(fmt::format(
        "{}: {} of the velocity columns v_N_m_s, v_E_m_s, v_D_m_s; expected all three or none",
        path.string(), v_count));
  std::vector<GnssFix> fixes(t.rows());
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    fixes[i].time_s = col(it)[i];
    fixes[i].antenna = ned ? ned_to_geodetic(Eigen::Vector3d(col(n1)[i], col(n2)[i], col(n3)[i]), o)
                           : Geodetic{col(e1)[i] * s1, col(e2)[i] * s2, col(e3)[i]};
    if (v_count == 3) {
      const Eigen::Vector3d v(col(v1)[i], col(v2)[i], col(v3)[i]);
      if (v.allFinite()) fixes[i].velocity_n = v;
    }
  }
  std::vector<double> times;
  for (const auto& f : fixes) times.push_back(f.time_s);
  check_increasing(times, path.string());
  return fixes;
}

InsRunResult run_ins(const NavState& initial, const ImuSamples& imu,
                     const std::vector<GnssFix>& gnss, const InsRunOptions& options) {
  if (imu.time_s.empty() || !(imu.time_s.front() > initial.time_s))
    throw InvalidArgument(fmt::format(
        "IMU: first sample at {} s, expected after the initial epoch {} s (a sample is the mean "
        "over the interval ending at its time)",
        imu.time_s.empty() ? NAN : imu.time_s.front(), initial.time_s));
  const double t_end = imu.time_s.back();
  std::size_t g = 0;
  while (g < gnss.size() && gnss[g].time_s < initial.time_s) ++g;
  if (!gnss.empty() && (g == gnss.size() || gnss[g].time_s > t_end))
    throw InvalidArgument(
        fmt::format("GNSS: no fix inside the run [{} s, {} s] ({} fixes from {} s to {} s)",
                    initial.time_s, t_end, gnss.size(), gnss.front().time_s, gnss.back().time_s));
  if (!(std::isfinite(options.gnss_sigma_m) && options.gnss_sigma_m > 0))
    throw InvalidArgument(
        fmt::format("GNSS σ is {} m, expected a finite value > 0", options.gnss_sigma_m));
  if (!(std::isfinite(options.gnss_velocity_sigma_m_s) && options.gnss_velocity_sigma_m_s > 0))
    throw InvalidArgument(fmt::format("GNSS velocity σ is {} m/s, expected a finite value > 0",
                                      options.gnss_velocity_sigma_m_s));
  const auto t0 = std::chrono::steady_clock::now();
  LooselyCoupledEkf ekf(initial, options.filter);
  const Eigen::Matrix3d R =
      Eigen::Matrix3d::Identity() * options.gnss_sigma_m * options.gnss_sigma_m;
  InsRunResult r;
  r.epochs.reserve(imu.time_s.size() + 1);
  const auto record = [&] {
    InsEpoch e;
    e.state = ekf.state();
    e.sigma = ekf.P().topLeftCorner<9, 9>().diagonal().cwiseMax(0.0).cwiseSqrt();
    r.epochs.push_back(e);
  };
  record();
  double t_prev = initial.time_s;
  for (std::size_t i = 0; i < imu.time_s.size(); ++i) {
    const double dt = imu.time_s[i] - t_prev;
    ekf.predict({dt, imu.gyro_rad_s[i] * dt, imu.accel_m_s2[i] * dt});
    const double t = ekf.state().time_s;
    const double half_next =
        i + 1 < imu.time_s.size() ? 0.5 * (imu.time_s[i + 1] - imu.time_s[i]) : 0.5 * dt;
    // Fixes up to half an interval past this epoch belong to it.
    while (g < gnss.size() && gnss[g].time_s <= t + half_next) {
      const GnssFix& f = gnss[g++];
      if (f.time_s < t - 0.5 * dt) continue;  // before the run's first epoch: skipped
      // Moved to the IMU epoch with the estimated velocity.
      const Geodetic at_t = ned_to_geodetic(ekf.state().v_n * (t - f.time_s), f.antenna);
      const auto info = ekf.update_position(at_t, R);
      if (info.status != Status::ok) {
        r.status = info.status;
        r.message = fmt::format("GNSS update at {} s: innovation covariance not positive definite",
                                f.time_s);
        r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return r;
      }
      ++r.gnss_used;
      r.loglik += info.loglik;
      if (f.velocity_n) {
        const double sv = options.gnss_velocity_sigma_m_s;
        const auto vi = ekf.update_velocity(*f.velocity_n, Eigen::Matrix3d::Identity() * sv * sv);
        if (vi.status != Status::ok) {
          r.status = vi.status;
          r.message = fmt::format(
              "GNSS velocity update at {} s: innovation covariance not positive definite",
              f.time_s);
          r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          return r;
        }
        ++r.velocity_used;
        r.loglik += vi.loglik;
      }
    }
    if (options.keep_epochs || i + 1 == imu.time_s.size()) record();
    t_prev = imu.time_s[i];
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace latent::nav
