"""The hull rungs as composable force models (rollkit.dynamics.forces, issue 22 §1).

The standard list is today's simulator (the compiled loop runs it); any other list runs the
Python loop, which sums the list; an added force changes the answer as physics says it must
(a constant heeling moment heels the ship by M / (Δ g GM) in calm water, from the ship file's GM);
irregular seas reach the stations as the direct sum of their components."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from rollkit.core.seas import IrregularSea, irregular_sea
from rollkit.core.spectra import jonswap
from rollkit.damping.roll import ViscousRollDamping
from rollkit.dynamics import forces as fm
from rollkit.dynamics.hull import HullSimulator, RegularWave
from rollkit.hydrodynamics.retardation import RadiationModel
from rollkit.ship import load_ship

C11 = Path(__file__).resolve().parents[1] / "data" / "c11" / "ship.json"


@pytest.fixture(scope="module")
def c11():
    return load_ship(C11)


@pytest.fixture(scope="module")
def rad(c11):
    return RadiationModel.from_ship(c11, 0.0)


def _damping(ship):
    return ViscousRollDamping("polynomial", float(ship.roll_inertia_kg_m2), 0.003, 0.04, 0.0)


def test_standard_list_is_the_default_and_names_the_run(c11, rad):
    sim = HullSimulator(c11, "6dof", radiation_model=rad)
    assert [type(m) for m in sim.forces] == [fm.HydrostaticFroudeKrylov, fm.Diffraction, fm.RollDamping,
                                             fm.Radiation, fm.StationKeeping]
    ds = sim.simulate(RegularWave(6.0, 262.0), duration_s=30.0, analyse=False)
    assert ds.attrs["forces"].startswith("hydrostatics+froude_krylov, diffraction")


@pytest.mark.parametrize("rung, radiation", [("6dof", "memory"), ("3dof", "constant")])
def test_an_added_zero_force_runs_the_python_loop_with_the_same_result(c11, rad, rung, radiation):
    wave = RegularWave(8.0, 262.0, heading_rad=0.2)
    base = HullSimulator(c11, rung, radiation=radiation, radiation_model=rad, roll_damping=_damping(c11))
    plus = HullSimulator(c11, rung, radiation_model=rad, roll_damping=_damping(c11),
                         forces=fm.standard_forces(radiation) + [fm.ConstantForce(np.zeros(6))])
    a = base.simulate(wave, duration_s=200.0, analyse=False, roll0_rad=0.08)
    b = plus.simulate(wave, duration_s=200.0, analyse=False, roll0_rad=0.08)
    assert plus.radiation == radiation
    for v in ("roll", "heave", "pitch"):
        scale = float(np.abs(a[v]).max())
        assert float(np.abs(a[v] - b[v]).max()) <= 1e-12 * scale, v


def test_constant_heeling_moment_heels_the_ship_to_the_static_gz_balance(c11, rad):
    """A moment M in calm water settles where Δ g GZ(φ) = |M|, GZ from the hydrostatics module
    (free sinkage and trim; another code path than the time-domain pressure kernel)."""
    from rollkit.hydrostatics.static import gz_in_waves

    wg = float(c11.mass_kg) * float(c11.g_m_s2)
    m_x = -wg * float(c11.gm_m) * math.radians(1.0)       # about 1 deg to starboard
    heel = np.radians(np.linspace(0.2, 2.0, 10))
    gz = gz_in_waves(c11, heel_rad=heel, crest_x_m=[0.0])["gz"].values.ravel()
    expected = float(np.interp(abs(m_x) / wg, gz, heel))
    sim = HullSimulator(c11, "3dof", radiation_model=rad, roll_damping=_damping(c11),
                        forces=fm.standard_forces("memory") + [fm.ConstantForce([0, 0, 0, m_x, 0, 0])])
    ds = sim.simulate(None, duration_s=600.0, analyse=False, roll0_rad=0.0)
    settled = ds["roll"][0].values[-400:]
    assert float(np.mean(settled)) == pytest.approx(-expected, rel=0.03)


def test_a_user_force_class_is_summed(c11, rad):
    class RollSpring(fm.ForceModel):
        """An extra linear roll spring: raises the roll frequency by sqrt(1 + k / C44)."""

        name = "roll_spring"

        def __init__(self, k):
            self.k = k

        def force(self, t, q, v, stage):
            out = np.zeros_like(q)
            out[:, 3] = -self.k * q[:, 3]
            return out

    c44 = float(c11.mass_kg) * float(c11.g_m_s2) * float(c11.gm_m)
    free = HullSimulator(c11, "3dof", radiation_model=rad)
    stiff = HullSimulator(c11, "3dof", radiation_model=rad, forces=fm.standard_forces() + [RollSpring(3.0 * c44)])

    def period(sim):
        ds = sim.simulate(None, duration_s=300.0, analyse=False, roll0_rad=0.05)
        r = ds["roll"][0].values
        t = ds["time"].values
        up = np.flatnonzero((r[:-1] < 0) & (r[1:] >= 0))
        return float(np.mean(np.diff(t[up])))

    assert period(free) / period(stiff) == pytest.approx(2.0, rel=0.05)      # sqrt(1 + 3)


def test_bad_force_lists_are_refused(c11, rad):
    with pytest.raises(ValueError, match="force models"):
        HullSimulator(c11, "3dof", radiation_model=rad, forces=[object()])
    with pytest.raises(ValueError, match="2 Radiation models"):
        HullSimulator(c11, "3dof", radiation_model=rad, forces=[fm.Radiation(), fm.Radiation("constant")])
    with pytest.raises(ValueError, match="6 finite"):
        fm.ConstantForce([1.0, 2.0])


@pytest.mark.parametrize("heading", [0.0, math.pi, 0.6])
def test_irregular_sea_at_the_stations_is_the_direct_sum(c11, rad, heading):
    sim = HullSimulator(c11, "6dof", radiation_model=rad)
    sea = irregular_sea(jonswap(8.0, 13.0), components=120, seed=3, heading_rad=heading)
    st = fm._SeaStations(sim, [sea], 4)
    q = np.zeros((1, 6))
    q[0, 0], q[0, 1], q[0, 5] = 3.0, -2.0, 0.02
    zeta, zx, c, d = st.wave(q, 37.0)
    x = q[0, 0] + sim.dx_st
    y = q[0, 1] + sim.arm_st * q[0, 5]
    np.testing.assert_allclose(zeta[0], sea.elevation(x, y, 37.0), atol=1e-12)
    np.testing.assert_allclose(zx[0], sea.slope(x, y, 37.0, yaw_rad=q[0, 5]), atol=1e-12)
    np.testing.assert_allclose(c.sum(axis=2), zeta, atol=1e-12)


def test_one_component_sea_is_the_regular_wave_on_the_6dof_rung(c11, rad):
    """Same wave as a RegularWave and as a one-component IrregularSea: the two pressure kernels and
    diffraction paths agree to the exponential basis' fit (four exponentials about k)."""
    lam = 262.0
    k = 2 * math.pi / lam
    wave = RegularWave(6.0, lam, phase_rad=0.3)
    sea = IrregularSea(np.array([3.0]), np.array([math.sqrt(9.81 * k)]), np.array([0.0]), np.array([0.3]))
    sim = HullSimulator(c11, "6dof", radiation_model=rad, roll_damping=_damping(c11))
    a = sim.simulate(wave, duration_s=240.0, analyse=False, roll0_rad=0.05, ramp_s=30.0)
    b = sim.simulate(sea, duration_s=240.0, analyse=False, roll0_rad=0.05, ramp_s=30.0)
    for v, tol in (("heave", 0.01), ("pitch", 0.01), ("roll", 0.02)):
        scale = float(np.abs(a[v]).max())
        assert float(np.abs(a[v] - b[v]).max()) <= tol * scale, v
    np.testing.assert_allclose(b["wave"].values, a["wave"].values, atol=1e-9)
    # a sea's wave_height is its significant height 4 sqrt(sum a^2 / 2): 2 sqrt(2) a for one component
    assert float(b["wave_height"][0]) == pytest.approx(2.0 * math.sqrt(2.0) * 3.0, rel=1e-12)


