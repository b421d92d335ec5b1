"""The parametric-roll explorer without a browser: its controller against the command line, its
output files, its errors, the background map and the widgets' callbacks (rollkit.viz.explorer)."""

from __future__ import annotations

import json
import math
import shlex
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from rollkit.viz import explorer as ex

REPO = Path(__file__).resolve().parent.parent
SHIP = str(REPO / "data" / "c11" / "ship.json")
#: the regular-wave settings compared with the command line (each settles into parametric roll)
CASES = {
    "head seas 5 kn, ikeda": dict(wave_height_m=6.0, lambda_over_lpp=1.0, heading_deg=180.0, speed_kn=5.0,
                                  damping="ikeda", duration_s=400.0),
    "following seas at rest, decay": dict(wave_height_m=6.0, lambda_over_lpp=1.0, heading_deg=0.0, speed_kn=0.0,
                                          damping="decay", duration_s=1500.0),
    "head seas 5 kn, blended": dict(wave_height_m=6.0, lambda_over_lpp=1.0, heading_deg=180.0, speed_kn=5.0,
                                    damping="blended", duration_s=400.0),
    "kxx 9.8 m, head seas 5 kn, ikeda": dict(wave_height_m=6.0, lambda_over_lpp=1.0, heading_deg=180.0, speed_kn=5.0,
                                             damping="ikeda", kxx_m=9.8, duration_s=600.0),
    "head seas 5 kn, ikeda x 0.5": dict(wave_height_m=6.0, lambda_over_lpp=1.0, heading_deg=180.0, speed_kn=5.0,
                                        damping="ikeda", damping_scale=0.5, duration_s=400.0),
}


@pytest.fixture()
def cache(shared_cache_dir, monkeypatch) -> Path:
    """The session's radiation cache for the explorer and the command line alike (never ~/.cache)."""
    monkeypatch.setenv("ROLLKIT_CACHE_DIR", str(shared_cache_dir))
    return shared_cache_dir


@pytest.fixture()
def explorer(cache) -> ex.Explorer:
    return ex.Explorer(ex.ExplorerState(ship=SHIP, duration_s=400.0))


def _cli(command: str, tmp_path: Path) -> dict:
    """Run the explorer's command line (its first line) as a user would, with --json."""
    argv = shlex.split(command.splitlines()[0])
    assert argv[:2] == ["rollkit", "simulate"], argv
    done = subprocess.run([sys.executable, "-m", "rollkit", *argv[1:], "--json", "--quiet"], capture_output=True,
                          text=True, timeout=300)   # from the working folder, as the command is written for
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


# ------------------------------------------------------------------------------ command line

def test_command_line_of_the_default_state(explorer) -> None:
    argv = shlex.split(explorer.command_line())
    flags = dict(zip(argv[2::2], argv[3::2]))
    assert argv[:2] == ["rollkit", "simulate"]
    assert flags["--ship"] == SHIP and flags["--rung"] == "gz"
    # lambda/Lpp = 1 on the C11's Lpp of 262 m (data/c11/ship.json)
    assert float(flags["--wave-length-m"]) == pytest.approx(262.0) and float(flags["--wave-height-m"]) == 6.0
    assert flags["--heading-deg"] == "180" and flags["--speed-kn"] == "5" and flags["--roll-damping"] == "ikeda"
    assert flags["--duration-s"] == "400" and flags["--roll0-deg"] == "2"
    assert "\n" not in explorer.command_line()   # nothing the command cannot express


