"""One entry point to the hull rungs: a ship, a wave, a rung and a roll-damping choice.

:func:`simulate_ship` builds the radiation model (or takes one), the viscous roll damping
(:func:`roll_damping_for`) and the rung's simulator, and runs a batch. ``blended`` runs the
paper's iteration (:func:`rollkit.damping.models.blend_damping`): Ikeda's viscous damping
linearised at an amplitude, simulated, and the amplitude updated until the two agree.

Decay damping on a rung
-----------------------
A decay fit measures the *total* roll damping ``ν_e(A)`` of the ship, radiation included. The
rung adds only what it does not already give. Two ways (``decay_radiation``):

``"rung"`` (default)
    the rung's own free decay: the rung is released from several heels in calm water with no
    viscous damping, ``ν_free(A)`` is read from the decrement of successive extrema
    (:func:`free_decay_damping`), and the viscous part is the table
    ``ν_v(A) = max(ν_rec(A) - ν_free(A), 0)`` at the decay frequency (clamped at zero with a
    :class:`rollkit.RollkitWarning` where the records' total is below the rung's own damping within
    the free decays' heels, 3–26°). On the 3dof/6dof rungs the
    heel-induced heave and trim oscillate at 2ω and radiate: at 5° this adds ≈ 4e-4 1/s, more
    than strip theory's ``B44/2I``, and subtracting only ``B44`` counted it twice (+10 … +22 %
    on the refitted ``ν_e`` at 5–15°).
``"strip"``
    strip theory's roll radiation damping at the decay frequency, ``ν - B44(ω_d)/(2 I)``,
    α and β kept (:func:`rollkit.damping.roll.coefficient_roll_damping`): exact on the gz rung,
    which has no heave/pitch to radiate.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import numpy as np
import xarray as xr

from rollkit.core.signals import find_extrema
from rollkit.damping.models import nu_equivalent
from rollkit.damping.roll import (ViscousRollDamping, coefficient_roll_damping, ikeda_roll_damping, roll_inertia,
                                  scale_damping, table_roll_damping)
from rollkit.dynamics.hull import GZSimulator, HullSimulator, RegularWave
from rollkit.hydrodynamics.retardation import RadiationModel
from rollkit.ship import Ship

if TYPE_CHECKING:  # pragma: no cover
    from rollkit.dynamics.forces import ForceModel

__all__ = ["DAMPING_KINDS", "DECAY_RADIATION", "check_damping_model", "check_damping_scale", "free_decay_damping",
           "response_frequency", "roll_damping_for", "ship_simulator", "simulate_ship"]

DAMPING_KINDS = ("none", "ikeda", "blended", "decay", "coefficients")
DECAY_RADIATION = ("rung", "strip")
#: release heels [deg] and length [roll periods] of the rung's own free decays
FREE_DECAY_HEELS_DEG = (3.0, 6.0, 10.0, 15.0, 20.0, 26.0)
FREE_DECAY_PERIODS = 8
#: amplitude grid [rad] of the viscous decay-damping table
DECAY_TABLE_RAD = np.radians(np.arange(0.0, 60.5, 0.5))


def response_frequency(ship: Ship, radiation: RadiationModel, wave: RegularWave | None, speed_m_s: float) -> float:
    """Roll frequency of the response [rad/s]: ω_e/2 in waves (principal parametric
    resonance), the natural roll frequency with strip theory's added inertia in calm water."""
    if wave is not None and wave.height_m > 0:
        we = abs(wave.encounter_frequency(speed_m_s))
        if we > 0:
            return 0.5 * we
    c44 = float(ship.mass_kg) * float(ship.g_m_s2) * float(ship.gm_m)
    omega = math.sqrt(c44 / float(ship.roll_inertia_kg_m2))
    for _ in range(8):
        inertia, _ = roll_inertia(ship, radiation, omega)
        omega = math.sqrt(c44 / inertia)
    return omega


