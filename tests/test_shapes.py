"""relcourse.shapes: meshes are what they claim, bad input is refused, and the apparent
mesh agrees with the per-point engine, a brute-force light-cone solve and the paper's
closed forms (eqs. 15, 16)."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.optimize import brentq

import relcourse as rc
from relcourse import shapes
from relcourse.shapes import Mesh


def signed_volume(m):
    p = m.vertices[m.faces]
    return np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2])).sum() / 6.0


def face_normals(m):
    p = m.vertices[m.faces]
    return np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), p.mean(axis=1)


def brute_emission(beta, a, xp, t_obs):
    """t_em from scipy's brentq on t_obs - t - |x(t)| with x(t) built from scratch."""
    beta, a, xp = (np.asarray(v, float) for v in (beta, a, xp))
    b2 = beta @ beta
    if b2 > 0:
        g = 1 / np.sqrt(1 - b2)
        par = (xp @ beta) / b2 * beta
        x0 = a + (xp - par) + par / g
    else:
        x0 = a + xp

    def f(t):
        return t_obs - t - np.linalg.norm(x0 + beta * t)

    lo = t_obs - 1.0
    while f(lo) <= 0:
        lo = t_obs - 2 * (t_obs - lo)
    t = brentq(f, lo, t_obs, xtol=1e-14, rtol=1e-15) if f(t_obs) < 0 else t_obs
    return t, x0 + beta * t


# ----------------------------------------------------------------- Mesh validation
@pytest.mark.parametrize(
    "kwargs, param",
    [
        ({"vertices": np.zeros((0, 3))}, "vertices"),
        ({"vertices": []}, "vertices"),
        ({"vertices": np.zeros((3, 2))}, "vertices"),
        ({"vertices": [0.0, 0.0, 0.0]}, "vertices"),
        ({"vertices": np.zeros((2, 2, 3))}, "vertices"),
        ({"vertices": np.eye(3), "faces": [[0, 1, 3]]}, "faces"),
        ({"vertices": np.eye(3), "faces": [[0, 1, -1]]}, "faces"),
        ({"vertices": np.eye(3), "faces": [[0, 1, 2, 0]]}, "faces"),
        ({"vertices": np.eye(3), "faces": [[0, 1, 1]]}, "faces"),
        ({"vertices": np.eye(3), "faces": [[0.0, 1.5, 2.0]]}, "faces"),
        ({"vertices": np.eye(3), "faces": [["a", "b", "c"]]}, "faces"),
        ({"vertices": np.eye(3), "edges": [[0, 3]]}, "edges"),
        ({"vertices": np.eye(3), "edges": [[2, 2]]}, "edges"),
        ({"vertices": np.eye(3), "edges": [0, 1]}, "edges"),
        ({"vertices": np.eye(3), "grid_shape": (2, 2)}, "grid_shape"),
        ({"vertices": np.eye(3), "grid_shape": "ab"}, "grid_shape"),
        ({"vertices": np.eye(3), "uv": np.zeros((2, 2))}, "uv"),
        ({"vertices": np.eye(3), "name": 3}, "name"),
    ],
)
def test_mesh_rejects_bad_input_naming_the_parameter(kwargs, param):
    with pytest.raises(ValueError, match=param):
        Mesh(**kwargs)


def test_mesh_nonfinite_vertices_are_a_relativity_error():
    with pytest.raises(rc.RelativityError, match="vertices"):
        Mesh([[0.0, np.nan, 0.0]])
    with pytest.raises(rc.RelativityError, match="vertices"):
        Mesh([[0.0, np.inf, 0.0]])


def test_mesh_accepts_integral_floats_and_stores_read_only_arrays():
    m = Mesh(np.eye(3), faces=[[0.0, 1.0, 2.0]], edges=[[0, 1]], name="t")
    assert m.faces.dtype.kind == "i" and m.faces.tolist() == [[0, 1, 2]]
    assert m.n_vertices == 3 and m.n_faces == 1 and m.n_edges == 1
    for arr in (m.vertices, m.faces, m.edges):
        with pytest.raises(ValueError):
            arr[0, 0] = 5
    pt = Mesh([[0.0, 0.0, 0.0]])  # a single point (fig. 2) is a mesh without connectivity
    assert pt.faces.shape == (0, 3) and pt.edges.shape == (0, 2)


