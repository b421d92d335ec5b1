"""The fast radiation-model build equals the reference (issue 21).

:class:`rollkit.hydrodynamics.retardation.RadiationModel` builds its kernels and A∞ with lean
transforms when ``retardation._FAST`` is set (only the real or imaginary part of the Filon
weights, distinct non-zero matrix elements only, the weights by a compiled loop when numba is
available); the reference builds the whole complex weight matrix. Compared here, to 1e-10 of
each element's largest magnitude:

* the weights themselves on uniform and geometric grids (many width classes, the rotation's
  restarts), real and imaginary parts;
* whole models from the C11's strip coefficients at zero and forward speed (A, B over
  frequency, A∞, B∞, C∞, K(t), K_x(t), the lag weights of the simulator);
* a 6dof trajectory of the hull rung fed by either model;
* the same model comparison in a subprocess with ``ROLLKIT_NO_NUMBA=1`` (NumPy weights).

Timing is not tested here (``benchmarks/bench_radiation_fast.py``).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

import rollkit.hydrodynamics.retardation as ret
from rollkit.ship import load_ship

C11 = Path(__file__).resolve().parents[1] / "data" / "c11" / "ship.json"
RTOL = 1e-10
KEYS = ("added_mass", "damping", "added_mass0", "damping0", "a_inf", "a_inf_strip", "b_inf", "c_inf",
        "kernel", "displacement_kernel")


def _scaled_max(got: np.ndarray, want: np.ndarray) -> float:
    """Largest difference relative to each element's largest magnitude (over the first axis of stacks)."""
    scale = np.abs(want).max(axis=0) if want.ndim == 3 else np.abs(want)
    scale = np.where(scale > 0, scale, 1.0)
    return float(np.max(np.abs(got - want) / scale))


@pytest.fixture(scope="module")
def c11():
    return load_ship(C11)


@pytest.fixture(scope="module")
def strip_c11(c11):
    from rollkit.hydrodynamics.strip.ship import ship_coefficients

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return ship_coefficients(c11, np.linspace(0.05, 4.0, 60), 0.0)


def _offset(ship):
    return (ship.lcg - ship.lpp_m / 2, 0.0, ship.zg_m)


def _both(monkeypatch, build):
    out = {}
    for fast in (True, False):
        monkeypatch.setattr(ret, "_FAST", fast)
        out[fast] = build()
    return out[True], out[False]


@pytest.mark.parametrize("grid", ["uniform", "geometric"])
def test_filon_parts_equal_the_complex_weights(grid):
    if grid == "uniform":
        nodes = np.concatenate([np.linspace(0.0, 0.05, 9)[:-1], np.linspace(0.05, 4.0, 637),
                                4.0 * 1.04 ** np.arange(1, 101)])
        t = np.arange(0.0, 60.0 + 0.01, 0.02)
    else:
        nodes = np.concatenate([[0.0], np.geomspace(0.01, 30.0, 120)])
        t = np.concatenate([[0.0], np.geomspace(1e-3, 80.0, 400)])
    W = ret._filon(nodes, t)
    Wr, Wi = ret._filon_parts(nodes, t, real=True, imag=True)
    scale = np.abs(W).max()
    np.testing.assert_allclose(Wr, W.real, rtol=0, atol=1e-13 * scale)
    np.testing.assert_allclose(Wi, W.imag, rtol=0, atol=1e-13 * scale)
    only_r, none_i = ret._filon_parts(nodes, t)
    assert none_i is None and np.array_equal(only_r, Wr)


def test_contract_uses_distinct_columns_only():
    rng = np.random.default_rng(4)
    W = rng.normal(size=(7, 30))
    v = np.zeros((30, 6, 6))
    v[:, 1, 1] = rng.normal(size=30)
    v[:, 2, 4] = v[:, 4, 2] = rng.normal(size=30)
    got = ret._contract(W, v)
    want = np.tensordot(W, v, axes=(1, 0))
    np.testing.assert_allclose(got, want, rtol=1e-14, atol=1e-14 * np.abs(want).max())
    assert np.array_equal(got[:, 2, 4], got[:, 4, 2]) and not got[:, 0].any()


