// GM: first-order Gauss-Markov, β [1/s] and stationary variance σ²_gm; sampled at f it is the
// AR1 with φ = e^{−β/f}, σ² = σ²_gm(1 − φ²) (MATHS §1). Uses rate_hz().
#include <cmath>

#include "latent/core/error.hpp"
#include "process/ar1_math.hpp"
#include "process/factories.hpp"
#include "process/simulation.hpp"
#include "process/unit_text.hpp"

namespace latent::process {
namespace {

class GaussMarkov final : public Process {
 public:
  std::unique_ptr<Process> clone() const override { return std::make_unique<GaussMarkov>(*this); }
  std::string_view code() const override { return "GM"; }
  std::span<const ParameterInfo> parameter_info() const override {
    static const ParameterInfo info[] = {
        {"beta", Domain::positive, "1/s", "inverse correlation time"},
        {"sigma2_gm", Domain::positive, "◇²", "stationary variance"}};
    return info;
  }

  double beta() const { return values_[0]; }
  double var() const { return values_[1]; }
  double delta() const { return values_[0] / rate_hz_; }  // βΔt

  double wavelet_variance(double tau, std::span<double> J) const override {
    require_values("wavelet_variance");
    require_scale(tau);
    require_jacobian(J);
    const auto u = detail::ar1_unit_wv_delta(delta(), tau);
    if (!J.empty()) {
      J[0] = var() * u.dw_dparam / rate_hz_;
      J[1] = u.w;
    }
    return var() * u.w;
  }

  bool stationary() const override { return true; }
  double autocovariance(std::int64_t h) const override {
    require_values("autocovariance");
    const double k = static_cast<double>(h < 0 ? -h : h);
    return var() * std::exp(-delta() * k);
  }

  void simulate_add(Rng& rng, std::span<double> out) const override {
    require_values("simulate");
    const double p = std::exp(-delta());
    const double sd = std::sqrt(-var() * std::expm1(-2.0 * delta())), sd0 = std::sqrt(var());
    double x = 0.0;
    detail::for_each_normal_block(rng, out.size(), [&](std::span<const double> z, std::size_t o) {
      std::size_t j = 0;
      if (o == 0 && !z.empty()) {  // stationary start
        x = sd0 * z[0];
        out[0] += x;
        j = 1;
      }
      for (; j < z.size(); ++j) {
        x = p * x + sd * z[j];
        out[o + j] += x;
      }
    });
  }

  ContinuousBlock continuous_block() const override {
    require_values("continuous_block");
    ContinuousBlock b;  // MATHS §1.3: ẋ = −βx + w, q = 2βσ²_gm
    b.F = Eigen::MatrixXd::Constant(1, 1, -beta());
    b.G = Eigen::MatrixXd::Ones(1, 1);
    b.Qc = Eigen::MatrixXd::Constant(1, 1, 2.0 * beta() * var());
    b.H = Eigen::MatrixXd::Ones(1, 1);
    b.x0 = Eigen::VectorXd::Zero(1);
    b.P0 = Eigen::MatrixXd::Constant(1, 1, var());
    b.diffuse = {false};
    return b;
  }
  DiscreteBlock discrete_block() const override {
    require_values("discrete_block");
    DiscreteBlock b;  // MATHS §1.3: exact, Var(w_k) = σ²_gm(1 − e^{−2βΔt})
    b.Phi = Eigen::MatrixXd::Constant(1, 1, std::exp(-delta()));
    b.Q = Eigen::MatrixXd::Constant(1, 1, -var() * std::expm1(-2.0 * delta()));
    b.H = Eigen::MatrixXd::Ones(1, 1);
    b.x0 = Eigen::VectorXd::Zero(1);
    b.P0 = Eigen::MatrixXd::Constant(1, 1, var());
    b.diffuse = {false};
    return b;
  }

  std::vector<EngineeringValue> engineering(std::string_view unit) const override {
    require_values("engineering");
    const double b = beta(), v = var(), sd = std::sqrt(v), p = std::exp(-delta());
    auto row = [](double g0, double g1) {
      Eigen::RowVectorXd r(2);
      r << g0, g1;
      return r;
    };
    return {
        {"beta", "β", b, "1/s", row(1.0, 0.0)},
        {"correlation_time", "T_c", 1.0 / b, "s", row(-1.0 / (b * b), 0.0)},
        {"stationary_sigma", "σ_gm", sd, detail::plain(unit), row(0.0, 0.5 / sd)},
        {"driving_psd", "q", 2.0 * b * v, detail::squared_per_second(unit), row(2.0 * v, 2.0 * b)},
        {"phi", "φ", p, "1", row(-p / rate_hz_, 0.0)},
    };
  }
};

}  // namespace

std::unique_ptr<Process> detail::make_gauss_markov() { return std::make_unique<GaussMarkov>(); }

}  // namespace latent::process
