"""The exact internal motion of N bodies at once: lambda, p_lambda, alpha_int, beta.

lambda(t) comes from the Jacobi forms of :mod:`physics.jacobi` (y = cosh 2 lambda in sn, cn,
dn of the phase u, t(u) through E(am u)), inverted for t by Halley steps (t' = I y / 2 omega,
t'' from dy/du). beta and the
internal part of alpha are the integrals of eq72 / eq73 along it,

    d alpha_int / dt = (y p_alpha + p_beta) / (I (y^2 - 1)),
    d beta / dt      = (p_alpha + y p_beta) / (I (y^2 - 1))          (eq48, eq49),

taken as the exact antiderivatives of their Chebyshev interpolants on short pieces.

Evaluation: the time span is cut into pieces (equal steps of the phase u, graded towards a
pole of y or a collapse, halved where a piece's Chebyshev tail exceeds ``TAIL``); on each
piece the exact values at Lobatto nodes in t give Chebyshev series, so a sample costs one
series evaluation, and the number of pieces grows only logarithmically with the horizon.
A periodic (bounded) motion is tabulated over one period and continued with its
quasi-periodicity (the angles gain a fixed increment per period).
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import pairwise

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .chebyshev import antiderivative_matrix, basis, coefficient_matrix, lobatto
from .jacobi import UNSUPPORTED, JacobiForms

__all__ = ["DEGREE", "TAIL", "ExactInternal"]

Array = NDArray[np.float64]

#: degree of the Chebyshev series on each piece
DEGREE = 20
#: a piece is halved until its last two coefficients are below TAIL times the series' size
TAIL = 1e-14
#: refinement stops with an error beyond this many pieces
MAX_PIECES = 20000
#: ... or below NOISE when halving stops helping (rounding noise of the node values)
NOISE = 1e-10
#: longest piece in the phase u (the sn, cn, dn poles lie >= pi/2 away from the real axis)
MAX_PHASE_STEP = 0.6
#: ratio of successive distances to a pole or collapse phase in the graded pieces
GRADING = 0.6


@dataclass(frozen=True)
class ExactInternal:
    """Chebyshev pieces of the exact internal motion of N bodies on a time window."""

    forms: JacobiForms
    p_alpha: Array
    p_beta: Array
    t_start: Array  # (N,) start of the tabulated window (0 for periodic bodies)
    t_stop: Array  # (N,) its end (one period for periodic bodies)
    piece_body: NDArray[np.intp]  # (P,)
    piece_ta: Array  # (P,) start time of each piece
    piece_tb: Array  # (P,) its end time
    coef: Array  # (P, DEGREE + 2, 4): lambda, p_lambda, alpha_int, beta
    key: Array  # (P,) sorted search key body + fraction of the window
    first: NDArray[np.intp]  # (N,) first piece of each body
    count: NDArray[np.intp]  # (N,) number of pieces of each body
    increment: Array  # (N, 2) alpha_int, beta gained per period (periodic bodies)

    @classmethod
    def solve(
        cls,
        forms: JacobiForms,
        p_alpha: ArrayLike,
        p_beta: ArrayLike,
        t_min: ArrayLike,
        t_max: ArrayLike,
    ) -> ExactInternal:
        """Tabulate the bodies of ``forms`` so that any time in [t_min, t_max] (floats, or
        arrays (N,) of per-body windows) can be evaluated. Raises ValueError if a body has
        no Jacobi form or if its window reaches a collapse (see JacobiForms.time_bounds)."""
        n = forms.form.size
        if np.any(forms.form == UNSUPPORTED):
            raise ValueError("the internal motion has no Jacobi form (C5^2 = 0 or a triple root of P)")
        p_alpha = np.broadcast_to(np.asarray(p_alpha, dtype=float), (n,)).copy()
        p_beta = np.broadcast_to(np.asarray(p_beta, dtype=float), (n,)).copy()
        t_min = np.minimum(np.broadcast_to(np.asarray(t_min, dtype=float), (n,)), 0.0)
        t_max = np.maximum(np.broadcast_to(np.asarray(t_max, dtype=float), (n,)), 0.0)
        if np.any(forms.collapse_lo | forms.collapse_hi):
            t_lo, t_hi = forms.time_bounds()
            if np.any(t_min <= t_lo) or np.any(t_max >= t_hi):
                raise ValueError("the time window reaches a collapse of the body into lambda = 0")
        per = forms.periodic
        period = forms.period_t if per.any() else np.full(n, np.inf)
        step = np.minimum(MAX_PHASE_STEP, np.where(np.isfinite(forms.K), 2.0 * forms.K / 8.0, MAX_PHASE_STEP))
        pb_l, pua_l, pub_l = [], [], []
        # periodic bodies: equal phase steps over one period from u0
        if per.any():
            ip = np.flatnonzero(per)
            cnt = np.ceil(2.0 * forms.K[ip] / step[ip] - 1e-9).astype(np.intp)
            bb = np.repeat(ip, cnt)
            j = np.arange(bb.size) - np.repeat(np.cumsum(cnt) - cnt, cnt)
            h = (2.0 * forms.K[ip] / cnt)[np.searchsorted(ip, bb)]
            pb_l.append(bb)
            pua_l.append(forms.u0[bb] + h * j)
            pub_l.append(forms.u0[bb] + h * (j + 1))
        # the others: march from u0 until the window's end is passed
        for direction, t_end, sing in ((1.0, t_max, forms.u_hi), (-1.0, t_min, forms.u_lo)):
            todo = np.flatnonzero(~per & (t_end != 0.0))
            br_b, br_a, br_z = _march(forms, todo, direction, t_end, sing, step)
            pb_l.append(br_b)
            lo_u, hi_u = (br_a, br_z) if direction > 0 else (br_z, br_a)
            pua_l.append(lo_u)
            pub_l.append(hi_u)
        pb, pua, pub = np.concatenate(pb_l), np.concatenate(pua_l), np.concatenate(pub_l)
        done_b, done_t, done_c, done_u = [], [], [], []
        parent = np.full(pb.size, np.inf)  # tail ratio of the piece each one was split from
        for _ in range(60):
            y_e, dy_e, t_e = forms.state(np.concatenate([pb, pb]), np.concatenate([pua, pub]))
            k = pb.size
            t_pa, t_pb = t_e[:k], t_e[k:]
            ends = (y_e[:k], y_e[k:], dy_e[:k], dy_e[k:])
            coef, ratio = _pieces(forms, p_alpha, p_beta, pb, pua, pub, t_pa, t_pb, *ends)
            # accept a piece that meets TAIL, or that is nearly resolved and whose halving no
            # longer helps (the tail is then the rounding noise of the node values, e.g. next
            # to a collapse where y - 1 loses digits)
            ok = (ratio <= TAIL) | ((ratio <= NOISE) & (ratio >= 0.25 * parent))
            done_b.append(pb[ok])
            done_t.append(np.stack([t_pa[ok], t_pb[ok]], axis=1))
            done_c.append(coef[ok])
            done_u.append(pua[ok])
            bad = ~ok
            if not bad.any():
                break
            if 2 * int(bad.sum()) > MAX_PIECES:
                raise RuntimeError("the internal motion could not be tabulated to the tail tolerance")
            mid = 0.5 * (pua[bad] + pub[bad])
            parent = np.concatenate([ratio[bad], ratio[bad]])
            pb = np.concatenate([pb[bad], pb[bad]])
            pua, pub = np.concatenate([pua[bad], mid]), np.concatenate([mid, pub[bad]])
        else:
            raise RuntimeError("the internal motion could not be tabulated to the tail tolerance")
        piece_body = np.concatenate(done_b)
        piece_t = np.concatenate(done_t)
        coef = np.concatenate(done_c)
        order = np.lexsort((np.concatenate(done_u), piece_body))
        piece_body, piece_t, coef = piece_body[order], piece_t[order], coef[order]
        count = np.bincount(piece_body, minlength=n).astype(np.intp)
        first = (np.cumsum(count) - count).astype(np.intp)
        # angle offsets: cumulative sums along each body, zero at t = 0 (u0 is a break point)
        inc = coef[:, :, 2:].sum(axis=1)  # the antiderivative at x = +1: the piece's increment
        cum = np.cumsum(inc, axis=0) - inc
        cum -= cum[first][piece_body]
        last = first + count - 1
        at_zero = np.flatnonzero(piece_t[:, 0] == 0.0)
        zero_piece = np.full(n, -1, dtype=np.intp)
        zero_piece[piece_body[at_zero[::-1]]] = at_zero[::-1]
        cum_zero = np.where((zero_piece >= 0)[:, None], cum[np.maximum(zero_piece, 0)], (cum + inc)[last])
        total = (cum + inc)[last]
        cum -= cum_zero[piece_body]
        coef = coef.copy()
        coef[:, 0, 2:] += cum
        total = np.where(per[:, None], total, 0.0)
        t_start = np.where(per, 0.0, t_min)
        t_stop = np.where(per, period, t_max)
        span = np.maximum(t_stop - t_start, 1e-300)
        key = piece_body + 0.5 * (piece_t[:, 0] - t_start[piece_body]) / span[piece_body]
        return cls(
            forms=forms, p_alpha=p_alpha, p_beta=p_beta, t_start=t_start, t_stop=t_stop,
            piece_body=piece_body, piece_ta=piece_t[:, 0].copy(), piece_tb=piece_t[:, 1].copy(), coef=coef,
            key=key, first=first, count=count, increment=total,
        )  # fmt: skip

    @property
    def n_pieces(self) -> int:
        return int(self.piece_body.size)

    def evaluate(self, times: ArrayLike, bodies: ArrayLike | None = None) -> tuple[Array, Array, Array, Array]:
        """(lambda, p_lambda, alpha_int, beta) at ``times``.

        times (T,) for all bodies -> arrays (N, T); or, with ``bodies`` of the same shape as
        times, one sample per (body, time) pair -> arrays of that shape.
        """
        t = np.asarray(times, dtype=float)
        n = self.first.size
        if bodies is None:  # every body at every time: per-body constants broadcast as (N, 1)
            shape: tuple[int, ...] = (n, t.size)
            b: NDArray[np.intp] | None = None
            tt = np.broadcast_to(t, shape)

            def per_sample(arr: Array) -> Array:
                return arr[:, None]
        else:
            b = np.asarray(bodies, dtype=np.intp).ravel()
            tt = t.ravel()
            shape = t.shape

            def per_sample(arr: Array) -> Array:
                return arr[b]

        periodic = self.forms.periodic
        if periodic.any():
            period = per_sample(np.where(periodic, self.t_stop, 1.0))
            wraps = np.where(per_sample(periodic), np.floor(tt / period), 0.0)
            tr = tt - wraps * period
        else:
            wraps, tr = None, tt
        start = per_sample(self.t_start)
        span = per_sample(np.maximum(self.t_stop - self.t_start, 1e-300))
        body = np.arange(n, dtype=float)[:, None] if b is None else b
        frac = np.minimum(np.maximum((tr - start) / span, 0.0), 1.0)
        p = np.searchsorted(self.key, (body + 0.5 * frac).ravel(), side="right") - 1
        first = per_sample(self.first)
        p = np.minimum(np.maximum(p.reshape(frac.shape), first), first + per_sample(self.count) - 1).ravel()
        ta, tb = self.piece_ta[p], self.piece_tb[p]
        tr = tr.ravel()
        x = (2.0 * tr - (ta + tb)) / (tb - ta)
        B = basis(x, DEGREE + 2)
        runs = np.flatnonzero(p[1:] != p[:-1]) + 1
        if runs.size < 64:  # few runs of equal pieces (e.g. one body, sorted times): small matmuls
            vals = np.empty((4, p.size))
            edges = [0, *runs.tolist(), p.size]
            for lo, hi in pairwise(edges):
                vals[:, lo:hi] = self.coef[p[lo]].T @ B[:, lo:hi]
        else:
            vals = (B.T[:, None, :] @ self.coef[p])[:, 0, :].T
        if wraps is not None:
            vals[2] += (wraps * per_sample(self.increment[:, 0])).ravel()
            vals[3] += (wraps * per_sample(self.increment[:, 1])).ravel()
        return tuple(vals[i].reshape(shape) for i in range(4))  # type: ignore[return-value]


def _march(
    forms: JacobiForms, bodies: NDArray[np.intp], direction: float, t_end: Array, sing: Array, step: Array
) -> tuple[NDArray[np.intp], Array, Array]:
    """Pieces (body, u_from, u_to) from u0 in ``direction`` until t passes t_end: steps of
    ``step`` in the phase, then, within a step of a singular phase (a pole of y or a
    collapse), distances to it shrinking by GRADING, so that each piece spans a bounded
    ratio of distances to the singularity (and of times, near a pole)."""
    out_b: list[NDArray[np.intp]] = [np.empty(0, np.intp)]
    out_a: list[Array] = [np.empty(0)]
    out_z: list[Array] = [np.empty(0)]
    start = forms.u0[bodies].copy()
    n_chunk = 48
    for _ in range(400):
        if not bodies.size:
            break
        j = np.arange(1, n_chunk + 1)[None, :]
        s_b = sing[bodies][:, None]
        u_s = start[:, None]
        dist = np.abs(s_b - u_s)  # inf when there is no singular phase on that side
        n_uni = np.where(np.isfinite(dist), np.floor(dist / step[bodies][:, None] - 1.0), n_chunk + 1)
        n_uni = np.maximum(n_uni, 0.0)
        uni = u_s + direction * step[bodies][:, None] * j
        w_last = np.where(np.isfinite(dist), dist - step[bodies][:, None] * n_uni, 1.0)
        geo = s_b - direction * w_last * GRADING ** (j - n_uni)
        cand = np.where(j <= n_uni, uni, geo)
        bb = np.repeat(bodies, n_chunk).reshape(cand.shape)
        t_c = forms.t_of_u(bb.ravel(), cand.ravel()).reshape(cand.shape)
        passed = direction * t_c >= direction * t_end[bodies][:, None]
        hit = passed.any(axis=1)
        last = np.where(hit, passed.argmax(axis=1), n_chunk - 1)
        prev = np.concatenate([u_s, cand[:, :-1]], axis=1)
        keep = j - 1 <= last[:, None]
        out_b.append(bb[keep])
        out_a.append(prev[keep])
        out_z.append(cand[keep])
        if not np.all(np.isfinite(t_c[~hit])):
            raise ValueError("the internal motion's time t(u) is not finite inside the window")
        start = cand[np.arange(bodies.size), last][~hit]
        bodies = bodies[~hit]
    else:
        raise ValueError("the time window is too long for the internal motion's phase (over 19,000 pieces)")
    return np.concatenate(out_b), np.concatenate(out_a), np.concatenate(out_z)


def _newton_nodes(
    forms: JacobiForms, b: NDArray[np.intp], t: Array, lo: Array, hi: Array, u: Array
) -> tuple[Array, Array, Array]:
    """u with t(u) = t from a close guess, and (z, dz/du) there: Halley steps (t' = c z,
    t'' = c dz/du are known) kept inside [lo, hi]; points not converged after a few steps
    go to the safeguarded :meth:`JacobiForms.u_of_t`."""
    c = forms.I[b] * forms.sgn[b] / (2.0 * forms.omega[b])
    G0 = forms.G0[b]
    tol = 1e-5 * np.maximum(1.0, np.abs(u))
    for _ in range(6):
        z, dz, G = forms.z(b, u)
        f = c * (G - G0) - t
        fp, fpp = c * z, c * dz
        step = f / fp
        step = step / (1.0 - 0.5 * step * fpp / fp)
        if np.all(np.abs(step) <= tol):
            # Halley converges cubically: after a step below 1e-5 the error is ~1e-15 or
            # less; z and dz/du at the new point follow from here by Taylor's formula with
            # the derivatives the equation of motion gives (errors ~step^4, step^3)
            d = -step
            z2, z3 = forms.curvature(b, z, dz)
            return (
                np.clip(u + d, lo, hi),
                z + d * (dz + 0.5 * d * (z2 + d * z3 / 3.0)),
                dz + d * (z2 + 0.5 * d * z3),
            )
        u = np.clip(u - step, lo, hi)
    slow = ~(np.abs(step) <= tol)
    u[slow] = forms.u_of_t(b[slow], t[slow], lo[slow], hi[slow], u[slow])
    z, dz, _ = forms.z(b, u)
    return u, z, dz


def _pieces(
    forms: JacobiForms,
    p_alpha: Array,
    p_beta: Array,
    b: NDArray[np.intp],
    u_a: Array,
    u_b: Array,
    t_a: Array,
    t_b: Array,
    ya: Array,
    yb: Array,
    dya: Array,
    dyb: Array,
) -> tuple[Array, Array]:
    """Chebyshev coefficients (P, DEGREE + 2, 4) of the pieces and their tail ratios (the
    last two coefficients against the series' size; for the angles, against the angle)."""
    d = DEGREE
    xs = lobatto(d)
    P = b.size
    tn = 0.5 * (t_a + t_b)[:, None] + 0.5 * (t_b - t_a)[:, None] * xs[None, :]
    bn = np.repeat(b, d + 1).reshape(P, d + 1)
    # cubic Hermite guess of u(t) from the ends (du/dt = 2 omega / (I y)), then Newton
    k = 2.0 * forms.omega[b] / forms.I[b]
    h = t_b - t_a
    s_ = (0.5 * (xs + 1.0))[None, :]
    h00, h10 = (1 + 2 * s_) * (1 - s_) ** 2, s_ * (1 - s_) ** 2
    h01, h11 = s_ * s_ * (3 - 2 * s_), s_ * s_ * (s_ - 1)
    guess = h00 * u_a[:, None] + h10 * (h * k / ya)[:, None] + h01 * u_b[:, None] + h11 * (h * k / yb)[:, None]
    lo = np.minimum(u_a, u_b)[:, None] + 0.0 * s_
    hi = np.maximum(u_a, u_b)[:, None] + 0.0 * s_
    un = np.clip(guess, lo, hi)
    inner = np.s_[:, 1:-1]
    _u_in, z_in, dz_in = _newton_nodes(
        forms, bn[inner].ravel(), tn[inner].ravel(), lo[inner].ravel(), hi[inner].ravel(), un[inner].ravel()
    )
    sg, om = forms.sgn[b][:, None], forms.omega[b][:, None]
    y = np.empty((P, d + 1))
    dy_ds = np.empty((P, d + 1))
    y[inner] = sg * z_in.reshape(P, d - 1)
    dy_ds[inner] = sg * om * dz_in.reshape(P, d - 1)
    y[:, 0], y[:, -1] = ya, yb
    dy_ds[:, 0], dy_ds[:, -1] = dya, dyb
    y = np.maximum(y, 1.0)
    ym1 = y - 1.0
    lam = 0.5 * np.log1p(ym1 + np.sqrt(ym1 * (y + 1.0)))
    sh2 = np.sqrt(ym1 * (y + 1.0))
    with np.errstate(invalid="ignore", divide="ignore"):
        p_lam = np.where(sh2 > 0.0, dy_ds / sh2, 0.0)
        I = forms.I[b][:, None]
        pa, pb = p_alpha[b][:, None], p_beta[b][:, None]
        den = I * ym1 * (y + 1.0)
        a_rate = (y * pa + pb) / den
        b_rate = (pa + y * pb) / den
    vals = np.stack([lam, p_lam, a_rate, b_rate], axis=-1)  # (P, d + 1, 4)
    c = coefficient_matrix(d) @ vals  # (P, d + 1, 4), one batched matrix product
    finite = np.all(np.isfinite(c), axis=(1, 2))
    c = np.where(np.isfinite(c), c, 0.0)
    size = np.max(np.abs(c), axis=1)
    tail = np.abs(c[:, -1]) + np.abs(c[:, -2])
    half = 0.5 * (t_b - t_a)
    # angles: their error is the rate's tail times the half-length; compare with the angle scale
    ang_scale = np.maximum(size[:, 2:] * np.abs(half)[:, None], 1.0)
    ratio = np.maximum(
        np.max(tail[:, :2] / np.maximum(size[:, :2], 1e-300), axis=1),
        np.max(tail[:, 2:] * np.abs(half)[:, None] / ang_scale, axis=1),
    )
    ratio = np.where(finite, ratio, np.inf)
    out = np.zeros((P, d + 2, 4))
    out[:, : d + 1, :2] = c[:, :, :2]
    out[:, :, 2:] = (antiderivative_matrix(d) @ c[:, :, 2:]) * half[:, None, None]
    return out, ratio
