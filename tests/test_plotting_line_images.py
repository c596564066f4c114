"""Camera images of thin bodies (relcourse.plotting.line_images), against closed forms.

The expected directions come from the one-dimensional time-delay solution of a rod on the
line of sight, x_app = q / (1 + beta sgn q), and from the paper's eq. (23) for a line
across its motion, x_app(z) = beta (t - sqrt(beta^2 t^2 + (1 - beta^2) z^2)) / (1 - beta^2),
written out here independently of the engine; the camera projection is the equidistant
map psi (cos chi, sin chi) computed from the camera's right / up / forward axes by hand.
"""

import numpy as np
import pytest

import relcourse as rc
import relcourse.plotting as rcp
from relcourse import shapes
from relcourse.plotting.line_images import MAX_JOIN_DEG, line_image_points


def _fisheye_deg(directions, forward, up):
    """Equidistant image coordinates (deg) by hand: right = forward x up."""
    f = np.asarray(forward, float) / np.linalg.norm(forward)
    u = np.asarray(up, float) - np.dot(up, f) * f
    u /= np.linalg.norm(u)
    r = np.cross(f, u)
    d = np.asarray(directions, float)
    d = d / np.linalg.norm(d, axis=-1, keepdims=True)
    X, Y, Z = d @ r, d @ u, d @ f
    psi = np.degrees(np.arccos(np.clip(Z, -1, 1)))
    chi = np.arctan2(Y, X)
    return np.stack([psi * np.cos(chi), psi * np.sin(chi)], axis=-1)


def test_rod_on_the_line_of_sight_is_seen_end_on_and_split_when_the_observer_is_inside():
    beta, length = 0.7, 4.0
    gamma = 1 / np.sqrt(1 - beta**2)
    rod = shapes.line_segment([0, 0, 0], [length, 0, 0], n=41)
    lam = np.linspace(0.0, 1.0, 41)
    m = rc.Inertial([beta, 0, 0])
    for t in (-10.0, -2.0, 5.0):
        q = beta * t + lam * length / gamma           # where each point *is* at t_obs
        x_app = q / (1 + beta * np.sign(q))
        im = line_image_points(rod, m, t, direction=[0, 1, 0], up=[0, 0, 1])
        side = np.sign(x_app)                          # -x: 90 deg left, +x: 90 deg right
        np.testing.assert_allclose(im.xy[:, 0], 90.0 * side, atol=1e-9)
        np.testing.assert_allclose(im.xy[:, 1], 0.0, atol=1e-9)
        # the Doppler factor of the axis, approaching / receding
        d_axis = np.where(side < 0, np.sqrt((1 + beta) / (1 - beta)),
                          np.sqrt((1 - beta) / (1 + beta)))
        np.testing.assert_allclose(im.doppler, d_axis, rtol=1e-9)
        # no line is drawn across the observer: every joined pair is on one side
        assert np.all(side[im.segments[:, 0]] == side[im.segments[:, 1]])
    inside = line_image_points(rod, m, -2.0, direction=[0, 1, 0])
    assert {-90.0, 90.0} == set(np.round(inside.xy[:, 0], 6))     # two images at once
    assert len(inside.segments) == 40 - 1                          # one edge is cut


def test_the_V_at_t_obs_0_is_imaged_as_two_points_and_its_tip_has_no_direction():
    beta = 0.9
    bg = beta / np.sqrt(1 - beta**2)
    line = shapes.line_segment([0, 0, -10], [0, 0, 10], n=21)     # z = -10, -9, ..., 10
    im = line_image_points(line, rc.Inertial([beta, 0, 0]), 0.0, direction=[0, 1, 0])
    tip = 10                                                        # z = 0: at the observer
    assert np.isnan(im.xy[tip]).all() and np.isnan(im.doppler[tip])
    up = np.r_[11:21]
    down = np.r_[0:10]
    # each arm x = -beta gamma |z| points back at arctan(1 / (beta gamma)) from -x
    a = np.degrees(np.arctan(1 / bg))
    np.testing.assert_allclose(im.xy[up], [[-90 * np.cos(np.radians(a)),
                                            90 * np.sin(np.radians(a))]] * 10, atol=1e-7)
    np.testing.assert_allclose(im.xy[down], [[-90 * np.cos(np.radians(a)),
                                              -90 * np.sin(np.radians(a))]] * 10, atol=1e-7)


@pytest.mark.parametrize("t", [-6.0, 3.0, 10.0])
def test_a_line_across_its_motion_matches_eq_23_through_a_tilted_camera(t):
    beta = 0.9
    z = np.linspace(-10.0, 10.0, 51)
    x = beta * (t - np.sqrt(beta**2 * t**2 + (1 - beta**2) * z**2)) / (1 - beta**2)
    expect = _fisheye_deg(np.stack([x, 0 * z, z], axis=-1), [1, 2, -0.5], [0.3, 0, 1])
    line = shapes.line_segment([0, 0, -10], [0, 0, 10], n=51)
    im = line_image_points(line, rc.Inertial([beta, 0, 0]), t, direction=[1, 2, -0.5],
                           up=[0.3, 0, 1])
    np.testing.assert_allclose(im.xy, expect, atol=1e-8)
    sep = np.degrees(np.arccos(np.clip(np.einsum(
        "ij,ij->i", im.directions[:-1], im.directions[1:]), -1, 1)))
    assert len(im.segments) == np.count_nonzero(sep < MAX_JOIN_DEG)


