"""Scene geometry without a server: the drawn body is the paper's phi = L D R^-1 through E."""

from __future__ import annotations

import math

import numpy as np
import pytest

import physics as ph
from app.geometry import (
    body_axes,
    ellipse_points,
    graticule,
    great_circle,
    material_points_local,
    quat_from_matrix,
    sphere_mesh,
)
from physics.frames import frame

CASES = [
    (1.0, 0.3, 0.4, 0.2, 0.7),
    (2.4, -1.1, -2.0, 1.3, 0.05),
    (0.2, 2.0, 3.5, -0.4, 1.4),
]


@pytest.mark.parametrize("u, v, alpha, beta, lam", CASES)
def test_ellipse_in_tangent_plane(u, v, alpha, beta, lam) -> None:  # type: ignore[no-untyped-def]
    R, eps = 1.7, 0.05
    pts = ellipse_points(u, v, alpha, beta, lam, eps, R=R, n=64)
    X = ph.position(u, v, R)
    n = X / R
    assert np.max(np.abs((pts - X) @ n)) < 1e-14  # (pts - X) is tangent at X


@pytest.mark.parametrize("u, v, alpha, beta, lam", CASES)
def test_semi_axes_along_L_rotated_frame(u, v, alpha, beta, lam) -> None:  # type: ignore[no-untyped-def]
    """Every outline point satisfies (x / (eps e^lam))^2 + (y / (eps e^-lam))^2 = 1 in the
    coordinates along a1 = L(alpha) E_1, a2 = L(alpha) E_2, and the material points at
    angles beta and beta + pi/2 are the ends of the two semi-axes."""
    eps = 0.1
    X = ph.position(u, v)
    s = np.linspace(0.0, 2 * np.pi, 64, endpoint=False)
    pts = ellipse_points(u, v, alpha, beta, lam, eps, n=64) - X
    E1, E2, _ = frame(u, v)
    a1 = math.cos(alpha) * E1 + math.sin(alpha) * E2
    a2 = -math.sin(alpha) * E1 + math.cos(alpha) * E2
    x, y = pts @ a1, pts @ a2
    assert np.max(np.abs((x / (eps * math.exp(lam))) ** 2 + (y / (eps * math.exp(-lam))) ** 2 - 1)) < 1e-12
    ends = material_points_local(beta, lam, eps, [beta, beta + math.pi / 2])
    assert ends[0] == pytest.approx([eps * math.exp(lam), 0.0], abs=1e-15)
    assert ends[1] == pytest.approx([0.0, eps * math.exp(-lam)], abs=1e-15)
    ba1, ba2, ba3 = body_axes(u, v, alpha)
    assert np.allclose(ba1, a1) and np.allclose(ba2, a2) and np.allclose(ba3, -X)
    assert s.size == len(pts)


@pytest.mark.parametrize("lam", [0.0, 0.5, 2.0])
def test_area_is_pi_eps_squared(lam: float) -> None:
    """Incompressible: det phi = 1, so the image of the disc of radius eps has area pi eps^2."""
    eps = 0.2
    u, v = 1.1, 0.4
    pts = ellipse_points(u, v, 0.7, -0.3, lam, eps, n=4096)
    E1, E2, _ = frame(u, v)
    d = pts - ph.position(u, v)
    x, y = d @ E1, d @ E2
    area = 0.5 * abs(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))  # shoelace
    # polygon inscribed in the ellipse: relative deficit 1 - sin(2 pi / n) / (2 pi / n) ~ 4e-7
    assert area == pytest.approx(math.pi * eps**2, rel=1e-6)


def test_material_points_move_with_R_beta() -> None:
    """A material point xi of the reference disc is drawn at eps E L(alpha) D(lam) R(beta)^-1 xi:
    changing beta moves it along the ellipse, and R(beta) xi stays where xi was at beta = 0."""
    lam, eps = 0.6, 1.0
    s0 = 0.3
    for beta in (0.0, 0.4, 1.9):
        p = material_points_local(beta, lam, eps, [s0])[0]
        expected = np.diag([math.exp(lam), math.exp(-lam)]) @ ph.frames.rotation(-beta) @ [math.cos(s0), math.sin(s0)]
        assert p == pytest.approx(expected, abs=1e-15)
        # rotating the material point by beta undoes R(beta)^-1
        q = material_points_local(beta, lam, eps, [s0 + beta])[0]
        assert q == pytest.approx(material_points_local(0.0, lam, eps, [s0])[0], abs=1e-15)


def test_body_frame_matches_physics_body_frame() -> None:
    """The drawn outline is e_A xi^A with e_A = E_B phi^B_A of physics.body_frame."""
    u, v, alpha, beta, lam, eps = 1.3, -0.2, 0.9, 0.5, 0.4, 0.1
    e1, e2 = ph.body_frame(u, v, alpha, beta, lam)
    s = np.linspace(0, 2 * np.pi, 16, endpoint=False)
    want = ph.position(u, v) + eps * (np.cos(s)[:, None] * e1 + np.sin(s)[:, None] * e2)
    got = ellipse_points(u, v, alpha, beta, lam, eps, n=16)
    assert np.max(np.abs(got - want)) < 1e-15


def test_quaternion_rotates_local_axes() -> None:
    a1, a2, a3 = body_axes(1.2, 0.5, 0.8)
    q = quat_from_matrix(np.stack([a1, a2, a3], axis=1))
    w, x, y, z = q
    Rq = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )
    assert np.allclose(Rq @ [1, 0, 0], a1) and np.allclose(Rq @ [0, 1, 0], a2) and np.allclose(Rq @ [0, 0, 1], a3)
    assert abs(np.linalg.norm(q) - 1) < 1e-15


def test_graticule_every_30_degrees_on_sphere() -> None:
    g = graticule(R=2.0, step_deg=30.0, n=96)
    for key, segs in g.items():
        assert np.allclose(np.linalg.norm(segs.reshape(-1, 3), axis=1), 2.0), key
    z = g["parallels"].reshape(-1, 3)[:, 2] / 2.0
    lat = np.degrees(np.arcsin(np.clip(z, -1, 1)))
    assert sorted(set(np.round(lat, 6))) == [-60.0, -30.0, 30.0, 60.0]
    assert np.allclose(g["equator"][..., 2], 0.0)
    lon = np.degrees(np.arctan2(g["meridians"][..., 1], g["meridians"][..., 0])) % 360
    off_pole = np.linalg.norm(g["meridians"][..., :2], axis=-1) > 1e-6
    assert sorted(set(np.round(lon[off_pole], 6)) - {0.0}) == [30.0 * k for k in range(1, 12)]


def test_sphere_mesh_radius_and_reference_circle() -> None:
    m = sphere_mesh(1.5)
    assert np.allclose(np.linalg.norm(m.vertices, axis=1), 1.5)
    gc = great_circle(0.4, R=1.0)
    pts = gc.reshape(-1, 3)
    normal = np.array([-math.sin(0.4), math.cos(0.4), 0.0])  # the meridian plane v = 0.4
    assert np.max(np.abs(pts @ normal)) < 1e-15
