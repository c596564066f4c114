"""The ray-traced camera presets (relcourse.scenes.camera) and Scene.bodies.

Every preset renders; what each is meant to show is measured on its pixels and compared
with formulas computed here, independently of the renderer: the passing cube shows its
trailing face, the globe keeps a circular outline, the street's resting houses are seen
where the aberration formula puts them, and the rocket is invisible before its horizon
time x0 - 1/alpha and visible after.
"""

import dataclasses
import pickle

import numpy as np
import pytest

import relcourse as rc
from relcourse import render as rr
from relcourse import scenes, shapes
from relcourse.plotting import camera_frames
from relcourse.plotting.camera import scene_bodies, scene_cameras
from relcourse.render.camera_rays import pixel_directions
from relcourse.scenes import FrozenMapping, Scene, SceneBody
from relcourse.scenes import camera as camera_scenes

SMALL = (96, 72)


def _unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


# ------------------------------------------------------------------- Scene.bodies
def test_the_presets_are_registered_and_describe_their_surfaces():
    assert set(camera_scenes.NAMES) <= set(scenes.names())
    for name in camera_scenes.NAMES:
        s = scenes.get(name)
        assert s.view == "camera"
        assert s.extra["texture"]["kind"] in scenes.TEXTURE_KINDS
        assert s.extra["emission"]["kind"] in scenes.EMISSION_KINDS
        t = pickle.loads(pickle.dumps(s))              # plain data: picklable values
        assert t.extra == s.extra and len(t.bodies) == len(s.bodies)


def test_every_other_preset_has_no_extra_bodies():
    for name in scenes.names():
        if name != "street_flight":
            assert scenes.get(name).bodies == ()
            assert len(scenes.get(name).all_bodies()) == 1


def test_scene_bodies_are_checked_and_frozen():
    base = dict(name="demo", figure="-", title="demo", motion=rc.Inertial([0.5, 0, 0]),
                body=shapes.cube)
    other = SceneBody(shapes.cube, rc.Inertial([0, 0, 0], a=[3, 0, 0]))
    s = Scene(**base, bodies=[other], extra={"texture": {"kind": "solid", "rgb": [1, 0, 0]}})
    assert isinstance(s.bodies, tuple) and s.bodies[0] is other
    main, second = s.all_bodies()
    assert main.motion is s.motion and main.texture == s.extra["texture"]
    assert second.texture == s.extra["texture"]      # no texture of its own: the scene's
    assert isinstance(second.texture, FrozenMapping)
    with pytest.raises(dataclasses.FrozenInstanceError):
        other.motion = rc.Inertial([0.1, 0, 0])
    with pytest.raises(ValueError, match="bodies: must be a tuple of SceneBody; got a str"):
        Scene(**base, bodies=("cube",))
    with pytest.raises(ValueError, match="bodies: must be a tuple of SceneBody"):
        Scene(**base, bodies=other)
    with pytest.raises(ValueError, match=r"texture: 'kind' must be one of"):
        SceneBody(shapes.cube, rc.Inertial([0, 0, 0]), texture={"kind": "marble"})
    with pytest.raises(ValueError, match=r"extra\['emission'\]: 'kind' must be one of"):
        Scene(**base, extra={"emission": {"kind": "laser"}})
    with pytest.raises(ValueError, match="motion: must be a relcourse Motion"):
        SceneBody(shapes.cube, "at rest")


# --------------------------------------------------------------- every preset renders
@pytest.mark.parametrize("name", camera_scenes.NAMES)
def test_each_preset_renders_every_time(name):
    s = scenes.get(name)
    frames = list(camera_frames(s, size=SMALL, effects="all"))
    assert len(frames) == len(s.t_obs)
    expo = {im.exposure for im in frames}
    assert len(expo) == 1                           # one exposure for the whole film
    assert expo.pop() == pytest.approx(rr.spectra.exposure_for(
        [b.emission for b in scene_bodies(s)]))
    for k, im in enumerate(frames):
        assert im.rgb.shape == (SMALL[1], SMALL[0], 3)
        if name == "rocket_horizon" and k == 0:
            continue                                 # 0.02 s after its horizon: a speck
        assert im.hit.mean() > 0.005, (name, k)
        # what the pixels show is the scene's time and camera
        assert im.t_obs == s.t_obs[k]


