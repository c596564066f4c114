r"""The image result: what a camera at the observation event records, pixel by pixel.

:func:`render` traces one null ray per pixel (:mod:`relcourse.render.camera_rays`), finds
its first body (:mod:`relcourse.render.intersections`), paints the texture at the proper
hit point (:mod:`relcourse.render.textures`) and turns the rest-frame spectrum into the
received colour (:mod:`relcourse.render.spectra`):

.. math:: t_{em} = t_{obs} - s,\qquad \mathbf x_{em} = \mathbf c + s\,\hat{\mathbf d},
          \qquad D = \frac{\gamma_c(1 + \boldsymbol\beta_c\cdot\hat{\mathbf d})}
          {\gamma(1 + \mathbf v\cdot\hat{\mathbf d})},
          \qquad L_\lambda(\lambda) = D^5 L'_\lambda(\lambda D) .

:math:`\hat{\mathbf d}` is the lab direction towards the source, :math:`\mathbf v` the
emitting point's velocity at :math:`t_{em}`, :math:`\boldsymbol\beta_c` the camera's
velocity. Every pixel field is kept, so the image can be checked against the core
(:func:`relcourse.apparent_position`, :func:`relcourse.doppler_factor`).
"""

__all__ = ["RenderedImage", "Triptych", "render", "triptych"]

import numpy as np

from ..errors import RelativityError, as_vector3, check_finite
from ..optics import srgb_encode, xyz_to_linear_srgb
from .camera_rays import _check_camera, camera_to_lab, check_size, pixel_directions
from .intersections import Body, doppler_at, trace
from .spectra import Reflectance, _fit_to_display, exposure_for

_WORDS = ("geometry", "doppler", "searchlight", "all")


def parse_effects(effects):
    """``(doppler, searchlight)`` flags from "geometry", "doppler", "all" or a tuple of words.

    Examples
    --------
    >>> from relcourse.render.image import parse_effects
    >>> parse_effects("all"), parse_effects(("geometry", "searchlight"))
    ((True, True), (False, True))
    """
    words = (effects,) if isinstance(effects, str) else tuple(effects)
    bad = [w for w in words if w not in _WORDS]
    if bad or not words:
        raise ValueError(f"effects: must be one of {_WORDS} or a tuple of them; got {effects!r}")
    return ("doppler" in words or "all" in words), ("searchlight" in words or "all" in words)


def _effects_name(doppler, searchlight):
    return {(False, False): "geometry", (True, False): "doppler",
            (False, True): "geometry+searchlight", (True, True): "all"}[(doppler, searchlight)]


