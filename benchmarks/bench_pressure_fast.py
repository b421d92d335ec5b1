"""The 6dof hull rung's pressure kernel, lean against the reference compiled kernel (issue 21).

Timed IN THE SAME RUN, each way (module switch ``rollkit.hydrostatics.pressure._LEAN``: the lean
kernel :func:`~rollkit.hydrostatics.pressure._lean_py`, or with ``False`` the compiled kernel
:func:`~rollkit.hydrostatics.pressure._kernel_py` it replaced, which is itself checked against the
NumPy path):

* one :meth:`HullPressure.forces_array` call for the C11 (44 stations × 60 edges, batch 1) in
  ``RegularWave(6.0, 262.0)`` with its slope, ``tilt_arm=True`` — the call the 6dof step makes four
  times (best mean of 7 × 400 calls, both ways interleaved);
* one whole :class:`rollkit.dynamics.hull.HullSimulator` ``6dof`` run of 1 500 s in that wave
  (default step, memory radiation from the default grid; best of two each way).

``value`` is the whole run's speed-up (reference time / lean time), target 4 (the issue's, for the
whole step loop: the kernel is only part of it); ``passed`` also needs the trajectories to agree
to 1e-10 of each dof's range. Details: both call and run times and ratios, the largest difference
of the forces and of the trajectories. Without numba (or ``ROLLKIT_NO_NUMBA=1``) there is no
compiled kernel: value NaN, not judged.
"""

from __future__ import annotations

import math
import time
import warnings
from pathlib import Path

import numpy as np

TARGET = 4.0   # [-] whole-run speed-up
SHIP = Path(__file__).resolve().parents[1] / "data" / "c11" / "ship.json"
DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")


def _call_times(hp, pressure, args, kw, n: int = 400, rounds: int = 7) -> dict[bool, float]:
    best = {True: math.inf, False: math.inf}
    for _ in range(rounds):
        for lean in (True, False):
            pressure._LEAN = lean
            hp.forces_array(*args, **kw)
            t0 = time.perf_counter()
            for _ in range(n):
                hp.forces_array(*args, **kw)
            best[lean] = min(best[lean], (time.perf_counter() - t0) / n)
    return best


def run() -> dict:
    """Time one kernel call and one whole 6dof 1 500 s run, lean and reference.

    Returns
    -------
    dict
        Benchmark result (see ``benchmarks/run.py``); ``value`` the whole-run speed-up [-].
    """
    from rollkit.dynamics.hull import HullSimulator, RegularWave
    from rollkit.hydrodynamics.retardation import RadiationModel
    from rollkit.hydrostatics import pressure
    from rollkit.hydrostatics.pressure import ship_station_wave
    from rollkit.ship import load_ship

    if pressure._lean is None:
        return {"name": "pressure_fast", "value": math.nan, "unit": "x", "target": TARGET, "passed": None,
                "details": "no numba (or ROLLKIT_NO_NUMBA=1): forces_array is forces(), nothing to compare"}
    ship = load_ship(SHIP)
    wave = RegularWave(6.0, 262.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rad = RadiationModel.from_ship(ship, 0.0)
    sim = HullSimulator(ship, "6dof", radiation_model=rad)
    hp = sim.pressure
    # one step's call: the pose and wave of a 6dof run
    k = np.array([wave.k])
    heave, roll, pitch = np.array([0.4]), np.array([math.radians(12.0)]), np.array([sim.pitch_eq + 0.004])
    zeta, zx = ship_station_wave(np.array([0.5]), np.array([0.1]), np.array([0.01]), sim.dx_st, sim.arm_st, 37.0,
                                 np.array([wave.amplitude_m]), k, k * 0.0, np.array([wave.omega]), np.array([0.0]))
    args, kw = (heave, roll, pitch, zeta, zx, k), dict(stretching="wheeler", smith=True, tilt_arm=True)
    saved = pressure._LEAN
    try:
        forces = {}
        for lean in (True, False):
            pressure._LEAN = lean
            forces[lean] = hp.forces_array(*args, **kw)
        calls = _call_times(hp, pressure, args, kw)
        runs, traj = {True: math.inf, False: math.inf}, {}
        sim.simulate(wave, duration_s=20.0, analyse=False)       # numba's cache, the memory's lag weights
        for _ in range(2):
            for lean in (False, True):
                pressure._LEAN = lean
                t0 = time.perf_counter()
                r = sim.simulate(wave, duration_s=1500.0, analyse=False)
                runs[lean] = min(runs[lean], time.perf_counter() - t0)
                traj[lean] = np.stack([r[d].values for d in DOFS])
    finally:
        pressure._LEAN = saved
    f_diff = float(np.max(np.abs(forces[True] - forces[False]) / np.abs(forces[False]).max(axis=1, keepdims=True)))
    scale = np.abs(traj[False]).max(axis=(1, 2), keepdims=True)
    t_diff = float(np.max(np.abs(traj[True] - traj[False]) / scale))
    call_ratio, run_ratio = calls[False] / calls[True], runs[False] / runs[True]
    return {
        "name": "pressure_fast", "value": run_ratio, "unit": "x", "target": TARGET,
        "passed": bool(run_ratio >= TARGET and t_diff <= 1e-10),
        "details": (f"C11 6dof 1500 s in RegularWave(6, 262), {hp.n_stations} stations x "
                    f"{hp._ys.shape[1] - 1} edges; forces_array call: reference {calls[False] * 1e6:.1f} us, "
                    f"lean {calls[True] * 1e6:.1f} us, ratio {call_ratio:.2f}x; whole run: reference "
                    f"{runs[False]:.2f} s, lean {runs[True]:.2f} s, ratio {run_ratio:.2f}x; "
                    f"max |lean - ref| / scale: forces {f_diff:.1e}, trajectories {t_diff:.1e}"),
    }


if __name__ == "__main__":  # pragma: no cover
    print(run())
