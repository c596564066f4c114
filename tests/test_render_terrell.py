"""relcourse.render.terrell_views: the Terrell rotation's four images.

The checks compare the images with geometry computed here, independently of the renderer:
angular widths of a cube's faces from its corners, the 1/gamma squash, and the narrow-angle
limit in which the true image equals the image of the body at rest turned by arcsin(beta).
"""

import numpy as np
import pytest

import relcourse as rc
from relcourse import render as rr
from relcourse import shapes


def _angle_along_x(img):
    """Angle of each pixel's direction from the view axis (+y) towards +x (radians)."""
    d = img.direction
    return np.arctan2(d[..., 0], d[..., 1])


def _width(img, mask):
    """Angular extent along x of the pixels in ``mask`` (radians)."""
    a = _angle_along_x(img)[mask]
    return float(a.max() - a.min())


def _face(img, axis, value=-0.5, xp=None):
    xp = img.xp if xp is None else xp
    return img.hit & np.isclose(xp[..., axis], value, atol=1e-9)


@pytest.fixture(scope="module")
def far():
    # a unit cube 60 light-seconds away, 0.8c, 1500 x 12 pixels over 1.5 degrees
    return rr.terrell_views(shapes.cube(1.0), 0.8, 60.0, texture=rr.checker(0.25),
                            size=(1500, 12), fov_deg=1.5)


def test_result_fields(far):
    assert far.beta == 0.8
    assert far.gamma == pytest.approx(1 / 0.6, rel=1e-15)
    assert far.turn == pytest.approx(np.arctan2(0.8, 0.6), rel=1e-15)
    assert far.distance == far.t_obs == 60.0
    assert [im.size for im in far.images] == [(1500, 12)] * 4
    assert far.images == (far.rest, far.squashed, far.true, far.turned)
    assert np.allclose(far.rotation @ [1.0, 0, 0], [0.6, 0.8, 0], atol=1e-15)
    assert np.allclose(far.squash, [0.6, 1, 1])
    assert {im.effects for im in far.images} == {"geometry"}
    assert len({im.exposure for im in far.images}) == 1
    # the reference point's light seen at t_obs = d left (0, d, 0) at t = 0: at right angles
    seen = rc.apparent_position(rc.Inertial([0.8, 0, 0], a=[0, 60.0, 0]), [0, 0, 0], far.t_obs)
    assert np.allclose(seen, [0, 60.0, 0], atol=1e-12)


def test_rest_and_squashed_widths(far):
    """At rest the near face spans 2 atan(0.5/(d - 0.5)); the squashed one 1/gamma of it."""
    d, pix = far.distance, np.radians(1.5) / 1500
    rest_w = _width(far.rest, far.rest.hit)          # between the outermost pixel centres
    squashed_w = _width(far.squashed, far.squashed.hit)
    expected = 2 * np.arctan(0.5 / (d - 0.5))
    assert expected - 2 * pix <= rest_w <= expected
    expected = 2 * np.arctan(0.5 / far.gamma / (d - 0.5))
    assert expected - 2 * pix <= squashed_w <= expected
    assert squashed_w / rest_w == pytest.approx(1 / far.gamma, abs=3 * pix / rest_w)
    # the squashed body's own mesh: x' within +-0.5/gamma, y' and z' unchanged
    xp = far.squashed.xp[far.squashed.hit]
    assert np.abs(xp[:, 0]).max() <= 0.5 / far.gamma + 1e-12
    assert np.abs(xp[:, 0]).max() > 0.5 / far.gamma - 2 * pix * d
    assert np.allclose(xp[:, 1], -0.5)                  # only the near face is seen


