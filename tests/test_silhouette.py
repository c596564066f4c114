"""Silhouettes: the moving sphere's circular outline (Penrose 1959), meshes, circle fits.

The outline is found numerically (support points refined by Newton's method) without
assuming it is a circle. It is checked against: the definition (no surface point lies
outside it; the line of sight is tangent to the apparent surface there); an independent
prediction (the rest-frame tangent cone, carried to the lab by aberration); the paper's
eq. (21) cone in its corrected form (erratum 12); fig. 9's numbers; controls that are
not circles (a proper ellipsoid, erratum 11; a cube).
"""

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

import relcourse as rc
from relcourse import scenes, shapes
from relcourse.silhouette import silhouette

unit = st.tuples(st.floats(-1, 1), st.floats(0, 2 * np.pi)).map(
    lambda cz: np.array(
        [np.sqrt(1 - cz[0] ** 2) * np.cos(cz[1]), np.sqrt(1 - cz[0] ** 2) * np.sin(cz[1]), cz[0]]
    )
)
speed = st.one_of(st.floats(0, 0.99), st.just(0.99), st.just(0.0))
vec10 = st.tuples(*[st.floats(-10, 10)] * 3).map(np.array)


def observer_in_rest_frame(m, t_obs):
    """Spatial rest-frame position of the observation event (t_obs, 0) for an Inertial body:
    boost the event relative to the reference point's event (0, a)."""
    return (rc.lorentz_matrix(m.beta) @ np.concatenate([[t_obs], -m.a]))[1:]


def rest_frame_outline(m, centre, radius, t_obs, n=64):
    """Predicted lab outline: the rest-frame tangent cone, aberrated to the lab.

    In the body's rest frame the sphere is at rest; seen from the observation event its
    outline is the cone of half-angle asin(r/d') about the direction to the centre. Photons
    from those directions travel along -u' there and along aberrate(-u', beta) in the lab.
    """
    q = np.asarray(centre) - observer_in_rest_frame(m, t_obs)
    d = np.linalg.norm(q)
    axis = q / d
    w = np.arcsin(radius / d)
    e1, e2 = np.linalg.svd(axis[None])[2][1:]
    chi = np.linspace(0, 2 * np.pi, n, endpoint=False)
    u = np.cos(w) * axis + np.sin(w) * (np.cos(chi)[:, None] * e1 + np.sin(chi)[:, None] * e2)
    return -rc.aberrate(-u, m.beta)


def angle(a, b):
    return rc.angular_separation(a, b)


# ----------------------------------------------------------------------------- Penrose
@given(unit, speed, vec10, st.floats(-20, 20), st.floats(0.2, 3.0))
def test_moving_sphere_outline_is_a_circle(direction, s, a, t_obs, radius):
    m = rc.Inertial(s * direction, a)
    assume(np.linalg.norm(observer_in_rest_frame(m, t_obs)) > 1.05 * radius)
    d = rc.sphere_silhouette(m, [0, 0, 0], radius, t_obs, n=48)
    _, w, dev = rc.fit_circle_on_sky(d)
    assert dev <= 1e-9  # Penrose (1959); the paper's section 2.2 (erratum 11)
    assert 0 < w < np.pi


@pytest.mark.parametrize("seed", range(6))
def test_outline_is_the_aberrated_rest_frame_cone(seed):
    rng = np.random.default_rng(seed)
    beta = rng.normal(size=3)
    beta *= rng.uniform(0.3, 0.99) / np.linalg.norm(beta)
    m = rc.Inertial(beta, rng.uniform(-6, 6, 3))
    centre, radius, t_obs = rng.uniform(-1, 1, 3), 1.3, rng.uniform(-8, 8)
    assert np.linalg.norm(observer_in_rest_frame(m, t_obs) - centre) > 1.2 * radius
    d = rc.sphere_silhouette(m, centre, radius, t_obs, n=96)
    inside = rc.apparent_position(m, centre, t_obs)
    axis, w, _ = rc.fit_circle_on_sky(d, inside=inside)
    pred_axis, pred_w, pred_dev = rc.fit_circle_on_sky(
        rest_frame_outline(m, centre, radius, t_obs), inside=inside
    )
    assert pred_dev < 1e-12  # aberration maps circles to circles
    assert float(angle(axis, pred_axis)) < 1e-11
    assert w == pytest.approx(pred_w, abs=1e-11)


