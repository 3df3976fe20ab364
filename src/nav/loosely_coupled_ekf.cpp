#include "latent/nav/loosely_coupled_ekf.hpp"

#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "latent/core/error.hpp"
#include "latent/nav/attitude.hpp"
#include "latent/process/conversions.hpp"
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

process::Model filter_channel_model(const process::Model& m, std::vector<std::string>* folded) {
  const double f = m.rate_hz();
  double white = 0.0;  // long-run variance per sample of the folded components
  process::Model out;
  std::optional<std::size_t> wn;
  for (std::size_t k = 0; k < m.size(); ++k) {
    const auto& c = m[k];
    if (const auto w = process::white_equivalent(c)) {
      white += w->variance;
      if (folded) folded->push_back(c.to_string());
      continue;
    }
    if (c.code() == "WN") wn = out.size();
    out.add(c.clone());
  }
  if (white > 0.0) {
    if (wn) {
      Eigen::VectorXd v = out[*wn].values();
      v(0) += white;
      out[*wn].set_values(v);
    } else {
      process::Model w = process::Model::parse("WN(sigma2=1)");
      w.set_values(Eigen::VectorXd::Constant(1, white));
      out.add(w[0].clone());
    }
  }
  out.set_rate_hz(f);
  return out;
}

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
    errors.push_back({filter_channel_model(o.gyro_models[a]), static_cast<Eigen::Index>(a)});
  for (std::size_t a = 0; a < o.accel_models.size(); ++a)
    errors.push_back({filter_channel_model(o.accel_models[a]), static_cast<Eigen::Index>(3 + a)});
  const statespace::Augmented aug = statespace::augment(base, errors);
  const auto& s = aug.model.system;
  ns_ = s.F.rows() - 6;
  const Eigen::Index q = s.G.cols();
  M_ = s.F.block(0, 6, 6, ns_);
  F_ss_ = s.F.bottomRightCorner(ns_, ns_);
  Qc_ = s.Qc;
  G_sensor_white_ = s.G.topRows(6);
  dense_ = o.dense_propagation;
  W_ = G_sensor_white_ * Qc_ * G_sensor_white_.transpose();
  X_ = G_sensor_white_ * Qc_ * s.G.bottomRows(ns_).transpose();
  Qss_ = s.G.bottomRows(ns_) * Qc_ * s.G.bottomRows(ns_).transpose();
  ss_diagonal_ = F_ss_.isDiagonal(0.0);
  C_ = Eigen::MatrixXd::Zero(nav_states, ns_);
  Pc_.resize(nav_states, ns_);
  U_.resize(nav_states, ns_);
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
  Eigen::Matrix<double, 9, 9> A = Eigen::Matrix<double, 9, 9>::Zero();
  A.block<3, 3>(0, 3).setIdentity();
  A.block<3, 3>(3, 6) = skew(f_n);
  A.block<3, 3>(3, 3) = -skew(2.0 * w_ie + w_en);
  A(5, 2) += 2.0 * normal_gravity(p.lat_rad, p.h_m) / (std::sqrt(rn * re));
  A.block<3, 3>(6, 6) = -skew(w_ie + w_en);
  A(6, 4) = 1.0 / re;
  A(7, 3) = -1.0 / rn;
  A(8, 4) = -std::tan(p.lat_rad) / re;
  A(6, 0) = -wgs84::omega_ie_rad_s * std::sin(p.lat_rad) / rn;
  A(8, 0) = -wgs84::omega_ie_rad_s * std::cos(p.lat_rad) / rn;
  if (dense_) {
    // Channel errors enter through C_nb: accelerometers into δv̇, gyroscopes into ψ̇ (negated).
    Eigen::Matrix<double, 9, 6> B = Eigen::Matrix<double, 9, 6>::Zero();
    B.block<3, 3>(3, 3) = C;
    B.block<3, 3>(6, 0) = -C;
    predict_dense(A, B, dt);
  } else {
    predict_blocks(A, C, dt);
  }
  // The mechanisation already used the sensor-error estimate: the navigation errors' mean stays 0.
  kf_.x().head(nav_states).setZero();
}

void LooselyCoupledEkf::predict_dense(const Eigen::Matrix<double, 9, 9>& A,
                                      const Eigen::Matrix<double, 9, 6>& B, double dt) {
  const Eigen::Index n = state_dim();
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(n, n);
  F.topLeftCorner(nav_states, nav_states) = A;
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
}

void LooselyCoupledEkf::update_phi_ss(double dt) {
  if (dt == Phi_ss_dt_) return;
  Phi_ss_dt_ = dt;
  if (ss_diagonal_) {
    const Eigen::ArrayXd sdt = F_ss_.diagonal().array() * dt;
    phi_ss_diag_ = (1.0 + sdt + 0.5 * sdt * sdt).matrix();
  } else {
    const Eigen::MatrixXd Sdt = F_ss_ * dt;
    Phi_ss_ = Eigen::MatrixXd::Identity(ns_, ns_) + Sdt + 0.5 * Sdt * Sdt;
  }
}

