"""Restoring and nonlinear Froude–Krylov forces: pressure integrated over the instantaneous wetted hull.

The kernel of the hybrid time-domain simulator (issue 11): for a batch of poses (heave, roll,
pitch) in an incident regular wave it integrates the hydrostatic pressure plus the linear
(Airy) dynamic pressure with its exponential decay over the part of every station's section
that lies below the *instantaneous* free surface, and returns the vertical and surge forces
and the roll, pitch and yaw moments about G. Gravity (the weight) is **not** included.

Conventions (those of :mod:`rollkit.hydrostatics.static`)
--------------------------------------------------
Ship frame ``x`` forward from the AP, ``y`` to port, ``z`` up from the keel [m]. Heel ``φ``
right-handed about ``+x`` (``φ > 0`` lifts port); in the heeled section plane a hull point is
at ``ξ = y cos φ - z sin φ`` (earth-horizontal, to port) and ``v = y sin φ + z cos φ``
(earth-vertical, up from the keel line). Pitch ``θ`` right-handed about ``+y``, ``θ > 0`` bow
down (the ``τ = -trim/Lpp`` of :mod:`rollkit.hydrostatics.static`). Sections stay in vertical planes
and trim is first order, as there: the water surface at station ``x`` is the line ``v = w(x)``,

    w(x) = w0 + θ (x - x_ref) + ζ(x),        x_ref = Lpp/2,

``w0`` the calm-water level at ``x_ref`` and ``ζ(x)`` the local incident elevation (level across
the section: no transverse slope). With the heave ``h`` of G (up, from the calm equilibrium of
the loading), G at ``(x_G, 0, KG)`` and ``ξ_G = -KG sin φ``, ``v_G = KG cos φ``:

    w(x_G) = v_G - Z_G = KG cos φ - (KG - d_G) - h,     d_G = T + τ0 (x_G - x_ref),

``T`` the midship draught and ``τ0 = -trim/Lpp`` of the loading (:meth:`HullPressure.level`).
Forces and moments are returned in the *horizontal* frame of the ship: ``F_z`` earth-vertical
up, ``F_x`` earth-horizontal along the ship's x (its heading), moments about G about those axes
and the horizontal transverse axis ``ξ`` (``M_x`` roll, ``M_y`` pitch, ``M_z`` yaw; right-handed,
so ``M_x > 0`` lifts port and ``M_y > 0`` puts the bow down). To the first order in pitch of
the model these are also the body-axis components. There is no sway force (level wave across
each section).

Pressure
--------
Deep-water linear wave theory (Newman, *Marine Hydrodynamics*, 1977, §6.2–6.3; Faltinsen,
*Sea Loads on Ships and Offshore Structures*, 1990, Table 2.1): ``ζ = ζa cos(k (X cos β + Y sin
β) - ω_e t + ε)`` (heading ``β`` as in :mod:`rollkit.core.waves`), hydrostatic plus dynamic pressure
``p = ρ g (-z) + ρ g ζ e^{k z}`` with ``z`` measured up from the calm level. Linear theory
defines the pressure only below ``z = 0``; to integrate up to the instantaneous surface the
exponential must be evaluated above it too. Two treatments (``stretching``):

* ``"wheeler"`` (default) — Wheeler stretching (Wheeler, J. D., *Method for calculating forces
  produced by irregular waves*, J. Petroleum Technology 22, 1970, 359–367): the decay is measured
  from the instantaneous surface, ``e^{k η}`` with ``η = v - w ≤ 0`` the (vertical) depth below
  it, so

      p = ρ g [-η + ζ (e^{k η} - 1)],

  which vanishes exactly on the surface, reduces to ``ρ g (-z) + ρ g ζ e^{kz}`` to first order,
  and never grows above the undisturbed crest value;
* ``"none"`` — the exponential at the true depth below the calm level, ``e^{k(η + ζ)}`` (linear
  extrapolation of the Airy pressure into the crest): ``p = ρ g [-η + ζ (e^{k(η+ζ)} - 1)]``; on
  the surface ``p = ρ g ζ (e^{kζ} - 1)`` ≠ 0 (second order). The hull force is the integral of
  the pressure over the *hull* only, so the waterplane cap term of Gauss's theorem is added
  (below); the two treatments differ at second order in ``k ζ``.

``smith=False`` drops the dynamic pressure's decay altogether: pure hydrostatic pressure
``ρ g (-η)`` to the instantaneous surface (what :mod:`rollkit.hydrostatics.static` integrates; the
``k → 0`` limit of both treatments).

Forces from the pressure gradient
---------------------------------
By Gauss's theorem the force on the wetted hull is ``-∫_V ∇p dV + ∫_cap p n dS`` over the
displaced volume ``V`` below the surface, the cap (waterplane) term vanishing with Wheeler
stretching. Per unit length (``α = ζ``, ``γ = 1 - kζ`` Wheeler; ``α = ζ e^{kζ}``, ``γ = e^{kζ}``
no stretching; ``P = α - ζ`` the surface pressure over ``ρ g``):

    -∂p/∂v = ρ g (1 - k α e^{kη}),        -∂p/∂X = -ρ g ζ_X γ e^{kη}

so, with ``A = ∫∫ dA``, ``m_ξ = ∫∫ ξ dA``, ``I0 = ∫∫ e^{kη} dA``, ``I1 = ∫∫ ξ e^{kη} dA``,
``I2 = ∫∫ η e^{kη} dA`` over the clipped section and the waterline chords ``b = ∫ dξ``, ``b1 =
∫ ξ dξ``:

    f_z  = ρ g [A - k α I0 + P b]
    m_x  = ρ g [(m_ξ - ξ_G A) - k α (I1 - ξ_G I0) + P (b1 - ξ_G b)]
    f_x  = -ρ g ζ_X [γ I0 + P b]
    m_yx = -ρ g ζ_X [γ (I2 + (w - v_G) I0) + P (w - v_G) b]      (surge force's vertical arm)
    m_z  = ρ g ζ_X [γ (I1 - ξ_G I0) + P (b1 - ξ_G b)]

and ``F_z = ∫ f_z dx``, ``F_x = ∫ f_x dx``, ``M_x = ∫ m_x dx``, ``M_y = ∫ [-(x - x_G) f_z + m_yx]
dx``, ``M_z = ∫ m_z dx`` (an upward force forward of G gives ``M_y < 0``, bow up).
``ζ_X`` is the slope of the wave along the ship's x, ``∂ζ/∂X cos ψ + ∂ζ/∂Y sin ψ``
(:func:`station_wave`).

Exponential integrals by Green's theorem
----------------------------------------
Green's theorem in the ``(ξ, η)`` plane with ``H' = h`` (counter-clockwise boundary),

    ∫∫ g(η) h(ξ) dA = ∮ H(ξ) g(η) dη,

takes the area integrals to the boundary of the clipped polygon; on the waterline ``dη = 0``,
so the chords closing the wet region contribute nothing and only the hull edges clipped to
``η ≤ 0`` count — each clipped edge runs from ``b0 = min(η0, 0)`` to ``b1 = min(η1, 0)`` along
the original line ``ξ = ξ0 + r (η - η0)``, ``r = Δξ/Δη``. On one straight edge ``ξ = a0 +
Δξ s``, ``η = b0 + Δη s``, ``s ∈ [0, 1]``, ``c = k Δη``:

    ∫ ξ e^{kη} dη        = Δη e^{k b0} [a0 E0 + Δξ E1]                       (→ I0)
    ∫ ξ²/2 e^{kη} dη     = Δη e^{k b0} [a0² E0 + 2 a0 Δξ E1 + Δξ² E2] / 2     (→ I1)
    ∫ ξ η e^{kη} dη      = Δη e^{k b0} [a0 b0 E0 + (a0 Δη + Δξ b0) E1 + Δξ Δη E2]   (→ I2)

with ``E_n(c) = ∫_0^1 s^n e^{cs} ds`` (:func:`exp_moments`); ``E_n(0) = 1/(n+1)`` gives the
polygon area and moments (the ``k → 0`` limit, used for ``A`` and ``m_ξ``). ``E_n`` is
evaluated as ``e^{k b0} E_n`` directly: for ``|c| ≥ 0.5`` by the upward recurrence ``E_0 =
(e^c - 1)/c``, ``E_n = (e^c - n E_{n-1})/c`` (stable there), for ``|c| < 0.5`` by the Taylor series
``E_N = Σ_j c^j / (j! (N + j + 1))`` of the highest order and the downward recurrence ``E_{n-1} =
(e^c - c E_n)/n`` (stable for small ``c``), to ~1e-15 relative on both sides of the switch.
All exponentials are ``e^{kη}`` at clipped vertices (``η ≤ 0``): no overflow.

Along ``x`` the sectional values are summed with the quadrature weights of
:mod:`rollkit.hydrostatics.static` (Simpson on the stations by default), so in calm water or with
``smith=False`` the results equal :mod:`rollkit.hydrostatics.static`' buoyancy and moments.

Cost: one call evaluates ``batch × stations × edges`` in ~100 vectorised NumPy operations
(about 30 of them the Taylor series of ``E_2``, whose length adapts to ``max |c|``), without Python
loops over the batch or the stations; arrays are laid out vertex-major so that edges are
contiguous slices, and a large batch is processed in cache-sized chunks of ~12 000 edges
(``benchmarks/bench_wavepressure.py``: C11, 44 stations × 60 edges).
With numba installed (a dependency) the same integrals run compiled instead (:func:`_kernel_py`:
one loop over batch × stations × edges, no temporaries, the exponential moments on wet edges
only; JIT-compiled on the first call and cached in ``__pycache__``), equal to the NumPy path to
~1e-15 relative; ``ROLLKIT_NO_NUMBA=1`` in the environment forces the NumPy reference path.
The time loop's :meth:`HullPressure.forces_array` runs a leaner compiled kernel (:func:`_lean_py`:
the pose, levels and hull constants inside the loop, totals only, one series length per row,
interleaved Horner chains, fused multiply-adds; ~1.8x fewer microseconds per call than :func:`_kernel_py`,
equal to it to ~1e-15 relative; ``_LEAN = False`` selects :func:`_kernel_py`, ``benchmarks/bench_pressure_fast.py``),
one station at a time (:func:`_lean_station_py`); :func:`_lean_par_py` is the same kernel with the
(run, station) pairs split among numba's threads and summed afterwards in station order, bit for bit
equal to :func:`_lean_py` for any thread count (:mod:`rollkit.dynamics.hull_loop` chooses between them).

Limitations: the wave is level across each section (no transverse slope, hence no sway force
or wave roll moment from the slope in oblique seas: exact in head and following seas, an
approximation of order ``k B sin β`` otherwise); sections stay in vertical planes (first-order
pitch, see ``tilt_arm``); deep water; the incident pressure is that of the undisturbed linear
wave (Froude–Krylov only: diffraction and radiation are elsewhere).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from math import factorial
from typing import TYPE_CHECKING

import numpy as np

from rollkit.geometry.hull import Hull
from rollkit.hydrostatics.static import _lpp, _sections

if TYPE_CHECKING:  # pragma: no cover
    from rollkit.ship import Ship

__all__ = ["HullPressure", "PressureForces", "exp_moments", "ship_station_wave", "station_wave"]

RHO_SEA = 1025.0   # [kg/m³]
G_STD = 9.81       # [m/s²]
STRETCHING = ("wheeler", "none")

_SMALL_C = 0.5      # series below, upward recurrence above (|c|)
_J_MAX = 60         # Taylor terms available
_CHUNK_ELEMS = 12_000   # edges per chunk of the batch (temporaries of ~100 kB stay in cache)


def _series_coefficients(n: int) -> np.ndarray:
    return np.array([1.0 / (factorial(j) * (n + j + 1)) for j in range(_J_MAX)])


_SERIES = {n: _series_coefficients(n) for n in range(4)}


def _n_terms(cmax: float) -> int:
    """Taylor terms ``J`` with ``cmax^J / J! < 1.5e-15``: relative error < 1e-14 (E_n > 0.15)."""
    term, j = 1.0, 0
    while term >= 1.5e-15 and j < _J_MAX:
        j += 1
        term *= cmax / j
    return max(j, 1)


def _moments(c: np.ndarray, e0: np.ndarray, e1: np.ndarray, n_max: int,
             branch: str = "auto") -> list[np.ndarray]:
    """``e0 E_n(c)`` for n = 0..n_max with ``e1 = e0 e^c`` (see the module docstring).

    Series (highest order) and downward recurrence everywhere, then the upward recurrence on
    the elements with ``|c| >= 0.5`` only; ``branch`` 'series' or 'recurrence' forces one
    method on all elements (tests).
    """
    if branch not in ("auto", "series", "recurrence"):
        raise ValueError(f"branch must be 'auto', 'series' or 'recurrence', got {branch!r}")
    if branch == "recurrence":
        inv = 1.0 / c
        f = (e1 - e0) * inv
        out = [f]
        for n in range(1, n_max + 1):
            f = (e1 - n * f) * inv
            out.append(f)
        return out
    cmax = float(max(c.max(), -c.min())) if c.size else 0.0
    coef = _SERIES[n_max]
    J = _n_terms(cmax if branch == "series" else min(cmax, _SMALL_C))
    s = np.full(c.shape, coef[J - 1])
    for a in coef[J - 2::-1]:
        s *= c
        s += a
    s *= e0
    f = s
    down = [f]
    for n in range(n_max, 0, -1):
        g = c * f
        np.subtract(e1, g, out=g)
        g *= 1.0 / n
        f = g
        down.append(f)
    down.reverse()
    if branch == "auto" and cmax >= _SMALL_C:
        big = np.flatnonzero(np.abs(c) >= _SMALL_C)
        cb = c.reshape(-1)[big]
        ea, eb = e0.reshape(-1)[big], e1.reshape(-1)[big]
        up = _moments(cb, ea, eb, n_max, "recurrence")
        for d, u in zip(down, up):
            d.reshape(-1)[big] = u
    return down


# ---------------------------------------------------------------- compiled kernel (numba)
# The same integrals as :meth:`HullPressure._chunk` (the NumPy reference path) in one loop over
# batch × stations × edges, without temporaries: per edge the clipped start/end, the polygon
# moments and, on wet edges only (every integrand carries the factor Δb = 0 on a dry edge), the
# exponential moments ``e^{k b0} E_n`` (series + downward recurrence for |c| < 0.5, with
# ``e^{k b1} = e^{k b0} e^c`` from its Taylor series there too (two more terms), upward
# recurrence above, as :func:`_moments`, the series length per edge by _n_terms' criterion); then the
# sectional forces and their quadrature along x. ``ROLLKIT_NO_NUMBA=1`` (or no numba) selects
# the NumPy path; the two agree to ~1e-15 relative (tests/test_wavepressure.py).
_J_FAST = _n_terms(_SMALL_C)
_COEF_FAST = np.ascontiguousarray(_SERIES[2][:_J_FAST])
# |c| below which J Taylor terms meet _n_terms' criterion c^J / J! < 1.5e-15 (index J)
_C_TERMS = np.array([0.0] + [(1.5e-15 * factorial(j)) ** (1.0 / j) for j in range(1, _J_FAST + 1)])
assert _C_TERMS[_J_FAST] > _SMALL_C
_EINV = np.array([1.0 / factorial(j) for j in range(_J_FAST + 3)])
_COEF_FAST = np.ascontiguousarray(_SERIES[2][:_J_FAST + 3])
# the lean kernel's tables in one array (:func:`_lean_py`): the series of E_2 and of e^c (1/j!)
# to whole groups of four terms, c_terms (inf beyond), and (row 3) the ordinary edges' c_terms at
# the looser _LEAN_TOL
_LEAN_TOL = 1e-14
_LEAN_TAB = np.full((4, 4 * ((_J_FAST + 2 + 3) // 4)), np.inf)
_LEAN_TAB[0] = _series_coefficients(2)[:_LEAN_TAB.shape[1]]
_LEAN_TAB[2] = [1.0 / factorial(j) for j in range(_LEAN_TAB.shape[1])]
_LEAN_TAB[1, :_C_TERMS.size] = _C_TERMS
_LEAN_TAB[3, 1:] = [(_LEAN_TOL * factorial(j)) ** (1.0 / j) for j in range(1, _LEAN_TAB.shape[1])]
assert _LEAN_TAB[3, -1] > _SMALL_C


def _kernel_py(ys, zs, cphi, sphi, w, kvec, zeta, zx, th, weights, wx, xg_arm, kg, eps2, coef,
               c_terms, einv, use_exp, none, surge, tilt_arm, out_st, out_tot):  # pragma: no cover - compiled
    """``out_st[(area, m_xi, i0, i1, i2, fz, mx, my, fx, mz), b, s]``, ``out_tot[(fx, fz, mx,
    my, mz, volume), b]`` (forces over ρg). ``ys, zs`` (S, M+1) closed polygons."""
    nb, ns = w.shape
    nv = ys.shape[1]
    for b in range(nb):
        cp = cphi[b]
        sp = sphi[b]
        k = kvec[b]
        xi_g = -kg * sp
        v_g = kg * cp
        t_fx = 0.0
        t_fz = 0.0
        t_mx = 0.0
        t_my = 0.0
        t_mz = 0.0
        t_vol = 0.0
        for s in range(ns):
            ws = w[b, s]
            area2 = 0.0
            mxi6 = 0.0
            meta = 0.0
            i0 = 0.0
            i12 = 0.0
            i2 = 0.0
            bw = 0.0
            bw1 = 0.0
            y = ys[s, 0]
            z = zs[s, 0]
            xi0 = cp * y - sp * z
            eta0 = (sp * y + cp * z) - ws
            b0 = eta0 if not eta0 > 0.0 else 0.0
            e0 = np.exp(k * b0) if use_exp else 1.0
            for j in range(1, nv):
                y = ys[s, j]
                z = zs[s, j]
                xi1 = cp * y - sp * z
                eta1 = (sp * y + cp * z) - ws
                b1 = eta1 if not eta1 > 0.0 else 0.0
                db = b1 - b0
                r = 0.0
                if db != 0.0 or none:
                    dv = eta1 - eta0
                    r = (xi1 - xi0) * dv / (dv * dv + eps2)
                if none:
                    d0 = 1.0 if eta0 > 0.0 else 0.0
                    d1 = 1.0 if eta1 > 0.0 else 0.0
                    sg = d1 - d0
                    if sg != 0.0:
                        xc = xi0 - r * eta0
                        bw += sg * xc
                        bw1 += (sg * xc) * xc
                if db != 0.0:
                    a0 = xi0 - (eta0 - b0) * r
                    da = r * db
                    a1 = a0 + da
                    q0 = a0 + a1
                    area2 += q0 * db
                    mxi6 += (q0 * a1 + a0 * a0) * db
                    meta += ((a0 * b0 + 0.5 * (a0 * db + da * b0)) + (1.0 / 3.0) * da * db) * db
                    if use_exp:
                        kb1 = k * b1
                        c = kb1 - k * b0
                        ac = abs(c)
                        if ac < 0.5:
                            nt = 1                  # terms: |c|^J / J! < 1.5e-15 (as _n_terms)
                            while ac >= c_terms[nt]:
                                nt += 1
                            nt += 2
                            f2 = coef[nt - 1]
                            ec = einv[nt - 1]
                            for jj in range(nt - 2, -1, -1):
                                f2 = f2 * c + coef[jj]
                                ec = ec * c + einv[jj]
                            e1 = e0 * ec
                            f2 = f2 * e0
                            f1 = (e1 - c * f2) * 0.5
                            f0 = e1 - c * f1
                        else:
                            e1 = np.exp(kb1)
                            inv = 1.0 / c
                            f0 = (e1 - e0) * inv
                            f1 = (e1 - f0) * inv
                            f2 = (e1 - 2.0 * f1) * inv
                        g0 = a0 * f0 + da * f1
                        g1 = a0 * f1 + da * f2
                        i0 += g0 * db
                        i12 += (a0 * g0 + da * g1) * db
                        i2 += (b0 * g0 + db * g1) * db
                        e0 = e1
                xi0 = xi1
                eta0 = eta1
                b0 = b1
            bw1 = 0.5 * bw1
            area = 0.5 * area2
            m_xi = (1.0 / 6.0) * mxi6
            arm = ws - v_g
            if use_exp:
                i1 = 0.5 * i12
                kz = k * zeta[b, s]
                if none:
                    ekz = np.exp(kz)
                    alpha = zeta[b, s] * ekz
                    gamma = ekz
                else:
                    alpha = zeta[b, s]
                    gamma = 1.0 - kz
                ka = k * alpha
                fz = area - ka * i0
                mx = (m_xi - xi_g * area) - ka * (i1 - xi_g * i0)
                mv = (meta + arm * area) - ka * (i2 + arm * i0)
            else:
                i0 = area
                i1 = m_xi
                i2 = meta
                gamma = 1.0
                alpha = 0.0
                fz = area
                mx = m_xi - xi_g * area
                mv = meta + arm * area
            P = 0.0
            if none:
                P = alpha - zeta[b, s]
                fz = fz + P * bw
                mx = mx + P * (bw1 - xi_g * bw)
                mv = mv + P * arm * bw
            W = weights[s]
            t_fz += fz * W
            t_mx += mx * W
            t_my -= fz * wx[s]
            my_s = -xg_arm[s] * fz
            if tilt_arm:
                mv = th[b] * mv
                t_my -= mv * W
            fx = 0.0
            mz = 0.0
            if surge:
                zxs = zx[b, s]
                gi0 = gamma * i0
                fx = -zxs * gi0
                myv = -zxs * (gamma * i2 + arm * gi0)
                mz = zxs * (gamma * (i1 - xi_g * i0))
                if none:
                    fx = fx - zxs * P * bw
                    myv = myv - zxs * P * arm * bw
                    mz = mz + zxs * P * (bw1 - xi_g * bw)
                t_fx += fx * W
                t_mz += mz * W
                t_my += myv * W
                my_s = my_s + myv
            if tilt_arm:
                my_s = my_s - mv
            t_vol += area * W
            out_st[0, b, s] = area
            out_st[1, b, s] = m_xi
            out_st[2, b, s] = i0
            out_st[3, b, s] = i1
            out_st[4, b, s] = i2
            out_st[5, b, s] = fz
            out_st[6, b, s] = mx
            out_st[7, b, s] = my_s
            out_st[8, b, s] = fx
            out_st[9, b, s] = mz
        out_tot[0, b] = t_fx
        out_tot[1, b] = t_fz
        out_tot[2, b] = t_mx
        out_tot[3, b] = t_my
        out_tot[4, b] = t_mz
        out_tot[5, b] = t_vol


# ---------------------------------------------------------------- lean compiled kernel (time stepping)
# :meth:`HullPressure.forces_array`'s kernel: the integrals of :func:`_kernel_py` in one pass over
# the edges, for the totals only. Differences from :func:`_kernel_py` (same formulas, same order
# of the sums):
# * the pose enters as (heave, roll, pitch): cos φ, sin φ and the station levels ``w`` are
#   computed in the loop (no (batch, stations) temporaries), the hull's constants come packed in
#   three arrays (few arguments: numba's dispatch costs ~0.2 µs per argument);
# * no per-station outputs; the totals times ρg go to ``out`` and their sum is returned (a
#   non-finite sum flags a non-finite force, without a NumPy pass in the caller);
# * each station's weighted contributions come from one function (:func:`_lean_station_py`) and
#   are summed in station order, so the threaded driver (:func:`_lean_par_py`) gives the same bits;
#   the pitch moment is summed per station first (``-fz W (x - x_G) - θ mv W + myv W``), which
#   moves the last bit against :func:`_kernel_py`'s running sum;
# * compiled with ``fastmath={"contract"}`` (fused multiply-adds, ~1.2x faster on the series):
#   one rounding fewer per multiply-add, no reassociation (the sums keep their order), ~1e-15
#   relative per call;
# * the Taylor series of the exponential moments has one length per batch row, that of the
#   longest *ordinary* edge (length ≤ ``_LEAN_EDGE_CAP`` times the median edge, precomputed:
#   ``|c| = k |Δη| ≤ k L``), instead of one per edge chosen by a search (the search and the
#   variable loop length cost branch mispredictions); the few long edges (flat bottom, deck)
#   keep the per-edge search (the reference's criterion). The row's length aims at a truncation
#   below ``_LEAN_TOL = 1e-14`` relative at the longest ordinary edge (not 1.5e-15 and two more
#   terms): the moments agree with :func:`_kernel_py`'s to ~1e-15 relative (most edges are far
#   shorter; tests/test_pressure_fast.py), the 6dof trajectories to ~1e-13 (tests/test_fast_paths.py).
_LEAN_EDGE_CAP = 3.0        # ordinary edges: length <= this times the median edge length
_USE_EXP, _NONE, _SURGE, _TILT, _WAVY = 1, 2, 4, 8, 16     # flag bits of :func:`_lean_py`
_ROW = 7                    # per-row values of :func:`_lean_row_py`


def _lean_row_py(cst, tab, heave, roll, pitch, kvec, b, use_exp, row):  # pragma: no cover - compiled
    """Row ``b``'s pose values into ``row``: ``cos φ, sin φ, θ, level at x_ref, k, ξ_G, series length``."""
    cp = math.cos(roll[b])
    sp = math.sin(roll[b])
    th = pitch[b]
    k = kvec[b] if use_exp else 0.0
    # series length of the ordinary edges (|c| <= k L_cap): J terms with |c|^J / J! < _LEAN_TOL
    # (the truncation of e^c, relative; that of E_2 is below a third of it); the reference's
    # 1.5e-15 and two more terms (_n_terms, _kernel_py) would take 12 terms instead of 8 for the
    # C11 in a ship-length wave (a third of the series' multiply-adds, ~15 % of the kernel)
    cc = k * cst[5]
    nt_fix = 1
    if cc >= 0.5:
        nt_fix = int(cst[6]) + 2
    else:
        while cc >= tab[3, nt_fix]:
            nt_fix += 1
    row[0] = cp
    row[1] = sp
    row[2] = th
    row[3] = cst[0] * cp + cst[2] - heave[b] + th * cst[3]
    row[4] = k
    row[5] = -cst[0] * sp
    row[6] = nt_fix


