// latent kf --model model.yaml data.csv: Kalman filter (and RTS smoother) over a recorded series
// (MATHS 5). The YAML model gives either matrices — discrete (Phi, Q, H, R, x0, P0) or continuous
// (F, G, Qc, H, R, dt) — or a latent process model observed directly (`model: "RW+WN"`, `rate`).
// Writes states and covariances: CSV t, x_i…, P_ii…; JSON everything.
#include <cmath>
#include <string>

#include <fmt/core.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "kf_model.hpp"
#include "latent/core/error.hpp"
#include "latent/statespace/kalman_filter.hpp"
#include "latent/statespace/rts_smoother.hpp"

namespace latent::cli {
namespace {

struct KfArgs {
  std::string model_path;
  bool smooth = false;
};

void run(const InputArgs& in_args, const KfArgs& a, const OutputArgs& out) {
  if (!begin_run(out, {}, {in_args.path, a.model_path})) return;
  require_input_file(a.model_path, "--model");
  const KfModelFile file = read_kf_model_file(a.model_path);
  // One source of truth for the rate: --rate, or the file's rate/dt, or the time column; two that
  // differ are an error (build_kf_model checks the file's against the series').
  InputArgs in = in_args;
  if (file.rate_hz && in.rate_hz > 0 && std::abs(*file.rate_hz - in.rate_hz) > 1e-9 * in.rate_hz)
    throw InvalidArgument(
        fmt::format("--rate {} conflicts with the rate {} Hz of {} ('rate'/'dt'); give one of them",
                    in.rate_hz, *file.rate_hz, a.model_path));
  if (!(in.rate_hz > 0) && file.rate_hz && in.time_column.empty()) in.rate_hz = *file.rate_hz;
  const io::SeriesFile f = load_input(in, /*require_finite=*/false);  // NaN = missing observation
  if (f.series.empty()) throw InvalidArgument(in.path + ": no column selected");
  const statespace::DiscreteModel model = build_kf_model(file, f.series[0].rate_hz);
  const Eigen::Index m = static_cast<Eigen::Index>(f.series.size());
  if (m != model.obs_dim())
    throw InvalidArgument(fmt::format("{}: {} column(s) selected, but H of {} has {} rows", in.path,
                                      m, a.model_path, model.obs_dim()));
  const Eigen::Index T = static_cast<Eigen::Index>(f.series[0].size());
  Eigen::MatrixXd Z(T, m);
  for (Eigen::Index j = 0; j < m; ++j)
    for (Eigen::Index k = 0; k < T; ++k) {
      const double v = f.series[static_cast<std::size_t>(j)].samples[static_cast<std::size_t>(k)];
      if (std::isinf(v))
        throw InvalidArgument(fmt::format("{}: column {} row {} is {}, expected a number or NaN",
                                          in.path, f.series[static_cast<std::size_t>(j)].name, k,
                                          v));
      Z(k, j) = v;
    }
  const statespace::FilterResult r = statespace::kalman_filter(model, Z);
  if (r.status != Status::ok) throw EstimationFailed("Kalman filter: " + r.message);
  std::vector<Eigen::VectorXd> xs = r.x_filt;
  std::vector<Eigen::MatrixXd> Ps = r.P_filt;
  if (a.smooth) {
    const auto s = statespace::rts_smoother(r);
    if (s.status != Status::ok) throw EstimationFailed("RTS smoother: " + s.message);
    xs = s.x;
    Ps = s.P;
  }
  const double rate = f.series[0].rate_hz;
  const Eigen::Index n = model.state_dim();
  nlohmann::json j;
  j["file"] = in.path;
  j["model"] = a.model_path;
  j["estimate"] = a.smooth ? "smoothed" : "filtered";
  j["loglik"] = r.loglik;
  j["loglik_steps"] = r.loglik_steps;
  j["status"] = std::string(to_string(r.status));
  nlohmann::json steps = nlohmann::json::array();
  for (Eigen::Index k = 0; k < T; ++k) {
    nlohmann::json sk;
    sk["t"] = static_cast<double>(k) / rate;
    sk["x"] = std::vector<double>(xs[static_cast<std::size_t>(k)].data(),
                                  xs[static_cast<std::size_t>(k)].data() + n);
    nlohmann::json P = nlohmann::json::array();
    for (Eigen::Index i = 0; i < n; ++i) {
      std::vector<double> row(static_cast<std::size_t>(n));
      for (Eigen::Index c = 0; c < n; ++c)
        row[static_cast<std::size_t>(c)] = Ps[static_cast<std::size_t>(k)](i, c);
      P.push_back(row);
    }
    sk["P"] = P;
    const double nis = r.nis[k];
    sk["nis"] = std::isnan(nis) ? nlohmann::json(nullptr) : nlohmann::json(nis);
    steps.push_back(sk);
  }
  j["steps"] = steps;
  auto csv = [&] {
    std::string s = "t";
    for (Eigen::Index i = 0; i < n; ++i) s += fmt::format(",x_{}", i);
    for (Eigen::Index i = 0; i < n; ++i) s += fmt::format(",P_{}{}", i, i);
    s += "\n";
    for (Eigen::Index k = 0; k < T; ++k) {
      s += fmt::format("{:.17g}", static_cast<double>(k) / rate);
      for (Eigen::Index i = 0; i < n; ++i)
        s += fmt::format(",{:.17g}", xs[static_cast<std::size_t>(k)][i]);
      for (Eigen::Index i = 0; i < n; ++i)
        s += fmt::format(",{:.17g}", Ps[static_cast<std::size_t>(k)](i, i));
      s += "\n";
    }
    return s;
  };
  auto table = [&] {
    fmt::print("{} states, {} steps, log-likelihood {:.6f} ({} steps counted), status {}\n", n, T,
               r.loglik, r.loglik_steps, to_string(r.status));
    fmt::print("last {} state:", a.smooth ? "smoothed" : "filtered");
    for (Eigen::Index i = 0; i < n; ++i)
      fmt::print(" x_{} = {:.6g} (sd {:.3g})", i, xs.back()[i], std::sqrt(Ps.back()(i, i)));
    fmt::print("\n");
  };
  emit(out, j, csv, table);
}

}  // namespace
}  // namespace latent::cli

void register_kf_command(CLI::App& app) {
  using namespace latent::cli;
  auto* cmd = app.add_subcommand(
      "kf", "Kalman filter / RTS smoother over a series (states and covariances)");
  auto in = std::make_shared<InputArgs>();
  auto a = std::make_shared<KfArgs>();
  auto out = std::make_shared<OutputArgs>();
  cmd->add_option("--model", a->model_path,
                  "YAML model: Phi, Q, H, R, P0 (x0, diffuse optional); or F, Qc, H, R, P0 (G, x0, "
                  "diffuse optional) with dt [s] or rate [Hz]; or model: \"RW(...)+WN(...)\" "
                  "(rate [Hz] optional). The rate comes from one place: the file, --rate or "
                  "--time-column")
      ->required()
      ->check(file_name());
  cmd->add_flag("--smooth", a->smooth, "Write RTS-smoothed states instead of filtered ones");
  add_input_args(*cmd, *in);
  add_output_args(*cmd, *out, "the states");
  cmd->callback([in, a, out] { run(*in, *a, *out); });
}
