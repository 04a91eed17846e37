"""The paper's seven figures (empty placeholders in its source), as data and as images.

Each figure is a :class:`FigureSpec`: curves from the closed forms, overlaid with points
from a numerical integration, so that the picture itself shows that the two agree. For
the paper's case the curves are the printed eq82a-eq84 and the points come from
physics.simulate; for a preset the curves are the general closed forms (eq69, eq71, eq72
on the ascending and descending branches) and the points come from an independent DOP853
integration of eq56 (or from physics.simulate when the orbit passes near a pole, where
the chart-based eq56 cannot follow). Rendering needs matplotlib (the ``figures`` extra).
"""

from __future__ import annotations

import math
import textwrap
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import physics as ph
from physics.internal import InternalMotion
from physics.paper import (
    PAPER_PARAMS,
    alpha_pm,
    geodesic_state,
    paper_state,
    t_geodesic,
    t_geodetic,
    v_pm,
    x_geodetic,
)
from physics.reference import integrate_eq56
from physics.translation import TranslationalMotion

from .presets import Preset
from .scene_data import ghost_state, reference_meridian

__all__ = ["FIGURE_NAMES", "FigureSpec", "Series", "paper_figures", "preset_figures", "render_figures"]

FIGURE_NAMES = (
    "fig1_t_of_x_geodesic",
    "fig2_t_of_x_geodetic",
    "fig3_v_plus_of_x",
    "fig4_v_minus_of_x",
    "fig5_small_circle_u_v",
    "fig6_alpha_plus_of_x",
    "fig7_alpha_minus_of_x",
)

CAPTIONS = (
    "The values of function t(x) for geodesics on sphere for t0 = 0: the whole range of variable x is "
    "allowed, i.e., x ∈ [−1, 1].",
    "The values of function t(x) for geodetics on sphere for t0 = 0: the range of variable x is restricted "
    "to x ∈ [−0.5, 0.5].",
    "The values of function v+(x) for geodetics on sphere for x ∈ [−0.5, 0.5]: the geodetic motion is "
    "starting and ending on the same meridian with v0 = 0.",
    "The values of function v−(x) for geodetics on sphere for x ∈ [−0.5, 0.5]: the geodetic motion is "
    "starting and ending on the same meridian with v0 = 0.",
    "In the plane of translational variables u(t) and v(t) the geodetic motion is realized as a small "
    "circle on the sphere for t ∈ [−π/4, 3π/4].",
    "The values of function α+(x) for geodetics on sphere for x ∈ [−0.5, 0.5]: the infinitesimal "
    "gyroscope is rotating all the time in the same direction.",
    "The values of function α−(x) for geodetics on sphere for x ∈ [−0.5, 0.5]: the infinitesimal "
    "gyroscope is rotating all the time in the same direction.",
)


@dataclass(frozen=True)
class Series:
    label: str
    x: np.ndarray
    y: np.ndarray


@dataclass(frozen=True)
class FigureSpec:
    """One figure: closed-form curves and integrator points (angles in degrees)."""

    name: str
    title: str
    xlabel: str
    ylabel: str
    curves: list[Series] = field(default_factory=list)
    points: list[Series] = field(default_factory=list)
    vlines: list[tuple[float, str]] = field(default_factory=list)


def _deg(a: np.ndarray) -> np.ndarray:
    return np.degrees(a)


