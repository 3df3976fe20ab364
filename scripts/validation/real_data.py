#!/usr/bin/python3
"""Real-data GMWM validation of the `latent` CLI (issue 3).

Fits the six static ADIS16405 recordings (6 axes x 6 replicates) and the contaminated XSens MTi-G gyro X of
/work/shared/data with `latent fit --json`, then writes

  * PNG figures into docs/img/ (empirical WV with its CI band vs the fitted WV, total and per component),
  * the markdown tables of the "Real data" section of docs/validation.md (stdout, or --md FILE, or
    --update-doc to replace the text between the markers in docs/validation.md).

Re-run with:  /usr/bin/python3 scripts/validation/real_data.py --latent build/release/latent
Needs numpy and matplotlib (the system python has them). The data is read in place, never copied.
Every fit runs sequentially with --threads 1 (the machine is shared).
"""

import argparse
import gzip
import json
import math
import os
import subprocess
import sys
import time

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

RATE_HZ = 100.0
REPLICATES = [1, 2, 3, 4, 5, 6]
Z95 = 1.959963984540054
N_FITS = 0  # latent fit invocations (each fits several columns)  # two-sided 95 % normal quantile

# Model choice per sensor, justified from the empirical WV shape in docs/validation.md ("Real data").
# Gyros: slope -1 from 0.3 s to ~20 s (WN), a flattening 40-300 s (bias instability -> one slow GM) and a
#   rise at the largest scales (RW). Levels 1-4 (tau < 0.32 s) are left out: the on-chip filter colours the
#   noise there (slope -0.6 between the first two levels instead of -1) and gyro_z carries a narrow-band
#   line in the 12.5-25 Hz band (the level-2 WV is as large as level 1).
# Accels: slope -1 at small scales (WN), a bump around 0.4-1.3 s (a fast GM, tau_c ~ 0.2 s), then a rise from
#   ~20 s (RW). Levels 1-2 are left out for the same on-chip filter reason.
SENSORS = {
    "gyro": dict(columns=["gyro_x", "gyro_y", "gyro_z"], unit="deg/s", model="WN+GM+RW", levels="5-18"),
    "accel": dict(columns=["accel_x", "accel_y", "accel_z"], unit="g", model="WN+GM+RW", levels="3-18"),
}
# Sensitivity fits (reported in a compact table): the richer gyro model on more levels.
SENSITIVITY = [
    dict(sensor="gyro", model="WN+GM+GM+RW", levels="3-18"),
    dict(sensor="gyro", model="WN+GM+RW", levels="1-18"),
    dict(sensor="accel", model="WN+GM+RW", levels="1-18"),
]

# Datasheet-style units. value_in_cli_unit * factor -> value in the shown unit.
G0 = 9.80665  # m/s^2 per g (standard gravity)
ENG_UNITS = {
    "gyro": {
        "noise_density": ("ARW N [°/√h]", 60.0),  # deg/s/sqrt(Hz) = deg/sqrt(s) -> deg/sqrt(h): x sqrt(3600)
        "stationary_sigma": ("GM σ [°/h]", 3600.0),
        "correlation_time": ("GM τc [s]", 1.0),
        "rate_random_walk": ("RRW K [°/h/√h]", 3600.0 * 60.0),  # deg/s/sqrt(s) -> deg/h/sqrt(h)
    },
    "accel": {
        "noise_density": ("VRW N [m/s/√h]", G0 * 60.0),  # g/sqrt(Hz) -> m/s/sqrt(h)
        "stationary_sigma": ("GM σ [mg]", 1000.0),
        "correlation_time": ("GM τc [s]", 1.0),
        "rate_random_walk": ("RW K [µg/√s]", 1e6),  # g*sqrt(Hz) = g/sqrt(s)
    },
}

MTIG_PUBLISHED = {  # data README, course fits of 2*AR1 (phi, sigma2) pairs, slow AR1 listed first there
    "robust": [(0.9946183, 1.214890e-09), (0.1382817, 2.199745e-05)],
    "classical": [(0.9939795, 1.176002e-09), (0.01607737, 3.154224e-05)],
}


# ----------------------------------------------------------------------------------------------------- helpers
def log(msg):
    print(msg, file=sys.stderr, flush=True)


