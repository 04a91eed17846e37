"""Writing trajectories to files (.csv, .json, .npz), shared by the CLI and the viewer.

Columns: t,u,v,alpha,beta,lam,p_u,p_v,p_alpha,p_beta,p_lam,pos_x,pos_y,pos_z,energy (angles
in radians, pos_* the Cartesian point on the sphere of radius R). The paper's x = -cos u
is not a column (it would clash with pos_x).
"""

from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np

import physics as ph

__all__ = ["EXPORT_COLUMNS", "FORMATS", "read_trajectory", "trajectory_bytes", "trajectory_columns", "write_trajectory"]

EXPORT_COLUMNS = (
    "t", "u", "v", "alpha", "beta", "lam", "p_u", "p_v", "p_alpha", "p_beta", "p_lam",
    "pos_x", "pos_y", "pos_z", "energy",
)  # fmt: skip
FORMATS = (".csv", ".json", ".npz")


def trajectory_columns(traj: ph.Trajectory) -> dict[str, np.ndarray]:
    """The export columns of a trajectory, in order."""
    cols = {name: np.asarray(getattr(traj, name)) for name in ph.trajectory.COLUMNS}
    pos = traj.position
    cols.update(pos_x=pos[:, 0], pos_y=pos[:, 1], pos_z=pos[:, 2], energy=traj.energy)
    return {k: cols[k] for k in EXPORT_COLUMNS}


def _format_of(path: str | Path) -> str:
    suffix = Path(path).suffix.lower()
    if suffix not in FORMATS:
        raise ValueError(f"output file must end in one of {', '.join(FORMATS)}, got {str(path)!r}")
    return suffix


def trajectory_bytes(traj: ph.Trajectory, fmt: str, meta: dict[str, object] | None = None) -> bytes:
    """The file content for ``fmt`` (".csv", ".json" or ".npz"); ``meta`` goes into the
    JSON/NPZ metadata (and a leading comment-free CSV stays plain: header row + data)."""
    if fmt not in FORMATS:
        raise ValueError(f"format must be one of {FORMATS}, got {fmt!r}")
    cols = trajectory_columns(traj)
    if fmt == ".csv":
        data = np.column_stack(list(cols.values()))
        buf = io.StringIO()
        buf.write(",".join(EXPORT_COLUMNS) + "\n")
        np.savetxt(buf, data, delimiter=",", fmt="%.17g")
        return buf.getvalue().encode()
    if fmt == ".json":
        doc = {"meta": meta or {}, "columns": list(EXPORT_COLUMNS), "data": {k: v.tolist() for k, v in cols.items()}}
        return json.dumps(doc).encode()
    buf_b = io.BytesIO()
    np.savez(buf_b, **cols, meta=np.array(json.dumps(meta or {})))
    return buf_b.getvalue()


def write_trajectory(traj: ph.Trajectory, path: str | Path, meta: dict[str, object] | None = None) -> Path:
    """Write ``traj`` to ``path``; the format follows the extension."""
    path = Path(path)
    content = trajectory_bytes(traj, _format_of(path), meta)
    path.write_bytes(content)
    return path


def read_trajectory(path: str | Path) -> dict[str, np.ndarray]:
    """Read a file written by :func:`write_trajectory` back into columns."""
    fmt = _format_of(path)
    if fmt == ".csv":
        with open(path, encoding="utf-8") as f:
            header = f.readline().strip().split(",")
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        return {name: data[:, i] for i, name in enumerate(header)}
    if fmt == ".json":
        doc = json.loads(Path(path).read_text(encoding="utf-8"))
        return {k: np.asarray(doc["data"][k], dtype=float) for k in doc["columns"]}
    with np.load(path) as z:
        return {k: np.asarray(z[k]) for k in EXPORT_COLUMNS}
