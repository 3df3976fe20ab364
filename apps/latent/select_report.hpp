#pragma once
// One column's model selection as `select` reports it (table, JSON, CSV); `imu` reports its axes'
// selections the same way.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fit_report.hpp"
#include "latent/core/series.hpp"
#include "latent/gmwm/select.hpp"

namespace latent::cli {

// One column's selection, single-recording (WVIC) or across recordings (CV-WVIC).
struct ColumnSelection {
  std::vector<gmwm::Candidate> candidates;
  std::size_t selected = 0;
  Status status = Status::ok;
  std::string message;
  gmwm::SelectTimings timings;
  bool pooled = false;
  int splits = 0, estimation = 0;
  ColumnFit fit;  // the selected model's fit, as `fit` reports it
};

ColumnSelection from_selection(const Series& col, gmwm::Selection s);
// `paths` and `sizes`: the recordings, for the pooled block of the fit's JSON (the report's
// overlay).
ColumnSelection from_pooled_selection(const Series& col, gmwm::PooledSelection s,
                                      const std::vector<std::string>& paths,
                                      const std::vector<std::size_t>& sizes);

// The JSON of one column (an element of `select`'s "columns").
nlohmann::json column_json(const Series& col, const ColumnSelection& cs);
// The CSV of the rankings of every column.
std::string selections_csv(const std::vector<Series>& cols,
                           const std::vector<ColumnSelection>& sel);

// What the ranking's heading says.
struct SelectionLabels {
  std::string model;      // the maximal model as given
  std::string criterion;  // "wvic", "smallest-adequate"
  std::string optimism;   // "asymptotic", "bootstrap"
  double confidence = 0.95;
};
// The ranking table and the selected fit, on stdout.
void print_selection(const Series& col, const ColumnSelection& s, const SelectionLabels& a);

}  // namespace latent::cli
