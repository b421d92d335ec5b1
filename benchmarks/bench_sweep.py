"""Sweep throughput (issue 12 §3): runs per minute on a LocalCluster of 2 workers.

Two small grids on the reconstructed C11 at 0 kn in following seas with Ikeda's viscous roll
damping (:mod:`rollkit.lab.sweep`, one cluster for both, started once):

* ``gz``: λ/Lpp 0.8, 1.0, 1.2, 1.4 × H 6, 8 m (Table 2's waves), 600 s per run, one cell
  per task;
* ``6dof``: the same eight cells, 300 s per run, two cells of one speed per task
  (``HullSimulator.simulate(waves=[...])``);
* ``gz_speed_heading``: λ/Lpp 0.8-1.4 at H 6 m × 0, 5, 10 kn × heading 0 and 180 deg, 600 s: 24
  cells sharing 4 GZ-in-waves tables (a worker keeps the tables it built).

Runs per minute is computed cells over the wall time of the :func:`run_sweep` call (the
radiation model from the command line's cache, its transfer to the workers and, for the first
grid, the workers' first-call JIT compilation included); the cluster start is reported apart.
``value`` is the gz rung's runs per minute (target 20: a 100-cell coarse map in 5 minutes).
The machine's load average at the start is in ``metrics`` (the numbers scale with the free cores).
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
TARGET_GZ_RUNS_PER_MINUTE = 20.0
#: rung -> (λ/Lpp, H [m], speed [kn], heading [deg], duration [s], batch size)
GRIDS = {"gz": ("0.8,1.0,1.2,1.4", "6,8", "0", "0", 600.0, 1),
         "6dof": ("0.8,1.0,1.2,1.4", "6,8", "0", "0", 300.0, 2),
         "gz_speed_heading": ("0.8,1.0,1.2,1.4", "6", "0,5,10", "0,180", 600.0, 1)}


def run() -> dict:
    """Time the two sweeps (module docstring); ``value`` is the gz runs per minute."""
    from rollkit.hydrodynamics.cache import cached_radiation_model as _radiation_model
    from rollkit.lab import sweep
    from rollkit.ship import load_ship

    warnings.simplefilter("ignore")
    ship = load_ship(SHIP)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    m: dict = {"workers": WORKERS, "load_average_1min_at_start": load}
    t0 = time.perf_counter()
    _radiation_model(ship, str(SHIP), 0.0)  # fill the cache outside the timing
    m["radiation_cache_s"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    client = sweep.connect(None, WORKERS)
    m["cluster_start_s"] = time.perf_counter() - t0
    try:
        with tempfile.TemporaryDirectory() as tmp:
            for name, (lam, h, speed, heading, duration, batch) in GRIDS.items():
                rung = name.split("_")[0]
                grid = sweep.SweepGrid.from_edges(lam, h, speed, heading)
                spec = sweep.SweepSpec(rung=rung, roll_damping="ikeda", duration_s=duration, batch_size=batch)
                res = sweep.run_sweep(ship, grid, spec, Path(tmp) / f"{name}.nc", scheduler=client, progress=False,
                                      radiation_models=lambda u: _radiation_model(ship, str(SHIP), u))
                ds = res.dataset
                m[f"{name}_cells"] = res.computed
                m[f"{name}_duration_s"] = duration
                m[f"{name}_wall_s"] = res.wall_s
                m[f"{name}_runs_per_minute"] = res.runs_per_minute
                m[f"{name}_cell_wall_mean_s"] = float(ds["wall_time"].mean())
                m[f"{name}_settled"] = int(ds["settled"].sum())
                m[f"{name}_capsized"] = int(ds["capsized"].sum())
                m[f"{name}_max_steady_roll_deg"] = (math.degrees(float(ds["steady_amplitude"].max()))
                                                    if bool(ds["steady_amplitude"].notnull().any()) else None)
    finally:
        sweep.disconnect(client)
    gz, six = m["gz_runs_per_minute"], m["6dof_runs_per_minute"]
    details = (f"LocalCluster of {WORKERS} workers (start {m['cluster_start_s']:.1f} s, load average "
               f"{load:.1f} at the start): gz {gz:.1f} runs/min ({m['gz_cells']} cells x {GRIDS['gz'][4]:g} s in "
               f"{m['gz_wall_s']:.1f} s, {m['gz_cell_wall_mean_s']:.2f} s per cell in a worker); 6dof {six:.1f} "
               f"runs/min ({m['6dof_cells']} cells x {GRIDS['6dof'][4]:g} s in {m['6dof_wall_s']:.1f} s, batches of "
               f"{GRIDS['6dof'][5]}, {m['6dof_cell_wall_mean_s']:.2f} s per cell); gz over speed x heading "
               f"(0, 5, 10 kn x 0, 180 deg: 4 GZ tables shared by 24 cells) {m['gz_speed_heading_runs_per_minute']:.1f} "
               f"runs/min")
    return {"name": "sweep_runs_per_minute", "value": gz, "unit": "runs/min", "target": TARGET_GZ_RUNS_PER_MINUTE,
            "passed": bool(gz >= TARGET_GZ_RUNS_PER_MINUTE), "details": details, "metrics": m}


if __name__ == "__main__":  # pragma: no cover
    import json

    print(json.dumps(run(), indent=1, default=float))