def free_decay_damping(simulator: "GZSimulator | HullSimulator", heels_rad: np.ndarray | None = None,
                       periods: int = FREE_DECAY_PERIODS) -> tuple[np.ndarray, np.ndarray]:
    """The damping a rung gives by itself: ``ν_free(A)`` from its free decays in calm water.

    The rung (with no viscous roll damping) is released at rest from each heel of
    ``heels_rad`` (default :data:`FREE_DECAY_HEELS_DEG`) and run for ``periods`` roll periods
    in one batch. For each pair of extrema of one sign ``η_k, η_{k+2}`` (a cycle apart;
    :func:`rollkit.core.signals.find_extrema`) the logarithmic decrement gives
    ``ν_e = ln(|η_k| / |η_{k+2}|) / (t_{k+2} - t_k)`` at ``A = sqrt(|η_k η_{k+2}|)`` (full cycles:
    a small mean heel cancels); the first two half cycles (the start-up of the coupled heave
    and pitch) and the last extremum (perhaps cut by the end of the run) are left out. A quadratic
    ``ν_free(A) = c0 + c1 A + c2 A²`` fitted to all pairs by least squares smooths the points.

    Returns
    -------
    amplitude_rad, nu_points, coef : numpy.ndarray
        The pairs' amplitudes [rad], their decrement damping [1/s], and the quadratic's
        coefficients (highest power first, :func:`numpy.polyval`).
    """
    heels = np.radians(FREE_DECAY_HEELS_DEG) if heels_rad is None else np.asarray(heels_rad, float)
    none = ViscousRollDamping()
    if isinstance(simulator, HullSimulator):
        period = 2 * math.pi / simulator.natural_frequencies()["roll"]
    else:
        period = 2 * math.pi / simulator.roll_frequency(None)
    ds = simulator.simulate(None, duration_s=periods * period, roll0_rad=heels, roll_damping=[none] * heels.size,
                            analyse=False, sample_dt_s=min(0.1, period / 100))
    t = ds["time"].values
    amps, nus = [], []
    for i in range(heels.size):
        roll = ds["roll"].values[i]
        if bool(ds["capsized"].values[i]):
            continue
        # about the upright equilibrium (the hull is symmetric; a mean taken over a decaying
        # record is not zero and would alternate the half-cycle decrements)
        te, eta = find_extrema(t, roll, 0.05 * float(heels[i]), period)
        te, eta = te[2:-1], np.abs(eta[2:-1])   # the last one may be cut by the record's end
        ok = (eta[:-2] > 0) & (eta[2:] > 0)
        amps.append(np.sqrt(eta[:-2] * eta[2:])[ok])
        nus.append((np.log(eta[:-2] / eta[2:]) / (te[2:] - te[:-2]))[ok])
    if not amps or sum(a.size for a in amps) < 4:
        raise ValueError("free decay of the rung: too few roll extrema to measure its own damping")
    a, nu = np.concatenate(amps), np.concatenate(nus)
    coef = np.polyfit(a, nu, 2)
    return a, np.polyval(coef, a), coef


