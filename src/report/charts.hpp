#pragma once
// The blocks the three pages share: a fit's charts and tables, a selection's ranking, units.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "latent/report/report.hpp"
#include "report/json_path.hpp"

namespace latent::report {

// "(rad/s)²" for "rad/s", "g²" for "g", "unit²" when the unit is not known.
std::string squared_unit(const std::string& unit);
// "rad/s", or "unit" when empty.
std::string unit_or_default(const std::string& unit);
// "x [rad/s]", or "x" without a unit.
std::string with_unit(const std::string& name, const std::string& unit);

// The powers of ten from below `lo` to above `hi` (positive values): ticks and grid of a log axis
// at decades only (Vega's default 2–9 subdivisions crowd a chart spanning many decades).
nlohmann::json decades(const std::vector<double>& values);

// An x-axis (scale τ in s, log) encoding shared by every chart over scales; ticks at `ticks`.
nlohmann::json tau_axis(const nlohmann::json& ticks, const std::string& field = "tau");
// A log y encoding with an axis title; ticks at `ticks`.
nlohmann::json log_y(const std::string& field, const std::string& title,
                     const nlohmann::json& ticks);
// The parameter that makes a chart zoom and pan on its scales (drag, scroll; double-click resets).
nlohmann::json zoom_param();

// A GMWM fit of one column (an element of a fit result's "columns", or a selection's "fit"):
// the WV chart (estimated with its interval band, fitted total and components), the per-level
// standardised residuals, the replicates overlaid with the pooled fit (when "pooled" is there),
// and the parameter tables. `unit` is the column's signal unit. A fit without "wv" (MLE, EM)
// gives the tables only.
void add_fit_blocks(Section& section, const Node& fit, const std::string& unit);
// The ranking chart of a selection (a select result's column): criterion per candidate, selected
// and equivalent marked, degenerate greyed.
void add_ranking_block(Section& section, const Node& selection);

// A section id from a heading ("gyro_x" → "s-gyro_x").
std::string section_id(const std::string& prefix, std::size_t index);

}  // namespace latent::report
