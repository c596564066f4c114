"""Inertial scenes of the paper (its section 2, the Doppler figures and the concluding camera).

The presets are one table, ``_PRESETS`` (a row per scene: name, figure, title, beta, a,
body, times, view, note, extras), read by one constructor. Every preset cites its figure
in ``figure`` and takes its parameters (beta, a, sizes, t_obs) from the paper's text and
captions. Where the paper leaves a parameter out, or contradicts itself or the physics,
``note`` says what is used and why.

Keys used in ``extra``:

- ``wavelength_nm``: source wavelength of the Doppler figures (580 nm, yellow).
- ``camera_direction``: one view direction per ``t_obs`` (unit 3-vectors, aimed at the
  apparent position of the body's reference point), ``camera_up`` and ``fov_deg`` (full
  field of view, degrees), as taken by :class:`relcourse.PinholeCamera`;
  ``projection``: ``"pinhole"`` (the paper's camera renders).
- ``betas``, ``t_obs_range``: the family of speeds and the time axis of the figures
  that plot a quantity against t_obs (figs. 11, 20); ``motion`` is one member.

>>> from relcourse import scenes
>>> s = scenes.get("fig18_cube")
>>> s.motion
Inertial(beta=[0.7, 0.0, 0.0], a=[1.0, 0.0, 0.0])
>>> s.t_obs
(-1.0, 0.0, 0.5, 1.0, 3.0)
"""

__all__: list[str] = []

from typing import Any, NamedTuple

import numpy as np

from ..appearance import apparent_position
from ..motion import Inertial
from . import Scene, register
from ._bodies import body


class _Preset(NamedTuple):
    """One row of the table (see :func:`_scene`)."""

    name: str
    figure: str
    title: str
    beta: Any
    body: tuple                 # (kind, keyword arguments, mesh name or None): _bodies.body
    t_obs: tuple
    a: Any = (0.0, 0.0, 0.0)
    view: str = "shape"
    note: str = ""
    camera: tuple | None = None  # (up, fov_deg): a pinhole camera aimed at every t_obs
    extra: dict | None = None


_FAST_NE = (0.45, -0.45, 0.9 / np.sqrt(2.0))  # |beta| = 0.9 (figs. 7, 13)
_SPHERE_TIMES = (-10.0, -5.0, 0.0, 5.0, 10.0)
_GRAPH_TIMES = (-1.0, 0.0, 1.0, 2.0, 5.0)
_DOPPLER_NOTE = (
    "Doppler factors use the emitting point's own clock (errata 31-32): the paper's "
    "printed eq. (doppler7) is wrong for points with beta . x' != 0, so the colours of its "
    "figure may differ from these on the parts of the sphere ahead of and behind the centre."
)
_Z_UP = (0.0, 0.0, 1.0)
_DIR16 = (np.sin(np.pi / 6) * np.cos(np.pi / 4), np.sin(np.pi / 6) * np.sin(np.pi / 4),
          np.cos(np.pi / 6))

_POINT = ("point", {}, None)
_SPHERE_1 = ("sphere", {"radius": 1.0}, None)
_SPHERE_2 = ("sphere", {"radius": 2.0}, None)
_VLINE = ("line_segment", {"start": (0.0, 0.0, -10.0), "end": (0.0, 0.0, 10.0), "n": 201},
          "vertical line")
_SINE = ("graph_surface", {"surface": "z = sin x", "x_range": (-np.pi, np.pi),
                           "y_range": (-1.0, 1.0), "nx": 61, "ny": 21}, "z = sin x")
_EXOTIC = (("cone", ("cone", {"radius": 1.0, "height": 2.0}, None)),
           ("torus", ("torus", {"major": 1.5, "minor": 0.5}, None)),
           ("cow", ("example_mesh", {"name": "cow"}, None)))

