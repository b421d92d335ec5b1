"""Hydrostatics of a hull in calm water and in a regular wave: volume, centres, GM, GZ.

Geometry
--------
Ship frame as in :mod:`rollkit.geometry.hull`: ``x`` forward from the aft perpendicular, ``y`` to port,
``z`` up from the keel [m]. Each station's *full* section (port offsets and their starboard
mirror) is the closed polygon

    (y_0, z_0) -> ... -> (y_n, z_n) -> (-y_n, z_n) -> ... -> (-y_0, z_0) -> (y_0, z_0),

counter-clockwise in the ``(y, z)`` plane; the deck is the line joining the last points, the
bottom the line joining the first (a flat bottom or a transom that starts above the keel).
Heel ``φ`` [rad] is a right-handed rotation about ``+x``: ``φ > 0`` lifts the port side
(starboard down). In the heeled section plane the earth-fixed coordinates of a hull point are

    ξ = y cos φ - z sin φ   (horizontal, to port),   v = y sin φ + z cos φ   (vertical, up),

and the water surface at station ``x`` is the line ``v = w(x)`` with

    w(x) = w0 + τ (x - x_ref) + ζ(x),     ζ(x) = (H/2) cos(2π (x - x_c) / λ),

``x_ref = Lpp/2``, ``τ = -trim / Lpp`` (trim [m] > 0 by the stern, the convention of
:meth:`rollkit.geometry.hull.Hull.waterline_height`) and ``x_c`` the position of a wave crest. Upright,
``w0`` is the draught at midships. Trim is treated to first order in the trim angle (the
sections stay in vertical planes, the LCB balance is ``x_B = x_G``) — the usual quasi-static
model of GZ in longitudinal waves (as in the IMO second-generation intact stability criteria,
MSC.1/Circ.1627, whose parametric-roll checks balance the ship in sinkage and trim on the wave).

Section integrals
-----------------
The polygon is clipped by the half-plane ``v <= w`` (no Python loops: all heels, crest
positions, stations and edges at once, rows padded by repeated points contribute zero-length
edges). Area and first moments follow from Green's theorem over the clipped edges, written in
the frame ``(ξ, η = v - w)`` whose ``ξ``-axis *is* the waterline: on the waterline ``η = 0 =
dη``, so the chord(s) closing the immersed region contribute nothing to

    A = ½ ∮ (ξ dη - η dξ),   ∫ξ dA = ½ ∮ ξ² dη,   ∫η dA = -½ ∮ η² dξ,

evaluated per straight edge as ``A = ½ Σ c``, ``∫ξ dA = ⅙ Σ c (ξ0 + ξ1)``, ``∫η dA = ⅙ Σ c
(η0 + η1)`` with ``c = ξ0 η1 - ξ1 η0`` (the polygon moment formulas, e.g. Steger 1996). The
waterline of a section is the set of chords between the points where an edge enters
(``-``) or leaves (``+``) the water: ``∫_chord f dξ = Σ ± F(ξ_crossing)`` gives its breadth,
first and second moments for any number of chords (non-convex sections, bilge emergence,
deck immersion) without pairing the crossings.

For the many evaluations of the balance the same integrals are tabulated once per heel and
station as exact piecewise polynomials of the water level (:class:`_Table`: between two
vertex heights the crossings move linearly, so breadth and waterline moments are polynomials
and area and moments their integrals); a batch then costs one sorted search. The direct
clipping above checks the table in the tests and is used when few evaluations follow.

Along ``x`` the sectional values are integrated with Simpson's rule on the stations
(composite, non-uniform; the trapezoid rule when the spacing is so irregular that Simpson's
weights turn negative, or on request). Sections that vanish at the ends simply contribute
zero.

Stability
---------
``GZ = ξ_G - ξ_B`` (righting when positive for ``φ > 0``), with ``G`` on the centreline at
``KG``. The metacentric radius of the (inclined) waterplane is ``BM = I_T / ∇``, ``I_T`` about
the waterplane's longitudinal centroidal axis; the local metacentric height

    GM(φ) = BM(φ) - (v_G - v_B) = dGZ/dφ

is the slope of the GZ curve at constant displacement (the prometacentre theorem, e.g. Biran
& López-Pulido, *Ship Hydrostatics and Stability*, 2nd ed. 2014); upright in
calm water it is the ordinary ``GM = KB + BM - KG``, upright in a wave the GM in waves.

Equilibrium
-----------
For each heel and crest position the free sinkage and trim ``(w0, τ)`` are found by Newton
iterations on ``∇ = ∇_target`` and ``∫ (x - x_ref) A dx = ∇_target (x_G - x_ref)``. The
Jacobian is exact and cheap — ``∂A/∂w = b`` (the waterline breadth) — so

    J = [[∫ b dx, ∫ b (x - x_ref) dx], [∫ b (x - x_ref) dx, ∫ b (x - x_ref)² dx]],

all batch members iterating together (vectorised 2 x 2 solves; steps limited to half the
hull depth; converged members leave the batch). Trims are not capped: a crest near an end of
a fine hull can give several degrees of trim, where the small-trim model is an approximation
(the result's ``trim`` tells). This is the reference path (``gz_in_waves(method="reference")``);
the default fast path (:mod:`rollkit.hydrostatics._gz_batch`) builds the same table by edge
spans and, with numba, runs the same Newton steps member by member, compiled; the two agree
to rounding.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
import xarray as xr

from rollkit.core.units import variables

from rollkit.geometry.hull import Hull, trapezoid_weights
from rollkit.core.messages import plain

class ShipLike(Protocol):
    """What the hydrostatics takes of a ship (duck-typed: a :class:`rollkit.ship.Ship`, which
    sits above this layer): its ``hull`` and the loading attributes ``_unpack`` reads."""

    hull: Hull

__all__ = [
    "EquilibriumError", "VARIABLES", "calm_water_gz", "gm_in_waves", "gz_in_waves",
    "immersed_properties", "upright_hydrostatics",
]

RHO_SEA = 1025.0  # [kg/m³]

#: name -> (units, long_name) of this module's Datasets (:data:`rollkit.core.units.DOMAINS`).
VARIABLES = variables("hydrostatics")


class EquilibriumError(ValueError):
    """No floating equilibrium exists (or none was found) for a loading condition."""


# ---------------------------------------------------------------------- geometry engine
@dataclass(frozen=True)
class _Sections:
    """Full (mirrored) section polygons of a hull and the quadrature along x."""

    x: np.ndarray          # (S,)
    y: np.ndarray          # (S, M) full polygon, CCW
    z: np.ndarray          # (S, M)
    weights: np.ndarray    # (S,) ∫ f dx ≈ Σ weights f
    quadrature: str
    enclosed_volume: float
    z_min: float
    z_max: float


def _sections(hull: Hull, quadrature: str = "simpson") -> _Sections:
    x = np.asarray(hull.x, float)
    y = np.asarray(hull.y, float)
    z = np.asarray(hull.z, float)
    if x.ndim != 1 or y.shape != z.shape or y.shape[0] != x.size or x.size < 2:
        raise ValueError(f"hull {hull.name!r}: expected x (n_st,) and y, z (n_st, n_pt); "
                         f"got {x.shape}, {y.shape}, {z.shape}")
    if np.any(np.diff(x) <= 0):
        raise ValueError(f"hull {hull.name!r}: station positions x must increase strictly")
    if np.any(y < 0) or not (np.all(np.isfinite(y)) and np.all(np.isfinite(z))):
        raise ValueError(f"hull {hull.name!r}: half-breadths must be finite and >= 0")
    yy = np.concatenate([y, -y[:, ::-1]], axis=1)
    zz = np.concatenate([z, z[:, ::-1]], axis=1)
    w, used = _weights(x, quadrature)
    area = 0.5 * np.sum(yy * np.roll(zz, -1, axis=1) - np.roll(yy, -1, axis=1) * zz, axis=1)
    return _Sections(x=x, y=yy, z=zz, weights=w, quadrature=used,
                     enclosed_volume=float(w @ area), z_min=float(z.min()), z_max=float(z.max()))


def _weights(x: np.ndarray, quadrature: str) -> tuple[np.ndarray, str]:
    trap = trapezoid_weights(x)
    if quadrature == "trapezoid" or x.size < 3:
        return trap, "trapezoid"
    if quadrature != "simpson":
        raise ValueError(f"quadrature must be 'simpson' or 'trapezoid', got {quadrature!r}")
    from scipy.integrate import simpson

    w = simpson(np.eye(x.size), x=x, axis=-1)
    if np.any(w < 0):
        return trap, "trapezoid"
    return w, "simpson"


def _section_integrals(xi: np.ndarray, v: np.ndarray, w: np.ndarray) -> dict[str, np.ndarray]:
    """Immersed area, moments and waterline integrals of clipped section polygons.

    Parameters
    ----------
    xi, v : numpy.ndarray
        ``(..., S, M)`` polygon vertices in the heeled earth frame [m].
    w : numpy.ndarray
        ``(..., S)`` water level ``v = w`` at each station [m].

    Returns
    -------
    dict
        ``area`` [m²], ``m_xi`` = ∫ξ dA, ``m_eta`` = ∫η dA [m³] (η = v - w); waterline
        ``b`` = ∫dξ [m], ``b1`` = ∫ξ dξ [m²], ``b2`` = ∫ξ² dξ [m³]; all ``(..., S)``.
    """
    eta0 = v - w[..., None]
    xi0 = np.broadcast_to(xi, eta0.shape)
    xi1 = np.roll(xi0, -1, axis=-1)
    eta1 = np.roll(eta0, -1, axis=-1)
    wet0 = eta0 <= 0.0
    wet1 = eta1 <= 0.0
    cross = wet0 != wet1
    den = np.where(cross, eta0 - eta1, 1.0)
    t = np.where(cross, eta0 / den, 0.0)
    xic = xi0 + t * (xi1 - xi0)
    a0 = np.where(wet0, xi0, xic)
    b0 = np.where(wet0, eta0, 0.0)
    a1 = np.where(wet1, xi1, xic)
    b1 = np.where(wet1, eta1, 0.0)
    c = a0 * b1 - a1 * b0
    sx = (wet0.astype(float) - wet1.astype(float)) * xic  # ± ξc: + leaving the water, - entering
    sx2 = sx * xic
    return {
        "area": 0.5 * c.sum(-1),
        "m_xi": (c * (a0 + a1)).sum(-1) / 6.0,
        "m_eta": (c * (b0 + b1)).sum(-1) / 6.0,
        "b": sx.sum(-1),
        "b1": sx2.sum(-1) / 2.0,
        "b2": (sx2 * xic).sum(-1) / 3.0,
    }


# ---------------------------------------------------------------------- tabulated section integrals
@dataclass(frozen=True)
class _Table:
    """Section integrals as exact piecewise polynomials of the water level, per heel and station.

    For a fixed heel and station the clipped integrals depend on the water level ``w`` only,
    and between two consecutive vertex heights the set of edges cut by the waterline is
    fixed: each crossing ``ξc = α + β u`` (``u = w - v_j``) is linear, so the waterline
    integrals ``b = Σ±ξc``, ``b1 = Σ±ξc²/2``, ``b2 = Σ±ξc³/3`` are polynomials of degree 1-3
    in ``u``, and since ``dA/dw = b``, ``d(∫ξ dA)/dw = b1`` and ``d(∫v dA)/dw = w b`` (a strip
    ``dw`` added along the waterline), area and moments are their integrals: degree 2-3. The
    table holds, for each interval, the power sums of the crossings and the cumulative values
    at its lower end, so evaluating a batch costs one sorted search and a few polynomials.
    """

    keys: np.ndarray      # (H*S*K,) lower ends offset per (heel, station) for one global search
    lo: np.ndarray        # (H, S, K) lower end of each interval [m]
    coef: np.ndarray      # (H, S, K, 12): B0 B1 Saa Sab Sbb Saaa Saab Sabb Sbbb A Mxi Mv
    n_st: int
    n_int: int
    span: float


def _tabulate(sec: _Sections, heel: np.ndarray, chunk_elems: int = 3_000_000) -> _Table:
    import rollkit.hydrostatics._gz_batch as _gz_batch

    c, s = np.cos(heel), np.sin(heel)
    S, M = sec.y.shape
    lo_all = np.empty((heel.size, S, M))
    coef = np.empty((heel.size, S, M, 12))
    step = max(1, chunk_elems // (S * M * M))
    for h0 in range(0, heel.size, step):
        hs = slice(h0, min(h0 + step, heel.size))
        xi0, v0, v1, dv, sloped, r = _gz_batch.rotated_edges(c[hs, None, None], s[hs, None, None], sec.y,
                                                             sec.z)   # (h, S, M)
        sgn = np.sign(dv)
        vmin, vmax = np.minimum(v0, v1), np.maximum(v0, v1)
        lo = np.sort(v0, axis=-1)                            # (h, S, K)
        hi = np.concatenate([lo[..., 1:], np.full(lo.shape[:-1] + (1,), np.inf)], axis=-1)
        m = ((vmin[..., None, :] <= lo[..., :, None]) & (vmax[..., None, :] >= hi[..., :, None])
             & sloped[..., None, :]) * sgn[..., None, :]   # (h, S, K, M)
        alpha = xi0[..., None, :] + (lo[..., :, None] - v0[..., None, :]) * r[..., None, :]
        ma = m * alpha
        ma2 = ma * alpha
        rr = r[..., :, None]                                  # (h, S, M, 1) for matmul
        B0 = ma.sum(-1)
        B1 = (m @ rr)[..., 0]
        Saa = ma2.sum(-1)
        Sab = (ma @ rr)[..., 0]
        Sbb = (m @ (rr * rr))[..., 0]
        Saaa = (ma2 * alpha).sum(-1)
        Saab = (ma2 @ rr)[..., 0]
        Sabb = (ma @ (rr * rr))[..., 0]
        Sbbb = (m @ (rr * rr * rr))[..., 0]
        d = np.where(np.isfinite(hi), hi - lo, 0.0)
        dA = B0 * d + B1 * d**2 / 2
        dMxi = 0.5 * (Saa * d + Sab * d**2 + Sbb * d**3 / 3)
        dMv = lo * dA + B0 * d**2 / 2 + B1 * d**3 / 3
        cum = lambda q: np.concatenate([np.zeros(q.shape[:-1] + (1,)), np.cumsum(q, -1)[..., :-1]], -1)
        coef[hs] = np.stack([B0, B1, Saa, Sab, Sbb, Saaa, Saab, Sabb, Sbbb, cum(dA), cum(dMxi), cum(dMv)], -1)
        lo_all[hs] = lo
    span = float(np.ptp(lo_all)) + 1.0
    offsets = np.arange(heel.size * S, dtype=float).reshape(heel.size, S, 1) * (4.0 * span)
    keys = (lo_all - lo_all.min() + offsets).ravel()
    return _Table(keys=keys, lo=lo_all, coef=coef.reshape(-1, 12), n_st=S, n_int=M, span=span)


def _lookup(tab: _Table, hi: np.ndarray, w: np.ndarray) -> dict[str, np.ndarray]:
    """Section integrals (as :func:`_section_integrals`) for heel indices ``hi`` (n,) and levels ``w`` (n, S)."""
    S, K = tab.n_st, tab.n_int
    row = hi[:, None] * S + np.arange(S)[None, :]             # (n, S)
    base = row * K
    q = (w - tab.lo.min()) + row * (4.0 * tab.span)
    j = np.searchsorted(tab.keys, q.ravel(), side="right").reshape(w.shape) - 1 - base
    below = j < 0
    idx = base + np.clip(j, 0, K - 1)
    lo = tab.lo.reshape(-1)[idx]
    u = np.where(below, 0.0, w - lo)
    B0, B1, Saa, Sab, Sbb, Saaa, Saab, Sabb, Sbbb, A0, Mxi0, Mv0 = np.moveaxis(tab.coef[idx], -1, 0)
    u2, u3 = u * u, u * u * u
    dry = ~below
    area = (A0 + B0 * u + B1 * u2 / 2) * dry
    m_v = (Mv0 + lo * (B0 * u + B1 * u2 / 2) + B0 * u2 / 2 + B1 * u3 / 3) * dry
    return {
        "area": area,
        "m_xi": (Mxi0 + 0.5 * (Saa * u + Sab * u2 + Sbb * u3 / 3)) * dry,
        "m_eta": m_v - w * area,
        "b": (B0 + B1 * u) * dry,
        "b1": 0.5 * (Saa + 2 * Sab * u + Sbb * u2) * dry,
        "b2": (Saaa + 3 * Saab * u + 3 * Sabb * u2 + Sbbb * u3) / 3 * dry,
    }



@dataclass(frozen=True)
class _Direct:
    """Heeled polygons for direct clipping (:func:`_section_integrals`) of every evaluation."""

    xi: np.ndarray  # (H, S, M)
    v: np.ndarray


def _direct_pays(sec: _Sections, n_per_heel: int) -> bool:
    """Whether clipping directly beats the NumPy tabulation for ``n_per_heel`` evaluations per heel."""
    return sec.y.shape[1] > 6 * max(n_per_heel, 1) + 16


def _engine(sec: _Sections, heel: np.ndarray, n_per_heel: int) -> _Table | _Direct:
    """The tabulation costs ~M evaluations per heel; clip directly when fewer are coming."""
    if _direct_pays(sec, n_per_heel):
        c, s = np.cos(heel)[:, None, None], np.sin(heel)[:, None, None]
        return _Direct(xi=c * sec.y - s * sec.z, v=s * sec.y + c * sec.z)
    return _tabulate(sec, heel)


def _evaluate(engine: _Table | _Direct, hi: np.ndarray, w: np.ndarray) -> dict[str, np.ndarray]:
    """Section integrals for heel indices ``hi`` (n,) at water levels ``w`` (n, S)."""
    if isinstance(engine, _Direct):
        return _section_integrals(engine.xi[hi], engine.v[hi], w)
    return _lookup(engine, hi, w)

def _integrate(sec: _Sections, ints: dict[str, np.ndarray], w_st: np.ndarray, cos: np.ndarray,
               sin: np.ndarray, x_ref: float) -> dict[str, np.ndarray]:
    """Integrate sectional values along x; centres in ship coordinates.

    ``cos``/``sin`` broadcast against the batch shape of ``w_st[..., 0]``.
    """
    W = sec.weights
    X = sec.x - x_ref
    A = ints["area"]
    b = ints["b"]
    m_v = ints["m_eta"] + w_st * A  # ∫ v dA
    out = _centres(A @ W, (A * X) @ W, ints["m_xi"] @ W, m_v @ W, b @ W, (b * X) @ W,
                   (b * X * X) @ W, ints["b1"] @ W, ints["b2"] @ W, cos, sin, x_ref)
    out.update(waterplane_beam=b.max(axis=-1), section_area=A, section_beam=b)
    return out


def _centres(V: np.ndarray, moment_x: np.ndarray, m_xi: np.ndarray, m_v: np.ndarray, awp: np.ndarray,
             bx: np.ndarray, bxx: np.ndarray, b1: np.ndarray, b2: np.ndarray, cos: np.ndarray,
             sin: np.ndarray, x_ref: float) -> dict[str, np.ndarray]:
    """Centres and waterplane from the integrals along x (all broadcast together).

    Parameters
    ----------
    V, moment_x : numpy.ndarray
        Volume [m³] and ``∫ (x - x_ref) A dx`` [m⁴].
    m_xi, m_v : numpy.ndarray
        ``∫∫ ξ dA dx``, ``∫∫ v dA dx`` [m⁴].
    awp, bx, bxx : numpy.ndarray
        ``∫ b dx`` [m²], ``∫ b (x - x_ref) dx`` [m³], ``∫ b (x - x_ref)² dx`` [m⁴].
    b1, b2 : numpy.ndarray
        ``∫∫ ξ dξ dx`` [m³], ``∫∫ ξ² dξ dx`` [m⁴] over the waterplane.
    cos, sin : numpy.ndarray
        Cosine and sine of the heel.
    x_ref : float
        Reference position of the levers [m].

    Returns
    -------
    dict
        ``volume``, ``moment_x``, ``lcb``, ``xi_b``, ``v_b``, ``tcb``, ``kb``,
        ``waterplane_area``, ``awp_x``, ``awp_xx``, ``lcf``, ``xi_f``, ``bm``, ``bm_l``
        (NaN where the volume or the waterplane vanishes).
    """
    with np.errstate(invalid="ignore", divide="ignore"):
        inv_v = np.where(V > 0, 1.0 / np.where(V > 0, V, 1.0), np.nan)
        xi_b = m_xi * inv_v
        v_b = m_v * inv_v
        inv_a = np.where(awp > 0, 1.0 / np.where(awp > 0, awp, 1.0), np.nan)
        xi_f = b1 * inv_a
        i_t = b2 - awp * np.nan_to_num(xi_f) ** 2
        i_l = bxx - bx * np.nan_to_num(bx * inv_a)
        return {
            "volume": V,
            "moment_x": moment_x,
            "lcb": moment_x * inv_v + x_ref,
            "xi_b": xi_b,
            "v_b": v_b,
            "tcb": cos * xi_b + sin * v_b,
            "kb": -sin * xi_b + cos * v_b,
            "waterplane_area": awp,
            "awp_x": bx,
            "awp_xx": bxx,
            "lcf": bx * inv_a + x_ref,
            "xi_f": xi_f,
            "bm": i_t * inv_v,
            "bm_l": i_l * inv_v,
        }


def _wave(wave_height_m: float, wave_length_m: float | None) -> tuple[float, float]:
    """Wave amplitude [m] and wave number [rad/m] (0, 0 for calm water)."""
    h = float(wave_height_m)
    if not np.isfinite(h) or h < 0:
        raise ValueError(f"wave_height_m must be >= 0, got {plain(wave_height_m)}")
    if h == 0.0:
        return 0.0, 0.0
    if wave_length_m is None:
        raise ValueError("wave_length_m is required when wave_height_m > 0")
    lam = float(wave_length_m)
    if not (np.isfinite(lam) and lam > 0):
        raise ValueError(f"wave_length_m must be a positive number, got {plain(wave_length_m)}")
    if h / lam > 1.0 / 7.0:
        raise ValueError(f"wave steepness H/λ = {h / lam:.3f} exceeds the breaking limit 1/7")
    return h / 2.0, 2.0 * np.pi / lam


def _angles(heel_rad: np.ndarray | float) -> np.ndarray:
    heel = np.atleast_1d(np.asarray(heel_rad, float))
    if heel.ndim != 1 or not np.all(np.isfinite(heel)):
        raise ValueError(f"heel_rad must be a finite scalar or 1-D array, got shape {np.shape(heel_rad)}")
    if np.any(np.abs(heel) >= np.pi / 2):
        raise ValueError("heel_rad must lie in (-pi/2, pi/2) (the water level is measured along the "
                         f"heeled vertical), got max |heel| = {float(np.abs(heel).max()):.4f} rad")
    return heel


def _crests(crest_x_m: np.ndarray | float) -> np.ndarray:
    crest = np.atleast_1d(np.asarray(crest_x_m, float))
    if crest.ndim != 1 or not np.all(np.isfinite(crest)):
        raise ValueError(f"crest_x_m must be a finite scalar or 1-D array, got shape {np.shape(crest_x_m)}")
    return crest


def _lpp(hull: Hull, lpp_m: float | None) -> float:
    if lpp_m is None:
        return float(hull.x[-1] - hull.x[0])
    lpp = float(lpp_m)
    if not (np.isfinite(lpp) and lpp > 0):
        raise ValueError(f"lpp_m must be a positive number, got {plain(lpp_m)}")
    return lpp


def _fixed(sec: _Sections, heel: np.ndarray, zeta: np.ndarray, w0: np.ndarray, tau: np.ndarray,
           x_ref: float, tab: _Table | _Direct | None = None) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray]:
    """Properties for water levels ``w0, tau`` of shape (n_crest, n_heel)."""
    c, s = np.cos(heel), np.sin(heel)
    nc, nh = w0.shape
    tab = _engine(sec, heel, nc) if tab is None else tab
    X = sec.x - x_ref
    w_st = w0[..., None] + tau[..., None] * X + zeta[:, None, :]   # (C, H, S)
    hi = np.tile(np.arange(nh), nc)
    flat = _evaluate(tab, hi, w_st.reshape(nc * nh, -1))
    ints = {k: v.reshape(nc, nh, -1) for k, v in flat.items()}
    props = _integrate(sec, ints, w_st, c[None, :], s[None, :], x_ref)
    return props, c, s


def _balance(sec: _Sections, heel: np.ndarray, zeta: np.ndarray, volume: float, lcg: float,
             w_init: np.ndarray, tau_init: np.ndarray, x_ref: float, lpp: float,
             tol: float, max_iter: int, crest: np.ndarray,
             tab: _Table | _Direct | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Free sinkage and trim for every (crest, heel): Newton on volume and LCB, batched.

    Returns ``w0, tau, iterations`` of shape (n_crest, n_heel).
    """
    nc, nh = zeta.shape[0], heel.size
    tab = _engine(sec, heel, 4 * zeta.shape[0]) if tab is None else tab
    X = sec.x - x_ref
    W = sec.weights
    depth = sec.z_max - sec.z_min
    half = 0.5 * max(abs(sec.x[0] - x_ref), abs(sec.x[-1] - x_ref))
    w0 = np.broadcast_to(w_init, (nc, nh)).astype(float).ravel()
    tau = np.broadcast_to(tau_init, (nc, nh)).astype(float).ravel()
    ci = np.repeat(np.arange(nc), nh)
    hi = np.tile(np.arange(nh), nc)
    its = np.zeros(nc * nh, dtype=int)
    active = np.arange(nc * nh)
    target_m = volume * (lcg - x_ref)
    f1 = f2 = np.zeros(0)
    for it in range(max_iter + 1):
        w_st = w0[active, None] + tau[active, None] * X + zeta[ci[active]]
        ints = _evaluate(tab, hi[active], w_st)
        A, b = ints["area"], ints["b"]
        f1 = A @ W - volume
        f2 = (A * X) @ W - target_m
        done = (np.abs(f1) <= tol * volume) & (np.abs(f2) <= tol * volume * lpp)
        its[active] = it
        keep = ~done
        if not np.any(keep) or it == max_iter:
            active, f1, f2 = active[keep], f1[keep], f2[keep]
            break
        active, f1, f2, b = active[keep], f1[keep], f2[keep], b[keep]
        j11 = b @ W
        j12 = (b * X) @ W
        j22 = (b * X * X) @ W
        det = j11 * j22 - j12 * j12
        dry = j11 <= 1e-12 * depth * lpp
        flat = ~dry & (det <= 1e-10 * j11 * np.maximum(j22, 1e-300))
        ok = ~dry & ~flat
        dw = np.zeros_like(f1)
        dt = np.zeros_like(f1)
        with np.errstate(divide="ignore", invalid="ignore"):
            dw = np.where(ok, -(j22 * f1 - j12 * f2) / np.where(ok, det, 1.0), dw)
            dt = np.where(ok, -(j11 * f2 - j12 * f1) / np.where(ok, det, 1.0), dt)
            dw = np.where(flat, -f1 / np.where(flat, j11, 1.0), dw)
        dw = np.where(dry, -np.sign(f1) * depth / 4.0, dw)
        # limit the step to half the hull depth at midships and at the ends
        lim = 0.5 * depth
        scale = np.minimum(1.0, lim / np.maximum(np.abs(dw), 1e-300))
        scale = np.minimum(scale, lim / np.maximum(np.abs(dt) * 2.0 * half, 1e-300))
        w0[active] += scale * dw
        tau[active] += scale * dt
    if active.size:
        raise _no_equilibrium(heel, crest, active, hi, ci, f1, f2, tau, volume, lcg, lpp, max_iter)
    return w0.reshape(nc, nh), tau.reshape(nc, nh), its.reshape(nc, nh)


