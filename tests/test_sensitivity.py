"""The sensitivity study's pieces: the variants' ships and the conclusions table.

The full study (14 variants × Table 2 on the gz rung, ~4 min) runs in notebook 04; here:

* the default variant rebuilds the committed C11 (KG, kxx within the ship file's rounding),
  a GM variant keeps T44 when asked and shortens it with kxx fixed (T ∝ 1/sqrt(GM) to first order),
  a flare variant leaves everything below the waterline unchanged;
* :func:`conclusions` on a hand-made Dataset whose truth is known by construction.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from rollkit import ship as ships
from rollkit.analysis.sensitivity import DEFAULT_VARIANTS, Variant, conclusions, variant_ship
from rollkit.geometry.c11 import C11Form

SHIP = Path(__file__).resolve().parents[1] / "data" / "c11" / "ship.json"


@pytest.fixture(scope="module")
def c11():
    return ships.load_ship(SHIP)


def test_base_variant_is_the_committed_ship(c11):
    assert variant_ship(DEFAULT_VARIANTS[0], c11) is c11
    rebuilt = variant_ship(Variant("rebuilt", bilge_keel_scale=1.0 + 1e-12), c11)
    assert rebuilt is not c11
    assert rebuilt.kg_m == pytest.approx(c11.kg_m, abs=1e-4)      # ship.json keeps 4 decimals
    assert rebuilt.kxx_m == pytest.approx(c11.kxx_m, abs=1e-4)
    assert rebuilt.gm_m == pytest.approx(0.993, abs=2e-4)
    assert rebuilt.volume_m3 == pytest.approx(c11.volume_m3, rel=1e-6)


def test_gm_variants(c11):
    kept = variant_ship(next(v for v in DEFAULT_VARIANTS if v.name == "GM 1.993, T44 kept"), c11)
    fixed = variant_ship(next(v for v in DEFAULT_VARIANTS if v.name == "GM 1.993, kxx fixed"), c11)
    assert kept.gm_m == pytest.approx(1.993, abs=1e-6) and fixed.gm_m == pytest.approx(1.993, abs=1e-6)
    assert fixed.kxx_m == pytest.approx(c11.kxx_m, abs=1e-12)
    # T44 = 2 pi sqrt((m kxx^2 + A44) / (m g GM)) with the sway-free added inertia at 22.78 s (the
    # paper's period): kept at twice the GM, shorter by about sqrt(0.993 / 1.993) with kxx fixed
    from rollkit.hydrodynamics.strip.ship import roll_added_inertia

    w0 = 2 * math.pi / 22.78
    for ship, want in ((kept, 22.78), (fixed, None)):
        a44 = roll_added_inertia(ship, w0, sway_free=True)
        t = 2 * math.pi * math.sqrt((ship.mass_kg * ship.kxx_m**2 + a44) / (ship.mass_kg * 9.81 * ship.gm_m))
        if want:
            assert t == pytest.approx(want, rel=1e-3)
        else:
            assert t == pytest.approx(22.78 * math.sqrt(0.993 / 1.993), rel=0.1)


def test_flare_changes_only_the_topsides(c11):
    v = variant_ship(Variant("flare", form=C11Form(bow_flare_deg=25.0, stern_flare_deg=30.0)), c11)
    assert v.volume_m3 == pytest.approx(c11.volume_m3, rel=1e-6)
    assert v.gm_m == pytest.approx(c11.gm_m, abs=2e-4)
    # 8 m above the waterline the bow stations are narrower with less flare
    def topside(ship):
        out = []
        for i in range(ship.hull.n_stations):
            x, y, z = ship.hull.station(i)
            if 230.0 < x < 258.0:
                out.append(float(np.interp(ship.draft_m + 8.0, z, y)))
        return np.array(out)

    narrow, base = topside(v), topside(c11)
    assert narrow.size >= 3 and np.all(narrow <= base + 1e-9) and np.any(narrow < base - 0.5)


def _dataset(mae_ikeda, mae_decay, n_not_ikeda, n_not_decay):
    nv = len(mae_ikeda)
    mae = np.radians(np.stack([mae_ikeda, mae_decay], axis=1))
    ds = xr.Dataset({"mae": (("variant", "model"), mae), "mean_error": (("variant", "model"), -mae),
                     "n_not_excited": (("variant", "model"), np.stack([n_not_ikeda, n_not_decay], axis=1)),
                     "capsized": (("variant", "model", "test"), np.zeros((nv, 2, 3), bool))},
                    coords={"variant": [f"v{i}" for i in range(nv)], "model": ["ikeda", "decay"], "test": [1, 2, 3]})
    return ds


def test_conclusions_truth_by_construction():
    ds = _dataset([20.0, 15.0, 12.0], [10.0, 16.0, 5.0], [2, 1, 0], [0, 0, 1])
    c = conclusions(ds)
    lower = "the decay-based model has a lower MAE than Ikeda's"
    assert list(c["holds"].sel(statement=lower).values) == [True, False, True]
    assert not bool(c["survives"].sel(statement=lower)) and str(c["fails_in"].sel(statement=lower).values) == "v1"
    under = "Ikeda's model under-predicts on average (mean error < 0)"
    assert bool(c["survives"].sel(statement=under))
    unexc = "Ikeda's model leaves at least one test unexcited"
    assert list(c["holds"].sel(statement=unexc).values) == [True, True, False]
    below = "the decay-based model's MAE is below 10 deg"
    assert list(c["holds"].sel(statement=below).values) == [False, False, True]
    assert bool(c["survives"].sel(statement="no test capsizes"))


def test_conclusions_skip_statements_of_absent_models():
    ds = _dataset([20.0], [10.0], [1], [0]).sel(model=["ikeda"])
    c = conclusions(ds)
    assert all("decay" not in s for s in c["statement"].values)


@pytest.mark.slow
def test_two_processes_give_the_same_table(c11):
    """The variants are independent: spread over two processes the table is the same."""
    from rollkit.analysis import decay
    from rollkit.analysis.sensitivity import run_sensitivity
    from rollkit.analysis.table2 import decay_coefficients
    from rollkit.core import io

    records = sorted((SHIP.parent / "decay").glob("c11_0kn_run*.csv"))
    coef = decay_coefficients(decay.fit_decay([io.read_record(p) for p in records]))
    chosen = [v for v in DEFAULT_VARIANTS if v.name in ("base", "H x1.1")]
    kw = dict(variants=chosen, duration_s=40.0, gz_options={"heel_step_deg": 10.0, "n_crest": 6},
              radiation_omega=np.linspace(0.1, 1.6, 12))
    one = run_sensitivity(c11, coef, workers=1, **kw)
    two = run_sensitivity(c11, coef, workers=2, **kw)
    assert list(two["variant"].values) == [v.name for v in chosen]
    np.testing.assert_allclose(two["amplitude"].values, one["amplitude"].values, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(two["excited"].values, one["excited"].values)
