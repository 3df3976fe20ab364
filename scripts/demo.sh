#!/usr/bin/env bash
# The main job on the embedded default: simulate a realistic 6-axis MEMS IMU at rest (100 Hz, 2^20 samples
# ≈ 2.9 h) and calibrate it in one command (`latent imu`): per axis the Allan deviation with intervals,
# the IEEE 952 read-offs, the selection of a noise model among the 63 sub-models of QN+WN+RW+DR+3*GM and
# its GMWM fit; one datasheet table; Kalibr imu.yaml, model files and summary.json in out/demo/calib/.
set -euo pipefail
cd "$(dirname "$0")/.."

cmake --preset release >/dev/null
cmake --build --preset release --target latent_cli latent_python
# The Python package, for Debian's /usr/bin/python3: into /usr/local/lib/python3.X/dist-packages
# (on that interpreter's path; README "Python"), so that `import latent` works right after this.
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO cmake --install build/release --component python
(cd / && /usr/bin/python3 -c "import latent; print('Python: latent', latent.__version__, 'from', latent.__file__)")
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

echo "== Allan deviation of gyro_x with the Allan-slope estimates (ranges found automatically)"
"$latent" allan "$out/imu.csv" --rate 100 --columns gyro_x --slopes auto

echo "== latent imu: the whole calibration"
"$latent" imu "$out/imu.csv" --rate 100 -o "$out/calib"

echo "== outputs in $out/calib/"
ls -l "$out/calib"
echo "== open $out/calib/report.html in a browser (self-contained, works offline)"
