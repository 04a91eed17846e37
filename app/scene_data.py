"""What the viewer draws for one computed motion, precomputed as arrays (no server).

A :class:`Motion` holds the trajectory of the body (and of its ghost geodesic), the
per-sample body frame and positions, and answers "where is everything at time t" by
linear interpolation between samples, re-normalised onto the sphere.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

import physics as ph
from physics.translation import TranslationalMotion

from .geometry import body_axes, great_circle, time_colors
from .setup import Setup

__all__ = ["Motion", "Pose", "compute_motion", "ghost_state", "reference_meridian"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Pose:
    """The body at one instant: point on the sphere, frame (a1, a2, a3 = -n), shape."""

    t: float
    position: Array
    a1: Array
    a2: Array
    a3: Array
    lam: float
    beta: float
    index: int


@dataclass(frozen=True)
class Motion:
    setup: Setup
    traj: ph.Trajectory
    ghost: ph.Trajectory | None
    singular: ph.SingularMotion | None
    period: float
    x_range: tuple[float, float]
    reference_v: float
    a1: Array
    a2: Array
    ghost_a1: Array | None
    ghost_a2: Array | None
    constants: ph.Constants
    trail_segments: Array  # (N - 1, 2, 3) float32, lifted a little above the sphere
    trail_colors: NDArray[np.uint8]  # (N - 1, 2, 3), coloured by time
    ghost_segments: Array | None
    ghost_colors: NDArray[np.uint8] | None
    note: str = ""

    @property
    def t0(self) -> float:
        return float(self.traj.t[0])

    @property
    def t1(self) -> float:
        return float(self.traj.t[-1])

    def reference_segments(self) -> Array:
        """The reference meridian (eq82b) through v = reference_v, as segments."""
        return great_circle(self.reference_v, self.setup.R)

    def pose(self, t: float, ghost: bool = False) -> Pose:
        """The body (or the ghost) at time t, interpolated; t is clipped to the samples."""
        traj = self.ghost if ghost else self.traj
        a1s, a2s = (self.ghost_a1, self.ghost_a2) if ghost else (self.a1, self.a2)
        assert traj is not None and a1s is not None and a2s is not None
        ts = traj.t
        t = float(np.clip(t, ts[0], ts[-1]))
        i = int(np.clip(np.searchsorted(ts, t, side="right") - 1, 0, len(ts) - 1))
        j = min(i + 1, len(ts) - 1)
        f = 0.0 if j == i else (t - ts[i]) / (ts[j] - ts[i])
        pos = (1 - f) * traj.position[i] + f * traj.position[j]
        n = pos / np.linalg.norm(pos)
        a1 = (1 - f) * a1s[i] + f * a1s[j]
        a1 = a1 - (a1 @ n) * n
        a1 = a1 / np.linalg.norm(a1)
        a3 = -n
        a2 = np.cross(a3, a1)
        lam = (1 - f) * traj.lam[i] + f * traj.lam[j]
        beta = (1 - f) * traj.beta[i] + f * traj.beta[j]
        return Pose(t, n * self.setup.R, a1, a2, a3, float(lam), float(beta), i)


def reference_meridian(tm: TranslationalMotion, traj: ph.Trajectory) -> float:
    """The longitude of the reference geodesic (eq82b): the paper compares its geodetic with
    the meridian through the orbit's turning point x_min (v = 0 there). When the orbit has
    no such turning point (it falls into the north pole first), the sample nearest to the
    north pole stands in."""
    if tm.x_c - tm.A > -1.0 and tm.north.N >= 0.0:
        t_min = (-0.5 * math.pi - tm.theta0) / tm.omega
        return float(tm.angles(np.array([t_min]))[0][0])
    return float(traj.v[int(np.argmin(traj.u))])


def ghost_state(params: ph.Params, state: ph.State) -> ph.State:
    """The no-spin body from the same point with the same velocity (C3 = 0): p_alpha = 0
    and p_v + cos u p_alpha kept, so that du/dt and dv/dt are unchanged (eq47-eq48)."""
    return ph.State(
        u=state.u,
        v=state.v,
        alpha=state.alpha,
        p_u=state.p_u,
        p_v=state.p_v + math.cos(state.u) * state.p_alpha,
        p_alpha=0.0,
    )


def compute_motion(setup: Setup, samples: int = 1500) -> Motion:
    """Build and simulate ``setup`` over its time window (ValueError when no motion exists).

    A motion that runs into a singularity keeps the samples before it (``singular`` set);
    with fewer than two such samples it is an error.
    """
    params, state = setup.build(lam0_nearest=True)
    note = ""
    if setup.model == "incompressible" and state.lam != setup.lam0:
        note = (
            f"λ0 = {setup.lam0:.4g} is not reachable with these constants (P(cosh 2λ0) < 0, eq70); "
            f"starting from the nearest turning point λ0 = {state.lam:.4g}"
        )
        setup = setup.with_(lam0=state.lam)
    c = ph.constants(params, state, setup.model)
    period = 2 * math.pi * params.mR2 / math.sqrt(c.A3)
    t = setup.t_start + np.linspace(0.0, setup.periods * period, samples)
    singular = None
    try:
        traj = ph.simulate(params, state, t, setup.model)
    except ph.SingularMotion as err:
        if err.trajectory is None or len(err.trajectory) < 2:
            raise ValueError(f"{err} (nothing to show before it)") from None
        traj, singular = err.trajectory, err
    ghost = None
    try:
        ghost = ph.simulate(params, ghost_state(params, state), traj.t, "gyroscope")
    except ph.SingularMotion:
        ghost = None  # the ghost would fall into a pole: do not show it
    tm = TranslationalMotion.from_state(params, state.u, state.v, state.p_u, state.p_v, state.p_alpha)
    reference_v = reference_meridian(tm, traj)
    a1, a2, _ = body_axes(traj.u, traj.v, traj.alpha)
    g1 = g2 = None
    if ghost is not None:
        g1, g2, _ = body_axes(ghost.u, ghost.v, ghost.alpha)
    segs, cols = _segments(traj.position, time_colors(traj.t, traj.t[0], traj.t[-1]))
    gsegs = gcols = None
    if ghost is not None:
        gsegs, gcols = _segments(ghost.position, np.broadcast_to(np.array(GHOST_COLOR, np.uint8), ghost.position.shape))
    return Motion(
        setup, traj, ghost, singular, period, tm.x_range, reference_v, a1, a2, g1, g2, c, segs, cols, gsegs, gcols, note
    )


GHOST_COLOR = (85, 90, 110)
#: trails are drawn this fraction of R above the surface
TRAIL_LIFT = 0.002


def _segments(points: Array, colors: NDArray[np.uint8]) -> tuple[Array, NDArray[np.uint8]]:
    """Polyline through ``points`` as (N - 1, 2, 3) float32 segments with per-vertex colours."""
    p = (points * (1.0 + TRAIL_LIFT)).astype(np.float32)
    return np.stack([p[:-1], p[1:]], axis=1), np.stack([colors[:-1], colors[1:]], axis=1).astype(np.uint8)
