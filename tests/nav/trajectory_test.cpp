// Trajectory files: both formats, the default origin, and every bad input with its message.
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "latent/core/error.hpp"
#include "latent/nav/trajectory.hpp"
#include "nav_test_util.hpp"
#include "testing/temp_dir.hpp"

namespace latent::nav {
namespace {

using testing::deg;
using ::testing::HasSubstr;

std::filesystem::path write(const latent::testing::TempDir& d, const std::string& name,
                            const std::string& text) {
  const auto p = d / name;
  std::ofstream(p) << text;
  return p;
}

std::string message_of(const std::filesystem::path& p, const TrajectoryReadOptions& o = {}) {
  try {
    read_trajectory(p, o);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

const char* ned_header = "t_s,x_N_m,x_E_m,x_D_m,roll_rad,pitch_rad,yaw_rad\n";

TEST(NavTrajectory, ReadsNedAboutTheCourseOriginAndEllipsoidal) {
  latent::testing::TempDir d;
  const auto ned = write(d, "n.csv",
                         std::string(ned_header) +
                             "0,0,0,0,0,0,0\n0.01,1,2,-3,0.1,0.2,0.3\n"
                             "0.02,2,4,-6,0.1,0.2,3.2\n");
  const Trajectory t = read_trajectory(ned);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_TRUE(t.ned);
  EXPECT_DOUBLE_EQ(t.position[0].lat_rad, course_origin.lat_rad);
  EXPECT_NEAR(geodetic_to_ned(t.position[1], course_origin).x(), 1.0, 1e-9);
  EXPECT_NEAR(t.position[1].h_m, course_origin.h_m + 3.0, 1e-6);  // tangent plane: +3 m up,
  // and the 2.2 m horizontal offset raises the plane above the ellipsoid by d²/(2R) < 1e-6 m.
  // Yaw 0.3 → 3.2 rad is a jump of 2.9 rad < π: kept; a jump past π is unwrapped.
  EXPECT_DOUBLE_EQ(t.attitude[2].yaw_rad, 3.2);
  const auto wrapped = write(d, "w.csv",
                             std::string(ned_header) +
                                 "0,0,0,0,0,0,3.1\n0.01,0,0,0,0,0,-3.1\n"
                                 "0.02,0,0,0,0,0,-3.0\n");
  const Trajectory w = read_trajectory(wrapped);
  EXPECT_NEAR(w.attitude[1].yaw_rad, -3.1 + 2 * std::numbers::pi, 1e-15);
  const auto ell = write(d, "e.csv",
                         "t_s,lat_deg,lon_deg,alt_m,roll_deg,pitch_deg,yaw_deg\n0,46,6,500,1,2,3\n"
                         "1,46.001,6,500,1,2,3\n2,46.002,6,500,1,2,3\n");
  const Trajectory e = read_trajectory(ell);
  EXPECT_FALSE(e.ned);
  EXPECT_DOUBLE_EQ(e.position[1].lat_rad, 46.001 * deg);
  EXPECT_DOUBLE_EQ(e.attitude[0].pitch_rad, 2 * deg);
  EXPECT_THAT(message_of(ell, {.origin = course_origin}), HasSubstr("NED files only"));
}

TEST(NavTrajectory, BadInputNamesFileLineAndValue) {
  latent::testing::TempDir d;
  const auto back = write(d, "back.csv",
                          std::string(ned_header) +
                              "0,0,0,0,0,0,0\n# comment\n0.02,0,0,0,0,0,0\n"
                              "0.01,0,0,0,0,0,0\n");
  EXPECT_THAT(message_of(back), HasSubstr("back.csv: line 5: time 0.01 s does not increase"));
  const auto same = write(
      d, "same.csv", std::string(ned_header) + "0,0,0,0,0,0,0\n0,0,0,0,0,0,0\n1,0,0,0,0,0,0\n");
  EXPECT_THAT(message_of(same), HasSubstr("line 3: time 0 s does not increase"));
  const auto up = write(d, "up.csv",
                        std::string(ned_header) +
                            "0,0,0,0,0,0,0\n1,0,0,0,0,1.5707963267948966,0\n"
                            "2,0,0,0,0,0,0\n");
  EXPECT_THAT(message_of(up), HasSubstr("line 3: pitch 1.5707963267948966 rad (90°) is at ±90°"));
  const auto down = write(d, "down.csv",
                          std::string(ned_header) +
                              "0,0,0,0,0,-1.5703,0\n1,0,0,0,0,0,0\n"
                              "2,0,0,0,0,0,0\n");
  EXPECT_THAT(message_of(down), HasSubstr("line 2: pitch -1.5703 rad"));
  const auto few = write(d, "few.csv", std::string(ned_header) + "0,0,0,0,0,0,0\n1,0,0,0,0,0,0\n");
  EXPECT_THAT(message_of(few), HasSubstr("few.csv: 2 epoch(s), expected at least 3"));
  const auto cols = write(d, "cols.csv", "t_s,x,y\n0,1,2\n");
  EXPECT_THAT(message_of(cols), HasSubstr("columns t_s, x, y; expected t_s, x_N_m"));
  const auto nan = write(
      d, "nan.csv", std::string(ned_header) + "0,0,0,0,0,0,0\n1,0,nan,0,0,0,0\n2,0,0,0,0,0,0\n");
  EXPECT_THAT(message_of(nan), HasSubstr("nan.csv:3: column 'x_E_m'"));
  EXPECT_THROW(read_trajectory(d / "missing.csv"), IoError);
}

TEST(NavAttitude, EulerDcmQuaternionAgree) {
  for (const Euler e : {Euler{0.3, -0.2, 2.5}, Euler{-2.9, 1.4, -0.1}, Euler{0, 0, 0}}) {
    const Eigen::Matrix3d C = C_nb_from_euler(e);
    // C_bn = C1(roll)·C2(pitch)·C3(yaw) as the smac README writes it.
    const auto c1 = [](double a) {
      Eigen::Matrix3d m;
      m << 1, 0, 0, 0, std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a);
      return m;
    };
    const auto c2 = [](double a) {
      Eigen::Matrix3d m;
      m << std::cos(a), 0, -std::sin(a), 0, 1, 0, std::sin(a), 0, std::cos(a);
      return m;
    };
    const auto c3 = [](double a) {
      Eigen::Matrix3d m;
      m << std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1;
      return m;
    };
    const Eigen::Matrix3d C_bn = c1(e.roll_rad) * c2(e.pitch_rad) * c3(e.yaw_rad);
    EXPECT_LT((C.transpose() - C_bn).norm(), 1e-15);
    EXPECT_LT((q_nb_from_euler(e).toRotationMatrix() - C).norm(), 1e-15);
    const Euler back = euler_from_C_nb(C);
    EXPECT_NEAR(back.roll_rad, e.roll_rad, 1e-14);
    EXPECT_NEAR(back.pitch_rad, e.pitch_rad, 1e-14);
    EXPECT_NEAR(back.yaw_rad, e.yaw_rad, 1e-14);
  }
}

TEST(NavAttitude, RotationVectorRoundTripsAtAllSizes) {
  for (double a : {0.0, 1e-12, 1e-6, 1e-3, 0.5, 3.0}) {
    const Eigen::Vector3d phi = a * Eigen::Vector3d(1, -2, 0.5).normalized();
    const Eigen::Quaterniond q = rotation_quaternion(phi);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    // Relative precision of the round trip: a few ulp (absolute 1e-16 rad near zero).
    EXPECT_LT((rotation_vector(q) - phi).norm(), 1e-16 + 4e-16 * a) << a;
    const Eigen::AngleAxisd aa(a, Eigen::Vector3d(1, -2, 0.5).normalized());
    EXPECT_LT((rotation_matrix(phi) - aa.toRotationMatrix()).norm(), 1e-15) << a;
  }
  EXPECT_NEAR(wrap_pi(3 * std::numbers::pi), std::numbers::pi, 1e-15);
  EXPECT_NEAR(wrap_pi(-0.5), -0.5, 0);
}

}  // namespace
}  // namespace latent::nav
