"""The gz sweep's fast path (issue 21): a cell summarised from :meth:`GZSimulator.run`'s arrays is
the cell summarised from its Dataset (the per-cell reference path), and the gz tasks group whole
GZ tables.

Run with numba and with ``ROLLKIT_NO_NUMBA=1`` (the NumPy loop); no timing here (the throughput
is ``benchmarks/bench_sweep.py``).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from rollkit.dynamics.hull import GZSimulator
from rollkit.lab import sweep
from rollkit.lab.sweep import FIELDS, FLAGS, Cell, SweepGrid, SweepSpec
from rollkit.ship import load_ship

REPO = Path(__file__).resolve().parents[1]
SHIP_FILE = str(REPO / "data" / "c11" / "ship.json")


@pytest.fixture(scope="module")
def ship():
    return load_ship(SHIP_FILE)


@pytest.fixture(scope="module")
def rad(ship):
    from rollkit.hydrodynamics.retardation import RadiationModel

    return RadiationModel.from_ship(ship, 0.0, omega=np.linspace(0.1, 1.6, 12))


def _same(got: dict, want: dict) -> None:
    for name in FIELDS:
        if name == "wall_time":
            continue
        if name in FLAGS:
            assert got[name] == want[name], name
        elif math.isnan(want[name]):
            assert math.isnan(got[name]), name
        else:
            assert got[name] == pytest.approx(want[name], rel=1e-10, abs=0.0), name
    assert got["status"] == want["status"] and got["message"] == want["message"]


CELLS = [Cell((0, 0, 0, 0), 1.0, 6.0, 0.0, 0.0),                   # following seas, parametric roll
         Cell((1, 0, 0, 0), 0.8, 2.0, 0.0, 0.0),                   # a small wave
         Cell((2, 0, 0, 0), 1.2, 8.0, 0.0, math.radians(30.0)),    # oblique: the trace along the ship
         Cell((3, 0, 0, 0), 1.0, 0.0, 0.0, 0.0)]                   # calm water: a free decay


@pytest.mark.parametrize("damping", ["ikeda", "none"])
def test_gz_cells_from_arrays_equal_the_dataset_path(ship, rad, damping):
    spec = SweepSpec(rung="gz", roll_damping=damping, duration_s=300.0)
    got = sweep.run_cells(ship, rad, spec, CELLS)
    want = sweep.run_cells_reference(ship, rad, spec, CELLS)
    assert len(got) == len(want) == len(CELLS)
    for g, w in zip(got, want):
        _same(g, w)
    assert any(not math.isnan(w["steady_amplitude"]) for w in want)   # some settled: the analysis ran


def test_a_capsizing_gz_cell_from_arrays_equals_the_dataset_path(ship, rad):
    # a low capsize angle and no viscous damping: the parametric roll reaches it
    spec = SweepSpec(rung="gz", roll_damping="none", duration_s=600.0, capsize_angle_rad=math.radians(8.0),
                     roll0_rad=math.radians(5.0))
    cells = [Cell((0, 0, 0, 0), 0.8, 8.0, 0.0, 0.0)]
    got = sweep.run_cells(ship, rad, spec, cells)[0]
    want = sweep.run_cells_reference(ship, rad, spec, cells)[0]
    assert want["capsized"]
    _same(got, want)


def test_gz_run_arrays_are_the_simulate_dataset(ship, rad):
    sim = GZSimulator(ship, radiation_model=rad, smith=True)
    wave = CELLS[0].wave(float(ship.lpp_m))
    run = sim.run(wave, duration_s=200.0, roll0_rad=np.array([0.03, 0.05]))
    ds = sim.simulate(wave, duration_s=200.0, roll0_rad=np.array([0.03, 0.05]))
    np.testing.assert_array_equal(run.roll.T, ds["roll"].values)
    np.testing.assert_array_equal(run.time, ds["time"].values)
    np.testing.assert_array_equal(run.capsized, ds["capsized"].values)
    assert run.dt_s == ds.attrs["dt_s"] and abs(run.encounter_frequency) == float(ds["encounter_frequency"][0])
    t, roll, capsized = sim.simulate(wave, duration_s=200.0, roll0_rad=np.array([0.03, 0.05]), arrays=True)
    np.testing.assert_array_equal(roll, ds["roll"].values)


@pytest.mark.parametrize("parallel", [1, 2, 8])
def test_gz_tasks_hold_whole_tables_of_one_speed(ship, parallel):
    grid = SweepGrid.from_edges("0.6:1.6:11", "2:10:9", "0,5", "0,180")
    spec = SweepSpec(rung="gz", roll_damping="ikeda", duration_s=600.0)
    cells = [c for c in grid.cells() if sweep._not_run(ship, spec, c) is None]
    tasks = sweep._tasks(ship, spec, cells, parallel)
    flat = [c.index for t in tasks for c in t]
    assert sorted(flat) == sorted(c.index for c in cells) and len(set(flat)) == len(flat)
    assert all(len({c.speed_m_s for c in t}) == 1 and len(t) <= max(sweep.GZ_TASK_CELLS, 2) for t in tasks)
    # at least GZ_TASKS_PER_WORKER tasks a worker, unless there are fewer tables
    assert len(tasks) >= min(sweep.GZ_TASKS_PER_WORKER * parallel, len(cells) // sweep.GZ_TASK_CELLS)

    def table(c):
        return (c.wave_height_m, round(c.lambda_over_lpp / abs(math.cos(c.heading_rad)), 9))

    where = {}
    for i, t in enumerate(tasks):
        for c in t:
            where.setdefault((c.speed_m_s, table(c)), set()).add(i)
    assert all(len(v) == 1 for v in where.values())   # a table's cells in one task


def test_a_distinct_wave_sweep_equals_the_reference_cell_function(ship, rad):
    grid = SweepGrid.from_edges("0.8,1.0,1.2", "4,8")
    spec = SweepSpec(rung="gz", roll_damping="ikeda", duration_s=300.0)
    fast = sweep.run_sweep(ship, grid, spec, None, scheduler="synchronous", radiation_models={0.0: rad},
                           progress=False)
    ref = sweep.run_sweep(ship, grid, spec, None, scheduler="synchronous", radiation_models={0.0: rad},
                          progress=False, cell_function=sweep.run_cells_reference)
    for name in ("steady_amplitude", "max_roll", "final_amplitude", "onset_time", "encounter_frequency"):
        np.testing.assert_allclose(fast.dataset[name].values, ref.dataset[name].values, rtol=1e-10, atol=0.0)
    assert (fast.dataset["settled"] == ref.dataset["settled"]).all()