_PRESETS = (
    # ------------------------------------------------------------ section 2.1: points
    _Preset(
        "fig02_point", "fig. 2",
        "A point moving with beta = 0.5 along x, seen at t_obs = 1: t_em = 2/3, x_app = 1/3",
        beta=(0.5, 0.0, 0.0), body=_POINT, t_obs=(1.0,), view="lightcone"),
    _Preset(
        "fig03_vertical_line", "fig. 3",
        "A line from (0, -1) to (0, 1) moving with beta = 0.5 along x, light cone at t_obs = 1",
        beta=(0.5, 0.0, 0.0),
        body=("line_segment", {"start": (0.0, -1.0, 0.0), "end": (0.0, 1.0, 0.0), "n": 21},
              "vertical line"),
        t_obs=(1.0,), view="lightcone",
        note="The paper's 2+1-dimensional figure uses (t, x, y); the line lies along y and "
             "passes x = 0 at lab time 0 (a = 0). Its apparent shape is a hyperbola (eq. 23)."),
    _Preset(
        "fig04_circle", "fig. 4",
        "A unit circle moving with beta = 0.9 along x, light cone at t_obs = 0",
        beta=(0.9, 0.0, 0.0), body=("circle", {"radius": 1.0, "n": 64}, "circle"),
        t_obs=(0.0,), view="lightcone",
        note="The circle (cos psi, sin psi) lies in the xy plane, centred on the observer at "
             "lab time 0; its lab-frame points start at (cos psi / gamma, sin psi)."),
    # ------------------------------------------------------------ section 2.2: spheres
    _Preset(
        "fig05_sphere", "fig. 5",
        "Sphere r = 2, beta = 0.5 along x, a = 0, t_obs = -10, -5, 0, 5, 10",
        beta=(0.5, 0.0, 0.0), body=_SPHERE_2, t_obs=_SPHERE_TIMES,
        note="Apparent shapes (where the points are seen), not camera images (the caption "
             "says so). At t_obs = 0 the observer is inside the sphere (eq. 16)."),
    _Preset(
        "fig06_sphere", "fig. 6",
        "Sphere r = 2, beta = 0.7 along x, a = 0, t_obs = -10, -5, 0, 5, 10",
        beta=(0.7, 0.0, 0.0), body=_SPHERE_2, t_obs=_SPHERE_TIMES),
    _Preset(
        "fig07_sphere", "fig. 7",
        "Sphere r = 2, beta = (0.45, -0.45, 0.9/sqrt 2) (speed 0.9), a = 0",
        beta=_FAST_NE, body=_SPHERE_2, t_obs=_SPHERE_TIMES,
        note="The paper gives no times for fig. 7 ('a series of snapshots of the same "
             "sphere'); those of fig. 5 are used."),
    _Preset(
        "fig08_camera", "fig. 8",
        "Camera views from the origin of the fig. 6 sphere at t_obs = -5 and 5",
        beta=(0.7, 0.0, 0.0), body=_SPHERE_2, t_obs=(-5.0, 5.0), view="camera",
        note="The same field of view is used for both times, so the sphere at t_obs = -5 "
             "(farther away) looks smaller, as the caption says. The outline is a circle on "
             "the sky (Penrose); a flat pinhole image shows it slightly elliptical off-axis.",
        camera=(_Z_UP, 120.0)),
    _Preset(
        "fig08_new_offset_sphere", "fig. 8_new",
        "Sphere r = 2, beta = 0.9 along x, a = (0, 4, 0): circular silhouette off the path",
        beta=(0.9, 0.0, 0.0), a=(0.0, 4.0, 0.0), body=_SPHERE_2, t_obs=(0.0,), view="camera",
        note="The text says fig. 8_new shows the case a = 0 (observer on the path), but the "
             "example just before the figure is beta = (0.9, 0, 0), a = (0, 4, 0); that is "
             "used. Radius and time are not given: r = 2 (as in figs. 5-8) and t_obs = 0.",
        camera=(_Z_UP, 50.0)),
    _Preset(
        "fig09_rest_frame_cone", "fig. 9",
        "The rest frame: a unit sphere at (2, 0, 2) and its tangent cone from the origin",
        beta=(0.0, 0.0, 0.0), a=(2.0, 0.0, 2.0), body=_SPHERE_1, t_obs=(0.0,), view="camera",
        note="beta = 0: the apparent shape is the proper shape; the cone's half-angle obeys "
             "cos(omega') = sqrt(7)/(2 sqrt 2), as the caption says.",
        camera=(_Z_UP, 60.0),
        extra={"cos_half_angle": float(np.sqrt(7.0) / (2.0 * np.sqrt(2.0))),
               "camera_direction": ((float(np.sqrt(0.5)), 0.0, float(np.sqrt(0.5))),)}),
    # ---------------------------------------------- section 2.4: lines, surfaces, polyhedra
    _Preset(
        "fig10_rod", "fig. 10",
        "Rod of proper length 4 along x, beta = 0.7, t_obs = -10, -5, 0, 5, 10",
        beta=(0.7, 0.0, 0.0),
        body=("line_segment", {"start": (0.0, 0.0, 0.0), "end": (4.0, 0.0, 0.0)}, "rod"),
        t_obs=(-10.0, -5.0, 0.0, 5.0, 10.0),
        note="The rod is lambda x', x' = (4, 0, 0), lambda in [0, 1]. Eq. (22) holds only "
             "where the image is at x > 0; for t_obs < 0 the 1 - beta branch applies "
             "(erratum 14). The engine is exact on both sides."),
    _Preset(
        "fig11_rod_length", "fig. 11",
        "Apparent length of a rod of proper length 1 against t_obs, several speeds",
        beta=(0.5, 0.0, 0.0),
        body=("line_segment", {"start": (0.0, 0.0, 0.0), "end": (1.0, 0.0, 0.0), "n": 2},
              "rod"),
        t_obs=tuple(np.linspace(-10.0, 10.0, 81)), view="curve",
        note="The paper gives neither the speeds nor the time axis; those of fig. 20 are "
             "used (beta = 0.1 ... 0.9) over -10 <= t_obs <= 10. The length is "
             "(1/gamma)/(1 + beta sgn q) while both ends are on one side (erratum 14).",
        extra={"betas": (0.1, 0.3, 0.5, 0.7, 0.9), "t_obs_range": (-10.0, 10.0)}),
    _Preset(
        "fig12_vertical_line", "fig. 12",
        "Vertical line x' = (0, 0, 10), lambda in [-1, 1], beta = 0.9 along x: a hyperbola",
        beta=(0.9, 0.0, 0.0), body=_VLINE, t_obs=(-6.0, -3.0, 0.0, 3.0, 6.0, 10.0),
        view="curve",
        note="The line is along z (the text calls it y; erratum 15). Its asymptotes are "
             "x = beta gamma^2 t_obs +- beta gamma z, not through the origin except at "
             "t_obs = 0 (erratum 17)."),
    _Preset(
        "fig13_vertical_line_oblique", "fig. 13",
        "Vertical line of fig. 12 moving with beta = (0.45, -0.45, 0.9/sqrt 2)",
        beta=_FAST_NE, body=_VLINE, t_obs=(-10.0, -5.0, 0.0, 5.0, 10.0, 15.0), view="curve",
        note="The image is a plane curve (torsion 0, erratum 28): it lies in the plane "
             "spanned by beta and the line."),
    _Preset(
        "fig14_sine_surface", "fig. 14",
        "Surface z = sin x' (|x'| < pi, |y'| < 1), beta = 0.9 along x, a = 0",
        beta=(0.9, 0.0, 0.0), body=_SINE, t_obs=_GRAPH_TIMES,
        note="The text first sets a = (a, 0, 0), then uses a = 0 for this figure."),
    _Preset(
        "fig16_sine_surface_oblique", "fig. 16",
        "Surface z = sin x', speed 0.9 towards (theta, phi) = (pi/6, pi/4), a = (1, -3, -0.6)",
        beta=0.9 * np.array(_DIR16), a=(1.0, -3.0, -0.6), body=_SINE, t_obs=_GRAPH_TIMES,
        note="Direction (sin theta cos phi, sin theta sin phi, cos theta); at phi = pi/4 the "
             "paper's swapped sphere convention gives the same vector. (The paper has no "
             "fig. 15.)"),
    _Preset(
        "fig17_paraboloid", "fig. 17",
        "Surface z = x'^2 + y'^2 (|x'|, |y'| < 1), beta = 0.8 along z, a = 0",
        beta=(0.0, 0.0, 0.8),
        body=("graph_surface", {"surface": "z = x^2 + y^2", "x_range": (-1.0, 1.0),
                                "y_range": (-1.0, 1.0), "nx": 41, "ny": 41}, "z = x^2 + y^2"),
        t_obs=_GRAPH_TIMES),
    _Preset(
        "fig18_cube", "fig. 18",
        "Cube of side 1, beta = 0.7 along x, a = (1, 0, 0), t_obs = -1, 0, 0.5, 1, 3",
        beta=(0.7, 0.0, 0.0), a=(1.0, 0.0, 0.0), body=("cube", {"side": 1.0}, None),
        t_obs=(-1.0, 0.0, 0.5, 1.0, 3.0),
        note="The cube sweeps over the observer: at lab time -1 it spans x in [-0.057, 0.657], "
             "so at t_obs = -1 the observer is inside it and its image surrounds the observer."),
    _Preset(
        "fig19_icosahedron", "fig. 19",
        "Regular icosahedron of edge 1, beta = 0.9 along x, a = 0",
        beta=(0.9, 0.0, 0.0),
        body=("icosahedron", {"edge_length": 1.0, "subdivisions": 4}, None),
        t_obs=(-2.0, -1.0, 0.5, 1.0, 3.0)),
    *(_Preset(
        f"fig_exotic_{shape}", "figExotic",
        f"Exotic shapes: a {shape} moving down (-z) at 0.95, seen at t_obs = 0",
        beta=(0.0, 0.0, -0.95), body=spec, t_obs=(0.0,),
        note="The paper gives only the speed (0.95, 'downwards') and t_obs = 0. Sizes are "
             "ours (cone r = 1, h = 2; torus R = 1.5, r = 0.5; the shipped cow mesh, about "
             "2.8 long) and a = 0, as in the paper's other figures: at t_obs = 0 the "
             "observer is then inside the cone and the cow, and in the torus' hole.")
      for shape, spec in _EXOTIC),
    # ------------------------------------------------------------ section 2.5: Doppler
    _Preset(
        "doppler_fig_2_sphere", "doppler_fig_2",
        "Doppler colours of a unit sphere, beta = 0.2 along x, lambda_s = 580 nm",
        beta=(0.2, 0.0, 0.0), body=_SPHERE_1, t_obs=(-10.0, -5.0, 0.0, 2.0, 5.0, 10.0),
        view="doppler",
        note=_DOPPLER_NOTE + " Caption: all blue at t_obs = -10, all red at t_obs = 10.",
        extra={"wavelength_nm": 580.0}),
    _Preset(
        "doppler_fig_3_north_pole", "doppler_fig_3",
        "Received wavelength of the north pole of the doppler_fig_2 sphere against t_obs",
        beta=(0.2, 0.0, 0.0),
        body=("point", {"xp": (0.0, 0.0, 1.0)}, "north pole (theta = 0) of the r = 1 sphere"),
        t_obs=tuple(np.linspace(-10.0, 10.0, 81)), view="curve",
        note="Eq. (doppler10) for r = 1 (its t is t_obs; erratum 35); the wavelength tends "
             "to sqrt((1 -+ beta)/(1 +- beta)) lambda_s. The time axis is not given: "
             "-10 <= t_obs <= 10, as in doppler_fig_2.",
        extra={"wavelength_nm": 580.0, "t_obs_range": (-10.0, 10.0)}),
    _Preset(
        "doppler_fig_4_sphere", "doppler_fig_4",
        "Doppler colours of a unit sphere, beta = 0.6 along x, lambda_s = 580 nm",
        beta=(0.6, 0.0, 0.0), body=_SPHERE_1, t_obs=(-2.0, -1.0, 0.0, 1.0, 2.0, 3.0),
        view="doppler",
        note=_DOPPLER_NOTE + " Black: received wavelength outside the visible range.",
        extra={"wavelength_nm": 580.0}),
    _Preset(
        "doplol_sphere_oblique", "doplol",
        "Doppler colours, beta = (0.15, 0.15, 0.3/sqrt 2) (0.3 towards theta = phi = pi/4), "
        "a = (1, 0, 0)",
        beta=(0.15, 0.15, 0.3 / np.sqrt(2.0)), a=(1.0, 0.0, 0.0), body=_SPHERE_1,
        t_obs=(-10.0, -5.0, 0.0, 1.0, 2.0, 5.0), view="doppler", note=_DOPPLER_NOTE,
        extra={"wavelength_nm": 580.0}),
    # ------------------------------------------------------ section 2.6: other observations
    _Preset(
        "fig20_apparent_speed", "fig. 20",
        "Apparent speed of a point against t_obs, beta = 0.1 ... 0.9 (superluminal approach)",
        beta=(0.5, 0.0, 0.0), body=_POINT, t_obs=tuple(np.linspace(-5.0, 5.0, 81)),
        view="curve",
        note="Eq. (25): beta/(1 - beta) approaching (t_obs < 0), beta/(1 + beta) receding.",
        extra={"betas": (0.1, 0.3, 0.5, 0.7, 0.9), "t_obs_range": (-5.0, 5.0)}),
    _Preset(
        "fig21_sphere_curvature", "fig. 21",
        "Apparent sphere r = 2, beta = 0.9 along x at t_obs = 0 (eqs. 16, 26, 27)",
        beta=(0.9, 0.0, 0.0), body=("sphere", {"radius": 2.0, "parametrisation": "paper"}, None),
        t_obs=(0.0,),
        note="The paper's parametrisation (x = r sin theta sin phi). K = R/2 is largest at "
             "(pi/2, pi/2) and (pi/2, 3 pi/2) and tends to 0 at the poles as beta -> 1: the "
             "text's 'K at the poles approaches infinity' is wrong (erratum 25)."),
    # ------------------------------------------------------------ concluding remarks
    _Preset(
        "camera_concluding", "camera (concluding remarks)",
        "Camera at the origin: sphere r = 2, beta = 0.9 along x, a = (0, 10, 0)",
        beta=(0.9, 0.0, 0.0), a=(0.0, 10.0, 0.0), body=_SPHERE_2,
        t_obs=(-3.0, 0.0, 1.0, 10.0, 15.0), view="camera",
        note="The Penrose-Terrell effect: a circular outline, the sphere seemingly rotated. The "
             "camera is aimed at the apparent centre (not exactly the silhouette's axis).",
        camera=(_Z_UP, 30.0)),
)


def _aim(motion, t_obs):
    """Unit directions of the reference point's apparent position, one per t_obs."""
    t = np.asarray(t_obs, dtype=float)
    x = apparent_position(motion, np.zeros((t.size, 3)), t)
    d = x / np.linalg.norm(x, axis=1)[:, None]
    return tuple(tuple(float(c) for c in row) for row in d)


def _scene(row):
    """The :class:`~relcourse.scenes.Scene` of one table row."""
    motion = Inertial(row.beta, a=row.a)
    extra = {}
    if row.camera is not None:
        up, fov_deg = row.camera
        extra.update(camera_direction=_aim(motion, row.t_obs), camera_up=up,
                     fov_deg=float(fov_deg), projection="pinhole")
    extra.update(row.extra or {})
    return Scene(name=row.name, figure=row.figure, title=row.title, motion=motion,
                 body=body(*row.body), t_obs=row.t_obs, view=row.view, note=row.note,
                 extra=extra)


for _row in _PRESETS:
    register(_scene(_row))
