"""Internal motion of the incompressible body: lambda, beta and the internal part of alpha.

With y = cosh 2 lambda the energy integral eq62 reads p_lambda^2 sinh^2 2lambda = P(y),

    P(y) = C5^2 y^3 - B1 y^2 - B2 y + sigma1                       (eq66, eq68)
    t(y) = (I/2) int y dy / sqrt(P(y))                               (eq70)

so the motion fills the interval of y >= 1 around y0 where P >= 0, turning at its simple
roots. P(1) = -((p_alpha + p_beta)^2 + sigma2): if that is positive the interval reaches
y = 1 and the body collapses into lambda = 0 in finite time (a real singularity).

The time series lambda(t), p_lambda(t), alpha_int(t), beta(t) come from a DOP853
integration of Hamilton's equations of the lambda terms of eq55 (eq48, eq49, eq58), which
is regular through the turning points; the collapse time is the exact quadrature eq70.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import quad, solve_ivp

from .constants import internal_cubic
from .hamiltonian import internal_energy
from .params import Params

__all__ = ["InternalMotion", "P_roots", "allowed_interval", "cubic_P", "t_of_y"]

Array = NDArray[np.float64]

#: the integration stops when lambda falls below this on its way into a collapse
LAMBDA_STOP = 1e-5


def cubic_P(C5sq: float, B1: float, B2: float, sigma1: float) -> np.poly1d:
    """P(y) = C5^2 y^3 - B1 y^2 - B2 y + sigma1 of eq70."""
    return np.poly1d([C5sq, -B1, -B2, sigma1])


def P_roots(P: np.poly1d) -> Array:
    """Real roots of P, sorted, polished by Newton steps."""
    coeffs = np.trim_zeros(P.coeffs, "f")
    if coeffs.size <= 1:
        return np.empty(0)
    r = np.roots(coeffs)
    scale = np.maximum(1.0, np.abs(r))
    real = np.sort(r[np.abs(r.imag) <= 1e-7 * scale].real)
    dP = P.deriv()
    for _ in range(3):
        d = dP(real)
        step = np.where(d != 0.0, P(real) / np.where(d != 0.0, d, 1.0), 0.0)
        real = real - step
    return np.sort(real)


def allowed_interval(P: np.poly1d, y0: float) -> tuple[float, float]:
    """(y_lo, y_hi): the interval around y0 bounded by the roots of P nearest to y0
    (y_lo < 1 means the interval reaches the collapse y = 1; y_hi = inf: escape)."""
    roots = P_roots(P)
    below = roots[roots <= y0 * (1 + 1e-12)]
    above = roots[roots >= y0 * (1 - 1e-12)]
    y_lo = float(below.max()) if below.size else -math.inf
    y_hi = float(above.min()) if above.size else math.inf
    if y_lo == y_hi:  # y0 at a root: pick the side where P > 0 (or a double root)
        h = 1e-6 * max(1.0, abs(y0))
        if P(y0 + h) > 0 and above.size > 1:
            y_hi = float(above[above > y0 * (1 + 1e-12)].min(initial=math.inf))
        elif P(y0 + h) > 0:
            y_hi = math.inf
        elif P(y0 - h) > 0:
            y_lo = float(below[below < y0 * (1 - 1e-12)].max(initial=-math.inf))
    return y_lo, y_hi


def is_root(P: np.poly1d, y: float) -> bool:
    """|P(y)| negligible against the size of its terms (a turning point)."""
    terms = np.abs(P.coeffs) * np.abs(y) ** np.arange(P.order, -1, -1)
    return bool(abs(P(y)) <= 1e-10 * terms.sum())


def _piece_from_root(P: np.poly1d, root: float, other: float) -> float:
    """int y dy / sqrt(P) from a simple root of P to ``other``, with y = root +/- w^2 and
    P deflated by (y - root), so that the integrand is smooth (no 1/sqrt singularity)."""
    Q, _ = np.polydiv(P.coeffs, np.array([1.0, -root]))
    Q = np.poly1d(Q)
    sgn = 1.0 if other > root else -1.0  # y = root + sgn w^2, P = w^2 * (sgn Q)

    def f(w: float) -> float:
        y = root + sgn * w * w
        q = sgn * Q(y)
        return 2.0 * y / math.sqrt(q) if q > 0 else 0.0

    val, _ = quad(f, 0.0, math.sqrt(abs(other - root)), limit=200, epsabs=0.0, epsrel=1e-13)
    return sgn * val


def t_of_y(P: np.poly1d, I: float, y_a: float, y_b: float) -> float:
    """(I/2) int_{y_a}^{y_b} y dy / sqrt(P(y)) (eq70) for P > 0 inside; either end may be a
    simple root of P (a turning point), integrated exactly by a change of variable."""
    if y_b < y_a:
        return -t_of_y(P, I, y_b, y_a)
    if y_b == y_a:
        return 0.0
    ra, rb = is_root(P, y_a), is_root(P, y_b)
    if ra and rb:
        mid = 0.5 * (y_a + y_b)
        val = _piece_from_root(P, y_a, mid) - _piece_from_root(P, y_b, mid)
    elif ra:
        val = _piece_from_root(P, y_a, y_b)
    elif rb:
        val = -_piece_from_root(P, y_b, y_a)
    else:
        val, _ = quad(lambda y: y / math.sqrt(max(P(y), 1e-300)), y_a, y_b, limit=200, epsabs=0.0, epsrel=1e-13)
    return 0.5 * I * val


@dataclass(frozen=True)
class InternalMotion:
    """The internal motion of one state of the incompressible model."""

    params: Params
    p_alpha: float
    p_beta: float
    lam0: float
    p_lam0: float
    C5sq: float
    B1: float
    B2: float

    @classmethod
    def from_state(cls, params: Params, lam0: float, p_lam0: float, p_alpha: float, p_beta: float) -> InternalMotion:
        if not lam0 > 0.0:
            raise ValueError(
                f"lam must be > 0 for the incompressible model (eq55 is singular at lam = 0), got {lam0!r}"
            )
        c5sq = 2.0 * params.I * float(internal_energy(params, lam0, p_lam0, p_alpha, p_beta))
        if not math.isfinite(c5sq):
            raise ValueError(f"the internal energy is not finite at lam = {lam0!r}")
        b1, b2 = internal_cubic(c5sq, p_alpha, p_beta, params)
        return cls(params, p_alpha, p_beta, lam0, p_lam0, c5sq, b1, b2)

    @property
    def P(self) -> np.poly1d:
        return cubic_P(self.C5sq, self.B1, self.B2, self.params.sigma[0])

    @property
    def y0(self) -> float:
        return math.cosh(2.0 * self.lam0)

    def interval(self) -> tuple[float, float]:
        """The y-interval filled by the motion (see :func:`allowed_interval`)."""
        return allowed_interval(self.P, self.y0)

    def _direction(self) -> float:
        """+1 if y grows at t = 0+, -1 if it shrinks (at a turning point: by the sign of P')."""
        if self.p_lam0 != 0.0:
            return math.copysign(1.0, self.p_lam0)
        dP = float(self.P.deriv()(self.y0))
        return 1.0 if dP >= 0.0 else -1.0

    def collapse_times(self) -> tuple[float, float]:
        """(t_before, t_after): the exact times (eq70) of the collapse into lambda = 0 before
        and after t = 0, or (-inf, inf) when the barrier (p_alpha + p_beta)^2 + sigma2 > 0."""
        y_lo, y_hi = self.interval()
        if y_lo >= 1.0:
            return -math.inf, math.inf
        P, I, y0 = self.P, self.params.I, self.y0
        down = t_of_y(P, I, 1.0, y0)  # time to fall from y0 to 1 going straight down
        bounce = t_of_y(P, I, y0, y_hi) + t_of_y(P, I, 1.0, y_hi) if math.isfinite(y_hi) else math.inf
        if self._direction() < 0:
            return -bounce, down
        return -down, bounce

    def _rhs(self):  # type: ignore[no-untyped-def]
        I = self.params.I
        s1, s2, s3 = self.params.sigma
        p_a, p_b = self.p_alpha, self.p_beta
        S2 = (p_a + p_b) ** 2 + s2
        S3 = (p_a - p_b) ** 2 + s3
        sinh, cosh = math.sinh, math.cosh

        def rhs(t: float, z: list[float]) -> list[float]:
            lam, p_l = z[0], z[1]
            c2, sh2 = cosh(2.0 * lam), sinh(2.0 * lam)
            sh, ch = sinh(lam), cosh(lam)
            inv = 1.0 / (I * sh2 * sh2)
            return [
                p_l / (I * c2),  # eq48
                (p_l * p_l + s1) * sh2 / (I * c2 * c2)
                + S2 * ch / (4.0 * I * sh**3)
                + S3 * sh / (4.0 * I * ch**3),  # eq58
                (c2 * p_a + p_b) * inv,  # eq49
                (p_a + c2 * p_b) * inv,  # eq48
            ]

        return rhs

    def evaluate(self, times: ArrayLike, rtol: float = 1e-12, atol: float = 1e-12) -> tuple[Array, Array, Array, Array]:
        """(lambda, p_lambda, alpha_int, beta) at ``times`` (alpha_int(0) = beta(0) = 0).

        ``times`` must lie strictly inside the collapse times (see :meth:`collapse_times`).
        """
        times = np.asarray(times, dtype=float)
        out = np.empty((4, times.size))
        z0 = [self.lam0, self.p_lam0, 0.0, 0.0]
        rhs = self._rhs()

        def stop(t: float, z: list[float]) -> float:
            return z[0] - LAMBDA_STOP

        stop.terminal = True  # type: ignore[attr-defined]
        for mask in (times < 0.0, times >= 0.0):
            if not mask.any():
                continue
            te = times[mask]
            end = te.min() if te[0] < 0.0 else te.max()
            if end == 0.0:
                out[:, mask] = np.array(z0)[:, None]
                continue
            order = np.argsort(np.abs(te))
            sol = solve_ivp(rhs, (0.0, end), z0, method="DOP853", t_eval=te[order], rtol=rtol, atol=atol, events=stop)
            if sol.status < 0:
                raise RuntimeError(f"internal integration failed: {sol.message}")
            block = np.empty((4, te.size))
            n = sol.y.shape[1]
            block[:, order[:n]] = sol.y
            if n < te.size:
                block[:, order[n:]] = np.nan  # beyond a collapse: the caller cuts these off
            out[:, mask] = block
        return out[0], out[1], out[2], out[3]
