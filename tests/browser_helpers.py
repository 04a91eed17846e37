"""Driving the viewer in a real headless Chromium (Debian's /usr/bin/chromium) with Playwright.

Software WebGL flags (see DEVELOPERS.md): --use-angle=swiftshader --enable-unsafe-swiftshader;
--disable-background-networking keeps Chromium off this machine's closed network.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

CHROMIUM_ARGS = [
    "--no-sandbox",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--disable-background-networking",
    "--disable-component-update",
    "--no-first-run",
]


def chromium_path() -> str | None:
    """The Chromium binary, or None if it is not installed."""
    for cand in (os.environ.get("GEODETICS_CHROMIUM"), "/usr/bin/chromium", shutil.which("chromium")):
        if cand and Path(cand).exists():
            return cand
    return None


def launch(playwright):  # type: ignore[no-untyped-def]
    path = chromium_path()
    if path is None:
        raise RuntimeError("Chromium is not installed: apt-get install -y chromium")
    return playwright.chromium.launch(executable_path=path, args=CHROMIUM_ARGS)


def open_viewer(browser, port: int, width: int = 1100, height: int = 750):  # type: ignore[no-untyped-def]
    """A new tab on the viewer, once its control panel is there. Software WebGL is slow and
    two tabs share two cores with the test run: allow a generous 90 s."""
    page = browser.new_page(viewport={"width": width, "height": height})
    page.goto(f"http://127.0.0.1:{port}", timeout=90_000)
    page.wait_for_selector("text=Energy split", timeout=90_000)
    return page


def number_input(page, label: str):  # type: ignore[no-untyped-def]
    """The number box next to the slider labelled ``label``."""
    xpath = (
        f"//label[normalize-space(text())='{label}']"
        "/ancestor::div[contains(@class,'mantine-Flex-root')][1]//input[@inputmode='decimal']"
    )
    return page.locator(f"xpath={xpath}").first


def slider_disabled(page, label: str) -> bool:  # type: ignore[no-untyped-def]
    """Whether the slider labelled ``label`` is disabled (aria-disabled on its thumb)."""
    xpath = (
        f"//label[normalize-space(text())='{label}']"
        "/ancestor::div[contains(@class,'mantine-Flex-root')][1]//div[@role='slider']"
    )
    return page.locator(f"xpath={xpath}").first.get_attribute("aria-disabled") == "true"


def set_number(page, label: str, value: str) -> None:  # type: ignore[no-untyped-def]
    box = number_input(page, label)
    box.click()
    box.fill(value)
    box.press("Enter")
    box.blur()


def dismiss_notifications(page) -> None:  # type: ignore[no-untyped-def]
    """Close viser's 'software WebGL' notice so that it does not cover the scene."""
    page.wait_for_timeout(300)
    page.evaluate("document.querySelectorAll('.mantine-Notification-root').forEach(e => e.style.display = 'none')")


def canvas_png(page) -> bytes:  # type: ignore[no-untyped-def]
    return page.locator("canvas").first.screenshot()
