"""Viscous roll damping beyond radiation, as a moment, for the hull rungs.

The radiation model of the simulator already gives the wave (radiation) part of the roll
damping. What is added on top:

``none``
    nothing.
``decay`` / a coefficient file
    the decay fit's ``ν, α, β`` (per unit *total* roll inertia, the symbols of DESIGN.md)
    measure the total roll damping, radiation included. Only the part the rung does not
    already give is added. By default that part is the rung's own free-decay damping
    (:func:`rollkit.dynamics.ladder.decay_roll_damping`, a ``table`` of ``ν_e(A)``:
    :func:`table_roll_damping`); the simpler split here, :func:`coefficient_roll_damping`, is
    ``ν_x = ν - B44(ω_d) / (2 (I_xx + A44(ω_d)))`` with strip theory's roll radiation damping and
    added inertia about G at the decay frequency ω_d, α and β kept, the moment
    ``-(I_xx + A44(ω_d)) (2 ν_x φ' + α φ'|φ'| + β φ'³)`` — exact for the 1-DOF gz rung, short by
    the heave/pitch radiation at 2ω on the 3dof/6dof rungs.
``ikeda``
    Ikeda's component method without its wave component (friction, eddy, lift, bilge keel:
    :func:`rollkit.damping.ikeda.ship.ikeda_ship`), ``B44_visc(A, ω) = B44_total - B44_wave``,
    at the instantaneous amplitude ``sqrt(φ² + (φ'/ω)²)`` and the response frequency ω.
``blended``
    the paper's iteration: Ikeda's viscous damping linearised at the simulated steady amplitude
    (:func:`rollkit.damping.models.blend_damping`), run by the simulator front end.
"""

from __future__ import annotations

import math
import warnings
import dataclasses
from dataclasses import dataclass

import numpy as np

from rollkit import RollkitWarning

__all__ = ["RollDampingBatch", "ViscousRollDamping", "coefficient_roll_damping", "ikeda_roll_damping",
           "roll_inertia", "scale_damping", "table_roll_damping"]


@dataclass(frozen=True)
class ViscousRollDamping:
    """Roll damping moment beyond radiation, ``M = I (2 ν φ' + α φ'|φ'| + β φ'³)`` or Ikeda's.

    Attributes
    ----------
    kind : {"none", "polynomial", "ikeda", "table"}
    inertia_kg_m2 : float
        Total roll inertia the per-unit coefficients refer to [kg m²].
    nu, alpha, beta : float
        Per unit ``inertia_kg_m2``: [1/s], [1/rad], [s/rad²] (``polynomial``).
    ikeda : object, optional
        A :class:`rollkit.damping.models.IkedaDamping` of the viscous components (``ikeda``),
        or a :class:`rollkit.damping.models.TabulatedDamping` ``ν_e(A)`` per unit
        ``inertia_kg_m2`` (``table``).
    frequency : float, optional
        Roll frequency of the response [rad/s] for ``ikeda`` and ``table`` (the instantaneous
        amplitude ``sqrt(φ² + (φ'/ω)²)`` is taken with it).
    label : str
        What the damping is (reported in results).
    """

    kind: str = "none"
    inertia_kg_m2: float = 1.0
    nu: float = 0.0
    alpha: float = 0.0
    beta: float = 0.0
    ikeda: object | None = None
    frequency: float | None = None
    label: str = "none"

    def __post_init__(self) -> None:
        if self.kind not in ("none", "polynomial", "ikeda", "table"):
            raise ValueError(f"ViscousRollDamping.kind: expected none, polynomial, ikeda or table, got {self.kind!r}")
        for name in ("nu", "alpha", "beta"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"roll damping {name} must be a finite number >= 0, got {v:g}")
        if self.kind in ("ikeda", "table") and (self.ikeda is None or not self.frequency):
            raise ValueError(f"ViscousRollDamping(kind={self.kind!r}) needs a damping table and a frequency")
        if self.kind == "polynomial":
            from rollkit.damping.models import PolynomialDamping

            object.__setattr__(self, "_model", PolynomialDamping(self.nu, self.alpha, self.beta))

    def moment(self, phi: np.ndarray, dphi: np.ndarray) -> np.ndarray:
        """Damping moment [N m] with the sign of the roll velocity (subtract it in the roll equation)."""
        if self.kind == "none":
            return np.zeros_like(np.asarray(dphi, float))
        if self.kind == "polynomial":  # the damping models' own moment (rollkit.damping.models)
            return self._model.moment(phi, dphi, self.frequency or 0.0, self.inertia_kg_m2)
        if self.kind == "table":
            return self.ikeda.moment(phi, dphi, self.frequency, self.inertia_kg_m2)
        return self.ikeda.moment(phi, dphi, self.frequency)

    def nu_e(self, amplitude_rad: np.ndarray | float, omega: float) -> np.ndarray:
        """Equivalent linear damping per unit ``inertia_kg_m2`` at an amplitude and frequency [1/s]."""
        A = np.asarray(amplitude_rad, float)
        if self.kind == "none":
            return np.zeros_like(A)
        if self.kind == "polynomial":
            from rollkit.damping.models import nu_equivalent

            return nu_equivalent(A, omega, self.nu, self.alpha, self.beta)
        if self.kind == "table":
            return self.ikeda.curve(A)
        return self.ikeda.nu_e(A, omega) * self.ikeda.inertia_kg_m2 / self.inertia_kg_m2


