"""Sweeps: many hull runs over a grid of regular waves, speeds and headings.

A sweep is one ship, one rung (``gz``, ``3dof``, ``6dof``) and one roll-damping kind run over
the grid λ/Lpp × wave height H × speed U × heading β (:class:`SweepGrid`; SI and radians
inside, :meth:`SweepGrid.from_edges` takes knots and degrees). Every cell is one hull run
through the public ladder (:func:`rollkit.dynamics.ladder.simulate_ship`, or for the ``3dof``
and ``6dof`` rungs a batch of cells of one speed in one
:meth:`rollkit.dynamics.hull.HullSimulator.simulate` call, ``waves=[...]`` with one damping
per run). Its steady-state summary lands in one :class:`xarray.Dataset` over
``(lambda_over_lpp, wave_height, speed, heading)`` (:func:`run_sweep`), written to netCDF
(chunked, through a temporary file and a rename: never a partial output).

Execution
---------
``scheduler=None`` (or ``"local"``) starts a ``dask.distributed`` ``LocalCluster`` of
``workers`` processes with one thread each (and one BLAS/OpenMP thread per process);
``"tcp://HOST:8786"`` uses an existing scheduler; a :class:`distributed.Client` is used as
given; ``"synchronous"`` runs every cell in this process (tests, tiny sweeps; no dask needed).
A small sweep with the default ``scheduler=None`` runs in this process too: when its cells to
compute make a single task, or on the ``gz`` rung at most :data:`IN_PROCESS_GZ_CELLS` (64)
cells — a ``LocalCluster`` takes 2–16 s to start its workers and a few more to warm them up
(imports, the compiled loops' caches), more than such a sweep costs in one process (a
distinct-wave gz cell of 600 s costs 25–55 ms, its λ's roll damping ~0.15 s once: issue 21).
``"local"`` always starts the cluster.
The radiation model of each speed (:class:`rollkit.hydrodynamics.retardation.RadiationModel`,
the costly part: 15–25 s from the strip theory) is built once in this process, or taken from
``radiation_models`` (a mapping speed → model or a callable, e.g. the command line's cached
one), and scattered to the workers once.

On the ``gz`` rung a run costs little beside its GZ-in-waves table, which depends on the wave
height and the wave's trace along the ship but not on the speed: a worker keeps the tables
(and the roll dampings) it built for later cells, the cells sharing a table go in one task
(with the cells of alike tables, up to :data:`GZ_TASK_CELLS`, while every worker keeps
several tasks), and the tasks of one roll damping (speed and response frequency) prefer one
worker (a loose restriction). A gz run is
summarised from its arrays (:meth:`rollkit.dynamics.hull.GZSimulator.run`), not from a
Dataset: on distinct waves a cell costs its table (~20 ms) and a few ms of integration.

Resumability
------------
With an output path, each finished cell is stored at once in ``<out>.parts/`` (one small
``.npz`` per cell, written atomically, by this process as results arrive, so remote workers
need no shared disk). The folder's ``sweep.json`` holds the fingerprint of the sweep (ship,
rung, damping, duration, ...): a rerun after an interruption loads the finished cells and
computes only the rest; a folder of another sweep is an error. The grid is not part of the
fingerprint: a refined grid reuses the cells it shares with the earlier one. The folder is
removed once the output file is written (``keep_parts=True`` keeps it).

Cells not run
-------------
``status`` says per cell: 0 run, 1 breaking wave (H/λ > 1/7, not run), 2 not on this rung
(the ``gz`` rung needs a wave component along the ship, ``|cos β| ≥ 0.05``), 3 failed (the
simulator refused the cell with a ValueError; its message is in ``attrs["failures"]``).
A cell not run has NaN summaries and ``capsized = settled = False``.

Floquet overlay
---------------
:func:`floquet_map` linearises the ``gz`` rung at the upright: ``GM(t)`` from
:func:`rollkit.hydrostatics.static.gz_in_waves` at a small heel over one wave length of crest
positions (Smith effect on, as :func:`simulate_ship` runs the rung), reduced to its mean and
first harmonic ``GM(t) = GM_mean (1 - q cos(ω_e t + ε))``, the roll inertia and radiation
damping of strip theory at ``ω_e/2`` (as :class:`rollkit.dynamics.hull.GZSimulator`), the
viscous damping linearised at the initial roll. :func:`rollkit.stability.floquet.floquet_multipliers`
gives the growth rate of the damped Mathieu equation ``φ'' + 2ν φ' + ω0² (1 - q cos ω_e t) φ = 0``
(> 0: the upright is unstable, the first instability region) and, by bisection, the damping
``nu_threshold`` at which it vanishes (the onset threshold per wave).
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import shutil
import sys
import time
import warnings
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

import rollkit
from rollkit.core import io
from rollkit.core.units import KNOT_M_S, variables
from rollkit.dynamics.hull import RUNGS, GZSimulator, HullSimulator, RegularWave
from rollkit.dynamics.ladder import DAMPING_KINDS, response_frequency, roll_damping_for, simulate_ship
from rollkit.hydrodynamics.retardation import RadiationModel
from rollkit.ship import Ship

__all__ = ["DIMS", "STATUS", "Cell", "Sweep", "SweepGrid", "SweepSpec", "check_finished_output", "connect",
           "decay_coefficients",
           "disconnect", "floquet_map",
           "parse_range", "run_cells", "run_cells_reference", "run_sweep", "sweep_dataset"]

#: dimensions of a sweep, in order
DIMS = ("lambda_over_lpp", "wave_height", "speed", "heading")
#: cell status codes (the ``status`` variable)
STATUS = {"run": 0, "breaking wave": 1, "not on this rung": 2, "failed": 3}
#: summaries of a cell (``capsized`` and ``settled`` are flags, the rest floats)
FIELDS = ("steady_amplitude", "onset_time", "capsized", "settled", "capsize_time", "max_roll", "final_amplitude",
          "heave_amplitude", "pitch_amplitude", "encounter_frequency", "wall_time")
FLAGS = ("capsized", "settled")
#: the gz rung's limit on |cos β| (GZSimulator: the wave's trace along the ship)
GZ_MIN_COS_HEADING = 0.05
#: default number of 3dof/6dof cells of one speed integrated together in one task
DEFAULT_BATCH = 4
#: netCDF chunk per dimension (cells)
CHUNKS = (16, 16, 8, 8)
#: version of the parts folder layout
PARTS_FORMAT = 2
#: a default-scheduler gz sweep of at most this many cells to compute runs in this process (module docstring)
IN_PROCESS_GZ_CELLS = 64
#: a gz task holds at most this many cells (whole GZ tables; :func:`_gz_tasks`)
GZ_TASK_CELLS = 8
#: gz tables are merged into tasks only while every worker keeps at least this many tasks
GZ_TASKS_PER_WORKER = 4
#: what gz tasks preferring one worker share: "damping" (speed and response frequency; the
#: costlier to rebuild) or "table" (the GZ table; benchmarks/bench_sweep.py's reference)
GZ_AFFINITY = "damping"
#: heel of the Floquet overlay's GM(t) [rad] and crest positions per wave length
FLOQUET_HEEL_RAD = math.radians(1.0)
FLOQUET_N_CREST = 36


# ------------------------------------------------------------------------------- grid and spec

def parse_range(text: str | float | Sequence[float], name: str = "value") -> list[float]:
    """Numbers from ``START:STOP:COUNT`` (inclusive, evenly spaced), a comma list or one value.

    Parameters
    ----------
    text : str, float or sequence of float
        ``"0.6:1.6:11"``, ``"0,5,10"``, ``"6"``; a number or a sequence is taken as given.
    name : str
        What the numbers are, for the error message (e.g. the command-line flag).

    Returns
    -------
    list of float
        The values, ascending.

    Raises
    ------
    ValueError
        One line naming ``name``, what was given and what was expected: not a number, COUNT
        not an integer >= 1, START != STOP with COUNT 1, non-finite or repeated values.
    """
    expected = "a number, a comma list (0,5,10) or START:STOP:COUNT (0.6:1.6:11)"
    if isinstance(text, (int, float)) and not isinstance(text, bool):
        values = [float(text)]
    elif isinstance(text, str):
        s = text.strip()
        if not s:
            raise ValueError(f"{name}: expected {expected}, got an empty string")
        if ":" in s:
            parts = s.split(":")
            if len(parts) != 3:
                raise ValueError(f"{name} = {text!r}: expected START:STOP:COUNT (three fields), got {len(parts)}")
            try:
                start, stop = float(parts[0]), float(parts[1])
            except ValueError:
                raise ValueError(f"{name} = {text!r}: expected START:STOP:COUNT with numbers START and STOP") from None
            try:
                count = int(parts[2])
            except ValueError:
                raise ValueError(f"{name} = {text!r}: expected COUNT an integer >= 1, got {parts[2]!r}") from None
            if count < 1:
                raise ValueError(f"{name} = {text!r}: expected COUNT an integer >= 1, got {count}")
            if count == 1 and start != stop:
                raise ValueError(f"{name} = {text!r}: COUNT 1 needs START = STOP (or give one value)")
            if not (math.isfinite(start) and math.isfinite(stop)):
                raise ValueError(f"{name} = {text!r}: expected finite START and STOP")
            values = [float(v) for v in np.linspace(start, stop, count)]
        else:
            values = []
            for part in s.split(","):
                part = part.strip()
                try:
                    values.append(float(part))
                except ValueError:
                    raise ValueError(f"{name} = {text!r}: expected {expected}; {part!r} is not a number") from None
    else:
        values = [float(v) for v in text]
        if not values:
            raise ValueError(f"{name}: expected at least one value")
    bad = [v for v in values if not math.isfinite(v)]
    if bad:
        raise ValueError(f"{name}: expected finite numbers, got {bad[0]!r}")
    values = sorted(values)
    dup = [a for a, b in zip(values, values[1:]) if math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-12)]
    if dup:
        raise ValueError(f"{name}: the value {dup[0]:g} is given twice (each grid value once)")
    return values


@dataclass(frozen=True)
class SweepGrid:
    """The grid of a sweep (SI and radians).

    Attributes
    ----------
    lambda_over_lpp : tuple of float
        Wave length over Lpp [-], > 0.
    wave_height_m : tuple of float
        Wave height H [m], >= 0 (0: calm water).
    speed_m_s : tuple of float
        Mean forward speed U [m/s], >= 0 (the hull rungs have no astern speed: head seas are
        heading π).
    heading_rad : tuple of float
        Direction the waves travel to [rad]: 0 following, π head seas.
    """

    lambda_over_lpp: tuple[float, ...]
    wave_height_m: tuple[float, ...]
    speed_m_s: tuple[float, ...] = (0.0,)
    heading_rad: tuple[float, ...] = (0.0,)

    def __post_init__(self) -> None:
        checks = (("lambda_over_lpp", lambda v: v > 0, "wave lengths over Lpp > 0"),
                  ("wave_height_m", lambda v: v >= 0, "wave heights >= 0 m"),
                  ("speed_m_s", lambda v: v >= 0, "speeds >= 0 m/s (head seas: heading pi, not a negative speed)"),
                  ("heading_rad", lambda v: True, "headings [rad]"))
        for name, ok, expected in checks:
            values = tuple(parse_range(list(getattr(self, name)), name))
            bad = [v for v in values if not ok(v)]
            if bad:
                raise ValueError(f"{name}: expected {expected}, got {bad[0]:g}")
            object.__setattr__(self, name, values)

    @classmethod
    def from_edges(cls, lambda_over_lpp, wave_height_m, speed_kn=0.0, heading_deg=0.0) -> "SweepGrid":
        """The grid from edge units: each argument a range string (:func:`parse_range`), a number or a list.

        Parameters
        ----------
        lambda_over_lpp : str or float or sequence
            [-]
        wave_height_m : str or float or sequence
            [m]
        speed_kn : str or float or sequence
            [kn]
        heading_deg : str or float or sequence
            [deg], 0 following seas, 180 head seas.
        """
        kn = parse_range(speed_kn, "speed_kn")
        if any(v < 0 for v in kn):
            raise ValueError(f"speed_kn: expected speeds >= 0 kn (head seas: heading 180 deg), got {min(kn):g}")
        return cls(tuple(parse_range(lambda_over_lpp, "lambda_over_lpp")),
                   tuple(parse_range(wave_height_m, "wave_height_m")),
                   tuple(v * KNOT_M_S for v in kn),
                   tuple(math.radians(v) for v in parse_range(heading_deg, "heading_deg")))

    @property
    def shape(self) -> tuple[int, int, int, int]:
        return (len(self.lambda_over_lpp), len(self.wave_height_m), len(self.speed_m_s), len(self.heading_rad))

    @property
    def size(self) -> int:
        return int(np.prod(self.shape))

    def cells(self) -> list["Cell"]:
        """Every cell, in C order of :data:`DIMS`."""
        out = []
        for index in np.ndindex(*self.shape):
            i, j, k, m = index
            out.append(Cell(index, self.lambda_over_lpp[i], self.wave_height_m[j], self.speed_m_s[k],
                            self.heading_rad[m]))
        return out


@dataclass(frozen=True)
class Cell:
    """One cell: its grid index and values (λ/Lpp [-], H [m], U [m/s], β [rad])."""

    index: tuple[int, int, int, int]
    lambda_over_lpp: float
    wave_height_m: float
    speed_m_s: float
    heading_rad: float

    def key(self) -> str:
        """A file-name key from the values (not the index: a refined grid reuses shared cells)."""
        text = "|".join(f"{v:.10g}" for v in (self.lambda_over_lpp, self.wave_height_m, self.speed_m_s,
                                                self.heading_rad))
        return hashlib.sha1(text.encode()).hexdigest()[:20]

    def wave(self, lpp_m: float, g: float = 9.81) -> RegularWave:
        """The cell's regular wave (raises ValueError for a breaking one)."""
        return RegularWave(self.wave_height_m, self.lambda_over_lpp * lpp_m, heading_rad=self.heading_rad, g=g)


