// Simulation throughput of latent models (issue: "Model simulation throughput (samples/s) for
// WN+RW+2*GM"), with a plain baseline measured in the same run: filling the same buffer with N(0,1)
// draws from the same generator (the floor any exact simulator pays).
#include <benchmark/benchmark.h>

#include <vector>

#include "latent/core/random.hpp"
#include "latent/process/model.hpp"

namespace {

constexpr std::int64_t kN = 10'000'000;

void BM_BaselineFillNormal(benchmark::State& state) {
  std::vector<double> x(kN);
  latent::Rng rng(1);
  for (auto _ : state) {
    rng.fill_normal(x);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(kN), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_BaselineFillNormal)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Simulate(benchmark::State& state, const char* text) {
  auto model = latent::process::Model::parse(text);
  model.set_rate_hz(100.0);
  std::vector<double> x(kN);
  for (auto _ : state) {
    model.simulate(7, x);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(kN), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK_CAPTURE(BM_Simulate, WN, "WN(sigma2=1e-4)")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Simulate, WN_RW_2GM,
                  "WN(sigma2=1e-4)+RW(gamma2=1e-9)+GM(beta=0.01,sigma2_gm=1e-6)+"
                  "GM(beta=1,sigma2_gm=1e-5)")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
