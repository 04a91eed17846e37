"""geodetics figures: seven images whose plotted data matches the closed forms."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from app.figures import FIGURE_NAMES, paper_figures, preset_figures
from app.presets import list_presets, load_preset
from physics.paper import alpha_pm, t_geodesic, t_geodetic, v_pm, x_geodetic


def test_command_writes_seven_nonempty_images(tmp_path: Path) -> None:
    out = subprocess.run(
        [sys.executable, "-m", "app.cli", "figures", "--out", str(tmp_path), "--svg"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0, out.stderr
    for name in FIGURE_NAMES:
        png, svg = tmp_path / f"{name}.png", tmp_path / f"{name}.svg"
        assert png.stat().st_size > 10_000 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name
        assert svg.stat().st_size > 10_000 and b"<svg" in svg.read_bytes()[:500], name


def test_paper_figure_data_matches_closed_forms() -> None:
    specs = {s.name: s for s in paper_figures()}
    assert list(specs) == list(FIGURE_NAMES)
    f1, f2 = specs["fig1_t_of_x_geodesic"], specs["fig2_t_of_x_geodetic"]
    # curves are the printed closed forms
    assert np.allclose(f1.curves[0].y, t_geodesic(f1.curves[0].x), atol=0)
    assert f1.curves[0].x.min() == -1 and f1.curves[0].x.max() == 1
    assert f2.curves[0].x.min() == -0.5 and f2.curves[0].x.max() == 0.5
    # integrator points lie on them (1e-8: the promised accuracy of simulate)
    for spec, fn in ((f1, t_geodesic), (f2, t_geodetic)):
        p = spec.points[0]
        assert np.max(np.abs(p.y - fn(p.x))) < 1e-7  # t(x) is steep at |x| -> 1: 1e-8 in x is ~1e-7 in t
    for name, sign, a0 in (("fig3_v_plus_of_x", 1, 0.0), ("fig4_v_minus_of_x", -1, 0.0)):
        p = specs[name].points[0]
        inner = 1 - 4 * p.x**2 > 1e-6
        assert np.max(np.abs(p.y[inner] - np.degrees(v_pm(p.x[inner], sign, a0)))) < 1e-6
    for name, sign, a0 in (("fig6_alpha_plus_of_x", 1, 0.0), ("fig7_alpha_minus_of_x", -1, math.pi)):
        s = specs[name]
        assert np.allclose(s.curves[0].y, np.degrees(alpha_pm(s.curves[0].x, sign, a0)))
        p = s.points[0]
        inner = 1 - 4 * p.x**2 > 1e-6
        assert np.max(np.abs(p.y[inner] - np.degrees(alpha_pm(p.x[inner], sign, a0)))) < 1e-6
    f5 = specs["fig5_small_circle_u_v"]
    # the small circle: u in [60, 120] degrees, v in [-30, 30] degrees, centred on (90, 0)
    c = f5.curves[0]
    assert c.y.min() == pytest.approx(60, abs=1e-6) and c.y.max() == pytest.approx(120, abs=1e-3)
    assert c.x.min() == pytest.approx(-30, abs=1e-3) and c.x.max() == pytest.approx(30, abs=1e-6)
    pts = f5.points[0]
    assert (
        np.max(np.abs(np.cos(np.radians(pts.y)) + x_geodetic(np.linspace(-math.pi / 4, 3 * math.pi / 4, pts.x.size))))
        < 1e-9
    )


@pytest.mark.parametrize("name", list_presets())
def test_preset_figure_points_on_curves(name: str) -> None:
    """For every preset, the integrator points (eq56 DOP853 away from poles) lie on the
    closed-form curves (compared by interpolating the dense curve: error ~ (dx)^2 f'')."""
    for spec in preset_figures(load_preset(name), n_curve=2001):
        if spec.name == "fig5_small_circle_u_v":
            continue
        c, p = spec.curves[0], spec.points[0]
        order = np.argsort(c.x)
        # keep off the turning points, where the curves have a vertical tangent
        span = c.x.max() - c.x.min()
        inner = (p.x > c.x.min() + 0.02 * span) & (p.x < c.x.max() - 0.02 * span)
        y = np.interp(p.x[inner], c.x[order], c.y[order])
        scale = max(1.0, np.abs(c.y).max())
        assert np.max(np.abs(y - p.y[inner])) < 1e-3 * scale, (name, spec.name)
