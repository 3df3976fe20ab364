#!/usr/bin/env python3
"""Python overhead (issue 15), one run: latent.wavelet_variance on N = 1e6 against the library call
alone (the b:WV column of build/release/bench/variance_benchmark at the same N, its median), and
latent.allan (octave overlapping ADEV, with and without intervals) against allantools.oadev
(taus="octave", no intervals) on the same array when ALLANTOOLS_DIR points at an allantools
source tree (run with Debian's numpy; skipped otherwise). Medians of `repeats` calls.

    PYTHONPATH=build/release/python ALLANTOOLS_DIR=/path/to/allantools \\
      /usr/bin/python3 bench/compare/python_overhead.py [repeats] [N]
"""
import os
import pathlib
import statistics
import subprocess
import sys
import time

import latent

root = pathlib.Path(__file__).resolve().parents[2]


def median_time(f, repeats):
    f()  # first call: imports, page faults
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts)


def library_wv_seconds(n):
    exe = root / "build" / "release" / "bench" / "variance_benchmark"
    out = subprocess.run([str(exe), f"{n:g}"], capture_output=True, text=True).stdout
    lines = out.splitlines()
    head = next(i for i, l in enumerate(lines) if "b:WV" in l)
    col = lines[head].split().index("b:WV")
    return float(lines[head + 1].split()[col])


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 21
    n = int(float(sys.argv[2])) if len(sys.argv) > 2 else 1_000_000
    x = latent.simulate("WN(sigma2=1e-4)+RW(gamma2=1e-9)", n=n, rate=100, seed=11)
    t_py = median_time(lambda: latent.wavelet_variance(x, 100), repeats)
    t_lib = library_wv_seconds(n)
    print(f"N = {n:g}, medians of {repeats}")
    print(f"latent.wavelet_variance (Python)   {t_py:.5f} s")
    print(f"library call (variance_benchmark)  {t_lib:.5f} s   ratio {t_py / t_lib:.3f} "
          "(target <= 1.1; the benchmark prints 4 decimals)")
    t_av = median_time(lambda: latent.allan(x, 100, taus="octave"), repeats)
    t_av0 = median_time(lambda: latent.allan(x, 100, taus="octave", ci=False), repeats)
    print(f"latent.allan octave, intervals      {t_av:.5f} s")
    print(f"latent.allan octave, ci=False       {t_av0:.5f} s")
    at_dir = os.environ.get("ALLANTOOLS_DIR")
    if not at_dir:
        print("allantools: skipped (ALLANTOOLS_DIR unset)")
        return
    sys.path.insert(0, at_dir)
    import allantools
    import numpy as np

    t_at = median_time(lambda: allantools.oadev(x, rate=100.0, data_type="freq", taus="octave"),
                       max(3, repeats // 4))
    taus, ad, _, _ = allantools.oadev(x, rate=100.0, data_type="freq", taus="octave")
    r = latent.allan(x, 100, taus="octave", ci=False)
    common = np.intersect1d(np.round(taus, 9), np.round(r.tau, 9))
    a = {round(t, 9): v for t, v in zip(taus, ad)}
    b = {round(t, 9): v for t, v in zip(r.tau, r.adev)}
    worst = max(abs(a[t] / b[t] - 1) for t in common)
    print(f"allantools.oadev octave (no CIs)    {t_at:.5f} s   (commit in {at_dir})")
    print(f"speed-up: with intervals {t_at / t_av:.1f}x, without {t_at / t_av0:.1f}x "
          f"(target >= 20x); {len(common)} common taus agree to {worst:.1e}")


if __name__ == "__main__":
    main()
