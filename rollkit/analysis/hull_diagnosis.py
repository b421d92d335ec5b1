"""The diagnosis loop on the hull: what the simulation gets wrong, which cause explains it, and the gain.

Given the ship file, calm-water decay records and runs in regular waves (roll and the wave at
the roll axis), :func:`diagnose_hull`

1. builds the **baseline** on the ``gz`` rung (:class:`rollkit.dynamics.hull.GZSimulator`, Smith
   effect on): the viscous roll damping fitted to the decay records less the rung's own
   free-decay damping (``decay``, :func:`rollkit.dynamics.ladder.decay_roll_damping`) or Ikeda's
   (``ikeda``), every run started from its record's first sample in the wave its probe measured
   (amplitude, frequency and phase from :func:`rollkit.core.signals.wave_parameters`);
2. reduces every record to **observables** with one function for measurement and simulation
   alike: per run the steady amplitude, the phase to the wave, the mean heel and the onset time
   (:func:`rollkit.core.signals.steady_state`); per decay the mean offset, the period and the
   logarithmic decrement early and late in the record (from its extrema);
3. scores them in one **Gaussian likelihood**: each observable's standard deviation is
   ``sqrt(σ_record² + σ_model²)`` — ``σ_record`` estimated from the record itself (scatter of the
   extrema, the steady-state fit's standard errors), ``σ_model`` a model-tolerance floor per kind
   of observable calibrated on synthetic no-effect campaigns (:data:`FLOORS`) with a relative
   part fixed by design (:data:`RELATIVE_FLOORS`); decays and runs enter the same sum, each with
   its own noise (the onset is reported and enters the gain, not the likelihood);
4. fits every **candidate cause** (:data:`CANDIDATES`, one parameter each, or none for a rung
   too low) by batched simulation on a grid and a parabolic refinement; its evidence is
   ``score = 2 Δlog L − k ln n`` (the BIC difference against the baseline, ``k`` fitted
   parameters, ``n`` observables); a cause is named when its score passes
   :data:`EVIDENCE_THRESHOLD`, which is calibrated so that at most 5 % of no-effect campaigns
   name one (``scripts/calibrate_hull_diagnosis.py``);
5. answers ``unexplained`` when the best model's χ² is inconsistent with the noise model
   (p < :data:`UNEXPLAINED_P` for ``n − k`` degrees of freedom), and says which observables
   remain off;
6. measures the **gain** run by run with leave-one-out: the named cause's parameter is refitted
   without run *j* and run *j* simulated with it; ``ratio`` = baseline RMS / extended RMS of the
   steady amplitude, with the onset and phase RMS ratios beside it.

The candidate searches run on the ``gz`` rung (cheap: the GZ tables are computed once per wave
and each candidate changes them linearly, :mod:`rollkit.dynamics.restoring`); with
``rung="3dof"`` or ``"6dof"`` the baseline and the named cause are re-simulated on that rung
where the cause exists there (damping causes, the sensor delay, KG as a ship file with that KG)
and the result says where it was confirmed.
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
    "gm_modulation": ("modulation", "1", np.array([-0.6, -0.4, -0.2, 0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.3])),
    "mean_gm_shift": ("mean_shift", "1", np.array([-4.0, -3.0, -2.5, -2.0, -1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0])),
    "gz_shape": ("hardening", "1", np.array([-1.2, -1.0, -0.8, -0.6, -0.4, -0.2, 0.0, 0.2, 0.4, 0.8])),
    "sensor_delay": ("delay_s", "s", np.linspace(-1.0, 3.0, 21)),
    "rung": (None, "", np.array([0.0])),
}
#: Model-tolerance floors σ_model per kind of observable (calibrated on no-effect campaigns,
#: ``scripts/calibrate_hull_diagnosis.py``): amplitude [rad] and relative, phase [rad], mean
#: [rad], decay offset [rad], period [s], log decrement [1].
#: Calibrated on 30 no-effect C11 campaigns (seeds 5000-5029, 2026-12-16): the decay observables'
#: floors came out below their record noise (the 1e-6 are the script's lower bound).
FLOORS = {"amplitude": 0.0008727, "amplitude_rel": 0.1099, "phase": 0.1473, "mean": 3.751e-05,
          "decay_offset": 1e-06, "decay_period": 1e-06, "decay_decrement": 1e-06}
#: Score a cause needs to be named (calibrated: the smallest whole score with at most 5 % of the
#: 30 no-effect calibration campaigns above it — one of 30, 3.3 %).
EVIDENCE_THRESHOLD = 15.0
#: Below this p-value of the best model's χ² the answer is ``unexplained``.
UNEXPLAINED_P = 1e-3
#: Runs below this steady amplitude show no parametric roll (no phase, no onset) [rad].
GROWN_RAD = math.radians(3.0)
#: Half cycles of a decay's early and late period and decrement.
_HALF_CYCLES = 4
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
        height, length = float(ds.attrs["wave_height_m"]), float(ds.attrs["wave_length_m"])
        k = 2 * math.pi / length
        if abs(2.0 * zeta_a / height - 1.0) > 0.15 or abs(omega_e / math.sqrt(g * k) - 1.0) > 0.05:
            raise ValueError(f"{src}: the probe's wave (H {2 * zeta_a:.2f} m, omega {omega_e:.4f} rad/s) is not the "
                             f"test plan's (wave_height_m {height:g}, wave_length_m {length:g})")
        omega_e = math.sqrt(g * k)
    eps = (phase - k * x_g_m * math.cos(heading)) % (2 * math.pi)
    return RunData(src, RegularWave(height, length, heading_rad=heading, phase_rad=eps), r0,
                   t, roll, wave_phase=float(phase))


def amplitude_runs(amplitudes_rad: Sequence[float], waves: Sequence[RegularWave], *, sigma_rad: float,
                   names: Sequence[str] | None = None, roll0_rad: float = math.radians(2.0)) -> list[RunData]:
    """Runs known only by their steady amplitude (e.g. Table 2's measured ones)."""
    names = list(names) if names is not None else [f"run{i + 1}" for i in range(len(waves))]
    return [RunData(n, w, roll0_rad, amplitude_only=float(a), amplitude_sigma=float(sigma_rad))
            for n, w, a in zip(names, waves, amplitudes_rad)]


def _run_observation(t, roll, wave_phase, omega_e, capsize):
    if np.max(np.abs(roll)) >= capsize:
        return None
    return steady_state(t, roll, omega_e, wave_phase=wave_phase)


def observe(runs: Sequence[RunData], run_obs: Sequence, decays: Sequence[DecayData],
            decay_ext: Sequence[tuple[np.ndarray, np.ndarray]], measured: "Observations | None" = None,
            phase_shift: np.ndarray | float = 0.0, onset_shift: float = 0.0) -> Observations:
    """Flatten steady states and decay extrema into the observable vector.

    With ``measured`` given, the phase and onset enter only where the measurement has them
    (grown runs), so the vectors of measurement and prediction line up element by element.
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
RELATIVE_FLOORS = {"mean": "amplitude_rel", "decay_offset": "amplitude_rel", "decay_period": 0.002,
                   "decay_decrement": 0.05, "amplitude": "amplitude_rel"}


def _sigma(meas: Observations, floors: dict[str, float]) -> np.ndarray:
    """Each observable's standard deviation: record noise, absolute and relative model floors."""
    fl = np.array([floors[k] for k in meas.kinds])
    rel = np.array([0.0 if k not in RELATIVE_FLOORS else (floors[RELATIVE_FLOORS[k]] if isinstance(
        RELATIVE_FLOORS[k], str) else RELATIVE_FLOORS[k]) for k in meas.kinds])
    fl = np.hypot(fl, rel * np.abs(np.nan_to_num(meas.values)))
    return np.hypot(meas.sigma_record, fl)


def _residuals(meas: Observations, pred: Observations, sigma: np.ndarray) -> np.ndarray:
    d = pred.values - meas.values
    ph = np.array([k == "phase" for k in meas.kinds])
    d[ph] = (d[ph] + 0.5 * math.pi) % math.pi - 0.5 * math.pi   # ψ is defined mod π
    big = 10.0   # a prediction without the observable (not grown, no onset): a fixed large miss
    r = d / sigma
    r[~np.isfinite(r)] = big
    return r


# -- the model family ----------------------------------------------------------------------------

@dataclass(frozen=True)
class Variant:
    """One member of the model family: a restoring change, a damping change, a delay, a rung."""

    restoring: RestoringChange = field(default_factory=RestoringChange)
    damping_growth: float = 0.0
    bilge_keel: float = 1.0
    delay_s: float = 0.0
    rung: str = "gz"


def variant_for(cause: str | None, value: float) -> Variant:
    """The variant of a candidate at a parameter value."""
    if cause in (None, "none"):
        return Variant()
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
    """Two variants at once (restoring changes and delays add, damping factors multiply)."""
    return Variant(restoring=a.restoring.combined(b.restoring), damping_growth=a.damping_growth + b.damping_growth,
                   bilge_keel=a.bilge_keel * b.bilge_keel, delay_s=a.delay_s + b.delay_s, rung=a.rung)


def _near(grid: np.ndarray, value: float, n: int = 7) -> np.ndarray:
    """The ``n`` values of ``grid`` and ``value`` nearest to ``value``, sorted."""
    vals = np.unique(np.r_[grid, value])
    return np.sort(vals[np.argsort(np.abs(vals - value))[:n]])


class HullModel:
    """The analyst's model on the gz rung and its variants (module docstring, steps 1 and 4)."""

    def __init__(self, ship: Ship, radiation: RadiationModel, decay_records: Sequence[xr.Dataset], *,
                 roll_damping: str = "decay", capsize_angle_rad: float = math.radians(80.0),
                 gz: GZSimulator | None = None, base_restoring: RestoringChange | None = None) -> None:
        from rollkit.analysis.decay import fit_decay
        from rollkit.analysis.table2 import decay_coefficients
        from rollkit.dynamics.ladder import roll_damping_for
        if roll_damping not in ("decay", "ikeda"):
            raise ValueError(f"roll_damping must be 'decay' or 'ikeda', got {roll_damping!r}")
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
        self.fit = fit_decay(list(decay_records), ode=False)
        self.coefficients = decay_coefficients(self.fit)
        self._base: dict[tuple, ViscousRollDamping] = {}
        self._roll_damping_for = roll_damping_for
        self._hull: dict[str, HullSimulator] = {}

    def simulator(self, rung: str, kg_m: float = 0.0):
        """The rung's simulator; on 3dof/6dof a KG change is a ship file with that KG (built once per value)."""
        if rung == "gz":
            return self.gz
        key = (rung, round(float(kg_m), 9))
        if key not in self._hull:
            ship = self.ship if not kg_m else dataclasses.replace(self.ship, kg_m=float(self.ship.kg_m) + float(kg_m))
            self._hull[key] = HullSimulator(ship, rung, radiation_model=self.rad, capsize_angle_rad=self.capsize,
                                            smith=True)
        return self._hull[key]

    def base_damping(self, omega: float, rung: str = "gz") -> ViscousRollDamping:
        """The baseline viscous damping at a roll frequency (decay: the same at every frequency)."""
        key = (rung, None if self.roll_damping == "decay" else round(omega, 10))
        if key not in self._base:
            if self.roll_damping == "decay":
                self._base[key] = self._roll_damping_for("decay", self.ship, self.rad, omega=self.omega0,
                                                         coefficients=self.coefficients,
                                                         simulator=self.simulator(rung))
            else:
                self._base[key] = self._roll_damping_for("ikeda", self.ship, self.rad, omega=omega)
        return self._base[key]

    def damping(self, v: Variant, omega: float, a_ref: float, rung: str = "gz") -> ViscousRollDamping:
        """The variant's viscous damping at a roll frequency (``a_ref``: the decays' largest amplitude)."""
        base = self.base_damping(omega, rung)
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


def _simulate(model: HullModel, variants: Sequence[Variant], runs: Sequence[RunData], decays: Sequence[DecayData],
              a_ref: float, measured: Observations | None, *, duration: float,
              run_subset: Sequence[int] | None = None) -> list[Prediction]:
    """Observables of a batch of variants (same rung) for all runs and decays.

    Variants that differ only in the sensor delay share one simulation (the delay shifts the
    phase and onset analytically); those with the same restoring share one call per wave.
    """
    rung = variants[0].rung
    idx = list(range(len(runs))) if run_subset is None else list(run_subset)
    keys = {}
    for v in variants:
        keys.setdefault(dataclasses.replace(v, delay_s=0.0), None)
    uniq = list(keys)
    run_obs = {u: [None] * len(runs) for u in uniq}
    dec_ext = {u: [None] * len(decays) for u in uniq}
    sim0 = model.simulator(rung)
    groups: dict[RestoringChange, list[Variant]] = {}
    for u in uniq:
        groups.setdefault(u.restoring, []).append(u)
    period = 2 * math.pi / model.omega0
    for restoring, members in groups.items():
        if rung == "gz":
            sim = sim0.with_restoring(model.base_restoring.combined(restoring))
        else:
            only_kg = dataclasses.replace(restoring, kg_m=0.0).is_identity and model.base_restoring.is_identity
            if not only_kg:
                raise ValueError(f"the {rung} rung takes a KG change only (no GZ correction hook)")
            sim = model.simulator(rung, restoring.kg_m)
        if rung == "gz":
            for j in idx:
                r = runs[j]
                omega = model.gz.roll_frequency(r.wave)
                dampers = [model.damping(u, omega, a_ref, rung) for u in members]
                dur = duration if r.time is None else float(r.time[-1] - r.time[0])
                t, rolls, _cap = sim.simulate(r.wave, duration_s=dur, roll0_rad=np.full(len(members), r.roll0),
                                              roll_damping=dampers, arrays=True)
                for b, u in enumerate(members):
                    roll = rolls[b]
                    run_obs[u][j] = _run_observation(t, roll, r.wave_phase, r.wave.encounter_frequency(0.0),
                                                     model.capsize)
        else:   # one batch: every (variant, run)
            pairs = [(u, j) for u in members for j in idx]
            dur = max(duration if runs[j].time is None else float(runs[j].time[-1] - runs[j].time[0]) for j in idx)
            ds = sim.simulate(waves=[runs[j].wave for _u, j in pairs], duration_s=dur,
                              roll0_rad=np.array([runs[j].roll0 for _u, j in pairs]),
                              roll_damping=[model.damping(u, model.gz.roll_frequency(runs[j].wave), a_ref, rung)
                                            for u, j in pairs], analyse=False)
            t = ds["time"].values
            for b, (u, j) in enumerate(pairs):
                roll = ds["roll"].values[b]
                run_obs[u][j] = _run_observation(t, roll, runs[j].wave_phase, runs[j].wave.encounter_frequency(0.0),
                                                 model.capsize)
        # decays: calm water, released at rest at the first measured extremum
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
            dec_ext[u][di] = (te[:n], xe[:n]) if te.size >= n else (np.array([]), np.array([]))
    out = []
    for v in variants:
        u = dataclasses.replace(v, delay_s=0.0)
        shift = np.array([0.5 * r.wave.encounter_frequency(0.0) * v.delay_s for r in runs])
        ro = [run_obs[u][j] if j in idx else None for j in range(len(runs))]
        obs = observe(runs, ro, decays, dec_ext[u], measured, phase_shift=shift, onset_shift=v.delay_s)
        out.append(Prediction(obs))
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
    """The result of :func:`diagnose_hull` (:meth:`to_dict` is the CLI's JSON)."""

    cause: str
    parameters: dict
    evidence: list[dict]
    gain: dict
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

    def to_dict(self) -> dict:
        return {"cause": self.cause, "parameters": self.parameters, "evidence": self.evidence, "gain": self.gain,
                "runs": self.runs, "rung": self.rung, "wall_s": self.wall_s, "chi2": self.chi2,
                "remaining": self.remaining, "confirmed_on": self.confirmed_on, "decay_fit": self.decay_fit,
                "synthetic_warning": "the ship file is a reconstruction; decay records and runs may be synthetic"}


def _chi2(meas: Observations, pred: Observations, sigma: np.ndarray, mask: np.ndarray | None = None) -> float:
    r = _residuals(meas, pred, sigma)
    if mask is not None:
        r = r[mask]
    return float(np.sum(r**2))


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


def diagnose_hull(ship: Ship, decay_records: Sequence[xr.Dataset], runs: Sequence[xr.Dataset | RunData], *,
                  radiation: RadiationModel | None = None, rung: str = "gz", roll_damping: str = "decay",
                  candidates: Sequence[str] | None = None, floors: dict[str, float] | None = None,
                  threshold: float | None = None, loo: bool = True, model: HullModel | None = None,
                  duration_s: float = 1200.0, progress: Callable[[str], None] | None = None,
                  base_restoring: RestoringChange | None = None, pairs: bool = True) -> HullDiagnosis:
    """Diagnose what the hull simulation gets wrong against decays and runs (module docstring).

    Parameters
    ----------
    ship : Ship
        The analyst's ship file.
    decay_records : sequence of xarray.Dataset
        Calm-water decays (``time``, ``roll``; ``t_release_s`` attribute when held before release).
    runs : sequence of xarray.Dataset or RunData
        Runs in waves (``time``, ``roll``, ``wave`` at the roll axis; zero speed), or
        :func:`amplitude_runs` (steady amplitudes only).
    radiation : RadiationModel, optional
        Zero-speed radiation (built when absent).
    rung : {"gz", "3dof", "6dof"}
        The rung the answer is confirmed on (the candidate searches run on ``gz``).
    roll_damping : {"decay", "ikeda"}
    candidates : sequence of str, optional
        Subset of :data:`CANDIDATES` (default all).
    floors, threshold : optional
        Override :data:`FLOORS`, :data:`EVIDENCE_THRESHOLD` (calibration).
    loo : bool
        Compute the leave-one-out gain.
    model : HullModel, optional
        A prebuilt model (reuses its GZ tables).
    duration_s : float
        Simulated length of amplitude-only runs [s].
    progress : callable, optional
        Called with a short message as each step finishes.
    base_restoring : RestoringChange, optional
        The analyst's correction of the ship file's restoring (gz rung), e.g. the C11 campaign's
        (:func:`rollkit.lab.hull_tank.c11_table2_truth`); candidates are changes on top of it.
    pairs : bool
        When the best single cause leaves residuals the noise model rejects, also fit the best
        cause together with each other candidate (7 values of the first × the partner's grid);
        the pair is named ``"a+b"`` when its score beats the single cause's by more than the
        threshold.
    """
    start = _time.perf_counter()
    if rung not in ("gz", "3dof", "6dof"):
        raise ValueError(f"rung must be gz, 3dof or 6dof, got {rung!r}")
    names = list(CANDIDATES) if candidates is None else list(candidates)
    unknown = [c for c in names if c not in CANDIDATES]
    if unknown:
        raise ValueError(f"unknown candidate cause(s) {unknown}; known: {', '.join(CANDIDATES)}")
    floors = {**FLOORS, **(floors or {})}
    threshold = EVIDENCE_THRESHOLD if threshold is None else float(threshold)
    say = progress or (lambda _m: None)
    if model is None:
        radiation = radiation if radiation is not None else RadiationModel.from_ship(ship, 0.0)
        model = HullModel(ship, radiation, decay_records, roll_damping=roll_damping, base_restoring=base_restoring)
    if "rung" in names and not model.base_restoring.is_identity:
        names.remove("rung")   # the 3dof rung has no hook for the base correction
        say("candidate rung left out: the 3dof rung cannot take the base restoring correction")
    period = 2 * math.pi / model.omega0
    decays = [read_decay(ds, period) for ds in decay_records]
    x_g = float(ship.lcg) - 0.5 * float(ship.lpp_m)
    rdata = [r if isinstance(r, RunData) else read_run(r, x_g) for r in runs]
    a_ref = max(float(np.max(np.abs(d.x_ext - np.median(d.x_ext)))) for d in decays)
    # the measurement
    m_runs = []
    for r in rdata:
        if r.amplitude_only is not None:
            m_runs.append(None)
        else:
            m_runs.append(_run_observation(r.time, r.roll, r.wave_phase, r.wave.encounter_frequency(0.0), 1e9))
    meas = observe(rdata, m_runs, decays, [(d.t_ext, d.x_ext) for d in decays])
    sigma = _sigma(meas, floors)
    n_obs = meas.values.size
    say(f"observables: {n_obs} ({len(rdata)} runs, {len(decays)} decays)")
    # baseline and candidates on gz
    base = _simulate(model, [Variant()], rdata, decays, a_ref, meas, duration=duration_s)[0]
    chi_base = _chi2(meas, base.obs, sigma)
    say(f"baseline chi2 {chi_base:.1f}")
    cands: list[Candidate] = []
    for name in names:
        par, _unit, grid = CANDIDATES[name]
        if name == "rung":
            pred = _simulate(model, [variant_for("rung", 0.0)], rdata, decays, a_ref, meas, duration=duration_s)
            chi = np.array([_chi2(meas, pred[0].obs, sigma)])
            c = Candidate(name, None, 0.0, float(chi[0]), grid, chi, 0, prediction=pred[0])
        else:
            preds = _simulate(model, [variant_for(name, v) for v in grid], rdata, decays, a_ref, meas,
                              duration=duration_s)
            chi = np.array([_chi2(meas, p.obs, sigma) for p in preds])
            best = _refine(grid, chi)
            p_best = _simulate(model, [variant_for(name, best)], rdata, decays, a_ref, meas, duration=duration_s)[0]
            chi_best = _chi2(meas, p_best.obs, sigma)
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
            pair = _best_pair(model, cands, rdata, decays, a_ref, meas, sigma, chi_base, n_obs, duration_s)
            if pair is not None and pair.score > named.score + threshold:
                cands.insert(0, pair)
                named = pair
                say(f"pair {pair.cause}: score {pair.score:.1f}")
    chi_final = named.chi2 if named else chi_base
    dof = max(n_obs - (named.n_params if named else 0), 1)
    p_value = float(stats.chi2.sf(chi_final, dof))
    cause = named.cause if named else "none"
    if p_value < UNEXPLAINED_P:
        cause = "unexplained"
    final_obs = named.prediction.obs if named else base.obs
    r = _residuals(meas, final_obs, sigma)
    order = np.argsort(-np.abs(r))[:10]
    remaining = [{"observable": meas.kinds[i], "record": meas.owner[i], "residual_sigma": float(r[i])}
                 for i in order if abs(r[i]) > 3]
    # confirmation on the rung asked for
    confirmed_on = "gz"
    if rung != "gz":
        confirmable = model.base_restoring.is_identity and (cause in ("none", "unexplained") or (
            named and named.cause in ("damping_large_amplitude", "bilge_keel", "sensor_delay", "kg")))
        if confirmable:
            v = variant_for(named.cause if named else None, named.value if named else 0.0)
            v = dataclasses.replace(v, rung=rung)
            base = _simulate(model, [Variant(rung=rung)], rdata, decays, a_ref, meas, duration=duration_s)[0]
            if named:
                named.prediction = _simulate(model, [v], rdata, decays, a_ref, meas, duration=duration_s)[0]
            confirmed_on = rung
        else:
            what = "a base restoring correction" if not model.base_restoring.is_identity else f"a {named.cause} change"
            confirmed_on = f"gz (the {rung} rung has no hook for {what})"
    # leave-one-out gain
    final_rung = rung if confirmed_on == rung else "gz"
    gain = _gain(model, named, rdata, decays, a_ref, meas, sigma, base, duration_s, loo and named is not None,
                 final_rung)
    say("gain: " + (f"ratio {gain['ratio']:.2f}" if gain.get("ratio") is not None else "none"))
    ext = gain.pop("_extended", None)
    run_rows = []

    def deg(x):
        return None if not np.isfinite(x) else math.degrees(float(x))

    def sec(x):
        return None if not np.isfinite(x) else float(x)

    for j, rd in enumerate(rdata):
        m, b = meas, base.obs
        run_rows.append({"file": rd.file, "measured_deg": math.degrees(m.run_amplitude[j]),
                         "baseline_deg": math.degrees(b.run_amplitude[j]),
                         "extended_deg": None if ext is None else math.degrees(ext[j]),
                         "baseline_capsized": bool(b.run_capsized[j]), "settled": bool(m.run_settled[j]),
                         # what else the baseline gets wrong (None: not measured, or not grown)
                         "measured_onset_s": sec(m.run_onset[j]), "baseline_onset_s": sec(b.run_onset[j]),
                         "measured_phase_deg": deg(m.run_phase[j]), "baseline_phase_deg": deg(b.run_phase[j]),
                         "measured_mean_deg": deg(m.run_mean[j]), "baseline_mean_deg": deg(b.run_mean[j])})
    evidence = [{"cause": c.cause, "parameter": c.parameter, "value": c.value,
                 **({"values": {name: value for _c, name, value in c.pair}} if c.pair else {}),
                 "delta_loglik": c.delta_loglik,
                 "n_params": c.n_params, "score": c.score} for c in cands]
    params = {named.parameter: named.value} if named and named.parameter else {}
    if named is not None and named.pair is not None:
        params = {name: value for _c, name, value in named.pair}
    fit = model.fit
    return HullDiagnosis(cause, params, evidence, gain, run_rows, rung, _time.perf_counter() - start,
                         {"baseline": chi_base, "final": chi_final, "n_obs": n_obs, "p_value": p_value,
                          "threshold": threshold},
                         remaining, confirmed_on,
                         {"omega0": float(fit.omega0), **{k: float(v) for k, v in dict(fit.damping.coef).items()}},
                         base.obs, named.prediction.obs if named else None, meas)


def _best_pair(model, cands, rdata, decays, a_ref, meas, sigma, chi_base, n_obs, duration) -> Candidate | None:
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
        preds = _simulate(model, variants, rdata, decays, a_ref, meas, duration=duration)
        chi = np.array([_chi2(meas, p.obs, sigma) for p in preds])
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


def _gain(model, named, rdata, decays, a_ref, meas, sigma, base, duration, do_loo, rung="gz") -> dict:
    amp_b = base.obs.run_amplitude - meas.run_amplitude
    out = {"ratio": None, "baseline_rms_deg": math.degrees(_rms(amp_b)), "extended_rms_deg": None,
           "onset_gain": None, "phase_gain": None}
    if not do_loo:
        return out
    ext_amp = np.full(len(rdata), np.nan)
    ext_on = np.full(len(rdata), np.nan)
    ext_ph = np.full(len(rdata), np.nan)
    owners = np.array(meas.owner)
    for j, rd in enumerate(rdata):
        mask = owners != rd.file
        if named.grid_variants is not None:   # a pair: the best grid point without run j
            chi = [_chi2(meas, p.obs, sigma, mask) for p in named.grid_predictions]
            v = named.grid_variants[int(np.argmin(chi))]
        elif named.parameter is None:
            v = variant_for(named.cause, 0.0)
        else:   # refit on the other runs and the decays: the grid's predictions without run j
            chi = [_chi2(meas, p.obs, sigma, mask) for p in named.grid_predictions]
            v = variant_for(named.cause, _refine(named.grid, np.array(chi)))
        if named.cause != "rung":
            v = dataclasses.replace(v, rung=rung)
        p = _simulate(model, [v], rdata, decays, a_ref, meas, duration=duration, run_subset=[j])[0]
        ext_amp[j], ext_on[j], ext_ph[j] = p.obs.run_amplitude[j], p.obs.run_onset[j], p.obs.run_phase[j]
    e = ext_amp - meas.run_amplitude
    out["extended_rms_deg"] = math.degrees(_rms(e))
    out["ratio"] = out["baseline_rms_deg"] / max(out["extended_rms_deg"], 1e-9)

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
        with a correct name; the counts behind each rate.
    """
    matrix: dict[str, dict[str, int]] = {}
    for r in rows:
        label = "+".join(e for e, _m in r["effects"]) if r["kind"] == "two" else (
            r["effects"][0][0] if r["effects"] else "none")
        label = "two effects" if r["kind"] == "two" else label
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
             and r["gain"].get("ratio") is not None]
    return {"matrix": matrix, "false_positive_rate": fp[0], "false_positive": fp[1:],
            "none_named_rate": named[0], "none_named": named[1:], "in_menu_correct": inm[0],
            "in_menu": inm[1:], "two_effects_one_named": two[0], "two_effects": two[1:],
            "two_effects_both_named": two_both[0],
            "two_effects_unexplained": two_u[0], "out_of_menu_unexplained": oom_u[0],
            "out_of_menu_none": oom_n[0], "out_of_menu": oom_u[1:],
            "gain_ratio_median": float(np.median(gains)) if gains else None, "cases": len(rows)}
