"""simulate_batch(): N independent bodies (any constants) at the same times, vectorised over N.

The translational closed form (eq69-eq72) and the exact internal motion (Jacobi forms, see
:mod:`physics.internal_exact`) are evaluated on (N, T) arrays at once. Bodies outside the
common case (a pole they fall into, A3 <= 0, or a cubic without Jacobi form) go through
:func:`physics.simulate` one by one. Samples after a body's singularity (a fall into a pole
or a collapse) are not computed: ``valid`` marks them False and their values are NaN.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import SingularMotion
from .hamiltonian import internal_energy, translational_energy
from .internal import InternalMotion
from .internal_exact import ExactInternal
from .jacobi import UNSUPPORTED, JacobiForms
from .params import Params, State, check_model
from .simulate import check_times, simulate
from .trajectory import COLUMNS
from .translation import TranslationalMotion

__all__ = ["BatchTrajectory", "simulate_batch"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class BatchTrajectory:
    """Columns of N motions at common times: each coordinate/momentum is an (N, T) array.

    valid (N, T): False after a body's singularity (values NaN there); singular_t (N,) is
    that time (inf if none) and singular_kind[i] "pole", "collapse" or "".
    """

    t: Array
    u: Array
    v: Array
    alpha: Array
    beta: Array
    lam: Array
    p_u: Array
    p_v: Array
    p_alpha: Array
    p_beta: Array
    p_lam: Array
    valid: NDArray[np.bool_]
    singular_t: Array
    singular_kind: tuple[str, ...]
    params: Params
    model: str
    method: str

    def __len__(self) -> int:
        return int(self.u.shape[0])

    @property
    def energy(self) -> Array:
        """H of every sample (eq55 / eq74), (N, T); NaN where not valid."""
        e_tr = translational_energy(self.params, self.u, self.p_u, self.p_v[:, :1], self.p_alpha[:, :1])
        e_int = internal_energy(self.params, self.lam, self.p_lam, self.p_alpha[:, :1], self.p_beta[:, :1], self.model)
        return np.where(self.valid, e_tr + e_int, np.nan)


def simulate_batch(
    params: Params, states: Sequence[State], times: ArrayLike, model: str = "incompressible"
) -> BatchTrajectory:
    """The motions of ``states`` (each at t = 0) at the common ``times`` (see the module)."""
    check_model(model)
    t = check_times(times)
    states = list(states)
    if not states:
        raise ValueError("states must hold at least one State")
    n, T = len(states), t.size
    col = {name: np.full((n, T), np.nan) for name in COLUMNS if name != "t"}
    valid = np.zeros((n, T), bool)
    sing_t = np.full(n, np.inf)
    sing_kind = [""] * n
    mR2 = params.mR2

    # -- translational part: closed form, stacked over the regular bodies -----------------
    tms: list[TranslationalMotion | None] = []
    arr = {k: np.array([getattr(s, k) for s in states]) for k in ("u", "p_u", "p_v", "p_alpha", "lam")}
    if model == "incompressible" and not np.all(arr["lam"] > 0.0):
        bad = arr["lam"][~(arr["lam"] > 0.0)][0]
        raise ValueError(f"lam must be > 0 for the incompressible model, got {bad!r}")
    with np.errstate(divide="ignore", invalid="ignore"):
        e_tr = translational_energy(params, arr["u"], arr["p_u"], arr["p_v"], arr["p_alpha"])
    A3s = 2.0 * mR2 * np.asarray(e_tr) + arr["p_alpha"] ** 2 + params.kappa[2]
    for s, A3 in zip(states, A3s, strict=True):
        if not (A3 > 0.0 and math.isfinite(A3)):
            tms.append(None)
            continue
        tm = TranslationalMotion.from_state(params, s.u, s.v, s.p_u, s.p_v, s.p_alpha)
        tms.append(tm if tm.south.kind == "circ" and tm.north.kind == "circ" else None)
    fast = np.array([tm is not None for tm in tms])

    # -- internal part: Jacobi forms of all regular bodies at once -----------------------
    if model == "incompressible" and fast.any():
        idx = np.flatnonzero(fast)
        ims = [
            InternalMotion.from_state(params, states[i].lam, states[i].p_lam, states[i].p_alpha, states[i].p_beta)
            for i in idx
        ]
        lam0 = np.array([states[i].lam for i in idx])
        plam0 = np.array([states[i].p_lam for i in idx])
        forms = JacobiForms.from_constants(
            params.I, np.array([im.C5sq for im in ims]), np.array([im.B1 for im in ims]),
            np.array([im.B2 for im in ims]), params.sigma[0], np.cosh(2.0 * lam0), np.sinh(2.0 * lam0) * plam0,
        )  # fmt: skip
        fast[idx[forms.form == UNSUPPORTED]] = False

    ii = np.flatnonzero(fast)
    if ii.size:
        tm_f = [tms[i] for i in ii]
        stacked = TranslationalMotion.stack(tm_f)  # type: ignore[arg-type]
        u, v, alpha_tr, p_u = stacked.evaluate(t[None, :])
        col["u"][ii], col["v"][ii], col["p_u"][ii] = u, v, p_u
        col["alpha"][ii] = np.array([states[i].alpha for i in ii])[:, None] + alpha_tr
        col["p_v"][ii] = stacked.p_v + 0.0 * u
        col["p_alpha"][ii] = stacked.p_alpha + 0.0 * u
        t_lo = np.array([tm.singular_times()[0] for tm in tm_f])  # type: ignore[union-attr]
        t_hi = np.array([tm.singular_times()[1] for tm in tm_f])  # type: ignore[union-attr]
        kind_lo, kind_hi = ["pole"] * ii.size, ["pole"] * ii.size
        st = [states[i] for i in ii]
        p_a = np.array([s.p_alpha for s in st])
        p_b = np.array([s.p_beta for s in st])
        if model == "incompressible":
            sel = np.searchsorted(idx, ii)
            sub = forms.subset(sel)
            c_lo, c_hi = sub.time_bounds()
            for j in range(ii.size):
                if c_hi[j] < t_hi[j]:
                    t_hi[j], kind_hi[j] = c_hi[j], "collapse"
                if c_lo[j] > t_lo[j]:
                    t_lo[j], kind_lo[j] = c_lo[j], "collapse"
        ok = (t[None, :] > t_lo[:, None]) & (t[None, :] < t_hi[:, None])
        win_lo = np.where(ok.any(axis=1), np.where(ok, t[None, :], np.inf).min(axis=1), 0.0)
        win_hi = np.where(ok.any(axis=1), np.where(ok, t[None, :], -np.inf).max(axis=1), 0.0)
        sol = None
        if model == "incompressible":
            try:
                sol = ExactInternal.solve(sub, p_a, p_b, win_lo, win_hi)
            except RuntimeError:  # a body grazing lambda = 0: take all of them one by one
                for name in col:
                    col[name][ii] = np.nan
                fast[ii] = False
                ii = np.empty(0, np.intp)
    if ii.size:
        if model == "incompressible":
            assert sol is not None
            tt = np.where(ok, t[None, :], 0.0)
            bb = np.repeat(np.arange(ii.size), T).reshape(ii.size, T)
            lam, p_lam, a_int, b_int = sol.evaluate(tt, bb)
            col["lam"][ii], col["p_lam"][ii] = lam, p_lam
            col["alpha"][ii] += a_int
            col["beta"][ii] = np.array([s.beta for s in st])[:, None] + b_int
            col["p_beta"][ii] = p_b[:, None]
        else:
            col["alpha"][ii] += p_a[:, None] * t[None, :] / params.I
            for name in ("lam", "p_lam", "beta", "p_beta"):
                col[name][ii] = 0.0
        for name in COLUMNS[1:]:
            col[name][ii] = np.where(ok, col[name][ii], np.nan)
        valid[ii] = ok
        for j, i in enumerate(ii):
            if not ok[j].all():
                late = t.max() >= t_hi[j]
                sing_t[i] = t_hi[j] if late else t_lo[j]
                sing_kind[i] = kind_hi[j] if late else kind_lo[j]

    # -- the rest, one by one -----------------------------------------------------------
    for i in np.flatnonzero(~fast):
        try:
            tr = simulate(params, states[i], t, model)
        except SingularMotion as exc:
            tr = exc.trajectory
            sing_t[i], sing_kind[i] = exc.t, exc.kind
        pos = np.searchsorted(t, tr.t)
        for name in COLUMNS[1:]:
            col[name][i, pos] = getattr(tr, name)
        valid[i, pos] = True
    method = "exact: closed form translation + Jacobi elliptic internal motion, vectorised over bodies"
    return BatchTrajectory(
        t=t, valid=valid, singular_t=sing_t, singular_kind=tuple(sing_kind), params=params, model=model,
        method=method, **col,
    )  # fmt: skip
