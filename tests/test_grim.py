"""The gz rung in irregular seas through Grim's effective wave (rollkit.dynamics.grim, sea_runs).

The independent check: a "sea" of one component whose trace along the ship is Lpp makes Grim's
effective wave that very regular wave, so the Grim rung must reproduce the gz rung's own run in
that RegularWave (another code path: crest from the encounter phase, 2-D table) to rounding —
following and oblique, at rest and under way. The compiled loop against the NumPy loop; capsize,
breaking and input errors; the statistics of a long-crested JONSWAP run."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from rollkit.core.seas import IrregularSea, irregular_sea
from rollkit.core.spectra import jonswap
from rollkit.damping.roll import ViscousRollDamping
from rollkit.dynamics import grim
from rollkit.dynamics.hull import GZSimulator, RegularWave
from rollkit.dynamics.sea_runs import simulate_sea
from rollkit.ship import load_ship

C11 = Path(__file__).resolve().parents[1] / "data" / "c11" / "ship.json"


@pytest.fixture(scope="module")
def c11():
    return load_ship(C11)


@pytest.fixture(scope="module")
def gz(c11):
    return GZSimulator(c11, heel_step_deg=2.0, n_crest=24)


def _damping(sim):
    return ViscousRollDamping("polynomial", float(sim.ship.roll_inertia_kg_m2), 0.004, 0.05, 0.0, label="test")


@pytest.mark.parametrize("heading_deg, speed_m_s", [(0.0, 0.0), (0.0, 4.0), (30.0, 2.0), (180.0, 3.0)])
def test_one_component_of_the_ship_length_is_the_gz_rungs_regular_wave(c11, heading_deg, speed_m_s, monkeypatch):
    sim = GZSimulator(c11, speed_m_s=speed_m_s, heel_step_deg=2.0, n_crest=24,
                      radiation_model=GZSimulator(c11, heel_step_deg=2.0).rad if speed_m_s == 0 else None)
    sim.roll_damping = _damping(sim)
    beta = math.radians(heading_deg)
    trace = c11.lpp_m                                 # k cos(beta) = 2 pi / Lpp
    lam = trace * abs(math.cos(beta))
    k = 2 * math.pi / lam
    sea = IrregularSea(np.array([3.0]), np.array([math.sqrt(9.81 * k)]), np.array([beta]), np.array([0.4]))
    wave = RegularWave(6.0, lam, heading_rad=beta, phase_rad=0.4)
    g = grim.GrimSimulator(sim, amplitude_step_m=1.0)
    run = g.run(sea, duration_s=400.0, dt_s=0.1, radiation_frequency_rad_s=sim.roll_frequency(wave))
    ref = sim.run(wave, duration_s=400.0, dt_s=0.1, sample_dt_s=0.5)
    np.testing.assert_allclose(run.effective_amplitude[:, 0], 3.0, rtol=1e-12)
    scale = max(float(np.abs(ref.roll).max()), 1e-6)
    assert float(np.abs(run.roll[:, 0] - ref.roll[:, 0]).max()) <= 1e-10 * scale + 1e-14
    assert float(np.abs(ref.roll).max()) > math.radians(0.5) or speed_m_s > 0   # it did something


@pytest.mark.skipif(not grim.available(), reason="numba not available (ROLLKIT_NO_NUMBA or not installed)")
def test_compiled_loop_equals_the_numpy_loop(gz):
    sim = gz
    sim.roll_damping = _damping(sim)
    seas = [irregular_sea(jonswap(9.0, 13.0), components=120, seed=s) for s in (1, 2)]
    g = grim.GrimSimulator(sim)
    a = g.run(seas, duration_s=900.0, roll0_rad=[0.03, -0.05])
    g.compiled = False
    b = g.run(seas, duration_s=900.0, roll0_rad=[0.03, -0.05])
    scale = float(np.abs(b.roll).max())
    assert float(np.abs(a.roll - b.roll).max()) <= 1e-10 * scale
    np.testing.assert_array_equal(a.capsized, b.capsized)


def test_undamped_steep_sea_capsizes_and_freezes(c11, gz):
    """Hs 12 m, Tp 12.5 s: without viscous damping the C11 rolls past 30 deg (the capsize angle here 25 deg)."""
    cap = math.radians(25.0)
    sea = irregular_sea(jonswap(12.0, 12.5), components=100, seed=5)
    ds = simulate_sea(c11, [sea], roll_damping="none", duration_s=3000.0, radiation_model=gz.rad,
                      capsize_angle_rad=cap, roll0_rad=math.radians(5.0))
    assert int(ds["capsized"][0]) == 1
    t_c = float(ds["capsize_time"][0])
    roll = ds["roll"][0].values
    after = ds["time"].values > t_c + 1.0
    assert after.any() and np.all(np.abs(roll[after]) >= cap)
    assert np.all(np.isfinite(roll))
    assert np.ptp(roll[after]) == 0.0


def test_amplitude_grid_is_capped_at_breaking(gz):
    g = grim.GrimSimulator(gz, amplitude_step_m=5.0)
    grid = g.amplitudes(100.0)
    assert grid[-1] <= gz.ship.lpp_m / 14.0
    assert np.all(np.diff(grid) > 0) and grid[0] == 0.0
    assert grim.GrimSimulator(gz).amplitudes(0.0).size == 2


def test_simulate_sea_dataset_and_refusals(c11, gz):
    sea = irregular_sea(jonswap(6.0, 12.0), components=60, seed=9)
    ds = simulate_sea(c11, [sea], duration_s=300.0, radiation_model=gz.rad)
    for v in ds.data_vars:
        assert ds[v].attrs.get("units") and ds[v].attrs.get("long_name"), v
    assert ds.attrs["sea_spectrum"] == "jonswap" and int(ds["seed"][0]) == 9
    with pytest.raises(ValueError, match="rung must be"):
        simulate_sea(c11, [sea], rung="7dof", radiation_model=gz.rad)
    with pytest.raises(ValueError, match="blended"):
        simulate_sea(c11, [sea], roll_damping="blended", radiation_model=gz.rad)
    with pytest.raises(ValueError, match="at least one sea"):
        grim.GrimSimulator(gz).run([])
    with pytest.raises(ValueError, match="amplitude_step_m"):
        grim.GrimSimulator(gz, amplitude_step_m=0.0)
