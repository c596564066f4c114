"""The inertial presets (relcourse.scenes.inertial): every scene builds and runs, its
parameters are the paper's (typed here from the paper's text), and what its caption says
holds, checked against the paper's corrected closed forms."""

import re

import numpy as np
import pytest

import relcourse as rc
from relcourse import scenes, shapes
from relcourse.scenes import camera, inertial

VIEWS = {"shape", "camera", "doppler", "lightcone", "minkowski", "curve"}
# the paper's inertial scenes (the ray-traced camera scenes of scenes.camera are not rows)
INERTIAL = [n for n in scenes.names() if isinstance(scenes.get(n).motion, rc.Inertial)
            and n not in camera.NAMES]
FAST_NE = [0.45, -0.45, 0.9 / np.sqrt(2)]


def test_the_module_registers_the_inertial_scenes():
    assert inertial.__all__ == []
    assert len(INERTIAL) >= 25
    assert sorted(row.name for row in inertial._PRESETS) == sorted(INERTIAL)


# ----------------------------------------------------------------- the table
@pytest.mark.parametrize("row", inertial._PRESETS, ids=lambda r: r.name)
def test_each_row_is_read_into_its_scene(row):
    s = scenes.get(row.name)
    assert (s.figure, s.title, s.view, s.note) == (row.figure, row.title, row.view, row.note)
    assert s.t_obs == tuple(float(t) for t in row.t_obs)
    assert isinstance(s.motion, rc.Inertial)
    assert np.array_equal(s.motion.beta, np.asarray(row.beta, dtype=float))
    assert np.array_equal(s.motion.a, np.asarray(row.a, dtype=float))
    # the body: the factory of the shapes module called directly with the row's arguments
    kind, kwargs, name = row.body
    mesh = s.mesh()
    if kind == "graph_surface":
        f = {"z = sin x": lambda x, y: np.sin(x),
             "z = x^2 + y^2": lambda x, y: x**2 + y**2}[kwargs["surface"]]
        ref = shapes.graph_surface(f, **{k: v for k, v in kwargs.items() if k != "surface"})
    elif kind == "point":
        ref = shapes.Mesh([kwargs.get("xp", (0.0, 0.0, 0.0))], name="point")
    elif kind == "example_mesh":
        from relcourse.mesh_files import example_mesh

        ref = example_mesh(kwargs["name"])
    else:
        ref = getattr(shapes, kind)(**kwargs)
    assert np.array_equal(mesh.vertices, ref.vertices)
    assert np.array_equal(mesh.faces, ref.faces) and np.array_equal(mesh.edges, ref.edges)
    assert mesh.grid_shape == ref.grid_shape
    assert mesh.name == (name if name is not None else ref.name)
    # a camera row aims at the apparent reference point (checked in detail below)
    if row.camera is not None:
        assert s.extra["camera_up"] == row.camera[0] and s.extra["fov_deg"] == row.camera[1]
        assert s.extra["projection"] == "pinhole"
        assert len(s.extra["camera_direction"]) == len(s.t_obs)


_NUM = r"-?\d+(?:\.\d+)?"


@pytest.mark.parametrize("name", INERTIAL)
def test_titles_agree_with_the_parameters(name):
    # The one-line titles state numbers in words; they must be the scene's numbers.
    s = scenes.get(name)
    title = s.title
    m = re.search(rf"beta = ({_NUM}) along ([xyz])", title)
    if m:
        beta = np.zeros(3)
        beta["xyz".index(m.group(2))] = float(m.group(1))
        assert np.allclose(s.motion.beta, beta, rtol=0, atol=1e-15), title
    m = re.search(rf"\ba = \(({_NUM}), ({_NUM}), ({_NUM})\)", title)
    if m:
        assert np.allclose(s.motion.a, [float(g) for g in m.groups()], atol=1e-15), title
    elif re.search(r"\ba = 0\b", title):
        assert np.all(s.motion.a == 0), title
    m = re.search(rf"[Ss]phere r = ({_NUM})", title)
    if m:
        r = np.linalg.norm(s.mesh().vertices, axis=1)
        assert np.allclose(r, float(m.group(1))), title
    m = re.search(rf"t_obs = ((?:{_NUM}, )+{_NUM})$", title)
    if m:
        assert s.t_obs == tuple(float(t) for t in m.group(1).split(", ")), title
    m = re.search(rf"moving down \(-z\) at ({_NUM})|speed ({_NUM})", title)
    if m:
        speed = float(m.group(1) or m.group(2))
        assert np.linalg.norm(s.motion.beta) == pytest.approx(speed, abs=1e-12), title
        if "down" in title:
            assert s.motion.beta[2] < 0, title


