"""latent.fit_pooled: `latent fit FILE... --pool [--stationarity-test]` on arrays, number for
number, and its inputs and errors."""

import numpy as np
import pytest

import latent

TRUTH = "WN(sigma2=1e-4)+RW(gamma2=1e-9)"


@pytest.fixture(scope="module")
def replicates():
    return [latent.simulate(TRUTH, n=n, rate=100, seed=s)
            for s, n in ((1, 20000), (2, 30000), (3, 25000))]


@pytest.mark.parametrize("options,flags", [
    ({}, []),
    ({"stationarity_test": True, "stationarity_replicates": 20},
     ["--stationarity-test", "--stationarity-replicates", "20"]),
    ({"weights": "optimal", "ci": "bootstrap", "bootstrap_replicates": 19, "seed": 5},
     ["--weights", "optimal", "--ci", "bootstrap", "--bootstrap-replicates", "19", "--seed", "5"]),
])
def test_pooled_fit_is_the_clis(replicates, npy, cli_json, options, flags):
    paths = [npy(x) for x in replicates]
    r = latent.fit_pooled(replicates, "WN+RW", 100, **options)
    j = cli_json("fit", *paths, "--pool", "--rate", 100, "--model", "WN+RW", *flags)
    c = j["columns"][0]
    assert r.fit.status == c["status"]
    for p, q in zip(r.fit.params, c["parameters"]):
        assert p["name"] == q["name"]
        assert p["value"] == q["value"]
        assert p["lo"] == q["ci_low"] and p["hi"] == q["ci_high"]
    assert r.fit.objective == c["objective"]
    pooled = c["pooled"]
    assert r.bootstrap_replicates == pooled["bootstrap_replicates"]
    for a, b in zip(r.replicates, pooled["replicates"]):
        assert a["n"] == b["n"]
        assert a["objective_at_pooled"] == b["objective_at_pooled"]
        assert str(a["model"]) == b["alone"]["model"]
        assert a["status"] == b["alone"]["status"]
    if options.get("stationarity_test"):
        t, u = r.stationarity_test, pooled["stationarity_test"]
        assert t["computed"]
        assert t["p_value"] == u["p_value"] and t["statistic"] == u["statistic"]
        assert t["rejected"] == u["rejected"] and t["replicates"] == u["replicates"]
    else:
        assert not r.stationarity_test["computed"] and "stationarity_test" not in pooled


def test_pooled_fit_recovers_the_truth_and_beats_one_recording(replicates):
    r = latent.fit_pooled(replicates, "WN+RW", 100)
    wn = {p["name"]: p for p in r.fit.params}["WN.sigma2"]
    assert wn["lo"] <= 1e-4 <= wn["hi"]
    alone = latent.fit(replicates[0], "WN+RW", 100)
    wn1 = {p["name"]: p for p in alone.params}["WN.sigma2"]
    # Three recordings (75 000 samples) against one (20 000): a narrower interval.
    assert wn["hi"] - wn["lo"] < wn1["hi"] - wn1["lo"]
    assert len(r.replicates) == 3 and r.replicates[1]["n"] == 30000
    d = r.to_dict()
    assert d["fit"]["status"] == r.fit.status and len(d["replicates"]) == 3
    assert "3 recordings" in repr(r) and "<p>" in r._repr_html_()


def test_pooled_inputs_float32_and_lists(replicates):
    a = latent.fit_pooled(replicates, "WN+RW", 100)
    f32 = [x.astype(np.float32) for x in replicates]
    b = latent.fit_pooled(f32, "WN+RW", 100)
    b64 = latent.fit_pooled([x.astype(np.float64) for x in f32], "WN+RW", 100)
    assert [p["value"] for p in b.fit.params] == [p["value"] for p in b64.fit.params]
    c = latent.fit_pooled([list(x) for x in replicates], "WN+RW", 100)
    assert [p["value"] for p in c.fit.params] == [p["value"] for p in a.fit.params]


def test_pooled_errors(replicates, npy, cli_error):
    with pytest.raises(ValueError) as e:
        latent.fit_pooled(replicates[:1], "WN+RW", 100)
    assert "two" in str(e.value)
    bad = replicates[1].copy()
    bad[7] = np.nan
    with pytest.raises(ValueError, match="NaN|nan|finite"):
        latent.fit_pooled([replicates[0], bad], "WN+RW", 100)
    with pytest.raises(ValueError, match="stationarity_replicates"):
        latent.fit_pooled(replicates, "WN+RW", 100, stationarity_test=True,
                          stationarity_replicates=0)
    with pytest.raises(TypeError):
        latent.fit_pooled("abc", "WN+RW", 100)
    with pytest.raises(ValueError) as e:
        latent.fit_pooled(replicates, "WN+XX", 100)
    paths = [npy(x) for x in replicates]
    assert str(e.value) == cli_error("fit", *paths, "--pool", "--rate", 100, "--model", "WN+XX")
