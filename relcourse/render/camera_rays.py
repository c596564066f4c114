r"""Camera rays: which null ray each pixel looks along, in the lab and in a body's rest frame.

A camera at the observation event :math:`(t_{obs}, \mathbf c)` (``c`` = ``camera_position``,
the observer at the origin by default) records, in pixel (i, j), the light that arrives
along the past-directed null ray through the pixel centre,

.. math:: t(s) = t_{obs} - s, \qquad \mathbf x(s) = \mathbf c + s\,\hat{\mathbf d},
          \qquad s \ge 0,

with :math:`\hat{\mathbf d}` the unit vector from the camera towards where the light comes
from (the photon travels along :math:`-\hat{\mathbf d}`); ``s`` is the light-travel time,
so the emission time of whatever the ray meets first is :math:`t_{em} = t_{obs} - s`.

**Pixel directions.** Pixel (i, j) of a W x H image (row i from the top) has the image
coordinates of its centre

.. math:: u_j = \frac{2(j + \tfrac12)}{W} - 1, \qquad
          v_i = \Big(1 - \frac{2(i + \tfrac12)}{H}\Big)\frac{H}{W}

(square pixels; u = +-1 are the edges of the horizontal field of view). A
:class:`~relcourse.PinholeCamera` looks along
:math:`\hat{\mathbf d}\propto \hat{\mathbf f} + (u\,\hat{\mathbf r} + v\,\hat{\mathbf u})
\tan(\mathrm{fov}/2)`; an :class:`AngularCamera` (equidistant, "fisheye") along the
direction at angle :math:`\psi = \tfrac12\mathrm{fov}\,\sqrt{u^2+v^2}` from the view axis,
at azimuth :math:`\chi = \operatorname{atan2}(v, u)`.

**A moving camera** (velocity :math:`\boldsymbol\beta_c`, ``camera_velocity``) sees pixel
direction :math:`\hat{\mathbf d}'` in its own frame; the photon direction
:math:`-\hat{\mathbf d}'` is aberrated into the lab with :func:`relcourse.aberrate`
(:math:`\hat{\mathbf n} = \mathrm{aberrate}(-\hat{\mathbf d}', \boldsymbol\beta_c)`,
:math:`\hat{\mathbf d} = -\hat{\mathbf n}`), and the camera receives the frequency
:math:`\nu_{cam} = \gamma_c(1 + \boldsymbol\beta_c\cdot\hat{\mathbf d})\,\nu_{lab}`.

**Into a body's rest frame.** For an inertial body (velocity :math:`\boldsymbol\beta`,
reference point at :math:`\mathbf a` at lab time 0) the boost
:math:`\Lambda(\boldsymbol\beta)` takes the event :math:`(t, \mathbf x)` to rest-frame
coordinates :math:`\mathbf x' = P(\mathbf x - \mathbf a) - \gamma\boldsymbol\beta t`,
:math:`P(\mathbf v) = \mathbf v + \frac{\gamma^2}{1+\gamma}(\boldsymbol\beta\cdot
\mathbf v)\boldsymbol\beta`, in which a body point with proper offset
:math:`\mathbf x'` sits still at :math:`\mathbf x'`. The null ray stays a straight line:

.. math:: \mathbf x'(s) = \mathbf o' + s\,\mathbf e', \qquad
          \mathbf o' = P(\mathbf c - \mathbf a) - \gamma\boldsymbol\beta\, t_{obs}, \qquad
          \mathbf e' = P(\hat{\mathbf d}) + \gamma\boldsymbol\beta ,

with :math:`|\mathbf e'| = \gamma(1 + \boldsymbol\beta\cdot\hat{\mathbf d}) = 1/D`, D the
Doppler factor of the light (the paper's eqs. doppler11-13): the aberration formula of
:func:`relcourse.aberrate` for the photon direction :math:`-\hat{\mathbf d}`. Written out,
:math:`\mathbf e' = \hat{\mathbf d} + \hat{\boldsymbol\beta}\,[(\gamma - 1)c + \gamma\beta]`
with :math:`c = \hat{\boldsymbol\beta}\cdot\hat{\mathbf d}`, and
:math:`1 + \beta c = (1/\gamma^2 + \beta^2(1 - c^2))/(1 - \beta c)` for c < 0 (no
cancellation when looking back at a receding body).
"""

