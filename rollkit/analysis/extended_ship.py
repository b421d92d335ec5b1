"""The hull diagnosis's extended model written as a ship file (``rollkit diagnose --ship ... --write-ship``).

A named cause of :func:`rollkit.analysis.hull_diagnosis.diagnose_hull` is a change of the
analyst's ship file; this module writes the extended model as a new ship file that
``rollkit simulate --ship OUT.json`` runs:

- **ship properties** go into the ship's own fields: ``kg`` (ΔKG) into ``kg_m`` (and the stated
  ``gm_m`` check moves by −ΔKG), ``kxx`` (``kxx_rel``: ``k_xx × (1 + kxx_rel)``) into ``kxx_m``,
  ``static_heel`` (the heeling arm ``y_G``) into ``tcg_m`` (:mod:`rollkit.ship`);
- **the hull's form** — ``flare`` (``flare_factor``) and ``bilge`` (``bilge_fullness``),
  :func:`rollkit.ship.ship_with_form` — into a new offsets file written beside
  the new ship file (``<name>_offsets.csv``), which its ``hull`` field names; a bilge change also
  moves ``draft_m`` (the same displacement) and ``kg_m`` (the same upright GM);
- **changes of the restoring in waves without a ship meaning** — ``gz_shape`` (``hardening``),
  ``mean_gm_shift`` (``mean_shift``), ``gm_modulation`` (``modulation``) — go into the optional
  ``"model_changes"`` block, which only the ``gz`` rung honours (the hull rungs refuse it);
- **damping causes** (``damping_large_amplitude``, ``bilge_keel``), the **sensor delay** (an
  instrument, not the ship) and the ``rung`` answer (a simulator, not the ship) have no ship-file
  meaning: they are left out and listed in :attr:`WrittenShip.left_out` with the reason.

What cannot be written is refused (:class:`ValueError`, one line): an answer ``none`` (nothing to
write: the ship file already is the model), ``unexplained`` (no extension the evidence supports)
and a cause of which no part has a ship-file meaning (the written file would be the unchanged
ship, which is not the extended model).

Without a form change the offsets CSV is the ship file's, referenced relative to the new file's
folder. Files are written atomically (a temporary file beside each; the ship file is checked by
:func:`rollkit.ship.load_ship` before it is renamed, after its offsets file).
"""

from __future__ import annotations

import json
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from rollkit.ship import MODEL_CHANGE_KEYS, load_ship

__all__ = ["SHIP_FIELDS", "MODEL_CHANGES", "NOT_WRITTEN", "WrittenShip", "write_extended_ship"]

#: Diagnosis parameters that are ship properties: parameter -> ship-file field.
SHIP_FIELDS = {"kg_m": "kg_m", "kxx_rel": "kxx_m", "heel_arm_m": "tcg_m", "flare_factor": "hull",
               "bilge_fullness": "hull"}
#: Diagnosis parameters that are changes of the gz rung's restoring in waves: parameter -> model_changes key.
MODEL_CHANGES = {k: k for k in MODEL_CHANGE_KEYS}
#: Diagnosis parameters with no ship-file meaning, and why.
NOT_WRITTEN = {
    "growth": "a damping change (damping_large_amplitude): the ship file has no damping; give it to the "
              "simulation as --roll-damping FILE.json if you want it",
    "effectiveness": "a bilge-keel effectiveness (bilge_keel): a damping change, not a keel geometry",
    "delay_s": "a roll-sensor delay (sensor_delay): an instrument property, not the ship's",
}


@dataclass
class WrittenShip:
    """What :func:`write_extended_ship` wrote."""

    path: Path
    hull: str
    changes: list[dict] = field(default_factory=list)
    model_changes: dict[str, float] = field(default_factory=dict)
    left_out: list[dict] = field(default_factory=list)

    def to_dict(self) -> dict:
        return {"path": str(self.path), "hull": self.hull, "changes": self.changes,
                "model_changes": self.model_changes, "left_out": self.left_out,
                "gz_only": bool(self.model_changes)}


def _hull_reference(ship_path: Path, hull: str, out: Path) -> str:
    """The offsets file as a path relative to ``out``'s folder (absolute when no relative path exists)."""
    target = (ship_path.parent / hull).resolve()
    try:
        return Path(os.path.relpath(target, out.parent.resolve())).as_posix()
    except ValueError:   # another drive
        return str(target)


