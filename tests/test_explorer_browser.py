"""The explorer of notebook 00 in a real JupyterLab, driven by headless Chromium as a user would.

Starts ``jupyter lab --no-browser`` (a token set here, 127.0.0.1 only, a free port, its own root
folder with a copy of ``notebooks/00_explore.ipynb`` whose ``ship`` parameter names this
checkout's ship file; stopped at the end), opens the notebook in Debian's ``chromium`` through
``chromedriver`` and selenium, runs all cells from JupyterLab's command, moves the wave-height
slider (its readout, typed) and the rung selector, and checks that the roll trace's image and the
printed amplitude change, that the printed amplitude is what ``rollkit simulate`` prints for the
command line the explorer shows (within 0.5 deg), and that the browser console has no error.
Skipped, saying why, when chromium, chromedriver or selenium is missing (``make browser``
installs them when it can).
"""

from __future__ import annotations

import json
import os
import re
import shlex
import signal
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

from test_reports_browser import _missing, start_chromium

REPO = Path(__file__).resolve().parent.parent
NOTEBOOK = REPO / "notebooks" / "00_explore.ipynb"
SHIP = REPO / "data" / "c11" / "ship.json"
#: the copy's parameters: a shorter run than the notebook's default, no background map (two cores)
PARAMETERS = {"ship": str(SHIP), "duration_s": 400.0, "amplitude_map": False}
TIMEOUT_S = 60

needs_browser = pytest.mark.skipif(_missing() is not None, reason=_missing() or "")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _notebook_copy(root: Path) -> Path:
    """The notebook with its parameters cell's literals replaced (what papermill would inject)."""
    import nbformat

    nb = nbformat.read(NOTEBOOK, as_version=4)
    (cell,) = [c for c in nb.cells if "parameters" in c.metadata.get("tags", [])]
    lines = []
    for line in cell.source.splitlines():
        name = line.split("=", 1)[0].strip()
        lines.append(f"{name} = {PARAMETERS[name]!r}" if name in PARAMETERS and "=" in line else line)
    assert sum(line.split("=")[0].strip() in PARAMETERS for line in lines) == len(PARAMETERS), cell.source
    cell.source = "\n".join(lines)
    out = root / "notebooks" / NOTEBOOK.name
    out.parent.mkdir(parents=True)
    nbformat.write(nb, out)
    return out


@pytest.fixture(scope="module")
def lab(tmp_path_factory, shared_cache_dir):
    """A JupyterLab server on a copy of the notebook: (url of the notebook, env, root); stopped at the end."""
    root = tmp_path_factory.mktemp("lab-root")
    home = tmp_path_factory.mktemp("lab-home")
    _notebook_copy(root)
    token = os.urandom(16).hex()
    port = _free_port()
    env = {**os.environ, "ROLLKIT_CACHE_DIR": str(shared_cache_dir), "JUPYTER_CONFIG_DIR": str(home / "config"),
           "JUPYTER_RUNTIME_DIR": str(home / "runtime"), "IPYTHONDIR": str(home / "ipython"),
           "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
    env.pop("MPLBACKEND", None)
    cmd = [sys.executable, "-m", "jupyterlab", "--no-browser", f"--IdentityProvider.token={token}",
           "--ServerApp.ip=127.0.0.1", f"--ServerApp.port={port}", "--ServerApp.port_retries=0",
           f"--ServerApp.root_dir={root}", "--LabApp.expose_app_in_browser=True",
           f"--LabApp.user_settings_dir={home / 'settings'}", f"--LabApp.workspaces_dir={home / 'workspaces'}",
           "--LabApp.news_url=None", "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
           "--ServerApp.terminals_enabled=False"] + (["--allow-root"] if os.geteuid() == 0 else [])
    settings = home / "settings" / "@jupyterlab" / "apputils-extension"
    settings.mkdir(parents=True)
    (settings / "notification.jupyterlab-settings").write_text(json.dumps({"fetchNews": "false",
                                                                            "checkForUpdates": False}))
    log = open(home / "server.log", "w")
    proc = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT, cwd=root, start_new_session=True)
    try:
        deadline = time.time() + TIMEOUT_S
        while True:
            try:
                urllib.request.urlopen(f"http://127.0.0.1:{port}/api/status?token={token}", timeout=2).read()
                break
            except OSError:
                if proc.poll() is not None or time.time() > deadline:
                    raise RuntimeError("jupyter lab did not start: " + (home / "server.log").read_text()[-2000:])
                time.sleep(0.3)
        yield {"url": f"http://127.0.0.1:{port}/lab/tree/notebooks/{NOTEBOOK.name}?token={token}", "env": env,
               "root": root}
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGTERM)   # the server and its kernel (their own session)
            try:
                proc.wait(20)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait(10)
        log.close()


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    driver = start_chromium(tmp_path_factory.mktemp("chromium-profile"), {"browser": "ALL"}, TIMEOUT_S)
    yield driver
    driver.quit()


def _text(driver, css: str) -> str:
    els = driver.find_elements("css selector", css)
    return els[0].text if els else ""


def _image(driver, css: str) -> str:
    """The ``src`` of the Image widget with that class (a new blob URL for each new PNG)."""
    els = driver.find_elements("css selector", f"img{css}, {css} img")
    return els[0].get_attribute("src") if els else ""


def _until(driver, what, timeout: float = TIMEOUT_S, message: str = ""):
    from selenium.webdriver.support.ui import WebDriverWait

    return WebDriverWait(driver, timeout, poll_frequency=0.2).until(lambda d: what(d), message)


