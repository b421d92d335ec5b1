"""Issue 22 §4: 3 hours of 6dof in a 200-component sea on one core (target ≤ 60 s).

The C11 (``data/c11/ship.json``), JONSWAP Hs 8 m, Tp 13 s, 200 components, following seas,
0 kn, memory radiation, the default step, one run; ``SIM_S`` seconds timed after a warm-up (JIT
compilation and the diffraction grid of the sea built), scaled to 10 800 s (the cost per
step is constant). The compiled block loop (:func:`rollkit.dynamics.hull_loop.hull_block` with
the sea's station wave and the irregular-sea kernel) is timed, and in the same run the Python
step loop (``HullSimulator.compiled = False``) on the same sea for the ratio (the machine may be
loaded: the 1-minute load average is reported, the two timings interleaved as
compiled, Python, compiled and the faster compiled one kept). Run with ``NUMBA_NUM_THREADS=1``
for the one-core figure (the irregular-sea kernel is serial anyway). ``value`` is the 3-hour
estimate of the compiled loop [s].
"""

from __future__ import annotations

import os
import time
from pathlib import Path

C11 = Path(__file__).resolve().parents[1] / "data" / "c11" / "ship.json"
SIM_S = 600.0
TARGET_S = 60.0


def run() -> dict:
    """Time the 6dof rung in an irregular sea, compiled and Python loops (module docstring)."""
    from rollkit.core.seas import irregular_sea
    from rollkit.core.spectra import jonswap
    from rollkit.dynamics import hull_loop
    from rollkit.dynamics.hull import HullSimulator
    from rollkit.ship import load_ship

    sim = HullSimulator(load_ship(C11), "6dof")
    sea = irregular_sea(jonswap(8.0, 13.0), components=200, seed=1)
    t0 = time.perf_counter()
    for compiled in (True, False):
        sim.compiled = compiled
        sim.simulate(sea, duration_s=20.0, analyse=False)
    warm = time.perf_counter() - t0
    took = {True: [], False: []}
    load = []
    steps0 = sum(hull_loop.STEPS_RUN.values())
    for compiled in (True, False, True):
        sim.compiled = compiled
        load.append(os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan"))
        t0 = time.perf_counter()
        ds = sim.simulate(sea, duration_s=SIM_S, analyse=False)
        took[compiled].append(time.perf_counter() - t0)
    sim.compiled = True
    compiled_ran = sum(hull_loop.STEPS_RUN.values()) > steps0
    fast, slow = min(took[True]), took[False][0]
    est = fast * 10800.0 / SIM_S
    est_py = slow * 10800.0 / SIM_S
    loop = "compiled block loop" if compiled_ran else "Python step loop (numba absent)"
    return {"name": "sea_6dof_3h", "value": est, "unit": "s", "target": TARGET_S, "passed": bool(est <= TARGET_S),
            "details": f"{SIM_S:.0f} s simulated in {fast:.2f} s (dt {ds.attrs['dt_s']:.3f} s, {loop}, irregular-sea "
                       f"kernel with 4 exponentials); the Python step loop in the same run {slow:.2f} s (3 h "
                       f"{est_py:.1f} s, {slow / fast:.2f}x); 1-min load average {max(load):.2f} on "
                       f"{os.cpu_count()} cores, NUMBA_NUM_THREADS={os.environ.get('NUMBA_NUM_THREADS', 'unset')}; "
                       f"warm-up with the diffraction grid {warm:.1f} s"}


if __name__ == "__main__":  # pragma: no cover
    print(run())
