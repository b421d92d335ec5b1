"""Issue 21's Table 2 figure: the eight Table 2 runs as one 6dof batch, fast path against the reference, in one run.

The batch of ``benchmarks/bench_hull_simulator.py``: the C11 (``data/c11/ship.json``) at 0 kn in
the eight Table 2 waves (tests 309-316: λ/Lpp 0.8-1.4, H 6 and 8 m) as one
``HullSimulator.simulate(waves=[...])`` call, Ikeda's roll damping per run at its response
frequency, memory radiation, 1 500 s, the default step. The reference is the code the issue
measured (the previous compiled pressure kernel, ``rollkit.hydrostatics.pressure._LEAN = False``,
under the Python step loop, ``HullSimulator.compiled = False``); the fast path is the lean kernel
under the compiled step loop (:mod:`rollkit.dynamics.hull_loop`) with the threads
:func:`rollkit.dynamics.hull_loop.threads` allows (both cores of an idle 2-core machine; one under
pytest-xdist or ``NUMBA_NUM_THREADS=1``). Both are timed alternately in the same process (best of
``REPEAT``) and their trajectories compared (largest difference relative to each dof's range).
``value`` is the ratio reference / fast (target 4).
"""

from __future__ import annotations

import time
import warnings
from pathlib import Path

import numpy as np

from rollkit.dynamics import hull_loop
from rollkit.dynamics.hull import HullSimulator, RegularWave
from rollkit.hydrostatics import pressure
from rollkit.ship import load_ship

C11 = Path(__file__).resolve().parents[1] / "data" / "c11" / "ship.json"
DURATION_S = 1500.0
REPEAT = 2
TARGET = 4.0
DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")
#: Table 2 (READING.md): test, λ/Lpp, H [m] (all 0 kn)
TABLE2 = [(309, 0.8, 6.0), (310, 1.0, 6.0), (311, 1.2, 6.0), (312, 1.4, 6.0),
          (313, 0.8, 8.0), (314, 1.0, 8.0), (315, 1.2, 8.0), (316, 1.4, 8.0)]


def _timed(sim: HullSimulator, waves: list, dampers: list, fast: bool) -> tuple[float, np.ndarray]:
    old = pressure._LEAN
    pressure._LEAN, sim.compiled = fast, fast
    try:
        t0 = time.perf_counter()
        r = sim.simulate(waves=waves, roll_damping=dampers, duration_s=DURATION_S, analyse=False)
        return time.perf_counter() - t0, np.stack([r[d].values for d in DOFS])
    finally:
        pressure._LEAN = old
        sim.compiled = True


def run() -> dict:
    """Time the reference and the fast path of the Table 2 batch (see the module docstring).

    Returns
    -------
    dict
        ``name, value, unit, target, passed, details`` (``benchmarks/run.py``); ``value`` the
        ratio reference / fast.
    """
    if not hull_loop.available():
        return {"name": "table2_batch_speed", "value": float("nan"), "unit": "x", "target": TARGET,
                "passed": None, "details": "numba not available: only the reference path"}
    from rollkit.dynamics.ladder import response_frequency, roll_damping_for
    from rollkit.hydrodynamics.retardation import RadiationModel

    warnings.simplefilter("ignore")
    ship = load_ship(C11)
    rad = RadiationModel.from_ship(ship, 0.0)
    lpp = float(ship.lpp_m)
    waves = [RegularWave(h, r * lpp) for _, r, h in TABLE2]
    dampers = [roll_damping_for("ikeda", ship, rad, omega=response_frequency(ship, rad, w, 0.0)) for w in waves]
    sim = HullSimulator(ship, "6dof", radiation_model=rad)
    sim.simulate(waves=waves, roll_damping=dampers, duration_s=10.0, analyse=False)   # compile / load caches
    t_fast, t_ref = [], []
    before = dict(hull_loop.STEPS_RUN)
    for _ in range(REPEAT):   # alternate, so both see the same machine load
        tf, a = _timed(sim, waves, dampers, True)
        tr, b = _timed(sim, waves, dampers, False)
        t_fast.append(tf)
        t_ref.append(tr)
    scale = np.maximum(np.abs(b).max(axis=(1, 2), keepdims=True), 1e-300)
    diff = float(np.abs((a - b) / scale).max())
    fast, ref = min(t_fast), min(t_ref)
    ratio = ref / fast
    threaded = hull_loop.STEPS_RUN["threaded"] - before["threaded"]
    share = threaded / max(threaded + hull_loop.STEPS_RUN["one_thread"] - before["one_thread"], 1)
    return {"name": "table2_batch_speed", "value": ratio, "unit": "x", "target": TARGET,
            "passed": bool(ratio >= TARGET and diff < 1e-10),
            "details": (f"8 Table 2 runs x {DURATION_S:.0f} s, 6dof, one batch: reference {ref:.2f} s, fast "
                        f"{fast:.2f} s ({100 * share:.0f} % of the steps on {hull_loop.threads()} threads, the rest on one), "
                        f"ratio {ratio:.2f}; max trajectory "
                        f"difference {diff:.1e} of each dof's range")}


if __name__ == "__main__":  # pragma: no cover
    print(run())
