"""A bare websocket client of the viewer (no browser): it connects with viser's
subprotocol, sends one camera message (which makes it a connected tab with a session),
and counts the bytes it receives. Used by the server tests and the load benchmark."""

from __future__ import annotations

import asyncio
import threading
import time

import msgspec
import viser
import websockets

__all__ = ["HeadlessClient"]


def _camera_message() -> bytes:
    return msgspec.msgpack.encode(
        {
            "type": "ViewerCameraMessage",
            "wxyz": (1.0, 0.0, 0.0, 0.0),
            "position": (3.0, 0.0, 0.0),
            "fov": 1.0,
            "near": 0.01,
            "far": 100.0,
            "image_height": 720,
            "image_width": 1280,
            "look_at": (0.0, 0.0, 0.0),
            "up_direction": (0.0, 0.0, 1.0),
        }
    )


class HeadlessClient:
    """Connect to ``ws://host:port`` in a background thread; ``close()`` disconnects."""

    def __init__(self, port: int, host: str = "127.0.0.1") -> None:
        self.url = f"ws://{host}:{port}"
        self.bytes_received = 0
        self.messages_received = 0
        self._started = threading.Event()
        self._closing: asyncio.Event | None = None
        self._loop: asyncio.AbstractEventLoop | None = None
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._run, name="headless-client", daemon=True)
        self._thread.start()
        if not self._started.wait(10.0):
            raise TimeoutError(f"could not connect to {self.url}")
        if self._error is not None:
            raise self._error

    def _run(self) -> None:
        self._loop = asyncio.new_event_loop()
        try:
            self._loop.run_until_complete(self._main())
        except BaseException as err:  # reported to the caller of __init__
            self._error = err
            self._started.set()
        finally:
            self._loop.close()

    async def _main(self) -> None:
        self._closing = asyncio.Event()
        async with websockets.connect(
            self.url,
            subprotocols=[f"viser-v{viser.__version__}"],
            max_size=None,  # type: ignore[list-item]
        ) as ws:
            await ws.send(_camera_message())
            self._started.set()

            async def reader() -> None:
                async for raw in ws:
                    self.bytes_received += len(raw)
                    self.messages_received += 1

            task = asyncio.create_task(reader())
            await self._closing.wait()
            task.cancel()

    def reset_counts(self) -> None:
        self.bytes_received = 0
        self.messages_received = 0

    def close(self, timeout: float = 5.0) -> None:
        if self._loop is not None and self._closing is not None and not self._loop.is_closed():
            self._loop.call_soon_threadsafe(self._closing.set)
        self._thread.join(timeout)

    def wait_bytes(self, n: int, timeout: float = 10.0) -> bool:
        """Wait until at least ``n`` bytes arrived."""
        end = time.time() + timeout
        while time.time() < end:
            if self.bytes_received >= n:
                return True
            time.sleep(0.02)
        return False
