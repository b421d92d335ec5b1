"""The virtual towing tank, roll-decay part: synthetic roll-decay records from a hidden truth.

The lab integrates a truth richer than the analysis assumes and measures it with an imperfect
instrument (jittered sampling, sensor noise, optional quantisation and causal anti-alias
filter), reproducibly from an explicit seed. Roll about the static heel offset ``c`` obeys::

    phi'' + 2 nu phi' + alpha phi'|phi'| + beta phi'^3 + omega0^2 (phi + k3 phi^3) = 0

and the measured angle is ``c + phi``. The records carry the test plan in their attrs (seed,
initial heel, sample rate, release time) but never the truth; the truth is returned
separately, so the analysis (:mod:`rollkit.analysis.decay`) can be checked against it.

References
----------
Himeno, Y. (1981). Prediction of ship roll damping -- state of the art. Univ. of Michigan,
Dept. of Naval Architecture and Marine Engineering, Rep. 239 (equivalent linear damping).
Bogoliubov, N. N., Mitropolsky, Y. A. (1961). Asymptotic Methods in the Theory of Non-Linear
Oscillations. Gordon and Breach (Krylov--Bogoliubov averaging).
Hairer, E., Norsett, S. P., Wanner, G. (1993). Solving Ordinary Differential Equations I,
2nd ed. Springer (the DOP853 integrator).
"""

from __future__ import annotations

import dataclasses
import math
import operator
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr
from scipy import integrate, optimize, signal

from rollkit.core.io import write_csv
from rollkit.damping.models import nu_equivalent
from rollkit.core.units import annotate

__all__ = [
    "QUIET_S",
    "HOLD_RAMP_S",
    "HOLD_S",
    "PUSH_PULSE_FRACTION",
    "EXCITATIONS",
    "STRUCTURES",
    "TAIL_BEATING_KEYS",
    "RollTruth",
    "DecayTruth",
    "Instrument",
    "release_delay_s",
    "simulate_decay",
    "decay_campaign",
    "DecayCase",
    "A_REF_RAD",
    "A_END_RAD",
    "draw_decay_case",
    "random_decay_case",
    "C11_T44_S",
    "c11_decay_truths",
    "synthetic_decay_coefficients",
    "C11_OMEGA0",
    "C11_DECAY",
    "C11_INITIAL_HEELS_DEG",
    "C11_NOISE_DEG",
    "C11_EXCITATION",
    "C11_DURATION_S",
    "C11_ABORT_PERIODS",
    "c11_decay_cases",
    "write_c11_decay_set",
]

#: Quiet part before the excitation, the model at rest at its offset [s].
QUIET_S = 30.0
#: Duration of the cosine ramp of the "hold" excitation, from upright to the initial heel [s].
HOLD_RAMP_S = 8.0
#: Time the model is held at the initial heel before release [s].
HOLD_S = 6.0
#: Duration of the "push" moment pulse as a fraction of the natural period [1].
PUSH_PULSE_FRACTION = 0.1
#: Excitations :func:`simulate_decay` knows.
EXCITATIONS = ("hold", "push")
#: Damping structures: linear, + quadratic, + cubic, + both.
STRUCTURES = ("l", "lq", "lc", "lqc")
#: Keys of the ``tail_beating`` specification (``rise_s`` is optional).
TAIL_BEATING_KEYS = ("amplitude_rad", "frequency_ratio", "start_s", "rise_s")

_ODE_OPTIONS = {"method": "DOP853", "rtol": 1e-10, "atol": 1e-12}


