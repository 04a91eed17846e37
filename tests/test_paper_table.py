"""The section 6 table: reproduced by the gyroscope model, and the closed forms eq82c/eq83/eq84."""

from __future__ import annotations

import math

import numpy as np
import pytest

import physics as ph
from physics.paper import (
    PAPER_DIGITS,
    PAPER_PARAMS,
    PAPER_TABLE,
    PAPER_TIMES,
    alpha_pm,
    paper_state,
    v_pm,
    x_geodetic,
)


@pytest.fixture(scope="module")
def table_traj() -> ph.Trajectory:
    return ph.simulate(PAPER_PARAMS, paper_state(), PAPER_TIMES, model="gyroscope")


@pytest.mark.parametrize("row", ["x", "v", "alpha"])
def test_table_row_to_last_printed_digit(table_traj: ph.Trajectory, row: str) -> None:
    got = {"x": table_traj.x, "v": np.degrees(table_traj.v), "alpha": np.degrees(table_traj.alpha)}[row]
    printed = np.array(PAPER_TABLE[row])
    rounded = np.round(got, PAPER_DIGITS[row]) + 0.0  # + 0.0 turns -0.0 into 0.0
    assert np.array_equal(rounded, printed), f"{row}: computed {got} rounds to {rounded}, paper prints {printed}"


def test_notes_values_three_decimals(table_traj: ph.Trajectory) -> None:
    # the physics notes give the table to three decimals: 0.3536, 22.208, 40.893
    assert np.round(table_traj.x[1], 4) == -0.3536
    assert np.round(np.degrees(table_traj.v[1]), 3) == 22.208
    assert np.round(np.degrees(table_traj.alpha[1]), 3) == -40.893


def test_x_matches_eq82c_to_1e8() -> None:
    t = np.linspace(-math.pi / 4, 3 * math.pi / 4, 401)
    traj = ph.simulate(PAPER_PARAMS, paper_state(), t, model="gyroscope")
    assert np.max(np.abs(traj.x - x_geodetic(t))) < 1e-8


def _halves() -> tuple[ph.Trajectory, ph.Trajectory]:
    t1 = np.linspace(-math.pi / 4, math.pi / 4, 201)
    t2 = np.linspace(math.pi / 4, 3 * math.pi / 4, 201)
    return (
        ph.simulate(PAPER_PARAMS, paper_state(), t1, model="gyroscope"),
        ph.simulate(PAPER_PARAMS, paper_state(), t2, model="gyroscope"),
    )


def _interior(traj: ph.Trajectory) -> np.ndarray:
    # eq83/eq84 contain sqrt(1 - 4 x^2): at the turning points x = +/- 1/2 a rounding of
    # 1e-16 in x moves them by ~1e-8, so compare where 1 - 4 x^2 > 1e-6 (there the
    # rounding contributes < 1e-12) and check the turning points on their own
    return 1.0 - 4.0 * traj.x**2 > 1e-6


def test_v_matches_eq83_on_both_halves() -> None:
    # first half t in [-pi/4, pi/4]: v_+ with v0 = 0; second half: v_- with v0 = 0 (the paper's constants)
    tr1, tr2 = _halves()
    for traj, sign in ((tr1, +1), (tr2, -1)):
        m = _interior(traj)
        assert np.max(np.abs(traj.v[m] - v_pm(traj.x[m], sign))) < 1e-8
        assert np.abs(traj.v[[0, -1]]).max() < 1e-8  # both halves start and end on the meridian v = 0


def test_alpha_matches_eq84_on_both_halves() -> None:
    # (t0, alpha0) = (0, 0) on the first half and (0, pi) on the second, as the paper states
    tr1, tr2 = _halves()
    for traj, sign, a0 in ((tr1, +1, 0.0), (tr2, -1, math.pi)):
        m = _interior(traj)
        assert np.max(np.abs(traj.alpha[m] - alpha_pm(traj.x[m], sign, alpha0=a0))) < 1e-8
    assert tr1.alpha[[0, -1]] == pytest.approx([-math.pi / 2, math.pi / 2], abs=1e-8)
    assert tr2.alpha[[0, -1]] == pytest.approx([math.pi / 2, 3 * math.pi / 2], abs=1e-8)


def test_paper_constants() -> None:
    c = ph.constants(PAPER_PARAMS, paper_state(), "gyroscope")
    assert (c.A1, c.A2, c.A3) == pytest.approx((1.0, 0.0, 4.0), abs=1e-15)
    assert c.C1 == pytest.approx(1.0, abs=1e-15)
    assert c.C3 == pytest.approx(math.sqrt(3.0), abs=1e-15)
    assert c.energy == pytest.approx(2.0, abs=1e-15)  # E = 1/2 + 3/2 (section 6)
    assert c.split == pytest.approx(0.25, abs=1e-15)


def test_alpha_turns_once_per_loop() -> None:
    t = np.linspace(0.0, math.pi, 101)  # one period pi
    traj = ph.simulate(PAPER_PARAMS, paper_state(), t, model="gyroscope")
    assert traj.alpha[-1] - traj.alpha[0] == pytest.approx(2 * math.pi, abs=1e-12)
    assert np.all(np.diff(traj.alpha) > 0)  # "rotating all the time in the same direction"
