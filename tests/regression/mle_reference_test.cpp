// The likelihood baseline on DOBS (../shared/data/gnss, label "reference"): where our maximum and
// Hector's published one (../shared/data/README.md) differ, and by how much in likelihood.
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "latent/io/gnss.hpp"
#include "latent/process/model.hpp"
#include "latent/regression/design.hpp"
#include "latent/regression/regress.hpp"
#include "regression/mle.hpp"
#include "testing/shared_data.hpp"

namespace latent::regression {
namespace {

// Hector's MLE on DOBS, printed to 7 significant digits (d to 6 decimals): trend 8.451006e-06
// m/day, WN σ² 7.779727e-07, PL σ² 2.700504e-07, d 0.485497 (κ = −2d). Our maximum agrees to 6
// digits; here the two are compared on our likelihood. −2 log L at Hector's point, β at its GLS,
// exceeds our minimum by Δ ≥ 0 (we are at the maximum). Measured: Δ = 8.6e-8, and half a unit of
// the last printed digit moves it by up to 1.3e-8. So both points lie on the same flat top (a
// likelihood-ratio change of 1e-7; χ²₁ at 95 % is 3.84): the 6th-digit differences are where two
// optimisers stopped on it, not two models. Bound: Δ < 1e-5.
TEST(RegressMleReference, DobsHectorPointIsOnTheSameFlatMaximum) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  const auto s = io::read_gnss(shared / "gnss/dobs_gmwmx_example.mom");
  const TrajectoryModel tm =
      assemble_trajectory(s.mjd.front(), s.mjd.back(), 1, {}, s.offsets_mjd, {}, nullptr, nullptr);
  const Design d = build_design(s.mjd, s.value, tm, s.sampling_period_days, s.unit);
  Options o;
  o.method = Method::mle;
  const Result r = regress(d, process::Model::parse("WN+PL"), o);
  ASSERT_EQ(r.status, Status::ok) << r.message;
  process::Model ours = r.noise;
  ours.set_rate_hz(1.0);
  const double m2ll_ours = detail::mle_m2ll(d, ours);
  EXPECT_NEAR(m2ll_ours, -2.0 * r.log_likelihood, 1e-9 * std::abs(m2ll_ours));
  auto hector = [](double wn, double pl, double dd) {
    process::Model m = process::Model::parse("WN(sigma2=1)+PL(kappa=-0.5,sigma2=1)");
    Eigen::VectorXd v(3);
    v << wn, -2 * dd, pl;
    m.set_values(v);
    m.set_rate_hz(1.0);
    return m;
  };
  const double m2ll_hector = detail::mle_m2ll(d, hector(7.779727e-07, 2.700504e-07, 0.485497));
  const double delta = m2ll_hector - m2ll_ours;
  std::cout << "DOBS −2 log L: ours " << m2ll_ours << ", at Hector's point +" << delta << "\n";
  EXPECT_GE(delta, -1e-6);
  EXPECT_LT(delta, 1e-5);
  double spread = 0.0;  // half a unit of the last printed digit, each way
  for (double a : {-1.0, 1.0})
    for (double b : {-1.0, 1.0})
      for (double c : {-1.0, 1.0})
        spread = std::max(spread, std::abs(detail::mle_m2ll(d, hector(7.779727e-07 + a * 5e-14,
                                                                      2.700504e-07 + b * 5e-14,
                                                                      0.485497 + c * 5e-7)) -
                                           m2ll_hector));
  std::cout << "rounding of Hector's printed values moves it by at most " << spread << "\n";
}

}  // namespace
}  // namespace latent::regression
