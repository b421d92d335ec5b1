"""The wave protocol (rollkit.core.wave_protocol, issue 22 §1): what the simulators take as a wave.

Expected values are closed forms of the Airy wave (elevation, its x-derivative, the e^{kz}
decay of the pressure), not the code's own output; a wave class of one's own runs on the 6dof
rung exactly as the irregular sea of its components.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from rollkit.core.seas import ComponentWave, IrregularSea, as_sea, irregular_sea
from rollkit.core.spectra import jonswap
from rollkit.core.wave_protocol import Wave, WaveComponents
from rollkit.dynamics.hull import HullSimulator, RegularWave

C11 = Path(__file__).resolve().parents[1] / "data" / "c11" / "ship.json"


class TwoWaves(ComponentWave):
    """A wave of one's own: two crossing components (defines components() only)."""

    def components(self):
        return WaveComponents(np.array([1.5, 0.8]), np.array([0.55, 0.7]), np.array([0.0, 0.4]),
                              np.array([0.3, -1.0]))


def test_regular_wave_fields_are_the_airy_closed_forms():
    w = RegularWave(6.0, 200.0, heading_rad=0.5, phase_rad=0.7)
    assert isinstance(w, Wave) and isinstance(irregular_sea(jonswap(4.0, 10.0), seed=1), Wave)
    x = np.linspace(-100, 100, 41)[:, None]
    y = np.array([0.0, 12.0])[None, :]
    t, u = 17.0, 5.0
    k = 2 * math.pi / 200.0
    we = math.sqrt(9.81 * k) - k * u * math.cos(0.5)
    theta = k * (x * math.cos(0.5) + y * math.sin(0.5)) - we * t + 0.7
    np.testing.assert_allclose(w.elevation(x, y, t, u), 3.0 * np.cos(theta), atol=1e-12)
    # the slope along the ship's axis (yaw 0): dζ/dx = -a k cos β sin θ
    np.testing.assert_allclose(w.slope(x, y, t, u), -3.0 * k * math.cos(0.5) * np.sin(theta), atol=1e-12)
    # the total pressure head below the surface: -z + a cos θ e^{k (z - ζ)} (Wheeler), e^{k min(z, 0)} (none)
    z = np.array([2.0, 0.0, -5.0, -20.0])
    c0 = 3.0 * math.cos(-we * t + 0.7)
    np.testing.assert_allclose(w.pressure_head(0.0, 0.0, z, t, u), -z + c0 * np.exp(k * (z - c0)), rtol=1e-12)
    np.testing.assert_allclose(w.pressure_head(0.0, 0.0, z, t, u, stretching="none"),
                               -z + c0 * np.exp(k * np.minimum(z, 0.0)), rtol=1e-12)
    assert float(w.pressure_head(0.0, 0.0, c0 + 0.1, t, u)) == 0.0          # above the surface
    c = w.components()
    assert c.amplitude_m.tolist() == [3.0] and c.omega_rad_s[0] == pytest.approx(math.sqrt(9.81 * k))


def test_a_wave_of_ones_own_runs_as_the_sea_of_its_components():
    from rollkit.ship import load_ship

    mine = TwoWaves()
    sea = as_sea(mine)
    assert isinstance(sea, IrregularSea) and sea.n_components == 2
    np.testing.assert_allclose(mine.elevation(10.0, 3.0, 4.0),
                               1.5 * math.cos(0.55**2 / 9.81 * 10.0 - 0.55 * 4.0 + 0.3)
                               + 0.8 * math.cos(0.7**2 / 9.81 * (10.0 * math.cos(0.4) + 3.0 * math.sin(0.4))
                                                - 0.7 * 4.0 - 1.0), atol=1e-12)
    sim = HullSimulator(load_ship(C11), "6dof")
    a = sim.simulate(mine, duration_s=40.0, analyse=False)
    b = sim.simulate(IrregularSea(*mine.components()), duration_s=40.0, analyse=False)
    for dof in ("heave", "roll", "pitch", "sway"):
        np.testing.assert_array_equal(a[dof].values, b[dof].values)
    with pytest.raises(TypeError, match="wave: expected a wave"):
        sim.simulate(object(), duration_s=10.0)

    class Broken(ComponentWave):
        def components(self):
            return WaveComponents(np.array([1.0, 2.0]), np.array([0.5]), np.array([0.0]), np.array([0.0]))

    with pytest.raises(ValueError, match=r"waves\[1\] \(Broken.components\(\)\)"):
        sim.simulate(None, waves=[mine, Broken()], duration_s=10.0)


def test_a_breaking_component_is_refused():
    class Steep(ComponentWave):
        def components(self):   # a = 30 m at lambda = 262 m: H/lambda = 0.23 > 1/7
            k = 2 * math.pi / 262.0
            return WaveComponents(np.array([1.0, 30.0]), np.array([0.5, math.sqrt(9.81 * k)]), np.zeros(2), np.zeros(2))

    with pytest.raises(ValueError, match=r"component 1 \(amplitude 30 m, wave length 262 m\) exceeds the breaking"):
        as_sea(Steep())

