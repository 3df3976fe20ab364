#pragma once
// Quantiles and distribution functions used for intervals and tests (Boost.Math underneath).
namespace latent {

double normal_quantile(double p);            // Φ⁻¹(p), p in (0, 1)
double normal_cdf(double x);                 // Φ(x)
double chi2_quantile(double p, double dof);  // non-integer dof > 0 allowed
double chi2_cdf(double x, double dof);       // P(χ²_dof ≤ x)
double chi2_sf(double x, double dof);        // P(χ²_dof > x), accurate for small tails

}  // namespace latent