def test_course_keeping_holds_the_course_the_bare_hull_loses_at_speed(c11, rad):
    """At 10 kn the bare 6dof hull is directionally unstable (yaw grows without bound, the run
    warns); the CourseKeeping autopilot (linear only: the compiled loop takes it) holds it."""
    from rollkit.core.units import KNOT_M_S
    from rollkit import RollkitWarning

    rad10 = RadiationModel.from_ship(c11, 10 * KNOT_M_S)
    bare = HullSimulator(c11, "6dof", speed_m_s=10 * KNOT_M_S, radiation_model=rad10, forces=fm.standard_forces())
    with pytest.warns(RollkitWarning, match="lost its course"):
        ds = bare.simulate(None, duration_s=300.0, analyse=False)
    assert ds.attrs["course_lost_runs"] == 1
    # the default list under way on 6dof has the autopilot (default_forces); at rest, and on 3dof, it has not
    held = HullSimulator(c11, "6dof", speed_m_s=10 * KNOT_M_S, radiation_model=rad10)
    assert isinstance(held.forces[-1], fm.CourseKeeping)
    assert not any(isinstance(m, fm.CourseKeeping) for m in HullSimulator(c11, "6dof", radiation_model=rad).forces)
    assert not any(isinstance(m, fm.CourseKeeping)
                   for m in HullSimulator(c11, "3dof", speed_m_s=10 * KNOT_M_S, radiation_model=rad10).forces)
    ds = held.simulate(RegularWave(6.0, 262.0, heading_rad=math.pi), duration_s=300.0, analyse=False)
    assert float(np.abs(ds["yaw"]).max()) < math.radians(1.0)
    assert ds.attrs["course_lost_runs"] == 0
    from rollkit.dynamics.hull import _forces_are_standard

    assert _forces_are_standard(held.forces)            # the compiled loop runs it
    with pytest.raises(ValueError, match="period_s"):
        fm.CourseKeeping(period_s=0.0)
