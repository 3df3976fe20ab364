"""Fleets on Dask: one GMWM fit (or model selection) per file and column of IMU recordings, or one
trajectory + noise regression per GNSS station file.

    import latent.fleet
    table = latent.fleet.calibrate(paths, rate=100, model="WN+RW+GM")   # a LocalCluster
    table = latent.fleet.calibrate(paths, 100, "WN+RW+GM", client="tcp://scheduler:8786")
    table = latent.fleet.calibrate(paths, 100, "WN+RW+GM", client="serial")   # no Dask
    velocities = latent.fleet.regress(stations, "WN+PL", component="up")     # a GNSS network
    sheet = latent.fleet.imu(paths, rate=100)          # latent imu per file: datasheet per axis

Each file is one task: the worker reads it (arrays travel as file paths, never as pickles), fits
every selected column and returns one row per column. A file that cannot be read gives one row
with its error, a column whose fit fails gives its row with the error; the fleet never stops for
them. The rows come back in the order of `paths` (then of the file's columns), so the table does
not depend on the cluster, and the serial path gives the same numbers (the same function runs).

Dask (Debian's python3-dask and python3-distributed) is needed only for a cluster; pandas only for
the DataFrame (otherwise a list of dicts). A script that lets calibrate start its LocalCluster
must call it under `if __name__ == "__main__":` (Dask's worker processes import the main module
again; without the guard they never start).
"""
from __future__ import annotations

import math
import sys
import time
from typing import Any, Dict, Iterable, List, Optional

import latent

__all__ = ["WORKER_ENV", "calibrate", "calibrate_file", "imu", "imu_file", "regress",
           "regress_file"]

#: The environment of the LocalCluster's worker processes: one OpenMP thread each (a worker is one
#: core; the library's parallel loops would otherwise oversubscribe the machine).
WORKER_ENV = {"OMP_NUM_THREADS": "1"}

# Columns every row has, before the parameters' (value, lo, hi) and the engineering quantities.
ROW_FIELDS = ("file", "column", "unit", "rate", "n", "method", "model", "status", "message",
              "error", "seconds")


def _error_text(e: BaseException) -> str:
    return f"{type(e).__name__}: {e}"


def calibrate_file(path: str, rate: Optional[float], model: str, select: bool = False,
                   read_options: Optional[Dict[str, Any]] = None,
                   fit_options: Optional[Dict[str, Any]] = None) -> List[Dict[str, Any]]:
    """The rows of one file: one per column (what every task of calibrate runs)."""
    t0 = time.perf_counter()
    base = {k: None for k in ROW_FIELDS}
    base.update(file=str(path), method="select" if select else "fit")
    try:
        rec = latent.read_series(path, rate=rate, **(read_options or {}))
    except Exception as e:  # noqa: BLE001 - reported in the row, never raised
        row = dict(base, status="error", error=_error_text(e),
                   seconds=time.perf_counter() - t0)
        return [row]
    rows = []
    for name, unit in zip(rec.names, rec.units):
        t1 = time.perf_counter()
        x = rec.data[name]
        col_rate = rec.rate if not isinstance(rec.rate, list) else None
        row = dict(base, column=name, unit=unit, rate=col_rate, n=int(x.size))
        try:
            opts = dict(fit_options or {})
            opts.setdefault("unit", unit)
            if select:
                sel = latent.select(x, model, col_rate, **opts)
                fit = sel.fit
            else:
                fit = latent.fit(x, model, col_rate, **opts)
            row.update(model=str(fit.model), status=fit.status, message=fit.message)
            for p in fit.params:
                row[p["name"]] = p["value"]
                row[p["name"] + ".lo"] = p["lo"]
                row[p["name"] + ".hi"] = p["hi"]
            for q in fit.engineering:
                key = f"{q['component']}.{q['name']}"
                row[key] = q["value"]
                row[key + ".lo"] = q["lo"]
                row[key + ".hi"] = q["hi"]
        except Exception as e:  # noqa: BLE001
            result = getattr(e, "result", None)
            row.update(status=getattr(result, "status", "error"), error=_error_text(e))
        row["seconds"] = time.perf_counter() - t1
        rows.append(row)
    return rows


def _table(rows: List[Dict[str, Any]], as_dataframe: Optional[bool],
           fields: Iterable[str] = ROW_FIELDS) -> Any:
    if as_dataframe is False:
        return rows
    try:
        import pandas as pd
    except ImportError:
        if as_dataframe:
            raise
        return rows
    keys: List[str] = list(fields)
    for r in rows:
        for k in r:
            if k not in keys:
                keys.append(k)
    return pd.DataFrame([{k: r.get(k, math.nan) for k in keys} for r in rows], columns=keys)


