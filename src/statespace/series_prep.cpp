#include "statespace/series_prep.hpp"

#include <fmt/format.h>

#include "latent/core/screen.hpp"

namespace latent::statespace::detail {

PreparedSeries prepare_series(const SeriesView& series, const process::Model& model,
                              const char* who) {
  ScreenOptions so;
  so.allow_missing = true;
  so.reject_constant = true;
  so.min_observed = 3;
  const std::string name = series.name.empty() ? "series" : fmt::format("series '{}'", series.name);
  const ScreenSummary sum = screen_series(series.samples, name, who, so);
  PreparedSeries out;
  out.y.assign(series.samples.begin(), series.samples.end());
  bool has_level = false;
  for (std::size_t k = 0; k < model.size(); ++k) {
    const std::string_view c = model[k].code();
    has_level = has_level || c == "RW" || c == "RC" || c == "DR";
  }
  if (has_level) {
    out.note = "mean kept (the model's RW/RC/DR carries the level)";
    return out;
  }
  // Stationary zero-mean components only: an unmodelled mean would be read as noise (w.csv + 0.5
  // fitted as WN gave σ² = 0.25). The sample mean is asymptotically efficient for the mean of a
  // stationary process (Grenander), so removing it is equivalent to estimating it jointly.
  out.mean = sum.mean;
  out.mean_removed = true;
  for (double& v : out.y) v -= sum.mean;  // NaN stays NaN (missing)
  out.note = fmt::format("sample mean {:g} removed before the likelihood", sum.mean);
  return out;
}

}  // namespace latent::statespace::detail
