"""Shared fixtures: the package under test (from the build tree), the CLI of the same build, and
series written to .npy files for it."""

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import latent


def _cli_path() -> pathlib.Path:
    # ctest sets LATENT_CLI to the latent binary of the same build; by hand, the build tree's
    # python/latent/ sits two levels below that binary.
    env = os.environ.get("LATENT_CLI")
    if env:
        return pathlib.Path(env)
    return pathlib.Path(latent.__file__).resolve().parents[2] / "latent"


@pytest.fixture(scope="session")
def cli() -> pathlib.Path:
    path = _cli_path()
    if not os.access(path, os.X_OK):
        pytest.fail(f"the latent CLI is not at {path} (build the latent_cli target, or set "
                    "LATENT_CLI): the identity tests need it")
    return path


def run_cli(cli: pathlib.Path, *args: str, expect: int = 0) -> subprocess.CompletedProcess:
    p = subprocess.run([str(cli), *map(str, args)], capture_output=True, text=True)
    assert p.returncode == expect, (p.returncode, p.stderr)
    return p


@pytest.fixture
def cli_json(cli):
    """Runs `latent ARGS --json` and returns the parsed output (exit 0 required)."""

    def run(*args: str) -> dict:
        # nlohmann::json writes every double in its shortest round-trip form, and json parses it
        # back to the same double: the CLI's numbers arrive here bit for bit. NaN is written as
        # null (None).
        return json.loads(run_cli(cli, *args, "--json").stdout)

    return run


@pytest.fixture
def cli_error(cli):
    """Runs `latent ARGS`, expects exit code `code` and returns its message without the
    'latent: error: ' prefix."""

    def run(*args: str, code: int = 2) -> str:
        p = run_cli(cli, *args, expect=code)
        lines = [l for l in p.stderr.splitlines() if l.startswith("latent: error: ")]
        assert len(lines) == 1, p.stderr
        return lines[0][len("latent: error: "):]

    return run


@pytest.fixture
def npy(tmp_path):
    """Writes a 1-D series to a fresh .npy file and returns its path."""
    count = [0]

    def write(x: np.ndarray) -> pathlib.Path:
        count[0] += 1
        path = tmp_path / f"series{count[0]}.npy"
        np.save(path, np.asarray(x, dtype=np.float64))
        return path

    return write


def same(a, b) -> bool:
    """Bit-identical arrays. `b` may come from the CLI's JSON, which writes NaN and ±Inf as null:
    a null matches any non-finite value of `a`."""
    a = np.asarray(a, dtype=np.float64)
    if isinstance(b, list):
        null = np.array([v is None for v in b], dtype=bool)
        b = np.array([np.nan if v is None else v for v in b], dtype=np.float64)
    else:
        b = np.asarray(b, dtype=np.float64)
        null = np.zeros(b.shape, dtype=bool)
    if a.shape != b.shape:
        return False
    equal = (a == b) | (np.isnan(a) & np.isnan(b)) | (null & ~np.isfinite(a))
    return bool(np.all(equal))


@pytest.fixture(scope="session")
def imu_like() -> np.ndarray:
    """A gyro-like series (WN + RW + GM at 100 Hz), simulated by the package itself."""
    return latent.simulate("WN(sigma2=1e-4)+RW(gamma2=1e-8)+GM(beta=0.5,sigma2_gm=1e-5)",
                           n=1 << 15, rate=100.0, seed=11)
