"""Validation of the hull rungs on the C11 (issue 11 §2), each against an independent truth.

* linear limit: the 6-DOF and 3-DOF heave and pitch in small head and following waves
  against the frequency-domain response built here from the same A, B, excitation and
  hydrostatic stiffness;
* decay consistency: the 6-DOF with the decay-fitted roll damping gives the records' ν_e(A)
  and period back through the decay analysis;
* quasi-static: a heel held by a slowly applied moment and a frozen wave against
  :mod:`rollkit.hydrostatics` (GZ, sinkage, trim);
* parametric-roll onset: the ``gz`` rung against Floquet theory of its own GM(t);
* capsize: flagged, no NaN.

The radiation model (dense strip theory, ~25 s) is built once per module from one zero-speed
strip run; the same strip run gives the radiation model at forward speed (speed terms are
analytic).
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from rollkit import ship as ships
from rollkit.dynamics.hull import GZSimulator, HullSimulator, RegularWave
from rollkit.hydrodynamics.retardation import DEFAULT_OMEGA, RadiationModel
from rollkit.hydrodynamics.strip.ship import ship_coefficients
from rollkit.hydrostatics import HullPressure, station_wave, upright_hydrostatics

ROOT = Path(__file__).resolve().parents[1]
SHIP = ROOT / "data" / "c11" / "ship.json"


@pytest.fixture(scope="module")
def c11():
    return ships.load_ship(SHIP)


@pytest.fixture(scope="module")
def strip0(c11):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return ship_coefficients(c11, DEFAULT_OMEGA, 0.0)


@pytest.fixture(scope="module")
def rad(c11, strip0):
    return RadiationModel.from_strip(strip0, 0.0, offset_m=(c11.lcg - c11.lpp_m / 2, 0.0, c11.zg_m),
                                     ship_name=c11.name)


# ----------------------------------------------------------------------------- linear limit
def _kernel_forces(hp, zeta=None, zx=None, k=0.0, heave=0.0, pitch=0.0):
    f = hp.forces(np.array([heave]), np.array([0.0]), np.array([hp.pitch0 + pitch]), zeta, zx, k, tilt_arm=True)
    return np.array([f.fz[0], f.my[0]])


def _stiffness(hp):
    """Heave-pitch hydrostatic stiffness about G by central differences of the kernel."""
    C = np.zeros((2, 2))
    for j, eps in enumerate((1e-3, 1e-5)):
        d = np.zeros(2)
        d[j] = eps
        C[:, j] = -(_kernel_forces(hp, heave=d[0], pitch=d[1]) - _kernel_forces(hp, heave=-d[0], pitch=-d[1])) / (2 * eps)
    return C


def _froude_krylov(hp, wave, a=1e-3):
    """First-order Froude-Krylov heave force and pitch moment about G per unit amplitude (e^{-iωt}).

    The kernel at the calm pose under a 1 mm wave at t = 0 and t = T/4: Re(F) and Im(F).
    """
    k, w = wave.k, wave.omega
    out = []
    for t in (0.0, 0.5 * math.pi / w):
        z, zx = station_wave(hp.x[None] - hp.x_ref, 0.0, t, a, k, wave.heading_rad, w)
        out.append(_kernel_forces(hp, z, zx, k) - _kernel_forces(hp))
    return (out[0] + 1j * out[1]) / a


def frequency_domain_rao(ship, rad, wave):
    """Heave [m/m] and pitch [rad/m] RAO, e^{-iωt}, about G, zero speed.

    ``[-ω² (M + A(ω)) - iω B(ω) + C]⁻¹ (F_FK + F_D)`` over heave-pitch: A, B strip theory about
    G (``constant_coefficients``), C the kernel's stiffness (checked against the upright
    hydrostatics in :func:`test_kernel_stiffness_is_the_upright_hydrostatics`), F_FK the
    kernel's first-order Froude-Krylov force, F_D strip theory's diffraction moved to G.
    """
    hp = HullPressure(ship)
    w = wave.omega
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ds = ship_coefficients(ship, [w], 0.0, headings_rad=[wave.heading_rad])
    fd = ds["diffraction_force"].isel(omega=0, wave_direction=0)
    fz, my = complex(fd.sel(influenced_dof="Heave")), complex(fd.sel(influenced_dof="Pitch"))
    x_g = ship.lcg - ship.lpp_m / 2
    F = np.array([fz, my + x_g * fz]) + _froude_krylov(hp, wave)       # M_G = M_O + (x_G - x_O) F_z
    A, B = rad.constant_coefficients(w)
    i = [2, 4]
    M = np.diag([ship.mass_kg, ship.pitch_inertia_kg_m2])
    Z = -w**2 * (M + A[np.ix_(i, i)]) - 1j * w * B[np.ix_(i, i)] + _stiffness(hp)
    return np.linalg.solve(Z, F)


def harmonic(t, y, omega, tail_s):
    """Complex amplitude X of y ≈ c + Re(X e^{-iωt}) by least squares over the last tail_s."""
    sel = t >= t[-1] - tail_s
    X = np.column_stack([np.ones(sel.sum()), np.cos(omega * t[sel]), np.sin(omega * t[sel])])
    c, *_ = np.linalg.lstsq(X, y[sel], rcond=None)
    return complex(c[1], c[2])


def test_kernel_stiffness_is_the_upright_hydrostatics(c11):
    """C33 = ρ g A_wp, C35 = ρ g A_wp (LCF - LCG), C55 = ρ g (∇ GM_L + A_wp (LCF - LCG)²) about G."""
    hs = upright_hydrostatics(c11)
    rg = c11.rho_kg_m3 * c11.g_m_s2
    awp, d = float(hs["waterplane_area"]), float(hs["lcf"]) - c11.lcg
    C = _stiffness(HullPressure(c11))
    # (C35: a pitch about G immerses the waterplane by θ (x - x_G); its sign is the sign convention's)
    assert C[0, 0] == pytest.approx(rg * awp, rel=1e-4)
    assert abs(C[0, 1]) == pytest.approx(rg * awp * abs(d), rel=1e-3)
    assert C[1, 0] == pytest.approx(C[0, 1], rel=1e-3)
    assert C[1, 1] == pytest.approx(rg * (float(hs["volume"]) * float(hs["gm_l"]) + awp * d**2), rel=1e-3)


# H = 0.02 m: the C11's offsets have a vertex (a knuckle in the frame lines) at the design
# waterline, so the kernel's force is piecewise quadratic in the elevation and its first
# harmonic has a ζa|ζa| part; at λ = 0.8 Lpp the heave force is a 30:1 cancellation along the
# hull, and H = 0.2 m already moves its first harmonic by -4 % (kernel alone, ship at rest),
# H = 0.02 m by -0.65 %. The linear limit needs the smaller wave.
LINEAR_H = 0.02
LAMBDAS = (0.8, 1.2, 2.0)
HEADINGS = (0.0, math.pi)
LINEAR_TOL = 0.02   # the 2 %


def _linear_runs(ship, rad, rung, radiation, lambdas=LAMBDAS, headings=HEADINGS, duration=150.0):
    sim = HullSimulator(ship, rung, radiation=radiation, radiation_model=rad)
    waves = [RegularWave(LINEAR_H, f * ship.lpp_m, b) for f in lambdas for b in headings]
    if radiation == "memory":   # one batch, dt of the shortest wave
        out = sim.simulate(waves=waves, duration_s=duration, roll0_rad=0.0)
        runs = [out.isel(run=i) for i in range(len(waves))]
    else:                       # constant coefficients: one frequency per run
        runs = [sim.simulate(w, duration_s=duration, roll0_rad=0.0).isel(run=0) for w in waves]
    rows = []
    for w, r in zip(waves, runs):
        rao = frequency_domain_rao(ship, rad, w)
        t = r["time"].values
        # last four wave periods: after the ramp (two periods) and the heave/pitch transients
        # (damping ratios ~0.2-0.3 at 9 s periods), >= 77 s into the run
        tail = 4 * 2 * math.pi / w.omega
        sim_x = [harmonic(t, r[name].values, w.omega, tail) for name in ("heave", "pitch")]
        err = [abs(s) / abs(x * w.amplitude_m) - 1 for s, x in zip(sim_x, rao)]
        phase = [math.degrees(np.angle(s / (x * w.amplitude_m))) for s, x in zip(sim_x, rao)]
        rows.append((w.length_m / ship.lpp_m, math.degrees(w.heading_rad), err, phase,
                     float(np.abs(r["roll"]).max())))
    return rows


def _check_linear(rows, label):
    lines = [f"{label}: lambda/Lpp {lam:.1f} beta {b:3.0f}: heave {e[0]:+.4f} ({p[0]:+.2f} deg), "
             f"pitch {e[1]:+.4f} ({p[1]:+.2f} deg)" for lam, b, e, p, _ in rows]
    print("\n".join(lines))
    for (lam, b, err, phase, roll), line in zip(rows, lines):
        assert roll < 1e-9, f"roll excited in a head/following wave: {line}"
        assert max(abs(e) for e in err) < LINEAR_TOL, line
        # 2 % of amplitude is ~1.1 deg of phase
        assert max(abs(p) for p in phase) < 1.2, line


@pytest.mark.slow
def test_linear_limit_6dof_memory(c11, rad):
    _check_linear(_linear_runs(c11, rad, "6dof", "memory"), "6dof memory")


@pytest.mark.slow
def test_linear_limit_6dof_constant(c11, rad):
    _check_linear(_linear_runs(c11, rad, "6dof", "constant"), "6dof constant")


@pytest.mark.slow
def test_linear_limit_3dof_memory(c11, rad):
    # the 3dof rung holds surge only: same heave/pitch excitation (the surge FK force's pitch
    # moment included) as 6dof
    _check_linear(_linear_runs(c11, rad, "3dof", "memory", lambdas=(0.8, 2.0), headings=(math.pi,)), "3dof memory")


# ----------------------------------------------------------------------------- decay consistency
DECAY_RECORDS = sorted((ROOT / "data" / "c11" / "decay").glob("c11_0kn_run*.csv"))


def _refit_decay(c11, rad, rung):
    """The records' fit, the rung's 600 s decay from 17 deg with that damping, refitted: the
    relative nu_e(A) error at 5-15 deg, the refit, the records' fit and the simulation."""
    from rollkit.analysis import decay
    from rollkit.core import io
    from rollkit.dynamics.ladder import simulate_ship

    fit = decay.fit_decay([io.read_record(p) for p in DECAY_RECORDS])
    out = simulate_ship(c11, rung=rung, roll_damping="decay", coefficients=dict(fit.damping.coef, omega=fit.omega0),
                        radiation_model=rad, duration_s=600.0, roll0_rad=math.radians(17.0))
    rec = xr.Dataset({"roll": ("time", out["roll"].values[0], {"units": "rad"})},
                     coords={"time": ("time", out["time"].values, {"units": "s"})})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        refit = decay.fit_decay([rec], model=fit.damping.model)
    A = np.radians([5.0, 7.5, 10.0, 12.5, 15.0])
    return refit.damping.nu_e(A) / fit.damping.nu_e(A) - 1, refit, fit, out


