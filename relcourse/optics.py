r"""What the eye at the origin receives: sky directions, cameras, colour, aberration, intensity.

The appearance engine (:mod:`relcourse.appearance`) says *where* each point is seen
(its apparent position) and with which Doppler factor :math:`D`. This module turns that
into what an observer or a camera at the origin records:

- **Directions on the sky**: :func:`sky_direction`, :func:`sky_angles`,
  :func:`angular_separation`.
- **Images**: a flat-image-plane :class:`PinholeCamera` and the equidistant ("fisheye")
  :func:`angular_projection`. A pinhole camera maps a circle on the sky to a conic section,
  an ellipse away from the image centre, so it distorts the circular outline of a moving
  sphere; the angular projection keeps the angle from the view axis exact.
- **Colour**: :func:`received_wavelength` (:math:`\lambda_s/D`), :func:`observed_wavelength`
  and :func:`wavelength_to_srgb` from the CIE 1931 colour-matching functions (a table
  shipped in ``relcourse/data/``, made from colour-science by ``tools/make_cie_table.py``).
- **Aberration**: :func:`aberrate` (a photon direction from one frame to another) and
  :func:`aberration_cos` (the paper's eq. doppler14, Einstein 1905).
- **Intensity**: :func:`searchlight` (:math:`D^3` or :math:`D^4`).
- **Apparent speeds**: :func:`apparent_transverse_speed`,
  :func:`max_apparent_transverse_speed` (superluminal apparent motion).

Apparent positions of points that are not yet visible are NaN (see
:func:`relcourse.visible`); the functions here pass such NaN rows through unchanged.
Infinite values, and points exactly at the observer (no direction), raise.
"""

__all__ = [
    "PinholeCamera",
    "aberrate",
    "aberration_cos",
    "angular_projection",
    "angular_separation",
    "apparent_transverse_speed",
    "cie1931_cmfs",
    "max_apparent_transverse_speed",
    "observed_wavelength",
    "received_wavelength",
    "searchlight",
    "sky_angles",
    "sky_direction",
    "srgb_encode",
    "wavelength_to_srgb",
    "wavelength_to_xyz",
    "xyz_to_linear_srgb",
]

import functools
import importlib.resources

import numpy as np

from .appearance import doppler_factor
from .errors import RelativityError, _Immutable, as_real_array, as_vector3, frozen
from .kinematics import _checked_omb2
from .motion import _unit_and_norm

#: Visible range (nm) of the shipped CIE table; wavelengths outside it are shown black.
VISIBLE_NM = (380.0, 780.0)

#: XYZ -> linear sRGB (IEC 61966-2-1:1999, D65 white), the standard's published matrix.
XYZ_TO_LINEAR_SRGB = np.array(
    [
        [3.2406, -1.5372, -0.4986],
        [-0.9689, 1.8758, 0.0415],
        [0.0557, -0.2040, 1.0570],
    ]
)

_CMF_FILE = "cie1931_2deg_cmf.csv"
_BRIGHTNESS = ("full", "relative")
_KINDS = ("specific", "bolometric")


# ----------------------------------------------------------------------------- input checks
def _sky_points(name, points):
    """Points (..., 3) as float64. NaN rows (not-yet-visible points) pass; inf raises."""
    arr = as_real_array(name, points)
    if arr.ndim == 0 or arr.shape[-1] != 3:
        raise ValueError(f"{name}: must have shape (..., 3); got shape {arr.shape}")
    if np.isinf(arr).any():
        raise RelativityError(
            f"{name}: must be finite (NaN marks a point that is not yet visible); got "
            f"{int(np.isinf(arr).sum())} infinite value(s)"
        )
    return arr


def _norm(v):
    return np.sqrt(np.einsum("...i,...i->...", v, v))


def _apply3(M, v):
    """Rows of ``M`` (3, 3) dotted with ``v`` (..., 3); plain arithmetic, no BLAS threads."""
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    return np.stack([M[i, 0] * x + M[i, 1] * y + M[i, 2] * z for i in range(3)], axis=-1)


def _unit(name, points):
    """Unit vectors along ``points``; NaN rows stay NaN; a zero vector raises."""
    arr = _sky_points(name, points)
    big = np.max(np.abs(arr), axis=-1)  # scale first: no underflow or overflow in |x|
    if np.any(big == 0):
        raise ValueError(
            f"{name}: {int(np.count_nonzero(big == 0))} point(s) at the origin, where the "
            "observer is: a direction needs a nonzero vector"
        )
    with np.errstate(invalid="ignore"):
        scaled = arr / big[..., None]
    return scaled / _norm(scaled)[..., None]


