"""The hull rungs' compiled loop in an irregular sea equals the Python loop (issue 22 §4).

:func:`rollkit.dynamics.hull_loop.hull_block` with :func:`~rollkit.dynamics.hull_loop.sea_arguments`
(the station wave from fixed phasors, the multi-exponential sea kernel, per-component
diffraction) against :meth:`HullSimulator.simulate`'s Python loop (``compiled = False``): 6dof
and 3dof, long- and short-crested, at rest and at 10 kn with CourseKeeping, memory and constant
radiation, to 1e-10 of each dof's range; a capsize reported identically; the same capsize time
without numba (``ROLLKIT_NO_NUMBA=1``, the NumPy reference kernels); a blow-up handed back.
Few components and short runs: the point is equality.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from rollkit.core.seas import irregular_sea
from rollkit.core.spectra import jonswap
from rollkit.damping.roll import ViscousRollDamping
from rollkit.dynamics import forces as fm
from rollkit.dynamics import hull_loop
from rollkit.dynamics.hull import HullSimulator
from rollkit.hydrodynamics.retardation import RadiationModel
from rollkit.ship import load_ship

ROOT = Path(__file__).resolve().parents[1]
C11 = ROOT / "data" / "c11" / "ship.json"
KNOTS_10 = 10 * 0.514444
DIFFRACTION_POINTS = 8

pytestmark = pytest.mark.skipif(not hull_loop.available(),
                                reason="numba not available: only the Python loop exists")


@pytest.fixture(scope="module")
def c11():
    return load_ship(C11)


@pytest.fixture(scope="module")
def rads(c11):
    """Radiation models at rest and at 10 kn (a coarse grid: quick, the same for both loops)."""
    omega = np.linspace(0.1, 2.0, 30)
    return {0.0: RadiationModel.from_ship(c11, 0.0, omega=omega),
            KNOTS_10: RadiationModel.from_ship(c11, KNOTS_10, omega=omega)}


@pytest.fixture(autouse=True)
def _coarse_diffraction(monkeypatch):
    """A coarse strip-theory grid for the seas' diffraction (quick; the same in both loops)."""
    from rollkit.dynamics import hull

    monkeypatch.setattr(hull, "SEA_DIFFRACTION_POINTS", DIFFRACTION_POINTS)


def _both(sim, *args, **kw):
    """The same simulate call with the compiled loop and with the Python loop; the compiled one must run."""
    out = []
    for compiled in (True, False):
        sim.compiled = compiled
        before = sum(hull_loop.STEPS_RUN.values())
        out.append(sim.simulate(*args, analyse=False, **kw))
        took = sum(hull_loop.STEPS_RUN.values()) - before
        assert (took > 0) == compiled, "the compiled sea loop did not run" if compiled else "compiled steps"
    sim.compiled = True
    return out


def _assert_same(fast, ref, tol=1e-10):
    """Whole trajectories equal to ``tol`` of each dof's range; the same capsizes at the same times."""
    dofs = ("surge", "sway", "heave", "roll", "pitch", "yaw")
    a = np.stack([fast[d].values for d in dofs])
    b = np.stack([ref[d].values for d in dofs])
    assert np.isfinite(a).all()
    scale = np.maximum(np.abs(b).max(axis=(1, 2), keepdims=True), 1e-300)
    np.testing.assert_allclose(a / scale, b / scale, rtol=0, atol=tol)
    np.testing.assert_array_equal(fast["capsized"].values, ref["capsized"].values)
    np.testing.assert_allclose(fast["capsize_time"].values, ref["capsize_time"].values, equal_nan=True)


def _sea(n=24, seed=1, heading=0.0, spreading=None, hs=6.0):
    return irregular_sea(jonswap(hs, 12.0), components=n, seed=seed, heading_rad=heading, spreading_s=spreading)


CASES = [   # rung, radiation, knots, heading, spreading
    ("6dof", "memory", 0, 0.4, None),
    ("6dof", "constant", 0, 1.2, 8.0),
    ("3dof", "memory", 0, math.pi / 2, None),
    ("3dof", "constant", 0, 2.0, 8.0),
    ("6dof", "memory", 10, 2.6, None),
    ("6dof", "constant", 10, 0.3, 8.0),
    ("3dof", "memory", 10, 2.2, 8.0),
]


