"""Figures and tables of the Table 2 reproduction (:mod:`rollkit.analysis.table2`), the paper's Figs. 3–5.

Drawing only: every number comes from the Datasets of :class:`rollkit.analysis.table2.Table2Runner`.
Radians inside, degrees on the axes and in the tables (with the unit in the header). House style
of :mod:`rollkit.viz.decay`; one colour per damping model in every figure, measured black.

Figures
-------
:func:`fig_amplitudes`
    Per test: the measured steady amplitude against the simulated ones (models or rungs).
:func:`fig_traces`
    One test's roll traces for several models (the paper's Fig. 3: test 310, Ikeda vs decay).
:func:`fig_vs_measured`
    One test's simulated trace against the measured steady amplitude drawn as a band; the
    measured trace is not public, and the figure says so (the paper's Figs. 4 and 5).
:func:`fig_extrapolation`
    The amplitudes the decay records covered against those Table 2 reaches, with the decay
    fit's extrapolated ν_e(A) beside Ikeda's, and each model's error against the measured amplitude.
:func:`fig_scale`
    The steady amplitude against the damping scale per test, with the LOO picks.

Tables: :func:`model_table`, :func:`summary_table`, :func:`rung_table`, :func:`loo_table`,
:func:`branch_table` (both response branches per test and the one each measurement is compared with).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np
import xarray as xr

from rollkit.viz.decay import Table, _finish_axes, _pyplot, house_style, table

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

__all__ = ["COLORS", "branch_table", "fig_amplitudes", "fig_extrapolation", "fig_inference", "fig_scale", "fig_traces",
           "fig_vs_measured", "inference_table",
           "loo_table", "model_table", "rung_table", "summary_table"]

#: Colour per damping model and per rung (Okabe–Ito), measured black.
COLORS = {"measured": "#000000", "ikeda": "#D55E00", "blended": "#CC79A7", "decay": "#0072B2", "none": "#7a7a7a",
          "gz": "#E69F00", "3dof": "#009E73", "6dof": "#0072B2"}
#: Display names.
NAMES = {"ikeda": "Ikeda (standard)", "blended": "blended Ikeda", "decay": "decay-identified", "none": "no viscous damping",
         "gz": "gz (1-DOF on GZ in waves)", "3dof": "3dof (heave-roll-pitch)", "6dof": "6dof"}
_MARKERS = ("o", "s", "^", "D", "v", "P")


def _deg(x) -> np.ndarray:
    return np.degrees(np.asarray(x, float))


def _fmt(v: float, spec: str = "{:.1f}") -> str:
    return "–" if v is None or not np.isfinite(v) else spec.format(v)


def _test_index(ds: xr.Dataset, test: int) -> int:
    tests = [int(t) for t in ds["test"].values]
    if int(test) not in tests:
        raise ValueError(f"test {test} is not in the result (tests {tests})")
    return tests.index(int(test))


def _check_models(ds: xr.Dataset, models: Sequence[str]) -> list[str]:
    have = [str(m) for m in ds["model"].values]
    missing = [m for m in models if m not in have]
    if missing:
        raise ValueError(f"models {missing} are not in the result (models {have})")
    return list(models)


# --------------------------------------------------------------------------------------------
# tables
# --------------------------------------------------------------------------------------------

def model_table(ds: xr.Dataset, caption: str = "") -> Table:
    """Table 2 side by side: per test the measured amplitude and, per model, amplitude, onset and error.

    Parameters
    ----------
    ds : xarray.Dataset
        :meth:`Table2Runner.simulate`'s result.
    caption : str

    Returns
    -------
    Table
        Degrees and seconds; ``*`` after an amplitude: not settled; ``(n.e.)``: not excited; ``C``: capsized.
    """
    models = [str(m) for m in ds["model"].values]
    rows, columns, headers = [], ["test", "lam", "H", "meas"], {"test": "test", "lam": "λ/Lpp", "H": "H [m]",
                                                                 "meas": "measured [deg]"}
    for m in models:
        columns += [f"A_{m}", f"t_{m}", f"e_{m}"]
        headers.update({f"A_{m}": f"{m} A [deg]", f"t_{m}": f"{m} onset [s]", f"e_{m}": f"{m} error [deg]"})
    for j, test in enumerate(ds["test"].values):
        row = {"test": int(test), "lam": f"{float(ds['lambda_over_lpp'][j]):.1f}", "H": f"{float(ds['wave_height'][j]):g}",
               "meas": f"{math.degrees(float(ds['measured_amplitude'][j])):.2f}"}
        for i, m in enumerate(models):
            r = ds.isel(model=i, test=j)
            if bool(r["capsized"]):
                a = "C"
            else:
                a = _fmt(math.degrees(float(r["amplitude"])), "{:.1f}") + ("" if bool(r["settled"]) else "*")
                if not bool(r["excited"]):
                    a += " (n.e.)"
            row[f"A_{m}"] = a
            row[f"t_{m}"] = _fmt(float(r["onset_time"]), "{:.0f}")
            row[f"e_{m}"] = _fmt(math.degrees(float(r["error"])), "{:+.1f}")
        rows.append(row)
    return table(rows, columns, headers=headers, caption=caption)


def _branch_cell(amplitude: float, capsized: bool, settled: bool, rolls: bool) -> str:
    if capsized:
        return "C"
    return _fmt(math.degrees(amplitude), "{:.1f}") + ("" if settled else "*") + ("" if rolls else " (n.s.)")


def branch_table(ds: xr.Dataset, caption: str = "") -> Table:
    """Both response branches per test and model, and the branch each measured amplitude is compared with.

    Parameters
    ----------
    ds : xarray.Dataset
        :meth:`Table2Runner.simulate`'s result run with ``large_roll0_rad``.
    caption : str

    Returns
    -------
    Table
        Degrees; per model the steady amplitude from the small and from the large initial roll
        (``*``: not settled; ``(n.s.)``: not sustained roll; ``C``: capsized) and the compared
        branch (``both``: they coincide) with the error against it.
    """
    if "amplitude_large" not in ds:
        raise ValueError("branch_table: the result has no large-amplitude branch; run Table2Runner.simulate(..., "
                         "large_roll0_rad=...)")
    small_deg, large_deg = math.degrees(float(ds.attrs["roll0_rad"])), math.degrees(float(ds.attrs["large_roll0_rad"]))
    models = [str(m) for m in ds["model"].values]
    columns, headers = ["test", "meas"], {"test": "test", "meas": "measured [deg]"}
    for m in models:
        columns += [f"s_{m}", f"l_{m}", f"c_{m}"]
        headers.update({f"s_{m}": f"{m} from {small_deg:g}° [deg]", f"l_{m}": f"{m} from {large_deg:g}° [deg]",
                        f"c_{m}": f"{m} compared with (error [deg])"})
    rows = []
    for j, test in enumerate(ds["test"].values):
        row = {"test": int(test), "meas": f"{math.degrees(float(ds['measured_amplitude'][j])):.2f}"}
        for i, m in enumerate(models):
            r = ds.isel(model=i, test=j)
            row[f"s_{m}"] = _branch_cell(float(r["amplitude"]), bool(r["capsized"]), bool(r["settled"]),
                                         bool(r["sustained_small"]))
            row[f"l_{m}"] = _branch_cell(float(r["amplitude_large"]), bool(r["capsized_large"]),
                                         bool(r["settled_large"]), bool(r["sustained_large"]))
            row[f"c_{m}"] = f"{r['compared_branch'].item()} ({_fmt(math.degrees(float(r['branch_error'])), '{:+.1f}')})"
        rows.append(row)
    return table(rows, columns, headers=headers, caption=caption)


def summary_table(results: xr.Dataset | Mapping[str, xr.Dataset], caption: str = "") -> Table:
    """Per model (or per rung and model): MAE, tests not excited, settled and capsized runs.

    Parameters
    ----------
    results : xarray.Dataset or mapping
        One :meth:`Table2Runner.simulate` result, or several by a name (e.g. the rung).
    caption : str

    Returns
    -------
    Table
    """
    named = {"": results} if isinstance(results, xr.Dataset) else dict(results)
    rows = []
    for name, ds in named.items():
        for i, m in enumerate(ds["model"].values):
            r = ds.isel(model=i)
            rows.append({"rung": name or ds.attrs.get("rung", ""), "model": str(m),
                         "mae": f"{math.degrees(float(r['mae'])):.1f}",
                         "ne": f"{int(r['n_not_excited'])} ({str(r['not_excited'].values) or 'none'})",
                         "settled": f"{int(r['settled'].sum())}/{r.sizes['test']}", "capsized": int(r["capsized"].sum()),
                         "onset": _fmt(float(np.nanmedian(r["onset_time"].values))
                                       if np.isfinite(r["onset_time"].values).any() else float("nan"), "{:.0f}")})
    return table(rows, ["rung", "model", "mae", "ne", "settled", "onset"],
                 headers={"mae": "MAE [deg]", "ne": "not excited (tests)", "settled": "settled runs",
                          "onset": "median onset [s]"}, caption=caption)


def rung_table(results: Mapping[str, xr.Dataset], model: str, caption: str = "") -> Table:
    """Per test: measured amplitude and the model's amplitude, error, heave and pitch on each rung.

    Parameters
    ----------
    results : mapping of str to xarray.Dataset
        :meth:`Table2Runner.simulate` results by rung, each holding ``model``.
    model : str
    caption : str

    Returns
    -------
    Table
    """
    first = next(iter(results.values()))
    columns, headers = ["test", "meas"], {"test": "test", "meas": "measured [deg]"}
    for rung in results:
        columns += [f"A_{rung}", f"e_{rung}"]
        headers.update({f"A_{rung}": f"{rung} A [deg]", f"e_{rung}": f"{rung} error [deg]"})
    for rung in results:
        if rung != "gz":
            columns += [f"p_{rung}"]
            headers[f"p_{rung}"] = f"{rung} pitch [deg]"
    rows = []
    for j, test in enumerate(first["test"].values):
        row = {"test": int(test), "meas": f"{math.degrees(float(first['measured_amplitude'][j])):.2f}"}
        for rung, ds in results.items():
            _check_models(ds, [model])
            r = ds.sel(model=model).isel(test=j)
            a = "C" if bool(r["capsized"]) else _fmt(math.degrees(float(r["amplitude"])))
            row[f"A_{rung}"] = a + ("" if bool(r["excited"]) else " (n.e.)")
            row[f"e_{rung}"] = _fmt(math.degrees(float(r["error"])), "{:+.1f}")
            if rung != "gz":
                row[f"p_{rung}"] = _fmt(math.degrees(float(r["pitch_amplitude"])), "{:.2f}")
        rows.append(row)
    mae = {"test": "MAE", "meas": ""}
    for rung, ds in results.items():
        mae[f"e_{rung}"] = f"{math.degrees(float(ds['mae'].sel(model=model))):.1f}"
    rows.append(mae)
    return table(rows, columns, headers=headers, caption=caption)


def loo_table(loo: xr.Dataset, caption: str = "") -> Table:
    """Per test: measured, uncorrected and leave-one-out amplitude, the LOO scale and errors; MAE last.

    Parameters
    ----------
    loo : xarray.Dataset
        :func:`rollkit.analysis.table2.loo_scale_correction`'s result.
    caption : str

    Returns
    -------
    Table
    """
    rows = []
    meas = _deg(loo["measured_amplitude"])
    for j, test in enumerate(loo["test"].values):
        rows.append({"test": int(test), "meas": f"{meas[j]:.2f}",
                     "A1": f"{meas[j] + math.degrees(float(loo['uncorrected_error'][j])):.1f}",
                     "e1": f"{math.degrees(float(loo['uncorrected_error'][j])):+.1f}",
                     "s": f"{float(loo['fitted_scale'][j]):.3f}",
                     "A": f"{math.degrees(float(loo['predicted_amplitude'][j])):.1f}",
                     "e": f"{math.degrees(float(loo['loo_error'][j])):+.1f}"})
    rows.append({"test": "MAE", "e1": f"{math.degrees(float(loo['uncorrected_mae'])):.1f}",
                 "e": f"{math.degrees(float(loo['loo_mae'])):.1f}",
                 "s": f"all tests: {float(loo['all_tests_scale']):.3f}"})
    return table(rows, ["test", "meas", "A1", "e1", "s", "A", "e"],
                 headers={"meas": "measured [deg]", "A1": "scale 1 A [deg]", "e1": "scale 1 error [deg]",
                          "s": "scale fitted on the others", "A": "LOO predicted A [deg]", "e": "LOO error [deg]"},
                 caption=caption)


# --------------------------------------------------------------------------------------------
# figures
# --------------------------------------------------------------------------------------------

def fig_amplitudes(results: xr.Dataset | Mapping[str, xr.Dataset], model: str | None = None, *,
                   title: str = "") -> Figure:
    """Measured against simulated steady amplitudes per test: the models of one result, or one model on several rungs.

    Parameters
    ----------
    results : xarray.Dataset or mapping of str to xarray.Dataset
        One result (every model drawn) or results by rung (``model`` drawn from each).
    model : str, optional
        With a mapping: the model to draw (default the first model of each).
    title : str

    Returns
    -------
    matplotlib.figure.Figure
    """
    if isinstance(results, xr.Dataset):
        series = [(str(m), NAMES.get(str(m), str(m)), results.sel(model=m)) for m in results["model"].values]
        ref = results
    else:
        series = []
        for rung, ds in results.items():
            m = model or str(ds["model"].values[0])
            _check_models(ds, [m])
            series.append((rung, NAMES.get(rung, rung), ds.sel(model=m)))
        ref = next(iter(results.values()))
    tests = [int(t) for t in ref["test"].values]
    x = np.arange(len(tests))
    plt = _pyplot()
    with house_style():
        fig, ax = plt.subplots(figsize=(7.5, 3.6))
        ax.plot(x, _deg(ref["measured_amplitude"]), "k_", markersize=22, markeredgewidth=2.5,
                label="measured (Table 2)")
        width = 0.7 / max(len(series), 1)
        for k, (key, label, r) in enumerate(series):
            xs = x - 0.35 + width * (k + 0.5)
            amp = np.where(r["capsized"].values, float(ref.attrs.get("capsize_angle_rad", np.radians(80))),
                           r["amplitude"].values)
            mae = math.degrees(float(r["mae"]))
            ax.bar(xs, _deg(amp), width=width * 0.9, color=COLORS.get(key, None), alpha=0.85,
                   label=f"{label}: MAE {mae:.1f}°")
            for xi, ok in zip(xs, r["excited"].values):
                if not ok:
                    ax.text(xi, 0.5, "n.e.", rotation=90, ha="center", va="bottom", fontsize=6.5)
        ax.set_xticks(x, [f"{t}\nλ/Lpp {float(l):.1f}\nH {float(h):g} m" for t, l, h in
                          zip(tests, ref["lambda_over_lpp"].values, ref["wave_height"].values)], fontsize=7)
        ax.set_ylabel("steady roll amplitude [deg]")
        ax.set_ylim(0, max(45.0, float(np.nanmax(_deg(ref["measured_amplitude"]))) + 8))
        ax.legend(loc="upper right", ncols=2)
        ax.set_title(title or f"Table 2: measured and simulated steady roll amplitude ({ref.attrs.get('rung', '')}, "
                              f"{ref.attrs.get('duration_s', float('nan')):.0f} s runs; n.e. = not excited)")
        _finish_axes(ax)
    return fig


def fig_traces(ds: xr.Dataset, test: int = 310, models: Sequence[str] = ("ikeda", "decay"), *,
               t_max_s: float = 1200.0, roll_limit_deg: float = 60.0, title: str = "") -> Figure:
    """Roll time traces of one test for several models, steady amplitudes and onsets marked (the paper's Fig. 3).

    Parameters
    ----------
    ds : xarray.Dataset
        :meth:`Table2Runner.simulate`'s result with traces.
    test : int
    models : sequence of str
    t_max_s : float
        Time axis end [s] (the runs' end if shorter).
    roll_limit_deg : float
        Roll axis limit [deg] (widened if a trace exceeds it).
    title : str

    Returns
    -------
    matplotlib.figure.Figure
    """
    if "roll" not in ds:
        raise ValueError("fig_traces: the result holds no roll traces (simulate(..., keep_traces=True))")
    j = _test_index(ds, test)
    models = _check_models(ds, models)
    t = ds["time"].values
    plt = _pyplot()
    with house_style():
        fig, ax = plt.subplots(figsize=(7.5, 3.2))
        peak = roll_limit_deg
        for k, m in enumerate(models):
            r = ds.sel(model=m).isel(test=j)
            y = _deg(r["roll"])
            peak = max(peak, float(np.max(np.abs(y))))
            onset, amp = float(r["onset_time"]), math.degrees(float(r["amplitude"]))
            lab = f"{NAMES.get(m, m)}: A {amp:.1f}°" + (f", onset {onset:.0f} s" if np.isfinite(onset) else ", no onset")
            ax.plot(t, y, color=COLORS.get(m), lw=0.9, label=lab, zorder=3 - k)
            if np.isfinite(onset):
                ax.axvline(onset, color=COLORS.get(m), ls=":", lw=0.9)
        ax.set_xlim(0, min(float(t_max_s), float(t[-1])))
        lim = 10.0 * math.ceil(peak / 10.0)
        ax.set_ylim(-lim, lim)
        ax.set_xlabel("time [s]")
        ax.set_ylabel("roll [deg]")
        meas = math.degrees(float(ds["measured_amplitude"][j]))
        ax.legend(loc="upper left", title=f"measured steady amplitude {meas:.2f}° (trace not public)")
        ax.set_title(title or f"Test {test}: roll traces ({ds.attrs.get('rung', '')}); dotted: onset")
        _finish_axes(ax)
    return fig


def fig_vs_measured(ds: xr.Dataset, test: int, model: str = "decay", *, band_deg: float = 1.0,
                    t_max_s: float | None = None, title: str = "", tank: xr.Dataset | None = None,
                    tank_label: str = "virtual tank (synthetic)") -> Figure:
    """A simulated trace against the measured steady amplitude drawn as a band (the paper's Figs. 4–5).

    The measured time trace of the paper is not public: only its steady amplitude (Table 2) is
    drawn, as bands ``±A_meas ± band_deg`` over the whole record, labelled so in the figure.

    Parameters
    ----------
    ds : xarray.Dataset
        :meth:`Table2Runner.simulate`'s result with traces.
    test : int
    model : str
    band_deg : float
        Half-width of the drawn bands [deg] (a drawing aid: Table 2 prints two decimals).
    t_max_s : float, optional
        Time axis end [s] (default the runs' end).
    title : str
    tank : xarray.Dataset, optional
        A virtual-tank record of the same test (``time`` [s], ``roll`` [rad];
        :mod:`rollkit.lab.hull_tank`), drawn beside the simulation and labelled synthetic in the
        figure itself.
    tank_label : str
        Its legend label (keep the word "synthetic").

    Returns
    -------
    matplotlib.figure.Figure
    """
    if "roll" not in ds:
        raise ValueError("fig_vs_measured: the result holds no roll traces (simulate(..., keep_traces=True))")
    if not (math.isfinite(band_deg) and band_deg >= 0):
        raise ValueError(f"fig_vs_measured: band_deg must be >= 0, got {band_deg!r}")
    j = _test_index(ds, test)
    _check_models(ds, [model])
    r = ds.sel(model=model).isel(test=j)
    t = ds["time"].values
    y = _deg(r["roll"])
    meas = math.degrees(float(ds["measured_amplitude"][j]))
    amp = math.degrees(float(r["amplitude"]))
    plt = _pyplot()
    with house_style():
        fig, ax = plt.subplots(figsize=(7.5, 3.2))
        for sign in (1, -1):
            ax.axhspan(sign * meas - band_deg, sign * meas + band_deg, color="0.55", alpha=0.35, lw=0,
                       label=f"measured steady amplitude ±{meas:.2f}° (Table 2)" if sign > 0 else None)
        if tank is not None:
            if "roll" not in tank or "time" not in tank.coords:
                raise ValueError("fig_vs_measured: the tank record needs 'time' and 'roll'")
            ax.plot(tank["time"].values, np.degrees(tank["roll"].values), color="0.25", lw=0.6, alpha=0.8,
                    label=tank_label)
        ax.plot(t, y, color=COLORS.get(model), lw=0.9, label=f"simulated, {NAMES.get(model, model)} damping: A {amp:.1f}°")
        onset = float(r["onset_time"])
        if np.isfinite(onset):
            ax.axvline(onset, color=COLORS.get(model), ls=":", lw=0.9, label=f"simulated onset {onset:.0f} s")
        ax.text(0.99, 0.03, "measured time trace not public:\nonly its steady amplitude is drawn",
                transform=ax.transAxes, ha="right", va="bottom", fontsize=7.5,
                bbox=dict(boxstyle="round", fc="white", ec="0.6"))
        ax.set_xlim(0, float(t[-1]) if t_max_s is None else min(float(t_max_s), float(t[-1])))
        top = float(np.max(np.abs(y)))
        if tank is not None:
            top = max(top, float(np.nanmax(np.abs(np.degrees(tank["roll"].values)))))
        lim = 10.0 * math.ceil(max(meas + band_deg, top, 20.0) / 10.0 + 0.5)
        ax.set_ylim(-lim, lim)
        ax.set_xlabel("time [s]")
        ax.set_ylabel("roll [deg]")
        ax.legend(loc="upper left", ncols=2)
        ax.set_title(title or f"Test {test}: {NAMES.get(model, model)} simulation ({ds.attrs.get('rung', '')}) "
                              f"against the experiment")
        _finish_axes(ax)
    return fig


def fig_extrapolation(curves: xr.Dataset, decay_range_rad: tuple[float, float], results: xr.Dataset, *,
                      test: int = 310, title: str = "") -> Figure:
    """The decay records' amplitude range against Table 2's, and what the extrapolated tail does.

    Left: ``ν_e(A)`` of the viscous damping of each model at the response frequency of
    ``test`` (the decay fit solid over the amplitudes its records covered, dashed beyond), the
    decay range shaded, Table 2's measured amplitudes as ticks. Right: each model's amplitude
    error against the measured amplitude, the decay range's end marked.

    Parameters
    ----------
    curves : xarray.Dataset
        :meth:`Table2Runner.damping_curves`'s result.
    decay_range_rad : tuple of float
        Smallest and largest half-cycle amplitude of the decay fit [rad].
    results : xarray.Dataset
        :meth:`Table2Runner.simulate`'s result.
    test : int
    title : str

    Returns
    -------
    matplotlib.figure.Figure
    """
    lo, hi = (float(v) for v in decay_range_rad)
    if not (0 <= lo < hi):
        raise ValueError(f"fig_extrapolation: decay_range_rad must be (low, high) with 0 <= low < high, got {decay_range_rad}")
    j = _test_index(curves, test)
    amp = _deg(curves["amplitude"])
    meas = _deg(results["measured_amplitude"])
    plt = _pyplot()
    with house_style():
        fig, (ax, bx) = plt.subplots(1, 2, figsize=(9.0, 3.6), width_ratios=(1.2, 1.0))
        ax.axvspan(math.degrees(lo), math.degrees(hi), color="#0072B2", alpha=0.12,
                   label=f"decay records: {math.degrees(lo):.1f}–{math.degrees(hi):.1f}°")
        ax.axvspan(meas.min(), meas.max(), color="0.3", alpha=0.12,
                   label=f"Table 2 measured: {meas.min():.1f}–{meas.max():.1f}°")
        for m in curves["model"].values:
            nu = curves["nu_e"].sel(model=m).isel(test=j).values
            col = COLORS.get(str(m))
            if str(m) == "decay":
                inside = amp <= math.degrees(hi)
                ax.plot(amp[inside], nu[inside], color=col, label="decay fit, viscous part")
                ax.plot(amp[amp >= math.degrees(hi)], nu[amp >= math.degrees(hi)], color=col, ls="--",
                        label="decay fit extrapolated")
            else:
                ax.plot(amp, nu, color=col, label=f"{NAMES.get(str(m), str(m))} viscous")
        ax.plot(meas, np.zeros_like(meas), "k|", markersize=14, markeredgewidth=1.5)
        ax.set_xlabel("roll amplitude A [deg]")
        ax.set_ylabel("viscous ν_e(A) added by the model [1/s]")
        ax.set_xlim(0, float(amp.max()))
        ax.set_ylim(bottom=0)
        w = float(results["response_frequency"].sel(test=int(test)))
        ax.set_title(f"Viscous damping at ω_e/2 = {w:.3f} rad/s (test {test})")
        ax.legend(loc="upper left")
        for k, m in enumerate(results["model"].values):
            r = results.sel(model=m)
            bx.plot(meas, _deg(r["error"]), _MARKERS[k % len(_MARKERS)], color=COLORS.get(str(m)),
                    label=f"{NAMES.get(str(m), str(m))}")
        bx.axhline(0.0, color="k", lw=0.8)
        bx.set_xlabel("measured steady amplitude [deg]")
        bx.set_ylabel("simulated − measured [deg]")
        ratio = meas.max() / math.degrees(hi)
        bx.set_title(f"Table 2 reaches {ratio:.1f}× the largest decay amplitude")
        bx.legend(loc="best")
        for a in (ax, bx):
            _finish_axes(a)
        if title:
            fig.suptitle(title)
    return fig


def fig_scale(loo: xr.Dataset, title: str = "") -> Figure:
    """Steady amplitude against the viscous damping scale per test, measured level and LOO picks.

    Parameters
    ----------
    loo : xarray.Dataset
        :func:`rollkit.analysis.table2.loo_scale_correction`'s result.
    title : str

    Returns
    -------
    matplotlib.figure.Figure
    """
    s = loo["scale"].values
    plt = _pyplot()
    palette = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#882255", "#000000")
    with house_style():
        fig, ax = plt.subplots(figsize=(7.0, 3.4))
        for j, test in enumerate(loo["test"].values):
            col = palette[j % len(palette)]
            ax.plot(s, _deg(loo["scaled_amplitude"][:, j]), "-o", color=col, ms=3, label=str(int(test)))
            ax.axhline(math.degrees(float(loo["measured_amplitude"][j])), color=col, ls=":", lw=0.8)
            ax.plot(float(loo["fitted_scale"][j]), math.degrees(float(loo["predicted_amplitude"][j])), "*", color=col,
                    ms=9, mec="k", mew=0.5)
        ax.axvline(1.0, color="0.4", lw=0.8)
        ax.set_xlabel(f"scale on the viscous damping of the {loo.attrs.get('model', '')} model [-]")
        ax.set_ylabel("steady roll amplitude [deg]")
        ax.legend(title="test (dotted: measured; ★ LOO)", ncols=4, loc="upper right")
        ax.set_title(title or f"Damping scale grid ({loo.attrs.get('rung', '')}); LOO MAE "
                              f"{math.degrees(float(loo['loo_mae'])):.1f}° vs uncorrected "
                              f"{math.degrees(float(loo['uncorrected_mae'])):.1f}°")
        _finish_axes(ax)
    return fig


# --------------------------------------------------------------------------------------------
# the ship inferred from Table 2 (rollkit.analysis.inference)
# --------------------------------------------------------------------------------------------

def _param_text(ds: xr.Dataset, i: int) -> str:
    parts = []
    for name in ds.data_vars:
        if not str(name).startswith("param_"):
            continue
        v = float(ds[name].values[i])
        if not math.isfinite(v):
            continue
        p = str(name)[len("param_"):]
        parts.append(f"{p} {v:+.2f}" + (" m" if p.endswith("_m") else ""))
    return ", ".join(parts) or "—"


def _amp_or_capsized(a: float) -> str:
    """An amplitude [rad] in degrees; NaN is a capsized run (branch_prediction's only NaN)."""
    return "capsized" if not math.isfinite(a) else f"{math.degrees(a):.1f}"


def inference_table(loo: xr.Dataset, damping: str = "ikeda", caption: str = "") -> Table:
    """Per held-out test: the fold's extension, both branches, the compared one, the error; MAE last.

    Parameters
    ----------
    loo : xarray.Dataset
        :func:`rollkit.analysis.inference.leave_one_out`'s result.
    damping : str
        Which held-out damping to show (one of ``loo.damping``).
    caption : str

    Returns
    -------
    Table
    """
    if damping not in [str(d) for d in loo["damping"].values]:
        raise ValueError(f"inference_table: damping {damping!r} not in {list(map(str, loo['damping'].values))}")
    d = loo.sel(damping=damping)
    rows = []
    held = [i for i, f in enumerate(loo["fold"].values) if str(f) != "all"]
    for i in held:
        rows.append({"test": str(loo["fold"].values[i]),
                     "cause": str(d["cause"].values[i]) + ("" if bool(d["named"].values[i]) else " (not named)"),
                     "params": _param_text(loo, i),
                     "meas": f"{math.degrees(float(d['measured'].values[i])):.1f}",
                     "small": _amp_or_capsized(float(d["small"].values[i])),
                     "large": _amp_or_capsized(float(d["large"].values[i])),
                     "branch": str(d["compared_branch"].values[i]),
                     "e": f"{math.degrees(float(d['error'].values[i])):+.1f}",
                     "rolls": "yes" if bool(d["rolls"].values[i]) else "no"})
    err = np.array([float(d["error"].values[i]) for i in held])
    rolls = int(sum(bool(d["rolls"].values[i]) for i in held))
    rows.append({"test": "MAE", "e": f"{math.degrees(float(np.mean(np.abs(err)))):.1f}",
                 "rolls": f"{rolls} of {len(held)}"})
    if "all" in [str(f) for f in loo["fold"].values]:
        i = [str(f) for f in loo["fold"].values].index("all")
        rows.append({"test": "all 8", "cause": str(d["cause"].values[i]) + (
            "" if bool(d["named"].values[i]) else " (not named)"), "params": _param_text(loo, i)})
    return table(rows, ["test", "cause", "params", "meas", "small", "large", "branch", "e", "rolls"],
                 headers={"cause": "extension (fitted on the others)", "params": "fitted", "meas": "measured [deg]",
                          "small": "from 2° [deg]", "large": "from 25° [deg]", "branch": "compared branch",
                          "e": "held-out error [deg]", "rolls": "rolls"},
                 caption=caption)


def fig_inference(loos: Mapping[str, xr.Dataset], lambda_over_lpp: Mapping[str, float],
                  wave_height_m: Mapping[str, float], *, damping: str = "ikeda", title: str = "") -> Figure:
    """Held-out amplitudes of each inference against the measured ones, over λ/Lpp per wave height.

    Parameters
    ----------
    loos : mapping of str to xarray.Dataset
        Label -> :func:`rollkit.analysis.inference.leave_one_out` result.
    lambda_over_lpp, wave_height_m : mapping of str to float
        Per test name: λ/Lpp and H [m] (Table 2's).
    damping : str
    title : str

    Returns
    -------
    matplotlib.figure.Figure
    """
    plt = _pyplot()
    palette = ("#D55E00", "#0072B2", "#009E73", "#CC79A7")
    heights = sorted({float(h) for h in wave_height_m.values()})
    with house_style():
        fig, axes = plt.subplots(1, len(heights), figsize=(3.6 * len(heights), 3.3), sharey=True, squeeze=False)
        for ax, h in zip(axes[0], heights):
            tests = sorted([t for t, hh in wave_height_m.items() if float(hh) == h], key=lambda t: lambda_over_lpp[t])
            x = [lambda_over_lpp[t] for t in tests]
            first = next(iter(loos.values()))
            folds = [str(f) for f in first["fold"].values]
            ax.plot(x, [math.degrees(float(first["measured"].values[folds.index(t)])) for t in tests], "-o",
                    color=COLORS["measured"], label="measured (Table 2)")
            for k, (label, ds) in enumerate(loos.items()):
                d = ds.sel(damping=damping)
                f = [str(v) for v in ds["fold"].values]
                y = [math.degrees(float(d["predicted"].values[f.index(t)])) for t in tests]
                rolls = [bool(d["rolls"].values[f.index(t)]) for t in tests]
                col = palette[k % len(palette)]
                ax.plot(x, y, "--", color=col, label=f"{label} (held out)")
                ax.scatter([xi for xi, r in zip(x, rolls) if r], [yi for yi, r in zip(y, rolls) if r], color=col,
                           zorder=3, s=22)
                ax.scatter([xi for xi, r in zip(x, rolls) if not r], [yi for yi, r in zip(y, rolls) if not r],
                           facecolor="white", edgecolor=col, zorder=3, s=22)
            ax.set_title(f"H = {h:g} m")
            ax.set_xlabel("λ/Lpp [-]")
            _finish_axes(ax)
        axes[0][0].set_ylabel("steady roll amplitude [deg]")
        axes[0][-1].legend(loc="lower left", fontsize=7)
        fig.suptitle(title or f"Each test predicted by a ship inferred from the other seven ({damping} damping; "
                              "open: does not roll)", fontsize=9)
    return fig
