"""Each closed form against an independent numerical method (eq56 integration or quadrature)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

import physics as ph
from physics.internal import InternalMotion, P_roots, t_of_y
from physics.reference import integrate_eq56
from physics.translation import TranslationalMotion, x_of_t

from .helpers import GENERIC_PARAMS, GENERIC_STATE, PROMISED

# translational cases: (params, u, v, p_u, p_v, p_alpha); all stay away from the poles,
# where the eq56 reference (written in the chart) cannot follow
TRANSLATIONAL_CASES = {
    "paper": (ph.Params(), math.pi / 2, math.pi / 6, 1.0, 0.0, math.sqrt(3.0)),
    "kappa": (ph.Params(m=1.3, R=0.8, I=0.7, kappa=(0.05, 0.03, -0.02)), 1.1, 0.3, 0.4, 0.25, -0.6),
    "kappa2": (ph.Params(kappa=(0.4, -0.2, 0.3)), 2.0, -1.0, -0.7, -0.3, 1.4),
    "parallel": (ph.Params(), 1.0, 0.0, 0.0, 0.6, 0.2),
}


def _tm(case: str) -> tuple[ph.Params, ph.State, TranslationalMotion]:
    params, u, v, p_u, p_v, p_a = TRANSLATIONAL_CASES[case]
    state = ph.State(u=u, v=v, alpha=0.0, p_u=p_u, p_v=p_v, p_alpha=p_a)
    return params, state, TranslationalMotion.from_state(params, u, v, p_u, p_v, p_a)


@pytest.mark.parametrize("case", sorted(TRANSLATIONAL_CASES))
def test_x_of_t_notes_form_against_eq56(case: str) -> None:
    params, state, tm = _tm(case)
    c = ph.constants(params, state, "gyroscope")
    t = np.linspace(-4.0, 8.0, 97)
    ref = integrate_eq56(params, state, t, "gyroscope")
    # the notes' form: phase t0 chosen so that x(0) = x0 on the right branch
    t0 = -tm.theta0 / tm.omega
    x = x_of_t(c.A1, c.A2, c.A3, params.mR2, t, t0=t0)
    assert np.max(np.abs(x - (-np.cos(ref[:, 0])))) < PROMISED
    assert np.max(np.abs(tm.x(t) - x)) < 1e-13  # the two closed forms agree to rounding


@pytest.mark.parametrize("case", sorted(TRANSLATIONAL_CASES))
def test_v_and_alpha_tr_against_eq56(case: str) -> None:
    params, state, tm = _tm(case)
    t = np.linspace(-4.0, 8.0, 97)
    ref = integrate_eq56(params, state, t, "gyroscope")
    v, alpha_tr = tm.angles(t)
    assert np.max(np.abs(tm.u(t) - ref[:, 0])) < PROMISED
    assert np.max(np.abs(v - ref[:, 1])) < PROMISED
    # gyroscope: alpha = alpha_tr + p_alpha t / I (eq76, eq81)
    assert np.max(np.abs(alpha_tr + state.p_alpha * t / params.I - ref[:, 2])) < PROMISED
    assert np.max(np.abs(tm.p_u(t) - ref[:, 3])) < PROMISED


@pytest.mark.parametrize("case", ["paper", "kappa", "kappa2"])
def test_parametric_eq69_eq71_eq72_against_quadrature(case: str) -> None:
    """t(x), v(x), alpha_tr(x) on the ascending branch against scipy.quad of the printed
    integrands of eq69, eq71 and eq72 (independent of the closed forms)."""
    params, state, tm = _tm(case)
    mR2 = params.mR2
    A1, A2, A3 = tm.A1, tm.A2, tm.A3
    p_v, p_a = state.p_v, state.p_alpha
    x_lo, x_hi = tm.x_range
    x0 = tm.x_c  # the branch point theta = 0
    xs = np.linspace(x_lo, x_hi, 9)[1:-1]

    def sq(x: float) -> float:
        return math.sqrt(A1 + 2 * A2 * x - A3 * x * x)

    for x in xs:
        t_q = mR2 * quad(lambda s: 1 / sq(s), x0, x, epsabs=1e-14, epsrel=1e-13)[0]
        v_q = quad(lambda s: (p_v - p_a * s) / (1 - s * s) / sq(s), x0, x, epsabs=1e-14, epsrel=1e-13)[0]
        a_q = quad(lambda s: (p_a * s - p_v) / (1 - s * s) * s / sq(s), x0, x, epsabs=1e-14, epsrel=1e-13)[0]
        t_c = float(tm.t_of_x(x) - tm.t_of_x(x0))
        v_c = float(tm.v_of_x(x) - tm.v_of_x(x0))
        a_c = float(tm.alpha_tr_of_x(x) - tm.alpha_tr_of_x(x0))
        assert t_c == pytest.approx(t_q, abs=1e-10)  # quad is asked for 1e-13 relative
        assert v_c == pytest.approx(v_q, abs=1e-10)
        assert a_c == pytest.approx(a_q, abs=1e-10)


def test_period_and_range_of_x() -> None:
    params, state, tm = _tm("kappa")
    c = ph.constants(params, state, "gyroscope")
    assert tm.period == pytest.approx(2 * math.pi * params.mR2 / math.sqrt(c.A3), rel=1e-15)
    t = np.linspace(0.0, tm.period, 20001)
    x = tm.x(t)
    roots = np.sort(np.roots([-c.A3, 2 * c.A2, c.A1]))  # the turning points: roots of eq69's quadratic
    assert x.min() == pytest.approx(roots[0], abs=1e-8)
    assert x.max() == pytest.approx(roots[1], abs=1e-8)
    assert tm.x(tm.period) == pytest.approx(tm.x(0.0), abs=1e-13)


# --- internal motion: eq70 ------------------------------------------------------------
INTERNAL_CASES = {
    "escape": (GENERIC_PARAMS, 0.5, 0.2, 0.6, -0.3),
    "bounded": (ph.Params(sigma=(-3.0, 0.5, 0.2)), 0.4, 0.1, 0.5, 0.2),
    "turning": (ph.Params(sigma=(0.3, 0.2, 0.1)), 0.7, -3.0, 0.3, 0.4),
}


@pytest.mark.parametrize("case", sorted(INTERNAL_CASES))
def test_t_of_y_eq70_against_integrator(case: str) -> None:
    """The time at which the integrated y = cosh 2 lam passes given values equals the
    quadrature eq70, through the turning point (root of P) where p_lam changes sign."""
    params, lam, p_lam, p_a, p_b = INTERNAL_CASES[case]
    im = InternalMotion.from_state(params, lam, p_lam, p_a, p_b)
    y_lo, y_hi = im.interval()
    t = np.linspace(0.0, 6.0, 6001)
    lam_t, p_lam_t, _, _ = im.evaluate(t)
    y = np.cosh(2 * lam_t)
    # at sign changes of p_lam the motion sits at a root of P (turning point)
    flips = np.flatnonzero(np.diff(np.sign(p_lam_t)) != 0)
    for i in flips:
        assert min(abs(y[i] - y_lo), abs(y[i] - y_hi)) < 1e-3 * max(1.0, y[i])
    if case == "turning":
        assert flips.size and flips[0] < 500, "the 'turning' case must pass a turning point before t = 0.5"
    # pick the first sample after t = 0.5 and check its time by eq70 along the path
    k = 500
    yk = y[k]
    if flips.size and flips[0] < k:
        turn = y_hi if p_lam > 0 else y_lo
        t_q = abs(t_of_y(im.P, params.I, im.y0, turn)) + abs(t_of_y(im.P, params.I, yk, turn))
    else:
        t_q = abs(t_of_y(im.P, params.I, im.y0, yk))
    assert t_q == pytest.approx(t[k], abs=1e-9)


def test_energy_integral_eq62_and_P() -> None:
    """p_lam^2 sinh^2 2lam = P(cosh 2lam) along the motion (eq62 rearranged, eq70)."""
    params, lam, p_lam, p_a, p_b = INTERNAL_CASES["bounded"]
    im = InternalMotion.from_state(params, lam, p_lam, p_a, p_b)
    lam_t, p_lam_t, _, _ = im.evaluate(np.linspace(-3, 3, 301))
    lhs = p_lam_t**2 * np.sinh(2 * lam_t) ** 2
    rhs = im.P(np.cosh(2 * lam_t))
    assert np.max(np.abs(lhs - rhs)) < 1e-9


def test_bounded_internal_motion_stays_between_roots() -> None:
    params, lam, p_lam, p_a, p_b = INTERNAL_CASES["bounded"]
    im = InternalMotion.from_state(params, lam, p_lam, p_a, p_b)
    assert im.C5sq < 0  # a negative internal energy: the body oscillates (notes)
    y_lo, y_hi = im.interval()
    roots = P_roots(im.P)
    assert 1.0 < y_lo < y_hi < math.inf and np.isclose(roots, y_lo).any() and np.isclose(roots, y_hi).any()
    lam_t, _, _, _ = im.evaluate(np.linspace(0, 20, 4001))
    y = np.cosh(2 * lam_t)
    assert y.min() >= y_lo * (1 - 1e-9) and y.max() <= y_hi * (1 + 1e-9)
    assert y.min() == pytest.approx(y_lo, rel=1e-4) and y.max() == pytest.approx(y_hi, rel=1e-4)


def test_collapse_time_against_integrator() -> None:
    """(p_alpha + p_beta)^2 + sigma2 < 0: the exact collapse time from eq70 equals where a
    plain eq56 integration sees lambda reach 0 (stopped at lam = 1e-4, which is
    2 sinh^2(1e-4) / |dy/dt| ~ 1e-8 before)."""
    from scipy.integrate import solve_ivp

    from physics.reference import rhs_eq56, state_vector

    params = ph.Params(sigma=(0.0, -0.5, 0.0))
    state = ph.State(u=1.2, v=0, alpha=0, p_u=0.3, p_v=0.1, p_alpha=0.2, beta=0, lam=0.6, p_beta=0.1, p_lam=0.3)
    with pytest.raises(ph.SingularMotion) as err:
        ph.simulate(params, state, np.linspace(0.0, 5.0, 51))
    assert err.value.kind == "collapse"

    def hit(t, y):  # type: ignore[no-untyped-def]
        return y[4] - 1e-4

    hit.terminal = True
    sol = solve_ivp(
        rhs_eq56(params),
        (0, 5),
        state_vector(state, "incompressible"),
        method="DOP853",
        rtol=1e-13,
        atol=1e-13,
        events=hit,
    )
    assert err.value.t == pytest.approx(sol.t_events[0][0], abs=1e-6)
    part = err.value.trajectory
    assert part.t.max() < err.value.t and len(part) == np.sum(np.linspace(0.0, 5.0, 51) < err.value.t)
    assert np.all(np.isfinite(part.lam)) and np.all(part.lam > 0)


def test_constants_of_generic_state() -> None:
    """C1..C5, A1..A3, B1, B2 (eq61, eq62, eq67, eq68) and E (eq63) of a state."""
    p, s = GENERIC_PARAMS, GENERIC_STATE
    c = ph.constants(p, s)
    k1, k2, k3 = p.kappa
    s1, s2, s3 = p.sigma
    cu, su = math.cos(s.u), math.sin(s.u)
    C1sq = s.p_u**2 + (s.p_v**2 + k1 + 2 * cu * (s.p_v * s.p_alpha + k2) + cu**2 * (s.p_alpha**2 + k3)) / su**2
    y = math.cosh(2 * s.lam)
    C5sq = (
        (s.p_lam**2 + s1) / y
        + ((s.p_alpha + s.p_beta) ** 2 + s2) / (4 * math.sinh(s.lam) ** 2)
        + ((s.p_alpha - s.p_beta) ** 2 + s3) / (4 * math.cosh(s.lam) ** 2)
    )
    assert c.C1sq == pytest.approx(C1sq, rel=1e-14)
    assert c.C5sq == pytest.approx(C5sq, rel=1e-14)
    assert (c.C2, c.C3, c.C4) == pytest.approx((s.p_v / p.m, s.p_alpha / p.I, s.p_beta / p.I), rel=1e-15)
    assert c.A1 == pytest.approx(C1sq - s.p_v**2 - k1, rel=1e-14)
    assert c.A2 == pytest.approx(s.p_v * s.p_alpha + k2, rel=1e-14)
    assert c.A3 == pytest.approx(C1sq + s.p_alpha**2 + k3, rel=1e-14)
    assert c.B1 == pytest.approx(s.p_alpha**2 + s.p_beta**2 + s1 + (s2 + s3) / 2, rel=1e-14)
    assert c.B2 == pytest.approx(C5sq + 2 * s.p_alpha * s.p_beta + (s2 - s3) / 2, rel=1e-14)
    # eq63: E = C1^2 / (2 m R^2) + C5^2 / (2 I) is the Hamiltonian eq55
    assert c.energy == pytest.approx(C1sq / (2 * p.mR2) + C5sq / (2 * p.I), rel=1e-14)
    assert c.energy == pytest.approx(ph.hamiltonian(p, s), rel=1e-14)
    assert c.split == pytest.approx(C1sq / (2 * p.mR2) / c.energy, rel=1e-14)


def test_energy_split_eq78_gyroscope() -> None:
    p = ph.Params(m=2.0, R=0.5, I=0.3)
    s = ph.initial_state(p, "gyroscope", energy=3.0, split=0.4, C2=0.1)
    c = ph.constants(p, s, "gyroscope")
    assert c.energy == pytest.approx(3.0, rel=1e-13)
    assert c.split == pytest.approx(0.4, rel=1e-13)
    assert c.energy_internal == pytest.approx(p.I * c.C3**2 / 2, rel=1e-14)  # eq78


def test_energy_split_eq63_incompressible() -> None:
    p = GENERIC_PARAMS
    s = ph.initial_state(p, "incompressible", energy=2.5, split=0.3, C2=0.1, C3=0.4, C4=-0.2, lam0=0.8)
    c = ph.constants(p, s)
    assert c.energy == pytest.approx(2.5, rel=1e-12)
    assert c.split == pytest.approx(0.3, rel=1e-12)
    assert c.C5sq == pytest.approx(2 * p.I * 0.7 * 2.5, rel=1e-12)  # eq63