def _lean_station_py(geom, stn, cst, tab, row, s, zs_, zxs, flags):  # pragma: no cover - compiled
    """Station ``s``'s weighted contributions ``(fx, fz, mx, my, mz)`` over ρg, for one row's ``row`` values."""
    use_exp = (flags & 1) != 0
    none = (flags & 2) != 0
    surge = (flags & 4) != 0
    tilt_arm = (flags & 8) != 0
    nv = geom.shape[2]
    cp = row[0]
    sp = row[1]
    th = row[2]
    k = row[4]
    xi_g = row[5]
    nt_fix = int(row[6])
    eps2 = cst[1]
    ws = th * stn[0, s]
    ws += row[3]
    ws += zs_
    area2 = 0.0
    mxi6 = 0.0
    meta = 0.0
    i0 = 0.0
    i12 = 0.0
    i2 = 0.0
    bw = 0.0
    bw1 = 0.0
    y = geom[0, s, 0]
    z = geom[1, s, 0]
    xi0 = cp * y - sp * z
    eta0 = (sp * y + cp * z) - ws
    b0 = eta0 if not eta0 > 0.0 else 0.0
    e0 = math.exp(k * b0) if use_exp else 1.0
    for j in range(1, nv):
        y = geom[0, s, j]
        z = geom[1, s, j]
        xi1 = cp * y - sp * z
        eta1 = (sp * y + cp * z) - ws
        b1 = eta1 if not eta1 > 0.0 else 0.0
        db = b1 - b0
        r = 0.0
        if db != 0.0 or none:
            dv = eta1 - eta0
            r = (xi1 - xi0) * dv / (dv * dv + eps2)
        if none:
            d0 = 1.0 if eta0 > 0.0 else 0.0
            d1 = 1.0 if eta1 > 0.0 else 0.0
            sg = d1 - d0
            if sg != 0.0:
                xc = xi0 - r * eta0
                bw += sg * xc
                bw1 += (sg * xc) * xc
        if db != 0.0:
            a0 = xi0 - (eta0 - b0) * r
            da = r * db
            a1 = a0 + da
            q0 = a0 + a1
            area2 += q0 * db
            mxi6 += (q0 * a1 + a0 * a0) * db
            meta += ((a0 * b0 + 0.5 * (a0 * db + da * b0)) + (1.0 / 3.0) * da * db) * db
            if use_exp:
                kb1 = k * b1
                c = kb1 - k * b0
                ac = abs(c)
                if ac < 0.5:
                    if geom[2, s, j] != 0.0:    # long edge: its own series length
                        nt = 1
                        while ac >= tab[1, nt]:
                            nt += 1
                        nt += 2
                    else:
                        nt = nt_fix
                    # the two series (E_2 and e^c) by four interleaved Horner chains in
                    # c^4 each, the length rounded up to whole groups of four terms
                    c2 = c * c
                    c4 = c2 * c2
                    top = 4 * ((nt + 3) // 4)
                    p0 = tab[0, top - 4]
                    p1 = tab[0, top - 3]
                    p2 = tab[0, top - 2]
                    p3 = tab[0, top - 1]
                    q0 = tab[2, top - 4]
                    q1 = tab[2, top - 3]
                    q2 = tab[2, top - 2]
                    q3 = tab[2, top - 1]
                    for t in range(top - 8, -1, -4):
                        p0 = p0 * c4 + tab[0, t]
                        p1 = p1 * c4 + tab[0, t + 1]
                        p2 = p2 * c4 + tab[0, t + 2]
                        p3 = p3 * c4 + tab[0, t + 3]
                        q0 = q0 * c4 + tab[2, t]
                        q1 = q1 * c4 + tab[2, t + 1]
                        q2 = q2 * c4 + tab[2, t + 2]
                        q3 = q3 * c4 + tab[2, t + 3]
                    f2 = (p0 + c * p1) + c2 * (p2 + c * p3)
                    e1 = e0 * ((q0 + c * q1) + c2 * (q2 + c * q3))
                    f2 = f2 * e0
                    f1 = (e1 - c * f2) * 0.5
                    f0 = e1 - c * f1
                else:
                    e1 = math.exp(kb1)
                    inv = 1.0 / c
                    f0 = (e1 - e0) * inv
                    f1 = (e1 - f0) * inv
                    f2 = (e1 - 2.0 * f1) * inv
                g0 = a0 * f0 + da * f1
                g1 = a0 * f1 + da * f2
                i0 += g0 * db
                i12 += (a0 * g0 + da * g1) * db
                i2 += (b0 * g0 + db * g1) * db
                e0 = e1
        xi0 = xi1
        eta0 = eta1
        b0 = b1
    bw1 = 0.5 * bw1
    area = 0.5 * area2
    m_xi = (1.0 / 6.0) * mxi6
    arm = ws - cst[0] * cp          # height of the surface above G
    if use_exp:
        i1 = 0.5 * i12
        kz = k * zs_
        if none:
            ekz = math.exp(kz)
            alpha = zs_ * ekz
            gamma = ekz
        else:
            alpha = zs_
            gamma = 1.0 - kz
        ka = k * alpha
        fz = area - ka * i0
        mx = (m_xi - xi_g * area) - ka * (i1 - xi_g * i0)
        mv = (meta + arm * area) - ka * (i2 + arm * i0)
    else:
        i0 = area
        i1 = m_xi
        i2 = meta
        gamma = 1.0
        alpha = 0.0
        fz = area
        mx = m_xi - xi_g * area
        mv = meta + arm * area
    P = 0.0
    if none:
        P = alpha - zs_
        fz = fz + P * bw
        mx = mx + P * (bw1 - xi_g * bw)
        mv = mv + P * arm * bw
    W = stn[1, s]
    c_my = -(fz * stn[2, s])
    if tilt_arm:
        c_my -= (th * mv) * W
    c_fx = 0.0
    c_mz = 0.0
    if surge:
        gi0 = gamma * i0
        fx = -zxs * gi0
        myv = -zxs * (gamma * i2 + arm * gi0)
        mz = zxs * (gamma * (i1 - xi_g * i0))
        if none:
            fx = fx - zxs * P * bw
            myv = myv - zxs * P * arm * bw
            mz = mz + zxs * P * (bw1 - xi_g * bw)
        c_fx = fx * W
        c_mz = mz * W
        c_my += myv * W
    return c_fx, fz * W, mx * W, c_my, c_mz


def _lean_py(geom, stn, cst, tab, heave, roll, pitch, zeta, zx, kvec, flags, out):  # pragma: no cover - compiled
    """Totals ``out[(fx, fz, mx, my, mz), b]`` [N, N m] of the pose ``(heave, roll, pitch)[b]``; returns their sum.

    ``geom`` (3, S, M+1): closed polygons ``y``, ``z`` [m] and (row 2, index j ≥ 1) 1.0 where
    edge ``j-1 → j`` is long; ``stn`` (4, S): ``x - x_ref``, quadrature weights, weights ×
    ``(x - x_G)``, ``x - x_G`` [m]; ``cst``: ``KG, eps², d_G - KG, x_ref - x_G, ρg, L_cap,
    _J_FAST``; ``tab`` (3, 4n): series coefficients of ``E_2``, ``c_terms``, ``1/j!``; ``flags``: bits
    ``_USE_EXP, _NONE, _SURGE, _TILT, _WAVY`` (ζ added to the level). One thread; the stations'
    contributions (:func:`_lean_station_py`) summed in station order, as :func:`_lean_par_py`.
    """
    use_exp = (flags & 1) != 0
    surge = (flags & 4) != 0
    wavy = (flags & 16) != 0
    nb = heave.shape[0]
    ns = geom.shape[1]
    rg = cst[4]
    row = np.empty(_ROW)
    total = 0.0
    for b in range(nb):
        _lean_row(cst, tab, heave, roll, pitch, kvec, b, use_exp, row)
        t_fx = 0.0
        t_fz = 0.0
        t_mx = 0.0
        t_my = 0.0
        t_mz = 0.0
        for s in range(ns):
            c_fx, c_fz, c_mx, c_my, c_mz = _lean_station(geom, stn, cst, tab, row, s, zeta[b, s] if wavy else 0.0,
                                                         zx[b, s] if surge else 0.0, flags)
            t_fx += c_fx
            t_fz += c_fz
            t_mx += c_mx
            t_my += c_my
            t_mz += c_mz
        out[0, b] = t_fx * rg
        out[1, b] = t_fz * rg
        out[2, b] = t_mx * rg
        out[3, b] = t_my * rg
        out[4, b] = t_mz * rg
        total += (out[0, b] + out[1, b]) + (out[2, b] + out[3, b]) + out[4, b]
    return total


def _lean_par_py(geom, stn, cst, tab, heave, roll, pitch, zeta, zx, kvec, flags, out, rows, work):  # pragma: no cover - compiled
    """:func:`_lean_py` with the (row, station) pairs split among threads (numba ``prange``).

    ``rows`` (batch, 7) and ``work`` (batch × S, 5) are scratch. Each pair's contribution is
    computed by :func:`_lean_station_py` alone and the sums run afterwards in station order on
    one thread, so the result is bit for bit that of :func:`_lean_py` for any thread count.
    """
    use_exp = (flags & 1) != 0
    surge = (flags & 4) != 0
    wavy = (flags & 16) != 0
    nb = heave.shape[0]
    ns = geom.shape[1]
    rg = cst[4]
    for b in range(nb):
        _lean_row(cst, tab, heave, roll, pitch, kvec, b, use_exp, rows[b])
    for i in _prange(nb * ns):
        b = i // ns
        s = i - b * ns
        c = _lean_station(geom, stn, cst, tab, rows[b], s, zeta[b, s] if wavy else 0.0, zx[b, s] if surge else 0.0,
                          flags)
        work[i, 0] = c[0]
        work[i, 1] = c[1]
        work[i, 2] = c[2]
        work[i, 3] = c[3]
        work[i, 4] = c[4]
    total = 0.0
    for b in range(nb):
        t_fx = 0.0
        t_fz = 0.0
        t_mx = 0.0
        t_my = 0.0
        t_mz = 0.0
        for s in range(ns):
            i = b * ns + s
            t_fx += work[i, 0]
            t_fz += work[i, 1]
            t_mx += work[i, 2]
            t_my += work[i, 3]
            t_mz += work[i, 4]
        out[0, b] = t_fx * rg
        out[1, b] = t_fz * rg
        out[2, b] = t_mx * rg
        out[3, b] = t_my * rg
        out[4, b] = t_mz * rg
        total += (out[0, b] + out[1, b]) + (out[2, b] + out[3, b]) + out[4, b]
    return total


_prange = range
try:
    if os.environ.get("ROLLKIT_NO_NUMBA", "").strip().lower() in ("1", "true", "yes", "on"):
        raise ImportError("ROLLKIT_NO_NUMBA set")
    import numba as _numba
except ImportError:   # the NumPy reference path only
    _kernel = None
    _lean = None
    _lean_par = None
else:
    _kernel = _numba.njit(cache=True, fastmath=False, error_model="numpy", nogil=True)(_kernel_py)
    # the lean kernel with fused multiply-adds ("contract": ~1.2x fewer microseconds, ~1e-15 relative
    # per call; no reassociation, so the order of the sums stays the reference's)
    _lean_station = _numba.njit(cache=True, fastmath={"contract"}, error_model="numpy", nogil=True)(_lean_station_py)
    _lean_row = _numba.njit(cache=True, error_model="numpy", nogil=True)(_lean_row_py)
    _lean = _numba.njit(cache=True, fastmath={"contract"}, error_model="numpy", nogil=True)(_lean_py)
    _prange = _numba.prange   # resolved when _lean_par compiles (plain range without numba)
    _lean_par = _numba.njit(cache=True, fastmath={"contract"}, error_model="numpy", nogil=True,
                            parallel=True)(_lean_par_py)

_FAST = _kernel is not None   # module switch (tests flip it to compare with the NumPy path)
#: forces_array by the lean kernel (:func:`_lean_py`); False: by :func:`_kernel_py` (its reference)
_LEAN = _lean is not None


def exp_moments(c: np.ndarray | float, n_max: int = 3) -> np.ndarray:
    """The exponential moments ``E_n(c) = ∫_0^1 s^n e^{c s} ds`` for ``n = 0 .. n_max``.

    Taylor series and downward recurrence for ``|c| < 0.5``, upward recurrence ``E_0 = (e^c -
    1)/c``, ``E_n = (e^c - n E_{n-1})/c`` above (module docstring); ``E_n(0) = 1/(n+1)``.

    Parameters
    ----------
    c : float or array_like
        Argument [-] (``k Δη`` of a polygon edge), finite, ``|c| < 700``.
    n_max : int, optional
        Highest order, 0..3.

    Returns
    -------
    numpy.ndarray
        Shape ``(n_max + 1,) + shape(c)``.

    Raises
    ------
    ValueError
        ``n_max`` outside 0..3, or ``c`` not finite or too large for ``e^c``.
    """
    if int(n_max) != n_max or not 0 <= n_max <= 3:
        raise ValueError(f"n_max must be an integer 0..3, got {n_max!r}")
    c = np.asarray(c, float)
    if not np.all(np.isfinite(c)) or np.any(np.abs(c) > 700):
        raise ValueError("c must be finite with |c| <= 700 (e^c must be representable)")
    c1 = np.array(c, dtype=float).reshape(-1)
    out = np.stack(_moments(c1, np.ones_like(c1), np.exp(c1), int(n_max)))
    return out.reshape((int(n_max) + 1,) + c.shape)


def station_wave(x_earth_m: np.ndarray, y_earth_m: np.ndarray, time_s: np.ndarray | float,
                 amplitude_m: np.ndarray | float, k_rad_m: np.ndarray | float,
                 heading_rad: np.ndarray | float, omega_e_rad_s: np.ndarray | float,
                 phase_rad: np.ndarray | float = 0.0,
                 yaw_rad: np.ndarray | float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Incident elevation and its slope along the ship at the stations.

    ``ζ = ζa cos(k (X cos β + Y sin β) - ω_e t + ε)`` (:mod:`rollkit.core.waves`; earth axes moving
    with the mean speed, so ``ω_e`` is the encounter frequency) and ``ζ_x = ∂ζ/∂X cos ψ +
    ∂ζ/∂Y sin ψ = -k ζa cos(β - ψ) sin(...)``, the slope along the ship's x at yaw ``ψ``.
    All arguments broadcast; for :meth:`HullPressure.forces` pass the earth positions of the
    stations, shape ``(batch, n_stations)``, e.g. ``X = X_G + (x - x_G) cos ψ``,
    ``Y = Y_G + (x - x_G) sin ψ`` (the wave is taken at the centreline of each station).

    Parameters
    ----------
    x_earth_m, y_earth_m : array_like
        Earth-frame position of each station's centreline [m].
    time_s : float or array_like
        Time [s].
    amplitude_m : float or array_like
        Wave amplitude ``ζa`` [m].
    k_rad_m : float or array_like
        Wave number [rad/m] (deep water ``ω²/g``).
    heading_rad : float or array_like
        ``β`` [rad]: direction the waves travel to, 0 following seas, π head seas.
    omega_e_rad_s : float or array_like
        Encounter frequency [rad/s].
    phase_rad : float or array_like, optional
        Phase ``ε`` [rad].
    yaw_rad : float or array_like, optional
        Yaw ``ψ`` of the ship [rad].

    Returns
    -------
    zeta_m, zeta_x : numpy.ndarray
        Elevation [m] and slope along the ship's x [-].
    """
    k = np.asarray(k_rad_m, float)
    beta = np.asarray(heading_rad, float)
    ph = (k * (np.asarray(x_earth_m, float) * np.cos(beta) + np.asarray(y_earth_m, float) * np.sin(beta))
          - np.asarray(omega_e_rad_s, float) * np.asarray(time_s, float) + np.asarray(phase_rad, float))
    a = np.asarray(amplitude_m, float)
    return a * np.cos(ph), -a * k * np.cos(beta - np.asarray(yaw_rad, float)) * np.sin(ph)



def _ship_wave_py(surge, sway, yaw, dx, arm, t, amplitude, kc, ks, omega_e, phase, zeta, zx):  # pragma: no cover
    """Loop form of :func:`ship_station_wave` (compiled with numba)."""
    for b in range(surge.size):
        c, sn = math.cos(yaw[b]), math.sin(yaw[b])
        a = amplitude[b]
        slope = -a * (kc[b] * c + ks[b] * sn)
        p0 = phase[b] - omega_e[b] * t
        for s in range(dx.size):
            ph = kc[b] * (surge[b] + dx[s]) + ks[b] * (sway[b] + arm[s] * yaw[b]) + p0
            zeta[b, s] = a * math.cos(ph)
            zx[b, s] = slope * math.sin(ph)


_ship_wave = None if _kernel is None else _numba.njit(cache=True, nogil=True)(_ship_wave_py)


def ship_station_wave(surge_m: np.ndarray, sway_m: np.ndarray, yaw_rad: np.ndarray, dx_m: np.ndarray,
                      arm_m: np.ndarray, time_s: float, amplitude_m: np.ndarray, kc: np.ndarray, ks: np.ndarray,
                      omega_e_rad_s: np.ndarray, phase_rad: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`station_wave` at the stations of a batch of ships, for a time-stepping loop.

    The stations of run ``b`` stand at ``X = surge_b + dx``, ``Y = sway_b + arm ψ_b`` (first order
    in yaw; ``dx`` from the earth origin, ``arm`` from G); ``kc = k cos β``, ``ks = k sin β``.
    Returns ``ζ = ζa cos(kc X + ks Y - ω_e t + ε)`` and ``ζ_x = -ζa (kc cos ψ + ks sin ψ)
    sin(...)``, each ``(batch, n_stations)`` — :func:`station_wave`'s values (tests), compiled
    with numba when available. Every argument but ``time_s`` is a 1-D float array (per run, or
    per station for ``dx_m`` and ``arm_m``).
    """
    nb, ns = surge_m.size, dx_m.size
    if _ship_wave is None:
        X = surge_m[:, None] + dx_m[None, :]
        Y = sway_m[:, None] + arm_m[None, :] * yaw_rad[:, None]
        ph = kc[:, None] * X + ks[:, None] * Y + (phase_rad - omega_e_rad_s * time_s)[:, None]
        a = amplitude_m[:, None]
        slope = -a * (kc * np.cos(yaw_rad) + ks * np.sin(yaw_rad))[:, None]
        return a * np.cos(ph), slope * np.sin(ph)
    zeta, zx = np.empty((nb, ns)), np.empty((nb, ns))
    _ship_wave(surge_m, sway_m, yaw_rad, dx_m, arm_m, float(time_s), amplitude_m, kc, ks, omega_e_rad_s,
               phase_rad, zeta, zx)
    return zeta, zx


@dataclass(frozen=True)
class PressureForces:
    """Pressure forces on the hull for a batch of poses (gravity not included).

    Attributes
    ----------
    fx : numpy.ndarray
        ``(batch,)`` surge force [N], earth-horizontal along the ship's x (Froude–Krylov only:
        the hydrostatic pressure has no horizontal resultant).
    fz : numpy.ndarray
        ``(batch,)`` vertical force [N], up (buoyancy plus Froude–Krylov).
    mx, my, mz : numpy.ndarray
        ``(batch,)`` roll, pitch and yaw moments about G [N m] (``mx > 0`` lifts port, ``my > 0``
        bow down, ``mz > 0`` bow to port).
    volume : numpy.ndarray
        ``(batch,)`` volume below the instantaneous surface [m³].
    station : dict or None
        With ``per_station=True``: ``(batch, n_stations)`` arrays per unit length ``fx``, ``fz``
        [N/m], ``mx``, ``my``, ``mz`` [N m/m] (``my`` including ``-(x - x_G) fz``), ``area``
        [m²] and the water level ``w`` [m]; their sums with the quadrature weights are the
        totals. Also the sectional integrals over the wet section ``m_xi`` = ∫∫ξ dA [m³], ``i0``
        = ∫∫e^{kη} dA [m²], ``i1`` = ∫∫ξ e^{kη} dA [m³] and (with ``zeta_x`` or ``tilt_arm``)
        ``i2`` = ∫∫η e^{kη} dA [m³] (``k = 0`` values without the exponential).
    """

    fx: np.ndarray
    fz: np.ndarray
    mx: np.ndarray
    my: np.ndarray
    mz: np.ndarray
    volume: np.ndarray
    station: dict[str, np.ndarray] | None = None


class HullPressure:
    """Pressure-integration kernel for one hull and loading (see the module docstring).

    Parameters
    ----------
    ship_or_hull : Ship or Hull
        A :class:`rollkit.ship.Ship` (its ``lpp_m``, ``draft_m``, ``trim_m``, ``kg_m``, LCG,
        ``rho_kg_m3`` and ``g_m_s2`` are the defaults) or a bare :class:`rollkit.geometry.hull.Hull`
        (then ``kg_m`` and ``lcg_m`` are required).
    lpp_m : float, optional
        Length between perpendiculars [m] (``x_ref = Lpp/2``; default the ship's, or the station
        extent of a hull).
    kg_m, lcg_m : float, optional
        Centre of gravity above the keel and from the AP [m].
    draft_m, trim_m : float, optional
        Calm equilibrium draught at midships and trim (by the stern) [m]: the reference of
        ``heave_m`` in :meth:`forces` (a bare hull without them can use
        :meth:`forces_at_level` only).
    rho, g : float, optional
        Water density [kg/m³] (default 1025) and gravity [m/s²] (default 9.81).
    quadrature : {'simpson', 'trapezoid'}, optional
        Integration along x (as :mod:`rollkit.hydrostatics.static`).

    Attributes
    ----------
    x : numpy.ndarray
        Station positions from the AP [m].
    weights : numpy.ndarray
        Quadrature weights along x [m].
    x_ref, lpp, kg, lcg, rho, g : float
    draft, pitch0 : float or None
        Calm draught [m] and pitch ``τ0 = -trim/Lpp`` [rad] of the loading.
    """

    def __init__(self, ship_or_hull: Ship | Hull, lpp_m: float | None = None, *,
                 kg_m: float | None = None, lcg_m: float | None = None,
                 draft_m: float | None = None, trim_m: float | None = None,
                 rho: float | None = None, g: float | None = None,
                 quadrature: str = "simpson") -> None:
        if isinstance(ship_or_hull, Hull):
            hull, ship = ship_or_hull, None
        else:
            hull, ship = getattr(ship_or_hull, "hull", None), ship_or_hull
            if not isinstance(hull, Hull):
                raise ValueError("ship_or_hull: expected a rollkit.ship.Ship or rollkit.geometry.hull.Hull, "
                                 f"got {type(ship_or_hull).__name__}")

        def pick(name: str, given, attr: str | None, default=None):
            value = given if given is not None else (getattr(ship, attr, None) if ship is not None and attr else None)
            if value is None:
                value = default
            if value is None:
                return None
            try:
                v = float(value)
            except (TypeError, ValueError):
                raise ValueError(f"{name} must be a number, got {value!r}") from None
            if not np.isfinite(v):
                raise ValueError(f"{name} must be finite, got {value!r}")
            return v

        self.lpp = _lpp(hull, pick("lpp_m", lpp_m, "lpp_m"))
        self.x_ref = self.lpp / 2.0
        sec = _sections(hull, quadrature)
        self.quadrature = sec.quadrature
        self.x = sec.x
        self.weights = sec.weights
        self.kg = pick("kg_m", kg_m, "kg_m")
        if self.kg is None:
            raise ValueError("kg_m: required for a bare Hull (the height of G above the keel [m])")
        lcg = pick("lcg_m", lcg_m, None)
        if lcg is None and ship is not None:
            lcg = float(ship.lcg)
        if lcg is None:
            raise ValueError("lcg_m: required for a bare Hull (the LCG from the AP [m])")
        self.lcg = lcg
        self.rho = pick("rho", rho, "rho_kg_m3", RHO_SEA)
        self.g = pick("g", g, "g_m_s2", G_STD)
        if self.rho <= 0 or self.g <= 0:
            raise ValueError(f"rho and g must be positive, got rho={self.rho!r}, g={self.g!r}")
        self.draft = pick("draft_m", draft_m, "draft_m")
        trim = pick("trim_m", trim_m, "trim_m", 0.0)
        self.pitch0 = -trim / self.lpp
        self.name = hull.name
        # closed full polygons: vertex M repeats vertex 0, so edges are slices (no np.roll)
        yy = np.concatenate([sec.y, sec.y[:, :1]], axis=1)
        zz = np.concatenate([sec.z, sec.z[:, :1]], axis=1)
        self._yt = np.ascontiguousarray(yy.T[:, None, :])      # (M+1, 1, S)
        self._zt = np.ascontiguousarray(zz.T[:, None, :])
        self._depth = float(sec.z_max - sec.z_min)
        self._eps2 = (1e-9 * max(self._depth, 1.0)) ** 2
        self._zero_cache: dict[tuple, np.ndarray] = {}
        self._buffers: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self._rg = float(self.rho * self.g)
        self._kg_f, self._eps2_f = float(self.kg), float(self._eps2)
        self._d_g = None if self.draft is None else float(self.draft + self.pitch0 * (self.lcg - self.x_ref))
        self._ys = np.ascontiguousarray(yy, dtype=float)      # (S, M+1): the compiled kernel's layout
        self._zs = np.ascontiguousarray(zz, dtype=float)
        self._wx = self.weights * (self.x - self.lcg)       # pitch arm weights
        self._xr = self.x - self.x_ref
        self._xg = np.ascontiguousarray(self.x - self.lcg, dtype=float)
        self.n_stations = self.x.size
        # the lean kernel's packed constants (:func:`_lean_py`): polygons and long-edge flags,
        # station rows, scalars, series tables
        length = np.hypot(np.diff(yy, axis=1), np.diff(zz, axis=1))            # (S, M) edge lengths [m]
        ordinary = length <= _LEAN_EDGE_CAP * float(np.median(length))
        geom = np.zeros((3,) + yy.shape)
        geom[0], geom[1] = yy, zz
        geom[2, :, 1:] = ~ordinary
        self._lean_geom = geom
        self._lean_stn = np.ascontiguousarray(np.stack([self._xr, self.weights, self._wx, self._xg]), dtype=float)
        self._lean_cst = np.array([self.kg, self._eps2, 0.0 if self._d_g is None else self._d_g - self.kg,
                                   self.x_ref - self.lcg, self._rg, float(length[ordinary].max(initial=0.0)),
                                   float(_J_FAST)])
        self._lean_dummy: dict[int, tuple[np.ndarray, np.ndarray]] = {}

    # ------------------------------------------------------------------ pose -> water level
    def level(self, heave_m: np.ndarray | float, roll_rad: np.ndarray | float,
              pitch_rad: np.ndarray | float) -> np.ndarray:
        """Calm-water level ``w0`` at ``x_ref`` in the heeled section frame [m].

        ``w0 = KG cos φ - (KG - d_G) - h + θ (x_ref - x_G)``, ``d_G = T + τ0 (x_G - x_ref)``
        (first order in pitch; module docstring).

        Parameters
        ----------
        heave_m : array_like
            Heave of G [m], up, from the calm equilibrium of the loading.
        roll_rad, pitch_rad : array_like
            Heel ``φ`` [rad] and pitch ``θ`` [rad] (bow down; total, the loading's ``pitch0``
            included).

        Returns
        -------
        numpy.ndarray
            ``w0`` [m], broadcast shape.
        """
        if self.draft is None:
            raise ValueError("draft_m: the loading's draught is needed to measure heave; "
                             "give draft_m (or use forces_at_level)")
        d_g = self.draft + self.pitch0 * (self.lcg - self.x_ref)
        h, phi, th = (np.asarray(a, float) for a in (heave_m, roll_rad, pitch_rad))
        return self.kg * np.cos(phi) - (self.kg - d_g) - h + th * (self.x_ref - self.lcg)

    # ------------------------------------------------------------------ forces
    def forces(self, heave_m: np.ndarray | float, roll_rad: np.ndarray | float,
               pitch_rad: np.ndarray | float, zeta_m: np.ndarray | None = None,
               zeta_x: np.ndarray | None = None, k_rad_m: np.ndarray | float = 0.0, *,
               stretching: str = "wheeler", smith: bool = True, tilt_arm: bool = False,
               per_station: bool = False) -> PressureForces:
        """Hydrostatic plus Froude–Krylov forces for a batch of poses (gravity not included).

        Parameters
        ----------
        heave_m : array_like
            ``(batch,)`` heave of G [m], up, from the calm equilibrium of the loading.
        roll_rad : array_like
            ``(batch,)`` heel ``φ`` [rad], ``|φ| < π/2``, positive port up.
        pitch_rad : array_like
            ``(batch,)`` pitch ``θ`` [rad], positive bow down (total: the loading's
            :attr:`pitch0` included).
        zeta_m : array_like, optional
            ``(batch, n_stations)`` incident elevation at each station [m] (None: calm water).
        zeta_x : array_like, optional
            ``(batch, n_stations)`` its slope along the ship's x [-] (None: no surge force and
            no surge-force moments). See :func:`station_wave`.
        k_rad_m : float or array_like, optional
            Wave number [rad/m], scalar or ``(batch,)``.
        stretching : {'wheeler', 'none'}, optional
            Treatment of the dynamic pressure's decay up to the instantaneous surface.
        smith : bool, optional
            ``False``: hydrostatic pressure only, up to the instantaneous surface (no decay).
        tilt_arm : bool, optional
            ``False`` (default): the horizontal arm of the vertical pressure forces is ``x - x_G``
            (first-order trim, as :mod:`rollkit.hydrostatics.static`). ``True`` adds the tilt of the
            arm by the pitch, ``θ (v - v_G)``, i.e. ``M_y -= θ ∫∫ (v - v_G) f_z dA dx``: the
            linearised pitch stiffness then is ``ρ g ∇ GM_L`` (with ``∇ (KB - KG)``) instead of
            ``ρ g I_L`` about G.
        per_station : bool, optional
            Also return the sectional values (:class:`PressureForces`).

        Returns
        -------
        PressureForces
            ``fx``, ``fz`` [N], ``mx``, ``my``, ``mz`` [N m] about G, ``volume`` [m³].

        Raises
        ------
        ValueError
            Shapes or values of the arguments (named).
        """
        w0 = self.level(heave_m, roll_rad, pitch_rad)
        return self.forces_at_level(w0, roll_rad, pitch_rad, zeta_m, zeta_x, k_rad_m,
                                    stretching=stretching, smith=smith, tilt_arm=tilt_arm,
                                    per_station=per_station)

    def forces_at_level(self, level_m: np.ndarray | float, roll_rad: np.ndarray | float,
                        pitch_rad: np.ndarray | float, zeta_m: np.ndarray | None = None,
                        zeta_x: np.ndarray | None = None, k_rad_m: np.ndarray | float = 0.0, *,
                        stretching: str = "wheeler", smith: bool = True, tilt_arm: bool = False,
                        per_station: bool = False) -> PressureForces:
        """As :meth:`forces`, with the calm level ``w0`` at ``x_ref`` given instead of heave.

        ``w(x) = w0 + θ (x - x_ref) + ζ(x)`` in the heeled section frame: ``(w0, θ)`` are the
        ``water_level`` and ``-trim/Lpp`` of :func:`rollkit.hydrostatics.static.gz_in_waves`.

        Parameters
        ----------
        level_m : array_like
            ``(batch,)`` calm-water level at ``x_ref`` above the keel line, along the heeled
            vertical [m].
        roll_rad, pitch_rad, zeta_m, zeta_x, k_rad_m, stretching, smith, tilt_arm, per_station
            As :meth:`forces`.

        Returns
        -------
        PressureForces
        """
        if stretching not in STRETCHING:
            raise ValueError(f"stretching must be 'wheeler' or 'none', got {stretching!r}")
        w0, phi, th = self._pose(level_m, roll_rad, pitch_rad)
        nb = w0.size
        if not float(np.abs(phi).max()) < np.pi / 2:
            raise ValueError(f"roll_rad must be finite and lie in (-pi/2, pi/2), got {roll_rad!r}")
        zeta = self._station_array("zeta_m", zeta_m, nb)
        zx = self._station_array("zeta_x", zeta_x, nb)
        k = np.asarray(k_rad_m, float).reshape(-1)
        if k.size not in (1, nb):
            raise ValueError(f"k_rad_m: expected a scalar or shape ({nb},), got shape {np.shape(k_rad_m)}")
        kmin, kmax = (float(k[0]),) * 2 if k.size == 1 else (float(k.min()), float(k.max()))
        if not (kmin >= 0.0 and kmax * self._depth <= 600.0):
            raise ValueError(f"k_rad_m must be finite, >= 0 and <= 600/depth = {600 / self._depth:.3g} rad/m, "
                             f"got {k_rad_m!r}")
        if _FAST:   # compiled kernel: the whole batch in one loop, no temporaries
            return self._chunk_fast(w0, phi, th, zeta, zx, k, kmax, stretching, smith, tilt_arm,
                                    per_station, (level_m, roll_rad, pitch_rad))
        per = (self._yt.shape[0] - 1) * self.n_stations
        step = max(1, _CHUNK_ELEMS // per)
        if nb > step:   # cache-sized chunks of the batch (large temporaries cost more per element)
            parts = [self._chunk(w0[i:i + step], phi[i:i + step], th[i:i + step],
                                 None if zeta is None else zeta[i:i + step],
                                 None if zx is None else zx[i:i + step],
                                 k if k.size == 1 else k[i:i + step], kmax, stretching, smith,
                                 tilt_arm, per_station, (level_m, roll_rad, pitch_rad))
                     for i in range(0, nb, step)]
            station = None
            if per_station:
                station = {key: np.concatenate([q.station[key] for q in parts])
                           for key in parts[0].station}
            return PressureForces(*(np.concatenate([getattr(q, f) for q in parts])
                                    for f in ("fx", "fz", "mx", "my", "mz", "volume")), station=station)
        return self._chunk(w0, phi, th, zeta, zx, k, kmax, stretching, smith, tilt_arm, per_station,
                           (level_m, roll_rad, pitch_rad))

    def _chunk(self, w0, phi, th, zeta, zx, k, kmax, stretching, smith, tilt_arm, per_station,
               given) -> PressureForces:
        """The kernel on one chunk of the batch (arguments checked by :meth:`forces_at_level`)."""
        nb = w0.size
        use_exp = bool(smith) and zeta is not None and kmax > 0.0
        none = use_exp and stretching == "none"
        surge = zx is not None

        # ---- heeled polygons, layout (vertex, batch, station): edges are contiguous slices
        cphi, sphi = np.cos(phi), np.sin(phi)
        c3, s3 = cphi[None, :, None], sphi[None, :, None]
        Y, Z = self._yt, self._zt                               # (M+1, 1, S)
        w = th[:, None] * self._xr
        w += w0[:, None]                                        # (B, S) level
        if zeta is not None:
            w += zeta
        xi = c3 * Y
        xi -= s3 * Z                                            # (M+1, B, S)
        eta = s3 * Y
        eta += c3 * Z
        eta -= w
        bm = np.minimum(eta, self._zeros(eta.shape))            # clipped η = min(η, 0)
        xi0, eta0, b0 = xi[:-1], eta[:-1], bm[:-1]
        dxi = xi[1:] - xi0
        dv = eta[1:] - eta0
        den = dv * dv
        den += self._eps2
        r = dxi * dv
        r /= den                                                # Δξ/Δη, 0 for horizontal edges
        db = bm[1:] - b0
        a0 = eta0 - b0
        a0 *= r
        np.subtract(xi0, a0, out=a0)                            # ξ at the clipped start
        da = r * db
        a1 = a0 + da
        need_i2 = surge or tilt_arm
        need_meta = tilt_arm or (need_i2 and not use_exp)
        rows = ["area2", "mxi6"] + (["meta"] if need_meta else []) + (
            ["i0", "i1_2"] + (["i2"] if need_i2 else []) if use_exp else [])
        at = {name: n for n, name in enumerate(rows)}
        Q = np.empty((len(rows),) + da.shape)
        np.add(a0, a1, out=Q[0])                                # 2 × area integrand
        np.multiply(Q[0], a1, out=Q[1])
        Q[1] += a0 * a0                                         # 6 × ∫ξ dA integrand
        if need_meta:
            # ∫∫ η dA = Σ Δη [a0 b0 + (a0 Δη + Δξ b0)/2 + Δξ Δη/3]
            q = Q[at["meta"]]
            np.multiply(a0, b0, out=q)
            q += 0.5 * (a0 * db + da * b0)
            q += (1.0 / 3.0) * da * db
        if use_exp:
            kk = k[None, :, None] if k.size > 1 else k[0]
            kb = kk * bm
            e = np.exp(kb)
            F0, F1, F2 = _moments(kb[1:] - kb[:-1], e[:-1], e[1:], 2)
            G0 = np.multiply(a0, F0, out=Q[at["i0"]])           # I0 integrand
            G0 += np.multiply(da, F1, out=F0)
            G1 = np.multiply(a0, F1, out=F1)
            G1 += np.multiply(da, F2, out=F2)
            q = Q[at["i1_2"]]
            np.multiply(a0, G0, out=q)
            q += np.multiply(da, G1, out=F2)                    # 2 × I1 integrand
            if need_i2:
                q = Q[at["i2"]]
                np.multiply(b0, G0, out=q)
                q += np.multiply(db, G1, out=F2)                # I2 integrand
        sums = np.einsum("qmbs,mbs->qbs", Q, db)
        area = 0.5 * sums[0]
        m_xi = (1.0 / 6.0) * sums[1]
        m_eta = sums[at["meta"]] if need_meta else None
        xi_g = (-self.kg * sphi)[:, None]
        v_g = (self.kg * cphi)[:, None]
        arm = w - v_g                                           # height of the surface above G
        if use_exp:
            i0, i1 = sums[at["i0"]], 0.5 * sums[at["i1_2"]]
            i2 = sums[at["i2"]] if need_i2 else None
            k2 = k[:, None] if k.size > 1 else k[0]
            kz = k2 * zeta
            if none:
                ekz = np.exp(kz)
                alpha, gamma = zeta * ekz, ekz
            else:
                alpha, gamma = zeta, 1.0 - kz
            ka = k2 * alpha
            fz = area - ka * i0
            mx = (m_xi - xi_g * area) - ka * (i1 - xi_g * i0)
            mv = (m_eta + arm * area) - ka * (i2 + arm * i0) if tilt_arm else None
        else:
            i0, i1, i2, gamma = area, m_xi, m_eta, 1.0
            fz = area
            mx = m_xi - xi_g * area
            mv = m_eta + arm * area if tilt_arm else None
        if none:
            # waterline chords: ± ξ at the crossings (+ leaving the water, - entering)
            dry = (eta > 0.0).astype(float)
            sgn = dry[1:] - dry[:-1]
            xc = xi0 - r * eta0
            chord = np.einsum("qmbs,mbs->qbs", np.stack([sgn, sgn * xc]), xc)
            bw, bw1 = chord[0], 0.5 * chord[1]
            P = alpha - zeta
            fz = fz + P * bw
            mx = mx + P * (bw1 - xi_g * bw)
            if tilt_arm:
                mv = mv + P * arm * bw
        rg = self.rho * self.g
        W = self.weights
        res = np.empty((5, nb))
        res[1] = fz @ W
        res[2] = mx @ W
        my = -(fz @ self._wx)
        if tilt_arm:
            mv = th[:, None] * mv                               # θ (v - v_G): tilt of the arm
            my -= mv @ W
        fx = mz = myv = None
        if surge:
            gi0 = gamma * i0
            fx = -zx * gi0
            myv = -zx * (gamma * i2 + arm * gi0)
            mz = zx * (gamma * (i1 - xi_g * i0))
            if none:
                fx = fx - zx * P * bw
                myv = myv - zx * P * arm * bw
                mz = mz + zx * P * (bw1 - xi_g * bw)
            res[0] = fx @ W
            res[4] = mz @ W
            my = my + myv @ W
        else:
            res[0] = 0.0
            res[4] = 0.0
        res[3] = my
        res *= rg
        vol = area @ W
        if not np.isfinite(res).all():
            self._raise_nonfinite(*given, zeta, zx)
        station = None
        if per_station:
            zero = np.zeros_like(fz)
            my_s = -(self.x - self.lcg) * fz
            if myv is not None:
                my_s = my_s + myv
            if tilt_arm:
                my_s = my_s - mv
            station = {"fz": rg * fz, "mx": rg * mx, "my": rg * my_s,
                       "fx": rg * fx if fx is not None else zero, "mz": rg * mz if mz is not None else zero,
                       "area": area, "m_xi": m_xi, "i0": i0, "i1": i1, "w": w}
            if i2 is not None:
                station["i2"] = i2
        return PressureForces(fx=res[0], fz=res[1], mx=res[2], my=res[3], mz=res[4], volume=vol,
                              station=station)

    def _chunk_fast(self, w0, phi, th, zeta, zx, k, kmax, stretching, smith, tilt_arm, per_station,
                    given) -> PressureForces:
        """:meth:`_chunk` by the compiled kernel (:func:`_kernel_py`), whole batch at once."""
        nb = w0.size
        use_exp = bool(smith) and zeta is not None and kmax > 0.0
        none = use_exp and stretching == "none"
        surge = zx is not None
        th = np.ascontiguousarray(th, dtype=float)
        w = th[:, None] * self._xr
        w += w0[:, None]
        if zeta is not None:
            w += zeta
        kvec = np.full(nb, float(k[0])) if k.size == 1 else np.ascontiguousarray(k, dtype=float)
        zeta_c = np.ascontiguousarray(zeta, dtype=float) if use_exp else w
        zx_c = np.ascontiguousarray(zx, dtype=float) if surge else w
        st = np.empty((10, nb, self.n_stations))
        tot = np.empty((6, nb))
        _kernel(self._ys, self._zs, np.cos(phi), np.sin(phi), w, kvec, zeta_c, zx_c, th, self.weights,
                self._wx, self._xg, float(self.kg), float(self._eps2), _COEF_FAST, _C_TERMS, _EINV, use_exp, none, surge,
                bool(tilt_arm), st, tot)
        rg = self.rho * self.g
        res = tot[:5] * rg
        if not np.isfinite(res).all():
            self._raise_nonfinite(*given, zeta, zx)
        station = None
        if per_station:
            station = {"fz": rg * st[5], "mx": rg * st[6], "my": rg * st[7], "fx": rg * st[8],
                       "mz": rg * st[9], "area": st[0], "m_xi": st[1], "i0": st[2], "i1": st[3], "w": w}
            if surge or tilt_arm:
                station["i2"] = st[4]
        return PressureForces(fx=res[0], fz=res[1], mx=res[2], my=res[3], mz=res[4], volume=tot[5],
                              station=station)

    def forces_array(self, heave_m: np.ndarray, roll_rad: np.ndarray, pitch_rad: np.ndarray,
                     zeta_m: np.ndarray | None = None, zeta_x: np.ndarray | None = None,
                     k_rad_m: np.ndarray | None = None, *, stretching: str = "wheeler", smith: bool = True,
                     tilt_arm: bool = True) -> np.ndarray:
        """:meth:`forces` for a time-stepping loop: ``(fx, fz, mx, my, mz)`` as one ``(5, batch)`` array.

        The same integrals, without the argument checks and the :class:`PressureForces`
        wrapping (tens of microseconds per call, which a 6-DOF step pays four times): the
        caller passes float arrays of the documented shapes — ``heave_m, roll_rad, pitch_rad``
        ``(batch,)`` (``pitch_rad`` contiguous), ``zeta_m, zeta_x`` ``(batch, n_stations)``
        contiguous or None, ``k_rad_m`` ``(batch,)`` contiguous, > 0 — and ``|roll| < π/2``. Without numba this is :meth:`forces`. A
        non-finite result still raises (as :meth:`forces`). With numba the lean kernel
        (:func:`_lean_py`, module switch ``_LEAN``) computes it, else :func:`_kernel_py`.

        Returns
        -------
        numpy.ndarray
            ``(5, batch)``: ``fx, fz`` [N], ``mx, my, mz`` [N m] about G (gravity not included).
        """
        if not _FAST or self.draft is None:
            f = self.forces(heave_m, roll_rad, pitch_rad, zeta_m, zeta_x, 0.0 if k_rad_m is None else k_rad_m,
                            stretching=stretching, smith=smith, tilt_arm=tilt_arm)
            return np.stack([f.fx, f.fz, f.mx, f.my, f.mz])
        if _LEAN:
            return self._forces_lean(heave_m, roll_rad, pitch_rad, zeta_m, zeta_x, k_rad_m, stretching, smith,
                                     tilt_arm)
        return self._forces_array_kernel(heave_m, roll_rad, pitch_rad, zeta_m, zeta_x, k_rad_m, stretching,
                                         smith, tilt_arm)

    def _forces_lean(self, heave_m, roll_rad, pitch_rad, zeta_m, zeta_x, k_rad_m, stretching, smith,
                     tilt_arm) -> np.ndarray:
        """:meth:`forces_array` by the lean kernel (:func:`_lean_py`): one compiled call, ~12 arguments."""
        nb = heave_m.shape[0]
        use_exp = bool(smith) and zeta_m is not None and k_rad_m is not None
        flags = ((_USE_EXP | (_NONE if stretching == "none" else 0)) if use_exp else 0) | (
            (_SURGE if zeta_x is not None else 0) | (_TILT if tilt_arm else 0) | (_WAVY if zeta_m is not None else 0))
        if zeta_m is None or zeta_x is None or not use_exp:
            dummy = self._lean_dummy.get(nb)
            if dummy is None:
                if len(self._lean_dummy) > 8:
                    self._lean_dummy.clear()
                dummy = self._lean_dummy[nb] = (np.zeros((nb, self.n_stations)), np.zeros(nb))
            zeta_m = dummy[0] if zeta_m is None else zeta_m
            zeta_x = dummy[0] if zeta_x is None else zeta_x
            k_rad_m = k_rad_m if use_exp else dummy[1]
        out = np.empty((5, nb))
        total = _lean(self._lean_geom, self._lean_stn, self._lean_cst, _LEAN_TAB, heave_m, roll_rad, pitch_rad,
                      zeta_m, zeta_x, k_rad_m, flags, out)
        if not math.isfinite(total):
            self._raise_nonfinite(heave_m, roll_rad, pitch_rad, zeta_m if flags & _WAVY else None,
                                  zeta_x if flags & _SURGE else None)
        return out

    def _forces_array_kernel(self, heave_m, roll_rad, pitch_rad, zeta_m, zeta_x, k_rad_m, stretching, smith,
                             tilt_arm) -> np.ndarray:
        """:meth:`forces_array` by :func:`_kernel_py` (the lean kernel's reference; ``_LEAN = False``)."""
        nb = heave_m.shape[0]
        cphi, sphi = np.cos(roll_rad), np.sin(roll_rad)
        w = pitch_rad[:, None] * self._xr
        w += (self.kg * cphi + (self._d_g - self.kg) - heave_m + pitch_rad * (self.x_ref - self.lcg))[:, None]
        use_exp = bool(smith) and zeta_m is not None and k_rad_m is not None
        if zeta_m is not None:
            w += zeta_m
        bufs = self._buffers.get(nb)
        if bufs is None:
            if len(self._buffers) > 8:
                self._buffers.clear()
            bufs = self._buffers[nb] = (np.empty((10, nb, self.n_stations)), np.empty((6, nb)))
        st, tot = bufs
        surge = zeta_x is not None
        _kernel(self._ys, self._zs, cphi, sphi, w, k_rad_m if use_exp else self._zeros((nb,)),
                zeta_m if use_exp else w, zeta_x if surge else w, pitch_rad, self.weights, self._wx, self._xg,
                self._kg_f, self._eps2_f, _COEF_FAST, _C_TERMS, _EINV, use_exp, use_exp and stretching == "none",
                surge, bool(tilt_arm), st, tot)
        res = tot[:5] * self._rg
        if not np.isfinite(res).all():
            self._raise_nonfinite(heave_m, roll_rad, pitch_rad, zeta_m, zeta_x)
        return res

    # ------------------------------------------------------------------ helpers
    @staticmethod
    def _pose(level_m, roll_rad, pitch_rad) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        arrs = [np.asarray(a, dtype=float) for a in (level_m, roll_rad, pitch_rad)]
        if not (arrs[0].ndim == 1 and arrs[1].shape == arrs[0].shape == arrs[2].shape):
            try:
                arrs = np.broadcast_arrays(*(np.atleast_1d(a) for a in arrs))
            except ValueError:
                raise ValueError("level/heave, roll_rad and pitch_rad: expected scalars or arrays of "
                                 f"one shape (batch,), got {[np.shape(a) for a in (level_m, roll_rad, pitch_rad)]}"
                                 ) from None
            if arrs[0].ndim != 1:
                raise ValueError("level/heave, roll_rad and pitch_rad: expected shape (batch,), got "
                                 f"{arrs[0].shape}")
        return arrs[0], arrs[1], arrs[2]

    def _zeros(self, shape: tuple) -> np.ndarray:
        z = self._zero_cache.get(shape)
        if z is None:
            if len(self._zero_cache) > 8:
                self._zero_cache.clear()
            z = self._zero_cache[shape] = np.zeros(shape)
        return z

    def _station_array(self, name: str, value, nb: int) -> np.ndarray | None:
        if value is None:
            return None
        a = np.asarray(value, float)
        if a.ndim == 1 and a.size == self.n_stations:
            a = np.broadcast_to(a, (nb, self.n_stations))
        if a.shape != (nb, self.n_stations):
            raise ValueError(f"{name}: expected shape (batch, n_stations) = ({nb}, {self.n_stations}), "
                             f"got {a.shape}")
        return a

    @staticmethod
    def _raise_nonfinite(*args) -> None:
        names = ("level_m/heave_m", "roll_rad", "pitch_rad", "zeta_m", "zeta_x")
        for n in (1, 2, 0, 3, 4):
            name, a = names[n], args[n]
            if a is not None and not np.all(np.isfinite(np.asarray(a, float))):
                raise ValueError(f"{name} must be finite (got NaN or inf)")
        raise ValueError("pressure integration produced a non-finite force: check the pose and wave")
