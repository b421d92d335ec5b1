"""The diagnosis loop against effects hidden by the virtual tank.

Every case is drawn by ``rollkit.lab.draw_wave_case`` from a seed the diagnosis never sees;
the hidden effect and its magnitude are used only to score. The suite runs one case per
effect (and two nulls); ``scripts/hidden_effect_study.py`` runs the 100-case confusion matrix.

Stated tolerances of the magnitudes: h factor ±0.05, Δk3 ±0.1 1/rad², sensor delay ±0.3 s,
static heel ±0.15°, damping beyond the decay range: the relative change of ν_e at the
largest measured amplitude within ±0.12 (the extension's form, a rescaled growth of the
decay fit, is not the lab's), damping structure: the amplitude where the model file's
damping is right within ±0.03 rad.
"""

from __future__ import annotations

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from rollkit import lab

from rollkit.analysis import diagnose

from rollkit.core import io

TOLERANCE = {"gm_modulation": 0.05, "restoring_nonlinearity": 0.1, "sensor_delay": 0.3,
             "static_offset": math.radians(0.15), "damping_large_amplitude": 0.12, "damping_structure": 0.03}

#: Run length of the hidden-effect cases [s] (the lab's default is 3000 s; half of it keeps every
#: case settled and the suite's time down).
CASE_DURATION_S = 1500.0
#: (seed, effect): seeds outside the study's 0..99, effects forced (the draw is the same otherwise)
CASES = [(501, "none"), (502, "none"), (503, "damping_large_amplitude"), (504, "restoring_nonlinearity"),
         (505, "gm_modulation"), (506, "damping_structure"), (507, "static_offset"), (508, "sensor_delay")]


@pytest.fixture(scope="module")
def results():
    out = {}
    for seed, effect in CASES:
        case = lab.draw_wave_case(seed, effect=effect, duration_s=CASE_DURATION_S)
        d = diagnose.diagnose(diagnose.ModelSpec.from_dict(case.model), case.decay_records(), case.runs())
        out[(seed, effect)] = (case, d, d.to_dict())
    return out


def _found_magnitude(case, d, out) -> float:
    finding = next(f for f in out["findings"] if f["effect"] == out["cause"])
    return float(finding["magnitude"])


def _hidden_magnitude(case, d) -> float:
    if case.effect == "damping_large_amplitude":
        # the finding is the relative change of nu_e at the largest measured amplitude (the lab
        # states its own at a design amplitude the runs may not reach): compare there
        a_top = max(r.amplitude for r in d.runs)
        return float(case.truth.nu_e_total(a_top) / case.truth.nu_e(a_top) - 1.0)
    return float(case.magnitude)


@pytest.mark.parametrize("seed,effect", CASES, ids=[f"{e}-{s}" for s, e in CASES])
def test_hidden_effect_is_named_measured_and_fixed(results, seed, effect):
    case, d, out = results[(seed, effect)]
    assert out["cause"] == effect, f"hidden {effect}, named {out['cause']}: {out['hypotheses']}"
    if effect == "none":
        assert out["findings"] == []
        assert out["gain"]["ratio"] == pytest.approx(1.0)
        return
    assert _found_magnitude(case, d, out) == pytest.approx(_hidden_magnitude(case, d), abs=TOLERANCE[effect])
    gain = out["gain"]
    if effect in ("sensor_delay", "static_offset"):
        # neither changes the steady amplitude (both errors are at the noise level, so their
        # ratio means nothing): the gain is in the phase, resp. the mean roll
        assert gain[{"sensor_delay": "phase_ratio", "static_offset": "mean_ratio"}[effect]] > 3.0
        assert gain["extended_rms_deg"] < gain["baseline_rms_deg"] + 0.1
    else:
        assert gain["ratio"] > 1.5
        assert gain["extended_rms_deg"] < gain["baseline_rms_deg"]
    # runs both models predict steady (a capsized or unsettled prediction has no steady trace)
    trace = [(b["trace_error_deg"], e["trace_error_deg"]) for b, e in zip(out["baseline"]["runs"], out["extended"]["runs"])
             if b["trace_error_deg"] is not None and e["trace_error_deg"] is not None]
    assert trace
    assert np.mean([e for _, e in trace]) < np.mean([b for b, _ in trace])


