#include "latent/statespace/kalman_filter.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "latent/core/error.hpp"

namespace latent::statespace {
namespace {

constexpr double kLog2Pi = 1.8378770664093453;  // ln 2π
// F_∞ below this counts as zero in the exact diffuse filter: P_∞ is O(1) (identity on the diffuse
// states), so rounding leaves entries of order 1e-15 where it should be exactly zero.
constexpr double kDiffuseTol = 1e-9;

Eigen::MatrixXd noise_cov(const DiscreteSystem& s) {
  if (s.Gamma.size() == 0) return s.Q;
  return s.Gamma * s.Q * s.Gamma.transpose();
}

struct Observed {
  Eigen::VectorXd z;
  Eigen::MatrixXd H, R;
};

Observed observed_part(const Eigen::VectorXd& z, const Eigen::MatrixXd& H,
                       const Eigen::MatrixXd& R) {
  std::vector<Eigen::Index> idx;
  for (Eigen::Index i = 0; i < z.size(); ++i)
    if (!std::isnan(z[i])) idx.push_back(i);
  const auto m = static_cast<Eigen::Index>(idx.size());
  Observed o{Eigen::VectorXd(m), Eigen::MatrixXd(m, H.cols()), Eigen::MatrixXd(m, m)};
  for (Eigen::Index a = 0; a < m; ++a) {
    o.z[a] = z[idx[a]];
    o.H.row(a) = H.row(idx[a]);
    for (Eigen::Index b = 0; b < m; ++b) o.R(a, b) = R(idx[a], idx[b]);
  }
  return o;
}

// One step of the exact initial filter (Koopman & Durbin 2000, univariate treatment): z is
// processed component by component; a non-diagonal R is first decorrelated with its Cholesky
// factor. Returns false if an F_* ≤ 0 shows a loss of definiteness.
bool diffuse_update(Observed o, Eigen::VectorXd& x, Eigen::MatrixXd& Pstar, Eigen::MatrixXd& Pinf,
                    double& loglik) {
  const Eigen::Index m = o.z.size();
  if (m == 0) return true;
  if (!o.R.isDiagonal(0.0)) {
    Eigen::LLT<Eigen::MatrixXd> llt(o.R);
    if (llt.info() != Eigen::Success) return false;
    const Eigen::MatrixXd Lr = llt.matrixL();
    o.z = llt.matrixL().solve(o.z);
    o.H = llt.matrixL().solve(o.H);
    for (Eigen::Index i = 0; i < m; ++i) loglik -= std::log(Lr(i, i));  // Jacobian of L⁻¹
    o.R = Eigen::MatrixXd::Identity(m, m);
  }
  for (Eigen::Index i = 0; i < m; ++i) {
    const Eigen::RowVectorXd h = o.H.row(i);
    const double v = o.z[i] - h.dot(x);
    const Eigen::VectorXd Minf = Pinf * h.transpose();
    const Eigen::VectorXd Mstar = Pstar * h.transpose();
    const double Finf = h.dot(Minf);
    const double Fstar = h.dot(Mstar) + o.R(i, i);
    if (Finf > kDiffuseTol) {
      x += Minf * (v / Finf);
      Pstar += Minf * Minf.transpose() * (Fstar / (Finf * Finf)) -
               (Mstar * Minf.transpose() + Minf * Mstar.transpose()) / Finf;
      Pinf -= Minf * Minf.transpose() / Finf;
      loglik += -0.5 * (kLog2Pi + std::log(Finf));
    } else {
      if (!(Fstar > 0.0)) return false;
      x += Mstar * (v / Fstar);
      Pstar -= Mstar * Mstar.transpose() / Fstar;
      loglik += -0.5 * (kLog2Pi + std::log(Fstar) + v * v / Fstar);
    }
    Pstar = 0.5 * (Pstar + Pstar.transpose()).eval();
    Pinf = 0.5 * (Pinf + Pinf.transpose()).eval();
  }
  return true;
}

// Scalar observation, all observed: the Joseph update written for a rank-one gain,
// P⁺ = P − K(Ph)ᵀ − (Ph)Kᵀ + F K Kᵀ (= (I − Kh)P(I − Kh)ᵀ + r K Kᵀ), without temporaries on the
// heap.
struct ScalarWork {
  Eigen::VectorXd Ph, K;
};

bool scalar_update(Eigen::VectorXd& x, Eigen::MatrixXd& P, const Eigen::MatrixXd& H, double r,
                   double z, ScalarWork& w, double& nu, double& F, double& ll) {
  const auto h = H.row(0);
  w.Ph.noalias() = P * h.transpose();
  F = h.dot(w.Ph) + r;
  if (!(F > 0.0)) return false;
  nu = z - h.dot(x);
  w.K = w.Ph / F;
  x.noalias() += w.K * nu;
  P.noalias() -= w.K * w.Ph.transpose();
  P.noalias() -= w.Ph * w.K.transpose();
  P.noalias() += F * w.K * w.K.transpose();
  symmetrise(P);
  ll = -0.5 * (kLog2Pi + std::log(F) + nu * nu / F);
  return true;
}

}  // namespace

FilterResult kalman_filter(const DiscreteModel& model, const Eigen::MatrixXd& Z,
                           const FilterOptions& options, const Eigen::MatrixXd& U) {
  model.validate();
  const Eigen::Index n = model.state_dim();
  const Eigen::Index m = model.obs_dim();
  if (Z.cols() != m)
    throw InvalidArgument(
        fmt::format("kalman_filter: Z has {} columns, expected {} (rows of H)", Z.cols(), m));
  if (U.size() != 0 && (U.rows() != Z.rows() || model.system.B.cols() != U.cols()))
    throw InvalidArgument(
        fmt::format("kalman_filter: U is {}x{}, expected {}x{} (B has {} columns)", U.rows(),
                    U.cols(), Z.rows(), model.system.B.cols(), model.system.B.cols()));
  if (!(options.kappa > 0.0))
    throw InvalidArgument(fmt::format("kalman_filter: kappa = {}, expected > 0", options.kappa));
  const auto T = static_cast<std::size_t>(Z.rows());

  FilterResult res;
  DiscreteSystem sys = model.system;
  Eigen::VectorXd x = model.x0.size() == 0 ? Eigen::VectorXd::Zero(n) : model.x0;
  Eigen::MatrixXd P = model.P0;
  Eigen::MatrixXd Pinf = Eigen::MatrixXd::Zero(n, n);
  int n_diffuse = 0;
  for (std::size_t i = 0; i < model.diffuse.size(); ++i) n_diffuse += model.diffuse[i] ? 1 : 0;
  bool exact = n_diffuse > 0 && options.initialisation == Initialisation::exact_diffuse;
  int burn_in = 0;
  if (n_diffuse > 0 && options.initialisation != Initialisation::known) {
    for (Eigen::Index i = 0; i < n; ++i) {
      if (!model.diffuse[static_cast<std::size_t>(i)]) continue;
      P.row(i).setZero();
      P.col(i).setZero();
      if (exact) {
        Pinf(i, i) = 1.0;
      } else {
        P(i, i) = options.kappa;
      }
    }
    if (!exact) burn_in = options.burn_in >= 0 ? options.burn_in : n_diffuse;
  }

  if (options.store) {
    res.x_pred.reserve(T);
    res.P_pred.reserve(T);
    res.x_filt.reserve(T);
    res.P_filt.reserve(T);
    res.innovation.reserve(T);
    res.S.reserve(T);
    res.nis = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(T), std::nan(""));
  }
  KalmanFilter<> kf(x, P);
  ScalarWork work;
  Eigen::VectorXd nu(m);
  Eigen::MatrixXd Qk = noise_cov(sys);
  Eigen::MatrixXd tmp(n, n);
  Eigen::VectorXd z(m);
  for (std::size_t k = 0; k < T; ++k) {
    if (model.at) {
      model.at(k, sys);
      Qk = noise_cov(sys);
    }
    z = Z.row(static_cast<Eigen::Index>(k)).transpose();
    if (options.store) {
      res.x_pred.push_back(kf.x());
      res.P_pred.push_back(exact ? Eigen::MatrixXd(kf.P() + options.kappa * Pinf) : kf.P());
    }
    nu.setConstant(std::nan(""));
    Eigen::MatrixXd S;
    const bool counted = static_cast<int>(k) >= burn_in;
    int observed = 0;
    for (Eigen::Index i = 0; i < m; ++i) observed += std::isnan(z[i]) ? 0 : 1;
    if (exact) {
      ++res.diffuse_steps;
      Observed o = observed_part(z, sys.H, sys.R);
      for (Eigen::Index i = 0; i < m; ++i)
        if (!std::isnan(z[i])) nu[i] = z[i] - sys.H.row(i).dot(kf.x());
      double ll = 0.0;
      if (!diffuse_update(std::move(o), kf.x(), kf.P(), Pinf, ll)) {
        res.status = Status::not_positive_definite;
        res.message = fmt::format("innovation variance not positive at step {} (diffuse phase)", k);
        return res;
      }
      res.loglik += ll;
      if (observed > 0) {
        ++res.loglik_steps;
        res.observations += observed;
      }
      if (Pinf.cwiseAbs().maxCoeff() <= kDiffuseTol) {
        exact = false;  // every diffuse direction has been resolved
        Pinf.setZero();
      }
    } else if (observed == 1 && m == 1) {
      double v = 0, F = 0, ll = 0;
      if (!scalar_update(kf.x(), kf.P(), sys.H, sys.R(0, 0), z[0], work, v, F, ll)) {
        res.status = Status::not_positive_definite;
        res.message = fmt::format("innovation variance S = {} not positive at step {}", F, k);
        return res;
      }
      nu[0] = v;
      if (counted) {
        res.loglik += ll;
        ++res.loglik_steps;
        ++res.observations;
      }
      if (options.store) {
        S = Eigen::MatrixXd::Constant(1, 1, F);
        res.nis[static_cast<Eigen::Index>(k)] = v * v / F;
      }
    } else if (observed > 0) {
      const UpdateInfo info = kf.update(z, sys.H, sys.R);
      if (info.status != Status::ok) {
        res.status = info.status;
        res.message = fmt::format("innovation covariance S not positive definite at step {}", k);
        return res;
      }
      for (Eigen::Index i = 0, a = 0; i < m; ++i)
        if (!std::isnan(z[i])) nu[i] = kf.innovation()[a++];
      S = kf.innovation_covariance();
      if (counted) {
        res.loglik += info.loglik;
        ++res.loglik_steps;
        res.observations += observed;
      }
      if (options.store) res.nis[static_cast<Eigen::Index>(k)] = info.nis;
    }
    if (options.store) {
      res.x_filt.push_back(kf.x());
      res.P_filt.push_back(exact ? Eigen::MatrixXd(kf.P() + options.kappa * Pinf) : kf.P());
      res.innovation.push_back(nu);
      res.S.push_back(std::move(S));
      if (model.at || k == 0) res.Phi.push_back(sys.Phi);
    }
    if (!std::isfinite(kf.x().sum() + kf.P().sum())) {
      res.status = Status::numerical_failure;
      res.message = fmt::format("non-finite state or covariance at step {}", k);
      return res;
    }
    // Predict to k+1 (also after the last observation, harmless, keeps the loop uniform).
    if (k + 1 < T) {
      kf.x() = sys.Phi * kf.x();
      tmp.noalias() = sys.Phi * kf.P();
      kf.P().noalias() = tmp * sys.Phi.transpose();
      kf.P() += Qk;
      symmetrise(kf.P());
      if (U.size() != 0) kf.x() += sys.B * U.row(static_cast<Eigen::Index>(k)).transpose();
      if (exact) Pinf = sys.Phi * Pinf * sys.Phi.transpose();
    }
  }
  return res;
}

}  // namespace latent::statespace
