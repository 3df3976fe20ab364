// Column detection by name and unit conversion to SI for `latent imu`.
#include "latent/calibrate/imu_columns.hpp"

#include <gtest/gtest.h>

#include "latent/core/error.hpp"
#include "latent/core/units.hpp"

namespace latent::calibrate {
namespace {

TEST(ImuColumns, EveryNamingStyleIsRecognised) {
  struct Case {
    const char* name;
    Sensor sensor;
    char axis;
  };
  for (const auto& c :
       {Case{"gyro_x", Sensor::gyro, 'x'}, Case{"gx", Sensor::gyro, 'x'},
        Case{"GyroY", Sensor::gyro, 'y'}, Case{"gyr_z", Sensor::gyro, 'z'},
        Case{"wx", Sensor::gyro, 'x'}, Case{"omega_y", Sensor::gyro, 'y'},
        Case{"angular_velocity.z", Sensor::gyro, 'z'}, Case{"Gyroscope X", Sensor::gyro, 'x'},
        Case{"acc_y", Sensor::accel, 'y'}, Case{"accel_z", Sensor::accel, 'z'},
        Case{"ax", Sensor::accel, 'x'}, Case{"AccX", Sensor::accel, 'x'},
        Case{"f_y", Sensor::accel, 'y'}, Case{"linear_acceleration.x", Sensor::accel, 'x'},
        Case{"accelerometer-z", Sensor::accel, 'z'}}) {
    const auto a = classify_column(c.name);
    ASSERT_TRUE(a) << c.name;
    EXPECT_EQ(a->sensor, c.sensor) << c.name;
    EXPECT_EQ(a->axis, c.axis) << c.name;
  }
  for (const char* other : {"time", "temp", "x", "gyro", "gyro_w", "mag_x", "gyro_xx", "t_s"})
    EXPECT_FALSE(classify_column(other)) << other;
}

TEST(ImuColumns, DetectionOrdersGyrosFirstAndRefusesAmbiguity) {
  const auto axes = detect_imu_axes({"time", "ax", "ay", "az", "gx", "gy", "gz", "temp"});
  ASSERT_EQ(axes.size(), 6u);
  EXPECT_EQ(axes[0].sensor, Sensor::gyro);
  EXPECT_EQ(axes[0].column, 4u);
  EXPECT_EQ(axes[3].sensor, Sensor::accel);
  EXPECT_EQ(axes[3].column, 1u);
  EXPECT_THROW(detect_imu_axes({"gx", "gyro_x"}), InvalidArgument);
  try {
    detect_imu_axes({"time", "temp"});
    FAIL();
  } catch (const InvalidArgument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("no gyroscope or accelerometer column among 'time', 'temp'"),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("--gyro-columns"), std::string::npos) << m;
  }
}

TEST(ImuColumns, UnitsConvertToSi) {
  EXPECT_DOUBLE_EQ(si_factor("rad/s", Sensor::gyro), 1.0);
  EXPECT_DOUBLE_EQ(si_factor("deg/s", Sensor::gyro), units::pi / 180);
  EXPECT_DOUBLE_EQ(si_factor("°/s", Sensor::gyro), units::pi / 180);
  EXPECT_DOUBLE_EQ(si_factor("dps", Sensor::gyro), units::pi / 180);
  EXPECT_DOUBLE_EQ(si_factor("deg/h", Sensor::gyro), units::pi / 180 / 3600);
  EXPECT_DOUBLE_EQ(si_factor("rpm", Sensor::gyro), 2 * units::pi / 60);
  EXPECT_DOUBLE_EQ(si_factor("m/s^2", Sensor::accel), 1.0);
  EXPECT_DOUBLE_EQ(si_factor("m/s²", Sensor::accel), 1.0);
  EXPECT_DOUBLE_EQ(si_factor("g", Sensor::accel), 9.80665);
  EXPECT_DOUBLE_EQ(si_factor("mg", Sensor::accel), 9.80665e-3);
  EXPECT_DOUBLE_EQ(si_factor("µg", Sensor::accel), 9.80665e-6);
  EXPECT_DOUBLE_EQ(si_factor("ug", Sensor::accel), 9.80665e-6);
  EXPECT_DOUBLE_EQ(si_factor("Gal", Sensor::accel), 0.01);
  EXPECT_DOUBLE_EQ(si_factor("ft/s^2", Sensor::accel), 0.3048);
  // A gyro unit for an accelerometer (and the reverse) is refused, naming what is accepted.
  EXPECT_THROW(si_factor("g", Sensor::gyro), InvalidArgument);
  EXPECT_THROW(si_factor("deg/s", Sensor::accel), InvalidArgument);
  try {
    si_factor("furlong/fortnight", Sensor::gyro);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("gyro unit 'furlong/fortnight': expected rad/s"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace latent::calibrate
