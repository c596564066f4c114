"""relcourse.render: every hit pixel is exact, and no hit is missed.

Each check compares the renderer with an independent computation: the core's closed-form
emission events (``rc.apparent_position``, ``rc.doppler_factor``), and brute-force
references written here that test every face of every pixel (a plain numpy Moller-Trumbore
in the rest frame reached with ``rc.lorentz_matrix``; for Born-rigid bodies, the lab ray
sampled densely in Rindler coordinates computed from the pivot, with sign changes of each
face's plane function).
"""

import numpy as np
import pytest

import relcourse as rc
from relcourse import render as rr
from relcourse import shapes

# --------------------------------------------------------------------------- references


def mt_first_hit(origin, dirs, V, F):
    """Brute force: first hit (sigma, face) of rays origin + sigma*dirs over ALL faces."""
    A, B, C = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    e1, e2 = B - A, C - A
    O = origin[:, None, :] if origin.ndim == 2 else origin[None, None, :]
    D = dirs[:, None, :]
    p = np.cross(D, e2[None])
    det = np.sum(e1[None] * p, axis=-1)
    tv = O - A[None]
    with np.errstate(divide="ignore", invalid="ignore"):
        u = np.sum(tv * p, axis=-1) / det
        q = np.cross(tv, e1[None])
        v = np.sum(D * q, axis=-1) / det
        t = np.sum(e2[None] * q, axis=-1) / det
    ok = (u >= 0) & (v >= 0) & (u + v <= 1) & (t >= 0) & np.isfinite(t)
    t = np.where(ok, t, np.inf)
    face = np.argmin(t, axis=1)
    sig = t[np.arange(len(t)), face]
    return sig, np.where(np.isfinite(sig), face, -1)


def inertial_reference(img, body):
    """Per pixel: the ray boosted with rc.lorentz_matrix, then brute force over all faces."""
    m = body.motion
    L = rc.lorentz_matrix(m.beta)
    d = img.direction.reshape(-1, 3)
    ev = np.concatenate([[img.t_obs], img.camera_position - m.a])     # (t, x - a)
    ev_r = L @ ev
    k = L @ np.column_stack([-np.ones(len(d)), d]).T                   # d(event)/ds
    k = k.T
    sig, face = mt_first_hit(ev_r[1:][None, :].repeat(len(d), 0), k[:, 1:],
                             np.asarray(body.vertices), np.asarray(body.faces))
    # sigma is in units of s here (the direction is not normalised): s = sigma
    return sig.reshape(img.hit.shape), face.reshape(img.hit.shape)


def born_reference(img, body, n_samples=1500):
    """Per pixel and face: sign changes of the face's plane function along the lab ray,
    with Rindler coordinates from the pivot (rho^2 = (x - x_P)^2 - (t - t_P)^2)."""
    m = body.motion
    tP, xP = m.pivot
    V, F = np.asarray(body.vertices), np.asarray(body.faces)
    cen = 0.5 * (V.min(0) + V.max(0))
    rad = np.linalg.norm(V - cen, axis=1).max()
    d = img.direction.reshape(-1, 3)
    c = img.camera_position
    # s-range: the body's proper bounding sphere lies within lab distance ~ of the body;
    # sample generously around where the reference point is seen
    x_app = rc.apparent_position(m, cen, img.t_obs)
    s_mid = np.linalg.norm(x_app - c)
    s = np.linspace(max(s_mid - 4 * rad - 2, 0.0), s_mid + 4 * rad + 2, n_samples)
    t = img.t_obs - s
    X = c[None, None, :] + s[None, :, None] * d[:, None, :]          # (n, k, 3)
    xr, tr = X[..., 0] - xP, t[None, :] - tP
    wedge = (xr > np.abs(tr))
    rho = np.sqrt(np.where(wedge, xr * xr - tr * tr, np.nan))
    P = np.stack([rho - 1 / m.alpha, X[..., 1] - m.x0[1], X[..., 2] - m.x0[2]], axis=-1)
    # only the segments near the body (either end within its bounding sphere) can meet it
    near = np.linalg.norm(P - cen, axis=-1) <= 1.01 * rad + 0.05
    seg = (near[:, :-1] | near[:, 1:]) & np.isfinite(P[:, :-1, 0]) & np.isfinite(P[:, 1:, 0])
    ii, kk = np.nonzero(seg)
    P1, P2 = P[ii, kk], P[ii, kk + 1]
    best = np.full(len(d), np.inf)
    bface = np.full(len(d), -1)
    A, B, C = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    N = np.cross(B - A, C - A)
    for f in range(len(F)):
        g1, g2 = (P1 - A[f]) @ N[f], (P2 - A[f]) @ N[f]
        cross = (g1 * g2 <= 0) & (g1 != g2)
        if not cross.any():
            continue
        w = g1[cross] / (g1[cross] - g2[cross])
        p = P1[cross] + w[:, None] * (P2[cross] - P1[cross])
        sc = s[kk[cross]] + w * (s[kk[cross] + 1] - s[kk[cross]])
        e0, e1, q = B[f] - A[f], C[f] - A[f], p - A[f]
        d00, d01, d11 = e0 @ e0, e0 @ e1, e1 @ e1
        d20, d21 = q @ e0, q @ e1
        den = d00 * d11 - d01 * d01
        wb = (d11 * d20 - d01 * d21) / den
        wc = (d00 * d21 - d01 * d20) / den
        ok = (wb >= 0) & (wc >= 0) & (wb + wc <= 1)
        r_, s_ = ii[cross][ok], sc[ok]
        upd = s_ < best[r_]
        order = np.argsort(-s_[upd])              # smallest s written last
        best[r_[upd][order]] = s_[upd][order]
        bface[r_[upd][order]] = f
    return best.reshape(img.hit.shape), bface.reshape(img.hit.shape)


