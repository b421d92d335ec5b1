"""The diagnosis loop on the hull: what the simulation gets wrong, which cause explains it, and the gain.

Given the ship file, calm-water decay records and runs in regular waves (roll and the wave at
the roll axis), :func:`diagnose_hull`

1. builds the **baseline** on the rung asked for (default ``gz``,
   :class:`rollkit.dynamics.hull.GZSimulator`, Smith effect on; or ``3dof``/``6dof``): the
   viscous roll damping fitted to the decay records less the rung's own free-decay damping
   (``decay``, :func:`rollkit.dynamics.ladder.decay_roll_damping`) or Ikeda's (``ikeda``), every
   run started from its record's first sample in the wave its probe measured (height and phase
   from :func:`rollkit.core.signals.wave_parameters`, length from the test plan);
2. reduces every record to **observables** with one function for measurement and simulation
   alike: per run the steady amplitude, the phase to the wave, the mean heel and the onset time
   (:func:`rollkit.core.signals.steady_state`), and on a 3dof/6dof baseline the heave and pitch
   amplitudes at the encounter frequency when the runs have them; per decay the mean offset, the
   period and the logarithmic decrement early and late in the record (from its extrema);
3. scores them in one **Gaussian likelihood**: each observable's standard deviation is
   ``sqrt(σ_record² + σ_model²)`` — ``σ_record`` estimated from the record itself (scatter of the
   extrema, the steady-state fit's standard errors), ``σ_model`` a model-tolerance floor per kind
   of observable calibrated on synthetic no-effect campaigns (:data:`FLOORS`) with a relative
   part fixed by design (:data:`RELATIVE_FLOORS`); decays and runs enter the same sum, each with
   its own noise (the onset is reported and enters the gain, not the likelihood). A roll
   sensor's **zero offset** moves every mean heel and decay offset alike: it is a nuisance,
   profiled out of every model's χ² with a Gaussian prior (:func:`roll_offset`,
   :data:`OFFSET_PRIOR_RAD`), so an offset is not a model failure while a static heel of the
   ship — larger, and changing in waves with the restoring — is still one;
4. fits every **candidate cause** (:data:`CANDIDATES`, one parameter each, or none for a rung
   too low) by batched simulation on the ``gz`` rung on a grid and a parabolic refinement; on a
   3dof/6dof baseline each gz prediction is carried to that rung's level
   (:class:`RungMapping`). Its evidence is ``score = 2 Δlog L − k ln n`` (the BIC difference
   against the baseline, ``k`` fitted parameters, ``n`` observables); a cause is named when its
   score passes :data:`EVIDENCE_THRESHOLD`, which is calibrated so that at most 5 % of no-effect
   campaigns name one (``scripts/calibrate_hull_diagnosis.py``). When the best cause still
   leaves the noise model rejected, it is paired with each other candidate (``"a+b"``);
5. confirms the named cause on the 3dof/6dof rung asked for when a ship file can carry it
   there (:data:`RUNG_HOOKS`: KG, k_xx and a transverse G as a ship with them, the damping, a
   sensor delay; a pair found on gz must still beat its better half there), or says in one
   line that it was confirmed on gz and why;
6. answers ``unexplained`` when the best model's χ² is inconsistent with the noise model
   (p < :data:`UNEXPLAINED_P` for ``n − k`` degrees of freedom, calibrated on the no-effect
   campaigns), and says which observables remain off;
7. measures the **gain** of a named cause run by run with leave-one-out: the cause's parameter
   is refitted without run *j* and run *j* simulated with it; ``ratio`` = baseline RMS /
   extended RMS of the steady amplitude, with the onset and phase RMS ratios beside it (a ratio
   below 1 is a loss, flagged). ``none`` and ``unexplained`` have no gain; the best candidate
   that was not named is reported instead.
"""

from __future__ import annotations

import dataclasses
import math
import time as _time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
import xarray as xr
from scipy import stats

from rollkit.analysis.branches import LARGE_ROLL0_RAD, SMALL_ROLL0_RAD, branches_differ
from rollkit.core.signals import find_extrema, steady_state, wave_parameters
from rollkit.damping.roll import ViscousRollDamping, ikeda_viscous_components, table_roll_damping
from rollkit.dynamics.hull import GZSimulator, HullSimulator, RegularWave
from rollkit.dynamics.restoring import RestoringChange
from rollkit.hydrodynamics.retardation import RadiationModel
from rollkit.ship import Ship

__all__ = ["CANDIDATES", "EVIDENCE_THRESHOLD", "FLOORS", "UNEXPLAINED_P", "HullDiagnosis", "Observations",
           "observe", "diagnose_hull", "amplitude_runs"]

#: Candidate causes: name -> (parameter, unit, grid). ``rung`` has no parameter.
CANDIDATES: dict[str, tuple[str | None, str, np.ndarray]] = {
    "damping_large_amplitude": ("growth", "1", np.array([-0.8, -0.5, -0.25, 0.0, 0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0])),
    "bilge_keel": ("effectiveness", "1", np.array([0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0])),
    "kg": ("kg_m", "m", np.linspace(-0.4, 0.4, 17)),
    "static_heel": ("heel_arm_m", "m", np.linspace(-0.2, 0.2, 17)),
    "gm_modulation": ("modulation", "1", np.array([-0.6, -0.4, -0.2, 0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.3, 1.6, 2.0])),
    "mean_gm_shift": ("mean_shift", "1", np.array([-4.0, -3.0, -2.5, -2.0, -1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0])),
    "gz_shape": ("hardening", "1", np.array([-1.2, -1.0, -0.8, -0.6, -0.4, -0.2, 0.0, 0.2, 0.4, 0.8])),
    # a roll sensor lags the motion (delay >= 0): a roll channel that leads the wave is not a
    # sensor delay (a probe ahead of G, a late wave channel: not on the menu)
    "sensor_delay": ("delay_s", "s", np.round(np.arange(0.0, 3.0001, 0.2), 3)),
    # k_xx from 0.8 to 1.8 times the ship file's (the C11's 9.10 m = 0.23 B to 16.4 m = 0.41 B):
    # 2.5 % steps to +30 %, 5 % beyond
    "kxx": ("kxx_rel", "1", np.round(np.r_[np.arange(-0.2, 0.3001, 0.025), np.arange(0.35, 0.8001, 0.05)], 4)),
    # the hull's form (rollkit.geometry.transforms): the flare above the calm waterline scaled by
    # f (1: the ship file's hull), the bilge fuller (s > 0) or slacker (s < 0) at the same
    # displacement and upright GM
    "flare": ("flare_factor", "1", np.array([0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5])),
    "bilge": ("bilge_fullness", "1", np.array([-0.6, -0.4, -0.2, 0.0, 0.2, 0.4, 0.6])),
    "rung": (None, "", np.array([0.0])),
}
#: Candidates a 3dof/6dof rung can simulate itself (a ship file with that KG, k_xx, transverse G
#: or hull form; a damping; a delay of the sensor). The others change the gz rung's GZ tables only.
RUNG_HOOKS = ("damping_large_amplitude", "bilge_keel", "kg", "static_heel", "sensor_delay", "kxx", "flare", "bilge")
#: Observables a roll-sensor zero offset moves (the nuisance offset is profiled over them).
OFFSET_KINDS = ("mean", "decay_offset")
#: Standard deviation of the prior on the roll-sensor zero offset [rad] (a few tenths of a degree:
#: a common zero of a gyro or inclinometer; a larger common mean heel is taken as a heel).
OFFSET_PRIOR_RAD = math.radians(0.25)
#: Model-tolerance floors σ_model per kind of observable (calibrated on no-effect campaigns,
#: ``scripts/calibrate_hull_diagnosis.py``): amplitude [rad] and relative, phase [rad], mean
#: [rad], decay offset [rad], period [s] and relative, log decrement [1] and relative.
#: Calibrated on 100 no-effect C11 campaigns with roll-sensor offsets (seeds 5000-5099,
#: 2026-12-22, the offset profiled out): the decay observables' floors came out below their
#: record noise (the 1e-6 and 1e-4 are the script's lower bounds: the decays' re-simulation is
#: within the scatter of their own extrema).
FLOORS = {"amplitude": 0.0008727, "amplitude_rel": 0.1073, "phase": 0.1475, "mean": 1e-06,
          "decay_offset": 1e-06, "decay_period": 1e-06, "decay_decrement": 1e-06,
          "decay_period_rel": 1e-04, "decay_decrement_rel": 1e-04,
          # heave and pitch of runs (3dof/6dof baselines only): fixed by design, not calibrated
          # (0.01 m, 0.02 deg absolute; 10 % relative in RELATIVE_FLOORS)
          "heave_amplitude": 0.01, "pitch_amplitude": 3.491e-04}
#: Score a cause needs to be named (calibrated: the smallest whole score with at most 5 % of the
#: 100 no-effect calibration campaigns above it — five of 100; their best scores' 95th
#: percentile is 12.1). Re-run with the menu of flare, bilge, k_xx to +80 % and the GZ modulation
#: to +2.0 (same seeds, 2026-12-22, 6 021 s on 2 loaded cores): the same floors, the same 13
#: (95th percentile 12.14, five of 100 above it).
EVIDENCE_THRESHOLD = 13.0
#: Below this p-value of the best model's χ² the answer is ``unexplained``. The calibration
#: cannot resolve it: the 100 no-effect campaigns' final models all have p > 0.5 (median 0.999;
#: the record noise of the steady states and decay extrema is conservative), so no cut up to
#: 0.05 costs a false positive there; 1e-3 is kept, a nominal cut, for real data whose model
#: error the synthetic calibration does not know.
UNEXPLAINED_P = 1e-3
#: Runs below this steady amplitude show no parametric roll (no phase, no onset) [rad].
GROWN_RAD = math.radians(3.0)
#: Half cycles of a decay's early and late period and decrement.
_HALF_CYCLES = 4
#: Without decay records: the amplitude beyond which the ``damping_large_amplitude`` candidate
#: grows the damping [rad] (15°, where a model test's decays typically start; with decays, their
#: largest amplitude).
NO_DECAY_A_REF_RAD = math.radians(15.0)
#: Amplitudes of Ikeda's bilge-keel components in the ``bilge_keel`` candidate [rad] (1–60°).
IKEDA_AMPLITUDES = np.radians(np.arange(1.0, 61.0, 1.0))


