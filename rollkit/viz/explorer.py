"""A live explorer of parametric roll in JupyterLab: :func:`parametric_roll_explorer` (ipywidgets).

The widgets and the four panels' figures over the controller :class:`rollkit.lab.explorer.Explorer`
(the settings :class:`~rollkit.lab.explorer.ExplorerState`, the runs, the GZ curves, the Floquet
point, the amplitude map, the command line and saving; re-exported here). Every change is
debounced (:data:`DEBOUNCE_S`) and runs in a worker thread; the Floquet point and the map follow in
a background thread after a quiet moment (:data:`BACKGROUND_QUIET_S`). Everything shown is a
simulation of the reconstructed C11 hull; no number of the explorer is a measurement.
"""

from __future__ import annotations

import dataclasses
import io as _bytes_io
import math
import threading
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
import xarray as xr

from rollkit.lab.explorer import (DAMPINGS, HEADINGS, MAX_DURATION_S, RUNGS, SEAS, Cancelled, Explorer,
                                  ExplorerState)
from rollkit.viz.decay import HOUSE_RC, PALETTE, _finish_axes, house_style

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["DAMPINGS", "HEADINGS", "RUNGS", "SEAS", "Cancelled", "Explorer", "ExplorerState", "ExplorerWidget",
           "fig_floquet", "fig_gz", "fig_map", "fig_trace", "figure_png", "parametric_roll_explorer"]

#: debounce of the widgets [s]: a burst of changes runs once, for the last
DEBOUNCE_S = 0.08
#: quiet time [s] before the Floquet point and the map of a setting start (they yield to new runs)
BACKGROUND_QUIET_S = 0.3


# ---------------------------------------------------------------------------------------------
# Figures (drawing only: no pyplot, so they can be drawn in the widgets' threads)

def _figure(figsize: tuple[float, float], ncols: int = 1, nrows: int = 1, **kw):
    from matplotlib.figure import Figure

    # fixed margins: the constrained layout costs ~0.1 s a figure, a fifth of the redraw budget
    fig = Figure(figsize=figsize, dpi=HOUSE_RC["figure.dpi"], layout="none")
    fig.subplots_adjust(left=0.62 / figsize[0] + 0.04, right=0.97 if ncols == 1 else 0.9,
                        bottom=0.45 / figsize[1] + 0.02, top=1 - 0.3 / figsize[1], hspace=0.12)
    axes = fig.subplots(nrows, ncols, squeeze=False, **kw)
    return fig, axes


def fig_trace(ds: xr.Dataset, result: dict, *, title: str = "") -> "Figure":
    """The roll time trace (and heave and pitch on the hull rungs) with the onset and the steady amplitude marked.

    Parameters
    ----------
    ds : xarray.Dataset
        One run of :meth:`Explorer.run`.
    result : dict
        Its :meth:`Explorer.result`.
    """
    run = ds.isel(run=0)
    hull = "heave" in run and "pitch" in run and result.get("rung") not in ("gz", None) and \
        float(np.abs(run["heave"].values).max()) > 0
    with house_style():
        fig, axes = _figure((7.2, 4.2 if hull else 2.8), nrows=2 if hull else 1, sharex=True)
        ax = axes[0, 0]
        t = run["time"].values
        ax.plot(t, np.degrees(run["roll"].values), color=PALETTE[0], lw=0.9, label="roll")
        a = result.get("steady_amplitude_deg")
        if a is not None:
            mean = result.get("mean_roll_deg") or 0.0
            for s in (1, -1):
                ax.axhline(mean + s * a, color=PALETTE[1], ls="--", lw=1.0,
                           label=f"steady amplitude {a:.2f} deg" if s == 1 else None)
        onset = result.get("onset_time_s")
        if onset is not None:
            ax.axvline(onset, color=PALETTE[2], ls=":", lw=1.4, label=f"onset {onset:.0f} s")
        if result.get("capsized"):
            ax.axvline(float(run["capsize_time"]), color="k", lw=1.2, label="capsize")
        ax.set_ylabel("roll [deg]")
        ax.legend(loc="upper left", ncol=3)
        ax.set_title(title or "roll", loc="left")
        _finish_axes(ax)
        if hull:
            ax2 = axes[1, 0]
            ax2.plot(t, run["heave"].values, color=PALETTE[3], lw=0.9, label="heave [m]")
            ax2.plot(t, np.degrees(run["pitch"].values), color=PALETTE[4], lw=0.9, label="pitch [deg]")
            ax2.set_ylabel("heave [m], pitch [deg]")
            ax2.legend(loc="upper left", ncol=2)
            _finish_axes(ax2)
        axes[-1, 0].set_xlabel("time [s]")
    return fig


