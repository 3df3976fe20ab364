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
  return 0;
}
