"""The exact internal motion (Jacobi elliptic functions, eq70-eq73) against independent methods.

Reference: DOP853 at rtol = atol = 1e-13 on Hamilton's equations of the lambda terms of
eq55 (physics.internal), whose own error over these spans is ~1e-11; the issue's bar is
1e-9, which leaves a factor ~100. Identities within the exact path itself (turning
point, collapse time against the quadrature, period, quasi-periodicity, batch against single
calls) are held to 1e-11 .. 1e-13: the rounding of the closed forms plus the 1e-14
Chebyshev tail, times the size of the quantity. Regimes are built from the potential
V(lam) = sigma1 / (2 I y) + S2 / (8 I sinh^2) + S3 / (8 I cosh^2) of eq55.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize_scalar

import physics as ph
from physics.cubic import cubic_roots
from physics.internal import InternalMotion, P_roots, t_of_y
from physics.internal_exact import ExactInternal
from physics.jacobi import BOUNDED, ESCAPE, ONE_ROOT, REST, UNSUPPORTED, JacobiForms

TOL = 1e-9


def forms_of(params: ph.Params, lam: float, p_lam: float, p_a: float, p_b: float) -> tuple[JacobiForms, InternalMotion]:
    im = InternalMotion.from_state(params, lam, p_lam, p_a, p_b)
    fo = JacobiForms.from_constants(
        params.I, im.C5sq, im.B1, im.B2, params.sigma[0], math.cosh(2 * lam), math.sinh(2 * lam) * p_lam
    )
    return fo, im


def compare(params: ph.Params, lam: float, p_lam: float, p_a: float, p_b: float, t: np.ndarray) -> float:
    """Largest deviation of (lam, p_lam, alpha_int, beta) between exact and DOP853, scaled
    by max(1, |value|) (p_lam grows without bound towards a collapse)."""
    fo, im = forms_of(params, lam, p_lam, p_a, p_b)
    sol = ExactInternal.solve(fo, p_a, p_b, t[0], t[-1])
    ex = sol.evaluate(t)
    nu = im.evaluate(t, rtol=1e-13, atol=1e-13)
    return max(float(np.max(np.abs(e[0] - n) / np.maximum(1.0, np.abs(n)))) for e, n in zip(ex, nu, strict=True))


GEN = ph.Params(m=1.2, R=0.9, I=0.8, kappa=(0.05, 0.03, 0.1), sigma=(0.2, 0.15, 0.1))
BOUND = ph.Params(m=1.0, R=1.0, I=1.0, kappa=(0, 0, 0), sigma=(-3.0, 0.05, 0.0))
COLLAPSE = ph.Params(m=1.0, R=1.0, I=1.0, kappa=(0, 0, 0), sigma=(0.0, -0.9, 0.0))
ONE = ph.Params(m=1.0, R=1.0, I=1.0, kappa=(0, 0, 0), sigma=(-2.3, 1.0, 0.9))
ONE_C = ph.Params(m=1.0, R=1.0, I=1.0, kappa=(0, 0, 0), sigma=(-1.1, -0.1, 2.3))
WELL = ph.Params(m=1.0, R=1.0, I=1.0, kappa=(0, 0, 0), sigma=(-2.0, 0.05, 6.0))  # a local min and a local max


def V(params: ph.Params, lam: float) -> float:
    return float(ph.internal_energy(params, lam, 0.0, 0.0, 0.0))


@pytest.mark.parametrize(
    "params, lam, p_lam, p_a, p_b, form, span",
    [
        (GEN, 0.5, 0.2, 0.6, -0.3, ESCAPE, (-8.0, 12.0)),  # escape to infinity, through the turning point
        (GEN, 0.5, -0.2, 0.6, -0.3, ESCAPE, (-8.0, 12.0)),
        (GEN, 0.5, 0.0, 0.6, -0.3, ESCAPE, (-8.0, 12.0)),  # start at the turning point
        (ONE, 0.8, -0.3, 1.0, 1.0, ONE_ROOT, (-6.0, 9.0)),  # one real root: escape
        (ONE_C, 1.1, -0.4, 0.1, -0.4, ONE_ROOT, (-0.5, 0.5)),  # one real root: escape / collapse
        (BOUND, 0.5, 0.3, 0.1, 0.1, BOUNDED, (-10.0, 10.0)),  # bounded oscillation between two roots
        (BOUND, 0.9, 0.0, 0.1, 0.1, BOUNDED, (-30.0, 30.0)),  # ... from a turning point
        (BOUND, 0.3, -0.5, 0.3, -0.2, BOUNDED, (-10.0, 10.0)),
    ],
)
def test_exact_matches_numerical_in_each_regime(params, lam, p_lam, p_a, p_b, form, span) -> None:
    fo, _ = forms_of(params, lam, p_lam, p_a, p_b)
    assert fo.form[0] == form
    t_lo, t_hi = fo.time_bounds()
    t = np.linspace(max(span[0], 0.999 * t_lo[0]), min(span[1], 0.999 * t_hi[0]), 801)
    assert compare(params, lam, p_lam, p_a, p_b, t) < TOL


def test_collapse_time_is_exact_and_motion_matches_up_to_it() -> None:
    fo, im = forms_of(COLLAPSE, 0.5, 0.3, 0.1, 0.1)
    t_lo, t_hi = fo.time_bounds()
    q_lo, q_hi = im.collapse_times()  # independent: quadrature of eq70 with the roots removed
    assert t_hi[0] == pytest.approx(q_hi, rel=1e-12) and t_lo[0] == pytest.approx(q_lo, rel=1e-12)
    t = np.linspace(t_lo[0] * 0.999, t_hi[0] * 0.999, 600)
    assert compare(COLLAPSE, 0.5, 0.3, 0.1, 0.1, t) < TOL
    # simulate reports the collapse at that time, with the samples before it
    state = ph.State(u=1.0, v=0.0, alpha=0.0, p_u=0.1, p_v=0.2, p_alpha=0.1, beta=0.0, lam=0.5, p_beta=0.1, p_lam=0.3)
    with pytest.raises(ph.SingularMotion) as exc:
        ph.simulate(COLLAPSE, state, np.linspace(0.0, 2.0, 50))
    assert exc.value.kind == "collapse" and exc.value.t == pytest.approx(q_hi, rel=1e-12)
    assert np.all(exc.value.trajectory.t < q_hi)


def test_turning_point_and_period_closed_forms() -> None:
    """At the turning phase y equals the root exactly and p_lam = 0; the period of a bounded
    motion equals 2 (I/2) int y dy / sqrt(P) between the roots (eq70, by quadrature)."""
    fo, im = forms_of(BOUND, 0.5, 0.3, 0.1, 0.1)
    assert fo.periodic[0]
    roots = P_roots(im.P)
    y_lo, y_hi = im.interval()
    period = 2.0 * t_of_y(im.P, BOUND.I, y_lo, y_hi)
    assert fo.period_t[0] == pytest.approx(period, rel=1e-11)
    # z = -y = r1 + D sn^2: y is largest where sn = 0, i.e. at the phase 2K (mod 2K)
    b = np.array([0])
    u_top = np.array([2.0 * fo.K[0]])
    y, dy, t_top = fo.state(b, u_top)
    assert y[0] == pytest.approx(y_hi, rel=1e-13) and abs(dy[0]) < 1e-13
    sol = ExactInternal.solve(fo, 0.1, 0.1, 0.0, float(t_top[0]) + 1.0)
    lam, p_lam, _, _ = sol.evaluate(t_top)
    assert lam[0, 0] == pytest.approx(0.5 * math.acosh(y_hi), abs=1e-12) and abs(p_lam[0, 0]) < 1e-10
    assert np.min(np.abs(roots - y_hi)) <= 1e-12 * y_hi


def test_quasi_periodic_continuation() -> None:
    """Bounded motion: values repeat after a period and the angles gain a fixed increment."""
    fo, _ = forms_of(BOUND, 0.5, 0.3, 0.1, 0.1)
    T = float(fo.period_t[0])
    sol = ExactInternal.solve(fo, 0.1, 0.1, 0.0, T)
    t = np.array([0.3, 0.3 + T, 0.3 + 57 * T])
    lam, p_lam, a, be = (x[0] for x in sol.evaluate(t))
    assert np.ptp(lam) < 1e-13 and np.ptp(p_lam) < 1e-12
    assert a[2] - a[0] == pytest.approx(57 * (a[1] - a[0]), rel=1e-12)
    assert be[2] - be[0] == pytest.approx(57 * (be[1] - be[0]), rel=1e-12)


def test_separatrix_creeps_to_the_unstable_equilibrium() -> None:
    """Energy equal to the potential's local maximum (a double root of P, m = 1): lambda
    approaches the maximum asymptotically and never passes it."""
    top = minimize_scalar(lambda x: -V(WELL, x), bounds=(0.6, 2.0), method="bounded", options={"xatol": 1e-12})
    lam_max = float(top.x)
    lam0 = 0.6
    p0 = math.sqrt(2.0 * WELL.I * math.cosh(2 * lam0) * (V(WELL, lam_max) - V(WELL, lam0)))
    fo, _ = forms_of(WELL, lam0, p0, 0.0, 0.0)
    assert fo.m[0] > 1.0 - 1e-6  # the two roots nearly coincide (to the accuracy of lam_max)
    t = np.linspace(0.0, 8.0, 400)
    assert compare(WELL, lam0, p0, 0.0, 0.0, t) < 1e-7  # both methods are ill-conditioned at a separatrix
    lam = ExactInternal.solve(fo, 0.0, 0.0, 0.0, 40.0).evaluate(np.array([40.0]))[0][0, 0]
    assert abs(lam - lam_max) < 1e-5 and lam < lam_max + 1e-9


def test_rest_at_the_stable_equilibrium() -> None:
    """p_lam = 0 at the potential's minimum: a double root, lambda stays put (exactly)."""
    bottom = minimize_scalar(lambda x: V(WELL, x), bounds=(0.1, 0.6), method="bounded", options={"xatol": 1e-13})
    lam0 = float(bottom.x)
    fo, _ = forms_of(WELL, lam0, 0.0, 0.0, 0.0)
    assert fo.form[0] in (REST, BOUNDED)
    sol = ExactInternal.solve(fo, 0.0, 0.0, -5.0, 5.0)
    lam = sol.evaluate(np.linspace(-5, 5, 50))[0]
    assert np.max(np.abs(lam - lam0)) < 1e-6  # bounded by the accuracy of the minimum itself


