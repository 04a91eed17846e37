"""The internal motion in Jacobi elliptic functions: y(u) and t(u) in closed form (eq70).

With y = cosh 2 lambda and the fictitious time s, dt = (I/2) y ds, eq62 becomes
(dy/ds)^2 = P(y), P(y) = C5^2 y^3 - B1 y^2 - B2 y + sigma1 (eq66, eq68, eq70). We write
z = sgn y with sgn = sign(C5^2), so that dz/ds squared is a cubic with a positive leading
coefficient a = |C5^2|, and use the phase u = omega s. Depending on the real roots of that
cubic the motion is one of

  bounded   (three real roots r1 < r2 < r3, z in [r1, r2]):  z = r1 + (r2 - r1) sn^2 u
            omega = sqrt(a (r3 - r1)) / 2,  m = (r2 - r1) / (r3 - r1)
  escape    (three real roots, z >= r3):                     z = r1 + (r3 - r1) / sn^2 u
            same omega and m; u in (0, 2K); z -> infinity at both ends
  one root  (one real root r1, pair b +/- i c, z >= r1):     z = r1 + A (1 - cn u) / (1 + cn u)
            A = |r1 - (b + i c)|, omega = sqrt(a A),  m = (A + b - r1) / (2 A); u in (-2K, 2K)
  rest      (y0 at a double root, p_lambda = 0): z = z0, an equilibrium.

and t(u) = (I sgn / (2 omega)) int z du, in closed form through E(am u | m):

  bounded   int z du = r1 u + (r3 - r1) (u - E(u))
  escape    int z du = r1 u + (r3 - r1) (u - E(u) - cn dn / sn)
  one root  int z du = r1 u + A (u - 2 E(u) + 2 sn dn / (1 + cn)).

Double roots are the limits m = 0 and m = 1 (sn -> sin, tanh): the bounded motion then
creeps towards the unstable equilibrium. The body collapses (y = 1, lambda = 0) where z(u)
reaches sgn; those phases are found from the inverse forms, so the collapse time is exact.
JacobiForms holds N bodies (arrays of shape (N,)); each body's constants are a few dozen float
operations (:func:`_body`), the closed forms are evaluated vectorised at arrays of phases, each
phase with its body's index.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.special import ellipe, ellipj, ellipk, elliprd, elliprf

from .cubic import cubic_roots

__all__ = ["BOUNDED", "ESCAPE", "ONE_ROOT", "REST", "UNSUPPORTED", "JacobiForms"]

Array = NDArray[np.float64]
IntArray = NDArray[np.intp]

REST, BOUNDED, ESCAPE, ONE_ROOT, UNSUPPORTED = 0, 1, 2, 3, -1
MIXED = -2  # JacobiForms.single when the bodies have different forms


@dataclass(frozen=True)
class JacobiForms:
    """Closed-form internal motion of N bodies (all arrays shape (N,)).

    z = sgn * y follows the Jacobi form ``form``; u0 is the phase at t = 0;
    (u_lo, u_hi) the phases the motion may reach (collapse points, poles or +/- inf);
    periodic bodies (bounded, m < 1, no collapse) repeat with phase period 2K.
    """

    I: Array
    sgn: Array
    form: NDArray[np.int_]
    r1: Array
    D: Array  # r2 - r1 (bounded), r3 - r1 (escape), A (one root), 0 (rest)
    Dt: Array  # r3 - r1 (bounded) else D: the coefficient in int z du
    m: Array
    K: Array
    omega: Array
    u0: Array
    G0: Array
    u_lo: Array
    u_hi: Array
    collapse_lo: NDArray[np.bool_]
    collapse_hi: NDArray[np.bool_]
    periodic: NDArray[np.bool_]
    ca: Array  # a, b, c of (dz/ds)^2 = a z^3 + b z^2 + c z + d
    cb: Array
    cc: Array
    Ec: Array  # complete E(m)
    y0: Array  # y = cosh 2 lam at t = 0
    dy0: Array  # dy/ds at t = 0
    c_t: Array  # dt/du = c_t z, c_t = I sgn / (2 omega)
    inv2K: Array  # 1 / (2 K), 0 where K is infinite (m = 1)
    KmE2: Array  # 2 (K - E), 0 where K is infinite
    w2inv: Array  # 1 / (2 omega^2): d^2 z/du^2 = P'(z) w2inv
    single: int  # the form every body has, or MIXED

    # -- construction -----------------------------------------------------------------
    @classmethod
    def from_constants(
        cls,
        I: ArrayLike,
        C5sq: ArrayLike,
        B1: ArrayLike,
        B2: ArrayLike,
        sigma1: ArrayLike,
        y0: ArrayLike,
        dy_ds0: ArrayLike,
    ) -> JacobiForms:
        """From eq68's constants, y0 = cosh 2 lam0 and dy/ds at t = 0 (= sinh 2 lam0 p_lam0),
        floats or arrays (N,). Each body's roots, form and phases are a few dozen scalar
        operations (:func:`_body`)."""
        args = (I, C5sq, B1, B2, sigma1, y0, dy_ds0)
        if all(isinstance(x, float | int) for x in args):
            rows = [_body(*(float(x) for x in args))]  # type: ignore[arg-type]
        else:
            cols = np.broadcast_arrays(*(np.atleast_1d(np.asarray(x, dtype=float)) for x in args))
            rows = [_body(*vals) for vals in zip(*(col.tolist() for col in cols), strict=True)]
        cols_t = np.array(rows, dtype=float).T.copy()  # the fields of _body, in its order
        f = dict(zip(_BODY_FIELDS, cols_t, strict=True))
        form = f.pop("form").astype(np.int_)
        flags = {k: f.pop(k).astype(bool) for k in ("collapse_lo", "collapse_hi", "periodic")}
        return cls(form=form, single=_single_form(form), **flags, **f)  # type: ignore[arg-type]

    # -- the closed forms ---------------------------------------------------------------
    def subset(self, sel: IntArray) -> JacobiForms:
        """The bodies ``sel`` (an index array) as forms of their own."""
        fields = {k: getattr(self, k)[sel] for k in self.__dataclass_fields__ if k != "single"}
        return JacobiForms(**fields, single=_single_form(fields["form"]))

    def at(self, arr: Array, b: IntArray) -> Array:
        """arr[b], or arr itself for a single body (an array (1,) broadcasts)."""
        return arr if arr.shape[0] == 1 else arr[b]

    def z(self, b: IntArray, u: Array) -> tuple[Array, Array, Array]:
        """(z, dz/du, int z du) at phases u of bodies b (the antiderivative up to a constant)."""
        u = np.asarray(u, dtype=float)
        at = self.at
        if self.single != MIXED:
            return _form_values(
                self.single, at(self.r1, b), at(self.D, b), at(self.Dt, b), at(self.m, b),
                at(self.inv2K, b), at(self.KmE2, b), u,
            )  # fmt: skip
        b, u = np.broadcast_arrays(b, u)
        form = self.form[b]
        z, dz, G = np.empty(u.shape), np.empty(u.shape), np.empty(u.shape)
        for f in np.unique(form):
            sel = form == f
            bs = b[sel]
            z[sel], dz[sel], G[sel] = _form_values(
                int(f), self.r1[bs], self.D[bs], self.Dt[bs], self.m[bs], self.inv2K[bs], self.KmE2[bs], u[sel]
            )
        return z, dz, G

    def derivatives(self, b: IntArray, z: Array, dz: Array) -> tuple[Array, Array, Array, Array, Array]:
        """d^k z / du^k for k = 2..6 from z, dz/du and the equation of motion
        d^2 z/ds^2 = P'(z) / 2 (u = omega s): z'' = P'(z) / (2 omega^2), then differentiated."""
        at = self.at
        a, bb, c, w = at(self.ca, b), at(self.cb, b), at(self.cc, b), at(self.w2inv, b)
        a6w = 6.0 * a * w
        p2w = a6w * z + 2.0 * bb * w  # P''(z) / (2 omega^2); the third derivative of P is 6 a
        z2 = ((3.0 * a * z + 2.0 * bb) * z + c) * w
        z3 = p2w * dz
        z4 = a6w * dz * dz + p2w * z2
        z5 = 3.0 * a6w * dz * z2 + p2w * z3
        z6 = a6w * (3.0 * z2 * z2 + 4.0 * dz * z3) + p2w * z4
        return z2, z3, z4, z5, z6

    def _G(self, b: IntArray, u: Array) -> Array:
        return self.z(b, u)[2]

    def t_of_u(self, b: IntArray, u: Array) -> Array:
        """t(u) = (I/2) int y ds (eq70) with t(u0) = 0."""
        return self.at(self.c_t, b) * (self._G(b, u) - self.at(self.G0, b))

    def state(self, b: IntArray, u: Array) -> tuple[Array, Array, Array]:
        """(y, dy/ds, t) at phases u."""
        z, dz, G = self.z(b, u)
        sg = self.at(self.sgn, b)
        return sg * z, (sg * self.at(self.omega, b)) * dz, self.at(self.c_t, b) * (G - self.at(self.G0, b))

    @property
    def period_t(self) -> Array:
        """Time period of the periodic bodies (t(u0 + 2K)), inf elsewhere."""
        b = np.arange(self.form.size)
        u1 = np.where(self.periodic, self.u0 + 2.0 * self.K, self.u0)
        return np.where(self.periodic, self.t_of_u(b, u1), np.inf)

    # -- where the motion may go --------------------------------------------------------
    def time_bounds(self) -> tuple[Array, Array]:
        """(t_lo, t_hi): the collapse times before and after t = 0 (or -/+ inf)."""
        if not (self.collapse_lo | self.collapse_hi).any():
            return np.full(self.form.size, -np.inf), np.full(self.form.size, np.inf)
        b = np.arange(self.form.size)
        with np.errstate(invalid="ignore"):
            t_lo = np.where(self.collapse_lo, self.t_of_u(b, np.where(self.collapse_lo, self.u_lo, 0.0)), -np.inf)
            t_hi = np.where(self.collapse_hi, self.t_of_u(b, np.where(self.collapse_hi, self.u_hi, 0.0)), np.inf)
        return t_lo, t_hi

    # -- inversion ----------------------------------------------------------------------
    def u_of_t(self, b: IntArray, t: Array, lo: Array, hi: Array, guess: Array, maxiter: int = 200) -> Array:
        """Phase u with t(u) = t, lo < u < hi (t(u) increases with u): Newton's method,
        with a bisection step whenever Newton would leave the current bracket."""
        u = np.clip(np.asarray(guess, dtype=float).copy(), lo, hi)
        lo, hi = np.asarray(lo, dtype=float).copy(), np.asarray(hi, dtype=float).copy()
        u = np.where(np.isfinite(u), u, np.where(np.isfinite(lo), lo + 1.0, np.where(np.isfinite(hi), hi - 1.0, 0.0)))
        active = np.ones(u.shape, bool)
        for _ in range(maxiter):
            ia = np.flatnonzero(active)
            if ia.size == 0:
                break
            ba, ua = b[ia], u[ia]
            z, _, G = self.z(ba, ua)
            sg, om = self.sgn[ba], self.omega[ba]
            f = self.I[ba] * sg / (2.0 * om) * (G - self.G0[ba]) - t[ia]
            fp = self.I[ba] * sg * z / (2.0 * om)
            lo_a = np.where(f < 0.0, ua, lo[ia])
            hi_a = np.where(f > 0.0, ua, hi[ia])
            with np.errstate(invalid="ignore", divide="ignore"):
                un = ua - f / fp
            bad = ~np.isfinite(un) | (un < lo_a) | (un > hi_a)
            span_ok = np.isfinite(lo_a) & np.isfinite(hi_a)
            widen = np.where(
                np.isfinite(lo_a), lo_a + 2.0 * (np.abs(ua - lo_a) + 1.0), hi_a - 2.0 * (np.abs(hi_a - ua) + 1.0)
            )
            un = np.where(bad, np.where(span_ok, 0.5 * (lo_a + hi_a), widen), un)
            un = np.where(np.isfinite(ua) & ~np.isfinite(un), ua, un)
            # Newton converges quadratically: a step below 1e-9 leaves an error far below eps
            done = ~bad & (np.abs(un - ua) <= 1e-9 * np.maximum(1.0, np.abs(ua))) | (f == 0.0)
            done |= span_ok & (hi_a - lo_a <= 4e-16 * np.maximum(1.0, np.abs(ua)))
            u[ia], lo[ia], hi[ia] = un, lo_a, hi_a
            active[ia[done]] = False
        return u


def _single_form(form: NDArray[np.int_]) -> int:
    """The form all bodies share, or MIXED (also for no body)."""
    present = set(form.tolist())
    return present.pop() if len(present) == 1 else MIXED


def _form_values(
    form: int, r1: Array, D: Array, Dt: Array, m: Array, inv2K: Array, KmE2: Array, u: Array
) -> tuple[Array, Array, Array]:
    """(z, dz/du, int z du) of one Jacobi form (see the module docstring).

    u - E(am u) is taken as 2 k (K - E) + (-1)^k (m/3) sn^3 R_D(cn^2, dn^2, 1) with
    u = 2 k K + r, |r| <= K (E(am r) = r - (m/3) sn^3 R_D for |r| <= K, Carlson): the
    Jacobi functions already at hand give it with one symmetric integral."""
    if form == REST or form == UNSUPPORTED:
        return r1 + 0.0 * u, 0.0 * u, r1 * u
    sn, cn, dn, _ = ellipj(u, m)
    k = np.rint(u * inv2K)
    with np.errstate(divide="ignore", invalid="ignore"):
        umE = k * KmE2 + ((1.0 - 2.0 * (k % 2.0)) * m) * (sn * sn * sn) * (elliprd(cn * cn, dn * dn, 1.0) / 3.0)
        if form == BOUNDED:
            return r1 + D * (sn * sn), (2.0 * D) * (sn * cn * dn), r1 * u + Dt * umE
        cd = cn * dn
        if form == ESCAPE:
            inv = 1.0 / sn
            return r1 + D * (inv * inv), (-2.0 * D) * cd * (inv * inv * inv), r1 * u + D * (umE - cd * inv)
        inv = 1.0 / (1.0 + cn)
        return (
            r1 + D * (1.0 - cn) * inv,
            (2.0 * D) * (sn * dn) * (inv * inv),
            r1 * u + D * (2.0 * umE - u + 2.0 * sn * dn * inv),
        )


# -- one body's constants (scalar: a few dozen float operations each) ------------------------

#: what :func:`_body` returns, in order (the flags and the form as floats)
_BODY_FIELDS = (
    "I", "sgn", "form", "r1", "D", "Dt", "m", "K", "omega", "u0", "u_lo", "u_hi",
    "collapse_lo", "collapse_hi", "periodic", "ca", "cb", "cc", "Ec", "y0", "dy0",
    "c_t", "inv2K", "KmE2", "w2inv", "G0",
)  # fmt: skip


def _body(I: float, C5sq: float, B1: float, B2: float, sigma1: float, y0: float, dy_ds0: float) -> tuple[float, ...]:
    """One body's Jacobi form (see the module docstring), as the fields of _BODY_FIELDS."""
    sgn = -1.0 if C5sq < 0.0 else 1.0
    # P(sgn z) as a cubic in z: a z^3 + b z^2 + c z + d with a = |C5^2|
    a, b, c, d = abs(C5sq), -B1, -B2 * sgn, sigma1
    a_s = a if a > 0.0 else 1.0
    z0, dz0 = sgn * y0, sgn * dy_ds0
    if dz0 == 0.0:  # the start is a turning point: that root is exactly z0
        (r_1, r_2, r_3), real3, (re, im) = _turning_roots(a_s, b, c, z0)
    else:
        (r_1, r_2, r_3), real3, (re, im) = cubic_roots(a_s, b, c, d)
    if real3:
        form = BOUNDED if z0 <= 0.5 * (r_2 + r_3) else ESCAPE
        D = r_2 - r_1 if form == BOUNDED else r_3 - r_1
        Dt = r_3 - r_1
        m = (r_2 - r_1) / Dt if Dt > 0.0 else math.nan
        omega = 0.5 * math.sqrt(a_s * Dt)
    else:
        form = ONE_ROOT
        D = Dt = math.hypot(r_1 - re, im)
        m = (D + re - r_1) / (2.0 * D) if D > 0.0 else math.nan
        omega = math.sqrt(a_s * D)
    r1 = r_1
    # an equilibrium: at rest on a double root
    dP = (3.0 * a_s * z0 + 2.0 * b) * z0 + c
    scale = (3.0 * a_s * abs(z0) + 2.0 * abs(b)) * abs(z0) + abs(c)
    if dz0 == 0.0 and abs(dP) <= 1e-12 * scale:
        form, r1, D, Dt = REST, z0, 0.0, 0.0
    elif a == 0.0 or not math.isfinite(m) or not (math.isfinite(omega) and omega > 0.0):
        form = UNSUPPORTED  # P of degree < 3, or a triple root (m undefined)
    m = min(1.0, max(0.0, m)) if math.isfinite(m) else 0.0
    omega = omega if math.isfinite(omega) and omega > 0.0 else 1.0
    D = D if math.isfinite(D) else 0.0
    Dt = Dt if math.isfinite(Dt) else 0.0
    K = float(ellipk(m)) if m < 1.0 else math.inf
    E = float(ellipe(m))
    inv2K, KmE2 = (0.5 / K, 2.0 * (K - E)) if math.isfinite(K) else (0.0, 0.0)
    u0 = _phase_of(form, r1, D, m, z0, dz0 / omega)
    u_lo, u_hi, c_lo, c_hi = _reachable(form, r1, D, m, K, u0, sgn)
    periodic = form == BOUNDED and m < 1.0 and not c_lo and not c_hi
    G0 = 0.0 if form == UNSUPPORTED else float(_form_values(form, r1, D, Dt, m, inv2K, KmE2, u0)[2])  # type: ignore[arg-type]
    return (
        I, sgn, form, r1, D, Dt, m, K, omega, u0, u_lo, u_hi, c_lo, c_hi, periodic,
        a, b, c, E, y0, dy_ds0, I * sgn / (2.0 * omega), inv2K, KmE2, 0.5 / (omega * omega), G0,
    )  # fmt: skip


