"""The fast GZ-in-waves path (rollkit.hydrostatics._gz_batch) equals the reference path.

Whole tables of :func:`gz_in_waves` with ``method="fast"`` against ``method="reference"``: the
C11 in a wave with and without the Smith effect and in calm water, a box barge (horizontal
deck and bottom edges, ties between vertex heights) and a Wigley hull heeled past deck
immersion. The fast path is tested in the form in use (compiled with numba, or NumPy under
``ROLLKIT_NO_NUMBA=1``) and, when numba is present, also with the compiled kernels switched
off in the same run; the kernels' plain-Python source runs on a small batch; the tables
equal the reference table; bad input gives the same errors on both paths.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from rollkit import ship as ships
from rollkit.geometry.hull import box_barge, wigley
from rollkit.hydrostatics import _gz_batch
from rollkit.hydrostatics import static as hs
from rollkit.hydrostatics.static import EquilibriumError, calm_water_gz, gz_in_waves

SHIP = Path(__file__).resolve().parents[1] / "data" / "c11" / "ship.json"
HEEL = np.radians(np.linspace(0.0, 60.0, 31))
RTOL, ATOL = 1e-10, 1e-12
FLOAT_VARS = ("gz", "gm", "sinkage", "trim", "water_level", "volume", "lcb", "tcb", "kb",
              "waterplane_area", "lcf", "bm", "bm_l")


@pytest.fixture(scope="module")
def c11():
    return ships.load_ship(SHIP)


@pytest.fixture(params=["in use", "numpy"])
def fast_form(request, monkeypatch):
    """The fast path as in use, and (with numba present) with its compiled kernels switched off."""
    if request.param == "numpy":
        if not _gz_batch.available():
            pytest.skip("numba not in use: the fast path is the NumPy form already")
        monkeypatch.setattr(_gz_batch, "_SOLVE", None)
        monkeypatch.setattr(_gz_batch, "_TABULATE", None)
    return request.param


def _assert_same(fast, ref):
    """Every variable and attribute of the fast Dataset equals the reference one (rtol 1e-10, atol 1e-12)."""
    assert set(fast.data_vars) == set(ref.data_vars)
    for v in FLOAT_VARS:
        a, b = fast[v].values, ref[v].values
        # lengths [m] at 1e-12 m absolute; volumes and areas by their relative size
        atol = ATOL * max(1.0, float(np.abs(b).max())) if v in ("volume", "waterplane_area") else ATOL
        np.testing.assert_allclose(a, b, rtol=RTOL, atol=atol, err_msg=v)
    np.testing.assert_array_equal(fast["iterations"].values, ref["iterations"].values)
    assert fast.attrs == ref.attrs
    for c in ref.coords:
        np.testing.assert_array_equal(fast[c].values, ref[c].values)


@pytest.mark.parametrize("smith", [True, False])
def test_c11_wave_table_fast_equals_reference(c11, fast_form, smith):
    crest = np.linspace(0.0, c11.lpp_m, 16, endpoint=False)
    kw = dict(heel_rad=HEEL, wave_height_m=8.0, wave_length_m=c11.lpp_m, crest_x_m=crest, smith=smith)
    fast, ref = gz_in_waves(c11, **kw), gz_in_waves(c11, method="reference", **kw)
    _assert_same(fast, ref)
    assert float(np.ptp(ref["gm"].isel(heel=0).values)) > 0.1   # the wave changes GM: the test sees it


def test_c11_calm_water_fast_equals_reference(c11, fast_form):
    kw = dict(heel_rad=HEEL, crest_x_m=[0.0])
    _assert_same(gz_in_waves(c11, **kw), gz_in_waves(c11, method="reference", **kw))
    # calm_water_gz takes the fast path too
    calm = calm_water_gz(c11, heel_rad=HEEL)
    np.testing.assert_allclose(calm["gz"].values, gz_in_waves(c11, heel_rad=HEEL, method="reference")["gz"].values,
                               rtol=RTOL, atol=ATOL)


def test_box_and_wigley_fast_equals_reference(fast_form):
    box = box_barge(100.0, 20.0, 12.0, n_stations=21)
    heel = np.radians(np.linspace(-70.0, 80.0, 16))           # both sides, deck edge under and bilge out
    kw = dict(heel_rad=heel, draft_m=5.0, kg_m=6.0, wave_height_m=6.0, wave_length_m=100.0,
              crest_x_m=np.linspace(0.0, 100.0, 5))
    _assert_same(gz_in_waves(box, **kw), gz_in_waves(box, method="reference", **kw))
    wig = wigley(100.0, 10.0, 6.25, 10.0, n_stations=41, n_points=31)
    kw = dict(heel_rad=heel, draft_m=6.25, kg_m=4.0, wave_height_m=5.0, wave_length_m=80.0,
              crest_x_m=[0.0, 33.0, 71.0], smith=2.0, quadrature="trapezoid")
    _assert_same(gz_in_waves(wig, **kw), gz_in_waves(wig, method="reference", **kw))


def test_scalar_inputs_keep_their_shape(c11, fast_form):
    kw = dict(heel_rad=0.3, wave_height_m=8.0, wave_length_m=262.0, crest_x_m=100.0)
    fast, ref = gz_in_waves(c11, **kw), gz_in_waves(c11, method="reference", **kw)
    assert fast["gz"].shape == () and "heel" not in fast.dims
    _assert_same(fast, ref)


def test_tables_equal_reference_table(c11):
    sec = hs._sections(c11.hull)
    heel = np.radians([0.0, 7.0, 35.0, 61.0])
    ref = hs._tabulate(sec, heel)
    forms = [False] + ([True] if _gz_batch.available() else [])
    for compiled in forms:
        lo, coef = _gz_batch.tabulate(sec.y, sec.z, heel, compiled=compiled)
        np.testing.assert_array_equal(lo, ref.lo)
        want = ref.coef.reshape(coef.shape)
        scale = np.abs(want).max(axis=(0, 1, 2))
        np.testing.assert_allclose(coef / scale, want / scale, rtol=0, atol=1e-14)


def test_plain_python_kernels_equal_reference(c11, monkeypatch):
    """The kernels' source (as numba compiles it) run as plain Python on a small batch."""
    monkeypatch.setattr(_gz_batch, "_tab_heel", _gz_batch._tab_heel_py)
    monkeypatch.setattr(_gz_batch, "_find", _gz_batch._find.py_func if hasattr(_gz_batch._find, "py_func")
                        else _gz_batch._find)
    sec = hs._sections(c11.hull)
    heel = np.radians([0.0, 20.0, 45.0])
    lo = np.empty((heel.size,) + sec.y.shape)
    coef = np.empty(lo.shape + (_gz_batch.N_COEF,))
    _gz_batch._tabulate_py(sec.y, sec.z, np.cos(heel), np.sin(heel), lo, coef)
    ref_lo, ref_coef = _gz_batch.tabulate_numpy(sec.y, sec.z, heel)
    np.testing.assert_array_equal(lo, ref_lo)
    scale = np.abs(ref_coef).max(axis=(0, 1, 2))
    np.testing.assert_allclose(coef / scale, ref_coef / scale, rtol=0, atol=1e-14)

    ds = gz_in_waves(c11, heel_rad=heel, wave_height_m=8.0, wave_length_m=262.0, crest_x_m=[0.0, 131.0],
                     method="reference")
    load = hs._loading(c11, displacement_m3=None, mass_kg=None, draft_m=None, trim_m=None, kg_m=None,
                       lcg_m=None, lpp_m=None, rho=None, quadrature="simpson", tol=1e-10, max_iter=60)
    zeta = 4.0 * np.cos(2 * np.pi / 262.0 * (sec.x[None, :] - np.array([0.0, 131.0])[:, None]))
    C, H = 2, heel.size
    w0, tau, f, sums = np.empty((C, H)), np.empty((C, H)), np.empty((C, H, 2)), np.empty((C, H, 9))
    its = np.empty((C, H), dtype=np.int64)
    c = np.cos(heel)
    depth = sec.z_max - sec.z_min
    half = 0.5 * max(abs(sec.x[0] - load.x_ref), abs(sec.x[-1] - load.x_ref))
    failed = _gz_batch._solve_py(sec.y, sec.z, c, np.sin(heel), sec.x - load.x_ref, sec.weights, zeta,
                                 load.draft0 * c, load.tau0 * c, load.volume, load.volume * (load.lcg - load.x_ref),
                                 1e-10, load.lpp, depth, half, 60, w0, tau, its, f, sums)
    assert failed == 0
    np.testing.assert_array_equal(its, ds["iterations"].values)
    np.testing.assert_allclose(w0, ds["water_level"].values, rtol=RTOL, atol=ATOL)
    np.testing.assert_allclose(-tau * load.lpp, ds["trim"].values, rtol=RTOL, atol=ATOL)
    props = hs._centres(*np.moveaxis(sums, -1, 0), c[None, :], np.sin(heel)[None, :], load.x_ref)
    np.testing.assert_allclose(-load.kg * np.sin(heel)[None, :] - props["xi_b"], ds["gz"].values, rtol=RTOL, atol=ATOL)


