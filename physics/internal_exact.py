"""The exact internal motion of N bodies at once: lambda, p_lambda, alpha_int, beta.

lambda(t) comes from the Jacobi forms of :mod:`physics.jacobi` (y = cosh 2 lambda in sn, cn,
dn of the phase u, t(u) through E(am u)); beta and the internal part of alpha are the
integrals of eq72 / eq73 along it,

    d alpha_int / dt = (y p_alpha + p_beta) / (I (y^2 - 1)),
    d beta / dt      = (p_alpha + y p_beta) / (I (y^2 - 1))          (eq48, eq49),

taken as the exact antiderivatives of their Chebyshev interpolants on short pieces.

Tabulation: the time span is cut into pieces (equal steps of the phase u, graded towards a
pole of y or a collapse; the evaluation that finds where the window ends gives the exact
state at every break point). On each piece the closed form is needed at the Lobatto nodes
in t: a quintic Hermite guess of u(t) from the ends (u' = 2 omega / (I y), u'' from dy/ds)
lands within ~1e-3 of the piece's phase length, one exact evaluation there, a Halley step,
and a Newton step on the Taylor series whose derivatives the equation of motion gives
(d^2 z/du^2 = P'(z) / (2 omega^2) and its derivatives) finish it; the Taylor step also
resolves the phase beyond float precision, which matters next to a pole of y. A piece
whose Chebyshev tail exceeds ``TAIL`` is halved. A sample then costs one series
evaluation, and the number of pieces grows only logarithmically with the horizon. A
periodic (bounded) motion is tabulated over one period and continued with its
quasi-periodicity (the angles gain a fixed increment per period).

Speed: a call is a few hundred numpy operations on arrays of a few to a hundred elements,
so the code keeps their count low (per-body constants broadcast rather than gathered for
one body, array methods rather than numpy's function wrappers, one body's pieces as slices).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from itertools import pairwise
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .chebyshev import antiderivative_matrix, basis, coefficient_matrix, lobatto
from .jacobi import MIXED, UNSUPPORTED, JacobiForms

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
    coef: Array  # (P, 4, DEGREE + 2): lambda, p_lambda, alpha_int, beta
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
        if forms.single == UNSUPPORTED or (forms.single == MIXED and (forms.form == UNSUPPORTED).any()):
            raise ValueError("the internal motion has no Jacobi form (C5^2 = 0 or a triple root of P)")
        p_alpha, p_beta = _per_body(p_alpha, n), _per_body(p_beta, n)
        t_min = np.minimum(_per_body(t_min, n), 0.0)
        t_max = np.maximum(_per_body(t_max, n), 0.0)
        if (forms.collapse_lo | forms.collapse_hi).any():
            t_lo, t_hi = forms.time_bounds()
            if (t_min <= t_lo).any() or (t_max >= t_hi).any():
                raise ValueError("the time window reaches a collapse of the body into lambda = 0")
        per = forms.periodic
        any_per = bool(per.any())
        period = forms.period_t if any_per else np.full(n, np.inf)
        step = np.minimum(MAX_PHASE_STEP, 0.25 * forms.K)  # (MAX_PHASE_STEP where K is infinite)
        # pieces: (body, u_a, u_b) with the exact (y, dy/ds, t) at both ends
        parts: list[_Ends] = []
        if any_per:  # periodic bodies: equal phase steps over one period from u0
            ip = np.flatnonzero(per)
            cnt = np.ceil(2.0 * forms.K[ip] / step[ip] - 1e-9).astype(np.intp)
            bb = np.repeat(ip, cnt)
            j = np.arange(bb.size) - np.repeat(np.cumsum(cnt) - cnt, cnt)
            h = np.repeat(2.0 * forms.K[ip] / cnt, cnt)
            ua, ub = forms.u0[bb] + h * j, forms.u0[bb] + h * (j + 1)
            y, dy, t = forms.state(np.concatenate([bb, bb]), np.concatenate([ua, ub]))
            k = bb.size
            parts.append(_Ends(bb, ua, ub, y[:k], y[k:], dy[:k], dy[k:], t[:k], t[k:]))
        # the others: march from u0 until the window's end is passed (forward at least one
        # piece, so that a window [0, 0] has one too)
        if n == 1:  # (the masks below, for one body)
            marched = not per[0]
            todo_f = _ONE if marched and (t_max[0] != 0.0 or t_min[0] == 0.0) else _NONE
            todo_b = _ONE if marched and t_min[0] != 0.0 else _NONE
        else:
            todo_f = (~per & ((t_max != 0.0) | (t_min == 0.0))).nonzero()[0]
            todo_b = (~per & (t_min != 0.0)).nonzero()[0]
        for direction, t_end, sing, todo in ((1.0, t_max, forms.u_hi, todo_f), (-1.0, t_min, forms.u_lo, todo_b)):
            if todo.size:
                parts.append(_march(forms, todo, direction, t_end, sing, step))
        e = parts[0] if len(parts) == 1 else _Ends(*(np.concatenate(col) for col in zip(*parts, strict=True)))
        # Chebyshev series on each piece; halve the pieces whose tails are too large
        done: list[tuple[_Ends, Array]] = []
        parent: Array | None = None  # tail ratio of the piece each one was split from
        for _ in range(60):
            coef, ratio = _pieces(forms, p_alpha, p_beta, e)
            # accept a piece that meets TAIL, or that is nearly resolved and whose halving no
            # longer helps (the tail is then the rounding noise of the node values, e.g. next
            # to a collapse where y - 1 loses digits)
            ok = ratio <= TAIL
            if parent is not None:
                ok |= (ratio <= NOISE) & (ratio >= 0.25 * parent)
            if ok.all():
                done.append((e, coef))
                break
            done.append((e.take(ok), coef[:, ok]))
            bad = ~ok
            if 2 * int(bad.sum()) > MAX_PIECES:
                raise RuntimeError("the internal motion could not be tabulated to the tail tolerance")
            parent = np.concatenate([ratio[bad], ratio[bad]])
            e = _halve(forms, e.take(bad))
        else:
            raise RuntimeError("the internal motion could not be tabulated to the tail tolerance")
        if len(done) == 1:
            e, coef = done[0]
        else:
            e = _Ends(*(np.concatenate(col) for col in zip(*(d[0] for d in done), strict=True)))
            coef = np.concatenate([d[1] for d in done], axis=1)
        # order the pieces by body, then time
        t_start, t_stop = (np.where(per, 0.0, t_min), np.where(per, period, t_max)) if any_per else (t_min, t_max)
        span = np.maximum(t_stop - t_start, 1e-300)
        coef = coef.transpose(1, 0, 2)  # (P, 4, DEGREE + 2)
        body, ta, tb = e.b, e.ta, e.tb
        if not (n == 1 and (ta[1:] > ta[:-1]).all()):
            order = np.lexsort((ta, body))
            body, ta, tb, coef = body[order], ta[order], tb[order], coef[order]
        coef = np.ascontiguousarray(coef)
        # search key: body + half the piece's start as a fraction of the window; pieces that
        # start before the window count from its start, so each body's keys stay in [b, b + 1/2]
        key = body + 0.5 * np.maximum((ta - t_start[body]) / span[body], 0.0)
        count = np.bincount(body, minlength=n)
        first = count.cumsum() - count
        # angle offsets: each piece starts at the angle gained since t = 0, a break point:
        # the start of each body's first piece with t_a >= 0 (or the end of its last)
        gain = np.zeros((body.size + 1, 2))
        coef[:, 2:].sum(axis=2).cumsum(axis=0, out=gain[1:])  # a piece gains its series at x = +1
        at_zero = key.searchsorted(np.arange(n) - 0.5 * t_start / span)
        coef[:, 2:, 0] += gain[:-1] - gain[at_zero[body]]
        increment = np.zeros((n, 2))
        if any_per:
            increment[per] = (gain[first + count] - gain[first])[per]
        return cls(
            forms=forms, p_alpha=p_alpha, p_beta=p_beta, t_start=t_start, t_stop=t_stop,
            piece_body=body, piece_ta=ta, piece_tb=tb, coef=coef,
            key=key, first=first, count=count, increment=increment,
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
        periodic = self.forms.periodic
        if bodies is None and n == 1 and t.ndim == 1 and not periodic[0] and (t[1:] >= t[:-1]).all():
            return self._evaluate_sorted(t)
        p, tr, inc, shape = self._locate(t, bodies)
        ta, tb = self.piece_ta[p], self.piece_tb[p]
        B = basis((2.0 * tr - (ta + tb)) / (tb - ta), DEGREE + 2)
        runs = (p[1:] != p[:-1]).nonzero()[0] + 1
        if runs.size < 64:  # few runs of equal pieces (e.g. sorted times): small matmuls
            vals = np.empty((4, p.size))
            for lo, hi in pairwise([0, *runs.tolist(), p.size]):
                vals[:, lo:hi] = self.coef[p[lo]] @ B[:, lo:hi]
        else:
            vals = (self.coef[p] @ B.T[:, :, None])[:, :, 0].T
        if inc is not None:
            vals[2] += inc[0]
            vals[3] += inc[1]
        return tuple(vals[i].reshape(shape) for i in range(4))  # type: ignore[return-value]

    def _evaluate_sorted(self, t: Array) -> tuple[Array, Array, Array, Array]:
        """evaluate for one non-periodic body at increasing times: its pieces (sorted in
        time) cut the samples into runs, each mapped onto [-1, 1] and summed on its own."""
        ta, tb = self.piece_ta, self.piece_tb
        cuts = t.searchsorted(ta[1:])  # samples before ta[0] or after tb[-1] extrapolate
        edges = [0, *cuts.tolist(), t.size]
        counts = np.diff(edges)
        x = t * (2.0 / (tb - ta)).repeat(counts) - ((ta + tb) / (tb - ta)).repeat(counts)
        B = basis(x, DEGREE + 2)
        vals = np.empty((4, t.size))
        for k, (lo, hi) in enumerate(pairwise(edges)):
            if hi > lo:
                vals[:, lo:hi] = self.coef[k] @ B[:, lo:hi]
        return tuple(vals[i].reshape(1, t.size) for i in range(4))  # type: ignore[return-value]

    def _locate(
        self, t: Array, bodies: ArrayLike | None
    ) -> tuple[NDArray[np.intp], Array, tuple[Array, Array] | None, tuple[int, ...]]:
        """For evaluate: the piece of every sample, its time within the tabulated window,
        the angle increments of the periods wrapped (periodic bodies) and the output shape."""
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
        inc = None
        if periodic.any():
            period = per_sample(np.where(periodic, self.t_stop, 1.0))
            wraps = np.where(per_sample(periodic), np.floor(tt / period), 0.0)
            tr = tt - wraps * period
            inc = (
                (wraps * per_sample(self.increment[:, 0])).ravel(),
                (wraps * per_sample(self.increment[:, 1])).ravel(),
            )
        else:
            tr = tt
        start = per_sample(self.t_start)
        span = per_sample(np.maximum(self.t_stop - self.t_start, 1e-300))
        body = np.arange(n, dtype=float)[:, None] if b is None else b
        frac = np.minimum(np.maximum((tr - start) / span, 0.0), 1.0)
        p = self.key.searchsorted((body + 0.5 * frac).ravel(), side="right") - 1
        first = per_sample(self.first)
        p = np.minimum(np.maximum(p.reshape(frac.shape), first), first + per_sample(self.count) - 1).ravel()
        return p, tr.ravel(), inc, shape


class _Ends(NamedTuple):
    """Pieces (P,): body, phases of both ends, and y, dy/ds, t there."""

    b: NDArray[np.intp]
    ua: Array
    ub: Array
    ya: Array
    yb: Array
    dya: Array
    dyb: Array
    ta: Array
    tb: Array

    def take(self, sel: NDArray[np.bool_]) -> _Ends:
        return _Ends(*(col[sel] for col in self))


_ONE, _NONE = np.zeros(1, dtype=np.intp), np.zeros(0, dtype=np.intp)  # body index sets of one body
_ONE.setflags(write=False)
_NONE.setflags(write=False)


def _per_body(x: ArrayLike, n: int) -> Array:
    """A float or an (N,) array as a fresh (N,) float array."""
    if isinstance(x, float | int):
        return np.full(n, float(x))
    return np.array(np.broadcast_to(np.asarray(x, dtype=float), (n,)))


def _halve(forms: JacobiForms, e: _Ends) -> _Ends:
    """Each piece split at its middle phase (one exact evaluation there)."""
    mid = 0.5 * (e.ua + e.ub)
    y, dy, t = forms.state(e.b, mid)
    cat = np.concatenate
    return _Ends(
        cat([e.b, e.b]), cat([e.ua, mid]), cat([mid, e.ub]), cat([e.ya, y]), cat([y, e.yb]),
        cat([e.dya, dy]), cat([dy, e.dyb]), cat([e.ta, t]), cat([t, e.tb]),
    )  # fmt: skip


def _march(
    forms: JacobiForms, bodies: NDArray[np.intp], direction: float, t_end: Array, sing: Array, step: Array
) -> _Ends:
    """Pieces from u0 in ``direction`` until t passes t_end: steps of ``step`` in the phase,
    then, within a step of a singular phase (a pole of y or a collapse), distances to it
    shrinking by GRADING, so that each piece spans a bounded ratio of distances to the
    singularity (and of times, near a pole). The exact state at every break point comes
    from the evaluation that finds where the window ends."""
    out: list[_Ends] = []
    start = (forms.u0[bodies], forms.y0[bodies], forms.dy0[bodies], np.zeros(bodies.size))
    n_chunk = 8  # candidates per round, growing to 256: few for a short window, few rounds for a long one
    total = 0
    while True:
        j = np.arange(1, n_chunk + 1)
        s_b = sing[bodies][:, None]
        h = step[bodies][:, None]
        u_s = start[0][:, None]
        dist = np.abs(s_b - u_s)  # inf when there is no singular phase on that side
        finite = np.isfinite(dist)
        n_uni = np.maximum(np.where(finite, np.floor(dist / h - 1.0), n_chunk + 1), 0.0)
        w_last = np.where(finite, dist - h * n_uni, 1.0)
        cand = np.where(j <= n_uni, u_s + direction * h * j, s_b - direction * w_last * GRADING ** (j - n_uni))
        y, dy, t = forms.state(bodies[:, None], cand)
        passed = direction * t >= direction * t_end[bodies][:, None]
        # the break points of each body: its start, then the candidates up to the first past the end
        pts = [np.concatenate([s[:, None], x], axis=1) for s, x in zip(start, (cand, y, dy, t), strict=True)]
        if bodies.size == 1:  # one body: its pieces are slices
            k = int(passed[0].argmax())
            hit = passed[0, k : k + 1]
            n_p = k + 1 if hit[0] else n_chunk
            lo_pts = [p[0, :n_p] for p in pts]
            hi_pts = [p[0, 1 : n_p + 1] for p in pts]
            b_p = bodies.repeat(n_p)
        else:
            hit = passed.any(axis=1)
            last = np.where(hit, passed.argmax(axis=1), n_chunk - 1)
            keep = j[None, :] - 1 <= last[:, None]
            lo_pts = [p[:, :-1][keep] for p in pts]
            hi_pts = [p[:, 1:][keep] for p in pts]
            b_p = np.broadcast_to(bodies[:, None], keep.shape)[keep]
        if not np.isfinite(hi_pts[3]).all():  # (candidates beyond the window's end may not be)
            raise ValueError("the internal motion's time t(u) is not finite inside the window")
        if direction < 0.0:  # pieces run forwards in time
            lo_pts, hi_pts = hi_pts, lo_pts
        (ua, ya, dya, ta), (ub, yb, dyb, tb) = lo_pts, hi_pts
        out.append(_Ends(b_p, ua, ub, ya, yb, dya, dyb, ta, tb))
        if hit.all():
            break
        total += n_chunk
        if total > MAX_PIECES:
            raise ValueError(
                f"the time window is too long for the internal motion's phase (over {MAX_PIECES:,} pieces)"
            )
        go_on = ~hit
        start = tuple(p[go_on, -1] for p in pts)
        bodies = bodies[go_on]
        n_chunk = min(4 * n_chunk, 256)
    if len(out) == 1:
        return out[0]
    return _Ends(*(np.concatenate(col) for col in zip(*out, strict=True)))


def _nodes(
    forms: JacobiForms, b: NDArray[np.intp], t: Array, lo: Array, hi: Array, u: Array, h: Array, depth: int = 0
) -> tuple[Array, Array]:
    """(z, dz/du) where t(u) = t, from a guess u within about 1e-3 h (h: the piece's phase
    length; all arguments broadcast together, b indexes the bodies): one exact evaluation
    at the guess, a Halley step (t' = c z, t'' = c dz/du), then a Newton step and the
    values there from the Taylor series at the guess, whose derivatives the equation of
    motion gives (forms.derivatives). The Taylor step also carries the phase beyond float
    resolution, which matters next to a pole of z(u). Guesses further off take Halley
    steps of exact evaluations first."""
    c = forms.at(forms.c_t, b)
    G0 = forms.at(forms.G0, b)
    z, dz, G = forms.z(b, u)
    f = c * (G - G0) - t
    s = f / (c * z)
    s = s / (1.0 - 0.5 * s * dz / z)  # Halley
    z2, z3, z4, z5, z6 = forms.derivatives(b, z, dz)
    d = -s
    g1 = G + d * (z + d * (0.5 * dz + d * (z2 / 6.0 + d * (z3 / 24.0 + d * z4 / 120.0))))
    # a Newton step on the Taylor series; its slope needs only ~1e-7 accuracy, as the residual
    # after Halley is ~1e-11 of the phase scale
    d = d - (c * (g1 - G0) - t) / (c * (z + d * dz))
    # the d^6 term of z (~ 7 (d/rho)^6 of z, rho >= 1.5 h the distance to the nearest
    # singularity) is below 1e-16 for accepted steps; dz needs its d^5 term
    z_n = z + d * (dz + d * (0.5 * z2 + d * (z3 / 6.0 + d * (z4 / 24.0 + d * z5 / 120.0))))
    dz_n = dz + d * (z2 + d * (0.5 * z3 + d * (z4 / 6.0 + d * (z5 / 24.0 + d * z6 / 120.0))))
    # accepted: |s| <= 2e-3 h while the nearest singularity of z(u) (a double pole at
    # worst) is >= 1.5 h away, so that the Halley error (~ (s/h)^3 h) and the Taylor
    # remainders (~ 30 (s / 1.5 h)^6) stay below the rounding of z
    slow = np.abs(s) > 2e-3 * h
    if slow.any():
        sl = np.nonzero(slow)
        full = np.broadcast_shapes(np.shape(b), np.shape(t), np.shape(lo), np.shape(u))
        b_s, t_s, lo_s, hi_s, u_s, h_s = (np.broadcast_to(x, full)[sl] for x in (b, t, lo, hi, u, h))
        if depth < 4:
            u_n = np.minimum(np.maximum(u_s - s[sl], lo_s), hi_s)
        else:  # not converging: the safeguarded Newton-bisection
            u_n = forms.u_of_t(b_s, t_s, lo_s.copy(), hi_s.copy(), u_s)
        z_n[sl], dz_n[sl] = _nodes(forms, b_s, t_s, lo_s, hi_s, u_n, h_s, depth + 1)
    return z_n, dz_n


@lru_cache(maxsize=4)
def _hermite(degree: int) -> Array:
    """Quintic Hermite weights (6, degree - 1) at the inner Lobatto nodes mapped to [0, 1],
    for the value, first and second derivative at 0, then the same at 1."""
    s = 0.5 * (lobatto(degree)[1:-1] + 1.0)
    s2, s3 = s * s, s**3
    w = np.array(
        [
            1 - 10 * s3 + 15 * s3 * s - 6 * s3 * s2,
            s - 6 * s3 + 8 * s3 * s - 3 * s3 * s2,
            0.5 * s2 - 1.5 * s3 + 1.5 * s3 * s - 0.5 * s3 * s2,
            10 * s3 - 15 * s3 * s + 6 * s3 * s2,
            -4 * s3 + 7 * s3 * s - 3 * s3 * s2,
            0.5 * s3 - s3 * s + 0.5 * s3 * s2,
        ]
    )
    w.setflags(write=False)
    return w


def _pieces(forms: JacobiForms, p_alpha: Array, p_beta: Array, e: _Ends) -> tuple[Array, Array]:
    """Chebyshev coefficients (4, P, DEGREE + 2) of lambda, p_lambda, alpha_int, beta on the
    pieces, and their tail ratios (the last two coefficients against the series' size; for
    the angles, against the angle)."""
    d = DEGREE
    at = forms.at
    b = e.b[:, None]  # per-piece constants broadcast over the nodes
    P = e.b.size
    half = 0.5 * (e.tb - e.ta)
    tn = (0.5 * (e.ta + e.tb))[:, None] + half[:, None] * lobatto(d)[None, 1:-1]
    # quintic Hermite guess of u(t) from the ends: du/dt = 2 omega / (I y) and
    # d2u/dt2 = -4 omega (dy/ds) / (I^2 y^3), in the piece's own time (t - t_a) / (t_b - t_a)
    om = at(forms.omega, e.b)
    k1 = (at(forms.sgn, e.b) / at(forms.c_t, e.b)) * (2.0 * half)  # 2 omega / I = sgn / c_t
    k2 = -(k1 * k1) / om
    ra, rb = 1.0 / e.ya, 1.0 / e.yb
    cols = np.array([e.ua, k1 * ra, k2 * e.dya * (ra * ra * ra), e.ub, k1 * rb, k2 * e.dyb * (rb * rb * rb)])
    lo = np.minimum(e.ua, e.ub)[:, None]
    hi = np.maximum(e.ua, e.ub)[:, None]
    guess = np.minimum(np.maximum(cols.T @ _hermite(d), lo), hi)
    z_in, dz_in = _nodes(forms, b, tn, lo, hi, guess, hi - lo)
    sg = at(forms.sgn, b)
    y = np.concatenate([e.ya[:, None], sg * z_in, e.yb[:, None]], axis=1)
    dy_ds = np.concatenate([e.dya[:, None], (sg * at(forms.omega, b)) * dz_in, e.dyb[:, None]], axis=1)
    y = np.maximum(y, 1.0)
    ym1 = y - 1.0
    sh2sq = ym1 * (y + 1.0)  # sinh^2 2 lambda
    sh2 = np.sqrt(sh2sq)
    vals = np.zeros((4, P, d + 1))
    np.log1p(ym1 + sh2, out=vals[0])
    vals[0] *= 0.5
    np.divide(dy_ds, sh2, out=vals[1], where=sh2 > 0.0)
    pa, pb = at(p_alpha, b), at(p_beta, b)
    with np.errstate(divide="ignore", invalid="ignore"):
        den = at(forms.I, b) * sh2sq
        np.divide(y * pa + pb, den, out=vals[2])
        np.divide(pa + y * pb, den, out=vals[3])
        c = vals @ coefficient_matrix(d).T  # (4, P, d + 1), one batched matrix product
        # tail ratio: the last two coefficients against the series' size, for the angles
        # (whose error is the rate's tail times the half-length) against the angle, at
        # least 1 rad; a non-finite series gives NaN or inf, which is never accepted
        ac = np.abs(c)
        floor = np.empty((4, P))
        floor[:2] = 1e-300
        floor[2:] = 1.0 / np.abs(half)
        ratio = ((ac[:, :, -1] + ac[:, :, -2]) / np.maximum(ac.max(axis=2), floor)).max(axis=0)
    out = np.zeros((4, P, d + 2))
    out[:2, :, : d + 1] = c[:2]
    out[2:] = (c[2:] @ antiderivative_matrix(d).T) * half[None, :, None]
    return out, ratio
