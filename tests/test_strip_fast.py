"""The compiled assembly of Frank's close-fit systems equals the NumPy reference (issue 21).

:func:`rollkit.hydrodynamics.strip.frank._assemble_set_py` (numba) replaces the whole-array
NumPy assembly (:func:`rollkit.hydrodynamics.strip.frank._influence`) on the dense grids of
:class:`RadiationModel`; the module switch ``frank._FAST`` selects the path. Compared here:

* the section coefficients and potentials of the C11, with the lid and without (``"flag"``),
  at frequencies on both sides of the asymptotic switch of ``e^u E1(u)`` (|u| = 40);
* the whole :class:`RadiationModel` (A, B, A∞, kernels) built both ways;
* a run with ``ROLLKIT_NO_NUMBA=1`` (a subprocess: the switch is read at import), where the
  fast path falls back to the NumPy assembly and gives the same numbers.

Timing is not tested here (``benchmarks/bench_radiation_fast.py``).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

import rollkit.hydrodynamics.strip.frank as frank
from rollkit.ship import load_ship

C11 = Path(__file__).resolve().parents[1] / "data" / "c11" / "ship.json"
KEYS = ("a22", "b22", "a33", "b33", "a44", "b44", "a24", "b24", "phi2", "phi3", "phi4")
RTOL = 1e-10
compiled = pytest.mark.skipif(frank._ASSEMBLE is None,
                              reason="numba not available (ROLLKIT_NO_NUMBA or not installed)")


@pytest.fixture(scope="module")
def c11():
    return load_ship(C11)


def _sections(c11, fast: bool, omega: np.ndarray, irregular: str, monkeypatch) -> frank.Section2D:
    monkeypatch.setattr(frank, "_FAST", fast)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return frank.frank_coefficients(c11.sections, omega, irregular=irregular)


def _assert_close(got: np.ndarray, want: np.ndarray, name: str) -> None:
    """Relative to each section's largest magnitude (coefficients cross zero in ω)."""
    scale = np.abs(want).reshape(want.shape[0], -1).max(axis=1)
    scale = np.where(scale > 0, scale, 1.0).reshape((-1,) + (1,) * (want.ndim - 1))
    np.testing.assert_allclose(got / scale, want / scale, rtol=0, atol=RTOL, err_msg=name)


@compiled
@pytest.mark.parametrize("irregular", ["lid", "flag"])
def test_compiled_sections_equal_numpy(c11, irregular, monkeypatch):
    omega = np.array([0.05, 0.4, 1.1, 2.5, 4.0])     # 4 rad/s: |u| > 40 on the wide sections
    fast = _sections(c11, True, omega, irregular, monkeypatch)
    ref = _sections(c11, False, omega, irregular, monkeypatch)
    K = omega[-1] ** 2 / c11.g_m_s2
    assert K * c11.beam_m > 40.0        # the asymptotic branch is exercised
    for key in KEYS:
        _assert_close(getattr(fast, key), getattr(ref, key), key)
    for key in ("far_field_damping_used_symmetric", "far_field_damping_used_antisymmetric"):
        np.testing.assert_array_equal(fast.info[key], ref.info[key])
    if irregular == "flag":
        np.testing.assert_allclose(fast.info["sv_min_symmetric"], ref.info["sv_min_symmetric"], rtol=RTOL)
        np.testing.assert_array_equal(fast.irregular, ref.irregular)


@compiled
def test_compiled_assembly_equals_numpy_matrices(c11):
    """The system matrices themselves, on one chunk of frequencies."""
    y, z, n_points = frank._validate_contours(c11.sections.y, c11.sections.z, c11.sections.n_points)
    N, n_s = 16, 6
    nodes = np.stack([frank.resample_contour(y[i, :n_points[i]], z[i, :n_points[i]], N) for i in range(n_s)])
    d = np.diff(nodes, axis=1)
    nc = -1j * d / np.abs(d)
    P = 0.5 * (nodes[:, 1:] + nodes[:, :-1])
    n_lid = 6
    lid = nodes[:, -1:].real * np.sin(0.5 * np.pi * np.arange(n_lid + 1) / n_lid)[None, :] + 0j
    P_all = np.concatenate([P, 0.5 * (lid[:, 1:] + lid[:, :-1])], axis=1)
    nc_all = np.concatenate([nc, np.zeros((n_s, n_lid), complex)], axis=1)
    K = np.array([0.05, 0.7, 4.0]) ** 2 / 9.81
    ref = frank._assemble_reference(K, nodes, lid, P_all, nc_all, N, n_lid)
    sets = [frank._PanelSet(P_all, nc_all, nodes, True), frank._PanelSet(P_all, nc_all, lid, False)]
    fast = frank._assemble_fast(K, P_all, nc_all, sets, N)
    for name, a, b in zip(("A_s", "A_a", "G_s", "G_a"), fast, ref):
        np.testing.assert_allclose(a, b, rtol=RTOL, atol=RTOL * np.abs(b).max(), err_msg=name)


