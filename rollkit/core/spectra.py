"""Wave spectra: JONSWAP, Pierson–Moskowitz / ITTC, a spectrum read from a file.

Every spectrum here is a one-sided spectral density of the elevation in circular frequency,
``S(ω)`` [m² s/rad], with ``m_n = ∫ ω^n S(ω) dω`` and ``Hs = Hm0 = 4 √m0``.

Formulas (the peak frequency ``ω_p = 2π / T_p``):

* **Pierson–Moskowitz, two parameters** (Bretschneider; the ITTC 1978 two-parameter spectrum
  written with the peak period; DNV-RP-C205 (2010) Eq. 3.5.5.1, written there for ``S_PM``)::

      S_PM(ω) = 5/16 Hs² ω_p⁴ ω⁻⁵ exp(-5/4 (ω / ω_p)⁻⁴)

  whose ``m0`` is exactly ``Hs²/16``. Its ITTC form with the mean period ``T1 = m0/m1·2π``,
  ``S = 173 Hs² T1⁻⁴ ω⁻⁵ exp(-691 T1⁻⁴ ω⁻⁴)`` (ITTC 1978; Lewis (ed.), *Principles of Naval
  Architecture* III, 1989, §3.3), is the same spectrum with ``T1 ≈ 0.772 T_p``.
* **Pierson–Moskowitz, fully developed, one parameter** (ITTC 1966/1978 with ``A = 8.1·10⁻³ g²``,
  ``B = 3.11 / Hs²``): ``S = A ω⁻⁵ exp(-B ω⁻⁴)``, peak at ``ω_p = (4B/5)^{1/4}``
  (``T_p ≈ 5.0 √Hs`` s). It is the two-parameter form at that ``T_p``: the ITTC ``A`` gives
  ``m0 = A/(4B) = 0.0627 Hs²``, within 0.3 % of ``Hs²/16``; we keep the two-parameter
  amplitude, so that ``Hs`` is exact.
* **JONSWAP** (Hasselmann et al. 1973; DNV-RP-C205 (2010) Eq. 3.5.5.2–3.5.5.4)::

      S_J(ω) = A_γ S_PM(ω) γ^{exp(-(ω - ω_p)² / (2 σ² ω_p²))},
      σ = 0.07 for ω ≤ ω_p, 0.09 above.

  DNV's normalising factor ``A_γ = 1 - 0.287 ln γ`` keeps ``m0`` within about 1 % of
  ``Hs²/16``; here ``A_γ`` is computed by quadrature so that ``m0 = Hs²/16`` over
  ``0 < ω < ∞`` (``normalise="exact"``, default; outside the integration range the peak
  factor is 1 to 1e-9 and the PM tail is integrated in closed form) or taken from DNV's
  formula (``normalise="dnv"``).

A spectrum read from a file (:func:`read_spectrum`) is interpolated linearly and is zero outside
its table.
"""

from __future__ import annotations

import csv
import math
import os
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

__all__ = ["Spectrum", "jonswap", "pierson_moskowitz", "read_spectrum", "spectral_moment"]

#: Peak-width parameters σ of JONSWAP below and above the peak (Hasselmann et al. 1973)
SIGMA_A, SIGMA_B = 0.07, 0.09


def _check_positive(name: str, value: float) -> float:
    v = float(value)
    if not (math.isfinite(v) and v > 0):
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return v


def _pm_shape(omega: np.ndarray, hs_m: float, omega_p: float) -> np.ndarray:
    """``S_PM(ω)`` of the module docstring [m² s/rad], zero at ω ≤ 0."""
    w = np.asarray(omega, float)
    out = np.zeros_like(w)
    pos = w > 0
    r = omega_p / w[pos]
    out[pos] = 5.0 / 16.0 * hs_m**2 * omega_p**4 * w[pos] ** -5 * np.exp(-1.25 * r**4)
    return out


def _jonswap_peak(omega: np.ndarray, omega_p: float, gamma: float) -> np.ndarray:
    w = np.asarray(omega, float)
    sigma = np.where(w <= omega_p, SIGMA_A, SIGMA_B)
    return gamma ** np.exp(-((w - omega_p) ** 2) / (2.0 * sigma**2 * omega_p**2))


