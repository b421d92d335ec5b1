"""The wave protocol: what the simulators take as a wave, and a base for waves of one's own.

Every wave the hull rungs take is a sum of deep-water Airy components,
``ζ(x, y, t) = Σ a_i cos(k_i (x cos β_i + y sin β_i) - ω_e,i t + ε_i)`` with ``k_i = ω_i²/g`` and
``ω_e,i = ω_i - k_i U cos β_i`` in axes moving with the ship at speed ``U`` (``x`` forward from the
ship's reference point, ``y`` to port; the conventions of :mod:`rollkit.core.seas`). A
:class:`Wave` answers, vectorised over any broadcast shape of points and times (a batch),

- :meth:`~Wave.elevation` ``ζ`` [m], :meth:`~Wave.slope` ``∂ζ/∂x`` along a ship yawed by ``ψ``,
  :meth:`~Wave.pressure_head` the total pressure over ``ρ g`` [m] below the surface and zero above
  it (Wheeler: ``-z + Σ a_i e^{k_i (z - ζ)} cos(...)``; ``stretching="none"``: the exponential
  held at 1 above the calm level);
- :meth:`~Wave.encounter_frequency` per component, and :meth:`~Wave.components`, the arrays
  the simulators' kernels run on.

:class:`rollkit.dynamics.hull.RegularWave` (one component) and
:class:`rollkit.core.seas.IrregularSea` are the built-in waves. A wave of one's own (a focused
group, a measured record's components) subclasses :class:`ComponentWave` and defines
:meth:`~Wave.components` only: the fields follow from them, and
:meth:`rollkit.dynamics.hull.HullSimulator.simulate` runs it as the irregular sea of its
components (:func:`as_sea`).
"""

from __future__ import annotations

from typing import NamedTuple, Protocol, runtime_checkable

import numpy as np

__all__ = ["ComponentWave", "Wave", "WaveComponents", "as_sea"]


class WaveComponents(NamedTuple):
    """The Airy components of a wave: ``(N,)`` arrays and gravity."""

    amplitude_m: np.ndarray
    omega_rad_s: np.ndarray
    heading_rad: np.ndarray
    phase_rad: np.ndarray
    g: float = 9.81


@runtime_checkable
class Wave(Protocol):
    """What a wave answers (module docstring). ``isinstance(w, Wave)`` checks the methods exist."""

    def components(self) -> WaveComponents:
        """The Airy components."""

    def encounter_frequency(self, speed_m_s: float):
        """``ω_e`` [rad/s] per component (a float for a regular wave)."""

    def elevation(self, x_m, y_m, t_s, speed_m_s: float = 0.0) -> np.ndarray:
        """``ζ`` [m] at the broadcast points and times."""

    def slope(self, x_m, y_m, t_s, speed_m_s: float = 0.0, yaw_rad: float = 0.0) -> np.ndarray:
        """``∂ζ/∂ξ`` along the ship's axis yawed by ``yaw_rad``."""

    def pressure_head(self, x_m, y_m, z_m, t_s, speed_m_s: float = 0.0, stretching: str = "wheeler") -> np.ndarray:
        """Total pressure over ``ρ g`` [m] at ``z`` (up from the mean level), zero above the surface."""


def as_sea(wave: Wave, *, where: str = "wave"):
    """The :class:`~rollkit.core.seas.IrregularSea` of a wave's components (an IrregularSea itself unchanged).

    Raises
    ------
    TypeError
        ``wave`` has no ``components()``.
    ValueError
        Components that are not 1-D arrays of one length with amplitudes ≥ 0, frequencies > 0
        (the message names ``where``).
    """
    from rollkit.core.seas import IrregularSea

    if isinstance(wave, IrregularSea):
        return wave
    if not callable(getattr(wave, "components", None)):
        raise TypeError(f"{where}: expected a wave (RegularWave, IrregularSea or a rollkit.core.wave_protocol.Wave "
                        f"with components()), got {type(wave).__name__}")
    c = WaveComponents(*wave.components())
    try:
        return IrregularSea(np.asarray(c.amplitude_m, float), np.asarray(c.omega_rad_s, float),
                            np.asarray(c.heading_rad, float), np.asarray(c.phase_rad, float), g=float(c.g),
                            metadata={"source": type(wave).__name__})
    except ValueError as exc:
        raise ValueError(f"{where} ({type(wave).__name__}.components()): {exc}") from None


class ComponentWave:
    """A base for waves of one's own: define :meth:`components`; the fields come from them.

    Every field is that of :func:`as_sea` of the components (:class:`~rollkit.core.seas.IrregularSea`).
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
