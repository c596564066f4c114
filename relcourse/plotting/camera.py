r"""Camera views: the image a camera at the observer records, ray traced exactly.

:func:`camera_image` renders the body with :func:`relcourse.render.render` (every pixel's
past light ray meets the moving body exactly: light delay, aberration, and optionally the
Doppler colour and the searchlight brightness) and adds, on request, the silhouette of the
apparent body with its fitted circle (:mod:`relcourse.silhouette`): the paper's figs. 8,
8_new and its camera figure, where a moving sphere keeps a circular outline (Penrose) and
a textured body shows the Terrell rotation. :func:`camera_view` draws it with matplotlib
(``imshow`` on an axis in degrees) or plotly (``backend="plotly"``).

The image axis is in degrees: for the angular (equidistant) camera the angle from the view
axis, :math:`(x, y) = \psi(\cos\chi, \sin\chi)`; for the pinhole camera the image-plane
coordinates :math:`(X/Z, Y/Z)` in units of 1/57.3, i.e. degrees near the centre.
"""

__all__ = [
    "COLOURS",
    "TEXTURES",
    "CameraImage",
    "camera_figure",
    "camera_frames",
    "camera_image",
    "camera_layout",
    "camera_panels",
    "camera_traces",
    "camera_view",
    "frame_extent",
    "image_placement",
    "image_source",
    "label_frame",
    "scene_bodies",
    "scene_cameras",
    "write_frames",
]

from dataclasses import dataclass, replace

import numpy as np

from ..errors import as_vector3, check_finite
from ._common import as_body, new_axes, new_figure
from ._style import COLORS, fmt_num, fmt_time, legend_outside

_PROJECTIONS = ("angular", "pinhole")
#: How :func:`camera_view` shows the received light.
COLOURS = ("physical", "false")
_SKY = "#101014"


@dataclass(frozen=True)
class CameraImage:
    """A rendered camera image with its overlays, in the axis units of the figure.

    Attributes
    ----------
    image : relcourse.render.RenderedImage
        The ray-traced image with every per-pixel quantity (``rgb``, ``hit``, ``xp``,
        ``doppler``, ...).
    rgb : numpy.ndarray, shape (H, W, 3)
        ``image.rgb``.
    extent : tuple
        ``(left, right, bottom, top)`` of the image in axis units (degrees), for ``imshow``.
    silhouette : numpy.ndarray, shape (M, 2) or None
        The silhouette as a polyline in axis units (NaN rows separate pieces).
    circle : numpy.ndarray, shape (K, 2) or None
        The fitted circle on the sky, in axis units.
    circle_fit : tuple or None
        ``(axis, angular_radius, max_deviation)`` from :func:`relcourse.fit_circle_on_sky`.
    projection : str
    camera : relcourse.render.AngularCamera or relcourse.PinholeCamera
    direction, up : numpy.ndarray, shape (3,)
        View axis and up hint.
    fov_deg : float
        Horizontal field of view.
    xlabel, ylabel : str
    effects : str
    t_obs : float
    """

    image: object
    rgb: np.ndarray
    extent: tuple
    silhouette: object
    circle: object
    circle_fit: object
    projection: str
    camera: object
    direction: np.ndarray
    up: np.ndarray
    fov_deg: float
    xlabel: str
    ylabel: str
    effects: str
    t_obs: float

    def to_axis(self, directions):
        """Axis coordinates (degrees) of sky directions (..., 3); NaN behind a pinhole."""
        return _to_axis(self.camera, self.projection, directions)


def _up_for(direction, up):
    if up is not None:
        return as_vector3("up", up)
    d = direction / np.linalg.norm(direction)
    return np.array([0.0, 1.0, 0.0]) if abs(d[2]) > 0.99 else np.array([0.0, 0.0, 1.0])


def _to_axis(camera, projection, directions):
    from ..render.camera_rays import image_coordinates

    d = np.asarray(directions, dtype=float)
    u, v = image_coordinates(camera, d)
    k = _half_width(camera.fov_deg, projection == "angular")
    return np.stack([u * k, v * k], axis=-1)


def _half_width(fov_deg, angular):
    """Half the image's width in axis units (degrees): the half field of view of an
    angular camera; for a pinhole, the image plane's half width tan(fov/2) times 180/pi."""
    return fov_deg / 2 if angular else float(np.degrees(np.tan(np.radians(fov_deg) / 2)))