class RenderedImage:
    """A rendered camera image with every per-pixel quantity (H rows, W columns).

    The arrays are read-only; the per-pixel fields other than ``rgb`` and ``direction``
    are assembled from the hit pixels on first access.

    Attributes
    ----------
    rgb : numpy.ndarray, shape (H, W, 3)
        sRGB (gamma-encoded) colours in [0, 1].
    hit : numpy.ndarray of bool, shape (H, W)
    body, face : numpy.ndarray of int, shape (H, W)
        Index of the body in the list and of its triangle; -1 for background.
    xp : numpy.ndarray, shape (H, W, 3)
        Proper (rest-frame) hit point; NaN where no hit.
    normal : numpy.ndarray, shape (H, W, 3)
        Proper outward unit normal of the hit face.
    t_em : numpy.ndarray, shape (H, W)
        Lab emission time.
    x_em : numpy.ndarray, shape (H, W, 3)
        Lab emission point (the apparent position of ``xp``).
    direction : numpy.ndarray, shape (H, W, 3)
        Unit lab vector from the camera towards where the light comes from (every pixel
        with a ray; NaN only for angular pixels beyond 180 degrees).
    doppler : numpy.ndarray, shape (H, W)
        :math:`D = f_{received}/f_{emitted}` (the camera's motion included); NaN off the bodies.
    intensity : numpy.ndarray, shape (H, W)
        Bolometric brightness relative to the rest frame: :math:`D^4` with the searchlight
        effect, 1 without; NaN off the bodies.
    xyz : numpy.ndarray, shape (H, W, 3)
        Received CIE XYZ before exposure (0 off the bodies).
    linear : numpy.ndarray, shape (H, W, 3)
        Linear sRGB after exposure and the gamut / exposure rule (before encoding).
    camera, t_obs, size, effects, exposure, camera_velocity, camera_position, supersample
        What was rendered; ``effects`` is "geometry", "doppler", "geometry+searchlight"
        or "all".
    """

    def __init__(self, rgb, direction, pixels, fields, lin_bg, **meta):
        d = self.__dict__
        d["rgb"], d["direction"], d["_pixels"], d["_fields"] = rgb, direction, pixels, fields
        d["_lin_bg"] = lin_bg
        d.update(meta)

    def __setattr__(self, name, value):
        raise AttributeError(f"RenderedImage is read-only (cannot set {name!r})")

    def __repr__(self):
        w, h = self.size
        return (f"RenderedImage({w}x{h}, t_obs={self.t_obs:g}, effects={self.effects!r}, "
                f"{len(self._pixels)} hit pixels)")

    def _full(self, key, fill, dtype=float):
        w, h = self.size
        vals = self._fields[key]
        out = np.full((w * h, *vals.shape[1:]), fill, dtype=dtype)
        out[self._pixels] = vals
        out = out.reshape(h, w, *vals.shape[1:])
        out.setflags(write=False)
        self.__dict__[key] = out
        return out

    @property
    def hit(self):
        if "hit" not in self.__dict__:
            w, h = self.size
            out = np.zeros(w * h, dtype=bool)
            out[self._pixels] = True
            out = out.reshape(h, w)
            out.setflags(write=False)
            self.__dict__["hit"] = out
        return self.__dict__["hit"]

    @property
    def body(self):
        got = self.__dict__.get("body")
        return got if got is not None else self._full("body", -1, np.intp)

    @property
    def face(self):
        got = self.__dict__.get("face")
        return got if got is not None else self._full("face", -1, np.intp)

    def __getattr__(self, name):
        # the lazily assembled per-pixel fields
        fills = {"xp": np.nan, "normal": np.nan, "t_em": np.nan, "x_em": np.nan,
                 "doppler": np.nan, "intensity": np.nan, "xyz": 0.0}
        if name in fills:
            return self._full(name, fills[name])
        if name == "linear":
            w, h = self.size
            if "linear_all" in self._fields:
                out = self._fields["linear_all"].reshape(h, w, 3)
                out.setflags(write=False)
            else:
                out = np.tile(self._lin_bg, (w * h, 1))
                out[self._pixels] = self._fields["linear"]
                out = out.reshape(h, w, 3)
                out.setflags(write=False)
            self.__dict__["linear"] = out
            return out
        raise AttributeError(f"'RenderedImage' object has no attribute {name!r}")

    def to_pil(self):
        """The image as a ``PIL.Image.Image`` (8-bit RGB)."""
        from PIL import Image

        return Image.fromarray(np.round(self.rgb * 255).astype(np.uint8), mode="RGB")

    def save(self, path):
        """Write the image (PNG, JPEG, ... by the file name's suffix, via Pillow)."""
        self.to_pil().save(path)

    @property
    def extent(self):
        """``(u_min, u_max, v_min, v_max)`` of the image in image coordinates."""
        w, h = self.size
        return (-1.0, 1.0, -h / w, h / w)


def _as_bodies(bodies):
    if isinstance(bodies, Body):
        return [bodies]
    out = list(bodies)
    if not out or not all(isinstance(b, Body) for b in out):
        raise TypeError("bodies: must be a relcourse.render.Body or a non-empty list of them")
    return out


def _colours(bodies, bi, fi, xp, normal, D, doppler, searchlight):
    """XYZ of every hit (n, 3)."""
    xyz = np.zeros((len(bi), 3))
    for k, b in enumerate(bodies):
        sel = np.flatnonzero(bi == k)
        if not sel.size:
            continue
        rgb = np.asarray(b.texture(xp[sel], normal[sel], fi[sel]), dtype=float).reshape(-1, 3)
        if rgb.shape[0] != sel.size or not np.isfinite(rgb).all():
            raise ValueError(
                f"texture: must return finite (n, 3) colours for n points; body {k} "
                f"returned shape {rgb.shape}")
        rgb = np.clip(rgb, 0.0, 1.0)
        if isinstance(b.emission, Reflectance):
            rgb = rgb * b.emission.shading(normal[sel])[:, None]
        xyz[sel] = b.emission.xyz(rgb, D[sel], doppler=doppler, searchlight=searchlight)
    return xyz


def _trace_grid(bodies, camera, t_obs, size, camera_velocity, camera_position):
    dcam, valid = pixel_directions(camera, size)
    d, k_cam = camera_to_lab(dcam, camera_velocity)
    flat = d.reshape(-1, 3)
    if valid.all():
        idx = np.arange(len(flat))
        hits = trace(bodies, t_obs, flat, camera_position)
    else:
        idx = np.flatnonzero(valid.ravel())
        hits = trace(bodies, t_obs, flat[idx], camera_position)
    return d, k_cam.ravel(), valid, idx, hits