@dataclass(frozen=True)
class Spectrum:
    """A one-sided wave spectrum ``S(ω)`` [m² s/rad] with its name and parameters.

    Call it with frequencies [rad/s]. ``omega_range_rad_s`` bounds where it may be non-zero (for
    discretisation: the range holding all but a negligible part of ``m0``).

    Attributes
    ----------
    name : str
        ``"jonswap"``, ``"pierson-moskowitz"`` or ``"file"``.
    density : callable
        ``S(ω)`` of an array of ω [rad/s] (zero at ω ≤ 0).
    parameters : dict
        What defines it (``hs_m``, ``tp_s``, ``gamma``, ``path``, ...), for metadata.
    omega_range_rad_s : tuple of float
        ``(ω_lo, ω_hi)`` [rad/s] where the density is evaluated when integrating.
    """

    name: str
    density: Callable[[np.ndarray], np.ndarray] = field(repr=False)
    parameters: dict = field(default_factory=dict)
    omega_range_rad_s: tuple[float, float] = (0.05, 6.0)

    def __call__(self, omega: np.ndarray | float) -> np.ndarray:
        return self.density(np.asarray(omega, float))

    def moment(self, n: int = 0) -> float:
        """Spectral moment ``m_n = ∫ ω^n S(ω) dω`` (quadrature over ``omega_range_rad_s``)."""
        return spectral_moment(self, n)

    @property
    def hs_m(self) -> float:
        """``Hm0 = 4 √m0`` [m] of the density (its integral)."""
        return 4.0 * math.sqrt(self.moment(0))

    @property
    def peak_frequency_rad_s(self) -> float:
        """Frequency of the largest density on a fine grid [rad/s]."""
        w = np.linspace(*self.omega_range_rad_s, 20001)
        return float(w[int(np.argmax(self(w)))])


def spectral_moment(spectrum: Spectrum | Callable, n: int = 0, omega_range_rad_s: tuple[float, float] | None = None,
                    points: int = 20001) -> float:
    """``m_n = ∫ ω^n S(ω) dω`` by the composite Simpson rule on ``points`` nodes.

    Parameters
    ----------
    spectrum
        A :class:`Spectrum` or any callable ``S(ω)``.
    n
        Order of the moment.
    omega_range_rad_s
        Integration range [rad/s]; default the spectrum's ``omega_range_rad_s`` (or 0.01–10).
    points
        Odd number of nodes.
    """
    lo, hi = omega_range_rad_s or getattr(spectrum, "omega_range_rad_s", (0.01, 10.0))
    points = int(points) | 1
    w = np.linspace(lo, hi, points)
    f = w**n * np.asarray(spectrum(w), float)
    h = (hi - lo) / (points - 1)
    return float(h / 3.0 * (f[0] + f[-1] + 4.0 * f[1:-1:2].sum() + 2.0 * f[2:-1:2].sum()))


def _range_for(omega_p: float) -> tuple[float, float]:
    """Integration range of the parametric spectra: 0.3 ω_p (e^{-154}: nothing below) to 8 ω_p
    (the ω⁻⁵ tail beyond holds 3.1e-4 of m0 for PM; components are drawn inside it)."""
    return 0.3 * omega_p, 8.0 * omega_p


def pierson_moskowitz(hs_m: float, tp_s: float | None = None) -> Spectrum:
    """The Pierson–Moskowitz spectrum of ``Hs`` and ``T_p`` (module docstring).

    Parameters
    ----------
    hs_m
        Significant wave height Hs = 4 √m0 [m].
    tp_s
        Peak period [s]; ``None`` for the fully developed sea of that ``Hs`` (ITTC one-parameter
        form, ``ω_p = (4/5 · 3.11 / Hs²)^{1/4}``).

    Returns
    -------
    Spectrum
        Its density integrates to ``m0 = Hs²/16`` over ``0 < ω < ∞``; its integration range
        (0.3–8 ω_p) holds all but 3.1e-4 of it (the ω⁻⁵ tail).
    """
    hs = _check_positive("hs_m", hs_m)
    if tp_s is None:
        omega_p = (0.8 * 3.11 / hs**2) ** 0.25
        tp = 2.0 * math.pi / omega_p
    else:
        tp = _check_positive("tp_s", tp_s)
        omega_p = 2.0 * math.pi / tp
    return Spectrum("pierson-moskowitz", lambda w: _pm_shape(w, hs, omega_p),
                    {"hs_m": hs, "tp_s": tp}, _range_for(omega_p))