def fig_gz(curves: xr.Dataset, *, title: str = "") -> "Figure":
    """GZ(φ) in calm water, with the crest and the trough amidships (:meth:`Explorer.gz_curves`)."""
    styles = {"calm": ("k", "-", "calm water"), "crest": (PALETTE[1], "--", "crest amidships"),
              "trough": (PALETTE[0], "-.", "trough amidships")}
    with house_style():
        fig, axes = _figure((3.6, 2.8))
        ax = axes[0, 0]
        for name, (c, ls, label) in styles.items():
            if name in curves:
                ax.plot(curves["heel"].values, curves[name].values, color=c, ls=ls, label=label)
        ax.axhline(0.0, color="#888888", lw=0.6)
        ax.set_xlim(0, 80)
        ax.set_xlabel("heel [deg]")
        ax.set_ylabel("GZ [m]")
        ax.set_title(title or "GZ in waves (gz rung)", loc="left")
        ax.legend(loc="best")
        _finish_axes(ax)
    return fig


def fig_floquet(point: dict | None, *, title: str = "") -> "Figure":
    """The operating point on the Ince–Strutt chart: ω_e/ω0 × q, the first tongue at the current damping.

    The undamped tongue is :func:`rollkit.stability.floquet.first_tongue_boundaries`; the damped
    one the zero contour of :func:`rollkit.stability.floquet.floquet_multipliers`' growth rate
    at the point's ``nu`` and ``omega0`` (:meth:`Explorer.floquet_point`).
    """
    from rollkit.stability.floquet import first_tongue_boundaries, floquet_multipliers, physical_parameters

    with house_style():
        fig, axes = _figure((3.6, 2.8))
        ax = axes[0, 0]
        if point is None:
            ax.text(0.5, 0.5, "no parametric excitation\n(calm water, irregular sea\nor beam seas)",
                    ha="center", va="center", transform=ax.transAxes)
            ax.set_axis_off()
            return fig
        w0, nu = point["omega0"], point["nu"]
        q_top = max(1.0, 1.3 * point["q"])
        ratio_pt = point["omega_e"] / w0
        r = np.linspace(1.0, max(3.2, 1.15 * ratio_pt), 90)
        q = np.linspace(0.0, q_top, 60)
        R, Q = np.meshgrid(r, q)
        growth = floquet_multipliers(w0, R * w0, Q, nu, n_steps=128).growth_rate
        ax.contourf(R, Q, growth > 0, levels=[0.5, 1.5], colors=[PALETTE[5]], alpha=0.35)
        ax.contour(R, Q, growth, levels=[0.0], colors=[PALETTE[0]], linewidths=1.2)
        qm = np.linspace(0.0, 2.5, 80)
        for bound in first_tongue_boundaries(qm):
            ok = bound > 0.05
            we, qq = physical_parameters(bound[ok], qm[ok], w0)
            ax.plot(we / w0, qq, color="#777777", ls=":", lw=1.0)
        ax.plot([ratio_pt], [point["q"]], marker="o", ms=7, color=PALETTE[1] if point["growth_rate"] > 0 else "k",
                label=f"operating point: growth {point['growth_rate']:+.4f} 1/s")
        ax.plot([], [], color=PALETTE[0], label=f"unstable at nu = {nu:.4f} 1/s")
        ax.plot([], [], color="#777777", ls=":", label="undamped tongue")
        ax.set_xlim(r[0], r[-1])
        ax.set_ylim(0, q_top)
        ax.set_xlabel("omega_e / omega0")
        ax.set_ylabel("GM modulation q")
        ax.set_title(title or "Ince-Strutt (Floquet)", loc="left")
        ax.legend(loc="upper right", fontsize=6.5)
        _finish_axes(ax)
    return fig


