"""Bad input: a ValueError that names the parameter and its allowed range; never NaN."""

from __future__ import annotations

import math

import numpy as np
import pytest

import physics as ph

from .helpers import GENERIC_PARAMS, GENERIC_STATE


@pytest.mark.parametrize("field", ["m", "R", "I"])
@pytest.mark.parametrize("value", [0.0, -1.0, math.nan, math.inf, "abc"])
def test_params_positive_finite(field: str, value: object) -> None:
    with pytest.raises(ValueError, match=rf"^{field} must"):
        ph.Params(**{field: value})


@pytest.mark.parametrize("field", ["kappa", "sigma"])
def test_params_potentials(field: str) -> None:
    with pytest.raises(ValueError, match=rf"{field}2 must be finite"):
        ph.Params(**{field: (0.0, math.nan, 0.0)})
    with pytest.raises(ValueError, match=rf"{field} must have exactly three"):
        ph.Params(**{field: (0.0, 1.0)})


def test_params_frozen() -> None:
    p = ph.Params()
    with pytest.raises(AttributeError):
        p.m = 2.0  # type: ignore[misc]


def test_state_rejects_nonfinite() -> None:
    with pytest.raises(ValueError, match="p_u must be finite"):
        ph.State(u=1.0, v=0.0, alpha=0.0, p_u=math.nan, p_v=0.0, p_alpha=0.0)


def test_unknown_model() -> None:
    with pytest.raises(ValueError, match="model must be one of"):
        ph.simulate(GENERIC_PARAMS, GENERIC_STATE, [0.0, 1.0], model="rigid")


@pytest.mark.parametrize(
    "times, message",
    [
        ([0.0, 1.0, 1.0], "strictly increasing"),
        ([1.0, 0.0], "strictly increasing"),
        ([0.0, math.nan], "finite"),
        ([0.0, math.inf], "finite"),
        ([], "non-empty"),
        ([[0.0, 1.0]], "1-D"),
    ],
)
def test_bad_times(times: list, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        ph.simulate(GENERIC_PARAMS, GENERIC_STATE, times)


@pytest.mark.parametrize("lam", [0.0, -0.3])
def test_incompressible_needs_positive_lambda(lam: float) -> None:
    with pytest.raises(ValueError, match="lam must be > 0"):
        ph.simulate(GENERIC_PARAMS, GENERIC_STATE.replace(lam=lam), [0.0, 1.0])


def test_pole_with_infinite_barrier() -> None:
    s = ph.State(u=0.0, v=0.0, alpha=0.0, p_u=1.0, p_v=0.3, p_alpha=0.0)
    with pytest.raises(ValueError, match="infinite barrier"):
        ph.simulate(ph.Params(), s, [0.0, 1.0], model="gyroscope")
    with pytest.raises(ValueError, match="infinite"):
        ph.hamiltonian(ph.Params(), s, "gyroscope")


def test_start_at_regular_pole_is_fine() -> None:
    """At a pole whose barrier numerator vanishes (p_v = p_alpha = 0) the state is regular."""
    s = ph.State(u=0.0, v=0.4, alpha=0.0, p_u=1.0, p_v=0.0, p_alpha=0.0)
    traj = ph.simulate(ph.Params(), s, np.linspace(0.0, 3.0, 31), model="gyroscope")
    exact = np.stack([np.sin(traj.t) * math.cos(0.4), np.sin(traj.t) * math.sin(0.4), np.cos(traj.t)], 1)
    assert np.max(np.abs(traj.position - exact)) < 1e-12


def test_singular_motion_is_value_error_with_time() -> None:
    params = ph.Params(sigma=(0.0, -0.5, 0.0))
    s = ph.State(u=1.2, v=0, alpha=0, p_u=0.3, p_v=0.1, p_alpha=0.2, beta=0, lam=0.6, p_beta=0.1, p_lam=0.3)
    with pytest.raises(ValueError) as err:
        ph.simulate(params, s, np.linspace(0.0, 5.0, 11))
    e = err.value
    assert isinstance(e, ph.SingularMotion)
    assert "collapses into lambda = 0" in str(e) and f"{e.t:.6g}"[:5] in str(e)
    assert np.all(np.isfinite(e.trajectory.lam))


def test_no_nan_anywhere_in_regular_output() -> None:
    traj = ph.simulate(GENERIC_PARAMS, GENERIC_STATE, np.linspace(-3, 3, 61))
    for name, arr in traj.as_dict().items():
        assert np.all(np.isfinite(arr)), name
    assert np.all(np.isfinite(traj.energy)) and np.all(np.isfinite(traj.position))


def test_rtol_range() -> None:
    with pytest.raises(ValueError, match="rtol must lie in"):
        ph.simulate(GENERIC_PARAMS, GENERIC_STATE, [0.0, 1.0], rtol=0.5)
