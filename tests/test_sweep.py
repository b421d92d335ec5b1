"""Sweeps (issue 12 §3): ranges, the result schema, resumability, the command, a local cluster, notebook 05.

The schema and resumability tests run a stand-in cell function in process (no simulator, no
radiation model): what they check is the bookkeeping. The command, the cluster and the
notebook run real ``gz``-rung cells on a tiny grid (the radiation model from the command
line's cache, built once per machine and strip-theory version).
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from rollkit.core.units import KNOT_M_S
from rollkit.lab import sweep
from rollkit.lab.sweep import STATUS, SweepGrid, SweepSpec, parse_range, run_sweep
from rollkit.ship import load_ship

REPO = Path(__file__).resolve().parents[1]
SHIP_FILE = str(REPO / "data" / "c11" / "ship.json")


@pytest.fixture(scope="module")
def ship():
    return load_ship(SHIP_FILE)


# ---------------------------------------------------------------------------------- ranges

@pytest.mark.parametrize("text, expected", [
    ("0.6:1.6:11", [0.6 + 0.1 * i for i in range(11)]),
    ("2:10:9", [2.0 + i for i in range(9)]),
    ("0,5,10", [0.0, 5.0, 10.0]),
    ("10, 0 ,5", [0.0, 5.0, 10.0]),
    ("6", [6.0]),
    ("3:3:1", [3.0]),
    (6, [6.0]),
    ([180.0, 0.0], [0.0, 180.0]),
])
def test_parse_range(text, expected):
    assert parse_range(text, "--x") == pytest.approx(expected)


@pytest.mark.parametrize("text, words", [
    ("0.6:1.6", "three fields"), ("1:2:0", "COUNT an integer >= 1"), ("1:2:x", "COUNT an integer"),
    ("a:2:3", "numbers START and STOP"), ("1,b", "'b' is not a number"), ("", "empty"), ("1:2:1", "COUNT 1"),
    ("1,1", "given twice"), ("nan", "finite"), ("0:inf:3", "finite"),
])
def test_parse_range_errors_name_the_flag(text, words):
    with pytest.raises(ValueError) as err:
        parse_range(text, "--wave-height-m")
    assert "--wave-height-m" in str(err.value) and words in str(err.value)
    assert "\n" not in str(err.value)


def test_grid_and_spec_errors():
    with pytest.raises(ValueError, match="speed_kn: expected speeds >= 0 kn"):
        SweepGrid.from_edges("1", "6", "-5,0", "0")
    with pytest.raises(ValueError, match="lambda_over_lpp: expected wave lengths over Lpp > 0"):
        SweepGrid((0.0, 1.0), (6.0,))
    with pytest.raises(ValueError, match="rung"):
        SweepSpec(rung="4dof")
    with pytest.raises(ValueError, match="needs coefficients"):
        SweepSpec(roll_damping="decay")
    with pytest.raises(ValueError, match="gz rung"):
        SweepSpec(rung="gz", radiation="memory")
    with pytest.raises(ValueError, match="duration_s"):
        SweepSpec(duration_s=0.0)


def test_edges_convert_to_si():
    g = SweepGrid.from_edges("1", "6", "0,10", "0,180")
    assert g.speed_m_s == pytest.approx((0.0, 10 * KNOT_M_S))
    assert g.heading_rad == pytest.approx((0.0, math.pi))
    assert g.shape == (1, 1, 2, 2) and g.size == 4


# ---------------------------------------------------------------------------------- bookkeeping

class Counting:
    """A stand-in cell function: a made-up summary per cell; raises after ``fail_after`` cells."""

    def __init__(self, fail_after: int | None = None) -> None:
        self.calls = 0
        self.fail_after = fail_after

    def __call__(self, ship, rad, spec, cells):
        out = []
        for c in cells:
            if self.fail_after is not None and self.calls >= self.fail_after:
                raise RuntimeError("interrupted")
            self.calls += 1
            amp = 0.01 * c.lambda_over_lpp * c.wave_height_m + 0.001 * c.speed_m_s
            out.append({"steady_amplitude": amp, "onset_time": 100.0 * c.lambda_over_lpp, "capsized": c.wave_height_m > 9,
                        "settled": c.wave_height_m <= 9, "capsize_time": math.nan, "max_roll": 1.1 * amp,
                        "final_amplitude": amp,
                        "heave_amplitude": math.nan, "pitch_amplitude": math.nan, "encounter_frequency": 0.5,
                        "wall_time": 0.0, "status": STATUS["run"], "message": ""})
        return out


GRID = SweepGrid.from_edges("0.1,0.8,1.2", "2,6,10", "0,5", "0,180")
SPEC = SweepSpec(rung="gz", roll_damping="ikeda", duration_s=100.0)
RAD = {0.0: None, 5 * KNOT_M_S: None}  # the stand-in needs no radiation model


def test_result_schema_units_and_file(ship, tmp_path):
    out = tmp_path / "s.nc"
    fn = Counting()
    res = run_sweep(ship, GRID, SPEC, out, scheduler="synchronous", radiation_models=RAD, cell_function=fn,
                    progress=False)
    ds = res.dataset
    assert ds["steady_amplitude"].dims == sweep.DIMS
    assert dict(ds.sizes) == {"lambda_over_lpp": 3, "wave_height": 3, "speed": 2, "heading": 2}
    for name in ds.variables:
        assert ds[name].attrs.get("units") and ds[name].attrs.get("long_name"), name
    assert ds["steady_amplitude"].attrs["units"] == "rad" and ds["onset_time"].attrs["units"] == "s"
    assert ds["speed"].attrs["units"] == "m/s" and ds["heading"].attrs["units"] == "rad"
    # λ = 0.1 Lpp = 26.2 m: H 6 and 10 m break (H/λ > 1/7), H 2 m does not
    status = ds["status"].sel(lambda_over_lpp=0.1)
    assert (status.sel(wave_height=[6.0, 10.0]) == STATUS["breaking wave"]).all()
    assert (status.sel(wave_height=2.0) == STATUS["run"]).all()
    assert np.isnan(ds["steady_amplitude"].sel(lambda_over_lpp=0.1, wave_height=6.0)).all()
    assert res.not_run == 8 and res.computed == fn.calls == GRID.size - 8 and res.reused == 0
    assert ds["capsized"].dtype == bool and bool(ds["capsized"].sel(wave_height=10.0, lambda_over_lpp=0.8).all())
    assert ds.attrs["rung"] == "gz" and ds.attrs["roll_damping"] == "ikeda" and ds.attrs["duration_s"] == 100.0
    # the file: same numbers, chunked, nothing left beside it
    with xr.open_dataset(out) as f:
        back = f.load()
        assert f["steady_amplitude"].encoding.get("chunksizes") is not None
    xr.testing.assert_identical(back[["steady_amplitude", "onset_time", "status"]],
                                ds[["steady_amplitude", "onset_time", "status"]])
    assert back["capsized"].dtype == bool
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.nc"]
    summary = res.summary()
    assert summary["cells"] == 36 and summary["finished"] == 36 and summary["out"] == str(out)


def test_interrupted_sweep_resumes_without_recomputing(ship, tmp_path):
    out = tmp_path / "s.nc"
    first = Counting(fail_after=7)
    with pytest.raises(RuntimeError, match="interrupted"):
        run_sweep(ship, GRID, SPEC, out, scheduler="synchronous", radiation_models=RAD, cell_function=first,
                  progress=False)
    assert not out.exists(), "no partial output"
    parts = Path(str(out) + ".parts")
    # the cells of the tasks finished before the error (a task's cells are stored when it returns)
    stored = len(list(parts.glob("cell-*.npz")))
    assert 0 < stored <= first.calls == 7
    again = Counting()
    res = run_sweep(ship, GRID, SPEC, out, scheduler="synchronous", radiation_models=RAD, cell_function=again,
                    progress=False)
    n_run = GRID.size - 8
    assert again.calls == n_run - stored and res.computed == n_run - stored and res.reused == stored
    assert out.exists() and not parts.exists()
    full = run_sweep(ship, GRID, SPEC, None, scheduler="synchronous", radiation_models=RAD, cell_function=Counting(),
                     progress=False)
    xr.testing.assert_identical(res.dataset[["steady_amplitude", "capsized", "status"]],
                                full.dataset[["steady_amplitude", "capsized", "status"]])


def test_parts_of_another_sweep_are_refused_and_a_refined_grid_reuses_cells(ship, tmp_path):
    out = tmp_path / "s.nc"
    small = SweepGrid.from_edges("0.8,1.2", "6", 0, 0)
    run_sweep(ship, small, SPEC, out, scheduler="synchronous", radiation_models=RAD, cell_function=Counting(),
              progress=False, keep_parts=True)
    with pytest.raises(ValueError, match=r"another sweep \(it differs in duration_s\)"):
        run_sweep(ship, small, SweepSpec(rung="gz", duration_s=200.0), out, scheduler="synchronous",
                  radiation_models=RAD, cell_function=Counting(), progress=False)
    finer = SweepGrid.from_edges("0.8,1.0,1.2", "6", 0, 0)
    fn = Counting()
    res = run_sweep(ship, finer, SPEC, out, scheduler="synchronous", radiation_models=RAD, cell_function=fn,
                    progress=False)
    assert fn.calls == 1 and res.reused == 2


# ---------------------------------------------------------------------------------- real runs

def _rollkit(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "rollkit", *args], capture_output=True, text=True, cwd=cwd,
                          timeout=300)


def test_cli_sweep_on_a_tiny_gz_grid(tmp_path):
    # heading 0 and 180 deg at 0 kn share one GZ table (the trace of the wave along the ship)
    done = _rollkit("sweep", "--ship", SHIP_FILE, "--rung", "gz", "--lambda-over-lpp", "1.0:1.0:1",
                    "--wave-height-m", "6", "--heading-deg", "0,180", "--roll-damping", "none", "--duration-s", "120",
                    "--scheduler", "synchronous", "--out", "s.nc", "--json", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout)
    assert {"cells", "finished", "wall_s", "runs_per_minute", "out"} <= set(result)
    assert result["cells"] == 2 and result["finished"] == 2 and result["out"] == "s.nc"
    assert result["runs_per_minute"] > 0
    with xr.open_dataset(tmp_path / "s.nc") as ds:
        assert ds.attrs["rung"] == "gz" and (ds["status"] == 0).all()
        assert (ds["max_roll"] > 0).all() and ds["max_roll"].attrs["units"] == "rad"
    assert not (tmp_path / "s.nc.parts").exists()


@pytest.mark.parametrize("args, words", [
    (["--lambda-over-lpp", "0.6:1.6"], "--lambda-over-lpp = '0.6:1.6': expected START:STOP:COUNT"),
    (["--wave-height-m", "-1"], "--wave-height-m = -1: expected wave heights >= 0 m"),
    (["--speed-kn", "40"], "--speed-kn = 40: expected forward speeds in [0, 30] kn"),
    (["--heading-deg", "90"], "--heading-deg = 90: the gz rung needs a wave with a component along the ship"),
    (["--out", "s.csv"], "--out s.csv: expected a netCDF file name ending in .nc"),
    (["--roll-damping", "decay"], "--roll-damping decay needs the decay records"),
    (["--workers", "0"], "--workers = 0: expected an integer >= 1"),
    (["--scheduler", "tcp://127.0.0.1:8786", "--workers", "2"], "--workers: sets the local cluster's size"),
    (["--duration-s", "0"], "--duration-s = 0: expected a duration > 0 s"),
])
def test_cli_sweep_errors_are_one_line_naming_the_flag(args, words, tmp_path, capsys):
    from rollkit.cli.commands import main

    base = {"--ship": SHIP_FILE, "--rung": "gz", "--lambda-over-lpp": "1", "--wave-height-m": "6",
            "--out": str(tmp_path / "s.nc")}
    argv = ["sweep"]
    given = dict(zip(args[::2], args[1::2]))
    for flag, value in {**base, **given}.items():
        argv += [flag, value]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and words in err, err
    assert not list(tmp_path.iterdir()), "nothing written"


@pytest.mark.slow
def test_local_cluster_of_two_workers(ship, tmp_path):
    """The distributed path (scatter, submit, gather, parts) with the stand-in cell function,
    sent to the workers by value (they cannot import this test module)."""
    import cloudpickle

    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    try:
        grid = SweepGrid.from_edges("0.8,1.2", "2,6", "0,5", "0,180")
        # scheduler "local": a gz sweep this small would run in process with the default scheduler
        res = run_sweep(ship, grid, SPEC, tmp_path / "s.nc", scheduler="local", workers=2, progress=False,
                        radiation_models=RAD, cell_function=Counting())
    finally:
        cloudpickle.unregister_pickle_by_value(sys.modules[__name__])
    assert res.computed == grid.size == 16 and (res.dataset["status"] == 0).all()
    expected = run_sweep(ship, grid, SPEC, None, scheduler="synchronous", radiation_models=RAD,
                         cell_function=Counting(), progress=False)
    xr.testing.assert_identical(res.dataset[["steady_amplitude", "capsized"]],
                                expected.dataset[["steady_amplitude", "capsized"]])
    assert (tmp_path / "s.nc").exists() and not (tmp_path / "s.nc.parts").exists()


def test_a_decay_cell_is_the_simulate_ship_run(ship):
    """A gz cell with decay damping runs exactly as simulate_ship does: the decay damping less the
    rung's own free-decay damping (not strip theory's B44 split)."""
    import math as _m

    from rollkit.dynamics.ladder import simulate_ship
    from rollkit.hydrodynamics.retardation import RadiationModel
    from rollkit.lab import sweep as sw

    rad = RadiationModel.from_ship(ship, 0.0, omega=np.linspace(0.1, 1.6, 12))
    coef = {"nu": 0.0022, "alpha": 0.29, "beta": 2.15, "omega": 0.2758}
    spec = sw.SweepSpec(rung="gz", roll_damping="decay", coefficients=coef, duration_s=200.0)
    cell = sw.Cell((0, 0, 0, 0), 1.0, 6.0, 0.0, 0.0)
    got = sw.run_cells(ship, rad, spec, [cell])[0]
    want = simulate_ship(ship, rung="gz", roll_damping="decay", coefficients=coef, wave=cell.wave(ship.lpp_m),
                         duration_s=200.0, radiation_model=rad)
    assert "free-decay" in want.attrs["damping"]
    assert got["max_roll"] == pytest.approx(float(np.abs(want["roll"].values[0]).max()), rel=1e-12)
    assert got["max_roll"] < _m.radians(60.0)
