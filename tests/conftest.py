"""Fixtures shared by several test modules."""

from __future__ import annotations

import os
from pathlib import Path

import pytest


@pytest.fixture(scope="session")
def shared_cache_dir(tmp_path_factory) -> Path:
    """A radiation cache (``ROLLKIT_CACHE_DIR``) the command-line tests of one pytest run share.

    Under pytest-xdist it sits beside the workers' temporary folders, so the C11's strip theory
    (~15-20 s) is computed once per run rather than once per module that calls the commands
    (the cache writes atomically, so two workers filling it at once is harmless). It is never the
    user's ``~/.cache``.
    """
    base = tmp_path_factory.getbasetemp()
    root = base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base
    d = root / "rollkit-cache-shared"
    d.mkdir(parents=True, exist_ok=True)
    return d



@pytest.fixture(scope="module")
def c11_cli_cache(shared_cache_dir):
    """``ROLLKIT_CACHE_DIR`` set to the run's shared radiation cache for a module, the C11's zero-speed
    radiation model in it (built once per run: :func:`shared_cache_dir`)."""
    from rollkit.cli import commands as cli
    from rollkit.ship import load_ship

    ship_file = str(Path(__file__).resolve().parents[1] / "data" / "c11" / "ship.json")
    mp = pytest.MonkeyPatch()
    mp.setenv("ROLLKIT_CACHE_DIR", str(shared_cache_dir))
    cli._radiation_model(load_ship(ship_file), ship_file, 0.0)
    yield shared_cache_dir
    mp.undo()


def cli_status(argv: list[str]) -> int:
    """``rollkit`` with ``argv`` in this process: its exit status (argparse's exits included)."""
    from rollkit.cli import commands as cli

    try:
        return cli.main(argv)
    except SystemExit as exc:
        return int(exc.code)