def check_exact(img, body, rel=1e-9, min_hits=50):
    """Light cone, parallel direction, apparent position and Doppler factor, per hit pixel."""
    h = img.hit
    assert h.sum() >= min_hits
    m = body.motion
    x_em, t_em, d = img.x_em[h], img.t_em[h], img.direction[h]
    c = img.camera_position
    r = np.linalg.norm(x_em - c, axis=1)
    scale = np.abs(img.t_obs) + r + np.abs(t_em) + 1.0
    assert np.max(np.abs(r - (img.t_obs - t_em)) / scale) < rel        # |x_em| = t_obs - t_em
    assert np.max(np.linalg.norm(np.cross(d, x_em - c), axis=1) / r) < rel   # parallel
    assert np.all(np.einsum("ij,ij->i", d, x_em - c) > 0)
    x_core = rc.apparent_position(m, img.xp[h], img.t_obs)
    assert np.max(np.linalg.norm(x_core - x_em, axis=1) / scale) < rel
    D = rc.doppler_factor(m, img.xp[h], img.t_obs)
    assert np.max(np.abs(img.doppler[h] / D - 1)) < rel
    # the hit point is on its face (proper coordinates), inside the triangle
    V, F = np.asarray(body.vertices), np.asarray(body.faces)
    f = img.face[h]
    A, B, C = V[F[f, 0]], V[F[f, 1]], V[F[f, 2]]
    n = np.cross(B - A, C - A)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    assert np.max(np.abs(np.einsum("ij,ij->i", img.xp[h] - A, n))) < 1e-12 * (1 + np.abs(V).max())
    np.testing.assert_allclose(img.normal[h], np.asarray(body.face_normals)[f])


# --------------------------------------------------------------------------- fixtures
CUBE = shapes.cube(1.0, subdivisions=2)
SPHERE = shapes.sphere(1.0, n_theta=10, n_phi=14)


def test_inertial_cube_every_pixel_exact_and_no_hit_missed():
    m = rc.Inertial([0.9, 0.0, 0.0], a=[0.37, 4.0, 0.21])
    body = rr.Body(CUBE, m, texture=rr.checker(0.25))
    for t_obs in (1.2, 3.7, 6.0):
        cam = rr.AngularCamera(rc.apparent_position(m, [0.1, 0, 0.05], t_obs), fov_deg=50)
        img = rr.render(body, cam, t_obs, size=(40, 30), effects="geometry")
        check_exact(img, body)
        s_ref, f_ref = inertial_reference(img, body)
        np.testing.assert_array_equal(img.hit, np.isfinite(s_ref))     # identical masks
        h = img.hit
        np.testing.assert_allclose(img.t_obs - img.t_em[h], s_ref[h], rtol=1e-12)
        # the face agrees except on an edge shared by two faces (same s)
        assert np.mean(img.face[h] == f_ref[h]) > 0.98


def test_born_rigid_sphere_every_pixel_exact_and_no_hit_missed():
    m = rc.BornRigid(0.4, v0=0.3, x0=[0.2, 3.5, -0.1])
    body = rr.Body(SPHERE, m, texture=rr.latlong(6, 8))
    for t_obs in (-0.5, 2.0):
        cam = rr.AngularCamera(rc.apparent_position(m, [0.1, 0, 0.05], t_obs), fov_deg=50)
        img = rr.render(body, cam, t_obs, size=(28, 22), effects="all")
        check_exact(img, body)
        s_ref, _ = born_reference(img, body)
        np.testing.assert_array_equal(img.hit, np.isfinite(s_ref))     # identical masks
        h = img.hit
        np.testing.assert_allclose(img.t_obs - img.t_em[h], s_ref[h], rtol=1e-5)


