"""latent.fit and latent.select: the CLI's numbers on the same data, results, errors."""

import json
import math

import numpy as np
import pandas as pd  # a test dependency (python3-pandas); optional for the package
import pytest

import latent
from conftest import same


def check_fit_matches_cli(r: "latent.FitResult", c: dict) -> None:
    """Every number of a FitResult against one column of `latent fit --json`."""
    assert r.status == c["status"] and r.message == c["message"]
    assert str(r.model) == c["model"]
    assert r.objective == c["objective"]
    assert r.j_test == c["j_test"]
    assert same(r.theta, c["theta"])
    assert same(r.covariance.ravel(), [v for row in c["covariance"] for v in row])
    assert len(r.params) == len(c["parameters"])
    for p, q in zip(r.params, c["parameters"]):
        assert (p["name"], p["unit"], p["value"], p["at_bound"], p["identified"]) == (
            q["name"], q["unit"], q["value"], q["at_bound"], q["identified"])
        if "se" in q:  # the CLI writes intervals when they were computed (NaN as null)
            assert same([p["se"], p["lo"], p["hi"]], [q["se"], q["ci_low"], q["ci_high"]])
            assert p["interval"] == q["interval"]
        else:
            assert math.isnan(p["se"]) and math.isnan(p["lo"]) and p["interval"] == "none"
    assert len(r.engineering) == len(c["engineering"])
    for e, q in zip(r.engineering, c["engineering"]):
        assert (e["component"], e["name"], e["symbol"], e["unit"], e["value"]) == (
            q["component"], q["name"], q["symbol"], q["unit"], q["value"])
        if "se" in q:
            assert same([e["se"], e["lo"], e["hi"]], [q["se"], q["ci_low"], q["ci_high"]])
    assert (r.first_level, r.last_level) == (c["levels"]["first"], c["levels"]["last"])
    assert r.weights == c["omega_kind"]
    assert same(r.omega.ravel(), [v for row in c["omega"] for v in row])
    assert same(r.wv.variance, c["wv"]["variance"]) and same(r.wv.lo, c["wv"]["ci_low"])
    assert same(r.wv.fitted, c["wv"]["fitted"]) and r.wv.components == c["wv"]["components"]
    assert r.n == c["n"] and r.rate == c["rate_hz"]


@pytest.mark.parametrize("model,options,cli_flags", [
    ("WN+RW+GM", {}, []),
    ("WN+RW+2*GM", {"weights": "optimal"}, ["--weights", "optimal"]),
    ("QN+WN+RW+DR", {"ci": "none", "levels": (2, 12)}, ["--ci", "none", "--levels", "2-12"]),
    ("WN+RW+GM", {"robust": True, "efficiency": 0.8, "confidence": 0.9},
     ["--robust", "--eff", "0.8", "--confidence", "0.9"]),
    ("WN+GM", {"weights": "diagonal-ci-width", "ci": "bootstrap", "bootstrap_replicates": 20,
               "seed": 4}, ["--weights", "diagonal-ci-width", "--ci", "bootstrap",
                            "--bootstrap-replicates", "20", "--seed", "4"]),
    ("WN+RW+AR1", {"imu_constraints": True}, ["--imu-constraints"]),
])
def test_fit_matches_cli(model, options, cli_flags, cli_json, npy, imu_like):
    path = npy(imu_like)
    j = cli_json("fit", path, "--rate", "100", "--model", model, *cli_flags)
    r = latent.fit(imu_like, model, rate=100, **options)
    check_fit_matches_cli(r, j["columns"][0])


def test_fit_with_a_unit_prints_the_cli_units(cli_json, npy, imu_like, tmp_path):
    csv = tmp_path / "gyro.csv"
    np.savetxt(csv, imu_like, header="gyro_x", comments="", fmt="%.17g")
    j = cli_json("fit", csv, "--rate", "100", "--model", "WN+RW", "--unit", "rad/s")
    r = latent.fit(imu_like, "WN+RW", 100, unit="rad/s")
    check_fit_matches_cli(r, j["columns"][0])
    assert r.params[0]["unit"] == "(rad/s)²"


def test_fitted_model_feeds_simulate_and_results_are_plain_data(imu_like):
    r = latent.fit(imu_like, "WN+RW+GM", rate=100)
    assert isinstance(r.model, latent.Model) and r.model.rate == 100.0 and r.model.has_values
    assert np.array_equal(r.model.values, r.theta)
    x = latent.simulate(r.model, n=1000, seed=3)
    assert np.array_equal(x, latent.simulate(str(r.model), n=1000, rate=100, seed=3))
    d = r.to_dict()
    assert json.loads(json.dumps(d))["model"] == str(r.model)
    assert d["params"][0]["name"] == "WN.sigma2" and d["status"] == r.status
    for p in r.params:
        assert {"name", "value", "se", "lo", "hi", "unit"} <= p.keys()
    text, page = repr(r), r._repr_html_()
    for p in r.params:
        assert p["name"] in text and p["name"] in page
    assert "<table>" in page and "J-test" in text
    df = r.params_dataframe()
    assert isinstance(df, pd.DataFrame) and list(df["name"]) == [p["name"] for p in r.params]


