#!/usr/bin/python3
"""The GNSS examples of docs/regression.md (issue 14): runs `latent regress --json` on the four
station files of /work/shared/data/gnss and writes

  * docs/img/gnss_<station>_<component>.png: the series (gaps visible as breaks), the fitted
    trajectory, the steps; and the residuals' Haar WV with its interval and the fitted expected WV
    (total and per component),
  * the markdown table of docs/regression.md "Examples" on stdout.

Re-run with:  /usr/bin/python3 scripts/validation/regression_plots.py --latent build/release/latent
Needs numpy and matplotlib (the system python has them). The data is read in place, never copied.
"""

import argparse
import json
import os
import subprocess
import time

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

CASES = [
    ("dobs_gmwmx_example.mom", None, "WN+PL", []),
    ("cola_PBO_dE.mom", None, "WN+PL", []),
    ("LHAS_NGL_example.tenv3", "up", "WN+PL", []),
    ("LHAS_NGL_example.tenv3", "east", "WN+PL", []),
    ("P156_PBO_example.pos", "north", "WN+PL", []),
]


def run(latent, path, component, model, extra):
    args = [latent, "regress", path, "--model", model, "--json", "-q"] + extra
    if component:
        args += ["--component", component]
    t0 = time.perf_counter()
    p = subprocess.run(args, capture_output=True, text=True, check=True)
    return json.loads(p.stdout), time.perf_counter() - t0


def plot(j, out_png):
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.2), gridspec_kw={"width_ratios": [1.7, 1]})
    s = j["series"]
    mjd = np.asarray(s["mjd"])
    y = np.array([np.nan if v is None else v for v in s["value"]]) * 1e3
    f = np.asarray(s["fitted"]) * 1e3
    ref = np.nanmedian(y)  # positions relative to their median (absolute ones are ~1e6 m)
    y, f = y - ref, f - ref
    a.plot(mjd, y, ".", ms=1.5, color="0.45", label="daily position")
    a.plot(mjd, f, "-", lw=1.2, color="C3", label="fitted trajectory")
    for st in j["steps_mjd"]:
        a.axvline(float(st), color="C0", lw=0.8, ls="--")
    a.set_xlabel("MJD [day]")
    a.set_ylabel(f"{j['component'] or 'position'} − median [mm]")
    trend = next(c for c in j["coefficients"] if c["name"] == "trend")
    a.set_title(f"{j['station']} {j['component']}: trend {1e3 * trend['value']:.3f} ± "
                f"{1e3 * trend['se']:.3f} mm/yr ({100 * j['missing_fraction']:.1f} % missing)",
                fontsize=10)
    a.legend(loc="best", fontsize=8, markerscale=4)
    w = j["residual_wv"]
    tau = np.asarray(w["scale_days"])
    b.fill_between(tau, np.asarray(w["ci_low"]) * 1e6, np.asarray(w["ci_high"]) * 1e6,
                   color="0.85", label="95 % interval")
    b.loglog(tau, np.asarray(w["variance"]) * 1e6, "o", ms=3, color="0.2",
             label="residual WV")
    b.loglog(tau, np.asarray(w["fitted"]) * 1e6, "-", color="C3", label="fitted (expected)")
    for c in w.get("components", []):
        b.loglog(tau, np.asarray(c["fitted"]) * 1e6, "--", lw=0.9, label=c["process"])
    b.set_xlabel("scale τ [day]")
    b.set_ylabel("Haar WV [mm²]")
    b.set_title(", ".join(f"{e['name']} {e['value']:.3g}" for e in j["noise"]), fontsize=8)
    b.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out_png, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--latent", default="build/release/latent")
    ap.add_argument("--data", default="/work/shared/data/gnss")
    ap.add_argument("--img", default="docs/img")
    a = ap.parse_args()
    print("| station | file | component | days (missing) | noise fitted | trend [mm/yr] | se | "
          "se white [mm/yr] | status | time [s] |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name, comp, model, extra in CASES:
        j, secs = run(a.latent, os.path.join(a.data, name), comp, model, extra)
        png = os.path.join(a.img, f"gnss_{j['station'].lower()}_{comp or 'series'}.png")
        plot(j, png)
        t = next(c for c in j["coefficients"] if c["name"] == "trend")
        noise = ", ".join(f"{e['name']} {e['value']:.4g}" for e in j["noise"])
        print(f"| {j['station']} | {name} | {comp or '—'} | {j['n_grid']} "
              f"({100 * j['missing_fraction']:.1f} %) | {noise} | {1e3 * t['value']:.3f} | "
              f"{1e3 * t['se']:.3f} | {1e3 * t['se_white_noise']:.4f} | {j['status']} | "
              f"{secs:.2f} |")


if __name__ == "__main__":
    main()
