"""The ``3dof`` and ``6dof`` rungs' step loop, compiled (numba): a block of steps in one call.

:meth:`rollkit.dynamics.hull.HullSimulator.simulate` steps its batch with NumPy calls (about
90 µs of Python per RK4 stage around a ~55 µs pressure kernel). :func:`hull_block` runs the
same step — the radiation memory pushed and convolved from its ring buffer
(:class:`rollkit.hydrodynamics.retardation.RadiationMemory`: the velocity, plus the
displacement at speed; μ extrapolated with the previous step's to t + dt/2 and t + dt), the
four stages of :func:`rollkit.core.odeint.rk4_step` in their order, each with the station wave
(:func:`rollkit.hydrostatics.pressure._ship_wave_py`), the lean pressure kernel
(:func:`rollkit.hydrostatics.pressure._lean_py`), weight, heeling-arm moment, diffraction, the
viscous roll damping (:func:`rollkit.dynamics.gz_loop._damping`), the constant damping and
stiffness and the memory force, then the checks of
:class:`rollkit.dynamics.steps.BlowUpMonitor` and the capsize freeze — for the steps of one
block, writing the output buffer every ``stride`` steps.

In an irregular sea (:func:`sea_arguments`, from the run's set-up
:class:`~rollkit.dynamics.forces.HydrostaticFroudeKrylov` and
:class:`~rollkit.dynamics.forces.Diffraction`) each stage takes instead the sea's station wave
from its fixed phasors (:func:`_sea_wave`, as :meth:`rollkit.dynamics.forces._SeaStations.wave`:
one rotation per component and run) and the multi-exponential kernel
(:func:`rollkit.hydrostatics.pressure_sea._sea_py`, one thread), and adds the diffraction of every
component; the rest of the step (memory, damping, checks, capsizes, hand-back) is the same code.

With two or more threads allowed (:func:`threads`: not under pytest-xdist, ``OMP_NUM_THREADS`` and
``NUMBA_NUM_THREADS`` not 1) the pressure kernel of each stage may be the threaded one
(:func:`rollkit.hydrostatics.pressure._lean_par_py`: the (run, station) pairs among the threads,
summed in a fixed order, so the numbers do not depend on it); it is used only while it is faster
than the one-thread kernel (:func:`_blocks`: it needs a free core, four synchronisations a step).

Nothing is raised here: a step that would fail (a non-finite force, state or memory sample, a
sawtooth, a capsize in one jump) is undone (memory buffer, pointer and μ of the previous step
restored, the monitor's counters untouched) and reported, and the caller steps on from it with
the Python loop, which raises its error. The Python loop stays the reference (tests compare
the two) and is used without numba (``ROLLKIT_NO_NUMBA=1``).
"""

from __future__ import annotations

import math
import os
import time

import numpy as np

__all__ = ["available", "hull_block", "sea_arguments", "DONE", "ALL_DEAD", "HANDBACK"]

#: :func:`hull_block` status: the block's steps were taken; every run is dead after the returned
#: step count; the step returned was not taken (the Python loop takes it and raises)
DONE, ALL_DEAD, HANDBACK = 0, 1, 2


def _ramp(t, ramp_s):  # pragma: no cover - compiled
    if t >= ramp_s or ramp_s <= 0.0:
        return 1.0
    return 0.5 * (1.0 - math.cos(math.pi * t / ramp_s))