# -- observables ---------------------------------------------------------------------------------

@dataclass
class RunData:
    """A run in waves as the analysis sees it."""

    file: str
    wave: RegularWave
    roll0: float
    time: np.ndarray | None = None
    roll: np.ndarray | None = None
    amplitude_only: float | None = None
    amplitude_sigma: float | None = None
    wave_phase: float = 0.0
    #: measured heave [m] and pitch [rad] when the record has them
    heave: np.ndarray | None = None
    pitch: np.ndarray | None = None
    #: whether the heave and pitch amplitudes enter the likelihood (a 3dof/6dof baseline only)
    use_motion: bool = False
    #: also simulate the run from this large initial roll [rad] and compare the measurement with
    #: the branch it can be on (:func:`_pick_branch`); None: from ``roll0`` only
    roll0_large: float | None = None


@dataclass
class DecayData:
    """A decay record after release: its extrema (absolute angle) and times."""

    file: str
    t0: float
    x0: float
    duration: float
    t_ext: np.ndarray
    x_ext: np.ndarray
    noise: float


@dataclass
class Observations:
    """Observables (one flat vector) with their record uncertainties and kinds."""

    values: np.ndarray
    sigma_record: np.ndarray
    kinds: list[str]
    owner: list[str]
    run_amplitude: np.ndarray
    run_onset: np.ndarray
    run_phase: np.ndarray
    run_capsized: np.ndarray
    run_settled: np.ndarray
    run_mean: np.ndarray | None = None