def test_squashed_body_carries_the_rest_pattern(far):
    """The squashed face shows the rest face's checker, squashed: the pixel showing own
    coordinate x' = x_sq * gamma has the colour of the rest pixel showing x'."""
    row = 6
    sq, rest = far.squashed, far.rest
    h_sq, h_rest = sq.hit[row], rest.hit[row]
    own_sq = sq.xp[row, h_sq, 0] * far.gamma
    own_rest = rest.xp[row, h_rest, 0]
    nearest = np.abs(own_sq[:, None] - own_rest[None, :]).argmin(axis=1)
    same = np.all(np.abs(sq.rgb[row, h_sq] - rest.rgb[row, h_rest][nearest]) < 1e-9, axis=1)
    assert h_sq.sum() > 500
    assert same.mean() > 0.99                     # all but the pixels at a square's edge
    # and the checker squares are seen squashed: 4 squares across 1/gamma of the width
    colours = np.unique(np.round(sq.rgb[row, h_sq], 6), axis=0, return_inverse=True)[1]
    assert np.count_nonzero(np.diff(colours.ravel())) == 3


def test_true_image_near_and_trailing_faces(far):
    """Seen at right angles, far away: the near face l'/gamma wide, the trailing face beta l'."""
    d = far.distance
    near = _width(far.true, _face(far.true, 1)) * d
    trailing = _width(far.true, _face(far.true, 0)) * d
    assert near == pytest.approx(1 / far.gamma, abs=0.01)
    assert trailing == pytest.approx(far.beta, abs=0.01)
    # the turned body projects the same widths: l' cos(arcsin beta), l' sin(arcsin beta)
    own = far.turned.xp @ far.rotation
    assert _width(far.turned, _face(far.turned, 1, xp=own)) * d == pytest.approx(0.6, abs=0.01)
    assert _width(far.turned, _face(far.turned, 0, xp=own)) * d == pytest.approx(0.8, abs=0.01)
    # no pixel of the rest or squashed image shows the trailing face
    assert not _face(far.rest, 0).any() and not _face(far.squashed, 0).any()


def _discrepancy(views):
    """Largest distance between the body points that the true and turned images show in the
    same pixel (body coordinates), and the number of pixels hit in one image only."""
    both = views.true.hit & views.turned.hit
    own = views.turned.xp[both] @ views.rotation
    dx = float(np.linalg.norm(views.true.xp[both] - own, axis=1).max())
    return dx, int((views.true.hit ^ views.turned.hit).sum()), int(both.sum())


def test_turned_equals_true_in_the_narrow_angle_limit():
    """True image -> turned image as size/distance -> 0: pixel for pixel, the same points.

    Measured: the largest mismatch of the body points seen in one pixel is about
    0.22 l'^2/d at beta = 0.6 (0.0055 at d = 40, 0.00055 at d = 400), so it falls as 1/d.
    """
    out = {}
    for d in (40.0, 400.0):
        fov = 120.0 / d                      # the same framing: the cube fills ~1/2.4 of it
        out[d] = rr.terrell_views(shapes.cube(1.0), 0.6, d, texture=rr.solid(),
                                  emission=rr.Reflectance(light=(-0.3, -1.0, 0.5)),
                                  size=(240, 8), fov_deg=fov)
    dx40, _, n40 = _discrepancy(out[40.0])
    dx400, xor400, n400 = _discrepancy(out[400.0])
    assert n40 > 400 and n400 > 400
    assert dx40 < 0.5 / 40 and dx400 < 0.5 / 400
    assert 0.05 < dx400 / dx40 < 0.2                 # ~1/10: the mismatch falls as 1/d
    assert xor400 <= 0.01 * n400                     # the outlines agree to the pixel
    far = out[400.0]
    both = far.true.hit & far.turned.hit
    # the directed light turns with the body: each face has the shade it has in the
    # moving cube's frame (a light fixed in the lab would shade the turned faces otherwise)
    assert np.abs(far.true.rgb[both] - far.turned.rgb[both]).max() < 1e-9
    cube = shapes.cube(1.0)
    turned_lab_lit = rr.Body((np.asarray(cube.vertices) @ far.rotation.T, cube.faces),
                             rc.Inertial([0, 0, 0], a=[0, 400.0, 0]), texture=rr.solid(),
                             emission=rr.Reflectance(light=(-0.3, -1.0, 0.5)))
    lab_lit = rr.render(turned_lab_lit, rr.AngularCamera([0, 1, 0], fov_deg=120.0 / 400),
                        400.0, size=(240, 8), effects="geometry", exposure=far.true.exposure)
    assert np.array_equal(lab_lit.hit, far.turned.hit)
    assert np.abs(lab_lit.rgb[both] - far.turned.rgb[both]).max() > 0.05


