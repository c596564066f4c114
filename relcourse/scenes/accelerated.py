"""Accelerated scenes of the paper (its section 3): Born-rigid rods, lines, spheres, cones.

Every preset cites its figure label in ``figure`` and takes its parameters (alpha, v0, x0,
sizes, t_obs) from the paper's text. Figures without a number of their own get a letter
after the preceding one (the label ``funky`` is ``fig26b``, ``fig35_new`` is ``fig35b``,
``fig35_new_new`` is ``fig35c``, the two panels of ``cones`` are ``fig35d``/``fig35e``,
the four spheres of fig. 36 are ``fig36a``-``fig36d``). Where the paper leaves a
parameter out, or contradicts the physics, ``note`` says what is used and why.

Keys used in ``extra``:

- ``valid``: False when the paper's body reaches beyond the pivot (some point has
  1 + alpha*l <= 0, errata 44 and 54). ``mesh()`` is still the paper's body, and
  :func:`relcourse.apparent` / :meth:`~relcourse.BornRigid.position` then raise a
  :class:`~relcourse.RelativityError` that counts the offending points: the notebooks
  catch it and explain the paper's "cut-off sphere". ``max_rear_extent`` is 1/alpha.
- ``points_l``: the proper x-offsets of the points whose worldlines (``view="minkowski"``)
  or curves (``view="curve"``) the figure draws.
- ``t_range``: the lab-time axis of a Minkowski diagram; ``t_obs_range``: the time axis
  of a figure that plots a quantity against t_obs.
- ``first_visible``: the visibility horizon x0 - sqrt((1 + v0)/(1 - v0))/alpha, when
  some of the figure's t_obs lie before it (nothing is seen then).
- ``alpha_family``, ``inertial_limit_beta``: fig. 36's accelerations and their
  alpha -> 0 limit (eq. 51).

>>> from relcourse import scenes
>>> s = scenes.get("fig31_sphere")
>>> s.motion
BornRigid(alpha=0.5, v0=0.0, x0=[0.0, 0.0, 0.0])
>>> s.t_obs
(-1.0, 0.0, 2.0, 5.0, 10.0)
>>> scenes.get("fig32_cutoff_sphere").extra["valid"]
False
"""

__all__: list[str] = []

from functools import partial

import numpy as np

from ..born_rigid import BornRigid, EqualAcceleration
from . import Scene, register
from ._bodies import renamed

_SPHERE_TIMES = (-1.0, 0.0, 2.0, 5.0, 10.0)


# ------------------------------------------------------------------------ body factories
# shapes is imported inside the factories: this module imports without it. Meshes are
# never changed after construction: a named body is built anew (_bodies.renamed).
def _points(ls, name):
    from ..shapes import Mesh

    v = np.zeros((len(ls), 3))
    v[:, 0] = ls
    return Mesh(v, name=name)


def _rod(l_min, l_max, n=121, name="rod"):
    from ..shapes import line_segment

    return renamed(line_segment((l_min, 0.0, 0.0), (l_max, 0.0, 0.0), n=n), name)


def _vertical_line(length, n=201, name="vertical line"):
    from ..shapes import line_segment

    return renamed(line_segment((0.0, -length / 2, 0.0), (0.0, length / 2, 0.0), n=n), name)


def _circle(radius, n=72, name="circle"):
    from ..shapes import circle

    return renamed(circle(radius=radius, center=(0.0, 0.0, 0.0), normal=(0.0, 0.0, 1.0), n=n),
                   name)


def _sphere(radius, n_theta=32, n_phi=64, name="sphere"):
    from ..shapes import sphere

    mesh = sphere(radius=radius, center=(0.0, 0.0, 0.0), n_theta=n_theta, n_phi=n_phi,
                  parametrisation="paper")
    return mesh if mesh.name == name else renamed(mesh, name)


def _cone_transverse():
    # Unit radius, height 2, axis along z (Mathematica's default Cone[]: base at z = -1,
    # apex at z = +1); the accelerating reference point is the cone point (0, 1, 0).
    from ..shapes import cone

    mesh = cone(radius=1.0, height=2.0, center=(0.0, 0.0, 0.0))
    return renamed(mesh.with_vertices(mesh.vertices - np.array([0.0, 1.0, 0.0])),
                   "cone (reference point at (0, 1, 0))")