def write_extended_ship(ship_path: str | os.PathLike, cause: str, parameters: dict[str, float],
                        out_path: str | os.PathLike, *, source: str = "rollkit diagnose --ship") -> WrittenShip:
    """Write the ship file of a diagnosis's extended model (module docstring).

    Parameters
    ----------
    ship_path : path-like
        The analyst's ship file (the one diagnosed).
    cause : str
        The diagnosis's answer (``"kxx"``, ``"kg+gz_shape"``, ``"none"``, ``"unexplained"``, ...).
    parameters : dict
        Its fitted parameters by name (``kxx_rel`` [1], ``kg_m`` [m], ``heel_arm_m`` [m],
        ``hardening``/``mean_shift``/``modulation`` [1], ``growth``, ``effectiveness`` [1],
        ``delay_s`` [s]).
    out_path : path-like
        The new ship file (``.json``); its folder is created when missing.
    source : str
        Named in the new file's ``description``.

    Returns
    -------
    WrittenShip

    Raises
    ------
    ValueError
        ``none``/``unexplained``, a cause with nothing a ship file can carry, an unknown parameter,
        an output that is the input, or an output that does not end in ``.json`` (one line each).
    """
    src, out = Path(ship_path), Path(out_path)
    if out.suffix.lower() != ".json":
        raise ValueError(f"--write-ship {out}: expected a ship file name ending in .json")
    if out.resolve() == src.resolve():
        raise ValueError(f"--write-ship {out}: is the ship file diagnosed; write the extended ship to another file")
    if cause == "none":
        raise ValueError("--write-ship: the diagnosis answers none (no cause named): nothing to write, the ship file "
                         f"{src} already is the model")
    if cause == "unexplained":
        raise ValueError("--write-ship: the diagnosis answers unexplained (no candidate leaves residuals the noise "
                         "model accepts): no extension the evidence supports, nothing written")
    unknown = [k for k in parameters if k not in SHIP_FIELDS and k not in MODEL_CHANGES and k not in NOT_WRITTEN]
    if unknown:
        raise ValueError(f"--write-ship: the parameter {unknown[0]!r} of {cause} has no ship-file form")
    data = json.loads(src.read_text(encoding="utf-8-sig"))
    ship = load_ship(src)
    changes, left_out = [], []
    mc = {k: float(v) for k, v in (data.get("model_changes") or {}).items()}
    flare = float(parameters.get("flare_factor", 1.0))
    bilge = float(parameters.get("bilge_fullness", 0.0))
    offsets_out = None
    if flare != 1.0 or bilge != 0.0:
        from rollkit.ship import ship_with_form

        formed = ship_with_form(ship, flare=flare, bilge=bilge)
        offsets_out = out.with_name(out.stem + "_offsets.csv")
        for name, old, new in (("draft_m", float(data["draft_m"]), formed.draft_m),
                               ("kg_m", float(data["kg_m"]), formed.kg_m)):
            if abs(new - old) > 1e-9:
                data[name] = round(float(new), 6)
                changes.append({"parameter": "bilge_fullness", "field": name, "from": old, "to": data[name],
                                "value": bilge})
        for name, value, old in (("flare_factor", flare, 1.0), ("bilge_fullness", bilge, 0.0)):
            if value != old:
                changes.append({"parameter": name, "field": "hull", "from": old, "to": value, "value": value})
    for name, value in parameters.items():
        value = float(value)
        if name in ("flare_factor", "bilge_fullness"):
            continue
        if name == "kg_m":
            old = float(data["kg_m"])
            data["kg_m"] = round(old + value, 6)
            if "gm_m" in data and data["gm_m"] is not None:   # the stated GM check follows KG
                data["gm_m"] = round(float(ship.gm_m) - value, 6)   # (a form change keeps GM)
            changes.append({"parameter": name, "field": "kg_m", "from": old, "to": data["kg_m"], "value": value})
        elif name == "kxx_rel":
            old = float(data["kxx_m"])
            data["kxx_m"] = round(old * (1.0 + value), 6)
            changes.append({"parameter": name, "field": "kxx_m", "from": old, "to": data["kxx_m"], "value": value})
        elif name == "heel_arm_m":
            old = float(data.get("tcg_m", 0.0) or 0.0)
            data["tcg_m"] = round(old + value, 6)
            changes.append({"parameter": name, "field": "tcg_m", "from": old, "to": data["tcg_m"], "value": value})
        elif name in MODEL_CHANGES:
            old = mc.get(name, 0.0)
            mc[name] = round(old + value, 6)
            changes.append({"parameter": name, "field": f"model_changes.{name}", "from": old, "to": mc[name],
                            "value": value})
        else:
            left_out.append({"parameter": name, "value": value, "why": NOT_WRITTEN[name]})
    if cause == "rung" or "rung" in cause.split("+"):
        left_out.append({"parameter": "rung", "value": None,
                         "why": "the answer is a simulator (the 3dof rung), not a ship property: simulate with "
                                "--rung 3dof"})
    if not changes:
        raise ValueError(f"--write-ship: the cause {cause} has nothing a ship file can carry ("
                         + "; ".join(f"{d['parameter']}: {d['why']}" for d in left_out) + "): nothing written")
    if mc:
        data["model_changes"] = {k: v for k, v in mc.items() if v != 0.0}
    hull = offsets_out.name if offsets_out is not None else _hull_reference(src, data["hull"], out)
    data["hull"] = hull
    what = ", ".join(f"{c['field']} {c['from']:g} -> {c['to']:g}" if c["field"] != "hull"
                     else f"hull {c['parameter']} {c['to']:g} ({offsets_out.name})" for c in changes)
    data["name"] = f"{data['name']}, extended ({cause})"
    note = (f"Extended model of {src.name} written by {source}: cause {cause}; {what}"
            + (f"; left out (no ship-file meaning): {', '.join(d['parameter'] for d in left_out)}" if left_out else "")
            + (". model_changes are honoured by the gz rung only." if data.get("model_changes") else "."))
    data["description"] = (str(data["description"]) + " | " if data.get("description") else "") + note
    out.parent.mkdir(parents=True, exist_ok=True)
    if offsets_out is not None:
        from rollkit.geometry.hull import write_offsets

        write_offsets(formed.hull, offsets_out)
    fd, tmp = tempfile.mkstemp(dir=out.parent, prefix="." + out.stem + ".", suffix=".json")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            json.dump(data, fh, indent=2)
            fh.write("\n")
        load_ship(tmp)   # it must load as written (hull reference, stated GM and displacement)
        os.replace(tmp, out)
    except BaseException:
        for leftover in (tmp, offsets_out):
            if leftover is not None and os.path.exists(leftover):
                os.unlink(leftover)
        raise
    return WrittenShip(out, hull, changes, dict(data.get("model_changes") or {}), left_out)

