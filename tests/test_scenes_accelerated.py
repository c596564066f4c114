"""Tests of relcourse.scenes.accelerated: the paper's section-3 presets.

Parameters are checked against the paper's text (figs. 22-36, the cones figure), the
physics against the paper's corrected equations (relcourse.errata, the book's errata page).
"""

import math

import numpy as np
import pytest

import relcourse as rc
from relcourse import scenes
from relcourse.scenes import camera
from relcourse.shapes import Mesh

# the paper's accelerated scenes (the ray-traced camera scenes of scenes.camera are not)
ACCEL = [n for n in scenes.names()
         if isinstance(scenes.get(n).motion, rc.BornRigid | rc.EqualAcceleration)
         and n not in camera.NAMES]
INVALID = [n for n in ACCEL if scenes.get(n).extra.get("valid") is False]
VALID = [n for n in ACCEL if n not in INVALID]


def test_the_required_figures_are_covered():
    figures = {scenes.get(n).figure for n in ACCEL}
    for k in range(22, 37):
        assert f"fig. {k}" in figures, k
    for label in ("fig. funky", "fig. 35_new", "fig. 35_new_new", "fig. cones (left)",
                  "fig. cones (right)"):
        assert label in figures
    assert {"fig24_point", "fig26_rod_length", "fig32_cutoff_sphere"} <= set(ACCEL)
    assert all(n.startswith(("fig", "sec")) for n in ACCEL)


@pytest.mark.parametrize("name", ACCEL)
def test_scene_fields(name):
    s = scenes.get(name)
    assert s.name == name and s.title and s.t_obs
    assert all(isinstance(t, float) for t in s.t_obs)
    assert s.view in {"shape", "camera", "doppler", "lightcone", "minkowski", "curve"}
    mesh = s.mesh()
    assert isinstance(mesh, Mesh) and mesh.n_vertices >= 1
    assert s.mesh() is not mesh                      # a new object on every call


