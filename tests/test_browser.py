"""End-to-end: the viewer in a real headless Chromium (software WebGL).

Skipped with a visible reason when Chromium is missing, except in CI (CI=true), where a
missing browser is a failure (see conftest.browser).
"""

from __future__ import annotations

import io
import math
import time

import numpy as np
import pytest
from PIL import Image

from app.viewer import Viewer

from .browser_helpers import canvas_png, dismiss_notifications, number_input, open_viewer, set_number, slider_disabled
from .helpers import wait_until

pytestmark = pytest.mark.browser


def _img(png: bytes) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(float)


def _wait(pred, timeout: float = 15.0) -> bool:  # type: ignore[no-untyped-def]
    return wait_until(pred, timeout)


def _session_for_new_page(viewer: Viewer, browser):  # type: ignore[no-untyped-def]
    known = set(viewer.sessions)
    page = open_viewer(browser, viewer.port)
    assert _wait(lambda: set(viewer.sessions) - known)
    (cid,) = set(viewer.sessions) - known
    return page, viewer.sessions[cid]


def test_page_connects_and_shows_controls(viewer: Viewer, browser) -> None:  # type: ignore[no-untyped-def]
    page, _session = _session_for_new_page(viewer, browser)
    try:
        for label in (
            "Energy split",
            "C2",
            "C3",
            "C4",
            "κ1",
            "κ2",
            "κ3",
            "σ1",
            "σ2",
            "σ3",
            "λ0",
            "m",
            "R",
            "I",
            "Model",
            "Speed",
            "Time",
            "Body size",
            "Trail length",
        ):
            assert page.locator(f"text={label}").count() > 0, label
        for button in ("Pause", "Step", "Reset"):
            assert page.get_by_role("button", name=button).count() == 1, button
        assert page.locator("text=Paper, section 6").count() > 0
        # gyroscope: the incompressible-only controls are disabled, not hidden
        assert slider_disabled(page, "σ1") and slider_disabled(page, "λ0") and slider_disabled(page, "C4")
        assert not slider_disabled(page, "C3")
    finally:
        page.close()


def test_canvas_is_drawn_and_animates(viewer: Viewer, browser) -> None:  # type: ignore[no-untyped-def]
    page, session = _session_for_new_page(viewer, browser)
    try:
        page.wait_for_timeout(2500)
        dismiss_notifications(page)
        a = _img(canvas_png(page))
        page.wait_for_timeout(700)
        b = _img(canvas_png(page))
        assert a.std() > 10.0  # not a blank canvas: sphere, graticule and body differ from the background
        assert np.abs(a - b).mean() > 0.01  # the body moves between the two frames
        assert session.frames > 30
    finally:
        page.close()


def test_changing_C3_in_the_page_changes_the_trajectory(viewer: Viewer, browser) -> None:  # type: ignore[no-untyped-def]
    page, session = _session_for_new_page(viewer, browser)
    try:
        before = session.motion.traj.position.copy()
        set_number(page, "C3", "0.5")
        assert _wait(lambda: session.motion.setup.C3 == 0.5)
        after = session.motion.traj.position
        assert np.abs(after - before).max() > 0.1
        # the split follows C3 for the gyroscope (eq78) and the page shows it
        assert _wait(lambda: number_input(page, "Energy split").input_value().startswith("0.8"))
    finally:
        page.close()


def test_two_tabs_are_independent(viewer: Viewer, browser) -> None:  # type: ignore[no-untyped-def]
    p1, s1 = _session_for_new_page(viewer, browser)
    p2, s2 = _session_for_new_page(viewer, browser)
    try:
        set_number(p1, "C3", "1.2")
        assert _wait(lambda: s1.motion.setup.C3 == 1.2)
        time.sleep(0.3)
        assert s2.motion.setup.C3 == pytest.approx(math.sqrt(3))
        assert number_input(p2, "C3").input_value().startswith("1.73")
    finally:
        p1.close()
        p2.close()


def test_infeasible_shows_message_and_server_keeps_serving(viewer: Viewer, browser) -> None:  # type: ignore[no-untyped-def]
    page, session = _session_for_new_page(viewer, browser)
    try:
        set_number(page, "C2", "3")
        page.wait_for_selector("text=no real motion", timeout=15_000)
        assert page.locator("text=C1 >=").count() > 0
        page2, _ = _session_for_new_page(viewer, browser)  # the server still serves new tabs
        page2.close()
        frames = session.frames
        assert _wait(lambda: session.frames > frames + 10)
    finally:
        page.close()


def test_ensemble_renders(viewer: Viewer, browser) -> None:  # type: ignore[no-untyped-def]
    """Ensemble mode on: the page shows the ensemble's discs (their green) and the summary."""
    page, session = _session_for_new_page(viewer, browser)
    try:
        page.wait_for_timeout(2000)
        dismiss_notifications(page)

        def green(img: np.ndarray) -> int:  # the lit discs (70, 170, 120) are the only green-over-blue pixels
            r, g, b = img[..., 0], img[..., 1], img[..., 2]
            return int(np.sum((g - r > 45) & (g > b + 10)))

        before = green(_img(canvas_png(page)))
        session.set_control("ens_n", 500)
        session.set_control("ens_spread", 0.6)
        session.set_control("ensemble", True)
        assert _wait(lambda: session.ens_data is not None and session.ens_view.n == 500, 60)
        # pause where the bodies face the camera: behind the translucent sphere they are tinted
        # blue and would not count as green
        data = session.ens_data
        cam = np.asarray(session.client.camera.position, dtype=float)
        k = int(np.argmax(data.positions.mean(axis=1) @ (cam / np.linalg.norm(cam))))
        session.set_control("play", True)
        session.set_control("time", float(data.t[k]))
        assert _wait(lambda: not session.playing and session.ens_data is not None)
        # 500 discs, even overlapping, cover far more pixels than the main body's green spoke
        # (~200 before); software WebGL lags the server by seconds, so poll for them
        seen: list[int] = []
        assert _wait(lambda: seen.append(green(_img(canvas_png(page)))) or seen[-1] > before + 300, 30), (before, seen)
        assert page.locator("text=500 bodies").count() > 0
    finally:
        page.close()