def _no_equilibrium(heel: np.ndarray, crest: np.ndarray, failed: np.ndarray, hi: np.ndarray,
                    ci: np.ndarray, f1: np.ndarray, f2: np.ndarray, tau: np.ndarray, volume: float,
                    lcg: float, lpp: float, max_iter: int) -> EquilibriumError:
    """The error naming the worst of the ``failed`` flat (crest, heel) members.

    ``f1, f2`` are the failed members' last residuals (volume [m³], moment [m⁴]); ``hi, ci``
    the heel and crest index and ``tau`` the slope of every flat member.
    """
    j = int(np.argmax(np.abs(f1) / volume + np.abs(f2) / (volume * lpp)))
    k = int(failed[j])
    return EquilibriumError(
        f"no floating equilibrium found at heel {np.degrees(heel[hi[k]]):.2f} deg, crest_x "
        f"{crest[ci[k]]:g} m after {max_iter} Newton iterations: volume off by "
        f"{float(f1[j]):.3g} m^3 of {volume:.6g} m^3, LCB off by "
        f"{float(f2[j]) / volume:.3g} m (LCG {lcg:g} m; trim ran to {-tau[k] * lpp:.3g} m); "
        f"{failed.size} of {hi.size} conditions failed"
    )


def _balance_fast(sec: _Sections, heel: np.ndarray, zeta: np.ndarray, volume: float, lcg: float,
                  w_init: np.ndarray, tau_init: np.ndarray, x_ref: float, lpp: float, tol: float,
                  max_iter: int, crest: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                           dict[str, np.ndarray]]:
    """:func:`_balance` and :func:`_fixed` in one, on the fast path (:mod:`._gz_batch`).

    With numba, heel by heel: the heel's table by edge spans, then the Newton iteration of
    each crest position on it, compiled, returning the integrals at the equilibrium; without
    numba the table by edge spans in NumPy (or, for few crest positions, the direct clipping
    the reference uses then) and the reference iteration (:func:`_balance`, :func:`_fixed`)
    on it.

    Returns
    -------
    w0, tau, iterations : numpy.ndarray
        ``(n_crest, n_heel)`` as :func:`_balance`.
    props : dict
        The properties of :func:`_centres` at the equilibrium, ``(n_crest, n_heel)``.

    Raises
    ------
    EquilibriumError
        As :func:`_balance`.
    """
    import rollkit.hydrostatics._gz_batch as _gz_batch

    c, s = np.cos(heel)[None, :], np.sin(heel)[None, :]
    if not _gz_batch.available():
        if _direct_pays(sec, 5 * zeta.shape[0]):   # few crests: direct clipping, as the reference
            tab = _engine(sec, heel, 5 * zeta.shape[0])
        else:
            lo, coef = _gz_batch.tabulate_numpy(sec.y, sec.z, heel)
            S, K = lo.shape[1], lo.shape[2]
            span = float(np.ptp(lo)) + 1.0
            offsets = np.arange(heel.size * S, dtype=float).reshape(heel.size, S, 1) * (4.0 * span)
            tab = _Table(keys=(lo - lo.min() + offsets).ravel(), lo=lo, coef=coef.reshape(-1, 12),
                         n_st=S, n_int=K, span=span)
        w0, tau, its = _balance(sec, heel, zeta, volume, lcg, w_init, tau_init, x_ref, lpp, tol,
                                max_iter, crest, tab)
        props, _, _ = _fixed(sec, heel, zeta, w0, tau, x_ref, tab)
        return w0, tau, its, props
    nh = heel.size
    depth = sec.z_max - sec.z_min
    half = 0.5 * max(abs(sec.x[0] - x_ref), abs(sec.x[-1] - x_ref))
    w0, tau, its, f, sums, n_failed = _gz_batch.solve(
        sec.y, sec.z, heel, sec.x - x_ref, sec.weights, zeta, np.broadcast_to(w_init, (nh,)),
        np.broadcast_to(tau_init, (nh,)), volume, volume * (lcg - x_ref), tol, lpp, depth, half, max_iter)
    if n_failed:
        failed = np.flatnonzero(its.ravel() == max_iter)
        flat_f = f.reshape(-1, 2)
        hi = np.tile(np.arange(nh), zeta.shape[0])
        ci = np.repeat(np.arange(zeta.shape[0]), nh)
        failed = failed[[not _converged(flat_f[k], volume, lpp, tol) for k in failed]]
        raise _no_equilibrium(heel, crest, failed, hi, ci, flat_f[failed, 0], flat_f[failed, 1],
                              tau.ravel(), volume, lcg, lpp, max_iter)
    props = _centres(*np.moveaxis(sums, -1, 0), c, s, x_ref)
    return w0, tau, its, props


