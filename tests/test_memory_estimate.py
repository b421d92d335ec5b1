"""The memory estimate of ``rollkit simulate --ship`` (issue 21: the longest run the command accepts
needs no more than its estimate) against a hand count. No RSS measurement here: the measured
peaks against the estimate are ``benchmarks/bench_memory.py``.
"""

from __future__ import annotations

import argparse
import math

import numpy as np
import pytest

from rollkit.cli import commands
from rollkit.cli.commands import ship_memory_estimate
from rollkit.dynamics.mathieu import MEMORY_LIMIT_BYTES

MIB = 1024**2


def test_the_arrays_per_sample_are_the_hand_count():
    # at the peak (ladder_dataset's analysis): trajectory 6, gz roll column 1, time 1, wave at G 1,
    # the Dataset's copies of the six motions 6, steady-state temporaries 10
    assert commands._SHIP_ARRAYS_PER_SAMPLE == 6 + 1 + 1 + 1 + 6 + 10 == 25
    assert commands._SHIP_PROCESS_BYTES == 512 * MIB


@pytest.mark.parametrize("duration, dt, interval", [
    (1000.0, 0.25, 0.25),            # the step given is the sample interval
    (1000.0, 0.1, 0.2),              # stride round(2.5) = 2
    (1000.0, 0.12, 0.24),            # stride round(2.083) = 2
    (1000.0, 2.0, 2.0),              # a step longer than the target: every step a sample
    (3000.0, None, 0.25 * 2 / 3),    # default step: the shortest interval, 2/3 of 0.25 s
    (100.0, None, 0.05 * 2 / 3),     # short run: the target T/2000
])
def test_samples_and_bytes_by_hand(duration, dt, interval):
    n, needed, _fits = ship_memory_estimate(duration, dt)
    assert n == int(duration / interval) + 2
    assert needed == 512 * MIB + 8 * 25 * n


def test_the_longest_duration_that_fits_is_at_the_limit():
    for dt in (None, 0.1, 0.25, 2.0):
        _n, _b, fits = ship_memory_estimate(1500.0, dt)
        assert ship_memory_estimate(fits * 0.999, dt)[1] <= MEMORY_LIMIT_BYTES
        assert ship_memory_estimate(fits * 1.01, dt)[1] > MEMORY_LIMIT_BYTES
    # by hand, the default step: (2 GiB - 512 MiB) / 200 B samples of 1/6 s
    fits = ship_memory_estimate(1500.0)[2]
    assert fits == pytest.approx(((2048 - 512) * MIB / 200 - 2) * 0.25 * 2 / 3, rel=1e-12)


def _stored_samples(duration: float, dt: float) -> int:
    """The samples a hull simulator stores (HullSimulator / GZSimulator: stride and n_out)."""
    n_steps = int(math.ceil(duration / dt - 1e-9))
    stride = max(1, int(round(max(dt, min(0.25, duration / 2000)) / dt)))
    return n_steps // stride + 1


@pytest.mark.parametrize("duration", [60.0, 500.0, 1500.0, 10800.0, 1.0e5])
def test_the_estimate_bounds_the_samples_of_any_step(duration):
    for dt in np.linspace(0.005, 0.3, 400):
        assert _stored_samples(duration, float(dt)) <= ship_memory_estimate(duration)[0]   # any default step
        assert _stored_samples(duration, float(dt)) <= ship_memory_estimate(duration, float(dt))[0]


def _args(duration: float) -> argparse.Namespace:
    return argparse.Namespace(speed_kn=0.0, duration_s=duration, dt_s=None, roll0_deg=2.0, heave0_m=None,
                              pitch0_deg=None)


def test_the_command_refuses_only_beyond_the_estimate():
    from rollkit.ship import load_ship
    from pathlib import Path

    ship = load_ship(Path(__file__).resolve().parents[1] / "data" / "c11" / "ship.json")
    fits = ship_memory_estimate(1500.0)[2]
    commands._check_ship_flags(_args(0.99 * fits), ship)
    with pytest.raises(ValueError, match="at most about"):
        commands._check_ship_flags(_args(1.01 * fits), ship)
