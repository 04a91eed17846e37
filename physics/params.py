"""Parameters of the body and its state at t = 0 (frozen dataclasses, validated once)."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

__all__ = ["MODELS", "Params", "State", "check_model"]

MODELS = ("incompressible", "gyroscope")


def check_model(model: str) -> str:
    """Return ``model`` if it is one of :data:`MODELS`, else raise ``ValueError``."""
    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS!r}, got {model!r}")
    return model


def _finite(name: str, value: object) -> float:
    try:
        x = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real number, got {value!r}") from None
    if not math.isfinite(x):
        raise ValueError(f"{name} must be finite, got {x!r}")
    return x


def _triple(name: str, value: object) -> tuple[float, float, float]:
    try:
        items = tuple(value)  # type: ignore[arg-type]
    except TypeError:
        raise ValueError(f"{name} must be a sequence of three real numbers, got {value!r}") from None
    if len(items) != 3:
        raise ValueError(f"{name} must have exactly three entries ({name}1, {name}2, {name}3), got {len(items)}")
    return tuple(_finite(f"{name}{i + 1}", x) for i, x in enumerate(items))  # type: ignore[return-value]


@dataclass(frozen=True)
class Params:
    """Constants of the model.

    m: mass, R: radius of the sphere, I: internal inertia (J = (I/2) eta, eq36), all > 0.
    kappa = (kappa1, kappa2, kappa3): trigonometric potentials eq53 (V_u of eq55).
    sigma = (sigma1, sigma2, sigma3): hyperbolic potentials eq54 (V_lambda of eq55).
    """

    m: float = 1.0
    R: float = 1.0
    I: float = 1.0
    kappa: tuple[float, float, float] = (0.0, 0.0, 0.0)
    sigma: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        for name in ("m", "R", "I"):
            x = _finite(name, getattr(self, name))
            if not x > 0.0:
                raise ValueError(f"{name} must be > 0 (allowed range (0, inf)), got {x!r}")
            object.__setattr__(self, name, x)
        object.__setattr__(self, "kappa", _triple("kappa", self.kappa))
        object.__setattr__(self, "sigma", _triple("sigma", self.sigma))

    @property
    def mR2(self) -> float:
        """m R^2, the translational moment of inertia about the centre."""
        return self.m * self.R * self.R


@dataclass(frozen=True)
class State:
    """Canonical state (q, p) at t = 0, q = (u, v, alpha, beta, lam) (eq38).

    Angles in radians: u from the north pole, v the longitude (eq05), alpha and beta the
    left and right rotation angles of phi = L(alpha) D(lam) R(beta)^-1 (eq24).
    Momenta p_i = dL/d(dq^i/dt) (eq43-eq46). beta, lam, p_beta, p_lam default to 0
    (the gyroscope has none of them).
    """

    u: float
    v: float
    alpha: float
    p_u: float
    p_v: float
    p_alpha: float
    beta: float = 0.0
    lam: float = 0.0
    p_beta: float = 0.0
    p_lam: float = 0.0

    def __post_init__(self) -> None:
        for f in fields(self):
            object.__setattr__(self, f.name, _finite(f.name, getattr(self, f.name)))

    def replace(self, **changes: float) -> State:
        """A copy with some fields changed (validated again)."""
        return replace(self, **changes)
