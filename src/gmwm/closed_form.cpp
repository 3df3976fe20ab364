#include "latent/gmwm/closed_form.hpp"

#include <cmath>
#include <string>

#include <Eigen/Cholesky>

#include "latent/core/error.hpp"

namespace latent::gmwm {

ClosedFormResult closed_form_linear(const process::Model& model, std::span<const double> taus,
                                    const Eigen::VectorXd& nu_hat, const Eigen::MatrixXd& omega) {
  const auto J = static_cast<Eigen::Index>(taus.size());
  if (nu_hat.size() != J || omega.rows() != J || omega.cols() != J) {
    throw InvalidArgument("closed_form_linear: nu_hat has " + std::to_string(nu_hat.size()) +
                          " levels and omega is " + std::to_string(omega.rows()) + "x" +
                          std::to_string(omega.cols()) + "; expected " + std::to_string(J));
  }
  const auto K = static_cast<Eigen::Index>(model.size());
  Eigen::MatrixXd H(J, K);
  std::vector<bool> is_drift(static_cast<std::size_t>(K), false);
  for (Eigen::Index k = 0; k < K; ++k) {
    const auto& c = model[static_cast<std::size_t>(k)];
    const std::string code(c.code());
    if (code != "WN" && code != "QN" && code != "RW" && code != "DR") {
      throw InvalidArgument("closed_form_linear: component " + std::to_string(k) + " is " + code +
                            "; expected only WN, QN, RW or DR (MATHS 4.9)");
    }
    // Every such WV is (parameter) × (known function of τ); for DR the parameter is ω².
    auto unit = c.clone();
    unit->set_values(Eigen::VectorXd::Ones(1));
    for (Eigen::Index j = 0; j < J; ++j) H(j, k) = unit->wavelet_variance(taus[j]);
    is_drift[static_cast<std::size_t>(k)] = code == "DR";
  }
  ClosedFormResult out;
  const Eigen::MatrixXd N = H.transpose() * omega * H;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(N);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) {
    out.status = Status::not_positive_definite;
    out.message = "HᵀΩH is singular";
    return out;
  }
  const Eigen::VectorXd a = ldlt.solve(H.transpose() * omega * nu_hat);  // MATHS 4.9
  out.theta = a;
  for (Eigen::Index k = 0; k < K; ++k) {
    if (a(k) <= 0.0) {
      out.status = Status::at_bound;
      out.message = "component " + std::to_string(k) + " has a non-positive WLS coefficient";
    }
    if (is_drift[static_cast<std::size_t>(k)]) out.theta(k) = std::sqrt(std::max(a(k), 0.0));
  }
  return out;
}

}  // namespace latent::gmwm
