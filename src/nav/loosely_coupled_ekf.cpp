#include "latent/nav/loosely_coupled_ekf.hpp"

#include <cmath>

#include <fmt/format.h>

#include "latent/core/error.hpp"
#include "latent/nav/attitude.hpp"
#include "latent/statespace/augment.hpp"

namespace latent::nav {
namespace {

void check_models(const std::vector<process::Model>& m, const char* what) {
  if (!m.empty() && m.size() != 3)
    throw InvalidArgument(fmt::format(
        "LooselyCoupledEkf: {} model(s) for the {}, expected 3 (x, y, z) or none", m.size(), what));
  for (std::size_t a = 0; a < m.size(); ++a)
    if (!m[a].has_values())
      throw InvalidArgument(fmt::format("LooselyCoupledEkf: {} axis {} model \"{}\" has no values",
                                        what, a, m[a].to_string()));
}

}  // namespace

LooselyCoupledEkf::LooselyCoupledEkf(const NavState& initial, const LooselyCoupledOptions& o)
    : mech_(initial, o.mechanisation), lever_arm_b_(o.lever_arm_b) {
  check_models(o.gyro_models, "gyroscopes");
  check_models(o.accel_models, "accelerometers");
  // The sensor part from statespace::augment over 6 placeholder channel states (F = 0, G = I):
  // the rows of the placeholders give M (states → channel) and the white PSD per channel.
  statespace::ContinuousModel base;
  base.system.F = Eigen::MatrixXd::Zero(6, 6);
  base.system.G = Eigen::MatrixXd::Identity(6, 6);
  base.system.Qc = Eigen::MatrixXd::Zero(6, 6);
  std::vector<statespace::SensorError> errors;
  for (std::size_t a = 0; a < o.gyro_models.size(); ++a)
    errors.push_back({o.gyro_models[a], static_cast<Eigen::Index>(a)});
  for (std::size_t a = 0; a < o.accel_models.size(); ++a)
    errors.push_back({o.accel_models[a], static_cast<Eigen::Index>(3 + a)});
  const statespace::Augmented aug = statespace::augment(base, errors);
  const auto& s = aug.model.system;
  ns_ = s.F.rows() - 6;
  const Eigen::Index q = s.G.cols();
  M_ = s.F.block(0, 6, 6, ns_);
  F_ss_ = s.F.bottomRightCorner(ns_, ns_);
  Qc_ = s.Qc;
  G_sensor_white_ = s.G.topRows(6);
  const Eigen::Index n = nav_states + ns_;
  G_ = Eigen::MatrixXd::Zero(n, q);
  G_.bottomRows(ns_) = s.G.bottomRows(ns_);
  Eigen::MatrixXd P0 = Eigen::MatrixXd::Zero(n, n);
  P0.diagonal().segment<3>(0) = o.position_sigma_m.cwiseAbs2();
  P0.diagonal().segment<3>(3) = o.velocity_sigma_m_s.cwiseAbs2();
  P0.diagonal().segment<3>(6) = o.attitude_sigma_rad.cwiseAbs2();
  // Diffuse sensor states (RW, DR) start at their definition's 0 with P0 as augment gives it.
  P0.bottomRightCorner(ns_, ns_) = aug.model.P0.bottomRightCorner(ns_, ns_);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(n);
  x0.tail(ns_) = aug.model.x0.tail(ns_);
  kf_ = statespace::KalmanFilter<Eigen::Dynamic, 3>(x0, P0);
}

Eigen::Matrix<double, 6, 1> LooselyCoupledEkf::sensor_error_estimate() const {
  return M_ * kf_.x().tail(ns_);
}

Eigen::Matrix<double, 6, 6> LooselyCoupledEkf::sensor_error_covariance() const {
  return M_ * kf_.P().bottomRightCorner(ns_, ns_) * M_.transpose();
}

void LooselyCoupledEkf::predict(const ImuIncrement& raw) {
  const Eigen::Matrix<double, 6, 1> e = sensor_error_estimate();
  ImuIncrement imu = raw;
  imu.dtheta_b -= e.head<3>() * raw.dt_s;
  imu.dv_b -= e.tail<3>() * raw.dt_s;
  const NavState s = mech_.state();
  mech_.step(imu);  // validates dt and the increments
  omega_ib_b_ = imu.dtheta_b / imu.dt_s;

  const double dt = imu.dt_s;
  const Eigen::Matrix3d C = s.q_nb.toRotationMatrix();
  const Geodetic& p = s.position;
  const double rn = meridian_radius(p.lat_rad) + p.h_m;
  const double re = transverse_radius(p.lat_rad) + p.h_m;
  const Eigen::Vector3d w_ie = omega_ie_n(p.lat_rad);
  const Eigen::Vector3d w_en = omega_en_n(p, s.v_n);
  const Eigen::Vector3d f_n = C * (imu.dv_b / dt);
  const Eigen::Index n = state_dim();
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(n, n);
  F.block<3, 3>(0, 3).setIdentity();
  F.block<3, 3>(3, 6) = skew(f_n);
  F.block<3, 3>(3, 3) = -skew(2.0 * w_ie + w_en);
  F(5, 2) += 2.0 * normal_gravity(p.lat_rad, p.h_m) / (std::sqrt(rn * re));
  F.block<3, 3>(6, 6) = -skew(w_ie + w_en);
  F(6, 4) = 1.0 / re;
  F(7, 3) = -1.0 / rn;
  F(8, 4) = -std::tan(p.lat_rad) / re;
  F(6, 0) = -wgs84::omega_ie_rad_s * std::sin(p.lat_rad) / rn;
  F(8, 0) = -wgs84::omega_ie_rad_s * std::cos(p.lat_rad) / rn;
  // Channel errors enter through C_nb: accelerometers into δv̇, gyroscopes into ψ̇ (negated).
  Eigen::Matrix<double, 9, 6> B = Eigen::Matrix<double, 9, 6>::Zero();
  B.block<3, 3>(3, 3) = C;
  B.block<3, 3>(6, 0) = -C;
  if (ns_ > 0) {
    F.topRightCorner(nav_states, ns_) = B * M_;
    F.bottomRightCorner(ns_, ns_) = F_ss_;
  }
  G_.topRows(nav_states) = B * G_sensor_white_;
  const Eigen::MatrixXd Fdt = F * dt;
  const Eigen::MatrixXd Phi = Eigen::MatrixXd::Identity(n, n) + Fdt + 0.5 * Fdt * Fdt;
  const Eigen::MatrixXd GQG = G_ * Qc_ * G_.transpose();
  const Eigen::MatrixXd Q = 0.5 * (Phi * GQG * Phi.transpose() + GQG) * dt;
  kf_.predict(Phi, Q);
  // The mechanisation already used the sensor-error estimate: the navigation errors' mean stays 0.
  kf_.x().head(nav_states).setZero();
}

statespace::UpdateInfo LooselyCoupledEkf::update_position(const Geodetic& antenna,
                                                          const Eigen::Matrix3d& R_ned_m2) {
  const NavState s = mech_.state();
  const Eigen::Vector3d l_n = s.q_nb.toRotationMatrix() * lever_arm_b_;
  const Geodetic predicted = ned_to_geodetic(l_n, s.position);
  // z = predicted − measured = δr + [l_n×] ψ + v.
  const Eigen::Vector3d z = geodetic_to_ned(predicted, antenna);
  Eigen::Matrix<double, 3, Eigen::Dynamic> H = Eigen::MatrixXd::Zero(3, state_dim());
  H.block<3, 3>(0, 0).setIdentity();
  H.block<3, 3>(0, 6) = skew(l_n);
  const statespace::UpdateInfo info = kf_.update(z, H, R_ned_m2);
  if (info.status == Status::ok) feed_back();
  return info;
}

statespace::UpdateInfo LooselyCoupledEkf::update_velocity(const Eigen::Vector3d& v_antenna_n,
                                                          const Eigen::Matrix3d& R_ned_m2_s2) {
  const NavState& s = mech_.state();
  const Eigen::Vector3d rot_n = s.q_nb.toRotationMatrix() * omega_ib_b_.cross(lever_arm_b_);
  const Eigen::Vector3d z = s.v_n + rot_n - v_antenna_n;
  Eigen::Matrix<double, 3, Eigen::Dynamic> H = Eigen::MatrixXd::Zero(3, state_dim());
  H.block<3, 3>(0, 3).setIdentity();
  H.block<3, 3>(0, 6) = skew(rot_n);
  const statespace::UpdateInfo info = kf_.update(z, H, R_ned_m2_s2);
  if (info.status == Status::ok) feed_back();
  return info;
}

void LooselyCoupledEkf::feed_back() {
  // True = estimated − error; C_nb = exp([ψ]×) Ĉ_nb.
  const NavState s = mech_.state();
  const Eigen::VectorXd& x = kf_.x();
  NavState c = s;
  c.position = ned_to_geodetic(-x.segment<3>(0), s.position);
  c.v_n = s.v_n - x.segment<3>(3);
  c.q_nb = (rotation_quaternion(x.segment<3>(6)) * s.q_nb).normalized();
  mech_.set_state(c);
  kf_.x().head(nav_states).setZero();
}

}  // namespace latent::nav
