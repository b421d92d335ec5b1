"""Physical changes of a hull's form, as transforms of any offsets: the flare and the bilge.

The hull diagnosis (:mod:`rollkit.analysis.hull_diagnosis`) asks whether the form of the hull
explains what a simulation gets wrong. Two properties of a hull's form drive the restoring in
waves and are uncertain in a reconstruction from particulars:

- the **flare above the calm waterline** (:func:`flare_hull`): at each station every point above
  the waterline moves to ``y_wl + f (y − y_wl)``, ``y_wl`` the station's half-breadth at its calm
  waterline. ``f = 1`` is the hull as it is, ``f = 0`` wall-sided above the waterline, ``f = 0.5``
  halves every station's flare offset (``tan θ`` of a straight flared side halves). Nothing at
  or below the waterline moves (a point is inserted at the waterline where a station has none),
  so the displacement, the centres, the waterplane and GM are unchanged: only the GZ at larger
  heel and the restoring in a wave crest change. Half-breadths are clipped to ``[0, y_max]``,
  ``y_max`` the hull's largest half-breadth (a flare cannot make the deck wider than the ship).
- the **fullness of the bilge** (:func:`bilge_hull`): at each station every point below the
  waterline moves towards the bilge corner — the corner of the box of the station's waterline
  half-breadth ``y_wl`` and its lowest point ``z_0`` — by ``s`` times its distance ``m`` to the
  nearer of the bottom, the side and the waterline, capped at the midship bilge's extent ``R``
  (:func:`bilge_reach_m`), ``m = max(0, min(y_wl − y, z − z_0, z_wl − z, R))``:
  ``y' = y + s m``, ``z' = z − s m``. ``s = 0`` is the hull as it is, ``s → 1`` a square bilge,
  ``s < 0`` a slacker one. Flat bottom, vertical side, keel point and waterline stay where they
  are; the map is one-to-one for ``|s| < 1`` (``m`` changes at most at unit rate along the
  direction of motion). It adds or removes volume, so :func:`ship_with_form` floats the ship
  (same mass, same KG) at the draught that keeps its displacement
  (:func:`draft_for_volume`).

Both are the workbench's own definitions (the issue's "a transform of any offsets"), chosen so
that one parameter moves one physical property and keeps the rest; they apply to any offsets
file, not only the C11 reconstruction's.
"""

from __future__ import annotations

import math

import numpy as np

from rollkit.geometry.hull import Hull

__all__ = ["BILGE_LIMIT", "FLARE_LIMIT", "bilge_hull", "bilge_radius_m", "flare_hull"]

#: ``|s| < BILGE_LIMIT`` for the bilge fullness
BILGE_LIMIT = 0.9
#: ``0 <= f <= FLARE_LIMIT`` for the flare factor
FLARE_LIMIT = 3.0
_TINY = 1e-9


def _with_point_at(y: np.ndarray, z: np.ndarray, zw: float) -> tuple[np.ndarray, np.ndarray]:
    """The station's points with one at height ``zw`` (inserted by linear interpolation where none is)."""
    if zw <= z[0] + _TINY or zw >= z[-1] - _TINY or np.any(np.abs(z - zw) <= 1e-6):
        return y, z
    k = int(np.searchsorted(z, zw, side="right"))   # z[k-1] < zw < z[k]
    t = (zw - z[k - 1]) / (z[k] - z[k - 1])
    yw = y[k - 1] + t * (y[k] - y[k - 1])
    return np.insert(y, k, yw), np.insert(z, k, zw)


def _waterline_breadth(y: np.ndarray, z: np.ndarray, zw: float) -> float:
    """Half-breadth at height ``zw`` (the last point at that height: a horizontal run ends there)."""
    at = np.flatnonzero(np.abs(z - zw) <= 1e-6)
    if at.size:
        return float(y[at[-1]])
    return float(np.interp(zw, z, y))


def _stations(hull: Hull):
    for i in range(hull.n_stations):
        x, y, z = hull.station(i)
        yield float(x), np.asarray(y, float).copy(), np.asarray(z, float).copy()


def _check_waterline(hull: Hull, waterline_z: np.ndarray | float) -> np.ndarray:
    zw = np.broadcast_to(np.asarray(waterline_z, float), (hull.n_stations,)).astype(float)
    if not np.all(np.isfinite(zw)):
        raise ValueError("the waterline heights must be finite [m]")
    return zw