def _cone_along_x():
    # Radius 0.5, height 1, lying along +x; the reference point is the base centre.
    from ..shapes import cone

    mesh = cone(radius=0.5, height=1.0, center=(0.0, 0.0, 0.5))
    v = mesh.vertices
    rotated = np.stack([v[:, 2], v[:, 1], -v[:, 0]], axis=1)   # z -> x, a proper rotation
    return renamed(mesh.with_vertices(rotated), "cone along x (reference point: base centre)")


def _add(**kwargs):
    kwargs["t_obs"] = tuple(float(t) for t in kwargs.get("t_obs", (0.0,)))
    return register(Scene(**kwargs))


def _horizon(motion):
    return float(motion.first_visible([0.0, 0.0, 0.0]))


# ------------------------------------------------------------ section 3.3: equations of motion
_add(
    name="fig22_rod_worldlines",
    figure="fig. 22",
    title="Worldlines of the midpoint and right end of a Born-rigid rod, l' = 10, alpha = 0.15",
    motion=BornRigid(0.15),
    body=partial(_rod, -5.0, 5.0, 11, "rod, l' = 10"),
    view="minkowski",
    note="Eq. (30): the right end (l = l'/2 = 5) has proper acceleration "
         "2 alpha/(2 + alpha l') = 0.0857; the rod's lab length shrinks with time.",
    extra={"points_l": (0.0, 5.0), "t_range": (-10.0, 10.0)},
)

_m23 = BornRigid(0.9, v0=0.5, x0=(1.0, 0.0, 0.0))
_add(
    name="fig23_rod_worldlines",
    figure="fig. 23",
    title="Worldlines of the left end, centre and right end of a rod, l' = 6, alpha = 0.9, "
          "v0 = 0.5, x0 = 1",
    motion=_m23,
    body=partial(_points, (-3.0, 0.0, 3.0), "rod ends and centre, l' = 6"),
    view="minkowski",
    note="The paper's left end (l = -3) lies beyond the pivot: 1 + alpha l = -1.7 < 0 "
         "(1/alpha = 1.11). Its 'very different' worldline is the minus-sign branch of "
         "eq. (36), which no point of a rigid body can follow (errata 43-44); "
         "BornRigid raises RelativityError for it. Eq. (36) itself is misprinted (erratum "
         "43); the corrected form is used.",
    extra={"valid": False, "max_rear_extent": 1.0 / 0.9, "points_l": (-3.0, 0.0, 3.0),
           "t_range": (-4.0, 4.0)},
)

# ------------------------------------------------------- section 3.4: points and rods
_add(
    name="fig24_point",
    figure="fig. 24",
    title="A point with alpha = 0.5 from rest: apparent position and apparent velocity",
    motion=BornRigid(0.5),
    body=partial(_points, (0.0,), "point"),
    t_obs=(-1.5, -1.0, 0.0, 2.0, 4.0),
    view="curve",
    note="Eqs. (37)-(39). The apparent velocity tends to -infinity as t_obs -> -1/alpha = -2 "
         "from above, and is 0 at t_obs = 0 (the text says 'as t_obs -> 0'; erratum 48).",
    extra={"points_l": (0.0,), "t_obs_range": (-1.9, 6.0), "first_visible": -2.0},
)

_add(
    name="fig25_point_trajectories",
    figure="fig. 25",
    title="Apparent trajectories of points l' = 0, 1, 2, 3 ahead of a reference point, "
          "alpha = 0.5",
    motion=BornRigid(0.5),
    body=partial(_points, (0.0, 1.0, 2.0, 3.0), "points l' = 0..3"),
    t_obs=(-1.5, 0.0, 2.0, 4.0),
    view="curve",
    note="Eq. (xapp1) for every point (l' > 0). All appear at infinity at t_obs = -2.",
    extra={"points_l": (0.0, 1.0, 2.0, 3.0), "t_obs_range": (-1.9, 6.0),
           "first_visible": -2.0},
)

