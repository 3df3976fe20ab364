#pragma once
// The terms of one mechanisation interval, shared by Mechanisation::step and its exact inverse
// in emulate(): both must evaluate them with the same code for the round trip to be exact.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "latent/nav/earth.hpp"

namespace latent::nav::detail {

struct MidTerms {
  Eigen::Vector3d zeta_n;   // ω_in^n Δt at the extrapolated mid-interval state [rad]
  Eigen::Vector3d dv_gc_n;  // (g − (2ω_ie + ω_en) × v) Δt there [m/s]
};

// Mid-interval state extrapolated linearly from (prev, cur) — cur alone at the first interval.
MidTerms mid_terms(const Geodetic& p_prev, const Eigen::Vector3d& v_prev, double dt_prev,
                   bool has_prev, const Geodetic& p, const Eigen::Vector3d& v, double dt);

// Two-sample coning: the body rotation vector of the interval.
inline Eigen::Vector3d coned(const Eigen::Vector3d& dtheta_prev, const Eigen::Vector3d& dtheta) {
  return dtheta + dtheta_prev.cross(dtheta) / 12.0;
}
// Two-sample sculling plus rotation compensation: the velocity increment in the interval's start
// body frame.
inline Eigen::Vector3d sculled(const Eigen::Vector3d& dtheta_prev, const Eigen::Vector3d& dv_prev,
                               const Eigen::Vector3d& dtheta, const Eigen::Vector3d& dv) {
  return dv + 0.5 * dtheta.cross(dv) + (dtheta_prev.cross(dv) + dv_prev.cross(dtheta)) / 12.0;
}

// Position update. First interval (no history): trapezoidal in (φ, λ, h). Afterwards the
// two-step rule that holds exactly between the knots of any C² cubic spline (continuity of its
// second derivative at t_k), with y ∈ {φ, λ, h}, ẏ from each epoch's velocity and radii, and
// Δy₋ = y_k − y_{k−1}:
//   Δy = (Δt/3)[(Δt/Δt₋)(ẏ_{k−1} + 2ẏ_k) + 2ẏ_k + ẏ_{k+1}] − (Δt/Δt₋)² Δy₋
// (Simpson's rule over two intervals when Δt = Δt₋). The implicit latitude (ẏ_{k+1} depends on
// φ_{k+1} through R_N) is solved by fixed point.
Geodetic position_update(const Geodetic* p_prev, const Eigen::Vector3d* v_prev, double dt_prev,
                         const Geodetic& p, const Eigen::Vector3d& v, const Eigen::Vector3d& v_next,
                         double dt);

// ζ = ½(ω_in^n(p, v) + ω_in^n(p⁺, v⁺)) Δt: the rotation of the NED frame over the interval.
Eigen::Vector3d frame_rotation(const Geodetic& p, const Eigen::Vector3d& v, const Geodetic& p_next,
                               const Eigen::Vector3d& v_next, double dt);

}  // namespace latent::nav::detail
