"""geodetics table: the paper's numbers, and every format parses back."""

from __future__ import annotations

import csv
import io
import json
import math
import re
import subprocess
import sys

import numpy as np
import pytest

from app.presets import load_preset
from app.table import paper_table, preset_table, render
from physics.paper import PAPER_TABLE


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "app.cli", *args], capture_output=True, text=True, timeout=120)


def test_paper_numbers_against_printed() -> None:
    t = paper_table()
    for row in ("x", "v", "alpha"):
        assert t.reproduces(row), row
        # the printed values are rounded to 2 (x) or 1 (v, alpha) decimals: half a unit of the last digit
        assert t.deviation(row) <= {"x": 0.005, "v": 0.05, "alpha": 0.05}[row] + 1e-12
    assert t.rows["v"][1] == pytest.approx(22.2076543, abs=1e-6)  # arctan(sqrt(1/2)/sqrt 3) in degrees
    assert t.rows["alpha"][1] == pytest.approx(-40.8933946, abs=1e-6)


def test_text_output_has_both_columns_and_deviation() -> None:
    out = _run("table")
    assert out.returncode == 0, out.stderr
    text = out.stdout
    assert "-pi/4" in text and "3pi/4" in text
    assert "22.208" in text and "22.2" in text and "-40.893" in text
    assert text.count("reproduced to the printed digits: yes") == 3


def test_csv_parses_back() -> None:
    out = _run("table", "--format", "csv")
    rows = list(csv.reader(io.StringIO(out.stdout)))
    t = [float(x) for x in rows[0][1:]]
    assert t == pytest.approx([k * math.pi / 8 for k in range(-2, 7)], abs=1e-15)
    by_label = {r[0]: [float(x) for x in r[1:]] for r in rows[1:]}
    assert by_label["x = -cos u (paper)"] == list(PAPER_TABLE["x"])
    assert by_label["v [deg]"] == pytest.approx([0, 22.208, 30, 22.208, 0, -22.208, -30, -22.208, 0], abs=6e-4)


def test_markdown_parses_back() -> None:
    out = _run("table", "--format", "markdown")
    lines = [ln for ln in out.stdout.splitlines() if ln.startswith("| ")]
    header = [c.strip() for c in lines[0].strip("|").split("|")]
    assert header[1:] == ["-pi/4", "-pi/8", "0", "pi/8", "pi/4", "3pi/8", "pi/2", "5pi/8", "3pi/4"]
    cells = {c[0]: c[1:] for c in ([x.strip() for x in ln.strip("|").split("|")] for ln in lines[1:])}
    assert [float(x) for x in cells["alpha [deg] (paper)"]] == list(PAPER_TABLE["alpha"])
    assert float(cells["alpha [deg]"][5]) == pytest.approx(139.107, abs=6e-4)
    assert len(re.findall("reproduced to the printed digits: yes", out.stdout)) == 3


def test_json_parses_back() -> None:
    doc = json.loads(_run("table", "--format", "json").stdout)
    assert doc["printed"]["v"] == list(PAPER_TABLE["v"])
    assert np.allclose(doc["computed"]["x"], [0.5 * math.sin(2 * t) for t in doc["t"]], atol=1e-12)  # eq82c
    assert all(doc["reproduced_to_printed_digits"].values())


def test_preset_table_has_no_paper_column() -> None:
    out = _run("table", "--preset", "kappa", "--format", "json")
    doc = json.loads(out.stdout)
    assert "printed" not in doc and len(doc["t"]) == 9
    period = load_preset("kappa").setup.period()
    assert doc["t"][-1] - doc["t"][0] == pytest.approx(period, rel=1e-12)
    t = preset_table(load_preset("pole"))
    assert render(t, "markdown").count("(paper)") == 0


def test_unknown_preset_is_one_line_error() -> None:
    out = _run("table", "--preset", "nope")
    assert out.returncode == 2
    assert out.stderr.count("\n") == 1 and "unknown preset 'nope'" in out.stderr and "Traceback" not in out.stderr
