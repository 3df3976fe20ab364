#pragma once
// Kalman filter (MATHS 5.3): one step type templated on the state dimension N and the observation
// dimension M (Eigen::Dynamic by default, fixed sizes when known at compile time), and a batch
// filter over a whole series with likelihood, innovations and NIS.
//
// Numerics: Joseph-form update, symmetrised covariances, Cholesky solves of S (never an explicit
// inverse); missing components (NaN) are skipped component-wise; loss of definiteness of S is a
// Status, not an exception.
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "latent/core/status.hpp"
#include "latent/statespace/linear_model.hpp"

namespace latent::statespace {

// P ← ½(P + Pᵀ) in place, without a temporary.
template <typename Derived>
void symmetrise(Eigen::MatrixBase<Derived>& P) {
  for (Eigen::Index j = 0; j < P.cols(); ++j)
    for (Eigen::Index i = j + 1; i < P.rows(); ++i) P(i, j) = P(j, i) = 0.5 * (P(i, j) + P(j, i));
}

struct UpdateInfo {
  Status status = Status::ok;  // not_positive_definite if S (innovation covariance) is not SPD
  int observed = 0;            // number of observed (non-NaN) components used
  double nis = 0.0;            // νᵀ S⁻¹ ν (MATHS 5.3), ~ χ²_observed under the model
  double log_det_S = 0.0;      // ln |S|
  double loglik = 0.0;         // −½ (m ln 2π + ln|S| + νᵀS⁻¹ν); 0 when nothing observed
};

// GCC 12 reports a false -Warray-bounds inside Eigen's vectorised copies of 1×1 fixed-size
// matrices (SSE loads of a 16-byte packet from an 8-byte object that Eigen never reads past);
// silenced for this class only so that release builds with -Werror accept KalmanFilter<N, 1>.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Warray-bounds"
#endif
template <int N = Eigen::Dynamic, int M = Eigen::Dynamic>
class KalmanFilter {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;
  using Matrix = Eigen::Matrix<double, N, N>;
  using ObsVector = Eigen::Matrix<double, M, 1>;
  using ObsMatrix = Eigen::Matrix<double, M, N>;
  using ObsCov = Eigen::Matrix<double, M, M>;
  using Gain = Eigen::Matrix<double, N, M>;
  // Observed subsets: at most M rows, stored without heap allocation when M is fixed.
  using SubVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, M, 1>;
  using SubCov = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, M, M>;
  using SubObs = Eigen::Matrix<double, Eigen::Dynamic, N,
                               (M == 1 && N != 1) ? Eigen::RowMajor : Eigen::ColMajor, M, N>;

  KalmanFilter() = default;
  KalmanFilter(const Vector& x0, const Matrix& P0) : x_(x0), P_(P0) {}

  const Vector& x() const { return x_; }
  const Matrix& P() const { return P_; }
  Vector& x() { return x_; }
  Matrix& P() { return P_; }

  // x⁻ = Φx⁺, P⁻ = ΦP⁺Φᵀ + Q (Q already mapped through Γ).
  template <typename DPhi, typename DQ>
  void predict(const Eigen::MatrixBase<DPhi>& Phi, const Eigen::MatrixBase<DQ>& Q) {
    x_ = Phi * x_;
    tmp_.noalias() = Phi * P_;
    P_.noalias() = tmp_ * Phi.transpose();
    P_ += Q;
    symmetrise(P_);
  }

  // Update with z (any NaN component is skipped). Joseph form, Cholesky of S.
  UpdateInfo update(const ObsVector& z, const ObsMatrix& H, const ObsCov& R) {
    bool all = true;
    for (Eigen::Index i = 0; i < z.size(); ++i) all = all && !std::isnan(z[i]);
    if (all) return update_observed(z, H, R);
    // Component-wise missing data: reduce to the observed rows (dynamic sizes).
    Eigen::Index m = 0;
    for (Eigen::Index i = 0; i < z.size(); ++i) m += std::isnan(z[i]) ? 0 : 1;
    if (m == 0) return {};
    std::vector<Eigen::Index> idx;
    idx.reserve(static_cast<std::size_t>(m));
    for (Eigen::Index i = 0; i < z.size(); ++i)
      if (!std::isnan(z[i])) idx.push_back(i);
    SubVector zo(m);
    SubObs Ho(m, H.cols());
    SubCov Ro(m, m);
    for (Eigen::Index a = 0; a < m; ++a) {
      zo[a] = z[idx[a]];
      Ho.row(a) = H.row(idx[a]);
      for (Eigen::Index b = 0; b < m; ++b) Ro(a, b) = R(idx[a], idx[b]);
    }
    return update_observed(zo, Ho, Ro);
  }

  // Innovation and its covariance from the last successful update (observed components only).
  const SubVector& innovation() const { return nu_; }
  const SubCov& innovation_covariance() const { return S_; }

