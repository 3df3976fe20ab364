#pragma once
// Natural cubic spline through (t_k, y_k), t strictly increasing (private to nav).
#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace latent::nav::detail {

class CubicSpline {
 public:
  CubicSpline() = default;
  CubicSpline(std::vector<double> t, std::vector<double> y) : t_(std::move(t)), y_(std::move(y)) {
    const std::size_t n = t_.size();
    m_.assign(n, 0.0);
    if (n < 3) return;
    // Tridiagonal system for the second derivatives M_1..M_{n−2} (M_0 = M_{n−1} = 0), Thomas.
    std::vector<double> c(n, 0.0), d(n, 0.0);
    for (std::size_t i = 1; i + 1 < n; ++i) {
      const double h0 = t_[i] - t_[i - 1];
      const double h1 = t_[i + 1] - t_[i];
      const double a = h0 / 6.0, b = (h0 + h1) / 3.0, cc = h1 / 6.0;
      const double rhs = (y_[i + 1] - y_[i]) / h1 - (y_[i] - y_[i - 1]) / h0;
      const double denom = b - a * c[i - 1];
      c[i] = cc / denom;
      d[i] = (rhs - a * d[i - 1]) / denom;
    }
    for (std::size_t i = n - 2; i >= 1; --i) {
      m_[i] = d[i] - c[i] * m_[i + 1];
    }
  }

  // Interval k with t_k ≤ t ≤ t_{k+1} (clamped to the ends).
  std::size_t interval(double t) const {
    const auto it = std::upper_bound(t_.begin(), t_.end(), t);
    std::size_t k = it == t_.begin() ? 0 : static_cast<std::size_t>(it - t_.begin()) - 1;
    return std::min(k, t_.size() - 2);
  }
  double value(double t) const {
    const std::size_t k = interval(t);
    const double h = t_[k + 1] - t_[k];
    const double A = (t_[k + 1] - t) / h, B = (t - t_[k]) / h;
    return A * y_[k] + B * y_[k + 1] +
           ((A * A * A - A) * m_[k] + (B * B * B - B) * m_[k + 1]) * h * h / 6.0;
  }
  double derivative(double t) const {
    const std::size_t k = interval(t);
    const double h = t_[k + 1] - t_[k];
    const double A = (t_[k + 1] - t) / h, B = (t - t_[k]) / h;
    return (y_[k + 1] - y_[k]) / h +
           ((1.0 - 3.0 * A * A) * m_[k] + (3.0 * B * B - 1.0) * m_[k + 1]) * h / 6.0;
  }
  double second_derivative(double t) const {
    const std::size_t k = interval(t);
    const double h = t_[k + 1] - t_[k];
    const double A = (t_[k + 1] - t) / h, B = (t - t_[k]) / h;
    return A * m_[k] + B * m_[k + 1];
  }

 private:
  std::vector<double> t_, y_, m_;
};

}  // namespace latent::nav::detail
