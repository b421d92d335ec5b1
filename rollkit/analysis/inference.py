"""A ship inferred from measured steady amplitudes, and its predictions of tests it was not fitted to.

Table 2 of Turk, Prpić-Oršić & Guedes Soares gives eight measured steady roll amplitudes of
the C11 — the only real numbers of that ship in waves. :func:`leave_one_out` asks what they say
about the ship the way the hull diagnosis does (:func:`rollkit.analysis.hull_diagnosis.diagnose_hull`
on amplitude-only runs, :func:`rollkit.analysis.hull_diagnosis.amplitude_runs`), with the
evidence for each fold kept apart from the test it predicts:

1. for each test *k*: the diagnosis on the other tests (every prediction from 2° and from 25°,
   compared with the branch the measurement can be on) names a cause on the candidate menu
   asked for, or — when its best candidate is not named (``unexplained``: the noise model still
   rejects it) — the best candidate is taken anyway and flagged ``named = False``;
2. that extension is written as a ship file (:func:`rollkit.analysis.extended_ship.write_extended_ship`,
   what ``rollkit diagnose --write-ship`` writes) and test *k* simulated on it with
   :func:`rollkit.dynamics.ladder.simulate_ship` (what ``rollkit simulate --ship`` runs), from
   2° and from 25°; both branches are kept and the measurement compared with the branch it can be
   on (:func:`rollkit.analysis.branches.compare_with_branches`);
3. the same on all tests gives the inferred ship (``fold = "all"``), which is not a prediction.

The menus: :data:`PHYSICAL` (properties a ship file can carry: k_xx, KG, the flare, the bilge,
bilge-keel effectiveness) and :data:`FULL` (those and the free corrections of the GZ in waves),
so that the held-out errors say whether a physical cause predicts as well as a free correction.
"""

from __future__ import annotations

import math
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
import xarray as xr

__all__ = ["FULL", "PHYSICAL", "leave_one_out"]

#: The physical candidates (a ship file carries each: rollkit.analysis.extended_ship).
PHYSICAL = ("kxx", "kg", "flare", "bilge", "bilge_keel")
#: The physical candidates and the free GZ corrections (the gz rung's model_changes).
FULL = PHYSICAL + ("gz_shape", "mean_gm_shift", "gm_modulation")


def _parameters(result) -> tuple[str, dict[str, float], bool]:
    """The fold's extension: the named cause, or the best candidate when none was named."""
    if result.cause not in ("none", "unexplained"):
        return result.cause, dict(result.parameters), True
    best = result.best_candidate
    if not best:
        return "none", {}, False
    values = best.get("values") or ({best["parameter"]: best["value"]} if best.get("parameter") else {})
    return best["cause"], dict(values), False