def test_the_figure_has_one_fixed_camera_and_one_dot_per_visible_point():
    rod = shapes.line_segment([0, 0, 0], [4, 0, 0], n=21)
    m = rc.Inertial([0.7, 0, 0])
    times = [-10.0, -2.0, 0.0, 10.0]
    fig = rcp.line_images(rod, m, times, direction=[0, 1, 0], fov_deg=200, title="rod")
    axes = [ax for ax in fig.axes if ax.get_title().startswith("t_obs")]
    assert len(axes) == 4 and len(fig.relcourse_images) == 4
    assert {ax.get_xlim() for ax in axes} == {(-100.0, 100.0)}
    assert {ax.get_ylim() for ax in axes} == {(-100.0, 100.0)}
    for ax, im, t in zip(axes, fig.relcourse_images, times, strict=True):
        ref = line_image_points(rod, m, t, [0, 1, 0], [0, 0, 1])
        np.testing.assert_array_equal(im.xy, ref.xy)
        dots = ax.collections[-1].get_offsets()            # the coloured dots, drawn last
        assert len(dots) == np.isfinite(ref.xy).all(axis=1).sum()
    # at t_obs = 0 the rear end sits at the observer: no direction, no dot
    assert np.isnan(fig.relcourse_images[2].xy[0]).all()
    # one Doppler scale for all panels, symmetric about D = 1 on a log scale
    d = np.sqrt(1.7 / 0.3)
    cbar = [ax for ax in fig.axes if ax not in axes]
    assert len(cbar) == 1
    lo, hi = cbar[0].get_ylim()
    assert lo == pytest.approx(1 / d) and hi == pytest.approx(d)


def test_default_camera_looks_along_the_normal_of_a_body_around_the_observer():
    # the circle of fig. 4 surrounds the observer at t_obs = 0: its image is the horizon
    ring = shapes.circle(1.0, n=64)
    fig = rcp.line_images(ring, rc.Inertial([0.9, 0, 0]), 0.0)
    cam = fig.relcourse_camera
    assert abs(abs(cam["direction"][2]) - 1) < 1e-12       # straight up or down
    assert np.cross(cam["direction"], cam["up"])[0] > 0     # +x on the right
    psi = np.hypot(*fig.relcourse_images[0].xy.T)
    np.testing.assert_allclose(psi, 90.0, atol=1e-9)        # all on the 90 deg circle
    chi = np.degrees(np.arctan2(*fig.relcourse_images[0].xy.T[::-1]))
    assert np.ptp(chi) > 340                                # the whole way round


def test_a_body_not_visible_yet_is_said_so():
    m = rc.BornRigid(10.0, v0=0.2, x0=[1, 3, 3])             # fig. 30: seen from 0.8775 s
    seg = shapes.line_segment([0, 0, 0], [0.01, 0, 0], n=3)
    im = line_image_points(seg, m, 0.5, direction=[1, 3, 3])
    assert np.isnan(im.xy).all() and len(im.segments) == 0
    fig = rcp.line_images(seg, m, [0.5, 2.0], direction=[1, 3, 3], fov_deg=60)
    assert "nothing visible yet" in [t.get_text() for t in fig.axes[0].texts]
    with pytest.raises(ValueError, match="t_obs: no point"):
        rcp.line_images(seg, m, [0.5])                     # no camera to aim


@pytest.mark.parametrize(("kw", "match"), [
    ({"fov_deg": 0}, "fov_deg"), ({"fov_deg": 400}, "fov_deg"),
    ({"direction": [0, 0, 0]}, "direction"), ({"t_obs": np.arange(13.0)}, "at most 12"),
    ({"t_obs": []}, "at least one"), ({"mesh": np.zeros((3, 3))}, "mesh"),
    ({"doppler_range": (2.0, 1.0)}, "doppler_range"), ({"cols": 0}, "cols"),
    ({"t_obs": [np.nan]}, "t_obs"),
])
def test_bad_input_names_the_parameter(kw, match):
    args = {"mesh": shapes.line_segment([0, 0, 0], [1, 0, 0], n=3),
            "motion": rc.Inertial([0.5, 0, 0]), "t_obs": [1.0]}
    args.update({k: kw.pop(k) for k in list(kw) if k in args})
    with pytest.raises((ValueError, rc.RelativityError), match=match):
        rcp.line_images(args["mesh"], args["motion"], args["t_obs"], **kw)
