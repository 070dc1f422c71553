"""Real-browser test: headless Debian chromium opens the viewer, sees the scene, scrubs time."""

from __future__ import annotations

import io
import threading
import time
from pathlib import Path

import numpy as np
import pytest
import viser
from test_viewer_fixtures import toy_model, toy_recording

from specta_mj.viewer.playback import Playback
from specta_mj.viewer.scene import SpectaScene

CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-quic",
    # WebGL without a GPU: ANGLE on SwiftShader (software) is what headless chromium offers.
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
]

pytestmark = [
    pytest.mark.browser,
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


def _wait_for_scene(page, timeout_s: float = 30.0) -> np.ndarray:
    """Screenshots of the 3D canvas until the link and drums are drawn."""
    canvas = page.locator("canvas").first
    deadline = time.monotonic() + timeout_s
    while True:
        img = _pixels(canvas.screenshot())
        if _non_background_fraction(img) > 0.02 or time.monotonic() > deadline:
            return img
        time.sleep(0.5)


def test_browser_shows_scene_and_slider_moves_it(tmp_path):
    playwright = pytest.importorskip("playwright.sync_api")
    server = viser.ViserServer(port=0, verbose=False)
    rec = toy_recording()
    scene = SpectaScene(server, toy_model(), rec.ct_names, rec.spring_full_rad)
    playback = Playback(server, scene, rec)
    loop = threading.Thread(target=playback.run, daemon=True)
    loop.start()
    try:
        with playwright.sync_playwright() as p:
            browser = p.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS)
            try:
                page = browser.new_page(viewport={"width": 1280, "height": 800})
                page.goto(f"http://127.0.0.1:{server.get_port()}/")
                page.wait_for_selector("canvas", timeout=30_000)
                page.wait_for_selector("#specta-time", timeout=30_000)
                before = _wait_for_scene(page)
                (tmp_path / "before.png").write_bytes(page.screenshot())
                assert _non_background_fraction(before) > 0.02, "3D view is blank"
                assert "t = 0.000 s" in page.locator("#specta-time").inner_text()

                # Click 80 % along the time slider's track, as a user would.
                track = page.locator(".mantine-Slider-root").first
                box = track.bounding_box()
                page.mouse.click(box["x"] + 0.8 * box["width"], box["y"] + box["height"] / 2)
                deadline = time.monotonic() + 10
                while playback.t_s < 1.0 and time.monotonic() < deadline:
                    time.sleep(0.1)
                assert playback.t_s == pytest.approx(8.0, abs=0.5)
                assert rec.modes(playback.frame) == "DL"
                page.wait_for_function(
                    "document.querySelector('#specta-time').innerText.indexOf('0.000 s') < 0",
                    timeout=10_000,
                )
                time.sleep(1.0)  # let the new poses reach the renderer
                after = _pixels(page.locator("canvas").first.screenshot())
                (tmp_path / "after.png").write_bytes(page.screenshot())
                changed = float(np.mean(np.abs(after - before).sum(axis=-1) > 60))
                assert changed > 0.002, f"scene did not change after scrubbing ({changed:.4f})"
            finally:
                browser.close()
    finally:
        playback.stop()
        loop.join(timeout=5)
        server.stop()
