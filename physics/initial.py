"""Initial states from the paper's constants, and the conditions for a real motion.

A real translational motion needs Q(x) = A1 + 2 A2 x - A3 x^2 >= 0 somewhere on [-1, 1]
(eq69); a real internal motion needs P(y) >= 0 somewhere on y >= 1 (eq70). Since
Q(x) = (1 - x^2) (C1^2 - W(x)) and P(y) = C5^2 (y^3 - y) - (B1 y^2 + b y - sigma1), each
condition is a lower bound on C1^2 or C5^2, which :class:`Feasibility` reports.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize_scalar

from .constants import internal_cubic, translational_quadratic
from .hamiltonian import barrier_W, pole_numerators
from .internal import P_roots, allowed_interval, cubic_P, is_root
from .params import Params, State, check_model

__all__ = ["Feasibility", "initial_state", "internal_feasibility", "translational_feasibility"]


@dataclass(frozen=True)
class Feasibility:
    """Whether a real motion exists; if not, which condition fails and what would work.

    ``minimum`` is the least value of ``quantity`` (C1^2 or C5^2) for which a motion exists
    with the other constants unchanged (-inf if every value works).
    """

    ok: bool
    condition: str
    quantity: str
    value: float
    minimum: float

    @property
    def message(self) -> str:
        if self.ok:
            return f"{self.condition} holds ({self.quantity} = {self.value:.6g})"
        return (
            f"no real motion: {self.condition} fails ({self.quantity} = {self.value:.8g}; "
            f"it needs {self.quantity} >= {self.minimum:.8g} with the other constants unchanged)"
        )

    def raise_if_infeasible(self) -> None:
        if not self.ok:
            raise ValueError(self.message)


def _minimize_on(f, a: float, b: float, n: int = 801) -> float:  # type: ignore[no-untyped-def]
    """Global minimum of a smooth f (vectorised over numpy arrays) on the open interval
    (a, b): a grid, then a bounded refinement around the best grid point."""
    grid = np.linspace(a, b, n)[1:-1]
    vals = np.asarray(f(grid), dtype=float)
    i = int(np.argmin(vals))
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, grid.size - 1)]
    res = minimize_scalar(
        lambda z: float(f(np.array([z]))[0]), bounds=(lo, hi), method="bounded", options={"xatol": 1e-13}
    )
    return float(min(vals[i], res.fun))


def _quadratic_max(A1: float, A2: float, A3: float) -> float:
    """max of Q(x) = A1 + 2 A2 x - A3 x^2 over [-1, 1] (exact)."""
    cands = [-1.0, 1.0]
    if A3 > 0.0:
        cands.append(min(1.0, max(-1.0, A2 / A3)))
    return max(A1 + 2.0 * A2 * x - A3 * x * x for x in cands)


def translational_feasibility(params: Params, C1sq: float, p_v: float, p_alpha: float) -> Feasibility:
    """A1 + 2 A2 x - A3 x^2 >= 0 for some x in [-1, 1] (eq69); minimum C1^2 = min W."""
    A1, A2, A3 = translational_quadratic(C1sq, p_v, p_alpha, params)
    ok = _quadratic_max(A1, A2, A3) >= 0.0
    n_north, n_south = pole_numerators(params, p_v, p_alpha)
    if n_north < 0.0 or n_south < 0.0:
        c1_min = -math.inf  # an attractive pole: W -> -inf there
    else:

        def W(x: np.ndarray) -> np.ndarray:
            return np.asarray(barrier_W(params, 1.0 + x, 1.0 - x, p_v, p_alpha))

        c1_min = _minimize_on(W, -1.0, 1.0)
        # the ends: with N = 0 at a pole, W stays finite there
        for x, n in ((-1.0, n_north), (1.0, n_south)):
            if n == 0.0:
                c1_min = min(c1_min, float(barrier_W(params, 1.0 + x, 1.0 - x, p_v, p_alpha)))
    return Feasibility(ok, "A1 + 2 A2 x - A3 x^2 >= 0 somewhere on [-1, 1] (eq69)", "C1^2", C1sq, c1_min)


def internal_feasibility(params: Params, C5sq: float, p_alpha: float, p_beta: float) -> Feasibility:
    """P(y) >= 0 for some y >= 1 (eq70); minimum C5^2 = inf_{y>1} (B1 y^2 + b y - s1) / (y^3 - y)."""
    s1, s2, s3 = params.sigma
    b1, _ = internal_cubic(0.0, p_alpha, p_beta, params)
    b = 2.0 * p_alpha * p_beta + 0.5 * (s2 - s3)
    barrier = (p_alpha + p_beta) ** 2 + s2  # = B1 + b - s1
    if barrier < 0.0:
        c5_min = -math.inf
    else:

        def g(w: np.ndarray) -> np.ndarray:  # y = 1 + w / (1 - w), w in (0, 1) covers y in (1, inf)
            y = 1.0 + w / (1.0 - w)
            return (b1 * y * y + b * y - s1) / (y**3 - y)

        c5_min = min(_minimize_on(g, 0.0, 1.0), 0.0)
    B1, B2 = internal_cubic(C5sq, p_alpha, p_beta, params)
    P = cubic_P(C5sq, B1, B2, s1)
    ok = C5sq > 0.0 or C5sq >= c5_min
    if not ok:  # exact check on the cubic itself
        roots = [r for r in np.roots(np.trim_zeros(P.coeffs, "f")) if abs(r.imag) < 1e-9 and r.real >= 1.0]
        ok = P(1.0) >= 0.0 or any(P(r.real) >= 0 for r in roots)
    return Feasibility(ok, "P(y) >= 0 somewhere on y >= 1 (eq70)", "C5^2", C5sq, c5_min)


def _nonneg_fraction(name: str, x: float) -> float:
    x = float(x)
    if not (math.isfinite(x) and 0.0 <= x <= 1.0):
        raise ValueError(f"{name} must lie in [0, 1], got {x!r}")
    return x


def initial_state(
    params: Params,
    model: str = "gyroscope",
    *,
    C1: float | None = None,
    energy: float | None = None,
    split: float | None = None,
    C2: float = 0.0,
    C3: float | None = None,
    C4: float = 0.0,
    C5: float | None = None,
    C5sq: float | None = None,
    phase: float = 0.0,
    v0: float = 0.0,
    alpha0: float = 0.0,
    beta0: float = 0.0,
    lam0: float | None = None,
    lam_rising: bool = True,
    lam0_nearest: bool = False,
) -> State:
    """The state at t = 0 of the motion with the paper's constants.

    Translational energy: ``C1`` (eq61), or ``energy`` E and ``split`` = E_tr / E (section 6).
    Gyroscope: C3 = p_alpha / I; with energy and split its size is sqrt(2 (1 - split) E / I)
    (eq78) and a given ``C3`` only fixes the sign. Incompressible: C5 (or the signed
    ``C5sq`` = C5^2) or energy and split (eq63); C3, C4 free.
    phase: where on the orbit x = x_c + A sin(phase) to start (0: at x_c, x increasing,
    as the paper's t = 0). lam0: initial lambda (default: the lower turning point of the
    internal motion); lam_rising: the sign of p_lambda; lam0_nearest: if lam0 is not
    reachable, start from the nearest turning point instead of raising.
    Raises ValueError naming the violated condition when no real motion exists.
    """
    check_model(model)
    m, I, mR2 = params.m, params.I, params.mR2
    for name, val in (("C2", C2), ("C4", C4), ("phase", phase), ("v0", v0), ("alpha0", alpha0), ("beta0", beta0)):
        if not math.isfinite(float(val)):
            raise ValueError(f"{name} must be finite, got {val!r}")

    e_int: float | None = None
    if energy is not None or split is not None:
        if energy is None or split is None:
            raise ValueError("energy and split must be given together")
        if C1 is not None:
            raise ValueError("give either C1 or (energy, split), not both")
        energy = float(energy)
        if not (math.isfinite(energy) and energy > 0.0):
            raise ValueError(f"energy must be finite and > 0, got {energy!r}")
        f = _nonneg_fraction("split", split)
        C1sq = 2.0 * mR2 * f * energy
        e_int = (1.0 - f) * energy
    elif C1 is not None:
        C1 = float(C1)
        if not (math.isfinite(C1) and C1 >= 0.0):
            raise ValueError(f"C1 must be finite and >= 0, got {C1!r}")
        C1sq = C1 * C1
    else:
        raise ValueError("give C1, or energy and split")

    if model == "gyroscope":
        if e_int is not None:
            size = math.sqrt(2.0 * e_int / I)
            if C3 is not None and abs(abs(C3) - size) > 1e-9 * max(1.0, size) and C3 != 0.0:
                raise ValueError(f"C3 = {C3!r} contradicts energy and split, which give |C3| = {size!r}")
            C3 = math.copysign(size, C3 if C3 is not None else 1.0)
        elif C3 is None:
            C3 = 0.0
    elif C3 is None:
        C3 = 0.0
    if not math.isfinite(float(C3)):
        raise ValueError(f"C3 must be finite, got {C3!r}")
    p_v, p_a, p_b = m * float(C2), I * float(C3), I * float(C4)

    # -- translational: where on the orbit ----------------------------------------------
    translational_feasibility(params, C1sq, p_v, p_a).raise_if_infeasible()
    A1, A2, A3 = translational_quadratic(C1sq, p_v, p_a, params)
    if not A3 > 0.0:
        raise ValueError(f"A3 = C1^2 + p_alpha^2 + kappa3 = {A3:.6g} must be > 0 to place the body on an orbit")
    x_c = A2 / A3
    amp = math.sqrt(max(A1 / A3 + x_c * x_c, 0.0))
    omega = math.sqrt(A3) / mR2
    x0 = x_c + amp * math.sin(phase)
    xd0 = amp * omega * math.cos(phase)
    if not -1.0 < x0 < 1.0:
        raise ValueError(
            f"phase = {phase!r} puts the body at x = {x0:.6g}, outside (-1, 1): the orbit reaches a pole there; "
            "choose a phase with |x_c + A sin(phase)| < 1"
        )
    u0 = 2.0 * math.atan2(math.sqrt(1.0 + x0), math.sqrt(1.0 - x0))
    p_u = mR2 * xd0 / math.sin(u0)

    if model == "gyroscope":
        return State(u=u0, v=v0, alpha=alpha0, p_u=p_u, p_v=p_v, p_alpha=p_a)

    # -- internal --------------------------------------------------------------------
    if e_int is not None:
        if C5 is not None or C5sq is not None:
            raise ValueError("give either C5 / C5sq or (energy, split), not both")
        c5sq = 2.0 * I * e_int
    elif C5sq is not None:
        c5sq = float(C5sq)
    elif C5 is not None:
        c5sq = float(C5) ** 2
    else:
        raise ValueError("the incompressible model needs C5 (or C5sq), or energy and split")
    if not math.isfinite(c5sq):
        raise ValueError(f"C5^2 must be finite, got {c5sq!r}")
    internal_feasibility(params, c5sq, p_a, p_b).raise_if_infeasible()
    B1, B2 = internal_cubic(c5sq, p_a, p_b, params)
    P = cubic_P(c5sq, B1, B2, params.sigma[0])
    if lam0 is None:
        y_probe = 1.0 + 1e-9
        y_lo, _ = allowed_interval(P, max(y_probe, _first_allowed(P)))
        if not y_lo >= 1.0:
            raise ValueError("this internal motion has no lower turning point (it reaches lambda = 0): give lam0")
        y0 = y_lo
        lam0 = 0.5 * math.acosh(y0)
        p_l = 0.0
    else:
        lam0 = float(lam0)
        if not (math.isfinite(lam0) and lam0 > 0.0):
            raise ValueError(f"lam0 must be finite and > 0, got {lam0!r}")
        if lam0_nearest:
            lam0 = nearest_allowed_lambda(P, lam0)
        y0 = math.cosh(2.0 * lam0)
        Py = float(P(y0))
        if Py < 0.0 and is_root(P, y0):
            Py = 0.0  # a turning point, up to rounding
        if Py < 0.0:
            lo = _allowed_lams(P)
            raise ValueError(
                f"lam0 = {lam0:.6g} is not reachable: P(cosh 2 lam0) = {Py:.6g} < 0 (eq70); allowed lam0: {lo}"
            )
        p_l = math.copysign(math.sqrt(Py) / math.sinh(2.0 * lam0), 1.0 if lam_rising else -1.0)
    return State(u=u0, v=v0, alpha=alpha0, p_u=p_u, p_v=p_v, p_alpha=p_a, beta=beta0, lam=lam0, p_beta=p_b, p_lam=p_l)


def _first_allowed(P: np.poly1d) -> float:
    """The smallest y >= 1 with P(y) >= 0."""
    if P(1.0) >= 0.0:
        return 1.0
    roots = [r.real for r in np.roots(np.trim_zeros(P.coeffs, "f")) if abs(r.imag) < 1e-9 and r.real > 1.0]
    cands = sorted(r for r in roots if P(r * (1 + 1e-9)) >= 0.0 or P(r) >= 0.0)
    if not cands:
        raise ValueError("no real internal motion: P(y) < 0 for all y >= 1 (eq70)")
    return cands[0] * (1.0 + 1e-12)


def lambda_intervals(P: np.poly1d) -> list[tuple[float, float]]:
    """The intervals of lambda >= 0 where P(cosh 2 lambda) >= 0 (eq70): where an internal
    motion with these constants can be; their inner ends are turning points."""
    roots = [float(r) for r in P_roots(P) if r > 1.0]
    edges = [1.0, *roots, math.inf]
    out = []
    for a, b in itertools.pairwise(edges):
        mid = 0.5 * (a + b) if math.isfinite(b) else a + 1.0
        if P(mid) >= 0.0:
            out.append((0.5 * math.acosh(a), 0.5 * math.acosh(b) if math.isfinite(b) else math.inf))
    return out


def _allowed_lams(P: np.poly1d) -> str:
    """A description of the lambda intervals where P(cosh 2 lam) >= 0."""
    return " or ".join(f"[{a:.6g}, {b:.6g}]" for a, b in lambda_intervals(P)) or "none"


def nearest_allowed_lambda(P: np.poly1d, lam0: float) -> float:
    """lam0 if P(cosh 2 lam0) >= 0, else the nearest end of an allowed interval (> 0)."""
    if P(math.cosh(2.0 * lam0)) >= 0.0:
        return lam0
    ends = [e for a, b in lambda_intervals(P) for e in (a, b) if 0.0 < e < math.inf]
    if not ends:
        raise ValueError("no real internal motion: P(y) < 0 for all y >= 1 (eq70)")
    return min(ends, key=lambda e: abs(e - lam0))