def paper_figures(n_curve: int = 401, n_points: int = 17) -> list[FigureSpec]:
    """The seven figures of section 6 from the printed closed forms, with simulate points."""
    P = PAPER_PARAMS
    q = math.pi / 4
    geo = ph.simulate(P, geodesic_state(), np.linspace(-2 * q, 2 * q, n_points + 2)[1:-1], "gyroscope")
    first = ph.simulate(P, paper_state(), np.linspace(-q, q, n_points), "gyroscope")
    second = ph.simulate(P, paper_state(), np.linspace(q, 3 * q, n_points), "gyroscope")
    loop = ph.simulate(P, paper_state(), np.linspace(-q, 3 * q, 2 * n_points), "gyroscope")
    xg = np.linspace(-1.0, 1.0, n_curve)
    xh = np.linspace(-0.5, 0.5, n_curve)
    sim = "physics.simulate"
    t_loop = np.linspace(-q, 3 * q, n_curve)
    x_loop = x_geodetic(t_loop)
    v_loop = np.where(t_loop <= q, v_pm(x_loop, +1), v_pm(x_loop, -1))
    u_loop = np.arccos(-x_loop)
    return [
        FigureSpec(FIGURE_NAMES[0], CAPTIONS[0], "x = −cos u", "t",
                   [Series("eq82a: t = arcsin x", xg, t_geodesic(xg))], [Series(sim, geo.x, geo.t)]),
        FigureSpec(FIGURE_NAMES[1], CAPTIONS[1], "x = −cos u", "t",
                   [Series("eq82: t = arcsin(2x)/2", xh, t_geodetic(xh))], [Series(sim, first.x, first.t)]),
        FigureSpec(FIGURE_NAMES[2], CAPTIONS[2], "x = −cos u", "v [deg]",
                   [Series("eq83: v+(x), v0 = 0", xh, _deg(v_pm(xh, +1)))],
                   [Series(sim + ", t ∈ [−π/4, π/4]", first.x, _deg(first.v))]),
        FigureSpec(FIGURE_NAMES[3], CAPTIONS[3], "x = −cos u", "v [deg]",
                   [Series("eq83: v−(x), v0 = 0", xh, _deg(v_pm(xh, -1)))],
                   [Series(sim + ", t ∈ [π/4, 3π/4]", second.x, _deg(second.v))]),
        FigureSpec(FIGURE_NAMES[4], CAPTIONS[4], "v [deg]", "u [deg]",
                   [Series("eq82c with eq83: small circle", _deg(v_loop), _deg(u_loop))],
                   [Series(sim, _deg(loop.v), _deg(loop.u))], vlines=[(0.0, "geodesic: meridian v = 0 (eq82b)")]),
        FigureSpec(FIGURE_NAMES[5], CAPTIONS[5], "x = −cos u", "α [deg]",
                   [Series("eq84: α+(x), α0 = 0", xh, _deg(alpha_pm(xh, +1)))],
                   [Series(sim + ", t ∈ [−π/4, π/4]", first.x, _deg(first.alpha))]),
        FigureSpec(FIGURE_NAMES[6], CAPTIONS[6], "x = −cos u", "α [deg]",
                   [Series("eq84: α−(x), α0 = π", xh, _deg(alpha_pm(xh, -1, alpha0=math.pi)))],
                   [Series(sim + ", t ∈ [π/4, 3π/4]", second.x, _deg(second.alpha))]),
    ]  # fmt: skip


def _points(params: ph.Params, state: ph.State, t: np.ndarray, model: str) -> tuple[ph.Trajectory | np.ndarray, str]:
    """Samples of the motion at t: eq56 DOP853 when the orbit keeps away from the poles
    (independent of the closed forms), physics.simulate otherwise."""
    tm = TranslationalMotion.from_state(params, state.u, state.v, state.p_u, state.p_v, state.p_alpha)
    lo, hi = tm.x_range
    traj = ph.simulate(params, state, t, model)
    if lo > -0.98 and hi < 0.98:
        y = integrate_eq56(params, state, t, model, rtol=1e-11, atol=1e-11)
        return _as_traj(traj, y, model), "DOP853 on eq56"
    return traj, "physics.simulate (near a pole)"


def _as_traj(like: ph.Trajectory, y: np.ndarray, model: str) -> ph.Trajectory:
    names = (
        ("u", "v", "alpha", "p_u", "p_v", "p_alpha")
        if model == "gyroscope"
        else ("u", "v", "alpha", "beta", "lam", "p_u", "p_v", "p_alpha", "p_beta", "p_lam")
    )
    cols = {n: getattr(like, n) for n in ph.trajectory.COLUMNS}
    cols.update({n: y[:, i] for i, n in enumerate(names)})
    return ph.Trajectory(**cols, params=like.params, model=model, method="numerical: DOP853 on eq56")


