"""The ship: hull, loading condition, inertia and bilge keels, read from a JSON ship file.

Ship file (JSON)::

    {"name": "C11", "hull": "hull_offsets.csv", "lpp_m": 262.0, "draft_m": 12.34,
     "trim_m": 0.0, "kg_m": 18.0, "kxx_m": 12.0, "kyy_m": 65.5, "kzz_m": 65.5,
     "bilge_keels": {"length_m": 78.6, "breadth_m": 0.4, "x_m": 131.0},
     "rho_kg_m3": 1025, "g_m_s2": 9.81,
     "displacement_t": 76056, "gm_m": 0.993}

``hull`` is the offsets file (:func:`rollkit.geometry.hull.read_offsets`) relative to the JSON file.
Optional: ``trim_m``, ``bilge_keels``, ``rho_kg_m3`` (default 1025), ``g_m_s2`` (9.81),
``displacement_t`` and ``gm_m`` (checks, below), ``lcg_m``, ``tcg_m`` (a transverse offset of G,
positive to starboard: a static heel of about ``tcg_m / GM``; default 0), ``model_changes``,
``allow_negative_gm`` and a free-text ``description``; any other key is an error listing these
(:data:`SHIP_KEYS`).

``model_changes`` (optional) is an object of changes of the restoring in waves that have no
meaning as a ship property — the hull diagnosis's ``gz_shape``, ``mean_gm_shift`` and
``gm_modulation`` answers (``rollkit diagnose --ship ... --write-ship``): ``{"hardening": h,
"mean_shift": m, "modulation": q}`` (any of them, finite numbers, :data:`MODEL_CHANGE_KEYS`;
:class:`rollkit.dynamics.restoring.RestoringChange`). Only the ``gz`` rung can take them
(``rollkit simulate --ship --rung gz``); the hull rungs refuse a ship that has them.
``draft_m`` is the draught at midships, ``trim_m`` (optional, default 0) positive by the
stern. Displacement, centres and GM follow from the hull at that waterline; a stated
``displacement_t`` or ``gm_m`` is a check, and a mismatch beyond :data:`DISPLACEMENT_RTOL` /
:data:`GM_ATOL_M` is an error that says by how much. ``bilge_keels.x_m`` is the centre of the
keels from the aft perpendicular; ``null`` means no bilge keels.

A loading condition whose upright GM is zero or negative (KG at or above the metacentre,
KB + BM) is an error naming the GM and the KG for GM = 0, unless the ship file says
``"allow_negative_gm": true`` or :func:`load_ship` is called with ``allow_negative_gm=True``
(for deliberate studies of an unstable ship).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from rollkit.geometry.hull import Hull, HullError, WettedSections, read_offsets
from rollkit.core.messages import plain

if TYPE_CHECKING:  # pragma: no cover
    import xarray as xr

__all__ = ["BilgeKeels", "DISPLACEMENT_RTOL", "GM_ATOL_M", "MODEL_CHANGE_KEYS", "PARTICULARS_KEYS", "Particulars", "SHIP_KEYS", "Ship", "ShipFileError",
           "draft_for_volume", "load_particulars", "load_ship", "particulars_of", "ship_with_form"]

#: relative mismatch between a stated and the computed displacement that is an error
DISPLACEMENT_RTOL = 0.01
#: absolute mismatch between a stated and the computed GM that is an error [m]
GM_ATOL_M = 0.02


class ShipFileError(ValueError):
    """A ship file that cannot be used (the message names the file and the field)."""


@dataclass(frozen=True)
class BilgeKeels:
    """A pair of bilge keels.

    Attributes
    ----------
    length_m : float
        Length of each keel [m], >= 0.
    breadth_m : float
        Breadth (height normal to the hull) [m], >= 0.
    x_m : float or None
        Centre of the keels from the aft perpendicular [m]; None: midships.
    """

    length_m: float
    breadth_m: float
    x_m: float | None = None

    def __post_init__(self) -> None:
        for name in ("length_m", "breadth_m"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v >= 0):
                raise ValueError(f"BilgeKeels.{name} must be >= 0 [m], got {plain(v)}")

    def centre_m(self, lpp_m: float) -> float:
        """Centre of the keels from the AP [m] (midships, ``lpp_m / 2``, when not given)."""
        return 0.5 * float(lpp_m) if self.x_m is None else float(self.x_m)

    def x_range_m(self, lpp_m: float) -> tuple[float, float]:
        """Aft and forward ends of the keels [m from AP]."""
        xc = self.centre_m(lpp_m)
        return xc - self.length_m / 2, xc + self.length_m / 2


@dataclass(frozen=True)
class Ship:
    """A ship in a loading condition.

    Attributes
    ----------
    name : str
    hull : Hull
    lpp_m, draft_m, trim_m, kg_m, kxx_m, kyy_m, kzz_m : float
        Length between perpendiculars, draught at midships, trim (by the stern), centre of
        gravity above the keel and the radii of gyration about the centre of gravity
        (roll, pitch, yaw; dry, without added inertia) [m].
    bilge_keels : BilgeKeels or None
    rho_kg_m3, g_m_s2 : float
        Water density [kg/m³] and gravity [m/s²].
    lcg_m : float or None
        Longitudinal centre of gravity from AP [m]; ``None`` = above the centre of buoyancy
        at the stated waterline (the condition floats at the stated trim).
    tcg_m : float
        Transverse offset of G from the centreline ``y_G`` [m] (positive to starboard: a positive
        static heel); the simulators' heeling arm (``HullSimulator(heel_arm_m=...)``, the gz
        rung's ``RestoringChange(heel_arm_m=...)``) where ``rollkit simulate --ship`` builds them.
    model_changes : dict
        Changes of the gz rung's restoring in waves without a ship meaning (``hardening``,
        ``mean_shift``, ``modulation`` [1]; module docstring); empty: none.
    source : str
        The ship file it was read from.
    """

    name: str
    hull: Hull
    lpp_m: float
    draft_m: float
    kg_m: float
    kxx_m: float
    kyy_m: float
    kzz_m: float
    trim_m: float = 0.0
    bilge_keels: BilgeKeels | None = None
    rho_kg_m3: float = 1025.0
    g_m_s2: float = 9.81
    lcg_m: float | None = None
    tcg_m: float = 0.0
    model_changes: dict[str, float] = field(default_factory=dict, compare=False)
    source: str = ""
    extra: dict[str, Any] = field(default_factory=dict, compare=False, repr=False)

    @cached_property
    def sections(self) -> WettedSections:
        """The hull cut at the calm waterline of this loading condition."""
        return self.hull.wetted_sections(self.draft_m, self.trim_m, self.lpp_m)

    @cached_property
    def hydrostatics(self) -> "xr.Dataset":
        """Upright calm-water hydrostatics (:func:`rollkit.hydrostatics.static.upright_hydrostatics`)."""
        from rollkit.hydrostatics.static import upright_hydrostatics

        return upright_hydrostatics(
            self.hull, self.draft_m, trim_m=self.trim_m, kg_m=self.kg_m, lpp_m=self.lpp_m,
            rho=self.rho_kg_m3,
        )

    @property
    def volume_m3(self) -> float:
        """Displaced volume [m³]."""
        return float(self.hydrostatics["volume"])

    @property
    def mass_kg(self) -> float:
        """Displacement mass [kg]."""
        return self.rho_kg_m3 * self.volume_m3

    @property
    def displacement_t(self) -> float:
        """Displacement [t]."""
        return self.mass_kg / 1000.0

    @property
    def gm_m(self) -> float:
        """Transverse metacentric height, calm water, upright [m]."""
        return float(self.hydrostatics["gm"])

    @property
    def beam_m(self) -> float:
        """Largest waterline beam [m]."""
        return float(self.sections.beam.max())

    @property
    def lcg(self) -> float:
        """Longitudinal centre of gravity from AP [m] (the LCB when not stated)."""
        return float(self.lcg_m) if self.lcg_m is not None else float(self.hydrostatics["lcb"])

    @property
    def og_m(self) -> float:
        """OG in Ikeda's convention: from the calm waterline at midships *down* to G [m].

        ``OG = T - KG``: negative when G lies above the waterline (Ikeda, Himeno & Tanaka
        1978; Kawahara, Maekawa & Ikeda 2009). Its opposite, the height of G above the
        waterline, is :attr:`zg_m`.
        """
        return self.draft_m - self.kg_m

    @property
    def zg_m(self) -> float:
        """Height of G above the calm waterline at midships, ``KG - T`` [m]."""
        return self.kg_m - self.draft_m

    @property
    def roll_inertia_kg_m2(self) -> float:
        """Dry roll moment of inertia about G, ``m kxx²`` [kg m²]."""
        return self.mass_kg * self.kxx_m**2

    @property
    def pitch_inertia_kg_m2(self) -> float:
        """Dry pitch moment of inertia about G, ``m kyy²`` [kg m²]."""
        return self.mass_kg * self.kyy_m**2

    @property
    def yaw_inertia_kg_m2(self) -> float:
        """Dry yaw moment of inertia about G, ``m kzz²`` [kg m²]."""
        return self.mass_kg * self.kzz_m**2


_REQUIRED = ("name", "hull", "lpp_m", "draft_m", "kg_m", "kxx_m", "kyy_m", "kzz_m")
_NUMERIC = ("lpp_m", "draft_m", "trim_m", "kg_m", "kxx_m", "kyy_m", "kzz_m", "rho_kg_m3",
            "g_m_s2", "displacement_t", "gm_m", "lcg_m", "tcg_m")
_POSITIVE = ("lpp_m", "draft_m", "kg_m", "kxx_m", "kyy_m", "kzz_m", "rho_kg_m3", "g_m_s2",
             "displacement_t")
#: every key a ship file with a hull may have (anything else is an error naming these)
SHIP_KEYS = _REQUIRED + ("trim_m", "bilge_keels", "rho_kg_m3", "g_m_s2", "displacement_t", "gm_m", "lcg_m",
                         "tcg_m", "model_changes", "allow_negative_gm", "description")
#: the keys of a ship file's ``model_changes`` (changes of the gz rung's restoring in waves)
MODEL_CHANGE_KEYS = ("hardening", "mean_shift", "modulation")
#: every key a particulars-only ship file may have
PARTICULARS_KEYS = ("name", "lpp_m", "beam_m", "draft_m", "cb", "cm", "og_m", "kg_m", "bilge_keels", "gm_m",
                    "rho_kg_m3", "g_m_s2", "allow_negative_gm", "description")


def _check_keys(data: dict, allowed: tuple[str, ...], where: str) -> None:
    """Refuse a key the ship file's reader does not know (a typo would otherwise be ignored)."""
    unknown = [k for k in data if k not in allowed]
    if unknown:
        raise ShipFileError(f"{where}: unknown field {unknown[0]!r} (a ship file may have {', '.join(allowed)})")
    if "description" in data and not isinstance(data["description"], str):
        raise ShipFileError(f"{where}: field 'description' must be a string (free text)")