def test_at_rest_all_four_agree():
    v = rr.terrell_views(shapes.cube(1.0), 0.0, 5.0, texture=rr.checker(0.25), size=(32, 32))
    assert v.gamma == 1.0 and v.turn == 0.0
    for im in v.images[1:]:
        assert np.array_equal(im.hit, v.rest.hit)
        assert np.abs(im.rgb - v.rest.rgb).max() < 1e-12


def test_near_body_is_not_just_turned():
    """At a few body sizes the true image is bent: it differs from the turned one by more
    than a pixel's worth (the turn holds only in the narrow-angle limit)."""
    v = rr.terrell_views(shapes.cube(1.0), 0.9, 3.0, texture=rr.checker(0.25), size=(64, 64))
    dx, xor, n = _discrepancy(v)
    assert dx > 0.05 and xor > 0.02 * n


def test_body_argument_gives_its_texture_and_emission():
    mesh, tex = shapes.cube(1.0), rr.checker(0.25)
    emi = rr.Reflectance(light=(-0.3, -1.0, 0.5), ambient=0.4)
    body = rr.Body(mesh, rc.Inertial([0.2, 0, 0]), texture=tex, emission=emi)
    a = rr.terrell_views(body, 0.7, 6.0, size=(24, 24))
    b = rr.terrell_views(mesh, 0.7, 6.0, texture=tex, emission=emi, size=(24, 24))
    for x, y in zip(a.images, b.images, strict=True):
        assert np.array_equal(x.rgb, y.rgb)
    assert np.array_equal(a.true.hit, b.true.hit)


def test_pinhole_and_effects():
    v = rr.terrell_views(shapes.sphere(1.0, n_theta=12, n_phi=24), 0.5, 8.0, size=(24, 24),
                         projection="pinhole", effects="all")
    assert isinstance(v.true.camera, rc.PinholeCamera)
    assert v.true.effects == "all"
    assert np.nanmax(np.abs(v.rest.doppler - 1)) < 1e-12       # bodies at rest: D = 1
    # seen from (nearly) across the motion: D = 1/(gamma (1 + beta d_x)), d towards the source
    h = v.true.hit
    dx = v.true.direction[h][:, 0]
    assert np.allclose(v.true.doppler[h], 1 / (v.gamma * (1 + v.beta * dx)), rtol=1e-12)
    assert np.nanmax(v.true.doppler) < 1                 # the transverse redshift dominates


@pytest.mark.parametrize("beta", [1.0, 1.5, -0.1, np.nan, np.inf])
def test_bad_beta(beta):
    with pytest.raises(rc.RelativityError, match="beta"):
        rr.terrell_views(shapes.cube(1.0), beta, 5.0)


@pytest.mark.parametrize("beta", ["0.5", None, [0.5, 0.0, 0.0], True])
def test_beta_not_a_number(beta):
    with pytest.raises(ValueError, match="beta"):
        rr.terrell_views(shapes.cube(1.0), beta, 5.0)


@pytest.mark.parametrize("distance", [0.0, -3.0, 0.8, np.sqrt(3) / 2, np.nan])
def test_bad_distance(distance):
    # the unit cube reaches sqrt(3)/2 from its centre
    with pytest.raises(ValueError, match="distance"):
        rr.terrell_views(shapes.cube(1.0), 0.5, distance)


@pytest.mark.parametrize(("kwargs", "word"), [
    ({"projection": "fisheye"}, "projection"),
    ({"size": (0, 10)}, "size"),
    ({"fov_deg": 0.0}, "fov_deg"),
    ({"effects": "colour"}, "effects"),
    ({"supersample": 0}, "supersample"),
])
def test_bad_options(kwargs, word):
    with pytest.raises(ValueError, match=word):
        rr.terrell_views(shapes.cube(1.0), 0.5, 5.0, **kwargs)


def test_bad_body():
    with pytest.raises(TypeError, match="mesh"):
        rr.terrell_views("cube", 0.5, 5.0)
