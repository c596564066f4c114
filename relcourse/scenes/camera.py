r"""Camera scenes: the classic ray-traced pictures of relativistic visual appearance.

These presets are not figures of the source paper; they are the pictures that made the
subject famous, made for :mod:`relcourse.render` (``relcourse render NAME --view camera``,
:func:`relcourse.plotting.camera_frames`):

- ``terrell_cube``: a checkered unit cube passing the observer at 0.9c, 3 light-seconds
  away (Terrell 1959; the textbook pictures of Weisskopf 1960 and of the Tuebingen films):
  seen at right angles it looks *rotated*, its trailing face turned into view, not
  contracted;
- ``terrell_globe``: a globe passing at 0.9c, 4 light-seconds away (Penrose 1959): its
  outline stays a circle while the grid on it turns;
- ``street_flight``: a camera flying at 0.9c down a street of resting cubes (the
  flight-through-a-city demonstrations): aberration crowds the whole street into a cone
  ahead and brings into view buildings already passed;
- ``rocket_horizon``: a Born-rigid rocket, at rest next to the observer at lab time 0 and
  accelerating at alpha = 0.5 along +x: the observer sees it only from the visibility
  horizon on, coming out of the far distance ahead (:meth:`relcourse.BornRigid.first_visible`).

Keys used in ``extra`` (besides the camera keys of :mod:`relcourse.scenes.inertial`:
``camera_direction``, one unit vector per ``t_obs`` or a single one for every time,
``camera_up``, ``fov_deg``, ``projection``):

- ``texture``, ``emission``: what the surfaces look like (see
  :data:`relcourse.scenes.TEXTURE_KINDS` and :data:`relcourse.scenes.EMISSION_KINDS`);
- ``effects``: the suggested effects of the camera view ("geometry", "doppler", "all");
- ``camera_velocity``: the camera's lab velocity; it passes the origin at lab time 0, so
  it is at ``camera_velocity * t_obs`` when it records the frame at ``t_obs``;
- ``viewing_angle_deg``, ``distance``: the angle from the perpendicular at which each
  ``t_obs`` sees the passing body's centre (negative: ahead, where it comes from) and its
  distance from the observer's line of sight;
- ``first_visible``: the rocket's visibility horizon (nothing is seen before it).

>>> from relcourse import scenes
>>> s = scenes.get("terrell_cube")
>>> s.motion
Inertial(beta=[0.9, 0.0, 0.0], a=[2.7, 3.0, 0.0])
>>> s.extra["viewing_angle_deg"]
(-40.0, -20.0, 0.0, 20.0, 40.0)
"""

__all__: list[str] = []

from functools import partial
from typing import Any, NamedTuple

import numpy as np

from ..appearance import apparent_position
from ..born_rigid import BornRigid
from ..motion import Inertial
from . import Scene, SceneBody, register

# Light from the camera's side and above (rest frame of each body): the faces of a cube
# get different brightnesses, so its edges read at a glance.
_LIGHT = (-0.35, -1.0, 0.55)
_Z_UP = (0.0, 0.0, 1.0)
_ANGLES = (-40.0, -20.0, 0.0, 20.0, 40.0)
#: Names of the presets of this module.
NAMES = ("terrell_cube", "terrell_globe", "street_flight", "rocket_horizon")


# ------------------------------------------------------------------------ body factories
def _box(size, center=(0.0, 0.0, 0.0), subdivisions=4, name="box"):
    """An axis-aligned box of sides ``size`` (a scaled cube; its checker stays square)."""
    from ..shapes import Mesh, cube

    c = cube(1.0, subdivisions=subdivisions)
    v = c.vertices * np.asarray(size, dtype=float) + np.asarray(center, dtype=float)
    return Mesh(v, c.faces, c.edges, name=name)


def _cube(side, subdivisions=4):
    from ..shapes import cube

    return cube(side, subdivisions=subdivisions)


def _globe(radius, n_theta=90, n_phi=180):
    from ..shapes import sphere

    return sphere(radius, n_theta=n_theta, n_phi=n_phi)


def _floor(x_range, y_range, z, name="street"):
    """A flat rectangle (two triangles) at height ``z``."""
    from ..shapes import Mesh

    (x0, x1), (y0, y1) = x_range, y_range
    v = [[x0, y0, z], [x1, y0, z], [x1, y1, z], [x0, y1, z]]
    return Mesh(v, faces=[[0, 1, 2], [0, 2, 3]], edges=[[0, 1], [1, 2], [2, 3], [3, 0]],
                name=name)


# ----------------------------------------------------------------------------- helpers
def seen_at(beta, distance, angle_deg):
    r"""The t_obs at which the centre of a body passing at ``distance`` is seen at an angle.

    The body moves along +x at speed ``beta`` on the line y = ``distance`` and crosses
    x = 0 at lab time ``-distance`` (its reference point is at ``a = (beta d, d, 0)``).
    Seen at ``angle_deg`` from the perpendicular (negative: ahead, where it comes from),
    the light left it at :math:`x_{em} = d\tan\theta`, at :math:`t_{em} = x_{em}/\beta - d`,
    and arrives :math:`\sqrt{x_{em}^2 + d^2}` later.

    Examples
    --------
    >>> from relcourse.scenes.camera import seen_at
    >>> seen_at(0.9, 3.0, 0.0)                  # at right angles: emitted at t = -3
    0.0
    """
    x = distance * np.tan(np.radians(angle_deg))
    return float(x / beta - distance + np.hypot(x, distance))


