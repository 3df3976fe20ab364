"""PL, FL and MATERN through the Python package: the same registry as the library, so the model
text, simulation and GMWM fit work as for any other process."""

import numpy as np
import pytest

import latent


def test_parameter_names_and_round_trip():
    m = latent.Model("WN(1)+PL(kappa=-0.6,sigma2=0.05)+FL(2e-3)+"
                     "MATERN(sigma2=1,lambda=0.1,alpha=1.5)")
    assert m.components == ["WN", "PL", "FL", "MATERN"]
    assert m.parameter_names == ["WN.sigma2", "PL.kappa", "PL.sigma2", "FL.sigma2",
                                 "MATERN.sigma2", "MATERN.lambda", "MATERN.alpha"]
    assert np.array_equal(m.values, [1.0, -0.6, 0.05, 2e-3, 1.0, 0.1, 1.5])
    assert latent.Model(str(m)) == m


@pytest.mark.parametrize("text,parameter,domain", [
    ("PL(kappa=1,sigma2=1)", "kappa", "(-1, 1)"),
    ("PL(kappa=0.1,sigma2=-1)", "sigma2", "(0, inf)"),
    ("MATERN(sigma2=1,lambda=0.1,alpha=0.4)", "alpha", "(0.5, 10)"),
])
def test_bad_values_name_parameter_and_domain(text, parameter, domain):
    with pytest.raises(ValueError) as e:
        latent.Model(text)
    assert parameter in str(e.value) and domain in str(e.value)


def test_simulate_is_seeded_and_flicker_starts_at_zero():
    for text in ("PL(kappa=-0.8,sigma2=1e-6)", "FL(sigma2=1e-3)", "MATERN(1,0.1,2.5)"):
        a = latent.simulate(text, 4096, 1.0, seed=3)
        assert a.shape == (4096,) and np.all(np.isfinite(a))
        assert np.array_equal(a, latent.simulate(text, 4096, 1.0, seed=3))
        assert not np.array_equal(a, latent.simulate(text, 4096, 1.0, seed=4))
    assert latent.simulate("FL(sigma2=1e-3)", 10, 1.0, seed=1)[0] == 0.0


def test_fit_wn_pl_recovers_the_truth():
    # N = 2^15, two seeds; |θ̂ − θ₀| < 4 se with the fit's asymptotic se (a miss has probability
    # 6e-5 per parameter for an asymptotically normal estimator).
    truth = [1.0, -0.6, 0.05]
    for seed in (11, 12):
        x = latent.simulate("WN(sigma2=1)+PL(kappa=-0.6,sigma2=0.05)", 2**15, 1.0, seed=seed)
        r = latent.fit(x, "WN+PL", 1.0)
        assert [p["name"] for p in r.params] == ["WN.sigma2", "PL.kappa", "PL.sigma2"]
        for p, t in zip(r.params, truth):
            assert np.isfinite(p["se"]) and p["se"] > 0
            assert abs(p["value"] - t) < 4 * p["se"], (seed, p)
        names = [e["name"] for e in r.engineering if e["component"].startswith("PL")]
        assert "spectral_index" in names


def test_fit_flicker_alone():
    # FL(σ²) alone at N = 2^16: one parameter, within 4 se of the truth (as above).
    x = latent.simulate("FL(sigma2=1)", 2**16, 1.0, seed=5)
    r = latent.fit(x, "FL", 1.0)
    assert r.params[0]["name"] == "FL.sigma2"
    assert abs(r.params[0]["value"] - 1.0) < 4 * r.params[0]["se"]