def _converged(f: np.ndarray, volume: float, lpp: float, tol: float) -> bool:
    """The balance test of :func:`_balance` on one member's residuals ``f = (volume, moment)``."""
    return bool(abs(f[0]) <= tol * volume and abs(f[1]) <= tol * volume * lpp)


# ---------------------------------------------------------------------- loading conditions
@dataclass(frozen=True)
class _Loading:
    hull: Hull
    sec: _Sections
    lpp: float
    x_ref: float
    volume: float
    lcg: float
    kg: float
    rho: float
    draft0: float   # calm upright floating position at this loading (midship draught) [m]
    tau0: float
    kb0: float
    name: str


def _unpack(obj: Hull | ShipLike) -> tuple[Hull, dict]:
    """A Hull, or a ship-like object with ``.hull`` whose loading fills in the defaults."""
    if isinstance(obj, Hull):
        return obj, {}
    hull = getattr(obj, "hull", None)
    if not isinstance(hull, Hull):
        raise TypeError(f"expected a rollkit.geometry.hull.Hull or a Ship with a .hull, got {type(obj).__name__}")
    keys = {"draft_m": "draft_m", "trim_m": "trim_m", "kg_m": "kg_m", "lcg_m": "lcg_m",
            "lpp_m": "lpp_m", "rho": "rho_kg_m3"}
    return hull, {k: getattr(obj, a) for k, a in keys.items() if getattr(obj, a, None) is not None}


