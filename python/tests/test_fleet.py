"""latent.read_series and latent.fleet.calibrate: files read as the CLI reads them, and a fleet of
12 files (one corrupt) on a real dask.distributed LocalCluster of 2 worker processes, identical to
the serial path."""

import gzip
import math

import numpy as np
import pytest

import latent
import latent.fleet

from conftest import run_cli

MODEL = "WN+RW"
TRUTH = "WN(sigma2=1e-4)+RW(gamma2=1e-9)"


@pytest.fixture(scope="module")
def fleet_files(tmp_path_factory):
    """11 two-column .npy recordings (2^14 samples at 100 Hz) and one corrupt file, in that order
    with the corrupt one at index 5."""
    d = tmp_path_factory.mktemp("fleet")
    paths = []
    for i in range(12):
        p = d / f"imu{i:02d}.npy"
        if i == 5:
            p.write_bytes(b"\x93NUMPY\x01\x00garbage that is not an npy header")
        else:
            x = latent.simulate(TRUTH, n=1 << 14, rate=100, seed=100 + i)
            y = latent.simulate(TRUTH, n=1 << 14, rate=100, seed=200 + i)
            np.save(p, np.column_stack([x, y]))
        paths.append(p)
    return paths


def test_read_series_npy_and_csv_match_their_contents(tmp_path):
    x = np.column_stack([np.arange(10.0), np.linspace(-1, 1, 10)])
    np.save(tmp_path / "a.npy", x)
    r = latent.read_series(tmp_path / "a.npy", rate=10)
    assert r.format == "npy" and r.rows == 10 and r.rate == 10.0
    assert r.names == ["0", "1"]
    np.testing.assert_array_equal(r["0"], x[:, 0])
    np.testing.assert_array_equal(r["1"], x[:, 1])
    # CSV (gzip) with a time column and units in the header: the rate comes from the time column.
    t = np.arange(200) / 50.0
    text = "time[s],gyro_x[rad/s],accel_x[m/s^2]\n" + "".join(
        f"{ti!r},{np.sin(ti)!r},{np.cos(ti)!r}\n" for ti in t)
    with gzip.open(tmp_path / "b.csv.gz", "wt") as f:
        f.write(text)
    r = latent.read_series(tmp_path / "b.csv.gz", time_column="time")
    assert r.format == "csv" and r.rate_from_time_column
    assert r.rate == pytest.approx(50.0, rel=1e-12)
    assert r.names == ["gyro_x", "accel_x"] and r.units == ["rad/s", "m/s^2"]
    np.testing.assert_array_equal(r["gyro_x"], np.sin(t))
    df = r.to_dataframe()
    assert list(df.columns) == ["gyro_x", "accel_x"]
    r = latent.read_series(tmp_path / "b.csv.gz", time_column="time", columns=["accel_x"])
    assert r.names == ["accel_x"]


def test_read_series_errors_are_the_clis(fleet_files, cli_error, tmp_path):
    corrupt = fleet_files[5]
    with pytest.raises(ValueError) as e:
        latent.read_series(corrupt, rate=100)
    assert str(e.value) == cli_error("info", corrupt, "--rate", 100)
    with pytest.raises(ValueError) as e:
        latent.read_series(tmp_path / "missing.csv", rate=100)
    assert "missing.csv" in str(e.value)
    with pytest.raises(ValueError, match="format = 'xls'"):
        latent.read_series(fleet_files[0], format="xls", rate=100)
    with pytest.raises(ValueError, match="rate"):
        latent.read_series(fleet_files[0], rate=-1)


def test_fit_of_a_fleet_row_is_the_clis(fleet_files, cli, cli_json):
    rows = latent.fleet.calibrate(fleet_files[:1], 100, MODEL, client="serial",
                                  as_dataframe=False)
    assert [r["column"] for r in rows] == ["0", "1"]
    j = cli_json("fit", fleet_files[0], "--rate", 100, "--model", MODEL, "--columns", "1")
    fit = j["fits"][0] if "fits" in j else j["columns"][0]
    params = {p["name"]: p for p in fit["parameters"]}
    assert rows[1]["WN.sigma2"] == params["WN.sigma2"]["value"]
    assert rows[1]["RW.gamma2"] == params["RW.gamma2"]["value"]


def test_serial_fleet_reports_the_corrupt_file_and_completes_the_rest(fleet_files):
    rows = latent.fleet.calibrate(fleet_files, 100, MODEL, client="serial", as_dataframe=False)
    assert len(rows) == 11 * 2 + 1
    bad = [r for r in rows if r["status"] == "error"]
    assert len(bad) == 1 and bad[0]["file"] == str(fleet_files[5]) and bad[0]["column"] is None
    with pytest.raises(ValueError) as e:
        latent.read_series(fleet_files[5], rate=100)
    assert bad[0]["error"] == f"ValueError: {e.value}"
    good = [r for r in rows if r["status"] != "error"]
    assert all(r["error"] is None and r["n"] == 1 << 14 for r in good)
    # The rows keep the order of the paths, then of the columns.
    assert [r["file"] for r in rows] == [str(p) for p in fleet_files for _ in
                                         ((0,) if p == fleet_files[5] else (0, 1))]
    # The fits are real: the WN within 5 % of the truth (2^14 samples: SE ≈ 1.1 %).
    assert all(abs(r["WN.sigma2"] / 1e-4 - 1) < 0.05 for r in good)


def _same_table(a, b):
    cols = [c for c in a.columns if c != "seconds"]
    assert list(b.columns) == list(a.columns)
    for c in cols:
        for u, v in zip(a[c].tolist(), b[c].tolist()):
            assert (u == v) or (u != u and v != v) or (u is None and v is None), (c, u, v)


