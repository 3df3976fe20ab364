#!/usr/bin/env python3
"""From a static gyro recording to a fitted error model, in the steps of a notebook: Allan
deviation with its intervals, Haar wavelet variance, a GMWM fit of WN + RW + GM, and one figure
with the AD, the WV with the fitted WV and its components, and the parameter table.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/gyro_allan_wv_fit.py \\
        [recording.csv.gz column unit] [out.png]

Without arguments it simulates the README's gyro (2^20 samples at 100 Hz, rad/s); with a file it
reads the column as the CLI would (latent.read_series), e.g. an ADIS16405 recording:
    ... gyro_allan_wv_fit.py ../shared/data/imu/adis16405/adis16405_imu1_100Hz.csv.gz gyro_x deg/s
"""
import sys

import numpy as np

import latent

# 1. The data: a recording's column, or a simulated gyro.
if len(sys.argv) >= 4:
    rec = latent.read_series(sys.argv[1], columns=[sys.argv[2]], unit=sys.argv[3], rate=100)
    x, rate, unit, label = rec[sys.argv[2]], rec.rate, sys.argv[3], f"{sys.argv[1]}: {sys.argv[2]}"
    out = sys.argv[4] if len(sys.argv) > 4 else "/tmp/gyro_allan_wv_fit.png"
else:
    truth = "WN(sigma2=7.6e-7)+GM(beta=0.01,sigma2_gm=2.3e-9)+RW(gamma2=1e-12)"
    x, rate, unit, label = latent.simulate(truth, n=2**20, rate=100, seed=2), 100.0, "rad/s", truth
    out = sys.argv[1] if len(sys.argv) > 1 else "/tmp/gyro_allan_wv_fit.png"

# 2. Allan deviation (overlapping, octave taus) with its EDF intervals.
av = latent.allan(x, rate, kind="overlapping", taus="octave")
# 3. Wavelet variance and 4. the GMWM fit (its WV carries the fitted WV and each component's).
fit = latent.fit(x, "WN+RW+GM", rate, unit=unit)
print(fit)

# 5. One figure.
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
a1.loglog(av.tau, av.adev, "o-", ms=3, label="overlapping AD")
a1.fill_between(av.tau, av.lo, av.hi, alpha=0.3, label="95 % interval")
a1.set_xlabel("τ [s]")
a1.set_ylabel(f"Allan deviation [{unit}]")
a1.grid(True, which="both", alpha=0.3)
a1.legend()
wv = fit.wv
a2.loglog(wv.tau, wv.variance, "o", ms=3, label="ν̂² (empirical WV)")
a2.fill_between(wv.tau, wv.lo, wv.hi, alpha=0.3, label="95 % interval")
a2.loglog(wv.tau, wv.fitted, "k-", label=f"fitted ({fit.status})")
comps = np.asarray(wv.fitted_components)
for k, name in enumerate(wv.components):
    a2.loglog(wv.tau, comps[:, k], "--", lw=1, label=name)
a2.set_xlabel("τ [s]")
a2.set_ylabel(f"wavelet variance [({unit})²]")
a2.grid(True, which="both", alpha=0.3)
a2.legend(fontsize=8)
fig.suptitle(label, fontsize=9)
fig.tight_layout()
fig.savefig(out, dpi=120)
print(f"wrote {out}", file=sys.stderr)
