"""Roll statistics of irregular-sea runs (rollkit.analysis.roll_statistics), against closed forms:
sinusoids, bursts of known count, Rayleigh peaks of a narrow-band Gaussian process, and the
tabulated Poisson and binomial confidence limits."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rollkit.analysis.roll_statistics import (exceedance_rates, roll_amplitudes, roll_statistics,
                                              sea_state_statistics)
from rollkit.core.seas import IrregularSea


def test_amplitudes_of_a_heeled_sinusoid():
    t = np.arange(0.0, 600.0, 0.05)
    phi = math.radians(3.0) + math.radians(20.0) * np.sin(2 * math.pi * t / 20.0)
    amps = roll_amplitudes(phi)
    assert amps.size == pytest.approx(600 / 10 - 1, abs=1)
    np.testing.assert_allclose(amps, math.radians(20.0), rtol=2e-4)
    s = roll_statistics(t, phi, levels_deg=(15.0, 25.0))
    assert s["mean_rad"] == pytest.approx(math.radians(3.0), abs=1e-4)
    assert s["std_rad"] == pytest.approx(math.radians(20.0) / math.sqrt(2), rel=1e-3)
    assert s["events"] == [1, 0]                # one episode from start to end, nothing beyond 25 deg
    assert s["half_cycles"][0] == amps.size


def test_three_bursts_are_three_events():
    t = np.arange(0.0, 3000.0, 0.1)
    env = 5.0 + sum(30.0 * np.exp(-((t - c) / 60.0) ** 2) for c in (500.0, 1500.0, 2500.0))
    phi = np.radians(env) * np.sin(2 * math.pi * t / 25.0)
    s = roll_statistics(t, phi, levels_deg=(25.0, 34.0, 40.0))
    assert s["events"] == [3, 3, 0]
    assert s["half_cycles"][0] > s["half_cycles"][1] > 0


def test_capsize_counts_and_ends_the_exposure():
    t = np.arange(0.0, 1000.0, 0.5)
    phi = np.radians(10.0) * np.sin(2 * math.pi * t / 25.0)
    phi[t > 600.0] = math.radians(61.0)     # frozen after a capsize at 600 s
    s = roll_statistics(t, phi, capsized=True, capsize_time_s=600.0, capsize_angle_rad=math.radians(60.0),
                        levels_deg=(25.0, 30.0, 70.0))
    assert s["events"] == [1, 1, 0]
    assert s["exposure_s"] == pytest.approx(600.0, abs=0.5)
    assert s["max_rad"] >= math.radians(60.0)


def test_rayleigh_peaks_of_a_narrow_band_gaussian_roll():
    """Peaks of a narrow-band Gaussian process are Rayleigh: P(A > a) = exp(-a^2 / 2 sigma^2)."""
    rng = np.random.default_rng(3)
    n = 200
    w = 0.25 + 0.03 * rng.random(n)                 # a narrow band about 0.265 rad/s (width 0.04)
    sigma = math.radians(8.0)
    a = np.full(n, sigma * math.sqrt(2.0 / n))
    proc = IrregularSea(a, w, np.zeros(n), rng.uniform(0, 2 * math.pi, n))
    t = np.arange(0.0, 120000.0, 0.5)
    phi = np.concatenate([proc.elevation(0.0, 0.0, t[i:i + 20000]) for i in range(0, t.size, 20000)])
    amps = roll_amplitudes(phi, 0.0)
    assert float(np.mean(amps)) == pytest.approx(sigma * math.sqrt(math.pi / 2), rel=0.05)
    for level in (1.0, 1.5):   # ~600 independent envelope samples: 6 % statistical error at 1.5 sigma
        assert float(np.mean(amps > level * sigma)) == pytest.approx(math.exp(-level**2 / 2), rel=0.1)
    ds = sea_state_statistics([(t, phi, False, None)], levels_deg=(10.0, 16.0))
    da = float(ds["amplitude"][1] - ds["amplitude"][0])
    assert float(ds["amplitude_pdf"].sum()) * da == pytest.approx(1.0, abs=1e-9)


def test_poisson_and_binomial_limits_match_the_tables():
    """Garwood: N = 0 -> upper 3.689/T; N = 10 -> [4.795, 18.39]/T (95 %). Clopper-Pearson 0 of 20: upper 0.1684."""
    one_hour = {"levels_deg": [25.0], "exposure_s": 3600.0, "events": [0]}
    r = exceedance_rates([dict(one_hour) for _ in range(20)])
    lam_hi = -math.log(1 - r["probability_per_hour_upper"][0]) * 20   # per 20 h exposure
    assert lam_hi == pytest.approx(3.689, rel=1e-3)
    assert r["probability_per_hour"][0] == 0.0 and r["probability_per_hour_lower"][0] == 0.0
    assert r["fraction_upper"][0] == pytest.approx(0.1684, abs=2e-4)
    ten = [{"levels_deg": [25.0], "exposure_s": 3600.0, "events": [10]}]
    r = exceedance_rates(ten)
    lo = -math.log(1 - r["probability_per_hour_lower"][0])
    hi = -math.log(1 - r["probability_per_hour_upper"][0])
    assert (lo, hi) == (pytest.approx(4.795, rel=1e-3), pytest.approx(18.39, rel=1e-3))
    assert r["probability_per_hour"][0] == pytest.approx(1 - math.exp(-10), rel=1e-12)


def test_bad_inputs():
    with pytest.raises(ValueError, match="one length"):
        roll_statistics(np.arange(5.0), np.zeros(4))
    with pytest.raises(ValueError, match="at least one"):
        exceedance_rates([])
    with pytest.raises(ValueError, match="same levels"):
        exceedance_rates([{"levels_deg": [25.0], "exposure_s": 1.0, "events": [0]},
                          {"levels_deg": [30.0], "exposure_s": 1.0, "events": [0]}])