def run_fit(latent, path, out_json, columns, unit, model, levels=None, weights="optimal", robust=False,
            eff=None):
    cmd = [latent, "fit", path, "--rate", str(RATE_HZ), "--columns", ",".join(columns), "--model", model,
           "--weights", weights, "--ci", "asymptotic", "--threads", "1", "--json", "-q"]
    if unit:
        cmd += ["--unit", unit]
    if levels:
        cmd += ["--levels", levels]
    if robust:
        cmd += ["--robust"]
        if eff is not None:
            cmd += ["--eff", str(eff)]
    cmd += ["-o", out_json]
    global N_FITS
    N_FITS += 1
    t0 = time.time()
    res = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if res.returncode != 0 or not os.path.exists(out_json):
        raise RuntimeError("fit failed (%d): %s\n%s" % (res.returncode, " ".join(cmd), res.stderr))
    with open(out_json) as f:
        fits = json.load(f)
    fits["command"] = " ".join(_shell_quote(c) for c in cmd[:-2])  # without "-o FILE"
    fits["wall_s"] = time.time() - t0
    return fits


def _shell_quote(s):
    return s if all(ch.isalnum() or ch in "-_./,=:+" for ch in s) else "'" + s.replace("'", "'\\''") + "'"


def chi2_sf(x, k):
    """Upper tail of chi^2_k via Q(a+1, y) = Q(a, y) + y^a e^-y / Gamma(a+1) (k integer)."""
    y = x / 2.0
    if k % 2 == 0:
        q, a = math.exp(-y), 1.0
    else:
        q, a = math.erfc(math.sqrt(y)), 0.5
    while a < k / 2.0 - 1e-9:
        q += math.exp(a * math.log(y) - y - math.lgamma(a + 1.0)) if y > 0 else 0.0
        a += 1.0
    return min(max(q, 0.0), 1.0)


def ar1_wv(phi, sigma2, tau):
    """MATHS 1.1 Haar WV of an AR1 at scale tau (samples)."""
    tau = np.asarray(tau, dtype=float)
    num = (phi * phi - 1.0) * tau + 2.0 * phi * (phi ** tau - 4.0 * phi ** (tau / 2.0) + 3.0)
    return sigma2 * num / ((phi - 1.0) ** 3 * (phi + 1.0) * tau * tau)


def fmt(v, digits=3):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "–"
    if v == 0:
        return "0"
    a = abs(v)
    if 1e-3 <= a < 1e4:
        return "%.*g" % (digits, v)
    m, e = ("%.*e" % (digits - 1, v)).split("e")
    return "%s·10^%d" % (m, int(e))


def fmt_ci(lo, hi, f=1.0):
    lo = None if lo is None else lo * f
    hi = None if hi is None else hi * f
    return "(%s, %s)" % (fmt(lo), fmt(hi))


def eng(col, name):
    for e in col["engineering"]:
        if e["name"] == name:
            return e
    return None


def param(col, name):
    for p in col["parameters"]:
        if p["name"] == name:
            return p
    return None


def ar1_params(col):
    """(phi, sigma2, phi_ci, sigma2_ci) per AR1 component, sorted slow (largest phi) first."""
    out = []
    k = 1
    while True:
        ph = param(col, "AR1[%d].phi" % k)
        s2 = param(col, "AR1[%d].sigma2" % k)
        if ph is None:
            break
        out.append((ph, s2))
        k += 1
    out.sort(key=lambda t: -t[0]["value"])
    return out


def objective(nu_hat, nu_model, omega, first, last):
    r = (np.asarray(nu_hat) - np.asarray(nu_model))[first - 1:last]
    om = np.asarray(omega)
    if om.shape[0] != r.size:  # omega over all levels: take the fitted block
        om = om[first - 1:last, first - 1:last]
    return float(r @ om @ r)


