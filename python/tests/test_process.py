"""latent.Model and latent.simulate: the CLI's series bit for bit, the model's text form, errors."""

import copy
import pickle

import numpy as np
import pytest

import latent


@pytest.mark.parametrize("text,n,rate,seed", [
    ("WN(sigma2=1e-4)+RW(gamma2=1e-9)", 5000, 100.0, 7),
    ("WN(1e-4)+RW(1e-9)+GM(beta=0.01,sigma2_gm=1e-6)+DR(omega=1e-7)", 4097, 200.0, 0),
    ("QN(1e-6)+AR1(phi=0.9,sigma2=1e-3)+GM(beta=2,sigma2_gm=1e-5)+GM(beta=0.1,sigma2_gm=1e-4)",
     3000, 10.0, 2**64 - 1),
    ("RC(sigma2=1)+MA1(theta=0.4,sigma2=2)+ARMA11(phi=0.5,theta=0.2,sigma2=1)", 1000, 1.0, 12345),
])
def test_simulate_matches_cli_bit_for_bit(text, n, rate, seed, cli, tmp_path):
    from conftest import run_cli

    out = tmp_path / "sim.npy"
    run_cli(cli, "simulate", "--model", text, "--n", n, "--rate", repr(rate), "--seed", seed,
            "-o", out)
    expected = np.load(out)[:, 0]
    x = latent.simulate(text, n=n, rate=rate, seed=seed)
    assert x.dtype == np.float64 and x.shape == (n,)
    assert np.array_equal(x.view(np.uint64), expected.view(np.uint64))  # every bit
    # A latent.Model with its rate gives the same series.
    m = latent.Model(text, rate=rate)
    assert np.array_equal(latent.simulate(m, n=n, seed=seed), x)


def test_simulate_is_deterministic_and_seeded():
    a = latent.simulate("WN(1)", 100, 1.0, 3)
    assert np.array_equal(a, latent.simulate("WN(1)", 100, 1.0, 3))
    assert not np.array_equal(a, latent.simulate("WN(1)", 100, 1.0, 4))
    # Default seed 1, as the CLI's.
    assert np.array_equal(latent.simulate("WN(1)", 100), latent.simulate("WN(1)", 100, seed=1))


def test_model_text_values_and_rate():
    m = latent.Model("WN(sigma2=1)+RW(1e-4)+GM(beta=0.5,sigma2_gm=2e-3)", rate=100)
    assert len(m) == 3 and m.components == ["WN", "RW", "GM"]
    assert m.parameter_names == ["WN.sigma2", "RW.gamma2", "GM.beta", "GM.sigma2_gm"]
    assert m.values.dtype == np.float64
    assert np.array_equal(m.values, [1.0, 1e-4, 0.5, 2e-3])
    assert m.rate == 100.0 and m.has_values
    # str() is the text at full precision: it parses back to the same model.
    again = latent.Model(str(m), rate=m.rate)
    assert again == m and str(again) == str(m) and np.array_equal(again.values, m.values)
    assert "latent.Model(" in repr(m) and "rate=100.0" in repr(m)
    m.rate = 50
    assert m.rate == 50.0
    with pytest.raises(ValueError, match="rate"):
        m.rate = -1
    bare = latent.Model("WN+RW+2*GM")
    assert not bare.has_values and bare.values.size == 0 and len(bare) == 4
    filled = bare.with_values([1, 1e-6, 1, 1e-3, 0.1, 1e-4])
    assert filled.has_values and not bare.has_values
    with pytest.raises(ValueError):
        bare.with_values([1, 2])
    with pytest.raises(ValueError):
        bare.with_values([-1, 1e-6, 1, 1e-3, 0.1, 1e-4])  # WN variance outside its domain
    for clone in (pickle.loads(pickle.dumps(m)), copy.deepcopy(m), copy.copy(m)):
        assert clone == m and clone is not m
    assert m != "WN(1)"


@pytest.mark.parametrize("text", ["WN(", "WN(sigma2=1)+XX", "WN+", "GM(beta=-1,sigma2_gm=1)",
                                  "3*", "WN(sigma2=abc)"])
def test_bad_model_text_is_value_error_with_the_cli_message(text, cli_error, tmp_path):
    expected = cli_error("simulate", "--model", text, "--n", "10", "-o", tmp_path / "x.npy")
    with pytest.raises(ValueError) as e:
        latent.Model(text)
    assert str(e.value) == expected
    with pytest.raises(ValueError) as e:
        latent.simulate(text, 10)
    assert str(e.value) == expected
    with pytest.raises(ValueError) as e:
        latent.fit(np.arange(100.0) % 3, text, rate=1)
    assert str(e.value) == expected


def test_simulate_errors():
    with pytest.raises(ValueError, match="needs a value"):
        latent.simulate("WN+RW", 10)
    with pytest.raises(ValueError, match="n = 0"):
        latent.simulate("WN(1)", 0)
    with pytest.raises(ValueError, match="n = "):
        latent.simulate("WN(1)", 2.5)
    with pytest.raises(ValueError, match="seed"):
        latent.simulate("WN(1)", 10, seed=-1)
    with pytest.raises(ValueError, match="seed"):
        latent.simulate("WN(1)", 10, seed=2**64)
    with pytest.raises(ValueError, match="rate"):
        latent.simulate("WN(1)", 10, rate=0)
    with pytest.raises(ValueError, match="overflows"):
        latent.simulate("DR(omega=1e308)", 10)
    with pytest.raises(TypeError):
        latent.simulate(42, 10)
