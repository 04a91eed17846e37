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
Everything is vectorised over bodies: arrays have shape (N,), point arrays carry a body index.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.special import ellipe, ellipj, ellipk, elliprd, elliprf

from .cubic import cubic_roots

__all__ = ["BOUNDED", "ESCAPE", "ONE_ROOT", "REST", "UNSUPPORTED", "JacobiForms"]

Array = NDArray[np.float64]
IntArray = NDArray[np.intp]

REST, BOUNDED, ESCAPE, ONE_ROOT, UNSUPPORTED = 0, 1, 2, 3, -1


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
    cubic: Array  # (N, 3): a, b, c of (dz/ds)^2 = a z^3 + b z^2 + c z + d
    Ec: Array  # complete E(m)

    # -- construction -----------------------------------------------------------------
    @classmethod
    def from_constants(
        cls,
        I: Array,
        C5sq: Array,
        B1: Array,
        B2: Array,
        sigma1: Array,
        y0: Array,
        dy_ds0: Array,
    ) -> JacobiForms:
        """From eq68's constants, y0 = cosh 2 lam0 and dy/ds at t = 0 (= sinh 2 lam0 p_lam0)."""
        I, C5sq, B1, B2, sigma1, y0, dy_ds0 = np.broadcast_arrays(
            *(np.atleast_1d(np.asarray(x, dtype=float)) for x in (I, C5sq, B1, B2, sigma1, y0, dy_ds0))
        )
        n = C5sq.shape[0]
        sgn = np.where(C5sq < 0.0, -1.0, 1.0)
        # P(sgn z) as a cubic in z: a z^3 + b z^2 + c z + d with a = |C5^2|
        a, b, c, d = np.abs(C5sq), -B1, -B2 * sgn, sigma1
        a_safe = np.where(a > 0.0, a, 1.0)
        z0 = sgn * y0
        dz0 = sgn * dy_ds0
        roots, real3, pair = cubic_roots(a_safe, b, c, d)
        roots, real3, pair = _snap_turning_root(a_safe, b, c, d, z0, dz0, roots, real3, pair)

        r_1, r_2, r_3 = roots[:, 0], roots[:, 1], roots[:, 2]
        form = np.full(n, UNSUPPORTED)
        bounded = real3 & (z0 <= 0.5 * (r_2 + r_3))
        escape = real3 & ~bounded
        form[bounded] = BOUNDED
        form[escape] = ESCAPE
        form[~real3] = ONE_ROOT
        A = np.hypot(r_1 - pair[:, 0], pair[:, 1])
        with np.errstate(invalid="ignore", divide="ignore"):
            r1 = r_1
            D = np.where(bounded, r_2 - r_1, np.where(escape, r_3 - r_1, A))
            Dt = np.where(bounded | escape, r_3 - r_1, A)
            m = np.where(real3, (r_2 - r_1) / (r_3 - r_1), (A + pair[:, 0] - r_1) / (2.0 * A))
            omega = np.where(real3, 0.5 * np.sqrt(a_safe * (r_3 - r_1)), np.sqrt(a_safe * A))
        # an equilibrium: at rest on a double root
        dP = (3.0 * a_safe * z0 + 2.0 * b) * z0 + c
        scale = (3.0 * a_safe * np.abs(z0) + 2.0 * np.abs(b)) * np.abs(z0) + np.abs(c)
        rest = (dz0 == 0.0) & (np.abs(dP) <= 1e-12 * scale)
        form[rest] = REST
        # no Jacobi form: P of degree < 3, or a triple root (m undefined)
        bad = (a == 0.0) | ~np.isfinite(m) | ~np.isfinite(omega) | (omega <= 0.0)
        form[bad & ~rest] = UNSUPPORTED
        m = np.where(np.isfinite(m), np.clip(m, 0.0, 1.0), 0.0)
        omega = np.where(np.isfinite(omega) & (omega > 0.0), omega, 1.0)
        r1 = np.where(rest, z0, r1)
        D = np.where(rest | ~np.isfinite(D), 0.0, D)
        Dt = np.where(rest | ~np.isfinite(Dt), 0.0, Dt)
        with np.errstate(divide="ignore"):
            K = np.where(m < 1.0, ellipk(m), np.inf)
        Ec = ellipe(m)

        u0 = _initial_phase(form, r1, D, m, z0, dz0 / omega)
        fo = cls(
            I=I, sgn=sgn, form=form, r1=r1, D=D, Dt=Dt, m=m, K=K, omega=omega, u0=u0, G0=np.zeros(n),
            u_lo=np.full(n, -np.inf), u_hi=np.full(n, np.inf),
            collapse_lo=np.zeros(n, bool), collapse_hi=np.zeros(n, bool), periodic=np.zeros(n, bool),
            cubic=np.stack([a, b, c], axis=1), Ec=Ec,
        )  # fmt: skip
        idx = np.arange(n)
        G0 = np.where(form == UNSUPPORTED, 0.0, fo._G(idx, u0))
        lo, hi, c_lo, c_hi = fo._reachable()
        periodic = (form == BOUNDED) & (m < 1.0) & ~c_lo & ~c_hi
        return cls(
            I=I, sgn=sgn, form=form, r1=r1, D=D, Dt=Dt, m=m, K=K, omega=omega, u0=u0, G0=G0,
            u_lo=lo, u_hi=hi, collapse_lo=c_lo, collapse_hi=c_hi, periodic=periodic, cubic=fo.cubic, Ec=Ec,
        )  # fmt: skip

    # -- the closed forms ---------------------------------------------------------------
    def z(self, b: IntArray, u: Array) -> tuple[Array, Array, Array]:
        """(z, dz/du, int z du) at phases u of bodies b (the antiderivative up to a constant)."""
        b = np.asarray(b)
        u = np.asarray(u, dtype=float)
        form = self.form[b]
        present = np.unique(form)
        if present.size == 1:
            return _form_values(int(present[0]), self.r1[b], self.D[b], self.Dt[b], self.m[b], self.K[b], self.Ec[b], u)
        z, dz, G = np.empty(u.shape), np.empty(u.shape), np.empty(u.shape)
        for f in present:
            sel = form == f
            bs = b[sel]
            z[sel], dz[sel], G[sel] = _form_values(
                int(f), self.r1[bs], self.D[bs], self.Dt[bs], self.m[bs], self.K[bs], self.Ec[bs], u[sel]
            )
        return z, dz, G

    def curvature(self, b: IntArray, z: Array, dz: Array) -> tuple[Array, Array]:
        """(d^2 z/du^2, d^3 z/du^3) from the equation of motion: d^2 z/ds^2 = P'(z) / 2."""
        a, bb, c = self.cubic[b, 0], self.cubic[b, 1], self.cubic[b, 2]
        w2 = 2.0 * self.omega[b] ** 2
        return ((3.0 * a * z + 2.0 * bb) * z + c) / w2, (6.0 * a * z + 2.0 * bb) * dz / w2

    def _G(self, b: IntArray, u: Array) -> Array:
        return self.z(b, u)[2]

    def t_of_u(self, b: IntArray, u: Array) -> Array:
        """t(u) = (I/2) int y ds (eq70) with t(u0) = 0."""
        return self.I[b] * self.sgn[b] / (2.0 * self.omega[b]) * (self._G(b, u) - self.G0[b])

    def state(self, b: IntArray, u: Array) -> tuple[Array, Array, Array]:
        """(y, dy/ds, t) at phases u."""
        z, dz, G = self.z(b, u)
        sg, om = self.sgn[b], self.omega[b]
        return sg * z, sg * om * dz, self.I[b] * sg / (2.0 * om) * (G - self.G0[b])

    @property
    def period_t(self) -> Array:
        """Time period of the periodic bodies (t(u0 + 2K)), inf elsewhere."""
        b = np.arange(self.form.size)
        u1 = np.where(self.periodic, self.u0 + 2.0 * self.K, self.u0)
        return np.where(self.periodic, self.t_of_u(b, u1), np.inf)

    # -- where the motion may go --------------------------------------------------------
    def _reachable(self) -> tuple[Array, Array, NDArray[np.bool_], NDArray[np.bool_]]:
        """Phase bounds (u_lo, u_hi) around u0 and whether each is a collapse (y = 1)."""
        form, r1, D, m, K, u0, sgn = self.form, self.r1, self.D, self.m, self.K, self.u0, self.sgn
        n = form.size
        Kf = np.where(np.isfinite(K), K, 0.0)
        cands = np.full((n, 6), np.nan)
        with np.errstate(invalid="ignore", divide="ignore"):
            # bounded: sn^2 u* = (sgn - r1) / D
            w = (sgn - r1) / D
            okb = (form == BOUNDED) & (w >= 0.0) & (w <= 1.0)
            if okb.any():
                ub = ellipkinc(np.arcsin(np.sqrt(np.clip(w, 0.0, 1.0))), m)
                for j, val in enumerate((ub, -ub, 2 * Kf - ub, 2 * Kf + ub, -2 * Kf + ub, 4 * Kf - ub)):
                    cands[:, j] = np.where(okb & (np.isfinite(K) | (j < 2)), val, cands[:, j])
            # escape: sn^2 u* = D / (sgn - r1)
            w = D / (sgn - r1)
            oke = (form == ESCAPE) & (sgn - r1 > 0.0) & (w <= 1.0)
            if oke.any():
                ue = ellipkinc(np.arcsin(np.sqrt(np.clip(w, 0.0, 1.0))), m)
                cands[:, 0] = np.where(oke, ue, cands[:, 0])
                cands[:, 1] = np.where(oke & np.isfinite(K), 2 * Kf - ue, cands[:, 1])
            # one root: cn u* = (A - d) / (A + d), d = sgn - r1
            dd = sgn - r1
            oko = (form == ONE_ROOT) & (dd > 0.0)
            if oko.any():
                uo = ellipkinc(np.arctan2(2.0 * np.sqrt(np.abs(D * dd)), D - dd), m)
                cands[:, 0] = np.where(oko, uo, cands[:, 0])
                cands[:, 1] = np.where(oko, -uo, cands[:, 1])
        dom_lo = np.where(form == ESCAPE, 0.0, np.where(form == ONE_ROOT, -2.0 * K, -np.inf))
        dom_hi = np.where((form == ESCAPE) | (form == ONE_ROOT), 2.0 * K, np.inf)
        below = np.where(cands < u0[:, None], cands, -np.inf).max(axis=1, initial=-np.inf)
        above = np.where(cands > u0[:, None], cands, np.inf).min(axis=1, initial=np.inf)
        c_lo, c_hi = below > dom_lo, above < dom_hi
        lo, hi = np.maximum(below, dom_lo), np.minimum(above, dom_hi)
        rest = form == REST
        return np.where(rest, -np.inf, lo), np.where(rest, np.inf, hi), c_lo & ~rest, c_hi & ~rest

    def time_bounds(self) -> tuple[Array, Array]:
        """(t_lo, t_hi): the collapse times before and after t = 0 (or -/+ inf)."""
        if not np.any(self.collapse_lo | self.collapse_hi):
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


