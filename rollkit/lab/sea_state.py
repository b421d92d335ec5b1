"""Short-term statistics of parametric roll in a sea state, and maps of them.

:func:`sea_state` runs ``R`` realisations of one sea state (seeds ``seed, seed + 1, ...``) with
:func:`rollkit.dynamics.sea_runs.simulate_sea`, in batches on a dask cluster (the sweep's:
:func:`rollkit.lab.sweep.connect`) or in this process, and summarises them with
:func:`rollkit.analysis.roll_statistics.sea_state_statistics`: the probability per hour of a
roll beyond 25°, 30°, 40° with its confidence interval, the PDF of the roll amplitude, the
largest roll of each realisation. :func:`sea_state_map` repeats it over a grid of Hs × Tp and
:func:`sea_state_polar` over speed × heading for one sea state, the same seeds in every cell
(common random numbers), sharing the radiation model of each speed; :func:`compare_rungs` runs
the same realisations on several rungs (Grim's effective wave against the 6dof rung).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, replace

import numpy as np
import xarray as xr

from rollkit.analysis.roll_statistics import DEFAULT_LEVELS_DEG, sea_state_statistics
from rollkit.core.seas import irregular_sea
from rollkit.core.spectra import Spectrum, jonswap, pierson_moskowitz, read_spectrum
from rollkit.core.units import KNOT_M_S
from rollkit.hydrodynamics.retardation import RadiationModel
from rollkit.ship import Ship

__all__ = ["GRIM_HULL_RUNGS", "SeaSpec", "compare_rungs", "sea_state", "sea_state_map", "sea_state_polar", "spectrum_for"]

#: spectrum names of :func:`spectrum_for` (anything else is read as a file)
SPECTRA = ("jonswap", "pierson-moskowitz", "pm", "ittc")


def spectrum_for(name: str, hs_m: float | None = None, tp_s: float | None = None, gamma: float = 3.3) -> Spectrum:
    """The spectrum of a CLI-style name: ``jonswap`` (Hs, Tp, γ), ``pierson-moskowitz``/``pm``/``ittc``
    (Hs, Tp; Tp omitted: fully developed) or the path of a spectrum file (:func:`read_spectrum`)."""
    key = str(name).lower()
    if key in SPECTRA:
        if hs_m is None:
            raise ValueError(f"the {name} spectrum needs Hs (--hs-m)")
        if key == "jonswap":
            if tp_s is None:
                raise ValueError("the jonswap spectrum needs Tp (--tp-s)")
            return jonswap(hs_m, tp_s, gamma)
        return pierson_moskowitz(hs_m, tp_s)
    if hs_m is not None or tp_s is not None:
        raise ValueError(f"--sea {name}: a spectrum file defines its own Hs and Tp; --hs-m/--tp-s do nothing with it")
    return read_spectrum(name)


#: the hull rungs with the pressure in Grim's effective wave instead of the sea (the wave/dynamics separation)
GRIM_HULL_RUNGS = ("3dof-grim", "6dof-grim")


@dataclass(frozen=True)
class SeaSpec:
    """What a sea-state run holds fixed besides the sea (the run settings).

    ``rung`` is ``gz`` (Grim's effective wave), ``3dof`` or ``6dof`` (the sea at the stations), or
    ``3dof-grim``/``6dof-grim``: the hull rung with its pressure in Grim's effective wave
    (:mod:`rollkit.dynamics.grim_forces`), which separates Grim's wave from the gz rung's dynamics.
    """

    rung: str = "gz"
    roll_damping: str = "ikeda"
    duration_s: float = 10800.0
    components: int = 200
    heading_rad: float = 0.0
    speed_m_s: float = 0.0
    spreading_s: float | None = None
    roll0_rad: float = math.radians(2.0)
    dt_s: float | None = None
    settle_s: float = 300.0
    coefficients: dict | None = None
    damping_scale: float = 1.0


def _batch(ship: Ship, spectrum: Spectrum, spec: SeaSpec, seeds: Sequence[int], rad: RadiationModel) -> list[tuple]:
    """Run the realisations of ``seeds``; ``(time, roll, capsized, capsize_time)`` each (float32 roll)."""
    from rollkit.dynamics.sea_runs import simulate_sea

    seas = [irregular_sea(spectrum, components=spec.components, seed=s, heading_rad=spec.heading_rad,
                          spreading_s=spec.spreading_s) for s in seeds]
    rung, forces = spec.rung, None
    if rung in GRIM_HULL_RUNGS:   # the hull rung on Grim's effective wave (rollkit.dynamics.grim_forces)
        from rollkit.dynamics.grim_forces import grim_forces

        rung = rung.removesuffix("-grim")
        forces = grim_forces(rung=rung, speed_m_s=spec.speed_m_s)
    ds = simulate_sea(ship, seas, rung=rung, roll_damping=spec.roll_damping, coefficients=spec.coefficients,
                      speed_m_s=spec.speed_m_s, duration_s=spec.duration_s, dt_s=spec.dt_s, roll0_rad=spec.roll0_rad,
                      radiation_model=rad, forces=forces, damping_scale=spec.damping_scale)
    if forces is not None:
        ds.attrs["rung"] = f"{rung} on Grim's effective wave"
    t = ds["time"].values
    cap = float(ds.attrs["capsize_angle_rad"])
    return [(t, ds["roll"].values[i], bool(ds["capsized"].values[i]), float(ds["capsize_time"].values[i]), cap,
             ds.attrs) for i in range(len(seeds))]


def _run_batches(ship, spectrum, spec, seeds, rad, scheduler, workers, batch):
    groups = [list(seeds[i:i + batch]) for i in range(0, len(seeds), batch)]
    if scheduler == "synchronous" or len(groups) == 1:
        return [r for g in groups for r in _batch(ship, spectrum, spec, g, rad)]
    from rollkit.lab import sweep

    client = scheduler if not isinstance(scheduler, (str, type(None))) else sweep.connect(scheduler, workers)
    try:
        futures = client.map(_batch, [ship] * len(groups), [spectrum] * len(groups), [spec] * len(groups), groups,
                             [rad] * len(groups), pure=False)
        return [r for f in client.gather(futures) for r in f]
    finally:
        if client is not scheduler:
            sweep.disconnect(client)


def sea_state(ship: Ship, spectrum: Spectrum, *, realisations: int = 20, seed: int = 1, spec: SeaSpec = SeaSpec(),
              levels_deg: Sequence[float] = DEFAULT_LEVELS_DEG, radiation_model: RadiationModel | None = None,
              scheduler=None, workers: int = 2, batch: int | None = None, confidence: float = 0.95) -> xr.Dataset:
    """Short-term roll statistics of ``realisations`` runs of a sea state (module docstring).

    Parameters
    ----------
    ship, spectrum
        The ship and the sea's spectrum.
    realisations, seed
        Number of realisations and the first seed (realisation ``i`` has seed ``seed + i``).
    spec
        Rung, damping, duration, components, heading, speed, spreading, start, step and the
        start-up part left out of the statistics (``settle_s``).
    levels_deg
        Exceedance levels [deg].
    radiation_model
        Built from the ship at the speed when absent.
    scheduler, workers
        ``"synchronous"``: in this process; None/``"local"``: a local cluster of ``workers``
        processes; an address or a ``distributed.Client``: that cluster.
    batch
        Realisations per task (default: spread over the workers).

    Returns
    -------
    xarray.Dataset
        :func:`~rollkit.analysis.roll_statistics.sea_state_statistics` plus the sea state's
        parameters in the attributes (``hs_m``, ``tp_s``, spectrum, seeds, the run settings).
    """
    n = int(realisations)
    if n < 1:
        raise ValueError(f"realisations must be >= 1, got {realisations!r}")
    rad = radiation_model if radiation_model is not None else RadiationModel.from_ship(ship, spec.speed_m_s)
    seeds = [int(seed) + i for i in range(n)]
    b = int(batch) if batch else max(1, math.ceil(n / max(1, int(workers)) / 2))
    recs = _run_batches(ship, spectrum, spec, seeds, rad, scheduler, workers, b)
    cap = recs[0][4]
    ds = sea_state_statistics([r[:4] for r in recs], capsize_angle_rad=cap, levels_deg=levels_deg,
                              settle_s=spec.settle_s, confidence=confidence)
    attrs = recs[0][5]
    ds = ds.assign(seed=("realisation", seeds))
    ds["seed"].attrs.update(units="1", long_name="seed of the realisation")
    settings = {k: ("none" if v is None else v) for k, v in asdict(spec).items() if k != "coefficients"}
    ds.attrs.update({"ship": ship.name, "spectrum": spectrum.name,
                     **{f"spectrum_{k}": v for k, v in spectrum.parameters.items()},
                     **{f"run_{k}": v for k, v in settings.items()},
                     "rung_detail": attrs.get("rung", spec.rung), "damping": attrs.get("damping", spec.roll_damping),
                     "dt_s": attrs.get("dt_s"), "natural_roll_period_s": attrs.get("natural_roll_period_s"),
                     "data": "synthetic: simulated realisations of a model sea on the reconstructed hull"})
    return ds


def sea_state_map(ship: Ship, *, hs_m: Sequence[float], tp_s: Sequence[float], spectrum: str = "jonswap",
                  gamma: float = 3.3, realisations: int = 5, seed: int = 1, spec: SeaSpec = SeaSpec(),
                  levels_deg: Sequence[float] = DEFAULT_LEVELS_DEG, radiation_model: RadiationModel | None = None,
                  scheduler="synchronous", workers: int = 2, batch: int | None = None) -> xr.Dataset:
    """The probability per hour of exceeding each level over a grid of Hs × Tp.

    Every cell uses the same seeds (common random numbers: differences between cells are the sea
    state's, not the draw's). Returns ``probability_per_hour`` (with ``_lower``/``_upper``) and
    ``fraction_exceeding`` over ``(hs, tp, level)`` and ``largest_roll_median`` over ``(hs, tp)``. ``batch`` is passed to
    :func:`sea_state` (realisations per task; with ``scheduler="synchronous"``, ``batch =
    realisations`` builds Grim's GZ tables once per cell instead of once per task).
    """
    rad = radiation_model if radiation_model is not None else RadiationModel.from_ship(ship, spec.speed_m_s)
    hs, tp = [float(x) for x in hs_m], [float(x) for x in tp_s]
    lev = len(levels_deg)
    out = {k: np.full((len(hs), len(tp), lev), np.nan) for k in
           ("probability_per_hour", "probability_per_hour_lower", "probability_per_hour_upper",
            "fraction_exceeding")}
    largest = np.full((len(hs), len(tp)), np.nan)
    for i, h in enumerate(hs):
        for j, t in enumerate(tp):
            ds = sea_state(ship, spectrum_for(spectrum, h, t, gamma), realisations=realisations, seed=seed, spec=spec,
                           levels_deg=levels_deg, radiation_model=rad, scheduler=scheduler, workers=workers,
                           batch=batch)
            for k in out:
                out[k][i, j] = ds[k].values
            largest[i, j] = float(np.median(ds["largest_roll"].values))
    res = xr.Dataset({k: (("hs", "tp", "level"), v) for k, v in out.items()},
                     coords={"hs": hs, "tp": tp, "level": np.radians(np.asarray(levels_deg, float))})
    res["largest_roll_median"] = (("hs", "tp"), largest)
    meta = {"probability_per_hour": ("1", "probability of a roll beyond the level in an hour"),
            "probability_per_hour_lower": ("1", "lower confidence bound of the probability per hour"),
            "probability_per_hour_upper": ("1", "upper confidence bound of the probability per hour"),
            "fraction_exceeding": ("1", "fraction of realisations with a roll beyond the level"),
            "largest_roll_median": ("rad", "median over realisations of the largest roll"),
            "hs": ("m", "significant wave height"), "tp": ("s", "spectral peak period"),
            "level": ("rad", "roll level")}
    for k, (u, ln) in meta.items():
        res[k].attrs.update(units=u, long_name=ln)
    res.attrs.update(ship=ship.name, spectrum=spectrum, realisations=int(realisations), seed=int(seed),
                     data="synthetic: simulated realisations of model seas on the reconstructed hull")
    return res


def sea_state_polar(ship: Ship, *, hs_m: float, tp_s: float, speeds_kn: Sequence[float],
                    headings_deg: Sequence[float], spectrum: str = "jonswap", gamma: float = 3.3,
                    realisations: int = 5, seed: int = 1, spec: SeaSpec = SeaSpec(),
                    levels_deg: Sequence[float] = DEFAULT_LEVELS_DEG,
                    radiation_model: Callable[[float], RadiationModel] | None = None,
                    scheduler="synchronous", workers: int = 2, batch: int | None = None) -> xr.Dataset:
    """The probability per hour of exceeding each level over speed × heading for one sea state.

    Every cell runs :func:`sea_state` with the same seeds (common random numbers, as
    :func:`sea_state_map`) and ``spec`` with its ``speed_m_s`` and ``heading_rad`` replaced by the
    cell's.

    Parameters
    ----------
    ship
        The ship.
    hs_m, tp_s
        Significant wave height [m] and peak period [s] of the sea state.
    speeds_kn, headings_deg
        Speeds [kn] and mean wave headings [deg] of the grid (heading: the direction the waves
        travel to relative to the course, 0 following seas, 180 head seas).
    spectrum, gamma
        Spectrum name (:func:`spectrum_for`) and JONSWAP's peak enhancement.
    realisations, seed
        Realisations per cell and the first seed.
    spec
        The run settings besides speed and heading.
    levels_deg
        Exceedance levels [deg].
    radiation_model
        A function of the speed [m/s] returning the radiation model at that speed (called once
        per speed); default :meth:`RadiationModel.from_ship`.
    scheduler, workers, batch
        As :func:`sea_state`.

    Returns
    -------
    xarray.Dataset
        ``probability_per_hour`` (with ``_lower``/``_upper``) and ``fraction_exceeding`` over
        ``(speed, heading, level)``,
        ``largest_roll_median`` and ``roll_std_median`` over ``(speed, heading)``; coordinates
        ``speed`` [m/s], ``heading`` [rad], ``level`` [rad].
    """
    speeds = [float(u) * KNOT_M_S for u in speeds_kn]
    heads = [math.radians(float(h)) for h in headings_deg]
    if not speeds or not heads:
        raise ValueError("sea_state_polar needs at least one speed and one heading")
    if any(u < 0 for u in speeds):
        raise ValueError(f"speeds must be >= 0 (heading 180 deg is head seas), got {list(speeds_kn)!r} kn")
    sea = spectrum_for(spectrum, hs_m, tp_s, gamma)
    make = radiation_model if radiation_model is not None else (lambda u: RadiationModel.from_ship(ship, u))
    lev = len(levels_deg)
    out = {k: np.full((len(speeds), len(heads), lev), np.nan) for k in
           ("probability_per_hour", "probability_per_hour_lower", "probability_per_hour_upper",
            "fraction_exceeding")}
    largest = np.full((len(speeds), len(heads)), np.nan)
    std = np.full((len(speeds), len(heads)), np.nan)
    for i, u in enumerate(speeds):
        rad = make(u)
        for j, h in enumerate(heads):
            ds = sea_state(ship, sea, realisations=realisations, seed=seed, spec=replace(spec, speed_m_s=u, heading_rad=h),
                           levels_deg=levels_deg, radiation_model=rad, scheduler=scheduler, workers=workers,
                           batch=batch)
            for k in out:
                out[k][i, j] = ds[k].values
            largest[i, j] = float(np.median(ds["largest_roll"].values))
            std[i, j] = float(np.median(ds["roll_std"].values))
    res = xr.Dataset({k: (("speed", "heading", "level"), v) for k, v in out.items()},
                     coords={"speed": speeds, "heading": heads,
                             "level": np.radians(np.asarray(levels_deg, float))})
    res["largest_roll_median"] = (("speed", "heading"), largest)
    res["roll_std_median"] = (("speed", "heading"), std)
    meta = {"probability_per_hour": ("1", "probability of a roll beyond the level in an hour"),
            "probability_per_hour_lower": ("1", "lower confidence bound of the probability per hour"),
            "probability_per_hour_upper": ("1", "upper confidence bound of the probability per hour"),
            "fraction_exceeding": ("1", "fraction of realisations with a roll beyond the level"),
            "largest_roll_median": ("rad", "median over realisations of the largest roll"),
            "roll_std_median": ("rad", "median over realisations of the standard deviation of roll"),
            "speed": ("m/s", "ship speed"),
            "heading": ("rad", "mean wave heading relative to the course (0 following, pi head seas)"),
            "level": ("rad", "roll level")}
    for k, (un, ln) in meta.items():
        res[k].attrs.update(units=un, long_name=ln)
    res.attrs.update(ship=ship.name, spectrum=spectrum, hs_m=float(hs_m), tp_s=float(tp_s),
                     realisations=int(realisations), seed=int(seed), damping=spec.roll_damping, rung=spec.rung,
                     duration_s=float(spec.duration_s),
                     data="synthetic: simulated realisations of model seas on the reconstructed hull")
    return res


def compare_rungs(ship: Ship, spectrum: Spectrum, *, rungs: Sequence[str] = ("gz", "6dof"), realisations: int = 3,
                  seed: int = 1, spec: SeaSpec = SeaSpec(), levels_deg: Sequence[float] = DEFAULT_LEVELS_DEG,
                  radiation_model: RadiationModel | None = None) -> xr.Dataset:
    """The same realisations on several rungs: Grim's effective wave (gz) against the sea at the stations.

    ``rungs`` may include ``6dof-grim`` (or ``3dof-grim``), the hull rung on Grim's wave
    (:data:`GRIM_HULL_RUNGS`): gz against it is the dynamics, it against ``6dof`` the wave. Every rung runs :func:`sea_state` with the same seeds and ``spec`` (its rung replaced), in this
    process. Returns ``roll_std``, ``largest_roll`` over ``(rung, realisation)`` and
    ``probability_per_hour`` (with its limits) and ``fraction_exceeding`` over ``(rung, level)``.
    """
    rad = radiation_model if radiation_model is not None else RadiationModel.from_ship(ship, spec.speed_m_s)
    parts = [sea_state(ship, spectrum, realisations=realisations, seed=seed, spec=replace(spec, rung=r),
                       levels_deg=levels_deg, radiation_model=rad, scheduler="synchronous", batch=realisations)
             for r in rungs]
    keys = ("roll_std", "largest_roll", "probability_per_hour", "probability_per_hour_lower",
            "probability_per_hour_upper", "fraction_exceeding")
    out = xr.concat([p[list(keys)] for p in parts], dim="rung", combine_attrs="drop_conflicts")
    out = out.assign_coords(rung=list(rungs))
    out["rung"].attrs.update(units="1", long_name="rung of the model ladder")
    for k in keys:
        out[k].attrs.update(parts[0][k].attrs)
    out.attrs.update(ship=ship.name, spectrum=spectrum.name, realisations=int(realisations), seed=int(seed),
                     data="synthetic: the same seeded realisations on each rung, reconstructed hull")
    return out
