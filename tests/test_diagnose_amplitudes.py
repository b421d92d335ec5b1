"""``rollkit diagnose --ship --amplitudes`` (amplitude-only measurements) and ``--write-ship`` (issue 20, items 1, 3, 4).

The truth is the virtual tank's ``gz`` rung with the dry roll radius 20 % larger than the ship
file's (``HullTruth(inertia=1.2**2 - 1)``), Ikeda-shaped damping, the reconstructed C11 at the
default table resolution (the CLI's); only its steady amplitudes reach the analysis, as a table
with the columns of ``data/c11/table2.csv``. Six of Table 2's waves (λ/Lpp 0.8–1.2, H 6 and 8 m:
the truth rolls 7–15° there) and three candidates keep the diagnosis to a few seconds.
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

from rollkit.analysis.table2 import TABLE2_CSV, TABLE2_ROWS, read_table2, table2_encounter_periods_s
from rollkit.core.amplitude_table import read_amplitude_table
from rollkit.core.io import RecordError

ROOT = Path(__file__).resolve().parents[1]
SHIP = ROOT / "data" / "c11" / "ship.json"
HEADER = "test,lambda_over_lpp,wave_height_m,wave_length_m,wave_period_s,heading_deg,speed_kn,roll_amplitude_deg"
#: Table 2's tests the truth rolls in (λ/Lpp 0.8, 1.0, 1.2 at H 6 and 8 m)
TESTS = ("309", "310", "311", "313", "314", "315")


def _cli(cache, *args, timeout=600):
    env = {**os.environ, "ROLLKIT_CACHE_DIR": str(cache)}
    return subprocess.run([sys.executable, "-m", "rollkit", *args], capture_output=True, text=True, env=env,
                          timeout=timeout)


# -- Table 2 as data -------------------------------------------------------------------------------

def test_table2_csv_is_the_one_source_and_matches_reading_md():
    ds = read_table2()
    assert TABLE2_CSV.is_file() and ds.attrs["measured"] == 1
    assert ds["test"].values.tolist() == [str(t) for t in range(309, 317)]
    # READING.md's Table 2 (the zeros restored)
    np.testing.assert_allclose(ds["roll_amplitude_deg"].values,
                               [35.79, 35.79, 31.53, 25.96, 35.74, 38.20, 34.70, 26.35], atol=0)
    np.testing.assert_allclose(ds["wave_length"].values, ds["lambda_over_lpp"].values * 262.0, rtol=1e-12)
    assert [r[5] for r in TABLE2_ROWS] == ds["roll_amplitude_deg"].values.tolist()
    # zero speed, following seas: the encounter period is the wave period
    np.testing.assert_allclose(table2_encounter_periods_s(), ds["wave_period"].values, rtol=1e-12)
    from rollkit import lab

    assert not hasattr(lab, "C11_TABLE2")
    assert lab.c11_wave_case().encounter_periods_s == tuple(ds["wave_period"].values.tolist())


def test_amplitude_table_defaults_and_errors(tmp_path):
    p = tmp_path / "t.csv"
    p.write_text("wave_height_m,wave_length_m,roll_amplitude_deg\n6,262,20\n8,262,25\n")
    t = read_amplitude_table(p)
    assert t["test"].values.tolist() == ["1", "2"]
    assert float(t["sigma"][0]) == pytest.approx(math.radians(1.0))
    assert float(t["heading"][1]) == 0.0 and float(t["speed_kn"][1]) == 0.0
    p.write_text("wave_height_m,wave_length_m,roll_amplitude_deg,sigmadeg\n6,262,20,1\n")
    with pytest.raises(RecordError, match="unknown column 'sigmadeg'"):
        read_amplitude_table(p)
    p.write_text("wave_height_m,wave_length_m,roll_amplitude_deg,wave_period_s\n6,262,20,14.0\n")
    with pytest.raises(RecordError, match="row 1 .*'wave_period_s'.*deep-water"):
        read_amplitude_table(p)
    p.write_text("wave_height_m,wave_length_m,roll_amplitude_deg\n6,262,abc\n")
    with pytest.raises(RecordError, match="row 1 \\(line 2\\), column 'roll_amplitude_deg': non-numeric value 'abc'"):
        read_amplitude_table(p)


# -- the command line: bad tables ------------------------------------------------------------------

def _table(path: Path, rows: list[str], header: str = HEADER) -> Path:
    path.write_text(header + "\n" + "\n".join(rows) + "\n")
    return path


GOOD = "309,0.8,6.0,209.6,11.59,0,0,15.0"


@pytest.mark.parametrize("header, rows, message", [
    ("test,wave_height_m,roll_amplitude_deg", ["309,6.0,15.0"], "missing column 'wave_length_m'"),
    (HEADER, ["309,0.8,-6.0,209.6,11.59,0,0,15.0"], "row 1 (line 2, test 309), column 'wave_height_m': -6 (expected a "
                                                     "wave height > 0 m)"),
    (HEADER, [GOOD, "309,1.0,6.0,262.0,12.95,0,0,12.0"], "row 2 (line 3, test 309), column 'test': duplicate test "
                                                          "'309'"),
    (HEADER, [GOOD, "310,1.0,6.0,262.0,12.95,0,6,12.0"], "row 2 (test 310), column 'speed_kn': 6 (the hull diagnosis "
                                                          "takes zero-speed runs only"),
    (HEADER, ["309,0.8,6.0,209.6,11.59,0,0,x"], "column 'roll_amplitude_deg': non-numeric value 'x'"),
])
def test_cli_bad_amplitude_tables_are_one_line_and_exit_2(tmp_path, shared_cache_dir, header, rows, message):
    table = _table(tmp_path / "bad.csv", rows, header)
    out = _cli(shared_cache_dir, "diagnose", "--ship", str(SHIP), "--amplitudes", str(table))
    assert out.returncode == 2, out.stderr
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("rollkit: error:") and message in lines[0], out.stderr
    assert str(table) in lines[0]


def test_cli_flags_without_measurements_or_with_decay_damping_and_no_decays(tmp_path, shared_cache_dir):
    table = _table(tmp_path / "t.csv", [GOOD])
    cases = [(["--ship", str(SHIP)], "give runs in waves (--runs R.csv ...), measured amplitudes"),
             (["--ship", str(SHIP), "--amplitudes", str(table), "--roll-damping", "decay"],
              "--roll-damping decay: needs the decay records"),
             (["--ship", str(SHIP), "--amplitudes", str(table), "--write-ship", str(tmp_path / "out.txt")],
              "--write-ship"),
             (["--model", str(ROOT / "data" / "c11" / "mathieu_model.json"), "--amplitudes", str(table)],
              "--amplitudes is a flag of the hull diagnosis")]
    for args, message in cases:
        out = _cli(shared_cache_dir, "diagnose", *args)
        lines = out.stderr.strip().splitlines()
        assert out.returncode == 2 and len(lines) == 1 and message in lines[0], (args, out.stderr)


# -- the command line: a larger roll radius from amplitudes alone, and the ship it writes -----------

def _simulate_written(cache, ship: Path, test: str, branch: str | None) -> float:
    """``rollkit simulate --ship SHIP --rung gz`` of a Table 2 test, started on the branch the diagnosis
    compared (25° for ``large``, else 2°): its steady amplitude [deg]."""
    row = next(r for r in TABLE2_ROWS if str(r[0]) == test)
    sim = _cli(cache, "simulate", "--ship", str(ship), "--rung", "gz", "--roll-damping", "ikeda",
               "--wave-height-m", str(row[2]), "--wave-length-m", str(row[1] * 262.0), "--duration-s", "1200",
               "--roll0-deg", "25" if branch == "large" else "2", "--json")
    assert sim.returncode == 0, sim.stderr
    return json.loads(sim.stdout)["steady_amplitude_deg"]


@pytest.fixture(scope="module")
def kxx_truth(tmp_path_factory, shared_cache_dir):
    from rollkit.hydrodynamics.cache import cached_radiation_model
    from rollkit.lab.hull_tank import HullTank, HullTruth, table2_waves
    from rollkit.ship import load_ship

    ship = load_ship(SHIP)
    before = os.environ.get("ROLLKIT_CACHE_DIR")
    os.environ["ROLLKIT_CACHE_DIR"] = str(shared_cache_dir)   # the CLI's radiation model, built once
    try:
        rad = cached_radiation_model(ship, SHIP, 0.0)
    finally:
        if before is None:
            del os.environ["ROLLKIT_CACHE_DIR"]
        else:
            os.environ["ROLLKIT_CACHE_DIR"] = before
    tank = HullTank(ship, rad)   # the CLI's table resolution
    plan = [(n, w) for n, w in table2_waves(ship) if n in TESTS]
    camp = tank.campaign(HullTruth(inertia=1.2**2 - 1.0), seed=3, tests=plan, run_duration_s=1200.0,
                         decay_heels_deg=(10.0,))
    amps = np.degrees(camp.true_amplitudes())
    assert np.all(np.isfinite(amps)) and np.all(amps > 5.0), amps
    rows = {str(r[0]): r for r in TABLE2_ROWS}
    lines = [f"{n},{rows[n][1]},{w.height_m},{w.length_m},{rows[n][3]},0,0,{a:.4f}" for (n, w), a in zip(plan, amps)]
    d = tmp_path_factory.mktemp("kxx")
    return _table(d / "amplitudes.csv", lines), dict(zip(TESTS, amps)), d


def test_cli_names_kxx_from_amplitudes_and_the_written_ship_reproduces_the_truth(kxx_truth, shared_cache_dir):
    table, truth, folder = kxx_truth
    out_ship = folder / "sub" / "c11_extended.json"
    res = _cli(shared_cache_dir, "diagnose", "--ship", str(SHIP), "--amplitudes", str(table), "--candidates",
               "kxx,kg,gm_modulation", "--write-ship", str(out_ship), "--json")
    assert res.returncode == 0, res.stderr
    d = json.loads(res.stdout)
    assert d["cause"] == "kxx", d["evidence"]
    assert d["parameters"]["kxx_rel"] == pytest.approx(0.2, rel=0.05)
    assert d["damping"].startswith("ikeda") and d["decay_fit"] == {}
    assert any("damping level is assumed" in line for line in d["not_pinned_down"])
    # the ship file: k_xx scaled, the offsets referenced from the new folder, nothing else changed
    written = json.loads(out_ship.read_text())
    base = json.loads(SHIP.read_text())
    assert written["kxx_m"] == pytest.approx(base["kxx_m"] * (1 + d["parameters"]["kxx_rel"]), rel=1e-6)
    assert (out_ship.parent / written["hull"]).resolve() == (SHIP.parent / base["hull"]).resolve()
    assert "model_changes" not in written and written["kg_m"] == base["kg_m"]
    assert d["write_ship"]["changes"][0]["field"] == "kxx_m"
    # rollkit simulate --ship OUT.json --rung gz reproduces the truth and the diagnosis's fitted runs
    fitted = {r["file"].split(":")[1]: r["fitted_deg"] for r in d["runs"]}
    branch = {r["file"].split(":")[1]: r["extended_branch"] for r in d["runs"]}
    for test in ("309", "311", "314"):
        a = _simulate_written(shared_cache_dir, out_ship, test, branch[test])
        assert a == pytest.approx(truth[test], abs=1.0), (test, a, truth[test])
        assert a == pytest.approx(fitted[test], abs=1.0), (test, a, fitted[test])


def test_cli_write_ship_is_refused_when_nothing_is_named(kxx_truth, shared_cache_dir, tmp_path):
    table, _truth, _folder = kxx_truth
    out_ship = tmp_path / "none.json"
    # sensor_delay alone cannot change amplitudes: the answer is not a ship change
    res = _cli(shared_cache_dir, "diagnose", "--ship", str(SHIP), "--amplitudes", str(table), "--candidates",
               "sensor_delay", "--write-ship", str(out_ship))
    assert res.returncode == 2, res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("rollkit: error: --write-ship: the diagnosis answers"), res.stderr
    assert "cause:" in res.stdout and not out_ship.exists()


# -- a physical cause of the hull's form: the flare above the waterline halved ---------------------

#: the analyst's ship: the committed C11 with the roll radius of 11.43 m (its calm period 26.9 s,
#: the IS Code's estimate), where every Table 2 wave excites parametric roll on the gz rung
KXX_ROLLING_M = 11.43


@pytest.fixture(scope="module")
def flare_truth(tmp_path_factory, shared_cache_dir):
    """Truth: the reconstruction *rebuilt* with the flare angles' tangents halved (rollkit.geometry.c11,
    not the diagnosis's offsets transform), same k_xx and GM; the analyst has the full-flare hull."""
    import dataclasses

    from rollkit.datasets.c11 import c11_variant
    from rollkit.geometry.c11 import BOW_FLARE_DEG, STERN_FLARE_DEG, C11Form
    from rollkit.hydrodynamics.cache import cached_radiation_model
    from rollkit.lab.hull_tank import HullTank, HullTruth, table2_waves
    from rollkit.ship import load_ship

    d = tmp_path_factory.mktemp("flare")
    base = json.loads(SHIP.read_text())
    base.update(kxx_m=KXX_ROLLING_M, hull=str((SHIP.parent / base["hull"]).resolve()))
    analyst = d / "c11_kxx.json"
    analyst.write_text(json.dumps(base))
    ship = load_ship(analyst)
    half = lambda deg: math.degrees(math.atan(0.5 * math.tan(math.radians(deg))))  # noqa: E731
    truth_ship = c11_variant(C11Form(bow_flare_deg=half(BOW_FLARE_DEG), stern_flare_deg=half(STERN_FLARE_DEG)),
                             kxx_m=KXX_ROLLING_M)
    # the same ship below the waterline: same displacement and GM as the analyst's (within the file's rounding)
    assert truth_ship.volume_m3 == pytest.approx(ship.volume_m3, rel=2e-3)
    assert truth_ship.gm_m == pytest.approx(ship.gm_m, abs=0.01)
    truth_ship = dataclasses.replace(truth_ship, kg_m=truth_ship.kg_m + truth_ship.gm_m - ship.gm_m)
    before = os.environ.get("ROLLKIT_CACHE_DIR")
    os.environ["ROLLKIT_CACHE_DIR"] = str(shared_cache_dir)
    try:
        rad = cached_radiation_model(ship, analyst, 0.0)   # below the waterline both hulls are the same
    finally:
        if before is None:
            del os.environ["ROLLKIT_CACHE_DIR"]
        else:
            os.environ["ROLLKIT_CACHE_DIR"] = before
    # every test where the truth rolls (at 309, λ/Lpp 0.8 and H 6 m, it sits on the stability
    # boundary: from 2° it decays, while the transform's f = 0.5 — GZ within 0.01 m of the truth's —
    # already rolls there at 18°; a boundary test pulls any fit, so it is left out here)
    tests = ("310", "311", "312", "313", "314", "315", "316")
    plan = [(n, w) for n, w in table2_waves(ship) if n in tests]
    camp = HullTank(truth_ship, rad).campaign(HullTruth(), seed=4, tests=plan, run_duration_s=1200.0,
                                              decay_heels_deg=(10.0,))
    amps = np.degrees(camp.true_amplitudes())
    assert np.all(np.isfinite(amps)), amps
    rows = {str(r[0]): r for r in TABLE2_ROWS}
    lines = [f"{n},{rows[n][1]},{w.height_m},{w.length_m},{rows[n][3]},0,0,{a:.4f}" for (n, w), a in zip(plan, amps)]
    return _table(d / "amplitudes.csv", lines), analyst, dict(zip(tests, amps)), d


