r"""Camera images of thin bodies (rods, lines, circles, points): where on the sky they appear.

A rod or a line has no surface for the ray tracer (:func:`relcourse.plotting.camera_view`
renders surfaces), but its camera image is still well defined: the camera at the origin
records each point of the body in the direction its light arrives from, the sky direction
of the point's apparent position,

.. math:: \hat{\mathbf d} = \frac{\mathbf x_{app}}{|\mathbf x_{app}|},\qquad
          t_{obs} - t_{em} = |\mathbf x_{app}| ,

so the image of a thin body is the curve of these directions. It drops the distance
:math:`|\mathbf x_{app}|`: the *apparent shape* (:func:`relcourse.plotting.snapshots`, the
points on the past light cone) is three-dimensional, the *image* is not. A rod moving
along the line of sight is therefore seen end-on, as one point (two, in opposite
directions, while the observer is inside it), whatever length its apparent shape has; a
line in a plane through the observer is imaged on one great circle, whether its apparent
shape is a hyperbola or a V.

:func:`line_images` draws these images in the axes of the angular (equidistant,
"fisheye") camera of :func:`relcourse.plotting.camera_view`: the distance from the image
centre is the true angle from the view axis (up to 180 degrees, the whole sky), one fixed
camera for every panel, each point coloured by its Doppler factor :math:`D` (false
colour, logarithmic, as ``camera_view(..., colour="false")``). :func:`line_image_points`
returns the same numbers without drawing.
"""

__all__ = ["LineImage", "line_image_points", "line_images"]

from dataclasses import dataclass

import numpy as np

from ..errors import as_vector3, check_finite
from ._style import fmt_time
from .camera import _up_for

_SKY = "#101014"
#: Neighbouring points farther apart than this on the sky are not joined by a line (the
#: body passes through, or next to, the observer there).
MAX_JOIN_DEG = 12.0


@dataclass(frozen=True)
class LineImage:
    """The camera image of a thin body at one observation time.

    Attributes
    ----------
    t_obs : float
    xy : numpy.ndarray, shape (N, 2)
        Image coordinates of every vertex in degrees, (right, up) of the view axis at the
        angular distance from it (:func:`relcourse.angular_projection`); NaN for a vertex
        that is not visible yet or is at the observer (no direction).
    directions : numpy.ndarray, shape (N, 3)
        Unit sky directions (NaN where ``xy`` is).
    doppler : numpy.ndarray, shape (N,)
        Doppler factor of every vertex (NaN where ``xy`` is).
    segments : numpy.ndarray, shape (S, 2)
        Vertex pairs drawn as lines: the body's edges whose two ends are both imaged and
        less than ``MAX_JOIN_DEG`` apart on the sky.
    """

    t_obs: float
    xy: np.ndarray
    directions: np.ndarray
    doppler: np.ndarray
    segments: np.ndarray


def _edges(mesh):
    e = getattr(mesh, "edges", None)
    if e is not None and len(e):
        return np.asarray(e, dtype=int).reshape(-1, 2)
    return np.zeros((0, 2), dtype=int)


def _check_mesh(mesh):
    from ..shapes import Mesh

    if not isinstance(mesh, Mesh):
        raise ValueError(f"mesh: must be a relcourse.shapes.Mesh (a line_segment, circle, ...); "
                         f"got {type(mesh).__name__}")
    return mesh


def _times(t_obs):
    t = np.atleast_1d(check_finite("t_obs", t_obs)).astype(float).ravel()
    if not t.size:
        raise ValueError("t_obs: need at least one observation time")
    return t


