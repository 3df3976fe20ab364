#include "latent/nav/attitude.hpp"

#include <cmath>
#include <numbers>

namespace latent::nav {

Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d s;
  s << 0.0, -a.z(), a.y(),  //
      a.z(), 0.0, -a.x(),   //
      -a.y(), a.x(), 0.0;
  return s;
}

Eigen::Matrix3d C_nb_from_euler(const Euler& e) {
  const double cr = std::cos(e.roll_rad), sr = std::sin(e.roll_rad);
  const double cp = std::cos(e.pitch_rad), sp = std::sin(e.pitch_rad);
  const double cy = std::cos(e.yaw_rad), sy = std::sin(e.yaw_rad);
  Eigen::Matrix3d c;
  c << cp * cy, -cr * sy + sr * sp * cy, sr * sy + cr * sp * cy,  //
      cp * sy, cr * cy + sr * sp * sy, -sr * cy + cr * sp * sy,   //
      -sp, sr * cp, cr * cp;
  return c;
}

Euler euler_from_C_nb(const Eigen::Matrix3d& c) {
  Euler e;
  e.roll_rad = std::atan2(c(2, 1), c(2, 2));
  // atan2 instead of asin: full precision near ±90°.
  e.pitch_rad = std::atan2(-c(2, 0), std::hypot(c(2, 1), c(2, 2)));
  e.yaw_rad = std::atan2(c(1, 0), c(0, 0));
  return e;
}

Eigen::Quaterniond q_nb_from_euler(const Euler& e) {
  // q = q_z(yaw) ⊗ q_y(pitch) ⊗ q_x(roll), the same rotation as C_nb_from_euler.
  const Eigen::Quaterniond qz(Eigen::AngleAxisd(e.yaw_rad, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond qy(Eigen::AngleAxisd(e.pitch_rad, Eigen::Vector3d::UnitY()));
  const Eigen::Quaterniond qx(Eigen::AngleAxisd(e.roll_rad, Eigen::Vector3d::UnitX()));
  return (qz * qy * qx).normalized();
}

Eigen::Quaterniond rotation_quaternion(const Eigen::Vector3d& phi) {
  const double angle2 = phi.squaredNorm();
  double c;  // cos(|φ|/2)
  double s;  // sin(|φ|/2)/|φ|
  if (angle2 < 1e-10) {
    // Taylor to the order where the next term is below 1e-21 (|φ| < 1e-5).
    c = 1.0 - angle2 / 8.0;
    s = 0.5 - angle2 / 48.0;
  } else {
    const double angle = std::sqrt(angle2);
    c = std::cos(0.5 * angle);
    s = std::sin(0.5 * angle) / angle;
  }
  return Eigen::Quaterniond(c, s * phi.x(), s * phi.y(), s * phi.z());
}

Eigen::Matrix3d rotation_matrix(const Eigen::Vector3d& phi) {
  return rotation_quaternion(phi).toRotationMatrix();
}

Eigen::Vector3d rotation_vector(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // the shorter of the two rotations
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();  // sin(angle/2)
  if (s < 1e-8) {
    // angle ≈ 2 s (1 + s²/6): relative error of the truncation below 1e-17.
    return (2.0 / q.w()) * v;
  }
  const double angle = 2.0 * std::atan2(s, q.w());
  return (angle / s) * v;
}

Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& C) {
  return rotation_vector(Eigen::Quaterniond(C));
}

double rotation_angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return rotation_vector(a.conjugate() * b).norm();
}

double wrap_pi(double angle_rad) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  double r = std::remainder(angle_rad, two_pi);
  if (r <= -std::numbers::pi) r += two_pi;
  return r;
}

}  // namespace latent::nav