def _finite(name: str, value) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {plain(value)}") from None
    if not np.isfinite(v):
        raise ValueError(f"{name} must be finite, got {plain(value)}")
    return v


def _loading(obj, *, displacement_m3, mass_kg, draft_m, trim_m, kg_m, lcg_m, lpp_m, rho,
             quadrature, tol, max_iter) -> _Loading:
    hull, defaults = _unpack(obj)
    given = sum(v is not None for v in (displacement_m3, mass_kg, draft_m))
    if given > 1:
        raise ValueError("give only one of displacement_m3, mass_kg and draft_m")
    if draft_m is None and given and trim_m not in (None, 0.0):
        raise ValueError("trim_m describes the calm floating position with draft_m; with a displacement "
                         "the trim follows from lcg_m")
    if given == 0:
        draft_m = defaults.get("draft_m")
        trim_m = defaults.get("trim_m", 0.0) if trim_m is None else trim_m
        if draft_m is None:
            raise ValueError("the loading needs one of displacement_m3, mass_kg or draft_m")
    kg_m = defaults.get("kg_m") if kg_m is None else kg_m
    if kg_m is None:
        raise ValueError("kg_m (height of the centre of gravity above the keel) is required")
    kg = _finite("kg_m", kg_m)
    lcg_m = defaults.get("lcg_m") if lcg_m is None else lcg_m
    lpp = _lpp(hull, defaults.get("lpp_m") if lpp_m is None else lpp_m)
    rho = _finite("rho", defaults.get("rho", RHO_SEA) if rho is None else rho)
    if rho <= 0:
        raise ValueError(f"rho must be positive, got {rho:g}")
    sec = _sections(hull, quadrature)
    x_ref = lpp / 2.0
    zero = np.zeros((1, 1))
    if draft_m is not None:
        d = _finite("draft_m", draft_m)
        t = _finite("trim_m", 0.0 if trim_m is None else trim_m)
        props, _, _ = _fixed(sec, np.zeros(1), np.zeros((1, sec.x.size)), np.full((1, 1), d),
                             np.full((1, 1), -t / lpp), x_ref)
        volume = float(props["volume"][0, 0])
        if not volume > 0:
            raise EquilibriumError(f"hull {hull.name!r} is dry at draft_m = {d:g} m (trim {t:g} m)")
        lcb = float(props["lcb"][0, 0])
    else:
        volume = (_finite("displacement_m3", displacement_m3) if displacement_m3 is not None
                  else _finite("mass_kg", mass_kg) / rho)
        lcb = None
    if not volume > 0:
        raise ValueError(f"the displacement must be positive, got {volume:g} m^3")
    if volume >= sec.enclosed_volume:
        raise EquilibriumError(
            f"no floating equilibrium: the displacement {volume:.6g} m^3 ({volume * rho / 1e3:.6g} t) "
            f"is not less than the hull's enclosed volume {sec.enclosed_volume:.6g} m^3 - the ship sinks")
    if lcg_m is None:
        if lcb is None:  # level keel: the LCB of the upright floating position at zero trim
            w = _balance_level(sec, volume, lpp, tol, max_iter)
            props, _, _ = _fixed(sec, np.zeros(1), np.zeros((1, sec.x.size)), w, zero, x_ref)
            lcb = float(props["lcb"][0, 0])
        lcg = lcb
    else:
        lcg = _finite("lcg_m", lcg_m)
    if not sec.x[0] < lcg < sec.x[-1]:
        raise EquilibriumError(f"no floating equilibrium: LCG {lcg:g} m lies outside the hull "
                               f"(stations from {sec.x[0]:g} to {sec.x[-1]:g} m)")
    w0, tau, _ = _balance(sec, np.zeros(1), np.zeros((1, sec.x.size)), volume, lcg,
                          np.full(1, 0.5 * (sec.z_min + sec.z_max)), np.zeros(1), x_ref, lpp, tol,
                          max_iter, np.zeros(1))
    props, _, _ = _fixed(sec, np.zeros(1), np.zeros((1, sec.x.size)), w0, tau, x_ref)
    return _Loading(hull=hull, sec=sec, lpp=lpp, x_ref=x_ref, volume=volume, lcg=lcg, kg=kg, rho=rho,
                    draft0=float(w0[0, 0]), tau0=float(tau[0, 0]), kb0=float(props["kb"][0, 0]),
                    name=hull.name)


