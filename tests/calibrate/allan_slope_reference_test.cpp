// The course's Allan-slope numbers (../shared/data/README.md, "Published numbers") from the Allan
// deviation tables of the R package avar (wv_av_tables/avar_pkg_imu_av.csv): each to its printed
// digits (7 significant: relative 5e-7).
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "latent/calibrate/allan_slope.hpp"
#include "testing/shared_data.hpp"

namespace latent::calibrate {
namespace {

// sensor → channel → curve, from the quoted CSV (columns sensor, channel, …, level_s, allan, adev).
std::map<std::string, std::map<std::string, AllanCurve>> read_tables(
    const std::filesystem::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);  // header
  std::map<std::string, std::map<std::string, AllanCurve>> t;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::string cur;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') {
        quoted = !quoted;
      } else if (c == ',' && !quoted) {
        f.push_back(cur);
        cur.clear();
      } else {
        cur += c;
      }
    }
    f.push_back(cur);
    auto& c = t[f[0]][f[1]];
    c.tau_s.push_back(std::stod(f[5]));
    c.adev.push_back(std::stod(f[7]));
  }
  return t;
}

TEST(AllanSlopeReference, CourseNumbersFromTheAvarTables) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  const auto t = read_tables(shared / "wv_av_tables" / "avar_pkg_imu_av.csv");
  auto axes = [&](const std::string& sensor, const std::string& kind) {
    std::vector<AllanCurve> c;
    for (const char* a : {"X", "Y", "Z"}) c.push_back(t.at(sensor).at(kind + ". " + a));
    return c;
  };
  struct Case {
    const char* what;
    std::vector<AllanCurve> curves;
    SlopeRange range;
    double expected;
  };
  const std::vector<Case> cases = {
      {"IMAR gyro X, WN 1-14", {t.at("IMAR").at("Gyro. X")}, {SlopeTerm::WN, 1, 14}, 2.576436e-05},
      {"IMAR gyros pooled, WN 1-14", axes("IMAR", "Gyro"), {SlopeTerm::WN, 1, 14}, 3.010817e-05},
      {"LN200 gyros pooled, WN 1-18", axes("LN200", "Gyro"), {SlopeTerm::WN, 1, 18}, 1.152655e-05},
      {"LN200 accels pooled, QN 1-16",
       axes("LN200", "Accel"),
       {SlopeTerm::QN, 1, 16},
       6.121685e-04},
      {"LN200 accels pooled, RW 18-22",
       axes("LN200", "Accel"),
       {SlopeTerm::RW, 18, 22},
       7.227744e-07},
      {"NavChip gyros, QN 1-4", axes("NAVCHIP_FLT", "Gyro"), {SlopeTerm::QN, 1, 4}, 7.208553e-06},
      {"NavChip gyros, WN 6-8", axes("NAVCHIP_FLT", "Gyro"), {SlopeTerm::WN, 6, 8}, 5.945877e-05},
      {"NavChip gyros, RW 10-13",
       axes("NAVCHIP_FLT", "Gyro"),
       {SlopeTerm::RW, 10, 13},
       3.062325e-05},
      {"NavChip accels, WN 1-6", axes("NAVCHIP_FLT", "Accel"), {SlopeTerm::WN, 1, 6}, 5.233402e-04},
      {"NavChip accels, RW 14-16",
       axes("NAVCHIP_FLT", "Accel"),
       {SlopeTerm::RW, 14, 16},
       6.422082e-05},
  };
  for (const auto& c : cases) {
    const auto e = slope_estimate(c.curves, c.range, "");
    EXPECT_NEAR(e.value, c.expected, 5e-7 * c.expected) << c.what;
  }
}

}  // namespace
}  // namespace latent::calibrate
