"""Speed of the hull rungs (issue 11 §4): 6-DOF, the eight Table 2 runs, the gz rung, step size.

All on the reconstructed C11 at 0 kn in following seas with Ikeda's viscous roll damping
(the paper's standard model), the radiation model built once (its build time is reported):

* one 1500 s 6-DOF run in the Table 2 wave H = 8 m, λ = 262 m (≈ Lpp), default step; the
  wall time is ``value`` (target 15 s). During that run :meth:`HullPressure.forces_array` (the
  pressure integration over the instantaneous wetted hull), ``ship_station_wave`` (the incident
  wave at the stations), the viscous roll damping (:meth:`RollDampingBatch.moment`) and the
  memory term (:meth:`RadiationMemory.push` + ``force``) are timed with ``time.perf_counter``
  wrappers: their shares of the run (the wrappers add a few per cent).
* the eight Table 2 runs (tests 309-316: λ/Lpp 0.8-1.4, H 6 and 8 m, 0 kn) as one batch
  (``HullSimulator.simulate(waves=[...])``, one damping per run at its ω_e/2), 1500 s each
  (target 60 s);
* the gz and 3dof rungs in the same wave: time per simulated second per rung, and the gz
  speed-up over the 6-DOF (target ≥ 20×);
* a step-size study: the 6-DOF run for 600 s at dt = 0.0625, 0.125, 0.25, 0.5 s: roll
  amplitude over the last quarter, heave and pitch amplitude, and the RMS difference of the
  roll trace from the finest step.

``metrics`` holds every number; ``details`` a one-line digest.
"""

from __future__ import annotations

import math
import time
import warnings
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
SHIP = REPO / "data" / "c11" / "ship.json"
TARGET_6DOF_S = 15.0
TARGET_BATCH_S = 60.0
TARGET_GZ_SPEEDUP = 20.0
DURATION_S = 1500.0
STEP_STUDY_S = 600.0
STEPS = (0.0625, 0.125, 0.25, 0.5)
#: Table 2 (READING.md): test, λ/Lpp, H [m], speed [kn]
TABLE2 = [(309, 0.8, 6.0), (310, 1.0, 6.0), (311, 1.2, 6.0), (312, 1.4, 6.0),
          (313, 0.8, 8.0), (314, 1.0, 8.0), (315, 1.2, 8.0), (316, 1.4, 8.0)]


class _Timer:
    """Accumulated wall time of a wrapped method."""

    def __init__(self, owner, name: str) -> None:
        self.owner, self.name, self.total, self.calls = owner, name, 0.0, 0
        self.real = getattr(owner, name)

    def __enter__(self):
        real = self.real

        def timed(*a, **k):
            t0 = time.perf_counter()
            try:
                return real(*a, **k)
            finally:
                self.total += time.perf_counter() - t0
                self.calls += 1

        setattr(self.owner, self.name, timed)
        return self

    def __exit__(self, *exc) -> None:
        setattr(self.owner, self.name, self.real)


def _amp(x: np.ndarray) -> float:
    tail = x[int(0.75 * x.size):]
    return 0.5 * float(np.ptp(tail))