def test_mesh_copies_its_input():
    v = np.eye(3)
    m = Mesh(v, faces=[[0, 1, 2]])
    v[0, 0] = 7.0
    assert m.vertices[0, 0] == 1.0


def test_with_vertices_keeps_connectivity_and_checks_shape():
    c = shapes.cube(subdivisions=2)
    moved = c.with_vertices(c.vertices * 2)
    assert moved.faces is c.faces and moved.edges is c.edges
    assert np.array_equal(moved.vertices, 2 * c.vertices)
    with pytest.raises(ValueError, match="vertices"):
        c.with_vertices(c.vertices[:-1])
    with pytest.raises(rc.RelativityError, match="vertices"):
        c.with_vertices(np.full(c.vertices.shape, np.inf))
    gappy = c.vertices.copy()
    gappy[0] = np.nan
    assert np.isnan(c.with_vertices(gappy).vertices[0]).all()  # invisible points allowed


def test_translated_scaled_and_grid():
    s = shapes.sphere(1.0, n_theta=6, n_phi=8)
    t = s.translated([1, 2, 3])
    assert np.allclose(t.vertices - s.vertices, [1, 2, 3])
    assert np.allclose(s.scaled(2.5).vertices, 2.5 * s.vertices)
    with pytest.raises(ValueError, match="factor"):
        s.scaled(0.0)
    with pytest.raises(ValueError, match="offset"):
        s.translated([1, 2])
    g = s.as_grid()
    assert g.shape == (7, 9, 3)
    assert np.array_equal(g[2, 3], s.vertices[2 * 9 + 3])
    assert s.as_grid(np.arange(s.n_vertices)).shape == (7, 9)
    with pytest.raises(ValueError, match="grid_shape"):
        shapes.cube().as_grid()
    with pytest.raises(ValueError, match="values"):
        s.as_grid(np.arange(3))


def test_unique_edges_of_a_plain_cube():
    c = shapes.cube(subdivisions=0)
    # 12 cube edges + one diagonal per square face
    assert c.unique_edges().shape == (18, 2)


def test_concatenate_offsets_indices():
    a, b = shapes.cube(subdivisions=0), shapes.icosahedron()
    both = shapes.concatenate([a, b], name="pair")
    assert both.name == "pair"
    assert np.array_equal(both.faces[a.n_faces:], b.faces + a.n_vertices)
    assert np.array_equal(both.vertices[both.edges[a.n_edges:]], b.vertices[b.edges])
    with pytest.raises(ValueError, match="meshes"):
        shapes.concatenate([])
    with pytest.raises(ValueError, match=r"meshes\[1\]"):
        shapes.concatenate([a, "b"])


# ----------------------------------------------------------------- constructors
@pytest.mark.parametrize("param", ["standard", "paper"])
def test_sphere_is_a_sphere(param):
    c = np.array([1.0, -2.0, 0.5])
    s = shapes.sphere(2.0, center=c, n_theta=20, n_phi=30, parametrisation=param)
    assert s.grid_shape == (21, 31)
    assert np.allclose(np.linalg.norm(s.vertices - c, axis=1), 2.0, rtol=0, atol=1e-14)
    th, ph = s.uv.T
    if param == "standard":
        expect = np.stack([np.sin(th) * np.cos(ph), np.sin(th) * np.sin(ph), np.cos(th)], 1)
    else:  # the paper's eq. (3)
        expect = np.stack([np.sin(th) * np.sin(ph), np.sin(th) * np.cos(ph), np.cos(th)], 1)
    assert np.allclose(s.vertices, c + 2.0 * expect, atol=1e-14)
    # closed and outward: every face normal points away from the centre
    n, centroid = face_normals(s.translated(-c))
    assert np.all(np.einsum("ij,ij->i", n, centroid) > 0)
    # inscribed polyhedron: volume below 4/3 pi r^3 and converging to it
    v1 = signed_volume(s.translated(-c))
    v2 = signed_volume(shapes.sphere(2.0, n_theta=80, n_phi=120, parametrisation=param))
    exact = 4 / 3 * np.pi * 8
    assert v1 < v2 < exact and exact - v2 < 0.2 * (exact - v1)


