"""Execute the numbered notebooks with papermill and write HTML reports.

Usage::

    python scripts/build_reports.py                      # every notebooks/NN_*.ipynb
    python scripts/build_reports.py 01_decay_tests.ipynb -p cutoff_hz 0.2

A parameter name the notebook's parameters cell does not declare is an error (exit status 2,
one line on stderr naming the notebook, the parameter and the known ones), checked for every
notebook before any runs: papermill itself would only warn and build with the default.

Everything is written to a temporary folder next to ``reports/`` first; only when every
notebook has run does each file move into ``reports/``. On a failure ``reports/`` is left
untouched and the failing executed notebook is kept in the temporary folder for inspection.
"""

from __future__ import annotations

import argparse
import ast
import base64
import html
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from datetime import datetime, timezone
from pathlib import Path

import jinja2
import nbformat
import papermill as pm
from nbconvert import HTMLExporter

import rollkit

REPO = Path(__file__).resolve().parent.parent
NOTEBOOKS_DIR = REPO / "notebooks"
REPORTS_DIR = REPO / "reports"
NOTEBOOK_PATTERN = "[0-9][0-9]_*.ipynb"
KERNEL = "python3"


class ReportBuildError(RuntimeError):
    """A notebook failed to execute or convert; ``reports/`` was left untouched."""


class BuildInputError(ValueError):
    """Bad command-line input (no such notebook, unknown parameter); nothing was run."""


class UnknownParameterError(BuildInputError):
    """A parameter given to a notebook whose parameters cell does not declare it."""


def declared_parameters(notebook: Path) -> list[str]:
    """Names papermill finds in a notebook's ``parameters`` cell, in order."""
    return list(pm.inspect_notebook(str(notebook)))


def check_parameters(notebooks: Sequence[Path], parameters: Mapping[str, object]) -> None:
    """Raise :class:`UnknownParameterError` for the first notebook missing a given parameter.

    Parameters
    ----------
    notebooks
        The notebooks every parameter is given to.
    parameters
        The parameters.

    Raises
    ------
    UnknownParameterError
        One line: the notebook, the unknown name(s) and the names it declares.
    """
    for notebook in notebooks:
        known = declared_parameters(notebook)
        unknown = [name for name in parameters if name not in known]
        if unknown:
            names = ", ".join(repr(name) for name in unknown)
            raise UnknownParameterError(
                f"{Path(notebook).name}: unknown parameter{'s' if len(unknown) > 1 else ''} {names}"
                f" (known: {', '.join(known) if known else 'none'})"
            )


def default_reference_dir() -> Path:
    """Return the reference-data folder: ``$ROLLKIT_REFERENCE_DIR`` or ``../shared/reference``.

    Returns
    -------
    Path
        Absolute path (it need not exist).
    """
    return Path(os.environ.get("ROLLKIT_REFERENCE_DIR", REPO / ".." / "shared" / "reference")).resolve()


@contextmanager
def kernel_environment() -> Iterator[None]:
    """Set up the environment the notebook kernels inherit, restoring it on exit.

    ``ROLLKIT_REFERENCE_DIR`` is set to :func:`default_reference_dir`: the default when unset,
    and made absolute either way, since kernels run in the notebook's folder.
    ``MPLBACKEND`` is removed so that ipykernel picks its inline backend: an inherited
    non-interactive backend (``make test`` exports ``Agg``) would silently drop every figure.
    """
    saved = {key: os.environ.get(key) for key in ("ROLLKIT_REFERENCE_DIR", "MPLBACKEND")}
    os.environ["ROLLKIT_REFERENCE_DIR"] = str(default_reference_dir())
    os.environ.pop("MPLBACKEND", None)
    try:
        yield
    finally:
        for key, value in saved.items():
            if value is None:
                os.environ.pop(key, None)
            else:
                os.environ[key] = value


