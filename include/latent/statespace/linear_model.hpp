#pragma once
// Linear state-space models (MATHS 5.1), continuous and discrete, optionally time-varying through
// callables. Conventions: z_k = H x_k + v_k is observed at steps k = 0..T−1; x_0 ~ N(x0, P0) is the
// state at the first observation; x_{k+1} = Φ x_k + Γ w_k + B u_k.
#include <cstddef>
#include <functional>
#include <vector>

#include <Eigen/Core>

namespace latent::statespace {

// One step of a discrete model. Empty Gamma means identity (Q is then n×n); empty B means no input.
struct DiscreteSystem {
  Eigen::MatrixXd Phi;    // n×n transition
  Eigen::MatrixXd Gamma;  // n×q noise gain (empty = I_n)
  Eigen::MatrixXd Q;      // q×q Cov(w_k)
  Eigen::MatrixXd B;      // n×p input gain (empty = no input)
  Eigen::MatrixXd H;      // m×n observation
  Eigen::MatrixXd R;      // m×m Cov(v_k)
};

struct DiscreteModel {
  DiscreteSystem system;      // used at every step unless `at` is set
  Eigen::VectorXd x0;         // mean of x_0 (zeros if empty)
  Eigen::MatrixXd P0;         // Cov(x_0) for the non-diffuse part
  std::vector<bool> diffuse;  // per state: diffuse prior (empty = none diffuse)
  // Time variation: if set, called with step k before the update of z_k and the prediction to k+1;
  // it overwrites the matrices of `s` (which holds the previous step's values).
  std::function<void(std::size_t k, DiscreteSystem& s)> at;

  Eigen::Index state_dim() const { return system.Phi.rows(); }
  Eigen::Index obs_dim() const { return system.H.rows(); }
  // Throws InvalidArgument naming the first matrix with a wrong shape or a non-finite entry, or the
  // first of Q, R, P0 that is not symmetric positive semi-definite (covariance_check.hpp).
  void validate() const;
};

// ẋ = F x + G w + L u, E[w wᵀ] = Qc δ(t − s); z_k = H x(t_k) + v_k with Cov(v_k) = R.
struct ContinuousSystem {
  Eigen::MatrixXd F;   // n×n
  Eigen::MatrixXd G;   // n×q (empty = I_n)
  Eigen::MatrixXd Qc;  // q×q power spectral density of w
  Eigen::MatrixXd L;   // n×p input gain (empty = no input); inputs held constant over a step
  Eigen::MatrixXd H;   // m×n
  Eigen::MatrixXd R;   // m×m (discrete measurement noise covariance)
};

struct ContinuousModel {
  ContinuousSystem system;
  Eigen::VectorXd x0;
  Eigen::MatrixXd P0;
  std::vector<bool> diffuse;
  // Time variation: if set, returns the system at time t [s] (used at the start of each step).
  std::function<ContinuousSystem(double t)> at;

  Eigen::Index state_dim() const { return system.F.rows(); }
};

// Companion form of x^(n) + a_{n−1} x^(n−1) + … + a_0 x = w (MATHS 5.1): F has ones on the
// superdiagonal and last row −a_0 … −a_{n−1}; G = e_n. `a` = (a_0, …, a_{n−1}).
ContinuousSystem companion_form(const Eigen::VectorXd& a, double qc = 1.0);

}  // namespace latent::statespace
