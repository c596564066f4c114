"""relcourse.render: the classic appearance results, measured from rendered images.

Penrose: a moving sphere's outline is a circle; Terrell: a small far cube seen when its
light arrives at right angles looks rotated by arcsin(beta), its front face l'/gamma wide.
The expected values come from the core (``rc.sphere_silhouette``, ``rc.fit_circle_on_sky``)
or from the closed-form results, never from the renderer.
"""

import numpy as np
import pytest

import relcourse as rc
from relcourse import render as rr
from relcourse import shapes


def outline_directions(img):
    """Directions of the hit pixels with a 4-neighbour that sees no body."""
    h = img.hit
    pad = np.pad(h, 1, constant_values=False)
    inner = pad[:-2, 1:-1] & pad[2:, 1:-1] & pad[1:-1, :-2] & pad[1:-1, 2:]
    edge = h & ~inner
    return img.direction[edge]


@pytest.mark.parametrize("motion", [rc.Inertial([0.9, 0, 0], a=[-1.0, 5.0, 0.5]),
                                    rc.BornRigid(0.3, v0=0.7, x0=[-1.0, 5.0, 0.5])],
                         ids=["inertial", "born-rigid"])
def test_sphere_outline_in_an_angular_camera_is_the_exact_circle(motion):
    t_obs = 1.0
    ref = rc.sphere_silhouette(motion, [0, 0, 0], 1.0, t_obs, n=90)
    axis, radius, _ = rc.fit_circle_on_sky(ref)
    fov = np.degrees(3.0 * radius)
    size = 150
    body = rr.Body(shapes.sphere(1.0, n_theta=90, n_phi=180), motion)
    img = rr.render(body, rr.AngularCamera(axis, fov_deg=fov), t_obs, size=(size, size),
                    effects="geometry")
    pix = np.radians(fov) / size                       # one pixel, in radians
    d = outline_directions(img)
    assert len(d) > 100
    ax_fit, r_fit, dev = rc.fit_circle_on_sky(d)
    assert dev < 1.0 * pix                              # round to a pixel
    assert abs(r_fit - radius) < 1.0 * pix              # the core's exact outline
    assert rc.angular_separation(ax_fit, axis) < 0.5 * pix
    # not the measured (Lorentz-contracted) ellipse: that would deviate by ~ radius/2
    assert dev < 0.05 * radius