def notebook_summary(nb: nbformat.NotebookNode, fallback_title: str) -> tuple[str, str]:
    """Return ``(title, summary)`` from a notebook's first markdown cell.

    Parameters
    ----------
    nb
        The notebook.
    fallback_title
        Title used when the first markdown cell has no heading (or there is none).

    Returns
    -------
    tuple of str
        The text of its first heading line, and its first non-heading, non-empty line
        (empty when there is none).
    """
    markdown = next((c for c in nb.cells if c.cell_type == "markdown"), None)
    lines = [line.strip() for line in (markdown.source.splitlines() if markdown else [])]
    headings = [line.lstrip("#").strip() for line in lines if line.startswith("#")]
    text = [line for line in lines if line and not line.startswith("#")]
    return (headings[0] if headings else fallback_title), (text[0] if text else "")


def _failure_reason(error: Exception) -> str:
    """One line saying why a notebook failed."""
    if isinstance(error, pm.PapermillExecutionError):
        message = ": ".join(filter(None, [error.ename, *error.evalue.splitlines()[:1]]))
        return f"{message} (cell In [{error.exec_count}])"
    lines = str(error).strip().splitlines()
    return f"{type(error).__name__}: {lines[0] if lines else ''}"


HEADLINE_TAG = "headline"
WIDGET_MIME = "application/vnd.jupyter.widget-view+json"

# The lab template loads require.js, MathJax and (when a diagram is present) mermaid from a CDN,
# and the ipywidgets HTML manager from unpkg when the notebook carries widget state: a report
# must render offline, so these blocks are emptied (the notebooks use no TeX math or diagrams).
REPORT_TEMPLATE = """{%- extends 'lab/index.html.j2' -%}
{%- block html_head_js_requirejs -%}{%- endblock html_head_js_requirejs -%}
{%- block html_head_js_mathjax -%}{%- endblock html_head_js_mathjax -%}
{%- block html_head_js_mermaidjs -%}{%- endblock html_head_js_mermaidjs -%}
{%- block jupyter_widgets -%}{%- endblock jupyter_widgets -%}
"""

_EXTERNAL = re.compile(
    r"<(?:script|link|img|iframe)\b[^>]*?\b(?:src|href)\s*=\s*[\"']?\s*(?:https?:)?//[^\"'\s>]+", re.IGNORECASE
)


def external_resources(page: str) -> list[str]:
    """Tags of an HTML page that load a resource from another host (script, link, img, iframe)."""
    return [m.group(0) for m in _EXTERNAL.finditer(page)]


def report_exporter() -> HTMLExporter:
    """nbconvert's lab HTML exporter, images embedded, with nothing loaded from a CDN."""
    return HTMLExporter(
        embed_images=True,
        extra_loaders=[jinja2.DictLoader({"rollkit_report.html.j2": REPORT_TEMPLATE})],
        template_file="rollkit_report.html.j2",
    )


def static_notebook(nb: nbformat.NotebookNode) -> nbformat.NotebookNode:
    """A copy without widget state or widget views (their text fallback kept) for a static page."""
    nb = nbformat.from_dict(json.loads(json.dumps(nb)))
    nb.metadata.pop("widgets", None)
    for cell in nb.cells:
        for output in cell.get("outputs", []):
            output.get("data", {}).pop(WIDGET_MIME, None)
    return nb


def _live_note(notebook_name: str, has_interactive: bool) -> str:
    """The banner at the top of each report: static page, how to get the live notebook."""
    widgets = (" Its widgets are drawn here in their default state only: set <code>interactive = True</code>"
               " in the parameters cell to get them." if has_interactive else "")
    return (
        '<div class="rollkit-static-note" style="margin:0.8em auto;max-width:1100px;padding:0.6em 1em;'
        'border:1px solid #c9d3df;border-radius:6px;background:#f4f7fb;font:14px/1.45 system-ui,sans-serif">'
        f'<a href="index.html">&larr; all reports</a> &middot; This is a static report of an executed notebook.'
        f"{widgets} For the live version open it in JupyterLab: "
        f"<code>.venv/bin/jupyter lab notebooks/{html.escape(notebook_name)}</code> and run all cells.</div>"
    )