def test_exact_rest_form() -> None:
    """A state exactly on a double root with p_lam = 0 is classified as rest."""
    params = ph.Params(m=1.0, R=1.0, I=1.0, kappa=(0, 0, 0), sigma=(0.0, 0.0, 0.0))
    # P = (y - y0)^2 (y - 1/2): a double root at y0 = 5/4 (coefficients of eq70 by hand)
    y0 = 1.25
    fo = JacobiForms.from_constants(1.0, 1.0, 2.0 * y0 + 0.5, -(y0 * y0 + y0), -0.5 * y0 * y0, y0, 0.0)
    assert fo.form[0] == REST
    sol = ExactInternal.solve(fo, 0.2, 0.1, -3.0, 3.0)
    lam, p_lam, a, _ = sol.evaluate(np.array([-3.0, 1.0, 3.0]))
    assert np.ptp(lam) < 1e-15 and np.all(np.abs(p_lam) < 1e-15)
    rate = (y0 * 0.2 + 0.1) / (params.I * (y0 * y0 - 1.0))  # eq49 at constant y
    assert a[0] == pytest.approx(rate * np.array([-3.0, 1.0, 3.0]), rel=1e-12)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    sigma=st.tuples(st.floats(-3, 3), st.floats(-0.5, 1), st.floats(-1, 2)),
    lam=st.floats(0.1, 1.5),
    p_lam=st.floats(-1.5, 1.5),
    p_a=st.floats(-1, 1),
    p_b=st.floats(-1, 1),
)
def test_exact_matches_numerical_random_constants(sigma, lam, p_lam, p_a, p_b) -> None:
    params = ph.Params(m=1.0, R=1.0, I=0.9, kappa=(0, 0, 0), sigma=sigma)
    fo, _ = forms_of(params, lam, p_lam, p_a, p_b)
    assume(fo.form[0] != UNSUPPORTED)  # P of degree < 3 (zero internal energy): no Jacobi form
    # a barrier (p_a + p_b)^2 + sigma2 within 1e-6 of zero makes the body graze lambda = 0,
    # where y - 1 has fewer correct digits than the 1e-9 asked for (simulate then falls back)
    assume(abs((p_a + p_b) ** 2 + sigma[1]) > 1e-6)
    t_lo, t_hi = fo.time_bounds()
    lo = max(-6.0, 0.99 * t_lo[0]) if math.isfinite(t_lo[0]) else -6.0
    hi = min(6.0, 0.99 * t_hi[0]) if math.isfinite(t_hi[0]) else 6.0
    t = np.linspace(lo, hi, 300)
    assert compare(params, lam, p_lam, p_a, p_b, t) < TOL