def test_born_rigid_cube_exact_after_the_visibility_horizon():
    # a cube accelerating away from rest right in front of the camera
    m = rc.BornRigid(0.8, v0=0.0, x0=[2.0, 0.0, 0.0])
    body = rr.Body(CUBE, m, texture=rr.checker(0.25))
    cam = rr.AngularCamera([1, 0, 0], fov_deg=90)
    horizon = float(m.first_visible([0, 0, 0]))
    before = rr.render(body, cam, horizon - 1e-9, size=(16, 16))
    assert not before.hit.any()                    # behind the visibility horizon
    img = rr.render(body, cam, horizon + 3.0, size=(32, 32))
    check_exact(img, body, min_hits=40)
    s_ref, _ = born_reference(img, body)
    np.testing.assert_array_equal(img.hit, np.isfinite(s_ref))


@pytest.mark.parametrize("motion", [rc.Inertial([0.6, 0.1, 0], a=[0.1, 0.2, 0.0]),
                                    rc.BornRigid(0.2, v0=0.3, x0=[0.1, 0.2, 0.0])],
                         ids=["inertial", "born-rigid"])
def test_a_camera_inside_a_body_sees_its_inner_walls_everywhere(motion):
    body = rr.Body(shapes.cube(4.0, subdivisions=2), motion)
    img = rr.render(body, rr.AngularCamera([1, 0, 0], fov_deg=360), 0.0, size=(24, 24))
    valid = np.isfinite(img.direction[..., 0])       # all-sky: the corners have no ray
    assert 0.6 < valid.mean() < 0.9
    np.testing.assert_array_equal(img.hit, valid)
    check_exact(img, body)
    ref = (inertial_reference if isinstance(motion, rc.Inertial) else born_reference)
    s_ref, _ = ref(img, body)
    np.testing.assert_array_equal(np.isfinite(s_ref), img.hit)
    np.testing.assert_allclose(img.t_obs - img.t_em[img.hit], s_ref[img.hit], rtol=1e-5)


def test_several_bodies_latest_emission_wins():
    near = rr.Body(CUBE, rc.Inertial([0.5, 0, 0], a=[0, 3, 0]))
    far = rr.Body(shapes.cube(3.0, subdivisions=1), rc.Inertial([-0.5, 0, 0], a=[0, 8, 0]))
    cam = rr.AngularCamera([0, 1, 0], fov_deg=60)
    both = rr.render([far, near], cam, 1.0, size=(24, 24), effects="geometry")
    a = rr.render(near, cam, 1.0, size=(24, 24), effects="geometry")
    b = rr.render(far, cam, 1.0, size=(24, 24), effects="geometry")
    ta = np.where(a.hit, a.t_em, -np.inf)
    tb = np.where(b.hit, b.t_em, -np.inf)
    np.testing.assert_array_equal(both.hit, a.hit | b.hit)
    np.testing.assert_array_equal(both.body[both.hit], np.where(ta >= tb, 1, 0)[both.hit])
    np.testing.assert_array_equal(both.t_em[both.hit], np.maximum(ta, tb)[both.hit])


def test_beta_zero_is_the_static_ray_cast_at_any_time():
    body = rr.Body(CUBE, rc.Inertial([0, 0, 0], a=[0.3, 4, 0.2]), texture=rr.checker(0.25))
    cam = rc.PinholeCamera([0, 1, 0], fov_deg=40)
    ref = rr.render(body, cam, 0.0, size=(30, 20))
    for t in (-1e3, 7.25):
        img = rr.render(body, cam, t, size=(30, 20))
        np.testing.assert_array_equal(img.hit, ref.hit)
        np.testing.assert_array_equal(img.rgb, ref.rgb)
        np.testing.assert_array_equal(img.xp[img.hit], ref.xp[ref.hit])
        np.testing.assert_array_equal(img.doppler[img.hit], 1.0)
    # and the static cast itself, by brute force from the origin
    d = ref.direction.reshape(-1, 3)
    sig, _ = mt_first_hit(np.zeros(3) - body.motion.a, d, np.asarray(body.vertices),
                          np.asarray(body.faces))
    np.testing.assert_array_equal(ref.hit.ravel(), np.isfinite(sig))
    np.testing.assert_allclose(-ref.t_em[ref.hit], sig[ref.hit.ravel()], rtol=1e-13)


