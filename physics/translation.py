"""Closed-form translational motion on the sphere (eq61, eq67, eq69, eq71, eq72).

x = -cos u is exactly harmonic for any constants (see the physics notes):

    (m R^2 dx/dt)^2 = A1 + 2 A2 x - A3 x^2           (eq69)
    x(t) = x_c + A sin(theta),  theta = omega t + theta0,
    x_c = A2 / A3,  A^2 = A1 / A3 + x_c^2,  omega = sqrt(A3) / (m R^2)   (A3 > 0).

With 1/(1 - x^2) split into partial fractions, v (eq71) and the translational part of alpha
(eq72) are sums of the elementary integral

    int dpsi / (b + A cos psi) = (1/s) [psi - 2 atan2(rho sin psi, 1 + rho cos psi)],
    s = sqrt(b^2 - A^2),  rho = A / (b + s),

which is continuous in psi for |rho| < 1. At a pole passage (s = 0, |rho| = 1) its
coefficient stays finite and the formula jumps by pi: v jumps by pi (the chart must) while
the point on the sphere moves smoothly. 1 - x and 1 + x are computed as sums of
non-negative terms, so positions near the poles do not suffer cancellation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .constants import translational_quadratic
from .hamiltonian import barrier_W, pole_numerators
from .params import Params

__all__ = ["TranslationalMotion", "elementary_F", "sin_cos", "x_of_t"]

Array = NDArray[np.float64]


def x_of_t(A1: float, A2: float, A3: float, mR2: float, t: ArrayLike, t0: float = 0.0) -> Array:
    """x(t) = A2/A3 + sqrt(A1/A3 + (A2/A3)^2) sin(sqrt(A3) (t - t0) / (m R^2)) (eq69 inverted).

    The physics notes' form; needs A3 > 0 and a real amplitude.
    """
    if not A3 > 0.0:
        raise ValueError(f"A3 must be > 0 for the harmonic form, got {A3!r}")
    amp2 = A1 / A3 + (A2 / A3) ** 2
    if amp2 < 0.0:
        raise ValueError(f"A1/A3 + (A2/A3)^2 must be >= 0 (a real amplitude), got {amp2!r}")
    t = np.asarray(t, dtype=float)
    return A2 / A3 + math.sqrt(amp2) * np.sin(math.sqrt(A3) * (t - t0) / mR2)


def sin_cos(th: Array) -> tuple[Array, Array]:
    """(sin th, cos th) from t = tan(th / 2): 2 t / (1 + t^2), (1 - t^2) / (1 + t^2).

    Within one ulp of np.sin, np.cos (the absolute error of either is the rounding of th
    itself), and two to three times faster: numpy's float64 tan is vectorised, its sin and
    cos are not."""
    tau = np.tan(0.5 * th)
    t2 = tau * tau
    inv = 1.0 / (1.0 + t2)
    return (2.0 * tau) * inv, (1.0 - t2) * inv


def elementary_F(psi: ArrayLike, rho: float) -> Array:
    """s * int_0^psi dphi / (b + A cos phi) = psi - 2 atan2(rho sin psi, 1 + rho cos psi).

    rho = A / (b + s) in [-1, 1]; continuous in psi for |rho| < 1, a staircase of 2 pi
    steps at psi = pi (mod 2 pi) for |rho| = 1.
    """
    psi = np.asarray(psi, dtype=float)
    return psi - 2.0 * np.arctan2(rho * np.sin(psi), 1.0 + rho * np.cos(psi))


@dataclass(frozen=True)
class _Pole:
    """One pole's term of the partial fractions: 1 -/+ x = b + A cos(theta + shift), and
    pm * int dpsi / (b + A cos psi) in the form its barrier N calls for:

    - "circ" (N > 0, or N = 0 with a regular potential): the orbit stays off the pole or
      passes through it; coef = pm / s and the continuous form of elementary_F;
    - "log" (N < 0: an attractive pole, A > b): (2 / s') artanh(q tan(psi / 2)) with
      s' = sqrt(A^2 - b^2), q = sqrt((A - b) / (A + b)), valid until the body falls in;
    - "touch" (N = 0 with a singular potential, A = b): tan(psi / 2) / b, until it touches.
    """

    b: float  # 1 - x_c (south) or 1 + x_c (north)
    shift: float  # +pi/2 (south) or -pi/2 (north)
    N: float  # barrier numerator at this pole
    K: float  # its kappa part
    coef: float  # "circ": (p_v -/+ p_alpha) / s, finite at a regular passage; else p_v -/+ p_alpha
    rho: float
    nearest: float  # 1 - x_max (south) or 1 + x_min (north); negative when the orbit overshoots it
    kind: str = "circ"
    s_log: float = 0.0
    q: float = 0.0

    def F(self, theta: Array) -> Array:
        psi = np.asarray(theta, dtype=float) + self.shift
        if self.kind == "circ":
            return self.coef * elementary_F(psi, self.rho)
        half = np.tan(0.5 * (np.mod(psi + np.pi, 2 * np.pi) - np.pi))  # the window around psi = 0 (mod 2 pi)
        if self.kind == "log":
            return self.coef * (2.0 / self.s_log) * np.arctanh(np.clip(self.q * half, -1.0, 1.0))
        return self.coef * half / self.b


@dataclass(frozen=True)
class TranslationalMotion:
    """The translational motion of one state, evaluated in closed form at any time.

    Built with :meth:`from_state`; :meth:`stack` puts many motions (both poles of the
    regular "circ" kind) into one whose fields are (N, 1) arrays, evaluated at once on
    times of shape (T,) or (N, T). Only A3 > 0 (oscillation in x) is handled here; with
    A3 <= 0 the body always falls into a pole (see :meth:`singular_times`).
    """

    params: Params
    p_v: float
    p_alpha: float
    v0: float
    A1: float
    A2: float
    A3: float
    x_c: float
    A: float
    omega: float
    theta0: float
    south: _Pole
    north: _Pole

    @classmethod
    def from_state(
        cls, params: Params, u0: float, v0: float, p_u0: float, p_v: float, p_alpha: float
    ) -> TranslationalMotion:
        """Constants of the closed form from the state at t = 0."""
        mR2 = params.mR2
        opx0 = 2.0 * math.sin(0.5 * u0) ** 2
        omx0 = 2.0 * math.cos(0.5 * u0) ** 2
        x0 = -math.cos(u0)
        w0 = float(barrier_W(params, opx0, omx0, p_v, p_alpha))
        if not math.isfinite(w0):
            raise ValueError("the state sits at a pole with an infinite barrier (N(cos u) != 0 at sin u = 0)")
        C1sq = p_u0**2 + w0
        A1, A2, A3 = translational_quadratic(C1sq, p_v, p_alpha, params)
        if not A3 > 0.0:
            raise ValueError(
                f"A3 = C1^2 + p_alpha^2 + kappa3 must be > 0 for a bounded translational motion, got {A3!r}"
            )
        omega = math.sqrt(A3) / mR2
        x_c = A2 / A3
        xdot0 = math.sin(u0) * p_u0 / mR2
        d0 = x0 - x_c
        A = math.hypot(d0, xdot0 / omega)
        theta0 = math.atan2(d0, xdot0 / omega)
        n_north, n_south = pole_numerators(params, p_v, p_alpha)
        k1, k2, k3 = params.kappa
        poles = []
        for b, shift, N, K, pm in (
            (1.0 - x_c, 0.5 * math.pi, n_south, k1 - 2.0 * k2 + k3, p_v - p_alpha),
            (1.0 + x_c, -0.5 * math.pi, n_north, k1 + 2.0 * k2 + k3, p_v + p_alpha),
        ):
            s2 = N / A3  # = (1 -/+ x_max)(1 -/+ x_min), accurate: no cancellation
            kind, s_log, q = "circ", 0.0, 0.0
            nearest = s2 / (b + A) if b + A > 0.0 else 0.0
            if N > 0.0:
                s = math.sqrt(s2)
                coef = pm / s
            elif N == 0.0 and K == 0.0:
                s = 0.0  # regular passage through the pole: coef -> sign(pm) sqrt(A3)
                coef = math.copysign(math.sqrt(A3), pm) if pm != 0.0 else math.sqrt(A3)
                nearest = 0.0
            elif N == 0.0:
                s, coef, kind, nearest = 0.0, pm, "touch", 0.0  # touches a singular pole: see singular_times
            else:
                s, coef, kind = 0.0, pm, "log"  # falls into an attractive pole: see singular_times
                s_log = math.sqrt(-s2)
                q = math.sqrt(max(A - b, 0.0) / (A + b))
            rho = A / (b + s) if b + s > 0.0 else 0.0
            rho = min(1.0, max(-1.0, rho))
            poles.append(
                _Pole(b=b, shift=shift, N=N, K=K, coef=coef, rho=rho, nearest=nearest, kind=kind, s_log=s_log, q=q)
            )
        return cls(
            params=params,
            p_v=p_v,
            p_alpha=p_alpha,
            v0=v0,
            A1=A1,
            A2=A2,
            A3=A3,
            x_c=x_c,
            A=A,
            omega=omega,
            theta0=theta0,
            south=poles[0],
            north=poles[1],
        )

    @classmethod
    def stack(cls, motions: list[TranslationalMotion]) -> TranslationalMotion:
        """N motions as one with (N, 1) array fields (all poles must be of the "circ" kind)."""
        if any(m.south.kind != "circ" or m.north.kind != "circ" for m in motions):
            raise ValueError("only motions whose poles are both of the regular kind can be stacked")

        def col(objs: list[Any], name: str) -> Array:
            return np.array([getattr(o, name) for o in objs], dtype=float)[:, None]

        poles = {}
        for side in ("south", "north"):
            objs = [getattr(m, side) for m in motions]
            fields = {f: col(objs, f) for f in ("b", "shift", "N", "K", "coef", "rho", "nearest", "s_log", "q")}
            poles[side] = _Pole(kind="circ", **fields)  # type: ignore[arg-type]
        names = ("p_v", "p_alpha", "v0", "A1", "A2", "A3", "x_c", "A", "omega", "theta0")
        scalars = {f: col(motions, f) for f in names}
        return cls(params=motions[0].params, **scalars, **poles)  # type: ignore[arg-type]

    # -- the motion -------------------------------------------------------------------
    @property
    def period(self) -> float:
        """Period of x(t): 2 pi m R^2 / sqrt(A3)."""
        return 2.0 * math.pi / self.omega

    @property
    def x_range(self) -> tuple[float, float]:
        """(x_min, x_max) of the orbit, clipped to [-1, 1]."""
        return max(-1.0, self.x_c - self.A), min(1.0, self.x_c + self.A)

    def theta(self, t: ArrayLike) -> Array:
        return self.omega * np.asarray(t, dtype=float) + self.theta0

    def x(self, t: ArrayLike) -> Array:
        """x(t) = -cos u(t)."""
        return self.x_c + self.A * np.sin(self.theta(t))

    def _one_pm_x(self, sin_th: Array, cos_th: Array) -> tuple[Array, Array]:
        """(1 + x, 1 - x) from sin and cos of the phase: x_min/x_max's distance to the pole
        plus A (1 +/- sin theta), where 1 - |sin| = cos^2 / (1 + |sin|) has no cancellation."""
        big = 1.0 + np.abs(sin_th)
        small = cos_th * cos_th / big
        up = sin_th > 0.0
        opx = self.north.nearest + self.A * np.where(up, big, small)
        omx = self.south.nearest + self.A * np.where(up, small, big)
        return opx, omx

    def one_pm_x(self, t: ArrayLike) -> tuple[Array, Array]:
        """(1 + x, 1 - x) at t as sums of non-negative terms (no cancellation at a pole)."""
        th = self.theta(t)
        return self._one_pm_x(*sin_cos(th))

    def xdot(self, t: ArrayLike) -> Array:
        """dx/dt."""
        return self.A * self.omega * np.cos(self.theta(t))

    def u(self, t: ArrayLike) -> Array:
        """Polar angle u(t) in [0, pi], from 1 +/- x (accurate near both poles)."""
        opx, omx = self.one_pm_x(t)
        return np.arctan2(np.sqrt(opx * omx), 0.5 * (omx - opx))

    def _angles(self, t: Array, th: Array, sin_th: Array, cos_th: Array) -> tuple[Array, Array]:
        s, n = self.south, self.north
        scale = 1.0 / (2.0 * self.params.mR2 * self.omega)
        rate_a = -self.p_alpha / self.params.mR2
        if s.kind == "circ" and n.kind == "circ":
            # elementary_F at psi = theta + pi/2 (south), theta - pi/2 (north), whose sin and
            # cos are +cos, -sin and -cos, +sin of theta (the constants pi/2 cancel); the
            # terms linear in theta = omega t + theta0 are gathered into the coefficients of t
            th0 = self.theta0
            sin, cos, atan2 = (
                (math.sin, math.cos, math.atan2) if isinstance(th0, float) else (np.sin, np.cos, np.arctan2)
            )
            s0, c0 = sin(th0), cos(th0)
            ks, kn = 2.0 * scale * s.coef, 2.0 * scale * n.coef
            at_s = np.arctan2(s.rho * cos_th, 1.0 - s.rho * sin_th)
            at_n = np.arctan2(-n.rho * cos_th, 1.0 + n.rho * sin_th)
            at_s0, at_n0 = atan2(s.rho * c0, 1.0 - s.rho * s0), atan2(-n.rho * c0, 1.0 + n.rho * s0)
            # F_s(th) - F_s(th0) = coef_s (th - th0 - 2 (at_s - at_s0)), likewise north
            v_t = 0.5 * (ks + kn) * self.omega  # d/dt of scale (coef_s + coef_n) theta
            a_t = rate_a + 0.5 * (kn - ks) * self.omega
            v = (self.v0 + ks * at_s0 + kn * at_n0) + v_t * t - ks * at_s - kn * at_n
            alpha = (kn * at_n0 - ks * at_s0) + a_t * t - kn * at_n + ks * at_s
            return v, alpha
        th0 = np.asarray(self.theta0)
        fs = s.F(th) - s.F(th0)
        fn = n.F(th) - n.F(th0)
        return self.v0 + scale * (fs + fn), rate_a * t + scale * (fn - fs)

    def angles(self, t: ArrayLike) -> tuple[Array, Array]:
        """(v(t), alpha_tr(t)): eq71 and the translational part of eq72, alpha_tr(0) = 0."""
        t = np.asarray(t, dtype=float)
        th = self.theta(t)
        return self._angles(t, th, *sin_cos(th))

    def _p_u(self, cos_th: Array, opx: Array, omx: Array, sin_u: Array) -> Array:
        with np.errstate(divide="ignore", invalid="ignore"):
            direct = (self.params.mR2 * self.A * self.omega) * cos_th / sin_u  # m R^2 (dx/dt) / sin u
        near = sin_u <= 1e-7
        if not near.any():
            return direct
        xd = self.A * self.omega * cos_th
        w = barrier_W(self.params, opx, omx, self.p_v, self.p_alpha)
        C1sq = self.A3 - self.p_alpha**2 - self.params.kappa[2]
        limit = np.sign(xd) * np.sqrt(np.maximum(C1sq - np.asarray(w), 0.0))
        return np.where(near, limit, direct)

    def p_u(self, t: ArrayLike) -> Array:
        """p_u = m R^2 du/dt = m R^2 (dx/dt) / sin u, with its limit at a pole passage."""
        th = self.theta(t)
        sin_th, cos_th = sin_cos(th)
        opx, omx = self._one_pm_x(sin_th, cos_th)
        return self._p_u(cos_th, opx, omx, np.sqrt(opx * omx))

    def evaluate(self, t: ArrayLike) -> tuple[Array, Array, Array, Array]:
        """(u, v, alpha_tr, p_u) at t: :meth:`u`, :meth:`angles` and :meth:`p_u` in one pass
        (the phase, its sine and cosine, and 1 +/- x are computed once)."""
        t = np.asarray(t, dtype=float)
        th = self.theta(t)
        sin_th, cos_th = sin_cos(th)
        opx, omx = self._one_pm_x(sin_th, cos_th)
        sin_u = np.sqrt(opx * omx)
        v, alpha_tr = self._angles(t, th, sin_th, cos_th)
        u = np.arctan2(sin_u, 0.5 * (omx - opx))
        return u, v, alpha_tr, self._p_u(cos_th, opx, omx, sin_u)

    # -- parametric forms (eq69 / eq79, eq71 / eq80, eq72 / eq81) --------------------------
    def theta_of_x(self, x: ArrayLike, branch: int = 1) -> Array:
        """Phase theta of x on a branch: +1 ascending (theta in [-pi/2, pi/2]), -1
        descending (theta in [pi/2, 3 pi/2])."""
        if branch not in (1, -1):
            raise ValueError(f"branch must be +1 or -1, got {branch!r}")
        x = np.asarray(x, dtype=float)
        lo, hi = self.x_c - self.A, self.x_c + self.A
        if np.any(x < lo - 1e-12) or np.any(x > hi + 1e-12):
            raise ValueError(f"x must lie in the orbit's range [{lo:.12g}, {hi:.12g}]")
        s = np.arcsin(np.clip((x - self.x_c) / self.A, -1.0, 1.0)) if self.A > 0 else np.zeros_like(x)
        return s if branch == 1 else np.pi - s

    def t_of_x(self, x: ArrayLike, branch: int = 1) -> Array:
        """t(x) = m R^2 int dx / sqrt(A1 + 2 A2 x - A3 x^2) (eq69, eq79), the time (from this
        state's t = 0) at which the branch passes x, within one period."""
        return (self.theta_of_x(x, branch) - self.theta0) / self.omega

    def v_of_x(self, x: ArrayLike, branch: int = 1) -> Array:
        """v(x) on a branch (eq71, eq80), continuous along it."""
        return self.angles(self.t_of_x(x, branch))[0]

    def alpha_tr_of_x(self, x: ArrayLike, branch: int = 1) -> Array:
        """The translational part of alpha(x) on a branch (first integral of eq72 / eq81)."""
        return self.angles(self.t_of_x(x, branch))[1]

    # -- where the closed form stops ---------------------------------------------------
    def singular_times(self) -> tuple[float, float, str]:
        """(t_before, t_after, reason): the last time < 0 and first time > 0 at which the
        body falls into a pole with a non-vanishing barrier numerator, or (-inf, inf, "")."""
        best_b, best_f, reason = -math.inf, math.inf, ""
        for pole, sign, name in ((self.south, 1.0, "south pole (u = pi)"), (self.north, -1.0, "north pole (u = 0)")):
            if pole.N > 0.0 or (pole.N == 0.0 and pole.K == 0.0):
                continue
            if self.A == 0.0:
                continue
            r = min(1.0, pole.b / self.A)
            # x reaches the pole where sign * sin(theta) = r
            a = math.asin(r)
            roots = (a, math.pi - a) if sign > 0 else (-a, math.pi + a)
            for root in roots:
                k_f = math.ceil((self.theta0 - root) / (2.0 * math.pi))
                t_f = (root + 2.0 * math.pi * k_f - self.theta0) / self.omega
                if t_f <= 0.0:
                    t_f += 2.0 * math.pi / self.omega
                t_b = t_f - 2.0 * math.pi / self.omega
                if t_f < best_f:
                    best_f = t_f
                    reason = (
                        f"the body falls into the {name}: its barrier numerator N = {pole.N:.6g} "
                        "is not positive and the kappa potential is singular there"
                    )
                if t_b > best_b:
                    best_b = t_b
        return best_b, best_f, reason