@settings(max_examples=200, deadline=None)
@given(
    st.floats(0.1, 5.0),
    st.floats(-5.0, 5.0),
    st.floats(0.1, 4.0),
    st.floats(0.1, 4.0),
    st.booleans(),
)
def test_cubic_roots_against_the_companion_matrix(a: float, r: float, g1: float, g2: float, complex_pair: bool) -> None:
    """cubic_roots (trigonometric form / Cardano, polished) against numpy.roots (eigenvalues
    of the companion matrix), for roots at least 0.1 apart: both are backward stable, so
    they agree to ~1e-13 of the root scale; 1e-10 leaves a wide margin."""
    if complex_pair:  # r and r + g1 +/- i g2
        re, im = r + g1, g2
        coef = np.array([a, -a * (r + 2 * re), a * (2 * r * re + re * re + im * im), -a * r * (re * re + im * im)])
    else:  # r < r + g1 < r + g1 + g2
        rts = np.array([r, r + g1, r + g1 + g2])
        coef = a * np.poly(rts)
    roots, real3, pair = cubic_roots(*coef)
    ref = np.roots(coef)
    scale = max(1.0, float(np.max(np.abs(ref))))
    assert real3 is not complex_pair
    if real3:
        assert np.allclose(roots, np.sort(ref.real), rtol=0.0, atol=1e-10 * scale)
    else:
        real_ref = ref[np.argmin(np.abs(ref.imag))].real
        assert abs(roots[0] - real_ref) <= 1e-10 * scale
        assert abs(pair[0] - re) <= 1e-10 * scale and abs(pair[1] - im) <= 1e-10 * scale


