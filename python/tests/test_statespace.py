"""latent.kalman_filter and latent.fit(method="mle" | "em"): the CLI's numbers on the same data
(`latent kf --json`, `latent fit --method mle|em --json`), an independent scalar filter, results,
errors with the CLI's messages, and the GIL."""

import json
import math

import numpy as np
import pandas as pd
import pytest

import latent
from conftest import run_cli, same
from test_threads import MANY, counts_during

LOCAL_LEVEL = "RW(gamma2=1e-3)+WN(sigma2=1e-2)"
GM_LEVEL = "GM(beta=0.5,sigma2_gm=1e-3)+RW(gamma2=1e-6)+WN(sigma2=1e-2)"

# A constant-velocity target observed in position by two sensors (2 states, 2 observations).
CV = {
    "Phi": [[1.0, 0.1], [0.0, 1.0]],
    "Q": [[1e-4 / 3, 1e-3 / 2], [1e-3 / 2, 1e-2]],
    "H": [[1.0, 0.0], [1.0, 0.0]],
    "R": [[0.04, 0.0], [0.0, 0.09]],
    "x0": [0.0, 1.0],
    "P0": [[1.0, 0.0], [0.0, 1.0]],
}
# The same target in continuous form (white-noise acceleration of PSD 0.1).
CV_CONTINUOUS = {
    "F": [[0.0, 1.0], [0.0, 0.0]],
    "G": [0.0, 1.0],
    "Qc": 0.1,
    "H": [1.0, 0.0],
    "R": 0.04,
    "P0": [[1.0, 0.0], [0.0, 1.0]],
    "dt": 0.1,
}


