"""Maps of a sweep (notebook 05): steady roll and onset over the wave grid, speed and heading.

One function per figure, each returning a :class:`matplotlib.figure.Figure` in the house style
of :mod:`rollkit.viz.decay`; drawing only (the numbers come from :mod:`rollkit.lab.sweep`).
Angles in degrees and speeds in knots on the axes, SI inside. Cells are drawn at their grid
values (``shading="nearest"``); capsized cells carry a black ``x``, cells not run (breaking
waves, not on the rung, failed) are left grey. Plotted artists carry a ``gid``
(``map_<panel>``, ``capsized_<panel>``, ``table2_<panel>``, ``floquet_<panel>``, ...).

Data helpers (no plotting): :func:`map_values` (one variable over two dimensions, the others
selected), :func:`signed_speed` (head and following seas merged on one speed axis).
Figures: :func:`fig_maps`, :func:`fig_difference`, :func:`fig_speed_maps`,
:func:`fig_polar_risk`, :func:`fig_threshold`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import xarray as xr

from rollkit.core.units import KNOT_M_S
from rollkit.viz.decay import _finish_axes, _pyplot, house_style

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["AXIS_LABELS", "fig_difference", "fig_maps", "fig_polar_risk", "fig_speed_maps", "fig_threshold",
           "map_values", "signed_speed"]

#: axis labels of the sweep dimensions (edge units)
AXIS_LABELS = {"lambda_over_lpp": "λ / Lpp [-]", "wave_height": "wave height H [m]", "speed": "speed [kn]",
               "heading": "heading [deg]", "signed_speed": "speed along the wave direction [kn]  (− head, + following)"}
#: how a variable is shown: (scale from SI, label, colour map)
SHOWN = {"steady_amplitude": (math.degrees(1.0), "steady roll amplitude [deg]", "magma_r"),
         "max_roll": (math.degrees(1.0), "largest |roll| [deg]", "magma_r"),
         "final_amplitude": (math.degrees(1.0), "roll amplitude over the last quarter [deg]", "magma_r"),
         "onset_time": (1.0, "onset time [s]", "viridis_r"),
         "floquet_growth_rate": (1.0, "Floquet growth rate [1/s]", "RdBu_r"),
         "nu_threshold": (1.0, "threshold damping ν* [1/s]", "cividis")}
_EDGE = {"speed": 1.0 / KNOT_M_S, "heading": math.degrees(1.0)}
NOT_RUN_COLOR = "#d9d9d9"


def map_values(ds: xr.Dataset, var: str, x: str, y: str, select: Mapping[str, float] | None = None) -> xr.DataArray:
    """One variable over ``(y, x)``, the other dimensions selected (nearest), in SI.

    Parameters
    ----------
    ds : xarray.Dataset
        A sweep (:func:`rollkit.lab.sweep.sweep_dataset`) or a Floquet map.
    var : str
    x, y : str
        Dimensions of the map.
    select : mapping, optional
        Values of the other dimensions [SI]; a dimension of length 1 needs none.

    Returns
    -------
    xarray.DataArray
        Dims ``(y, x)``; cells not run are NaN.
    """
    da = ds[var]
    if "status" in ds and var not in ("status",):
        da = da.where(ds["status"] == 0)
    sel = dict(select or {})
    for d in da.dims:
        if d in (x, y):
            continue
        if d in sel:
            da = da.sel({d: sel[d]}, method="nearest")
        elif da.sizes[d] == 1:
            da = da.isel({d: 0})
        else:
            raise ValueError(f"map_values: select a value of {d!r} ({da.sizes[d]} values in the sweep)")
    return da.transpose(y, x)


def signed_speed(ds: xr.Dataset, var: str) -> xr.DataArray:
    """A variable over ``signed_speed`` [m/s]: following seas (heading 0) at +U, head seas (π) at −U.

    The hull rungs have no astern speed; a head-sea run at U is drawn at −U so that one axis
    −U…+U holds both headings (U = 0 once, from following seas).
    """
    heads = ds["heading"].values
    i0 = int(np.argmin(np.abs(np.cos(heads) - 1.0)))
    i180 = int(np.argmin(np.abs(np.cos(heads) + 1.0)))
    if not (abs(math.cos(heads[i0]) - 1) < 1e-6 and abs(math.cos(heads[i180]) + 1) < 1e-6):
        raise ValueError("signed_speed: the sweep needs headings 0 and 180 deg")
    da = ds[var].where(ds["status"] == 0) if "status" in ds else ds[var]
    fol = da.isel(heading=i0)
    head = da.isel(heading=i180).sel(speed=ds["speed"].values[ds["speed"].values > 0])
    head = head.assign_coords(speed=-head["speed"].values).isel(speed=slice(None, None, -1))
    out = xr.concat([head, fol], dim="speed", coords="minimal", compat="override").rename(speed="signed_speed")
    return out


def _scaled(da: xr.DataArray, var: str) -> np.ndarray:
    return np.asarray(da.values, float) * SHOWN.get(var, (1.0, var, "viridis"))[0]


def _coord(da: xr.DataArray, dim: str) -> np.ndarray:
    if dim == "signed_speed":
        return np.asarray(da[dim].values, float) / KNOT_M_S
    return np.asarray(da[dim].values, float) * _EDGE.get(dim, 1.0)


def _panel(ax: Axes, ds: xr.Dataset, var: str, x: str, y: str, select, *, gid: str, vmin=None, vmax=None,
           cmap=None, da: xr.DataArray | None = None, capsized: xr.DataArray | None = None) -> Any:
    if da is None:
        da = map_values(ds, var, x, y, select)
    z = _scaled(da, var)
    xs, ys = _coord(da, x), _coord(da, y)
    ax.set_facecolor(NOT_RUN_COLOR)
    mesh = ax.pcolormesh(xs, ys, np.ma.masked_invalid(z), shading="nearest", vmin=vmin, vmax=vmax,
                         cmap=cmap or SHOWN.get(var, (1, "", "viridis"))[2], gid=f"map_{gid}")
    if capsized is None and "capsized" in ds:
        capsized = map_values(ds, "capsized", x, y, select) if x != "signed_speed" else None
    if capsized is not None:
        c = np.asarray(capsized.values, float) > 0.5
        if c.any():
            gx, gy = np.meshgrid(xs, ys)
            ax.plot(gx[c], gy[c], "x", color="#000000", ms=6, mew=1.4, ls="none", gid=f"capsized_{gid}",
                    label="capsized")
    ax.set_xlabel(AXIS_LABELS.get(x, x))
    ax.set_ylabel(AXIS_LABELS.get(y, y))
    _finish_axes(ax)
    return mesh


def _table2(ax: Axes, points: Sequence[tuple[float, float, float]] | None, gid: str) -> None:
    """Table 2's measured points (λ/Lpp, H [m], amplitude [deg]), labelled with the amplitude."""
    if not points:
        return
    lam = [p[0] for p in points]
    h = [p[1] for p in points]
    ax.plot(lam, h, "o", mfc="none", mec="#00a0ff", mew=1.6, ms=9, ls="none", gid=f"table2_{gid}",
            label="Table 2, measured (label: amplitude [deg])")
    for p in points:
        ax.annotate(f"{p[2]:.0f}", (p[0], p[1]), textcoords="offset points", xytext=(0, 7), ha="center",
                    fontsize=7, color="#005f99")


