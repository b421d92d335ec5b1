"""A run's force list as data: read from a run file, written into a run's metadata.

A force file (``simulate --forces FILE.json``) names the models
:class:`~rollkit.dynamics.hull.HullSimulator` sums, in order::

    {"forces": [
        "standard",
        {"model": "course_keeping", "period_s": 40},
        {"model": "constant_force", "vector": [0, 0, 0, 2.0e7, 0, 0], "ramp": true,
         "name": "wind_heel"},
        {"model": "my_tank.py:AntiRollTank", "mass_fraction": 0.02}
    ]}

An entry is a model's name (a string) or an object with ``"model"`` and the model's keyword
arguments. The names are those of :data:`FORCE_MODELS`; ``"standard"`` stands for
:func:`rollkit.dynamics.forces.standard_forces` (its radiation kind is the caller's, e.g.
``--radiation``). A user's class is ``"module:Class"`` (an importable module) or
``"file.py:Class"`` (a path relative to the force file): adding a force is a new class, not an
edit of the simulator. :func:`force_spec` writes a list back in the same form (the models'
names and parameters), which is what a run's JSON and output files record.
"""

from __future__ import annotations

import importlib
import importlib.util
import inspect
import json
import warnings
from collections.abc import Sequence
from pathlib import Path

import rollkit.dynamics.forces as fm
from rollkit import RollkitWarning

__all__ = ["FORCE_MODELS", "ForceFileError", "force_spec", "forces_from_spec", "read_forces"]

#: the models a force file can name, by name
FORCE_MODELS: dict[str, type] = {
    "hydrostatics+froude_krylov": fm.HydrostaticFroudeKrylov,
    "diffraction": fm.Diffraction,
    "viscous_roll_damping": fm.RollDamping,
    "radiation": fm.Radiation,
    "station_keeping": fm.StationKeeping,
    "course_keeping": fm.CourseKeeping,
    "constant_force": fm.ConstantForce,
}
#: the parameters :func:`force_spec` records per built-in model (attribute names = keyword arguments)
_PARAMETERS = {"hydrostatics+froude_krylov": ("n_basis",), "radiation": ("kind",),
               "course_keeping": ("period_s", "damping_ratio"), "constant_force": ("vector", "ramp", "name")}


class ForceFileError(ValueError):
    """A force file or spec that cannot be read (the message names the file, entry and field)."""


def read_forces(path: str | Path, *, radiation: str = "memory") -> list[fm.ForceModel]:
    """The force models a force file names (module docstring).

    Parameters
    ----------
    path : str or Path
        JSON file with a ``"forces"`` list.
    radiation : {"memory", "constant"}
        The Radiation kind of a ``"standard"`` entry.

    Raises
    ------
    ForceFileError
        Unreadable JSON, no ``"forces"`` list, an unknown model or class, bad parameters.
    """
    p = Path(path)
    try:
        data = json.loads(p.read_text())
    except FileNotFoundError:
        raise ForceFileError(f"{p}: no such force file") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ForceFileError(f"{p}: not a JSON force file ({exc})") from None
    if not isinstance(data, dict) or not isinstance(data.get("forces"), list):
        raise ForceFileError(f'{p}: expected an object with a "forces" list (e.g. {{"forces": ["standard"]}})')
    unknown = sorted(set(data) - {"forces", "description"})
    if unknown:
        raise ForceFileError(f'{p}: unknown key {unknown[0]!r}; a force file has "forces" (and an optional '
                             '"description")')
    return forces_from_spec(data["forces"], source=str(p), base_dir=p.parent, radiation=radiation)


