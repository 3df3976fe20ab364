// latent select FILE --model MAXIMAL: rank every distinct sub-model of a maximal model per column
// (WVIC or the smallest adequate model, MATHS 4.6) and fit the selected one with intervals.
#include <cmath>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "fit_report.hpp"
#include "gmwm_args.hpp"
#include "latent/core/error.hpp"
#include "latent/gmwm/select.hpp"
#include "model_arg.hpp"
#include "progress_line.hpp"
#include "select_report.hpp"
#include "text_table.hpp"

namespace latent::cli {
namespace {

struct SelectArgs {
  std::string model;
  GmwmArgs g;
  std::string criterion = "wvic";
  std::string optimism = "asymptotic";
  int optimism_replicates = 100;
  std::string model_out;
  std::string report;  // --report FILE.html
  bool pool = false;
};

gmwm::SelectOptions select_options(const SelectArgs& a) {
  gmwm::SelectOptions o;
  o.fit = gmwm_options(a.g);
  o.criterion = a.criterion == "wvic" ? gmwm::Criterion::wvic : gmwm::Criterion::smallest_adequate;
  o.optimism = a.optimism == "asymptotic" ? gmwm::Optimism::asymptotic : gmwm::Optimism::bootstrap;
  o.optimism_replicates = a.optimism_replicates;
  return o;
}

void run(const InputArgs& in, const SelectArgs& a, const OutputArgs& out) {
  const gmwm::SelectOptions opt = select_options(a);  // --levels (exit 1)
  if (a.pool && in.paths.size() < 2)
    throw UsageError("--pool: one input file; expected two or more recordings of the sensor");
  std::vector<std::string> inputs = in.paths;
  for (const auto& file : model_arg_files(a.model)) inputs.push_back(file);
  check_report_arg(a.report);
  if (!begin_run(out, {{"--model-out", a.model_out}, {"--report", a.report}}, inputs)) return;
  if (a.model.empty() || a.model[0] != '@') {
    const auto maximal = parse_model_text(a.model);
    (void)gmwm::sub_models(maximal);  // a single component or too many candidates: exit 2 now
  }
  const auto files = load_inputs(in, a.pool);
  std::vector<Series> cols = input_columns(files, in.paths, a.pool);
  std::vector<ColumnSelection> sel(cols.size());
  ProgressLine progress(out.quiet);
  // Columns one after the other; the candidates of each run in parallel.
  for (std::size_t c = 0; c < cols.size(); ++c) {
    const process::Model maximal = parse_model_arg(a.model, cols[c].name);
    gmwm::SelectOptions col_opt = opt;
    if (progress.active()) {
      const std::size_t total = gmwm::sub_models(maximal).size();
      col_opt.fit.progress = [&progress, total, name = cols[c].name](std::string_view stage,
                                                                     double f) {
        if (stage != "candidates") return;  // the final fit is one fit: no count to show
        progress.update("select " + name + ": candidates",
                        static_cast<std::size_t>(f * static_cast<double>(total) + 0.5), total);
      };
    }
    if (a.pool) {
      std::vector<SeriesView> views;
      for (const auto& f : files) views.push_back(f.series[c].view());
      try {
        std::vector<std::size_t> sizes;
        for (const auto& f : files) sizes.push_back(f.series[c].size());
        sel[c] = from_pooled_selection(cols[c], gmwm::select_pooled(views, maximal, col_opt),
                                       in.paths, sizes);
      } catch (const InvalidArgument& e) {
        throw InvalidArgument("column '" + cols[c].name + "': " + e.what());
      }
    } else {
      sel[c] = from_selection(cols[c], gmwm::select(cols[c].view(), maximal, col_opt));
    }
    progress.clear();
    fmt::print(stderr, "latent: selected {} for '{}' ({} samples{}) among {} candidates in {} s\n",
               sel[c].candidates[sel[c].selected].text, cols[c].name, cols[c].size(),
               a.pool ? fmt::format(" in the first of {} recordings", files.size()) : "",
               sel[c].candidates.size(), num(sel[c].timings.total, 3));
  }

  nlohmann::json j;
  j["file"] = in.path;
  if (in.paths.size() > 1) j["files"] = in.paths;
  j["pooled"] = a.pool;
  j["command"] = "select";
  j["model"] = a.model;
  j["criterion"] = a.criterion;
  j["optimism"] = a.optimism;
  j["settings"] = gmwm_settings_json(a.g);
  j["settings"]["optimism_replicates"] = a.optimism_replicates;
  for (std::size_t c = 0; c < cols.size(); ++c)
    j["columns"].push_back(column_json(cols[c], sel[c]));

  std::string failure;
  for (std::size_t c = 0; c < cols.size() && failure.empty(); ++c) {
    if (sel[c].fit.failed())
      failure = "column '" + cols[c].name + "': selected " +
                sel[c].candidates[sel[c].selected].text + ": " + sel[c].fit.status_text();
  }
  const std::string html = failure.empty() ? report_html(a.report, j) : "";
  if (failure.empty() && !a.model_out.empty()) {
    std::string text = "# selected by latent select --model \"" + a.model + "\" --criterion " +
                       a.criterion + " on " + in.path + "\n";
    for (std::size_t c = 0; c < cols.size(); ++c)
      text += (cols.size() > 1 ? cols[c].name + ": " : "") + sel[c].fit.model_text + "\n";
    write_output(a.model_out, text);
  }
  if (!html.empty()) write_output(a.report, html);
  auto csv = [&] { return selections_csv(cols, sel); };
  auto table = [&] {
    for (std::size_t c = 0; c < cols.size(); ++c) {
      print_selection(cols[c], sel[c], {a.model, a.criterion, a.optimism, a.g.confidence});
      if (c + 1 < cols.size()) fmt::print("\n");
    }
  };
  emit_or_fail(out, j, csv, table, failure);
}

}  // namespace
}  // namespace latent::cli