def test_cli_names_a_halved_flare_as_flare_not_kg(flare_truth, shared_cache_dir):
    table, analyst, truth, folder = flare_truth
    out_ship = folder / "c11_flare.json"
    res = _cli(shared_cache_dir, "diagnose", "--ship", str(analyst), "--amplitudes", str(table), "--candidates",
               "flare,kg,kxx", "--write-ship", str(out_ship), "--json", timeout=1200)
    assert res.returncode == 0, res.stderr
    d = json.loads(res.stdout)
    assert d["cause"] == "flare", d["evidence"]
    scores = {e["cause"]: e["score"] for e in d["evidence"]}
    # flare explains best; amplitudes alone separate it from KG and k_xx only weakly (scores within
    # a few points: the JSON's not_pinned_down says so), so the test asks for the order, not a margin
    assert scores["flare"] > max(scores["kg"], scores["kxx"]), scores
    assert any("do not tell flare" in line for line in d["not_pinned_down"]) == (
        scores["flare"] - max(scores["kg"], scores["kxx"]) <= d["chi2"]["threshold"])
    # tan(theta) halved where the side is a straight flare: the offsets' flare halved, within the
    # differences of the rebuilt hull (the raked bow, the deck cap)
    assert d["parameters"]["flare_factor"] == pytest.approx(0.5, abs=0.15)
    # the written ship carries the new offsets beside it and reproduces the truth's amplitudes
    written = json.loads(out_ship.read_text())
    assert written["hull"] == "c11_flare_offsets.csv" and (folder / written["hull"]).exists()
    assert written["kg_m"] == pytest.approx(json.loads(analyst.read_text())["kg_m"], abs=1e-9)
    branch = {r["file"].split(":")[1]: r["extended_branch"] for r in d["runs"]}
    for test in ("310", "313"):
        a = _simulate_written(shared_cache_dir, out_ship, test, branch[test])
        assert a == pytest.approx(truth[test], abs=1.5), (test, a, truth[test])


def test_cli_help_lists_every_candidate(shared_cache_dir):
    from rollkit.analysis.hull_diagnosis import CANDIDATES

    out = _cli(shared_cache_dir, "diagnose", "--help")
    assert out.returncode == 0
    text = " ".join(out.stdout.split())
    assert all(name in text for name in CANDIDATES), [n for n in CANDIDATES if n not in text]
