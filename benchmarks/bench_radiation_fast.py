"""The C11's dense radiation model, fast paths against the reference (issue 21).

:meth:`rollkit.hydrodynamics.retardation.RadiationModel.from_ship` of the C11 at zero speed on the
default grid (:data:`~rollkit.hydrodynamics.retardation.DEFAULT_OMEGA`, 160 frequencies, 40
sections, 32 panels and the lid) — the strip theory and the kernels — timed IN THE SAME RUN,
alternating, with the reference (``frank._FAST = False``: the whole-array NumPy assembly
:func:`rollkit.hydrodynamics.strip.frank._influence`; ``retardation._FAST = False``: the complex
Filon weights on all 36 elements) and with the fast paths (the compiled assembly split among
threads, :func:`rollkit.hydrodynamics.strip.frank._threads`; the lean transforms; NumPy again
for either when numba is absent or ``ROLLKIT_NO_NUMBA=1``). A warm-up call on a small grid first
(imports, the E1 table, numba's cache). ``value`` is the fast path's best wall time of three [s],
target 1 s; the details give the reference's best of two, the ratio, the CPU times
(``process_time``), the fast build's parts (the strip theory, the model from it) and the largest
difference of A, B, A∞ and the kernels between the two (relative to each element's largest
magnitude).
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
    import rollkit.hydrodynamics.retardation as ret
    import rollkit.hydrodynamics.strip.frank as frank
    from rollkit.hydrodynamics.retardation import DEFAULT_OMEGA, RadiationModel
    from rollkit.hydrodynamics.strip.ship import ship_coefficients
    from rollkit.ship import load_ship

    ship = load_ship(SHIP)
    compiled = frank._ASSEMBLE is not None
    saved = frank._FAST, ret._FAST

    def switch(fast: bool) -> None:
        frank._FAST = fast and compiled
        ret._FAST = fast

    def build():
        return RadiationModel.from_ship(ship, 0.0)

    walls = {True: [], False: []}
    cpus = {True: [], False: []}
    out = {}
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            for fast in (True, False):
                switch(fast)
                RadiationModel.from_ship(ship, 0.0, omega=np.linspace(0.1, 2.0, 10))
            for fast in (True, False, True, False, True):     # alternating: the same load for both
                switch(fast)
                w, c, out[fast] = _time(build, 1)
                walls[fast].append(w)
                cpus[fast].append(c)
            switch(True)
            w0 = time.perf_counter()
            ds = ship_coefficients(ship, DEFAULT_OMEGA, 0.0)
            w1 = time.perf_counter()
            RadiationModel.from_strip(ds, 0.0, offset_m=(ship.lcg - ship.lpp_m / 2, 0.0, ship.zg_m))
            w2 = time.perf_counter()
    finally:
        frank._FAST, ret._FAST = saved
    i_f, i_r = int(np.argmin(walls[True])), int(np.argmin(walls[False]))
    t_fast, c_fast = walls[True][i_f], cpus[True][i_f]
    t_ref, c_ref = walls[False][i_r], cpus[False][i_r]
    diff = _max_difference(out[True], out[False])
    return {
        "name": "radiation_fast", "value": t_fast, "unit": "s", "target": TARGET,
        "passed": bool(t_fast <= TARGET and diff <= 1e-10),
        "details": (f"C11 RadiationModel.from_ship(U=0), {ship.sections.y.shape[0]} sections x "
                    f"160 frequencies; reference {t_ref:.2f} s (CPU {c_ref:.2f}), fast {t_fast:.2f} s "
                    f"(CPU {c_fast:.2f}), ratio {t_ref / t_fast:.1f}x; fast parts: strip theory "
                    f"{w1 - w0:.2f} s, model {w2 - w1:.2f} s; {frank._threads()} thread(s); "
                    f"{'numba' if compiled else 'no numba: NumPy assembly and weights'}; "
                    f"max |fast - ref| / scale {diff:.1e}"),
    }

if __name__ == "__main__":  # pragma: no cover
    print(run())
