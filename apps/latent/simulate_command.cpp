// latent simulate --model TEXT --n N --rate F --seed S -o FILE: exact simulation of latent models.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>

#include <fmt/core.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "fit_report.hpp"
#include "latent/core/error.hpp"
#include "latent/core/message.hpp"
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

// Bytes of memory the system can still give us (MemAvailable), or the largest size_t if unknown.
std::size_t available_memory_bytes() {
  std::ifstream f("/proc/meminfo");
  std::string key;
  std::size_t kb = 0;
  std::string unit;
  while (f >> key >> kb >> unit) {
    if (key == "MemAvailable:") return kb * 1024;
  }
  const long pages = ::sysconf(_SC_AVPHYS_PAGES);
  const long page = ::sysconf(_SC_PAGESIZE);
  if (pages > 0 && page > 0)
    return static_cast<std::size_t>(pages) * static_cast<std::size_t>(page);
  return std::numeric_limits<std::size_t>::max();
}

std::string bytes_text(double b) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int k = 0;
  while (b >= 1024 && k < 6) {
    b /= 1024;
    ++k;
  }
  return fmt::format("{:.3g} {}", b, units[k]);
}

// The run keeps every column (and component) in memory as doubles before writing: refuse a run
// that cannot fit before allocating anything.
void require_memory(std::int64_t n, std::size_t columns) {
  const double need = static_cast<double>(n) * static_cast<double>(columns) * 8.0;
  const double avail = static_cast<double>(available_memory_bytes());
  if (need > avail)
    throw InvalidArgument(fmt::format(
        "--n {}: the run needs {} of memory ({} samples × {} column(s) × 8 bytes), {} available", n,
        bytes_text(need), n, columns, bytes_text(avail)));
}

// A parameter set whose simulation overflows double precision is refused, naming the column, the
// model and the first sample that is not finite (e.g. DR(omega=1e308) reaches +Inf at sample 2).
void require_finite_simulation(const std::vector<double>& x, const std::string& column,
                               const process::Model& m) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]))
      throw InvalidArgument(fmt::format(
          "--model '{}': column '{}' overflows double precision at sample {} of {} ({}); "
          "expected parameters whose simulated values stay finite",
          truncate_for_message(m.to_string()), column, i, x.size(), x[i]));
  }
}

void run(const SimulateArgs& a) {
  if (a.models.empty()) throw UsageError("--model is required");
  const std::string ext = std::filesystem::path(a.output).extension().string();
  if (a.output != "-" && ext != ".npy" && ext != ".csv")
    throw UsageError("-o " + a.output + ": expected a file name ending in .npy or .csv, or -");
  const auto names = a.names.empty() ? std::vector<std::string>{} : split_list(a.names);
  {
    std::set<std::string> seen;
    for (const auto& nm : names) {
      if (nm.empty()) throw UsageError("--names '" + a.names + "': empty column name");
      if (!seen.insert(nm).second)
        throw UsageError("--names '" + a.names + "': column name '" + nm + "' given twice");
    }
  }
  const auto units = a.units.empty() ? std::vector<std::string>{} : split_list(a.units);
  if (!names.empty() && names.size() != a.models.size())
    throw UsageError(
        fmt::format("--names has {} name(s) for {} model(s)", names.size(), a.models.size()));
  if (!units.empty() && units.size() != a.models.size() && units.size() != 1)
    throw UsageError(
        fmt::format("--units has {} unit(s) for {} model(s)", units.size(), a.models.size()));

  if (validate_only()) return;
  std::vector<std::string> inputs;
  for (const auto& arg : a.models)
    for (const auto& f : model_arg_files(arg)) inputs.push_back(f);
  check_output_paths({{"-o", a.output}}, inputs);
  // Each --model is one column; an @FILE with several (named) models gives one column each.
  std::vector<process::Model> models;
  std::vector<std::string> file_names;
  for (const auto& arg : a.models) {
    for (const auto& entry : model_texts(arg)) {
      process::Model m = parse_model_text(entry.text);
      if (!m.has_values())
        throw InvalidArgument("--model '" + truncate_for_message(m.to_string()) +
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

  std::size_t total_columns = 0;
  for (const auto& m : models) total_columns += a.components ? 1 + m.size() : 1;
  require_memory(a.n, total_columns);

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
    require_finite_simulation(sum, name, models[c]);
    table.add_column(name, std::move(sum), unit);
    column_names.push_back(name);
    if (a.components) {
      const auto labels = component_labels(models[c]);
      for (std::size_t k = 0; k < parts.size(); ++k)
        table.add_column(name + "." + labels[k], std::move(parts[k]), unit);
    }
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (ext == ".npy" && a.output != "-") {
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
  cmd->add_option("--n", a->n, "Number of samples (≥ 1; refused if it cannot fit in memory)")
      ->required()
      ->check(integer_in(1, std::numeric_limits<std::int64_t>::max()));
  cmd->add_option("--rate", a->rate_hz, "Sampling rate [Hz] (GM's β is in 1/s)")
      ->check(positive_finite("Hz"))
      ->capture_default_str();
  cmd->add_option("--seed", a->seed,
                  "Master seed, 0 … 2^64−1 (same seed → same series on any machine)")
      ->check(uint64_text())
      ->capture_default_str();
  cmd->add_option("-o,--output", a->output,
                  "Output file: .npy (rows × columns) or .csv, atomically; - for CSV on standard "
                  "output")
      ->required()
      ->check(file_name());
  cmd->add_flag("--components", a->components, "Also write each latent component beside the sum");
  cmd->add_option("--names", a->names, "Column names, comma separated (one per --model)");
  cmd->add_option("--units", a->units, "Units, comma separated (one per --model, or one for all)");
  cmd->callback([a] { run(*a); });
}
