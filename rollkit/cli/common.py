"""Helpers the ``rollkit`` commands share: JSON output, record and damping-file readers, the radiation cache.

One module below :mod:`rollkit.cli.commands` and :mod:`rollkit.cli.hull_diagnose`, so that the
commands import it and not each other.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence

#: Beyond this the tqdm bar appears (runs shorter than this stay quiet) [s].
PROGRESS_DELAY_S = 2.0


def _json_default(value):
    if hasattr(value, "item"):
        return value.item()
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


def _print_json(obj) -> None:
    """One strict-JSON object on stdout."""
    json.dump(obj, sys.stdout, default=_json_default)
    sys.stdout.write("\n")


def _finite(obj):
    """Replace non-finite floats by None so the output is strict JSON."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_finite(v) for v in obj]
    return obj


def _read_options(args: argparse.Namespace) -> dict:
    """Column and unit options of the record readers (``--time-col``, ``--roll-col``, ``--roll-unit``)."""
    return {"time_col": args.time_col, "roll_col": args.roll_col, "roll_unit": args.roll_unit}


def _read_decay(paths: Sequence[str], args: argparse.Namespace) -> list:
    from rollkit.core import io

    return [io.read_record(p, **_read_options(args)) for p in paths]


_COEFFICIENT_KEYS = ("nu", "alpha", "beta", "omega", "includes_radiation", "description")


def _number_field(path: str, data: dict, key: str) -> float:
    v = data[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ValueError(f"{path}: key {key!r} must be a number, got {json.dumps(v)}")
    v = float(v)
    if not (math.isfinite(v) and v >= 0):
        raise ValueError(f"{path}: key {key!r} = {v:g}: expected a finite number >= 0")
    return v


def read_roll_damping_file(path: str) -> dict:
    """A coefficient file ``{"nu", "alpha", "beta"[, "omega"][, "includes_radiation"]}`` (decay-fit symbols).

    ``nu`` [1/s], ``alpha`` [1/rad], ``beta`` [s/rad²] per unit total roll inertia (missing
    ones are 0, at least one given); ``omega`` [rad/s] the frequency they were measured at
    (default: the ship's natural roll frequency); ``includes_radiation`` (default true) whether
    ``nu`` is the total linear damping, radiation included, as a decay fit measures it.
    """
    from pathlib import Path

    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ValueError(f"--roll-damping: no such file {path} (expected none, ikeda, blended, decay or a "
                         "coefficient file FILE.json)") from None
    except UnicodeDecodeError:
        raise ValueError(f"{path}: not a UTF-8 text file (expected a JSON object {{\"nu\", \"alpha\", \"beta\"}})") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}: not valid JSON (line {exc.lineno}: {exc.msg}); expected an object "
                         "{\"nu\": .., \"alpha\": .., \"beta\": ..}") from None
    if not isinstance(data, dict):
        raise ValueError(f"{path}: expected a JSON object {{\"nu\": .., \"alpha\": .., \"beta\": ..}}, "
                         f"got a {type(data).__name__}")
    unknown = [k for k in data if k not in _COEFFICIENT_KEYS]
    if unknown:
        raise ValueError(f"{path}: unknown key {unknown[0]!r} (allowed: {', '.join(_COEFFICIENT_KEYS)})")
    if not any(k in data for k in ("nu", "alpha", "beta")):
        raise ValueError(f"{path}: expected at least one of the keys 'nu', 'alpha', 'beta'")
    out = {k: _number_field(path, data, k) if k in data else 0.0 for k in ("nu", "alpha", "beta")}
    if "omega" in data and data["omega"] is not None:
        out["omega"] = _number_field(path, data, "omega")
        if out["omega"] == 0:
            raise ValueError(f"{path}: key 'omega' = 0: expected the roll frequency of the coefficients > 0 rad/s")
    if "includes_radiation" in data:
        if not isinstance(data["includes_radiation"], bool):
            raise ValueError(f"{path}: key 'includes_radiation' must be true or false, "
                             f"got {json.dumps(data['includes_radiation'])}")
        out["includes_radiation"] = data["includes_radiation"]
    if "description" in data and not isinstance(data["description"], str):
        raise ValueError(f"{path}: key 'description' must be a string")
    return out


def cache_dir():
    """The user cache folder of rollkit (:func:`rollkit.hydrodynamics.cache.cache_dir`)."""
    from rollkit.hydrodynamics.cache import cache_dir as folder

    return folder()


