"""Maps of short-term sea-state statistics: :func:`sea_state_map` (Hs × Tp) and :func:`sea_state_polar`
(speed × heading), issue 22 §2.

Expected values come from the definitions (a map cell *is* a :func:`sea_state` run with the same
seeds; probabilities lie in [0, 1] inside their confidence limits; a knot is 1852/3600 m/s), not
from the simulator's output. Small: 2 × 2 cells, 2 realisations of 600 s, no viscous damping
and low levels so that the probabilities are not all zero.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from rollkit import RollkitWarning
from rollkit.core.spectra import jonswap
from rollkit.hydrodynamics.retardation import RadiationModel
from rollkit.lab.sea_state import SeaSpec, sea_state, sea_state_map, sea_state_polar
from rollkit.ship import load_ship

REPO = Path(__file__).resolve().parents[1]
SPEC = SeaSpec(roll_damping="none", duration_s=600.0, settle_s=100.0)
LEVELS_DEG = (10.0, 15.0, 20.0)
HS, TP = [6.0, 8.0], [10.0, 12.0]
SPEEDS_KN, HEADINGS_DEG = [0.0, 8.0], [0.0, 180.0]
KNOT = 1852.0 / 3600.0
N, SEED, BATCH = 2, 3, 2


@pytest.fixture(scope="module")
def ship():
    return load_ship(REPO / "data" / "c11" / "ship.json")


@pytest.fixture(scope="module")
def radiation(ship):
    models: dict[float, RadiationModel] = {}

    def get(speed_m_s: float) -> RadiationModel:
        if speed_m_s not in models:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RollkitWarning)
                models[speed_m_s] = RadiationModel.from_ship(ship, speed_m_s)
        return models[speed_m_s]

    return get


@pytest.fixture(scope="module")
def smap(ship, radiation):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RollkitWarning)
        return sea_state_map(ship, hs_m=HS, tp_s=TP, realisations=N, seed=SEED, spec=SPEC, levels_deg=LEVELS_DEG,
                             radiation_model=radiation(0.0), batch=BATCH)


@pytest.fixture(scope="module")
def polar(ship, radiation):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RollkitWarning)
        return sea_state_polar(ship, hs_m=HS[1], tp_s=TP[1], speeds_kn=SPEEDS_KN, headings_deg=HEADINGS_DEG,
                               realisations=N, seed=SEED, spec=SPEC, levels_deg=LEVELS_DEG,
                               radiation_model=radiation, batch=BATCH)


PROB = ("probability_per_hour", "probability_per_hour_lower", "probability_per_hour_upper")


def _check_probabilities(ds, dims: tuple[str, str]) -> None:
    for k in PROB:
        assert ds[k].dims == (*dims, "level")
        assert ds[k].shape == (2, 2, len(LEVELS_DEG))
        assert np.isfinite(ds[k].values).all(), k
    p, lo, hi = (ds[k].values for k in PROB)
    assert (0.0 <= lo).all() and (lo <= p).all() and (p <= hi).all() and (hi <= 1.0).all()
    # monotone in level: a realisation rolling beyond a higher level rolls beyond a lower one.
    # (Not asserted of probability_per_hour: its episodes beyond a higher level can split one
    # episode beyond a lower level in two, so its Poisson rate need not fall with the level.)
    f = ds["fraction_exceeding"].values
    assert f.shape == p.shape and ((0.0 <= f) & (f <= 1.0)).all()
    assert (np.diff(f, axis=-1) <= 0.0).all()
    # a level no realisation exceeds has no event: probability 0
    assert (p[f == 0.0] == 0.0).all() and (p[f > 0.0] > 0.0).all()
    # not a trivial map: something is exceeded and something is not
    assert p.max() > 0.0 and p.min() < 1.0
    np.testing.assert_allclose(ds["level"].values, np.radians(LEVELS_DEG), rtol=0, atol=1e-15)


def _check_units(ds) -> None:
    for name in list(ds.data_vars) + list(ds.coords):
        assert ds[name].attrs.get("units"), name
        assert ds[name].attrs.get("long_name"), name


def test_map_shape_units_bounds(smap):
    _check_probabilities(smap, ("hs", "tp"))
    _check_units(smap)
    assert smap["hs"].attrs["units"] == "m" and smap["tp"].attrs["units"] == "s"
    assert smap["level"].attrs["units"] == "rad"
    np.testing.assert_array_equal(smap["hs"].values, HS)
    np.testing.assert_array_equal(smap["tp"].values, TP)
    assert smap["largest_roll_median"].dims == ("hs", "tp")
    assert (smap["largest_roll_median"].values > 0).all()


def test_map_cell_is_a_sea_state_with_the_same_seeds(ship, smap, radiation):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RollkitWarning)
        ds = sea_state(ship, jonswap(HS[0], TP[1]), realisations=N, seed=SEED, spec=SPEC, levels_deg=LEVELS_DEG,
                       radiation_model=radiation(0.0), scheduler="synchronous", batch=BATCH)
    cell = smap.isel(hs=0, tp=1)
    for k in (*PROB, "fraction_exceeding"):
        np.testing.assert_allclose(cell[k].values, ds[k].values, rtol=0, atol=1e-12)
    assert float(cell["largest_roll_median"]) == pytest.approx(float(np.median(ds["largest_roll"].values)), abs=1e-12)
    assert list(ds["seed"].values) == [SEED, SEED + 1]


def test_polar_shape_units_bounds(polar):
    _check_probabilities(polar, ("speed", "heading"))
    _check_units(polar)
    assert polar["speed"].attrs["units"] == "m/s" and polar["heading"].attrs["units"] == "rad"
    np.testing.assert_allclose(polar["speed"].values, np.asarray(SPEEDS_KN) * KNOT, rtol=0, atol=1e-12)
    np.testing.assert_allclose(polar["heading"].values, np.radians(HEADINGS_DEG), rtol=0, atol=1e-15)
    for k in ("largest_roll_median", "roll_std_median"):
        assert polar[k].dims == ("speed", "heading") and polar[k].attrs["units"] == "rad"
    assert (polar["roll_std_median"].values < polar["largest_roll_median"].values).all()
    # speed and heading reach the runs: the cells are not all one run
    roll = polar["largest_roll_median"].values
    assert roll[0, 0] != roll[1, 0] and roll[1, 0] != roll[1, 1]


@pytest.mark.parametrize("i,j", [(0, 0), (1, 1)])
def test_polar_cell_is_a_sea_state_with_the_same_seeds(ship, polar, radiation, i, j):
    u = SPEEDS_KN[i] * KNOT
    spec = replace(SPEC, speed_m_s=u, heading_rad=math.radians(HEADINGS_DEG[j]))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RollkitWarning)
        ds = sea_state(ship, jonswap(HS[1], TP[1]), realisations=N, seed=SEED, spec=spec, levels_deg=LEVELS_DEG,
                       radiation_model=radiation(u), scheduler="synchronous", batch=BATCH)
    cell = polar.isel(speed=i, heading=j)
    for k in (*PROB, "fraction_exceeding"):
        np.testing.assert_allclose(cell[k].values, ds[k].values, rtol=0, atol=1e-12)
    assert float(cell["largest_roll_median"]) == pytest.approx(float(np.median(ds["largest_roll"].values)), abs=1e-12)
    assert float(cell["roll_std_median"]) == pytest.approx(float(np.median(ds["roll_std"].values)), abs=1e-12)


def test_polar_at_zero_speed_following_is_the_map_cell(polar, smap):
    """The same sea state, speed, heading and seeds through the two maps."""
    a = polar.isel(speed=0, heading=0)
    b = smap.isel(hs=1, tp=1)
    for k in PROB:
        np.testing.assert_allclose(a[k].values, b[k].values, rtol=0, atol=1e-12)


def test_polar_rejects_negative_speed_and_empty_grid(ship):
    with pytest.raises(ValueError, match="speeds must be >= 0"):
        sea_state_polar(ship, hs_m=6.0, tp_s=12.0, speeds_kn=[-5.0], headings_deg=[0.0], spec=SPEC)
    with pytest.raises(ValueError, match="at least one speed and one heading"):
        sea_state_polar(ship, hs_m=6.0, tp_s=12.0, speeds_kn=[], headings_deg=[0.0], spec=SPEC)


def test_compare_rungs_same_realisations_on_gz_and_3dof():
    """The rungs see the same seeds; both roll (the C11 in a head sea of its parametric band), the
    bounds hold, and each rung's numbers equal its own sea_state call."""
    from pathlib import Path

    from rollkit.core.spectra import jonswap
    from rollkit.hydrodynamics.retardation import RadiationModel
    from rollkit.lab.sea_state import SeaSpec, compare_rungs, sea_state
    from rollkit.ship import load_ship

    ship = load_ship(Path(__file__).resolve().parents[1] / "data" / "c11" / "ship.json")
    rad = RadiationModel.from_ship(ship, 0.0)
    spec = SeaSpec(duration_s=400.0, components=40, settle_s=100.0, roll_damping="none", roll0_rad=0.1)
    sp = jonswap(6.0, 12.0)
    ds = compare_rungs(ship, sp, rungs=("gz", "3dof"), realisations=2, spec=spec, radiation_model=rad)
    assert list(ds["rung"].values) == ["gz", "3dof"]
    assert ds["roll_std"].shape == (2, 2) and bool((ds["roll_std"] > 0).all())
    p, lo, hi = (ds[k].values for k in ("probability_per_hour", "probability_per_hour_lower",
                                          "probability_per_hour_upper"))
    assert np.all((0 <= lo) & (lo <= p) & (p <= hi) & (hi <= 1))
    from dataclasses import replace

    direct = sea_state(ship, sp, realisations=2, spec=replace(spec, rung="3dof"), radiation_model=rad,
                       scheduler="synchronous", batch=2)
    np.testing.assert_allclose(ds["roll_std"].sel(rung="3dof").values, direct["roll_std"].values, rtol=1e-12)
    for v in ds.data_vars:
        assert ds[v].attrs.get("units") and ds[v].attrs.get("long_name"), v