def test_each_body_of_the_street_is_drawn():
    s = scenes.get("street_flight")
    im = next(camera_frames(s, [25.0], size=(240, 120)))
    seen = set(np.unique(im.body[im.hit]).tolist())
    assert 0 in seen                                 # the road
    assert len(seen) > 10                            # and many of the 32 houses


# ----------------------------------------------------------------- the Terrell cube
def test_terrell_cube_seen_at_right_angles_shows_its_trailing_face():
    s = scenes.get("terrell_cube")
    k = s.extra["viewing_angle_deg"].index(0.0)
    moving = next(camera_frames(s, [s.t_obs[k]], size=(160, 120), effects="geometry"))
    normals = moving.normal[moving.hit]
    trailing = np.mean(normals[:, 0] < -0.99)        # the -x face (it trails the motion)
    near = np.mean(normals[:, 1] < -0.99)            # the face towards the observer
    assert trailing > 0.15 and near > 0.3
    assert not np.any(normals[:, 0] > 0.99)          # the leading face is hidden
    # at rest, at the same place and seen from the same camera, the trailing face is hidden
    at = rc.apparent_position(s.motion, [0, 0, 0], s.t_obs[k])
    still = dataclasses.replace(s, motion=rc.Inertial([0, 0, 0], a=at))
    rest = next(camera_frames(still, [s.t_obs[k]], size=(160, 120), effects="geometry"))
    assert not np.any(rest.normal[rest.hit][:, 0] < -0.99)


def test_terrell_times_see_the_centre_at_the_stated_angles():
    for name in ("terrell_cube", "terrell_globe"):
        s = scenes.get(name)
        d = s.extra["distance"]
        for t, angle in zip(s.t_obs, s.extra["viewing_angle_deg"], strict=True):
            x = rc.apparent_position(s.motion, [0, 0, 0], t)
            assert np.degrees(np.arctan2(x[0], x[1])) == pytest.approx(angle, abs=1e-9)
            assert x[1] == pytest.approx(d)


# ------------------------------------------------------------------ the Terrell globe
def test_terrell_globe_outline_is_a_circle():
    s = scenes.get("terrell_globe")
    for im in camera_frames(s, size=(120, 120), effects="geometry"):
        hit = np.asarray(im.hit)
        inner = hit[1:-1, 1:-1]
        edge = inner & ~(hit[:-2, 1:-1] & hit[2:, 1:-1] & hit[1:-1, :-2] & hit[1:-1, 2:])
        dirs = im.direction[1:-1, 1:-1][edge]
        _, _, dev = rc.fit_circle_on_sky(dirs, inside=im.direction[hit].mean(axis=0))
        pixel = np.radians(im.camera.fov_deg) / im.size[0]
        assert dev < 1.0 * pixel, (im.t_obs, dev / pixel)


# ------------------------------------------------------------------------ the street
def _aberration_to_camera(n_lab, beta):
    """Direction towards a source seen by a camera moving with ``beta`` (lab -> camera):
    n' = (n/gamma + (1 + (gamma - 1)/gamma (n.b^)) ... written out along and across beta."""
    b = np.asarray(beta, dtype=float)
    speed = np.linalg.norm(b)
    e = b / speed
    g = 1.0 / np.sqrt(1.0 - speed**2)
    par = n_lab @ e
    perp = n_lab - par[:, None] * e
    denom = 1.0 + speed * par
    return (((par + speed) / denom)[:, None] * e + perp / (g * denom)[:, None])


def test_street_houses_are_seen_where_aberration_puts_them():
    s = scenes.get("street_flight")
    beta = np.array(s.extra["camera_velocity"])
    size = (200, 100)
    for t in (10.0, 25.0):
        im = next(camera_frames(s, [t], size=size, effects="geometry"))
        (cam, pos), = scene_cameras(s, [t])
        assert np.allclose(pos, beta * t)
        bodies = s.all_bodies()
        house = np.asarray(im.hit) & (np.asarray(im.body) > 0)
        assert house.sum() > 100
        # the lab point each pixel shows: its proper hit point plus where that house stands
        a = np.array([bodies[k].motion.a for k in im.body[house]])
        n_lab = _unit(im.xp[house] + a - pos)
        want = _aberration_to_camera(n_lab, beta)
        got = pixel_directions(cam, size)[0][house]
        err = np.linalg.norm(want - got, axis=1)         # the angle between them, radians
        assert err.max() < 1e-9
        # the same, with the core's aberration formula (camera frame = S', lab = S)
        assert np.allclose(rc.aberrate(-n_lab, -beta), -got, atol=1e-9)