__all__ = [
    "AngularCamera",
    "camera_to_lab",
    "image_coordinates",
    "pixel_directions",
    "pixel_grid",
    "rest_frame_rays",
]

import numpy as np

from ..errors import as_vector3
from ..optics import PinholeCamera, aberrate


class AngularCamera:
    r"""An equidistant ("fisheye", angular) camera at the observer.

    A direction at angle :math:`\psi` from the view axis and at azimuth :math:`\chi`
    around it (from the image's right towards its up) lands at

    .. math:: (u, v) = \frac{\psi}{\mathrm{fov}/2}\,(\cos\chi, \sin\chi),

    so distances from the image centre are true angles, and the edges of the horizontal
    field of view are at u = +-1 (the same image convention as
    :class:`~relcourse.PinholeCamera`). A circle on the sky centred on the view axis is a
    circle in the image at any size.

    Parameters
    ----------
    direction : array_like, shape (3,)
        View axis (need not be unit).
    up : array_like, shape (3,), optional
        Which way is up; orthogonalised against ``direction``, must not be parallel to it.
    fov_deg : float, optional
        Full horizontal field of view in degrees, 0 < fov_deg <= 360.

    Attributes
    ----------
    right, up, forward : numpy.ndarray, shape (3,)
        Orthonormal basis, right = forward x up (as :class:`~relcourse.PinholeCamera`).
    fov_deg : float
    focal_length : float
        Image units per radian, ``1 / (fov/2)``.

    Examples
    --------
    >>> import numpy as np
    >>> from relcourse import render as rr
    >>> cam = rr.AngularCamera([0, 1, 0], up=[0, 0, 1], fov_deg=90)
    >>> u, v = cam.project([[1.0, 1.0, 0.0], [0.0, 1.0, 1.0]])     # 45 deg right, 45 deg up
    >>> np.round(u, 12), np.round(v, 12)
    (array([1., 0.]), array([0., 1.]))
    """

    def __init__(self, direction, up=(0.0, 0.0, 1.0), fov_deg=90.0):
        fov = np.asarray(fov_deg, dtype=float)
        if fov.ndim != 0 or not (0 < fov <= 360):
            raise ValueError(f"fov_deg: must be a scalar in (0, 360] degrees; got {fov_deg!r}")
        basis = PinholeCamera(direction, up=up)      # same checks and basis
        self.right, self.up, self.forward = basis.right, basis.up, basis.forward
        self.fov_deg = float(fov)
        self.focal_length = 1.0 / (np.radians(self.fov_deg) / 2)

    def __repr__(self):
        return (
            f"AngularCamera(direction={self.forward.tolist()}, up={self.up.tolist()}, "
            f"fov_deg={self.fov_deg})"
        )

    def camera_coordinates(self, points):
        """Coordinates (right, up, forward) of ``points``, shape (..., 3)."""
        p = np.asarray(points, dtype=float)
        return np.einsum("...j,ij->...i", p, np.stack([self.right, self.up, self.forward]))

    def project(self, points):
        """Image coordinates ``(u, v)`` of ``points`` (..., 3); see the class docstring."""
        c = self.camera_coordinates(points)
        rho = np.hypot(c[..., 0], c[..., 1])
        psi = np.arctan2(rho, c[..., 2])
        with np.errstate(invalid="ignore", divide="ignore"):
            cx = np.where(rho > 0, c[..., 0] / rho, 1.0)
            sy = np.where(rho > 0, c[..., 1] / rho, 0.0)
        return psi * self.focal_length * cx, psi * self.focal_length * sy


_CAMERAS = (PinholeCamera, AngularCamera)


def _check_camera(camera):
    if not isinstance(camera, _CAMERAS):
        raise TypeError(
            "camera: must be a relcourse PinholeCamera or relcourse.render.AngularCamera; "
            f"got {type(camera).__name__}"
        )
    return camera


