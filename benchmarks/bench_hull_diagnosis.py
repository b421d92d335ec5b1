"""Wall time of ``rollkit diagnose --ship`` on a hull-level C11 case: 3 decays + 8 Table 2 runs of 1200 s.

The case (the virtual tank's Table 2-calibrated C11 truth with a KG change of +0.12 m,
:mod:`rollkit.lab.hull_tank`) is written to a temporary folder and the console script is timed
as a user runs it (start-up, radiation model from the cache, GZ tables of the eight waves, every
candidate including ``rung`` — the 3dof re-simulation — and the leave-one-out gain). One run.
Target (issue 13): 10 minutes on 2 cores.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

TARGET = 600.0  # [s]
ROOT = Path(__file__).resolve().parents[1]


def run() -> dict:
    """Time the command; ``value`` is the wall time [s]."""
    from rollkit.dynamics.restoring import RestoringChange
    from rollkit.lab.hull_cases import c11_hull_tank
    from rollkit.lab.hull_tank import HullTruth

    ship_path = ROOT / "data" / "c11" / "ship.json"
    tank = c11_hull_tank(ship_path)
    truth = HullTruth(restoring=RestoringChange(kg_m=0.12))
    with tempfile.TemporaryDirectory() as tmp:
        paths = tank.campaign(truth, seed=31).write(tmp)
        command = [str(Path(sys.executable).parent / "rollkit"), "diagnose", "--ship", str(ship_path),
                   "--decay", *map(str, paths["decay_records"]), "--runs", *map(str, paths["runs"]), "--json"]
        start = time.perf_counter()
        proc = subprocess.run(command, capture_output=True, text=True)
        value = time.perf_counter() - start
    if proc.returncode != 0:
        return {"name": "hull_diagnosis_cli", "value": float("nan"), "unit": "s", "target": TARGET, "passed": False,
                "details": proc.stderr.strip()[-300:]}
    out = json.loads(proc.stdout)
    return {"name": "hull_diagnosis_cli", "value": value, "unit": "s", "target": TARGET, "passed": value < TARGET,
            "details": f"3 decays + 8 runs of 1200 s, all {len(out['evidence'])} candidates and the LOO gain; "
                       f"answer {out['cause']} {out['parameters']}, gain ratio {out['gain']['ratio']}"}