def _balance_level(sec: _Sections, volume: float, lpp: float, tol: float, max_iter: int) -> np.ndarray:
    """Upright draught at zero trim for a volume (Newton on the volume alone)."""
    w = 0.5 * (sec.z_min + sec.z_max)
    depth = sec.z_max - sec.z_min
    y, z = sec.y[None], sec.z[None]
    for _ in range(max_iter):
        ints = _section_integrals(y, z, np.full((1, sec.x.size), w))
        f = float(ints["area"][0] @ sec.weights) - volume
        if abs(f) <= tol * volume:
            return np.full((1, 1), w)
        j = float(ints["b"][0] @ sec.weights)
        step = -f / j if j > 1e-12 * depth * lpp else -np.sign(f) * depth / 4
        w += float(np.clip(step, -depth / 2, depth / 2))
    raise EquilibriumError(f"no level-keel floating draught found for volume {volume:.6g} m^3")


# ---------------------------------------------------------------------- Datasets
def _annotate(ds: xr.Dataset) -> xr.Dataset:
    for name in list(ds.data_vars) + list(ds.coords):
        if name in VARIABLES:
            units, long_name = VARIABLES[name]
            ds[name].attrs.update(units=units, long_name=long_name)
    return ds


def _dataset(values: dict[str, np.ndarray], heel: np.ndarray, crest: np.ndarray, squeeze_heel: bool,
             squeeze_crest: bool, attrs: dict) -> xr.Dataset:
    ds = xr.Dataset({k: (("crest_x", "heel"), np.asarray(v)) for k, v in values.items()},
                    coords={"crest_x": crest, "heel": heel}, attrs=attrs)
    if squeeze_heel:
        ds = ds.isel(heel=0)
    if squeeze_crest:
        ds = ds.isel(crest_x=0)
    return _annotate(ds)


