"""The leave-one-out inference of a ship from amplitudes (rollkit.analysis.inference), its views, and the
decay truths at another period (issue 20, items 7 and 8).

The truth of the inference test is the virtual tank's gz rung with a roll radius 25 % larger than
the analyst's ship file (an inertia change the tank applies to the dry inertia, ``HullTruth(inertia=)``),
Ikeda-shaped damping; only its steady amplitudes reach the analysis. Four Table 2 waves (the truth
rolls 8–16° there) keep it to a minute.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from rollkit.analysis.inference import FULL, PHYSICAL, leave_one_out
from rollkit.analysis.table2 import TABLE2_ROWS
from rollkit.core.amplitude_table import read_amplitude_table
from rollkit.lab.decay import C11_DECAY, c11_decay_truths

ROOT = Path(__file__).resolve().parents[1]
SHIP = ROOT / "data" / "c11" / "ship.json"
HEADER = "test,lambda_over_lpp,wave_height_m,wave_length_m,wave_period_s,heading_deg,speed_kn,roll_amplitude_deg"
TESTS = ("309", "310", "313", "314")


@pytest.fixture(scope="module")
def kxx_loo(tmp_path_factory):
    from rollkit.analysis.hull_diagnosis import HullModel
    from rollkit.hydrodynamics.retardation import RadiationModel
    from rollkit.lab.hull_tank import HullTank, HullTruth, table2_waves
    from rollkit.ship import load_ship

    ship = load_ship(SHIP)
    rad = RadiationModel.from_ship(ship, 0.0)
    plan = [(n, w) for n, w in table2_waves(ship) if n in TESTS]
    camp = HullTank(ship, rad).campaign(HullTruth(inertia=1.25**2 - 1.0), seed=8, tests=plan,
                                        run_duration_s=1200.0, decay_heels_deg=(10.0,))
    amps = np.degrees(camp.true_amplitudes())
    assert np.all(np.isfinite(amps)) and np.all(amps > 5.0), amps
    rows = {str(r[0]): r for r in TABLE2_ROWS}
    path = tmp_path_factory.mktemp("loo") / "amplitudes.csv"
    path.write_text(HEADER + "\n" + "\n".join(f"{n},{rows[n][1]},{w.height_m},{w.length_m},{rows[n][3]},0,0,{a:.4f}"
                                              for (n, w), a in zip(plan, amps)) + "\n")
    model = HullModel(ship, rad, roll_damping="ikeda")
    ds = leave_one_out(SHIP, read_amplitude_table(path), candidates=["kxx", "kg"], model=model,
                       predict_damping=["ikeda"])
    return ds, dict(zip(TESTS, np.radians(amps)))


def test_each_held_out_test_is_predicted_by_the_ship_inferred_from_the_others(kxx_loo):
    ds, truth = kxx_loo
    assert [str(f) for f in ds["fold"].values] == list(TESTS) + ["all"]
    for fold in TESTS:
        row = ds.sel(fold=fold, damping="ikeda")
        assert str(row["cause"].values) == "kxx" and bool(row["named"].values), fold
        # k_xx 25 % larger: the dry inertia's (1.25² − 1), within the coarse grid's refinement
        assert float(ds["param_kxx_rel"].sel(fold=fold)) == pytest.approx(0.25, abs=0.03), fold
        assert float(row["measured"]) == pytest.approx(truth[fold], abs=1e-6)
        assert abs(math.degrees(float(row["error"]))) < 1.5, (fold, math.degrees(float(row["error"])))
        assert bool(row["rolls"])
    assert np.isnan(float(ds["predicted"].sel(fold="all", damping="ikeda")))


def test_the_inference_dataset_has_units_and_names_on_every_variable(kxx_loo):
    ds, _truth = kxx_loo
    for name, var in ds.data_vars.items():
        assert var.attrs.get("units") and var.attrs.get("long_name"), name
    assert set(ds.attrs) >= {"candidates", "inference_damping", "measured", "reconstructed", "synthetic"}


def test_inference_views_print_and_draw(kxx_loo):
    from rollkit.viz.table2 import fig_inference, inference_table

    ds, _truth = kxx_loo
    text = str(inference_table(ds))
    assert "MAE" in text and "kxx_rel" in text and "4 of 4" in text
    with pytest.raises(ValueError, match="damping 'decay' not in"):
        inference_table(ds, damping="decay")
    rows = {str(r[0]): r for r in TABLE2_ROWS}
    fig = fig_inference({"k_xx": ds}, {t: rows[t][1] for t in TESTS}, {t: rows[t][2] for t in TESTS})
    assert len(fig.axes) == 2
    import matplotlib.pyplot as plt

    plt.close(fig)


def test_leave_one_out_rejects_an_unknown_fold():
    from rollkit.analysis.table2 import read_table2

    with pytest.raises(ValueError, match="fold.*999.*not among"):
        leave_one_out(SHIP, read_table2(), folds=["999"], model=object())


def test_menus_are_candidates_of_the_diagnosis():
    from rollkit.analysis.hull_diagnosis import CANDIDATES

    assert set(PHYSICAL) <= set(FULL) <= set(CANDIDATES)
    assert {"flare", "bilge", "kxx", "kg"} <= set(PHYSICAL)
    assert not {"gz_shape", "mean_gm_shift", "gm_modulation"} & set(PHYSICAL)


@pytest.mark.parametrize("period_s", [26.9, 33.6])
def test_decay_truths_at_another_period_keep_the_damping_curve(period_s):
    a = np.linspace(0.05, 0.25, 9)
    for speed, t in c11_decay_truths(period_s).items():
        assert t.natural_period_s == pytest.approx(period_s, rel=1e-12)
        np.testing.assert_allclose(t.nu_e(a), C11_DECAY[speed].nu_e(a), rtol=1e-12)
        assert t.k3 == C11_DECAY[speed].k3 and t.offset == C11_DECAY[speed].offset
    assert c11_decay_truths() == C11_DECAY
    with pytest.raises(ValueError, match="period_s"):
        c11_decay_truths(0.0)


def test_decay_records_at_another_period_are_analysed_at_that_period(tmp_path):
    from rollkit.analysis.decay import fit_decay
    from rollkit.core.io import read_record
    from rollkit.lab.decay import write_c11_decay_set

    paths = write_c11_decay_set(tmp_path, period_s=26.9)
    fit = fit_decay([read_record(p) for p in paths if "0kn" in p.name], ode=False)
    assert 2 * math.pi / float(fit.omega0) == pytest.approx(26.9, rel=0.01)


def test_physical_ranges_of_the_committed_ship_and_of_a_written_form_change(tmp_path):
    from rollkit.analysis.extended_ship import write_extended_ship
    from rollkit.analysis.inference import PHYSICAL_RANGES, in_physical_ranges
    from rollkit.geometry.transforms import bilge_radius_m
    from rollkit.ship import load_ship

    base = in_physical_ranges(SHIP, SHIP)
    assert base["kxx_over_beam"][0] == pytest.approx(9.1047 / 40.0, rel=1e-3) and not base["kxx_over_beam"][1]
    assert base["flare_factor"] == (1.0, True) and base["gm_change_m"] == (0.0, True)
    written = write_extended_ship(SHIP, "flare+bilge", {"flare_factor": 0.5, "bilge_fullness": 0.4},
                                  tmp_path / "form.json")
    assert written.hull == "form_offsets.csv" and (tmp_path / "form_offsets.csv").exists()
    ship, ref = load_ship(written.path), load_ship(SHIP)
    # the same displacement and GM; the bilge change moved the draught and KG
    assert ship.displacement_t == pytest.approx(ref.displacement_t, rel=2e-4)
    assert ship.gm_m == pytest.approx(ref.gm_m, abs=2e-3)
    assert ship.draft_m < ref.draft_m and ship.kg_m < ref.kg_m
    got = in_physical_ranges(written.path, SHIP)
    assert got["flare_factor"][0] == pytest.approx(0.5, abs=0.02) and got["flare_factor"][1]
    r0 = bilge_radius_m(ref.hull, ref.hull.waterline_height(ref.draft_m))
    assert got["bilge_radius_m"][0] < r0 and got["bilge_radius_m"][1]
    assert set(got) == set(PHYSICAL_RANGES)
