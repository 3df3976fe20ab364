#!/usr/bin/env bash
# Issue 15's read target: `latent wv FILE --rate 100 -q` as a whole process on a raw float64 file and
# on a .npy of N samples (both read straight into storage: io::read_f64_column) against the library
# call alone, the
# `b:WV` column of build/release/bench/variance_benchmark N (wavelet_variance on the same number of
# samples in memory, median of 5), measured in the same run. Target: whole process ≤ 1.5× the call.
# BEFORE=path/to/an/older/latent adds its times (a build that copied the file twice) for comparison.
# Usage: bench/compare/wv_read.sh [build/release] [N=1e7] [RUNS=11]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=$(realpath "${1:-build/release}")
n=${2:-1e7}
runs=${3:-11}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
latent="$build/latent"
nint=$(printf '%.0f' "$n")

median() { sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
time_it() {
  local t0 t1
  t0=$(date +%s.%N); "$@" >/dev/null 2>&1; t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc -l
}
peak_kib() { /usr/bin/time -f %M "$@" 2>&1 >/dev/null | tail -n 1; }

"$latent" simulate --model 'WN(sigma2=1)+RW(gamma2=1e-6)' --n "$nint" --rate 100 --seed 1 \
  -o "$dir/x.npy" 2>/dev/null
size=$(stat -c %s "$dir/x.npy")
tail -c $((nint * 8)) "$dir/x.npy" > "$dir/x.f64"
[ "$(stat -c %s "$dir/x.f64")" -eq $((nint * 8)) ] || { echo "raw extraction failed"; exit 1; }
cat "$dir/x.f64" "$dir/x.npy" > /dev/null  # both in the page cache

lib=$("$build/bench/variance_benchmark" "$n" | awk -v n="$nint" '$1 + 0 == n {print $5; exit}')
echo "# $(date -u '+%F %H:%M UTC'), load $(cut -d' ' -f1-3 /proc/loadavg), $(git rev-parse --short HEAD), N = $nint ($size bytes as .npy)"
printf '| %s samples | median wall of %s runs | ratio to the library call | peak RSS |\n|---|---|---|---|\n' "$nint" "$runs"
printf '| `wavelet_variance` in memory (variance_benchmark b:WV, median of 5) | %.3f s | 1.00 | |\n' "$lib"
for f in x.f64 x.npy; do
  for bin in "$latent" ${BEFORE:+"$BEFORE"}; do
    t=$(for i in $(seq "$runs"); do time_it "$bin" wv "$dir/$f" --rate 100 -q; done | median)
    m=$(peak_kib "$bin" wv "$dir/$f" --rate 100 -q)
    label="latent wv $f"
    [ "$bin" = "$latent" ] || label="$label (BEFORE: $bin)"
    printf '| `%s` | %.3f s | %.2f | %d MB |\n' "$label" "$t" "$(echo "$t / $lib" | bc -l)" $((m / 1024))
  done
done