def test_fit_takes_a_model_object_and_starting_values(imu_like):
    m = latent.Model("WN+RW+GM", rate=100)
    a = latent.fit(imu_like, m, rate=100)
    b = latent.fit(imu_like, "WN+RW+GM", rate=100)
    assert np.array_equal(a.theta, b.theta)
    c = latent.fit(imu_like, a.model, rate=100, use_start=True)
    assert c.status == a.status and np.allclose(c.theta, a.theta, rtol=1e-3)


def test_fit_errors(imu_like, cli_error, npy):
    path = npy(imu_like)
    # A model the library refuses: the CLI's message, unchanged.
    for model in ("WN+WN", "WN+RW+2*GM"):
        flags = ["--levels", "3"] if model == "WN+RW+2*GM" else []
        expected = cli_error("fit", path, "--rate", "100", "--model", model, *flags)
        with pytest.raises(ValueError) as e:
            latent.fit(imu_like, model, 100, levels=3 if flags else None)
        assert str(e.value) == expected
    expected = cli_error("fit", npy(np.full(100, 2.5)), "--rate", "1", "--model", "WN")
    with pytest.raises(ValueError) as e:
        latent.fit(np.full(100, 2.5), "WN", 1)
    assert str(e.value) == expected
    with pytest.raises(ValueError, match="weights"):
        latent.fit(imu_like, "WN", 100, weights="heavy")
    with pytest.raises(ValueError, match="ci"):
        latent.fit(imu_like, "WN", 100, ci="jackknife")
    with pytest.raises(ValueError, match="levels"):
        latent.fit(imu_like, "WN", 100, levels=(3, 2))
    with pytest.raises(ValueError, match="confidence"):
        latent.fit(imu_like, "WN", 100, confidence=1.5)
    with pytest.raises(TypeError):
        latent.fit(imu_like, 3.0, 100)


def test_failed_fit_raises_estimation_error_with_the_result(imu_like):
    # One optimiser iteration cannot converge on this model: the CLI's exit 3 (not_converged).
    with pytest.raises(latent.EstimationError) as e:
        latent.fit(imu_like, "WN+RW+2*GM", 100, max_iterations=1)
    assert isinstance(e.value, RuntimeError)
    r = e.value.result
    assert isinstance(r, latent.FitResult) and r.status == "not_converged"
    assert str(e.value) == f"not_converged ({r.message})"


# --- select ---------------------------------------------------------------------------------------

@pytest.mark.parametrize("maximal,options,cli_flags", [
    ("WN+RW+DR+2*GM", {}, []),
    ("QN+WN+RW+GM", {"criterion": "smallest-adequate", "weights": "optimal"},
     ["--criterion", "smallest-adequate", "--weights", "optimal"]),
    ("WN+RW+GM", {"optimism": "bootstrap", "optimism_replicates": 20, "seed": 9},
     ["--optimism", "bootstrap", "--optimism-replicates", "20", "--seed", "9"]),
])
def test_select_matches_cli(maximal, options, cli_flags, cli_json, npy, imu_like):
    path = npy(imu_like)
    c = cli_json("select", path, "--rate", "100", "--model", maximal, *cli_flags)["columns"][0]
    s = latent.select(imu_like, maximal, rate=100, **options)
    assert s.status == c["status"] and s.message == c["message"]
    assert s.best["text"] == c["selected"]
    assert len(s.candidates) == len(c["candidates"])
    for k, q in zip(s.candidates, c["candidates"]):
        assert (k["rank"], k["text"], k["parameters"], k["status"], k["message"], k["degenerate"],
                k["stands_in_for"], k["eligible"], k["equivalent"], k["selected"]) == (
            q["rank"], q["model"], q["parameters"], q["status"], q["message"], q["degenerate"],
            q["stands_in_for"], q["eligible"], q["equivalent"], q["selected"])
        assert same([k["objective"], k["optimism"], k["criterion"]],
                    [q["objective"], q["optimism"], q["criterion"]])
        assert k["j_test"]["computed"] == q["j_test"]["computed"]
        assert k["j_test"]["dof"] == q["j_test"]["dof"]
        assert same([k["j_test"]["statistic"], k["j_test"]["p_value"]],
                    [q["j_test"]["statistic"], q["j_test"]["p_value"]])
        assert str(k["model"]) == q["fitted_model"]
    check_fit_matches_cli(s.fit, c["fit"])


def test_selection_result(imu_like):
    s = latent.select(imu_like, "WN+RW+GM", rate=100)
    assert [c["rank"] for c in s.candidates] == list(range(1, len(s.candidates) + 1))
    assert sum(c["selected"] for c in s.candidates) == 1 and s.best["selected"]
    assert isinstance(s.fit, latent.FitResult) and isinstance(s.fit.model, latent.Model)
    json.loads(json.dumps(s.to_dict()))
    assert s.best["text"] in repr(s) and "<table>" in s._repr_html_()
    df = s.to_dataframe()
    assert isinstance(df, pd.DataFrame) and list(df["text"]) == [c["text"] for c in s.candidates] and "j_p_value" in df


def test_select_errors(imu_like, cli_error, npy):
    expected = cli_error("select", npy(imu_like), "--rate", "100", "--model", "WN")
    with pytest.raises(ValueError) as e:
        latent.select(imu_like, "WN", 100)
    assert str(e.value) == expected
    with pytest.raises(ValueError, match="criterion"):
        latent.select(imu_like, "WN+RW", 100, criterion="aic")
    with pytest.raises(ValueError, match="optimism"):
        latent.select(imu_like, "WN+RW", 100, optimism="pessimism")
