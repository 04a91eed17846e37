"""physics/ is pure numerics: importing it loads no drawing or serving library."""

from __future__ import annotations

import subprocess
import sys


def test_import_physics_loads_no_viser_trimesh_matplotlib() -> None:
    code = (
        "import sys, physics, physics.paper, physics.reference\n"
        "bad = [m for m in ('viser', 'trimesh', 'matplotlib') if m in sys.modules]\n"
        "print(','.join(bad))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "", f"import physics loaded: {out.stdout.strip()}"


def test_physics_never_imports_app() -> None:
    from pathlib import Path

    root = Path(__file__).resolve().parents[1] / "physics"
    for path in root.glob("*.py"):
        text = path.read_text()
        assert "from app" not in text and "import app" not in text, path.name
