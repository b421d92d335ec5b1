"""``rollkit diagnose --ship``: the hull diagnosis's command (thin over :mod:`rollkit.analysis.hull_diagnosis`)."""

from __future__ import annotations

import argparse
import math
import os
import sys


__all__ = ["diagnose_hull_command", "change_text", "not_pinned_down"]

#: How each candidate's parameter reads as a change (symbol, unit, factor for printing).
_CHANGE = {"kg_m": ("ΔKG", "m", 1.0), "heel_arm_m": ("y_G", "m", 1.0), "kxx_rel": ("Δk_xx", "%", 100.0),
           "hardening": ("Δ hardening", "", 1.0), "mean_shift": ("Δ mean GZ change", "", 1.0),
           "modulation": ("Δ GZ modulation", "", 1.0), "growth": ("damping growth", "", 1.0),
           "effectiveness": ("bilge-keel effectiveness ×", "", 1.0), "delay_s": ("sensor delay", "s", 1.0),
           "flare_factor": ("flare ×", "", 1.0), "bilge_fullness": ("bilge fullness", "", 1.0)}


def change_text(name: str, value: float, ship=None) -> str:
    """A fitted parameter printed as the change it is (``ΔKG = +0.179 m``, ``Δk_xx = +6.1 % (9.10 → 9.66 m)``)."""
    sym, unit, f = _CHANGE.get(name, (name, "", 1.0))
    if name == "effectiveness":
        return f"bilge-keel effectiveness × {value:.2f}"
    if name == "flare_factor":
        return f"flare above the waterline × {value:.2f}"
    if name == "bilge_fullness" and ship is not None:
        from rollkit.geometry.transforms import bilge_radius_m
        from rollkit.ship import ship_with_form

        other = ship_with_form(ship, bilge=value)
        r0 = bilge_radius_m(ship.hull, ship.hull.waterline_height(ship.draft_m, ship.trim_m, ship.lpp_m))
        r1 = bilge_radius_m(other.hull, other.hull.waterline_height(other.draft_m, other.trim_m, other.lpp_m))
        return f"bilge fullness {value:+.2f} (midship bilge radius {r0:.2f} → {r1:.2f} m, same displacement and GM)"
    text = f"{sym} = {f * value:+.3g}" + (f" {unit}" if unit else "")
    if ship is not None and name == "kg_m":
        text += f" (KG {float(ship.kg_m):.2f} → {float(ship.kg_m) + value:.2f} m)"
    if ship is not None and name == "kxx_rel":
        text += f" (k_xx {float(ship.kxx_m):.2f} → {float(ship.kxx_m) * (1 + value):.2f} m)"
    return text


def _damping(args: argparse.Namespace) -> tuple[str, dict | None, str]:
    """``--roll-damping`` of the hull diagnosis: (kind, coefficients, what the output calls it).

    Default: ``decay`` when decay records are given, else ``ikeda``; ``FILE.json`` is a coefficient
    file (:func:`rollkit.cli.common.read_roll_damping_file`).
    """
    from rollkit.cli.common import read_roll_damping_file

    arg = args.roll_damping or ("decay" if args.decay else "ikeda")
    if arg == "decay":
        if not args.decay:
            raise ValueError("--roll-damping decay: needs the decay records (--decay D.csv ...); without them use "
                             "--roll-damping ikeda or a coefficient file FILE.json")
        return "decay", None, "decay (fitted to the decay records)"
    if arg == "ikeda":
        return "ikeda", None, "ikeda" + ("" if args.roll_damping else " (no decay records: the default)")
    if arg in ("none", "blended"):
        raise ValueError(f"--roll-damping {arg}: the hull diagnosis takes decay, ikeda or a coefficient file FILE.json")
    return "coefficients", read_roll_damping_file(arg), f"coefficient file {arg}"