@pytest.mark.parametrize("name", VALID)
def test_every_valid_scene_computes_at_its_times(name):
    s = scenes.get(name)
    mesh = s.mesh()
    for t in s.t_obs:
        seen = rc.apparent(mesh, s.motion, t)
        vis = seen.visible
        assert np.array_equal(vis, rc.visible(s.motion, mesh.vertices, t))
        assert np.all(np.isfinite(seen.vertices[vis])) and np.all(np.isnan(seen.vertices[~vis]))
        assert np.all(seen.doppler[vis] > 0)
        # every visible vertex sits on the past light cone
        r = np.linalg.norm(seen.vertices[vis], axis=1)
        assert np.allclose(t - seen.t_em[vis], r, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("name", INVALID)
def test_invalid_scenes_raise_and_say_why(name):
    s = scenes.get(name)
    mesh = s.mesh()
    ls = mesh.vertices[:, 0]
    n_bad = int(np.sum(1 + s.motion.alpha * ls <= 0))
    assert n_bad > 0
    with pytest.raises(rc.RelativityError, match=f"{n_bad} of {mesh.n_vertices}"):
        rc.apparent(mesh, s.motion, s.t_obs[0])
    assert s.extra["max_rear_extent"] == pytest.approx(1 / s.motion.alpha)
    assert "RelativityError" in s.note
    # the allowed part of the body does compute
    ok = mesh.vertices[1 + s.motion.alpha * ls > 0]
    assert np.all(np.isfinite(rc.apparent_position(s.motion, ok, 1.0)))


def _m(name):
    return scenes.get(name).motion


@pytest.mark.parametrize("name,alpha,v0,x0", [
    ("fig22_rod_worldlines", 0.15, 0.0, (0, 0, 0)),
    ("fig23_rod_worldlines", 0.9, 0.5, (1, 0, 0)),
    ("fig24_point", 0.5, 0.0, (0, 0, 0)),
    ("fig25_point_trajectories", 0.5, 0.0, (0, 0, 0)),
    ("fig26_rod_length", 0.5, 0.0, (0, 0, 0)),
    ("fig26b_rod_two_branches", 0.5, 0.0, (0, 0, 0)),
    ("fig27_disk_horizon", 0.5, 0.0, (0, 0, 0)),
    ("fig28_vertical_line", 0.5, 0.0, (0, 0, 0)),
    ("fig29_vertical_line", 0.5, 0.9, (0, 0, 0)),
    ("fig30_vertical_line", 10.0, 0.2, (1, 3, 3)),
    ("fig31_sphere", 0.5, 0.0, (0, 0, 0)),
    ("fig32_cutoff_sphere", 0.5, 0.0, (0, 0, 0)),
    ("fig33_cutoff_worldlines", 0.5, 0.0, (0, 0, 0)),
    ("fig34_circle_lightcone", 0.5, 0.0, (0, 0, 0)),
    ("fig35_sphere", 0.5, 0.9, (0, 0, 0)),
    ("fig35b_sphere_offset", 0.5, 0.0, (0, 2, 1)),
    ("fig35c_sphere_asymmetric", 0.9, 0.0, (1, 2, 1)),
    ("fig35d_cone_transverse", 0.8, 0.0, (0, 0, 0)),
    ("fig35e_cone_along_x", 0.8, 0.0, (0, 0, 0)),
    ("fig36a_sphere_alpha09", 0.9, 0.7, (0, 0, 0)),
    ("fig36b_sphere_alpha03", 0.3, 0.7, (0, 0, 0)),
    ("fig36c_sphere_alpha01", 0.1, 0.7, (0, 0, 0)),
    ("fig36d_sphere_alpha001", 0.01, 0.7, (0, 0, 0)),
])
def test_motions_are_the_papers(name, alpha, v0, x0):
    m = _m(name)
    assert isinstance(m, rc.BornRigid)
    assert (m.alpha, m.v0) == (alpha, v0)
    assert m.x0.tolist() == list(map(float, x0))


@pytest.mark.parametrize("name,t_obs", [
    ("fig28_vertical_line", (-1, 0, 2, 4, 10)),
    ("fig29_vertical_line", (-5, -1, 0, 2, 5, 15)),
    ("fig30_vertical_line", (-10, -5, 0, 5, 10)),
    ("fig31_sphere", (-1, 0, 2, 5, 10)),
    ("fig35_sphere", (-5, -3, 0, 3, 5)),
    ("fig35b_sphere_offset", (-1, 0, 2, 5, 10)),
    ("fig35c_sphere_asymmetric", (2,)),
    ("fig34_circle_lightcone", (0,)),
    ("fig27_disk_horizon", (-2,)),
    ("fig36c_sphere_alpha01", (0,)),
])
def test_times_are_the_papers(name, t_obs):
    assert scenes.get(name).t_obs == tuple(float(t) for t in t_obs)


def test_bodies_have_the_papers_sizes():
    def extent(name, axis):
        v = scenes.get(name).mesh().vertices[:, axis]
        return float(v.min()), float(v.max())

    assert extent("fig22_rod_worldlines", 0) == (-5.0, 5.0)            # l' = 10
    assert extent("fig26_rod_length", 0) == (-3.0, 3.0)                # l' = 6
    assert extent("fig26b_rod_two_branches", 0) == (-1.0, 1.0)
    assert extent("fig28_vertical_line", 1) == (-10.0, 10.0)           # length 20
    assert extent("fig30_vertical_line", 1) == (-15.0, 15.0)           # length 30
    for name, r in (("fig31_sphere", 1.0), ("fig32_cutoff_sphere", 5.0), ("fig35_sphere", 1.0)):
        v = scenes.get(name).mesh().vertices
        assert np.allclose(np.linalg.norm(v, axis=1), r)
    assert sorted(scenes.get("fig25_point_trajectories").mesh().vertices[:, 0]) == [0, 1, 2, 3]
    assert sorted(scenes.get("fig23_rod_worldlines").mesh().vertices[:, 0]) == [-3, 0, 3]
    assert sorted(scenes.get("fig33_cutoff_worldlines").mesh().vertices[:, 0]) == [-5, 0, 5]


def test_cones():
    left = scenes.get("fig35d_cone_transverse").mesh().vertices
    # unit radius, height 2 along z, shifted so that the cone point (0, 1, 0) is the origin
    assert np.allclose(left.min(axis=0), [-1, -2, -1], atol=1e-12)
    assert np.allclose(left.max(axis=0), [1, 0, 1], atol=1e-12)
    right = scenes.get("fig35e_cone_along_x").mesh().vertices
    # radius 0.5, height 1, along +x from the base centre at the origin
    assert np.allclose(right.min(axis=0), [0, -0.5, -0.5], atol=1e-12)
    assert np.allclose(right.max(axis=0), [1, 0.5, 0.5], atol=1e-12)
    base = right[np.isclose(right[:, 0], 0.0)]
    assert np.max(np.hypot(base[:, 1], base[:, 2])) == pytest.approx(0.5)
    assert np.any(np.all(np.isclose(right, [1, 0, 0]), axis=1))          # the apex


def test_fig22_right_end_acceleration_eq_30():
    s = scenes.get("fig22_rod_worldlines")
    a = s.motion.proper_acceleration([5.0, 0, 0])
    assert float(a) == pytest.approx(2 * 0.15 / (2 + 0.15 * 10))


def test_fig24_eqs_38_39():
    s = scenes.get("fig24_point")
    a = s.motion.alpha
    x = np.linspace(*s.extra["t_obs_range"], 50)
    app = rc.apparent_position(s.motion, [0, 0, 0], x)[:, 0]
    assert np.allclose(app, x**2 * a / (2 + 2 * x * a), rtol=1e-12)
    assert s.extra["first_visible"] == float(s.motion.first_visible([0, 0, 0])) == -2.0
    assert s.extra["t_obs_range"][0] > -2.0


def test_fig26b_length_is_continuous_at_sqrt3():
    s = scenes.get("fig26b_rod_two_branches")
    mesh = s.mesh()
    ends = mesh.vertices[[np.argmin(mesh.vertices[:, 0]), np.argmax(mesh.vertices[:, 0])]]
    lengths = [np.diff(rc.apparent_position(s.motion, ends, math.sqrt(3) + d)[:, 0])[0]
               for d in (-1e-8, 1e-8)]
    assert lengths[0] == pytest.approx(lengths[1], abs=1e-6)
    assert lengths[0] == pytest.approx(1.0718, abs=5e-5)


def test_fig27_nothing_visible_exactly_at_the_horizon():
    s = scenes.get("fig27_disk_horizon")
    seen = rc.apparent(s.mesh(), s.motion, s.t_obs[0])
    assert not seen.visible.any() and np.all(np.isnan(seen.vertices))
    assert rc.apparent(s.mesh(), s.motion, s.t_obs[0] + 1e-9).visible.all()


def test_fig28_parabola_at_t_obs_0():
    s = scenes.get("fig28_vertical_line")
    mesh = s.mesh()
    x = rc.apparent_position(s.motion, mesh.vertices, 0.0)
    assert np.allclose(x[:, 0], 0.5 * mesh.vertices[:, 1] ** 2 / 2, rtol=1e-13, atol=1e-15)


@pytest.mark.parametrize("name,horizon", [
    ("fig29_vertical_line", -2 * math.sqrt(19)),
    ("fig30_vertical_line", 1 - math.sqrt(1.2 / 0.8) / 10),
])
def test_visibility_horizons_of_figs_29_30(name, horizon):
    s = scenes.get(name)
    assert s.extra["first_visible"] == pytest.approx(horizon, rel=1e-14)
    mesh = s.mesh()
    shown = [bool(rc.apparent(mesh, s.motion, t).visible.any()) for t in s.t_obs]
    assert shown == [t > horizon for t in s.t_obs]
    if name == "fig30_vertical_line":
        assert shown == [False, False, False, True, True]            # erratum 66
        assert "0.8775" in s.note


def test_fig31_sphere_at_t_obs_0_is_shifted_by_r2_alpha_over_2():
    s = scenes.get("fig31_sphere")
    seen = rc.apparent(s.mesh(), s.motion, 0.0)
    centre = np.array([0.25, 0.0, 0.0])                               # eq. (49)
    assert np.allclose(np.linalg.norm(seen.vertices - centre, axis=1), 1.0, rtol=1e-13)


def test_fig34_circle_eq_50():
    s = scenes.get("fig34_circle_lightcone")
    mesh = s.mesh()
    x = rc.apparent_position(s.motion, mesh.vertices, 0.0)
    assert np.allclose(x[:, 0], 0.25 + mesh.vertices[:, 0], atol=1e-14)
    assert np.array_equal(x[:, 1], mesh.vertices[:, 1])


def test_fig36_tends_to_the_inertial_sphere():
    names = ["fig36a_sphere_alpha09", "fig36b_sphere_alpha03", "fig36c_sphere_alpha01",
             "fig36d_sphere_alpha001"]
    beta = scenes.get(names[0]).extra["inertial_limit_beta"]
    mesh = scenes.get(names[0]).mesh()
    inertial = rc.apparent_position(rc.Inertial(beta), mesh.vertices, 0.0)
    dev = [np.max(np.linalg.norm(rc.apparent(mesh, scenes.get(n).motion, 0.0).vertices
                                 - inertial, axis=1)) for n in names]
    assert np.all(np.diff(dev) < 0)
    assert dev[-1] < 0.02 < dev[0]
    assert tuple(scenes.get(n).motion.alpha for n in names) == scenes.get(
        names[0]).extra["alpha_family"]


def test_bell_scene_string_stretches():
    s = scenes.get("sec31_bell_spaceships")
    assert isinstance(s.motion, rc.EqualAcceleration)
    t = np.linspace(*s.extra["t_range"], 7)
    L = rc.proper_length(s.motion, 0.0, 1.0, t, frame="common")
    assert np.allclose(L, np.sqrt(1 + (0.5 * t) ** 2), rtol=1e-13)
    assert np.allclose(s.motion.first_visible([[0, 0, 0], [1, 0, 0]]), [-2.0, -1.0])


def test_notes_flag_the_papers_contradictions():
    assert "l'/2 < 1/alpha" in scenes.get("fig26_rod_length").note
    assert "cut-off" in scenes.get("fig32_cutoff_sphere").note
    assert "cannot show" in scenes.get("fig30_vertical_line").note
    assert "-1" in scenes.get("fig29_vertical_line").note
    assert "no radius" in scenes.get("fig27_disk_horizon").note
    for n in ("fig32_cutoff_sphere", "fig26_rod_length", "fig23_rod_worldlines",
              "fig33_cutoff_worldlines"):
        assert n in INVALID