def test_bad_input_same_errors(c11, fast_form):
    with pytest.raises(ValueError, match="method must be 'fast' or 'reference'"):
        gz_in_waves(c11, heel_rad=0.1, method="quick")
    for kw, err, match in [
        (dict(heel_rad=np.radians(95.0)), ValueError, "heel_rad must lie in"),
        (dict(heel_rad=0.1, wave_height_m=8.0), ValueError, "wave_length_m is required"),
        (dict(heel_rad=0.1, crest_x_m=[[0.0]]), ValueError, "crest_x_m must be a finite scalar or 1-D"),
        (dict(heel_rad=0.1, wave_height_m=100.0, wave_length_m=262.0), ValueError, "breaking limit"),
    ]:
        for method in ("fast", "reference"):
            with pytest.raises(err, match=match):
                gz_in_waves(c11, method=method, **kw)


def test_no_equilibrium_same_message(c11, fast_form):
    kw = dict(heel_rad=np.radians([0.0, 30.0, 50.0]), wave_height_m=8.0, wave_length_m=262.0,
              crest_x_m=[0.0, 60.0], max_iter=3)   # the calm loading converges, the wave does not
    messages = []
    for method in ("fast", "reference"):
        with pytest.raises(EquilibriumError, match="no floating equilibrium found at heel") as info:
            gz_in_waves(c11, method=method, **kw)
        messages.append(str(info.value))
    assert messages[0] == messages[1] and "3 of 6 conditions failed" in messages[0]
