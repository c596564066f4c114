"""Inertial scenes of the paper (its section 2, the Doppler figures and the concluding camera).

Every preset cites its figure in ``figure`` and takes its parameters (beta, a, sizes,
t_obs) from the paper's text and captions. Where the paper leaves a parameter out, or
contradicts itself or the physics, ``note`` says what is used and why.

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

from functools import partial

import numpy as np

from .. import shapes
from ..appearance import apparent_position
from ..mesh_files import example_mesh
from ..motion import Inertial
from . import Scene, register

_FAST_NE = (0.45, -0.45, 0.9 / np.sqrt(2.0))  # |beta| = 0.9 (figs. 7, 13)
_SPHERE_TIMES = (-10.0, -5.0, 0.0, 5.0, 10.0)
_GRAPH_TIMES = (-1.0, 0.0, 1.0, 2.0, 5.0)
_DOPPLER_NOTE = (
    "Doppler factors use the emitting point's own clock (ERRATA rows 31-32): the paper's "
    "printed eq. (doppler7) is wrong for points with beta . x' != 0, so the colours of its "
    "figure may differ from these on the parts of the sphere ahead of and behind the centre."
)


def _named(factory, name, *args, **kwargs):
    mesh = factory(*args, **kwargs)
    return mesh.renamed(name)


def _point(xp=(0.0, 0.0, 0.0), name="point"):
    return shapes.Mesh(np.array([xp], dtype=float), name=name)


def _aim(motion, t_obs):
    """Unit directions of the reference point's apparent position, one per t_obs."""
    t = np.asarray(t_obs, dtype=float)
    x = apparent_position(motion, np.zeros((t.size, 3)), t)
    d = x / np.linalg.norm(x, axis=1)[:, None]
    return tuple(tuple(float(c) for c in row) for row in d)


def _add(**kwargs):
    kwargs["t_obs"] = tuple(float(t) for t in kwargs.get("t_obs", (0.0,)))
    return register(Scene(**kwargs))


# ----------------------------------------------------------------- section 2.1: points
_add(
    name="fig02_point",
    figure="fig. 2",
    title="A point moving with beta = 0.5 along x, seen at t_obs = 1: t_em = 2/3, x_app = 1/3",
    motion=Inertial([0.5, 0.0, 0.0]),
    body=_point,
    t_obs=(1.0,),
    view="lightcone",
)

_add(
    name="fig03_vertical_line",
    figure="fig. 3",
    title="A line from (0, -1) to (0, 1) moving with beta = 0.5 along x, light cone at t_obs = 1",
    motion=Inertial([0.5, 0.0, 0.0]),
    body=partial(_named, shapes.line_segment, "vertical line", (0.0, -1.0, 0.0),
                 (0.0, 1.0, 0.0), n=21),
    t_obs=(1.0,),
    view="lightcone",
    note="The paper's 2+1-dimensional figure uses (t, x, y); the line lies along y and "
         "passes x = 0 at lab time 0 (a = 0). Its apparent shape is a hyperbola (eq. 23).",
)

_add(
    name="fig04_circle",
    figure="fig. 4",
    title="A unit circle moving with beta = 0.9 along x, light cone at t_obs = 0",
    motion=Inertial([0.9, 0.0, 0.0]),
    body=partial(_named, shapes.circle, "circle", 1.0, n=64),
    t_obs=(0.0,),
    view="lightcone",
    note="The circle (cos psi, sin psi) lies in the xy plane, centred on the observer at "
         "lab time 0; its lab-frame points start at (cos psi / gamma, sin psi).",
)

# ----------------------------------------------------------------- section 2.2: spheres
_add(
    name="fig05_sphere",
    figure="fig. 5",
    title="Sphere r = 2, beta = 0.5 along x, a = 0, t_obs = -10, -5, 0, 5, 10",
    motion=Inertial([0.5, 0.0, 0.0]),
    body=partial(shapes.sphere, 2.0),
    t_obs=_SPHERE_TIMES,
    note="Apparent shapes (where the points are seen), not camera images (the caption "
         "says so). At t_obs = 0 the observer is inside the sphere (eq. 16).",
)

_add(
    name="fig06_sphere",
    figure="fig. 6",
    title="Sphere r = 2, beta = 0.7 along x, a = 0, t_obs = -10, -5, 0, 5, 10",
    motion=Inertial([0.7, 0.0, 0.0]),
    body=partial(shapes.sphere, 2.0),
    t_obs=_SPHERE_TIMES,
)

_add(
    name="fig07_sphere",
    figure="fig. 7",
    title="Sphere r = 2, beta = (0.45, -0.45, 0.9/sqrt 2) (speed 0.9), a = 0",
    motion=Inertial(_FAST_NE),
    body=partial(shapes.sphere, 2.0),
    t_obs=_SPHERE_TIMES,
    note="The paper gives no times for fig. 7 ('a series of snapshots of the same "
         "sphere'); those of fig. 5 are used.",
)

