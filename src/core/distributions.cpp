#include "latent/core/distributions.hpp"

#include <cmath>
#include <string>

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>

#include "latent/core/error.hpp"

namespace latent {
namespace {
void require_probability(double p, const char* fn) {
  if (!(p > 0.0 && p < 1.0)) {
    throw InvalidArgument(std::string(fn) + ": p = " + std::to_string(p) + ": expected 0 < p < 1");
  }
}
void require_dof(double dof, const char* fn) {
  if (!(dof > 0.0) || !std::isfinite(dof)) {
    throw InvalidArgument(std::string(fn) + ": dof = " + std::to_string(dof) +
                          ": expected a finite value > 0");
  }
}
}  // namespace

double normal_quantile(double p) {
  require_probability(p, "normal_quantile");
  return boost::math::quantile(boost::math::normal_distribution<double>(), p);
}

double normal_cdf(double x) {
  return boost::math::cdf(boost::math::normal_distribution<double>(), x);
}

double chi2_quantile(double p, double dof) {
  require_probability(p, "chi2_quantile");
  require_dof(dof, "chi2_quantile");
  return boost::math::quantile(boost::math::chi_squared_distribution<double>(dof), p);
}

double chi2_cdf(double x, double dof) {
  require_dof(dof, "chi2_cdf");
  if (x <= 0.0) return 0.0;
  return boost::math::cdf(boost::math::chi_squared_distribution<double>(dof), x);
}

double chi2_sf(double x, double dof) {
  require_dof(dof, "chi2_sf");
  if (x <= 0.0) return 1.0;
  return boost::math::cdf(
      boost::math::complement(boost::math::chi_squared_distribution<double>(dof), x));
}

}  // namespace latent
