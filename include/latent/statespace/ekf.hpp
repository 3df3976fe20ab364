#pragma once
// Extended Kalman filter (MATHS 5.3): the user supplies f and h and their Jacobians; the update is
// the Joseph-form linear update about the current estimate (KalmanFilter), so it shares its
// numerics.
#include <functional>

#include <Eigen/Core>

#include "latent/statespace/kalman_filter.hpp"

namespace latent::statespace {

template <int N = Eigen::Dynamic, int M = Eigen::Dynamic>
class ExtendedKalmanFilter {
 public:
  using Filter = KalmanFilter<N, M>;
  using Vector = typename Filter::Vector;
  using Matrix = typename Filter::Matrix;
  using ObsVector = typename Filter::ObsVector;
  using ObsMatrix = typename Filter::ObsMatrix;
  using ObsCov = typename Filter::ObsCov;

  ExtendedKalmanFilter() = default;
  ExtendedKalmanFilter(const Vector& x0, const Matrix& P0) : kf_(x0, P0) {}

  const Vector& x() const { return kf_.x(); }
  const Matrix& P() const { return kf_.P(); }
  Vector& x() { return kf_.x(); }
  Matrix& P() { return kf_.P(); }

  // x⁻ = f(x⁺), P⁻ = F P⁺ Fᵀ + Q with F = ∂f/∂x at x⁺ (for a continuous model, F here is the Φ of
  // the linearised dynamics from discretise()).
  template <typename Fn, typename Jac>
  void predict(Fn&& f, Jac&& F_jacobian, const Matrix& Q) {
    const Matrix F = F_jacobian(kf_.x());
    const Vector x_next = f(kf_.x());
    kf_.predict(F, Q);
    kf_.x() = x_next;
  }

  // ν = z − h(x⁻), H = ∂h/∂x at x⁻: the linear update with the pseudo-observation z − h(x⁻) + H x⁻.
  template <typename Hn, typename Jac>
  UpdateInfo update(const ObsVector& z, Hn&& h, Jac&& H_jacobian, const ObsCov& R) {
    const ObsMatrix H = H_jacobian(kf_.x());
    const ObsVector zl = z - h(kf_.x()) + H * kf_.x();
    return kf_.update(zl, H, R);
  }

  const Filter& linear() const { return kf_; }

 private:
  Filter kf_;
};

// Central-difference Jacobian of g: ℝⁿ → ℝᵐ at x (step h·max(1, |x_i|)); for checking analytic
// Jacobians (CONVENTIONS: every analytic derivative is tested against finite differences).
inline Eigen::MatrixXd numerical_jacobian(
    const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& g, const Eigen::VectorXd& x,
    double h = 1e-6) {
  const Eigen::VectorXd g0 = g(x);
  Eigen::MatrixXd J(g0.size(), x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double step = h * std::max(1.0, std::abs(x[i]));
    Eigen::VectorXd xp = x, xm = x;
    xp[i] += step;
    xm[i] -= step;
    J.col(i) = (g(xp) - g(xm)) / (2.0 * step);
  }
  return J;
}

}  // namespace latent::statespace