def ellipkinc(phi: float, m: float) -> float:
    """F(phi | m) through Carlson's R_F, for any real phi (F(phi + k pi) = F(phi) + 2 k K).

    scipy.special.ellipkinc / ellipeinc return wrong values at isolated points (e.g.
    phi = 0.6298331994776907, m = 0.29576192280816754 gives 0.8557 instead of 0.6418);
    the symmetric integrals do not. (E(am u) is formed in _form_values from sn, cn, dn.)"""
    k = round(phi / math.pi) if m < 1.0 else 0
    r = phi - k * math.pi
    s, c = math.sin(r), math.cos(r)
    inc = s * float(elliprf(c * c, 1.0 - m * s * s, 1.0))
    return inc + (2.0 * k * float(elliprf(0.0, 1.0 - m, 1.0)) if k else 0.0)


def _turning_roots(
    a: float, b: float, c: float, z0: float
) -> tuple[tuple[float, float, float], bool, tuple[float, float]]:
    """Roots as cubic_roots returns them when z0 is one (a start with p_lambda = 0): z0
    exactly and the other two from the deflated quadratic, so that the turning point is exact."""
    q1 = b + a * z0
    q0 = c + q1 * z0
    disc = q1 * q1 - 4.0 * a * q0
    if disc < 0.0:
        return (z0, math.nan, math.nan), False, (-q1 / (2.0 * a), math.sqrt(-disc) / (2.0 * a))
    qq = -0.5 * (q1 + math.copysign(math.sqrt(disc), q1))
    r_a = qq / a
    r_b = q0 / qq if qq != 0.0 else r_a
    r = sorted((z0, r_a, r_b))
    return (r[0], r[1], r[2]), True, (math.nan, math.nan)


