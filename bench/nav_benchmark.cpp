// Navigation throughput (issue 13): epochs/s of the strapdown mechanisation, of the EKF's
// prediction (block-wise and, as the baseline measured in the same run, the dense (9+n_s)³
// products with the same Φ and Q) and of its GNSS position update, for 9, 21 and 27 states; and
// the Monte Carlo's time per run (120 s at 100 Hz, WN+RW+2*GM per axis, 27 states, one thread).
// Run: build/release/bench/nav_benchmark   (bench/README.md "Navigation")
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "latent/nav/attitude.hpp"
#include "latent/nav/emulate.hpp"
#include "latent/nav/loosely_coupled_ekf.hpp"
#include "latent/nav/mechanisation.hpp"
#include "latent/nav/monte_carlo.hpp"
#include "latent/nav/trajectory.hpp"

namespace nav = latent::nav;

namespace {

constexpr double deg = std::numbers::pi / 180.0;
const nav::Geodetic origin{46.56906655 * deg, 6.54108161 * deg, 517.891};

// A level coordinated turn, 20 m/s on a 200 m radius, sampled at 100 Hz.
nav::Trajectory turn(double span_s) {
  nav::Trajectory tr;
  tr.source = "turn";
  const double R = 200, v = 20, w = v / R, rate = 100;
  const double bank = std::atan(v * v / (R * 9.806));
  for (int i = 0; i <= static_cast<int>(span_s * rate); ++i) {
    const double t = i / rate;
    tr.time_s.push_back(t);
    tr.position.push_back(nav::ned_to_geodetic(
        Eigen::Vector3d(R * std::sin(w * t), R * (1 - std::cos(w * t)), 0.0), origin));
    tr.attitude.push_back(nav::Euler{bank, 0.0, w * t});
  }
  return tr;
}

const nav::EmulateResult& imu() {
  static const nav::EmulateResult r = nav::emulate(turn(120));
  return r;
}

// Models per axis for state counts 9 (WN), 21 (RC+GM+WN) and 27 (WN+RW+2*GM).
struct Models {
  std::string gyro, accel;
};
Models models_for(int states) {
  if (states == 9) return {"WN(sigma2=1e-6)", "WN(sigma2=1e-4)"};
  if (states == 21)
    return {"RC(sigma2=1e-8)+GM(beta=0.05,sigma2_gm=1e-8)+WN(sigma2=1e-6)",
            "RC(sigma2=1e-4)+GM(beta=0.02,sigma2_gm=1e-4)+WN(sigma2=1e-4)"};
  return {
      "WN(sigma2=1e-6)+RW(gamma2=1e-12)+GM(beta=0.05,sigma2_gm=1e-8)+GM(beta=2,sigma2_gm=1e-7)",
      "WN(sigma2=1e-4)+RW(gamma2=1e-10)+GM(beta=0.02,sigma2_gm=1e-5)+GM(beta=1,sigma2_gm=1e-5)"};
}

std::vector<latent::process::Model> three(const std::string& text) {
  std::vector<latent::process::Model> m;
  for (int a = 0; a < 3; ++a) {
    m.push_back(latent::process::Model::parse(text));
    m.back().set_rate_hz(100);
  }
  return m;
}

nav::LooselyCoupledOptions filter_options(int states, bool dense) {
  const Models m = models_for(states);
  nav::LooselyCoupledOptions o;
  o.gyro_models = three(m.gyro);
  o.accel_models = three(m.accel);
  o.position_sigma_m = Eigen::Vector3d::Constant(0.1);
  o.velocity_sigma_m_s = Eigen::Vector3d::Constant(0.05);
  o.attitude_sigma_rad = Eigen::Vector3d::Constant(0.1 * deg);
  o.dense_propagation = dense;
  return o;
}

void BM_Mechanisation(benchmark::State& state) {
  const auto& r = imu();
  std::size_t steps = 0;
  for (auto _ : state) {
    nav::Mechanisation mech(r.reference[0]);
    for (std::size_t i = 1; i < r.time_s.size(); ++i) mech.step(r.increment(i));
    benchmark::DoNotOptimize(mech.state().position.lat_rad);
    steps += r.time_s.size() - 1;
  }
  state.counters["epochs_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Mechanisation)->Unit(benchmark::kMillisecond);

// Filter prediction (mechanisation included, as the EKF runs it), per state count; arg 1 = dense.
void BM_FilterPredict(benchmark::State& state) {
  const int states = static_cast<int>(state.range(0));
  const bool dense = state.range(1) != 0;
  const auto& r = imu();
  const nav::LooselyCoupledOptions o = filter_options(states, dense);
  std::size_t steps = 0;
  for (auto _ : state) {
    nav::LooselyCoupledEkf ekf(r.reference[0], o);
    for (std::size_t i = 1; i < r.time_s.size(); ++i) ekf.predict(r.increment(i));
    benchmark::DoNotOptimize(ekf.P()(0, 0));
    steps += r.time_s.size() - 1;
  }
  state.counters["states"] = states;
  state.counters["epochs_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.SetLabel(dense ? "dense (baseline)" : "block-wise");
}
BENCHMARK(BM_FilterPredict)
    ->ArgsProduct({{9, 21, 27}, {0, 1}})
    ->ArgNames({"states", "dense"})
    ->Unit(benchmark::kMillisecond);

// GNSS position update (Joseph form) alone, on a propagated covariance.
void BM_FilterUpdatePosition(benchmark::State& state) {
  const int states = static_cast<int>(state.range(0));
  const auto& r = imu();
  nav::LooselyCoupledEkf base(r.reference[0], filter_options(states, false));
  for (std::size_t i = 1; i <= 100; ++i) base.predict(r.increment(i));
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity() * 4e-4;
  const nav::Geodetic fix = r.reference[100].position;
  std::size_t updates = 0;
  for (auto _ : state) {
    state.PauseTiming();
    nav::LooselyCoupledEkf ekf = base;
    state.ResumeTiming();
    benchmark::DoNotOptimize(ekf.update_position(fix, R).nis);
    ++updates;
  }
  state.counters["states"] = states;
  state.counters["updates_per_s"] =
      benchmark::Counter(static_cast<double>(updates), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FilterUpdatePosition)->Arg(9)->Arg(21)->Arg(27)->ArgName("states");

// The Monte Carlo per run, one thread: emulation shared, truth errors simulated, GNSS at 1 Hz, a
// 30 s outage, 27 states; arg 1 = dense propagation (the baseline).
void BM_MonteCarloPerRun(benchmark::State& state) {
  const bool dense = state.range(0) != 0;
  static const nav::Trajectory tr = turn(120);
  nav::MonteCarloOptions o;
  const Models m = models_for(27);
  o.truth_gyro_models = three(m.gyro);
  o.truth_accel_models = three(m.accel);
  o.filter = filter_options(27, dense);
  o.runs = 10;
  o.outages = {{50, 80}};
  o.threads = 1;
  int runs = 0;
  for (auto _ : state) {
    const nav::MonteCarloResult res = nav::monte_carlo(tr, {}, o);
    benchmark::DoNotOptimize(res.fraction_inside);
    runs += o.runs;
  }
  state.counters["runs_per_s"] =
      benchmark::Counter(static_cast<double>(runs), benchmark::Counter::kIsRate);
  state.SetLabel(dense ? "dense (baseline)" : "block-wise");
}
BENCHMARK(BM_MonteCarloPerRun)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("dense")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