def check_size(size):
    """``(W, H)`` as two ints >= 1 (the image's width and height in pixels)."""
    try:
        w, h = (int(v) for v in size)
        ok = all(float(v) == int(v) for v in size) and len(tuple(size)) == 2
    except (TypeError, ValueError):
        ok = False
    if not ok or w < 1 or h < 1:
        raise ValueError(f"size: must be (width, height), two integers >= 1; got {size!r}")
    if w * h > 16_777_216:
        raise ValueError(f"size: at most 16.7 million pixels (4096 x 4096); got {w} x {h}")
    return w, h


def pixel_grid(size):
    """Image coordinates ``(u, v)`` of the pixel centres, each of shape (H, W).

    Examples
    --------
    >>> from relcourse import render as rr
    >>> u, v = rr.camera_rays.pixel_grid((4, 2))
    >>> u[0].tolist(), v[:, 0].tolist()
    ([-0.75, -0.25, 0.25, 0.75], [0.25, -0.25])
    """
    w, h = check_size(size)
    u = (2.0 * (np.arange(w) + 0.5) / w) - 1.0
    v = (1.0 - 2.0 * (np.arange(h) + 0.5) / h) * (h / w)
    return np.broadcast_to(u, (h, w)), np.broadcast_to(v[:, None], (h, w))


_CACHE = {}


def pixel_directions(camera, size):
    r"""Unit directions :math:`\hat{\mathbf d}` (camera frame) of the pixel centres.

    Returns
    -------
    directions : numpy.ndarray, shape (H, W, 3)
    valid : numpy.ndarray of bool, shape (H, W)
        False for angular-camera pixels beyond 180 degrees from the axis (no ray).

    Examples
    --------
    >>> import numpy as np, relcourse as rc
    >>> from relcourse import render as rr
    >>> d, ok = rr.camera_rays.pixel_directions(rc.PinholeCamera([0, 1, 0], fov_deg=90),
    ...                                         (2, 1))
    >>> np.round(d[0], 6)                 # u = -0.5, +0.5: right is +x here
    array([[-0.447214,  0.894427,  0.      ],
           [ 0.447214,  0.894427,  0.      ]])
    """
    cam = _check_camera(camera)
    key = (type(cam).__name__, tuple(cam.forward), tuple(cam.up), tuple(cam.right),
           cam.fov_deg, check_size(size))
    hit = _CACHE.get(key)
    if hit is None:
        hit = _pixel_directions(cam, size)
        for a in hit:
            a.setflags(write=False)
        if len(_CACHE) >= 4:
            _CACHE.pop(next(iter(_CACHE)))
        _CACHE[key] = hit
    return hit


def _pixel_directions(cam, size):
    u, v = pixel_grid(size)
    if isinstance(cam, PinholeCamera):
        k = np.tan(np.radians(cam.fov_deg) / 2)
        x, y = u * k, v * k
        d = cam.forward + x[..., None] * cam.right + y[..., None] * cam.up
        d /= np.sqrt(1.0 + x * x + y * y)[..., None]
        return d, np.ones(u.shape, dtype=bool)
    half = np.radians(cam.fov_deg) / 2
    x, y = u * half, v * half
    psi = np.hypot(x, y)
    with np.errstate(invalid="ignore", divide="ignore"):
        cx = np.where(psi > 0, x / psi, 1.0)
        sy = np.where(psi > 0, y / psi, 0.0)
    sp = np.sin(psi)
    d = (np.cos(psi)[..., None] * cam.forward + (sp * cx)[..., None] * cam.right
         + (sp * sy)[..., None] * cam.up)
    return d, psi <= np.pi


def image_coordinates(camera, points):
    """Image coordinates ``(u, v)`` (the pixel-grid units of :func:`pixel_grid`) of points.

    Pinhole: NaN behind the camera. Angular: every direction has an image point.
    """
    cam = _check_camera(camera)
    u, v = cam.project(points)
    return np.asarray(u, dtype=float), np.asarray(v, dtype=float)


