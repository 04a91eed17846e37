"""The viewer's "Paper" tab: the section 6 table computed live next to the printed values,
and the figures of the current case as small uPlot charts (data from app.figures)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import viser
import viser.uplot

from .figures import FIGURE_NAMES, FigureSpec, paper_figures, preset_figures
from .presets import Preset
from .setup import Setup
from .table import Table, paper_table, preset_table

__all__ = ["PaperContent", "PaperPanel", "compute_paper_content", "uplot_data"]

#: the figures shown as charts (figure 5, the orbit in the (u, v) plane, is the 3D view)
CHARTED = tuple(n for n in FIGURE_NAMES if n != "fig5_small_circle_u_v")


@dataclass(frozen=True)
class PaperContent:
    table: Table | None
    figures: list[FigureSpec]
    is_paper: bool
    message: str = ""  # why there is no table (e.g. the motion is singular within a period)


def compute_paper_content(setup: Setup, paper_setup: Setup) -> PaperContent:
    """The table and figures for ``setup`` (the paper's own when it is the paper's case)."""
    if setup == paper_setup:
        return PaperContent(paper_table(), paper_figures(n_curve=201, n_points=13), True)
    preset = Preset(name="current", title="current case", explanation="", setup=setup, path=Path("."))
    try:
        return PaperContent(preset_table(preset), preset_figures(preset, n_curve=201, n_points=13), False)
    except ValueError as err:  # e.g. SingularMotion within the period the table spans
        return PaperContent(None, [], False, message=str(err))


def table_markdown(table: Table) -> str:
    """A compact Markdown table: t, then x, v, alpha (computed, and printed when known)."""
    head = "| t | x | v [°] | α [°] |" + (" x paper | v paper | α paper |" if table.printed else "")
    sep = "|---|---|---|---|" + ("---|---|---|" if table.printed else "")
    lines = [head, sep]
    for k, label in enumerate(table.t_labels):
        x, v, a = (table.rows[r][k] for r in ("x", "v", "alpha"))
        x, v, a = round(float(x), 4) + 0.0, round(float(v), 3) + 0.0, round(float(a), 3) + 0.0  # no "-0.000"
        row = f"| {label} | {x:.4f} | {v:.3f} | {a:.3f} |"
        if table.printed:
            row += " " + " | ".join(f"{table.printed[r][k]:g}" for r in ("x", "v", "alpha")) + " |"
        lines.append(row)
    out = "\n".join(lines)
    if table.printed:
        dev = ", ".join(f"{r}: {table.deviation(r):.3g}" for r in ("x", "v", "alpha"))
        ok = all(table.reproduces(r) for r in ("x", "v", "alpha"))
        out += f"\n\nLargest |computed − printed|: {dev}. " + (
            "Every value rounds to the printed one." if ok else "**Some values do not round to the printed ones.**"
        )
    return out


def uplot_data(spec: FigureSpec) -> tuple[tuple[np.ndarray, np.ndarray, np.ndarray], tuple[int, ...]]:
    """uPlot needs one x array for all series and finite values: on the sorted union of
    the curve's and the points' x, the curve is filled in by linear interpolation between
    its (dense) samples and the points series by the curve; the returned indices are the
    real points (drawn as markers, the series itself has no line)."""
    cx, cy = spec.curves[0].x, spec.curves[0].y
    px, py = spec.points[0].x, spec.points[0].y
    order_c = np.argsort(cx, kind="stable")
    cx, cy = cx[order_c], cy[order_c]
    x = np.concatenate([cx, px])
    is_point = np.concatenate([np.zeros(cx.size, bool), np.ones(px.size, bool)])
    order = np.argsort(x, kind="stable")
    x, is_point = x[order], is_point[order]
    yc = np.interp(x, cx, cy)
    yp = yc.copy()
    yp[is_point] = py[np.argsort(px, kind="stable")]
    return (x, yc, yp), tuple(int(i) for i in np.flatnonzero(is_point))


class PaperPanel:
    """Markdown table + one small chart per figure, built once and updated in place."""

    def __init__(self, gui: viser.GuiApi) -> None:
        self.md_title = gui.add_markdown("")
        self.md_table = gui.add_markdown("")
        self.charts: dict[str, Any] = {}
        for name in CHARTED:
            self.charts[name] = gui.add_uplot(
                data=(np.zeros(2), np.zeros(2), np.zeros(2)),
                series=_series(()),
                title=name,
                aspect=1.5,
                scales={"x": viser.uplot.Scale(time=False)},
            )
        gui.add_markdown(
            "Figure 5 (the orbit in the (u, v) plane) is the 3D view; `geodetics figures` draws all seven."
        )

    def show(self, content: PaperContent) -> None:
        if content.table is None:
            self.md_title.content = f"**No table and figures for the current case:** {content.message}"
            self.md_table.content = ""
            return
        t = content.table
        self.md_title.content = (
            "**Section 6 table, recomputed** (the paper's printed values beside)"
            if content.is_paper
            else "**Table of the current case** (nine times over one period; the paper's table is for its own case)"
        )
        self.md_table.content = table_markdown(t)
        for spec in content.figures:
            if spec.name in self.charts:
                h = self.charts[spec.name]
                data, points = uplot_data(spec)
                h.series = _series(points)
                h.data = data
                h.title = _short(spec.title)


def _series(points: tuple[int, ...]) -> tuple[viser.uplot.Series, ...]:
    return (
        viser.uplot.Series(label="x"),
        viser.uplot.Series(label="closed form", stroke="#1f4e9c", width=2),
        viser.uplot.Series(
            label="integrator",
            stroke="#d1452b",
            width=0,
            points=viser.uplot.Series_Points(show=True, size=7, filter=points),
        ),
    )


def _short(title: str, n: int = 90) -> str:
    return title if len(title) <= n else title[: n - 1] + "…"
