"""Fixtures shared by the viewer tests: a running viewer on a free port, a browser."""

from __future__ import annotations

import os
import socket
from collections.abc import Iterator

import pytest

from app.viewer import Viewer

from .browser_helpers import chromium_path, launch


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture
def viewer() -> Iterator[Viewer]:
    v = Viewer(port=free_port())
    v.start()
    try:
        yield v
    finally:
        v.stop()


@pytest.fixture(scope="module")
def browser():  # type: ignore[no-untyped-def]
    if chromium_path() is None:
        reason = "Chromium is not installed (apt-get install -y chromium): browser tests need it"
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail(reason + " -- in CI this is an error, not a skip")
        pytest.skip(reason)
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = launch(p)
        try:
            yield b
        finally:
            b.close()
