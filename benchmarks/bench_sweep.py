"""Sweep throughput (issues 12 §3 and 21): runs per minute on a LocalCluster of 2 workers.

Grids on the reconstructed C11 at 0 kn in following seas with Ikeda's viscous roll damping
(:mod:`rollkit.lab.sweep`, one cluster for all, started once):

* ``gz``: λ/Lpp 0.8, 1.0, 1.2, 1.4 × H 6, 8 m (Table 2's waves), 600 s per run (it also warms
  the workers: imports, the compiled loops' caches);
* ``6dof``: the same eight cells, 300 s per run, two cells of one speed per task
  (``HullSimulator.simulate(waves=[...])``); reported, no target here;
* ``gz_speed_heading``: λ/Lpp 0.8-1.4 at H 6 m × 0, 5, 10 kn × heading 0 and 180 deg, 600 s: 24
  cells sharing 4 GZ-in-waves tables (a worker keeps the tables it built);
* ``gz_distinct`` (issue 21's figure): λ/Lpp 0.6–1.6 (11) × H 2–10 m (9), 600 s: 99 cells on
  99 distinct waves, each paying its own GZ-in-waves table, timed in this run from cold
  worker caches, twice each (reference, fast, fast, reference; the better of each pair is the
  figure): the per-cell reference (one cell a task, summarised from its Dataset, the tasks of a
  GZ table preferring a worker: :func:`rollkit.lab.sweep.run_cells_reference` with
  ``GZ_TASK_CELLS = 1`` and ``GZ_AFFINITY = "table"``) and the fast path
  (:func:`rollkit.lab.sweep.run_cells`: tasks of whole tables, the summary from the run's arrays,
  the tasks of a roll damping preferring a worker).

Runs per minute is computed cells over the wall time of the :func:`run_sweep` call (the
radiation model from the command line's cache, its transfer to the workers, the parts folder
and the netCDF file included); the cluster start is reported apart. ``value`` is the fast
``gz_distinct`` runs per minute (target 300: notebook 05's full maps and the inference's
grids). ``metrics`` also holds the profile of a distinct-wave cell in this process (GZ table,
integration, the rest) and the load average at the start (the numbers scale with the free cores).
"""

from __future__ import annotations

import math
import os
import tempfile
import time
import warnings
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SHIP = REPO / "data" / "c11" / "ship.json"
WORKERS = 2
TARGET_GZ_RUNS_PER_MINUTE = 300.0
#: name -> (λ/Lpp, H [m], speed [kn], heading [deg], duration [s], batch size)
GRIDS = {"gz": ("0.8,1.0,1.2,1.4", "6,8", "0", "0", 600.0, 1),
         "6dof": ("0.8,1.0,1.2,1.4", "6,8", "0", "0", 300.0, 2),
         "gz_speed_heading": ("0.8,1.0,1.2,1.4", "6", "0,5,10", "0,180", 600.0, 1),
         "gz_distinct_reference": ("0.6:1.6:11", "2:10:9", "0", "0", 600.0, 1),
         "gz_distinct": ("0.6:1.6:11", "2:10:9", "0", "0", 600.0, 1)}
#: the order the sweeps run in: the distinct-wave pair twice, reference-fast-fast-reference
#: (the machine's load drifts; each figure is the better of its two)
ORDER = ("gz", "6dof", "gz_speed_heading", "gz_distinct_reference", "gz_distinct", "gz_distinct",
         "gz_distinct_reference")
#: cells of the in-process profile (distinct waves of the gz_distinct grid)
PROFILE_CELLS = 12


