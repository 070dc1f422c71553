"""Real-browser test: headless Debian chromium opens the viewer, sees the scene, scrubs time."""

from __future__ import annotations

import io
import os
import re
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from test_viewer_fixtures import reference_log

from specta_mj.rollout_log import save_rollout_log
from specta_mj.viewer.browser import CHROMIUM, click_slider, launch

SPECTA_MAIN = "import sys; from specta_mj.cli import main; sys.exit(main(sys.argv[1:]))"
"""The ``specta`` console script, run by the test's own interpreter."""

pytestmark = [
    pytest.mark.browser,
    pytest.mark.slow,  # ~12 s alone, up to ~30 s on a busy 2-core machine
    pytest.mark.skipif(
        not CHROMIUM.exists(), reason="/usr/bin/chromium absent (./run.sh test apt-installs it)"
    ),
]


def _pixels(png: bytes) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=np.int16)


def _non_background_fraction(img: np.ndarray) -> float:
    """Share of pixels that differ clearly from the most common colour (the background)."""
    flat = img.reshape(-1, 3)
    colors, counts = np.unique(flat // 8, axis=0, return_counts=True)
    bg = colors[np.argmax(counts)] * 8
    return float(np.mean(np.abs(flat - bg).sum(axis=1) > 40))


def _stop(proc: subprocess.Popen) -> int:
    """SIGTERM the viewer (it should exit 0); kill it if it hangs. Returns the exit code."""
    proc.send_signal(signal.SIGTERM)
    try:
        return proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()
        return proc.wait()


def _wait_for_scene(page, timeout_s: float = 30.0) -> np.ndarray:
    """Screenshots of the 3D canvas until the link and drums are drawn."""
    canvas = page.locator("canvas").first
    deadline = time.monotonic() + timeout_s
    while True:
        img = _pixels(canvas.screenshot())
        if _non_background_fraction(img) > 0.02 or time.monotonic() > deadline:
            return img
        time.sleep(0.5)


def test_cli_view_serves_a_log_end_to_end(tmp_path):
    """``specta view LOG --port 0`` prints its URL; the page shows and scrubs the rollout."""
    playwright = pytest.importorskip("playwright.sync_api")
    log = tmp_path / "reference_rollout.npz"
    save_rollout_log(reference_log(T=2001), log)
    proc = subprocess.Popen(
        [sys.executable, "-c", SPECTA_MAIN, "view", str(log), "--port", "0"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    try:
        line = proc.stdout.readline()
        match = re.search(r"http://localhost:(\d+)", line)
        assert match, f"no URL printed: {line!r}"
        url = f"http://127.0.0.1:{match.group(1)}/"
        with playwright.sync_playwright() as p:
            browser = launch(p)
            try:
                page = browser.new_page(viewport={"width": 1100, "height": 700})
                page.goto(url)
                page.wait_for_selector("#specta-time", timeout=30_000)
                before = _wait_for_scene(page)
                assert _non_background_fraction(before) > 0.02, "3D view is blank"
                panel = page.locator("#specta-time").locator("xpath=..")
                assert "CHARGING" in panel.inner_text()
                click_slider(page, 0.5)
                page.wait_for_function(
                    "document.querySelector('#specta-time').innerText.indexOf('t = 0.000') < 0",
                    timeout=10_000,
                )
                t_shown = float(re.search(r"t = ([\d.]+) s", panel.inner_text()).group(1))
                assert 20.0 < t_shown < 30.0
                assert "CONNECTED" in panel.inner_text()
                time.sleep(1.0)
                after = _pixels(page.locator("canvas").first.screenshot())
                changed = float(np.mean(np.abs(after - before).sum(axis=-1) > 60))
                assert changed > 0.002, f"scene did not change after scrubbing ({changed:.4f})"
            finally:
                browser.close()
    finally:
        code = _stop(proc)
    assert code == 0, proc.stderr.read()


def test_cli_live_mode_charges_a_spring_from_the_browser():
    """``specta view --live``: pick 'charging' and a current in the page; the spring winds."""
    playwright = pytest.importorskip("playwright.sync_api")
    proc = subprocess.Popen(
        [sys.executable, "-c", SPECTA_MAIN, "view", "--live", "--port", "0"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    try:
        match = re.search(r"http://localhost:(\d+)", proc.stdout.readline())
        assert match, "no URL printed"
        with playwright.sync_playwright() as p:
            browser = launch(p)
            try:
                page = browser.new_page(viewport={"width": 1100, "height": 800})
                page.goto(f"http://127.0.0.1:{match.group(1)}/")
                page.wait_for_selector("#specta-time", timeout=30_000)
                panel = page.locator("#specta-time").locator("xpath=..")
                unit1_mode = page.get_by_role("combobox").nth(1)  # [0] is the speed
                assert unit1_mode.input_value() == "L locked (0,0,0)"
                unit1_mode.click()
                options = page.get_by_role("option")
                assert sorted(options.all_inner_texts()) == [
                    "C charging (1,1,0)",
                    "D connected (0,1,1)",
                    "L locked (0,0,0)",
                ]
                page.get_by_role("option", name="C charging (1,1,0)").click()
                click_slider(page, 0.85, index=0)  # unit1 current: about +6.5 A
                page.wait_for_function(
                    "() => { const m = document.querySelector('#specta-time').parentElement"
                    ".innerText.match(/unit1\\s+CHARGING[^\\n]*wind\\s+([\\d.]+) %/);"
                    " return m && parseFloat(m[1]) > 1.0; }",
                    timeout=20_000,
                )
                assert re.search(r"unit2\s+LOCKED", panel.inner_text()), "unit2 untouched"
            finally:
                browser.close()
    finally:
        code = _stop(proc)
    assert code == 0, proc.stderr.read()