def render_report(nb: nbformat.NotebookNode, title: str, path: Path, notebook_name: str,
                  has_interactive: bool) -> str:
    """HTML of an executed notebook: static, self-contained, with the live-version banner."""
    resources = {"metadata": {"name": title, "path": str(path)}}
    body, _ = report_exporter().from_notebook_node(static_notebook(nb), resources=resources)
    note = _live_note(notebook_name, has_interactive)
    body, n = re.subn(r"(<body\b[^>]*>)", lambda m: m.group(1) + "\n" + note, body, count=1)
    if not n:
        body = note + body
    remote = external_resources(body)
    if remote:
        raise ReportBuildError(f"{notebook_name}: the HTML still loads remote resources: {remote[:3]}")
    return body


def _run_notebook(
    notebook: Path, out_dir: Path, parameters: Mapping[str, object], timeout: int
) -> list[Path]:
    """Execute one notebook into ``out_dir`` and convert it; return the files written."""
    executed = out_dir / notebook.name
    # a static report cannot use widgets: a notebook with an `interactive` parameter draws its
    # default state only (building ipywidgets in a headless kernel has hung nbclient here)
    declared = declared_parameters(notebook)
    parameters = {**({"interactive": False} if "interactive" in declared else {}), **parameters}
    try:
        pm.execute_notebook(
            notebook,
            executed,
            parameters=dict(parameters),
            kernel_name=KERNEL,
            cwd=notebook.parent,
            progress_bar=False,
            execution_timeout=timeout,
        )
        nb = nbformat.read(executed, as_version=4)
        title, _ = notebook_summary(nb, notebook.stem)
        body = render_report(nb, title, notebook.parent, notebook.name, "interactive" in declared)
    except Exception as error:
        raise ReportBuildError(
            f"{notebook.name} failed: {_failure_reason(error)}\n"
            f"  executed notebook kept for inspection: {executed}"
        ) from error
    page = executed.with_suffix(".html")
    page.write_text(body, encoding="utf-8")
    return [executed, page]


def first_figure_png(nb: nbformat.NotebookNode) -> bytes | None:
    """The PNG bytes of the first figure an executed notebook displays, or None."""
    for cell in nb.cells:
        for output in cell.get("outputs", []) if cell.cell_type == "code" else []:
            data = output.get("data", {}).get("image/png")
            if data:
                return base64.b64decode(data if isinstance(data, str) else "".join(data))
    return None


def headline_numbers(nb: nbformat.NotebookNode) -> list[tuple[str, object]] | None:
    """The ``(name, value)`` pairs a cell tagged ``headline`` displayed as ``application/json``.

    A notebook declares its headline numbers with one code cell tagged ``headline`` that displays
    ``{"application/json": [[name, value], ...], "text/plain": ...}`` with ``raw=True``: names are
    strings, values numbers or short strings (see ``reports/README.md``). A JSON object is also
    accepted (its keys come back sorted: nbformat stores them so). None when there is none.
    """
    for cell in nb.cells:
        if cell.cell_type != "code" or HEADLINE_TAG not in cell.metadata.get("tags", []):
            continue
        for output in cell.get("outputs", []):
            data = output.get("data", {}).get("application/json")
            if isinstance(data, str):
                data = json.loads(data)
            if isinstance(data, dict):
                return [(str(k), v) for k, v in data.items()]
            if isinstance(data, list) and all(isinstance(p, list) and len(p) == 2 for p in data):
                return [(str(k), v) for k, v in data]
    return None


def thumbnail_png(png: bytes, width: int = 480) -> bytes:
    """The PNG scaled down to ``width`` pixels (unchanged when already narrower)."""
    from io import BytesIO

    from PIL import Image

    with Image.open(BytesIO(png)) as image:
        if image.width <= width:
            return png
        small = image.convert("RGB").resize((width, round(image.height * width / image.width)), Image.LANCZOS)
    out = BytesIO()
    small.save(out, format="PNG", optimize=True)
    return out.getvalue()


def git_commit(repo: Path = REPO) -> str:
    """``git describe``-like label of the working tree: short commit, ``+ local changes`` if dirty."""
    def run(*args: str) -> str:
        return subprocess.run(["git", *args], cwd=repo, capture_output=True, text=True, timeout=20,
                              check=True).stdout.strip()

    try:
        commit = run("rev-parse", "--short=10", "HEAD")
        dirty = run("status", "--porcelain", "--untracked-files=no")
    except (OSError, subprocess.SubprocessError):
        return "unknown (no git)"
    return f"{commit} + local changes" if dirty else commit