@dataclass(frozen=True)
class SweepSpec:
    """What every cell of a sweep runs (all but the grid).

    Attributes
    ----------
    rung : {"gz", "3dof", "6dof"}
    roll_damping : {"none", "ikeda", "blended", "decay", "coefficients"}
        :func:`rollkit.dynamics.ladder.roll_damping_for`.
    coefficients : dict, optional
        ``nu`` [1/s], ``alpha`` [1/rad], ``beta`` [s/rad²], ``omega`` [rad/s] (for ``decay`` /
        ``coefficients``; a missing ``omega`` is the calm-water roll frequency at each speed),
        optional ``includes_radiation``.
    duration_s : float
        Simulated time per run [s].
    dt_s : float, optional
        Fixed step [s] (default: the rung's).
    roll0_rad : float
        Initial roll [rad].
    radiation : {"memory", "constant"}, optional
        Radiation forces of the 3dof/6dof rungs (default memory; the gz rung is constant).
    capsize_angle_rad : float, optional
    batch_size : int
        3dof/6dof cells of one speed integrated together (1: every cell its own
        :func:`simulate_ship` call; ``blended`` always runs one by one).
    """

    rung: str = "6dof"
    roll_damping: str = "ikeda"
    coefficients: Mapping[str, Any] | None = None
    duration_s: float = 1500.0
    dt_s: float | None = None
    roll0_rad: float = math.radians(2.0)
    radiation: str | None = None
    capsize_angle_rad: float | None = None
    batch_size: int = DEFAULT_BATCH

    def __post_init__(self) -> None:
        if self.rung not in RUNGS:
            raise ValueError(f"rung: expected one of {', '.join(RUNGS)}, got {self.rung!r}")
        if self.roll_damping not in DAMPING_KINDS:
            raise ValueError(f"roll_damping: expected one of {', '.join(DAMPING_KINDS)}, got {self.roll_damping!r}")
        if self.roll_damping in ("decay", "coefficients") and not self.coefficients:
            raise ValueError(f"roll_damping {self.roll_damping!r} needs coefficients nu, alpha, beta (and omega)")
        radiation = self.radiation or ("constant" if self.rung == "gz" else "memory")
        if radiation not in ("memory", "constant"):
            raise ValueError(f"radiation: expected 'memory' or 'constant', got {radiation!r}")
        if self.rung == "gz" and radiation != "constant":
            raise ValueError("radiation 'memory': the gz rung takes A44 and B44 at the response frequency (constant)")
        object.__setattr__(self, "radiation", radiation)
        if not (math.isfinite(self.duration_s) and self.duration_s > 0):
            raise ValueError(f"duration_s: expected a duration > 0 s, got {self.duration_s:g}")
        if self.dt_s is not None and not (math.isfinite(self.dt_s) and 0 < self.dt_s <= 2.0):
            raise ValueError(f"dt_s: expected a time step in (0, 2] s, got {self.dt_s:g}")
        if not (math.isfinite(self.roll0_rad) and abs(self.roll0_rad) < math.radians(80.0)):
            raise ValueError(f"roll0_rad: expected |roll0| below the capsize angle, got {self.roll0_rad:g}")
        if int(self.batch_size) < 1:
            raise ValueError(f"batch_size: expected an integer >= 1, got {self.batch_size!r}")
        if self.coefficients is not None:
            object.__setattr__(self, "coefficients", {k: (bool(v) if k == "includes_radiation" else float(v))
                                                      for k, v in dict(self.coefficients).items()})

    def fingerprint(self, ship: Ship) -> dict:
        """What a stored cell depends on besides its values: the ship, the spec, the format."""
        return {"format": PARTS_FORMAT, "ship": _ship_fingerprint(ship), "rung": self.rung,
                "roll_damping": self.roll_damping, "coefficients": self.coefficients, "duration_s": self.duration_s,
                "dt_s": self.dt_s, "roll0_rad": self.roll0_rad, "radiation": self.radiation,
                "capsize_angle_rad": self.capsize_angle_rad}