@pytest.mark.parametrize("name", INERTIAL)
def test_every_scene_builds_and_apparent_runs(name):
    s = scenes.get(name)
    assert re.fullmatch(r"(fig\d\d|fig_exotic|doppler_fig_\d|doplol|camera)_[a-z0-9_]+", name)
    assert s.figure and s.title and s.view in VIEWS
    assert isinstance(s.t_obs, tuple) and s.t_obs
    assert all(isinstance(t, float) for t in s.t_obs)
    body = s.mesh()
    assert isinstance(body, rc.Mesh) and body.n_vertices >= 1
    assert s.mesh() is not body  # a fresh mesh on every call
    for t in s.t_obs:
        seen = rc.apparent(body, s.motion, t)
        assert seen.faces is body.faces and seen.edges is body.edges
        assert seen.visible.all() and np.isfinite(seen.vertices).all()
        assert np.isfinite(seen.doppler).all() and np.all(seen.doppler > 0)


def test_the_required_figures_are_covered():
    figures = {scenes.get(n).figure for n in INERTIAL}
    wanted = {f"fig. {k}" for k in (2, 3, 4, 5, 6, 7, 8, 10, 11, 12, 13, 14, 16, 17, 18, 19)}
    wanted |= {"fig. 8_new", "figExotic", "doppler_fig_2", "doppler_fig_3", "doppler_fig_4",
               "doplol", "camera (concluding remarks)"}
    assert wanted <= figures, wanted - figures
    exotic = {scenes.get(n).mesh().name for n in INERTIAL if scenes.get(n).figure == "figExotic"}
    assert exotic == {"cone", "torus", "cow"}


# The paper's parameters, typed from its text (section 2 and the concluding remarks).
PAPER = {
    "fig05_sphere": ([0.5, 0, 0], [0, 0, 0], (-10, -5, 0, 5, 10)),
    "fig06_sphere": ([0.7, 0, 0], [0, 0, 0], (-10, -5, 0, 5, 10)),
    "fig07_sphere": (FAST_NE, [0, 0, 0], None),
    "fig08_camera": ([0.7, 0, 0], [0, 0, 0], (-5, 5)),
    "fig08_new_offset_sphere": ([0.9, 0, 0], [0, 4, 0], None),
    "fig10_rod": ([0.7, 0, 0], [0, 0, 0], (-10, -5, 0, 5, 10)),
    "fig12_vertical_line": ([0.9, 0, 0], [0, 0, 0], (-6, -3, 0, 3, 6, 10)),
    "fig13_vertical_line_oblique": (FAST_NE, [0, 0, 0], (-10, -5, 0, 5, 10, 15)),
    "fig14_sine_surface": ([0.9, 0, 0], [0, 0, 0], (-1, 0, 1, 2, 5)),
    "fig16_sine_surface_oblique": (
        0.9 * np.array([np.sin(np.pi / 6) * np.cos(np.pi / 4),
                        np.sin(np.pi / 6) * np.sin(np.pi / 4), np.cos(np.pi / 6)]),
        [1, -3, -0.6], (-1, 0, 1, 2, 5)),
    "fig17_paraboloid": ([0, 0, 0.8], [0, 0, 0], (-1, 0, 1, 2, 5)),
    "fig18_cube": ([0.7, 0, 0], [1, 0, 0], (-1, 0, 0.5, 1, 3)),
    "fig19_icosahedron": ([0.9, 0, 0], [0, 0, 0], (-2, -1, 0.5, 1, 3)),
    "doppler_fig_2_sphere": ([0.2, 0, 0], [0, 0, 0], (-10, -5, 0, 2, 5, 10)),
    "doppler_fig_4_sphere": ([0.6, 0, 0], [0, 0, 0], (-2, -1, 0, 1, 2, 3)),
    "doplol_sphere_oblique": ([0.15, 0.15, 0.3 / np.sqrt(2)], [1, 0, 0],
                              (-10, -5, 0, 1, 2, 5)),
    "camera_concluding": ([0.9, 0, 0], [0, 10, 0], (-3, 0, 1, 10, 15)),
    "fig_exotic_cow": ([0, 0, -0.95], [0, 0, 0], (0,)),
}