def _number(data: dict, key: str, where: str) -> float:
    v = data[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v):
        raise ShipFileError(f"{where}: field {key!r} must be a finite number, got {plain(v)}")
    return float(v)


def _read_json(path: Path) -> dict:
    """The JSON object of a ship file, or a :class:`ShipFileError` naming the file."""
    if not path.is_file():
        raise ShipFileError(f"{path}: ship file not found")
    try:
        data = json.loads(path.read_text(encoding="utf-8-sig"))
    except json.JSONDecodeError as exc:
        raise ShipFileError(f"{path}: not valid JSON ({exc.msg} at line {exc.lineno})") from None
    if not isinstance(data, dict):
        raise ShipFileError(f"{path}: expected a JSON object with the ship's fields")
    return data


def load_ship(path: str | Path, check: bool = True, allow_negative_gm: bool | None = None) -> Ship:
    """Read a ship file and its hull, and check the stated particulars.

    Parameters
    ----------
    path : str or Path
        The JSON ship file.
    check : bool, optional
        Compare stated ``displacement_t`` / ``gm_m`` with the hydrostatics (default True).
    allow_negative_gm : bool, optional
        Accept a loading condition whose upright GM is <= 0 (KG at or above KB + BM). By
        default (None) the ship file's boolean ``"allow_negative_gm"`` decides (absent: False);
        True or False here overrides the file.

    Returns
    -------
    Ship
        The ship in the file's loading condition, with its hull.

    Raises
    ------
    ShipFileError
        Missing file or field, a field of the wrong type, a hull that does not match the ship
        (station extent vs ``lpp_m``, waterline above the deck or below the keel), an upright
        GM <= 0 (unless allowed; the message gives the KG for GM = 0), or a stated
        displacement / GM that the hull does not give.
    rollkit.geometry.hull.HullError
        Offsets that do not describe a hull.
    """
    path = Path(path)
    where = str(path)
    data = _read_json(path)
    _check_keys(data, SHIP_KEYS, where)
    missing = [k for k in _REQUIRED if k not in data]
    if missing:
        raise ShipFileError(f"{where}: missing field(s) {', '.join(missing)} (a ship file needs {', '.join(_REQUIRED)})")
    vals: dict[str, float] = {}
    for k in _NUMERIC:
        if k in data and data[k] is not None:
            vals[k] = _number(data, k, where)
    for k in _POSITIVE:
        if k in vals and vals[k] <= 0:
            raise ShipFileError(f"{where}: field {k!r} must be > 0, got {vals[k]:g}")
    if not isinstance(data["hull"], str):
        raise ShipFileError(f"{where}: field 'hull' must be the path of an offsets CSV, got {data['hull']!r}")
    allow = _allow_negative_gm(data, where, allow_negative_gm)
    hull_path = (path.parent / data["hull"]).resolve()
    if not hull_path.is_file():
        raise ShipFileError(f"{where}: field 'hull' names {data['hull']!r}, but {hull_path} does not exist")
    hull = read_offsets(hull_path, name=str(data["name"]))
    bk = data.get("bilge_keels")
    keels = None
    if bk is not None:
        if not isinstance(bk, dict):
            raise ShipFileError(f"{where}: field 'bilge_keels' must be an object {{length_m, breadth_m, x_m}} or null")
        for k in ("length_m", "breadth_m", "x_m"):
            if k not in bk:
                raise ShipFileError(f"{where}: field 'bilge_keels' lacks {k!r}")
            v = _number(bk, k, where + " bilge_keels")
            if k != "x_m" and v <= 0:
                raise ShipFileError(f"{where}: field 'bilge_keels.{k}' must be > 0, got {v:g}")
        keels = BilgeKeels(float(bk["length_m"]), float(bk["breadth_m"]), float(bk["x_m"]))
    ship = Ship(
        name=str(data["name"]), hull=hull, lpp_m=vals["lpp_m"], draft_m=vals["draft_m"],
        trim_m=vals.get("trim_m", 0.0), kg_m=vals["kg_m"], kxx_m=vals["kxx_m"],
        kyy_m=vals["kyy_m"], kzz_m=vals["kzz_m"], bilge_keels=keels,
        rho_kg_m3=vals.get("rho_kg_m3", 1025.0), g_m_s2=vals.get("g_m_s2", 9.81),
        lcg_m=vals.get("lcg_m"), tcg_m=vals.get("tcg_m", 0.0), model_changes=_model_changes(data, where),
        source=where,
        extra={k: v for k, v in data.items()
               if k not in _NUMERIC and k not in ("name", "hull", "bilge_keels", "model_changes")},
    )
    _check_hull_matches(ship, where)
    if not allow:
        _check_positive_gm(ship, where)
    if check:
        _check_stated(ship, vals, where)
    return ship