def render(bodies, camera, t_obs, size=(256, 256), effects="all", supersample=1,
           exposure=None, background=(0.0, 0.0, 0.0), camera_velocity=(0.0, 0.0, 0.0),
           camera_position=(0.0, 0.0, 0.0)):
    r"""Render what a camera at the observation event records: an exact ray-traced image.

    Parameters
    ----------
    bodies : Body or list of Body
    camera : relcourse.PinholeCamera or relcourse.render.AngularCamera
        Its direction and up are in the camera's own frame.
    t_obs : float
        Lab time of the observation event.
    size : (int, int)
        ``(width, height)`` in pixels.
    effects : {"geometry", "doppler", "all"} or tuple
        "geometry": light delay and aberration only (the rest-frame colours);
        "doppler": also the colour shift; "all": also the searchlight brightness
        (:math:`D^4`); a tuple combines words, e.g. ``("geometry", "searchlight")``.
    supersample : int
        k >= 1: colours averaged (in linear light) over k x k rays per pixel; the other
        pixel fields are always those of the ray through the pixel centre.
    exposure : float or None
        Multiplier of XYZ before display; None: one exposure for the scene from the
        rest-frame emission (white at rest is shown white), the same for every frame.
    background : RGB triple
        sRGB colour of pixels that see no body.
    camera_velocity : array_like, shape (3,)
        The camera's lab velocity (aberration and Doppler of a flying camera).
    camera_position : array_like, shape (3,)
        Lab position of the camera at ``t_obs`` (default: the observer at the origin).

    Returns
    -------
    RenderedImage

    Notes
    -----
    The first hit along each pixel's ray (the latest emission time over all bodies) is
    found exactly (see :mod:`relcourse.render.intersections`). The colour shift and the
    searchlight are those of :mod:`relcourse.render.spectra`: the image shows the
    received visible-band radiance, whose bolometric value is :math:`D^4` times the rest
    value (``img.intensity``).

    Examples
    --------
    >>> import numpy as np, relcourse as rc
    >>> from relcourse import render as rr, shapes
    >>> cube = rr.Body(shapes.cube(1.0), rc.Inertial([0.9, 0, 0], a=[0, 6, 0]),
    ...                texture=rr.checker(0.25))
    >>> img = rr.render(cube, rr.AngularCamera([0, 1, 0], fov_deg=40), 6.0, size=(32, 24))
    >>> img.rgb.shape, bool(img.hit.any())
    ((24, 32, 3), True)
    >>> h = img.hit
    >>> bool(np.allclose(np.linalg.norm(img.x_em[h], axis=1), 6.0 - img.t_em[h]))  # light cone
    True
    """
    bodies = _as_bodies(bodies)
    cam = _check_camera(camera)
    t_obs = float(check_finite("t_obs", t_obs))
    w, h = check_size(size)
    k = int(supersample)
    if k != supersample or not 1 <= k <= 8:
        raise ValueError(f"supersample: must be an integer in [1, 8]; got {supersample!r}")
    doppler, searchlight = parse_effects(effects)
    bc = as_vector3("camera_velocity", camera_velocity)
    if not float(bc @ bc) < 1:
        raise RelativityError(f"camera_velocity: |beta| must be < 1 (c = 1); got "
                              f"{float(np.linalg.norm(bc)):.15g}")
    cpos = as_vector3("camera_position", camera_position)
    bg = np.asarray(background, dtype=float)
    if bg.shape != (3,) or not np.all((bg >= 0) & (bg <= 1)):
        raise ValueError(f"background: must be an RGB triple in [0, 1]; got {background!r}")
    if exposure is None:
        expo = exposure_for([b.emission for b in bodies])
    else:
        expo = float(exposure)
        if not (np.isfinite(expo) and expo > 0):
            raise ValueError(f"exposure: must be a float > 0 or None; got {exposure!r}")

    def shade(d, k_cam, idx, hits):
        """Per ray with a hit: fields and XYZ."""
        r = idx[hits.idx]
        s = hits.s
        dd = d.reshape(-1, 3)[r]
        x_em = cpos + s[:, None] * dd
        t_em = t_obs - s
        bi, fi, xp = hits.body, hits.face, hits.xp
        normal = np.empty((len(r), 3))
        D = np.empty(len(r))
        for j, b in enumerate(bodies):
            sel = bi == j if len(bodies) > 1 else slice(None)
            normal[sel] = b.face_normals[fi[sel]]
            D[sel] = doppler_at(b, xp[sel], t_em[sel], x_em[sel], dd[sel])
        D *= k_cam[r]
        xyz = _colours(bodies, bi, fi, xp, normal, D, doppler, searchlight)
        return r, x_em, t_em, bi, fi, xp, normal, D, xyz

    d, k_cam, valid, idx, hits = _trace_grid(bodies, cam, t_obs, (w, h), bc, cpos)
    r, x_em, t_em, bi, fi, xp, normal, D, xyz = shade(d, k_cam, idx, hits)
    n = w * h
    bg_lin = np.where(bg <= 0.04045, bg / 12.92, ((bg + 0.055) / 1.055) ** 2.4)
    bg_fit = _fit_to_display(bg_lin[None, :])[0]
    fields = {"body": bi, "face": fi, "xp": xp, "normal": normal, "t_em": t_em,
              "x_em": x_em, "doppler": D, "intensity": D**4 if searchlight else np.ones(len(r)),
              "xyz": xyz}
    if k == 1:
        rgb = np.empty((n, 3))
        rgb[:] = srgb_encode(bg_fit)
        if len(r):
            lin_hit = _fit_to_display(xyz_to_linear_srgb(xyz * expo))
            rgb[r] = srgb_encode(lin_hit)
        else:
            lin_hit = np.zeros((0, 3))
        fields["linear"] = lin_hit
    else:
        d2, kc2, _, idx2, hits2 = _trace_grid(bodies, cam, t_obs, (k * w, k * h), bc, cpos)
        shaded = shade(d2, kc2, idx2, hits2)
        r2, xyz2 = shaded[0], shaded[-1]
        sub = np.tile(bg_lin, (k * k * n, 1))
        if len(r2):
            sub[r2] = xyz_to_linear_srgb(xyz2 * expo)
        lin = _fit_to_display(sub.reshape(h, k, w, k, 3).mean(axis=(1, 3)).reshape(n, 3))
        rgb = np.asarray(srgb_encode(lin))
        fields["linear_all"] = lin
    rgb = rgb.reshape(h, w, 3)
    rgb.setflags(write=False)
    direction = d if valid.all() else np.where(valid[..., None], d, np.nan)
    if direction.flags.writeable:
        direction.setflags(write=False)
    return RenderedImage(
        rgb, direction, r, fields, bg_fit, camera=cam, t_obs=t_obs, size=(w, h),
        effects=_effects_name(doppler, searchlight), exposure=expo, camera_velocity=bc,
        camera_position=cpos, supersample=k)


