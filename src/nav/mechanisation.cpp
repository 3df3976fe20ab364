#include "latent/nav/mechanisation.hpp"

#include <cmath>

#include <fmt/format.h>

#include "latent/core/error.hpp"
#include "latent/nav/attitude.hpp"
#include "strapdown_terms.hpp"

namespace latent::nav {

Mechanisation::Mechanisation(const NavState& initial, const MechanisationOptions& options)
    : options_(options), state_(initial), previous_(initial) {
  state_.q_nb.normalize();
}

void Mechanisation::set_state(const NavState& s) {
  previous_.position.lat_rad += s.position.lat_rad - state_.position.lat_rad;
  previous_.position.lon_rad += s.position.lon_rad - state_.position.lon_rad;
  previous_.position.h_m += s.position.h_m - state_.position.h_m;
  previous_.v_n += s.v_n - state_.v_n;
  state_ = s;
}

void Mechanisation::step(const ImuIncrement& imu) {
  if (!(std::isfinite(imu.dt_s) && imu.dt_s > 0.0))
    throw InvalidArgument(
        fmt::format("Mechanisation::step: dt_s is {} at t = {} s, expected a finite interval > 0",
                    imu.dt_s, state_.time_s));
  if (!imu.dtheta_b.allFinite() || !imu.dv_b.allFinite())
    throw InvalidArgument(fmt::format(
        "Mechanisation::step: an increment is not finite at t = {} s (dtheta [{}, {}, {}] rad, "
        "dv [{}, {}, {}] m/s)",
        state_.time_s, imu.dtheta_b.x(), imu.dtheta_b.y(), imu.dtheta_b.z(), imu.dv_b.x(),
        imu.dv_b.y(), imu.dv_b.z()));
  const double dt = imu.dt_s;
  const NavState s = state_;
  const detail::MidTerms mid = detail::mid_terms(previous_.position, previous_.v_n, previous_dt_s_,
                                                 has_previous_, s.position, s.v_n, dt);
  const Eigen::Vector3d dv_rot =
      detail::sculled(previous_dtheta_, previous_dv_, imu.dtheta_b, imu.dv_b);
  const Eigen::Matrix3d C_nb = s.q_nb.toRotationMatrix();
  NavState next;
  next.time_s = s.time_s + dt;
  next.v_n = s.v_n + (Eigen::Matrix3d::Identity() - 0.5 * skew(mid.zeta_n)) * (C_nb * dv_rot) +
             mid.dv_gc_n;
  if (options_.hold_vertical) next.v_n.z() = s.v_n.z();
  next.position = detail::position_update(has_previous_ ? &previous_.position : nullptr,
                                          has_previous_ ? &previous_.v_n : nullptr, previous_dt_s_,
                                          s.position, s.v_n, next.v_n, dt);
  if (options_.hold_vertical) next.position.h_m = s.position.h_m;
  const Eigen::Vector3d zeta =
      detail::frame_rotation(s.position, s.v_n, next.position, next.v_n, dt);
  next.q_nb = (rotation_quaternion(-zeta) * s.q_nb *
               rotation_quaternion(detail::coned(previous_dtheta_, imu.dtheta_b)))
                  .normalized();
  previous_ = s;
  previous_dt_s_ = dt;
  has_previous_ = true;
  previous_dtheta_ = imu.dtheta_b;
  previous_dv_ = imu.dv_b;
  state_ = next;
}

}  // namespace latent::nav
