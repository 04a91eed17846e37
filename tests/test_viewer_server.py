"""The viewer's server side, without a browser: start/stop, sessions, controls, bad input."""

from __future__ import annotations

import math
import os
import signal
import socket
import subprocess
import sys
import threading
import time
import urllib.request

import numpy as np
import pytest

from app.cli import build_parser
from app.headless import HeadlessClient
from app.session import Session
from app.viewer import Viewer

from .conftest import free_port
from .helpers import wait_until


def _wait(pred, timeout: float = 10.0) -> bool:  # type: ignore[no-untyped-def]
    return wait_until(pred, timeout)


def _session_threads() -> list[str]:
    return [t.name for t in threading.enumerate() if t.name.startswith("geodetics-session-")]


def test_starts_on_free_port_and_stops_cleanly() -> None:
    port = free_port()
    v = Viewer(port=port)
    assert v.start() == port
    html = urllib.request.urlopen(f"http://127.0.0.1:{port}", timeout=10).read()
    assert b"<html" in html.lower()
    v.stop()

    def released() -> bool:  # no listener any more (connection refused)
        with socket.socket() as s:
            return s.connect_ex(("127.0.0.1", port)) != 0

    assert _wait(released, timeout=10)


def test_taken_port_moves_on_and_says_so() -> None:
    with socket.socket() as blocker:
        blocker.bind(("127.0.0.1", 0))
        blocker.listen()
        taken = blocker.getsockname()[1]
        v = Viewer(port=taken)
        try:
            assert v.start() != taken
            assert v.url.endswith(f":{v.port}")
        finally:
            v.stop()


def test_cli_defaults_to_localhost_8080() -> None:
    args = build_parser().parse_args(["view"])
    assert (args.host, args.port) == ("127.0.0.1", 8080)


def test_cli_serves_prints_url_warns_for_0000_and_stops_on_ctrl_c() -> None:
    port = free_port()
    proc = subprocess.Popen(
        [sys.executable, "-m", "app.cli", "--host", "0.0.0.0", "--port", str(port)],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        cwd=os.path.dirname(os.path.dirname(__file__)),
    )
    lines: list[str] = []
    try:
        assert proc.stdout is not None
        end = time.time() + 30
        while time.time() < end:
            line = proc.stdout.readline()
            lines.append(line)
            if "open http://" in line:
                break
        text = "".join(lines)
        assert f"http://127.0.0.1:{port}" in text
        assert "anyone on the network" in text
        proc.send_signal(signal.SIGINT)
        out, _ = proc.communicate(timeout=20)
        assert proc.returncode == 0, out
        assert "stopping the viewer" in out
    finally:
        if proc.poll() is None:
            proc.kill()


def test_each_tab_gets_a_session_and_it_is_cleaned_up(viewer: Viewer) -> None:
    before = set(_session_threads())
    clients = [HeadlessClient(viewer.port) for _ in range(3)]
    try:
        assert _wait(lambda: len(viewer.sessions) == 3)
        assert _wait(lambda: all(s.frames > 5 for s in viewer.sessions.values()))
        assert all(c.wait_bytes(10_000) for c in clients)
    finally:
        for c in clients:
            c.close()
    assert _wait(lambda: len(viewer.sessions) == 0)
    assert _wait(lambda: set(_session_threads()) <= before), _session_threads()


def _one_session(viewer: Viewer) -> tuple[HeadlessClient, Session]:
    c = HeadlessClient(viewer.port)
    assert _wait(lambda: len(viewer.sessions) >= 1)
    s = list(viewer.sessions.values())[-1]
    assert _wait(lambda: s.frames > 2)
    return c, s


def test_sessions_are_independent(viewer: Viewer) -> None:
    c1 = HeadlessClient(viewer.port)
    c2 = HeadlessClient(viewer.port)
    try:
        assert _wait(lambda: len(viewer.sessions) == 2)
        s1, s2 = viewer.sessions.values()
        s1.set_control("C3", 0.5)
        assert _wait(lambda: s1.motion.setup.C3 == 0.5)
        time.sleep(0.2)
        assert s2.motion.setup.C3 == pytest.approx(math.sqrt(3))
        assert s1.motion.traj.u.max() != pytest.approx(s2.motion.traj.u.max())
    finally:
        c1.close()
        c2.close()