PROVENANCE = """\
<p>rollkit reproduces, and goes beyond, Turk, Prpi&#263;-Or&scaron;i&cacute; &amp; Guedes Soares' study of
the damping contribution to the prediction of parametric rolling in regular waves for the C11
containership: roll-decay analysis with nonlinear damping fits (their Fig.&nbsp;1&ndash;2), Ikeda's
component roll damping and its split into linear and quadratic parts, hydrostatics and restoring
in waves, strip theory, and a diagnosis loop that names why a decay-based simulation misses
parametric roll. Know what each number stands on:</p>
<ul class="provenance">
<li><b>Reconstructed:</b> the C11 hull and loading (<code>data/c11/ship.json</code>): the lines are not
published; they are rebuilt from the paper's Table&nbsp;1 particulars (see <code>data/README.md</code>).</li>
<li><b>Synthetic:</b> the C11 roll-decay records (<code>data/c11/decay/</code>) and every run in waves of
notebook 06 come from <code>rollkit.lab</code>, a virtual towing tank with a known truth &mdash; not
from model tests.</li>
<li><b>Measured, C11:</b> only the steady roll amplitudes of the paper's Table&nbsp;2 are real C11
numbers in waves; they shape the lab's wave case and are quoted for comparison.</li>
<li><b>Measured, references:</b> Ikeda's 1978 cylinder eddy damping and the KVLCC2 roll-decay model
tests (SSPA) are real measurements, read from <code>$ROLLKIT_REFERENCE_DIR</code>; parts needing them
say so when they are absent.</li>
</ul>"""

INDEX_CSS = """\
body{font:15px/1.5 system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;color:#1d2733;background:#f6f8fa;margin:0}
header,main,footer{max-width:1100px;margin:0 auto;padding:0 1.2em}
header{padding-top:1.4em}h1{margin:0 0 .2em;font-size:1.7em}
.meta{color:#55606e;font-size:.9em;margin:0}
.about{background:#fff;border:1px solid #d8dee6;border-radius:8px;padding:.4em 1.2em;margin:1em 0}
.provenance li{margin:.25em 0}
.cards{display:grid;grid-template-columns:repeat(auto-fill,minmax(330px,1fr));gap:1em;margin:1em 0}
.card{background:#fff;border:1px solid #d8dee6;border-radius:8px;padding:1em;display:flex;flex-direction:column}
.card h2{font-size:1.05em;margin:0 0 .4em}.card h2 a{color:#0b5cad;text-decoration:none}
.card h2 a:hover{text-decoration:underline}
.thumb{display:block;width:100%;height:190px;object-fit:contain;background:#fff;border:1px solid #eef1f4;border-radius:4px}
.nothumb{height:190px;display:flex;align-items:center;justify-content:center;color:#8892a0;border:1px dashed #d8dee6}
.summary{font-size:.9em;color:#3a4552;margin:.5em 0}
table.headline{border-collapse:collapse;font-size:.85em;width:100%;margin:.3em 0}
table.headline td{border-top:1px solid #eef1f4;padding:.15em .3em;vertical-align:top}
table.headline td.v{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}
.run{color:#55606e;font-size:.8em;margin-top:auto;padding-top:.5em}
code{font-size:.92em;background:#eef1f4;padding:0 .25em;border-radius:3px}
footer{color:#55606e;font-size:.85em;padding-bottom:2em}"""