def _model_changes(data: dict, where: str) -> dict[str, float]:
    """The ship file's ``model_changes`` object (:data:`MODEL_CHANGE_KEYS`, finite numbers), or ``{}``."""
    mc = data.get("model_changes")
    if mc is None:
        return {}
    if not isinstance(mc, dict):
        raise ShipFileError(f"{where}: field 'model_changes' must be an object {{{', '.join(MODEL_CHANGE_KEYS)}}} "
                            f"or null, got {plain(mc)}")
    unknown = [k for k in mc if k not in MODEL_CHANGE_KEYS]
    if unknown:
        raise ShipFileError(f"{where}: unknown field 'model_changes.{unknown[0]}' (model_changes may have "
                            f"{', '.join(MODEL_CHANGE_KEYS)})")
    return {k: _number(mc, k, where + " model_changes") for k in MODEL_CHANGE_KEYS if k in mc}


def _check_hull_matches(ship: Ship, where: str) -> None:
    hull, lpp = ship.hull, ship.lpp_m
    if hull.x[-1] < 0.95 * lpp or hull.x[0] > 0.05 * lpp or hull.length_m > 1.2 * lpp:
        raise ShipFileError(
            f"{where}: the hull's stations span x_m = {hull.x[0]:g}..{hull.x[-1]:g} m, which does not "
            f"match lpp_m = {lpp:g} (expected stations from about 0 to {lpp:g} m from the aft perpendicular)"
        )
    zw = hull.waterline_height(ship.draft_m, ship.trim_m, lpp)
    if np.all(zw <= hull.z[:, 0]):
        raise ShipFileError(f"{where}: draft_m = {ship.draft_m:g} leaves the whole hull out of the water")
    deck = hull.deck_height_m()
    inside = (hull.x >= 0) & (hull.x <= lpp)
    if np.any((zw > deck)[inside]):
        i = int(np.argmax((zw > deck) & inside))
        raise ShipFileError(
            f"{where}: draft_m = {ship.draft_m:g} (trim {ship.trim_m:g}) puts the waterline {zw[i]:.2f} m above "
            f"the deck ({deck[i]:.2f} m) at station x_m = {hull.x[i]:g}: hull and ship file do not match"
        )
    try:
        ship.sections
    except HullError as exc:
        raise ShipFileError(f"{where}: {exc}") from None
    if ship.bilge_keels is not None:
        a, b = ship.bilge_keels.x_range_m(ship.lpp_m)
        if a < hull.x[0] - 1e-6 or b > hull.x[-1] + 1e-6:
            raise ShipFileError(
                f"{where}: bilge keels span x_m = {a:g}..{b:g}, outside the hull ({hull.x[0]:g}..{hull.x[-1]:g})"
            )


