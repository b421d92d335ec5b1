"""Hull rungs of the model ladder: ``gz`` (1-DOF roll on the GZ in waves), ``3dof`` and ``6dof``.

The strip-theory hybrid time-domain model of Turk, Prpić-Oršić & Guedes Soares (the paper's
Eq. 3), as named, composable force models (the xdyn way: a run is a ship, a wave and a list
of forces, each testable alone; the classes are in :mod:`rollkit.dynamics.forces`, the list is
:attr:`HullSimulator.forces`, default :func:`~rollkit.dynamics.forces.default_forces`). The wave
is a :class:`RegularWave` or an :class:`~rollkit.core.seas.IrregularSea` (every rung), or any
:class:`rollkit.core.wave_protocol.Wave` (the 3dof/6dof rungs, as the sea of its components):

``HydrostaticFroudeKrylov``
    pressure integrated over the wetted part of every station at the instantaneous pose
    under the incident Airy wave: hydrostatic plus dynamic pressure with its exponential
    decay (the Smith effect) up to the instantaneous free surface
    (:class:`rollkit.hydrostatics.pressure.HullPressure`; Wheeler stretching by default,
    ``stretching="none"`` for the unstretched exponential, ``smith=False`` for hydrostatics
    only). Gravity is added here (weight through G).
``Radiation``
    ``memory``: the Cummins (1962) form ``A∞ ẍ + ∫ K(τ) ẋ(t - τ) dτ`` with the retardation
    functions of the strip theory (:class:`rollkit.hydrodynamics.retardation.RadiationModel`:
    dense grid, ω⁻³ tail, 60 s cut-off) plus the forward-speed terms ``B∞ ẋ + C∞ x`` and the
    displacement memory (STF's speed terms without transom terms, see that module);
    ``constant``: the paper's simpler alternative, ``A(ω) ẍ + B(ω) ẋ`` at one frequency —
    the encounter frequency in waves, the natural roll frequency in calm water.
``Diffraction``
    linear, ``Re(ζa e^{iε} F_D(ω_e, β) e^{-iω_e t})`` from strip theory (STF's 2-D Haskind
    approximation) at the encounter frequency, moments moved to G.
``RollDamping``
    viscous roll damping beyond radiation (:class:`ViscousRollDamping`).

Axes and states
---------------
Earth axes moving with the mean forward speed ``U`` (x along the course, y to port, z up),
origin at ``x = Lpp/2`` of the ship at rest. State ``q = (surge, sway, heave, roll, pitch,
yaw)`` of G: surge, sway [m] from its mean position, heave [m] from the calm floating
equilibrium (found by Newton's method on the kernel's forces at the start), roll φ [rad]
(positive port up), pitch θ [rad] (bow down, from the calm equilibrium trim), yaw ψ [rad]
(bow to port). Rotations enter to first order in pitch and yaw and exactly in roll (the
sections stay in vertical planes, as in :mod:`rollkit.hydrostatics`), so the equations of
motion are ``(M + A) q̈ = F`` with ``M = diag(m, m, m, I_xx, I_yy, I_zz)`` about G and the
moments about axes through G parallel to the earth axes (products of inertia neglected).
Heading β is the direction the waves travel to: 0 following seas, π head seas.

Rungs: ``3dof`` integrates heave, roll and pitch (the others held at zero), ``6dof`` all
six; surge and sway/yaw have no restoring (the nonlinear Froude-Krylov surge force is kept;
there is no resistance or propulsion). ``gz``: :class:`~rollkit.dynamics.gz_rung.GZSimulator`
(its own module, re-exported here with :class:`~rollkit.dynamics.rung_basics.RegularWave` and
:func:`~rollkit.dynamics.rung_basics.default_dt_s`).

Integration: the classical fourth-order Runge-Kutta scheme at a fixed step, vectorised over a
batch of runs, with the memory convolution evaluated once per step from the stored history
(linearly extrapolated from the last two steps to the stages at ``t + dt/2`` and ``t + dt``,
second order; its current-sample weight is 0.3-1 % of ``M + A∞`` per second at the default
step). Capsize (|φ| beyond ``capsize_angle_rad``) freezes that run with a flag, the state that
crossed held from the next output sample on (the largest |roll| of a capsized run is at least
the capsize angle); no NaN is written. A step beyond the explicit RK4's stability limit for the
rung's stiffest mode and damping is refused (:class:`rollkit.dynamics.steps.StepTooLarge`), one
coarser than the step that keeps heave, pitch and roll within 1 % warns, and a numerical
blow-up (a non-finite state, a growing sawtooth of period two steps, a capsize reached in one
jump) raises :class:`rollkit.dynamics.steps.NumericalBlowUp` — never a capsize.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Sequence

import numpy as np
import xarray as xr

from rollkit import RollkitWarning
from rollkit.core.odeint import rk4_step
from rollkit.dynamics import steps
from rollkit.dynamics.gz_rung import GZSimulator  # noqa: F401 (the gz rung, re-exported: rollkit.dynamics.gz_rung)
from rollkit.dynamics.rung_basics import CAPSIZE_ANGLE_RAD, RegularWave, default_dt_s
from rollkit.hydrodynamics.retardation import RadiationMemory, RadiationModel
from rollkit.hydrostatics.pressure import HullPressure, ship_station_wave, station_wave
from rollkit.damping.roll import RollDampingBatch, ViscousRollDamping
from rollkit.ship import Ship

__all__ = ["DOFS6", "RUNGS", "GZSimulator", "HullSimulator", "RegularWave", "ViscousRollDamping", "default_dt_s"]

DOFS6 = ("surge", "sway", "heave", "roll", "pitch", "yaw")
#: integrated degrees of freedom of each hull rung (indices into :data:`DOFS6`)
RUNG_DOFS = {"3dof": (2, 3, 4), "6dof": (0, 1, 2, 3, 4, 5)}
RUNGS = ("gz", "3dof", "6dof")
#: natural period [s] and damping ratio of the soft station-keeping springs on surge, sway and yaw
#: (:meth:`HullSimulator.station_keeping`)
STATION_PERIOD_S = 200.0
STATION_DAMPING_RATIO = 0.05
#: yaw beyond which a run has lost its course [deg] (:meth:`HullSimulator.simulate` warns; first-order yaw kinematics)
COURSE_LOST_DEG = 30.0
#: encounter frequencies of the strip-theory grid an irregular sea's diffraction is interpolated from
SEA_DIFFRACTION_POINTS = 48
#: heading bins of an irregular sea's diffraction [rad] (5 deg; one bin for a long-crested sea)
SEA_DIFFRACTION_HEADING_STEP_RAD = math.radians(5.0)
#: steps per call of the compiled hull loop (:mod:`rollkit.dynamics.hull_loop`; ``progress`` is called between calls)
_BLOCK_STEPS = 200


class HullSimulator:
    """The ``3dof`` and ``6dof`` rungs for one ship, speed and radiation model.

    Parameters
    ----------
    ship : Ship
    rung : {"3dof", "6dof"}
    speed_m_s : float
        Mean forward speed U [m/s].
    radiation : {"memory", "constant"}
        Radiation forces (module docstring).
    roll_damping : ViscousRollDamping, optional
        Viscous roll damping beyond radiation (default none).
    stretching, smith : optional
        Passed to :meth:`HullPressure.forces` (the treatment above the calm waterline).
    radiation_model : RadiationModel, optional
        A prebuilt radiation model of this ship and speed (building one runs the strip
        theory on a dense grid, ~25 s for the C11).
    capsize_angle_rad : float, optional
        Roll angle ending a run [rad] (default 80°).
    heel_arm_m : float, optional
        Transverse offset of G ``y_G`` [m] (positive to starboard: a positive static heel). The
        pressure kernel's moments are about the centreline G; G's offset adds the buoyancy's
        moment ``y_G cos φ F_z`` about the offset G (the gz rung's ``m g y_G cos φ`` with the
        instantaneous vertical force; the lever's vertical part ``y_G sin φ`` times the small
        horizontal forces is neglected). The viscous damping's amplitude is taken about the
        static heel :attr:`heel_eq`.
    forces : sequence of ForceModel, optional
        The force models (:mod:`rollkit.dynamics.forces`), summed in order at every stage;
        default :func:`~rollkit.dynamics.forces.default_forces`: the
        :func:`~rollkit.dynamics.forces.standard_forces` of ``radiation``, and on the 6dof rung
        under way (``speed_m_s > 0``) a :class:`~rollkit.dynamics.forces.CourseKeeping` autopilot
        (the bare hull is directionally unstable at speed; pass ``standard_forces(radiation)``
        for the hull without it). With the standard list, or it plus linear-only models such as
        CourseKeeping, the compiled loop runs; any other list (an added force, a model left out)
        the Python loop. The list's Radiation model (at most one) sets :attr:`radiation`
        (``"none"`` without one).
    """

    def __init__(self, ship: Ship, rung: str = "6dof", *, speed_m_s: float = 0.0, radiation: str = "memory",
                 roll_damping: ViscousRollDamping | None = None, stretching: str = "wheeler", smith: bool = True,
                 radiation_model: RadiationModel | None = None, capsize_angle_rad: float | None = None,
                 heel_arm_m: float = 0.0, forces: "Sequence[ForceModel] | None" = None) -> None:
        if rung not in RUNG_DOFS:
            raise ValueError(f"rung must be one of {', '.join(RUNG_DOFS)} (the gz rung is GZSimulator), got {rung!r}")
        if radiation not in ("memory", "constant"):
            raise ValueError(f"radiation must be 'memory' or 'constant', got {radiation!r}")
        if not (math.isfinite(speed_m_s) and speed_m_s >= 0):
            raise ValueError(f"speed must be a finite number >= 0 [m/s], got {speed_m_s:g}")
        self.ship, self.rung, self.speed = ship, rung, float(speed_m_s)
        from rollkit.dynamics import forces as _forces

        #: the force models summed at every stage (:mod:`rollkit.dynamics.forces`), in this order
        self.forces = (list(forces) if forces is not None
                       else _forces.default_forces(radiation, rung=rung, speed_m_s=self.speed))
        _forces.check_force_list(self.forces)
        kinds = [m.kind for m in self.forces if isinstance(m, _forces.Radiation)]
        radiation = kinds[0] if kinds else "none"
        self.radiation = radiation
        self.stretching, self.smith = stretching, bool(smith)
        self.roll_damping = roll_damping or ViscousRollDamping()
        self.capsize_angle = float(capsize_angle_rad if capsize_angle_rad is not None else CAPSIZE_ANGLE_RAD)
        if not 0 < self.capsize_angle < 0.5 * math.pi:
            raise ValueError(f"capsize angle must lie in (0, 90) deg, got {math.degrees(self.capsize_angle):g}")
        self.pressure = HullPressure(ship)
        if radiation_model is None:
            radiation_model = RadiationModel.from_ship(ship, self.speed)
        elif abs(getattr(radiation_model, "speed_m_s", self.speed) - self.speed) > 1e-9:
            raise ValueError("radiation_model: built for another speed")
        self.rad = radiation_model
        m = float(ship.mass_kg)
        self.mass = m
        self.M_rb = np.diag([m, m, m, float(ship.roll_inertia_kg_m2), float(ship.pitch_inertia_kg_m2),
                             float(ship.yaw_inertia_kg_m2)])
        self.active = np.array(RUNG_DOFS[rung])
        self.x_g = float(ship.lcg) - self.pressure.x_ref  # G from the earth origin at rest [m]
        self.dx_st = self.pressure.x - self.pressure.x_ref  # stations from the origin [m]
        self.arm_st = self.pressure.x - float(ship.lcg)      # stations from G [m]
        if not math.isfinite(heel_arm_m):
            raise ValueError(f"heel_arm_m must be finite [m], got {heel_arm_m!r}")
        self.heel_arm = float(heel_arm_m)
        self.heave_eq, self.pitch_eq = self._equilibrium()
        #: static heel of the calm equilibrium [rad] (zero without a heeling arm)
        self.heel_eq = self._static_heel()
        self._diffraction_cache: dict[tuple, np.ndarray] = {}
        self.ramp_s = 0.0
        #: step with the compiled loop (:mod:`rollkit.dynamics.hull_loop`) when numba is present and the
        #: run is representable (False: the Python reference loop)
        self.compiled = True

    # ------------------------------------------------------------------ pieces
    def _equilibrium(self) -> tuple[float, float]:
        """Heave and pitch of the calm floating equilibrium (upright), by Newton's method."""
        p, mg = self.pressure, self.mass * self.pressure.g
        z, th = 0.0, p.pitch0
        for _ in range(30):
            f0 = p.forces(np.array([z]), np.array([0.0]), np.array([th]), tilt_arm=True)
            r = np.array([f0.fz[0] - mg, f0.my[0]])
            if abs(r[0]) < 1e-9 * mg and abs(r[1]) < 1e-9 * mg * p.lpp:
                break
            dz, dth = 1e-3, 1e-5
            fz_ = p.forces(np.array([z + dz]), np.array([0.0]), np.array([th]), tilt_arm=True)
            ft_ = p.forces(np.array([z]), np.array([0.0]), np.array([th + dth]), tilt_arm=True)
            J = np.array([[(fz_.fz[0] - f0.fz[0]) / dz, (ft_.fz[0] - f0.fz[0]) / dth],
                          [(fz_.my[0] - f0.my[0]) / dz, (ft_.my[0] - f0.my[0]) / dth]])
            step = np.linalg.solve(J, -r)
            z, th = z + float(step[0]), th + float(step[1])
        else:
            raise ValueError(f"{self.ship.name}: no calm floating equilibrium found near the ship file's draught")
        return z, th

    def _static_heel(self) -> float:
        """Roll of the calm equilibrium with the heeling arm [rad] (heave and pitch held at the upright's)."""
        if self.heel_arm == 0.0:
            return 0.0
        def moment(phi: float) -> float:
            q = np.zeros((1, 6))
            q[0, 3] = phi
            return float(self._hydro(q, 0.0, None)[0, 3])
        phi = self.heel_arm / max(float(self.ship.gm_m), 0.05)
        for _ in range(40):
            m0, h = moment(phi), 1e-5
            dm = (moment(phi + h) - m0) / h
            if dm >= 0.0:
                break
            step = -m0 / dm
            phi = float(np.clip(phi + step, -self.capsize_angle, self.capsize_angle))
            if abs(step) < 1e-9:
                break
        return phi

    def natural_frequencies(self) -> dict[str, float]:
        """Undamped heave, roll and pitch natural frequencies of the linearised model [rad/s]."""
        p = self.pressure
        out = {}
        for i, name in ((2, "heave"), (3, "roll"), (4, "pitch")):
            q = np.zeros((2, 6))
            h = (1e-3, 1e-4, 1e-5)[i - 2]
            q[1, i] = h
            f = self._hydro(q, 0.0, None)
            c = -(f[1, i] - f[0, i]) / h
            omega = math.sqrt(max(c, 0.0) / (self.M_rb[i, i] + self.rad.a_inf[i, i]))
            for _ in range(8):  # with A(ω) at the natural frequency
                a, _b = self.rad.constant_coefficients(max(omega, float(self.rad.omega[0])))
                omega = math.sqrt(max(c, 0.0) / (self.M_rb[i, i] + a[i, i]))
            out[name] = omega
        return out

    def _hydro(self, q: np.ndarray, t: float, wave: RegularWave | dict | None) -> np.ndarray:
        """Hydrostatic + Froude-Krylov forces and weight, (batch, 6) [N, N m] about G.

        ``wave`` is one wave for every row, or per-row arrays (:meth:`_wave_rows`, shape
        (batch,); calm rows have amplitude 0), so that a batch of runs in different waves
        costs one kernel call. The incident wave at the stations is
        :func:`rollkit.hydrostatics.pressure.station_wave` at ``X = x_G + (x - x_G)``,
        ``Y = y_G + (x - x_G) ψ`` (:func:`~rollkit.hydrostatics.pressure.ship_station_wave`,
        compiled: this runs four times a step).
        """
        nb = q.shape[0]
        heave = q[:, 2] + self.heave_eq
        pitch = q[:, 4] + self.pitch_eq
        roll = q[:, 3]
        if isinstance(wave, RegularWave):
            wave = self._wave_rows([wave] * nb)
        if wave is None:
            f = self.pressure.forces_array(heave, roll, pitch, tilt_arm=True)
        else:
            zeta, zx = ship_station_wave(q[:, 0], q[:, 1], q[:, 5], self.dx_st, self.arm_st, t,
                                         wave["amplitude"] * self._ramp(t), wave["kc"], wave["ks"],
                                         wave["omega_e"], wave["phase"])
            # the slope is passed on every rung: the pitch moment of the surge Froude-Krylov force
            # acts on the 3dof rung too (only the surge motion is held there)
            f = self.pressure.forces_array(heave, roll, pitch, zeta, zx, wave["k"],
                                           stretching=self.stretching, smith=self.smith, tilt_arm=True)
        return self._pressure_forces(f, roll)

    def _pressure_forces(self, f: np.ndarray, roll: np.ndarray) -> np.ndarray:
        """The pressure kernel's ``(F_x, F_z, M_x, M_y, M_z)`` rows (5, batch) as forces about G, (batch, 6).

        The weight is added to ``F_z``, and G's transverse offset adds the buoyancy's moment
        ``y_G cos φ F_z`` (the regular-wave and the irregular-sea kernels alike).
        """
        out = np.zeros((f.shape[1], 6))
        out[:, 0] = f[0]
        out[:, 2] = f[1] - self.mass * self.pressure.g
        out[:, 3:6] = f[2:5].T
        if self.heel_arm:
            out[:, 3] += self.heel_arm * np.cos(roll) * f[1]
        return out

    def _diffraction(self, wave: RegularWave) -> np.ndarray:
        """Complex diffraction force amplitude per unit wave amplitude about G, (6,) (e^{-iω_e t})."""
        key = (wave.length_m, wave.heading_rad)
        if key not in self._diffraction_cache:
            from rollkit.hydrodynamics.strip.ship import ship_coefficients

            we = abs(wave.encounter_frequency(self.speed))
            if we < 1e-3:
                self._diffraction_cache[key] = np.zeros(6, complex)
                return self._diffraction_cache[key]
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RollkitWarning)
                ds = ship_coefficients(self.ship, [we], self.speed, headings_rad=[wave.heading_rad])
            fd = ds["diffraction_force"].isel(omega=0, wave_direction=0)
            f5 = {d: complex(fd.sel(influenced_dof=d).values) for d in ("Sway", "Heave", "Roll", "Pitch", "Yaw")}
            ok = bool(ds["excitation_defined"].isel(omega=0, wave_direction=0))
            dx, dz = self.x_g, float(self.ship.kg_m - self.ship.draft_m)  # G from the strip reference point
            fy, fz = f5["Sway"], f5["Heave"]
            out = np.zeros(6, complex)
            out[1], out[2] = fy, fz
            out[3] = f5["Roll"] + dz * fy          # M_G = M_O - (r_G - r_O) x F
            out[4] = f5["Pitch"] + dx * fz
            out[5] = f5["Yaw"] - dx * fy
            self._diffraction_cache[key] = out if ok else np.zeros(6, complex)
        return self._diffraction_cache[key]

    def _diffraction_components(self, sea) -> np.ndarray:
        """Diffraction per unit amplitude of each component of an irregular sea, (N, 6) complex about G.

        Strip theory (as :meth:`_diffraction`) on a grid of :data:`SEA_DIFFRACTION_POINTS` encounter
        frequencies spanning the components' ``|ω_e|`` per heading (headings binned to
        :data:`SEA_DIFFRACTION_HEADING_STEP_RAD`), cached on the simulator, and interpolated
        linearly (real and imaginary parts) to each component; components with ``|ω_e| < 1e-3``
        get none (as a regular wave).
        """
        from rollkit.hydrodynamics.strip.ship import ship_coefficients

        we = np.abs(sea.encounter_frequency(self.speed))
        step = SEA_DIFFRACTION_HEADING_STEP_RAD
        heads = np.round(np.asarray(sea.heading_rad, float) / step) * step
        out = np.zeros((sea.n_components, 6), complex)
        for h in np.unique(heads):
            sel = (heads == h) & (we >= 1e-3)
            if not sel.any():
                continue
            lo, hi = float(we[sel].min()), float(we[sel].max())
            grid = np.linspace(lo, hi, SEA_DIFFRACTION_POINTS) if hi > lo * (1 + 1e-9) else np.array([lo])
            key = ("sea", round(float(h), 12), round(lo, 12), round(hi, 12), grid.size)
            if key not in self._diffraction_cache:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", RollkitWarning)
                    ds = ship_coefficients(self.ship, grid, self.speed, headings_rad=[float(h)])
                fd = ds["diffraction_force"].isel(wave_direction=0)
                ok = ds["excitation_defined"].isel(wave_direction=0).values.astype(bool)
                f5 = {d: fd.sel(influenced_dof=d).values.astype(complex) for d in ("Sway", "Heave", "Roll", "Pitch", "Yaw")}
                dx, dz = self.x_g, float(self.ship.kg_m - self.ship.draft_m)
                tab = np.zeros((grid.size, 6), complex)
                tab[:, 1], tab[:, 2] = f5["Sway"], f5["Heave"]
                tab[:, 3] = f5["Roll"] + dz * f5["Sway"]          # M_G = M_O - (r_G - r_O) x F
                tab[:, 4] = f5["Pitch"] + dx * f5["Heave"]
                tab[:, 5] = f5["Yaw"] - dx * f5["Sway"]
                tab[~ok] = 0.0
                self._diffraction_cache[key] = (grid, tab)
            grid, tab = self._diffraction_cache[key]
            for j in range(6):
                if grid.size == 1:
                    out[sel, j] = tab[0, j]
                else:
                    out[sel, j] = np.interp(we[sel], grid, tab[:, j].real) + 1j * np.interp(we[sel], grid, tab[:, j].imag)
        return out

    # ------------------------------------------------------------------ integration
    def simulate(self, wave: RegularWave | None = None, *, duration_s: float = 1500.0, dt_s: float | None = None,
                 roll0_rad: np.ndarray | float = math.radians(2.0), heave0_m: np.ndarray | float = 0.0,
                 pitch0_rad: np.ndarray | float = 0.0, roll_damping: Sequence[ViscousRollDamping] | None = None,
                 waves: Sequence[RegularWave | None] | None = None, sample_dt_s: float | None = None,
                 progress: Callable[[int, int], None] | None = None, analyse: bool = True,
                 ramp_s: float | None = None) -> xr.Dataset:
        """Integrate a batch of runs (initial states, and optionally one wave or damping per run).

        The steps run in blocks in the compiled loop (:func:`rollkit.dynamics.hull_loop.hull_block`)
        when numba is present, :attr:`compiled` is on, the force list is the standard one (plus
        linear-only models such as CourseKeeping) and the dampers are representable
        (:meth:`RollDampingBatch.compiled_parameters`) — in regular waves, calm water and irregular
        seas alike; otherwise, and from a step the compiled loop hands back (one that fails a
        check, so that the error raised is the Python loop's), in the Python loop. The two agree
        to round-off.

        Parameters
        ----------
        wave : RegularWave, IrregularSea or Wave, optional
            The wave of every run (None: calm water), unless ``waves`` gives one per run; another
            :class:`rollkit.core.wave_protocol.Wave` (a class of one's own) runs as the irregular
            sea of its components (:func:`~rollkit.core.seas.as_sea`). An
            :class:`~rollkit.core.seas.IrregularSea` takes the irregular-sea pressure kernel
            (:mod:`rollkit.hydrostatics.pressure_sea`) on its station wave and per-component
            diffraction, in the compiled loop as in the Python one; a batch is all seas (of one
            spectrum) or all regular/calm.
        duration_s : float
            Simulated time [s].
        dt_s : float, optional
            Fixed step [s] (default :func:`default_dt_s`, subdivided when it is beyond RK4's
            stability limit for the stiffest mode and damping). A given step beyond that limit
            is refused; one coarser than the 1 % step warns (:mod:`rollkit.dynamics.steps`).
        roll0_rad, heave0_m, pitch0_rad : float or array_like
            Initial displacements from the calm equilibrium (released at rest); arrays make a batch.
        roll_damping : sequence of ViscousRollDamping, optional
            One per run (default: the simulator's for all).
        waves : sequence of RegularWave, IrregularSea, Wave or None, optional
            One wave per run (same speed).
        sample_dt_s : float, optional
            Output sampling [s] (default: every step up to 0.25 s).
        progress : callable, optional
            Called as ``progress(step, n_steps)`` every 100 steps.
        analyse : bool
            Add the steady-state summary of each run.
        ramp_s : float, optional
            Start-up ramp of the wave [s] (:meth:`_ramp`; default two encounter periods, 0: none).

        Returns
        -------
        xarray.Dataset
            The result schema of the ladder (:func:`rollkit.dynamics.result.summarise`); for an
            irregular sea ``wave_height`` is its significant height ``4 √(Σ a²/2)``,
            ``wave_length`` NaN and ``heading`` the energy-weighted mean; ``attrs["forces"]``
            names the force models.

        Raises
        ------
        rollkit.dynamics.steps.StepTooLarge
            ``dt_s`` (or the default step) beyond the stability limit; the message gives the largest safe step.
        rollkit.dynamics.steps.NumericalBlowUp
            A run that blew up numerically (never reported as a capsize).
        """
        r0, h0, p0 = np.broadcast_arrays(*(np.atleast_1d(np.asarray(v, float)) for v in (roll0_rad, heave0_m, pitch0_rad)))
        nb = max(r0.size, len(waves) if waves is not None else 1, len(roll_damping) if roll_damping is not None else 1)
        r0, h0, p0 = (np.broadcast_to(v, (nb,)).copy() for v in (r0, h0, p0))
        if np.any(np.abs(r0) >= self.capsize_angle):
            raise ValueError(f"roll0 must be below the capsize angle {math.degrees(self.capsize_angle):g} deg")
        run_waves = list(waves) if waves is not None else [wave] * nb
        from rollkit.core.seas import IrregularSea, as_sea

        # a wave of one's own (rollkit.core.wave_protocol.Wave) runs as the irregular sea of its components
        run_waves = [w if w is None or isinstance(w, (RegularWave, IrregularSea))
                     else as_sea(w, where=f"waves[{i}]" if waves is not None else "wave")
                     for i, w in enumerate(run_waves)]
        dampers = list(roll_damping) if roll_damping is not None else [self.roll_damping] * nb
        if len(run_waves) != nb or len(dampers) != nb:
            raise ValueError(f"waves and roll_damping must have one entry per run ({nb})")
        if not (math.isfinite(duration_s) and duration_s > 0):
            raise ValueError(f"duration must be > 0 [s], got {duration_s:g}")
        from rollkit.dynamics import forces as _forces

        natural = self.natural_frequencies()
        wn = natural["roll"]
        seas = [w for w in run_waves if isinstance(w, IrregularSea)]
        regular = [w for w in run_waves if w is not None and not isinstance(w, IrregularSea)]
        encs = [abs(w.encounter_frequency(self.speed)) for w in regular if w.height_m > 0]
        # an irregular sea: the encounter frequency of its peak (step and ramp; the same for every seed)
        sea_encs = [w.reference_encounter_frequency(self.speed) for w in seas]
        enc_all = encs + [e for e in sea_encs if e > 0]
        t_enc = 2 * math.pi / max(enc_all) if enc_all and max(enc_all) > 0 else None
        dt = float(dt_s) if dt_s is not None else default_dt_s(2 * math.pi / wn, t_enc)
        if not (math.isfinite(dt) and 0 < dt <= 2.0):
            raise ValueError(f"dt must lie in (0, 2] s, got {dt:g}")
        # RK4's stability limit for the stiffest mode and damping (refused beyond), the 1 % step (warned)
        limit = steps.rung_step_limit(self, natural, dampers, max(enc_all) if enc_all else None)
        if dt_s is None:   # the default step subdivided to the stability limit (refused beyond 100 parts)
            dt = steps.subdivided_default(limit, dt, rung=self.rung)
        steps.check_step(limit, dt, given=dt_s is not None, rung=self.rung)
        n_steps = int(math.ceil(duration_s / dt - 1e-9))
        stride = max(1, int(round((sample_dt_s or max(dt, min(0.25, duration_s / 2000))) / dt)))
        self.ramp_s = float(ramp_s) if ramp_s is not None else (2.0 * t_enc if t_enc else 0.0)

        act = self.active
        models = list(self.forces)
        rows = None if seas else self._wave_rows(run_waves)
        run = _forces.RunSetup(self, run_waves, dampers, dt, nb, encs, models, {"rows": rows, "natural": natural})
        # the mass matrix and the constant damping/stiffness of all models, over the active dofs
        A = np.zeros((6, 6))
        B = np.zeros((6, 6))
        C = np.zeros((6, 6))
        for m in models:
            a = m.added_mass(run)
            if a is not None:
                A = A + a
            lin = m.linear(run)
            if lin is not None:
                B = B + lin[0]
                C = C + lin[1]
        for m in models:
            m.setup(run)
        rad_model = next((m for m in models if isinstance(m, _forces.Radiation)), None)
        omega_c = rad_model.omega_c if rad_model is not None else None
        memory = rad_model.memory if rad_model is not None else None
        Ma = (self.M_rb + A)[np.ix_(act, act)]
        Minv = np.linalg.inv(Ma)
        Ba, Ca = B[np.ix_(act, act)], C[np.ix_(act, act)]
        dif = next((m for m in models if isinstance(m, _forces.Diffraction)), None)
        if dif is not None and dif.single:
            fd_re, fd_im, we_run = dif.fd_re, dif.fd_im, dif.we_run
            diffracting = dif.active
        else:
            fd_re = fd_im = np.zeros((nb, 6))
            diffracting = False
            we_run = np.array([w.encounter_frequency(self.speed) if w is not None and not isinstance(w, IrregularSea)
                               else 0.0 for w in run_waves])
        rd = next((m for m in models if isinstance(m, _forces.RollDamping)), None)
        damper = rd.damper if rd is not None else RollDampingBatch(dampers)
        before = [m for m in models if not m.after_linear]
        after = [m for m in models if m.after_linear]

        q = np.zeros((nb, 6))
        v = np.zeros((nb, 6))
        q[:, 2], q[:, 3], q[:, 4] = h0, r0, p0
        n_out = n_steps // stride + 1
        traj = np.zeros((n_out, nb, 6))
        traj[0] = q
        capsized = np.zeros(nb, bool)
        capsize_t = np.full(nb, np.nan)
        alive = np.ones(nb, bool)
        full = act.size == 6
        qf_buf, vf_buf = np.zeros((nb, 6)), np.zeros((nb, 6))
        BaT, CaT, MinvT = np.ascontiguousarray(Ba.T), np.ascontiguousarray(Ca.T), np.ascontiguousarray(Minv.T)

        def accel(t, qa, va, stage):
            if full:
                qf, vf = qa, va
            else:
                qf_buf[:, act] = qa
                vf_buf[:, act] = va
                qf, vf = qf_buf, vf_buf
            F = None
            parts = []
            for m in before:   # the models' forces in the order of the list (the memory after the linear terms)
                f = m.force(t, qf, vf, stage)
                if f is not None:
                    _check_shape(m, f, qf)
                    parts.append((m, f))
                    if F is None:
                        F = f.copy()
                    else:
                        F += f
            if F is None:
                F = np.zeros((qa.shape[0], 6))
            Fa = F if full else F[:, act]
            Fa -= va @ BaT
            Fa -= qa @ CaT
            for m in after:
                f = m.force(t, qf, vf, stage)
                if f is not None:
                    _check_shape(m, f, qf)
                    parts.append((m, f))
                    Fa += f if full else f[:, act]
            if not np.isfinite(Fa).all() and np.isfinite(qf).all() and np.isfinite(vf).all():
                bad = [m for m, f in parts if not np.isfinite(f).all()]
                if bad:   # a model's fault (a state that blew up is the monitor's NumericalBlowUp)
                    raise ValueError(f"force model {bad[0]!r}: force() returned non-finite values from a finite state")
            return Fa @ MinvT

        qa, va = q[:, act].copy(), v[:, act].copy()
        roll_i = int(np.flatnonzero(act == 3)[0])
        monitor = steps.BlowUpMonitor(nb, act.size, dt, [DOFS6[i] for i in act], self.capsize_angle)
        start, dead_after = 0, None
        compiled = None
        if _forces_are_standard(models):   # an irregular sea: no regular-wave diffraction (the sea's per component)
            compiled = self._compiled_loop_arguments(memory, damper, rows, act, BaT, CaT, MinvT, fd_re, fd_im,
                                                     diffracting and not seas, we_run, models if seas else None)
        if compiled is not None:   # the same loop in machine code, in blocks (rollkit.dynamics.hull_loop)
            from rollkit.dynamics import hull_loop

            consts, wave_args, params, sea_args = compiled
            mu_buf, have_prev = np.zeros((nb, 6)), np.zeros(1, np.bool_)
            while start < n_steps:
                end = min(n_steps, start + _BLOCK_STEPS)
                reached, status = hull_loop.hull_block(start, end, dt, act, roll_i, qa, va, traj, stride, alive,
                                                       capsized, capsize_t, monitor, consts, wave_args, params,
                                                       memory, mu_buf, have_prev, sea_args)
                if progress is not None:
                    for step in range(start + (-start) % 100, reached, 100):
                        progress(step, n_steps)
                start = reached
                if status == hull_loop.ALL_DEAD:
                    dead_after = reached - 1
                    break
                if status == hull_loop.HANDBACK:   # the Python loop takes this step (and raises its error)
                    break
            if rad_model is not None:   # the Python loop goes on from the compiled loop's memory state
                rad_model._prev = mu_buf.copy() if have_prev[0] else None
        if dead_after is not None:
            start = n_steps
            k = (dead_after + 1) // stride
            if (dead_after + 1) % stride and k + 1 < n_out:  # the crossing state: held from the next sample on
                k += 1
                traj[k, :, act] = qa.T
            traj[k + 1:] = traj[k]
        hooked = [m for m in models if type(m).begin_step is not _forces.ForceModel.begin_step]
        for step in range(start, n_steps):
            t = step * dt
            if hooked:
                if full:
                    vf, qf = va, qa
                else:
                    vf, qf = np.zeros((nb, 6)), np.zeros((nb, 6))
                    vf[:, act] = va
                    qf[:, act] = qa
                for m in hooked:   # once per step (the memory's history)
                    m.begin_step(step, t, qf, vf)
            stage_t = (t, t + 0.5 * dt, t + dt)
            qn, vn = rk4_step(lambda x, v, s: accel(stage_t[s], x, v, s), qa, va, dt)
            monitor.step(t + dt, qa, qn, alive)   # a blow-up (non-finite, sawtooth) is an error, not a capsize
            bad = np.abs(qn[:, roll_i]) >= self.capsize_angle
            newly = bad & alive
            if newly.any():
                monitor.capsize(t + dt, newly, qa[:, roll_i], qn[:, roll_i])
                capsized[newly] = True
                capsize_t[newly] = t + dt
                alive &= ~newly
                qn[newly] = np.where(np.isfinite(qn[newly]), qn[newly], qa[newly])
                vn[newly] = 0.0
            qn[~alive & ~newly] = qa[~alive & ~newly]
            vn[~alive] = 0.0
            qa, va = qn, vn
            if (step + 1) % stride == 0:
                traj[(step + 1) // stride, :, act] = qa.T
            if progress is not None and step % 100 == 0:
                progress(step, n_steps)
            if not alive.any():
                k = (step + 1) // stride
                if (step + 1) % stride and k + 1 < n_out:  # the crossing state: held from the next sample on
                    k += 1
                    traj[k, :, act] = qa.T
                traj[k + 1:] = traj[k]
                break
        time = np.arange(n_out) * dt * stride
        lost = np.abs(traj[:, :, 5]).max(axis=0) > math.radians(COURSE_LOST_DEG)
        if lost.any():
            warnings.warn(f"{self.rung} rung at {self.speed:g} m/s: the yaw of run(s) "
                          f"{', '.join(str(int(i)) for i in np.flatnonzero(lost))} passed {COURSE_LOST_DEG:g} deg (largest "
                          f"{math.degrees(float(np.abs(traj[:, lost, 5]).max())):.3g} deg): the ship lost its course (the "
                          "hull without a rudder is directionally unstable at speed; the station-keeping springs cannot "
                          "hold it) and its motions are not to be trusted; add rollkit.dynamics.forces.CourseKeeping() "
                          "to the simulator's forces (the default list under way has it; on the command line drop "
                          "--no-course-keeping, or with --forces add {\"model\": \"course_keeping\"} to the file)",
                          RollkitWarning, stacklevel=2)
        wave_at_g = np.zeros((nb, n_out))
        for i, w in enumerate(run_waves):
            if isinstance(w, IrregularSea):
                wave_at_g[i] = w.phasor_sums(time, w.amplitude_m, self.x_g, 0.0, self.speed)[0].real
            elif w is not None and w.height_m > 0:
                wave_at_g[i] = station_wave(self.x_g, 0.0, time, w.amplitude_m, w.k, w.heading_rad, we_run[i],
                                            w.phase_rad)[0]
        from rollkit.dynamics.result import ladder_dataset

        return ladder_dataset(time, traj, wave_at_g, rung=self.rung, capsized=capsized, capsize_time=capsize_t,
                              omega_e=np.abs(we_run), analyse=analyse,
                              attrs={"ship": self.ship.name, "speed_m_s": self.speed, "radiation": self.radiation,
                                     "radiation_frequency_rad_s": float(omega_c) if omega_c else float("nan"),
                                     "stretching": self.stretching, "smith": int(self.smith), "dt_s": dt,
                                     "natural_roll_period_s": 2 * math.pi / wn,
                                     "damping": ";".join(sorted({d.label for d in dampers})),
                                     "integrator": "classical RK4, fixed step; memory extrapolated over a step",
                                     "ramp_s": self.ramp_s, "course_lost_runs": int(lost.sum()),
                                     "forces": ", ".join(getattr(m, "name", type(m).__name__) for m in models)},
                              per_run={"wave_height": [_wave_height(w) for w in run_waves],
                                       "wave_length": [w.length_m if w is not None and not isinstance(w, IrregularSea)
                                                       else np.nan for w in run_waves],
                                       "heading": [_wave_heading(w) for w in run_waves]})

    def _compiled_loop_arguments(self, memory, damper, rows, act, BaT, CaT, MinvT, fd_re, fd_im, diffracting,
                                 we_run, sea_models=None) -> tuple | None:
        """The arguments of :func:`rollkit.dynamics.hull_loop.hull_block` for this run, or None (the Python loop).

        ``(consts, wave, damping, sea)``; ``sea_models`` (the set-up force list of a batch in
        irregular seas) gives ``sea`` (:func:`rollkit.dynamics.hull_loop.sea_arguments`), else it
        is None. None when :attr:`compiled` is off, numba is absent, a subclass overrides the
        forces of a stage (:meth:`_hydro`, :meth:`_ramp`, the pressure's ``forces_array``, the
        memory's ``force``, the sea's station wave or forces), the pressure kernel is not the lean
        one (``pressure._FAST``, ``pressure._LEAN``; for a sea the compiled
        :func:`~rollkit.hydrostatics.pressure_sea.sea_forces_compiled`; a hull with a draught), a
        damper is not representable (:meth:`RollDampingBatch.compiled_parameters`), or the memory
        needs the displacement at rest (the Python loop raises that error).
        """
        from rollkit.dynamics import forces as _forces
        from rollkit.dynamics import hull_loop
        from rollkit.hydrostatics import pressure as _pr
        from rollkit.hydrostatics import pressure_sea as _ps

        if not (getattr(self, "compiled", True) and hull_loop.available() and self.pressure.draft is not None):
            return None
        if sea_models is None and not (_pr._FAST and _pr._LEAN):
            return None
        if sea_models is not None:
            hfk = next(m for m in sea_models if type(m) is _forces.HydrostaticFroudeKrylov)
            dif = next(m for m in sea_models if type(m) is _forces.Diffraction)
            st = getattr(hfk, "_seas", None)
            if (type(st) is not _forces._SeaStations or not _ps.available() or "wave" in st.__dict__
                    or "forces" in st.__dict__):
                return None
        if (type(self)._hydro is not HullSimulator._hydro or type(self)._ramp is not HullSimulator._ramp
                or "_hydro" in self.__dict__ or "_ramp" in self.__dict__
                or type(self.pressure).forces_array is not HullPressure.forces_array):
            return None
        if memory is not None and type(memory).force is not RadiationMemory.force:
            return None
        if memory is not None and memory._uses_displacement and not self.speed > 0:
            return None
        params = damper.compiled_parameters()
        if params is None:
            return None
        p = self.pressure
        nb = fd_re.shape[0]
        waving = rows is not None
        use_exp = self.smith and waving
        flags = ((_pr._USE_EXP | (_pr._NONE if self.stretching == "none" else 0)) if use_exp else 0) | _pr._TILT
        if waving:
            flags |= _pr._SURGE | _pr._WAVY
            wave_args = (True, rows["amplitude"], rows["kc"], rows["ks"], rows["omega_e"], rows["phase"],
                         rows["k"] if use_exp else np.zeros(nb))
        else:
            z = np.zeros(nb)
            wave_args = (False, z, z, z, z, z, z)
        wave_args = tuple(np.ascontiguousarray(a, dtype=float) if isinstance(a, np.ndarray) else a
                          for a in wave_args)
        wave_args += (bool(diffracting), fd_re, fd_im, np.ascontiguousarray(we_run, dtype=float))
        consts = (float(self.heave_eq), float(self.pitch_eq), float(self.heel_eq), float(self.heel_arm),
                  float(self.mass * p.g), BaT, CaT, MinvT, np.ascontiguousarray(self.dx_st, dtype=float),
                  np.ascontiguousarray(self.arm_st, dtype=float), float(self.ramp_s), int(flags), p._lean_geom,
                  p._lean_stn, p._lean_cst, _pr._LEAN_TAB)
        sea_args = hull_loop.sea_arguments(st, dif) if sea_models is not None else None
        return consts, wave_args, params, sea_args

    def station_keeping(self, added_mass: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Soft linear springs and dampers on surge, sway and yaw, (B, C) 6x6 [SI].

        Nothing restores the horizontal motions of a free hull, and the first-order wave forces
        give them a drift from any start-up transient (tens of metres in a few minutes for the
        C11 in ship-length waves). The speed controller and autopilot of a real ship (and the
        carriage of a towing tank) keep it on course; here springs of natural period
        :data:`STATION_PERIOD_S` (200 s, far below every wave and roll frequency) with 5 % of
        the critical damping stand in for them. They act on surge, sway and yaw only. The
        damping is kept light because sway and yaw take part in the roll mode (sway free):
        at half the critical damping the sway damper added 3.8e-4 1/s (about 8 %) to the C11's
        roll decay; at 5 % it adds a tenth of that.
        """
        B = np.zeros((6, 6))
        C = np.zeros((6, 6))
        w = 2.0 * math.pi / STATION_PERIOD_S
        for i in (0, 1, 5):
            m = self.M_rb[i, i] + added_mass[i, i]
            C[i, i] = m * w * w
            B[i, i] = 2.0 * STATION_DAMPING_RATIO * m * w
        return B, C

    def _ramp(self, t: float) -> float:
        """Start-up ramp of the incident wave, ``(1 - cos(π t / T_r)) / 2`` over ``T_r`` (then 1).

        Switching a wave on at full height gives every dof a start-up transient, and the
        free surge and sway a mean drift from it; the ramp (as in WEC-Sim's ramp time) removes
        most of both. ``T_r`` is :attr:`ramp_s` (default two encounter periods, set per run).
        """
        if t >= self.ramp_s or self.ramp_s <= 0:
            return 1.0
        return 0.5 * (1.0 - math.cos(math.pi * t / self.ramp_s))

    def _wave_rows(self, run_waves) -> dict | None:
        """Per-run wave parameters as contiguous (batch,) arrays (None when every run is in calm water).

        ``amplitude`` (0 for calm rows), ``k``, ``kc = k cos β``, ``ks = k sin β``, ``omega_e``,
        ``phase``: the arguments :meth:`_hydro` passes to the kernel and the station wave.
        """
        waving = [w is not None and w.height_m > 0 for w in run_waves]
        if not any(waving):
            return None
        ref = next(w for w, on in zip(run_waves, waving) if on)
        rows = [w if on else ref for w, on in zip(run_waves, waving)]
        k = np.array([w.k for w in rows], float)
        beta = np.array([w.heading_rad for w in rows], float)
        return {"amplitude": np.array([w.amplitude_m if on else 0.0 for w, on in zip(rows, waving)], float),
                "k": k, "kc": k * np.cos(beta), "ks": k * np.sin(beta),
                "omega_e": np.array([w.encounter_frequency(self.speed) for w in rows], float),
                "phase": np.array([w.phase_rad for w in rows], float)}


def _wave_height(w) -> float:
    """Regular wave height, or an irregular sea's significant height ``4 √(Σ a²/2)`` [m]; 0 in calm water."""
    if w is None:
        return 0.0
    return float(w.hs_m) if hasattr(w, "hs_m") else float(w.height_m)


def _wave_heading(w) -> float:
    """Heading of a regular wave, or an irregular sea's energy-weighted mean heading [rad]; NaN in calm water."""
    if w is None:
        return float("nan")
    if hasattr(w, "hs_m"):
        e = w.amplitude_m**2
        return float(math.atan2(np.sum(e * np.sin(w.heading_rad)), np.sum(e * np.cos(w.heading_rad))))
    return float(w.heading_rad)


def _check_shape(model, f, q: np.ndarray) -> None:
    """Refuse a model's force of the wrong shape, naming the model."""
    if np.shape(f) != q.shape:
        raise ValueError(f"force model {model!r}: force() returned shape {np.shape(f)}, expected {q.shape} "
                         "(batch, 6) [N, N m]")


def _forces_are_standard(models) -> bool:
    """Whether a force list is :func:`rollkit.dynamics.forces.standard_forces` (the compiled loop's pieces)."""
    from rollkit.dynamics import forces as _f

    kinds = [type(m) for m in models if not getattr(m, "linear_only", False) or type(m) is _f.StationKeeping]
    rest = [m for m in models if type(m) is not _f.StationKeeping and getattr(m, "linear_only", False)]
    # linear-only extras (CourseKeeping) are folded into the compiled loop's matrices
    return (kinds == [_f.HydrostaticFroudeKrylov, _f.Diffraction, _f.RollDamping, _f.Radiation, _f.StationKeeping]
            and all(type(m).force is _f.ForceModel.force for m in rest))