def _degrees(text: str) -> float:
    m = re.search(r"steady amplitude (-?\d+\.\d+) deg", text)
    assert m, f"no steady amplitude in {text!r}"
    return float(m.group(1))


def _kernel_redraw_s(driver) -> float:
    """The redraw time the explorer's status line reports (kernel side, from the change to the trace shown)."""
    status = _text(driver, ".rollkit-status")
    m = re.search(r"redrew the trace in (\d+\.\d+) s", status)
    assert m, status
    return float(m.group(1))


def _cli_amplitude(command: str, env: dict, cwd: Path) -> float:
    argv = shlex.split(command.splitlines()[0])
    assert argv[:2] == ["rollkit", "simulate"] and not command.splitlines()[1:], command
    done = subprocess.run([sys.executable, "-m", "rollkit", *argv[1:], "--json", "--quiet"], capture_output=True,
                          text=True, timeout=120, env=env, cwd=cwd)
    assert done.returncode == 0, done.stderr
    return float(json.loads(done.stdout)["steady_amplitude_deg"])


@pytest.mark.slow
@pytest.mark.notebook
@needs_browser
def test_explorer_live_in_jupyterlab(lab, browser) -> None:
    from selenium.webdriver.common.keys import Keys
    from selenium.webdriver.support.ui import Select

    driver = browser
    driver.get(lab["url"])
    _until(driver, lambda d: d.execute_script(
        "const a = window.jupyterapp; if (!a) return false; const w = a.shell.currentWidget;"
        " return !!(w && w.sessionContext && w.sessionContext.session && w.sessionContext.session.kernel"
        " && w.sessionContext.session.kernel.status === 'idle')"), message="notebook and kernel not ready")
    driver.execute_script("window.jupyterapp.commands.execute('notebook:run-all-cells')")
    _until(driver, lambda d: "steady amplitude" in _text(d, ".rollkit-amplitude")
           and _image(d, ".rollkit-trace").startswith("blob:"), message="the explorer did not draw")
    # a user reads the panels first: the Floquet chart comes after the trace, in the background
    _until(driver, lambda d: _image(d, ".rollkit-floquet").startswith("blob:"), message="no Floquet panel")
    first_text, first_src = _text(driver, ".rollkit-amplitude"), _image(driver, ".rollkit-trace")
    command = driver.find_element("css selector", ".rollkit-command textarea").get_attribute("value")
    assert "--wave-height-m 6 " in command and "--rung gz " in command, command
    # the wave-height slider: type 4 into its readout, as a user edits the number
    readout = driver.find_element("css selector", ".rollkit-height .widget-readout")
    readout.click()
    readout.send_keys(Keys.CONTROL, "a")
    readout.send_keys("4", Keys.ENTER)
    _until(driver, lambda d: "--wave-height-m 4 " in d.find_element(
        "css selector", ".rollkit-command textarea").get_attribute("value")
        and _text(d, ".rollkit-amplitude") != first_text, message="no redraw after the slider moved")
    assert _image(driver, ".rollkit-trace") != first_src, "the roll trace's figure did not change"
    kernel_s = [_kernel_redraw_s(driver)]
    # a second move (4.5 m) and back (4 m): the redraw times of a user moving on
    for height in ("4.5", "4"):
        previous = _text(driver, ".rollkit-amplitude")
        readout.click()
        readout.send_keys(Keys.CONTROL, "a")
        readout.send_keys(height, Keys.ENTER)
        _until(driver, lambda d: f"--wave-height-m {height} " in d.find_element(
            "css selector", ".rollkit-command textarea").get_attribute("value")
            and _text(d, ".rollkit-amplitude") != previous, message=f"no redraw at {height} m")
        kernel_s.append(_kernel_redraw_s(driver))
    gz_text = _text(driver, ".rollkit-amplitude")
    # the redraw times are printed, not asserted (the 0.5 s target is benchmarks/bench_explorer.py's)
    gz_command = driver.find_element("css selector", ".rollkit-command textarea").get_attribute("value")
    gz_cli = _cli_amplitude(gz_command, lab["env"], lab["root"] / "notebooks")
    assert abs(_degrees(gz_text) - gz_cli) <= 0.5, (gz_text, gz_cli)
    # the rung selector: 3dof (a progress bar, then heave and pitch in the readout)
    before = _image(driver, ".rollkit-trace")
    Select(driver.find_element("css selector", ".rollkit-rung select")).select_by_visible_text("3dof")
    _until(driver, lambda d: "heave" in _text(d, ".rollkit-amplitude") and _image(d, ".rollkit-trace") != before,
           timeout=90, message="no 3dof run")
    hull_text = _text(driver, ".rollkit-amplitude")
    hull_command = driver.find_element("css selector", ".rollkit-command textarea").get_attribute("value")
    assert "--rung 3dof " in hull_command
    hull_cli = _cli_amplitude(hull_command, lab["env"], lab["root"] / "notebooks")
    assert abs(_degrees(hull_text) - hull_cli) <= 0.5, (hull_text, hull_cli)
    errors = [e["message"] for e in driver.get_log("browser") if e["level"] == "SEVERE"]
    assert not errors, f"console errors: {errors}"
    print(f"browser test: the explorer reported redraws of {', '.join(f'{k:.2f}' for k in kernel_s)} s; gz "
          f"{_degrees(gz_text):.2f} vs CLI {gz_cli:.2f} deg; 3dof {_degrees(hull_text):.2f} vs CLI {hull_cli:.2f} deg")