_add(
    name="fig26_rod_length",
    figure="fig. 26",
    title="Apparent length of a rod, l' = 6, midpoint alpha = 0.5 (beyond the rigid limit)",
    motion=BornRigid(0.5),
    body=partial(_rod, -3.0, 3.0, 121, "rod, l' = 6"),
    t_obs=(-1.0, 0.0, 2.0, 5.0),
    view="curve",
    note="The paper's rod breaks its own limit l'/2 < 1/alpha = 2: its rear end (l = -3) "
         "has 1 + alpha l = -0.5 < 0, so BornRigid raises RelativityError. The printed "
         "curve l'/(1 + alpha t_obs) of eq. (42) is not the apparent length of any rigid "
         "rod; eq. (42) also needs the rear end in the (xapp1) branch, t_obs^2 >= "
         "l'/alpha - l'^2/4 (erratum 54). A rod with l' < 4 is physical.",
    extra={"valid": False, "max_rear_extent": 2.0, "rod_length": 6.0,
           "points_l": (-3.0, 3.0), "t_obs_range": (-1.9, 10.0)},
)

_add(
    name="fig26b_rod_two_branches",
    figure="fig. funky",
    title="Apparent length of a rod l' = 2 (ends at l = -1, 1), alpha = 0.5: both branches",
    motion=BornRigid(0.5),
    body=partial(_rod, -1.0, 1.0, 41, "rod, l' = 2"),
    t_obs=(-1.0, 0.0, float(np.sqrt(3.0)), 3.0),
    view="curve",
    note="The rear end is in the (xapp2) branch for |t_obs| < sqrt(3). The paper calls "
         "t_obs = sqrt(3) a discontinuity; the apparent length is continuous there (1.0718), "
         "only its slope jumps (erratum 52). Eq. (42) fails inside |t_obs| < sqrt(3) "
         "(erratum 54).",
    extra={"points_l": (-1.0, 1.0), "t_obs_range": (-1.9, 6.0)},
)

# ---------------------------------------------------------------- vertical lines, disks
_add(
    name="fig27_disk_horizon",
    figure="fig. 27",
    title="A disk's worldlines against the past light cone at t_obs = -1/alpha = -2",
    motion=BornRigid(0.5),
    body=partial(_circle, 1.0, 72, "circle r = 1"),
    t_obs=(-2.0,),
    view="lightcone",
    note="The paper gives no radius; r = 1 (as in fig. 34) is used. At t_obs = -2 exactly "
         "no point is visible (visible is False everywhere): every worldline is asymptotic "
         "to the cone, the image is at infinity. Any t_obs > -2 shows the whole disk.",
    extra={"first_visible": -2.0, "t_range": (-10.0, 2.0)},
)

_add(
    name="fig28_vertical_line",
    figure="fig. 28",
    title="A vertical line of proper length 20, alpha = 0.5 from rest",
    motion=BornRigid(0.5),
    body=partial(_vertical_line, 20.0, 201, "vertical line, length 20"),
    t_obs=(-1.0, 0.0, 2.0, 4.0, 10.0),
    view="shape",
    note="Every point has l = 0, hence proper acceleration alpha. Emission times are the "
         "'-' root (43second) for every t_obs > -1/alpha; the '+' root (43) is spurious and "
         "both printed denominators should read 2(1 - t_obs^2 alpha^2) (errata 55-56). "
         "At t_obs = 0 the image is the parabola x = alpha y^2/2 (curvature eq. 44).",
)

_m29 = BornRigid(0.5, v0=0.9)
_add(
    name="fig29_vertical_line",
    figure="fig. 29",
    title="A vertical line with v0 = 0.9, alpha = 0.5",
    motion=_m29,
    body=partial(_vertical_line, 20.0, 201, "vertical line, length 20"),
    t_obs=(-5.0, -1.0, 0.0, 2.0, 5.0, 15.0),
    view="shape",
    note="The paper gives no length; 20 (as in fig. 28) is used. It prints the times as "
         "-5, 1, 0, 2, 5, 15; the 1 is taken to be -1. The line is visible from t_obs = "
         f"-2 sqrt(19) = {_horizon(_m29):.4f} on, not from -1/alpha (erratum 66). At "
         "t_obs = 0 the image has a corner at y = 0 (one-sided slopes -+ v0 gamma0, eq. 45 "
         "with its sign corrected, errata 60-61).",
    extra={"first_visible": _horizon(_m29)},
)

