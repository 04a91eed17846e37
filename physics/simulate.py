"""simulate(): the body on the sphere at requested times, from its state at t = 0.

Method: the translational motion (u, v, p_u and the translational part of alpha) is the
exact closed form of :mod:`physics.translation`, regular through pole passages and free of
drift however long the run; p_v, p_alpha, p_beta are exact constants. The internal motion
of the incompressible body (lam, p_lam, beta and the internal part of alpha) is, by
default, the exact solution in Jacobi elliptic functions (:mod:`physics.jacobi`,
:mod:`physics.internal_exact`), with the exact collapse time; ``method="numerical"``
integrates it by DOP853 instead (:mod:`physics.internal`), which is also the fallback where
the cubic P of eq70 has no Jacobi form (C5^2 = 0 exactly, or a triple root) or where its
tabulation cannot reach its tolerance (a body grazing lambda = 0, where y - 1 loses its
digits); trajectory.method always says which was used. The
gyroscope's internal part is alpha_int = p_alpha t / I (eq76), exact.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import SingularMotion
from .hamiltonian import translational_energy
from .internal import LAMBDA_STOP, InternalMotion
from .internal_exact import ExactInternal
from .jacobi import UNSUPPORTED, JacobiForms
from .params import Params, State, check_model
from .reference import integrate_eq56
from .trajectory import Trajectory
from .translation import TranslationalMotion

__all__ = ["METHODS", "check_times", "simulate"]

#: the ways simulate() may take the internal motion
METHODS = ("auto", "exact", "numerical")

Array = NDArray[np.float64]


def check_times(times: ArrayLike) -> Array:
    """``times`` as a 1-D float array; ValueError unless non-empty, finite, strictly increasing."""
    try:
        t = np.asarray(times, dtype=float)
    except (TypeError, ValueError):
        raise ValueError("times must be a 1-D array of real numbers") from None
    if t.ndim != 1 or t.size == 0:
        raise ValueError(f"times must be a non-empty 1-D array, got shape {t.shape}")
    # strictly increasing between finite ends implies finite throughout (NaN fails the order)
    increasing = t.size == 1 or bool((t[1:] > t[:-1]).all())
    if not (increasing and math.isfinite(t[0]) and math.isfinite(t[-1])):
        if not np.all(np.isfinite(t)):
            raise ValueError("times must all be finite (no NaN or inf)")
        raise ValueError("times must be strictly increasing")
    return t


def simulate(
    params: Params,
    state: State,
    times: ArrayLike,
    model: str = "incompressible",
    *,
    method: str = "auto",
    rtol: float = 1e-12,
) -> Trajectory:
    """The motion from ``state`` (at t = 0) sampled at ``times`` (may start below 0).

    model: "incompressible" (eq55-eq58) or "gyroscope" (eq74-eq76, lam = beta = 0).
    method: "exact" (elliptic functions; ValueError where P has no Jacobi form),
    "numerical" (DOP853) or "auto" (exact wherever it applies); trajectory.method says
    which was used.
    rtol: relative tolerance of the numerical internal integration.
    Raises ValueError for bad input and :class:`SingularMotion` (with the samples before
    the singularity) when the motion falls into a pole or collapses into lam = 0.
    """
    check_model(model)
    if method not in METHODS:
        raise ValueError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    t = check_times(times)
    if not (1e-15 <= rtol <= 1e-3):
        raise ValueError(f"rtol must lie in [1e-15, 1e-3], got {rtol!r}")
    if model == "incompressible" and not state.lam > 0.0:
        raise ValueError(
            f"lam must be > 0 for the incompressible model (eq55 is singular at lam = 0), got {state.lam!r}"
        )
    e_tr = translational_energy(params, state.u, state.p_u, state.p_v, state.p_alpha)
    if not math.isfinite(e_tr):
        raise ValueError(
            "the state sits at a pole (sin u = 0) with an infinite barrier: the numerator "
            "N(cos u) of eq55 must vanish there"
        )

    # -- translational part ------------------------------------------------------------
    A3 = 2.0 * params.mR2 * float(e_tr) + state.p_alpha**2 + params.kappa[2]
    if not A3 > 0.0:
        return _falls_into_pole_A3(params, state, t, model)
    tm = TranslationalMotion.from_state(params, state.u, state.v, state.p_u, state.p_v, state.p_alpha)
    t_lo, t_hi, pole_reason = tm.singular_times()
    kind_lo = kind_hi = "pole"
    reason_lo = reason_hi = pole_reason

    # -- internal part -----------------------------------------------------------------
    im = None
    exact: JacobiForms | None = None
    if model == "incompressible":
        im = InternalMotion.from_state(params, state.lam, state.p_lam, state.p_alpha, state.p_beta)
        if method != "numerical":
            forms = JacobiForms.from_constants(
                params.I, im.C5sq, im.B1, im.B2, params.sigma[0],
                math.cosh(2.0 * state.lam), math.sinh(2.0 * state.lam) * state.p_lam,
            )  # fmt: skip
            if forms.form[0] == UNSUPPORTED:
                if method == "exact":
                    raise ValueError(
                        "method='exact' needs a Jacobi form of P(y) (eq70): here C5^2 = 0 or P has a "
                        "triple root; use method='numerical' or 'auto'"
                    )
            else:
                exact = forms
        if exact is None:
            c_lo, c_hi = im.collapse_times()
        elif exact.collapse_lo[0] or exact.collapse_hi[0]:
            lo_, hi_ = exact.time_bounds()
            c_lo, c_hi = float(lo_[0]), float(hi_[0])
        else:
            c_lo, c_hi = -math.inf, math.inf
        if c_hi < t_hi or c_lo > t_lo:
            collapse = (
                "the body collapses into lambda = 0: the barrier (p_alpha + p_beta)^2 + sigma2 = "
                f"{(state.p_alpha + state.p_beta) ** 2 + params.sigma[1]:.6g} is negative"
            )
            if c_hi < t_hi:
                t_hi, kind_hi, reason_hi = c_hi, "collapse", collapse
            if c_lo > t_lo:
                t_lo, kind_lo, reason_lo = c_lo, "collapse", collapse

    ts = t if t_lo < t[0] and t[-1] < t_hi else t[(t > t_lo) & (t < t_hi)]
    traj = _evaluate(params, state, ts, model, tm, im, exact, rtol)
    if len(traj) < ts.size:  # the integration stopped short: lambda came within LAMBDA_STOP of 0
        dropped = ts[~np.isin(ts, traj.t)]
        before = dropped[dropped < 0.0]
        after = dropped[dropped >= 0.0]
        t_cut = float(after.min()) if after.size else float(before.max())  # the first sample lost
        raise SingularMotion(
            f"the body comes within {LAMBDA_STOP:g} of lambda = 0 at about t = {t_cut:.6g}, where the "
            "coordinates alpha, beta of eq24 are singular (a near-collapse the integrator cannot pass); "
            f"{len(traj)} of {t.size} samples lie before it",
            t=t_cut,
            kind="collapse",
            trajectory=traj,
        )
    if len(traj) < t.size:
        late = t.max() >= t_hi
        t_sing, kind, reason = (t_hi, kind_hi, reason_hi) if late else (t_lo, kind_lo, reason_lo)
        side = "before" if late else "after"
        raise SingularMotion(
            f"{reason} at t = {t_sing:.12g}; {len(traj)} of {t.size} samples lie {side} it",
            t=t_sing,
            kind=kind,
            trajectory=traj,
        )
    return traj


def _evaluate(
    params: Params,
    state: State,
    ts: Array,
    model: str,
    tm: TranslationalMotion,
    im: InternalMotion | None,
    exact: JacobiForms | None,
    rtol: float,
) -> Trajectory:
    n = ts.size
    u, v, alpha_tr, p_u = tm.evaluate(ts)
    if im is None:
        lam = beta = p_lam = p_beta = np.zeros(n)
        alpha = state.alpha + alpha_tr + state.p_alpha * ts / params.I
        method = "exact: closed form (eq69-eq72, eq76)"
    elif exact is not None:
        if n:
            try:
                sol = ExactInternal.solve(exact, state.p_alpha, state.p_beta, float(ts[0]), float(ts[-1]))
            except RuntimeError:  # e.g. grazing lambda = 0, where y - 1 loses its digits
                return _evaluate(params, state, ts, model, tm, im, None, rtol)
            lam, p_lam, alpha_int, beta_int = (x[0] for x in sol.evaluate(ts))
        else:
            lam = p_lam = alpha_int = beta_int = np.zeros(0)
        alpha = state.alpha + alpha_tr + alpha_int
        beta = state.beta + beta_int
        p_beta = np.full(n, state.p_beta)
        method = "exact: closed form translation (eq69-eq72) + Jacobi elliptic internal motion (eq70, eq72, eq73)"
    else:
        lam, p_lam, alpha_int, beta_int = im.evaluate(ts, rtol=rtol, atol=rtol)
        ok = np.isfinite(lam)
        if not ok.all():  # stopped just short of a collapse: keep the samples before it
            keep = np.flatnonzero(ok)
            sl = slice(keep.min(), keep.max() + 1) if keep.size else slice(0, 0)
            ts, u, v, alpha_tr, p_u = ts[sl], u[sl], v[sl], alpha_tr[sl], p_u[sl]
            lam, p_lam, alpha_int, beta_int = lam[sl], p_lam[sl], alpha_int[sl], beta_int[sl]
        alpha = state.alpha + alpha_tr + alpha_int
        beta = state.beta + beta_int
        p_beta = np.full(ts.size, state.p_beta)
        method = f"numerical: closed form translation (eq69-eq72) + DOP853 internal motion (rtol={rtol:g})"
    return Trajectory(
        t=ts,
        u=u,
        v=v,
        alpha=alpha,
        beta=beta,
        lam=lam,
        p_u=p_u,
        p_v=np.full(ts.size, state.p_v),
        p_alpha=np.full(ts.size, state.p_alpha),
        p_beta=p_beta,
        p_lam=p_lam,
        params=params,
        model=model,
        method=method,
    )


def _falls_into_pole_A3(params: Params, state: State, t: Array, model: str) -> Trajectory:
    """A3 <= 0 (only with a strongly negative kappa3): x is not oscillating and the body
    falls into a pole in finite time. Integrate eq56 up to the fall and raise."""
    mR2 = params.mR2
    x0, xd0 = -math.cos(state.u), math.sin(state.u) * state.p_u / mR2
    e_tr = translational_energy(params, state.u, state.p_u, state.p_v, state.p_alpha)
    A2 = state.p_v * state.p_alpha + params.kappa[1]
    A3 = 2.0 * mR2 * float(e_tr) + state.p_alpha**2 + params.kappa[2]
    g = math.sqrt(-A3) / mR2 if A3 < 0 else 0.0

    def x_of(tt: float) -> float:  # exact x(t) for A3 <= 0
        if g == 0.0:
            return x0 + xd0 * tt + 0.5 * A2 / mR2**2 * tt * tt
        xc = A2 / A3
        return xc + (x0 - xc) * math.cosh(g * tt) + xd0 / g * math.sinh(g * tt)

    def hit(sign: float) -> float:
        tt, step = 0.0, 1e-3 * mR2
        while abs(x_of(sign * (tt + step))) < 1.0 and tt < 1e6:
            tt += step
            step *= 1.5
        lo, hi = tt, tt + step
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if abs(x_of(sign * mid)) < 1.0 else (lo, mid)
        return sign * lo

    t_hi, t_lo = hit(1.0), hit(-1.0)
    inside = (t > t_lo) & (t < t_hi)
    if model == "incompressible":
        im = InternalMotion.from_state(params, state.lam, state.p_lam, state.p_alpha, state.p_beta)
        c_lo, c_hi = im.collapse_times()
        inside &= (t > c_lo) & (t < c_hi)
    ts = t[inside]
    # stop the chart integration short of the pole, where eq56 itself is singular
    guard = 1e-6 * mR2
    ts_safe = ts[(ts > t_lo + guard) & (ts < t_hi - guard)]
    y = integrate_eq56(params, state, ts_safe, model, rtol=1e-12, atol=1e-12) if ts_safe.size else np.empty((0, 10))
    n = ts_safe.size
    zeros = np.zeros(n)
    if model == "gyroscope":
        cols = dict(
            u=y[:, 0],
            v=y[:, 1],
            alpha=y[:, 2],
            beta=zeros,
            lam=zeros,
            p_u=y[:, 3],
            p_v=y[:, 4],
            p_alpha=y[:, 5],
            p_beta=zeros,
            p_lam=zeros,
        )
    else:
        cols = dict(
            u=y[:, 0],
            v=y[:, 1],
            alpha=y[:, 2],
            beta=y[:, 3],
            lam=y[:, 4],
            p_u=y[:, 5],
            p_v=y[:, 6],
            p_alpha=y[:, 7],
            p_beta=y[:, 8],
            p_lam=y[:, 9],
        )
    traj = Trajectory(t=ts_safe, params=params, model=model, method="numerical: DOP853 on eq56 (A3 <= 0)", **cols)
    if n == t.size:
        return traj
    t_sing = t_hi if t.max() >= t_hi else t_lo
    raise SingularMotion(
        f"the body falls into a pole (A3 = {A3:.6g} <= 0: no oscillation in x) at t = {t_sing:.12g}",
        t=t_sing,
        kind="pole",
        trajectory=traj,
    )
