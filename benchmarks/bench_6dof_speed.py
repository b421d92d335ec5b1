"""Issue 21's 6dof figure: the C11 6dof run with both fast paths against the reference path, in one run.

The reference is the code the issue measured: the previous compiled pressure kernel
(``rollkit.hydrostatics.pressure._LEAN = False``) under the Python step loop
(``HullSimulator.compiled = False``); the fast path is the lean kernel under the compiled step loop
(:mod:`rollkit.dynamics.hull_loop`, whose pressure kernel runs on both cores while one is free:
:func:`rollkit.dynamics.hull_loop.threads`). The C11 (``data/c11/ship.json``) in ``RegularWave(6.0, 262.0)``,
1 500 s, one run, memory radiation, the default step; both timed alternately in the same process
(best of ``REPEAT``) and their roll compared. ``value`` is the ratio reference / fast (target 4).
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from rollkit.dynamics import hull_loop
from rollkit.dynamics.hull import HullSimulator, RegularWave
from rollkit.hydrostatics import pressure
from rollkit.ship import load_ship

C11 = Path(__file__).resolve().parents[1] / "data" / "c11" / "ship.json"
DURATION_S = 1500.0
REPEAT = 2


def _timed(sim: HullSimulator, wave: RegularWave, fast: bool) -> tuple[float, np.ndarray]:
    old = pressure._LEAN
    pressure._LEAN, sim.compiled = fast, fast
    try:
        t0 = time.perf_counter()
        r = sim.simulate(wave, duration_s=DURATION_S, analyse=False)
        return time.perf_counter() - t0, r["roll"].values
    finally:
        pressure._LEAN = old


def run() -> dict:
    """Time the reference and the fast path of a 6dof run (see the module docstring)."""
    if not hull_loop.available():
        return {"name": "6dof_speed", "value": float("nan"), "unit": "x", "target": 4.0, "passed": None,
                "details": "numba not available: only the reference path"}
    sim = HullSimulator(load_ship(C11), "6dof")
    wave = RegularWave(6.0, 262.0)
    sim.simulate(wave, duration_s=20.0, analyse=False)
    t_fast, t_ref = [], []
    before = dict(hull_loop.STEPS_RUN)
    for _ in range(REPEAT):
        tf, a = _timed(sim, wave, True)
        tr, b = _timed(sim, wave, False)
        t_fast.append(tf)
        t_ref.append(tr)
    diff = float(np.abs(a - b).max() / max(float(np.abs(b).max()), 1e-300))
    ratio = min(t_ref) / min(t_fast)
    threaded = hull_loop.STEPS_RUN["threaded"] - before["threaded"]
    one = hull_loop.STEPS_RUN["one_thread"] - before["one_thread"]
    share = threaded / max(threaded + one, 1)
    return {"name": "6dof_speed", "value": ratio, "unit": "x", "target": 4.0, "passed": bool(ratio >= 4.0),
            "details": f"reference {min(t_ref):.2f} s, fast {min(t_fast):.2f} s ({DURATION_S / min(t_fast):.0f}x real "
                       f"time) for {DURATION_S:.0f} s; {100 * share:.0f} % of the fast steps on "
                       f"{hull_loop.threads()} threads (the rest on one: no free core); roll differs by "
                       f"{diff:.1e} of its range"}