def leave_one_out(ship_path: str | Path, table: xr.Dataset, *, candidates: Sequence[str] = PHYSICAL,
                  roll_damping: str = "ikeda", coefficients: dict | None = None,
                  predict_damping: Sequence[str] = ("ikeda",), predict_coefficients: dict | None = None,
                  duration_s: float = 1200.0, model=None, radiation=None, folds: Sequence[str] | None = None,
                  ship_dir: str | Path | None = None, progress: Callable[[str], None] | None = None) -> xr.Dataset:
    """Leave-one-out inference of the ship from measured amplitudes (module docstring).

    Parameters
    ----------
    ship_path : path-like
        The analyst's ship file.
    table : xarray.Dataset
        :func:`rollkit.core.amplitude_table.read_amplitude_table` (e.g. ``read_table2()``).
    candidates : sequence of str
        The diagnosis's menu (:data:`PHYSICAL`, :data:`FULL` or any subset of its candidates).
    roll_damping : {"ikeda", "coefficients"}
        The diagnosis's damping (amplitudes alone do not measure it); ``coefficients`` takes
        ``coefficients`` (``nu, alpha, beta[, omega]``, as a damping file).
    predict_damping : sequence of {"ikeda", "blended", "decay", "coefficients"}
        The dampings each held-out test is simulated with on the fold's ship (``decay`` and
        ``coefficients`` take ``predict_coefficients``).
    duration_s : float
        Simulated length of every run [s].
    model : rollkit.analysis.hull_diagnosis.HullModel, optional
        Shared across folds (its GZ tables are computed once); built when absent.
    folds : sequence of str, optional
        The tests to hold out (default all, then ``"all"``: the fit on every test).
    ship_dir : path-like, optional
        Where the folds' ship files are written (default a temporary folder, removed).

    Returns
    -------
    xarray.Dataset
        Over ``fold`` (the held-out test, or ``"all"``) and ``damping``: ``cause``, ``named``,
        the fitted parameters (one variable per parameter, NaN where the fold's extension has
        none), ``measured`` [rad] and, per damping, ``small``/``large`` [rad] (the held-out
        test's steady amplitudes from 2° and 25°; for ``"all"``: NaN), ``compared_branch``,
        ``predicted`` [rad] (the compared branch), ``error`` [rad] and ``rolls`` (the compared
        branch sustains parametric roll).
    """
    from rollkit.analysis.branches import LARGE_ROLL0_RAD, SMALL_ROLL0_RAD, compare_with_branches
    from rollkit.analysis.extended_ship import write_extended_ship
    from rollkit.analysis.hull_diagnosis import HullModel, amplitude_runs, diagnose_hull
    from rollkit.core.signals import steady_state
    from rollkit.dynamics.hull import RegularWave
    from rollkit.dynamics.ladder import simulate_ship
    from rollkit.hydrodynamics.retardation import RadiationModel
    from rollkit.ship import load_ship

    say = progress or (lambda _m: None)
    ship_path = Path(ship_path)
    ship = load_ship(ship_path)
    tests = [str(t) for t in table["test"].values]
    waves = [RegularWave(float(table["wave_height"].sel(test=t)), float(table["wave_length"].sel(test=t)),
                         heading_rad=float(table["heading"].sel(test=t))) for t in tests]
    measured = np.array([float(table["roll_amplitude"].sel(test=t)) for t in tests])
    sigma = np.array([float(table["sigma"].sel(test=t)) for t in tests])
    folds = list(tests) + ["all"] if folds is None else [str(f) for f in folds]
    unknown = [f for f in folds if f != "all" and f not in tests]
    if unknown:
        raise ValueError(f"leave_one_out: fold(s) {', '.join(unknown)} not among the table's tests {', '.join(tests)}")
    if model is None:
        rad = radiation if radiation is not None else RadiationModel.from_ship(ship, 0.0)
        model = HullModel(ship, rad, roll_damping=roll_damping, coefficients=coefficients)
    rad = model.rad
    tmp = tempfile.TemporaryDirectory() if ship_dir is None else None
    out_dir = Path(tmp.name if tmp is not None else ship_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    rows = []
    try:
        for fold in folds:
            keep = [j for j, t in enumerate(tests) if t != fold]
            runs = [r for r, j in zip(amplitude_runs(measured[keep], [waves[j] for j in keep], sigma_rad=1.0,
                                                     names=[tests[j] for j in keep]), keep)]
            for r, j in zip(runs, keep):
                r.amplitude_sigma = float(sigma[j])
            res = diagnose_hull(ship, [], runs, model=model, candidates=list(candidates), loo=False,
                                duration_s=duration_s)
            cause, params, named = _parameters(res)
            say(f"fold {fold}: {res.cause} -> {cause} {params}")
            row = {"fold": fold, "cause": cause, "answer": res.cause, "named": named, "params": params,
                   "chi2": float(res.chi2["final"]), "n_obs": int(res.chi2["n_obs"]), "pred": {}}
            fold_ship = ship
            if cause != "none" and params:
                written = write_extended_ship(ship_path, cause,
                                              params, out_dir / f"fold_{fold}.json")
                fold_ship = load_ship(written.path)
            if fold != "all":
                j = tests.index(fold)
                for kind in predict_damping:
                    coef = predict_coefficients if kind in ("decay", "coefficients") else None
                    amps, caps, sett, ons = [], [], [], []
                    for x0 in (SMALL_ROLL0_RAD, LARGE_ROLL0_RAD):
                        ds = simulate_ship(fold_ship, rung="gz", roll_damping=kind, coefficients=coef, wave=waves[j],
                                           duration_s=duration_s, roll0_rad=x0, radiation_model=rad)
                        a = float(ds["steady_amplitude"].values.ravel()[0])
                        if not math.isfinite(a) and not bool(ds["capsized"].values.ravel()[0]):
                            # not settled (a beating roll): the amplitude of its last cycles, flagged unsettled
                            a = float(steady_state(ds["time"].values, ds["roll"].values[0],
                                                   waves[j].encounter_frequency(0.0)).amplitude)
                        amps.append(a)
                        caps.append(bool(ds["capsized"].values.ravel()[0]))
                        sett.append(bool(ds["settled"].values.ravel()[0]))
                        ons.append(bool(ds["onset_found"].values.ravel()[0]))
                    pick = lambda k: {"amplitude": np.array([amps[k]]), "settled": np.array([sett[k]]),  # noqa: E731
                                      "onset_found": np.array([ons[k]]), "capsized": np.array([caps[k]])}
                    cmp = compare_with_branches(pick(0), pick(1), measured[[j]], capsize_angle_rad=model.capsize)
                    branch = str(cmp["compared_branch"][0])
                    row["pred"][kind] = {"small": amps[0], "large": amps[1], "branch": branch,
                                         "predicted": float(cmp["branch_amplitude"][0]),
                                         "error": float(cmp["branch_error"][0]),
                                         "rolls": bool(cmp["sustained_large" if branch == "large"
                                                           else "sustained_small"][0])}
            rows.append(row)
    finally:
        if tmp is not None:
            tmp.cleanup()
    return _dataset(rows, tests, measured, list(predict_damping), list(candidates), roll_damping)


def _dataset(rows: list[dict], tests: list[str], measured: np.ndarray, dampings: list[str],
             candidates: list[str], roll_damping: str) -> xr.Dataset:
    folds = [r["fold"] for r in rows]
    names = sorted({k for r in rows for k in r["params"]})
    meas = np.array([measured[tests.index(f)] if f != "all" else np.nan for f in folds])
    data = {
        "cause": ("fold", np.array([r["cause"] for r in rows], dtype=object),
                  {"long_name": "the fold's extension (the named cause, or the best candidate when none was named)",
                   "units": "1"}),
        "answer": ("fold", np.array([r["answer"] for r in rows], dtype=object),
                   {"long_name": "the diagnosis's answer on the fold's tests", "units": "1"}),
        "named": ("fold", np.array([r["named"] for r in rows]),
                  {"long_name": "the extension was named (else the best candidate, not named)", "units": "1"}),
        "chi2": ("fold", np.array([r["chi2"] for r in rows]), {"long_name": "chi2 of the fold's final model",
                                                                "units": "1"}),
        "n_obs": ("fold", np.array([r["n_obs"] for r in rows]), {"long_name": "observables of the fold",
                                                                  "units": "1"}),
        "measured": ("fold", meas, {"long_name": "measured steady amplitude of the held-out test", "units": "rad"}),
    }
    for n in names:
        data[f"param_{n}"] = ("fold", np.array([r["params"].get(n, np.nan) for r in rows], float),
                              {"long_name": f"fitted parameter {n} of the fold's extension (NaN: not in it)",
                               "units": "m" if n.endswith("_m") else "1"})
    shape = (len(folds), len(dampings))
    for key, long, units, kind in (("small", "held-out steady amplitude from 2 deg", "rad", float),
                                   ("large", "held-out steady amplitude from 25 deg", "rad", float),
                                   ("predicted", "held-out amplitude of the branch the measurement is compared with",
                                    "rad", float),
                                   ("error", "predicted minus measured", "rad", float),
                                   ("rolls", "the compared branch sustains parametric roll", "1", bool),
                                   ("compared_branch", "small, large or both (branches coincide)", "1", object)):
        fill = np.nan if kind is float else (False if kind is bool else "")
        arr = np.full(shape, fill, dtype=kind)
        for i, r in enumerate(rows):
            for d, kind_name in enumerate(dampings):
                p = r["pred"].get(kind_name)
                if p is not None:
                    arr[i, d] = p["branch" if key == "compared_branch" else key]
        data[key] = (("fold", "damping"), arr, {"long_name": long, "units": units})
    return xr.Dataset(data, coords={"fold": folds, "damping": dampings},
                      attrs={"candidates": ",".join(candidates), "inference_damping": roll_damping,
                             "measured": "Table 2's steady amplitudes (measured)",
                             "reconstructed": "the hull and loading of the analyst's ship file",
                             "synthetic": "none of the inputs (decay-based damping: synthetic decays)"})
