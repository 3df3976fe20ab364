#pragma once
// One column's fit in a method-neutral shape (GMWM, MLE, EM), for the table, CSV and JSON.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "latent/core/series.hpp"
#include "latent/core/status.hpp"
#include "latent/gmwm/fit.hpp"
#include "latent/gmwm/pooled.hpp"
#include "latent/statespace/em.hpp"
#include "latent/statespace/mle.hpp"

namespace latent::cli {

struct ParamRow {
  std::string name, unit;
  double value = 0, se = 0, lo = 0, hi = 0;
  bool has_ci = false;
  bool at_bound = false;
  bool identified = true;  // false: the data do not bound it at this N (weakly_identified)
  bool profile = false;    // lo/hi is a profile interval
};

struct EngRow {
  std::string component;  // "WN", "GM[2]"
  std::string name, symbol, unit;
  double value = 0, se = 0, lo = 0, hi = 0;
  bool has_ci = false;
};

struct ColumnFit {
  std::string column, unit, method;
  Status status = Status::ok;
  std::string message;
  std::string model_text;  // fitted model, full precision
  std::vector<ParamRow> params;
  std::vector<EngRow> eng;
  std::vector<std::pair<std::string, std::string>> summary;  // label → value, for the table
  double elapsed_s = 0;
  nlohmann::json json;

  std::optional<double> white_noise_density() const;  // WN noise density, signal unit/√Hz
  std::optional<double> random_walk_density() const;  // RW rate random walk, signal unit·√Hz
  bool failed() const {
    return status == Status::not_converged || status == Status::numerical_failure;
  }
  std::string status_text() const;
  // Grade for `fit --strict` (README, exit codes): 0 ok; 4 at a bound with a usable interval for
  // every other parameter; 5 no usable intervals (not positive definite, weakly identified, a
  // free parameter without a finite interval, or intervals not computed).
  int strict_grade() const;
};

// Labels of a model's components: "WN", "GM[1]", "GM[2]" (index only where a code repeats).
std::vector<std::string> component_labels(const process::Model& m);

ColumnFit from_gmwm(const Series& s, const gmwm::Fit& f);
// The recordings of a pooled fit (`fit --pool`, `select --pool`): per recording its file, length,
// own WV (for the report's overlay), share of the pooled objective and its fit alone.
nlohmann::json pooled_replicates_json(const gmwm::PooledFit& p,
                                      const std::vector<std::string>& paths,
                                      const std::vector<std::size_t>& sizes);
// `confidence` must be the level MleOptions::confidence used, for the engineering intervals.
ColumnFit from_mle(const Series& s, const statespace::MleResult& r, double confidence);
ColumnFit from_em(const Series& s, const statespace::EmResult& r);

void print_fit(const ColumnFit& f, double confidence);
std::string fits_csv(const std::vector<ColumnFit>& fits);

}  // namespace latent::cli
