"""Memory of the longest ``rollkit simulate --ship`` run the command accepts, against its estimate (issue 21).

The command refuses a run whose estimate (:func:`rollkit.cli.commands.ship_memory_estimate`:
the process allowance plus the float arrays per stored sample, the samples bounded for any
default step) exceeds :data:`rollkit.dynamics.mathieu.MEMORY_LIMIT_BYTES`; the longest accepted
run is the estimate's ``max_duration_s``. For each rung (``gz``, ``3dof``, ``6dof``: the
reconstructed C11, H 6 m, λ 262 m, following seas, 0 kn, Ikeda damping, the default step) the
peak RSS of ``simulate`` (``VmHWM`` of a fresh subprocess that runs the command's ``main``) is
measured at two durations and extrapolated linearly in the duration to the longest accepted one
(the 3dof/6dof rungs would take 30-60 min there; the gz rung is also measured at it directly).
``value`` is the largest measured/estimated ratio (target <= 1); ``metrics`` hold every
measurement [MiB] and the walls.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SHIP = REPO / "data" / "c11" / "ship.json"
MIB = 1024**2
TARGET_RATIO = 1.0
#: rung -> the two durations [s] of the linear extrapolation
DURATIONS = {"gz": (200_000.0, 600_000.0), "3dof": (5_000.0, 20_000.0), "6dof": (5_000.0, 20_000.0)}
#: rungs also measured at the longest accepted duration itself
DIRECT = ("gz",)

_CHILD = r"""
import contextlib, io, sys
from rollkit.cli import main
with contextlib.redirect_stdout(io.StringIO()):
    status = main(sys.argv[1:])
hwm = [line for line in open("/proc/self/status") if line.startswith("VmHWM")][0].split()[1]
print(f"STATUS {status} VMHWM_KIB {hwm}")
"""


def _peak_mib(rung: str, duration_s: float) -> tuple[float, float]:
    """Peak RSS [MiB] and wall [s] of one ``simulate --ship`` run in a fresh process."""
    args = ["simulate", "--ship", str(SHIP), "--rung", rung, "--wave-height-m", "6", "--wave-length-m", "262",
            "--duration-s", repr(float(duration_s)), "--quiet", "--json"]
    t0 = time.perf_counter()
    p = subprocess.run([sys.executable, "-c", _CHILD, *args], capture_output=True, text=True, cwd=REPO,
                       env={**os.environ, "PYTHONWARNINGS": "ignore"})
    wall = time.perf_counter() - t0
    line = [x for x in p.stdout.splitlines() if x.startswith("STATUS")]
    if p.returncode != 0 or not line or line[-1].split()[1] != "0":
        raise RuntimeError(f"simulate --rung {rung} --duration-s {duration_s:g} failed: {p.stderr.strip()[-500:]}")
    return int(line[-1].split()[3]) / 1024.0, wall


def run() -> dict:
    """Measure the three rungs (module docstring); ``value`` is the largest measured/estimated ratio."""
    from rollkit.cli.commands import ship_memory_estimate
    from rollkit.dynamics.mathieu import MEMORY_LIMIT_BYTES

    longest = ship_memory_estimate(1500.0)[2]          # the default step: the command's longest run
    _n, estimate, _f = ship_memory_estimate(longest)
    m: dict = {"longest_accepted_duration_s": longest, "estimate_mib": estimate / MIB,
               "limit_mib": MEMORY_LIMIT_BYTES / MIB}
    ratios = {}
    parts = []
    for rung, (d1, d2) in DURATIONS.items():
        r1, w1 = _peak_mib(rung, d1)
        r2, w2 = _peak_mib(rung, d2)
        slope = (r2 - r1) / (d2 - d1)                     # MiB per simulated second
        peak = r1 + slope * (longest - d1)
        m.update({f"{rung}_peak_mib_at_{d1:g}_s": r1, f"{rung}_peak_mib_at_{d2:g}_s": r2,
                  f"{rung}_wall_s_at_{d1:g}_s": w1, f"{rung}_wall_s_at_{d2:g}_s": w2,
                  f"{rung}_bytes_per_simulated_s": slope * MIB, f"{rung}_extrapolated_peak_mib": peak})
        how = f"extrapolated from {d1:g} and {d2:g} s"
        if rung in DIRECT:
            peak, wall = _peak_mib(rung, longest)
            m.update({f"{rung}_measured_peak_mib": peak, f"{rung}_wall_s_at_longest": wall})
            how = f"measured ({m[f'{rung}_extrapolated_peak_mib']:.0f} MiB extrapolated)"
        ratios[rung] = peak / (estimate / MIB)
        m[f"{rung}_ratio"] = ratios[rung]
        parts.append(f"{rung} {peak:.0f} MiB {how}, ratio {ratios[rung]:.2f}")
    worst = max(ratios.values())
    details = (f"longest accepted simulate --ship run {longest:.4g} s (default step), estimate {estimate / MIB:.0f} MiB "
               f"(limit {MEMORY_LIMIT_BYTES / MIB:.0f} MiB); peak RSS: " + "; ".join(parts))
    return {"name": "simulate_memory_vs_estimate", "value": worst, "unit": "measured/estimated",
            "target": TARGET_RATIO, "passed": bool(worst <= TARGET_RATIO), "details": details, "metrics": m}


if __name__ == "__main__":  # pragma: no cover
    import json

    print(json.dumps(run(), indent=1, default=float))