@pytest.fixture(scope="module")
def decay_case(c11, rad):
    """The 0 kn records' fit and the 6-DOF (sway free) decay from 17 deg with their damping, refitted."""
    nu_err, refit, fit, out = _refit_decay(c11, rad, "6dof")
    period = (2 * math.pi / fit.omega0, 2 * math.pi / refit.omega0)
    print(f"\ndecay consistency 6dof: records T = {period[0]:.3f} s, simulated T = {period[1]:.3f} s "
          f"({period[1] / period[0] - 1:+.4f}); nu_e error at 5/7.5/10/12.5/15 deg: {np.round(nu_err, 3)}")
    return fit, refit, nu_err, period, out


@pytest.mark.slow
def test_decay_consistency_period(decay_case):
    """The free-floating 6-DOF decay has the records' period within 1 % (issue 11 §2)."""
    _, _, _, (t_rec, t_sim), out = decay_case
    assert not bool(out["capsized"][0])
    assert t_sim == pytest.approx(t_rec, rel=0.01)


@pytest.mark.slow
def test_decay_consistency_damping(decay_case):
    """The 6-DOF decay refitted gives the records' nu_e(A) within 10 % at 5-15 deg (issue 11 §2).

    The decay damping added is the records' less the rung's own free-decay damping
    (``decay_radiation="rung"``): subtracting only strip theory's B44 gave +10 % at 5 deg to +22 %
    at 15 deg, the heel-induced heave and trim radiating at 2 omega counted twice."""
    _, _, nu_err, _, _ = decay_case
    assert np.all(np.abs(nu_err) < 0.10), nu_err