def _card(path: Path) -> str:
    """One report's card: thumbnail, title link, summary, headline numbers, run time, parameters."""
    nb = nbformat.read(path, as_version=4)
    title, summary = notebook_summary(nb, path.stem)
    link = html.escape(f"{path.stem}.html")
    png = first_figure_png(nb)
    thumb = (f'<a href="{link}"><img class="thumb" alt="first figure of {html.escape(title)}" '
             f'src="data:image/png;base64,{base64.b64encode(thumbnail_png(png)).decode("ascii")}"></a>'
             if png else '<div class="nothumb">no figure</div>')
    numbers = headline_numbers(nb)
    if numbers:
        rows = "".join(f'<tr><td>{html.escape(k)}</td><td class="v">{html.escape(str(v))}</td></tr>'
                       for k, v in numbers)
        table = f'<table class="headline">{rows}</table>'
    else:
        table = '<p class="summary"><i>no headline numbers declared (cell tagged <code>headline</code>)</i></p>'
    meta = nb.metadata.get("papermill", {})
    end_time, duration = meta.get("end_time"), meta.get("duration")
    run_at = end_time[:16].replace("T", " ") + " UTC" if end_time else "unknown"
    took = f"{duration:.0f} s" if isinstance(duration, (int, float)) else "unknown"
    given = {k: v for k, v in (meta.get("parameters") or {}).items()}
    params = (" &middot; parameters " + html.escape(", ".join(f"{k}={v!r}" for k, v in given.items()))
              if given else " &middot; default parameters")
    return (f'<article class="card"><h2><a href="{link}">{html.escape(title)}</a></h2>{thumb}'
            f'<p class="summary">{html.escape(summary)}</p>{table}'
            f'<p class="run">run {run_at} in {took}{params}</p></article>')


def _index_html(executed: Sequence[Path]) -> str:
    """Render ``index.html``, the front page: provenance, and a card per executed notebook."""
    generated = datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    return "\n".join(
        [
            "<!DOCTYPE html>",
            '<html lang="en">',
            '<head><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1">',
            "<title>rollkit reports</title>",
            f"<style>\n{INDEX_CSS}\n</style></head>",
            "<body>",
            "<header><h1>rollkit &mdash; ship roll damping workbench</h1>",
            f'<p class="meta">rollkit {html.escape(rollkit.__version__)} &middot; commit '
            f"<code>{html.escape(git_commit())}</code> &middot; index generated {generated}</p></header>",
            f'<main><section class="about">{PROVENANCE}</section>',
            '<section class="cards">',
            *[_card(path) for path in executed],
            "</section></main>",
            "<footer><p>Each report is a static page of an executed notebook (widgets in their default state). "
            "For the live notebooks: <code>.venv/bin/jupyter lab notebooks/</code>. Rebuild with "
            "<code>make reports</code>; see <code>reports/README.md</code>.</p></footer>",
            "</body>",
            "</html>",
            "",
        ]
    )


def build_reports(
    notebooks: Sequence[str | Path] | None = None,
    parameters: Mapping[str, object] | None = None,
    reports_dir: Path = REPORTS_DIR,
    timeout: int = 1200,
    jobs: int = 1,
) -> list[Path]:
    """Execute notebooks with papermill and publish HTML reports with an index.

    Parameters
    ----------
    notebooks
        Notebook paths, in the order to run them; default: every ``notebooks/NN_*.ipynb``
        sorted by name. Each runs with its own folder as working directory.
    parameters
        Papermill parameters given to every notebook; default: none (the full runs).
    reports_dir
        Destination of the executed ``.ipynb``, the ``.html`` reports and ``index.html``.
        The index also lists reports already there from earlier runs.
    timeout
        Execution timeout per cell [s].
    jobs
        Notebooks run at once (each in its own process and kernel); with more than one the
        longest of the last run (``reports_dir``'s executed notebooks) start first.

    Returns
    -------
    list of Path
        The files written to ``reports_dir``, ``index.html`` last.

    Raises
    ------
    ReportBuildError
        When a notebook fails. ``reports_dir`` is left untouched and the temporary folder,
        with the failing executed notebook, is kept for inspection.
    UnknownParameterError
        When a notebook does not declare one of ``parameters``; raised before anything runs.
    """
    paths = [Path(nb) for nb in notebooks] if notebooks else sorted(NOTEBOOKS_DIR.glob(NOTEBOOK_PATTERN))
    if not paths:
        raise ReportBuildError(f"no notebooks matching {NOTEBOOK_PATTERN} in {NOTEBOOKS_DIR}")
    check_parameters(paths, parameters or {})
    reports_dir = Path(reports_dir)
    reports_dir.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f"{reports_dir.name}.tmp-", dir=reports_dir.parent))

    produced: list[Path] = []
    with kernel_environment():
        if jobs <= 1:
            for i, notebook in enumerate(paths, 1):
                print(f"[{i}/{len(paths)}] {notebook.name} ...", flush=True)
                start = time.perf_counter()
                produced += _run_notebook(notebook, tmp, parameters or {}, timeout)
                print(f"      done in {time.perf_counter() - start:.1f} s", flush=True)
        else:
            produced = _run_parallel(paths, tmp, parameters or {}, timeout, jobs, reports_dir)

    executed = [p for p in produced if p.suffix == ".ipynb"]
    names = {p.name for p in executed}
    earlier = [
        p for p in sorted(reports_dir.glob("*.ipynb"))
        if p.name not in names and p.with_suffix(".html").exists()
    ]
    index = tmp / "index.html"
    index.write_text(_index_html(sorted(executed + earlier, key=lambda p: p.name)), encoding="utf-8")

    written = []
    for path in [*produced, index]:
        os.replace(path, reports_dir / path.name)
        written.append(reports_dir / path.name)
    shutil.rmtree(tmp)
    return written