def _positive(name, value, allow_nan=True):
    """Values > 0 as a float array; NaN allowed (not-yet-visible), inf and <= 0 raise."""
    arr = as_real_array(name, value)
    bad = np.isinf(arr) | (arr <= 0)
    if not allow_nan:
        bad |= np.isnan(arr)
    if bad.any():
        raise RelativityError(
            f"{name}: must be finite and > 0; got {int(bad.sum())} value(s) out of range "
            f"among {arr.size} (first: {float(arr[bad].flat[0])!r})"
        )
    return arr


def _speed(name, value):
    """Speeds in [0, 1) as a float array."""
    arr = as_real_array(name, value)
    bad = ~((arr >= 0) & (arr < 1))
    if bad.any():
        raise RelativityError(
            f"{name}: a speed must be in [0, 1) (c = 1); got {float(arr[bad].flat[0])!r} "
            f"({int(bad.sum())} of {arr.size} values out of range)"
        )
    return arr


# ----------------------------------------------------------------------------- directions
def sky_direction(points):
    r"""Unit vectors from the observer (the origin) towards ``points``.

    .. math:: \hat{\mathbf d} = \mathbf x_{app}/|\mathbf x_{app}|

    Parameters
    ----------
    points : array_like, shape (..., 3)
        Apparent positions (NaN rows for points that are not yet visible pass through).

    Returns
    -------
    numpy.ndarray, shape (..., 3)

    Raises
    ------
    ValueError
        If a point is exactly at the origin.

    Notes
    -----
    The observer sees a point in the direction of its apparent position (paper, text
    after eq. doppler13): the incoming photon travels along :math:`-\hat{\mathbf d}`.

    Examples
    --------
    >>> import relcourse as rc
    >>> rc.sky_direction([[3.0, 0, 4.0], [0, -2.0, 0]])
    array([[ 0.6,  0. ,  0.8],
           [ 0. , -1. ,  0. ]])
    """
    return _unit("points", points)


def sky_angles(points):
    r"""Polar and azimuthal angle of each point's direction as seen from the origin.

    .. math:: \vartheta = \operatorname{atan2}(\sqrt{x^2+y^2},\, z),\qquad
              \varphi = \operatorname{atan2}(y, x)

    Parameters
    ----------
    points : array_like, shape (..., 3)

    Returns
    -------
    polar : numpy.ndarray, shape (...)
        Angle from +z, in [0, pi].
    azimuth : numpy.ndarray, shape (...)
        Angle from +x towards +y, in (-pi, pi].

    Notes
    -----
    Standard spherical angles (not the paper's sphere parametrisation, which measures its
    azimuth from +y). ``atan2`` keeps full accuracy near the poles.

    Examples
    --------
    >>> import numpy as np, relcourse as rc
    >>> pol, az = rc.sky_angles([0.0, 1.0, 1.0])
    >>> float(np.degrees(pol)), float(np.degrees(az))
    (45.0..., 90.0)
    """
    p = _sky_points("points", points)
    if np.any(np.max(np.abs(p), axis=-1) == 0):
        raise ValueError("points: a point at the origin (the observer) has no sky direction")
    return np.arctan2(np.hypot(p[..., 0], p[..., 1]), p[..., 2]), np.arctan2(
        p[..., 1], p[..., 0]
    )


def angular_separation(a, b):
    r"""Angle between two directions, accurate for tiny and for near-pi angles.

    .. math:: \psi = \operatorname{atan2}(|\mathbf a\times\mathbf b|,\ \mathbf a\cdot\mathbf b)

    Parameters
    ----------
    a, b : array_like, shape (..., 3)
        Nonzero vectors (need not be unit); they broadcast.

    Returns
    -------
    numpy.ndarray, shape (...)
        In [0, pi] radians.

    Notes
    -----
    ``arccos`` of a dot product loses half the digits of small angles (the silhouette
    fits need 1e-12 rad); the ``atan2`` form does not.

    Examples
    --------
    >>> import relcourse as rc
    >>> float(rc.angular_separation([1, 0, 0], [1, 1e-9, 0]))
    1e-09
    """
    ua, ub = _unit("a", a), _unit("b", b)
    return np.arctan2(_norm(np.cross(ua, ub)), np.einsum("...i,...i->...", ua, ub))


def _basis(direction, up):
    """Camera basis (right, up, forward), right = forward x up, from a direction and up."""
    f = as_vector3("direction", direction)
    u = as_vector3("up", up)
    if not np.any(f != 0):
        raise ValueError("direction: the view direction must be a nonzero 3-vector")
    if not np.any(u != 0):
        raise ValueError("up: must be a nonzero 3-vector")
    f = f / np.max(np.abs(f))   # scale first: no under- or overflow in the norms
    f = f / np.linalg.norm(f)
    us = u / np.max(np.abs(u))
    r = np.cross(f, us)
    nr = np.linalg.norm(r)
    if not nr > 1e-12 * np.linalg.norm(us):
        raise ValueError(
            f"up: must not be zero or parallel to the view direction; got up={u.tolist()} "
            f"for direction={f.tolist()}"
        )
    r = r / nr
    return r, np.cross(r, f), f