def test_outline_points_are_tangent_points_and_nothing_lies_outside():
    m = rc.Inertial([0.8, -0.3, 0.2], [1.0, 5.0, -2.0])
    centre, r, t_obs = np.array([0.5, 0, 0]), 1.5, 2.0
    d, x_app, xp = rc.sphere_silhouette(m, centre, r, t_obs, n=60, return_points=True)
    np.testing.assert_allclose(np.linalg.norm(xp - centre, axis=1), r, rtol=1e-14)
    np.testing.assert_allclose(x_app, rc.apparent_position(m, xp, t_obs), atol=1e-14)
    axis, w, _ = rc.fit_circle_on_sky(d)
    # (a) every point of the apparent sphere is seen inside the circle, or on it
    rng = np.random.default_rng(0)
    nrm = rng.normal(size=(40000, 3))
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
    seen = rc.apparent_position(m, centre + r * nrm, t_obs)
    assert np.max(angle(seen, axis)) <= w + 1e-12
    # (b) the paper's constraint eps_ijk x^i dx^j dx^k = 0: the apparent surface's normal
    # is perpendicular to the line of sight there (central differences, step 1e-5)
    def grazing(n_hat, h=1e-5):
        e1 = np.cross(n_hat, [0.3, 0.5, 0.8])
        e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
        e2 = np.cross(n_hat, e1)

        def x_of(vec):
            q = n_hat + vec
            q /= np.linalg.norm(q, axis=1, keepdims=True)
            return rc.apparent_position(m, centre + r * q, t_obs)

        t1 = (x_of(h * e1) - x_of(-h * e1)) / (2 * h)
        t2 = (x_of(h * e2) - x_of(-h * e2)) / (2 * h)
        normal = np.cross(t1, t2)
        normal /= np.linalg.norm(normal, axis=1, keepdims=True)
        los = rc.sky_direction(x_of(0 * e1))
        return np.abs(np.einsum("ij,ij->i", normal, los))

    assert grazing((xp - centre) / r).max() < 1e-8
    # a control: at generic surface points the line of sight is far from grazing
    assert np.median(grazing(nrm[:200])) > 0.1


def test_sphere_at_rest_is_the_obvious_circle():
    for c, r in [((0.0, 0, 7.0), 2.0), ((3.0, -4.0, 1.0), 0.5), ((1e3, 2e3, -5e2), 1.0)]:
        m = rc.Inertial([0, 0, 0], a=c)
        axis, w, dev = rc.fit_circle_on_sky(rc.sphere_silhouette(m, [0, 0, 0], r, 0.0, n=40))
        dist = np.linalg.norm(c)
        assert float(angle(axis, c)) < 1e-14
        assert w == pytest.approx(np.arcsin(r / dist), rel=1e-13)
        assert dev < 1e-15


def test_fig09_rest_frame_cone():
    s = scenes.get("fig09_rest_frame_cone")
    r = float(np.max(np.linalg.norm(s.body().vertices, axis=1)))
    axis, w, _ = rc.fit_circle_on_sky(rc.sphere_silhouette(s.motion, [0, 0, 0], r, 0.0))
    assert np.cos(w) == pytest.approx(np.sqrt(7) / (2 * np.sqrt(2)), rel=1e-14)  # the caption
    assert s.extra["cos_half_angle"] == pytest.approx(np.sqrt(7) / (2 * np.sqrt(2)), rel=1e-15)
    np.testing.assert_allclose(axis, np.array([1, 0, 1]) / np.sqrt(2), atol=1e-14)


