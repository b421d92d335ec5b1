"""Force models of the hull rungs: named, composable pieces (the xdyn way).

A run of :class:`rollkit.dynamics.hull.HullSimulator` is a ship, a wave (or sea) per run and a
list of force models; the simulator integrates ``(M + Σ A_m) q̈ = Σ F_m(t, q, q̇)`` with RK4, the
sum in the order of the list. Each model is a small class with up to four hooks:

``added_mass()``
    A constant 6×6 added mass folded into the mass matrix (radiation's ``A∞`` or ``A(ω)``).
``linear()``
    Constant 6×6 damping ``B`` and stiffness ``C`` (``F = -B q̇ - C q``), folded into one matrix
    product per stage over all models.
``setup(run)``
    Called once per :meth:`HullSimulator.simulate` with the :class:`RunSetup` (batch, waves,
    dampers, step): build per-run arrays, ring buffers, transfer functions.
``begin_step(step, t, q, v)`` / ``force(t, q, v, stage)``
    Once per step before its stages (the memory's history), and per RK4 stage (0: ``t``,
    1: ``t + dt/2``, 2: ``t + dt``): the ``(batch, 6)`` force about G [N, N m], or None.

The standard list (:func:`standard_forces`) is today's model: :class:`HydrostaticFroudeKrylov`,
:class:`Diffraction`, :class:`RollDamping`, :class:`Radiation` and :class:`StationKeeping`; the
default list (:func:`default_forces`) adds :class:`CourseKeeping` on the 6dof rung under way.
With the standard list, alone or with linear-only models such as CourseKeeping (and numba), the
simulator runs its compiled loop (:mod:`rollkit.dynamics.hull_loop`), which holds the same
pieces in machine code, in regular waves and irregular seas; any other list (an added
:class:`ConstantForce`, a user's class) runs the Python loop, which sums the list. A list holds
each of :data:`SINGLE_MODELS` at most once (:func:`check_force_list`); a run file names a list
(:mod:`rollkit.dynamics.force_specs`).
Adding a force — wind heel, an anti-roll tank, a rudder — is a new class here or in user code,
not an edit of the simulator.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from rollkit.damping.roll import RollDampingBatch

__all__ = ["ConstantForce", "CourseKeeping", "Diffraction", "ForceModel", "HydrostaticFroudeKrylov", "Radiation", "RollDamping",
           "RunSetup", "SINGLE_MODELS", "StationKeeping", "check_force_list", "default_forces",
           "forces_with_course_keeping", "standard_forces"]


@dataclass
class RunSetup:
    """What a :meth:`HullSimulator.simulate` call gives its force models.

    Attributes
    ----------
    sim : HullSimulator
        The simulator (ship, pressure kernel, radiation model, speed, equilibrium).
    waves : list
        One wave per run: :class:`~rollkit.dynamics.hull.RegularWave`,
        :class:`~rollkit.core.seas.IrregularSea` or None (calm water).
    dampers : list
        One :class:`~rollkit.damping.roll.ViscousRollDamping` per run.
    dt : float
        Step [s].
    nb : int
        Batch size.
    encounter_frequencies : list of float
        ``|ω_e|`` of the waves that have one (regular waves) [rad/s].
    forces : list
        The run's force models.
    extra : dict
        Shared values: ``rows`` (the regular waves' per-run arrays), ``natural`` (natural frequencies).
    """

    sim: object
    waves: list
    dampers: list
    dt: float
    nb: int
    encounter_frequencies: list = field(default_factory=list)
    forces: list = field(default_factory=list)
    extra: dict = field(default_factory=dict)


class ForceModel:
    """Base of the force models: every hook does nothing (module docstring)."""

    #: short name (the run's attributes list the models by it)
    name = "force"
    #: added after the linear terms (the memory force, as before the force models: same rounding)
    after_linear = False
    #: only :meth:`linear` (no :meth:`force`): the compiled loop can take it, folded into its matrices
    linear_only = False

    def added_mass(self, run: RunSetup) -> np.ndarray | None:
        """Constant added mass (6, 6) [kg, kg m, kg m²], or None."""
        return None

    def linear(self, run: RunSetup) -> tuple[np.ndarray, np.ndarray] | None:
        """Constant ``(B, C)`` (6, 6) with ``F = -B q̇ - C q``, or None."""
        return None

    def setup(self, run: RunSetup) -> None:
        """Prepare a run (called once per simulate)."""

    def begin_step(self, step: int, t: float, q: np.ndarray, v: np.ndarray) -> None:
        """Called once per step with the full (batch, 6) state at ``t``, before the stages."""

    def force(self, t: float, q: np.ndarray, v: np.ndarray, stage: int) -> np.ndarray | None:
        """Force (batch, 6) about G at a stage, or None (only the linear part)."""
        return None

    def __repr__(self) -> str:
        return f"{type(self).__name__}()"


class HydrostaticFroudeKrylov(ForceModel):
    """Pressure over the instantaneous wetted hull (hydrostatics + nonlinear Froude–Krylov) and weight.

    Regular waves: :meth:`HullSimulator._hydro` (the lean kernel, Wheeler stretching by default).
    Irregular seas: :func:`rollkit.hydrostatics.pressure_sea.sea_forces_compiled` with the sea's
    :func:`~rollkit.core.seas.exponential_basis` (``n_basis`` exponentials over the hull's depth), the
    components evaluated at the stations at each stage.
    """

    name = "hydrostatics+froude_krylov"

    def __init__(self, n_basis: int = 4) -> None:
        if isinstance(n_basis, bool) or not isinstance(n_basis, (int, np.integer)) or not 1 <= n_basis <= 12:
            raise ValueError(f"n_basis must be an integer number of exponentials in [1, 12], got {n_basis!r}")
        self.n_basis = int(n_basis)

    def setup(self, run: RunSetup) -> None:
        sim = run.sim
        self._sim = sim
        self._rows = run.extra.get("rows")
        from rollkit.core.seas import IrregularSea

        seas = [w if isinstance(w, IrregularSea) else None for w in run.waves]
        self._seas = None
        if any(s is not None for s in seas):
            if not all(s is not None for s in seas):
                raise ValueError("a batch mixes irregular seas with regular waves or calm water: run them apart")
            self._seas = _SeaStations(sim, seas, self.n_basis)

    def force(self, t, q, v, stage):
        if self._seas is None:
            return self._sim._hydro(q, t, self._rows)
        return self._seas.forces(q, t)


class _SeaStations:
    """An irregular sea at the stations of a batch: the exponential basis and the station phasors."""

    def __init__(self, sim, seas, n_basis: int) -> None:
        from rollkit.core.seas import exponential_basis

        self.sim = sim
        ship = sim.ship
        hs = max(s.hs_m for s in seas)
        # the deepest wetted point below the local surface: the draught, the ends dipping at a pitch
        # of 0.05 rad, a trough of 1.5 Hs and 2 m of heave
        depth = float(ship.draft_m) + 0.5 * float(ship.lpp_m) * math.sin(0.05) + 1.5 * hs + 2.0
        nb, ns = len(seas), sim.dx_st.size
        # one set of basis wave numbers per batch (the kernel takes one): the first sea's; every
        # sea's weights fitted on it (realisations of one spectrum have nearly the same energy)
        first = exponential_basis(seas[0], depth, n_basis)
        kap = first.kappa_rad_m
        self.basis = [first] + [exponential_basis(s, depth, kappa_rad_m=kap) for s in seas[1:]]
        self.kappa = np.ascontiguousarray(kap)
        self.j = kap.size
        self.seas = seas
        self.nb, self.ns = nb, ns
        self.speed = sim.speed
        self.ramp = sim._ramp
        # per sea: kc = k cos β, ks = k sin β, ω_e, the fixed station phasors e^{i kc x_s} (stations, N)
        # and the weights a_i W_ij (the amplitudes folded in): a stage then costs N exponentials, one
        # complex product per station and component and two small matrix products
        self._kc = [s.k_rad_m * np.cos(s.heading_rad) for s in seas]
        self._ks = [s.k_rad_m * np.sin(s.heading_rad) for s in seas]
        self._oblique = [bool(np.any(np.abs(ks) > 1e-12 * np.abs(s.k_rad_m).max())) for ks, s in zip(self._ks, seas)]
        self._we = [s.encounter_frequency(self.speed) for s in seas]
        self._fixed = [np.exp(1j * np.outer(sim.dx_st, kc)) for kc in self._kc]
        self._aw = [s.amplitude_m[:, None] * b.weights for s, b in zip(seas, self.basis)]

    def wave(self, q: np.ndarray, t: float) -> tuple[np.ndarray, ...]:
        """ζ, ζ_X (batch, stations) and the basis amplitudes c, d (batch, stations, J) at ``t``.

        The stations of run ``b`` stand at ``X = surge + (x - x_ref)``, ``Y = sway + (x - x_G) ψ``
        (first order in yaw, as :func:`rollkit.hydrostatics.pressure.ship_station_wave`); the
        elevation and slope along the ship of component ``i`` are ``a_i cos θ_i`` and
        ``-a_i (kc_i cos ψ + ks_i sin ψ) sin θ_i``, ``θ_i = kc_i X + ks_i Y - ω_e,i t + ε_i``.
        """
        sim = self.sim
        c = np.empty((self.nb, self.ns, self.j))
        d = np.empty((self.nb, self.ns, self.j))
        r = self.ramp(t)
        for b, sea in enumerate(self.seas):
            kc, ks = self._kc[b], self._ks[b]
            yaw = float(q[b, 5])
            g = np.exp(1j * (kc * q[b, 0] + ks * q[b, 1] - self._we[b] * t + sea.phase_rad))     # (N,)
            ph = self._fixed[b] * g                                                           # (stations, N)
            if self._oblique[b]:
                ph = ph * np.exp(1j * np.outer(sim.arm_st * yaw, ks))
            slope = -(kc * math.cos(yaw) + ks * math.sin(yaw))
            c[b] = ph.real @ self._aw[b]
            d[b] = ph.imag @ (slope[:, None] * self._aw[b])
        if r != 1.0:
            c *= r
            d *= r
        zeta = c.sum(axis=2)
        zx = d.sum(axis=2)
        return np.ascontiguousarray(zeta), np.ascontiguousarray(zx), c, d

    def forces(self, q: np.ndarray, t: float) -> np.ndarray:
        from rollkit.hydrostatics import pressure_sea

        sim = self.sim
        zeta, zx, c, d = self.wave(q, t)
        heave = q[:, 2] + sim.heave_eq
        pitch = np.ascontiguousarray(q[:, 4] + sim.pitch_eq)
        roll = np.ascontiguousarray(q[:, 3])
        f = pressure_sea.sea_forces_compiled(sim.pressure, np.ascontiguousarray(heave), roll, pitch, zeta, zx,
                                             self.kappa, c, d)
        return sim._pressure_forces(f, roll)


class Diffraction(ForceModel):
    """Linear diffraction, ``Re(ζa e^{iε} F_D(ω_e, β) e^{-iω_e t})`` per wave component (strip theory, STF's Haskind).

    Regular waves: :meth:`HullSimulator._diffraction` at the encounter frequency. Irregular seas:
    the sum over the components, each at its own encounter frequency and heading (the strip
    theory run once per distinct (ω_e, β), cached on the simulator).
    """

    name = "diffraction"

    def setup(self, run: RunSetup) -> None:
        from rollkit.core.seas import IrregularSea

        sim = run.sim
        self._sim = sim
        rows = []
        we = []
        for w in run.waves:
            if isinstance(w, IrregularSea):
                f = sim._diffraction_components(w)                        # (N, 6) per unit amplitude
                rows.append(f * (w.amplitude_m * np.exp(1j * w.phase_rad))[:, None])
                we.append(w.encounter_frequency(sim.speed))
            elif w is not None and w.height_m > 0:
                rows.append((sim._diffraction(w) * w.amplitude_m * np.exp(1j * w.phase_rad))[None, :])
                we.append(np.array([w.encounter_frequency(sim.speed)]))
            else:
                rows.append(np.zeros((1, 6), complex))
                we.append(np.zeros(1))
        n = max(r.shape[0] for r in rows)
        self.fd = np.zeros((run.nb, n, 6), complex)
        self.we = np.zeros((run.nb, n))
        for b, (r, w) in enumerate(zip(rows, we)):
            self.fd[b, :r.shape[0]] = r
            self.we[b, :w.size] = w
        self.active = bool(np.any(self.fd != 0))
        self.single = n == 1
        # the regular-wave arrays of the compiled loop and the historical evaluation order
        self.fd_re = np.ascontiguousarray(self.fd[:, 0].real)
        self.fd_im = np.ascontiguousarray(self.fd[:, 0].imag)
        self.we_run = np.ascontiguousarray(self.we[:, 0])

    def force(self, t, q, v, stage):
        if not self.active:
            return None
        r = self._sim._ramp(t)
        if self.single:
            wc = self.we_run[:, None]
            return r * (self.fd_re * np.cos(wc * t) + self.fd_im * np.sin(wc * t))
        ph = np.exp(-1j * self.we * t)                                    # (nb, N)
        return r * np.einsum("bn,bnk->bk", ph, self.fd).real


class RollDamping(ForceModel):
    """Viscous roll damping beyond radiation (:class:`rollkit.damping.roll.RollDampingBatch`), about the static heel."""

    name = "viscous_roll_damping"

    def setup(self, run: RunSetup) -> None:
        self.damper = RollDampingBatch(run.dampers)
        self.heel = float(run.sim.heel_eq)

    def force(self, t, q, v, stage):
        out = np.zeros_like(q)
        out[:, 3] = -self.damper.moment(q[:, 3] - self.heel, v[:, 3])
        return out


class Radiation(ForceModel):
    """Radiation: ``memory`` (Cummins: ``A∞``, ``B∞``, ``C∞`` and the convolution of the retardation
    functions, extrapolated linearly over a step) or ``constant`` (``A(ω)``, ``B(ω)`` at one frequency).

    The frequency of ``constant`` is the largest encounter frequency of the run's regular
    waves, else the natural roll frequency (as before the force models).
    """

    name = "radiation"
    after_linear = True

    def __init__(self, kind: str = "memory") -> None:
        if kind not in ("memory", "constant"):
            raise ValueError(f"radiation must be 'memory' or 'constant', got {kind!r}")
        self.kind = kind
        self.omega_c = None
        self.memory = None

    def _matrices(self, run: RunSetup):
        sim = run.sim
        if self.kind == "memory":
            return sim.rad.a_inf, sim.rad.b_inf, sim.rad.c_inf, None
        encs = run.encounter_frequencies
        omega_c = max(encs) if encs else run.extra["natural"]["roll"]
        omega_c = min(max(omega_c, float(sim.rad.omega[0])), float(sim.rad.omega[-1]))
        a, b = sim.rad.constant_coefficients(omega_c)
        return a, b, np.zeros((6, 6)), omega_c

    def added_mass(self, run):
        return self._matrices(run)[0]

    def linear(self, run):
        _, b, c, _ = self._matrices(run)
        return b, c

    def setup(self, run: RunSetup) -> None:
        sim = run.sim
        self.omega_c = self._matrices(run)[3]
        self.memory = sim.rad.memory(run.dt, run.nb) if self.kind == "memory" else None
        self.speed = sim.speed
        self._prev = None
        self._stage_mu = (None, None, None)

    def begin_step(self, step, t, q, v):
        if self.memory is None:
            return
        self.memory.push(v, q if self.speed > 0 else None)
        mu = self.memory.force()
        # the stages at t + dt/2 and t + dt take mu linearly extrapolated from the last two
        # steps (holding mu(t) over the step is a first-order lag: ~1 % low heave and pitch
        # amplitudes at the default step)
        dmu = mu - self._prev if self._prev is not None else 0.0
        self._prev = mu
        self._stage_mu = (mu, mu + 0.5 * dmu, mu + dmu)

    def force(self, t, q, v, stage):
        mu = self._stage_mu[stage]
        return None if mu is None else -mu


class StationKeeping(ForceModel):
    """Soft springs and dampers on surge, sway and yaw (:meth:`HullSimulator.station_keeping`)."""

    name = "station_keeping"

    def linear(self, run):
        a = next((m.added_mass(run) for m in run.forces if isinstance(m, Radiation)), None)
        return run.sim.station_keeping(a if a is not None else np.zeros((6, 6)))


class CourseKeeping(ForceModel):
    """An autopilot on yaw: ``M_z = -(I_zz + A66) (ω_a² ψ + 2 ζ_a ω_a ψ')``, ``ω_a = 2π / period_s``.

    The standard list's :class:`StationKeeping` springs (200 s) stand in for a controller that
    only stops drift; at speed the hull without a rudder is directionally unstable (the Munk
    moment of the speed terms): the C11's 6dof rung at 10 kn loses its course in a few minutes
    even in calm water (yaw e-folding in about 25 s; :meth:`HullSimulator.simulate` warns when
    ``|ψ|`` passes :data:`rollkit.dynamics.hull.COURSE_LOST_DEG`). This model is the rudder and
    autopilot that hold it: a yaw spring and damper (linear only, so the compiled loop takes it).

    Parameters
    ----------
    period_s : float
        Natural period of the yaw autopilot [s] (default 30 s, below the roll period's influence
        on the course).
    damping_ratio : float
        Fraction of the critical damping (default 0.7).
    """

    name = "course_keeping"
    linear_only = True

    def __init__(self, period_s: float = 30.0, damping_ratio: float = 0.7) -> None:
        if not (math.isfinite(period_s) and period_s > 0 and math.isfinite(damping_ratio) and damping_ratio >= 0):
            raise ValueError(f"CourseKeeping needs period_s > 0 and damping_ratio >= 0, got {period_s!r}, "
                             f"{damping_ratio!r}")
        self.period_s = float(period_s)
        self.damping_ratio = float(damping_ratio)

    def linear(self, run):
        a = next((m.added_mass(run) for m in run.forces if isinstance(m, Radiation)), None)
        izz = float(run.sim.M_rb[5, 5]) + (float(a[5, 5]) if a is not None else 0.0)
        w = 2.0 * math.pi / self.period_s
        b = np.zeros((6, 6))
        c = np.zeros((6, 6))
        c[5, 5] = izz * w * w
        b[5, 5] = 2.0 * self.damping_ratio * izz * w
        return b, c

    def __repr__(self) -> str:
        return f"CourseKeeping(period_s={self.period_s:g}, damping_ratio={self.damping_ratio:g})"


class ConstantForce(ForceModel):
    """A constant force/moment vector about G (earth axes) [N, N m]: e.g. a steady wind heeling moment.

    Parameters
    ----------
    vector : sequence of 6 floats
        ``(F_x, F_y, F_z, M_x, M_y, M_z)``; ``M_x > 0`` lifts port (the roll convention of
        :mod:`rollkit.dynamics.hull`).
    ramp : bool
        Switch it on with the wave's start-up ramp.
    name : str
    """

    def __init__(self, vector: Sequence[float], *, ramp: bool = False, name: str = "constant_force") -> None:
        f = np.asarray(vector, float).reshape(-1)
        if f.size != 6 or not np.all(np.isfinite(f)):
            raise ValueError(f"ConstantForce needs 6 finite components (Fx, Fy, Fz, Mx, My, Mz), got {vector!r}")
        if not isinstance(ramp, (bool, np.bool_)):
            raise ValueError(f"ConstantForce: ramp must be true or false, got {ramp!r}")
        if not isinstance(name, str) or not name:
            raise ValueError(f"ConstantForce: name must be a non-empty string, got {name!r}")
        self.vector = f
        self.ramp = bool(ramp)
        self.name = name

    def setup(self, run):
        self._sim = run.sim

    def force(self, t, q, v, stage):
        r = self._sim._ramp(t) if self.ramp else 1.0
        return np.broadcast_to(r * self.vector, q.shape).copy()

    def __repr__(self) -> str:
        return f"ConstantForce({list(self.vector)!r}, ramp={self.ramp})"


def standard_forces(radiation: str = "memory") -> list[ForceModel]:
    """Today's model as a list: pressure and weight, diffraction, viscous roll damping, radiation, station keeping."""
    return [HydrostaticFroudeKrylov(), Diffraction(), RollDamping(), Radiation(radiation), StationKeeping()]


#: models a force list holds at most once (a second one would count its force twice)
SINGLE_MODELS = (HydrostaticFroudeKrylov, Diffraction, RollDamping, Radiation, StationKeeping, CourseKeeping)


def check_force_list(models: Sequence[ForceModel]) -> None:
    """Refuse a list that is not force models, or that holds one of :data:`SINGLE_MODELS` twice.

    Raises
    ------
    ValueError
        Naming the model held twice (``standard_forces`` holds all but CourseKeeping).
    """
    if not all(hasattr(m, "force") and hasattr(m, "setup") for m in models):
        raise ValueError("forces: expected force models (rollkit.dynamics.forces.ForceModel)")
    for cls in SINGLE_MODELS:
        held = [m for m in models if isinstance(m, cls)]
        if len(held) > 1:
            raise ValueError(f"forces: {len(held)} {cls.__name__} models ({', '.join(repr(m) for m in held)}); a list "
                             "holds each at most once (the standard list has one of each but CourseKeeping: to change "
                             "one, e.g. n_basis, give the list in full instead of \"standard\")")


def default_forces(radiation: str = "memory", *, rung: str = "6dof", speed_m_s: float = 0.0) -> list[ForceModel]:
    """The force list a :class:`~rollkit.dynamics.hull.HullSimulator` takes when it is given none.

    :func:`standard_forces`, and on the ``6dof`` rung under way (``speed_m_s > 0``) a
    :class:`CourseKeeping` autopilot: the bare hull is directionally unstable at speed (the C11
    at 10 kn yaws 746° in 300 s of calm water), and a tank model at speed is steered or towed
    on its course. The ``3dof`` rung has no yaw, so its list is the standard one.
    """
    return forces_with_course_keeping(radiation, None, rung=rung, speed_m_s=speed_m_s)


def forces_with_course_keeping(radiation: str, course_keeping: bool | None, *, rung: str = "6dof",
                               speed_m_s: float = 0.0) -> list[ForceModel]:
    """:func:`standard_forces` with a :class:`CourseKeeping` autopilot when ``course_keeping`` is True,
    without when False, and by default (None) on the 6dof rung under way (:func:`default_forces`)."""
    if course_keeping is None:
        course_keeping = rung == "6dof" and speed_m_s > 0
    return standard_forces(radiation) + ([CourseKeeping()] if course_keeping else [])