@pytest.mark.slow
def test_decay_consistency_gz_rung(c11, rad):
    """On the 1-DOF gz rung (no heave/pitch coupling, no station keeping) the decay damping's
    radiation split is exact: the refit gives the records' nu_e(A) within 10 % at 5-15 deg — the
    radiation part is not counted twice."""
    err, refit, _, _ = _refit_decay(c11, rad, "gz")
    print(f"\ndecay consistency gz: nu_e error {np.round(err, 4)}, T {2 * math.pi / refit.omega0:.3f} s")
    # counted twice, nu would be high by B44/(2 I) = 3.3e-4 1/s, 15 % of the records' nu at 5 deg
    assert np.all(np.abs(err) < 0.10), err


@pytest.mark.slow
def test_decay_consistency_3dof_rung(c11, rad):
    """The 3dof rung (sway held) with the records' damping gives them back within 10 % at 5-15 deg."""
    err, *_ = _refit_decay(c11, rad, "3dof")
    print(f"\ndecay consistency 3dof: nu_e error {np.round(err, 4)}")
    assert np.all(np.abs(err) < 0.10), err


def test_free_decay_damping_of_the_gz_rung_is_its_radiation_damping(c11, rad):
    """The gz rung's only damping is strip theory's linear B44 at its roll frequency: the free-decay
    estimator (extrema decrement) must find nu = B44 / (2 (I_xx + A44)) at small heels."""
    from rollkit.dynamics.ladder import free_decay_damping

    g = GZSimulator(c11, radiation_model=rad)
    omega = g.roll_frequency(None)
    a44, b44 = rad.constant_coefficients(omega)
    nu_true = b44[3, 3] / (2 * (c11.roll_inertia_kg_m2 + a44[3, 3]))
    a, nu, coef = free_decay_damping(g, heels_rad=np.radians([2.0, 4.0, 6.0]), periods=6)
    assert a.size >= 12 and np.all(np.degrees(a) < 6.1)
    np.testing.assert_allclose(nu, nu_true, rtol=0.05)
    np.testing.assert_allclose(np.polyval(coef, math.radians(3.0)), nu_true, rtol=0.05)


