r"""The Terrell rotation as four camera images: at rest, naively squashed, true, turned.

A body passes the observer at right angles; at the moment the light of its reference
point arrives perpendicular to the motion, :func:`terrell_views` renders

1. the body **at rest** at the same place;
2. the **naive** picture: the body at rest squashed by :math:`1/\gamma` along the motion
   (what "seeing the Lorentz contraction" would mean);
3. the **true image** of the moving body (light delay and aberration, ray traced);
4. the body **at rest, turned** by the aberration angle :math:`\arcsin\beta` about the
   axis normal to the motion and to the line of sight.

For a small, distant body the true image equals the fourth one (Terrell 1959), not the
second: the contraction is in the picture (a face along the motion is seen
:math:`1/\gamma` as long), and so is the face that trails the body, whose light left
earlier; together they are the projection of a turned body.
"""

__all__ = ["TerrellViews", "terrell_views"]

from dataclasses import dataclass

import numpy as np

from ..errors import RelativityError, as_real_scalar, check_positive
from ..motion import Inertial
from ..optics import PinholeCamera
from .camera_rays import AngularCamera
from .image import RenderedImage, parse_effects, render
from .intersections import Body, _mesh_arrays
from .spectra import Reflectance, exposure_for

_PROJECTIONS = ("angular", "pinhole")


@dataclass(frozen=True, eq=False)
class TerrellViews:
    r"""The four images of :func:`terrell_views` and the numbers that relate them.

    Attributes
    ----------
    rest, squashed, true, turned : RenderedImage
        The body at rest; at rest and squashed by :math:`1/\gamma` along x; moving (the
        true image); at rest and turned by ``turn`` about z. The per-pixel ``xp`` and
        ``normal`` of ``squashed`` and ``turned`` are those of the squashed and turned
        meshes: ``xp / squash`` and ``xp @ rotation`` give the body's own coordinates.
    beta : float
        Speed along +x (c = 1).
    gamma : float
        :math:`1/\sqrt{1 - \beta^2}`.
    turn : float
        The aberration angle :math:`\arcsin\beta`, in radians.
    distance : float
        Distance of the line of motion from the observer (light-seconds).
    t_obs : float
        Observation time, equal to ``distance``: the light the reference point sent at
        t = 0 from :math:`(0, d, 0)`.
    """

    rest: RenderedImage
    squashed: RenderedImage
    true: RenderedImage
    turned: RenderedImage
    beta: float
    gamma: float
    turn: float
    distance: float
    t_obs: float

    @property
    def images(self):
        """``(rest, squashed, true, turned)``."""
        return (self.rest, self.squashed, self.true, self.turned)

    @property
    def rotation(self):
        r"""The turn :math:`R_z(\arcsin\beta)` (3 x 3): a proper offset x' of the body is at
        ``rotation @ x'`` in the turned one."""
        return _rotation_z(self.turn)

    @property
    def squash(self):
        r"""The scale factors :math:`(1/\gamma, 1, 1)` of the naive, squashed body."""
        return np.array([1.0 / self.gamma, 1.0, 1.0])

    def __repr__(self):
        w, h = self.rest.size
        return (f"TerrellViews(beta={self.beta:g}, gamma={self.gamma:.6g}, "
                f"turn={np.degrees(self.turn):.4g} deg, distance={self.distance:g}, "
                f"{w}x{h})")