@pytest.mark.parametrize("name", sorted(PAPER))
def test_parameters_are_the_papers(name):
    beta, a, times = PAPER[name]
    s = scenes.get(name)
    assert np.allclose(s.motion.beta, beta, rtol=0, atol=1e-15)
    assert np.allclose(s.motion.a, a, rtol=0, atol=1e-15)
    if times is not None:
        assert s.t_obs == tuple(float(t) for t in times)


def test_bodies_have_the_papers_sizes():
    def radius(name):
        v = scenes.get(name).mesh().vertices
        return np.linalg.norm(v, axis=1)

    for n in ("fig05_sphere", "fig06_sphere", "fig07_sphere", "fig21_sphere_curvature",
              "camera_concluding"):
        assert np.allclose(radius(n), 2.0)
    for n in ("doppler_fig_2_sphere", "doppler_fig_4_sphere", "doplol_sphere_oblique"):
        assert np.allclose(radius(n), 1.0)
    rod = scenes.get("fig10_rod").mesh().vertices
    assert np.allclose(rod[[0, -1]], [[0, 0, 0], [4, 0, 0]])
    line = scenes.get("fig12_vertical_line").mesh().vertices
    assert np.allclose(line[[0, -1]], [[0, 0, -10], [0, 0, 10]])
    cube = scenes.get("fig18_cube").mesh().vertices
    assert np.allclose(np.abs(cube).max(axis=0), 0.5)
    ico = scenes.get("fig19_icosahedron").mesh()
    seg = ico.vertices[ico.edges]
    assert np.isclose(np.linalg.norm(seg[:, 1] - seg[:, 0], axis=1).sum() / 30, 1.0)
    sine = scenes.get("fig14_sine_surface").mesh().vertices
    assert np.allclose(sine[:, 2], np.sin(sine[:, 0]))
    assert np.isclose(sine[:, 0].min(), -np.pi) and np.isclose(sine[:, 1].max(), 1.0)
    assert scenes.get("doppler_fig_2_sphere").extra["wavelength_nm"] == 580.0


# ----------------------------------------------------------------- captions and text
def test_fig02_caption():
    s = scenes.get("fig02_point")
    ev = rc.emission_event(s.motion, s.mesh().vertices, s.t_obs[0])
    assert ev.t_em[0] == pytest.approx(2 / 3) and ev.x_em[0, 0] == pytest.approx(1 / 3)


@pytest.mark.parametrize("name, x_prime", [("fig12_vertical_line", 10.0),
                                           ("fig03_vertical_line", 1.0)])
def test_vertical_lines_follow_eq_23(name, x_prime):
    # Eq. (23) (erratum 15, PASS); fig. 3's line lies along y instead of z.
    s = scenes.get(name)
    b = s.motion.beta[0]
    body = s.mesh()
    axis = 2 if name.startswith("fig12") else 1
    lam = body.vertices[:, axis] / x_prime
    for t in s.t_obs:
        x23 = b * (t - np.sqrt(t * t * b * b + x_prime**2 * lam**2 * (1 - b * b))) / (1 - b * b)
        seen = rc.apparent(body, s.motion, t)
        assert np.allclose(seen.vertices[:, 0], x23, atol=1e-12)
        assert np.allclose(seen.vertices[:, axis], body.vertices[:, axis])
    at0 = rc.apparent(body, s.motion, 0.0).vertices  # fig. 12: the asymptotes at t_obs = 0
    g = 1 / np.sqrt(1 - b * b)
    assert np.allclose(at0[:, 0], -b * g * np.abs(body.vertices[:, axis]), atol=1e-12)


