"""A run's force list as data (rollkit.dynamics.force_specs) and ``simulate --forces`` (issue 22 §1).

The expected values come from physics and the ship file, not from the simulator: a heeling moment
named in a force file heels the ship where Δ g GZ(φ) = M (GZ from the hydrostatics module, another
code path), and a user's roll spring read from a ``file.py:Class`` entry shortens the roll period
by √(1 + k / C44) with C44 = Δ g GM of the ship file.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from conftest import cli_status

from rollkit.dynamics import force_specs as fs
from rollkit.dynamics import forces as fm

REPO = Path(__file__).resolve().parents[1]
SHIP = str(REPO / "data" / "c11" / "ship.json")

USER_CLASS = '''
import numpy as np
from rollkit.dynamics.forces import ForceModel


class RollSpring(ForceModel):
    """A roll spring M_x = -k phi (a user's model: the simulator is not edited)."""

    name = "roll_spring"

    def __init__(self, k_nm_rad):
        self.k = float(k_nm_rad)

    def force(self, t, q, v, stage):
        out = np.zeros_like(q)
        out[:, 3] = -self.k * q[:, 3]
        return out

    def parameters(self):
        return {"k_nm_rad": self.k}


class NotAModel:
    pass
'''


@pytest.fixture(scope="module")
def cache(c11_cli_cache):
    return c11_cli_cache


_main = cli_status


def _write(path: Path, forces) -> str:
    path.write_text(json.dumps({"forces": forces}))
    return str(path)


def _roll_csv(path: Path) -> tuple[np.ndarray, np.ndarray]:
    lines = [ln for ln in path.read_text().splitlines() if not ln.startswith("#")]
    cols = lines[0].split(",")
    data = np.array([[float(x) for x in ln.split(",")] for ln in lines[1:]])
    return data[:, cols.index("time_s")], data[:, cols.index("roll_deg")]


def _period(t: np.ndarray, x: np.ndarray) -> float:
    """Mean period from the upward zero crossings (linear interpolation)."""
    i = np.flatnonzero((x[:-1] < 0) & (x[1:] >= 0))
    tc = t[i] - x[i] * (t[i + 1] - t[i]) / (x[i + 1] - x[i])
    return float(np.mean(np.diff(tc)))


def test_a_spec_round_trips_and_standard_takes_the_radiation_kind(tmp_path):
    (tmp_path / "tank.py").write_text(USER_CLASS)
    path = _write(tmp_path / "f.json", ["standard", {"model": "course_keeping", "period_s": 40},
                                        {"model": "constant_force", "vector": [0, 0, 0, 1e6, 0, 0], "ramp": True},
                                        {"model": "tank.py:RollSpring", "k_nm_rad": 3e8}])
    models = fs.read_forces(path, radiation="constant")
    assert [type(m) for m in models[:5]] == [type(m) for m in fm.standard_forces()]
    assert models[3].kind == "constant"
    assert models[5].period_s == 40.0 and models[6].ramp and models[7].k == 3e8
    spec = fs.force_spec(models)
    assert spec[3] == {"model": "radiation", "kind": "constant"}
    # a file's class is recorded by its absolute path, so the spec builds the same list anywhere
    assert spec[7] == {"model": f"{(tmp_path / 'tank.py').resolve()}:RollSpring", "k_nm_rad": 3e8}
    assert fs.force_spec(fs.forces_from_spec(spec)) == spec
    # an importable module's class by module:Class
    built = fs.forces_from_spec([{"model": "rollkit.dynamics.forces:CourseKeeping", "period_s": 25}])
    assert isinstance(built[0], fm.CourseKeeping) and built[0].period_s == 25


@pytest.mark.parametrize("content, match", [
    ("not json", "not a JSON force file"),
    ('{"models": []}', 'expected an object with a "forces" list'),
    ('{"forces": []}', "non-empty list"),
    ('{"forces": ["standard", "rudder"]}', r"forces\[1\]: unknown model 'rudder'; expected one of standard"),
    ('{"forces": [{"kind": "memory"}]}', r'forces\[0\]: expected a model name or an object with "model"'),
    ('{"forces": [{"model": "course_keeping", "period": 30}]}', r"forces\[0\] \(course_keeping\).*period_s"),
    ('{"forces": [{"model": "course_keeping", "period_s": -1}]}', "period_s > 0"),
    ('{"forces": [{"model": "constant_force", "vector": [1, 2]}]}', "6 finite components"),
    ('{"forces": ["standard", "radiation"]}', "at most one radiation model"),
    ('{"forces": [{"model": "tank.py:NotAModel"}]}', "expected a subclass of rollkit.dynamics.forces.ForceModel"),
    ('{"forces": [{"model": "missing.py:X"}]}', "no such Python file"),
    ('{"forces": [{"model": "no_such_module_xyz:X"}]}', "cannot import no_such_module_xyz"),
    ('{"forces": [{"model": "tank.py:RollSprung"}]}', "no 'RollSprung' in"),
    ('{"forces": ["standard", "hydrostatics+froude_krylov"]}', "2 HydrostaticFroudeKrylov models"),
    ('{"forces": ["standard", "viscous_roll_damping"]}', "2 RollDamping models"),
    ('{"forces": ["standard", "course_keeping", "course_keeping"]}', "2 CourseKeeping models"),
    ('{"forces": [{"model": "constant_force", "vector": [0, 0, 0, 1, 0, 0], "ramp": "false"}]}',
     "ramp must be true or false"),
    ('{"forces": [{"model": "constant_force", "vector": [0, 0, 0, 1, 0, 0], "name": 5}]}',
     "name must be a non-empty string"),
    ('{"forces": [{"model": "hydrostatics+froude_krylov", "n_basis": 2.7}]}', "n_basis must be an integer"),
    ('{"forces": ["standard"], "comment": "x"}', "unknown key 'comment'"),
])
def test_bad_force_files_name_the_file_entry_and_field(tmp_path, content, match):
    (tmp_path / "tank.py").write_text(USER_CLASS)
    path = tmp_path / "bad.json"
    path.write_text(content)
    with pytest.raises(fs.ForceFileError, match=match) as err:
        fs.read_forces(path)
    assert str(path) in str(err.value)
    with pytest.raises(fs.ForceFileError, match="no such force file"):
        fs.read_forces(tmp_path / "absent.json")


def test_a_heeling_moment_in_a_force_file_heels_the_ship_to_the_gz_balance(cache, capsys, tmp_path):
    """``simulate --forces`` with a constant moment: the run settles where Δ g GZ(φ) = |M| (GZ from
    :func:`rollkit.hydrostatics.static.gz_in_waves`), and the JSON and CSV record the list."""
    from rollkit.hydrostatics.static import gz_in_waves
    from rollkit.ship import load_ship

    ship = load_ship(SHIP)
    wg = float(ship.mass_kg) * float(ship.g_m_s2)
    m_x = -wg * float(ship.gm_m) * math.radians(1.5)
    heel = np.radians(np.linspace(0.2, 3.0, 15))
    gz = gz_in_waves(ship, heel_rad=heel, crest_x_m=[0.0])["gz"].values.ravel()
    expected_deg = math.degrees(float(np.interp(abs(m_x) / wg, gz, heel)))
    path = _write(tmp_path / "wind.json", ["standard", {"model": "constant_force", "vector": [0, 0, 0, m_x, 0, 0],
                                                        "name": "wind_heel"}])
    out = tmp_path / "run.csv"
    assert _main(["simulate", "--ship", SHIP, "--rung", "3dof", "--forces", path, "--roll0-deg", "0",
                  "--duration-s", "600", "--out", str(out), "--json", "--quiet"]) == 0
    result = json.loads(capsys.readouterr()[0])
    assert [f["model"] for f in result["forces"]][-1] == "constant_force"
    assert result["forces"][-1]["vector"][3] == pytest.approx(m_x)
    t, roll = _roll_csv(out)
    assert float(np.mean(roll[t > 400.0])) == pytest.approx(-expected_deg, rel=0.03)
    header = {ln.split(":", 1)[0].lstrip("# "): ln.split(":", 1)[1].strip()
              for ln in out.read_text().splitlines() if ln.startswith("#") and ":" in ln}
    assert json.loads(header["forces"])[-1]["name"] == "wind_heel"


def test_a_users_class_from_a_file_changes_the_period_as_its_stiffness_says(cache, capsys, tmp_path):
    """A roll spring k = C44 (= Δ g GM of the ship file) read as ``tank.py:RollSpring``: the
    free roll period falls by √2 against the same run without it."""
    from rollkit.ship import load_ship

    ship = load_ship(SHIP)
    c44 = float(ship.mass_kg) * float(ship.g_m_s2) * float(ship.gm_m)
    (tmp_path / "tank.py").write_text(USER_CLASS)
    path = _write(tmp_path / "spring.json", ["standard", {"model": "tank.py:RollSpring", "k_nm_rad": c44}])
    periods = []
    for extra, name in (([], "plain.csv"), (["--forces", path], "spring.csv")):
        out = tmp_path / name
        assert _main(["simulate", "--ship", SHIP, "--rung", "3dof", "--roll-damping", "none", "--duration-s", "240",
                      "--out", str(out), "--quiet"] + extra) == 0
        capsys.readouterr()
        periods.append(_period(*_roll_csv(out)))
    assert periods[1] / periods[0] == pytest.approx(1 / math.sqrt(2.0), rel=0.03)


def test_force_flags_refused_where_they_mean_nothing(cache, capsys, tmp_path):
    std = _write(tmp_path / "std.json", ["standard"])
    bare = _write(tmp_path / "bare.json", ["hydrostatics+froude_krylov", "radiation"])
    norad = _write(tmp_path / "norad.json", ["hydrostatics+froude_krylov", "viscous_roll_damping"])
    memory = _write(tmp_path / "memory.json", ["hydrostatics+froude_krylov", "viscous_roll_damping",
                                              {"model": "radiation", "kind": "memory"}])
    base = ["simulate", "--ship", SHIP, "--duration-s", "30", "--quiet"]
    cases = [
        (base + ["--rung", "gz", "--forces", std], "--forces: the gz rung"),
        (base + ["--sea", "jonswap", "--hs-m", "4", "--tp-s", "12", "--forces", std], "--forces: the gz rung"),
        (base + ["--rung", "6dof", "--forces", std, "--course-keeping"], "the file names the force list"),
        (base + ["--rung", "6dof", "--forces", std, "--no-course-keeping"], "--no-course-keeping: with --forces"),
        (base + ["--rung", "3dof", "--forces", memory, "--radiation", "constant"], "has a memory radiation model"),
        (base + ["--rung", "3dof", "--forces", norad, "--radiation", "memory"], "has no radiation model"),
        (base + ["--rung", "3dof", "--forces", bare], "no viscous roll damping model"),   # default damping ikeda
        (base + ["--rung", "3dof", "--forces", str(tmp_path / "absent.json")], "no such force file"),
        (["simulate", "--model", "m.json", "--forces", std], "--forces belongs to the hull rungs"),
    ]
    for argv, match in cases:
        assert _main(argv) == 2, argv
        assert match in capsys.readouterr()[1], argv
    # "standard" takes --radiation; a list without viscous damping runs with --roll-damping none; a sea run
    # on 3dof takes a force file
    assert _main(base + ["--rung", "3dof", "--forces", std, "--radiation", "constant", "--json"]) == 0
    assert json.loads(capsys.readouterr()[0])["forces"][3] == {"model": "radiation", "kind": "constant"}
    assert _main(base + ["--rung", "3dof", "--forces", bare, "--roll-damping", "none", "--json"]) == 0
    assert [f["model"] for f in json.loads(capsys.readouterr()[0])["forces"]] == ["hydrostatics+froude_krylov",
                                                                                  "radiation"]
    assert _main(["simulate", "--ship", SHIP, "--sea", "jonswap", "--hs-m", "4", "--tp-s", "12", "--rung", "3dof",
                  "--components", "20", "--duration-s", "60", "--forces", std, "--json"]) == 0
    assert [f["model"] for f in json.loads(capsys.readouterr()[0])["forces"]][:2] == ["hydrostatics+froude_krylov",
                                                                                      "diffraction"]


def test_a_users_class_is_checked_and_recorded(tmp_path):
    """A user's force of the wrong shape is refused naming the model; a class with parameters but no
    parameters() warns when its list is recorded (the record would not rebuild the run)."""
    import warnings

    from rollkit import RollkitWarning
    from rollkit.dynamics.hull import HullSimulator
    from rollkit.hydrodynamics.retardation import RadiationModel
    from rollkit.ship import load_ship

    class Flat(fm.ForceModel):
        name = "flat"

        def force(self, t, q, v, stage):
            return np.zeros((q.shape[0], 3))

    class Quiet(fm.ForceModel):
        def __init__(self, k=1.0):
            self.k = k

    ship = load_ship(SHIP)
    sim = HullSimulator(ship, "3dof", radiation_model=RadiationModel.from_ship(ship, 0.0),
                        forces=fm.standard_forces() + [Flat()])
    with pytest.raises(ValueError, match=r"force model .*Flat.*returned shape \(1, 3\), expected \(1, 6\)"):
        sim.simulate(None, duration_s=5.0)

    class Broken(fm.ForceModel):
        def force(self, t, q, v, stage):
            return np.full(q.shape, np.nan)

    sim = HullSimulator(ship, "3dof", radiation_model=sim.rad, forces=fm.standard_forces() + [Broken()])
    with pytest.raises(ValueError, match=r"force model .*Broken.*non-finite values from a finite state"):
        sim.simulate(None, duration_s=5.0)
    with pytest.warns(RollkitWarning, match="defines no parameters"):
        fs.force_spec([Quiet(k=3.0)])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fs.force_spec(fm.standard_forces() + [Flat()])       # no parameters to lose: no warning


def test_netcdf_and_json_record_the_list_and_the_lost_course(cache, capsys, tmp_path):
    import xarray as xr

    path = _write(tmp_path / "f.json", ["standard", {"model": "constant_force", "vector": [0, 0, 0, -1e7, 0, 0],
                                                     "ramp": True, "name": "wind_heel"}])
    out = tmp_path / "run.nc"
    assert _main(["simulate", "--ship", SHIP, "--rung", "3dof", "--forces", path, "--duration-s", "30",
                  "--out", str(out), "--json", "--quiet"]) == 0
    result = json.loads(capsys.readouterr()[0])
    assert result["course_lost"] is False
    with xr.open_dataset(out) as ds:
        recorded = json.loads(ds.attrs["forces"])
    assert recorded == result["forces"] and recorded[-1]["name"] == "wind_heel"
    assert fs.force_spec(fs.forces_from_spec(recorded)) == recorded
    assert _main(["simulate", "--ship", SHIP, "--rung", "3dof", "--course-keeping", "--duration-s", "30"]) == 2
    assert "the 3dof rung has no yaw" in capsys.readouterr()[1]