def _sea_wave(surge, sway, yaw, t, r, sw, zeta, zx, cj, dj, pr, pq, ct, dt_, ob):  # pragma: no cover - compiled
    """An irregular sea at the stations (:meth:`rollkit.dynamics.forces._SeaStations.wave`): ζ, ζ_X, c, d.

    Per run and component one rotation ``g = e^{i(kc X + ks Y - ω_e t + ε)}`` at the reference
    point times the fixed station phasors ``e^{i kc x_s}``, projected on the basis weights
    ``a_i W_ij`` (the slopes' times ``-(kc cos ψ + ks sin ψ)``): the sums over the components
    accumulated per station (inner loops over the stations, independent). A run in a sea with
    oblique components has its phasors turned by ``e^{i ks (x_s - x_G) ψ}`` as well: one
    exponential per component at the first station and per distinct station spacing
    (:func:`sea_arguments`), the next stations by rotations; there the loops run station by
    station, the sums over the components in four partial sums.
    """
    kc, ks, we, eps, fre, fim, aw, oblique, arm0, dstep, didx = (sw[2], sw[3], sw[4], sw[5], sw[6], sw[7], sw[8],
                                                                 sw[9], sw[14], sw[15], sw[16])
    fre_s, fim_s, awt = sw[17], sw[18], sw[19]
    gar, gai, rr, ri, sc, ss, par, pai, sawt = ob
    nb, ns, nj = cj.shape
    nc = kc.shape[1]
    nd = dstep.size
    n4 = nc - nc % 4
    for b in range(nb):
        cy = math.cos(yaw[b])
        sy = math.sin(yaw[b])
        if oblique[b]:
            for i in range(nc):
                th = kc[b, i] * surge[b] + ks[b, i] * sway[b] - we[b, i] * t + eps[b, i]
                gar[i] = math.cos(th)
                gai[i] = math.sin(th)
                a = ks[b, i] * yaw[b]
                rr[i] = math.cos(arm0 * a)
                ri[i] = math.sin(arm0 * a)
                for k in range(nd):
                    sc[k, i] = math.cos(dstep[k] * a)
                    ss[k, i] = math.sin(dstep[k] * a)
                sl = -(kc[b, i] * cy + ks[b, i] * sy)
                for j in range(nj):
                    sawt[j, i] = sl * awt[b, j, i]
            for s in range(ns):
                if s > 0:   # e^{i ks (x_s - x_G) ψ} from the station before
                    k = didx[s]
                    for i in range(nc):
                        x = rr[i]
                        rr[i] = x * sc[k, i] - ri[i] * ss[k, i]
                        ri[i] = x * ss[k, i] + ri[i] * sc[k, i]
                for i in range(nc):
                    x = fre_s[b, s, i] * gar[i] - fim_s[b, s, i] * gai[i]
                    y = fre_s[b, s, i] * gai[i] + fim_s[b, s, i] * gar[i]
                    par[i] = x * rr[i] - y * ri[i]
                    pai[i] = x * ri[i] + y * rr[i]
                for j in range(nj):
                    c0 = c1 = c2 = c3 = 0.0
                    d0 = d1 = d2 = d3 = 0.0
                    for i in range(0, n4, 4):
                        c0 += par[i] * awt[b, j, i]
                        c1 += par[i + 1] * awt[b, j, i + 1]
                        c2 += par[i + 2] * awt[b, j, i + 2]
                        c3 += par[i + 3] * awt[b, j, i + 3]
                        d0 += pai[i] * sawt[j, i]
                        d1 += pai[i + 1] * sawt[j, i + 1]
                        d2 += pai[i + 2] * sawt[j, i + 2]
                        d3 += pai[i + 3] * sawt[j, i + 3]
                    for i in range(n4, nc):
                        c0 += par[i] * awt[b, j, i]
                        d0 += pai[i] * sawt[j, i]
                    ct[j, s] = (c0 + c1) + (c2 + c3)
                    dt_[j, s] = (d0 + d1) + (d2 + d3)
        else:
            for j in range(nj):
                for s in range(ns):
                    ct[j, s] = 0.0
                    dt_[j, s] = 0.0
            for i in range(nc):
                th = kc[b, i] * surge[b] + ks[b, i] * sway[b] - we[b, i] * t + eps[b, i]
                gr = math.cos(th)
                gi = math.sin(th)
                for s in range(ns):
                    pr[s] = fre[b, i, s] * gr - fim[b, i, s] * gi
                    pq[s] = fre[b, i, s] * gi + fim[b, i, s] * gr
                sl = -(kc[b, i] * cy + ks[b, i] * sy)
                for j in range(nj):
                    w = aw[b, i, j]
                    q = sl * w
                    for s in range(ns):
                        ct[j, s] += pr[s] * w
                        dt_[j, s] += pq[s] * q
        for s in range(ns):
            z = 0.0
            zs = 0.0
            for j in range(nj):
                c = ct[j, s]
                d = dt_[j, s]
                if r != 1.0:
                    c *= r
                    d *= r
                cj[b, s, j] = c
                dj[b, s, j] = d
                z += c
                zs += d
            zeta[b, s] = z
            zx[b, s] = zs