class PinholeCamera(_Immutable):
    r"""A pinhole camera at the origin with a flat image plane.

    A point at camera coordinates (right, up, forward) = (X, Y, Z) lands on the image
    plane at

    .. math:: u = \frac{X}{Z\tan(\mathrm{fov}/2)},\qquad v = \frac{Y}{Z\tan(\mathrm{fov}/2)}

    so the edges of the horizontal field of view are at u = +-1 (a square image shows
    |u|, |v| <= 1). Points behind the camera (Z <= 0) give NaN.

    Parameters
    ----------
    direction : array_like, shape (3,)
        View direction (need not be unit).
    up : array_like, shape (3,), optional
        Which way is up in the image; it is orthogonalised against ``direction`` and must
        not be parallel to it.
    fov_deg : float, optional
        Full horizontal field of view in degrees, 0 < fov_deg < 180.

    Attributes
    ----------
    right, up, forward : numpy.ndarray, shape (3,)
        The camera's orthonormal basis, right = forward x up: a viewer looking along
        ``forward`` with ``up`` up has ``right`` on the right (so (right, up, -forward) is
        right-handed, as in OpenGL). Read-only: a camera is an immutable value (use
        :meth:`replace` for a changed copy); equal settings give equal cameras.
    fov_deg : float
    focal_length : float
        ``1 / tan(fov/2)``, in units of the image half-width.

    Notes
    -----
    A pinhole (gnomonic) projection maps every circle on the sky to a conic section of the
    image plane: a circle only when the cone's axis is the view axis, an ellipse elongated
    radially otherwise. A moving sphere's circular silhouette (paper section 2.2, fig. 8)
    therefore looks elliptical near the edge of a wide image. Use
    :func:`angular_projection` to see angles undistorted.

    Examples
    --------
    >>> import relcourse as rc
    >>> cam = rc.PinholeCamera([1, 0, 0], up=[0, 0, 1], fov_deg=90)
    >>> u, v = cam.project([[2.0, -1.0, 0.5], [-1.0, 0, 0]])
    >>> u.tolist(), v.tolist()          # right is -y here; the second point is behind
    ([0.5, nan], [0.25, nan])
    """

    def __init__(self, direction, up=(0.0, 0.0, 1.0), fov_deg=60.0):
        fov = as_real_array("fov_deg", fov_deg)
        if fov.ndim != 0 or not (0 < fov < 180):
            raise ValueError(f"fov_deg: must be a scalar in (0, 180) degrees; got {fov_deg!r}")
        right, up_, forward = _basis(direction, up)
        fov = float(fov)
        self._init(right=frozen(right), up=frozen(up_), forward=frozen(forward), fov_deg=fov,
                   focal_length=float(1.0 / np.tan(np.radians(fov) / 2)))

    def _key(self):
        return (tuple(self.forward.tolist()), tuple(self.up.tolist()), self.fov_deg)

    def _args(self):
        return {"direction": self.forward, "up": self.up, "fov_deg": self.fov_deg}

    def __repr__(self):
        return (
            f"PinholeCamera(direction={self.forward.tolist()}, up={self.up.tolist()}, "
            f"fov_deg={self.fov_deg})"
        )

    def camera_coordinates(self, points):
        """Coordinates (right, up, forward) of ``points``, shape (..., 3)."""
        p = _sky_points("points", points)
        return _apply3(np.stack([self.right, self.up, self.forward]), p)

    def project(self, points):
        """Image-plane coordinates ``(u, v)`` of ``points`` (..., 3); NaN behind the camera.

        See the class docstring for the formula.
        """
        c = self.camera_coordinates(points)
        z = c[..., 2]
        with np.errstate(invalid="ignore", divide="ignore"):
            scale = np.where(z > 0, self.focal_length / z, np.nan)
        return c[..., 0] * scale, c[..., 1] * scale


