"""Roll statistics of irregular-sea runs: amplitudes (peaks), exceedances, rates and their confidence.

Definitions (a record ``φ(t)`` sampled at equal steps, possibly frozen at a capsize):

* **amplitudes** (peaks): the largest ``|φ|`` between two successive zero crossings of ``φ - φ̄``
  (``φ̄`` the record's mean: a static heel is not an amplitude), one per half cycle; the
  incomplete half cycles at the ends are left out.
* **exceedance events** of a level θ: episodes of successive half cycles whose amplitude exceeds
  θ (a roll beyond θ on five successive half cycles is one event of five half cycles; a
  half cycle below θ ends the episode). A capsized run is one more event for every level below
  the capsize angle (unless the capsize ends an episode already counted), and its exposure
  ends at the capsize.
* **rate and probability per hour**: events ``N`` over the exposure ``T`` of all realisations give
  the rate ``λ = N/T``; with Poisson events the probability of at least one exceedance in an hour
  is ``1 - exp(-3600 λ)``. The confidence interval is Garwood's exact Poisson interval,
  ``λ ∈ [χ²(α/2; 2N) / 2T, χ²(1-α/2; 2N+2) / 2T]`` (Garwood 1936; e.g. Johnson, Kemp & Kotz,
  *Univariate Discrete Distributions*, 2005, §4.7). Parametric-roll episodes come in groups
  (a wave group excites several in a row), so even episodes are not quite independent and
  the Poisson interval is too narrow. Beside it: the fraction of
  **realisations** with at least one event, with its Clopper–Pearson (exact binomial) interval,
  the honest measure when realisations are few.
* **largest roll in a duration**: each realisation's ``max |φ - φ̄|`` (the capsize angle for a
  capsized one); their empirical distribution.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import xarray as xr

__all__ = ["DEFAULT_LEVELS_DEG", "exceedance_rates", "roll_amplitudes", "roll_statistics", "sea_state_statistics"]

#: levels of the exceedance counts [deg] (the question designers ask: 25°, 30°, 40°)
DEFAULT_LEVELS_DEG = (25.0, 30.0, 40.0)


def roll_amplitudes(roll_rad: np.ndarray, centre_rad: float | None = None) -> np.ndarray:
    """Amplitudes of a roll record: the largest ``|φ - φ̄|`` of each complete half cycle [rad].

    Parameters
    ----------
    roll_rad
        1-D roll record [rad].
    centre_rad
        The level half cycles are counted about; default the record's mean.
    """
    phi = np.asarray(roll_rad, float).reshape(-1)
    if phi.size < 3:
        return np.empty(0)
    d = phi - (float(np.mean(phi)) if centre_rad is None else float(centre_rad))
    sign = np.signbit(d)
    cross = np.flatnonzero(sign[1:] != sign[:-1]) + 1   # first sample of each new half cycle
    if cross.size < 2:
        return np.empty(0)
    absd = np.abs(d)
    return np.maximum.reduceat(absd[cross[0]:cross[-1]], cross[:-1] - cross[0])


def _statistics(time_s, roll_rad, capsized, capsize_time_s, capsize_angle_rad, levels_deg, settle_s
                ) -> tuple[dict, np.ndarray]:
    """:func:`roll_statistics` and the record's amplitudes (:func:`roll_amplitudes` about its mean)."""
    t = np.asarray(time_s, float)
    phi = np.asarray(roll_rad, float)
    if t.shape != phi.shape or t.ndim != 1 or t.size < 3:
        raise ValueError(f"time_s and roll_rad must be 1-D records of one length >= 3, got {t.shape} and {phi.shape}")
    end = float(capsize_time_s) if capsized and capsize_time_s is not None and np.isfinite(capsize_time_s) else t[-1]
    keep = (t >= t[0] + settle_s) & (t <= end)
    if keep.sum() < 3:
        raise ValueError(f"fewer than 3 samples between settle_s = {settle_s:g} s and the end {end:g} s")
    ph = phi[keep]
    mean = float(np.mean(ph))
    amps = roll_amplitudes(ph, mean)
    levels = np.radians(np.asarray(levels_deg, float))
    events, half_cycles = [], []
    for lv in levels:
        above = amps > lv
        starts = int(np.sum(above[1:] & ~above[:-1])) + int(above[:1].sum())
        # a capsize is an event of its own unless the record already ends inside an episode
        if capsized and lv < capsize_angle_rad and not (above.size and above[-1]):
            starts += 1
        events.append(starts)
        half_cycles.append(int(above.sum()))
    largest = float(np.max(np.abs(ph - mean)))
    if capsized:
        largest = max(largest, float(capsize_angle_rad))
    return ({"std_rad": float(np.std(ph)), "mean_rad": mean, "max_rad": largest,
             "exposure_s": float(t[keep][-1] - t[keep][0]), "n_amplitudes": int(amps.size),
             "levels_deg": [float(x) for x in levels_deg], "events": events, "half_cycles": half_cycles,
             "capsized": bool(capsized)}, amps)