def camera_to_lab(directions, camera_velocity):
    r"""Pixel directions from a moving camera's frame into the lab, and its frequency factor.

    .. math:: \hat{\mathbf d} = -\,\mathrm{aberrate}(-\hat{\mathbf d}', \boldsymbol\beta_c),
              \qquad \frac{\nu_{cam}}{\nu_{lab}} = \gamma_c(1 + \boldsymbol\beta_c\cdot
              \hat{\mathbf d})

    Parameters
    ----------
    directions : array_like, shape (..., 3)
        Unit directions towards the source, in the camera's frame.
    camera_velocity : array_like, shape (3,)

    Returns
    -------
    directions : numpy.ndarray, shape (..., 3)
        Lab directions towards the source.
    factor : numpy.ndarray, shape (...)
        :math:`\nu_{cam}/\nu_{lab}`; multiply a lab Doppler factor by it.

    Examples
    --------
    >>> import numpy as np
    >>> from relcourse import render as rr
    >>> d, k = rr.camera_rays.camera_to_lab([[0.0, 1.0, 0.0], [1.0, 0, 0]], [0.6, 0, 0])
    >>> np.round(d, 12) + 0.0, np.round(k, 12)    # sideways in the camera: from behind
    (array([[-0.6,  0.8,  0. ],
           [ 1. ,  0. ,  0. ]]), array([0.8, 2. ]))
    """
    bc = as_vector3("camera_velocity", camera_velocity)
    d = np.asarray(directions, dtype=float)
    if not bc.any():
        return d, np.ones(d.shape[:-1])
    n, ratio = aberrate(-d, bc, return_doppler=True)
    return -n, 1.0 / ratio


def rest_frame_rays(origin, t_obs, directions, beta, a):
    r"""The pixel rays in an inertial body's rest frame (see the module docstring).

    Parameters
    ----------
    origin : array_like, shape (3,)
        Lab position of the camera at the observation event.
    t_obs : float
    directions : numpy.ndarray, shape (N, 3)
        Lab unit directions towards the source.
    beta, a : array_like, shape (3,)
        The body's velocity and reference point at lab time 0.

    Returns
    -------
    o : numpy.ndarray, shape (3,)
        Rest-frame position of the observation event.
    e_hat : numpy.ndarray, shape (N, 3)
        Unit rest-frame directions of the rays (towards the source).
    e_len : numpy.ndarray, shape (N,)
        :math:`|\mathbf e'| = \gamma(1 + \boldsymbol\beta\cdot\hat{\mathbf d}) = 1/D`:
        rest-frame length per unit of lab light-travel time ``s``.

    Examples
    --------
    >>> import numpy as np
    >>> from relcourse import render as rr
    >>> o, e, k = rr.camera_rays.rest_frame_rays([0, 0, 0], 0.0, np.array([[0.0, 1, 0]]),
    ...                                          [0.6, 0, 0], [0, 5, 0])
    >>> o, np.round(e, 12), k               # seen side-on: came from behind in the rest frame
    (array([ 0., -5.,  0.]), array([[0.6, 0.8, 0. ]]), array([1.25]))
    """
    beta = np.asarray(beta, dtype=float)
    dx = np.asarray(origin, dtype=float) - np.asarray(a, dtype=float)
    d = np.asarray(directions, dtype=float)
    b2 = float(beta @ beta)
    if b2 == 0.0:
        return dx.copy(), d.copy(), np.ones(d.shape[:-1])
    b = np.sqrt(b2)
    g = 1.0 / np.sqrt((1.0 - b) * (1.0 + b))
    o = dx + beta * ((g * g / (1.0 + g)) * float(beta @ dx) - g * float(t_obs))
    bh = beta / b
    dX, dY, dZ = d[..., 0], d[..., 1], d[..., 2]
    c = bh[0] * dX + bh[1] * dY + bh[2] * dZ
    k = (g - 1.0) * c + g * b
    e = np.empty(d.shape)
    e[..., 0] = dX + k * bh[0]
    e[..., 1] = dY + k * bh[1]
    e[..., 2] = dZ + k * bh[2]
    e /= np.sqrt(e[..., 0] ** 2 + e[..., 1] ** 2 + e[..., 2] ** 2)[..., None]
    # |e'| = gamma (1 + b c); for c < 0 as gamma (1/gamma^2 + b^2 (1 - c^2)) / (1 - b c)
    with np.errstate(invalid="ignore"):
        s2 = np.maximum((1.0 - c) * (1.0 + c), 0.0)
        e_len = np.where(c < 0, g * ((1.0 - b) * (1.0 + b) + b2 * s2) / (1.0 - b * c),
                         g * (1.0 + b * c))
    return o, e, e_len
