#pragma once
// Tukey biweight M-estimator of scale (MATHS 2.5): tuning constant from the Gaussian efficiency.
namespace latent::variance {

// Asymptotic Gaussian efficiency (relative to the sample standard deviation) of the M-estimator of
// scale s solving mean ψ_c(W/s)² = E_Φ[ψ_c(Z)²], ψ_c(u) = u(1 − (u/c)²)² for |u| ≤ c, 0 otherwise.
// Exact, from truncated-normal moments. Throws InvalidArgument for c ≤ 0.
double biweight_scale_efficiency(double c);

// E_Φ[ψ_c(Z)²]: the right-hand side that makes the estimator consistent at the Gaussian.
double biweight_consistency_constant(double c);

// c such that biweight_scale_efficiency(c) = efficiency (root-finding; c(0.6) ≈ 4.400,
// c(0.3) ≈ 3.505). Throws InvalidArgument unless efficiency ∈ (0, 1).
double biweight_tuning_constant(double efficiency);

}  // namespace latent::variance