# ----------------------------------------------------------------------------- quasi-static
class _HeldHeel(HullSimulator):
    """The 3dof rung with an external roll moment per run, applied by a (1 - cos) ramp."""

    moment = np.zeros(1)
    ramp_moment_s = 100.0

    def _hydro(self, q, t, wave):
        out = super()._hydro(q, t, wave)
        if t > 0 and q.shape[0] == self.moment.size:    # (natural_frequencies probes other batches at t = 0)
            s = min(t / self.ramp_moment_s, 1.0)
            out[:, 3] += self.moment * 0.5 * (1.0 - math.cos(math.pi * s))
        return out


class _FrozenWave(RegularWave):
    """A regular wave held in place relative to the ship (encounter frequency 0: the crest at
    x = Lpp/2 - ε/k for ever), as gz_in_waves assumes."""

    def encounter_frequency(self, speed_m_s):
        return 0.0


def _settle(sim, wave, moments, duration=260.0):
    from rollkit.damping.roll import ViscousRollDamping

    sim.moment = np.asarray(moments, float)
    # heavy linear roll damping (nu = 0.15 1/s, ~0.55 of critical) settles the roll; heave and
    # pitch settle on their radiation damping
    inertia = sim.M_rb[3, 3] + sim.rad.a_inf[3, 3]
    damp = ViscousRollDamping("polynomial", inertia, 0.15)
    out = sim.simulate(wave, duration_s=duration, roll0_rad=np.zeros(len(moments)), roll_damping=[damp] * len(moments),
                       analyse=False)
    end = out.isel(time=slice(-40, None))
    spread = {k: float(np.ptp(end[k].values, axis=1).max()) for k in ("heave", "roll", "pitch")}
    assert spread["roll"] < 1e-5 and spread["heave"] < 1e-4 and spread["pitch"] < 1e-6, spread
    last = out.isel(time=-1)
    return last["heave"].values, last["roll"].values, last["pitch"].values