def _accel(t, qs, vs, mu, use_mu, acc, act, w, c, wv, dm, sw):  # pragma: no cover - compiled
    """Accelerations of the active dofs at stage time ``t``; False when the pressure force is not finite."""
    qf, vf, heave, roll, pitch, surge, sway, yaw, ampt, zeta, zx, out5, F, par, rows, work, cj, dj, pr, pq, ct, dt_, ob, ds = w
    (heave_eq, pitch_eq, heel_eq, heel_arm, mg, BaT, CaT, MinvT, dx_st, arm_st, ramp_s, flags, geom, stn, cst,
     tab) = c
    waving, amp, kc, ks, we_w, phase, kvec, diffracting, fd_re, fd_im, we_run = wv
    kind, inertia, nu, alpha, beta, omega, a0, da, n, a_last, offset, flat, last, slope = dm
    sea, kappa, sea_diff, sfd_re, sfd_im, sfd_we = sw[0], sw[1], sw[10], sw[11], sw[12], sw[13]
    nb = qs.shape[0]
    na = act.size
    for b in range(nb):
        for i in range(6):
            qf[b, i] = 0.0
            vf[b, i] = 0.0
        for j in range(na):
            qf[b, act[j]] = qs[b, j]
            vf[b, act[j]] = vs[b, j]
        heave[b] = qf[b, 2] + heave_eq
        roll[b] = qf[b, 3]
        pitch[b] = qf[b, 4] + pitch_eq
        surge[b] = qf[b, 0]
        sway[b] = qf[b, 1]
        yaw[b] = qf[b, 5]
    r = _ramp(t, ramp_s)
    if waving:
        for b in range(nb):
            ampt[b] = amp[b] * r
        _ship_wave(surge, sway, yaw, dx_st, arm_st, t, ampt, kc, ks, we_w, phase, zeta, zx)
    if sea:   # an irregular sea: its station wave and the multi-exponential kernel
        _sea_wave(surge, sway, yaw, t, r, sw, zeta, zx, cj, dj, pr, pq, ct, dt_, ob)
        total = _sea(geom, stn, cst, tab, heave, roll, pitch, zeta, zx, kappa, cj, dj, out5)
    elif par:   # the (run, station) pairs among threads; the same numbers as _lean, bit for bit
        total = _lean_par(geom, stn, cst, tab, heave, roll, pitch, zeta, zx, kvec, flags, out5, rows, work)
    else:
        total = _lean(geom, stn, cst, tab, heave, roll, pitch, zeta, zx, kvec, flags, out5)
    if not math.isfinite(total):
        return False
    for b in range(nb):
        F[0] = out5[0, b]
        F[1] = 0.0
        F[2] = out5[1, b] - mg
        F[3] = out5[2, b]
        F[4] = out5[3, b]
        F[5] = out5[4, b]
        if heel_arm != 0.0:
            F[3] += heel_arm * math.cos(roll[b]) * out5[1, b]
        if diffracting:
            cw = math.cos(we_run[b] * t)
            sn = math.sin(we_run[b] * t)
            for i in range(6):
                F[i] += r * (fd_re[b, i] * cw + fd_im[b, i] * sn)
        if sea_diff:   # per component: Re(F_i e^{-i ω_e,i t}), summed
            for i in range(6):
                ds[i] = 0.0
            for m in range(sfd_we.shape[1]):
                cm = math.cos(sfd_we[b, m] * t)
                sm = math.sin(sfd_we[b, m] * t)
                for i in range(6):
                    ds[i] += sfd_re[b, m, i] * cm + sfd_im[b, m, i] * sm
            for i in range(6):
                F[i] += r * ds[i]
        F[3] -= _damping(b, qf[b, 3] - heel_eq, vf[b, 3], kind, inertia, nu, alpha, beta, omega, a0, da, n,
                         a_last, offset, flat, last, slope)
        for j in range(na):
            sb = 0.0
            sc = 0.0
            for k in range(na):
                sb += vs[b, k] * BaT[k, j]
                sc += qs[b, k] * CaT[k, j]
            fa = F[act[j]] - sb
            fa -= sc
            if use_mu:
                fa -= mu[b, act[j]]
            F[6 + j] = fa
        for j in range(na):
            s = 0.0
            for k in range(na):
                s += F[6 + k] * MinvT[k, j]
            acc[b, j] = s
    return True