// Φ = [[Φ_a, Φ_c], [0, Φ_s]] with Φ_a = I + AΔt + ½(AΔt)², Φ_c = CΔt + ½(AC + CS)Δt²,
// Φ_s = I + SΔt + ½(SΔt)² (C = B M: the channels' errors through C_nb; S = F_ss). With
// P̃ = P + ½Δt GQcGᵀ:  P⁻_nn = (Φ_a P̃_nn + Φ_c P̃_sn) Φ_aᵀ + U Φ_cᵀ,  U = Φ_a P̃_ns + Φ_c P̃_ss,
// P⁻_ns = U Φ_sᵀ,  P⁻_ss = Φ_s P̃_ss Φ_sᵀ;  then + ½Δt GQcGᵀ again.
void LooselyCoupledEkf::predict_blocks(const Eigen::Matrix<double, 9, 9>& A,
                                       const Eigen::Matrix3d& C_nb, double dt) {
  using Mat9 = Eigen::Matrix<double, 9, 9>;
  Eigen::MatrixXd& P = kf_.P();
  const double h = 0.5 * dt;
  const Mat9 Adt = A * dt;
  const Mat9 Pa = Mat9::Identity() + Adt + 0.5 * Adt * Adt;
  // G Qc Gᵀ's navigation block B W Bᵀ with B = [0; C_nb E_a; −C_nb E_g].
  Mat9 Gnn = Mat9::Zero();
  Gnn.block<3, 3>(3, 3) = C_nb * W_.block<3, 3>(3, 3) * C_nb.transpose();
  Gnn.block<3, 3>(6, 6) = C_nb * W_.block<3, 3>(0, 0) * C_nb.transpose();
  Gnn.block<3, 3>(3, 6) = -C_nb * W_.block<3, 3>(3, 0) * C_nb.transpose();
  Gnn.block<3, 3>(6, 3) = Gnn.block<3, 3>(3, 6).transpose();
  if (ns_ == 0) {
    const Mat9 Pt = P + h * Gnn;
    P.noalias() = Pa * Pt * Pa.transpose();
    P += h * Gnn;
    statespace::symmetrise(P);
    return;
  }
  update_phi_ss(dt);
  auto Pnn = P.topLeftCorner(nav_states, nav_states);
  auto Pns = P.topRightCorner(nav_states, ns_);
  auto Pss = P.bottomRightCorner(ns_, ns_);
  // C and the cross block of G Qc Gᵀ, B X (rows 0–2 are zero in both).
  C_.middleRows(3, 3).noalias() = C_nb * M_.bottomRows(3);
  C_.bottomRows(3).noalias() = -C_nb * M_.topRows(3);
  Pc_.noalias() = A * C_;
  if (ss_diagonal_)
    Pc_.noalias() += C_ * F_ss_.diagonal().asDiagonal();
  else
    Pc_.noalias() += C_ * F_ss_;
  Pc_ = dt * C_ + (0.5 * dt * dt) * Pc_;
  Pnn += h * Gnn;
  Pns.middleRows(3, 3).noalias() += h * C_nb * X_.bottomRows(3);
  Pns.bottomRows(3).noalias() -= h * C_nb * X_.topRows(3);
  Pss += h * Qss_;

  U_.noalias() = Pa * Pns;
  U_.noalias() += Pc_ * Pss;
  Mat9 V = Pa * Pnn;
  V.noalias() += Pc_ * Pns.transpose();
  Mat9 Nnn = V * Pa.transpose();
  Nnn.noalias() += U_ * Pc_.transpose();
  Pnn = Nnn + h * Gnn;
  auto xs = kf_.x().tail(ns_);
  if (ss_diagonal_) {
    Pns.noalias() = U_ * phi_ss_diag_.asDiagonal();
    Pss = (phi_ss_diag_ * phi_ss_diag_.transpose()).cwiseProduct(Pss);
    xs = phi_ss_diag_.cwiseProduct(xs);
  } else {
    Pns.noalias() = U_ * Phi_ss_.transpose();
    const Eigen::MatrixXd T = Phi_ss_ * Pss;
    Pss.noalias() = T * Phi_ss_.transpose();
    xs = Phi_ss_ * xs;
  }
  Pns.middleRows(3, 3).noalias() += h * C_nb * X_.bottomRows(3);
  Pns.bottomRows(3).noalias() -= h * C_nb * X_.topRows(3);
  Pss += h * Qss_;
  P.bottomLeftCorner(ns_, nav_states) = Pns.transpose();
  statespace::symmetrise(P);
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
