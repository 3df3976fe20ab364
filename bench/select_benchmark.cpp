// Model selection timing (issue 11): the 63 sub-models of QN+WN+RW+DR+3*GM ranked on each of the 6
// axes of a 100 Hz IMU-like recording (N = 1e6 per axis), as a ratio to one WV pass over one axis
// measured in the same process. Target: all 6 axes in < 10 s on the 2 cores.
// Run: build/release/bench/select_benchmark (preset release).
#include <benchmark/benchmark.h>

#include <chrono>
#include <vector>

#include "latent/gmwm/select.hpp"
#include "latent/process/model.hpp"
#include "latent/variance/wavelet_variance.hpp"

namespace {

using Clock = std::chrono::steady_clock;

// A MEMS gyro at 100 Hz (per-sample values; GM β in 1/s): quantisation, white noise, a rate random
// walk and two GMs (bias instability at 2 s and 100 s correlation times).
constexpr const char* kAxis =
    "QN(q2=1e-9)+WN(sigma2=1e-6)+RW(gamma2=1e-12)+GM(beta=0.5,sigma2_gm=1e-8)+"
    "GM(beta=0.01,sigma2_gm=1e-8)";
constexpr int kAxes = 6;

const std::vector<std::vector<double>>& axes(std::size_t n) {
  static std::vector<std::vector<double>> x;
  if (x.empty() || x[0].size() != n) {
    auto m = latent::process::Model::parse(kAxis);
    m.set_rate_hz(100);
    x.assign(kAxes, std::vector<double>(n));
    for (int a = 0; a < kAxes; ++a) m.simulate(1100 + static_cast<std::uint64_t>(a), x[a]);
  }
  return x;
}

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

void BM_SelectSixAxes(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto& x = axes(n);
  const auto maximal = latent::process::Model::parse("QN+WN+RW+DR+3*GM");
  latent::gmwm::SelectOptions opt;  // defaults: as `latent select`
  double wv_s = 0, sel_s = 0;
  std::size_t candidates = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    auto wv = latent::variance::wavelet_variance(x[0], {}, 100.0);
    benchmark::DoNotOptimize(wv.variance.data());
    const auto t1 = Clock::now();
    candidates = 0;
    for (int a = 0; a < kAxes; ++a) {
      latent::SeriesView v;
      v.samples = x[static_cast<std::size_t>(a)];
      v.rate_hz = 100;
      const auto s = latent::gmwm::select(v, maximal, opt);
      benchmark::DoNotOptimize(s.selected);
      candidates += s.candidates.size();
    }
    const auto t2 = Clock::now();
    wv_s += seconds(t0, t1);
    sel_s += seconds(t1, t2);
    state.SetIterationTime(seconds(t1, t2));
  }
  const auto it = static_cast<double>(state.iterations());
  state.counters["axes"] = kAxes;
  state.counters["candidates"] = static_cast<double>(candidates);
  state.counters["select_s"] = sel_s / it;
  state.counters["per_candidate_ms"] = 1e3 * sel_s / it / static_cast<double>(candidates);
  state.counters["wv_pass_s"] = wv_s / it;
  state.counters["ratio_to_wv_pass"] = sel_s / wv_s;
}
BENCHMARK(BM_SelectSixAxes)->Arg(1000000)->Iterations(3)->UseManualTime()->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
