#pragma once
// Loosely coupled INS/GNSS, closed-loop error-state EKF (MATHS 6; docs/navigation.md "Filter").
//
// Error state, estimated − true: δr (NED, m), δv (NED, m/s), ψ (attitude, rad: Ĉ_nb = (I −
// [ψ]×)C_nb), then the sensor-error states built from the per-axis models by statespace::augment
// (MATHS 1.3: RW, GM/AR1, DR, RC become states; WN becomes white process noise on its channel).
// Dynamics (Titterton & Weston, Groves §14.2, the small position-dependent Coriolis terms dropped):
//   δṙ = δv
//   δv̇ = [f^n×] ψ − [(2ω_ie + ω_en)×] δv + (2γ/(R+h)) δr_D e_D + C_nb e_a
//   ψ̇ = −[ω_in×] ψ + ∂ω_in/∂(δr_N, δv) − C_nb e_g
// discretised per IMU step as Φ = I + FΔt + ½(FΔt)², Q = ½(Φ G Qc Gᵀ Φᵀ + G Qc Gᵀ)Δt.
// P⁻ = Φ(P + ½Δt GQcGᵀ)Φᵀ + ½Δt GQcGᵀ is computed block-wise (docs/navigation.md "Covariance
// propagation"): F's sensor block is block-diagonal per channel and nothing feeds back from the
// navigation states into the sensor states, so the product costs O(9·n_s²) instead of
// O((9+n_s)³) per step, with the same Φ and Q (no decimation; checked against the dense product
// in LooselyCoupledEkf.BlockPropagationEqualsTheDenseProduct).
// The mechanisation runs on increments corrected by the current sensor-error estimate; after each
// GNSS update δr, δv, ψ are fed back into it and reset to zero (the sensor states are kept: they
// are the estimate the corrections use). Updates are Joseph-form (statespace::KalmanFilter).
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "latent/core/status.hpp"
#include "latent/nav/mechanisation.hpp"
#include "latent/process/model.hpp"
#include "latent/statespace/kalman_filter.hpp"

namespace latent::nav {

// The model the filter runs for one channel (docs/navigation.md "Sensor states"): a GM or AR1
// component whose correlation time is below one sample at the model's rate (φ < e⁻¹) becomes
// white noise with the same long-run variance — GM: σ²(1+φ)/(1−φ), AR1: σ²/(1−φ)² per sample —
// added to the model's WN (or a new WN). Such a state would decay within one IMU step, where the
// step's second-order Φ and trapezoidal Q are wrong (at βΔt = 1.8, Φ = 0.84 for e^{−1.8} = 0.16)
// and what the mechanisation integrates is its long-run variance. Other components are kept.
// `folded` (if given) receives the folded components' text.
process::Model filter_channel_model(const process::Model& m,
                                    std::vector<std::string>* folded = nullptr);

struct LooselyCoupledOptions {
  // Sensor-error models per body axis x, y, z, with values (per-sample at their rate_hz, signal
  // unit rad/s for the gyros and m/s² for the accelerometers). Empty = no error modelled for that
  // sensor; otherwise exactly 3 (InvalidArgument names the count). The filter runs
  // filter_channel_model() of each.
  std::vector<process::Model> gyro_models;
  std::vector<process::Model> accel_models;
  Eigen::Vector3d lever_arm_b = Eigen::Vector3d::Zero();  // IMU → GNSS antenna, body frame [m]
  // Initial 1σ of the navigation errors (NED m, NED m/s, rad about N, E, D).
  Eigen::Vector3d position_sigma_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_sigma_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d attitude_sigma_rad = Eigen::Vector3d::Zero();
  MechanisationOptions mechanisation;
  // Propagate P with the dense (9+n_s)³ products instead of the block-wise ones: the same Φ and
  // Q, for the test and the benchmark that compare the two.
  bool dense_propagation = false;
};

class LooselyCoupledEkf {
 public:
  static constexpr Eigen::Index nav_states = 9;

  LooselyCoupledEkf(const NavState& initial, const LooselyCoupledOptions& options);

  // One IMU interval (raw increments): mechanisation on the corrected increments, covariance
  // propagation.
  void predict(const ImuIncrement& raw);
  // GNSS antenna position with its NED covariance [m²]: Joseph update, feedback, reset.
  statespace::UpdateInfo update_position(const Geodetic& antenna, const Eigen::Matrix3d& R_ned_m2);
  // GNSS antenna velocity (NED) with its covariance [m²/s²]: z = predicted − measured =
  // δv + [(C_nb(ω_ib^b × l^b))×] ψ + v, with ω_ib^b the last corrected gyro rate (the gyro-error
  // and Earth-rate lever-arm terms, O(|e_g|·|l|) and O(Ω·|l|) = 1e-4 m/s per m, are dropped).
  statespace::UpdateInfo update_velocity(const Eigen::Vector3d& v_antenna_n,
                                         const Eigen::Matrix3d& R_ned_m2_s2);

  const NavState& state() const { return mech_.state(); }
  const Eigen::MatrixXd& P() const { return kf_.P(); }
  Eigen::Index state_dim() const { return kf_.P().rows(); }
  // Current sensor-error estimate per channel: gyro x, y, z [rad/s], accel x, y, z [m/s²].
  Eigen::Matrix<double, 6, 1> sensor_error_estimate() const;
  // Its covariance (6×6), from the sensor states' covariance.
  Eigen::Matrix<double, 6, 6> sensor_error_covariance() const;

 private:
  Mechanisation mech_;
  statespace::KalmanFilter<Eigen::Dynamic, 3> kf_;
  Eigen::Vector3d lever_arm_b_;
  Eigen::Vector3d omega_ib_b_ = Eigen::Vector3d::Zero();  // last corrected gyro rate [rad/s]
  Eigen::Index ns_ = 0;                                   // sensor states
  Eigen::MatrixXd M_;               // 6 × ns: sensor states → channel errors
  Eigen::MatrixXd F_ss_;            // ns × ns
  Eigen::MatrixXd G_;               // (9+ns) × q, nav rows rewritten each step
  Eigen::MatrixXd G_sensor_white_;  // 6 × q: the channels' white noise columns
  Eigen::MatrixXd Qc_;              // q × q
  bool dense_ = false;
  // Block-wise propagation: the constant parts of G Qc Gᵀ, and Φ_ss for the last Δt (a vector
  // when F_ss is diagonal, the usual case: RW, GM, RC; a matrix with DR's 2×2 blocks).
  Eigen::Matrix<double, 6, 6> W_ = Eigen::Matrix<double, 6, 6>::Zero();  // G_w Qc G_wᵀ
  Eigen::MatrixXd X_;                                                    // 6 × ns: G_w Qc G_sᵀ
  Eigen::MatrixXd Qss_;                                                  // ns × ns: G_s Qc G_sᵀ
  bool ss_diagonal_ = true;
  Eigen::VectorXd phi_ss_diag_;  // Φ_ss when diagonal
  Eigen::MatrixXd Phi_ss_;       // Φ_ss otherwise
  double Phi_ss_dt_ = 0.0;
  Eigen::MatrixXd C_, Pc_, U_;  // work space, 9 × ns

  void predict_dense(const Eigen::Matrix<double, 9, 9>& A, const Eigen::Matrix<double, 9, 6>& B,
                     double dt);
  void predict_blocks(const Eigen::Matrix<double, 9, 9>& A, const Eigen::Matrix3d& C_nb, double dt);
  void update_phi_ss(double dt);

  // After an update: δr, δv, ψ into the mechanisation, then reset.
  void feed_back();
};

}  // namespace latent::nav
