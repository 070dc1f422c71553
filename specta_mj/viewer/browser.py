"""Headless Debian chromium for the viewer's browser test, benchmark and screenshots.

Only Debian's ``/usr/bin/chromium`` is used (never a downloaded browser build), through the
python ``playwright`` package (a test extra, imported lazily). WebGL without a GPU runs on
ANGLE's SwiftShader software renderer.
"""

from __future__ import annotations

import time
from pathlib import Path

CHROMIUM = Path("/usr/bin/chromium")
"""Debian's chromium (``apt-get install chromium``)."""
CHROMIUM_ARGS = (
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-quic",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
)
"""Flags for a headless run without GPU, network chatter or first-run pages."""


def launch(playwright):
    """A headless chromium browser from a ``sync_playwright()`` context."""
    return playwright.chromium.launch(executable_path=str(CHROMIUM), args=list(CHROMIUM_ARGS))


def hide_software_webgl_toast(page) -> None:
    """Hide viser's 'Software WebGL rendering detected' toast (an artefact of headless runs)."""
    page.add_style_tag(content="#webgl-software-rendering { display: none !important; }")


def click_slider(page, fraction: float, index: int = 0) -> None:
    """Click a GUI slider's track at ``fraction`` of its width, as a user would."""
    track = page.locator(".mantine-Slider-root").nth(index)
    box = track.bounding_box()
    page.mouse.click(box["x"] + fraction * box["width"], box["y"] + box["height"] / 2)


def screenshot(
    url: str,
    path: str | Path,
    width: int = 1400,
    height: int = 860,
    time_fraction: float | None = None,
) -> None:
    """Open ``url`` (a running viewer), wait for the scene, save a PNG of the page.

    ``time_fraction`` first clicks the time slider at that fraction of the rollout.
    """
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = launch(p)
        try:
            page = browser.new_page(viewport={"width": width, "height": height})
            page.goto(url)
            page.wait_for_selector("#specta-time", timeout=30_000)
            time.sleep(3.0)  # let the meshes arrive and the charts lay out
            if time_fraction is not None:
                click_slider(page, time_fraction)
                time.sleep(1.5)
            hide_software_webgl_toast(page)
            time.sleep(0.5)
            page.screenshot(path=str(path))
        finally:
            browser.close()