# ------------------------------------------------------------------------------------------------------- plots
def plot_wv(ax, col, unit, title, show_components=True, label_fit="fit", colour="C3", band=True,
            emp_label="empirical WV"):
    wv = col["wv"]
    t = np.array(wv["scale_s"])
    v = np.array(wv["variance"])
    if band:
        ax.fill_between(t, wv["ci_low"], wv["ci_high"], color="0.8", label="95 % CI of the " + emp_label)
        ax.plot(t, v, "o", ms=3, color="k", label=emp_label)
    first, last = col["levels"]["first"], col["levels"]["last"]
    ax.plot(t, wv["fitted"], "-", color=colour, lw=1.6, label=label_fit)
    if show_components:
        comps = np.array(wv["fitted_components"])  # level x component
        for k, name in enumerate(wv["components"]):
            ax.plot(t, comps[:, k], "--", lw=0.9, label=name)
    if first > 1:
        ax.axvspan(t[0] / 1.5, math.sqrt(t[first - 2] * t[first - 1]), color="0.93", zorder=0)
    if last < len(t):
        ax.axvspan(math.sqrt(t[last - 1] * t[last]), t[-1] * 1.5, color="0.93", zorder=0)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(t[0] / 1.5, t[-1] * 1.5)
    lo = max(min(np.min(wv["ci_low"]), np.min(v)) / 5.0, np.max(v) * 1e-7)
    ax.set_ylim(lo, np.max(wv["ci_high"]) * 3.0)
    ax.set_xlabel("scale τ [s]")
    ax.set_ylabel("wavelet variance ν² [%s]" % unit_sq(unit))
    ax.set_title(title, fontsize=9)
    ax.grid(True, which="major", lw=0.3)


def unit_sq(unit):
    return "(%s)²" % unit if "/" in unit else "%s²" % unit


