"""The reports in a real headless browser: every image loads, no console errors, nothing remote.

Builds ``index.html`` and the report of notebook 01 (its smoke parameters) with
``scripts/build_reports.py`` into a temporary folder and opens both in Debian's ``chromium``
driven by ``chromedriver`` through selenium. Skipped, saying why, when chromium, chromedriver or
selenium is missing (``.ci/run`` installs chromium and chromium-driver when the machine allows).
"""

from __future__ import annotations

import importlib.util
import os
import shutil
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
NOTEBOOK = REPO / "notebooks" / "01_decay_tests.ipynb"
# the cheapest notebook, with the smoke parameters of tests/test_notebooks.py
PARAMETERS = {"records_0kn": ["../data/c11/decay/c11_0kn_run1.csv", "../data/c11/decay/c11_0kn_run3.csv"]}
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
CHROMEDRIVER = shutil.which("chromedriver") or "/usr/bin/chromedriver"
# a closed network otherwise floods the log with errors of Google's background services
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--disable-dev-shm-usage", "--window-size=1280,900"]


def _load_build_reports():
    spec = importlib.util.spec_from_file_location("build_reports", REPO / "scripts" / "build_reports.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules.setdefault(spec.name, module)
    spec.loader.exec_module(module)
    return module


build_reports = _load_build_reports()


def _missing() -> str | None:
    """Why the browser checks cannot run here, or None."""
    for what, path in (("chromium", CHROMIUM), ("chromedriver", CHROMEDRIVER)):
        if not os.access(path, os.X_OK):
            return (f"{what} not found ({path}): install Debian's chromium and chromium-driver "
                    "(`apt-get install chromium chromium-driver`; .ci/run does so as root)")
    if importlib.util.find_spec("selenium") is None:
        return "selenium not installed (it is in rollkit[dev]: pip install -e '.[dev]')"
    return None


needs_browser = pytest.mark.skipif(_missing() is not None, reason=_missing() or "")


def start_chromium(profile_dir, logging_prefs: dict, page_load_timeout_s: float):
    """Headless Debian chromium through chromedriver (selenium), a fresh profile, the given logs kept."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    os.environ.setdefault("SE_OFFLINE", "true")  # selenium-manager must not try to download anything
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in FLAGS:
        options.add_argument(flag)
    options.add_argument(f"--user-data-dir={profile_dir}")
    options.set_capability("goog:loggingPrefs", logging_prefs)
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    driver.set_page_load_timeout(page_load_timeout_s)
    return driver


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    driver = start_chromium(tmp_path_factory.mktemp("chromium-profile"), {"browser": "ALL", "performance": "ALL"}, 60)
    yield driver
    driver.quit()


def _open(driver, url: str) -> dict:
    """Load ``url``; return its images, console errors and the URLs of every request it made."""
    import json

    from selenium.webdriver.support.ui import WebDriverWait

    driver.get_log("browser"), driver.get_log("performance")  # drop what earlier pages logged
    driver.get(url)
    WebDriverWait(driver, 60).until(lambda d: d.execute_script(
        "return document.readyState === 'complete' && Array.from(document.images).every(i => i.complete)"))
    images = driver.execute_script(
        "return Array.from(document.images).map(i => ({src: i.currentSrc.slice(0, 40), complete: i.complete,"
        " width: i.naturalWidth, height: i.naturalHeight}))")
    errors = [e["message"] for e in driver.get_log("browser") if e["level"] == "SEVERE"]
    requests = []
    for entry in driver.get_log("performance"):
        message = json.loads(entry["message"])["message"]
        if message["method"] == "Network.requestWillBeSent":
            requests.append(message["params"]["request"]["url"])
    return {"images": images, "errors": errors, "requests": requests}


def _assert_clean(page: dict, name: str) -> None:
    broken = [i for i in page["images"] if not (i["complete"] and i["width"] > 0 and i["height"] > 0)]
    assert not broken, f"{name}: images that did not load: {broken}"
    assert not page["errors"], f"{name}: console errors: {page['errors']}"
    remote = [u for u in page["requests"] if not u.startswith(("file:", "data:"))]
    assert not remote, f"{name}: requests leaving the page's folder: {remote}"


@pytest.fixture(scope="module")
def built(tmp_path_factory) -> Path:
    reports = tmp_path_factory.mktemp("site") / "reports"
    build_reports.build_reports([NOTEBOOK], PARAMETERS, reports_dir=reports, timeout=600)
    return reports


@needs_browser
def test_the_harness_sees_broken_images_and_console_errors(browser, tmp_path) -> None:
    """The checks below fail on a page with a missing image and a console error."""
    (tmp_path / "bad.html").write_text(
        '<!DOCTYPE html><html><head><meta charset="utf-8"><title>bad</title></head><body>'
        '<img src="missing.png" alt="x"><script>console.error("deliberate")</script></body></html>',
        encoding="utf-8")
    page = _open(browser, (tmp_path / "bad.html").as_uri())
    assert [i["width"] for i in page["images"]] == [0]
    assert any("deliberate" in e for e in page["errors"]), page["errors"]
    with pytest.raises(AssertionError):
        _assert_clean(page, "bad.html")


@pytest.mark.slow
@pytest.mark.notebook
@needs_browser
def test_index_and_report_render_offline(browser, built: Path) -> None:
    index = _open(browser, (built / "index.html").as_uri())
    _assert_clean(index, "index.html")
    assert len(index["images"]) == 1 and index["images"][0]["src"].startswith("data:image/png")
    text = browser.find_element("tag name", "body").text
    import rollkit

    for phrase in ("Reconstructed", "Synthetic", "Table 2", "KVLCC2", f"rollkit {rollkit.__version__}",
                   "commit", "causal filter delay [s]", "jupyter lab"):
        assert phrase in text, f"index.html does not say {phrase!r}"

    browser.find_element("css selector", 'a[href="01_decay_tests.html"]').click()
    assert browser.current_url.endswith("/01_decay_tests.html")
    report = _open(browser, browser.current_url)
    _assert_clean(report, "01_decay_tests.html")
    assert len(report["images"]) >= 5, f"only {len(report['images'])} figures in the report"
    note = browser.find_element("css selector", ".rollkit-static-note").text
    assert "JupyterLab" in note and "interactive = True" in note, note


def test_report_html_embeds_nothing_from_a_cdn() -> None:
    """Widget state and views, MathJax, require.js: none of it may pull a script from a CDN."""
    import nbformat

    nb = nbformat.v4.new_notebook(
        cells=[nbformat.v4.new_markdown_cell("# 99 — Widgets\n\nA slider."),
               nbformat.v4.new_code_cell("slider", outputs=[nbformat.v4.new_output(
                   "display_data", data={"text/plain": "IntSlider(value=3)",
                                         build_reports.WIDGET_MIME: {"model_id": "abc", "version_major": 2}})])],
        metadata={"kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"},
                  "widgets": {"application/vnd.jupyter.widget-state+json": {"state": {}, "version_major": 2}}})
    page = build_reports.render_report(nb, "99 — Widgets", REPO, "99_widgets.ipynb", has_interactive=True)
    assert build_reports.external_resources(page) == []
    for needle in ("unpkg", "require.min.js", "mathjax", "widget-state+json", "html-manager"):
        assert needle not in page.lower(), needle
    assert "IntSlider(value=3)" in page  # the static text of the widget stays
    assert "JupyterLab" in page and "interactive = True" in page
    # and the detector itself finds a CDN script when there is one
    assert build_reports.external_resources('<script src="https://cdn.example/x.js"></script>')