def _aim(motion, t_obs, xp=(0.0, 0.0, 0.0), camera=None):
    """Unit directions towards the apparent position of ``xp``, one per t_obs."""
    out = []
    for t in t_obs:
        x = np.asarray(apparent_position(motion, xp, t), dtype=float)
        if camera is not None:
            x = x - np.asarray(camera, dtype=float) * t
        out.append(tuple(float(c) for c in x / np.linalg.norm(x)))
    return tuple(out)


def _checker(period, colours, offset=(0.0, 0.0, 0.0)):
    return {"kind": "checker", "period": float(period), "colours": colours, "offset": offset}


_REFLECT = {"kind": "reflectance", "light": _LIGHT, "ambient": 0.45}

# -------------------------------------------------------------- the table of presets
# The presets are one table, ``_PRESETS`` (a row per scene), read by one constructor,
# ``_scene``, as in relcourse.scenes.inertial. What every camera preset shares (the view,
# the up direction, the angular projection, the "geometry" effects) is said once there.
class _Preset(NamedTuple):
    """One row of the table (see :func:`_scene`).

    A row with ``passing = (beta, distance)`` is a body moving along +x at ``beta`` on
    the line y = ``distance``, seen at :data:`_ANGLES` (:func:`seen_at`), the camera aimed
    at its apparent centre at every time; the others give ``motion``, ``t_obs`` and one
    view ``direction`` for every time.
    """

    name: str
    figure: str
    title: str
    body: Any                    # a picklable callable: body() -> Mesh
    note: str
    fov_deg: float
    texture: dict
    emission: dict = _REFLECT
    passing: tuple | None = None
    motion: Any = None
    t_obs: tuple | None = None
    direction: tuple | None = None
    camera_velocity: tuple | None = None
    extra: dict | None = None
    bodies: tuple = ()


# ------------------------------------------- the passing cube and globe (Terrell, Penrose)
_BETA, _D_CUBE, _D_GLOBE = 0.9, 3.0, 4.0

# ---------------------------------------------------------------------- the street
_V_CAM = (0.9, 0.0, 0.0)
_STREET_X = tuple(float(x) for x in np.arange(0.0, 40.0, 2.5))   # 16 houses a side
_HOUSE = (1.0, 1.0, 1.6)
_HOUSE_COLOURS = (
    ((0.90, 0.78, 0.55), (0.62, 0.22, 0.18)),   # sand and brick
    ((0.85, 0.85, 0.80), (0.20, 0.40, 0.62)),   # white and blue
    ((0.80, 0.86, 0.55), (0.25, 0.45, 0.25)),   # lime and green
)


def _houses():
    out = []
    for k, x in enumerate(_STREET_X):
        for side, y in enumerate((1.6, -1.6)):
            c0, c1 = _HOUSE_COLOURS[(k + side) % len(_HOUSE_COLOURS)]
            out.append(SceneBody(
                partial(_box, _HOUSE, (0.0, 0.0, 0.3), 2, "house"),
                Inertial([0.0, 0.0, 0.0], a=[x, y, 0.0]),
                texture=_checker(0.25, (c0, c1), offset=(0.5, 0.5, 0.5)),
                name=f"house {2 * k + side}"))
    return tuple(out)


_road_x = (-10.0, 45.0)
_t_street = (-2.0, 10.0, 25.0)

# ---------------------------------------------------------------------- the rocket
_ALPHA = 0.5
_ROCKET = ((-1.2, 2.8), 0.8)               # proper l range (rear, nose) and cross-section
_m_rocket = BornRigid(_ALPHA, v0=0.0, x0=(1.0, 2.0, 0.0))


def _rocket():
    (l0, l1), w = _ROCKET
    return _box((l1 - l0, w, w), (0.5 * (l0 + l1), 0.0, 0.0), 8, "rocket")


_fv = float(np.min(_m_rocket.first_visible(_rocket().vertices)))
_t_rocket = (_fv + 0.02, -0.8, -0.5, 0.0, 2.0, 8.0)