def test_command_line_of_a_scale_and_what_it_cannot_express(explorer) -> None:
    scaled = shlex.split(explorer.command_line(explorer.state.replace(damping_scale=1.5)))
    assert scaled[scaled.index("--damping-scale") + 1] == "1.5"
    # no viscous damping to scale: the command leaves the flag out (the CLI refuses it with none)
    assert "--damping-scale" not in explorer.command_line(explorer.state.replace(damping="none", damping_scale=1.5))
    kg = explorer.command_line(explorer.state.replace(kg_m=15.0))
    first, note = kg.splitlines()
    assert "--ship explorer_ship.json" in first and "kg_m = 15" in note and "write_ship" in note
    sea = shlex.split(explorer.command_line(explorer.state.replace(sea="jonswap", hs_m=9.0, tp_s=13.0, seed=4)))
    flags = dict(zip(sea[2::2], sea[3::2]))
    assert flags["--sea"] == "jonswap" and flags["--hs-m"] == "9" and flags["--tp-s"] == "13" and flags["--seed"] == "4"
    assert "--wave-height-m" not in sea
    decay = explorer.command_line(explorer.state.replace(damping="decay"))
    assert decay.count("c11_0kn_run") == 3   # the default records beside the ship file, all three


@pytest.mark.slow
@pytest.mark.parametrize("case", list(CASES))
def test_steady_amplitude_matches_rollkit_simulate(explorer, tmp_path, case) -> None:
    state = explorer.state.replace(**CASES[case])
    ours = explorer.result(explorer.run(state))
    command = explorer.command_line(state, ship_file=tmp_path / "ship.json" if explorer.changed(state) else None)
    if explorer.changed(state):
        explorer.write_ship(tmp_path / "ship.json", state)
    theirs = _cli(command, tmp_path)
    assert ours["settled"] and theirs["settled"], (ours, theirs)
    assert theirs["steady_amplitude_deg"] > 1.0, theirs   # parametric roll, not rest: a meaningful comparison
    assert abs(ours["steady_amplitude_deg"] - theirs["steady_amplitude_deg"]) <= 0.5, (ours, theirs)
    assert abs(ours["onset_time_s"] - theirs["onset_time_s"]) <= 5.0, (ours, theirs)
    # the text the widget shows is the command line's rounding of the same number
    assert f"{theirs['steady_amplitude_deg']:.2f} deg" in explorer.readout(explorer.run(state))


@pytest.mark.slow
def test_irregular_sea_matches_rollkit_simulate(explorer, tmp_path) -> None:
    state = explorer.state.replace(sea="jonswap", hs_m=8.0, tp_s=12.0, seed=3, duration_s=900.0, heading_deg=0.0,
                                   speed_kn=0.0)
    ds = explorer.run(state)
    ours = explorer.result(ds)
    theirs = _cli(explorer.command_line(state), tmp_path)
    assert theirs["sea"]["seed"] == 3 and theirs["sea"]["components"] == 200
    assert ours["roll_std_deg"] == pytest.approx(theirs["roll_std_deg"], abs=1e-6)
    assert ours["max_roll_deg"] == pytest.approx(theirs["max_roll_deg"], abs=1e-6)
    assert theirs["roll_std_deg"] > 0.1   # the sea rolls the ship: a meaningful comparison
    assert "irregular sea" in explorer.readout(ds)


def test_a_ship_with_another_kxx_is_the_ship_file_rollkit_reads(explorer, tmp_path) -> None:
    from rollkit.ship import load_ship

    state = explorer.state.replace(kxx_m=10.5, kg_m=15.0)
    written = explorer.write_ship(tmp_path / "s.json", state)
    again = load_ship(written)
    assert (again.kxx_m, again.kg_m) == (10.5, 15.0)
    ours = explorer.ship(state)
    # the same hull and loading: the same displacement and upright GM as the replaced ship
    assert again.displacement_t == pytest.approx(ours.displacement_t, rel=1e-9)
    assert again.gm_m == pytest.approx(ours.gm_m, rel=1e-9)
    # a 0.4329 m lower G than the file's: the upright GM grows by as much (wall-sided at 0 deg)
    assert ours.gm_m - explorer.ship().gm_m == pytest.approx(15.4329 - 15.0, abs=1e-6)


# ------------------------------------------------------------------------------ bad settings