def angular_projection(points, direction, up=(0.0, 0.0, 1.0)):
    r"""Equidistant ("fisheye") projection about a view axis.

    A point seen at angle :math:`\psi` from the view axis and at azimuth :math:`\chi`
    around it (measured from the image's right towards its up) lands at

    .. math:: (x, y) = \psi\,(\cos\chi, \sin\chi),\qquad
              \psi = \operatorname{atan2}\big(\sqrt{X^2+Y^2},\, Z\big)

    with (X, Y, Z) the camera coordinates of :class:`PinholeCamera`. Distances from the
    image centre are true angles in radians, over the whole sky (up to pi, directly
    behind).

    Parameters
    ----------
    points : array_like, shape (..., 3)
    direction : array_like, shape (3,)
        View axis.
    up : array_like, shape (3,), optional

    Returns
    -------
    x, y : numpy.ndarray, shape (...)
        In radians. A point exactly behind (psi = pi) is put at azimuth 0.

    Notes
    -----
    Aimed at the axis of a circular silhouette (:func:`relcourse.fit_circle_on_sky`), it
    draws the silhouette as a circle of radius equal to the angular radius, at any size,
    where a pinhole image of an off-centre circle is an ellipse.

    Examples
    --------
    >>> import numpy as np, relcourse as rc
    >>> x, y = rc.angular_projection([[1.0, 1.0, 0.0], [0.0, 0.0, 1.0]], [1, 0, 0])
    >>> np.degrees(x), np.degrees(y)
    (array([-45.,  0.]), array([ 0., 90.]))
    """
    r, u, f = _basis(direction, up)
    p = _sky_points("points", points)
    X, Y, Z = np.moveaxis(_apply3(np.stack([r, u, f]), p), -1, 0)
    rho = np.hypot(X, Y)
    psi = np.arctan2(rho, Z)
    with np.errstate(invalid="ignore", divide="ignore"):
        cx = np.where(rho > 0, X / rho, 1.0)
        sy = np.where(rho > 0, Y / rho, 0.0)
    return psi * cx, psi * sy


# ----------------------------------------------------------------------------- colour
def received_wavelength(lambda_source, D):
    r"""Received wavelength :math:`\lambda_r = \lambda_s / D`.

    Parameters
    ----------
    lambda_source : float or array_like
        Emitted wavelength in the source's rest frame (any unit; nm for
        :func:`wavelength_to_srgb`), > 0.
    D : float or array_like
        Doppler factor :math:`f_r/f_s` (:func:`relcourse.doppler_factor`), > 0. NaN (a
        point not yet visible) gives NaN.

    Returns
    -------
    numpy.ndarray

    Notes
    -----
    :math:`\lambda f = c` in both frames, so :math:`\lambda_r/\lambda_s = f_s/f_r = 1/D`:
    the paper's eqs. (doppler8) and (doppler10), with D from the corrected (doppler7)
    (errata 31-32, 35).

    Examples
    --------
    >>> import relcourse as rc
    >>> float(rc.received_wavelength(580.0, 2.0))      # blueshift: 290 nm, ultraviolet
    290.0
    """
    lam = _positive("lambda_source", lambda_source, allow_nan=False)
    d = _positive("D", D)
    return lam / d


def observed_wavelength(motion, xp, t_obs, lambda_source=580.0, method="auto"):
    r"""Wavelength received at ``t_obs`` from body points that all emit ``lambda_source``.

    .. math:: \lambda_r(t_{obs}) = \lambda_s / D(t_{obs})

    Parameters
    ----------
    motion : relcourse.Motion
    xp : array_like, shape (..., 3)
        Proper offsets of the emitting points.
    t_obs : float or array_like
        Observation times (broadcast with ``xp[..., 0]``), e.g. a time axis for the
        paper's doppler fig. 3.
    lambda_source : float, optional
        Rest-frame wavelength; the paper uses 580 nm (yellow).
    method : {"auto", "exact", "solve"}

    Returns
    -------
    numpy.ndarray, shape (...)
        NaN where a point is not yet visible.

    Notes
    -----
    For the north pole of a unit sphere moving along x from the origin this is the
    paper's eq. (doppler10) (erratum 35), with the limits
    :math:`\lambda_s\sqrt{(1\mp\beta)/(1\pm\beta)}` as :math:`t_{obs}\to\mp\infty`.

    Examples
    --------
    >>> import relcourse as rc
    >>> m = rc.Inertial([0.6, 0, 0])
    >>> rc.observed_wavelength(m, [0, 0, 1.0], [-1e9, 0.0, 1e9])   # 290, 580/gamma, 1160 nm
    array([ 290., 464., 1160.])
    """
    lam = _positive("lambda_source", lambda_source, allow_nan=False)
    return lam / doppler_factor(motion, xp, t_obs, method=method)


@functools.cache
def _cmf_table():
    """The shipped CIE 1931 table: (wavelengths (401,), values (401, 3)); read on first use."""
    text = importlib.resources.files("relcourse").joinpath("data", _CMF_FILE).read_text(
        encoding="utf-8"
    )
    rows = [ln for ln in text.splitlines() if ln and not ln.startswith(("#", "wavelength"))]
    data = np.array([[float(x) for x in ln.split(",")] for ln in rows])
    wl, values = data[:, 0], data[:, 1:]
    wl.setflags(write=False)
    values.setflags(write=False)
    return wl, values


def _wavelengths(nm):
    lam = as_real_array("nm", nm)
    bad = np.isinf(lam) | (lam <= 0)
    if bad.any():
        raise RelativityError(
            f"nm: wavelengths must be finite and > 0 (NaN marks a point not yet visible); "
            f"got {float(lam[bad].flat[0])!r}"
        )
    return lam