def _floquet(ax: Axes, floquet: xr.Dataset | None, x: str, y: str, select, gid: str) -> None:
    """The first instability boundary (growth rate 0) of the gz rung, as a contour."""
    if floquet is None:
        return
    da = map_values(floquet, "floquet_growth_rate", x, y, select)
    z = np.asarray(da.values, float)
    if np.isfinite(z).sum() < 4 or min(z.shape) < 2:
        return
    xs, ys = _coord(da, x), _coord(da, y)
    if np.nanmax(z) > 0 > np.nanmin(z):
        cs = ax.contour(xs, ys, np.where(np.isfinite(z), z, -1.0), levels=[0.0], colors="#1a9641",
                        linewidths=1.8, linestyles="--")
        cs.set_gid(f"floquet_{gid}")
    ax.plot([], [], color="#1a9641", ls="--", lw=1.8, label="Floquet: first instability boundary (gz, linear)")


def fig_maps(sweeps: Mapping[str, xr.Dataset], *, x: str = "lambda_over_lpp", y: str = "wave_height",
             select: Mapping[str, float] | None = None, variables: Sequence[str] = ("steady_amplitude", "onset_time"),
             points: Sequence[tuple[float, float, float]] | None = None,
             floquet: Mapping[str, xr.Dataset] | None = None, title: str | None = None) -> Figure:
    """Maps per damping model (columns) and variable (rows), one colour scale per row.

    Parameters
    ----------
    sweeps : mapping
        Label (the damping model) → sweep Dataset.
    x, y : str
        Map dimensions.
    select : mapping, optional
        Values of the other dimensions [SI].
    variables : sequence of str
        Rows (e.g. ``steady_amplitude``, ``onset_time``).
    points : sequence, optional
        Table 2's ``(λ/Lpp, H [m], measured amplitude [deg])``, marked (λ/Lpp × H maps only).
    floquet : mapping, optional
        Label → :func:`rollkit.lab.sweep.floquet_map`: the boundary overlaid.
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
        gids ``map_<var>_<label>``, ``capsized_...``, ``table2_...``, ``floquet_...``.
    """
    labels = list(sweeps)
    with house_style():
        fig, axes = _pyplot().subplots(len(variables), len(labels), figsize=(3.6 * len(labels) + 1.0,
                                                                             3.1 * len(variables)), squeeze=False)
        for r, var in enumerate(variables):
            vals = [_scaled(map_values(sweeps[k], var, x, y, select), var) for k in labels]
            finite = np.concatenate([v[np.isfinite(v)] for v in vals]) if vals else np.array([])
            vmin = float(finite.min()) if finite.size else 0.0
            vmax = float(finite.max()) if finite.size else 1.0
            if var in ("steady_amplitude", "max_roll", "final_amplitude"):
                vmin = 0.0
            mesh = None
            for col, k in enumerate(labels):
                ax = axes[r, col]
                gid = f"{var}_{k}"
                mesh = _panel(ax, sweeps[k], var, x, y, select, gid=gid, vmin=vmin, vmax=max(vmax, vmin + 1e-9))
                if (x, y) == ("lambda_over_lpp", "wave_height"):
                    _table2(ax, points, gid)
                if floquet and k in floquet:
                    _floquet(ax, floquet[k], x, y, select, gid)
                ax.set_title(f"{k}: {SHOWN.get(var, (1, var))[1].split(' [')[0]}")
                if r == 0 and col == 0 and ax.get_legend_handles_labels()[0]:
                    ax.legend(loc="upper left", fontsize=6.5)
            fig.colorbar(mesh, ax=list(axes[r]), label=SHOWN.get(var, (1, var))[1], shrink=0.9)
        if title:
            fig.suptitle(title)
    return fig