void register_select_command(CLI::App& app) {
  using namespace latent::cli;
  auto* cmd = app.add_subcommand(
      "select",
      "Rank every sub-model of a maximal model per column (WVIC) and fit the selected one");
  auto in = std::make_shared<InputArgs>();
  auto a = std::make_shared<SelectArgs>();
  auto out = std::make_shared<OutputArgs>();
  add_input_args(*cmd, *in, /*several=*/true);
  cmd->add_option("--model", a->model,
                  "Maximal model, e.g. \"QN+WN+RW+DR+3*GM\" (k*GM: 0..k GMs), or @FILE; at most " +
                      std::to_string(latent::gmwm::kMaxCandidates) + " candidates")
      ->required();
  cmd->add_option("--criterion", a->criterion,
                  "wvic (smallest WVIC) | smallest-adequate (fewest parameters among the "
                  "candidates whose J-test p-value exceeds 1 − confidence; ties by WVIC)")
      ->check(CLI::IsMember({"wvic", "smallest-adequate"}))
      ->capture_default_str();
  cmd->add_option("--optimism", a->optimism,
                  "asymptotic (implicit-function sensitivity, never negative) | bootstrap "
                  "(--optimism-replicates series simulated from the maximal model's fit, seeded)")
      ->check(CLI::IsMember({"asymptotic", "bootstrap"}))
      ->capture_default_str();
  cmd->add_option("--optimism-replicates", a->optimism_replicates,
                  "B for --optimism bootstrap (10–100000)")
      ->check(integer_in(10, 100000))
      ->capture_default_str();
  add_gmwm_args(*cmd, a->g);
  cmd->add_option("--model-out", a->model_out,
                  "Write the selected fitted model per column (accepted by fit/simulate --model "
                  "@FILE and kf)")
      ->check(file_name());
  add_report_option(*cmd, a->report);
  cmd->add_flag("--pool", a->pool,
                "Several recordings of one sensor: rank by cross-validation over splits of the "
                "recordings (CV-WVIC) and fit the selected model to all of them (MGMWM)");
  add_output_args(*cmd, *out, "the rankings and the selected fits");
  cmd->callback([in, a, out] {
    complete_inputs(*in);
    run(*in, *a, *out);
  });
}