def roll_inertia(ship, radiation, omega: float) -> tuple[float, float]:
    """Total roll inertia ``I_xx + A44(ω)`` [kg m²] and radiation damping ``B44(ω)`` [N m s] about G."""
    om = min(max(float(omega), float(radiation.omega[0])), float(radiation.omega[-1]))
    a, b = radiation.constant_coefficients(om)
    return float(ship.roll_inertia_kg_m2) + float(a[3, 3]), float(b[3, 3])


def coefficient_roll_damping(nu: float, alpha: float, beta: float, omega_d: float, ship, radiation, *,
                             label: str = "decay", includes_radiation: bool = True) -> ViscousRollDamping:
    """The decay fit's (or a file's) ``ν, α, β`` less the radiation part (module docstring).

    Parameters
    ----------
    nu, alpha, beta : float
        Per unit total roll inertia [1/s], [1/rad], [s/rad²].
    omega_d : float
        Roll frequency of the decays [rad/s].
    ship, radiation :
        The ship and its :class:`rollkit.hydrodynamics.retardation.RadiationModel`.
    label : str
    includes_radiation : bool
        ``nu`` is the total linear damping (True, as a decay fit measures it) or already the
        viscous part only (False).
    """
    inertia, b44 = roll_inertia(ship, radiation, omega_d)
    nu_rad = b44 / (2.0 * inertia) if includes_radiation else 0.0
    nu_x = float(nu) - nu_rad
    if nu_x < 0.0:
        warnings.warn(f"roll damping {label}: nu = {float(nu):.4g} 1/s is below strip theory's radiation "
                      f"part {nu_rad:.4g} 1/s at {omega_d:.4g} rad/s; the linear viscous part is set to 0",
                      RollkitWarning, stacklevel=2)
        nu_x = 0.0
    return ViscousRollDamping("polynomial", inertia, nu_x, float(alpha), float(beta),
                              label=f"{label} (nu {float(nu):.4g} - radiation {nu_rad:.4g} 1/s)")


def ikeda_roll_damping(ship, radiation, omega: float, speed_m_s: float = 0.0,
                       amplitudes_rad: np.ndarray | None = None) -> ViscousRollDamping:
    """Ikeda's viscous roll damping (total less wave) at the response frequency ``omega``."""
    from rollkit.damping.ikeda.ship import ikeda_ship
    from rollkit.damping.models import IkedaDamping

    amp = np.radians(np.arange(1.0, 61.0, 1.0)) if amplitudes_rad is None else np.asarray(amplitudes_rad, float)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RollkitWarning)
        ds = ikeda_ship(ship, phi_a=amp, omega=[float(omega)], speed_m_s=[float(speed_m_s)])
    visc = (ds["B44_total"] - ds["B44_wave"]).isel(speed=0).transpose("phi_a", "omega").values
    inertia, _ = roll_inertia(ship, radiation, omega)
    table = IkedaDamping(amp, np.array([float(omega)]), np.maximum(visc, 0.0), inertia, frequency=float(omega))
    return ViscousRollDamping("ikeda", inertia, ikeda=table, frequency=float(omega),
                              label=f"ikeda (viscous components at {float(omega):.4g} rad/s)")


