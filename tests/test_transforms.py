"""The hull-form transforms (rollkit.geometry.transforms): flare and bilge, checked against hand geometry."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rollkit.geometry.hull import Hull, box_barge
from rollkit.geometry.transforms import BILGE_LIMIT, bilge_hull, bilge_radius_m, flare_hull
from rollkit.hydrostatics.static import calm_water_gz, upright_hydrostatics
from rollkit.ship import Ship, draft_for_volume, ship_with_form

T = 6.0   # draught of the hand-made hulls [m]


def flared_prism(b: float = 8.0, theta_deg: float = 30.0, depth: float = 14.0, n: int = 9) -> Hull:
    """Wall-sided below the waterline z = T, a straight flared side of angle theta above it."""
    tan = math.tan(math.radians(theta_deg))
    z = np.array([0.0, 0.0, 2.0, T, T + 2.0, T + 5.0, depth])
    y = np.array([0.0, b, b, b, b + 2.0 * tan, b + 5.0 * tan, b + (depth - T) * tan])
    return Hull.from_stations("flared prism", [(x, y, z) for x in np.linspace(0.0, 100.0, n)])


def round_bilge_prism(b: float = 10.0, r: float = 3.0, depth: float = 14.0, n: int = 7) -> Hull:
    """Flat bottom, a circular bilge of radius r, vertical side."""
    th = np.linspace(0.0, 0.5 * math.pi, 31)
    y = np.r_[0.0, b - r + r * np.sin(th), b]
    z = np.r_[0.0, r - r * np.cos(th), depth]
    return Hull.from_stations("round bilge", [(x, y, z) for x in np.linspace(0.0, 100.0, n)])


def ship_of(hull: Hull, kg: float = 5.5) -> Ship:
    return Ship(name="test", hull=hull, lpp_m=100.0, draft_m=T, kg_m=kg, kxx_m=5.0, kyy_m=25.0, kzz_m=25.0)


def test_flare_scales_a_straight_flared_side_by_hand():
    hull = flared_prism()
    for f in (0.0, 0.5, 1.5):
        out = flare_hull(hull, f, T)
        _x, y, z = out.station(2)
        above = z > T + 1e-9
        expected = 8.0 + f * (z[above] - T) * math.tan(math.radians(30.0))
        np.testing.assert_allclose(y[above], np.minimum(expected, hull.max_half_breadth_m), rtol=0, atol=1e-12)
        np.testing.assert_allclose(y[~above], hull.station(2)[1][hull.station(2)[2] <= T], atol=1e-12)


def test_flare_keeps_everything_at_and_below_the_waterline():
    hull = flared_prism()
    h0 = upright_hydrostatics(hull, T, kg_m=5.5)
    for f in (0.0, 0.25, 1.0, 1.5):
        h = upright_hydrostatics(flare_hull(hull, f, T), T, kg_m=5.5)
        for k in ("volume", "kb", "gm", "lcb"):
            assert float(h[k]) == pytest.approx(float(h0[k]), rel=1e-12, abs=1e-12), k


def test_flare_inserts_a_waterline_point_so_the_wetted_hull_is_unchanged():
    # a station whose edge crosses the waterline: the part below must not move
    z = np.array([0.0, 0.0, 10.0])
    y = np.array([0.0, 5.0, 9.0])            # a V-ish side crossing z = T = 6 at y = 7.4
    hull = Hull.from_stations("crossing", [(x, y, z) for x in (0.0, 50.0, 100.0)])
    out = flare_hull(hull, 0.0, T)
    _x, yo, zo = out.station(1)
    assert np.any(np.isclose(zo, T))
    np.testing.assert_allclose(yo[zo > T + 1e-9], 7.4, atol=1e-12)   # wall-sided above
    v0 = float(upright_hydrostatics(hull, T, kg_m=3.0)["volume"])
    assert float(upright_hydrostatics(out, T, kg_m=3.0)["volume"]) == pytest.approx(v0, rel=1e-12)


def test_less_flare_lowers_the_large_angle_gz_and_a_wall_sided_box_is_untouched():
    ship = ship_of(flared_prism())
    heel = np.radians([10.0, 25.0, 40.0])
    gz = [calm_water_gz(ship_with_form(ship, flare=f), heel_rad=heel)["gz"].values for f in (0.0, 0.5, 1.0)]
    assert np.all(gz[0][1:] < gz[1][1:]) and np.all(gz[1][1:] < gz[2][1:])
    box = box_barge(100.0, 16.0, 12.0)
    out = flare_hull(box, 0.3, T)
    for i in (0, 5, 10):
        np.testing.assert_allclose(out.station(i)[1][out.station(i)[2] > T + 1e-9], 8.0, atol=1e-12)


def test_bilge_radius_of_a_circular_bilge_and_a_square_one_is_untouched():
    for r in (2.0, 3.0, 4.5):
        assert bilge_radius_m(round_bilge_prism(r=r), T) == pytest.approx(r, rel=0.01)
    box = box_barge(100.0, 16.0, 12.0)
    out = bilge_hull(box, 0.5, T, radius_m=2.0)        # every point on the bottom or the side
    for i in (0, 10, 20):          # the inserted waterline point lies on the side: the same polygon
        _x, y, z = out.station(i)
        np.testing.assert_allclose(y, np.where(z > 0, 8.0, [0.0, 8.0] + [8.0] * (y.size - 2)), atol=1e-12)
        np.testing.assert_allclose(z[[0, 1, -1]], [0.0, 0.0, 12.0], atol=1e-12)


def test_a_fuller_bilge_has_a_smaller_radius_and_more_area_at_the_same_draught():
    hull = round_bilge_prism(r=3.0)
    v0 = float(upright_hydrostatics(hull, T, kg_m=5.5)["volume"])
    r0 = bilge_radius_m(hull, T)
    for s, sign in ((0.4, 1), (-0.4, -1)):
        out = bilge_hull(hull, s, T)
        v = float(upright_hydrostatics(out, T, kg_m=5.5)["volume"])
        assert sign * (v - v0) > 0
        assert sign * (r0 - bilge_radius_m(out, T)) > 0
        # the side above the bilge region and the waterline stay put
        _x, y, z = out.station(3)
        assert np.all(np.isclose(y[z >= 2 * 3.0 + 1e-9], 10.0))


def test_ship_with_form_keeps_displacement_and_gm_and_moves_kg_with_the_metacentre():
    ship = ship_of(round_bilge_prism(r=3.0))
    for s in (0.4, -0.4):
        out = ship_with_form(ship, bilge=s)
        assert out.volume_m3 == pytest.approx(ship.volume_m3, rel=1e-9)
        assert out.gm_m == pytest.approx(ship.gm_m, abs=1e-9)
        km_new = out.kg_m + out.gm_m
        assert float(upright_hydrostatics(out.hull, out.draft_m, kg_m=0.0)["gm"]) == pytest.approx(km_new, abs=1e-9)
        assert (out.draft_m < ship.draft_m) == (s > 0)
    assert ship_with_form(ship) is ship


def test_draft_for_volume_inverts_a_box():
    box = box_barge(100.0, 16.0, 12.0)
    assert draft_for_volume(box, 100.0 * 16.0 * 5.25) == pytest.approx(5.25, abs=1e-8)
    with pytest.raises(ValueError, match="no draught"):
        draft_for_volume(box, 100.0 * 16.0 * 30.0)


@pytest.mark.parametrize("call, message", [
    (lambda h: flare_hull(h, -0.1, T), "flare factor"),
    (lambda h: flare_hull(h, float("nan"), T), "flare factor"),
    (lambda h: bilge_hull(h, BILGE_LIMIT, T), "bilge fullness"),
    (lambda h: bilge_hull(h, 0.2, [T, T]), "waterline|broadcast"),
])
def test_transforms_reject_bad_input(call, message):
    with pytest.raises(ValueError, match=message):
        call(round_bilge_prism())


def test_gz_simulator_with_form_is_a_simulator_of_the_transformed_ship():
    from rollkit.dynamics.hull import GZSimulator, RegularWave
    from rollkit.hydrodynamics.retardation import DEFAULT_OMEGA, RadiationModel

    ship = ship_of(flared_prism())
    rad = RadiationModel.from_ship(ship, 0.0, omega=np.linspace(DEFAULT_OMEGA[0], DEFAULT_OMEGA[-1], 10))
    base = GZSimulator(ship, radiation_model=rad, smith=True, heel_step_deg=2.0, n_crest=8)
    half = base.with_form(flare=0.5)
    assert base.with_form(flare=0.5) is half and base.with_form() is base
    direct = GZSimulator(ship_with_form(ship, flare=0.5), radiation_model=rad, smith=True, heel_step_deg=2.0,
                         n_crest=8)
    wave = RegularWave(2.0, 100.0)
    np.testing.assert_array_equal(half.table(wave), direct.table(wave))
    assert not np.allclose(half.table(wave), base.table(wave))
    t1, r1, _c = half.simulate(wave, duration_s=120.0, roll0_rad=np.array([0.1]), arrays=True)
    t2, r2, _c = direct.simulate(wave, duration_s=120.0, roll0_rad=np.array([0.1]), arrays=True)
    np.testing.assert_allclose(r1, r2, rtol=0, atol=1e-12)