class Triptych(list):
    """Three :class:`RenderedImage` s of one moment: geometry, Doppler colour, all effects.

    ``to_pil()`` / ``save(path)`` put them side by side (labelled).
    """

    def to_pil(self, gap=6, labels=True):
        """One ``PIL.Image`` with the images side by side on a dark strip."""
        from PIL import Image, ImageDraw

        tiles = [im.to_pil() for im in self]
        w, h = tiles[0].size
        pad = 18 if labels else 0
        out = Image.new("RGB", (len(tiles) * w + (len(tiles) - 1) * gap, h + pad),
                        (24, 24, 28))
        draw = ImageDraw.Draw(out)
        names = {"geometry": "light delay + aberration", "doppler": "+ Doppler colour",
                 "all": "+ searchlight", "geometry+searchlight": "+ searchlight only"}
        for i, (tile, im) in enumerate(zip(tiles, self, strict=True)):
            out.paste(tile, (i * (w + gap), pad))
            if labels:
                draw.text((i * (w + gap) + 4, 3), names[im.effects], fill=(230, 230, 230))
        return out

    def save(self, path, **kw):
        """Write :meth:`to_pil` to ``path``."""
        self.to_pil(**kw).save(path)


def triptych(bodies, camera, t_obs, size=(256, 256), **kwargs):
    """The classic figure of the field in one call: the same moment rendered three times,
    with ``effects`` "geometry", "doppler" and "all" (one exposure for the three).

    Parameters are those of :func:`render` (without ``effects``).

    Returns
    -------
    Triptych
        A list of three :class:`RenderedImage`.

    Examples
    --------
    >>> import relcourse as rc
    >>> from relcourse import render as rr, shapes
    >>> cube = rr.Body(shapes.cube(1.0), rc.Inertial([0.9, 0, 0], a=[0, 6, 0]),
    ...                texture=rr.checker(0.25))
    >>> t = rr.triptych(cube, rr.AngularCamera([0, 1, 0], fov_deg=40), 6.0, size=(16, 12))
    >>> [im.effects for im in t]
    ['geometry', 'doppler', 'all']
    """
    if "effects" in kwargs:
        raise TypeError("triptych: takes no 'effects' (it renders all three)")
    bodies = _as_bodies(bodies)
    if kwargs.get("exposure") is None:
        kwargs["exposure"] = exposure_for([b.emission for b in bodies])
    return Triptych(render(bodies, camera, t_obs, size=size, effects=e, **kwargs)
                    for e in ("geometry", "doppler", "all"))