_OUTPUT = ("volume", "lcb", "tcb", "kb", "waterplane_area", "lcf", "bm", "bm_l")


def gz_in_waves(
    hull: Hull | ShipLike, *, kg_m: float | None = None, heel_rad: np.ndarray | float, wave_height_m: float = 0.0,
    wave_length_m: float | None = None, crest_x_m: np.ndarray | float = 0.0,
    displacement_m3: float | None = None, mass_kg: float | None = None, draft_m: float | None = None,
    trim_m: float | None = None, lcg_m: float | None = None, lpp_m: float | None = None,
    rho: float | None = None, smith: bool | float = False, quadrature: str = "simpson",
    tol: float = 1e-10, max_iter: int = 60, method: str = "fast",
) -> xr.Dataset:
    """GZ and GM in a regular longitudinal wave, after the free sinkage-and-trim balance.

    For every crest position and heel the hull floats quasi-statically at constant
    displacement with its centre of buoyancy under the centre of gravity (sinkage and trim
    free, heel prescribed), in the wave ``ζ(x) = (H/2) κ cos(2π (x - x_c)/λ)`` (module
    docstring). Vectorised over ``heel_rad`` × ``crest_x_m``.

    Parameters
    ----------
    hull : Hull or Ship
        The hull, or a ship-like object with ``.hull`` whose ``draft_m``, ``trim_m``,
        ``kg_m``, ``lcg_m``, ``lpp_m`` and ``rho_kg_m3`` fill in arguments not given.
    kg_m : float
        Centre of gravity above the keel [m] (on the centreline).
    heel_rad : float or array_like
        Heel angles [rad], ``|φ| < π/2``; positive starboard down.
    wave_height_m : float, optional
        Wave height ``H`` [m] (0: calm water).
    wave_length_m : float, optional
        Wave length ``λ`` [m] (required when ``H > 0``).
    crest_x_m : float or array_like, optional
        Positions of a wave crest from the aft perpendicular [m].
    displacement_m3, mass_kg, draft_m : float, optional
        The loading, one of: displaced volume [m³], displacement mass [kg], or the calm
        upright draught at midships [m] (with ``trim_m``) whose volume is kept.
    trim_m : float, optional
        Calm trim [m] (by the stern) with ``draft_m``.
    lcg_m : float, optional
        Longitudinal centre of gravity from AP [m]. Default: the LCB of the calm floating
        position at ``draft_m``/``trim_m``, or at level keel for a given displacement.
    lpp_m : float, optional
        Length between perpendiculars [m] (default: the station extent); reference
        ``x = Lpp/2``.
    rho : float, optional
        Water density [kg/m³] (default 1025).
    smith : bool or float, optional
        Smith correction of the effective wave: ``False`` (default) none; ``True`` scales the
        elevation by ``κ = exp(-k d)`` with ``d`` the depth of the calm upright centre of
        buoyancy below the waterline (the Airy pressure decay ``e^{kz}`` at the depth where
        the buoyancy acts; cf. :func:`rollkit.core.waves.dynamic_pressure`); a float gives ``d``
        [m] directly.
    quadrature : {'simpson', 'trapezoid'}, optional
        Integration along x.
    tol : float, optional
        Relative tolerance of the balance (volume and LCB lever).
    max_iter : int, optional
        Newton iterations allowed.
    method : {'fast', 'reference'}, optional
        ``'fast'`` (default): the table built by edge spans and, with numba, the balance of
        each member compiled (:mod:`rollkit.hydrostatics._gz_batch`); ``'reference'``: the
        vectorised NumPy table and Newton iteration. The two agree to rounding.

    Returns
    -------
    xarray.Dataset
        Coordinates ``crest_x`` [m] and ``heel`` [rad] (dropped to scalars when given as
        scalars); variables ``gz``, ``gm`` (= dGZ/dφ), ``sinkage``, ``trim``, ``water_level``,
        ``volume``, ``lcb``, ``tcb``, ``kb``, ``waterplane_area``, ``lcf``, ``bm``, ``bm_l``,
        ``iterations``; attrs: the loading, the wave and the calm upright ``gm0_m``.

    Raises
    ------
    EquilibriumError
        The displacement exceeds the hull's enclosed volume (the ship sinks), the LCG lies
        outside the hull, or the balance does not converge (the message names the heel and
        crest position).
    ValueError
        Bad arguments (named).
    """
    if method not in ("fast", "reference"):
        raise ValueError(f"method must be 'fast' or 'reference', got {plain(method)}")
    load = _loading(hull, displacement_m3=displacement_m3, mass_kg=mass_kg, draft_m=draft_m,
                    trim_m=trim_m, kg_m=kg_m, lcg_m=lcg_m, lpp_m=lpp_m, rho=rho,
                    quadrature=quadrature, tol=tol, max_iter=max_iter)
    heel = _angles(heel_rad)
    crest = _crests(crest_x_m)
    amp, k = _wave(wave_height_m, wave_length_m)
    if smith is False or smith is None:
        kappa, d_smith = 1.0, 0.0
    else:
        d_smith = (load.draft0 - load.kb0) if smith is True else _finite("smith", smith)
        kappa = float(np.exp(-k * d_smith))
    sec = load.sec
    zeta = kappa * amp * np.cos(k * (sec.x[None, :] - crest[:, None]))
    c = np.cos(heel)
    if method == "fast":
        w0, tau, its, props = _balance_fast(sec, heel, zeta, load.volume, load.lcg, load.draft0 * c,
                                            load.tau0 * c, load.x_ref, load.lpp, tol, max_iter, crest)
        s = np.sin(heel)
    else:
        tab = _engine(sec, heel, 5 * crest.size)  # ~4 Newton steps and the final evaluation
        w0, tau, its = _balance(sec, heel, zeta, load.volume, load.lcg, load.draft0 * c, load.tau0 * c,
                                load.x_ref, load.lpp, tol, max_iter, crest, tab)
        props, c, s = _fixed(sec, heel, zeta, w0, tau, load.x_ref, tab)
    gz = -load.kg * s[None, :] - props["xi_b"]
    gm = props["bm"] - (load.kg * c[None, :] - props["v_b"])
    w_g = w0 + tau * (load.lcg - load.x_ref)
    w_g0 = load.draft0 + load.tau0 * (load.lcg - load.x_ref)
    sinkage = (w_g - load.kg * c[None, :]) - (w_g0 - load.kg)
    values = {"gz": gz, "gm": gm, "sinkage": sinkage, "trim": -tau * load.lpp, "water_level": w0,
              **{k_: props[k_] for k_ in _OUTPUT}, "iterations": its}
    gm0 = load.kb0 + _upright_bm(load) - load.kg
    attrs = {
        "hull": load.name, "displacement_m3": load.volume, "mass_kg": load.volume * load.rho,
        "kg_m": load.kg, "lcg_m": load.lcg, "lpp_m": load.lpp, "rho_kg_m3": load.rho,
        "wave_height_m": float(wave_height_m), "wave_length_m": float(wave_length_m) if amp else np.inf,
        "smith_factor": kappa, "smith_depth_m": d_smith, "calm_draft_m": load.draft0,
        "calm_trim_m": -load.tau0 * load.lpp, "gm0_m": gm0, "quadrature": sec.quadrature,
        "heel_sign": "positive heel = starboard down; gz > 0 rights the ship",
    }
    return _dataset(values, heel, crest, np.ndim(heel_rad) == 0, np.ndim(crest_x_m) == 0, attrs)