def test_simulate_reports_method_and_methods_agree() -> None:
    state = ph.State(u=1.1, v=0.3, alpha=0.2, p_u=0.4, p_v=0.25, p_alpha=0.6, beta=0.1, lam=0.5, p_beta=-0.3, p_lam=0.2)
    t = np.linspace(0.0, 20.0, 500)
    ex = ph.simulate(GEN, state, t)
    nu = ph.simulate(GEN, state, t, method="numerical", rtol=1e-13)
    assert ex.method.startswith("exact") and nu.method.startswith("numerical")
    for name in ("u", "v", "alpha", "beta", "lam", "p_lam", "p_u"):
        assert np.max(np.abs(getattr(ex, name) - getattr(nu, name))) < TOL
    with pytest.raises(ValueError, match="method must be one of"):
        ph.simulate(GEN, state, t, method="rk4")


def test_exact_refuses_a_cubic_without_jacobi_form() -> None:
    """C5^2 = 0 (zero internal energy) leaves P quadratic: no Jacobi form, and the exact
    solver says so instead of returning garbage."""
    fo = JacobiForms.from_constants(1.0, 0.0, 0.4, 0.1, 0.2, 1.3, 0.1)
    assert fo.form[0] == UNSUPPORTED
    with pytest.raises(ValueError, match="no Jacobi form"):
        ExactInternal.solve(fo, 0.1, 0.1, 0.0, 1.0)


