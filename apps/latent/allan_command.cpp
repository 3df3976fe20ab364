// latent allan FILE: Allan-family deviations per column with EDF-based confidence intervals.
#include <fmt/core.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "latent/core/error.hpp"
#include "latent/variance/allan_variance.hpp"
#include "text_table.hpp"

namespace latent::cli {
namespace {

struct AllanArgs {
  std::string type = "overlapping";
  std::string taus = "octave";
  double confidence = 0.95;
  int noise_alpha = 99;  // 99 = identify per τ
  bool no_ci = false;
  std::string data = "rate";
};

variance::AllanType parse_type(const std::string& s) {
  if (s == "overlapping") return variance::AllanType::overlapping;
  if (s == "non-overlapping") return variance::AllanType::non_overlapping;
  if (s == "modified") return variance::AllanType::modified;
  if (s == "hadamard") return variance::AllanType::hadamard;
  throw UsageError("--type " + s + ": expected overlapping, non-overlapping, modified or hadamard");
}

variance::TauGrid parse_grid(const std::string& s) {
  variance::TauGrid g;
  if (s == "octave") return g;
  if (s == "decade") {
    g.kind = variance::TauGridKind::decade;
    return g;
  }
  if (s == "all") {
    g.kind = variance::TauGridKind::all;
    return g;
  }
  const std::string suffix = "-per-decade";
  if (s.size() > suffix.size() && s.ends_with(suffix)) {
    const std::string k = s.substr(0, s.size() - suffix.size());
    int n = 0;
    try {
      std::size_t used = 0;
      n = std::stoi(k, &used);
      if (used != k.size()) n = 0;
    } catch (const std::exception&) {
      n = 0;
    }
    if (n >= 1 && n <= 1000) {
      g.kind = variance::TauGridKind::per_decade;
      g.per_decade = n;
      return g;
    }
    throw UsageError("--taus " + s + ": N-per-decade takes 1 ≤ N ≤ 1000");
  }
  throw UsageError("--taus " + s +
                   ": expected octave, decade, all or N-per-decade (e.g. 10-per-decade)");
}

const char* type_label(variance::AllanType t) {
  switch (t) {
    case variance::AllanType::overlapping:
      return "overlapping Allan";
    case variance::AllanType::non_overlapping:
      return "non-overlapping Allan";
    case variance::AllanType::modified:
      return "modified Allan";
    case variance::AllanType::hadamard:
      return "overlapping Hadamard";
    case variance::AllanType::hadamard_non_overlapping:
      return "Hadamard";
  }
  return "";
}

void run(const InputArgs& in, const AllanArgs& a, const OutputArgs& out) {
  variance::AllanOptions opt;
  opt.type = parse_type(a.type);
  opt.taus = parse_grid(a.taus);
  opt.confidence = a.confidence;
  opt.intervals = !a.no_ci;
  if (a.noise_alpha != 99) opt.noise_alpha = a.noise_alpha;
  if (!begin_run(out, {}, {in.path})) return;
  const io::SeriesFile f = load_input(in);
  std::vector<variance::AllanResult> results;
  for (const auto& s : f.series) {
    if (a.data == "phase") {
      results.push_back(variance::allan_variance_phase(s.samples, 1.0 / s.rate_hz, opt));
    } else {
      results.push_back(variance::allan_variance(s.samples, s.rate_hz, opt));
    }
    // No cluster size fits the series: an empty table with exit 0 would read as success.
    if (results.back().m.empty())
      throw InvalidArgument(
          fmt::format("{}: column '{}' has {} sample(s): too short for one {} cluster{}", in.path,
                      s.name, s.size(), type_label(opt.type),
                      results.back().message.empty() ? "" : " (" + results.back().message + ")"));
  }
  nlohmann::json j;
  j["file"] = in.path;
  j["type"] = a.type;
  j["taus"] = a.taus;
  j["confidence"] = a.confidence;
  j["data"] = a.data;
  for (std::size_t c = 0; c < results.size(); ++c) {
    const auto& r = results[c];
    nlohmann::json jc;
    jc["column"] = f.series[c].name;
    jc["unit"] = f.series[c].unit;
    jc["rate_hz"] = r.rate_hz;
    jc["status"] = std::string(to_string(r.status));
    if (!r.message.empty()) jc["message"] = r.message;
    jc["cluster_samples"] = r.m;
    jc["tau_s"] = std::vector<double>(r.tau_s.begin(), r.tau_s.end());
    jc["n_terms"] = r.n_terms;
    jc["variance"] = std::vector<double>(r.variance.begin(), r.variance.end());
    jc["deviation"] = std::vector<double>(r.deviation.begin(), r.deviation.end());
    if (opt.intervals) {
      jc["deviation_low"] = std::vector<double>(r.dev_low.begin(), r.dev_low.end());
      jc["deviation_high"] = std::vector<double>(r.dev_high.begin(), r.dev_high.end());
      jc["edf"] = std::vector<double>(r.edf.begin(), r.edf.end());
      jc["noise_alpha"] = r.alpha;
    }
    j["columns"].push_back(jc);
  }
  auto csv = [&] {
    std::string s =
        "column,cluster_samples,tau_s,n_terms,noise_alpha,edf,variance,deviation,deviation_low,"
        "deviation_high\n";
    for (std::size_t c = 0; c < results.size(); ++c) {
      const auto& r = results[c];
      for (std::size_t i = 0; i < r.m.size(); ++i) {
        const auto k = static_cast<Eigen::Index>(i);
        s += fmt::format(
            "{},{},{},{},{},{},{},{},{},{}\n", f.series[c].name, r.m[i], exact(r.tau_s[k]),
            r.n_terms[i], opt.intervals && i < r.alpha.size() ? std::to_string(r.alpha[i]) : "",
            opt.intervals ? exact(r.edf[k]) : "", exact(r.variance[k]), exact(r.deviation[k]),
            opt.intervals ? exact(r.dev_low[k]) : "", opt.intervals ? exact(r.dev_high[k]) : "");
      }
    }
    return s;
  };
  auto table = [&] {
    for (std::size_t c = 0; c < results.size(); ++c) {
      const auto& r = results[c];
      const std::string u = unit_or(f.series[c].unit);
      fmt::print("{} deviation of '{}' ({} samples at {} Hz){}\n", type_label(r.type),
                 f.series[c].name, f.series[c].size(), num(r.rate_hz, 8),
                 opt.intervals
                     ? fmt::format(", {} % intervals (Greenhall EDF)", num(100 * a.confidence, 4))
                     : "");
      if (r.status != Status::ok) fmt::print("  status: {}: {}\n", to_string(r.status), r.message);
      std::vector<std::string> head = {"m", "tau [s]", "terms", "dev [" + u + "]"};
      if (opt.intervals) {
        head.insert(head.end(), {"low", "high", "edf", "alpha"});
      }
      TextTable t(head);
      for (std::size_t i = 0; i < r.m.size(); ++i) {
        const auto k = static_cast<Eigen::Index>(i);
        std::vector<std::string> row = {std::to_string(r.m[i]), num(r.tau_s[k]),
                                        std::to_string(r.n_terms[i]), num(r.deviation[k])};
        if (opt.intervals) {
          row.insert(row.end(), {num(r.dev_low[k]), num(r.dev_high[k]), num(r.edf[k], 4),
                                 i < r.alpha.size() ? std::to_string(r.alpha[i]) : ""});
        }
        t.add_row(row);
      }
      t.print();
      if (c + 1 < results.size()) fmt::print("\n");
    }
  };
  // A NaN/Inf along the way is a failed estimation (exit 3, no file), never a table with exit 0.
  emit_or_fail(out, j, csv, table, first_numerical_failure(results, f.series));
}

}  // namespace
}  // namespace latent::cli

