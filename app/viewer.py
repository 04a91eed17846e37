"""The viser server: one :class:`~app.session.Session` per connected browser tab."""

from __future__ import annotations

import threading
import time
import warnings

import viser

from .session import Session

__all__ = ["Viewer", "serve"]

# the last frame of a session whose tab just closed may still be queued: harmless
warnings.filterwarnings("ignore", message=r"Queued a \w+ on a closed connection")


class Viewer:
    """A viser server that gives every client its own session.

    ``start()`` returns the port really served on (viser moves to the next free port
    when the requested one is taken); ``stop()`` ends every session and the server.
    """

    def __init__(self, host: str = "127.0.0.1", port: int = 8080, preset: str = "paper", fps: float = 30.0) -> None:
        self.host, self.requested_port, self.preset, self.fps = host, port, preset, fps
        self.server: viser.ViserServer | None = None
        self.sessions: dict[int, Session] = {}
        self._gone: set[int] = set()  # clients that left before their session was ready
        self._lock = threading.Lock()

    @property
    def port(self) -> int:
        assert self.server is not None, "the viewer is not started"
        return self.server.get_port()

    @property
    def url(self) -> str:
        host = "127.0.0.1" if self.host in ("0.0.0.0", "") else self.host
        return f"http://{host}:{self.port}"

    def start(self) -> int:
        self.server = viser.ViserServer(host=self.host, port=self.requested_port, label="geodetics", verbose=False)
        self.server.gui.configure_theme(titlebar_content=None, dark_mode=False)
        self.server.initial_camera.fov = 0.8  # radians (46 degrees): frames the sphere of radius 1
        self.server.initial_camera.position = (2.75, -1.6, 1.15)
        self.server.initial_camera.look_at = (0.0, 0.0, 0.0)
        self.server.initial_camera.up = (0.0, 0.0, 1.0)
        self.server.on_client_connect(self._connect)
        self.server.on_client_disconnect(self._disconnect)
        return self.port

    def _connect(self, client: viser.ClientHandle) -> None:
        session = Session(client, preset=self.preset, fps=self.fps)
        with self._lock:
            if client.client_id in self._gone:  # the tab closed while we were building
                self._gone.discard(client.client_id)
                return
            self.sessions[client.client_id] = session
            session.start()

    def _disconnect(self, client: viser.ClientHandle) -> None:
        with self._lock:
            session = self.sessions.pop(client.client_id, None)
            if session is None:
                self._gone.add(client.client_id)
        if session is not None:
            session.stop()

    def stop(self) -> None:
        with self._lock:
            sessions = list(self.sessions.values())
            self.sessions.clear()
        for s in sessions:
            s.stop()
        if self.server is not None:
            self.server.stop()
            self.server = None


def serve(host: str = "127.0.0.1", port: int = 8080, preset: str = "paper") -> int:
    """Run the viewer until Ctrl-C; prints the URL it really serves on."""
    viewer = Viewer(host=host, port=port, preset=preset)
    real = viewer.start()
    if real != port:
        print(f"port {port} is taken; serving on port {real} instead", flush=True)
    if host == "0.0.0.0":
        print("WARNING: serving on 0.0.0.0: anyone on the network can connect to this viewer", flush=True)
    print(f"geodetics viewer: open {viewer.url} in a browser (Ctrl-C stops it)", flush=True)
    try:
        while True:
            time.sleep(0.5)
    except KeyboardInterrupt:
        print("stopping the viewer", flush=True)
    finally:
        viewer.stop()
    return 0