def figure_axis(fits_by_rep, column, unit, model, levels, path):
    fig, axes = plt.subplots(2, 3, figsize=(12, 7), sharex=True, sharey=True)
    for ax, rep in zip(axes.flat, REPLICATES):
        col = fits_by_rep[rep][column]
        j = col["j_test"]
        ptxt = ("J p = %s" % fmt(j["p_value"], 2)) if j.get("computed") else "J n/a"
        plot_wv(ax, col, unit, "imu%d %s: %s, %s" % (rep, column, col["status"], ptxt))
        ax.label_outer()
    axes.flat[0].legend(fontsize=7, loc="lower left")
    fig.suptitle("ADIS16405 %s, %s on levels %s (optimal Ω), grey = levels not fitted" %
                 (column, model, levels), fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


# ----------------------------------------------------------------------------------------------------- ADIS
def adis(latent, data, work, img):
    fits = {}  # rep -> column -> col
    commands = {}
    for rep in REPLICATES:
        path = os.path.join(data, "imu/adis16405/adis16405_imu%d_100Hz.csv.gz" % rep)
        fits[rep] = {}
        for sensor, cfg in SENSORS.items():
            out = os.path.join(work, "adis_imu%d_%s.json" % (rep, sensor))
            log("fit imu%d %s %s levels %s" % (rep, sensor, cfg["model"], cfg["levels"]))
            res = run_fit(latent, path, out, cfg["columns"], cfg["unit"], cfg["model"], cfg["levels"])
            commands[(rep, sensor)] = res["command"]
            for col in res["columns"]:
                col["command"] = res["command"]
                fits[rep][col["column"]] = col
    sens = []
    for s in SENSITIVITY:
        cfg = SENSORS[s["sensor"]]
        rows = {}
        for rep in REPLICATES:
            path = os.path.join(data, "imu/adis16405/adis16405_imu%d_100Hz.csv.gz" % rep)
            out = os.path.join(work, "adis_imu%d_%s_%s_%s.json" % (rep, s["sensor"], s["model"].replace("+", "_"),
                                                                   s["levels"]))
            log("sensitivity imu%d %s %s levels %s" % (rep, s["sensor"], s["model"], s["levels"]))
            res = run_fit(latent, path, out, cfg["columns"], cfg["unit"], s["model"], s["levels"])
            for col in res["columns"]:
                col["command"] = res["command"]
                rows[(rep, col["column"])] = col
        sens.append((s, rows))
    for sensor, cfg in SENSORS.items():
        for column in cfg["columns"]:
            figure_axis(fits, column, cfg["unit"], cfg["model"], cfg["levels"],
                        os.path.join(img, "real_adis16405_%s.png" % column))
    return fits, sens


def consistency(values, lows, highs):
    """Across-replicate homogeneity on the log scale: Q = sum ((ln x_i - m)/se_i)^2 with se_i from the 95 % CI
    half-width in logs and m the inverse-variance weighted mean; Q ~ chi^2_{R-1} if the replicates share one
    true value and the intervals are right. Returns (Q, p, sd_log_between, median se_log)."""
    x, se = [], []
    for v, lo, hi in zip(values, lows, highs):
        if v is None or v <= 0 or lo is None or hi is None or lo <= 0 or hi <= lo:
            continue
        x.append(math.log(v))
        se.append((math.log(hi) - math.log(lo)) / (2.0 * Z95))
    if len(x) < 2:
        return None
    x, se = np.array(x), np.array(se)
    w = 1.0 / se ** 2
    m = float(np.sum(w * x) / np.sum(w))
    q = float(np.sum(((x - m) / se) ** 2))
    return q, chi2_sf(q, len(x) - 1), float(np.std(x, ddof=1)), float(np.median(se)), len(x)


def adis_tables(fits, sens):
    out = []
    for sensor, cfg in SENSORS.items():
        units = ENG_UNITS[sensor]
        names = list(units.keys())
        for column in cfg["columns"]:
            out.append("#### %s (%s on levels %s, optimal Ω, 95 %% asymptotic intervals)\n" %
                       (column, cfg["model"], cfg["levels"]))
            out.append("| replicate | " + " | ".join(units[n][0] for n in names) + " | J (dof), p | status |")
            out.append("|---" * (len(names) + 3) + "|")
            per_name = {n: ([], [], []) for n in names}
            for rep in REPLICATES:
                col = fits[rep][column]
                cells = []
                for n in names:
                    e = eng(col, n)
                    f = units[n][1]
                    if e is None:
                        cells.append("–")
                        continue
                    cells.append("%s %s" % (fmt(e["value"] * f), fmt_ci(e["ci_low"], e["ci_high"], f)))
                    per_name[n][0].append(e["value"])
                    per_name[n][1].append(e["ci_low"])
                    per_name[n][2].append(e["ci_high"])
                j = col["j_test"]
                jtxt = ("%s (%d), %s" % (fmt(j["statistic"]), j["dof"], fmt(j["p_value"], 2))
                        if j.get("computed") else "not computed")
                st = col["status"] + ("" if col["status"] == "ok" else ": " + col["message"])
                out.append("| imu%d | " % rep + " | ".join(cells) + " | %s | %s |" % (jtxt, st))
            # spread row
            cells_mean, cells_cons = [], []
            for n in names:
                vals = np.array(per_name[n][0], dtype=float) * units[n][1]
                if vals.size == 0:
                    cells_mean.append("–")
                    cells_cons.append("–")
                    continue
                cells_mean.append("%s ± %s" % (fmt(float(np.mean(vals))), fmt(float(np.std(vals, ddof=1)))))
                c = consistency(*per_name[n])
                cells_cons.append("–" if c is None else "Q = %s, p = %s; SD/SE = %.1f" %
                                  (fmt(c[0]), fmt(c[1], 2), c[2] / c[3]))
            out.append("| mean ± SD (6 reps) | " + " | ".join(cells_mean) + " | | |")
            out.append("| homogeneity χ²₅ | " + " | ".join(cells_cons) + " | | |")
            out.append("")
    # sensitivity
    out.append("#### Sensitivity: other models / level ranges (ARW or VRW N, and the J-test), imu1–imu6\n")
    out.append("| sensor | model, levels | column | N per replicate (imu1…imu6) | J/dof per replicate | "
               "statuses |")
    out.append("|---|---|---|---|---|---|")
    for s, rows in sens:
        cfg = SENSORS[s["sensor"]]
        f = ENG_UNITS[s["sensor"]]["noise_density"][1]
        for column in cfg["columns"]:
            ns, js, sts = [], [], []
            for rep in REPLICATES:
                col = rows[(rep, column)]
                e = eng(col, "noise_density")
                ns.append(fmt(e["value"] * f) if e else "–")
                j = col["j_test"]
                js.append("%.3g" % (j["statistic"] / j["dof"]) if j.get("computed") and j["dof"] > 0 else "n/a")
                sts.append(col["status"])
            stc = {x: sts.count(x) for x in sts}
            out.append("| %s | %s, %s | %s | %s | %s | %s |" % (
                s["sensor"], s["model"], s["levels"], column, " ".join(ns), " ".join(js),
                ", ".join("%s %d" % kv for kv in sorted(stc.items()))))
    out.append("")
    return "\n".join(out)


# ----------------------------------------------------------------------------------------------------- MTi-G
def mtig_outliers(path):
    with gzip.open(path, "rt") as f:
        x = np.loadtxt(f, skiprows=1)
    med = np.median(x)
    mad = 1.4826 * np.median(np.abs(x - med))
    z = np.abs(x - med) / mad
    return x.size, med, mad, int(np.sum(z > 5)), int(np.sum(z > 10)), float(np.max(z))


def mtig(latent, data, work, img):
    path = os.path.join(data, "imu/mtig_contaminated/mtig_cont_imu1_gyroX_100Hz.csv.gz")
    runs = [  # (key, label, weights, robust, eff)
        ("classical_diag", "classical, diagonal Ω", "diagonal", False, None),
        ("classical_opt", "classical, optimal Ω", "optimal", False, None),
        ("robust06_diag", "robust eff 0.6, diagonal Ω", "diagonal", True, 0.6),
        ("robust06_opt", "robust eff 0.6, optimal Ω", "optimal", True, 0.6),
        # MATHS 9: the course's package computes its biweight constant with a sign error, so its requested
        # 0.6 delivers ~0.73 true Gaussian efficiency; eff 0.73 here is the same tuning constant.
        ("robust073_diag", "robust eff 0.73 (= course c), diagonal Ω", "diagonal", True, 0.73),
        # One-step η₃ diagonal Ω, diag η/(2ν̂²) (--weights diagonal-eta3). This is NOT the course's Ω: that one is
        # diag 1/(CI width)² (gmwm::Weights::diagonal_ci_width, which the CLI does not expose yet; the comparison
        # with the course on its own Ω is tests/cli/real_data_reference_test.cpp, MtigCourseOmega...).
        ("classical_eta3", "classical, one-step η₃ diagonal Ω", "diagonal-eta3", False, None),
        ("robust073_eta3", "robust eff 0.73 (= course c), one-step η₃ diagonal Ω", "diagonal-eta3",
         True, 0.73),
    ]
    res = {}
    for key, label, w, rob, eff in runs:
        log("fit MTi-G %s" % label)
        r = run_fit(latent, path, os.path.join(work, "mtig_%s.json" % key), ["gyro_x"], "", "2*AR1", None, w,
                    rob, eff)
        col = r["columns"][0]
        col["command"] = r["command"]
        col["label"] = label
        res[key] = col
    outl = mtig_outliers(path)

    # figure: left classical fit on classical WV, middle robust fit on robust WV, right both fits vs robust WV
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.8))
    c, r = res["classical_diag"], res["robust06_diag"]
    plot_wv(axes[0], c, "unit", "classical WV, classical 2·AR1 fit (diagonal Ω)")
    plot_wv(axes[1], r, "unit", "robust WV (eff 0.6), robust 2·AR1 fit (diagonal Ω)")
    ax = axes[2]
    # Ratios to the robust empirical WV: where the outliers pull the classical fit, it leaves the robust band.
    t = np.array(r["wv"]["scale_s"])
    tau = np.array(r["wv"]["scale_samples"])
    base = np.array(r["wv"]["variance"])
    ax.fill_between(t, np.array(r["wv"]["ci_low"]) / base, np.array(r["wv"]["ci_high"]) / base, color="0.8",
                    label="95 % CI of the robust WV (eff 0.6)")
    ax.plot(t, np.array(c["wv"]["variance"]) / base, "s", ms=3, mfc="none", color="C0", label="classical WV")
    ax.plot(t, np.array(c["wv"]["fitted"]) / base, "-", color="C0", lw=1.4, label="classical fit (latent)")
    ax.plot(t, np.array(r["wv"]["fitted"]) / base, "-", color="C3", lw=1.4, label="robust fit, eff 0.6 (latent)")
    r73 = res["robust073_diag"]
    ax.plot(t, np.array(r73["wv"]["fitted"]) / base, "-", color="C2", lw=1.2, label="robust fit, eff 0.73 (latent)")
    for key, colr in (("robust", "C3"), ("classical", "C0")):
        nu = sum(ar1_wv(ph, s2, tau) for ph, s2 in MTIG_PUBLISHED[key])
        ax.plot(t, nu / base, ":", color=colr, lw=1.8, label="%s fit (course, published)" % key)
    ax.axhline(1.0, color="k", lw=0.5)
    ax.set_ylim(0.4, 3.0)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("scale τ [s]")
    ax.set_ylabel("ratio to the robust empirical WV [–]")
    ax.set_title("fits ÷ robust WV: the classical fit is pulled up at τ ≤ 0.1 s", fontsize=9)
    ax.grid(True, which="major", lw=0.3)
    for a in axes[:2]:
        a.set_ylabel("wavelet variance ν² [(unit as recorded)²]")
    axes[1].set_ylabel("")
    axes[2].legend(fontsize=7, loc="upper right")
    axes[0].legend(fontsize=7, loc="lower left")
    fig.suptitle("XSens MTi-G gyro X with outliers (5·10^5 samples, 100 Hz): 2·AR1, classical vs robust GMWM",
                 fontsize=11)
    fig.tight_layout()
    fig.savefig(os.path.join(img, "real_mtig_robust_vs_classical.png"), dpi=80)
    plt.close(fig)
    return res, outl