_m30 = BornRigid(10.0, v0=0.2, x0=(1.0, 3.0, 3.0))
_add(
    name="fig30_vertical_line",
    figure="fig. 30",
    title="A vertical line of length 30, alpha = 10, v0 = 0.2, midpoint at (1, 3, 3)",
    motion=_m30,
    body=partial(_vertical_line, 30.0, 301, "vertical line, length 30"),
    t_obs=(-10.0, -5.0, 0.0, 5.0, 10.0),
    view="shape",
    note=f"The line is first visible at t_obs = 1 - sqrt(1.2/0.8)/10 = {_horizon(_m30):.4f}, "
         "so the paper's panels at t_obs = -10, -5 and 0 cannot show it (all points are "
         "NaN / not visible); only t_obs = 5 and 10 do (erratum 66).",
    extra={"first_visible": _horizon(_m30)},
)

# -------------------------------------------------------------------------------- spheres
_add(
    name="fig31_sphere",
    figure="fig. 31",
    title="A sphere of radius 1, alpha = 0.5 from rest",
    motion=BornRigid(0.5),
    body=partial(_sphere, 1.0),
    t_obs=_SPHERE_TIMES,
    view="shape",
    note="Paper parametrisation (r sin theta sin phi, r sin theta cos phi, r cos theta). At "
         "t_obs = 0 the apparent sphere is the proper sphere shifted by r^2 alpha/2 = 0.25 "
         "(eq. 49); the emission times there are minus eq. (47) (erratum 63). Nothing is "
         "visible before t_obs = -2.",
    extra={"first_visible": -2.0},
)

_add(
    name="fig32_cutoff_sphere",
    figure="fig. 32",
    title="The paper's 'cut-off' sphere: radius 5 with alpha = 0.5 (beyond the rigid limit)",
    motion=BornRigid(0.5),
    body=partial(_sphere, 5.0),
    t_obs=(0.0,),
    view="shape",
    note="r = 5 > 1/alpha = 2: the points with l = r sin theta sin phi <= -2 would lie "
         "beyond the pivot (eq. 48), so BornRigid raises RelativityError saying how many. "
         "The paper's 'cut-off' picture is what ignoring this gives (its minus branch of "
         "eq. 36). The paper gives no t_obs; 0 is used.",
    extra={"valid": False, "max_rear_extent": 2.0},
)

_add(
    name="fig33_cutoff_worldlines",
    figure="fig. 33",
    title="Worldlines of the left end, centre and right end of the radius-5 sphere, "
          "alpha = 0.5",
    motion=BornRigid(0.5),
    body=partial(_points, (-5.0, 0.0, 5.0), "sphere r = 5: left, centre, right"),
    view="minkowski",
    note="The pivot (x = -2 at t = 0) lies between the centre and the left end (l = -5): "
         "that point cannot belong to a Born-rigid body (1 + alpha l = -1.5 < 0) and "
         "BornRigid raises RelativityError for it.",
    extra={"valid": False, "max_rear_extent": 2.0, "points_l": (-5.0, 0.0, 5.0),
           "t_range": (-6.0, 6.0)},
)

_add(
    name="fig34_circle_lightcone",
    figure="fig. 34",
    title="A circle of radius 1, alpha = 0.5, on the past light cone at t_obs = 0",
    motion=BornRigid(0.5),
    body=partial(_circle, 1.0, 72, "circle r = 1"),
    t_obs=(0.0,),
    view="lightcone",
    note="Eq. (50): the apparent circle is x = 1/4 + cos theta, y = sin theta, the proper "
         "circle shifted by r^2 alpha/2.",
    extra={"t_range": (-3.0, 1.0)},
)

