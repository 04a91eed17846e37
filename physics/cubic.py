"""Real roots of one cubic, for the internal motion's P(y) (eq70).

Scalar on purpose: the roots are needed once per body, and Python floats are ~10 times
cheaper than numpy calls on arrays of one element.
"""

from __future__ import annotations

import math

__all__ = ["cubic_roots"]

NAN = math.nan


def _polish(a: float, b: float, c: float, d: float, r: float, steps: int = 2) -> float:
    """Newton steps on a r^3 + b r^2 + c r + d, each kept only where it lowers |f| (no
    jumping between close roots; none where the derivative vanishes)."""
    for _ in range(steps):
        f = ((a * r + b) * r + c) * r + d
        fp = (3.0 * a * r + 2.0 * b) * r + c
        if not abs(fp) > 1e-300:
            break
        r_new = r - f / fp
        if abs(((a * r_new + b) * r_new + c) * r_new + d) <= abs(f):
            r = r_new
    return r


def cubic_roots(a: float, b: float, c: float, d: float) -> tuple[tuple[float, float, float], bool, tuple[float, float]]:
    """Roots of a z^3 + b z^2 + c z + d (a > 0).

    Returns (roots, real3, pair): with real3 the three real roots in increasing order;
    otherwise roots[0] is the one real root (roots[1:] NaN) and pair = (Re, |Im|) of the
    complex pair. Trigonometric form for three real roots, Cardano (without cancellation)
    otherwise, then Newton polishing.
    """
    B, C, D = b / a, c / a, d / a
    shift = B / 3.0
    p = C - B * B / 3.0
    q = 2.0 * B**3 / 27.0 - B * C / 3.0 + D
    disc = (q / 2.0) ** 2 + (p / 3.0) ** 3  # <= 0: three real roots
    if disc <= 0.0:
        m = 2.0 * math.sqrt(max(-p / 3.0, 0.0))
        arg = 3.0 * q / (p * m) if m > 0.0 else 0.0
        th = math.acos(min(1.0, max(-1.0, arg))) / 3.0
        three = sorted(_polish(a, b, c, d, m * math.cos(th - 2.0 * math.pi * k / 3.0) - shift) for k in (2, 1, 0))
        return (three[0], three[1], three[2]), True, (NAN, NAN)
    big = (-1.0 if q >= 0.0 else 1.0) * math.cbrt(abs(q) / 2.0 + math.sqrt(disc))  # != 0 as disc > 0
    r = _polish(a, b, c, d, big - p / (3.0 * big) - shift)
    # the complex pair from the deflated quadratic z^2 + (B + r) z + (C + (B + r) r)
    ssum = -(B + r)
    re = ssum / 2.0
    im = math.sqrt(max(C - r * ssum - re * re, 0.0))
    return (r, NAN, NAN), False, (re, im)