_m8 = Inertial([0.7, 0.0, 0.0])
_add(
    name="fig08_camera",
    figure="fig. 8",
    title="Camera views from the origin of the fig. 6 sphere at t_obs = -5 and 5",
    motion=_m8,
    body=partial(shapes.sphere, 2.0),
    t_obs=(-5.0, 5.0),
    view="camera",
    note="The same field of view is used for both times, so the sphere at t_obs = -5 "
         "(farther away) looks smaller, as the caption says. The outline is a circle on "
         "the sky (Penrose); a flat pinhole image shows it slightly elliptical off-axis.",
    extra={"camera_direction": _aim(_m8, (-5.0, 5.0)), "camera_up": (0.0, 0.0, 1.0),
           "fov_deg": 120.0, "projection": "pinhole"},
)

_m8n = Inertial([0.9, 0.0, 0.0], a=[0.0, 4.0, 0.0])
_add(
    name="fig08_new_offset_sphere",
    figure="fig. 8_new",
    title="Sphere r = 2, beta = 0.9 along x, a = (0, 4, 0): circular silhouette off the path",
    motion=_m8n,
    body=partial(shapes.sphere, 2.0),
    t_obs=(0.0,),
    view="camera",
    note="The text says fig. 8_new shows the case a = 0 (observer on the path), but the "
         "example just before the figure is beta = (0.9, 0, 0), a = (0, 4, 0); that is "
         "used. Radius and time are not given: r = 2 (as in figs. 5-8) and t_obs = 0.",
    extra={"camera_direction": _aim(_m8n, (0.0,)), "camera_up": (0.0, 0.0, 1.0),
           "fov_deg": 50.0, "projection": "pinhole"},
)

_add(
    name="fig09_rest_frame_cone",
    figure="fig. 9",
    title="The rest frame: a unit sphere at (2, 0, 2) and its tangent cone from the origin",
    motion=Inertial([0.0, 0.0, 0.0], a=[2.0, 0.0, 2.0]),
    body=partial(shapes.sphere, 1.0),
    t_obs=(0.0,),
    view="camera",
    note="beta = 0: the apparent shape is the proper shape; the cone's half-angle obeys "
         "cos(omega') = sqrt(7)/(2 sqrt 2), as the caption says.",
    extra={"cos_half_angle": float(np.sqrt(7.0) / (2.0 * np.sqrt(2.0))),
           "camera_direction": ((float(np.sqrt(0.5)), 0.0, float(np.sqrt(0.5))),),
           "camera_up": (0.0, 0.0, 1.0), "fov_deg": 60.0, "projection": "pinhole"},
)

# ------------------------------------------------- section 2.4: lines, surfaces, polyhedra
_add(
    name="fig10_rod",
    figure="fig. 10",
    title="Rod of proper length 4 along x, beta = 0.7, t_obs = -10, -5, 0, 5, 10",
    motion=Inertial([0.7, 0.0, 0.0]),
    body=partial(_named, shapes.line_segment, "rod", (0.0, 0.0, 0.0), (4.0, 0.0, 0.0)),
    t_obs=(-10.0, -5.0, 0.0, 5.0, 10.0),
    note="The rod is lambda x', x' = (4, 0, 0), lambda in [0, 1]. Eq. (22) holds only "
         "where the image is at x > 0; for t_obs < 0 the 1 - beta branch applies "
         "(ERRATA row 14). The engine is exact on both sides.",
)

_add(
    name="fig11_rod_length",
    figure="fig. 11",
    title="Apparent length of a rod of proper length 1 against t_obs, several speeds",
    motion=Inertial([0.5, 0.0, 0.0]),
    body=partial(_named, shapes.line_segment, "rod", (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), n=2),
    t_obs=tuple(np.linspace(-10.0, 10.0, 81)),
    view="curve",
    note="The paper gives neither the speeds nor the time axis; those of fig. 20 are "
         "used (beta = 0.1 ... 0.9) over -10 <= t_obs <= 10. The length is "
         "(1/gamma)/(1 + beta sgn q) while both ends are on one side (ERRATA row 14).",
    extra={"betas": (0.1, 0.3, 0.5, 0.7, 0.9), "t_obs_range": (-10.0, 10.0)},
)

_vline = partial(_named, shapes.line_segment, "vertical line", (0.0, 0.0, -10.0),
                 (0.0, 0.0, 10.0), n=201)
_add(
    name="fig12_vertical_line",
    figure="fig. 12",
    title="Vertical line x' = (0, 0, 10), lambda in [-1, 1], beta = 0.9 along x: a hyperbola",
    motion=Inertial([0.9, 0.0, 0.0]),
    body=_vline,
    t_obs=(-6.0, -3.0, 0.0, 3.0, 6.0, 10.0),
    view="curve",
    note="The line is along z (the text calls it y; ERRATA row 15). Its asymptotes are "
         "x = beta gamma^2 t_obs +- beta gamma z, not through the origin except at "
         "t_obs = 0 (ERRATA row 17).",
)

