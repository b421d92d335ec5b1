"""Notebook hygiene, papermill smoke runs, and the report builder."""

from __future__ import annotations

import ast
import importlib.util
import sys
from pathlib import Path

import nbformat
import papermill as pm
import pytest

REPO = Path(__file__).resolve().parent.parent
NOTEBOOKS_DIR = REPO / "notebooks"
NOTEBOOKS = sorted(NOTEBOOKS_DIR.glob("*.ipynb"))
NUMBERED = sorted(NOTEBOOKS_DIR.glob("[0-9][0-9]_*.ipynb"))

# Small, fast parameters per numbered notebook for the smoke runs (filled in by the authors).
# A notebook not listed runs with {"smoke": True} if it has a `smoke` parameter, else as is.
SMOKE_PARAMETERS: dict[str, dict[str, object]] = {
    "00_explore.ipynb": {"duration_s": 300.0, "amplitude_map": False, "interactive": False},
    "01_decay_tests.ipynb": {
        "records_0kn": ["../data/c11/decay/c11_0kn_run1.csv", "../data/c11/decay/c11_0kn_run3.csv"],
        "interactive": False,
    },
    "02_ikeda_damping.ipynb": {"blend": False, "amplitude_step_deg": 1.0, "og_d_points": 8},
    "03_hull_and_restoring.ipynb": {"run_bem": False, "n_omega": 8, "n_times": 25, "heel_step_deg": 5.0,
                                    "wave_heel_step_deg": 10.0, "lambda_over_lpp": [0.8, 1.4],
                                    "wave_heights_m": [8.0]},
    "04_parametric_rolling_table2.ipynb": {"duration_s": 30.0, "tests": [309, 310, 312],
                                           "models": ["ikeda", "blended", "decay"], "blend_iterations": 1,
                                           "rungs": ["gz", "6dof"], "rung_model": "decay", "scales": [0.5, 1.0, 2.0],
                                           "radiation_omega_points": 16, "gz_heel_step_deg": 5.0, "gz_n_crest": 8,
                                           "decay_radiation": "strip", "sensitivity_variants": ["base", "damping x1.3"],
                                           "sensitivity_duration_s": 60.0, "sensitivity_workers": 1,
                                           "t44_duration_s": 60.0, "inference_duration_s": 60.0},
    "05_damping_contribution.ipynb": {"damping_models": ["decay", "none"], "lambda_over_lpp": "0.8,1.2",
                                      "wave_height_m": "6", "speed_kn": "0,10", "polar_speed_kn": "5",
                                      "polar_heading_deg": "0,180", "duration_s": 300.0, "compare_6dof": True,
                                      "compare_lambda_over_lpp": "1.0", "compare_duration_s": 30.0,
                                      "scheduler_address": "synchronous"},
    "06_diagnose_and_extend.ipynb": {"duration_s": 1500.0, "trace_runs": [2]},
    "07_hull_diagnosis.ipynb": {"example_tests": [309, 313], "example_duration_s": 400.0,
                                "candidates": ["kg", "gz_shape"], "radiation_omega_points": 16,
                                "table2_duration_s": 300.0, "gz_heel_step_deg": 2.0, "gz_n_crest": 16},
    "08_irregular_seas.ipynb": {"hs_m": [6.0, 10.0], "tp_s": [12.0], "realisations": 2, "duration_s": 600.0,
                                "settle_s": 100.0, "components": 100, "trace_duration_s": 600.0, "pdf_realisations": 2,
                                "polar_speeds_kn": [0.0, 10.0], "polar_headings_deg": [0.0, 180.0],
                                "polar_realisations": 1, "compare_rungs": ["gz", "3dof-grim", "3dof"],
                                "compare_realisations": 1, "compare_duration_s": 120.0},
}
SMOKE_TIMEOUT = 600  # per cell [s]
#: what a smoke run must show beyond one figure and the headline: (figures at least, texts in the outputs)
SMOKE_EXPECTS: dict[str, tuple[int, tuple[str, ...]]] = {
    "04_parametric_rolling_table2.ipynb": (7, ("MAE", "LOO", "against the compared branches", "held-out MAE",
                                              "the paper's question on the")),  # Figs. 3-5, rungs, branches, 8c
    "05_damping_contribution.ipynb": (5, ()),                     # maps, difference, speed maps, polar
    "07_hull_diagnosis.ipynb": (4, ("answer", "Table 2 (measured amplitudes)", "false positives")),
    "08_irregular_seas.ipynb": (10, ("realised Hm0", "max P(>25 deg)/h", "median largest roll", "roll std 3dof / gz",
                                "dynamics (3dof-grim / gz)")),  # spectrum, trace, 6 maps, PDF, polar
}