def test_torus_distances_and_volume():
    t = shapes.torus(2.0, 0.5, center=(0, 0, 1), n_u=90, n_v=60)
    x, y, z = (t.vertices - [0, 0, 1]).T
    assert np.allclose(np.hypot(np.hypot(x, y) - 2.0, z), 0.5, atol=1e-14)
    # the tube centre line is the circle rho = 2 in the plane z = 0 (relative)
    assert np.allclose(np.hypot(x, y).min(), 1.5) and np.allclose(np.hypot(x, y).max(), 2.5)
    # inscribed polyhedron: below 2 pi^2 R r^2, off by about ((2pi/n_u)^2 + (2pi/n_v)^2)/6
    vol, exact = signed_volume(t.translated([0, 0, -1])), 2 * np.pi**2 * 2.0 * 0.25
    assert 0 < exact - vol < 1.2 * exact * ((2 * np.pi / 90) ** 2 + (2 * np.pi / 60) ** 2) / 6
    n, centroid = face_normals(t.translated([0, 0, -1]))
    ring = centroid.copy()
    rho = np.hypot(ring[:, 0], ring[:, 1])
    core = np.stack([2 * ring[:, 0] / rho, 2 * ring[:, 1] / rho, 0 * rho], 1)
    assert np.all(np.einsum("ij,ij->i", n, centroid - core) > 0)  # outward from the tube


def test_cone_is_a_closed_pyramid_with_the_exact_volume():
    R, h, nu = 1.5, 2.0, 12
    k = shapes.cone(R, h, center=(0, 0, 0), n_u=nu, n_v=5)
    z = k.vertices[:, 2]
    rho = np.hypot(k.vertices[:, 0], k.vertices[:, 1])
    base = np.isclose(z, -h / 2)
    assert np.all(rho[base] <= R + 1e-14)
    assert np.allclose(rho[~base], R * (h / 2 - z[~base]) / h, atol=1e-14)  # lateral surface
    assert z.max() == h / 2
    # the triangulated cone is exactly a pyramid over the regular n_u-gon
    polygon = nu / 2 * R**2 * np.sin(2 * np.pi / nu)
    assert signed_volume(k) == pytest.approx(polygon * h / 3, rel=1e-12)


@pytest.mark.parametrize("sub", [0, 1, 4])
def test_cube_faces_edges_and_volume(sub):
    side, c = 2.0, np.array([0.5, 0.0, -1.0])
    m = sub + 1
    cb = shapes.cube(side, center=c, subdivisions=sub)
    rel = cb.vertices - c
    assert np.allclose(np.abs(rel).max(axis=1), side / 2)  # every vertex on the surface
    assert cb.n_vertices == (m + 1) ** 3 - (m - 1) ** 3
    assert cb.n_edges == 12 * m and cb.n_faces == 12 * m * m
    seg = cb.vertices[cb.edges]
    assert np.allclose(np.linalg.norm(seg[:, 1] - seg[:, 0], axis=1), side / m)
    on_edge = np.isclose(np.abs(seg - c), side / 2).sum(axis=2)
    assert np.all(on_edge >= 2)  # both ends on a cube edge (two coordinates at +-l/2)
    assert signed_volume(cb.translated(-c)) == pytest.approx(side**3, rel=1e-12)
    n, centroid = face_normals(cb.translated(-c))
    assert np.all(np.einsum("ij,ij->i", n, centroid) > 0)


