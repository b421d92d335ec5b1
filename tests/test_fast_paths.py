"""The time-stepping fast paths equal the reference code they stand in for.

* :meth:`HullPressure.forces_array` (no checks, one array) against :meth:`HullPressure.forces`,
  with the wave, Wheeler and unstretched, calm water;
* :func:`ship_station_wave` (compiled) against :func:`station_wave` at the yawed stations;
* :class:`RollDampingBatch` (one vectorised call for a batch of dampers) against each
  damper's own moment — polynomial, Ikeda-tabulated (inside, below and above its grid), a
  non-uniform table, none;
* the ``gz`` rung's compiled loop against its NumPy loop, including a capsize.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from rollkit import ship as ships
from rollkit.damping.models import IkedaDamping, TabulatedDamping
from rollkit.damping.roll import RollDampingBatch, ViscousRollDamping, table_roll_damping
from rollkit.hydrostatics.pressure import HullPressure, ship_station_wave, station_wave

SHIP = Path(__file__).resolve().parents[1] / "data" / "c11" / "ship.json"


@pytest.fixture(scope="module")
def c11():
    return ships.load_ship(SHIP)


@pytest.fixture(scope="module")
def hp(c11):
    return HullPressure(c11)


def _poses(hp, nb=5, seed=3):
    rng = np.random.default_rng(seed)
    heave = rng.uniform(-1.5, 1.5, nb)
    roll = rng.uniform(-0.8, 0.8, nb)
    pitch = hp.pitch0 + rng.uniform(-0.02, 0.02, nb)
    return heave, roll, pitch


@pytest.mark.parametrize("stretching", ["wheeler", "none"])
def test_forces_array_equals_forces_in_waves(hp, stretching):
    heave, roll, pitch = _poses(hp)
    nb = heave.size
    surge, sway, yaw = np.linspace(-3, 3, nb), np.linspace(2, -2, nb), np.linspace(-0.05, 0.05, nb)
    k = np.full(nb, 2 * math.pi / 262.0)
    beta = np.array([0.0, math.pi, 0.3, 2.0, 1.0])
    amp = np.array([3.0, 4.0, 2.0, 0.0, 1.0])
    dx = hp.x - hp.x_ref
    arm = hp.x - hp.lcg
    zeta, zx = ship_station_wave(surge, sway, yaw, dx, arm, 17.0, amp, k * np.cos(beta), k * np.sin(beta),
                                 np.full(nb, 0.48), np.full(nb, 0.7))
    ref = hp.forces(heave, roll, pitch, zeta, zx, k, stretching=stretching, tilt_arm=True)
    fast = hp.forces_array(heave, roll, pitch, zeta, zx, k, stretching=stretching, tilt_arm=True)
    want = np.stack([ref.fx, ref.fz, ref.mx, ref.my, ref.mz])
    scale = np.abs(want).max(axis=1, keepdims=True)
    np.testing.assert_allclose(fast / scale, want / scale, rtol=0, atol=1e-13)
    assert np.abs(want[0]).max() > 0  # the wave rows have a surge force: the test sees it


def test_forces_array_equals_forces_calm(hp):
    heave, roll, pitch = _poses(hp, seed=5)
    ref = hp.forces(heave, roll, pitch, tilt_arm=True)
    fast = hp.forces_array(heave, roll, pitch, tilt_arm=True)
    want = np.stack([ref.fx, ref.fz, ref.mx, ref.my, ref.mz])
    np.testing.assert_allclose(fast, want, rtol=1e-13, atol=1e-6 * np.abs(want).max())


def test_ship_station_wave_equals_station_wave(hp):
    surge, sway, yaw = np.array([1.0, -4.0]), np.array([0.5, 2.0]), np.array([0.03, -0.08])
    k, beta = np.array([0.02, 0.04]), np.array([0.4, 3.0])
    we, ph, amp = np.array([0.3, 0.9]), np.array([0.0, 1.1]), np.array([2.0, 3.5])
    dx, arm = hp.x - hp.x_ref, hp.x - hp.lcg
    zeta, zx = ship_station_wave(surge, sway, yaw, dx, arm, 41.0, amp, k * np.cos(beta), k * np.sin(beta), we, ph)
    X = surge[:, None] + dx[None, :]
    Y = sway[:, None] + arm[None, :] * yaw[:, None]
    z_ref, zx_ref = station_wave(X, Y, 41.0, amp[:, None], k[:, None], beta[:, None], we[:, None], ph[:, None],
                                 yaw[:, None])
    np.testing.assert_allclose(zeta, z_ref, atol=1e-12)
    np.testing.assert_allclose(zx, zx_ref, atol=1e-14)


def _ikeda(omega, scale=1.0):
    amp = np.radians(np.arange(1.0, 61.0, 1.0))
    b44 = scale * 1e8 * (1.0 + 40.0 * amp + 300.0 * amp**2)   # an increasing curve [N m s]
    return ViscousRollDamping("ikeda", 3.2e9, ikeda=IkedaDamping(amp, np.array([omega]), b44[:, None], 3.2e9,
                                                                 frequency=omega), frequency=omega, label="ikeda")


def test_roll_damping_batch_equals_each_moment():
    dampers = [_ikeda(0.25), ViscousRollDamping("polynomial", 3.0e9, 0.001, 0.04, 0.2), _ikeda(0.3, 2.0),
               ViscousRollDamping(), table_roll_damping(np.radians([0.0, 10.0, 30.0]), np.array([1e-3, 2e-3, 2.5e-3]),
                                                        0.27, 3.1e9, label="table")]
    batch = RollDampingBatch(dampers)
    # inside, below (0.3 deg) and above (80 deg) the Ikeda grid, negative rates
    for phi, dphi in ((np.radians([5, 12, 30, 8, 20]), np.array([0.02, -0.05, 0.1, 0.3, -0.04])),
                      (np.radians([0.3, 0.1, 80, 0, 45]), np.array([-0.001, 0.0005, -0.4, 0.0, 0.2]))):
        want = np.array([d.moment(phi[i:i + 1], dphi[i:i + 1])[0] for i, d in enumerate(dampers)])
        np.testing.assert_allclose(batch.moment(phi, dphi), want, rtol=1e-12, atol=1e-9)
    assert batch.compiled_parameters() is None   # the non-uniform table is not compiled
    # uniform tables on different grids (Ikeda's 1-60 deg by 1, a decay table 0-60 by 0.5) stay fast
    mixed = RollDampingBatch([dampers[0], table_roll_damping(np.radians(np.arange(0.0, 60.5, 0.5)),
                                                             1e-3 + 0.01 * np.radians(np.arange(0.0, 60.5, 0.5)),
                                                             0.27, 3.1e9, label="t2")])
    assert mixed.compiled_parameters() is not None
    phi2, dphi2 = np.radians([12.0, 33.3]), np.array([0.05, -0.2])
    want = np.array([d.moment(phi2[i:i + 1], dphi2[i:i + 1])[0] for i, d in enumerate(mixed.dampers)])
    np.testing.assert_allclose(mixed.moment(phi2, dphi2), want, rtol=1e-12)


def test_roll_damping_batch_uniform_rows_compiled_and_numpy_agree():
    dampers = [_ikeda(0.25), _ikeda(0.24, 0.5), ViscousRollDamping("polynomial", 3.0e9, 0.002, 0.0, 0.1)]
    batch = RollDampingBatch(dampers)
    params = batch.compiled_parameters()
    assert params is not None and list(params["kind"]) == [2, 2, 1]
    phi, dphi = np.radians([3.0, 70.0, 10.0]), np.array([0.01, -0.3, 0.05])
    want = np.array([d.moment(phi[i:i + 1], dphi[i:i + 1])[0] for i, d in enumerate(dampers)])
    np.testing.assert_allclose(batch.moment(phi, dphi), want, rtol=1e-12)
    np.testing.assert_allclose(batch._curve(np.radians([3.0, 70.0])),
                               [dampers[0].nu_e(math.radians(3.0), 0.25).item(),
                                dampers[1].nu_e(math.radians(70.0), 0.24).item()], rtol=1e-12)
    # every row tabulated: the compiled moment (with numba) or the NumPy one
    tab_only = RollDampingBatch(dampers[:2])
    want2 = np.array([d.moment(phi[i:i + 1], dphi[i:i + 1])[0] for i, d in enumerate(dampers[:2])])
    np.testing.assert_allclose(tab_only.moment(phi[:2], dphi[:2]), want2, rtol=1e-12)


def test_table_roll_damping_rejects_negative_values():
    with pytest.raises(ValueError, match="must be >= 0"):
        table_roll_damping(np.array([0.0, 0.1]), np.array([1e-3, -1e-4]), 0.27, 3e9, label="x")


@pytest.mark.slow
def test_gz_compiled_loop_equals_numpy_loop(c11):
    from rollkit.dynamics import gz_loop
    from rollkit.dynamics.hull import GZSimulator, RegularWave
    from rollkit.hydrodynamics.retardation import RadiationModel

    if not gz_loop.available():
        pytest.skip("numba not available (ROLLKIT_NO_NUMBA or not installed): only the NumPy loop exists")
    rad = RadiationModel.from_ship(c11, 0.0, omega=np.linspace(0.1, 2.0, 40))
    wave = RegularWave(8.0, 262.0)
    dampers = [_ikeda(0.24), ViscousRollDamping("polynomial", 3.0e9, 0.001, 0.0, 0.0), ViscousRollDamping(),
               table_roll_damping(np.radians(np.arange(0.0, 60.5, 0.5)), 0.002 + 0.01 * np.radians(np.arange(0.0, 60.5, 0.5)),
                                  0.24, 3.1e9, label="t")]
    g = GZSimulator(c11, radiation_model=rad, heel_step_deg=2.0, n_crest=24, capsize_angle_rad=math.radians(40))
    out = []
    for compiled in (True, False):
        g.compiled = compiled
        r = g.simulate(wave, duration_s=400.0, roll0_rad=np.radians([10.0, 2.0, 39.0, 12.0]), roll_damping=dampers,
                       sample_dt_s=0.5)
        out.append(r)
    np.testing.assert_allclose(out[0]["roll"].values, out[1]["roll"].values, rtol=0, atol=1e-10)
    np.testing.assert_array_equal(out[0]["capsized"].values, out[1]["capsized"].values)
    np.testing.assert_allclose(out[0]["capsize_time"].values, out[1]["capsize_time"].values, equal_nan=True)


@pytest.mark.slow
def test_6dof_trajectory_lean_pressure_kernel_equals_references(c11, monkeypatch):
    """The 6dof rung's whole trajectory with the lean pressure kernel (``pressure._LEAN``) equals
    those with the compiled kernel it replaced and with the NumPy path, to 1e-10 of each dof's range."""
    from rollkit.dynamics.hull import HullSimulator, RegularWave
    from rollkit.hydrodynamics.retardation import RadiationModel
    from rollkit.hydrostatics import pressure

    if pressure._lean is None:
        pytest.skip("numba not available (ROLLKIT_NO_NUMBA or not installed): forces_array is forces()")
    rad = RadiationModel.from_ship(c11, 0.0, omega=np.linspace(0.1, 2.0, 40))
    sim = HullSimulator(c11, "6dof", radiation_model=rad)
    dofs = ("surge", "sway", "heave", "roll", "pitch", "yaw")
    out = {}
    for name, fast, lean in (("lean", True, True), ("kernel", True, False), ("numpy", False, False)):
        monkeypatch.setattr(pressure, "_FAST", fast)
        monkeypatch.setattr(pressure, "_LEAN", lean)
        r = sim.simulate(RegularWave(6.0, 262.0, heading_rad=0.3), duration_s=200.0, roll0_rad=np.radians([2.0, 15.0]),
                         analyse=False)
        out[name] = np.stack([r[d].values for d in dofs])
    scale = np.abs(out["kernel"]).max(axis=(1, 2), keepdims=True)
    assert np.all(scale[[2, 3, 4], 0, 0] > 0)
    for ref in ("kernel", "numpy"):
        np.testing.assert_allclose(out["lean"] / scale, out[ref] / scale, rtol=0, atol=1e-10, err_msg=ref)


