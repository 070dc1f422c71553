"""Viewer playback rate: frames per second the server produces and the browser receives.

    python benchmarks/bench_viewer.py [LOG_OR_SOLUTION] [--seconds 6] [--speed 1] [--no-browser]

Without a log, a synthetic log of the reference design and task (50 s, 2001 frames, the
shapes of a real rollout) is used. Printed:

* ``scene_update_ms``: server time to push one frame (bodies, locks, wind, status panel),
  median over all frames of the log, charts excluded; ``capacity_fps`` = 1000 / that.
* ``chart_cursor_ms``: time to move the four chart cursors (done at 10 Hz while playing).
* ``played_fps``: distinct frames the server pushed per second while playing (``--speed``,
  default 1x; the reference rollout logs 100 frames per simulated second, more than the
  60 Hz loop can show) for ``--seconds``, with a headless chromium connected;
  ``browser_draw_fps``: animation frames per second the page managed meanwhile (it draws
  on demand, once per animation frame when poses changed, so with the server sending
  faster this is the rate the user sees; software WebGL bounds it here);
  ``status_updates_per_s``: time-display changes the page showed (capped by GUI_HZ).
  Both with full rendering (shadows, ambient light) and light rendering (the viewer's
  "Shadows + ambient light" switch off), after a baseline: the same browser's frame rate
  for a bare viser scene with one box moved at 60 Hz (what this machine's software WebGL
  can draw at all).
"""

from __future__ import annotations

import argparse
import sys
import threading
import time
from pathlib import Path

import numpy as np
import viser

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from specta_mj.viewer import browser as chromium  # noqa: E402
from specta_mj.viewer.playback import Playback  # noqa: E402
from specta_mj.viewer.scene import SpectaScene  # noqa: E402
from specta_mj.viewer.source import open_source  # noqa: E402


def _load(path: str | None):
    if path:
        return open_source(path)
    import tempfile

    from test_viewer_fixtures import reference_log

    from specta_mj.rollout_log import save_rollout_log

    tmp = Path(tempfile.mkdtemp()) / "synthetic_reference.npz"
    save_rollout_log(reference_log(T=2001), tmp)
    return open_source(tmp)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("log", nargs="?")
    ap.add_argument("--seconds", type=float, default=6.0)
    ap.add_argument("--no-browser", action="store_true")
    ap.add_argument("--width", type=int, default=1100)
    ap.add_argument("--height", type=int, default=700)
    ap.add_argument("--speed", type=float, default=1.0, help="playback speed (default 1x)")
    args = ap.parse_args()
    model, rec = _load(args.log)
    server = viser.ViserServer(port=0, verbose=False)
    scene = SpectaScene(server, model, rec.ct_names, rec.spring_full_rad)
    pb = Playback(server, scene, rec)
    times = []
    for k in range(rec.n_frames):
        t0 = time.perf_counter()
        pb.show(k)
        times.append(time.perf_counter() - t0)
    upd = 1e3 * float(np.median(times))
    t0 = time.perf_counter()
    for k in range(50):
        pb.charts.set_cursor(float(rec.time_s[(k * 37) % rec.n_frames]))
    chart = 1e3 * (time.perf_counter() - t0) / 50
    log_hz = (rec.n_frames - 1) / rec.duration_s
    print(f"frames_in_log {rec.n_frames}  duration_s {rec.duration_s:.1f}  log_hz {log_hz:.0f}")
    print(f"scene_update_ms {upd:.3f}  capacity_fps {1e3 / upd:.0f}")
    print(f"chart_cursor_ms {chart:.3f}")
    if args.no_browser:
        server.stop()
        return
    print(f"[baseline: one moving box, {args.width}x{args.height}] "
          f"browser_draw_fps {_baseline_box_raf(args):.1f}")  # fmt: skip
    for full in (True, False):
        scene.set_full_quality(full)
        played, seen, raf = _browser_run(server, pb, rec, args)
        label = "full" if full else "light"
        print(
            f"[{label} rendering, {args.width}x{args.height}, {args.speed:g}x] "
            f"played_fps {played:.1f}  browser_draw_fps {raf:.1f}  status_updates_per_s {seen:.1f}"
        )
    server.stop()


def _baseline_box_raf(args) -> float:
    """The same browser's frame rate for a bare viser scene: one box moved at 60 Hz."""
    from playwright.sync_api import sync_playwright

    server = viser.ViserServer(port=0, verbose=False)
    box = server.scene.add_box("/box", dimensions=(0.2, 0.2, 0.2))
    stop = threading.Event()

    def move() -> None:
        k = 0
        while not stop.wait(1 / 60):
            box.position = (0.3 * np.sin(0.05 * k), 0.0, 0.0)
            k += 1

    with sync_playwright() as p:
        browser = chromium.launch(p)
        page = browser.new_page(viewport={"width": args.width, "height": args.height})
        page.goto(f"http://127.0.0.1:{server.get_port()}/")
        page.wait_for_selector("canvas", timeout=30_000)
        time.sleep(2.0)
        mover = threading.Thread(target=move, daemon=True)
        mover.start()
        page.evaluate(
            "() => { window.__n = 0; const f = () => { window.__n += 1; "
            "requestAnimationFrame(f); }; requestAnimationFrame(f); }"
        )
        t0 = time.perf_counter()
        time.sleep(args.seconds)
        n = page.evaluate("() => window.__n")
        rate = n / (time.perf_counter() - t0)
        stop.set()
        mover.join()
        browser.close()
    server.stop()
    return rate


def _browser_run(server, pb, rec, args) -> tuple[float, float, float]:
    """Play for ``args.seconds`` with a fresh headless page: (played, seen, raf) per second."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = chromium.launch(p)
        page = browser.new_page(viewport={"width": args.width, "height": args.height})
        page.goto(f"http://127.0.0.1:{server.get_port()}/")
        page.wait_for_selector("#specta-time", timeout=30_000)
        time.sleep(2.0)
        page.evaluate(
            """() => { window.__specta_updates = 0; window.__specta_raf = 0; let last = '';
              const poll = () => {
                const el = document.querySelector('#specta-time');
                const txt = el ? el.innerText : '';
                if (txt !== last) { window.__specta_updates += 1; last = txt; }
                window.__specta_raf += 1;
                requestAnimationFrame(poll); };
              requestAnimationFrame(poll); }"""
        )
        shown = []
        orig_show = pb.show

        def counting_show(frame, force=False):
            if frame != pb.frame:
                shown.append(time.perf_counter())
            orig_show(frame, force)

        pb.show = counting_show
        pb.seek(float(rec.time_s[0]))
        pb.speed = args.speed
        pb.set_playing(True)
        pb._stop.clear()
        loop = threading.Thread(target=pb.run, daemon=True)
        t_start = time.perf_counter()
        loop.start()
        time.sleep(args.seconds)
        pb.stop()
        loop.join()
        elapsed = time.perf_counter() - t_start
        pb.show = orig_show
        pb.set_playing(False)
        n_dom, n_raf = page.evaluate("() => [window.__specta_updates, window.__specta_raf]")
        browser.close()
    return len(shown) / elapsed, n_dom / elapsed, n_raf / elapsed


if __name__ == "__main__":
    main()
