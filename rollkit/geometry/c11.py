"""A C11-like containership hull reconstructed from the published particulars.

The C11 lines are not public. This module builds a body plan with the features that matter
for parametric roll — a fine, flared bow and a wide, flat stern above the waterline, so that
the waterplane changes strongly between a wave crest and a trough amidships — and tunes it to
the particulars of Turk, Prpić-Oršić & Guedes Soares (Table 1, read in
``../shared/paper/READING.md``): Lpp 262 m, B 40 m, T 12.34 m, D 24.4 m, displacement
76 056 t (binding; it implies C_B ≈ 0.574, not the printed 0.66).

Form (all assumptions, stated in ``data/README.md``):

- Waterline half-breadth ``b(x)``: a parallel midbody between :data:`MIDBODY` (fractions of
  Lpp from AP), a forebody ``1 - u^p_f`` closing to a point at the FP and an afterbody
  ``t + (1 - t)(1 - u^p_a)`` ending in a transom of half-breadth ``t B/2`` at the AP.
- Sections below the waterline: superellipses ``(y/b)^n + ((T - z)/(T - z_b))^n = 1`` from the
  local keel height ``z_b(x)`` (rising towards the transom and, slightly, at the forefoot);
  ``n`` is large amidships (flat bottom, bilge radius ≈ 4.8 m for C_M ≈ 0.98) and falls to
  U/V forms at the ends.
- Above the waterline: flare ``dy/dz = tan θ(x)``, zero amidships, up to :data:`BOW_FLARE_DEG`
  at the bow and :data:`STERN_FLARE_DEG` at the stern, capped at the half-beam, with stern
  overhang stations aft of the AP starting above the waterline (the flat transom) and a raked
  bow above the waterline forward of the FP.
- One shape parameter (the forebody exponent ``p_f``, with ``p_a`` tied to it) is solved so
  that the displacement matches; the midship fullness sets C_M.
"""

from __future__ import annotations


from dataclasses import dataclass

import numpy as np

from rollkit.geometry.hull import Hull

__all__ = ["C11", "C11_FORM", "C11Form", "C11Particulars", "c11_form", "c11_hull", "solve_end_exponent"]


@dataclass(frozen=True)
class C11Particulars:
    """Published particulars of the C11 (Table 1 of the paper; READING.md's reading)."""

    lpp_m: float = 262.0
    beam_m: float = 40.0
    draft_m: float = 12.34
    depth_m: float = 24.4
    displacement_t: float = 76056.0
    cb_printed: float = 0.66
    gm_m: float = 0.993
    t44_s: float = 22.78
    rho_kg_m3: float = 1025.0

    @property
    def volume_m3(self) -> float:
        """Displaced volume implied by the displacement [m³]."""
        return self.displacement_t * 1000.0 / self.rho_kg_m3

    @property
    def cb(self) -> float:
        """Block coefficient implied by the displacement [-]."""
        return self.volume_m3 / (self.lpp_m * self.beam_m * self.draft_m)


C11 = C11Particulars()

#: parallel midbody [fraction of Lpp from AP]
MIDBODY = (0.44, 0.52)
#: transom waterline half-breadth as a fraction of B/2
TRANSOM_WL_FRACTION = 0.45
#: keel height at the AP (transom bottom) as a fraction of T
TRANSOM_KEEL_FRACTION = 0.80
#: start of the keel rise towards the transom [fraction of Lpp from AP]
KEEL_RISE_START = 0.30
#: flare angles above the waterline at the ends [deg]
BOW_FLARE_DEG = 40.0
STERN_FLARE_DEG = 45.0
#: midship superellipse exponent (C_M ≈ 0.98)
N_MIDSHIP = 9.0


@dataclass(frozen=True)
class C11Form:
    """The reconstruction's own choices above and at the turn of the bilge (not published).

    The defaults are the committed C11 (``data/c11``); other values make the variants of the
    sensitivity study (how much of a result is the reconstruction's).

    Attributes
    ----------
    bow_flare_deg, stern_flare_deg : float
        Flare angle of the side above the waterline at the bow and the stern [deg] (zero
        amidships, blended in over the fore- and afterbody).
    n_midship : float
        Superellipse exponent of the midship section: 9 gives a bilge radius ≈ 4.8 m
        (C_M ≈ 0.98); smaller values a rounder bilge.
    """

    bow_flare_deg: float = BOW_FLARE_DEG
    stern_flare_deg: float = STERN_FLARE_DEG
    n_midship: float = N_MIDSHIP

    def __post_init__(self) -> None:
        for name in ("bow_flare_deg", "stern_flare_deg"):
            v = getattr(self, name)
            if not (np.isfinite(v) and 0.0 <= v < 70.0):
                raise ValueError(f"C11Form.{name}: expected an angle in [0, 70) deg, got {v!r}")
        if not (np.isfinite(self.n_midship) and 2.0 < self.n_midship <= 40.0):
            raise ValueError(f"C11Form.n_midship: expected an exponent in (2, 40], got {self.n_midship!r}")


