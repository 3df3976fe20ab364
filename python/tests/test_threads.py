"""The GIL is released during every computation, checked by what another thread can do meanwhile
(never by timing); calls from several threads at once give the serial results."""

import os
import sys
import threading

import numpy as np
import pytest

import latent


def counts_during(call) -> int:
    """How many times a pure-Python thread increments a counter while `call()` runs.

    The switch interval is made huge (1000 s), so the interpreter never takes the GIL away from
    a thread by itself during the test: the counter thread can only run while `call` has let the
    GIL go. The counter thread hands the GIL back every 1000 increments (os.sched_yield releases
    it), so that the main thread can continue once `call` wants the GIL again; the main thread
    reads the counter before and after `call` while holding the GIL, when the counter thread is
    stopped. A call that held the GIL all along would see 0 increments (the control test below
    shows it)."""
    state = {"count": 0, "stop": False}
    started = threading.Event()

    def count():
        started.set()
        while not state["stop"]:
            state["count"] += 1
            if state["count"] % 1000 == 0:
                os.sched_yield()

    old = sys.getswitchinterval()
    sys.setswitchinterval(1000.0)
    t = threading.Thread(target=count, daemon=True)
    try:
        t.start()
        started.wait()
        before = state["count"]
        call()
        after = state["count"]
    finally:
        state["stop"] = True
        sys.setswitchinterval(old)
        t.join()
    return after - before


# Enough work that a thread given the GIL for its duration increments many thousand times, on any
# machine: 1000 increments are a few hundred microseconds of Python; each call below computes for
# well over that on 2^21..2^22 samples (hundreds of milliseconds here).
MANY = 1000


@pytest.fixture(scope="module")
def big():
    return latent.simulate("WN(sigma2=1e-4)+RW(gamma2=1e-9)+GM(beta=1,sigma2_gm=1e-5)",
                           n=1 << 22, rate=100.0, seed=21)


def test_control_a_call_that_holds_the_gil_lets_nothing_run():
    # The same measurement on pure-Python work (which holds the GIL): the counter does not move.
    assert counts_during(lambda: sum(i * i for i in range(2_000_000))) < MANY


@pytest.mark.parametrize("name,call", [
    ("allan", lambda x: latent.allan(x, 100.0, taus="decade")),
    ("wavelet_variance", lambda x: latent.wavelet_variance(x[: 1 << 20], 100.0, robust=True)),
    ("fit", lambda x: latent.fit(x, "WN+RW+GM", 100.0, weights="optimal")),
    ("select", lambda x: latent.select(x[: 1 << 18], "WN+RW+2*GM", 100.0)),
    ("simulate", lambda x: latent.simulate("WN(1)+RW(1e-6)+GM(beta=1,sigma2_gm=1)", n=len(x))),
])
def test_computation_releases_the_gil(name, call, big):
    assert counts_during(lambda: call(big)) >= MANY, name


def test_two_threads_compute_at_once_and_get_the_serial_results(big):
    x = big[: 1 << 20]
    serial = [latent.fit(x, "WN+RW+GM", 100.0).theta, latent.wavelet_variance(x, 100.0).variance]
    results = [None, None]
    errors = []

    def work(k):
        try:
            results[k] = (latent.fit(x, "WN+RW+GM", 100.0).theta if k == 0
                          else latent.wavelet_variance(x, 100.0).variance)
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    assert np.array_equal(results[0], serial[0]) and np.array_equal(results[1], serial[1])
