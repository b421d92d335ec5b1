"""Roll damping models the simulator takes: one protocol, a few implementations.

Every model gives the damping term ``D(φ, φ')`` of the roll equation (an acceleration,
[rad/s²]; DESIGN.md's symbols)

    φ'' + D(φ, φ') + ω0² (φ + k3 φ³) = ...,

vectorised over a batch of runs (NumPy broadcasting of the state against the model's
parameters), and its *equivalent linear damping* ``ν_e(A)`` [1/s].

What "equivalent" means
-----------------------
For a harmonic motion ``φ = A cos(ω t)`` the equivalent linear damping is the ``ν_e`` whose
linear term ``2 ν_e φ'`` dissipates the same energy per cycle as ``D``:

    2 ν_e π ω A² = ∮ D dφ = ∫_0^{2π/ω} D(φ, φ') φ' dt.

This is also the first-order Krylov–Bogoliubov averaging of the damping term: the slow
amplitude equation ``A' = -(1/ω) <D(A cos θ, -A ω sin θ) sin θ>`` becomes ``A' = -ν_e(A) A``
(Krylov & Bogoliubov 1947; Nayfeh & Mook, *Nonlinear Oscillations*, 1979, ch. 4; for roll,
Himeno 1981, Eq. 8–10, as cited in :mod:`rollkit.analysis.decay.fit`). For the polynomial damping
``D = 2 ν φ' + α φ'|φ'| + β φ'³`` the two integrals ``∮|sin|³ = 8/3`` and ``∮ sin⁴ = 3π/4``
give (the paper's Eq. 4, with the oscillation frequency ω)

    ν_e(A) = ν + (4 / (3π)) ω α A + (3/8) ω² β A².

This formula has one implementation, :func:`nu_equivalent` (its regressor columns:
:func:`nu_regressors`); the decay fit, the virtual tank and the figures call it. In a decay
test the oscillation frequency is the natural frequency ω0; at parametric resonance the roll
oscillates at ω_e / 2 instead. :meth:`DampingModel.nu_e` therefore takes the frequency ω of
the harmonic motion as its second argument (ω0 for a decay, ω_e/2 in the averaging of
:mod:`rollkit.stability.floquet`).

Damping as a force
------------------
The per-unit-inertia term ``D`` is the 1-DOF form. The hull rungs need the roll *moment*:
every model also gives ``M = I D(φ, φ')`` [N m] for a roll inertia ``I`` (added inertia
included, the inertia the per-unit coefficients refer to) through :meth:`DampingModel.moment`,
``moment(phi, dphi, omega, inertia_kg_m2) = inertia_kg_m2 * acceleration(phi, dphi, omega)``.
The moment has the sign of the roll velocity: subtract it in the roll equation. ``omega`` is
the frequency estimate the amplitude-dependent models need (the natural frequency in a decay,
the response frequency in waves); the polynomial ignores it.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Callable, Protocol, runtime_checkable

import numpy as np
from rollkit.core.messages import plain



if TYPE_CHECKING:  # pragma: no cover
    import xarray as xr

    from rollkit.analysis.decay import DecayFit

__all__ = ["BlendResult", "BlendingError", "DampingModel", "IkedaDamping", "LinearDamping", "PolynomialDamping",
           "TabulatedDamping", "blend_damping", "damping_moment", "dissipated_energy_per_cycle", "ikeda_damping",
           "nu_energy_balance", "nu_equivalent", "nu_regressors"]

#: Coefficients of α and β in ν_e(A): ``(4/(3π)) ω A`` and ``(3/8) ω² A²`` (module docstring).
_QUADRATIC = 4.0 / (3.0 * np.pi)
_CUBIC = 0.375


def nu_regressors(A: np.ndarray | float, omega: np.ndarray | float) -> np.ndarray:
    """Columns multiplying (ν, α, β) in ν_e(A): ``[1, (4/(3π)) ω A, (3/8) ω² A²]``.

    Parameters
    ----------
    A : array_like
        Roll amplitudes [rad].
    omega : float or array_like
        Frequency of the harmonic motion [rad/s] (ω0 in a decay test).

    Returns
    -------
    numpy.ndarray
        Shape ``broadcast(A, omega).shape + (3,)`` (``(len(A), 3)`` for a 1-D A).
    """
    A, w = np.broadcast_arrays(_arr(A), _arr(omega))
    return np.stack([np.ones_like(A), _QUADRATIC * w * A, _CUBIC * w * w * A * A], axis=-1)


def nu_equivalent(A: np.ndarray | float, omega: np.ndarray | float, nu: np.ndarray | float,
                  alpha: np.ndarray | float = 0.0, beta: np.ndarray | float = 0.0) -> np.ndarray:
    """Equivalent linear damping ``ν_e = ν + (4/(3π)) ω α A + (3/8) ω² β A²`` [1/s] (the paper's Eq. 4).

    The one implementation of the formula (module docstring for its derivation); everything
    broadcasts (a batch of coefficients against a batch of amplitudes).

    Parameters
    ----------
    A : array_like
        Roll amplitude [rad].
    omega : float or array_like
        Frequency of the harmonic motion [rad/s]: ω0 in a decay test, ω_e / 2 at parametric
        resonance.
    nu, alpha, beta : float or array_like
        Linear [1/s], quadratic [1/rad] and cubic [s/rad²] damping coefficients.

    Returns
    -------
    numpy.ndarray
        ν_e [1/s], the broadcast shape of the arguments.
    """
    A, w = _arr(A), _arr(omega)
    return nu + _QUADRATIC * w * alpha * A + _CUBIC * w * w * beta * A * A


def damping_moment(model: "DampingModel", phi: np.ndarray, dphi: np.ndarray, omega: np.ndarray | float,
                   inertia_kg_m2: np.ndarray | float) -> np.ndarray:
    """Roll damping moment ``M = I D(φ, φ')`` [N m] of any model (the sign of φ').

    The force form of the per-unit-inertia damping term (module docstring, "Damping as a
    force"): what the models' :meth:`~DampingModel.moment` returns.

    Parameters
    ----------
    model : DampingModel
    phi, dphi : numpy.ndarray
        Roll angle [rad] and rate [rad/s].
    omega : float or numpy.ndarray
        Frequency estimate of the motion [rad/s] (used by amplitude-dependent models).
    inertia_kg_m2 : float or numpy.ndarray
        Roll inertia the per-unit coefficients refer to, added inertia included [kg m²].

    Returns
    -------
    numpy.ndarray
    """
    inertia = _arr(inertia_kg_m2)
    if not (np.all(np.isfinite(inertia)) and np.all(inertia > 0)):
        raise ValueError(f"damping moment: inertia_kg_m2 must be > 0, got {plain(inertia_kg_m2)}")
    return inertia * model.acceleration(phi, dphi, omega)


@runtime_checkable
class DampingModel(Protocol):
    """What the simulator needs from a damping model.

    Implementations are immutable; their parameters may be arrays of shape ``(n_runs,)`` (a
    batch), broadcasting against the state arrays.
    """

    def acceleration(self, phi: np.ndarray, dphi: np.ndarray, omega0: np.ndarray | float) -> np.ndarray:
        """Damping term ``D(φ, φ')`` of the roll equation [rad/s²]: the 1-DOF form per unit inertia.

        Parameters
        ----------
        phi, dphi : numpy.ndarray
            Roll angle [rad] and rate [rad/s], any shape broadcasting with the parameters.
        omega0 : float or numpy.ndarray
            Natural frequency [rad/s] (used by amplitude-dependent models).

        Returns
        -------
        numpy.ndarray
        """
        ...

    def moment(self, phi: np.ndarray, dphi: np.ndarray, omega: np.ndarray | float,
               inertia_kg_m2: np.ndarray | float) -> np.ndarray:
        """Roll damping moment [N m], ``inertia_kg_m2 * acceleration(phi, dphi, omega)``.

        Parameters
        ----------
        phi, dphi : numpy.ndarray
            Roll angle [rad] and rate [rad/s].
        omega : float or numpy.ndarray
            Frequency estimate of the motion [rad/s] (amplitude-dependent models).
        inertia_kg_m2 : float or numpy.ndarray
            Roll inertia the per-unit coefficients refer to, added inertia included [kg m²].

        Returns
        -------
        numpy.ndarray
            With the sign of the roll velocity (subtract it in the roll equation).
        """
        ...

    def nu_e(self, A: np.ndarray | float, omega: np.ndarray | float) -> np.ndarray:
        """Equivalent linear damping [1/s] of the harmonic motion ``A cos(ω t)``.

        Parameters
        ----------
        A : array_like
            Amplitude [rad].
        omega : float or numpy.ndarray
            Frequency ω of the harmonic motion [rad/s]: the natural frequency ω0 in a decay
            test, ω_e / 2 at parametric resonance.

        Returns
        -------
        numpy.ndarray
        """
        ...


def _arr(x: np.ndarray | float) -> np.ndarray:
    return np.asarray(x, dtype=float)


@dataclass(frozen=True, eq=False)
class PolynomialDamping:
    """Linear + quadratic + cubic damping, ``D = 2 ν φ' + α φ'|φ'| + β φ'³``.

    The decay equation of DESIGN.md; the parameters may be arrays (a batch of runs).

    Attributes
    ----------
    nu : float or numpy.ndarray
        Linear damping [1/s].
    alpha : float or numpy.ndarray
        Quadratic damping [1/rad].
    beta : float or numpy.ndarray
        Cubic damping [s/rad²].
    """

    nu: np.ndarray | float
    alpha: np.ndarray | float = 0.0
    beta: np.ndarray | float = 0.0

    def __post_init__(self) -> None:
        for name in ("nu", "alpha", "beta"):
            value = getattr(self, name)
            arr = _arr(value)
            if not np.all(np.isfinite(arr)):
                raise ValueError(f"PolynomialDamping.{name} must be finite, got {plain(value)}")
            object.__setattr__(self, name, float(arr) if arr.ndim == 0 else arr)

    @classmethod
    def from_decay_fit(cls, fit: "DecayFit") -> "PolynomialDamping":
        """The damping identified from roll-decay records.

        Parameters
        ----------
        fit : rollkit.analysis.decay.DecayFit
            Result of :func:`rollkit.analysis.decay.fit_decay`; its chosen ``fit.damping.coef``
            (ν, α, β) are taken.

        Returns
        -------
        PolynomialDamping
        """
        c = fit.damping.coef
        return cls(nu=float(c["nu"]), alpha=float(c["alpha"]), beta=float(c["beta"]))

    @cached_property
    def _terms(self) -> tuple[bool, bool]:
        return bool(np.any(_arr(self.alpha) != 0.0)), bool(np.any(_arr(self.beta) != 0.0))

    @cached_property
    def _two_nu(self) -> np.ndarray | float:
        return 2.0 * self.nu

    def acceleration(self, phi: np.ndarray, dphi: np.ndarray, omega0: np.ndarray | float) -> np.ndarray:
        """``2 ν φ' + α φ'|φ'| + β φ'³`` [rad/s²] (φ and ω0 are not used)."""
        quad, cub = self._terms
        out = self._two_nu * dphi
        if quad:
            out = out + self.alpha * dphi * np.abs(dphi)
        if cub:
            out = out + self.beta * dphi * dphi * dphi
        return out

    def nu_e(self, A: np.ndarray | float, omega: np.ndarray | float) -> np.ndarray:
        """``ν + (4/(3π)) ω α A + (3/8) ω² β A²`` [1/s] at the motion frequency ω (:func:`nu_equivalent`)."""
        return nu_equivalent(A, omega, self.nu, self.alpha, self.beta)

    def moment(self, phi: np.ndarray, dphi: np.ndarray, omega: np.ndarray | float,
               inertia_kg_m2: np.ndarray | float) -> np.ndarray:
        """``I (2 ν φ' + α φ'|φ'| + β φ'³)`` [N m] (:func:`damping_moment`; ω is not used)."""
        return damping_moment(self, phi, dphi, omega, inertia_kg_m2)


def LinearDamping(nu: np.ndarray | float) -> PolynomialDamping:  # noqa: N802 - a named constructor
    """Linear damping ``D = 2 ν φ'``: a :class:`PolynomialDamping` with α = β = 0.

    Parameters
    ----------
    nu : float or numpy.ndarray
        Linear damping [1/s].

    Returns
    -------
    PolynomialDamping
    """
    return PolynomialDamping(nu=nu)


@dataclass(frozen=True, eq=False)
class TabulatedDamping:
    """A measured or predicted curve ν_e(A), applied as ``D = 2 ν_e(A_inst) φ'``.

    The instantaneous amplitude is that of the linear oscillator through the current state,
    ``A_inst = sqrt(φ² + (φ'/ω0)²)``. For a harmonic motion at the natural frequency it is
    constant and equal to A, so the curve is reproduced exactly in the energy-per-cycle sense
    (module docstring); at another frequency ω it swings between ``A min(1, ω/ω0)`` and
    ``A max(1, ω/ω0)`` over the cycle, and the model's equivalent damping is the curve
    averaged over that range (second order in ``ω/ω0 - 1`` for a smooth curve).

    Interpolation of the curve: linear between the points; constant (the first value) below
    the first amplitude; above the last amplitude linear with the slope of the last segment
    when that slope is positive and constant (the last value) otherwise — the curve is never
    extrapolated below its last value, so a falling tail cannot turn the damping negative.

    Attributes
    ----------
    amplitude : numpy.ndarray
        Strictly increasing amplitudes [rad], shape ``(n_points,)``, at least two.
    nu_e : numpy.ndarray
        Equivalent linear damping [1/s], shape ``(n_points,)`` or ``(n_runs, n_points)`` for a
        batch of curves on the common amplitude grid.

    Notes
    -----
    The method :meth:`nu_e` shares its name with the attribute holding the table; the table is
    stored as :attr:`table` and the constructor argument is called ``nu_e``.
    """

    amplitude: np.ndarray
    table: np.ndarray

    def __init__(self, amplitude: np.ndarray, nu_e: np.ndarray) -> None:
        amp = _arr(amplitude)
        tab = _arr(nu_e)
        if amp.ndim != 1 or amp.size < 2:
            raise ValueError(f"TabulatedDamping: amplitude must be 1-D with at least 2 points, got shape {amp.shape}")
        if not np.all(np.diff(amp) > 0):
            raise ValueError("TabulatedDamping: amplitude must be strictly increasing")
        if tab.ndim not in (1, 2) or tab.shape[-1] != amp.size:
            raise ValueError(f"TabulatedDamping: nu_e must have shape ({amp.size},) or (n_runs, {amp.size}), "
                             f"got {tab.shape}")
        if not (np.all(np.isfinite(amp)) and np.all(np.isfinite(tab))):
            raise ValueError("TabulatedDamping: amplitude and nu_e must be finite")
        object.__setattr__(self, "amplitude", amp)
        object.__setattr__(self, "table", tab)

    @cached_property
    def _tail(self) -> tuple[np.ndarray, np.ndarray]:
        last = self.table[..., -1]
        slope = (self.table[..., -1] - self.table[..., -2]) / (self.amplitude[-1] - self.amplitude[-2])
        return last, np.maximum(slope, 0.0)

    def curve(self, A: np.ndarray | float) -> np.ndarray:
        """The interpolated curve ν_e(A) [1/s] (class docstring for the rules).

        Parameters
        ----------
        A : array_like
            Amplitudes [rad]; for a batch of curves, shape ``(n_runs,)`` (or broadcasting to it).

        Returns
        -------
        numpy.ndarray
        """
        A = _arr(A)
        amp, tab = self.amplitude, self.table
        last, slope = self._tail
        if tab.ndim == 1:
            inside = np.interp(A, amp, tab)
        else:
            A_b = np.broadcast_to(A, np.broadcast_shapes(A.shape, tab.shape[:1]))
            k = np.clip(np.searchsorted(amp, A_b, side="right") - 1, 0, amp.size - 2)
            rows = np.arange(tab.shape[0]) if A_b.ndim else 0
            lo, hi = tab[rows, k], tab[rows, k + 1]
            u = np.clip((A_b - amp[k]) / (amp[k + 1] - amp[k]), 0.0, 1.0)
            inside = lo + u * (hi - lo)
            A = A_b
        return np.where(A > amp[-1], last + slope * (A - amp[-1]), inside)

    def acceleration(self, phi: np.ndarray, dphi: np.ndarray, omega0: np.ndarray | float) -> np.ndarray:
        """``2 ν_e(A_inst) φ'`` with ``A_inst = sqrt(φ² + (φ'/ω0)²)`` [rad/s²]."""
        a_inst = np.sqrt(phi * phi + (dphi / omega0) ** 2)
        return 2.0 * self.curve(a_inst) * dphi

    def nu_e(self, A: np.ndarray | float, omega: np.ndarray | float) -> np.ndarray:
        """The curve at A [1/s]; a table carries no frequency dependence, ``omega`` only broadcasts."""
        out = self.curve(A)
        return out + 0.0 * _arr(omega)

    def moment(self, phi: np.ndarray, dphi: np.ndarray, omega: np.ndarray | float,
               inertia_kg_m2: np.ndarray | float) -> np.ndarray:
        """``I 2 ν_e(A_inst) φ'`` [N m], ``A_inst = sqrt(φ² + (φ'/ω)²)`` (:func:`damping_moment`)."""
        return damping_moment(self, phi, dphi, omega, inertia_kg_m2)


def dissipated_energy_per_cycle(model: DampingModel, A: np.ndarray | float, omega: np.ndarray | float,
                                omega0: np.ndarray | float | None = None, n: int = 2048) -> np.ndarray:
    """Energy (per unit inertia) dissipated by ``D`` over one cycle of ``φ = A cos(ω t)``.

    ``E = ∫_0^{2π/ω} D(φ, φ') φ' dt`` by the trapezoidal rule on ``n`` points (spectrally
    accurate for a periodic integrand). ``E / (π ω A²)`` is twice the equivalent linear damping
    (module docstring), an independent check on :meth:`DampingModel.nu_e`.

    Parameters
    ----------
    model : DampingModel
        The damping (scalar parameters: the quadrature runs along a trailing axis).
    A : array_like
        Amplitude [rad].
    omega : array_like
        Frequency of the motion [rad/s].
    omega0 : array_like, optional
        Natural frequency passed to the model [rad/s] (default: ``omega``).
    n : int
        Quadrature points per cycle.

    Returns
    -------
    numpy.ndarray
        Energy per unit roll inertia [rad²/s²].
    """
    A = _arr(A)[..., None]
    omega = _arr(omega)[..., None]
    w0 = omega if omega0 is None else _arr(omega0)[..., None]
    theta = 2.0 * np.pi * np.arange(n) / n
    phi = A * np.cos(theta)
    dphi = -A * omega * np.sin(theta)
    power = model.acceleration(phi, dphi, w0) * dphi
    return power.mean(axis=-1) * (2.0 * np.pi / omega[..., 0])


def nu_energy_balance(model: DampingModel, A: np.ndarray | float, omega: np.ndarray | float,
                      omega0: np.ndarray | float | None = None) -> np.ndarray:
    """Equivalent linear damping ν_e [1/s] of any model by the energy balance over one cycle.

    ``ν_e = E / (2π ω A²)`` with ``E`` from :func:`dissipated_energy_per_cycle` on
    ``φ = A cos(ω t)``: what the damping term the simulator integrates dissipates at the
    motion frequency ω (for polynomial damping the paper's Eq. 4 at ω, :func:`nu_equivalent`).
    Amplitudes below 1e-6 rad are taken as 1e-6 rad.

    Parameters
    ----------
    model : DampingModel
    A : array_like
        Amplitude [rad].
    omega : float or array_like
        Frequency of the motion [rad/s].
    omega0 : float or array_like, optional
        Natural frequency passed to the model [rad/s] (default: ``omega``).

    Returns
    -------
    numpy.ndarray
        At least 1-D.
    """
    A = np.maximum(np.atleast_1d(_arr(A)), 1e-6)
    energy = dissipated_energy_per_cycle(model, A, omega, omega0=omega0)
    return energy / (2.0 * np.pi * _arr(omega) * A * A)


# ---------------------------------------------------------------------- Ikeda-based models
class BlendingError(RuntimeError):
    """The blended (Ikeda-iterated) damping did not converge; the message gives the history."""


class IkedaDamping:
    """Ikeda's damping at the current roll amplitude and frequency, for the simulator.

    Holds the equivalent linear Ikeda damping ``B44(φa, ω)`` [N m s] on a grid of amplitudes
    and frequencies and the roll inertia ``I44`` (added inertia included); the equivalent
    linear damping of the decay equation is ``ν_e(A, ω) = B44(A, ω) / (2 I44)``
    (bilinear interpolation; outside the grid the nearest frequency and, in amplitude, the
    rules of :class:`TabulatedDamping`). In the simulator the damping term is
    ``D = 2 ν_e(A_inst, ω) φ'`` with the instantaneous amplitude
    ``A_inst = sqrt(φ² + (φ'/ω)²)``, evaluated at ``frequency`` — the roll frequency of the
    response (``ω0`` for a decay, ``ω_e / 2`` in principal parametric resonance) — or, when
    ``frequency`` is None, at the ``omega0`` the simulator passes.

    Parameters
    ----------
    amplitude : numpy.ndarray
        Strictly increasing roll amplitudes [rad], at least two.
    omega : numpy.ndarray
        Strictly increasing roll frequencies [rad/s] (one is enough).
    b44 : numpy.ndarray
        ``B44`` [N m s], shape ``(n_amplitude, n_omega)``, finite and non-negative.
    inertia_kg_m2 : float
        Roll inertia including added inertia [kg m²].
    frequency : float, optional
        Roll frequency at which the simulator evaluates the table [rad/s].
    """

    def __init__(self, amplitude: np.ndarray, omega: np.ndarray, b44: np.ndarray, inertia_kg_m2: float,
                 frequency: float | None = None) -> None:
        amp, om = _arr(amplitude).ravel(), _arr(omega).ravel()
        tab = _arr(b44)
        if tab.ndim == 1 and tab.size == amp.size and om.size == 1:
            tab = tab[:, None]
        if amp.size < 2 or not np.all(np.diff(amp) > 0):
            raise ValueError("IkedaDamping: amplitude must be strictly increasing with at least 2 points")
        if om.size < 1 or not np.all(np.diff(om) > 0) or np.any(om <= 0):
            raise ValueError("IkedaDamping: omega must be positive and strictly increasing")
        if tab.shape != (amp.size, om.size):
            raise ValueError(f"IkedaDamping: b44 must have shape ({amp.size}, {om.size}), got {tab.shape}")
        if not np.all(np.isfinite(tab)) or np.any(tab < 0):
            raise ValueError("IkedaDamping: B44(phi_a, omega) must be finite and non-negative")
        if not (np.isfinite(inertia_kg_m2) and inertia_kg_m2 > 0):
            raise ValueError(f"IkedaDamping: inertia_kg_m2 must be > 0, got {plain(inertia_kg_m2)}")
        if frequency is not None and not (np.isfinite(frequency) and frequency > 0):
            raise ValueError(f"IkedaDamping: frequency must be > 0 [rad/s], got {plain(frequency)}")
        self.amplitude, self.omega, self.b44 = amp, om, tab
        self.inertia_kg_m2 = float(inertia_kg_m2)
        self.frequency = None if frequency is None else float(frequency)
        self._cache: dict[float, TabulatedDamping] = {}
        self._fixed = None if self.frequency is None else self._at(self.frequency)

    @classmethod
    def from_dataset(cls, ds: "xr.Dataset", inertia_kg_m2: float, *, speed: float | None = None,
                     frequency: float | None = None) -> "IkedaDamping":
        """From an Ikeda Dataset (:func:`rollkit.damping.ikeda.ship.ikeda_ship`) at one speed.

        Parameters
        ----------
        ds : xarray.Dataset
            With ``B44_total`` over ``phi_a``, ``omega`` (and ``speed``).
        inertia_kg_m2 : float
            Roll inertia including added inertia [kg m²].
        speed : float, optional
            Speed [m/s] to select (required when the Dataset has several).
        frequency : float, optional
            See the class docstring.
        """
        b = ds["B44_total"]
        if "speed" in b.dims:
            if speed is None and b.sizes["speed"] != 1:
                raise ValueError("IkedaDamping.from_dataset: the Dataset has several speeds; pass speed=")
            b = b.isel(speed=0) if speed is None else b.sel(speed=speed, method="nearest")
        b = b.transpose("phi_a", "omega")
        return cls(b["phi_a"].values, b["omega"].values, b.values, inertia_kg_m2, frequency)

    def tabulated(self, omega: float) -> TabulatedDamping:
        """The curve ν_e(A) [1/s] at one roll frequency [rad/s] as a :class:`TabulatedDamping`."""
        if not (np.isfinite(omega) and omega > 0):
            raise ValueError(f"IkedaDamping.tabulated: omega must be > 0 [rad/s], got {plain(omega)}")
        return self._at(float(omega))

    def _at(self, omega: float) -> TabulatedDamping:
        """The curve ν_e(A) at one frequency (linear in ω between columns, nearest outside), cached."""
        key = float(omega)
        cached = self._cache.get(key)
        if cached is None:
            om, nu = self.omega, self.b44 / (2.0 * self.inertia_kg_m2)
            if om.size == 1:
                col = nu[:, 0]
            else:
                w = min(max(key, om[0]), om[-1])
                k = int(min(max(np.searchsorted(om, w, side="right") - 1, 0), om.size - 2))
                u = (w - om[k]) / (om[k + 1] - om[k])
                col = (1.0 - u) * nu[:, k] + u * nu[:, k + 1]
            cached = TabulatedDamping(self.amplitude, col)
            if len(self._cache) < 256:
                self._cache[key] = cached
        return cached

    def curve(self, A: np.ndarray | float, omega: np.ndarray | float) -> np.ndarray:
        """``ν_e(A, ω) = B44(A, ω) / (2 I44)`` [1/s] (class docstring for the interpolation)."""
        A, omega = np.broadcast_arrays(_arr(A), _arr(omega))
        values = np.unique(omega)
        if values.size == 1:
            return self._at(float(values[0])).curve(A)
        out = np.empty(A.shape)
        for w in values:
            sel = omega == w
            out[sel] = self._at(float(w)).curve(A[sel])
        return out

    def acceleration(self, phi: np.ndarray, dphi: np.ndarray, omega0: np.ndarray | float) -> np.ndarray:
        """``2 ν_e(A_inst, ω) φ'`` [rad/s²], ``ω`` = :attr:`frequency` or ``omega0``.

        ``A_inst = sqrt(φ² + (φ'/ω)²)`` with the same ω (the frequency of the oscillation).
        """
        if self.frequency is not None:
            a_inst = np.sqrt(phi * phi + (dphi / self.frequency) ** 2)
            return 2.0 * self._fixed.curve(a_inst) * dphi
        a_inst = np.sqrt(phi * phi + (dphi / omega0) ** 2)
        return 2.0 * self.curve(a_inst, omega0) * dphi

    def nu_e(self, A: np.ndarray | float, omega: np.ndarray | float) -> np.ndarray:
        """Equivalent linear damping at amplitude A and roll frequency ``omega`` [1/s]."""
        return self.curve(A, omega)

    def moment(self, phi: np.ndarray, dphi: np.ndarray, omega: np.ndarray | float,
               inertia_kg_m2: np.ndarray | float | None = None) -> np.ndarray:
        """Damping moment [N m]: ``I 2 ν_e(A_inst, ω) φ'`` (:meth:`acceleration` times the inertia).

        ``inertia_kg_m2`` defaults to the table's own :attr:`inertia_kg_m2` (then the moment is
        Ikeda's ``B44(A_inst, ω) φ'``).
        """
        return damping_moment(self, phi, dphi, omega, self.inertia_kg_m2 if inertia_kg_m2 is None else inertia_kg_m2)


def ikeda_damping(b44_of_amplitude: Callable[[np.ndarray], np.ndarray], roll_inertia_kg_m2: float,
                  amplitudes_rad: np.ndarray | None = None, frequency: float = 1.0) -> IkedaDamping:
    """Ikeda damping at the current amplitude from a curve at one roll frequency.

    The curve ``B44(φa)`` [N m s] at the roll frequency is tabulated on an amplitude grid and
    wrapped as an :class:`IkedaDamping` with that single frequency, so that the damping the
    simulated ship feels at every instant is Ikeda's at its current amplitude.

    Parameters
    ----------
    b44_of_amplitude : callable
        ``B44(phi_a)`` [N m s] for an array of roll amplitudes [rad] (e.g. a closure over
        :func:`rollkit.damping.ikeda.ship.ikeda_ship` at the natural frequency and the ship's speed).
    roll_inertia_kg_m2 : float
        Roll inertia including added inertia [kg m²].
    amplitudes_rad : numpy.ndarray, optional
        Amplitude grid [rad] (default 0.5°–60° in 0.5° steps).
    frequency : float, optional
        The roll frequency the curve belongs to [rad/s] (a label only: one column).

    Returns
    -------
    IkedaDamping

    Raises
    ------
    ValueError
        If the inertia is not positive or the damping is not finite and non-negative.
    """
    if not (np.isfinite(roll_inertia_kg_m2) and roll_inertia_kg_m2 > 0):
        raise ValueError(f"ikeda_damping: roll_inertia_kg_m2 must be > 0, got {plain(roll_inertia_kg_m2)}")
    amp = np.radians(np.arange(0.5, 60.01, 0.5)) if amplitudes_rad is None else _arr(amplitudes_rad)
    b44 = _arr(b44_of_amplitude(amp))
    if b44.shape != amp.shape or not np.all(np.isfinite(b44)) or np.any(b44 < 0):
        raise ValueError("ikeda_damping: B44(phi_a) must return finite, non-negative values, one per amplitude")
    return IkedaDamping(amp, np.array([frequency]), b44[:, None], roll_inertia_kg_m2)


@dataclass(frozen=True)
class BlendResult:
    """Outcome of the blending iteration (:func:`blend_damping`).

    Attributes
    ----------
    damping : PolynomialDamping
        The converged linear damping ``ν = ν_Ikeda(A*)`` [1/s].
    amplitude : float
        The converged roll amplitude ``A*`` [rad].
    iterations : int
        Number of simulations run.
    final_change : float
        ``|A_k - A_{k-1}|`` at the last iteration [rad].
    history : list of (float, float)
        ``(amplitude [rad], ν [1/s])`` of every iteration.
    converged : bool
    """

    damping: PolynomialDamping
    amplitude: float
    iterations: int
    final_change: float
    history: list
    converged: bool

    def report(self) -> dict:
        """Convergence report: iterations, final change, amplitude history (JSON-ready)."""
        return {
            "converged": self.converged, "iterations": self.iterations,
            "final_change_rad": self.final_change, "amplitude_rad": self.amplitude,
            "nu": float(np.asarray(self.damping.nu)),
            "history": [{"amplitude_rad": a, "nu": n} for a, n in self.history],
        }


def blend_damping(nu_of_amplitude: Callable[[float], float],
                  steady_amplitude: Callable[[PolynomialDamping], float], amplitude0: float, *,
                  tol_rad: float = np.radians(0.1), max_iter: int = 30, method: str = "bracket",
                  relaxation: float = 0.5, raise_on_failure: bool = True) -> BlendResult:
    """The paper's "blending": iterate Ikeda's damping with the simulated roll amplitude.

    Find the amplitude ``A*`` at which the simulation with Ikeda's equivalent linear damping
    at ``A*`` settles to ``A*`` (Turk, Prpić-Oršić & Guedes Soares: Ikeda's damping is
    "blended" with the simulated amplitude until the two agree), i.e. the root of
    ``g(A) = S(ν_Ikeda(A)) - A`` where ``S(ν)`` is the simulated steady amplitude.

    Two schemes:

    - ``"fixed_point"`` — the iteration as the paper describes it,
      ``A_{k+1} = (1 - r) A_k + r S(ν_Ikeda(A_k))`` with under-relaxation ``r``. It cycles
      when the response jumps (a steady amplitude that switches between 0 and a large value
      as ν crosses the parametric threshold).
    - ``"bracket"`` (default) — uses the monotonicity of the problem: Ikeda's damping grows
      with the amplitude and the simulated amplitude falls with the damping, so ``S∘ν`` is
      non-increasing and the root is unique. One simulation at ``A_0`` brackets it between
      ``A_0`` and ``S(ν(A_0))``; each further simulation at the midpoint ``m`` halves the
      bracket and, by monotonicity, also bounds the root by ``S(ν(m))`` from the same side.
      It always converges to the crossing; if the simulated amplitude *jumps* there (no
      self-consistent amplitude exists — the damping sits on the threshold), that is
      reported as a failure with the two sides of the jump.

    Parameters
    ----------
    nu_of_amplitude : callable
        ``ν_Ikeda(A)`` [1/s]: equivalent linear Ikeda damping at roll amplitude A [rad],
        non-decreasing in A.
    steady_amplitude : callable
        Simulates with a :class:`PolynomialDamping` and returns the steady roll amplitude
        [rad] (0 when the roll decays).
    amplitude0 : float
        Initial amplitude estimate [rad].
    tol_rad : float, optional
        Convergence tolerance on the amplitude [rad] (default 0.1°).
    max_iter : int, optional
        Maximum number of simulations of the search (the bracketing scheme may run up to two
        more to check that the crossing is self-consistent).
    method : {"bracket", "fixed_point"}
    relaxation : float, optional
        Under-relaxation factor ``r`` in (0, 1] of the fixed-point scheme.
    raise_on_failure : bool, optional
        Raise :class:`BlendingError` when not converged (default); otherwise return the last
        iterate with ``converged = False``.

    Returns
    -------
    BlendResult

    Raises
    ------
    BlendingError
        No convergence in ``max_iter`` simulations, or (bracket) a jump of the simulated
        amplitude at the crossing.
    ValueError
        Bad parameters, or a simulation returning a non-finite amplitude.
    """
    if method not in ("bracket", "fixed_point"):
        raise ValueError(f"blend_damping: method must be 'bracket' or 'fixed_point', got {method!r}")
    if not 0 < relaxation <= 1:
        raise ValueError(f"blend_damping: relaxation must be in (0, 1], got {plain(relaxation)}")
    if not (np.isfinite(amplitude0) and amplitude0 >= 0):
        raise ValueError(f"blend_damping: amplitude0 must be >= 0 [rad], got {plain(amplitude0)}")
    history: list[tuple[float, float]] = []

    def simulate_at(a: float) -> float:
        nu = float(nu_of_amplitude(a))
        if not np.isfinite(nu) or nu < 0:
            raise ValueError(f"blend_damping: Ikeda damping at A = {a:.4f} rad is {nu!r} (expected >= 0)")
        s_a = float(steady_amplitude(LinearDamping(nu)))
        if not np.isfinite(s_a):
            raise ValueError(f"blend_damping: simulation with nu = {nu:.4g} 1/s gave amplitude {s_a!r}")
        history.append((a, nu))
        return s_a

    def fail(message: str, a: float, change: float) -> BlendResult:
        if raise_on_failure:
            raise BlendingError(message)
        return BlendResult(LinearDamping(float(nu_of_amplitude(a))), a, len(history), change, history, False)

    deg = np.degrees
    if method == "fixed_point":
        a = float(amplitude0)
        change = np.inf
        for _ in range(int(max_iter)):
            a_new = (1.0 - relaxation) * a + relaxation * simulate_at(a)
            change, a = abs(a_new - a), a_new
            if change < tol_rad:
                return BlendResult(LinearDamping(float(nu_of_amplitude(a))), a, len(history), change, history, True)
        last = ", ".join(f"{deg(h[0]):.2f}" for h in history[-5:])
        return fail(f"blended damping did not converge in {max_iter} simulations: last amplitudes {last} deg, "
                    f"final change {deg(change):.3f} deg (tolerance {deg(tol_rad):.3f} deg); try "
                    "method='bracket'", a, change)

    a0 = float(amplitude0)
    s0 = simulate_at(a0)
    if abs(s0 - a0) < tol_rad:
        return BlendResult(LinearDamping(float(nu_of_amplitude(a0))), a0, 1, abs(s0 - a0), history, True)
    # bracket [lo, hi] with S(ν(lo)) >= lo and S(ν(hi)) <= hi; s_lo, s_hi the simulated values there
    if s0 > a0:
        lo, s_lo, hi, s_hi = a0, s0, s0, None
    else:
        lo, s_lo, hi, s_hi = s0, None, a0, s0
    while hi - lo >= tol_rad:
        if len(history) >= max_iter:
            mid = 0.5 * (lo + hi)
            return fail(f"blended damping did not converge in {max_iter} simulations: the self-consistent "
                        f"amplitude lies in {deg(lo):.3f}–{deg(hi):.3f} deg (tolerance {deg(tol_rad):.3f} deg)",
                        mid, hi - lo)
        m = 0.5 * (lo + hi)
        s_m = simulate_at(m)
        if s_m >= m:
            lo, s_lo = m, s_m
            if s_m < hi:
                hi, s_hi = s_m, None
        else:
            hi, s_hi = m, s_m
            if s_m > lo:
                lo, s_lo = s_m, None
    a = 0.5 * (lo + hi)
    # a self-consistent amplitude: the simulated amplitudes on both sides of the crossing agree
    for side in ("lo", "hi"):
        if (s_lo if side == "lo" else s_hi) is None and len(history) < max_iter + 2:
            val = simulate_at(lo if side == "lo" else hi)
            if side == "lo":
                s_lo = val
            else:
                s_hi = val
    jump = (s_lo - s_hi) if (s_lo is not None and s_hi is not None) else 0.0
    if jump > max(4.0 * tol_rad, 0.05 * a):
        return fail(f"no self-consistent blended amplitude: between A = {deg(lo):.2f} and {deg(hi):.2f} deg "
                    f"the simulated amplitude jumps from {deg(s_lo):.2f} to {deg(s_hi):.2f} deg: the response switches "
                    "there (the parametric-roll threshold, or between two response branches) and no linear "
                    "damping reproduces its own amplitude",
                    a, hi - lo)
    return BlendResult(LinearDamping(float(nu_of_amplitude(a))), a, len(history), hi - lo, history, True)