def test_fig10_rod_stretched_approaching_contracted_receding():
    # Corrected eq. (22) (erratum 14): x = q/(1 + beta sgn q), q = beta t + x' lambda/gamma
    s = scenes.get("fig10_rod")
    b, body = s.motion.beta[0], s.mesh()
    q0 = body.vertices[:, 0] * np.sqrt(1 - b * b)
    for t in s.t_obs:
        q = b * t + q0
        x = rc.apparent(body, s.motion, t).vertices[:, 0]
        assert np.allclose(x, q / (1 + b * np.sign(q)), atol=1e-12)
    length = {t: np.ptp(rc.apparent(body, s.motion, t).vertices[:, 0]) for t in s.t_obs}
    assert length[-10.0] > 4.0 > length[0.0]  # the caption: extended, then contracted
    assert length[-5.0] == pytest.approx(length[-10.0])  # both ends still approaching
    assert length[0.0] == pytest.approx(length[10.0])  # rear end at the origin: receding
    assert length[-10.0] == pytest.approx(4 * np.sqrt((1 + b) / (1 - b)))
    assert length[10.0] == pytest.approx(4 * np.sqrt((1 - b) / (1 + b)))


def test_fig11_family_of_rods():
    s = scenes.get("fig11_rod_length")
    body = s.mesh()
    for b in s.extra["betas"]:
        m = rc.Inertial([b, 0, 0])
        for t in s.t_obs:
            x = rc.apparent(body, m, t).vertices[:, 0]
            q = b * t + body.vertices[:, 0] * np.sqrt(1 - b * b)
            assert np.allclose(x, q / (1 + b * np.sign(q)), atol=1e-12)


def test_fig20_apparent_speed_is_eq_25():
    s = scenes.get("fig20_apparent_speed")
    for b in s.extra["betas"]:
        m = rc.Inertial([b, 0, 0])
        t = np.array([t for t in s.t_obs if t != 0.0])
        v = rc.apparent_velocity(m, np.zeros((t.size, 3)), t)[:, 0]
        assert np.allclose(v, np.where(t < 0, b / (1 - b), b / (1 + b)), rtol=1e-12)
    assert max(s.extra["betas"]) / (1 - max(s.extra["betas"])) > 1  # superluminal


def test_fig21_is_eq_16():
    s = scenes.get("fig21_sphere_curvature")
    body, b = s.mesh(), s.motion.beta[0]
    th, ph = body.uv.T
    x16 = (-2 * b + 2 * np.sin(th) * np.sin(ph)) / np.sqrt(1 - b * b)
    assert np.allclose(rc.apparent(body, s.motion, 0.0).vertices[:, 0], x16, atol=1e-12)


def test_doppler_fig_2_caption_all_blue_then_all_red():
    s = scenes.get("doppler_fig_2_sphere")
    body = s.mesh()
    assert np.all(rc.apparent(body, s.motion, -10.0).doppler > 1)
    assert np.all(rc.apparent(body, s.motion, 10.0).doppler < 1)
    mid = rc.apparent(body, s.motion, 0.0).doppler
    assert mid.min() < 1 < mid.max()


def test_doppler_fig_3_is_eq_doppler10():
    # lambda_r(0, phi) = lambda_s sqrt(1 - b^2) / (1 - t b^2 / sqrt(1 - b^2 + t^2 b^2)), r = 1
    s = scenes.get("doppler_fig_3_north_pole")
    b, lam_s = s.motion.beta[0], s.extra["wavelength_nm"]
    t = np.array(s.t_obs)
    D = np.array([rc.apparent(s.mesh(), s.motion, tt).doppler[0] for tt in t])
    lam10 = lam_s * np.sqrt(1 - b * b) / (1 - t * b * b / np.sqrt(1 - b * b + t * t * b * b))
    assert np.allclose(lam_s / D, lam10, rtol=1e-12)
    far = rc.apparent(s.mesh(), s.motion, -1e6).doppler[0]
    assert lam_s / far == pytest.approx(lam_s * np.sqrt((1 - b) / (1 + b)), rel=1e-9)


