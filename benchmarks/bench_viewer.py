"""Viewer benchmark: control-change latency, bytes per frame, CPU with 1, 4, 16 sessions.

The server runs in this process; the tabs are bare websocket clients (app.headless) in a
child process, so their decoding does not count as server CPU. Run:
    python benchmarks/bench_viewer.py
"""

from __future__ import annotations

import json
import os
import socket
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from app.headless import HeadlessClient
from app.viewer import Viewer

ROOT = Path(__file__).resolve().parents[1]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def wait(pred, timeout: float = 20.0) -> None:  # type: ignore[no-untyped-def]
    end = time.time() + timeout
    while time.time() < end:
        if pred():
            return
        time.sleep(0.02)
    raise TimeoutError


def latency(viewer: Viewer, preset_title: str | None, key: str, values: np.ndarray) -> tuple[float, float]:
    client = HeadlessClient(viewer.port)
    wait(lambda: len(viewer.sessions) == 1)
    s = next(iter(viewer.sessions.values()))
    if preset_title:
        s.set_control("preset", preset_title)
        wait(lambda: s.motion.setup == next(p for p in s.presets.values() if p.title == preset_title).setup)
    time.sleep(0.3)
    s.latencies.clear()
    for k, value in enumerate(values):
        s.set_control(key, float(value))
        wait(lambda: len(s.latencies) > k)  # noqa: B023
        time.sleep(0.05)
    lat = np.array(s.latencies) * 1e3
    client.close()
    wait(lambda: not viewer.sessions)
    return float(np.median(lat)), float(np.percentile(lat, 95))


def load(viewer: Viewer, n: int, trail: bool, duration: float = 8.0) -> dict[str, float]:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.Popen(
        [sys.executable, str(ROOT / "benchmarks" / "_clients.py"), str(viewer.port), str(n)],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        text=True,
        env=env,
    )
    assert proc.stdout is not None and proc.stdin is not None
    assert proc.stdout.readline().strip() == "connected"
    wait(lambda: len(viewer.sessions) == n)
    sessions = list(viewer.sessions.values())
    if not trail:
        for s in sessions:
            s.set_control("trail", 0.0)
            s.set_control("ghost", False)
    time.sleep(2.0)  # warm up: initial scene sent, trails built
    frames0 = [s.frames for s in sessions]
    cpu0, wall0 = os.times(), time.perf_counter()
    proc.stdin.write(f"go {duration}\n")
    proc.stdin.flush()
    result = json.loads(proc.stdout.readline())
    wall = time.perf_counter() - wall0
    cpu1 = os.times()
    fps = [(s.frames - f0) / wall for s, f0 in zip(sessions, frames0, strict=True)]
    proc.stdin.write("quit\n")
    proc.stdin.flush()
    proc.wait(10)
    wait(lambda: not viewer.sessions)
    cpu = (cpu1.user - cpu0.user + cpu1.system - cpu0.system) / wall
    bps = result["bytes_per_s"]
    return {
        "fps": statistics.mean(fps),
        "cpu_cores": cpu,
        "bytes_per_frame": statistics.mean(b / f for b, f in zip(bps, fps, strict=True)),
    }


def main() -> None:
    viewer = Viewer(port=free_port())
    viewer.start()
    try:
        print("latency from a control change to the first frame of the new trajectory (60 changes each)")
        cases = (
            ("gyroscope, paper case, C3", None, "C3", np.linspace(0.6, 1.8, 60)),
            (
                "incompressible 'deforming', C2",
                "Incompressible body in hyperbolic potentials: stretching",
                "C2",
                np.linspace(0.0, 0.3, 60),
            ),
        )
        for name, title, key, values in cases:
            med, p95 = latency(viewer, title, key, values)
            print(f"  {name:<34} median {med:6.1f} ms   p95 {p95:6.1f} ms")
        print("bytes per animation frame (one tab, measured at the client)")
        for trail in (False, True):
            r = load(viewer, 1, trail, duration=5.0)
            label = "body + readouts (trail, ghost off)" if not trail else "everything (trail chunks, ghost)"
            print(f"  {label:<40} {r['bytes_per_frame']:7.0f} B/frame at {r['fps']:.1f} fps")
        print("server CPU with N connected tabs at the animation rate (everything on)")
        for n in (1, 4, 16):
            r = load(viewer, n, True)
            print(
                f"  {n:2d} sessions: {r['cpu_cores']:.2f} cores, {r['fps']:.1f} fps per session, "
                f"{r['bytes_per_frame']:.0f} B/frame"
            )
    finally:
        viewer.stop()


if __name__ == "__main__":
    main()
