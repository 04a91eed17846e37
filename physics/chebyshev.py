"""Chebyshev series on [-1, 1]: coefficients from values at Lobatto points, antiderivative,
evaluation. Used to carry the exact internal motion between its node values."""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

__all__ = ["antiderivative_matrix", "basis", "coefficient_matrix", "lobatto"]

Array = NDArray[np.float64]


@lru_cache(maxsize=8)
def lobatto(degree: int) -> Array:
    """The degree + 1 Chebyshev-Lobatto points -cos(pi j / degree), ascending."""
    x = -np.cos(np.pi * np.arange(degree + 1) / degree)
    x.setflags(write=False)
    return x


@lru_cache(maxsize=8)
def coefficient_matrix(degree: int) -> Array:
    """M with c = M @ f: Chebyshev coefficients c_0..c_d of the interpolant through the
    values f at :func:`lobatto` points (the discrete cosine transform of type I)."""
    d = degree
    j = np.arange(d + 1)
    T = np.cos(np.pi * np.outer(j, d - j) / d)  # T_k(x_j) with x_j = -cos(pi j / d) = cos(pi (d - j) / d)
    w = np.ones(d + 1)
    w[0] = w[-1] = 0.5
    M = (2.0 / d) * T * w[None, :]
    M[0] *= 0.5
    M[-1] *= 0.5
    M.setflags(write=False)
    return M


@lru_cache(maxsize=8)
def antiderivative_matrix(degree: int) -> Array:
    """A ((d + 2) x (d + 1)) with C = A @ c: coefficients of int_{-1}^{x} f, zero at x = -1."""
    d = degree
    A = np.zeros((d + 2, d + 1))
    A[1, 0] = 1.0
    if d >= 2:
        A[1, 2] = -0.5
    for k in range(2, d + 2):
        A[k, k - 1] += 1.0 / (2.0 * k)
        if k + 1 <= d:
            A[k, k + 1] -= 1.0 / (2.0 * k)
    signs = (-1.0) ** np.arange(d + 2)
    A[0] = -(signs[1:, None] * A[1:]).sum(axis=0)
    A.setflags(write=False)
    return A


def basis(x: Array, n: int) -> Array:
    """T_0(x) .. T_{n-1}(x), shape (n,) + x.shape (k first, so that each step of the
    three-term recurrence writes one contiguous row)."""
    out = np.empty((n, *x.shape))
    out[0] = 1.0
    if n > 1:
        out[1] = x
    x2 = 2.0 * x
    for k in range(2, n):
        np.multiply(x2, out[k - 1], out=out[k])
        out[k] -= out[k - 2]
    return out
