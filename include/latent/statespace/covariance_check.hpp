#pragma once
// Screening of covariance-like matrices on input (issue 9 row 9): Q, R, P0 of a DiscreteModel and
// Qc of a continuous one must be symmetric and positive semi-definite.
#include <string_view>

#include <Eigen/Core>

namespace latent::statespace {

enum class Definiteness {
  semi_definite,  // every eigenvalue ≥ −tol (Q, P0, Qc; R may be singular when H P Hᵀ is not)
  definite,       // every eigenvalue > tol (e.g. a user-given R that must make S invertible)
};

// Relative tolerances: |A − Aᵀ|_max ≤ kSymmetryTolerance · |A|_max, and an eigenvalue counts as
// negative (or, for `definite`, as zero) when it is below −kDefinitenessTolerance · |A|_2 (resp.
// ≤ +kDefinitenessTolerance · |A|_2). 1e-10 is far above the rounding of the library's own
// matrices (Van Loan Q, Lyapunov P0: a few ulps × n) and far below any modelling error.
inline constexpr double kSymmetryTolerance = 1e-10;
inline constexpr double kDefinitenessTolerance = 1e-10;

// Throws InvalidArgument "<context>: <name> is not symmetric: <name>(i, j) = a, <name>(j, i) = b"
// or
// "<context>: <name> is not positive semi-definite: eigenvalue −2 (expected ≥ 0)" (resp. "positive
// definite … (expected > 0)"). Assumes A is square and finite (shape is checked by the caller).
void check_covariance(const Eigen::MatrixXd& A, std::string_view name, std::string_view context,
                      Definiteness kind = Definiteness::semi_definite);

}  // namespace latent::statespace
