"""Issue 22 §4: 3 hours of 6dof in a 200-component sea on one core (target ≤ 60 s).

The C11 (``data/c11/ship.json``), JONSWAP Hs 8 m, Tp 13 s, 200 components, following seas,
0 kn, memory radiation, the default step, one run; ``SIM_S`` seconds timed after a warm-up (JIT
compilation and the diffraction grid of the sea built), scaled to 10 800 s (the cost per
step is constant). Run with ``NUMBA_NUM_THREADS=1`` for the one-core figure (the irregular-sea
kernel is serial anyway). ``value`` is the 3-hour estimate [s].
"""

from __future__ import annotations

import time
from pathlib import Path

C11 = Path(__file__).resolve().parents[1] / "data" / "c11" / "ship.json"
SIM_S = 600.0
TARGET_S = 60.0


def run() -> dict:
    """Time the 6dof rung in an irregular sea (module docstring)."""
    from rollkit.core.seas import irregular_sea
    from rollkit.core.spectra import jonswap
    from rollkit.dynamics.hull import HullSimulator
    from rollkit.ship import load_ship

    sim = HullSimulator(load_ship(C11), "6dof")
    sea = irregular_sea(jonswap(8.0, 13.0), components=200, seed=1)
    t0 = time.perf_counter()
    sim.simulate(sea, duration_s=20.0, analyse=False)
    warm = time.perf_counter() - t0
    t0 = time.perf_counter()
    ds = sim.simulate(sea, duration_s=SIM_S, analyse=False)
    took = time.perf_counter() - t0
    est = took * 10800.0 / SIM_S
    return {"name": "sea_6dof_3h", "value": est, "unit": "s", "target": TARGET_S, "passed": bool(est <= TARGET_S),
            "details": f"{SIM_S:.0f} s simulated in {took:.2f} s (dt {ds.attrs['dt_s']:.3f} s, Python step loop, "
                       f"irregular-sea kernel with 4 exponentials); warm-up with the diffraction grid {warm:.1f} s"}


if __name__ == "__main__":  # pragma: no cover
    print(run())