def jonswap(hs_m: float, tp_s: float, gamma: float = 3.3, normalise: str = "exact") -> Spectrum:
    """The JONSWAP spectrum of ``Hs``, ``T_p`` and peak enhancement ``γ`` (module docstring).

    Parameters
    ----------
    hs_m
        Significant wave height Hs = 4 √m0 [m].
    tp_s
        Peak period [s].
    gamma
        Peak enhancement factor γ ≥ 1 (1: Pierson–Moskowitz; DNV-RP-C205 gives 1–7).
    normalise
        ``"exact"``: ``A_γ`` by quadrature so that ``m0 = Hs²/16`` over the integration range;
        ``"dnv"``: ``A_γ = 1 - 0.287 ln γ``.
    """
    hs = _check_positive("hs_m", hs_m)
    tp = _check_positive("tp_s", tp_s)
    g = float(gamma)
    if not (math.isfinite(g) and 1.0 <= g <= 20.0):
        raise ValueError(f"JONSWAP gamma must be between 1 and 20, got {gamma!r}")
    omega_p = 2.0 * math.pi / tp
    rng = _range_for(omega_p)

    def raw(w: np.ndarray) -> np.ndarray:
        return _pm_shape(w, hs, omega_p) * _jonswap_peak(w, omega_p, g)

    if normalise == "exact":
        # the PM part outside the range, in closed form (its integral over 0..inf is Hs^2/16);
        # there the peak factor is 1 to 1e-9, so it is the JONSWAP's raw tail too
        m0 = hs**2 / 16.0
        tail = m0 - spectral_moment(lambda w: _pm_shape(w, hs, omega_p), 0, rng)
        a_gamma = m0 / (spectral_moment(raw, 0, rng) + tail)
    elif normalise == "dnv":
        a_gamma = 1.0 - 0.287 * math.log(g)
    else:
        raise ValueError(f"normalise must be 'exact' or 'dnv', got {normalise!r}")
    return Spectrum("jonswap", lambda w: a_gamma * raw(w),
                    {"hs_m": hs, "tp_s": tp, "gamma": g, "normalise": normalise, "a_gamma": a_gamma}, rng)


#: accepted column pairs of a spectrum file: (frequency column, density column, density per rad/s factor)
_FILE_COLUMNS = (("omega_rad_s", "S_m2_s_rad", 1.0), ("frequency_hz", "S_m2_per_hz", 1.0 / (2.0 * math.pi)))


def read_spectrum(path: str | os.PathLike) -> Spectrum:
    """A spectrum from a CSV file: columns ``omega_rad_s,S_m2_s_rad`` or ``frequency_hz,S_m2_per_hz``.

    Lines starting with ``#`` are comments. Frequencies must be strictly increasing and
    positive, densities finite and ≥ 0; at least 3 rows. ``S(f)`` per Hz becomes ``S(ω) =
    S(f) / 2π`` at ``ω = 2π f``. The density is linear between rows and zero outside.

    Raises
    ------
    FileNotFoundError
        No such file.
    ValueError
        A missing column, a non-number, non-increasing frequencies or a negative density,
        naming the file, the row and the field.
    """
    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"spectrum file {p} does not exist")
    with p.open(newline="") as fh:
        rows = [line for line in fh if line.strip() and not line.lstrip().startswith("#")]
    reader = csv.DictReader(rows)
    header = [h.strip() for h in (reader.fieldnames or [])]
    for fcol, scol, factor in _FILE_COLUMNS:
        if fcol in header and scol in header:
            break
    else:
        raise ValueError(f"{p}: expected the columns omega_rad_s,S_m2_s_rad or frequency_hz,S_m2_per_hz; "
                         f"found {', '.join(header) or 'no header'}")
    freq, dens = [], []
    for i, row in enumerate(reader, start=2):
        row = {k.strip(): v for k, v in row.items() if k is not None}
        for col, target in ((fcol, freq), (scol, dens)):
            try:
                target.append(float(row[col]))
            except (TypeError, ValueError):
                raise ValueError(f"{p}, data row {i - 1}: field {col!r} must be a number, got {row.get(col)!r}") from None
    f, s = np.asarray(freq), np.asarray(dens)
    if f.size < 3:
        raise ValueError(f"{p}: a spectrum needs at least 3 rows, got {f.size}")
    if not np.all(np.isfinite(f)) or np.any(f <= 0) or np.any(np.diff(f) <= 0):
        raise ValueError(f"{p}: field {fcol!r} must be positive and strictly increasing")
    if not np.all(np.isfinite(s)) or np.any(s < 0):
        bad = int(np.flatnonzero(~(np.isfinite(s) & (s >= 0)))[0]) + 1
        raise ValueError(f"{p}, data row {bad}: field {scol!r} must be a finite density >= 0, got {s[bad - 1]!r}")
    omega = f * (2.0 * math.pi if fcol == "frequency_hz" else 1.0)
    dens_w = s * factor
    if not np.any(dens_w > 0):
        raise ValueError(f"{p}: field {scol!r} is zero everywhere (no waves)")

    def density(w: np.ndarray) -> np.ndarray:
        return np.interp(w, omega, dens_w, left=0.0, right=0.0)

    return Spectrum("file", density, {"path": str(p)}, (float(omega[0]), float(omega[-1])))