def _upright_bm(load: _Loading) -> float:
    props, _, _ = _fixed(load.sec, np.zeros(1), np.zeros((1, load.sec.x.size)),
                         np.full((1, 1), load.draft0), np.full((1, 1), load.tau0), load.x_ref)
    return float(props["bm"][0, 0])


def calm_water_gz(
    hull: Hull | ShipLike, *, heel_rad: np.ndarray | float, kg_m: float | None = None,
    displacement_m3: float | None = None, mass_kg: float | None = None, draft_m: float | None = None,
    trim_m: float | None = None, lcg_m: float | None = None, lpp_m: float | None = None,
    rho: float | None = None, quadrature: str = "simpson",
) -> xr.Dataset:
    """Calm-water GZ curve to large angles, with free sinkage and trim.

    Deck-edge immersion and bilge emergence follow from the closed section polygons (the deck
    joins each station's last point to the centreline). Arguments as in :func:`gz_in_waves`.

    Parameters
    ----------
    hull : Hull or Ship
        The hull, or a ship whose loading fills in arguments not given (as in
        :func:`gz_in_waves`).
    heel_rad : float or array_like
        Heel angles [rad], ``|φ| < π/2``; positive starboard down.
    kg_m : float, optional
        Centre of gravity above the keel [m] (required unless a Ship supplies it).
    displacement_m3, mass_kg, draft_m : float, optional
        The loading, one of: displaced volume [m³], displacement mass [kg], or the calm
        upright draught at midships [m] (with ``trim_m``) whose volume is kept.
    trim_m : float, optional
        Calm trim [m] (by the stern) with ``draft_m``.
    lcg_m : float, optional
        Longitudinal centre of gravity from AP [m] (default as in :func:`gz_in_waves`).
    lpp_m : float, optional
        Length between perpendiculars [m] (default: the station extent).
    rho : float, optional
        Water density [kg/m³] (default 1025).
    quadrature : {'simpson', 'trapezoid'}, optional
        Integration along x.

    Returns
    -------
    xarray.Dataset
        Over ``heel`` [rad]: ``gz`` [m], ``gm`` (= dGZ/dφ) [m], ``sinkage`` [m], ``trim`` [m],
        centres and waterplane (see :func:`gz_in_waves`).

    Raises
    ------
    EquilibriumError, ValueError
        As :func:`gz_in_waves`.
    """
    return gz_in_waves(hull, kg_m=kg_m, heel_rad=heel_rad, displacement_m3=displacement_m3,
                       mass_kg=mass_kg, draft_m=draft_m, trim_m=trim_m, lcg_m=lcg_m, lpp_m=lpp_m,
                       rho=rho, quadrature=quadrature)


def gm_in_waves(
    hull: Hull | ShipLike, *, crest_x_m: np.ndarray | float, wave_height_m: float, wave_length_m: float | None,
    kg_m: float | None = None, displacement_m3: float | None = None, mass_kg: float | None = None,
    draft_m: float | None = None, trim_m: float | None = None, lcg_m: float | None = None,
    lpp_m: float | None = None, rho: float | None = None, smith: bool | float = False,
    quadrature: str = "simpson",
) -> xr.Dataset:
    """Upright metacentric height in a longitudinal wave for each crest position.

    ``GM = KB + BM - KG`` of the upright hull balanced in sinkage and trim in the wave
    (arguments as in :func:`gz_in_waves`).

    Parameters
    ----------
    hull : Hull or Ship
        The hull, or a ship whose loading fills in arguments not given (as in
        :func:`gz_in_waves`).
    crest_x_m : float or array_like
        Positions of a wave crest from the aft perpendicular [m].
    wave_height_m : float
        Wave height ``H`` [m] (0: calm water).
    wave_length_m : float or None
        Wave length ``λ`` [m] (required when ``H > 0``).
    kg_m : float, optional
        Centre of gravity above the keel [m] (required unless a Ship supplies it).
    displacement_m3, mass_kg, draft_m : float, optional
        The loading, one of: displaced volume [m³], displacement mass [kg], or the calm
        upright draught at midships [m] (with ``trim_m``) whose volume is kept.
    trim_m : float, optional
        Calm trim [m] (by the stern) with ``draft_m``.
    lcg_m : float, optional
        Longitudinal centre of gravity from AP [m] (default as in :func:`gz_in_waves`).
    lpp_m : float, optional
        Length between perpendiculars [m] (default: the station extent).
    rho : float, optional
        Water density [kg/m³] (default 1025).
    smith : bool or float, optional
        Smith correction of the effective wave, as in :func:`gz_in_waves` (a float is the
        depth [m]).
    quadrature : {'simpson', 'trapezoid'}, optional
        Integration along x.

    Returns
    -------
    xarray.Dataset
        Over ``crest_x`` [m]: ``gm`` [m], ``kb`` [m], ``bm`` [m], ``sinkage`` [m], ``trim`` [m],
        ``waterplane_area`` [m²], ... ; attrs ``gm0_m`` the calm-water GM [m].

    Raises
    ------
    EquilibriumError, ValueError
        As :func:`gz_in_waves`.
    """
    ds = gz_in_waves(hull, kg_m=kg_m, heel_rad=0.0, wave_height_m=wave_height_m,
                     wave_length_m=wave_length_m, crest_x_m=crest_x_m, displacement_m3=displacement_m3,
                     mass_kg=mass_kg, draft_m=draft_m, trim_m=trim_m, lcg_m=lcg_m, lpp_m=lpp_m,
                     rho=rho, smith=smith, quadrature=quadrature)
    return ds.drop_vars(["gz", "tcb"])


