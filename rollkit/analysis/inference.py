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

__all__ = ["FULL", "PHYSICAL", "PHYSICAL_RANGES", "branch_prediction", "in_physical_ranges", "leave_one_out",
           "predict_folds", "predict_table"]

#: The ranges an inferred C11 must respect to be a ship one could build (data/README.md says where
#: each stands): dry roll radius over the beam — the 2008 IS Code's weather-criterion C gives the
#: *virtual* radius C B ≈ 0.33 B for this ship (0.285 B dry with strip theory's A44); 0.25–0.40 B dry
#: is our working range for containerships (no citable public source in the stored material); the
#: flare factor of rollkit.geometry.transforms (0: wall-sided; 1.5: the reconstruction's 40°/45°
#: ends at 52°/56°); the midship bilge radius [m] (the reconstruction's 3.9 m; ±50 %, ours); the
#: upright GM within ±0.4 m of Table 1's 0.993 m (a KG change moves it; a larger one contradicts the
#: stated GM rather than reading it).
PHYSICAL_RANGES = {"kxx_over_beam": (0.25, 0.40), "flare_factor": (0.0, 1.5), "bilge_radius_m": (2.0, 5.9),
                   "gm_change_m": (-0.4, 0.4)}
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
                  ship_dir: str | Path | None = None, progress: Callable[[str], None] | None = None,
                  decay_source: Callable | None = None) -> xr.Dataset:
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
        The dampings each held-out test is simulated with on the fold's ship (``coefficients``
        takes ``predict_coefficients``; so does ``decay`` when they are given, else
        ``decay_source(fold_ship, radiation)``, e.g.
        :func:`rollkit.lab.decay.synthetic_decay_coefficients`: synthetic decays at the fold
        ship's own period).
    duration_s : float
        Simulated length of every run [s].
    model : rollkit.analysis.hull_diagnosis.HullModel, optional
        Shared across folds (its GZ tables are computed once); built when absent.
    folds : sequence of str, optional
        The tests to hold out (default all, then ``"all"``: the fit on every test).
    decay_source : callable, optional
        ``(ship, radiation) -> coefficients`` of the ``decay`` damping of a fold's ship (needed for
        ``predict_damping`` ``decay`` without ``predict_coefficients``).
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
    from rollkit.analysis.extended_ship import write_extended_ship
    from rollkit.analysis.hull_diagnosis import HullModel, amplitude_runs, diagnose_hull
    from rollkit.hydrodynamics.retardation import RadiationModel
    from rollkit.ship import load_ship

    say = progress or (lambda _m: None)
    ship_path = Path(ship_path)
    ship = load_ship(ship_path)
    tests, waves, measured, sigma = _table_runs(table)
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
            runs = amplitude_runs(measured[keep], [waves[j] for j in keep], sigma_rad=1.0,
                                  names=[tests[j] for j in keep])
            for r, j in zip(runs, keep):   # each test's own uncertainty (amplitude_runs takes one)
                r.amplitude_sigma = float(sigma[j])
            res = diagnose_hull(ship, [], runs, model=model, candidates=list(candidates), loo=False,
                                duration_s=duration_s)
            cause, params, named = _parameters(res)
            say(f"fold {fold}: {res.cause} -> {cause} {params}")
            row = {"fold": fold, "cause": cause, "answer": res.cause, "named": named, "params": params,
                   "chi2": float(res.chi2["final"]), "n_obs": int(res.chi2["n_obs"]), "pred": {}}
            fold_ship = ship
            if cause != "none" and params:
                written = write_extended_ship(ship_path, cause, params, out_dir / f"fold_{fold}.json",
                                              source="rollkit.analysis.inference.leave_one_out (the library "
                                                     "of rollkit diagnose --write-ship)")
                fold_ship = load_ship(written.path)
            if fold != "all":
                j = tests.index(fold)
                for kind in predict_damping:
                    coef = predict_coefficients if kind in ("decay", "coefficients") else None
                    if kind == "decay" and coef is None:
                        coef = _decay_of(decay_source, fold_ship, rad)
                    row["pred"][kind] = branch_prediction(fold_ship, waves[j], float(measured[j]), roll_damping=kind,
                                                          coefficients=coef, radiation_model=rad,
                                                          duration_s=duration_s, capsize_angle_rad=model.capsize)
            rows.append(row)
    finally:
        if tmp is not None:
            tmp.cleanup()
    return _dataset(rows, tests, measured, list(predict_damping), list(candidates), roll_damping)


