"""The GZ-in-waves table of the ``gz`` rung: fast path against the reference path, in one run.

The C11 (``data/c11/ship.json``, its loading) in the paper's wave (H = 8 m, λ = Lpp), Smith
effect on, 40 crest positions over one wave length x 60 heels 0-60°: one
:func:`rollkit.hydrostatics.static.gz_in_waves` call with ``method="fast"`` (the default: the
table by edge spans and, with numba, the compiled balance) and one with
``method="reference"``, alternated, best of five each after a warm-up call of each (numba's
compilation or cache load and SciPy's import are not counted). ``value`` is the fast call's
wall time; ``details`` give the reference time, the ratio, the fast call's parts (the loading,
the section tables, the Newton balance and the rest), the calm-water table, the largest
difference of the two GZ tables and whether numba was in use.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from rollkit.hydrostatics import _gz_batch
from rollkit.hydrostatics import static as hs
from rollkit.hydrostatics.static import gz_in_waves
from rollkit.ship import load_ship

TARGET = 0.05  # [s]
N_CREST, N_HEEL, REPEAT = 40, 60, 5
C11 = Path(__file__).resolve().parents[1] / "data" / "c11" / "ship.json"


def _best(f, n: int = REPEAT) -> float:
    """Best wall time [s] of ``n`` calls."""
    walls = []
    for _ in range(n):
        start = time.perf_counter()
        f()
        walls.append(time.perf_counter() - start)
    return min(walls)


def run() -> dict:
    """Time both paths on the same table.

    Returns
    -------
    dict
        Benchmark result (see ``benchmarks/run.py``); ``value`` the fast path's time [s].
    """
    ship = load_ship(C11)
    heel = np.radians(np.linspace(0.0, 60.0, N_HEEL))
    crest = np.linspace(0.0, ship.lpp_m, N_CREST, endpoint=False)
    kw = dict(heel_rad=heel, wave_height_m=8.0, wave_length_m=ship.lpp_m, crest_x_m=crest, smith=True)
    fast = gz_in_waves(ship, **kw)
    ref = gz_in_waves(ship, method="reference", **kw)
    t_fast, t_ref = [], []
    for _ in range(REPEAT):   # alternate, so both see the same machine load
        t_fast.append(_best(lambda: gz_in_waves(ship, **kw), 1))
        t_ref.append(_best(lambda: gz_in_waves(ship, method="reference", **kw), 1))
    wall, wall_ref = min(t_fast), min(t_ref)
    # where the fast call's time goes: the loading (calm balance, shared with the reference),
    # the tables alone (the compiled solve with no crest positions) and the rest
    load = hs._loading(ship, displacement_m3=None, mass_kg=None, draft_m=None, trim_m=None, kg_m=None,
                       lcg_m=None, lpp_m=None, rho=None, quadrature="simpson", tol=1e-10, max_iter=60)
    t_load = _best(lambda: hs._loading(ship, displacement_m3=None, mass_kg=None, draft_m=None, trim_m=None,
                                       kg_m=None, lcg_m=None, lpp_m=None, rho=None, quadrature="simpson",
                                       tol=1e-10, max_iter=60))
    sec = load.sec
    if _gz_batch.available():
        c = np.cos(heel)
        t_tab = _best(lambda: _gz_batch.solve(sec.y, sec.z, heel, sec.x - load.x_ref, sec.weights,
                                              np.zeros((0, sec.x.size)), load.draft0 * c, load.tau0 * c,
                                              load.volume, 0.0, 1e-10, load.lpp, 1.0, 1.0, 60))
    else:
        t_tab = _best(lambda: _gz_batch.tabulate_numpy(sec.y, sec.z, heel))
    t_calm = _best(lambda: gz_in_waves(ship, heel_rad=heel, crest_x_m=[0.0]))
    gz, gz_ref = fast["gz"].values, ref["gz"].values
    diff = float(np.abs(gz - gz_ref).max())
    big = np.abs(gz_ref) > 1e-3   # relative where GZ is not near zero (there: the absolute difference)
    rel = float((np.abs(gz - gz_ref)[big] / np.abs(gz_ref)[big]).max())
    its = fast["iterations"].values
    details = (f"C11 {ship.hull.n_stations} stations x {ship.hull.y.shape[1]} points, {N_CREST} crests x "
               f"{N_HEEL} heels, Smith; numba {'on' if _gz_batch.available() else 'off'}; "
               f"reference {wall_ref * 1e3:.1f} ms, fast {wall * 1e3:.1f} ms, ratio {wall_ref / wall:.1f}x; "
               f"of the fast call: loading {t_load * 1e3:.1f} ms, section tables {t_tab * 1e3:.1f} ms, "
               f"Newton and the rest {(wall - t_load - t_tab) * 1e3:.1f} ms; calm table (1 crest) "
               f"{t_calm * 1e3:.1f} ms; "
               f"Newton iterations mean {its.mean():.2f}, max {its.max()}; "
               f"max |GZ fast - reference| {diff:.2e} m (relative {rel:.1e} where |GZ| > 1 mm)")
    return {"name": "gz_table", "value": wall, "unit": "s", "target": TARGET,
            "passed": bool(wall <= TARGET), "details": details}


if __name__ == "__main__":  # pragma: no cover
    print(run())
