#pragma once
// A whole INS or INS/GNSS run over recorded (or emulated) IMU samples and GNSS fixes
// (docs/navigation.md "latent nav run"), and the readers of the IMU and GNSS files.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "latent/core/status.hpp"
#include "latent/nav/loosely_coupled_ekf.hpp"

namespace latent::nav {

// IMU samples as `latent nav emulate` writes them: sample i is the mean angular rate [rad/s] and
// specific force [m/s²] over (time_s[i−1], time_s[i]]; the first interval starts at the run's
// initial epoch.
struct ImuSamples {
  std::vector<double> time_s;
  std::vector<Eigen::Vector3d> gyro_rad_s;
  std::vector<Eigen::Vector3d> accel_m_s2;
};

// Reads time_s (or t_s), gyro_x..z, accel_x..z (units in the header are not converted: rad/s and
// m/s² expected). Throws IoError/InvalidArgument naming file, line and value (time not strictly
// increasing, missing columns, non-finite values).
ImuSamples read_imu(const std::filesystem::path& path);

struct GnssFix {
  double time_s = 0.0;
  Geodetic antenna;
  // Antenna velocity over the Earth, NED [m/s], when the receiver gives it (a second update).
  std::optional<Eigen::Vector3d> velocity_n;
};
// Reads t_s plus x_N_m, x_E_m, x_D_m (NED about `origin`, default course_origin) or lat_rad,
// lon_rad, alt_m (lat_deg/lon_deg accepted), and, when all three are there, v_N_m_s, v_E_m_s,
// v_D_m_s. Same errors as read_imu.
std::vector<GnssFix> read_gnss(const std::filesystem::path& path,
                               const std::optional<Geodetic>& origin = std::nullopt);

struct InsRunOptions {
  LooselyCoupledOptions filter;
  double gnss_sigma_m = 0.02;             // 1σ of each NED component of a fix [m]
  double gnss_velocity_sigma_m_s = 0.05;  // 1σ of each NED component of a fix's velocity [m/s]
  bool keep_epochs = true;                // false: only the initial and the last epoch (nav::tune)
};

struct InsEpoch {
  NavState state;
  Eigen::Matrix<double, 9, 1> sigma;  // 1σ of δr (NED m), δv (NED m/s), ψ (rad)
};

struct InsRunResult {
  Status status = Status::ok;  // not_positive_definite if an update's S was not
  std::string message;
  std::vector<InsEpoch> epochs;   // the initial epoch, then one per IMU sample
  std::size_t gnss_used = 0;      // fixes applied
  std::size_t velocity_used = 0;  // of which with a velocity update
  double loglik = 0.0;            // Σ over the fixes of the innovations' Gaussian log-likelihood
  double seconds = 0.0;           // wall time of the run
};

// Mechanisation and filter from `initial` over the IMU samples; each fix is applied at the IMU
// epoch nearest to it (within half an IMU interval), its position moved by the estimated velocity
// over the time difference. Throws InvalidArgument if the first IMU time is not after the initial
// epoch, or if GNSS fixes were given and none lies inside the run.
InsRunResult run_ins(const NavState& initial, const ImuSamples& imu,
                     const std::vector<GnssFix>& gnss, const InsRunOptions& options);

}  // namespace latent::nav