def in_physical_ranges(ship_path: str | Path, base_ship_path: str | Path) -> dict[str, tuple[float, bool]]:
    """A ship file's k_xx/B, flare factor, bilge radius and GM change against :data:`PHYSICAL_RANGES`.

    ``base_ship_path`` is the file it was inferred from (the flare factor and the GM change are
    relative to it; the flare factor is read back from the offsets: the median ratio of the
    half-breadths' excess over the waterline breadth, 1 when the hull is the base's).

    Returns
    -------
    dict
        Quantity -> (value, inside its range).
    """
    from rollkit.geometry.transforms import bilge_radius_m
    from rollkit.ship import load_ship

    ship, base = load_ship(ship_path), load_ship(base_ship_path)
    out = {}
    kb = float(ship.kxx_m) / float(ship.beam_m)
    out["kxx_over_beam"] = kb
    f = 1.0
    if ship.hull.n_stations == base.hull.n_stations and not np.array_equal(ship.hull.y, base.hull.y):
        zw = base.hull.waterline_height(base.draft_m, base.trim_m, base.lpp_m)
        ratios = []
        for i in range(base.hull.n_stations):
            _x, y0, z0 = base.hull.station(i)
            _x, y1, z1 = ship.hull.station(i)
            yw = float(np.interp(zw[i], z0, y0))
            top0, top1 = float(np.interp(z0[-1], z0, y0)) - yw, float(np.interp(z0[-1], z1, y1)) - yw
            if abs(top0) > 0.5:
                ratios.append(top1 / top0)
        f = float(np.median(ratios)) if ratios else 1.0
    out["flare_factor"] = f
    out["bilge_radius_m"] = bilge_radius_m(ship.hull, ship.hull.waterline_height(ship.draft_m, ship.trim_m,
                                                                                  ship.lpp_m))
    out["gm_change_m"] = float(ship.gm_m) - float(base.gm_m)
    return {k: (v, PHYSICAL_RANGES[k][0] - 1e-9 <= v <= PHYSICAL_RANGES[k][1] + 1e-9) for k, v in out.items()}


def _table_runs(table: xr.Dataset) -> tuple[list[str], list, np.ndarray, np.ndarray]:
    """An amplitude table's test names, regular waves, measured amplitudes [rad] and uncertainties [rad]."""
    from rollkit.dynamics.hull import RegularWave

    tests = [str(t) for t in table["test"].values]
    waves = [RegularWave(float(table["wave_height"].sel(test=t)), float(table["wave_length"].sel(test=t)),
                         heading_rad=float(table["heading"].sel(test=t))) for t in tests]
    measured = np.array([float(table["roll_amplitude"].sel(test=t)) for t in tests])
    sigma = np.array([float(table["sigma"].sel(test=t)) for t in tests])
    return tests, waves, measured, sigma


