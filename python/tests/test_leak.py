"""No memory leak across many calls (resident set size from /proc/self/statm).

Each measurement runs in a fresh interpreter: in a process that has already freed memory (the
other tests' large arrays), a leak would first reuse that free heap and not show in the RSS."""

import json
import subprocess
import sys
import textwrap

BOUND = 2 * 1024 * 1024  # bytes of RSS growth allowed over the measured calls (see below)

MEASURE = textwrap.dedent("""
    import json, os, sys
    import numpy as np
    import latent

    def rss_bytes():
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")

    what, keep = sys.argv[1], sys.argv[2] == "keep"
    kept = []
    if what == "wv":
        x = latent.simulate("WN(sigma2=1)+RW(gamma2=1e-4)", n=10_000, rate=1.0, seed=2)
        calls, warm = 4000, 200
        def call():
            return latent.wavelet_variance(x, 1.0)
    else:
        x = latent.simulate("WN(sigma2=1)+RW(gamma2=1e-4)", n=4096, rate=1.0, seed=3)
        bad = x.copy()
        bad[5] = np.nan
        calls, warm = 500, 50
        def call():
            try:
                latent.wavelet_variance(bad, 1.0)
            except ValueError:
                pass
            return latent.fit(x, "WN+RW", 1.0)
    for _ in range(warm):  # allocator pools, NumPy's caches, first-call imports
        call()
    before = rss_bytes()
    for _ in range(calls):
        r = call()
        if keep:
            kept.append(r)  # what a leak of the result would do
    print(json.dumps({"growth": rss_bytes() - before, "calls": calls}))
""")


def growth(what: str, keep: bool = False) -> int:
    p = subprocess.run([sys.executable, "-c", MEASURE, what, "keep" if keep else "drop"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)["growth"]


def test_wavelet_variance_does_not_leak():
    # 4000 calls on 1e4 samples. Bound: 2 MiB. One call allocates a pyramid buffer of the input's
    # size (80 kB) and returns a result of about 1.9 kB (7 arrays of 12 levels and their Python
    # objects, measured with tracemalloc). Leaking either on every call allocates
    # 4000 × 80 kB = 320 MB or 4000 × 1.9 kB ≈ 7.7 MB, both above the bound (the control below
    # shows the second). Part of a retained result's memory comes from heap the warm-up freed, so
    # the RSS sees less than the allocation: with 2000 calls it saw 2.08 MB of 3.9 MB, under the
    # bound once the package grew (a fleet module). In the steady state the growth is allocator
    # noise of a few pages (0 bytes measured here).
    g = growth("wv")
    assert g < BOUND, f"RSS grew by {g} bytes over 4000 calls"


def test_control_retained_results_exceed_the_bound():
    # The measurement sees a leak of the size of one result per call.
    assert growth("wv", keep=True) > BOUND


def test_fit_and_errors_do_not_leak():
    # 500 fits and 500 ValueErrors from the library. Bound: 2 MiB. A fit result holds about 12 kB
    # (matrices, WV arrays, dicts; tracemalloc), so leaking it per call would grow the RSS by
    # 500 × 12 kB ≈ 6 MB, three times the bound (the control shows that it would be seen).
    g = growth("fit")
    assert g < BOUND, f"RSS grew by {g} bytes over 500 fits and errors"
    assert growth("fit", keep=True) > BOUND
