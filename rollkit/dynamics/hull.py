"""Hull rungs of the model ladder: ``gz`` (1-DOF roll on the GZ in waves), ``3dof`` and ``6dof``.

The strip-theory hybrid time-domain model of Turk, Prpić-Oršić & Guedes Soares (the paper's
Eq. 3), as named, composable force models (the xdyn way: a run is a ship, a wave and a list
of forces, each testable alone; the classes are in :mod:`rollkit.dynamics.forces`, the list is
:attr:`HullSimulator.forces`, default :func:`~rollkit.dynamics.forces.standard_forces`). The wave
is a :class:`RegularWave` or an :class:`~rollkit.core.seas.IrregularSea` (every rung):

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
there is no resistance or propulsion). ``gz``: :class:`GZSimulator`.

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
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
import xarray as xr

from rollkit import RollkitWarning
from rollkit.core.odeint import rk4_step
from rollkit.core.units import annotate
from rollkit.core.seas import ComponentWave
from rollkit.core.wave_protocol import WaveComponents
from rollkit.dynamics import gz_loop, steps
from rollkit.hydrodynamics.retardation import RadiationMemory, RadiationModel
from rollkit.hydrostatics.pressure import HullPressure, ship_station_wave, station_wave
from rollkit.damping.roll import RollDampingBatch, ViscousRollDamping
from rollkit.ship import Ship

__all__ = ["DOFS6", "RUNGS", "HullSimulator", "RegularWave", "ViscousRollDamping", "default_dt_s"]

DOFS6 = ("surge", "sway", "heave", "roll", "pitch", "yaw")
#: integrated degrees of freedom of each hull rung (indices into :data:`DOFS6`)
RUNG_DOFS = {"3dof": (2, 3, 4), "6dof": (0, 1, 2, 3, 4, 5)}
RUNGS = ("gz", "3dof", "6dof")
#: default capsize angle [rad] (the kernel holds sections in vertical planes up to |φ| < 90°)
CAPSIZE_ANGLE_RAD = math.radians(80.0)
#: natural period [s] and damping ratio of the soft station-keeping springs on surge, sway and yaw
#: (:meth:`HullSimulator.station_keeping`)
STATION_PERIOD_S = 200.0
STATION_DAMPING_RATIO = 0.05
#: default steps per encounter period and per natural roll period (the finer wins), and the cap [s]
STEPS_PER_PERIOD = 60
MAX_DT_S = 0.25
#: yaw beyond which a run has lost its course [deg] (:meth:`HullSimulator.simulate` warns; first-order yaw kinematics)
COURSE_LOST_DEG = 30.0
#: encounter frequencies of the strip-theory grid an irregular sea's diffraction is interpolated from
SEA_DIFFRACTION_POINTS = 48
#: heading bins of an irregular sea's diffraction [rad] (5 deg; one bin for a long-crested sea)
SEA_DIFFRACTION_HEADING_STEP_RAD = math.radians(5.0)
#: steps per call of the compiled hull loop (:mod:`rollkit.dynamics.hull_loop`; ``progress`` is called between calls)
_BLOCK_STEPS = 200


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
        if forces is not None and not all(hasattr(m, "force") and hasattr(m, "setup") for m in forces):
            raise ValueError("forces: expected force models (rollkit.dynamics.forces.ForceModel)")
        if not (math.isfinite(speed_m_s) and speed_m_s >= 0):
            raise ValueError(f"speed must be a finite number >= 0 [m/s], got {speed_m_s:g}")
        self.ship, self.rung, self.speed = ship, rung, float(speed_m_s)
        from rollkit.dynamics import forces as _forces

        #: the force models summed at every stage (:mod:`rollkit.dynamics.forces`), in this order
        self.forces = (list(forces) if forces is not None
                       else _forces.default_forces(radiation, rung=rung, speed_m_s=self.speed))
        kinds = [m.kind for m in self.forces if isinstance(m, _forces.Radiation)]
        if len(kinds) > 1:
            raise ValueError("forces: at most one Radiation model")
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
        out = np.zeros((nb, 6))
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
            for m in before:   # the models' forces in the order of the list (the memory after the linear terms)
                f = m.force(t, qf, vf, stage)
                if f is not None:
                    if F is None:
                        F = f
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
                    Fa += f if full else f[:, act]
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
                          "to the simulator's forces (simulate --course-keeping; irregular-sea runs under way have it)",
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


def _forces_are_standard(models) -> bool:
    """Whether a force list is :func:`rollkit.dynamics.forces.standard_forces` (the compiled loop's pieces)."""
    from rollkit.dynamics import forces as _f

    kinds = [type(m) for m in models if not getattr(m, "linear_only", False) or type(m) is _f.StationKeeping]
    rest = [m for m in models if type(m) is not _f.StationKeeping and getattr(m, "linear_only", False)]
    # linear-only extras (CourseKeeping) are folded into the compiled loop's matrices
    return (kinds == [_f.HydrostaticFroudeKrylov, _f.Diffraction, _f.RollDamping, _f.Radiation, _f.StationKeeping]
            and all(type(m).force is _f.ForceModel.force for m in rest))
