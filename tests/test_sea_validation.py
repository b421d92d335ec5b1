"""Issue 22 §3, the linear limit: heave and pitch standard deviations of the 3dof rung in a small
long-crested irregular sea equal the superposition of the same simulator's regular-wave responses
(within 5 %), in head and in following seas."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from rollkit.core.spectra import jonswap
from rollkit.lab.sea_validation import linear_limit
from rollkit.ship import load_ship

C11 = Path(__file__).resolve().parents[1] / "data" / "c11" / "ship.json"


@pytest.mark.slow
@pytest.mark.filterwarnings("ignore:dt_s = 0.15 s is coarser")   # the same step on both sides of the comparison
@pytest.mark.parametrize("heading", [math.pi, 0.0], ids=["head", "following"])
def test_small_sea_is_the_superposition_of_regular_responses(heading):
    """24 regular waves in equal steps of the sea's energy (a coarser grid misses the response's
    variation near its peak: 14 waves gave 6-11 % errors), 50 components, 20 minutes."""
    r = linear_limit(load_ship(C11), jonswap(1.0, 11.0), heading_rad=heading, components=50, duration_s=1200.0,
                     n_rao=24, dt_s=0.15, periods=20)
    assert r["heave_ratio"] == pytest.approx(1.0, abs=0.05)
    assert r["pitch_ratio"] == pytest.approx(1.0, abs=0.05)
    assert r["heave_std_m"] > 0.01 and r["pitch_std_rad"] > 1e-4       # the sea moved the ship
