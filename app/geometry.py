"""Scene geometry of the viewer, as plain numpy (no server): sphere, graticule, body, trail.

Conventions: +z is up (the north pole u = 0); quaternions are (w, x, y, z), as viser
expects. The body is drawn in the tangent plane at X: the image of the disc of radius eps
under e_A = E_B phi^B_A, phi = L(alpha) D(lam) R(beta)^-1 (physics.frames). Its local
frame (a1, a2, a3) has a1 = L(alpha) E_1 (the long axis, semi-axis eps e^lam),
a2 = L(alpha) E_2 (semi-axis eps e^-lam) and a3 = a1 x a2 = -n.
"""

from __future__ import annotations

import numpy as np
import trimesh
from numpy.typing import ArrayLike, NDArray

from physics.frames import frame

__all__ = [
    "body_axes",
    "disc_mesh",
    "ellipse_points",
    "graticule",
    "great_circle",
    "material_points_local",
    "quat_from_matrix",
    "sphere_mesh",
    "time_colors",
]

Array = NDArray[np.float64]


def sphere_mesh(R: float = 1.0, subdivisions: int = 4) -> trimesh.Trimesh:
    """An icosphere of radius R (trimesh)."""
    return trimesh.creation.icosphere(subdivisions=subdivisions, radius=R)


def _polyline_segments(points: Array) -> Array:
    """(N, 3) points -> (N - 1, 2, 3) segments."""
    return np.stack([points[:-1], points[1:]], axis=1)