@dataclass(frozen=True)
class RollTruth:
    """What every hidden truth of the virtual tank shares: the 1-DOF roll of DESIGN.md.

    ``phi'' + 2 nu phi' + alpha phi'|phi'| + beta phi'^3 + omega0^2 (phi + k3 phi^3) = ...``;
    :class:`DecayTruth` (calm water) and :class:`rollkit.lab.waves.WaveTruth` (regular waves)
    add their own terms.

    Parameters
    ----------
    omega0 : float
        Undamped natural roll frequency [rad/s].
    nu, alpha, beta : float
        Damping ``2 nu phi' + alpha phi'|phi'| + beta phi'^3`` [1/s, 1/rad, s/rad^2].
    k3 : float
        Cubic restoring coefficient of ``omega0^2 k3 phi^3`` [1/rad^2].
    """

    omega0: float
    nu: float
    alpha: float = 0.0
    beta: float = 0.0
    k3: float = 0.0

    def _require_finite(self, label: str, names: Sequence[str]) -> None:
        """Refuse non-finite parameters and a non-positive ``omega0`` (messages name ``label``)."""
        for name in names:
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"{label}.{name} must be finite, not {getattr(self, name)!r}")
        if self.omega0 <= 0.0:
            raise ValueError(f"{label}.omega0 must be positive [rad/s], not {self.omega0!r}")

    @property
    def natural_period_s(self) -> float:
        """Undamped linear natural period ``2 pi / omega0`` [s]."""
        return 2.0 * math.pi / self.omega0

    @property
    def structure(self) -> str:
        """Damping structure: ``"l"``, ``"lq"``, ``"lc"`` or ``"lqc"`` (nonzero alpha, beta)."""
        return "l" + ("q" if self.alpha else "") + ("c" if self.beta else "")

    def polynomial_damping(self, v: np.ndarray | float) -> np.ndarray:
        """``2 nu v + alpha v|v| + beta v^3`` [rad/s^2] at roll rate ``v`` [rad/s]."""
        v = np.asarray(v, dtype=float)
        return 2.0 * self.nu * v + self.alpha * v * np.abs(v) + self.beta * v**3

    def nu_e(self, A: np.ndarray | float) -> np.ndarray:
        """Equivalent linear damping of the polynomial at amplitude ``A`` (Himeno 1981; the paper's Eq. 4).

        ``nu_e(A) = nu + (4 / (3 pi)) omega0 alpha A + (3/8) omega0^2 beta A^2``
        (:func:`rollkit.damping.models.nu_equivalent` at the natural frequency).

        Parameters
        ----------
        A : array_like
            Roll amplitude [rad].

        Returns
        -------
        numpy.ndarray
            Equivalent linear damping [1/s], the shape of ``A``.
        """
        return np.asarray(nu_equivalent(np.asarray(A, dtype=float), self.omega0, self.nu, self.alpha, self.beta))


@dataclass(frozen=True)
class DecayTruth(RollTruth):
    """Hidden roll-decay physics of one condition.

    Parameters
    ----------
    omega0 : float
        Undamped natural roll frequency [rad/s].
    nu : float
        Linear damping coefficient [1/s].
    alpha : float
        Quadratic damping coefficient of ``alpha phi'|phi'|`` [1/rad].
    beta : float
        Cubic damping coefficient of ``beta phi'^3`` [s/rad^2].
    k3 : float
        Cubic restoring coefficient of ``omega0^2 k3 phi^3`` [1/rad^2]; negative is softening
        (``GZ ~ sin phi`` gives ``k3 = -1/6``).
    offset : float
        Static heel offset ``c`` about which the model rolls [rad].
    extra_damping : callable, optional
        Extra damping term ``f(phi')`` [rad/s^2], subtracted from the acceleration like the
        others, for hidden effects the polynomial cannot express. It is not part of
        :meth:`nu_e` nor of :attr:`structure`.
    """

    offset: float = 0.0
    extra_damping: Callable[[np.ndarray], np.ndarray] | None = None

    def __post_init__(self) -> None:
        self._require_finite("DecayTruth", ("omega0", "nu", "alpha", "beta", "k3", "offset"))

    def acceleration(self, phi: np.ndarray | float, phi_dot: np.ndarray | float) -> np.ndarray:
        """Roll acceleration of the free decay (the truth equation solved for ``phi''``).

        Parameters
        ----------
        phi : array_like
            Roll angle about the offset [rad].
        phi_dot : array_like
            Roll rate [rad/s].

        Returns
        -------
        numpy.ndarray
            ``phi''`` [rad/s^2].
        """
        phi, v = np.asarray(phi, dtype=float), np.asarray(phi_dot, dtype=float)
        damping = self.polynomial_damping(v)
        if self.extra_damping is not None:
            damping = damping + self.extra_damping(v)
        return -damping - self.omega0**2 * (phi + self.k3 * phi**3)

    def decay_time_s(self, a_start: float, a_end: float) -> float:
        """Time for the amplitude to decay from ``a_start`` to ``a_end`` by averaging.

        Integrates the Krylov--Bogoliubov amplitude equation ``dA/dt = -nu_e(A) A``
        (Bogoliubov & Mitropolsky 1961), which ignores ``extra_damping``.

        Parameters
        ----------
        a_start, a_end : float
            Start and end amplitudes [rad], ``a_start >= a_end > 0``.

        Returns
        -------
        float
            Decay time [s].
        """
        if not a_start >= a_end > 0.0:
            raise ValueError(f"need a_start >= a_end > 0 [rad], got {a_start!r} and {a_end!r}")
        value, _ = integrate.quad(lambda a: 1.0 / (a * float(self.nu_e(a))), a_end, a_start)
        return value


