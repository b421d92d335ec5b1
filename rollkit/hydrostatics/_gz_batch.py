"""Fast path of :func:`rollkit.hydrostatics.static.gz_in_waves`: all (crest, heel) balances at once.

The reference path of :mod:`rollkit.hydrostatics.static` tabulates the section integrals as
piecewise polynomials of the water level (its ``_Table``) with an ``(H, S, K, M)`` mask of
which edge crosses which interval (``O(M²)`` work per heel and station), then iterates Newton
on the whole batch in NumPy, each step a global sorted search and a gather of twelve
coefficients. Here the same table and the same Newton iteration are computed with less work:

* **Tabulation by edge spans.** Edge ``e`` of a heeled section (heights ``v_min <= v_max``) is
  cut by the waterline on exactly the intervals ``k`` of the sorted vertex heights ``lo`` with
  ``v_min <= lo_k`` and ``v_max >= lo_{k+1}``: a contiguous run from the first place of
  ``v_min``'s height in ``lo`` to (excluding) the last place of ``v_max``'s — exact searches,
  ties included, read off the sort's permutation. Each edge adds its crossing's power sums to
  the intervals of its run only: ``O(M)`` intervals times the (few) edges crossing each,
  instead of ``O(M²)``. The coefficients are the reference table's (same formulas, the sums
  in another order). The compiled form sorts each station's vertices by insertion from the
  previous heel's order (a few moves between neighbouring heels).
* **Newton per condition.** Each (crest, heel) member's iteration depends on itself only, so it
  is run to convergence member by member with the reference's steps (exact 2 x 2 Jacobian from
  the waterline breadth, the dry and flat fall-backs, steps limited to half the hull depth)
  (so, but for rounding at the tolerance, the same iterations). Heel by heel: the heel's table (a few hundred kB,
  it stays in cache), then every crest position's balance on it; the water level's interval
  at each station is found by walking from the previous evaluation's. At convergence one
  more pass gathers the nine integrals the stability needs.

With numba (``ROLLKIT_NO_NUMBA`` unset) both loops run compiled (:func:`tabulate`,
:func:`solve`). Without it the tabulation by edge spans runs vectorised in NumPy
(:func:`tabulate_numpy`; for few crest positions the reference's direct clipping is kept) and
:mod:`rollkit.hydrostatics.static` iterates with its reference NumPy Newton on that table. Either way the results equal the reference path's to rounding
(tests/test_gz_batch.py).
"""

from __future__ import annotations

import os

import numpy as np

#: number of coefficients per interval: B0 B1 Saa Sab Sbb Saaa Saab Sabb Sbbb A Mxi Mv
N_COEF = 12
#: number of integrals :func:`solve` returns per member (``sums[:, i]``)
SUMS = ("volume", "moment_x", "m_xi", "m_v", "awp", "awp_x", "awp_xx", "b1", "b2")


# ---------------------------------------------------------------------- kernels (plain Python source)
def _find(row: np.ndarray, w: float, j: int) -> int:  # pragma: no cover - compiled
    """Last index ``i`` with ``row[i] <= w`` in the sorted 1-D ``row`` (-1 if none), walking from ``j``.

    Equal to ``searchsorted(row, w, 'right') - 1`` for any start ``j`` in ``[-1, len(row))``;
    a start near the answer (the previous evaluation's) makes it a step or two.
    """
    n = row.shape[0]
    while j + 1 < n and row[j + 1] <= w:
        j += 1
    while j >= 0 and row[j] > w:
        j -= 1
    return j


