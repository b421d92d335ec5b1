"""Frank's close-fit pulsating-source method for 2-D sections in deep water.

Frank, W. (1967), *Oscillation of cylinders in or below the free surface of deep fluids*,
NSRDC report 2375. The wetted contour of a port/starboard symmetric section is divided into
straight panels carrying constant-strength pulsating sources; the strengths follow from the
body boundary condition at the panel midpoints; the potentials there give the added mass and
damping (conventions: :class:`rollkit.hydrodynamics.strip.Section2D`).

Green function
--------------
With ``K = ω²/g``, field point ``P = y + i z``, source ``Q = η + i ζ`` (fluid ``z, ζ < 0``),
``X = y - η``, ``Y = z + ζ`` and time dependence ``e^{-iωt}`` (the deep-water pulsating
source of Wehausen & Laitone 1960, §13, written in this frame)::

    G(P, Q) = ln r - ln r' - 2 PV∫_0^∞ e^{kY} cos(kX) / (k - K) dk - 2πi e^{KY} cos(KX),

``r = |P - Q|``, ``r' = |P - conj(Q)|``. It satisfies ``G_z = K G`` on ``z = 0`` and behaves as
``-2πi e^{KY} e^{iK|X|}`` far away (outgoing waves). The principal-value integral is
``Re F(u)`` with ``u = K (Y - iX) = -iK (P - conj Q)`` and

    F(u) = e^u [E1(u) + iπ sgn(Im u)],

``E1`` the complex exponential integral (``scipy.special.exp1``); the bracket is analytic in
``Re u < 0`` (the jump of E1 across the negative real axis is cancelled). Over a straight
panel the integrals are exact: ``d/du [e^u Ẽ(u) + ln u] = F(u)`` (since ``E1' = -e^{-u}/u``)
and ``∫ ln w dw = w ln w - w`` (Frank 1967 integrates over the panels in closed form too,
in real notation). The PV form above is checked against quadrature in the tests. The normal derivative of the self panel's ``ln r`` part is ``π`` (the source layer's
jump), so the integral equation for the source strengths σ (per unit length) is

    π σ_i + Σ_j σ_j ∂/∂n_i ∫_j G ds = n_k,i,

solved for the symmetric (heave) and antisymmetric (sway, roll) halves separately by adding
or subtracting the mirrored panels' influence.

Irregular frequencies
---------------------
A source distribution fails where the interior Dirichlet problem (``φ = 0`` on the hull, free
surface condition on the interior waterplane) has an eigenvalue (John 1950; Frank 1967,
section on irregular frequencies). For a rectangle of beam B and draught T the first are
``K B = π coth(π T / B)`` (symmetric) and ``K B = 2π coth(2π T / B)`` (antisymmetric);
:func:`irregular_wavenumbers` uses the rectangle of the same beam and area. Treatments
(``irregular=``):

``"lid"`` (default)
    Extended boundary: constant sources also on panels of the interior waterplane
    (``z = 0, |y| < B/2``) and there the extra condition ``∂φ/∂z = 0`` just below the lid,
    which in terms of the unknowns is ``K φ - 2π σ_lid = 0`` since ``(∂z - K) G`` vanishes on
    ``z = 0`` except at the source (a ``2 ln r`` singularity there). With zero body velocity
    the exterior potential vanishes, so the interior one has ``φ = 0`` on the hull and
    ``∂φ/∂z = 0`` on the lid, hence vanishes too, and all source strengths are zero: the
    system is uniquely solvable at every frequency (the idea of the extended integral
    equations of Ohmatsu 1975 and Lee, Newman & Zhu 1996, here with a Neumann lid condition,
    which unlike ``φ = 0`` is compatible with the hull potential at the waterline corner).
    Away from irregular frequencies the results equal those without the lid (tests).
``"flag"``
    Plain Frank method; frequencies within ±6 % of the estimate or where the smallest
    singular value of the system matrix dips below a quarter of its median over the
    frequencies are flagged in ``Section2D.irregular``.
``"interpolate"``
    As ``"flag"``, then flagged frequencies are replaced by linear interpolation in ω between
    unflagged neighbours of the same section.

Accuracy and cost
-----------------
Constant panels with midpoint collocation converge at first order in 1/N (the polygon's
corners): 32 panels per half section give ~1-1.5 % on added mass and damping, 64 panels
half that; :func:`frank_contours` with two panel counts allows Richardson extrapolation. The
entire function ``e^u (E1(u) + ln u)`` is evaluated from a table of Taylor expansions (built
once from ``scipy.special.exp1``), the rest is vectorised over sections, frequencies and
panels: 25 sections x 40 frequencies take about 1 s of CPU with 32 panels and the lid. With
numba the system matrices are assembled instead by one compiled loop per panel set
(:func:`_assemble_set_py`, the same operations in the same order, NumPy's rounding of complex
products and quotients included: the same numbers to the last bit), the sections split among
threads; ``ROLLKIT_NO_NUMBA=1`` or ``frank._FAST = False`` selects the NumPy reference.
"""

from __future__ import annotations

import os
import warnings
from concurrent.futures import ThreadPoolExecutor
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike
from scipy.special import exp1

from rollkit import RollkitWarning
from rollkit.hydrodynamics.strip.section import Section2D

if TYPE_CHECKING:  # pragma: no cover
    from rollkit.geometry.hull import WettedSections

__all__ = ["frank_coefficients", "frank_contours", "resample_contour", "irregular_wavenumbers",
           "section_properties"]

#: relative half-width of the band around an estimated irregular wavenumber that is flagged
IRREGULAR_BAND = 0.06
#: a smallest singular value below this fraction of the section's median (over frequency) flags
IRREGULAR_SV_RATIO = 0.25
_ASYMPTOTIC_U = 40.0  # |u| above which e^u E1(u) is taken from its asymptotic series


# --------------------------------------------------------------------------------------------
# geometry
# --------------------------------------------------------------------------------------------
def section_properties(y: np.ndarray, z: np.ndarray) -> tuple[float, float, float]:
    """Beam [m], draught [m] and immersed area [m²] of one half contour (keel -> waterline).

    Parameters
    ----------
    y, z : numpy.ndarray
        Half-breadths [m] and heights above the waterline [m] (``z <= 0``) of the port half
        contour, keel on the centreline -> waterline.

    Returns
    -------
    beam, draft, area : float
        Waterline beam [m], draught [m] and immersed area of the full section [m²].
    """
    y = np.asarray(y, float)
    z = np.asarray(z, float)
    beam = 2.0 * float(y[-1])
    draft = float(-z.min())
    # area of the half section below z = 0 by the shoelace formula of the closed polygon
    yc = np.concatenate([[0.0], y, [0.0]])
    zc = np.concatenate([[z[0]], z, [0.0]])
    half = 0.5 * abs(np.sum(yc * np.roll(zc, -1) - np.roll(yc, -1) * zc))
    return beam, draft, 2.0 * half


