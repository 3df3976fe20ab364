// The GNSS example series of ../shared/data/gnss (label "reference"). Counts from `grep -c`,
// values copied by hand from the files' first and last rows.
#include <algorithm>
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "latent/io/gnss.hpp"
#include "testing/shared_data.hpp"

namespace latent::io {
namespace {

using ::testing::ElementsAre;

GnssReadOptions with(GnssComponent c) {
  GnssReadOptions o;
  o.component = c;
  return o;
}

bool strictly_increasing(const std::vector<double>& t) {
  return std::adjacent_find(t.begin(), t.end(), [](double a, double b) { return !(b > a); }) ==
         t.end();
}

TEST(GnssReference, DobsMom) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  const GnssSeries s = read_gnss(shared / "gnss/dobs_gmwmx_example.mom");
  EXPECT_EQ(s.format, GnssFormat::mom);
  EXPECT_EQ(s.station, "dobs_gmwmx_example");
  ASSERT_EQ(s.size(), 5559u);  // data/README.md: 5 559 daily values; 5562 lines - 3 header lines
  EXPECT_THAT(s.offsets_mjd, ElementsAre(55285.0, 58287.770833));
  EXPECT_EQ(s.sampling_period_days, 1.0);
  // First rows "52759.5 -0.01165", "52760.5 -0.01102"; last "58376.5 0.03578".
  EXPECT_EQ(s.mjd[0], 52759.5);
  EXPECT_EQ(s.value[0], -0.01165);
  EXPECT_EQ(s.value[1], -0.01102);
  EXPECT_EQ(s.mjd.back(), 58376.5);
  EXPECT_EQ(s.value.back(), 0.03578);
  EXPECT_TRUE(s.sigma.empty());
  EXPECT_TRUE(strictly_increasing(s.mjd));
}

TEST(GnssReference, ColaMomAndCsvAreTheSameSeries) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  const GnssSeries mom = read_gnss(shared / "gnss/cola_PBO_dE.mom");
  const GnssSeries csv = read_gnss(shared / "gnss/cola_PBO_dE.csv");
  EXPECT_EQ(csv.format, GnssFormat::csv);
  EXPECT_EQ(csv.component, "dE_m");
  ASSERT_EQ(mom.size(), 7047u);
  EXPECT_EQ(mom.mjd, csv.mjd);  // parsing is exact: identical doubles
  EXPECT_EQ(mom.value, csv.value);
  EXPECT_THAT(mom.offsets_mjd, ElementsAre(52799.0, 52887.791667, 53662.0, 54119.734028));
  EXPECT_TRUE(csv.offsets_mjd.empty());
  // "51130.5,0.11863" first, "58376.5,-0.15706" last.
  EXPECT_EQ(csv.mjd[0], 51130.5);
  EXPECT_EQ(csv.value[0], 0.11863);
  EXPECT_EQ(csv.mjd.back(), 58376.5);
  EXPECT_EQ(csv.value.back(), -0.15706);
}

TEST(GnssReference, LhasTenv3) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  const auto path = shared / "gnss/LHAS_NGL_example.tenv3";
  const GnssSeries e = read_gnss(path, with(GnssComponent::east));
  const GnssSeries n = read_gnss(path, with(GnssComponent::north));
  const GnssSeries u = read_gnss(path, with(GnssComponent::up));
  for (const GnssSeries* s : {&e, &n, &u}) {
    EXPECT_EQ(s->station, "LHAS");
    ASSERT_EQ(s->size(), 3631u);  // 3632 lines - header
    EXPECT_EQ(s->sigma.size(), 3631u);
    EXPECT_EQ(s->mjd[0], 49856.0);  // 95MAY19
    EXPECT_EQ(s->mjd[0], ngl_date_to_mjd("95MAY19"));
    EXPECT_EQ(s->mjd.back(), 54129.0);  // 07JAN29
    EXPECT_TRUE(strictly_increasing(s->mjd));
  }
  EXPECT_EQ(e.mjd, u.mjd);
  // The series has gaps (data/README.md): fewer rows than days.
  EXPECT_GT(e.mjd.back() - e.mjd.front() + 1, 3631.0);
  // First row: e0 385 east 0.888603, n0 3282129 north 0.602585, u0 3624 up 0.707878, sig_e
  // 0.002231 sig_n 0.001932 sig_u 0.008643. Last row: east 1.423936, north 0.799146, up 0.654689.
  EXPECT_EQ(e.value[0], 385.0 + 0.888603);
  EXPECT_EQ(n.value[0], 3282129.0 + 0.602585);
  EXPECT_EQ(u.value[0], 3624.0 + 0.707878);
  EXPECT_EQ(e.sigma[0], 0.002231);
  EXPECT_EQ(n.sigma[0], 0.001932);
  EXPECT_EQ(u.sigma[0], 0.008643);
  EXPECT_EQ(e.value.back(), 385.0 + 1.423936);
  EXPECT_EQ(n.value.back(), 3282129.0 + 0.799146);
  EXPECT_EQ(u.value.back(), 3624.0 + 0.654689);
}

TEST(GnssReference, P156Pos) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  const auto path = shared / "gnss/P156_PBO_example.pos";
  const GnssSeries n = read_gnss(path, with(GnssComponent::north));
  const GnssSeries e = read_gnss(path, with(GnssComponent::east));
  const GnssSeries u = read_gnss(path, with(GnssComponent::up));
  EXPECT_EQ(n.station, "P156");
  ASSERT_EQ(n.size(), 3196u);  // `grep -c '^ [0-9]'`: 3233 lines - 37 header lines
  EXPECT_EQ(n.mjd[0], 53894.5);
  EXPECT_EQ(n.mjd[0], civil_to_mjd(2006, 6, 8) + 0.5);  // 20060608 120000
  EXPECT_EQ(n.mjd.back(), 57095.5);                     // 20150314 120000
  EXPECT_TRUE(strictly_increasing(n.mjd));
  // First row: dN -0.12280 dE 0.06265 dU 0.00276, Sn 0.00312 Se 0.00246 Su 0.01122.
  EXPECT_EQ(n.value[0], -0.12280);
  EXPECT_EQ(e.value[0], 0.06265);
  EXPECT_EQ(u.value[0], 0.00276);
  EXPECT_EQ(n.sigma[0], 0.00312);
  EXPECT_EQ(e.sigma[0], 0.00246);
  EXPECT_EQ(u.sigma[0], 0.01122);
  // Last row: dN -0.01288 dE -0.21577 dU 0.00007, Su 0.00887.
  EXPECT_EQ(n.value.back(), -0.01288);
  EXPECT_EQ(e.value.back(), -0.21577);
  EXPECT_EQ(u.value.back(), 0.00007);
  EXPECT_EQ(u.sigma.back(), 0.00887);
}

}  // namespace
}  // namespace latent::io
