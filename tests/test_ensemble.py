"""The Ensemble mode: the batched computation and the server side of the view (no browser)."""

from __future__ import annotations

import numpy as np
import pytest

from app.ensemble import LIFT, compute_ensemble, ensemble_states
from app.geometry import quat_from_matrix
from app.headless import HeadlessClient
from app.presets import load_preset
from app.scene_data import compute_motion
from app.viewer import Viewer

from .helpers import wait_until


def test_zero_spread_is_n_copies_of_the_current_case() -> None:
    """With spread 0 every body is the current case: positions equal its trajectory and the
    spread of positions is zero."""
    motion = compute_motion(load_preset("deforming").setup, 400)
    data = compute_ensemble(motion.setup, motion.t0, motion.t1, 5, 0.0, frames=50)
    assert np.allclose(data.positions, data.positions[:, :1], atol=1e-6)  # float32 storage: ~1e-7 R
    assert np.max(data.spread_deg) < 1e-3  # arccos of a float64 dot product ~1: ~1e-8 rad
    # body 0 follows simulate's own trajectory of the case
    # the two grids differ (50 vs 400 samples): the nearest sample is at most one step of the
    # 400-sample grid away, along which the body moves by less than 2e-2 R
    k = np.searchsorted(motion.traj.t, data.t[-1])
    assert np.allclose(data.positions[-1, 0], motion.traj.position[min(k, len(motion.traj) - 1)], atol=2e-2)


def test_spread_grows_from_its_initial_value_and_bodies_differ() -> None:
    motion = compute_motion(load_preset("deforming").setup, 400)
    data = compute_ensemble(motion.setup, motion.t0, motion.t1, 200, 0.5, frames=60)
    assert data.n == 200 and data.positions.shape == (60, 200, 3)
    assert data.spread_deg[0] > 1.0  # the patch: ~0.2 * 0.5 rad offsets in u and v
    assert np.all(np.isfinite(data.positions)) and np.all(data.alive <= 200)
    # the stretch is e^{+-lam}: product of the two semi-axes is 1 (area preserved, det phi = 1)
    alive = data.stretch[..., 0] > 0
    assert np.allclose((data.stretch[..., 0] * data.stretch[..., 1])[alive], 1.0, rtol=1e-5)


def test_bad_ensemble_inputs_are_refused() -> None:
    setup = load_preset("deforming").setup
    with pytest.raises(ValueError, match=r"bodies must lie in \[1, 2000\]"):
        ensemble_states(setup, 0, 0.3)
    with pytest.raises(ValueError, match=r"spread must lie in \[0, 1\]"):
        ensemble_states(setup, 10, 1.5)


def test_batched_quaternions_match_single_ones() -> None:
    rng = np.random.default_rng(3)
    q, _ = np.linalg.qr(rng.standard_normal((50, 3, 3)))
    q *= np.sign(np.linalg.det(q))[:, None, None]
    flips = np.array([np.diag(d) for d in ((1, -1, -1), (-1, 1, -1), (-1, -1, 1))], dtype=float)
    q = np.concatenate([q, flips])  # half turns: the three branches with trace -1
    got = quat_from_matrix(q)  # all at once, as the ensemble calls it
    assert np.allclose(got, np.array([quat_from_matrix(m) for m in q]), atol=1e-12)
    w, x, y, z = np.moveaxis(got, -1, 0)
    back = np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )
    assert np.allclose(back, q, atol=1e-12)  # each quaternion rotates back to its matrix


def test_ensemble_view_draws_n_bodies_with_two_batched_objects(viewer: Viewer) -> None:
    client = HeadlessClient(viewer.port)
    try:
        assert wait_until(lambda: len(viewer.sessions) == 1, 15)
        s = next(iter(viewer.sessions.values()))
        s.set_control("preset", load_preset("deforming").title)
        assert wait_until(lambda: s.motion.setup.model == "incompressible", 15)
        s.set_control("ens_n", 1000)
        s.set_control("ensemble", True)
        assert wait_until(lambda: s.ens_data is not None and s.ens_data.n == 1000, 60)
        assert wait_until(lambda: s.ens_view.mesh is not None and s.ens_view.n == 1000, 15)
        mesh, marks = s.ens_view.mesh, s.ens_view.marks
        # one instanced mesh and one line set carry all bodies
        assert np.asarray(mesh.batched_positions).shape == (1000, 3)
        assert np.asarray(marks.points).shape == (1000, 2, 3)
        # what is drawn is the ensemble at the current frame
        f0 = s.frames
        assert wait_until(lambda: s.frames > f0 + 20, 15)  # the loop keeps animating with 1000 bodies
        # what is drawn is the ensemble at the current frame (the loop may have moved on by a
        # frame or two between the two reads: compare with the nearest of frames k-3 .. k+3)
        k = s.ens_data.frame(s.t_play)
        drawn = np.asarray(mesh.batched_positions)
        near = [s.ens_data.positions[j] * (1 + LIFT) for j in range(max(k - 3, 0), min(k + 4, s.ens_data.t.size))]
        assert min(float(np.abs(drawn - p).max()) for p in near) < 1e-6
        assert "1000 bodies" in s.gui_ens_summary.content
        # a refused value is named and nothing is lost
        s.set_control("ens_n", 5000)
        assert wait_until(lambda: "Bodies" in s.status and "[1, 2000]" in s.status, 15)
        assert s.ens_n == 1000 and s.ens_data.n == 1000
        # switching off hides the ensemble
        s.set_control("ensemble", False)
        assert wait_until(lambda: not mesh.visible, 15)
    finally:
        client.close()