@pytest.mark.parametrize("beta", [0.6, 0.9])
def test_terrell_rotation_of_a_small_far_cube(beta):
    D, side = 400.0, 1.0
    g = 1 / np.sqrt(1 - beta**2)
    # the centre's light arrives at right angles to the motion at t_obs = 0: emitted at
    # t = -D from (0, D, 0)
    m = rc.Inertial([beta, 0, 0], a=[beta * D, D, 0])
    body = rr.Body(shapes.cube(side, subdivisions=1), m,
                   texture=rr.face_colours({"-y": (1, 1, 1), "-x": (1, 0, 0)}))
    half = 1.2 * side / D                              # tan of half the field of view
    cam = rc.PinholeCamera([0, 1, 0], up=[0, 0, 1], fov_deg=2 * np.degrees(np.arctan(half)))
    W = 480
    img = rr.render(body, cam, 0.0, size=(W, W // 2), effects="geometry")
    n = img.normal
    rear = img.hit & (n[..., 0] < -0.99)                # the trailing face (normal -x)
    front = img.hit & (n[..., 1] < -0.99)               # the face towards the camera
    assert not (img.hit & (n[..., 0] > 0.99)).any()     # the leading face is hidden
    rows = np.flatnonzero(front.any(axis=1) & rear.any(axis=1))
    w_rear = rear[rows].sum(axis=1).mean()
    w_front = front[rows].sum(axis=1).mean()
    # rotated by arcsin(beta): the trailing face shows l sin(theta), the front l cos(theta)
    theta = np.arctan2(w_rear, w_front)
    assert theta == pytest.approx(np.arcsin(beta), abs=2.5 / w_front)
    # the narrow-angle image shows the front face contracted to l'/gamma
    pixel = 2 * half * D / W                            # lab length per pixel at distance D
    assert w_front * pixel == pytest.approx(side / g, abs=1.5 * pixel)
    assert (w_front + w_rear) * pixel == pytest.approx(side * (1 / g + beta), abs=2 * pixel)
    # the rear face is on the left (the side the cube comes from), the front on the right
    cols = np.arange(W)
    assert cols[rear.any(axis=0)].max() < cols[front.any(axis=0)].min() + 1


def test_textures_are_painted_in_proper_coordinates():
    m = rc.Inertial([0.8, 0, 0], a=[0, 4, 0])
    tex = rr.checker(0.25, colours=((1, 1, 1), (0, 0, 0)))
    img = rr.render(rr.Body(shapes.cube(1.0), m, texture=tex),
                    rr.AngularCamera(rc.apparent_position(m, [0, 0, 0], 3.0), fov_deg=40),
                    3.0, size=(48, 48), effects="geometry", exposure=1.0)
    h = img.hit
    want = tex(img.xp[h], img.normal[h], img.face[h])[:, 0]
    lum = img.linear[h] @ [0.2126, 0.7152, 0.0722]
    assert set(np.unique(want)) == {0.0, 1.0}
    np.testing.assert_allclose(lum, want, atol=0.01)     # white squares white, black black
    # latlong, image_texture and face_colours are deterministic functions of the point
    globe = rr.latlong(4, 8)
    c = globe(img.xp[h], img.normal[h], img.face[h])
    assert c.shape == (h.sum(), 3) and np.all((c >= 0) & (c <= 1))
    arr = np.zeros((2, 2, 3), dtype=np.uint8)
    arr[0, :] = 255
    it = rr.image_texture(arr)
    np.testing.assert_allclose(it([[0, 0, 1.0]], [[0, 0, 1]], [0]), [[1, 1, 1]])


def test_supersampling_keeps_pixel_centre_fields_and_averages_colour():
    m = rc.Inertial([0.5, 0, 0], a=[0, 5, 0])
    body = rr.Body(shapes.sphere(1.0, n_theta=12, n_phi=24), m, texture=rr.latlong(4, 8))
    cam = rr.AngularCamera(rc.apparent_position(m, [0, 0, 0], 2.0), fov_deg=40)
    one = rr.render(body, cam, 2.0, size=(20, 16), exposure=0.5)
    three = rr.render(body, cam, 2.0, size=(20, 16), supersample=3, exposure=0.5)
    np.testing.assert_array_equal(one.hit, three.hit)
    np.testing.assert_array_equal(one.xp[one.hit], three.xp[three.hit])
    big = rr.render(body, cam, 2.0, size=(60, 48), exposure=0.5)
    lin = big.linear.reshape(16, 3, 20, 3, 3)
    # averaged in linear light (here nothing is out of gamut, so the rule is the identity)
    raw = np.where(big.hit[..., None], big.linear, 0.0).reshape(16, 3, 20, 3, 3)
    np.testing.assert_allclose(three.linear, raw.mean(axis=(1, 3)), atol=1e-6)
    assert lin.shape == (16, 3, 20, 3, 3)


def test_image_result_saves_and_converts(tmp_path):
    m = rc.Inertial([0.5, 0, 0], a=[0, 5, 0])
    img = rr.render(rr.Body(shapes.cube(1.0), m), rr.AngularCamera([0, 1, 0], fov_deg=60),
                    5.0, size=(12, 8))
    img.save(tmp_path / "x.png")
    from PIL import Image

    with Image.open(tmp_path / "x.png") as im:
        assert im.size == (12, 8)
        back = np.asarray(im) / 255.0
    np.testing.assert_allclose(back, img.rgb, atol=0.5 / 255 + 1e-12)
    trip = rr.triptych(rr.Body(shapes.cube(1.0), m), rr.AngularCamera([0, 1, 0]), 5.0,
                       size=(12, 8))
    assert [t.effects for t in trip] == ["geometry", "doppler", "all"]
    assert len({t.exposure for t in trip}) == 1
    trip.save(tmp_path / "t.png")
    with Image.open(tmp_path / "t.png") as im:
        assert im.size[0] == 3 * 12 + 2 * 6
    with pytest.raises(AttributeError):
        img.rgb = None                                   # a frozen result
    assert not img.rgb.flags.writeable


def test_image_texture_uses_a_trimesh_meshs_uvs():
    import trimesh

    # a square facing the camera (normal -y), u across, v up; the image: left red, right blue
    V = np.array([[-1, 0, -1], [1, 0, -1], [1, 0, 1], [-1, 0, 1]], dtype=float)
    F = np.array([[0, 1, 2], [0, 2, 3]])
    uv = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    pic = np.zeros((4, 8, 3))
    pic[:, :4] = (1, 0, 0)
    pic[:, 4:] = (0, 0, 1)
    mesh = trimesh.Trimesh(V, F, visual=trimesh.visual.TextureVisuals(uv=uv), process=False)
    body = rr.Body(mesh, rc.Inertial([0, 0, 0], a=[0, 4, 0]), texture=rr.image_texture(pic))
    img = rr.render(body, rc.PinholeCamera([0, 1, 0], fov_deg=40), 0.0, size=(40, 20),
                    effects="geometry")
    h = img.hit
    assert h.sum() > 100
    lin = img.linear
    left = h & (img.xp[..., 0] < -0.1)
    right = h & (img.xp[..., 0] > 0.1)
    assert np.all(lin[left][:, 0] > 0.9) and np.all(lin[left][:, 2] < 0.05)
    assert np.all(lin[right][:, 2] > 0.9) and np.all(lin[right][:, 0] < 0.05)