# ---------------------------------------------------------------- the hull rungs' compiled loop
def _hull_both(sim, *args, **kw):
    """The same simulate call with the compiled loop and with the Python loop: (compiled, python) Datasets."""
    out = []
    for compiled in (True, False):
        sim.compiled = compiled
        out.append(sim.simulate(*args, analyse=False, **kw))
    sim.compiled = True
    return out


def _assert_same_trajectory(fast, ref):
    """Whole trajectories equal to 1e-10 of each dof's range; the same capsizes at the same times."""
    dofs = ("surge", "sway", "heave", "roll", "pitch", "yaw")
    a = np.stack([fast[d].values for d in dofs])
    b = np.stack([ref[d].values for d in dofs])
    assert np.isfinite(a).all()
    scale = np.maximum(np.abs(b).max(axis=(1, 2), keepdims=True), 1e-300)
    np.testing.assert_allclose(a / scale, b / scale, rtol=0, atol=1e-10)
    np.testing.assert_array_equal(fast["capsized"].values, ref["capsized"].values)
    np.testing.assert_allclose(fast["capsize_time"].values, ref["capsize_time"].values, equal_nan=True)


@pytest.fixture(scope="module")
def rad_c11(c11):
    from rollkit.hydrodynamics.retardation import RadiationModel

    return RadiationModel.from_ship(c11, 0.0, omega=np.linspace(0.1, 2.0, 40))


