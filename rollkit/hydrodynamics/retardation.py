"""Radiation forces in the time domain: retardation functions, A(∞) and the memory convolution.

The linear radiation force of a ship is written in Cummins' (1962) form,

    F_rad(t) = -A∞ ẍ(t) - B∞ ẋ(t) - C∞ x(t)
               - ∫_0^{t_c} K(τ) ẋ(t-τ) dτ - ∫_0^{t_c} K_x(τ) x(t-τ) dτ,

Cummins, W. E. (1962), *The impulse response function and ship motions*, Schiffstechnik 9,
101-109; Ogilvie, T. F. (1964), *Recent progress toward the understanding and prediction of
ship motions*, Proc. 5th Symp. Naval Hydrodynamics, Bergen, 3-128. The coefficients come from
the strip theory of :mod:`rollkit.hydrodynamics.strip` (Salvesen, Tuck & Faltinsen 1970, "STF") on a dense
grid of encounter frequencies. The equation of motion of the simulator is

    (M + A∞) ẍ + B∞ ẋ + C∞ x + μ(t) + C_hs x + ... = F_exc + ...,
    μ(t) = ∫_0^{t_c} K(τ) ẋ(t-τ) dτ + ∫_0^{t_c} K_x(τ) x(t-τ) dτ   (:meth:`RadiationModel.memory_force`),

i.e. μ is the memory force with the sign of a *resistance*: it is **added on the left-hand
side** (subtracted from the applied forces). At zero speed ``B∞ = C∞ = K_x = 0``.

Frames and conventions
----------------------
* Six dofs ``Surge, Sway, Heave, Roll, Pitch, Yaw`` (:data:`DOFS6`), the ship frame of
  :mod:`rollkit.hydrodynamics.strip.integrate` (x forward, y to port, z up; rotations right-handed about
  x, y, z: pitch positive bow down, yaw bow to port). Rotations and moments are about the
  **centre of gravity G** = ``(x_G, 0, KG)``; the strip theory gives them about
  ``O = (Lpp/2, 0, T)`` (midships, centreline, calm waterline). Every matrix is indexed
  ``[i, j]`` = force in dof i per motion of dof j (capytaine's ``influenced_dof, radiating_dof``).
* Time dependence ``e^{-iωt}`` (the real coefficients do not depend on it); ω is the
  frequency of encounter.
* Surge has no strip-theory coefficients: zero added mass and damping, or a constant added
  mass (``surge_added_mass``, e.g. Söding's (1982) estimate :func:`soding_surge_added_mass`),
  with no surge damping and no surge couplings.

Reference point (derived here)
------------------------------
With ``r = G - O = (x_G - Lpp/2, 0, KG - T)`` and ``S(r)`` the cross-product matrix
(``S(r) v = r × v``), a rigid motion ξ_G about G moves O by ``ξ_O = Tᵀ ξ_G`` and a force
system about O is ``F_G = T F_O`` about G, with ``T = [[I, 0], [-S(r), I]]``
(:func:`reference_transform`). Any linear force operator ``F_O = -Z_O ξ_O`` therefore becomes
``Z_G = T Z_O Tᵀ`` -- for A, B, every retardation function and the speed terms alike (they
are all linear in the body's displacement field). In components (z = KG - T, d = x_G - Lpp/2)
e.g. ``A44,G = A44 + 2 z A24 + z² A22``, ``A55,G = A55 + 2 d A35 + d² A33`` (A35 = A53 at zero
speed), ``A24,G = A24 + z A22``.

Forward speed (what the time-domain model includes)
---------------------------------------------------
STF's speed terms (see :mod:`rollkit.hydrodynamics.strip.integrate`) are all of one form: the zero-speed
heave/sway/sway-roll impedance ``Z_kk(ω) = B_kk(ω) - iω A_kk(ω)`` (k = 33, 22, 24) applied to
a *displacement* (terms in U) or to the time integral of a displacement (terms in U²). In the
time domain, with the zero-speed operator ``R_k[v] = A∞_k v̇ + ∫K_k(τ) v(t-τ) dτ``, they are
exactly (about O; ``s = +1`` for 35, 62, 64 and ``s = -1`` for 53, 26, 46, i.e. the sign of
the ``U A`` term in STF's B):

* ``B∞``: the infinite-frequency cross damping ``B35 = U A33∞, B53 = -U A33∞, B26 = -U A22∞,
  B62 = U A22∞, B46 = -U A24∞, B64 = U A24∞`` (a constant damping: does not vanish as ω → ∞).
* ``K_x`` (memory of the displacement): ``K_x,35 = U K33, K_x,53 = -U K33, K_x,26 = -U K22,
  K_x,62 = U K22, K_x,46 = -U K24, K_x,64 = U K24`` (the ``U/ω² B`` terms of STF's A and the
  frequency-dependent part of the ``U A`` terms of B), and ``K_x,55 = U² L33``,
  ``K_x,66 = U² L22`` with ``L(τ) = ∫_τ^∞ K(s) ds = -(2/π) ∫ B(ω)/ω sin(ωτ) dω``
  (the ``U²/ω²`` terms of A55, A66, B55, B66; ``L(0) = B(0) = 0``).
* ``C∞``: the Munk-moment stiffness ``C55 = -U² A33∞``, ``C66 = -U² A22∞`` (destabilizing).
* The velocity kernel K is the **zero-speed** one (from the plain strip integrals); A∞ is the
  zero-speed A(∞) (STF's ``U/ω²`` terms of A vanish as ω → ∞).

With these the model's frequency response (:meth:`RadiationModel.frequency_response`)
reproduces STF's speed-dependent A(ω), B(ω) -- the ``1/ω²`` terms included -- up to the
kernel truncation; transom terms are not in STF here, nor in this model. (Taking instead K
from the full speed-dependent B would fail: STF's B55 grows like U²/ω at low frequency.)

Numerics (choices)
------------------
* Frequency grid (:data:`DEFAULT_OMEGA`): 160 encounter frequencies 0.05-4.0 rad/s
  (Δω = 0.025 rad/s): the C11's roll damping peak (~0.6-1 rad/s) and the heave/pitch peaks
  (~0.4 rad/s) are resolved by ~20 points each; 4 rad/s is ~15× the roll natural frequency.
* The cosine transform uses B interpolated by a cubic spline (4 sub-intervals per grid
  step), integrated exactly as a piecewise-linear function against cos ωt (Filon-type
  weights, no aliasing at long times).
* Low frequencies: B is extended below the first grid point ω_1 as ``B(ω_1) (ω/ω_1)^p`` to
  ``B(0) = 0``, p from the first two grid points, clipped to [1, 4] (p = 1 for elements that
  change sign there). In 2-D the radiated wave of a heaving section is ~kB/2 of the motion
  (volume flux), so b33 ~ ρB²ω/4 → 0 linearly (p = 1); sway and roll vanish faster. The
  strip theory's heave added mass grows like -log ω as ω → 0, so its kernels decay like 1/t²
  (K) and 1/t (L) at long times.
* High frequencies: ``B_ij(ω) = B_ij(ω_max) (ω_max/ω)^n`` for ``ω > ω_max``, continuous at
  ω_max, with n fitted by least squares to log|B| over the top 15 % of the grid (elements of
  one sign there) and bounded below by ``tail_min_exponent`` (default 3: the 2-D far field
  gives b = ρ g² Ā² / ω³ with a bounded wave amplitude ratio Ā). The C11's strip theory decays
  only like ω^-1 up to 6 rad/s (shallow, wide aft sections), so the bound is active; the tail
  only shapes K within ~1/ω_max of τ = 0 and shifts A(ω) - A∞ by an almost constant amount
  that the least-squares A∞ absorbs. The tail is integrated on a geometric grid to 50 ω_max.
* Cut-off ``t_cut`` (default 60 s, ~2.6 C11 roll periods): |K(t_cut)| / max|K| is 1.2e-3
  (heave: the 2-D strip theory's K ~ 1/t²), 5e-4 (pitch), 5e-6 (roll), < 1e-5 (sway, yaw) for
  the C11 (:meth:`RadiationModel.kernel_decay`). The forward-speed kernel ``U² L33`` decays
  like 1/t only (7 % of its peak at 60 s); it is a Munk-type correction of ~2 % of the pitch
  restoring of the C11 at 8 kn. The A(ω), B(ω) of the truncated model agree with the strip
  theory within 1 % above 0.2 rad/s (3-4 % at 0.05 rad/s, 7 % for B55 at 8 kn).
* A∞ (Ogilvie 1964): ``A∞ = A(ω) + (1/ω) ∫_0^{t_c} K(t) sin ωt dt`` for every grid frequency
  with at least two periods inside the cut-off (``ω t_c ≥ 4π``), least-squares constant (the
  mean). ``a_inf_strip`` keeps the strip theory at ω_max for comparison.
* The memory convolution is the trapezoidal rule on the lag grid ``τ_k = k dt``, k = 0..N,
  ``N = round(t_c / dt)``, with the kernels evaluated exactly at the lags (no interpolation).
* Cost: the transforms build only the part of the Filon weights each needs (real for K,
  imaginary for the sine transform of A∞ and for K_x) and contract only the distinct non-zero
  elements (``_FAST``; by a compiled loop when numba is available, split among
  :func:`rollkit.hydrodynamics.strip.frank._threads` threads); ``_FAST = False`` keeps the
  reference (the complex weights on all 36 elements). Both agree to ~1e-14.
"""