def resample_contour(y: np.ndarray, z: np.ndarray, n_panels: int = 32,
                     corner_deg: float = 30.0) -> np.ndarray:
    """Panel nodes on a half contour, returned as complex ``y + i z`` of shape ``(n_panels+1,)``.

    Vertices where the contour turns by more than ``corner_deg`` (a bilge corner, a chine) are
    kept as nodes; between them the panels follow a cosine spacing in arc length, dense at
    both ends of each smooth piece (keel, corners, waterline).

    Parameters
    ----------
    y, z : numpy.ndarray
        Real contour points [m], keel on the centreline -> waterline, no padding.
    n_panels : int
        Number of panels on the half contour.
    corner_deg : float
        Turning angle [deg] above which a vertex is kept as a node.

    Returns
    -------
    numpy.ndarray of complex
        Panel nodes ``y + i z`` [m], shape ``(n_panels + 1,)``.
    """
    p = np.asarray(y, float) + 1j * np.asarray(z, float)
    keep = np.concatenate([[True], np.abs(np.diff(p)) > 1e-12 * max(1.0, np.abs(p).max())])
    p = p[keep]
    if p.size < 2:
        raise ValueError("resample_contour: the contour has fewer than two distinct points")
    seg = np.diff(p)
    s = np.concatenate([[0.0], np.cumsum(np.abs(seg))])
    turn = np.abs(np.angle(seg[1:] / seg[:-1])) if seg.size > 1 else np.zeros(0)
    corners = np.concatenate([[0], 1 + np.flatnonzero(turn > np.radians(corner_deg)), [p.size - 1]])
    corners = np.unique(corners)
    pieces = np.diff(s[corners])
    n_piece = len(pieces)
    if n_panels < n_piece:
        raise ValueError(f"resample_contour: n_panels={n_panels} is fewer than the {n_piece} "
                         "smooth pieces of the contour")
    # panels per piece proportional to its length, at least one each (largest remainder)
    share = pieces / pieces.sum() * n_panels
    count = np.maximum(1, np.floor(share).astype(int))
    while count.sum() < n_panels:
        count[np.argmax(share - count)] += 1
    while count.sum() > n_panels:
        idx = np.flatnonzero(count > 1)
        count[idx[np.argmin((share - count)[idx])]] -= 1
    s_nodes = [np.array([s[corners[0]]])]
    for k in range(n_piece):
        t = 0.5 * (1.0 - np.cos(np.pi * np.arange(1, count[k] + 1) / count[k]))
        s_nodes.append(s[corners[k]] + t * pieces[k])
    s_nodes = np.concatenate(s_nodes)
    nodes = np.interp(s_nodes, s, p.real) + 1j * np.interp(s_nodes, s, p.imag)
    nodes[0], nodes[-1] = p[0], p[-1]
    return nodes


