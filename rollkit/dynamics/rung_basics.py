"""What every rung of the ladder shares: the regular wave, the default step and the capsize angle.

:class:`RegularWave` is a deep-water Airy wave of one component (a
:class:`rollkit.core.wave_protocol.Wave`); :func:`default_dt_s` the rungs' default step.
:mod:`rollkit.dynamics.hull` (the 3dof/6dof rungs) and :mod:`rollkit.dynamics.gz_rung` (the gz
rung) import them from here and :mod:`rollkit.dynamics.hull` re-exports them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rollkit.core.seas import ComponentWave
from rollkit.core.wave_protocol import WaveComponents

__all__ = ["CAPSIZE_ANGLE_RAD", "MAX_DT_S", "STEPS_PER_PERIOD", "RegularWave", "default_dt_s"]

#: default capsize angle [rad] (the kernel holds sections in vertical planes up to |φ| < 90°)
CAPSIZE_ANGLE_RAD = math.radians(80.0)
#: default steps per encounter period and per natural roll period (the finer wins), and the cap [s]
STEPS_PER_PERIOD = 60
MAX_DT_S = 0.25


@dataclass(frozen=True)
class RegularWave(ComponentWave):
    """A regular deep-water Airy wave (:mod:`rollkit.core.waves` conventions).

    A :class:`rollkit.core.wave_protocol.Wave` of one component: :meth:`components`, and the
    fields (``elevation``, ``slope``, ``pressure_head``) of
    :class:`~rollkit.core.seas.ComponentWave`.

    Attributes
    ----------
    height_m : float
        Wave height H [m] (amplitude H/2).
    length_m : float
        Wave length λ [m].
    heading_rad : float
        Direction the waves travel to, from the ship's +x towards +y: 0 following, π head seas.
    phase_rad : float
        Phase ε: ``ζ = ζa cos(k (X cos β + Y sin β) - ω_e t + ε)``, X from x = Lpp/2 of the ship
        at rest (a crest there at t = 0 for ε = 0).
    g : float
        Gravity [m/s²].
    """

    height_m: float
    length_m: float
    heading_rad: float = 0.0
    phase_rad: float = 0.0
    g: float = 9.81

    def __post_init__(self) -> None:
        if not (math.isfinite(self.height_m) and self.height_m >= 0):
            raise ValueError(f"wave height must be a finite number >= 0 [m], got {self.height_m:g}")
        if not (math.isfinite(self.length_m) and self.length_m > 0):
            raise ValueError(f"wave length must be a finite number > 0 [m], got {self.length_m:g}")
        if self.height_m > self.length_m / 7.0:
            raise ValueError(f"wave height {self.height_m:g} m exceeds the breaking limit H/λ = 1/7 "
                             f"for λ = {self.length_m:g} m")

    @classmethod
    def from_period(cls, height_m: float, period_s: float, **kw) -> "RegularWave":
        """The wave of period T in deep water, λ = g T² / 2π."""
        g = kw.get("g", 9.81)
        if not (math.isfinite(period_s) and period_s > 0):
            raise ValueError(f"wave period must be > 0 [s], got {period_s:g}")
        return cls(height_m, g * period_s**2 / (2.0 * math.pi), **kw)

    @property
    def amplitude_m(self) -> float:
        return 0.5 * self.height_m

    @property
    def k(self) -> float:
        return 2.0 * math.pi / self.length_m

    @property
    def omega(self) -> float:
        return math.sqrt(self.g * self.k)

    def encounter_frequency(self, speed_m_s: float) -> float:
        """``ω_e = ω - k U cos β`` [rad/s] (may be negative: the pattern moves aft)."""
        return self.omega - self.k * speed_m_s * math.cos(self.heading_rad)

    def components(self) -> WaveComponents:
        """The one Airy component (the wave protocol, :mod:`rollkit.core.wave_protocol`)."""
        return WaveComponents(np.array([self.amplitude_m]), np.array([self.omega]), np.array([self.heading_rad]),
                              np.array([self.phase_rad]), self.g)


def default_dt_s(natural_roll_period_s: float, encounter_period_s: float | None = None) -> float:
    """Default step: 1/60 of the shorter of the roll and encounter periods, at most 0.25 s [s]."""
    periods = [natural_roll_period_s] + ([encounter_period_s] if encounter_period_s else [])
    return float(min(MAX_DT_S, min(periods) / STEPS_PER_PERIOD))
