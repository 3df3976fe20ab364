#!/usr/bin/env python3
"""CSV parsing rate (issue 15): one IMU-like CSV (a time column and 6 axes, `rows` rows, written
with 17 significant digits) read by latent.read_series, numpy.loadtxt and pandas.read_csv in the
same run; MB/s of the file and the ratio to latent, best of `repeats` (the file is in the page
cache after the first read). Every reader must give the same numbers.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/compare/csv_rate.py [rows] [repeats]
"""
import os
import sys
import tempfile
import time

import numpy as np

import latent


def best(f, repeats):
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = f()
        ts.append(time.perf_counter() - t0)
    return min(ts), out


def main():
    rows = int(float(sys.argv[1])) if len(sys.argv) > 1 else 1_000_000
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 3
    rng = np.random.default_rng(5)
    data = np.column_stack([np.arange(rows) / 100.0, rng.normal(size=(rows, 6)) * 1e-3])
    names = ["time", "gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z"]
    fd, path = tempfile.mkstemp(suffix=".csv")
    os.close(fd)
    try:
        np.savetxt(path, data, delimiter=",", header=",".join(names), comments="", fmt="%.17g")
        mb = os.path.getsize(path) / 1e6
        t_l, rec = best(lambda: latent.read_series(path, time_column="time"), repeats)
        t_n, arr = best(lambda: np.loadtxt(path, delimiter=",", skiprows=1), repeats)
        import pandas as pd

        t_p, df = best(lambda: pd.read_csv(path, float_precision="round_trip"), repeats)
        for k, n in enumerate(names[1:], start=1):
            assert np.array_equal(rec[n], arr[:, k]) and np.array_equal(rec[n], df[n].to_numpy())
        print(f"{rows} rows x 7 columns, {mb:.1f} MB; best of {repeats}; identical values")
        for label, t in (("latent.read_series", t_l), ("numpy.loadtxt", t_n),
                         ("pandas.read_csv (round_trip)", t_p)):
            print(f"{label:30s} {t:7.3f} s  {mb / t:7.1f} MB/s  {t / t_l:6.2f}x latent's time")
    finally:
        os.remove(path)


if __name__ == "__main__":
    main()
