"""The ``gz`` rung of the model ladder: 1-DOF roll on the GZ curve in waves (:class:`GZSimulator`).

Roll only, with heave and pitch following the wave quasi-statically: the restoring is the
GZ-in-waves table of :mod:`rollkit.hydrostatics` over the crest position and heel, the radiation
A44 and B44 at one frequency, the viscous roll damping :class:`ViscousRollDamping`
(the paper's 1-DOF model, Eq. 1). The 3dof/6dof rungs are :mod:`rollkit.dynamics.hull`, which
re-exports this module's names.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import NamedTuple

import numpy as np
import xarray as xr

from rollkit.core.odeint import rk4_step
from rollkit.damping.roll import RollDampingBatch, ViscousRollDamping
from rollkit.dynamics import gz_loop, steps
from rollkit.dynamics.rung_basics import CAPSIZE_ANGLE_RAD, RegularWave, default_dt_s
from rollkit.hydrodynamics.retardation import RadiationModel
from rollkit.hydrostatics.pressure import station_wave
from rollkit.ship import Ship

__all__ = ["GZRun", "GZSimulator", "roll_rk4_loop"]


class GZRun(NamedTuple):
    """The arrays of a batch of gz-rung runs (:meth:`GZSimulator.run`)."""

    time: np.ndarray
    roll: np.ndarray
    capsized: np.ndarray
    capsize_time: np.ndarray
    encounter_frequency: float
    dt_s: float
    radiation_frequency: float
    natural_frequency: float
    damping_label: str


class GZSimulator:
    """The ``gz`` rung: 1-DOF roll with the quasi-static GZ in waves.

    ``(I_xx + A44) φ'' + B44 φ' + M_v(φ, φ') + m g GZ(φ, x_c(t)) = 0``, where ``GZ(φ, x_c)``
    is :func:`rollkit.hydrostatics.static.gz_in_waves` with free sinkage and trim for the
    crest at ``x_c`` (tabulated over the heel and one wave length of crest positions,
    bilinear and periodic in between) — the mean GM shift and the true shape of GM(t), not
    one harmonic; ``A44``, ``B44`` are strip theory's about G at the roll frequency of the
    response (``ω_e/2`` in waves, the natural frequency in calm water); ``M_v`` the viscous
    roll damping. The crest passes G's mean position with the encounter frequency. For an
    oblique wave the GZ is that of the wave's trace along the ship (length ``λ/|cos β|``).

    Parameters
    ----------
    ship : Ship
    speed_m_s : float
    roll_damping : ViscousRollDamping, optional
    radiation_model : RadiationModel, optional
        For A44 and B44 (built from the ship when absent).
    smith : bool
        Smith's effective wave in the GZ (``gz_in_waves(smith=True)``).
    heel_step_deg, n_crest : optional
        Table resolution (default 1°, 48 crest positions).
    capsize_angle_rad : float, optional
    restoring : RestoringChange, optional
        A change of the restoring in waves (:mod:`rollkit.dynamics.restoring`: ΔKG, heeling arm,
        GZ shape, mean GM shift, modulation) applied to the hull's tables; None: the hull as it is.
    """

    def __init__(self, ship: Ship, *, speed_m_s: float = 0.0, roll_damping: ViscousRollDamping | None = None,
                 radiation_model: RadiationModel | None = None, smith: bool = False, heel_step_deg: float = 1.0,
                 n_crest: int = 48, capsize_angle_rad: float | None = None,
                 restoring: "RestoringChange | None" = None) -> None:
        self.ship, self.speed = ship, float(speed_m_s)
        self.roll_damping = roll_damping or ViscousRollDamping()
        self.rad = radiation_model if radiation_model is not None else RadiationModel.from_ship(ship, self.speed)
        self.smith = bool(smith)
        self.capsize_angle = float(capsize_angle_rad if capsize_angle_rad is not None else CAPSIZE_ANGLE_RAD)
        if not (math.isfinite(heel_step_deg) and 0.0 < heel_step_deg <= 10.0):
            raise ValueError(f"heel_step_deg must lie in (0, 10] deg, got {heel_step_deg!r}")
        # equally spaced from upright past the capsize angle, below 90 deg (the hydrostatics' limit)
        top = min(math.degrees(self.capsize_angle) + 2 * heel_step_deg, 89.9)
        self.heel = np.radians(np.arange(0.0, top, heel_step_deg))
        self.n_crest = int(n_crest)
        self.mass = float(ship.mass_kg)
        self.g = float(ship.g_m_s2)
        self.x_ref = 0.5 * float(ship.lpp_m)
        self._tables: dict[tuple, np.ndarray] = {}
        #: step with the compiled loop when numba is present (False: the NumPy reference loop)
        self.compiled = True
        from rollkit.dynamics.restoring import RestoringChange

        self.restoring = restoring if restoring is not None else RestoringChange()

    def share_tables(self, cache: dict) -> None:
        """Keep the GZ tables (:meth:`table`, keyed by wave) in ``cache``, a dict shared with other simulators.

        The caller shares one dict only between simulators of the same hull, table resolution
        (:attr:`heel`, :attr:`n_crest`) and Smith setting: the sweep's per-ship cache and the
        explorer's per-ship cache do. The tables do not depend on the speed or the damping.
        """
        if not isinstance(cache, dict):
            raise TypeError(f"share_tables: expected a dict, got {type(cache).__name__}")
        self._tables = cache

    def with_form(self, flare: float = 1.0, bilge: float = 0.0) -> "GZSimulator":
        """The same simulator on the ship with its hull's form changed (built once per form, kept on this one).

        :func:`rollkit.ship.ship_with_form` (the flare above the calm waterline
        scaled by ``flare``, the bilge fuller or slacker by ``bilge`` at the same displacement and
        GM); the radiation model, Smith effect, table resolution, capsize angle, damping and
        restoring change are this simulator's, the GZ tables the new hull's own. Identity: self.
        """
        key = (round(float(flare), 9), round(float(bilge), 9))
        if key == (1.0, 0.0):
            return self
        forms = self.__dict__.setdefault("_forms", {})
        if key not in forms:
            import copy

            from rollkit.ship import ship_with_form

            other = copy.copy(self)
            other.ship = ship_with_form(self.ship, flare=key[0], bilge=key[1])
            other.mass = float(other.ship.mass_kg)
            other._tables = {}
            other._forms = {}
            forms[key] = other
        return forms[key]

    def with_restoring(self, restoring: "RestoringChange | None") -> "GZSimulator":
        """The same simulator with another restoring change, sharing the hull's GZ tables (no new hydrostatics)."""
        import copy

        from rollkit.dynamics.restoring import RestoringChange

        other = copy.copy(self)
        other.restoring = restoring if restoring is not None else RestoringChange()
        return other

    def changed_table(self, wave: RegularWave | None) -> np.ndarray:
        """The GZ table the runs roll on: :meth:`table` with :attr:`restoring` applied (odd part) [m]."""
        tab = self.table(wave)
        if self.restoring.is_identity:
            return tab
        return self.restoring.apply(tab, self.table(None)[0], self.heel, float(self.ship.gm_m))

    def table(self, wave: RegularWave | None) -> np.ndarray:
        """GZ [m] over (crest position, heel ≥ 0): (n_crest, n_heel); calm water: (1, n_heel)."""
        from rollkit.hydrostatics.static import gz_in_waves

        key = None if wave is None or wave.height_m == 0 else (wave.height_m, self._trace(wave))
        if key not in self._tables:
            if key is None:
                ds = gz_in_waves(self.ship, heel_rad=self.heel, crest_x_m=[0.0])
                tab = np.atleast_2d(ds["gz"].values.reshape(1, -1))
            else:
                lam = key[1]
                crests = self.x_ref + np.arange(self.n_crest) * lam / self.n_crest
                ds = gz_in_waves(self.ship, heel_rad=self.heel, wave_height_m=wave.height_m, wave_length_m=lam,
                                 crest_x_m=crests, smith=self.smith)
                tab = ds["gz"].transpose("crest_x", "heel").values
            self._tables[key] = np.asarray(tab, float)
        return self._tables[key]

    def static_heel(self) -> float:
        """The calm-water equilibrium heel of the changed restoring [rad]: the root of ``GZ(φ) = y_G cos φ``.

        Zero without a heeling arm. The viscous roll damping takes its amplitude about this heel
        (a roll about a heeled equilibrium is damped as that roll, not as the absolute angle).
        Without a root below the capsize angle (a heeling arm beyond the largest GZ) the heel of
        the smallest ``|GZ − y_G cos φ|`` is returned.
        """
        arm = float(self.restoring.heel_arm_m)
        if arm == 0.0:
            return 0.0
        row = self.changed_table(None)[0]
        phi = self.heel[self.heel <= self.capsize_angle]
        f = row[: phi.size] - abs(arm) * np.cos(phi)
        i = np.flatnonzero((f[:-1] <= 0.0) & (f[1:] > 0.0))
        if i.size == 0:
            return math.copysign(float(phi[int(np.argmin(np.abs(f)))]), arm)
        k = int(i[0])
        u = -f[k] / (f[k + 1] - f[k])
        return math.copysign(float(phi[k] + u * (phi[k + 1] - phi[k])), arm)

    @staticmethod
    def _trace(wave: RegularWave) -> float:
        c = abs(math.cos(wave.heading_rad))
        if c < 0.05:
            raise ValueError("the gz rung needs a wave with a component along the ship (|cos β| >= 0.05); "
                             "use the 3dof or 6dof rung in beam seas")
        return wave.length_m / c

    def roll_frequency(self, wave: RegularWave | None) -> float:
        """Frequency of the roll response the radiation coefficients are taken at [rad/s]."""
        if wave is not None and wave.height_m > 0:
            we = abs(wave.encounter_frequency(self.speed))
            if we > 0:
                return 0.5 * we
        c44 = self.mass * self.g * float(self.ship.gm_m)
        omega = math.sqrt(c44 / float(self.ship.roll_inertia_kg_m2))
        for _ in range(8):
            a, _b = self.rad.constant_coefficients(min(max(omega, float(self.rad.omega[0])), float(self.rad.omega[-1])))
            omega = math.sqrt(c44 / (float(self.ship.roll_inertia_kg_m2) + a[3, 3]))
        return omega

    def gz(self, phi: np.ndarray, x_c: np.ndarray, tab: np.ndarray, lam: float) -> np.ndarray:
        """Bilinear, periodic-in-crest interpolation of the table; odd in φ [m]."""
        s = np.sign(phi)
        a = np.abs(phi) / (self.heel[1] - self.heel[0])
        i = np.clip(a.astype(int), 0, self.heel.size - 2)
        u = a - i
        if tab.shape[0] == 1:
            row = tab[0]
            return s * ((1 - u) * row[i] + u * row[i + 1])
        c = ((x_c - self.x_ref) % lam) / lam * tab.shape[0]
        j = np.floor(c).astype(int) % tab.shape[0]
        v = c - np.floor(c)
        j1 = (j + 1) % tab.shape[0]
        g0 = (1 - u) * tab[j, i] + u * tab[j, i + 1]
        g1 = (1 - u) * tab[j1, i] + u * tab[j1, i + 1]
        return s * ((1 - v) * g0 + v * g1)

    def simulate(self, wave: RegularWave | None = None, *, duration_s: float = 1500.0, dt_s: float | None = None,
                 roll0_rad: np.ndarray | float = math.radians(2.0), roll_damping: Sequence[ViscousRollDamping] | None = None,
                 sample_dt_s: float | None = None, analyse: bool = True, arrays: bool = False,
                 **_ignored) -> xr.Dataset:
        """Integrate a batch of runs (one wave; arrays of initial roll make a batch); see :class:`HullSimulator`.

        ``arrays=True`` returns ``(time [s], roll [rad] of shape (batch, time), capsized)`` instead of
        the Dataset (for loops that only read the roll: the candidate searches of
        :mod:`rollkit.analysis.hull_diagnosis`); :meth:`run` returns the integration's arrays
        with the capsize times.
        """
        out = self.run(wave, duration_s=duration_s, dt_s=dt_s, roll0_rad=roll0_rad, roll_damping=roll_damping,
                       sample_dt_s=sample_dt_s)
        time, roll, capsized, capsize_t = out.time, out.roll, out.capsized, out.capsize_time
        if arrays:
            return time, np.ascontiguousarray(roll.T), capsized
        nb, n_out = roll.shape[1], roll.shape[0]
        traj = np.zeros((n_out, nb, 6))
        traj[:, :, 3] = roll
        waving = wave is not None and wave.height_m > 0
        we = out.encounter_frequency
        wave_at_g = np.zeros((nb, n_out))
        if waving:
            x_g = float(self.ship.lcg) - self.x_ref
            wave_at_g[:] = station_wave(x_g, 0.0, time, wave.amplitude_m, wave.k, wave.heading_rad, we,
                                        wave.phase_rad)[0]
        from rollkit.dynamics.result import ladder_dataset

        return ladder_dataset(time, traj, wave_at_g, rung="gz", capsized=capsized, capsize_time=capsize_t,
                              omega_e=np.full(nb, abs(we)), analyse=analyse,
                              attrs={"ship": self.ship.name, "speed_m_s": self.speed, "radiation": "constant",
                                     "radiation_frequency_rad_s": out.radiation_frequency, "smith": int(self.smith),
                                     "dt_s": out.dt_s, "natural_roll_period_s": 2 * math.pi / out.natural_frequency,
                                     "damping": out.damping_label,
                                     "integrator": "classical RK4, fixed step"},
                              per_run={"wave_height": np.full(nb, wave.height_m if waving else 0.0),
                                       "wave_length": np.full(nb, wave.length_m if waving else np.nan),
                                       "heading": np.full(nb, wave.heading_rad if waving else np.nan)})

    def run(self, wave: RegularWave | None = None, *, duration_s: float = 1500.0, dt_s: float | None = None,
            roll0_rad: np.ndarray | float = math.radians(2.0), roll_damping: Sequence[ViscousRollDamping] | None = None,
            sample_dt_s: float | None = None) -> "GZRun":
        """Integrate a batch of runs as :meth:`simulate` does and return the arrays, no Dataset.

        For callers that summarise many runs themselves (the sweeps of :mod:`rollkit.lab.sweep`):
        the Dataset's assembly and analysis cost more than a short run's integration.

        Parameters
        ----------
        wave, duration_s, dt_s, roll0_rad, roll_damping, sample_dt_s :
            As :meth:`simulate`.

        Returns
        -------
        GZRun
            ``time`` (n_out,) [s], ``roll`` (n_out, batch) [rad], ``capsized`` and ``capsize_time``
            (batch,) (NaN when not capsized), the signed ``encounter_frequency`` [rad/s] (0 in calm
            water), ``dt_s`` [s], ``radiation_frequency`` and ``natural_frequency`` [rad/s], and
            ``damping_label`` (the dampings' labels joined by ``;``).

        Raises
        ------
        ValueError
            A beam-sea wave, a bad step (:mod:`rollkit.dynamics.steps`), a numerical blow-up.
        """
        r0 = np.atleast_1d(np.asarray(roll0_rad, float))
        nb = max(r0.size, len(roll_damping) if roll_damping is not None else 1)
        r0 = np.broadcast_to(r0, (nb,)).copy()
        dampers = list(roll_damping) if roll_damping is not None else [self.roll_damping] * nb
        tab = self.changed_table(wave)
        arm = float(self.restoring.heel_arm_m)
        waving = wave is not None and wave.height_m > 0
        lam = self._trace(wave) if waving else 1.0
        we = wave.encounter_frequency(self.speed) if waving else 0.0
        omega_r = self.roll_frequency(wave)
        a, b = self.rad.constant_coefficients(min(max(omega_r, float(self.rad.omega[0])), float(self.rad.omega[-1])))
        inertia = float(self.ship.roll_inertia_kg_m2) + a[3, 3]
        b44 = b[3, 3]
        wn = math.sqrt(self.mass * self.g * float(self.ship.gm_m) / inertia)
        dt = float(dt_s) if dt_s is not None else default_dt_s(2 * math.pi / wn, 2 * math.pi / abs(we) if we else None)
        if not (math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt must be a finite step > 0 s, got {dt:g}")
        # RK4's stability limit for the roll mode and the damping given (rollkit.dynamics.steps)
        limit = steps.gz_step_limit(wn, b44 / (2.0 * inertia), dampers, inertia, self.capsize_angle, abs(we) or None)
        if dt_s is None:   # the default step subdivided to the stability limit (refused beyond 100 parts)
            dt = steps.subdivided_default(limit, dt, rung="gz")
        steps.check_step(limit, dt, given=dt_s is not None, rung="gz")
        n_steps = int(math.ceil(duration_s / dt - 1e-9))
        stride = max(1, int(round((sample_dt_s or max(dt, min(0.25, duration_s / 2000))) / dt)))
        sign = math.copysign(1.0, math.cos(wave.heading_rad)) if waving else 1.0
        k_tr = 2 * math.pi / lam
        phase = wave.phase_rad if waving else 0.0
        mg = self.mass * self.g

        damper = RollDampingBatch(dampers)
        centre = self.static_heel()   # the damping's amplitude is taken about the static heel

        def crest(t):  # crest position from the AP [m]: k_tr X sign - ω_e t + ε = 0
            return self.x_ref + sign * (we * t - phase) / k_tr

        def acc(t, phi, dphi):
            m = mg * self.gz(phi, np.full_like(phi, crest(t)), tab, lam) if waving else mg * self.gz(phi, phi, tab, lam)
            if arm:
                m = m - mg * arm * np.cos(phi)
            return -(b44 * dphi + damper.moment(phi - centre, dphi) + m) / inertia

        phi, dphi = r0.copy(), np.zeros(nb)
        n_out = n_steps // stride + 1
        # the roll only (the other motions of the rung's Dataset are zero): 1/6 of a trajectory's memory
        roll = np.zeros((n_out, nb))
        roll[0] = phi
        capsized = np.zeros(nb, bool)
        capsize_t = np.full(nb, np.nan)
        compiled = damper.compiled_parameters() if gz_loop.available() and self.compiled else None
        if compiled is not None:   # the same loop in machine code (rollkit.dynamics.gz_loop)
            roll, capsized, capsize_t = gz_loop.gz_loop(
                r0, n_steps, stride, dt, tab, float(self.heel[1] - self.heel[0]),
                (self.x_ref, lam, sign, k_tr, we, phase) if waving else None, mg, b44, inertia,
                self.capsize_angle, compiled, n_out, heel_arm_m=arm, damping_centre_rad=centre)
            n_steps = 0
            _check_gz_samples(roll, capsized, capsize_t, dt, stride, self.capsize_angle)
        roll_rk4_loop(lambda step, s, x, v: acc(step * dt + (0.0, 0.5 * dt, dt)[s], x, v), phi, dphi, n_steps, dt,
                      stride, self.capsize_angle, roll, capsized, capsize_t)
        time = np.arange(n_out) * dt * stride
        return GZRun(time, roll, capsized, capsize_t, float(we), float(dt), float(omega_r), float(wn),
                     ";".join(sorted({d.label for d in dampers})))


def roll_rk4_loop(acc: Callable, phi: np.ndarray, dphi: np.ndarray, n_steps: int, dt: float, stride: int,
                  capsize_rad: float, roll: np.ndarray, capsized: np.ndarray, capsize_t: np.ndarray) -> None:
    """The 1-DOF roll rungs' NumPy step loop (gz, Grim's wave): RK4 over a batch, capsize frozen, in place.

    ``acc(step, stage, φ, φ')`` is the roll acceleration at the stage (0: ``t``, 1: ``t + dt/2``,
    2: ``t + dt``) of a step; ``roll`` (n_out, batch) takes every ``stride``-th state, ``capsized`` and
    ``capsize_t`` (batch,) the capsizes (a run crossing ``capsize_rad`` is held from the next step
    on). A numerical blow-up raises (:class:`rollkit.dynamics.steps.BlowUpMonitor`), never a capsize.
    """
    monitor = steps.BlowUpMonitor(phi.size, 1, dt, ["roll"], capsize_rad)
    for step in range(n_steps):
        t = step * dt
        phi_n, dphi_n = rk4_step(lambda x, v, s: acc(step, s, x, v), phi, dphi, dt)
        monitor.step(t + dt, phi[:, None], phi_n[:, None], ~capsized)
        newly = (np.abs(phi_n) >= capsize_rad) & ~capsized
        if newly.any():
            monitor.capsize(t + dt, newly, phi, phi_n)
        capsized |= newly
        capsize_t[newly] = t + dt
        phi = np.where(capsized & ~newly, phi, phi_n)
        dphi = np.where(capsized, 0.0, dphi_n)
        if (step + 1) % stride == 0:
            roll[(step + 1) // stride] = phi


def _check_gz_samples(roll: np.ndarray, capsized: np.ndarray, capsize_t: np.ndarray, dt: float, stride: int,
                      capsize_rad: float) -> None:
    """The compiled gz loop's blow-up checks on its output (:class:`rollkit.dynamics.steps.BlowUpMonitor`).

    ``roll`` is (n_out, batch): a non-finite sample, or (with every step sampled) a capsize
    reached in one jump larger than the capsize angle, raises
    :class:`~rollkit.dynamics.steps.NumericalBlowUp`.
    """
    monitor = steps.BlowUpMonitor(roll.shape[1], 1, dt * stride, ["roll"], capsize_rad)
    finite = np.isfinite(roll).all(axis=0)
    if not finite.all():
        run = int(np.flatnonzero(~finite)[0])
        k = int(np.flatnonzero(~np.isfinite(roll[:, run]))[0])
        monitor._fail(k * dt * stride, run, "the state became non-finite (NaN or inf)")
    if stride == 1:
        for run in np.flatnonzero(capsized):
            k = int(round(float(capsize_t[run]) / dt))
            if 1 <= k < roll.shape[0]:
                one = np.array([True])
                monitor.capsize(float(capsize_t[run]), one, roll[k - 1:k, run], roll[k:k + 1, run])