def preset_figures(preset: Preset, n_curve: int = 301, n_points: int = 17) -> list[FigureSpec]:
    """The same seven figures for any preset, from the general closed forms."""
    setup = preset.setup
    params, state = setup.build()
    model = setup.model
    tm = TranslationalMotion.from_state(params, state.u, state.v, state.p_u, state.p_v, state.p_alpha)
    ghost = ghost_state(params, state)
    gm = TranslationalMotion.from_state(params, ghost.u, ghost.v, ghost.p_u, ghost.p_v, ghost.p_alpha)
    im = (
        InternalMotion.from_state(params, state.lam, state.p_lam, state.p_alpha, state.p_beta)
        if model == "incompressible"
        else None
    )

    def branch_x(m: TranslationalMotion, n: int) -> np.ndarray:
        lo, hi = m.x_c - m.A, m.x_c + m.A
        return np.linspace(max(lo, -1.0), min(hi, 1.0), n)

    def alpha_of(m: TranslationalMotion, x: np.ndarray, branch: int) -> np.ndarray:
        t = m.t_of_x(x, branch)
        a = state.alpha + m.alpha_tr_of_x(x, branch)
        if im is None:
            return a + state.p_alpha * t / params.I
        order = np.argsort(t)
        internal = np.empty_like(t)
        internal[order] = im.evaluate(t[order])[2]
        return a + internal

    def t_branch(m: TranslationalMotion, branch: int, n: int) -> np.ndarray:
        theta = np.linspace(-0.5 * math.pi, 0.5 * math.pi, n) + (0.0 if branch == 1 else math.pi)
        return (theta - m.theta0) / m.omega

    xs = branch_x(tm, n_curve)
    xg = branch_x(gm, n_curve)
    t_up, t_down = t_branch(tm, 1, n_points), t_branch(tm, -1, n_points)
    t_up, t_down = np.unique(t_up), np.unique(t_down)
    up, src = _points(params, state, t_up, model)
    down, _ = _points(params, state, t_down, model)
    g_pts, gsrc = _points(params, ghost, np.unique(t_branch(gm, 1, n_points + 2)[1:-1]), "gyroscope")
    t_loop = setup.t_start + np.linspace(0.0, 2 * math.pi / tm.omega, n_curve)
    loop_pts, lsrc = _points(
        params, state, setup.t_start + np.linspace(0.0, 2 * math.pi / tm.omega, 2 * n_points), model
    )
    v_loop, _ = tm.angles(t_loop)
    v_ref = float(np.degrees(reference_meridian(tm, ph.simulate(params, state, t_loop, model))))
    name = preset.title
    return [
        FigureSpec(FIGURE_NAMES[0], f"{name}: t(x) of the geodesic from the same point and velocity (C3 = 0), eq69",
                   "x = −cos u", "t", [Series("closed form t(x), ascending branch", xg, gm.t_of_x(xg, 1))],
                   [Series(gsrc, g_pts.x, g_pts.t)]),
        FigureSpec(FIGURE_NAMES[1], f"{name}: t(x) (eq69), ascending branch", "x = −cos u", "t",
                   [Series("closed form t(x)", xs, tm.t_of_x(xs, 1))], [Series(src, up.x, up.t)]),
        FigureSpec(FIGURE_NAMES[2], f"{name}: v(x) on the ascending branch (eq71)", "x = −cos u", "v [deg]",
                   [Series("closed form v(x)", xs, _deg(tm.v_of_x(xs, 1)))], [Series(src, up.x, _deg(up.v))]),
        FigureSpec(FIGURE_NAMES[3], f"{name}: v(x) on the descending branch (eq71)", "x = −cos u", "v [deg]",
                   [Series("closed form v(x)", xs, _deg(tm.v_of_x(xs, -1)))], [Series(src, down.x, _deg(down.v))]),
        FigureSpec(FIGURE_NAMES[4], f"{name}: the orbit in the (u, v) plane over one period", "v [deg]", "u [deg]",
                   [Series("closed form (eq69, eq71)", _deg(v_loop), _deg(tm.u(t_loop)))],
                   [Series(lsrc, _deg(loop_pts.v), _deg(loop_pts.u))],
                   vlines=[(v_ref, f"reference meridian v = {v_ref:.1f}°")]),
        FigureSpec(FIGURE_NAMES[5], f"{name}: α(x) on the ascending branch (eq72"
                   + (", internal part integrated)" if im else ", eq81)"), "x = −cos u", "α [deg]",
                   [Series("closed form α(x)", xs, _deg(alpha_of(tm, xs, 1)))], [Series(src, up.x, _deg(up.alpha))]),
        FigureSpec(FIGURE_NAMES[6], f"{name}: α(x) on the descending branch (eq72"
                   + (", internal part integrated)" if im else ", eq81)"), "x = −cos u", "α [deg]",
                   [Series("closed form α(x)", xs, _deg(alpha_of(tm, xs, -1)))],
                   [Series(src, down.x, _deg(down.alpha))]),
    ]  # fmt: skip


def render_figures(specs: list[FigureSpec], out_dir: str | Path, svg: bool = False) -> list[Path]:
    """Draw each figure to ``out_dir/<name>.png`` (and .svg); returns the files written."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise ValueError('matplotlib is needed for the figures: pip install -e ".[figures]"') from None
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for spec in specs:
        fig, ax = plt.subplots(figsize=(6.4, 4.8), dpi=120)
        for c in spec.curves:
            ax.plot(c.x, c.y, "-", lw=2.0, color="#1f4e9c", label=c.label)
        for p in spec.points:
            ax.plot(p.x, p.y, "o", ms=5, mfc="none", mec="#d1452b", mew=1.5, label=f"points: {p.label}")
        for x0, label in spec.vlines:
            ax.axvline(x0, color="0.2", lw=1.2, ls="--", label=label)
        ax.set_xlabel(spec.xlabel)
        ax.set_ylabel(spec.ylabel)
        ax.set_title("\n".join(textwrap.wrap(spec.title, 70)), fontsize=9)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="best")
        if spec.name == FIGURE_NAMES[4]:
            ax.invert_yaxis()  # north (u = 0) up
            ax.set_aspect("equal", adjustable="datalim")
        fig.tight_layout()
        for ext in (".png", ".svg") if svg else (".png",):
            path = out / f"{spec.name}{ext}"
            fig.savefig(path)
            written.append(path)
        plt.close(fig)
    return written
