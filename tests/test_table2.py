"""The Table 2 reproduction (rollkit.analysis.table2): transcription, scoring and the leave-one-out
arithmetic on hand-made tables, input errors, and a smoke run of notebook 04."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from rollkit.analysis import table2 as t2
from rollkit.damping.models import IkedaDamping
from rollkit.damping.roll import ViscousRollDamping

REPO = Path(__file__).resolve().parent.parent

# ../shared/paper/READING.md, "Table 2", typed in by hand: test -> (lambda/Lpp, H [m], T_W [s], amplitude [deg])
READING = {309: (0.8, 6.0, 11.59, 35.79), 310: (1.0, 6.0, 12.95, 35.79), 311: (1.2, 6.0, 14.19, 31.53),
           312: (1.4, 6.0, 15.33, 25.96), 313: (0.8, 8.0, 11.59, 35.74), 314: (1.0, 8.0, 12.95, 38.20),
           315: (1.2, 8.0, 14.19, 34.70), 316: (1.4, 8.0, 15.33, 26.35)}

# ------------------------------------------------------------------------------ transcription

def test_table2_transcribes_reading_md():
    ds = t2.table2()
    assert ds["test"].values.tolist() == sorted(READING)
    for test, (lam, h, period, amp) in READING.items():
        row = ds.sel(test=test)
        assert float(row["lambda_over_lpp"]) == lam
        assert float(row["wave_height"]) == h
        assert float(row["wave_period"]) == period
        assert float(row["speed"]) == 0.0
        assert float(row["measured_amplitude_deg"]) == amp
        assert float(row["measured_amplitude"]) == pytest.approx(math.radians(amp), rel=1e-12)
    for name in ds.variables:
        assert ds[name].attrs.get("units") and ds[name].attrs.get("long_name"), name
    assert "READING.md" in ds.attrs["source"]


def test_table2_periods_follow_deep_water_dispersion():
    # the check READING.md makes on its reading: T = sqrt(2 pi lambda / g), lambda = (lambda/Lpp) 262 m
    ds = t2.table2()
    period = np.sqrt(2 * np.pi * ds["lambda_over_lpp"].values * 262.0 / 9.81)
    np.testing.assert_allclose(period, ds["wave_period"].values, atol=0.01)


# ------------------------------------------------------------------------------ scoring

def test_score_amplitudes_by_hand():
    amplitude = np.array([0.50, 0.01, np.nan, 0.30])
    measured = np.array([0.60, 0.50, 0.60, 0.30])
    capsized = np.array([False, False, True, False])
    grew = np.array([True, True, True, False])
    out = t2.score_amplitudes(amplitude, measured, capsized=capsized, onset_found=grew, capsize_angle_rad=1.4,
                              threshold_rad=0.02)
    np.testing.assert_allclose(out["error"], [-0.10, -0.49, 0.80, 0.0], atol=1e-15)
    assert out["excited"].tolist() == [True, False, True, False]  # below threshold; capsized; did not grow
    assert out["mae"] == pytest.approx((0.10 + 0.49 + 0.80 + 0.0) / 4, rel=1e-12)
    assert int(out["n_not_excited"]) == 2


def test_score_amplitudes_rejects_nan_without_capsize_and_bad_shapes():
    with pytest.raises(ValueError, match="not finite at 1 run"):
        t2.score_amplitudes(np.array([0.1, np.nan]), np.array([0.2, 0.2]))
    with pytest.raises(ValueError, match="must end with the"):
        t2.score_amplitudes(np.zeros(3), np.zeros(2))


# ------------------------------------------------------------------------------ leave-one-out

def test_loo_recovers_a_common_scale_exactly():
    # A_i(s) = c_i - d_i s, and the measurements are A_i(0.5): every fit finds 0.5, LOO error 0
    c, d = np.array([0.6, 0.5, 0.7, 0.4]), np.array([0.2, 0.1, 0.3, 0.05])
    scales = np.array([0.0, 1.0, 2.0])
    table = c[None, :] - d[None, :] * scales[:, None]
    out = t2.loo_scale_correction(scales, table, c - 0.5 * d, tests=[1, 2, 3, 4])
    np.testing.assert_allclose(out["fitted_scale"], 0.5, atol=1e-12)
    np.testing.assert_allclose(out["loo_error"], 0.0, atol=1e-12)
    assert float(out["loo_mae"]) == pytest.approx(0.0, abs=1e-12)
    assert float(out["uncorrected_mae"]) == pytest.approx(np.mean(0.5 * d), rel=1e-12)
    assert float(out["all_tests_scale"]) == pytest.approx(0.5, abs=1e-12)
    assert out["test"].values.tolist() == [1, 2, 3, 4]


def test_loo_with_an_outlier_and_ties():
    # three tests, all A(s) = 0.4 - 0.1 s on s in [0, 2]; measured 0.3, 0.3 (s = 1) and 0.2 (s = 2).
    # Leaving out the third: the others want s = 1 -> predicts 0.3, error +0.1.
    # Leaving out the first: cost (|0.1 - 0.1 s| + |0.2 - 0.1 s|)/2 = 0.05 for every s in [1, 2]:
    # the tie goes to s = 1 -> predicts 0.3, error 0 (the same for the second).
    scales = [0.0, 2.0]
    table = np.array([[0.4, 0.4, 0.4], [0.2, 0.2, 0.2]])
    out = t2.loo_scale_correction(scales, table, [0.3, 0.3, 0.2])
    np.testing.assert_allclose(out["fitted_scale"], [1.0, 1.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(out["loo_error"], [0.0, 0.0, 0.1], atol=1e-12)
    assert float(out["loo_mae"]) == pytest.approx(0.1 / 3, rel=1e-9)
    assert float(out["uncorrected_mae"]) == pytest.approx(0.1 / 3, rel=1e-9)
    assert float(out["all_tests_scale"]) == pytest.approx(1.0, abs=1e-12)  # total cost 0.1 s on [1, 2]
    assert float(out["all_tests_mae"]) == pytest.approx(0.1 / 3, rel=1e-9)
    for name in out.variables:
        assert out[name].attrs.get("units") and out[name].attrs.get("long_name"), name


def test_loo_interpolates_piecewise_linearly_and_does_not_extrapolate():
    # one test with a kink: A = 0.5 at s 0, 0.1 at s 1, 0.0 at s 2; the other two want s = 0.5 (A = 0.3)
    # and hold the held-out prediction inside the grid
    scales = [0.0, 1.0, 2.0]
    table = np.array([[0.5, 0.5, 0.5], [0.1, 0.1, 0.1], [0.0, 0.0, 0.0]])
    out = t2.loo_scale_correction(scales, table, [0.3, 0.3, 0.3], n_dense=201)
    np.testing.assert_allclose(out["fitted_scale"], 0.5, atol=1e-12)
    np.testing.assert_allclose(out["predicted_amplitude"], 0.3, atol=1e-12)
    far = t2.loo_scale_correction(scales, table, [0.9, 0.9, 0.9])  # wants s < 0: pinned at the grid's end
    np.testing.assert_allclose(far["fitted_scale"], 0.0, atol=1e-12)
    np.testing.assert_allclose(far["loo_error"], -0.4, atol=1e-12)


@pytest.mark.parametrize("scales, table, measured, match", [
    ([1.0, 0.5, 2.0], np.zeros((3, 3)), [0.1, 0.2, 0.3], "strictly increasing"),
    ([0.2, 0.5], np.zeros((2, 3)), [0.1, 0.2, 0.3], "bracket 1"),
    ([0.5, 1.0, 2.0], np.zeros((3, 2)), [0.1, 0.2, 0.3], r"shape \(n_scales, n_tests\) = \(3, 3\)"),
    ([0.5, 1.0, 2.0], np.full((3, 3), np.nan), [0.1, 0.2, 0.3], "must be finite"),
    ([0.5, 2.0], np.zeros((2, 2)), [0.1, 0.2], "at least three"),
    ([-0.5, 2.0], np.zeros((2, 3)), [0.1, 0.2, 0.3], ">= 0"),
])
def test_loo_rejects_bad_input(scales, table, measured, match):
    with pytest.raises(ValueError, match=match):
        t2.loo_scale_correction(scales, table, measured)


# ------------------------------------------------------------------------------ scaled dampings

def test_scale_damping_multiplies_the_moment():
    phi = np.array([0.1, -0.3, 0.5])
    dphi = np.array([0.05, 0.02, -0.1])
    poly = ViscousRollDamping("polynomial", 2.0e9, 0.002, 0.3, 2.0, label="decay")
    amp = np.radians(np.arange(1.0, 61.0))
    table = IkedaDamping(amp, np.array([0.25]), (1e7 + 1e8 * amp)[:, None], 1e10, frequency=0.25)
    ikeda = ViscousRollDamping("ikeda", 1e10, ikeda=table, frequency=0.25, label="ikeda")
    for d in (poly, ikeda):
        scaled = t2.scale_damping(d, 1.7)
        np.testing.assert_allclose(scaled.moment(phi, dphi), 1.7 * d.moment(phi, dphi), rtol=1e-12)
        assert "x 1.7" in scaled.label
        np.testing.assert_allclose(t2.scale_damping(d, 0.0).moment(phi, dphi), 0.0, atol=0.0)
    assert t2.scale_damping(poly, 1.0) is poly
    with pytest.raises(ValueError, match="scale must be a finite number >= 0"):
        t2.scale_damping(poly, -0.1)
    with pytest.raises(TypeError, match="expected a ViscousRollDamping"):
        t2.scale_damping("decay", 2.0)


def test_decay_coefficients_needs_a_fit():
    class Fit:
        class damping:
            coef = {"nu": 0.002, "alpha": 0.3, "beta": 2.0}
        omega0 = 0.27

    assert t2.decay_coefficients(Fit()) == {"nu": 0.002, "alpha": 0.3, "beta": 2.0, "omega": 0.27}
    with pytest.raises(TypeError, match="expected a DecayFit"):
        t2.decay_coefficients({"nu": 0.002})


# ------------------------------------------------------------------------------ runner input

@pytest.fixture(scope="module")
def ship():
    from rollkit.ship import load_ship

    return load_ship(REPO / "data" / "c11" / "ship.json")


@pytest.mark.parametrize("kwargs, error, match", [
    (dict(tests=[309, 308]), ValueError, r"distinct Table 2 tests \[309, .*316\], got \[309, 308\]"),
    (dict(tests=[309, 309]), ValueError, "distinct Table 2 tests"),
    (dict(decay={"nu": 0.002, "alpha": 0.3}), ValueError, "missing beta, omega"),
    (dict(duration_s=0.0), ValueError, "duration_s must be > 0"),
    (dict(roll0_rad=0.0), ValueError, "roll0_rad must be a finite non-zero"),
    (dict(decay_radiation="both"), ValueError, "decay_radiation must be 'rung' or 'strip', got 'both'"),
])
def test_runner_rejects_bad_input_before_building_anything(ship, kwargs, error, match):
    # the checks come before the radiation model is built: each raises at once
    with pytest.raises(error, match=match):
        t2.Table2Runner(ship, **kwargs)


def test_runner_needs_a_ship():
    with pytest.raises(TypeError, match="ship must be a rollkit.ship.Ship"):
        t2.Table2Runner("data/c11/ship.json")