def _block_py(s0, s1, dt, act, roll_i, qa, va, traj, stride, alive, capsized, capsize_t, mon_d, mon_count,
              saw_steps, saw_floor, capsize, c, wv, dm, use_mem, buf, ptr, cols, w2, uses_disp, mu_prev,
              have_prev, sw, par):  # pragma: no cover - compiled
    nb, na = qa.shape
    ns = c[8].size
    nsc, nj, nsd = sw[8].shape[1], sw[8].shape[2], sw[15].size   # the sea's components, basis exponentials, spacings
    nss = ns if sw[0] else 1
    w = (np.zeros((nb, 6)), np.zeros((nb, 6)), np.empty(nb), np.empty(nb), np.empty(nb), np.empty(nb),
         np.empty(nb), np.empty(nb), np.empty(nb), np.zeros((nb, ns)), np.zeros((nb, ns)), np.empty((5, nb)),
         np.empty(6 + na), par, np.empty((nb, 7)), np.empty((nb * ns, 5)), np.zeros((nb, nss, nj)),
         np.zeros((nb, nss, nj)), np.empty(nss), np.empty(nss), np.empty((nj, nss)), np.empty((nj, nss)),
         (np.empty(nsc), np.empty(nsc), np.empty(nsc), np.empty(nsc), np.empty((nsd, nsc)), np.empty((nsd, nsc)),
          np.empty(nsc), np.empty(nsc), np.empty((nj, nsc))), np.empty(6))
    n = buf.shape[0] // 2
    nc = cols.size
    mu = np.zeros((nb, 6))
    mu_h = np.zeros((nb, 6))
    mu_e = np.zeros((nb, 6))
    mu_save = np.zeros((nb, 6))
    sample = np.empty((nc, nb))
    old_a = np.empty((nc, nb))
    old_b = np.empty((nc, nb))
    a1, a2, a3, a4 = np.empty((nb, na)), np.empty((nb, na)), np.empty((nb, na)), np.empty((nb, na))
    x2, v2, x3, v3, x4, v4 = (np.empty((nb, na)), np.empty((nb, na)), np.empty((nb, na)), np.empty((nb, na)),
                              np.empty((nb, na)), np.empty((nb, na)))
    qn, vn = np.empty((nb, na)), np.empty((nb, na))
    nd = np.empty((nb, na))
    ncount = np.empty((nb, na), np.int64)
    newly = np.zeros(nb, np.bool_)
    h2, h6 = 0.5 * dt, dt / 6.0
    for step in range(s0, s1):
        t = step * dt
        p = ptr[0]
        if use_mem:
            ok = True
            for ci in range(nc):
                col = cols[ci]
                for b in range(nb):
                    val = 0.0
                    for j in range(na):
                        if col < 6 and act[j] == col:
                            val = va[b, j]
                        elif col >= 6 and uses_disp and act[j] == col - 6:
                            val = qa[b, j]
                    sample[ci, b] = val
                    if not math.isfinite(val):
                        ok = False
            if not ok:
                return step, HANDBACK
            p = p - 1
            if p < 0:
                p += n
            for ci in range(nc):
                for b in range(nb):
                    old_a[ci, b] = buf[p, ci, b]
                    old_b[ci, b] = buf[p + n, ci, b]
                    buf[p, ci, b] = sample[ci, b]
                    buf[p + n, ci, b] = sample[ci, b]
            for b in range(nb):
                for i in range(6):
                    mu[b, i] = 0.0
            for lag in range(n):
                for ci in range(nc):
                    for b in range(nb):
                        val = buf[p + lag, ci, b]
                        for i in range(6):
                            mu[b, i] += w2[i, lag * nc + ci] * val
            for b in range(nb):
                for i in range(6):
                    d = mu[b, i] - mu_prev[b, i] if have_prev[0] else 0.0
                    mu_h[b, i] = mu[b, i] + 0.5 * d
                    mu_e[b, i] = mu[b, i] + d
        ok = _accel(t, qa, va, mu, use_mem, a1, act, w, c, wv, dm, sw)
        if ok:
            for b in range(nb):
                for j in range(na):
                    x2[b, j] = qa[b, j] + h2 * va[b, j]
                    v2[b, j] = va[b, j] + h2 * a1[b, j]
            ok = _accel(t + h2, x2, v2, mu_h, use_mem, a2, act, w, c, wv, dm, sw)
        if ok:
            for b in range(nb):
                for j in range(na):
                    x3[b, j] = qa[b, j] + h2 * v2[b, j]
                    v3[b, j] = va[b, j] + h2 * a2[b, j]
            ok = _accel(t + h2, x3, v3, mu_h, use_mem, a3, act, w, c, wv, dm, sw)
        if ok:
            for b in range(nb):
                for j in range(na):
                    x4[b, j] = qa[b, j] + dt * v3[b, j]
                    v4[b, j] = va[b, j] + dt * a3[b, j]
            ok = _accel(t + dt, x4, v4, mu_e, use_mem, a4, act, w, c, wv, dm, sw)
        any_new = False
        if ok:
            for b in range(nb):
                fin = True
                for j in range(na):
                    qn[b, j] = qa[b, j] + h6 * (va[b, j] + 2.0 * (v2[b, j] + v3[b, j]) + v4[b, j])
                    vn[b, j] = va[b, j] + h6 * (a1[b, j] + 2.0 * (a2[b, j] + a3[b, j]) + a4[b, j])
                    if not math.isfinite(qn[b, j]):
                        fin = False
                if alive[b] and not fin:
                    ok = False
            # BlowUpMonitor.step: the growing sawtooth
            for b in range(nb):
                for j in range(na):
                    d = qn[b, j] - qa[b, j]
                    growing = (d * mon_d[b, j] < 0.0) and (abs(d) > abs(mon_d[b, j])) and (abs(d) > saw_floor)
                    ncount[b, j] = mon_count[b, j] + 1 if growing else 0
                    nd[b, j] = d
                    if ncount[b, j] >= saw_steps and alive[b]:
                        ok = False
            # BlowUpMonitor.capsize: a capsize in one jump, or while a dof grows as a sawtooth
            for b in range(nb):
                newly[b] = alive[b] and abs(qn[b, roll_i]) >= capsize
                if newly[b]:
                    any_new = True
                    if abs(qn[b, roll_i] - qa[b, roll_i]) > capsize:
                        ok = False
                    for j in range(na):
                        if ncount[b, j] >= 3:
                            ok = False
        if not ok:   # undo the step's memory sample: the Python loop takes this step again
            if use_mem:
                for ci in range(nc):
                    for b in range(nb):
                        buf[p, ci, b] = old_a[ci, b]
                        buf[p + n, ci, b] = old_b[ci, b]
            return step, HANDBACK
        # commit
        if use_mem:
            ptr[0] = p
            for b in range(nb):
                for i in range(6):
                    mu_prev[b, i] = mu[b, i]
            have_prev[0] = True
        for b in range(nb):
            for j in range(na):
                mon_d[b, j] = nd[b, j]
                mon_count[b, j] = ncount[b, j]
        n_alive = 0
        for b in range(nb):
            if newly[b]:
                capsized[b] = True
                capsize_t[b] = t + dt
                alive[b] = False
                for j in range(na):
                    if not math.isfinite(qn[b, j]):
                        qn[b, j] = qa[b, j]
                    vn[b, j] = 0.0
            elif not alive[b]:
                for j in range(na):
                    qn[b, j] = qa[b, j]
                    vn[b, j] = 0.0
            if alive[b]:
                n_alive += 1
            for j in range(na):
                qa[b, j] = qn[b, j]
                va[b, j] = vn[b, j]
        if (step + 1) % stride == 0:
            k = (step + 1) // stride
            for b in range(nb):
                for j in range(na):
                    traj[k, b, act[j]] = qa[b, j]
        if n_alive == 0:
            return step + 1, ALL_DEAD
    return s1, DONE


