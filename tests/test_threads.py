"""The threaded pressure kernel and the compiled hull loop give the same numbers for any thread count (issue 21).

:func:`rollkit.hydrostatics.pressure._lean_par_py` splits the (run, station) pairs of a call among
numba's threads and sums their contributions afterwards in station order on one thread, so it
must equal the one-thread kernel :func:`~rollkit.hydrostatics.pressure._lean_py` bit for bit, at one
thread and at two; the compiled hull loop (:mod:`rollkit.dynamics.hull_loop`) with either kernel
gives the same trajectories, and both equal the Python reference loop to 1e-10 of each dof's
range. :func:`rollkit.dynamics.hull_loop.threads` keeps one thread under pytest-xdist workers,
``OMP_NUM_THREADS=1`` or ``NUMBA_NUM_THREADS=1``. Without numba (``ROLLKIT_NO_NUMBA=1``) only the
thread policy's answer (1) is checked.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from rollkit import ship as ships
from rollkit.dynamics import hull_loop
from rollkit.hydrostatics import pressure
from rollkit.hydrostatics.pressure import HullPressure, station_wave

SHIP = Path(__file__).resolve().parents[1] / "data" / "c11" / "ship.json"
DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")


@pytest.fixture(scope="module")
def c11():
    return ships.load_ship(SHIP)


def _needs_numba():
    if pressure._lean_par is None or not hull_loop.available():
        pytest.skip("numba not available (ROLLKIT_NO_NUMBA or not installed): no threaded kernel")


def _thread_counts() -> list[int]:
    import numba

    return sorted({1, min(2, numba.config.NUMBA_NUM_THREADS)})


def _case(hp, nb, seed, wave_length_m):
    rng = np.random.default_rng(seed)
    heave = rng.uniform(-1.5, 1.5, nb)
    roll = np.radians(rng.uniform(-45.0, 45.0, nb))
    pitch = hp.pitch0 + np.radians(rng.uniform(-1.0, 1.0, nb))
    k = np.full(nb, 2 * math.pi / wave_length_m)
    X = hp.x[None, :] + rng.uniform(0.0, 300.0, (nb, 1))
    zeta, zx = station_wave(X, 0.0, 0.0, 4.0, k[:, None], rng.uniform(0, 2 * np.pi), 0.0)
    return heave, roll, pitch, np.ascontiguousarray(zeta), np.ascontiguousarray(zx), k


@pytest.mark.parametrize("flags", [
    pressure._USE_EXP | pressure._SURGE | pressure._TILT | pressure._WAVY,
    pressure._USE_EXP | pressure._NONE | pressure._SURGE | pressure._TILT | pressure._WAVY,
    pressure._TILT | pressure._WAVY,
    pressure._TILT,
    pressure._USE_EXP | pressure._WAVY,
])
@pytest.mark.parametrize("nb, wave_length_m", [(1, 262.0), (8, 262.0), (5, 15.0)])
def test_threaded_kernel_equals_one_thread_kernel_bit_for_bit(c11, flags, nb, wave_length_m):
    """Wheeler and unstretched, hydrostatics only, calm, no slope; one run and batches; short waves
    (edges beyond the series switch |c| = 0.5); one and two threads."""
    import numba

    _needs_numba()
    hp = HullPressure(c11)
    args = _case(hp, nb, 7 + nb, wave_length_m)
    consts = (hp._lean_geom, hp._lean_stn, hp._lean_cst, pressure._LEAN_TAB)
    want = np.empty((5, nb))
    total = pressure._lean(*consts, *args, flags, want)
    assert np.isfinite(want).all() and math.isfinite(total)
    before = numba.get_num_threads()
    try:
        for n in _thread_counts():
            numba.set_num_threads(n)
            got = np.full((5, nb), np.nan)
            t = pressure._lean_par(*consts, *args, flags, got, np.empty((nb, pressure._ROW)),
                                   np.empty((nb * hp.n_stations, 5)))
            np.testing.assert_array_equal(got, want, err_msg=f"{n} thread(s)")
            assert t == total
    finally:
        numba.set_num_threads(before)


def test_lean_kernel_equals_numpy_reference(c11):
    """The per-station lean kernel (fused multiply-adds) against :meth:`HullPressure.forces` on the
    NumPy path (``_FAST = False``), per call, to 1e-13 of each component's largest value."""
    _needs_numba()
    hp = HullPressure(c11)
    heave, roll, pitch, zeta, zx, k = _case(hp, 16, 3, 200.0)
    fast = hp.forces_array(heave, roll, pitch, zeta, zx, k, tilt_arm=True)
    old = pressure._FAST
    pressure._FAST = False
    try:
        f = hp.forces(heave, roll, pitch, zeta, zx, k, tilt_arm=True)
    finally:
        pressure._FAST = old
    ref = np.stack([f.fx, f.fz, f.mx, f.my, f.mz])
    scale = np.abs(ref).max(axis=1, keepdims=True)
    np.testing.assert_allclose(fast / scale, ref / scale, rtol=0, atol=1e-13)


