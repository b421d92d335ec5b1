"""The diagnosis loop on the hull (rollkit.analysis.hull_diagnosis): a reduced hull case.

The truths come from the virtual tank (rollkit.lab.hull_tank): Ikeda-shaped damping (the
analysis fits a polynomial to the decays), sensor noise, a random initial roll and wave phase,
and one hidden effect. The full confusion matrix (≥ 100 cases, other seeds) is
``scripts/hull_confusion.py``; these tests cover what a change must not break.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest
from helpers import reduced_c11

from rollkit.analysis import hull_diagnosis as hd
from rollkit.dynamics.restoring import RestoringChange
from rollkit.lab.hull_tank import HullInstrument, HullTruth

ROOT = Path(__file__).resolve().parents[1]
SHIP = ROOT / "data" / "c11" / "ship.json"
pytestmark = pytest.mark.slow
FEW = ["kg", "sensor_delay", "damping_large_amplitude", "gz_shape", "static_heel"]


@pytest.fixture(scope="module")
def setup():
    return reduced_c11([("309", 6.0, 0.8), ("310", 6.0, 1.0), ("313", 8.0, 0.8), ("311", 6.0, 1.2)])


def _diagnose(setup, truth, instrument=None, seed=11, candidates=FEW, **kw):
    ship, rad, tank, plan = setup
    camp = tank.campaign(truth, instrument or HullInstrument(), seed=seed, tests=plan, run_duration_s=900.0)
    dec, runs = camp.decay_records(), camp.runs()
    model = hd.HullModel(ship, rad, dec, gz=tank.base_simulator)
    return hd.diagnose_hull(ship, dec, runs, model=model, candidates=candidates, duration_s=900.0, **kw), camp


def test_a_kg_change_is_named_sized_and_gains_on_held_out_runs(setup):
    res, camp = _diagnose(setup, HullTruth(restoring=RestoringChange(kg_m=0.15)))
    assert res.cause == "kg"
    assert res.parameters["kg_m"] == pytest.approx(0.15, abs=0.04)
    assert res.gain["ratio"] > 2.0
    ev = {e["cause"]: e for e in res.evidence}
    assert ev["kg"]["score"] > hd.EVIDENCE_THRESHOLD
    assert ev["kg"]["score"] == max(e["score"] for e in res.evidence)
    d = res.to_dict()
    json.dumps(d, allow_nan=True)
    assert set(d) >= {"cause", "parameters", "evidence", "gain", "runs", "rung", "wall_s"}
    assert set(d["gain"]) >= {"ratio", "baseline_rms_deg", "extended_rms_deg", "onset_gain", "phase_gain"}
    assert set(d["runs"][0]) >= {"file", "measured_deg", "baseline_deg", "extended_deg", "baseline_capsized", "settled",
                                 "measured_onset_s", "baseline_onset_s", "measured_phase_deg", "baseline_phase_deg"}
    assert abs(d["runs"][0]["measured_mean_deg"]) < 0.5 and abs(d["runs"][0]["baseline_mean_deg"]) < 0.5
    assert {e["n_params"] for e in d["evidence"]} == {1}


def test_a_sensor_delay_is_named_from_the_phases(setup):
    res, _ = _diagnose(setup, HullTruth(), seed=12, instrument=HullInstrument(sensor_delay_s=2.0), loo=False)
    assert res.cause == "sensor_delay"
    assert res.parameters["delay_s"] == pytest.approx(2.0, abs=0.4)


def test_a_case_without_an_effect_names_nothing(setup):
    res, _ = _diagnose(setup, HullTruth(damping_scale=1.1), seed=13, loo=False)
    assert res.cause == "none", res.evidence[:2]
    assert res.gain is None and res.best_candidate is not None   # no extension, so nothing to gain


def test_a_cause_outside_the_candidates_is_not_forced_onto_them(setup):
    # a static heel with only damping candidates on the menu: the means stay off -> unexplained
    res, _ = _diagnose(setup, HullTruth(restoring=RestoringChange(heel_arm_m=0.12)), seed=14,
                       candidates=["damping_large_amplitude", "sensor_delay"], loo=False)
    assert res.cause == "unexplained"
    # the common mean heel is far beyond a sensor's zero offset: it stays in what remains
    assert any(r["observable"] in ("mean", "decay_offset", "roll_offset") for r in res.remaining)


def test_amplitude_only_runs_table2_style(setup):
    ship, rad, tank, plan = setup
    camp = tank.campaign(HullTruth(restoring=RestoringChange(kg_m=0.15)), seed=15, tests=plan, run_duration_s=900.0)
    amps = camp.true_amplitudes()
    runs = hd.amplitude_runs(amps, [w for _n, w in plan], sigma_rad=math.radians(1.0), names=[n for n, _ in plan])
    model = hd.HullModel(ship, rad, camp.decay_records(), gz=tank.base_simulator)
    res = hd.diagnose_hull(ship, camp.decay_records(), runs, model=model, candidates=["kg", "damping_large_amplitude"],
                           duration_s=900.0)
    assert res.evidence[0]["cause"] == "kg"
    assert res.to_dict()["runs"][0]["measured_deg"] == pytest.approx(math.degrees(amps[0]))


def test_bad_runs_are_refused_with_the_file_named(setup):
    ship, rad, tank, plan = setup
    camp = tank.campaign(HullTruth(), seed=16, tests=plan[:1], run_duration_s=300.0)
    run = camp.runs()[0]
    run.attrs["source_file"] = "run309.csv"
    with pytest.raises(ValueError, match="run309.csv.*zero-speed"):
        hd.read_run(run.assign_attrs(speed_kn=5.0), 0.0)
    with pytest.raises(ValueError, match="run309.csv: the probe's wave"):
        hd.read_run(run.assign_attrs(wave_height_m=3.0), 0.0)
    with pytest.raises(ValueError, match="unknown candidate"):
        hd.diagnose_hull(ship, camp.decay_records(), [run], model=hd.HullModel(ship, rad, camp.decay_records(),
                                                                                gz=tank.base_simulator), candidates=["gremlins"])


def test_cli_diagnose_on_the_hull(setup, tmp_path, shared_cache_dir):
    ship, rad, tank, plan = setup
    camp = tank.campaign(HullTruth(restoring=RestoringChange(kg_m=0.15)), seed=17, tests=plan[:2], run_duration_s=600.0)
    paths = camp.write(tmp_path / "case")
    env = {**os.environ, "ROLLKIT_CACHE_DIR": str(shared_cache_dir)}
    cmd = [sys.executable, "-m", "rollkit", "diagnose", "--ship", str(SHIP), "--decay", *map(str, paths["decay_records"]),
           "--runs", *map(str, paths["runs"]), "--candidates", "kg,sensor_delay", "--json"]
    out = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=900)
    assert out.returncode == 0, out.stderr
    d = json.loads(out.stdout)
    assert d["cause"] == "kg" and d["rung"] == "gz"
    assert d["parameters"]["kg_m"] == pytest.approx(0.15, abs=0.05)
    assert [r["file"].endswith(f"run{n}.csv") for r, (n, _w) in zip(d["runs"], plan)] == [True] * 2
    both = subprocess.run([*cmd[:4], "--model", "m.json", *cmd[4:]], capture_output=True, text=True, env=env)
    assert both.returncode == 2 and both.stderr.startswith("rollkit: error:") and "not both" in both.stderr


def test_form_candidates_reach_every_rung_and_share_the_gz_tables(setup):
    import numpy as np

    from rollkit.ship import ship_with_form

    ship, rad, tank, plan = setup
    model = hd.HullModel(ship, rad, roll_damping="ikeda", gz=tank.base_simulator)
    v = hd.combined(hd.variant_for("flare", 0.5), hd.variant_for("kxx", 0.1))
    assert (v.flare, v.kxx_rel, v.bilge) == (0.5, 0.1, 0.0) and v.ship_expressible
    assert hd.variant_for("bilge", -0.2).bilge == -0.2
    gz = model.simulator("gz", None, 0.0, 0.5, 0.0)
    assert gz is tank.base_simulator.with_form(0.5)   # kept on the shared gz simulator
    np.testing.assert_array_equal(gz.ship.hull.y, ship_with_form(ship, flare=0.5).hull.y)
    kxx = model.simulator("gz", None, 0.1, 0.5, 0.0)
    assert kxx.ship.kxx_m == pytest.approx(ship.kxx_m * 1.1) and kxx.ship.hull is gz.ship.hull
    hull3 = model.simulator("3dof", None, 0.0, 1.0, 0.3)
    formed = ship_with_form(ship, bilge=0.3)
    assert hull3.ship.draft_m == pytest.approx(formed.draft_m) and hull3.ship.gm_m == pytest.approx(ship.gm_m, abs=1e-6)
    ds = hull3.simulate(None, duration_s=60.0, roll0_rad=np.array([math.radians(5.0)]), analyse=False)
    assert np.all(np.isfinite(ds["roll"].values)) and abs(float(ds["roll"].values[0, -1])) < math.radians(6.0)