def test_cost_follows_samples_not_horizon() -> None:
    """The number of Chebyshev pieces (the set-up cost) for a horizon 100 times longer grows
    only by the pieces graded towards the pole of y (each spans a fixed ratio of times, so
    at most a dozen per factor 10) for an escape, not at all for a bounded motion; and the
    energy stays exact."""
    for params, args in ((GEN, (0.5, 0.2, 0.6, -0.3)), (BOUND, (0.5, 0.3, 0.1, 0.1))):
        fo, im = forms_of(params, *args)
        short = ExactInternal.solve(fo, args[2], args[3], 0.0, 12.0)
        long = ExactInternal.solve(fo, args[2], args[3], 0.0, 1200.0)
        assert long.n_pieces <= short.n_pieces + 24
        t = np.linspace(0.0, 1200.0, 2000)
        lam, p_lam, _, _ = long.evaluate(t)
        e = ph.internal_energy(params, lam[0], p_lam[0], args[2], args[3])
        assert np.max(np.abs(e - im.C5sq / (2 * params.I))) < 1e-9 * max(1.0, abs(im.C5sq))


def test_sorted_and_unsorted_evaluation_agree() -> None:
    """One body at increasing times takes the run-by-run path of ExactInternal.evaluate; the
    same times shuffled take the general one (piece located per sample). Both sum the same
    series; they differ only by the rounding of the mapped abscissa (a few ulp) times the
    series' slope, hence 1e-13 of the value's scale."""
    fo, _ = forms_of(GEN, 0.5, 0.2, 0.6, -0.3)
    sol = ExactInternal.solve(fo, 0.6, -0.3, -8.0, 12.0)
    t = np.linspace(-8.0, 12.0, 3001)
    perm = np.random.default_rng(3).permutation(t.size)
    fast = sol.evaluate(t)
    slow = sol.evaluate(t[perm])
    for a, b in zip(fast, slow, strict=True):
        assert np.max(np.abs(a[0][perm] - b[0])) < 1e-13 * max(1.0, float(np.max(np.abs(a))))


def test_batch_equals_single_calls() -> None:
    rng = np.random.default_rng(7)
    base = ph.State(u=1.1, v=0.3, alpha=0.2, p_u=0.4, p_v=0.25, p_alpha=0.6, beta=0.1, lam=0.5, p_beta=-0.3, p_lam=0.2)
    states = [
        replace(base, u=base.u + 0.3 * rng.normal(), p_lam=base.p_lam + 0.4 * rng.normal(), lam=0.3 + rng.random())
        for _ in range(40)
    ]
    states.append(replace(base, p_alpha=0.1, p_beta=0.1, lam=0.5, p_lam=0.3))
    t = np.linspace(-2.0, 6.0, 60)
    bt = ph.simulate_batch(GEN, states, t)
    for i, s in enumerate(states):
        tr = ph.simulate(GEN, s, t)
        for name in ("u", "v", "alpha", "beta", "lam", "p_u", "p_lam"):
            assert np.max(np.abs(getattr(tr, name) - getattr(bt, name)[i])) < 1e-12 * max(
                1.0, np.max(np.abs(getattr(tr, name)))
            ), name
    assert bt.valid.all() and np.all(np.isinf(bt.singular_t))


