"""The result of :func:`physics.simulate`: sampled coordinates, momenta and derived data."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from .frames import position as _position
from .hamiltonian import internal_energy, translational_energy
from .params import Params

__all__ = ["COLUMNS", "Trajectory"]

Array = NDArray[np.float64]

#: coordinate and momentum columns, in order
COLUMNS = ("t", "u", "v", "alpha", "beta", "lam", "p_u", "p_v", "p_alpha", "p_beta", "p_lam")


@dataclass(frozen=True)
class Trajectory:
    """Samples of one motion. Arrays all have len(t); angles are continuous in time except
    that v (and alpha with it) jumps by +/- pi where the body passes through a pole."""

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
    params: Params
    model: str
    method: str

    def __post_init__(self) -> None:
        for name in COLUMNS:
            arr = np.asarray(getattr(self, name), dtype=float)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    def __len__(self) -> int:
        return int(self.t.size)

    @property
    def x(self) -> Array:
        """The paper's x = -cos u."""
        return -np.cos(self.u)

    @cached_property
    def position(self) -> Array:
        """Point X on the sphere of radius R (eq05), shape (len(t), 3) (computed once)."""
        pos = _position(self.u, self.v, self.params.R)
        pos.setflags(write=False)
        return pos

    @cached_property
    def energy(self) -> Array:
        """H along the trajectory (eq55 or eq74), computed once."""
        if not len(self):
            return np.empty(0)
        p_v, p_a, p_b = self.p_v[0], self.p_alpha[0], self.p_beta[0]
        e_tr = translational_energy(self.params, self.u, self.p_u, p_v, p_a)
        e_int = internal_energy(self.params, self.lam, self.p_lam, p_a, p_b, self.model)
        e = np.asarray(e_tr + e_int, dtype=float)
        e.setflags(write=False)
        return e

    def as_dict(self) -> dict[str, Array]:
        """Columns by name (coordinates, momenta)."""
        return {name: getattr(self, name) for name in COLUMNS}
