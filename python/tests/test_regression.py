"""latent.regress: the same numbers as `latent regress --json`, inputs as files, GnssSeries or
arrays, steps, units, and bad input."""

import math
import os
import pathlib

import numpy as np
import pytest

import latent

SHARED = pathlib.Path(os.environ.get("LATENT_SHARED_DATA",
                                     pathlib.Path(__file__).resolve().parents[3] / "shared" / "data"))


def write_mom(path: pathlib.Path, days: int = 2000, seed: int = 3, gap: int = 7) -> None:
    """3 mm/yr, 2 mm annual, a 4 mm step at MJD 55500 (a header offset), WN + AR1 noise."""
    noise = latent.simulate("WN(1e-6)+AR1(0.97,3e-8)", days, rate=1.0, seed=seed)
    t0 = 55000.5
    tmid = t0 + (days - 1) / 2
    lines = ["# sampling period 1.000000", "# offset 55500.000000"]
    for k in range(days):
        if gap and k % gap == 1:
            continue
        t = t0 + k
        y = (0.02 + 3e-3 / 365.25 * (t - tmid) + 2e-3 * math.cos(2 * math.pi * t / 365.25)
             + (4e-3 if t > 55500 else 0.0) + noise[k])
        lines.append(f"{t:.1f} {y:.7f}")
    path.write_text("\n".join(lines) + "\n")


def by_name(rows, name):
    return next(r for r in rows if r["name"] == name)


@pytest.fixture(scope="module")
def mom(tmp_path_factory):
    p = tmp_path_factory.mktemp("gnss") / "STA1.mom"
    write_mom(p)
    return p


def test_identical_to_the_cli(mom, cli_json):
    for method in ("gmwmx", "gmwmx2", "ols", "mle"):
        j = cli_json("regress", mom, "--model", "WN+AR1", "--method", method, "--seasonal", "2")
        r = latent.regress(mom, "WN+AR1", method, seasonal=2)
        assert r.status == j["status"]
        assert r.n_observed == j["n_observed"]
        for c in j["coefficients"]:
            mine = r[c["name"]]
            assert mine["unit"] == c["unit"]
            for k in ("value", "se", "lo", "hi"):
                assert mine[k] == c[k], (method, c["name"], k)
            assert mine["se_white_noise"] == c["se_white_noise"]
        for e in j["noise"]:
            assert r[e["name"]]["value"] == e["value"]
            assert r[e["name"]]["se"] == e["se"]


def test_mle_with_flicker_noise_identical_to_the_cli(mom, cli_json):
    """FL is not stationary: the MLE is that of the contrasts, with the intercept by GLS after."""
    j = cli_json("regress", mom, "--model", "WN+FL", "--method", "mle")
    r = latent.regress(mom, "WN+FL", "mle")
    assert r.status == j["status"] and r.status in ("ok", "at_bound")
    assert r.log_likelihood == j["log_likelihood"]
    assert r.likelihood_evaluations == j["likelihood_evaluations"] > 0
    for c in j["coefficients"]:
        for k in ("value", "se", "lo", "hi"):
            assert r[c["name"]][k] == c[k], (c["name"], k)
    assert math.isfinite(r["intercept"]["se"]) and r["intercept"]["se"] > 0
    assert latent.regress(mom, "WN+FL").log_likelihood is None  # gmwmx: no likelihood


def test_arrays_series_and_file_agree(mom):
    s = latent.read_gnss(mom)
    a = latent.regress(mom, "WN+AR1")
    b = latent.regress(s, "WN+AR1")
    c = latent.regress(s.value, "WN+AR1", mjd=s.mjd, steps=list(s.offsets_mjd))
    for r in (b, c):
        assert r.trend["value"] == a.trend["value"]
        assert r.trend["se"] == a.trend["se"]
    assert a.trend["unit"] == "m/yr"
    # 3 mm/yr within 4 standard errors, and the white-noise error is smaller than the honest one.
    assert abs(a.trend["value"] - 3e-3) < 4 * a.trend["se"]
    assert a.trend["se_white_noise"] < a.trend["se"]
    assert a.observed.dtype == bool and a.observed.sum() == a.n_observed
    assert np.isnan(a.residuals[~a.observed]).all()
    assert a.residual_wv["variance"].shape == a.residual_wv["fitted"].shape


def test_units_steps_and_table(mom):
    r = latent.regress(mom, "WN+AR1", per="day", steps=["2011-06-01"], header_offsets=False)
    assert r.trend["unit"] == "m/day"
    names = [c["name"] for c in r.coefficients]
    assert "step_55713" in names and "step_55500" not in names
    df = r.to_dataframe()
    assert list(df.columns) == ["name", "value", "se", "lo", "hi", "unit"]
    assert "AR1.phi" in set(df["name"])
    assert "trend" in repr(r)


def test_bad_input(mom):
    with pytest.raises(ValueError, match="outside the span"):
        latent.regress(mom, "WN", steps=[60000])
    with pytest.raises(ValueError, match="expected gmwmx, gmwmx2, mle or ols"):
        latent.regress(mom, "WN", "mle2")
    with pytest.raises(ValueError, match="drift"):
        latent.regress(mom, "WN+DR")
    with pytest.raises(ValueError, match="mjd="):
        latent.regress(np.zeros(10), "WN")
    with pytest.raises(ValueError, match="one component"):
        latent.regress(mom, "WN", component="up")
    with pytest.raises(ValueError, match="steps_file"):
        latent.regress(mom, "WN", postseismic="exp:365.25")
    t = np.arange(100, dtype=float) + 55000.5
    t[10] = t[9]
    with pytest.raises(ValueError, match="increase"):
        latent.regress(np.zeros(100), "WN", mjd=t)


@pytest.mark.skipif(not (SHARED / "gnss").is_dir(), reason="../shared/data not present")
def test_dobs_matches_the_published_gmwmx_trend():
    r = latent.regress(SHARED / "gnss" / "dobs_gmwmx_example.mom", "WN+PL", per="day")
    assert r.trend["value"] == pytest.approx(8.351512e-06, abs=1e-12)
    assert abs(r.trend["value"] - 8.451006e-06) < r.trend["se"]  # Hector's MLE trend
    m = latent.regress(SHARED / "gnss" / "dobs_gmwmx_example.mom", "WN+PL", "mle", per="day")
    assert m.trend["value"] == pytest.approx(8.451006e-06, rel=3e-6)  # Hector's MLE trend
