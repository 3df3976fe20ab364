// Model selection as `select` reports it (table, JSON, CSV).
#include "select_report.hpp"

#include <cmath>

#include <fmt/core.h>

#include "text_table.hpp"

namespace latent::cli {

namespace {

// The fields Selection and PooledSelection share.
template <class S>
ColumnSelection common_fields(S& s) {
  ColumnSelection c;
  c.candidates = std::move(s.candidates);
  c.selected = s.selected;
  c.status = s.status;
  c.message = s.message;
  c.timings = s.timings;
  return c;
}

}  // namespace

ColumnSelection from_selection(const Series& col, gmwm::Selection s) {
  ColumnSelection c = common_fields(s);
  c.fit = from_gmwm(col, s.fit);
  return c;
}

ColumnSelection from_pooled_selection(const Series& col, gmwm::PooledSelection s,
                                      const std::vector<std::string>& paths,
                                      const std::vector<std::size_t>& sizes) {
  ColumnSelection c = common_fields(s);
  c.pooled = true;
  c.splits = s.splits;
  c.estimation = s.estimation;
  c.fit = from_gmwm(col, s.fit.fit);
  c.fit.json["pooled"] = {{"replicates", pooled_replicates_json(s.fit, paths, sizes)},
                          {"bootstrap_replicates", s.fit.bootstrap_replicates}};
  return c;
}

namespace {

std::string status_cell(const gmwm::Candidate& c) {
  std::string s(to_string(c.status));
  if (c.degenerate) s += " (degenerate)";
  return s;
}

nlohmann::json candidate_json(const gmwm::Candidate& c, bool selected) {
  auto finite = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  return {{"rank", c.rank},
          {"model", c.text},
          {"parameters", c.parameters},
          {"objective", finite(c.objective)},
          {"optimism", finite(c.optimism)},
          {"criterion", finite(c.criterion)},
          {"j_test",
           {{"computed", c.j_test.computed},
            {"statistic", finite(c.j_test.statistic)},
            {"dof", c.j_test.dof},
            {"p_value", finite(c.j_test.p_value)}}},
          {"status", std::string(to_string(c.status))},
          {"message", c.message},
          {"degenerate", c.degenerate},
          {"stands_in_for", c.stands_in_for},
          {"eligible", c.eligible},
          {"equivalent", c.equivalent},
          {"selected", selected},
          {"fitted_model", c.model.to_string()}};
}

}  // namespace

nlohmann::json column_json(const Series& col, const ColumnSelection& cs) {
  const auto& s = cs;
  nlohmann::json j;
  j["column"] = col.name;
  j["unit"] = col.unit;
  j["n"] = col.size();
  j["rate_hz"] = col.rate_hz;
  j["status"] = std::string(to_string(s.status));
  j["message"] = s.message;
  j["selected"] = s.candidates[s.selected].text;
  for (std::size_t i = 0; i < s.candidates.size(); ++i)
    j["candidates"].push_back(candidate_json(s.candidates[i], i == s.selected));
  j["fit"] = cs.fit.json;
  j["criterion_kind"] = cs.pooled ? "cv-wvic" : "wvic";
  if (cs.pooled)
    j["cross_validation"] = {{"splits", cs.splits}, {"estimation_replicates", cs.estimation}};
  j["timings_s"] = {{"wavelet_variance", s.timings.wavelet_variance},
                    {"maximal", s.timings.maximal},
                    {"candidates", s.timings.candidates},
                    {"final_fit", s.timings.final_fit},
                    {"total", s.timings.total}};
  return j;
}

std::string selections_csv(const std::vector<Series>& cols,
                           const std::vector<ColumnSelection>& sel) {
  std::string out =
      "column,rank,model,parameters,objective,optimism,criterion,j_statistic,j_dof,j_p_value,"
      "status,degenerate,equivalent,selected\n";
  for (std::size_t c = 0; c < cols.size(); ++c) {
    const auto& s = sel[c];
    for (std::size_t i = 0; i < s.candidates.size(); ++i) {
      const auto& k = s.candidates[i];
      out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", cols[c].name, k.rank,
                         k.text, k.parameters, exact(k.objective), exact(k.optimism),
                         exact(k.criterion), k.j_test.computed ? exact(k.j_test.statistic) : "",
                         k.j_test.computed ? std::to_string(k.j_test.dof) : "",
                         k.j_test.computed ? exact(k.j_test.p_value) : "", to_string(k.status),
                         k.degenerate ? 1 : 0, k.equivalent ? 1 : 0, i == s.selected ? 1 : 0);
    }
  }
  return out;
}

void print_selection(const Series& col, const ColumnSelection& s, const SelectionLabels& a) {
  if (s.pooled)
    fmt::print(
        "column '{}': {} candidates, sub-models of {}; CV-WVIC over {} splits of the "
        "recordings ({} for estimation each)\n",
        col.name, s.candidates.size(), a.model, s.splits, s.estimation);
  else
    fmt::print("column '{}': {} candidates, sub-models of {}; criterion {}, optimism {}\n",
               col.name, s.candidates.size(), a.model, a.criterion, a.optimism);
  TextTable t({"rank", "model", "p", "objective", "optimism", s.pooled ? "CV-WVIC" : "WVIC", "J",
               "dof", "p-value", "status", "equivalent"});
  for (std::size_t i = 0; i < s.candidates.size(); ++i) {
    const auto& k = s.candidates[i];
    t.add_row({std::to_string(k.rank), k.text, std::to_string(k.parameters), num(k.objective, 5),
               s.pooled ? "-" : num(k.optimism, 4), num(k.criterion, 5),
               k.j_test.computed ? num(k.j_test.statistic, 4) : "-",
               k.j_test.computed ? std::to_string(k.j_test.dof) : "-",
               k.j_test.computed ? num(k.j_test.p_value, 3) : "-", status_cell(k),
               i == s.selected ? "selected" : (k.equivalent ? "yes" : "")});
  }
  t.print();
  std::size_t n_eq = 0;
  for (const auto& k : s.candidates) n_eq += k.equivalent;
  fmt::print("  selected: {} ({} other candidate{} equivalent){}\n\n",
             s.candidates[s.selected].text, n_eq - 1, n_eq == 2 ? "" : "s",
             s.message.empty() ? "" : "; " + s.message);
  print_fit(s.fit, a.confidence);
}

}  // namespace latent::cli
