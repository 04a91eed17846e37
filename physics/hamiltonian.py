"""The Hamiltonians eq55 (incompressible body) and eq74 (gyroscope), split into parts.

H = H_tr(u, p_u; p_v, p_alpha) + H_int (section 4): the translational part is the same in
both models; the internal part is eq55's lambda terms or p_alpha^2 / (2 I) (eq74).
All functions accept floats or numpy arrays (broadcasting).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .params import Params, State, check_model

__all__ = [
    "barrier_W",
    "hamiltonian",
    "internal_energy",
    "pole_numerators",
    "translational_energy",
]

Float = float | NDArray[np.float64]


def pole_numerators(params: Params, p_v: float, p_alpha: float) -> tuple[float, float]:
    """Numerator of the u-barrier of eq55 at the two poles.

    N(c) = p_v^2 + k1 + 2 c (p_v p_alpha + k2) + c^2 (p_alpha^2 + k3), c = cos u.
    Returns (N_north, N_south) = (N(+1), N(-1)): the north pole u = 0 is x = -1,
    the south pole u = pi is x = +1. The motion can pass a pole only where N = 0.
    """
    k1, k2, k3 = params.kappa
    n_north = (p_v + p_alpha) ** 2 + (k1 + 2.0 * k2 + k3)
    n_south = (p_v - p_alpha) ** 2 + (k1 - 2.0 * k2 + k3)
    return n_north, n_south


def _over(n: Float, d: Float) -> Float:
    """n / d, 0 where n = 0 (whatever d) and +/- inf where only d = 0."""
    if isinstance(n, float) and isinstance(d, float):
        if n == 0.0:
            return 0.0
        return n / d if d != 0.0 else math.copysign(math.inf, n)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(np.asarray(n) == 0.0, 0.0, n / d)


def barrier_W(params: Params, one_plus_x: ArrayLike, one_minus_x: ArrayLike, p_v: float, p_alpha: float) -> Float:
    """W = N(cos u) / sin^2 u, the u-barrier of eq61 (so that C1^2 = p_u^2 + W).

    Written as -(p_alpha^2 + k3) + N_north / (2 (1 + x)) + N_south / (2 (1 - x)) with
    x = -cos u, which is exact and regular at a pole whose numerator vanishes. Takes
    1 + x and 1 - x separately so that callers can pass them without cancellation.
    Floats in, float out (plain float arithmetic); arrays in, array out.
    """
    k3 = params.kappa[2]
    n_north, n_south = pole_numerators(params, p_v, p_alpha)
    opx, omx = _as_float_or_array(one_plus_x), _as_float_or_array(one_minus_x)
    return -(p_alpha**2 + k3) + _over(n_north, 2.0 * opx) + _over(n_south, 2.0 * omx)


def _as_float_or_array(x: ArrayLike) -> Float:
    return x if isinstance(x, float) else np.asarray(x, dtype=float)


def _one_pm_x(u: ArrayLike) -> tuple[Float, Float]:
    """(1 + x, 1 - x) for x = -cos u, without cancellation near the poles."""
    if isinstance(u, float):
        return 2.0 * math.sin(0.5 * u) ** 2, 2.0 * math.cos(0.5 * u) ** 2
    u = np.asarray(u, dtype=float)
    return 2.0 * np.sin(0.5 * u) ** 2, 2.0 * np.cos(0.5 * u) ** 2


def translational_energy(params: Params, u: ArrayLike, p_u: ArrayLike, p_v: float, p_alpha: float) -> Float:
    """H_tr = (p_u^2 + W(u)) / (2 m R^2) = C1^2 / (2 m R^2) (eq55, eq61, eq63)."""
    opx, omx = _one_pm_x(u)
    w = barrier_W(params, opx, omx, p_v, p_alpha)
    return (_as_float_or_array(p_u) ** 2 + w) / (2.0 * params.mR2)


def internal_energy(
    params: Params,
    lam: ArrayLike,
    p_lam: ArrayLike,
    p_alpha: float,
    p_beta: float,
    model: str = "incompressible",
) -> Float:
    """H_int: the lambda terms of eq55 (incompressible) or p_alpha^2 / (2 I) (eq74).

    For the incompressible model H_int = C5^2 / (2 I) (eq62, eq63); singular at lam = 0.
    """
    check_model(model)
    if model == "gyroscope":
        out = np.full(np.shape(lam), p_alpha**2 / (2.0 * params.I))
        return out if out.ndim else float(out)
    s1, s2, s3 = params.sigma
    I = params.I
    if isinstance(lam, float) and isinstance(p_lam, float) and 0.0 < abs(lam) < 300.0:
        cosh, sinh = math.cosh, math.sinh  # plain floats: no numpy call
    else:
        lam, p_lam = np.asarray(lam, dtype=float), np.asarray(p_lam, dtype=float)
        cosh, sinh = np.cosh, np.sinh
    out = (
        (p_lam**2 + s1) / (2.0 * I * cosh(2.0 * lam))
        + ((p_alpha + p_beta) ** 2 + s2) / (8.0 * I * sinh(lam) ** 2)
        + ((p_alpha - p_beta) ** 2 + s3) / (8.0 * I * cosh(lam) ** 2)
    )
    return out if isinstance(out, float) or out.ndim else float(out)


def hamiltonian(params: Params, state: State, model: str = "incompressible") -> float:
    """Total energy of a state: eq55 (incompressible) or eq74 (gyroscope)."""
    check_model(model)
    if model == "incompressible" and not state.lam > 0.0:
        raise ValueError(
            f"lam must be > 0 for the incompressible model (eq55 is singular at lam = 0), got {state.lam!r}"
        )
    e_tr = translational_energy(params, state.u, state.p_u, state.p_v, state.p_alpha)
    e_int = internal_energy(params, state.lam, state.p_lam, state.p_alpha, state.p_beta, model)
    e = float(e_tr + e_int)
    if not np.isfinite(e):
        raise ValueError(
            "the state has infinite energy: it sits at a pole where the barrier numerator "
            "of eq55 is not zero (u = 0 or pi needs N(cos u) = 0)"
        )
    return e