def _allow_negative_gm(data: dict, where: str, override: bool | None) -> bool:
    """The ship file's ``allow_negative_gm`` (a JSON boolean, default false), unless overridden."""
    v = data.get("allow_negative_gm", False)
    if not isinstance(v, bool):
        raise ShipFileError(f"{where}: field 'allow_negative_gm' must be true or false, got {plain(v)}")
    return bool(v) if override is None else bool(override)


def _check_positive_gm(ship: Ship, where: str) -> None:
    gm = ship.gm_m
    if gm <= 0:
        km = ship.kg_m + gm  # KB + BM: the KG at which GM = 0
        raise ShipFileError(
            f"{where}: kg_m = {ship.kg_m:g} m gives an upright GM of {gm:.3f} m (<= 0: the ship is "
            f"unstable upright in calm water); expected kg_m below {km:.3f} m (KB + BM, the KG for "
            "GM = 0); set \"allow_negative_gm\": true in the ship file (or load_ship(..., "
            "allow_negative_gm=True)) to study an unstable condition"
        )


def _check_stated(ship: Ship, vals: dict[str, float], where: str) -> None:
    if "displacement_t" in vals:
        stated, got = vals["displacement_t"], ship.displacement_t
        if abs(got - stated) > DISPLACEMENT_RTOL * stated:
            raise ShipFileError(
                f"{where}: displacement_t states {stated:.0f} t, the hull at draft_m = {ship.draft_m:g} "
                f"displaces {got:.0f} t ({100 * (got - stated) / stated:+.1f} %, tolerance "
                f"{100 * DISPLACEMENT_RTOL:.0f} %)"
            )
    if "gm_m" in vals:
        stated, got = vals["gm_m"], ship.gm_m
        if abs(got - stated) > GM_ATOL_M:
            raise ShipFileError(
                f"{where}: gm_m states {stated:.3f} m, the hull with kg_m = {ship.kg_m:g} gives "
                f"{got:.3f} m ({got - stated:+.3f} m, tolerance {GM_ATOL_M:g} m)"
            )