def test_the_house_abeam_appears_at_arccos_beta():
    s = scenes.get("street_flight")
    beta = float(s.extra["camera_velocity"][0])
    x_house = s.extra["houses_x"][4]                  # 10.0: abeam of the camera at t = 10/0.9
    t = x_house / beta
    im = next(camera_frames(s, [t], size=(400, 200), effects="geometry"))
    (cam, pos), = scene_cameras(s, [t])
    k = next(i for i, b in enumerate(s.all_bodies())
             if np.allclose(b.motion.a, [x_house, 1.6, 0.0]))
    centre = np.array([x_house, 1.6, 0.3])            # the house's middle, beside the camera
    n = _unit(centre - pos)
    assert abs(n[0]) < 1e-12                           # at 90 deg in the lab
    seen = _aberration_to_camera(n[None, :], [beta, 0, 0])[0]
    assert np.degrees(np.arccos(seen[0])) == pytest.approx(np.degrees(np.arccos(beta)))
    dirs = pixel_directions(cam, im.size)[0]
    i, j = np.unravel_index(np.argmax(dirs @ seen), dirs.shape[:2])
    assert im.body[i, j] == k                          # that pixel shows that house


# ------------------------------------------------------------------------ the rocket
def test_rocket_first_visible_is_its_horizon():
    s = scenes.get("rocket_horizon")
    m = s.motion
    horizon = m.x0[0] - 1.0 / m.alpha                  # v0 = 0: the pivot's x
    assert s.extra["first_visible"] == pytest.approx(horizon, abs=1e-12)
    l = s.mesh().vertices[:, 0]
    assert np.all(1.0 + m.alpha * l > 0)               # a physical Born-rigid body
    assert np.allclose(m.first_visible(s.mesh().vertices), horizon, atol=1e-9)


def test_rocket_is_invisible_before_its_horizon_and_visible_after():
    s = scenes.get("rocket_horizon")
    fv = s.extra["first_visible"]
    size = (160, 120)
    before = list(camera_frames(s, [fv - 1.0, fv - 1e-3], size=size))
    assert all(not im.hit.any() for im in before)
    after = list(camera_frames(s, [fv + 0.1, fv + 0.5, 2.0], size=size))
    assert all(im.hit.any() for im in after)
    # just after the horizon the rocket is seen far away, near +x (where it came from)
    early = after[0]
    d = early.direction[early.hit]
    assert np.degrees(np.arccos(d[:, 0])).max() < 15.0
    assert np.linalg.norm(early.x_em[early.hit], axis=1).min() > 10.0
    # then it seems to rush in: its image spans more and more of the sky
    span = [np.ptp(np.degrees(np.arctan2(im.direction[im.hit][:, 1],
                                         im.direction[im.hit][:, 0])))
            for im in after]
    assert span[0] < span[1] < span[2]


def test_rocket_light_left_on_the_light_cone():
    s = scenes.get("rocket_horizon")
    im = next(camera_frames(s, [0.0], size=SMALL))
    h = np.asarray(im.hit)
    xe = im.x_em[h]
    assert np.allclose(np.linalg.norm(xe, axis=1), 0.0 - im.t_em[h], rtol=1e-9)
    assert np.allclose(rc.apparent_position(s.motion, im.xp[h], 0.0), xe, atol=1e-9)


# ---------------------------------------------------------- every preset, or one line why
@pytest.mark.parametrize("name", scenes.names())
def test_every_preset_renders_or_says_why(name):
    s = scenes.get(name)
    try:
        frames = list(camera_frames(s, s.t_obs[:2], size=(24, 16)))
    except ValueError as err:                  # RelativityError included
        msg = str(err)
        assert "\n" not in msg and len(msg) < 400
        has_faces = all(len(b.mesh().faces) for b in s.all_bodies())
        renderable = isinstance(s.motion, rc.Inertial | rc.BornRigid)
        valid = s.extra.get("valid", True)
        # only these reasons: no surface, a motion the renderer does not draw, a body
        # beyond its rigid limit, or nothing visible at any of the times
        assert (not has_faces and "has none" in msg) or (not renderable and "not " in msg) \
            or (not valid and "1 + alpha" in msg) or "nothing is seen" in msg, msg
        return
    assert len(frames) == min(2, len(s.t_obs))
    assert all(im.rgb.shape == (16, 24, 3) and np.isfinite(im.rgb).all() for im in frames)
