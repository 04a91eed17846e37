"""Pole passages: the chart singularity is not a singularity of the motion."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import physics as ph
from physics.reference import integrate_monopole

from .helpers import velocity_on_sphere

P = ph.Params()


def _against_monopole(state: ph.State, t: np.ndarray, params: ph.Params = P) -> float:
    traj = ph.simulate(params, state, t, model="gyroscope")
    n0, nd0 = velocity_on_sphere(params, state)
    mono = integrate_monopole(params, n0, nd0, state.p_alpha, t)  # chart-free, DOP853 rtol 1e-13
    assert np.all(np.isfinite(traj.position))
    return float(np.max(np.abs(traj.position - params.R * mono)))


def test_meridian_through_both_poles() -> None:
    """The paper's geodesic (Figure 1, eq82b): the meridian, through the poles and on."""
    s = ph.State(u=math.pi / 2, v=0.0, alpha=0.0, p_u=1.0, p_v=0.0, p_alpha=0.0)
    t = np.concatenate([np.linspace(-7.0, 7.0, 1401), [math.pi / 2, -math.pi / 2, 3 * math.pi / 2]])
    t.sort()
    traj = ph.simulate(P, s, t, model="gyroscope")
    # exact great circle: X(t) = (cos t, 0, -sin t)
    exact = np.stack([np.cos(t), np.zeros_like(t), -np.sin(t)], axis=1)
    assert np.max(np.abs(traj.position - exact)) < 1e-8
    # at a pole passage v jumps by pi, as the chart must
    jumps = np.diff(traj.v)
    assert np.all(np.isclose(np.abs(jumps[np.abs(jumps) > 1e-9]), math.pi))
    assert np.max(np.abs(traj.energy - 0.5)) < 1e-12


def test_geodesic_passing_1e6_from_pole() -> None:
    d = 1e-6  # closest angular distance to the north pole
    c = math.sin(d)  # p_v = sin(u) v' at the equator = cos(inclination) for unit speed
    s = ph.State(u=math.pi / 2, v=0.0, alpha=0.0, p_u=math.sqrt(1 - c * c), p_v=c, p_alpha=0.0)
    from physics.translation import TranslationalMotion

    tm = TranslationalMotion.from_state(P, s.u, s.v, s.p_u, s.p_v, s.p_alpha)
    t_close = (-math.pi / 2 - tm.theta0) / tm.omega  # x is smallest where theta = -pi/2
    t = np.sort(np.concatenate([np.linspace(-8.0, 8.0, 3201), t_close + np.array([-tm.period, 0.0, tm.period])]))
    traj = ph.simulate(P, s, t, model="gyroscope")
    assert np.min(traj.u) == pytest.approx(d, rel=1e-6)
    assert np.all(np.isfinite(traj.v)) and np.all(np.isfinite(traj.alpha))
    assert _against_monopole(s, t) < 1e-8


@pytest.mark.parametrize("sign", [+1, -1])
def test_spinning_body_small_circle_through_pole(sign: int) -> None:
    """p_v = +/- p_alpha puts the small circle through a pole (N = (p_v -/+ p_alpha)^2 = 0)."""
    s = ph.State(u=math.pi / 2, v=0.0, alpha=0.0, p_u=1.0, p_v=0.5 * sign, p_alpha=0.5)
    t = np.linspace(-10.0, 10.0, 4001)
    traj = ph.simulate(P, s, t, model="gyroscope")
    assert min(np.min(traj.u), np.min(math.pi - traj.u)) < 1e-2  # it really goes (near) through
    assert _against_monopole(s, t) < 1e-8
    # it is a circle: all points at one angular distance from a fixed centre
    X = traj.position
    centre = np.linalg.lstsq(X, np.ones(len(X)), rcond=None)[0]
    d = X @ centre
    assert np.ptp(d) < 1e-10 * np.abs(d).max()


def test_kappa_orbit_with_near_pole_passage() -> None:
    """A kappa potential regular at the south pole (k1 - 2 k2 + k3 = 0): the body passes
    near it; positions agree with the chart-free integration."""
    params = ph.Params(kappa=(0.1, 0.05, 0.0))
    s = ph.State(u=math.pi / 2, v=0.0, alpha=0.0, p_u=1.0, p_v=0.3, p_alpha=0.3 + 1e-4)
    t = np.linspace(-6.0, 6.0, 2401)
    assert _against_monopole(s, t, params) < 1e-8