@dataclass(frozen=True)
class Particulars:
    """Main particulars, enough for Ikeda's simplified formula (Kawahara et al. 2009).

    Attributes
    ----------
    name : str
    lpp_m, beam_m, draft_m : float
        Length between perpendiculars, beam and draught [m].
    cb, cm : float
        Block and midship-section coefficients [-].
    og_m : float
        OG in Ikeda's convention, ``T - KG`` [m]: from the waterline down to G, negative when
        G lies above the waterline.
    bilge_keels : BilgeKeels or None
    rho_kg_m3, g_m_s2 : float
    gm_m : float or None
        Metacentric height [m] when stated (needed for ζ and Bertin's N only).
    source : str
    """

    name: str
    lpp_m: float
    beam_m: float
    draft_m: float
    cb: float
    cm: float
    og_m: float
    bilge_keels: BilgeKeels | None = None
    rho_kg_m3: float = 1025.0
    g_m_s2: float = 9.81
    gm_m: float | None = None
    source: str = ""

    @property
    def volume_m3(self) -> float:
        """Displaced volume ``C_B L B T`` [m³]."""
        return self.cb * self.lpp_m * self.beam_m * self.draft_m


def particulars_of(ship: Ship) -> Particulars:
    """Main particulars of a hull-based ship (computed from its hydrostatics).

    Parameters
    ----------
    ship : Ship
        A ship with a hull in a loading condition.

    Returns
    -------
    Particulars
        ``lpp_m``, ``beam_m`` (largest waterline beam), ``draft_m`` [m]; ``cb``, ``cm`` [-]
        from the upright hydrostatics; ``og_m = T - KG`` [m] (positive downward); the bilge
        keels, ``rho_kg_m3`` [kg/m³], ``g_m_s2`` [m/s²], ``gm_m`` [m] and source of the ship.
    """
    h = ship.hydrostatics
    return Particulars(
        name=ship.name, lpp_m=ship.lpp_m, beam_m=ship.beam_m, draft_m=ship.draft_m,
        cb=float(h["cb"]), cm=float(h["cm"]), og_m=ship.og_m, bilge_keels=ship.bilge_keels,
        rho_kg_m3=ship.rho_kg_m3, g_m_s2=ship.g_m_s2, gm_m=ship.gm_m, source=ship.source,
    )