def flare_hull(hull: Hull, factor: float, waterline_z: np.ndarray | float, name: str | None = None) -> Hull:
    """The hull with its flare above the calm waterline scaled by ``factor`` (module docstring).

    Parameters
    ----------
    hull : Hull
    factor : float
        ``f`` in ``y_wl + f (y − y_wl)`` [1], ``0 <= f <= FLARE_LIMIT`` (1: unchanged).
    waterline_z : float or array_like
        Calm waterline height above the keel at each station [m]
        (:meth:`rollkit.geometry.hull.Hull.waterline_height`).
    name : str, optional

    Returns
    -------
    Hull
        Checked like any hull (:meth:`Hull.from_stations`).
    """
    f = float(factor)
    if not (math.isfinite(f) and 0.0 <= f <= FLARE_LIMIT):
        raise ValueError(f"the flare factor must lie in [0, {FLARE_LIMIT:g}], got {factor!r}")
    zw = _check_waterline(hull, waterline_z)
    y_max = float(hull.max_half_breadth_m)
    stations = []
    for (x, y, z), zwi in zip(_stations(hull), zw):
        y, z = _with_point_at(y, z, float(zwi))
        above = z > zwi + 1e-6
        if np.any(above) and z[0] < zwi:
            ywl = _waterline_breadth(y, z, float(zwi))
            y[above] = np.clip(ywl + f * (y[above] - ywl), 0.0, y_max)
        stations.append((x, y, z))
    return Hull.from_stations(name or f"{hull.name} (flare x{f:g})", stations, source=hull.source)


def bilge_radius_m(hull: Hull, waterline_z: np.ndarray | float) -> float:
    """The equivalent bilge radius of the fullest station [m].

    ``R = d / (√2 − 1)``, ``d`` the distance from the bilge corner (``y_wl``, ``z_0``) to the
    nearest point of the station's contour below the waterline: a circular bilge of radius ``R``
    tangent to a flat bottom and a vertical side has exactly that distance. The fullest station
    (largest section area below the waterline) is the midship section.
    """
    zw = _check_waterline(hull, waterline_z)
    best, radius = -1.0, 0.0
    for (_x, y, z), zwi in zip(_stations(hull), zw):
        y, z = _with_point_at(y, z, float(zwi))
        if z[0] >= zwi:
            continue
        below = z <= zwi + 1e-6
        area = float(np.trapezoid(y[below], z[below]))
        if area > best:
            yc, zc = _dense(y[below], z[below])
            ywl = _waterline_breadth(y, z, float(zwi))
            best, radius = area, float(np.min(np.hypot(ywl - yc, zc - z[0]))) / (math.sqrt(2.0) - 1.0)
    return radius


def _dense(y: np.ndarray, z: np.ndarray, n: int = 20) -> tuple[np.ndarray, np.ndarray]:
    """The contour's points with ``n`` more along each edge (for distances to it)."""
    t = np.linspace(0.0, 1.0, n, endpoint=False)
    yy = (y[:-1, None] + t * (y[1:] - y[:-1])[:, None]).ravel()
    zz = (z[:-1, None] + t * (z[1:] - z[:-1])[:, None]).ravel()
    return np.r_[yy, y[-1]], np.r_[zz, z[-1]]


def bilge_hull(hull: Hull, fullness: float, waterline_z: np.ndarray | float, name: str | None = None,
               radius_m: float | None = None) -> Hull:
    """The hull with the fullness of its bilge changed by ``fullness`` (module docstring).

    Parameters
    ----------
    hull : Hull
    fullness : float
        ``s`` [1], ``|s| < BILGE_LIMIT`` (0: unchanged; > 0 fuller, < 0 slacker).
    waterline_z : float or array_like
        Calm waterline height above the keel at each station [m].
    name : str, optional
    radius_m : float, optional
        The bilge radius ``R`` that sets the region near the corner [m] (default
        :func:`bilge_radius_m`: the midship section's).

    Returns
    -------
    Hull
        The displaced volume at the same waterline changes; :func:`rollkit.ship.ship_with_form` re-floats it.
    """
    s = float(fullness)
    if not (math.isfinite(s) and abs(s) < BILGE_LIMIT):
        raise ValueError(f"the bilge fullness must lie in (-{BILGE_LIMIT:g}, {BILGE_LIMIT:g}), got {fullness!r}")
    zw = _check_waterline(hull, waterline_z)
    radius = bilge_radius_m(hull, zw) if radius_m is None else float(radius_m)
    if not radius > 0:
        raise ValueError(f"the bilge radius must be > 0 [m], got {radius!r} (a hull without a turn of the bilge)")
    stations = []
    for (x, y, z), zwi in zip(_stations(hull), zw):
        y, z = _with_point_at(y, z, float(zwi))
        if z[0] < zwi:
            ywl = _waterline_breadth(y, z, float(zwi))
            below = z < zwi - 1e-6
            m = np.maximum(0.0, np.minimum.reduce([ywl - y, z - z[0], zwi - z]))
            near = np.clip(2.0 - np.hypot(ywl - y, z - z[0]) / radius, 0.0, 1.0)
            m = np.where(below, m * near, 0.0)
            y = np.maximum(y + s * m, 0.0)
            z = np.maximum.accumulate(z - s * m)   # heights keep rising from keel to deck
        stations.append((x, y, z))
    return Hull.from_stations(name or f"{hull.name} (bilge {s:+g})", stations, source=hull.source)