def test_small_alpha_born_rigid_converges_to_inertial():
    v0, x0 = 0.6, np.array([0.1, 4.0, 0.05])
    cam = rr.AngularCamera([0.2, 1, 0], fov_deg=60)
    inert = rr.render(rr.Body(SPHERE, rc.Inertial([v0, 0, 0], a=x0)), cam, 1.0, size=(32, 24))
    errs = []
    for alpha in (1e-2, 1e-4, 1e-6):
        img = rr.render(rr.Body(SPHERE, rc.BornRigid(alpha, v0=v0, x0=x0)), cam, 1.0,
                        size=(32, 24))
        both = img.hit & inert.hit
        errs.append(np.max(np.abs(img.xp[both] - inert.xp[both])))
        if alpha <= 1e-4:
            np.testing.assert_array_equal(img.hit, inert.hit)
    assert errs[1] < 2e-2 * errs[0] and errs[2] < 2e-2 * errs[1]     # O(alpha)
    assert errs[2] < 1e-4        # Born-rigid minus inertial: O(alpha s^2)


def test_camera_velocity_is_aberration_and_doppler_of_the_camera():
    # a static cube seen from a camera flying along +x at 0.9 = the same as a cube flying
    # along -x seen by a camera at rest, apart from the direction of the frame's axes
    body = rr.Body(CUBE, rc.Inertial([0, 0, 0], a=[0.0, 3.0, 0.0]))
    cam = rr.AngularCamera([2, 1, 0], fov_deg=60)
    fly = rr.render(body, cam, 0.0, size=(40, 24), camera_velocity=(0.9, 0, 0))
    h = fly.hit
    assert h.sum() > 20
    # lab direction is the aberrated camera direction; D includes the camera's motion
    dcam, _ = rr.camera_rays.pixel_directions(cam, (40, 24))
    n = rc.aberrate(-dcam[h], [0.9, 0, 0])
    np.testing.assert_allclose(fly.direction[h], -n, atol=1e-12)
    x = fly.x_em[h]
    nhat = x / np.linalg.norm(x, axis=1, keepdims=True)       # towards the source, lab
    g = 1 / np.sqrt(1 - 0.81)
    np.testing.assert_allclose(fly.doppler[h], g * (1 + 0.9 * nhat[:, 0]), rtol=1e-12)
    # the equivalent scene in the camera's rest frame: the cube moves at -0.9
    cam_frame = rr.render(rr.Body(CUBE, rc.Inertial([-0.9, 0, 0], a=[0.0, 3.0, 0.0])),
                          cam, 0.0, size=(40, 24))
    np.testing.assert_array_equal(cam_frame.hit, fly.hit)
    np.testing.assert_allclose(cam_frame.doppler[h], fly.doppler[h], rtol=1e-10)
    np.testing.assert_allclose(cam_frame.xp[h], fly.xp[h], atol=1e-10)


def test_bad_input_is_a_clear_error():
    body = rr.Body(CUBE, rc.Inertial([0.5, 0, 0], a=[0, 4, 0]))
    cam = rr.AngularCamera([0, 1, 0])
    with pytest.raises(TypeError, match="motion"):
        rr.Body(CUBE, rc.EqualAcceleration(0.5))
    with pytest.raises(rc.RelativityError, match="1 \\+ alpha"):
        rr.Body(CUBE, rc.BornRigid(3.0))                 # reaches beyond the pivot
    with pytest.raises(ValueError, match="size"):
        rr.render(body, cam, 0.0, size=(0, 10))
    with pytest.raises(ValueError, match="effects"):
        rr.render(body, cam, 0.0, size=(4, 4), effects="colour")
    with pytest.raises(rc.RelativityError, match="camera_velocity"):
        rr.render(body, cam, 0.0, size=(4, 4), camera_velocity=(1.0, 0, 0))
    with pytest.raises(rc.RelativityError, match="t_obs"):
        rr.render(body, cam, np.nan, size=(4, 4))
    with pytest.raises(TypeError, match="camera"):
        rr.render(body, "camera", 0.0, size=(4, 4))
    with pytest.raises(ValueError, match="fov_deg"):
        rr.AngularCamera([0, 1, 0], fov_deg=400)
    with pytest.raises(ValueError, match="mesh"):
        rr.Body(shapes.line_segment([0, 0, 0], [1, 0, 0]), rc.Inertial([0, 0, 0]))