@pytest.mark.parametrize("seed", range(8))
def test_papers_eq21_cone_with_the_errata_half_angle(seed):
    # The paper's setup: a = 0, x_obs = 0 (S' origin at the observation event), a sphere
    # at rest in S' at c' with cone axis phi' = c'/|c'|, cos(omega') = sqrt(1 - r^2/|c'|^2).
    rng = np.random.default_rng(100 + seed)
    beta = rng.normal(size=3)
    beta *= rng.uniform(0.1, 0.95) / np.linalg.norm(beta)
    c_prime = rng.normal(size=3) * 4
    r = 0.3 * np.linalg.norm(c_prime)
    m = rc.Inertial(beta)
    g = m.gamma
    phi_p = c_prime / np.linalg.norm(c_prime)
    cos_wp = np.sqrt(1 - (r / np.linalg.norm(c_prime)) ** 2)
    lam_bar = rc.lorentz_matrix(beta)  # x'^mu = Lambda-bar^mu_nu x^nu (lab -> rest)
    phi = lam_bar[1:, 1:].T @ phi_p - g * beta * cos_wp  # eq. (21)
    cos_w = g * cos_wp - g * beta @ phi_p
    # erratum 12: |phi|^2 = cos^2 omega + sin^2 omega', half-angle arccos(cos omega/|phi|)
    assert phi @ phi == pytest.approx(cos_w**2 + 1 - cos_wp**2, rel=1e-13)
    axis, w, dev = rc.fit_circle_on_sky(rc.sphere_silhouette(m, c_prime, r, 0.0, n=64))
    assert dev < 1e-12
    assert float(angle(axis, phi)) < 1e-11
    assert w == pytest.approx(np.arccos(cos_w / np.linalg.norm(phi)), abs=1e-11)
    # reading omega itself as the half-angle would be wrong by far more than rounding
    assert abs(w - np.arccos(np.clip(cos_w, -1, 1))) > 1e-4


def test_fig08_camera_and_fig08_new():
    s = scenes.get("fig08_camera")
    r = float(np.max(np.linalg.norm(s.body().vertices, axis=1)))
    radii = []
    for t in s.t_obs:
        _, w, dev = rc.fit_circle_on_sky(rc.sphere_silhouette(s.motion, [0, 0, 0], r, t))
        assert dev < 1e-12
        radii.append(w)
    # the caption: at t_obs = -5 the sphere looks smaller than at +5 (it is seen farther)
    assert radii[0] < radii[1]
    s = scenes.get("fig08_new_offset_sphere")
    r = float(np.max(np.linalg.norm(s.body().vertices, axis=1)))
    d = rc.sphere_silhouette(s.motion, [0, 0, 0], r, s.t_obs[0])
    assert rc.fit_circle_on_sky(d)[2] < 1e-12


def test_born_rigid_sphere_outline_is_a_circle_too():
    # Not a claim of the paper: a Born-rigid body is static in Rindler coordinates, whose
    # optical geometry is the upper half-space model of hyperbolic space, where a round
    # sphere is a geodesic sphere; seen from any point and boosted (aberration), its
    # outline is again a circle. The numerical outline confirms it.
    for name in ("fig31_sphere", "fig35_sphere", "fig35b_sphere_offset"):
        s = scenes.get(name)
        r = float(np.max(np.linalg.norm(s.body().vertices, axis=1)))
        t = s.t_obs[-1]
        d = rc.sphere_silhouette(s.motion, [0, 0, 0], r, t, n=64)
        assert rc.fit_circle_on_sky(d)[2] < 1e-12, name
    # and the observer inside the body is refused (fig. 31 at t_obs = 0)
    s = scenes.get("fig31_sphere")
    with pytest.raises(ValueError, match="inside"):
        rc.sphere_silhouette(s.motion, [0, 0, 0], 1.0, 0.0)


# ----------------------------------------------------------------------------- not circles
def ellipsoid(u, v):  # proper semi-axes 2, 1, 1
    return np.stack([2 * np.sin(u) * np.cos(v), np.sin(u) * np.sin(v), np.cos(u)], axis=-1)


def unit_sphere(u, v):
    return np.stack([np.sin(u) * np.cos(v), np.sin(u) * np.sin(v), np.cos(u)], axis=-1)


