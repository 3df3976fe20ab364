#!/usr/bin/env bash
# End-to-end time of `latent allan` (and `latent wv`) on the real ADIS16405 recording
# (1e6 rows × 6 columns, gzip CSV), against a baseline measured in the same run: decompressing
# the file (zcat > /dev/null), the least any tool reading it must do. Median of 5 runs each.
# Usage: bench/compare/cli_end_to_end.sh [build/release/latent] [file.csv.gz]
set -euo pipefail
cd "$(dirname "$0")/../.."
latent=${1:-build/release/latent}
file=${2:-../shared/data/imu/adis16405/adis16405_imu1_100Hz.csv.gz}
[ -f "$file" ] || { echo "no $file (needs ../shared/data)"; exit 0; }

median() { sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
time_it() {  # prints seconds for one run of "$@"
  local t0 t1
  t0=$(date +%s.%N); "$@" >/dev/null 2>&1; t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc -l
}
peak_kib() { /usr/bin/time -f %M "$@" 2>&1 >/dev/null | tail -n 1; }

base=$(for i in 1 2 3 4 5; do time_it zcat "$file"; done | median)
allan=$(for i in 1 2 3 4 5; do time_it "$latent" allan "$file" --rate 100 -q; done | median)
allan1=$(for i in 1 2 3 4 5; do time_it "$latent" allan "$file" --rate 100 --columns gyro_x -q; done | median)
wv=$(for i in 1 2 3 4 5; do time_it "$latent" wv "$file" --rate 100 -q; done | median)
info=$(for i in 1 2 3 4 5; do time_it "$latent" info "$file" --rate 100 -q; done | median)
mem=$(peak_kib "$latent" allan "$file" --rate 100 -q)

printf '| command (ADIS16405, 1e6 rows × 6 cols, gzip CSV) | median s | ratio to zcat |\n|---|---|---|\n'
printf '| zcat (baseline) | %.3f | 1.00 |\n' "$base"
printf '| latent info | %.3f | %.2f |\n' "$info" "$(echo "$info / $base" | bc -l)"
printf '| latent allan (6 columns, octave, EDF CIs) | %.3f | %.2f |\n' "$allan" "$(echo "$allan / $base" | bc -l)"
printf '| latent allan --columns gyro_x | %.3f | %.2f |\n' "$allan1" "$(echo "$allan1 / $base" | bc -l)"
printf '| latent wv (6 columns) | %.3f | %.2f |\n' "$wv" "$(echo "$wv / $base" | bc -l)"
printf 'peak RSS of latent allan (6 columns): %s KiB (data: 6 × 1e6 doubles = 46875 KiB)\n' "$mem"
