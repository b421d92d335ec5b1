"""Grim's effective wave on the hull rungs: the force model that separates the wave from the dynamics.

The gz rung in an irregular sea (:mod:`rollkit.dynamics.grim`) makes two approximations at once:
the sea along the hull is replaced by Grim's effective wave (the wave of length Lpp whose amplitude
and crest best fit the instantaneous profile, :meth:`rollkit.core.seas.IrregularSea.grim_effective_wave`),
and heave and pitch follow the wave quasi-statically with roll the only dynamic motion. Where the
gz rung and the 6dof rung part in the same realisation, running the 6dof rung *on Grim's wave*
tells which approximation it is:

- gz (Grim)  vs  6dof on Grim's wave: the dynamics (free heave/pitch/sway/yaw, radiation memory);
- 6dof on Grim's wave  vs  6dof on the sea: the wave (what Grim's single wave leaves out).

:class:`GrimFroudeKrylov` is the pressure model of that middle rung (in calm water the hydrostatics alone): the hydrostatic and nonlinear
Froude–Krylov forces over the instantaneous wetted hull (the regular-wave kernel of
:meth:`rollkit.dynamics.hull.HullSimulator._hydro`) in the regular wave ``k = 2π/Lpp``, frozen in the
ship's frame (``ω_e = 0``), whose amplitude and phase follow Grim's fit at every stage. The other
models of the list (diffraction, radiation, viscous damping) are those of the sea itself:
:func:`grim_forces`. For a one-component sea of length Lpp Grim's wave is the sea, and the two
6dof runs agree to round-off (tests/test_grim_forces.py).
"""

from __future__ import annotations

import math

import numpy as np

import rollkit.dynamics.forces as fm

__all__ = ["GrimFroudeKrylov", "grim_forces"]


class GrimFroudeKrylov(fm.HydrostaticFroudeKrylov):
    """Hydrostatics and nonlinear Froude–Krylov in Grim's effective wave of each run's sea (module docstring).

    Parameters
    ----------
    length_m : float, optional
        Length of the effective wave [m] (default the ship's Lpp).
    """

    name = "hydrostatics+froude_krylov (Grim's effective wave)"

    def __init__(self, length_m: float | None = None) -> None:
        super().__init__()
        if length_m is not None and not (math.isfinite(length_m) and length_m > 0):
            raise ValueError(f"GrimFroudeKrylov: length_m must be > 0 [m], got {length_m!r}")
        self.length_m = None if length_m is None else float(length_m)

    def setup(self, run: fm.RunSetup) -> None:
        from rollkit.core.seas import IrregularSea

        sim = run.sim
        self._sim = sim
        if all(w is None for w in run.waves):   # calm water (a free decay): the hydrostatics alone
            self._seas, self._rows = [], None
            return
        if not all(isinstance(w, IrregularSea) for w in run.waves):
            raise ValueError("GrimFroudeKrylov: every run needs an irregular sea (Grim's wave is a fit to a sea) "
                             "or calm water")
        self._seas = list(run.waves)
        length = self.length_m if self.length_m is not None else float(sim.ship.lpp_m)
        k = 2.0 * math.pi / length
        nb = run.nb
        self._length = length
        self._rows = {"amplitude": np.zeros(nb), "k": np.full(nb, k), "kc": np.full(nb, k), "ks": np.zeros(nb),
                      "omega_e": np.zeros(nb), "phase": np.zeros(nb)}
        # Grim's fit is about midship, the kernel's X is from x = Lpp/2 of the ship at rest: the same origin
        self._x_centre = 0.0

    def force(self, t, q, v, stage):
        rows = self._rows
        if rows is None:
            return self._sim._hydro(q, t, None)
        for i, sea in enumerate(self._seas):
            c, s = sea.grim_components(np.array([t]), self._length, self._sim.speed, self._x_centre)
            # c cos KX + s sin KX = A cos(KX - θ): amplitude A, phase -θ of the frozen wave
            rows["amplitude"][i] = math.hypot(float(c[0]), float(s[0]))
            rows["phase"][i] = -math.atan2(float(s[0]), float(c[0]))
        return self._sim._hydro(q, t, rows)

    def parameters(self) -> dict:
        """The keyword arguments (:func:`rollkit.dynamics.force_specs.force_spec` records them)."""
        return {} if self.length_m is None else {"length_m": self.length_m}

    def __repr__(self) -> str:
        return f"GrimFroudeKrylov(length_m={self.length_m!r})"


def grim_forces(radiation: str = "memory", *, rung: str = "6dof", speed_m_s: float = 0.0) -> list[fm.ForceModel]:
    """The default force list (:func:`rollkit.dynamics.forces.default_forces`) with the pressure in Grim's wave."""
    models = fm.default_forces(radiation, rung=rung, speed_m_s=speed_m_s)
    return [GrimFroudeKrylov() if isinstance(m, fm.HydrostaticFroudeKrylov) else m for m in models]
