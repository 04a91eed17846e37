"""Conservation laws along simulate(): H, p_v, p_alpha, p_beta, |X| = R, and long runs."""

from __future__ import annotations

import math

import numpy as np
import pytest

import physics as ph
from physics.paper import PAPER_PARAMS, paper_state

from .helpers import GENERIC_PARAMS, GENERIC_STATE


@pytest.mark.parametrize("model", ["incompressible", "gyroscope"])
def test_invariants_generic(model: str) -> None:
    state = GENERIC_STATE
    traj = ph.simulate(GENERIC_PARAMS, state, np.linspace(-5.0, 10.0, 1501), model=model)
    e0 = ph.hamiltonian(GENERIC_PARAMS, state, model)
    # the translational energy is exact (closed form); the internal part is integrated at
    # rtol 1e-12, so its energy error is bounded by ~1e-12 per unit time
    assert np.max(np.abs(traj.energy - e0)) / abs(e0) < 1e-10
    for name in ("p_v", "p_alpha", "p_beta"):
        arr = getattr(traj, name)
        assert np.all(arr == arr[0]), f"{name} must be exactly constant"
    r = np.linalg.norm(traj.position, axis=1)
    assert np.max(np.abs(r - GENERIC_PARAMS.R)) < 1e-14 * GENERIC_PARAMS.R


def test_thousand_periods_paper_case() -> None:
    """1,000 translational periods (period pi): energy and momenta drift <= 1e-10
    relative; the orbit stays on the small circle of angular radius 30 degrees about
    the point (u, v) = (pi/2, 0)."""
    t = np.linspace(0.0, 1000.0 * math.pi, 200_001)
    traj = ph.simulate(PAPER_PARAMS, paper_state(), t, model="gyroscope")
    e0 = ph.hamiltonian(PAPER_PARAMS, paper_state(), "gyroscope")
    assert np.max(np.abs(traj.energy - e0)) / e0 < 1e-10
    assert np.all(traj.p_alpha == paper_state().p_alpha) and np.all(traj.p_v == 0.0)
    centre = np.array([1.0, 0.0, 0.0])
    rho = np.arccos(np.clip(traj.position @ centre, -1, 1))
    assert np.max(np.abs(rho - math.pi / 6)) < 1e-10
    # after 1000 periods the body is back where it started, having turned 1000 times
    assert traj.position[-1] == pytest.approx(traj.position[0], abs=1e-10)
    assert traj.alpha[-1] - traj.alpha[0] == pytest.approx(2000 * math.pi, rel=1e-13)


def test_long_run_incompressible_energy() -> None:
    """The incompressible body over 25 translational periods (~200 time units): the
    translational energy is exact; the internal energy comes from DOP853 at rtol 1e-12,
    whose error grows linearly (measured: 3e-13 relative per time unit), so < 1e-10."""
    p = ph.Params(sigma=(-3.0, 0.5, 0.2))  # a bounded internal oscillation
    s = ph.State(u=1.2, v=0.0, alpha=0.0, p_u=0.5, p_v=0.1, p_alpha=0.5, lam=0.4, p_lam=0.1, p_beta=0.2)
    period = ph.simulate(p, s, [0.0]).params.mR2 * 2 * math.pi / math.sqrt(ph.constants(p, s).A3)
    t = np.linspace(0.0, 25 * period, 2001)
    traj = ph.simulate(p, s, t)
    e0 = ph.hamiltonian(p, s)
    assert np.max(np.abs(traj.energy - e0)) / abs(e0) < 1e-10


def test_rotation_relative_to_parallel_transport() -> None:
    """alpha' - cos u v' = p_alpha / I for the gyroscope (eq49 / notes): the body axis e_1
    turns at that rate against a parallel-transported frame, measured chart-free in R^3
    by finite differences (central, h = 1e-5: error O(h^2) ~ 1e-10)."""
    p = ph.Params(m=1.0, R=1.0, I=0.7)
    s = ph.State(u=1.0, v=0.2, alpha=0.3, p_u=0.6, p_v=0.3, p_alpha=0.9)
    h = 1e-5
    for t in (0.3, 1.7, 4.2):
        tr = ph.simulate(p, s, [t - h, t, t + h], model="gyroscope")
        e1, _ = ph.body_frame(tr.u, tr.v, tr.alpha, tr.beta, tr.lam)
        n = tr.position / p.R
        de1 = (e1[2] - e1[0]) / (2 * h)
        de1_tan = de1 - (de1 @ n[1]) * n[1]  # covariant derivative D e1 / Dt
        # rate in the orientation of (E_1, E_2), whose normal is -n (frames.py)
        rate = de1_tan @ np.cross(-n[1], e1[1])
        assert rate == pytest.approx(s.p_alpha / p.I, abs=1e-7)
