#pragma once
// Tukey biweight M-estimator of scale (MATHS 2.5): tuning constant from the Gaussian efficiency.
namespace latent::variance {

// Asymptotic Gaussian efficiency (relative to the sample standard deviation) of the M-estimator of
// scale s solving mean ψ_c(W/s)² = E_Φ[ψ_c(Z)²], ψ_c(u) = u(1 − (u/c)²)² for |u| ≤ c, 0 otherwise.
// Exact, from truncated-normal moments. Throws InvalidArgument for c ≤ 0.
double biweight_scale_efficiency(double c);

// E_Φ[ψ_c(Z)²]: the right-hand side that makes the estimator consistent at the Gaussian.
double biweight_consistency_constant(double c);

// The efficiency is not monotone in c: it rises to ≈ 0.23 near c ≈ 1.1, falls to 0 at c₀ ≈ 2.4
// (where E[χ'(Z)Z] = 0: the estimating equation is flat at the true scale) and then rises
// monotonically to 1. Only the branch c > c₀ is consistent (the true scale is the root on the
// decreasing side of mean χ(W/s), the one the solver finds); below c₀ the solver lands on a
// spurious root. biweight_branch_point() returns c₀ (root of E[χ'(Z)Z], to ~1e-13).
double biweight_branch_point();

// Accepted Gaussian efficiencies, closed interval. Below 0.05, c is within 0.4 of c₀: the
// asymptotic SD is > 4.5× the classical one and finite samples often have no root at all; above
// 0.99 (c > 11.8) the biweight rejects nothing a Gaussian produces (use the classical estimator).
inline constexpr double kBiweightMinEfficiency = 0.05;
inline constexpr double kBiweightMaxEfficiency = 0.99;
inline bool biweight_efficiency_accepted(double efficiency) {
  return efficiency >= kBiweightMinEfficiency && efficiency <= kBiweightMaxEfficiency;
}

// c > c₀ such that biweight_scale_efficiency(c) = efficiency: a continuous, increasing function
// (bisection on the monotone branch; c(0.6) ≈ 4.400, c(0.3) ≈ 3.505). Throws InvalidArgument
// unless biweight_efficiency_accepted(efficiency); the message states the interval.
double biweight_tuning_constant(double efficiency);

}  // namespace latent::variance