def test_opens_on_paper_case_playing(viewer: Viewer) -> None:
    c, s = _one_session(viewer)
    try:
        setup = s.motion.setup
        assert (setup.model, setup.m, setup.R, setup.I, setup.C2) == ("gyroscope", 1.0, 1.0, 1.0, 0.0)
        assert setup.C3 == pytest.approx(math.sqrt(3)) and setup.split == pytest.approx(0.25)
        t0 = s.t_play
        assert _wait(lambda: s.t_play != t0) and s.playing
        # the small circle against the meridian v = 0
        assert s.motion.reference_v == pytest.approx(0.0, abs=1e-12)
        assert s.motion.x_range == pytest.approx((-0.5, 0.5), abs=1e-12)
    finally:
        c.close()


def test_split_and_C3_are_one_constant_for_the_gyroscope(viewer: Viewer) -> None:
    c, s = _one_session(viewer)
    try:
        s.set_control("split", 0.5)  # E_int = E_tr = 1/2 -> C3 = 1 (eq78)
        assert _wait(lambda: s.motion.setup.split == 0.5)
        assert s.motion.setup.C3 == pytest.approx(1.0, rel=1e-12)
        assert s.gui_controls["C3"].value == pytest.approx(1.0, rel=1e-6)
        s.set_control("C3", 0.0)  # the geodesic: all energy translational
        assert _wait(lambda: s.motion.setup.C3 == 0.0)
        assert s.motion.setup.split == 1.0
    finally:
        c.close()


@pytest.mark.parametrize("value", [math.nan, math.inf, 1e300, -99.0, "abc"])
def test_bad_typed_value_is_refused_and_nothing_lost(viewer: Viewer, value: object) -> None:
    c, s = _one_session(viewer)
    try:
        before = s.motion
        s.set_control("C3", value)
        assert _wait(lambda: "refused" in s.status)
        assert "C3" in s.status and ("[-5, 5]" in s.status or "must be a number" in s.status)
        assert s.motion is before and s.alive
        assert s.gui_controls["C3"].value == pytest.approx(math.sqrt(3), rel=1e-6)
    finally:
        c.close()


def test_infeasible_combination_keeps_last_motion_and_names_condition(viewer: Viewer) -> None:
    c, s = _one_session(viewer)
    try:
        before = s.motion
        s.set_control("C2", 3.0)
        assert _wait(lambda: "no real motion" in s.status)
        assert "A1 + 2 A2 x - A3 x^2 >= 0" in s.status and "C1 >=" in s.status
        assert s.motion is before and s.alive
        frames = s.frames
        assert _wait(lambda: s.frames > frames + 5)  # still animating
        s.set_control("C2", 0.0)
        assert _wait(lambda: s.status.startswith("**OK**"))
    finally:
        c.close()


def test_collapse_plays_up_to_singularity_and_says_so(viewer: Viewer) -> None:
    c, s = _one_session(viewer)
    try:
        s.set_control("model", "incompressible")
        s.set_control("lam0", 0.8)
        assert _wait(lambda: s.motion.setup.model == "incompressible")
        s.set_control("sigma2", -4.0)  # (p_alpha + p_beta)^2 + sigma2 < 0: collapse into lambda = 0
        assert _wait(lambda: "singular motion" in s.status)
        assert s.motion.singular is not None and "collapses into lambda = 0" in s.status
        t_sing = s.motion.singular.t
        assert t_sing >= s.motion.t1 or t_sing <= s.motion.t0  # the samples stop short of it
        assert f"t = {t_sing:.6g}" in s.status
        assert s.alive
    finally:
        c.close()


def test_dragging_does_not_queue_a_backlog(viewer: Viewer) -> None:
    """Many changes between two frames are applied once, with the latest value."""
    c, s = _one_session(viewer)
    try:
        for k in range(200):
            s.set_control("C3", 0.5 + k * 0.005)
        assert _wait(lambda: s.motion.setup.C3 == pytest.approx(0.5 + 199 * 0.005))
        assert _wait(lambda: len(s.latencies) > 0)
        time.sleep(0.2)
        n = len(s.latencies)
        time.sleep(0.5)
        assert len(s.latencies) == n  # no recomputation after the last value was applied
        assert n <= 10  # far fewer recomputations than changes
    finally:
        c.close()