def test_falls_into_attractive_pole() -> None:
    """A negative barrier at a pole (k1 + 2 k2 + k3 + (p_v + p_alpha)^2 < 0): the body
    falls into it; SingularMotion carries the time at which x reaches -1 and the samples
    before it."""
    params = ph.Params(kappa=(-0.3, 0.0, 0.1))
    s = ph.State(u=1.2, v=0.0, alpha=0.0, p_u=-0.8, p_v=0.1, p_alpha=0.2)
    assert ph.constants(params, s, "gyroscope").A3 > 0  # an oscillation in x that overshoots the pole
    t = np.linspace(0.0, 10.0, 101)
    with pytest.raises(ph.SingularMotion) as err:
        ph.simulate(params, s, t, model="gyroscope")
    e = err.value
    assert e.kind == "pole" and 0 < e.t < 10
    from physics.translation import TranslationalMotion

    tm = TranslationalMotion.from_state(params, s.u, s.v, s.p_u, s.p_v, s.p_alpha)
    assert min(abs(tm.x(e.t) - 1), abs(tm.x(e.t) + 1)) < 1e-12
    assert np.all(np.isfinite(e.trajectory.position)) and e.trajectory.t.max() < e.t


@pytest.mark.parametrize(
    "kappa, state",
    [
        ((-0.3, 0.0, 0.1), ph.State(u=1.2, v=0.0, alpha=0.0, p_u=-0.8, p_v=0.1, p_alpha=0.2)),  # both poles attract
        ((-0.5, 0.1, 0.0), ph.State(u=2.0, v=0.4, alpha=0.0, p_u=0.5, p_v=0.3, p_alpha=-0.4)),
    ],
)
def test_motion_before_falling_into_a_pole_is_exact(kappa, state) -> None:  # type: ignore[no-untyped-def]
    """Regression: with a negative barrier N the orbit's harmonic x overshoots the pole; the
    partial-fraction term then has the logarithmic (artanh) form, and 1 -/+ x a negative
    offset. An earlier version dropped that term (v, alpha and u off by up to 0.8 rad)."""
    params = ph.Params(kappa=kappa)
    with pytest.raises(ph.SingularMotion) as err:
        ph.simulate(params, state, np.linspace(0.0, 10.0, 101), model="gyroscope")
    t = np.linspace(0.0, err.value.t - 0.05, 60)  # up to shortly before the fall
    from physics.reference import integrate_eq56

    ref = integrate_eq56(params, state, t, "gyroscope")
    traj = ph.simulate(params, state, t, model="gyroscope")
    for i, name in enumerate(("u", "v", "alpha", "p_u")):
        assert np.max(np.abs(getattr(traj, name) - ref[:, i])) < 1e-8, name


def test_A3_negative_falls_into_pole() -> None:
    """A3 <= 0 (a strong negative kappa3): x is not oscillating; the body falls into a pole."""
    params = ph.Params(kappa=(0.0, 0.0, -2.0))
    s = ph.State(u=1.2, v=0.0, alpha=0.0, p_u=0.3, p_v=0.1, p_alpha=0.2)
    assert ph.constants(params, s, "gyroscope").A3 <= 0
    with pytest.raises(ph.SingularMotion) as err:
        ph.simulate(params, s, np.linspace(0.0, 20.0, 201), model="gyroscope")
    assert err.value.kind == "pole"
    t_star = err.value.t
    part = err.value.trajectory
    assert len(part) == np.sum(np.linspace(0.0, 20.0, 201) < t_star)
    assert np.all(np.isfinite(part.position))
    # an independent eq56 integration reaches the pole (|x| -> 1) just before t_star
    from physics.reference import integrate_eq56

    y = integrate_eq56(params, s, [t_star * (1 - 1e-7)], "gyroscope", rtol=1e-12, atol=1e-12)
    assert 1 - abs(math.cos(y[0, 0])) < 1e-4


@settings(max_examples=40, deadline=None)
@given(
    u=st.floats(0.3, 2.8),
    v=st.floats(-3.0, 3.0),
    p_u=st.floats(-1.5, 1.5),
    p_alpha=st.floats(-2.0, 2.0),
    through=st.sampled_from([+1, -1, 0]),
    offset=st.sampled_from([0.0, 1e-9, 1e-6, 1e-3]),
)
def test_random_orbits_near_and_through_poles(u, v, p_u, p_alpha, through, offset) -> None:  # type: ignore[no-untyped-def]
    """Random orbits whose barrier numerator at a pole is zero (through = +/-1: p_v =
    -/+ p_alpha, plus a small offset) or generic (through = 0), kappa = 0: positions agree
    with the chart-free monopole integration (DOP853, rtol 1e-13) to 1e-8 R over 8 time units."""
    p_v = (-through * p_alpha + offset) if through else 0.37 * p_alpha + 0.2
    s = ph.State(u=u, v=v, alpha=0.0, p_u=p_u, p_v=p_v, p_alpha=p_alpha)
    assume(abs(p_u) + abs(p_v) + abs(p_alpha) > 0.2)  # a body that moves
    t = np.linspace(-3.0, 5.0, 801)
    assert _against_monopole(s, t) < 1e-8