def _ship_fingerprint(ship: Ship) -> str:
    h = hashlib.sha256()
    for name in ("name", "lpp_m", "draft_m", "kg_m", "kxx_m", "kyy_m", "kzz_m", "trim_m", "rho_kg_m3", "g_m_s2",
                 "lcg_m", "bilge_keels"):
        h.update(f"{name}={getattr(ship, name, None)!r};".encode())
    hull = getattr(ship, "hull", None)
    for name in ("x", "y", "z", "n_points"):
        arr = getattr(hull, name, None)
        if arr is not None:
            h.update(np.ascontiguousarray(np.asarray(arr, float)).tobytes())
    return h.hexdigest()[:24]


def decay_coefficients(records: Sequence[xr.Dataset], cutoff_hz: float | None = None) -> dict:
    """The ``decay`` damping coefficients of decay records (:func:`rollkit.analysis.decay.fit_decay`).

    Returns
    -------
    dict
        ``nu`` [1/s], ``alpha`` [1/rad], ``beta`` [s/rad²] and ``omega`` the fitted natural
        frequency [rad/s], as :class:`SweepSpec` takes them.
    """
    from rollkit.analysis import decay

    fit = decay.fit_decay(list(records), cutoff_hz=cutoff_hz)
    c = fit.damping.coef
    return {"nu": float(c["nu"]), "alpha": float(c["alpha"]), "beta": float(c["beta"]), "omega": float(fit.omega0)}


# ------------------------------------------------------------------------------- one task

def _not_run(ship: Ship, spec: SweepSpec, cell: Cell) -> int | None:
    """The status of a cell that is not run (None: run it)."""
    lam = cell.lambda_over_lpp * float(ship.lpp_m)
    if cell.wave_height_m > lam / 7.0:
        return STATUS["breaking wave"]
    if spec.rung == "gz" and cell.wave_height_m > 0 and abs(math.cos(cell.heading_rad)) < GZ_MIN_COS_HEADING:
        return STATUS["not on this rung"]
    return None


def _summary(ds: xr.Dataset, run: int, wall_s: float) -> dict:
    r = ds.isel(run=run)
    roll = np.abs(r["roll"].values)
    capsized = bool(r["capsized"])
    if capsized:
        end = max(1, int(np.searchsorted(r["time"].values, float(r["capsize_time"]))) + 1)
        roll = roll[:end]
    quarter = r["roll"].values[int(0.75 * roll.size):roll.size]
    out = {"steady_amplitude": float(r["steady_amplitude"]), "onset_time": float(r["onset_time"]),
           "capsized": capsized, "settled": bool(r["settled"]) and not capsized,
           "capsize_time": float(r["capsize_time"]), "max_roll": float(roll.max()) if roll.size else math.nan,
           "final_amplitude": 0.5 * float(np.ptp(quarter)) if quarter.size and not capsized else math.nan,
           "heave_amplitude": float(r["heave_amplitude"]) if ds.attrs.get("rung") != "gz" else math.nan,
           "pitch_amplitude": float(r["pitch_amplitude"]) if ds.attrs.get("rung") != "gz" else math.nan,
           "encounter_frequency": float(r["encounter_frequency"]), "wall_time": float(wall_s),
           "status": STATUS["run"], "message": ""}
    return out


def _gz_summary(run, wall_s: float) -> dict:
    """:func:`_summary` of the first run of a :meth:`GZSimulator.run` result, without its Dataset.

    The same analysis as :func:`rollkit.dynamics.result.ladder_dataset` (the steady state of
    the roll up to a capsize, the encounter frequency or, in calm water, twice the roll's
    dominant frequency) followed by :func:`_summary`'s reductions: building and indexing the
    Dataset cost 5–6 ms a cell, more than the compiled integration of a 600 s run (tests
    compare the two paths).
    """
    from rollkit.core.signals import steady_state
    from rollkit.dynamics.result import _dominant

    time, roll = run.time, run.roll[:, 0]
    capsized = bool(run.capsized[0])
    capsize_time = float(run.capsize_time[0])
    omega_e = abs(float(run.encounter_frequency))
    n_t = roll.size
    # ladder_dataset's analysis
    steady = onset = math.nan
    settled = False
    end = n_t if not capsized else max(2, int(np.searchsorted(time, capsize_time)))
    if not capsized and end >= 16:
        we = omega_e if omega_e > 0 else _dominant(time[:end], roll[:end])
        if we > 0:
            try:
                ss = steady_state(time[:end], roll[:end], we)
            except ValueError:
                ss = None
            if ss is not None:
                settled = bool(ss.settled)
                if ss.settled:
                    steady = float(ss.amplitude)
                if ss.onset_found:
                    onset = float(ss.onset_time)
    # _summary's reductions
    stop = max(1, int(np.searchsorted(time, capsize_time)) + 1) if capsized else n_t
    kept = roll[:stop]
    quarter = kept[int(0.75 * kept.size):kept.size]
    return {"steady_amplitude": steady, "onset_time": onset, "capsized": capsized,
            "settled": settled and not capsized, "capsize_time": capsize_time,
            "max_roll": float(np.abs(kept).max()) if kept.size else math.nan,
            "final_amplitude": 0.5 * float(np.ptp(quarter)) if quarter.size and not capsized else math.nan,
            "heave_amplitude": math.nan, "pitch_amplitude": math.nan, "encounter_frequency": omega_e,
            "wall_time": float(wall_s), "status": STATUS["run"], "message": ""}