def _needs_hull_loop():
    from rollkit.dynamics import hull_loop

    if not hull_loop.available():
        pytest.skip("numba not available (ROLLKIT_NO_NUMBA or not installed): only the Python loop exists")


@pytest.mark.slow
def test_hull_compiled_loop_6dof_memory_wave_batch(c11, rad_c11):
    """6dof, memory radiation, an oblique wave, several runs with their own dampers."""
    from rollkit.dynamics.hull import HullSimulator, RegularWave

    _needs_hull_loop()
    sim = HullSimulator(c11, "6dof", radiation_model=rad_c11)
    dampers = [_ikeda(0.3), ViscousRollDamping("polynomial", 3.0e9, 0.001, 0.04, 0.2), ViscousRollDamping()]
    fast, ref = _hull_both(sim, RegularWave(6.0, 262.0, heading_rad=0.3), duration_s=150.0,
                           roll0_rad=np.radians([2.0, 15.0, 8.0]), heave0_m=[0.0, 0.3, -0.2], roll_damping=dampers)
    _assert_same_trajectory(fast, ref)
    assert np.abs(ref["sway"].values).max() > 0 and np.abs(ref["yaw"].values).max() > 0


@pytest.mark.slow
def test_hull_compiled_loop_6dof_calm_and_per_run_waves(c11, rad_c11):
    """6dof, calm water; and a batch of runs in different waves (one calm, diffraction on) with a ramp."""
    from rollkit.dynamics.hull import HullSimulator, RegularWave

    _needs_hull_loop()
    sim = HullSimulator(c11, "6dof", radiation_model=rad_c11)
    fast, ref = _hull_both(sim, None, duration_s=100.0, roll0_rad=np.radians([10.0, 3.0]), pitch0_rad=0.002)
    _assert_same_trajectory(fast, ref)
    waves = [RegularWave(6.0, 262.0), None, RegularWave(4.0, 150.0, heading_rad=2.0, phase_rad=0.7)]
    fast, ref = _hull_both(sim, waves=waves, duration_s=120.0, roll0_rad=np.radians([5.0, 5.0, 1.0]),
                           ramp_s=30.0, sample_dt_s=0.5)
    _assert_same_trajectory(fast, ref)


