"""Building states from the paper's constants, and the feasibility conditions."""

from __future__ import annotations

import math

import numpy as np
import pytest

import physics as ph
from physics.paper import paper_state

from .helpers import GENERIC_PARAMS


def test_paper_state_from_energy_and_split() -> None:
    s = ph.initial_state(ph.Params(), "gyroscope", energy=2.0, split=0.25, v0=math.pi / 6)
    ref = paper_state()
    for name in ("u", "v", "alpha", "p_u", "p_v", "p_alpha"):
        assert getattr(s, name) == pytest.approx(getattr(ref, name), abs=1e-15), name


def test_paper_state_from_C1_C3() -> None:
    s = ph.initial_state(ph.Params(), "gyroscope", C1=1.0, C2=0.0, C3=math.sqrt(3), v0=math.pi / 6)
    assert s.p_u == pytest.approx(1.0, abs=1e-15) and s.u == pytest.approx(math.pi / 2, abs=1e-15)


@pytest.mark.parametrize("phase", [-1.0, 0.0, 0.7, 2.5])
def test_phase_places_body_on_orbit(phase: float) -> None:
    p = ph.Params(kappa=(0.05, 0.02, 0.1))
    s = ph.initial_state(p, "gyroscope", C1=1.2, C2=0.2, C3=0.5, phase=phase)
    c = ph.constants(p, s, "gyroscope")
    assert c.C1 == pytest.approx(1.2, rel=1e-12)
    x = -math.cos(s.u)
    assert x == pytest.approx(c.A2 / c.A3 + math.sqrt(c.A1 / c.A3 + (c.A2 / c.A3) ** 2) * math.sin(phase), abs=1e-12)


def test_incompressible_constants_round_trip() -> None:
    p = GENERIC_PARAMS
    s = ph.initial_state(p, "incompressible", C1=1.1, C2=0.2, C3=0.5, C4=-0.3, C5=0.9, lam0=0.6, lam_rising=False)
    c = ph.constants(p, s)
    assert (c.C1, c.C2, c.C3, c.C4, c.C5) == pytest.approx((1.1, 0.2, 0.5, -0.3, 0.9), rel=1e-12)
    assert s.lam == 0.6 and s.p_lam < 0


def test_default_lambda_is_lower_turning_point() -> None:
    p = GENERIC_PARAMS
    s = ph.initial_state(p, "incompressible", C1=1.0, C3=0.5, C4=0.2, C5=1.0)
    assert s.p_lam == 0.0
    c = ph.constants(p, s)
    y = math.cosh(2 * s.lam)
    P = c.C5sq * y**3 - c.B1 * y**2 - c.B2 * y + p.sigma[0]
    assert abs(P) < 1e-10  # a root of P (eq70): a turning point
    traj = ph.simulate(p, s, np.linspace(0, 1, 11))
    assert np.all(traj.lam >= s.lam - 1e-12)  # it is the lower one: lambda grows from it


def test_infeasible_translational_names_condition() -> None:
    with pytest.raises(ValueError, match=r"A1 \+ 2 A2 x - A3 x\^2 >= 0.*needs C1\^2 >= "):
        ph.initial_state(ph.Params(), "gyroscope", C1=0.1, C2=0.5, C3=0.0)


def test_infeasible_minimum_is_right() -> None:
    """The reported minimum C1^2 is the threshold: just above it a motion exists."""
    p = ph.Params(kappa=(0.1, 0.05, 0.2))
    f = ph.translational_feasibility(p, 0.0, 0.3, 0.4)
    assert not f.ok
    ph.initial_state(p, "gyroscope", C1=math.sqrt(f.minimum * (1 + 1e-6)), C2=0.3, C3=0.4)
    with pytest.raises(ValueError, match="no real motion"):
        ph.initial_state(p, "gyroscope", C1=math.sqrt(f.minimum * (1 - 1e-3)), C2=0.3, C3=0.4)


def test_infeasible_internal_names_condition() -> None:
    p = ph.Params(sigma=(0.0, 0.5, 0.5))
    with pytest.raises(ValueError, match=r"P\(y\) >= 0 somewhere on y >= 1"):
        ph.initial_state(p, "incompressible", C1=1.0, C3=0.5, C4=0.5, C5sq=-0.5)


def test_lambda0_outside_allowed_range() -> None:
    p = ph.Params(sigma=(-3.0, 0.5, 0.2))
    with pytest.raises(ValueError, match="lam0 = 3 is not reachable"):
        ph.initial_state(p, "incompressible", C1=1.0, C3=0.5, C4=0.2, C5sq=-0.3, lam0=3.0)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(energy=2.0), "energy and split must be given together"),
        (dict(energy=-1.0, split=0.5), "energy must be finite and > 0"),
        (dict(energy=2.0, split=1.5), r"split must lie in \[0, 1\]"),
        (dict(C1=1.0, energy=2.0, split=0.5), "either C1 or"),
        (dict(), "give C1, or energy and split"),
        (dict(C1=math.nan), "C1 must be finite"),
        (dict(energy=2.0, split=0.25, C3=1.0), "contradicts energy and split"),
    ],
)
def test_builder_bad_arguments(kwargs: dict, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        ph.initial_state(ph.Params(), "gyroscope", **kwargs)


def test_phase_beyond_pole() -> None:
    # an attractive south pole: the harmonic x overshoots +1; a phase there is refused
    p = ph.Params(kappa=(-0.5, 0.0, 0.0))
    with pytest.raises(ValueError, match="outside \\(-1, 1\\)"):
        ph.initial_state(p, "gyroscope", C1=1.0, C2=0.0, C3=0.0, phase=math.pi / 2)