def branch_prediction(ship, wave, measured_rad: float, *, roll_damping: str = "ikeda", coefficients: dict | None = None,
                      radiation_model=None, duration_s: float = 1200.0,
                      capsize_angle_rad: float = math.radians(80.0)) -> dict:
    """One test simulated on the gz rung from 2° and from 25° and compared with its measurement.

    :func:`rollkit.dynamics.ladder.simulate_ship` (what ``rollkit simulate --ship ... --rung gz``
    runs) twice; a run that does not settle (a beating roll) scores the amplitude of its last
    cycles. :func:`rollkit.analysis.branches.compare_with_branches` takes the branch the
    measurement can be on.

    Returns
    -------
    dict
        ``small``, ``large`` [rad] (the two starts' amplitudes), ``branch`` (``small``/``large``/
        ``both``), ``predicted`` [rad], ``error`` [rad], ``rolls`` (the compared branch
        sustains parametric roll) and ``onset_small_s``, ``onset_large_s`` (the onset of each
        start's roll [s], NaN where none is found).
    """
    from rollkit.analysis.branches import LARGE_ROLL0_RAD, SMALL_ROLL0_RAD, compare_with_branches
    from rollkit.core.signals import steady_state
    from rollkit.dynamics.ladder import simulate_ship

    runs, onsets = [], []
    for x0 in (SMALL_ROLL0_RAD, LARGE_ROLL0_RAD):
        ds = simulate_ship(ship, rung="gz", roll_damping=roll_damping, coefficients=coefficients, wave=wave,
                           duration_s=duration_s, roll0_rad=x0, radiation_model=radiation_model,
                           capsize_angle_rad=capsize_angle_rad)
        cap = bool(ds["capsized"].values.ravel()[0])
        a = float(ds["steady_amplitude"].values.ravel()[0])
        if not math.isfinite(a) and not cap:
            a = float(steady_state(ds["time"].values, ds["roll"].values[0], wave.encounter_frequency(0.0)).amplitude)
        onsets.append(float(ds["onset_time"].values.ravel()[0]))
        runs.append({"amplitude": np.array([a]), "settled": np.array([bool(ds["settled"].values.ravel()[0])]),
                     "onset_found": np.array([bool(ds["onset_found"].values.ravel()[0])]),
                     "capsized": np.array([cap])})
    cmp = compare_with_branches(runs[0], runs[1], np.array([measured_rad]), capsize_angle_rad=capsize_angle_rad)
    branch = str(cmp["compared_branch"][0])
    return {"small": float(runs[0]["amplitude"][0]), "large": float(runs[1]["amplitude"][0]), "branch": branch,
            "onset_small_s": onsets[0], "onset_large_s": onsets[1],
            "predicted": float(cmp["branch_amplitude"][0]), "error": float(cmp["branch_error"][0]),
            "rolls": bool(cmp["sustained_large" if branch == "large" else "sustained_small"][0])}


def predict_table(ship_path: str | Path, table: xr.Dataset, *, dampings: Sequence[str] = ("ikeda",),
                  coefficients: dict | None = None, duration_s: float = 1200.0, radiation_model=None) -> xr.Dataset:
    """Every test of an amplitude table on one ship file, both branches, per damping (not a prediction:
    use it on a ship fitted to other data, e.g. the standard model on the inferred ship).

    Returns
    -------
    xarray.Dataset
        Over ``test`` and ``damping``: ``measured``, ``small``, ``large``, ``predicted``, ``error``
        [rad], ``rolls``, ``compared_branch``; attrs ``mae_<damping>_deg`` and
        ``mean_error_<damping>_deg`` (signed: positive = too high).
    """
    from rollkit.hydrodynamics.retardation import RadiationModel
    from rollkit.ship import load_ship

    ship = load_ship(ship_path)
    rad = radiation_model if radiation_model is not None else RadiationModel.from_ship(ship, 0.0)
    tests, waves, measured, _sigma = _table_runs(table)
    keys = ("small", "large", "predicted", "error", "rolls", "branch", "onset_small_s")
    got = {k: np.empty((len(tests), len(dampings)), dtype=object) for k in keys}
    for i, (w, m) in enumerate(zip(waves, measured)):
        for d, kind in enumerate(dampings):
            p = branch_prediction(ship, w, float(m), roll_damping=kind,
                                  coefficients=coefficients if kind in ("decay", "coefficients") else None,
                                  radiation_model=rad, duration_s=duration_s)
            for k in keys:
                got[k][i, d] = p[k]
    dims = ("test", "damping")
    ds = xr.Dataset(
        {"measured": ("test", measured, {"long_name": "measured steady amplitude", "units": "rad"}),
         "small": (dims, got["small"].astype(float), {"long_name": "steady amplitude from 2 deg", "units": "rad"}),
         "large": (dims, got["large"].astype(float), {"long_name": "steady amplitude from 25 deg", "units": "rad"}),
         "predicted": (dims, got["predicted"].astype(float),
                       {"long_name": "amplitude of the branch the measurement is compared with", "units": "rad"}),
         "error": (dims, got["error"].astype(float), {"long_name": "simulated minus measured", "units": "rad"}),
         "rolls": (dims, got["rolls"].astype(bool), {"long_name": "the compared branch sustains parametric roll",
                                                     "units": "1"}),
         "compared_branch": (dims, got["branch"], {"long_name": "small, large or both", "units": "1"}),
         "onset_small": (dims, got["onset_small_s"].astype(float),
                         {"long_name": "onset of parametric roll from 2 deg (NaN: none)", "units": "s"})},
        coords={"test": tests, "damping": list(dampings)}, attrs={"ship": str(ship_path)})
    for d, kind in enumerate(dampings):
        e = ds["error"].values[:, d]
        ds.attrs[f"mae_{kind}_deg"] = float(np.degrees(np.mean(np.abs(e))))
        ds.attrs[f"mean_error_{kind}_deg"] = float(np.degrees(np.mean(e)))
    return ds