def calibrate(paths: Iterable[Any], rate: Optional[float] = None, model: str = "WN+RW+GM", *,
              select: bool = False, client: Any = None, n_workers: Optional[int] = None,
              read_options: Optional[Dict[str, Any]] = None, progress: bool = False,
              as_dataframe: Optional[bool] = None, **fit_options: Any) -> Any:
    """Fits (or, with select=True, selects from the maximal model) every column of every file.

    paths: recording files (CSV/TSV (.gz), .npy, raw, ROS bags: what latent.read_series reads).
    rate: sampling rate [Hz] (None: from each file's time column, read_options["time_column"]).
    model: the model text of latent.fit (with select=True, the maximal model of latent.select).
    client: None: a dask.distributed LocalCluster of n_workers processes (default: the CPU count),
        closed afterwards; a dask.distributed.Client; a scheduler address ("tcp://host:8786");
        "serial": the same per-file function in this process, without Dask.
    read_options: keywords of latent.read_series (columns, time_column, format, unit, ...).
    fit_options: keywords of latent.fit (or latent.select): weights, ci, levels, seed, ...
    Returns one row per file and column (a pandas DataFrame, or a list of dicts without pandas or
    with as_dataframe=False): file, column, unit, rate [Hz], n, method, model (fitted), status,
    message, error (None, or the exception's type and message), seconds (of that column's fit), then
    each parameter with its interval (name, name.lo, name.hi) and the engineering quantities
    ("component.name", datasheet units). Failures are rows, never exceptions.
    """
    paths = [str(p) for p in paths]
    args = (rate, model, bool(select), read_options, fit_options)
    method = "select" if select else "fit"

    def lost(path: str, e: BaseException) -> List[Dict[str, Any]]:
        return [dict({k: None for k in ROW_FIELDS}, file=path, method=method, status="error",
                     error=_error_text(e))]

    rows = _run(paths, calibrate_file, args, lost, client, n_workers, progress)
    return _table(rows, as_dataframe)


def _run(paths: List[str], task: Any, args: tuple, lost: Any, client: Any,
         n_workers: Optional[int], progress: bool) -> List[Dict[str, Any]]:
    """task(path, *args) for every path, serially or as one Dask task each; the rows in the order
    of paths. lost(path, exception) gives the rows of a task the cluster lost."""
    results: List[Optional[List[Dict[str, Any]]]] = [None] * len(paths)

    def report(done: int) -> None:
        if progress:
            print(f"latent.fleet: {done}/{len(paths)} files", file=sys.stderr, flush=True)

    if client == "serial":
        for i, p in enumerate(paths):
            results[i] = task(p, *args)
            report(i + 1)
        return [r for rs in results for r in rs]

    from dask.distributed import Client, LocalCluster, as_completed

    own_cluster = own_client = None
    if client is None:
        import os
        own_cluster = LocalCluster(n_workers=n_workers or os.cpu_count() or 1,
                                   threads_per_worker=1, processes=True, dashboard_address=None,
                                   env=WORKER_ENV)
        client = own_client = Client(own_cluster)
    elif isinstance(client, str):
        client = own_client = Client(client)
    try:
        futures = [client.submit(task, p, *args, key=f"latent-fleet-{i}-{p}", pure=False)
                   for i, p in enumerate(paths)]
        index = {f.key: i for i, f in enumerate(futures)}
        done = 0
        for fut in as_completed(futures):
            i = index[fut.key]
            try:
                results[i] = fut.result()
            except Exception as e:  # noqa: BLE001 - a worker lost, a task killed, ...
                results[i] = lost(paths[i], e)
            done += 1
            report(done)
    finally:
        if own_client is not None:
            own_client.close()
        if own_cluster is not None:
            own_cluster.close()
    return [r for rs in results for r in rs]


# Columns every regression row has, before the estimates'.
REGRESS_FIELDS = ("file", "station", "component", "method", "model", "noise_model", "status",
                  "message", "error", "n_observed", "missing_fraction", "seconds")


def regress_file(path: str, model: str, method: str,
                 options: Optional[Dict[str, Any]] = None) -> List[Dict[str, Any]]:
    """The row of one station file (what every task of regress runs)."""
    t0 = time.perf_counter()
    row: Dict[str, Any] = {k: None for k in REGRESS_FIELDS}
    row.update(file=str(path), method=method, model=str(model))
    try:
        r = latent.regress(path, model, method, **(options or {}))
        row.update(station=r.station, component=r.component, noise_model=r.noise_model,
                   status=r.status, message=r.message, n_observed=r.n_observed,
                   missing_fraction=r.missing_fraction)
        for table in (r.coefficients, r.derived, r.noise):
            for e in table:
                row[e["name"]] = e["value"]
                for k in ("se", "lo", "hi", "unit"):
                    row[f"{e['name']}.{k}"] = e[k]
    except Exception as e:  # noqa: BLE001 - reported in the row, never raised
        result = getattr(e, "result", None)
        row.update(status=getattr(result, "status", "error"), error=_error_text(e))
    row["seconds"] = time.perf_counter() - t0
    return [row]


