"""Speed of the exact solution (issue 5): one trajectory, a 100 times longer horizon, batches.

Run: python benchmarks/bench_exact.py. Prints, in one run: the generic incompressible case
over two periods at 2,000 samples for simulate (exact and numerical internal motion) and
for scipy's DOP853 on the plain eq56 right-hand side (rtol = 1e-10 with atol from scipy's
default down to 1e-10, and rtol = atol = 1e-12), each with its largest error against DOP853
at 1e-13; the speed-up over DOP853 at rtol = atol = 1e-10 and over the fastest rtol = 1e-10
run whose error is <= 1e-8; the same 2,000 samples over a horizon 100 times longer (time
and energy error); and simulate_batch throughput for N = 1, 100, 10,000 bodies.

Times are steady-state medians: each call is repeated for 0.5 s before it is timed (the
first calls after a long computation run up to 3 times slower on this machine): 101 calls
for simulate, 9 for each DOP853 setting (whose single calls already last 5-20 ms).
"""

from __future__ import annotations

import math
import statistics
import time
from dataclasses import replace

import numpy as np
from scipy.integrate import solve_ivp

import physics as ph
from physics.reference import integrate_eq56, rhs_eq56, state_vector

PARAMS = ph.Params(m=1.2, R=0.9, I=0.8, kappa=(0.05, 0.03, 0.1), sigma=(0.2, 0.15, 0.1))
STATE = ph.State(u=1.1, v=0.3, alpha=0.2, p_u=0.4, p_v=0.25, p_alpha=0.6, beta=0.1, lam=0.5, p_beta=-0.3, p_lam=0.2)
NAMES = ("u", "v", "alpha", "beta", "lam", "p_u", "p_v", "p_alpha", "p_beta", "p_lam")


def timed(fn, repeat: int = 101, warm: float = 0.5) -> tuple[float, object]:  # type: ignore[no-untyped-def]
    """Median wall time of ``repeat`` calls of fn after ``warm`` seconds of calls, and its result."""
    out = fn()
    t_end = time.perf_counter() + warm
    while time.perf_counter() < t_end:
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
    err = lambda tr: max(float(np.max(np.abs(getattr(tr, n) - ref[:, i]))) for i, n in enumerate(NAMES))  # noqa: E731
    t_ex, tr_ex = timed(lambda: ph.simulate(PARAMS, STATE, t, method="exact"))
    t_nu, tr_nu = timed(lambda: ph.simulate(PARAMS, STATE, t, method="numerical"))
    rhs = rhs_eq56(PARAMS)
    y0 = state_vector(STATE, "incompressible")
    rows = []
    for label, kw in (
        ("rtol=1e-10 (default atol 1e-6)", dict(rtol=1e-10)),
        ("rtol=1e-10, atol=1e-8", dict(rtol=1e-10, atol=1e-8)),
        ("rtol=1e-10, atol=1e-9", dict(rtol=1e-10, atol=1e-9)),
        ("rtol=atol=1e-10", dict(rtol=1e-10, atol=1e-10)),
        ("rtol=atol=1e-12", dict(rtol=1e-12, atol=1e-12)),
    ):
        tb, sol = timed(lambda kw=kw: solve_ivp(rhs, (0.0, t[-1]), y0, method="DOP853", t_eval=t, **kw), repeat=9)
        rows.append((f"solve_ivp DOP853 {label} on eq56", tb, float(np.max(np.abs(sol.y.T - ref)))))
    print(f"case: generic incompressible, two periods (T = {2 * period:.4g}), {t.size} samples")
    print(f"{'method':<56}{'time [ms]':>11}{'max error':>12}")
    print(f"{'simulate, exact (Jacobi elliptic internal motion)':<56}{1e3 * t_ex:>11.3f}{err(tr_ex):>12.2e}")
    print(f"{'simulate, numerical (DOP853 internal, rtol 1e-12)':<56}{1e3 * t_nu:>11.3f}{err(tr_nu):>12.2e}")
    for label, tb, eb in rows:
        print(f"{label:<56}{1e3 * tb:>11.3f}{eb:>12.2e}")
    same_tol = rows[3][1]
    good = [tb for label, tb, eb in rows if "rtol=1e-10" in label and eb <= 1e-8]
    print(
        f"speed-up of exact over DOP853: {same_tol / t_ex:.1f}x over rtol=atol=1e-10, "
        f"{min(good) / t_ex:.1f}x over the fastest rtol=1e-10 run with error <= 1e-8, "
        f"{rows[0][1] / t_ex:.1f}x over scipy's default atol (whose error is {rows[0][2]:.0e})"
    )

    t_long = np.linspace(0.0, 200 * period, 2000)
    tl, tr_long = timed(lambda: ph.simulate(PARAMS, STATE, t_long, method="exact"))
    e = tr_long.energy
    print(
        f"horizon x100 (2,000 samples over {200 * period:.4g}): {1e3 * tl:.2f} ms ({tl / t_ex:.2f}x the short run), "
        f"max relative energy error {float(np.max(np.abs(e - e[0]) / abs(e[0]))):.1e}"
    )

    rng = np.random.default_rng(0)
    for n, samples in ((1, 2000), (100, 200), (10_000, 20)):
        states = [
            replace(
                STATE, u=STATE.u + 0.2 * rng.normal(), p_lam=STATE.p_lam + 0.3 * rng.normal(), lam=0.3 + rng.random()
            )
            for _ in range(n)
        ]
        tt = np.linspace(0.0, 2 * period, samples)
        tb, _ = timed(lambda s=states, tt=tt: ph.simulate_batch(PARAMS, s, tt), repeat=3, warm=0.0)
        rate = n * samples / tb
        print(f"simulate_batch N = {n:>6}, {samples:>5} samples each: {1e3 * tb:9.1f} ms, {rate:12,.0f} samples/s")


if __name__ == "__main__":
    main()