def test_harmonic_trace_error():
    # identical responses, and the same response one encounter period later (sign flipped)
    assert diagnose.harmonic_trace_error(0.5, 0.3, 0.5, 0.3) == pytest.approx(0.0, abs=1e-12)
    assert diagnose.harmonic_trace_error(0.5, 0.3, 0.5, 0.3 + math.pi) == pytest.approx(0.0, abs=1e-9)
    # amplitude only: RMS of (A_m - A_p) cos over a cycle; quadrature: sampled traces
    theta = np.linspace(0.0, 2 * np.pi, 20001)
    for a_m, p_m, a_p, p_p in ((0.5, 0.2, 0.4, 0.2), (0.5, 0.2, 0.45, 0.9), (0.3, 1.0, 0.6, 2.5)):
        rms = np.sqrt(np.trapezoid((a_m * np.cos(theta - p_m) - a_p * np.cos(theta - p_p)) ** 2, theta) / (2 * np.pi))
        best = min(rms, np.sqrt(np.trapezoid((a_m * np.cos(theta - p_m) + a_p * np.cos(theta - p_p)) ** 2, theta)
                                / (2 * np.pi)))
        assert diagnose.harmonic_trace_error(a_m, p_m, a_p, p_p) == pytest.approx(best, rel=1e-6)


def test_leave_one_out_is_honest(results):
    # the extension's parameter for each run is fitted without that run
    case, d, out = results[(504, "restoring_nonlinearity")]
    h = next(h for h in d.hypotheses if h.effect == "restoring_nonlinearity")
    assert h.loo.shape == (len(d.runs),)
    assert np.all(np.abs(h.loo - h.best) < 0.2) and np.any(h.loo != h.best)
    assert out["extended"]["validation"] == "leave-one-out"


def test_output_layout(results):
    case, d, out = results[(503, "damping_large_amplitude")]
    assert set(out) >= {"baseline", "findings", "cause", "extended", "gain"}
    assert len(out["baseline"]["runs"]) == len(case.runs())
    curve = np.array(out["extended"]["damping_curve"])
    a_max = max(r["measured_amplitude_deg"] for r in out["baseline"]["runs"])
    assert curve[0, 0] == 0.0 and curve[-1, 0] == pytest.approx(1.2 * math.radians(a_max))
    assert np.all(np.diff(curve[:, 1]) >= -1e-12)  # sane: the extended damping does not fall with amplitude
    backbone = np.array(out["extended"]["backbone_curve"])
    assert backbone[0, 1] == pytest.approx(d.baseline.omega0)
    assert out["gain"]["ratio"] == pytest.approx(out["gain"]["baseline_rms_deg"] / out["gain"]["extended_rms_deg"])