def mtig_tables(res, outl):
    n, med, mad, n5, n10, zmax = outl
    out = ["Outlier census of the raw series (median %s, 1.4826·MAD %s): %d samples beyond 5 MAD-σ, %d beyond "
           "10, the largest at %.0f MAD-σ (N = %d).\n" % (fmt(med), fmt(mad), n5, n10, zmax, n)]
    out.append("| fit | slow AR1 φ (95 % CI) | slow AR1 σ² | fast AR1 φ | fast AR1 σ² | J (dof), p | status |")
    out.append("|---|---|---|---|---|---|---|")
    for key, pub in (("classical", MTIG_PUBLISHED["classical"]), ("robust", MTIG_PUBLISHED["robust"])):
        out.append("| **course, %s** (published) | %s | %s | %s | %s | | |" % (
            key, fmt(pub[0][0], 7), fmt(pub[0][1], 7), fmt(pub[1][0], 7), fmt(pub[1][1], 7)))
    for key, col in res.items():
        a = ar1_params(col)
        cells = []
        for ph, s2 in a:
            cells.append("%s %s" % (fmt(ph["value"], 5), fmt_ci(ph["ci_low"], ph["ci_high"])))
            cells.append("%s %s" % (fmt(s2["value"], 4), fmt_ci(s2["ci_low"], s2["ci_high"])))
        j = col["j_test"]
        jtxt = "%s (%d), %s" % (fmt(j["statistic"]), j["dof"], fmt(j["p_value"], 2)) if j.get("computed") else "–"
        st = col["status"] + ("" if col["status"] == "ok" else ": " + col["message"])
        out.append("| latent, %s | %s | %s | %s |" % (col["label"], " | ".join(cells), jtxt, st))
    out.append("")
    # objective comparison: our weights and our WV, our estimate vs the course's estimate
    out.append("Objective (ν̂ − ν(θ))ᵀ Ω (ν̂ − ν(θ)) with latent's ν̂ and Ω, at latent's estimate and at the "
               "course's published estimate:\n")
    out.append("| fit | at latent θ̂ | at course θ |")
    out.append("|---|---|---|")
    for key, pubkey in (("classical_eta3", "classical"), ("robust073_eta3", "robust"), ("classical_diag", "classical"),
                        ("robust073_diag", "robust"), ("robust06_diag", "robust")):
        col = res[key]
        wv = col["wv"]
        tau = np.array(wv["scale_samples"])
        first, last = col["levels"]["first"], col["levels"]["last"]
        nu_pub = sum(ar1_wv(ph, s2, tau) for ph, s2 in MTIG_PUBLISHED[pubkey])
        o_ours = objective(wv["variance"], wv["fitted"], col["omega"], first, last)
        o_pub = objective(wv["variance"], nu_pub, col["omega"], first, last)
        out.append("| %s vs course %s | %s | %s |" % (col["label"], pubkey, fmt(o_ours, 4), fmt(o_pub, 4)))
    out.append("")
    # pull of the outliers: classical WV and fit relative to the robust WV at the smallest scales
    c, r = res["classical_diag"], res["robust06_diag"]
    base = np.array(r["wv"]["variance"])
    out.append("Pull of the outliers, levels 1–6 (τ = 0.02 … 0.64 s): classical WV ÷ robust WV = " +
               ", ".join("%.2f" % x for x in (np.array(c["wv"]["variance"]) / base)[:6]) +
               "; classical fit ÷ robust fit (both latent, diagonal Ω) = " +
               ", ".join("%.2f" % x for x in (np.array(c["wv"]["fitted"]) / np.array(r["wv"]["fitted"]))[:6]) +
               ".\n")
    resid = []
    for key in ("classical_diag", "robust06_diag", "robust073_diag"):
        col = res[key]
        sd = np.sqrt(np.diag(np.array(col["wv_covariance"])))
        z = (np.array(col["wv"]["variance"]) - np.array(col["wv"]["fitted"])) / sd
        resid.append("%s: %s" % (col["label"], " ".join("%+.1f" % x for x in z[:8])))
    out.append("Standardised WV residuals (ν̂ − ν(θ̂))/SD(ν̂), levels 1–8: " + "; ".join(resid) + ".\n")
    return "\n".join(out)


