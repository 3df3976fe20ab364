#include "latent/io/kalibr.hpp"

#include <charconv>
#include <cmath>
#include <string>

#include "latent/core/error.hpp"
#include "latent/io/atomic_file.hpp"

namespace latent::io {
namespace {

std::string shortest(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  // YAML 1.1 readers (Kalibr uses PyYAML) take "1e-05" as a string: give exponents a dot and sign.
  const auto e = s.find('e');
  if (e != std::string::npos) {
    std::string mant = s.substr(0, e);
    std::string ex = s.substr(e + 1);
    if (mant.find('.') == std::string::npos) mant += ".0";
    if (ex[0] != '-' && ex[0] != '+') ex = "+" + ex;
    s = mant + "e" + ex;
  } else if (s.find('.') == std::string::npos) {
    s += ".0";
  }
  return s;
}

void check_density(double v, const char* name) {
  if (!std::isfinite(v) || v < 0.0) {
    throw InvalidArgument(std::string(name) + ": " + std::to_string(v) +
                          "; expected a finite density ≥ 0 (SI units)");
  }
}

}  // namespace

std::string kalibr_imu_yaml(const KalibrImu& imu) {
  check_density(imu.gyroscope_noise_density, "gyroscope_noise_density");
  check_density(imu.gyroscope_random_walk, "gyroscope_random_walk");
  check_density(imu.accelerometer_noise_density, "accelerometer_noise_density");
  check_density(imu.accelerometer_random_walk, "accelerometer_random_walk");
  if (!std::isfinite(imu.update_rate) || !(imu.update_rate > 0.0)) {
    throw InvalidArgument("update_rate: " + std::to_string(imu.update_rate) +
                          "; expected the IMU sampling rate in Hz (> 0)");
  }
  if (imu.rostopic.empty() ||
      imu.rostopic.find_first_of("\n\r\"'#: \t{}[],&*!|>%@`") != std::string::npos) {
    throw InvalidArgument("rostopic: '" + imu.rostopic +
                          "'; expected a ROS topic name such as /imu0 (no blanks or YAML "
                          "special characters)");
  }
  for (const auto& note : imu.notes)
    if (note.find_first_of("\n\r") != std::string::npos)
      throw InvalidArgument("Kalibr note '" + note + "': a comment line has no line break");
  std::string y;
  y += "# Kalibr IMU noise model (continuous time, SI units), written by latent.\n";
  y += "# *_noise_density = white-noise density sigma/sqrt(f); *_random_walk = bias random-walk\n";
  y += "# density gamma*sqrt(f) (MATHS 1.4).\n";
  for (const auto& note : imu.notes) y += "# " + note + "\n";
  y += "#Accelerometers\n";
  y += "accelerometer_noise_density: " + shortest(imu.accelerometer_noise_density) +
       "  # [ m / s^2 / sqrt(Hz) ]   ( accel \"white noise\" )\n";
  y += "accelerometer_random_walk: " + shortest(imu.accelerometer_random_walk) +
       "  # [ m / s^3 / sqrt(Hz) ].  ( accel bias diffusion )\n";
  y += "#Gyroscopes\n";
  y += "gyroscope_noise_density: " + shortest(imu.gyroscope_noise_density) +
       "  # [ rad / s / sqrt(Hz) ]   ( gyro \"white noise\" )\n";
  y += "gyroscope_random_walk: " + shortest(imu.gyroscope_random_walk) +
       "  # [ rad / s^2 / sqrt(Hz) ] ( gyro bias diffusion )\n";
  y += "rostopic: " + imu.rostopic + "  # the IMU ROS topic\n";
  y += "update_rate: " + shortest(imu.update_rate) +
       "  # [ Hz ] (for discretisation of the values above)\n";
  return y;
}

void write_kalibr_imu_yaml(const std::filesystem::path& path, const KalibrImu& imu) {
  write_atomically(path, kalibr_imu_yaml(imu));
}

}  // namespace latent::io
