// latent kf --model model.yaml data.csv: Kalman filter (and RTS smoother) over a recorded series
// (MATHS 5). The YAML model gives either matrices — discrete (Phi, Q, H, R, x0, P0) or continuous
// (F, G, Qc, H, R, dt) — or a latent process model observed directly (`model: "RW+WN"`, `rate`).
// Writes states and covariances: CSV t, x_i…, P_ii…; JSON everything.
#include <cmath>
#include <string>

#include <fmt/core.h>
#include <yaml-cpp/yaml.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "latent/core/error.hpp"
#include "latent/process/model.hpp"
#include "latent/statespace/discretise.hpp"
#include "latent/statespace/kalman_filter.hpp"
#include "latent/statespace/process_state_space.hpp"
#include "latent/statespace/rts_smoother.hpp"

namespace latent::cli {
namespace {

struct KfArgs {
  std::string model_path;
  bool smooth = false;
};

// A matrix from YAML: a scalar (1×1), a flat list (column vector) or a list of rows.
Eigen::MatrixXd read_matrix(const YAML::Node& root, const std::string& key, const std::string& file,
                            Eigen::Index rows, Eigen::Index cols, bool required = true) {
  const YAML::Node n = root[key];
  if (!n) {
    if (required)
      throw InvalidArgument(
          fmt::format("{}: key '{}' missing, expected a {}x{} matrix", file, key, rows, cols));
    return {};
  }
  Eigen::MatrixXd M;
  try {
    if (n.IsScalar()) {
      M = Eigen::MatrixXd::Constant(1, 1, n.as<double>());
    } else if (n.IsSequence() && n.size() > 0 && n[0].IsScalar()) {
      M.resize(static_cast<Eigen::Index>(n.size()), 1);
      for (std::size_t i = 0; i < n.size(); ++i)
        M(static_cast<Eigen::Index>(i), 0) = n[i].as<double>();
    } else if (n.IsSequence() && n.size() > 0) {
      const std::size_t c = n[0].size();
      M.resize(static_cast<Eigen::Index>(n.size()), static_cast<Eigen::Index>(c));
      for (std::size_t i = 0; i < n.size(); ++i) {
        if (!n[i].IsSequence() || n[i].size() != c)
          throw InvalidArgument(fmt::format("{}: key '{}' row {} has {} entries, expected {}", file,
                                            key, i, n[i].size(), c));
        for (std::size_t j = 0; j < c; ++j)
          M(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = n[i][j].as<double>();
      }
    } else {
      throw InvalidArgument(
          fmt::format("{}: key '{}' is empty, expected a {}x{} matrix", file, key, rows, cols));
    }
  } catch (const YAML::Exception& e) {
    throw InvalidArgument(fmt::format("{}: key '{}': {} (expected numbers)", file, key, e.what()));
  }
  if (rows > 0 && cols > 0 && (M.rows() != rows || M.cols() != cols))
    throw InvalidArgument(fmt::format("{}: key '{}' is {}x{}, expected {}x{}", file, key, M.rows(),
                                      M.cols(), rows, cols));
  return M;
}

statespace::DiscreteModel read_model(const std::string& file, double& rate_hz) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw IoError(fmt::format("{}: cannot open the model file", file));
  } catch (const YAML::Exception& e) {
    throw IoError(fmt::format("{}: not valid YAML: {}", file, e.what()));
  }
  if (!root.IsMap())
    throw InvalidArgument(fmt::format("{}: expected a YAML mapping of keys", file));
  if (root["rate"]) rate_hz = root["rate"].as<double>();
  if (root["model"]) {
    process::Model m = process::Model::parse(root["model"].as<std::string>());
    if (rate_hz > 0) m.set_rate_hz(rate_hz);
    if (!m.has_values())
      throw InvalidArgument(fmt::format("{}: key 'model' \"{}\" needs values for every parameter",
                                        file, m.to_string()));
    const auto s = statespace::process_state_space(m);
    if (s.has_drift)
      throw InvalidArgument(
          fmt::format("{}: key 'model' has DR; kf takes models without drift", file));
    return s.model;
  }
  statespace::DiscreteModel d;
  if (root["F"]) {
    const Eigen::MatrixXd F = read_matrix(root, "F", file, 0, 0);
    const Eigen::Index n = F.rows();
    if (!root["dt"] && !(rate_hz > 0))
      throw InvalidArgument(
          fmt::format("{}: continuous model (F) needs key 'dt' [s] or 'rate'", file));
    const double dt = root["dt"] ? root["dt"].as<double>() : 1.0 / rate_hz;
    if (!(rate_hz > 0)) rate_hz = 1.0 / dt;
    const Eigen::MatrixXd G = read_matrix(root, "G", file, n, 0, false);
    const Eigen::Index q = G.size() ? G.cols() : n;
    const Eigen::MatrixXd Qc = read_matrix(root, "Qc", file, q, q);
    const auto disc = statespace::discretise(F, G, Qc, dt);
    d.system.Phi = disc.Phi;
    d.system.Q = disc.Q;
  } else {
    d.system.Phi = read_matrix(root, "Phi", file, 0, 0);
    const Eigen::Index n = d.system.Phi.rows();
    d.system.Q = read_matrix(root, "Q", file, n, n);
  }
  const Eigen::Index n = d.system.Phi.rows();
  d.system.H = read_matrix(root, "H", file, 0, 0);
  if (d.system.H.cols() != n && d.system.H.rows() == n && d.system.H.cols() == 1)
    d.system.H.transposeInPlace();  // a flat list for a single observation row
  d.system.R = read_matrix(root, "R", file, d.system.H.rows(), d.system.H.rows());
  d.x0 =
      root["x0"] ? Eigen::VectorXd(read_matrix(root, "x0", file, n, 1)) : Eigen::VectorXd::Zero(n);
  d.P0 = read_matrix(root, "P0", file, n, n);
  if (root["diffuse"]) {
    for (const auto& v : root["diffuse"]) d.diffuse.push_back(v.as<bool>());
  }
  d.validate();
  return d;
}

void run(const InputArgs& in_args, const KfArgs& a, const OutputArgs& out) {
  double model_rate = 0.0;
  const statespace::DiscreteModel model = read_model(a.model_path, model_rate);
  InputArgs in = in_args;
  if (!(in.rate_hz > 0) && model_rate > 0) in.rate_hz = model_rate;
  const io::SeriesFile f = load_input(in, /*require_finite=*/false);  // NaN = missing observation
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
  cmd->add_option(
         "--model", a->model_path,
         "YAML model: Phi/Q/H/R/x0/P0, or F/G/Qc/H/R with dt, or model: \"RW+WN\" with rate")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_flag("--smooth", a->smooth, "Write RTS-smoothed states instead of filtered ones");
  add_input_args(*cmd, *in);
  add_output_args(*cmd, *out, "the states");
  cmd->callback([in, a, out] { run(*in, *a, *out); });
}
