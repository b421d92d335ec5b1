"""The reconstructed C11's loading condition and ship file, built from its hull form
(:mod:`rollkit.geometry.c11`) with the hydrostatics (KG for the published GM) and the strip
theory (dry kxx for the published T44 with the added inertia)."""

from __future__ import annotations

import os

import numpy as np

from rollkit.geometry.c11 import C11, C11_FORM, C11Form, C11Particulars, c11_hull, solve_end_exponent
from rollkit.geometry.hull import Hull

__all__ = ["c11_loading", "c11_variant", "write_c11_ship"]


#: bilge keels of a typical size for a large containership (our assumption): 30 % Lpp long,
#: 0.40 m broad, centred 0.49 Lpp from the AP
BILGE_KEEL_LENGTH_FRACTION = 0.30
BILGE_KEEL_BREADTH_M = 0.40
BILGE_KEEL_X_FRACTION = 0.49


#: pitch and yaw radii of gyration as fractions of Lpp (typical; our assumption)
KYY_FRACTION = 0.25



def c11_loading(hull: Hull, p: C11Particulars = C11) -> dict[str, float]:
    """KG for the stated GM and the dry kxx that gives the stated natural period.

    ``KG = KB + BM - GM``; ``kxx`` solves ``T44 = 2π sqrt((m kxx² + A44(ω0)) / (m g GM))``
    with ``ω0 = 2π / T44`` and the strip-theory (Frank close-fit) added roll inertia about G of
    the free-floating ship, sway free (:func:`rollkit.hydrodynamics.strip.ship.roll_added_inertia`
    with ``sway_free=True``: ``A44,G - A24,G² / (m + A22)``), as the model tests measured it
    and the 6-DOF rung simulates it. (Until the hull rungs existed the roll-only ``A44,G`` was
    used: kxx 8.938 m; the sway-free inertia gives 9.104 m, +1.9 %; with sway held, as on the
    3dof rung, the period is then 23.05 s.)

    Parameters
    ----------
    hull : Hull
        The reconstructed hull.
    p : C11Particulars, optional
        Published particulars (draught [m], GM [m], roll period T44 [s], density [kg/m³]).

    Returns
    -------
    dict
        ``kg_m`` [m], ``kxx_m`` (dry, about G) [m], ``kxx_wet_m`` (added inertia included)
        [m], ``a44_kg_m2`` [kg m²], ``kb_m``, ``bm_m``, ``lcb_m`` [m], ``omega0`` [rad/s],
        ``mass_kg`` [kg].
    """
    from rollkit.hydrostatics.static import upright_hydrostatics
    from rollkit.ship import Ship
    from rollkit.hydrodynamics.strip.ship import roll_added_inertia

    h = upright_hydrostatics(hull, p.draft_m, trim_m=0.0, lpp_m=p.lpp_m, rho=p.rho_kg_m3)
    kb, bm = float(h["kb"]), float(h["bm"])
    kg = kb + bm - p.gm_m
    mass = float(h["mass"])
    omega0 = 2.0 * np.pi / p.t44_s
    # the inertia radii do not enter the added inertia: placeholders until kxx is known
    ship = Ship(name="C11", hull=hull, lpp_m=p.lpp_m, draft_m=p.draft_m, kg_m=kg, kxx_m=1.0, kyy_m=1.0,
                kzz_m=1.0, rho_kg_m3=p.rho_kg_m3)
    a44 = roll_added_inertia(ship, omega0, sway_free=True)
    total = (p.t44_s / (2 * np.pi)) ** 2 * mass * 9.81 * p.gm_m
    if total <= a44:
        raise ValueError(f"C11: the added roll inertia {a44:.3g} kg m² exceeds the inertia T44 allows ({total:.3g})")
    return {
        "kg_m": kg, "kxx_m": float(np.sqrt((total - a44) / mass)), "kxx_wet_m": float(np.sqrt(total / mass)),
        "a44_kg_m2": a44, "kb_m": kb, "bm_m": bm, "lcb_m": float(h["lcb"]), "omega0": omega0,
        "mass_kg": mass,
    }


