"""Hull runs in irregular seas: :func:`simulate_sea`, the irregular-sea counterpart of
:func:`rollkit.dynamics.ladder.simulate_ship`.

Rungs: ``gz`` through Grim's effective wave (:class:`rollkit.dynamics.grim.GrimSimulator`);
``3dof`` and ``6dof`` with the sea itself at the stations
(:class:`rollkit.dynamics.hull.HullSimulator` and its force models: the irregular-sea pressure
kernel of :mod:`rollkit.hydrostatics.pressure_sea`, per-component diffraction; the compiled loop
for the standard force list, some 500x slower than Grim's wave). Under way the 6dof rung has by default
:class:`rollkit.dynamics.forces.CourseKeeping` (a yaw autopilot, 30 s;
:func:`rollkit.dynamics.forces.default_forces`): without it the C11 loses its course at 10 kn
within minutes (directional instability of the bare hull).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import xarray as xr

from rollkit.core.seas import IrregularSea
from rollkit.hydrodynamics.retardation import RadiationModel
from rollkit.ship import Ship

__all__ = ["SEA_DAMPING_KINDS", "simulate_sea"]

#: viscous roll dampings an irregular-sea run takes (blended iterates on a steady amplitude,
#: which an irregular sea does not have)
SEA_DAMPING_KINDS = ("none", "ikeda", "decay", "coefficients")


def simulate_sea(ship: Ship, seas: IrregularSea | Sequence[IrregularSea], *, rung: str = "gz",
                 roll_damping: str = "ikeda", coefficients: dict | None = None, speed_m_s: float = 0.0,
                 duration_s: float = 10800.0, dt_s: float | None = None, roll0_rad: float = math.radians(2.0),
                 smith: bool = True, radiation_model: RadiationModel | None = None,
                 capsize_angle_rad: float | None = None, amplitude_step_m: float | None = None,
                 sample_dt_s: float | None = None, decay_radiation: str = "rung", radiation: str = "memory",
                 progress=None, course_keeping: bool | None = None, forces=None,
                 damping_scale: float = 1.0) -> xr.Dataset:
    """Simulate one run per sea (realisations) of the ship in irregular seas.

    Parameters
    ----------
    ship
        The ship (its ``tcg_m`` and ``model_changes`` act as in :func:`~rollkit.dynamics.ladder.ship_simulator`).
    seas
        One :class:`~rollkit.core.seas.IrregularSea` per run.
    rung
        ``"gz"`` (Grim's effective wave), ``"3dof"`` or ``"6dof"`` (the sea at the stations).
    roll_damping, coefficients, decay_radiation
        As :func:`~rollkit.dynamics.ladder.simulate_ship`, without ``blended``; Ikeda's damping is
        taken at the natural roll frequency.
    speed_m_s, duration_s, dt_s, roll0_rad, smith, radiation_model, capsize_angle_rad
        As :func:`~rollkit.dynamics.ladder.simulate_ship`.
    amplitude_step_m
        Amplitude step of Grim's GZ tables [m] (default :data:`rollkit.dynamics.grim.AMPLITUDE_STEP_M`).
    sample_dt_s
        Output sample interval [s] (default 0.5 s in whole steps on gz; the hull rungs' default).
    radiation
        ``memory`` or ``constant`` on the 3dof/6dof rungs (the gz rung takes A44, B44 at the natural
        roll frequency).
    progress
        ``progress(step, n_steps)`` of the 3dof/6dof rungs.
    course_keeping, forces
        The 3dof/6dof rungs' force models, as :func:`~rollkit.dynamics.ladder.ship_simulator`
        (by default a yaw autopilot on the 6dof rung under way; the gz rung refuses both).
    damping_scale
        Factor on the viscous roll damping's moment (:func:`rollkit.damping.roll.scale_damping`).

    Returns
    -------
    xarray.Dataset
        gz: ``roll``, ``effective_wave_amplitude`` and ``effective_wave_crest`` over ``(run, time)``;
        3dof/6dof: the ladder's schema (:mod:`rollkit.dynamics.result`: every motion, ``wave`` at
        G). Both: ``capsized`` and ``capsize_time`` over ``run``, each run's ``seed``; attributes:
        ship, rung, damping, step, natural roll period, ``capsize_angle_rad`` and the sea's
        metadata (of the first run).
    """
    from rollkit.damping.roll import scale_damping
    from rollkit.dynamics import grim
    from rollkit.dynamics.ladder import check_damping_scale, response_frequency, roll_damping_for, ship_simulator

    seas = [seas] if isinstance(seas, IrregularSea) else list(seas)
    if rung not in ("gz", "3dof", "6dof"):
        raise ValueError(f"rung must be gz, 3dof or 6dof, got {rung!r}")
    if roll_damping not in SEA_DAMPING_KINDS:
        raise ValueError(f"roll damping in an irregular sea must be one of {', '.join(SEA_DAMPING_KINDS)}, got "
                         f"{roll_damping!r}" + (" (blended iterates on a steady amplitude, which an irregular sea "
                                                "does not have)" if roll_damping == "blended" else ""))
    if rung == "gz" and (forces is not None or course_keeping):
        raise ValueError("the gz rung (Grim's effective wave) integrates roll only: it takes no force models or "
                         "course keeping (use the 3dof or 6dof rung)")
    check_damping_scale(damping_scale, roll_damping)
    rad = radiation_model if radiation_model is not None else RadiationModel.from_ship(ship, speed_m_s)
    if roll_damping == "coefficients" and coefficients is not None and "omega" not in coefficients:
        # a coefficient file without its frequency holds at the natural roll frequency (as in regular waves)
        coefficients = {**coefficients, "omega": response_frequency(ship, rad, None, speed_m_s)}
    if rung != "gz":
        return _hull_sea(ship, seas, rung, roll_damping, coefficients, speed_m_s, duration_s, dt_s, roll0_rad, smith,
                         rad, capsize_angle_rad, sample_dt_s, decay_radiation, progress, radiation,
                         course_keeping, forces, damping_scale)
    sim = ship_simulator(ship, "gz", speed_m_s=speed_m_s, radiation_model=rad, smith=smith,
                         capsize_angle_rad=capsize_angle_rad)
    omega = sim.roll_frequency(None)
    damping = roll_damping_for(roll_damping, ship, rad, omega=omega, speed_m_s=speed_m_s, coefficients=coefficients,
                               simulator=sim, decay_radiation=decay_radiation)
    sim.roll_damping = scale_damping(damping, damping_scale)
    g = grim.GrimSimulator(sim, **({} if amplitude_step_m is None else {"amplitude_step_m": amplitude_step_m}))
    out = g.run(seas, duration_s=duration_s, dt_s=dt_s, roll0_rad=roll0_rad, sample_dt_s=sample_dt_s)
    nb = len(seas)
    ds = xr.Dataset(
        {"roll": (("run", "time"), out.roll.T),
         "effective_wave_amplitude": (("run", "time"), out.effective_amplitude.T),
         "effective_wave_crest": (("run", "time"), out.crest.T),
         "capsized": ("run", out.capsized.astype(int)),
         "capsize_time": ("run", out.capsize_time),
         "seed": ("run", [int(s.metadata.get("seed", -1)) for s in seas])},
        coords={"run": np.arange(nb), "time": out.time})
    meta = {"roll": ("rad", "roll angle"),
            "effective_wave_amplitude": ("m", "amplitude of Grim's effective wave (length Lpp)"),
            "effective_wave_crest": ("m", "crest position of Grim's effective wave from midship, forward positive"),
            "capsized": ("1", "roll exceeded the capsize angle; the run was frozen there"),
            "capsize_time": ("s", "time the capsize angle was exceeded (NaN if not capsized)"),
            "seed": ("1", "seed of the sea realisation (-1: not generated from a seed)"),
            "run": ("1", "run (realisation) index"), "time": ("s", "time")}
    for k, (u, ln) in meta.items():
        ds[k].attrs.update(units=u, long_name=ln)
    attrs = {"ship": ship.name, "rung": "gz (Grim's effective wave)", "speed_m_s": float(speed_m_s),
             "damping": out.damping_label, "dt_s": out.dt_s, "natural_roll_period_s": 2 * math.pi / out.natural_frequency,
             "radiation": "constant, at the natural roll frequency", "smith": int(bool(smith)),
             "capsize_angle_rad": float(sim.capsize_angle), "grim_amplitude_top_m": out.amplitude_top_m,
             "grim_clipped_fraction": out.clipped_fraction, "integrator": "classical RK4, fixed step"}
    attrs.update({f"sea_{k}": (v if isinstance(v, (int, float, str)) else str(v)) for k, v in seas[0].metadata.items()
                  if k != "seed"})
    ds.attrs.update(attrs)
    return ds


def _hull_sea(ship, seas, rung, roll_damping, coefficients, speed, duration_s, dt_s, roll0_rad, smith, rad,
              capsize_angle_rad, sample_dt_s, decay_radiation, progress, radiation, course_keeping=None,
              forces=None, damping_scale=1.0) -> xr.Dataset:
    """:func:`simulate_sea` on the 3dof/6dof rungs (HullSimulator, the force models of :func:`ship_simulator`)."""
    from rollkit.damping.roll import scale_damping
    from rollkit.dynamics.ladder import check_damping_model, roll_damping_for, ship_simulator

    # by default the 6dof rung under way has an autopilot (the bare hull loses its course)
    sim = ship_simulator(ship, rung, speed_m_s=speed, radiation=radiation, smith=smith, radiation_model=rad,
                         capsize_angle_rad=capsize_angle_rad, course_keeping=course_keeping, forces=forces)
    check_damping_model(forces, roll_damping)
    omega = sim.natural_frequencies()["roll"]
    damping = roll_damping_for(roll_damping, ship, rad, omega=omega, speed_m_s=speed, coefficients=coefficients,
                               simulator=sim, decay_radiation=decay_radiation)
    sim.roll_damping = scale_damping(damping, damping_scale)
    ds = sim.simulate(None, waves=seas, duration_s=duration_s, dt_s=dt_s, roll0_rad=roll0_rad, analyse=False,
                      sample_dt_s=sample_dt_s, progress=progress)
    ds = ds.assign(seed=("run", [int(s.metadata.get("seed", -1)) for s in seas]))
    ds["seed"].attrs.update(units="1", long_name="seed of the sea realisation (-1: not generated from a seed)")
    ds.attrs.update({"rung": rung, "capsize_angle_rad": float(sim.capsize_angle), "ship": ship.name})
    ds.attrs.update({f"sea_{k}": (v if isinstance(v, (int, float, str)) else str(v)) for k, v in seas[0].metadata.items()
                     if k != "seed"})
    return ds