def _failed(message: str, wall_s: float) -> dict:
    out = {name: math.nan for name in FIELDS}
    out.update(capsized=False, settled=False, wall_time=float(wall_s), status=STATUS["failed"],
               message=" ".join(str(message).split()))
    return out


def _coefficients_at(spec: SweepSpec, ship: Ship, rad: RadiationModel, speed: float) -> dict | None:
    c = dict(spec.coefficients) if spec.coefficients else None
    if c is not None and spec.roll_damping == "coefficients" and "omega" not in c:
        c["omega"] = response_frequency(ship, rad, None, speed)
    return c


#: per-process caches of a worker (kept across tasks and sweeps): GZ tables and roll dampings
_GZ_TABLES: dict[tuple, dict] = {}
_DAMPERS: dict[tuple, Any] = {}
_CACHE_LIMIT = 256


def _clear_caches() -> None:
    """Empty this process's GZ-table and damping caches (benchmarks: time a sweep from cold tables)."""
    _GZ_TABLES.clear()
    _DAMPERS.clear()


def _damper(spec: SweepSpec, ship: Ship, rad: RadiationModel, wave: RegularWave | None, speed: float,
            coefficients: dict | None, simulator=None):
    """The viscous roll damping of a cell as :func:`simulate_ship` builds it (decay damping less the
    rung's own free-decay damping, from ``simulator``), cached per response frequency (decay and
    coefficient dampings, which do not depend on it, per rung)."""
    omega = response_frequency(ship, rad, wave, speed)
    per_rung = spec.roll_damping in ("decay", "coefficients")
    key = (_ship_fingerprint(ship), spec.roll_damping, json.dumps(coefficients, sort_keys=True), round(speed, 12),
           spec.rung if per_rung else round(omega, 12), id(rad))
    if key not in _DAMPERS:
        if len(_DAMPERS) >= _CACHE_LIMIT:
            _DAMPERS.clear()
        _DAMPERS[key] = roll_damping_for(spec.roll_damping, ship, rad, omega=omega, speed_m_s=speed,
                                         coefficients=coefficients, simulator=simulator)
    return _DAMPERS[key]


def _gz_run(ship: Ship, rad: RadiationModel, spec: SweepSpec, wave: RegularWave | None, speed: float,
            coefficients: dict | None, dataset: bool = True):
    """One gz-rung run as :func:`simulate_ship` makes it (same simulator, damping and options),
    with the GZ-in-waves table shared between the runs of this process.

    The table depends on the ship, the wave height and its trace along the ship, not on the
    speed: the cells of a speed or heading sweep in one wave share it (it is most of a short
    gz run's cost). :class:`GZSimulator` keeps its tables in a per-instance dict; here the
    instances of this process share one dict per ship.

    Returns the run's Dataset, or with ``dataset=False`` the arrays of :meth:`GZSimulator.run`
    (for :func:`_gz_summary`).
    """
    sim = GZSimulator(ship, speed_m_s=speed, radiation_model=rad, smith=True,
                      capsize_angle_rad=spec.capsize_angle_rad)
    sim.roll_damping = _damper(spec, ship, rad, wave, speed, coefficients, simulator=sim)
    key = (_ship_fingerprint(ship), sim.smith, sim.n_crest, sim.heel.tobytes())
    if key not in _GZ_TABLES and len(_GZ_TABLES) >= 8:
        _GZ_TABLES.clear()
    shared = _GZ_TABLES.setdefault(key, {})
    if len(shared) >= _CACHE_LIMIT:
        shared.clear()
    sim.share_tables(shared)
    integrate = sim.simulate if dataset else sim.run
    return integrate(wave, duration_s=spec.duration_s, dt_s=spec.dt_s, roll0_rad=spec.roll0_rad)


def run_cells(ship: Ship, radiation_model: RadiationModel, spec: SweepSpec, cells: Sequence[Cell], *,
              gz_dataset: bool = False) -> list[dict]:
    """Run the cells of one task (one speed) and return one summary dict per cell.

    The ``gz`` rung runs each cell as :func:`rollkit.dynamics.ladder.simulate_ship` does (the
    same simulator, damping and options) but shares the GZ-in-waves tables and the roll dampings
    between the runs of a worker process (:func:`_gz_run`) and summarises the run's arrays
    without building its Dataset (:func:`_gz_summary`; ``gz_dataset=True``: through the
    Dataset, the reference path :func:`run_cells_reference`); ``blended`` damping and
    ``batch_size = 1`` run each cell through :func:`simulate_ship`; otherwise the cells are integrated together in
    one :meth:`HullSimulator.simulate` call (``waves=[...]``, the damping of each at its own
    response frequency, as :func:`simulate_ship` builds it). The step of a batch is the
    default of its highest encounter frequency (:func:`run_sweep` groups alike waves). A cell
    the simulator refuses (ValueError) is marked failed with the message; any other error
    propagates.

    Parameters
    ----------
    ship : Ship
    radiation_model : RadiationModel
        Of this ship at the cells' speed.
    spec : SweepSpec
    cells : sequence of Cell
        All of one speed.
    gz_dataset : bool
        Summarise each gz run from its Dataset (:func:`_summary`), the reference of :func:`_gz_summary`.

    Returns
    -------
    list of dict
        :data:`FIELDS` plus ``status`` and ``message``, SI units.
    """
    speeds = {c.speed_m_s for c in cells}
    if len(speeds) != 1:
        raise ValueError("run_cells: the cells of one task must share one speed")
    speed = speeds.pop()
    g = float(ship.g_m_s2)
    lpp = float(ship.lpp_m)
    coefficients = _coefficients_at(spec, ship, radiation_model, speed)
    one_by_one = spec.rung == "gz" or spec.roll_damping == "blended" or spec.batch_size == 1 or len(cells) == 1
    if one_by_one:
        out = []
        for cell in cells:
            t0 = time.perf_counter()
            try:
                wave = cell.wave(lpp, g) if cell.wave_height_m > 0 else None
                if spec.rung == "gz" and spec.roll_damping != "blended":
                    run = _gz_run(ship, radiation_model, spec, wave, speed, coefficients, dataset=gz_dataset)
                    out.append(_summary(run, 0, time.perf_counter() - t0) if gz_dataset
                               else _gz_summary(run, time.perf_counter() - t0))
                    continue
                ds = simulate_ship(ship, rung=spec.rung, radiation=spec.radiation, roll_damping=spec.roll_damping,
                                   coefficients=coefficients, wave=wave, speed_m_s=speed, duration_s=spec.duration_s,
                                   dt_s=spec.dt_s, roll0_rad=spec.roll0_rad, radiation_model=radiation_model,
                                   capsize_angle_rad=spec.capsize_angle_rad)
            except ValueError as exc:
                out.append(_failed(str(exc), time.perf_counter() - t0))
                continue
            out.append(_summary(ds, 0, time.perf_counter() - t0))
        return out
    t0 = time.perf_counter()
    try:
        waves = [c.wave(lpp, g) if c.wave_height_m > 0 else None for c in cells]
        sim = HullSimulator(ship, spec.rung, speed_m_s=speed, radiation=spec.radiation,
                            radiation_model=radiation_model, capsize_angle_rad=spec.capsize_angle_rad)
        dampers = [_damper(spec, ship, radiation_model, w, speed, coefficients, simulator=sim) for w in waves]
        ds = sim.simulate(waves=waves, roll_damping=dampers, duration_s=spec.duration_s, dt_s=spec.dt_s,
                          roll0_rad=spec.roll0_rad)
    except ValueError:
        if len(cells) == 1:
            raise
        # one refused cell must not fail its batch mates: run them one by one
        return [r for c in cells for r in run_cells(ship, radiation_model, _one_by_one(spec), [c])]
    wall = (time.perf_counter() - t0) / len(cells)
    return [_summary(ds, i, wall) for i in range(len(cells))]


