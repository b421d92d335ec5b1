"""Figures of rollkit.viz.seas: structure, labels with units, what each artist shows (no images compared).

The map and PDF figures are fed hand-made Datasets of the shape :mod:`rollkit.lab.sea_state` returns
(values chosen here, zeros and NaNs included) or :func:`sea_state_statistics` of a synthetic record;
the time trace one short Grim run of the C11.
"""

from __future__ import annotations

import math
import re
import warnings
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
import xarray as xr  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from rollkit import RollkitWarning  # noqa: E402
from rollkit.analysis.roll_statistics import sea_state_statistics  # noqa: E402
from rollkit.core.seas import irregular_sea, realised_spectrum  # noqa: E402
from rollkit.core.spectra import jonswap  # noqa: E402
from rollkit.viz import seas as plots  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
UNIT = re.compile(r"\[[^\]]+\]")
KNOT = 1852.0 / 3600.0


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def _artist(fig: Figure, gid: str):
    found = [a for ax in fig.axes for a in ax.get_children() if a.get_gid() == gid]
    assert found, f"no artist with gid {gid!r}"
    return found[0]


def _map(dims: tuple[str, str], coords: tuple[list[float], list[float]], p: np.ndarray) -> xr.Dataset:
    ds = xr.Dataset({"probability_per_hour": ((*dims, "level"), p)},
                    coords={dims[0]: coords[0], dims[1]: coords[1], "level": np.radians([25.0, 30.0, 40.0])})
    return ds


@pytest.fixture
def hs_tp_map():
    p = np.zeros((2, 3, 3))
    p[1, 2] = [0.5, 0.1, 0.0]
    p[1, 1] = [0.02, 0.0, 0.0]
    p[0, 0] = [np.nan, np.nan, np.nan]
    return _map(("hs", "tp"), ([6.0, 8.0], [10.0, 12.0, 14.0]), p)


def test_rayleigh_pdf_is_a_density_with_the_rayleigh_mean():
    sigma = math.radians(5.0)
    a = np.linspace(0.0, 12 * sigma, 20001)
    p = plots.rayleigh_pdf(a, sigma)
    assert np.trapezoid(p, a) == pytest.approx(1.0, abs=1e-6)
    assert np.trapezoid(a * p, a) == pytest.approx(sigma * math.sqrt(math.pi / 2), rel=1e-6)
    assert plots.rayleigh_pdf(np.array([-1.0]), sigma)[0] == 0.0


def test_exceedance_maps_one_panel_per_level_log_scale_zero_colour(hs_tp_map):
    fig = plots.fig_exceedance_maps(hs_tp_map, title="C11 following seas")
    assert isinstance(fig, Figure)
    panels = [ax for ax in fig.axes if ax.get_title().startswith("P(roll >")]
    assert [ax.get_title() for ax in panels] == [f"P(roll > {x}°) per hour" for x in (25, 30, 40)]
    for ax in panels:
        assert UNIT.search(ax.get_xlabel()) and "Tp" in ax.get_xlabel()
    assert "Hs" in panels[0].get_ylabel() and UNIT.search(panels[0].get_ylabel())
    mesh = _artist(fig, "map_25")
    assert isinstance(mesh.norm, LogNorm) and mesh.norm.vmax == 1.0
    assert mesh.norm.vmin == pytest.approx(plots.PROBABILITY_FLOOR)   # nothing smaller in the data
    # zeros are not on the log scale: masked in the map, drawn by the zero layer
    pos = np.ma.getmaskarray(mesh.get_array()).reshape(2, 3)
    assert pos.sum() == 6 - 2 + 0  # 4 masked: three zeros and one NaN of the 25° panel
    zero = _artist(fig, "zero_25")
    zmask = ~np.ma.getmaskarray(zero.get_array()).reshape(2, 3)
    np.testing.assert_array_equal(zmask, [[False, True, True], [True, False, False]])
    assert matplotlib.colors.to_hex(zero.get_cmap()(0.5)) == plots.ZERO_COLOR
    # the 40° panel has no positive cell: all zeros but the NaN one
    z40 = ~np.ma.getmaskarray(_artist(fig, "zero_40").get_array()).reshape(2, 3)
    assert z40.sum() == 5
    texts = {t.get_text() for t in panels[0].texts}
    assert {"0.5", "0.02", "0"} <= texts
    legend = panels[0].get_legend()
    assert legend is not None and "0 (no exceedance)" in [t.get_text() for t in legend.get_texts()]
    cbar = [ax for ax in fig.axes if "log scale" in ax.get_ylabel()]
    assert cbar and UNIT.search(cbar[0].get_ylabel())
    assert fig._suptitle.get_text() == "C11 following seas"


