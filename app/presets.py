"""Presets: human-editable TOML files in assets/presets, loaded by one function that the
viewer, the command line and the tests share.

A preset file has top-level ``title``, ``explanation`` and ``model``, and tables
``[constants]`` (C1, C2, C3 or split, C4, kappa1..3, sigma1..3, lam0, m, R, I),
``[start]`` (phase_deg, v0_deg, alpha0_deg, beta0_deg: where on the orbit at t = 0) and
``[window]`` (t_start, periods: the time span shown) and optionally ``[display]``
(body_size: the drawn radius eps of the body as a fraction of R). Angles in degrees.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

from .setup import Setup

__all__ = ["PRESET_DIR", "Preset", "PresetError", "list_presets", "load_preset", "preset_to_toml"]

PRESET_DIR = Path(__file__).resolve().parents[1] / "assets" / "presets"

#: the constants a preset may set, in the order preset files list them
CONSTANT_KEYS = ("C1", "C2", "C3", "C4", "kappa1", "kappa2", "kappa3", "sigma1", "sigma2", "sigma3",
                 "lam0", "m", "R", "I")  # fmt: skip
_CONSTANTS = {*CONSTANT_KEYS, "split"}
_START = {"phase_deg": "phase", "v0_deg": "v0", "alpha0_deg": "alpha0", "beta0_deg": "beta0"}
_WINDOW = {"t_start", "periods"}
_DISPLAY = {"body_size"}
_TOP = {"title", "explanation", "model", "constants", "start", "window", "display"}
#: default drawn body radius (fraction of R) and its allowed range
BODY_SIZE = 0.12
BODY_SIZE_RANGE = (0.01, 0.3)


class PresetError(ValueError):
    """A preset file that cannot be used; the message names the file, the key and what was expected."""


@dataclass(frozen=True)
class Preset:
    name: str
    title: str
    explanation: str
    setup: Setup
    path: Path
    body_size: float = BODY_SIZE


def _num(path: Path, key: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise PresetError(f"{path}: key '{key}' must be a number, got {value!r}")
    return float(value)


def _resolve(name_or_path: str | Path) -> Path:
    p = Path(name_or_path)
    if p.suffix == ".toml" or p.exists():
        if not p.exists():
            raise PresetError(f"{p}: no such preset file")
        return p
    cand = PRESET_DIR / f"{name_or_path}.toml"
    if not cand.exists():
        raise PresetError(f"unknown preset {str(name_or_path)!r}; known presets: {', '.join(list_presets())}")
    return cand


def load_preset(name_or_path: str | Path) -> Preset:
    """Load a preset by name (a file in assets/presets) or by path to a TOML file."""
    path = _resolve(name_or_path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as err:
        raise PresetError(f"{path}: not valid TOML ({err})") from None
    for key in data:
        if key not in _TOP:
            raise PresetError(f"{path}: unknown key '{key}' (expected one of {sorted(_TOP)})")
    for key in ("title", "explanation", "model"):
        if not isinstance(data.get(key), str):
            raise PresetError(f"{path}: key '{key}' must be a string")
    model = data["model"]
    if model not in ("gyroscope", "incompressible"):
        raise PresetError(f"{path}: key 'model' must be 'gyroscope' or 'incompressible', got {model!r}")
    values: dict[str, object] = {"model": model}
    display: dict[str, float] = {}
    for table, allowed in (
        ("constants", _CONSTANTS),
        ("start", set(_START)),
        ("window", _WINDOW),
        ("display", _DISPLAY),
    ):
        section = data.get(table, {})
        if not isinstance(section, dict):
            raise PresetError(f"{path}: '{table}' must be a table")
        for key, value in section.items():
            if key not in allowed:
                raise PresetError(f"{path}: unknown key '{table}.{key}' (expected one of {sorted(allowed)})")
            x = _num(path, f"{table}.{key}", value)
            if table == "start":
                values[_START[key]] = math.radians(x)
            elif table == "display":
                lo, hi = BODY_SIZE_RANGE
                if not lo <= x <= hi:
                    raise PresetError(f"{path}: key 'display.{key}' must lie in [{lo:g}, {hi:g}], got {x!r}")
                display[key] = x
            else:
                values[key] = x
    if model == "gyroscope" and "split" in values and "C3" in values:
        raise PresetError(f"{path}: give 'constants.C3' or 'constants.split' for a gyroscope, not both")
    split = values.get("split")
    try:
        setup = Setup(**{k: v for k, v in values.items() if k != "split"})  # type: ignore[arg-type]
        if model == "gyroscope" and split is not None:
            setup = setup.with_(C3=setup.gyroscope_C3_for_split(float(split)))  # type: ignore[arg-type]
        if model == "gyroscope":
            setup = setup.with_(split=setup.gyroscope_split())
        elif split is not None:
            setup = setup.with_(split=split)
    except ValueError as err:
        raise PresetError(f"{path}: {err}") from None
    return Preset(
        name=path.stem,
        title=data["title"],
        explanation=data["explanation"].strip(),
        setup=setup,
        path=path,
        body_size=display.get("body_size", BODY_SIZE),
    )


def list_presets() -> list[str]:
    """Names of the presets shipped in assets/presets, the paper's first."""
    names = sorted(p.stem for p in PRESET_DIR.glob("*.toml"))
    return sorted(names, key=lambda n: (n != "paper", n))


def preset_to_toml(setup: Setup, title: str, explanation: str, body_size: float = BODY_SIZE) -> str:
    """A preset file for ``setup`` (loads back with :func:`load_preset`)."""
    c = {k: getattr(setup, k) for k in CONSTANT_KEYS}
    if setup.model == "incompressible":
        c["split"] = setup.split
    lines = [
        f"title = {_q(title)}",
        f'explanation = """\n{explanation.strip()}\n"""',
        f'model = "{setup.model}"',
        "",
        "[constants]",
        *[f"{k} = {v!r}" for k, v in c.items()],
        "",
        "[start]",
        *[f"{k} = {math.degrees(getattr(setup, attr))!r}" for k, attr in _START.items()],
        "",
        "[window]",
        f"t_start = {setup.t_start!r}",
        f"periods = {setup.periods!r}",
        "",
        "[display]",
        f"body_size = {body_size!r}",
        "",
    ]
    return "\n".join(lines)


def _q(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'