def ellipkinc(phi: Array, m: Array) -> Array:
    """F(phi | m) through Carlson's R_F, for any real phi (F(phi + k pi) = F(phi) + 2 k K).

    scipy.special.ellipkinc / ellipeinc return wrong values at isolated points (e.g.
    phi = 0.6298331994776907, m = 0.29576192280816754 gives 0.8557 instead of 0.6418);
    the symmetric integrals do not. (E(am u) is formed in _form_values from sn, cn, dn.)"""
    phi, m = np.broadcast_arrays(np.asarray(phi, dtype=float), np.asarray(m, dtype=float))
    k = np.where(m < 1.0, np.round(phi / np.pi), 0.0)
    r = phi - k * np.pi
    s, c = np.sin(r), np.cos(r)
    with np.errstate(divide="ignore", invalid="ignore"):
        inc = s * elliprf(c * c, 1.0 - m * s * s, 1.0)
        full = np.where(k != 0.0, 2.0 * k * elliprf(0.0, 1.0 - m, 1.0), 0.0)
    return inc + full


def _form_values(
    form: int, r1: Array, D: Array, Dt: Array, m: Array, K: Array, Ec: Array, u: Array
) -> tuple[Array, Array, Array]:
    """(z, dz/du, int z du) of one Jacobi form (see the module docstring).

    u - E(am u) is taken as 2 k (K - E) + (-1)^k (m/3) sn^3 R_D(cn^2, dn^2, 1) with
    u = 2 k K + r, |r| <= K (E(am r) = r - (m/3) sn^3 R_D for |r| <= K, Carlson): the
    Jacobi functions already at hand give it with one symmetric integral."""
    if form == REST or form == UNSUPPORTED:
        return r1 + 0.0 * u, 0.0 * u, r1 * u
    sn, cn, dn, _ = ellipj(u, m)
    with np.errstate(divide="ignore", invalid="ignore"):
        k = np.where(np.isfinite(K), np.round(u / (2.0 * K)), 0.0)
        sgn_k = 1.0 - 2.0 * (np.abs(k) % 2.0)
        umE = np.where(k != 0.0, 2.0 * k * (K - Ec), 0.0) + sgn_k * (m / 3.0) * sn**3 * elliprd(cn * cn, dn * dn, 1.0)
        if form == BOUNDED:
            return r1 + D * sn * sn, 2.0 * D * sn * cn * dn, r1 * u + Dt * umE
        if form == ESCAPE:
            return r1 + D / (sn * sn), -2.0 * D * cn * dn / sn**3, r1 * u + D * (umE - cn * dn / sn)
        opc = 1.0 + cn
        return r1 + D * (1.0 - cn) / opc, 2.0 * D * sn * dn / opc**2, r1 * u + D * (2.0 * umE - u + 2.0 * sn * dn / opc)