def roll_statistics(time_s: np.ndarray, roll_rad: np.ndarray, *, capsized: bool = False,
                    capsize_time_s: float | None = None, capsize_angle_rad: float = math.radians(60.0),
                    levels_deg: Sequence[float] = DEFAULT_LEVELS_DEG, settle_s: float = 0.0) -> dict:
    """Statistics of one irregular-sea roll record.

    Parameters
    ----------
    time_s, roll_rad
        The record (a capsized run's roll is frozen after ``capsize_time_s``).
    capsized, capsize_time_s, capsize_angle_rad
        Whether it capsized, when, and at what angle (a capsize counts as an exceedance of
        every level below that angle).
    levels_deg
        Exceedance levels [deg].
    settle_s
        Initial part left out (the start-up transient) [s].

    Returns
    -------
    dict
        ``std_rad``, ``mean_rad``, ``max_rad`` (largest ``|φ - φ̄|``), ``exposure_s``,
        ``n_amplitudes``, and per level (lists in the order of ``levels_deg``) ``events``
        (episodes beyond the level, a capsize included) and ``half_cycles`` (half cycles beyond it).
    """
    return _statistics(time_s, roll_rad, capsized, capsize_time_s, capsize_angle_rad, levels_deg, settle_s)[0]


def _garwood(n: int, exposure_s: float, confidence: float) -> tuple[float, float]:
    from scipy.stats import chi2

    a = 1.0 - confidence
    lo = 0.0 if n == 0 else float(chi2.ppf(a / 2, 2 * n)) / (2 * exposure_s)
    hi = float(chi2.ppf(1 - a / 2, 2 * n + 2)) / (2 * exposure_s)
    return lo, hi


def _clopper_pearson(k: int, n: int, confidence: float) -> tuple[float, float]:
    from scipy.stats import beta

    a = 1.0 - confidence
    lo = 0.0 if k == 0 else float(beta.ppf(a / 2, k, n - k + 1))
    hi = 1.0 if k == n else float(beta.ppf(1 - a / 2, k + 1, n - k))
    return lo, hi


def exceedance_rates(stats: Sequence[dict], confidence: float = 0.95) -> dict:
    """Pooled exceedance rates of several realisations' :func:`roll_statistics`.

    Returns
    -------
    dict
        Per level (lists in the order of the levels): ``events``, ``rate_per_hour`` (``N/T``),
        ``probability_per_hour`` (``1 - e^{-λ·1 h}``) with Garwood's Poisson interval
        ``probability_per_hour_lower/upper``, and ``realisations_exceeding`` with the
        Clopper–Pearson interval of the fraction of realisations that exceed
        (``fraction_lower/upper``); ``exposure_h``.
    """
    if not stats:
        raise ValueError("exceedance_rates needs at least one realisation")
    levels = stats[0]["levels_deg"]
    if any(s["levels_deg"] != levels for s in stats):
        raise ValueError("all realisations must count the same levels")
    exposure = float(sum(s["exposure_s"] for s in stats))
    out = {"levels_deg": list(levels), "exposure_h": exposure / 3600.0, "realisations": len(stats), "confidence": confidence}
    keys = ("events", "rate_per_hour", "probability_per_hour", "probability_per_hour_lower",
            "probability_per_hour_upper", "realisations_exceeding", "fraction_exceeding", "fraction_lower",
            "fraction_upper")
    for k in keys:
        out[k] = []
    for i in range(len(levels)):
        n = int(sum(s["events"][i] for s in stats))
        lam = n / exposure
        lo, hi = _garwood(n, exposure, confidence)
        k = int(sum(1 for s in stats if s["events"][i] > 0))
        flo, fhi = _clopper_pearson(k, len(stats), confidence)
        for key, v in zip(keys, (n, 3600 * lam, -math.expm1(-3600 * lam), -math.expm1(-3600 * lo),
                                 -math.expm1(-3600 * hi), k, k / len(stats), flo, fhi)):
            out[key].append(v)
    return out