@compiled
@pytest.mark.slow
def test_radiation_model_fast_equals_reference(c11, monkeypatch):
    from rollkit.hydrodynamics.retardation import RadiationModel

    omega = np.linspace(0.05, 4.0, 40)
    out = {}
    for fast in (True, False):
        monkeypatch.setattr(frank, "_FAST", fast)
        out[fast] = RadiationModel.from_ship(c11, 0.0, omega=omega)
    for key in ("added_mass", "damping", "a_inf", "kernel"):
        got, want = getattr(out[True], key), getattr(out[False], key)
        scale = np.abs(want).max(axis=0) if want.ndim == 3 else np.abs(want)
        scale = np.where(scale > 0, scale, 1.0)
        np.testing.assert_allclose(got / scale, want / scale, rtol=0, atol=RTOL, err_msg=key)


_NO_NUMBA_SCRIPT = r"""
import json, sys, warnings
import numpy as np
import rollkit.hydrodynamics.strip.frank as frank
from rollkit.ship import load_ship
assert frank._ASSEMBLE is None and not frank._FAST
sec = load_ship(sys.argv[1]).sections
omega = np.array([0.3, 1.2, 4.0])
res = {}
for fast in (True, False):
    frank._FAST = fast
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        s = frank.frank_contours(sec.y[::8], sec.z[::8], sec.n_points[::8], omega, n_panels=16)
    res[str(fast)] = {k: np.asarray(getattr(s, k)).real.tolist() for k in ("a22", "b22", "a33", "b33", "a44", "b44", "a24", "b24")}
print(json.dumps(res))
"""


def test_without_numba_the_numpy_path_gives_the_same_numbers(c11, monkeypatch):
    env = dict(os.environ, ROLLKIT_NO_NUMBA="1")
    run = subprocess.run([sys.executable, "-c", _NO_NUMBA_SCRIPT, str(C11)], env=env, capture_output=True,
                         text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    res = json.loads(run.stdout.strip().splitlines()[-1])
    omega = np.array([0.3, 1.2, 4.0])
    sec = c11.sections
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        here = frank.frank_contours(sec.y[::8], sec.z[::8], sec.n_points[::8], omega, n_panels=16)
    for key, want in res["False"].items():
        np.testing.assert_array_equal(np.asarray(res["True"][key]), np.asarray(want), err_msg=key)
        _assert_close(np.asarray(getattr(here, key)), np.asarray(want), key)


def test_thread_count_respects_the_environment(monkeypatch):
    """OMP_NUM_THREADS, then NUMBA_NUM_THREADS; one thread in a pytest-xdist worker; else the CPUs allowed."""
    for name in ("OMP_NUM_THREADS", "NUMBA_NUM_THREADS", "PYTEST_XDIST_WORKER"):
        monkeypatch.delenv(name, raising=False)
    allowed = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    assert frank._threads() == allowed
    monkeypatch.setenv("PYTEST_XDIST_WORKER", "gw0")
    assert frank._threads() == 1
    monkeypatch.setenv("NUMBA_NUM_THREADS", "3")
    assert frank._threads() == 3
    monkeypatch.setenv("OMP_NUM_THREADS", "2")
    assert frank._threads() == 2
    monkeypatch.setenv("OMP_NUM_THREADS", "junk")
    assert frank._threads() == 3


@compiled
def test_compiled_path_same_numbers_on_any_thread_count(c11, monkeypatch):
    """Sections split among 1, 2 or 3 threads, (group, chunk) tasks taken as threads free up."""
    omega = np.linspace(0.2, 3.0, 7)
    monkeypatch.setattr(frank, "FRANK_CHUNK_BYTES", 2 * 2**20)     # several chunks
    out = []
    for n in ("1", "2", "3"):
        monkeypatch.setenv("OMP_NUM_THREADS", n)
        out.append(_sections(c11, True, omega, "lid", monkeypatch))
    for other in out[1:]:
        for key in KEYS:
            np.testing.assert_array_equal(getattr(other, key), getattr(out[0], key), err_msg=key)