def write_c11_ship(directory: str | os.PathLike[str], p: C11Particulars = C11) -> dict[str, float]:
    """Write ``hull_offsets.csv`` and ``ship.json`` of the reconstructed C11 (atomically).

    Parameters
    ----------
    directory : path-like
        Destination folder (``data/c11`` in the repository); created if missing.
    p : C11Particulars, optional
        Published particulars to match (default :data:`C11`).

    Returns
    -------
    dict
        The loading (:func:`c11_loading`: ``kg_m`` [m], ``kxx_m`` [m], ...) plus the tuned
        form parameter ``n_end`` [-].
    """
    import json
    from pathlib import Path

    from rollkit.geometry.hull import write_offsets
    from rollkit.core.io import _atomic_write

    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    n_end = solve_end_exponent(p)
    hull = c11_hull(n_end, p=p)
    load = c11_loading(hull, p)
    write_offsets(hull, directory / "hull_offsets.csv")
    ship = {
        "name": "C11 (reconstructed)",
        "hull": "hull_offsets.csv",
        "lpp_m": p.lpp_m,
        "draft_m": p.draft_m,
        "trim_m": 0.0,
        "kg_m": round(load["kg_m"], 4),
        "kxx_m": round(load["kxx_m"], 4),
        "kyy_m": round(KYY_FRACTION * p.lpp_m, 2),
        "kzz_m": round(KYY_FRACTION * p.lpp_m, 2),
        "bilge_keels": {
            "length_m": round(BILGE_KEEL_LENGTH_FRACTION * p.lpp_m, 2),
            "breadth_m": BILGE_KEEL_BREADTH_M,
            "x_m": round(BILGE_KEEL_X_FRACTION * p.lpp_m, 2),
        },
        "rho_kg_m3": p.rho_kg_m3,
        "g_m_s2": 9.81,
        "displacement_t": p.displacement_t,
        "gm_m": p.gm_m,
    }
    text = json.dumps(ship, indent=2) + "\n"
    _atomic_write(directory / "ship.json", lambda tmp: Path(tmp).write_text(text))
    return {**load, "n_end": n_end}


def c11_variant(form: C11Form = C11_FORM, p: C11Particulars = C11, *, kxx_m: float | None = None,
                bilge_keel_scale: float = 1.0, name: str | None = None):
    """A variant of the reconstructed C11 as a :class:`rollkit.ship.Ship` in memory.

    The hull is rebuilt with ``form`` (flare, bilge) and re-tuned to the displacement; the
    loading gives the particulars' GM (``p.gm_m``) and, unless ``kxx_m`` is given, the kxx that
    keeps ``p.t44_s`` (:func:`c11_loading`); ``kxx_m`` fixes the dry roll radius instead (the
    period then moves). The bilge keels are the ship file's, their breadth times
    ``bilge_keel_scale``. The defaults rebuild the committed ``data/c11`` ship (within the file's
    rounding).

    Parameters
    ----------
    form : C11Form, optional
    p : C11Particulars, optional
        Particulars (e.g. ``dataclasses.replace(C11, gm_m=1.993)``).
    kxx_m : float, optional
        Dry roll radius of gyration [m] (None: tuned for ``p.t44_s``).
    bilge_keel_scale : float, optional
        Bilge-keel breadth factor (0: none).
    name : str, optional

    Returns
    -------
    rollkit.ship.Ship
    """
    from rollkit.ship import BilgeKeels, Ship

    if not (np.isfinite(bilge_keel_scale) and bilge_keel_scale >= 0):
        raise ValueError(f"bilge_keel_scale must be >= 0, got {bilge_keel_scale!r}")
    hull = c11_hull(p=p, form=form)
    load = c11_loading(hull, p)
    kxx = load["kxx_m"] if kxx_m is None else float(kxx_m)
    if not (np.isfinite(kxx) and kxx > 0):
        raise ValueError(f"kxx_m must be > 0 [m], got {kxx_m!r}")
    keels = BilgeKeels(round(BILGE_KEEL_LENGTH_FRACTION * p.lpp_m, 2), BILGE_KEEL_BREADTH_M * bilge_keel_scale,
                       round(BILGE_KEEL_X_FRACTION * p.lpp_m, 2))
    return Ship(name=name or "C11 (reconstructed, variant)", hull=hull, lpp_m=p.lpp_m, draft_m=p.draft_m,
                kg_m=load["kg_m"], kxx_m=kxx, kyy_m=KYY_FRACTION * p.lpp_m, kzz_m=KYY_FRACTION * p.lpp_m,
                bilge_keels=keels, rho_kg_m3=p.rho_kg_m3, g_m_s2=9.81)
