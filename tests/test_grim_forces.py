"""Grim's effective wave on the 6dof rung (rollkit.dynamics.grim_forces, issue 22 §3).

Independent check: for a one-component sea of length Lpp along the hull, Grim's wave *is* the sea,
so the 6dof rung with :class:`GrimFroudeKrylov` must equal the 6dof rung in the same wave given as
a :class:`RegularWave` (the regular-wave kernel and phase convention, another code path: no Grim
fit, no frozen frame) to round-off, at rest and under way, following and head seas. For a real
sea the effective wave differs from the profile, and the runs part.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from rollkit.core.seas import IrregularSea, irregular_sea
from rollkit.core.spectra import jonswap
from rollkit.core.units import KNOT_M_S
from rollkit.damping.roll import ViscousRollDamping
from rollkit.dynamics import forces as fm
from rollkit.dynamics.grim_forces import GrimFroudeKrylov, grim_forces
from rollkit.dynamics.hull import HullSimulator, RegularWave
from rollkit.hydrodynamics.retardation import RadiationModel
from rollkit.ship import load_ship

C11 = Path(__file__).resolve().parents[1] / "data" / "c11" / "ship.json"


@pytest.fixture(scope="module")
def c11():
    return load_ship(C11)


def _damping(ship):
    return ViscousRollDamping("polynomial", float(ship.roll_inertia_kg_m2), 0.003, 0.04, 0.0)


def _no_diffraction(pressure):
    # the sea's diffraction is interpolated from a grid, the regular wave's computed directly:
    # leave it out of both so that only the pressure's wave differs
    return [pressure, fm.RollDamping(), fm.Radiation("memory"), fm.StationKeeping(), fm.CourseKeeping()]


@pytest.mark.parametrize("heading, speed_kn", [(0.0, 0.0), (math.pi, 0.0), (math.pi, 10.0)])
def test_grim_wave_of_a_one_component_sea_is_that_regular_wave(c11, heading, speed_kn):
    speed = speed_kn * KNOT_M_S
    rad = RadiationModel.from_ship(c11, speed)
    lam = c11.lpp_m
    k = 2 * math.pi / lam
    sea = IrregularSea(np.array([3.0]), np.array([math.sqrt(9.81 * k)]), np.array([heading]), np.array([0.7]))
    wave = RegularWave(6.0, lam, heading_rad=heading, phase_rad=0.7)
    kw = dict(speed_m_s=speed, radiation_model=rad, roll_damping=_damping(c11))
    grim = HullSimulator(c11, "6dof", forces=_no_diffraction(GrimFroudeKrylov()), **kw)
    ref = HullSimulator(c11, "6dof", forces=_no_diffraction(fm.HydrostaticFroudeKrylov()), **kw)
    ramp = 2 * 2 * math.pi / abs(wave.encounter_frequency(speed))   # the regular wave's default ramp
    a = grim.simulate(sea, duration_s=150.0, dt_s=0.1, roll0_rad=0.1, analyse=False, ramp_s=ramp)
    b = ref.simulate(wave, duration_s=150.0, dt_s=0.1, roll0_rad=0.1, analyse=False, ramp_s=ramp)
    for dof in ("heave", "roll", "pitch", "sway", "yaw"):
        x, y = a[dof].values[0], b[dof].values[0]
        scale = max(float(np.ptp(y)), 1e-9)
        assert float(np.abs(x - y).max()) <= 1e-9 * scale, dof
    assert "Grim" in a.attrs["forces"]


def test_grim_wave_of_a_real_sea_parts_from_the_sea_and_is_refused_without_one(c11):
    rad = RadiationModel.from_ship(c11, 0.0)
    sea = irregular_sea(jonswap(8.0, 12.0), components=60, seed=2)
    models = grim_forces("memory")
    assert isinstance(models[0], GrimFroudeKrylov)
    assert [type(m) for m in models[1:]] == [type(m) for m in fm.standard_forces()[1:]]
    grim = HullSimulator(c11, "6dof", radiation_model=rad, forces=models)
    full = HullSimulator(c11, "6dof", radiation_model=rad)
    a = grim.simulate(sea, duration_s=200.0, analyse=False)
    b = full.simulate(sea, duration_s=200.0, analyse=False)
    # heave follows the whole profile, Grim's single wave only its Lpp part: they differ, but not wildly
    ha, hb = np.std(a["heave"].values[0]), np.std(b["heave"].values[0])
    assert 0.3 < ha / hb < 3.0
    assert float(np.abs(a["heave"].values[0] - b["heave"].values[0]).max()) > 1e-3
    with pytest.raises(ValueError, match="needs an irregular sea"):
        grim.simulate(RegularWave(6.0, 262.0), duration_s=10.0)
    with pytest.raises(ValueError, match="length_m must be > 0"):
        GrimFroudeKrylov(length_m=-1.0)


def test_sea_state_runs_the_grim_hull_rung_and_calm_water_is_the_hydrostatics(c11):
    """``6dof-grim`` in :func:`rollkit.lab.sea_state.sea_state` (the separation rung of compare_rungs);
    in calm water GrimFroudeKrylov is the standard pressure model (a free decay for decay damping)."""
    from rollkit.lab.sea_state import SeaSpec, sea_state, spectrum_for

    rad = RadiationModel.from_ship(c11, 0.0)
    ds = sea_state(c11, spectrum_for("jonswap", 6.0, 12.0, 3.3), realisations=1, scheduler="synchronous",
                   spec=SeaSpec(rung="6dof-grim", duration_s=400.0, components=20, settle_s=100.0),
                   radiation_model=rad)
    assert "Grim" in ds.attrs["rung_detail"] and ds.attrs["run_rung"] == "6dof-grim"
    assert 0 < float(ds["roll_std"].values[0]) < math.radians(30.0)
    a = HullSimulator(c11, "6dof", radiation_model=rad, forces=grim_forces()).simulate(None, duration_s=100.0,
                                                                                        analyse=False)
    b = HullSimulator(c11, "6dof", radiation_model=rad).simulate(None, duration_s=100.0, analyse=False)
    scale = float(np.ptp(b["roll"].values))
    assert float(np.abs(a["roll"].values - b["roll"].values).max()) <= 1e-9 * scale