@pytest.mark.parametrize("sub", [0, 2])
def test_icosahedron_is_regular(sub):
    l = 1.0
    ico = shapes.icosahedron(edge_length=l, center=(1, 1, 1), subdivisions=sub)
    v = ico.vertices - 1.0
    m = sub + 1
    seg = v[ico.edges]
    assert ico.n_edges == 30 * m
    assert np.allclose(np.linalg.norm(seg[:, 1] - seg[:, 0], axis=1), l / m)
    # volume of the regular icosahedron, 5/12 (3 + sqrt 5) l^3 (a standard formula)
    assert signed_volume(ico.translated([-1, -1, -1])) == pytest.approx(
        5 / 12 * (3 + np.sqrt(5)) * l**3, rel=1e-12
    )
    if sub == 0:
        assert ico.n_vertices == 12 and ico.n_faces == 20
        # every corner has five neighbours at distance l, and all faces are equilateral
        d = np.linalg.norm(v[:, None] - v[None], axis=-1)
        assert np.all((np.abs(d - l) < 1e-12).sum(axis=1) == 5)
        tri = v[ico.faces]
        sides = np.linalg.norm(tri - np.roll(tri, 1, axis=1), axis=2)
        assert np.allclose(sides, l)
        assert np.allclose(np.linalg.norm(v, axis=1), np.linalg.norm(v, axis=1)[0])
        assert len(v) - 30 + 20 == 2  # Euler
    else:
        assert ico.n_faces == 20 * m * m
        assert ico.n_vertices == 10 * m * m + 2  # V - E + F = 2 with E = 30 m^2


def test_icosahedron_radius_is_the_circumradius():
    ico = shapes.icosahedron(radius=3.0)
    assert np.allclose(np.linalg.norm(ico.vertices, axis=1), 3.0)


def test_graph_surface_and_lines():
    g = shapes.graph_surface(lambda x, y: np.sin(x) * y, (-np.pi, np.pi), (-1, 1), nx=7, ny=5)
    x, y, z = g.vertices.T
    assert np.allclose(z, np.sin(x) * y) and g.grid_shape == (7, 5)
    assert np.allclose(g.as_grid()[:, 0, 0], np.linspace(-np.pi, np.pi, 7))
    flat = shapes.graph_surface(lambda x, y: 1.0, nx=2, ny=2)
    assert np.all(flat.vertices[:, 2] == 1.0)
    ln = shapes.line_segment([0, 0, -10], [0, 0, 10], n=201)
    assert np.allclose(np.diff(ln.vertices[:, 2]), 0.1) and ln.vertices[-1, 2] == 10.0
    c = shapes.circle(2.0, center=(1, 0, 0), normal=(1, 1, 0), n=40)
    rel = c.vertices - [1, 0, 0]
    assert np.allclose(np.linalg.norm(rel, axis=1), 2.0)
    assert np.allclose(rel @ np.array([1, 1, 0]), 0.0)
    assert c.n_edges == 40 and set(c.edges.ravel()) == set(range(40))


@pytest.mark.parametrize(
    "call, param",
    [
        (lambda: shapes.sphere(0.0), "radius"),
        (lambda: shapes.sphere(-1.0), "radius"),
        (lambda: shapes.sphere(1.0, n_phi=2), "n_phi"),
        (lambda: shapes.sphere(1.0, n_theta=1), "n_theta"),
        (lambda: shapes.sphere(1.0, n_theta=2.5), "n_theta"),
        (lambda: shapes.sphere(1.0, parametrisation="mine"), "parametrisation"),
        (lambda: shapes.sphere(1.0, center=(0, 0)), "center"),
        (lambda: shapes.circle(0.0), "radius"),
        (lambda: shapes.circle(1.0, n=2), "n"),
        (lambda: shapes.circle(1.0, normal=(0, 0, 0)), "normal"),
        (lambda: shapes.line_segment([0, 0, 0], [0, 0, 0]), "end"),
        (lambda: shapes.line_segment([0, 0, 0], [1, 0, 0], n=1), "n"),
        (lambda: shapes.torus(1.0, 1.0), "major"),
        (lambda: shapes.torus(1.0, -0.5), "minor"),
        (lambda: shapes.torus(2.0, 0.5, n_v=2), "n_v"),
        (lambda: shapes.cone(-1.0, 1.0), "radius"),
        (lambda: shapes.cone(1.0, 0.0), "height"),
        (lambda: shapes.cone(1.0, 1.0, n_u=2), "n_u"),
        (lambda: shapes.cube(0.0), "side"),
        (lambda: shapes.cube(1.0, subdivisions=-1), "subdivisions"),
        (lambda: shapes.icosahedron(0.0), "radius"),
        (lambda: shapes.icosahedron(edge_length=-1.0), "edge_length"),
        (lambda: shapes.graph_surface(3.0), "f"),
        (lambda: shapes.graph_surface(lambda x, y: x, (1, -1)), "x_range"),
        (lambda: shapes.graph_surface(lambda x, y: x, (0, 1), (0, 0)), "y_range"),
        (lambda: shapes.graph_surface(lambda x, y: np.log(x), (-1, 1)), "f"),
        (lambda: shapes.graph_surface(lambda x, y: x, nx=1), "nx"),
    ],
)
def test_degenerate_parameters_are_refused(call, param):
    with pytest.raises(ValueError, match=rf"^{param}:"):
        call()


