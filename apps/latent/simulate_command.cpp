// latent simulate --model TEXT --n N --rate F --seed S -o FILE: exact simulation of latent models.
#include <chrono>
#include <filesystem>

#include <fmt/core.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "fit_report.hpp"
#include "latent/core/error.hpp"
#include "latent/core/random.hpp"
#include "latent/io/csv.hpp"
#include "latent/io/npy.hpp"
#include "model_arg.hpp"
#include "text_table.hpp"

namespace latent::cli {
namespace {

struct SimulateArgs {
  std::vector<std::string> models;
  std::int64_t n = 0;
  double rate_hz = 1.0;
  std::uint64_t seed = 1;
  std::string output;
  bool components = false;
  std::string names;
  std::string units;
};

void run(const SimulateArgs& a) {
  if (a.models.empty()) throw UsageError("--model is required");
  if (a.n < 1) throw UsageError("--n " + std::to_string(a.n) + ": expected a length ≥ 1");
  require_valid_rate(a.rate_hz, "--rate");
  const std::string ext = std::filesystem::path(a.output).extension().string();
  if (ext != ".npy" && ext != ".csv")
    throw UsageError("-o " + a.output + ": expected a file name ending in .npy or .csv");
  const auto names = a.names.empty() ? std::vector<std::string>{} : split_list(a.names);
  const auto units = a.units.empty() ? std::vector<std::string>{} : split_list(a.units);
  if (!names.empty() && names.size() != a.models.size())
    throw UsageError(
        fmt::format("--names has {} name(s) for {} model(s)", names.size(), a.models.size()));
  if (!units.empty() && units.size() != a.models.size() && units.size() != 1)
    throw UsageError(
        fmt::format("--units has {} unit(s) for {} model(s)", units.size(), a.models.size()));

  // Each --model is one column; an @FILE with several (named) models gives one column each.
  std::vector<process::Model> models;
  std::vector<std::string> file_names;
  for (const auto& arg : a.models) {
    for (const auto& entry : model_texts(arg)) {
      process::Model m = parse_model_text(entry.text);
      if (!m.has_values())
        throw InvalidArgument("--model '" + m.to_string() +
                              "': every parameter needs a value to simulate, e.g. "
                              "\"WN(sigma2=1e-4)+RW(gamma2=1e-9)\"");
      m.set_rate_hz(a.rate_hz);
      models.push_back(std::move(m));
      file_names.push_back(entry.name);
    }
  }
  if (!names.empty() && names.size() != models.size())
    throw UsageError(
        fmt::format("--names has {} name(s) for {} model(s)", names.size(), models.size()));
  if (!units.empty() && units.size() != models.size() && units.size() != 1)
    throw UsageError(
        fmt::format("--units has {} unit(s) for {} model(s)", units.size(), models.size()));

  io::Table table;
  std::vector<std::string> column_names;
  const auto t0 = std::chrono::steady_clock::now();
  const auto n = static_cast<std::size_t>(a.n);
  for (std::size_t c = 0; c < models.size(); ++c) {
    std::string name = models.size() == 1 ? "x" : fmt::format("x{}", c);
    if (!names.empty()) {
      name = names[c];
    } else if (!file_names[c].empty()) {
      name = file_names[c];
    }
    const std::string unit = units.empty() ? "" : units[units.size() == 1 ? 0 : c];
    // Column c draws from stream c of the master seed, so adding columns never changes earlier
    // ones.
    const std::uint64_t column_seed = Rng(a.seed, c)();
    std::vector<double> sum(n);
    std::vector<std::vector<double>> parts;
    models[c].simulate(column_seed, sum, a.components ? &parts : nullptr);
    table.add_column(name, std::move(sum), unit);
    column_names.push_back(name);
    if (a.components) {
      const auto labels = component_labels(models[c]);
      for (std::size_t k = 0; k < parts.size(); ++k)
        table.add_column(name + "." + labels[k], std::move(parts[k]), unit);
    }
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (ext == ".npy") {
    io::write_npy(a.output, table);
  } else {
    io::write_csv(a.output, table);
  }
  fmt::print(stderr, "latent: simulated {} × {} samples at {} Hz in {} s ({} samples/s) → {}\n",
             a.n, models.size(), num(a.rate_hz), num(secs, 3),
             num(static_cast<double>(a.n) * static_cast<double>(models.size()) / secs, 3),
             a.output);
  for (std::size_t c = 0; c < models.size(); ++c)
    fmt::print(stderr, "  {}: {}\n", column_names[c], models[c].to_string());
}

}  // namespace
}  // namespace latent::cli

void register_simulate_command(CLI::App& app) {
  using namespace latent::cli;
  auto* cmd = app.add_subcommand(
      "simulate", "Simulate latent-process models (one column per --model) into .npy or .csv");
  auto a = std::make_shared<SimulateArgs>();
  cmd->add_option(
         "--model", a->models,
         "Model text with values, e.g. \"WN(1e-4)+RW(1e-9)+GM(beta=0.01,sigma2_gm=1e-6)\", "
         "or @FILE; repeat for several columns")
      ->required();
  cmd->add_option("--n", a->n, "Number of samples")->required();
  cmd->add_option("--rate", a->rate_hz, "Sampling rate [Hz] (GM's β is in 1/s)")
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "Master seed (same seed → same series on any machine)")
      ->capture_default_str();
  cmd->add_option("-o,--output", a->output, "Output file: .npy (rows × columns) or .csv")
      ->required();
  cmd->add_flag("--components", a->components, "Also write each latent component beside the sum");
  cmd->add_option("--names", a->names, "Column names, comma separated (one per --model)");
  cmd->add_option("--units", a->units, "Units, comma separated (one per --model, or one for all)");
  cmd->callback([a] { run(*a); });
}