def decay_roll_damping(coefficients: dict, simulator: "GZSimulator | HullSimulator", *, label: str = "decay",
                       decay_radiation: str = "rung") -> ViscousRollDamping:
    """The decay fit's damping less what the rung gives by itself (module docstring).

    Parameters
    ----------
    coefficients : dict
        ``nu``, ``alpha``, ``beta`` per unit total roll inertia (the decay fit's symbols),
        ``omega`` the decay frequency [rad/s], optional ``includes_radiation`` (default True:
        the coefficients are the total damping, as a decay fit measures it).
    simulator : GZSimulator or HullSimulator
        The rung the damping is for (its radiation model and ship are used).
    decay_radiation : {"rung", "strip"}
        How the part the rung already gives is found (module docstring).
    """
    if decay_radiation not in DECAY_RADIATION:
        raise ValueError(f"decay_radiation must be one of {', '.join(DECAY_RADIATION)}, got {decay_radiation!r}")
    c = coefficients
    nu, alpha, beta = (float(c.get(k, 0.0)) for k in ("nu", "alpha", "beta"))
    omega_d = float(c["omega"])
    ship, rad = simulator.ship, simulator.rad
    if decay_radiation == "strip" or not bool(c.get("includes_radiation", True)):
        return coefficient_roll_damping(nu, alpha, beta, omega_d, ship, rad, label=label,
                                        includes_radiation=bool(c.get("includes_radiation", True)))
    _, _, coef = free_decay_damping(simulator)
    A = DECAY_TABLE_RAD
    rec = nu_equivalent(A, omega_d, nu, alpha, beta)
    free = np.polyval(coef, A)
    visc = np.maximum(rec - free, 0.0)
    # below the rung's own damping over the heels its free decays measured: clamped at zero, said so
    measured = (A >= math.radians(min(FREE_DECAY_HEELS_DEG))) & (A <= math.radians(max(FREE_DECAY_HEELS_DEG)))
    short = measured & (rec < free)
    if short.any():
        import warnings

        from rollkit import RollkitWarning

        i = int(np.flatnonzero(short)[0])
        warnings.warn(f"roll damping {label}: the total damping nu_e = {float(rec[i]):.4g} 1/s at "
                      f"{math.degrees(float(A[i])):.3g} deg is below the {simulator_rung(simulator)} rung's own "
                      f"radiation damping {float(free[i]):.4g} 1/s there; the viscous part is clamped at 0 from "
                      f"{math.degrees(float(A[short][0])):.3g} to {math.degrees(float(A[short][-1])):.3g} deg "
                      "(the run is damped more than the coefficients say)", RollkitWarning, stacklevel=3)
    inertia, _ = roll_inertia(ship, rad, omega_d)
    a5 = math.radians(5.0)
    return table_roll_damping(A, visc, omega_d, inertia,
                              label=(f"{label} ({'records' if label == 'decay' else 'total'} less the rung's own "
                                     "free-decay damping: "
                                     f"{float(nu_equivalent(a5, omega_d, nu, alpha, beta)):.4g} - "
                                     f"{float(np.polyval(coef, a5)):.4g} 1/s at 5 deg)"))


def simulator_rung(simulator) -> str:
    """The rung name of a simulator (``gz`` for :class:`GZSimulator`)."""
    return getattr(simulator, "rung", "gz") if isinstance(simulator, HullSimulator) else "gz"


def roll_damping_for(kind: str, ship: Ship, radiation: RadiationModel, *, omega: float, speed_m_s: float = 0.0,
                     coefficients: dict | None = None, simulator: "GZSimulator | HullSimulator | None" = None,
                     decay_radiation: str = "rung") -> ViscousRollDamping:
    """The viscous roll damping of a named kind (see :mod:`rollkit.damping.roll`).

    Parameters
    ----------
    kind : {"none", "ikeda", "blended", "decay", "coefficients"}
        ``blended`` returns Ikeda's (the iteration is :func:`simulate_ship`'s).
    omega : float
        Response frequency for Ikeda [rad/s].
    coefficients : dict, optional
        For ``decay``/``coefficients``: ``nu``, ``alpha``, ``beta`` per unit total roll inertia,
        ``omega`` the decay frequency [rad/s], optional ``includes_radiation`` (default True).
    simulator : GZSimulator or HullSimulator, optional
        The rung the damping is for: needed by ``decay_radiation="rung"`` (without it the
        strip-theory split is used).
    decay_radiation : {"rung", "strip"}
        :func:`decay_roll_damping`.
    """
    if kind == "none":
        return ViscousRollDamping()
    if kind in ("ikeda", "blended"):
        return ikeda_roll_damping(ship, radiation, omega, speed_m_s)
    if kind in ("decay", "coefficients"):
        if not coefficients or "omega" not in coefficients:
            raise ValueError(f"roll damping {kind!r} needs coefficients nu, alpha, beta and omega")
        if simulator is not None:
            return decay_roll_damping(coefficients, simulator, label=kind, decay_radiation=decay_radiation)
        c = coefficients
        return coefficient_roll_damping(float(c.get("nu", 0.0)), float(c.get("alpha", 0.0)), float(c.get("beta", 0.0)),
                                        float(c["omega"]), ship, radiation, label=kind,
                                        includes_radiation=bool(c.get("includes_radiation", True)))
    raise ValueError(f"roll damping must be one of {', '.join(DAMPING_KINDS)}, got {kind!r}")


