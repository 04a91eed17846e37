"""Helper process of bench_viewer.py: N bare websocket tabs that count received bytes.

Protocol on stdin/stdout: prints "connected" once all N are connected; on a line "go T"
it counts bytes for T seconds and prints one JSON line {"bytes_per_s": [...]}; "quit" ends.
"""

from __future__ import annotations

import json
import sys
import time

from app.headless import HeadlessClient


def main() -> None:
    port, n = int(sys.argv[1]), int(sys.argv[2])
    clients = [HeadlessClient(port) for _ in range(n)]
    print("connected", flush=True)
    for line in sys.stdin:
        cmd = line.split()
        if not cmd:
            continue
        if cmd[0] == "go":
            dur = float(cmd[1])
            for c in clients:
                c.reset_counts()
            t0 = time.perf_counter()
            time.sleep(dur)
            wall = time.perf_counter() - t0
            print(json.dumps({"bytes_per_s": [c.bytes_received / wall for c in clients]}), flush=True)
        elif cmd[0] == "quit":
            break
    for c in clients:
        c.close()


if __name__ == "__main__":
    main()