def line_image_points(mesh, motion, t_obs, direction, up=(0.0, 0.0, 1.0), method="auto"):
    r"""Where a camera at the origin records each vertex of a thin body at ``t_obs``.

    .. math:: (x, y) = \psi\,(\cos\chi, \sin\chi), \qquad
              \cos\psi = \hat{\mathbf d}\cdot\hat{\mathbf f}

    with :math:`\hat{\mathbf d}` the sky direction of the vertex's apparent position,
    :math:`\hat{\mathbf f}` the view axis and :math:`\chi` the azimuth from the image's
    right towards its up (:func:`relcourse.angular_projection`).

    Parameters
    ----------
    mesh : relcourse.shapes.Mesh
        The body in its rest frame; its edges (if any) say which points are joined.
    motion : relcourse.Motion
    t_obs : float
    direction : array_like, shape (3,)
        View axis of the camera.
    up : array_like, shape (3,)
        Up hint (not parallel to ``direction``).
    method : {"auto", "exact", "solve"}

    Returns
    -------
    LineImage

    Notes
    -----
    The apparent positions are the paper's eq. (10); the image keeps only their
    directions (the text after eq. doppler13), the Doppler factor is eqs.
    (doppler4)-(doppler8).

    Examples
    --------
    >>> import numpy as np, relcourse as rc
    >>> from relcourse import shapes
    >>> from relcourse.plotting.line_images import line_image_points
    >>> rod = shapes.line_segment([0, 0, 0], [4, 0, 0], n=5)       # fig. 10, approaching
    >>> im = line_image_points(rod, rc.Inertial([0.7, 0, 0]), -10.0, direction=[0, 1, 0])
    >>> np.round(im.xy, 9).tolist()[::2]      # every point 90 deg left: seen end-on
    [[-90.0, 0.0], [-90.0, 0.0], [-90.0, 0.0]]
    """
    from ..optics import angular_projection
    from ..shapes import apparent

    mesh = _check_mesh(mesh)
    t = check_finite("t_obs", t_obs)
    if np.ndim(t) != 0:
        raise ValueError(f"t_obs: must be a scalar; got shape {np.shape(t)}")
    direction = as_vector3("direction", direction)
    up = as_vector3("up", up)
    am = apparent(mesh, motion, float(t), method=method)
    x = np.asarray(am.vertices, dtype=float)
    r = np.linalg.norm(x, axis=1)
    scale = max(1.0, float(np.nanmax(r, initial=0.0)))
    ok = np.asarray(am.visible, dtype=bool) & np.isfinite(r) & (r > 1e-12 * scale)
    d = np.full_like(x, np.nan)
    d[ok] = x[ok] / r[ok, None]
    xy = np.full((len(x), 2), np.nan)
    if ok.any():
        u, v = angular_projection(d[ok], direction, up)
        xy[ok] = np.degrees(np.stack([u, v], axis=-1))
    D = np.where(ok, np.asarray(am.doppler, dtype=float), np.nan)
    e = _edges(mesh)
    if len(e):
        both = ok[e[:, 0]] & ok[e[:, 1]]
        cosang = np.einsum("ij,ij->i", np.nan_to_num(d[e[:, 0]]), np.nan_to_num(d[e[:, 1]]))
        e = e[both & (cosang > np.cos(np.radians(MAX_JOIN_DEG)))]
    return LineImage(t_obs=float(t), xy=xy, directions=d, doppler=D, segments=e)


def _default_camera(mesh, motion, times, up, method):
    """A view axis towards the mean sky direction over every time (or, if the directions
    spread on one great circle, normal to it, the sign chosen to put +x on the image's
    right) and the field of view that holds them."""
    from ..optics import angular_separation
    from ..shapes import apparent

    dirs = []
    for t in times:
        x = np.asarray(apparent(mesh, motion, float(t), method=method).vertices, dtype=float)
        r = np.linalg.norm(x, axis=1)
        ok = np.isfinite(r) & (r > 1e-12 * max(1.0, float(np.nanmax(r, initial=0.0))))
        dirs.append(x[ok] / r[ok, None])
    d = np.concatenate(dirs) if dirs else np.zeros((0, 3))
    if not len(d):
        raise ValueError("t_obs: no point of the body is visible (or away from the observer) "
                         "at any of these times")
    mean = d.mean(axis=0)
    axis = mean / np.linalg.norm(mean) if np.linalg.norm(mean) > 0.3 else None
    ext = float(np.degrees(np.max(angular_separation(d, axis)))) if axis is not None else 180.0
    if ext > 75.0:
        # widely spread: if the directions lie on one great circle (a body in a plane
        # through the observer), look along its normal; the circle is then 90 deg out
        _, sv, vt = np.linalg.svd(d, full_matrices=False)
        if sv[-1] < 0.05 * np.sqrt(len(d)) or axis is None:
            axis = vt[-1]
            if np.cross(axis, _up_for(axis, up))[0] < 0:
                axis = -axis
            ext = float(np.degrees(np.max(angular_separation(d, axis))))
    return axis, float(np.clip(2.2 * ext, 2.0, 360.0))