def cie1931_cmfs(nm):
    r"""The CIE 1931 2-degree colour-matching functions :math:`\bar x, \bar y, \bar z`.

    Linear interpolation of the shipped 1 nm table (380-780 nm); zero outside it.

    Parameters
    ----------
    nm : float or array_like
        Wavelengths in nanometres, > 0 (NaN passes through).

    Returns
    -------
    numpy.ndarray, shape (..., 3)

    Notes
    -----
    The table is colour-science's ``MSDS_CMFS["CIE 1931 2 Degree Standard Observer"]``
    (CIE 015), written by ``tools/make_cie_table.py``; at whole nanometres it is exact, in
    between linear interpolation differs from colour-science's Sprague interpolation by
    about 1e-4 at most.

    Examples
    --------
    >>> from relcourse import optics
    >>> optics.cie1931_cmfs([555.0, 900.0])
    array([[0.5121..., 1. , 0.0057...],
           [0. , 0. , 0. ]])
    """
    lam = _wavelengths(nm)
    wl, values = _cmf_table()
    # linear interpolation on the uniform 1 nm grid, by direct indexing
    inside = (lam >= wl[0]) & (lam <= wl[-1])
    pos = np.where(inside, lam - wl[0], 0.0)
    i = np.minimum(pos.astype(np.intp), wl.size - 2)
    f = (pos - i)[..., None]
    out = values[i] * (1.0 - f) + values[i + 1] * f
    out[~inside] = 0.0
    out[np.isnan(lam)] = np.nan
    return out


def wavelength_to_xyz(nm):
    """CIE XYZ tristimulus values of monochromatic light of unit radiance: an alias of
    :func:`cie1931_cmfs` (so Y is the photopic luminous efficiency, 1 at 555 nm).

    Examples
    --------
    >>> from relcourse import optics
    >>> float(optics.wavelength_to_xyz(555.0)[1])
    1.0
    """
    return cie1931_cmfs(nm)


def xyz_to_linear_srgb(xyz):
    r"""CIE XYZ to linear (not gamma-encoded) sRGB, D65 white, no clipping.

    .. math:: (R, G, B)^T = M\,(X, Y, Z)^T

    with M the matrix of IEC 61966-2-1 (:data:`XYZ_TO_LINEAR_SRGB`). Components come out
    negative for colours outside the sRGB gamut, such as every spectral colour.

    Examples
    --------
    >>> from relcourse import optics
    >>> optics.xyz_to_linear_srgb([0.9505, 1.0, 1.089]).round(3)      # D65 white
    array([1., 1., 1.])
    """
    arr = _sky_points("xyz", xyz)
    return _apply3(XYZ_TO_LINEAR_SRGB, arr)


def srgb_encode(linear):
    r"""The sRGB transfer function (gamma encoding) of IEC 61966-2-1.

    .. math:: C = 12.92\,C_{lin}\ (C_{lin}\le 0.0031308),\qquad
              C = 1.055\,C_{lin}^{1/2.4} - 0.055\ \text{otherwise}

    Parameters
    ----------
    linear : array_like
        Linear components in [0, 1].

    Examples
    --------
    >>> from relcourse import optics
    >>> optics.srgb_encode([0.0, 0.001, 0.5, 1.0])
    array([0. , 0.01292 , 0.735356..., 1. ])
    """
    c = as_real_array("linear", linear)
    with np.errstate(invalid="ignore"):
        return np.where(
            c <= 0.0031308, 12.92 * c, 1.055 * np.power(np.maximum(c, 0.0031308), 1 / 2.4) - 0.055
        )


@functools.cache
def _relative_peak():
    """Largest channel over 380-780 nm after white desaturation (for brightness='relative')."""
    wl = np.linspace(*VISIBLE_NM, 4001)
    return float(np.max(_desaturated(cie1931_cmfs(wl))))


def _desaturated(xyz):
    rgb = xyz_to_linear_srgb(xyz)
    lo = np.minimum(rgb.min(axis=-1, keepdims=True), 0.0)
    return rgb - lo


