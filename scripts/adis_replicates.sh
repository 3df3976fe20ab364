#!/usr/bin/env bash
# The six ADIS16405 recordings of ../shared/data/imu/adis16405 (docs/validation.md, "ADIS16405:
# six replicates"): model selection per recording and per axis, selection across the recordings
# (CV-WVIC), the pooled fit with the near-stationarity test, and a WV plot of every recording with
# the pooled fit. Gyros are deg/s, accelerometers g (data README).
#   scripts/adis_replicates.sh [out_dir]        (default /tmp/adis)
# Needs the Release build (build/release/latent) and /usr/bin/python3 with matplotlib.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT="${1:-/tmp/adis}"
DATA="${LATENT_SHARED_DATA:-../shared/data}/imu/adis16405"
L=build/release/latent
MODEL="QN+WN+RW+DR+3*GM"
mkdir -p "$OUT"
files=()
for i in 1 2 3 4 5 6; do files+=("$DATA/adis16405_imu${i}_100Hz.csv.gz"); done
for group in gyro accel; do
  # Levels as in the single-recording study of docs/validation.md: the sensor's internal filter makes
  # the first levels flatter than any white noise (gyros from level 5 = 0.16 s, accels from 3).
  if [ "$group" = gyro ]; then cols=gyro_x,gyro_y,gyro_z; unit=deg/s; levels=5-18
  else cols=accel_x,accel_y,accel_z; unit=g; levels=3-18; fi
  echo "== $group: selection per recording"
  "$L" select "${files[@]}" --rate 100 --columns "$cols" --unit "$unit" --levels "$levels" \
    --model "$MODEL" -q -o "$OUT/${group}_per_recording.json"
  echo "== $group: selection across the recordings (CV-WVIC)"
  "$L" select "${files[@]}" --rate 100 --columns "$cols" --unit "$unit" --levels "$levels" \
    --model "$MODEL" --pool \
    -q -o "$OUT/${group}_pooled_select.json" --model-out "$OUT/${group}_pooled_model.txt"
  echo "== $group: pooled fit of the selected models with the near-stationarity test"
  "$L" fit "${files[@]}" --rate 100 --columns "$cols" --unit "$unit" --levels "$levels" \
    --model @"$OUT/${group}_pooled_model.txt" --pool --stationarity-test \
    --stationarity-replicates 99 -q -o "$OUT/${group}_pooled_fit.json"
done
/usr/bin/python3 scripts/adis_replicates_report.py "$OUT"