def _snap_turning_root(
    a: Array, b: Array, c: Array, d: Array, z0: Array, dz0: Array, roots: Array, real3: NDArray[np.bool_], pair: Array
) -> tuple[Array, NDArray[np.bool_], Array]:
    """A start with p_lambda = 0 sits exactly on a root: put that root at z0 and take the
    other two from the deflated quadratic, so the turning point is exact."""
    snap = dz0 == 0.0
    if not snap.any():
        return roots, real3, pair
    roots, real3, pair = roots.copy(), real3.copy(), pair.copy()
    q1 = b + a * z0
    q0 = c + q1 * z0
    disc = q1 * q1 - 4.0 * a * q0
    for i in np.flatnonzero(snap):
        if disc[i] >= 0.0:
            sq = np.sqrt(disc[i])
            qq = -0.5 * (q1[i] + np.copysign(sq, q1[i]))
            r_a = qq / a[i]
            r_b = q0[i] / qq if qq != 0.0 else r_a
            roots[i] = np.sort([z0[i], r_a, r_b])
            real3[i] = True
            pair[i] = np.nan
        else:
            roots[i] = [z0[i], np.nan, np.nan]
            real3[i] = False
            pair[i] = [-q1[i] / (2.0 * a[i]), np.sqrt(-disc[i]) / (2.0 * a[i])]
    return roots, real3, pair


