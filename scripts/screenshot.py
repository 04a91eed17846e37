"""Take the README's screenshot of the viewer in headless Chromium (software WebGL).

Run from the repository root: python scripts/screenshot.py [out.png] [preset] [time fraction]
[ensemble bodies]. With a number of bodies, Ensemble mode is switched on (spread 0.5) and
its panel folder opened.
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from playwright.sync_api import sync_playwright  # noqa: E402

from app.viewer import Viewer  # noqa: E402
from tests.browser_helpers import dismiss_notifications, launch, open_viewer  # noqa: E402


def main() -> None:
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "assets" / "screenshot.png"
    preset = sys.argv[2] if len(sys.argv) > 2 else "paper"
    frac = float(sys.argv[3]) if len(sys.argv) > 3 else 0.45  # where in the time window to pause
    bodies = int(sys.argv[4]) if len(sys.argv) > 4 else 0
    viewer = Viewer(port=8765, preset=preset)
    port = viewer.start()
    try:
        with sync_playwright() as p:
            browser = launch(p)
            page = open_viewer(browser, port, width=1500, height=950)
            page.wait_for_timeout(3000)
            session = next(iter(viewer.sessions.values()))
            if bodies:
                session.set_control("ens_n", bodies)
                session.set_control("ens_spread", 0.5)
                session.set_control("ensemble", True)
                page.get_by_text("Ensemble", exact=True).first.click()  # open the folder
                for _ in range(240):
                    if session.ens_data is not None and session.ens_view.n == bodies:
                        break
                    page.wait_for_timeout(250)
            session.set_control("play", True)  # pause ...
            m = session.motion
            session.set_control("time", m.t0 + frac * (m.t1 - m.t0))  # ... at a chosen time
            page.wait_for_timeout(4000)  # software WebGL: let the browser catch up
            dismiss_notifications(page)
            page.wait_for_timeout(500)
            page.screenshot(path=str(out))
            browser.close()
    finally:
        viewer.stop()
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