@pytest.mark.parametrize("rung,radiation,knots,heading,spreading", CASES)
def test_sea_compiled_loop_equals_python_loop(c11, rads, rung, radiation, knots, heading, spreading):
    """Compiled and Python loops in a sea, a batch of two realisations (the second with more components)."""
    speed = KNOTS_10 if knots else 0.0
    forces = fm.standard_forces(radiation) + ([fm.CourseKeeping()] if knots else [])
    sim = HullSimulator(c11, rung, speed_m_s=speed, radiation=radiation, radiation_model=rads[speed],
                        forces=forces)
    seas = [_sea(20, 1, heading, spreading), _sea(26, 2, heading, spreading)]
    fast, ref = _both(sim, waves=seas, duration_s=80.0, roll0_rad=np.radians([3.0, 8.0]), ramp_s=20.0)
    _assert_same(fast, ref)
    assert np.abs(ref["roll"].values).max() > math.radians(1.0)
    if rung == "6dof":
        assert np.abs(ref["yaw"].values).max() > 0 and np.abs(ref["sway"].values).max() > 0


def test_sea_compiled_loop_default_simulator_and_progress(c11, rads):
    """The default force list (with a given damping), one run, sampling and progress as the Python loop's."""
    sim = HullSimulator(c11, "6dof", radiation_model=rads[0.0],
                        roll_damping=ViscousRollDamping("polynomial", float(c11.roll_inertia_kg_m2), 0.003, 0.04, 0.0))
    sea = _sea(30, 5, 0.0)
    calls = []
    for compiled in (True, False):
        sim.compiled = compiled
        seen = []
        calls.append((sim.simulate(sea, duration_s=60.0, analyse=False, sample_dt_s=0.5,
                                   progress=lambda s, n: seen.append((s, n))), seen))
    sim.compiled = True
    _assert_same(calls[0][0], calls[1][0])
    assert calls[0][1] == calls[1][1] and len(calls[0][1]) > 2


def _capsizing(c11, rad, rung="3dof", heel_arm_m=0.6):
    """The C11 with a heeling arm and a low capsize angle (25 deg) for a steep beam sea."""
    return HullSimulator(c11, rung, radiation_model=rad, capsize_angle_rad=math.radians(25), heel_arm_m=heel_arm_m)


CAPSIZE_SEA = dict(n=20, seed=3, heading=math.pi / 2, hs=9.0)
CAPSIZE_ROLL0 = [10.0, 5.0]


def test_sea_capsize_reported_identically(c11, rads):
    """6dof, runs capsize at different times (or one goes on): the same in both loops."""
    sim = _capsizing(c11, rads[0.0], "6dof", 0.45)
    fast, ref = _both(sim, _sea(**CAPSIZE_SEA), duration_s=100.0, roll0_rad=np.radians(CAPSIZE_ROLL0),
                      sample_dt_s=0.5)
    _assert_same(fast, ref)
    assert ref["capsized"].values.any() and np.unique(ref["capsize_time"].values).size == 2


def test_sea_all_runs_capsize(c11, rads):
    """3dof, every run capsizes (the compiled loop stops early; the output after the last one held)."""
    sim = _capsizing(c11, rads[0.0])
    fast, ref = _both(sim, _sea(**CAPSIZE_SEA), duration_s=60.0, roll0_rad=np.radians(CAPSIZE_ROLL0))
    _assert_same(fast, ref)
    assert ref["capsized"].values.all()


_NO_NUMBA_SCRIPT = """
import json, math, sys
import numpy as np
from rollkit.core.seas import irregular_sea
from rollkit.core.spectra import jonswap
from rollkit.dynamics import hull, hull_loop
from rollkit.dynamics.hull import HullSimulator
from rollkit.hydrodynamics.retardation import RadiationModel
from rollkit.ship import load_ship
a = json.loads(sys.argv[1])
assert not hull_loop.available()
hull.SEA_DIFFRACTION_POINTS = a["points"]
c11 = load_ship(a["ship"])
rad = RadiationModel.from_ship(c11, 0.0, omega=np.linspace(0.1, 2.0, 30))
sim = HullSimulator(c11, "3dof", radiation_model=rad, capsize_angle_rad=math.radians(25), heel_arm_m=0.6)
s = a["sea"]
sea = irregular_sea(jonswap(s["hs"], 12.0), components=s["n"], seed=s["seed"], heading_rad=s["heading"])
ds = sim.simulate(sea, duration_s=a["duration"], roll0_rad=np.radians(a["roll0"]), analyse=False)
print(json.dumps({"capsized": ds["capsized"].values.tolist(),
                  "time": [None if math.isnan(t) else t for t in ds["capsize_time"].values.tolist()],
                  "roll": ds["roll"].values[:, -1].tolist()}))
"""