def wavelength_to_srgb(nm, brightness="full"):
    r"""Display colour (gamma-encoded sRGB in [0, 1]) of monochromatic light.

    1. :math:`(X, Y, Z) = (\bar x, \bar y, \bar z)(\lambda)`, the CIE 1931 2-degree
       colour-matching functions (:func:`cie1931_cmfs`).
    2. Linear sRGB :math:`\mathbf c = M (X, Y, Z)^T` (:func:`xyz_to_linear_srgb`).
    3. Gamut mapping by adding white: spectral colours lie outside the sRGB gamut (a
       component is negative), so :math:`\mathbf c \to \mathbf c - \min(0, \min_k c_k)
       (1, 1, 1)`. Adding D65 white keeps the hue: the dominant wavelength is unchanged.
    4. Normalisation: ``brightness="full"`` divides by the largest component, so every
       visible wavelength is shown at full brightness (hue only); ``"relative"`` divides by
       one constant, the largest component over the whole spectrum, so the brightness
       follows the eye's sensitivity and fades to black at both ends.
    5. Gamma encoding (:func:`srgb_encode`).

    Wavelengths outside 380-780 nm are black (0, 0, 0), as in the paper's Doppler figures.

    Parameters
    ----------
    nm : float or array_like
        Wavelengths in nanometres, > 0. NaN (a point not yet visible) gives NaN.
    brightness : {"full", "relative"}, optional

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        R, G, B in [0, 1].

    Notes
    -----
    The paper colours its spheres by the received wavelength of 580 nm light
    (doppler figs. 2-4); its black areas are wavelengths outside the visible range.

    Examples
    --------
    >>> import relcourse as rc
    >>> rc.wavelength_to_srgb([580.0, 450.0, 900.0]).round(2)     # yellow, blue, black
    array([[1.  , 0.73, 0.  ],
           [0.44, 0.  , 1.  ],
           [0.  , 0.  , 0.  ]])
    """
    if brightness not in _BRIGHTNESS:
        raise ValueError(f"brightness: must be one of {_BRIGHTNESS}; got {brightness!r}")
    lam = _wavelengths(nm)
    lin = _desaturated(cie1931_cmfs(lam))
    if brightness == "full":
        peak = lin.max(axis=-1, keepdims=True)
    else:
        peak = _relative_peak()
    with np.errstate(invalid="ignore", divide="ignore"):
        lin = np.where(peak > 0, lin / peak, 0.0)
    inside = (lam >= VISIBLE_NM[0]) & (lam <= VISIBLE_NM[1])
    out = np.where(inside[..., None], srgb_encode(np.clip(lin, 0.0, 1.0)), 0.0)
    out[np.isnan(lam)] = np.nan
    return out


# ----------------------------------------------------------------------------- aberration
def aberrate(direction, beta, return_doppler=False):
    r"""Transform a photon's direction of travel from a frame S' to the lab S.

    S' moves with velocity :math:`\boldsymbol\beta` relative to S (standard boost,
    :func:`relcourse.lorentz_matrix`). A photon travelling along :math:`\hat{\mathbf n}'`
    in S' travels in S along

    .. math::
        \hat{\mathbf n} = \frac{\hat{\mathbf n}' + \gamma\boldsymbol\beta
              + \frac{\gamma^2}{1+\gamma}\boldsymbol\beta(\boldsymbol\beta\cdot\hat{\mathbf n}')}
              {\gamma(1 + \boldsymbol\beta\cdot\hat{\mathbf n}')},
        \qquad \frac{\omega}{\omega'} = \gamma(1 + \boldsymbol\beta\cdot\hat{\mathbf n}') .

    Use ``-beta`` for the inverse (lab to S').

    Parameters
    ----------
    direction : array_like, shape (..., 3)
        Photon direction(s) in S' (nonzero; normalised here).
    beta : array_like, shape (3,) or (..., 3)
        Velocity of S' relative to S, |beta| < 1; broadcasts with ``direction``.
    return_doppler : bool, optional
        Also return the frequency ratio :math:`\omega/\omega'`, which is the Doppler factor
        D when S' is the source's rest frame.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        Unit direction in S; with ``return_doppler``, a tuple ``(direction, D)``.

    Notes
    -----
    The paper's eqs. (doppler11)-(doppler13): the null wave vector
    :math:`k'^\mu = \omega'(1, \hat{\mathbf r}')` boosted to S. With
    :math:`\hat{\mathbf r}'` the direction from the emitting point to the observer in the
    point's rest frame, :math:`\hat{\mathbf n} = -\mathbf x_{app}/|\mathbf x_{app}|`
    (erratum 36). In the form used here, :math:`\hat{\mathbf n}\propto
    \hat{\mathbf n}'_\perp + \gamma(\hat{\mathbf n}'_\parallel + \boldsymbol\beta)`, and
    :math:`1 + \beta\cos` and :math:`\cos + \beta` are formed without cancellation for
    photons running against the boost at |beta| near 1.

    Examples
    --------
    >>> import numpy as np, relcourse as rc
    >>> n, D = rc.aberrate([0, 1.0, 0], [0.6, 0, 0], return_doppler=True)
    >>> n, float(D)                            # sideways in S' -> forward in S
    (array([0.6, 0.8, 0. ]), 1.25)
    >>> bool(np.allclose(rc.aberrate(n, [-0.6, 0, 0]), [0, 1, 0]))
    True
    """
    u = _unit("direction", direction)
    beta, omb2 = _checked_omb2(beta)
    # |beta| and its direction without underflow: for |beta| below ~1e-154, beta.beta is
    # subnormal and beta / sqrt(beta.beta) was not a unit vector (n wrong by 1e-8)
    bhat, b = _unit_and_norm(beta)
    bhat = np.where((b > 0)[..., None], bhat, [1.0, 0, 0])
    g = 1.0 / np.sqrt(omb2)
    c = np.einsum("...i,...i->...", bhat, u)
    cross = np.cross(bhat, u)
    s2 = np.einsum("...i,...i->...", cross, cross)
    one_minus_b = omb2 / (1.0 + b)
    with np.errstate(invalid="ignore", divide="ignore"):
        one_plus_c = np.where(c < 0, s2 / (1.0 - c), 1.0 + c)
    c_plus_b = np.where(c < 0, one_plus_c - one_minus_b, c + b)
    one_plus_bc = np.where(c < 0, one_minus_b + b * one_plus_c, 1.0 + b * c)
    perp = np.cross(cross, bhat)  # u minus its component along bhat
    n = ((c_plus_b / one_plus_bc)[..., None] * bhat) + perp / (g * one_plus_bc)[..., None]
    n = n / _norm(n)[..., None]
    if return_doppler:
        return n, g * one_plus_bc
    return n