def irregular_wavenumbers(beam: np.ndarray, area: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """First irregular wavenumbers ``K = ω²/g`` [1/m] (symmetric, antisymmetric) of a section.

    Estimated from the rectangle of the same beam B and area (draught ``T = area/B``): the
    interior Dirichlet eigenfunctions ``sin(nπ (y + B/2)/B) sinh(nπ (z + T)/B)`` satisfy the
    free-surface condition for ``K = (nπ/B) coth(nπ T/B)``; n = 1 is symmetric, n = 2
    antisymmetric (John 1950).

    Parameters
    ----------
    beam : numpy.ndarray
        Waterline beam B [m].
    area : numpy.ndarray
        Immersed section area [m²].

    Returns
    -------
    k_sym, k_anti : numpy.ndarray
        First symmetric and antisymmetric irregular wavenumbers [1/m].
    """
    beam = np.asarray(beam, float)
    t = np.asarray(area, float) / np.maximum(beam, 1e-300)
    k1 = np.pi / beam
    k2 = 2.0 * np.pi / beam
    return k1 / np.tanh(k1 * t), k2 / np.tanh(k2 * t)


# --------------------------------------------------------------------------------------------
# Green-function panel integrals (all vectorised; P broadcasts against the node arrays)
# --------------------------------------------------------------------------------------------
def _h(w: np.ndarray) -> np.ndarray:
    """Re(w ln w - w), with the limit 0 at w = 0."""
    aw = np.abs(w)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = w.real * np.log(np.where(aw > 0, aw, 1.0)) - w.imag * np.angle(w) - w.real
    return out


def _log_panel(P: np.ndarray, A: np.ndarray, B: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Panel integral of ln|P - Q| over the segment A -> B and its complex P-derivative.

    Returns ``(pot, der)``: ``pot = ∫ ln|P-Q| ds``, ``der = ∫ ds/(P-Q)`` such that the
    gradient of ``pot`` is ``(Re der, -Im der)``. ``der`` is meaningless when P lies on the
    segment (the self panel is handled by the caller).
    """
    d = B - A
    L = np.abs(d)
    e = d / L
    w1 = np.conj(e) * (P - A)
    w2 = w1 - L
    pot = _h(w1) - _h(w2)
    der = np.conj(e) * np.log((P - A) / (P - B))
    return pot, der


def _asymptotic_expE1(v: np.ndarray) -> np.ndarray:
    """``e^v E1(v)`` from its asymptotic series (Abramowitz & Stegun 5.1.51), ``|v| >= 40``."""
    term = 1.0 / v
    series = term.copy()
    for n in range(1, 18):
        term = -term * n / v
        series = series + term
    return series


_TABLE_SPAN = 41     # table centres cover -41 <= Re c <= 0, 0 <= Im c <= 41 (unit grid)
_TABLE_ORDER = 11    # Taylor order; truncation error ~1e-10 for |u - c| <= 0.71 (measured)


@lru_cache(maxsize=1)
def _entire_table() -> np.ndarray:
    """Taylor coefficients of the entire function ``E(u) = e^u (E1(u) + ln u)``.

    ``E = e^u (Ein(u) - γ)`` is entire (Abramowitz & Stegun 5.1.11), real on the real axis
    (``E(conj u) = conj E(u)``) and bounded in ``Re u <= 0``. Centres ``c`` on a unit grid;
    coefficients by the discrete Cauchy integral on a circle of radius 1.5 (32 points,
    offset by half a step so that none falls on the real axis, where the cuts of E1 and ln
    cancel only analytically). Shape ``(order+1, n_centres)``. Absolute error of the
    evaluation ~1e-10 (order 11), checked against ``scipy.special.exp1`` in the tests.
    """
    re = np.arange(-_TABLE_SPAN, 1)
    im = np.arange(0, _TABLE_SPAN + 1)
    c = (re[:, None] + 1j * im[None, :]).ravel()
    m, r = 32, 1.5
    theta = 2.0 * np.pi * (np.arange(m) + 0.5) / m
    s = c[:, None] + r * np.exp(1j * theta)[None, :]
    E = np.exp(s) * (exp1(s) + np.log(s))
    k = np.arange(_TABLE_ORDER + 1)
    # a_k = (1/m) Σ_j E(c + r e^{iθ_j}) e^{-ikθ_j} / r^k
    coef = np.fft.fft(E, axis=-1)[:, k] / m * np.exp(-1j * k * np.pi / m) / r**k
    return np.ascontiguousarray(coef.T)


@lru_cache(maxsize=1)
def _entire_table_by_centre() -> np.ndarray:
    """:func:`_entire_table` transposed, ``(n_centres, order+1)``: the compiled assembly reads the
    coefficients of one centre from one row (3 cache lines instead of 12)."""
    return np.ascontiguousarray(_entire_table().T)


def _entire_E(u: np.ndarray) -> np.ndarray:
    """``E(u) = e^u (E1(u) + ln u)`` for ``-40.5 <= Re u <= 0``, ``|Im u| <= 40.5``."""
    coef = _entire_table()
    v = u.real + 1j * np.abs(u.imag)
    cr = np.rint(v.real)
    ci = np.rint(v.imag)
    idx = (cr + _TABLE_SPAN).astype(np.intp) * (_TABLE_SPAN + 1) + ci.astype(np.intp)
    t = v - (cr + 1j * ci)
    acc = coef[_TABLE_ORDER][idx]
    for k in range(_TABLE_ORDER - 1, -1, -1):
        acc *= t
        acc += coef[k][idx]
    return np.where(u.imag < 0, np.conj(acc), acc)


def _wave_parts(u: np.ndarray, eu: np.ndarray, lm: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``F(u) = e^u [E1(u) + iπ sgn Im u]`` and an antiderivative ``Ψ`` (``dΨ/du = F``).

    Takes ``eu = e^u`` and ``lm = ln(-u)`` (computed by the caller in factorised form).
    With the entire ``E(u) = e^u (E1(u) + ln u)``: ``F = E - e^u ln(-u)`` and
    ``Ψ = F + ln(-u)`` (``d/du [e^u E1(u)] = e^u E1(u) - 1/u``); ``-u`` lies in the right
    half-plane, so the principal logarithm has no cut in the domain ``Re u < 0``. For
    ``|u| >= 40`` the asymptotic series of ``e^u E1(u)`` is used instead.
    """
    big = np.abs(u) >= _ASYMPTOTIC_U
    if not big.any():
        F = _entire_E(u) - eu * lm
    else:
        F = np.empty_like(u)
        small = ~big
        F[small] = _entire_E(u[small]) - eu[small] * lm[small]
        ub = u[big]
        vb = ub.real + 1j * np.abs(ub.imag)
        a = _asymptotic_expE1(vb)
        a = np.where(ub.imag < 0, np.conj(a), a)
        F[big] = a + 1j * np.pi * np.where(ub.imag < 0, -1.0, 1.0) * eu[big]
    return F, F + lm


def _static_influence(P: np.ndarray, nodes: np.ndarray, nc: np.ndarray,
                      self_panel: bool) -> tuple[np.ndarray, np.ndarray]:
    """The frequency-independent (Rankine) part of :func:`_influence`: ``ln r - ln r'``.

    Parameters
    ----------
    P : (n_s, n_p) field points (complex); nodes : (n_s, N+1) panel nodes (complex);
    nc : (n_s, n_p) normals ``n_y + i n_z`` at P.
    self_panel : the panels are the ones the first N points P lie on (diagonal = π).

    Returns
    -------
    pot, dn : (n_s, n_p, N) float, ``[..., i, j]`` = panel j at point i.
    """
    Pi = P[:, :, None]                     # (n_s, n_p, 1)
    A = nodes[:, None, :-1]                # (n_s, 1, N)
    B = nodes[:, None, 1:]
    lp, ld = _log_panel(Pi, A, B)
    ip, idr = _log_panel(Pi, np.conj(A), np.conj(B))
    n_i = nc[:, :, None]
    dn_log = np.real(n_i * ld)
    if self_panel:
        idx = np.arange(nodes.shape[1] - 1)  # field points start with the panels' midpoints
        dn_log[:, idx, idx] = np.pi
    dn_static = dn_log - np.real(n_i * idr)            # (n_s, n_p, N)
    pot_static = lp - ip
    return pot_static, dn_static


def _influence(P: np.ndarray, nodes: np.ndarray, K: np.ndarray, nc: np.ndarray,
               self_panel: bool) -> tuple[np.ndarray, np.ndarray]:
    """Potential and normal derivative at P of unit-strength source panels.

    Parameters
    ----------
    P : (n_s, N) field points (complex); nodes : (n_s, N+1) panel nodes (complex);
    K : (n_w,) wavenumbers; nc : (n_s, N) normals ``n_y + i n_z`` at P.
    self_panel : the panels are the ones P lie on (diagonal = self influence).

    Returns
    -------
    pot, dn : (n_s, n_w, N, N) complex, ``[..., i, j]`` = panel j at point i.
    """
    Pi = P[:, :, None]                     # (n_s, N, 1)
    A = nodes[:, None, :-1]                # (n_s, 1, N)
    B = nodes[:, None, 1:]
    e = (B - A) / np.abs(B - A)
    n_i = nc[:, :, None]
    pot_static, dn_static = _static_influence(P, nodes, nc, self_panel)
    # wave part, per frequency: u at the nodes, u = -iK (P - conj Q)
    Kb = K[None, :, None, None]
    w = 1j * (Pi - np.conj(nodes)[:, None, :])                          # (n_s, N, N+1), Re w > 0
    un = -Kb * w[:, None]                                               # (n_s, n_w, N, N+1)
    # e^u and ln(-u) factorise: e^u = e^{-iKP} e^{iK conj Q}, ln(-u) = ln K + ln w
    eu = (np.exp(-1j * Kb[..., 0] * P[:, None, :])[..., None]
          * np.exp(1j * Kb[..., 0] * np.conj(nodes)[:, None, :])[:, :, None, :])
    lm = np.log(K)[None, :, None, None] + np.log(w)[:, None]
    F, Psi = _wave_parts(un, eu, lm)
    e4 = e[:, None]                                                     # (n_s, 1, 1, N)
    fac = -1j * e4 / Kb
    pot_F = np.real(fac * (Psi[..., 1:] - Psi[..., :-1]))
    pot_E = np.real(fac * (eu[..., 1:] - eu[..., :-1]))
    der_F = -e4 * (F[..., 1:] - F[..., :-1])
    der_E = -e4 * (eu[..., 1:] - eu[..., :-1])
    n4 = n_i[:, None]
    pot = pot_static[:, None] - 2.0 * pot_F - 2j * np.pi * pot_E
    dn = dn_static[:, None] - 2.0 * np.real(n4 * der_F) - 2j * np.pi * np.real(n4 * der_E)
    return pot, dn


# --------------------------------------------------------------------------------------------
# fast assembly: the wave part of the influence coefficients in one compiled loop (numba)
# --------------------------------------------------------------------------------------------
# :func:`_influence` evaluates the entire function E(u) on (sections x frequencies x points x
# nodes) temporaries, twelve gathers of the Taylor table each: ~3/4 of a dense C11 grid's time.
# :func:`_assemble_set_py` does the same arithmetic per element, in the same order (the same
# table, the same Horner scheme, the same asymptotic series), and writes the symmetric and
# antisymmetric system matrices directly; it agrees with the NumPy reference to rounding
# (tests/test_strip_fast.py). ``ROLLKIT_NO_NUMBA=1`` (or no numba) keeps the NumPy assembly.

def _cmul(a: complex, b: complex) -> complex:
    """``a * b`` as NumPy's complex product (replaced by the FMA form where NumPy uses it)."""
    return complex(a.real * b.real - a.imag * b.imag, a.real * b.imag + a.imag * b.real)


def _fma(a: float, b: float, c: float) -> float:
    """``a * b + c``, the real part of :func:`_cmul` (fused where NumPy's product is)."""
    return a * b + c


def _cdiv(a: complex, b: complex) -> complex:
    """``a / b`` as NumPy's complex quotient (Smith's algorithm, by the reciprocal)."""
    ar, ai, br, bi = a.real, a.imag, b.real, b.imag
    if abs(br) >= abs(bi):
        rat = bi / br
        scl = 1.0 / (br + bi * rat)
        return complex((ar + ai * rat) * scl, (ai - ar * rat) * scl)
    rat = br / bi
    scl = 1.0 / (bi + br * rat)
    return complex((ar * rat + ai) * scl, (ai * rat - ar) * scl)


def _cdiv_pre(a: complex, rat: float, scl: float, wide: bool) -> complex:
    """:func:`_cdiv` by a ``b`` given by its ``rat``, ``scl`` and branch (``|Re b| >= |Im b|``)."""
    if wide:
        return complex((a.real + a.imag * rat) * scl, (a.imag - a.real * rat) * scl)
    return complex((a.real * rat + a.imag) * scl, (a.imag * rat - a.real) * scl)


def _numpy_fma_product() -> bool:
    """Whether NumPy's complex product rounds as ``fma(ar, br, -ai bi)`` (SIMD loops with FMA)."""
    from fractions import Fraction

    rng = np.random.default_rng(1)
    a = rng.normal(size=64) + 1j * rng.normal(size=64)
    b = rng.normal(size=64) + 1j * rng.normal(size=64)
    got = a * b
    fused = [float(Fraction(x.real) * Fraction(y.real) - Fraction(x.imag * y.imag)) for x, y in zip(a, b)]
    plain = [x.real * y.real - x.imag * y.imag for x, y in zip(a, b)]
    return bool(fused != plain and [float(v) for v in got.real] == fused)


def _assemble_set_py(K: np.ndarray, P: np.ndarray, nc: np.ndarray, Qc: np.ndarray, w: np.ndarray,
                     logw: np.ndarray, e: np.ndarray, ps: np.ndarray, dsn: np.ndarray,
                     coef: np.ndarray, span: int, n_body: int, col0: int, lid_eye: bool,
                     A_s: np.ndarray, A_a: np.ndarray, G_s: np.ndarray, G_a: np.ndarray) -> None:
    """Columns ``col0 : col0 + n_pan`` of the system matrices for one set of source panels.

    Loop form of :func:`_influence` for a panel set and its mirror image (``h = 0`` direct,
    ``h = 1`` mirrored), combined as in :func:`_solve_chunk` (sum: symmetric, difference:
    antisymmetric). Rows ``i < n_body`` (body midpoints) get the normal derivative in ``A_*``
    and the potential in ``G_*``; rows ``i >= n_body`` (lid midpoints) get ``K φ`` in ``A_*``,
    less ``2π`` on the diagonal of the lid's own panels (``lid_eye``).

    Parameters
    ----------
    K : (n_w,) wavenumbers [1/m]; P, nc : (n_s, M) field points and their normals (complex);
    Qc : (2, n_s, nn) conjugated nodes; w, logw : (2, n_s, M, nn) ``i (P - conj Q)`` and its
    logarithm; e : (2, n_s, nn-1) panel unit tangents; ps, dsn : (2, n_s, M, nn-1) Rankine
    potential and normal derivative (:func:`_static_influence`); coef, span : the Taylor
    table by centre (:func:`_entire_table_by_centre`, (n_centres, order+1)) and :data:`_TABLE_SPAN`; A_s, A_a : (n_s, n_w, M, M) and
    G_s, G_a : (n_s, n_w, n_body, M) complex outputs (written in place).
    """
    n_s, M = P.shape
    n_w = K.size
    nn = Qc.shape[2]
    n_pan = nn - 1
    order = coef.shape[1] - 1
    two_pi = 2.0 * np.pi
    eQ = np.empty((2, nn), np.complex128)
    F = np.empty((2, nn), np.complex128)
    Psi = np.empty((2, nn), np.complex128)
    eu = np.empty((2, nn), np.complex128)
    pot = np.empty((2, n_pan), np.complex128)
    dn = np.empty((2, n_pan), np.complex128)
    facs = np.empty((2, n_pan), np.complex128)
    acc = np.empty(2 * nn, np.complex128)
    term = np.empty(2 * nn, np.complex128)
    lms = np.empty(2 * nn, np.complex128)
    rat = np.empty(2 * nn)
    scl = np.empty(2 * nn)
    wide = np.empty(2 * nn, np.bool_)
    neg = np.empty(2 * nn, np.bool_)
    accr = np.empty(2 * nn)
    acci = np.empty(2 * nn)
    ttr = np.empty(2 * nn)
    tti = np.empty(2 * nn)
    idx = np.empty(2 * nn, np.intp)
    small = np.empty(2 * nn, np.intp)
    big = np.empty(2 * nn, np.intp)
    for s in range(n_s):
        for iw in range(n_w):
            k = K[iw]
            lk = np.log(k)
            for h in range(2):
                for q in range(nn):
                    c = Qc[h, s, q]
                    eQ[h, q] = np.exp(complex(-k * c.imag, k * c.real))     # e^{iK conj Q}
            for h in range(2):
                for j in range(n_pan):
                    ej = e[h, s, j]
                    facs[h, j] = _cdiv(complex(ej.imag, -ej.real), complex(k, 0.0))   # -i e / K
            for i in range(M):
                p = P[s, i]
                eP = np.exp(complex(k * p.imag, -k * p.real))                 # e^{-iKP}
                nci = nc[s, i]
                # the 2 nn values of F: classified, then the Taylor (Horner) and the asymptotic
                # recursions run across the elements (independent chains) rather than one by one
                n_sm = 0
                n_bg = 0
                for h in range(2):
                    for q in range(nn):
                        m = h * nn + q
                        wv = w[h, s, i, q]
                        u = complex(-k * wv.real, -k * wv.imag)
                        eu[h, q] = _cmul(eP, eQ[h, q])
                        lg = logw[h, s, i, q]
                        lms[m] = complex(lk + lg.real, lg.imag)               # ln(-u)
                        neg[m] = u.imag < 0
                        r2 = u.real * u.real + u.imag * u.imag
                        if r2 > 1600.5 or (r2 > 1599.5 and abs(u) >= 40.0):  # |u| >= _ASYMPTOTIC_U
                            vr = u.real
                            vi = abs(u.imag)
                            # Smith's quotient by v = vr + i vi, its two divisions done once
                            if abs(vr) >= abs(vi):
                                r_ = vi / vr
                                wide[m] = True
                                rat[m] = r_
                                scl[m] = 1.0 / (vr + vi * r_)
                            else:
                                r_ = vr / vi
                                wide[m] = False
                                rat[m] = r_
                                scl[m] = 1.0 / (vi + vr * r_)
                            term[m] = _cdiv_pre(complex(1.0, 0.0), rat[m], scl[m], wide[m])
                            acc[m] = term[m]
                            big[n_bg] = m
                            n_bg += 1
                        else:
                            vr = u.real
                            vi = abs(u.imag)
                            cr = np.rint(vr)
                            ci = np.rint(vi)
                            ix = int(cr + span) * (span + 1) + int(ci)
                            idx[n_sm] = ix
                            ttr[n_sm] = vr - cr
                            tti[n_sm] = vi - ci
                            small[n_sm] = m
                            n_sm += 1
                # acc = acc t + c_k, _cmul's product written out (the same rounding), four
                # elements at a time: four independent chains hide the latency of the products
                # and of the table's loads (one centre's coefficients are contiguous)
                a = 0
                while a + 4 <= n_sm:
                    i0, i1, i2, i3 = idx[a], idx[a + 1], idx[a + 2], idx[a + 3]
                    t0r, t0i, t1r, t1i = ttr[a], tti[a], ttr[a + 1], tti[a + 1]
                    t2r, t2i, t3r, t3i = ttr[a + 2], tti[a + 2], ttr[a + 3], tti[a + 3]
                    c0, c1, c2, c3 = coef[i0, order], coef[i1, order], coef[i2, order], coef[i3, order]
                    a0r, a0i, a1r, a1i = c0.real, c0.imag, c1.real, c1.imag
                    a2r, a2i, a3r, a3i = c2.real, c2.imag, c3.real, c3.imag
                    for kk in range(order - 1, -1, -1):
                        c0, c1, c2, c3 = coef[i0, kk], coef[i1, kk], coef[i2, kk], coef[i3, kk]
                        a0r, a0i = _fma(a0r, t0r, -(a0i * t0i)) + c0.real, _fma(a0r, t0i, a0i * t0r) + c0.imag
                        a1r, a1i = _fma(a1r, t1r, -(a1i * t1i)) + c1.real, _fma(a1r, t1i, a1i * t1r) + c1.imag
                        a2r, a2i = _fma(a2r, t2r, -(a2i * t2i)) + c2.real, _fma(a2r, t2i, a2i * t2r) + c2.imag
                        a3r, a3i = _fma(a3r, t3r, -(a3i * t3i)) + c3.real, _fma(a3r, t3i, a3i * t3r) + c3.imag
                    accr[a], acci[a], accr[a + 1], acci[a + 1] = a0r, a0i, a1r, a1i
                    accr[a + 2], acci[a + 2], accr[a + 3], acci[a + 3] = a2r, a2i, a3r, a3i
                    a += 4
                while a < n_sm:
                    i0 = idx[a]
                    t0r, t0i = ttr[a], tti[a]
                    c0 = coef[i0, order]
                    a0r, a0i = c0.real, c0.imag
                    for kk in range(order - 1, -1, -1):
                        c0 = coef[i0, kk]
                        a0r, a0i = _fma(a0r, t0r, -(a0i * t0i)) + c0.real, _fma(a0r, t0i, a0i * t0r) + c0.imag
                    accr[a], acci[a] = a0r, a0i
                    a += 1
                for n in range(1, 18):
                    for a in range(n_bg):
                        m = big[a]
                        term[m] = _cdiv_pre(-term[m] * n, rat[m], scl[m], wide[m])
                        acc[m] = acc[m] + term[m]
                for a in range(n_sm):
                    m = small[a]
                    h = m // nn
                    q = m - h * nn
                    v = complex(accr[a], -acci[a]) if neg[m] else complex(accr[a], acci[a])
                    Fq = v - _cmul(eu[h, q], lms[m])
                    F[h, q] = Fq
                    Psi[h, q] = Fq + lms[m]
                for a in range(n_bg):
                    m = big[a]
                    h = m // nn
                    q = m - h * nn
                    if neg[m]:
                        Fq = acc[m].conjugate() + _cmul(complex(0.0, -np.pi), eu[h, q])
                    else:
                        Fq = acc[m] + _cmul(complex(0.0, np.pi), eu[h, q])
                    F[h, q] = Fq
                    Psi[h, q] = Fq + lms[m]
                for h in range(2):
                    for j in range(n_pan):
                        ej = e[h, s, j]
                        fac = facs[h, j]
                        dP = Psi[h, j + 1] - Psi[h, j]
                        dE = eu[h, j + 1] - eu[h, j]
                        pot_F = _cmul(fac, dP).real
                        pot_E = _cmul(fac, dE).real
                        pot[h, j] = complex(ps[h, s, i, j] - 2.0 * pot_F, -(two_pi * pot_E))
                        if i < n_body:
                            der_F = _cmul(-ej, F[h, j + 1] - F[h, j])
                            der_E = _cmul(-ej, dE)
                            dn[h, j] = complex(dsn[h, s, i, j] - 2.0 * _cmul(nci, der_F).real,
                                               -(two_pi * _cmul(nci, der_E).real))
                for j in range(n_pan):
                    c = col0 + j
                    p_s = pot[0, j] + pot[1, j]
                    p_a = pot[0, j] - pot[1, j]
                    if i < n_body:
                        A_s[s, iw, i, c] = dn[0, j] + dn[1, j]
                        A_a[s, iw, i, c] = dn[0, j] - dn[1, j]
                        G_s[s, iw, i, c] = p_s
                        G_a[s, iw, i, c] = p_a
                    else:
                        a_s = complex(k * p_s.real, k * p_s.imag)
                        a_a = complex(k * p_a.real, k * p_a.imag)
                        if lid_eye and i - n_body == j:
                            a_s = a_s - two_pi
                            a_a = a_a - two_pi
                        A_s[s, iw, i, c] = a_s
                        A_a[s, iw, i, c] = a_a


def _compile_assembly():
    """:func:`_assemble_set_py` compiled by numba, or None (``ROLLKIT_NO_NUMBA=1`` or no numba)."""
    if os.environ.get("ROLLKIT_NO_NUMBA", "").strip().lower() in ("1", "true", "yes", "on"):
        return None
    try:
        import numba
    except ImportError:
        return None
    jit = numba.njit(cache=True, nogil=True, error_model="numpy")
    g = globals()
    if _numpy_fma_product():
        from llvmlite import ir
        from numba.extending import intrinsic

        @intrinsic
        def fma(typingctx, a, b, c):
            sig = numba.types.float64(numba.types.float64, numba.types.float64, numba.types.float64)

            def codegen(context, builder, signature, args):
                d = ir.DoubleType()
                fn = builder.module.declare_intrinsic("llvm.fma", [d], ir.FunctionType(d, [d, d, d]))
                return builder.call(fn, args)
            return sig, codegen

        def cmul_fma(a, b):
            return complex(fma(a.real, b.real, -(a.imag * b.imag)), fma(a.real, b.imag, a.imag * b.real))
        g["_cmul"] = jit(cmul_fma)
        g["_fma"] = fma
    else:
        g["_cmul"] = jit(_cmul)
        g["_fma"] = jit(_fma)
    g["_cdiv"] = jit(_cdiv)
    g["_cdiv_pre"] = jit(_cdiv_pre)
    return jit(_assemble_set_py)


_ASSEMBLE = _compile_assembly()
#: module switch: the compiled assembly when available (tests flip it to compare with NumPy's)
_FAST = _ASSEMBLE is not None


class _PanelSet:
    """A set of source panels (body or lid) and its mirror image, frequency-independent parts."""

    def __init__(self, P_all: np.ndarray, nc_all: np.ndarray, src: np.ndarray, self_panel: bool) -> None:
        mirror = -np.conj(src)
        Pi = P_all[:, :, None]
        self.Qc = np.ascontiguousarray(np.stack([np.conj(src), np.conj(mirror)]))
        w = np.stack([1j * (Pi - np.conj(src)[:, None, :]), 1j * (Pi - np.conj(mirror)[:, None, :])])
        self.w = np.ascontiguousarray(w)
        self.logw = np.log(self.w)
        e = []
        for nodes in (src, mirror):
            d = nodes[:, 1:] - nodes[:, :-1]
            e.append(d / np.abs(d))
        self.e = np.ascontiguousarray(np.stack(e))
        sd = _static_influence(P_all, src, nc_all, self_panel)
        sm = _static_influence(P_all, mirror, nc_all, False)
        self.ps = np.ascontiguousarray(np.stack([sd[0], sm[0]]))
        self.dsn = np.ascontiguousarray(np.stack([sd[1], sm[1]]))
        self.n_pan = src.shape[1] - 1


# --------------------------------------------------------------------------------------------
# solver
# --------------------------------------------------------------------------------------------
def _validate_contours(y, z, n_points):
    y = np.atleast_2d(np.asarray(y, float))
    z = np.atleast_2d(np.asarray(z, float))
    n_points = np.atleast_1d(np.asarray(n_points)).astype(int)
    if y.shape != z.shape or y.shape[0] != n_points.shape[0]:
        raise ValueError(f"sections: y {y.shape}, z {z.shape} and n_points {n_points.shape} "
                         "must describe the same (n_sections, n_points) contours")
    for i in range(y.shape[0]):
        n = n_points[i]
        if n < 2 or n > y.shape[1]:
            raise ValueError(f"section {i}: n_points={n} must lie in [2, {y.shape[1]}]")
        yi, zi = y[i, :n], z[i, :n]
        if not (np.all(np.isfinite(yi)) and np.all(np.isfinite(zi))):
            raise ValueError(f"section {i}: contour has non-finite y or z")
        scale = max(1.0, np.abs(yi).max(), np.abs(zi).max())
        if np.any(yi < -1e-9 * scale):
            raise ValueError(f"section {i}: half-breadths y must be >= 0")
        if abs(yi[0]) > 1e-6 * scale:
            raise ValueError(f"section {i}: the first contour point must be on the centreline "
                             f"(y=0), got y={yi[0]:g} m")
        if abs(zi[-1]) > 1e-6 * scale:
            raise ValueError(f"section {i}: the last contour point must be in the waterline "
                             f"(z=0), got z={zi[-1]:g} m")
        if np.any(zi > 1e-9 * scale):
            raise ValueError(f"section {i}: contour points must lie at or below the waterline (z<=0)")
    return y, z, n_points


#: Memory budget of one frequency chunk of the influence arrays [bytes] (see frank_contours).
FRANK_CHUNK_BYTES = 256 * 2**20
#: Bytes of the live complex temporaries per (field point, panel node) pair and frequency in
#: :func:`_influence` and the linear systems (tracemalloc: 12.5 MB per frequency for the C11,
#: 40 sections x 43 x 44 panel pairs with the lid, against 14.5 MB estimated).
_BYTES_PER_PANEL_PAIR = 16 * 6


def _solve_chunk(omega: np.ndarray, nodes: np.ndarray, lid: np.ndarray | None, P_all: np.ndarray,
                 nc_all: np.ndarray, n2: np.ndarray, n3: np.ndarray, n4: np.ndarray, lengths: np.ndarray,
                 N: int, n_lid: int, rho: float, g: float, want_sv: bool,
                 panel_sets: list[_PanelSet] | None = None) -> dict:
    """Solve the radiation problems of all sections at the frequencies ``omega`` (one chunk).

    With ``panel_sets`` (:class:`_PanelSet` of the body and the lid) the systems are assembled by
    the compiled loop, else by the NumPy reference (:func:`_assemble_reference`).
    """
    K = omega**2 / g
    if panel_sets is not None:
        A_s, A_a, G_s, G_a = _assemble_fast(K, P_all, nc_all, panel_sets, N)
    else:
        A_s, A_a, G_s, G_a = _assemble_reference(K, nodes, lid, P_all, nc_all, N, n_lid)
    return _solve_assembled(omega, K, A_s, A_a, G_s, G_a, nodes, lid, P_all, n2, n3, n4, lengths, N,
                            n_lid, rho, want_sv)


def _assemble_fast(K: np.ndarray, P_all: np.ndarray, nc_all: np.ndarray, panel_sets: list[_PanelSet],
                   N: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """System matrices ``A_s, A_a`` (n_s, n_w, M, M) and potentials ``G_s, G_a`` (n_s, n_w, N, M) by
    the compiled :func:`_assemble_set_py` (body panels, then the lid's)."""
    n_s, M = P_all.shape
    n_w = K.size
    A_s = np.empty((n_s, n_w, M, M), complex)
    A_a = np.empty_like(A_s)
    G_s = np.empty((n_s, n_w, N, M), complex)
    G_a = np.empty_like(G_s)
    coef = _entire_table_by_centre()
    col = 0
    for k, ps in enumerate(panel_sets):
        _ASSEMBLE(K, P_all, nc_all, ps.Qc, ps.w, ps.logw, ps.e, ps.ps, ps.dsn, coef, _TABLE_SPAN, N,
                  col, k > 0, A_s, A_a, G_s, G_a)
        col += ps.n_pan
    return A_s, A_a, G_s, G_a


def _assemble_reference(K: np.ndarray, nodes: np.ndarray, lid: np.ndarray | None, P_all: np.ndarray,
                        nc_all: np.ndarray, N: int, n_lid: int
                        ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The NumPy assembly of :func:`_solve_chunk` (:func:`_influence` on whole arrays)."""
    use_lid = lid is not None
    def system(src, self_panel):
        pot_d, dn_d = _influence(P_all, src, K, nc_all, self_panel)
        pot_m, dn_m = _influence(P_all, -np.conj(src), K, nc_all, False)
        return pot_d + pot_m, pot_d - pot_m, dn_d + dn_m, dn_d - dn_m

    pot_s, pot_a, dn_s, dn_a = system(nodes, True)
    if use_lid:
        lpot_s, lpot_a, ldn_s, ldn_a = system(lid, False)
        # rows: body midpoints (normal velocity), lid midpoints (vertical velocity = 0);
        # columns: body panels, lid panels (Lee, Newman & Zhu 1996 extended-boundary idea)
        # lid rows: ∂φ/∂z = 0 just below the lid, i.e. K φ - 2π σ_lid = 0, since
        # (∂z - K) G = 0 on z = 0 except at the source (a 2 ln r singularity there)
        Kc = K[None, :, None, None]
        eye = 2.0 * np.pi * np.eye(n_lid)
        def extended(dn_b, dn_l, pot_b, pot_l):
            body_rows = np.concatenate([dn_b[..., :N, :], dn_l[..., :N, :]], -1)
            lid_rows = np.concatenate([Kc * pot_b[..., N:, :], Kc * pot_l[..., N:, :] - eye], -1)
            return np.concatenate([body_rows, lid_rows], -2)

        A_s = extended(dn_s, ldn_s, pot_s, lpot_s)
        A_a = extended(dn_a, ldn_a, pot_a, lpot_a)
        G_s = np.concatenate([pot_s[..., :N, :], lpot_s[..., :N, :]], -1)
        G_a = np.concatenate([pot_a[..., :N, :], lpot_a[..., :N, :]], -1)
    else:
        A_s, A_a, G_s, G_a = dn_s, dn_a, pot_s, pot_a
    return A_s, A_a, G_s, G_a


def _solve_assembled(omega: np.ndarray, K: np.ndarray, A_s: np.ndarray, A_a: np.ndarray, G_s: np.ndarray,
                     G_a: np.ndarray, nodes: np.ndarray, lid: np.ndarray | None, P_all: np.ndarray,
                     n2: np.ndarray, n3: np.ndarray, n4: np.ndarray, lengths: np.ndarray, N: int,
                     n_lid: int, rho: float, want_sv: bool) -> dict:
    """Source strengths, potentials, coefficients and far-field damping from the assembled systems."""
    use_lid = lid is not None
    M = N + n_lid
    n_s, n_w = P_all.shape[0], K.size
    rhs_s = np.zeros((n_s, n_w, M, 1), complex)
    rhs_s[:, :, :N, 0] = n3[:, None, :]
    rhs_a = np.zeros((n_s, n_w, M, 2), complex)
    rhs_a[:, :, :N, 0] = n2[:, None, :]
    rhs_a[:, :, :N, 1] = n4[:, None, :]
    sig_s = np.linalg.solve(A_s, rhs_s)
    sig_a = np.linalg.solve(A_a, rhs_a)
    phi3 = (G_s @ sig_s)[..., 0]
    phi_a = G_a @ sig_a
    phi2, phi4 = phi_a[..., 0], phi_a[..., 1]

    Lw = lengths[:, None, :]
    w = omega[None, :]

    def coef(phi, nj):
        integral = 2.0 * np.sum(phi * nj[:, None, :] * Lw, axis=-1)  # both halves
        return -rho * integral.real, -rho * w * integral.imag

    a22, b22 = coef(phi2, n2)
    a33, b33 = coef(phi3, n3)
    a44, b44 = coef(phi4, n4)
    a24, b24 = coef(phi4, n2)

    # far-field wave amplitudes per unit velocity (y -> +inf): φ ~ C e^{Kz + iKy} with
    # C = -2πi Σ σ_j ∫_j e^{K(ζ - iη)} ds over all panels (port, mirrored, lid)
    def amp(src):
        d_ = np.diff(src, axis=1)
        e_ = d_ / np.abs(d_)
        Kb = K[None, :, None]
        ex = np.exp(-1j * Kb * src[:, None, :])                        # (n_s, n_w, n+1)
        return 1j * np.conj(e_)[:, None, :] * (ex[..., 1:] - ex[..., :-1]) / Kb
    srcs = [(nodes, slice(0, N))] + ([(lid, slice(N, M))] if use_lid else [])
    C_s = 0.0
    C_a = 0.0
    for src, sl in srcs:
        pd, pm = amp(src), amp(-np.conj(src))
        C_s = C_s - 2j * np.pi * np.einsum("swp,swp->sw", pd + pm, sig_s[..., sl, 0])
        C_a = C_a - 2j * np.pi * np.einsum("swp,swpk->swk", pd - pm, sig_a[..., sl, :])
    far = {"b33": rho * w * np.abs(C_s) ** 2, "b22": rho * w * np.abs(C_a[..., 0]) ** 2,
           "b44": rho * w * np.abs(C_a[..., 1]) ** 2,
           "b24": rho * w * np.real(C_a[..., 0] * np.conj(C_a[..., 1]))}
    sv_s = np.linalg.svd(A_s, compute_uv=False)[..., -1] if want_sv else None
    sv_a = np.linalg.svd(A_a, compute_uv=False)[..., -1] if want_sv else None
    return dict(a22=a22, b22=b22, a33=a33, b33=b33, a44=a44, b44=b44, a24=a24, b24=b24,
                phi2=phi2, phi3=phi3, phi4=phi4, far=far, sv_s=sv_s, sv_a=sv_a)


def _threads() -> int:
    """Threads of the compiled path.

    ``OMP_NUM_THREADS``, else ``NUMBA_NUM_THREADS`` when set (a valid positive integer); else one
    inside a pytest-xdist worker (``PYTEST_XDIST_WORKER``: the workers already share the CPUs);
    else the CPUs this process may run on.
    """
    for name in ("OMP_NUM_THREADS", "NUMBA_NUM_THREADS"):
        try:
            n = int(os.environ.get(name, "").strip() or 0)
        except ValueError:
            n = 0
        if n > 0:
            return n
    if os.environ.get("PYTEST_XDIST_WORKER"):
        return 1
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def _merge_sections(pieces: list[dict]) -> dict:
    """One :func:`_solve_chunk` result from those of consecutive groups of sections."""
    if len(pieces) == 1:
        return pieces[0]
    out = {}
    for key, value in pieces[0].items():
        if key == "far":
            out[key] = {k: np.concatenate([q[key][k] for q in pieces], axis=0) for k in value}
        elif value is None:
            out[key] = None
        else:
            out[key] = np.concatenate([q[key] for q in pieces], axis=0)
    return out


def frank_contours(y: ArrayLike, z: ArrayLike, n_points: ArrayLike, omega: ArrayLike, *,
                   n_panels: int = 32, rho: float = 1025.0, g: float = 9.81,
                   irregular: str = "lid") -> Section2D:
    """Added mass, damping and radiation potentials of sections by Frank's method.

    Parameters
    ----------
    y, z : array_like
        Half contours, shape ``(n_s, n_pt)`` [m], as in ``WettedSections`` (keel on the
        centreline -> waterline, ``z <= 0``, rows padded by repeating the last point).
    n_points : array_like of int
        Number of real points per contour, shape ``(n_s,)``.
    omega : array_like
        Radian frequencies, shape ``(n_w,)`` [rad/s], > 0.
    n_panels : int
        Panels on each half contour.
    rho : float
        Water density [kg/m³].
    g : float
        Gravitational acceleration [m/s²].
    irregular : {"lid", "flag", "interpolate"}
        ``"lid"`` (remove irregular frequencies by the interior-lid extension, the default),
        ``"flag"`` (plain method, report only) or ``"interpolate"`` (plain method, flagged
        frequencies replaced by linear interpolation in ω) — see the module docstring.

    Returns
    -------
    Section2D
        Coefficients per unit length; potentials at the panel midpoints of the port half.
        Sections with (nearly) zero beam or area get zero coefficients.
    """
    y, z, n_points = _validate_contours(y, z, n_points)
    omega = np.atleast_1d(np.asarray(omega, float))
    if omega.ndim != 1 or omega.size == 0 or not np.all(np.isfinite(omega)) or np.any(omega <= 0):
        raise ValueError("omega: expected a 1-D array of finite frequencies > 0 [rad/s]")
    if irregular not in ("lid", "flag", "interpolate"):
        raise ValueError(f"irregular: expected 'lid', 'flag' or 'interpolate', got {irregular!r}")
    if int(n_panels) < 4:
        raise ValueError(f"n_panels: expected at least 4, got {n_panels}")
    n_s, N, n_w = y.shape[0], int(n_panels), omega.size
    K = omega**2 / g

    beam = np.zeros(n_s)
    draft = np.zeros(n_s)
    area = np.zeros(n_s)
    nodes = np.empty((n_s, N + 1), complex)
    degenerate = np.zeros(n_s, bool)
    for i in range(n_s):
        n = n_points[i]
        beam[i], draft[i], area[i] = section_properties(y[i, :n], z[i, :n])
        scale = max(beam[i], draft[i], 1e-300)
        if beam[i] <= 1e-6 * max(scale, 1.0) or area[i] <= 1e-9 * max(scale, 1.0) ** 2 \
                or draft[i] <= 1e-6 * max(scale, 1.0):
            degenerate[i] = True
            t = np.linspace(-0.5 * np.pi, 0.0, N + 1)  # stand-in unit semicircle, zeroed later
            nodes[i] = np.cos(t) + 1j * np.sin(t)
            continue
        nodes[i] = resample_contour(y[i, :n], z[i, :n], N)

    d = np.diff(nodes, axis=1)
    lengths = np.abs(d)
    tang = d / lengths
    nc = -1j * tang                        # normal out of the body (fluid on the right)
    P = 0.5 * (nodes[:, 1:] + nodes[:, :-1])
    n2, n3 = nc.real, nc.imag
    n4 = P.real * n3 - P.imag * n2

    use_lid = irregular == "lid"
    if use_lid:
        # interior waterplane z = 0, 0 <= y <= B/2, cosine spacing dense at the waterline
        n_lid = max(4, int(np.ceil(N / 3)))
        t = np.sin(0.5 * np.pi * np.arange(n_lid + 1) / n_lid)
        lid = nodes[:, -1:].real * t[None, :] + 0j
        P_lid = 0.5 * (lid[:, 1:] + lid[:, :-1])
        P_all = np.concatenate([P, P_lid], axis=1)
        nc_all = np.concatenate([nc, np.zeros_like(P_lid)], axis=1)
    else:
        n_lid = 0
        lid = None
        P_all, nc_all = P, nc

    # the (sections x frequencies x panels x panels) influence arrays are built one chunk of
    # frequencies at a time so that dense grids stay within FRANK_CHUNK_BYTES
    M = N + n_lid
    per_freq = _BYTES_PER_PANEL_PAIR * n_s * M * (M + 1) * (2 if use_lid else 1)
    step = max(1, int(FRANK_CHUNK_BYTES // max(per_freq, 1)))
    if _FAST and _ASSEMBLE is not None:
        # the compiled loop releases the GIL, and so does the stacked solve: the sections are
        # split among threads (each section's numbers do not depend on the others')
        n_thr = max(1, min(_threads(), n_s))
        groups = [slice(a[0], a[-1] + 1) for a in np.array_split(np.arange(n_s), n_thr)]
        sets: list[list[_PanelSet] | None] = [None] * n_thr

        def build_group(k: int) -> None:
            sl = groups[k]
            ps = [_PanelSet(P_all[sl], nc_all[sl], nodes[sl], True)]
            if use_lid:
                ps.append(_PanelSet(P_all[sl], nc_all[sl], lid[sl], False))
            sets[k] = ps

        def solve_group(k: int, j: int) -> dict:
            sl = groups[k]
            return _solve_chunk(omega[j:j + step], nodes[sl], lid[sl] if use_lid else None, P_all[sl],
                                nc_all[sl], n2[sl], n3[sl], n4[sl], lengths[sl], N, n_lid, rho, g,
                                want_sv=not use_lid, panel_sets=sets[k])

        if n_thr == 1:
            build_group(0)
            parts = [solve_group(0, j) for j in range(0, n_w, step)]
        else:
            with ThreadPoolExecutor(max_workers=n_thr) as pool:
                # the groups' frequency-independent parts in the threads too (NumPy releases the
                # GIL in them), then every (group, chunk) task at once: a thread that finishes
                # early takes the next chunk instead of waiting for the other group's
                list(pool.map(build_group, range(n_thr)))
                tasks = [[pool.submit(solve_group, k, j) for k in range(n_thr)] for j in range(0, n_w, step)]
                parts = [_merge_sections([task.result() for task in row]) for row in tasks]
    else:
        parts = [_solve_chunk(omega[j:j + step], nodes, lid if use_lid else None, P_all, nc_all, n2, n3,
                              n4, lengths, N, n_lid, rho, g, want_sv=not use_lid)
                 for j in range(0, n_w, step)]
    cat = {key: np.concatenate([q[key] for q in parts], axis=1)
           for key in ("a22", "b22", "a33", "b33", "a44", "b44", "a24", "b24", "phi2", "phi3", "phi4")}
    far = {key: np.concatenate([q["far"][key] for q in parts], axis=1) for key in parts[0]["far"]}
    a22, a33, a44, a24 = cat["a22"], cat["a33"], cat["a44"], cat["a24"]
    phi2, phi3, phi4 = cat["phi2"], cat["phi3"], cat["phi4"]
    # The pressure-integrated damping is the more accurate one (about half the error of the
    # far-field value against Ursell's semicircle), but near a frequency where a mode radiates
    # no wave (roll about the waterline of a full section) its discretisation error can make a
    # tiny diagonal damping negative. There the far-field value (>= 0 by construction) is used,
    # for the whole mode: b33 alone (heave), b22, b24 and b44 together (sway-roll), so that the
    # 2x2 sway-roll damping stays positive semi-definite (the far-field one is, with
    # b22 b44 = b24²). Where it happened is flagged in ``info`` and warned.
    swap_s = cat["b33"] < 0
    swap_a = (cat["b22"] < 0) | (cat["b44"] < 0)
    b33 = np.where(swap_s, far["b33"], cat["b33"])
    b22, b44, b24 = (np.where(swap_a, far[key], cat[key]) for key in ("b22", "b44", "b24"))
    for flag, mode in ((swap_s & ~degenerate[:, None], "heave (b33)"),
                       (swap_a & ~degenerate[:, None], "sway-roll (b22, b24, b44)")):
        if flag.any():
            secs = np.flatnonzero(flag.any(axis=1))
            om = omega[flag.any(axis=0)]
            warnings.warn(f"Frank close-fit: negative pressure-integrated {mode} damping at "
                          f"{int(flag.sum())} of {flag.size} (section, frequency) pairs (sections "
                          f"{', '.join(str(int(i)) for i in secs[:6])}{' ...' if secs.size > 6 else ''}; "
                          f"omega {float(om.min()):.4g}-{float(om.max()):.4g} rad/s): far-field values used there",
                          RollkitWarning, stacklevel=3)
    # irregular frequencies: estimate from the equivalent rectangle; without the lid also the
    # smallest singular value of the system matrix (it dips to ~0 at an irregular frequency)
    k_s, k_a = irregular_wavenumbers(np.where(degenerate, 1.0, beam), np.where(degenerate, 1.0, area))
    near_s = np.abs(K[None, :] / k_s[:, None] - 1.0) < IRREGULAR_BAND
    near_a = np.abs(K[None, :] / k_a[:, None] - 1.0) < IRREGULAR_BAND
    if use_lid:
        sv_s = sv_a = None
        flag_s = np.zeros((n_s, n_w), bool)
        flag_a = np.zeros((n_s, n_w), bool)
    else:
        sv_s = np.concatenate([q["sv_s"] for q in parts], axis=1)
        sv_a = np.concatenate([q["sv_a"] for q in parts], axis=1)
        low_s = sv_s < IRREGULAR_SV_RATIO * np.median(sv_s, axis=1, keepdims=True)
        low_a = sv_a < IRREGULAR_SV_RATIO * np.median(sv_a, axis=1, keepdims=True)
        flag_s = (near_s | low_s) & ~degenerate[:, None]
        flag_a = (near_a | low_a) & ~degenerate[:, None]

    out = dict(a22=a22, b22=b22, a33=a33, b33=b33, a44=a44, b44=b44, a24=a24, b24=b24,
               phi2=phi2, phi3=phi3, phi4=phi4)
    for key in out:
        out[key] = np.where(degenerate.reshape((n_s,) + (1,) * (out[key].ndim - 1)), 0.0, out[key])
    if irregular == "interpolate":
        for keys, flag in ((("a33", "b33", "phi3"), flag_s),
                           (("a22", "b22", "a44", "b44", "a24", "b24", "phi2", "phi4"), flag_a)):
            for key in keys:
                out[key] = _interpolate_flagged(omega, out[key], flag)
    lengths = np.where(degenerate[:, None], 0.0, lengths)
    normals = np.stack([n2, n3], -1)
    midpoints = np.stack([P.real, P.imag], -1)
    info = {"sv_min_symmetric": sv_s, "sv_min_antisymmetric": sv_a,
            "irregular_symmetric": flag_s, "irregular_antisymmetric": flag_a,
            "near_irregular_symmetric": near_s & ~degenerate[:, None],
            "near_irregular_antisymmetric": near_a & ~degenerate[:, None], "n_lid_panels": n_lid,
            "K_irregular_symmetric": k_s, "K_irregular_antisymmetric": k_a,
            "damping_far_field": far,
            "far_field_damping_used_symmetric": swap_s & ~degenerate[:, None],
            "far_field_damping_used_antisymmetric": swap_a & ~degenerate[:, None],
            "degenerate": degenerate, "n_panels": N, "irregular_treatment": irregular}
    return Section2D(omega=omega, irregular=flag_s | flag_a, midpoints=midpoints, normals=normals,
                     lengths=lengths, beam=beam, draft=draft, area=area, rho=float(rho),
                     g=float(g), method="frank", info=info, **out)


def _interpolate_flagged(omega: np.ndarray, values: np.ndarray, flag: np.ndarray) -> np.ndarray:
    """Replace flagged (section, frequency) entries by interpolation in ω (per section)."""
    out = np.array(values, copy=True)
    for i in range(flag.shape[0]):
        bad = flag[i]
        if not bad.any() or bad.all():
            continue
        good = ~bad
        v = out[i]
        flat = v.reshape(v.shape[0], -1)
        for c in range(flat.shape[1]):
            col = flat[:, c]
            re = np.interp(omega[bad], omega[good], col[good].real)
            if np.iscomplexobj(col):
                im = np.interp(omega[bad], omega[good], col[good].imag)
                col[bad] = re + 1j * im
            else:
                col[bad] = re
        out[i] = flat.reshape(v.shape)
    return out


def frank_coefficients(sections: WettedSections, omega: ArrayLike, *, n_panels: int = 32,
                       rho: float = 1025.0, g: float = 9.81, irregular: str = "lid") -> Section2D:
    """Frank's method for every section of a ``WettedSections`` (see :func:`frank_contours`).

    Parameters
    ----------
    sections : rollkit.geometry.hull.WettedSections
        Anything with ``y``, ``z`` [m] and ``n_points``.
    omega : array_like
        Radian frequencies, shape ``(n_w,)`` [rad/s], > 0.
    n_panels : int
        Panels on each half contour.
    rho : float
        Water density [kg/m³].
    g : float
        Gravitational acceleration [m/s²].
    irregular : {"lid", "flag", "interpolate"}
        Irregular-frequency treatment, as in :func:`frank_contours`.

    Returns
    -------
    Section2D
        Coefficients per unit length (see :func:`frank_contours`).

    Raises
    ------
    ValueError
        If ``sections`` lacks ``y``, ``z`` or ``n_points``, or an argument is invalid.
    """
    for name in ("y", "z", "n_points"):
        if not hasattr(sections, name):
            raise ValueError(f"sections: expected a WettedSections with field {name!r}")
    return frank_contours(sections.y, sections.z, sections.n_points, omega, n_panels=n_panels,
                          rho=rho, g=g, irregular=irregular)
