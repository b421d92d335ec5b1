"""``rollkit simulate --damping-scale``: the viscous roll damping's moment (beyond radiation) times a factor.

Checked against dampings given another way: a coefficient file scaled by 2 is the file with
twice its coefficients; a scale of 0 is ``--roll-damping none``; Ikeda scaled by 1 is Ikeda.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from conftest import cli_status


REPO = Path(__file__).resolve().parents[1]
SHIP = str(REPO / "data" / "c11" / "ship.json")
WAVE = ["--wave-height-m", "6", "--wave-length-m", "262"]


@pytest.fixture(scope="module")
def cache(c11_cli_cache):
    return c11_cli_cache


_main = cli_status


def _json(capsys, *argv: str) -> dict:
    status = _main(list(argv) + ["--json", "--quiet"])
    out, err = capsys.readouterr()
    assert status == 0, err
    return json.loads(out)


@pytest.mark.parametrize("rung", ["gz", "3dof"])
def test_a_scaled_file_is_the_file_with_scaled_coefficients(cache, capsys, tmp_path, rung):
    one = tmp_path / "one.json"
    two = tmp_path / "two.json"
    # viscous damping beyond radiation (a file of the total would have the rung's radiation taken off
    # before the scale: the scale is on the viscous part)
    one.write_text(json.dumps({"nu": 0.004, "alpha": 0.03, "beta": 0.1, "includes_radiation": False}))
    two.write_text(json.dumps({"nu": 0.008, "alpha": 0.06, "beta": 0.2, "includes_radiation": False}))
    base = ["simulate", "--ship", SHIP, "--rung", rung, "--duration-s", "600", *WAVE]
    a = _json(capsys, *base, "--roll-damping", str(one), "--damping-scale", "2")
    b = _json(capsys, *base, "--roll-damping", str(two))
    assert a["damping_scale"] == 2.0 and b["damping_scale"] == 1.0
    assert a["max_roll_deg"] == pytest.approx(b["max_roll_deg"], rel=1e-9, abs=1e-9)
    c = _json(capsys, *base, "--roll-damping", str(one), "--damping-scale", "0")
    d = _json(capsys, *base, "--roll-damping", "none")
    assert c["max_roll_deg"] == pytest.approx(d["max_roll_deg"], rel=1e-9, abs=1e-9)
    assert c["max_roll_deg"] > a["max_roll_deg"]          # less damping rolls more (or as much)


def test_ikeda_scaled_by_one_and_the_sea_run(cache, capsys):
    base = ["simulate", "--ship", SHIP, "--rung", "gz", "--duration-s", "600", *WAVE, "--roll-damping", "ikeda"]
    a = _json(capsys, *base, "--damping-scale", "1")
    b = _json(capsys, *base)
    assert a["max_roll_deg"] == b["max_roll_deg"]
    sea = ["simulate", "--ship", SHIP, "--sea", "jonswap", "--hs-m", "8", "--tp-s", "11.5", "--duration-s", "1200",
           "--components", "60"]
    zero = _json(capsys, *sea, "--damping-scale", "0")
    none = _json(capsys, *sea, "--roll-damping", "none")
    assert zero["roll_std_deg"] == pytest.approx(none["roll_std_deg"], rel=1e-9)
    assert zero["damping_scale"] == 0.0


@pytest.mark.parametrize("extra, match", [
    (["--damping-scale", "-1"], "expected a finite factor >= 0"),
    (["--damping-scale", "nan"], "expected a finite factor >= 0"),
    (["--roll-damping", "none", "--damping-scale", "2"], "with --roll-damping none it does nothing"),
    (["--roll-damping", "blended", "--damping-scale", "2"], "blended damping iterates"),
    (["--sea", "jonswap", "--hs-m", "6", "--tp-s", "12", "--roll-damping", "none", "--damping-scale", "2"],
     "with --roll-damping none it does nothing"),
])
def test_bad_scales_are_refused(cache, capsys, extra, match):
    assert _main(["simulate", "--ship", SHIP, "--rung", "gz", "--duration-s", "60", *extra]) == 2
    assert match in capsys.readouterr()[1]
    assert _main(["simulate", "--model", "m.json", "--damping-scale", "2"]) == 2
    assert "--damping-scale belongs to the hull rungs" in capsys.readouterr()[1]


def test_scale_one_with_none_and_a_sea_with_a_file_without_omega(cache, capsys, tmp_path):
    """A scale of 1 changes nothing and is taken with any damping (loops over kinds need no special case);
    a coefficient file without ``omega`` holds at the natural roll frequency in an irregular sea as in
    regular waves (the same run as the file with that frequency written in)."""
    from rollkit.dynamics.ladder import response_frequency
    from rollkit.hydrodynamics.retardation import RadiationModel
    from rollkit.ship import load_ship

    base = ["simulate", "--ship", SHIP, "--rung", "gz", "--duration-s", "300", *WAVE, "--roll-damping", "none"]
    assert _json(capsys, *base, "--damping-scale", "1")["max_roll_deg"] == _json(capsys, *base)["max_roll_deg"]
    ship = load_ship(SHIP)
    omega = response_frequency(ship, RadiationModel.from_ship(ship, 0.0), None, 0.0)
    bare, given = tmp_path / "bare.json", tmp_path / "given.json"
    bare.write_text(json.dumps({"nu": 0.004, "beta": 0.1, "includes_radiation": False}))
    given.write_text(json.dumps({"nu": 0.004, "beta": 0.1, "includes_radiation": False, "omega": omega}))
    sea = ["simulate", "--ship", SHIP, "--sea", "jonswap", "--hs-m", "8", "--tp-s", "11.5", "--duration-s", "900",
           "--components", "40"]
    a = _json(capsys, *sea, "--roll-damping", str(bare))
    b = _json(capsys, *sea, "--roll-damping", str(given))
    assert a["roll_std_deg"] == pytest.approx(b["roll_std_deg"], rel=1e-9)


def test_sea_state_takes_a_scale(cache, capsys):
    """``sea-state --damping-scale 0`` is the sea state without viscous damping (``--roll-damping none``)."""
    base = ["sea-state", "--ship", SHIP, "--hs-m", "8", "--tp-s", "11.5", "--realisations", "2", "--duration-s", "900",
            "--components", "40", "--settle-s", "100", "--scheduler", "synchronous"]
    def run(*extra):
        assert _main(base + list(extra) + ["--json"]) == 0
        return json.loads(capsys.readouterr()[0])

    zero = run("--damping-scale", "0")
    none = run("--roll-damping", "none")
    assert zero["damping_scale"] == 0.0
    assert zero["largest_roll_deg"] == pytest.approx(none["largest_roll_deg"], rel=1e-9)
    assert zero["probability_per_hour"] == pytest.approx(none["probability_per_hour"], rel=1e-9, abs=1e-12)