from __future__ import annotations

import math
import warnings
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike
from scipy.interpolate import CubicSpline

from rollkit.hydrodynamics.strip.frank import _threads
from rollkit.hydrodynamics.strip.integrate import DOFS as _DOFS5

if TYPE_CHECKING:  # pragma: no cover
    from rollkit.ship import Ship

__all__ = ["DOFS6", "DEFAULT_OMEGA", "DEFAULT_T_CUT_S", "RadiationModel", "RadiationMemory",
           "reference_transform", "transform_matrix", "soding_surge_added_mass",
           "cosine_transform", "stf_speed_terms"]

#: the six rigid-body dofs, in matrix order
DOFS6: tuple[str, ...] = ("Surge",) + tuple(_DOFS5)

#: default encounter-frequency grid [rad/s] (see the module docstring)
DEFAULT_OMEGA: np.ndarray = np.linspace(0.05, 4.0, 160)

#: default kernel cut-off time [s]
DEFAULT_T_CUT_S: float = 60.0

_SU, _SW, _HE, _RO, _PI, _YA = range(6)
_REFINE = 4            # cubic-spline sub-intervals per grid step for the transforms
_LOW_NODES = 8         # nodes of the power-law extension on [0, omega_min)
_TAIL_FRACTION = 0.15  # top fraction of the grid used to fit the tail exponent
_TAIL_SPAN = 50.0      # the tail is integrated to this multiple of omega_max
_TAIL_RATIO = 1.04     # geometric ratio of the tail nodes
_DT_FINE = 0.02        # [s] stored kernel grid (A∞, frequency response)


# ----------------------------------------------------------------------------------------------
# Filon-type weights for piecewise-linear functions against e^{i omega t}
# ----------------------------------------------------------------------------------------------