def _compile():
    if os.environ.get("ROLLKIT_NO_NUMBA", "").strip().lower() in ("1", "true", "yes", "on"):
        return None
    try:
        import numba
    except ImportError:
        return None
    from rollkit.dynamics import gz_loop
    from rollkit.hydrostatics import pressure, pressure_sea

    if (pressure._lean is None or pressure._lean_par is None or pressure._ship_wave is None or not gz_loop.available()
            or pressure_sea._SEA is None):
        return None
    g = globals()
    g["_lean"] = pressure._lean
    g["_lean_par"] = pressure._lean_par
    g["_ship_wave"] = pressure._ship_wave
    g["_sea"] = pressure_sea._SEA
    g["_damping"] = gz_loop._damping
    jit = numba.njit(cache=True, nogil=True)
    g["_ramp"] = jit(_ramp)
    g["_sea_wave"] = jit(_sea_wave)
    g["_accel"] = jit(_accel)
    return jit(_block_py)


_BLOCK = _compile()

#: the pressure kernel's threads in :func:`hull_block`: None chooses (:func:`threads`), True forces
#: the threaded kernel (numba's thread count), False the one-thread kernel (tests; results equal)
PARALLEL: bool | None = None
_ONE = ("1",)


# Which kernel a block uses, per batch size, when threads are allowed: the one with the lower
# recent time per step. The threaded kernel synchronises its threads four times a step; on an idle
# machine that costs a few microseconds, on a loaded one a descheduled thread stalls every stage
# (measured: 12-60 ms a step instead of 0.4 ms on a 2-core machine at load 7-8). So the threaded
# kernel runs only while the 1-minute load average leaves a core free, in pieces of _PAR_STEPS
# steps, each timed: as soon as a piece is slower per step than the one-thread kernel's last
# block, the block finishes on one thread and the next try waits twice as many blocks as the last
# (at most _PROBE_MAX). The choice never changes a number: the two kernels agree bit for bit.
_PAR_STEPS = 10
_PROBE_MAX = 64
_TIMES: dict[int, list] = {}


