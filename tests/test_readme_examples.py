"""The README's command-line examples run as pasted, on the files of a fresh clone.

Every command line of the README's "Command line" section is extracted and checked for
placeholders (``RECORD...``, ``D1.csv``, ``[--json]``); the commands then run through a shell
(globs expanded as a user's shell would) in a temporary working directory holding a link to
the repository's ``data/``, so that what they write (``work/...``) lands there and never in the
repository. ``rollkit`` is the installed command's module (``python -m rollkit``) and
``.venv/bin/python`` the running interpreter.
"""

from __future__ import annotations

import json
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
README = REPO / "README.md"
#: Commands that need the virtual-tank case written first (slow: ~0.5 min on 2 cores).
WAVE_CASE = "work/c11_wave_case"


def _cli_section() -> str:
    text = README.read_text(encoding="utf-8")
    start = text.index("## Command line")
    end = text.index("\n## ", start + 1)
    return text[start:end]


def readme_commands() -> list[str]:
    """The command lines of the section's ``sh`` blocks (continuations joined, comments cut)."""
    commands = []
    for block in re.findall(r"```sh\n(.*?)```", _cli_section(), flags=re.S):
        for line in block.replace("\\\n", " ").splitlines():
            line = re.sub(r"\s+#.*$", "", line).strip()
            if line.startswith(("rollkit ", ".venv/bin/python ")):
                commands.append(" ".join(line.split()))
    return commands


COMMANDS = readme_commands()
CHEAP = [c for c in COMMANDS if WAVE_CASE not in c and "write_wave_case" not in c]
WAVE = [c for c in COMMANDS if c not in CHEAP]


def _shell(command: str) -> str:
    py = shlex.quote(sys.executable)
    if command.startswith("rollkit "):
        return f"{py} -m rollkit {command[len('rollkit '):]}"
    return py + command[len(".venv/bin/python"):]


@pytest.fixture(scope="module")
def workdir(tmp_path_factory, shared_cache_dir) -> Path:
    d = tmp_path_factory.mktemp("readme")
    (d / "data").symlink_to(REPO / "data", target_is_directory=True)
    (d / ".cache").symlink_to(shared_cache_dir, target_is_directory=True)   # the run's shared strip cache
    return d


def _run(command: str, cwd: Path) -> subprocess.CompletedProcess:
    # the strip-theory cache of the hull commands goes to the test's folder, not the user's ~/.cache
    env = dict(os.environ, ROLLKIT_CACHE_DIR=str(cwd / ".cache"))
    return subprocess.run(_shell(command), shell=True, cwd=cwd, capture_output=True, text=True, timeout=600, env=env)


def _check_output(command: str, proc: subprocess.CompletedProcess) -> None:
    assert proc.returncode == 0, (command, proc.stderr[-2000:])
    assert "Traceback" not in proc.stderr
    assert all(ln.startswith("rollkit: warning: ") for ln in proc.stderr.splitlines()), proc.stderr
    out = proc.stdout
    if "write_wave_case" in command:
        return
    assert out.strip(), command
    if " --json" in command:
        result = json.loads(out)
        assert isinstance(result, dict) and result
        if command.startswith("rollkit decay fit"):
            assert 0.2 < result["omega0"] < 0.35  # the C11's T44 = 22.78 s is 0.276 rad/s
        if command.startswith("rollkit simulate") and " --sea " in command:   # an irregular sea: statistics
            assert result["capsized"] in (True, False)
            assert 0.0 < result["roll_std_deg"] <= result["max_roll_deg"] < 90.0
            assert 0.9 * result["sea"]["hs_m"] < result["sea"]["hs_realised_m"] < 1.1 * result["sea"]["hs_m"]
        elif command.startswith("rollkit simulate"):
            assert result["capsized"] in (True, False)
            assert result["steady_amplitude_deg"] is None or 0.0 <= result["steady_amplitude_deg"] < 90.0
        if command.startswith("rollkit diagnose"):
            assert len(result["baseline"]["runs"]) == 8 and result["cause"]
        return
    expected = {"rollkit --version": r"^rollkit \d+\.\d+\.\d+", "rollkit decay fit": r"omega0 = 0\.2",
                "rollkit sea-state": r"beyond 25 deg: .* per hour",
                "rollkit simulate": r"steady amplitude|capsized at t = |not settled|no parametric roll",
                "rollkit diagnose": r"cause: ", "rollkit hydrostatics": r"GM \d", "rollkit strip": r"A Roll-Roll",
                "rollkit ikeda": r"B44_hat"}
    pattern = next(v for k, v in expected.items() if command.startswith(k))
    assert re.search(pattern, out, flags=re.M), (command, out[:1000])


def test_the_section_has_runnable_commands_only():
    assert len(COMMANDS) >= 10 and WAVE and CHEAP
    for command in COMMANDS:
        assert "..." not in command and "RECORD" not in command, command
        assert not re.search(r"\[[-\w]", command), command  # no [--optional] notation
        assert not re.search(r"\b[DR]\d+\.csv\b", command), command
        assert all("/" in m for m in re.findall(r"--model\s+(\S+\.json)", command)), command  # a real file
        for path in re.findall(r"\bdata/\S+", command):
            assert list(REPO.glob(path)), (command, path)  # the files exist in the clone
        outputs = re.findall(r"--out\s+(\S+)", command)
        assert all(p.startswith("work/") for p in outputs), command


def test_work_folder_is_git_ignored():
    lines = (REPO / ".gitignore").read_text().splitlines()
    assert "/work/" in lines
    from rollkit.lab import waves

    assert waves.WAVE_CASE_DIR == WAVE_CASE


@pytest.mark.parametrize("command", CHEAP)
def test_cheap_example_runs(command, workdir):
    _check_output(command, _run(command, workdir))
    if "--out " in command:
        out = workdir / re.search(r"--out\s+(\S+)", command).group(1)
        assert out.is_file() and out.stat().st_size > 0


@pytest.mark.slow
def test_wave_case_examples_run(workdir):
    for command in WAVE:  # in README order: the case is written first
        _check_output(command, _run(command, workdir))
    case = workdir / WAVE_CASE
    assert sorted(p.name for p in case.glob("run?.csv")) == [f"run{i}.csv" for i in range(1, 9)]
    assert (case / "model.json").is_file() and len(list(case.glob("decay_run*.csv"))) == 3
