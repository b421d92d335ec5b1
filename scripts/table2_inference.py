"""What Table 2 says about the C11: the leave-one-out inference of notebook 04's section 9.

Runs :func:`rollkit.analysis.inference.leave_one_out` on the measured Table 2
(``data/c11/table2.csv``) and the committed ship file, for one candidate menu and one inference
damping, and writes the result as netCDF (``data/c11/inference/loo_<menu>_<damping>.nc``) and the
ship inferred from all eight tests (``data/c11/inference/<menu>_<damping>.json``, with its offsets
beside it when the hull's form changed). The notebook reads these files; this script regenerates
them (minutes per menu: eight diagnoses and sixteen held-out runs per damping).

Usage (from the repository root)::

    python scripts/table2_inference.py --menu physical [--damping ikeda | decay | FILE.json]
        [--predict ikeda,blended,decay] [--decay-coefficients FILE.json]
    python scripts/table2_inference.py --menu physical --repredict decay   # stored folds, more dampings

``--predict decay`` without ``--decay-coefficients`` takes the decay damping from synthetic decays
at each fold ship's own calm period (:func:`rollkit.lab.decay.synthetic_decay_coefficients`).
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "data" / "c11" / "inference"


def main(argv: list[str] | None = None) -> int:
    from rollkit.analysis.inference import FULL, PHYSICAL, leave_one_out
    from rollkit.analysis.table2 import read_table2
    from rollkit.core.io import write_netcdf
    from rollkit.lab.decay import synthetic_decay_coefficients

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--menu", choices=("physical", "full"), default="physical")
    ap.add_argument("--damping", default="ikeda",
                    help="ikeda, decay (the committed 0 kn decays' fit) or a coefficient file nu/alpha/beta/omega (JSON)")
    ap.add_argument("--predict", default="ikeda", help="dampings of the held-out runs, comma-separated")
    ap.add_argument("--decay-coefficients", default=None, help="coefficients for --predict decay (JSON)")
    ap.add_argument("--ship", default=str(ROOT / "data" / "c11" / "ship.json"))
    ap.add_argument("--duration-s", type=float, default=1200.0)
    ap.add_argument("--repredict", default=None,
                    help="add held-out predictions with these dampings to the stored folds (no refit), comma-separated")
    a = ap.parse_args(argv)
    coef, tag = None, "ikeda"
    if a.damping == "decay":   # the committed 0 kn decay records (SYNTHETIC), fitted as notebook 01 fits them
        from rollkit.analysis.decay import fit_decay
        from rollkit.analysis.table2 import decay_coefficients
        from rollkit.core.io import read_record

        records = [read_record(p) for p in sorted((ROOT / "data" / "c11" / "decay").glob("c11_0kn_run*.csv"))]
        coef, tag = decay_coefficients(fit_decay(records, ode=False)), "decay"
    elif a.damping != "ikeda":
        coef = json.loads(Path(a.damping).read_text())
        tag = Path(a.damping).stem
    pcoef = json.loads(Path(a.decay_coefficients).read_text()) if a.decay_coefficients else coef
    menu = PHYSICAL if a.menu == "physical" else FULL
    OUT.mkdir(parents=True, exist_ok=True)
    if a.repredict:
        import xarray as xr

        from rollkit.analysis.inference import predict_folds

        path = OUT / f"loo_{a.menu}_{tag}.nc"
        ds = predict_folds(xr.load_dataset(path), a.ship, read_table2(), a.repredict.split(","), coefficients=pcoef,
                           duration_s=a.duration_s, decay_source=synthetic_decay_coefficients)
        write_netcdf(ds, path)
        print(ds[["predicted", "error", "rolls", "compared_branch"]].to_dataframe())
        return 0
    with tempfile.TemporaryDirectory() as tmp:
        ds = leave_one_out(a.ship, read_table2(), candidates=menu,
                           roll_damping="ikeda" if coef is None else "coefficients", coefficients=coef,
                           predict_damping=a.predict.split(","), predict_coefficients=pcoef,
                           duration_s=a.duration_s, ship_dir=tmp, progress=lambda m: print(m, flush=True),
                           decay_source=synthetic_decay_coefficients)
        ds.attrs["inference_damping"] = {"ikeda": "ikeda", "decay": "decay: the fit of data/c11/decay/c11_0kn_run*.csv "
                                         "(SYNTHETIC, T44 22.78 s)"}.get(tag, f"coefficient file {a.damping}")
        ds.attrs["ship"] = str(Path(a.ship).relative_to(ROOT)) if Path(a.ship).is_relative_to(ROOT) else a.ship
        write_netcdf(ds, OUT / f"loo_{a.menu}_{tag}.nc")
        src = Path(tmp) / "fold_all.json"
        if src.exists():
            data = json.loads(src.read_text())
            name = f"{a.menu}_{tag}"
            if not data["hull"].startswith("fold_"):
                data["hull"] = str(Path("..") / "hull_offsets.csv")
            else:
                shutil.copy(Path(tmp) / data["hull"], OUT / f"{name}_offsets.csv")
                data["hull"] = f"{name}_offsets.csv"
            (OUT / f"{name}.json").write_text(json.dumps(data, indent=2) + "\n")
    print(ds[["cause", "named", "measured", "predicted", "error", "rolls", "compared_branch"]].to_dataframe())
    return 0


if __name__ == "__main__":
    sys.exit(main())