def run() -> dict:
    """Time the hull rungs (see the module docstring); ``value`` is the 6-DOF wall time [s]."""
    from rollkit.dynamics import hull as hull_mod
    from rollkit.dynamics.hull import GZSimulator, HullSimulator, RegularWave
    from rollkit.dynamics.ladder import response_frequency, roll_damping_for
    from rollkit.hydrodynamics.retardation import RadiationMemory, RadiationModel
    from rollkit.damping.roll import RollDampingBatch
    from rollkit.hydrostatics.pressure import HullPressure
    from rollkit.ship import load_ship

    warnings.simplefilter("ignore")
    ship = load_ship(SHIP)
    m = {}
    t0 = time.perf_counter()
    rad = RadiationModel.from_ship(ship, 0.0)
    m["radiation_model_build_s"] = time.perf_counter() - t0
    lpp = float(ship.lpp_m)
    wave = RegularWave(8.0, 262.0)

    def damping(w):
        return roll_damping_for("ikeda", ship, rad, omega=response_frequency(ship, rad, w, 0.0))

    # --- one 6-DOF run, with the pressure integration and the memory term timed
    sim6 = HullSimulator(ship, "6dof", roll_damping=damping(wave), radiation_model=rad)
    sim6.simulate(wave, duration_s=10.0)  # warm-up: diffraction, lag weights
    with _Timer(HullPressure, "forces_array") as tp, _Timer(hull_mod, "ship_station_wave") as tw, \
            _Timer(RollDampingBatch, "moment") as td, \
            _Timer(RadiationMemory, "push") as tm1, _Timer(RadiationMemory, "force") as tm2:
        t0 = time.perf_counter()
        ds6 = sim6.simulate(wave, duration_s=DURATION_S)
        wall6 = time.perf_counter() - t0
    m.update({"6dof_wall_s": wall6, "6dof_dt_s": float(ds6.attrs["dt_s"]),
              "6dof_steps": int(round(DURATION_S / ds6.attrs["dt_s"])),
              "6dof_s_per_simulated_s": wall6 / DURATION_S, "6dof_real_time_factor": DURATION_S / wall6,
              "share_pressure_forces": tp.total / wall6, "pressure_forces_calls": tp.calls,
              "pressure_forces_us_per_call": 1e6 * tp.total / max(tp.calls, 1),
              "share_station_wave": tw.total / wall6, "share_roll_damping": td.total / wall6,
              "share_memory": (tm1.total + tm2.total) / wall6,
              "memory_us_per_step": 1e6 * (tm1.total + tm2.total) / max(tm1.calls, 1),
              "6dof_steady_roll_deg": math.degrees(float(ds6["steady_amplitude"][0])),
              "6dof_settled": bool(ds6["settled"][0]), "6dof_capsized": bool(ds6["capsized"][0]),
              "6dof_roll_amplitude_last_quarter_deg": math.degrees(_amp(ds6["roll"].values[0]))})

    # --- the 3dof and gz rungs in the same wave
    sim3 = HullSimulator(ship, "3dof", roll_damping=damping(wave), radiation_model=rad)
    t0 = time.perf_counter()
    sim3.simulate(wave, duration_s=300.0)
    m["3dof_s_per_simulated_s"] = (time.perf_counter() - t0) / 300.0
    gz = GZSimulator(ship, roll_damping=damping(wave), radiation_model=rad)
    t0 = time.perf_counter()
    gz.table(wave)
    m["gz_table_s"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    gz.simulate(wave, duration_s=30.0)  # warm-up: numba compiles the loop once (cached on disk after)
    m["gz_first_call_s"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    dsg = gz.simulate(wave, duration_s=DURATION_S)
    wall_gz = time.perf_counter() - t0
    m.update({"gz_wall_s": wall_gz, "gz_s_per_simulated_s": wall_gz / DURATION_S,
              "gz_speedup_over_6dof": wall6 / wall_gz,
              "gz_speedup_incl_table": wall6 / (wall_gz + m["gz_table_s"]),
              "gz_steady_roll_deg": math.degrees(float(dsg["steady_amplitude"][0]))})

    # --- the eight Table 2 runs in one batch (all 0 kn: one radiation model, one speed)
    waves = [RegularWave(h, r * lpp) for _, r, h in TABLE2]
    t0 = time.perf_counter()
    dsb = sim6.simulate(waves=waves, roll_damping=[damping(w) for w in waves], duration_s=DURATION_S)
    wall_b = time.perf_counter() - t0
    m.update({"table2_batch_wall_s": wall_b, "table2_batch_dt_s": float(dsb.attrs["dt_s"]),
              "table2_steady_roll_deg": {str(t): math.degrees(float(a)) for (t, _, _), a in
                                         zip(TABLE2, dsb["steady_amplitude"].values)},
              "table2_capsized": {str(t): bool(c) for (t, _, _), c in zip(TABLE2, dsb["capsized"].values)}})

    # --- step-size study
    study = {}
    ref = None
    for dt in STEPS:
        t0 = time.perf_counter()
        ds = sim6.simulate(wave, duration_s=STEP_STUDY_S, dt_s=dt, sample_dt_s=0.5)
        wall = time.perf_counter() - t0
        roll = ds["roll"].values[0]
        if ref is None:
            ref = roll
        n = min(ref.size, roll.size)
        study[str(dt)] = {"wall_s": wall, "roll_amplitude_deg": math.degrees(_amp(roll)),
                          "heave_amplitude_m": float(ds["heave_amplitude"][0]),
                          "pitch_amplitude_deg": math.degrees(float(ds["pitch_amplitude"][0])),
                          "roll_rms_diff_from_finest_deg": math.degrees(float(np.sqrt(np.mean((roll[:n] - ref[:n])**2)))),
                          "capsized": bool(ds["capsized"][0])}
    m["step_study"] = study

    passed = bool(wall6 <= TARGET_6DOF_S and wall_b <= TARGET_BATCH_S and m["gz_speedup_over_6dof"] >= TARGET_GZ_SPEEDUP)
    steps = "; ".join(f"dt {k}: roll {v['roll_amplitude_deg']:.2f} deg, heave {v['heave_amplitude_m']:.3f} m, "
                      f"pitch {v['pitch_amplitude_deg']:.2f} deg, rms diff {v['roll_rms_diff_from_finest_deg']:.3f} deg"
                      for k, v in study.items())
    details = (f"6dof 1500 s in {wall6:.1f} s (target {TARGET_6DOF_S:g}; dt {m['6dof_dt_s']:.3f} s, "
               f"x{m['6dof_real_time_factor']:.0f} real time; pressure {100 * m['share_pressure_forces']:.0f} %, "
               f"station_wave {100 * m['share_station_wave']:.0f} %, roll damping {100 * m['share_roll_damping']:.0f} %, memory {100 * m['share_memory']:.0f} %); "
               f"Table 2 batch of 8 in {wall_b:.1f} s (target {TARGET_BATCH_S:g}); gz x{m['gz_speedup_over_6dof']:.0f} "
               f"faster (target {TARGET_GZ_SPEEDUP:g}); s per simulated s: gz {m['gz_s_per_simulated_s']:.4f}, "
               f"3dof {m['3dof_s_per_simulated_s']:.4f}, 6dof {m['6dof_s_per_simulated_s']:.4f}; "
               f"radiation model build {m['radiation_model_build_s']:.1f} s; step study ({STEP_STUDY_S:g} s): {steps}")
    return {"name": "hull_simulator_6dof", "value": wall6, "unit": "s", "target": TARGET_6DOF_S, "passed": passed,
            "details": details, "metrics": m}


if __name__ == "__main__":  # pragma: no cover
    import json

    r = run()
    print(json.dumps(r, indent=1, default=float))
