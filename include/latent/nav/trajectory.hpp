#pragma once
// Reference trajectories (docs/navigation.md "Trajectory files"): time, geodetic position and
// ZYX Euler attitude per epoch, read from the smac_navigation CSV formats
//   NED:         t_s, x_N_m, x_E_m, x_D_m, roll_rad, pitch_rad, yaw_rad  (tangent plane at an
//   origin) ellipsoidal: t_s, lat_rad, lon_rad, alt_m, roll_rad, pitch_rad, yaw_rad
// (angles may also be given in degrees as *_deg columns), and their smooth interpolant.
#include <filesystem>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "latent/nav/attitude.hpp"
#include "latent/nav/earth.hpp"

namespace latent::nav {

// The origin of the course's NED trajectories: 0.81278354095 rad, 0.11416341074 rad, 517.891 m,
// i.e. 46.56906655° N, 6.54108161° E to the README's 8 decimals (which are 0.46 mm off). These
// radian values are example_5's first ellipsoidal sample, whose NED form is (0, 0, 0); with them
// every NED file is the tangent-plane image of its ellipsoidal twin to 4e-9 m
// (tests/nav/nav_reference_test.cpp).
inline constexpr Geodetic course_origin{0.81278354095, 0.11416341074, 517.891};

// |pitch| must stay below 90° − this margin [rad] (≈ 0.057°): Euler ZYX is singular at ±90°, and
// near it roll and yaw (and their interpolation) amplify any error by 1/cos(pitch).
inline constexpr double pitch_margin_rad = 1e-3;
// At least this many epochs: the interpolant is a cubic, and the mechanisation's two-sample terms
// need a previous interval.
inline constexpr std::size_t min_trajectory_epochs = 3;

struct Trajectory {
  std::vector<double> time_s;      // strictly increasing [s]
  std::vector<Geodetic> position;  // geodetic, WGS-84
  std::vector<Euler> attitude;     // ZYX; roll and yaw unwrapped (continuous)
  std::string source;              // file name, for messages
  bool ned = false;                // read from a NED file (then `origin` is its origin)
  Geodetic origin;

  std::size_t size() const { return time_s.size(); }
};

struct TrajectoryReadOptions {
  // Origin of a NED file's tangent plane; default course_origin. Must be empty for an ellipsoidal
  // file (InvalidArgument otherwise: an origin that would be ignored is a mistake).
  std::optional<Geodetic> origin;
};

// Reads a trajectory file (plain or gzip). Throws IoError (unreadable, malformed number: names
// file, line, column, value) or InvalidArgument (missing columns, too few epochs, time not
// strictly increasing, |pitch| ≥ 90° − pitch_margin_rad; naming file, line and value).
Trajectory read_trajectory(const std::filesystem::path& path,
                           const TrajectoryReadOptions& options = {});

// The same checks on a trajectory built in code (messages name the epoch index); unwraps roll and
// yaw in place.
void validate_trajectory(Trajectory& trajectory);

// Natural cubic splines through every epoch of (φ, λ, h) and of (roll, pitch, yaw): C² in time, so
// velocity and acceleration are continuous. At an epoch the interpolant equals the sample.
class TrajectoryInterpolant {
 public:
  explicit TrajectoryInterpolant(const Trajectory& trajectory);
  ~TrajectoryInterpolant();
  TrajectoryInterpolant(TrajectoryInterpolant&&) noexcept;
  TrajectoryInterpolant& operator=(TrajectoryInterpolant&&) noexcept;

  double start_s() const;
  double end_s() const;
  Geodetic position(double t_s) const;
  // v^n = [(R_N+h)φ̇, (R_E+h)cos φ λ̇, −ḣ] [m/s].
  Eigen::Vector3d velocity_n(double t_s) const;
  // The second time derivatives of the position splines in metres: [(R_N+h)φ̈, (R_E+h)cos φ λ̈,
  // −ḧ] [m/s²] (they set the position bound of the round trip, emulate.hpp).
  Eigen::Vector3d position_second_derivative_m_s2(double t_s) const;
  Euler attitude(double t_s) const;

 private:
  struct Splines;
  std::unique_ptr<Splines> s_;
};

}  // namespace latent::nav
