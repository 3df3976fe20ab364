#pragma once
// Kalibr `imu.yaml` export (MATHS §1.4): continuous-time noise densities in SI units.
#include <filesystem>
#include <string>
#include <vector>

namespace latent::io {

struct KalibrImu {
  double gyroscope_noise_density = 0.0;      // white-noise density σ/√f [rad/s/√Hz]
  double gyroscope_random_walk = 0.0;        // bias random-walk density γ·√f [rad/s²/√Hz]
  double accelerometer_noise_density = 0.0;  // [m/s²/√Hz]
  double accelerometer_random_walk = 0.0;    // [m/s³/√Hz]
  double update_rate = 0.0;                  // IMU sampling rate [Hz]
  std::string rostopic = "/imu0";            // ROS topic of the IMU messages
  std::vector<std::string> notes;            // extra header comment lines (no line breaks)
};

// The file's text. Throws InvalidArgument unless every density is finite and ≥ 0, the rate finite
// and > 0, the topic non-empty without line breaks, and no note has a line break.
std::string kalibr_imu_yaml(const KalibrImu& imu);
// Writes kalibr_imu_yaml(imu) atomically. Throws InvalidArgument unless every density is finite and
// ≥ 0, the rate finite and > 0 and the topic non-empty without line breaks; IoError if the file
// cannot be written (atomic write).
void write_kalibr_imu_yaml(const std::filesystem::path& path, const KalibrImu& imu);

}  // namespace latent::io