def _check_inputs(args: argparse.Namespace) -> list[str] | None:
    """Bad flags and duplicate files, before any work: one line each (ValueError)."""
    if not args.runs and not args.amplitudes:
        raise ValueError("diagnose --ship: give runs in waves (--runs R.csv ...), measured amplitudes "
                         "(--amplitudes TABLE.csv) or both")
    if args.write_ship is not None:
        from pathlib import Path

        out = Path(args.write_ship)
        if out.suffix.lower() != ".json":
            raise ValueError(f"--write-ship {args.write_ship}: expected a ship file name ending in .json")
        if out.exists() and out.resolve() == Path(args.ship).resolve():
            raise ValueError(f"--write-ship {args.write_ship}: is the ship file diagnosed (--ship); write the "
                             "extended ship to another file")
    for flag, paths in (("--decay", args.decay), ("--runs", args.runs)):
        real = [os.path.realpath(p) for p in paths]
        for i, p in enumerate(real):
            if p in real[:i]:
                raise ValueError(f"{flag}: {paths[i]} is given twice (each record counts once)")
    prior = args.roll_offset_prior_deg
    if prior is not None and not (math.isfinite(prior) and 0.0 <= prior <= 5.0):
        raise ValueError(f"--roll-offset-prior-deg: expected a prior sd in [0, 5] deg, got {prior:g}")
    if args.candidates is None:
        return None
    from rollkit.analysis.hull_diagnosis import CANDIDATES

    names = [c.strip() for item in args.candidates for c in item.split(",") if c.strip()]
    if not names:
        raise ValueError(f"--candidates: no candidate named; known: {', '.join(CANDIDATES)}")
    unknown = [c for c in names if c not in CANDIDATES]
    if unknown:
        raise ValueError(f"--candidates: unknown cause(s) {', '.join(unknown)}; known: {', '.join(CANDIDATES)}")
    return names


def diagnose_hull_command(args: argparse.Namespace) -> int:
    """``rollkit diagnose --ship``: the diagnosis on the hull (rollkit.analysis.hull_diagnosis)."""
    candidates = _check_inputs(args)
    from rollkit.analysis import hull_diagnosis as hd
    from rollkit.cli.common import _finite, _print_json, _radiation_model, _read_decay, _read_options
    from rollkit.core import io
    from rollkit.ship import load_ship

    kind, coefficients, damping_text = _damping(args)
    ship = load_ship(args.ship)
    from rollkit.cli.common import _refuse_ship_changes

    _refuse_ship_changes(ship, args.ship, "the hull diagnosis")
    table = _amplitude_runs(args.amplitudes, ship) if args.amplitudes else None
    decay_records = _read_decay(args.decay, args)
    runs = [io.read_record(p, require_wave=True, wave_col=args.wave_col, **_read_options(args)) for p in args.runs]
    if table is not None:
        runs = runs + table[1]
    bar = None
    if not args.quiet and sys.stderr.isatty():
        from tqdm.auto import tqdm

        n = len(candidates or hd.CANDIDATES) + 6
        bar = tqdm(total=n, desc="diagnose", unit="step", leave=False, file=sys.stderr)

    def progress(message: str) -> None:
        if bar is not None:
            bar.set_postfix_str(message[:60])
            bar.update(1)

    rad = _radiation_model(ship, args.ship, 0.0)
    try:
        model = hd.HullModel(ship, rad, decay_records, roll_damping=kind, coefficients=coefficients)
        result = hd.diagnose_hull(ship, decay_records, runs, radiation=rad, rung=args.rung, model=model,
                                  roll_damping=kind, candidates=candidates, progress=progress,
                                  offset_prior_deg=(0.25 if args.roll_offset_prior_deg is None
                                                    else args.roll_offset_prior_deg))
    finally:
        if bar is not None:
            bar.close()
    out = result.to_dict()
    out["damping"] = damping_text
    fitted = result.extended_obs.run_amplitude if result.extended_obs is not None else None
    for j, row in enumerate(out["runs"]):   # the named model fitted on every run (what --write-ship carries)
        row["fitted_deg"] = None if fitted is None or not math.isfinite(fitted[j]) else math.degrees(float(fitted[j]))
    if table is not None:
        out["amplitude_table"] = {"file": args.amplitudes, "tests": len(table[1]), "sigma": table[0]}
    if not decay_records:
        out["not_pinned_down"] = not_pinned_down(out, damping_text)
    write_error = None
    if args.write_ship is not None:
        from rollkit.analysis.extended_ship import write_extended_ship

        try:
            out["write_ship"] = write_extended_ship(args.ship, out["cause"], out["parameters"], args.write_ship,
                                                    source="rollkit diagnose --ship").to_dict()
        except ValueError as exc:   # nothing to write: the diagnosis is still printed, then one error line
            write_error = exc
            out["write_ship"] = None
    out = _finite(out)
    if args.json:
        _print_json(out)
    else:
        print(_text(out, ship, args, len(runs), len(decay_records)))
    if write_error is not None:
        raise write_error
    return 0