def _sky_circle(axis, radius, n=181):
    """Unit directions at angle ``radius`` around ``axis`` (geometry of a circle on the sky)."""
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    helper = np.array([1.0, 0.0, 0.0]) if abs(a[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(a, helper)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(a, e1)
    ph = np.linspace(0.0, 2 * np.pi, n)
    return (np.cos(radius) * a + np.sin(radius) * (np.cos(ph)[:, None] * e1
                                                   + np.sin(ph)[:, None] * e2))


def _silhouette(am, motion, source, t_obs, method):
    """Silhouette of the apparent body from :mod:`relcourse.silhouette`.

    Returns ``(polyline directions (M, 3) with NaN gaps, fit directions (K, 3))``. A mesh
    named "sphere" gets the exact outline of :func:`relcourse.sphere_silhouette` (centre
    and radius read off its vertices); any other mesh the contour edges of
    :func:`relcourse.mesh_silhouette`.
    """
    from ..silhouette import mesh_silhouette, sphere_silhouette

    if source.name == "sphere":
        v = source.vertices
        centre = 0.5 * (v.min(axis=0) + v.max(axis=0))
        radius = float(np.max(np.linalg.norm(v - centre, axis=1)))
        d = sphere_silhouette(motion, centre, radius, t_obs, n=180, method=method)
        return np.concatenate([d, d[:1]]), d
    out = mesh_silhouette(am)
    e = out.edges
    v = np.asarray(am.vertices, dtype=float)
    dirs = v / np.linalg.norm(v, axis=1, keepdims=True)
    seg = np.full((len(e), 3, 3), np.nan)
    seg[:, 0], seg[:, 1] = dirs[e[:, 0]], dirs[e[:, 1]]
    return seg.reshape(-1, 3), out.directions


def _default_texture(body, texture):
    from .. import render as rr

    if callable(texture):
        return texture
    v = np.asarray(body.vertices, dtype=float)
    centre = 0.5 * (v.min(axis=0) + v.max(axis=0))
    extent = float(np.max(v.max(axis=0) - v.min(axis=0)))
    if texture is None:
        texture = "latlong" if body.name == "sphere" else "checker"
    if texture == "checker":
        return rr.checker(extent / 4.0, offset=centre - extent / 2)
    if texture == "latlong":
        return rr.latlong(9, 18, centre=centre)
    if texture == "solid":
        return rr.solid((0.85, 0.85, 0.85))
    raise ValueError(
        f"texture: must be 'checker', 'latlong', 'solid', a callable or None; got {texture!r}")


def camera_image(mesh, motion, t_obs, *, projection="angular", direction=None, up=None,
                 fov_deg=None, doppler=False, lambda_source=580.0, searchlight=False,
                 silhouette=False, method="auto", texture=None, effects=None, emission=None,
                 size=(256, 256), supersample=1, exposure=None,
                 camera_velocity=(0.0, 0.0, 0.0)):
    r"""The image a camera at the origin records at ``t_obs``, ray traced exactly.

    Each pixel shows what its past light ray meets first on the moving body (see
    :func:`relcourse.render.render`): the texture at the proper hit point, in the
    received colour.

    .. math:: t_{em} = t_{obs} - |\mathbf x_{em}|, \qquad
              L_\lambda(\lambda) = D^5 L'_\lambda(\lambda D)

    Parameters
    ----------
    mesh : relcourse.shapes.Mesh
        A surface mesh (with faces) in the body's rest frame.
    motion : relcourse.Inertial or relcourse.BornRigid
    t_obs : float
    projection : {"angular", "pinhole"}
    direction : array_like, shape (3,), optional
        View axis; default: towards the centroid of the visible apparent vertices (or the
        fitted circle's axis when ``silhouette`` is on).
    up : array_like, shape (3,), optional
        Up hint (default +z, or +y when looking along z).
    fov_deg : float, optional
        Horizontal field of view; default 2.5 times the body's angular extent (<= 150).
    doppler : bool
        Colour shift (``effects`` "doppler") with the body glowing at ``lambda_source``
        (the paper's Doppler figures), unless ``emission`` is given.
    lambda_source : float
        Rest-frame wavelength (nm) of ``doppler=True``.
    searchlight : bool
        Add the searchlight brightness (:math:`D^4`).
    silhouette : bool
        Also compute the silhouette and its fitted circle: for a mesh named ``"sphere"``
        the exact outline of :func:`relcourse.sphere_silhouette`, otherwise the contour
        edges of :func:`relcourse.mesh_silhouette`; the circle is
        :func:`relcourse.fit_circle_on_sky` of the outline.
    method : {"auto", "exact", "solve"}
        For the silhouette and the default view direction.
    texture : callable or {"checker", "latlong", "solid"}, optional
        Default: a latitude-longitude globe for a mesh named "sphere", else a checkerboard.
    effects : {"geometry", "doppler", "all"} or tuple, optional
        Overrides ``doppler`` / ``searchlight``.
    emission : relcourse.render emission, optional
        Default :class:`relcourse.render.Reflectance` (or the 580 nm line with
        ``doppler=True``).
    size : (int, int)
        Image width and height in pixels.
    supersample, exposure, camera_velocity
        As in :func:`relcourse.render.render`.

    Returns
    -------
    CameraImage

    Raises
    ------
    ValueError
        A mesh without faces, or nothing of the body visible yet at ``t_obs``.

    Notes
    -----
    The paper's figs. 8 and 8_new and its camera figure (section 2.2); the circular
    silhouette is erratum 11. The image is exact per pixel (no painter's algorithm).

    Examples
    --------
    >>> import numpy as np, relcourse as rc
    >>> from relcourse import shapes
    >>> from relcourse.plotting import camera_image
    >>> img = camera_image(shapes.sphere(center=(0, 5, 0), n_theta=8, n_phi=16),
    ...                    rc.Inertial([0.8, 0, 0]), 0.0, size=(32, 32))
    >>> img.rgb.shape, bool(img.image.hit.any())
    ((32, 32, 3), True)
    """
    from .. import render as rr
    from ..optics import PinholeCamera, angular_separation, sky_direction
    from ..shapes import Mesh, apparent

    if projection not in _PROJECTIONS:
        raise ValueError(f"projection: must be one of {_PROJECTIONS}; got {projection!r}")
    t = float(check_finite("t_obs", t_obs))
    xp, body = as_body(mesh, "mesh")
    if body is None:
        body = Mesh(xp)
    if not len(getattr(body, "faces", ())):
        raise ValueError("mesh: the camera view ray-traces surfaces; the mesh has no faces")
    am = apparent(body, motion, t, method=method)
    verts = np.asarray(am.vertices, dtype=float)
    ok = np.asarray(am.visible, dtype=bool) & np.isfinite(verts).all(axis=1)
    if not ok.any():
        raise ValueError(
            f"t_obs: no point of the body is visible yet at t_obs = {t:g} s "
            f"(first visible at {float(np.min(motion.first_visible(body.vertices))):g} s)"
        )
    fit = sil_line = None
    if silhouette:
        from ..silhouette import fit_circle_on_sky

        inside = sky_direction(verts[ok]).mean(axis=0)
        sil_line, sil_fit_dirs = _silhouette(am, motion, body, t, method)
        axis, radius, dev = fit_circle_on_sky(sil_fit_dirs, inside=inside)
        fit = (np.asarray(axis, dtype=float), float(radius), float(dev))
    if direction is None:
        direction = fit[0] if fit is not None else sky_direction(verts[ok]).mean(axis=0)
    direction = as_vector3("direction", direction)
    if not np.linalg.norm(direction) > 0:
        raise ValueError("direction: the view direction must be a nonzero 3-vector")
    up = _up_for(direction, up)
    if fov_deg is None:
        ext = float(np.degrees(np.max(angular_separation(verts[ok], direction))))
        fov_deg = float(np.clip(2.5 * ext, 1.0, 150.0))
    if projection == "angular":
        cam = rr.AngularCamera(direction, up=up, fov_deg=fov_deg)
        xlabel, ylabel = "angle right of the view axis (deg)", "angle up (deg)"
    else:
        cam = PinholeCamera(direction, up=up, fov_deg=fov_deg)
        xlabel, ylabel = "image plane right (deg at the centre)", "image plane up (deg)"
    if effects is None:
        effects = ("doppler" if doppler else "geometry",) + (("searchlight",) if searchlight
                                                           else ())
    if emission is None and doppler:
        emission = rr.Monochromatic(float(lambda_source))
    rbody = rr.Body(body, motion, texture=_default_texture(body, texture), emission=emission)
    image = rr.render(rbody, cam, t, size=size, effects=effects, supersample=supersample,
                      exposure=exposure, camera_velocity=camera_velocity,
                      background=tuple(int(_SKY[k:k + 2], 16) / 255 for k in (1, 3, 5)))
    extent = frame_extent(image)                              # the view axis at (0, 0)
    sil_xy = circ_xy = None
    if sil_line is not None:
        sil_xy = np.full((len(sil_line), 2), np.nan)
        fin = np.isfinite(sil_line).all(axis=1)
        sil_xy[fin] = _to_axis(cam, projection, sil_line[fin])
        circ_xy = _to_axis(cam, projection, _sky_circle(fit[0], fit[1]))
    return CameraImage(
        image=image, rgb=image.rgb, extent=tuple(float(e) for e in extent),
        silhouette=sil_xy, circle=circ_xy, circle_fit=fit, projection=projection,
        camera=cam, direction=direction, up=up, fov_deg=float(cam.fov_deg), xlabel=xlabel,
        ylabel=ylabel, effects=image.effects, t_obs=t)


_WHAT = {"geometry": "light delay + aberration", "doppler": "+ Doppler colour",
         "all": "+ Doppler colour + searchlight", "geometry+searchlight": "+ searchlight"}


def _title(img):
    return f"Camera, {fmt_time(img.t_obs)} ({_WHAT[img.effects]})"


def _colour_scale(img, colour, doppler, emission, lambda_source, limits=None):
    """What the image's colours mean: a dict with ``kind`` ("false", "wavelength", "note",
    "none"), the false-colour ``rgb`` (or None: draw ``img.rgb``) and the scale's data."""
    from ..optics import VISIBLE_NM
    from ._colour import doppler_false_rgb

    hit = np.asarray(img.image.hit, dtype=bool)
    d = np.asarray(img.image.doppler, dtype=float)[hit]
    d = d[np.isfinite(d) & (d > 0)]
    if colour == "false":
        rgb_hit, lim = doppler_false_rgb(np.asarray(img.image.doppler, dtype=float)[hit],
                                         limits=limits)
        rgb = np.array(img.rgb, dtype=float, copy=True)
        rgb[hit] = rgb_hit
        return {"kind": "false", "rgb": rgb, "limits": lim,
                "range": (float(d.min()), float(d.max())) if d.size else None}
    if "doppler" not in img.effects and img.effects != "all":
        return {"kind": "none", "rgb": None}
    lam_s = None
    if emission is None and doppler:
        lam_s = float(lambda_source)
    elif emission is not None and hasattr(emission, "wavelength_nm"):
        lam_s = float(emission.wavelength_nm)
    rng = (float(d.min()), float(d.max())) if d.size else None
    if lam_s is None:
        return {"kind": "note", "rgb": None, "range": rng}
    lam = (lam_s / rng[1], lam_s / rng[0]) if rng else None
    dark = bool(lam and (lam[0] < VISIBLE_NM[0] or lam[1] > VISIBLE_NM[1]))
    return {"kind": "wavelength", "rgb": None, "range": rng, "lambda_source": lam_s,
            "wavelengths": lam, "band": VISIBLE_NM, "dark": dark}


#: Colour bar range of received wavelength (nm): the visible band and some UV / IR.
_BAR_NM = (300.0, 860.0)


def _mpl_colorbar(fig, ax, scale):
    """The colour bar (or note) of a camera image: D in false colour, or wavelength (nm)."""
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import LogNorm, Normalize

    from ._colour import doppler_ticks, wavelength_cmap
    from ._style import DOPPLER_CMAP, VISIBLE_NOTE

    if scale["kind"] == "note":
        lo, hi = scale["range"] if scale["range"] else (float("nan"),) * 2
        ax.text(0.5, -0.02, f"colour: the received spectrum, Doppler factor D = "
                f"{fmt_num(lo)} to {fmt_num(hi)}; {VISIBLE_NOTE}", transform=ax.transAxes,
                ha="center", va="top", fontsize="x-small", wrap=True)
        return None
    if scale["kind"] == "false":
        lo, hi = scale["limits"]
        sm = ScalarMappable(norm=LogNorm(vmin=lo, vmax=hi), cmap=DOPPLER_CMAP)
        cb = fig.colorbar(sm, cax=_cax(ax))
        ticks = doppler_ticks(lo, hi)
        cb.set_ticks(ticks, labels=[fmt_num(t) for t in ticks])
        cb.minorticks_off()
        cb.set_label("Doppler factor D (false colour, log scale)\n"
                     "blue: D > 1 (blue-shifted), red: D < 1 (red-shifted)", fontsize="small")
    else:
        lo, hi = _BAR_NM
        sm = ScalarMappable(norm=Normalize(vmin=lo, vmax=hi), cmap=wavelength_cmap(lo, hi))
        cb = fig.colorbar(sm, cax=_cax(ax))
        cb.set_ticks([300, 380, 500, 600, 700, 780, 860])
        cb.set_label(f"received wavelength (nm), source {fmt_num(scale['lambda_source'])} nm"
                     f"\n{VISIBLE_NOTE}", fontsize="small")
        if scale["wavelengths"] is not None:
            w0, w1 = scale["wavelengths"]
            # the range of wavelengths this image receives, as a bracket left of the bar
            a, b = float(np.clip(w0, lo, hi)), float(np.clip(w1, lo, hi))
            if b - a < 8.0:                # a narrow (or off-scale) range: still visible
                a, b = (a, a + 8.0) if a < hi - 8.0 else (b - 8.0, b)
            cb.ax.plot([-0.35, -0.35], [a, b], color="black", lw=3, clip_on=False,
                       solid_capstyle="butt")
            cb.ax.plot([-0.35, -0.1, None, -0.35, -0.1], [a, a, None, b, b], color="black",
                       lw=1, clip_on=False)
            cb.ax.set_title(f"in this image:\n{fmt_num(w0)}-{fmt_num(w1)} nm",
                            fontsize="x-small")
    return cb


def _cax(ax):
    """Axes for a colour bar right of ``ax``'s data box (as tall as the image)."""
    return ax.inset_axes([1.1, 0.0, 0.05, 1.0])


def _plotly_colorbar(scale):
    """An invisible plotly trace carrying the colour bar of a camera image."""
    import plotly.graph_objects as go

    from ._colour import doppler_plotly_colorscale, doppler_ticks, wavelength_colorscale
    from ._style import VISIBLE_NOTE

    if scale["kind"] == "false":
        lo, hi = scale["limits"]
        ticks = doppler_ticks(lo, hi)
        marker = {"color": [0.0], "cmin": float(np.log10(lo)), "cmax": float(np.log10(hi)),
                  "colorscale": doppler_plotly_colorscale(),
                  "colorbar": {"title": {"text": "Doppler factor D<br>(false colour, log)"},
                               "tickvals": np.log10(ticks).tolist(),
                               "ticktext": [fmt_num(t) for t in ticks]}}
        name = "Doppler factor scale"
    elif scale["kind"] == "wavelength":
        lo, hi = _BAR_NM
        marker = {"color": [lo], "cmin": lo, "cmax": hi,
                  "colorscale": wavelength_colorscale(lo, hi),
                  "colorbar": {"title": {"text": "received<br>wavelength (nm)"},
                               "tickvals": [300, 380, 500, 600, 700, 780, 860]}}
        name = "wavelength scale"
    else:
        lo, hi = scale["range"] if scale["range"] else (float("nan"),) * 2
        return go.Scatter3d(x=[None], y=[None], z=[None], mode="markers", showlegend=True,
                            name=f"D = {fmt_num(lo)} to {fmt_num(hi)}; {VISIBLE_NOTE}",
                            marker={"size": 0.1})
    marker.update(size=0.1, showscale=True)
    return go.Scatter3d(x=[None], y=[None], z=[None], mode="markers", name=name,
                        showlegend=False, hoverinfo="skip", marker=marker,
                        meta={"note": VISIBLE_NOTE})


def camera_view(mesh, motion, t_obs, *, projection="angular", direction=None, up=None,
                fov_deg=None, doppler=False, lambda_source=580.0, searchlight=False,
                silhouette=False, backend="matplotlib", method="auto", ax=None, fig=None,
                title=None, texture=None, effects=None, emission=None, size=(256, 256),
                supersample=1, exposure=None, camera_velocity=(0.0, 0.0, 0.0),
                colour="physical", colorbar=None, doppler_range=None):
    r"""Draw the observer's camera image (see :func:`camera_image` for the parameters).

    .. math:: \text{pixel} \mapsto \text{its past light ray} \mapsto \text{first body point}
              \mapsto D^5 L'_\lambda(\lambda D)

    Parameters
    ----------
    mesh, motion, t_obs, projection, direction, up, fov_deg, doppler, lambda_source, \
searchlight, silhouette, method, texture, effects, emission, size, supersample, exposure, \
camera_velocity
        As in :func:`camera_image`.
    backend : {"matplotlib", "plotly"}
    ax : matplotlib.axes.Axes, optional
        (matplotlib backend)
    fig : plotly.graph_objects.Figure, optional
        (plotly backend)
    title : str, optional
    colour : {"physical", "false"}
        How the image shows the received light. ``"physical"``: the colours the eye would
        see (with Doppler colour on, a body can go dark: its light has left the visible
        band, 380-780 nm; the colour bar says so). ``"false"``: the Doppler factor
        :math:`D` of every pixel on a diverging colour map, logarithmic in :math:`D` and
        centred on :math:`D = 1` (blue: blue-shifted, :math:`D > 1`; red: red-shifted),
        with its colour bar; readable whatever the shift.
    colorbar : bool, optional
        Draw the colour bar. Default: on for ``colour="false"`` and for Doppler-coloured
        physical images (a bar of received wavelength in nm, the image's range marked,
        when the body emits one wavelength ``lambda_source``; otherwise a note with the
        range of :math:`D`).
    doppler_range : (float, float), optional
        ``colour="false"``: the colour scale's range of D (default: symmetric about 1 on
        a log scale, covering the image); an animation passes one range for every frame.

    Returns
    -------
    matplotlib.figure.Figure or plotly.graph_objects.Figure

    Notes
    -----
    The paper's figs. 8, 8_new and its camera figure, ray traced. The received wavelength
    of a monochromatic source is :math:`\lambda_s / D`; the visible band is
    :data:`relcourse.optics.VISIBLE_NM`.

    Examples
    --------
    >>> import relcourse as rc, relcourse.plotting as rcp
    >>> from relcourse import shapes
    >>> s = shapes.sphere(center=(0, 5, 0), n_theta=8, n_phi=16)
    >>> f = rcp.camera_view(s, rc.Inertial([0.8, 0, 0]), 0.0, size=(32, 32))
    >>> len(f.axes[0].images)                       # one ray-traced image
    1
    >>> f = rcp.camera_view(s, rc.Inertial([0.8, 0, 0]), 0.0, size=(32, 32), colour="false")
    >>> f.axes[0].child_axes[0].get_ylabel().splitlines()[0]     # the colour bar of D
    'Doppler factor D (false colour, log scale)'
    """
    if backend not in ("matplotlib", "plotly"):
        raise ValueError(f"backend: must be 'matplotlib' or 'plotly'; got {backend!r}")
    if colour not in COLOURS:
        raise ValueError(f"colour: must be one of {COLOURS}; got {colour!r}")
    img = camera_image(mesh, motion, t_obs, projection=projection, direction=direction, up=up,
                       fov_deg=fov_deg, doppler=doppler, lambda_source=lambda_source,
                       searchlight=searchlight, silhouette=silhouette, method=method,
                       texture=texture, effects=effects, emission=emission, size=size,
                       supersample=supersample, exposure=exposure,
                       camera_velocity=camera_velocity)
    if title is None:
        title = _title(img) if colour == "physical" else _title(img).replace(
            _WHAT[img.effects], "false colour: Doppler factor D")
    scale = _colour_scale(img, colour, doppler, emission, lambda_source, doppler_range)
    if colorbar is None:
        colorbar = scale["kind"] != "none"
    shown = img if scale["rgb"] is None else replace(img, rgb=scale["rgb"])
    if backend == "plotly":
        fig = new_figure(fig)
        fig.add_traces(camera_traces(shown))
        fig.update_layout(camera_layout(shown, title))
        if colorbar and scale["kind"] != "none":
            fig.add_trace(_plotly_colorbar(scale))
        return fig
    f, ax = new_axes(ax, figsize=(6.0, 6.0 * img.rgb.shape[0] / img.rgb.shape[1] + 0.4))
    ax.set_facecolor(_SKY)
    ax.imshow(shown.rgb, extent=img.extent, origin="upper", interpolation="antialiased")
    if colorbar and scale["kind"] != "none":
        _mpl_colorbar(f, ax, scale)
    if scale["kind"] == "wavelength" and scale["dark"]:
        # some of the body's light left the visible band: outline where the body is
        ax.contour(np.asarray(img.image.hit, dtype=float), levels=[0.5], extent=img.extent,
                   origin="upper", colors="#9a9a9a", linewidths=0.9, linestyles="--")
    if img.silhouette is not None:
        s = img.silhouette
        ax.plot(s[:, 0], s[:, 1], "-", color=COLORS["silhouette"], lw=1.5, label="silhouette")
        c = img.circle
        ax.plot(c[:, 0], c[:, 1], "--", color=COLORS["circle"], lw=1.2,
                label=f"fitted circle, radius {np.degrees(img.circle_fit[1]):.3g} deg")
        legend_outside(ax, "below")
    ax.plot([0], [0], "+", color="white", ms=10)    # the view axis
    x0, x1, y0, y1 = img.extent
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    # panels of a shared grid (relcourse.plotting.panel_grid) label only the outer axes
    if ax.xaxis.get_tick_params().get("labelbottom", True):
        ax.set_xlabel(img.xlabel)
    if ax.yaxis.get_tick_params().get("labelleft", True):
        ax.set_ylabel(img.ylabel)
    ax.set_title(title, fontsize="medium")
    return f


def image_source(rgb):
    """A ``data:image/png;base64,...`` URI of an (H, W, 3) sRGB image in [0, 1], stored
    bottom row first, as :func:`camera_traces` places it (PNG, fast compression)."""
    import base64
    import io

    from PIL import Image

    a = np.asarray(rgb)
    if a.dtype != np.uint8:
        a = np.round(np.clip(a, 0.0, 1.0) * 255).astype(np.uint8)
    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(a[::-1]), mode="RGB").save(buf, format="PNG",
                                                                    compress_level=1)
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")


def image_placement(img):
    """``(x0, dx, y0, dy)`` of a plotly ``Image`` trace that puts the picture of a
    :class:`CameraImage` on its extent (pixel centres; the bottom row at ``y0``)."""
    h, w = img.rgb.shape[:2]
    x0, x1, y0, y1 = img.extent
    dx, dy = (x1 - x0) / w, (y1 - y0) / h
    return x0 + dx / 2, dx, y0 + dy / 2, dy


def _lines(arr):
    a = np.zeros((0, 2)) if arr is None else np.asarray(arr, dtype=float)
    return a[:, 0], a[:, 1]


def camera_traces(img):
    """Plotly traces of a :class:`CameraImage`, always these four, in this order.

    "image": the ray-traced picture, a ``go.Image`` whose ``source`` is a PNG (a few kB
    per update, where the same pixels as numbers would be a JSON array of ~1 MB at
    256 x 256); "silhouette" and "fitted circle" as lines over it (empty when not
    computed); "view axis", a cross at (0, 0).

    Examples
    --------
    >>> import relcourse as rc
    >>> from relcourse import shapes
    >>> from relcourse.plotting.camera import camera_image, camera_traces
    >>> img = camera_image(shapes.cube(center=(0, 4, 0)), rc.Inertial([0.5, 0, 0]), 0.0,
    ...                    size=(16, 16))
    >>> [t.name for t in camera_traces(img)]
    ['image', 'silhouette', 'fitted circle', 'view axis']
    """
    import plotly.graph_objects as go

    x0, dx, y0, dy = image_placement(img)
    sx, sy = _lines(img.silhouette)
    cx, cy = _lines(img.circle)
    return [
        go.Image(source=image_source(img.rgb), x0=x0, dx=dx, y0=y0, dy=dy, name="image",
                 hoverinfo="skip", zsmooth="fast"),     # drawn smoothly when enlarged
        go.Scatter(x=sx, y=sy, mode="lines", name="silhouette", hoverinfo="skip",
                   line={"color": COLORS["silhouette"], "width": 2}),
        go.Scatter(x=cx, y=cy, mode="lines", name="fitted circle", hoverinfo="skip",
                   line={"color": COLORS["circle"], "width": 2, "dash": "dash"}),
        go.Scatter(x=[0.0], y=[0.0], mode="markers", name="view axis", hoverinfo="skip",
                   showlegend=False,
                   marker={"symbol": "cross-thin", "size": 12, "line": {"color": "white",
                                                                        "width": 1.5}}),
    ]


def camera_layout(img, title):
    """Layout for :func:`camera_traces`: a 2D view of the image's extent, equal scales,
    axes in degrees.

    Examples
    --------
    >>> import relcourse as rc
    >>> from relcourse import shapes
    >>> from relcourse.plotting.camera import camera_image, camera_layout
    >>> img = camera_image(shapes.cube(center=(0, 4, 0)), rc.Inertial([0.5, 0, 0]), 0.0,
    ...                    size=(16, 16))
    >>> lay = camera_layout(img, "t")
    >>> lay["xaxis"]["range"] == list(img.extent[:2]), lay["yaxis"]["scaleanchor"]
    (True, 'x')
    """
    x0, x1, y0, y1 = img.extent
    return {
        "title": {"text": title},
        "xaxis": {"range": [x0, x1], "title": {"text": img.xlabel}, "autorange": False,
                  "showgrid": False, "zeroline": False, "constrain": "domain"},
        "yaxis": {"range": [y0, y1], "title": {"text": img.ylabel}, "autorange": False,
                  "showgrid": False, "zeroline": False, "scaleanchor": "x", "scaleratio": 1,
                  "constrain": "domain"},
        "plot_bgcolor": _SKY,
        "margin": {"l": 60, "r": 10, "t": 50, "b": 50},
        "legend": {"orientation": "h", "y": -0.15},
    }


# ------------------------------------------------------------ scenes: frames and films
#: The textures ``texture=`` names (sized to each body: see :func:`camera_image`).
TEXTURES = ("checker", "latlong", "solid")


def _description_to(kind_map, spec, what):
    kw = {k: v for k, v in spec.items() if k != "kind"}
    try:
        return kind_map[spec["kind"]](**kw)
    except TypeError as err:
        raise ValueError(f"{what}: {err}") from None


def _scene_emission(scene):
    from .. import render as rr

    spec = scene.extra.get("emission")
    if spec is not None:
        kinds = {"reflectance": rr.Reflectance, "blackbody": rr.Blackbody,
                 "monochromatic": rr.Monochromatic}
        return _description_to(kinds, spec, f"scene {scene.name!r}: extra['emission']")
    if scene.view == "doppler" and "wavelength_nm" in scene.extra:
        return rr.Monochromatic(float(scene.extra["wavelength_nm"]))
    return rr.Reflectance()


def scene_bodies(scene, texture=None):
    """The :class:`relcourse.render.Body` list of a scene: every body the camera sees.

    Parameters
    ----------
    scene : relcourse.scenes.Scene
    texture : {"checker", "latlong", "solid"}, callable or None
        None: each body's own texture description (``extra["texture"]`` of the scene,
        or the body's), else the default of :func:`camera_image`; a name or a callable
        paints every body with it.

    Returns
    -------
    list of relcourse.render.Body

    Raises
    ------
    ValueError
        A body without surfaces (points and lines have no camera image) or a motion the
        renderer does not draw (only inertial and Born-rigid bodies).
    RelativityError
        A Born-rigid body reaching beyond its pivot.

    Examples
    --------
    >>> from relcourse import scenes
    >>> from relcourse.plotting.camera import scene_bodies
    >>> [b.name for b in scene_bodies(scenes.get("terrell_cube"))]
    ['terrell_cube']
    """
    from .. import render as rr

    if texture is not None and not callable(texture) and texture not in TEXTURES:
        raise ValueError(f"texture: must be one of {TEXTURES}, a callable or None; "
                         f"got {texture!r}")
    emission = _scene_emission(scene)
    kinds = {"checker": rr.checker, "latlong": rr.latlong, "solid": rr.solid}
    out = []
    for k, sb in enumerate(scene.all_bodies()):
        mesh = sb.mesh()
        if not len(getattr(mesh, "faces", ())):
            raise ValueError(
                f"scene {scene.name!r}: the camera view ray-traces surfaces, and its body "
                f"{mesh.name or k!r} has none (points and lines have no camera image); "
                "try --view shape")
        if texture is None and sb.texture is not None:
            tex = _description_to(kinds, sb.texture, f"scene {scene.name!r}: texture")
        else:
            tex = _default_texture(mesh, texture)
        try:
            out.append(rr.Body(mesh, sb.motion, texture=tex, emission=emission,
                               name=sb.name or None))
        except TypeError:
            raise ValueError(
                f"scene {scene.name!r}: the renderer draws inertial and Born-rigid bodies "
                f"exactly, not {type(sb.motion).__name__}") from None
    return out


def _scene_times(scene, times):
    if times is None:
        return np.asarray(scene.t_obs, dtype=float)
    t = np.atleast_1d(check_finite("times", times)).astype(float).ravel()
    if not t.size:
        raise ValueError("times: need at least one observation time")
    return t


def _aim_track(scene, times):
    """Unit view directions towards the main body's reference point, one per time; times
    at which it is not visible (or at the observer) take the nearest visible one."""
    from ..appearance import apparent_position

    x = np.asarray(apparent_position(scene.motion, np.zeros((len(times), 3)), times),
                   dtype=float).reshape(-1, 3)
    n = np.linalg.norm(x, axis=1)
    ok = np.isfinite(n) & (n > 1e-12)
    if not ok.any():
        raise ValueError(
            f"scene {scene.name!r}: nothing is seen at any of these times (the body is not "
            "visible yet, or surrounds the observer); give times after it comes into view")
    good = np.flatnonzero(ok)
    nearest = good[np.clip(np.searchsorted(good, np.arange(len(times))), 0, len(good) - 1)]
    prev = good[np.clip(np.searchsorted(good, np.arange(len(times))) - 1, 0, len(good) - 1)]
    idx = np.arange(len(times))
    pick = np.where(np.abs(prev - idx) < np.abs(nearest - idx), prev, nearest)
    pick = np.where(ok, idx, pick)
    return x[pick] / n[pick, None]


def scene_cameras(scene, times=None, projection=None, fov_deg=None):
    """The camera of each frame of a scene: ``[(camera, camera_position), ...]``.

    The scene's ``extra`` sets them: ``projection`` ("angular" by default),
    ``camera_direction`` (one per ``scene.t_obs``, used when ``times`` are those, or one
    for every time; otherwise the camera follows the main body's reference point),
    ``camera_up``, ``fov_deg`` (default twice the body's angular diameter, the median
    over the times, at most 150 deg) and ``camera_velocity`` (a camera flying through the
    scene, at ``camera_velocity * t`` at time t).

    Examples
    --------
    >>> from relcourse import scenes
    >>> from relcourse.plotting.camera import scene_cameras
    >>> (cam, pos), = scene_cameras(scenes.get("street_flight"), [10.0])
    >>> cam.fov_deg, pos.tolist()
    (120.0, [9.0, 0.0, 0.0])
    """
    from .. import render as rr
    from ..optics import PinholeCamera

    extra = scene.extra
    t = _scene_times(scene, times)
    projection = projection or extra.get("projection", "angular")
    if projection not in _PROJECTIONS:
        raise ValueError(f"projection: must be one of {_PROJECTIONS}; got {projection!r}")
    vc = as_vector3("camera_velocity", extra.get("camera_velocity", (0.0, 0.0, 0.0)))
    given = extra.get("camera_direction")
    dirs = None
    if given is not None and len(given) == 1:
        dirs = np.repeat(np.asarray(given, dtype=float), len(t), axis=0)
    elif given is not None and len(given) == len(scene.t_obs):
        lookup = {float(s): d for s, d in zip(scene.t_obs, given, strict=True)}
        if all(float(s) in lookup for s in t):
            dirs = np.asarray([lookup[float(s)] for s in t], dtype=float)
    if dirs is None:
        if np.any(vc):
            dirs = np.repeat(vc[None, :] / np.linalg.norm(vc), len(t), axis=0)
        else:
            dirs = _aim_track(scene, t)
    if fov_deg is None:
        fov_deg = extra.get("fov_deg")
    if fov_deg is None:
        from ..appearance import apparent_position

        v = np.asarray(scene.mesh().vertices, dtype=float)
        radius = float(np.max(np.linalg.norm(v, axis=1)))
        x = np.asarray(apparent_position(scene.motion, np.zeros((len(t), 3)), t), dtype=float)
        dist = np.linalg.norm(x.reshape(-1, 3), axis=1)
        dist = dist[np.isfinite(dist)]
        with np.errstate(divide="ignore", invalid="ignore"):
            half = np.where(dist > radius, np.degrees(np.arcsin(radius / dist)), 90.0)
        fov_deg = float(np.clip(4.0 * np.median(half), 1.0, 150.0)) if half.size else 90.0
    up_hint = extra.get("camera_up")
    out = []
    for k, s in enumerate(t):
        d = dirs[k]
        up = _up_for(d, up_hint)
        if abs(float(np.dot(up, d))) > 0.999 * np.linalg.norm(up) * np.linalg.norm(d):
            up = _up_for(d, None)
        cam = (rr.AngularCamera(d, up=up, fov_deg=fov_deg) if projection == "angular"
               else PinholeCamera(d, up=up, fov_deg=fov_deg))
        out.append((cam, vc * float(s)))
    return out


def camera_frames(scene, times=None, *, size=(512, 512), effects=None, texture=None,
                  exposure=None, supersample=1, projection=None, fov_deg=None,
                  background=None):
    r"""The camera images of a scene, one :class:`relcourse.render.RenderedImage` per time
    (a generator: each frame is rendered when it is asked for, so a film of any length
    holds one frame at a time).

    Parameters
    ----------
    scene : relcourse.scenes.Scene or str
        A scene or a preset name: every body of it (:meth:`~relcourse.scenes.Scene.all_bodies`).
    times : array_like, optional
        Observation times (default the scene's ``t_obs``).
    size : (int, int)
        ``(width, height)`` in pixels.
    effects : {"geometry", "doppler", "all"} or tuple, optional
        Default: the scene's ``extra["effects"]``, else "all".
    texture : {"checker", "latlong", "solid"}, callable or None
        See :func:`scene_bodies`.
    exposure : float, optional
        One exposure for every frame; default :func:`relcourse.render.spectra.exposure_for`
        of the scene's emission (the rest-frame white is shown white), so a film does
        not flicker.
    supersample : int
        As in :func:`relcourse.render.render`.
    projection, fov_deg : optional
        Override the scene's camera (:func:`scene_cameras`).
    background : RGB triple, optional
        sRGB colour of the sky (default a dark grey).

    Yields
    ------
    relcourse.render.RenderedImage
        ``.to_pil()`` gives the picture.

    Raises
    ------
    ValueError
        The scene cannot be photographed (see :func:`scene_bodies`), bad parameters.

    Notes
    -----
    Each pixel is exact: its past light ray from the camera event meets the bodies as
    :func:`relcourse.render.render` finds it,
    :math:`t_{em} = t_{obs} - |\mathbf x_{em} - \mathbf x_{cam}|`.

    Examples
    --------
    >>> from relcourse.plotting import camera_frames
    >>> frames = camera_frames("terrell_cube", [0.0, 1.0], size=(48, 32))
    >>> [im.size for im in frames]
    [(48, 32), (48, 32)]
    """
    from .. import render as rr

    if isinstance(scene, str):
        from .. import scenes

        scene = scenes.get(scene)
    bodies = scene_bodies(scene, texture)
    if effects is None:
        effects = scene.extra.get("effects", "all")
    rr.image.parse_effects(effects)                      # a bad value fails here, once
    rr.camera_rays.check_size(size)
    if exposure is None:
        exposure = rr.spectra.exposure_for([b.emission for b in bodies])
    if background is None:
        background = tuple(int(_SKY[k:k + 2], 16) / 255 for k in (1, 3, 5))
    vc = as_vector3("camera_velocity", scene.extra.get("camera_velocity", (0.0, 0.0, 0.0)))
    t = _scene_times(scene, times)
    cams = scene_cameras(scene, t, projection=projection, fov_deg=fov_deg)
    return _frames(bodies, cams, t, dict(size=size, effects=effects, exposure=exposure,
                                         supersample=supersample, background=background,
                                         camera_velocity=vc))


def _frames(bodies, cams, times, kw):
    from .. import render as rr

    for (cam, pos), s in zip(cams, times, strict=True):
        yield rr.render(bodies, cam, float(s), camera_position=pos, **kw)


def frame_extent(image):
    """``(left, right, bottom, top)`` in degrees of a :class:`~relcourse.render.RenderedImage`
    (the axis of :func:`camera_image`: angles for the angular camera, image-plane
    coordinates in units of 1/57.3 for a pinhole)."""
    from .. import render as rr

    cam = image.camera
    w, h = image.size
    half = _half_width(cam.fov_deg, isinstance(cam, rr.AngularCamera))
    return (-half, half, -half * h / w, half * h / w)


def _grid(n, columns):
    """``(cols, rows)`` of a grid of ``n`` images (:func:`camera_figure`,
    :func:`camera_panels`): ``columns`` a row, or all in one row up to 6, else 4."""
    if not n:
        raise ValueError("images: need at least one image")
    cols = int(columns) if columns else (n if n <= 6 else 4)
    return cols, -(-n // cols)


def camera_figure(images, labels=None, columns=None, panel_inches=3.6, dpi=100):
    """A matplotlib ``Figure`` of camera images (one panel each, axes in degrees).

    Parameters
    ----------
    images : sequence of relcourse.render.RenderedImage
    labels : sequence of str, optional
        Panel titles.
    columns : int, optional
        Default: all in one row up to 6, else 4 per row.

    Examples
    --------
    >>> from relcourse.plotting import camera_frames
    >>> from relcourse.plotting.camera import camera_figure
    >>> fig = camera_figure(list(camera_frames("terrell_globe", [0.0], size=(40, 40))))
    >>> len(fig.axes), len(fig.axes[0].images)
    (1, 1)
    """
    from matplotlib.figure import Figure

    from .. import render as rr

    images = list(images)
    n = len(images)
    cols, rows = _grid(n, columns)
    w, h = images[0].size
    fig = Figure(figsize=(panel_inches * cols, (panel_inches * h / w + 0.6) * rows), dpi=dpi,
                 layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False).ravel()
    for k, (ax, im) in enumerate(zip(axes, images, strict=False)):
        ax.set_facecolor(_SKY)
        ax.imshow(im.rgb, extent=frame_extent(im), origin="upper",
                  interpolation="antialiased")
        angular = isinstance(im.camera, rr.AngularCamera)
        ax.set_xlabel("angle right (deg)" if angular else "image plane right (deg)")
        if k % cols == 0:
            ax.set_ylabel("angle up (deg)" if angular else "image plane up (deg)")
        if labels is not None:
            ax.set_title(str(labels[k]), fontsize="medium")
    for ax in axes[n:]:
        ax.set_visible(False)
    return fig


def camera_panels(images, labels=None, columns=None, gap=6):
    """Camera images side by side in one ``PIL.Image`` (a grid), each with its label.

    Parameters
    ----------
    images : sequence of RenderedImage or PIL.Image.Image
    labels : sequence of str, optional
        A caption above each panel.
    columns : int, optional
        Default: all in one row up to 6, else 4 per row.

    Examples
    --------
    >>> from relcourse.plotting import camera_frames
    >>> from relcourse.plotting.camera import camera_panels
    >>> im = camera_panels(list(camera_frames("terrell_cube", size=(40, 30))))
    >>> im.size                                    # five panels in a row, 6 px apart
    (224, 48)
    """
    from PIL import Image, ImageDraw

    tiles = [im if isinstance(im, Image.Image) else im.to_pil() for im in images]
    cols, rows = _grid(len(tiles), columns)
    w, h = tiles[0].size
    pad = 18
    out = Image.new("RGB", (cols * w + (cols - 1) * gap, rows * (h + pad) + (rows - 1) * gap),
                    (24, 24, 28))
    draw = ImageDraw.Draw(out)
    for k, tile in enumerate(tiles):
        x, y = (k % cols) * (w + gap), (k // cols) * (h + pad + gap)
        out.paste(tile, (x, y + pad))
        if labels is not None:
            draw.text((x + 4, y + 3), str(labels[k]), fill=(230, 230, 230))
    return out


def label_frame(image, text):
    """A copy of a ``PIL.Image`` with ``text`` in its top left corner (a frame's time)."""
    from PIL import ImageDraw

    out = image.copy()
    draw = ImageDraw.Draw(out)
    x, y = 6, 4
    box = draw.textbbox((x, y), text)
    draw.rectangle((box[0] - 3, box[1] - 2, box[2] + 3, box[3] + 2), fill=(16, 16, 20))
    draw.text((x, y), text, fill=(235, 235, 235))
    return out


def write_frames(frames, path, fps=12.0):
    """Stream RGB frames (``PIL.Image`` or (H, W, 3) uint8 arrays) into a GIF or an MP4.

    Each frame is written as soon as it arrives and then dropped: the memory used does
    not depend on the number of frames.

    Parameters
    ----------
    frames : iterable
    path : str or pathlib.Path
        ``.gif`` (Pillow) or ``.mp4`` (H.264 via ``imageio-ffmpeg``; odd sizes are cropped
        by one pixel, as yuv420p needs even ones).
    fps : float
        Frames per second (at most 50 for a GIF).

    Returns
    -------
    int
        The number of frames written.

    Examples
    --------
    >>> import tempfile, pathlib, numpy as np
    >>> from relcourse.plotting.camera import write_frames
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "two.gif"
    >>> write_frames((np.full((8, 8, 3), k * 80, np.uint8) for k in range(2)), out, fps=5)
    2
    """

    from .animation import _film_target, _gif_delay, _GifStream

    path, suffix, fps = _film_target(path, fps)
    it = iter(frames)
    n = 0
    if suffix == ".gif":
        delay = _gif_delay(fps)
        with _GifStream(path, delay) as gif:
            for f in it:
                gif.write(np.asarray(f, dtype=np.uint8))
                n += 1
                del f
        return n
    try:
        import imageio_ffmpeg as ffmpeg
    except ImportError:  # pragma: no cover - depends on the environment
        raise RuntimeError("MP4 output needs ffmpeg: pip install imageio-ffmpeg") from None
    writer = None
    try:
        for f in it:
            a = np.asarray(f, dtype=np.uint8)
            if writer is None:
                h, w = a.shape[0] - a.shape[0] % 2, a.shape[1] - a.shape[1] % 2
                writer = ffmpeg.write_frames(str(path), (w, h), fps=fps, codec="libx264",
                                             pix_fmt_out="yuv420p", macro_block_size=1)
                writer.send(None)
            writer.send(np.ascontiguousarray(a[:h, :w]))
            n += 1
            del f, a
    finally:
        if writer is not None:
            writer.close()
    return n