def fig_difference(a: xr.Dataset, b: xr.Dataset, *, labels: tuple[str, str] = ("a", "b"),
                   x: str = "lambda_over_lpp", y: str = "wave_height", select: Mapping[str, float] | None = None,
                   var: str = "steady_amplitude", points: Sequence[tuple[float, float, float]] | None = None,
                   title: str | None = None) -> Figure:
    """The difference ``a − b`` of one variable between two sweeps (two damping models), diverging colours.

    A cell where one model capsizes and the other does not is marked ``x``; cells settled in
    neither are grey. Returns a figure with gids ``map_difference``, ``capsized_difference``,
    ``table2_difference``.
    """
    da, db = map_values(a, var, x, y, select), map_values(b, var, x, y, select)
    diff = da - db
    ca = map_values(a, "capsized", x, y, select).astype(float)
    cb = map_values(b, "capsized", x, y, select).astype(float)
    with house_style():
        fig, ax = _pyplot().subplots(figsize=(6.2, 4.4))
        z = _scaled(diff, var)
        lim = float(np.nanmax(np.abs(z))) if np.isfinite(z).any() else 1.0
        mesh = _panel(ax, a, var, x, y, select, gid="difference", vmin=-lim, vmax=lim, cmap="RdBu_r", da=diff,
                      capsized=np.abs(ca - cb))
        if (x, y) == ("lambda_over_lpp", "wave_height"):
            _table2(ax, points, "difference")
        unit = SHOWN.get(var, (1, var))[1]
        fig.colorbar(mesh, ax=ax, label=f"{labels[0]} − {labels[1]}: {unit}")
        ax.set_title(title or f"{labels[0]} − {labels[1]} ({unit.split(' [')[0]}); x: capsizes in one only")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="upper left", fontsize=6.5)
    return fig