def test_sea_capsize_time_without_numba(c11, rads):
    """The Python path of a process without numba (NumPy reference kernels) capsizes the same runs at the same step."""
    duration = 40.0
    sim = _capsizing(c11, rads[0.0])
    ds = sim.simulate(_sea(**CAPSIZE_SEA), duration_s=duration, roll0_rad=np.radians(CAPSIZE_ROLL0), analyse=False)
    assert ds["capsized"].values.all()
    env = dict(os.environ, ROLLKIT_NO_NUMBA="1")
    arg = json.dumps({"ship": str(C11), "sea": CAPSIZE_SEA, "duration": duration, "roll0": CAPSIZE_ROLL0,
                      "points": DIFFRACTION_POINTS})
    run = subprocess.run([sys.executable, "-c", _NO_NUMBA_SCRIPT, arg], capture_output=True, text=True, env=env,
                         cwd=ROOT, timeout=600)
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout.strip().splitlines()[-1])
    assert out["capsized"] == ds["capsized"].values.tolist()
    want = [None if math.isnan(t) else t for t in ds["capsize_time"].values.tolist()]
    assert out["time"] == pytest.approx(want, rel=0, abs=1e-9)
    scale = np.abs(ds["roll"].values).max()   # the states held at the capsizes
    np.testing.assert_allclose(np.array(out["roll"]) / scale, ds["roll"].values[:, -1] / scale, rtol=0, atol=1e-8)


def test_sea_blow_up_handed_to_the_python_loop(c11, rads, monkeypatch):
    """A step that blows up in a sea is not taken by the compiled loop: the Python loop raises the same error."""
    from rollkit.dynamics import steps

    monkeypatch.setattr(steps, "check_step", lambda *a, **k: None)   # let a step beyond the limit through
    sim = HullSimulator(c11, "3dof", radiation_model=rads[0.0])
    stiff = ViscousRollDamping("polynomial", 1.3 * float(c11.roll_inertia_kg_m2), 3.0, 0.0, 0.0)
    messages = []
    for compiled in (True, False):
        sim.compiled = compiled
        with pytest.raises(steps.NumericalBlowUp) as info:
            sim.simulate(_sea(16, 4, 0.5), duration_s=300.0, dt_s=1.0, roll0_rad=np.radians([5.0, 10.0]),
                         roll_damping=[stiff, ViscousRollDamping()], analyse=False)
        messages.append(str(info.value))
    sim.compiled = True
    assert messages[0] == messages[1]


def test_sea_arguments_match_the_python_station_wave(c11, rads):
    """The compiled station wave (hull_loop._sea_wave) equals _SeaStations.wave, yawed and oblique, ramped."""
    sim = HullSimulator(c11, "6dof", radiation_model=rads[0.0])
    sim.ramp_s = 0.0
    seas = [_sea(18, 1, 1.1, 6.0), _sea(12, 2, 0.0)]
    st = fm._SeaStations(sim, seas, 4)
    dif = fm.Diffraction()
    dif.setup(fm.RunSetup(sim, seas, [sim.roll_damping] * 2, 0.2, 2))
    sw = hull_loop.sea_arguments(st, dif)
    assert sw[9].tolist() == [True, False]
    q = np.zeros((2, 6))
    q[:, 0], q[:, 1], q[:, 5] = [1.5, -3.0], [-0.7, 2.0], [0.04, -0.02]
    nb, ns, nj, nc, nd = 2, st.ns, st.j, sw[2].shape[1], sw[15].size
    ob = (np.empty(nc), np.empty(nc), np.empty(nc), np.empty(nc), np.empty((nd, nc)), np.empty((nd, nc)), np.empty(nc),
          np.empty(nc), np.empty((nj, nc)))
    ws = [np.zeros((nb, ns)), np.zeros((nb, ns)), np.zeros((nb, ns, nj)), np.zeros((nb, ns, nj)), np.empty(ns),
          np.empty(ns), np.empty((nj, ns)), np.empty((nj, ns)), ob]
    st.ramp = lambda t: 0.6
    ref = st.wave(q, 37.0)
    if hull_loop._BLOCK is not None:
        fast = hull_loop._sea_wave
    else:   # pragma: no cover
        pytest.skip("numba not available")
    fast(np.ascontiguousarray(q[:, 0]), np.ascontiguousarray(q[:, 1]), np.ascontiguousarray(q[:, 5]), 37.0, 0.6, sw,
         *ws)
    for a, b in zip(ref, ws[:4]):
        np.testing.assert_allclose(b, a, rtol=0, atol=1e-13 * np.abs(a).max())
