"""The lean pressure kernel of the time loop equals its reference paths (issue 21).

:meth:`HullPressure.forces_array` runs :func:`rollkit.hydrostatics.pressure._lean_py` (compiled;
module switch ``pressure._LEAN``). Compared here, per call, with the compiled kernel it replaced
(``_LEAN = False``: :func:`~rollkit.hydrostatics.pressure._kernel_py`) and with the NumPy
reference (:meth:`HullPressure.forces` with ``_FAST = False``): Wheeler and unstretched, calm
water, hydrostatics only (``smith=False``), without the slope, without the tilted arm, batches
with a wave number per row, short waves (edges on both sides of the series switch ``|c| = 0.5``),
strided pose arrays. Non-finite poses keep their named errors. Without numba (``ROLLKIT_NO_NUMBA=1``)
:meth:`forces_array` is :meth:`forces` and only the NumPy comparisons run. The whole-trajectory
check (6dof rung) is in ``tests/test_fast_paths.py``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from rollkit import ship as ships
from rollkit.hydrostatics import pressure
from rollkit.hydrostatics.pressure import HullPressure, station_wave

SHIP = Path(__file__).resolve().parents[1] / "data" / "c11" / "ship.json"
LEAN = pressure._lean is not None


@pytest.fixture(scope="module")
def hp():
    return HullPressure(ships.load_ship(SHIP))


def _case(hp, nb: int, seed: int, wave_length_m, amplitude_m: float = 4.0):
    rng = np.random.default_rng(seed)
    heave = rng.uniform(-1.5, 1.5, nb)
    roll = np.radians(rng.uniform(-45.0, 45.0, nb))
    pitch = hp.pitch0 + np.radians(rng.uniform(-1.0, 1.0, nb))
    lam = np.broadcast_to(np.asarray(wave_length_m, float), (nb,))
    k = np.ascontiguousarray(2 * np.pi / lam)
    X = hp.x[None, :] + rng.uniform(0.0, 300.0, (nb, 1))
    zeta, zx = station_wave(X, 0.0, 0.0, amplitude_m, k[:, None], rng.uniform(0, 2 * np.pi), 0.0)
    return heave, roll, pitch, np.ascontiguousarray(zeta), np.ascontiguousarray(zx), k


def _paths(hp, monkeypatch, args, kw):
    """forces_array by the lean kernel, by the compiled reference kernel, and forces() on the NumPy path."""
    out = {}
    if LEAN:
        monkeypatch.setattr(pressure, "_LEAN", True)
        out["lean"] = hp.forces_array(*args, **kw)
        monkeypatch.setattr(pressure, "_LEAN", False)
        out["kernel"] = hp.forces_array(*args, **kw)
    monkeypatch.setattr(pressure, "_FAST", False)
    heave, roll, pitch, zeta, zx, k = args
    f = hp.forces(heave, roll, pitch, zeta, zx, 0.0 if k is None else k, **kw)
    out["numpy"] = np.stack([f.fx, f.fz, f.mx, f.my, f.mz])
    return out


def _close(a, b, tol):
    scale = np.maximum(np.abs(b).max(axis=1, keepdims=True), 1.0)
    np.testing.assert_allclose(a / scale, b / scale, rtol=0, atol=tol)


@pytest.mark.parametrize("stretching", ["wheeler", "none"])
@pytest.mark.parametrize("smith", [True, False])
@pytest.mark.parametrize("slope", [True, False])
@pytest.mark.parametrize("tilt_arm", [True, False])
@pytest.mark.parametrize("wave_length", [262.0, 40.0, "mixed"])
def test_lean_kernel_equals_references(hp, monkeypatch, stretching, smith, slope, tilt_arm, wave_length):
    lam = np.array([262.0, 40.0, 120.0, 25.0, 400.0, 60.0]) if wave_length == "mixed" else wave_length
    heave, roll, pitch, zeta, zx, k = _case(hp, 6, 7, lam)
    args = (heave, roll, pitch, zeta, zx if slope else None, k)
    out = _paths(hp, monkeypatch, args, dict(stretching=stretching, smith=smith, tilt_arm=tilt_arm))
    if LEAN:
        _close(out["lean"], out["kernel"], 1e-13)
        _close(out["lean"], out["numpy"], 1e-13)
        assert np.abs(out["lean"][1]).min() > 1e7            # buoyant: the comparison sees forces
        if slope:
            assert np.abs(out["lean"][0]).max() > 0.0      # the surge force is there
        else:
            assert not np.any(out["lean"][[0, 4]])
    else:
        assert pressure._lean is None and not pressure._LEAN


def test_lean_kernel_has_edges_beyond_the_series_switch(hp):
    """The short wave of the comparisons puts wet edges on both sides of |c| = 0.5 (both branches run)."""
    heave, roll, pitch, zeta, zx, k = _case(hp, 6, 7, 25.0)
    ys, zs = hp._ys, hp._zs
    seen = set()
    for b in range(heave.size):
        cp, sp = math.cos(roll[b]), math.sin(roll[b])
        w = hp.level(heave[b], roll[b], pitch[b]) + pitch[b] * hp._xr + zeta[b]
        bm = np.minimum(sp * ys + cp * zs - w[:, None], 0.0)
        c = np.abs(k[b] * np.diff(bm, axis=1))
        seen |= {bool(x) for x in (c[c > 0] >= 0.5)}
    assert seen == {True, False}


@pytest.mark.parametrize("stretching", ["wheeler", "none"])
def test_lean_kernel_calm_and_strided_poses(hp, monkeypatch, stretching):
    heave, roll, pitch, zeta, zx, k = _case(hp, 5, 11, 150.0)
    q = np.zeros((5, 6))
    q[:, 3] = roll
    strided = q[:, 3]                                          # a column: not contiguous
    assert not strided.flags.c_contiguous
    for args in ((heave, strided, pitch, None, None, None), (heave, strided, pitch, zeta, zx, k),
                 (heave, strided, pitch, zeta, None, None)):
        out = _paths(hp, monkeypatch, args, dict(stretching=stretching, tilt_arm=True))
        if LEAN:
            _close(out["lean"], out["kernel"], 1e-13)
            _close(out["lean"], out["numpy"], 1e-13)


@pytest.mark.parametrize("fast", [True, False])
def test_forces_array_non_finite_poses_keep_named_errors(hp, monkeypatch, fast):
    monkeypatch.setattr(pressure, "_LEAN", fast and LEAN)
    heave, roll, pitch, zeta, zx, k = _case(hp, 3, 2, 262.0)
    bad_roll = roll.copy()
    bad_roll[1] = np.nan
    with pytest.raises(ValueError, match="roll_rad"):
        hp.forces_array(heave, bad_roll, pitch, zeta, zx, k)
    bad_zeta = zeta.copy()
    bad_zeta[2, 5] = np.inf
    with pytest.raises(ValueError, match="zeta_m"):
        hp.forces_array(heave, roll, pitch, bad_zeta, zx, k)
    bad_heave = heave.copy()
    bad_heave[0] = np.nan
    with pytest.raises(ValueError, match="heave"):
        hp.forces_array(bad_heave, roll, pitch)
