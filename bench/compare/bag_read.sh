#!/usr/bin/env bash
# Issue 18: reading a ROS bag against reading the same data as CSV, measured in the same run.
# A 3-hour 200 Hz IMU recording (2 160 000 sensor_msgs/Imu messages on /imu, jittered stamps) is
# written once with Debian's rosbag (/usr/bin/python3; uncompressed and lz4 chunks) and as CSV
# (t[s] from the same integer-ns stamps, six columns with %.17g), cached under out/bench_bags/
# (git-ignored). Prints the median wall time of `latent info` over 5 runs on each file, the peak RSS
# (/usr/bin/time -f %M) and the ratio bag/CSV. Usage: bench/compare/bag_read.sh [build/release/latent]
set -euo pipefail
cd "$(dirname "$0")/../.."
latent=${1:-build/release/latent}
dir=out/bench_bags
n=${BAG_MESSAGES:-2160000}
mkdir -p "$dir"
if [ ! -f "$dir/imu_$n.done" ]; then
  echo "writing $n messages as bag (none, lz4) and CSV into $dir (once) ..." >&2
  /usr/bin/python3 - "$dir" "$n" <<'PY'
import struct, sys
import numpy as np
import genpy, rosbag
from sensor_msgs.msg import Imu
d, n = sys.argv[1], int(sys.argv[2])
rng = np.random.default_rng(18)
t0 = 1_700_000_000 * 10**9
ns = t0 + np.arange(n, dtype=np.int64) * 5_000_000 + rng.integers(-20_000, 20_000, n)
v = rng.normal(0.0, 1.0, (n, 6)) * np.array([1e-3] * 3 + [3e-2] * 3) + np.array([0, 0, 0, 0, 0, 9.81])
md5 = Imu._md5sum
for comp in ("none", "lz4"):
    with rosbag.Bag(f"{d}/imu_{n}_{comp}.bag", "w", compression=comp) as bag:
        for i in range(n):
            s, ss = divmod(int(ns[i]), 10**9)
            # Serialised by hand (the layout of sensor_msgs/Imu), written with rosbag's raw mode.
            data = (struct.pack("<IIII", i, s, ss, 3) + b"imu" + struct.pack("<13d", 0, 0, 0, 1, *([0.0] * 9))
                    + struct.pack("<3d", *v[i, :3]) + bytes(72) + struct.pack("<3d", *v[i, 3:]) + bytes(72))
            bag.write("/imu", ("sensor_msgs/Imu", data, md5, Imu), t=genpy.Time(s, ss), raw=True)
t = (ns - ns[0]) / 1e9
with open(f"{d}/imu_{n}.csv", "w") as f:
    f.write("t[s],gyro_x[rad/s],gyro_y[rad/s],gyro_z[rad/s],accel_x[m/s^2],accel_y[m/s^2],accel_z[m/s^2]\n")
    np.savetxt(f, np.column_stack([t, v]), fmt=["%.9f"] + ["%.17g"] * 6, delimiter=",")
PY
  touch "$dir/imu_$n.done"
fi
csv=$dir/imu_$n.csv
median() { sort -n | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}'; }
measure() {  # <file> [flags]: median wall s and median CPU s (user + sys) of 5 runs, peak KiB
  local f=$1 t m u s
  shift
  local ts=() cs=()
  for i in 1 2 3 4 5; do
    /usr/bin/time -f "%e %M %U %S" -o "$dir/t" "$latent" info "$f" "$@" -q >/dev/null
    read -r t m u s <"$dir/t"
    ts+=("$t") cs+=("$(echo "$u + $s" | bc -l)")
  done
  echo "$(printf '%s\n' "${ts[@]}" | median) $m $(printf '%s\n' "${cs[@]}" | median)"
}
# Five runs of each in turn (CSV, bag, lz4 bag); CPU time is the figure the shared machine's load disturbs least.
read -r tc mc cc < <(measure "$csv" --time-column t)
read -r tn mn cn < <(measure "$dir/imu_${n}_none.bag")
read -r tl ml cl < <(measure "$dir/imu_${n}_lz4.bag")
size() { du -m "$1" | cut -f1; }
printf '| input (%s messages, 200 Hz, 3 h) | size MB | median wall s | median CPU s | peak RSS MB | wall ratio | CPU ratio | RSS ratio |\n' "$n"
printf '|---|---|---|---|---|---|---|---|\n'
row() {  # <name> <file> <wall> <peak KiB> <cpu>
  printf '| %s | %s | %.2f | %.2f | %d | %.2f | %.2f | %.2f |\n' "$1" "$(size "$2")" "$3" "$5" $(($4 / 1024)) \
    "$(echo "$3 / $tc" | bc -l)" "$(echo "$5 / $cc" | bc -l)" "$(echo "$4 / $mc" | bc -l)"
}
row "CSV (latent info --time-column t)" "$csv" "$tc" "$mc" "$cc"
row "ROS 1 bag, uncompressed" "$dir/imu_${n}_none.bag" "$tn" "$mn" "$cn"
row "ROS 1 bag, lz4 chunks" "$dir/imu_${n}_lz4.bag" "$tl" "$ml" "$cl"
echo "ratios: bag / CSV in this run; load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "decoded columns: 6 × $n doubles + $n stamps = $(( n * 7 * 8 / 1048576 )) MB"
