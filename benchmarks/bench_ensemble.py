"""Ensemble mode: compute time and the server loop's frame rate with N bodies on screen.

Run: python benchmarks/bench_ensemble.py. A viewer on a free port, one bare websocket
client (counts as a tab), the "deforming" preset (incompressible), Ensemble mode with
N = 100, 1,000, 2,000 bodies; prints the compute time of the ensemble (background), the
session loop's frames per second over 5 s, the bytes sent per frame and the server CPU.
"""

from __future__ import annotations

import os
import socket
import time

from app.headless import HeadlessClient
from app.presets import load_preset
from app.viewer import Viewer


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def main() -> None:
    viewer = Viewer(port=free_port())
    viewer.start()
    client = HeadlessClient(viewer.port)
    try:
        while not viewer.sessions:
            time.sleep(0.05)
        s = next(iter(viewer.sessions.values()))
        s.set_control("preset", load_preset("deforming").title)
        while s.motion.setup.model != "incompressible":
            time.sleep(0.05)
        s.set_control("ensemble", True)
        print(f"{'bodies':>7}{'compute [s]':>13}{'fps':>8}{'kB/frame':>10}{'CPU [cores]':>13}")
        for n in (100, 1000, 2000):
            t0 = time.perf_counter()
            s.set_control("ens_n", n)
            while s.ens_data is None or s.ens_data.n != n:
                time.sleep(0.02)
            compute = time.perf_counter() - t0
            time.sleep(1.0)
            f0, b0, c0, w0 = s.frames, client.bytes_received, os.times(), time.perf_counter()
            time.sleep(5.0)
            f1, b1, c1, w1 = s.frames, client.bytes_received, os.times(), time.perf_counter()
            frames = f1 - f0
            cpu = (c1.user + c1.system - c0.user - c0.system) / (w1 - w0)
            print(
                f"{n:>7}{compute:>13.2f}{frames / (w1 - w0):>8.1f}{(b1 - b0) / max(frames, 1) / 1e3:>10.1f}{cpu:>13.2f}"
            )
    finally:
        client.close()
        viewer.stop()


if __name__ == "__main__":
    main()