def graticule(R: float = 1.0, step_deg: float = 30.0, n: int = 96) -> dict[str, Array]:
    """Parallels and meridians every ``step_deg`` degrees as (N, 2, 3) segment arrays:
    keys "parallels" (without the equator), "equator", "meridians" (the prime meridian
    v = 0 under "prime")."""
    s = np.linspace(0.0, 2 * np.pi, n + 1)
    parallels, meridians = [], []
    for lat in np.arange(-90.0 + step_deg, 90.0, step_deg):
        if abs(lat) < 1e-9:
            continue
        u = np.radians(90.0 - lat)
        pts = R * np.stack([np.sin(u) * np.cos(s), np.sin(u) * np.sin(s), np.full_like(s, np.cos(u))], 1)
        parallels.append(_polyline_segments(pts))
    eq = R * np.stack([np.cos(s), np.sin(s), np.zeros_like(s)], 1)
    uu = np.linspace(0.0, np.pi, n // 2 + 1)
    for lon in np.arange(step_deg, 360.0, step_deg):
        v = np.radians(lon)
        pts = R * np.stack([np.sin(uu) * np.cos(v), np.sin(uu) * np.sin(v), np.cos(uu)], 1)
        meridians.append(_polyline_segments(pts))
    prime = R * np.stack([np.sin(uu), np.zeros_like(uu), np.cos(uu)], 1)
    return {
        "parallels": np.concatenate(parallels),
        "equator": _polyline_segments(eq),
        "meridians": np.concatenate(meridians),
        "prime": _polyline_segments(prime),
    }


def great_circle(v0: float, R: float = 1.0, n: int = 180) -> Array:
    """The meridian great circle through longitudes v0 and v0 + pi, (n, 2, 3) segments."""
    s = np.linspace(0.0, 2 * np.pi, n + 1)
    pts = R * np.stack([np.sin(s) * np.cos(v0), np.sin(s) * np.sin(v0), np.cos(s)], 1)
    return _polyline_segments(pts)


def body_axes(u: ArrayLike, v: ArrayLike, alpha: ArrayLike) -> tuple[Array, Array, Array]:
    """(a1, a2, a3): a1 = L(alpha) E_1, a2 = L(alpha) E_2, a3 = a1 x a2 = -n; shapes (..., 3)."""
    E1, E2, n = frame(u, v)
    a = np.asarray(alpha, dtype=float)[..., None]
    a1 = np.cos(a) * E1 + np.sin(a) * E2
    a2 = -np.sin(a) * E1 + np.cos(a) * E2
    return a1, a2, -n


def quat_from_matrix(Rm: ArrayLike) -> Array:
    """Unit quaternions (w, x, y, z), w >= 0, of rotation matrices (..., 3, 3), vectorised
    (Shepperd's method: of the four forms, each element takes the best-conditioned one)."""
    m = np.asarray(Rm, dtype=float)
    m00, m11, m22 = m[..., 0, 0], m[..., 1, 1], m[..., 2, 2]
    tr = m00 + m11 + m22
    d21, d02, d10 = m[..., 2, 1] - m[..., 1, 2], m[..., 0, 2] - m[..., 2, 0], m[..., 1, 0] - m[..., 0, 1]
    s01, s02, s12 = m[..., 0, 1] + m[..., 1, 0], m[..., 0, 2] + m[..., 2, 0], m[..., 1, 2] + m[..., 2, 1]
    s0 = 2.0 * np.sqrt(np.maximum(1.0 + tr, 1e-300))
    s1 = 2.0 * np.sqrt(np.maximum(1.0 + m00 - m11 - m22, 1e-300))
    s2 = 2.0 * np.sqrt(np.maximum(1.0 + m11 - m00 - m22, 1e-300))
    s3 = 2.0 * np.sqrt(np.maximum(1.0 + m22 - m00 - m11, 1e-300))
    forms = np.stack(
        [
            np.stack([0.25 * s0, d21 / s0, d02 / s0, d10 / s0], -1),
            np.stack([d21 / s1, 0.25 * s1, s01 / s1, s02 / s1], -1),
            np.stack([d02 / s2, s01 / s2, 0.25 * s2, s12 / s2], -1),
            np.stack([d10 / s3, s02 / s3, s12 / s3, 0.25 * s3], -1),
        ],
        axis=-2,
    )
    pick = np.where(tr > 0, 0, np.where((m00 > m11) & (m00 > m22), 1, np.where(m11 > m22, 2, 3)))
    q = np.take_along_axis(forms, pick[..., None, None], axis=-2)[..., 0, :]
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return q * np.where(q[..., :1] < 0, -1.0, 1.0)


def material_points_local(beta: float, lam: float, eps: float, angles: ArrayLike) -> Array:
    """Images of the material points eps (cos s, sin s) of the reference disc, in the
    body's local (a1, a2) coordinates: eps D(lam) R(beta)^-1 (cos s, sin s); shape (k, 2)."""
    s = np.asarray(angles, dtype=float) - beta
    return eps * np.stack([np.exp(lam) * np.cos(s), np.exp(-lam) * np.sin(s)], axis=-1)


def ellipse_points(
    u: float,
    v: float,
    alpha: float,
    beta: float,
    lam: float,
    eps: float,
    R: float = 1.0,
    n: int = 64,
    lift: float = 0.0,
) -> Array:
    """The body outline in R^3: X + eps E phi (cos s, sin s), s on n points, (n, 3). ``lift``
    moves it along the outward normal (drawn a little above the surface)."""
    a1, a2, a3 = body_axes(u, v, alpha)
    loc = material_points_local(beta, lam, eps, np.linspace(0.0, 2 * np.pi, n, endpoint=False))
    n_out = -a3
    X = R * n_out * (1.0 + lift)
    return X + loc[:, :1] * a1 + loc[:, 1:] * a2


def disc_mesh(n: int = 48) -> tuple[Array, NDArray[np.int32]]:
    """A unit disc in the local (x, y) plane as a triangle fan: (vertices, faces)."""
    s = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    verts = np.concatenate([[[0.0, 0.0, 0.0]], np.stack([np.cos(s), np.sin(s), np.zeros(n)], 1)])
    faces = np.array([[0, 1 + i, 1 + (i + 1) % n] for i in range(n)], dtype=np.int32)
    return verts, faces


def time_colors(t: ArrayLike, t0: float, t1: float) -> Array:
    """RGB colours (uint8, (..., 3)) along a time ramp from t0 (blue) to t1 (magenta)."""
    t = np.asarray(t, dtype=float)
    f = np.clip((t - t0) / max(t1 - t0, 1e-12), 0.0, 1.0)[..., None]
    c0, c1 = np.array([20.0, 60.0, 230.0]), np.array([240.0, 40.0, 120.0])
    return (c0 + f * (c1 - c0)).astype(np.uint8)
