"""The ``gz`` rung in an irregular sea through Grim's effective wave.

At each instant the sea along the ship is replaced by Grim's effective wave (Grim 1961;
:mod:`rollkit.core.seas`): the regular wave of the ship's length ``L = Lpp`` fitted by least
squares to the instantaneous profile at the centreline, with amplitude ``ζ_eff(t)`` and crest
position ``x_c(t)``. The roll equation is the gz rung's (:class:`rollkit.dynamics.gz_rung.GZSimulator`)::

    (I_xx + A44) φ'' + B44 φ' + M_v(φ, φ') + m g (GZ(φ; ζ_eff(t), x_c(t)) - y_G cos φ) = 0,

with ``GZ(φ; ζ, x_c)`` the quasi-static GZ in the regular wave of length ``L`` and amplitude ``ζ``
with its crest at ``x_c`` (:func:`rollkit.hydrostatics.static.gz_in_waves`, free sinkage and
trim), tabulated over ``ζ`` (steps of ``amplitude_step_m`` from 0 up to the record's largest
effective amplitude, at most the breaking limit ``L/14``), one wave length of crest positions
and the heel, and interpolated linearly in each (periodic in the crest). ``A44`` and ``B44`` are
strip theory's at the natural roll frequency (an irregular sea has no single encounter
frequency); ``M_v`` is the viscous roll damping (:class:`rollkit.damping.roll.RollDampingBatch`).
The restoring change of the gz simulator (:mod:`rollkit.dynamics.restoring`) applies to every
amplitude's table.

What it leaves out (as Grim's concept does): the wave's variation across the beam, the
non-uniform amplitude along the hull (a group shorter than the ship), heave and pitch dynamics
(the GZ is quasi-static); compare with the 6dof rung for those.

Integration: classical RK4 at a fixed step (the effective wave evaluated at the stage times
``t``, ``t + dt/2``, ``t + dt``), capsize frozen as on the gz rung, compiled with numba
(:func:`grim_loop`) with the NumPy loop as the reference (``compiled = False`` or
``ROLLKIT_NO_NUMBA=1``).
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from rollkit.core.seas import IrregularSea
from rollkit.damping.roll import RollDampingBatch, ViscousRollDamping
from rollkit.dynamics import gz_loop, steps

__all__ = ["GrimRun", "GrimSimulator", "available"]

#: default amplitude step of the GZ tables [m]
AMPLITUDE_STEP_M = 0.5


@dataclass(frozen=True)
class GrimRun:
    """Arrays of a batch of Grim-wave runs (:meth:`GrimSimulator.run`), one sea per run.

    Attributes
    ----------
    time : numpy.ndarray
        (n_out,) output times [s].
    roll : numpy.ndarray
        (n_out, batch) roll [rad], frozen after a capsize.
    effective_amplitude, crest : numpy.ndarray
        (n_out, batch) Grim's amplitude [m] (clipped at the table's top) and crest position
        from midship [m] at the output times.
    capsized, capsize_time : numpy.ndarray
        (batch,) flags and times [s] (NaN when not capsized).
    dt_s, natural_frequency, amplitude_top_m, clipped_fraction :
        Step [s], natural roll frequency of the added inertia [rad/s], largest tabulated
        amplitude [m] and the fraction of stage samples whose amplitude was above it (clipped).
    damping_label : str
    """

    time: np.ndarray
    roll: np.ndarray
    effective_amplitude: np.ndarray
    crest: np.ndarray
    capsized: np.ndarray
    capsize_time: np.ndarray
    dt_s: float
    natural_frequency: float
    amplitude_top_m: float
    clipped_fraction: float
    damping_label: str


def _gz3(phi, fa, fc, tab, dheel):  # pragma: no cover - compiled
    """Trilinear look-up: amplitude index ``fa`` (fractional), crest index ``fc`` (periodic), heel |φ|; odd in φ."""
    na, nc, nh = tab.shape
    s = 1.0 if phi > 0.0 else (-1.0 if phi < 0.0 else 0.0)
    a = abs(phi) / dheel
    i = min(max(int(a), 0), nh - 2)
    u = a - i
    ia = min(max(int(fa), 0), na - 2)
    w = fa - ia
    j = int(math.floor(fc)) % nc
    v = fc - math.floor(fc)
    j1 = (j + 1) % nc
    g = 0.0
    for da, wa in ((0, 1.0 - w), (1, w)):
        t = tab[ia + da]
        g0 = (1.0 - u) * t[j, i] + u * t[j, i + 1]
        g1 = (1.0 - u) * t[j1, i] + u * t[j1, i + 1]
        g += wa * ((1.0 - v) * g0 + v * g1)
    return s * g


def _grim_loop_py(phi0, n_steps, stride, dt, tab, dheel, fa, fc, mg, arm, centre, b44, inertia_total, capsize,
                  kind, inertia, nu, alpha, beta, omega, a0, da, n, a_last, offset, flat, last, slope,
                  traj, capsized, capsize_t):  # pragma: no cover - compiled
    h2, h6 = 0.5 * dt, dt / 6.0
    for b in range(phi0.size):
        x = phi0[b]
        v = 0.0
        for step in range(n_steps):
            t = step * dt
            xs = x
            vs = v
            ax = 0.0
            av = 0.0
            for stage in range(4):
                k = 2 * step + (0 if stage == 0 else (1 if stage < 3 else 2))
                m = mg * (_gz3(xs, fa[b, k], fc[b, k], tab, dheel) - arm * math.cos(xs))
                acc = -(b44 * vs + gz_loop._damping(b, xs - centre, vs, kind, inertia, nu, alpha, beta, omega, a0, da,
                                                    n, a_last, offset, flat, last, slope) + m) / inertia_total
                w = 1.0 if (stage == 0 or stage == 3) else 2.0
                ax += w * vs
                av += w * acc
                if stage < 3:
                    hh = h2 if stage < 2 else dt
                    xs = x + hh * vs
                    vs = v + hh * acc
            x = x + h6 * ax
            v = v + h6 * av
            if (step + 1) % stride == 0:
                traj[(step + 1) // stride, b] = x
            if abs(x) >= capsize:
                capsized[b] = True
                capsize_t[b] = t + dt
                for r in range((step + 1) // stride + 1, traj.shape[0]):
                    traj[r, b] = x
                break


def _compile():
    if os.environ.get("ROLLKIT_NO_NUMBA", "").strip().lower() in ("1", "true", "yes", "on") or not gz_loop.available():
        return None
    import numba

    jit = numba.njit(cache=True, nogil=True)
    globals()["_gz3"] = jit(_gz3)
    return jit(_grim_loop_py)


_LOOP = _compile()


def available() -> bool:
    """Whether the compiled loop is in use (numba present and not switched off)."""
    return _LOOP is not None


class GrimSimulator:
    """The gz rung of :class:`~rollkit.dynamics.gz_rung.GZSimulator` driven by Grim's effective wave.

    Parameters
    ----------
    gz : GZSimulator
        Ship, speed, damping, radiation model, Smith effect, heel grid, crest count, capsize
        angle and restoring change all come from it; so do its cached GZ tables.
    amplitude_step_m : float
        Step of the amplitude grid of the GZ tables [m].
    length_m : float, optional
        Length of the effective wave [m]; default the ship's Lpp.
    """

    def __init__(self, gz, *, amplitude_step_m: float = AMPLITUDE_STEP_M, length_m: float | None = None) -> None:
        if not (math.isfinite(amplitude_step_m) and amplitude_step_m > 0):
            raise ValueError(f"amplitude_step_m must be > 0 [m], got {amplitude_step_m!r}")
        self.gz = gz
        self.amplitude_step = float(amplitude_step_m)
        self.length = float(length_m if length_m is not None else gz.ship.lpp_m)
        if not (math.isfinite(self.length) and self.length > 0):
            raise ValueError(f"length_m must be > 0 [m], got {length_m!r}")
        #: step with the compiled loop when numba is present (False: the NumPy reference loop)
        self.compiled = True

    # ------------------------------------------------------------------ tables
    @property
    def amplitude_cap_m(self) -> float:
        """Largest amplitude a table may have [m]: the breaking limit ``H/λ = 1/7`` of the effective wave."""
        return self.length / 14.0 * (1.0 - 1e-9)

    def amplitudes(self, top_m: float) -> np.ndarray:
        """The amplitude grid ``0, Δ, 2Δ, ...`` [m] reaching ``top_m`` (at least two nodes), capped at breaking."""
        top = min(max(float(top_m), self.amplitude_step), self.amplitude_cap_m)
        n = int(math.ceil(top / self.amplitude_step - 1e-9)) + 1
        grid = self.amplitude_step * np.arange(n)
        grid[-1] = min(grid[-1], self.amplitude_cap_m)
        return grid

    def table(self, amplitudes_m: np.ndarray) -> np.ndarray:
        """GZ [m] over (amplitude, crest position, heel): the gz simulator's changed tables stacked."""
        from rollkit.dynamics.hull import RegularWave

        g = self.gz
        rows = []
        for a in np.asarray(amplitudes_m, float):
            if a == 0.0:
                calm = g.changed_table(None)
                rows.append(np.broadcast_to(calm, (g.n_crest, calm.shape[1])))
            else:
                rows.append(g.changed_table(RegularWave(2.0 * a, self.length)))
        return np.ascontiguousarray(np.stack(rows))

    # ------------------------------------------------------------------ the effective wave
    def effective_wave(self, sea: IrregularSea, time_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Grim's amplitude [m] and crest position from midship [m] at ``time_s``.

        The fit is centred at midship, ``x = Lpp/2`` (the origin of the earth axes of
        :class:`~rollkit.dynamics.hull.RegularWave`), as the gz rung's crest positions are.
        """
        # one call: the phasor sums block the times themselves (one matrix product per sea)
        return sea.grim_effective_wave(np.asarray(time_s, float), self.length, self.gz.speed, 0.0)

    # ------------------------------------------------------------------ integration
    def run(self, seas: IrregularSea | Sequence[IrregularSea], *, duration_s: float = 10800.0,
            dt_s: float | None = None, roll0_rad: np.ndarray | float = math.radians(2.0),
            roll_damping: Sequence[ViscousRollDamping] | None = None,
            sample_dt_s: float | None = None, radiation_frequency_rad_s: float | None = None) -> GrimRun:
        """Integrate one run per sea (a list of realisations makes a batch).

        Parameters
        ----------
        seas
            The sea of each run.
        duration_s, dt_s, roll0_rad, roll_damping, sample_dt_s
            As :meth:`GZSimulator.run`; the default step is 1/60 of the shorter of the natural
            roll period and the encounter period of the sea's peak
            (:meth:`IrregularSea.reference_encounter_frequency`), at most 0.25 s. ``sample_dt_s`` defaults to 0.5 s (whole steps).
        radiation_frequency_rad_s
            Frequency of ``A44``, ``B44`` [rad/s]; default the natural roll frequency
            (:meth:`GZSimulator.roll_frequency` in calm water).

        Raises
        ------
        ValueError
            A bad duration or step (:mod:`rollkit.dynamics.steps`), seas of different gravity.
        """
        from rollkit.dynamics.rung_basics import default_dt_s

        g = self.gz
        seas = [seas] if isinstance(seas, IrregularSea) else list(seas)
        if not seas:
            raise ValueError("GrimSimulator.run needs at least one sea")
        if not (math.isfinite(duration_s) and duration_s > 0):
            raise ValueError(f"duration_s must be > 0 [s], got {duration_s!r}")
        nb = len(seas)
        r0 = np.broadcast_to(np.atleast_1d(np.asarray(roll0_rad, float)), (nb,)).copy()
        dampers = list(roll_damping) if roll_damping is not None else [g.roll_damping] * nb
        if len(dampers) != nb:
            raise ValueError(f"{len(dampers)} roll dampings for {nb} seas: give one per sea (or none)")
        omega_r = float(radiation_frequency_rad_s) if radiation_frequency_rad_s is not None else g.roll_frequency(None)
        a, b = g.rad.constant_coefficients(min(max(omega_r, float(g.rad.omega[0])), float(g.rad.omega[-1])))
        inertia = float(g.ship.roll_inertia_kg_m2) + a[3, 3]
        b44 = b[3, 3]
        wn = math.sqrt(g.mass * g.g * float(g.ship.gm_m) / inertia)
        # encounter period of each sea's peak (the spectrum's: the same for every realisation)
        we = [s.reference_encounter_frequency(g.speed) for s in seas]
        te = min((2 * math.pi / w for w in we if w > 0), default=None)
        dt = float(dt_s) if dt_s is not None else default_dt_s(2 * math.pi / wn, te)
        if not (math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt must be a finite step > 0 s, got {dt:g}")
        limit = steps.gz_step_limit(wn, b44 / (2.0 * inertia), dampers, inertia, g.capsize_angle, None)
        if dt_s is None:
            dt = steps.subdivided_default(limit, dt, rung="gz")
        steps.check_step(limit, dt, given=dt_s is not None, rung="gz")
        n_steps = int(math.ceil(duration_s / dt - 1e-9))
        stride = max(1, int(round((sample_dt_s or max(dt, 0.5)) / dt)))
        n_out = n_steps // stride + 1

        # the effective wave at the half steps, and the table over its amplitudes
        th = 0.5 * dt * np.arange(2 * n_steps + 1)
        amp = np.empty((nb, th.size))
        crest = np.empty((nb, th.size))
        for i, s in enumerate(seas):
            amp[i], crest[i] = self.effective_wave(s, th)
        grid = self.amplitudes(float(amp.max()) if amp.size else 0.0)
        top = float(grid[-1])
        clipped = float(np.mean(amp > top))
        tab = self.table(grid)
        # fractional indices into the tables: amplitude (the top node may be capped at breaking)
        # and crest position (periodic over the wave length, from midship as the gz rung's)
        fa = np.interp(np.minimum(amp, top), grid, np.arange(grid.size, dtype=float))
        fc = (crest % self.length) / self.length * g.n_crest
        mg = g.mass * g.g
        arm = float(g.restoring.heel_arm_m)
        centre = g.static_heel()
        damper = RollDampingBatch(dampers)
        dheel = float(g.heel[1] - g.heel[0])
        compiled = damper.compiled_parameters() if (_LOOP is not None and self.compiled) else None
        roll = np.zeros((n_out, nb))
        roll[0] = r0
        capsized = np.zeros(nb, np.bool_)
        capsize_t = np.full(nb, np.nan)
        if compiled is not None:
            d = compiled
            _LOOP(r0, n_steps, stride, dt, tab, dheel, np.ascontiguousarray(fa), np.ascontiguousarray(fc), mg, arm,
                  centre, b44, inertia, g.capsize_angle, d["kind"], d["inertia"], d["nu"], d["alpha"], d["beta"],
                  d["omega"], d["a0"], d["da"], d["n"], d["a_last"], d["offset"], d["flat"], d["last"], d["slope"],
                  roll, capsized, capsize_t)
            if not np.isfinite(roll).all():
                monitor = steps.BlowUpMonitor(nb, 1, dt * stride, ["roll"], g.capsize_angle)
                run = int(np.flatnonzero(~np.isfinite(roll).all(axis=0))[0])
                k = int(np.flatnonzero(~np.isfinite(roll[:, run]))[0])
                monitor._fail(k * dt * stride, run, "the state became non-finite (NaN or inf)")
        else:
            self._numpy_loop(r0, n_steps, stride, dt, tab, dheel, fa, fc, mg, arm, centre, b44, inertia, damper,
                             roll, capsized, capsize_t)
        idx = 2 * stride * np.arange(n_out)
        return GrimRun(np.arange(n_out) * dt * stride, roll, np.minimum(amp[:, idx], top).T, crest[:, idx].T,
                       capsized, capsize_t, float(dt), float(wn), top, clipped,
                       ";".join(sorted({dd.label for dd in dampers})))

    def _numpy_loop(self, r0, n_steps, stride, dt, tab, dheel, fa, fc, mg, arm, centre, b44, inertia, damper,
                    roll, capsized, capsize_t) -> None:
        """The reference loop: RK4 over the batch with NumPy (:func:`rollkit.dynamics.gz_rung.roll_rk4_loop`)."""
        g = self.gz
        na, nc, nh = tab.shape
        rows = np.arange(r0.size)

        def gz_at(phi, k):
            s = np.sign(phi)
            a = np.abs(phi) / dheel
            i = np.clip(a.astype(int), 0, nh - 2)
            u = a - i
            f = fa[rows, k]
            ia = np.clip(f.astype(int), 0, na - 2)
            w = f - ia
            c = fc[rows, k]
            j = np.floor(c).astype(int) % nc
            v = c - np.floor(c)
            j1 = (j + 1) % nc
            out = 0.0
            for dA, wa in ((0, 1.0 - w), (1, w)):
                t = tab[ia + dA]
                g0 = (1 - u) * t[rows, j, i] + u * t[rows, j, i + 1]
                g1 = (1 - u) * t[rows, j1, i] + u * t[rows, j1, i + 1]
                out = out + wa * ((1 - v) * g0 + v * g1)
            return s * out

        def acc(step, s, x, v):
            m = mg * (gz_at(x, 2 * step + (0, 1, 2)[s]) - arm * np.cos(x))
            return -(b44 * v + damper.moment(x - centre, v) + m) / inertia

        from rollkit.dynamics.gz_rung import roll_rk4_loop

        roll_rk4_loop(acc, r0.copy(), np.zeros(r0.size), n_steps, dt, stride, g.capsize_angle, roll, capsized,
                      capsize_t)
