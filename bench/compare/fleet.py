#!/usr/bin/env python3
"""Fleet speed-up (issue 15): 6 files x 6 axes x 1e6 samples (.npy, WN + RW + GM per axis at
100 Hz) calibrated serially and on a dask.distributed LocalCluster of 2 worker processes, in the
same run; the cluster is started before the clock (its start-up is printed apart). Prints the
median of `repeats` runs of each and the ratio; the tables must be identical.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/compare/fleet.py [repeats] [dir]
"""
import pathlib
import statistics
import sys
import tempfile
import time

import numpy as np

import latent
import latent.fleet

TRUTH = "WN(sigma2=7.6e-7)+GM(beta=0.01,sigma2_gm=2.3e-9)+RW(gamma2=1e-12)"


def main() -> None:
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    d = pathlib.Path(sys.argv[2] if len(sys.argv) > 2 else tempfile.mkdtemp(prefix="fleet_"))
    d.mkdir(parents=True, exist_ok=True)
    paths = []
    for i in range(6):
        p = d / f"imu{i}.npy"
        if not p.exists():
            cols = [latent.simulate(TRUTH, n=1_000_000, rate=100, seed=1000 * i + a)
                    for a in range(6)]
            np.save(p, np.column_stack(cols))
        paths.append(p)
    from dask.distributed import Client, LocalCluster

    t0 = time.perf_counter()
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                           dashboard_address=None, env=latent.fleet.WORKER_ENV)
    client = Client(cluster)
    startup = time.perf_counter() - t0
    serial_t, cluster_t = [], []
    try:
        for _ in range(repeats):
            t0 = time.perf_counter()
            a = latent.fleet.calibrate(paths, 100, "WN+RW+GM", client="serial")
            serial_t.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            b = latent.fleet.calibrate(paths, 100, "WN+RW+GM", client=client)
            cluster_t.append(time.perf_counter() - t0)
    finally:
        client.close()
        cluster.close()
    cols = [c for c in a.columns if c != "seconds"]
    same = a[cols].astype(str).equals(b[cols].astype(str))
    s, c = statistics.median(serial_t), statistics.median(cluster_t)
    print(f"files 6 x axes 6 x 1e6 samples; cluster start-up {startup:.2f} s (not timed below)")
    print(f"serial    median {s:.3f} s  {[round(t, 3) for t in serial_t]}")
    print(f"2 workers median {c:.3f} s  {[round(t, 3) for t in cluster_t]}")
    print(f"speed-up {s / c:.2f}x; tables identical: {same}")
    if not same:
        sys.exit(1)


if __name__ == "__main__":
    main()