def ship_simulator(ship: Ship, rung: str, *, speed_m_s: float, radiation_model: RadiationModel,
                   radiation: str = "memory", stretching: str = "wheeler", smith: bool = True,
                   capsize_angle_rad: float | None = None,
                   course_keeping: bool | None = None,
                   forces: "Sequence[ForceModel] | None" = None) -> "GZSimulator | HullSimulator":
    """The simulator of a rung for a ship file's ship, without its roll damping.

    The ship's transverse offset of G (``tcg_m``) is the heeling arm on every rung; its
    ``model_changes`` are the gz rung's :class:`rollkit.dynamics.restoring.RestoringChange` and
    refused on the 3dof/6dof rungs (ValueError). The hull rungs' force models: ``forces`` if
    given (e.g. :func:`rollkit.dynamics.force_specs.read_forces`), else the standard list
    (:func:`rollkit.dynamics.forces.standard_forces`) with a
    :class:`~rollkit.dynamics.forces.CourseKeeping` autopilot when ``course_keeping`` is True,
    without when False, and by default (None) on the 6dof rung under way
    (:func:`~rollkit.dynamics.forces.default_forces`). The gz rung refuses both (ValueError).
    """
    if rung == "gz" and (forces is not None or course_keeping):
        raise ValueError("the gz rung integrates roll only: it takes no force models or course keeping "
                         "(use the 3dof or 6dof rung)")
    if forces is not None and course_keeping is not None:
        raise ValueError("course_keeping: the given force list decides (add or leave out CourseKeeping there)")
    changes = dict(getattr(ship, "model_changes", None) or {})
    tcg = float(getattr(ship, "tcg_m", 0.0) or 0.0)
    if changes and rung != "gz":
        raise ValueError(f"{ship.source or ship.name}: model_changes ({', '.join(sorted(changes))}) change the gz "
                         f"rung's restoring in waves and have no hull meaning; the {rung} rung cannot take them "
                         "(use the gz rung)")
    if rung == "gz":
        from rollkit.dynamics.restoring import RestoringChange

        restoring = RestoringChange(heel_arm_m=tcg, **changes) if (tcg or changes) else None
        return GZSimulator(ship, speed_m_s=speed_m_s, radiation_model=radiation_model, smith=smith,
                           capsize_angle_rad=capsize_angle_rad, restoring=restoring)
    from rollkit.dynamics import forces as fm

    models = (list(forces) if forces is not None
              else fm.forces_with_course_keeping(radiation, course_keeping, rung=rung, speed_m_s=speed_m_s))
    return HullSimulator(ship, rung, speed_m_s=speed_m_s, radiation=radiation, stretching=stretching, smith=smith,
                         radiation_model=radiation_model, capsize_angle_rad=capsize_angle_rad, heel_arm_m=tcg,
                         forces=models)


def check_damping_scale(damping_scale: float, roll_damping: str) -> None:
    """Refuse a damping scale that is not a finite number >= 0, or one other than 1 for ``blended``.

    Raises
    ------
    ValueError
        Naming the scale and what was expected.
    """
    s = float(damping_scale)
    if not (math.isfinite(s) and s >= 0):
        raise ValueError(f"damping scale must be a finite number >= 0, got {damping_scale!r}")
    if roll_damping == "blended" and s != 1.0:
        raise ValueError(f"damping scale {s:g}: blended damping iterates Ikeda's damping to the simulated amplitude "
                         "and takes no scale (scale ikeda instead)")


def check_damping_model(forces: "Sequence[ForceModel] | None", roll_damping: str) -> None:
    """Refuse a viscous roll damping (other than ``"none"``) for a force list that has no model to take it.

    Raises
    ------
    ValueError
        ``forces`` given without a :class:`~rollkit.dynamics.forces.RollDamping` and ``roll_damping`` not ``"none"``.
    """
    if forces is None or roll_damping == "none":
        return
    from rollkit.dynamics import forces as fm

    if not any(isinstance(m, fm.RollDamping) for m in forces):
        raise ValueError(f"roll damping {roll_damping!r}: the force list has no viscous roll damping model "
                         "(RollDamping, 'viscous_roll_damping' in a force file) to take it: add it, or give no viscous damping "
                         "(--roll-damping none)")