def load_particulars(path: str | Path, allow_negative_gm: bool | None = None) -> Particulars | Ship:
    """Read a ship file that has a hull (returns :class:`Ship`) or only main particulars.

    A particulars-only file gives ``lpp_m``, ``beam_m``, ``draft_m``, ``cb``, ``cm``,
    ``og_m`` (Ikeda's OG = T - KG, positive downward; or ``kg_m``) and ``bilge_keels`` (object or null), with
    optional ``name``, ``gm_m``, ``rho_kg_m3`` and ``g_m_s2``. A stated ``gm_m`` <= 0 is an
    error unless allowed (as for :func:`load_ship`).

    Parameters
    ----------
    path : str or Path
        The JSON ship file.
    allow_negative_gm : bool, optional
        Accept an upright GM <= 0 (see :func:`load_ship`); None: the file's
        ``"allow_negative_gm"`` (default false).

    Returns
    -------
    Ship or Particulars
        A :class:`Ship` when the file names a hull, else its :class:`Particulars`.

    Raises
    ------
    ShipFileError
        Missing or malformed fields (named), coefficients outside (0, 1], a GM <= 0 (unless
        allowed).
    """
    path = Path(path)
    where = str(path)
    data = _read_json(path)
    if "hull" in data:
        return load_ship(path, allow_negative_gm=allow_negative_gm)
    _check_keys(data, PARTICULARS_KEYS, where)
    allow = _allow_negative_gm(data, where, allow_negative_gm)
    need = ["lpp_m", "beam_m", "draft_m", "cb", "cm", "bilge_keels"]
    missing = [k for k in need if k not in data]
    if "og_m" not in data and "kg_m" not in data:
        missing.append("og_m (or kg_m)")
    if missing:
        raise ShipFileError(
            f"{where}: missing field(s) {', '.join(missing)} (a ship file gives either 'hull' with the "
            "loading condition, or lpp_m, beam_m, draft_m, cb, cm, og_m or kg_m, bilge_keels)"
        )
    v = {k: _number(data, k, where) for k in ("lpp_m", "beam_m", "draft_m", "cb", "cm")}
    for k in ("lpp_m", "beam_m", "draft_m"):
        if v[k] <= 0:
            raise ShipFileError(f"{where}: field {k!r} must be > 0, got {v[k]:g}")
    for k in ("cb", "cm"):
        if not 0 < v[k] <= 1:
            raise ShipFileError(f"{where}: field {k!r} must be in (0, 1], got {v[k]:g}")
    og = _number(data, "og_m", where) if "og_m" in data else v["draft_m"] - _number(data, "kg_m", where)
    if "og_m" in data and "kg_m" in data:
        implied = v["draft_m"] - _number(data, "kg_m", where)
        if abs(implied - og) > 1e-3 * max(v["draft_m"], 1.0):
            raise ShipFileError(
                f"{where}: og_m = {og:g} contradicts kg_m (OG = T - KG = {implied:g} m, positive downward); "
                "give one of them"
            )
    keels = None
    bk = data["bilge_keels"]
    if bk is not None:
        if not isinstance(bk, dict) or not {"length_m", "breadth_m"} <= set(bk):
            raise ShipFileError(f"{where}: field 'bilge_keels' must be an object with length_m, breadth_m (x_m optional) or null")
        length = _number(bk, "length_m", where + " bilge_keels")
        breadth = _number(bk, "breadth_m", where + " bilge_keels")
        if length <= 0 or breadth <= 0:
            raise ShipFileError(f"{where}: bilge_keels length_m and breadth_m must be > 0")
        x = _number(bk, "x_m", where + " bilge_keels") if "x_m" in bk else v["lpp_m"] / 2
        keels = BilgeKeels(length, breadth, x)
    gm = _number(data, "gm_m", where) if data.get("gm_m") is not None else None
    if gm is not None and gm <= 0 and not allow:
        raise ShipFileError(
            f"{where}: gm_m = {gm:g} m is <= 0 (the ship is unstable upright in calm water); expected "
            "gm_m > 0, or set \"allow_negative_gm\": true in the ship file to study an unstable condition"
        )
    rho = _number(data, "rho_kg_m3", where) if "rho_kg_m3" in data else 1025.0
    g = _number(data, "g_m_s2", where) if "g_m_s2" in data else 9.81
    return Particulars(
        name=str(data.get("name", path.stem)), lpp_m=v["lpp_m"], beam_m=v["beam_m"],
        draft_m=v["draft_m"], cb=v["cb"], cm=v["cm"], og_m=og, bilge_keels=keels, rho_kg_m3=rho,
        g_m_s2=g, gm_m=gm, source=where,
    )


