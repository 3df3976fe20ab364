#include "latent/statespace/discretise.hpp"

#include <cmath>

#include <fmt/format.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "latent/core/error.hpp"
#include "latent/statespace/covariance_check.hpp"

namespace latent::statespace {

Discretised discretise(const Eigen::MatrixXd& F, const Eigen::MatrixXd& G_in,
                       const Eigen::MatrixXd& Qc, double dt, const DiscretisationOptions& options,
                       const Eigen::MatrixXd& L) {
  const Eigen::Index n = F.rows();
  if (n == 0 || F.cols() != n)
    throw InvalidArgument(fmt::format("discretise: F is {}x{}, expected a non-empty square matrix",
                                      F.rows(), F.cols()));
  const Eigen::MatrixXd G = G_in.size() == 0 ? Eigen::MatrixXd::Identity(n, n) : G_in;
  if (G.rows() != n)
    throw InvalidArgument(fmt::format("discretise: G has {} rows, expected {}", G.rows(), n));
  if (Qc.rows() != G.cols() || Qc.cols() != G.cols())
    throw InvalidArgument(fmt::format("discretise: Qc is {}x{}, expected {}x{}", Qc.rows(),
                                      Qc.cols(), G.cols(), G.cols()));
  if (L.size() != 0 && L.rows() != n)
    throw InvalidArgument(fmt::format("discretise: L has {} rows, expected {}", L.rows(), n));
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw InvalidArgument(fmt::format("discretise: dt = {}, expected a finite value > 0", dt));
  if (!F.allFinite() || !G.allFinite() || !Qc.allFinite())
    throw InvalidArgument("discretise: F, G or Qc has a non-finite entry");
  check_covariance(Qc, "Qc", "discretise");
  if (options.method == DiscretisationMethod::taylor && options.taylor_order < 1)
    throw InvalidArgument(
        fmt::format("discretise: taylor_order = {}, expected ≥ 1", options.taylor_order));

  const Eigen::MatrixXd W = G * Qc * G.transpose();
  Discretised out;
  if (options.method == DiscretisationMethod::van_loan) {
    // MATHS 5.2: M = [[−F, G Qc Gᵀ], [0, Fᵀ]] Δt, E = e^M, Φ = E₂₂ᵀ, Q = Φ E₁₂.
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    M.topLeftCorner(n, n) = -F * dt;
    M.topRightCorner(n, n) = W * dt;
    M.bottomRightCorner(n, n) = F.transpose() * dt;
    const Eigen::MatrixXd E = M.exp();
    out.Phi = E.bottomRightCorner(n, n).transpose();
    out.Q = out.Phi * E.topRightCorner(n, n);
    out.Q = 0.5 * (out.Q + out.Q.transpose()).eval();
    if (L.size() != 0) {
      // e^{[[F, L], [0, 0]]Δt} has ∫_0^Δt e^{Fs} ds L in its upper-right block.
      const Eigen::Index p = L.cols();
      Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + p, n + p);
      A.topLeftCorner(n, n) = F * dt;
      A.topRightCorner(n, p) = L * dt;
      out.B = A.exp().topRightCorner(n, p);
    }
    return out;
  }
  // Taylor of order k: Φ = Σ_{i≤k} (FΔt)^i/i!; Q = ∫ e^{Fs} W e^{Fᵀs} ds with both exponentials
  // truncated so that the total power of Δt is ≤ k: Σ_{i+j+1≤k} Fⁱ W Fᵀʲ Δt^{i+j+1}/(i! j!
  // (i+j+1)).
  const int k = options.taylor_order;
  std::vector<Eigen::MatrixXd> Fi(static_cast<std::size_t>(k + 1));
  std::vector<double> fact(static_cast<std::size_t>(k + 1), 1.0);
  Fi[0] = Eigen::MatrixXd::Identity(n, n);
  for (int i = 1; i <= k; ++i) {
    Fi[i] = Fi[i - 1] * F;
    fact[i] = fact[i - 1] * i;
  }
  out.Phi = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i <= k; ++i) out.Phi += Fi[i] * std::pow(dt, i) / fact[i];
  out.Q = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < k; ++i)
    for (int j = 0; i + j < k; ++j)
      out.Q += Fi[i] * W * Fi[j].transpose() * std::pow(dt, i + j + 1) /
               (fact[i] * fact[j] * (i + j + 1));
  out.Q = 0.5 * (out.Q + out.Q.transpose()).eval();
  if (L.size() != 0) {
    out.B = Eigen::MatrixXd::Zero(n, L.cols());
    for (int i = 0; i < k; ++i) out.B += Fi[i] * L * std::pow(dt, i + 1) / fact[i + 1];
  }
  return out;
}

DiscreteModel discretise(const ContinuousModel& model, double dt,
                         const DiscretisationOptions& options, double t0) {
  const ContinuousSystem s0 = model.at ? model.at(t0) : model.system;
  const Discretised d = discretise(s0.F, s0.G, s0.Qc, dt, options, s0.L);
  DiscreteModel out;
  out.system.Phi = d.Phi;
  out.system.Q = d.Q;
  out.system.B = d.B;
  out.system.H = s0.H;
  out.system.R = s0.R;
  out.x0 = model.x0;
  out.P0 = model.P0;
  out.diffuse = model.diffuse;
  if (model.at) {
    auto at = model.at;
    out.at = [at, dt, options, t0](std::size_t k, DiscreteSystem& s) {
      const ContinuousSystem c = at(t0 + static_cast<double>(k) * dt);
      const Discretised dk = discretise(c.F, c.G, c.Qc, dt, options, c.L);
      s.Phi = dk.Phi;
      s.Q = dk.Q;
      s.Gamma.resize(0, 0);
      s.B = dk.B;
      s.H = c.H;
      s.R = c.R;
    };
  }
  return out;
}

}  // namespace latent::statespace
