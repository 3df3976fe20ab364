#pragma once
// Attitude helpers (docs/navigation.md "Attitude"). C_nb takes body components to NED components
// (Groves' C_b^n); the smac_navigation files' C_bn = C1(roll)·C2(pitch)·C3(yaw) is its transpose.
// Euler angles are ZYX: yaw about down, then pitch about the new y, then roll about the new x.
// Quaternions are Eigen's (Hamilton, active): q_nb.toRotationMatrix() == C_nb.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace latent::nav {

struct Euler {
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
};

// [a]× such that [a]× b = a × b.
Eigen::Matrix3d skew(const Eigen::Vector3d& a);

// C_nb = C3(yaw)ᵀ C2(pitch)ᵀ C1(roll)ᵀ.
Eigen::Matrix3d C_nb_from_euler(const Euler& e);
// The ZYX angles of C_nb: roll, yaw in (−π, π], pitch in [−π/2, π/2]. Singular at pitch ±90°.
Euler euler_from_C_nb(const Eigen::Matrix3d& C_nb);
Eigen::Quaterniond q_nb_from_euler(const Euler& e);

// Rotation by the rotation vector φ (angle |φ| about φ/|φ|), exact (Rodrigues), with the series
// near zero so that tiny increments lose no digits.
Eigen::Matrix3d rotation_matrix(const Eigen::Vector3d& phi);
Eigen::Quaterniond rotation_quaternion(const Eigen::Vector3d& phi);
// Inverse of rotation_quaternion for |angle| < π: the rotation vector of q.
Eigen::Vector3d rotation_vector(const Eigen::Quaterniond& q);
Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& C);

// Angle [rad] of the rotation that takes `a` onto `b` (the attitude error between them).
double rotation_angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

// Wraps an angle difference to (−π, π].
double wrap_pi(double angle_rad);

}  // namespace latent::nav
