#include "kf_model.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/core.h>

#include "latent/core/error.hpp"
#include "latent/core/message.hpp"
#include "latent/process/model.hpp"
#include "latent/statespace/discretise.hpp"
#include "latent/statespace/process_state_space.hpp"

namespace latent::cli {
namespace {

const std::set<std::string> kKeys = {"model", "rate", "Phi", "Q",  "H",       "R", "x0",
                                     "P0",    "F",    "G",   "Qc", "diffuse", "dt"};

double positive_number(const YAML::Node& n, const std::string& key, const std::string& file,
                       const char* unit) {
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throw InvalidArgument(fmt::format("{}: key '{}' is '{}', expected a number [{}]", file, key,
                                      n.IsScalar() ? n.Scalar() : "(not a scalar)", unit));
  }
  if (!std::isfinite(v) || !(v > 0))
    throw InvalidArgument(
        fmt::format("{}: key '{}' is {}, expected a finite number > 0 [{}]", file, key, v, unit));
  return v;
}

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
  if (M.size() == 0)
    throw InvalidArgument(fmt::format("{}: key '{}' is empty, expected a matrix", file, key));
  if (rows > 0 && cols > 0 && (M.rows() != rows || M.cols() != cols))
    throw InvalidArgument(fmt::format("{}: key '{}' is {}x{}, expected {}x{}", file, key, M.rows(),
                                      M.cols(), rows, cols));
  return M;
}

}  // namespace

KfModelFile parse_kf_model_file(const std::string& text, const std::string& file) {
  KfModelFile f;
  f.file = file;
  try {
    f.root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw IoError(fmt::format("{}: not valid YAML: {}", file, e.what()));
  }
  // A model file as `fit`/`select --model-out` and `imu` write it for one column: a bare model line
  // (a YAML scalar after its '#' comments) is the process form, `model: <line>`.
  if (f.root.IsScalar()) {
    YAML::Node m(YAML::NodeType::Map);
    m["model"] = f.root.Scalar();
    f.root = m;
  }
  if (!f.root.IsMap())
    throw InvalidArgument(fmt::format(
        "{}: expected a YAML mapping of keys (or a model file with one bare model line)", file));
  std::set<std::string> seen;
  for (const auto& kv : f.root) {
    if (!kv.first.IsScalar()) throw InvalidArgument(fmt::format("{}: a key is not a name", file));
    const std::string key = kv.first.Scalar();
    if (!kKeys.contains(key))
      throw InvalidArgument(fmt::format(
          "{}: unknown key '{}'; expected Phi, Q, H, R, P0, x0, diffuse (discrete), F, G, Qc, dt "
          "(continuous), model, rate",
          file, key));
    if (!seen.insert(key).second)
      throw InvalidArgument(fmt::format("{}: key '{}' is given twice", file, key));
  }
  const bool discrete = seen.contains("Phi"), continuous = seen.contains("F"),
             process = seen.contains("model");
  if (discrete + continuous + process != 1)
    throw InvalidArgument(fmt::format(
        "{}: expected exactly one of 'Phi' (discrete), 'F' (continuous) or 'model' (process)",
        file));
  for (const char* k : {"Q"}) {
    if (!discrete && seen.contains(k))
      throw InvalidArgument(
          fmt::format("{}: key '{}' belongs to the discrete form (Phi)", file, k));
  }
  for (const char* k : {"G", "Qc", "dt"}) {
    if (!continuous && seen.contains(k))
      throw InvalidArgument(
          fmt::format("{}: key '{}' belongs to the continuous form (F)", file, k));
  }
  if (process) {
    for (const char* k : {"H", "R", "x0", "P0", "diffuse"})
      if (seen.contains(k))
        throw InvalidArgument(fmt::format(
            "{}: key '{}' is not used with 'model' (the state space comes from the model)", file,
            k));
  }
  if (f.root["rate"]) f.rate_hz = positive_number(f.root["rate"], "rate", file, "Hz");
  if (f.root["dt"]) {
    const double dt = positive_number(f.root["dt"], "dt", file, "s");
    if (f.rate_hz && std::abs(*f.rate_hz * dt - 1.0) > 1e-9)
      throw InvalidArgument(fmt::format(
          "{}: 'dt: {}' and 'rate: {}' disagree (expected dt = 1/rate)", file, dt, *f.rate_hz));
    f.rate_hz = 1.0 / dt;
  }
  return f;
}

KfModelFile read_kf_model_file(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw IoError(fmt::format("{}: cannot open the model file", file));
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_kf_model_file(ss.str(), file);
}

statespace::DiscreteModel build_kf_model(const KfModelFile& f, double rate_hz) {
  const std::string& file = f.file;
  const YAML::Node& root = f.root;
  if (!std::isfinite(rate_hz) || !(rate_hz > 0))
    throw InvalidArgument(fmt::format("{}: sampling rate {} Hz, expected > 0", file, rate_hz));
  if (f.rate_hz && std::abs(*f.rate_hz - rate_hz) > 1e-9 * rate_hz)
    throw InvalidArgument(fmt::format(
        "{}: the model file says rate {} Hz but the series is at {} Hz; give one rate (the file's "
        "'rate'/'dt' or --rate), not two that differ",
        file, *f.rate_hz, rate_hz));
  if (root["model"]) {
    std::string text;
    try {
      text = root["model"].as<std::string>();
    } catch (const YAML::Exception&) {
      throw InvalidArgument(fmt::format("{}: key 'model' must be a model text", file));
    }
    process::Model m;
    try {
      m = process::Model::parse(text);
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(fmt::format("{}: key 'model': {}", file, e.what()));
    }
    m.set_rate_hz(rate_hz);
    if (!m.has_values())
      throw InvalidArgument(fmt::format("{}: key 'model' \"{}\" needs values for every parameter",
                                        file, truncate_for_message(m.to_string())));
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
    if (F.cols() != n)
      throw InvalidArgument(
          fmt::format("{}: key 'F' is {}x{}, expected a square matrix", file, F.rows(), F.cols()));
    const Eigen::MatrixXd G = read_matrix(root, "G", file, n, 0, false);
    if (G.size() && G.rows() != n)
      throw InvalidArgument(
          fmt::format("{}: key 'G' has {} rows, expected {} (as F)", file, G.rows(), n));
    const Eigen::Index q = G.size() ? G.cols() : n;
    const Eigen::MatrixXd Qc = read_matrix(root, "Qc", file, q, q);
    const auto disc = statespace::discretise(F, G, Qc, 1.0 / rate_hz);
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
    const YAML::Node dn = root["diffuse"];
    if (!dn.IsSequence() || dn.size() != static_cast<std::size_t>(n))
      throw InvalidArgument(
          fmt::format("{}: key 'diffuse' expected a list of {} true/false values", file, n));
    try {
      for (const auto& v : dn) d.diffuse.push_back(v.as<bool>());
    } catch (const YAML::Exception&) {
      throw InvalidArgument(fmt::format("{}: key 'diffuse' expected true/false values", file));
    }
  }
  try {
    d.validate();
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(fmt::format("{}: {}", file, e.what()));
  }
  return d;
}

}  // namespace latent::cli
