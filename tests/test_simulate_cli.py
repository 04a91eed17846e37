"""geodetics simulate: formats round-trip, the paper preset agrees with x(t), bad options fail cleanly."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from app.export import EXPORT_COLUMNS, read_trajectory
from app.presets import load_preset
from physics.paper import x_geodetic


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "app.cli", "simulate", *args], capture_output=True, text=True, timeout=300
    )


@pytest.mark.parametrize("ext", [".csv", ".json", ".npz"])
def test_round_trip_and_paper_x_of_t(tmp_path: Path, ext: str) -> None:
    out = tmp_path / f"paper{ext}"
    res = _run("--preset", "paper", "--out", str(out))
    assert res.returncode == 0, res.stderr
    cols = read_trajectory(out)
    assert list(cols) == list(EXPORT_COLUMNS)
    t = cols["t"]
    # defaults: 500 samples over one period from the preset's t_start (-pi/4, the table's first column)
    assert t.size == 500 and t[0] == pytest.approx(-math.pi / 4) and t[-1] - t[0] == pytest.approx(math.pi)
    x = -np.cos(cols["u"])
    assert np.max(np.abs(x - x_geodetic(t))) < 1e-8  # eq82c, t = 0 at the equator as in the paper's table
    r = np.sqrt(cols["pos_x"] ** 2 + cols["pos_y"] ** 2 + cols["pos_z"] ** 2)
    assert np.max(np.abs(r - 1.0)) < 1e-15
    assert np.max(np.abs(cols["energy"] - 2.0)) < 1e-12  # E = 2 (section 6)
    assert np.all(cols["lam"] == 0) and np.all(cols["beta"] == 0)  # the gyroscope model


def test_all_formats_hold_the_same_numbers(tmp_path: Path) -> None:
    files = [tmp_path / f"a{ext}" for ext in (".csv", ".json", ".npz")]
    for f in files:
        assert _run("--preset", "deforming", "--samples", "50", "--out", str(f)).returncode == 0
    a, b, c = (read_trajectory(f) for f in files)
    for k in EXPORT_COLUMNS:
        assert np.array_equal(a[k], b[k]) and np.array_equal(b[k], c[k]), k  # %.17g and JSON floats are exact
    meta = json.loads(files[1].read_text())["meta"]
    assert meta["preset"] == "deforming" and meta["model"] == "incompressible"


def test_overrides_and_window(tmp_path: Path) -> None:
    f = tmp_path / "g.csv"
    res = _run("--preset", "paper", "--C3", "0", "--t-start", "0", "--t-end", "1", "--samples", "11", "--out", str(f))
    assert res.returncode == 0, res.stderr
    cols = read_trajectory(f)
    assert cols["t"] == pytest.approx(np.linspace(0, 1, 11))
    assert np.allclose(cols["p_alpha"], 0.0)  # C3 = 0: the geodesic
    assert np.allclose(-np.cos(cols["u"]), np.sin(cols["t"]), atol=1e-12)  # eq82b from the equator
    f2 = tmp_path / "i.csv"
    res = _run(
        "--preset",
        "paper",
        "--model",
        "incompressible",
        "--lam0",
        "1.0",
        "--C4",
        "0.2",
        "--samples",
        "20",
        "--t-start",
        "0",
        "--out",
        str(f2),
    )
    assert res.returncode == 0, res.stderr
    assert read_trajectory(f2)["lam"][0] == pytest.approx(1.0)


def test_preset_from_file(tmp_path: Path) -> None:
    text = load_preset("kappa").path.read_text().replace("C3 = 1.0", "C3 = 0.8")
    p = tmp_path / "mine.toml"
    p.write_text(text)
    f = tmp_path / "k.npz"
    assert _run("--preset", str(p), "--samples", "10", "--out", str(f)).returncode == 0
    assert read_trajectory(f)["p_alpha"][0] == pytest.approx(0.8)


@pytest.mark.parametrize(
    "args, message",
    [
        (["--preset", "nope"], "unknown preset 'nope'"),
        (["--t-start", "1", "--t-end", "0"], "must be greater than --t-start"),
        (["--C2", "3"], "no real motion"),
        (["--samples", "1"], "--samples must be at least 2"),
        (["--samples", "abc"], "invalid int value"),
        (["--C3", "99"], "outside the allowed range"),
        (["--t-end", "nan"], "must be finite"),
    ],
)
def test_bad_options_one_line_nonzero(tmp_path: Path, args: list[str], message: str) -> None:
    res = _run(*args, "--out", str(tmp_path / "x.csv"))
    assert res.returncode != 0
    assert message in res.stderr and res.stderr.count("\n") == 1, res.stderr
    assert "Traceback" not in res.stderr and not (tmp_path / "x.csv").exists()


def test_bad_extension(tmp_path: Path) -> None:
    res = _run("--out", str(tmp_path / "x.txt"))
    assert res.returncode == 2 and "--out must end in one of .csv, .json, .npz" in res.stderr


def test_method_option_exact_and_numerical_agree(tmp_path: Path) -> None:
    """--method picks the internal solver; the file's meta says which ran, and the two agree
    to the integrator's accuracy (rtol 1e-12 over one period: ~1e-11, bar 1e-9)."""
    out = {}
    for method in ("exact", "numerical"):
        f = tmp_path / f"{method}.json"
        res = _run("--preset", "deforming", "--samples", "80", "--method", method, "--out", str(f))
        assert res.returncode == 0, res.stderr
        assert json.loads(f.read_text())["meta"]["method"].startswith(method)
        out[method] = read_trajectory(f)
    for k in ("u", "v", "alpha", "beta", "lam", "p_lam"):
        assert np.max(np.abs(out["exact"][k] - out["numerical"][k])) < 1e-9, k
    res = _run("--preset", "deforming", "--method", "rk4", "--out", str(tmp_path / "x.csv"))
    assert res.returncode == 2 and "--method" in res.stderr