def regress(paths: Iterable[Any], model: str = "WN+PL", method: str = "gmwmx", *,
            client: Any = None, n_workers: Optional[int] = None, progress: bool = False,
            as_dataframe: Optional[bool] = None, **options: Any) -> Any:
    """latent.regress on every station file (a GNSS network), one Dask task per file.

    paths: .mom, .tenv3, .pos or CSV files (one station component each; component="up" etc. for
        .tenv3/.pos). model, method: as latent.regress ("WN+PL", "gmwmx"); options: its keywords
        (component, seasonal, steps, steps_file, postseismic, per, levels, confidence, ...).
    client, n_workers, progress, as_dataframe: as calibrate.
    Returns one row per file: file, station, component, method, model, noise_model (fitted),
    status, message, error (None, or the exception's type and message: a file that cannot be read
    or fitted is a row, never an exception), n_observed, missing_fraction, seconds, then every
    coefficient, derived quantity and noise parameter as name (value), name.se, name.lo, name.hi
    and name.unit: the numbers of `latent regress FILES... -o velocities.csv`.
    """
    paths = [str(p) for p in paths]
    args = (model, method, options)

    def lost(path: str, e: BaseException) -> List[Dict[str, Any]]:
        return [dict({k: None for k in REGRESS_FIELDS}, file=path, method=method,
                     model=str(model), status="error", error=_error_text(e))]

    rows = _run(paths, regress_file, args, lost, client, n_workers, progress)
    return _table(rows, as_dataframe, REGRESS_FIELDS)


# Columns every IMU row has, before the datasheet quantities'.
IMU_FIELDS = ("file", "column", "sensor", "axis", "unit", "rate", "n", "model", "status", "message",
              "error", "seconds")


def imu_file(path: str, rate: Optional[float], model: Any,
             options: Optional[Dict[str, Any]] = None) -> List[Dict[str, Any]]:
    """The rows of one recording: one per IMU axis (what every task of imu runs)."""
    t0 = time.perf_counter()
    base: Dict[str, Any] = {k: None for k in IMU_FIELDS}
    base["file"] = str(path)
    try:
        c = latent.imu(path, rate, model, **(options or {}))
    except Exception as e:  # noqa: BLE001 - reported in the row, never raised
        result = getattr(e, "result", None)
        if result is None:
            return [dict(base, status="error", error=_error_text(e),
                         seconds=time.perf_counter() - t0)]
        c = result  # a selected fit failed: its axes are still reported, with their statuses
    rows = []
    for a in c.axes:
        fit = a["selection"].fit
        row = dict(base, column=a["column"], sensor=a["sensor"], axis=a["axis"], unit=a["unit"],
                   rate=a["rate"], n=a["n"], model=str(fit.model), status=fit.status,
                   message=fit.message, seconds=a["seconds"])
        for q in c.datasheet:
            if q["column"] != a["column"]:
                continue
            k = q["quantity"]
            row[k] = math.nan if q["gmwm"] is None else q["gmwm"]
            row[k + ".lo"] = math.nan if q["gmwm_lo"] is None else q["gmwm_lo"]
            row[k + ".hi"] = math.nan if q["gmwm_hi"] is None else q["gmwm_hi"]
            row[k + ".allan"] = math.nan if q["allan_ieee952"] is None else q["allan_ieee952"]
            row[k + ".unit"] = q["unit"]
        rows.append(row)
    return rows


def imu(paths: Iterable[Any], rate: Optional[float] = None, model: Any = None, *,
        client: Any = None, n_workers: Optional[int] = None, progress: bool = False,
        as_dataframe: Optional[bool] = None, **options: Any) -> Any:
    """latent.imu on every recording (a production line of IMUs), one Dask task per file.

    rate, model: as latent.imu (model None: its default maximal model); options: its keywords
        (criterion, gyro_columns, gyro_unit, ..., and latent.read_series' for the files).
    client, n_workers, progress, as_dataframe: as calibrate.
    Returns one row per file and IMU axis: file, column, sensor, axis, unit (SI), rate, n, model
    (the selected fit), status, message, error (a file that cannot be read or calibrated is one
    row with its error, never an exception), seconds, then each datasheet quantity of the axis
    (angle_random_walk, bias_instability, ...): its GMWM value, .lo, .hi, .allan (the IEEE 952
    read-off) and .unit (datasheet units).
    """
    paths = [str(p) for p in paths]
    args = (rate, latent.DEFAULT_IMU_MODEL if model is None else model, options)

    def lost(path: str, e: BaseException) -> List[Dict[str, Any]]:
        return [dict({k: None for k in IMU_FIELDS}, file=path, status="error",
                     error=_error_text(e))]

    rows = _run(paths, imu_file, args, lost, client, n_workers, progress)
    return _table(rows, as_dataframe, IMU_FIELDS)