def test_local_cluster_of_two_processes_gives_the_serial_table(fleet_files):
    distributed = pytest.importorskip("dask.distributed")
    serial = latent.fleet.calibrate(fleet_files, 100, MODEL, client="serial")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        table = latent.fleet.calibrate(fleet_files, 100, MODEL, client=client)
        # Both workers took part (12 tasks, one per file).
        who = client.run(lambda: __import__("os").getpid())
        assert len(set(who.values())) == 2
    _same_table(serial, table)
    assert (table["status"] == "error").sum() == 1


def test_default_cluster_and_select(fleet_files):
    pytest.importorskip("dask.distributed")
    paths = [fleet_files[0], fleet_files[5]]
    serial = latent.fleet.calibrate(paths, 100, "WN+RW+GM", select=True, client="serial")
    table = latent.fleet.calibrate(paths, 100, "WN+RW+GM", select=True, n_workers=2)
    _same_table(serial, table)
    assert list(table["method"]) == ["select"] * 3
    assert table["status"].tolist()[2] == "error"


@pytest.fixture(scope="module")
def stations(tmp_path_factory):
    """Six .mom stations (WN + AR1 noise, gaps, a header offset) and one corrupt file."""
    from test_regression import write_mom

    d = tmp_path_factory.mktemp("network")
    paths = []
    for i in range(6):
        p = d / f"ST{i:02d}.mom"
        write_mom(p, days=1500, seed=40 + i, gap=5 + i)
        paths.append(p)
    bad = d / "BAD.mom"
    bad.write_text("# sampling period 1.0\n55000.5 0.001\n55001.5 abc\n")
    paths.insert(3, bad)
    return paths


def test_fleet_regress_is_the_clis_network_csv(stations, cli, tmp_path):
    """The network on a 2-process LocalCluster: the serial table, and every estimate the CLI's
    `latent regress FILES... -o velocities.csv` gives for the same files (bit for bit)."""
    import csv

    distributed = pytest.importorskip("dask.distributed")
    serial = latent.fleet.regress(stations, "WN+AR1", client="serial", seasonal=2)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        table = latent.fleet.regress(stations, "WN+AR1", client=client, seasonal=2)
    _same_table(serial, table)
    assert table["file"].tolist() == [str(p) for p in stations]
    bad = table[table["status"] == "error"]
    assert bad["file"].tolist() == [str(stations[3])]
    assert "abc" in bad["error"].iloc[0]
    good = [p for p in stations if p.name != "BAD.mom"]
    out = tmp_path / "velocities.csv"
    run_cli(cli, "regress", *good, "--model", "WN+AR1", "--seasonal", "2", "-o", out, "-q")
    rows = list(csv.DictReader(out.open()))
    assert len({r["file"] for r in rows}) == len(good)
    for r in rows:
        mine = table[table["file"] == r["file"]].iloc[0]
        assert mine["status"] in ("ok", "at_bound") and mine["station"] == r["station"]
        for k, col in (("value", r["name"]), ("se", r["name"] + ".se"), ("lo", r["name"] + ".lo"),
                       ("hi", r["name"] + ".hi")):
            want = float(r[k]) if r[k] not in ("", "nan") else math.nan
            got = float(mine[col])
            assert got == want or (got != got and want != want), (r["file"], col, got, want)
        assert mine[r["name"] + ".unit"] == r["unit"]
    # Trends are real: 3 mm/yr within 4 standard errors at every station.
    ok = table[table["status"] != "error"]
    assert (abs(ok["trend"] - 3e-3) < 4 * ok["trend.se"]).all()


def test_fleet_imu_is_latent_imu_per_file(tmp_path):
    """Four IMU recordings (one corrupt) on a 2-process LocalCluster: the serial table, and each
    row the datasheet latent.imu gives for its file."""
    distributed = pytest.importorskip("dask.distributed")
    paths = []
    for i in range(3):
        p = tmp_path / f"imu{i}.csv"
        g = latent.simulate("WN(1e-6)+RW(1e-12)", 2 ** 14, rate=100, seed=60 + i)
        a = latent.simulate("WN(1e-8)+RW(1e-14)", 2 ** 14, rate=100, seed=70 + i)
        p.write_text("gyro_x[deg/s],acc_x[g]\n" +
                     "".join(f"{u!r},{v!r}\n" for u, v in zip(g.tolist(), a.tolist())))
        paths.append(p)
    bad = tmp_path / "bad.csv"
    bad.write_text("gyro_x[deg/s],acc_x[g]\n1,2\n3,x\n")
    paths.insert(1, bad)
    serial = latent.fleet.imu(paths, 100, "WN+RW+GM", client="serial")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        table = latent.fleet.imu(paths, 100, "WN+RW+GM", client=client)
    _same_table(serial, table)
    assert table["file"].tolist() == [str(paths[0])] * 2 + [str(bad)] + [
        str(p) for p in paths[2:] for _ in range(2)]
    assert table[table["file"] == str(bad)]["status"].tolist() == ["error"]
    for p in paths[:1] + paths[2:]:
        c = latent.imu(p, 100, "WN+RW+GM")
        rows = table[table["file"] == str(p)]
        for q in c.datasheet:
            mine = rows[rows["column"] == q["column"]].iloc[0]
            for col, want in ((q["quantity"], q["gmwm"]),
                              (q["quantity"] + ".allan", q["allan_ieee952"])):
                got = mine[col]
                assert got == want or (want is None and math.isnan(got)), (col, got, want)
