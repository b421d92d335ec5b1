"""Irregular seas on the command line: ``rollkit simulate --sea ...`` and ``rollkit sea-state``.

Thin over :mod:`rollkit.core.seas`, :mod:`rollkit.dynamics.sea_runs`, :mod:`rollkit.lab.sea_state`
and :mod:`rollkit.analysis.roll_statistics`.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

from rollkit.cli.common import _check_out, _finite, _print_json, _radiation_model, course_flag, hull_forces

__all__ = ["add_sea_arguments", "add_sea_state_parser", "simulate_sea_command", "sea_state_command"]

#: longest irregular-sea run a command accepts [s] (10 hours: a 3-hour run with margin)
SEA_MAX_DURATION_S = 36000.0
#: most components (memory and time grow with them)
SEA_MAX_COMPONENTS = 5000
#: the default duration of an irregular-sea run [s] (3 hours, the short-term statistics' usual span)
SEA_DEFAULT_DURATION_S = 10800.0


def add_sea_arguments(p: argparse.ArgumentParser) -> None:
    """The sea flags of ``simulate`` and ``sea-state`` (``--heading-deg``, ``--speed-kn`` are theirs already)."""
    p.add_argument("--sea", default=None, metavar="jonswap|pierson-moskowitz|FILE.csv",
                   help="irregular sea of this spectrum (FILE.csv: columns omega_rad_s,S_m2_s_rad or "
                        "frequency_hz,S_m2_per_hz); default rung gz (Grim's effective wave), 3dof/6dof with the sea "
                        "at the stations")
    p.add_argument("--hs-m", type=float, default=None, help="significant wave height Hs [m] (--sea)")
    p.add_argument("--tp-s", type=float, default=None,
                   help="peak period Tp [s] (--sea; omitted with pierson-moskowitz: the fully developed sea)")
    p.add_argument("--gamma", type=float, default=None, help="JONSWAP peak enhancement (default 3.3)")
    p.add_argument("--components", type=int, default=None, help="number of wave components (default 200)")
    p.add_argument("--seed", type=int, default=None, help="seed of the random phases and frequencies (default 1)")
    p.add_argument("--spreading-s", type=float, default=None,
                   help="short-crested: cos^(2s) directional spreading exponent s (default: long-crested)")


def _check(flag: str, value, ok: bool, expected: str) -> None:
    if not ok:
        raise ValueError(f"{flag} = {value!r}: expected {expected}")


def _sea_inputs(args: argparse.Namespace) -> tuple:
    """The spectrum and the components/seed/spreading of the sea flags, checked."""
    from rollkit.lab.sea_state import SPECTRA, spectrum_for

    name = args.sea
    if name.lower() not in SPECTRA and not Path(name).suffix.lower() == ".csv":
        raise ValueError(f"--sea {name}: expected jonswap, pierson-moskowitz (pm, ittc) or a spectrum file FILE.csv")
    for flag, v in (("--hs-m", args.hs_m), ("--tp-s", args.tp_s)):
        if v is not None:
            _check(flag, v, math.isfinite(v) and v > 0, "a number > 0")
    if args.gamma is not None:
        if name.lower() != "jonswap":
            raise ValueError(f"--gamma: the JONSWAP peak enhancement; with --sea {name} it does nothing")
        _check("--gamma", args.gamma, math.isfinite(args.gamma) and 1.0 <= args.gamma <= 20.0, "a number in [1, 20]")
    comps = 200 if args.components is None else args.components
    _check("--components", comps, 10 <= comps <= SEA_MAX_COMPONENTS, f"an integer in [10, {SEA_MAX_COMPONENTS}]")
    if args.spreading_s is not None:
        _check("--spreading-s", args.spreading_s, math.isfinite(args.spreading_s) and args.spreading_s > 0,
               "an exponent > 0 (omit it for a long-crested sea)")
    spectrum = spectrum_for(name, args.hs_m, args.tp_s, 3.3 if args.gamma is None else args.gamma)
    return spectrum, comps, (1 if args.seed is None else args.seed)


def _common_checks(args: argparse.Namespace) -> None:
    if args.duration_s is None:
        args.duration_s = SEA_DEFAULT_DURATION_S
    _check("--duration-s", args.duration_s, math.isfinite(args.duration_s) and 0 < args.duration_s <= SEA_MAX_DURATION_S,
           f"a duration in (0, {SEA_MAX_DURATION_S:g}] s")
    speed = args.speed_kn or 0.0
    _check("--speed-kn", speed, math.isfinite(speed) and 0 <= speed <= 30.0, "a forward speed in [0, 30] kn")
    if args.heading_deg is not None:
        _check("--heading-deg", args.heading_deg, math.isfinite(args.heading_deg), "a finite heading in degrees")
    if args.dt_s is not None:
        _check("--dt-s", args.dt_s, math.isfinite(args.dt_s) and 0 < args.dt_s <= 0.25, "a time step in (0, 0.25] s")
    args.rung = args.rung or "gz"
    damping = args.roll_damping or "ikeda"
    if damping == "blended":
        raise ValueError("--roll-damping blended iterates on a steady amplitude, which an irregular sea does not have; "
                         "use none, ikeda, decay or FILE.json")
    args.roll_damping = damping


def _coefficients(args: argparse.Namespace) -> tuple[str, dict | None]:
    from rollkit.cli.common import _read_decay, read_roll_damping_file

    kind, coefficients = args.roll_damping, None
    if kind not in ("none", "ikeda", "decay"):
        coefficients, kind = read_roll_damping_file(kind), "coefficients"
    if kind == "decay":
        if not getattr(args, "decay", None):
            raise ValueError("--roll-damping decay needs the decay records (--decay REC.csv ...)")
        from rollkit.analysis import decay
        from rollkit.analysis.table2 import decay_coefficients

        coefficients = decay_coefficients(decay.fit_decay(_read_decay(args.decay, args),
                                                          cutoff_hz=getattr(args, "cutoff_hz", None)))
    elif getattr(args, "decay", None):
        raise ValueError(f"--decay: the decay records are used only with --roll-damping decay "
                         f"(got --roll-damping {args.roll_damping})")
    scale = getattr(args, "damping_scale", None)
    if scale is not None and not (math.isfinite(scale) and scale >= 0):
        raise ValueError(f"--damping-scale {scale:g}: expected a finite factor >= 0")
    if scale is not None and kind == "none" and scale != 1.0:
        raise ValueError("--damping-scale: scales the viscous roll damping; with --roll-damping none it does nothing")
    return kind, coefficients


def _write_sea_run(ds, path: str, meta: dict) -> None:
    """The run's time series as CSV (degrees, with a ``#`` metadata header) or netCDF, written atomically."""
    import numpy as np

    from rollkit.core import io

    if path.lower().endswith(".nc"):
        out = ds.copy()
        out.attrs.update({k: v for k, v in meta.items() if k not in out.attrs or k == "forces"})
        io.write_netcdf(out, path)
        return
    run = ds.isel(run=0)
    cols = [("time_s", run["time"].values, 3)]
    for name, col, scale, digits in (("surge", "surge_m", 1.0, 5), ("sway", "sway_m", 1.0, 5),
                                     ("heave", "heave_m", 1.0, 5), ("roll", "roll_deg", 180 / math.pi, 5),
                                     ("pitch", "pitch_deg", 180 / math.pi, 5), ("yaw", "yaw_deg", 180 / math.pi, 5),
                                     ("effective_wave_amplitude", "effective_wave_amplitude_m", 1.0, 5),
                                     ("effective_wave_crest", "effective_wave_crest_m", 1.0, 4),
                                     ("wave", "wave_m", 1.0, 5)):
        if name in run:
            cols.append((col, run[name].values * scale, digits))
    stacked = np.column_stack([c[1] for c in cols])
    if not np.all(np.isfinite(stacked)):
        raise ValueError(f"--out {path}: the simulation produced non-finite values (nothing written)")

    def write(tmp) -> None:
        with open(tmp, "w", encoding="utf-8", newline="") as fh:
            for key, value in meta.items():
                fh.write(f"# {key}: {' '.join(str(value).split())}\n")
            fh.write(",".join(c[0] for c in cols) + "\n")
            np.savetxt(fh, stacked, fmt=",".join(f"%.{c[2]}f" for c in cols))

    io._atomic_write(path, write)