def _tab_heel_py(y: np.ndarray, z: np.ndarray, c: float, s: float, perm: np.ndarray, lo: np.ndarray,
                 coef: np.ndarray, xi0: np.ndarray, v0: np.ndarray, pos: np.ndarray, first: np.ndarray,
                 last: np.ndarray) -> None:  # pragma: no cover - compiled
    """Table of one heel: ``lo (S, M)``, ``coef (S, M, 12)`` for full polygons ``y, z (S, M)``.

    ``perm (S, M)`` holds each station's vertex order by height: read as the starting guess
    (an insertion sort from it is a few moves for a neighbouring heel) and left sorted for
    this heel. ``xi0, v0, pos, first, last (M,)`` are work space.
    """
    S, M = y.shape
    for st in range(S):
        for e in range(M):
            xi0[e] = c * y[st, e] - s * z[st, e]
            v0[e] = s * y[st, e] + c * z[st, e]
        p = perm[st]
        for i in range(1, M):                      # insertion sort of the vertex order
            q = p[i]
            vq = v0[q]
            k = i - 1
            while k >= 0 and v0[p[k]] > vq:
                p[k + 1] = p[k]
                k -= 1
            p[k + 1] = q
        lo_s = lo[st]
        for k in range(M):
            lo_s[k] = v0[p[k]]
            pos[p[k]] = k
        # first and last place of each run of equal heights: exact sorted searches for the
        # heights of the vertices themselves (left search = first, right search - 1 = last)
        first[0] = 0
        for k in range(1, M):
            first[k] = first[k - 1] if lo_s[k] == lo_s[k - 1] else k
        last[M - 1] = M - 1
        for k in range(M - 2, -1, -1):
            last[k] = last[k + 1] if lo_s[k] == lo_s[k + 1] else k
        cf = coef[st]
        cf[:, :] = 0.0
        for e in range(M):
            e1 = e + 1 if e + 1 < M else 0
            dv = v0[e1] - v0[e]
            if dv == 0.0:
                continue
            r_e = (xi0[e1] - xi0[e]) / dv
            if dv > 0.0:
                sg, k0, k1 = 1.0, first[pos[e]], last[pos[e1]]
            else:
                sg, k0, k1 = -1.0, first[pos[e1]], last[pos[e]]
            rr = r_e * r_e
            rrr = rr * r_e
            for k in range(k0, k1):
                alpha = xi0[e] + (lo_s[k] - v0[e]) * r_e
                ma = sg * alpha
                ma2 = ma * alpha
                cf[k, 0] += ma
                cf[k, 1] += sg * r_e
                cf[k, 2] += ma2
                cf[k, 3] += ma * r_e
                cf[k, 4] += sg * rr
                cf[k, 5] += ma2 * alpha
                cf[k, 6] += ma2 * r_e
                cf[k, 7] += ma * rr
                cf[k, 8] += sg * rrr
        a_cum = 0.0
        mxi_cum = 0.0
        mv_cum = 0.0
        for k in range(M):
            cf[k, 9] = a_cum
            cf[k, 10] = mxi_cum
            cf[k, 11] = mv_cum
            d = lo_s[k + 1] - lo_s[k] if k + 1 < M else 0.0
            B0 = cf[k, 0]
            B1 = cf[k, 1]
            d2 = d * d
            d3 = d2 * d
            dA = B0 * d + B1 * d2 / 2
            a_cum += dA
            mxi_cum += 0.5 * (cf[k, 2] * d + cf[k, 3] * d2 + cf[k, 4] * d3 / 3)
            mv_cum += lo_s[k] * dA + B0 * d2 / 2 + B1 * d3 / 3


def _tabulate_py(y: np.ndarray, z: np.ndarray, ch: np.ndarray, sh: np.ndarray, lo_out: np.ndarray,
                 coef_out: np.ndarray) -> None:  # pragma: no cover - compiled
    """Fill ``lo_out (H, S, M)`` and ``coef_out (H, S, M, 12)`` for full polygons ``y, z (S, M)``."""
    S, M = y.shape
    perm = np.empty((S, M), dtype=np.int64)
    for st in range(S):
        for e in range(M):
            perm[st, e] = e
    xi0, v0 = np.empty(M), np.empty(M)
    pos, first, last = np.empty(M, np.int64), np.empty(M, np.int64), np.empty(M, np.int64)
    for h in range(ch.shape[0]):
        _tab_heel(y, z, ch[h], sh[h], perm, lo_out[h], coef_out[h], xi0, v0, pos, first, last)