#: steps taken with the threaded and with the one-thread pressure kernel (benchmarks report it)
STEPS_RUN = {"threaded": 0, "one_thread": 0}


_LAUNCHED = []


def _run(args: tuple, s0: int, s1: int, par: bool) -> tuple[int, int, float]:
    """:func:`_block_py` on steps ``s0 .. s1 - 1``: (step, status, wall seconds per step taken).

    The first call launches numba's threading layer (``numba.get_num_threads()``) whatever the
    kernel: the block's machine code holds the threaded kernel's calls into it, and a block loaded
    from numba's cache in a process where it was never launched has them unresolved (a call to
    address 0 as soon as the code runs, seen on the irregular-sea path, which asks no thread count).
    """
    if not _LAUNCHED:
        import numba

        numba.get_num_threads()
        _LAUNCHED.append(True)
    t0 = time.perf_counter()
    step, status = _BLOCK(s0, s1, *args, par)
    STEPS_RUN["threaded" if par else "one_thread"] += step - s0
    return step, status, (time.perf_counter() - t0) / max(step - s0, 1)


def _idle_core() -> bool:
    """Whether the 1-minute load average leaves at least one core of :func:`threads` free (True off Unix)."""
    try:
        load = os.getloadavg()[0]
    except (AttributeError, OSError):
        return True
    return load < threads() - 0.5


def _blocks(args: tuple, s0: int, s1: int, nb: int) -> tuple[int, int]:
    """Steps ``s0 .. s1 - 1`` with the kernel choice described above (``args``: :func:`_block_py`'s middle)."""
    if PARALLEL is not None or threads() < 2:
        step, status, _ = _run(args, s0, s1, threads() > 1)
        return step, status
    rec = _TIMES.setdefault(nb, [math.inf, 0, 1])   # one-thread s/step; blocks since the last try; interval
    rec[1] += 1
    if rec[0] != math.inf and rec[1] >= rec[2] and _idle_core():
        rec[1] = 0
        while s0 < s1:
            end = min(s1, s0 + _PAR_STEPS)
            step, status, per = _run(args, s0, end, True)
            if step < end or status != DONE:
                return step, status
            s0 = end
            if per >= rec[0]:   # lost: one thread for the rest, and a longer wait before the next try
                rec[2] = min(2 * rec[2], _PROBE_MAX)
                break
        else:
            rec[2] = 1
            return s1, DONE
    step, status, rec[0] = _run(args, s0, s1, False)
    return step, status