void register_allan_command(CLI::App& app) {
  using namespace latent::cli;
  auto* cmd = app.add_subcommand("allan", "Allan-family deviation per column, with EDF intervals");
  auto in = std::make_shared<InputArgs>();
  auto a = std::make_shared<AllanArgs>();
  auto out = std::make_shared<OutputArgs>();
  add_input_args(*cmd, *in);
  cmd->add_option("--type", a->type, "overlapping | non-overlapping | modified | hadamard")
      ->capture_default_str();
  cmd->add_option("--taus", a->taus, "Cluster sizes: octave | decade | all | N-per-decade")
      ->capture_default_str();
  add_confidence_option(*cmd, a->confidence);
  cmd->add_option("--noise-alpha", a->noise_alpha,
                  "Power-law noise exponent α (-2..2) for the EDF; default: identified per τ")
      ->check(integer_in(-2, 2));
  cmd->add_flag("--no-ci", a->no_ci, "Do not compute intervals");
  cmd->add_option("--data", a->data, "rate (IMU rates, fractional frequency) | phase (seconds)")
      ->check(CLI::IsMember({"rate", "phase"}))
      ->capture_default_str();
  add_output_args(*cmd, *out, "the deviations");
  cmd->callback([in, a, out] { run(*in, *a, *out); });
}