def fig_map(amap: xr.Dataset | None, state: ExplorerState | None = None, *, title: str = "") -> "Figure":
    """The steady amplitude over λ/Lpp × H (:meth:`Explorer.amplitude_map`); cells not yet run are blank."""
    with house_style():
        fig, axes = _figure((3.6, 2.8))
        ax = axes[0, 0]
        if amap is None:
            ax.text(0.5, 0.5, "amplitude map: regular waves only", ha="center", va="center", transform=ax.transAxes)
            ax.set_axis_off()
            return fig
        fig.subplots_adjust(right=0.78)
        lam, h = amap["lambda_over_lpp"].values, amap["wave_height"].values
        a = amap["steady_amplitude"].values
        status = amap["status"].values
        shown = np.where(amap["capsized"].values, 80.0, a)
        mesh = ax.pcolormesh(_edges(lam), _edges(h), np.ma.masked_invalid(shown), vmin=0, vmax=40, cmap="viridis",
                             shading="flat")
        fig.colorbar(mesh, ax=ax, label="steady amplitude [deg]", fraction=0.08, pad=0.03)
        for i in range(h.size):
            for j in range(lam.size):
                text = {-1: "", 1: "brk", 3: "fail"}.get(int(status[i, j]))
                if text is None:
                    text = "cap" if amap["capsized"].values[i, j] else ("-" if not np.isfinite(a[i, j]) else f"{a[i, j]:.0f}")
                ax.text(lam[j], h[i], text, ha="center", va="center", fontsize=6.5,
                        color="w" if np.isfinite(shown[i, j]) and shown[i, j] < 25 else "k")
        if state is not None and state.lambda_over_lpp is not None:
            ax.plot([state.lambda_over_lpp], [state.wave_height_m], marker="s", mfc="none", mec=PALETTE[1], ms=14,
                    mew=1.6)
        done = int((status >= 0).sum())
        ax.set_xlabel("lambda / Lpp")
        ax.set_ylabel("H [m]")
        ax.set_title(title or f"gz rung, {done}/{status.size} cells", loc="left")
    return fig


def _edges(x: np.ndarray) -> np.ndarray:
    x = np.asarray(x, float)
    if x.size == 1:
        return np.array([x[0] - 0.5, x[0] + 0.5])
    mid = 0.5 * (x[1:] + x[:-1])
    return np.concatenate([[2 * x[0] - mid[0]], mid, [2 * x[-1] - mid[-1]]])


def figure_png(fig: "Figure") -> bytes:
    """A figure as PNG bytes (Agg, no pyplot)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(fig)
    buf = _bytes_io.BytesIO()
    with house_style():
        fig.savefig(buf, format="png", dpi=HOUSE_RC["figure.dpi"])
    return buf.getvalue()


# ---------------------------------------------------------------------------------------------
# Widgets: controls wired to an Explorer

@dataclass
class _Timing:
    """Wall times of the widget's last redraw [s], from the change: ``run_s`` to the run's end (the
    debounce included), ``total_s`` to the trace and readout shown, ``panels_s`` to the GZ panel
    shown too; ``draw_s`` the trace's drawing alone; ``history`` (state, total_s) per redraw."""

    run_s: float = math.nan
    draw_s: float = math.nan
    total_s: float = math.nan
    panels_s: float = math.nan
    redraws: int = 0
    history: list = field(default_factory=list)


