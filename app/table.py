"""The paper's section 6 table, recomputed by the integrator (and the same for any preset)."""

from __future__ import annotations

import csv
import io
import json
import math
from dataclasses import dataclass

import numpy as np

import physics as ph
from physics.paper import PAPER_DIGITS, PAPER_TABLE, PAPER_TIMES

from .presets import Preset, load_preset

__all__ = ["TABLE_FORMATS", "Table", "paper_table", "preset_table", "render"]

TABLE_FORMATS = ("text", "csv", "markdown", "json")
ROWS = ("x", "v", "alpha")
ROW_LABELS = {"x": "x = -cos u", "v": "v [deg]", "alpha": "alpha [deg]"}


@dataclass(frozen=True)
class Table:
    """Computed rows at times t (x, and v, alpha in degrees); ``printed`` holds the paper's
    values when the table is the paper's own."""

    title: str
    t: np.ndarray
    t_labels: tuple[str, ...]
    rows: dict[str, np.ndarray]
    printed: dict[str, tuple[float, ...]] | None = None

    def deviation(self, row: str) -> float:
        """Largest |computed - printed| in a row (the printed values are rounded)."""
        assert self.printed is not None
        return float(np.max(np.abs(self.rows[row] - np.array(self.printed[row]))))

    def reproduces(self, row: str) -> bool:
        """Whether every computed value rounds to the printed one at the printed digits."""
        assert self.printed is not None
        rounded = np.round(self.rows[row], PAPER_DIGITS[row]) + 0.0
        return bool(np.array_equal(rounded, np.array(self.printed[row])))


def _pi_label(t: float) -> str:
    k = t / (math.pi / 8)
    if abs(k - round(k)) < 1e-9:
        n, d = round(k), 8
        g = math.gcd(n, d)
        n, d = n // g, d // g
        if n == 0:
            return "0"
        num = "pi" if abs(n) == 1 else f"{abs(n)}pi"
        sign = "-" if n < 0 else ""
        return f"{sign}{num}" if d == 1 else f"{sign}{num}/{d}"
    return f"{t:.4g}"


def _rows(traj: ph.Trajectory) -> dict[str, np.ndarray]:
    return {"x": -np.cos(traj.u), "v": np.degrees(traj.v), "alpha": np.degrees(traj.alpha)}


def paper_table() -> Table:
    """The table of section 6: the gyroscope from the notes' state at t = -pi/4 ... 3 pi/4."""
    preset = load_preset("paper")
    params, state = preset.setup.build()
    traj = ph.simulate(params, state, PAPER_TIMES, model="gyroscope")
    return Table(
        title="Section 6: the geodetic (m = R = I = 1, C1 = 1, C2 = 0, C3 = sqrt 3, kappa = 0)",
        t=PAPER_TIMES,
        t_labels=tuple(_pi_label(t) for t in PAPER_TIMES),
        rows=_rows(traj),
        printed=PAPER_TABLE,
    )


def preset_table(preset: Preset) -> Table:
    """Nine columns over one translational period from the preset's t_start (as the paper's
    table runs over one period in steps of pi/8)."""
    setup = preset.setup
    params, state = setup.build()
    period = setup.period()
    t = setup.t_start + np.arange(9) * period / 8
    traj = ph.simulate(params, state, t, model=setup.model)
    return Table(title=preset.title, t=t, t_labels=tuple(f"{x:.4g}" for x in t), rows=_rows(traj))


def _fmt(row: str, x: float) -> str:
    digits = 4 if row == "x" else 3
    return f"{round(float(x), digits) + 0.0:.{digits}f}"  # + 0.0: no "-0.000"


def render(table: Table, fmt: str = "text") -> str:
    """The table as aligned text, CSV, Markdown or JSON."""
    if fmt not in TABLE_FORMATS:
        raise ValueError(f"format must be one of {', '.join(TABLE_FORMATS)}, got {fmt!r}")
    if fmt == "json":
        doc: dict[str, object] = {
            "title": table.title,
            "t": table.t.tolist(),
            "t_labels": list(table.t_labels),
            "computed": {r: table.rows[r].tolist() for r in ROWS},
        }
        if table.printed is not None:
            doc["printed"] = {r: list(table.printed[r]) for r in ROWS}
            doc["max_deviation"] = {r: table.deviation(r) for r in ROWS}
            doc["reproduced_to_printed_digits"] = {r: table.reproduces(r) for r in ROWS}
        return json.dumps(doc, indent=2)
    header = ["row", *table.t_labels]
    lines: list[list[str]] = []
    for r in ROWS:
        lines.append([f"{ROW_LABELS[r]}", *[_fmt(r, x) for x in table.rows[r]]])
        if table.printed is not None:
            lines.append([f"{ROW_LABELS[r]} (paper)", *[f"{x:g}" for x in table.printed[r]]])
    if fmt == "csv":
        buf = io.StringIO()
        w = csv.writer(buf)
        w.writerow(["t", *[repr(float(x)) for x in table.t]])
        for line in lines:
            w.writerow(line)
        return buf.getvalue()
    if fmt == "markdown":
        out = [f"**{table.title}**", "", "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
        out += ["| " + " | ".join(line) + " |" for line in lines]
        if table.printed is not None:
            out += ["", *(f"- {label}: {summary}" for label, summary in _summaries(table, "; "))]
        return "\n".join(out) + "\n"
    widths = [max(len(line[i]) for line in [header, *lines]) for i in range(len(header))]
    text = [table.title, ""]
    for line in [header, *lines]:
        text.append(
            "  ".join(
                cell.rjust(w) if i else cell.ljust(w) for i, (cell, w) in enumerate(zip(line, widths, strict=True))
            )
        )
    if table.printed is not None:
        text += ["", *(f"{label:<12} {summary}" for label, summary in _summaries(table, "   "))]
    return "\n".join(text) + "\n"


def _summaries(table: Table, sep: str) -> list[tuple[str, str]]:
    """(row label, "max |computed - paper| = ...{sep}reproduced to the printed digits: yes/NO")."""
    return [
        (
            ROW_LABELS[r],
            f"max |computed - paper| = {table.deviation(r):.4g}{sep}"
            f"reproduced to the printed digits: {'yes' if table.reproduces(r) else 'NO'}",
        )
        for r in ROWS
    ]