 private:
  // All components of z observed; fixed sizes flow through when ZV/HM/RM are fixed-size.
  template <typename ZV, typename HM, typename RM>
  UpdateInfo update_observed(const ZV& z, const HM& H, const RM& R) {
    constexpr int Mz = ZV::RowsAtCompileTime;
    using SType = Eigen::Matrix<double, Mz, Mz>;
    using GainType = Eigen::Matrix<double, N, Mz>;
    UpdateInfo info;
    info.observed = static_cast<int>(z.size());
    const Eigen::Matrix<double, Mz, 1> nu = z - H * x_;
    const Eigen::Matrix<double, Mz, N> HP = H * P_;
    SType S = HP * H.transpose() + R;
    GainType K;
    double log_det = 0.0;
    if constexpr (Mz == 1) {
      // Scalar innovation: plain division (also avoids a GCC 12 -Warray-bounds false positive
      // on Eigen's 1×1 LLT).
      const double s = S(0, 0);
      if (!(s > 0.0)) {
        info.status = Status::not_positive_definite;
        return info;
      }
      K = HP.transpose() / s;
      log_det = std::log(s);
      info.nis = nu(0) * nu(0) / s;
    } else {
      symmetrise(S);
      Eigen::LLT<SType> llt(S);
      if (llt.info() != Eigen::Success || !(S.diagonal().array() > 0.0).all()) {
        info.status = Status::not_positive_definite;
        return info;
      }
      // K = P Hᵀ S⁻¹ = (S⁻¹ H P)ᵀ since P and S are symmetric (MATHS 5.3).
      K = llt.solve(HP).transpose();
      const auto& Lm = llt.matrixLLT();
      for (Eigen::Index i = 0; i < Lm.rows(); ++i) log_det += 2.0 * std::log(Lm(i, i));
      info.nis = llt.matrixL().solve(nu).squaredNorm();
    }
    x_ += K * nu;
    // Joseph form P⁺ = (I − KH)P⁻(I − KH)ᵀ + KRKᵀ keeps P⁺ symmetric positive semi-definite.
    const Matrix IKH = Matrix::Identity(x_.size(), x_.size()) - K * H;
    tmp_.noalias() = IKH * P_;
    P_.noalias() = tmp_ * IKH.transpose();
    P_.noalias() += K * R * K.transpose();
    symmetrise(P_);
    info.log_det_S = log_det;
    info.loglik = -0.5 * (static_cast<double>(nu.size()) * std::log(2.0 * std::numbers::pi) +
                          log_det + info.nis);
    nu_ = nu;
    S_ = S;
    return info;
  }

  Vector x_;
  Matrix P_;
  Matrix tmp_;
  SubVector nu_;
  SubCov S_;
};

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

// How the initial state enters the likelihood (MATHS 5.3).
enum class Initialisation {
  known,                // x_0 ~ N(x0, P0) as given; every observation counts
  approximate_diffuse,  // diffuse states get P0 = κ I; the first `burn_in` steps are left out
  exact_diffuse,        // Koopman–Durbin exact initial filter (univariate treatment of z)
};

struct FilterOptions {
  Initialisation initialisation = Initialisation::exact_diffuse;  // used only if a state is diffuse
  double kappa = 1e6;  // κ of the approximate diffuse prior (statsmodels' default 1e6)
  int burn_in = -1;  // steps left out of the likelihood (approximate diffuse); −1 = #diffuse states
  bool store = true;  // keep per-step states and covariances (off for likelihood-only passes)
};

struct FilterResult {
  Status status = Status::ok;
  std::string message;
  double loglik = 0.0;    // prediction-error decomposition over the counted steps
  int loglik_steps = 0;   // steps with ≥ 1 observed component that entered the likelihood
  int observations = 0;   // observed scalar components that entered the likelihood
  int diffuse_steps = 0;  // steps processed by the exact diffuse filter
  // Per step k (if options.store): predicted x⁻_k, P⁻_k (before z_k), filtered x⁺_k, P⁺_k, the
  // innovation ν_k (NaN where missing), S_k (observed part) and NIS (NaN if nothing observed or
  // in the diffuse phase). During the exact diffuse phase P stores P_* + κ P_∞.
  std::vector<Eigen::VectorXd> x_pred, x_filt, innovation;
  std::vector<Eigen::MatrixXd> P_pred, P_filt, S;
  Eigen::VectorXd nis;
  std::vector<Eigen::MatrixXd> Phi;  // Φ_k used from k to k+1 (one entry if time-invariant)
};

// Batch filter over Z (T×m, NaN = missing) with optional inputs U (T×p, row k drives k→k+1).
// Throws InvalidArgument for shape errors.
FilterResult kalman_filter(const DiscreteModel& model, const Eigen::MatrixXd& Z,
                           const FilterOptions& options = {}, const Eigen::MatrixXd& U = {});

}  // namespace latent::statespace