@pytest.mark.slow
def test_hull_loop_trajectories_independent_of_threads(c11, monkeypatch):
    """A 6dof batch (memory radiation, per-run waves, one calm run): the compiled loop with the
    one-thread kernel, with the threaded kernel at one and at two threads, all equal bit for bit,
    and equal to the Python reference loop (previous compiled kernel) to 1e-10 of each dof's range."""
    import numba

    from rollkit.dynamics.hull import HullSimulator, RegularWave
    from rollkit.hydrodynamics.retardation import RadiationModel

    _needs_numba()
    rad = RadiationModel.from_ship(c11, 0.0, omega=np.linspace(0.1, 2.0, 40))
    sim = HullSimulator(c11, "6dof", radiation_model=rad)
    waves = [RegularWave(6.0, 262.0), RegularWave(8.0, 210.0, heading_rad=0.3), None]
    kw = dict(waves=waves, duration_s=40.0, roll0_rad=np.radians([2.0, 10.0, 5.0]), analyse=False)
    out = {}
    before = numba.get_num_threads()
    try:
        monkeypatch.setattr(hull_loop, "PARALLEL", False)
        out["serial"] = sim.simulate(**kw)
        monkeypatch.setattr(hull_loop, "PARALLEL", True)
        for n in _thread_counts():
            numba.set_num_threads(n)
            out[n] = sim.simulate(**kw)
    finally:
        numba.set_num_threads(before)
    a = np.stack([out["serial"][d].values for d in DOFS])
    for n in _thread_counts():
        np.testing.assert_array_equal(np.stack([out[n][d].values for d in DOFS]), a, err_msg=f"{n} thread(s)")
    monkeypatch.setattr(pressure, "_LEAN", False)
    sim.compiled = False
    ref = sim.simulate(**kw)
    b = np.stack([ref[d].values for d in DOFS])
    scale = np.maximum(np.abs(b).max(axis=(1, 2), keepdims=True), 1e-300)
    np.testing.assert_allclose(a / scale, b / scale, rtol=0, atol=1e-10)


def test_thread_policy(monkeypatch):
    """One thread for pytest-xdist workers and OMP/NUMBA_NUM_THREADS=1; PARALLEL overrides; 1 without numba."""
    for var in ("PYTEST_XDIST_WORKER", "OMP_NUM_THREADS", "NUMBA_NUM_THREADS"):
        monkeypatch.delenv(var, raising=False)
    monkeypatch.setattr(hull_loop, "PARALLEL", None)
    if not hull_loop.available():
        assert hull_loop.threads() == 1
        return
    import numba
    import os

    free = hull_loop.threads()
    assert 1 <= free <= min(numba.get_num_threads(), len(os.sched_getaffinity(0)))
    for var, value in (("PYTEST_XDIST_WORKER", "gw0"), ("OMP_NUM_THREADS", "1"), ("NUMBA_NUM_THREADS", "1")):
        monkeypatch.setenv(var, value)
        assert hull_loop.threads() == 1, var
        monkeypatch.delenv(var)
    monkeypatch.setattr(hull_loop, "PARALLEL", False)
    assert hull_loop.threads() == 1
    monkeypatch.setattr(hull_loop, "PARALLEL", True)
    assert hull_loop.threads() == numba.get_num_threads()