def simulate_ship(ship: Ship, *, rung: str = "6dof", radiation: str = "memory", roll_damping: str = "none",
                  coefficients: dict | None = None, wave: RegularWave | None = None, speed_m_s: float = 0.0,
                  duration_s: float = 1500.0, dt_s: float | None = None, roll0_rad: float = math.radians(2.0),
                  heave0_m: float = 0.0, pitch0_rad: float = 0.0, stretching: str = "wheeler", smith: bool = True,
                  radiation_model: RadiationModel | None = None, capsize_angle_rad: float | None = None,
                  progress: Callable[[int, int], None] | None = None, decay_radiation: str = "rung",
                  course_keeping: bool | None = None,
                  forces: "Sequence[ForceModel] | None" = None, damping_scale: float = 1.0) -> xr.Dataset:
    """Simulate one run of the ship on a hull rung (see the module docstring).

    ``damping_scale`` multiplies the viscous roll damping's moment
    (:func:`rollkit.damping.roll.scale_damping`; 0 leaves radiation alone, ``blended`` refuses a
    scale other than 1, since it iterates Ikeda's damping to the amplitude).

    ``decay_radiation`` chooses how decay (and coefficient-file) damping is split from what
    the rung already gives (:func:`decay_roll_damping`). ``course_keeping`` and ``forces`` choose
    the hull rungs' force models as in :func:`ship_simulator`: by default the 6dof rung under way
    has a yaw autopilot (:class:`rollkit.dynamics.forces.CourseKeeping`), since the bare hull is
    directionally unstable (the C11 at 10 kn loses its course in minutes); ``course_keeping=False``
    gives the bare hull. A ``forces`` list without a
    :class:`~rollkit.dynamics.forces.RollDamping` model refuses a ``roll_damping`` other than
    ``"none"`` (ValueError).

    The ship's transverse offset of G (``ship.tcg_m``) is the simulator's heeling arm on every
    rung; its ``model_changes`` (the restoring in waves changed, no hull meaning) are the gz
    rung's :class:`rollkit.dynamics.restoring.RestoringChange`, and a 3dof/6dof rung refuses a ship
    that has them (ValueError).

    Returns
    -------
    xarray.Dataset
        The ladder's result schema (:mod:`rollkit.dynamics.result`), ``attrs["damping"]`` naming
        the damping and, for ``blended``, ``attrs["blended_amplitude_rad"]``.
    """
    rad = radiation_model if radiation_model is not None else RadiationModel.from_ship(ship, speed_m_s)
    omega = response_frequency(ship, rad, wave, speed_m_s)
    sim = ship_simulator(ship, rung, speed_m_s=speed_m_s, radiation=radiation, stretching=stretching, smith=smith,
                         radiation_model=rad, capsize_angle_rad=capsize_angle_rad, course_keeping=course_keeping,
                         forces=forces)
    check_damping_model(forces, roll_damping)
    check_damping_scale(damping_scale, roll_damping)
    damping = roll_damping_for(roll_damping, ship, rad, omega=omega, speed_m_s=speed_m_s, coefficients=coefficients,
                               simulator=sim, decay_radiation=decay_radiation)
    damping = scale_damping(damping, damping_scale)
    sim.roll_damping = damping
    kw = dict(duration_s=duration_s, dt_s=dt_s, roll0_rad=roll0_rad)
    if rung != "gz":
        kw.update(heave0_m=heave0_m, pitch0_rad=pitch0_rad, progress=progress)
    if roll_damping != "blended":
        return sim.simulate(wave, **kw)
    from rollkit.damping.models import PolynomialDamping, blend_damping

    def nu_of(a: float) -> float:
        return float(damping.nu_e(a, omega))

    def steady(p: PolynomialDamping) -> float:
        linear = ViscousRollDamping("polynomial", damping.inertia_kg_m2, float(p.nu), label="blended")
        ds = sim.simulate(wave, roll_damping=[linear], **kw)
        a = float(ds["steady_amplitude"][0])
        if bool(ds["capsized"][0]):
            return sim.capsize_angle
        return a if math.isfinite(a) else 0.0

    result = blend_damping(nu_of, steady, math.radians(20.0), raise_on_failure=False)
    a_star = float(result.amplitude)
    final = ViscousRollDamping("polynomial", damping.inertia_kg_m2, nu_of(a_star),
                               label=f"blended (Ikeda viscous at {math.degrees(a_star):.2f} deg)")
    ds = sim.simulate(wave, roll_damping=[final], **kw)
    ds.attrs.update(blended_amplitude_rad=a_star, blended_converged=int(bool(getattr(result, "converged", True))))
    return ds
