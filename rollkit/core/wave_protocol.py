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
group, a measured record's components) subclasses :class:`rollkit.core.seas.ComponentWave` and
defines :meth:`~Wave.components` only: the fields follow from them, and
:meth:`rollkit.dynamics.hull.HullSimulator.simulate` runs it as the irregular sea of its
components (:func:`rollkit.core.seas.as_sea`). This module imports nothing of rollkit, so that
every wave can name the protocol.
"""

from __future__ import annotations

from typing import NamedTuple, Protocol, runtime_checkable

import numpy as np

__all__ = ["Wave", "WaveComponents"]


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