def ikeda_viscous_components(ship, radiation, omega: float,
                             amplitudes_rad: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """Ikeda's viscous roll damping at a roll frequency split in two: ``(ν_rest(A), ν_bilge_keel(A), inertia)``.

    ``ν = B44 / (2 (I_xx + A44(ω)))`` [1/s] over ``amplitudes_rad``; "rest" is friction, eddy and
    lift, "bilge keel" its three components (normal pressure, hull pressure, wave)
    (:func:`rollkit.damping.ikeda.ship.ikeda_ship`, zero speed); the inertia [kg m²] is returned too.
    """
    from rollkit.damping.ikeda.ship import ikeda_ship

    amp = np.asarray(amplitudes_rad, float)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RollkitWarning)
        ds = ikeda_ship(ship, phi_a=amp, omega=[float(omega)], speed_m_s=[0.0])
    inertia, _ = roll_inertia(ship, radiation, float(omega))

    def part(names):
        return sum(ds[n].isel(speed=0, omega=0).values for n in names) / (2.0 * inertia)

    rest = part(("B44_friction", "B44_eddy", "B44_lift"))
    bk = part(("B44_bilge_keel_normal", "B44_bilge_keel_hull", "B44_bilge_keel_wave"))
    return np.maximum(rest, 0.0), np.maximum(bk, 0.0), inertia


def table_roll_damping(amplitude_rad: np.ndarray, nu_e: np.ndarray, omega: float, inertia_kg_m2: float, *,
                       label: str) -> ViscousRollDamping:
    """Viscous roll damping from a curve ``ν_e(A)`` [1/s] per unit ``inertia_kg_m2`` at frequency ω.

    The moment is ``I 2 ν_e(A_inst) φ'`` with ``A_inst = sqrt(φ² + (φ'/ω)²)``; between and beyond
    the tabulated amplitudes the rules of :class:`rollkit.damping.models.TabulatedDamping`
    (linear, held below the first point, continued with the last non-negative slope above).
    Negative values are an error (a damping that feeds energy in is never meant here).
    """
    from rollkit.damping.models import TabulatedDamping

    nu = np.asarray(nu_e, float)
    if np.any(nu < 0):
        raise ValueError(f"roll damping {label}: nu_e(A) must be >= 0, got min {float(nu.min()):.4g} 1/s")
    if not (math.isfinite(omega) and omega > 0 and math.isfinite(inertia_kg_m2) and inertia_kg_m2 > 0):
        raise ValueError(f"roll damping {label}: omega and inertia must be > 0, got {omega!r}, {inertia_kg_m2!r}")
    return ViscousRollDamping("table", float(inertia_kg_m2), ikeda=TabulatedDamping(np.asarray(amplitude_rad, float), nu),
                              frequency=float(omega), label=label)