def simulate_sea_command(args: argparse.Namespace) -> int:
    """``rollkit simulate --ship SHIP.json --sea ...``: one realisation, its statistics (text or JSON)."""
    start = time.perf_counter()
    for dest, flag in (("wave_height_m", "--wave-height-m"), ("wave_length_m", "--wave-length-m"),
                       ("wave_period_s", "--wave-period-s")):
        if getattr(args, dest, None) is not None:
            raise ValueError(f"{flag}: a regular-wave flag; with --sea the sea is irregular (give --hs-m/--tp-s)")
    for dest, flag in (("heave0_m", "--heave0-m"), ("pitch0_deg", "--pitch0-deg")):
        if getattr(args, dest, None) is not None:
            raise ValueError(f"{flag}: irregular-sea runs start from the calm equilibrium with an initial roll only")
    _common_checks(args)
    if args.rung == "gz" and getattr(args, "course_keeping", None) is not None:
        raise ValueError(f"{course_flag(args)}: the gz rung has no yaw (Grim's effective wave, roll only); the "
                         "autopilot is for --rung 6dof under way (on by default there)")
    if args.rung == "gz" and getattr(args, "forces", None) is not None:
        raise ValueError("--forces: the gz rung (Grim's effective wave) integrates roll only, with no force models; "
                         "use --rung 3dof or 6dof")
    if args.rung == "gz" and getattr(args, "radiation", None) not in (None, "constant"):
        raise ValueError("--radiation memory: the gz rung takes A44 and B44 at the natural roll frequency (constant); "
                         "use --rung 3dof or 6dof for the memory form")
    spectrum, comps, seed = _sea_inputs(args)
    roll0 = 2.0 if args.roll0_deg is None else args.roll0_deg
    _check("--roll0-deg", roll0, math.isfinite(roll0) and abs(roll0) < 60.0, "an initial roll with |roll0| < 60 deg")
    if args.out:
        if Path(args.out).suffix.lower() not in (".csv", ".nc"):
            raise ValueError(f"--out {args.out}: expected a .csv or .nc file name")
        _check_out(args.out)
    kind, coefficients = _coefficients(args)

    import numpy as np

    import rollkit
    from rollkit.analysis.roll_statistics import roll_statistics
    from rollkit.core.seas import irregular_sea
    from rollkit.core.units import KNOT_M_S
    from rollkit.dynamics.force_specs import force_spec
    from rollkit.dynamics.sea_runs import simulate_sea
    from rollkit.ship import load_ship

    ship = load_ship(args.ship)
    speed = (args.speed_kn or 0.0) * KNOT_M_S
    radiation = getattr(args, "radiation", None) or "memory"
    forces = hull_forces(args, args.rung, radiation, speed) if args.rung != "gz" else None
    heading = math.radians(args.heading_deg or 0.0)
    sea = irregular_sea(spectrum, components=comps, seed=seed, heading_rad=heading, spreading_s=args.spreading_s,
                        g=float(ship.g_m_s2))
    rad = _radiation_model(ship, args.ship, speed)
    t_sim = time.perf_counter()
    ds = simulate_sea(ship, [sea], rung=args.rung, roll_damping=kind, coefficients=coefficients, speed_m_s=speed,
                      duration_s=args.duration_s, dt_s=args.dt_s, roll0_rad=math.radians(roll0), radiation_model=rad,
                      decay_radiation=getattr(args, "decay_radiation", None) or "rung",
                      radiation=radiation, forces=forces,
                      damping_scale=args.damping_scale if args.damping_scale is not None else 1.0)
    t_sim = time.perf_counter() - t_sim
    if "wave" not in ds:   # gz: the elevation at midship in the ship's frame, sampled with the roll
        wave = sea.phasor_sums(ds["time"].values, sea.amplitude_m, 0.0, 0.0, speed)[0].real
        ds["wave"] = (("run", "time"), wave[None, :])
        ds["wave"].attrs.update(units="m", long_name="wave elevation at midship (earth axes moving with the ship)")
    wave = ds["wave"].values[0]
    run = ds.isel(run=0)
    cap = float(ds.attrs["capsize_angle_rad"])
    st = roll_statistics(run["time"].values, run["roll"].values, capsized=bool(run["capsized"]),
                         capsize_time_s=float(run["capsize_time"]), capsize_angle_rad=cap)
    deg = 180.0 / math.pi
    result = {
        "ship": ship.name, "rung": args.rung, "rung_detail": ds.attrs["rung"], "damping": ds.attrs["damping"],
        "sea": {"spectrum": spectrum.name, **spectrum.parameters, "components": comps, "seed": seed,
                "heading_deg": math.degrees(heading), "spreading_s": args.spreading_s,
                "hs_components_m": sea.hs_m, "hs_realised_m": 4.0 * float(np.std(wave))},
        "speed_kn": args.speed_kn or 0.0, "duration_s": float(args.duration_s), "dt_s": float(ds.attrs["dt_s"]),
        "natural_roll_period_s": float(ds.attrs["natural_roll_period_s"]),
        "roll_std_deg": st["std_rad"] * deg, "max_roll_deg": st["max_rad"] * deg, "mean_roll_deg": st["mean_rad"] * deg,
        "exceedances": {f"{lv:g}": {"events": e, "half_cycles": h}
                        for lv, e, h in zip(st["levels_deg"], st["events"], st["half_cycles"])},
        "capsized": bool(run["capsized"]), "capsize_time_s": float(run["capsize_time"]) if bool(run["capsized"]) else None,
        "grim_clipped_fraction": float(ds.attrs["grim_clipped_fraction"]) if "grim_clipped_fraction" in ds.attrs else None,
        "forces": None if forces is None else force_spec(forces),
        "damping_scale": args.damping_scale if args.damping_scale is not None else 1.0,
        "course_lost": bool(ds.attrs.get("course_lost_runs", 0)),
        "data": "synthetic sea (a seeded realisation of the spectrum) on the ship file's hull",
        "wall_s": time.perf_counter() - start, "simulation_wall_s": t_sim,
    }
    if result["sea"].get("normalise") is not None:
        result["sea"].pop("a_gamma", None)
    if args.rung != "gz":
        result["heave_std_m"] = float(np.std(run["heave"].values))
        result["pitch_std_deg"] = float(np.std(run["pitch"].values)) * deg
    if args.out:
        meta = {"source": "rollkit simulate --ship --sea", "ship": ship.name, "ship_file": args.ship, "rung": args.rung,
                "rung_detail": ds.attrs["rung"], "damping": ds.attrs["damping"], "sea_spectrum": spectrum.name,
                **{f"sea_{k}": v for k, v in spectrum.parameters.items()}, "sea_components": comps, "sea_seed": seed,
                "heading_deg": math.degrees(heading), "speed_kn": args.speed_kn or 0.0,
                "duration_s": float(args.duration_s), "dt_s": float(ds.attrs["dt_s"]), "roll0_deg": roll0,
                "damping_scale": args.damping_scale if args.damping_scale is not None else 1.0,
                "capsized": int(result["capsized"]), "rollkit_version": rollkit.__version__}
        if forces is not None:
            meta["forces"] = json.dumps(force_spec(forces))
        _write_sea_run(ds, args.out, meta)
    result = _finite(result)
    if args.json:
        _print_json(result)
    else:
        ex = ", ".join(f"{k} deg: {v['events']}" for k, v in result["exceedances"].items())
        sea_line = (f"{spectrum.name} Hs {spectrum.parameters.get('hs_m', float('nan')):.3g} m, "
                    f"Tp {spectrum.parameters.get('tp_s', float('nan')):.3g} s" if spectrum.name != "file"
                    else f"spectrum file {spectrum.parameters['path']}")
        rung_text = "gz rung (Grim's effective wave)" if args.rung == "gz" else f"{args.rung} rung"
        print(f"{ship.name}, {rung_text}, {sea_line}, {comps} components, seed {seed}, "
              f"heading {math.degrees(heading):g} deg, {args.speed_kn or 0.0:g} kn, {args.duration_s:g} s, "
              f"damping {result['damping']}:\n"
              f"  roll std {result['roll_std_deg']:.2f} deg, largest {result['max_roll_deg']:.1f} deg"
              + (f" (capsized at {result['capsize_time_s']:.0f} s)" if result["capsized"] else "")
              + f"; episodes beyond {ex}\n  realised Hs {result['sea']['hs_realised_m']:.2f} m "
                f"(synthetic sea on the ship file's hull)")
    return 0


