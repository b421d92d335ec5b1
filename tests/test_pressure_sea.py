"""Froude–Krylov forces of an irregular sea through an exponential basis (rollkit.hydrostatics.pressure_sea).

Independent checks: one basis exponential is exactly the regular-wave Wheeler kernel of
HullPressure; on an upright wall-sided box the vertical force per metre has the closed form
``ρ g B [d - Σ_j c_j (1 - e^{-κ_j d})]`` (d the local depth below the surface); the compiled
kernel equals the NumPy reference."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from rollkit.geometry.hull import box_barge
from rollkit.hydrostatics import pressure_sea
from rollkit.hydrostatics.pressure import HullPressure
from rollkit.ship import Ship, load_ship

C11 = Path(__file__).resolve().parents[1] / "data" / "c11" / "ship.json"


@pytest.fixture(scope="module")
def c11_hp():
    return HullPressure(load_ship(C11))


def _poses(hp, nb, rng):
    heave = rng.uniform(-1.0, 1.0, nb)
    roll = rng.uniform(-0.5, 0.5, nb)
    pitch = hp.pitch0 + rng.uniform(-0.01, 0.01, nb)
    x = hp.x - hp.x_ref
    phase = rng.uniform(0, 2 * math.pi, nb)
    k = 2 * math.pi / 262.0
    zeta = 3.0 * np.cos(k * x[None, :] + phase[:, None])
    zx = -3.0 * k * np.sin(k * x[None, :] + phase[:, None])
    return heave, roll, pitch, np.ascontiguousarray(zeta), np.ascontiguousarray(zx), k


def test_one_exponential_is_the_regular_wave_kernel(c11_hp):
    hp = c11_hp
    rng = np.random.default_rng(1)
    heave, roll, pitch, zeta, zx, k = _poses(hp, 6, rng)
    ref = hp.forces(heave, roll, pitch, zeta, zx, k, tilt_arm=True)
    ref = np.stack([ref.fx, ref.fz, ref.mx, ref.my, ref.mz])
    c, d = zeta[:, :, None].copy(), zx[:, :, None].copy()
    for f in (pressure_sea.sea_forces, pressure_sea.sea_forces_compiled):
        got = f(hp, heave, roll, pitch, zeta, zx, np.array([k]), c, d)
        scale = np.abs(ref).max(axis=1, keepdims=True)
        assert np.abs(got - ref).max() <= 1e-11 * scale.max()
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-11 * float(scale.max()))


def test_compiled_equals_reference_with_four_exponentials(c11_hp):
    hp = c11_hp
    rng = np.random.default_rng(2)
    heave, roll, pitch, zeta, zx, _ = _poses(hp, 5, rng)
    kappa = np.array([0.01, 0.03, 0.08, 0.2])
    w = rng.dirichlet(np.ones(4), size=zeta.shape[1])             # per station, rows sum to 1
    c = np.ascontiguousarray(zeta[:, :, None] * w[None])
    d = np.ascontiguousarray(zx[:, :, None] * w[None])
    a = pressure_sea.sea_forces(hp, heave, roll, pitch, zeta, zx, kappa, c, d)
    b = pressure_sea.sea_forces_compiled(hp, heave, roll, pitch, zeta, zx, kappa, c, d)
    scale = np.abs(a).max(axis=1, keepdims=True)
    assert np.all(np.abs(a - b) <= 1e-11 * scale)


def test_upright_box_heave_force_closed_form():
    L, B, D, T = 100.0, 20.0, 12.0, 6.0
    ship = Ship(name="box", hull=box_barge(L, B, D, n_stations=21), lpp_m=L, draft_m=T, kg_m=5.0, kxx_m=7.0,
                kyy_m=25.0, kzz_m=25.0)
    hp = HullPressure(ship)
    ns = hp.x.size
    zeta = np.full((1, ns), 1.5)
    zx = np.zeros((1, ns))
    kappa = np.array([0.02, 0.07, 0.15])
    cj = np.array([0.9, 0.4, 0.2])
    c = np.broadcast_to(cj, (1, ns, 3)).copy()
    d = np.zeros((1, ns, 3))
    out = pressure_sea.sea_forces_compiled(hp, np.zeros(1), np.zeros(1), np.full(1, hp.pitch0), zeta, zx, kappa, c, d)
    depth = T + 1.5
    per_m = 1025.0 * 9.81 * B * (depth - np.sum(cj * (1.0 - np.exp(-kappa * depth))))
    assert out[1, 0] == pytest.approx(per_m * L, rel=1e-9)
    assert abs(out[2, 0]) < 1e-6 * abs(out[1, 0])        # upright, symmetric: no roll moment
