"""Issue 10, class 6: shapes, files and directions at extreme sizes stay right.

Every shape keeps all its triangles, outward, from 1e-300 to 1e300; read_mesh drops the
triangles it documents as dropped and refuses a file with none left; circle fits take
directions of any length; the Doppler factor and apparent velocity of a point next to
the observer are those of the limit, not 1/gamma; aberration is right at every speed, down
to |beta| = 1e-300.
"""

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import relcourse as rc
from relcourse import mesh_files, shapes

EPS = np.finfo(float).eps
SIZES = [4e-300, 1e-200, 1e-81, 1e-20, 1.0, 1e20, 1e155, 1e200, 1e299]


def _unit(mesh, size):
    return mesh.vertices / size


def _closed_and_outward(mesh, size):
    """Watertight (every edge shared by two triangles) and outward (positive volume)."""
    f = mesh.faces
    e = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
    _, counts = np.unique(e, axis=0, return_counts=True)
    v = _unit(mesh, size)
    p = v[f]
    vol = np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2])).sum() / 6
    return counts, vol


@pytest.mark.parametrize("size", SIZES)
def test_every_shape_keeps_every_triangle_at_every_size(size):
    ref = {
        "sphere": shapes.sphere(1.0, n_theta=8, n_phi=12),
        "cone": shapes.cone(1.0, 2.0, n_u=12, n_v=4),
        "torus": shapes.torus(2.0, 0.5, n_u=12, n_v=8),
        "cube": shapes.cube(1.0, subdivisions=2),
        "icosahedron": shapes.icosahedron(1.0, subdivisions=2),
    }
    got = {
        "sphere": shapes.sphere(size, n_theta=8, n_phi=12),
        "cone": shapes.cone(size, 2.0 * size, n_u=12, n_v=4),
        "torus": shapes.torus(2.0 * size, 0.5 * size, n_u=12, n_v=8),
        "cube": shapes.cube(size, subdivisions=2),
        "icosahedron": shapes.icosahedron(size, subdivisions=2),
    }
    for name, m in got.items():
        r = ref[name]
        assert m.n_faces == r.n_faces > 0, name
        np.testing.assert_array_equal(m.faces, r.faces)          # same triangles, same order
        np.testing.assert_allclose(m.vertices / size, r.vertices, rtol=4 * EPS, atol=4 * EPS)
        counts, vol = _closed_and_outward(m, size)
        assert vol > 0, name
        if name in ("cube", "icosahedron"):   # (the grids' seams repeat vertices)
            assert np.all(counts == 2), name


def test_extreme_aspect_ratios_keep_their_triangles_and_orientation():
    for R, h in ((1e-200, 1.0), (1.0, 1e-200), (1e300, 1e-300)):
        k = shapes.cone(R, h, n_u=8, n_v=3)
        assert k.n_faces > 0
        assert k.n_faces == 2 * (k.grid_shape[0] - 1) * 8 - 2 * 8   # only the fans dropped
        v = k.vertices / np.max(np.abs(k.vertices), axis=0)
        p = v[k.faces]
        assert np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2])).sum() > 0


def test_sizes_too_small_for_their_centre_raise():
    with pytest.raises(ValueError, match=r"^radius: .*too small to be resolved"):
        shapes.sphere(1e-12, center=(1.0, 0, 0))
    with pytest.raises(ValueError, match=r"^side: .*too small"):
        shapes.cube(1e-17, center=(0, 0, 1.0))
    with pytest.raises(ValueError, match=r"^radius: must be >= 1e-300"):
        shapes.sphere(1e-310)
    with pytest.raises(ValueError, match=r"^radius: magnitude must be <= 1e\+300"):
        shapes.icosahedron(1e305)


def test_apparent_shapes_at_extreme_sizes_scale_exactly():
    # the apparent map is homogeneous: scaling the body, a and t_obs by s scales the image
    m1 = rc.Inertial([0.7, 0.2, 0.0], a=[0.0, 3.0, 0.0])
    base = rc.apparent(shapes.sphere(1.0, n_theta=6, n_phi=8), m1, 2.0)
    for s in (2.0**-900, 2.0**-300, 2.0**300, 2.0**900):
        ms = rc.Inertial([0.7, 0.2, 0.0], a=[0.0, 3.0 * s, 0.0])
        seen = rc.apparent(shapes.sphere(s, n_theta=6, n_phi=8), ms, 2.0 * s)
        np.testing.assert_allclose(seen.vertices / s, base.vertices, rtol=16 * EPS)
        np.testing.assert_allclose(seen.doppler, base.doppler, rtol=16 * EPS)


# --------------------------------------------------------------------------- files
def _write_obj(path, vertices, faces):
    lines = [f"v {float(x)!r} {float(y)!r} {float(z)!r}" for x, y, z in vertices]
    lines += ["f " + " ".join(str(i + 1) for i in f) for f in faces]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_read_mesh_refuses_a_file_of_degenerate_triangles(tmp_path):
    v = [(0, 0, 0), (1, 0, 0), (2, 0, 0), (0, 0, 0)]
    p = _write_obj(tmp_path / "flat.obj", v, [(0, 1, 2), (0, 1, 3), (1, 2, 3)])
    with pytest.raises(ValueError, match="contains no triangles"):
        mesh_files.read_mesh(p)