C11_FORM = C11Form()


def _smoothstep(u: np.ndarray) -> np.ndarray:
    u = np.clip(u, 0.0, 1.0)
    return u * u * (3.0 - 2.0 * u)


#: waterline exponents of the fore- and afterbody
PF_WATERLINE = 1.6
PA_WATERLINE = 1.7


def c11_form(x: np.ndarray, n_end: float, p: C11Particulars = C11, form: C11Form = C11_FORM) -> dict[str, np.ndarray]:
    """Waterline half-breadth, keel height, section exponent and flare along the hull.

    Parameters
    ----------
    x : numpy.ndarray
        Positions from AP [m].
    n_end : float
        Superellipse exponent of the end sections (the tuned fullness parameter; 2 = elliptic
        U form, 1 = V form).
    p : C11Particulars, optional
        Particulars.
    form : C11Form, optional
        Flare and bilge (the reconstruction's choices).

    Returns
    -------
    dict
        ``b`` waterline half-breadth [m], ``zb`` keel height [m], ``n`` section exponent,
        ``tan_flare`` flare slope above the waterline, ``deck`` deck height [m].
    """
    L, half, T = p.lpp_m, p.beam_m / 2, p.draft_m
    xi = np.asarray(x, float) / L
    xa, xf = MIDBODY
    b = np.ones_like(xi)
    fwd = xi > xf
    u = np.clip((xi[fwd] - xf) / (1.0 - xf), 0.0, 1.0)
    b[fwd] = 1.0 - u**PF_WATERLINE
    aft = xi < xa
    u = np.clip((xa - xi[aft]) / xa, 0.0, 1.0)
    t = TRANSOM_WL_FRACTION
    b[aft] = t + (1.0 - t) * (1.0 - u**PA_WATERLINE)
    b = np.clip(b, 0.0, 1.0) * half
    # keel rise aft (run to the transom) and a little at the forefoot
    zb = np.zeros_like(xi)
    run = xi < KEEL_RISE_START
    zb[run] = TRANSOM_KEEL_FRACTION * T * ((KEEL_RISE_START - xi[run]) / KEEL_RISE_START) ** 1.6
    foot = xi > 0.97
    zb[foot] = 0.25 * T * ((xi[foot] - 0.97) / 0.03) ** 2
    # section exponent: flat-bottomed amidships, fining to n_end at both ends
    w_mid = _smoothstep((xi - 0.12) / (xa - 0.12)) * _smoothstep((0.88 - xi) / (0.88 - xf))
    n = n_end + (form.n_midship - n_end) * w_mid
    # flare above the waterline
    bow = _smoothstep((xi - xf) / (1.0 - xf))
    stern = _smoothstep((xa - xi) / xa)
    tan_flare = np.tan(np.radians(form.bow_flare_deg)) * bow + np.tan(np.radians(form.stern_flare_deg)) * stern
    deck = np.full_like(xi, p.depth_m) + 2.0 * _smoothstep((xi - 0.85) / 0.15)  # sheer forward
    return {"b": b, "zb": zb, "n": n, "tan_flare": tan_flare, "deck": deck}


def _station(x: float, f: dict[str, float], T: float, half: float, n_below: int, n_above: int):
    """Points of one station: superellipse below the waterline, flared side above."""
    b, zb, n, tf, deck = f["b"], f["zb"], f["n"], f["tan_flare"], f["deck"]
    ys, zs = [], []
    if b > 1e-6 and zb < T - 1e-6:
        # parametric superellipse (y/b)^n + ((T - z)/(T - zb))^n = 1: points spread along the
        # curve, dense at the bilge
        th = np.linspace(0.0, np.pi / 2, n_below)
        yy = b * np.sin(th) ** (2.0 / n)
        zz = T - (T - zb) * np.cos(th) ** (2.0 / n)
        ys += list(yy)
        zs += list(zz)
        z0, y0 = T, b
    else:
        z0, y0 = max(zb, T), max(b, 0.0)
        ys.append(y0)
        zs.append(z0)
    za = np.linspace(z0, deck, n_above + 1)[1:]
    ya = np.minimum(y0 + (za - z0) * tf, half)
    ys += list(ya)
    zs += list(za)
    return np.array(ys), np.array(zs)


