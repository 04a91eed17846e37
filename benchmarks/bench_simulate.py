"""Time and error of physics.simulate against scipy's DOP853 on the plain eq56 right-hand side.

Case: the generic incompressible body of the tests (kappa and sigma all non-zero, p_v,
p_alpha, p_beta non-zero) over two translational periods at 2,000 samples. The error is
the largest deviation of any coordinate (radians / momentum units) from a tight
reference (DOP853, rtol = atol = 1e-13). Run: python benchmarks/bench_simulate.py
"""

from __future__ import annotations

import math
import statistics
import time

import numpy as np
from scipy.integrate import solve_ivp

import physics as ph
from physics.reference import integrate_eq56, rhs_eq56, state_vector

PARAMS = ph.Params(m=1.2, R=0.9, I=0.8, kappa=(0.05, 0.03, 0.1), sigma=(0.2, 0.15, 0.1))
STATE = ph.State(u=1.1, v=0.3, alpha=0.2, p_u=0.4, p_v=0.25, p_alpha=0.6, beta=0.1, lam=0.5, p_beta=-0.3, p_lam=0.2)
NAMES = ("u", "v", "alpha", "beta", "lam", "p_u", "p_v", "p_alpha", "p_beta", "p_lam")


def timed(fn, repeat: int = 7) -> tuple[float, object]:  # type: ignore[no-untyped-def]
    out = fn()
    runs = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        runs.append(time.perf_counter() - t0)
    return statistics.median(runs), out


def main() -> None:
    period = 2 * math.pi * PARAMS.mR2 / math.sqrt(ph.constants(PARAMS, STATE).A3)
    t = np.linspace(0.0, 2 * period, 2000)
    ref = integrate_eq56(PARAMS, STATE, t, rtol=1e-13, atol=1e-13)

    t_sim, traj = timed(lambda: ph.simulate(PARAMS, STATE, t))
    err_sim = max(float(np.max(np.abs(getattr(traj, n) - ref[:, i]))) for i, n in enumerate(NAMES))

    rhs = rhs_eq56(PARAMS)
    y0 = state_vector(STATE, "incompressible")

    def baseline():  # type: ignore[no-untyped-def]
        return solve_ivp(rhs, (0.0, t[-1]), y0, method="DOP853", t_eval=t, rtol=1e-10, atol=1e-10)

    t_base, sol = timed(baseline)
    err_base = float(np.max(np.abs(sol.y.T - ref)))

    print(f"case: generic incompressible, two periods (T = {2 * period:.4g}), {t.size} samples")
    print(f"{'method':<44}{'time [ms]':>12}{'max error':>14}")
    print(f"{'physics.simulate (exact, default method)':<44}{1e3 * t_sim:>12.2f}{err_sim:>14.2e}")
    print(f"{'solve_ivp DOP853 rtol=atol=1e-10 on eq56':<44}{1e3 * t_base:>12.2f}{err_base:>14.2e}")
    print(f"speed-up: {t_base / t_sim:.2f}x")


if __name__ == "__main__":
    main()
