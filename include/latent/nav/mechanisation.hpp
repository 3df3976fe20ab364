#pragma once
// Strapdown inertial mechanisation in the local-level NED frame on WGS-84 (docs/navigation.md
// "Integration scheme"): Earth rotation, transport rate, normal gravity; increments in, one step
// per IMU interval:
//   velocity  v⁺ = v + (I − ½[ζ̃]×) C_nb (Δv + ½Δθ×Δv + (Δθ₋×Δv + Δv₋×Δθ)/12)
//                    + (g − (2ω_ie + ω_en)×v)|_mid Δt                  (two-sample sculling)
//   position  in (φ, λ, h) with each epoch's radii of curvature: trapezoidal over the first
//             interval, then the two-step rule that is exact for C² cubic splines (Simpson's rule
//             over two intervals at a constant rate; src/nav/strapdown_terms.hpp)
//   attitude  C_nb⁺ = exp(−[ζ]×) C_nb exp([Δθ + Δθ₋×Δθ/12]×)           (two-sample coning)
// where Δθ₋, Δv₋ are the previous interval's increments, ζ̃ = ω_in^n Δt at the mid-interval state
// extrapolated from the last two epochs, and ζ = ½(ω_in^n + ω_in^n⁺)Δt. nav::emulate inverts this
// step exactly, so a noise-free round trip reproduces the reference trajectory to round-off in
// velocity and attitude, and in position up to the first interval's trapezoid term (emulate.hpp).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "latent/nav/earth.hpp"

namespace latent::nav {

// Position, velocity and attitude at one epoch.
struct NavState {
  double time_s = 0.0;
  Geodetic position;                                         // φ, λ [rad], h [m]
  Eigen::Vector3d v_n = Eigen::Vector3d::Zero();             // velocity over the Earth, NED [m/s]
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();  // body → NED
};

// What an IMU delivers over one interval: integrated angular rate ω_ib^b and specific force f^b.
struct ImuIncrement {
  double dt_s = 0.0;                                   // interval length [s], > 0
  Eigen::Vector3d dtheta_b = Eigen::Vector3d::Zero();  // ∫ω_ib^b dt [rad]
  Eigen::Vector3d dv_b = Eigen::Vector3d::Zero();      // ∫f^b dt [m/s]
};

struct MechanisationOptions {
  // Keep h and v_D at their initial values (a perfect height aid). The free vertical channel is
  // unstable (time constant √(R/2g) ≈ 9.5 min); long static runs (the Schuler test) hold it.
  bool hold_vertical = false;
};

class Mechanisation {
 public:
  explicit Mechanisation(const NavState& initial, const MechanisationOptions& options = {});

  // Advances the state by one interval. Throws InvalidArgument if dt_s is not finite and > 0 or
  // an increment is not finite.
  void step(const ImuIncrement& imu);
  const NavState& state() const { return state_; }
  // Replaces the current state (closed-loop feedback). The increment history is kept and the
  // previous epoch is shifted by the same position and velocity change, so that the two-step
  // position rule continues from the corrected state instead of undoing the correction.
  void set_state(const NavState& s);

 private:
  MechanisationOptions options_;
  NavState state_;
  NavState previous_;  // the epoch before state_, for the mid-interval extrapolation
  double previous_dt_s_ = 0.0;
  bool has_previous_ = false;
  Eigen::Vector3d previous_dtheta_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d previous_dv_ = Eigen::Vector3d::Zero();
};

}  // namespace latent::nav