def threads() -> int:
    """Threads :func:`hull_block` gives the pressure kernel: 1 (the one-thread kernel) or numba's count.

    One thread inside a pytest-xdist worker (``PYTEST_XDIST_WORKER`` set: the workers already
    share the cores), when ``OMP_NUM_THREADS`` or ``NUMBA_NUM_THREADS`` is 1, when the process
    may run on one CPU only (its affinity mask) or numba's thread count
    (``numba.get_num_threads()``, at most ``NUMBA_NUM_THREADS``) is 1; :data:`PARALLEL` overrides.
    The result does not depend on it: the threaded kernel sums in a fixed order.
    """
    if _BLOCK is None:
        return 1
    if PARALLEL is not None:
        import numba

        return numba.get_num_threads() if PARALLEL else 1
    env = os.environ
    if env.get("PYTEST_XDIST_WORKER") or any(env.get(v, "").strip() in _ONE
                                             for v in ("OMP_NUM_THREADS", "NUMBA_NUM_THREADS")):
        return 1
    try:
        cpus = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):   # not on Linux
        cpus = os.cpu_count() or 1
    import numba

    return max(1, min(cpus, numba.get_num_threads()))


def available() -> bool:
    """Whether the compiled loop is in use (numba present and not switched off)."""
    return _BLOCK is not None


def sea_arguments(stations, diffraction) -> tuple:
    """:func:`hull_block`'s ``sea`` for a batch in irregular seas, from the set-up force models.

    ``stations`` is the :class:`rollkit.dynamics.forces._SeaStations` of the run's
    :class:`~rollkit.dynamics.forces.HydrostaticFroudeKrylov` (basis, weights, fixed station
    phasors), ``diffraction`` the run's :class:`~rollkit.dynamics.forces.Diffraction` (set up).
    Seas of fewer components than the largest are padded with components of zero amplitude.
    Returns ``(True, κ, kc, ks, ω_e, ε, Re e^{i kc x_s}, Im e^{i kc x_s}, a W, oblique,
    diffracting, Re F_D, Im F_D, ω_e of F_D, x_0 - x_G, spacings, spacing index, the station
    phasors' real and imaginary parts and the weights transposed)``: the per-run
    arrays (batch, components[, stations or ...]); the distinct station spacings and the index of
    each station's spacing from the one before (the yaw's phasors are rotated station to station
    by them).
    """
    st = stations
    nb, ns, nj = st.nb, st.ns, st.j
    nc = max(s.n_components for s in st.seas)
    kc, ks, we, eps = (np.zeros((nb, nc)) for _ in range(4))
    fre, fim = np.zeros((nb, nc, ns)), np.zeros((nb, nc, ns))
    aw = np.zeros((nb, nc, nj))
    for b, sea in enumerate(st.seas):
        n = sea.n_components
        kc[b, :n] = np.broadcast_to(st._kc[b], (n,))
        ks[b, :n] = np.broadcast_to(st._ks[b], (n,))
        we[b, :n] = st._we[b]
        eps[b, :n] = sea.phase_rad
        fre[b, :n] = st._fixed[b].real.T
        fim[b, :n] = st._fixed[b].imag.T
        aw[b, :n] = st._aw[b]
    oblique = np.array(st._oblique, np.bool_)
    arm = np.asarray(st.sim.arm_st, float)
    spacing = np.diff(arm)
    steps, idx = np.unique(spacing, return_inverse=True)
    dstep = steps if steps.size else np.zeros(1)
    didx = np.zeros(ns, np.int64)
    didx[1:] = idx
    dif = diffraction
    return (True, np.ascontiguousarray(st.kappa, dtype=float), kc, ks, we, eps, fre, fim, aw, oblique,
            bool(dif.active), np.ascontiguousarray(dif.fd.real), np.ascontiguousarray(dif.fd.imag),
            np.ascontiguousarray(dif.we, dtype=float), float(arm[0]), dstep, didx,
            np.ascontiguousarray(fre.transpose(0, 2, 1)), np.ascontiguousarray(fim.transpose(0, 2, 1)),
            np.ascontiguousarray(aw.transpose(0, 2, 1)))


def _no_sea(nb: int) -> tuple:
    """:func:`hull_block`'s ``sea`` for regular waves and calm water (nothing: one-element arrays)."""
    z2, z3 = np.zeros((nb, 1)), np.zeros((nb, 1, 1))
    return (False, np.zeros(1), z2, z2, z2, z2, z3, z3, z3, np.zeros(nb, np.bool_), False, np.zeros((nb, 1, 6)),
            np.zeros((nb, 1, 6)), z2, 0.0, np.zeros(1), np.zeros(1, np.int64), z3, z3, z3)