class RollDampingBatch:
    """The moments of one :class:`ViscousRollDamping` per run of a batch, in one vectorised call.

    A batch of runs (the eight Table 2 waves, each with its own Ikeda table at its ω_e/2) would
    otherwise call every run's damping separately at every stage. Polynomial rows are
    ``I (2 ν φ' + α φ'|φ'| + β φ'³)``; tabulated rows (``ikeda`` at the row's frequency,
    ``table``) on equally spaced amplitude grids (each row its own) are interpolated together
    from one flat array, with the rules of :class:`rollkit.damping.models.TabulatedDamping`
    (held below the grid, continued with the last non-negative slope above it); any other row
    falls back to its own :meth:`ViscousRollDamping.moment`. The result equals the rows'
    moments (tests).

    Parameters
    ----------
    dampers : sequence of ViscousRollDamping
        One per run.
    """

    def __init__(self, dampers) -> None:
        self.dampers = list(dampers)
        n = len(self.dampers)
        self.n = n
        kinds = np.array([d.kind for d in self.dampers])
        self._poly = np.flatnonzero(kinds == "polynomial")
        self._pi = np.array([self.dampers[i].inertia_kg_m2 for i in self._poly])
        self._pn = np.array([self.dampers[i].nu for i in self._poly])
        self._pa = np.array([self.dampers[i].alpha for i in self._poly])
        self._pb = np.array([self.dampers[i].beta for i in self._poly])
        tab, other, curves, inert = [], [], [], []
        for i in np.flatnonzero((kinds == "ikeda") | (kinds == "table")):
            d = self.dampers[i]
            curve = d.ikeda.tabulated(d.frequency) if d.kind == "ikeda" else d.ikeda
            step = np.diff(curve.amplitude)
            if curve.table.ndim == 1 and np.allclose(step, step[0], rtol=1e-9, atol=0.0):
                tab.append(i)
                curves.append(curve)
                inert.append(d.ikeda.inertia_kg_m2 if d.kind == "ikeda" else d.inertia_kg_m2)
            else:
                other.append(i)
        self._tab = np.array(tab, int)
        self._other = np.array(other, int)
        self._ti = np.asarray(inert, float)
        self._tw = np.array([self.dampers[i].frequency for i in tab], float)
        # per tabulated row: first amplitude, step, points, last amplitude, offset into flat
        sizes = np.array([c.amplitude.size for c in curves], int)
        self._a0 = np.array([c.amplitude[0] for c in curves], float)
        self._da = np.array([c.amplitude[1] - c.amplitude[0] for c in curves], float)
        self._na = sizes
        self._alast = np.array([c.amplitude[-1] for c in curves], float)
        self._off = np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(int) if curves else np.zeros(0, int)
        self._flat = np.concatenate([c.table for c in curves]) if curves else np.zeros(0)
        self._last = np.array([c._tail[0] for c in curves], float)
        self._slope = np.array([c._tail[1] for c in curves], float)

    def moment(self, phi: np.ndarray, dphi: np.ndarray) -> np.ndarray:
        """Damping moments [N m], shape ``(n_runs,)``, with the sign of the roll velocity."""
        out = np.zeros(self.n)
        if _tab_moment is not None and self._tab.size == self.n:
            _tab_moment(np.ascontiguousarray(phi, dtype=float), np.ascontiguousarray(dphi, dtype=float),
                        self._tw, self._ti, self._a0, self._da, self._na, self._alast, self._off, self._flat,
                        self._last, self._slope, out)
            return out
        if self._poly.size:
            v = dphi[self._poly]
            out[self._poly] = self._pi * (2.0 * self._pn * v + self._pa * v * np.abs(v) + self._pb * v * v * v)
        if self._tab.size:
            p, v = phi[self._tab], dphi[self._tab]
            a_inst = np.sqrt(p * p + (v / self._tw) ** 2)
            out[self._tab] = self._ti * 2.0 * self._curve(a_inst) * v
        for i in self._other:
            out[i] = self.dampers[i].moment(phi[i:i + 1], dphi[i:i + 1])[0]
        return out

    def compiled_parameters(self) -> dict | None:
        """Per-run arrays for a compiled loop, or None when a row is not representable.

        ``kind`` (0 none, 1 polynomial, 2 tabulated), ``inertia``, ``nu``, ``alpha``, ``beta``,
        ``omega`` (the tabulated rows' frequency) and per run the equally spaced grid ``a0``,
        ``da``, ``n``, ``a_last``, ``offset`` into ``flat``, ``last``, ``slope`` (the
        continuation above the grid).
        """
        if self._other.size:
            return None
        nb = self.n
        kind = np.zeros(nb, np.int64)
        inertia, nu, alpha, beta = (np.zeros(nb) for _ in range(4))
        omega, last, slope = np.ones(nb), np.zeros(nb), np.zeros(nb)
        a0, da, a_last = np.zeros(nb), np.ones(nb), np.zeros(nb)
        na, off = np.full(nb, 2, np.int64), np.zeros(nb, np.int64)
        kind[self._poly] = 1
        inertia[self._poly], nu[self._poly], alpha[self._poly], beta[self._poly] = self._pi, self._pn, self._pa, self._pb
        t = self._tab
        kind[t] = 2
        inertia[t], omega[t], last[t], slope[t] = self._ti, self._tw, self._last, self._slope
        a0[t], da[t], a_last[t], na[t], off[t] = self._a0, self._da, self._alast, self._na, self._off
        flat = self._flat if self._flat.size else np.zeros(2)
        return {"kind": kind, "inertia": inertia, "nu": nu, "alpha": alpha, "beta": beta, "omega": omega,
                "a0": a0, "da": da, "n": na, "a_last": a_last, "offset": off, "flat": flat, "last": last,
                "slope": slope}

    def _curve(self, a: np.ndarray) -> np.ndarray:
        """``ν_e`` of the tabulated rows at their amplitudes ``a`` [1/s]."""
        x = np.minimum(np.maximum((a - self._a0) / self._da, 0.0), self._na - 1.0)
        i = np.minimum(x.astype(np.intp), self._na - 2)
        u = x - i
        i += self._off
        lo = self._flat[i]
        nu = lo + u * (self._flat[i + 1] - lo)
        return np.where(a > self._alast, self._last + self._slope * (a - self._alast), nu)


