#!/usr/bin/env bash
# Whole-run times of `latent regress` (issue 14), each against the same run with --method ols (the
# same reading, design and output, without the noise fit), measured in the same script:
#  1. DOBS (../shared/data/gnss/dobs_gmwmx_example.mom, 5 559 days, WN+PL): median wall time of
#     RUNS runs of the CLI with each method (target: gmwmx < 0.1 s; mle, the exact likelihood, is
#     the in-tree baseline of the same fit: its ratio to gmwmx is printed). Skipped with a message when
#     the file is absent. The in-process regress() times are bench/regression_benchmark.cpp's.
#  2. A network of STATIONS simulated 10-year daily stations (.mom files, written once into
#     $NET_DIR, default /tmp/latent_gnss_net_<STATIONS>): WN σ² = (1.5 mm)² + PL(κ = −0.8,
#     σ² = (1 mm)²) from `latent simulate` (one column, i.e. one seeded stream, per station), a
#     trend, an annual term,
#     two steps at random days (as "# offset" header lines), 5 % missing days from a two-state
#     Markov chain with mean gap 5 days; `latent regress DIR/*.mom --model WN+PL -o velocities.csv
#     -q -j THREADS`: wall time (target < 60 s on 2 threads) and peak RSS (/usr/bin/time -f %M),
#     median of NET_RUNS runs, for the methods in NET_METHODS (default "ols gmwmx"; gmwmx2, whose
#     conjugate-gradient solves took 68 s for the 1000 stations at 2e73b0b, on request).
# Usage: bench/compare/regress_speed.sh [build/release/latent] [STATIONS=1000 (0: DOBS only)] [RUNS=11]
#        [NET_RUNS=3] [THREADS=2]
set -euo pipefail
cd "$(dirname "$0")/../.."
latent=$(realpath "${1:-build/release/latent}")
stations=${2:-1000}
runs=${3:-11}
net_runs=${4:-3}
threads=${5:-2}
shared=${LATENT_SHARED_DATA:-../shared/data}
dobs=$shared/gnss/dobs_gmwmx_example.mom
net=${NET_DIR:-/tmp/latent_gnss_net_$stations}
py=/usr/bin/python3

median() { sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
time_it() {  # seconds of one run of "$@"
  local t0 t1
  t0=$(date +%s.%N); "$@" >/dev/null 2>&1; t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc -l
}
ratio() { echo "$1 / $2" | bc -l; }

echo "# $(date -u '+%F %H:%M UTC'), load $(cut -d' ' -f1-3 /proc/loadavg), $(git rev-parse --short HEAD)"
if [ -f "$dobs" ]; then
  declare -A t
  for i in $(seq "$runs"); do  # interleaved: the three methods share the machine's state
    for m in ols gmwmx gmwmx2 mle; do
      t[$m]+="$(time_it "$latent" regress "$dobs" --model WN+PL --method "$m") "
    done
  done
  for m in ols gmwmx gmwmx2 mle; do t[$m]=$(printf '%s\n' ${t[$m]} | median); done
  printf '\n| DOBS, 5 559 days, `latent regress FILE --model WN+PL --method M` | median wall of %s runs | ratio to ols | ratio to gmwmx |\n|---|---|---|---|\n' "$runs"
  for m in ols gmwmx gmwmx2 mle; do
    printf '| %s | %.3f s | %.2f | %.2f |\n' "$m" "${t[$m]}" "$(ratio "${t[$m]}" "${t[ols]}")" \
      "$(ratio "${t[$m]}" "${t[gmwmx]}")"
  done
  printf '| R gmwmx (published, ../shared/data/README.md; not measured) | 1.66 s | |\n'
  printf '| Hector MLE (published, same source; not measured) | 431 s | |\n'
else
  echo "$dobs absent: the DOBS part is skipped (set LATENT_SHARED_DATA)"
fi

# 2. The network (STATIONS = 0: skipped).
if [ "$stations" -eq 0 ]; then exit 0; fi
if [ ! -f "$net/done" ]; then
  mkdir -p "$net"
  model="WN(sigma2=2.25e-6)+PL(kappa=-0.8,sigma2=1e-6)"
  args=()
  for i in $(seq "$stations"); do args+=(--model "$model"); done
  "$latent" simulate "${args[@]}" --n 3653 --seed 2026 -o "$net/noise.npy" 2>/dev/null
  "$py" - "$net" "$stations" <<'EOF'
import sys, numpy as np
net, n_st = sys.argv[1], int(sys.argv[2])
e = np.load(f"{net}/noise.npy")  # 3653 × stations
rng = np.random.default_rng(2026)
t0, days = 55197.0, e.shape[0]  # 2010-01-01
t = t0 + np.arange(days)
p2 = 0.2; p1 = p2 * 0.05 / 0.95  # mean gap 1/p2 = 5 days, stationary missing share 5 %
for s in range(n_st):
    steps = np.sort(rng.choice(np.arange(200, days - 200), 2, replace=False)) + t0
    y = (rng.uniform(-5, 5) * 1e-3 / 365.25 * (t - t[days // 2])
         + 2e-3 * np.sin(2 * np.pi * t / 365.25 + rng.uniform(0, 2 * np.pi)) + e[:, s])
    for st in steps:
        y += rng.normal(0, 5e-3) * (t >= st)
    u = rng.uniform(size=days)
    obs = np.ones(days, bool)
    miss = False
    for k in range(1, days - 1):
        miss = (u[k] >= p2) if miss else (u[k] < p1)
        obs[k] = not miss
    with open(f"{net}/st{s:04d}.mom", "w") as f:
        f.write("# sampling period 1.0\n")
        for st in steps:
            f.write(f"# offset {st:.1f}\n")
        for tk, yk in zip(t[obs], y[obs]):
            f.write(f"{tk:.1f} {yk:.6f}\n")
EOF
  rm -f "$net/noise.npy"
  touch "$net/done"
fi
n_files=$(ls "$net"/*.mom | wc -l)
net_methods=${NET_METHODS:-ols gmwmx}
declare -A wall mem
for i in $(seq "$net_runs"); do  # interleaved, as above
  for m in $net_methods; do
    /usr/bin/time -f '%e %M' -o "$net/time.txt" "$latent" regress "$net"/*.mom --model WN+PL \
      --method "$m" -o "$net/velocities_$m.csv" -q -j "$threads" >/dev/null 2>&1
    read -r w k < "$net/time.txt"
    wall[$m]+="$w "; mem[$m]+="$k "
  done
done
for m in $net_methods; do
  wall[$m]=$(printf '%s\n' ${wall[$m]} | median)
  mem[$m]=$(printf '%s\n' ${mem[$m]} | median)
done
printf '\n| network: %s stations × 10 yr (5 %% gaps), `latent regress DIR/*.mom --model WN+PL --method M -o velocities.csv -q -j %s` | median wall of %s runs | ratio to ols | peak RSS |\n|---|---|---|---|\n' \
  "$n_files" "$threads" "$net_runs"
for m in $net_methods; do
  printf '| %s | %.2f s | %.2f | %d MB |\n' "$m" "${wall[$m]}" "$(ratio "${wall[$m]}" "${wall[ols]}")" "$((mem[$m] / 1024))"
done
echo "velocities: $(wc -l < "$net/velocities_gmwmx.csv") lines in $net/velocities_gmwmx.csv"