def test_generic_silhouette_sphere_circle_ellipsoid_not():
    m = rc.Inertial([0.0, 0.8, 0.3], [4.0, -2.0, 1.0])
    d = silhouette(unit_sphere, m, 1.0, n=72, clip=False)
    axis, w, dev = rc.fit_circle_on_sky(d)
    ref_axis, ref_w, _ = rc.fit_circle_on_sky(rc.sphere_silhouette(m, [0, 0, 0], 1.0, 1.0))
    assert dev < 1e-12 and float(angle(axis, ref_axis)) < 1e-11
    assert w == pytest.approx(ref_w, abs=1e-12)
    # the control of erratum 11: a proper ellipsoid's outline is far from a circle
    assert rc.fit_circle_on_sky(silhouette(ellipsoid, m, 1.0, n=72, clip=False))[2] > 1e-3
    # at rest too: an ellipsoid seen from the side
    rest = rc.Inertial([0, 0, 0], [0, 6.0, 0])
    assert rc.fit_circle_on_sky(silhouette(ellipsoid, rest, 0.0, n=72, clip=False))[2] > 1e-2


@given(unit, speed, st.floats(-5, 5))
def test_moving_cube_outline_is_not_a_circle(direction, s, t_obs):
    m = rc.Inertial(s * direction, [4.0, 3.0, 2.0])
    app = rc.apparent(shapes.cube(side=1.0, subdivisions=6), m, t_obs)
    out = rc.mesh_silhouette(app)
    assert out.edges.shape[0] >= 4 and not out.boundary.any()
    _, w, dev = rc.fit_circle_on_sky(out.directions)
    # far from a circle: >> the 1e-9 of a sphere, and > 5 % of its angular radius (the
    # least seen over 300 random cases was 14 %)
    assert dev > 1e-6 and dev > 0.05 * w


def test_cube_at_rest_outline_is_the_near_face_rim():
    cube = shapes.cube(side=1.0, subdivisions=4)
    v = cube.vertices + np.array([5.0, 0.0, 0.0])  # from the origin: only the face x = 4.5
    out = rc.mesh_silhouette(v, cube.faces)
    p = v[out.vertices]
    np.testing.assert_allclose(p[:, 0], 4.5)
    np.testing.assert_allclose(np.max(np.abs(p[:, 1:]), axis=1), 0.5)
    assert len(out.vertices) == 20 and len(out.edges) == 20  # 4 sides x 5 segments
    # flipping the orientation of some faces changes nothing
    f = cube.faces.copy()
    f[::3] = f[::3, ::-1]
    np.testing.assert_array_equal(rc.mesh_silhouette(v, f).edges, out.edges)


def test_sphere_mesh_outline_brackets_the_exact_circle():
    m = rc.Inertial([0.6, 0.5, 0.0], [2.0, 5.0, 1.0])
    t_obs, r = 1.5, 1.2
    axis, w, _ = rc.fit_circle_on_sky(rc.sphere_silhouette(m, [0, 0, 0], r, t_obs))
    mesh = shapes.sphere(radius=r, n_theta=96, n_phi=192)
    out = rc.mesh_silhouette(rc.apparent(mesh, m, t_obs))
    assert not out.boundary.any()  # the seam and poles are welded, not a rim
    psi = angle(out.directions, axis)
    # the mesh vertices lie on the surface: never outside the exact outline, and within
    # a mesh spacing squared (times the radius) inside it
    assert psi.max() <= w + 1e-12
    assert psi.min() >= w * (1 - (np.pi / 96) ** 2)
    assert rc.fit_circle_on_sky(out.directions)[2] < 5e-3 * w


