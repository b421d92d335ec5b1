"""Which Table 2 conclusions are the reconstruction's, and which survive its uncertainty.

The C11 lines are not public: the hull of :mod:`rollkit.geometry.c11` is a reconstruction, and
its own choices — above all the flare above the waterline and the bilge radius — shape the GZ
curve, hence the parametric roll amplitudes. Issue 12 asks for the Table 2 comparison under
variants of what is uncertain and for a table of the conclusions that hold in every variant.

:data:`DEFAULT_VARIANTS` (:class:`Variant`), each against the committed C11:

- flare: bow/stern 25°/30° (less) and 50°/55° (more), against 40°/45°;
- bilge: midship superellipse exponent 6 (rounder bilge, C_M lower) and 14 (sharper), against 9;
  the hull is re-tuned to the displacement each time;
- GM 1.993 m instead of 0.993 m (the other reading of Table 1), with the kxx that keeps
  T44 = 22.78 s and with the kxx fixed (the period then shortens);
- bilge keels removed and doubled in breadth (Ikeda's bilge-keel component; the decay records
  do not move);
- the viscous damping scaled by 0.7 and 1.3;
- the wave height scaled by 0.9 and 1.1;
- the free surface: no Smith effect (hydrostatic pressure up to the wave surface) on the gz rung.

:func:`run_sensitivity` runs the Table 2 tests for each variant and damping model on one rung
(the ``gz`` rung by default: a variant costs its GZ tables and a coarse radiation model, a
few seconds) through :class:`rollkit.analysis.table2.Table2Runner`; :func:`conclusions`
evaluates a list of statements on every variant and says where each holds.

What is measured: the Table 2 amplitudes. What is reconstructed: the hull and every variant of
it. What is synthetic: the decay records behind the ``decay`` model.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import xarray as xr

from rollkit.analysis.table2 import Table2Runner, scale_damping, score_amplitudes
from rollkit.datasets.c11 import c11_variant
from rollkit.geometry.c11 import C11, C11_FORM, C11Form
from rollkit.hydrodynamics.retardation import RadiationModel
from rollkit.ship import Ship

__all__ = ["CONCLUSIONS", "DEFAULT_VARIANTS", "Variant", "conclusions", "run_sensitivity", "variant_ship"]

#: radiation frequencies for the variants [rad/s]: the gz rung needs A44, B44 at ω_e/2 only
#: (0.19–0.27 rad/s for Table 2) and at the natural frequency (0.27 rad/s); 20 points over
#: 0.1–1.6 rad/s (roll's A44, B44 are smooth there; the 3dof/6dof rungs' memory would want the
#: package's dense grid: pass ``radiation_omega``)
VARIANT_OMEGA = np.linspace(0.1, 1.6, 20)


@dataclass(frozen=True)
class Variant:
    """One variant of the uncertain inputs (defaults: the committed C11 and the paper's tests).

    Attributes
    ----------
    name : str
        Short label.
    group : str
        What is varied (flare, bilge, GM, bilge keels, damping, wave height, free surface).
    form : C11Form
        Flare and bilge of the rebuilt hull.
    gm_m : float
        Metacentric height [m].
    keep_t44 : bool
        Re-tune kxx to keep T44 = 22.78 s (True) or keep the committed ship's kxx.
    bilge_keel_scale : float
        Bilge-keel breadth factor.
    damping_scale : float
        Factor on the viscous roll damping of every model.
    wave_height_scale : float
        Factor on the Table 2 wave heights.
    smith : bool
        Smith effect (dynamic pressure decay) in the restoring in waves.
    """

    name: str
    group: str = "base"
    form: C11Form = C11_FORM
    gm_m: float = C11.gm_m
    keep_t44: bool = True
    bilge_keel_scale: float = 1.0
    damping_scale: float = 1.0
    wave_height_scale: float = 1.0
    smith: bool = True
    description: str = field(default="", compare=False)

    @property
    def rebuilds_ship(self) -> bool:
        """Whether the variant needs another hull or loading than the committed ship."""
        return (self.form != C11_FORM or self.gm_m != C11.gm_m or not self.keep_t44
                or self.bilge_keel_scale != 1.0)


DEFAULT_VARIANTS: tuple[Variant, ...] = (
    Variant("base", description="the committed reconstruction"),
    Variant("flare 25/30", "flare", C11Form(bow_flare_deg=25.0, stern_flare_deg=30.0),
            description="less flare: bow 25 deg, stern 30 deg (base 40/45)"),
    Variant("flare 50/55", "flare", C11Form(bow_flare_deg=50.0, stern_flare_deg=55.0),
            description="more flare: bow 50 deg, stern 55 deg"),
    Variant("bilge n 6", "bilge", C11Form(n_midship=6.0), description="rounder bilge (midship exponent 6, base 9)"),
    Variant("bilge n 14", "bilge", C11Form(n_midship=14.0), description="sharper bilge (midship exponent 14)"),
    Variant("GM 1.993, T44 kept", "GM", gm_m=1.993, description="GM 1.993 m, kxx re-tuned for T44 = 22.78 s"),
    Variant("GM 1.993, kxx fixed", "GM", gm_m=1.993, keep_t44=False,
            description="GM 1.993 m with the committed kxx (shorter period)"),
    Variant("no bilge keels", "bilge keels", bilge_keel_scale=0.0, description="bilge keels removed (Ikeda only)"),
    Variant("bilge keels x2", "bilge keels", bilge_keel_scale=2.0, description="bilge keels twice as broad (Ikeda only)"),
    Variant("damping x0.7", "damping", damping_scale=0.7, description="viscous roll damping x 0.7"),
    Variant("damping x1.3", "damping", damping_scale=1.3, description="viscous roll damping x 1.3"),
    Variant("H x0.9", "wave height", wave_height_scale=0.9, description="wave heights x 0.9"),
    Variant("H x1.1", "wave height", wave_height_scale=1.1, description="wave heights x 1.1"),
    Variant("no Smith effect", "free surface", smith=False,
            description="hydrostatic pressure up to the wave surface (no exponential decay)"),
)


def variant_ship(variant: Variant, base: Ship) -> Ship:
    """The ship of a variant: ``base`` itself unless the hull or the loading changes."""
    if not variant.rebuilds_ship:
        return base
    p = dataclasses.replace(C11, gm_m=float(variant.gm_m))
    return c11_variant(variant.form, p, kxx_m=None if variant.keep_t44 else float(base.kxx_m),
                       bilge_keel_scale=variant.bilge_keel_scale, name=f"C11 (reconstructed, {variant.name})")


def _variant_row(v: Variant, base: Ship, base_rad: RadiationModel, omega: np.ndarray, decay: dict,
                 duration_s: float, gz: dict, models: list, rung: str) -> dict:
    """Table 2 of one variant (:func:`run_sensitivity`), as plain arrays."""
    from rollkit.dynamics.ladder import response_frequency

    ship = variant_ship(v, base)
    rad = base_rad if ship is base else RadiationModel.from_ship(ship, 0.0, omega=omega)
    runner = Table2Runner(ship, rad, decay=decay, duration_s=duration_s, gz_options={**gz, "smith": v.smith})
    if v.wave_height_scale != 1.0:
        runner.waves = [dataclasses.replace(w, height_m=w.height_m * v.wave_height_scale) for w in runner.waves]
    nt = len(runner.waves)
    runs = [(i, scale_damping(runner.dampings(m, rung)[i], v.damping_scale)) for m in models for i in range(nt)]
    res = runner.run(rung, runs)
    amp = np.where(res["capsized"], runner.capsize_angle, res["amplitude"]).reshape(len(models), nt)
    amp = np.nan_to_num(amp, nan=0.0)
    measured = runner.measured["measured_amplitude"].values
    sc = score_amplitudes(amp, measured, capsized=res["capsized"].reshape(len(models), nt),
                          onset_found=res["onset_found"].reshape(len(models), nt),
                          capsize_angle_rad=runner.capsize_angle)
    t44 = 2 * math.pi / response_frequency(ship, rad, None, 0.0)
    return {"amplitude": amp, "error": sc["error"], "excited": sc["excited"],
            "capsized": res["capsized"].reshape(len(models), nt), "mae": sc["mae"],
            "mean_error": sc["error"].mean(axis=-1), "n_not_excited": sc["n_not_excited"],
            "gm": float(ship.gm_m), "kxx": float(ship.kxx_m), "natural_roll_period": t44,
            "measured": measured, "tests": runner.tests}


def run_sensitivity(base: Ship, decay: Mapping[str, float], *, variants: Sequence[Variant] = DEFAULT_VARIANTS,
                    models: Sequence[str] = ("ikeda", "decay"), rung: str = "gz", duration_s: float = 1000.0,
                    radiation_model: RadiationModel | None = None, gz_options: Mapping | None = None,
                    radiation_omega: np.ndarray | None = None, workers: int = 1,
                    progress: Callable[[int, int, str], None] | None = None) -> xr.Dataset:
    """Table 2 under every variant, for each damping model, on one rung.

    Parameters
    ----------
    base : Ship
        The committed C11 (``load_ship("data/c11/ship.json")``).
    decay : mapping
        Decay coefficients (:func:`rollkit.analysis.table2.decay_coefficients`) for the ``decay``
        model; the same records in every variant (they are measurements of the real ship).
    variants : sequence of Variant
    models : sequence of str
        Damping models (no ``blended``: its iteration would multiply the cost).
    rung : {"gz", "3dof", "6dof"}
    duration_s : float
        Simulated time per run [s].
    radiation_model : RadiationModel, optional
        The base ship's (else built on ``radiation_omega``); rebuilt ships get their own.
    radiation_omega : numpy.ndarray, optional
        Frequencies of the variants' radiation models [rad/s] (default :data:`VARIANT_OMEGA`).
    gz_options : mapping, optional
        For the gz rung (default 2° heel steps, 24 crest positions).
    workers : int
        Processes to spread the variants over (1: in this process; 2 uses both cores of this
        machine, the variants being independent).
    progress : callable, optional
        ``progress(i, n, name)`` before each variant (with ``workers > 1``: after each, in the
        order they finish).

    Returns
    -------
    xarray.Dataset
        Over ``variant``, ``model``, ``test``: ``amplitude`` [rad], ``error`` [rad], ``excited``,
        ``capsized``; over ``variant``, ``model``: ``mae`` [rad], ``mean_error`` [rad],
        ``n_not_excited``; per variant ``group``, ``description``, ``gm``, ``kxx`` [m],
        ``natural_roll_period`` [s]; per test ``measured_amplitude`` [rad].
    """
    models = list(models)
    if "blended" in models:
        raise ValueError("run_sensitivity: 'blended' is not supported (its iteration multiplies the cost)")
    if not variants:
        raise ValueError("run_sensitivity: no variants")
    gz = {"heel_step_deg": 2.0, "n_crest": 24, **dict(gz_options or {})}
    omega = VARIANT_OMEGA if radiation_omega is None else np.asarray(radiation_omega, float)
    base_rad = radiation_model if radiation_model is not None else RadiationModel.from_ship(base, 0.0, omega=omega)
    args = (base, base_rad, omega, dict(decay), float(duration_s), gz, models, rung)
    if workers > 1 and len(variants) > 1:
        import concurrent.futures as cf
        import multiprocessing as mp

        rows = [None] * len(variants)
        with cf.ProcessPoolExecutor(max_workers=int(workers), mp_context=mp.get_context("fork")) as pool:
            futures = {pool.submit(_variant_row, v, *args): n for n, v in enumerate(variants)}
            for done, fut in enumerate(cf.as_completed(futures)):
                rows[futures[fut]] = fut.result()
                if progress is not None:
                    progress(done + 1, len(variants), variants[futures[fut]].name)
    else:
        rows = []
        for n, v in enumerate(variants):
            if progress is not None:
                progress(n, len(variants), v.name)
            rows.append(_variant_row(v, *args))
    names = [v.name for v in variants]
    dims3, dims2 = ("variant", "model", "test"), ("variant", "model")
    ds = xr.Dataset(
        {"amplitude": (dims3, np.stack([r["amplitude"] for r in rows])),
         "error": (dims3, np.stack([r["error"] for r in rows])),
         "excited": (dims3, np.stack([r["excited"] for r in rows])),
         "capsized": (dims3, np.stack([r["capsized"] for r in rows])),
         "mae": (dims2, np.stack([r["mae"] for r in rows])),
         "mean_error": (dims2, np.stack([r["mean_error"] for r in rows])),
         "n_not_excited": (dims2, np.stack([r["n_not_excited"] for r in rows]).astype(int)),
         "group": ("variant", [v.group for v in variants]),
         "description": ("variant", [v.description or v.name for v in variants]),
         "gm": ("variant", [r["gm"] for r in rows]), "kxx": ("variant", [r["kxx"] for r in rows]),
         "natural_roll_period": ("variant", [r["natural_roll_period"] for r in rows]),
         "measured_amplitude": ("test", rows[0]["measured"])},
        coords={"variant": names, "model": models, "test": rows[0]["tests"]},
        attrs={"rung": rung, "duration_s": float(duration_s),
               "measured": "Table 2 steady roll amplitudes (paper)", "reconstructed": "the hull and its variants",
               "synthetic": "the decay records behind the decay model"})
    units = {"amplitude": ("rad", "simulated steady roll amplitude (capsize scored as the capsize angle)"),
             "error": ("rad", "simulated minus measured steady roll amplitude"),
             "excited": ("1", "parametric roll excited (grew to at least 1 deg, or capsized)"),
             "capsized": ("1", "capsized"), "mae": ("rad", "mean absolute error over the tests"),
             "mean_error": ("rad", "mean error over the tests (negative: under-predicted)"),
             "n_not_excited": ("1", "tests not excited"), "group": ("1", "what the variant varies"),
             "description": ("1", "the variant"), "gm": ("m", "metacentric height"),
             "kxx": ("m", "dry roll radius of gyration"),
             "natural_roll_period": ("s", "natural roll period with strip theory's added inertia"),
             "measured_amplitude": ("rad", "measured steady roll amplitude (Table 2)"),
             "variant": ("1", "variant"), "model": ("1", "damping model"), "test": ("1", "Table 2 test")}
    for k, (u, ln) in units.items():
        ds[k].attrs.update(units=u, long_name=ln)
    return ds


def _mae_below(model: str, deg: float) -> Callable[[xr.Dataset], np.ndarray]:
    return lambda ds: ds["mae"].sel(model=model).values < math.radians(deg)


#: statements evaluated on every variant: (text, predicate over the Dataset -> bool per variant)
CONCLUSIONS: tuple[tuple[str, Callable[[xr.Dataset], np.ndarray]], ...] = (
    ("the decay-based model has a lower MAE than Ikeda's",
     lambda ds: ds["mae"].sel(model="decay").values < ds["mae"].sel(model="ikeda").values),
    ("Ikeda's model under-predicts on average (mean error < 0)",
     lambda ds: ds["mean_error"].sel(model="ikeda").values < 0),
    ("the decay-based model under-predicts on average (mean error < 0)",
     lambda ds: ds["mean_error"].sel(model="decay").values < 0),
    ("Ikeda's model leaves at least one test unexcited",
     lambda ds: ds["n_not_excited"].sel(model="ikeda").values >= 1),
    ("the decay-based model excites every test",
     lambda ds: ds["n_not_excited"].sel(model="decay").values == 0),
    ("the decay-based model's MAE is below 10 deg", _mae_below("decay", 10.0)),
    ("no test capsizes", lambda ds: ~ds["capsized"].any(dim=("model", "test")).values),
)


def conclusions(ds: xr.Dataset, statements=CONCLUSIONS) -> xr.Dataset:
    """Each statement on each variant, and whether it survives every variant.

    Returns
    -------
    xarray.Dataset
        ``holds`` over (``statement``, ``variant``) and ``survives`` over ``statement`` (True
        when it holds in every variant), ``fails_in`` (the variants where it does not).
    """
    models = set(ds["model"].values.tolist())
    usable = [(t, f) for t, f in statements
              if not (("decay" in t and "decay" not in models) or ("Ikeda" in t and "ikeda" not in models))]
    if not usable:
        raise ValueError("conclusions: no statement applies to the models of this Dataset")
    holds = np.array([np.asarray(f(ds), bool) for _, f in usable])
    names = ds["variant"].values
    out = xr.Dataset({"holds": (("statement", "variant"), holds), "survives": ("statement", holds.all(axis=1)),
                      "fails_in": ("statement", [", ".join(names[~h]) or "-" for h in holds])},
                     coords={"statement": [t for t, _ in usable], "variant": names})
    out["holds"].attrs.update(units="1", long_name="the statement holds in the variant")
    out["survives"].attrs.update(units="1", long_name="the statement holds in every variant")
    out["fails_in"].attrs.update(units="1", long_name="variants where the statement does not hold")
    return out
