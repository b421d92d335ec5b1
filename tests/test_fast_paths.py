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
