"""Hydrostatic and Froude–Krylov forces of an irregular sea on the instantaneous wetted hull.

:class:`rollkit.hydrostatics.pressure.HullPressure` integrates the Wheeler-stretched pressure of
one Airy wave, ``p/ρg = -z + ζ e^{k(z-ζ)}``, in closed form (its module docstring). A sea of
many components, ``p/ρg = -z + Σ_i ζ_i e^{k_i (z - ζ)}``, is brought to a few exponentials by
:func:`rollkit.core.seas.exponential_basis`: ``Σ_i ζ_i e^{k_i η} ≈ Σ_j c_j e^{κ_j η}`` per station,
``c_j = Σ_i W_ij ζ_i`` (``Σ_j c_j = ζ``, the local elevation) and their slopes ``d_j = ∂c_j/∂X``.
With η = v - w measured from the local surface (w the station's level, ζ included), the
pressure gradient is

    -∂p/∂v = ρ g (1 - Σ_j κ_j c_j e^{κ_j η}),   -∂p/∂X = -ρ g Σ_j (d_j - κ_j c_j ζ_X) e^{κ_j η},

so that, with the integrals of :mod:`rollkit.hydrostatics.pressure` taken at each ``κ_j``
(``I0_j = ∫∫ e^{κ_j η} dA``, ``I1_j``, ``I2_j``) and ``g_j = d_j - κ_j c_j ζ_X``,

    f_z  = ρ g [A - Σ_j κ_j c_j I0_j]
    m_x  = ρ g [(m_ξ - ξ_G A) - Σ_j κ_j c_j (I1_j - ξ_G I0_j)]
    f_x  = -ρ g Σ_j g_j I0_j
    m_yx = -ρ g Σ_j g_j (I2_j + (w - v_G) I0_j)
    m_z  = ρ g Σ_j g_j (I1_j - ξ_G I0_j)

and the tilt of the vertical forces' arm ``(m_η + (w - v_G) A) - Σ_j κ_j c_j (I2_j + (w - v_G) I0_j)``
(the pitch term of :meth:`HullPressure.forces` with ``tilt_arm=True``). With one basis
exponential ``κ = k``, ``c = ζ`` and ``d = ζ_X`` these are :mod:`rollkit.hydrostatics.pressure`'s
Wheeler formulas exactly (tests). Wheeler stretching only.

:func:`sea_forces` is the NumPy reference (one :meth:`HullPressure.forces` call per basis
exponential for the sectional integrals, combined per station); :func:`sea_forces_compiled` the
same in one compiled pass over the edges (numba), all basis exponentials per edge.
"""

from __future__ import annotations

import math
import os

import numpy as np

from rollkit.hydrostatics import pressure as _p

__all__ = ["available", "sea_forces", "sea_forces_compiled"]


def sea_forces(hp: "_p.HullPressure", heave_m: np.ndarray, roll_rad: np.ndarray, pitch_rad: np.ndarray,
               zeta_m: np.ndarray, zeta_x: np.ndarray, kappa_rad_m: np.ndarray, c_m: np.ndarray,
               d: np.ndarray) -> np.ndarray:
    """``(fx, fz, mx, my, mz)`` [N, N m] about G of a batch in an irregular sea (NumPy reference).

    Parameters
    ----------
    hp
        The hull's pressure integrator.
    heave_m, roll_rad, pitch_rad
        ``(batch,)`` pose (as :meth:`HullPressure.forces`; pitch total, the loading's included).
    zeta_m, zeta_x
        ``(batch, stations)`` local elevation ``ζ = Σ_j c_j`` [m] and its slope along the ship.
    kappa_rad_m
        ``(J,)`` basis wave numbers [rad/m].
    c_m, d
        ``(batch, stations, J)`` basis amplitudes [m] and their slopes [-].

    Returns
    -------
    numpy.ndarray
        ``(5, batch)``; the arm's tilt by the pitch included (``tilt_arm=True``).
    """
    heave = np.asarray(heave_m, float)
    roll = np.asarray(roll_rad, float)
    pitch = np.asarray(pitch_rad, float)
    calm = hp.forces(heave, roll, pitch, zeta_m, None, 0.0, smith=False, tilt_arm=True, per_station=True).station
    area, m_xi, meta, w = calm["area"], calm["m_xi"], calm["i2"], calm["w"]
    xi_g = (-hp.kg * np.sin(roll))[:, None]
    v_g = (hp.kg * np.cos(roll))[:, None]
    arm = w - v_g
    fz = area.copy()
    mx = m_xi - xi_g * area
    mv = meta + arm * area
    fx = np.zeros_like(area)
    myv = np.zeros_like(area)
    mz = np.zeros_like(area)
    for j, kap in enumerate(np.asarray(kappa_rad_m, float)):
        st = hp.forces(heave, roll, pitch, zeta_m, zeta_x, float(kap), smith=True, tilt_arm=True,
                       per_station=True).station
        i0, i1, i2 = st["i0"], st["i1"], st["i2"]
        kc = kap * c_m[:, :, j]
        fz -= kc * i0
        mx -= kc * (i1 - xi_g * i0)
        mv -= kc * (i2 + arm * i0)
        g = d[:, :, j] - kc * zeta_x
        fx -= g * i0
        myv -= g * (i2 + arm * i0)
        mz += g * (i1 - xi_g * i0)
    W = hp.weights
    res = np.empty((5, heave.size))
    res[0] = fx @ W
    res[1] = fz @ W
    res[2] = mx @ W
    res[3] = -(fz @ hp._wx) - (pitch[:, None] * mv) @ W + myv @ W
    res[4] = mz @ W
    return res * (hp.rho * hp.g)