def _solve_py(y: np.ndarray, z: np.ndarray, ch: np.ndarray, sh: np.ndarray, X: np.ndarray, W: np.ndarray,
              zeta: np.ndarray, w_init: np.ndarray, tau_init: np.ndarray, volume: float, target_m: float,
              tol: float, lpp: float, depth: float, half: float, max_iter: int, w0_out: np.ndarray,
              tau_out: np.ndarray, its_out: np.ndarray, f_out: np.ndarray,
              sums_out: np.ndarray) -> int:  # pragma: no cover - compiled
    """Newton on volume and LCB lever for every (crest, heel); returns the number that failed.

    Heel by heel: the heel's table (:func:`_tab_heel_py`, kept in cache), then every crest
    position's balance on it. ``y, z (S, M)`` full polygons, ``ch, sh (H,)`` cosine and sine
    of the heels, ``X`` station levers ``x - x_ref`` and ``W`` quadrature weights (S,),
    ``zeta (C, S)`` the wave, ``w_init, tau_init (H,)``. Writes ``w0_out, tau_out, its_out
    (C, H)``, the last residuals ``f_out (C, H, 2)`` and, for the converged members,
    ``sums_out (C, H, 9)`` (:data:`SUMS`).
    """
    C = zeta.shape[0]
    H = ch.shape[0]
    S, M = y.shape
    lim = 0.5 * depth
    n_failed = 0
    perm = np.empty((S, M), dtype=np.int64)
    for st in range(S):
        for e in range(M):
            perm[st, e] = e
    lo = np.empty((S, M))
    coef = np.empty((S, M, N_COEF))
    xi0, v0 = np.empty(M), np.empty(M)
    pos, first, last = np.empty(M, np.int64), np.empty(M, np.int64), np.empty(M, np.int64)
    hint = np.zeros(S, dtype=np.int64)               # last interval found at each station
    for h in range(H):
        _tab_heel(y, z, ch[h], sh[h], perm, lo, coef, xi0, v0, pos, first, last)
        for ci in range(C):
            w0 = w_init[h]
            tau = tau_init[h]
            converged = False
            its = 0
            f1 = 0.0
            f2 = 0.0
            for it in range(max_iter + 1):
                sa = 0.0
                sax = 0.0
                j11 = 0.0
                j12 = 0.0
                j22 = 0.0
                for s in range(S):
                    w = w0 + tau * X[s] + zeta[ci, s]
                    row = lo[s]
                    j = _find(row, w, hint[s])
                    hint[s] = j
                    if j < 0:
                        continue
                    cf = coef[s, j]
                    u = w - row[j]
                    A = cf[9] + cf[0] * u + cf[1] * (u * u) / 2
                    b = cf[0] + cf[1] * u
                    sa += A * W[s]
                    sax += (A * X[s]) * W[s]
                    bx = b * X[s]
                    j11 += b * W[s]
                    j12 += bx * W[s]
                    j22 += (bx * X[s]) * W[s]
                f1 = sa - volume
                f2 = sax - target_m
                its = it
                if abs(f1) <= tol * volume and abs(f2) <= tol * volume * lpp:
                    converged = True
                    break
                if it == max_iter:
                    break
                det = j11 * j22 - j12 * j12
                dry = j11 <= 1e-12 * depth * lpp
                flat = (not dry) and det <= 1e-10 * j11 * max(j22, 1e-300)
                dw = 0.0
                dt = 0.0
                if dry:
                    dw = -np.sign(f1) * depth / 4.0
                elif flat:
                    dw = -f1 / j11
                else:
                    dw = -(j22 * f1 - j12 * f2) / det
                    dt = -(j11 * f2 - j12 * f1) / det
                scale = min(1.0, lim / max(abs(dw), 1e-300))
                scale = min(scale, lim / max(abs(dt) * 2.0 * half, 1e-300))
                w0 += scale * dw
                tau += scale * dt
            w0_out[ci, h] = w0
            tau_out[ci, h] = tau
            its_out[ci, h] = its
            f_out[ci, h, 0] = f1
            f_out[ci, h, 1] = f2
            if not converged:
                n_failed += 1
                continue
            out = sums_out[ci, h]
            out[:] = 0.0
            for s in range(S):
                w = w0 + tau * X[s] + zeta[ci, s]
                row = lo[s]
                j = _find(row, w, hint[s])
                if j < 0:
                    continue
                cf = coef[s, j]
                u = w - row[j]
                u2 = u * u
                u3 = u2 * u
                B0 = cf[0]
                B1 = cf[1]
                A = cf[9] + B0 * u + B1 * u2 / 2
                m_v = cf[11] + row[j] * (B0 * u + B1 * u2 / 2) + B0 * u2 / 2 + B1 * u3 / 3
                m_xi = cf[10] + 0.5 * (cf[2] * u + cf[3] * u2 + cf[4] * u3 / 3)
                b = B0 + B1 * u
                b1 = 0.5 * (cf[2] + 2 * cf[3] * u + cf[4] * u2)
                b2 = (cf[5] + 3 * cf[6] * u + 3 * cf[7] * u2 + cf[8] * u3) / 3
                ws = W[s]
                xs = X[s]
                bx = b * xs
                out[0] += A * ws
                out[1] += (A * xs) * ws
                out[2] += m_xi * ws
                out[3] += m_v * ws
                out[4] += b * ws
                out[5] += bx * ws
                out[6] += (bx * xs) * ws
                out[7] += b1 * ws
                out[8] += b2 * ws
    return n_failed


