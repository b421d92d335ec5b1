"""Issue 23: the explorer's gz rung redraws within 0.5 s of a change (cached GZ tables).

The widget of ``notebooks/00_explore.ipynb`` (:func:`rollkit.viz.explorer.parametric_roll_explorer`)
on the C11, run synchronously (the callback in this thread, as the kernel runs it), the map
off; after a warm-up (the first wave's GZ table, the radiation model, the damping) the wave
height is moved five times between heights whose tables are cached, and each redraw's wall
time from the change to the trace and readout shown (``timing.total_s``) is recorded.
``value`` is the median [s]; ``details`` gives all five and the GZ panel's times. Timings
live here, not in tests (they flake on a loaded machine).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

C11 = Path(__file__).resolve().parents[1] / "data" / "c11" / "ship.json"
TARGET_S = 0.5
HEIGHTS_M = (7.0, 6.0, 7.0, 6.0, 7.0)


def run() -> dict:
    """Time the redraws (module docstring)."""
    from rollkit.viz.explorer import parametric_roll_explorer

    app = parametric_roll_explorer(str(C11), synchronous=True, map_enabled=False)
    try:
        app.controls["wave_height_m"].value = 7.0      # warm: both heights' tables built once
        app.controls["wave_height_m"].value = 6.0
        totals, panels = [], []
        for h in HEIGHTS_M:
            app.controls["wave_height_m"].value = h
            totals.append(app.timing.total_s)
            panels.append(app.timing.panels_s)
    finally:
        app.close()
    med = float(np.median(totals))
    return {"name": "explorer_gz_redraw", "value": med, "unit": "s", "target": TARGET_S,
            "passed": bool(med <= TARGET_S),
            "details": "trace+readout " + ", ".join(f"{t:.3f}" for t in totals) + " s; with the GZ panel "
                       + ", ".join(f"{t:.3f}" for t in panels) + " s (gz rung, default duration, cached tables)"}


if __name__ == "__main__":  # pragma: no cover
    print(run())