def c11_hull(
    n_end: float | None = None, n_stations: int = 41, n_below: int = 24, n_above: int = 6,
    p: C11Particulars = C11, form: C11Form = C11_FORM,
) -> Hull:
    """Build the reconstructed C11 hull.

    Parameters
    ----------
    n_end : float, optional
        End-section exponent; by default solved so that the hull displaces ``p.displacement_t``
        at ``p.draft_m`` (even keel).
    n_stations : int, optional
        Stations between the AP and the FP (two overhang stations aft and one forward are
        added above the waterline).
    n_below, n_above : int, optional
        Points per station below and above the design waterline.
    p : C11Particulars, optional
        Particulars to match.
    form : C11Form, optional
        Flare and bilge (default: the committed C11).

    Returns
    -------
    Hull
        Offsets of the reconstructed hull (x from the AP, z from the keel) [m].
    """
    if n_end is None:
        n_end = solve_end_exponent(p, n_stations, n_below, n_above, form)
    L, T, half = p.lpp_m, p.draft_m, p.beam_m / 2
    xs = np.linspace(0.0, L, n_stations)
    f = c11_form(xs, n_end, p, form)
    stations = []
    for i, x in enumerate(xs):
        fi = {k: float(v[i]) for k, v in f.items()}
        y, z = _station(x, fi, T, half, n_below, n_above)
        if i == n_stations - 1:  # the stem at the FP: a line on the centreline below the waterline
            y = np.where(z <= T + 1e-9, 0.0, y)
        stations.append((x, y, z))
    # stern overhang: the flat transom above the waterline
    f0 = {k: float(v[0]) for k, v in f.items()}
    for dx, lift in ((-4.0, 1.0), (-8.0, 2.5)):
        z0 = T + lift
        y0 = min(f0["b"] + lift * f0["tan_flare"], half) * (1.0 - 0.02 * abs(dx))
        za = np.linspace(z0, f0["deck"], n_above + 1)
        ya = np.minimum(y0 + (za - z0) * f0["tan_flare"], half * (1.0 - 0.02 * abs(dx)))
        stations.append((dx, np.concatenate([[y0], ya[1:]]), np.concatenate([[z0], za[1:]])))
    # raked, flared bow forward of the FP
    fL = {k: float(v[-1]) for k, v in f.items()}
    for dx, lift in ((5.0, 3.0),):
        z0 = T + lift
        za = np.linspace(z0, fL["deck"], n_above + 1)
        ya = (za - z0) * fL["tan_flare"] * 0.6
        stations.append((L + dx, ya, za))
    return Hull.from_stations("C11 (reconstructed)", stations)


def _volume(hull: Hull, draft_m: float, lpp_m: float) -> float:
    s = hull.wetted_sections(draft_m, 0.0, lpp_m)
    return float(np.sum(s.weights() * s.area))


def solve_end_exponent(
    p: C11Particulars = C11, n_stations: int = 41, n_below: int = 24, n_above: int = 6,
    form: C11Form = C11_FORM,
) -> float:
    """The end-section exponent whose hull displaces ``p.displacement_t`` at ``p.draft_m``.

    Parameters
    ----------
    p : C11Particulars, optional
        Particulars to match.
    n_stations, n_below, n_above : int, optional
        Hull resolution, as in :func:`c11_hull`.
    form : C11Form, optional
        Flare and bilge.

    Returns
    -------
    float
        End-section exponent ``n_end`` [-].

    Raises
    ------
    ValueError
        If the form family cannot reach the displacement.
    """
    from scipy.optimize import brentq

    target = p.volume_m3

    def err(n_end: float) -> float:
        return _volume(c11_hull(n_end, n_stations, n_below, n_above, p, form), p.draft_m, p.lpp_m) - target

    lo, hi = 0.5, 6.0
    if err(lo) * err(hi) > 0:
        raise ValueError(
            f"the C11 form family cannot displace {p.displacement_t:g} t at T = {p.draft_m:g} m "
            f"(C_B {p.cb:.3f}); volumes span {err(lo) + target:.0f}..{err(hi) + target:.0f} m³"
        )
    return float(brentq(err, lo, hi, xtol=1e-6))