def _profile(ship, rad, sweep) -> dict:
    """Milliseconds per distinct-wave gz cell in this process: the whole cell (:func:`run_cells`,
    the dampings cached as in a sweep, where each λ builds its own once), its GZ table
    (``GZSimulator.table``) and its integration (``GZSimulator.run``), the rest being the step
    limit, the damping look-up, the summary and the bookkeeping."""
    from rollkit.dynamics.hull import GZSimulator

    lam, h, _u, _b, duration, _n = GRIDS["gz_distinct"]
    spec = sweep.SweepSpec(rung="gz", roll_damping="ikeda", duration_s=duration)
    cells = [c for c in sweep.SweepGrid.from_edges(lam, h).cells() if sweep._not_run(ship, spec, c) is None]
    cells = cells[:: max(1, len(cells) // PROFILE_CELLS)][:PROFILE_CELLS]
    sweep.run_cells(ship, rad, spec, cells)            # loops compiled, the dampings cached (once per λ in a sweep)
    sweep._GZ_TABLES.clear()                           # every cell pays its table
    t0 = time.perf_counter()
    sweep.run_cells(ship, rad, spec, cells)
    total = (time.perf_counter() - t0) / len(cells)
    sim = GZSimulator(ship, radiation_model=rad, smith=True)
    lpp, g = float(ship.lpp_m), float(ship.g_m_s2)
    waves = [c.wave(lpp, g) for c in cells]
    t0 = time.perf_counter()
    for w in waves:
        sim.table(w)
    table = (time.perf_counter() - t0) / len(cells)
    t0 = time.perf_counter()
    for w in waves:
        sim.run(w, duration_s=duration, roll0_rad=spec.roll0_rad)
    integration = (time.perf_counter() - t0) / len(cells)
    return {"profile_cell_ms": 1e3 * total, "profile_table_ms": 1e3 * table,
            "profile_integration_ms": 1e3 * integration,
            "profile_rest_ms": 1e3 * max(0.0, total - table - integration)}


def run() -> dict:
    """Time the sweeps (module docstring); ``value`` is the fast distinct-wave gz runs per minute."""
    from rollkit.hydrodynamics.cache import cached_radiation_model as _radiation_model
    from rollkit.lab import sweep
    from rollkit.ship import load_ship

    warnings.simplefilter("ignore")
    ship = load_ship(SHIP)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    m: dict = {"workers": WORKERS, "load_average_1min_at_start": load}
    t0 = time.perf_counter()
    rad0 = _radiation_model(ship, str(SHIP), 0.0)  # fill the cache outside the timing
    m["radiation_cache_s"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    client = sweep.connect(None, WORKERS)
    m["cluster_start_s"] = time.perf_counter() - t0
    merge, affinity = sweep.GZ_TASK_CELLS, sweep.GZ_AFFINITY
    try:
        with tempfile.TemporaryDirectory() as tmp:
            for i, name in enumerate(ORDER):
                lam, h, speed, heading, duration, batch = GRIDS[name]
                rung = name.split("_")[0]
                reference = name.endswith("_reference")
                grid = sweep.SweepGrid.from_edges(lam, h, speed, heading)
                spec = sweep.SweepSpec(rung=rung, roll_damping="ikeda", duration_s=duration, batch_size=batch)
                if name.startswith("gz_distinct"):
                    client.run(sweep._clear_caches)   # every wave pays its table (and its damping)
                sweep.GZ_TASK_CELLS = 1 if reference else merge
                sweep.GZ_AFFINITY = "table" if reference else affinity
                try:
                    res = sweep.run_sweep(ship, grid, spec, Path(tmp) / f"{name}-{i}.nc", scheduler=client,
                                          progress=False, radiation_models=lambda u: _radiation_model(ship, str(SHIP), u),
                                          cell_function=sweep.run_cells_reference if reference else None)
                finally:
                    sweep.GZ_TASK_CELLS, sweep.GZ_AFFINITY = merge, affinity
                ds = res.dataset
                m.setdefault(f"{name}_runs_per_minute_each", []).append(res.runs_per_minute)
                if res.runs_per_minute < m.get(f"{name}_runs_per_minute", 0.0):
                    continue   # the better of the two runs is kept
                m[f"{name}_cells"] = res.computed
                m[f"{name}_duration_s"] = duration
                m[f"{name}_wall_s"] = res.wall_s
                m[f"{name}_runs_per_minute"] = res.runs_per_minute
                m[f"{name}_cell_wall_mean_s"] = float(ds["wall_time"].mean())
                m[f"{name}_settled"] = int(ds["settled"].sum())
                m[f"{name}_capsized"] = int(ds["capsized"].sum())
                m[f"{name}_max_steady_roll_deg"] = (math.degrees(float(ds["steady_amplitude"].max()))
                                                    if bool(ds["steady_amplitude"].notnull().any()) else None)
                if name.startswith("gz_distinct"):
                    m[f"{name}_steady_amplitude"] = ds["steady_amplitude"].values
    finally:
        sweep.disconnect(client)
    import numpy as np

    a, b = m.pop("gz_distinct_steady_amplitude"), m.pop("gz_distinct_reference_steady_amplitude")
    m["gz_distinct_same_as_reference"] = bool(np.allclose(a, b, rtol=1e-10, atol=0.0, equal_nan=True))
    m.update(_profile(ship, rad0, sweep))
    fast, ref = m["gz_distinct_runs_per_minute"], m["gz_distinct_reference_runs_per_minute"]
    m["gz_distinct_speedup"] = fast / ref
    six = m["6dof_runs_per_minute"]
    details = (f"LocalCluster of {WORKERS} workers (start {m['cluster_start_s']:.1f} s, load average {load:.1f} at "
               f"the start): gz on {m['gz_distinct_cells']} distinct waves x {GRIDS['gz_distinct'][4]:g} s "
               f"{fast:.0f} runs/min ({m['gz_distinct_wall_s']:.1f} s) against the per-cell reference "
               f"{ref:.0f} runs/min ({m['gz_distinct_reference_wall_s']:.1f} s) in this run "
               f"({m['gz_distinct_speedup']:.2f}x; same amplitudes: {m['gz_distinct_same_as_reference']}); a cell in "
               f"this process {m['profile_cell_ms']:.1f} ms = table {m['profile_table_ms']:.1f} + integration "
               f"{m['profile_integration_ms']:.1f} + rest {m['profile_rest_ms']:.1f} ms; 8 Table 2 gz cells (workers "
               f"warming up) {m['gz_runs_per_minute']:.0f} runs/min; 6dof {six:.0f} runs/min ({m['6dof_cells']} cells x "
               f"{GRIDS['6dof'][4]:g} s, batches of {GRIDS['6dof'][5]}, no target here); gz over speed x heading "
               f"(4 GZ tables shared by 24 cells) {m['gz_speed_heading_runs_per_minute']:.0f} runs/min")
    passed = bool(fast >= TARGET_GZ_RUNS_PER_MINUTE and m["gz_distinct_same_as_reference"])
    return {"name": "sweep_runs_per_minute", "value": fast, "unit": "runs/min", "target": TARGET_GZ_RUNS_PER_MINUTE,
            "passed": passed, "details": details, "metrics": m}


if __name__ == "__main__":  # pragma: no cover
    import json

    print(json.dumps(run(), indent=1, default=float))
