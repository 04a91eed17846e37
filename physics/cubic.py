"""Real roots of many cubics at once (vectorised), for the internal motion's P(y) (eq70)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["cubic_roots"]

Array = NDArray[np.float64]


def _polish(coef: tuple[Array, Array, Array, Array], r: Array, steps: int = 2) -> Array:
    """Newton steps on a r^3 + b r^2 + c r + d (skipped where the derivative vanishes)."""
    a, b, c, d = coef
    for _ in range(steps):
        f = ((a * r + b) * r + c) * r + d
        fp = (3.0 * a * r + 2.0 * b) * r + c
        ok = np.abs(fp) > 1e-300
        step = np.where(ok, f / np.where(ok, fp, 1.0), 0.0)
        # keep a step only where it lowers |f| (no jumping between close roots)
        r_new = r - step
        f_new = ((a * r_new + b) * r_new + c) * r_new + d
        r = np.where(np.abs(f_new) <= np.abs(f), r_new, r)
    return r


def cubic_roots(a: Array, b: Array, c: Array, d: Array) -> tuple[Array, Array, Array]:
    """Roots of a z^3 + b z^2 + c z + d (a > 0), element-wise over arrays of shape (N,).

    Returns (roots, real3, pair): roots (N, 3); where real3 is True they are the three real
    roots in increasing order; elsewhere roots[:, 0] is the one real root and
    pair (N, 2) = (Re, |Im|) of the complex pair (roots[:, 1:] are then NaN).
    Trigonometric form for three real roots, Cardano otherwise, then Newton polishing.
    """
    a, b, c, d = (np.asarray(x, dtype=float) for x in (a, b, c, d))
    B, C, D = b / a, c / a, d / a
    shift = B / 3.0
    p = C - B * B / 3.0
    q = 2.0 * B**3 / 27.0 - B * C / 3.0 + D
    disc = (q / 2.0) ** 2 + (p / 3.0) ** 3  # < 0: three distinct real roots
    real3 = disc <= 0.0
    roots = np.full((*a.shape, 3), np.nan)
    pair = np.full((*a.shape, 2), np.nan)
    with np.errstate(invalid="ignore", divide="ignore"):
        # three real roots (p <= 0 here)
        m = 2.0 * np.sqrt(np.maximum(-p / 3.0, 0.0))
        arg = np.where(m > 0, 3.0 * q / np.where(m > 0, p * m, 1.0), 0.0)
        th = np.arccos(np.clip(arg, -1.0, 1.0)) / 3.0
        three = np.stack([m * np.cos(th - 2.0 * np.pi * k / 3.0) for k in (2, 1, 0)], axis=-1) - shift[..., None]
        # one real root (Cardano, written without cancellation)
        s = np.sqrt(np.maximum(disc, 0.0))
        big = -np.sign(q + (q == 0)) * np.cbrt(np.abs(q) / 2.0 + s)
        w = big - np.where(big != 0, p / (3.0 * np.where(big != 0, big, 1.0)), 0.0)
        one = w - shift
    coef = (a, b, c, d)
    if real3.any():
        three = np.sort(_polish(tuple(x[..., None] for x in coef), three), axis=-1)  # type: ignore[arg-type]
    if not real3.all():
        one = _polish(coef, one)
    roots[real3] = three[real3]
    roots[~real3, 0] = one[~real3]
    # the complex pair from the deflated quadratic z^2 + (B + r) z + (C + (B + r) r)
    r = one
    ssum = -(B + r)
    prod = C - r * ssum
    re = ssum / 2.0
    im = np.sqrt(np.maximum(prod - re * re, 0.0))
    pair[~real3, 0] = re[~real3]
    pair[~real3, 1] = im[~real3]
    return roots, real3, pair
