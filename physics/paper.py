"""The paper's section 6 case: the geodetic (spinning gyroscope) against the geodesic.

m = R = I = 1, C1 = 1, C2 = 0, kappa = 0, 25 % of E = 2 translational, so C3 = sqrt(3)
and A1 = 1, A2 = 0, A3 = 4 (eq67). The closed forms below are the paper's eq82a-eq84 as
printed; the table is the one at the end of section 6.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .params import Params, State

__all__ = [
    "PAPER_C3",
    "PAPER_DIGITS",
    "PAPER_PARAMS",
    "PAPER_TABLE",
    "PAPER_TIMES",
    "alpha_pm",
    "geodesic_state",
    "paper_state",
    "t_geodesic",
    "t_geodetic",
    "v_pm",
    "x_geodesic",
    "x_geodetic",
]

Array = NDArray[np.float64]

PAPER_PARAMS = Params(m=1.0, R=1.0, I=1.0)
PAPER_C3 = math.sqrt(3.0)

#: t = -pi/4 ... 3 pi/4 in steps of pi/8 (the table's columns)
PAPER_TIMES = np.arange(-2, 7) * (math.pi / 8.0)

#: the table as printed: x, v (degrees), alpha (degrees)
PAPER_TABLE: dict[str, tuple[float, ...]] = {
    "x": (-0.5, -0.35, 0.0, 0.35, 0.5, 0.35, 0.0, -0.35, -0.5),
    "v": (0.0, 22.2, 30.0, 22.2, 0.0, -22.2, -30.0, -22.2, 0.0),
    "alpha": (-90.0, -40.9, 0.0, 40.9, 90.0, 139.1, 180.0, 220.9, 270.0),
}
#: decimals printed in each row (a computed value reproduces the table when it rounds to it)
PAPER_DIGITS = {"x": 2, "v": 1, "alpha": 1}


def paper_state() -> State:
    """The gyroscope state at t = 0 that reproduces the table (physics notes): on the
    equator, v = pi/6, alpha = 0, p_u = +1, p_v = 0, p_alpha = sqrt(3)."""
    return State(u=math.pi / 2, v=math.pi / 6, alpha=0.0, p_u=1.0, p_v=0.0, p_alpha=PAPER_C3)


def geodesic_state(v0: float = 0.0) -> State:
    """The reference geodesic (C3 = 0): the meridian v = v0 through the equator at t = 0
    with unit speed (eq82a, eq82b)."""
    return State(u=math.pi / 2, v=v0, alpha=0.0, p_u=1.0, p_v=0.0, p_alpha=0.0)


def _domain(x: ArrayLike, half: float) -> Array:
    """x as an array on [-half, half]: values beyond it by rounding (1e-12) are clipped,
    values farther out are an error (the closed forms are not real there)."""
    x = np.asarray(x, dtype=float)
    if np.any(np.abs(x) > half * (1.0 + 1e-12)) or not np.all(np.isfinite(x)):
        raise ValueError(f"x must lie in [-{half:g}, {half:g}]")
    return np.clip(x, -half, half)


def t_geodesic(x: ArrayLike, t0: float = 0.0) -> Array:
    """eq82a: t(x) = arcsin(x) + t0 for the geodesic, x in [-1, 1]."""
    return np.arcsin(_domain(x, 1.0)) + t0


def x_geodesic(t: ArrayLike, t0: float = 0.0) -> Array:
    """eq82b: x(t) = sin(t - t0) for the geodesic."""
    return np.sin(np.asarray(t, dtype=float) - t0)


def t_geodetic(x: ArrayLike, t0: float = 0.0) -> Array:
    """eq82: t(x) = arcsin(2 x) / 2 + t0 for the geodetic, x in [-1/2, 1/2]."""
    return 0.5 * np.arcsin(2.0 * _domain(x, 0.5)) + t0


def x_geodetic(t: ArrayLike, t0: float = 0.0) -> Array:
    """eq82c: x(t) = sin(2 (t - t0)) / 2."""
    return 0.5 * np.sin(2.0 * (np.asarray(t, dtype=float) - t0))


def v_pm(x: ArrayLike, sign: int = 1, v0: float = 0.0) -> Array:
    """eq83: v_pm(x) = arctan(sqrt(1 - 4 x^2) / (pm sqrt 3)) + v0 (radians)."""
    if sign not in (1, -1):
        raise ValueError(f"sign must be +1 or -1, got {sign!r}")
    x = _domain(x, 0.5)
    return np.arctan(np.sqrt(np.maximum(1.0 - 4.0 * x * x, 0.0)) / (sign * PAPER_C3)) + v0


def alpha_pm(x: ArrayLike, sign: int = 1, alpha0: float = 0.0) -> Array:
    """eq84: alpha_pm(x) = alpha0 + [arctan((1 + 4x) / (pm sqrt(3 (1 - 4x^2))))
    - arctan((1 - 4x) / (pm sqrt(3 (1 - 4x^2))))] / 2 (radians); at x = +/- 1/2 the
    limits +/- pi/2 (times pm) are taken."""
    x = _domain(x, 0.5)
    if sign not in (1, -1):
        raise ValueError(f"sign must be +1 or -1, got {sign!r}")
    d = np.sqrt(3.0 * np.maximum(1.0 - 4.0 * x * x, 0.0))
    # arctan(a / (pm d)) = arctan2(pm a, d), which also gives the limit at d -> 0+
    a1 = np.arctan2(sign * (1.0 + 4.0 * x), d)
    a2 = np.arctan2(sign * (1.0 - 4.0 * x), d)
    return alpha0 + 0.5 * (a1 - a2)