def fig_speed_maps(sweeps: Mapping[str, xr.Dataset], *, var: str = "steady_amplitude",
                   select: Mapping[str, float] | None = None, title: str | None = None) -> Figure:
    """Maps over the signed speed (head seas −U, following seas +U) × λ/Lpp, one per damping model.

    Each sweep needs headings 0 and 180 deg; ``select`` picks the wave height [m].
    Returns a figure with gids ``map_speed_<label>``.
    """
    labels = list(sweeps)
    with house_style():
        fig, axes = _pyplot().subplots(1, len(labels), figsize=(3.8 * len(labels) + 1.0, 3.4), squeeze=False)
        das = {}
        for k in labels:
            s = signed_speed(sweeps[k], var)
            h = (select or {}).get("wave_height")
            s = s.sel(wave_height=h, method="nearest") if h is not None else s.isel(wave_height=0)
            das[k] = s.transpose("lambda_over_lpp", "signed_speed")
        vals = np.concatenate([_scaled(d, var).ravel() for d in das.values()])
        vals = vals[np.isfinite(vals)]
        vmin = 0.0 if var in ("steady_amplitude", "max_roll", "final_amplitude") else (float(vals.min()) if vals.size else 0.0)
        vmax = float(vals.max()) if vals.size else 1.0
        mesh = None
        for col, k in enumerate(labels):
            ax = axes[0, col]
            cap = signed_speed(sweeps[k], "capsized")
            h = (select or {}).get("wave_height")
            cap = cap.sel(wave_height=h, method="nearest") if h is not None else cap.isel(wave_height=0)
            mesh = _panel(ax, sweeps[k], var, "signed_speed", "lambda_over_lpp", None, gid=f"speed_{k}",
                          vmin=vmin, vmax=max(vmax, vmin + 1e-9), da=das[k],
                          capsized=cap.transpose("lambda_over_lpp", "signed_speed"))
            ax.axvline(0.0, color="#555555", lw=0.8, ls=":")
            ax.set_title(k)
        fig.colorbar(mesh, ax=list(axes[0]), label=SHOWN.get(var, (1, var))[1], shrink=0.9)
        if title:
            fig.suptitle(title)
    return fig