def _sea_py(geom, stn, cst, tab, heave, roll, pitch, zeta, zx, kappa, cj, dj, out):  # pragma: no cover - compiled
    """Compiled :func:`sea_forces`: every basis exponential's moments in one pass over the edges.

    The geometry, station and constant arrays are :class:`HullPressure`'s packed ones (as the
    lean kernel's, :func:`rollkit.hydrostatics.pressure._lean_py`); ``tab`` its series table. Per edge
    and basis exponential the moments ``e^{κ b0} E_n(c)``: Taylor series of ``E_2`` and ``e^c`` with
    the downward recurrence for ``|c| < 0.5`` (series length by the c-terms criterion: per basis
    exponential for the ordinary edges, whose ``|c| ≤ κ L_cap``, per edge for the long ones), the
    upward recurrence above.
    """
    nb = heave.shape[0]
    ns = geom.shape[1]
    nv = geom.shape[2]
    nj = kappa.shape[0]
    kg = cst[0]
    eps2 = cst[1]
    dgk = cst[2]
    xrl = cst[3]
    rg = cst[4]
    n_max = int(cst[6]) + 2
    lcap = cst[5]
    # series length per basis exponential for the ordinary edges (|c| <= kappa L_cap, the lean
    # kernel's rule); the long edges (flat bottom, deck) search their own
    nt_fix = np.empty(nj, np.int64)
    for j in range(nj):
        cc = kappa[j] * lcap
        nt = 1
        while nt < n_max - 2 and cc >= tab[1, nt]:
            nt += 1
        nt_fix[j] = nt + 2
    e0 = np.empty(nj)
    i0 = np.empty(nj)
    i12 = np.empty(nj)
    i2 = np.empty(nj)
    total = 0.0
    for b in range(nb):
        cp = math.cos(roll[b])
        sp = math.sin(roll[b])
        th = pitch[b]
        lvl = kg * cp + dgk - heave[b] + th * xrl
        xi_g = -kg * sp
        v_g = kg * cp
        t_fx = 0.0
        t_fz = 0.0
        t_mx = 0.0
        t_my = 0.0
        t_mz = 0.0
        for s in range(ns):
            ws = th * stn[0, s] + lvl + zeta[b, s]
            area2 = 0.0
            mxi6 = 0.0
            meta = 0.0
            for j in range(nj):
                i0[j] = 0.0
                i12[j] = 0.0
                i2[j] = 0.0
            y = geom[0, s, 0]
            z = geom[1, s, 0]
            xi0 = cp * y - sp * z
            eta0 = (sp * y + cp * z) - ws
            b0 = eta0 if not eta0 > 0.0 else 0.0
            for j in range(nj):
                e0[j] = math.exp(kappa[j] * b0)
            for v in range(1, nv):
                y = geom[0, s, v]
                z = geom[1, s, v]
                xi1 = cp * y - sp * z
                eta1 = (sp * y + cp * z) - ws
                b1 = eta1 if not eta1 > 0.0 else 0.0
                db = b1 - b0
                if db != 0.0:
                    dv = eta1 - eta0
                    r = (xi1 - xi0) * dv / (dv * dv + eps2)
                    a0 = xi0 - (eta0 - b0) * r
                    da = r * db
                    a1 = a0 + da
                    q0 = a0 + a1
                    area2 += q0 * db
                    mxi6 += (q0 * a1 + a0 * a0) * db
                    meta += ((a0 * b0 + 0.5 * (a0 * db + da * b0)) + (1.0 / 3.0) * da * db) * db
                    for j in range(nj):
                        k = kappa[j]
                        c = k * db
                        ac = abs(c)
                        ej = e0[j]
                        if ac < 0.5:
                            if geom[2, s, v] != 0.0:     # a long edge: its own series length
                                nt = 1
                                while nt < n_max - 2 and ac >= tab[1, nt]:
                                    nt += 1
                                nt += 2
                            else:
                                nt = nt_fix[j]
                            p2 = 0.0
                            q = 0.0
                            for t in range(nt - 1, -1, -1):
                                p2 = p2 * c + tab[0, t]
                                q = q * c + tab[2, t]
                            f2 = ej * p2
                            e1 = ej * q
                            f1 = (e1 - c * f2) * 0.5
                            f0 = e1 - c * f1
                        else:
                            e1 = math.exp(k * b1)
                            inv = 1.0 / c
                            f0 = (e1 - ej) * inv
                            f1 = (e1 - f0) * inv
                            f2 = (e1 - 2.0 * f1) * inv
                        g0 = a0 * f0 + da * f1
                        g1 = a0 * f1 + da * f2
                        i0[j] += g0 * db
                        i12[j] += (a0 * g0 + da * g1) * db
                        i2[j] += (b0 * g0 + db * g1) * db
                        e0[j] = e1
                xi0 = xi1
                eta0 = eta1
                b0 = b1
            area = 0.5 * area2
            m_xi = (1.0 / 6.0) * mxi6
            arm = ws - v_g
            fz = area
            mx = m_xi - xi_g * area
            mv = meta + arm * area
            fx = 0.0
            myv = 0.0
            mz = 0.0
            zxs = zx[b, s]
            for j in range(nj):
                ii0 = i0[j]
                ii1 = 0.5 * i12[j]
                ii2 = i2[j]
                kc = kappa[j] * cj[b, s, j]
                fz -= kc * ii0
                mx -= kc * (ii1 - xi_g * ii0)
                mv -= kc * (ii2 + arm * ii0)
                gj = dj[b, s, j] - kc * zxs
                fx -= gj * ii0
                myv -= gj * (ii2 + arm * ii0)
                mz += gj * (ii1 - xi_g * ii0)
            W = stn[1, s]
            t_fz += fz * W
            t_mx += mx * W
            t_my -= fz * stn[2, s]
            t_my -= th * mv * W
            t_my += myv * W
            t_fx += fx * W
            t_mz += mz * W
        out[0, b] = t_fx * rg
        out[1, b] = t_fz * rg
        out[2, b] = t_mx * rg
        out[3, b] = t_my * rg
        out[4, b] = t_mz * rg
        total += (out[0, b] + out[1, b]) + (out[2, b] + out[3, b]) + out[4, b]
    return total


