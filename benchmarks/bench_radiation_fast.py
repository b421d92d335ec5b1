"""The C11's dense radiation model, compiled Frank assembly against the NumPy reference (issue 21).

:meth:`rollkit.hydrodynamics.retardation.RadiationModel.from_ship` of the C11 at zero speed on the
default grid (:data:`~rollkit.hydrodynamics.retardation.DEFAULT_OMEGA`, 160 frequencies, 40
sections, 32 panels and the lid) — the strip theory and the kernels — timed IN THE SAME RUN with
the reference assembly (``frank._FAST = False``: :func:`rollkit.hydrodynamics.strip.frank._influence`
on whole arrays) and with the fast one (the compiled loop; the NumPy path again when numba is
absent or ``ROLLKIT_NO_NUMBA=1``). A warm-up call on a small grid first (imports, the E1 table,
numba's cache). ``value`` is the fast path's best wall time of two [s], target 1 s; the details
give the reference's, the ratio, the CPU times (``process_time``) and the largest difference of
A, B, A∞ and the kernels between the two (relative to each element's largest magnitude).
"""

from __future__ import annotations

import time
import warnings
from pathlib import Path

import numpy as np

TARGET = 1.0  # [s]
SHIP = Path(__file__).resolve().parents[1] / "data" / "c11" / "ship.json"


def _time(fn, repeat: int) -> tuple[float, float, object]:
    walls, cpus, out = [], [], None
    for _ in range(repeat):
        w0, c0 = time.perf_counter(), time.process_time()
        out = fn()
        walls.append(time.perf_counter() - w0)
        cpus.append(time.process_time() - c0)
    i = int(np.argmin(walls))
    return walls[i], cpus[i], out


def _max_difference(a, b) -> float:
    worst = 0.0
    for key in ("added_mass", "damping", "a_inf", "kernel"):
        x, y = getattr(a, key), getattr(b, key)
        scale = np.abs(y).max(axis=0) if y.ndim == 3 else np.abs(y)
        scale = np.where(scale > 0, scale, 1.0)
        worst = max(worst, float(np.max(np.abs(x - y) / scale)))
    return worst


def run() -> dict:
    """Time the reference and the fast build of the C11's radiation model.

    Returns
    -------
    dict
        Benchmark result (see ``benchmarks/run.py``); ``value`` in seconds.
    """
    import rollkit.hydrodynamics.strip.frank as frank
    from rollkit.hydrodynamics.retardation import RadiationModel
    from rollkit.ship import load_ship

    ship = load_ship(SHIP)
    compiled = frank._ASSEMBLE is not None
    saved = frank._FAST
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            for fast in (True, False):
                frank._FAST = fast
                RadiationModel.from_ship(ship, 0.0, omega=np.linspace(0.1, 2.0, 10))
            frank._FAST = False
            t_ref, c_ref, ref = _time(lambda: RadiationModel.from_ship(ship, 0.0), 1)
            frank._FAST = True
            t_fast, c_fast, fast = _time(lambda: RadiationModel.from_ship(ship, 0.0), 2)
    finally:
        frank._FAST = saved
    diff = _max_difference(fast, ref)
    return {
        "name": "radiation_fast", "value": t_fast, "unit": "s", "target": TARGET,
        "passed": bool(t_fast <= TARGET and diff <= 1e-10),
        "details": (f"C11 RadiationModel.from_ship(U=0), {ship.sections.y.shape[0]} sections x "
                    f"160 frequencies; reference {t_ref:.2f} s (CPU {c_ref:.2f}), fast {t_fast:.2f} s "
                    f"(CPU {c_fast:.2f}), ratio {t_ref / t_fast:.1f}x; "
                    f"{'numba' if compiled else 'no numba: NumPy assembly'}; max |fast - ref| / scale {diff:.1e}"),
    }


if __name__ == "__main__":  # pragma: no cover
    print(run())