@pytest.mark.slow
def test_hull_compiled_loop_3dof_constant_radiation(c11, rad_c11):
    """3dof with constant radiation coefficients, in calm water and in a wave (unstretched, no Smith)."""
    from rollkit.dynamics.hull import HullSimulator, RegularWave

    _needs_hull_loop()
    sim = HullSimulator(c11, "3dof", radiation="constant", radiation_model=rad_c11)
    fast, ref = _hull_both(sim, None, duration_s=150.0, roll0_rad=np.radians([12.0, 4.0]))
    _assert_same_trajectory(fast, ref)
    sim = HullSimulator(c11, "3dof", radiation="constant", radiation_model=rad_c11, stretching="none", smith=False)
    fast, ref = _hull_both(sim, RegularWave(7.0, 200.0, heading_rad=2.8), duration_s=150.0,
                           roll0_rad=np.radians([3.0, 9.0]), roll_damping=[_ikeda(0.3), _ikeda(0.28, 2.0)])
    _assert_same_trajectory(fast, ref)


@pytest.mark.slow
def test_hull_compiled_loop_3dof_memory_heeling_arm_capsize(c11, rad_c11):
    """3dof, memory radiation, a heeling arm; every run capsizes (the output after the last one held)."""
    from rollkit.dynamics.hull import HullSimulator, RegularWave

    _needs_hull_loop()
    sim = HullSimulator(c11, "3dof", radiation_model=rad_c11, capsize_angle_rad=math.radians(25), heel_arm_m=0.5)
    fast, ref = _hull_both(sim, RegularWave(8.0, 150.0, heading_rad=1.4), duration_s=150.0,
                           roll0_rad=np.radians([24.0, 5.0, 20.0]), sample_dt_s=0.5)
    _assert_same_trajectory(fast, ref)
    assert ref["capsized"].values.all()