@pytest.mark.parametrize("changes, field, expected", [
    ({"wave_height_m": -1.0}, "wave_height_m", "a wave height >= 0 m"),
    ({"rung": "7dof"}, "rung", "one of gz, 3dof, 6dof"),
    ({"speed_kn": 40.0}, "speed_kn", "[0, 30] kn"),
    ({"damping": "ikea"}, "damping", "one of none, ikeda, decay, blended"),
    ({"duration_s": 0.0}, "duration_s", "a duration in (0"),
    ({"heading_deg": 90.0}, "heading_deg", "|cos heading| >= 0.05"),
    ({"lambda_over_lpp": None}, "lambda_over_lpp and wave_period_s", "exactly one"),
    ({"damping": "blended", "damping_scale": 2.0}, "damping_scale", "expected 1"),
    ({"sea": "jonswap", "damping": "blended"}, "damping = 'blended'", "expected none, ikeda or decay"),
    ({"kxx_m": -3.0}, "kxx_m", "a length > 0 m"),
])
def test_bad_settings_name_the_field(changes, field, expected) -> None:
    with pytest.raises(ValueError) as err:
        ex.ExplorerState(ship=SHIP, **changes).validate()
    assert str(err.value).startswith(field) and expected in str(err.value), str(err.value)


def test_bad_settings_that_need_the_ship(explorer) -> None:
    with pytest.raises(ValueError, match=r"^wave_height_m = 12: the wave breaks .* expected at most 11\.228 m for lambda = 78\.6 m"):
        explorer.run(explorer.state.replace(wave_height_m=12.0, lambda_over_lpp=0.3))
    with pytest.raises(ValueError, match=r"^kg_m = 30: the upright GM is -\d+\.\d+ m .*expected kg_m below 16\.4"):
        explorer.ship(explorer.state.replace(kg_m=30.0))
    with pytest.raises(ValueError, match=r"^ship = 'no/such.json': no such ship file"):
        ex.Explorer(ex.ExplorerState(ship="no/such.json")).ship()
    with pytest.raises(ValueError, match=r"^decay_records: no such file"):
        explorer.coefficients(explorer.state.replace(damping="decay", decay_records=("nope.csv",)))
    with pytest.raises(ValueError, match=r"^nonsense: not a setting of the explorer; expected one of ship, sea"):
        ex.parametric_roll_explorer(SHIP, nonsense=1)


# ------------------------------------------------------------------------------ save

def test_save_csv_is_a_record_with_the_command_line(explorer, tmp_path) -> None:
    from rollkit.core import io

    ds = explorer.run()
    out = explorer.save(tmp_path / "run.csv")
    rec = io.read_record(out)
    assert rec.attrs["command_line"] == explorer.command_line()
    assert rec.attrs["data"].startswith("simulation")
    np.testing.assert_allclose(rec["roll"].values, ds["roll"].values[0], atol=1e-5 * math.pi / 180 + 1e-7)
    assert float(rec.attrs["steady_amplitude_deg"]) == pytest.approx(explorer.result(ds)["steady_amplitude_deg"],
                                                                      abs=1e-4)
    assert [p.name for p in tmp_path.iterdir()] == ["run.csv"]


def test_save_netcdf_and_the_ship_file_it_needs(explorer, tmp_path) -> None:
    import xarray as xr

    state = explorer.state.replace(kxx_m=9.5)
    ds = explorer.run(state)
    out = explorer.save(tmp_path / "run.nc")
    with xr.open_dataset(out) as f:
        attrs = dict(f.attrs)
        roll = f["roll"].values
    np.testing.assert_allclose(roll, ds["roll"].values[0])
    argv = shlex.split(attrs["command_line"])
    assert Path(argv[argv.index("--ship") + 1]) == tmp_path / "run_ship.json" and attrs["kxx_m"] == 9.5
    assert json.loads((tmp_path / "run_ship.json").read_text())["kxx_m"] == 9.5
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.nc", "run_ship.json"]