def _amplitude_runs(path: str, ship) -> tuple[str, list]:
    """``--amplitudes TABLE.csv`` as amplitude-only runs (:func:`rollkit.core.amplitude_table.read_amplitude_table`).

    How the tests were started is unknown: each is simulated from 2° and from 25° and its
    measurement compared with the branch it can be on (:attr:`RunData.roll0_large`).

    Returns the uncertainty's source and the runs, named ``<file>:<test>``. Refused (one line naming
    the file, row and column): a speed other than 0 (the hull diagnosis takes zero-speed runs) and a
    heading the gz rung cannot take (|cos| < 0.05, beam seas).
    """
    from pathlib import Path

    from rollkit.analysis.branches import LARGE_ROLL0_RAD, SMALL_ROLL0_RAD
    from rollkit.analysis.hull_diagnosis import RunData
    from rollkit.core.amplitude_table import check_lengths, read_amplitude_table
    from rollkit.core.io import RecordError
    from rollkit.dynamics.hull import RegularWave

    t = read_amplitude_table(path)
    check_lengths(t, float(ship.lpp_m))
    runs = []
    for n, name in enumerate(t["test"].values, start=1):
        row = t.sel(test=name)
        if float(row["speed_kn"]) != 0.0:
            raise RecordError(path, f"row {n} (test {name}), column 'speed_kn': {float(row['speed_kn']):g} (the hull "
                                    "diagnosis takes zero-speed runs only: expected 0)")
        heading = float(row["heading"])
        if abs(math.cos(heading)) < 0.05:
            raise RecordError(path, f"row {n} (test {name}), column 'heading_deg': {math.degrees(heading):g} (the gz "
                                    "rung of the diagnosis needs a wave along the ship, |cos heading| >= 0.05)")
        wave = RegularWave(float(row["wave_height"]), float(row["wave_length"]), heading_rad=heading)
        runs.append(RunData(f"{Path(path).name}:{name}", wave, SMALL_ROLL0_RAD, roll0_large=LARGE_ROLL0_RAD,
                            amplitude_only=float(row["roll_amplitude"]), amplitude_sigma=float(row["sigma"])))
    return str(t.attrs["sigma_source"]), runs


def not_pinned_down(out: dict, damping_text: str) -> list[str]:
    """What a diagnosis without decay records cannot pin down (printed and in the JSON's ``not_pinned_down``)."""
    from rollkit.analysis.hull_diagnosis import EVIDENCE_THRESHOLD

    lines = [f"the damping level is assumed ({damping_text}), not measured: steady amplitudes fix the balance of "
             "damping against the parametric excitation, so a different damping level with a different restoring or "
             "inertia change (k_xx, KG, the GZ in waves) gives the same amplitudes; decay records would measure it",
             "the calm-water roll period is not measured (no decays): k_xx and a KG or GZ change are told apart only "
             "through how the amplitudes vary from wave to wave"]
    ev = [e for e in out.get("evidence", []) if e.get("score") is not None]
    if ev and out["cause"] not in ("none", "unexplained"):
        top = next((e for e in ev if e["cause"] == out["cause"]), ev[0])
        thr = out["chi2"].get("threshold", EVIDENCE_THRESHOLD)
        close = [e for e in ev if e is not top and e["score"] > thr and top["score"] - e["score"] <= thr]
        if close:
            lines.append(f"these amplitudes do not tell {out['cause']} (score {top['score']:.1f}) apart from "
                         + ", ".join(f"{e['cause']} ({_what(e)}, score {e['score']:.1f})" for e in close)
                         + f": within the threshold {thr:g} of each other")
    return lines


def _what(e: dict) -> str:
    if e.get("values"):
        return ", ".join(change_text(k, v) for k, v in e["values"].items())
    return change_text(e["parameter"], e["value"]) if e.get("parameter") else e["cause"]


def _branch(label: str | None) -> str:
    """How a prediction's branch reads after its amplitude (runs simulated from 2° and 25°)."""
    from rollkit.analysis.branches import LARGE_ROLL0_RAD, SMALL_ROLL0_RAD

    return {"large": f" [large-amplitude branch, from {math.degrees(LARGE_ROLL0_RAD):.0f} deg]",
            "small": f" [branch from {math.degrees(SMALL_ROLL0_RAD):.0f} deg; the large one differs]"}.get(label, "")