# ----------------------------------------------------------------- apparent
def test_apparent_sphere_equals_per_point_engine_and_brute_force():
    m = rc.Inertial([0.45, -0.45, 0.9 / np.sqrt(2)], a=[1.0, 2.0, -3.0])
    s = shapes.sphere(2.0, n_theta=12, n_phi=16)
    seen = rc.apparent(s, m, -4.0)
    assert seen.faces is s.faces and seen.grid_shape == s.grid_shape and seen.source is s
    rng = np.random.default_rng(1)
    for k in rng.choice(s.n_vertices, 25, replace=False):
        xp = s.vertices[k]
        assert np.allclose(seen.vertices[k], rc.apparent_position(m, xp, -4.0), atol=1e-13)
        t_em, x_em = brute_emission(m.beta, m.a, xp, -4.0)
        assert seen.t_em[k] == pytest.approx(t_em, abs=1e-11)
        assert np.allclose(seen.vertices[k], x_em, atol=1e-11)
    solved = rc.apparent(s, m, -4.0, method="solve")
    assert np.allclose(solved.vertices, seen.vertices, atol=1e-11)


def test_apparent_doppler_from_the_apparent_directions():
    # D = 1/(gamma (1 - n . beta)), n = -x_app/|x_app|, computed here from scratch
    beta = np.array([0.6, 0.0, 0.0])
    m = rc.Inertial(beta, a=[0.0, 1.0, 0.0])
    s = shapes.sphere(0.5, n_theta=10, n_phi=12)
    seen = rc.apparent(s, m, 2.0)
    n = -seen.vertices / np.linalg.norm(seen.vertices, axis=1)[:, None]
    D = np.sqrt(1 - 0.36) / (1 - n @ beta)
    assert np.allclose(seen.doppler, D, rtol=1e-12)
    assert np.allclose(seen.doppler, rc.doppler_factor(m, s.vertices, 2.0), rtol=1e-14)
    assert np.allclose(seen.delay, np.linalg.norm(seen.vertices, axis=1), rtol=1e-12)
    assert seen.visible.all() and seen.t_obs == 2.0 and seen.motion is m


@pytest.mark.parametrize("t_obs", [-7.0, -1.0, 0.0, 0.5, 6.0])
def test_apparent_sphere_matches_paper_eq_15(t_obs):
    # Eq. (15) (erratum 8, PASS): x-component for a = 0, beta along x, paper's angles
    b, r = 0.7, 2.0
    s = shapes.sphere(r, n_theta=16, n_phi=24, parametrisation="paper")
    seen = rc.apparent(s, rc.Inertial([b, 0, 0]), t_obs)
    th, ph = s.uv.T
    q = np.sqrt(1 - b * b)
    ss = np.sin(th) * np.sin(ph)
    x15 = (t_obs * b + q * r * ss
           - b * np.sqrt(q * q * r * r + b * t_obs * (2 * r * ss * q + b * t_obs))) / (1 - b * b)
    assert np.allclose(seen.vertices[:, 0], x15, atol=1e-12)
    assert np.allclose(seen.vertices[:, 1:], s.vertices[:, 1:], atol=1e-14)
    if t_obs == 0.0:  # eq. (16)
        assert np.allclose(seen.vertices[:, 0], (r * ss - r * b) / q, atol=1e-12)