def commands_block(fits, res):
    cmds = [fits[1][cfg["columns"][0]]["command"] for cfg in SENSORS.values()]
    cmds += [col["command"] for col in res.values()]
    return "```\n" + "\n".join(cmds) + "\n```\n"


BEGIN = "<!-- real-data tables: generated by scripts/validation/real_data.py, do not edit by hand -->"
END = "<!-- end of generated real-data tables -->"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--latent", default="build/release/latent", help="latent CLI binary")
    ap.add_argument("--data", default="/work/shared/data", help="shared data directory (read in place)")
    ap.add_argument("--img", default="docs/img", help="where the PNGs go")
    ap.add_argument("--work", default="build/validation/real_data", help="scratch directory for fit JSONs")
    ap.add_argument("--md", default=None, help="also write the generated markdown to FILE")
    ap.add_argument("--update-doc", default=None, metavar="DOC",
                    help="replace the generated block between the markers in DOC (e.g. docs/validation.md)")
    args = ap.parse_args()
    if not os.path.exists(args.latent):
        sys.exit("latent binary not found: %s (give --latent)" % args.latent)
    os.makedirs(args.img, exist_ok=True)
    os.makedirs(args.work, exist_ok=True)
    t0 = time.time()
    version = subprocess.run([args.latent, "--version"], capture_output=True, text=True).stdout.strip()
    fits, sens = adis(args.latent, args.data, args.work, args.img)
    res, outl = mtig(args.latent, args.data, args.work, args.img)
    md = [BEGIN, "",
          "Generated by `scripts/validation/real_data.py` with `%s` (%s); %d `latent fit` runs in %.0f s wall." %
          (args.latent, version or "version ?", N_FITS, time.time() - t0), "",
          "### ADIS16405, six replicates", "", adis_tables(fits, sens),
          "### MTi-G gyro X with outliers: 2·AR1, classical vs robust", "", mtig_tables(res, outl),
          "Command lines (ADIS: shown for imu1, the same for imu2 … imu6; `--columns` lists the three axes):", "",
          commands_block(fits, res), END]
    text = "\n".join(md) + "\n"
    print(text)
    if args.md:
        with open(args.md, "w") as f:
            f.write(text)
    if args.update_doc:
        with open(args.update_doc) as f:
            doc = f.read()
        if BEGIN not in doc or END not in doc:
            sys.exit("markers not found in %s" % args.update_doc)
        a = doc.index(BEGIN)
        b = doc.index(END) + len(END)
        with open(args.update_doc, "w") as f:
            f.write(doc[:a] + text.rstrip("\n") + doc[b:])


if __name__ == "__main__":
    main()