def test_save_leaves_nothing_on_an_error(explorer, tmp_path, monkeypatch) -> None:
    explorer.run()
    with pytest.raises(ValueError, match=r"^path = .*run\.txt.: expected a \.csv or \.nc file name"):
        explorer.save(tmp_path / "run.txt")

    def broken(fh, *a, **k):
        fh.write("0.0,1.0\n")   # half a file, then the disk fills
        raise OSError("No space left on device")

    monkeypatch.setattr(np, "savetxt", broken)
    with pytest.raises(OSError, match="No space left"):
        explorer.save(tmp_path / "run.csv")
    assert list(tmp_path.iterdir()) == []   # no partial file, no temporary one


# ------------------------------------------------------------------------------ panels

def test_gz_curves_calm_crest_trough(explorer) -> None:
    curves = explorer.gz_curves()
    gm = explorer.ship().gm_m
    slope = float(curves["calm"].sel(heel=1.0)) / math.sin(math.radians(1.0))
    # the calm curve's initial slope is the upright GM (within the free sinkage and trim the table
    # balances at each heel, which the upright GM does not: 2.5 % on the C11)
    assert slope == pytest.approx(gm, rel=0.04)
    at20 = {k: float(curves[k].sel(heel=20.0)) for k in ("calm", "crest", "trough")}
    # lambda = Lpp: the crest amidships lifts the ends out (less stability), the trough adds it
    assert at20["crest"] < at20["calm"] < at20["trough"], at20


def test_floquet_point_is_consistent(explorer) -> None:
    p = explorer.floquet_point()
    ship_lpp = 262.0
    wave = explorer.wave()
    # the encounter frequency of head seas at 5 kn: omega + k U
    k = 2 * math.pi / ship_lpp
    assert p["omega_e"] == pytest.approx(math.sqrt(9.81 * k) + k * 5 * 1852 / 3600, rel=1e-9)
    assert wave.length_m == pytest.approx(ship_lpp)
    # unstable exactly when the damping is below the threshold
    assert (p["growth_rate"] > 0) == (p["nu"] < p["nu_threshold"])
    assert p["growth_rate"] > 0   # and the run does roll parametrically
    assert explorer.result(explorer.run())["steady_amplitude_deg"] > 5
    # the damping scale moves only the viscous part
    p2 = explorer.floquet_point(explorer.state.replace(damping_scale=2.0))
    assert p2["nu"] - p2["nu_radiation"] == pytest.approx(2 * (p["nu"] - p["nu_radiation"]), rel=1e-9)
    assert explorer.floquet_point(explorer.state.replace(wave_height_m=0.0)) is None


def test_amplitude_map_fills_cells_and_is_cancelled(explorer) -> None:
    state = explorer.state.replace(duration_s=300.0)
    seen = []
    amap = explorer.amplitude_map(state, on_cell=lambda m: seen.append(int((m["status"].values >= 0).sum())))
    n = amap["status"].size
    assert seen == list(range(1, n + 1))       # one cell at a time, every cell
    assert (amap["status"].values == 0).all()
    centre = amap["steady_amplitude"].sel(wave_height=6.0, lambda_over_lpp=1.0)
    assert float(centre) == pytest.approx(explorer.result(explorer.run(state))["steady_amplitude_deg"], abs=1e-9)
    # cancelled after three cells: Cancelled, and no fourth cell run
    calls = []

    def cancelled() -> bool:
        calls.append(1)
        return len(calls) > 3

    done = []
    with pytest.raises(ex.Cancelled):
        explorer.amplitude_map(state, cancelled=cancelled, on_cell=lambda m: done.append(1))
    assert len(done) == 3


def test_a_stale_hull_run_is_aborted_from_its_progress(explorer) -> None:
    calls = []

    def progress(step, n):
        calls.append(step)
        if step > 0:
            raise ex.Cancelled("superseded")

    with pytest.raises(ex.Cancelled):
        explorer.run(explorer.state.replace(rung="3dof", duration_s=1500.0), progress=progress)
    assert len(calls) == 2   # aborted at the second progress call, not run to the end


# ------------------------------------------------------------------------------ widgets

