#include "latent/process/conversions.hpp"

#include <cmath>
#include <string>

#include "latent/core/error.hpp"
#include "latent/core/series.hpp"
#include "latent/process/process.hpp"
#include "process/number_text.hpp"

namespace latent::process {
namespace {

void require_positive(double v, const char* what) {
  if (!(std::isfinite(v) && v > 0.0)) {
    throw InvalidArgument(std::string(what) + " = " + detail::format_double(v) +
                          "; expected a finite value > 0");
  }
}

}  // namespace

Ar1Parameters ar1_from_gauss_markov(const GaussMarkovParameters& gm, double rate_hz) {
  require_positive(gm.beta, "GM beta");
  require_positive(gm.sigma2_gm, "GM sigma2_gm");
  require_valid_rate(rate_hz, "rate_hz");
  const double d = gm.beta / rate_hz;
  // 1 − φ² = −expm1(−2δ), accurate for long correlation times.
  return {std::exp(-d), -gm.sigma2_gm * std::expm1(-2.0 * d)};
}

GaussMarkovParameters gauss_markov_from_ar1(const Ar1Parameters& ar1, double rate_hz) {
  if (!(std::isfinite(ar1.phi) && ar1.phi > 0.0 && ar1.phi < 1.0)) {
    throw InvalidArgument("AR1 phi = " + detail::format_double(ar1.phi) +
                          " has no Gauss-Markov equivalent; expected 0 < phi < 1");
  }
  require_positive(ar1.sigma2, "AR1 sigma2");
  require_valid_rate(rate_hz, "rate_hz");
  const double one_minus_phi2 = (1.0 - ar1.phi) * (1.0 + ar1.phi);
  return {-std::log(ar1.phi) * rate_hz, ar1.sigma2 / one_minus_phi2};
}

std::optional<WhiteEquivalent> white_equivalent(const Process& c) {
  if (!c.has_values()) return std::nullopt;
  const std::string_view code = c.code();
  const double f = c.rate_hz();
  WhiteEquivalent w;
  if (code == "GM" && f > 0) {
    const double beta = c.values()(0), s2 = c.values()(1), phi = std::exp(-beta / f);
    if (!(phi < std::exp(-1.0))) return std::nullopt;
    w.variance = s2 * (1.0 + phi) / (1.0 - phi);
    w.gradient << s2 * 2.0 / ((1.0 - phi) * (1.0 - phi)) * (-phi / f), (1.0 + phi) / (1.0 - phi);
    return w;
  }
  if (code == "AR1") {
    const double phi = c.values()(0), s2 = c.values()(1);
    if (!(phi < std::exp(-1.0))) return std::nullopt;
    w.variance = s2 / ((1.0 - phi) * (1.0 - phi));
    w.gradient << 2.0 * s2 / ((1.0 - phi) * (1.0 - phi) * (1.0 - phi)),
        1.0 / ((1.0 - phi) * (1.0 - phi));
    return w;
  }
  return std::nullopt;
}

}  // namespace latent::process
