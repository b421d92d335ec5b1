"""Spectra (rollkit.core.spectra) and irregular seas (rollkit.core.seas): checks against closed forms,
independent transcriptions and brute-force quadrature, not against the code's own output."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad, simpson

from rollkit.core.seas import IrregularSea, grim_transfer, irregular_sea, realised_spectrum
from rollkit.core.spectra import jonswap, pierson_moskowitz, read_spectrum, spectral_moment


# ----------------------------------------------------------------------------- spectra
@pytest.mark.parametrize("hs, tp", [(2.0, 8.0), (6.0, 12.0), (12.0, 16.0)])
def test_pm_integrates_to_hs_squared_over_16(hs, tp):
    s = pierson_moskowitz(hs, tp)
    m0, _ = quad(lambda w: float(s(np.array([w]))[0]), 1e-3, np.inf, limit=400)
    assert m0 == pytest.approx(hs**2 / 16.0, rel=1e-6)
    # the peak is at 2 pi / Tp
    assert s.peak_frequency_rad_s == pytest.approx(2 * math.pi / tp, rel=1e-3)


def test_pm_matches_the_ittc_two_parameter_form_in_t1():
    """ITTC 1978: S = 173 Hs^2 T1^-4 w^-5 exp(-691 T1^-4 w^-4), T1 = 0.772 Tp (an independent transcription)."""
    hs, tp = 5.0, 11.0
    t1 = 0.772 * tp
    w = np.linspace(0.3, 2.5, 200)
    w = w[pierson_moskowitz(hs, tp)(w) > 0.01 * pierson_moskowitz(hs, tp)(w).max()]   # the energetic range
    ittc = 173.0 * hs**2 / t1**4 * w**-5 * np.exp(-691.0 / t1**4 * w**-4)
    np.testing.assert_allclose(pierson_moskowitz(hs, tp)(w), ittc, rtol=0.02)


def test_fully_developed_pm_follows_the_one_parameter_ittc_spectrum():
    """A = 8.1e-3 g^2, B = 3.11/Hs^2: the same shape, peak at (4B/5)^(1/4), Tp about 5 sqrt(Hs)."""
    hs = 6.0
    s = pierson_moskowitz(hs)
    w = np.linspace(0.3, 2.0, 300)
    ittc = 8.1e-3 * 9.81**2 * w**-5 * np.exp(-3.11 / hs**2 * w**-4)
    np.testing.assert_allclose(s(w), ittc, rtol=0.005)
    assert s.parameters["tp_s"] == pytest.approx(5.0 * math.sqrt(hs), rel=0.03)


@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 5.0])
def test_jonswap_hs_exact_and_dnv_normalisation_close(gamma):
    hs, tp = 6.0, 12.0
    s = jonswap(hs, tp, gamma)
    def dens(w):
        return float(s(np.array([w]))[0])
    wp = 2 * math.pi / tp
    m0 = quad(dens, 1e-3, 3 * wp, limit=800, points=[wp])[0] + quad(dens, 3 * wp, np.inf, limit=400)[0]
    assert m0 == pytest.approx(hs**2 / 16.0, rel=1e-5)
    # DNV-RP-C205's A_gamma = 1 - 0.287 ln(gamma) is within ~1 % for gamma up to 5
    assert s.parameters["a_gamma"] == pytest.approx(1.0 - 0.287 * math.log(gamma), rel=0.012)
    # peak enhancement: S(wp) = gamma * A_gamma * S_PM(wp)
    wp = np.array([2 * math.pi / tp])
    assert s(wp)[0] == pytest.approx(gamma * s.parameters["a_gamma"] * pierson_moskowitz(hs, tp)(wp)[0], rel=1e-12)


def test_jonswap_bad_parameters_are_refused():
    with pytest.raises(ValueError, match="gamma"):
        jonswap(6.0, 12.0, 0.5)
    with pytest.raises(ValueError, match="hs_m"):
        jonswap(-1.0, 12.0)
    with pytest.raises(ValueError, match="tp_s"):
        pierson_moskowitz(3.0, float("nan"))
    with pytest.raises(ValueError, match="normalise"):
        jonswap(6.0, 12.0, normalise="other")


def test_spectrum_file_in_hz_and_rad_s(tmp_path):
    hs, tp = 4.0, 10.0
    pm = pierson_moskowitz(hs, tp)
    f = np.linspace(0.02, 0.6, 300)
    p_hz = tmp_path / "hz.csv"
    p_hz.write_text("# a PM spectrum per Hz\nfrequency_hz,S_m2_per_hz\n" +
                    "".join(f"{float(fi)!r},{float(si)!r}\n" for fi, si in zip(f, 2 * math.pi * pm(2 * math.pi * f))))
    s = read_spectrum(p_hz)
    assert 4 * math.sqrt(spectral_moment(s, 0)) == pytest.approx(hs, rel=2e-3)
    w = np.linspace(0.4, 2.0, 50)
    # linear between rows 0.012 rad/s apart: within 0.5 % of the peak on the steep low flank
    np.testing.assert_allclose(s(w), pm(w), rtol=0.01, atol=5e-3 * float(pm(w).max()))
    p_w = tmp_path / "w.csv"
    p_w.write_text("omega_rad_s,S_m2_s_rad\n0.2,0\n0.5,1.0\n1.0,0\n")
    assert spectral_moment(read_spectrum(p_w), 0) == pytest.approx(0.4, rel=1e-6)   # a triangle


@pytest.mark.parametrize("text, match", [
    ("freq,S\n0.1,1\n0.2,1\n0.3,1\n", "expected the columns"),
    ("omega_rad_s,S_m2_s_rad\n0.2,1\n0.3,x\n0.4,1\n", r"data row 2: field 'S_m2_s_rad' must be a number"),
    ("omega_rad_s,S_m2_s_rad\n0.2,1\n0.2,1\n0.4,1\n", "strictly increasing"),
    ("omega_rad_s,S_m2_s_rad\n0.2,1\n0.3,-1\n0.4,1\n", "data row 2: field 'S_m2_s_rad' must be a finite density"),
    ("omega_rad_s,S_m2_s_rad\n0.2,1\n", "at least 3 rows"),
    ("omega_rad_s,S_m2_s_rad\n0.2,0\n0.3,0\n0.4,0\n", "zero everywhere"),
])
def test_spectrum_file_errors_name_file_row_and_field(tmp_path, text, match):
    p = tmp_path / "bad.csv"
    p.write_text(text)
    with pytest.raises(ValueError, match=match) as info:
        read_spectrum(p)
    assert "bad.csv" in str(info.value)
    with pytest.raises(FileNotFoundError, match="missing.csv"):
        read_spectrum(tmp_path / "missing.csv")


# ----------------------------------------------------------------------------- irregular seas
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_realised_hs_and_spectrum_match_the_target(seed):
    hs, tp = 6.0, 12.0
    target = jonswap(hs, tp)
    sea = irregular_sea(target, components=200, seed=seed)
    rec = sea.record(10800.0, 0.5)
    assert 4.0 * float(rec["wave"].std()) == pytest.approx(hs, rel=0.04)
    est = realised_spectrum(rec, segment_s=600.0)
    w = est["omega"].values
    band = (w > 0.8 * 2 * math.pi / tp) & (w < 1.5 * 2 * math.pi / tp)
    ratio = simpson(est["S"].values[band], x=w[band]) / simpson(target(w[band]), x=w[band])
    assert ratio == pytest.approx(1.0, abs=0.12)


def test_same_seed_same_record_and_other_seed_another():
    sp = jonswap(4.0, 10.0)
    a = irregular_sea(sp, seed=7).record(600.0, 1.0)["wave"].values
    b = irregular_sea(sp, seed=7).record(600.0, 1.0)["wave"].values
    c = irregular_sea(sp, seed=8).record(600.0, 1.0)["wave"].values
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-12)
    assert np.corrcoef(a, c)[0, 1] < 0.5


def test_equal_spacing_repeats_and_random_spacing_does_not():
    sp = pierson_moskowitz(4.0, 10.0)
    n = 50
    eq = irregular_sea(sp, components=n, seed=3, spacing="equal")
    lo, hi = sp.omega_range_rad_s
    period = 2 * math.pi / ((hi - lo) / n)
    assert eq.repeat_period_s() == pytest.approx(period, rel=1e-9)
    t = np.linspace(0.0, 200.0, 401)
    np.testing.assert_allclose(eq.elevation(0.0, 0.0, t + period), eq.elevation(0.0, 0.0, t), atol=1e-8)
    rnd = irregular_sea(sp, components=n, seed=3)
    assert rnd.repeat_period_s() == math.inf
    x0, x1 = rnd.elevation(0.0, 0.0, t), rnd.elevation(0.0, 0.0, t + period)
    assert np.sqrt(np.mean((x1 - x0) ** 2)) > 0.3 * np.std(x0)
    with pytest.raises(ValueError, match="repeats after"):
        irregular_sea(sp, components=n, spacing="equal", duration_s=2 * period)


def test_encounter_frequency_and_frozen_pattern_at_the_phase_speed():
    """A component seen from a ship moving at its phase speed in following seas does not move."""
    sea = IrregularSea(np.array([1.0]), np.array([0.6]), np.array([0.0]), np.array([0.3]))
    c = 9.81 / 0.6
    assert sea.encounter_frequency(c)[0] == pytest.approx(0.0, abs=1e-12)
    x = np.linspace(-50, 50, 11)
    np.testing.assert_allclose(sea.elevation(x, 0.0, 123.0, speed_m_s=c), sea.elevation(x, 0.0, 0.0, speed_m_s=c),
                               atol=1e-12)


def test_slope_is_the_derivative_of_the_elevation():
    sea = irregular_sea(jonswap(5.0, 11.0), components=60, seed=4, spreading_s=2.0, heading_rad=0.4)
    x, y, t, h, yaw = 13.0, -4.0, 57.0, 1e-4, 0.1
    dzdx = (sea.elevation(x + h, y, t) - sea.elevation(x - h, y, t)) / (2 * h)
    dzdy = (sea.elevation(x, y + h, t) - sea.elevation(x, y - h, t)) / (2 * h)
    assert sea.slope(x, y, t, yaw_rad=yaw) == pytest.approx(dzdx * math.cos(yaw) + dzdy * math.sin(yaw), rel=1e-6)


def test_spreading_has_the_cos2s_second_moment():
    """cos^2 spreading (s = 1): E[(theta - beta0)^2] = pi^2/12 - 1/2 (closed form)."""
    sea = irregular_sea(pierson_moskowitz(3.0, 9.0), components=20000, seed=11, spreading_s=1.0, heading_rad=math.pi)
    d = sea.heading_rad - math.pi
    assert np.all(np.abs(d) < math.pi / 2)
    assert float(np.mean(d)) == pytest.approx(0.0, abs=0.02)
    assert float(np.mean(d**2)) == pytest.approx(math.pi**2 / 12 - 0.5, rel=0.04)


def test_pressure_head_zero_at_the_surface_hydrostatic_deep_down():
    sea = irregular_sea(jonswap(6.0, 12.0), components=80, seed=5)
    x = np.linspace(-100, 100, 9)
    zeta = sea.elevation(x, 0.0, 40.0)
    for mode in ("wheeler", "none"):
        p = sea.pressure_head(x, 0.0, zeta - 1e-9, 40.0, stretching=mode)
        if mode == "wheeler":
            np.testing.assert_allclose(p, 0.0, atol=1e-8)
        deep = sea.pressure_head(x, 0.0, -3000.0, 40.0, stretching=mode)
        np.testing.assert_allclose(deep, 3000.0, rtol=1e-6)
        assert np.all(sea.pressure_head(x, 0.0, zeta + 0.5, 40.0, stretching=mode) == 0.0)


# ----------------------------------------------------------------------------- Grim's effective wave
def test_grim_components_equal_the_least_squares_fit_by_quadrature():
    sea = irregular_sea(jonswap(6.0, 12.0), components=120, seed=2, heading_rad=math.pi)
    L, xc = 262.0, 4.0
    t = np.linspace(0.0, 300.0, 9)
    c, s = sea.grim_components(t, L, speed_m_s=5.0, x_centre_m=xc)
    x = np.linspace(-L / 2, L / 2, 6001)
    K = 2 * math.pi / L
    z = sea.elevation(xc + x[None, :], 0.0, t[:, None], speed_m_s=5.0)
    # least squares on [cos Kx, sin Kx] by a dense linear solve (no orthogonality assumed)
    basis = np.stack([np.cos(K * x), np.sin(K * x)], axis=1)
    coef = np.linalg.lstsq(basis, z.T, rcond=None)[0]
    np.testing.assert_allclose(c, coef[0], atol=2e-3 * np.abs(coef).max())
    np.testing.assert_allclose(s, coef[1], atol=2e-3 * np.abs(coef).max())


def test_grim_of_a_regular_wave_of_the_ship_length_is_that_wave():
    L = 200.0
    k = 2 * math.pi / L
    omega = math.sqrt(9.81 * k)
    sea = IrregularSea(np.array([2.5]), np.array([omega]), np.array([0.0]), np.array([0.7]))
    amp, crest = sea.grim_effective_wave(np.array([0.0, 10.0]), L)
    np.testing.assert_allclose(amp, 2.5, rtol=1e-12)
    # crest where k x - w t + 0.7 = 0 (mod 2 pi)
    expect = ((np.array([0.0, 10.0]) * omega - 0.7) / k + L / 2) % L - L / 2
    np.testing.assert_allclose(crest, expect, atol=1e-9)


def test_grim_transfer_limits():
    L = 262.0
    K = 2 * math.pi / L
    tc, ts = grim_transfer(np.array([K, -K, K * (1 + 5e-7), 2 * K, 3 * K, 1e-9]), L)
    np.testing.assert_allclose(tc[:3], 1.0, atol=1e-6)
    np.testing.assert_allclose(ts[:3], [1.0, -1.0, 1.0], atol=1e-6)
    np.testing.assert_allclose(tc[3:5], 0.0, atol=1e-12)   # orthogonal harmonics over one length
    # a very long wave only lifts the ship: zeta_c -> 0 as kappa^2, zeta_s -> 2 kappa / K (first order)
    assert abs(tc[5]) < 1e-12 and ts[5] == pytest.approx(2e-9 / K, rel=1e-6)
    # continuity across the series switch
    d = np.array([K * (1 - 1.01e-6), K * (1 - 0.99e-6)])
    a, b = grim_transfer(d, L)
    assert abs(a[0] - a[1]) < 1e-6 and abs(b[0] - b[1]) < 1e-6


def test_irregular_sea_input_errors():
    sp = jonswap(3.0, 9.0)
    with pytest.raises(ValueError, match="at least 10 components"):
        irregular_sea(sp, components=5)
    with pytest.raises(ValueError, match="spacing"):
        irregular_sea(sp, spacing="log")
    with pytest.raises(ValueError, match="spreading_s"):
        irregular_sea(sp, spreading_s=-1.0)
    with pytest.raises(ValueError, match="one length"):
        IrregularSea(np.ones(3), np.ones(2), np.zeros(3), np.zeros(3))


# ----------------------------------------------------------------------------- exponential basis
def test_exponential_basis_reproduces_the_stretched_pressure_profile():
    """Σ_i ζ_i e^{k_i η} against Σ_j c_j e^{κ_j η}: exact at the surface, ~1 % of the dynamic pressure below."""
    from rollkit.core.seas import exponential_basis

    sea = irregular_sea(jonswap(8.0, 13.0), components=200, seed=1)
    b = exponential_basis(sea, 20.0, 4)
    np.testing.assert_allclose(b.weights.sum(axis=1), 1.0, atol=1e-10)
    assert b.energy_error < 0.02
    zeta_i = sea.amplitude_m * np.cos(sea.phase_rad)           # the components at one point, t = 0
    eta = np.linspace(-20.0, 0.0, 81)
    exact = np.exp(np.outer(eta, sea.k_rad_m)) @ zeta_i
    c = b.weights.T @ zeta_i
    approx = np.exp(np.outer(eta, b.kappa_rad_m)) @ c
    assert approx[-1] == pytest.approx(exact[-1], abs=1e-9)     # at the surface: the elevation itself
    assert np.abs(approx - exact).max() < 0.03 * 8.0 / 2        # within 3 % of the amplitude scale Hs/2
    # more exponentials, smaller error; one is the median wave number
    assert exponential_basis(sea, 20.0, 6).energy_error < b.energy_error < exponential_basis(sea, 20.0, 2).energy_error
    assert exponential_basis(sea, 20.0, 1).kappa_rad_m.size == 1
    # a single-component sea is fitted exactly by a basis holding its own wave number
    one = IrregularSea(np.array([1.0]), np.array([0.5]), np.array([0.0]), np.array([0.0]))
    assert exponential_basis(one, 20.0, 1).max_error[0] < 1e-12
    with pytest.raises(ValueError, match="n_basis"):
        exponential_basis(sea, 20.0, 9)
    with pytest.raises(ValueError, match="depth_m"):
        exponential_basis(sea, -1.0)