def run_cells_reference(ship: Ship, radiation_model: RadiationModel, spec: SweepSpec,
                        cells: Sequence[Cell]) -> list[dict]:
    """:func:`run_cells` with every gz run summarised from its Dataset (the per-cell reference path).

    A ``cell_function`` for :func:`run_sweep` (importable by the workers): the tests and
    ``benchmarks/bench_sweep.py`` compare it with :func:`run_cells`.
    """
    return run_cells(ship, radiation_model, spec, cells, gz_dataset=True)


def _one_by_one(spec: SweepSpec) -> SweepSpec:
    from dataclasses import replace

    return replace(spec, batch_size=1)


# ------------------------------------------------------------------------------- parts folder

class _Parts:
    """The ``<out>.parts/`` folder: the fingerprint and one ``.npz`` per finished cell."""

    def __init__(self, out: Path, fingerprint: dict) -> None:
        self.dir = Path(str(out) + ".parts")
        self.manifest = self.dir / "sweep.json"
        self.fingerprint = json.loads(json.dumps(fingerprint))
        if self.manifest.is_file():
            try:
                stored = json.loads(self.manifest.read_text(encoding="utf-8"))
            except (OSError, ValueError):
                stored = None
            if stored != self.fingerprint:
                keys = sorted(k for k in set(self.fingerprint) | set(stored or {})
                              if (stored or {}).get(k) != self.fingerprint.get(k))
                raise ValueError(f"{self.dir}: holds the finished cells of another sweep (it differs in "
                                 f"{', '.join(keys) or 'its manifest'}); remove the folder or choose another output")
        else:
            self.dir.mkdir(parents=True, exist_ok=True)
            _atomic_text(self.manifest, json.dumps(self.fingerprint, indent=1))

    def path(self, cell: Cell) -> Path:
        return self.dir / f"cell-{cell.key()}.npz"

    def load(self, cell: Cell) -> dict | None:
        p = self.path(cell)
        if not p.is_file():
            return None
        try:
            with np.load(p, allow_pickle=False) as z:
                values = z["values"]
                if not np.allclose(values, [cell.lambda_over_lpp, cell.wave_height_m, cell.speed_m_s,
                                            cell.heading_rad], rtol=1e-9, atol=1e-12):
                    return None
                rec = {name: (bool(z[name]) if name in FLAGS else float(z[name])) for name in FIELDS}
                rec["status"] = int(z["status"])
                rec["message"] = str(z["message"])
        except (OSError, ValueError, KeyError, EOFError):  # unreadable: computed again
            return None
        return rec

    def store(self, cell: Cell, rec: dict) -> None:
        arrays = {name: np.asarray(rec[name]) for name in FIELDS}
        arrays.update(status=np.asarray(int(rec["status"])), message=np.asarray(str(rec.get("message", ""))),
                      values=np.array([cell.lambda_over_lpp, cell.wave_height_m, cell.speed_m_s, cell.heading_rad]))

        def write(tmp: Path) -> None:
            with open(tmp, "wb") as fh:
                np.savez(fh, **arrays)

        io._atomic_write(self.path(cell), write)

    def remove(self) -> None:
        shutil.rmtree(self.dir, ignore_errors=True)


