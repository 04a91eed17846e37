"""Straightforward numerical integrations used as independent references.

- :func:`rhs_eq56`: Hamilton's equations eq56 of eq55 / eq74 in the (u, v) chart, exactly
  as the paper writes them (singular at the poles). The benchmark's baseline and the
  tests' high-precision reference.
- :func:`integrate_monopole`: the chart-free form of the translational motion (physics
  notes), a charged particle on the sphere in a Dirac-monopole field of strength p_alpha,
  regular at the poles. Used to check pole passages.

These are not the package's propagator (see :func:`physics.simulate`); they exist so that
every closed form can be cross-checked against a plain numerical integration.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import solve_ivp

from .params import Params, State, check_model

__all__ = ["integrate_eq56", "integrate_monopole", "rhs_eq56", "state_vector"]

Array = NDArray[np.float64]


def state_vector(state: State, model: str) -> Array:
    """y = (q, p) in the order of :func:`rhs_eq56`."""
    if check_model(model) == "gyroscope":
        return np.array([state.u, state.v, state.alpha, state.p_u, state.p_v, state.p_alpha])
    return np.array(
        [
            state.u,
            state.v,
            state.alpha,
            state.beta,
            state.lam,
            state.p_u,
            state.p_v,
            state.p_alpha,
            state.p_beta,
            state.p_lam,
        ]
    )


def rhs_eq56(params: Params, model: str = "incompressible") -> Callable[[float, Array], Array]:
    """dy/dt of eq56 for eq55 (incompressible, y = (u, v, alpha, beta, lam, p_u, p_v,
    p_alpha, p_beta, p_lam)) or eq74 (gyroscope, y = (u, v, alpha, p_u, p_v, p_alpha))."""
    check_model(model)
    m, R, I = params.m, params.R, params.I
    mR2 = m * R * R
    k1, k2, k3 = params.kappa
    s1, s2, s3 = params.sigma
    sin, cos, sinh, cosh = math.sin, math.cos, math.sinh, math.cosh

    def translational(u: float, p_u: float, p_v: float, p_a: float) -> tuple[float, float, float, float]:
        su, cu = sin(u), cos(u)
        num = p_v * p_v + k1 + 2.0 * cu * (p_v * p_a + k2) + cu * cu * (p_a * p_a + k3)
        dnum = 2.0 * (p_v * p_a + k2) + 2.0 * cu * (p_a * p_a + k3)  # dN/d(cos u)
        du = p_u / mR2
        dv = (p_v + cu * p_a) / (mR2 * su * su)
        da_tr = cu * dv
        dp_u = (dnum / su + 2.0 * num * cu / su**3) / (2.0 * mR2)
        return du, dv, da_tr, dp_u

    if model == "gyroscope":

        def rhs_gyro(t: float, y: Array) -> Array:
            u, _, _, p_u, p_v, p_a = y
            du, dv, da_tr, dp_u = translational(u, p_u, p_v, p_a)
            return np.array([du, dv, da_tr + p_a / I, dp_u, 0.0, 0.0])

        return rhs_gyro

    def rhs_inc(t: float, y: Array) -> Array:
        u, _, _, _, lam, p_u, p_v, p_a, p_b, p_l = y
        du, dv, da_tr, dp_u = translational(u, p_u, p_v, p_a)
        c2, sh2 = cosh(2.0 * lam), sinh(2.0 * lam)
        sh, ch = sinh(lam), cosh(lam)
        da_int = (c2 * p_a + p_b) / (I * sh2 * sh2)
        db = (p_a + c2 * p_b) / (I * sh2 * sh2)
        dl = p_l / (I * c2)
        S2 = (p_a + p_b) ** 2 + s2
        S3 = (p_a - p_b) ** 2 + s3
        dp_l = (p_l * p_l + s1) * sh2 / (I * c2 * c2) + S2 * ch / (4.0 * I * sh**3) + S3 * sh / (4.0 * I * ch**3)
        return np.array([du, dv, da_tr + da_int, db, dl, dp_u, 0.0, 0.0, 0.0, dp_l])

    return rhs_inc


def _two_sided(
    fun: Callable[[float, Array], Array], y0: Array, times: Array, rtol: float, atol: float, method: str
) -> Array:
    """Integrate from t = 0 backward and forward to the requested times; (len(times), n)."""
    out = np.empty((times.size, y0.size))
    neg, pos = times < 0.0, times >= 0.0
    for mask, span_end in ((neg, times[neg].min(initial=0.0)), (pos, times[pos].max(initial=0.0))):
        if not mask.any():
            continue
        te = times[mask]
        if span_end == 0.0:
            out[mask] = y0
            continue
        order = np.argsort(np.abs(te))
        sol = solve_ivp(fun, (0.0, span_end), y0, method=method, t_eval=te[order], rtol=rtol, atol=atol)
        if not sol.success:
            raise RuntimeError(f"reference integration failed: {sol.message}")
        block = np.empty((te.size, y0.size))
        block[order] = sol.y.T
        out[mask] = block
    return out


def integrate_eq56(
    params: Params,
    state: State,
    times: ArrayLike,
    model: str = "incompressible",
    rtol: float = 1e-13,
    atol: float = 1e-13,
    method: str = "DOP853",
) -> Array:
    """Plain solve_ivp integration of eq56 from ``state`` at t = 0; (len(times), n) array
    in the order of :func:`state_vector`. Fails near the poles (the chart is singular)."""
    times = np.asarray(times, dtype=float)
    return _two_sided(rhs_eq56(params, model), state_vector(state, model), times, rtol, atol, method)


def integrate_monopole(
    params: Params,
    n0: ArrayLike,
    ndot0: ArrayLike,
    p_alpha: float,
    times: ArrayLike,
    rtol: float = 1e-13,
    atol: float = 1e-14,
) -> Array:
    """Chart-free translational motion (physics notes), positions n(t) = X / R, (len(times), 3):

    m R^2 n'' = -m R^2 |n'|^2 n - p_alpha (n x n') - V'(z) (e_z - z n),
    V(z) = (k1 + 2 k2 z + k3 z^2) / (2 m R^2 (1 - z^2)),  z = n . e_z = cos u.
    """
    mR2 = params.mR2
    k1, k2, k3 = params.kappa
    ez = np.array([0.0, 0.0, 1.0])
    has_kappa = any(k != 0.0 for k in params.kappa)

    def dV(z: float) -> float:
        if not has_kappa:
            return 0.0
        num = k1 + 2.0 * k2 * z + k3 * z * z
        dnum = 2.0 * k2 + 2.0 * k3 * z
        return (dnum * (1.0 - z * z) + 2.0 * z * num) / (2.0 * mR2 * (1.0 - z * z) ** 2)

    def fun(t: float, y: Array) -> Array:
        n, nd = y[:3], y[3:]
        z = n[2]
        acc = -(nd @ nd) * n - (p_alpha / mR2) * np.cross(n, nd) - (dV(z) / mR2) * (ez - z * n)
        return np.concatenate([nd, acc])

    y0 = np.concatenate([np.asarray(n0, dtype=float), np.asarray(ndot0, dtype=float)])
    return _two_sided(fun, y0, np.asarray(times, dtype=float), rtol, atol, "DOP853")[:, :3]