def _rotation_z(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _turned_emission(emission, R):
    """The emission of the turned body: a directed light turns with it, so every face
    keeps the shade it has in the moving body's rest frame."""
    if isinstance(emission, Reflectance) and emission.light is not None:
        return Reflectance(light=R @ emission.light, ambient=emission.ambient)
    return emission


def terrell_views(body, beta, distance, *, texture=None, emission=None, size=(120, 120),
                  fov_deg=40.0, projection="angular", effects="geometry", supersample=1):
    r"""Render a passing body four times: at rest, naively squashed, true, and turned.

    The body's reference point (the origin of its mesh) moves along +x on the line
    :math:`y = d`, :math:`z = 0` and crosses :math:`x = 0` at lab time 0. The camera at
    the origin looks along +y (up +z) at :math:`t_{obs} = d`, when the light its reference
    point sent at t = 0 arrives travelling at right angles to the motion. The three
    bodies at rest stand at :math:`(0, d, 0)`:

    .. math:: \mathbf x'_{squashed} = (x'/\gamma,\ y',\ z'),\qquad
              \mathbf x'_{turned} = R_z(\theta_T)\,\mathbf x',\qquad
              \theta_T = \arcsin\beta ,

    and the projection of the turned body equals that of the contracted one seen with
    light delay, since :math:`\ell'\cos\theta_T = \ell'/\gamma` (a face along the motion)
    and :math:`\ell'\sin\theta_T = \beta\ell'` (a face across it, the one that trails).

    Parameters
    ----------
    body : relcourse.render.Body, relcourse Mesh, trimesh.Trimesh or (vertices, faces)
        The body in its rest frame (proper offsets from its reference point). A ``Body``
        gives its mesh, texture and emission (its motion is not used).
    beta : float
        Speed along +x, in [0, 1) (c = 1).
    distance : float
        Distance d of the line of motion from the observer, larger than the body's
        bounding radius about its reference point (the camera stays outside the body).
    texture : callable, optional
        ``texture(xp, normal, face)`` (:mod:`relcourse.render.textures`); default the
        ``Body``'s, else light grey. The squashed and turned bodies carry the same pattern
        (painted at the body's own coordinates and normals).
    emission : Reflectance, Blackbody or Monochromatic, optional
        Default the ``Body``'s, else :class:`~relcourse.render.Reflectance`. A directed
        light turns with the turned body (its faces keep the shade they have in the
        moving body's frame).
    size : (int, int)
        ``(width, height)`` of each image in pixels.
    fov_deg : float
        Horizontal field of view in degrees.
    projection : {"angular", "pinhole"}
        :class:`~relcourse.render.AngularCamera` (true angles) or
        :class:`relcourse.PinholeCamera`.
    effects : {"geometry", "doppler", "all"} or tuple
        As in :func:`~relcourse.render.render`; the three bodies at rest have D = 1, so
        "geometry" (light delay and aberration only) compares like with like.
    supersample : int
        As in :func:`~relcourse.render.render`.

    Returns
    -------
    TerrellViews
        ``rest``, ``squashed``, ``true``, ``turned`` (:class:`RenderedImage`, one exposure
        for the four), ``beta``, ``gamma``, ``turn`` (radians), ``distance``, ``t_obs``.

    Raises
    ------
    RelativityError
        ``beta`` outside [0, 1), or not a finite real number.
    ValueError
        ``distance`` not above the body's bounding radius; an unknown ``projection``; a
        bad ``size``, ``fov_deg``, ``effects`` or ``supersample``.

    Notes
    -----
    Terrell (1959) and Penrose (1959): a small body seen under a small solid angle looks
    turned by :math:`\arcsin\beta` at right-angle arrival, and a sphere's outline stays a
    circle. The source paper shows the effect on a sphere in its section 2.2 (fig. 8) and
    its concluding camera figure (section 4). At a distance of a few body sizes the true
    image is also bent, the turn holds only approximately; the farther and narrower the
    view, the closer the true and turned images agree. The true image is exact
    (:func:`~relcourse.render.render`); nothing in it is a rotation.

    Examples
    --------
    >>> import numpy as np
    >>> from relcourse import render as rr, shapes
    >>> v = rr.terrell_views(shapes.cube(1.0), 0.6, 40.0, texture=rr.checker(0.25),
    ...                      size=(60, 8), fov_deg=3.0)
    >>> v
    TerrellViews(beta=0.6, gamma=1.25, turn=36.87 deg, distance=40, 60x8)
    >>> [int(im.hit.sum(axis=1).max()) for im in v.images]   # widths in pixels: 24/30 = 1/gamma
    [30, 24, 40, 40]
    >>> bool(np.array_equal(v.true.hit, v.turned.hit))   # a distant body looks turned
    True
    """
    if isinstance(body, Body):
        V, F = body.vertices, body.faces
        texture = body.texture if texture is None else texture
        emission = body.emission if emission is None else emission
    else:
        V, F, _ = _mesh_arrays(body)
    b = as_real_scalar("beta", beta)
    if not 0.0 <= b < 1.0:
        raise RelativityError(f"beta: the speed along +x must be in [0, 1) (c = 1); got {b!r}")
    d = check_positive("distance", distance, error=ValueError)
    reach = float(np.max(np.linalg.norm(V, axis=1)))
    if not d > reach:
        raise ValueError(
            f"distance: must exceed the body's bounding radius {reach:.6g} about its "
            f"reference point (else the camera is inside the body); got {d!r}")
    if projection not in _PROJECTIONS:
        raise ValueError(f"projection: must be one of {_PROJECTIONS}; got {projection!r}")
    parse_effects(effects)
    cam_type = AngularCamera if projection == "angular" else PinholeCamera
    camera = cam_type([0.0, 1.0, 0.0], up=[0.0, 0.0, 1.0], fov_deg=fov_deg)

    at = [0.0, d, 0.0]
    moving = Inertial([b, 0.0, 0.0], a=at)
    gamma = float(moving.gamma)
    turn = float(np.arcsin(b))
    R = _rotation_z(turn)
    squash = np.array([1.0 / gamma, 1.0, 1.0])
    still = Inertial([0.0, 0.0, 0.0], a=at)
    rest = Body((V, F), still, texture=texture, emission=emission)
    tex, emi, n_own = rest.texture, rest.emission, rest.face_normals

    def squashed_texture(xp, normal, face):
        return tex(np.asarray(xp) / squash, n_own[face], face)

    def turned_texture(xp, normal, face):
        return tex(np.asarray(xp) @ R, n_own[face], face)

    bodies = (
        rest,
        Body((V * squash, F), still, texture=squashed_texture, emission=emi,
             name=f"{rest.name}, squashed"),
        Body((V, F), moving, texture=tex, emission=emi,
             name=f"{rest.name}, moving"),
        Body((V @ R.T, F), still, texture=turned_texture, emission=_turned_emission(emi, R),
             name=f"{rest.name}, turned"),
    )
    exposure = exposure_for([emi])
    images = [render(x, camera, d, size=size, effects=effects, supersample=supersample,
                     exposure=exposure) for x in bodies]
    return TerrellViews(*images, beta=b, gamma=gamma, turn=turn, distance=d, t_obs=d)
