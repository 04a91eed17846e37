"""Presets as data: every shipped file loads, is feasible and integrates; broken files fail clearly."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import physics as ph
from app.presets import PRESET_DIR, PresetError, list_presets, load_preset, preset_to_toml

EXPECTED = {"paper", "geodesic", "kappa", "deforming", "breathing", "pole"}


def test_shipped_presets() -> None:
    assert set(list_presets()) == EXPECTED and list_presets()[0] == "paper"


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_preset_loads_is_feasible_and_integrates(name: str) -> None:
    p = load_preset(name)
    assert p.title and len(p.explanation) > 80
    params, state = p.setup.build()  # raises if infeasible
    c = ph.constants(params, state, p.setup.model)
    assert ph.translational_feasibility(params, c.C1sq, state.p_v, state.p_alpha).ok
    if p.setup.model == "incompressible":
        assert ph.internal_feasibility(params, c.C5sq, state.p_alpha, state.p_beta).ok
    traj = ph.simulate(params, state, p.setup.times(200), p.setup.model)
    assert len(traj) == 200 and np.all(np.isfinite(traj.position))
    e0 = ph.hamiltonian(params, state, p.setup.model)
    assert np.max(np.abs(traj.energy - e0)) < 1e-9 * max(1.0, abs(e0))


def test_paper_preset_is_the_papers_case() -> None:
    s = load_preset("paper").setup
    _, state = s.build()
    assert state.u == pytest.approx(np.pi / 2) and state.v == pytest.approx(np.pi / 6)
    assert state.p_u == pytest.approx(1.0) and state.p_alpha == pytest.approx(np.sqrt(3))
    assert s.t_start == pytest.approx(-np.pi / 4)


def test_pole_preset_passes_through_the_pole() -> None:
    s = load_preset("pole").setup
    params, state = s.build()
    assert ph.hamiltonian(params, state, "gyroscope") > 0
    from physics.hamiltonian import pole_numerators

    _, n_south = pole_numerators(params, state.p_v, state.p_alpha)
    assert n_south == 0.0  # (p_v - p_alpha)^2 = 0: the orbit reaches u = pi


def test_breathing_preset_is_bounded() -> None:
    s = load_preset("breathing").setup
    params, state = s.build()
    traj = ph.simulate(params, state, s.times(400), "incompressible")
    assert traj.lam.max() < 1.0 and traj.lam.min() > 0.5  # between two turning points
    assert np.any(np.diff(np.sign(traj.p_lam)) != 0)


def test_round_trip_through_toml(tmp_path: Path) -> None:
    p = load_preset("breathing")
    f = tmp_path / "b.toml"
    f.write_text(preset_to_toml(p.setup, p.title, p.explanation, body_size=0.05))
    q = load_preset(f)
    assert q.setup == p.setup and q.title == p.title and q.body_size == 0.05


@pytest.mark.parametrize(
    "text, message",
    [
        (
            'title = "x"\nexplanation = "y"\nmodel = "gyroscope"\n[constants]\nC3 = "fast"\n',
            "key 'constants.C3' must be a number",
        ),
        ('title = "x"\nexplanation = "y"\nmodel = "rigid"\n', "key 'model' must be 'gyroscope' or 'incompressible'"),
        ('title = "x"\nexplanation = "y"\nmodel = "gyroscope"\n[constants]\nC9 = 1\n', "unknown key 'constants.C9'"),
        ('title = "x"\nmodel = "gyroscope"\n', "key 'explanation' must be a string"),
        (
            'title = "x"\nexplanation = "y"\nmodel = "gyroscope"\n[constants]\nm = -1\n',
            "m = -1 is outside the allowed range",
        ),
        ("title = [", "not valid TOML"),
        ('title = "x"\nexplanation = "y"\nmodel = "gyroscope"\n[constants]\nC3 = 1\nsplit = 0.5\n', "not both"),
    ],
)
def test_broken_preset_names_file_key_and_expectation(tmp_path: Path, text: str, message: str) -> None:
    f = tmp_path / "broken.toml"
    f.write_text(text)
    with pytest.raises(PresetError) as err:
        load_preset(f)
    assert str(f) in str(err.value) and message in str(err.value)


def test_presets_command_lists_titles() -> None:
    out = subprocess.run([sys.executable, "-m", "app.cli", "presets"], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0
    for name in EXPECTED:
        assert name in out.stdout and load_preset(name).title in out.stdout


def test_preset_dir_holds_only_presets() -> None:
    assert all(p.suffix == ".toml" for p in PRESET_DIR.iterdir())