def _phi01(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``φ0(x) = ∫_0^1 (1-u) e^{iux} du`` and ``φ1(x) = ∫_0^1 u e^{iux} du`` (stable)."""
    x = np.asarray(x, float)
    small = np.abs(x) < 1.0
    xs = np.where(small, x, 0.0)
    # series Σ (ix)^n/n! · 1/((n+1)(n+2)) and Σ (ix)^n/n! · 1/(n+2), 18 terms (error < 1e-16)
    p0 = np.zeros(x.shape, complex)
    p1 = np.zeros(x.shape, complex)
    term = np.ones(x.shape, complex)
    for n in range(18):
        p0 += term / ((n + 1) * (n + 2))
        p1 += term / (n + 2)
        term = term * (1j * xs) / (n + 1)
    xl = np.where(small, 1.0, x)
    e = np.exp(1j * xl)
    e0 = (e - 1.0) / (1j * xl)
    q1 = (e - e0) / (1j * xl)
    q0 = e0 - q1
    return np.where(small, p0, q0), np.where(small, p1, q1)


def _filon(nodes: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Complex weights W (n_t, n_nodes): ``∫ f(ω) e^{iωt} dω ≈ W @ f(nodes)``.

    Exact for f linear between the nodes (any t, no aliasing). φ0, φ1 are evaluated once
    per distinct segment width (uniform stretches cost one column).
    """
    nodes = np.asarray(nodes, float)
    t = np.atleast_1d(np.asarray(t, float))
    h = np.diff(nodes)
    key, inverse = np.unique(np.round(h / h.max(), 9), return_inverse=True)
    first = np.zeros(key.size, int)
    first[inverse[::-1]] = np.arange(h.size)[::-1]       # one representative segment per width
    p0, p1 = _phi01(t[:, None] * h[first][None, :])      # (n_t, n_unique)
    e = h[None, :] * np.exp(1j * t[:, None] * nodes[None, :-1])
    W = np.zeros((t.size, nodes.size), complex)
    W[:, :-1] += e * p0[:, inverse]
    W[:, 1:] += e * p1[:, inverse]
    return W


# -- the lean transforms of the fast path (issue 21) ---------------------------------------------
# The reference builds the complex (n_t, n_nodes) weight matrix W with the series of φ0, φ1 on
# every (t, width) pair and contracts it with all 36 elements of the 6x6 matrices. The model
# needs only the real part (K, the cosine transform) or only the imaginary part (the sine
# transform of A∞; both only at forward speed), and at most 9 distinct non-zero elements (the
# sway-roll-yaw and heave-pitch blocks, symmetric). The fast path builds the needed part from
# cos and sin of real arguments, the series only where |x| < 1, and contracts distinct non-zero
# columns only: the same sums to rounding (tests/test_radiation_fast.py).

#: module switch: the lean transforms (tests and the benchmark flip it to compare with the reference)
_FAST = True


def _phi01_lean(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`_phi01` with the series evaluated only where ``|x| < 1`` (the same formulas)."""
    x = np.asarray(x, float)
    small = np.abs(x) < 1.0
    p0 = np.empty(x.shape, complex)
    p1 = np.empty(x.shape, complex)
    xs = x[small]
    if xs.size:
        s0 = np.zeros(xs.shape, complex)
        s1 = np.zeros(xs.shape, complex)
        term = np.ones(xs.shape, complex)
        for n in range(18):
            s0 += term / ((n + 1) * (n + 2))
            s1 += term / (n + 2)
            term = term * (1j * xs) / (n + 1)
        p0[small], p1[small] = s0, s1
    big = ~small
    xl = x[big]
    e = np.exp(1j * xl)
    e0 = (e - 1.0) / (1j * xl)
    q1 = (e - e0) / (1j * xl)
    p0[big], p1[big] = e0 - q1, q1
    return p0, p1


#: the series of φ0, φ1 for the compiled loop: ``[k, n] = ±1/(n! (n+1)(n+2))`` (k = 0) and
#: ``±1/(n! (n+2))`` (k = 1), the sign of ``i^n`` folded in (+ for n mod 4 in {0, 1})
_PHI_SERIES = np.array([[(1.0 if (n // 2) % 2 == 0 else -1.0) / (math.factorial(n) * (n + 1) * (n + 2))
                         for n in range(18)],
                        [(1.0 if (n // 2) % 2 == 0 else -1.0) / (math.factorial(n) * (n + 2))
                         for n in range(18)]])


def _filon_rows_py(nodes: np.ndarray, t: np.ndarray, inverse: np.ndarray, x: np.ndarray,
                   series: np.ndarray, real: bool, imag: bool, Wr: np.ndarray, Wi: np.ndarray) -> None:
    """The loop form of :func:`_filon_parts` (compiled by numba), written into ``Wr``, ``Wi``.

    φ0, φ1 of each (t, distinct width) from ``x = t h`` as in :func:`_phi01` (series for
    ``|x| < 1``). ``e^{i t ω_k}`` by rotation from the previous node while the step stays the
    same (to the nodes' rounding, 2e-15 |ω_k|), recomputed from ``cos``, ``sin`` every 16 nodes:
    the phase error is at most ~16 t 2e-15 |ω|, a few 1e-12 rad at t = 60 s (the reference's
    own rounding of ``t ω`` is ~1e-14 rad; its φ of a width class is within 1e-9 relative).

    Parameters
    ----------
    nodes : (n_nodes,) increasing; t : (n_t,); inverse : (n_nodes-1,) the width class of each
    segment; x : (n_t, n_unique) ``t h`` of each class's representative; series :
    :data:`_PHI_SERIES`; real, imag : the parts
    wanted; Wr, Wi : (n_t, n_nodes) zeros (a part not wanted may be any array).
    """
    n_t, n_u = x.shape
    n_seg = nodes.size - 1
    p0 = np.empty(n_u, np.complex128)
    p1 = np.empty(n_u, np.complex128)
    for a in range(n_t):
        for u in range(n_u):
            xu = x[a, u]
            if abs(xu) < 1.0:
                # the 18-term series of _phi01 in real arithmetic, Horner in y = x²: i^n puts
                # the even terms in the real part and the odd ones in the imaginary part
                y = xu * xu
                r0 = 0.0
                i0 = 0.0
                r1 = 0.0
                i1 = 0.0
                for m in range(8, -1, -1):
                    r0 = r0 * y + series[0, 2 * m]
                    i0 = i0 * y + series[0, 2 * m + 1]
                    r1 = r1 * y + series[1, 2 * m]
                    i1 = i1 * y + series[1, 2 * m + 1]
                p0[u] = complex(r0, xu * i0)
                p1[u] = complex(r1, xu * i1)
            else:
                # e0 = (e - 1)/(i x), q1 = (e - e0)/(i x), p0 = e0 - q1; z/(i x) = (Im z, -Re z)/x
                cx = math.cos(xu)
                sx = math.sin(xu)
                e0r = sx / xu
                e0i = -(cx - 1.0) / xu
                q1r = (sx - e0i) / xu
                q1i = -(cx - e0r) / xu
                p0[u] = complex(e0r - q1r, e0i - q1i)
                p1[u] = complex(q1r, q1i)
        ta = t[a]
        c = 0.0
        s = 0.0
        rc = 1.0
        rs = 0.0
        step = 0.0
        run = 0
        for k in range(n_seg):
            h = nodes[k + 1] - nodes[k]
            if run == 0 or abs(nodes[k] - nodes[k - 1] - step) > 2e-15 * abs(nodes[k]):
                xk = ta * nodes[k]
                c = math.cos(xk)
                s = math.sin(xk)
                step = h
                rc = math.cos(ta * h)
                rs = math.sin(ta * h)
                run = 16
            else:
                c, s = c * rc - s * rs, s * rc + c * rs
            run -= 1
            q0 = p0[inverse[k]]
            q1 = p1[inverse[k]]
            ch = h * c
            sh = h * s
            if real:
                Wr[a, k] += ch * q0.real - sh * q0.imag
                Wr[a, k + 1] += ch * q1.real - sh * q1.imag
            if imag:
                Wi[a, k] += ch * q0.imag + sh * q0.real
                Wi[a, k + 1] += ch * q1.imag + sh * q1.real


def _compile_rows():
    """:func:`_filon_rows_py` compiled by numba, or None (``ROLLKIT_NO_NUMBA=1`` or no numba)."""
    import os

    if os.environ.get("ROLLKIT_NO_NUMBA", "").strip().lower() in ("1", "true", "yes", "on"):
        return None
    try:
        import numba
    except ImportError:
        return None
    return numba.njit(cache=True, nogil=True, error_model="numpy")(_filon_rows_py)


_ROWS = _compile_rows()


def _filon_parts(nodes: np.ndarray, t: np.ndarray, real: bool = True, imag: bool = False
                 ) -> tuple[np.ndarray | None, np.ndarray | None]:
    """``W.real`` and/or ``W.imag`` of :func:`_filon` (None for a part not asked for).

    ``W[:, k] += h_k e^{i t ω_k} φ0(t h_k)``, ``W[:, k+1] += h_k e^{i t ω_k} φ1(t h_k)`` in real
    arithmetic: ``Re(e φ) = h (cos·Re φ - sin·Im φ)``, ``Im(e φ) = h (cos·Im φ + sin·Re φ)``; by
    the compiled loop :func:`_filon_rows_py` when numba is available, else by whole arrays.
    """
    nodes = np.asarray(nodes, float)
    t = np.atleast_1d(np.asarray(t, float))
    h = np.diff(nodes)
    key, inverse = np.unique(np.round(h / h.max(), 9), return_inverse=True)
    first = np.zeros(key.size, int)
    first[inverse[::-1]] = np.arange(h.size)[::-1]
    x = t[:, None] * h[first][None, :]                        # (n_t, n_unique)
    if _ROWS is not None:
        Wr = np.zeros((t.size, nodes.size)) if real else np.zeros((1, 1))
        Wi = np.zeros((t.size, nodes.size)) if imag else np.zeros((1, 1))
        inv = inverse.ravel().astype(np.intp)
        n_thr = min(_threads(), max(1, t.size * nodes.size // 200_000))   # threads only for big grids

        def rows(sl: slice) -> None:
            _ROWS(nodes, t[sl], inv, x[sl], _PHI_SERIES, bool(real), bool(imag),
                  Wr[sl] if real else Wr, Wi[sl] if imag else Wi)

        if n_thr == 1:
            rows(slice(None))
        else:   # the compiled loop releases the GIL; rows are independent
            with ThreadPoolExecutor(max_workers=n_thr) as pool:
                list(pool.map(rows, [slice(a[0], a[-1] + 1) for a in np.array_split(np.arange(t.size), n_thr)]))
        return (Wr if real else None), (Wi if imag else None)
    p0, p1 = _phi01_lean(x)
    arg = t[:, None] * nodes[None, :-1]
    c, s = np.cos(arg), np.sin(arg)
    c *= h
    s *= h
    out = []
    for want, part in ((real, 0), (imag, 1)):
        if not want:
            out.append(None)
            continue
        W = np.zeros((t.size, nodes.size))
        for k, p in ((0, p0), (1, p1)):
            pr, pi = p.real[:, inverse], p.imag[:, inverse]
            if part == 0:
                W[:, k:k + h.size] += c * pr - s * pi
            else:
                W[:, k:k + h.size] += c * pi + s * pr
        out.append(W)
    return out[0], out[1]


def _contract(W: np.ndarray, values: np.ndarray) -> np.ndarray:
    """``tensordot(W, values, axes=(1, 0))`` over the distinct non-zero columns of ``values`` only
    (a zero column gives exact zeros, equal columns equal results)."""
    flat = values.reshape(values.shape[0], -1)
    out = np.zeros((W.shape[0], flat.shape[1]))
    distinct: list[int] = []          # representative columns (few: np.unique(axis=1) costs more)
    source = np.full(flat.shape[1], -1)
    for j in np.flatnonzero(np.any(flat != 0, axis=0)):
        for r, k in enumerate(distinct):
            if np.array_equal(flat[:, j], flat[:, k]):
                source[j] = r
                break
        else:
            source[j] = len(distinct)
            distinct.append(int(j))
    if distinct:
        used = np.flatnonzero(source >= 0)
        out[:, used] = (W @ flat[:, distinct])[:, source[used]]
    return out.reshape((W.shape[0],) + values.shape[1:])


def cosine_transform(omega: ArrayLike, values: ArrayLike, t: ArrayLike) -> np.ndarray:
    """``(2/π) ∫_0^{ω_N} f(ω) cos ωt dω`` of a piecewise-linear f given at ``omega``.

    Parameters
    ----------
    omega : array_like
        Increasing nodes ω_0 < ... < ω_N [rad/s].
    values : array_like
        f at the nodes, shape ``(n_nodes, ...)``.
    t : array_like
        Times [s], shape ``(n_t,)``.

    Returns
    -------
    numpy.ndarray
        Shape ``(n_t, ...)``.

    Raises
    ------
    ValueError
        If ``omega`` is not increasing or the shapes do not match.
    """
    om = np.asarray(omega, float)
    f = np.asarray(values, float)
    if om.ndim != 1 or om.size < 2 or np.any(np.diff(om) <= 0):
        raise ValueError("omega: expected at least two increasing frequencies [rad/s]")
    if f.shape[0] != om.size:
        raise ValueError(f"values: expected {om.size} rows, got shape {f.shape}")
    W = _filon(om, np.asarray(t, float)).real
    return (2.0 / math.pi) * np.tensordot(W, f, axes=(1, 0))


# ----------------------------------------------------------------------------------------------
# reference point, speed terms, surge estimate
# ----------------------------------------------------------------------------------------------

def transform_matrix(dx_m: float, dz_m: float, dy_m: float = 0.0) -> np.ndarray:
    """``T = [[I, 0], [-S(r), I]]`` for the shift ``r = (dx, dy, dz)`` of the reference point.

    ``F_new = T F_old`` (forces and moments), ``ξ_old = Tᵀ ξ_new`` (small rigid motions),
    hence ``Z_new = T Z_old Tᵀ`` for any 6x6 added mass, damping, stiffness or kernel.

    Parameters
    ----------
    dx_m, dz_m, dy_m : float
        New reference point minus old one [m].

    Returns
    -------
    numpy.ndarray
        (6, 6).
    """
    r = np.array([dx_m, dy_m, dz_m], float)
    if not np.all(np.isfinite(r)):
        raise ValueError(f"dx_m, dy_m, dz_m: expected finite shifts [m], got {r}")
    S = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
    T = np.eye(6)
    T[3:, :3] = -S
    return T


def reference_transform(matrix: ArrayLike, dx_m: float, dz_m: float, dy_m: float = 0.0) -> np.ndarray:
    """Move 6x6 matrices (or a stack ``(..., 6, 6)``) to a new reference point.

    Parameters
    ----------
    matrix : array_like
        Shape ``(..., 6, 6)`` about the old point, ``[i, j]`` = force i per motion j.
    dx_m, dz_m, dy_m : float
        New reference point minus old one [m] (e.g. ``x_G - Lpp/2`` and ``KG - T``).

    Returns
    -------
    numpy.ndarray
        ``T Z Tᵀ`` (:func:`transform_matrix`), same shape.
    """
    Z = np.asarray(matrix, float)
    if Z.shape[-2:] != (6, 6):
        raise ValueError(f"matrix: expected shape (..., 6, 6), got {Z.shape}")
    T = transform_matrix(dx_m, dz_m, dy_m)
    return np.einsum("ik,...kl,jl->...ij", T, Z, T)


def stf_speed_terms(a0: ArrayLike, b0: ArrayLike, omega: ArrayLike, speed_m_s: float
                    ) -> tuple[np.ndarray, np.ndarray]:
    """STF's speed-dependent A(ω), B(ω) from zero-speed 6x6 matrices about O.

    The formulas of :mod:`rollkit.hydrodynamics.strip.integrate` (no transom terms), applied to the
    zero-speed strip integrals.

    Parameters
    ----------
    a0, b0 : array_like
        Zero-speed added mass and damping about O, shape ``(n_w, 6, 6)``.
    omega : array_like
        Encounter frequencies [rad/s], shape ``(n_w,)``, > 0.
    speed_m_s : float
        Forward speed U [m/s].

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        A and B about O, shape ``(n_w, 6, 6)``.
    """
    a0 = np.asarray(a0, float)
    b0 = np.asarray(b0, float)
    om = np.atleast_1d(np.asarray(omega, float))
    if a0.shape != (om.size, 6, 6) or b0.shape != a0.shape:
        raise ValueError(f"a0, b0: expected shape ({om.size}, 6, 6), got {a0.shape}, {b0.shape}")
    if np.any(om <= 0) or not np.all(np.isfinite(om)):
        raise ValueError("omega: expected finite encounter frequencies > 0 [rad/s]")
    U = float(speed_m_s)
    if not math.isfinite(U):
        raise ValueError(f"speed_m_s: expected a finite speed [m/s], got {speed_m_s!r}")
    A, B = a0.copy(), b0.copy()
    u1, u2 = U / om**2, U**2 / om**2
    for (i, j), s, k in _SPEED_PAIRS:
        A[:, i, j] += -s * u1 * b0[:, k[0], k[1]]
        B[:, i, j] += s * U * a0[:, k[0], k[1]]
    for i, k in ((_PI, (_HE, _HE)), (_YA, (_SW, _SW))):
        A[:, i, i] += u2 * a0[:, k[0], k[1]]
        B[:, i, i] += u2 * b0[:, k[0], k[1]]
    return A, B


# (i, j), sign s of the U·A term in B_ij, source zero-speed element (STF)
_SPEED_PAIRS = (((_HE, _PI), +1, (_HE, _HE)), ((_PI, _HE), -1, (_HE, _HE)),
                ((_SW, _YA), -1, (_SW, _SW)), ((_YA, _SW), +1, (_SW, _SW)),
                ((_RO, _YA), -1, (_SW, _RO)), ((_YA, _RO), +1, (_SW, _RO)))


def soding_surge_added_mass(ship: Ship) -> float:
    """Söding's (1982) surge added mass estimate ``m / (π sqrt(ρ L³ / m) - 14)`` [kg].

    Söding, H. (1982), *Prediction of ship steering capabilities*, Schiffstechnik 29, 3-29.
    A constant (frequency-independent) value; no surge damping goes with it.

    Parameters
    ----------
    ship : Ship

    Returns
    -------
    float
    """
    m = float(ship.mass_kg)
    den = math.pi * math.sqrt(ship.rho_kg_m3 * ship.lpp_m**3 / m) - 14.0
    if not den > 0:
        raise ValueError(f"ship: Söding's surge estimate needs a slender hull, got π sqrt(ρL³/m) - 14 = {den:g}")
    return m / den


def _embed(ds: xr.Dataset, var: str) -> np.ndarray:
    m5 = ds[var].transpose("omega", "influenced_dof", "radiating_dof").sel(
        influenced_dof=list(_DOFS5), radiating_dof=list(_DOFS5)).values
    out = np.zeros((m5.shape[0], 6, 6))
    out[:, 1:, 1:] = m5
    return out


def _low_exponents(om: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Exponent p of ``B ~ ω^p`` below the grid from its first two points, in [1, 4] (6, 6)."""
    p = np.ones((6, 6))
    b1, b2 = b[0], b[1]
    ok = (b1 * b2 > 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        est = np.log(np.where(ok, b2 / np.where(ok, b1, 1.0), 1.0)) / math.log(om[1] / om[0])
    p[ok] = np.clip(est[ok], 1.0, 4.0)
    return p


def _tail_exponents(om: np.ndarray, b: np.ndarray, n_min: float) -> np.ndarray:
    """Tail exponent n_ij of ``B ~ ω^-n`` (see the module docstring), shape (6, 6)."""
    m = max(5, int(round(_TAIL_FRACTION * om.size)))
    lo = np.log(om[-m:])
    n = np.full((6, 6), float(n_min))
    for i in range(6):
        for j in range(6):
            v = b[-m:, i, j]
            if np.all(v > 0) or np.all(v < 0):
                slope = np.polyfit(lo, np.log(np.abs(v)), 1)[0]
                n[i, j] = max(-slope, float(n_min))
    return n


# ----------------------------------------------------------------------------------------------
# the model
# ----------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class RadiationModel:
    """Cummins-form radiation model of a ship at one forward speed, about G (6 dofs).

    Build it with :meth:`from_ship` (runs the strip theory) or :meth:`from_strip` (from a
    zero-speed :func:`rollkit.hydrodynamics.strip.ship.ship_coefficients` Dataset). See the module
    docstring for the equation of motion, frames, the forward-speed terms and the numerics.

    Attributes
    ----------
    speed_m_s : float
        Forward speed U [m/s].
    offset_m : (float, float, float)
        ``G - O`` = ``(x_G - Lpp/2, 0, KG - T)`` [m]: the shift from the strip theory's
        reference point O to G.
    omega : numpy.ndarray
        Encounter-frequency grid (n_w,) [rad/s].
    added_mass, damping : numpy.ndarray
        STF's A(ω), B(ω) at ``speed_m_s`` about G, (n_w, 6, 6) [kg, kg m, kg m²; kg/s, ...].
    added_mass0, damping0 : numpy.ndarray
        Zero-speed A(ω), B(ω) about G, (n_w, 6, 6).
    a_inf : numpy.ndarray
        A(∞) about G (6, 6), Ogilvie's least-squares constant (zero speed = any speed).
    a_inf_strip : numpy.ndarray
        Zero-speed strip-theory A at the highest grid frequency, about G (6, 6).
    b_inf, c_inf : numpy.ndarray
        Constant speed-dependent damping [kg/s, ...] and stiffness [N/m, ...] about G (6, 6).
    t_cut_s : float
        Kernel cut-off time [s].
    time : numpy.ndarray
        Stored kernel lags (0 to t_cut, step 0.02 s) [s].
    kernel, displacement_kernel : numpy.ndarray
        K(τ) [kg/s², ...] and K_x(τ) [kg/s³, ...] on ``time``, (n_t, 6, 6), about G.
    tail_exponent : numpy.ndarray
        Exponents n of the high-frequency tails ``B ~ ω^-n`` (6, 6), about O (zero speed).
    surge_added_mass_kg : float
        Constant surge added mass [kg].
    """

    speed_m_s: float
    offset_m: tuple[float, float, float]
    omega: np.ndarray
    added_mass: np.ndarray
    damping: np.ndarray
    added_mass0: np.ndarray
    damping0: np.ndarray
    a_inf: np.ndarray
    a_inf_strip: np.ndarray
    b_inf: np.ndarray
    c_inf: np.ndarray
    t_cut_s: float
    time: np.ndarray
    kernel: np.ndarray
    displacement_kernel: np.ndarray
    tail_exponent: np.ndarray
    surge_added_mass_kg: float = 0.0
    ship_name: str = ""
    _nodes: np.ndarray = field(default=None, repr=False, compare=False)
    _b_nodes: np.ndarray = field(default=None, repr=False, compare=False)     # (n, 6, 6) about O
    _low_p: np.ndarray = field(default=None, repr=False, compare=False)       # (6, 6) about O
    _cache: dict = field(default_factory=dict, repr=False, compare=False)

    # -- construction ---------------------------------------------------------------------------

    @classmethod
    def from_ship(cls, ship: Ship, speed_m_s: float = 0.0, *, omega: ArrayLike | None = None,
                  t_cut_s: float = DEFAULT_T_CUT_S, method: str = "frank",
                  tail_min_exponent: float = 3.0, surge_added_mass: float | str = 0.0,
                  quiet: bool = True) -> RadiationModel:
        """Run the zero-speed strip theory on a dense grid and build the model.

        Parameters
        ----------
        ship : Ship
        speed_m_s : float
            Forward speed U [m/s].
        omega : array_like, optional
            Encounter-frequency grid [rad/s] (default :data:`DEFAULT_OMEGA`).
        t_cut_s : float
            Kernel cut-off [s].
        method : {"frank", "lewis"}
            2-D section method of :func:`rollkit.hydrodynamics.strip.ship.ship_coefficients`.
        tail_min_exponent : float
            Lower bound of the high-frequency tail exponent.
        surge_added_mass : float or "soding"
            Constant surge added mass [kg], or Söding's estimate.
        quiet : bool
            Silence the strip theory's warnings (e.g. far-field damping substitutions).

        Returns
        -------
        RadiationModel
        """
        from rollkit.hydrodynamics.strip.ship import ship_coefficients

        om = DEFAULT_OMEGA if omega is None else np.atleast_1d(np.asarray(omega, float))
        with warnings.catch_warnings():
            if quiet:
                warnings.simplefilter("ignore")
            ds = ship_coefficients(ship, om, 0.0, method=method)
        a11 = soding_surge_added_mass(ship) if surge_added_mass == "soding" else surge_added_mass
        return cls.from_strip(ds, speed_m_s, offset_m=(ship.lcg - ship.lpp_m / 2, 0.0, ship.zg_m),
                              t_cut_s=t_cut_s, tail_min_exponent=tail_min_exponent,
                              surge_added_mass=a11, ship_name=ship.name)

    @classmethod
    def from_strip(cls, coefficients: xr.Dataset, speed_m_s: float, offset_m: tuple[float, float, float],
                   *, t_cut_s: float = DEFAULT_T_CUT_S, tail_min_exponent: float = 3.0,
                   surge_added_mass: float | str = 0.0, ship_name: str = "") -> RadiationModel:
        """Build the model from zero-speed strip-theory coefficients about O.

        Parameters
        ----------
        coefficients : xarray.Dataset
            :func:`rollkit.hydrodynamics.strip.ship.ship_coefficients` (or ``strip_coefficients``) at zero
            speed, moments about O = (Lpp/2, 0, T), at least 10 increasing frequencies.
        speed_m_s : float
            Forward speed U [m/s] (the speed terms are added analytically).
        offset_m : (float, float, float)
            ``G - O`` [m] = ``(x_G - Lpp/2, 0, KG - T)``.
        t_cut_s : float
            Kernel cut-off [s], > 0.
        tail_min_exponent : float
            Lower bound of the tail exponent, > 1.
        surge_added_mass : float
            Constant surge added mass [kg], >= 0.
        ship_name : str

        Returns
        -------
        RadiationModel

        Raises
        ------
        ValueError
            Non-zero speed in the Dataset, too few or non-increasing frequencies, NaNs,
            bad cut-off, exponent, speed or offset.
        """
        if float(coefficients.attrs.get("speed_m_s", 0.0)) != 0.0:
            raise ValueError("coefficients: expected zero-speed strip theory (the speed terms are added here)")
        om = np.asarray(coefficients["omega"].values, float)
        if om.ndim != 1 or om.size < 10 or np.any(np.diff(om) <= 0) or om[0] <= 0:
            raise ValueError("coefficients: expected at least 10 increasing encounter frequencies > 0 [rad/s]")
        U = float(speed_m_s)
        if not math.isfinite(U):
            raise ValueError(f"speed_m_s: expected a finite speed [m/s], got {speed_m_s!r}")
        t_cut = float(t_cut_s)
        if not (math.isfinite(t_cut) and t_cut > 0):
            raise ValueError(f"t_cut_s: expected a positive cut-off time [s], got {t_cut_s!r}")
        if not (math.isfinite(tail_min_exponent) and tail_min_exponent > 1):
            raise ValueError(f"tail_min_exponent: expected a finite exponent > 1, got {tail_min_exponent!r}")
        a11 = float(surge_added_mass)
        if not (math.isfinite(a11) and a11 >= 0):
            raise ValueError(f"surge_added_mass: expected a finite mass >= 0 [kg], got {surge_added_mass!r}")
        off = tuple(float(v) for v in offset_m)
        if len(off) != 3 or not all(math.isfinite(v) for v in off):
            raise ValueError(f"offset_m: expected three finite lengths [m], got {offset_m!r}")
        a0 = _embed(coefficients, "added_mass")
        b0 = _embed(coefficients, "radiation_damping")
        a0[:, _SU, _SU] = a11
        if not (np.all(np.isfinite(a0)) and np.all(np.isfinite(b0))):
            raise ValueError("coefficients: added mass or damping contain NaN or inf")

        # frequency nodes: 0, spline-refined grid, geometric tail
        n = _tail_exponents(om, b0, tail_min_exponent)
        fine = np.concatenate([np.linspace(om[k], om[k + 1], _REFINE + 1)[:-1] for k in range(om.size - 1)]
                              + [om[-1:]])
        b_fine = CubicSpline(om, b0, axis=0)(fine)
        n_tail = int(math.ceil(math.log(_TAIL_SPAN) / math.log(_TAIL_RATIO)))
        tail = om[-1] * _TAIL_RATIO ** np.arange(1, n_tail + 1)
        b_tail = b0[-1][None] * (om[-1] / tail[:, None, None]) ** n[None]
        low = np.linspace(0.0, om[0], _LOW_NODES + 1)[:-1]
        p = _low_exponents(om, b0)
        b_low = b0[0][None] * (low[:, None, None] / om[0]) ** p[None]
        nodes = np.concatenate([low, fine, tail])
        b_nodes = np.concatenate([b_low, b_fine, b_tail])

        proto = cls(speed_m_s=U, offset_m=off, omega=om, added_mass=a0, damping=b0, added_mass0=a0,
                    damping0=b0, a_inf=np.zeros((6, 6)), a_inf_strip=a0[-1], b_inf=np.zeros((6, 6)),
                    c_inf=np.zeros((6, 6)), t_cut_s=t_cut, time=np.zeros(1), kernel=np.zeros((1, 6, 6)),
                    displacement_kernel=np.zeros((1, 6, 6)), tail_exponent=n,
                    surge_added_mass_kg=a11, ship_name=ship_name, _nodes=nodes, _b_nodes=b_nodes,
                    _low_p=p)
        # Ogilvie: A∞ from the zero-speed kernel about O
        t = np.arange(0.0, t_cut + 0.5 * _DT_FINE, _DT_FINE)
        k0, kx = proto._kernels_o(t)
        if _FAST:   # the sine transform alone, distinct non-zero elements
            ks = _contract(_filon_parts(t, om, real=False, imag=True)[1], k0)
        else:
            ks = _time_transform(t, k0, om).imag      # ∫ K sin ωt dt, (n_w, 6, 6)
        est = a0 + ks / om[:, None, None]
        use = om * t_cut >= 4 * math.pi
        if use.sum() < 3:
            use = np.ones_like(om, bool)
        a_inf_o = est[use].mean(axis=0)
        a_inf_o[_SU, _SU] = a11

        b_inf_o, c_inf_o = np.zeros((6, 6)), np.zeros((6, 6))
        for (i, j), s, k in _SPEED_PAIRS:
            b_inf_o[i, j] = s * U * a_inf_o[k]
        c_inf_o[_PI, _PI] = -U**2 * a_inf_o[_HE, _HE]
        c_inf_o[_YA, _YA] = -U**2 * a_inf_o[_SW, _SW]

        A_o, B_o = stf_speed_terms(a0, b0, om, U)
        dx, dy, dz = off

        T = transform_matrix(dx, dz, dy)

        def g(m):
            if _FAST:   # T Z Tᵀ by two stacked products (the einsum of reference_transform is slower)
                return np.matmul(np.matmul(T, m), T.T)
            return reference_transform(m, dx, dz, dy)

        return cls(speed_m_s=U, offset_m=off, omega=om, added_mass=g(A_o), damping=g(B_o),
                   added_mass0=g(a0), damping0=g(b0), a_inf=g(a_inf_o), a_inf_strip=g(a0[-1]),
                   b_inf=g(b_inf_o), c_inf=g(c_inf_o), t_cut_s=t_cut, time=t, kernel=g(k0),
                   displacement_kernel=g(kx), tail_exponent=n, surge_added_mass_kg=a11,
                   ship_name=ship_name, _nodes=nodes, _b_nodes=b_nodes, _low_p=p)

    # -- kernels --------------------------------------------------------------------------------

    def _kernels_o(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Zero-speed velocity kernel and displacement kernel about O at lags t, (n_t, 6, 6) each."""
        U = self.speed_m_s
        if _FAST:   # only the parts needed: the real one, the imaginary one at forward speed
            Wr, Wi = _filon_parts(self._nodes, t, real=True, imag=U != 0.0)
            k0 = (2.0 / math.pi) * _contract(Wr, self._b_nodes)
        else:
            W = _filon(self._nodes, t)
            Wi = W.imag
            k0 = (2.0 / math.pi) * np.tensordot(W.real, self._b_nodes, axes=(1, 0))
        kx = np.zeros_like(k0)
        if U == 0.0:
            return k0, kx
        for (i, j), s, k in _SPEED_PAIRS:
            kx[:, i, j] = s * U * k0[:, k[0], k[1]]
        nodes = self._nodes
        for i, k in ((_PI, _HE), (_YA, _SW)):
            b = self._b_nodes[:, k, k]
            ratio = np.empty_like(b)
            ratio[1:] = b[1:] / nodes[1:]
            ratio[0] = ratio[1] if self._low_p[k, k] == 1.0 else 0.0    # B/ω at ω = 0
            kx[:, i, i] = -U**2 * (2.0 / math.pi) * (Wi @ ratio)       # U² L(τ)
        return k0, kx

    def retardation(self, t: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """The kernels K(τ) and K_x(τ) about G at lags ``t`` (exact, not interpolated).

        ``K(τ) = (2/π) ∫_0^∞ B⁰(ω) cos ωτ dω`` (Cummins 1962) from the zero-speed damping
        with the low- and high-frequency extensions; K_x the forward-speed displacement
        kernel (module docstring).

        Parameters
        ----------
        t : array_like
            Lags τ >= 0 [s], shape (n_t,).

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            K [kg/s², kg m/s², kg m²/s²] and K_x [kg/s³, ...], each (n_t, 6, 6), about G.
        """
        tt = np.atleast_1d(np.asarray(t, float))
        if tt.ndim != 1 or not np.all(np.isfinite(tt)) or np.any(tt < 0):
            raise ValueError("t: expected a 1-D array of finite lags >= 0 [s]")
        k0, kx = self._kernels_o(tt)
        dx, dy, dz = self.offset_m
        return reference_transform(k0, dx, dz, dy), reference_transform(kx, dx, dz, dy)

    def kernel_decay(self) -> np.ndarray:
        """``|K_ii(t_cut)| / max_τ |K_ii(τ)|`` for the six diagonal kernels (nan-free, 0 if K_ii ≡ 0).

        Returns
        -------
        numpy.ndarray
            (6,).
        """
        d = np.abs(np.diagonal(self.kernel, axis1=1, axis2=2))     # (n_t, 6)
        peak = d.max(axis=0)
        return np.where(peak > 0, d[-1] / np.where(peak > 0, peak, 1.0), 0.0)

    # -- frequency domain -----------------------------------------------------------------------

    def frequency_response(self, omega: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """A(ω), B(ω) about G that the time-domain model (truncated kernels) responds with.

        ``A = A∞ - C∞/ω² - (1/ω)∫K sin ωt dt - (1/ω²)∫K_x cos ωt dt`` (Ogilvie 1964, with
        the speed terms) and ``B = B∞ + ∫K cos ωt dt - (1/ω)∫K_x sin ωt dt``, integrals over
        ``[0, t_cut]`` of the stored kernels (piecewise linear, Filon weights).

        Parameters
        ----------
        omega : array_like
            Encounter frequencies [rad/s], > 0.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            (n_w, 6, 6) each.
        """
        om = np.atleast_1d(np.asarray(omega, float))
        if om.ndim != 1 or not np.all(np.isfinite(om)) or np.any(om <= 0):
            raise ValueError("omega: expected a 1-D array of finite frequencies > 0 [rad/s]")
        kv = _time_transform(self.time, self.kernel, om)
        kx = _time_transform(self.time, self.displacement_kernel, om)
        w = om[:, None, None]
        A = self.a_inf - self.c_inf / w**2 - kv.imag / w - kx.real / w**2
        B = self.b_inf + kv.real - kx.imag / w
        return A, B

    def constant_coefficients(self, omega_e: float) -> tuple[np.ndarray, np.ndarray]:
        """STF's A and B about G at one encounter frequency (the ``--radiation constant`` model).

        The zero-speed strip integrals are interpolated on the grid (cubic spline) and the
        speed terms are applied exactly at ``omega_e`` (:func:`stf_speed_terms`), then moved
        to G: the exact strip-theory value at the grid frequencies.

        Parameters
        ----------
        omega_e : float
            Encounter frequency [rad/s], within the grid.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            A [kg, kg m, kg m²] and B [kg/s, ...], (6, 6) each, about G.

        Raises
        ------
        ValueError
            If ``omega_e`` is not finite or outside the grid.
        """
        w = float(omega_e)
        if not (math.isfinite(w) and self.omega[0] <= w <= self.omega[-1]):
            raise ValueError(f"omega_e: expected an encounter frequency within "
                             f"[{self.omega[0]:g}, {self.omega[-1]:g}] rad/s, got {omega_e!r}")
        key = ("cs",)
        if key not in self._cache:
            self._cache[key] = (CubicSpline(self.omega, self.added_mass0, axis=0),
                                CubicSpline(self.omega, self.damping0, axis=0))
        sa, sb = self._cache[key]
        dx, dy, dz = self.offset_m
        # back to O for the speed terms (T is invertible: shift by -r), then to G
        a0 = reference_transform(sa(w)[None], -dx, -dz, -dy)
        b0 = reference_transform(sb(w)[None], -dx, -dz, -dy)
        A, B = stf_speed_terms(a0, b0, [w], self.speed_m_s)
        return reference_transform(A[0], dx, dz, dy), reference_transform(B[0], dx, dz, dy)

    # -- time domain ----------------------------------------------------------------------------

    def lag_weights(self, dt: float) -> np.ndarray:
        """Trapezoid-weighted kernels on the lag grid ``k dt``, k = 0..N (N = round(t_cut/dt)).

        Parameters
        ----------
        dt : float
            Simulator time step [s], > 0 and <= t_cut / 10.

        Returns
        -------
        numpy.ndarray
            (N+1, 6, 12): ``[..., :6]`` multiplies the velocity, ``[..., 6:]`` the
            displacement history; ``μ = Σ_k W_k · [ẋ, x](t - k dt)``.
        """
        step = float(dt)
        if not (math.isfinite(step) and 0 < step <= self.t_cut_s / 10):
            raise ValueError(f"dt: expected a time step in (0, {self.t_cut_s / 10:g}] s, got {dt!r}")
        key = ("w", step)
        if key not in self._cache:
            n = int(round(self.t_cut_s / step))
            lags = step * np.arange(n + 1)
            K, Kx = self.retardation(lags)
            w = np.full(n + 1, step)
            w[0] = w[-1] = 0.5 * step
            self._cache[key] = np.concatenate([K, Kx], axis=2) * w[:, None, None]
        return self._cache[key]

    def memory_force(self, velocity_history: ArrayLike, dt: float,
                     displacement_history: ArrayLike | None = None) -> np.ndarray:
        """Memory force ``μ(t) = ∫_0^{t_c} K(τ) ẋ(t-τ) dτ + ∫_0^{t_c} K_x(τ) x(t-τ) dτ`` [N, N m].

        Trapezoidal rule on the lag grid ``τ_k = k dt`` (Cummins 1962). μ has the sign of a
        resistance: the equation of motion is ``(M + A∞) ẍ + B∞ ẋ + C∞ x + μ + ... = F``.

        Parameters
        ----------
        velocity_history : array_like
            ``(batch, n_lag, 6)`` or ``(n_lag, 6)``: ``[b, k]`` = ẋ(t - k dt) about G
            [m/s, rad/s], newest first. Lags beyond ``n_lag`` count as zero (start from
            rest); lags beyond N = round(t_cut/dt) are ignored.
        dt : float
            Time step of the history [s].
        displacement_history : array_like, optional
            Same layout, x(t - k dt) [m, rad]; required when the model has a displacement
            kernel (forward speed).

        Returns
        -------
        numpy.ndarray
            ``(batch, 6)`` (or ``(6,)`` for a 2-D history).
        """
        v = np.asarray(velocity_history, float)
        single = v.ndim == 2
        if single:
            v = v[None]
        if v.ndim != 3 or v.shape[2] != 6 or v.shape[1] < 1:
            raise ValueError(f"velocity_history: expected shape (batch, n_lag, 6), got {np.shape(velocity_history)}")
        W = self.lag_weights(dt)
        n = min(v.shape[1], W.shape[0])
        if not np.all(np.isfinite(v[:, :n])):
            raise ValueError("velocity_history: contains NaN or inf")
        out = np.tensordot(v[:, :n], W[:n, :, :6], axes=([1, 2], [0, 2]))     # (batch, 6)
        if np.any(self.displacement_kernel):
            if displacement_history is None:
                raise ValueError("displacement_history: required at forward speed (displacement kernel)")
            x = np.asarray(displacement_history, float)
            if single:
                x = x[None]
            if x.shape != v.shape:
                raise ValueError(f"displacement_history: expected shape {v.shape}, got {x.shape}")
            if not np.all(np.isfinite(x[:, :n])):
                raise ValueError("displacement_history: contains NaN or inf")
            out = out + np.tensordot(x[:, :n], W[:n, :, 6:], axes=([1, 2], [0, 2]))
        return out[0] if single else out

    def memory(self, dt: float, batch: int = 1) -> RadiationMemory:
        """A ring-buffer :class:`RadiationMemory` for this model.

        Parameters
        ----------
        dt : float
            Simulator step [s].
        batch : int
            Number of runs integrated together.

        Returns
        -------
        RadiationMemory
        """
        return RadiationMemory(self, dt, batch)


def _time_transform(t: np.ndarray, k: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """``∫_0^{t_N} k(t) e^{iωt} dt`` of a piecewise-linear k on ``t``, (n_w, ...) complex."""
    W = _filon(t, omega)                         # (n_w, n_t): roles of t and ω swapped
    return np.tensordot(W, k, axes=(1, 0))


class RadiationMemory:
    """Ring buffer of the velocity (and displacement) history and the memory force.

    ``push`` the state of every step (newest sample = time t), then ``force()`` returns
    μ(t) (:meth:`RadiationModel.memory_force`) by one matrix product over the
    ``N + 1`` lags; samples before the first push are zero (start from rest).

    Parameters
    ----------
    model : RadiationModel
    dt : float
        Simulator step [s].
    batch : int
        Number of runs, >= 1.
    """

    def __init__(self, model: RadiationModel, dt: float, batch: int = 1) -> None:
        if int(batch) != batch or batch < 1:
            raise ValueError(f"batch: expected a positive integer, got {batch!r}")
        W = model.lag_weights(dt)                                   # (N+1, 6, 12)
        cols = np.flatnonzero(np.any(W != 0, axis=(0, 1)))          # state columns used
        if cols.size == 0:
            cols = np.array([0])
        self.model = model
        self.dt = float(dt)
        self.batch = int(batch)
        self.n_lags = W.shape[0]
        self._cols = cols
        self._uses_displacement = bool(np.any(cols >= 6))
        # (6, (N+1)·n_c) so that force = W2 @ window.reshape(-1, batch)
        self._w2 = np.ascontiguousarray(W[:, :, cols].transpose(1, 0, 2).reshape(6, -1))
        self._buf = np.zeros((2 * self.n_lags, cols.size, self.batch))
        self._state = np.zeros((self.batch, 12))
        self._p = 0

    def reset(self) -> None:
        """Forget the history (rest)."""
        self._buf[:] = 0.0
        self._p = 0

    def push(self, velocity: ArrayLike, displacement: ArrayLike | None = None) -> None:
        """Append the state at the new time step.

        Parameters
        ----------
        velocity : array_like
            ``(batch, 6)`` (or ``(6,)`` for batch 1) [m/s, rad/s] about G.
        displacement : array_like, optional
            Same shape [m, rad]; required at forward speed.
        """
        st = self._state
        try:
            st[:, :6] = velocity
            if self._uses_displacement:
                if displacement is None:
                    raise ValueError("displacement: required at forward speed (displacement kernel)")
                st[:, 6:] = displacement
        except (ValueError, TypeError) as error:
            if "required" in str(error):
                raise
            raise ValueError(f"velocity, displacement: expected shape ({self.batch}, 6): {error}") from None
        s = st[:, self._cols]                                       # (batch, n_c)
        if not np.isfinite(s).all():
            raise ValueError("velocity, displacement: contain NaN or inf")
        n = self.n_lags
        p = self._p - 1
        if p < 0:
            p += n
        self._p = p
        self._buf[p] = s.T
        self._buf[p + n] = s.T

    def force(self) -> np.ndarray:
        """The memory force μ(t) at the newest sample, ``(batch, 6)`` [N, N m]."""
        window = self._buf[self._p:self._p + self.n_lags]           # contiguous (N+1, n_c, batch)
        return (self._w2 @ window.reshape(-1, self.batch)).T