@pytest.mark.slow
def test_hull_compiled_loop_6dof_some_capsize_heeling_arm(c11, rad_c11):
    """6dof, a heeling arm, a batch where some runs capsize and the others go on."""
    from rollkit.dynamics.hull import HullSimulator, RegularWave

    _needs_hull_loop()
    sim = HullSimulator(c11, "6dof", radiation_model=rad_c11, capsize_angle_rad=math.radians(25), heel_arm_m=0.2)
    fast, ref = _hull_both(sim, RegularWave(8.0, 150.0, heading_rad=1.4), duration_s=120.0,
                           roll0_rad=np.radians([24.5, 2.0, -10.0]))
    _assert_same_trajectory(fast, ref)
    assert ref["capsized"].values.any()


@pytest.mark.slow
def test_hull_compiled_loop_falls_back_and_reports_progress(c11, rad_c11):
    """A damper the compiled loop cannot take (a non-uniform table) runs the Python loop; progress is the same."""
    from rollkit.dynamics.hull import HullSimulator, RegularWave

    _needs_hull_loop()
    sim = HullSimulator(c11, "3dof", radiation_model=rad_c11)
    table = table_roll_damping(np.radians([0.0, 10.0, 30.0]), np.array([1e-3, 2e-3, 2.5e-3]), 0.27, 3.1e9, label="t")
    fast, ref = _hull_both(sim, RegularWave(6.0, 262.0), duration_s=60.0, roll0_rad=np.radians([5.0, 9.0]),
                           roll_damping=[table, _ikeda(0.3)])
    _assert_same_trajectory(fast, ref)
    calls = {}
    for compiled in (True, False):
        sim.compiled = compiled
        seen = []
        sim.simulate(None, duration_s=90.0, roll0_rad=0.1, analyse=False, progress=lambda s, n: seen.append((s, n)))
        calls[compiled] = seen
    sim.compiled = True
    assert calls[True] == calls[False] and len(calls[True]) > 2


@pytest.mark.slow
def test_hull_compiled_loop_hands_a_blow_up_to_the_python_loop(c11, rad_c11, monkeypatch):
    """A step that blows up is not taken by the compiled loop: the Python loop takes it and raises the same error."""
    from rollkit.dynamics import steps
    from rollkit.dynamics.hull import HullSimulator, RegularWave

    _needs_hull_loop()
    monkeypatch.setattr(steps, "check_step", lambda *a, **k: None)   # let a step beyond the limit through
    sim = HullSimulator(c11, "3dof", radiation_model=rad_c11)
    stiff = ViscousRollDamping("polynomial", 1.3 * float(c11.roll_inertia_kg_m2), 3.0, 0.0, 0.0)
    messages = []
    for compiled in (True, False):
        sim.compiled = compiled
        with pytest.raises(steps.NumericalBlowUp) as info:
            sim.simulate(RegularWave(6.0, 262.0), duration_s=300.0, dt_s=1.0, roll0_rad=np.radians([5.0, 10.0]),
                         roll_damping=[stiff, ViscousRollDamping()], analyse=False)
        messages.append(str(info.value))
    sim.compiled = True
    assert messages[0] == messages[1]