def _phase_of(form: int, r1: float, D: float, m: float, z0: float, dz0: float) -> float:
    """Phase u0 of the state (z0, dz/du = dz0) in its Jacobi form (0 for the others). The
    small one of sn, cn is taken from the velocity, so that starts near a turning point
    are accurate."""
    if form not in (BOUNDED, ESCAPE, ONE_ROOT) or not D > 0.0:
        return 0.0
    v = abs(dz0)
    if form == BOUNDED:  # sn^2 = (z0 - r1) / D, dz/du = 2 D sn cn dn; u0 in [0, 2K]
        s2 = min(1.0, max(0.0, (z0 - r1) / D))
        sn, cn, dn = math.sqrt(s2), math.sqrt(1.0 - s2), math.sqrt(1.0 - m * s2)
        if v > 0.0 and s2 < 0.5 and cn * dn > 0.0:
            sn = min(v / (2.0 * D * cn * dn), 1.0)
        elif v > 0.0 and s2 >= 0.5 and sn * dn > 0.0:
            cn = min(v / (2.0 * D * sn * dn), 1.0)
        u0 = ellipkinc(math.atan2(sn, -cn if dz0 < 0.0 else cn), m)
    elif form == ESCAPE:  # sn^2 = D / (z0 - r1), dz/du = -2 D cn dn / sn^3; u0 in (0, 2K)
        s2 = min(1.0, max(0.0, D / (z0 - r1))) if z0 > r1 else 1.0
        sn, cn, dn = math.sqrt(s2), math.sqrt(1.0 - s2), math.sqrt(1.0 - m * s2)
        if v > 0.0 and 1.0 - s2 < 0.5 and dn > 0.0:
            cn = min(v * sn**3 / (2.0 * D * dn), 1.0)
        u0 = ellipkinc(math.atan2(sn, -cn if dz0 > 0.0 else cn), m)
    else:  # one root: cn = (A - d) / (A + d), dz/du = 2 A sn dn / (1 + cn)^2; u0 in (-2K, 2K)
        dd = max(z0 - r1, 0.0)
        cn = (D - dd) / (D + dd)
        sn = 2.0 * math.sqrt(D * dd) / (D + dd)
        dn = math.sqrt(max(1.0 - m * sn * sn, 0.0))
        if v > 0.0 and sn < 0.7 and cn > 0.0 and dn > 0.0:
            sn = min(v * (1.0 + cn) ** 2 / (2.0 * D * dn), 1.0)
        u0 = (-1.0 if dz0 < 0.0 else 1.0) * ellipkinc(math.atan2(sn, cn), m)
    return u0 if math.isfinite(u0) else 0.0