def sea_state_statistics(records: Sequence[tuple], *, capsize_angle_rad: float = math.radians(60.0),
                         levels_deg: Sequence[float] = DEFAULT_LEVELS_DEG, settle_s: float = 0.0,
                         confidence: float = 0.95, amplitude_bins_deg: np.ndarray | None = None) -> xr.Dataset:
    """Short-term statistics of a sea state from realisations ``(time_s, roll_rad, capsized, capsize_time_s)``.

    Returns
    -------
    xarray.Dataset
        ``probability_per_hour`` (+ ``_lower``/``_upper``) and ``events`` over ``level``;
        ``amplitude_pdf`` over ``amplitude`` (the pooled peaks' histogram density [1/rad]);
        ``largest_roll`` and ``roll_std`` over ``realisation``; attributes ``exposure_h``.
    """
    both = [_statistics(t, r, bool(c), ct, capsize_angle_rad, levels_deg, settle_s) for t, r, c, ct in records]
    stats = [b[0] for b in both]
    peaks = [b[1] for b in both]
    rates = exceedance_rates(stats, confidence)
    allp = np.concatenate(peaks) if peaks else np.empty(0)
    bins = np.radians(np.arange(0.0, 62.0, 1.0)) if amplitude_bins_deg is None else np.radians(np.asarray(amplitude_bins_deg))
    dens, edges = np.histogram(allp, bins=bins, density=False)
    width = np.diff(edges)
    pdf = dens / (max(allp.size, 1) * width)
    lev = np.radians(np.asarray(levels_deg, float))
    ds = xr.Dataset(
        {"probability_per_hour": ("level", rates["probability_per_hour"]),
         "probability_per_hour_lower": ("level", rates["probability_per_hour_lower"]),
         "probability_per_hour_upper": ("level", rates["probability_per_hour_upper"]),
         "events": ("level", rates["events"]),
         "fraction_exceeding": ("level", rates["fraction_exceeding"]),
         "amplitude_pdf": ("amplitude", pdf),
         "largest_roll": ("realisation", [s["max_rad"] for s in stats]),
         "roll_std": ("realisation", [s["std_rad"] for s in stats]),
         "capsized": ("realisation", [int(s["capsized"]) for s in stats])},
        coords={"level": lev, "amplitude": 0.5 * (edges[1:] + edges[:-1]), "realisation": np.arange(len(stats))})
    meta = {"probability_per_hour": ("1", "probability of at least one roll beyond the level in an hour (Poisson)"),
            "probability_per_hour_lower": ("1", f"lower {confidence:.0%} bound of the probability per hour (Garwood)"),
            "probability_per_hour_upper": ("1", f"upper {confidence:.0%} bound of the probability per hour (Garwood)"),
            "events": ("1", "episodes of roll beyond the level (a capsize included), all realisations"),
            "fraction_exceeding": ("1", "fraction of realisations with a roll beyond the level"),
            "amplitude_pdf": ("1/rad", "probability density of the roll amplitude (half-cycle peaks), pooled"),
            "largest_roll": ("rad", "largest |roll - mean| of the realisation (capsize angle if capsized)"),
            "roll_std": ("rad", "standard deviation of roll of the realisation"),
            "capsized": ("1", "the realisation capsized"),
            "level": ("rad", "roll level of the exceedance counts"),
            "amplitude": ("rad", "roll amplitude, bin centre"),
            "realisation": ("1", "realisation index")}
    for k, (u, ln) in meta.items():
        ds[k].attrs.update(units=u, long_name=ln)
    ds.attrs.update(exposure_h=rates["exposure_h"], realisations=len(stats), confidence=confidence,
                    settle_s=float(settle_s))
    return ds