def _compile():
    if os.environ.get("ROLLKIT_NO_NUMBA", "").strip().lower() in ("1", "true", "yes", "on"):
        return None
    try:
        import numba
    except ImportError:
        return None
    # fused multiply-adds only (no reordering of the sums), as the lean kernel
    return numba.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"})(_sea_py)


_SEA = _compile()


def available() -> bool:
    """Whether the compiled kernel is in use."""
    return _SEA is not None


def sea_forces_compiled(hp: "_p.HullPressure", heave_m: np.ndarray, roll_rad: np.ndarray, pitch_rad: np.ndarray,
                        zeta_m: np.ndarray, zeta_x: np.ndarray, kappa_rad_m: np.ndarray, c_m: np.ndarray,
                        d: np.ndarray) -> np.ndarray:
    """:func:`sea_forces` by the compiled kernel (the NumPy reference without numba).

    Arguments as :func:`sea_forces`, as contiguous float arrays; a non-finite result raises
    ``ValueError`` (as :meth:`HullPressure.forces`).
    """
    if _SEA is None or hp.draft is None:
        return sea_forces(hp, heave_m, roll_rad, pitch_rad, zeta_m, zeta_x, kappa_rad_m, c_m, d)
    out = np.empty((5, np.shape(heave_m)[0]))
    total = _SEA(hp._lean_geom, hp._lean_stn, hp._lean_cst, _p._LEAN_TAB, heave_m, roll_rad, pitch_rad, zeta_m,
                 zeta_x, np.ascontiguousarray(kappa_rad_m, dtype=float), c_m, d, out)
    if not math.isfinite(total):
        raise ValueError("the irregular-sea pressure forces are not finite (a non-finite pose or wave)")
    return out
