"""Embedding of the chart in R^3: the point X (eq05) and the orthonormal frame E (eq09-eq10).

Conventions (written once, used everywhere):
- X = R (sin u cos v, sin u sin v, cos u); u in [0, pi] from the north pole (+z), v the
  longitude from +x towards +y. Outward normal n = X / R.
- E_u = dX/du / R (southward along the meridian), E_v = dX/dv / (R sin u) (eastward);
  (E_u, E_v, n) is right-handed.
- The body's frame is e_A = E_B phi^B_A with the paper's E_1 = E_u and E_2 = -E_v. With
  E_2 = +E_v (eq10) the connection coefficients eq20 give the drift chi_dr = cos u v' S^T,
  the opposite sign of the printed eq22 (chi_dr = cos u v' S), on which eq30, eq36 and
  hence eq55 are built. Taking E_2 = -E_v makes eq22 and therefore the paper's Hamiltonian
  geometrically exact: alpha and beta then turn clockwise seen from outside the sphere,
  and alpha' - cos u v' (eq49) is the body's rotation rate relative to a parallel-
  transported frame.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["body_frame", "frame", "position", "rotation", "stretch"]

Array = NDArray[np.float64]


def position(u: ArrayLike, v: ArrayLike, R: float = 1.0) -> Array:
    """X(u, v) of eq05, shape (..., 3)."""
    u, v = np.asarray(u, dtype=float), np.asarray(v, dtype=float)
    su = np.sin(u)
    return R * np.stack([su * np.cos(v), su * np.sin(v), np.cos(u)], axis=-1)


def frame(u: ArrayLike, v: ArrayLike) -> tuple[Array, Array, Array]:
    """(E_1, E_2, n) = (E_u, -E_v, X/R) at (u, v), each shape (..., 3) (eq09-eq10, see above)."""
    u, v = np.asarray(u, dtype=float), np.asarray(v, dtype=float)
    cu, su, cv, sv = np.cos(u), np.sin(u), np.cos(v), np.sin(v)
    e_u = np.stack([cu * cv, cu * sv, -su], axis=-1)
    e_v = np.stack([-sv, cv, np.zeros_like(cv)], axis=-1)
    n = np.stack([su * cv, su * sv, cu], axis=-1)
    return e_u, -e_v, n


def rotation(angle: ArrayLike) -> Array:
    """L(angle) = R(angle) of eq24, shape (..., 2, 2)."""
    a = np.asarray(angle, dtype=float)
    c, s = np.cos(a), np.sin(a)
    return np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)


def stretch(lam: ArrayLike) -> Array:
    """D(lam) = diag(e^lam, e^-lam) of eq24, shape (..., 2, 2)."""
    lam = np.asarray(lam, dtype=float)
    z = np.zeros_like(lam)
    return np.stack([np.stack([np.exp(lam), z], -1), np.stack([z, np.exp(-lam)], -1)], -2)


def body_frame(u: ArrayLike, v: ArrayLike, alpha: ArrayLike, beta: ArrayLike, lam: ArrayLike) -> tuple[Array, Array]:
    """The body's frame e_A = E_B phi^B_A, phi = L(alpha) D(lam) R(beta)^-1 (eq24), as two
    tangent vectors (e_1, e_2), each shape (..., 3). det phi = 1: the image of the unit
    disc has area pi (incompressible)."""
    E1, E2, _ = frame(u, v)
    phi = rotation(alpha) @ stretch(lam) @ np.swapaxes(rotation(beta), -1, -2)
    e1 = phi[..., 0, 0, None] * E1 + phi[..., 1, 0, None] * E2
    e2 = phi[..., 0, 1, None] * E1 + phi[..., 1, 1, None] * E2
    return e1, e2