def add_sea_state_parser(sub) -> argparse.ArgumentParser:
    """The ``sea-state`` subcommand."""
    p = sub.add_parser("sea-state", help="short-term roll statistics of a sea state: the probability per hour of "
                                         "rolling beyond 25/30/40 deg, from realisations (default gz rung, Grim's wave)")
    p.add_argument("--ship", required=True, metavar="SHIP.json", help="ship file")
    add_sea_arguments(p)
    p.set_defaults(sea="jonswap")
    p.add_argument("--realisations", type=int, default=20, help="number of realisations (default 20)")
    p.add_argument("--duration-s", type=float, default=None, help="duration of each realisation [s] (default 10800)")
    p.add_argument("--settle-s", type=float, default=300.0,
                   help="start-up part left out of the statistics [s] (default 300)")
    p.add_argument("--heading-deg", type=float, default=None, help="mean wave heading [deg]: 0 following, 180 head")
    p.add_argument("--speed-kn", type=float, default=None, help="forward speed [kn] (default 0)")
    p.add_argument("--rung", choices=["gz", "3dof", "6dof"], default=None,
                   help="gz (default: Grim's effective wave) or 3dof/6dof (the sea at the stations; 6dof some 13 s "
                        "per hour of sea on one core)")
    p.add_argument("--roll-damping", default=None, metavar="none|ikeda|decay|FILE.json",
                   help="viscous roll damping (default ikeda)")
    p.add_argument("--damping-scale", type=float, default=None, metavar="FACTOR",
                   help="multiply the viscous roll damping by FACTOR (>= 0, default 1), as simulate --damping-scale")
    p.add_argument("--decay", nargs="+", default=[], metavar="REC.csv", help="decay records (--roll-damping decay)")
    p.add_argument("--dt-s", type=float, default=None, help="fixed time step [s]")
    p.add_argument("--scheduler", default=None,
                   help="local (default: a cluster of --workers processes), synchronous, or tcp://HOST:PORT")
    p.add_argument("--workers", type=int, default=2, help="worker processes of a local cluster (default 2)")
    p.add_argument("--out", default=None, metavar="SS.nc", help="write the statistics (netCDF)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=sea_state_command)
    return p


def sea_state_command(args: argparse.Namespace) -> int:
    """``rollkit sea-state``: realisations of one sea state, their statistics."""
    start = time.perf_counter()
    _common_checks(args)
    spectrum, comps, seed = _sea_inputs(args)
    _check("--realisations", args.realisations, 1 <= args.realisations <= 10000, "an integer in [1, 10000]")
    _check("--settle-s", args.settle_s, math.isfinite(args.settle_s) and 0 <= args.settle_s < args.duration_s,
           "a start-up time in [0, duration)")
    _check("--workers", args.workers, args.workers >= 1, "an integer >= 1")
    if args.out:
        if Path(args.out).suffix.lower() != ".nc":
            raise ValueError(f"--out {args.out}: expected a .nc file name")
        _check_out(args.out)
    if args.scheduler not in (None, "local", "synchronous") and not str(args.scheduler).startswith("tcp://"):
        raise ValueError(f"--scheduler {args.scheduler}: expected local, synchronous or tcp://HOST:PORT")
    kind, coefficients = _coefficients(args)

    from rollkit.core import io
    from rollkit.core.units import KNOT_M_S
    from rollkit.lab.sea_state import SeaSpec, sea_state
    from rollkit.ship import load_ship

    ship = load_ship(args.ship)
    speed = (args.speed_kn or 0.0) * KNOT_M_S
    spec = SeaSpec(rung=args.rung, roll_damping=kind, duration_s=float(args.duration_s), components=comps,
                   heading_rad=math.radians(args.heading_deg or 0.0), speed_m_s=speed, spreading_s=args.spreading_s,
                   dt_s=args.dt_s, settle_s=float(args.settle_s), coefficients=coefficients,
                   damping_scale=args.damping_scale if args.damping_scale is not None else 1.0)
    rad = _radiation_model(ship, args.ship, speed)
    ds = sea_state(ship, spectrum, realisations=args.realisations, seed=seed, spec=spec, radiation_model=rad,
                   scheduler=args.scheduler, workers=args.workers)
    if args.out:
        io.write_netcdf(ds, args.out)
    deg = 180.0 / math.pi
    levels = [round(float(x) * deg, 9) for x in ds["level"].values]
    result = {"ship": ship.name, "rung": args.rung, "damping": ds.attrs["damping"], "spectrum": spectrum.name,
              **{k: v for k, v in spectrum.parameters.items() if k in ("hs_m", "tp_s", "gamma", "path")},
              "realisations": int(args.realisations), "duration_s": float(args.duration_s),
              "exposure_h": float(ds.attrs["exposure_h"]), "heading_deg": args.heading_deg or 0.0,
              "speed_kn": args.speed_kn or 0.0,
              "damping_scale": args.damping_scale if args.damping_scale is not None else 1.0,
              "levels_deg": levels,
              "probability_per_hour": [float(x) for x in ds["probability_per_hour"].values],
              "probability_per_hour_lower": [float(x) for x in ds["probability_per_hour_lower"].values],
              "probability_per_hour_upper": [float(x) for x in ds["probability_per_hour_upper"].values],
              "fraction_of_realisations_exceeding": [float(x) for x in ds["fraction_exceeding"].values],
              "largest_roll_deg": {"median": float(ds["largest_roll"].median()) * deg,
                                   "max": float(ds["largest_roll"].max()) * deg},
              "capsized": int(ds["capsized"].sum()), "out": args.out,
              "data": "synthetic: seeded realisations of the spectrum on the ship file's hull",
              "wall_s": time.perf_counter() - start}
    result = _finite(result)
    if args.json:
        _print_json(result)
    else:
        rung_text = "gz rung (Grim's effective wave)" if args.rung == "gz" else f"{args.rung} rung"
        lines = [f"{ship.name}, {rung_text}, {spectrum.name} "
                 + (f"Hs {result.get('hs_m', float('nan')):.3g} m Tp {result.get('tp_s', float('nan')):.3g} s"
                    if "hs_m" in result else f"spectrum file {result.get('path')}")
                 + f", {args.realisations} x {args.duration_s:g} s ({result['exposure_h']:.1f} h after start-up), "
                   f"damping {result['damping']}:"]
        for lv, p, lo, hi, fr in zip(levels, result["probability_per_hour"], result["probability_per_hour_lower"],
                                     result["probability_per_hour_upper"], result["fraction_of_realisations_exceeding"]):
            lines.append(f"  beyond {lv:g} deg: {p:.3g} per hour (95 % {lo:.3g}-{hi:.3g}); "
                         f"{fr:.0%} of realisations")
        lines.append(f"  largest roll: median {result['largest_roll_deg']['median']:.1f} deg, "
                     f"max {result['largest_roll_deg']['max']:.1f} deg; capsized {result['capsized']}")
        lines.append("  (synthetic seas on the ship file's hull)")
        print("\n".join(lines))
    return 0
