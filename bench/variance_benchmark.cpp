// Speed and memory of the variance module against a plain read pass over the same data.
//   build/release/bench/variance_benchmark [N ...]   (default 1e6 1e7 1e8)
// Each N runs in a forked child so that its peak RSS (getrusage ru_maxrss) is its own.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <utility>
#include <vector>

#include "latent/core/random.hpp"
#include "latent/variance/allan_variance.hpp"
#include "latent/variance/wavelet_variance.hpp"

namespace {

template <class F>
double median_seconds(F&& f, int reps) {
  std::vector<double> t;
  for (int r = 0; r < reps; ++r) {
    const auto a = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

volatile double sink = 0;

double cpu_now() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Median wall and median process CPU time of f (all threads).
template <class F>
std::pair<double, double> median_wall_cpu(F&& f, int reps) {
  std::vector<double> w, c;
  for (int r = 0; r < reps; ++r) {
    const auto a = std::chrono::steady_clock::now();
    const double c0 = cpu_now();
    f();
    c.push_back(cpu_now() - c0);
    w.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
  }
  std::sort(w.begin(), w.end());
  std::sort(c.begin(), c.end());
  return {w[w.size() / 2], c[c.size() / 2]};
}

// Issue 16: what the intervals of `latent allan` cost next to the deviation they serve (octave
// overlapping AV of rate data, WN + RW so that the identification differences at large m):
// c = deviation only, e = with intervals and α identified per τ, f = with intervals at a given α
// (the EDF and χ² part alone). (e − c)/c is the identification + EDF cost per unit of deviation.
void run_intervals(long n) {
  std::vector<double> x(static_cast<std::size_t>(n)), rw(static_cast<std::size_t>(n));
  latent::Rng rng(2);
  rng.fill_normal(x);
  rng.fill_normal(rw);
  double acc = 0;
  for (long i = 0; i < n; ++i) {
    acc += 1e-3 * rw[i];
    x[i] += acc;
  }
  const int reps = n >= 100000000 ? 3 : 5;
  latent::variance::AllanOptions none, ident, given;
  none.intervals = false;
  given.noise_alpha = 0;
  const auto c = median_wall_cpu(
      [&] { sink = latent::variance::allan_variance(x, 1.0, none).variance[0]; }, reps);
  const auto e = median_wall_cpu(
      [&] { sink = latent::variance::allan_variance(x, 1.0, ident).dev_low[0]; }, reps);
  const auto f = median_wall_cpu(
      [&] { sink = latent::variance::allan_variance(x, 1.0, given).dev_low[0]; }, reps);
  std::printf("%10.0e %9.4f %9.4f %9.4f %9.4f %9.4f %9.4f %8.2f %8.2f\n", static_cast<double>(n),
              c.first, e.first, f.first, c.second, e.second, f.second,
              (e.first - c.first) / c.first, (e.second - c.second) / c.second);
  std::fflush(stdout);
}

// The baseline: the fastest plain read of x we can write. 16 independent accumulators (a single
// one is bound by the add latency, 1.33× slower at N = 2e7: issue 10), an inner loop the compiler
// turns into independent SIMD adds, an AVX2 clone chosen at run time as the library's hot loops
// are, and both cores when `threads` > 1 (the measured WV + AV uses both).
__attribute__((target_clones("avx2", "default"))) double sum_block(const double* x, long n) {
  constexpr int K = 16;
  double acc[K] = {};
  long i = 0;
  for (; i + K <= n; i += K)
    for (int k = 0; k < K; ++k) acc[k] += x[i + k];
  double s = 0;
  for (; i < n; ++i) s += x[i];
  for (int k = 0; k < K; ++k) s += acc[k];
  return s;
}

double fast_read(const std::vector<double>& x, int threads) {
  const long n = static_cast<long>(x.size());
  double total = 0;
#pragma omp parallel num_threads(threads) reduction(+ : total)
  {
    const long t = omp_get_thread_num(), T = omp_get_num_threads();
    const long lo = n * t / T, hi = n * (t + 1) / T;
    total += sum_block(x.data() + lo, hi - lo);
  }
  return total;
}

void run(long n) {
  std::vector<double> x(static_cast<std::size_t>(n));
  latent::Rng(1).fill_normal(x);
  const int reps = n >= 100000000 ? 3 : 5;
  // The former baseline (one scalar accumulator), kept for comparison with earlier tables.
  const double t_scalar = median_seconds(
      [&] {
        double s = 0;
        for (double v : x) s += v;
        sink = s;
      },
      reps);
  const int threads = omp_get_max_threads();
  const double t_read1 = median_seconds([&] { sink = fast_read(x, 1); }, reps);
  const double t_read = median_seconds([&] { sink = fast_read(x, threads); }, reps);
  const double t_wv =
      median_seconds([&] { sink = latent::variance::wavelet_variance(x).variance[0]; }, reps);
  latent::variance::AllanOptions ao;
  ao.intervals = false;
  const double t_av = median_seconds(
      [&] { sink = latent::variance::allan_variance(x, 1.0, ao).variance[0]; }, reps);
  const double t_both = median_seconds(
      [&] {
        const auto wv = latent::variance::wavelet_variance(x);
        sink = latent::variance::allan_variance_from_wavelet(wv).variance[0];
      },
      reps);
  // The same with one OpenMP thread: the library runs its small- and large-level passes
  // concurrently when it may; this is the honest single-core figure.
  omp_set_num_threads(1);
  const double t_both1 = median_seconds(
      [&] {
        const auto wv = latent::variance::wavelet_variance(x);
        sink = latent::variance::allan_variance_from_wavelet(wv).variance[0];
      },
      reps);
  omp_set_num_threads(threads);
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  const double rss = static_cast<double>(ru.ru_maxrss) * 1024.0;
  const double bytes = static_cast<double>(n) * sizeof(double);
  std::printf("%10.0e %9.4f %9.4f %9.4f %9.4f %9.4f %9.4f %9.4f %8.1f %8.1f %8.2f %8.2f\n",
              static_cast<double>(n), t_scalar, t_read1, t_read, t_wv, t_av, t_both, t_both1,
              t_both / t_read, t_both1 / t_read1, t_scalar / t_read1, rss / bytes);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<long> ns;
  for (int i = 1; i < argc; ++i) ns.push_back(static_cast<long>(std::atof(argv[i])));
  if (ns.empty()) ns = {1000000, 10000000, 100000000};
  std::printf(
      "# median wall time [s]. Baselines: a0 = one-accumulator scalar sum (the former baseline),\n"
      "# a1 = 16-accumulator SIMD sum on one thread, a = the same on all OpenMP threads.\n"
      "# d = WV + octave AV (all threads), d1 = d on one thread; ratios d/a and d1/a1 (same\n"
      "# thread count); a0/a1 = how much the former baseline flattered; targets: d/a <= 15,\n"
      "# peak RSS / array bytes <= 2.2\n");
  std::printf("%10s %9s %9s %9s %9s %9s %9s %9s %8s %8s %8s %8s\n", "N", "a0:scal", "a1:read1",
              "a:read", "b:WV", "c:AVoct", "d:WV+AV", "d1:1thr", "d/a", "d1/a1", "a0/a1",
              "RSS/arr");
  std::fflush(stdout);  // or the children print the header again
  for (long n : ns) {
    const pid_t pid = fork();
    if (pid == 0) {
      run(n);
      std::_Exit(0);
    }
    int status = 0;
    waitpid(pid, &status, 0);
  }
  std::printf(
      "\n# Allan intervals (issue 16), octave overlapping AV of WN + RW rate data, median wall "
      "and\n"
      "# CPU [s]: c = deviation only, e = with intervals and identified α, f = intervals at a\n"
      "# given α; (e−c)/c = identification + EDF cost per unit of deviation (target < 1)\n");
  std::printf("%10s %9s %9s %9s %9s %9s %9s %8s %8s\n", "N", "c:wall", "e:wall", "f:wall", "c:cpu",
              "e:cpu", "f:cpu", "(e-c)/c", "cpu");
  std::fflush(stdout);
  for (long n : ns) {
    const pid_t pid = fork();
    if (pid == 0) {
      run_intervals(n);
      std::_Exit(0);
    }
    int status = 0;
    waitpid(pid, &status, 0);
  }
  return 0;
}