def line_images(mesh, motion, t_obs, *, direction=None, up=None, fov_deg=None, cols=None,
                title=None, method="auto", doppler_range=None, marker_px=5.0):
    r"""The camera images of a thin body at several times, one matplotlib panel each.

    Every panel uses the same angular camera at the origin (view axis ``direction``,
    field of view ``fov_deg``, axes in degrees from the view axis as in
    :func:`relcourse.plotting.camera_view`); each vertex is a dot at its sky direction,
    coloured by its Doppler factor on one logarithmic scale for all panels, and
    neighbouring vertices are joined. A point at the observer has no direction and is
    left out. The faint circles mark 90 degrees from the view axis and the image's
    rim (180 degrees, directly behind the camera) when they fit.

    Parameters
    ----------
    mesh : relcourse.shapes.Mesh
        A thin body in its rest frame (:func:`relcourse.shapes.line_segment`,
        :func:`relcourse.shapes.circle`, bare points, or any mesh: only its vertices and
        edges are used).
    motion : relcourse.Motion
    t_obs : float or sequence of float
        Observation times, one panel each (at most 12).
    direction : array_like, shape (3,), optional
        View axis; default towards the mean sky direction of the body over all times, or,
        when the directions spread wider than 75 degrees on one great circle (a body in a
        plane through the observer), along the normal of that circle.
    up : array_like, shape (3,), optional
        Up hint; default +z (+y when looking along z).
    fov_deg : float, optional
        Full field of view, 0 < fov_deg <= 360 (360: the whole sky); default 2.2 times
        the largest angle of the body from the view axis.
    cols : int, optional
        Panels per row (at most 2, as in :func:`relcourse.plotting.panel_grid`).
    title : str, optional
        Figure title.
    method : {"auto", "exact", "solve"}
    doppler_range : (float, float), optional
        Limits of the Doppler colour scale (default symmetric about D = 1, covering
        every panel).
    marker_px : float
        Dot size (points).

    Returns
    -------
    matplotlib.figure.Figure
        Not registered with pyplot. ``fig.relcourse_images`` holds the
        :class:`LineImage` of every panel.

    Raises
    ------
    ValueError
        Bad parameters, more than 12 times, or no point of the body visible at any time.

    Examples
    --------
    >>> import relcourse as rc, relcourse.plotting as rcp
    >>> from relcourse import shapes
    >>> rod = shapes.line_segment([0, 0, 0], [4, 0, 0], n=21)
    >>> fig = rcp.line_images(rod, rc.Inertial([0.7, 0, 0]), [-10.0, 10.0],
    ...                       direction=[0, 1, 0], fov_deg=200)
    >>> [round(float(im.xy[0, 0])) for im in fig.relcourse_images]     # left, then right
    [-90, 90]
    """
    from matplotlib.cm import ScalarMappable
    from matplotlib.collections import LineCollection
    from matplotlib.colors import LogNorm
    from matplotlib.figure import Figure

    from ._colour import doppler_false_rgb, doppler_ticks
    from ._style import DOPPLER_CMAP, DPI, PANEL_PX, doppler_norm_limits, grid_shape, style_axes

    mesh = _check_mesh(mesh)
    times = _times(t_obs)
    if len(times) > 12:
        raise ValueError(f"t_obs: at most 12 panels; got {len(times)} times")
    if fov_deg is not None:
        f = float(check_finite("fov_deg", fov_deg))
        if not 0 < f <= 360:
            raise ValueError(f"fov_deg: must be in (0, 360] degrees; got {fov_deg!r}")
    if direction is None:
        direction, auto_fov = _default_camera(mesh, motion, times, up, method)
        fov_deg = auto_fov if fov_deg is None else fov_deg
    direction = as_vector3("direction", direction)
    if not np.linalg.norm(direction) > 0:
        raise ValueError("direction: the view direction must be a nonzero 3-vector")
    up = _up_for(direction, up)
    images = [line_image_points(mesh, motion, t, direction, up, method=method) for t in times]
    if fov_deg is None:
        psi = np.concatenate([np.hypot(im.xy[:, 0], im.xy[:, 1]) for im in images])
        psi = psi[np.isfinite(psi)]
        fov_deg = float(np.clip(2.2 * psi.max(), 2.0, 360.0)) if psi.size else 90.0
    half = float(fov_deg) / 2
    if doppler_range is None:
        doppler_range = doppler_norm_limits(np.concatenate([im.doppler for im in images]))
    lo, hi = (float(v) for v in doppler_range)
    if not (0 < lo < hi):
        raise ValueError(f"doppler_range: must be (lo, hi) with 0 < lo < hi; got "
                         f"{doppler_range!r}")

    n = len(times)
    if cols is not None and int(cols) < 1:
        raise ValueError(f"cols: must be a positive integer; got {cols!r}")
    rows, ncols = grid_shape(n, cols)
    # square panels of the course's book size placed by hand (no layout engine: a strip
    # of six panels draws in a third of the time), one colour bar at the right; two
    # columns fit the book's 900 px
    P, L, G, R, T, HEAD, GAP_Y, B = PANEL_PX["book"], 60, 10, 116, 40 if title else 8, 26, 8, 52
    W = L + ncols * P + (ncols - 1) * G + R
    H = T + rows * (HEAD + P) + (rows - 1) * GAP_Y + B
    fig = Figure(figsize=(W / DPI, H / DPI), dpi=DPI)
    axes = []
    for k in range(n):
        r, c = divmod(k, ncols)
        top = T + r * (HEAD + P + GAP_Y) + HEAD
        share = {"sharex": axes[0], "sharey": axes[0]} if axes else {}
        ax = fig.add_axes(((L + c * (P + G)) / W, 1 - (top + P) / H, P / W, P / H), **share)
        ax.tick_params(labelleft=c == 0, labelbottom=k + ncols >= n)
        axes.append(ax)
    ring = np.linspace(0.0, 2 * np.pi, 361)
    for k, (ax, im) in enumerate(zip(axes, images, strict=True)):
        ax.set_facecolor(_SKY)
        for radius in (90.0, 180.0):
            if radius < half * 1.45:
                ax.plot(radius * np.cos(ring), radius * np.sin(ring), color="#5a5a66",
                        lw=0.8, ls=":" if radius == 90 else "-", zorder=1)
        rgb, _ = doppler_false_rgb(im.doppler, limits=(lo, hi))
        if len(im.segments):
            seg = im.xy[im.segments]
            colours = doppler_false_rgb(np.sqrt(im.doppler[im.segments[:, 0]]
                                                * im.doppler[im.segments[:, 1]]),
                                        limits=(lo, hi))[0]
            ax.add_collection(LineCollection(seg, colors=colours, linewidths=2.0, zorder=2))
        ok = np.isfinite(im.xy).all(axis=1)
        # a light halo under the dots keeps dark colours readable on the dark sky
        ax.scatter(im.xy[ok, 0], im.xy[ok, 1], s=(marker_px + 2.0)**2, c="#c8c8d0",
                   edgecolors="none", zorder=2.5)
        ax.scatter(im.xy[ok, 0], im.xy[ok, 1], s=marker_px**2, c=rgb[ok],
                   edgecolors="none", zorder=3)
        if not ok.any():
            ax.text(0.5, 0.5, "nothing visible yet", transform=ax.transAxes, ha="center",
                    va="center", color="white")
        ax.plot([0], [0], "+", color="white", ms=9, zorder=4)        # the view axis
        ax.set_xlim(-half, half)
        ax.set_ylim(-half, half)
        if half >= 60 and k == 0:          # angles in steps of 45 deg (shared axes)
            ticks = np.arange(-180.0, 181.0, 45.0)
            ticks = ticks[np.abs(ticks) <= half]
            ax.set_xticks(ticks)
            ax.set_yticks(ticks)
        ax.set_title(fmt_time(im.t_obs), fontsize="medium")
        r, c = divmod(k, ncols)
        if r == rows - 1 or k + ncols >= n:
            ax.set_xlabel("angle right of the view axis (deg)")
        if c == 0:
            ax.set_ylabel("angle up (deg)")
        style_axes(ax)
    sm = ScalarMappable(norm=LogNorm(vmin=lo, vmax=hi), cmap=DOPPLER_CMAP)
    span = rows * (HEAD + P) + (rows - 1) * GAP_Y - HEAD
    cax = fig.add_axes(((W - R + 14) / W, 1 - (T + HEAD + 0.925 * span) / H, 18 / W,
                        0.85 * span / H))
    cb = fig.colorbar(sm, cax=cax)
    ticks = doppler_ticks(lo, hi)
    cb.set_ticks(ticks, labels=[f"{t:g}" for t in ticks])
    cb.minorticks_off()
    cb.set_label("Doppler factor D (false colour, log scale)\n"
                 "blue: D > 1 (blue-shifted), red: D < 1 (red-shifted)",
                 fontsize="small")
    if title:
        fig.suptitle(title, y=1 - 10 / H, va="top")
    fig.relcourse_images = images
    fig.relcourse_camera = {"direction": direction / np.linalg.norm(direction), "up": up,
                            "fov_deg": float(fov_deg)}
    return fig

