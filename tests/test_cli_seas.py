"""``rollkit simulate --sea`` and ``rollkit sea-state`` on the command line (issue 22 §2).

Expected values come from the sea's definition (the target Hs, the seed's reproducibility, the
spectrum file's own Hs) and from bounds probability must keep, not from the simulator's output.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from conftest import cli_status
import xarray as xr

from rollkit.cli import commands as cli

REPO = Path(__file__).resolve().parents[1]
SHIP = str(REPO / "data" / "c11" / "ship.json")


@pytest.fixture(scope="module")
def cache(c11_cli_cache):
    return c11_cli_cache


_main = cli_status


def _json(capsys, *argv: str) -> dict:
    status = _main(list(argv) + ["--json"])
    out, err = capsys.readouterr()
    assert status == 0, err
    return json.loads(out)


def test_simulate_sea_json_realised_hs_and_statistics(cache, capsys):
    r = _json(capsys, "simulate", "--ship", SHIP, "--sea", "jonswap", "--hs-m", "6", "--tp-s", "12",
              "--duration-s", "3600", "--seed", "3")
    assert r["rung"] == "gz" and "Grim" in r["rung_detail"]
    assert r["sea"]["hs_realised_m"] == pytest.approx(6.0, rel=0.06)      # an hour of a 6 m sea
    assert r["sea"]["components"] == 200 and r["sea"]["seed"] == 3
    assert 0 < r["roll_std_deg"] <= r["max_roll_deg"]
    assert set(r["exceedances"]) == {"25", "30", "40"}
    ev = [r["exceedances"][k]["events"] for k in ("25", "30", "40")]
    assert ev == sorted(ev, reverse=True)                                  # higher levels are rarer
    assert r["duration_s"] == 3600.0 and r["speed_kn"] == 0.0


def test_same_seed_same_record_other_seed_another(cache, capsys, tmp_path):
    paths = []
    for i, seed in enumerate(("5", "5", "6")):
        p = tmp_path / f"run{i}.csv"
        assert _main(["simulate", "--ship", SHIP, "--sea", "pierson-moskowitz", "--hs-m", "5", "--tp-s", "11",
                      "--duration-s", "600", "--seed", seed, "--out", str(p)]) == 0
        paths.append(p)
    capsys.readouterr()
    def table(p):
        rows = [ln for ln in p.read_text().splitlines() if not ln.startswith("#")][1:]   # after the header
        return np.array([[float(x) for x in ln.split(",")] for ln in rows])

    a, b, c = (table(p) for p in paths)
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-9)
    assert np.abs(a[:, 4] - c[:, 4]).max() > 0.1                          # the wave column differs
    header = [ln for ln in paths[0].read_text().splitlines() if ln.startswith("#")]
    assert any("sea_seed: 5" in ln for ln in header) and any("sea_spectrum: pierson-moskowitz" in ln for ln in header)


def test_spectrum_file_and_netcdf_output(cache, capsys, tmp_path):
    from rollkit.core.spectra import jonswap

    sp = jonswap(7.0, 12.5)
    w = np.linspace(0.2, 2.5, 400)
    f = tmp_path / "spec.csv"
    f.write_text("omega_rad_s,S_m2_s_rad\n" + "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(w, sp(w))))
    out = tmp_path / "run.nc"
    r = _json(capsys, "simulate", "--ship", SHIP, "--sea", str(f), "--duration-s", "1800", "--out", str(out))
    assert r["sea"]["spectrum"] == "file"
    assert r["sea"]["hs_components_m"] == pytest.approx(7.0, rel=0.03)
    ds = xr.open_dataset(out)
    for v in ds.data_vars:
        assert ds[v].attrs.get("units") and ds[v].attrs.get("long_name"), v
    assert ds.attrs["sea_spectrum"] == "file"
    ds.close()


@pytest.mark.parametrize("argv, match", [
    (["--hs-m", "6", "--tp-s", "12"], "give it with --sea"),
    (["--sea", "jonswap", "--hs-m", "6"], "needs Tp"),
    (["--sea", "jonswap", "--tp-s", "12"], "needs Hs"),
    (["--sea", "pierson-moskowitz", "--hs-m", "6", "--gamma", "2"], "--gamma"),
    (["--sea", "jonswap", "--hs-m", "6", "--tp-s", "12", "--radiation", "memory"], "--radiation memory"),
    (["--sea", "jonswap", "--hs-m", "6", "--tp-s", "12", "--heave0-m", "1"], "--heave0-m"),
    (["--sea", "jonswap", "--hs-m", "6", "--tp-s", "12", "--roll-damping", "blended"], "steady amplitude"),
    (["--sea", "jonswap", "--hs-m", "6", "--tp-s", "12", "--components", "3"], "--components"),
    (["--sea", "jonswap", "--hs-m", "-6", "--tp-s", "12"], "--hs-m"),
    (["--sea", "jonswap", "--hs-m", "6", "--tp-s", "12", "--wave-height-m", "4"], "--wave-height-m"),
    (["--sea", "jonswap", "--hs-m", "6", "--tp-s", "12", "--duration-s", "1e6"], "--duration-s"),
    (["--sea", "jonswap", "--hs-m", "6", "--tp-s", "12", "--out", "x.txt"], "--out"),
    (["--sea", "spectrum.dat"], "expected jonswap"),
    (["--sea", "missing.csv"], "missing.csv"),
    (["--sea", "jonswap", "--hs-m", "6", "--tp-s", "12", "--spreading-s", "0"], "--spreading-s"),
])
def test_bad_sea_flags_name_the_flag(cache, capsys, argv, match):
    status = _main(["simulate", "--ship", SHIP, *argv])
    _, err = capsys.readouterr()
    assert status != 0
    assert match in err


def test_sea_with_the_mathieu_rung_is_refused(capsys):
    status = _main(["simulate", "--model", "m.json", "--sea", "jonswap"])
    _, err = capsys.readouterr()
    assert status != 0 and "--ship" in err


def test_sea_state_probabilities_and_output(cache, capsys, tmp_path):
    out = tmp_path / "ss.nc"
    r = _json(capsys, "sea-state", "--ship", SHIP, "--hs-m", "10", "--tp-s", "12.5", "--realisations", "3",
              "--duration-s", "1800", "--roll-damping", "none", "--scheduler", "synchronous", "--out", str(out))
    p, lo, hi = (np.array(r[k]) for k in ("probability_per_hour", "probability_per_hour_lower",
                                            "probability_per_hour_upper"))
    assert np.all((0 <= lo) & (lo <= p) & (p <= hi) & (hi <= 1))
    assert np.all(np.diff(p) <= 1e-12)                        # beyond 40 deg no likelier than beyond 25 deg
    assert r["levels_deg"] == [25.0, 30.0, 40.0]
    assert r["exposure_h"] == pytest.approx(3 * (1800 - 300) / 3600, rel=0.01)
    ds = xr.open_dataset(out)
    assert ds.sizes["realisation"] == 3 and list(ds["seed"].values) == [1, 2, 3]
    for v in ds.data_vars:
        assert ds[v].attrs.get("units") and ds[v].attrs.get("long_name"), v
    assert "synthetic" in ds.attrs["data"]
    ds.close()


def test_sea_state_bad_flags(cache, capsys):
    for argv, match in ((["--realisations", "0"], "--realisations"), (["--settle-s", "5000"], "--settle-s"),
                        (["--out", "ss.csv"], "--out"), (["--scheduler", "bogus"], "--scheduler")):
        status = _main(["sea-state", "--ship", SHIP, "--hs-m", "6", "--tp-s", "12", "--duration-s", "1800", *argv])
        _, err = capsys.readouterr()
        assert status != 0 and match in err, (argv, err)


@pytest.mark.parametrize("rung", ["3dof", "6dof"])
def test_simulate_sea_on_the_hull_rungs(cache, capsys, rung, tmp_path):
    out = tmp_path / "hull.csv"
    r = _json(capsys, "simulate", "--ship", SHIP, "--sea", "jonswap", "--hs-m", "5", "--tp-s", "12",
              "--duration-s", "120", "--components", "60", "--rung", rung, "--out", str(out))
    assert r["rung"] == rung
    assert r["heave_std_m"] > 0 and r["pitch_std_deg"] > 0
    header = [ln for ln in out.read_text().splitlines() if not ln.startswith("#")][0].split(",")
    assert {"time_s", "heave_m", "roll_deg", "pitch_deg", "wave_m"} <= set(header)


def test_course_keeping_flag(cache, capsys, tmp_path):
    """Under way the 6dof rung holds its course by default (the autopilot); --no-course-keeping gives the
    bare hull, which warns that it lost it; the flags are refused on gz and on the Mathieu rung."""
    from rollkit.core.units import KNOT_M_S
    from rollkit.ship import load_ship

    cli._radiation_model(load_ship(SHIP), SHIP, 10 * KNOT_M_S)
    common = ["simulate", "--ship", SHIP, "--rung", "6dof", "--speed-kn", "10", "--duration-s", "300"]
    assert _main(common + ["--no-course-keeping", "--json"]) == 0
    out, err = capsys.readouterr()
    assert "lost its course" in err
    assert "course_keeping" not in [f["model"] for f in json.loads(out)["forces"]]
    assert json.loads(out)["course_lost"] is True
    for flags in ([], ["--course-keeping"]):
        out_csv = tmp_path / f"held{len(flags)}.csv"
        assert _main(common + flags + ["--out", str(out_csv), "--json"]) == 0
        out, err = capsys.readouterr()
        assert "lost its course" not in err
        assert json.loads(out)["forces"][-1]["model"] == "course_keeping" and json.loads(out)["course_lost"] is False
        rows = [ln for ln in out_csv.read_text().splitlines() if not ln.startswith("#")]
        yaw = [abs(float(r.split(",")[6])) for r in rows[1:]]
        assert max(yaw) < 1.0
    for argv, match in ((["simulate", "--ship", SHIP, "--rung", "gz", "--course-keeping"], "gz rung has no yaw"),
                        (["simulate", "--ship", SHIP, "--rung", "gz", "--no-course-keeping"], "gz rung has no yaw"),
                        (["simulate", "--ship", SHIP, "--sea", "jonswap", "--hs-m", "6", "--tp-s", "12",
                          "--no-course-keeping"], "gz rung has no yaw"),
                        (["simulate", "--model", "m.json", "--course-keeping"], "--course-keeping belongs"),
                        (["simulate", "--model", "m.json", "--no-course-keeping"], "--no-course-keeping belongs")):
        assert _main(argv) != 0
        assert match in capsys.readouterr()[1]