def test_cli_diagnose_and_simulate(tmp_path, results):
    case, d, out = results[(505, "gm_modulation")]
    files = lab.write_wave_case(case, tmp_path)
    decay = sorted(str(p) for p in tmp_path.glob("decay_run*.csv"))
    runs = sorted(str(p) for p in tmp_path.glob("run*.csv"))
    proc = subprocess.run([sys.executable, "-m", "rollkit", "diagnose", "--model", str(tmp_path / "model.json"),
                           "--decay", *decay, "--runs", *runs, "--json"], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    cli = json.loads(proc.stdout)
    assert cli["cause"] == "gm_modulation"
    assert cli["gain"]["ratio"] > 1.5
    sim = subprocess.run([sys.executable, "-m", "rollkit", "simulate", "--model", str(tmp_path / "model.json"),
                          "--decay", *decay, "--wave-amplitude-m", str(case.wave_amplitudes_m[-1]),
                          "--encounter-period-s", str(case.encounter_periods_s[-1]), "--duration-s", "2000",
                          "--json"], capture_output=True, text=True, timeout=120)
    assert sim.returncode == 0, sim.stderr
    res = json.loads(sim.stdout)
    assert set(res) >= {"steady_amplitude_deg", "phase_deg", "onset_time_s", "capsized", "settled", "capsize_time_s"}
    assert res["capsized"] is False and res["capsize_time_s"] is None and res["settled"] is True
    assert 0.0 <= res["phase_deg"] < 180.0 and res["steady_amplitude_deg"] > 0.0
    assert files  # write_wave_case reports what it wrote


def test_bad_input_is_rejected_clearly(tmp_path):
    case = lab.draw_wave_case(509, effect="none")
    lab.write_wave_case(case, tmp_path)
    decay = [str(p) for p in sorted(tmp_path.glob("decay_run*.csv"))]
    runs = [str(p) for p in sorted(tmp_path.glob("run*.csv"))]

    def run(*args):
        return subprocess.run([sys.executable, "-m", "rollkit", *args], capture_output=True, text=True, timeout=120)

    # a run without a wave column
    ds = io.read_record(runs[0])
    io.write_csv(ds.drop_vars("wave"), tmp_path / "nowave.csv")
    p = run("diagnose", "--model", str(tmp_path / "model.json"), "--decay", *decay, "--runs", str(tmp_path / "nowave.csv"), runs[1])
    assert p.returncode == 2 and "wave" in p.stderr and "nowave.csv" in p.stderr and len(p.stderr.strip().splitlines()) == 1
    # a model file missing a field
    model = json.loads((tmp_path / "model.json").read_text())
    del model["h_per_m"]
    (tmp_path / "bad.json").write_text(json.dumps(model))
    p = run("diagnose", "--model", str(tmp_path / "bad.json"), "--decay", *decay, "--runs", *runs)
    assert p.returncode == 2 and "h_per_m" in p.stderr and "bad.json" in p.stderr
    # records of different ships
    other = io.read_record(runs[1])
    other.attrs["ship"] = "another ship"
    mine = io.read_record(runs[0])
    mine.attrs["ship"] = "C11"
    io.write_csv(other, tmp_path / "other.csv")
    io.write_csv(mine, tmp_path / "mine.csv")
    p = run("diagnose", "--model", str(tmp_path / "model.json"), "--decay", *decay,
            "--runs", str(tmp_path / "mine.csv"), str(tmp_path / "other.csv"))
    assert p.returncode == 2 and "ship" in p.stderr and len(p.stderr.strip().splitlines()) == 1


# -- the model file, settled and capsized predictions ---------------------------------------------

GOOD_MODEL = {"kind": "mathieu", "omega0": 0.2758, "h_per_m": 0.28, "k3": -0.15, "damping": "decay"}


@pytest.mark.parametrize("change, fragments", [
    ({"omega_0": 0.3}, ["'omega_0'", "allowed", "omega0"]),
    ({"damping": {"nu": 0.01, "gama": 0.1}}, ["damping.gama", "alpha", "beta"]),
    ({"damping": {"nu": -0.01}}, ["damping.nu", "-0.01", ">= 0"]),
    ({"damping": {"nu": 0.01, "beta": -2}}, ["damping.beta", "-2", ">= 0"]),
    ({"damping": {"nu": 0.5}}, ["damping.nu", "omega0"]),
    ({"omega0": -1.0}, ["omega0", "-1"]),
    ({"k3": 1e3}, ["k3", "1000"]),
])
def test_model_file_rejects_unknown_keys_and_implausible_values(tmp_path, change, fragments):
    path = tmp_path / "m.json"
    path.write_text(json.dumps({**GOOD_MODEL, **change}))
    with pytest.raises(diagnose.ModelFileError) as exc:
        diagnose.ModelSpec.read(path)
    msg = str(exc.value)
    assert msg.startswith(f"{path}: ") and "\n" not in msg
    for fragment in fragments:
        assert fragment in msg, (fragment, msg)


def test_model_file_binary_and_directory_are_named(tmp_path):
    path = tmp_path / "m.json"
    path.write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe\x00")
    with pytest.raises(diagnose.ModelFileError, match="not a text file") as exc:
        diagnose.ModelSpec.read(path)
    assert str(path) in str(exc.value) and "codec" not in str(exc.value)
    with pytest.raises(diagnose.ModelFileError, match="directory") as exc:
        diagnose.ModelSpec.read(tmp_path)
    assert str(tmp_path) in str(exc.value)


def test_the_shipped_sample_model_is_valid():
    spec = diagnose.ModelSpec.read(Path(__file__).resolve().parents[1] / "data" / "c11" / "mathieu_model.json")
    assert spec.omega0 is None and spec.damping == "decay"
    assert spec.h_per_m == lab.C11_H_PER_M


def _obs(zeta_a: float, te: float, duration: float) -> diagnose.RunObservation:
    return diagnose.RunObservation(file="r.csv", zeta_a=zeta_a, omega_e=2 * math.pi / te, duration=duration,
                                   amplitude=0.3, amplitude_std=0.01, phase=0.5, phase_std=0.05, mean=0.0,
                                   mean_std=0.01, onset_time=100.0, growth_rate=0.01)


def test_predict_keeps_the_simulators_settled_and_capsized_flags():
    from rollkit.damping.models import PolynomialDamping
    from rollkit.dynamics.mathieu import MathieuModel

    w0 = 0.28
    te = math.pi / w0  # principal resonance
    model = MathieuModel(omega0=w0, h_per_m=0.1, k3=0.5, damping=PolynomialDamping(0.002))
    # 12 encounter periods: the roll is still growing from ROLL0; 3000 s: it has settled
    short = diagnose.predict(model, [_obs(2.0, te, 12 * te)])
    long = diagnose.predict(model, [_obs(2.0, te, 3000.0)])
    assert not short.settled[0] and not short.steady()[0]
    assert long.settled[0] and long.steady()[0]
    # softening that vanishes at 1/sqrt(5) rad with a GM modulation of 1.2: capsizes
    capsizing = MathieuModel(omega0=w0, h_per_m=0.3, k3=-5.0, damping=PolynomialDamping(0.002))
    cap = diagnose.predict(capsizing, [_obs(4.0, te, 1500.0)])
    assert cap.capsized[0] and not cap.settled[0] and not cap.onset_found[0]
    assert 0.0 < cap.capsize_time[0] < 1500.0


def test_capsized_baseline_is_reported_as_capsized():
    from rollkit.cli import commands as cli

    case = lab.c11_wave_case(effect="none", seed=7)
    # the restoring vanishes at 1/sqrt(3) rad = 33 deg, below most of the runs' 34-47 deg, and
    # h zeta_a reaches 1.1: a baseline that capsizes in the larger waves
    spec = diagnose.ModelSpec.from_dict({**case.model, "k3": -3.0})
    out = diagnose.diagnose(spec, case.decay_records(), case.runs()).to_dict()
    runs = out["baseline"]["runs"]
    capsized = [r for r in runs if r["predicted_capsized"]]
    assert capsized and out["baseline"]["n_capsized"] == len(capsized) < len(runs)
    for r in capsized:
        assert r["predicted_amplitude_deg"] is None and r["predicted_phase_deg"] is None
        assert r["predicted_onset_s"] is None and r["trace_error_deg"] is None
        assert 0.0 < r["predicted_capsize_time_s"] < case.duration_s
        line = cli._diagnose_run_line(r)
        assert "predicted capsized at t = " in line and not re.search(r"predicted \d", line)
    for r in runs:
        if not r["predicted_capsized"] and not r["predicted_settled"]:
            assert r["predicted_amplitude_deg"] is None and "not settled" in cli._diagnose_run_line(r)


def test_h_per_m_beyond_a_ships_gm_modulation_is_rejected():
    case = lab.draw_wave_case(505, effect="gm_modulation")
    spec = diagnose.ModelSpec.from_dict({**case.model, "h_per_m": 1e6}, source="m.json")
    with pytest.raises(diagnose.ModelFileError) as exc:
        diagnose.diagnose(spec, case.decay_records(), case.runs())
    assert "m.json" in str(exc.value) and "h_per_m" in str(exc.value) and "h*zeta_a" in str(exc.value)
