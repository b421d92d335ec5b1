"""Run the benchmarks ``benchmarks/bench_*.py`` and record their results.

Usage::

    python benchmarks/run.py [NAME_FILTER ...] [--strict]

Each module defines ``run() -> dict`` with keys ``name`` (str), ``value`` (float, NaN when
it could not be measured), ``unit`` (str), ``target`` (float or None), ``passed`` (bool, or
None when not judged) and ``details`` (str). Results are printed as a table and written to
``benchmarks/results/latest.json``. The exit status is 0 unless ``--strict`` is given and a
benchmark failed.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import math
import os
import platform
import sys
import tempfile
import traceback
from collections.abc import Sequence
from datetime import datetime, timezone
from pathlib import Path

import rollkit

BENCH_DIR = Path(__file__).resolve().parent
RESULTS = BENCH_DIR / "results" / "latest.json"


def run_benchmark(path: Path) -> dict:
    """Import a ``bench_*.py`` module and call its ``run()``.

    Parameters
    ----------
    path
        The benchmark module.

    Returns
    -------
    dict
        Its result; a benchmark that raises is reported as failed with the error in
        ``details``.
    """
    try:
        spec = importlib.util.spec_from_file_location(path.stem, path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        return module.run()
    except Exception as error:
        traceback.print_exc()
        return {
            "name": path.stem.removeprefix("bench_"), "value": math.nan, "unit": "",
            "target": None, "passed": False, "details": f"error: {type(error).__name__}: {error}",
        }


def format_table(results: Sequence[dict]) -> str:
    """Align results in columns: name, value, unit, target, status, details."""
    status = {True: "pass", False: "FAIL", None: "-"}
    rows = [("benchmark", "value", "unit", "target", "status", "details")] + [
        (
            r["name"], f"{r['value']:.3g}", r["unit"],
            "-" if r["target"] is None else f"{r['target']:.3g}", status[r["passed"]], r["details"],
        )
        for r in results
    ]
    widths = [max(len(row[i]) for row in rows) for i in range(5)]
    return "\n".join("  ".join(cell.ljust(w) for cell, w in zip(row, widths)) + "  " + row[5] for row in rows)


def _null_nan(obj):
    """Non-finite floats as None, in nested dicts and lists (strict JSON)."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _null_nan(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_null_nan(v) for v in obj]
    return obj


def write_results(results: Sequence[dict], path: Path = RESULTS) -> None:
    """Write results as JSON atomically (non-finite values become ``null``, also inside ``metrics``).

    The results of benchmarks not run this time (a filtered run) are kept from the previous file.

    Parameters
    ----------
    results
        Benchmark results.
    path
        Destination file; its folder is created when missing.
    """
    previous = []
    if path.is_file():
        try:
            previous = json.loads(path.read_text(encoding="utf-8")).get("results", [])
        except (OSError, ValueError, AttributeError):
            previous = []
    names = {r["name"] for r in results}
    kept = [r for r in previous if isinstance(r, dict) and r.get("name") not in names]
    document = {
        "generated": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "rollkit_version": rollkit.__version__,
        "python": platform.python_version(),
        "machine": f"{platform.machine()}, {os.cpu_count()} cores",
        "results": kept + [_null_nan(dict(r)) for r in results],
    }
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    with os.fdopen(fd, "w", encoding="utf-8") as f:
        json.dump(document, f, indent=2)
        f.write("\n")
    os.replace(tmp, path)


def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point; return the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("filters", nargs="*", help="run only benchmarks whose file name contains one of these")
    parser.add_argument("--strict", action="store_true", help="exit 1 when a benchmark failed")
    args = parser.parse_args(argv)

    paths = [
        p for p in sorted(BENCH_DIR.glob("bench_*.py"))
        if not args.filters or any(f in p.stem for f in args.filters)
    ]
    if not paths:
        print("no benchmarks selected", file=sys.stderr)
        return 1
    results = [run_benchmark(p) for p in paths]
    print(format_table(results))
    write_results(results)
    print(f"\nwrote {RESULTS}")
    return 1 if args.strict and any(r["passed"] is False for r in results) else 0


if __name__ == "__main__":
    sys.exit(main())