def forces_from_spec(spec: Sequence, *, source: str = "forces", base_dir: str | Path | None = None,
                     radiation: str = "memory") -> list[fm.ForceModel]:
    """Build the force models of a spec list (entries as in the module docstring).

    Raises
    ------
    ForceFileError
        An empty list, an entry that is neither a name nor an object with ``"model"``, an
        unknown model, a class that is not a ForceModel, parameters the model refuses, more
        than one Radiation model.
    """
    if not isinstance(spec, (list, tuple)) or not spec:
        raise ForceFileError(f'{source}: "forces" must be a non-empty list of models')
    models: list[fm.ForceModel] = []
    for i, entry in enumerate(spec):
        where = f"{source}: forces[{i}]"
        if entry == "standard":
            models.extend(fm.standard_forces(radiation))
            continue
        if isinstance(entry, str):
            name, kwargs = entry, {}
        elif isinstance(entry, dict) and isinstance(entry.get("model"), str):
            name = entry["model"]
            kwargs = {k: v for k, v in entry.items() if k != "model"}
        else:
            raise ForceFileError(f'{where}: expected a model name or an object with "model" (a name, '
                                 f'"module:Class" or "file.py:Class"), got {entry!r}')
        cls, resolved = _model_class(name, where, base_dir)
        try:
            model = cls(**kwargs)
        except (TypeError, ValueError) as exc:
            accepted = ", ".join(p for p in inspect.signature(cls).parameters if p not in ("self", "args", "kwargs"))
            raise ForceFileError(f"{where} ({name}): {exc} (parameters: {accepted or 'none'})") from None
        if resolved is not None:
            model._spec_model = resolved   # how force_spec names it again (a file's class by its absolute path)
        models.append(model)
    if sum(isinstance(m, fm.Radiation) for m in models) > 1:
        raise ForceFileError(f"{source}: at most one radiation model (\"standard\" includes one)")
    try:
        fm.check_force_list(models)
    except ValueError as exc:
        raise ForceFileError(f"{source}: {exc}") from None
    return models


def _model_class(name: str, where: str, base_dir: str | Path | None) -> tuple[type, str | None]:
    """The class an entry names, and for a user's class its name for :func:`force_spec`."""
    if name in FORCE_MODELS:
        return FORCE_MODELS[name], None
    if ":" not in name:
        raise ForceFileError(f"{where}: unknown model {name!r}; expected one of standard, {', '.join(FORCE_MODELS)}, "
                             "or a class as module:Class or file.py:Class")
    module_name, _, cls_name = name.rpartition(":")
    try:
        if module_name.endswith(".py"):
            path = Path(module_name)
            if not path.is_absolute() and base_dir is not None:
                path = Path(base_dir) / path
            if not path.is_file():
                raise ForceFileError(f"{where}: {path}: no such Python file")
            module_spec = importlib.util.spec_from_file_location(f"rollkit_user_forces_{path.stem}", path)
            module = importlib.util.module_from_spec(module_spec)
            module_spec.loader.exec_module(module)
            name = f"{path.resolve()}:{cls_name}"
        else:
            module = importlib.import_module(module_name)
    except ForceFileError:
        raise
    except Exception as exc:   # the user's module failed to import: say which and why
        raise ForceFileError(f"{where}: cannot import {module_name} ({type(exc).__name__}: {exc})") from None
    cls = getattr(module, cls_name, None)
    if cls is None:
        raise ForceFileError(f"{where}: no {cls_name!r} in {module_name}")
    if not (inspect.isclass(cls) and issubclass(cls, fm.ForceModel)):
        raise ForceFileError(f"{where}: {name}: expected a subclass of rollkit.dynamics.forces.ForceModel")
    return cls, name


def force_spec(models: Sequence[fm.ForceModel]) -> list[dict]:
    """The spec of a force list (:func:`forces_from_spec` builds the same list back from it).

    Built-in models carry their parameters; a user's class its ``module:Class`` name (a class read
    from a file: ``/absolute/path.py:Class``) and, if it defines ``parameters()`` (a dict of its
    keyword arguments), those; a class that takes parameters without ``parameters()`` warns
    (its record would not rebuild the run).
    """
    by_class = {cls: name for name, cls in FORCE_MODELS.items()}
    out = []
    for m in models:
        name = by_class.get(type(m))
        if name is None:
            entry = {"model": getattr(m, "_spec_model", None) or f"{type(m).__module__}:{type(m).__qualname__}"}
            params = getattr(m, "parameters", None)
            if callable(params):
                entry.update(params())
            elif any(p not in ("self", "args", "kwargs") for p in inspect.signature(type(m)).parameters):
                warnings.warn(f"force_spec: {entry['model']} takes parameters but defines no parameters() method; the "
                              "recorded list names the class only and will not rebuild this run", RollkitWarning,
                              stacklevel=2)
        else:
            entry = {"model": name}
            for attr in _PARAMETERS.get(name, ()):
                value = getattr(m, attr)
                entry[attr] = [float(x) for x in value] if attr == "vector" else value
        out.append(entry)
    return out