# Tolerances: the kernel integrates the same clipped sections as rollkit.hydrostatics (equal to
# round-off in calm water), so the difference is the simulator's pitch moment, which tilts the
# arm of the buoyancy by the pitch (tilt_arm, a term theta * BG * m g that gz_in_waves' "LCB under
# LCG" leaves out): it moves the trim by ~BG/GM_L = 9/420 ~ 2 % and the sinkage by
# (LCF - LCG) x that trim change (< 1 mm here); the heel it does not move at first order.
def _check_static(c11, heave, roll, pitch, ref, label):
    sim_sinkage = -heave                        # sinkage of G (down) vs heave of G (up)
    sim_trim = -pitch * c11.lpp_m               # trim by the stern vs pitch bow down
    print(f"{label}: heel {np.degrees(roll)} deg vs {np.degrees(ref['heel'])}; sinkage {sim_sinkage} vs "
          f"{ref['sinkage']} m; trim {sim_trim} vs {ref['trim']} m")
    np.testing.assert_allclose(roll, ref["heel"], rtol=2e-3, atol=1e-5)
    np.testing.assert_allclose(sim_sinkage, ref["sinkage"], atol=1.5e-3)
    np.testing.assert_allclose(sim_trim, ref["trim"], rtol=0.04, atol=5e-3)


@pytest.mark.slow
def test_quasi_static_heel_by_a_slowly_applied_moment(c11, rad):
    """A roll moment M ramped in over 100 s and held heels the 3dof ship to m g GZ(φ) = M,
    with calm_water_gz's free sinkage and trim at that heel (5, 15, 30 deg)."""
    from rollkit.hydrostatics import calm_water_gz

    heel = np.radians([5.0, 15.0, 30.0])
    ref = calm_water_gz(c11, heel_rad=heel)
    moments = c11.mass_kg * c11.g_m_s2 * ref["gz"].values
    sim = _HeldHeel(c11, "3dof", radiation="constant", radiation_model=rad, smith=False)
    h, r, p = _settle(sim, None, moments)
    _check_static(c11, h + sim.heave_eq, r, p + sim.pitch_eq - sim.pressure.pitch0,
                  {"heel": heel, "sinkage": ref["sinkage"].values, "trim": ref["trim"].values}, "calm water")


@pytest.mark.slow
def test_quasi_static_frozen_wave(c11, rad):
    """In a wave held in place (λ = Lpp, H = 8 m, crest and trough amidships) the 3dof ship
    settles at gz_in_waves' sinkage and trim (upright), and a held moment heels it to m g GZ_wave."""
    from rollkit.hydrostatics import gz_in_waves

    lam, H = c11.lpp_m, 8.0
    x_mid = 0.5 * c11.lpp_m
    cases = [(0.0, 0.0), (math.pi, 0.0), (0.0, math.radians(10.0)), (math.pi, math.radians(10.0))]
    rows = []
    for phase, heel in cases:
        # ζ = ζa cos(k X - 0 t + ε), X from x = Lpp/2: the crest is at X = -ε/k
        crest = x_mid - phase / (2 * math.pi / lam)
        ds = gz_in_waves(c11, heel_rad=heel, wave_height_m=H, wave_length_m=lam, crest_x_m=crest)
        rows.append((phase, float(ds["gz"]), heel, float(ds["sinkage"]), float(ds["trim"])))
    heave, roll, pitch = [], [], []
    for phase in (0.0, math.pi):
        sub = [r for r in rows if r[0] == phase]
        sim = _HeldHeel(c11, "3dof", radiation="memory", radiation_model=rad, smith=False)
        m = [c11.mass_kg * c11.g_m_s2 * r[1] for r in sub]
        h, r_, p = _settle(sim, _FrozenWave(H, lam, math.pi, phase_rad=phase), m, duration=300.0)
        heave += list(h + sim.heave_eq)
        roll += list(r_)
        pitch += list(p + sim.pitch_eq - sim.pressure.pitch0)
    ref = {"heel": np.array([r[2] for r in rows if r[0] == 0.0] + [r[2] for r in rows if r[0] == math.pi]),
           "sinkage": np.array([r[3] for r in rows if r[0] == 0.0] + [r[3] for r in rows if r[0] == math.pi]),
           "trim": np.array([r[4] for r in rows if r[0] == 0.0] + [r[4] for r in rows if r[0] == math.pi])}
    _check_static(c11, np.array(heave), np.array(roll), np.array(pitch), ref, "frozen wave (crest, crest, trough, trough)")