@pytest.mark.parametrize("params", [ONE, WELL])
def test_batch_of_mixed_regimes_equals_single_calls(params: ph.Params) -> None:
    """Bodies of different forms in one batch (bounded ones tabulated over a period, escaping
    and one-root ones marched both ways, whose first backward piece may start long before
    the window): each body's samples are its own single call's, to the same 1e-12."""
    rng = np.random.default_rng(1)
    base = ph.State(u=1.1, v=0.3, alpha=0.2, p_u=0.4, p_v=0.25, p_alpha=0.3, beta=0.1, lam=0.5, p_beta=-0.2, p_lam=0.2)
    states = [
        replace(
            base,
            lam=0.2 + 1.5 * rng.random(),
            p_lam=rng.normal(),
            p_alpha=0.5 * rng.normal(),
            p_beta=0.5 * rng.normal(),
        )
        for _ in range(40)
    ]
    # the pair that once mixed up the pieces: a bounded body, then an escaping one whose
    # backward march overshoots t = -3 by 15
    states += [
        replace(
            base,
            lam=1.49251885422937,
            p_lam=-0.8224459775198497,
            p_alpha=-0.23805118648376394,
            p_beta=0.41983239925740046,
        ),
        replace(
            base,
            lam=1.6902558560191159,
            p_lam=-1.0667908546472529,
            p_alpha=0.5165884761408374,
            p_beta=0.2325546619471873,
        ),
    ]
    t = np.linspace(-3.0, 5.0, 50)
    bt = ph.simulate_batch(params, states, t)
    forms = set()
    for i, s in enumerate(states):
        fo, _ = forms_of(params, s.lam, s.p_lam, s.p_alpha, s.p_beta)
        forms.add(int(fo.form[0]))
        try:
            tr = ph.simulate(params, s, t)
        except ph.SingularMotion as exc:
            tr = exc.trajectory
        pos = np.searchsorted(t, tr.t)
        assert bt.valid[i, pos].all()
        for name in ("u", "v", "alpha", "beta", "lam", "p_lam"):
            a, b = getattr(tr, name), getattr(bt, name)[i, pos]
            assert np.max(np.abs(a - b), initial=0.0) < 1e-12 * max(1.0, float(np.max(np.abs(a), initial=0.0))), name
    assert {BOUNDED, ESCAPE} <= forms


def test_batch_marks_samples_after_a_collapse() -> None:
    state = ph.State(u=1.0, v=0.0, alpha=0.0, p_u=0.1, p_v=0.2, p_alpha=0.1, beta=0.0, lam=0.5, p_beta=0.1, p_lam=0.3)
    fo, _ = forms_of(COLLAPSE, 0.5, 0.3, 0.1, 0.1)
    t_c = float(fo.time_bounds()[1][0])
    t = np.linspace(0.0, 2.0, 41)
    bt = ph.simulate_batch(COLLAPSE, [state, replace(state, p_lam=-0.3)], t)
    assert bt.singular_kind[0] == "collapse" and bt.singular_t[0] == pytest.approx(t_c, rel=1e-12)
    assert np.array_equal(bt.valid[0], t < t_c)
    assert np.all(np.isnan(bt.lam[0][~bt.valid[0]])) and np.all(np.isfinite(bt.lam[0][bt.valid[0]]))