def _text(out: dict, ship, args, n_runs: int, n_decays: int) -> str:
    from rollkit.analysis.hull_diagnosis import GROWN_RAD

    amp = out.get("amplitude_table")
    lines = [f"{ship.name} on the {out['rung']} rung (candidates searched on gz; answer confirmed on "
             f"{out['confirmed_on']}), damping {out.get('damping', args.roll_damping)}; {n_runs} runs"
             + (f" ({amp['tests']} amplitude-only from {amp['file']}, uncertainty: {amp['sigma']})" if amp else "")
             + f", {n_decays} decays, {out['chi2']['n_obs']} observables"]
    for note in out.get("notes", []):
        lines.append(f"  note: {note}")
    for r in out["runs"]:
        ext = "" if r["extended_deg"] is None else f", extended {r['extended_deg']:.1f} deg (leave-one-out)"
        cap = " (baseline capsized)" if r["baseline_capsized"] else ""
        unsettled = "" if r["settled"] else " (measured: not settled)"
        more = ""
        if r.get("measured_onset_s") is not None:
            b_on = "none" if r.get("baseline_onset_s") is None else f"{r['baseline_onset_s']:.0f} s"
            more += f"; onset {r['measured_onset_s']:.0f} s vs {b_on}"
        grown = r["measured_deg"] >= math.degrees(GROWN_RAD)   # a phase to the wave means something only then
        if grown and r.get("measured_phase_deg") is not None and r.get("baseline_phase_deg") is not None:
            off = (r["baseline_phase_deg"] - r["measured_phase_deg"] + 90.0) % 180.0 - 90.0   # psi is mod 180 deg
            more += f"; phase off by {off:+.0f} deg"
        fit = "" if r.get("fitted_deg") is None else f", fitted {r['fitted_deg']:.1f} deg"
        lines.append(f"  {r['file']}: measured {r['measured_deg']:.1f} deg{unsettled}, baseline "
                     f"{r['baseline_deg']:.1f} deg{_branch(r.get('baseline_branch'))}{cap}{fit}{ext}"
                     f"{_branch(r.get('extended_branch'))}{more}")
    changes = "; ".join(change_text(k, v, ship) for k, v in out["parameters"].items())
    c2 = out["chi2"]
    lines.append(f"cause: {out['cause']}" + (f" ({changes})" if changes else "")
                 + f"; chi2 {c2['baseline']:.1f} -> {c2['final']:.1f} for {c2['n_obs']} observables, "
                   f"p = {c2['p_value']:.3g}")
    off = out.get("roll_offset") or {}
    if off:
        lines.append(f"roll-sensor zero offset (a nuisance, prior sd {off['prior_sd_deg']:.2f} deg): "
                     f"{off['estimate_deg']:+.3f} ± {off['sd_deg']:.3f} deg")
    for e in out["evidence"][:4]:
        lines.append(f"  {e['cause']}: score {e['score']:.1f} (delta log L {e['delta_loglik']:.1f}, "
                     f"{e['n_params']} parameter{'s' if e['n_params'] != 1 else ''})")
    for r in out["remaining"]:
        lines.append(f"  remains: {r['observable']} of {r['record']} off by {r['residual_sigma']:+.1f} sigma")
    b = out.get("best_candidate")
    if b:
        what = (", ".join(change_text(k, v) for k, v in b["values"].items()) if b.get("values") else
                (change_text(b["parameter"], b["value"]) if b.get("parameter") else b["cause"]))
        lines.append(f"best candidate (not named: {b['why_not_named']}): {b['cause']} ({what}), score "
                     f"{b['score']:.1f} against the threshold {b['threshold']:g}")
    g = out["gain"]
    if g is not None and g.get("ratio") is not None:
        word = "loss" if g["ratio"] < 1.0 else "gain"
        lines.append(f"{word} (leave-one-out): amplitude RMS {g['baseline_rms_deg']:.2f} -> "
                     f"{g['extended_rms_deg']:.2f} deg, ratio {g['ratio']:.2f}"
                     + (" (the extension does worse on held-out runs)" if word == "loss" else ""))
    for note in out.get("not_pinned_down") or []:
        lines.append(f"amplitudes alone: {note}")
    w = out.get("write_ship")
    if w:
        what = "; ".join(f"{c['field']} {c['from']:g} -> {c['to']:g}" for c in w["changes"])
        lines.append(f"wrote {w['path']}: {what} (hull {w['hull']})"
                     + ("; model_changes: the gz rung only (rollkit simulate --ship ... --rung gz)" if w["gz_only"]
                        else ""))
        for d in w["left_out"]:
            lines.append(f"  left out of the ship file: {d['parameter']} ({d['why']})")
    lines.append(f"{out['wall_s']:.0f} s")
    return "\n".join(lines)