def _radiation_model(ship, ship_path: str, speed_m_s: float, progress: bool = False):
    """The cached radiation model (:func:`rollkit.hydrodynamics.cache.cached_radiation_model`);
    ``progress``: a bar while a cold cache is built."""
    from rollkit.hydrodynamics.cache import cached_radiation_model

    bar = _BuildProgress(progress, ship.name)
    try:
        return cached_radiation_model(ship, ship_path, speed_m_s, progress=bar if progress else None)
    finally:
        bar.close()


class _BuildProgress:
    """A bar over the cold radiation-model build (the strip theory of the dense grid, ~25 s once per ship)."""

    def __init__(self, enabled: bool, ship_name: str) -> None:
        self.enabled, self.name, self.bar = enabled, ship_name, None

    def __call__(self, done: int, total: int) -> None:
        if not self.enabled:
            return
        if self.bar is None:
            from tqdm.auto import tqdm

            self.bar = tqdm(total=total, desc=f"radiation model of {self.name}: strip theory (once, then cached)",
                            unit="freq", leave=False, file=sys.stderr)
        self.bar.update(done - self.bar.n)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _refuse_ship_changes(ship, path: str, command: str) -> None:
    """A ship file's ``tcg_m`` and ``model_changes`` are honoured by ``rollkit simulate --ship`` only (one line)."""
    what = [k for k, v in (("tcg_m", ship.tcg_m), ("model_changes", ship.model_changes)) if v]
    if what:
        raise ValueError(f"{path}: {' and '.join(what)} are honoured by rollkit simulate --ship only; {command} "
                         "does not take them yet (remove them, or simulate the runs one by one)")


def _check_out(out: str | None, flag: str = "--out") -> None:
    """An output path that can be written: refused before the work, naming the flag."""
    import os
    from pathlib import Path

    if not out:
        return
    p = Path(out)
    if p.is_dir():
        raise ValueError(f"{flag} {out}: is a directory (expected a file name)")
    folder = p.parent if str(p.parent) else Path(".")
    probe = folder
    while not probe.exists() and probe != probe.parent:
        probe = probe.parent
    if probe.exists() and not probe.is_dir():
        raise ValueError(f"{flag} {out}: cannot be written, {probe} is a file, not a folder")
    import tempfile

    try:   # the writers put a temporary file beside the output and rename it: try exactly that
        fd, tmp = tempfile.mkstemp(dir=probe, prefix=".rollkit-write-test-", suffix=".tmp")
        os.close(fd)
        os.unlink(tmp)
    except OSError as exc:
        raise ValueError(f"{flag} {out}: cannot be written, the folder {probe} does not take new files "
                         f"({exc.strerror or exc})") from None


def course_flag(args: argparse.Namespace) -> str:
    """The course-keeping flag as the user gave it (``--course-keeping`` or ``--no-course-keeping``)."""
    return "--no-course-keeping" if getattr(args, "course_keeping", None) is False else "--course-keeping"


def hull_forces(args: argparse.Namespace, rung: str, radiation: str, speed_m_s: float) -> list:
    """The force models of a 3dof/6dof run from ``--forces``, ``--course-keeping`` and ``--radiation``.

    ``--forces FILE.json`` names the list (:func:`rollkit.dynamics.force_specs.read_forces`; its
    ``"standard"`` entry takes ``--radiation``); without it the list is the standard one with a
    yaw autopilot as ``--course-keeping``/``--no-course-keeping`` say, by default on the 6dof
    rung under way (:func:`rollkit.dynamics.forces.default_forces`).

    Raises
    ------
    ValueError
        ``--forces`` with a course-keeping flag; a file whose radiation model differs from
        ``--radiation`` given on the command line; the file's own errors.
    """
    from rollkit.dynamics import force_specs, forces as fm

    keep = getattr(args, "course_keeping", None)
    path = getattr(args, "forces", None)
    if keep is not None and rung == "3dof":
        raise ValueError(f"{course_flag(args)}: the 3dof rung has no yaw (heave, roll and pitch only); the autopilot "
                         "is the 6dof rung's (on by default under way)")
    if path is None:
        return fm.forces_with_course_keeping(radiation, keep, rung=rung, speed_m_s=speed_m_s)
    if keep is not None:
        raise ValueError(f"{course_flag(args)}: with --forces {path} the file names the force list (add or leave out "
                         '{"model": "course_keeping"} there)')
    models = force_specs.read_forces(path, radiation=radiation)
    kinds = [m.kind for m in models if isinstance(m, fm.Radiation)]
    given = getattr(args, "radiation", None)
    if given is not None and kinds and kinds[0] != given:
        raise ValueError(f"--radiation {given}: the force file {path} has a {kinds[0]} radiation model")
    if given is not None and not kinds:
        raise ValueError(f"--radiation {given}: the force file {path} has no radiation model (add \"standard\" or "
                         '{"model": "radiation"})')
    return models