def test_apparent_with_visibility_horizon_gives_nan_and_visible_false():
    # A user-defined motion whose points with y > 0 only become visible at t_obs > 0.
    beta = np.array([0.5, 0.0, 0.0])
    wl = rc.Worldline(
        lambda xp, t: xp + np.multiply.outer(t, beta) + [3.0, 0.0, 0.0],
        lambda xp, t: np.zeros_like(xp) + beta,
        first_visible=lambda xp: np.where(xp[..., 1] > 0, 0.0, -np.inf),
    )
    s = shapes.sphere(1.0, n_theta=6, n_phi=8)
    seen = rc.apparent(s, wl, -1.0)
    hidden = s.vertices[:, 1] > 0
    assert np.array_equal(seen.visible, ~hidden)
    assert np.isnan(seen.vertices[hidden]).all() and np.isnan(seen.doppler[hidden]).all()
    assert np.isnan(seen.t_em[hidden]).all()
    assert np.isfinite(seen.vertices[~hidden]).all()
    for k in np.flatnonzero(~hidden)[:5]:
        t_em, x_em = brute_emission(beta, [3.0, 0, 0], s.vertices[k], -1.0)
        assert seen.t_em[k] == pytest.approx(t_em, abs=1e-10)
        assert np.allclose(seen.vertices[k], x_em, atol=1e-10)


def test_apparent_born_rigid_matches_the_engine():
    m = rc.BornRigid(0.5, v0=0.3, x0=(2.0, 0.0, 0.0))
    s = shapes.sphere(1.0, n_theta=8, n_phi=12)
    for t_obs in (-1.0, 0.0, 3.0):
        seen = rc.apparent(s, m, t_obs)
        ref = rc.apparent_position(m, s.vertices, t_obs)
        assert np.array_equal(np.isnan(seen.vertices), np.isnan(ref))
        assert np.allclose(seen.vertices[seen.visible], ref[seen.visible], atol=1e-12)
        assert np.allclose(seen.doppler, rc.doppler_factor(m, s.vertices, t_obs),
                           equal_nan=True)
        vis = seen.visible
        x = m.position(s.vertices[vis], seen.t_em[vis])  # light-cone condition
        assert np.allclose(x, seen.vertices[vis], atol=1e-10)
        assert np.allclose(t_obs - seen.t_em[vis], np.linalg.norm(x, axis=1), atol=1e-10)


def test_apparent_rejects_bad_input():
    s = shapes.sphere(1.0, n_theta=4, n_phi=4)
    m = rc.Inertial([0.5, 0, 0])
    with pytest.raises(ValueError, match="t_obs"):
        rc.apparent(s, m, [0.0, 1.0])
    with pytest.raises(rc.RelativityError, match="t_obs"):
        rc.apparent(s, m, np.nan)
    with pytest.raises(ValueError, match="mesh"):
        rc.apparent(s.vertices, m, 0.0)
    with pytest.raises(ValueError, match="mesh"):
        rc.apparent(rc.apparent(s, m, 0.0), m, 1.0)
    with pytest.raises(ValueError, match="method"):
        rc.apparent(s, m, 0.0, method="magic")
    with pytest.raises(rc.RelativityError):  # a point behind the Born-rigid horizon
        rc.apparent(shapes.sphere(3.0, n_theta=4, n_phi=4), rc.BornRigid(0.5), 0.0)


@given(
    speed=st.floats(0.0, 0.99),
    theta=st.floats(0.0, np.pi),
    phi=st.floats(0.0, 2 * np.pi),
    a=st.tuples(*[st.floats(-20, 20)] * 3),
    t_obs=st.floats(-50, 50),
)
def test_apparent_mesh_lies_on_the_past_light_cone(speed, theta, phi, a, t_obs):
    beta = speed * np.array([np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi),
                             np.cos(theta)])
    m = rc.Inertial(beta, a=a)
    ico = shapes.icosahedron(1.5, subdivisions=1)
    seen = rc.apparent(ico, m, t_obs)
    x = m.position(ico.vertices, seen.t_em)
    scale = 1.0 + np.abs(t_obs) + np.linalg.norm(a)
    assert np.allclose(x, seen.vertices, atol=1e-12 * scale)
    assert np.allclose(t_obs - seen.t_em, np.linalg.norm(x, axis=1), atol=1e-11 * scale)
    assert np.all(seen.t_em <= t_obs)
