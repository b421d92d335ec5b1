"""Issue 22 §4: the gz rung with Grim's effective wave against the 6dof rung, in the same run.

* Grim: the C11 (``data/c11/ship.json``), JONSWAP Hs 8 m, Tp 13 s, 200 components, following
  seas, 0 kn, 3 hours (10 800 s), Ikeda-free (radiation only) — once with the GZ tables cold
  (built for the run) and, best of ``REPEAT``, warm (the tables of a sea state are shared by
  its realisations).
* 6dof: the same ship in the same sea (its compiled loop, memory radiation) for ``SIX_S``
  seconds; its cost per simulated second times 10 800 s is the 3-hour figure
  (``bench_sea_6dof`` times the full 3 hours).

``value`` is (6dof seconds for 3 h) / (Grim warm seconds for 3 h), target 100.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

C11 = Path(__file__).resolve().parents[1] / "data" / "c11" / "ship.json"
DURATION_S = 10800.0
SIX_S = 300.0
REPEAT = 3


def run() -> dict:
    """Time both rungs (module docstring)."""
    from rollkit.core.seas import irregular_sea
    from rollkit.core.spectra import jonswap
    from rollkit.dynamics.grim import GrimSimulator
    from rollkit.dynamics.hull import GZSimulator, HullSimulator
    from rollkit.ship import load_ship

    ship = load_ship(C11)
    six = HullSimulator(ship, "6dof")
    gz = GZSimulator(ship, radiation_model=six.rad)
    sea = irregular_sea(jonswap(8.0, 13.0), components=200, seed=1)
    grim = GrimSimulator(gz)
    grim.run(sea, duration_s=60.0)                 # JIT compile (cached on disk after the first time)
    gz._tables.clear()
    t0 = time.perf_counter()
    grim.run(sea, duration_s=DURATION_S)
    cold = time.perf_counter() - t0
    warm = []
    for _ in range(REPEAT):
        t0 = time.perf_counter()
        r = grim.run(sea, duration_s=DURATION_S)
        warm.append(time.perf_counter() - t0)
    six.simulate(sea, duration_s=20.0, analyse=False)      # JIT and the sea's diffraction grid
    t0 = time.perf_counter()
    six.simulate(sea, duration_s=SIX_S, analyse=False)
    six_3h = (time.perf_counter() - t0) * DURATION_S / SIX_S
    ratio = six_3h / min(warm)
    return {"name": "grim_vs_6dof", "value": ratio, "unit": "x", "target": 100.0, "passed": bool(ratio >= 100.0),
            "details": f"Grim 3 h, 200 components: {min(warm):.2f} s warm, {cold:.2f} s with its GZ tables "
                       f"({r.amplitude_top_m:.1f} m top amplitude); 6dof in the same sea {six_3h:.1f} s for 3 h "
                       f"(from {SIX_S:.0f} s); largest roll {np.degrees(np.abs(r.roll).max()):.1f} deg"}


if __name__ == "__main__":  # pragma: no cover
    print(run())