@pytest.mark.parametrize("speed", [0.0, 4.1])
def test_fast_model_equals_reference(strip_c11, c11, speed, monkeypatch):
    fast, ref = _both(monkeypatch, lambda: ret.RadiationModel.from_strip(strip_c11, speed, _offset(c11),
                                                                         surge_added_mass=1e5))
    for key in KEYS:
        assert _scaled_max(getattr(fast, key), getattr(ref, key)) <= RTOL, key
    np.testing.assert_array_equal(fast.time, ref.time)
    for dt in (0.05, 0.1):
        assert _scaled_max(fast.lag_weights(dt), ref.lag_weights(dt)) <= RTOL
    lags = np.array([0.0, 0.013, 0.7, 3.3, 17.0, 59.9])
    for a, b in zip(fast.retardation(lags), ref.retardation(lags)):
        assert _scaled_max(a, b) <= RTOL
    Af, Bf = fast.frequency_response(np.array([0.3, 0.9, 2.0]))
    Ar, Br = ref.frequency_response(np.array([0.3, 0.9, 2.0]))
    assert _scaled_max(Af, Ar) <= RTOL and _scaled_max(Bf, Br) <= RTOL


@pytest.mark.slow
def test_6dof_trajectory_with_the_fast_model_equals_reference(strip_c11, c11, monkeypatch):
    """The 6dof rung fed by either model: the whole trajectory to 1e-10 of each dof's range."""
    from rollkit.dynamics.hull import HullSimulator, RegularWave

    dofs = ("surge", "sway", "heave", "roll", "pitch", "yaw")
    models = _both(monkeypatch, lambda: ret.RadiationModel.from_strip(strip_c11, 0.0, _offset(c11)))
    out = []
    for rad in models:
        sim = HullSimulator(c11, "6dof", radiation_model=rad)
        r = sim.simulate(RegularWave(6.0, 262.0, heading_rad=0.3), duration_s=150.0,
                         roll0_rad=np.radians([2.0, 15.0]), analyse=False)
        out.append(np.stack([r[d].values for d in dofs]))
    scale = np.maximum(np.abs(out[1]).max(axis=(1, 2), keepdims=True), 1e-300)
    assert np.all(np.isfinite(out[0]))
    np.testing.assert_allclose(out[0] / scale, out[1] / scale, rtol=0, atol=1e-10)


_NO_NUMBA_SCRIPT = r"""
import json, sys, warnings
import numpy as np
import rollkit.hydrodynamics.retardation as ret
from rollkit.hydrodynamics.strip.ship import ship_coefficients
from rollkit.ship import load_ship
assert ret._ROWS is None and ret._FAST
ship = load_ship(sys.argv[1])
with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    ds = ship_coefficients(ship, np.linspace(0.05, 4.0, 30), 0.0)
off = (ship.lcg - ship.lpp_m / 2, 0.0, ship.zg_m)
res = {}
for fast in (True, False):
    ret._FAST = fast
    m = ret.RadiationModel.from_strip(ds, 3.0, off)
    res[str(fast)] = {k: np.asarray(getattr(m, k)).tolist() for k in ("damping", "a_inf", "kernel", "displacement_kernel")}
print(json.dumps(res))
"""


def test_without_numba_the_numpy_weights_give_the_same_model():
    env = dict(os.environ, ROLLKIT_NO_NUMBA="1")
    run = subprocess.run([sys.executable, "-c", _NO_NUMBA_SCRIPT, str(C11)], env=env, capture_output=True,
                         text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    res = json.loads(run.stdout.strip().splitlines()[-1])
    for key, want in res["False"].items():
        assert _scaled_max(np.asarray(res["True"][key]), np.asarray(want)) <= RTOL, key