def test_widget_redraws_on_a_slider_change(cache) -> None:
    app = ex.parametric_roll_explorer(SHIP, synchronous=True, map_enabled=False, duration_s=400.0)
    try:
        assert app.timing.redraws == 1 and app.images["trace"].value[:4] == b"\x89PNG"
        first = (app.images["trace"].value, app.amplitude.value)
        assert "rollkit-height" in app.controls["wave_height_m"]._dom_classes
        for h in (7.0, 8.0, 6.5):
            app.controls["wave_height_m"].value = h   # the callback runs as the browser's change would
            state = app.explorer.state.replace(wave_height_m=h)
            assert app.amplitude.value == f"<b>{app.explorer.readout(app.explorer.run(state))}</b>"
        assert app.timing.redraws == 4
        assert (app.images["trace"].value, app.amplitude.value) != first
        # the 0.5 s redraw target is a benchmark (benchmarks/bench_explorer.py), not a test: timings flake
        app.controls["rung"].value = "3dof"
        assert app.timing.history[-1][0].rung == "3dof" and "heave" in app.amplitude.value
        app.controls["heading_deg"].value = 0.0
        assert "--heading-deg 0" in app.command.value
    finally:
        app.close()


def test_widget_gives_the_wave_by_its_period(cache) -> None:
    """The wave-by toggle: a period of 12.95 s is λ = g T²/2π = 261.8 m (deep water), the C11's Lpp within
    0.1 %: the same steady roll as λ/Lpp = 1 within 0.5°, and the command line gives the period."""
    app = ex.parametric_roll_explorer(SHIP, synchronous=True, map_enabled=False, duration_s=600.0)
    try:
        by_length = app.explorer.result(app.explorer.last[1])["steady_amplitude_deg"]
        assert app.controls["wave_period_s"].disabled and not app.controls["lambda_over_lpp"].disabled
        app.controls["wave_period_s"].value = 12.95
        app.controls["wave_given"].value = "period"
        state = app.state_from_controls()
        assert state.lambda_over_lpp is None and state.wave_period_s == pytest.approx(12.95)
        assert app.controls["lambda_over_lpp"].disabled and not app.controls["wave_period_s"].disabled
        argv = shlex.split(app.command.value.splitlines()[0])
        assert argv[argv.index("--wave-period-s") + 1] == "12.95" and "--wave-length-m" not in argv
        by_period = app.explorer.result(app.explorer.last[1])["steady_amplitude_deg"]
        assert by_period == pytest.approx(by_length, abs=0.5)
    finally:
        app.close()
    started = ex.parametric_roll_explorer(SHIP, synchronous=True, map_enabled=False, duration_s=100.0,
                                          lambda_over_lpp=None, wave_period_s=14.19)
    try:   # settings that give a period open in period mode
        assert started.controls["wave_given"].value == "period"
        assert started.state_from_controls().wave_period_s == pytest.approx(14.19)
    finally:
        started.close()


def test_widget_runs_in_the_background_and_drops_stale_runs(cache, tmp_path) -> None:
    app = ex.parametric_roll_explorer(SHIP, duration_s=300.0)
    try:
        assert app.wait(120)
        assert app.last_map is not None and (app.last_map["status"].values == 0).all()
        before = app.timing.redraws
        for h in (6.5, 7.0, 7.5, 8.0):   # a burst: the debounce runs the last one, maybe one more
            app.controls["wave_height_m"].value = h
        assert app.wait(120)
        assert 1 <= app.timing.redraws - before <= 2
        assert app.timing.history[-1][0].wave_height_m == 8.0
        # the map of the last setting: H 8 m times 0.5 ... 1.5
        assert app.last_map["wave_height"].values.tolist() == [4.0, 6.0, 8.0, 10.0, 12.0]
        app.save_path.value = str(tmp_path / "w.csv")
        app.save_button.click()
        assert (tmp_path / "w.csv").is_file() and "saved" in app.status.value
    finally:
        app.close()
