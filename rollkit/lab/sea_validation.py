"""Checks of the hull rungs in irregular seas against linear theory (issue 22 §3).

:func:`linear_limit`: at small Hs the heave and pitch of a long-crested irregular sea must be
the linear superposition of the regular-wave responses the same simulator gives. The regular
responses ``|H(ω)|`` (amplitude per unit wave amplitude at the wave's encounter frequency, from
the settled last part of a batch of small regular-wave runs) are interpolated to each component,
and the expected variance of the record is ``Σ_i ½ a_i² |H(ω_i)|²`` — the variance of *these*
components (not of the continuous spectrum), so that the comparison tests the simulator's
superposition rather than the draw. The irregular run's standard deviations (after the
start-up ramp) are set beside it.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from rollkit.core.seas import IrregularSea, irregular_sea
from rollkit.core.spectra import Spectrum
from rollkit.hydrodynamics.retardation import RadiationModel
from rollkit.ship import Ship

__all__ = ["linear_limit", "regular_responses"]


def regular_responses(ship: Ship, omega_rad_s: np.ndarray, *, rung: str = "3dof", heading_rad: float = math.pi,
                      speed_m_s: float = 0.0, height_m: float = 1.0, periods: int = 30,
                      radiation_model: RadiationModel | None = None, dt_s: float | None = None) -> xr.Dataset:
    """Heave and pitch amplitude per unit wave amplitude in regular waves of frequency ``ω`` (one batch).

    Wave height ``height_m`` (at most a twentieth of the wave length). Each run lasts ``periods``
    encounter periods of its own wave at the longest (all in one batch:
    the longest), the wave ramped in over two; the response is the first harmonic at the encounter
    frequency over the last third (a least-squares fit of ``a cos ω_e t + b sin ω_e t + c``).

    Returns
    -------
    xarray.Dataset
        ``heave_rao`` [m/m] and ``pitch_rao`` [rad/m] over ``omega`` [rad/s].
    """
    from rollkit.dynamics.hull import HullSimulator, RegularWave

    om = np.asarray(omega_rad_s, float)
    sim = HullSimulator(ship, rung, speed_m_s=speed_m_s, radiation_model=radiation_model)
    lengths = 2 * math.pi * 9.81 / om**2
    heights = np.minimum(float(height_m), lengths / 20.0)      # short waves: a twentieth of their length
    waves = [RegularWave(float(h), float(lam), heading_rad=heading_rad) for h, lam in zip(heights, lengths)]
    we = np.array([abs(w.encounter_frequency(speed_m_s)) for w in waves])
    duration = periods * 2 * math.pi / float(we.min())
    ds = sim.simulate(None, waves=waves, duration_s=duration, analyse=False, roll0_rad=0.0, sample_dt_s=0.25,
                      dt_s=dt_s)
    t = ds["time"].values
    keep = t > t[-1] * 2.0 / 3.0
    out = {}
    for name in ("heave", "pitch"):
        amp = np.empty(om.size)
        for i in range(om.size):
            x = ds[name].values[i, keep]
            tt = t[keep]
            basis = np.stack([np.cos(we[i] * tt), np.sin(we[i] * tt), np.ones_like(tt)], axis=1)
            coef = np.linalg.lstsq(basis, x, rcond=None)[0]
            amp[i] = math.hypot(coef[0], coef[1]) / (0.5 * heights[i])
        out[name] = amp
    res = xr.Dataset({"heave_rao": ("omega", out["heave"]), "pitch_rao": ("omega", out["pitch"])},
                     coords={"omega": om})
    res["heave_rao"].attrs.update(units="m/m", long_name="heave amplitude per unit wave amplitude")
    res["pitch_rao"].attrs.update(units="rad/m", long_name="pitch amplitude per unit wave amplitude")
    res["omega"].attrs.update(units="rad/s", long_name="wave frequency")
    res.attrs.update(rung=rung, heading_rad=float(heading_rad), speed_m_s=float(speed_m_s), height_m=float(height_m),
                     ship=ship.name)
    return res


def linear_limit(ship: Ship, spectrum: Spectrum, *, rung: str = "3dof", heading_rad: float = math.pi,
                 speed_m_s: float = 0.0, components: int = 60, seed: int = 1, duration_s: float = 1800.0,
                 n_rao: int = 24, radiation_model: RadiationModel | None = None, dt_s: float | None = None,
                 periods: int = 30) -> dict:
    """Heave and pitch standard deviations in a small irregular sea against the superposition of
    the regular responses (module docstring).

    Parameters
    ----------
    ship, spectrum
        The ship; a small sea (Hs of a metre or less keeps it linear).
    rung, heading_rad, speed_m_s
        The run (long-crested).
    components, seed, duration_s
        The realisation and its length (the first 10 % and the ramp are left out).
    dt_s
        Step of both the regular and the irregular runs [s] (default each run's own default).
    periods
        Length of the regular runs in encounter periods of the longest wave (:func:`regular_responses`).
    n_rao
        Regular-wave frequencies, in equal steps of the components' cumulative energy (0.2–99.8 %);
        the responses are interpolated linearly between them (held at the ends).

    Returns
    -------
    dict
        ``heave_std_m``, ``heave_expected_m``, ``pitch_std_rad``, ``pitch_expected_rad``, their
        ratios, the RAO Dataset (``rao``) and the run Dataset (``run``).
    """
    from rollkit.dynamics.hull import HullSimulator

    rad = radiation_model if radiation_model is not None else RadiationModel.from_ship(ship, speed_m_s)
    sea = irregular_sea(spectrum, components=components, seed=seed, heading_rad=heading_rad)
    energetic = sea.amplitude_m**2 > 1e-4 * float((sea.amplitude_m**2).max())
    # the regular waves where the energy is: equal steps of the components' cumulative energy
    order = np.argsort(sea.omega_rad_s)
    cum = np.cumsum(sea.amplitude_m[order] ** 2)
    cum /= cum[-1]
    grid = np.unique(np.interp(np.linspace(0.002, 0.998, n_rao), cum, sea.omega_rad_s[order]))
    rao = regular_responses(ship, grid, rung=rung, heading_rad=heading_rad, speed_m_s=speed_m_s, radiation_model=rad,
                            dt_s=dt_s, periods=periods)
    sim = HullSimulator(ship, rung, speed_m_s=speed_m_s, radiation_model=rad)
    run = sim.simulate(sea, duration_s=duration_s, analyse=False, roll0_rad=0.0, dt_s=dt_s)
    t = run["time"].values
    keep = t > max(0.1 * duration_s, float(run.attrs["ramp_s"]) + 60.0)
    out = {"rao": rao, "run": run, "sea": sea}
    for name, unit in (("heave", "m"), ("pitch", "rad")):
        h = np.interp(sea.omega_rad_s, rao["omega"].values, rao[f"{name}_rao"].values)
        expected = math.sqrt(0.5 * float(np.sum((sea.amplitude_m * h)[energetic] ** 2)))
        got = float(np.std(run[name].values[0, keep]))
        out[f"{name}_std_{unit}"] = got
        out[f"{name}_expected_{unit}"] = expected
        out[f"{name}_ratio"] = got / expected
    return out