_m35 = BornRigid(0.5, v0=0.9)
_add(
    name="fig35_sphere",
    figure="fig. 35",
    title="A sphere of radius 1, alpha = 0.5, v0 = 0.9",
    motion=_m35,
    body=partial(_sphere, 1.0),
    t_obs=(-5.0, -3.0, 0.0, 3.0, 5.0),
    view="shape",
    note=f"Visible from t_obs = -2 sqrt(19) = {_horizon(_m35):.4f} on, so every panel shows "
         "it.",
)

_add(
    name="fig35b_sphere_offset",
    figure="fig. 35_new",
    title="A sphere, alpha = 0.5 from rest, centre at (0, 2, 1)",
    motion=BornRigid(0.5, v0=0.0, x0=(0.0, 2.0, 1.0)),
    body=partial(_sphere, 1.0),
    t_obs=_SPHERE_TIMES,
    view="shape",
    note="The paper gives no radius; r = 1 (as in figs. 31 and 35) is used.",
    extra={"first_visible": -2.0},
)

_add(
    name="fig35c_sphere_asymmetric",
    figure="fig. 35_new_new",
    title="A sphere, alpha = 0.9 from rest, centre at (1, 2, 1), seen at t_obs = 2",
    motion=BornRigid(0.9, v0=0.0, x0=(1.0, 2.0, 1.0)),
    body=partial(_sphere, 1.0),
    t_obs=(2.0,),
    view="shape",
    note="The paper gives no radius; r = 1 < 1/alpha = 1.11 is used.",
)

_add(
    name="fig35d_cone_transverse",
    figure="fig. cones (left)",
    title="A cone (radius 1, height 2), alpha = 0.8 from rest, reference point at (0, 1, 0)",
    motion=BornRigid(0.8),
    body=_cone_transverse,
    t_obs=(0.0,),
    view="shape",
    note="Interpretation: the cone is Mathematica's default (axis along z, base at z = -1, "
         "apex at z = 1) and its accelerating reference point is the cone point (0, 1, 0), "
         "so the proper offsets are the cone minus (0, 1, 0), with x0 = 0. The paper does "
         "not state the axis. Its rearmost points (l = -1) have 1 + alpha l = 0.2 > 0.",
)

_add(
    name="fig35e_cone_along_x",
    figure="fig. cones (right)",
    title="A cone (radius 0.5, height 1) along x, alpha = 0.8 from rest, reference point at "
          "the base centre",
    motion=BornRigid(0.8),
    body=_cone_along_x,
    t_obs=(0.0,),
    view="shape",
    note="The apex is taken to point along +x (the paper says only 'lying along the "
         "x-axis').",
)

for _tag, _alpha in (("a", 0.9), ("b", 0.3), ("c", 0.1), ("d", 0.01)):
    _add(
        name=f"fig36{_tag}_sphere_alpha{str(_alpha).replace('.', '')}",
        figure="fig. 36",
        title=f"A sphere of radius 1, v0 = 0.7, alpha = {_alpha}, at t_obs = 0",
        motion=BornRigid(_alpha, v0=0.7),
        body=partial(_sphere, 1.0),
        t_obs=(0.0,),
        view="shape",
        note="As alpha -> 0 the apparent sphere tends to that of an inertial sphere with "
             "beta = 0.7 (eq. 27, fig. 21); the curvature at (pi, pi) tends to 1 - v0^2.",
        extra={"alpha_family": (0.9, 0.3, 0.1, 0.01), "inertial_limit_beta": (0.7, 0.0, 0.0)},
    )

# -------------------------------------------------------------- section 3.1: Bell's ships
_add(
    name="sec31_bell_spaceships",
    figure="sec. 3.1 (text)",
    title="Bell's spaceships: two ships 1 apart with the same proper acceleration 0.5",
    motion=EqualAcceleration(0.5),
    body=partial(_rod, 0.0, 1.0, 11, "string between two ships"),
    t_obs=(0.0, 2.0, 5.0),
    view="minkowski",
    note="Not a figure of the paper: its section 3.1 in words. The lab distance stays 1; "
         "the proper length of the string, relcourse.proper_length(motion, 0, 1, t, "
         "frame='common') = gamma(t), grows, so the string breaks. Each ship has its own "
         "visibility horizon (-2 and -1).",
    extra={"points_l": (0.0, 1.0), "t_range": (0.0, 6.0)},
)
