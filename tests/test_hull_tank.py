"""The hull-level virtual tank (rollkit.lab.hull_tank) and the restoring changes it hides.

Independent checks: a KG change applied to the GZ tables against the hydrostatics of a ship file
with that KG; the static heel of a heeling arm against the root of GZ(φ) = y_G cos φ; the
instrument's delay and probe offset against their definitions (cross-correlation, k d).
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest

from rollkit.dynamics.hull import RegularWave
from rollkit.dynamics.restoring import RestoringChange
from rollkit.hydrostatics.static import gz_in_waves
from rollkit.lab.hull_cases import IN_MENU, OUT_OF_MENU, draw_hull_case
from rollkit.lab.hull_tank import HullInstrument, HullTank, HullTruth, c11_table2_truth
from rollkit.ship import load_ship

ROOT = Path(__file__).resolve().parents[1]
SHIP = ROOT / "data" / "c11" / "ship.json"


@pytest.fixture(scope="module")
def ship():
    return load_ship(SHIP)


@pytest.fixture(scope="module")
def tank(ship):
    from rollkit.hydrodynamics.retardation import DEFAULT_OMEGA, RadiationModel

    rad = RadiationModel.from_ship(ship, 0.0, omega=np.linspace(DEFAULT_OMEGA[0], DEFAULT_OMEGA[-1], 16))
    return HullTank(ship, rad, gz_options={"heel_step_deg": 2.0, "n_crest": 16})




def _plan(ship):
    lpp = float(ship.lpp_m)
    return [("310", RegularWave(6.0, 1.0 * lpp)), ("313", RegularWave(8.0, 0.8 * lpp))]


def test_kg_change_matches_the_hydrostatics_of_a_ship_with_that_kg(ship):
    heel = np.radians(np.arange(0.0, 50.0, 5.0))
    wave = dict(wave_height_m=6.0, wave_length_m=float(ship.lpp_m), crest_x_m=[0.3 * float(ship.lpp_m)])
    base = gz_in_waves(ship, heel_rad=heel, **wave)["gz"].values.reshape(-1)
    raised = dataclasses.replace(ship, kg_m=float(ship.kg_m) + 0.25)
    truth = gz_in_waves(raised, heel_rad=heel, **wave)["gz"].values.reshape(-1)
    calm = gz_in_waves(ship, heel_rad=heel, crest_x_m=[0.0])["gz"].values.reshape(-1)
    changed = RestoringChange(kg_m=0.25).apply(base[None, :], calm, heel, float(ship.gm_m))[0]
    np.testing.assert_allclose(changed, truth, atol=2e-3)   # m; GZ ~ 0..2 m


def test_restoring_change_parts_are_what_they_say():
    heel = np.radians(np.arange(0.0, 40.0, 10.0))
    gm = 1.0
    calm = gm * np.sin(heel) + 0.5 * np.sin(heel) ** 3        # hardening
    tab = calm[None, :] + np.array([[0.2], [-0.1], [0.0], [0.1]]) * np.sin(heel)   # mean shift 0.05 sin
    mean = tab.mean(axis=0)
    np.testing.assert_allclose(RestoringChange().apply(tab, calm, heel, gm), tab)
    np.testing.assert_allclose(RestoringChange(hardening=-1.0).apply(tab, calm, heel, gm).mean(axis=0),
                               gm * np.sin(heel) + (mean - calm), atol=1e-12)
    np.testing.assert_allclose(RestoringChange(mean_shift=-1.0).apply(tab, calm, heel, gm).mean(axis=0), calm,
                               atol=1e-12)
    flat = RestoringChange(modulation=-1.0).apply(tab, calm, heel, gm)
    np.testing.assert_allclose(flat - flat.mean(axis=0), 0.0, atol=1e-12)
    with pytest.raises(ValueError, match="finite"):
        RestoringChange(kg_m=float("nan"))


def test_heeling_arm_gives_the_static_heel_of_the_calm_gz(tank, ship):
    arm = 0.08
    truth = HullTruth(restoring=RestoringChange(heel_arm_m=arm))
    camp = tank.campaign(truth, HullInstrument(noise_std_rad=0.0), seed=3, tests=_plan(ship)[:1],
                         decay_heels_deg=(6.0,), decay_cycles=12)
    rec = camp.decay_records()[0]
    tail = rec["roll"].values[rec["time"].values > rec["time"].values[-1] - 120.0]
    sim = tank.gz_simulator(HullTruth())
    calm = sim.table(None)[0]
    phi = np.linspace(0.0, 0.2, 4001)
    root = phi[np.argmin(np.abs(np.interp(phi, sim.heel, calm) - arm * np.cos(phi)))]
    assert abs(0.5 * (tail.max() + tail.min()) - root) < math.radians(0.15)


def test_compiled_loop_with_a_heeling_arm_matches_the_numpy_loop(tank):
    from rollkit.dynamics import gz_loop

    if not gz_loop.available():
        pytest.skip("numba not available: only the NumPy loop exists")
    sim = tank.gz_simulator(HullTruth(restoring=RestoringChange(heel_arm_m=0.1, hardening=-0.5)))
    wave = RegularWave(6.0, 262.0)
    a = sim.simulate(wave, duration_s=200.0, roll0_rad=[0.03, -0.05])["roll"].values
    slow = sim.with_restoring(sim.restoring)
    slow.compiled = False
    b = slow.simulate(wave, duration_s=200.0, roll0_rad=[0.03, -0.05])["roll"].values
    np.testing.assert_allclose(a, b, atol=1e-10)


def test_records_carry_the_plan_not_the_truth(tank, ship, tmp_path):
    truth = HullTruth(restoring=RestoringChange(kg_m=0.1), bilge_keel=1.5, label="secret")
    camp = tank.campaign(truth, seed=4, tests=_plan(ship), decay_heels_deg=(8.0, 12.0), run_duration_s=300.0,
                         decay_cycles=4)
    paths = camp.write(tmp_path)
    assert paths["truth"] is None and not (tmp_path / "truth.json").exists()
    text = "".join(p.read_text() for p in paths["runs"] + paths["decay_records"])
    for hidden in ("secret", "bilge_keel", "kg_m", "hardening", "damping_scale"):
        assert hidden not in text
    assert "synthetic: 1" in text and "wave_height_m: 6.0" in text
    camp.write(tmp_path, with_truth=True)
    t = json.loads((tmp_path / "truth.json").read_text())
    assert t["truth"]["restoring"]["kg_m"] == 0.1 and t["truth"]["bilge_keel"] == 1.5


def test_sensor_delay_and_probe_offset_are_what_the_instrument_says(tank, ship):
    plan = _plan(ship)[:1]
    clean = HullInstrument(noise_std_rad=0.0, wave_noise_std_m=0.0)
    ref = tank.campaign(HullTruth(), clean, seed=5, tests=plan, run_duration_s=300.0).runs()[0]
    late = tank.campaign(HullTruth(), dataclasses.replace(clean, sensor_delay_s=1.5, probe_offset_m=20.0), seed=5,
                         tests=plan, run_duration_s=300.0).runs()[0]
    t = ref["time"].values
    lags = np.arange(0, 40) / 10.0
    err = [np.mean((np.interp(t[100:] - lag, t, ref["roll"].values) - late["roll"].values[100:]) ** 2) for lag in lags]
    assert lags[int(np.argmin(err))] == pytest.approx(1.5, abs=0.1)
    from rollkit.core.signals import wave_parameters

    p0 = wave_parameters(t, ref["wave"].values)[2]
    p1 = wave_parameters(t, late["wave"].values)[2]
    k = plan[0][1].k
    assert ((p1 - p0 - k * 20.0 + math.pi) % (2 * math.pi)) - math.pi == pytest.approx(0.0, abs=0.02)


def test_truth_damping_is_ikeda_shaped_not_polynomial(tank):
    d = tank.truth_damping(HullTruth(), 0.27, in_waves=False)
    A = np.radians([2.0, 5.0, 10.0, 20.0, 30.0])
    nu = d.nu_e(A, 0.27)
    rest, bk, _i = tank.ikeda_components(0.27)
    from rollkit.lab.hull_tank import _AMPLITUDES

    np.testing.assert_allclose(nu, np.interp(A, _AMPLITUDES, rest + bk), rtol=1e-6)
    bigger = tank.truth_damping(HullTruth(large_amplitude=2.0, large_from_rad=math.radians(15.0)), 0.27,
                                in_waves=False).nu_e(A, 0.27)
    np.testing.assert_allclose(bigger[:3], nu[:3], rtol=1e-6)      # unchanged up to 15 deg
    assert bigger[3] == pytest.approx(nu[3] * (1 + 2.0 * (20 / 15 - 1)), rel=1e-3)


def test_cases_cover_the_menu_two_effects_and_none():
    kinds = {draw_hull_case(s)["kind"] for s in range(40)}
    assert kinds == {"none", "two", "in_menu", "out_of_menu"}
    for e in IN_MENU + OUT_OF_MENU:
        case = draw_hull_case(1, e)
        assert case["effects"][0][0] == e and case["truth"].label == e
    two = draw_hull_case(2, "two_effects")
    assert len(two["effects"]) == 2 and two["effects"][0][0] != two["effects"][1][0]
    assert draw_hull_case(3, "none")["truth"].restoring == c11_table2_truth().restoring
    with pytest.raises(ValueError, match="unknown effect"):
        draw_hull_case(1, "gremlins")
