"""The viewer's and the command line's set of constants (a Setup), and how it becomes a
(Params, State) pair for physics.simulate.

The energy split is the translational share E_tr / E of the energy with
E_tr = C1^2 / (2 m R^2) (section 6). For the gyroscope it is tied to C3 by eq78
(E_int = I C3^2 / 2), so a Setup stores C3 and derives the split; for the incompressible
body the split fixes C5^2 = 2 I E_int (eq63) and C3, C4 are free.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

import numpy as np

import physics as ph

__all__ = ["FIELD_RANGES", "Setup", "check_value"]

#: allowed range of every numeric field (inclusive); the viewer's sliders use these too
FIELD_RANGES: dict[str, tuple[float, float]] = {
    "split": (0.01, 1.0),
    "C1": (0.05, 5.0),
    "C2": (-3.0, 3.0),
    "C3": (-5.0, 5.0),
    "C4": (-5.0, 5.0),
    "kappa1": (-2.0, 2.0),
    "kappa2": (-2.0, 2.0),
    "kappa3": (-2.0, 2.0),
    "sigma1": (-5.0, 5.0),
    "sigma2": (-5.0, 5.0),
    "sigma3": (-5.0, 5.0),
    "lam0": (0.01, 3.0),
    "m": (0.1, 10.0),
    "R": (0.2, 5.0),
    "I": (0.05, 10.0),
    "phase": (-2 * math.pi, 2 * math.pi),
    "v0": (-4 * math.pi, 4 * math.pi),
    "alpha0": (-4 * math.pi, 4 * math.pi),
    "beta0": (-4 * math.pi, 4 * math.pi),
    "t_start": (-1e4, 1e4),
    "periods": (0.1, 100.0),
}


def check_value(name: str, value: object) -> float:
    """``value`` as a float if it is finite and inside FIELD_RANGES[name], else ValueError."""
    lo, hi = FIELD_RANGES[name]
    try:
        x = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(x):
        raise ValueError(f"{name} must be finite, got {x!r} (allowed range [{lo:g}, {hi:g}])")
    if not lo <= x <= hi:
        raise ValueError(f"{name} = {x:g} is outside the allowed range [{lo:g}, {hi:g}]")
    return x


@dataclass(frozen=True)
class Setup:
    """Everything that defines one motion shown in the viewer (angles in radians)."""

    model: str = "gyroscope"
    split: float = 0.25
    C1: float = 1.0
    C2: float = 0.0
    C3: float = math.sqrt(3.0)
    C4: float = 0.0
    kappa1: float = 0.0
    kappa2: float = 0.0
    kappa3: float = 0.0
    sigma1: float = 0.0
    sigma2: float = 0.0
    sigma3: float = 0.0
    lam0: float = 0.5
    m: float = 1.0
    R: float = 1.0
    I: float = 1.0
    phase: float = 0.0
    v0: float = math.pi / 6
    alpha0: float = 0.0
    beta0: float = 0.0
    t_start: float = -math.pi / 4
    periods: float = 2.0

    def __post_init__(self) -> None:
        ph.params.check_model(self.model)
        for f in fields(self):
            if f.name != "model":
                object.__setattr__(self, f.name, check_value(f.name, getattr(self, f.name)))

    def with_(self, **changes: object) -> Setup:
        """A validated copy with some fields changed."""
        return replace(self, **changes)  # type: ignore[arg-type]

    # -- derived -------------------------------------------------------------------------
    @property
    def params(self) -> ph.Params:
        return ph.Params(
            m=self.m,
            R=self.R,
            I=self.I,
            kappa=(self.kappa1, self.kappa2, self.kappa3),
            sigma=(self.sigma1, self.sigma2, self.sigma3),
        )

    @property
    def energy_translational(self) -> float:
        """E_tr = C1^2 / (2 m R^2)."""
        return self.C1**2 / (2.0 * self.m * self.R**2)

    def gyroscope_split(self) -> float:
        """The split implied by C3 for the gyroscope (eq78)."""
        e_tr = self.energy_translational
        return e_tr / (e_tr + 0.5 * self.I * self.C3**2)

    def gyroscope_C3_for_split(self, split: float) -> float:
        """|C3| that gives ``split`` for the gyroscope (eq78), with the sign of the current C3."""
        e_int = self.energy_translational * (1.0 - split) / split
        return math.copysign(math.sqrt(2.0 * e_int / self.I), self.C3 if self.C3 != 0 else 1.0)

    @property
    def C5sq(self) -> float:
        """C5^2 = 2 I E_int with E_int = E_tr (1 - split) / split (eq63)."""
        return 2.0 * self.I * self.energy_translational * (1.0 - self.split) / self.split

    def build(self, lam0_nearest: bool = False) -> tuple[ph.Params, ph.State]:
        """(Params, State at t = 0); ValueError naming the violated condition if no motion exists.

        lam0_nearest: start from the nearest turning point when lam0 is not reachable
        (the viewer does; presets and the command line are strict)."""
        params = self.params
        common = dict(C1=self.C1, C2=self.C2, C3=self.C3, phase=self.phase, v0=self.v0, alpha0=self.alpha0)
        tr = ph.translational_feasibility(params, self.C1**2, self.m * self.C2, self.I * self.C3)
        if not tr.ok:
            raise ValueError(tr.message + f"; here that means C1 >= {math.sqrt(max(tr.minimum, 0.0)):.4g}")
        if self.model == "gyroscope":
            return params, ph.initial_state(params, "gyroscope", **common)  # type: ignore[arg-type]
        feas = ph.internal_feasibility(params, self.C5sq, self.I * self.C3, self.I * self.C4)
        if not feas.ok:
            # C5^2 = 2 I E_tr (1 - f) / f >= minimum  <=>  f <= 2 I E_tr / (minimum + 2 I E_tr)
            k = 2.0 * self.I * self.energy_translational
            hint = f"; here that means Energy split <= {k / (feas.minimum + k):.4g}" if feas.minimum > 0 else ""
            raise ValueError(feas.message + hint)
        state = ph.initial_state(
            params,
            "incompressible",
            C4=self.C4,
            C5sq=self.C5sq,
            lam0=self.lam0,
            beta0=self.beta0,
            lam0_nearest=lam0_nearest,
            **common,  # type: ignore[arg-type]
        )
        return params, state

    def period(self) -> float:
        """Translational period 2 pi m R^2 / sqrt(A3) of the built state."""
        params, state = self.build()
        return 2.0 * math.pi * params.mR2 / math.sqrt(ph.constants(params, state, self.model).A3)

    def times(self, samples: int) -> np.ndarray:
        """``samples`` times over ``periods`` translational periods from t_start."""
        return self.t_start + np.linspace(0.0, self.periods * self.period(), samples)
