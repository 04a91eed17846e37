"""simulate() against an independent high-precision integration of eq56."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import physics as ph
from physics.reference import integrate_eq56
from physics.translation import TranslationalMotion, sin_cos

from .helpers import COORDS, GENERIC_PARAMS, GENERIC_STATE, GYRO_COORDS, PROMISED


def _compare(params: ph.Params, state: ph.State, t: np.ndarray, model: str) -> dict[str, float]:
    traj = ph.simulate(params, state, t, model=model)
    ref = integrate_eq56(params, state, t, model)  # DOP853, rtol = atol = 1e-13
    names = COORDS if model == "incompressible" else GYRO_COORDS
    return {n: float(np.max(np.abs(getattr(traj, n) - ref[:, i]))) for i, n in enumerate(names)}


def test_generic_incompressible_every_coordinate_1e8() -> None:
    """kappa and sigma all non-zero, p_v, p_alpha, p_beta non-zero, t in [0, 10]."""
    assert all(k != 0 for k in GENERIC_PARAMS.kappa) and all(s != 0 for s in GENERIC_PARAMS.sigma)
    errs = _compare(GENERIC_PARAMS, GENERIC_STATE, np.linspace(0.0, 10.0, 201), "incompressible")
    bad = {k: v for k, v in errs.items() if v > PROMISED}
    assert not bad, f"coordinates off by more than 1e-8: {bad}"


def test_generic_backward_and_forward() -> None:
    errs = _compare(GENERIC_PARAMS, GENERIC_STATE, np.linspace(-6.0, 4.0, 201), "incompressible")
    assert max(errs.values()) < PROMISED, errs


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    m=st.floats(0.5, 2.0),
    R=st.floats(0.5, 2.0),
    I=st.floats(0.3, 2.0),
    kappa=st.tuples(st.floats(-0.2, 0.2), st.floats(-0.2, 0.2), st.floats(-0.2, 0.2)),
    sigma=st.tuples(st.floats(0.0, 0.5), st.floats(0.0, 0.5), st.floats(-0.3, 0.5)),
    u=st.floats(0.6, 2.5),
    p_u=st.floats(-1.0, 1.0),
    p_v=st.floats(-0.6, 0.6),
    p_alpha=st.floats(-1.0, 1.0),
    lam=st.floats(0.2, 1.5),
    p_lam=st.floats(-1.0, 1.0),
    p_beta=st.floats(-1.0, 1.0),
    model=st.sampled_from(["incompressible", "gyroscope"]),
)
def test_random_constants_against_eq56(m, R, I, kappa, sigma, u, p_u, p_v, p_alpha, lam, p_lam, p_beta, model):  # type: ignore[no-untyped-def]
    params = ph.Params(m=m, R=R, I=I, kappa=kappa, sigma=sigma)
    state = ph.State(
        u=u, v=0.1, alpha=0.2, p_u=p_u, p_v=p_v, p_alpha=p_alpha, beta=-0.1, lam=lam, p_beta=p_beta, p_lam=p_lam
    )
    c = ph.constants(params, state, model)
    assume(c.A3 > 0)
    tm = TranslationalMotion.from_state(params, u, 0.1, p_u, p_v, p_alpha)
    lo, hi = tm.x_range
    assume(lo > -0.95 and hi < 0.95)  # the eq56 reference is written in the chart: keep off the poles
    if model == "incompressible":
        assume((p_alpha + p_beta) ** 2 + sigma[1] > 0.05)  # a barrier: no collapse in the span
    errs = _compare(params, state, np.linspace(-2.0, 3.0, 51), model)
    assert max(errs.values()) < PROMISED, errs


@pytest.mark.parametrize("model", ["incompressible", "gyroscope"])
def test_sample_at_zero_is_the_state(model: str) -> None:
    traj = ph.simulate(GENERIC_PARAMS, GENERIC_STATE, [-1.0, 0.0, 1.0], model=model)
    names = COORDS if model == "incompressible" else GYRO_COORDS
    for n in names:
        assert getattr(traj, n)[1] == pytest.approx(getattr(GENERIC_STATE, n), abs=1e-14), n
    if model == "gyroscope":
        assert np.all(traj.lam == 0) and np.all(traj.beta == 0) and np.all(traj.p_beta == 0)


def test_angles_continuous() -> None:
    """No wrapping to [0, 2 pi): alpha of the paper case grows by 2 pi per period."""
    traj = ph.simulate(
        ph.Params(),
        ph.State(u=math.pi / 2, v=0, alpha=0, p_u=1, p_v=0, p_alpha=math.sqrt(3)),
        np.linspace(0, 10 * math.pi, 5001),
        model="gyroscope",
    )
    assert np.max(np.abs(np.diff(traj.alpha))) < 0.05
    assert traj.alpha[-1] == pytest.approx(20 * math.pi, rel=1e-12)


@pytest.mark.parametrize("rtol", [1e-6, 1e-8, 1e-10, 1e-12])
def test_error_scales_with_requested_tolerance(rtol: float) -> None:
    """scipy-style tolerance-scaled check: |error| / (rtol + rtol |y|) < 5 for every
    coordinate over t in [0, 10] (the translation is exact, the internal part follows rtol;
    observed ratios 0.15 ... 1.2)."""
    t = np.linspace(0.0, 10.0, 101)
    ref = integrate_eq56(GENERIC_PARAMS, GENERIC_STATE, t)
    traj = ph.simulate(GENERIC_PARAMS, GENERIC_STATE, t, rtol=rtol)
    for i, n in enumerate(COORDS):
        ratio = np.max(np.abs(getattr(traj, n) - ref[:, i]) / (rtol + rtol * np.abs(ref[:, i])))
        assert ratio < 5.0, f"{n}: error / tolerance = {ratio:.2f} at rtol {rtol:g}"


def test_half_angle_sin_cos_within_an_ulp() -> None:
    """The translation's sin and cos of the phase come from tan(theta / 2) (faster in numpy):
    against np.sin / np.cos their difference stays within two ulp of 1 (the results' own
    rounding; the phase's rounding is common to both), also next to theta = pi, where
    tan(theta / 2) is huge, and for phases a long horizon reaches."""
    for span in (10.0, 2000.0, 1e5):
        th = np.concatenate([np.linspace(-span, span, 100_001), math.pi * np.arange(-5, 6) + 1e-12])
        s, c = sin_cos(th)
        assert np.max(np.abs(s - np.sin(th))) <= 4.5e-16
        assert np.max(np.abs(c - np.cos(th))) <= 4.5e-16
