"""Shared cases and tolerances for the physics tests.

Tolerance bases: the reference integrations are DOP853 at rtol = atol = 1e-13, whose
global error over the test spans (<= 10 time units, O(10) steps per unit) stays below
1e-11; the package's internal-motion integration runs at rtol = 1e-12. Agreement is
asserted at 1e-8 (the accuracy the package promises) unless a test says otherwise.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np

import physics as ph
from physics.frames import frame

#: the accuracy the package promises against a high-precision reference (issue #2)
PROMISED = 1e-8

GENERIC_PARAMS = ph.Params(m=1.2, R=0.9, I=0.8, kappa=(0.05, 0.03, 0.1), sigma=(0.2, 0.15, 0.1))
GENERIC_STATE = ph.State(
    u=1.1, v=0.3, alpha=0.2, p_u=0.4, p_v=0.25, p_alpha=0.6, beta=0.1, lam=0.5, p_beta=-0.3, p_lam=0.2
)

COORDS = ("u", "v", "alpha", "beta", "lam", "p_u", "p_v", "p_alpha", "p_beta", "p_lam")
GYRO_COORDS = ("u", "v", "alpha", "p_u", "p_v", "p_alpha")


def velocity_on_sphere(params: ph.Params, state: ph.State) -> tuple[np.ndarray, np.ndarray]:
    """(n, dn/dt) of a state (unit vector and its rate), from eq47-eq48."""
    n = ph.position(state.u, state.v)
    e1, e2, _ = frame(state.u, state.v)
    e_u, e_v = e1, -e2
    udot = state.p_u / params.mR2
    vdot = (state.p_v + math.cos(state.u) * state.p_alpha) / (params.mR2 * math.sin(state.u) ** 2)
    return n, udot * e_u + math.sin(state.u) * vdot * e_v


def assert_close(name: str, got: np.ndarray, want: np.ndarray, tol: float) -> None:
    err = float(np.max(np.abs(np.asarray(got) - np.asarray(want)))) if np.size(got) else 0.0
    assert err <= tol, f"{name}: max deviation {err:.3e} > {tol:.1e}"


def wait_until(pred: Callable[[], object], timeout: float = 10.0) -> bool:
    """Poll ``pred`` until it is true or ``timeout`` seconds pass (server-side state that a
    session's loop or a browser updates asynchronously)."""
    end = time.time() + timeout
    while time.time() < end:
        if pred():
            return True
        time.sleep(0.05)
    return False
