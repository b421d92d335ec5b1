"""Figures of irregular-sea runs and sea-state statistics (notebook 08).

One function per figure, each returning a :class:`matplotlib.figure.Figure` in the house style
of :mod:`rollkit.viz.decay`; drawing only (the numbers come from
:func:`rollkit.dynamics.sea_runs.simulate_sea`, :func:`rollkit.core.seas.realised_spectrum` and
:mod:`rollkit.lab.sea_state`). Angles in degrees and speeds in knots on the axes, SI inside.

Probabilities are drawn on a logarithmic colour scale; a cell with probability exactly zero (no
exceedance in any realisation) has no logarithm and is drawn in a colour of its own
(:data:`ZERO_COLOR`, labelled in the legend), a cell not computed (NaN) in :data:`NAN_COLOR`.
Plotted artists carry a ``gid`` (``roll``, ``effective_wave``, ``target``, ``realised``,
``map_<level>``, ``zero_<level>``, ``polar_<level>``, ``pdf_<label>``, ``rayleigh_<label>``).

Figures: :func:`fig_time_trace`, :func:`fig_spectrum`, :func:`fig_exceedance_maps`,
:func:`fig_polar_probability`, :func:`fig_amplitude_pdf`. Helper: :func:`rayleigh_pdf`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np
import xarray as xr

from rollkit.core.units import KNOT_M_S
from rollkit.viz.decay import _finish_axes, _pyplot, house_style

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from rollkit.core.spectra import Spectrum

__all__ = ["NAN_COLOR", "PROBABILITY_FLOOR", "ZERO_COLOR", "fig_amplitude_pdf", "fig_exceedance_maps",
           "fig_polar_probability", "fig_spectrum", "fig_time_trace", "rayleigh_pdf"]

#: colour of a probability of exactly zero (outside the logarithmic scale)
ZERO_COLOR = "#ffffff"
#: colour of a cell not computed
NAN_COLOR = "#d9d9d9"
#: lowest probability of the colour scale when the data have nothing smaller
PROBABILITY_FLOOR = 1e-4
#: axis labels of the map dimensions (edge units)
AXIS_LABELS = {"hs": "significant wave height Hs [m]", "tp": "peak period Tp [s]", "speed": "speed [kn]",
               "heading": "wave heading [deg]  (0 following, 180 head)"}
_EDGE = {"hs": 1.0, "tp": 1.0, "speed": 1.0 / KNOT_M_S, "heading": math.degrees(1.0)}


def rayleigh_pdf(amplitude_rad: np.ndarray, sigma_rad: float) -> np.ndarray:
    """Rayleigh density ``a/σ² exp(-a²/2σ²)`` [1/rad] of the amplitudes of a narrow-band Gaussian
    process of standard deviation ``σ`` [rad]."""
    a = np.asarray(amplitude_rad, float)
    s2 = float(sigma_rad) ** 2
    return np.where(a >= 0, a / s2 * np.exp(-0.5 * a * a / s2), 0.0)


def fig_time_trace(run: xr.Dataset, *, index: int = 0, time_range_s: tuple[float, float] | None = None,
                   title: str | None = None) -> Figure:
    """Roll [deg] and the amplitude of Grim's effective wave [m] of one run, over time.

    Parameters
    ----------
    run
        :func:`~rollkit.dynamics.sea_runs.simulate_sea`'s Dataset (``roll`` and
        ``effective_wave_amplitude`` over ``(run, time)``).
    index
        The run drawn.
    time_range_s
        Part of the record drawn [s] (default all).
    title
        Figure title.
    """
    r = run.isel(run=index)
    t = np.asarray(r["time"].values, float)
    keep = np.ones(t.shape, bool) if time_range_s is None else (t >= time_range_s[0]) & (t <= time_range_s[1])
    with house_style():
        fig, (ax1, ax2) = _pyplot().subplots(2, 1, figsize=(8.0, 4.8), sharex=True)
        ax1.plot(t[keep], np.degrees(r["roll"].values[keep]), color="#0072B2", lw=0.9, gid="roll")
        ax1.set_ylabel("roll [deg]")
        ax2.plot(t[keep], r["effective_wave_amplitude"].values[keep], color="#D55E00", lw=0.9, gid="effective_wave")
        ax2.set_ylabel("Grim's effective wave\namplitude [m]")
        ax2.set_xlabel("time [s]")
        if "capsized" in r and bool(r["capsized"].values):
            ct = float(r["capsize_time"].values)
            for ax in (ax1, ax2):
                ax.axvline(ct, color="#000000", ls="--", lw=0.8, gid="capsize")
            ax1.text(ct, ax1.get_ylim()[1], " capsized", va="top", fontsize=7)
        for ax in (ax1, ax2):
            _finish_axes(ax)
        seed = f" (seed {int(r['seed'].values)})" if "seed" in r else ""
        fig.suptitle(title or f"{run.attrs.get('ship', '')}: run {index}{seed}")
    return fig


def fig_spectrum(realised: xr.Dataset, target: Spectrum, *, title: str | None = None) -> Figure:
    """The realised spectrum of a record (Welch) against the target spectrum, with both Hs.

    Parameters
    ----------
    realised
        :func:`~rollkit.core.seas.realised_spectrum`'s Dataset (``S(omega)``, attribute ``hm0_m``).
    target
        The spectrum the sea was drawn from.
    title
        Axes title.
    """
    w = np.asarray(realised["omega"].values, float)
    lo, hi = target.omega_range_rad_s
    wt = np.linspace(max(lo, 1e-3), hi, 600)
    with house_style():
        fig, ax = _pyplot().subplots(figsize=(6.4, 3.8))
        ax.plot(wt, target(wt), color="#000000", lw=1.6, gid="target", label=f"target: Hs {target.hs_m:.2f} m")
        ax.plot(w, realised["S"].values, color="#0072B2", lw=1.0, gid="realised",
                label=f"realised (Welch): Hm0 {float(realised.attrs['hm0_m']):.2f} m")
        ax.set_xlim(0.0, min(hi, float(w.max()) if w.size else hi))
        ax.set_xlabel("wave frequency ω [rad/s]")
        ax.set_ylabel("S(ω) [m² s/rad]")
        ax.legend(loc="upper right")
        ax.set_title(title or f"{target.name}: target and realised spectrum")
        _finish_axes(ax)
    return fig


def _edges(c: np.ndarray) -> np.ndarray:
    """Cell edges around increasing centres: midpoints, the ends mirrored (one centre: ±10 %, at least ±0.5)."""
    c = np.asarray(c, float)
    if c.size == 1:
        h = max(0.1 * abs(float(c[0])), 0.5)
        return np.array([c[0] - h, c[0] + h])
    mid = 0.5 * (c[1:] + c[:-1])
    return np.concatenate([[2 * c[0] - mid[0]], mid, [2 * c[-1] - mid[-1]]])


def _log_norm(values: np.ndarray):
    from matplotlib.colors import LogNorm

    pos = values[np.isfinite(values) & (values > 0)]
    vmin = min(float(pos.min()), PROBABILITY_FLOOR) if pos.size else PROBABILITY_FLOOR
    return LogNorm(vmin=vmin, vmax=1.0)


def _zero_legend(ax, label: str = "0 (no exceedance)") -> None:
    from matplotlib.patches import Patch

    ax.legend(handles=[Patch(facecolor=ZERO_COLOR, edgecolor="#555555", label=label),
                       Patch(facecolor=NAN_COLOR, edgecolor="#555555", label="not computed")],
              loc="upper left", fontsize=7)


def fig_exceedance_maps(ds: xr.Dataset, *, x: str = "tp", y: str = "hs", var: str = "probability_per_hour",
                        title: str | None = None) -> Figure:
    """The probability per hour of exceeding each level over two map dimensions, one panel per level.

    Parameters
    ----------
    ds
        :func:`~rollkit.lab.sea_state.sea_state_map` (``hs`` × ``tp``) or
        :func:`~rollkit.lab.sea_state.sea_state_polar` (``speed`` × ``heading``) output.
    x, y
        Dimensions on the horizontal and vertical axes.
    var
        The probability drawn (``probability_per_hour``, its bounds, ``fraction_exceeding``).
    title
        Figure title.

    Returns
    -------
    Figure
        One panel per level sharing one logarithmic colour bar; zero cells in :data:`ZERO_COLOR`
        (gid ``zero_<level deg>``), the value printed in each cell. Cells span the midpoints
        between the grid values (a single value: ±10 %, at least ±0.5 in edge units); the
        coordinates must increase.
    """
    from matplotlib.colors import ListedColormap

    da = ds[var].transpose(y, x, "level")
    vals = np.asarray(da.values, float)
    norm = _log_norm(vals)
    xs = np.asarray(ds[x].values, float) * _EDGE.get(x, 1.0)
    ys = np.asarray(ds[y].values, float) * _EDGE.get(y, 1.0)
    levels = np.degrees(np.asarray(ds["level"].values, float))
    xe, ye = _edges(xs), _edges(ys)
    with house_style():
        fig, axes = _pyplot().subplots(1, len(levels), figsize=(3.4 * len(levels) + 0.8, 3.4), squeeze=False,
                                       sharey=True)
        mesh = None
        for k, (ax, lv) in enumerate(zip(axes[0], levels)):
            v = vals[:, :, k]
            ax.set_facecolor(NAN_COLOR)
            zero = np.where(v == 0.0, 1.0, np.nan)
            ax.pcolormesh(xe, ye, np.ma.masked_invalid(zero), cmap=ListedColormap([ZERO_COLOR]), shading="flat",
                          edgecolors="#cccccc", linewidth=0.3, gid=f"zero_{lv:g}")
            pos = np.where(v > 0.0, v, np.nan)
            mesh = ax.pcolormesh(xe, ye, np.ma.masked_invalid(pos), cmap="magma_r", norm=norm, shading="flat",
                                 gid=f"map_{lv:g}")
            for i, yy in enumerate(ys):
                for j, xx in enumerate(xs):
                    if np.isfinite(v[i, j]):
                        ax.text(xx, yy, "0" if v[i, j] == 0 else f"{v[i, j]:.2g}", ha="center", va="center",
                                fontsize=6.5, color="#ffffff" if v[i, j] > 0 and norm(v[i, j]) > 0.55 else "#000000")
            ax.set_title(f"P(roll > {lv:g}°) per hour")
            ax.set_xlabel(AXIS_LABELS.get(x, x))
            if k == 0:
                ax.set_ylabel(AXIS_LABELS.get(y, y))
                _zero_legend(ax)
            ax.grid(False)
        fig.colorbar(mesh, ax=list(axes[0]), label="probability per hour [-] (log scale)", shrink=0.9)
        if title:
            fig.suptitle(title)
    return fig


def fig_polar_probability(ds: xr.Dataset, *, level_deg: float | None = None, var: str = "probability_per_hour",
                          title: str | None = None) -> Figure:
    """Polar map of the probability per hour over speed × heading for one level, as operators read it.

    Heading of the waves relative to the course around (0 following seas at the top, 180 head
    seas at the bottom), mirrored to port and starboard (a symmetric hull); speed [kn] outwards;
    colour the probability on a logarithmic scale, zero cells in :data:`ZERO_COLOR` with a grey
    edge.

    Parameters
    ----------
    ds
        :func:`~rollkit.lab.sea_state.sea_state_polar` output.
    level_deg
        The level drawn (nearest; default the lowest).
    var, title
        The probability drawn and the title.
    """
    lev = np.degrees(np.asarray(ds["level"].values, float))
    k = 0 if level_deg is None else int(np.argmin(np.abs(lev - float(level_deg))))
    da = ds[var].isel(level=k).transpose("speed", "heading")
    v = np.asarray(da.values, float)
    norm = _log_norm(v)
    heads = np.asarray(ds["heading"].values, float) % (2 * math.pi)
    speeds = np.asarray(ds["speed"].values, float) / KNOT_M_S
    th = np.concatenate([heads, (2 * math.pi - heads) % (2 * math.pi)])
    vv = np.concatenate([v, v], axis=1)
    order = np.argsort(th, kind="stable")
    th, vv = th[order], vv[:, order]
    keep = np.concatenate([[True], np.diff(th) > 1e-9])
    th, vv = th[keep], vv[:, keep]
    tt, rr = np.meshgrid(th, speeds)
    with house_style():
        fig = _pyplot().figure(figsize=(5.6, 5.0))
        ax = fig.add_subplot(projection="polar")
        ax.set_theta_zero_location("N")
        ax.set_theta_direction(-1)
        pos = np.isfinite(vv) & (vv > 0)
        zero = vv == 0.0
        nan = ~np.isfinite(vv)
        sc = ax.scatter(tt[pos], rr[pos], c=vv[pos], s=170, cmap="magma_r", norm=norm, edgecolors="none",
                        gid=f"polar_{lev[k]:g}")
        ax.scatter(tt[zero], rr[zero], s=170, c=ZERO_COLOR, edgecolors="#777777", linewidths=0.8,
                   gid=f"zero_{lev[k]:g}", label="0 (no exceedance)")
        if nan.any():
            ax.scatter(tt[nan], rr[nan], s=60, c=NAN_COLOR, marker="s", gid="notrun_polar", label="not computed")
        ax.set_rlim(0, max(float(speeds.max()) * 1.15, 1.0))
        ax.set_xticks(np.radians([0, 45, 90, 135, 180, 225, 270, 315]))
        ax.set_xticklabels(["0 following", "45", "90 beam", "135", "180 head", "135", "90 beam", "45"])
        ax.set_rlabel_position(100)
        ax.text(math.radians(100), ax.get_rmax() * 1.02, "kn", fontsize=7)
        ax.set_xlabel("wave heading [deg], speed [kn] outwards")
        if sc.get_offsets().shape[0]:
            fig.colorbar(sc, ax=ax, label=f"P(roll > {lev[k]:g}°) per hour [-] (log scale)", shrink=0.8, pad=0.1)
        else:
            sm = _pyplot().cm.ScalarMappable(norm=norm, cmap="magma_r")
            fig.colorbar(sm, ax=ax, label=f"P(roll > {lev[k]:g}°) per hour [-] (log scale)", shrink=0.8, pad=0.1)
        ax.legend(loc="upper left", bbox_to_anchor=(-0.25, 1.12), fontsize=7)
        hs, tp = ds.attrs.get("hs_m"), ds.attrs.get("tp_s")
        ax.set_title(title or (f"Hs {hs:g} m, Tp {tp:g} s" if hs is not None and tp is not None else ""))
    return fig


def fig_amplitude_pdf(states: Mapping[str, xr.Dataset], *, log: bool = True, levels_deg: Sequence[float] = (),
                      title: str | None = None) -> Figure:
    """The PDF of the roll amplitude (half-cycle peaks) of several sea-state runs overlaid, each with
    the Rayleigh density of the same standard deviation as a dashed reference line.

    Parameters
    ----------
    states
        Label (e.g. the damping model) → :func:`~rollkit.lab.sea_state.sea_state` output
        (``amplitude_pdf`` over ``amplitude`` [1/rad], ``roll_std`` over ``realisation``).
    log
        Logarithmic density axis (the large amplitudes are where parametric roll shows).
    levels_deg
        Levels marked by vertical lines [deg].
    title
        Axes title.

    Notes
    -----
    The Rayleigh reference uses ``σ = √(mean of the realisations' roll variances)``; densities are
    drawn per degree (the SI density [1/rad] times π/180), so the areas stay 1.
    """
    from rollkit.viz.decay import PALETTE

    with house_style():
        fig, ax = _pyplot().subplots(figsize=(6.6, 4.0))
        top = 0.0
        for n, (label, ds) in enumerate(states.items()):
            c = PALETTE[n % len(PALETTE)]
            a = np.asarray(ds["amplitude"].values, float)
            pdf = np.asarray(ds["amplitude_pdf"].values, float) * math.radians(1.0)
            sigma = float(np.sqrt(np.mean(np.asarray(ds["roll_std"].values, float) ** 2)))
            shown = np.where(pdf > 0, pdf, np.nan) if log else pdf
            ax.step(np.degrees(a), shown, where="mid", color=c, lw=1.2, gid=f"pdf_{label}",
                    label=f"{label} (σ {math.degrees(sigma):.1f}°)")
            ray = rayleigh_pdf(a, sigma) * math.radians(1.0)
            ax.plot(np.degrees(a), np.where(ray > 0, ray, np.nan) if log else ray, color=c, ls="--", lw=0.9,
                    gid=f"rayleigh_{label}")
            if np.any(pdf > 0):
                top = max(top, float(np.degrees(a[pdf > 0].max())))
        ax.plot([], [], color="#555555", ls="--", lw=0.9, label="Rayleigh, same σ")
        for lv in levels_deg:
            ax.axvline(lv, color="#999999", lw=0.7, ls=":", gid=f"level_{lv:g}")
        if log:
            ax.set_yscale("log")
            ax.set_ylim(bottom=1e-5)
        ax.set_xlim(0.0, max(top + 2.0, 10.0))
        ax.set_xlabel("roll amplitude [deg]")
        ax.set_ylabel("probability density [1/deg]")
        ax.legend(loc="upper right")
        ax.set_title(title or "roll amplitude PDF")
        _finish_axes(ax)
    return fig