def immersed_properties(
    hull: Hull, *, draft_m: float, heel_rad: np.ndarray | float = 0.0, trim_m: float = 0.0,
    wave_height_m: float = 0.0, wave_length_m: float | None = None,
    crest_x_m: np.ndarray | float = 0.0, kg_m: float | None = None, lpp_m: float | None = None,
    rho: float = RHO_SEA, quadrature: str = "simpson",
) -> xr.Dataset:
    """Hydrostatics of the hull held at a given position (no balance).

    The mean water plane crosses the centreline plane along ``z = draft_m + trim_m (Lpp/2 -
    x)/Lpp``; the wave ``(H/2) cos(2π (x - x_c)/λ)`` is added along the heeled vertical.

    Parameters
    ----------
    hull : Hull
        The hull (a :class:`rollkit.ship.Ship` is not unpacked here: pass ``ship.hull``).
    draft_m : float
        Height of the mean water plane above the keel at midships, on the centreline [m].
    heel_rad, crest_x_m : float or array_like
        Heel angles [rad] and crest positions [m] (broadcast to a grid).
    trim_m : float, optional
        Trim [m], positive by the stern.
    wave_height_m, wave_length_m : float, optional
        Regular wave [m].
    kg_m : float, optional
        Centre of gravity above the keel [m]; with it, ``gz`` and ``gm`` [m] are returned.
    lpp_m : float, optional
        Length between perpendiculars [m] (default: the station extent).
    rho : float, optional
        Water density [kg/m³].
    quadrature : {'simpson', 'trapezoid'}, optional
        Integration along x.

    Returns
    -------
    xarray.Dataset
        ``volume``, ``mass``, ``lcb``, ``tcb``, ``kb``, ``waterplane_area``, ``lcf``, ``bm``,
        ``bm_l`` (and ``gz``, ``gm``) over ``crest_x`` × ``heel``.
    """
    sec = _sections(hull, quadrature)
    lpp = _lpp(hull, lpp_m)
    heel = _angles(heel_rad)
    crest = _crests(crest_x_m)
    amp, k = _wave(wave_height_m, wave_length_m)
    zeta = amp * np.cos(k * (sec.x[None, :] - crest[:, None]))
    c = np.cos(heel)
    d, t = _finite("draft_m", draft_m), _finite("trim_m", trim_m)
    w0 = np.broadcast_to(d * c, (crest.size, heel.size))
    tau = np.broadcast_to(-t / lpp * c, (crest.size, heel.size))
    props, c, s = _fixed(sec, heel, zeta, w0, tau, lpp / 2)
    values = {k_: props[k_] for k_ in _OUTPUT}
    values["mass"] = rho * props["volume"]
    if kg_m is not None:
        kg = _finite("kg_m", kg_m)
        values["gz"] = -kg * s[None, :] - props["xi_b"]
        values["gm"] = props["bm"] - (kg * c[None, :] - props["v_b"])
    attrs = {"hull": hull.name, "draft_m": d, "trim_m": t, "lpp_m": lpp, "rho_kg_m3": float(rho),
             "wave_height_m": float(wave_height_m), "quadrature": sec.quadrature}
    return _dataset(values, heel, crest, np.ndim(heel_rad) == 0, np.ndim(crest_x_m) == 0, attrs)


def upright_hydrostatics(
    hull: Hull | ShipLike, draft_m: float | None = None, trim_m: float | None = None, kg_m: float | None = None,
    lpp_m: float | None = None, rho: float | None = None, quadrature: str = "simpson",
) -> xr.Dataset:
    """Upright calm-water hydrostatics at a draught and trim.

    Parameters
    ----------
    hull : Hull or Ship
        Hull (a Ship supplies the defaults of the other arguments).
    draft_m : float
        Draught at midships [m].
    trim_m : float, optional
        Trim [m], positive by the stern.
    kg_m : float, optional
        Centre of gravity above the keel [m]; with it ``gm`` and ``gm_l``.
    lpp_m : float, optional
        Length between perpendiculars [m] (default the station extent).
    rho : float, optional
        Water density [kg/m³] (default 1025).
    quadrature : {'simpson', 'trapezoid'}, optional
        Integration along x.

    Returns
    -------
    xarray.Dataset
        Scalars ``volume`` [m³], ``mass`` [kg], ``kb``, ``bm``, ``bm_l``, ``lcb``, ``lcf``
        [m], ``waterplane_area`` [m²], ``waterplane_beam`` [m], ``cb``, ``cm``, ``cwp``
        [-] (on Lpp, the largest waterline beam and ``draft_m``), ``draft``, ``trim``, and
        with ``kg_m`` also ``gm``, ``gm_l``.
    """
    hull, defaults = _unpack(hull)
    draft_m = defaults.get("draft_m") if draft_m is None else draft_m
    if draft_m is None:
        raise ValueError("draft_m is required")
    trim_m = defaults.get("trim_m", 0.0) if trim_m is None else trim_m
    kg_m = defaults.get("kg_m") if kg_m is None else kg_m
    rho = defaults.get("rho", RHO_SEA) if rho is None else rho
    lpp = _lpp(hull, defaults.get("lpp_m") if lpp_m is None else lpp_m)
    d, t = _finite("draft_m", draft_m), _finite("trim_m", trim_m)
    sec = _sections(hull, quadrature)
    if d <= sec.z_min:
        raise ValueError(f"hull {hull.name!r}: draft_m = {d:g} m leaves the hull dry (keel at {sec.z_min:g} m)")
    props, _, _ = _fixed(sec, np.zeros(1), np.zeros((1, sec.x.size)), np.full((1, 1), d),
                         np.full((1, 1), -t / lpp), lpp / 2)
    p = {k_: float(np.asarray(v).ravel()[0]) for k_, v in props.items() if np.ndim(v) == 2}
    area = props["section_area"][0, 0]
    beam_st = props["section_beam"][0, 0]
    beam = float(beam_st.max())
    a_mid = float(np.interp(lpp / 2, sec.x, area))
    vals = {
        "draft": d, "trim": t, "volume": p["volume"], "mass": float(rho) * p["volume"], "kb": p["kb"],
        "bm": p["bm"], "bm_l": p["bm_l"], "lcb": p["lcb"], "lcf": p["lcf"],
        "waterplane_area": p["waterplane_area"], "waterplane_beam": beam,
        "cb": p["volume"] / (lpp * beam * d), "cm": a_mid / (beam * d),
        "cwp": p["waterplane_area"] / (lpp * beam),
    }
    if kg_m is not None:
        kg = _finite("kg_m", kg_m)
        vals["gm"] = p["kb"] + p["bm"] - kg
        vals["gm_l"] = p["kb"] + p["bm_l"] - kg
    attrs = {"hull": hull.name, "lpp_m": lpp, "rho_kg_m3": float(rho), "quadrature": sec.quadrature,
             **({"kg_m": float(kg_m)} if kg_m is not None else {})}
    return _annotate(xr.Dataset({k_: ((), v) for k_, v in vals.items()}, attrs=attrs))