def test_exceedance_maps_speed_heading_in_knots_and_degrees():
    p = np.full((2, 2, 3), 0.01)
    ds = _map(("speed", "heading"), ([0.0, 10 * KNOT], [0.0, math.pi]), p)
    fig = plots.fig_exceedance_maps(ds, x="heading", y="speed")
    ax = fig.axes[0]
    assert "[kn]" in ax.get_ylabel() and "[deg]" in ax.get_xlabel()
    offsets = _artist(fig, "map_25").get_coordinates()
    assert offsets[..., 0].max() > 170 and offsets[..., 1].max() > 9.0   # edges: deg, kn


def test_polar_probability_mirrors_headings_and_shows_zero():
    p = np.zeros((2, 3, 3))
    p[1, 2, 0] = 0.3     # 10 kn, head seas
    p[0, 0, 0] = 1e-3    # 0 kn, following
    ds = _map(("speed", "heading"), ([0.0, 10 * KNOT], [0.0, math.pi / 2, math.pi]), p)
    ds.attrs.update(hs_m=8.0, tp_s=12.0)
    fig = plots.fig_polar_probability(ds, level_deg=25.0)
    ax = [a for a in fig.axes if a.name == "polar"][0]
    assert ax.get_title() == "Hs 8 m, Tp 12 s"
    pts = _artist(fig, "polar_25")
    assert isinstance(pts.norm, LogNorm)
    np.testing.assert_allclose(sorted(pts.get_array()), [1e-3, 0.3])
    r = pts.get_offsets()[:, 1]
    assert sorted(np.round(r, 9)) == [0.0, 10.0]
    # following (0) and head seas (180) drawn once, beam seas on both sides: the zeros are
    # 0 kn at 90, 270 and 180; 10 kn at 0, 90 and 270
    zero = _artist(fig, "zero_25")
    assert zero.get_offsets().shape[0] == 6
    np.testing.assert_allclose(sorted(np.degrees(pts.get_offsets()[:, 0])), [0.0, 180.0], atol=1e-9)
    assert np.allclose(zero.get_facecolors()[0][:3], matplotlib.colors.to_rgb(plots.ZERO_COLOR))
    cbar = [a for a in fig.axes if "per hour" in a.get_ylabel()]
    assert cbar and "25" in cbar[0].get_ylabel()


def _narrow_band_states():
    """Two synthetic roll records of known std (narrow-band sums, a larger one for 'b')."""
    rng = np.random.default_rng(7)
    t = np.arange(0.0, 7200.0, 0.5)
    out = {}
    for label, scale in (("a", 1.0), ("b", 2.0)):
        w = 2 * math.pi / 25.0 * (1 + 0.05 * rng.standard_normal(60))
        amp = math.radians(1.0) * scale * np.ones(60)
        phi = (amp[:, None] * np.cos(w[:, None] * t + rng.uniform(0, 2 * math.pi, 60)[:, None])).sum(0)
        out[label] = sea_state_statistics([(t, phi, False, math.nan)])
    return out


