"""The paper's Table 2 — measured parametric roll of the C11 — and its reproduction on the hull rungs.

Table 2 of Turk, Prpić-Oršić & Guedes Soares (*A study on damping contribution to the prediction
of parametric rolling in regular waves*) lists eight model tests of the C11 containership in
regular following seas (heading 0°) at zero speed, tests 309–316: λ/Lpp 0.8–1.4, H 6 and 8 m,
and the **measured** steady roll amplitude of each. These eight amplitudes are the only real
C11 numbers in waves the workbench has. They live in one data file, ``data/c11/table2.csv``
(:data:`TABLE2_CSV`, MEASURED; ``data/README.md``), read by :func:`read_table2`; everything else
(:data:`TABLE2_ROWS`, :func:`table2`, :func:`table2_encounter_periods_s`, the virtual tank's
Table 2 plans) derives from it. The text extraction of the paper lost every digit ``0``; the
file holds the reading of ``../shared/paper/READING.md`` (section "Table 2"), where the zeros are
restored and the wave periods confirm the wave lengths by deep-water dispersion. Test 310's
amplitude is printed identical to 309's (35.79°); it is kept as printed.

What this module does
---------------------
:func:`read_table2`
    The CSV as read (:func:`rollkit.core.amplitude_table.read_amplitude_table`).
:func:`table2`
    The transcription as an :class:`xarray.Dataset` over ``test``.
:class:`Table2Runner`
    Runs the eight tests on a hull rung (``gz``, ``3dof``, ``6dof``) for the damping models
    ``none``, ``ikeda``, ``blended``, ``decay`` (:func:`rollkit.dynamics.ladder.roll_damping_for`):
    all tests and models of a rung in one batch (one kernel call of
    :meth:`rollkit.dynamics.hull.HullSimulator.simulate`; the ``gz`` rung, one wave per call,
    batches the models of a wave). ``blended`` is the paper's iteration (Ikeda linearised at the
    amplitude it produces), run as a bracketing search batched over the tests
    (:meth:`Table2Runner.blend`). :meth:`Table2Runner.simulate` returns per model and test the
    steady amplitude, onset, settled/capsized flags and the error against the measurement, the
    MAE per model and the tests a model fails to excite.
:func:`loo_scale_correction`
    The one-parameter correction of issue 12 §4: a factor ``s`` multiplying the viscous roll
    damping, fitted on seven tests and predicted on the eighth (leave-one-out).
    :meth:`Table2Runner.scale_table` simulates a small grid of scales once, in one batch for all
    eight tests; the LOO then works on that table with the amplitude interpolated linearly in
    ``s`` per test (no simulation inside the fit).

Conventions: SI and radians throughout; the only degrees are the transcription's
``measured_amplitude_deg`` (as printed) and the ``*_deg`` arguments.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from rollkit.analysis.branches import (BRANCH_ATOL_RAD, BRANCH_RTOL, COMPARISON_RULE, compare_with_branches,
                                       envelope_decaying)
from rollkit.core.signals import steady_state
from rollkit.core.units import variables
from rollkit.damping.roll import ViscousRollDamping, scale_damping
from rollkit.dynamics.hull import RUNGS, GZSimulator, HullSimulator, RegularWave, default_dt_s
from rollkit.dynamics.ladder import response_frequency, roll_damping_for
from rollkit.hydrodynamics.retardation import RadiationModel
from rollkit.ship import Ship

__all__ = ["CAPSIZE_ANGLE_RAD", "EXCITATION_THRESHOLD_RAD", "MODELS", "TABLE2_CSV", "TABLE2_ROWS", "TABLE2_SOURCE", "Table2Runner",
           "read_table2", "table2_encounter_periods_s",
           "decay_coefficients", "loo_scale_correction", "scale_damping", "score_amplitudes", "table2"]

#: Where the numbers come from.
TABLE2_SOURCE = ("Turk, Prpic-Orsic & Guedes Soares, A study on damping contribution to the prediction of "
                 "parametric rolling in regular waves, Table 2 (C11 containership, CEHIPAR), as read with the "
                 "lost zeros restored in ../shared/paper/READING.md")

#: The measured table as data (one source): ``data/c11/table2.csv``, read with
#: :func:`rollkit.core.amplitude_table.read_amplitude_table` (its notes in ``data/README.md``).
TABLE2_CSV = Path(__file__).resolve().parents[2] / "data" / "c11" / "table2.csv"


def read_table2(path: str | Path | None = None) -> xr.Dataset:
    """The measured Table 2 as read from its CSV (default :data:`TABLE2_CSV`).

    Returns
    -------
    xarray.Dataset
        :func:`rollkit.core.amplitude_table.read_amplitude_table`'s dataset over ``test`` (names
        ``"309"`` ... ``"316"``), its ``lambda_over_lpp`` checked against ``wave_length`` for
        Lpp = :data:`TABLE2_LPP_M`.
    """
    from rollkit.core.amplitude_table import check_lengths, read_amplitude_table

    ds = read_amplitude_table(TABLE2_CSV if path is None else path)
    check_lengths(ds, TABLE2_LPP_M)
    return ds


def _rows_from_csv() -> tuple[tuple[int, float, float, float, float, float], ...]:
    ds = read_table2()
    return tuple((int(t), float(r), float(h), float(tw), float(v), float(a)) for t, r, h, tw, v, a in zip(
        ds["test"].values, ds["lambda_over_lpp"].values, ds["wave_height"].values, ds["wave_period"].values,
        ds["speed_kn"].values, ds["roll_amplitude_deg"].values))


def table2_encounter_periods_s(table: xr.Dataset | None = None) -> tuple[float, ...]:
    """The encounter period of each test [s], from the table's wave length, heading and speed.

    ``T_E = 2π / |ω − k U cos β|`` with deep-water ``ω = sqrt(g k)``, ``k = 2π / λ`` and ``g`` =
    9.81 m/s², except that the table's printed wave period is taken for ``2π / ω`` (it is the
    same within 0.01 s); at Table 2's zero speed ``T_E = T_W``.

    Parameters
    ----------
    table : xarray.Dataset, optional
        :func:`read_table2`'s dataset (default: read it).
    """
    ds = read_table2() if table is None else table
    out = []
    for lam, tw, beta, v in zip(ds["wave_length"].values, ds["wave_period"].values, ds["heading"].values,
                                ds["speed_kn"].values):
        w, k = 2 * math.pi / float(tw), 2 * math.pi / float(lam)
        out.append(2 * math.pi / abs(w - k * float(v) * _KNOT_M_S * math.cos(float(beta))))
    return tuple(out)


#: C11 length between perpendiculars of the paper's Table 1 [m] (the wave lengths' reference).
TABLE2_LPP_M = 262.0
#: One knot [m/s].
_KNOT_M_S = 1852.0 / 3600.0
#: The paper's Table 2 from :data:`TABLE2_CSV`: test, λ/Lpp, wave height H [m], wave period T_W
#: [s] as printed, speed [kn], measured steady roll amplitude [deg]; heading 0° (following seas).
TABLE2_ROWS: tuple[tuple[int, float, float, float, float, float], ...] = _rows_from_csv()
#: Below this steady amplitude [rad] a run counts as not excited (1°).
EXCITATION_THRESHOLD_RAD = math.radians(1.0)
#: Capsize angle the runs are frozen at unless given [rad] (80°, the simulators' own default,
#: passed to them explicitly so that the scoring and the simulators agree).
CAPSIZE_ANGLE_RAD = math.radians(80.0)
#: The damping models a run can take (``blended`` needs ``ikeda``'s tables, ``decay`` coefficients).
MODELS = ("none", "ikeda", "blended", "decay")
#: The blending starts at this amplitude when no Ikeda run gives a start (as simulate_ship) [rad].
BLEND_START_RAD = math.radians(20.0)

_VARS = variables("table2")


def _annotate(ds: xr.Dataset) -> xr.Dataset:
    """Units and long names from the ``table2`` table of :mod:`rollkit.core.units` on every variable."""
    for name in ds.variables:
        if name not in _VARS:
            raise KeyError(f"table2: variable {name!r} has no entry in the 'table2' units table")
        units, long_name = _VARS[name]
        ds[name].attrs.update(units=units, long_name=long_name)
    return ds


def table2() -> xr.Dataset:
    """The paper's Table 2 as measured: the eight C11 tests in regular following seas at zero speed.

    Returns
    -------
    xarray.Dataset
        Over ``test`` (309–316): ``lambda_over_lpp`` [-], ``wave_height`` [m], ``wave_period``
        [s] (as printed), ``speed`` [m/s], ``measured_amplitude`` [rad] and, as printed,
        ``measured_amplitude_deg`` [deg]; ``attrs``: source, heading, Lpp and the reading notes.
    """
    rows = np.array(TABLE2_ROWS, float)
    ds = xr.Dataset(
        {"lambda_over_lpp": ("test", rows[:, 1]), "wave_height": ("test", rows[:, 2]),
         "wave_period": ("test", rows[:, 3]), "speed": ("test", rows[:, 4] * _KNOT_M_S),
         "measured_amplitude": ("test", np.radians(rows[:, 5])), "measured_amplitude_deg": ("test", rows[:, 5])},
        coords={"test": rows[:, 0].astype(int)},
        attrs={"source": TABLE2_SOURCE, "heading_rad": 0.0, "heading": "0 (following seas)", "lpp_m": TABLE2_LPP_M,
               "notes": "the paper's text lost every digit 0 (READING.md restores them); test 310's amplitude is "
                        "printed the same as test 309's and kept as printed; parametric rolling was sustained in "
                        "every test (the paper)"})
    return _annotate(ds)


def decay_coefficients(fit: Any) -> dict[str, float]:
    """The ``coefficients`` of the ``decay`` damping from a decay fit: ``ν, α, β`` and ``omega`` = ω0.

    Parameters
    ----------
    fit : rollkit.analysis.decay.DecayFit
        From :func:`rollkit.analysis.decay.fit_decay` on the 0 kn records.

    Returns
    -------
    dict
        ``nu`` [1/s], ``alpha`` [1/rad], ``beta`` [s/rad²] (per unit total roll inertia,
        radiation included) and ``omega`` [rad/s], the decays' natural frequency.
    """
    try:
        coef, omega0 = fit.damping.coef, fit.omega0
    except AttributeError as error:
        raise TypeError(f"decay_coefficients: expected a DecayFit (with .damping.coef and .omega0), "
                        f"got {type(fit).__name__}") from error
    return {**{k: float(v) for k, v in dict(coef).items()}, "omega": float(omega0)}


def score_amplitudes(amplitude: np.ndarray, measured: np.ndarray, *, capsized: np.ndarray | None = None,
                     onset_found: np.ndarray | None = None, capsize_angle_rad: float = CAPSIZE_ANGLE_RAD,
                     threshold_rad: float = EXCITATION_THRESHOLD_RAD) -> dict[str, np.ndarray]:
    """Errors against the measured amplitudes, excitation flags and the mean absolute error.

    A capsized run scores the capsize angle (a miss as large as the model can make) and counts
    as excited; otherwise a run is excited when its roll grew (``onset_found``) and its steady
    amplitude is at least ``threshold_rad``.

    Parameters
    ----------
    amplitude : numpy.ndarray
        Simulated steady amplitudes [rad], ``(..., n_tests)``; NaN only where capsized.
    measured : numpy.ndarray
        Measured amplitudes [rad], ``(n_tests,)``.
    capsized, onset_found : numpy.ndarray, optional
        Flags like ``amplitude`` (default: none capsized, all grew).
    capsize_angle_rad, threshold_rad : float
        [rad].

    Returns
    -------
    dict
        ``error`` [rad] (simulated minus measured), ``excited`` (bool), ``mae`` [rad] over the
        last axis, ``n_not_excited``.
    """
    a = np.asarray(amplitude, float)
    m = np.asarray(measured, float)
    if a.shape[-1:] != m.shape or m.ndim != 1:
        raise ValueError(f"score_amplitudes: amplitude must end with the {m.shape} tests of measured, got {a.shape}")
    cap = np.zeros(a.shape, bool) if capsized is None else np.broadcast_to(np.asarray(capsized, bool), a.shape)
    grew = np.ones(a.shape, bool) if onset_found is None else np.broadcast_to(np.asarray(onset_found, bool), a.shape)
    bad = ~np.isfinite(a) & ~cap
    if bad.any():
        raise ValueError(f"score_amplitudes: amplitude is not finite at {int(bad.sum())} run(s) that did not capsize")
    scored = np.where(cap, float(capsize_angle_rad), a)
    error = scored - m
    excited = cap | (grew & (scored >= threshold_rad))
    return {"error": error, "excited": excited, "mae": np.mean(np.abs(error), axis=-1),
            "n_not_excited": np.sum(~excited, axis=-1)}


def _tie_break(cost: np.ndarray, grid: np.ndarray) -> int:
    """Index of the smallest cost; among equal costs (1e-12 rad) the one closest to scale 1."""
    best = np.flatnonzero(cost <= cost.min() + 1e-12)
    return int(best[np.argmin(np.abs(grid[best] - 1.0))])


def loo_scale_correction(scales: Sequence[float], amplitudes: np.ndarray, measured: Sequence[float], *,
                         tests: Sequence[int] | None = None, n_dense: int = 401) -> xr.Dataset:
    """Leave-one-out fit of a damping scale ``s`` on a table of simulated amplitudes.

    For every test ``j``: the ``s`` minimising the mean absolute error of the other tests,
    ``(1/(n-1)) Σ_{i≠j} |A_i(s) - A_i,meas|``, and the prediction ``A_j(s_j)``. ``A_i(s)`` is
    the table interpolated linearly in ``s`` per test (no extrapolation: ``s`` stays within the
    simulated range); the minimum is searched on ``n_dense`` equally spaced scales plus the
    simulated ones; equal costs go to the scale closest to 1. The uncorrected error is the
    table at ``s = 1`` (which must lie in the range). The all-tests fit is the in-sample
    reference.

    Parameters
    ----------
    scales : sequence of float
        Strictly increasing scales >= 0 [-], at least two.
    amplitudes : array_like
        ``(n_scales, n_tests)`` steady amplitudes [rad] (finite; score a capsize first, e.g. as
        the capsize angle).
    measured : sequence of float
        ``(n_tests,)`` measured amplitudes [rad], at least three tests.
    tests : sequence of int, optional
        Test labels (default 0, 1, ...).
    n_dense : int
        Points of the search grid.

    Returns
    -------
    xarray.Dataset
        Over ``scale`` and ``test``: ``scaled_amplitude``; per test ``measured_amplitude``,
        ``fitted_scale``, ``predicted_amplitude``, ``loo_error``, ``uncorrected_error``; scalars
        ``loo_mae``, ``uncorrected_mae``, ``all_tests_scale``, ``all_tests_mae`` [rad].
    """
    s = np.asarray(scales, float)
    a = np.asarray(amplitudes, float)
    m = np.asarray(measured, float)
    if s.ndim != 1 or s.size < 2 or not np.all(np.isfinite(s)) or np.any(s < 0) or np.any(np.diff(s) <= 0):
        raise ValueError(f"loo_scale_correction: scales must be at least two finite, strictly increasing values >= 0, "
                         f"got {s.tolist()}")
    if m.ndim != 1 or m.size < 3 or not np.all(np.isfinite(m)):
        raise ValueError(f"loo_scale_correction: measured must be at least three finite amplitudes [rad], got {m.tolist()}")
    if a.shape != (s.size, m.size):
        raise ValueError(f"loo_scale_correction: amplitudes must have shape (n_scales, n_tests) = ({s.size}, {m.size}), "
                         f"got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError("loo_scale_correction: amplitudes must be finite (score capsized runs before the fit)")
    if not s[0] <= 1.0 <= s[-1]:
        raise ValueError(f"loo_scale_correction: the scales must bracket 1 (the uncorrected model), got "
                         f"{s[0]:g}..{s[-1]:g}")
    if int(n_dense) < 2:
        raise ValueError(f"loo_scale_correction: n_dense must be >= 2, got {n_dense!r}")
    labels = np.arange(m.size) if tests is None else np.asarray(tests)
    if labels.shape != m.shape:
        raise ValueError(f"loo_scale_correction: tests must have {m.size} labels, got {labels.shape}")
    grid = np.union1d(np.linspace(s[0], s[-1], int(n_dense)), s)
    dense = np.stack([np.interp(grid, s, a[:, j]) for j in range(m.size)], axis=1)  # (grid, test)
    abs_err = np.abs(dense - m)
    n = m.size
    total = abs_err.sum(axis=1)
    fitted, predicted = np.empty(n), np.empty(n)
    for j in range(n):
        k = _tie_break((total - abs_err[:, j]) / (n - 1), grid)
        fitted[j], predicted[j] = grid[k], dense[k, j]
    k_all = _tie_break(total / n, grid)
    uncorrected = np.array([np.interp(1.0, s, a[:, j]) for j in range(n)]) - m
    loo_error = predicted - m
    ds = xr.Dataset(
        {"scaled_amplitude": (("scale", "test"), a), "measured_amplitude": ("test", m),
         "fitted_scale": ("test", fitted), "predicted_amplitude": ("test", predicted), "loo_error": ("test", loo_error),
         "uncorrected_error": ("test", uncorrected), "loo_mae": ((), float(np.mean(np.abs(loo_error)))),
         "uncorrected_mae": ((), float(np.mean(np.abs(uncorrected)))), "all_tests_scale": ((), float(grid[k_all])),
         "all_tests_mae": ((), float(total[k_all] / n))},
        coords={"scale": s, "test": labels},
        attrs={"method": "leave-one-out: per held-out test, the scale minimising the other tests' mean absolute error "
                         "on the simulated table interpolated linearly in the scale (no re-simulation)",
               "n_dense": int(n_dense)})
    return _annotate(ds)


class Table2Runner:
    """Runs the Table 2 tests on the hull rungs for named damping models (module docstring).

    Building the runner builds (or takes) the radiation model once; the simulators of each rung
    are built on first use and kept. All runs share one time step (the default for the
    shortest encounter period of the tests, unless ``dt_s``), so their traces share a time axis.

    Parameters
    ----------
    ship : Ship
        The C11 (``rollkit.ship.load_ship("data/c11/ship.json")``).
    radiation_model : RadiationModel, optional
        Prebuilt for zero speed (building one takes ~15–25 s for the C11).
    decay : mapping, optional
        Coefficients of the ``decay`` model (:func:`decay_coefficients`): ``nu``, ``alpha``,
        ``beta``, ``omega``.
    tests : sequence of int, optional
        Subset of tests 309–316 (default all eight).
    duration_s : float
        Simulated time of each run [s].
    dt_s : float, optional
        Time step [s].
    roll0_rad : float
        Initial roll, released at rest [rad].
    capsize_angle_rad : float, optional
        Default :data:`CAPSIZE_ANGLE_RAD` (80°).
    gz_options : mapping, optional
        Keyword arguments of :class:`rollkit.dynamics.hull.GZSimulator` (``heel_step_deg``,
        ``n_crest``, ``smith``; default ``smith=True``, as the hull rungs).
    decay_radiation : {"rung", "strip"}
        What the ``decay`` model subtracts from the decay fit's total damping: the rung's own
        free-decay damping (default, as :func:`rollkit.dynamics.ladder.simulate_ship`) or strip
        theory's roll radiation damping (:func:`rollkit.dynamics.ladder.decay_roll_damping`).
    hull_options : mapping, optional
        Keyword arguments of :class:`rollkit.dynamics.hull.HullSimulator` for the 3dof/6dof
        rungs (``stretching``: ``"wheeler"`` default or ``"none"``; ``smith``; ``radiation``).
    """

    def __init__(self, ship: Ship, radiation_model: RadiationModel | None = None, *,
                 decay: Mapping[str, float] | None = None, tests: Sequence[int] | None = None,
                 duration_s: float = 800.0, dt_s: float | None = None, roll0_rad: float = math.radians(2.0),
                 capsize_angle_rad: float | None = None, gz_options: Mapping[str, Any] | None = None,
                 decay_radiation: str = "rung", hull_options: Mapping[str, Any] | None = None) -> None:
        if not isinstance(ship, Ship):
            raise TypeError(f"Table2Runner: ship must be a rollkit.ship.Ship, got {type(ship).__name__}")
        if not (math.isfinite(duration_s) and duration_s > 0):
            raise ValueError(f"Table2Runner: duration_s must be > 0 [s], got {duration_s!r}")
        if not (math.isfinite(roll0_rad) and roll0_rad != 0):
            raise ValueError(f"Table2Runner: roll0_rad must be a finite non-zero angle [rad], got {roll0_rad!r}")
        self.measured = table2()
        if tests is not None:
            wanted = [int(t) for t in tests]
            unknown = sorted(set(wanted) - set(self.measured["test"].values.tolist()))
            if unknown or not wanted or len(set(wanted)) != len(wanted):
                raise ValueError(f"Table2Runner: tests must be distinct Table 2 tests "
                                 f"{self.measured['test'].values.tolist()}, got {list(tests)}")
            self.measured = self.measured.sel(test=wanted)
        if decay is not None:
            missing = [k for k in ("nu", "alpha", "beta", "omega") if k not in decay]
            if missing:
                raise ValueError(f"Table2Runner: decay coefficients need nu, alpha, beta and omega; missing "
                                 f"{', '.join(missing)}")
        self.ship = ship
        if decay_radiation not in ("rung", "strip"):
            raise ValueError(f"Table2Runner: decay_radiation must be 'rung' or 'strip', got {decay_radiation!r}")
        self.decay = dict(decay) if decay is not None else None
        self.decay_radiation = decay_radiation
        self.rad = radiation_model if radiation_model is not None else RadiationModel.from_ship(ship, 0.0)
        self.duration_s = float(duration_s)
        self.roll0_rad = float(roll0_rad)
        self.capsize_angle = float(capsize_angle_rad if capsize_angle_rad is not None else CAPSIZE_ANGLE_RAD)
        self.gz_options = {"smith": True, **dict(gz_options or {})}
        self.hull_options = dict(hull_options or {})
        unknown = sorted(set(self.hull_options) - {"stretching", "smith", "radiation"})
        if unknown:
            raise ValueError(f"Table2Runner: hull_options takes stretching, smith, radiation; got {', '.join(unknown)}")
        lpp = float(ship.lpp_m)
        self.waves = [RegularWave(float(h), float(r) * lpp, heading_rad=0.0)
                      for r, h in zip(self.measured["lambda_over_lpp"].values, self.measured["wave_height"].values)]
        self.omega = np.array([response_frequency(ship, self.rad, w, 0.0) for w in self.waves])
        if dt_s is None:
            t_roll = 2.0 * math.pi / response_frequency(ship, self.rad, None, 0.0)
            t_enc = min(2.0 * math.pi / abs(w.encounter_frequency(0.0)) for w in self.waves)
            dt_s = default_dt_s(t_roll, t_enc)
        self.dt_s = float(dt_s)
        self._sims: dict[str, Any] = {}
        self._dampings: dict[tuple[str, str | None], list[ViscousRollDamping]] = {}

    # ------------------------------------------------------------------ pieces
    @property
    def tests(self) -> list[int]:
        """The test numbers run."""
        return [int(t) for t in self.measured["test"].values]

    def simulator(self, rung: str) -> HullSimulator | GZSimulator:
        """The rung's simulator (built once)."""
        if rung not in RUNGS:
            raise ValueError(f"rung must be one of {', '.join(RUNGS)}, got {rung!r}")
        if rung not in self._sims:
            if rung == "gz":
                self._sims[rung] = GZSimulator(self.ship, radiation_model=self.rad, capsize_angle_rad=self.capsize_angle,
                                               **self.gz_options)
            else:
                self._sims[rung] = HullSimulator(self.ship, rung, radiation_model=self.rad,
                                                 capsize_angle_rad=self.capsize_angle, **self.hull_options)
        return self._sims[rung]

    def dampings(self, model: str, rung: str = "6dof") -> list[ViscousRollDamping]:
        """The viscous roll damping of a model for each test on a rung (built once, as :func:`simulate_ship` does).

        ``ikeda`` (and ``blended``, whose iteration starts from it) is Ikeda's viscous damping at
        each test's response frequency, the same on every rung; ``decay`` is the decay fit less
        what the rung already gives (:func:`rollkit.dynamics.ladder.roll_damping_for` with the
        rung's simulator and ``decay_radiation``), the same for every test.
        """
        if model not in MODELS:
            raise ValueError(f"damping model must be one of {', '.join(MODELS)}, got {model!r}")
        if rung not in RUNGS:
            raise ValueError(f"rung must be one of {', '.join(RUNGS)}, got {rung!r}")
        kind = "ikeda" if model == "blended" else model
        key = (kind, rung if kind == "decay" else None)
        if key not in self._dampings:
            if kind == "decay":
                if self.decay is None:
                    raise ValueError("damping model 'decay' needs the decay coefficients: Table2Runner(..., "
                                     "decay=decay_coefficients(fit_decay(records)))")
                one = roll_damping_for("decay", self.ship, self.rad, omega=float(self.omega[0]), speed_m_s=0.0,
                                       coefficients=self.decay, simulator=self.simulator(rung),
                                       decay_radiation=self.decay_radiation)
                self._dampings[key] = [one] * len(self.omega)
            else:
                self._dampings[key] = [roll_damping_for(kind, self.ship, self.rad, omega=float(w), speed_m_s=0.0)
                                       for w in self.omega]
        return self._dampings[key]

    def run(self, rung: str, runs: Sequence[tuple[int, ViscousRollDamping]], *,
            roll0_rad: Sequence[float] | float | None = None) -> dict[str, np.ndarray]:
        """Simulate a batch of ``(test index, damping)`` runs on a rung and analyse each.

        Hull rungs: one :meth:`HullSimulator.simulate` call for the whole batch; ``gz``: one
        :meth:`GZSimulator.simulate` call per wave with that wave's runs (its initial rolls an
        array: both branches of a wave in one call).

        Parameters
        ----------
        rung : str
        runs : sequence of (int, ViscousRollDamping)
            Test index (into :attr:`tests`) and damping of each run.
        roll0_rad : float or sequence of float, optional
            Initial roll of each run, released at rest [rad] (default: the runner's ``roll0_rad``
            for all).

        Returns
        -------
        dict
            ``time`` (n_t,) [s]; per run ``roll`` (n_runs, n_t) [rad], ``amplitude``,
            ``amplitude_std`` [rad], ``onset_time`` [s] (NaN: no growth), ``onset_found``,
            ``settled``, ``decaying`` (:func:`rollkit.analysis.branches.envelope_decaying`), ``capsized``, ``heave_amplitude`` [m], ``pitch_amplitude`` [rad].
        """
        if not runs:
            raise ValueError("Table2Runner.run: no runs given")
        sim = self.simulator(rung)
        idx = [int(i) for i, _ in runs]
        if any(not 0 <= i < len(self.waves) for i in idx):
            raise ValueError(f"Table2Runner.run: test indices must lie in 0..{len(self.waves) - 1}, got {idx}")
        r0 = np.broadcast_to(np.asarray(self.roll0_rad if roll0_rad is None else roll0_rad, float), (len(runs),))
        if not np.all(np.isfinite(r0) & (r0 != 0) & (np.abs(r0) < self.capsize_angle)):
            raise ValueError(f"Table2Runner.run: roll0_rad must be finite, non-zero and below the capsize angle "
                             f"{self.capsize_angle:.4g} rad, got {r0.tolist()}")
        kw = dict(duration_s=self.duration_s, dt_s=self.dt_s)
        if rung == "gz":
            parts: dict[int, list[int]] = {}
            for k, i in enumerate(idx):
                parts.setdefault(i, []).append(k)
            pieces = {}
            for i, ks in parts.items():
                ds = sim.simulate(self.waves[i], roll_damping=[runs[k][1] for k in ks], roll0_rad=r0[ks], **kw)
                for n, k in enumerate(ks):
                    pieces[k] = ds.isel(run=n)
            results = [pieces[k] for k in range(len(runs))]
            time = results[0]["time"].values
            roll = np.stack([np.interp(time, r["time"].values, r["roll"].values) for r in results])
            capsized = np.array([bool(r["capsized"]) for r in results])
            heave = np.array([float(r["heave_amplitude"]) for r in results])
            pitch = np.array([float(r["pitch_amplitude"]) for r in results])
        else:
            ds = sim.simulate(waves=[self.waves[i] for i in idx], roll_damping=[d for _, d in runs], roll0_rad=r0, **kw)
            time = ds["time"].values
            roll = ds["roll"].values
            capsized = ds["capsized"].values.astype(bool)
            heave, pitch = ds["heave_amplitude"].values, ds["pitch_amplitude"].values
        out = {"time": time, "roll": roll, "capsized": capsized, "heave_amplitude": np.asarray(heave, float),
               "pitch_amplitude": np.asarray(pitch, float)}
        stats = {k: np.full(len(runs), np.nan) for k in ("amplitude", "amplitude_std", "onset_time")}
        flags = {k: np.zeros(len(runs), bool) for k in ("onset_found", "settled", "decaying")}
        for k, i in enumerate(idx):
            if capsized[k]:
                flags["onset_found"][k] = True
                continue
            we = abs(self.waves[i].encounter_frequency(0.0))
            flags["decaying"][k] = envelope_decaying(time, roll[k], we)
            ss = steady_state(time, roll[k], we)
            stats["amplitude"][k], stats["amplitude_std"][k] = ss.amplitude, ss.amplitude_std
            flags["settled"][k], flags["onset_found"][k] = bool(ss.settled), bool(ss.onset_found)
            if ss.onset_found:
                stats["onset_time"][k] = ss.onset_time
        out.update(stats)
        out.update(flags)
        return out

    def _scored(self, res: Mapping[str, np.ndarray]) -> np.ndarray:
        """Steady amplitudes with a capsize scored as the capsize angle [rad]."""
        return np.where(res["capsized"], self.capsize_angle, res["amplitude"])

    def blend(self, rung: str, iterations: int = 4, *, start_rad: Sequence[float] | float | None = None,
              tol_rad: float = math.radians(0.5), index: Sequence[int] | None = None,
              roll0_rad: Sequence[float] | float | None = None) -> dict[str, np.ndarray]:
        """The paper's blending, batched over the tests: Ikeda linearised at a self-consistent amplitude.

        Per test, the root of ``g(A) = S(ν_Ikeda(A)) - A`` with ``S(ν)`` the simulated steady
        amplitude with the linear viscous damping ``ν`` (Ikeda's viscous ``ν_e`` at ``A`` and the
        test's response frequency ω_e/2), by the bracketing search of
        :func:`rollkit.damping.models.blend_damping` (``S∘ν_Ikeda`` is non-increasing, so one
        evaluation brackets the root and each further one halves the bracket), every iteration
        one batch of all tests. Reported per test: the evaluated amplitude closest to
        self-consistency (smallest ``|S - A|``) and its run.

        Parameters
        ----------
        rung : str
        iterations : int
            Most simulations per test (batches), >= 1; the search stops early once every test is
            within ``tol_rad`` of self-consistency.
        start_rad : float or sequence, optional
            First amplitude per search [rad] (default 20°).
        tol_rad : float
            ``|S - A|`` below which a test counts as converged [rad].
        index : sequence of int, optional
            The test index (into :attr:`tests`) of each search (default: every test once); a
            test may appear more than once, e.g. from two initial rolls in one batch.
        roll0_rad : float or sequence, optional
            Initial roll of each search's runs [rad] (default: the runner's ``roll0_rad``).

        Returns
        -------
        dict
            The :meth:`run` entries of the reported runs plus ``blend_amplitude`` [rad],
            ``blend_residual`` [rad], ``blend_nu`` [1/s], ``blend_converged`` and ``blend_batches``
            (the batches run).
        """
        if int(iterations) < 1:
            raise ValueError(f"blend: iterations must be >= 1, got {iterations!r}")
        ikeda_all = self.dampings("ikeda", rung)
        idx = list(range(len(ikeda_all))) if index is None else [int(i) for i in index]
        if not idx or any(not 0 <= i < len(ikeda_all) for i in idx):
            raise ValueError(f"blend: index must be test indices in 0..{len(ikeda_all) - 1}, got {idx}")
        ikeda, omega = [ikeda_all[i] for i in idx], self.omega[idx]
        r0 = np.broadcast_to(np.asarray(self.roll0_rad if roll0_rad is None else roll0_rad, float), (len(idx),))
        n = len(ikeda)
        a = np.broadcast_to(np.asarray(BLEND_START_RAD if start_rad is None else start_rad, float), (n,)).copy()
        if not np.all(np.isfinite(a) & (a >= 0)):
            raise ValueError(f"blend: start_rad must be finite amplitudes >= 0 [rad], got {a.tolist()}")
        lo, hi = np.full(n, np.nan), np.full(n, np.nan)
        best: dict[str, np.ndarray] | None = None
        best_res = np.full(n, np.inf)
        for k in range(int(iterations)):
            nu = np.array([float(d.nu_e(a[i], omega[i])) for i, d in enumerate(ikeda)])
            runs = [(idx[i], ViscousRollDamping("polynomial", d.inertia_kg_m2, float(nu[i]),
                                                label=f"blended (Ikeda viscous at {math.degrees(a[i]):.2f} deg)"))
                    for i, d in enumerate(ikeda)]
            res = self.run(rung, runs, roll0_rad=r0)
            s = self._scored(res)
            resid = s - a
            if best is None:
                best = {key: np.array(v, copy=True) for key, v in res.items()}
                best.update(blend_amplitude=a.copy(), blend_residual=resid.copy(), blend_nu=nu.copy())
                best_res = np.abs(resid)
            else:
                take = np.abs(resid) < best_res
                for key, v in res.items():
                    if key != "time":
                        best[key][take] = v[take]
                best["blend_amplitude"][take], best["blend_residual"][take] = a[take], resid[take]
                best["blend_nu"][take] = nu[take]
                best_res = np.minimum(best_res, np.abs(resid))
            if k == 0:
                lo, hi = np.minimum(a, s), np.maximum(a, s)
            else:
                up = s >= a
                lo = np.where(up, a, np.maximum(lo, s))
                hi = np.where(up, np.minimum(hi, s), a)
            a = 0.5 * (lo + hi)
            if np.all(best_res <= tol_rad):  # every test self-consistent: no further batch
                break
        best["blend_converged"] = best_res <= tol_rad
        best["blend_batches"] = np.full(n, k + 1)
        return best

    def damping_curves(self, amplitude_rad: Sequence[float], models: Sequence[str] = ("ikeda", "decay"),
                       rung: str = "6dof") -> xr.Dataset:
        """Equivalent linear viscous damping ``ν_e(A)`` of each model at each test's response frequency.

        What the simulations on ``rung`` add beyond what the rung gives by itself, per unit of
        the damping's total roll inertia (``ViscousRollDamping.nu_e`` at ω_e/2; the decay
        model's, a table at the decay frequency or Eq. 4 less strip theory's radiation part,
        see :meth:`dampings`).

        Parameters
        ----------
        amplitude_rad : sequence of float
            Amplitudes [rad].
        models : sequence of str
            ``ikeda``, ``decay`` or ``none``.

        Returns
        -------
        xarray.Dataset
            ``nu_e`` [1/s] over ``model, test, amplitude``.
        """
        amp = np.asarray(amplitude_rad, float)
        if amp.ndim != 1 or amp.size < 1 or not np.all(np.isfinite(amp) & (amp >= 0)):
            raise ValueError("damping_curves: amplitude_rad must be a 1-D sequence of finite amplitudes >= 0 [rad]")
        bad = [m for m in models if m not in ("none", "ikeda", "decay")]
        if bad:
            raise ValueError(f"damping_curves: models must be none, ikeda or decay, got {bad}")
        nu = np.array([[np.asarray(d.nu_e(amp, float(w)), float) * np.ones_like(amp)
                        for d, w in zip(self.dampings(m, rung), self.omega)] for m in models])
        ds = xr.Dataset({"nu_e": (("model", "test", "amplitude"), nu)},
                        coords={"model": list(models), "test": self.tests, "amplitude": amp})
        ds["nu_e"].attrs.update(units="1/s", long_name="equivalent linear viscous roll damping at omega_e / 2")
        ds["amplitude"].attrs.update(units="rad", long_name="roll amplitude")
        for name in ("model", "test"):
            ds[name].attrs.update(units=_VARS[name][0], long_name=_VARS[name][1])
        return ds

    # ------------------------------------------------------------------ the table
    def simulate(self, models: Sequence[str] = ("ikeda", "blended", "decay"), rung: str = "6dof", *,
                 blend_iterations: int = 4, blend_tol_rad: float = math.radians(0.5),
                 keep_traces: bool = True, large_roll0_rad: float | None = None,
                 branch_atol_rad: float = BRANCH_ATOL_RAD, branch_rtol: float = BRANCH_RTOL) -> xr.Dataset:
        """Table 2 on one rung for several damping models, against the measured amplitudes.

        The non-blended models run in one batch; ``blended`` then starts each test from the
        ``ikeda`` run's amplitude (at least 1°) when ``ikeda`` is among the models, else from
        20°, and runs ``blend_iterations`` batches (:meth:`blend`).

        With ``large_roll0_rad`` every run is made twice in the same batches, from the runner's
        small ``roll0_rad`` and from ``large_roll0_rad`` (the blending searched from each start
        separately, in one batch): the branch a small disturbance reaches and the large-amplitude
        branch (:mod:`rollkit.analysis.branches`). Both are reported, and each measurement is
        compared with the branch it can be on (:func:`rollkit.analysis.branches.compare_with_branches`):
        ``compared_branch``, ``branch_error``, ``branch_mae``. The plain fields (``amplitude``,
        ``error``, ``mae``, ...) stay those of the small start.

        Parameters
        ----------
        models : sequence of str
            From :data:`MODELS`, distinct.
        rung : {"gz", "3dof", "6dof"}
        blend_iterations : int
            Batches of the blending search.
        blend_tol_rad : float
            Self-consistency tolerance of the blending [rad].
        keep_traces : bool
            Keep the roll time traces (``roll`` over ``model, test, time``; the small start's).
        large_roll0_rad : float, optional
            Initial roll of the large-amplitude branch [rad] (e.g.
            :data:`rollkit.analysis.branches.LARGE_ROLL0_RAD`, 25°), above ``roll0_rad`` and below
            the capsize angle; None: the small start only.
        branch_atol_rad, branch_rtol : float
            The branches differ when ``|A_large - A_small| > max(atol, rtol max(A_large, A_small))``
            or only one capsized [rad], [-].

        Returns
        -------
        xarray.Dataset
            Over ``model`` and ``test``: ``amplitude``, ``amplitude_std`` [rad], ``onset_time``
            [s], ``onset_found``, ``settled``, ``capsized``, ``excited``, ``error`` [rad],
            ``heave_amplitude`` [m], ``pitch_amplitude`` [rad], ``blend_amplitude``,
            ``blend_residual`` [rad], ``blend_nu`` [1/s] (NaN but for ``blended``); per model
            ``mae`` [rad], ``n_not_excited``, ``not_excited`` (test numbers, comma separated);
            per test ``measured_amplitude`` [rad], ``lambda_over_lpp``, ``wave_height`` [m],
            ``response_frequency`` [rad/s]; ``roll`` traces if kept. ``attrs``: rung, duration,
            time step, initial roll, the decay coefficients, the damping labels, blending
            convergence. With ``large_roll0_rad`` also, over ``model`` and ``test``:
            ``amplitude_large``, ``amplitude_std_large`` [rad], ``onset_found_large``,
            ``settled_large``, ``decaying_large``, ``capsized_large`` (the large start's runs),
            ``decaying`` (the small start's), ``sustained_small``,
            ``sustained_large``, ``branches_differ``, ``compared_branch`` (``both``, ``small``
            or ``large``), ``branch_amplitude``, ``branch_error`` [rad]; per model
            ``branch_mae`` [rad]; ``attrs`` large_roll0_rad, the tolerances and the comparison rule.
        """
        models = list(models)
        if not models or len(set(models)) != len(models) or any(m not in MODELS for m in models):
            raise ValueError(f"models must be distinct names from {', '.join(MODELS)}, got {models}")
        if rung not in RUNGS:
            raise ValueError(f"rung must be one of {', '.join(RUNGS)}, got {rung!r}")
        n = len(self.waves)
        starts = [self.roll0_rad]
        if large_roll0_rad is not None:
            big = float(large_roll0_rad)
            if not (math.isfinite(big) and abs(self.roll0_rad) < big < self.capsize_angle):
                raise ValueError(f"large_roll0_rad must lie between |roll0_rad| = {abs(self.roll0_rad):.4g} rad and "
                                 f"the capsize angle {self.capsize_angle:.4g} rad, got {large_roll0_rad!r}")
            starts.append(big)
        plain = [m for m in models if m != "blended"]
        runs = [(i, self.dampings(m, rung)[i]) for _ in starts for m in plain for i in range(n)]
        r0 = [r for r in starts for _ in plain for _ in range(n)]
        per_start: list[dict[str, dict[str, np.ndarray]]] = [{} for _ in starts]
        time = None
        if runs:
            res = self.run(rung, runs, roll0_rad=r0)
            time = res["time"]
            for b in range(len(starts)):
                for j, m in enumerate(plain):
                    k0 = (b * len(plain) + j) * n
                    per_start[b][m] = {k: v[k0:k0 + n] for k, v in res.items() if k != "time"}
        per_model = per_start[0]
        blend_note = ""
        if "blended" in models:
            start = None
            if "ikeda" in per_model:
                start = np.concatenate([np.maximum(np.nan_to_num(self._scored(p["ikeda"]), nan=BLEND_START_RAD),
                                                   EXCITATION_THRESHOLD_RAD) for p in per_start])
            res = self.blend(rung, blend_iterations, start_rad=start, tol_rad=blend_tol_rad,
                             index=list(range(n)) * len(starts), roll0_rad=np.repeat(starts, n))
            blend_time = res.pop("time")
            time = blend_time if time is None else time
            batches = res.pop("blend_batches")
            for b, p in enumerate(per_start):
                p["blended"] = {k: v[b * n:(b + 1) * n] for k, v in res.items()}
            res = per_model["blended"]
            res["blend_batches"] = batches[:n]
            conv = res["blend_converged"]
            blend_note = (f"{int(conv.sum())} of {n} tests self-consistent within {math.degrees(blend_tol_rad):.2g} deg "
                          f"after {int(res.pop('blend_batches')[0])} of at most {int(blend_iterations)} batches")
        measured = self.measured["measured_amplitude"].values
        fields = ("amplitude", "amplitude_std", "onset_time", "heave_amplitude", "pitch_amplitude")
        stack = {k: np.stack([per_model[m][k] for m in models]) for k in fields}
        flags = {k: np.stack([per_model[m][k] for m in models]) for k in ("onset_found", "settled", "capsized")}
        blend = {k: np.stack([per_model[m].get(k, np.full(n, np.nan)) for m in models])
                 for k in ("blend_amplitude", "blend_residual", "blend_nu")}
        sc = score_amplitudes(stack["amplitude"], measured, capsized=flags["capsized"], onset_found=flags["onset_found"],
                              capsize_angle_rad=self.capsize_angle)
        tests = np.array(self.tests)
        not_exc = [", ".join(str(t) for t in tests[~sc["excited"][j]]) for j in range(len(models))]
        dims = ("model", "test")
        data = {**{k: (dims, v) for k, v in stack.items()}, **{k: (dims, v) for k, v in flags.items()},
                **{k: (dims, v) for k, v in blend.items()},
                "excited": (dims, sc["excited"]), "error": (dims, sc["error"]), "mae": ("model", sc["mae"]),
                "n_not_excited": ("model", sc["n_not_excited"].astype(int)), "not_excited": ("model", not_exc),
                "measured_amplitude": ("test", measured),
                "lambda_over_lpp": ("test", self.measured["lambda_over_lpp"].values),
                "wave_height": ("test", self.measured["wave_height"].values),
                "response_frequency": ("test", self.omega)}
        coords = {"model": models, "test": tests}
        if keep_traces:
            data["roll"] = (("model", "test", "time"), np.stack([per_model[m]["roll"] for m in models]))
            coords["time"] = time
        branch_attrs = {}
        if len(starts) > 1:
            large = {k: np.stack([per_start[1][m][k] for m in models])
                     for k in ("amplitude", "amplitude_std", "onset_found", "settled", "decaying", "capsized")}
            small = {"amplitude": stack["amplitude"], "decaying": np.stack([per_model[m]["decaying"] for m in models]),
                     **flags}
            cmp = compare_with_branches(small, large, measured,
                                        capsize_angle_rad=self.capsize_angle, threshold_rad=EXCITATION_THRESHOLD_RAD,
                                        atol_rad=branch_atol_rad, rtol=branch_rtol)
            data.update({f"{k}_large": (dims, v) for k, v in large.items()})
            data["decaying"] = (dims, small["decaying"])
            data.update({k: (("model",) if k == "branch_mae" else dims, v) for k, v in cmp.items()})
            branch_attrs = {"large_roll0_rad": starts[1], "branch_atol_rad": float(branch_atol_rad),
                            "branch_rtol": float(branch_rtol), "comparison_rule": COMPARISON_RULE}
        labels = {m: "; ".join(sorted({d.label for d in self.dampings(m, rung)})) for m in plain}
        if "blended" in models:
            labels["blended"] = "Ikeda's viscous damping linearised at the self-consistent amplitude (per test)"
        attrs = {"rung": rung, "duration_s": self.duration_s, "dt_s": self.dt_s, "roll0_rad": self.roll0_rad,
                 "capsize_angle_rad": self.capsize_angle, "excitation_threshold_rad": EXCITATION_THRESHOLD_RAD,
                 "ship": self.ship.name, "source": TABLE2_SOURCE,
                 "damping_labels": " | ".join(f"{m}: {v}" for m, v in labels.items()),
                 "amplitude_method": "rollkit.core.signals.steady_state over the last 30 % of each run, settled or not"}
        if self.decay is not None:
            attrs.update({f"decay_{k}": float(v) for k, v in self.decay.items() if isinstance(v, (int, float))})
            attrs["decay_radiation"] = self.decay_radiation
        attrs.update(branch_attrs)
        if blend_note:
            attrs["blend"] = blend_note
        if rung == "gz":
            attrs.update({f"gz_{k}": (int(v) if isinstance(v, bool) else v) for k, v in self.gz_options.items()})
        return _annotate(xr.Dataset(data, coords=coords, attrs=attrs))

    def scale_table(self, model: str, scales: Sequence[float], rung: str = "6dof", *,
                    reuse: xr.Dataset | None = None) -> xr.Dataset:
        """Simulated steady amplitudes with the model's viscous damping scaled, and the LOO fit on them.

        Every scale of the grid runs for all tests in one batch (:func:`scale_damping` on the
        model's dampings); the leave-one-out fit then interpolates this table
        (:func:`loo_scale_correction`) — a few simulations in total, none inside the fit.

        Parameters
        ----------
        model : {"ikeda", "decay"}
            The model corrected (``blended`` has no fixed damping to scale; ``none`` none at all).
        scales : sequence of float
            Strictly increasing factors >= 0 bracketing 1 (e.g. 5–7 values).
        rung : str
        reuse : xarray.Dataset, optional
            A :meth:`simulate` result of this runner's settings holding ``model``: its runs give
            the scale-1 column instead of simulating it again.

        Returns
        -------
        xarray.Dataset
            :func:`loo_scale_correction`'s result plus ``attrs`` model, rung, duration and the
            capsized runs' count.
        """
        if model not in ("ikeda", "decay"):
            raise ValueError(f"scale_table: model must be 'ikeda' or 'decay' (a damping with a fixed table or "
                             f"coefficients to scale), got {model!r}")
        s = np.asarray(scales, float)
        if s.ndim != 1 or s.size < 2 or not np.all(np.isfinite(s)) or np.any(s < 0) or np.any(np.diff(s) <= 0) \
                or not s[0] <= 1.0 <= s[-1]:
            raise ValueError(f"scale_table: scales must be finite, strictly increasing, >= 0 and bracket 1, "
                             f"got {np.asarray(scales).tolist()}")
        n = len(self.waves)
        amp = np.full((s.size, n), np.nan)
        use_reuse = (reuse is not None and model in reuse["model"].values.tolist()
                     and reuse.attrs.get("rung") == rung and reuse.attrs.get("duration_s") == self.duration_s
                     and reuse.attrs.get("dt_s") == self.dt_s and reuse["test"].values.tolist() == self.tests)
        if reuse is not None and not use_reuse:
            raise ValueError(f"scale_table: reuse must be a simulate() result of this runner with model {model!r} on "
                             f"rung {rung!r} (same duration, time step and tests)")
        todo = [k for k, v in enumerate(s) if not (use_reuse and v == 1.0)]
        n_capsized = 0
        if use_reuse and len(todo) < s.size:
            r = reuse.sel(model=model)
            k1 = int(np.flatnonzero(s == 1.0)[0])
            amp[k1] = np.where(r["capsized"].values, self.capsize_angle, r["amplitude"].values)
            n_capsized += int(r["capsized"].values.sum())
        base = self.dampings(model, rung)
        runs = [(i, scale_damping(base[i], s[k])) for k in todo for i in range(n)]
        if runs:
            res = self.run(rung, runs)
            sc = self._scored(res)
            n_capsized += int(res["capsized"].sum())
            for j, k in enumerate(todo):
                amp[k] = sc[j * n:(j + 1) * n]
        ds = loo_scale_correction(s, amp, self.measured["measured_amplitude"].values, tests=self.tests)
        ds.attrs.update(model=model, rung=rung, duration_s=self.duration_s, dt_s=self.dt_s, n_capsized=n_capsized,
                        scale_meaning=f"factor on the viscous roll damping of the {model!r} model (radiation unchanged)")
        return ds