def _initial_phase(form: NDArray[np.int_], r1: Array, D: Array, m: Array, z0: Array, dz0: Array) -> Array:
    """Phase u0 of each body (see :func:`_phase_of`), computed per present form."""
    u0 = np.zeros(form.shape)
    for f in np.unique(form):
        sel = form == f
        if f in (BOUNDED, ESCAPE, ONE_ROOT):
            u0[sel] = _phase_of(int(f), r1[sel], D[sel], m[sel], z0[sel], dz0[sel])
    return np.where(np.isfinite(u0), u0, 0.0)


def _phase_of(form: int, r1: Array, D: Array, m: Array, z0: Array, dz0: Array) -> Array:
    """Phase u0 of the state (z0, dz/du = dz0) in its Jacobi form. The small one of sn, cn
    is taken from the velocity, so that starts near a turning point are accurate."""
    with np.errstate(invalid="ignore", divide="ignore"):
        sgn_v = np.sign(dz0)
        if form == BOUNDED:  # sn^2 = (z0 - r1) / D, dz/du = 2 D sn cn dn; u0 in [0, 2K]
            s2 = np.clip((z0 - r1) / D, 0.0, 1.0)
            sn, cn = np.sqrt(s2), np.sqrt(1.0 - s2)
            dn = np.sqrt(1.0 - m * s2)
            sn_v = np.abs(dz0) / (2.0 * D * cn * dn)
            cn_v = np.abs(dz0) / (2.0 * D * sn * dn)
            sn_b = np.where((s2 < 0.5) & (dz0 != 0.0) & np.isfinite(sn_v), np.minimum(sn_v, 1.0), sn)
            cn_b = np.where((s2 >= 0.5) & (dz0 != 0.0) & np.isfinite(cn_v), np.minimum(cn_v, 1.0), cn)
            return ellipkinc(np.arctan2(sn_b, np.where(sgn_v < 0, -cn_b, cn_b)), m)
        if form == ESCAPE:  # sn^2 = D / (z0 - r1), dz/du = -2 D cn dn / sn^3; u0 in (0, 2K)
            s2 = np.clip(D / (z0 - r1), 0.0, 1.0)
            sn, cn = np.sqrt(s2), np.sqrt(1.0 - s2)
            dn = np.sqrt(1.0 - m * s2)
            cn_v = np.abs(dz0) * sn**3 / (2.0 * D * dn)
            cn_e = np.where((1.0 - s2 < 0.5) & (dz0 != 0.0) & np.isfinite(cn_v), np.minimum(cn_v, 1.0), cn)
            return ellipkinc(np.arctan2(sn, np.where(sgn_v > 0, -cn_e, cn_e)), m)
        # one root: cn = (A - d) / (A + d), dz/du = 2 A sn dn / (1 + cn)^2; u0 in (-2K, 2K)
        dd = np.maximum(z0 - r1, 0.0)
        cn = (D - dd) / (D + dd)
        sn = 2.0 * np.sqrt(D * dd) / (D + dd)
        dn = np.sqrt(1.0 - m * sn * sn)
        sn_v = np.abs(dz0) * (1.0 + cn) ** 2 / (2.0 * D * dn)
        sn_o = np.where((sn < 0.7) & (cn > 0) & (dz0 != 0.0) & np.isfinite(sn_v), np.minimum(sn_v, 1.0), sn)
        return np.where(sgn_v < 0, -1.0, 1.0) * ellipkinc(np.arctan2(sn_o, cn), m)