def hull_block(s0: int, s1: int, dt: float, act: np.ndarray, roll_i: int, qa: np.ndarray, va: np.ndarray,
               traj: np.ndarray, stride: int, alive: np.ndarray, capsized: np.ndarray, capsize_t: np.ndarray,
               monitor, consts: tuple, wave: tuple, damping: dict, memory, mu_prev: np.ndarray,
               have_prev: np.ndarray, sea: tuple | None = None) -> tuple[int, int]:
    """Take steps ``s0 .. s1 - 1`` of :meth:`HullSimulator.simulate`'s loop in machine code, in place.

    ``qa, va`` (batch, n_active) are the states at step ``s0`` and are left at the returned
    step; ``traj`` (n_out, batch, 6), ``alive``, ``capsized``, ``capsize_t``, the monitor's
    ``_d`` and ``_count``, the memory's ``_buf`` and ``_p`` (``memory`` None: constant
    radiation), ``mu_prev`` (batch, 6) and ``have_prev`` (1,) bool are updated as the Python
    loop updates them. ``consts`` is ``(heave_eq, pitch_eq, heel_eq, heel_arm, m g, BaT, CaT,
    MinvT, dx_st, arm_st, ramp_s, flags, geom, stn, cst, tab)`` (the last four the lean pressure
    kernel's), ``wave`` ``(waving, amplitude, kc, ks, omega_e, phase, k, diffracting, fd_re,
    fd_im, omega_e per run)`` and ``damping`` :meth:`RollDampingBatch.compiled_parameters`. The
    pressure kernel runs on :func:`threads` threads when that pays (module docstring); the results
    are the same bits either way.

    ``sea`` (an irregular sea, :func:`sea_arguments`; ``wave`` then calm and without diffraction)
    replaces the lean kernel by :func:`rollkit.hydrostatics.pressure_sea.sea_forces_compiled`'s on
    the sea's station wave (:meth:`rollkit.dynamics.forces._SeaStations.wave`) and adds the
    per-component diffraction (:class:`rollkit.dynamics.forces.Diffraction`); one thread.

    Returns
    -------
    (step, status)
        :data:`DONE` (``step = s1``), :data:`ALL_DEAD` (every run capsized; ``step`` steps taken)
        or :data:`HANDBACK` (step ``step`` not taken: it fails, and the Python loop takes it).
    """
    if _BLOCK is None:
        raise RuntimeError("hull_block: numba is not available (use the Python loop)")
    from rollkit.dynamics import steps

    d = damping
    dm = (d["kind"], d["inertia"], d["nu"], d["alpha"], d["beta"], d["omega"], d["a0"], d["da"], d["n"],
          d["a_last"], d["offset"], d["flat"], d["last"], d["slope"])
    if memory is not None:
        ptr = np.array([memory._p], np.int64)
        buf, cols, w2, uses = memory._buf, memory._cols.astype(np.int64), memory._w2, memory._uses_displacement
    else:
        ptr = np.zeros(1, np.int64)
        buf, cols, w2, uses = np.zeros((2, 1, qa.shape[0])), np.zeros(1, np.int64), np.zeros((6, 1)), False
    if not (monitor._d.flags.c_contiguous and monitor._d.dtype == np.float64):
        monitor._d = np.ascontiguousarray(monitor._d, dtype=float)
    if not (monitor._count.flags.c_contiguous and monitor._count.dtype == np.int64):
        monitor._count = np.ascontiguousarray(monitor._count, dtype=np.int64)
    args = (float(dt), act, int(roll_i), qa, va, traj, int(stride), alive, capsized, capsize_t, monitor._d,
            monitor._count, int(steps.SAWTOOTH_STEPS), float(steps.SAWTOOTH_FLOOR), float(monitor.capsize_rad),
            consts, wave, dm, memory is not None, buf, ptr, cols, w2, bool(uses), mu_prev, have_prev,
            sea if sea is not None else _no_sea(qa.shape[0]))
    if sea is not None:   # the sea kernel is serial
        step, status, _ = _run(args, int(s0), int(s1), False)
    else:
        step, status = _blocks(args, int(s0), int(s1), qa.shape[0])
    if memory is not None:
        memory._p = int(ptr[0])
    return int(step), int(status)