def test_read_mesh_drops_zero_area_triangles_and_keeps_the_others(tmp_path):
    v = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (2, 0, 0), (1e-300, 0, 0)]
    faces = [(0, 1, 2), (0, 1, 3), (0, 4, 1), (1, 2, 4)]   # 2nd collinear, 3rd collinear
    m = mesh_files.read_mesh(_write_obj(tmp_path / "mixed.obj", v, faces))
    assert m.faces.tolist() == [[0, 1, 2], [1, 2, 4]]
    # tiny and huge but proper triangles are kept
    for s in (1e-200, 1e200):
        m = mesh_files.read_mesh(_write_obj(tmp_path / "s.obj", np.array(v[:3]) * s,
                                            [(0, 1, 2)]))
        assert m.n_faces == 1


def test_read_mesh_refuses_non_finite_coordinates(tmp_path):
    p = tmp_path / "nan.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n")
    with pytest.raises(ValueError, match="NaN, infinite"):
        mesh_files.read_mesh(p)


# --------------------------------------------------------------------------- directions
@settings(max_examples=100, deadline=None)
@given(log_len=st.floats(-300, 300), w=st.floats(0.01, 1.5), k=st.integers(3, 40))
def test_fit_circle_on_sky_takes_directions_of_any_length(log_len, w, k):
    chi = 2 * np.pi * np.arange(k) / k
    d = np.stack([np.sin(w) * np.cos(chi), np.sin(w) * np.sin(chi),
                  np.full(k, np.cos(w))], axis=1)
    lengths = 10.0**log_len * np.linspace(1, 3, k)[:, None]
    axis, radius, dev = rc.fit_circle_on_sky(d * lengths)
    assert radius == pytest.approx(w, abs=1e-12) and dev < 1e-12
    np.testing.assert_allclose(axis, [0, 0, 1], atol=1e-12)


def test_camera_and_sky_functions_at_extreme_lengths():
    for s in (1e-300, 1e300):
        cam = rc.PinholeCamera([s, 0, 0], up=[0, 0, s], fov_deg=90)
        assert cam.forward.tolist() == [1.0, 0.0, 0.0]
        u, v = cam.project([[2 * s, -s, 0.5 * s]])
        assert (float(u[0]), float(v[0])) == pytest.approx((0.5, 0.25))
        np.testing.assert_allclose(rc.sky_direction([[3 * s, 0, 4 * s]]), [[0.6, 0, 0.8]])
        assert float(rc.angular_separation([s, 0, 0], [s, s, 0])) == pytest.approx(np.pi / 4)


@pytest.mark.parametrize("d", [1e-154, 1e-200, 1e-300, 5e-324])
def test_doppler_and_apparent_velocity_right_next_to_the_observer(d):
    # the issue: within ~1e-154 of the observer D came out as 1/gamma. A point on the x
    # axis just behind (approaching) or ahead (receding) of the observer has the on-axis
    # values sqrt((1 +- b)/(1 -+ b)) and b/(1 -+ b).
    b = 0.6
    for side, D, v in ((-1, np.sqrt(1.6 / 0.4), b / (1 - b)), (1, np.sqrt(0.4 / 1.6),
                                                                b / (1 + b))):
        m = rc.Inertial([b, 0, 0], a=[side * d, 0, 0])
        assert float(rc.doppler_factor(m, [0, 0, 0], 0.0)) == pytest.approx(D, rel=8 * EPS)
        va = rc.apparent_velocity(m, [0, 0, 0], 0.0)
        np.testing.assert_allclose(va, [v, 0, 0], rtol=8 * EPS)
        mb = rc.BornRigid(1.0, v0=b, x0=[side * d, 0, 0])
        assert float(rc.doppler_factor(mb, [0, 0, 0], 0.0)) == pytest.approx(D, rel=8 * EPS)


@pytest.mark.parametrize("speed", [1e-300, 1e-200, 1e-160, 1.1881116556258015e-158, 1e-155,
                                   1e-150, 1e-8, 0.6, 1 - 1e-12])
@pytest.mark.parametrize("u", [[0.1, 0.0, -1.0], [-1.0, 0.2, 0.3], [0.0, 1.0, 0.0]])
def test_aberration_at_every_speed(speed, u):
    """aberrate against the boosted null vector k = (1, u) written out here, from tiny
    speeds (|beta|^2 subnormal or zero: the direction must not move by more than rounding;
    hypothesis found a 1e-8 error at |beta| = 1.2e-158) to near c."""
    beta = speed * np.array([np.sqrt(3) / 2, 0.0, 0.5])
    u = np.array(u) / np.linalg.norm(u)
    n, D = rc.aberrate(u, beta, return_doppler=True)
    # the lab-frame null vector of a photon along u in the moving frame (a boost by -beta,
    # gamma - 1 and gamma |beta| kept apart). 1 - |beta|^2 is that of the rounded
    # components, exactly (Fractions): near c it is not 1 - speed^2, and D depends on it
    # to 1e-4 at |beta| = 1 - 1e-12
    omb2 = float(1 - sum(Fraction(float(x)) ** 2 for x in beta))
    b = np.linalg.norm(beta / speed) * speed
    bhat = (beta / speed) / np.linalg.norm(beta / speed)
    g = 1 / np.sqrt(omb2)
    c = bhat @ u
    k0 = g * (1 + b * c)
    k = u + ((g - 1) * c + g * b) * bhat
    assert float(D) == pytest.approx(k0, rel=8 * EPS)
    np.testing.assert_allclose(n, k / np.linalg.norm(k), rtol=0, atol=16 * EPS * g)
