"""latent.imu: the numbers of `latent imu FILE --json` (summary.json) for the same file and
settings, arrays and DataFrames, per-column models, and bad input."""

import math

import numpy as np
import pytest

import latent

MODEL = "WN+RW+GM"


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    """Two gyro axes [deg/s] and one accelerometer axis [g] at 100 Hz, 2^15 rows, units in the
    header, plus the same samples as arrays."""
    n = 2 ** 15
    cols = {
        "gyro_x": latent.simulate("WN(1e-6)+RW(1e-12)+GM(beta=0.2,sigma2_gm=1e-9)", n, rate=100,
                                  seed=11),
        "gyro_y": latent.simulate("WN(2e-6)+RW(1e-12)", n, rate=100, seed=12),
        "acc_x": latent.simulate("WN(1e-8)+RW(1e-14)", n, rate=100, seed=13),
    }
    units = {"gyro_x": "deg/s", "gyro_y": "deg/s", "acc_x": "g"}
    p = tmp_path_factory.mktemp("imu") / "static.csv"
    with p.open("w") as f:
        f.write(",".join(f"{k}[{units[k]}]" for k in cols) + "\n")
        for row in zip(*cols.values()):
            f.write(",".join(repr(float(v)) for v in row) + "\n")
    return p, cols, units


def _same(a, b):
    return a == b or (a is None and b is None) or (
        isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b))


def test_identical_to_the_cli(recording, cli_json):
    path, _, _ = recording
    j = cli_json("imu", path, "--rate", "100", "--model", MODEL, "-q")
    r = latent.imu(path, rate=100, model=MODEL)
    assert len(r.datasheet) == len(j["datasheet"]) > 0
    for mine, cli in zip(r.datasheet, j["datasheet"]):
        for k in ("column", "quantity", "symbol", "unit"):
            assert mine[k] == cli[k]
        g = cli["gmwm"] or {}
        assert _same(mine["gmwm"], g.get("value")), (mine, cli)
        assert _same(mine["gmwm_lo"], g.get("ci_low")) and _same(mine["gmwm_hi"], g.get("ci_high"))
        assert _same(mine["allan_ieee952"], cli["allan"])
    assert [a["column"] for a in r.axes] == [a["column"] for a in j["axes"]]
    for mine, cli in zip(r.axes, j["axes"]):
        assert mine["sensor"] == cli["sensor"] and mine["axis"] == cli["axis"]
        assert mine["allan"]["adev"].tolist() == cli["allan"]["adev"]
        assert mine["allan"]["tau"].tolist() == cli["allan"]["tau_s"]
        assert [x["value"] for x in mine["readoffs"]] == [x["value"] for x in cli["readoffs"]]
        assert [x["value"] for x in mine["slopes"]] == [x["value"] for x in cli["slopes"]]
        sel = mine["selection"]
        assert sel.best["text"] == cli["selection"]["selected"]
        assert sel.fit.model.values.tolist() == cli["selection"]["fit"]["theta"]
        assert [p["value"] for p in sel.fit.params] == [
            p["value"] for p in cli["selection"]["fit"]["parameters"]]
        assert _same(mine["model_bias_instability"]["value"],
                     cli["model_bias_instability"]["value"])
    for k in ("gyroscope_noise_density", "gyroscope_random_walk", "accelerometer_noise_density",
              "accelerometer_random_walk"):
        assert r.kalibr[k] == j["kalibr"][k]
    assert r.warnings == j["warnings"]


def test_arrays_and_dataframe_give_the_files_numbers(recording):
    path, cols, units = recording
    f = latent.imu(path, rate=100, model=MODEL)
    # The CSV holds repr() of each double: the arrays are the same samples.
    a = latent.imu(cols, rate=100, model=MODEL, units=units)
    assert [r["gmwm"] for r in a.datasheet] == [r["gmwm"] for r in f.datasheet]
    pd = pytest.importorskip("pandas")
    d = latent.imu(pd.DataFrame(cols), rate=100, model=MODEL, gyro_unit="deg/s", accel_unit="g")
    assert [r["gmwm"] for r in d.datasheet] == [r["gmwm"] for r in f.datasheet]
    assert list(f.to_dataframe()["quantity"]) == [r["quantity"] for r in f.datasheet]
    # The calibration is real: gyro_y's white noise is the simulated one (2e-6 (deg/s)² per
    # sample, i.e. 2e-6·(π/180)² rad²/s²) within 5 % (2^15 samples: SE of σ² ≈ 1 %).
    wn = f["gyro_y"]["selection"].fit.model.values[0]
    assert abs(wn / (2e-6 * (math.pi / 180) ** 2) - 1) < 0.05
    assert "WN" in str(f.models["gyro_y"])
    assert "angle_random_walk" in repr(f) and "<table>" in f._repr_html_()


def test_per_column_models_and_columns(recording):
    path, cols, units = recording
    r = latent.imu(path, rate=100, model={"gyro_y": "WN+RW"}, gyro_columns=["gyro_y"],
                   accel_columns="acc_x", criterion="smallest_adequate")
    assert [a["column"] for a in r.axes] == ["gyro_y", "acc_x"]
    assert len(r["gyro_y"]["selection"].candidates) == 3  # WN, RW, WN+RW
    assert len(r["acc_x"]["selection"].candidates) > 1  # the default maximal model


def test_bad_input_names_the_keyword(recording):
    path, cols, _ = recording
    with pytest.raises(ValueError, match="gyro_unit"):
        latent.imu({"gyro_x": cols["gyro_x"]}, rate=100, model=MODEL)
    with pytest.raises(ValueError, match="gyro_columns: no column 'gx'"):
        latent.imu(path, rate=100, model=MODEL, gyro_columns="gx,gz")
    with pytest.raises(ValueError, match="at most three"):
        latent.imu(path, rate=100, model=MODEL, gyro_columns=["gyro_x"] * 4)
    with pytest.raises(ValueError, match="model: no column 'nope'"):
        latent.imu(path, rate=100, model={"nope": "WN"})
    with pytest.raises(ValueError, match="rate"):
        latent.imu(cols, model=MODEL)
    with pytest.raises(ValueError, match="furlong"):
        latent.imu(path, rate=100, model=MODEL, gyro_unit="furlong/s")
    with pytest.raises(TypeError):
        latent.imu(np.zeros(10), rate=100)