def draft_for_volume(hull: Hull, volume_m3: float, *, trim_m: float = 0.0, lpp_m: float | None = None,
                     guess_m: float | None = None) -> float:
    """The midship draught at which ``hull`` displaces ``volume_m3`` at the given trim [m].

    Solved to 1e-9 m (Brent) in ``[0.5, 1.5] × guess`` (default guess: half the hull's depth).
    """
    from scipy.optimize import brentq

    from rollkit.hydrostatics.static import upright_hydrostatics

    g = float(guess_m) if guess_m is not None else 0.5 * float(np.max(hull.z))

    def excess(t: float) -> float:
        return float(upright_hydrostatics(hull, t, trim_m=trim_m, kg_m=0.0, lpp_m=lpp_m)["volume"]) - volume_m3

    lo, hi = 0.5 * g, min(1.5 * g, 0.999 * float(np.max(hull.z)))
    if excess(lo) * excess(hi) > 0:
        raise ValueError(f"no draught in [{lo:.3f}, {hi:.3f}] m displaces {volume_m3:.1f} m3")
    return float(brentq(excess, lo, hi, xtol=1e-9))


def ship_with_form(ship: Ship, *, flare: float = 1.0, bilge: float = 0.0) -> Ship:
    """The ship with its flare scaled by ``flare`` and its bilge fullness changed by ``bilge``.

    The same mass, radii of gyration, bilge keels and **upright GM**: the flare acts above the
    calm waterline of the ship file (:func:`rollkit.geometry.transforms.flare_hull`; displacement, centres and GM unchanged),
    the bilge below it (:func:`rollkit.geometry.transforms.bilge_hull`), after which the ship floats at the draught that
    keeps its displacement (:func:`draft_for_volume`) and KG moves with the metacentre so that
    GM stays the ship file's: a ship's GM is what its inclining test measures (the C11's 0.993 m
    is Table 1's), its KG is derived from it. A fuller bilge at a fixed KG would lower KB and
    with it GM (s = 0.5 on the C11: draught −0.24 m, GM 0.99 → 0.59 m), which is the ``kg``
    candidate's effect, not a form's. Identity: the ship itself.
    """
    import dataclasses

    from rollkit.geometry.transforms import bilge_hull, flare_hull

    if flare == 1.0 and bilge == 0.0:
        return ship
    zw = ship.hull.waterline_height(ship.draft_m, ship.trim_m, ship.lpp_m)
    hull = ship.hull
    tag = []
    if bilge != 0.0:
        hull = bilge_hull(hull, bilge, zw)
        tag.append(f"bilge {bilge:+.3g}")
    if flare != 1.0:
        hull = flare_hull(hull, flare, zw)
        tag.append(f"flare x{flare:.3g}")
    hull = dataclasses.replace(hull, name=f"{ship.hull.name} ({', '.join(tag)})")
    if bilge == 0.0:
        return dataclasses.replace(ship, hull=hull)
    draft = draft_for_volume(hull, ship.volume_m3, trim_m=ship.trim_m, lpp_m=ship.lpp_m, guess_m=ship.draft_m)
    moved = dataclasses.replace(ship, hull=hull, draft_m=draft)
    kg = float(ship.kg_m) + float(moved.gm_m) - float(ship.gm_m)   # KM_new - GM
    return dataclasses.replace(moved, kg_m=kg)