def _atomic_text(path: Path, text: str) -> None:
    io._atomic_write(path, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"))


# ------------------------------------------------------------------------------- execution

@dataclass
class Sweep:
    """The outcome of :func:`run_sweep`.

    Attributes
    ----------
    dataset : xarray.Dataset
        :func:`sweep_dataset`.
    path : pathlib.Path or None
        The netCDF file written.
    cells : int
        Cells of the grid.
    computed, reused, not_run : int
        Cells run in this call, loaded from the parts folder, and not run (breaking wave or
        not on the rung).
    wall_s : float
        Wall time of the call [s] (cluster start and radiation models included).
    runs_per_minute : float
        ``computed / wall_s`` per minute (NaN when nothing was computed).
    """

    dataset: xr.Dataset
    path: Path | None
    cells: int
    computed: int
    reused: int
    not_run: int
    wall_s: float
    runs_per_minute: float
    extras: dict = field(default_factory=dict)

    @property
    def finished(self) -> int:
        """Cells with a result (computed now, reused, or decided without a run)."""
        return self.computed + self.reused + self.not_run

    def summary(self) -> dict:
        """A JSON-able digest (the ``rollkit sweep --json`` object)."""
        rpm = self.runs_per_minute
        return {"cells": self.cells, "finished": self.finished, "computed": self.computed, "reused": self.reused,
                "not_run": self.not_run, "failed": int((self.dataset["status"] == STATUS["failed"]).sum()),
                "wall_s": self.wall_s, "runs_per_minute": rpm if math.isfinite(rpm) else None,
                "out": str(self.path) if self.path else None, **self.extras}


def _tasks(ship: Ship, spec: SweepSpec, cells: Sequence[Cell], parallel: int = 1) -> list[list[Cell]]:
    """Cells grouped into tasks: one speed each; on the gz rung the cells of one or more GZ tables
    (:func:`_gz_tasks`), on the 3dof/6dof rungs batches of ``batch_size`` cells of alike
    encounter frequency."""
    by_speed: dict[float, list[Cell]] = {}
    for c in cells:
        by_speed.setdefault(c.speed_m_s, []).append(c)
    tasks = []
    lpp, g = float(ship.lpp_m), float(ship.g_m_s2)
    if spec.rung == "gz" and spec.roll_damping != "blended":
        # one task per speed and GZ table (wave height and trace length): its cells share the table
        for speed, group in by_speed.items():
            tables: dict[tuple, list[Cell]] = {}
            for c in group:
                cos = abs(math.cos(c.heading_rad))
                key = (c.wave_height_m, round(c.lambda_over_lpp / cos, 9) if c.wave_height_m > 0 else 0.0)
                tables.setdefault(key, []).append(c)
            tasks += _gz_tasks(list(tables.values()), parallel)
        return tasks
    batch = 1 if (spec.rung == "gz" or spec.roll_damping == "blended") else int(spec.batch_size)
    for speed, group in by_speed.items():
        def we(c: Cell) -> float:
            if c.wave_height_m == 0:
                return 0.0
            return abs(c.wave(lpp, g).encounter_frequency(speed))

        group = sorted(group, key=we)
        tasks += [group[i:i + batch] for i in range(0, len(group), batch)]
    return tasks


def _gz_tasks(tables: list[list[Cell]], parallel: int) -> list[list[Cell]]:
    """The gz tasks of one speed from its cells grouped by GZ table: whole tables, consecutive
    (alike waves) ones merged into a task of up to :data:`GZ_TASK_CELLS` cells while there are
    at least :data:`GZ_TASKS_PER_WORKER` tasks per worker.

    A distinct-wave cell costs ~25–30 ms (its table and a compiled 600 s run); one task per
    cell would add the scheduler's round trip and a result message to each (a few ms under
    load), while tasks of a few cells keep the workers balanced to the end.
    """
    n = sum(len(t) for t in tables)
    size = max(1, min(GZ_TASK_CELLS, n // max(1, GZ_TASKS_PER_WORKER * int(parallel))))
    out: list[list[Cell]] = []
    for table in tables:
        if out and len(out[-1]) + len(table) <= size:
            out[-1] = out[-1] + table
        else:
            out.append(list(table))
    return out


def _radiation_for(ship: Ship, speeds: Iterable[float], radiation_models) -> dict[float, RadiationModel]:
    out = {}
    for u in sorted(set(speeds)):
        if radiation_models is None:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                out[u] = RadiationModel.from_ship(ship, u)
        elif callable(radiation_models):
            out[u] = radiation_models(u)
        else:
            match = [m for s, m in radiation_models.items() if math.isclose(float(s), u, abs_tol=1e-9)]
            if not match:
                raise ValueError(f"radiation_models: no model for the speed {u:g} m/s")
            out[u] = match[0]
    return out


def _progress_bar(enabled: bool | None, total: int, initial: int):
    if enabled is None:
        try:
            enabled = bool(sys.stderr.isatty())
        except (AttributeError, ValueError):
            enabled = False
    from tqdm import tqdm

    return tqdm(total=total, initial=initial, desc="sweep", unit="cell", disable=not enabled, file=sys.stderr,
                dynamic_ncols=True)


def _worker_count(scheduler, workers: int) -> int:
    """Workers a scheduler argument runs on: ``workers`` for a local cluster, those of a given
    client, 1 for an address (not known before connecting)."""
    if scheduler in (None, "", "local"):
        return int(workers)
    try:
        return len(scheduler.scheduler_info().get("workers", {})) or 1
    except (AttributeError, OSError, TypeError):
        return 1


def _client(scheduler, workers: int):
    """(client, cluster or None, owned) for a scheduler argument."""
    try:
        from distributed import Client, LocalCluster
    except ImportError:  # pragma: no cover - a dependency
        raise ValueError("scheduler: dask.distributed is not installed (pip install 'dask[distributed]'), "
                         "or use scheduler='synchronous'") from None
    if isinstance(scheduler, Client):
        return scheduler, None, False
    if scheduler in (None, "", "local"):
        if int(workers) < 1:
            raise ValueError(f"workers: expected an integer >= 1, got {workers!r}")
        one = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "NUMBA_NUM_THREADS": "1"}
        import logging

        cluster = LocalCluster(n_workers=int(workers), threads_per_worker=1, processes=True, env=one,
                               dashboard_address=None, silence_logs=logging.ERROR)
        return Client(cluster), cluster, True
    if not isinstance(scheduler, str):
        raise ValueError(f"scheduler: expected None, 'local', 'synchronous', an address tcp://HOST:PORT or a "
                         f"distributed.Client, got {scheduler!r}")
    try:
        return Client(scheduler, timeout="10s"), None, True
    except (OSError, TimeoutError) as exc:
        raise OSError(f"scheduler {scheduler}: cannot connect ({exc}); expected a running dask scheduler "
                      "at tcp://HOST:PORT") from None


def connect(scheduler: str | None = None, workers: int = 2):
    """A ``distributed.Client`` to pass as ``scheduler`` to several :func:`run_sweep` calls.

    Parameters
    ----------
    scheduler : str, optional
        ``tcp://HOST:PORT`` of a running scheduler; None, ``""`` or ``"local"``: a new
        ``LocalCluster`` of ``workers`` processes (one thread, one BLAS thread each).
    workers : int

    Returns
    -------
    distributed.Client
        Close it with :func:`disconnect` (which also stops a local cluster it started).
    """
    client, cluster, _ = _client(scheduler or None, workers)
    client._rollkit_cluster = cluster
    return client


def disconnect(client) -> None:
    """Close a client of :func:`connect` and the local cluster it started."""
    cluster = getattr(client, "_rollkit_cluster", None)
    client.close()
    if cluster is not None:
        cluster.close()


def run_sweep(ship: Ship, grid: SweepGrid, spec: SweepSpec, out: str | os.PathLike | None = None, *,
              scheduler: Any = None, workers: int = 2,
              radiation_models: Mapping[float, RadiationModel] | Callable[[float], RadiationModel] | None = None,
              progress: bool | None = None, cell_function: Callable[..., list[dict]] | None = None,
              keep_parts: bool = False, overwrite: bool = False,
              notify: Callable[[str], None] | None = None) -> Sweep:
    """Run a sweep (module docstring) and return its Dataset, written to ``out`` when given.

    Parameters
    ----------
    ship : Ship
    grid : SweepGrid
    spec : SweepSpec
    out : path-like, optional
        netCDF file to write (through a temporary file and a rename). With it the sweep is
        resumable (``<out>.parts/``).
    scheduler : None, "local", "synchronous", str or distributed.Client
        Where the cells run (module docstring).
    workers : int
        Worker processes of the local cluster.
    radiation_models : mapping or callable, optional
        The radiation model per speed [m/s] (default: built from the ship, once per speed).
    progress : bool, optional
        A progress bar on stderr (default: when stderr is a terminal).
    cell_function : callable, optional
        ``f(ship, radiation_model, spec, cells) -> list[dict]`` in place of :func:`run_cells`
        (tests; it must be importable by the workers unless the scheduler is synchronous).
    keep_parts : bool
        Keep ``<out>.parts/`` after the output is written.
    overwrite : bool
        Replace a finished ``out`` of a different sweep (another fingerprint or grid, or a file
        this function did not write); without it that is an error. The same sweep's file is
        always replaced.
    notify : callable, optional
        Called with one line of text: the estimate of the remaining time once the first task
        (batch) has finished.

    Returns
    -------
    Sweep

    Raises
    ------
    ValueError
        Bad input, a parts folder of another sweep, or a finished ``out`` of another sweep
        (unless ``overwrite``).
    Exception
        Whatever a task raised besides a simulator's ValueError; the cells finished before
        it are kept in the parts folder.
    """
    start = time.perf_counter()
    fn = cell_function or run_cells
    cells = grid.cells()
    if out is not None and not overwrite:
        check_finished_output(Path(out), ship, grid, spec)
    parts = _Parts(Path(out), spec.fingerprint(ship)) if out is not None else None
    records: dict[tuple, dict] = {}
    not_run = reused = 0
    pending = []
    for c in cells:
        status = _not_run(ship, spec, c)
        if status is not None:
            rec = {name: math.nan for name in FIELDS}
            rec.update(capsized=False, settled=False, status=status, message="")
            records[c.index] = rec
            not_run += 1
            continue
        rec = parts.load(c) if parts is not None else None
        if rec is not None:
            records[c.index] = rec
            reused += 1
        else:
            pending.append(c)
    computed = 0
    if pending:
        rads = _radiation_for(ship, (c.speed_m_s for c in pending), radiation_models)
        if scheduler is None and (spec.rung == "gz" and len(pending) <= IN_PROCESS_GZ_CELLS):
            scheduler = "synchronous"   # a small sweep: the cluster's start-up would cost more than it saves
        parallel = 1 if scheduler == "synchronous" else max(1, _worker_count(scheduler, workers))
        tasks = _tasks(ship, spec, pending, parallel)
        if scheduler is None and len(tasks) == 1:
            scheduler, parallel = "synchronous", 1
        bar = _progress_bar(progress, len(cells), len(cells) - len(pending))
        t_compute = time.perf_counter()
        first = [True]

        def done(task: list[Cell], results: list[dict]) -> None:
            nonlocal computed
            if first[0] and notify is not None and len(tasks) > 1:
                first[0] = False
                took = time.perf_counter() - t_compute
                rounds = math.ceil(len(tasks) / min(parallel, len(tasks)))
                left = max(0.0, took * rounds - took)
                n = len(task)
                notify(f"sweep: the first batch ({n} cell{'s' if n != 1 else ''}) took {took:.1f} s; about "
                       f"{_duration(left)} more "
                       f"for the {len(pending)} cells to compute ({len(tasks)} batches, {min(parallel, len(tasks))} "
                       "at a time)")
            if len(results) != len(task):
                raise RuntimeError(f"cell function returned {len(results)} results for {len(task)} cells")
            for c, rec in zip(task, results):
                records[c.index] = rec
                if parts is not None:
                    parts.store(c, rec)
                computed += 1
            bar.update(len(task))

        try:
            if scheduler == "synchronous":
                for task in tasks:
                    done(task, fn(ship, rads[task[0].speed_m_s], spec, task))
            else:
                _distributed(fn, ship, rads, spec, tasks, scheduler, workers, done)
        finally:
            bar.close()
    ds = sweep_dataset(grid, records, ship=ship, spec=spec)
    path = None
    if out is not None:
        path = _write(ds, Path(out))
        if not keep_parts:
            parts.remove()
    wall = time.perf_counter() - start
    rpm = computed / wall * 60.0 if computed else math.nan
    return Sweep(dataset=ds, path=path, cells=len(cells), computed=computed, reused=reused, not_run=not_run,
                 wall_s=wall, runs_per_minute=rpm)


def _duration(seconds: float) -> str:
    """``42 s``, ``12 min``, ``3.5 h``."""
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"


def check_finished_output(out: Path, ship: Ship, grid: SweepGrid, spec: SweepSpec) -> None:
    """Refuse to replace a finished sweep file of a different sweep (:func:`run_sweep`'s ``overwrite``).

    The same sweep — the fingerprint (ship, rung, damping, duration, ...) and the grid of
    ``attrs["sweep_fingerprint"]`` and the coordinates — may be replaced; any other existing
    file is an error naming what differs.
    """
    out = Path(out)
    if not out.exists() or Path(str(out) + ".parts").is_dir():
        return   # nothing finished, or a kept parts folder: its own fingerprint check decides
    what = None
    try:
        with xr.open_dataset(out, engine=io.NETCDF_ENGINE) as old:
            stored = old.attrs.get("sweep_fingerprint")
            if stored is None:
                what = "it has no sweep fingerprint (not written by this version of rollkit sweep)"
            else:
                mine = json.loads(json.dumps(spec.fingerprint(ship)))
                theirs = json.loads(stored)
                keys = sorted(k for k in set(mine) | set(theirs) if mine.get(k) != theirs.get(k))
                same_grid = all(name in old.coords and old.coords[name].size == len(values)
                                and np.allclose(old.coords[name].values, values, rtol=1e-9, atol=1e-12)
                                for name, values in (("lambda_over_lpp", grid.lambda_over_lpp),
                                                     ("wave_height", grid.wave_height_m),
                                                     ("speed", grid.speed_m_s), ("heading", grid.heading_rad)))
                if not same_grid:
                    keys.append("grid")
                if keys:
                    what = f"it differs in {', '.join(keys)}"
    except (OSError, ValueError, KeyError, TypeError):
        what = "it is not a sweep file rollkit can read"
    if what is not None:
        raise ValueError(f"out {out}: holds another finished sweep ({what}); pass overwrite=True to replace it, "
                         "or choose another output")


def _distributed(fn, ship, rads, spec, tasks, scheduler, workers, done) -> None:
    from distributed import as_completed

    client, cluster, owned = _client(scheduler, workers)
    futures = {}
    try:
        ship_f = client.scatter(ship, broadcast=True)
        rad_f = {u: client.scatter(r, broadcast=True) for u, r in rads.items()}
        # gz tasks of one roll damping (speed and response frequency) prefer one worker, as a loose
        # restriction, the dampings dealt round the workers: a worker builds each damping it needs
        # once (Ikeda's 0.1-0.15 s is several GZ tables' worth; a table shared across speeds may be
        # built twice). The longest tasks first (batches, then the rest): fewer idle workers at the end
        addresses = sorted(client.scheduler_info().get("workers", {}))
        lpp, g = float(ship.lpp_m), float(ship.g_m_s2)

        def damping_key(c: Cell) -> tuple:
            if GZ_AFFINITY == "table":   # the earlier choice: one GZ table (height, trace) per worker
                return (c.wave_height_m, round(c.lambda_over_lpp / max(abs(math.cos(c.heading_rad)), 1e-9), 9))
            we = abs(c.wave(lpp, g).encounter_frequency(c.speed_m_s)) if c.wave_height_m > 0 else -1.0
            return (c.speed_m_s, round(we, 9))

        slots = {k: i % len(addresses) for i, k in enumerate(sorted({damping_key(t[0]) for t in tasks}))} \
            if spec.rung == "gz" and addresses else {}
        for task in sorted(tasks, key=len, reverse=True):
            where = {}
            if slots:
                where = {"workers": [addresses[slots[damping_key(task[0])]]], "allow_other_workers": True}
            fut = client.submit(fn, ship_f, rad_f[task[0].speed_m_s], spec, task, pure=False, **where)
            futures[fut] = task
        for fut in as_completed(list(futures)):
            done(futures[fut], fut.result())
    finally:
        if futures:
            client.cancel(list(futures))
        if owned:
            client.close()
        if cluster is not None:
            cluster.close()


# ------------------------------------------------------------------------------- the Dataset

def _annotate(ds: xr.Dataset) -> xr.Dataset:
    table = variables("sweep")
    for name in ds.variables:
        units, long_name = table[name]
        ds[name].attrs.setdefault("units", units)
        ds[name].attrs.setdefault("long_name", long_name)
    return ds


def sweep_dataset(grid: SweepGrid, records: Mapping[tuple, dict], *, ship: Ship | None = None,
                  spec: SweepSpec | None = None) -> xr.Dataset:
    """The Dataset of a sweep from per-cell summaries keyed by grid index.

    Variables over :data:`DIMS`: :data:`FIELDS`, ``status`` (:data:`STATUS`, CF flags) and the
    wave length; ``units`` and ``long_name`` from the ``sweep`` domain of
    :mod:`rollkit.core.units`; attrs: the spec, the ship, failures (JSON).
    """
    shape = grid.shape
    data: dict[str, np.ndarray] = {n: (np.zeros(shape, bool) if n in FLAGS else np.full(shape, np.nan)) for n in FIELDS}
    status = np.full(shape, STATUS["failed"], np.int8)
    failures = []
    for index, rec in records.items():
        for n in FIELDS:
            data[n][index] = rec[n]
        status[index] = int(rec["status"])
        if rec.get("message"):
            failures.append({"index": [int(i) for i in index], "message": rec["message"]})
    coords = {"lambda_over_lpp": np.asarray(grid.lambda_over_lpp), "wave_height": np.asarray(grid.wave_height_m),
              "speed": np.asarray(grid.speed_m_s), "heading": np.asarray(grid.heading_rad)}
    ds = xr.Dataset({n: (DIMS, v) for n, v in data.items()}, coords=coords)
    ds["status"] = (DIMS, status)
    ds["status"].attrs.update(flag_values=np.arange(len(STATUS), dtype=np.int8),
                              flag_meanings=" ".join(k.replace(" ", "_") for k in STATUS))
    if ship is not None:
        ds["wave_length"] = ("lambda_over_lpp", np.asarray(grid.lambda_over_lpp) * float(ship.lpp_m))
    attrs: dict[str, Any] = {"title": "rollkit sweep: steady roll over regular waves, speeds and headings",
                             "rollkit_version": rollkit.__version__, "cells": grid.size,
                             "failures": json.dumps(failures)}
    if ship is not None:
        attrs.update(ship=ship.name, lpp_m=float(ship.lpp_m), ship_fingerprint=_ship_fingerprint(ship))
    if spec is not None and ship is not None:
        attrs["sweep_fingerprint"] = json.dumps(spec.fingerprint(ship), sort_keys=True)
    if spec is not None:
        attrs.update(rung=spec.rung, roll_damping=spec.roll_damping, radiation=spec.radiation,
                     coefficients=json.dumps(spec.coefficients), duration_s=float(spec.duration_s),
                     dt_s=float(spec.dt_s) if spec.dt_s is not None else "default",
                     roll0_rad=float(spec.roll0_rad), batch_size=int(spec.batch_size),
                     capsize_angle_rad=float(spec.capsize_angle_rad) if spec.capsize_angle_rad is not None else "default")
    ds.attrs.update(attrs)
    return _annotate(ds)


def _write(ds: xr.Dataset, path: Path) -> Path:
    if path.suffix.lower() != ".nc":
        raise ValueError(f"out {path}: expected a netCDF file name ending in .nc")
    encoding = {}
    for name, var in ds.data_vars.items():
        chunks = tuple(min(n, c) for n, c in zip(var.shape, CHUNKS[:var.ndim] if var.ndim == 4 else (var.shape[0],)))
        encoding[name] = {"zlib": True, "complevel": 4, "chunksizes": chunks}
    return io._atomic_write(path, lambda tmp: ds.to_netcdf(tmp, engine=io.NETCDF_ENGINE, encoding=encoding))


# ------------------------------------------------------------------------------- Floquet overlay

def floquet_map(ship: Ship, grid: SweepGrid, spec: SweepSpec,
                radiation_models: Mapping[float, RadiationModel] | Callable[[float], RadiationModel] | None = None,
                *, heel_rad: float = FLOQUET_HEEL_RAD, n_crest: int = FLOQUET_N_CREST) -> xr.Dataset:
    """The first instability region of the ``gz`` rung from Floquet theory (module docstring).

    Parameters
    ----------
    ship : Ship
    grid : SweepGrid
    spec : SweepSpec
        Its damping kind and coefficients (and the initial roll, the amplitude the viscous
        damping is linearised at); the rung is not used (the overlay is the gz rung's).
    radiation_models : mapping or callable, optional
        As :func:`run_sweep`.
    heel_rad : float
        Small heel the GM(t) is taken at [rad] (GM = GZ / sin φ).
    n_crest : int
        Crest positions over one wave length (uniform in time).

    Returns
    -------
    xarray.Dataset
        Over :data:`DIMS`: ``floquet_growth_rate`` [1/s], ``floquet_multiplier``, ``gm_mean``,
        ``gm_modulation``, ``omega0``, ``nu_linear``, ``nu_threshold``, ``encounter_frequency``,
        ``status`` (breaking waves and beam seas are not analysed).
    """
    from rollkit.hydrostatics.static import gz_in_waves
    from rollkit.stability.floquet import floquet_multipliers

    rads = _radiation_for(ship, grid.speed_m_s, radiation_models)
    shape = grid.shape
    names = ("gm_mean", "gm_modulation", "omega0", "nu_linear", "encounter_frequency")
    f = {n: np.full(shape, np.nan) for n in names}
    status = np.zeros(shape, np.int8)
    gz_spec = SweepSpec(rung="gz", roll_damping=spec.roll_damping, coefficients=spec.coefficients,
                        duration_s=spec.duration_s, roll0_rad=spec.roll0_rad)
    lpp, g, mass = float(ship.lpp_m), float(ship.g_m_s2), float(ship.mass_kg)
    x_ref = 0.5 * lpp
    gm_cache: dict[tuple, tuple[float, float]] = {}
    dampers: dict[tuple, Any] = {}
    for c in grid.cells():
        st = _not_run(ship, gz_spec, c)
        if st is not None:
            status[c.index] = st
            continue
        if c.wave_height_m == 0:
            status[c.index] = STATUS["not on this rung"]  # calm water: no parametric excitation
            continue
        wave = c.wave(lpp, g)
        trace = wave.length_m / abs(math.cos(wave.heading_rad))
        key = (c.wave_height_m, round(trace, 9))
        if key not in gm_cache:
            crests = x_ref + np.arange(int(n_crest)) * trace / int(n_crest)
            ds = gz_in_waves(ship, heel_rad=np.array([heel_rad]), wave_height_m=c.wave_height_m, wave_length_m=trace,
                             crest_x_m=crests, smith=True)
            gm = ds["gz"].transpose("crest_x", "heel").values[:, 0] / math.sin(heel_rad)
            first = 2.0 * np.abs(np.fft.rfft(gm)[1]) / gm.size
            gm_cache[key] = (float(gm.mean()), float(first / gm.mean()))
        gm_mean, q = gm_cache[key]
        rad = rads[c.speed_m_s]
        we = abs(wave.encounter_frequency(c.speed_m_s))
        f["encounter_frequency"][c.index] = we
        if we <= 1e-6:
            status[c.index] = STATUS["not on this rung"]
            continue
        omega_r = min(max(0.5 * we, float(rad.omega[0])), float(rad.omega[-1]))
        a, b = rad.constant_coefficients(omega_r)
        inertia = float(ship.roll_inertia_kg_m2) + float(a[3, 3])
        coefficients = _coefficients_at(gz_spec, ship, rad, c.speed_m_s)
        omega = response_frequency(ship, rad, wave, c.speed_m_s)
        dkey = (c.speed_m_s, round(omega, 12))
        if dkey not in dampers:
            dampers[dkey] = roll_damping_for(spec.roll_damping, ship, rad, omega=omega, speed_m_s=c.speed_m_s,
                                             coefficients=coefficients)
        d = dampers[dkey]
        nu_visc = float(d.nu_e(abs(spec.roll0_rad), omega)) * float(d.inertia_kg_m2) / inertia
        f["gm_mean"][c.index] = gm_mean
        f["gm_modulation"][c.index] = q
        f["omega0"][c.index] = math.sqrt(max(mass * g * gm_mean, 0.0) / inertia) if gm_mean > 0 else np.nan
        f["nu_linear"][c.index] = float(b[3, 3]) / (2.0 * inertia) + nu_visc
    ok = (status == 0) & np.isfinite(f["omega0"])
    growth = np.full(shape, np.nan)
    mult = np.full(shape, np.nan)
    threshold = np.full(shape, np.nan)
    if ok.any():
        w0, we, q, nu = (f[n][ok] for n in ("omega0", "encounter_frequency", "gm_modulation", "nu_linear"))
        fl = floquet_multipliers(w0, we, q, nu)
        growth[ok] = fl.growth_rate
        mult[ok] = np.abs(fl.multipliers[..., 0])
        undamped = floquet_multipliers(w0, we, q, 0.0).growth_rate
        lo, hi = np.zeros_like(w0), np.maximum(2.0 * np.maximum(undamped, 0.0), 1e-6)
        unstable = undamped > 0
        for _ in range(30):  # the growth rate falls monotonically with the damping (2^-30 of the bracket)
            mid = 0.5 * (lo + hi)
            gr = floquet_multipliers(w0, we, q, mid).growth_rate
            lo, hi = np.where(gr > 0, mid, lo), np.where(gr > 0, hi, mid)
        threshold[ok] = np.where(unstable, 0.5 * (lo + hi), 0.0)
    coords = {"lambda_over_lpp": np.asarray(grid.lambda_over_lpp), "wave_height": np.asarray(grid.wave_height_m),
              "speed": np.asarray(grid.speed_m_s), "heading": np.asarray(grid.heading_rad)}
    out = xr.Dataset({**{n: (DIMS, v) for n, v in f.items()}, "floquet_growth_rate": (DIMS, growth),
                      "floquet_multiplier": (DIMS, mult), "nu_threshold": (DIMS, threshold),
                      "status": (DIMS, status)}, coords=coords,
                     attrs={"title": "Floquet first instability region of the gz rung (linearised at the upright)",
                            "ship": ship.name, "roll_damping": spec.roll_damping, "heel_rad": float(heel_rad),
                            "n_crest": int(n_crest), "rollkit_version": rollkit.__version__})
    out["status"].attrs.update(flag_values=np.arange(len(STATUS), dtype=np.int8),
                               flag_meanings=" ".join(k.replace(" ", "_") for k in STATUS))
    return _annotate(out)
