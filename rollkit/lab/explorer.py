"""The explorer's controller: the settings of a run and everything the live explorer shows, without widgets.

The widgets and figures are :mod:`rollkit.viz.explorer` (:func:`~rollkit.viz.explorer.parametric_roll_explorer`).

A plain controller, testable without a browser: :class:`ExplorerState` holds the
settings in edge units (metres, knots, degrees; the unit in each name), :class:`Explorer`
runs them through the library and answers

- :meth:`Explorer.run` — the run's Dataset (the ladder's schema, :mod:`rollkit.dynamics.result`);
- :meth:`Explorer.result` — the ``rollkit simulate --json`` summary of a run;
- :meth:`Explorer.gz_curves` — GZ(φ) in calm water, with the crest and the trough amidships;
- :meth:`Explorer.floquet_point` — the operating point on the Ince–Strutt/Floquet chart
  (:func:`rollkit.lab.sweep.floquet_map`, the gz rung linearised at the upright);
- :meth:`Explorer.amplitude_map` — the steady amplitude over λ/Lpp × H around the operating
  point, cell by cell, cancellable;
- :meth:`Explorer.command_line` — the equivalent ``rollkit simulate`` command, and what it
  cannot express;
- :meth:`Explorer.save` — the run as CSV or netCDF with its metadata and that command line,
  written atomically (a temporary file, then a rename).

No physics is written here. A regular-wave run is the composition
:func:`rollkit.dynamics.ladder.simulate_ship` makes — the cached radiation model
(:func:`rollkit.hydrodynamics.cache.cached_radiation_model`, as the command line), the
response frequency, :func:`~rollkit.dynamics.ladder.ship_simulator`,
:func:`~rollkit.dynamics.ladder.roll_damping_for` and the simulator's ``simulate`` with the
command line's defaults (step, initial roll 2°, no heave or pitch offset) — with two caches
kept between runs: the gz rung's GZ-in-waves tables (per ship and wave) and the viscous roll
dampings (per ship, speed and response frequency). ``blended`` damping runs
:func:`~rollkit.dynamics.ladder.simulate_ship` itself; irregular seas run
:func:`rollkit.dynamics.sea_runs.simulate_sea` on a seeded
:func:`rollkit.core.seas.irregular_sea`. A damping scale other than 1 multiplies the viscous
roll damping (:func:`rollkit.damping.roll.scale_damping`; ``rollkit simulate --damping-scale``).

KG and k_xx other than the ship file's make a ship ``dataclasses.replace(ship, kg_m=...,
kxx_m=...)``; the command line takes it as a ship file, which :meth:`Explorer.write_ship`
writes (the ship file with ``kg_m``/``kxx_m`` replaced and its ``gm_m`` check dropped). A new
KG changes the roll coefficients about G: its radiation model is built once (~25 s of strip
theory) and cached like the command line's.

Everything simulated here is a simulation of the reconstructed C11 hull (``data/c11``); no number
of the explorer is a measurement.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import shlex
import shutil
import tempfile
import threading
import weakref
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import xarray as xr

if TYPE_CHECKING:
    from rollkit.dynamics.hull import RegularWave
    from rollkit.ship import Ship

__all__ = ["DAMPINGS", "HEADINGS", "RUNGS", "SEAS", "Cancelled", "Explorer", "ExplorerState"]

#: the roll dampings of the explorer (``rollkit simulate --roll-damping``)
DAMPINGS = ("none", "ikeda", "decay", "blended")
#: the rungs (``rollkit simulate --rung``)
RUNGS = ("gz", "3dof", "6dof")
#: regular waves or an irregular sea of a spectrum (``rollkit simulate --sea``)
SEAS = ("regular", "jonswap", "pierson-moskowitz")
#: named headings [deg]: the direction the waves travel to (0 following seas, 180 head seas)
HEADINGS = {"following": 0.0, "head": 180.0, "oblique (bow)": 150.0, "oblique (stern)": 30.0}
#: the command line's limits (rollkit simulate --ship)
MAX_SPEED_KN = 30.0
MAX_ROLL0_DEG = 80.0
MAX_DURATION_S = 36000.0
#: default decay records of the ``decay`` damping, beside the ship file (zero speed, as notebook 04)
DEFAULT_DECAY_GLOB = "decay/c11_0kn_run*.csv"
#: offsets of the amplitude map around the operating point: λ/Lpp added, H multiplied
MAP_LAMBDA_STEPS = (-0.3, -0.15, 0.0, 0.15, 0.3)
MAP_HEIGHT_FACTORS = (0.5, 0.75, 1.0, 1.25, 1.5)

_REPO = Path(__file__).resolve().parents[2]


class Cancelled(Exception):
    """A run or a map was superseded by a newer setting (raised inside a progress callback to abort)."""


def _check(name: str, value: Any, ok: bool, expected: str) -> None:
    if not ok:
        raise ValueError(f"{name} = {value!r}: expected {expected}")


def _finite(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(float(x))


@dataclass(frozen=True)
class ExplorerState:
    """The explorer's settings, in edge units (the unit in each name).

    Attributes
    ----------
    ship : str
        Ship file (``rollkit simulate --ship``); a relative path not found from the working
        folder is tried from the repository root.
    sea : {"regular", "jonswap", "pierson-moskowitz"}
        A regular wave, or a seeded irregular sea of that spectrum.
    wave_height_m : float
        Regular wave height H [m] (0: calm water).
    lambda_over_lpp : float or None
        Wave length over Lpp [-]; None when ``wave_period_s`` gives the wave.
    wave_period_s : float or None
        Wave period [s] (deep water, λ = g T²/2π) instead of ``lambda_over_lpp``.
    heading_deg : float
        Direction the waves travel to [deg]: 0 following seas, 180 head seas (:data:`HEADINGS`).
    speed_kn : float
        Forward speed [kn], 0–30.
    kg_m, kxx_m : float or None
        Height of G above the keel and roll radius of gyration [m]; None: the ship file's.
    damping : {"none", "ikeda", "decay", "blended"}
        Viscous roll damping (``--roll-damping``); ``decay`` fits ``decay_records``.
    damping_scale : float
        Factor on the viscous roll damping [-] (1: as the model gives it; not on the command line).
    decay_records : tuple of str
        Decay records of the ``decay`` damping; empty: :data:`DEFAULT_DECAY_GLOB` beside the ship file.
    rung : {"gz", "3dof", "6dof"}
    duration_s : float
        Simulated time [s] (the command line's default for regular waves is 1500 s).
    roll0_deg : float
        Initial roll [deg] (the command line's default, 2).
    dt_s : float or None
        Fixed step [s]; None: the rung's default, as the command line.
    hs_m, tp_s : float
        Significant height [m] and peak period [s] of an irregular sea.
    seed, components : int
        Seed and number of components of the irregular sea's realisation.
    """

    ship: str = "data/c11/ship.json"
    sea: str = "regular"
    wave_height_m: float = 6.0
    lambda_over_lpp: float | None = 1.0
    wave_period_s: float | None = None
    heading_deg: float = 180.0
    speed_kn: float = 5.0
    kg_m: float | None = None
    kxx_m: float | None = None
    damping: str = "ikeda"
    damping_scale: float = 1.0
    decay_records: tuple[str, ...] = ()
    rung: str = "gz"
    duration_s: float = 1500.0
    roll0_deg: float = 2.0
    dt_s: float | None = None
    hs_m: float = 8.0
    tp_s: float = 12.0
    seed: int = 1
    components: int = 200

    def __post_init__(self) -> None:
        object.__setattr__(self, "decay_records", tuple(str(p) for p in self.decay_records))

    def validate(self) -> None:
        """Check every field; a bad one raises ValueError naming it and what was expected."""
        _check("ship", self.ship, isinstance(self.ship, (str, os.PathLike)) and str(self.ship) != "",
               "the path of a ship file (e.g. data/c11/ship.json)")
        _check("sea", self.sea, self.sea in SEAS, f"one of {', '.join(SEAS)}")
        _check("rung", self.rung, self.rung in RUNGS, f"one of {', '.join(RUNGS)}")
        _check("damping", self.damping, self.damping in DAMPINGS, f"one of {', '.join(DAMPINGS)}")
        _check("damping_scale", self.damping_scale, _finite(self.damping_scale) and 0 <= self.damping_scale <= 10,
               "a factor in [0, 10] on the viscous roll damping")
        if self.damping == "blended" and self.damping_scale != 1:
            raise ValueError(f"damping_scale = {self.damping_scale!r}: blended damping iterates Ikeda's damping "
                             "itself (simulate_ship); expected 1 with damping 'blended'")
        _check("heading_deg", self.heading_deg, _finite(self.heading_deg), "a finite heading in degrees "
               "(0 following seas, 180 head seas)")
        _check("speed_kn", self.speed_kn, _finite(self.speed_kn) and 0 <= self.speed_kn <= MAX_SPEED_KN,
               f"a forward speed in [0, {MAX_SPEED_KN:g}] kn")
        _check("duration_s", self.duration_s, _finite(self.duration_s) and 0 < self.duration_s <= MAX_DURATION_S,
               f"a duration in (0, {MAX_DURATION_S:g}] s")
        _check("roll0_deg", self.roll0_deg, _finite(self.roll0_deg) and abs(self.roll0_deg) < MAX_ROLL0_DEG,
               f"an initial roll with |roll0| < {MAX_ROLL0_DEG:g} deg (the capsize angle)")
        if self.dt_s is not None:
            _check("dt_s", self.dt_s, _finite(self.dt_s) and 0 < self.dt_s <= 2.0, "a time step in (0, 2] s or None")
        for name in ("kg_m", "kxx_m"):
            v = getattr(self, name)
            if v is not None:
                _check(name, v, _finite(v) and v > 0, "a length > 0 m, or None for the ship file's")
        if self.sea == "regular":
            h = self.wave_height_m
            _check("wave_height_m", h, _finite(h) and h >= 0, "a wave height >= 0 m")
            if (self.lambda_over_lpp is None) == (self.wave_period_s is None):
                raise ValueError("lambda_over_lpp and wave_period_s: expected exactly one of them (the other None)")
            if self.lambda_over_lpp is not None:
                _check("lambda_over_lpp", self.lambda_over_lpp, _finite(self.lambda_over_lpp)
                       and 0 < self.lambda_over_lpp <= 10, "a wave length over Lpp in (0, 10]")
            else:
                _check("wave_period_s", self.wave_period_s, _finite(self.wave_period_s) and self.wave_period_s > 0,
                       "a wave period > 0 s")
            if self.rung == "gz" and h > 0 and abs(math.cos(math.radians(self.heading_deg))) < 0.05:
                raise ValueError(f"heading_deg = {self.heading_deg!r}: the gz rung needs a wave with a component "
                                 "along the ship (|cos heading| >= 0.05); expected another heading, or rung 3dof/6dof")
        else:
            _check("hs_m", self.hs_m, _finite(self.hs_m) and 0 < self.hs_m <= 25, "a significant height in (0, 25] m")
            _check("tp_s", self.tp_s, _finite(self.tp_s) and 0 < self.tp_s <= 40, "a peak period in (0, 40] s")
            _check("seed", self.seed, isinstance(self.seed, (int, np.integer)) and not isinstance(self.seed, bool)
                   and self.seed >= 0, "an integer seed >= 0")
            _check("components", self.components, isinstance(self.components, (int, np.integer))
                   and 10 <= self.components <= 5000, "an integer number of components in [10, 5000]")
            if self.damping == "blended":
                raise ValueError("damping = 'blended': it iterates on a steady amplitude, which an irregular sea "
                                 "does not have; expected none, ikeda or decay")

    def replace(self, **changes: Any) -> "ExplorerState":
        """A copy with ``changes`` (:func:`dataclasses.replace`)."""
        return dataclasses.replace(self, **changes)


def _resolve_ship_path(path: str | os.PathLike) -> Path:
    p = Path(path)
    if p.is_file():
        return p
    if not p.is_absolute() and (_REPO / p).is_file():
        return _REPO / p
    raise ValueError(f"ship = {str(path)!r}: no such ship file (from {Path.cwd()} or the repository root {_REPO})")


def _shell_path(p: Path) -> str:
    """A path for a command run from the working folder: relative when below it, else absolute."""
    try:
        return os.path.relpath(p) if not os.path.relpath(p).startswith("..") else str(p.resolve())
    except ValueError:
        return str(p.resolve())


def _g(value: float) -> str:
    return f"{float(value):.10g}"


class Explorer:
    """The explorer's controller: runs an :class:`ExplorerState` through the library (module docstring).

    Called from two threads by the widgets (the run and the background thread): the caches are
    guarded by one lock; a cached simulator is shared, but every run passes its own damping to
    it (nothing of a run is stored on the simulator), and its GZ tables are only added to.

    Parameters
    ----------
    state : ExplorerState, optional
        The current settings (default :class:`ExplorerState`).
    """

    def __init__(self, state: ExplorerState | None = None) -> None:
        self.state = state or ExplorerState()
        self.state.validate()
        self._lock = threading.RLock()
        self._files: dict[str, tuple[dict, Path]] = {}
        self._ships: dict[tuple, "Ship"] = {}
        self._ship_files: dict[tuple, Path] = {}
        self._rads: dict[tuple, Any] = {}
        self._tables: dict[tuple, dict] = {}
        self._dampings: dict[tuple, Any] = {}
        self._simulators: dict[tuple, Any] = {}
        self._decay: dict[tuple, dict] = {}
        self._floquet: dict[tuple, dict] = {}
        self._work = Path(tempfile.mkdtemp(prefix="rollkit-explorer-"))   # ship files of changed KG/k_xx
        weakref.finalize(self, shutil.rmtree, self._work, True)
        #: the last run of :meth:`run` (state, Dataset), what :meth:`save` writes by default
        self.last: tuple[ExplorerState, xr.Dataset] | None = None

    # ------------------------------------------------------------------ ship, wave, damping
    def _file(self, state: ExplorerState) -> tuple[dict, Path]:
        path = _resolve_ship_path(state.ship)
        key = str(path.resolve())
        with self._lock:
            if key not in self._files:
                try:
                    data = json.loads(path.read_text(encoding="utf-8-sig"))
                except (OSError, ValueError) as exc:
                    raise ValueError(f"ship = {str(state.ship)!r}: cannot read the ship file ({exc})") from None
                self._files[key] = (data, path)
            return self._files[key]

    def _ship_key(self, state: ExplorerState) -> tuple:
        data, path = self._file(state)
        kg = float(data.get("kg_m")) if state.kg_m is None else float(state.kg_m)
        kxx = float(data.get("kxx_m")) if state.kxx_m is None else float(state.kxx_m)
        return (str(path.resolve()), kg, kxx)

    def changed(self, state: ExplorerState | None = None) -> dict[str, float]:
        """The ship-file fields the state changes (``kg_m``, ``kxx_m``: new value), empty when none."""
        state = state or self.state
        data, _ = self._file(state)
        out = {}
        for name in ("kg_m", "kxx_m"):
            v = getattr(state, name)
            if v is not None and abs(float(v) - float(data.get(name))) > 1e-12:
                out[name] = float(v)
        return out

    def ship(self, state: ExplorerState | None = None) -> "Ship":
        """The ship of the state: the ship file's, with KG and k_xx replaced when the state changes them.

        Raises
        ------
        ValueError
            A KG giving an upright GM <= 0 (the message names ``kg_m`` and the largest KG).
        """
        from rollkit.ship import load_ship

        state = state or self.state
        key = self._ship_key(state)
        with self._lock:
            if key not in self._ships:
                data, path = self._file(state)
                base_key = (key[0], float(data["kg_m"]), float(data["kxx_m"]))
                if base_key not in self._ships:
                    self._ships[base_key] = load_ship(path)
                    self._ship_files[base_key] = path
                base = self._ships[base_key]
                if key != base_key:
                    ship = dataclasses.replace(base, kg_m=key[1], kxx_m=key[2])
                    gm = float(ship.gm_m)
                    if not gm > 0:
                        km = key[1] + gm
                        raise ValueError(f"kg_m = {key[1]:g}: the upright GM is {gm:.3f} m (<= 0); the hull rungs "
                                         f"need GM > 0, expected kg_m below {km:.3f} m (KB + BM)")
                    self._ships[key] = ship
                    self._ship_files[key] = self.write_ship(self._work / f"ship-{len(self._ship_files)}.json", state)
            return self._ships[key]

    def ship_file(self, state: ExplorerState | None = None) -> Path:
        """The ship file the state's ship is read from (a written copy when KG or k_xx change)."""
        state = state or self.state
        self.ship(state)
        return self._ship_files[self._ship_key(state)]

    def write_ship(self, path: str | os.PathLike, state: ExplorerState | None = None) -> Path:
        """Write the state's ship as a ship file ``rollkit simulate --ship`` runs (atomically).

        The ship file with ``kg_m`` and ``kxx_m`` replaced by the state's, its ``gm_m`` check
        dropped (it held for the old KG), its ``hull`` offsets referenced from the new file's
        folder and a ``description`` saying what changed. Checked with
        :func:`rollkit.ship.load_ship` before it is renamed into place.

        Returns
        -------
        pathlib.Path
            The file written.
        """
        from rollkit.core import io
        from rollkit.ship import load_ship

        state = state or self.state
        data, src = self._file(state)
        out = Path(path)
        new = dict(data)
        changes = self.changed(state)
        new.update(changes)
        if "kg_m" in changes:
            new.pop("gm_m", None)
        hull = (src.parent / str(data["hull"])).resolve()
        try:
            new["hull"] = os.path.relpath(hull, out.resolve().parent)
        except ValueError:
            new["hull"] = str(hull)
        what = ", ".join(f"{k} = {v:g} m" for k, v in changes.items()) or "unchanged"
        new["description"] = f"{src} with {what} (written by rollkit.viz.explorer)"
        text = json.dumps(new, indent=2) + "\n"

        def write(tmp: Path) -> None:
            tmp.write_text(text, encoding="utf-8")
            probe = tmp.with_name(tmp.name + ".json")   # load_ship resolves the hull from the file's folder
            try:
                probe.write_text(text, encoding="utf-8")
                load_ship(probe)
            finally:
                probe.unlink(missing_ok=True)

        return io._atomic_write(out, write)

    def radiation_model(self, state: ExplorerState | None = None):
        """The ship's radiation model at the state's speed (cached on disk as the command line's)."""
        from rollkit.core.units import KNOT_M_S
        from rollkit.hydrodynamics.cache import cached_radiation_model

        state = state or self.state
        ship = self.ship(state)
        key = (self._ship_key(state), round(float(state.speed_kn), 12))
        with self._lock:
            if key not in self._rads:
                self._rads[key] = cached_radiation_model(ship, self.ship_file(state), float(state.speed_kn) * KNOT_M_S)
            return self._rads[key]

    def wave(self, state: ExplorerState | None = None) -> "RegularWave | None":
        """The state's regular wave (None: calm water), checked against breaking (H <= λ/7)."""
        from rollkit.dynamics.hull import RegularWave

        state = state or self.state
        if state.sea != "regular":
            raise ValueError(f"sea = {state.sea!r}: an irregular sea has no regular wave")
        ship = self.ship(state)
        g = float(ship.g_m_s2)
        lam = (state.lambda_over_lpp * float(ship.lpp_m) if state.lambda_over_lpp is not None
               else g * state.wave_period_s**2 / (2.0 * math.pi))
        if state.wave_height_m > lam / 7.0:
            raise ValueError(f"wave_height_m = {state.wave_height_m:g}: the wave breaks (H/lambda > 1/7); expected at "
                             f"most {math.floor(lam / 7.0 * 1000) / 1000:g} m for lambda = {lam:.4g} m")
        if state.wave_height_m == 0:
            return None
        return RegularWave(float(state.wave_height_m), lam, heading_rad=math.radians(state.heading_deg), g=g)

    def decay_records(self, state: ExplorerState | None = None) -> list[Path]:
        """The decay records of the ``decay`` damping (the state's, or :data:`DEFAULT_DECAY_GLOB` beside the ship)."""
        state = state or self.state
        if state.decay_records:
            paths = [Path(p) for p in state.decay_records]
        else:
            _, path = self._file(state)
            paths = sorted(path.parent.glob(DEFAULT_DECAY_GLOB))
        if not paths:
            raise ValueError(f"decay_records: damping 'decay' needs decay records; none given and none matching "
                             f"{DEFAULT_DECAY_GLOB} beside the ship file")
        missing = [str(p) for p in paths if not p.is_file()]
        if missing:
            raise ValueError(f"decay_records: no such file {missing[0]!r}")
        return paths

    def coefficients(self, state: ExplorerState | None = None) -> dict | None:
        """The decay fit's ``nu``, ``alpha``, ``beta``, ``omega`` of the ``decay`` damping (None otherwise)."""
        state = state or self.state
        if state.damping != "decay":
            return None
        from rollkit.analysis import decay
        from rollkit.analysis.table2 import decay_coefficients
        from rollkit.core import io

        paths = tuple(str(p.resolve()) for p in self.decay_records(state))
        with self._lock:
            if paths not in self._decay:
                self._decay[paths] = decay_coefficients(decay.fit_decay([io.read_record(p) for p in paths]))
            return dict(self._decay[paths])

    def _simulator(self, state: ExplorerState, ship, rad, speed: float):
        from rollkit.dynamics.ladder import ship_simulator

        key = (self._ship_key(state), state.rung, round(speed, 12))
        with self._lock:
            if key not in self._simulators:
                radiation = "constant" if state.rung == "gz" else "memory"
                sim = ship_simulator(ship, state.rung, speed_m_s=speed, radiation_model=rad, radiation=radiation)
                if state.rung == "gz":   # one GZ-table cache per ship (the tables do not depend on the speed)
                    sim.share_tables(self._tables.setdefault(self._ship_key(state)[:2], {}))
                self._simulators[key] = sim
            return self._simulators[key]

    def _damping(self, state: ExplorerState, ship, rad, sim, wave, speed: float):
        from rollkit.damping.roll import scale_damping
        from rollkit.dynamics.ladder import response_frequency, roll_damping_for

        omega = response_frequency(ship, rad, wave, speed)
        coefficients = self.coefficients(state)
        key = (self._ship_key(state), state.rung, state.damping, json.dumps(coefficients, sort_keys=True),
               round(speed, 12), round(omega, 12))
        with self._lock:
            if key not in self._dampings:
                self._dampings[key] = roll_damping_for(state.damping, ship, rad, omega=omega, speed_m_s=speed,
                                                       coefficients=coefficients, simulator=sim)
            damping = self._dampings[key]
        return damping if state.damping_scale == 1 else scale_damping(damping, float(state.damping_scale))

    # ------------------------------------------------------------------ runs
    def run(self, state: ExplorerState | None = None, *,
            progress: Callable[[int, int], None] | None = None) -> xr.Dataset:
        """Simulate the state (module docstring) and remember it as :attr:`last`.

        Parameters
        ----------
        state : ExplorerState, optional
            Default: :attr:`state`.
        progress : callable, optional
            ``progress(step, n_steps)`` of the 3dof/6dof rungs (raise :class:`Cancelled` in it to abort).

        Returns
        -------
        xarray.Dataset
            One run (``run`` = 0): the ladder's schema for regular waves, the schema of
            :func:`rollkit.dynamics.sea_runs.simulate_sea` for irregular seas.
        """
        state = state or self.state
        state.validate()
        if state.sea == "regular":
            ds = self._run_regular(state, progress)
        else:
            ds = self._run_sea(state, progress)
        ds.attrs["command_line"] = self.command_line(state)
        with self._lock:
            self.last = (state, ds)
        return ds

    def _run_regular(self, state: ExplorerState, progress) -> xr.Dataset:
        from rollkit.core.units import KNOT_M_S
        from rollkit.dynamics.ladder import simulate_ship

        ship = self.ship(state)
        wave = self.wave(state)
        speed = float(state.speed_kn) * KNOT_M_S
        rad = self.radiation_model(state)
        roll0 = math.radians(state.roll0_deg)
        if state.damping == "blended":
            return simulate_ship(ship, rung=state.rung, radiation="constant" if state.rung == "gz" else "memory",
                                 roll_damping="blended", wave=wave, speed_m_s=speed, duration_s=state.duration_s,
                                 dt_s=state.dt_s, roll0_rad=roll0, radiation_model=rad, progress=progress)
        sim = self._simulator(state, ship, rad, speed)
        damping = self._damping(state, ship, rad, sim, wave, speed)
        kw: dict[str, Any] = dict(duration_s=state.duration_s, dt_s=state.dt_s, roll0_rad=roll0, roll_damping=[damping])
        if state.rung != "gz":
            kw.update(heave0_m=0.0, pitch0_rad=0.0, progress=progress)
        return sim.simulate(wave, **kw)

    def _run_sea(self, state: ExplorerState, progress) -> xr.Dataset:
        from rollkit.core.seas import irregular_sea
        from rollkit.core.units import KNOT_M_S
        from rollkit.dynamics.sea_runs import simulate_sea
        from rollkit.lab.sea_state import spectrum_for

        ship = self.ship(state)
        speed = float(state.speed_kn) * KNOT_M_S
        spectrum = spectrum_for(state.sea, state.hs_m, state.tp_s)
        sea = irregular_sea(spectrum, components=int(state.components), seed=int(state.seed),
                            heading_rad=math.radians(state.heading_deg), g=float(ship.g_m_s2))
        ds = simulate_sea(ship, [sea], rung=state.rung, roll_damping=state.damping,
                          coefficients=self.coefficients(state), speed_m_s=speed, duration_s=state.duration_s,
                          dt_s=state.dt_s, roll0_rad=math.radians(state.roll0_deg),
                          radiation_model=self.radiation_model(state), progress=progress if state.rung != "gz" else None,
                          damping_scale=float(state.damping_scale))
        if "wave" not in ds:   # gz: the elevation at midship, as rollkit simulate --sea writes it
            wave = sea.phasor_sums(ds["time"].values, sea.amplitude_m, 0.0, 0.0, speed)[0].real
            ds["wave"] = (("run", "time"), wave[None, :])
            ds["wave"].attrs.update(units="m", long_name="wave elevation at midship (earth axes moving with the ship)")
        return ds

    def result(self, ds: xr.Dataset) -> dict:
        """The summary of a run: ``rollkit simulate --json``'s keys (regular waves) or the roll statistics (seas).

        Regular waves: :func:`rollkit.dynamics.result.summary` (``steady_amplitude_deg``,
        ``onset_time_s``, ``settled``, ``capsized``, ...; None where undefined) plus
        ``max_roll_deg``. Irregular seas: ``roll_std_deg``, ``max_roll_deg``, ``capsized``
        (:func:`rollkit.analysis.roll_statistics.roll_statistics`, as ``rollkit simulate --sea``).
        """
        deg = 180.0 / math.pi
        run = ds.isel(run=0)
        roll = run["roll"].values
        capsized = bool(run["capsized"])
        if "steady_amplitude" in ds:
            from rollkit.dynamics.result import summary

            out = summary(ds)
            a = out["steady_amplitude_deg"]
            if out["settled"] and a is not None and math.radians(a) <= 1e-3:
                out["phase_deg"] = None   # decayed to rest: the phase is noise (as the command line)
        else:   # an irregular sea: the statistics rollkit simulate --sea prints
            from rollkit.analysis.roll_statistics import roll_statistics

            st = roll_statistics(run["time"].values, roll, capsized=capsized,
                                 capsize_time_s=float(run["capsize_time"]),
                                 capsize_angle_rad=float(ds.attrs.get("capsize_angle_rad", math.radians(80.0))))
            out = {"rung": ds.attrs.get("rung"), "damping": ds.attrs.get("damping"), "capsized": capsized,
                   "roll_std_deg": st["std_rad"] * deg, "max_roll_deg": st["max_rad"] * deg,
                   "steady_amplitude_deg": None, "settled": False, "onset_time_s": None,
                   "natural_roll_period_s": ds.attrs.get("natural_roll_period_s")}
            return out
        n_end = roll.size
        if capsized:
            n_end = min(roll.size, max(2, int(np.searchsorted(run["time"].values, float(run["capsize_time"]))) + 1))
        out["max_roll_deg"] = float(np.abs(roll[:n_end]).max()) * deg
        out["natural_roll_period_s"] = ds.attrs.get("natural_roll_period_s")
        return out

    def readout(self, ds: xr.Dataset) -> str:
        """One line on the run, the steady amplitude as ``rollkit simulate`` prints it (2 decimals)."""
        r = self.result(ds)
        if r.get("capsized"):
            t = float(ds["capsize_time"].values[0])
            return f"capsized at t = {t:.1f} s (largest roll {r['max_roll_deg']:.1f} deg)"
        if "roll_std_deg" in r:
            return f"roll std {r['roll_std_deg']:.2f} deg, largest {r['max_roll_deg']:.1f} deg (irregular sea)"
        hull = ""
        if r.get("rung") != "gz" and r.get("heave_amplitude_m") is not None:
            hull = f"; heave {r['heave_amplitude_m']:.2f} m, pitch {r['pitch_amplitude_deg']:.2f} deg"
        if not r["settled"]:
            return (f"not settled by t = {float(ds['time'].values[-1]):.0f} s (largest roll {r['max_roll_deg']:.2f} deg)"
                    + hull)
        text = f"steady amplitude {r['steady_amplitude_deg']:.2f} deg"
        if r["onset_time_s"] is not None:
            text += f", onset at {r['onset_time_s']:.0f} s"
        text += hull
        return text

    # ------------------------------------------------------------------ panels' data
    def gz_curves(self, state: ExplorerState | None = None) -> xr.Dataset:
        """GZ(φ) of the gz rung's tables [m]: calm water, the wave crest amidships and the trough amidships.

        The rows of :meth:`rollkit.dynamics.hull.GZSimulator.changed_table` (free sinkage and
        trim, Smith effect as the rung runs): crest position 0 (crest at Lpp/2) and half a
        wave length on (trough at Lpp/2). Calm water and irregular seas: the calm curve only.
        """
        from rollkit.core.units import KNOT_M_S

        state = state or self.state
        ship = self.ship(state)
        speed = float(state.speed_kn) * KNOT_M_S
        rad = self.radiation_model(state)
        gz_state = state.replace(rung="gz")
        sim = self._simulator(gz_state, ship, rad, speed)
        heel = np.degrees(sim.heel)
        calm = sim.changed_table(None)[0]
        data = {"calm": ("heel", calm)}
        wave = self.wave(state) if state.sea == "regular" else None
        if wave is not None and abs(math.cos(wave.heading_rad)) >= 0.05:
            tab = sim.changed_table(wave)
            data["crest"] = ("heel", tab[0])
            data["trough"] = ("heel", tab[tab.shape[0] // 2])
        ds = xr.Dataset(data, coords={"heel": heel})
        ds["heel"].attrs.update(units="deg", long_name="heel")
        for k in data:
            ds[k].attrs.update(units="m", long_name=f"GZ, {k}" + ("" if k == "calm" else " amidships"))
        return ds

    def floquet_point(self, state: ExplorerState | None = None) -> dict | None:
        """The operating point on the Ince–Strutt/Floquet chart, the gz rung linearised at the upright.

        From :func:`rollkit.lab.sweep.floquet_map` at the state's wave, speed and damping:
        ``omega0`` [rad/s] (the mean GM in the wave), ``omega_e`` [rad/s], ``q`` (the GM
        modulation, relative), ``nu`` the linear damping [1/s] — radiation plus the viscous
        damping linearised at the initial roll, its viscous part times ``damping_scale`` —,
        ``nu_threshold`` [1/s] (the damping at which the upright turns stable) and
        ``growth_rate`` [1/s] at ``nu`` (> 0: the upright is unstable, parametric roll starts).
        None for calm water, irregular seas or a wave the gz rung cannot take.
        """
        from rollkit.core.units import KNOT_M_S
        from rollkit.damping.roll import roll_inertia
        from rollkit.lab.sweep import SweepGrid, SweepSpec, floquet_map
        from rollkit.stability.floquet import floquet_multipliers

        state = state or self.state
        if state.sea != "regular" or state.wave_height_m == 0:
            return None
        wave = self.wave(state)
        if wave is None or abs(math.cos(wave.heading_rad)) < 0.05:
            return None
        ship = self.ship(state)
        speed = float(state.speed_kn) * KNOT_M_S
        kind = "ikeda" if state.damping == "blended" else state.damping
        coefficients = self.coefficients(state)
        key = (self._ship_key(state), wave.height_m, wave.length_m, wave.heading_rad, round(speed, 12), kind,
               json.dumps(coefficients, sort_keys=True), state.roll0_deg)
        rad = self.radiation_model(state)
        with self._lock:
            cached = self._floquet.get(key)
        if cached is None:
            grid = SweepGrid((wave.length_m / float(ship.lpp_m),), (wave.height_m,), (speed,), (wave.heading_rad,))
            spec = SweepSpec(rung="gz", roll_damping=kind, coefficients=coefficients, duration_s=state.duration_s,
                             roll0_rad=math.radians(state.roll0_deg))
            fm = floquet_map(ship, grid, spec, radiation_models={speed: rad})
            cached = {k: float(fm[k].values.ravel()[0]) for k in ("omega0", "encounter_frequency", "gm_modulation",
                                                                  "nu_linear", "nu_threshold", "gm_mean")}
            with self._lock:
                self._floquet[key] = cached
        if not all(math.isfinite(cached[k]) for k in ("omega0", "encounter_frequency", "gm_modulation")):
            return None
        we = cached["encounter_frequency"]
        inertia, b44 = roll_inertia(ship, rad, 0.5 * we)
        nu_rad = b44 / (2.0 * inertia)
        nu = nu_rad + float(state.damping_scale) * (cached["nu_linear"] - nu_rad)
        growth = float(floquet_multipliers(cached["omega0"], we, cached["gm_modulation"], nu).growth_rate)
        return {"omega0": cached["omega0"], "omega_e": we, "q": cached["gm_modulation"], "nu": nu,
                "nu_radiation": nu_rad, "nu_threshold": cached["nu_threshold"], "growth_rate": growth,
                "gm_mean_m": cached["gm_mean"], "damping": kind if state.damping != "blended" else
                "ikeda (blended linearised at the initial roll)"}

    def map_grid(self, state: ExplorerState | None = None) -> tuple[np.ndarray, np.ndarray]:
        """λ/Lpp and H [m] of the amplitude map around the state's operating point (:data:`MAP_LAMBDA_STEPS`,
        :data:`MAP_HEIGHT_FACTORS`; H at least 0.5 m)."""
        state = state or self.state
        lam0 = state.lambda_over_lpp
        if lam0 is None:
            ship = self.ship(state)
            lam0 = float(ship.g_m_s2) * state.wave_period_s**2 / (2.0 * math.pi) / float(ship.lpp_m)
        h0 = state.wave_height_m if state.wave_height_m > 0 else 4.0
        lams = np.round([max(0.2, lam0 + d) for d in MAP_LAMBDA_STEPS], 6)
        hs = np.round([max(0.5, h0 * f) for f in MAP_HEIGHT_FACTORS], 6)
        return np.unique(lams), np.unique(hs)

    def amplitude_map(self, state: ExplorerState | None = None, *, cancelled: Callable[[], bool] | None = None,
                      on_cell: Callable[[xr.Dataset], None] | None = None) -> xr.Dataset:
        """The steady roll amplitude on the gz rung over λ/Lpp × H around the state, cell by cell.

        Every cell is :meth:`run` of the state with its λ/Lpp and H (rung ``gz``, the state's
        damping, speed, heading, duration), nearest to the operating point first. A breaking
        wave is not run (``status`` 1), a refused one is ``status`` 3 (its message in
        ``attrs["failures"]``).

        Parameters
        ----------
        cancelled : callable, optional
            Asked before each cell; True raises :class:`Cancelled` (a newer setting wants a new map).
        on_cell : callable, optional
            Called with the map after each finished cell.

        Returns
        -------
        xarray.Dataset
            ``steady_amplitude`` [deg] (NaN: not run, not settled or capsized), ``capsized``,
            ``status`` (-1 not yet run, 0 run, 1 breaking wave, 3 failed) over
            ``(wave_height, lambda_over_lpp)``.
        """
        state = (state or self.state).replace(rung="gz", sea="regular")
        if state.damping == "blended":
            state = state.replace(damping="ikeda")
        lams, hs = self.map_grid(state)
        shape = (hs.size, lams.size)
        ds = xr.Dataset({"steady_amplitude": (("wave_height", "lambda_over_lpp"), np.full(shape, np.nan)),
                         "capsized": (("wave_height", "lambda_over_lpp"), np.zeros(shape, bool)),
                         "status": (("wave_height", "lambda_over_lpp"), np.full(shape, -1, np.int8))},
                        coords={"wave_height": hs, "lambda_over_lpp": lams},
                        attrs={"rung": "gz", "damping": state.damping, "damping_scale": state.damping_scale,
                               "speed_kn": state.speed_kn, "heading_deg": state.heading_deg,
                               "duration_s": state.duration_s, "failures": ""})
        ds["steady_amplitude"].attrs.update(units="deg", long_name="steady roll amplitude (gz rung)")
        ds["wave_height"].attrs.update(units="m", long_name="wave height")
        ds["lambda_over_lpp"].attrs.update(units="1", long_name="wave length over Lpp")
        lam0 = state.lambda_over_lpp if state.lambda_over_lpp is not None else float(np.median(lams))
        order = sorted(np.ndindex(*shape), key=lambda ij: (abs(lams[ij[1]] - lam0) / 0.15
                                                           + abs(hs[ij[0]] - state.wave_height_m) / max(float(np.ptp(hs)), 1e-9)
                                                           * 2, ij))
        lpp = float(self.ship(state).lpp_m)
        for i, j in order:
            if cancelled is not None and cancelled():
                raise Cancelled("amplitude map superseded")
            if hs[i] > lams[j] * lpp / 7.0:
                ds["status"].values[i, j] = 1
            else:
                cell = state.replace(lambda_over_lpp=float(lams[j]), wave_period_s=None, wave_height_m=float(hs[i]))
                try:
                    r = self.result(self._cell_run(cell))
                except ValueError as exc:
                    ds["status"].values[i, j] = 3
                    ds.attrs["failures"] += f"lambda/Lpp {lams[j]:g}, H {hs[i]:g} m: {exc}\n"
                else:
                    ds["status"].values[i, j] = 0
                    ds["capsized"].values[i, j] = bool(r["capsized"])
                    if r["steady_amplitude_deg"] is not None:
                        ds["steady_amplitude"].values[i, j] = r["steady_amplitude_deg"]
            if on_cell is not None:
                on_cell(ds)
        return ds

    def _cell_run(self, state: ExplorerState) -> xr.Dataset:
        """:meth:`run` without remembering the run as :attr:`last` (the map's cells)."""
        state.validate()
        return self._run_regular(state, None)

    # ------------------------------------------------------------------ command line and output
    def command_line(self, state: ExplorerState | None = None, ship_file: str | os.PathLike | None = None) -> str:
        """The ``rollkit simulate`` command of the state, then one ``#`` line per thing it cannot express.

        Parameters
        ----------
        state : ExplorerState, optional
        ship_file : path-like, optional
            The ship file the command names when the state changes KG or k_xx (written by
            :meth:`write_ship`; default ``explorer_ship.json``, with a line saying so).

        Returns
        -------
        str
            The command (shell-quoted), and lines starting with ``#`` for what the command
            line cannot express (a damping scale other than 1) or needs first (the written ship file).
        """
        state = state or self.state
        _, path = self._file(state)
        changes = self.changed(state)
        notes = []
        if changes:
            ship_arg = str(ship_file) if ship_file is not None else "explorer_ship.json"
            if ship_file is None:
                what = ", ".join(f"{k} = {v:g}" for k, v in changes.items())
                notes.append(f"# {ship_arg}: {_shell_path(path)} with {what} (Explorer.write_ship writes it)")
        else:
            ship_arg = _shell_path(path) if not Path(state.ship).is_file() else str(state.ship)
        cmd = ["rollkit", "simulate", "--ship", ship_arg, "--rung", state.rung]
        if state.sea == "regular":
            if state.wave_height_m > 0:
                cmd += ["--wave-height-m", _g(state.wave_height_m)]
                if state.lambda_over_lpp is not None:
                    lpp = float(self._file(state)[0]["lpp_m"])
                    cmd += ["--wave-length-m", _g(state.lambda_over_lpp * lpp)]
                else:
                    cmd += ["--wave-period-s", _g(state.wave_period_s)]
        else:
            cmd += ["--sea", state.sea, "--hs-m", _g(state.hs_m), "--tp-s", _g(state.tp_s), "--seed", str(state.seed),
                    "--components", str(state.components)]
        cmd += ["--heading-deg", _g(state.heading_deg), "--speed-kn", _g(state.speed_kn),
                "--roll-damping", state.damping]
        if state.damping == "decay":
            cmd += ["--decay", *[_shell_path(p) for p in self.decay_records(state)]]
        cmd += ["--duration-s", _g(state.duration_s), "--roll0-deg", _g(state.roll0_deg)]
        if state.dt_s is not None:
            cmd += ["--dt-s", _g(state.dt_s)]
        if state.damping_scale != 1 and state.damping != "none":
            cmd += ["--damping-scale", _g(state.damping_scale)]
        return " ".join(shlex.quote(c) for c in cmd) + "".join("\n" + n for n in notes)

    def save(self, path: str | os.PathLike, ds: xr.Dataset | None = None, state: ExplorerState | None = None) -> Path:
        """Write a run (default :attr:`last`, else a run of :attr:`state`) as CSV or netCDF, atomically.

        CSV: ``# key: value`` lines (the settings, the summary and ``command_line``), then the
        columns of ``rollkit simulate --out run.csv`` that the run has (``time_s``, the motions in
        m and deg, ``wave_m``) — a record :func:`rollkit.core.io.read_record` reads. netCDF: the
        run's Dataset with the same metadata in its attributes. When the state changes KG or
        k_xx the ship file the command line names is written beside it (``<name>_ship.json``).
        Nothing is left behind on an error (a temporary file, then a rename).

        Raises
        ------
        ValueError
            A name not ending in ``.csv`` or ``.nc``, or a run with non-finite motions.
        """
        import rollkit
        from rollkit.core import io

        out = Path(path)
        suffix = out.suffix.lower()
        if suffix not in (".csv", ".nc"):
            raise ValueError(f"path = {str(path)!r}: expected a .csv or .nc file name")
        if ds is None:
            if self.last is not None and (state is None or self.last[0] == state):
                state, ds = self.last
            else:
                state = state or self.state
                ds = self.run(state)
        state = state or self.state
        ship_file = None
        if self.changed(state):
            ship_file = out.with_name(out.stem + "_ship.json")
        command = self.command_line(state, ship_file=_shell_path(ship_file) if ship_file else None)
        summary = self.result(ds)
        meta = {"source": "rollkit.viz.explorer", "data": "simulation (reconstructed hull; no measurement)",
                "ship": str(ds.attrs.get("ship", "")), "ship_file": str(state.ship), "rung": state.rung,
                "sea": state.sea, "damping": str(ds.attrs.get("damping", state.damping)),
                "damping_scale": state.damping_scale, "speed_kn": state.speed_kn, "heading_deg": state.heading_deg,
                "duration_s": state.duration_s, "dt_s": float(ds.attrs.get("dt_s", float("nan"))),
                "roll0_deg": state.roll0_deg, "rollkit_version": rollkit.__version__}
        if state.sea == "regular":
            meta.update(wave_height_m=state.wave_height_m,
                        wave_length_m=("none (calm water)" if state.wave_height_m == 0 else
                                       _g(self.wave(state).length_m)))
        else:
            meta.update(hs_m=state.hs_m, tp_s=state.tp_s, seed=state.seed, components=state.components)
        for name in ("kg_m", "kxx_m"):
            meta[name] = float(getattr(self.ship(state), name))
        for k in ("steady_amplitude_deg", "onset_time_s", "roll_std_deg", "max_roll_deg"):
            if k in summary:
                meta[k] = "none" if summary[k] is None else f"{summary[k]:.6g}"
        meta["capsized"] = int(bool(summary["capsized"]))
        meta["command_line"] = command
        run = ds.isel(run=0)
        deg = 180.0 / math.pi
        columns = [("time_s", run["time"].values, 3)]
        for name, unit, scale in (("surge", "m", 1.0), ("sway", "m", 1.0), ("heave", "m", 1.0), ("roll", "deg", deg),
                                  ("pitch", "deg", deg), ("yaw", "deg", deg), ("wave", "m", 1.0)):
            if name in run:
                columns.append((f"{name}_{unit}", np.asarray(run[name].values, float) * scale, 5))
        stacked = np.column_stack([v for _, v, _ in columns])
        if not np.all(np.isfinite(stacked)):
            raise ValueError(f"path = {str(path)!r}: the run has non-finite motions (nothing written)")
        if ship_file is not None:
            self.write_ship(ship_file, state)
        if suffix == ".nc":
            keep = run.drop_vars([v for v in run.data_vars if run[v].dtype == object], errors="ignore")
            keep.attrs.update({k: (v if isinstance(v, (int, float, str)) else str(v)) for k, v in meta.items()})
            return io.write_netcdf(keep, out)
        fmt = ",".join(f"%.{d}f" for _, _, d in columns)

        def write(tmp: Path) -> None:
            with open(tmp, "w", encoding="utf-8", newline="") as fh:
                for key, value in meta.items():
                    for k, line in enumerate(str(value).splitlines() or [""]):
                        fh.write(f"# {key if k == 0 else key + '_' + str(k)}: {' '.join(line.split())}\n")
                fh.write(",".join(name for name, _, _ in columns) + "\n")
                np.savetxt(fh, stacked, fmt=fmt)

        return io._atomic_write(out, write)


# ---------------------------------------------------------------------------------------------
# Figures (drawing only: no pyplot, so they can be drawn in the widgets' threads)