def _reachable(
    form: int, r1: float, D: float, m: float, K: float, u0: float, sgn: float
) -> tuple[float, float, bool, bool]:
    """Phase bounds (u_lo, u_hi) around u0 and whether each is a collapse (y = 1)."""
    if form == REST:
        return -math.inf, math.inf, False, False
    Kf = K if math.isfinite(K) else 0.0
    cands: list[float] = []
    dd = sgn - r1
    if form == BOUNDED and D > 0.0 and 0.0 <= dd / D <= 1.0:  # sn^2 u* = (sgn - r1) / D
        ub = ellipkinc(math.asin(math.sqrt(dd / D)), m)
        cands += [ub, -ub]
        if math.isfinite(K):
            cands += [2 * Kf - ub, 2 * Kf + ub, -2 * Kf + ub, 4 * Kf - ub]
    elif form == ESCAPE and dd > 0.0 and D / dd <= 1.0:  # sn^2 u* = D / (sgn - r1)
        ue = ellipkinc(math.asin(math.sqrt(max(D / dd, 0.0))), m)
        cands += [ue, 2 * Kf - ue] if math.isfinite(K) else [ue]
    elif form == ONE_ROOT and dd > 0.0:  # cn u* = (A - d) / (A + d), d = sgn - r1
        uo = ellipkinc(math.atan2(2.0 * math.sqrt(abs(D * dd)), D - dd), m)
        cands += [uo, -uo]
    dom_lo = 0.0 if form == ESCAPE else (-2.0 * K if form == ONE_ROOT else -math.inf)
    dom_hi = 2.0 * K if form in (ESCAPE, ONE_ROOT) else math.inf
    below = max((x for x in cands if x < u0), default=-math.inf)
    above = min((x for x in cands if x > u0), default=math.inf)
    return max(below, dom_lo), min(above, dom_hi), below > dom_lo, above < dom_hi