def test_half_periods_of_the_translation() -> None:
    """At the turning points of x (half-periods, where p_u changes sign) the closed form gives
    p_u = 0 and x = x_c +/- A exactly, and v and alpha pass them smoothly: the one-sided
    slopes agree to the rounding of their finite differences."""
    from physics.translation import TranslationalMotion

    state = ph.State(u=1.1, v=0.3, alpha=0.2, p_u=0.4, p_v=0.25, p_alpha=0.6, beta=0.1, lam=0.5, p_beta=-0.3, p_lam=0.2)
    tm = TranslationalMotion.from_state(GEN, state.u, state.v, state.p_u, state.p_v, state.p_alpha)
    t_top = (0.5 * np.pi - tm.theta0) / tm.omega  # theta = pi/2: x = x_c + A
    t_bot = t_top + 0.5 * tm.period  # theta = 3 pi/2: x = x_c - A
    h = 1e-5
    tr = ph.simulate(GEN, state, np.array([t_top - h, t_top, t_top + h, t_bot - h, t_bot, t_bot + h]))
    assert abs(tr.p_u[1]) < 1e-13 and abs(tr.p_u[4]) < 1e-13
    assert np.sign(tr.p_u[0]) == -np.sign(tr.p_u[2]) and np.sign(tr.p_u[3]) == -np.sign(tr.p_u[5])
    assert tr.x[1] == pytest.approx(tm.x_c + tm.A, abs=1e-14) and tr.x[4] == pytest.approx(tm.x_c - tm.A, abs=1e-14)
    for col in (tr.v, tr.alpha, tr.beta, tr.lam):
        for i in (1, 4):
            left, right = (col[i] - col[i - 1]) / h, (col[i + 1] - col[i]) / h
            assert abs(left - right) < 1e-4 * max(1.0, abs(left))  # O(h) curvature term, no kink


def test_batch_with_a_grazing_body_falls_back_and_stays_correct() -> None:
    """A body that grazes lambda = 0 (barrier 1e-10) cannot be tabulated to 1e-14; the batch
    then takes its bodies one by one: the regular one equals its single call, the grazing one
    is flagged as a (near-)collapse with the samples before it, as simulate reports it."""
    params = ph.Params(m=1.0, R=1.0, I=0.9, kappa=(0, 0, 0), sigma=(0.0, 0.0, 0.0))
    base = ph.State(u=1.0, v=0.0, alpha=0.0, p_u=0.2, p_v=0.1, p_alpha=0.0, beta=0.0, lam=1.0, p_beta=0.3, p_lam=-1.0)
    graze = replace(base, p_beta=1e-5)
    t = np.linspace(0.0, 3.0, 31)
    bt = ph.simulate_batch(params, [base, graze], t)
    tr = ph.simulate(params, base, t)
    assert bt.valid[0].all() and np.allclose(bt.lam[0], tr.lam, atol=1e-12)
    with pytest.raises(ph.SingularMotion, match="lambda = 0") as exc:
        ph.simulate(params, graze, t)
    assert bt.singular_kind[1] == "collapse" and bt.singular_t[1] == exc.value.t
    n = len(exc.value.trajectory)
    assert bt.valid[1].sum() == n and np.allclose(bt.lam[1][:n], exc.value.trajectory.lam, atol=1e-12)


@pytest.mark.parametrize("dE", [-1e-4, -1e-9, -1e-12, 0.0, 1e-12, 1e-9, 1e-4])
def test_through_the_separatrix(dE: float) -> None:
    """Energies just below the potential's local maximum (bounded, m -> 1 from below) and just
    above it (one real root, m -> 1 from below again): the classification switches and the
    exact motion stays within 1e-9 of DOP853 on both sides, down to offsets of 1e-12."""
    top = minimize_scalar(lambda x: -V(WELL, x), bounds=(0.6, 2.0), method="bounded", options={"xatol": 1e-12})
    v_max = V(WELL, float(top.x))
    lam0 = 0.6
    p0 = math.sqrt(2.0 * WELL.I * math.cosh(2 * lam0) * (v_max + dE - V(WELL, lam0)))
    fo, _ = forms_of(WELL, lam0, p0, 0.0, 0.0)
    assert fo.form[0] == (BOUNDED if dE < 0 else ONE_ROOT)
    assert compare(WELL, lam0, p0, 0.0, 0.0, np.linspace(-6.0, 6.0, 200)) < TOL