def test_amplitude_pdf_overlays_models_with_rayleigh_of_same_std():
    states = _narrow_band_states()
    fig = plots.fig_amplitude_pdf(states, levels_deg=(25.0,), title="PDF")
    (ax,) = fig.axes
    assert ax.get_yscale() == "log"
    assert UNIT.search(ax.get_xlabel()) and "[deg]" in ax.get_xlabel()
    assert "[1/deg]" in ax.get_ylabel()
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels[0].startswith("a (σ") and labels[1].startswith("b (σ") and "Rayleigh, same σ" in labels
    for label, ds in states.items():
        sigma = float(ds["roll_std"].values[0])
        line = _artist(fig, f"rayleigh_{label}")
        x, y = line.get_data()
        a = np.radians(x)
        expected = a / sigma**2 * np.exp(-0.5 * a**2 / sigma**2) * math.pi / 180
        ok = np.isfinite(y)
        np.testing.assert_allclose(y[ok], expected[ok], rtol=1e-12)
        step = _artist(fig, f"pdf_{label}")
        xs, ys = step.get_data()
        np.testing.assert_allclose(np.nan_to_num(ys), ds["amplitude_pdf"].values * math.pi / 180, rtol=1e-12)
    assert _artist(fig, "level_25").get_xdata()[0] == 25.0


def test_amplitude_pdf_linear_axis():
    fig = plots.fig_amplitude_pdf(_narrow_band_states(), log=False)
    assert fig.axes[0].get_yscale() == "linear"


def test_spectrum_target_and_realised_with_their_hs():
    spec = jonswap(6.0, 12.0)
    sea = irregular_sea(spec, components=200, seed=2)
    rs = realised_spectrum(sea.record(3600.0, 0.5))
    fig = plots.fig_spectrum(rs, spec)
    (ax,) = fig.axes
    assert "[rad/s]" in ax.get_xlabel() and UNIT.search(ax.get_ylabel())
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels[0] == "target: Hs 6.00 m"
    assert labels[1] == f"realised (Welch): Hm0 {rs.attrs['hm0_m']:.2f} m"
    x, y = _artist(fig, "target").get_data()
    np.testing.assert_allclose(y, spec(x), rtol=1e-12)


@pytest.fixture(scope="module")
def grim_run():
    from rollkit.dynamics.sea_runs import simulate_sea
    from rollkit.ship import load_ship

    ship = load_ship(REPO / "data" / "c11" / "ship.json")
    sea = irregular_sea(jonswap(6.0, 12.0), components=100, seed=4)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RollkitWarning)
        return simulate_sea(ship, [sea], roll_damping="none", duration_s=300.0)


def test_time_trace_roll_and_effective_wave(grim_run):
    fig = plots.fig_time_trace(grim_run, time_range_s=(50.0, 250.0))
    ax1, ax2 = fig.axes
    assert ax1.get_ylabel() == "roll [deg]"
    assert "effective wave" in ax2.get_ylabel() and "[m]" in ax2.get_ylabel()
    assert ax2.get_xlabel() == "time [s]"
    t, roll = _artist(fig, "roll").get_data()
    assert t.min() >= 50.0 and t.max() <= 250.0
    sel = grim_run.isel(run=0).sel(time=t)
    np.testing.assert_allclose(roll, np.degrees(sel["roll"].values), rtol=1e-12)
    _, amp = _artist(fig, "effective_wave").get_data()
    np.testing.assert_allclose(amp, sel["effective_wave_amplitude"].values, rtol=1e-12)
    assert "seed 4" in fig._suptitle.get_text()


def test_exceedance_maps_one_column_has_cells_of_positive_width():
    """A scatter of one Tp (the smoke runs') still draws cells, centred on the value."""
    p = np.zeros((2, 1, 3))
    p[1, 0, 0] = 0.2
    fig = plots.fig_exceedance_maps(_map(("hs", "tp"), ([6.0, 10.0], [12.0]), p))
    xy = _artist(fig, "map_25").get_coordinates()
    x0, x1 = xy[0, 0, 0], xy[0, -1, 0]
    assert x1 - x0 > 0.5 and x0 < 12.0 < x1 and 0.5 * (x0 + x1) == pytest.approx(12.0)
    y = xy[:, 0, 1]
    np.testing.assert_allclose(y, [4.0, 8.0, 12.0])   # midpoint 8, ends mirrored