def table_nu_py(a, a0, da, n, a_last, offset, flat, last, slope):  # pragma: no cover - compiled
    """``ν_e`` of one tabulated row at amplitude ``a`` (the rules of :meth:`RollDampingBatch._curve`):
    the row ``flat[offset:offset + n]`` on the grid ``a0 + k da``, held below it, continued above
    ``a_last`` with ``last + slope (a - a_last)``. Scalar, for compiled loops (:data:`table_nu`)."""
    if a > a_last:
        return last + slope * (a - a_last)
    x = min(max((a - a0) / da, 0.0), n - 1.0)
    i = min(int(x), n - 2)
    u = x - i
    lo = flat[offset + i]
    return lo + u * (flat[offset + i + 1] - lo)


def _tab_moment_py(phi, dphi, omega, inertia, a0, da, n, a_last, offset, flat, last, slope, out):  # pragma: no cover
    """Compiled :meth:`RollDampingBatch.moment` when every row is tabulated on an equally spaced
    grid: ``I 2 ν_e(A_inst) φ'`` with ``A_inst = sqrt(φ² + (φ'/ω)²)``."""
    for r in range(phi.size):
        v = dphi[r]
        a = math.sqrt(phi[r] * phi[r] + (v / omega[r]) ** 2)
        nu = table_nu(a, a0[r], da[r], n[r], a_last[r], offset[r], flat, last[r], slope[r])
        out[r] = inertia[r] * 2.0 * nu * v


try:
    import os as _os

    if _os.environ.get("ROLLKIT_NO_NUMBA", "").strip().lower() in ("1", "true", "yes", "on"):
        raise ImportError("ROLLKIT_NO_NUMBA set")
    import numba as _numba
except ImportError:   # the NumPy path (RollDampingBatch._curve)
    table_nu = table_nu_py
    _tab_moment = None
else:
    #: :func:`table_nu_py` compiled (numba), callable from other compiled loops
    table_nu = _numba.njit(cache=True, nogil=True)(table_nu_py)
    _tab_moment = _numba.njit(cache=True, nogil=True)(_tab_moment_py)


def scale_damping(damping: ViscousRollDamping, scale: float) -> ViscousRollDamping:
    """A copy of a viscous roll damping with its moment multiplied by ``scale``.

    Polynomial: ``ν, α, β`` times ``scale``; Ikeda: its ``B44`` table times ``scale``; a
    tabulated ``ν_e(A)``: the table times ``scale``; ``none`` stays ``none``.

    Parameters
    ----------
    damping : ViscousRollDamping
    scale : float
        Factor >= 0 [-].

    Returns
    -------
    ViscousRollDamping
        The label says the factor.
    """
    s = float(scale)
    if not (math.isfinite(s) and s >= 0):
        raise ValueError(f"scale_damping: scale must be a finite number >= 0, got {scale!r}")
    if not isinstance(damping, ViscousRollDamping):
        raise TypeError(f"scale_damping: expected a ViscousRollDamping, got {type(damping).__name__}")
    label = f"{damping.label} x {s:g}"
    if damping.kind == "none" or s == 1.0:
        return damping
    if damping.kind == "polynomial":
        return dataclasses.replace(damping, nu=s * damping.nu, alpha=s * damping.alpha, beta=s * damping.beta,
                                   label=label)
    from rollkit.damping.models import IkedaDamping, TabulatedDamping

    table = damping.ikeda
    if isinstance(table, IkedaDamping):
        scaled = IkedaDamping(table.amplitude, table.omega, s * table.b44, table.inertia_kg_m2, table.frequency)
    elif isinstance(table, TabulatedDamping):
        scaled = TabulatedDamping(table.amplitude, s * table.table)
    else:
        raise TypeError(f"scale_damping: cannot scale a {damping.kind!r} damping holding {type(table).__name__}")
    return dataclasses.replace(damping, ikeda=scaled, label=label)
