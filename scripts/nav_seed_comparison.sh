#!/usr/bin/env bash
# The seed's comparison (issue 13; docs/navigation.md "The seed's comparison with real noise"):
# filter models for the ADIS16405 fitted on replicate 1 — the GMWM selection of `latent imu`, the
# Allan read-offs as WN+RW, and their WN alone — and a WN+GM model KF-tuned by `nav tune` on a
# training run (example_2 with a window of replicate 3 as its sensor errors, GNSS 1 Hz, no outage),
# run by `nav mc --compare` on the same realisations
# of example_2 (120 s at 100 Hz) with GNSS at 1 Hz (σ 2 cm), the sensor errors being random windows of
# the *other* recording, replicate 2 (out of sample), for outages of 10, 30 and 60 s.
# Prints a Markdown table; the JSON summaries stay in $OUT.
#   RUNS=200 bash scripts/nav_seed_comparison.sh      (about 2 min on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
L=${LATENT:-build/release/latent}
DATA=${LATENT_SHARED_DATA:-../shared/data}
RUNS=${RUNS:-200}
OUT=${OUT:-out/seed_comparison}
ADIS=$DATA/imu/adis16405
TRAJ=$DATA/trajectories/smac_navigation/example_2_traj_ned.csv
mkdir -p "$OUT"

$L imu "$ADIS/adis16405_imu1_100Hz.csv.gz" --rate 100 --gyro-unit deg/s --accel-unit g -q \
  -o "$OUT/gmwm" 2>"$OUT/imu.log" || { cat "$OUT/imu.log"; exit 1; }

# WN+RW from the IEEE 952 read-offs (per sample at 100 Hz: σ² = N²f, γ² = K²/f), and the WN alone.
/usr/bin/python3 - "$OUT" <<'EOF'
import json, os, sys
out = sys.argv[1]
j = json.load(open(os.path.join(out, "gmwm", "summary.json")))
f = j["rate_hz"]
lines = {"allan": {"gyro": [], "accel": []}, "wn": {"gyro": [], "accel": []}}
for a in j["axes"]:
    r = {x["symbol"]: x["value"] for x in a["readoffs"]}
    wn = "WN(sigma2=%.17g)" % (r["N"] ** 2 * f)
    rw = "RW(gamma2=%.17g)" % (r["K"] ** 2 / f)
    lines["allan"][a["sensor"]].append("%s: %s+%s" % (a["column"], wn, rw))
    lines["wn"][a["sensor"]].append("%s: %s" % (a["column"], wn))
for name, sensors in lines.items():
    os.makedirs(os.path.join(out, name), exist_ok=True)
    for s, ls in sensors.items():
        with open(os.path.join(out, name, s + "_models.txt"), "w") as fh:
            fh.write("# %s axes x, y, z at %g Hz, from the Allan read-offs of %s\n" % (s, f, j["file"]))
            fh.write("\n".join(ls) + "\n")
EOF

# The training run of nav tune: the noise-free IMU along example_2 plus a window of replicate 3
# (mean removed, in SI), GNSS at 1 Hz with σ 2 cm; tune WN+GM per sensor from the read-offs.
$L nav emulate --trajectory "$TRAJ" -o "$OUT/emu.csv" 2>/dev/null
/usr/bin/python3 - "$OUT" "$ADIS/adis16405_imu3_100Hz.csv.gz" "$TRAJ" <<'EOF'
import gzip, math, sys
import numpy as np
out, rec, traj = sys.argv[1:4]
emu = np.genfromtxt(out + "/emu.csv", delimiter=",", names=True)
n = len(emu)
raw = np.loadtxt(gzip.open(rec, "rt"), delimiter=",", skiprows=1, max_rows=200000)
rng = np.random.default_rng(7)
w = rng.integers(0, len(raw) - n)
win = raw[w:w + n].copy()
win -= win.mean(axis=0)
win[:, :3] *= math.pi / 180  # deg/s → rad/s
win[:, 3:] *= 9.80665        # g → m/s² (standard gravity)
cols = [emu[name] for name in emu.dtype.names]
with open(out + "/imu_train.csv", "w") as f:
    f.write("time_s,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z\n")
    for i in range(n):
        vals = [cols[0][i]] + [cols[1 + c][i] + win[i, c] for c in range(6)]
        f.write(",".join("%.17g" % v for v in vals) + "\n")
tr = np.genfromtxt(traj, delimiter=",", names=True)
with open(out + "/gnss_train.csv", "w") as f:
    f.write("t_s,x_N_m,x_E_m,x_D_m\n")
    for row in tr:
        t = row[0]
        if abs(t - round(t)) < 1e-9 and t > 0:
            e = rng.normal(0, 0.02, 3)
            f.write("%.17g,%.17g,%.17g,%.17g\n" % (t, row[1] + e[0], row[2] + e[1], row[3] + e[2]))
EOF
$L nav tune --trajectory "$TRAJ" --imu "$OUT/imu_train.csv" --gnss "$OUT/gnss_train.csv" \
  --start "$OUT/gmwm" -q -o "$OUT/tuned"

for outage in 50-60 50-80 50-110; do
  $L nav mc --trajectory "$TRAJ" --noise-recording "$ADIS/adis16405_imu2_100Hz.csv.gz" \
    --noise-units deg/s,g --compare "gmwm=$OUT/gmwm,allan=$OUT/allan,kf-tuned=$OUT/tuned,wn=$OUT/wn" \
    --runs "$RUNS" --gnss-rate 1 --gnss-sigma 0.02 --outage "$outage" --seed 1 \
    -o "$OUT/mc_$outage.json" --epochs "$OUT/mc_$outage.csv"
done

/usr/bin/python3 - "$OUT" <<'EOF'
import json, os, sys
out = sys.argv[1]
rows = {}
for outage in ["50-60", "50-80", "50-110"]:
    j = json.load(open(os.path.join(out, "mc_%s.json" % outage)))
    for f in j["filters"]:
        d = f["outages"][0]
        rows.setdefault(f["name"], {"states": f["states"]})[outage] = (
            d["rms_horizontal_m"], d["mean_sigma_horizontal_m"], f["fraction_of_epochs_in_band"],
            f["fraction_of_outage_epochs_in_band"])
runs = j["runs"]
print("| filter model | states | 10 s outage: drift RMS / filter σ [m] | 30 s | 60 s | ANEES in band, all / outage epochs (30 s run) |")
print("|---|---|---|---|---|---|")
for name, r in rows.items():
    cells = ["%.3g / %.3g" % (r[o][0], r[o][1]) for o in ["50-60", "50-80", "50-110"]]
    a = r["50-80"]
    print("| %s | %d | %s | %.0f %% / %.0f %% |" % (name, r["states"], " | ".join(cells), 100 * a[2], 100 * a[3]))
print("\n%d runs per outage, seed 1, ANEES band [%.3g, %.3g]" % (runs, j["anees_band"][0], j["anees_band"][1]))
EOF
