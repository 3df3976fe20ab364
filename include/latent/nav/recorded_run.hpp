#pragma once
// A recorded drive without attitude truth (docs/navigation.md "A real drive"): IMU samples and
// GNSS fixes from RTKLIB logs, a coarse alignment from a static lead-in and the GNSS course, and
// the comparison of the coasting solution with the fixes withheld during artificial outages.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "latent/nav/attitude.hpp"
#include "latent/nav/ins_run.hpp"
#include "latent/nav/rtklib.hpp"

namespace latent::nav {

inline constexpr double standard_gravity_m_s2 = 9.80665;  // the unit g

struct RtklibImuImport {
  double delay_s = 0.0;                                // added to every IMU time [s]
  Eigen::Matrix3d C_bi = Eigen::Matrix3d::Identity();  // IMU axes → body (forward, right, down)
};
// IMU samples of a raw IMU log recorded with an RTKLIB time tag. A line's time is the GPST at
// which the log reached its first byte (rtklib_time_at at the line's crlf_offset). Those arrival
// times jitter with the host's buffering (steps of 8–11 ms for a 10 ms IMU), so they are replaced
// by the least-squares line in the IMU's own tick (a steady clock), plus delay_s; the slope is
// reported in `seconds_per_tick` (nullptr: not). Units: g → m/s² (standard_gravity_m_s2), deg/s →
// rad/s; then rotated by C_bi. Sample i is taken as the mean over (t[i−1], t[i]] (ImuSamples).
// InvalidArgument: fewer than 2 samples, or a fitted clock off 1 ms per tick by more than 1 %.
ImuSamples imu_from_rtklib(const RtklibImuLog& log, const RtklibTimeTag& tag,
                           const RtklibImuImport& import, double* seconds_per_tick = nullptr);

struct RtklibGnssImport {
  int max_q = 1;         // solution quality kept: 1 fixed, 2 float, …
  double rate_hz = 0.0;  // at most one fix per 1/rate_hz s (the first at or after each multiple)
};
// Fixes from RTKLIB solutions: position (heights as the file has them: this data set's are above
// mean sea level, which shifts gravity by 3·10⁻⁶ g per metre of geoid height — 5·10⁻⁵ g here,
// below the accelerometers' bias), and the NED velocity (N, E, −Up) when the file has it.
std::vector<GnssFix> gnss_from_rtklib(const std::vector<RtklibSolution>& solutions,
                                      const RtklibGnssImport& import);

struct AlignmentOptions {
  double static_speed_m_s = 0.1;  // the lead-in: IMU samples before the first faster fix
  double moving_speed_m_s = 5.0;  // heading from the first fix faster than this
  Eigen::Vector3d lever_arm_b = Eigen::Vector3d::Zero();  // IMU → GNSS antenna, body [m]
};
struct Alignment {
  NavState state;  // at the first fix faster than moving_speed_m_s
  double static_end_s = 0.0;
  std::size_t static_samples = 0;
  Euler levelled;                                             // roll, pitch of the lead-in
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();  // mean gyro − Earth rate
  Eigen::Vector3d gyro_sd_rad_s = Eigen::Vector3d::Zero();    // sample sd over the lead-in
  Eigen::Vector3d accel_sd_m_s2 = Eigen::Vector3d::Zero();    // sample sd over the lead-in
};
// Coarse alignment without attitude truth, for a land vehicle that starts at rest:
// - roll and pitch by levelling the mean specific force of the lead-in (f^b = −C_bn g^n);
// - the gyro bias as the lead-in's mean rate minus the Earth rate resolved in that attitude;
// - heading from the course over ground of the first fix faster than moving_speed_m_s (a car's
//   body x axis is along its velocity), roll and pitch kept from the lead-in (the road's slope
//   and the suspension change them: the filter's initial σ must cover it);
// - position (the antenna moved back by C_nb·l) and velocity from that fix.
// InvalidArgument: fewer than 100 IMU samples in the lead-in, or no fix fast enough after it.
Alignment align_static_then_course(const ImuSamples& imu, const std::vector<GnssFix>& gnss,
                                   const AlignmentOptions& options);

// The samples strictly after time t, each gyro sample minus `gyro_bias`.
ImuSamples imu_after(const ImuSamples& imu, double t, const Eigen::Vector3d& gyro_bias_rad_s);

struct Outage {
  double start_s = 0.0;
  double length_s = 0.0;
};
// `gnss` without the fixes inside any outage [start, start + length].
std::vector<GnssFix> withhold(const std::vector<GnssFix>& gnss, const std::vector<Outage>& outages);

struct OutageCheck {  // one withheld fix
  double time_s = 0.0;
  Eigen::Vector3d error_ned = Eigen::Vector3d::Zero();  // run's antenna − fix [m]
  Eigen::Vector3d sigma_ned = Eigen::Vector3d::Zero();  // the run's position 1σ there [m]
};
struct OutageResult {
  Outage outage;
  std::vector<OutageCheck> checks;  // in time order
  double max_horizontal_m = 0.0;
  double end_horizontal_m = 0.0, end_sigma_horizontal_m = 0.0;  // last check; √(σ_N² + σ_E²)
  double end_vertical_m = 0.0, end_sigma_vertical_m = 0.0;
};
// The run's antenna position against the fixes of `truth` inside each outage: the epoch nearest
// to the fix time, moved by its velocity over the time difference, plus C_nb·l, minus the fix;
// with the epoch's position σ. InvalidArgument: an outage outside the run, or with no fix.
std::vector<OutageResult> compare_outages(const InsRunResult& run,
                                          const std::vector<GnssFix>& truth,
                                          const std::vector<Outage>& outages,
                                          const Eigen::Vector3d& lever_arm_b);

}  // namespace latent::nav