def _last_duration(path: Path) -> float:
    """Papermill's duration of an earlier executed notebook [s] (0 when there is none)."""
    try:
        return float(json.loads(path.read_text(encoding="utf-8"))["metadata"]["papermill"]["duration"] or 0.0)
    except (OSError, ValueError, KeyError, TypeError):
        return 0.0


def _timed_run(notebook: Path, out_dir: Path, parameters: Mapping[str, object], timeout: int):
    start = time.perf_counter()
    return _run_notebook(notebook, out_dir, parameters, timeout), time.perf_counter() - start


def _run_parallel(paths: Sequence[Path], out_dir: Path, parameters: Mapping[str, object], timeout: int, jobs: int,
                  reports_dir: Path) -> list[Path]:
    """Run notebooks ``jobs`` at a time in worker processes, the longest of the last run first."""
    from concurrent.futures import ProcessPoolExecutor

    order = sorted(paths, key=lambda p: -_last_duration(reports_dir / p.name))
    produced: dict[Path, list[Path]] = {}
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        futures = {pool.submit(_timed_run, nb, out_dir, dict(parameters), timeout): nb for nb in order}
        print(f"{len(order)} notebooks, {jobs} at a time: {', '.join(p.name for p in order)}", flush=True)
        for future in futures:
            nb = futures[future]
            files, wall = future.result()   # a failure raises ReportBuildError here
            produced[nb] = files
            print(f"      {nb.name} done in {wall:.1f} s", flush=True)
    return [f for nb in paths for f in produced[nb]]


def _literal(text: str) -> object:
    """Parse a command-line parameter value as a Python literal, else keep the string."""
    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError):
        return text


def _resolve(name: str) -> Path:
    """A notebook path as given, or a name (``.ipynb`` optional) in ``notebooks/``."""
    path = Path(name)
    if path.exists():
        return path
    path = NOTEBOOKS_DIR / (name if name.endswith(".ipynb") else f"{name}.ipynb")
    if not path.exists():
        raise BuildInputError(f"{name}: no such notebook (looked in {NOTEBOOKS_DIR})")
    return path


def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point; return the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("notebooks", nargs="*", help="notebooks to run (default: all numbered ones)")
    parser.add_argument(
        "-p", "--parameter", nargs=2, action="append", default=[], metavar=("KEY", "VALUE"),
        help="papermill parameter for every notebook; VALUE is a Python literal or a string",
    )
    parser.add_argument("--timeout", type=int, default=1200, help="timeout per cell [s]")
    parser.add_argument("--reports-dir", type=Path, default=REPORTS_DIR,
                        help=f"destination folder (default: {REPORTS_DIR})")
    parser.add_argument("--jobs", type=int, default=1, help="notebooks run at once (default 1)")
    args = parser.parse_args(argv)
    try:
        written = build_reports(
            [_resolve(name) for name in args.notebooks] or None,
            {key: _literal(value) for key, value in args.parameter},
            reports_dir=args.reports_dir,
            timeout=args.timeout,
            jobs=args.jobs,
        )
    except BuildInputError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    except ReportBuildError as error:
        print(f"error: {error}\n{args.reports_dir} left untouched.", file=sys.stderr)
        return 1
    print(f"wrote {len(written)} files; open {written[-1]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