def test_mesh_silhouette_ignores_invisible_faces_and_checks_input():
    v = np.array([[5.0, -1, -1], [5, 1, -1], [5, 0, 1], [7, 0, 0], [np.nan] * 3])
    f = np.array([[0, 1, 2], [0, 3, 1], [1, 3, 2], [2, 3, 0], [0, 1, 4]])
    assert rc.mesh_silhouette(v, f).edges.tolist() == [[0, 1], [0, 2], [1, 2]]
    with pytest.raises(ValueError, match="faces"):
        rc.mesh_silhouette(v, np.array([[0, 1, 9]]))
    with pytest.raises(ValueError, match="faces"):
        rc.mesh_silhouette(v)
    with pytest.raises(ValueError, match="faces"):
        rc.mesh_silhouette(shapes.line_segment([0, 0, 1], [0, 0, 2]))


# ----------------------------------------------------------------------------- the fit
@pytest.mark.parametrize("w", [1e-4, 0.01, 0.7, np.pi / 2, 2.5, np.pi - 1e-3])
def test_fit_recovers_a_known_cone(w):
    rng = np.random.default_rng(int(w * 1000))
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    e1, e2 = np.linalg.svd(axis[None])[2][1:]
    chi = rng.uniform(0, 1.2, 25)  # only a 70-degree arc
    d = np.cos(w) * axis + np.sin(w) * (np.cos(chi)[:, None] * e1 + np.sin(chi)[:, None] * e2)
    d *= rng.uniform(0.5, 3, (25, 1))  # need not be unit
    got_axis, got_w, dev = rc.fit_circle_on_sky(d, inside=axis)
    assert float(angle(got_axis, axis)) < 1e-10
    assert got_w == pytest.approx(w, abs=1e-12)
    assert dev < 1e-12
    # without the hint, the equivalent cone with radius <= pi/2 is returned
    a2, w2, _ = rc.fit_circle_on_sky(d)
    if w > np.pi / 2 + 1e-9:
        assert w2 == pytest.approx(np.pi - w, abs=1e-12)
        assert float(angle(a2, -axis)) < 1e-10


def test_fit_of_noisy_points_reports_the_deviation():
    rng = np.random.default_rng(1)
    axis, w = np.array([0.0, 0.0, 1.0]), 0.3
    chi = np.linspace(0, 2 * np.pi, 200, endpoint=False)
    psi = w + 1e-6 * rng.standard_normal(200)
    d = np.stack([np.sin(psi) * np.cos(chi), np.sin(psi) * np.sin(chi), np.cos(psi)], 1)
    got_axis, got_w, dev = rc.fit_circle_on_sky(d)
    assert float(angle(got_axis, axis)) < 1e-6
    assert got_w == pytest.approx(w, abs=3e-7)
    assert 1e-6 < dev < 6e-6


def test_fit_and_silhouette_input_errors():
    with pytest.raises(ValueError, match="at least 3"):
        rc.fit_circle_on_sky([[1, 0, 0], [0, 1, 0]])
    with pytest.raises(ValueError, match="distinct"):
        rc.fit_circle_on_sky([[1, 0, 0]] * 5)
    with pytest.raises(ValueError, match="finite"):
        rc.fit_circle_on_sky([[1, 0, 0], [0, 1, 0], [np.nan, 0, 1]])
    with pytest.raises(ValueError, match="shape"):
        rc.fit_circle_on_sky([1, 0, 0])
    m = rc.Inertial([0.5, 0, 0], [0, 5.0, 0])
    with pytest.raises(ValueError, match="radius"):
        rc.sphere_silhouette(m, [0, 0, 0], 0.0, 0.0)
    with pytest.raises(ValueError, match="inside"):
        rc.sphere_silhouette(rc.Inertial([0.5, 0, 0], [0, 0.5, 0]), [0, 0, 0], 1.0, 0.0)
    with pytest.raises(ValueError, match="n:"):
        rc.sphere_silhouette(m, [0, 0, 0], 1.0, 0.0, n=4)
    with pytest.raises(ValueError, match="t_obs"):
        rc.sphere_silhouette(m, [0, 0, 0], 1.0, [0.0, 1.0])
    with pytest.raises(TypeError, match="motion"):
        rc.sphere_silhouette("fast", [0, 0, 0], 1.0, 0.0)
    with pytest.raises(ValueError, match="u_range"):
        silhouette(unit_sphere, m, 0.0, u_range=(1.0, 1.0))
