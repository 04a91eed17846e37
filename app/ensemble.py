"""The Ensemble mode: N bodies started from a spread around the current case (the paper's
spot of oil on the ocean), computed at once with physics.simulate_batch and drawn with two
batched scene objects (one instanced disc mesh, one set of line segments for the material
marks), whatever N is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import viser
from numpy.typing import NDArray

import physics as ph

from .geometry import body_axes, disc_mesh, quat_from_matrix
from .setup import Setup

__all__ = [
    "BODIES_RANGE",
    "FRAMES",
    "SPREAD_RANGE",
    "EnsembleData",
    "EnsembleView",
    "compute_ensemble",
    "ensemble_states",
]

Array = NDArray[np.float64]

#: number of bodies the control allows
BODIES_RANGE = (1, 2000)
#: the spread control: 1 means position offsets of ~0.2 rad and internal offsets of ~30 %
SPREAD_RANGE = (0.0, 1.0)
#: samples of the ensemble's time window (the animation interpolates nothing: nearest sample)
FRAMES = 300
#: the ensemble's discs are drawn at this fraction of the main body's size
SIZE = 0.35
LIFT = 0.003


def ensemble_states(setup: Setup, n: int, spread: float, seed: int = 0) -> tuple[ph.Params, list[ph.State]]:
    """The current case's state and n - 1 neighbours: u, v offset by ~0.2 spread rad (a
    patch on the sphere), p_u and the internal state (lam, p_lam) by ~30 % spread."""
    if not (BODIES_RANGE[0] <= n <= BODIES_RANGE[1]):
        raise ValueError(f"bodies must lie in [{BODIES_RANGE[0]}, {BODIES_RANGE[1]}], got {n!r}")
    if not (SPREAD_RANGE[0] <= spread <= SPREAD_RANGE[1]):
        raise ValueError(f"spread must lie in [{SPREAD_RANGE[0]:g}, {SPREAD_RANGE[1]:g}], got {spread!r}")
    params, state = setup.build(lam0_nearest=True)
    rng = np.random.default_rng(seed)
    z = rng.standard_normal((n, 5))
    z[0] = 0.0  # body 0 is the current case itself
    out = []
    for k in range(n):
        u = float(np.clip(state.u + 0.2 * spread * z[k, 0], 1e-3, math.pi - 1e-3))
        s = replace(state, u=u, v=state.v + 0.2 * spread * z[k, 1], p_u=state.p_u * (1 + 0.3 * spread * z[k, 2]))
        if setup.model == "incompressible":
            s = replace(
                s,
                lam=state.lam * math.exp(0.3 * spread * z[k, 3]),
                p_lam=state.p_lam + 0.3 * spread * z[k, 4] * max(abs(state.p_lam), 0.1),
            )
        out.append(s)
    return params, out


@dataclass(frozen=True)
class EnsembleData:
    """The ensemble sampled at FRAMES times (arrays indexed [frame, body])."""

    t: Array  # (T,)
    positions: NDArray[np.float32]  # (T, N, 3)
    wxyz: NDArray[np.float32]  # (T, N, 4)
    stretch: NDArray[np.float32]  # (T, N, 3): e^lam, e^-lam, 1 (zero for bodies past a singularity)
    mark: NDArray[np.float32]  # (T, N, 3): the material mark D(lam) R(beta)^-1 (1, 0) in R^3, unit eps
    spread_deg: Array  # (T,) RMS angle of the bodies from their mean direction [deg]
    alive: NDArray[np.int_]  # (T,) bodies not yet past a singularity
    method: str

    @property
    def n(self) -> int:
        return int(self.positions.shape[1])

    def frame(self, t: float) -> int:
        """Index of the sample nearest to t (clipped to the window)."""
        return int(
            np.clip(
                np.rint((t - self.t[0]) / max(self.t[-1] - self.t[0], 1e-12) * (self.t.size - 1)), 0, self.t.size - 1
            )
        )


def compute_ensemble(setup: Setup, t0: float, t1: float, n: int, spread: float, frames: int = FRAMES) -> EnsembleData:
    """Simulate the ensemble of :func:`ensemble_states` on [t0, t1] at ``frames`` samples."""
    params, states = ensemble_states(setup, n, spread)
    t = np.linspace(t0, t1, frames)
    bt = ph.simulate_batch(params, states, t, setup.model)
    ok = bt.valid.T  # (T, N)
    u, v, al = (np.where(bt.valid, x, 0.0).T for x in (bt.u, bt.v, bt.alpha))
    lam, be = (np.where(bt.valid, x, 0.0).T for x in (bt.lam, bt.beta))
    a1, a2, a3 = body_axes(u, v, al)
    pos = -a3 * params.R
    stretch = np.stack([np.exp(lam), np.exp(-lam), np.ones_like(lam)], axis=-1) * ok[..., None]
    mark = (np.exp(lam) * np.cos(-be))[..., None] * a1 + (np.exp(-lam) * np.sin(-be))[..., None] * a2
    mark *= ok[..., None]
    # spread: RMS angle from the mean direction of the bodies still alive
    nrm = np.where(ok[..., None], -a3, 0.0)
    mean = nrm.sum(axis=1)
    mean /= np.maximum(np.linalg.norm(mean, axis=-1, keepdims=True), 1e-300)
    ang = np.arccos(np.clip(np.einsum("tnk,tk->tn", -a3, mean), -1.0, 1.0))
    alive = ok.sum(axis=1)
    spread_deg = np.degrees(
        np.sqrt(np.where(alive > 0, (np.where(ok, ang, 0.0) ** 2).sum(axis=1) / np.maximum(alive, 1), 0.0))
    )
    return EnsembleData(
        t=t,
        positions=pos.astype(np.float32),
        wxyz=quat_from_matrix(np.stack([a1, a2, a3], axis=-1)).astype(np.float32),
        stretch=stretch.astype(np.float32),
        mark=mark.astype(np.float32),
        spread_deg=spread_deg,
        alive=alive,
        method=bt.method,
    )


class EnsembleView:
    """The ensemble's scene objects in one client's scene: a batched disc mesh and the
    material marks as one line-segment set, replaced only when N changes."""

    def __init__(self, scene: viser.SceneApi) -> None:
        self.scene = scene
        self.mesh: viser.BatchedMeshHandle | None = None
        self.marks: viser.LineSegmentsHandle | None = None
        self.n = 0

    def _build(self, n: int) -> None:
        self.remove()
        verts, faces = disc_mesh(24)
        zeros = np.zeros((n, 3), np.float32)
        wxyz = np.tile(np.array([1.0, 0.0, 0.0, 0.0], np.float32), (n, 1))
        self.mesh = self.scene.add_batched_meshes_simple(
            "/ensemble/discs", verts, faces, wxyz, zeros, batched_scales=zeros + 1e-6, batched_colors=(70, 170, 120),
            side="double", cast_shadow=False, receive_shadow=False, lod="off",
        )  # fmt: skip
        colors = np.tile(np.array([[200, 40, 40]], np.uint8), (n, 2, 1))
        self.marks = self.scene.add_line_segments(
            "/ensemble/marks", np.zeros((n, 2, 3), np.float32), colors, thickness=0.004
        )
        self.n = n

    def draw(self, data: EnsembleData, t: float, eps: float) -> int:
        """Show the ensemble at the sample nearest to t with discs of size ~eps; returns the frame."""
        if self.n != data.n or self.mesh is None or self.marks is None:
            self._build(data.n)
        assert self.mesh is not None and self.marks is not None
        k = data.frame(t)
        e = SIZE * eps
        pos = data.positions[k] * (1.0 + LIFT)
        self.mesh.batched_positions = pos
        self.mesh.batched_wxyzs = data.wxyz[k]
        self.mesh.batched_scales = data.stretch[k] * np.array([e, e, 1.0], np.float32)
        seg = np.empty((data.n, 2, 3), np.float32)
        lift = pos * (0.002 / (1.0 + LIFT))
        seg[:, 0] = pos + lift - e * data.mark[k]
        seg[:, 1] = pos + lift + e * data.mark[k]
        self.marks.points = seg
        self.mesh.visible = self.marks.visible = True
        return k

    def hide(self) -> None:
        if self.mesh is not None and self.marks is not None:
            self.mesh.visible = self.marks.visible = False

    def remove(self) -> None:
        for h in (self.mesh, self.marks):
            if h is not None:
                h.remove()
        self.mesh = self.marks = None
        self.n = 0
