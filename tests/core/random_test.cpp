#include "latent/core/random.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace latent {
namespace {

TEST(Rng, SameSeedAndStreamReproduce) {
  Rng a(42, 3), b(42, 3);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a(), b());
}

TEST(Rng, StreamsDiffer) {
  Rng a(42, 0), b(42, 1), c(43, 0);
  int same_ab = 0, same_ac = 0;
  for (int i = 0; i < 1000; ++i) {
    auto x = a(), y = b(), z = c();
    same_ab += (x == y);
    same_ac += (x == z);
  }
  EXPECT_EQ(same_ab, 0);
  EXPECT_EQ(same_ac, 0);
}

TEST(Rng, UniformRangeAndMean) {
  // n = 1e6 draws: mean of U[0,1) has sd 1/sqrt(12 n) = 2.9e-4; 6 sd bound = 1.7e-3.
  Rng r(7);
  const int n = 1'000'000;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    double v = r.uniform_open();
    ASSERT_GT(v, 0.0);
    ASSERT_LT(v, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / n, 0.5, 6.0 / std::sqrt(12.0 * n));
}

TEST(Rng, NormalMoments) {
  // n = 1e6: sd(mean) = 1e-3, sd(sample variance) = sqrt(2/n) = 1.41e-3; 6 sd bounds.
  Rng r(11, 5);
  const int n = 1'000'000;
  std::vector<double> x(n);
  r.fill_normal(x);
  double m = 0, v = 0;
  for (double xi : x) m += xi;
  m /= n;
  for (double xi : x) v += (xi - m) * (xi - m);
  v /= (n - 1);
  EXPECT_NEAR(m, 0.0, 6e-3);
  EXPECT_NEAR(v, 1.0, 6.0 * std::sqrt(2.0 / n));
}

TEST(Rng, DeriveIsDeterministicAndDistinct) {
  Rng a = Rng::derive(1, 2, 3), b = Rng::derive(1, 2, 3), c = Rng::derive(1, 2, 4);
  EXPECT_EQ(a(), b());
  EXPECT_NE(Rng::derive(1, 2, 3)(), c());
}

}  // namespace
}  // namespace latent