def _decay_of(source: Callable | None, ship, rad) -> dict:
    if source is None:
        raise ValueError("decay damping of a fold's ship: give predict_coefficients or a decay_source (e.g. "
                         "rollkit.lab.decay.synthetic_decay_coefficients)")
    return source(ship, rad)


def predict_folds(loo: xr.Dataset, ship_path: str | Path, table: xr.Dataset, dampings: Sequence[str], *,
                  coefficients: dict | None = None, duration_s: float = 1200.0, radiation_model=None,
                  decay_source: Callable | None = None) -> xr.Dataset:
    """Held-out predictions of stored folds with more dampings (the folds' extensions are not refitted).

    Each fold's ship is written again from its stored cause and parameters
    (:func:`rollkit.analysis.extended_ship.write_extended_ship`) and its held-out test simulated
    with every damping in ``dampings`` (``decay`` without ``coefficients``: ``decay_source(ship,
    radiation)``, e.g. :func:`rollkit.lab.decay.synthetic_decay_coefficients`). Returns ``loo`` with those dampings
    added (or replaced) along ``damping``.
    """
    from rollkit.analysis.extended_ship import write_extended_ship
    from rollkit.hydrodynamics.retardation import RadiationModel
    from rollkit.ship import load_ship

    ship_path = Path(ship_path)
    base = load_ship(ship_path)
    rad = radiation_model if radiation_model is not None else RadiationModel.from_ship(base, 0.0)
    tests, waves, measured, _sigma = _table_runs(table)
    names = [str(v)[len("param_"):] for v in loo.data_vars if str(v).startswith("param_")]
    new = {k: np.full((loo.sizes["fold"], len(dampings)), np.nan if k not in ("rolls", "compared_branch") else
                      (False if k == "rolls" else ""), dtype=float if k not in ("rolls", "compared_branch") else
                      (bool if k == "rolls" else object))
           for k in ("small", "large", "predicted", "error", "rolls", "compared_branch")}
    with tempfile.TemporaryDirectory() as tmp:
        for i, fold in enumerate(str(f) for f in loo["fold"].values):
            if fold == "all":
                continue
            cause = str(loo["cause"].values[i])
            params = {n: float(loo[f"param_{n}"].values[i]) for n in names
                      if math.isfinite(float(loo[f"param_{n}"].values[i]))}
            ship = base
            if cause != "none" and params:
                ship = load_ship(write_extended_ship(ship_path, cause, params, Path(tmp) / f"fold_{fold}.json").path)
            j = tests.index(fold)
            for d, kind in enumerate(dampings):
                coef = coefficients if kind in ("decay", "coefficients") else None
                if kind == "decay" and coef is None:
                    coef = _decay_of(decay_source, ship, rad)
                p = branch_prediction(ship, waves[j], float(measured[j]), roll_damping=kind, coefficients=coef,
                                      radiation_model=rad, duration_s=duration_s)
                for k in new:
                    new[k][i, d] = p["branch" if k == "compared_branch" else k]
    add = xr.Dataset({k: (("fold", "damping"), v, dict(loo[k].attrs)) for k, v in new.items()},
                     coords={"fold": loo["fold"].values, "damping": list(dampings)})
    keep = [str(d) for d in loo["damping"].values if str(d) not in dampings]
    if keep:
        add = xr.concat([loo[list(new)].sel(damping=keep), add], dim="damping")
    out = loo.drop_vars(list(new) + ["damping"]).assign({k: add[k] for k in new})
    out.attrs = dict(loo.attrs)
    return out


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
                             "synthetic": "the decay records behind any decay-based damping (rollkit.lab); "
                                          "nothing else"})
