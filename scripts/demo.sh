#!/usr/bin/env bash
# The main job on the embedded default: simulate a realistic 6-axis MEMS IMU at rest (100 Hz, 2^20 samples
# ≈ 2.9 h), characterise it (Allan deviation, wavelet variance) and fit each axis's error model (GMWM).
# Everything goes to out/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."

cmake --preset release >/dev/null
cmake --build --preset release --target latent_cli
latent=build/release/latent
out=out/demo
mkdir -p "$out"

# Per-sample models (MATHS §1): gyro in rad/s — ARW 0.3 deg/√h, bias instability ≈ 10 deg/h as a GM with
# T_c = 100 s, rate random walk 1e-5 rad/s/√s; accel in m/s² — VRW 0.05 m/s/√h, 50 µg GM with T_c = 200 s,
# acceleration random walk 1e-5 m/s²/√s.
gyro="WN(sigma2=7.6e-7)+GM(beta=0.01,sigma2_gm=2.3e-9)+RW(gamma2=1e-12)"
accel="WN(sigma2=6.9e-5)+GM(beta=0.005,sigma2_gm=2.4e-7)+RW(gamma2=1e-12)"

echo "== simulate (6 axes, 2^20 samples at 100 Hz)"
"$latent" simulate --n 1048576 --rate 100 --seed 7 \
  --model "$gyro" --model "$gyro" --model "$gyro" --model "$accel" --model "$accel" --model "$accel" \
  --names gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z --units rad/s,rad/s,rad/s,m/s^2,m/s^2,m/s^2 \
  -o "$out/imu.csv"

echo "== info"
"$latent" info "$out/imu.csv" --rate 100

echo "== Allan deviation (overlapping, octave, Greenhall EDF intervals)"
"$latent" allan "$out/imu.csv" --rate 100 --columns gyro_x,accel_x
"$latent" allan "$out/imu.csv" --rate 100 -q -o "$out/allan.csv"

echo "== Haar wavelet variance, gyro_x"
"$latent" wv "$out/imu.csv" --rate 100 --column gyro_x
"$latent" wv "$out/imu.csv" --rate 100 --column gyro_x -q -o "$out/wv_gyro_x.json"

if "$latent" fit --help >/dev/null 2>&1; then
  echo "== GMWM fit of every axis"
  "$latent" fit "$out/imu.csv" --rate 100 --model "WN+GM+RW" --model-out "$out/fitted_models.txt" \
    -o "$out/fit.json"
fi
echo "== outputs in $out/"
ls -l "$out"
