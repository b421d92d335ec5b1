"""Which components of a head sea drive the C11's parametric roll on the 6dof rung (issue 22 §3, a follow-up).

The head-sea state of ``scripts/grim_separation.py`` (JONSWAP Hs 10 m, Tp 12 s, γ 3.3, 200
components, heading 180°, 10 kn, decay damping of the zero-speed records, 1 800 s, statistics
after 300 s) on the 6dof rung: the whole sea, Grim's effective wave of it
(:mod:`rollkit.dynamics.grim_forces`), and the sea with its components filtered by wave length
(amplitudes of the others set to zero; the same phases and frequencies). Prints the standard
deviations of roll, heave and pitch per seed. Synthetic seas on the reconstructed hull.

Usage: ``python scripts/head_sea_components.py [--seeds 1 2]``
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", type=int, nargs="+", default=[1, 2])
    p.add_argument("--duration-s", type=float, default=1800.0)
    args = p.parse_args(argv)

    import numpy as np

    from rollkit.analysis import decay
    from rollkit.analysis.table2 import decay_coefficients
    from rollkit.core import io
    from rollkit.core.seas import IrregularSea, irregular_sea
    from rollkit.core.spectra import jonswap
    from rollkit.core.units import KNOT_M_S
    from rollkit.dynamics.grim_forces import grim_forces
    from rollkit.dynamics.hull import HullSimulator
    from rollkit.dynamics.ladder import roll_damping_for
    from rollkit.hydrodynamics.retardation import RadiationModel
    from rollkit.ship import load_ship

    ship = load_ship(REPO / "data" / "c11" / "ship.json")
    speed = 10 * KNOT_M_S
    rad = RadiationModel.from_ship(ship, speed)
    records = sorted((REPO / "data" / "c11" / "decay").glob("c11_0kn_run*.csv"))
    coef = decay_coefficients(decay.fit_decay([io.read_record(r) for r in records]))

    def stds(sea, forces=None):
        sim = HullSimulator(ship, "6dof", speed_m_s=speed, radiation_model=rad, forces=forces)
        sim.roll_damping = roll_damping_for("decay", ship, rad, omega=sim.natural_frequencies()["roll"],
                                            speed_m_s=speed, coefficients=coef, simulator=sim)
        ds = sim.simulate(sea, duration_s=args.duration_s, analyse=False)
        m = ds["time"].values > 300.0
        return (math.degrees(float(ds["roll"].values[0][m].std())), float(ds["heave"].values[0][m].std()),
                math.degrees(float(ds["pitch"].values[0][m].std())))

    print("| seed | sea on the 6dof rung | share of m0 | roll std [deg] | heave std [m] | pitch std [deg] |")
    print("| --- | --- | --- | --- | --- | --- |")
    for seed in args.seeds:
        sea = irregular_sea(jonswap(10.0, 12.0), components=200, seed=seed, heading_rad=math.pi)
        lam = 2 * math.pi / sea.k_rad_m
        m0 = float(np.sum(sea.amplitude_m ** 2))
        cases = [("the whole sea", sea, None, 1.0),
                 ("Grim's wave of it", sea, grim_forces(rung="6dof", speed_m_s=speed), 1.0)]
        for label, keep in (("only lambda >= Lpp", lam >= ship.lpp_m), ("only lambda >= 0.6 Lpp", lam >= 0.6 * ship.lpp_m),
                            ("only lambda < 0.6 Lpp", lam < 0.6 * ship.lpp_m)):
            a = sea.amplitude_m * keep
            cases.append((label, IrregularSea(a, sea.omega_rad_s, sea.heading_rad, sea.phase_rad,
                                              metadata=sea.metadata), None, float(np.sum(a ** 2)) / m0))
        for label, s, forces, share in cases:
            r, h, pt = stds(s, forces)
            print(f"| {seed} | {label} | {share:.0%} | {r:.2f} | {h:.2f} | {pt:.2f} |", flush=True)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
