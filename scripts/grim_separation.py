"""Grim's effective wave against the 6dof rung over several sea states, the cause of the gap separated.

For each sea state the same seeded realisations run on three rungs (:func:`rollkit.lab.sea_state.compare_rungs`):

- ``gz``: Grim's effective wave, GZ quasi-static in it, roll the only dynamic motion;
- ``6dof-grim``: the 6dof rung with its pressure in Grim's effective wave (:mod:`rollkit.dynamics.grim_forces`);
- ``6dof``: the 6dof rung in the sea itself.

``gz`` against ``6dof-grim`` is the dynamics (free heave, pitch, sway, yaw; radiation memory),
``6dof-grim`` against ``6dof`` the wave (what a single wave of length Lpp leaves out). Everything is
synthetic (seeded realisations of model spectra) on the reconstructed C11 hull.

Usage::

    python scripts/grim_separation.py [--realisations 3] [--duration-s 1800] [--damping decay] [--out study.nc]

Prints a markdown table (roll standard deviation and largest roll per rung, mean over the
realisations, and the two ratios) and writes the per-realisation numbers to ``--out``.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from dataclasses import replace
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
#: (Hs [m], Tp [s], heading [deg], speed [kn]) of the study
SEA_STATES = [(6.0, 11.5, 0.0, 0.0), (8.0, 11.5, 0.0, 0.0), (8.0, 13.0, 0.0, 0.0), (10.0, 12.0, 180.0, 10.0)]
RUNGS = ["gz", "6dof-grim", "6dof"]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--realisations", type=int, default=3)
    p.add_argument("--duration-s", type=float, default=1800.0)
    p.add_argument("--damping", default="decay", choices=["none", "ikeda", "decay"])
    p.add_argument("--components", type=int, default=200)
    p.add_argument("--out", default=None, help="netCDF of the per-realisation numbers")
    args = p.parse_args(argv)

    import numpy as np
    import xarray as xr

    from rollkit.analysis import decay
    from rollkit.analysis.table2 import decay_coefficients
    from rollkit.core import io
    from rollkit.core.units import KNOT_M_S
    from rollkit.hydrodynamics.retardation import RadiationModel
    from rollkit.lab.sea_state import SeaSpec, compare_rungs, spectrum_for
    from rollkit.ship import load_ship

    ship = load_ship(REPO / "data" / "c11" / "ship.json")
    coefficients = None
    if args.damping == "decay":
        records = sorted((REPO / "data" / "c11" / "decay").glob("c11_0kn_run*.csv"))
        coefficients = decay_coefficients(decay.fit_decay([io.read_record(r) for r in records]))
    parts = []
    print(f"C11 (reconstructed hull), {args.damping} damping, {args.realisations} x {args.duration_s:.0f} s, "
          f"{args.components} components; synthetic seas")
    print("| Hs [m] | Tp [s] | heading [deg] | speed [kn] | roll std gz / 6dof-grim / 6dof [deg] | "
          "largest gz / 6dof-grim / 6dof [deg] | dynamics: 6dof-grim / gz | wave: 6dof / 6dof-grim | wall [s] |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for hs, tp, heading, speed_kn in SEA_STATES:
        t0 = time.perf_counter()
        speed = speed_kn * KNOT_M_S
        spec = SeaSpec(roll_damping=args.damping, coefficients=coefficients, duration_s=args.duration_s,
                       components=args.components, heading_rad=math.radians(heading), speed_m_s=speed)
        cmp = compare_rungs(ship, spectrum_for("jonswap", hs, tp, 3.3), rungs=RUNGS, realisations=args.realisations,
                            spec=replace(spec), radiation_model=RadiationModel.from_ship(ship, speed))
        std = {r: np.degrees(cmp.roll_std.sel(rung=r).values) for r in RUNGS}
        big = {r: np.degrees(cmp.largest_roll.sel(rung=r).values) for r in RUNGS}
        dyn = std["6dof-grim"] / std["gz"]
        wave = std["6dof"] / std["6dof-grim"]
        wall = time.perf_counter() - t0
        print(f"| {hs:g} | {tp:g} | {heading:g} | {speed_kn:g} | "
              + " / ".join(f"{std[r].mean():.2f}" for r in RUNGS) + " | "
              + " / ".join(f"{big[r].mean():.1f}" for r in RUNGS) + " | "
              + f"{dyn.mean():.2f} ({dyn.min():.2f}-{dyn.max():.2f}) | {wave.mean():.2f} ({wave.min():.2f}-{wave.max():.2f}) "
              + f"| {wall:.0f} |", flush=True)
        parts.append(cmp[["roll_std", "largest_roll"]].expand_dims(sea_state=[f"Hs {hs:g} Tp {tp:g} "
                                                                               f"{heading:g} deg {speed_kn:g} kn"]))
    if args.out:
        ds = xr.concat(parts, dim="sea_state")
        ds.attrs.update(data="synthetic seas on the reconstructed C11 hull", damping=args.damping,
                        realisations=args.realisations, duration_s=args.duration_s)
        io.write_netcdf(ds, args.out)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