# ----------------------------------------------------------------------------- parametric onset
ONSET_NU = 0.003     # linear viscous roll damping [1/s] beside the radiation B44 (about the decay fit's nu)


def _floquet_growth(ship, sim, wave):
    """Growth rate [1/s] of I φ'' + (B44 + 2 I ν) φ' + m g GM(t) φ = 0 by the monodromy matrix.

    GM(t) is the gz rung's own table: its slope at φ → 0 (the first heel interval, where the
    rung's GZ is exactly linear in φ) at each crest position, linear between crest positions,
    the crest moving with the encounter frequency; I and B44 are the rung's (strip theory at
    ω_e/2). Integrated here with scipy's DOP853 (rtol 1e-10), independently of the rung's RK4.
    """
    from scipy.integrate import solve_ivp

    tab = sim.table(wave)
    gm_c = tab[:, 1] / sim.heel[1]
    n = gm_c.size
    we = abs(wave.encounter_frequency(sim.speed))
    T_e = 2 * math.pi / we
    a, b = sim.rad.constant_coefficients(sim.roll_frequency(wave))
    inertia = ship.roll_inertia_kg_m2 + a[3, 3]
    damping = b[3, 3] + 2 * inertia * ONSET_NU
    mg = ship.mass_kg * ship.g_m_s2
    sign = math.copysign(1.0, math.cos(wave.heading_rad))

    def gm(t):
        c = (sign * we * t / (2 * math.pi)) % 1.0 * n
        j = int(c) % n
        v = c - int(c)
        return (1 - v) * gm_c[j] + v * gm_c[(j + 1) % n]

    def rhs(t, y):
        return [y[1], -(damping * y[1] + mg * gm(t) * y[0]) / inertia]

    cols = [solve_ivp(rhs, (0.0, T_e), y0, method="DOP853", rtol=1e-10, atol=1e-13, max_step=T_e / 200).y[:, -1]
            for y0 in ([1.0, 0.0], [0.0, 1.0])]
    mu = np.linalg.eigvals(np.column_stack(cols))
    return math.log(float(np.max(np.abs(mu)))) / T_e, inertia