def cv_observations(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    pos = np.cumsum(np.full(n, 0.1) + 0.01 * np.cumsum(rng.standard_normal(n)))
    z = np.column_stack([pos + 0.2 * rng.standard_normal(n), pos + 0.3 * rng.standard_normal(n)])
    z[5, 0] = np.nan  # a missing component
    z[9, :] = np.nan  # a step without observations
    return z


@pytest.fixture(scope="module")
def level() -> np.ndarray:
    return latent.simulate(LOCAL_LEVEL, n=3000, rate=10.0, seed=5)


def write_model(tmp_path, model, name="model.yaml"):
    """A `latent kf` model file: JSON is YAML (flow style), so a dict needs no YAML writer."""
    path = tmp_path / name
    text = json.dumps(model) if isinstance(model, dict) else json.dumps({"model": str(model)})
    path.write_text(text + "\n")
    return path


def write_obs(tmp_path, z, name="z.npy"):
    path = tmp_path / name
    np.save(path, np.asarray(z, dtype=np.float64))
    return path


def check_kf_matches_cli(r: "latent.KalmanResult", j: dict) -> None:
    assert r.estimate == j["estimate"] and r.status == j["status"]
    assert r.loglik == j["loglik"] and r.loglik_steps == j["loglik_steps"]
    steps = j["steps"]
    n, k = r.x.shape
    assert n == len(steps) and r.P.shape == (n, k, k)
    assert same(r.t, [s["t"] for s in steps])
    assert same(r.x.ravel(), [v for s in steps for v in s["x"]])
    assert same(r.P.ravel(), [v for s in steps for row in s["P"] for v in row])
    assert same(r.nis, [s["nis"] for s in steps])


@pytest.mark.parametrize("smooth", [False, True])
@pytest.mark.parametrize("case", ["local-level", "gm-level-model-object", "discrete-2x2",
                                  "continuous"])
def test_kalman_filter_matches_cli(case, smooth, cli_json, tmp_path, level):
    rate = 10.0
    if case == "local-level":
        model, py_model, z = LOCAL_LEVEL, LOCAL_LEVEL, level
    elif case == "gm-level-model-object":
        model, z = GM_LEVEL, level[:1000] + 0.5
        py_model = latent.Model(GM_LEVEL, rate=rate)
    elif case == "discrete-2x2":
        model = py_model = CV
        z = cv_observations(400, seed=3)
    else:
        model = py_model = CV_CONTINUOUS
        z = cv_observations(400, seed=4)[:, 0]
    args = ["kf", "--model", write_model(tmp_path, model), write_obs(tmp_path, z)]
    if case != "continuous":  # its rate comes from the model's dt
        args += ["--rate", rate]
    if smooth:
        args.append("--smooth")
    j = cli_json(*args)
    r = latent.kalman_filter(py_model, z, rate=None if case == "continuous" else rate,
                             smooth=smooth)
    check_kf_matches_cli(r, j)
    assert r.estimate == ("smoothed" if smooth else "filtered")
    assert r.rate == rate


def test_kalman_filter_agrees_with_an_independent_scalar_filter(level):
    # The local-level model in numpy, written out here: RW state with an exact diffuse start,
    # resolved at the first observation (x⁺_0 = z_0, P⁺_0 = R; its likelihood term is Durbin &
    # Koopman's −½(ln 2π + ln F_∞) with F_∞ = H P_∞ Hᵀ = 1), then predict (P + q) and update
    # with S = P + r.
    q, rv = 1e-3, 1e-2
    z = level[:500]
    x, P, ll = z[0], rv, -0.5 * math.log(2 * math.pi)
    xs, Ps = [x], [P]
    for v in z[1:]:
        P = P + q
        S = P + rv
        nu = v - x
        ll += -0.5 * (math.log(2 * math.pi) + math.log(S) + nu * nu / S)
        K = P / S
        x, P = x + K * nu, (1 - K) * P
        xs.append(x)
        Ps.append(P)
    r = latent.kalman_filter(LOCAL_LEVEL, z, rate=10)
    assert r.loglik_steps == len(z) and r.diffuse_steps == 1
    assert np.allclose(r.x[:, 0], xs, rtol=1e-9, atol=1e-12)
    assert np.allclose(r.P[:, 0, 0], Ps, rtol=1e-9)
    assert math.isclose(r.loglik, ll, rel_tol=1e-10)


def test_smoothing_never_increases_the_variances():
    # Every state of the 2×2 model and of a three-state process model: Var(x_k | all z) ≤
    # Var(x_k | z_0..z_k), equal at the last step, and strictly smaller well inside the series.
    cases = [(CV, cv_observations(400, seed=8)),
             (GM_LEVEL, latent.simulate(GM_LEVEL, n=2000, rate=10, seed=2))]
    for model, z in cases:
        f = latent.kalman_filter(model, z, rate=10)
        s = latent.kalman_filter(model, z, rate=10, smooth=True)
        vf, vs = f.variance, s.variance
        assert vf.shape == vs.shape == f.x.shape
        assert np.all(vs <= vf * (1 + 1e-12) + 1e-300), np.max(vs - vf)
        assert np.array_equal(vs[-1], vf[-1]) and np.array_equal(s.x[-1], f.x[-1])
        inner = slice(len(z) // 4, 3 * len(z) // 4)
        assert np.all(vs[inner] < vf[inner])
        assert np.array_equal(s.sd, np.sqrt(vs))


def test_inputs_float32_list_pandas_and_models(level):
    z = level[:800]
    ref = latent.kalman_filter(LOCAL_LEVEL, z, rate=10)
    z32 = z.astype(np.float32)
    r32 = latent.kalman_filter(LOCAL_LEVEL, z32, rate=10)
    assert np.array_equal(r32.x, latent.kalman_filter(LOCAL_LEVEL, z32.astype(np.float64),
                                                      rate=10).x)
    for same_z in (list(z), pd.Series(z), z.reshape(-1, 1), pd.DataFrame({"z": z})):
        r = latent.kalman_filter(LOCAL_LEVEL, same_z, rate=10)
        assert np.array_equal(r.x, ref.x) and np.array_equal(r.P, ref.P)
        assert r.loglik == ref.loglik
    # The same model as text, latent.Model (its rate by default) and the {"model": …} dict.
    for m, rate in ((latent.Model(LOCAL_LEVEL, rate=10), None),
                    ({"model": LOCAL_LEVEL, "rate": 10}, None),
                    ({"model": latent.Model(LOCAL_LEVEL)}, 10)):
        r = latent.kalman_filter(m, z, rate=rate)
        assert np.array_equal(r.x, ref.x) and r.loglik == ref.loglik and r.rate == 10
    # A 2-D DataFrame for the 2-observation model; numpy matrices in the dict.
    zc = cv_observations(100, seed=1)
    a = latent.kalman_filter(CV, zc, rate=10)
    b = latent.kalman_filter({k: np.asarray(v) for k, v in CV.items()},
                             pd.DataFrame(zc, columns=["a", "b"]), rate=10)
    assert same(a.x, b.x) and same(a.P, b.P)


def test_missing_observations_are_skipped():
    z = cv_observations(50, seed=6)
    r = latent.kalman_filter(CV, z, rate=10)
    assert r.observations == np.isfinite(z).sum()
    assert math.isnan(r.nis[9]) and not math.isnan(r.nis[8])
    # A step without observations: the filtered state is the prediction Φ x⁺_{k−1}.
    phi = np.asarray(CV["Phi"])
    assert np.allclose(r.x[9], phi @ r.x[8], rtol=1e-14, atol=0)


def test_kalman_result_is_plain_data(level):
    r = latent.kalman_filter(GM_LEVEL, level[:300], rate=10, smooth=True)
    d = r.to_dict()
    back = json.loads(json.dumps(d))
    assert back["estimate"] == "smoothed" and len(back["x"]) == 300 and len(back["P"][0]) == 2
    text, page = repr(r), r._repr_html_()
    assert "smoothed" in text and "x_1" in text and "<table>" in page
    df = r.to_dataframe()
    assert list(df.columns) == ["t", "x_0", "x_1", "P_00", "P_11"]
    assert np.array_equal(df["P_11"].to_numpy(), r.P[:, 1, 1])


def py_message(cli_message: str, **names) -> str:
    """The CLI's message with its file names replaced by what Python calls the arguments."""
    for path, name in names.items():
        cli_message = cli_message.replace(str(name), path)
    return cli_message


@pytest.mark.parametrize("model,z,rate", [
    ({"model": "RW(gamma2=1e-3)+WN("}, None, 10),                 # text that does not parse
    ({"model": "RW+WN"}, None, 10),                               # no values
    ({"model": "WN(sigma2=1)+DR(omega=1e-3)"}, None, 10),         # a drift
    (dict(CV, Q=[[1.0, 0.0]]), "cv", 10),                         # Q of the wrong shape
    (dict(CV, R=[[0.04, 0.0], [0.0, -1.0]]), "cv", 10),           # R not a covariance
    (dict(CV, Qc=1.0), "cv", 10),                                 # a key of the other form
    (dict(CV, Phi2=1.0), "cv", 10),                               # an unknown key
    ({k: v for k, v in CV.items() if k != "P0"}, "cv", 10),       # P0 missing
    (dict(CV, diffuse=[True]), "cv", 10),                         # diffuse of the wrong length
    (CV, "one-column", 10),                                       # z does not match H
    (dict(CV_CONTINUOUS, rate=5.0), "one-column", None),          # dt and rate disagree
    (CV_CONTINUOUS, "one-column", 20.0),                          # rate conflicts with dt
])
def test_kalman_filter_errors_are_the_clis(model, z, rate, cli_error, tmp_path, level):
    if z is None:
        z = level[:100]
    elif z == "cv":
        z = cv_observations(50, seed=1)
    else:
        z = level[:100]
    mpath, zpath = write_model(tmp_path, model), write_obs(tmp_path, z)
    args = ["kf", "--model", mpath, zpath] + ([] if rate is None else ["--rate", rate])
    expected = py_message(cli_error(*args), model=mpath, z=zpath)
    expected = expected.replace("--rate ", "rate = ")
    with pytest.raises(ValueError) as e:
        latent.kalman_filter(model, z, rate=rate)
    assert str(e.value) == expected


def test_kalman_filter_refuses_infinity_like_the_cli(cli_error, tmp_path, level):
    z = level[:100].copy()
    for v in (np.inf, -np.inf):
        z[17] = v
        zpath = write_obs(tmp_path, z)
        expected = py_message(cli_error("kf", "--model", write_model(tmp_path, LOCAL_LEVEL), zpath,
                                        "--rate", "10"), z=zpath)
        assert expected.startswith("z: column 0 row 17 is ")
        with pytest.raises(ValueError) as e:
            latent.kalman_filter(LOCAL_LEVEL, z, rate=10)
        assert str(e.value) == expected


def test_kalman_filter_bad_arguments(level):
    with pytest.raises(ValueError, match="z: shape"):
        latent.kalman_filter(LOCAL_LEVEL, np.zeros((3, 2, 2)), rate=10)
    with pytest.raises(ValueError, match="z: no samples"):
        latent.kalman_filter(LOCAL_LEVEL, [], rate=10)
    with pytest.raises(ValueError, match="rate"):
        latent.kalman_filter(LOCAL_LEVEL, level[:10], rate=-1)
    with pytest.raises(ValueError, match="key 'Q'"):
        latent.kalman_filter(dict(CV, Q="a lot"), cv_observations(20, 1), rate=10)
    with pytest.raises(TypeError):
        latent.kalman_filter(3.0, level[:10], rate=10)


def test_lost_definiteness_raises_estimation_error(cli, tmp_path):
    # No observation noise, no prior and no process noise: S = 0 at the first step.
    model = {"Phi": 1.0, "Q": 0.0, "H": 1.0, "R": 0.0, "P0": 0.0}
    z = np.linspace(0.0, 1.0, 20)
    p = run_cli(cli, "kf", "--model", write_model(tmp_path, model), write_obs(tmp_path, z),
                "--rate", "1", expect=3)
    with pytest.raises(latent.EstimationError) as e:
        latent.kalman_filter(model, z, rate=1)
    assert f"latent: estimation failed: {e.value}" in p.stderr
    assert str(e.value).startswith("Kalman filter: ")


# --- fit(method="mle" | "em") ------------------------------------------------------------------

def check_likelihood_fit_matches_cli(r: "latent.LikelihoodFitResult", c: dict) -> None:
    assert r.method == c["method"] and r.status == c["status"] and r.message == c["message"]
    assert str(r.model) == c["model"]
    assert r.loglik == c["loglik"] and r.iterations == c["iterations"]
    assert same(r.theta, c["theta"])
    assert r.mean_removed == c["mean"]["removed"]
    if r.mean_removed:
        assert r.removed_mean == c["mean"]["value"]
    assert len(r.params) == len(c["parameters"])
    for p, q in zip(r.params, c["parameters"]):
        assert (p["name"], p["unit"], p["value"], p["at_bound"], p["identified"]) == (
            q["name"], q["unit"], q["value"], q["at_bound"], q["identified"])
        if "se" in q:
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
        else:
            assert math.isnan(e["se"]) and math.isnan(e["lo"])
    if r.method == "mle":
        assert same(r.covariance.ravel(), [v for row in c["covariance"] for v in row])
        assert r.observations == c["observations"]
    else:
        assert r.covariance is None and same(r.loglik_trace, c["loglik_trace"])
    assert r.n == c["n"] and r.rate == c["rate_hz"]


@pytest.mark.parametrize("method", ["mle", "em"])
@pytest.mark.parametrize("model,offset,options,cli_flags", [
    ("RW+WN", 0.0, {}, []),
    ("GM+WN", 3.0, {"confidence": 0.9}, ["--confidence", "0.9"]),   # no level: mean removed
    ("RW(gamma2=2e-3)+WN(sigma2=5e-3)", 0.0, {}, []),                # values: the start
])
def test_likelihood_fit_matches_cli(method, model, offset, options, cli_flags, cli_json, npy,
                                    level):
    x = level[:1500] + offset
    if method == "em" and "confidence" in options:  # the EM has no intervals
        options, cli_flags = {}, []
    c = cli_json("fit", npy(x), "--rate", "10", "--model", model, "--method", method,
                 *cli_flags)["columns"][0]
    r = latent.fit(x, model, rate=10, method=method, **options)
    assert isinstance(r, latent.LikelihoodFitResult)
    check_likelihood_fit_matches_cli(r, c)


def test_likelihood_fits_recover_the_local_level(level):
    # Two estimators of one likelihood: EM's optimum and the MLE's agree, and both are near the
    # simulated values (γ² = 1e-3, σ² = 1e-2; N = 3000 gives a few per cent).
    mle = latent.fit(level, "RW+WN", rate=10, method="mle")
    em = latent.fit(level, "RW+WN", rate=10, method="em")
    assert [p["name"] for p in mle.params] == ["RW.gamma2", "WN.sigma2"]
    assert np.allclose(mle.theta, em.theta, rtol=1e-3)
    assert abs(mle.loglik - em.loglik) < 1e-4 * abs(mle.loglik)
    for p, truth in zip(mle.params, (1e-3, 1e-2)):
        assert p["lo"] < truth < p["hi"], p
    # The filter at the MLE estimates gives the MLE's log-likelihood.
    assert math.isclose(latent.kalman_filter(mle.model, level).loglik, mle.loglik, rel_tol=1e-12)
    assert em.loglik_trace[-1] <= em.loglik and np.all(np.diff(em.loglik_trace) > -1e-9)


def test_likelihood_fit_result_is_plain_data(level):
    r = latent.fit(level[:1000], "RW+WN", rate=10, method="mle", unit="m")
    assert r.params[0]["unit"] == "m²" and r.model.rate == 10.0
    d = json.loads(json.dumps(r.to_dict()))
    assert d["model"] == str(r.model) and d["method"] == "mle"
    text, page = repr(r), r._repr_html_()
    assert "MLE" in text and "RW.gamma2" in text and "<table>" in page
    assert list(r.params_dataframe()["name"]) == ["RW.gamma2", "WN.sigma2"]


def test_likelihood_fit_errors(cli_error, npy, level):
    x = level[:500]
    path = npy(x)
    for model, method in (("WN+QN", "em"), ("WN+WN", "mle")):
        expected = cli_error("fit", path, "--rate", "10", "--model", model, "--method", method)
        with pytest.raises(ValueError) as e:
            latent.fit(x, model, rate=10, method=method)
        assert str(e.value) in expected, (str(e.value), expected)
    y = x.copy()
    y[3] = np.inf
    with pytest.raises(ValueError):
        latent.fit(y, "RW+WN", rate=10, method="mle")
    for bad in ({"robust": True}, {"weights": "optimal"}, {"ci": "none"}, {"levels": 3},
                {"imu_constraints": True}, {"max_iterations": 0}):
        with pytest.raises(ValueError):
            latent.fit(x, "RW+WN", rate=10, method="mle", **bad)
    with pytest.raises(ValueError, match="method"):
        latent.fit(x, "RW+WN", rate=10, method="ols")


def test_failed_likelihood_fit_raises_estimation_error(level):
    with pytest.raises(latent.EstimationError) as e:
        latent.fit(level, "GM+RW+WN", rate=10, method="em", max_iterations=1)
    r = e.value.result
    assert isinstance(r, latent.LikelihoodFitResult) and r.status == "not_converged"


# --- the GIL -----------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def long_level():
    return latent.simulate(GM_LEVEL, n=1 << 18, rate=10.0, seed=3)


@pytest.mark.parametrize("name,call", [
    ("kalman_filter", lambda x: latent.kalman_filter(GM_LEVEL, x, rate=10.0)),
    ("kalman_filter smooth", lambda x: latent.kalman_filter(GM_LEVEL, x, rate=10.0, smooth=True)),
    ("fit mle", lambda x: latent.fit(x[: 1 << 14], "RW+WN", 10.0, method="mle")),
])
def test_computation_releases_the_gil(name, call, long_level):
    assert counts_during(lambda: call(long_level)) >= MANY, name