def _load_build_reports():
    """Import scripts/build_reports.py as a module."""
    spec = importlib.util.spec_from_file_location("build_reports", REPO / "scripts" / "build_reports.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


build_reports = _load_build_reports()


def _params(paths: list[Path]) -> list:
    """Parametrise over notebooks, or one clear skip when there are none yet."""
    if paths:
        return [pytest.param(p, id=p.name) for p in paths]
    return [pytest.param(None, marks=pytest.mark.skip(reason=f"no notebooks in {NOTEBOOKS_DIR} yet"))]


def _parameter_cells(nb: nbformat.NotebookNode) -> list[nbformat.NotebookNode]:
    return [c for c in nb.cells if c.cell_type == "code" and "parameters" in c.metadata.get("tags", [])]


def _targets(stmt: ast.stmt) -> list[ast.expr]:
    """Assignment targets of ``stmt``; empty when it is not an assignment with a value."""
    if isinstance(stmt, ast.Assign):
        return stmt.targets
    if isinstance(stmt, ast.AnnAssign) and stmt.value is not None:
        return [stmt.target]
    return []


def _parameter_names(nb: nbformat.NotebookNode) -> set[str]:
    """Names assigned in the notebook's parameters cell(s)."""
    stmts = [stmt for cell in _parameter_cells(nb) for stmt in ast.parse(cell.source).body]
    return {t.id for stmt in stmts for t in _targets(stmt) if isinstance(t, ast.Name)}


def _is_literal_assignment(stmt: ast.stmt) -> bool:
    """``name = <literal>`` or ``name: type = <literal>``."""
    targets = _targets(stmt)
    if not targets or not all(isinstance(t, ast.Name) for t in targets):
        return False
    try:
        ast.literal_eval(stmt.value)
    except (ValueError, TypeError, SyntaxError):
        return False
    return True


@pytest.mark.parametrize("path", _params(NOTEBOOKS))
def test_committed_without_outputs(path: Path) -> None:
    nb = nbformat.read(path, as_version=4)
    dirty = [i for i, c in enumerate(nb.cells) if c.cell_type == "code" and (c.outputs or c.execution_count)]
    assert not dirty, f"{path.name}: cells {dirty} have outputs or execution counts; run `make strip`"


@pytest.mark.parametrize("path", _params(NOTEBOOKS))
def test_parameters_cell_is_literal(path: Path) -> None:
    nb = nbformat.read(path, as_version=4)
    cells = _parameter_cells(nb)
    assert len(cells) == 1, f"{path.name}: {len(cells)} cells tagged 'parameters', expected exactly 1"
    bad = [stmt.lineno for stmt in ast.parse(cells[0].source).body if not _is_literal_assignment(stmt)]
    assert not bad, f"{path.name}: parameters cell lines {bad} are not `name = <literal>` assignments"


@pytest.mark.parametrize("path", _params(NOTEBOOKS))
def test_kernelspec_is_python3(path: Path) -> None:
    name = nbformat.read(path, as_version=4).metadata.get("kernelspec", {}).get("name")
    assert name == "python3", f"{path.name}: kernelspec name is {name!r}, expected 'python3'"


@pytest.mark.slow
@pytest.mark.notebook
@pytest.mark.parametrize("path", _params(NUMBERED))
def test_notebook_smoke_run(path: Path, tmp_path: Path) -> None:
    nb = nbformat.read(path, as_version=4)
    parameters = SMOKE_PARAMETERS.get(path.name, {"smoke": True} if "smoke" in _parameter_names(nb) else {})
    executed = tmp_path / path.name
    with build_reports.kernel_environment():
        pm.execute_notebook(
            path, executed, parameters=parameters, kernel_name="python3", cwd=NOTEBOOKS_DIR,
            progress_bar=False, execution_timeout=SMOKE_TIMEOUT,
        )
    outputs = [o for c in nbformat.read(executed, as_version=4).cells if c.cell_type == "code" for o in c.outputs]
    assert any("image/png" in o.get("data", {}) for o in outputs), f"{path.name} produced no figure"
    assert not any(o.get("output_type") == "error" for o in outputs), path.name
    n_fig, texts = SMOKE_EXPECTS.get(path.name, (1, ()))
    assert sum("image/png" in o.get("data", {}) for o in outputs) >= n_fig, path.name
    text = "".join(o.get("text", "") + str(o.get("data", {}).get("text/plain", "")) for o in outputs)
    assert all(t in text for t in texts), (path.name, [t for t in texts if t not in text])
    headline = build_reports.headline_numbers(nbformat.read(executed, as_version=4))
    assert headline, f"{path.name}: no headline numbers (a cell tagged 'headline', see reports/README.md)"
    assert all(isinstance(k, str) and isinstance(v, (int, float, str)) for k, v in headline), headline


def _write_notebook(path: Path, code: str) -> Path:
    """A tiny numbered notebook: a titled markdown cell, parameters ``x = 1``, then ``code``."""
    parameters = nbformat.v4.new_code_cell("x = 1", metadata={"tags": ["parameters"]})
    nb = nbformat.v4.new_notebook(
        cells=[
            nbformat.v4.new_markdown_cell("# 99 — Tiny\n\nA one-line summary."),
            parameters,
            nbformat.v4.new_code_cell(code),
        ],
        metadata={"kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}},
    )
    path.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, path)
    return path


@pytest.mark.slow
@pytest.mark.notebook
def test_build_reports_is_atomic(tmp_path: Path) -> None:
    tiny = _write_notebook(
        tmp_path / "nb" / "99_tiny.ipynb",
        "import matplotlib.pyplot as plt\nprint(x)\nplt.plot([0, 1], [0, x])\nplt.show()",
    )
    reports = tmp_path / "reports"

    written = build_reports.build_reports([tiny], reports_dir=reports, timeout=120)

    assert {p.name for p in written} == {"99_tiny.ipynb", "99_tiny.html", "index.html"}
    index = (reports / "index.html").read_text(encoding="utf-8")
    assert "A one-line summary." in index and 'href="99_tiny.html"' in index
    assert "data:image/png;base64," in (reports / "99_tiny.html").read_text(encoding="utf-8")
    assert not list(tmp_path.glob("reports.tmp-*")), "temporary folder left behind after success"

    before = {p.name: p.read_bytes() for p in reports.iterdir()}
    boom = _write_notebook(tmp_path / "nb" / "99_zboom.ipynb", 'raise RuntimeError("boom")')
    with pytest.raises(build_reports.ReportBuildError, match=r"99_zboom\.ipynb failed: RuntimeError: boom"):
        build_reports.build_reports([tiny, boom], reports_dir=reports, timeout=120)
    assert {p.name: p.read_bytes() for p in reports.iterdir()} == before
    assert list(tmp_path.glob("reports.tmp-*/99_zboom.ipynb")), "failing notebook not kept for inspection"


@pytest.mark.parametrize("path", _params(NOTEBOOKS))
def test_every_parameter_is_inspectable_by_papermill(path: Path) -> None:
    """papermill sees every name of the parameters cell with its default (a line it cannot parse,
    e.g. a second ``=`` in a trailing comment, drops that name: it would warn "Passed unknown
    parameter" and run with the default)."""
    nb = nbformat.read(path, as_version=4)
    (cell,) = _parameter_cells(nb)
    defaults = {t.id: ast.literal_eval(stmt.value) for stmt in ast.parse(cell.source).body for t in _targets(stmt)}
    inspected = pm.inspect_notebook(str(path))
    assert list(inspected) == list(defaults), f"{path.name}: papermill misses {set(defaults) - set(inspected)}"
    for name, value in defaults.items():
        assert ast.literal_eval(inspected[name]["default"]) == value, f"{path.name}: default of {name}"


def _run_build_reports(*args: str) -> "subprocess.CompletedProcess[str]":
    import subprocess

    return subprocess.run([sys.executable, str(REPO / "scripts" / "build_reports.py"), *args],
                          capture_output=True, text=True, timeout=600, cwd=REPO)


def test_build_reports_rejects_an_unknown_parameter_before_running(tmp_path: Path) -> None:
    reports = tmp_path / "reports"
    done = _run_build_reports("01_decay_tests.ipynb", "-p", "cutof_hz", "0.2", "--reports-dir", str(reports))
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1, done.stderr
    assert "01_decay_tests.ipynb" in lines[0] and "'cutof_hz'" in lines[0], lines[0]
    assert "known:" in lines[0] and "cutoff_hz" in lines[0], lines[0]  # and says what would work
    assert "Traceback" not in done.stderr and not done.stdout.strip(), done.stdout  # nothing ran
    assert not reports.exists() and not list(tmp_path.iterdir()), "something was written"
    # the same check for every notebook of a build, before the first runs: 03 declares no cutoff_hz
    with pytest.raises(build_reports.UnknownParameterError, match=r"^03_hull_and_restoring\.ipynb: .*'cutoff_hz'"):
        build_reports.build_reports([NOTEBOOKS_DIR / "01_decay_tests.ipynb", NOTEBOOKS_DIR / "03_hull_and_restoring.ipynb"],
                                    {"cutoff_hz": 0.2}, reports_dir=reports)
    assert not reports.exists() and not list(tmp_path.iterdir()), "something was written"


def test_build_reports_accepts_declared_parameters(tmp_path: Path) -> None:
    # the README's example: papermill used to drop cutoff_hz from 01's parameters
    build_reports.check_parameters([NOTEBOOKS_DIR / "01_decay_tests.ipynb"], {"cutoff_hz": 0.2})
    build_reports.check_parameters([NOTEBOOKS_DIR / "02_ikeda_damping.ipynb"],
                                   {"t44_s": 22.0, "blend_wave_amplitude_m": 2.0, "blend_encounter_period_s": 12.0})
    with pytest.raises(build_reports.UnknownParameterError, match=r"02_ikeda_damping\.ipynb.*'t44'"):
        build_reports.check_parameters([NOTEBOOKS_DIR / "02_ikeda_damping.ipynb"], {"t44": 22.0})


@pytest.mark.slow
@pytest.mark.notebook
def test_build_reports_command_line_passes_a_known_parameter(tmp_path: Path) -> None:
    tiny = _write_notebook(tmp_path / "nb" / "99_tiny.ipynb", 'print(f"x is {x!r}")')
    reports = tmp_path / "reports"
    done = _run_build_reports(str(tiny), "-p", "x", "0.25", "--reports-dir", str(reports))
    assert done.returncode == 0, done.stderr
    executed = nbformat.read(reports / "99_tiny.ipynb", as_version=4)
    assert "x is 0.25" in "".join(o.get("text", "") for c in executed.cells if c.cell_type == "code" for o in c.outputs)
    assert "Passed unknown parameter" not in done.stderr + done.stdout
