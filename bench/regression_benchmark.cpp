// GNSS regression timings (issue 14), as ratios against an OLS-only fit of the same design measured
// in the same process (the same read, the same design, only the noise model and its covariance
// added):
//  - DOBS (`../shared/data/gnss/dobs_gmwmx_example.mom`, 5 559 daily epochs, WN+PL, one seasonal
//    term, the two header offsets): median wall time of read + build_design + regress() for
//    gmwmx, gmwmx2, ols and mle (the exact likelihood, in the first kMleReps repetitions only: it
//    takes seconds); target for gmwmx < 0.1 s, and the mle/gmwmx ratio. Published (not measured
//    here; ../shared/data/README.md): R gmwmx 1.66 s, Hector MLE 431 s on the same file. Skipped
//    with a message when ../shared/data is absent (LATENT_SHARED_DATA overrides the path).
//  - A simulated 20-year daily series (7305 days, WN + PL(κ = −0.8), three steps, 20 % missing in
//    runs of mean length 5): the same four fits, with regress()'s own stage timings.
// Every repetition times the methods back to back on the same design, so the ratios share the
// machine's state; the counters are medians over the repetitions (Iterations(kReps)).
// Run: build/<dir>/bench/regression_benchmark (preset release); bench/compare/regress_speed.sh
// times the whole CLI and a 1000-station network.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "latent/core/random.hpp"
#include "latent/io/gnss.hpp"
#include "latent/process/model.hpp"
#include "latent/regression/design.hpp"
#include "latent/regression/regress.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using latent::regression::Method;
constexpr int kReps = 21;
constexpr int kMleReps = 5;

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v[v.size() / 2];
}

std::filesystem::path dobs_path() {
  std::filesystem::path dir = LATENT_SHARED_DATA_DEFAULT;
  if (const char* e = std::getenv("LATENT_SHARED_DATA"); e != nullptr && *e != '\0') dir = e;
  return dir / "gnss" / "dobs_gmwmx_example.mom";
}

struct Series {
  std::vector<double> mjd, value, offsets;
  double sampling = 1.0;
};

Series read_dobs() {
  const auto s = latent::io::read_gnss(dobs_path());
  return {s.mjd, s.value, s.offsets_mjd, s.sampling_period_days};
}

const Series& simulated() {
  static const Series s = [] {
    constexpr int kDays = 7305;
    std::vector<double> e(kDays);
    latent::process::Model::parse("WN(sigma2=2.25e-6)+PL(kappa=-0.8,sigma2=1e-6)").simulate(77, e);
    latent::Rng rng(78);
    Series out;
    out.offsets = {51544.0 + 1500, 51544.0 + 3700, 51544.0 + 5900};
    bool missing = false;
    for (int k = 0; k < kDays; ++k) {
      if (k > 0) missing = missing ? rng.uniform() >= 0.2 : rng.uniform() < 0.05;
      if (missing && k != kDays - 1) continue;
      const double t = 51544.0 + k;
      double y = 3e-3 / 365.25 * (t - 51544.0 - 3652) + 2e-3 * std::sin(2 * M_PI * t / 365.25) +
                 e[static_cast<std::size_t>(k)];
      for (double o : out.offsets) y += t >= o ? 4e-3 : 0.0;
      out.mjd.push_back(t);
      out.value.push_back(y);
    }
    return out;
  }();
  return s;
}

latent::regression::Design design_of(const Series& s) {
  latent::regression::TrajectoryModel tm;
  tm.seasonal = 1;
  tm.steps_mjd = s.offsets;
  return latent::regression::build_design(s.mjd, s.value, tm, s.sampling);
}

// Times build_design + regress for each method (and, for DOBS, the read) per repetition.
void run(benchmark::State& state, bool dobs) {
  const auto model = latent::process::Model::parse("WN+PL");
  const Method methods[] = {Method::gmwmx, Method::gmwmx2, Method::ols, Method::mle};
  std::vector<double> t_read, t_method[4];
  std::vector<double> wv, projection, gmwm, covariance, gls;
  double trend_per_yr = NAN;
  int cg_iterations = 0, mle_evaluations = 0, rep = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    const Series s = dobs ? read_dobs() : simulated();
    t_read.push_back(seconds(t0, Clock::now()));
    for (int m = 0; m < 4; ++m) {
      if (m == 3 && rep >= kMleReps) break;
      const auto a = Clock::now();
      const auto d = design_of(s);
      latent::regression::Options o;
      o.method = methods[m];
      const auto r = latent::regression::regress(d, model, o);
      benchmark::DoNotOptimize(r.beta.data());
      t_method[m].push_back(seconds(a, Clock::now()));
      if (m == 0) {
        wv.push_back(r.timings.wavelet_variance);
        projection.push_back(r.timings.projection);
        gmwm.push_back(r.timings.gmwm);
        covariance.push_back(r.timings.covariance);
        trend_per_yr = r.beta(1) * 365.25;
      }
      if (m == 1) {
        gls.push_back(r.timings.gls);
        cg_iterations = r.cg_iterations;
      }
      if (m == 3) mle_evaluations = r.likelihood_evaluations;
    }
    ++rep;
    state.SetIterationTime(t_method[0].back());
  }
  const double ols = median(t_method[2]);
  state.counters["read_s"] = median(t_read);
  state.counters["gmwmx_s"] = median(t_method[0]);
  state.counters["gmwmx2_s"] = median(t_method[1]);
  state.counters["ols_s"] = ols;
  state.counters["gmwmx/ols"] = median(t_method[0]) / ols;
  state.counters["gmwmx2/ols"] = median(t_method[1]) / ols;
  state.counters["mle_s"] = median(t_method[3]);
  state.counters["mle/ols"] = median(t_method[3]) / ols;
  state.counters["mle/gmwmx"] = median(t_method[3]) / median(t_method[0]);
  state.counters["mle_evals"] = mle_evaluations;
  state.counters["wv_s"] = median(wv);
  state.counters["proj_s"] = median(projection);
  state.counters["gmwm_s"] = median(gmwm);
  state.counters["cov_s"] = median(covariance);
  state.counters["gls_s"] = median(gls);
  state.counters["trend_m_yr"] = trend_per_yr;
  state.counters["cg_iter"] = cg_iterations;  // gmwmx2: the most CG iterations of one solve
}

void BM_RegressDobs(benchmark::State& state) { run(state, true); }
void BM_RegressSimulated20yr(benchmark::State& state) { run(state, false); }

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (std::filesystem::is_regular_file(dobs_path())) {
    benchmark::RegisterBenchmark("BM_RegressDobs", BM_RegressDobs)
        ->Iterations(kReps)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
  } else {
    std::printf("%s absent: the DOBS benchmark is skipped (set LATENT_SHARED_DATA)\n",
                dobs_path().c_str());
  }
  benchmark::RegisterBenchmark("BM_RegressSimulated20yr", BM_RegressSimulated20yr)
      ->Iterations(kReps)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
