"""Constants of motion of a state (eq61-eq68, eq78) and the energy split of section 6."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .hamiltonian import internal_energy, translational_energy
from .params import Params, State, check_model

__all__ = ["Constants", "constants", "internal_cubic", "translational_quadratic"]


@dataclass(frozen=True)
class Constants:
    """The paper's integration constants of one motion.

    p_v = m C2, p_alpha = I C3, p_beta = I C4 (after eq58); C1^2 = 2 m R^2 E_tr (eq61);
    C5sq = C5^2 = 2 I E_int (eq62, signed: negative for a bound internal motion);
    A1..A3 of eq67, B1, B2 of eq68 (B1, B2, C5sq are 0 for the gyroscope).
    energy = E_tr + E_int (eq63 / eq78); split = E_tr / E, the translational share
    (section 6: 25 % for the paper's case).
    """

    model: str
    C1sq: float
    C2: float
    C3: float
    C4: float
    C5sq: float
    A1: float
    A2: float
    A3: float
    B1: float
    B2: float
    energy: float
    energy_translational: float
    energy_internal: float

    @property
    def C1(self) -> float:
        """C1 = sqrt(C1^2) (eq61); raises if C1^2 < 0 (possible only with kappa < 0)."""
        if self.C1sq < 0.0:
            raise ValueError(f"C1^2 = {self.C1sq!r} < 0: C1 is not real for this state")
        return float(np.sqrt(self.C1sq))

    @property
    def C5(self) -> float:
        """C5 = sqrt(C5^2) (eq62); raises if C5^2 < 0 (a bound internal motion)."""
        if self.C5sq < 0.0:
            raise ValueError(f"C5^2 = {self.C5sq!r} < 0: C5 is not real for this state")
        return float(np.sqrt(self.C5sq))

    @property
    def split(self) -> float:
        """Translational share E_tr / E of the energy (section 6); raises if E = 0."""
        if self.energy == 0.0:
            raise ValueError("the energy split is undefined for a motion of zero energy")
        return self.energy_translational / self.energy


def translational_quadratic(C1sq: float, p_v: float, p_alpha: float, params: Params) -> tuple[float, float, float]:
    """(A1, A2, A3) of eq67: (m R^2 dx/dt)^2 = A1 + 2 A2 x - A3 x^2 (eq69)."""
    k1, k2, k3 = params.kappa
    return C1sq - p_v**2 - k1, p_v * p_alpha + k2, C1sq + p_alpha**2 + k3


def internal_cubic(C5sq: float, p_alpha: float, p_beta: float, params: Params) -> tuple[float, float]:
    """(B1, B2) of eq68: P(y) = C5^2 y^3 - B1 y^2 - B2 y + sigma1 (eq70)."""
    s1, s2, s3 = params.sigma
    b1 = p_alpha**2 + p_beta**2 + s1 + 0.5 * (s2 + s3)
    b2 = C5sq + 2.0 * p_alpha * p_beta + 0.5 * (s2 - s3)
    return b1, b2


def constants(params: Params, state: State, model: str = "incompressible") -> Constants:
    """All constants of motion of ``state`` (eq61-eq68; eq77-eq78 for the gyroscope)."""
    check_model(model)
    if model == "incompressible" and not state.lam > 0.0:
        raise ValueError(f"lam must be > 0 for the incompressible model, got {state.lam!r}")
    e_tr = float(translational_energy(params, state.u, state.p_u, state.p_v, state.p_alpha))
    if not np.isfinite(e_tr):
        raise ValueError("the state sits at a pole with an infinite barrier (N(cos u) != 0 at sin u = 0)")
    C1sq = 2.0 * params.mR2 * e_tr
    a1, a2, a3 = translational_quadratic(C1sq, state.p_v, state.p_alpha, params)
    e_int = float(internal_energy(params, state.lam, state.p_lam, state.p_alpha, state.p_beta, model))
    if model == "gyroscope":
        c5sq, b1, b2, c4 = 0.0, 0.0, 0.0, 0.0
    else:
        c5sq = 2.0 * params.I * e_int
        b1, b2 = internal_cubic(c5sq, state.p_alpha, state.p_beta, params)
        c4 = state.p_beta / params.I
    return Constants(
        model=model,
        C1sq=C1sq,
        C2=state.p_v / params.m,
        C3=state.p_alpha / params.I,
        C4=c4,
        C5sq=c5sq,
        A1=a1,
        A2=a2,
        A3=a3,
        B1=b1,
        B2=b2,
        energy=e_tr + e_int,
        energy_translational=e_tr,
        energy_internal=e_int,
    )