@dataclass(frozen=True)
class Instrument:
    """Roll sensor and data acquisition of the virtual tank.

    Parameters
    ----------
    sample_rate_hz : float
        Nominal sample rate ``fs`` [Hz].
    noise_std_rad : float
        Standard deviation of the Gaussian white sensor noise [rad].
    jitter_fraction : float
        Sampling-time jitter: ``t_k = (k + jitter_fraction U(-0.5, 0.5)) / fs`` [1], in
        ``[0, 1)`` so the times stay strictly increasing; the first sample is the trigger at 0.
    quantum_rad : float
        Quantisation step of the recorded angle [rad]; 0 disables it.
    causal_filter_hz : float, optional
        Cutoff of a causal Butterworth anti-alias filter applied to the continuous signal
        before sampling [Hz]; None disables it.
    filter_order : int
        Order of that Butterworth filter.
    """

    sample_rate_hz: float = 10.0
    noise_std_rad: float = 0.0005
    jitter_fraction: float = 0.02
    quantum_rad: float = 0.0
    causal_filter_hz: float | None = None
    filter_order: int = 4

    def __post_init__(self) -> None:
        if not self.sample_rate_hz > 0.0:
            raise ValueError(f"Instrument.sample_rate_hz must be positive [Hz], not {self.sample_rate_hz!r}")
        if not self.noise_std_rad >= 0.0:
            raise ValueError(f"Instrument.noise_std_rad must be >= 0 [rad], not {self.noise_std_rad!r}")
        if not 0.0 <= self.jitter_fraction < 1.0:
            raise ValueError(f"Instrument.jitter_fraction must be in [0, 1), not {self.jitter_fraction!r}")
        if not self.quantum_rad >= 0.0:
            raise ValueError(f"Instrument.quantum_rad must be >= 0 [rad], not {self.quantum_rad!r}")
        if self.causal_filter_hz is not None and not self.causal_filter_hz > 0.0:
            raise ValueError(f"Instrument.causal_filter_hz must be positive [Hz] or None, "
                             f"not {self.causal_filter_hz!r}")
        if operator.index(self.filter_order) < 1:
            raise ValueError(f"Instrument.filter_order must be a positive integer, not {self.filter_order!r}")

    @property
    def fine_rate_hz(self) -> float:
        """Rate of the internal grid the causal filter runs on [Hz].

        At least 20 points per cutoff period and 10 times the sample rate.
        """
        return max(20.0 * (self.causal_filter_hz or 0.0), 10.0 * self.sample_rate_hz)

    def anti_alias_sos(self) -> np.ndarray | None:
        """Second-order sections of the causal Butterworth filter at :attr:`fine_rate_hz`.

        Returns
        -------
        numpy.ndarray or None
            ``sos`` array for :func:`scipy.signal.sosfilt`, or None without a filter.
        """
        if self.causal_filter_hz is None:
            return None
        return signal.butter(self.filter_order, self.causal_filter_hz, fs=self.fine_rate_hz, output="sos")

    def sample_times(self, duration_s: float, rng: np.random.Generator) -> np.ndarray:
        """Jittered sample times of a record of ``duration_s``, all in ``[0, duration_s)`` [s].

        Parameters
        ----------
        duration_s : float
            Record length [s].
        rng : numpy.random.Generator
            Source of the jitter.

        Returns
        -------
        numpy.ndarray
            Strictly increasing times [s], the first exactly 0.
        """
        n = int(math.floor(duration_s * self.sample_rate_hz))
        u = rng.uniform(-0.5, 0.5, n)
        u[0] = 0.0
        return (np.arange(n) + self.jitter_fraction * u) / self.sample_rate_hz

    def measure(self, angle: Callable[[np.ndarray], np.ndarray], duration_s: float,
                rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        """Record a continuous roll angle: filter, sample at jittered times, add noise, quantise.

        Parameters
        ----------
        angle : callable
            Vectorised true angle ``angle(t)`` [rad] for ``t`` in ``[0, duration_s]`` [s];
            it must be at rest at ``t = 0`` (the filter starts in its steady state there).
        duration_s : float
            Record length [s].
        rng : numpy.random.Generator
            Source of the jitter, then of the noise.

        Returns
        -------
        time, roll : numpy.ndarray
            Sample times [s] and recorded angle [rad].
        """
        time = self.sample_times(duration_s, rng)
        sos = self.anti_alias_sos()
        if sos is None:
            clean = angle(time)
        else:
            fine = np.arange(int(math.ceil(duration_s * self.fine_rate_hz)) + 1) / self.fine_rate_hz
            raw = angle(fine)
            filtered, _ = signal.sosfilt(sos, raw, zi=signal.sosfilt_zi(sos) * raw[0])
            clean = np.interp(time, fine, filtered)
        roll = clean + self.noise_std_rad * rng.standard_normal(time.size)
        if self.quantum_rad > 0.0:
            roll = self.quantum_rad * np.round(roll / self.quantum_rad)
        return time, roll


def _integrate(truth: DecayTruth, t0: float, t1: float, y0: Sequence[float],
               moment: Callable[[float], float] | None = None,
               events: Callable | None = None) -> integrate.OdeResult:
    """Integrate the truth equation (plus an external moment per unit inertia) with DOP853."""
    def rhs(t: float, y: np.ndarray) -> list[float]:
        acc = float(truth.acceleration(y[0], y[1]))
        return [y[1], acc + (moment(t) if moment is not None else 0.0)]

    return integrate.solve_ivp(rhs, (t0, t1), y0, dense_output=True, events=events, **_ODE_OPTIONS)


def _piecewise(edges: Sequence[float], pieces: Sequence[Callable]) -> Callable[[np.ndarray], np.ndarray]:
    """Vectorised function equal to ``pieces[i]`` on ``[edges[i], edges[i+1])`` and 0 before."""
    def f(t: np.ndarray) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        out = np.zeros_like(t)
        index = np.searchsorted(edges, t, side="right") - 1
        for i, piece in enumerate(pieces):
            mask = index == i
            if mask.any():
                out[mask] = piece(t[mask])
        return out

    return f


def release_delay_s(truth: DecayTruth, excitation: str) -> float:
    """Time from the start of the excitation to the release into free decay [s].

    Parameters
    ----------
    truth : DecayTruth
        The condition (the push pulse lasts a fixed fraction of its natural period).
    excitation : {"hold", "push"}
        Excitation of :func:`simulate_decay`.

    Returns
    -------
    float
        ``HOLD_RAMP_S + HOLD_S`` for "hold", ``PUSH_PULSE_FRACTION`` natural periods for "push".
    """
    if excitation == "hold":
        return HOLD_RAMP_S + HOLD_S
    if excitation == "push":
        return PUSH_PULSE_FRACTION * truth.natural_period_s
    raise ValueError(f"excitation must be one of {EXCITATIONS}, not {excitation!r}")


def _hold_motion(truth: DecayTruth, phi0: float, t0: float, t_end: float) -> Callable:
    """Cosine ramp to ``phi0``, hold, release at rest, free decay (roll about the offset)."""
    t_release = t0 + release_delay_s(truth, "hold")
    free = _integrate(truth, t_release, t_end, [phi0, 0.0])

    def ramp(t: np.ndarray) -> np.ndarray:
        return 0.5 * phi0 * (1.0 - np.cos(np.pi * (t - t0) / HOLD_RAMP_S))

    def hold(t: np.ndarray) -> np.ndarray:
        return np.full_like(t, phi0)

    return _piecewise([t0, t0 + HOLD_RAMP_S, t_release], [ramp, hold, lambda t: free.sol(t)[0]])


def _push_motion(truth: DecayTruth, phi0: float, t0: float, t_end: float) -> Callable:
    """Half-sine moment pulse from rest, scaled so the first extremum is exactly ``phi0``."""
    tau = release_delay_s(truth, "push")

    def pulse(p: float) -> integrate.OdeResult:
        return _integrate(truth, t0, t0 + tau, [0.0, 0.0], moment=lambda t: p * math.sin(math.pi * (t - t0) / tau))

    def turning_point(t: float, y: np.ndarray) -> float:
        return y[1]

    turning_point.terminal = True
    turning_point.direction = -math.copysign(1.0, phi0)

    def escape(t: float, y: np.ndarray) -> float:  # far past the target: capsizing, stop
        return abs(y[0]) - 3.0 * abs(phi0)

    escape.terminal = True

    def first_extremum_ratio(p: float) -> float:
        free = _integrate(truth, t0 + tau, t_end, pulse(p).y[:, -1], events=[turning_point, escape])
        if free.y_events[1].size:
            return 2.0  # overshoot
        if free.y_events[0].size == 0:
            raise ValueError("push excitation: no roll extremum before the end of the record")
        return free.y_events[0][0, 0] / phi0 - 1.0

    impulse = phi0 * truth.omega0  # linear, undamped: first extremum = impulse / omega0
    p_linear = impulse * math.pi / (2.0 * tau)
    p = optimize.brentq(first_extremum_ratio, 0.5 * p_linear, 2.0 * p_linear, xtol=1e-14, rtol=1e-12)
    forced = pulse(p)
    free = _integrate(truth, t0 + tau, t_end, forced.y[:, -1])
    return _piecewise([t0, t0 + tau], [lambda t: forced.sol(t)[0], lambda t: free.sol(t)[0]])


def _tail_beat(spec: Mapping[str, float] | None, omega0: float) -> Callable[[np.ndarray], np.ndarray]:
    """Slowly growing sinusoid ``a g(t) sin(r omega0 (t - t_s))`` after ``t_s``; ``g`` a cosine ramp."""
    if spec is None:
        return np.zeros_like
    unknown = set(spec) - set(TAIL_BEATING_KEYS)
    missing = set(TAIL_BEATING_KEYS[:3]) - set(spec)
    if unknown or missing:
        raise ValueError(f"tail_beating needs keys {TAIL_BEATING_KEYS[:3]} (and optionally 'rise_s'); "
                         f"missing {sorted(missing)}, unknown {sorted(unknown)}")
    amplitude, ratio, start = spec["amplitude_rad"], spec["frequency_ratio"], spec["start_s"]
    rise = spec.get("rise_s", 10.0 * 2.0 * math.pi / (ratio * omega0))

    def beat(t: np.ndarray) -> np.ndarray:
        s = np.clip((t - start) / rise, 0.0, 1.0)
        return amplitude * 0.5 * (1.0 - np.cos(np.pi * s)) * np.sin(ratio * omega0 * (t - start))

    return beat


def simulate_decay(truth: DecayTruth, phi0: float, *, duration_s: float, instrument: Instrument, seed: int,
                   quiet_s: float = QUIET_S, excitation: str = "hold", abort_at_s: float | None = None,
                   tail_beating: Mapping[str, float] | None = None) -> xr.Dataset:
    """Run one roll-decay test in the virtual tank.

    The record starts with ``quiet_s`` of the model at rest at the offset, then the excitation,
    then the free decay, integrated with DOP853 (rtol 1e-10, atol 1e-12, dense output):

    - ``"hold"``: cosine ramp from upright to ``phi0`` over :data:`HOLD_RAMP_S`, held for
      :data:`HOLD_S`, released at rest;
    - ``"push"``: a half-sine moment pulse of :data:`PUSH_PULSE_FRACTION` natural periods from
      rest, scaled (root-finding on the truth) so that the first extremum is ``phi0``;
      the release is the end of the pulse.

    Parameters
    ----------
    truth : DecayTruth
        Hidden physics.
    phi0 : float
        Initial heel (hold) or first extremum (push) about the offset [rad], nonzero.
    duration_s : float
        Record length [s], longer than the release time.
    instrument : Instrument
        Sensor and acquisition.
    seed : int
        Seed of :func:`numpy.random.default_rng` for the jitter and the noise.
    quiet_s : float
        Quiet part before the excitation [s].
    excitation : {"hold", "push"}
        How the decay is started.
    abort_at_s : float, optional
        Record time at which the run is aborted [s], after the release; the record is the
        unaborted one cut there.
    tail_beating : dict, optional
        ``{"amplitude_rad", "frequency_ratio", "start_s"[, "rise_s"]}``: a motion
        ``a g(t) sin(r omega0 (t - start_s))`` added after ``start_s``, with ``g`` a cosine
        ramp from 0 to 1 over ``rise_s`` (default 10 beat periods) -- e.g. a tank-wall
        reflection that corrupts the tail.

    Returns
    -------
    xarray.Dataset
        Coordinate ``time`` [s], variable ``roll`` [rad] (offset included); attrs
        ``synthetic``, ``generator``, ``seed``, ``excitation``, ``initial_heel_deg``,
        ``sample_rate_hz``, ``t_release_s``, ``aborted`` -- never the truth parameters.
    """
    seed = operator.index(seed)
    if not phi0 or not math.isfinite(phi0):
        raise ValueError(f"phi0 must be a finite nonzero angle [rad], not {phi0!r}")
    if not quiet_s >= 0.0:
        raise ValueError(f"quiet_s must be >= 0 [s], not {quiet_s!r}")
    t_release = quiet_s + release_delay_s(truth, excitation)
    if not duration_s > t_release:
        raise ValueError(f"duration_s = {duration_s!r} s ends before the release at {t_release:g} s")
    if abort_at_s is not None and not t_release < abort_at_s < duration_s:
        raise ValueError(f"abort_at_s = {abort_at_s!r} s must lie between the release at {t_release:g} s "
                         f"and the end at {duration_s:g} s")
    start_motion = _hold_motion if excitation == "hold" else _push_motion
    motion = start_motion(truth, phi0, quiet_s, duration_s)
    beat = _tail_beat(tail_beating, truth.omega0)
    time, roll = instrument.measure(lambda t: truth.offset + motion(t) + beat(t), duration_s,
                                    np.random.default_rng(seed))
    if abort_at_s is not None:
        keep = time <= abort_at_s
        time, roll = time[keep], roll[keep]
    attrs = {"synthetic": 1, "generator": "rollkit.lab.simulate_decay", "seed": seed,
             "excitation": excitation, "initial_heel_deg": round(math.degrees(phi0), 9),
             "sample_rate_hz": float(instrument.sample_rate_hz), "t_release_s": round(t_release, 9),
             "aborted": int(abort_at_s is not None)}
    return annotate(xr.Dataset({"roll": ("time", roll)}, coords={"time": time}, attrs=attrs))


def _child_seeds(seed: int, n: int) -> list[int]:
    """``n`` independent 32-bit seeds derived from ``seed`` by :class:`numpy.random.SeedSequence`."""
    return [int(child.generate_state(1)[0]) for child in np.random.SeedSequence(seed).spawn(n)]


def decay_campaign(truth: DecayTruth, initial_heels_rad: Sequence[float], *, instrument: Instrument,
                   seed: int, duration_s: float, abort_last_at_s: float | None = None,
                   speed_kn: float | None = None, **kw) -> list[xr.Dataset]:
    """Several decay runs of one condition from different initial heels.

    Parameters
    ----------
    truth : DecayTruth
        Hidden physics of the condition.
    initial_heels_rad : sequence of float
        Initial heel of each run [rad].
    instrument : Instrument
        Sensor and acquisition.
    seed : int
        Campaign seed; run ``i`` uses the ``i``-th child of ``numpy.random.SeedSequence(seed)``
        (its 32-bit state, stored as the run's ``seed`` attr, reproduces it alone).
    duration_s : float
        Length of each record [s].
    abort_last_at_s : float, optional
        Record time at which the last run is aborted [s].
    speed_kn : float, optional
        Forward speed [kn], stored in the attrs.
    **kw
        Passed to :func:`simulate_decay` (``quiet_s``, ``excitation``, ``tail_beating``).

    Returns
    -------
    list of xarray.Dataset
        One record per heel; attrs as :func:`simulate_decay` plus ``run`` (1-based),
        ``campaign_seed`` and, if given, ``speed_kn``.
    """
    heels = list(initial_heels_rad)
    records = []
    for run, (phi0, run_seed) in enumerate(zip(heels, _child_seeds(seed, len(heels))), start=1):
        abort = abort_last_at_s if run == len(heels) else None
        ds = simulate_decay(truth, phi0, duration_s=duration_s, instrument=instrument, seed=run_seed,
                            abort_at_s=abort, **kw)
        ds.attrs.update(run=run, campaign_seed=operator.index(seed))
        if speed_kn is not None:
            ds.attrs["speed_kn"] = float(speed_kn)
        records.append(ds)
    return records


@dataclass(frozen=True)
class DecayCase:
    """A decay campaign: the hidden truth and the test plan that measures it.

    Parameters
    ----------
    truth : DecayTruth
        Hidden physics.
    instrument : Instrument
        Sensor and acquisition.
    initial_heels_rad : tuple of float
        Initial heel of each run [rad].
    duration_s : float
        Record length [s].
    seed : int
        Campaign seed.
    excitation : {"hold", "push"}
        How each decay is started.
    abort_last_at_s : float, optional
        Record time at which the last run is aborted [s].
    speed_kn : float, optional
        Forward speed [kn].
    quiet_s : float
        Quiet part before each excitation [s].
    """

    truth: DecayTruth
    instrument: Instrument
    initial_heels_rad: tuple[float, ...]
    duration_s: float
    seed: int
    excitation: str = "hold"
    abort_last_at_s: float | None = None
    speed_kn: float | None = None
    quiet_s: float = QUIET_S

    @property
    def t_release_s(self) -> float:
        """Release time of every run [s]."""
        return self.quiet_s + release_delay_s(self.truth, self.excitation)

    def records(self) -> list[xr.Dataset]:
        """Run the campaign (see :func:`decay_campaign`).

        Returns
        -------
        list of xarray.Dataset
            One record per initial heel.
        """
        return decay_campaign(self.truth, self.initial_heels_rad, instrument=self.instrument, seed=self.seed,
                              duration_s=self.duration_s, abort_last_at_s=self.abort_last_at_s,
                              speed_kn=self.speed_kn, excitation=self.excitation,
                              quiet_s=self.quiet_s)


#: Reference amplitude at which the share of each nonlinear term in nu_e is drawn [rad].
A_REF_RAD = 0.25
#: Amplitude the random cases' records decay to [rad].
A_END_RAD = 0.04


def draw_decay_case(seed: int, structure: str | None = None) -> DecayCase:
    """Draw a hidden-effect decay case from a seed (the lab's stated envelope).

    Every quantity is drawn from ``numpy.random.default_rng`` of a child of ``seed``
    (uniform unless said otherwise):

    - damping structure: one of "l", "lq", "lc", "lqc" (always drawn; ``structure``
      overrides it, so a given seed keeps its other draws);
    - ``omega0`` in [0.25, 0.9] rad/s; ``nu = zeta omega0`` with ``zeta`` in [0.01, 0.04];
    - each nonlinear term present contributes ``r nu`` to ``nu_e`` at ``A = 0.25`` rad with
      ``r`` in [0.6, 1.5], drawn separately for alpha and beta;
    - ``k3 = 0`` with probability 1/3, else ``|k3|`` in [0.2, 0.6] [1/rad^2] of random sign;
    - offset in [-0.03, 0.03] rad;
    - instrument: sample rate in [8, 25] Hz, noise std in [0.0001, 0.0008] rad, jitter 0.02;
    - 3 runs, initial heels in [0.22, 0.32] rad each, excitation "hold" or "push";
    - record length: release plus the averaging-method time for the largest heel to decay to
      0.04 rad, at least 12 and at most 150 natural periods; the third run aborted 5--8
      natural periods after release (at most 80 % of the decay).

    Parameters
    ----------
    seed : int
        Seed of the case.
    structure : {"l", "lq", "lc", "lqc"}, optional
        Force the damping structure.

    Returns
    -------
    DecayCase
        Truth and test plan.
    """
    if structure is not None and structure not in STRUCTURES:
        raise ValueError(f"structure must be one of {STRUCTURES}, not {structure!r}")
    draw_seed, run_seed = _child_seeds(seed, 2)
    rng = np.random.default_rng(draw_seed)
    drawn = str(rng.choice(STRUCTURES))
    structure = structure or drawn
    omega0 = rng.uniform(0.25, 0.9)
    nu = rng.uniform(0.01, 0.04) * omega0
    r_alpha, r_beta = rng.uniform(0.6, 1.5, 2)
    alpha = r_alpha * nu * 3.0 * math.pi / (4.0 * omega0 * A_REF_RAD) if "q" in structure else 0.0
    beta = r_beta * nu * 8.0 / (3.0 * omega0**2 * A_REF_RAD**2) if "c" in structure else 0.0
    k3 = 0.0 if rng.uniform() < 1.0 / 3.0 else rng.choice([-1.0, 1.0]) * rng.uniform(0.2, 0.6)
    truth = DecayTruth(omega0=omega0, nu=nu, alpha=alpha, beta=beta, k3=float(k3),
                       offset=rng.uniform(-0.03, 0.03))
    instrument = Instrument(sample_rate_hz=rng.uniform(8.0, 25.0), noise_std_rad=rng.uniform(1e-4, 8e-4),
                            jitter_fraction=0.02)
    heels = tuple(float(h) for h in rng.uniform(0.22, 0.32, 3))
    excitation = str(rng.choice(EXCITATIONS))
    period = truth.natural_period_s
    t_release = QUIET_S + release_delay_s(truth, excitation)
    decay = min(max(truth.decay_time_s(max(heels), A_END_RAD), 12.0 * period), 150.0 * period)
    abort_periods = min(rng.uniform(5.0, 8.0), 0.8 * decay / period)
    return DecayCase(truth=truth, instrument=instrument, initial_heels_rad=heels,
                     duration_s=t_release + decay, seed=run_seed, excitation=excitation,
                     abort_last_at_s=t_release + abort_periods * period)


def random_decay_case(seed: int, structure: str | None = None) -> tuple[DecayTruth, list[xr.Dataset]]:
    """Draw a hidden-effect decay case (see :func:`draw_decay_case`) and run it.

    Parameters
    ----------
    seed : int
        Seed of the case.
    structure : {"l", "lq", "lc", "lqc"}, optional
        Force the damping structure.

    Returns
    -------
    truth : DecayTruth
        The hidden truth.
    records : list of xarray.Dataset
        Three records, the third aborted.
    """
    case = draw_decay_case(seed, structure)
    return case.truth, case.records()


#: C11 natural roll period, linearised in waves (the paper's Table 1) [s].
C11_T44_S = 22.78
#: C11 natural roll frequency [rad/s].
C11_OMEGA0 = 2.0 * math.pi / C11_T44_S
#: Hidden C11 decay truths by forward speed [kn]: nu_e(A) spans about 0.004--0.016 1/s over
#: A = 0.05--0.25 rad (the paper's Fig. 2); forward speed adds (linear) lift damping; softening
#: restoring and a 0.3 deg static heel are our choices.
C11_DECAY: dict[float, DecayTruth] = {
    0.0: DecayTruth(omega0=C11_OMEGA0, nu=0.0022, alpha=0.29, beta=2.2, k3=-0.15, offset=math.radians(0.3)),
    8.0: DecayTruth(omega0=C11_OMEGA0, nu=0.0035, alpha=0.27, beta=2.2, k3=-0.15, offset=math.radians(0.3)),
}
#: Initial heels of the three runs per speed [deg]; the third (aborted) run is the largest.
C11_INITIAL_HEELS_DEG: dict[float, tuple[float, ...]] = {0.0: (15.0, 17.5, 20.0), 8.0: (14.0, 16.5, 19.5)}
#: Sensor noise per speed [deg]; the runs at speed are slightly noisier.
C11_NOISE_DEG: dict[float, float] = {0.0: 0.03, 8.0: 0.04}
#: Excitation per speed (held and released at rest; pushed from the carriage at speed).
C11_EXCITATION: dict[float, str] = {0.0: "hold", 8.0: "push"}
#: Record length (full scale) [s] and natural periods after release at which run 3 is aborted.
C11_DURATION_S = 500.0
C11_ABORT_PERIODS = 6.0


def c11_decay_truths(period_s: float = C11_T44_S) -> dict[float, DecayTruth]:
    """The hidden C11 decay truths at another natural period, with the same damping curve ``ν_e(A)``.

    :data:`C11_DECAY` is at T44 = 22.78 s. A ship with another calm-water roll period (another
    k_xx) gets ``ω0' = 2π / period_s`` and the quadratic and cubic coefficients rescaled so that
    the equivalent linear damping ``ν_e(A) = ν + (4/3π) ω0 α A + (3/8) ω0² β A²`` — what Fig. 2
    shows — is unchanged: ``α' = α ω0/ω0'``, ``β' = β (ω0/ω0')²``. ``period_s = C11_T44_S`` gives
    :data:`C11_DECAY` itself.
    """
    if not (math.isfinite(period_s) and 5.0 <= period_s <= 60.0):
        raise ValueError(f"period_s must lie in [5, 60] s, got {period_s!r}")
    if period_s == C11_T44_S:
        return dict(C11_DECAY)
    w = 2.0 * math.pi / float(period_s)
    return {speed: dataclasses.replace(t, omega0=w, alpha=t.alpha * t.omega0 / w, beta=t.beta * (t.omega0 / w) ** 2)
            for speed, t in C11_DECAY.items()}


def c11_decay_cases(seed: int = 2024, period_s: float = C11_T44_S) -> dict[float, DecayCase]:
    """The C11 decay campaigns at 0 and 8 kn (full scale, 10 Hz, three runs, the third aborted).

    Parameters
    ----------
    seed : int
        Seed of the set; each speed gets its own child seed.
    period_s : float
        Natural roll period of the truths [s] (:func:`c11_decay_truths`; default Table 1's
        T44, the committed set).

    Returns
    -------
    dict of float to DecayCase
        Campaign by forward speed [kn].
    """
    cases = {}
    truths = c11_decay_truths(period_s)
    for (speed, truth), case_seed in zip(truths.items(), _child_seeds(seed, len(truths))):
        excitation = C11_EXCITATION[speed]
        t_release = QUIET_S + release_delay_s(truth, excitation)
        cases[speed] = DecayCase(
            truth=truth,
            instrument=Instrument(sample_rate_hz=10.0, noise_std_rad=math.radians(C11_NOISE_DEG[speed])),
            initial_heels_rad=tuple(math.radians(h) for h in C11_INITIAL_HEELS_DEG[speed]),
            duration_s=C11_DURATION_S, seed=case_seed, excitation=excitation,
            abort_last_at_s=t_release + C11_ABORT_PERIODS * truth.natural_period_s, speed_kn=speed)
    return cases


def write_c11_decay_set(directory: str | Path, seed: int = 2024, period_s: float = C11_T44_S) -> list[Path]:
    """Write the synthetic C11 decay records ``c11_<speed>kn_run<i>.csv`` into ``directory``.

    Parameters
    ----------
    directory : path-like
        Output directory (created if needed).
    seed : int
        Seed of the set (see :func:`c11_decay_cases`).
    period_s : float
        Natural roll period of the truths [s] (:func:`c11_decay_truths`).

    Returns
    -------
    list of pathlib.Path
        The written files, by speed then run.
    """
    directory = Path(directory)
    paths = []
    for speed, case in c11_decay_cases(seed, period_s).items():
        for ds in case.records():
            paths.append(write_csv(ds, directory / f"c11_{speed:g}kn_run{ds.attrs['run']}.csv"))
    return paths


def synthetic_decay_coefficients(ship, radiation_model, *, seed: int = 2024) -> dict[str, float]:
    """Decay-damping coefficients of a ship from synthetic decays at its own calm roll period.

    The committed decay records (``data/c11/decay``, SYNTHETIC) are at T44 = 22.78 s, the
    committed ship's period; a ship inferred with another k_xx rolls with another period, so its
    decays are regenerated there — :func:`c11_decay_cases` at the gz rung's
    calm period of that ship, the same damping curve ``ν_e(A)`` (Fig. 2's span kept), the 0 kn
    set — and fitted as notebook 01 fits the committed ones (:func:`rollkit.analysis.decay.fit_decay`,
    linear + quadratic + cubic). Returns the ``coefficients`` of the ``decay`` damping
    (:func:`rollkit.analysis.table2.decay_coefficients`).
    """
    from rollkit.analysis.decay import fit_decay
    from rollkit.analysis.table2 import decay_coefficients
    from rollkit.dynamics.hull import GZSimulator

    omega = GZSimulator(ship, radiation_model=radiation_model).roll_frequency(None)
    case = c11_decay_cases(seed, period_s=2.0 * math.pi / omega)[0.0]
    return decay_coefficients(fit_decay(case.records(), ode=False))
