#!/usr/bin/python3
"""Tables and the WV plot of scripts/adis_replicates.sh (docs/validation.md, "ADIS16405: six
replicates"), from the JSON files that script writes into OUT.

    /usr/bin/python3 scripts/adis_replicates_report.py OUT
writes OUT/adis_replicates.md and OUT/adis_pooled_wv.png.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(path):
    with open(path) as f:
        return json.load(f)


def engineering(col, name):
    """The first component's `name` (the WN's, or the GM's that is the white noise)."""
    for e in col["fit"]["engineering"] if "fit" in col else col["engineering"]:
        if e["name"] == name:
            return e
    return None


def main(out):
    md = []
    fig, axes = plt.subplots(2, 3, figsize=(15, 8.5), sharex=True)
    for g, group in enumerate(["gyro", "accel"]):
        per = load(os.path.join(out, f"{group}_per_recording.json"))
        sel = load(os.path.join(out, f"{group}_pooled_select.json"))
        fit = load(os.path.join(out, f"{group}_pooled_fit.json"))
        unit = "deg/s" if group == "gyro" else "g"
        md.append(f"\n**{group} ({unit})**: model selected per recording (WVIC, maximal "
                  f"QN+WN+RW+DR+3*GM), across the recordings (CV-WVIC), and the pooled fit's "
                  f"near-stationarity test (B = 99)\n")
        axes_names = [c["column"] for c in sel["columns"]]
        md.append("| axis | " + " | ".join(f"rec. {i}" for i in range(1, 7)) +
                  " | across recordings (CV-WVIC) | equivalent candidates | stationarity p | decision |")
        md.append("|---|" + "---|" * 6 + "---|---|---|---|")
        for a, name in enumerate(axes_names):
            row = [name]
            for i in range(1, 7):
                key = f"adis16405_imu{i}_100Hz/{name}"
                col = next(c for c in per["columns"] if c["column"] == key)
                row.append(col["selected"])
            sc = sel["columns"][a]
            n_eq = sum(1 for c in sc["candidates"] if c["equivalent"]) - 1
            st = fit["columns"][a]["pooled"].get("stationarity_test", {})
            row += [sc["selected"], str(n_eq), f"{st.get('p_value', float('nan')):.3g}",
                    "rejected (nearly stationary)" if st.get("rejected") else "not rejected"]
            md.append("| " + " | ".join(row) + " |")
        md.append(f"\nWhite-noise density per recording (selected model alone) and pooled, {unit}/√Hz "
                  "(95 % interval):\n")
        md.append("| axis | " + " | ".join(f"rec. {i}" for i in range(1, 7)) + " | pooled |")
        md.append("|---|" + "---|" * 7)
        for a, name in enumerate(axes_names):
            row = [name]
            for i in range(1, 7):
                key = f"adis16405_imu{i}_100Hz/{name}"
                col = next(c for c in per["columns"] if c["column"] == key)
                e = engineering(col, "noise_density")
                row.append(f"{e['value']:.4g}" if e else "–")
            e = engineering(fit["columns"][a], "noise_density")
            row.append(f"{e['value']:.4g} ({e['ci_low']:.4g}–{e['ci_high']:.4g})" if e else "–")
            md.append("| " + " | ".join(row) + " |")
        for a, name in enumerate(axes_names):
            ax = axes[g][a]
            for i in range(1, 7):
                key = f"adis16405_imu{i}_100Hz/{name}"
                col = next(c for c in per["columns"] if c["column"] == key)
                wv = col["fit"]["wv"]
                ax.loglog(wv["scale_s"], wv["variance"], ".-", lw=0.8, ms=3, alpha=0.7,
                          label=f"recording {i}")
            pf = fit["columns"][a]
            lo, hi = pf["levels"]["first"] - 1, pf["levels"]["last"]
            ax.loglog(pf["wv"]["scale_s"][lo:hi], pf["wv"]["fitted"][lo:hi], "k-", lw=2,
                      label="pooled fit: " + sel["columns"][a]["selected"])
            ax.loglog(pf["wv"]["scale_s"][:lo + 1], pf["wv"]["fitted"][:lo + 1], "k:", lw=1.5,
                      label="(levels not fitted)")
            ax.set_title(f"{name} ({unit})")
            ax.grid(True, which="both", alpha=0.3)
            if g == 1:
                ax.set_xlabel("scale τ [s]")
            if a == 0:
                ax.set_ylabel(f"Haar WV [({unit})²]")
            ax.legend(fontsize=7)
    fig.suptitle("ADIS16405: the six recordings' wavelet variances and the pooled (MGMWM) fit")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "adis_pooled_wv.png"), dpi=90)
    with open(os.path.join(out, "adis_replicates.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "/tmp/adis")