_add(
    name="fig13_vertical_line_oblique",
    figure="fig. 13",
    title="Vertical line of fig. 12 moving with beta = (0.45, -0.45, 0.9/sqrt 2)",
    motion=Inertial(_FAST_NE),
    body=_vline,
    t_obs=(-10.0, -5.0, 0.0, 5.0, 10.0, 15.0),
    view="curve",
    note="The image is a plane curve (torsion 0, ERRATA row 28): it lies in the plane "
         "spanned by beta and the line.",
)

_sine = partial(_named, shapes.graph_surface, "z = sin x", lambda x, y: np.sin(x),
                (-np.pi, np.pi), (-1.0, 1.0), nx=61, ny=21)
_add(
    name="fig14_sine_surface",
    figure="fig. 14",
    title="Surface z = sin x' (|x'| < pi, |y'| < 1), beta = 0.9 along x, a = 0",
    motion=Inertial([0.9, 0.0, 0.0]),
    body=_sine,
    t_obs=_GRAPH_TIMES,
    note="The text first sets a = (a, 0, 0), then uses a = 0 for this figure.",
)

_dir16 = np.array([np.sin(np.pi / 6) * np.cos(np.pi / 4), np.sin(np.pi / 6) * np.sin(np.pi / 4),
                   np.cos(np.pi / 6)])
_add(
    name="fig16_sine_surface_oblique",
    figure="fig. 16",
    title="Surface z = sin x', speed 0.9 towards (theta, phi) = (pi/6, pi/4), a = (1, -3, -0.6)",
    motion=Inertial(0.9 * _dir16, a=[1.0, -3.0, -0.6]),
    body=_sine,
    t_obs=_GRAPH_TIMES,
    note="Direction (sin theta cos phi, sin theta sin phi, cos theta); at phi = pi/4 the "
         "paper's swapped sphere convention gives the same vector. (The paper has no "
         "fig. 15.)",
)

_add(
    name="fig17_paraboloid",
    figure="fig. 17",
    title="Surface z = x'^2 + y'^2 (|x'|, |y'| < 1), beta = 0.8 along z, a = 0",
    motion=Inertial([0.0, 0.0, 0.8]),
    body=partial(_named, shapes.graph_surface, "z = x^2 + y^2", lambda x, y: x**2 + y**2,
                 (-1.0, 1.0), (-1.0, 1.0), nx=41, ny=41),
    t_obs=_GRAPH_TIMES,
)

_add(
    name="fig18_cube",
    figure="fig. 18",
    title="Cube of side 1, beta = 0.7 along x, a = (1, 0, 0), t_obs = -1, 0, 0.5, 1, 3",
    motion=Inertial([0.7, 0.0, 0.0], a=[1.0, 0.0, 0.0]),
    body=partial(shapes.cube, 1.0),
    t_obs=(-1.0, 0.0, 0.5, 1.0, 3.0),
    note="The cube sweeps over the observer: at lab time -1 it spans x in [-0.057, 0.657], "
         "so at t_obs = -1 the observer is inside it and its image surrounds the observer.",
)

_add(
    name="fig19_icosahedron",
    figure="fig. 19",
    title="Regular icosahedron of edge 1, beta = 0.9 along x, a = 0",
    motion=Inertial([0.9, 0.0, 0.0]),
    body=partial(shapes.icosahedron, edge_length=1.0, subdivisions=4),
    t_obs=(-2.0, -1.0, 0.5, 1.0, 3.0),
)

for _shape, _factory in (
    ("cone", partial(shapes.cone, 1.0, 2.0)),
    ("torus", partial(shapes.torus, 1.5, 0.5)),
    ("cow", partial(example_mesh, "cow")),
):
    _add(
        name=f"fig_exotic_{_shape}",
        figure="figExotic",
        title=f"Exotic shapes: a {_shape} moving down (-z) at 0.95, seen at t_obs = 0",
        motion=Inertial([0.0, 0.0, -0.95]),
        body=_factory,
        t_obs=(0.0,),
        note="The paper gives only the speed (0.95, 'downwards') and t_obs = 0. Sizes are "
             "ours (cone r = 1, h = 2; torus R = 1.5, r = 0.5; the shipped cow mesh, about "
             "2.8 long) and a = 0, as in the paper's other figures: at t_obs = 0 the "
             "observer is then inside the cone and the cow, and in the torus' hole.",
    )