# plain-Python names the kernels call (replaced by their compiled forms when numba is in use)
_tab_heel = _tab_heel_py


# ---------------------------------------------------------------------- compilation (optional)
def _compile():
    if os.environ.get("ROLLKIT_NO_NUMBA", "").strip().lower() in ("1", "true", "yes", "on"):
        return None, None
    try:
        import numba
    except ImportError:
        return None, None
    jit = numba.njit(cache=True, nogil=True, error_model="numpy")
    g = globals()
    g["_find"] = jit(_find)
    g["_tab_heel"] = jit(_tab_heel_py)
    return jit(_tabulate_py), jit(_solve_py)


_TABULATE, _SOLVE = _compile()


def available() -> bool:
    """Whether the compiled kernels are in use (numba present and ``ROLLKIT_NO_NUMBA`` unset)."""
    return _SOLVE is not None


# ---------------------------------------------------------------------- entry points
def rotated_edges(ch: np.ndarray, sh: np.ndarray, y: np.ndarray, z: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The section polygons' edges in the heeled frame (the reference table's and the NumPy fast path's).

    ``ch``, ``sh`` broadcast against ``(S, M)`` polygons ``y``, ``z`` [m]. Returns the start
    vertices' transverse ``xi0`` and vertical ``v0`` coordinates, the end vertices' ``v1``, the
    edges' rise ``dv``, whether they slope (``dv != 0``) and their ``dxi/dv`` (0 where level).
    """
    xi0 = ch * y - sh * z
    v0 = sh * y + ch * z
    xi1 = np.roll(xi0, -1, axis=-1)
    v1 = np.roll(v0, -1, axis=-1)
    dv = v1 - v0
    sloped = dv != 0.0
    r = np.where(sloped, (xi1 - xi0) / np.where(sloped, dv, 1.0), 0.0)
    return xi0, v0, v1, dv, sloped, r


def tabulate(y: np.ndarray, z: np.ndarray, heel: np.ndarray, compiled: bool | None = None
             ) -> tuple[np.ndarray, np.ndarray]:
    """The reference table's intervals and coefficients, by edge spans.

    Parameters
    ----------
    y, z : numpy.ndarray
        ``(S, M)`` full (mirrored, counter-clockwise) section polygons [m].
    heel : numpy.ndarray
        ``(H,)`` heel angles [rad].
    compiled : bool, optional
        Use the compiled kernel (default: when available); ``False`` the NumPy form
        :func:`tabulate_numpy`.

    Returns
    -------
    lo : numpy.ndarray
        ``(H, S, M)`` sorted vertex heights, the lower ends of the intervals [m].
    coef : numpy.ndarray
        ``(H, S, M, 12)`` per interval: the crossings' power sums ``B0 B1 Saa Sab Sbb Saaa
        Saab Sabb Sbbb`` and the area [m²] and moments ``∫ξ dA``, ``∫v dA`` [m³] below its
        lower end (as ``static._Table.coef``).
    """
    use = available() if compiled is None else compiled
    if not use:
        return tabulate_numpy(y, z, heel)
    if _TABULATE is None:
        raise RuntimeError("_gz_batch: numba is not available (use the NumPy path)")
    y = np.ascontiguousarray(y, float)
    z = np.ascontiguousarray(z, float)
    S, M = y.shape
    lo = np.empty((heel.size, S, M))
    coef = np.empty((heel.size, S, M, N_COEF))
    _TABULATE(y, z, np.ascontiguousarray(np.cos(heel)), np.ascontiguousarray(np.sin(heel)), lo, coef)
    return lo, coef


def tabulate_numpy(y: np.ndarray, z: np.ndarray, heel: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`tabulate` vectorised in NumPy (no numba): every (edge, interval) pair of the spans at once.

    Parameters and returns as :func:`tabulate`.
    """
    H = heel.size
    S, M = y.shape
    xi0, v0, v1, dv, sloped, r = rotated_edges(np.cos(heel)[:, None, None], np.sin(heel)[:, None, None], y, z)
    sgn = np.sign(dv)
    rows = H * S
    v2 = v0.reshape(rows, M)
    order = np.argsort(v2, axis=-1, kind="stable")
    lo2 = np.take_along_axis(v2, order, axis=-1)            # sorted heights per row
    lo = lo2.reshape(H, S, M)
    pos = np.empty_like(order)                              # vertex -> its place in the sorted row
    np.put_along_axis(pos, order, np.broadcast_to(np.arange(M), (rows, M)), axis=-1)
    # exact sorted searches for heights that are entries of the row: the first and last place
    # of each run of equal heights (ties included, as the reference mask's comparisons)
    idx = np.broadcast_to(np.arange(M), (rows, M))
    new_run = np.concatenate([np.ones((rows, 1), bool), lo2[:, 1:] != lo2[:, :-1]], axis=-1)
    first_of_run = np.maximum.accumulate(np.where(new_run, idx, 0), axis=-1)
    end_run = np.concatenate([lo2[:, 1:] != lo2[:, :-1], np.ones((rows, 1), bool)], axis=-1)
    last_of_run = (M - 1) - np.maximum.accumulate(np.where(end_run[:, ::-1], idx, 0), axis=-1)[:, ::-1]
    up = (dv > 0.0).reshape(rows, M)
    pos1 = np.roll(pos, -1, axis=-1)                        # place of each edge's end vertex
    p_min = np.where(up, pos, pos1)
    p_max = np.where(up, pos1, pos)
    k_left = np.take_along_axis(first_of_run, p_min, axis=-1).ravel()
    k_right = np.take_along_axis(last_of_run, p_max, axis=-1).ravel()
    n = np.where(sloped.ravel(), np.maximum(k_right - k_left, 0), 0)
    edge = np.repeat(np.arange(rows * M), n)               # flat (row, e) of each pair
    first = np.repeat(np.cumsum(n) - n, n)
    k = k_left[edge] + (np.arange(edge.size) - first)      # interval of each pair
    row = edge // M
    slot = row * M + k                                     # flat (row, k) target
    lo_k = lo2.ravel()[slot]
    r_e = r.ravel()[edge]
    sg = sgn.ravel()[edge]
    alpha = xi0.ravel()[edge] + (lo_k - v0.ravel()[edge]) * r_e
    ma = sg * alpha
    ma2 = ma * alpha
    rr = r_e * r_e
    size = rows * M
    acc = lambda q: np.bincount(slot, weights=q, minlength=size)
    B0, B1 = acc(ma), acc(sg * r_e)
    Saa, Sab, Sbb = acc(ma2), acc(ma * r_e), acc(sg * rr)
    Saaa, Saab, Sabb, Sbbb = acc(ma2 * alpha), acc(ma2 * r_e), acc(ma * rr), acc(sg * (rr * r_e))
    B0, B1, Saa, Sab, Sbb, Saaa, Saab, Sabb, Sbbb = (q.reshape(rows, M) for q in
                                                     (B0, B1, Saa, Sab, Sbb, Saaa, Saab, Sabb, Sbbb))
    d = np.concatenate([np.diff(lo2, axis=-1), np.zeros((rows, 1))], axis=-1)
    dA = B0 * d + B1 * d**2 / 2
    dMxi = 0.5 * (Saa * d + Sab * d**2 + Sbb * d**3 / 3)
    dMv = lo2 * dA + B0 * d**2 / 2 + B1 * d**3 / 3
    cum = lambda q: np.concatenate([np.zeros((rows, 1)), np.cumsum(q, -1)[:, :-1]], -1)
    coef = np.stack([B0, B1, Saa, Sab, Sbb, Saaa, Saab, Sabb, Sbbb, cum(dA), cum(dMxi), cum(dMv)], -1)
    return lo, coef.reshape(H, S, M, N_COEF)


def solve(y: np.ndarray, z: np.ndarray, heel: np.ndarray, X: np.ndarray, W: np.ndarray, zeta: np.ndarray,
          w_init: np.ndarray, tau_init: np.ndarray, volume: float, target_m: float, tol: float,
          lpp: float, depth: float, half: float, max_iter: int
          ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, int]:
    """Free sinkage and trim of every (crest, heel), compiled (requires numba).

    Parameters
    ----------
    y, z : numpy.ndarray
        ``(S, M)`` full (mirrored, counter-clockwise) section polygons [m].
    heel : numpy.ndarray
        ``(H,)`` heel angles [rad].
    X, W : numpy.ndarray
        ``(S,)`` station levers ``x - x_ref`` [m] and quadrature weights [m].
    zeta : numpy.ndarray
        ``(C, S)`` wave elevation at the stations for each crest position [m].
    w_init, tau_init : numpy.ndarray
        ``(H,)`` starting water level at ``x_ref`` [m] and slope ``τ`` [-].
    volume, target_m : float
        Displaced volume [m³] and its moment about ``x_ref``, ``∇ (x_G - x_ref)`` [m⁴].
    tol, lpp, depth, half : float
        Relative tolerance, Lpp [m], hull depth [m] and half the longer end lever [m]
        (as ``static._balance``).
    max_iter : int
        Newton iterations allowed.

    Returns
    -------
    w0, tau : numpy.ndarray
        ``(C, H)`` water level at ``x_ref`` [m] and slope [-].
    its : numpy.ndarray
        ``(C, H)`` Newton iterations taken (int).
    f : numpy.ndarray
        ``(C, H, 2)`` last residuals: volume [m³] and its moment [m⁴].
    sums : numpy.ndarray
        ``(C, H, 9)`` the integrals :data:`SUMS` at the equilibrium (undefined where failed).
    n_failed : int
        Members that did not converge.
    """
    if _SOLVE is None:
        raise RuntimeError("_gz_batch: numba is not available (use the NumPy path)")
    C, H = zeta.shape[0], heel.size
    w0 = np.empty((C, H))
    tau = np.empty((C, H))
    its = np.empty((C, H), dtype=np.int64)
    f = np.empty((C, H, 2))
    sums = np.empty((C, H, len(SUMS)))
    c = np.ascontiguousarray
    n_failed = _SOLVE(c(y, float), c(z, float), c(np.cos(heel)), c(np.sin(heel)), c(X, float), c(W, float),
                      c(zeta, float),
                      c(np.broadcast_to(w_init, (H,)), float), c(np.broadcast_to(tau_init, (H,)), float),
                      float(volume), float(target_m), float(tol), float(lpp), float(depth), float(half),
                      int(max_iter), w0, tau, its, f, sums)
    return w0, tau, its, f, sums, int(n_failed)
