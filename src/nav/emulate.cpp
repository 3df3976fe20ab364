#include "latent/nav/emulate.hpp"

#include <cmath>

#include <fmt/format.h>

#include "latent/core/error.hpp"
#include "latent/nav/attitude.hpp"
#include "strapdown_terms.hpp"

namespace latent::nav {
namespace {

std::vector<double> imu_epochs(const Trajectory& tr, double rate_hz) {
  if (rate_hz == 0.0) return tr.time_s;
  const double t0 = tr.time_s.front();
  const double span = tr.time_s.back() - t0;
  // The last epoch within 1e-9 of a period past the end is the end itself (round-off of t·rate).
  const auto n = static_cast<std::size_t>(std::floor(span * rate_hz + 1e-9)) + 1;
  if (n < min_trajectory_epochs)
    throw InvalidArgument(
        fmt::format("imu rate {} Hz over the {} s of {}: {} epoch(s), expected at least {}",
                    rate_hz, span, tr.source, n, min_trajectory_epochs));
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i)
    t[i] = std::min(t0 + static_cast<double>(i) / rate_hz, tr.time_s.back());
  return t;
}

}  // namespace

EmulateResult emulate(const Trajectory& trajectory_in, const EmulateOptions& options) {
  if (!(std::isfinite(options.imu_rate_hz) && options.imu_rate_hz >= 0.0))
    throw InvalidArgument(
        fmt::format("imu rate is {} Hz, expected a finite rate > 0 (or 0 for "
                    "the trajectory's epochs)",
                    options.imu_rate_hz));
  Trajectory tr = trajectory_in;
  validate_trajectory(tr);
  const bool own_epochs = options.imu_rate_hz == 0.0;
  EmulateResult r;
  r.time_s = imu_epochs(tr, options.imu_rate_hz);
  const std::size_t n = r.time_s.size();
  // At another rate, the trajectory is first resampled at the IMU epochs (its spline, Euler
  // angles included) and splined again through them: the mechanisation's position rule is exact
  // between the knots of a cubic spline, so the knots must be the IMU epochs (a knot inside an
  // IMU interval would add O(Δt³·|Δs⃛|) per knot: 0.2 m over example_2 at 50 Hz).
  if (!own_epochs) {
    const TrajectoryInterpolant original(tr);
    Trajectory at_imu;
    at_imu.source = tr.source;
    at_imu.time_s = r.time_s;
    for (double t : r.time_s) {
      at_imu.position.push_back(original.position(t));
      at_imu.attitude.push_back(original.attitude(t));
    }
    tr = std::move(at_imu);
  }
  const TrajectoryInterpolant interp(tr);
  r.gyro_rad_s.assign(n, Eigen::Vector3d::Zero());
  r.accel_m_s2.assign(n, Eigen::Vector3d::Zero());
  r.reference.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    NavState& s = r.reference[i];
    s.time_s = r.time_s[i];
    s.v_n = interp.velocity_n(s.time_s);
    s.q_nb = q_nb_from_euler(tr.attitude[i]);
  }
  r.reference[0].position = interp.position(r.time_s[0]);
  Eigen::Vector3d dtheta_prev = Eigen::Vector3d::Zero(), dv_prev = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const NavState& s = r.reference[k];
    NavState& next = r.reference[k + 1];
    const double dt = next.time_s - s.time_s;
    // Position: what the mechanisation's position rule gives, so that every term below is evaluated
    // at the state the mechanisation will hold.
    const NavState* prev = k > 0 ? &r.reference[k - 1] : nullptr;
    next.position = detail::position_update(
        prev != nullptr ? &prev->position : nullptr, prev != nullptr ? &prev->v_n : nullptr,
        prev != nullptr ? s.time_s - prev->time_s : 0.0, s.position, s.v_n, next.v_n, dt);
    const Geodetic& on_spline = tr.position[k + 1];
    r.position_offset_m =
        std::max(r.position_offset_m, geodetic_to_ned(next.position, on_spline).norm());
    // Attitude: exp([φ]×) = C_nb(k)ᵀ exp([ζ]×) C_nb(k+1), then the coning term undone.
    const Eigen::Vector3d zeta =
        detail::frame_rotation(s.position, s.v_n, next.position, next.v_n, dt);
    const Eigen::Vector3d phi =
        rotation_vector(s.q_nb.conjugate() * rotation_quaternion(zeta) * next.q_nb);
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    const Eigen::Vector3d dtheta = (I + skew(dtheta_prev) / 12.0).partialPivLu().solve(phi);
    // Velocity: the specific-force increment in NED, back to the start body frame, sculling
    // undone.
    const detail::MidTerms mid = detail::mid_terms(
        k > 0 ? r.reference[k - 1].position : s.position, k > 0 ? r.reference[k - 1].v_n : s.v_n,
        k > 0 ? s.time_s - r.reference[k - 1].time_s : 0.0, k > 0, s.position, s.v_n, dt);
    const Eigen::Vector3d dv_sf_n = next.v_n - s.v_n - mid.dv_gc_n;
    const Eigen::Vector3d dv_rot = s.q_nb.toRotationMatrix().transpose() *
                                   (I - 0.5 * skew(mid.zeta_n)).partialPivLu().solve(dv_sf_n);
    const Eigen::Vector3d dv = (I + 0.5 * skew(dtheta) + skew(dtheta_prev) / 12.0)
                                   .partialPivLu()
                                   .solve(dv_rot - dv_prev.cross(dtheta) / 12.0);
    r.gyro_rad_s[k + 1] = dtheta / dt;
    r.accel_m_s2[k + 1] = dv / dt;
    dtheta_prev = dtheta;
    dv_prev = dv;
  }
  return r;
}

}  // namespace latent::nav
