#pragma once
// The functional (trajectory) model of a GNSS coordinate series (MATHS §7, METHODS §2.1):
// intercept, trend about the mid epoch, annual and semi-annual sinusoids, Heaviside steps and
// post-seismic relaxation, on the full regular grid from the first to the last epoch. Days missing
// from the grid are rows of zeros (the observation mask), so every later computation is exact for
// the observed pattern of gaps, whatever its law.
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace latent::regression {

enum class Relaxation { exponential, logarithmic };

struct PostSeismic {
  double mjd = 0.0;                           // epoch of the earthquake [MJD]
  double tau_days = 365.25;                   // relaxation time [days]
  Relaxation kind = Relaxation::exponential;  // 1 − e^{−Δt/τ} or ln(1 + Δt/τ), Δt ≥ 0
};

struct TrajectoryModel {
  int seasonal = 1;               // 0: none, 1: annual, 2: annual + semi-annual
  double year_days = 365.25;      // period of the annual term [days]
  std::vector<double> steps_mjd;  // Heaviside steps [MJD], each inside the span
  std::vector<PostSeismic> postseismic;
};

// The trajectory model of one station from its sources of steps (METHODS §2.1): `user_steps`
// (the command line: each must lie inside the span, else build_design refuses it), the file's own
// offsets and a steps file's entries (kept inside the span (t0, t1], the others listed in
// `dropped`: a network's files hold every station's history). Steps closer than 1e-6 day are one.
// With `relaxation`, each earthquake of the steps file also gets a post-seismic term of that kind
// and time.
struct StepSource {
  double mjd = 0.0;
  bool earthquake = false;
};
TrajectoryModel assemble_trajectory(double t0, double t1, int seasonal,
                                    const std::vector<double>& user_steps,
                                    const std::vector<double>& header_offsets,
                                    const std::vector<StepSource>& file_steps,
                                    const PostSeismic* relaxation,
                                    std::vector<std::string>* dropped);

struct Design {
  std::vector<double> grid_mjd;         // t_0 + kΔ, k = 0 .. n − 1: the full grid
  std::vector<unsigned char> observed;  // 1 where the grid day has a value
  Eigen::VectorXd y;                    // on the grid, 0 where missing
  Eigen::MatrixXd X;                    // n × p on the grid, rows of missing days are 0
  Eigen::MatrixXd X_all;                // the same with every row filled (for the fitted curve)
  std::vector<std::string> names;  // "intercept", "trend", "annual_sin", ..., "step_55285", ...
  std::vector<std::string> units;  // with the series unit ◇ and days: "◇", "◇/day", ...
  double t_ref_mjd = 0.0;          // trend reference: midpoint of the first and last epoch
  double sampling_days = 1.0;      // Δ
  std::size_t n_observed = 0;
  double missing_fraction() const;
};

// Builds the design on the grid of step `sampling_days`. `mjd` must be strictly increasing and on
// the grid (within 1 % of Δ; a PBO epoch at 12:00 is fine). A step starts on the first grid day >
// its epoch − 1e-6 (METHODS §2.1). Throws InvalidArgument naming the problem: fewer observed epochs
// than columns + 2, an epoch off the grid, a step or earthquake outside the span (the first and
// last epochs are observed, so a step inside it has observed days on both sides), duplicated
// steps, a seasonal order other than 0, 1, 2, or a
// rank-deficient design (columns that the observed days cannot tell apart, e.g. a step inside a gap
// that also holds another step).
Design build_design(std::span<const double> mjd, std::span<const double> value,
                    const TrajectoryModel& model, double sampling_days = 1.0,
                    const std::string& unit = "m");

}  // namespace latent::regression