# ----------------------------------------------------------------- section 2.5: Doppler
_add(
    name="doppler_fig_2_sphere",
    figure="doppler_fig_2",
    title="Doppler colours of a unit sphere, beta = 0.2 along x, lambda_s = 580 nm",
    motion=Inertial([0.2, 0.0, 0.0]),
    body=partial(shapes.sphere, 1.0),
    t_obs=(-10.0, -5.0, 0.0, 2.0, 5.0, 10.0),
    view="doppler",
    note=_DOPPLER_NOTE + " Caption: all blue at t_obs = -10, all red at t_obs = 10.",
    extra={"wavelength_nm": 580.0},
)

_add(
    name="doppler_fig_3_north_pole",
    figure="doppler_fig_3",
    title="Received wavelength of the north pole of the doppler_fig_2 sphere against t_obs",
    motion=Inertial([0.2, 0.0, 0.0]),
    body=partial(_point, (0.0, 0.0, 1.0), "north pole (theta = 0) of the r = 1 sphere"),
    t_obs=tuple(np.linspace(-10.0, 10.0, 81)),
    view="curve",
    note="Eq. (doppler10) for r = 1 (its t is t_obs; ERRATA row 35); the wavelength tends "
         "to sqrt((1 -+ beta)/(1 +- beta)) lambda_s. The time axis is not given: "
         "-10 <= t_obs <= 10, as in doppler_fig_2.",
    extra={"wavelength_nm": 580.0, "t_obs_range": (-10.0, 10.0)},
)

_add(
    name="doppler_fig_4_sphere",
    figure="doppler_fig_4",
    title="Doppler colours of a unit sphere, beta = 0.6 along x, lambda_s = 580 nm",
    motion=Inertial([0.6, 0.0, 0.0]),
    body=partial(shapes.sphere, 1.0),
    t_obs=(-2.0, -1.0, 0.0, 1.0, 2.0, 3.0),
    view="doppler",
    note=_DOPPLER_NOTE + " Black: received wavelength outside the visible range.",
    extra={"wavelength_nm": 580.0},
)

_add(
    name="doplol_sphere_oblique",
    figure="doplol",
    title="Doppler colours, beta = (0.15, 0.15, 0.3/sqrt 2) (0.3 towards theta = phi = pi/4), "
          "a = (1, 0, 0)",
    motion=Inertial([0.15, 0.15, 0.3 / np.sqrt(2.0)], a=[1.0, 0.0, 0.0]),
    body=partial(shapes.sphere, 1.0),
    t_obs=(-10.0, -5.0, 0.0, 1.0, 2.0, 5.0),
    view="doppler",
    note=_DOPPLER_NOTE,
    extra={"wavelength_nm": 580.0},
)

# ----------------------------------------------------------------- section 2.6: other observations
_add(
    name="fig20_apparent_speed",
    figure="fig. 20",
    title="Apparent speed of a point against t_obs, beta = 0.1 ... 0.9 (superluminal approach)",
    motion=Inertial([0.5, 0.0, 0.0]),
    body=_point,
    t_obs=tuple(np.linspace(-5.0, 5.0, 81)),
    view="curve",
    note="Eq. (25): beta/(1 - beta) approaching (t_obs < 0), beta/(1 + beta) receding.",
    extra={"betas": (0.1, 0.3, 0.5, 0.7, 0.9), "t_obs_range": (-5.0, 5.0)},
)

_add(
    name="fig21_sphere_curvature",
    figure="fig. 21",
    title="Apparent sphere r = 2, beta = 0.9 along x at t_obs = 0 (eqs. 16, 26, 27)",
    motion=Inertial([0.9, 0.0, 0.0]),
    body=partial(shapes.sphere, 2.0, parametrisation="paper"),
    t_obs=(0.0,),
    note="The paper's parametrisation (x = r sin theta sin phi). K = R/2 is largest at "
         "(pi/2, pi/2) and (pi/2, 3 pi/2) and tends to 0 at the poles as beta -> 1: the "
         "text's 'K at the poles approaches infinity' is wrong (ERRATA row 25).",
)

# ----------------------------------------------------------------- concluding remarks
_mc = Inertial([0.9, 0.0, 0.0], a=[0.0, 10.0, 0.0])
_tc = (-3.0, 0.0, 1.0, 10.0, 15.0)
_add(
    name="camera_concluding",
    figure="camera (concluding remarks)",
    title="Camera at the origin: sphere r = 2, beta = 0.9 along x, a = (0, 10, 0)",
    motion=_mc,
    body=partial(shapes.sphere, 2.0),
    t_obs=_tc,
    view="camera",
    note="The Penrose-Terrell effect: a circular outline, the sphere seemingly rotated. The "
         "camera is aimed at the apparent centre (not exactly the silhouette's axis).",
    extra={"camera_direction": _aim(_mc, _tc), "camera_up": (0.0, 0.0, 1.0),
           "fov_deg": 30.0, "projection": "pinhole"},
)