def aberration_cos(cos_theta_s, beta):
    r"""Einstein's aberration formula as the paper writes it, eq. (doppler14).

    .. math:: \cos\theta_r = \frac{\beta - \cos\theta_s}{\beta\cos\theta_s - 1}
              = \frac{\cos\theta_s - \beta}{1 - \beta\cos\theta_s}

    :math:`\theta_s` is the angle, in the source's rest frame, between the velocity
    :math:`\boldsymbol\beta` and the direction from the observer to the source
    (:math:`\cos\theta_s = -\hat{\boldsymbol\beta}\cdot\hat{\mathbf r}'`, with
    :math:`\hat{\mathbf r}'` the photon's direction towards the observer);
    :math:`\theta_r` is the same angle in the lab (:math:`\cos\theta_r =
    \hat{\boldsymbol\beta}\cdot\mathbf x_{app}/|\mathbf x_{app}|`).

    Parameters
    ----------
    cos_theta_s : float or array_like
        In [-1, 1].
    beta : float or array_like
        Speed, -1 < beta < 1 (negative reverses the motion).

    Returns
    -------
    numpy.ndarray
        :math:`\cos\theta_r` in [-1, 1].

    Notes
    -----
    The paper's eq. (doppler14) (erratum 37), with its angle definitions (text before
    it and eq. doppler9). The denominator is formed as
    :math:`(1-\beta) + \beta(1-\cos\theta_s)` to avoid cancellation.

    Examples
    --------
    >>> import relcourse as rc
    >>> float(rc.aberration_cos(0.0, 0.6))         # seen side-on in S' -> behind in S
    -0.6
    >>> float(rc.aberration_cos(0.6, 0.6))
    0.0
    """
    c = as_real_array("cos_theta_s", cos_theta_s)
    if np.isnan(c).any() or np.any(np.abs(c) > 1 + 8 * np.finfo(float).eps):
        raise ValueError("cos_theta_s: must be a cosine in [-1, 1]")
    c = np.clip(c, -1.0, 1.0)  # a dot product of unit vectors may round past +-1
    b = as_real_array("beta", beta)
    if not np.all(np.abs(b) < 1):
        raise RelativityError(f"beta: must satisfy |beta| < 1 (c = 1); got {beta!r}")
    bb, cc = np.abs(b), np.where(b < 0, -c, c)
    den = (1.0 - bb) + bb * (1.0 - cc)  # = 1 - beta cos(theta_s), no cancellation
    return np.clip((c - b) / den, -1.0, 1.0)