_PRESETS = (
    # ------------------------------------------------------------- the Terrell cube
    _Preset(
        "terrell_cube", "Terrell (1959)",
        "A checkered unit cube passing at 0.9c, 3 light-seconds away: it looks rotated",
        body=partial(_cube, 1.0), passing=(_BETA, _D_CUBE),
        note="Not a figure of the paper: the classic picture. The cube moves along +x on the "
             "line y = 3 and crosses x = 0 at lab time -3; each t_obs sees its centre at "
             "viewing_angle_deg from the perpendicular. At 0 deg (t_obs = 0) the face that "
             "trails it, invisible at rest, is in view and the near face is compressed: the "
             "image is that of a cube turned by arcsin(0.9) = 64 deg, not of a squashed one.",
        fov_deg=40.0, texture=_checker(0.25, ((0.95, 0.80, 0.30), (0.15, 0.30, 0.75)))),
    # ------------------------------------------------------------ the Terrell globe
    _Preset(
        "terrell_globe", "Penrose (1959)",
        "A globe passing at 0.9c, 4 light-seconds away: round outline, turned grid",
        body=partial(_globe, 1.0), passing=(_BETA, _D_GLOBE),
        note="Not a figure of the paper: the classic picture. A unit globe (pole along z, the "
             "red prime meridian facing the observer at rest) moves along +x on the line "
             "y = 4. Its outline on the sky is a circle at every moment (Penrose); the grid "
             "shows it turned, as the cube of terrell_cube.",
        fov_deg=40.0,
        texture={"kind": "latlong", "n_lat": 9, "n_lon": 18,
                 "colours": ((0.12, 0.35, 0.72), (0.35, 0.62, 0.28)),
                 "axis": (0.0, 0.0, 1.0), "meridian": (0.0, -1.0, 0.0),
                 "prime": (0.9, 0.15, 0.1)},
        emission={"kind": "reflectance", "light": _LIGHT, "ambient": 0.5}),
    # -------------------------------------------------------------------- the street
    _Preset(
        "street_flight", "flight through a street",
        "Flying at 0.9c down a street of resting houses: aberration crowds it ahead",
        body=partial(_floor, _road_x, (-2.4, 2.4), -0.5),
        motion=Inertial([0.0, 0.0, 0.0]), t_obs=_t_street, direction=(1.0, 0.0, 0.0),
        note="Not a figure of the paper. The houses (1 x 1 x 1.6, checkered) and the road are "
             "at rest in the lab; the camera flies along +x at 0.9c, 0.5 above the road, and "
             "passes x = 0 at t = 0. It looks ahead with a 120 deg angular field: a house "
             "beside it (90 deg in the lab) appears 25.8 deg from the axis (cos theta' = "
             "(cos theta + beta)/(1 + beta cos theta)), and houses already passed are still "
             "in front of it. With effects 'all' the houses ahead are blueshifted out of the "
             "visible band and go dark; 'geometry' shows the aberration alone.",
        fov_deg=120.0, camera_velocity=_V_CAM,
        texture=_checker(0.8, ((0.32, 0.32, 0.34), (0.46, 0.46, 0.48))),
        extra={"houses_x": _STREET_X}, bodies=_houses()),
    # -------------------------------------------------------------------- the rocket
    _Preset(
        "rocket_horizon", "Born-rigid rocket",
        "A Born-rigid rocket accelerating at alpha = 0.5: it comes out of its horizon",
        body=_rocket, motion=_m_rocket, t_obs=_t_rocket,
        direction=(float(np.cos(np.radians(30.0))), float(np.sin(np.radians(30.0))), 0.0),
        note="Not a figure of the paper. A rocket 4 long (rear at l = -1.2, nose at l = 2.8, "
             "1 + alpha l >= 0.4 everywhere) at rest at x0 = (1, 2, 0) at lab time 0, its "
             "reference point accelerating at alpha = 0.5 along +x (the rear harder, "
             "alpha/(1 + alpha l)). On its hyperbola it came in from x = +infinity at nearly "
             "c: its light reaches the observer only from t_obs = x0 - 1/alpha = -1 on "
             "(first_visible), when the rocket appears at infinity straight ahead (+x), "
             "stretched many times its length; it then seems to rush in, passes beside the "
             "observer (t_obs = 2) and recedes, looking shorter.",
        fov_deg=80.0, texture=_checker(0.25, ((0.92, 0.92, 0.90), (0.80, 0.25, 0.15))),
        extra={"first_visible": _fv}),
)


def _scene(row):
    """The :class:`~relcourse.scenes.Scene` of one table row."""
    motion, t_obs = row.motion, row.t_obs
    if row.passing is not None:
        beta, distance = row.passing
        motion = Inertial([beta, 0.0, 0.0], a=[beta * distance, distance, 0.0])
        t_obs = tuple(seen_at(beta, distance, a) for a in _ANGLES)
        direction = _aim(motion, t_obs)
    else:
        direction = (row.direction,)
    extra = {"camera_direction": direction, "camera_up": _Z_UP, "fov_deg": row.fov_deg,
             "projection": "angular"}
    if row.camera_velocity is not None:
        extra["camera_velocity"] = row.camera_velocity
    extra.update(texture=row.texture, emission=row.emission, effects="geometry")
    if row.passing is not None:
        extra.update(viewing_angle_deg=_ANGLES, distance=distance)
    extra.update(row.extra or {})
    return Scene(name=row.name, figure=row.figure, title=row.title, motion=motion,
                 body=row.body, t_obs=t_obs, view="camera", note=row.note, extra=extra,
                 bodies=row.bodies)


for _row in _PRESETS:
    register(_scene(_row))