class ExplorerWidget:
    """The widgets of :func:`parametric_roll_explorer` (display it; ``.widget`` is the ipywidgets box).

    Every control makes a new :class:`ExplorerState` (:meth:`state_from_controls`); a change is
    debounced (:data:`DEBOUNCE_S`) and runs in a worker thread, a newer change making the running
    one stale (a generation counter: a stale 3dof/6dof run is aborted from its progress callback by
    :class:`Cancelled`, a stale result is dropped). The panels are PNG images (``Image`` widgets):
    the trace and the readout first, the GZ panel next, then — in a second thread, once no change
    has come for :data:`BACKGROUND_QUIET_S` — the Floquet point and the amplitude map, filled cell
    by cell and restarted on every change. Every widget carries a CSS class ``rollkit-<name>``
    (``rollkit-height``, ``rollkit-rung``, ``rollkit-trace``, ``rollkit-amplitude``, ...).
    ``synchronous=True`` runs every change in the calling thread (tests, headless runs).
    """

    def __init__(self, explorer: Explorer, *, synchronous: bool = False, map_enabled: bool = True) -> None:
        import ipywidgets as w

        self.explorer = explorer
        self.synchronous = bool(synchronous)
        self.map_enabled = bool(map_enabled)
        self.timing = _Timing()
        self._generation = 0
        self._cond = threading.Condition()
        self._pending: tuple[int, ExplorerState, float] | None = None
        self._worker: threading.Thread | None = None
        self._map_thread: threading.Thread | None = None
        self._map_request: tuple[int, ExplorerState] | None = None
        self._closed = False
        self._busy = 0
        self._gz_png: dict = {}
        self.last_map: xr.Dataset | None = None
        s = explorer.state
        data, _ = explorer._file(s)
        kg0, kxx0 = float(data["kg_m"]), float(data["kxx_m"])

        def cls(widget, name):
            widget.add_class(f"rollkit-{name}")
            return widget

        slider = dict(continuous_update=False, style={"description_width": "110px"}, layout=w.Layout(width="340px"))
        self.controls = {
            "sea": cls(w.Dropdown(options=list(SEAS), value=s.sea, description="sea", **_small()), "sea"),
            "wave_height_m": cls(w.FloatSlider(value=s.wave_height_m, min=0.0, max=15.0, step=0.5,
                                               description="H [m]", **slider), "height"),
            "wave_given": cls(w.ToggleButtons(options=[("λ/Lpp", "length"), ("period", "period")],
                                              value="length" if s.lambda_over_lpp is not None else "period",
                                              description="wave by", style={"button_width": "80px"}), "wave-given"),
            "lambda_over_lpp": cls(w.FloatSlider(value=s.lambda_over_lpp if s.lambda_over_lpp is not None else 1.0,
                                                 min=0.4, max=2.0, step=0.05, description="λ/Lpp [-]", **slider),
                                   "lambda"),
            "wave_period_s": cls(w.FloatSlider(value=s.wave_period_s if s.wave_period_s is not None else 12.95,
                                               min=5.0, max=25.0, step=0.05, description="T [s]", **slider),
                                 "period"),
            "heading_deg": cls(w.Dropdown(options=[(f"{k} ({v:g}°)", v) for k, v in HEADINGS.items()]
                                          + ([] if s.heading_deg in HEADINGS.values() else
                                             [(f"given ({s.heading_deg:g}°)", s.heading_deg)]),
                                          value=s.heading_deg, description="heading", **_small()), "heading"),
            "speed_kn": cls(w.FloatSlider(value=s.speed_kn, min=0.0, max=20.0, step=0.5, description="speed [kn]",
                                          **slider), "speed"),
            "kg_m": cls(w.BoundedFloatText(value=s.kg_m or kg0, min=0.5 * kg0, max=1.5 * kg0, step=0.05,
                                           description="KG [m]", **_small()), "kg"),
            "kxx_m": cls(w.BoundedFloatText(value=s.kxx_m or kxx0, min=0.5 * kxx0, max=2.0 * kxx0, step=0.1,
                                            description="kxx [m]", **_small()), "kxx"),
            "damping": cls(w.Dropdown(options=list(DAMPINGS), value=s.damping, description="damping", **_small()),
                           "damping"),
            "damping_scale": cls(w.FloatSlider(value=s.damping_scale, min=0.0, max=3.0, step=0.05,
                                               description="damping ×", **slider), "scale"),
            "rung": cls(w.Dropdown(options=list(RUNGS), value=s.rung, description="rung", **_small()), "rung"),
            "duration_s": cls(w.BoundedFloatText(value=s.duration_s, min=10.0, max=MAX_DURATION_S, step=100.0,
                                                 description="duration [s]", **_small()), "duration"),
            "hs_m": cls(w.BoundedFloatText(value=s.hs_m, min=0.5, max=25.0, step=0.5, description="Hs [m]",
                                           **_small()), "hs"),
            "tp_s": cls(w.BoundedFloatText(value=s.tp_s, min=3.0, max=40.0, step=0.5, description="Tp [s]",
                                           **_small()), "tp"),
            "seed": cls(w.BoundedIntText(value=s.seed, min=0, max=2**31 - 1, description="seed", **_small()), "seed"),
        }
        self._kg0, self._kxx0 = kg0, kxx0
        for name, c in self.controls.items():
            c.observe(self._on_change, names="value")
        self.status = cls(w.HTML(value="", layout=w.Layout(width="100%")), "status")
        self.amplitude = cls(w.HTML(value="", layout=w.Layout(width="70%")), "amplitude")
        self.progress = cls(w.FloatProgress(value=0.0, min=0.0, max=1.0, description="run",
                                            layout=w.Layout(width="340px", visibility="hidden")), "progress")
        self.command = cls(w.Textarea(value="", disabled=True, layout=w.Layout(width="100%", height="64px")),
                           "command")
        self.save_path = cls(w.Text(value="work/explorer_run.csv", description="save as", **_small()), "save-path")
        self.save_button = cls(w.Button(description="save", icon="save", tooltip="write the run (CSV or netCDF) with "
                                        "its metadata and the equivalent rollkit simulate command"), "save")
        self.save_button.on_click(self._on_save)
        self.images = {name: cls(w.Image(format="png", layout=w.Layout(width=width)), name)
                       for name, width in (("trace", "100%"), ("gz", "33%"), ("floquet", "33%"), ("map", "33%"))}
        left = w.VBox([self.controls[k] for k in ("sea", "wave_height_m", "wave_given", "lambda_over_lpp",
                                                   "wave_period_s", "heading_deg", "speed_kn", "hs_m", "tp_s", "seed")])
        right = w.VBox([self.controls[k] for k in ("kg_m", "kxx_m", "damping", "damping_scale", "rung",
                                                    "duration_s")] + [w.HBox([self.save_path, self.save_button])])
        self.widget = cls(w.VBox([w.HBox([left, right]), w.HBox([self.amplitude, self.progress]), self.status,
                                  self.images["trace"],
                                  w.HBox([self.images["gz"], self.images["floquet"], self.images["map"]]),
                                  self.command]), "explorer")
        self.widget.app = self
        self._sea_controls()
        self.refresh()

    # -------------------------------------------------------------- state from the controls
    def state_from_controls(self) -> ExplorerState:
        """The :class:`ExplorerState` the controls show (KG and k_xx None when they are the ship file's)."""
        c = {k: v.value for k, v in self.controls.items()}
        kg = None if abs(c["kg_m"] - self._kg0) < 1e-9 else float(c["kg_m"])
        kxx = None if abs(c["kxx_m"] - self._kxx0) < 1e-9 else float(c["kxx_m"])
        by_period = c["wave_given"] == "period"
        return self.explorer.state.replace(
            sea=c["sea"], wave_height_m=float(c["wave_height_m"]),
            lambda_over_lpp=None if by_period else float(c["lambda_over_lpp"]),
            wave_period_s=float(c["wave_period_s"]) if by_period else None, heading_deg=float(c["heading_deg"]), speed_kn=float(c["speed_kn"]), kg_m=kg,
            kxx_m=kxx, damping=c["damping"], damping_scale=float(c["damping_scale"]), rung=c["rung"],
            duration_s=float(c["duration_s"]), hs_m=float(c["hs_m"]), tp_s=float(c["tp_s"]), seed=int(c["seed"]))

    def _sea_controls(self) -> None:
        regular = self.controls["sea"].value == "regular"
        by_period = self.controls["wave_given"].value == "period"
        for k in ("wave_height_m", "wave_given"):
            self.controls[k].disabled = not regular
        self.controls["lambda_over_lpp"].disabled = not regular or by_period
        self.controls["wave_period_s"].disabled = not regular or not by_period
        for k in ("hs_m", "tp_s", "seed"):
            self.controls[k].disabled = regular

    def _on_change(self, change: dict | None = None) -> None:
        if change is not None and change.get("owner") in (self.controls["sea"], self.controls["wave_given"]):
            self._sea_controls()
        self.refresh()

    # -------------------------------------------------------------- the run pipeline
    def refresh(self) -> None:
        """Run and redraw for the controls' state (debounced in a worker thread unless synchronous)."""
        t0 = time.perf_counter()
        try:
            state = self.state_from_controls()
            state.validate()
        except ValueError as exc:
            self._bump()
            self.status.value = f"<span style='color:#b00'>cannot run: {_esc(exc)}</span>"
            return
        gen = self._bump()
        if self.synchronous:
            self._process(gen, state, t0)
            return
        with self._cond:
            self._pending = (gen, state, t0)
            if self._worker is None or not self._worker.is_alive():
                self._worker = threading.Thread(target=self._work_loop, name="rollkit-explorer-run", daemon=True)
                self._worker.start()
            self._cond.notify_all()

    def _bump(self) -> int:
        with self._cond:
            self._generation += 1
            return self._generation

    def stale(self, gen: int) -> bool:
        """Whether a newer setting superseded the run of generation ``gen``."""
        return gen != self._generation or self._closed

    def _work_loop(self) -> None:
        while not self._closed:
            with self._cond:
                while self._pending is None and not self._closed:
                    if not self._cond.wait(timeout=30.0):
                        self._worker = None
                        return
                if self._closed:
                    return
                gen, state, t0 = self._pending
            time.sleep(DEBOUNCE_S)   # debounce: a burst of changes runs once, for the last
            with self._cond:
                if self._pending is None or self._pending[0] != gen:
                    continue
                self._pending = None
                self._busy += 1
            try:
                self._process(gen, state, t0)
            except Exception as exc:   # noqa: BLE001 - shown in the status line, the worker lives on
                if not self.stale(gen):
                    self.status.value = f"<span style='color:#b00'>error: {_esc(exc)}</span>"
            finally:
                with self._cond:
                    self._busy -= 1

    def _process(self, gen: int, state: ExplorerState, t0: float) -> None:
        ex = self.explorer
        slow = state.rung != "gz" or state.damping == "blended" or not self._ready(state)
        if slow:
            what = {"3dof": "3dof rung", "6dof": "6dof rung"}.get(state.rung, "gz rung")
            note = "" if self._ready(state) else " (first run of this ship/speed: radiation model and tables)"
            self.status.value = f"running the {what}{note} ..."

        def progress(step: int, n: int) -> None:
            if self.stale(gen):
                raise Cancelled("superseded by a newer setting")
            self.progress.layout.visibility = "visible"
            self.progress.value = step / max(n, 1)

        try:
            ds = ex.run(state, progress=progress)
        except Cancelled:
            return
        except ValueError as exc:
            if not self.stale(gen):
                self.status.value = f"<span style='color:#b00'>cannot run: {_esc(exc)}</span>"
                self.progress.layout.visibility = "hidden"
            return
        finally:
            if state.rung != "gz" and not self.stale(gen):
                self.progress.layout.visibility = "hidden"
        if self.stale(gen):
            return
        t_run = time.perf_counter()
        ex.state = state   # the controller follows the controls (command_line(), save())
        result = ex.result(ds)
        trace = figure_png(fig_trace(ds, result, title=_title(state)))
        if self.stale(gen):
            return
        # the trace and its readout first (the redraw a user waits for), then the GZ panel
        self.images["trace"].value = trace
        self.amplitude.value = f"<b>{_esc(ex.readout(ds))}</b>"
        self.command.value = ex.command_line(state)
        t_draw = time.perf_counter()
        curves = ex.gz_curves(state)
        key = hash(tuple(np.round(np.concatenate([curves[v].values for v in curves.data_vars]), 9)))
        if key not in self._gz_png:   # the GZ panel changes with the wave and the ship only
            self._gz_png = {key: figure_png(fig_gz(curves))}
        if self.stale(gen):
            return
        self.images["gz"].value = self._gz_png[key]
        t_gz = time.perf_counter()
        self.timing.run_s, self.timing.draw_s = t_run - t0, t_draw - t_run
        self.timing.total_s = t_draw - t0
        self.timing.panels_s = t_gz - t0
        self.timing.redraws += 1
        self.timing.history.append((state, self.timing.total_s))
        self.status.value = (f"{state.rung} rung: ran and redrew the trace in {self.timing.total_s:.2f} s (GZ panel "
                             f"{self.timing.panels_s:.2f} s); all runs are simulations of the reconstructed hull")
        self._start_map(gen, state)

    def _ready(self, state: ExplorerState) -> bool:
        ex = self.explorer
        try:
            key = (ex._ship_key(state), round(float(state.speed_kn), 12))
        except ValueError:
            return False
        return key in ex._rads

    # -------------------------------------------------------------- the amplitude map
    def _start_map(self, gen: int, state: ExplorerState) -> None:
        """The slower panels of a run, after its trace: the Floquet point, then the amplitude map (second thread)."""
        if self.synchronous:
            self._background(gen, state)
            return
        with self._cond:
            self._map_request = (gen, state)
            if self._map_thread is None or not self._map_thread.is_alive():
                self._map_thread = threading.Thread(target=self._map_loop, name="rollkit-explorer-map", daemon=True)
                self._map_thread.start()
            self._cond.notify_all()

    def _background(self, gen: int, state: ExplorerState) -> None:
        # the run thread first: start only once no change has come for a moment (the Floquet point
        # of a new wave holds the interpreter ~0.7 s, and a redraw should not wait for it)
        while not self.synchronous and not self.stale(gen):
            with self._cond:
                quiet = self._pending is None and self._busy <= 1
            if quiet:
                time.sleep(BACKGROUND_QUIET_S)
                with self._cond:
                    if self._pending is None and self._busy <= 1:
                        break
            else:
                time.sleep(0.05)
        if self.stale(gen):
            return
        try:
            point = self.explorer.floquet_point(state)
        except ValueError as exc:
            point = None
            self.status.value += f" (no Floquet point: {_esc(exc)})"
        floquet = figure_png(fig_floquet(point))
        if self.stale(gen):
            return
        self.images["floquet"].value = floquet
        if not self.map_enabled or state.sea != "regular":
            self.images["map"].value = figure_png(fig_map(None))
            return
        self._fill_map(gen, state)

    def _map_loop(self) -> None:
        while not self._closed:
            with self._cond:
                while self._map_request is None and not self._closed:
                    if not self._cond.wait(timeout=30.0):
                        self._map_thread = None
                        return
                if self._closed:
                    return
                gen, state = self._map_request
                self._map_request = None
                self._busy += 1
            try:
                self._background(gen, state)
            except Exception as exc:  # noqa: BLE001 - shown, the thread lives on
                if not self.stale(gen):
                    self.status.value += f" (map: {_esc(exc)})"
            finally:
                with self._cond:
                    self._busy -= 1

    def _fill_map(self, gen: int, state: ExplorerState) -> xr.Dataset | None:
        last = [0.0]

        def on_cell(amap: xr.Dataset) -> None:
            now = time.perf_counter()
            if now - last[0] > 0.4 or bool((amap["status"].values >= 0).all()):
                last[0] = now
                png = figure_png(fig_map(amap, state))
                if not self.stale(gen):
                    self.images["map"].value = png

        try:
            amap = self.explorer.amplitude_map(state, cancelled=lambda: self.stale(gen), on_cell=on_cell)
        except Cancelled:
            return None
        self.last_map = amap
        return amap

    # -------------------------------------------------------------- save
    def _on_save(self, _button=None) -> None:
        path = self.save_path.value.strip()
        try:
            written = self.explorer.save(path)
        except (ValueError, OSError) as exc:
            self.status.value = f"<span style='color:#b00'>not saved: {_esc(exc)}</span>"
            return
        self.status.value = f"saved {_esc(written)} (with its metadata and the rollkit simulate command)"

    def wait(self, timeout: float = 60.0) -> bool:
        """Wait until no run or map is pending or running (tests); True when idle within ``timeout`` [s]."""
        end = time.time() + timeout
        while time.time() < end:
            with self._cond:
                busy = self._pending is not None or self._map_request is not None or self._busy
            if not busy:
                return True
            time.sleep(0.05)
        return False

    def close(self) -> None:
        """Stop the threads (their runs are cancelled) and close the widgets."""
        self._closed = True
        with self._cond:
            self._cond.notify_all()
        self.widget.close()

    def _repr_mimebundle_(self, **kwargs):
        return self.widget._repr_mimebundle_(**kwargs)