def _decay_observables(t: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Offset, early/late period and early/late log decrement of a decay's extrema, and their scatter."""
    n = t.size
    if n < 2 * _HALF_CYCLES + 1:
        k = max((n - 1) // 2, 1)
    else:
        k = _HALF_CYCLES
    mid = 0.5 * (x[1:] + x[:-1])
    off = float(np.mean(mid[: 2 * k]))
    half = np.diff(t)
    amp = np.abs(x - off)
    dec = np.log(np.maximum(amp[:-1], 1e-9) / np.maximum(amp[1:], 1e-9))
    early, late = slice(0, k), slice(max(n - 1 - k, 0), n - 1)
    vals = np.array([off, 2 * half[early].mean(), 2 * half[late].mean(), dec[early].mean(), dec[late].mean()])
    sd = np.array([np.std(mid[: 2 * k]) / math.sqrt(2 * k), 2 * np.std(half[early]) / math.sqrt(k),
                   2 * np.std(half[late]) / math.sqrt(k), np.std(dec[early]) / math.sqrt(k),
                   np.std(dec[late]) / math.sqrt(k)])
    return vals, sd


def _extrema(t: np.ndarray, x: np.ndarray, period: float, noise: float) -> tuple[np.ndarray, np.ndarray]:
    med = float(np.median(x[x.size // 2:]))
    te, xe = find_extrema(t, x - med, max(4.0 * noise, 1e-4), period)
    return np.asarray(te, float), np.asarray(xe, float) + med


def read_decay(ds: xr.Dataset, period_s: float) -> DecayData:
    """The decay after release: extrema from the first turning point after ``t_release_s`` (or the start)."""
    from rollkit.core.signals import _noise_std

    t, x = ds["time"].values, ds["roll"].values
    src = _name(ds, "decay")
    t_rel = float(ds.attrs.get("t_release_s", 0.0) or 0.0)
    keep = t >= t_rel
    t, x = t[keep], x[keep]
    noise = _noise_std(x)
    te, xe = _extrema(t, x, period_s, noise)
    te, xe = te[te > t[0] + 0.05 * period_s], xe[te > t[0] + 0.05 * period_s]
    if te.size < 5:
        raise ValueError(f"{src}: fewer than five roll extrema after release (a decay record needs several cycles)")
    n = min(te.size, 14)
    return DecayData(src, float(te[0]), float(xe[0]), float(t[-1] - te[0]), te[:n], xe[:n], noise)


def _name(ds: xr.Dataset, default: str) -> str:
    if "source_file" in ds.attrs:
        return str(ds.attrs["source_file"])
    if "test" in ds.attrs:
        return f"test {ds.attrs['test']}"
    return f"{default} {ds.attrs['run']}" if "run" in ds.attrs else default


def read_run(ds: xr.Dataset, x_g_m: float) -> RunData:
    """A run's wave (from the probe at the roll axis) and initial roll (first second of the record).

    The wave height is the probe's (so a probe gain error reaches the analysis as it would in a
    tank); the wave length is the test plan's when the record has ``wave_height_m`` and
    ``wave_length_m`` (the probe must agree with the plan within 15 % in height and 5 % in
    frequency), otherwise the probe's too.

    ``x_g_m`` is G's position from midships [m] (where the probe is taken to be): the wave's phase
    at the origin follows from the probe's, ``ε = phase − k x_G cos β``.
    """
    src = _name(ds, "run")
    if "wave" not in ds:
        raise ValueError(f"{src}: no wave channel (a run needs 'wave_m', the elevation at the roll axis)")
    t = ds["time"].values
    zeta_a, omega_e, phase = wave_parameters(t, ds["wave"].values)
    g = 9.80665
    heading = math.radians(float(ds.attrs.get("heading_deg", 0.0) or 0.0))
    speed = float(ds.attrs.get("speed_kn", 0.0) or 0.0)
    if speed != 0.0:
        raise ValueError(f"{src}: speed_kn = {speed:g}: the hull diagnosis takes zero-speed runs only")
    k = omega_e**2 / g
    roll = ds["roll"].values
    if not np.all(np.isfinite(roll)) or not np.all(np.isfinite(ds["wave"].values)):
        raise ValueError(f"{src}: roll and wave must be finite numbers")
    r0 = float(np.mean(roll[t <= t[0] + 1.0]))
    height, length = 2.0 * zeta_a, 2 * math.pi / k
    if "wave_height_m" in ds.attrs and "wave_length_m" in ds.attrs:   # the test plan's nominal wave
        plan_h, length = float(ds.attrs["wave_height_m"]), float(ds.attrs["wave_length_m"])
        k = 2 * math.pi / length
        if abs(2.0 * zeta_a / plan_h - 1.0) > 0.15 or abs(omega_e / math.sqrt(g * k) - 1.0) > 0.05:
            raise ValueError(f"{src}: the probe's wave (H {2 * zeta_a:.2f} m, omega {omega_e:.4f} rad/s) is not the "
                             f"test plan's (wave_height_m {plan_h:g}, wave_length_m {length:g})")
        # the length (and so the frequency) is the plan's; the height is what the probe measured
        omega_e = math.sqrt(g * k)
    eps = (phase - k * x_g_m * math.cos(heading)) % (2 * math.pi)
    motion = {}
    for name in ("heave", "pitch"):
        if name in ds:
            x = ds[name].values
            if not np.all(np.isfinite(x)):
                raise ValueError(f"{src}: {name} must be finite numbers")
            motion[name] = np.asarray(x, float)
    return RunData(src, RegularWave(height, length, heading_rad=heading, phase_rad=eps), r0,
                   t, roll, wave_phase=float(phase), **motion)


def amplitude_runs(amplitudes_rad: Sequence[float], waves: Sequence[RegularWave], *, sigma_rad: float,
                   names: Sequence[str] | None = None, roll0_rad: float = SMALL_ROLL0_RAD,
                   roll0_large_rad: float | None = LARGE_ROLL0_RAD) -> list[RunData]:
    """Runs known only by their steady amplitude (e.g. Table 2's measured ones).

    How such a run was started is unknown, so every prediction of it is simulated from a small
    (``roll0_rad``, 2°) and a large initial roll (``roll0_large_rad``, 25°; None: the small one
    only) and compared with the branch the measurement can be on (:func:`_pick_branch`).
    """
    names = list(names) if names is not None else [f"run{i + 1}" for i in range(len(waves))]
    return [RunData(n, w, roll0_rad, amplitude_only=float(a), amplitude_sigma=float(sigma_rad),
                    roll0_large=None if roll0_large_rad is None else float(roll0_large_rad))
            for n, w, a in zip(names, waves, amplitudes_rad)]


def _pick_branch(r: RunData, states: Sequence, capsize: float) -> tuple[object, str]:
    """The steady state of the branch a run's measurement is compared with, and which (``small``/``large``/``both``).

    :mod:`rollkit.analysis.branches`'s rule: branches that coincide
    (:func:`rollkit.analysis.branches.branches_differ`) are ``both``; where they differ, a
    measurement that rolls (≥ :data:`GROWN_RAD`) is on a branch that rolls and one that does not
    on one that does not; of two that both fit, the nearer in amplitude. ``states``: from the
    small start, then (optionally) from the large one; None is a capsize.
    """
    if len(states) == 1:
        return states[0], "small"
    amp = [capsize if st is None else float(st.amplitude) for st in states]
    cap = [st is None for st in states]
    if not bool(branches_differ(amp[0], amp[1], capsized_small=cap[0], capsized_large=cap[1])):
        return states[0], "both"
    measured = r.amplitude_only if r.amplitude_only is not None else float("nan")
    meas_rolls = measured >= GROWN_RAD
    rolls = [(not c) and a >= GROWN_RAD for a, c in zip(amp, cap)]
    if rolls[0] != rolls[1]:
        k = 0 if rolls[0] == meas_rolls else 1
    else:
        k = int(abs(amp[1] - measured) < abs(amp[0] - measured))
    return states[k], ("small", "large")[k]


def motion_amplitude(t: np.ndarray, x: np.ndarray, omega_e: float) -> tuple[float, float]:
    """Amplitude of the first harmonic at the encounter frequency over the last 40 % of a record, and its sd.

    Least squares of ``a + b cos ω_e t + c sin ω_e t`` (heave and pitch respond at ω_e, not at
    the roll's ω_e/2); the sd from the residual scatter, white-noise approximation.
    """
    t, x = np.asarray(t, float), np.asarray(x, float)
    keep = t >= t[0] + 0.6 * (t[-1] - t[0])
    tt, xx = t[keep], x[keep]
    if tt.size < 10 or not omega_e > 0:
        return float("nan"), 0.0
    A = np.column_stack([np.ones_like(tt), np.cos(omega_e * tt), np.sin(omega_e * tt)])
    coef, *_ = np.linalg.lstsq(A, xx, rcond=None)
    res = xx - A @ coef
    sd = float(np.std(res) * math.sqrt(2.0 / tt.size))
    return float(math.hypot(coef[1], coef[2])), sd


#: A run still grows when the roll's RMS over the last fifth of the record exceeds that over the
#: fifth before by this factor (a steady but modulated roll stays well within it).
GROWING_RATIO = 1.15


def still_growing(t: np.ndarray, roll: np.ndarray) -> bool:
    """Whether a roll record is still building up at its end (:data:`GROWING_RATIO`)."""
    t, x = np.asarray(t, float), np.asarray(roll, float)
    span = t[-1] - t[0]
    last = t >= t[-1] - 0.2 * span
    before = (t >= t[-1] - 0.4 * span) & ~last
    if last.sum() < 4 or before.sum() < 4:
        return False
    centre = float(np.median(x[last | before]))
    rms = lambda sel: float(np.sqrt(np.mean((x[sel] - centre) ** 2)))  # noqa: E731
    return rms(last) > GROWING_RATIO * rms(before)


def _measured_motion(r: RunData) -> tuple[float, float, float, float] | None:
    """A run's measured heave and pitch amplitudes and their sds (None unless they enter the likelihood)."""
    if not r.use_motion:
        return None
    we = r.wave.encounter_frequency(0.0)
    h, s_h = motion_amplitude(r.time, r.heave, we)
    p, s_p = motion_amplitude(r.time, r.pitch, we)
    return h, p, s_h, s_p


def _run_observation(t, roll, wave_phase, omega_e, capsize):
    if np.max(np.abs(roll)) >= capsize:
        return None
    return steady_state(t, roll, omega_e, wave_phase=wave_phase)


def observe(runs: Sequence[RunData], run_obs: Sequence, decays: Sequence[DecayData],
            decay_ext: Sequence[tuple[np.ndarray, np.ndarray]], measured: "Observations | None" = None,
            phase_shift: np.ndarray | float = 0.0, onset_shift: float = 0.0,
            motions: Sequence | None = None) -> Observations:
    """Flatten steady states and decay extrema into the observable vector.

    With ``measured`` given, the phase and onset enter only where the measurement has them
    (grown runs), so the vectors of measurement and prediction line up element by element.
    ``motions``: per run ``(heave amplitude, pitch amplitude, their sds)`` or None, entered for
    the runs whose ``use_motion`` is set (NaN where the prediction has none: the gz rung).
    """
    vals, sig, kinds, owner = [], [], [], []
    amp, ons, pha, caps, sett, means = [], [], [], [], [], []
    for j, (r, st) in enumerate(zip(runs, run_obs)):
        if r.amplitude_only is not None and measured is None:
            a = r.amplitude_only
            vals.append(a), sig.append(r.amplitude_sigma), kinds.append("amplitude"), owner.append(r.file)
            amp.append(a), ons.append(np.nan), pha.append(np.nan), caps.append(False), sett.append(True)
            means.append(np.nan)
            continue
        if st is None:  # capsized
            a, s_a, ph, s_ph, mean, s_m, onset, settled, cap = math.radians(80.0), 0.0, np.nan, 0.0, 0.0, 0.0, np.nan, \
                False, True
        else:
            a, s_a, ph, s_ph = float(st.amplitude), float(st.amplitude_std), float(st.phase), float(st.phase_std)
            mean, s_m, settled, cap = float(st.mean), float(st.amplitude_std), bool(st.settled), False
            onset = float(st.onset_time) if st.onset_found else np.nan
        ons.append(onset + onset_shift if np.isfinite(onset) else onset)
        amp.append(a), pha.append(ph), caps.append(cap), sett.append(settled), means.append(mean)
        vals.append(a), sig.append(s_a), kinds.append("amplitude"), owner.append(r.file)
        if r.amplitude_only is not None:
            continue
        if measured is None:
            grown = a >= GROWN_RAD and np.isfinite(ph)
        else:
            grown = np.isfinite(measured.run_phase[j]) and measured.run_amplitude[j] >= GROWN_RAD
        vals.append(mean), sig.append(s_m), kinds.append("mean"), owner.append(r.file)
        if r.use_motion:
            mo = motions[j] if motions is not None else None
            h, p_, s_h, s_p = mo if mo is not None else (np.nan, np.nan, 0.0, 0.0)
            vals.extend([h, p_]), sig.extend([s_h, s_p]), kinds.extend(["heave_amplitude", "pitch_amplitude"])
            owner.extend([r.file, r.file])
        if grown:
            p = ph + (phase_shift[j] if np.ndim(phase_shift) else phase_shift) if np.isfinite(ph) else np.nan
            vals.append(p), sig.append(s_ph if np.isfinite(s_ph) else 0.0), kinds.append("phase"), owner.append(r.file)
            # the onset is reported and scored in the gain, not in the likelihood: near the
            # stability boundary it moves by a factor for a small change of any parameter
    for d, (te, xe) in zip(decays, decay_ext):
        if te.size >= 3:
            v, s = _decay_observables(te, xe)
        else:
            v, s = np.full(5, np.nan), np.zeros(5)
        vals.extend(v), sig.extend(s)
        kinds.extend(["decay_offset", "decay_period", "decay_period", "decay_decrement", "decay_decrement"])
        owner.extend([d.file] * 5)
    return Observations(np.array(vals, float), np.array(sig, float), kinds, owner, np.array(amp), np.array(ons),
                        np.array(pha), np.array(caps), np.array(sett), np.array(means, float))


#: Relative model tolerances (fixed by design, not calibrated): a model error that grows with the
#: quantity — the mean heel and the decay offset as the amplitudes (``amplitude_rel``), the decay
#: period by 0.2 % and the decrement by 5 % of their values.
RELATIVE_FLOORS = {"mean": "amplitude_rel", "decay_offset": "amplitude_rel", "decay_period": "decay_period_rel",
                   "decay_decrement": "decay_decrement_rel", "amplitude": "amplitude_rel", "heave_amplitude": 0.10,
                   "pitch_amplitude": 0.10}


def _sigma(meas: Observations, floors: dict[str, float]) -> np.ndarray:
    """Each observable's standard deviation: record noise, absolute and relative model floors."""
    fl = np.array([floors[k] for k in meas.kinds])
    rel = np.array([0.0 if k not in RELATIVE_FLOORS else (floors[RELATIVE_FLOORS[k]] if isinstance(
        RELATIVE_FLOORS[k], str) else RELATIVE_FLOORS[k]) for k in meas.kinds])
    fl = np.hypot(fl, rel * np.abs(np.nan_to_num(meas.values)))
    return np.hypot(meas.sigma_record, fl)


def roll_offset(meas: Observations, pred: Observations, sigma: np.ndarray, mask: np.ndarray | None = None,
                prior_rad: float = OFFSET_PRIOR_RAD) -> tuple[float, float]:
    """The roll-sensor zero offset that best reconciles a prediction with the measurement [rad], and its sd.

    A zero offset ``o`` of the roll channel adds to every run's mean heel and every decay's
    offset alike (:data:`OFFSET_KINDS`); it is a nuisance, profiled out of every model's χ²
    (the weighted mean of those residuals with a Gaussian prior of sd ``prior_rad``):
    ``o = Σ wᵢ dᵢ / (Σ wᵢ + 1/σ_o²)``, ``wᵢ = 1/σᵢ²``, ``dᵢ`` measured − predicted.
    """
    sel = np.array([k in OFFSET_KINDS for k in meas.kinds], bool)
    if mask is not None:
        sel &= mask
    d = meas.values - pred.values
    sel &= np.isfinite(d)
    if not sel.any() or not prior_rad > 0:
        return 0.0, 0.0
    w = 1.0 / sigma[sel] ** 2
    den = float(np.sum(w)) + 1.0 / prior_rad**2
    return float(np.sum(w * d[sel]) / den), float(1.0 / math.sqrt(den))


def _residuals(meas: Observations, pred: Observations, sigma: np.ndarray, offset: float = 0.0) -> np.ndarray:
    """Normalised residuals (prediction − measurement) / σ, the prediction's offset-sensitive
    observables moved by the roll-sensor ``offset`` [rad] (:func:`roll_offset`)."""
    d = pred.values - meas.values
    if offset:
        d = d + offset * np.array([k in OFFSET_KINDS for k in meas.kinds], float)
    ph = np.array([k == "phase" for k in meas.kinds])
    d[ph] = (d[ph] + 0.5 * math.pi) % math.pi - 0.5 * math.pi   # ψ is defined mod π
    big = 10.0   # a prediction without the observable (not grown, no onset): a fixed large miss
    r = d / sigma
    r[~np.isfinite(r)] = big
    return r


def _chi2(meas: Observations, pred: Observations, sigma: np.ndarray, mask: np.ndarray | None = None,
          prior_rad: float = OFFSET_PRIOR_RAD) -> float:
    """χ² of a prediction with the roll-sensor offset profiled out (its prior term included)."""
    o, _sd = roll_offset(meas, pred, sigma, mask, prior_rad)
    r = _residuals(meas, pred, sigma, o)
    if mask is not None:
        r = r[mask]
    return float(np.sum(r**2) + (o / prior_rad) ** 2) if prior_rad > 0 else float(np.sum(r**2))


# -- the model family ----------------------------------------------------------------------------

@dataclass(frozen=True)
class Variant:
    """One member of the model family: a restoring change, a damping change, a delay, a rung."""

    restoring: RestoringChange = field(default_factory=RestoringChange)
    damping_growth: float = 0.0
    bilge_keel: float = 1.0
    delay_s: float = 0.0
    rung: str = "gz"
    #: relative change of the roll radius of gyration k_xx [1]
    kxx_rel: float = 0.0
    #: the flare above the calm waterline scaled by this factor [1] (rollkit.geometry.transforms)
    flare: float = 1.0
    #: the bilge's fullness change [1] (rollkit.geometry.transforms; same displacement and GM)
    bilge: float = 0.0

    @property
    def ship_expressible(self) -> bool:
        """True when a 3dof/6dof rung can take it (its restoring change is a KG and a transverse G only)."""
        return self.restoring.ship_expressible


def variant_for(cause: str | None, value: float | Sequence[float]) -> Variant:
    """The variant of a candidate at a parameter value; a pair ``"a+b"`` takes one value each."""
    if cause in (None, "none", "unexplained"):
        return Variant()
    if "+" in cause:
        parts = cause.split("+")
        values = list(np.atleast_1d(np.asarray(value, float)))
        if len(values) != len(parts):
            raise ValueError(f"the pair {cause!r} takes {len(parts)} values, got {len(values)}")
        out = Variant()
        for c, v in zip(parts, values):
            out = combined(out, variant_for(c, v))
        return out
    if cause not in CANDIDATES:
        raise ValueError(f"unknown candidate cause {cause!r}; known: {', '.join(CANDIDATES)}")
    value = float(np.asarray(value, float).ravel()[0])
    if cause == "kxx":
        return Variant(kxx_rel=float(value))
    if cause == "flare":
        return Variant(flare=float(value))
    if cause == "bilge":
        return Variant(bilge=float(value))
    if cause == "damping_large_amplitude":
        return Variant(damping_growth=float(value))
    if cause == "bilge_keel":
        return Variant(bilge_keel=float(value))
    if cause == "sensor_delay":
        return Variant(delay_s=float(value))
    if cause == "rung":
        return Variant(rung="3dof")
    name = CANDIDATES[cause][0]
    return Variant(restoring=RestoringChange(**{name: float(value)}))


def combined(a: Variant, b: Variant) -> Variant:
    """Two variants at once (restoring changes, delays and bilge changes add, damping and flare factors multiply)."""
    return Variant(restoring=a.restoring.combined(b.restoring), damping_growth=a.damping_growth + b.damping_growth,
                   bilge_keel=a.bilge_keel * b.bilge_keel, delay_s=a.delay_s + b.delay_s,
                   rung=a.rung if a.rung != "gz" else b.rung, kxx_rel=a.kxx_rel + b.kxx_rel,
                   flare=a.flare * b.flare, bilge=a.bilge + b.bilge)


def _near(grid: np.ndarray, value: float, n: int = 7) -> np.ndarray:
    """The ``n`` values of ``grid`` and ``value`` nearest to ``value``, sorted."""
    vals = np.unique(np.r_[grid, value])
    return np.sort(vals[np.argsort(np.abs(vals - value))[:n]])


class HullModel:
    """The analyst's model on the gz rung and its variants (module docstring, steps 1 and 4)."""

    def __init__(self, ship: Ship, radiation: RadiationModel, decay_records: Sequence[xr.Dataset] = (), *,
                 roll_damping: str = "decay", capsize_angle_rad: float = math.radians(80.0),
                 gz: GZSimulator | None = None, base_restoring: RestoringChange | None = None,
                 coefficients: dict | None = None) -> None:
        """``decay_records`` may be empty with ``roll_damping="ikeda"`` or ``"coefficients"`` (a
        damping file's ``nu, alpha, beta[, omega][, includes_radiation]``, as ``decay`` per unit
        total roll inertia; ``omega`` defaults to the ship's natural roll frequency): then
        :attr:`fit` is None. ``"decay"`` fits the records as before."""
        from rollkit.analysis.decay import fit_decay
        from rollkit.analysis.table2 import decay_coefficients
        from rollkit.dynamics.ladder import roll_damping_for
        if roll_damping not in ("decay", "ikeda", "coefficients"):
            raise ValueError(f"roll_damping must be 'decay', 'ikeda' or 'coefficients', got {roll_damping!r}")
        decay_records = list(decay_records or ())
        if roll_damping == "decay" and not decay_records:
            raise ValueError("roll_damping 'decay' needs decay records (or use 'ikeda' or a coefficient file)")
        if roll_damping == "coefficients" and not coefficients:
            raise ValueError("roll_damping 'coefficients' needs the coefficients nu, alpha, beta")
        self.ship, self.rad, self.capsize = ship, radiation, float(capsize_angle_rad)
        #: a gz simulator of this ship may be shared (its GZ tables are then computed once)
        if gz is not None and gz.ship is not ship:
            raise ValueError("HullModel: the gz simulator must be of the same ship")
        self.gz = gz if gz is not None else GZSimulator(ship, radiation_model=radiation, smith=True,
                                                        capsize_angle_rad=self.capsize)
        self._ikeda: dict[float, tuple[np.ndarray, np.ndarray, float]] = {}
        #: the analyst's own correction of the hull's restoring (none: the ship file as it is)
        self.base_restoring = base_restoring if base_restoring is not None else RestoringChange()
        self.roll_damping = roll_damping
        self.omega0 = self.gz.roll_frequency(None)
        self.fit = fit_decay(decay_records, ode=False) if decay_records else None
        if roll_damping == "coefficients":
            self.coefficients = {"omega": self.omega0, **dict(coefficients)}
        else:
            self.coefficients = decay_coefficients(self.fit) if self.fit is not None else None
        self._base: dict[tuple, ViscousRollDamping] = {}
        self._roll_damping_for = roll_damping_for
        self._hull: dict[tuple, HullSimulator] = {}

    def variant_ship(self, kg_m: float = 0.0, kxx_rel: float = 0.0, flare: float = 1.0, bilge: float = 0.0) -> Ship:
        """The ship file with KG raised by ``kg_m`` [m], k_xx scaled by ``1 + kxx_rel`` and its form changed.

        ``flare``, ``bilge``: :func:`rollkit.ship.ship_with_form` (the flare above
        the calm waterline scaled, the bilge fuller or slacker at the same displacement and GM;
        built once per form, :meth:`form_ship`). ``kg_m`` is then added to the form's KG.
        """
        if not kg_m and not kxx_rel and flare == 1.0 and bilge == 0.0:
            return self.ship
        if not 1.0 + kxx_rel > 0.2:
            raise ValueError(f"kxx_rel must be > -0.8, got {kxx_rel!r}")
        base = self.form_ship(flare, bilge)
        return dataclasses.replace(base, kg_m=float(base.kg_m) + float(kg_m),
                                   kxx_m=float(self.ship.kxx_m) * (1.0 + float(kxx_rel)))

    def form_ship(self, flare: float = 1.0, bilge: float = 0.0) -> Ship:
        """The ship file with its hull's form changed (that of :meth:`GZSimulator.with_form`; identity: the ship)."""
        return self.gz.with_form(flare, bilge).ship

    def simulator(self, rung: str, restoring: RestoringChange | None = None, kxx_rel: float = 0.0,
                  flare: float = 1.0, bilge: float = 0.0):
        """The rung's simulator of a variant (built once per variant ship).

        On ``gz`` the restoring change is applied to the shared tables (with the analyst's
        :attr:`base_restoring`) and a k_xx change is a copy with that ship (the tables do not
        depend on it); a change of the hull's form (``flare``, ``bilge``) is a simulator of that
        ship with its own GZ tables (:meth:`GZSimulator.with_form`, kept on the gz simulator, so
        models sharing it share them), the base ship's radiation model (the flare is above the
        waterline, where strip theory does not look; the bilge change's effect on A44 and B44 is
        left out) and the same restoring change. On ``3dof``/``6dof`` a KG change is a ship file
        with that KG, a heeling arm a transverse offset of G, a k_xx change a ship with that k_xx
        and a form change a ship with that hull (same radiation model); other restoring changes
        have no hook there (ValueError).
        """
        restoring = restoring if restoring is not None else RestoringChange()
        if rung == "gz":
            form_gz = self.gz.with_form(flare, bilge)   # kept on the (shareable) gz simulator
            sim = form_gz.with_restoring(self.base_restoring.combined(restoring)) if not (
                restoring.is_identity and self.base_restoring.is_identity) else form_gz
            if kxx_rel:
                import copy

                sim = copy.copy(sim)
                sim.ship = self.variant_ship(0.0, kxx_rel, flare, bilge)
            return sim
        if not (restoring.ship_expressible and self.base_restoring.is_identity):
            raise ValueError(f"the {rung} rung takes a KG change, a transverse G and a k_xx change only "
                             "(no hook for a GZ-table correction)")
        key = (rung, round(float(restoring.kg_m), 9), round(float(restoring.heel_arm_m), 9), round(float(kxx_rel), 9),
               round(float(flare), 9), round(float(bilge), 9))
        if key not in self._hull:
            self._hull[key] = HullSimulator(self.variant_ship(restoring.kg_m, kxx_rel, flare, bilge), rung,
                                            radiation_model=self.rad,
                                            capsize_angle_rad=self.capsize, smith=True,
                                            heel_arm_m=float(restoring.heel_arm_m))
        return self._hull[key]

    def base_damping(self, omega: float, rung: str = "gz") -> ViscousRollDamping:
        """The baseline viscous damping at a roll frequency (decay: the same at every frequency)."""
        key = (rung, None if self.roll_damping != "ikeda" else round(omega, 10))
        if key not in self._base:
            if self.roll_damping != "ikeda":   # decay or a coefficient file: the same at every frequency
                self._base[key] = self._roll_damping_for(self.roll_damping, self.ship, self.rad, omega=self.omega0,
                                                         coefficients=self.coefficients,
                                                         simulator=self.simulator(rung))
            else:
                self._base[key] = self._roll_damping_for("ikeda", self.ship, self.rad, omega=omega)
        return self._base[key]

    def damping(self, v: Variant, omega: float, a_ref: float, rung: str = "gz") -> ViscousRollDamping:
        """The variant's viscous damping at a roll frequency (``a_ref``: the decays' largest amplitude)."""
        base = self.base_damping(omega, rung)
        if v.kxx_rel and self.roll_damping != "ikeda":
            # the decays (or a file of their coefficients) measure nu = B / (2 I): with another
            # inertia the same nu is a larger moment
            a44 = float(self.rad.constant_coefficients(min(max(omega, float(self.rad.omega[0])),
                                                           float(self.rad.omega[-1])))[0][3, 3])
            i0 = float(self.ship.roll_inertia_kg_m2)
            scale = (i0 * (1.0 + v.kxx_rel) ** 2 + a44) / (i0 + a44)
            base = dataclasses.replace(base, inertia_kg_m2=base.inertia_kg_m2 * scale) if base.kind in (
                "table", "polynomial") else base
        if v.damping_growth == 0.0 and v.bilge_keel == 1.0:
            return base
        amps = np.radians(np.arange(0.5, 60.5, 0.5))
        w = float(base.frequency or omega)
        nu = np.asarray(base.nu_e(amps, w), float)
        if v.bilge_keel != 1.0:
            key = round(float(omega), 10)
            if key not in self._ikeda:
                self._ikeda[key] = ikeda_viscous_components(self.ship, self.rad, key, IKEDA_AMPLITUDES)
            _rest, bk, inertia = self._ikeda[key]
            nu = nu + (v.bilge_keel - 1.0) * np.interp(amps, IKEDA_AMPLITUDES, bk) * inertia / base.inertia_kg_m2
        nu = nu * (1.0 + v.damping_growth * np.maximum(amps / a_ref - 1.0, 0.0))
        return table_roll_damping(amps, np.maximum(nu, 0.0), w, base.inertia_kg_m2, label="variant")


@dataclass
class Prediction:
    obs: Observations
    #: per run, the branch its measurement is compared with ("small", "large", "both"; None: not simulated)
    branch: list | None = None


def _simulator_key(u: Variant) -> tuple:
    """What a variant's simulator depends on (:meth:`HullModel.simulator`): rung, restoring, k_xx and hull form."""
    return u.rung, u.restoring, u.kxx_rel, u.flare, u.bilge


def _carry(x: np.ndarray, b_gz: np.ndarray, b_rung: np.ndarray, phase: np.ndarray | bool = False) -> np.ndarray:
    """Gz values ``x`` carried to a rung's level: ``x + (b_rung − b_gz)`` (phases mod π where ``phase``).

    Where the difference is undefined (a baseline without the value) ``x`` stands, or, when it
    is undefined too, the rung baseline's value (:class:`RungMapping`).
    """
    d = b_rung - b_gz
    d = np.where(phase, (d + 0.5 * math.pi) % math.pi - 0.5 * math.pi, d)
    return np.where(np.isfinite(d), x + d, np.where(np.isfinite(x), x, b_rung))


def _run_duration(r: RunData, duration: float) -> float:
    return duration if r.time is None else float(r.time[-1] - r.time[0])


def _starts(r: RunData) -> list[float]:
    return [r.roll0] + ([r.roll0_large] if r.roll0_large is not None else [])


def _run_jobs(model: HullModel, jobs: Sequence[tuple[Variant, int]], runs: Sequence[RunData], a_ref: float,
              duration: float, motions: dict | None = None, branches: dict | None = None) -> dict:
    """Steady states of ``(variant, run index)`` jobs (variants without delay): ``{(variant, j): state}``.

    ``motions``, when given, is filled with ``{(variant, j): (heave amplitude, pitch amplitude, 0, 0)}``
    of the 3dof/6dof jobs (:func:`motion_amplitude`; the gz rung has no heave or pitch).
    A run with a large start (:attr:`RunData.roll0_large`) is simulated from both starts in the
    same batch and the state of :func:`_pick_branch` kept; ``branches``, when given, is filled
    with ``{(variant, j): "small" | "large" | "both"}``.

    Jobs of one simulator (rung, restoring, k_xx) share its calls: on ``gz`` one batch per run
    (every damping of the group at once), on ``3dof``/``6dof`` one batch of every job of the group.
    """
    out: dict = {}
    groups: dict[tuple, list[tuple[Variant, int]]] = {}
    for u, j in jobs:
        groups.setdefault(_simulator_key(u), []).append((u, j))
    for key, members in groups.items():
        rung = key[0]
        sim = model.simulator(*key)
        if rung == "gz":
            by_run: dict[int, list[Variant]] = {}
            for u, j in members:
                by_run.setdefault(j, []).append(u)
            for j, us in by_run.items():
                r = runs[j]
                omega = model.gz.roll_frequency(r.wave)
                dampers = [model.damping(u, omega, a_ref, rung) for u in us]
                starts = _starts(r)
                t, rolls, _cap = sim.simulate(r.wave, duration_s=_run_duration(r, duration),
                                              roll0_rad=np.repeat(starts, len(us)), roll_damping=dampers * len(starts),
                                              arrays=True)
                we = r.wave.encounter_frequency(0.0)
                for b, u in enumerate(us):
                    sts = [_run_observation(t, rolls[k * len(us) + b], r.wave_phase, we, model.capsize)
                           for k in range(len(starts))]
                    out[(u, j)], label = _pick_branch(r, sts, model.capsize)
                    if branches is not None:
                        branches[(u, j)] = label
        else:
            dur = max(_run_duration(runs[j], duration) for _u, j in members)
            batch = [(u, j, k, x0) for u, j in members for k, x0 in enumerate(_starts(runs[j]))]
            ds = sim.simulate(waves=[runs[j].wave for _u, j, _k, _x in batch], duration_s=dur,
                              roll0_rad=np.array([x0 for _u, _j, _k, x0 in batch]),
                              roll_damping=[model.damping(u, model.gz.roll_frequency(runs[j].wave), a_ref, rung)
                                            for u, j, _k, _x in batch], analyse=False)
            t = ds["time"].values
            found: dict = {}
            for b, (u, j, k, _x) in enumerate(batch):
                keep = t <= _run_duration(runs[j], duration) + 1e-9
                we = runs[j].wave.encounter_frequency(0.0)
                st = _run_observation(t[keep], ds["roll"].values[b][keep], runs[j].wave_phase, we, model.capsize)
                mo = None
                if motions is not None:
                    mo = (motion_amplitude(t[keep], ds["heave"].values[b][keep], we)[0],
                          motion_amplitude(t[keep], ds["pitch"].values[b][keep], we)[0], 0.0, 0.0)
                found.setdefault((u, j), []).append((st, mo))
            for (u, j), got in found.items():
                out[(u, j)], label = _pick_branch(runs[j], [st for st, _mo in got], model.capsize)
                if motions is not None:
                    motions[(u, j)] = got[0 if label in ("small", "both") else 1][1]
                if branches is not None:
                    branches[(u, j)] = label
    return out


def _decay_jobs(model: HullModel, variants: Sequence[Variant], decays: Sequence[DecayData], a_ref: float) -> dict:
    """Extrema of every decay re-simulated for each variant: ``{variant: [(t_ext, x_ext), ...]}``.

    Calm water, released at rest at the first measured extremum.
    """
    out = {u: [None] * len(decays) for u in variants}
    if not decays:
        return out
    period = 2 * math.pi / model.omega0
    groups: dict[tuple, list[Variant]] = {}
    for u in variants:
        groups.setdefault(_simulator_key(u), []).append(u)
    for key, members in groups.items():
        rung = key[0]
        sim = model.simulator(*key)
        pairs = [(u, di) for u in members for di in range(len(decays))]
        kw = dict(duration_s=max(d.duration for d in decays), roll0_rad=np.array([decays[di].x0 for _u, di in pairs]),
                  roll_damping=[model.damping(u, model.omega0, a_ref, rung) for u, _di in pairs], sample_dt_s=0.1)
        if rung == "gz":
            t, rolls, _cap = sim.simulate(None, arrays=True, **kw)
        else:
            ds = sim.simulate(None, analyse=False, **kw)
            t, rolls = ds["time"].values, ds["roll"].values
        for b, (u, di) in enumerate(pairs):
            d = decays[di]
            inside = t <= d.duration
            te, xe = _extrema(t[inside] + d.t0, rolls[b][inside], period, 1e-5)
            keep = te > d.t0 + 0.05 * period
            te, xe = np.concatenate([[d.t0], te[keep]]), np.concatenate([[d.x0], xe[keep]])
            n = d.t_ext.size
            out[u][di] = (te[:n], xe[:n]) if te.size >= n else (np.array([]), np.array([]))
    return out


@dataclass(frozen=True)
class RungMapping:
    """The gz search carried to a 3dof/6dof baseline: ``prediction_rung(v) ≈ gz(v) + (rung(0) − gz(0))``.

    The candidate searches run on the cheap gz rung; with ``rung="3dof"``/``"6dof"`` every gz
    prediction is shifted, observable by observable, by the difference between the rung's
    baseline and the gz baseline (phases mod π), so that the likelihood compares the
    measurement with the rung's level and the gz rung only supplies each cause's *change*.
    Where the difference is undefined (a baseline without the observable: a run that does not
    grow there) the gz variant's own value stands, or, when it has none either, the rung
    baseline's.
    """

    gz: Observations
    rung: Observations

    def apply(self, obs: Observations) -> Observations:
        ph = np.array([k == "phase" for k in obs.kinds])
        g, r = self.gz, self.rung
        return dataclasses.replace(
            obs, values=_carry(obs.values, g.values, r.values, ph),
            run_amplitude=_carry(obs.run_amplitude, g.run_amplitude, r.run_amplitude),
            run_onset=_carry(obs.run_onset, g.run_onset, r.run_onset),
            run_phase=_carry(obs.run_phase, g.run_phase, r.run_phase, True),
            run_mean=_carry(obs.run_mean, g.run_mean, r.run_mean),
            run_capsized=self.rung.run_capsized | obs.run_capsized, run_settled=self.rung.run_settled & obs.run_settled)


def _simulate(model: HullModel, variants: Sequence[Variant], runs: Sequence[RunData], decays: Sequence[DecayData],
              a_ref: float, measured: Observations | None, *, duration: float,
              run_subset: Sequence[int] | None = None, mapping: RungMapping | None = None) -> list[Prediction]:
    """Observables of a batch of variants for all runs and decays.

    Variants that differ only in the sensor delay share one simulation (the delay shifts the
    phase and onset analytically); those of one simulator share its calls (:func:`_run_jobs`).
    ``run_subset``: only those runs (the others and the decays are left out: NaN).
    ``mapping``: gz predictions carried to a rung's baseline (:class:`RungMapping`).
    """
    idx = list(range(len(runs))) if run_subset is None else list(run_subset)
    uniq = list(dict.fromkeys(dataclasses.replace(v, delay_s=0.0) for v in variants))
    mo: dict = {}
    br: dict = {}
    states = _run_jobs(model, [(u, j) for u in uniq for j in idx], runs, a_ref, duration, mo, br)
    if run_subset is None:
        dec_ext = _decay_jobs(model, uniq, decays, a_ref)
    else:
        dec_ext = {u: [(np.array([]), np.array([]))] * len(decays) for u in uniq}
    out = []
    for v in variants:
        u = dataclasses.replace(v, delay_s=0.0)
        shift = np.array([0.5 * r.wave.encounter_frequency(0.0) * v.delay_s for r in runs])
        ro = [states.get((u, j)) if j in idx else None for j in range(len(runs))]
        motion = [mo.get((u, j)) for j in range(len(runs))]
        obs = observe(runs, ro, decays, dec_ext[u], measured, phase_shift=shift, onset_shift=v.delay_s,
                      motions=motion)
        if run_subset is not None:   # runs not simulated: nothing predicted
            skip = np.array([j not in idx for j in range(len(runs))])
            obs.run_amplitude[skip] = np.nan
        if mapping is not None and v.rung == "gz":
            obs = mapping.apply(obs)
        out.append(Prediction(obs, [br.get((u, j)) for j in range(len(runs))]))
    return out


# -- the diagnosis -------------------------------------------------------------------------------

@dataclass
class Candidate:
    cause: str
    parameter: str | None
    value: float
    chi2: float
    grid: np.ndarray
    chi2_grid: np.ndarray
    n_params: int
    score: float = 0.0
    delta_loglik: float = 0.0
    prediction: Prediction | None = None
    grid_predictions: list[Prediction] | None = None
    #: a pair of causes: the grid's variants and the two parameters' names and values
    grid_variants: list[Variant] | None = None
    pair: tuple[tuple[str, str, float], tuple[str, str, float]] | None = None


@dataclass
class HullDiagnosis:
    """The result of :func:`diagnose_hull` (:meth:`to_dict` is the CLI's JSON).

    ``gain`` is None unless a cause is named (``none`` and ``unexplained`` have no extension to
    measure); ``best_candidate`` is then the best-scoring candidate that was not named, with its
    score against the threshold. ``roll_offset`` is the roll-sensor zero offset estimated as a
    nuisance on the final model.
    """

    cause: str
    parameters: dict
    evidence: list[dict]
    gain: dict | None
    runs: list[dict]
    rung: str
    wall_s: float
    chi2: dict
    remaining: list[dict]
    confirmed_on: str
    decay_fit: dict
    baseline_obs: Observations = field(repr=False)
    extended_obs: Observations | None = field(repr=False)
    measured_obs: Observations = field(repr=False)
    best_candidate: dict | None = None
    roll_offset: dict = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)

    def to_dict(self) -> dict:
        return {"cause": self.cause, "parameters": self.parameters, "evidence": self.evidence, "gain": self.gain,
                "best_candidate": self.best_candidate, "roll_offset": self.roll_offset,
                "runs": self.runs, "rung": self.rung, "wall_s": self.wall_s, "chi2": self.chi2,
                "remaining": self.remaining, "confirmed_on": self.confirmed_on, "decay_fit": self.decay_fit,
                "notes": self.notes,
                "synthetic_warning": "the ship file is a reconstruction; decay records and runs may be synthetic"}


def _chi2_from(meas, sigma, prior):
    return lambda obs, mask=None: _chi2(meas, obs, sigma, mask, prior)


def _refine(grid: np.ndarray, chi: np.ndarray) -> float:
    i = int(np.argmin(chi))
    if 0 < i < grid.size - 1:
        x0, x1, x2 = grid[i - 1:i + 2]
        y0, y1, y2 = chi[i - 1:i + 2]
        den = (x0 - x1) * (x0 - x2) * (x1 - x2)
        a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / den
        b = (x2**2 * (y0 - y1) + x1**2 * (y2 - y0) + x0**2 * (y1 - y2)) / den
        if a > 0:
            return float(np.clip(-b / (2 * a), x0, x2))
    return float(grid[i])


def _parts(cause: str) -> list[str]:
    return cause.split("+")


def named_variant(c: Candidate) -> Variant:
    """The variant a candidate names (its fitted value, or both values of a pair)."""
    if c.pair is not None:
        return variant_for(c.cause, [c.pair[0][2], c.pair[1][2]])
    return variant_for(c.cause, c.value)


def diagnose_hull(ship: Ship, decay_records: Sequence[xr.Dataset], runs: Sequence[xr.Dataset | RunData], *,
                  radiation: RadiationModel | None = None, rung: str = "gz", roll_damping: str = "decay",
                  candidates: Sequence[str] | None = None, floors: dict[str, float] | None = None,
                  threshold: float | None = None, loo: bool = True, model: HullModel | None = None,
                  duration_s: float = 1200.0, progress: Callable[[str], None] | None = None,
                  base_restoring: RestoringChange | None = None, pairs: bool = True,
                  offset_prior_deg: float = math.degrees(OFFSET_PRIOR_RAD)) -> HullDiagnosis:
    """Diagnose what the hull simulation gets wrong against decays and runs (module docstring).

    Parameters
    ----------
    ship : Ship
        The analyst's ship file.
    decay_records : sequence of xarray.Dataset
        Calm-water decays (``time``, ``roll``; ``t_release_s`` attribute when held before release);
        may be empty when the damping is not ``decay`` (e.g. amplitude-only runs with Ikeda's
        damping: the ``damping_large_amplitude`` candidate then grows beyond
        :data:`NO_DECAY_A_REF_RAD`).
    runs : sequence of xarray.Dataset or RunData
        Runs in waves (``time``, ``roll``, ``wave`` at the roll axis; zero speed), or
        :func:`amplitude_runs` (steady amplitudes only).
    radiation : RadiationModel, optional
        Zero-speed radiation (built when absent).
    rung : {"gz", "3dof", "6dof"}
        The rung of the baseline and of the answer. The candidate searches run on ``gz``; on
        ``3dof``/``6dof`` the baseline is simulated on that rung and every gz prediction is
        carried to it (:class:`RungMapping`); the named cause is then re-simulated on the rung
        when the rung can take it (:data:`RUNG_HOOKS`, pairs of them too), and ``confirmed_on``
        says in one line where it was confirmed and, when not on the rung, why.
    roll_damping : {"decay", "ikeda"}
    candidates : sequence of str, optional
        Subset of :data:`CANDIDATES` (default all; at least one).
    floors, threshold : optional
        Override :data:`FLOORS`, :data:`EVIDENCE_THRESHOLD` (calibration).
    loo : bool
        Compute the leave-one-out gain (of a named cause).
    model : HullModel, optional
        A prebuilt model (reuses its GZ tables).
    duration_s : float
        Simulated length of amplitude-only runs [s].
    progress : callable, optional
        Called with a short message as each step finishes.
    base_restoring : RestoringChange, optional
        The analyst's correction of the ship file's restoring (gz rung), e.g. the C11 campaign's
        (:func:`rollkit.lab.hull_tank.c11_table2_truth`); candidates are changes on top of it.
        The 3dof/6dof rungs cannot take it: with one, the answer stays on gz and says so.
    pairs : bool
        When the best single cause leaves residuals the noise model rejects, also fit the best
        cause together with each other candidate (7 values of the first × the partner's grid);
        the pair is named ``"a+b"`` when its score beats the single cause's by more than the
        threshold.
    offset_prior_deg : float
        Prior standard deviation of the roll sensor's zero offset [deg] (:func:`roll_offset`;
        0: no offset estimated).
    """
    start = _time.perf_counter()
    if rung not in ("gz", "3dof", "6dof"):
        raise ValueError(f"rung must be gz, 3dof or 6dof, got {rung!r}")
    names = list(dict.fromkeys(CANDIDATES if candidates is None else candidates))
    unknown = [c for c in names if c not in CANDIDATES]
    if unknown:
        raise ValueError(f"unknown candidate cause(s) {', '.join(map(str, unknown))}; known: {', '.join(CANDIDATES)}")
    if not names:
        raise ValueError(f"no candidate cause to test; known: {', '.join(CANDIDATES)}")
    if not (math.isfinite(offset_prior_deg) and 0.0 <= offset_prior_deg <= 5.0):
        raise ValueError(f"offset_prior_deg must lie in [0, 5] deg, got {offset_prior_deg!r}")
    prior = math.radians(offset_prior_deg)
    floors = {**FLOORS, **(floors or {})}
    threshold = EVIDENCE_THRESHOLD if threshold is None else float(threshold)
    say = progress or (lambda _m: None)
    notes: list[str] = []
    if model is None:
        radiation = radiation if radiation is not None else RadiationModel.from_ship(ship, 0.0)
        model = HullModel(ship, radiation, decay_records, roll_damping=roll_damping, base_restoring=base_restoring)
    on_rung = rung != "gz" and model.base_restoring.is_identity
    if rung != "gz" and not on_rung:
        notes.append(f"the {rung} rung has no hook for the base restoring correction: baseline and answer on gz")
    if "rung" in names and (rung != "gz" or not model.base_restoring.is_identity):
        names.remove("rung")
        notes.append(f"candidate rung left out: the baseline already runs on {rung}" if rung != "gz" else
                     "candidate rung left out: the 3dof rung cannot take the base restoring correction")
        say(notes[-1])
        if not names:
            raise ValueError("no candidate cause left to test (the rung candidate is the baseline's own rung)")
    period = 2 * math.pi / model.omega0
    decays = [read_decay(ds, period) for ds in decay_records]
    x_g = float(ship.lcg) - 0.5 * float(ship.lpp_m)
    rdata = [r if isinstance(r, RunData) else read_run(r, x_g) for r in runs]
    with_motion = [r for r in rdata if r.heave is not None or r.pitch is not None]
    if with_motion and not on_rung:
        notes.append(f"heave/pitch columns of {len(with_motion)} run(s) read but not used: the {rung} baseline has "
                     "no heave or pitch (use --rung 3dof or 6dof)" if rung == "gz" else
                     f"heave/pitch columns of {len(with_motion)} run(s) read but not used (baseline on gz)")
    if on_rung:
        rdata = [dataclasses.replace(r, use_motion=r.heave is not None and r.pitch is not None) for r in rdata]
    seen: dict[str, int] = {}
    for r in rdata:
        seen[r.file] = seen.get(r.file, 0) + 1
    twice = [f for f, k in seen.items() if k > 1]
    if twice:
        raise ValueError(f"{twice[0]}: the same run given {seen[twice[0]]} times (each run counts once; its "
                         "leave-one-out must hold it out)")
    a_ref = (max(float(np.max(np.abs(d.x_ext - np.median(d.x_ext)))) for d in decays) if decays
             else NO_DECAY_A_REF_RAD)
    # the measurement
    m_runs = []
    for r in rdata:
        if r.amplitude_only is not None:
            m_runs.append(None)
        else:
            m_runs.append(_run_observation(r.time, r.roll, r.wave_phase, r.wave.encounter_frequency(0.0), 1e9))
    # a run whose roll grew but is still growing when the record ends has no steady amplitude yet
    building = [j for j, st in enumerate(m_runs) if st is not None and st.onset_found and not st.settled
                and still_growing(rdata[j].time, rdata[j].roll)]
    for j in building:
        notes.append(f"{rdata[j].file}: still building up when the record ends (not settled, still growing; onset at "
                     f"{m_runs[j].onset_time:.0f} s of {rdata[j].time[-1] - rdata[j].time[0]:.0f} s): left out of "
                     "the fit and the gain")
    if building:
        keep = [j for j in range(len(rdata)) if j not in building]
        if not keep:
            raise ValueError(f"no run has settled ({', '.join(r.file for r in rdata)}): the steady amplitudes "
                             "the diagnosis compares are not there yet (longer runs are needed)")
        rdata, m_runs = [rdata[j] for j in keep], [m_runs[j] for j in keep]
    meas = observe(rdata, m_runs, decays, [(d.t_ext, d.x_ext) for d in decays],
                   motions=[_measured_motion(r) for r in rdata])
    sigma = _sigma(meas, floors)
    chi2 = _chi2_from(meas, sigma, prior)
    n_obs = meas.values.size
    say(f"observables: {n_obs} ({len(rdata)} runs, {len(decays)} decays)")
    # baseline (on the rung asked for) and candidates (searched on gz)
    base_gz = _simulate(model, [Variant()], rdata, decays, a_ref, meas, duration=duration_s)[0]
    mapping = None
    base = base_gz
    if on_rung:
        say(f"baseline on {rung}")
        base = _simulate(model, [Variant(rung=rung)], rdata, decays, a_ref, meas, duration=duration_s)[0]
        mapping = RungMapping(base_gz.obs, base.obs)
    chi_base = chi2(base.obs)
    say(f"baseline chi2 {chi_base:.1f}")
    cands: list[Candidate] = []
    for name in names:
        par, _unit, grid = CANDIDATES[name]
        if name == "rung":
            pred = _simulate(model, [variant_for("rung", 0.0)], rdata, decays, a_ref, meas, duration=duration_s)
            chi = np.array([chi2(pred[0].obs)])
            c = Candidate(name, None, 0.0, float(chi[0]), grid, chi, 0, prediction=pred[0])
        else:
            preds = _simulate(model, [variant_for(name, v) for v in grid], rdata, decays, a_ref, meas,
                              duration=duration_s, mapping=mapping)
            chi = np.array([chi2(p.obs) for p in preds])
            best = _refine(grid, chi)
            p_best = _simulate(model, [variant_for(name, best)], rdata, decays, a_ref, meas, duration=duration_s,
                               mapping=mapping)[0]
            chi_best = chi2(p_best.obs)
            i = int(np.argmin(chi))
            if chi[i] < chi_best:
                best, chi_best, p_best = float(grid[i]), float(chi[i]), preds[i]
            c = Candidate(name, par, best, chi_best, grid, chi, 1, prediction=p_best, grid_predictions=preds)
        c.delta_loglik = 0.5 * (chi_base - c.chi2)
        c.score = 2 * c.delta_loglik - c.n_params * math.log(n_obs)
        cands.append(c)
        say(f"{name}: {par or ''} {c.value:.3g}, score {c.score:.1f}")
    cands.sort(key=lambda c: -c.score)
    best = cands[0] if cands else None
    named = best if best is not None and best.score > threshold else None
    if pairs and named is not None and named.parameter is not None:
        p_single = float(stats.chi2.sf(named.chi2, max(n_obs - 1, 1)))
        if p_single < UNEXPLAINED_P:   # one cause leaves too much: the best two at once
            say("pairs")
            pair = _best_pair(model, cands, rdata, decays, a_ref, meas, chi2, chi_base, n_obs, duration_s, mapping)
            if pair is not None and pair.score > named.score + threshold:
                cands.insert(0, pair)
                named = pair
                say(f"pair {pair.cause}: score {pair.score:.1f}")
    chi_search = named.chi2 if named else chi_base
    # confirmation on the rung asked for
    confirmed_on = "gz" if rung == "gz" or not on_rung else rung
    final_rung = "gz"
    if on_rung and named is not None:
        missing = [c for c in _parts(named.cause) if c not in RUNG_HOOKS]
        if not missing:
            v = dataclasses.replace(named_variant(named), rung=rung)
            say(f"confirming {named.cause} on {rung}")
            single = next((c for c in cands if c.pair is None and c.parameter is not None), None)
            check = named.pair is not None and single is not None and single.cause in RUNG_HOOKS
            vs = [v] + ([dataclasses.replace(named_variant(single), rung=rung)] if check else [])
            preds = _simulate(model, vs, rdata, decays, a_ref, meas, duration=duration_s)
            named.prediction, named.chi2 = preds[0], chi2(preds[0].obs)
            if check:   # does the partner still earn its place on the rung?
                chi_single = chi2(preds[1].obs)
                if chi_single - named.chi2 - math.log(n_obs) <= threshold:
                    notes.append(f"the pair {named.cause} found on gz is not better than {single.cause} alone "
                                 f"on {rung} (chi2 {named.chi2:.1f} vs {chi_single:.1f}): {single.cause} named")
                    single.prediction, single.chi2 = preds[1], chi_single
                    named = single
            final_rung = rung
        else:
            confirmed_on = (f"gz, carried to the {rung} baseline (the {rung} rung has no hook for a "
                            f"{' or '.join(missing)} change)")
    elif rung != "gz" and not on_rung:
        confirmed_on = f"gz (the {rung} rung has no hook for the base restoring correction)"
    chi_final = named.chi2 if named else chi_base
    dof = max(n_obs - (named.n_params if named else 0), 1)
    p_value = float(stats.chi2.sf(chi_final, dof))
    cause = named.cause if named else "none"
    if p_value < UNEXPLAINED_P:
        cause = "unexplained"
    final_obs = named.prediction.obs if named else base.obs
    offset, offset_sd = roll_offset(meas, final_obs, sigma, None, prior)
    r = _residuals(meas, final_obs, sigma, offset)
    kinds, owners = list(meas.kinds), list(meas.owner)
    if prior > 0:   # the offset's own prior term: a common mean heel far beyond a sensor's zero shows here
        r = np.append(r, offset / prior)
        kinds.append("roll_offset")
        owners.append("every record (a common mean heel)")
    order = np.argsort(-np.abs(r))[:10]
    remaining = [{"observable": kinds[i], "record": owners[i], "residual_sigma": float(r[i])}
                 for i in order if abs(r[i]) > 3]
    # leave-one-out gain: only for a named cause
    gain = None
    ext = None
    best_candidate = None
    if cause not in ("none", "unexplained"):
        gain = _gain(model, named, rdata, meas, chi2, base, duration_s, a_ref, loo, final_rung,
                     mapping if final_rung == "gz" else None)
        ext = gain.pop("_extended", None)
        say("gain: " + (f"ratio {gain['ratio']:.2f}" if gain.get("ratio") is not None else "not computed"))
    elif cands:
        c = named if named is not None else cands[0]
        best_candidate = {"cause": c.cause, "parameter": c.parameter, "value": c.value,
                          **({"values": {nm: val for _c, nm, val in c.pair}} if c.pair else {}),
                          "score": c.score, "threshold": threshold, "chi2": c.chi2,
                          "why_not_named": ("its fit still leaves the noise model rejected (p < "
                                            f"{UNEXPLAINED_P:g})" if named is not None else
                                            "its score is below the threshold")}
    run_rows = []

    def deg(x):
        return None if not np.isfinite(x) else math.degrees(float(x))

    def sec(x):
        return None if not np.isfinite(x) else float(x)

    for j, rd in enumerate(rdata):
        m, b = meas, base.obs
        run_rows.append({"file": rd.file, "measured_deg": math.degrees(m.run_amplitude[j]),
                         "baseline_deg": math.degrees(b.run_amplitude[j]),
                         "extended_deg": None if ext is None else deg(ext[j]),
                         "baseline_capsized": bool(b.run_capsized[j]), "settled": bool(m.run_settled[j]),
                         # what else the baseline gets wrong (None: not measured, or not grown)
                         "measured_onset_s": sec(m.run_onset[j]), "baseline_onset_s": sec(b.run_onset[j]),
                         "measured_phase_deg": deg(m.run_phase[j]), "baseline_phase_deg": deg(b.run_phase[j]),
                         "measured_mean_deg": deg(m.run_mean[j]), "baseline_mean_deg": deg(b.run_mean[j]),
                         # the branch each prediction is compared on (runs with a large start too)
                         "baseline_branch": (base.branch or [None] * len(rdata))[j],
                         "extended_branch": (None if ext is None or named is None or named.prediction is None
                                             or named.prediction.branch is None else named.prediction.branch[j])})
    evidence = [{"cause": c.cause, "parameter": c.parameter, "value": c.value,
                 **({"values": {name: value for _c, name, value in c.pair}} if c.pair else {}),
                 "delta_loglik": c.delta_loglik,
                 "n_params": c.n_params, "score": c.score} for c in cands]
    params = {named.parameter: named.value} if named and named.parameter and cause != "unexplained" else {}
    if named is not None and named.pair is not None and cause != "unexplained":
        params = {name: value for _c, name, value in named.pair}
    fit = model.fit
    return HullDiagnosis(cause, params, evidence, gain, run_rows, rung, _time.perf_counter() - start,
                         {"baseline": chi_base, "search": chi_search, "final": chi_final, "n_obs": n_obs,
                          "p_value": p_value, "threshold": threshold},
                         remaining, confirmed_on,
                         ({} if fit is None else
                          {"omega0": float(fit.omega0), **{k: float(v) for k, v in dict(fit.damping.coef).items()}}),
                         base.obs, named.prediction.obs if named else None, meas, best_candidate=best_candidate,
                         roll_offset={"estimate_deg": math.degrees(offset), "sd_deg": math.degrees(offset_sd),
                                      "prior_sd_deg": float(offset_prior_deg)},
                         notes=notes)


def _best_pair(model, cands, rdata, decays, a_ref, meas, chi2, chi_base, n_obs, duration,
               mapping=None) -> Candidate | None:
    """The best of the first candidate paired with each other one (module docstring, step 5).

    The first cause's grid is narrowed to the seven values nearest its single fit, the partner's
    is taken whole (its optimum moves once the first is in).
    """
    singles = [c for c in cands if c.parameter is not None]
    if len(singles) < 2:
        return None
    first, best = singles[0], None
    for other in singles[1:]:
        g1, g2 = _near(first.grid, first.value), other.grid
        values = [(a, b) for a in g1 for b in g2]
        variants = [combined(variant_for(first.cause, a), variant_for(other.cause, b)) for a, b in values]
        preds = _simulate(model, variants, rdata, decays, a_ref, meas, duration=duration, mapping=mapping)
        chi = np.array([chi2(p.obs) for p in preds])
        i = int(np.argmin(chi))
        c = Candidate(f"{first.cause}+{other.cause}", None, 0.0, float(chi[i]), np.arange(len(values)), chi, 2,
                      prediction=preds[i], grid_predictions=preds, grid_variants=variants,
                      pair=((first.cause, first.parameter, float(values[i][0])),
                            (other.cause, other.parameter, float(values[i][1]))))
        c.delta_loglik = 0.5 * (chi_base - c.chi2)
        c.score = 2 * c.delta_loglik - 2 * math.log(n_obs)
        if best is None or c.score > best.score:
            best = c
    return best


def _rms(x: np.ndarray) -> float:
    x = x[np.isfinite(x)]
    return float(np.sqrt(np.mean(x**2))) if x.size else float("nan")


def _gain(model, named, rdata, meas, chi2, base, duration, a_ref, do_loo, rung="gz",
          mapping: RungMapping | None = None) -> dict:
    """Leave-one-out gain of a named cause: refit without run *j*, simulate run *j* (on ``rung``).

    With ``mapping`` (a cause the asked rung cannot take) run *j* is simulated on gz and carried
    to the rung's baseline. The runs' LOO variants are simulated in one call per simulator.
    """
    amp_b = base.obs.run_amplitude - meas.run_amplitude
    out = {"ratio": None, "baseline_rms_deg": math.degrees(_rms(amp_b)), "extended_rms_deg": None,
           "onset_gain": None, "phase_gain": None, "loss": None}
    if not do_loo:
        return out
    owners = np.array(meas.owner)
    jobs = []
    for j, rd in enumerate(rdata):
        mask = owners != rd.file
        if named.grid_variants is not None:   # a pair: the best grid point without run j
            chi = [chi2(p.obs, mask) for p in named.grid_predictions]
            v = named.grid_variants[int(np.argmin(chi))]
        elif named.parameter is None:
            v = variant_for(named.cause, 0.0)
        else:   # refit on the other runs and the decays: the grid's predictions without run j
            chi = [chi2(p.obs, mask) for p in named.grid_predictions]
            v = variant_for(named.cause, _refine(named.grid, np.array(chi)))
        if named.cause != "rung":
            v = dataclasses.replace(v, rung=rung)
        jobs.append(v)
    states = _run_jobs(model, [(dataclasses.replace(v, delay_s=0.0), j) for j, v in enumerate(jobs)], rdata, a_ref,
                       duration)
    n = len(rdata)
    ext_amp, ext_on, ext_ph = np.full(n, np.nan), np.full(n, np.nan), np.full(n, np.nan)
    for j, v in enumerate(jobs):
        st = states[(dataclasses.replace(v, delay_s=0.0), j)]
        if st is None:
            ext_amp[j] = math.radians(80.0)
            continue
        ext_amp[j] = float(st.amplitude)
        if np.isfinite(st.phase):
            ext_ph[j] = float(st.phase) + 0.5 * rdata[j].wave.encounter_frequency(0.0) * v.delay_s
        if st.onset_found:
            ext_on[j] = float(st.onset_time) + v.delay_s
    if mapping is not None:
        ext_amp = _carry(ext_amp, mapping.gz.run_amplitude, mapping.rung.run_amplitude)
        ext_on = _carry(ext_on, mapping.gz.run_onset, mapping.rung.run_onset)
        ext_ph = _carry(ext_ph, mapping.gz.run_phase, mapping.rung.run_phase, True)
    e = ext_amp - meas.run_amplitude
    out["extended_rms_deg"] = math.degrees(_rms(e))
    out["ratio"] = out["baseline_rms_deg"] / max(out["extended_rms_deg"], 1e-9)
    out["loss"] = bool(out["ratio"] < 1.0)

    def ratio(b, x):
        rb, rx = _rms(b), _rms(x)
        return None if not (np.isfinite(rb) and np.isfinite(rx)) else rb / max(rx, 1e-9)

    grown = meas.run_amplitude >= GROWN_RAD
    with np.errstate(divide="ignore", invalid="ignore"):
        on_b = np.where(grown, np.log(base.obs.run_onset) - np.log(meas.run_onset), np.nan)
        on_x = np.where(grown, np.log(ext_on) - np.log(meas.run_onset), np.nan)
    ph_b = (base.obs.run_phase - meas.run_phase + 0.5 * math.pi) % math.pi - 0.5 * math.pi
    ph_x = (ext_ph - meas.run_phase + 0.5 * math.pi) % math.pi - 0.5 * math.pi
    out["onset_gain"] = ratio(on_b, on_x)
    out["phase_gain"] = ratio(np.where(grown, ph_b, np.nan), np.where(grown, ph_x, np.nan))
    out["_extended"] = ext_amp
    return out


# -- the confusion matrix ------------------------------------------------------------------------

#: Answers a confusion matrix has columns for (besides the candidates).
ANSWERS_EXTRA = ("none", "unexplained")


def confusion_summary(rows: Sequence[dict]) -> dict:
    """Counts and rates of a confusion campaign (``scripts/hull_confusion.py``'s rows).

    Returns
    -------
    dict
        ``matrix`` {truth label: {answer: count}}; ``false_positive_rate`` (no-effect cases
        naming a cause or "unexplained"), ``none_named_rate`` (no-effect cases naming a cause);
        ``in_menu_correct`` (the one hidden effect named); ``two_effects_one_named`` (at least
        one of the two named), ``two_effects_both_named`` (the pair), ``two_effects_unexplained``; ``out_of_menu_unexplained`` and
        ``out_of_menu_named`` (what they were taken for); ``gain_ratio_median`` over the cases
        with a correct name; the counts behind each rate; the same false-positive and in-menu
        rates on the cases whose truth ran on the 6dof rung (``*_6dof``); the roll-sensor offset's
        estimation error on the no-effect cases (median, largest) [deg].
    """
    matrix: dict[str, dict[str, int]] = {}
    for r in rows:
        label = "+".join(e for e, _m in r["effects"]) if r["kind"] == "two" else (
            r["effects"][0][0] if r["effects"] else "none")
        label = "two effects" if r["kind"] == "two" else label
        if r.get("truth_rung", "gz") not in ("gz", None) and label != "rung":
            label += f" ({r['truth_rung']} truth)"
        matrix.setdefault(label, {})
        matrix[label][r["answer"]] = matrix[label].get(r["answer"], 0) + 1

    def rate(sel, ok) -> tuple[float | None, int, int]:
        chosen = [r for r in rows if sel(r)]
        k = sum(1 for r in chosen if ok(r))
        return (k / len(chosen) if chosen else None), k, len(chosen)

    none = lambda r: r["kind"] == "none"  # noqa: E731
    fp = rate(none, lambda r: r["answer"] != "none")
    named = rate(none, lambda r: r["answer"] not in ANSWERS_EXTRA)
    inm = rate(lambda r: r["kind"] == "in_menu", lambda r: r["answer"] == r["effects"][0][0])
    def parts(answer: str) -> set[str]:
        return set(answer.split("+"))

    two = rate(lambda r: r["kind"] == "two", lambda r: bool(parts(r["answer"]) & {e for e, _ in r["effects"]}))
    two_both = rate(lambda r: r["kind"] == "two", lambda r: parts(r["answer"]) == {e for e, _ in r["effects"]})
    two_u = rate(lambda r: r["kind"] == "two", lambda r: r["answer"] == "unexplained")
    oom_u = rate(lambda r: r["kind"] == "out_of_menu", lambda r: r["answer"] == "unexplained")
    oom_n = rate(lambda r: r["kind"] == "out_of_menu", lambda r: r["answer"] == "none")
    gains = [r["gain"]["ratio"] for r in rows if r["kind"] == "in_menu" and r["answer"] == r["effects"][0][0]
             and r.get("gain") and r["gain"].get("ratio") is not None]
    on6 = lambda r: r.get("truth_rung") == "6dof"  # noqa: E731
    fp6 = rate(lambda r: none(r) and on6(r), lambda r: r["answer"] != "none")
    inm6 = rate(lambda r: r["kind"] == "in_menu" and on6(r), lambda r: r["answer"] == r["effects"][0][0])
    off = [abs(r["roll_offset_deg"] - r["roll_offset_true_deg"]) for r in rows
           if r.get("roll_offset_deg") is not None and r.get("roll_offset_true_deg") is not None
           and r["kind"] == "none"]
    extra = {"false_positive_rate_6dof": fp6[0], "false_positive_6dof": fp6[1:], "in_menu_correct_6dof": inm6[0],
             "in_menu_6dof": inm6[1:],
             "roll_offset_error_deg_median": float(np.median(off)) if off else None,
             "roll_offset_error_deg_max": float(np.max(off)) if off else None}
    return {**extra, "matrix": matrix, "false_positive_rate": fp[0], "false_positive": fp[1:],
            "none_named_rate": named[0], "none_named": named[1:], "in_menu_correct": inm[0],
            "in_menu": inm[1:], "two_effects_one_named": two[0], "two_effects": two[1:],
            "two_effects_both_named": two_both[0],
            "two_effects_unexplained": two_u[0], "out_of_menu_unexplained": oom_u[0],
            "out_of_menu_none": oom_n[0], "out_of_menu": oom_u[1:],
            "gain_ratio_median": float(np.median(gains)) if gains else None, "cases": len(rows)}