def fig_polar_risk(ds: xr.Dataset, *, select: Mapping[str, float] | None = None, var: str = "steady_amplitude",
                   threshold_deg: float = 20.0, title: str | None = None) -> Figure:
    """Polar plot of risk as operators read it: heading around, speed outwards, roll as colour.

    The polar angle is the direction the waves travel to relative to the course (0 following
    seas at the top, 180 head seas at the bottom), mirrored to port and starboard; the radius
    the speed [kn]; colour the steady roll [deg], capsized cells at the colour scale's top with
    an ``x``, and the cells beyond ``threshold_deg`` outlined. ``select`` picks λ/Lpp and H.
    Returns a figure with gids ``map_polar``, ``capsized_polar``, ``risk_polar``.
    """
    da = map_values(ds, var, "heading", "speed", select)
    cap = map_values(ds, "capsized", "heading", "speed", select).values.astype(bool)
    z = _scaled(da, var)
    heads = np.asarray(da["heading"].values, float) % (2 * math.pi)
    speeds = np.asarray(da["speed"].values, float) / KNOT_M_S
    with house_style():
        fig = _pyplot().figure(figsize=(5.6, 5.0))
        ax = fig.add_subplot(projection="polar")
        ax.set_theta_zero_location("N")
        ax.set_theta_direction(-1)
        finite = z[np.isfinite(z)]
        vmax = max(float(finite.max()) if finite.size else 1.0, threshold_deg)
        zz = np.where(cap, vmax, z)
        # mirrored to the other side (symmetric hull): heading θ and 2π − θ
        th = np.concatenate([heads, (2 * math.pi - heads)])
        zz2 = np.concatenate([zz, zz], axis=1)
        cap2 = np.concatenate([cap, cap], axis=1)
        order = np.argsort(th)
        th, zz2, cap2 = th[order], zz2[:, order], cap2[:, order]
        keep = np.concatenate([[True], np.diff(th) > 1e-9])
        th, zz2, cap2 = th[keep], zz2[:, keep], cap2[:, keep]
        tt, rr = np.meshgrid(th, speeds)
        sc = ax.scatter(tt.ravel(), rr.ravel(), c=zz2.ravel(), s=160, cmap="magma_r", vmin=0.0, vmax=vmax,
                        edgecolors="none", gid="map_polar")
        risky = np.isfinite(zz2) & (zz2 >= threshold_deg)
        if risky.any():
            ax.scatter(tt[risky], rr[risky], s=230, facecolors="none", edgecolors="#d7191c", linewidths=1.4,
                       gid="risk_polar", label=f"roll ≥ {threshold_deg:g} deg")
        if cap2.any():
            ax.plot(tt[cap2], rr[cap2], "x", color="#000000", ms=7, mew=1.5, ls="none", gid="capsized_polar",
                    label="capsized")
        nan = ~np.isfinite(zz2)
        if nan.any():
            ax.scatter(tt[nan], rr[nan], s=60, c=NOT_RUN_COLOR, marker="s", gid="notrun_polar",
                       label="not settled / not run")
        ax.set_rlim(0, max(float(speeds.max()) * 1.1, 1.0))
        ax.set_xticks(np.radians([0, 45, 90, 135, 180, 225, 270, 315]))
        ax.set_xticklabels(["0 following", "45", "90 beam", "135", "180 head", "135", "90 beam", "45"])
        ax.set_rlabel_position(100)
        ax.text(math.radians(100), ax.get_rmax() * 1.02, "kn", fontsize=7)
        fig.colorbar(sc, ax=ax, label=SHOWN.get(var, (1, var))[1], shrink=0.8, pad=0.1)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="lower left", bbox_to_anchor=(-0.15, -0.12), fontsize=6.5)
        ax.set_title(title or "roll risk over speed and heading")
    return fig


def fig_threshold(floquet: xr.Dataset, *, x: str = "lambda_over_lpp", y: str = "wave_height",
                  select: Mapping[str, float] | None = None, title: str | None = None) -> Figure:
    """Where damping decides: the threshold damping ν* for onset beside the model's ν, and their ratio.

    Left: ``nu_threshold`` [1/s]; right: ``nu_linear / nu_threshold`` (< 1: the upright is
    unstable, onset from a small disturbance; > 1: damped out). Returns a figure with gids
    ``map_threshold`` and ``map_ratio``.
    """
    thr = map_values(floquet, "nu_threshold", x, y, select)
    nu = map_values(floquet, "nu_linear", x, y, select)
    ratio = (nu / thr.where(thr > 0))
    with house_style():
        fig, axes = _pyplot().subplots(1, 2, figsize=(9.6, 3.8))
        m1 = _panel(axes[0], floquet, "nu_threshold", x, y, select, gid="threshold", da=thr, capsized=None)
        fig.colorbar(m1, ax=axes[0], label=SHOWN["nu_threshold"][1])
        axes[0].set_title("threshold damping ν* for onset (Floquet, gz)")
        r = np.asarray(ratio.values, float)
        lim = float(np.nanmax(np.abs(np.log10(r[np.isfinite(r) & (r > 0)])))) if np.isfinite(r).any() else 1.0
        m2 = _panel(axes[1], floquet, "nu_threshold", x, y, select, gid="ratio", da=np.log10(ratio), capsized=None,
                    vmin=-max(lim, 0.1), vmax=max(lim, 0.1), cmap="RdBu_r")
        fig.colorbar(m2, ax=axes[1], label="log10(ν model / ν*)  (< 0: onset)")
        axes[1].set_title("the model's damping against the threshold")
        if title:
            fig.suptitle(title)
    return fig