def _small() -> dict:
    import ipywidgets as w

    return {"style": {"description_width": "110px"}, "layout": w.Layout(width="240px")}


def _esc(x: Any) -> str:
    import html

    return html.escape(str(x))


def _title(state: ExplorerState) -> str:
    if state.sea == "regular":
        wave = (f"H {state.wave_height_m:g} m, λ/Lpp {state.lambda_over_lpp:g}" if state.lambda_over_lpp is not None
                else f"H {state.wave_height_m:g} m, T {state.wave_period_s:g} s")
    else:
        wave = f"{state.sea} Hs {state.hs_m:g} m, Tp {state.tp_s:g} s, seed {state.seed}"
    return (f"{state.rung}: {wave}, heading {state.heading_deg:g}°, {state.speed_kn:g} kn, damping {state.damping}"
            + (f" ×{state.damping_scale:g}" if state.damping_scale != 1 else "") + " (simulation)")


def parametric_roll_explorer(ship: str = "data/c11/ship.json", *, synchronous: bool = False, map_enabled: bool = True,
                             **settings: Any) -> ExplorerWidget:
    """The live explorer of parametric roll (ipywidgets): controls, four panels, a save button.

    Parameters
    ----------
    ship : str
        Ship file (a relative path not found from the working folder is tried from the
        repository root).
    synchronous : bool
        Run every change in the calling thread (tests); default: a debounced worker thread.
    map_enabled : bool
        Fill the amplitude map around the operating point in the background.
    **settings
        Initial :class:`ExplorerState` fields (edge units: ``wave_height_m``, ``lambda_over_lpp``,
        ``heading_deg``, ``speed_kn``, ``kg_m``, ``kxx_m``, ``damping``, ``damping_scale``, ``rung``,
        ``duration_s``, ``sea``, ``hs_m``, ``tp_s``, ``seed``, ...).

    Returns
    -------
    ExplorerWidget
        Display it (``display(explorer)``); ``.explorer`` is its :class:`Explorer`, ``.widget`` the box.
    """
    unknown = sorted(set(settings) - {f.name for f in dataclasses.fields(ExplorerState)})
    if unknown:
        raise ValueError(f"{unknown[0]}: not a setting of the explorer; expected one of "
                         f"{', '.join(f.name for f in dataclasses.fields(ExplorerState))}")
    return ExplorerWidget(Explorer(ExplorerState(ship=ship, **settings)), synchronous=synchronous,
                          map_enabled=map_enabled)
