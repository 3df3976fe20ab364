#!/usr/bin/env bash
# Whole-run speed of `latent imu` (read, Allan deviation with EDF intervals, selection among the 63
# sub-models of the default maximal model per axis, the final fits, the files and the report) on a
# 6-axis recording, against the same run's baseline: `latent allan` on the same file (read + one
# Allan pass with intervals per axis). Prints the tool's own stage times, the median of 3 runs, the
# peak RSS and the ratio. Usage: bench/compare/imu_speed.sh [recording] (default: a simulated 6-axis
# MEMS IMU, 2^20 samples at 100 Hz; the ADIS16405 recording takes --gyro-unit deg/s --accel-unit g
# via IMU_FLAGS).
set -euo pipefail
cd "$(dirname "$0")/../.."
latent=${LATENT:-build/release/latent}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
file=${1:-}
if [ -z "$file" ]; then
  file=$work/imu.csv
  g="WN(sigma2=7.6e-7)+GM(beta=0.01,sigma2_gm=2.3e-9)+RW(gamma2=1e-12)"
  a="WN(sigma2=6.9e-5)+GM(beta=0.005,sigma2_gm=2.4e-7)+RW(gamma2=1e-12)"
  "$latent" simulate --n 1048576 --rate 100 --seed 7 --model "$g" --model "$g" --model "$g" \
    --model "$a" --model "$a" --model "$a" --names gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z \
    --units rad/s,rad/s,rad/s,m/s^2,m/s^2,m/s^2 -o "$file" 2>/dev/null
fi
median() { sort -n | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}'; }
run() {  # prints wall seconds and peak KB of one run
  /usr/bin/time -f "%e %M" -o "$work/t" "$@" >/dev/null 2>"$work/err"
  cat "$work/t"
}
base=() imu=() rss=()
for i in 1 2 3; do
  read -r t _ < <(run "$latent" allan "$file" --rate 100 -q -o "$work/a.json")
  base+=("$t")
  rm -rf "$work/calib"
  read -r t m < <(run "$latent" imu "$file" --rate 100 ${IMU_FLAGS:-} -q -o "$work/calib")
  imu+=("$t") rss+=("$m")
  grep "calibrated" "$work/err"
done
b=$(printf '%s\n' "${base[@]}" | median)
t=$(printf '%s\n' "${imu[@]}" | median)
m=$(printf '%s\n' "${rss[@]}" | median)
echo "latent allan (baseline): median $b s; latent imu: median $t s, peak RSS $((m / 1024)) MB;" \
  "ratio $(awk -v t="$t" -v b="$b" 'BEGIN {printf "%.1f", t / b}')"
