"""The ``rollkit`` command: a thin layer over the library.

Bad input exits with status 2 and a one-line message on stderr.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence

from rollkit.cli.common import (PROGRESS_DELAY_S, _check_out, _finite, _print_json, _radiation_model, _read_decay,
                                 _read_options, _refuse_ship_changes, cache_dir, course_flag, hull_forces,
                                 read_roll_damping_file)

__all__ = ["build_parser", "cache_dir", "main", "read_roll_damping_file"]

EXIT_BAD_INPUT = 2


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, status 2 (argparse's own convention)
        command = self.prog.partition(" ")[2]  # "decay fit" in a subcommand's parser, else ""
        where = f"{command}: " if command else ""
        self.exit(EXIT_BAD_INPUT, f"rollkit: error: {where}{message}\n")


def _print_decay_summary(result: dict) -> None:
    deg = 180.0 / math.pi
    print(f"natural frequency omega0 = {result['omega0']:.5f} rad/s "
          f"(T0 = {result['natural_period_s']:.4f} s, ± {result['omega0_stderr']:.2g} rad/s)")
    print(f"damping model {result['model']} ({result['selected_by']})")
    se = result["stderr"]
    print(f"  nu    = {result['nu']:.6g} ± {se['nu']:.2g} 1/s")
    print(f"  alpha = {result['alpha']:.6g} ± {se['alpha']:.2g} 1/rad")
    print(f"  beta  = {result['beta']:.6g} ± {se['beta']:.2g} s/rad^2")
    lo, hi = result["amplitude_range"]
    print(f"  rmse {result['rmse']:.3g} 1/s over A = {lo:.4f}–{hi:.4f} rad "
          f"({lo * deg:.2f}–{hi * deg:.2f} deg), {len(result['half_cycles'])} half cycles")
    sig = "significant" if result["backbone_significant"] else "not significant"
    print(f"backbone k3 = {result['k3']:.4g} ± {result['k3_stderr']:.2g} 1/rad^2 ({sig})")
    print(f"static offset {result['offset_deg']:.4f} deg")
    print("model selection:")
    for row in result["selection"]:
        mark = "*" if row["selected"] else " "
        print(f"  {mark} {row['model']:<4} BIC {row['bic']:10.2f}  rmse {row['rmse']:.3g}  "
              f"loo-rmse {row['loo_rmse']:.3g}")
    if "ode_fit" in result:
        o = result["ode_fit"]
        print(f"ODE time-series fit ({o['model']}): omega0 {o['omega0']:.5f} rad/s, nu {o['nu']:.4g}, "
              f"alpha {o['alpha']:.4g}, beta {o['beta']:.4g}, k3 {o['k3']:.4g}, R² {o['r2']:.6f}")
    print("records:")
    for r in result["records"]:
        print(f"  {r['file']}: window {r['t_start']:.2f}–{r['t_end']:.2f} s, {r['n_half_cycles']} half "
              f"cycles, ends: {r['end_reason']}, offset {r['offset_deg']:.3f} deg")


def _check_cutoff(args: argparse.Namespace) -> None:
    value = args.cutoff_hz
    if value is not None and not (math.isfinite(value) and value > 0):
        raise ValueError(f"--cutoff-hz = {value:g}: expected a finite cutoff frequency > 0 Hz")


def _decay_fit(args: argparse.Namespace) -> int:
    from rollkit.analysis import decay
    from rollkit.core import io

    _check_cutoff(args)
    records = [io.read_record(p, **_read_options(args)) for p in args.records]
    fit = decay.fit_decay(records, model=args.model, cutoff_hz=args.cutoff_hz)
    result = _finite(fit.to_dict())
    if args.json:
        _print_json(result)
    else:
        _print_decay_summary(result)
    return 0


#: Plausible inputs of ``simulate`` (ship or model scale).
MAX_WAVE_AMPLITUDE_M = 20.0  # a 40 m wave height, beyond any recorded sea state
MAX_ROLL0_DEG = 90.0
MIN_ENCOUNTER_PERIODS = 4.0  # a steady amplitude needs a few response cycles


def _model_for_simulation(args: argparse.Namespace):
    from rollkit.analysis import decay
    from rollkit.analysis import diagnose

    spec = diagnose.ModelSpec.read(args.model)
    needs_decay = spec.omega0 is None or spec.damping == "decay"
    if needs_decay and not args.decay:
        raise ValueError(f"{args.model}: omega0 null or damping \"decay\" needs decay records (--decay D.csv ...)")
    if needs_decay:
        fit = decay.fit_decay(_read_decay(args.decay, args), cutoff_hz=args.cutoff_hz)
        return spec, diagnose.build_baseline(spec, fit).model()
    from rollkit.damping.models import PolynomialDamping
    from rollkit.dynamics.mathieu import MathieuModel

    diagnose.check_damping(spec.damping, spec.omega0, spec.source)
    return spec, MathieuModel(omega0=spec.omega0, h_per_m=spec.h_per_m, k3=spec.k3,
                              damping=PolynomialDamping(**spec.damping))


def _check_simulate_flags(args: argparse.Namespace) -> None:
    def need(flag: str, value: float, ok: bool, expected: str) -> None:
        if not (math.isfinite(value) and ok):
            raise ValueError(f"{flag} = {value:g}: expected {expected}")

    a, te, dur, r0 = args.wave_amplitude_m, args.encounter_period_s, args.duration_s, args.roll0_deg
    need("--wave-amplitude-m", a, 0 < a <= MAX_WAVE_AMPLITUDE_M,
         f"a wave amplitude in (0, {MAX_WAVE_AMPLITUDE_M:g}] m (without a wave there is no parametric excitation)")
    need("--encounter-period-s", te, te > 0, "an encounter period > 0 s")
    need("--duration-s", dur, dur > 0, "a duration > 0 s")
    need("--duration-s", dur, dur >= MIN_ENCOUNTER_PERIODS * te,
         f"at least {MIN_ENCOUNTER_PERIODS:g} encounter periods ({MIN_ENCOUNTER_PERIODS * te:g} s) for a steady amplitude")
    need("--roll0-deg", r0, abs(r0) < MAX_ROLL0_DEG, f"an initial roll with |roll0| < {MAX_ROLL0_DEG:g} deg")


def _progress_wanted(args: argparse.Namespace) -> bool:
    """A progress bar on stderr only for a person watching (a TTY) who did not ask for --quiet."""
    if getattr(args, "quiet", False):
        return False
    try:
        return bool(sys.stderr.isatty())
    except (AttributeError, ValueError):
        return False


def _simulation_summary(run, attrs) -> dict:
    """The ``simulate`` result: no steady amplitude, phase or onset where there is none."""
    from rollkit.dynamics.mathieu import steady_state  # noqa: F401 -- the definitions behind the flags

    deg = math.degrees
    capsized = bool(run["capsized"])
    settled = bool(run["settled"]) and not capsized
    amplitude = float(run["steady_amplitude"])
    at_rest = settled and amplitude <= 1e-3  # steady_state's atol: decayed to rest
    onset = bool(run["onset_found"]) and not capsized
    return {
        "capsized": capsized,
        "capsize_time_s": float(run["capsize_time"]) if capsized else None,
        "settled": settled,
        "steady_amplitude_deg": deg(amplitude) if settled else None,
        "phase_deg": deg(float(run["phase"])) if settled and not at_rest else None,
        "roll_mean_deg": deg(float(run["roll_mean"])) if settled else None,
        "onset_time_s": float(run["onset_time"]) if onset else None,
        "growth_rate_per_s": float(run["growth_rate"]) if not capsized else None,
        "final_amplitude_deg": deg(amplitude) if not capsized and not settled else None,
        "max_roll_deg": deg(float(abs(run["roll"]).max())),
        "capsize_angle_deg": deg(float(run["capsize_angle"])),
        "duration_s": float(attrs["duration_s"]),
    }


def _simulation_text(result: dict) -> str:
    if result["capsized"]:
        return (f"capsized at t = {result['capsize_time_s']:.1f} s (|roll| passed the capsize angle "
                f"{result['capsize_angle_deg']:.1f} deg): no steady amplitude, phase or onset")
    if not result["settled"]:
        return (f"not settled by t = {result['duration_s']:g} s: amplitude {result['final_amplitude_deg']:.2f} deg "
                "over the last part and still changing; no steady amplitude or phase (simulate longer)")
    if result["phase_deg"] is None:
        return (f"no parametric roll: the roll decays to rest (amplitude {result['steady_amplitude_deg']:.2g} deg)")
    onset = (f"onset at {result['onset_time_s']:.0f} s" if result["onset_time_s"] is not None
             else "no onset (the roll did not grow from its initial value)")
    return (f"steady amplitude {result['steady_amplitude_deg']:.2f} deg, phase {result['phase_deg']:.1f} deg "
            f"against the wave, {onset}")


def _simulate(args: argparse.Namespace) -> int:
    _check_simulate_flags(args)
    _check_cutoff(args)
    _check_out(args.out)

    from rollkit.core import io
    from rollkit.dynamics.mathieu import SimulationTooLarge, simulate

    spec, model = _model_for_simulation(args)
    q = float(model.h_per_m) * args.wave_amplitude_m
    from rollkit.analysis.diagnose import MAX_MODULATION

    if not abs(q) <= MAX_MODULATION:
        raise ValueError(f"{args.model}: h_per_m = {float(model.h_per_m):g} 1/m with --wave-amplitude-m "
                         f"{args.wave_amplitude_m:g} gives a GM modulation h*zeta_a = {q:g}; expected "
                         f"|h*zeta_a| <= {MAX_MODULATION:g} (GM between {1 - MAX_MODULATION:g} and "
                         f"{1 + MAX_MODULATION:g} times its calm value)")
    try:
        ds = simulate(model, args.wave_amplitude_m, args.encounter_period_s, args.duration_s,
                      roll0_rad=math.radians(args.roll0_deg), progress=_progress_wanted(args),
                      progress_delay_s=PROGRESS_DELAY_S)
    except SimulationTooLarge as exc:
        raise ValueError(f"--duration-s = {args.duration_s:g}: the run would store {exc.n_samples} samples, about "
                         f"{exc.needed_bytes / 1024**3:.3g} GiB (limit {exc.limit_bytes / 1024**3:.3g} GiB); "
                         f"expected at most about {exc.max_duration_s:.4g} s") from None
    run = ds.isel(run=0) if "run" in ds.dims else ds
    result = _simulation_summary(run, ds.attrs)
    if args.out:
        trace = run[["roll", "wave"]]
        if args.out.endswith(".nc"):
            io.write_netcdf(ds, args.out)
        else:
            io.write_csv(trace, args.out)
    if args.json:
        _print_json(_finite(result))
    else:
        print(_simulation_text(result))
    return 0


# ---------------------------------------------------------------------------------------------
# simulate --ship: the hull rungs (gz, 3dof, 6dof)

#: Plausible inputs of ``simulate --ship``.
SHIP_MAX_SPEED_KN = 30.0
SHIP_MAX_ROLL0_DEG = 80.0  # the hull rungs' capsize angle
SHIP_MAX_DT_S = 2.0
SHIP_DEFAULT_DURATION_S = 1500.0
SHIP_DEFAULT_ROLL0_DEG = 2.0
#: Float arrays per output sample alive at a hull run's peak, inside the Dataset's assembly and
#: analysis (rollkit.dynamics.result.ladder_dataset): the trajectory (6), the gz rung's roll
#: column (1), the time (1), the wave at G (1), the Dataset's contiguous copies of the six
#: motions (6) and up to ten temporaries of the steady-state analysis over the roll record
#: (about 8 measured; the output writers after the run need fewer: benchmarks/bench_memory.py).
_SHIP_ARRAYS_PER_SAMPLE = 6 + 1 + 1 + 1 + 6 + 10
#: The process before a run's samples, counted in its estimate: the interpreter, NumPy, xarray,
#: numba's compiled loops, the ship, its radiation model and GZ tables (0.29-0.34 GiB of peak
#: RSS measured at 600 s, every rung: benchmarks/bench_memory.py).
_SHIP_PROCESS_BYTES = 512 * 1024**2
#: The shortest sample interval over the target one, with the default step: the simulators sample
#: every ``stride = max(1, round(target / dt))`` steps and ``stride * dt / target`` is smallest,
#: 2/3, just below ``target / dt = 1.5`` (the default step is not known before the radiation model).
_SHIP_MIN_SAMPLE_FRACTION = 2.0 / 3.0


def ship_memory_estimate(duration_s: float, dt_s: float | None = None) -> tuple[int, int, float]:
    """Samples, peak memory and the longest duration that fits of one ``simulate --ship`` run.

    The simulators store a sample every ``stride`` steps,
    ``stride = max(1, round(max(dt, min(0.25 s, T/2000)) / dt))``: with ``dt_s`` given that is
    the interval; without, the default step is not known yet and the interval is bounded below by
    :data:`_SHIP_MIN_SAMPLE_FRACTION` of the target ``min(0.25 s, T/2000)``. The bytes are
    ``_SHIP_PROCESS_BYTES + 8 * _SHIP_ARRAYS_PER_SAMPLE * n_samples`` (the run's peak RSS,
    the process included).

    Parameters
    ----------
    duration_s : float
        Simulated time T [s], > 0.
    dt_s : float, optional
        The fixed step given (``--dt-s``) [s].

    Returns
    -------
    n_samples : int
        Stored samples (an upper bound without ``dt_s``).
    needed_bytes : int
        The estimated peak memory of the run [B].
    max_duration_s : float
        About the longest duration whose estimate stays within
        :data:`rollkit.dynamics.mathieu.MEMORY_LIMIT_BYTES` at this sample interval [s].
    """
    from rollkit.dynamics.mathieu import MEMORY_LIMIT_BYTES

    dur = float(duration_s)
    target = min(0.25, dur / 2000.0)
    if dt_s is not None and dt_s > 0:
        dt = float(dt_s)
        interval = max(1, int(round(max(dt, target) / dt))) * dt
        # for the longest duration the target is 0.25 s (the longest runs' interval)
        long_interval = max(1, int(round(max(dt, 0.25) / dt))) * dt
    else:
        interval = _SHIP_MIN_SAMPLE_FRACTION * target
        long_interval = _SHIP_MIN_SAMPLE_FRACTION * 0.25
    n_samples = int(dur / interval) + 2
    per_sample = 8 * _SHIP_ARRAYS_PER_SAMPLE
    needed = _SHIP_PROCESS_BYTES + per_sample * n_samples
    fits = max(0.0, (MEMORY_LIMIT_BYTES - _SHIP_PROCESS_BYTES) / per_sample - 2) * long_interval
    return n_samples, needed, fits
#: Options of the Mathieu rung and of the hull rungs (each refused on the other's path).
_MATHIEU_ONLY = ("wave_amplitude_m", "encounter_period_s")
_SHIP_ONLY = ("rung", "radiation", "roll_damping", "wave_height_m", "wave_length_m", "wave_period_s",
              "heading_deg", "speed_kn", "dt_s", "heave0_m", "pitch0_deg", "decay_radiation", "damping_scale")
_DAMPING_NAMES = ("none", "ikeda", "blended", "decay")
#: Version of the on-disk cache layout (bump to invalidate every cached file).


def _flag(dest: str) -> str:
    return "--" + dest.replace("_", "-")


#: flags of an irregular sea (``simulate --sea``, rollkit.cli.seas)
_SEA_ONLY = ("hs_m", "tp_s", "gamma", "components", "seed", "spreading_s")


def _simulate_dispatch(args: argparse.Namespace) -> int:
    """``simulate``: the Mathieu rung with ``--model``, the hull rungs with ``--ship``."""
    if args.model and args.ship:
        raise ValueError("--model and --ship: give one (--model MODEL.json for the 1-DOF Mathieu rung, "
                         "--ship SHIP.json for the gz/3dof/6dof hull rungs)")
    if not args.model and not args.ship:
        raise ValueError("expected --ship SHIP.json (gz/3dof/6dof hull rungs) or --model MODEL.json "
                         "(1-DOF Mathieu rung)")
    sea_flags = [_flag(d) for d in _SEA_ONLY if getattr(args, d, None) is not None]
    if args.ship:
        wrong = [_flag(d) for d in _MATHIEU_ONLY if getattr(args, d) is not None]
        if wrong:
            raise ValueError(f"{wrong[0]} belongs to the Mathieu rung (--model); with --ship give the wave as "
                             "--wave-height-m H with --wave-length-m L or --wave-period-s T")
        if args.sea is not None:   # an irregular sea (rollkit.cli.seas)
            import rollkit.cli.seas as seas

            return seas.simulate_sea_command(args)
        if sea_flags:
            raise ValueError(f"{sea_flags[0]} describes an irregular sea: give it with --sea jonswap|pierson-moskowitz"
                             "|FILE.csv")
        return _simulate_ship(args)
    if args.sea is not None or sea_flags:
        raise ValueError(f"{'--sea' if args.sea is not None else sea_flags[0]}: irregular seas run on the hull "
                         "rungs (--ship SHIP.json), not on the Mathieu rung (--model)")
    if getattr(args, "course_keeping", None) is not None:
        raise ValueError(f"{course_flag(args)} belongs to the hull rungs (--ship SHIP.json --rung 3dof|6dof), "
                         "not to --model")
    if getattr(args, "forces", None) is not None:
        raise ValueError("--forces belongs to the hull rungs (--ship SHIP.json --rung 3dof|6dof), not to --model")
    wrong = [_flag(d) for d in _SHIP_ONLY if getattr(args, d) is not None]
    if wrong:
        raise ValueError(f"{wrong[0]} belongs to the hull rungs (--ship SHIP.json), not to --model")
    for dest in ("wave_amplitude_m", "encounter_period_s", "duration_s"):
        if getattr(args, dest) is None:
            raise ValueError(f"{_flag(dest)} is required with --model (the 1-DOF Mathieu rung)")
    if args.roll0_deg is None:
        args.roll0_deg = 0.5
    return _simulate(args)


def _check_number(flag: str, value: float, ok: bool, expected: str) -> None:
    if not (math.isfinite(value) and ok):
        raise ValueError(f"{flag} = {value:g}: expected {expected}")


def _at_most(x: float, digits: int = 4) -> str:
    """``x`` to ``digits`` significant digits, rounded down: a quoted upper limit is itself accepted."""
    if not (math.isfinite(x) and x > 0):
        return f"{x:g}"
    e = math.floor(math.log10(x)) - (digits - 1)
    return f"{math.floor(x / 10**e + 1e-9) * 10**e:.{max(0, -e)}f}"


def _ship_wave(args: argparse.Namespace, g: float, build: bool = True):
    """The regular wave of the flags (None: calm water), range-checked with the flags named
    (``build=False``: the checks only, before the heavy imports)."""
    h, lam, period = args.wave_height_m, args.wave_length_m, args.wave_period_s
    heading = 0.0 if args.heading_deg is None else args.heading_deg
    _check_number("--heading-deg", heading, True, "a finite heading (0 following seas, 180 head seas)")
    if lam is not None and period is not None:
        raise ValueError("--wave-length-m and --wave-period-s: give one (deep water: lambda = g T^2 / 2 pi)")
    if h is None:
        if lam is not None or period is not None:
            flag = "--wave-length-m" if lam is not None else "--wave-period-s"
            raise ValueError(f"{flag} needs --wave-height-m H (without wave flags the water is calm)")
        return None
    _check_number("--wave-height-m", h, h >= 0, "a wave height >= 0 m")
    if lam is None and period is None:
        raise ValueError("--wave-height-m needs --wave-length-m L or --wave-period-s T")
    if period is not None:
        _check_number("--wave-period-s", period, period > 0, "a wave period > 0 s")
        lam_m, flag = g * period**2 / (2.0 * math.pi), "--wave-period-s"
    else:
        _check_number("--wave-length-m", lam, lam > 0, "a wave length > 0 m")
        lam_m, flag = float(lam), "--wave-length-m"
    if h > lam_m / 7.0 and (build or period is None):   # (a period's length needs the ship's gravity)
        raise ValueError(f"--wave-height-m = {h:g}: the wave breaks (H/lambda > 1/7); expected at most "
                         f"{_at_most(lam_m / 7.0)} m for lambda = {lam_m:.4g} m ({flag})")
    if h == 0 or not build:
        return None
    from rollkit.dynamics.hull import RegularWave

    return RegularWave(float(h), lam_m, heading_rad=math.radians(heading), g=g)


def _check_ship_flags_early(args: argparse.Namespace) -> None:
    """The flags of the hull rungs that need no ship (checked before the heavy imports)."""
    speed = 0.0 if args.speed_kn is None else args.speed_kn
    _check_number("--speed-kn", speed, 0 <= speed <= SHIP_MAX_SPEED_KN,
                  f"a forward speed in [0, {SHIP_MAX_SPEED_KN:g}] kn")
    _check_number("--duration-s", args.duration_s, args.duration_s > 0, "a duration > 0 s")
    if args.dt_s is not None:
        _check_number("--dt-s", args.dt_s, 0 < args.dt_s <= SHIP_MAX_DT_S, f"a time step in (0, {SHIP_MAX_DT_S:g}] s")
    _check_number("--roll0-deg", args.roll0_deg, abs(args.roll0_deg) < SHIP_MAX_ROLL0_DEG,
                  f"an initial roll with |roll0| < {SHIP_MAX_ROLL0_DEG:g} deg (the capsize angle)")


def _check_upright_gm(ship, path: str) -> None:
    """The hull rungs need a positive upright GM (a ship file's ``allow_negative_gm`` serves the static commands)."""
    gm = float(ship.gm_m)
    if not gm > 0:
        raise ValueError(f"{path}: upright GM = {gm:.3f} m <= 0 (allow_negative_gm): the hull rungs (simulate --ship, "
                         "sweep) need GM > 0, they model no loll-angle equilibrium; hydrostatics, strip and ikeda take "
                         "such a ship (--allow-negative-gm)")


def _check_ship_flags(args: argparse.Namespace, ship) -> None:
    speed = 0.0 if args.speed_kn is None else args.speed_kn
    _check_number("--speed-kn", speed, 0 <= speed <= SHIP_MAX_SPEED_KN,
                  f"a forward speed in [0, {SHIP_MAX_SPEED_KN:g}] kn")
    dur = args.duration_s
    _check_number("--duration-s", dur, dur > 0, "a duration > 0 s")
    if args.dt_s is not None:
        _check_number("--dt-s", args.dt_s, 0 < args.dt_s <= SHIP_MAX_DT_S, f"a time step in (0, {SHIP_MAX_DT_S:g}] s")
    _check_number("--roll0-deg", args.roll0_deg, abs(args.roll0_deg) < SHIP_MAX_ROLL0_DEG,
                  f"an initial roll with |roll0| < {SHIP_MAX_ROLL0_DEG:g} deg (the capsize angle)")
    heave0 = args.heave0_m or 0.0
    draft = float(ship.draft_m)
    _check_number("--heave0-m", heave0, abs(heave0) < 0.5 * draft,
                  f"an initial heave with |heave0| < half the draught ({0.5 * draft:g} m)")
    pitch0 = args.pitch0_deg or 0.0
    limit = math.degrees(math.atan(draft / float(ship.lpp_m)))
    _check_number("--pitch0-deg", pitch0, abs(pitch0) < limit,
                  f"an initial pitch with |pitch0| < {limit:.3g} deg (ends immersed or emerged by half the draught)")
    # the run's peak memory, before anything is allocated (ship_memory_estimate)
    from rollkit.dynamics.mathieu import MEMORY_LIMIT_BYTES

    n_samples, needed, fits = ship_memory_estimate(dur, args.dt_s)
    if needed > MEMORY_LIMIT_BYTES:
        raise ValueError(f"--duration-s = {dur:g}: the run would store up to {n_samples} samples and need about "
                         f"{needed / 1024**3:.3g} GiB (limit {MEMORY_LIMIT_BYTES / 1024**3:.3g} GiB); "
                         f"expected at most about {fits:.4g} s")


class _Progress:
    """``simulate_ship(progress=...)`` callback drawing a tqdm bar on stderr.

    One bar for the whole command: a new integration (``step`` back at 0: the blended iteration's
    next round) resets it and names the round (``rounds``, e.g. "blended iteration"), and the
    delay before the bar shows counts from the first integration only (a bar re-armed at each
    round of a few seconds never showed: issue 19).
    """

    def __init__(self, enabled: bool, desc: str, rounds: str | None = None) -> None:
        self.enabled, self.desc, self.rounds, self.bar = enabled, desc, rounds, None
        self.round, self._last, self._t0 = 1, -1, None

    def __call__(self, step: int, n_steps: int) -> None:
        if not self.enabled:
            return
        if self.bar is None:
            from tqdm.auto import tqdm

            desc = f"{self.desc} ({self.rounds} 1)" if self.rounds else self.desc
            self.bar = tqdm(total=n_steps, desc=desc, unit="step", leave=False, delay=PROGRESS_DELAY_S,
                            file=sys.stderr)
            self._t0 = self.bar.start_t
        elif step < self._last:  # a new integration
            self.round += 1
            what = f"{self.rounds} {self.round}" if self.rounds else f"run {self.round}"
            self.bar.set_description_str(f"{self.desc} ({what})", refresh=False)
            self.bar.reset(total=n_steps)
            self.bar.start_t = self._t0
        self._last = step
        self.bar.update(step - self.bar.n)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _heading_words(heading_deg: float) -> str:
    b = heading_deg % 360.0
    for value, words in ((0.0, "following seas"), (180.0, "head seas"), (90.0, "beam seas (travelling to port)"),
                         (270.0, "beam seas (travelling to starboard)"), (360.0, "following seas")):
        if abs(b - value) < 1e-9:
            return words
    return f"heading {heading_deg:g} deg"


def _ship_text(result: dict, ship_name: str, wave, speed_kn: float) -> str:
    where = ("calm water" if wave is None else
             f"H {wave.height_m:g} m lambda {wave.length_m:.4g} m {_heading_words(math.degrees(wave.heading_rad))}")
    head = f"{result['rung']}, {ship_name}, {where}, {speed_kn:g} kn"
    motions = ""
    if result["heave_amplitude_m"] is not None and result["rung"] != "gz":
        motions = (f"; heave {result['heave_amplitude_m']:.2f} m, pitch {result['pitch_amplitude_deg']:.2f} deg")
    period = result["natural_roll_period_s"]
    tail = f" (natural roll period {period:.2f} s)" if period is not None else ""
    if result["capsized"]:
        return (f"{head}: capsized at t = {result['capsize_time_s']:.1f} s (|roll| reached the capsize angle): "
                f"no steady amplitude, phase or onset{tail}")
    if not result["settled"]:
        return (f"{head}: not settled by t = {result['duration_s']:g} s (roll amplitude {result['final_amplitude_deg']:.2f}"
                f" deg over the last quarter and still changing; no steady amplitude or phase, simulate longer)"
                f"{motions}{tail}")
    if result["phase_deg"] is None:
        why = "no wave" if wave is None else "decayed to rest"
        state = f"steady amplitude {result['steady_amplitude_deg']:.3g} deg ({why}: no phase)"
    else:
        state = f"steady amplitude {result['steady_amplitude_deg']:.2f} deg (phase {result['phase_deg']:.1f} deg against the wave)"
    if result["onset_time_s"] is not None:
        state += f", onset at {result['onset_time_s']:.0f} s"
    return f"{head}: {state}{motions}{tail}"


def _write_ship_csv(run, path: str, meta: dict) -> None:
    import numpy as np

    from rollkit.core import io

    deg = 180.0 / math.pi
    columns = [("time_s", run["time"].values, 3), ("surge_m", run["surge"].values, 5),
               ("sway_m", run["sway"].values, 5), ("heave_m", run["heave"].values, 5),
               ("roll_deg", run["roll"].values * deg, 5), ("pitch_deg", run["pitch"].values * deg, 5),
               ("yaw_deg", run["yaw"].values * deg, 5), ("wave_m", run["wave"].values, 5)]
    stacked = np.column_stack([v for _, v, _ in columns])
    if not np.all(np.isfinite(stacked)):
        raise ValueError(f"--out {path}: the simulation produced non-finite motions (nothing written)")
    fmt = ",".join(f"%.{d}f" for _, _, d in columns)

    def write(tmp) -> None:
        with open(tmp, "w", encoding="utf-8", newline="") as fh:
            for key, value in meta.items():
                fh.write(f"# {key}: {' '.join(str(value).split())}\n")
            fh.write(",".join(name for name, _, _ in columns) + "\n")
            np.savetxt(fh, stacked, fmt=fmt)

    io._atomic_write(path, write)


def _step_flag_message(exc: BaseException | str) -> str:
    """A step-limit or blow-up message of :mod:`rollkit.dynamics.steps` with the flag named as on the command line."""
    return str(exc).replace("dt_s", "--dt-s")


class _step_warnings:
    """Re-issue the library's warnings of a run once each, the step's ``dt_s`` named ``--dt-s``."""

    def __enter__(self):
        import warnings

        self._ctx = warnings.catch_warnings(record=True)
        self._caught = self._ctx.__enter__()
        warnings.simplefilter("always")
        return self

    def __exit__(self, *exc) -> None:
        import warnings

        self._ctx.__exit__(*exc)
        seen = set()
        for w in self._caught:
            text = _step_flag_message(w.message) if "dt_s" in str(w.message) else str(w.message)
            if text not in seen:
                seen.add(text)
                warnings.warn(text, w.category, stacklevel=2)


def _damping_choice(args: argparse.Namespace) -> tuple[str, dict | None]:
    """``--roll-damping`` (default ikeda) and ``--decay`` of the hull commands: the damping kind
    and, for a coefficient file, its coefficients; the flags checked together."""
    damping_arg = args.roll_damping or "ikeda"
    coefficients, kind = None, damping_arg
    if damping_arg not in _DAMPING_NAMES:
        coefficients, kind = read_roll_damping_file(damping_arg), "coefficients"
    if kind == "decay" and not args.decay:
        raise ValueError("--roll-damping decay needs the decay records (--decay REC.csv ...)")
    if args.decay and kind != "decay":
        raise ValueError(f"--decay: the decay records are used only with --roll-damping decay "
                         f"(got --roll-damping {damping_arg})")
    if not args.decay:
        for dest, default in (("roll_unit", None), ("cutoff_hz", None), ("time_col", "time_s"),
                              ("roll_col", "roll_deg")):
            if getattr(args, dest, default) != default:
                raise ValueError(f"{_flag(dest)}: applies to the decay records (--roll-damping decay --decay REC.csv "
                                 "...); without them it does nothing")
    scale = getattr(args, "damping_scale", None)
    if scale is not None:
        if not (math.isfinite(scale) and scale >= 0):
            raise ValueError(f"--damping-scale {scale:g}: expected a finite factor >= 0")
        if kind == "none" and scale != 1.0:
            raise ValueError("--damping-scale: scales the viscous roll damping; with --roll-damping none it does "
                             "nothing")
        if kind == "blended" and scale != 1.0:
            raise ValueError(f"--damping-scale {scale:g}: blended damping iterates Ikeda's damping to the simulated "
                             "amplitude and takes no scale (use --roll-damping ikeda --damping-scale)")
    if getattr(args, "decay_radiation", None) is not None and kind not in ("decay", "coefficients"):
        raise ValueError(f"--decay-radiation: applies to decay or coefficient-file damping (--roll-damping decay "
                         f"or FILE.json), which measure the total damping; with --roll-damping {damping_arg} it does "
                         "nothing")
    _check_cutoff(args)
    return kind, coefficients


def _simulate_ship(args: argparse.Namespace) -> int:
    import time
    from pathlib import Path

    start = time.perf_counter()
    rung = args.rung or "6dof"
    if args.duration_s is None:
        args.duration_s = SHIP_DEFAULT_DURATION_S
    if args.roll0_deg is None:
        args.roll0_deg = SHIP_DEFAULT_ROLL0_DEG
    radiation = args.radiation or ("constant" if rung == "gz" else "memory")
    if rung == "gz" and radiation != "constant":
        raise ValueError("--radiation memory: the gz rung takes A44 and B44 at the roll frequency of the response "
                         "(constant); use --rung 3dof or 6dof for the memory form")
    if rung == "gz":
        for dest in ("heave0_m", "pitch0_deg"):
            if getattr(args, dest) is not None:
                raise ValueError(f"{_flag(dest)}: the gz rung integrates roll only (heave and pitch follow the "
                                 "wave quasi-statically); use --rung 3dof or 6dof for an initial heave or pitch")
        if getattr(args, "course_keeping", None) is not None:
            raise ValueError(f"{course_flag(args)}: the gz rung has no yaw (it integrates roll only); the autopilot is "
                             "for --rung 6dof under way")
        if getattr(args, "forces", None) is not None:
            raise ValueError("--forces: the gz rung integrates roll only (GZ in waves, no force models); use "
                             "--rung 3dof or 6dof")
    kind, coefficients = _damping_choice(args)
    if args.out and Path(args.out).suffix.lower() not in (".csv", ".nc"):
        raise ValueError(f"--out {args.out}: expected a .csv or .nc file name")
    _check_out(args.out)
    _check_ship_flags_early(args)
    _ship_wave(args, 9.81, build=False)   # the wave flags' own checks (the ship's gravity below)

    import json

    import rollkit
    from rollkit.core import io
    from rollkit.core.units import KNOT_M_S
    from rollkit.dynamics.force_specs import force_spec
    from rollkit.dynamics.ladder import response_frequency, simulate_ship
    from rollkit.dynamics.result import summary
    from rollkit.dynamics.steps import NumericalBlowUp, StepTooLarge
    from rollkit.ship import load_ship

    ship = load_ship(args.ship)
    _check_upright_gm(ship, args.ship)
    if ship.model_changes and rung != "gz":
        raise ValueError(f"{args.ship}: model_changes ({', '.join(sorted(ship.model_changes))}) change the gz rung's "
                         f"restoring in waves and have no hull meaning; the {rung} rung cannot take them (use --rung gz)")
    wave = _ship_wave(args, float(ship.g_m_s2))
    _check_ship_flags(args, ship)
    if rung == "gz" and wave is not None and abs(math.cos(wave.heading_rad)) < 0.05:
        raise ValueError(f"--heading-deg = {args.heading_deg:g}: the gz rung needs a wave with a component along "
                         "the ship (|cos heading| >= 0.05); use --rung 3dof or 6dof in beam seas")
    speed_kn = args.speed_kn or 0.0
    speed = speed_kn * KNOT_M_S
    forces = hull_forces(args, rung, radiation, speed) if rung != "gz" else None
    if kind == "decay":
        from rollkit.analysis import decay

        fit = decay.fit_decay(_read_decay(args.decay, args), cutoff_hz=args.cutoff_hz)
        c = fit.damping.coef
        coefficients = {"nu": float(c["nu"]), "alpha": float(c["alpha"]), "beta": float(c["beta"]),
                        "omega": float(fit.omega0)}
    t_model = time.perf_counter()
    rad = _radiation_model(ship, args.ship, speed, progress=_progress_wanted(args))
    t_model = time.perf_counter() - t_model
    if kind == "coefficients" and "omega" not in coefficients:
        coefficients["omega"] = response_frequency(ship, rad, None, speed)
    bar = _Progress(_progress_wanted(args), f"simulate {rung}", rounds="blended iteration" if kind == "blended" else None)
    t_sim = time.perf_counter()
    try:
        with _step_warnings():
            ds = simulate_ship(ship, rung=rung, radiation=radiation, roll_damping=kind, coefficients=coefficients,
                               wave=wave, speed_m_s=speed, duration_s=args.duration_s, dt_s=args.dt_s,
                               roll0_rad=math.radians(args.roll0_deg), heave0_m=args.heave0_m or 0.0,
                               pitch0_rad=math.radians(args.pitch0_deg or 0.0), radiation_model=rad, progress=bar,
                               decay_radiation=args.decay_radiation or "rung", forces=forces,
                               damping_scale=args.damping_scale if args.damping_scale is not None else 1.0)
    except (StepTooLarge, NumericalBlowUp) as exc:
        raise ValueError(_step_flag_message(exc)) from None
    finally:
        bar.close()
    t_sim = time.perf_counter() - t_sim
    run = ds.isel(run=0)
    result = summary(ds)
    amplitude = result["steady_amplitude_deg"]
    if result["settled"] and amplitude is not None and math.radians(amplitude) <= 1e-3:
        result["phase_deg"] = None  # decayed to rest (steady_state's atol): the phase is noise
    deg = 180.0 / math.pi
    roll = run["roll"].values
    n_end = len(roll)
    if result["capsized"]:
        import numpy as np

        # up to and including the first sample at or after the capsize: the state that crossed is held there
        n_end = min(len(roll), max(2, int(np.searchsorted(run["time"].values, result["capsize_time_s"])) + 1))
    quarter = roll[int(0.75 * n_end):n_end]
    result.update({
        "ship": ship.name, "radiation": str(ds.attrs.get("radiation", radiation)),
        "wave": None if wave is None else {"height_m": wave.height_m, "length_m": wave.length_m,
                                           "period_s": 2 * math.pi / wave.omega,
                                           "heading_deg": math.degrees(wave.heading_rad),
                                           "encounter_period_s": (2 * math.pi / abs(wave.encounter_frequency(speed))
                                                                  if wave.encounter_frequency(speed) else None)},
        "speed_kn": speed_kn, "duration_s": float(args.duration_s), "dt_s": float(ds.attrs["dt_s"]),
        "forces": None if forces is None else force_spec(forces),
        "damping_scale": args.damping_scale if args.damping_scale is not None else 1.0,
        "course_lost": bool(ds.attrs.get("course_lost_runs", 0)),
        "max_roll_deg": float(abs(roll[:n_end]).max()) * deg,
        "final_amplitude_deg": (0.5 * float(quarter.max() - quarter.min()) * deg
                                if not result["settled"] and not result["capsized"] and quarter.size else None),
        "wall_s": time.perf_counter() - start, "simulation_wall_s": t_sim, "radiation_model_wall_s": t_model,
    })
    if "blended_amplitude_rad" in ds.attrs:
        result["blended_amplitude_deg"] = float(ds.attrs["blended_amplitude_rad"]) * deg
    if args.out:
        meta = {"source": "rollkit simulate --ship", "ship": ship.name, "ship_file": args.ship, "rung": rung,
                "radiation": result["radiation"], "damping": result["damping"],
                "wave_height_m": 0.0 if wave is None else wave.height_m,
                "wave_length_m": "none (calm water)" if wave is None else f"{wave.length_m:.6g}",
                "wave_period_s": "none (calm water)" if wave is None else f"{2 * math.pi / wave.omega:.6g}",
                "heading_deg": 0.0 if wave is None else math.degrees(wave.heading_rad),
                "speed_kn": speed_kn, "duration_s": float(args.duration_s), "dt_s": result["dt_s"],
                "roll0_deg": args.roll0_deg, "heave0_m": args.heave0_m or 0.0, "pitch0_deg": args.pitch0_deg or 0.0,
                "damping_scale": args.damping_scale if args.damping_scale is not None else 1.0,
                "capsized": int(result["capsized"]), "rollkit_version": rollkit.__version__}
        if forces is not None:
            meta["forces"] = json.dumps(force_spec(forces))
        if args.out.lower().endswith(".nc"):
            out = run.copy()
            out.attrs.update({k: v for k, v in meta.items() if k not in out.attrs or k == "forces"})
            io.write_netcdf(out, args.out)
        else:
            _write_ship_csv(run, args.out, meta)
    result = _finite(result)
    if args.json:
        _print_json(result)
    else:
        print(_ship_text(result, ship.name, wave, speed_kn))
    return 0


# ---------------------------------------------------------------------------------------------
# sweep: many hull runs over a grid (rollkit.lab.sweep)

#: Output cells of a sweep summarised in the text line [deg] (below: "no parametric roll").
SWEEP_ROLL_THRESHOLD_DEG = 1.0


#: accepted forms of ``sweep --scheduler``
_SCHEDULER_FORMS = "local, synchronous or the address of a running dask scheduler tcp://HOST:PORT"


def _check_scheduler(scheduler: str | None) -> None:
    """``--scheduler``: local, synchronous or PROTOCOL://HOST:PORT (before anything connects)."""
    import re

    if scheduler in (None, "local", "synchronous"):
        return
    if not re.fullmatch(r"(tcp|tls|ucx|ws|wss|inproc)://[^\s:/]+(:\d{1,5})?/?", scheduler) or (
            not scheduler.startswith("inproc") and not re.search(r":\d{1,5}/?$", scheduler)):
        raise ValueError(f"--scheduler {scheduler}: expected {_SCHEDULER_FORMS}")


def _sweep(args: argparse.Namespace) -> int:
    from pathlib import Path

    # the checks that need nothing heavy first (a bad flag answers at once)
    if Path(args.out).suffix.lower() != ".nc":
        raise ValueError(f"--out {args.out}: expected a netCDF file name ending in .nc")
    _check_out(args.out)
    _check_scheduler(args.scheduler or None)
    if args.workers is not None and not args.workers >= 1:
        raise ValueError(f"--workers = {args.workers}: expected an integer >= 1 (worker processes of the local cluster)")
    if args.batch_size is not None and not args.batch_size >= 1:
        raise ValueError(f"--batch-size = {args.batch_size}: expected an integer >= 1 (3dof/6dof runs integrated together)")

    from rollkit.lab.sweep import (GZ_MIN_COS_HEADING, SweepGrid, SweepSpec, check_finished_output, decay_coefficients,
                                   parse_range, run_sweep)
    from rollkit.ship import load_ship

    rung = args.rung or "6dof"
    radiation = args.radiation or ("constant" if rung == "gz" else "memory")
    if rung == "gz" and radiation != "constant":
        raise ValueError("--radiation memory: the gz rung takes A44 and B44 at the roll frequency of the response "
                         "(constant); use --rung 3dof or 6dof for the memory form")
    ranges = {flag: parse_range(getattr(args, dest), flag) for flag, dest in (
        ("--lambda-over-lpp", "lambda_over_lpp"), ("--wave-height-m", "wave_height_m"),
        ("--speed-kn", "speed_kn"), ("--heading-deg", "heading_deg"))}
    for v in ranges["--lambda-over-lpp"]:
        _check_number("--lambda-over-lpp", v, v > 0, "wave lengths over Lpp > 0")
    for v in ranges["--wave-height-m"]:
        _check_number("--wave-height-m", v, v >= 0, "wave heights >= 0 m")
    for v in ranges["--speed-kn"]:
        _check_number("--speed-kn", v, 0 <= v <= SHIP_MAX_SPEED_KN,
                      f"forward speeds in [0, {SHIP_MAX_SPEED_KN:g}] kn (head seas: --heading-deg 180)")
    if rung == "gz":
        for v in ranges["--heading-deg"]:
            if abs(math.cos(math.radians(v))) < GZ_MIN_COS_HEADING:
                raise ValueError(f"--heading-deg = {v:g}: the gz rung needs a wave with a component along the ship "
                                 "(|cos heading| >= 0.05); use --rung 3dof or 6dof in beam seas")
    kind, coefficients = _damping_choice(args)
    scheduler = args.scheduler or None
    if args.workers is not None and scheduler not in (None, "local"):
        raise ValueError(f"--workers: sets the local cluster's size; with --scheduler {scheduler} the scheduler's "
                         "workers run the cells")
    duration = SHIP_DEFAULT_DURATION_S if args.duration_s is None else args.duration_s
    roll0 = SHIP_DEFAULT_ROLL0_DEG if args.roll0_deg is None else args.roll0_deg
    ship = load_ship(args.ship)
    _check_upright_gm(ship, args.ship)
    _refuse_ship_changes(ship, args.ship, "rollkit sweep")
    _check_ship_flags(argparse.Namespace(speed_kn=max(ranges["--speed-kn"]), duration_s=duration, dt_s=args.dt_s,
                                         roll0_deg=roll0, heave0_m=0.0, pitch0_deg=0.0), ship)
    if kind == "decay":
        coefficients = decay_coefficients(_read_decay(args.decay, args), cutoff_hz=args.cutoff_hz)
    grid = SweepGrid.from_edges(ranges["--lambda-over-lpp"], ranges["--wave-height-m"], ranges["--speed-kn"],
                                ranges["--heading-deg"])
    spec = SweepSpec(rung=rung, roll_damping=kind, coefficients=coefficients, duration_s=duration, dt_s=args.dt_s,
                     roll0_rad=math.radians(roll0), radiation=radiation,
                     **({"batch_size": args.batch_size} if args.batch_size is not None else {}))
    if not args.overwrite:
        try:
            check_finished_output(Path(args.out), ship, grid, spec)
        except ValueError as exc:
            raise ValueError(str(exc).replace("out ", "--out ", 1).replace(
                "pass overwrite=True to replace it", "give --overwrite to replace it")) from None
    progress = False if args.quiet else None

    def notify(line: str) -> None:   # with the progress bar, for a person watching (a log stays warnings only)
        if _progress_wanted(args):
            print(f"rollkit: {line}", file=sys.stderr, flush=True)

    try:
        sweep = run_sweep(ship, grid, spec, args.out, scheduler=scheduler, workers=args.workers or 2,
                          radiation_models=lambda u: _radiation_model(ship, args.ship, u,
                                                                      progress=_progress_wanted(args)),
                          progress=progress,
                          keep_parts=args.keep_parts, overwrite=True, notify=notify)
    except KeyboardInterrupt:
        print(f"rollkit: the finished cells are kept in {args.out}.parts/; the same command resumes the sweep",
              file=sys.stderr)
        raise
    except OSError as exc:
        if str(exc).startswith("scheduler "):  # the library names its argument; here it is the flag
            raise OSError(f"--{exc}") from None
        raise
    import numpy as np

    ds = sweep.dataset
    amplitude = ds["steady_amplitude"].values
    settled = np.isfinite(amplitude)          # NaN: capsized, not settled or not run; nan-aware reductions
    rolling = int((amplitude[settled] > math.radians(SWEEP_ROLL_THRESHOLD_DEG)).sum())
    capsized = int(ds["capsized"].values.sum())
    largest = float(np.max(amplitude[settled])) if settled.any() else float("nan")
    result = {**sweep.summary(), "ship": ship.name, "rung": rung, "roll_damping": kind,
              "max_steady_amplitude_deg": math.degrees(largest), "parametric_roll_cells": rolling,
              "capsized_cells": capsized}
    result = _finite(result)
    if args.json:
        _print_json(result)
        return 0
    rpm = result["runs_per_minute"]
    speed = f"{rpm:.1f} runs/min" if rpm is not None else "nothing to compute"
    top = (f"largest steady roll {result['max_steady_amplitude_deg']:.1f} deg"
           if result["max_steady_amplitude_deg"] is not None else "no steady roll")
    not_run = f", {result['not_run']} not run (breaking waves)" if result["not_run"] else ""
    failed = f", {result['failed']} failed (see the file's attrs['failures'])" if result["failed"] else ""
    print(f"sweep {rung}, {ship.name}, damping {kind}: {result['cells']} cells ({result['computed']} computed, "
          f"{result['reused']} reused{not_run}{failed}); parametric roll (> {SWEEP_ROLL_THRESHOLD_DEG:g} deg) in "
          f"{rolling} cells, capsized in {capsized}, {top}; {result['wall_s']:.1f} s, {speed}; wrote {args.out}")
    return 0


def _diagnose_run_line(r: dict) -> str:
    measured = f"measured {r['measured_amplitude_deg']:.1f} deg / {r['measured_phase_deg']:.0f} deg"
    if not r.get("measured_settled", True):
        measured += " (not settled)"
    if r["predicted_capsized"]:
        predicted = f"predicted capsized at t = {r['predicted_capsize_time_s']:.0f} s"
    elif not r["predicted_settled"]:
        predicted = (f"predicted not settled (amplitude {r['predicted_final_amplitude_deg']:.1f} deg at the end, "
                     "still changing)")
    else:
        phase = "n/a" if r["predicted_phase_deg"] is None else f"{r['predicted_phase_deg']:.0f} deg"
        predicted = f"predicted {r['predicted_amplitude_deg']:.1f} deg / {phase}"
    return f"  {r['file']}: {measured}, {predicted}"


def _diagnose(args: argparse.Namespace) -> int:
    from rollkit.analysis import diagnose
    from rollkit.core import io

    if args.ship is not None:
        if args.model is not None:
            raise ValueError("diagnose: give --model (the Mathieu rung) or --ship (the hull), not both")
        from rollkit.cli.hull_diagnose import diagnose_hull_command

        return diagnose_hull_command(args)
    if args.model is None:
        raise ValueError("diagnose: --model MODEL.json (the Mathieu rung) or --ship SHIP.json (the hull) is required")
    for flag, value, default in (("--roll-offset-prior-deg", args.roll_offset_prior_deg, None),
                                 ("--candidates", args.candidates, None), ("--rung", args.rung, "gz"),
                                 ("--roll-damping", None if args.roll_damping == "decay" else args.roll_damping, None),
                                 ("--amplitudes", args.amplitudes, None),
                                 ("--write-ship", args.write_ship, None)):
        if value != default:
            raise ValueError(f"diagnose: {flag} is a flag of the hull diagnosis (--ship), not of --model")
    for flag, value in (("--decay", args.decay), ("--runs", args.runs)):
        if not value:
            raise ValueError(f"diagnose --model: {flag} is required (the Mathieu rung fits decays and runs in waves)")
    _check_cutoff(args)
    spec = diagnose.ModelSpec.read(args.model)
    decay_records = _read_decay(args.decay, args)
    runs = [io.read_record(p, require_wave=True, wave_col=args.wave_col, **_read_options(args)) for p in args.runs]
    result = diagnose.diagnose(spec, decay_records, runs, cutoff_hz=args.cutoff_hz)
    out = _finite(result.to_dict())
    if args.json:
        _print_json(out)
        return 0
    b = out["baseline"]
    print(f"baseline: amplitude RMS error {b['rms_error_deg']:.2f} deg over {len(runs)} runs"
          + (f" ({b['n_capsized']} predicted to capsize, {b['n_unsettled']} not settled: their largest or "
             "final amplitude counts)" if b["n_capsized"] or b["n_unsettled"] else ""))
    for r in b["runs"]:
        print(_diagnose_run_line(r))
    print(f"cause: {out['cause']}" + (f" (cannot be told apart from {', '.join(out['ambiguous_with'][1:])})"
                                     if out["ambiguous_with"] else ""))
    for f in out["findings"]:
        magnitude = "n/a" if f["magnitude"] is None else f"{f['magnitude']:.4g}"
        print(f"  {f['effect']}: magnitude {magnitude} {f['unit']}; {f['evidence']}")
    g = out["gain"]
    ratio = "n/a" if g["ratio"] is None else f"{g['ratio']:.2f}"
    print(f"extended model (leave-one-out): RMS {g['extended_rms_deg']:.2f} deg; gain ratio {ratio}")
    return 0


def _float_list(values: Sequence[str] | None, flag: str) -> list[float] | None:
    """Numbers given as ``--flag 1 2 3`` or ``--flag 1,2,3`` (or both)."""
    if values is None:
        return None
    out: list[float] = []
    for item in values:
        for part in str(item).replace(";", ",").split(","):
            part = part.strip()
            if not part:
                continue
            try:
                v = float(part)
            except ValueError:
                raise ValueError(f"{flag}: expected numbers, got {part!r}") from None
            if not math.isfinite(v):
                raise ValueError(f"{flag}: expected finite numbers, got {part!r}")
            out.append(v)
    if not out:
        raise ValueError(f"{flag}: expected at least one number")
    return out


def _check_speed(speed_kn: float) -> None:
    """``--speed-kn`` of strip and ikeda: the range ``simulate`` and ``sweep`` take, [0, 30] kn."""
    if not (math.isfinite(speed_kn) and 0 <= speed_kn <= SHIP_MAX_SPEED_KN):
        raise ValueError(f"--speed-kn must be a finite number in [0, {SHIP_MAX_SPEED_KN:g}] kn (the range simulate "
                         f"takes), got {speed_kn:g}")


#: A trim below this [m] prints as even keel (a millimetre, the printed resolution).
EVEN_KEEL_M = 5e-4


def _trim_label(trim_m: float | None) -> str:
    """Words for a trim [m], positive by the stern (the convention of rollkit.ship and rollkit.hydrostatics.static)."""
    if trim_m is None or not math.isfinite(trim_m):
        return "trim unknown"
    if abs(trim_m) < EVEN_KEEL_M:
        return "even keel"
    return "by the stern" if trim_m > 0 else "by the head"


def _hydrostatics(args: argparse.Namespace) -> int:
    import numpy as np

    from rollkit.hydrostatics.static import gz_in_waves
    from rollkit.ship import load_ship

    ship = load_ship(args.ship, allow_negative_gm=args.allow_negative_gm or None)
    heels = _float_list(args.heel_deg, "--heel-deg")
    if heels is None:
        heels = [float(h) for h in range(0, 61, 5)]
    if any(abs(h) >= 90 for h in heels):
        raise ValueError("--heel-deg: heel angles must lie strictly between -90 and 90 deg")
    wave = [args.wave_height_m, args.wave_length_m, args.crest_x_m]
    if any(v is not None for v in wave) and args.wave_height_m is None:
        raise ValueError("--wave-height-m is needed with --wave-length-m/--crest-x-m")
    for flag, value in (("--wave-height-m", args.wave_height_m), ("--wave-length-m", args.wave_length_m),
                        ("--crest-x-m", args.crest_x_m)):
        if value is not None and not math.isfinite(value):
            raise ValueError(f"{flag} must be a finite number, got {value:g}")
    height = args.wave_height_m or 0.0
    if height < 0:
        raise ValueError(f"--wave-height-m must be >= 0, got {height:g}")
    if height > 0 and args.wave_length_m is None:
        raise ValueError("--wave-length-m is needed with --wave-height-m")
    if args.wave_length_m is not None and args.wave_length_m <= 0:
        raise ValueError(f"--wave-length-m must be > 0, got {args.wave_length_m:g}")
    crest = args.crest_x_m if args.crest_x_m is not None else ship.lpp_m / 2
    heel_rad = np.radians(np.concatenate([[0.0], heels]))
    ds = gz_in_waves(ship, heel_rad=heel_rad, wave_height_m=height,
                     wave_length_m=args.wave_length_m if height > 0 else None, crest_x_m=crest)
    up = ds.isel(heel=0)
    out = {
        "ship": ship.name,
        "displacement_t": float(up["volume"]) * ship.rho_kg_m3 / 1000.0,
        "kb_m": float(up["kb"]), "bm_m": float(up["bm"]), "gm_m": float(up["gm"]),
        "kg_m": ship.kg_m,
        "wave": None if height == 0 else {"height_m": height, "length_m": args.wave_length_m, "crest_x_m": crest},
        "sinkage_m": float(up["sinkage"]), "trim_m": float(up["trim"]),
        "gz": [[h, float(g)] for h, g in zip(heels, ds["gz"].values[1:])],
    }
    out = _finite(out)
    if args.json:
        _print_json(out)
        return 0
    where = "calm water" if height == 0 else f"wave H {height:g} m, lambda {args.wave_length_m:g} m, crest at x {crest:g} m"
    print(f"{ship.name}: {where}")
    print(f"  displacement {out['displacement_t']:.1f} t, KB {out['kb_m']:.3f} m, BM {out['bm_m']:.3f} m, "
          f"GM {out['gm_m']:.3f} m (KG {ship.kg_m:g} m)")
    if height:
        print(f"  sinkage {out['sinkage_m']:.3f} m, trim {out['trim_m']:.3f} m ({_trim_label(out['trim_m'])})")
    print("  heel [deg]   GZ [m]")
    for h, g in out["gz"]:
        print(f"  {h:10.2f} {g:9.4f}")
    return 0


def _strip(args: argparse.Namespace) -> int:
    from rollkit.ship import load_ship
    from rollkit.hydrodynamics.strip.ship import strip_summary
    from rollkit.core.units import KNOT_M_S

    ship = load_ship(args.ship, allow_negative_gm=args.allow_negative_gm or None)
    omega = _float_list(args.omega, "--omega")
    bad = [w for w in omega if w <= 0]
    if bad:
        raise ValueError(f"--omega = {bad[0]:g}: expected frequencies of encounter > 0 rad/s")
    _check_speed(args.speed_kn)
    out = _finite(strip_summary(ship, omega, speed_m_s=args.speed_kn * KNOT_M_S, method=args.method))
    if args.json:
        _print_json(out)
        return 0
    keys = ["Heave-Heave", "Pitch-Pitch", "Roll-Roll", "Sway-Roll"]
    print(f"{ship.name}: strip theory ({args.method}), speed {args.speed_kn:g} kn, about x = Lpp/2 on the waterline")
    print("  omega    " + "  ".join(f"A {k:<11}" for k in keys) + "  " + "  ".join(f"B {k:<11}" for k in keys))
    for i, w in enumerate(out["omega"]):
        a = "  ".join(f"{out['added_mass'][k][i]:13.4e}" for k in keys)
        b = "  ".join(f"{out['radiation_damping'][k][i]:13.4e}" for k in keys)
        print(f"  {w:<8.4g}{a}  {b}")
    return 0


def _ikeda(args: argparse.Namespace) -> int:
    import warnings

    from rollkit.damping.ikeda.ship import ikeda_summary
    from rollkit.ship import load_particulars
    from rollkit.core.units import KNOT_M_S

    ship = load_particulars(args.ship, allow_negative_gm=args.allow_negative_gm or None)
    if not 0 < args.phi_a_deg < 90:
        raise ValueError(f"--phi-a-deg must be in (0, 90) deg, got {args.phi_a_deg:g}")
    if not (math.isfinite(args.omega_hat) and args.omega_hat > 0):
        raise ValueError(f"--omega-hat must be a finite number > 0, got {args.omega_hat:g}")
    _check_speed(args.speed_kn)
    beam = ship.beam_m
    omega = args.omega_hat / math.sqrt(beam / (2.0 * ship.g_m_s2))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        out = ikeda_summary(ship, math.radians(args.phi_a_deg), omega, args.speed_kn * KNOT_M_S,
                            method=args.method)
    notes = sorted({str(w.message) for w in caught})
    from rollkit.damping.ikeda.simplified import LIMITS

    lo, hi = LIMITS["omega_hat"]
    if not lo < args.omega_hat <= hi and not any("omega_hat" in n for n in notes):
        notes.append(f"--omega-hat {args.omega_hat:g} is outside the range Ikeda's method was validated over "
                     f"(omega_hat {lo:g}-{hi:g}, Kawahara et al. 2009 Table 1, rollkit.damping.ikeda.simplified.LIMITS): "
                     "the damping is extrapolated")
    for note in notes:
        print(f"rollkit: warning: {' '.join(note.split())}", file=sys.stderr)
    out["warnings"] = notes
    out = _finite(out)
    if args.json:
        _print_json(out)
        return 0
    print(f"{out['ship']}: Ikeda ({args.method}) at phi_a {args.phi_a_deg:g} deg, omega_hat {args.omega_hat:g} "
          f"(omega {omega:.4f} rad/s), {args.speed_kn:g} kn")
    for k, v in out["B44_hat"].items():
        print(f"  B44_hat {k:<11} {v:.5f}")
    zeta = "n/a (no GM)" if out["zeta"] is None else f"{out['zeta']:.4f}"
    n = "n/a" if out["N"] is None else f"{out['N']:.4f} 1/deg"
    print(f"  zeta {zeta}, Bertin N {n}, B1 {out['B1']:.4e} N m s, B2 {out['B2']:.4e} N m s^2")
    return 0


def _add_record_options(p: argparse.ArgumentParser, what: str = "records") -> None:
    """The column, unit and filter options shared by every command reading records."""
    p.add_argument("--time-col", default="time_s", help=f"time column [s] of the {what} (default time_s)")
    p.add_argument("--roll-col", default="roll_deg", help=f"roll column of the {what} (default roll_deg)")
    p.add_argument("--roll-unit", choices=["deg", "rad"], default=None,
                   help="unit of the roll column (default: from its name's suffix, else deg)")
    p.add_argument("--cutoff-hz", type=float, default=None,
                   help="zero-phase low-pass cutoff of the decay analysis [Hz] (default: 4 x the roll frequency)")


def _version_string() -> str:
    """``rollkit X.Y.Z``, plus the git commit when the package runs from a git checkout."""
    import subprocess
    from pathlib import Path

    from rollkit import __version__

    text = f"rollkit {__version__}"
    here = Path(__file__).resolve().parent
    try:
        proc = subprocess.run(["git", "-C", str(here), "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True, timeout=2)
    except (OSError, subprocess.SubprocessError):
        return text
    commit = proc.stdout.strip()
    return f"{text} (git {commit})" if proc.returncode == 0 and commit else text


class _VersionAction(argparse.Action):
    """``--version``: the string is computed only when asked for."""

    def __init__(self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS, help=None):
        super().__init__(option_strings=option_strings, dest=dest, default=default, nargs=0, help=help)

    def __call__(self, parser, namespace, values, option_string=None):
        print(_version_string())
        parser.exit(0)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``rollkit`` command."""
    parser = _Parser(prog="rollkit", description="Ship roll damping and parametric rolling workbench.")
    parser.add_argument("--version", action=_VersionAction, help="print the rollkit version and exit")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    dec = sub.add_parser("decay", help="roll-decay analysis")
    dsub = dec.add_subparsers(dest="decay_command", required=True, parser_class=_Parser)
    fit = dsub.add_parser("fit", help="fit nu(A) to the decay records of one condition")
    fit.add_argument("records", nargs="+", metavar="RECORD", help="CSV or netCDF (.nc) roll records")
    fit.add_argument("--model", default="auto", choices=["auto", "l", "lq", "lc", "lqc"],
                     help="damping structure (default: auto, the one the data support)")
    _add_record_options(fit)
    fit.add_argument("--json", action="store_true", help="print one JSON object")
    fit.set_defaults(func=_decay_fit)

    sim = sub.add_parser("simulate", help="simulate roll in a regular wave: hull rungs (--ship) or the 1-DOF "
                         "Mathieu rung (--model)")
    sim.add_argument("--ship", default=None, metavar="SHIP.json",
                     help="ship file: the gz, 3dof or 6dof hull rungs (rollkit.dynamics.ladder.simulate_ship)")
    sim.add_argument("--model", default=None, metavar="MODEL.json", help="model file (kind mathieu): the 1-DOF rung")
    sim.add_argument("--rung", choices=["gz", "3dof", "6dof"], default=None, help="hull rung (default 6dof)")
    sim.add_argument("--radiation", choices=["memory", "constant"], default=None,
                     help="radiation forces: Cummins memory (default) or constant A, B at the encounter frequency")
    sim.add_argument("--roll-damping", default=None, metavar="none|ikeda|blended|decay|FILE.json",
                     help="viscous roll damping beyond radiation (default ikeda); FILE.json {\"nu\", \"alpha\", "
                          "\"beta\"} in the decay fit's symbols, a key left out is 0")
    sim.add_argument("--decay", nargs="+", default=[], metavar="REC.csv",
                     help="decay records (--roll-damping decay; --model: when omega0 or damping come from them)")
    sim.add_argument("--damping-scale", type=float, default=None, metavar="FACTOR",
                     help="multiply the viscous roll damping by FACTOR (>= 0, default 1; not with none or blended). "
                          "It scales the part added to the rung's own radiation damping, so for decay records or a "
                          "file of the total damping the rung's radiation is taken off first")
    sim.add_argument("--decay-radiation", choices=["rung", "strip"], default=None,
                     help="decay/FILE.json damping less what the rung gives by itself: its own free decay "
                          "(rung, default) or strip theory's B44 at the decay frequency (strip)")
    sim.add_argument("--wave-height-m", type=float, default=None, help="regular wave height H [m] (--ship)")
    sim.add_argument("--wave-length-m", type=float, default=None, help="wave length [m] (--ship)")
    sim.add_argument("--wave-period-s", type=float, default=None,
                     help="wave period [s], deep water lambda = g T^2 / 2 pi (--ship, instead of --wave-length-m)")
    sim.add_argument("--heading-deg", type=float, default=None,
                     help="direction the waves travel to [deg]: 0 following seas (default), 180 head seas")
    sim.add_argument("--speed-kn", type=float, default=None, help="forward speed [kn] (default 0)")
    sim.add_argument("--wave-amplitude-m", type=float, default=None,
                     help="wave amplitude at the roll axis [m] (--model)")
    sim.add_argument("--encounter-period-s", type=float, default=None, help="encounter period [s] (--model)")
    sim.add_argument("--duration-s", type=float, default=None,
                     help="simulated time [s] (--ship: default 1500, with --sea 10800; required with --model)")
    sim.add_argument("--dt-s", type=float, default=None,
                     help="fixed time step [s] (--ship; default 1/60 of the shorter of roll and encounter period, "
                          "at most 0.25 s; a step beyond RK4's stability limit for the rung and damping is refused, "
                          "one coarser than the 1 %% step warns: rollkit.dynamics.steps)")
    sim.add_argument("--roll0-deg", type=float, default=None,
                     help="initial roll [deg] (default 2 with --ship, 0.5 with --model)")
    sim.add_argument("--heave0-m", type=float, default=None, help="initial heave [m] (--ship, default 0)")
    sim.add_argument("--pitch0-deg", type=float, default=None, help="initial pitch [deg] (--ship, default 0)")
    sim.add_argument("--course-keeping", action=argparse.BooleanOptionalAction, default=None,
                     help="6dof: a yaw autopilot (rollkit.dynamics.forces.CourseKeeping), on by default under way, "
                          "where the bare hull loses its course (the C11 at 10 kn within minutes); "
                          "--no-course-keeping gives the bare hull (the run warns when its yaw passes 30 deg; "
                          "3dof has no yaw)")
    sim.add_argument("--forces", default=None, metavar="FORCES.json",
                     help="3dof/6dof: the force models to sum, replacing the default list (and with it the 6dof "
                          "autopilot under way: add {\"model\": \"course_keeping\"}), as a list in a JSON file ({\"forces\": [\"standard\", "
                          "{\"model\": \"constant_force\", \"vector\": [0, 0, 0, 2e7, 0, 0]}]}; a user's class as "
                          "module:Class or file.py:Class): rollkit.dynamics.force_specs")
    sim.add_argument("--out", default=None, help="write the time series (CSV, or netCDF for .nc)")
    sim.add_argument("--quiet", action="store_true",
                     help="no progress bar (it shows on a terminal for runs longer than a few seconds)")
    _add_record_options(sim, what="decay records")
    sim.add_argument("--json", action="store_true", help="print one JSON object")
    import rollkit.cli.seas as seas

    seas.add_sea_arguments(sim)
    sim.set_defaults(func=_simulate_dispatch)

    sst = seas.add_sea_state_parser(sub)
    _add_record_options(sst, what="decay records")

    swp = sub.add_parser("sweep", help="hull runs over a grid of wave lengths, heights, speeds and headings "
                         "(dask.distributed; resumable)")
    swp.add_argument("--ship", required=True, metavar="SHIP.json", help="ship file (with a hull)")
    swp.add_argument("--lambda-over-lpp", required=True, metavar="RANGE",
                     help="wave lengths over Lpp: START:STOP:COUNT (0.6:1.6:11), a comma list or one value")
    swp.add_argument("--wave-height-m", required=True, metavar="RANGE", help="wave heights H [m] (as above)")
    swp.add_argument("--speed-kn", default="0", metavar="RANGE", help="forward speeds [kn] (default 0)")
    swp.add_argument("--heading-deg", default="0", metavar="RANGE",
                     help="directions the waves travel to [deg]: 0 following seas (default), 180 head seas")
    swp.add_argument("--rung", choices=["gz", "3dof", "6dof"], default=None, help="hull rung (default 6dof)")
    swp.add_argument("--radiation", choices=["memory", "constant"], default=None,
                     help="radiation forces of the 3dof/6dof rungs (default memory)")
    swp.add_argument("--roll-damping", default=None, metavar="none|ikeda|blended|decay|FILE.json",
                     help="viscous roll damping beyond radiation (default ikeda)")
    swp.add_argument("--decay", nargs="+", default=[], metavar="REC.csv", help="decay records (--roll-damping decay)")
    swp.add_argument("--duration-s", type=float, default=None, help="simulated time per run [s] (default 1500)")
    swp.add_argument("--dt-s", type=float, default=None, help="fixed time step [s] (default: the rung's)")
    swp.add_argument("--roll0-deg", type=float, default=None, help="initial roll [deg] (default 2)")
    swp.add_argument("--out", required=True, metavar="SWEEP.nc",
                     help="netCDF output; finished cells are kept in SWEEP.nc.parts/ until it is written")
    swp.add_argument("--scheduler", default=None, metavar="ADDRESS",
                     help="dask scheduler tcp://HOST:8786, 'local' (a LocalCluster) or 'synchronous' (in this "
                          "process); default: a LocalCluster, or this process for a small sweep (one batch, or "
                          "at most 16 gz cells to compute)")
    swp.add_argument("--workers", type=int, default=None, help="worker processes of the local cluster (default 2)")
    swp.add_argument("--batch-size", type=int, default=None,
                     help="3dof/6dof runs of one speed integrated together (default 4)")
    swp.add_argument("--keep-parts", action="store_true", help="keep SWEEP.nc.parts/ after the output is written")
    swp.add_argument("--overwrite", action="store_true",
                     help="replace a finished SWEEP.nc of a different sweep (without it that is an error)")
    swp.add_argument("--quiet", action="store_true", help="no progress bar (it shows on a terminal)")
    _add_record_options(swp, what="decay records")
    swp.add_argument("--json", action="store_true", help="print one JSON object")
    swp.set_defaults(func=_sweep)

    dia = sub.add_parser("diagnose", help="what the simulation gets wrong against runs in waves, why, and the fix")
    dia.add_argument("--model", default=None, metavar="MODEL.json", help="model file (kind mathieu): the 1-DOF rung")
    dia.add_argument("--ship", default=None, metavar="SHIP.json", help="ship file: the diagnosis on the hull")
    dia.add_argument("--rung", choices=("gz", "3dof", "6dof"), default="gz",
                     help="hull rung of the baseline and the answer (candidates are searched on gz and carried to "
                          "it; default gz)")
    dia.add_argument("--roll-damping", default=None, metavar="decay|ikeda|FILE.json",
                     help="baseline viscous roll damping of the hull diagnosis: decay (fitted to --decay), ikeda, or "
                          "a coefficient file {nu, alpha, beta[, omega]} (default decay with --decay, else ikeda)")
    dia.add_argument("--candidates", nargs="+", default=None, metavar="LIST",
                     help="candidate causes of the hull diagnosis, comma- or space-separated (default all: "
                          "damping_large_amplitude, bilge_keel, kg, static_heel, gm_modulation, mean_gm_shift, "
                          "gz_shape, sensor_delay, kxx, flare, bilge, rung)")
    dia.add_argument("--roll-offset-prior-deg", type=float, default=None, metavar="DEG",
                     help="hull diagnosis: prior sd of the roll sensor's zero offset, a nuisance estimated from the "
                          "decays' offsets and the runs' means [deg] (default 0.25; 0: none)")
    dia.add_argument("--quiet", action="store_true", help="no progress bar (it shows on a terminal)")
    dia.add_argument("--decay", nargs="+", default=[], metavar="D.csv",
                     help="decay records of the ship (required with --model; optional with --ship --amplitudes)")
    dia.add_argument("--runs", nargs="+", default=[], metavar="R.csv",
                     help="runs in waves (time_s, roll_deg, wave_m); with --ship, --runs or --amplitudes or both")
    dia.add_argument("--amplitudes", default=None, metavar="TABLE.csv",
                     help="hull diagnosis: measured steady roll amplitudes only, one row per test, the columns of "
                          "data/c11/table2.csv (at least wave_height_m, wave_length_m, roll_amplitude_deg; heading_deg "
                          "and speed_kn default 0; sigma_deg the measurement uncertainty, default 1 deg)")
    dia.add_argument("--write-ship", default=None, metavar="OUT.json",
                     help="hull diagnosis: write the extended model as a ship file (k_xx, KG, a transverse G in its "
                          "fields; a GZ-table change in a model_changes block only the gz rung takes); refused when "
                          "the answer is none or unexplained")
    _add_record_options(dia, what="decay records and runs")
    dia.add_argument("--wave-col", default="wave_m", help="wave-elevation column of the runs [m] (default wave_m)")
    dia.add_argument("--json", action="store_true", help="print one JSON object")
    dia.set_defaults(func=_diagnose)

    hyd = sub.add_parser("hydrostatics", help="displacement, KB, BM, GM and GZ, in calm water or a wave")
    hyd.add_argument("ship", metavar="SHIP.json", help="ship file (with a hull)")
    hyd.add_argument("--heel-deg", nargs="+", default=None, metavar="LIST",
                     help="heel angles [deg], e.g. 0,10,20 (default 0 to 60 in steps of 5)")
    hyd.add_argument("--wave-height-m", type=float, default=None, help="regular wave height H [m]")
    hyd.add_argument("--wave-length-m", type=float, default=None, help="wave length [m]")
    hyd.add_argument("--crest-x-m", type=float, default=None,
                     help="position of a crest from the aft perpendicular [m] (default Lpp/2)")
    hyd.add_argument("--json", action="store_true", help="print one JSON object")
    hyd.add_argument("--allow-negative-gm", action="store_true",
                     help="accept a loading with GM <= 0 (an error otherwise)")
    hyd.set_defaults(func=_hydrostatics)

    stp = sub.add_parser("strip", help="strip-theory added mass and damping about x = Lpp/2 on the waterline")
    stp.add_argument("ship", metavar="SHIP.json", help="ship file (with a hull)")
    stp.add_argument("--omega", nargs="+", required=True, metavar="LIST",
                     help="frequencies of encounter [rad/s], e.g. 0.2,0.4,0.6")
    stp.add_argument("--speed-kn", type=float, default=0.0, help="forward speed [kn] (default 0)")
    stp.add_argument("--method", choices=["frank", "lewis"], default="frank",
                     help="2-D sections: Frank close-fit (default) or Lewis forms (Ursell-Tasai)")
    stp.add_argument("--json", action="store_true", help="print one JSON object")
    stp.add_argument("--allow-negative-gm", action="store_true",
                     help="accept a loading with GM <= 0 (an error otherwise)")
    stp.set_defaults(func=_strip)

    ike = sub.add_parser("ikeda", help="Ikeda roll damping: components, zeta, Bertin's N, B1, B2")
    ike.add_argument("ship", metavar="SHIP.json",
                     help="ship file: with a hull, or (simplified) lpp_m, beam_m, draft_m, cb, cm, og_m or kg_m, bilge_keels")
    ike.add_argument("--phi-a-deg", type=float, required=True, help="roll amplitude [deg]")
    ike.add_argument("--omega-hat", type=float, required=True, help="nondimensional frequency omega sqrt(B / 2 g)")
    ike.add_argument("--speed-kn", type=float, default=0.0, help="forward speed [kn] (default 0)")
    ike.add_argument("--method", choices=["full", "simplified"], default="full",
                     help="component method on the hull's sections (default) or Kawahara's simplified formula")
    ike.add_argument("--json", action="store_true", help="print one JSON object")
    ike.add_argument("--allow-negative-gm", action="store_true",
                     help="accept a loading with GM <= 0 (an error otherwise)")
    ike.set_defaults(func=_ikeda)
    return parser


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """Every warning the command meets as one line on stderr (library and numpy ones alike)."""
    text = " ".join(str(message).split())
    print(f"rollkit: warning: {text}", file=sys.stderr)


def _error(exc: BaseException) -> int:
    message = " ".join(str(exc).split()) or type(exc).__name__
    print(f"rollkit: error: {message}", file=sys.stderr)
    return EXIT_BAD_INPUT


#: flags whose value may start with a minus sign (a negative number or a list/range of them)
_SIGNED_VALUE_FLAGS = ("--lambda-over-lpp", "--wave-height-m", "--speed-kn", "--heading-deg", "--roll0-deg",
                       "--pitch0-deg", "--heave0-m", "--crest-x-m")


def _join_negative_values(argv: list[str]) -> list[str]:
    """``--flag -1,1`` as ``--flag=-1,1``: argparse takes a value like ``-1,1`` for an option and would
    answer "expected one argument"; joined, the flag's own check names it and what it expects."""
    import re

    out, i = [], 0
    while i < len(argv):
        tok = argv[i]
        if tok in _SIGNED_VALUE_FLAGS and i + 1 < len(argv) and re.match(r"-\.?\d", argv[i + 1]):
            out.append(f"{tok}={argv[i + 1]}")
            i += 2
            continue
        out.append(tok)
        i += 1
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``rollkit`` command; returns the exit status.

    Bad input (any ``ValueError`` of the library: RecordError, ModelFileError, ShipFileError,
    HullError, EquilibriumError, ...; ``OSError``; ``MemoryError``; ``BlendingError``) exits
    with status 2 and one line on stderr; every warning prints as one line
    ``rollkit: warning: ...``. Other exceptions are internal errors and keep their traceback.
    """
    import warnings

    from rollkit.damping.models import BlendingError

    parser = build_parser()
    args = parser.parse_args(_join_negative_values(sys.argv[1:] if argv is None else list(argv)))
    with warnings.catch_warnings():
        warnings.simplefilter("default")  # each distinct warning once, none hidden
        warnings.showwarning = _show_warning
        try:
            return args.func(args)
        except BrokenPipeError:  # the reader closed the pipe (e.g. `| head`): not an error of ours
            import os

            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
            return 0
        except (ValueError, OSError, MemoryError, BlendingError) as exc:  # RecordError etc. are ValueErrors
            return _error(exc)
        except KeyboardInterrupt:
            print("rollkit: interrupted", file=sys.stderr)
            return 130


if __name__ == "__main__":  # python -m rollkit is the entry point (rollkit/__main__.py)
    sys.exit(main())