@pytest.mark.slow
def test_parametric_onset_gz_rung_is_floquet_of_its_own_gm(c11, rad):
    """Head waves λ = Lpp at zero speed (ω_e/ω0 = 1.76): the onset height from Floquet theory
    of the rung's GM(t), and the rung's 0.5 deg roll decaying below it and growing above it,
    at the Floquet rate."""
    from rollkit.damping.roll import ViscousRollDamping

    lam = c11.lpp_m
    heights = (1.0, 1.5, 2.0, 2.5, 3.0)
    sims = {H: GZSimulator(c11, radiation_model=rad) for H in heights}
    waves = {H: RegularWave(H, lam, math.pi) for H in heights}
    growth = {H: _floquet_growth(c11, sims[H], waves[H]) for H in heights}
    sig = np.array([growth[H][0] for H in heights])
    k = int(np.flatnonzero(np.diff(np.sign(sig)) > 0)[0])
    h_star = heights[k] - sig[k] * (heights[k + 1] - heights[k]) / (sig[k + 1] - sig[k])
    print(f"\ngz rung, lambda = Lpp head, nu_v = {ONSET_NU}: Floquet growth {dict(zip(heights, np.round(sig, 5)))}; "
          f"onset H* = {h_star:.2f} m")
    for H in (heights[k], heights[k + 1]):
        sim, wave = sims[H], waves[H]
        sigma, inertia = growth[H]
        T_e = 2 * math.pi / wave.omega
        n_per = 64                               # steps per encounter period: t = n T_e is sampled
        out = sim.simulate(wave, duration_s=8 * T_e, dt_s=T_e / n_per, sample_dt_s=T_e / n_per,
                           roll0_rad=math.radians(0.5), analyse=False,
                           roll_damping=[ViscousRollDamping("polynomial", inertia, ONSET_NU)])
        phi = out["roll"].values[0]
        dt = T_e / n_per
        assert np.abs(phi).max() < math.radians(1.0)      # the rung's GZ is linear in φ there
        # the rung's own monodromy matrix: the state x_n = (φ, φ') at t = n T_e (φ' by central
        # differences, O(dt²) ~ 4e-4 relative) obeys x_{n+1} = M x_n; M by least squares
        idx = np.arange(1, 8) * n_per
        x = np.stack([phi[idx], (phi[idx + 1] - phi[idx - 1]) / (2 * dt)])
        M = np.linalg.lstsq(x[:, :-1].T, x[:, 1:].T, rcond=None)[0].T
        rate = math.log(float(np.max(np.abs(np.linalg.eigvals(M))))) / T_e
        print(f"H = {H} m: Floquet growth {sigma:+.5f} 1/s, rung {rate:+.5f} 1/s")
        assert np.sign(rate) == np.sign(sigma)            # decays below the onset, grows above
        # 5 % of the total linear damping rate (B44/2I + nu_v = 3.3e-3 1/s): the rung's RK4 on a
        # GM(t) with kinks every T_e/48 and the differenced velocity
        assert abs(rate - sigma) < 0.05 * 3.3e-3


# ----------------------------------------------------------------------------- capsize
def test_capsize_is_a_flag_not_nan(c11, rad):
    """The gz rung without viscous damping, deep in the first parametric tongue (H = 4 m,
    λ = Lpp head: Floquet growth ~0.02 1/s), with a set capsize limit of 4 deg (the C11's GZ
    hardens and saturates the resonance at ~5-10 deg, so the vanishing angle is out of reach):
    flagged, a finite record, a null steady amplitude."""
    from rollkit.dynamics.result import summary

    sim = GZSimulator(c11, radiation_model=rad, capsize_angle_rad=math.radians(4.0))
    wave = RegularWave(4.0, c11.lpp_m, math.pi)
    out = sim.simulate(wave, duration_s=1000.0, roll0_rad=np.radians([2.0, 0.0]))
    assert bool(out["capsized"][0]) and not bool(out["capsized"][1])       # upright stays upright
    assert math.isfinite(float(out["capsize_time"][0])) and np.isnan(float(out["capsize_time"][1]))
    for name in ("roll", "heave", "pitch", "wave"):
        assert np.all(np.isfinite(out[name].values))
    assert np.abs(out["roll"].values[0]).max() <= math.radians(6.0)
    s = summary(out, 0)
    assert s["capsized"] is True and s["steady_amplitude_deg"] is None


@pytest.mark.slow
def test_capsize_3dof_in_beam_waves(c11, rad):
    """3dof rung with a low capsize angle in steep beam waves: the run stops with a flag, no NaN."""
    sim = HullSimulator(c11, "3dof", radiation="constant", radiation_model=rad,
                        capsize_angle_rad=math.radians(6.0))
    wave = RegularWave(10.0, 0.6 * c11.lpp_m, 0.5 * math.pi)
    out = sim.simulate(wave, duration_s=200.0, roll0_rad=math.radians(1.0))
    assert bool(out["capsized"][0])
    for name in ("surge", "sway", "heave", "roll", "pitch", "yaw", "wave"):
        assert np.all(np.isfinite(out[name].values))
    assert np.isnan(float(out["steady_amplitude"][0]))
