#!/usr/bin/env python3
"""The six ADIS16405 recordings of ../shared/data/imu/adis16405 (6 files x 6 axes, 100 Hz, about
1.2 million samples each) calibrated as one fleet on a dask.distributed LocalCluster: a GMWM fit
of WN + RW + GM per axis, one row per file and axis, written to a CSV and plotted.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/fleet_adis16405.py [out_dir]

(LATENT_SHARED_DATA overrides ../shared/data; LATENT_FLEET_SCHEDULER=tcp://host:8786 runs it on
an existing cluster.) The levels are those of docs/validation.md's ADIS16405 study: the sensor's
internal filter flattens the first levels (gyros from level 5, accelerometers from level 3).
"""
import os
import pathlib
import sys
import time

import latent
import latent.fleet


# Dask starts its worker processes by re-importing this file: everything runs under main().
def main() -> None:
    root = pathlib.Path(__file__).resolve().parents[2]
    data = pathlib.Path(os.environ.get("LATENT_SHARED_DATA", root.parent / "shared" / "data"))
    files = [data / "imu" / "adis16405" / f"adis16405_imu{i}_100Hz.csv.gz" for i in range(1, 7)]
    missing = [f for f in files if not f.exists()]
    if missing:
        sys.exit(f"fleet_adis16405: {missing[0]} not found (set LATENT_SHARED_DATA)")
    out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "/tmp/fleet_adis16405")
    out.mkdir(parents=True, exist_ok=True)

    client = os.environ.get("LATENT_FLEET_SCHEDULER")  # None: a LocalCluster of the CPU count
    tables = []
    for group, cols, unit, levels in (("gyro", "gyro_x,gyro_y,gyro_z", "deg/s", (5, 18)),
                                      ("accel", "accel_x,accel_y,accel_z", "g", (3, 18))):
        t0 = time.perf_counter()
        t = latent.fleet.calibrate(files, 100, "WN+RW+GM", client=client, progress=True,
                                   read_options={"columns": cols, "unit": unit}, levels=levels)
        print(f"{group}: {len(t)} rows in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
        tables.append(t)

    import pandas as pd

    table = pd.concat(tables, ignore_index=True)
    table["recording"] = [pathlib.Path(f).name.split("_")[1] for f in table["file"]]
    table.to_csv(out / "fleet.csv", index=False)
    show = ["recording", "column", "status", "WN.noise_density", "RW.rate_random_walk",
            "GM.bias_instability" if "GM.bias_instability" in table else "GM.sigma2_gm"]
    print(table[[c for c in show if c in table]].to_string(index=False))

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, (group, unit) in zip(axes, (("gyro", "deg/s/√Hz"), ("accel", "g/√Hz"))):
        sub = table[table["column"].str.startswith(group)]
        for col, rows in sub.groupby("column"):
            ax.errorbar(rows["recording"], rows["WN.noise_density"],
                        yerr=[rows["WN.noise_density"] - rows["WN.noise_density.lo"],
                              rows["WN.noise_density.hi"] - rows["WN.noise_density"]],
                        fmt="o-", capsize=3, label=col)
        ax.set_title(f"{group}: white-noise density, 95 % intervals")
        ax.set_ylabel(unit)
        ax.legend()
    fig.tight_layout()
    fig.savefig(out / "fleet_noise_density.png", dpi=120)
    print(f"wrote {out / 'fleet.csv'} and {out / 'fleet_noise_density.png'}", file=sys.stderr)


if __name__ == "__main__":
    main()