def test_presets_load_in_the_viewer(viewer: Viewer) -> None:
    c, s = _one_session(viewer)
    try:
        for name, preset in s.presets.items():
            s.set_control("preset", preset.title)
            assert _wait(lambda: s.motion.setup == preset.setup, timeout=10), name  # noqa: B023
            assert s.gui_explanation.content == preset.explanation
    finally:
        c.close()


def test_paper_tab_shows_table_and_figures(viewer: Viewer) -> None:
    from physics.paper import v_pm

    c, s = _one_session(viewer)
    try:
        assert _wait(lambda: "22.208" in s.paper_panel.md_table.content)
        md = s.paper_panel.md_table.content
        assert "| -pi/8 | -0.3536 | 22.208 | -40.893 | -0.35 | 22.2 | -40.9 |" in md
        assert "Every value rounds to the printed one" in md
        chart = s.paper_panel.charts["fig3_v_plus_of_x"]
        x, y_curve, y_points = chart.data
        points = list(chart.series[2]["points"]["filter"])
        curve = np.setdiff1d(np.arange(x.size), points)
        assert len(points) == 13 and curve.size == 201
        assert np.allclose(y_curve[curve], np.degrees(v_pm(x[curve], +1)), atol=1e-9)  # eq83 itself
        inner = np.abs(x[points]) < 0.49  # the integrator's points, off the vertical tangents
        assert np.allclose(y_points[points][inner], np.degrees(v_pm(x[points][inner], +1)), atol=1e-6)
        s.set_control("C3", 1.0)  # a custom case: the tab follows it
        assert _wait(lambda: "current case" in s.paper_panel.md_title.content)
    finally:
        c.close()


def test_export_trajectory_and_preset(viewer: Viewer, tmp_path) -> None:  # type: ignore[no-untyped-def]
    import io

    from app.presets import load_preset

    c, s = _one_session(viewer)
    try:
        s.set_control("C2", 0.1)
        assert _wait(lambda: s.motion.setup.C2 == 0.1)
        s.set_control("export_csv", True)
        s.set_control("export_preset", True)
        assert _wait(lambda: len(s.downloads) == 2)
        (name_csv, csv_bytes), (name_toml, toml_bytes) = s.downloads
        assert name_csv.endswith(".csv") and name_toml.endswith(".toml")
        data = np.loadtxt(io.BytesIO(csv_bytes), delimiter=",", skiprows=1)
        assert data.shape == (len(s.motion.traj), 15)
        assert np.array_equal(data[:, 0], s.motion.traj.t) and np.array_equal(data[:, 2], s.motion.traj.v)
        f = tmp_path / name_toml
        f.write_bytes(toml_bytes)
        assert load_preset(f).setup == s.motion.setup  # reopens with --preset FILE
        assert "Exported" in s.status
    finally:
        c.close()


def test_random_control_storm_never_kills_the_session(viewer: Viewer) -> None:
    """150 random changes of every control, in range, at its limits, NaN and huge: the
    session keeps animating a finite motion and reports (never raises) what it refused."""
    import random

    from app.session import CONTROLS
    from app.setup import FIELD_RANGES

    c, s = _one_session(viewer)
    rng = random.Random(7)
    try:
        for _ in range(150):
            key = rng.choice([*CONTROLS, "model", "preset", "speed", "eps", "trail", "time"])
            if key == "model":
                value: object = rng.choice(["gyroscope", "incompressible"])
            elif key == "preset":
                value = rng.choice([p.title for p in s.presets.values()])
            elif key in FIELD_RANGES:
                lo, hi = FIELD_RANGES[key]
                value = rng.choice([rng.uniform(lo, hi), lo, hi, math.nan, 1e9, -1e9])
            else:
                value = rng.choice([rng.uniform(0, 3), math.nan, 1e9])
            s.set_control(key, value)
            time.sleep(0.01)
        frames = s.frames
        assert _wait(lambda: s.frames > frames + 10)
        assert s.alive and not s.errors, list(s.errors)
        assert np.all(np.isfinite(s.motion.traj.position)) and s.status
    finally:
        c.close()