def test_doppler_fig_4_has_invisible_wavelengths():
    s = scenes.get("doppler_fig_4_sphere")
    lam = [s.extra["wavelength_nm"] / rc.apparent(s.mesh(), s.motion, t).doppler
           for t in s.t_obs]
    assert min(x.min() for x in lam) < 380 and max(x.max() for x in lam) > 750  # black areas


def _max_angle(name, t_index):
    s = scenes.get(name)
    seen = rc.apparent(s.mesh(), s.motion, s.t_obs[t_index])
    d = np.array(s.extra["camera_direction"][t_index])
    u = seen.vertices / np.linalg.norm(seen.vertices, axis=1)[:, None]
    return np.degrees(np.arccos(np.clip(u @ d, -1, 1))).max()


@pytest.mark.parametrize("name", ["fig08_camera", "fig08_new_offset_sphere",
                                  "fig09_rest_frame_cone", "camera_concluding"])
def test_camera_scenes_frame_the_body(name):
    s = scenes.get(name)
    assert s.view == "camera" and len(s.extra["camera_direction"]) == len(s.t_obs)
    for k, t in enumerate(s.t_obs):
        d = np.array(s.extra["camera_direction"][k])
        assert np.linalg.norm(d) == pytest.approx(1.0)
        centre = rc.apparent_position(s.motion, [0, 0, 0], t)
        assert np.allclose(d, centre / np.linalg.norm(centre))
        assert _max_angle(name, k) < s.extra["fov_deg"] / 2  # the whole body is in view
        rc.PinholeCamera(d, up=s.extra["camera_up"], fov_deg=s.extra["fov_deg"])


def test_fig08_far_sphere_looks_smaller():
    assert _max_angle("fig08_camera", 0) < _max_angle("fig08_camera", 1)


def test_fig09_half_angle():
    s = scenes.get("fig09_rest_frame_cone")
    half = np.radians(_max_angle("fig09_rest_frame_cone", 0))
    # the tangent cone from the origin to a unit sphere at distance sqrt 8
    assert np.cos(half) == pytest.approx(s.extra["cos_half_angle"], abs=2e-3)
    assert s.extra["cos_half_angle"] == pytest.approx(np.sqrt(1 - 1 / 8))


def test_fig18_observer_inside_the_cube_at_lab_time_minus_one():
    s = scenes.get("fig18_cube")
    x = s.motion.position(np.array([[-0.5, 0, 0], [0.5, 0, 0]]), -1.0)[:, 0]
    assert x[0] < 0 < x[1]
    assert x == pytest.approx([-0.057, 0.657], abs=1e-3)  # the numbers in the note
    assert "-0.057, 0.657" in s.note


def test_notes_flag_the_papers_contradictions():
    assert "erratum 14" in scenes.get("fig10_rod").note
    assert "erratum 25" in scenes.get("fig21_sphere_curvature").note
    assert "a = 0" in scenes.get("fig08_new_offset_sphere").note
    for n in ("doppler_fig_2_sphere", "doppler_fig_4_sphere", "doplol_sphere_oblique"):
        assert "errata 31-32" in scenes.get(n).note


def test_exotic_scenes_move_down_at_095():
    for n in ("fig_exotic_cone", "fig_exotic_torus", "fig_exotic_cow"):
        s = scenes.get(n)
        assert np.allclose(s.motion.beta, [0, 0, -0.95]) and s.t_obs == (0.0,)
    k = scenes.get("fig_exotic_cone").mesh()
    assert np.isclose(np.ptp(k.vertices[:, 2]), 2.0)
    assert isinstance(scenes.get("fig_exotic_torus").mesh(), shapes.Mesh)
