"""The 6dof rung's whole run: the compiled step loop (:mod:`rollkit.dynamics.hull_loop`) against the Python loop.

The C11 (``data/c11/ship.json``) at rest in ``RegularWave(6.0, 262.0)`` for 1 500 s, one run,
memory radiation (the default model on its dense grid, built once and shared), the default
step; both paths are timed in the same process, alternately, and their trajectories compared
(the largest difference relative to each dof's range). ``value`` is the compiled loop's time.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

from rollkit.dynamics import hull_loop
from rollkit.dynamics.hull import HullSimulator, RegularWave
from rollkit.ship import load_ship

C11 = Path(__file__).resolve().parents[1] / "data" / "c11" / "ship.json"
DURATION_S = 1500.0
REPEAT = 2
DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")


def _timed(sim, wave, compiled):
    sim.compiled = compiled
    t0 = time.perf_counter()
    r = sim.simulate(wave, duration_s=DURATION_S, analyse=False)
    return time.perf_counter() - t0, np.stack([r[d].values for d in DOFS]), r.attrs["dt_s"]


def run() -> dict:
    """Time the compiled and the Python loop on the same run.

    Returns
    -------
    dict
        Benchmark result (see ``benchmarks/run.py``); ``value`` the compiled loop's time [s].
    """
    ship = load_ship(C11)
    sim = HullSimulator(ship, "6dof")
    wave = RegularWave(6.0, 262.0)
    if not hull_loop.available():
        return {"name": "hull_loop_6dof", "value": float("nan"), "unit": "s", "target": None, "passed": None,
                "details": "numba not available: only the Python loop"}
    sim.simulate(wave, duration_s=20.0, analyse=False)   # compile (or load the cache) and the diffraction
    t_fast, t_ref = [], []
    for _ in range(REPEAT):   # alternate, so both see the same machine load
        tf, a, dt = _timed(sim, wave, True)
        tr, b, _ = _timed(sim, wave, False)
        t_fast.append(tf)
        t_ref.append(tr)
    sim.compiled = True
    scale = np.maximum(np.abs(b).max(axis=(1, 2), keepdims=True), 1e-300)
    diff = float(np.abs((a - b) / scale).max())
    fast, ref = min(t_fast), min(t_ref)
    n_steps = int(math.ceil(DURATION_S / dt - 1e-9))
    return {"name": "hull_loop_6dof", "value": fast, "unit": "s", "target": None, "passed": diff < 1e-10,
            "details": (f"C11 6dof, 1500 s in RegularWave(6, 262), dt {dt:.4f} s ({n_steps} steps): compiled "
                        f"{fast:.2f} s ({1e6 * fast / n_steps:.0f} us/step), Python {ref:.2f} s "
                        f"({1e6 * ref / n_steps:.0f} us/step), ratio {ref / fast:.2f}; max difference "
                        f"{diff:.1e} of each dof's range")}


if __name__ == "__main__":
    print(run())
