"""Irregular seas as sums of Airy components, and Grim's effective wave.

A sea is ``N`` linear deep-water components (the conventions of :mod:`rollkit.core.waves`:
heading = direction a component travels to, 0 following seas, π head seas; earth axes moving
with the ship's mean speed ``U`` along +x)::

    ζ(x, y, t) = Σ_i a_i cos(k_i (x cos β_i + y sin β_i) - ω_e,i t + ε_i),
    ω_e,i = ω_i - k_i U cos β_i,  k_i = ω_i² / g.

Discretisation (:func:`irregular_sea`): the spectrum's range (:class:`rollkit.core.spectra.Spectrum`
``omega_range_rad_s``) is cut into ``N`` bins of equal width ``Δω``; each component's frequency is
drawn uniformly inside its bin (``spacing="random"``, default), its amplitude is
``a_i = √(2 S(ω_i) Δω)`` and its phase uniform on [0, 2π). With equally spaced frequencies
(``spacing="equal"``: whole multiples of ``Δω`` covering the range) the record repeats
exactly after ``2π/Δω``; random frequencies inside the bins
remove that period (the frequencies are incommensurate), the usual remedy (e.g. Faltinsen,
*Sea Loads on Ships and Offshore Structures*, 1990, §2.3; DNV-RP-C205 (2010) §3.3.2). Short-
crested seas use the single-summation method: each component gets its own direction, drawn
from the spreading function ``D(θ) ∝ cos^{2s}(θ - β0)`` on ``|θ - β0| < π/2`` by inverse
sampling (so no two components share a frequency; the sea stays ergodic).

Random numbers come from ``numpy.random.default_rng(seed)`` (PCG64), the same stream on every
machine and NumPy ≥ 1.17, so a seed gives the same record everywhere (to rounding).

Pressure below the surface (:meth:`IrregularSea.pressure_head`): linear theory gives
``p_d / ρg = Σ a_i e^{k_i z} cos(...)`` for ``z ≤ 0``; Wheeler stretching (Wheeler 1970) evaluates it
at ``z' = z - ζ`` in deep water (the free surface maps to ``z' = 0``), so that the pressure is
finite and zero at the instantaneous surface: ``p/ρg = -z + Σ a_i e^{k_i (z - ζ)} cos(...)`` (at
``z = ζ`` the sum is ζ itself).

The pressure kernel of the hull rungs integrates ``e^{κ η}`` over the wetted sections in closed
form for a few wave numbers κ only; a sum of components is brought to that form by an
**exponential basis** (:func:`exponential_basis`): ``e^{k_i η} ≈ Σ_j W_ij e^{κ_j η}`` on the depth
range ``-D ≤ η ≤ 0`` of the hull, by least squares with ``Σ_j W_ij = 1`` (exact at the surface, so
that the stretched pressure still vanishes there), the ``κ_j`` spaced geometrically between the
2 % and 98 % points of the sea's energy in wave number. Then ``Σ_i ζ_i e^{k_i η} ≈ Σ_j c_j e^{κ_j η}``
with ``c_j = Σ_i W_ij ζ_i``; the fit's error per component is returned with the basis (four
exponentials: ~1 % of the dynamic pressure, energy-weighted, for JONSWAP seas of Tp 8–16 s over
20 m; the short, small components carry most of it).

Grim's effective wave (Grim 1961; e.g. Umeda et al., and Katsumura et al. 2024 for
parametric roll): the regular wave of the ship's length ``L`` that best fits, by least squares
over ``-L/2 ≤ x ≤ L/2`` at the centreline, the instantaneous profile along the hull::

    ζ(x, t) ≈ ζ_c(t) cos(K x) + ζ_s(t) sin(K x),  K = 2π/L.

Over exactly one wave length the two functions are orthogonal with norm ``L/2``, so
``ζ_c = (2/L) ∫ ζ cos(Kx) dx`` and ``ζ_s = (2/L) ∫ ζ sin(Kx) dx``. For a component
``a cos(κ x + θ)`` (``κ = k cos β``, θ its phase at x = 0) the integrals are closed-form::

    ζ_c = a cos θ · (4 κ sin(κL/2)) / (L (K² - κ²)),
    ζ_s = -a sin θ · (4 K sin(κL/2)) / (L (K² - κ²)),

both → ``a cos θ`` and ``-a sin θ`` as ``κ → K`` (the wave of length L is fitted exactly). The
effective amplitude is ``√(ζ_c² + ζ_s²)`` and the crest stands at ``x_c = atan2(ζ_s, ζ_c) / K``
(``ζ_eff cos(K (x - x_c))``). Only the centreline profile enters (a component's variation across
the beam is left out).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import xarray as xr

from rollkit.core.spectra import Spectrum
from rollkit.core.wave_protocol import Wave, WaveComponents

__all__ = ["ComponentWave", "ExponentialBasis", "IrregularSea", "as_sea", "exponential_basis", "grim_transfer",
           "irregular_sea", "realised_spectrum"]

#: spacing rules of :func:`irregular_sea`
SPACINGS = ("random", "equal")
#: samples per block of :meth:`IrregularSea.phasor_sums`
_BLOCK = 256


def _uniform(t: np.ndarray) -> bool:
    """Whether the 1-D times are equally spaced (to 1e-9 of the step)."""
    d = np.diff(t)
    return bool(d.size and d[0] > 0 and np.allclose(d, d[0], rtol=0, atol=1e-9 * d[0]))


@dataclass(frozen=True)
class IrregularSea:
    """A sea of ``N`` deep-water Airy components (module docstring).

    Attributes
    ----------
    amplitude_m, omega_rad_s, heading_rad, phase_rad : numpy.ndarray
        ``(N,)`` amplitudes ``a_i`` [m], absolute frequencies ``ω_i`` [rad/s], headings ``β_i``
        [rad] and phases ``ε_i`` [rad].
    g : float
        Gravity [m/s²].
    metadata : dict
        How it was made (spectrum, parameters, seed, spacing, spreading), for outputs.
    """

    amplitude_m: np.ndarray
    omega_rad_s: np.ndarray
    heading_rad: np.ndarray
    phase_rad: np.ndarray
    g: float = 9.81
    metadata: dict = field(default_factory=dict, compare=False)

    def __post_init__(self) -> None:
        arrays = [np.asarray(getattr(self, n), float).reshape(-1)
                  for n in ("amplitude_m", "omega_rad_s", "heading_rad", "phase_rad")]
        if len({a.size for a in arrays}) != 1 or arrays[0].size == 0:
            raise ValueError("amplitude_m, omega_rad_s, heading_rad and phase_rad must be 1-D arrays of one "
                             f"length >= 1, got sizes {[a.size for a in arrays]}")
        for name, a in zip(("amplitude_m", "omega_rad_s", "heading_rad", "phase_rad"), arrays):
            if not np.all(np.isfinite(a)):
                raise ValueError(f"IrregularSea.{name} must be finite")
            object.__setattr__(self, name, a)
        if np.any(self.amplitude_m < 0) or np.any(self.omega_rad_s <= 0):
            raise ValueError("IrregularSea amplitudes must be >= 0 and frequencies > 0")

    # ------------------------------------------------------------------ per component
    def components(self) -> WaveComponents:
        """The components (:class:`rollkit.core.wave_protocol.WaveComponents`: the wave protocol)."""
        return WaveComponents(self.amplitude_m, self.omega_rad_s, self.heading_rad, self.phase_rad, self.g)

    @property
    def n_components(self) -> int:
        return int(self.amplitude_m.size)

    @property
    def k_rad_m(self) -> np.ndarray:
        """Wave numbers ``k_i = ω_i²/g`` [rad/m]."""
        return self.omega_rad_s**2 / self.g

    def encounter_frequency(self, speed_m_s: float = 0.0) -> np.ndarray:
        """``ω_e,i = ω_i - k_i U cos β_i`` [rad/s] (negative: the component moves aft)."""
        return self.omega_rad_s - self.k_rad_m * float(speed_m_s) * np.cos(self.heading_rad)

    def reference_encounter_frequency(self, speed_m_s: float = 0.0) -> float:
        """``|ω_e|`` [rad/s] of the sea's peak: the spectrum's peak frequency when the sea was drawn
        from one (``metadata["peak_omega_rad_s"]``: the same for every seed, so that realisations
        share their default time step), else the largest component's; at the energy-weighted
        mean heading. The simulators' default step and start-up ramp use it."""
        w = float(self.metadata.get("peak_omega_rad_s", self.omega_rad_s[int(np.argmax(self.amplitude_m))]))
        e = self.amplitude_m**2
        beta = math.atan2(float(np.sum(e * np.sin(self.heading_rad))), float(np.sum(e * np.cos(self.heading_rad))))
        return abs(w - w * w / self.g * float(speed_m_s) * math.cos(beta))

    @property
    def hs_m(self) -> float:
        """Significant height of the components, ``4 √(Σ a_i²/2)`` [m] (the record's expectation)."""
        return 4.0 * math.sqrt(0.5 * float(np.sum(self.amplitude_m**2)))

    def _phase(self, x, y, t, speed_m_s):
        k = self.k_rad_m
        x, y, t = (np.asarray(v, float)[..., None] for v in (x, y, t))
        return (k * (x * np.cos(self.heading_rad) + y * np.sin(self.heading_rad))
                - self.encounter_frequency(speed_m_s) * t + self.phase_rad)

    # ------------------------------------------------------------------ fields
    def elevation(self, x_m, y_m, t_s, speed_m_s: float = 0.0) -> np.ndarray:
        """``ζ(x, y, t)`` [m] in the frame moving at ``speed_m_s``; arguments broadcast.

        Memory grows as (broadcast shape) × N: evaluate long records in pieces
        (:meth:`record` does).
        """
        return np.cos(self._phase(x_m, y_m, t_s, speed_m_s)) @ self.amplitude_m

    def slope(self, x_m, y_m, t_s, speed_m_s: float = 0.0, yaw_rad: float = 0.0) -> np.ndarray:
        """Slope along a ship's x at yaw ψ, ``∂ζ/∂x cos ψ + ∂ζ/∂y sin ψ`` [-]."""
        s = np.sin(self._phase(x_m, y_m, t_s, speed_m_s))
        w = -self.amplitude_m * self.k_rad_m * np.cos(self.heading_rad - float(yaw_rad))
        return s @ w

    def pressure_head(self, x_m, y_m, z_m, t_s, speed_m_s: float = 0.0, stretching: str = "wheeler") -> np.ndarray:
        """Total pressure over ρg below the surface, ``p/ρg`` [m] (zero above it).

        ``stretching="wheeler"``: ``-z + Σ a_i e^{k_i (z - ζ)} cos(...)`` (module docstring); ``"none"``: ``-z + Σ a_i e^{k_i min(z, 0)} cos(...)``, the linear pressure
        with the exponential held at 1 above the calm level.
        """
        ph = self._phase(x_m, y_m, t_s, speed_m_s)
        z = np.asarray(z_m, float)
        c = np.cos(ph)
        zeta = c @ self.amplitude_m
        if stretching == "wheeler":
            e = np.exp(self.k_rad_m * (z - zeta)[..., None])
            p = -z + (c * e) @ self.amplitude_m
        elif stretching == "none":
            e = np.exp(self.k_rad_m * np.minimum(z, 0.0)[..., None])
            p = -z + (c * e) @ self.amplitude_m
        else:
            raise ValueError(f"stretching must be 'wheeler' or 'none', got {stretching!r}")
        return np.where(z <= zeta, p, 0.0)

    def record(self, duration_s: float, dt_s: float = 0.5, x_m: float = 0.0, y_m: float = 0.0,
               speed_m_s: float = 0.0) -> xr.Dataset:
        """The elevation at one point from 0 to ``duration_s``: a Dataset ``wave(time)`` [m]."""
        n = int(math.floor(float(duration_s) / float(dt_s))) + 1
        if n < 2:
            raise ValueError(f"duration_s {duration_s!r} must hold at least two steps of dt_s {dt_s!r}")
        t = np.arange(n) * float(dt_s)
        zeta = self.phasor_sums(t, self.amplitude_m, x_m, y_m, speed_m_s)[0].real
        ds = xr.Dataset({"wave": ("time", zeta)}, coords={"time": t})
        ds["wave"].attrs.update(units="m", long_name="wave elevation")
        ds["time"].attrs.update(units="s", long_name="time")
        ds.attrs.update({k: str(v) for k, v in self.metadata.items()})
        return ds

    def repeat_period_s(self) -> float:
        """Period after which the record repeats [s]: ``2π/Δω`` when every frequency is a whole
        multiple of the smallest spacing ``Δω`` (equal spacing), ``inf`` otherwise (random spacing)."""
        w = np.unique(self.omega_rad_s)
        if w.size < 2:
            return 2.0 * math.pi / float(w[0])
        step = float(np.diff(w).min())
        ratios = w / step
        if np.allclose(ratios, np.round(ratios), atol=1e-9, rtol=0):
            return 2.0 * math.pi / step
        return math.inf

    # ------------------------------------------------------------------ Grim's effective wave
    def grim_effective_wave(self, t_s, length_m: float, speed_m_s: float = 0.0,
                            x_centre_m: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """Grim's effective wave of length ``length_m`` about ``x_centre_m`` (module docstring).

        Returns
        -------
        amplitude_m, crest_m : numpy.ndarray
            Shape of ``t_s``: the effective amplitude ``√(ζ_c² + ζ_s²)`` [m] and the crest
            position ``x_c`` [m] from ``x_centre_m`` (forward positive, in ``(-L/2, L/2]``).
        """
        c, s = self.grim_components(t_s, length_m, speed_m_s, x_centre_m)
        K = 2.0 * math.pi / float(length_m)
        return np.hypot(c, s), np.arctan2(s, c) / K

    def grim_components(self, t_s, length_m: float, speed_m_s: float = 0.0,
                        x_centre_m: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """``(ζ_c(t), ζ_s(t))`` [m] of Grim's fit (module docstring)."""
        tc, ts = grim_transfer(self.k_rad_m * np.cos(self.heading_rad), length_m)
        t = np.asarray(t_s, float)
        if t.ndim == 1 and t.size > _BLOCK and _uniform(t):
            z = self.phasor_sums(t, np.stack([self.amplitude_m * tc, self.amplitude_m * ts]), x_centre_m, 0.0,
                                 speed_m_s)
            return z[0].real, -z[1].imag
        theta = self._phase(x_centre_m, 0.0, t, speed_m_s)
        return np.cos(theta) @ (self.amplitude_m * tc), -(np.sin(theta) @ (self.amplitude_m * ts))

    def phasor_sums(self, t_s: np.ndarray, weights: np.ndarray, x_m: float = 0.0, y_m: float = 0.0,
                    speed_m_s: float = 0.0) -> np.ndarray:
        """``Σ_i w_ji e^{i θ_i(x, y, t)}`` for each row ``w_j`` of ``weights`` at equally spaced times.

        ``θ_i`` is the phase of the module docstring at the fixed point ``(x, y)``. The times are
        cut into blocks of :data:`_BLOCK` samples; in a block starting at ``t0``,
        ``e^{iθ_i(t0 + mΔ)} = e^{iθ_i(t0)} e^{-i ω_e,i m Δ}``, and the second factor is one
        (block, N) matrix for all blocks: a complex matrix product per block instead of a sine
        and a cosine per sample and component (exact: every block's start is evaluated anew).

        Returns
        -------
        numpy.ndarray
            Complex, shape ``(n_weights, n_times)``.
        """
        t = np.asarray(t_s, float)
        w = np.atleast_2d(np.asarray(weights, float))
        if t.size < 2:
            return np.exp(1j * self._phase(x_m, y_m, t, speed_m_s)) @ w.T.astype(complex)
        dt = float(t[1] - t[0])
        we = self.encounter_frequency(speed_m_s)
        m = np.arange(_BLOCK)
        rot = np.exp(-1j * np.outer(m * dt, we))                  # (block, N)
        starts = t[::_BLOCK]
        anchor = np.exp(1j * self._phase(x_m, y_m, starts, speed_m_s))   # (n_blocks, N)
        out = np.empty((w.shape[0], starts.size * _BLOCK), complex)
        for j in range(w.shape[0]):
            # (n_blocks, N) * w -> each block's start phasors; times the rotations: (n_blocks, block)
            out[j] = ((anchor * w[j]) @ rot.T).reshape(-1)
        return out[:, :t.size]


def grim_transfer(kappa_rad_m: np.ndarray, length_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Grim's transfer of a component of apparent wave number κ to ``(ζ_c, ζ_s)`` (module docstring).

    Returns ``(4 κ sin(κL/2) / (L (K² - κ²)), 4 K sin(κL/2) / (L (K² - κ²)))`` with their limits
    (1, 1) at ``|κ| = K`` (a series in ``δ = |κ| - K`` within 1e-6 K of it). ``κ`` may be negative
    (components travelling aft): ``ζ_c`` is even in κ, ``ζ_s`` odd.
    """
    L = float(length_m)
    K = 2.0 * math.pi / L
    kap = np.asarray(kappa_rad_m, float)
    sgn = np.where(kap < 0, -1.0, 1.0)
    ak = np.abs(kap)
    near = np.abs(ak - K) < 1e-6 * K
    safe = np.where(near, K * 2.0, ak)
    den = L * (K**2 - safe**2)
    sn = np.sin(safe * L / 2.0)
    tc = 4.0 * safe * sn / den
    ts = 4.0 * K * sn / den
    # near |κ| = K: sin(κL/2) = -sin(δL/2) ≈ -δL/2, K² - κ² ≈ -2Kδ - δ², so both → 1 (+O(δ))
    d = ak - K
    tc = np.where(near, 1.0 + d * (1.0 / (2.0 * K)), tc)
    ts = np.where(near, 1.0 - d * (1.0 / (2.0 * K)), ts)
    return tc, ts * sgn


@dataclass(frozen=True)
class ExponentialBasis:
    """An exponential basis of a sea's components (module docstring).

    Attributes
    ----------
    kappa_rad_m : numpy.ndarray
        ``(J,)`` basis wave numbers κ_j [rad/m].
    weights : numpy.ndarray
        ``(N, J)`` weights ``W_ij`` (each row sums to 1).
    depth_m : float
        Depth ``D`` of the fit [m].
    max_error : numpy.ndarray
        ``(N,)`` largest ``|Σ_j W_ij e^{κ_j η} - e^{k_i η}|`` over ``-D ≤ η ≤ 0``.
    energy_error : float
        ``√(Σ a_i² err_i² / Σ a_i²)``: the error of the dynamic pressure relative to its scale.
    """

    kappa_rad_m: np.ndarray
    weights: np.ndarray
    depth_m: float
    max_error: np.ndarray
    energy_error: float


def exponential_basis(sea: IrregularSea, depth_m: float, n_basis: int = 4, points: int = 400,
                      kappa_rad_m: np.ndarray | None = None) -> ExponentialBasis:
    """Fit ``e^{k_i η}`` by ``Σ_j W_ij e^{κ_j η}`` on ``-depth_m ≤ η ≤ 0`` (module docstring).

    The constrained least squares (``Σ_j W_ij = 1``) is solved through its KKT system on
    ``points`` equally spaced depths, one right-hand side per component.

    Parameters
    ----------
    sea
        The components.
    depth_m
        Depth of the fit [m]: the deepest wetted point below the local surface (draught plus
        heave plus the largest trough, say).
    n_basis
        Number J of basis exponentials (1–8; 1 is the single wave number of the energy's median).
    points
        Depths of the least-squares fit.
    kappa_rad_m
        The basis wave numbers, given (e.g. another realisation's of the same spectrum: a batch
        shares one basis); ``n_basis`` is then their number.
    """
    d = float(depth_m)
    if not (math.isfinite(d) and d > 0):
        raise ValueError(f"depth_m must be > 0 [m], got {depth_m!r}")
    j = int(n_basis) if kappa_rad_m is None else int(np.size(kappa_rad_m))
    if not 1 <= j <= 8:
        raise ValueError(f"n_basis must be between 1 and 8, got {j!r}")
    k = sea.k_rad_m
    a2 = sea.amplitude_m**2
    order = np.argsort(k)
    cum = np.cumsum(a2[order])
    cum = cum / cum[-1] if cum[-1] > 0 else np.linspace(0.0, 1.0, k.size)
    if kappa_rad_m is not None:
        kappa = np.asarray(kappa_rad_m, float).reshape(-1)
        if not (np.all(np.isfinite(kappa)) and np.all(kappa > 0) and np.all(np.diff(kappa) > 0)):
            raise ValueError("kappa_rad_m must be positive, finite and increasing")
    elif j == 1:
        kappa = np.array([np.interp(0.5, cum, k[order])])
    else:
        kappa = np.geomspace(np.interp(0.02, cum, k[order]), np.interp(0.98, cum, k[order]), j)
        if not np.all(np.diff(kappa) > 0):   # a degenerate (nearly single-frequency) sea
            kappa = kappa[0] * np.geomspace(0.5, 2.0, j)
    eta = np.linspace(-d, 0.0, int(points))
    basis = np.exp(np.outer(eta, kappa))                 # (M, J)
    target = np.exp(np.outer(eta, k))                    # (M, N)
    kkt = np.zeros((j + 1, j + 1))
    kkt[:j, :j] = 2.0 * basis.T @ basis
    kkt[:j, j] = 1.0
    kkt[j, :j] = 1.0
    rhs = np.vstack([2.0 * basis.T @ target, np.ones((1, k.size))])
    w = np.linalg.solve(kkt, rhs)[:j].T                  # (N, J)
    err = np.abs(basis @ w.T - target).max(axis=0)
    energy = float(np.sqrt(np.sum(a2 * err**2) / max(float(np.sum(a2)), 1e-300)))
    return ExponentialBasis(kappa, w, d, err, energy)


def _spreading_directions(rng: np.random.Generator, n: int, mean_rad: float, s: float) -> np.ndarray:
    """``n`` directions drawn from ``D(θ) ∝ cos^{2s}(θ - β0)`` on ``|θ - β0| < π/2`` (inverse CDF on a grid)."""
    grid = np.linspace(-math.pi / 2, math.pi / 2, 4001)
    dens = np.cos(grid) ** (2.0 * s)
    cdf = np.concatenate([[0.0], np.cumsum(0.5 * (dens[1:] + dens[:-1]) * np.diff(grid))])
    cdf /= cdf[-1]
    return mean_rad + np.interp(rng.random(n), cdf, grid)


def irregular_sea(spectrum: Spectrum, *, components: int = 200, seed: int = 1, heading_rad: float = 0.0,
                  spreading_s: float | None = None, spacing: str = "random", duration_s: float | None = None,
                  g: float = 9.81) -> IrregularSea:
    """Components of a realisation of ``spectrum`` (module docstring).

    Parameters
    ----------
    spectrum
        The target spectrum (:mod:`rollkit.core.spectra`).
    components
        Number N of components (≥ 10).
    seed
        Seed of the phases, the frequencies inside their bins and the directions.
    heading_rad
        Mean heading β0 [rad] (0 following seas, π head seas).
    spreading_s
        ``None`` for a long-crested sea; else the exponent ``s`` of ``cos^{2s}`` spreading (> 0;
        e.g. 1 wind sea, 4–8 swell-like).
    spacing
        ``"random"`` (frequencies drawn inside equal bins) or ``"equal"`` (bin centres).
    duration_s
        The run's length: with ``spacing="equal"`` the record would repeat after ``2π/Δω``;
        a duration beyond that raises.

    Raises
    ------
    ValueError
        Fewer than 10 components, an unknown spacing, a repeating record or bad spreading.
    """
    n = int(components)
    if n < 10:
        raise ValueError(f"an irregular sea needs at least 10 components, got {components!r}")
    if spacing not in SPACINGS:
        raise ValueError(f"spacing must be one of {SPACINGS}, got {spacing!r}")
    lo, hi = spectrum.omega_range_rad_s
    dw = (hi - lo) / n
    if spacing == "equal" and duration_s is not None and float(duration_s) > 2.0 * math.pi / dw:
        raise ValueError(f"with {n} equally spaced components (dω = {dw:.4g} rad/s) the record repeats after "
                         f"{2 * math.pi / dw:.0f} s, shorter than the run's {float(duration_s):g} s: use "
                         f"spacing='random' or more components")
    rng = np.random.default_rng(int(seed))
    if spacing == "random":
        omega = lo + dw * (np.arange(n) + rng.random(n))
    else:   # whole multiples of dw, so that the record repeats exactly after 2 pi / dw
        omega = dw * (max(1, round(lo / dw)) + np.arange(n))
    phase = rng.uniform(0.0, 2.0 * math.pi, n)
    if spreading_s is None:
        heading = np.full(n, float(heading_rad))
    else:
        if not (math.isfinite(spreading_s) and spreading_s > 0):
            raise ValueError(f"spreading_s must be > 0 (or None for long-crested), got {spreading_s!r}")
        heading = _spreading_directions(rng, n, float(heading_rad), float(spreading_s))
    amplitude = np.sqrt(2.0 * np.asarray(spectrum(omega), float) * dw)
    meta = {"spectrum": spectrum.name, **{f"spectrum_{k}": v for k, v in spectrum.parameters.items()},
            "peak_omega_rad_s": spectrum.peak_frequency_rad_s,
            "components": n, "seed": int(seed), "spacing": spacing, "mean_heading_rad": float(heading_rad),
            "spreading_s": "none (long-crested)" if spreading_s is None else float(spreading_s)}
    return IrregularSea(amplitude, omega, heading, phase, g, meta)


def realised_spectrum(record: xr.Dataset | np.ndarray, dt_s: float | None = None,
                      segment_s: float = 600.0) -> xr.Dataset:
    """Welch estimate of a record's one-sided spectrum ``S(ω)`` [m² s/rad] and its ``Hm0``.

    Parameters
    ----------
    record
        A Dataset with ``wave(time)`` (:meth:`IrregularSea.record`) or an array with ``dt_s``.
    dt_s
        Sample interval [s] (taken from ``time`` for a Dataset).
    segment_s
        Length of the Welch segments [s] (Hann window, half overlap).

    Returns
    -------
    xarray.Dataset
        ``S(omega)`` and the attributes ``hm0_m = 4 √m0`` of the estimate and ``hs_std_m = 4 std``.
    """
    from scipy.signal import welch

    if isinstance(record, xr.Dataset):
        zeta = np.asarray(record["wave"].values, float)
        t = np.asarray(record["time"].values, float)
        dt = float(t[1] - t[0])
    else:
        zeta = np.asarray(record, float)
        if dt_s is None:
            raise ValueError("dt_s is needed with an array record")
        dt = float(dt_s)
    nper = min(zeta.size, max(16, int(round(segment_s / dt))))
    f, s_f = welch(zeta - zeta.mean(), fs=1.0 / dt, window="hann", nperseg=nper)
    omega = 2.0 * math.pi * f
    s_w = s_f / (2.0 * math.pi)
    m0 = float(np.trapezoid(s_w, omega)) if hasattr(np, "trapezoid") else float(np.trapz(s_w, omega))
    ds = xr.Dataset({"S": ("omega", s_w)}, coords={"omega": omega})
    ds["S"].attrs.update(units="m^2 s/rad", long_name="one-sided wave spectrum, Welch estimate")
    ds["omega"].attrs.update(units="rad/s", long_name="wave frequency")
    ds.attrs.update(hm0_m=4.0 * math.sqrt(m0), hs_std_m=4.0 * float(np.std(zeta)))
    return ds


def as_sea(wave: Wave, *, where: str = "wave"):
    """The :class:`~rollkit.core.seas.IrregularSea` of a wave's components (an IrregularSea itself unchanged).

    Raises
    ------
    TypeError
        ``wave`` has no ``components()``.
    ValueError
        Components that are not 1-D arrays of one length with amplitudes ≥ 0, frequencies > 0,
        or a component steeper than the breaking limit H/λ = 1/7 (the message names ``where``).
    """
    if isinstance(wave, IrregularSea):
        return wave
    if not callable(getattr(wave, "components", None)):
        raise TypeError(f"{where}: expected a wave (RegularWave, IrregularSea or a rollkit.core.wave_protocol.Wave "
                        f"with components()), got {type(wave).__name__}")
    c = WaveComponents(*wave.components())
    try:
        sea = IrregularSea(np.asarray(c.amplitude_m, float), np.asarray(c.omega_rad_s, float),
                           np.asarray(c.heading_rad, float), np.asarray(c.phase_rad, float), g=float(c.g),
                           metadata={"source": type(wave).__name__})
    except ValueError as exc:
        raise ValueError(f"{where} ({type(wave).__name__}.components()): {exc}") from None
    steep = sea.amplitude_m * sea.k_rad_m > math.pi / 7.0   # H/λ > 1/7 (as RegularWave refuses)
    if np.any(steep):
        i = int(np.flatnonzero(steep)[0])
        raise ValueError(f"{where} ({type(wave).__name__}.components()): component {i} (amplitude "
                         f"{sea.amplitude_m[i]:g} m, wave length {2 * math.pi / sea.k_rad_m[i]:g} m) exceeds the "
                         "breaking limit H/λ = 1/7")
    return sea


class ComponentWave:
    """A base for waves of one's own: define :meth:`components`; the fields come from them.

    Every field is that of :func:`as_sea` of the components (:class:`IrregularSea`).
    """

    def components(self) -> WaveComponents:  # pragma: no cover - the subclass's
        raise NotImplementedError("a ComponentWave defines components()")

    def encounter_frequency(self, speed_m_s: float = 0.0) -> np.ndarray:
        """``ω_e`` [rad/s] per component."""
        return as_sea(self).encounter_frequency(speed_m_s)

    def elevation(self, x_m, y_m, t_s, speed_m_s: float = 0.0) -> np.ndarray:
        """``ζ`` [m] (:meth:`rollkit.core.seas.IrregularSea.elevation`)."""
        return as_sea(self).elevation(x_m, y_m, t_s, speed_m_s)

    def slope(self, x_m, y_m, t_s, speed_m_s: float = 0.0, yaw_rad: float = 0.0) -> np.ndarray:
        """Slope along the yawed axis (:meth:`rollkit.core.seas.IrregularSea.slope`)."""
        return as_sea(self).slope(x_m, y_m, t_s, speed_m_s, yaw_rad)

    def pressure_head(self, x_m, y_m, z_m, t_s, speed_m_s: float = 0.0, stretching: str = "wheeler") -> np.ndarray:
        """Pressure head [m] (:meth:`rollkit.core.seas.IrregularSea.pressure_head`)."""
        return as_sea(self).pressure_head(x_m, y_m, z_m, t_s, speed_m_s, stretching)