# ----------------------------------------------------------------------------- intensity
def searchlight(D, kind="specific", spectral_index=None):
    r"""Relativistic brightening ("searchlight" or "headlight") factor of a surface.

    .. math:: \frac{I_\nu(\nu)}{I'_\nu(\nu')} = D^3,\qquad \frac{I}{I'} = D^4,\qquad
              \frac{I_\nu(\nu)}{I'_\nu(\nu)} = D^{3+\alpha}

    - ``kind="specific"``: specific intensity (radiance per unit frequency), compared at
      Doppler-shifted frequencies :math:`\nu = D\nu'`. It follows from the invariance of
      :math:`I_\nu/\nu^3`.
    - ``kind="bolometric"``: frequency-integrated intensity (radiance),
      :math:`I = \int I_\nu\,d\nu` picks up one more factor D.
    - ``spectral_index=alpha`` (with ``kind="specific"``): at a *fixed* observed frequency,
      for a rest-frame spectrum :math:`I'_\nu\propto\nu^{-\alpha}`.

    These are intensities: the brightness of a patch of surface in a given direction, what
    a pixel records. (The flux of an unresolved blob has other exponents.)

    Parameters
    ----------
    D : float or array_like
        Doppler factor :math:`f_r/f_s` > 0 (:func:`relcourse.doppler_factor`); NaN passes.
    kind : {"specific", "bolometric"}
    spectral_index : float, optional

    Returns
    -------
    numpy.ndarray

    Notes
    -----
    Rybicki & Lightman, *Radiative Processes in Astrophysics* (1979), sec. 4.9, eq. (4.110):
    :math:`I_\nu/\nu^3` is Lorentz invariant. Used for relativistic rendering by Weiskopf,
    Kraus & Ruder, "Searchlight and Doppler effects in the visualization of special
    relativity", ACM Trans. Graph. 18 (1999) 278. The paper (section doppler) shows colour
    only, not brightness. A blackbody of temperature T is seen as a blackbody of
    temperature D T.

    Examples
    --------
    >>> import relcourse as rc
    >>> float(rc.searchlight(2.0)), float(rc.searchlight(2.0, kind="bolometric"))
    (8.0, 16.0)
    >>> float(rc.searchlight(2.0, spectral_index=0.5))
    11.31...
    """
    if kind not in _KINDS:
        raise ValueError(f"kind: must be one of {_KINDS}; got {kind!r}")
    d = _positive("D", D)
    if spectral_index is None:
        return d ** (3.0 if kind == "specific" else 4.0)
    if kind != "specific":
        raise ValueError("spectral_index: only applies to kind='specific'")
    alpha = as_real_array("spectral_index", spectral_index)
    if alpha.ndim != 0 or not np.isfinite(alpha):
        raise ValueError(f"spectral_index: must be a finite scalar; got {spectral_index!r}")
    return d ** (3.0 + float(alpha))


# ----------------------------------------------------------------------------- apparent speed
def apparent_transverse_speed(beta, theta):
    r"""Apparent speed across the sky of a point moving at speed beta.

    .. math:: \beta_\perp = \frac{\beta\sin\theta}{1 - \beta\cos\theta}

    with :math:`\theta` the angle between the velocity and the line of sight from the
    point towards the observer (theta = 0: straight at the observer). It exceeds 1
    ("superluminal motion") for an approaching source near the line of sight.

    Parameters
    ----------
    beta : float or array_like
        Speed in [0, 1).
    theta : float or array_like
        Angle in radians (broadcasts with ``beta``).

    Returns
    -------
    numpy.ndarray

    Notes
    -----
    The component of the engine's apparent velocity
    :math:`\mathbf v/(1 - \hat{\mathbf n}\cdot\mathbf v)` (eq. 25 generalised) perpendicular
    to the line of sight. For a distant source it is the angular speed times the distance.
    The denominator is formed as :math:`(1-\beta) + 2\beta\sin^2(\theta/2)`.

    Examples
    --------
    >>> import numpy as np, relcourse as rc
    >>> float(rc.apparent_transverse_speed(0.6, np.pi / 2))     # side-on: just beta
    0.6
    >>> float(rc.apparent_transverse_speed(0.8, np.arccos(0.8)))   # the maximum, gamma*beta
    1.333...
    """
    b = _speed("beta", beta)
    th = as_real_array("theta", theta)
    if not np.isfinite(th).all():
        raise ValueError("theta: must be finite (radians)")
    return b * np.sin(th) / ((1.0 - b) + 2.0 * b * np.sin(th / 2) ** 2)


def max_apparent_transverse_speed(beta, return_angle=False):
    r"""Largest apparent transverse speed over all viewing angles.

    .. math:: \max_\theta \beta_\perp = \gamma\beta = \frac{\beta}{\sqrt{1-\beta^2}}
              \quad\text{at}\quad \cos\theta = \beta

    Parameters
    ----------
    beta : float or array_like
        Speed in [0, 1).
    return_angle : bool, optional
        Also return the angle :math:`\theta = \arccos\beta` of the maximum.

    Returns
    -------
    numpy.ndarray, or a tuple ``(speed, theta)``

    Notes
    -----
    From :math:`d\beta_\perp/d\theta = \beta(\cos\theta - \beta)/(1-\beta\cos\theta)^2`.
    Superluminal apparent motion (gamma*beta > 1) needs beta > 1/sqrt(2).

    Examples
    --------
    >>> import relcourse as rc
    >>> float(rc.max_apparent_transverse_speed(0.6))
    0.75
    >>> [float(x) for x in rc.max_apparent_transverse_speed(0.8, return_angle=True)]
    [1.333..., 0.6435...]
    """
    b = _speed("beta", beta)
    speed = b / np.sqrt((1.0 - b) * (1.0 + b))
    if return_angle:
        return speed, np.arccos(b)
    return speed
