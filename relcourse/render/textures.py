r"""Textures: the colour of a body's surface in its rest frame.

A texture is any callable ``texture(xp, normal, face) -> (..., 3)`` that returns linear
sRGB colours in [0, 1] for the proper (rest-frame) hit points ``xp`` (..., 3), the proper
outward unit normals of the hit faces and the face indices. The renderer calls it once per
image with every hit pixel of a body, after the light-cone intersection: the pattern is
painted on the body, so it moves, contracts and rotates with it exactly.

Built-ins: :func:`solid`, :func:`checker` (in proper face coordinates), :func:`latlong`
(a globe's grid for spheres), :func:`face_colours` and :func:`image_texture`
(equirectangular for spheres, or the mesh's own UVs).
"""

__all__ = ["checker", "face_colours", "image_texture", "latlong", "solid"]

import numpy as np

_AXES = {"+x": (0, 1), "-x": (0, -1), "+y": (1, 1), "-y": (1, -1), "+z": (2, 1), "-z": (2, -1)}


def _rgb(name, value):
    c = np.asarray(value, dtype=float)
    if c.shape != (3,) or not np.all((c >= 0) & (c <= 1)):
        raise ValueError(f"{name}: must be an RGB triple with components in [0, 1]; got {value!r}")
    return c


def _vec(name, value):
    v = np.asarray(value, dtype=float)
    if v.shape != (3,) or not np.isfinite(v).all():
        raise ValueError(f"{name}: must be a finite 3-vector; got {value!r}")
    return v


class _Texture:
    """A named texture callable (so that images and reprs can say what was painted)."""

    def __init__(self, name, fn):
        self.name, self._fn = name, fn

    def __call__(self, xp, normal, face):
        return self._fn(np.asarray(xp, dtype=float), np.asarray(normal, dtype=float),
                        np.asarray(face))

    def __repr__(self):
        return self.name


def solid(rgb=(0.8, 0.8, 0.8)):
    """One colour everywhere.

    Examples
    --------
    >>> from relcourse import render as rr
    >>> rr.solid((1, 0, 0))([[0, 0, 0]], [[0, 0, 1]], [0])
    array([[1., 0., 0.]])
    """
    c = _rgb("rgb", rgb)

    def fn(xp, normal, face):
        return np.broadcast_to(c, (*xp.shape[:-1], 3)).copy()

    return _Texture(f"solid({c.tolist()})", fn)


def checker(period=0.25, colours=((0.92, 0.92, 0.92), (0.12, 0.12, 0.16)), offset=(0, 0, 0)):
    r"""A checkerboard in proper face coordinates.

    On a face whose normal is mostly along axis k, the squares are
    :math:`\lfloor a/p\rfloor + \lfloor b/p\rfloor \bmod 2` in the two other coordinates
    (a, b) of the proper hit point (minus ``offset``): square cells of side ``period``
    on every face of a box, aligned with its edges.

    Parameters
    ----------
    period : float
        Side of one square (proper length), > 0.
    colours : two RGB triples
    offset : array_like, shape (3,)
        Shift of the pattern (proper coordinates).

    Examples
    --------
    >>> from relcourse import render as rr
    >>> tex = rr.checker(0.5, colours=((1, 1, 1), (0, 0, 0)))
    >>> tex([[0.1, 0.1, 0.5], [0.6, 0.1, 0.5]], [[0, 0, 1], [0, 0, 1]], [0, 0])[:, 0]
    array([1., 0.])
    """
    p = float(period)
    if not (np.isfinite(p) and p > 0):
        raise ValueError(f"period: must be a length > 0; got {period!r}")
    c0, c1 = (_rgb("colours", c) for c in colours)
    off = _vec("offset", offset)

    def fn(xp, normal, face):
        q = (xp - off) / p
        k = np.argmax(np.abs(normal), axis=-1)
        cell = np.floor(q).astype(np.int64)
        s = cell.sum(axis=-1) - np.take_along_axis(cell, k[..., None], axis=-1)[..., 0]
        odd = (s % 2).astype(bool)
        return np.where(odd[..., None], c1, c0)

    return _Texture(f"checker({p})", fn)


def _sphere_angles(xp, centre, axis, meridian):
    """Latitude in [-pi/2, pi/2] and longitude in (-pi, pi] about ``centre``/``axis``."""
    a = axis / np.linalg.norm(axis)
    m = meridian - (meridian @ a) * a
    if not np.linalg.norm(m) > 1e-12:
        m = np.array([1.0, 0, 0]) if abs(a[0]) < 0.9 else np.array([0, 1.0, 0])
        m = m - (m @ a) * a
    m = m / np.linalg.norm(m)
    e = np.cross(a, m)
    r = xp - centre
    z = np.einsum("...j,j->...", r, a)
    x, y = np.einsum("...j,j->...", r, m), np.einsum("...j,j->...", r, e)
    return np.arctan2(z, np.hypot(x, y)), np.arctan2(y, x)


def latlong(n_lat=9, n_lon=18, colours=((0.10, 0.32, 0.70), (0.93, 0.86, 0.55)),
            centre=(0, 0, 0), axis=(0, 0, 1), meridian=(1, 0, 0), lines=(0.97, 0.97, 0.97),
            line_width=0.06, prime=None):
    r"""A globe's latitude-longitude grid for a sphere (about ``centre``, pole ``axis``).

    Bands of latitude :math:`180°/n_{lat}` and sectors of longitude :math:`360°/n_{lon}`
    alternate between the two ``colours``; the grid lines (parallels and meridians, a
    fraction ``line_width`` of a cell wide) are drawn in ``lines`` (None: no lines); the
    equator and the prime meridian (towards ``meridian``) are drawn twice as wide, the
    prime meridian in the colour ``prime`` if given.

    Examples
    --------
    >>> import numpy as np
    >>> from relcourse import render as rr
    >>> tex = rr.latlong(2, 4, colours=((1, 0, 0), (0, 0, 1)), lines=None)
    >>> tex([[1, 1, 1], [1, -1, 1]], [[0, 0, 1]] * 2, [0, 0])     # two sectors apart
    array([[0., 0., 1.],
           [1., 0., 0.]])
    """
    n_lat, n_lon = int(n_lat), int(n_lon)
    if n_lat < 1 or n_lon < 1:
        raise ValueError(f"n_lat, n_lon: must be >= 1; got {n_lat}, {n_lon}")
    c0, c1 = (_rgb("colours", c) for c in colours)
    cl = None if lines is None else _rgb("lines", lines)
    cp = cl if prime is None else _rgb("prime", prime)
    centre, axis, meridian = (_vec(n, v) for n, v in
                              (("centre", centre), ("axis", axis), ("meridian", meridian)))
    w = float(line_width)

    def fn(xp, normal, face):
        lat, lon = _sphere_angles(xp, centre, axis, meridian)
        a = (lat + np.pi / 2) / np.pi * n_lat
        b = (lon + np.pi) / (2 * np.pi) * n_lon
        odd = ((np.floor(a) + np.floor(b)) % 2).astype(bool)
        out = np.where(odd[..., None], c1, c0)
        if cl is not None or cp is not None:
            fa, fb = a - np.round(a), b - np.round(b)
            near = (np.abs(fa) < w / 2) | (np.abs(fb) < w / 2 * np.maximum(np.cos(lat), 0.2))
            eq = np.abs(lat) * n_lat / np.pi < w
            pm = (np.abs(lon) * n_lon / (2 * np.pi) < w) & (np.cos(lat) > 0.05)
            out = np.where((near | eq)[..., None], cl, out)
            out = np.where(pm[..., None], cp, out)
        return out

    return _Texture(f"latlong({n_lat}, {n_lon})", fn)


def face_colours(colours):
    """A colour per face: an (F, 3) array indexed by face, or by normal direction.

    Parameters
    ----------
    colours : array_like (F, 3) or dict
        Per-triangle colours, or a dict from "+x", "-x", "+y", "-y", "+z", "-z" to RGB
        triples, chosen by the dominant axis of the face normal (a box's six faces);
        missing keys are mid-grey.

    Examples
    --------
    >>> from relcourse import render as rr
    >>> tex = rr.face_colours({"+x": (1, 0, 0), "-z": (0, 0, 1)})
    >>> tex([[0, 0, 0]] * 3, [[1, 0, 0], [0, 0, -1], [0, 1, 0]], [0, 1, 2])
    array([[1. , 0. , 0. ],
           [0. , 0. , 1. ],
           [0.5, 0.5, 0.5]])
    """
    if isinstance(colours, dict):
        bad = set(colours) - set(_AXES)
        if bad:
            raise ValueError(f"colours: keys must be among {sorted(_AXES)}; got {sorted(bad)}")
        table = np.full((3, 2, 3), 0.5)
        for key, c in colours.items():
            k, sign = _AXES[key]
            table[k, int(sign > 0)] = _rgb(f"colours[{key!r}]", c)

        def fn(xp, normal, face):
            k = np.argmax(np.abs(normal), axis=-1)
            s = np.take_along_axis(normal, k[..., None], axis=-1)[..., 0] > 0
            return table[k, s.astype(int)]

        return _Texture("face_colours(by normal)", fn)
    arr = np.asarray(colours, dtype=float)
    if arr.ndim != 2 or arr.shape[1] != 3 or not np.all((arr >= 0) & (arr <= 1)):
        raise ValueError(f"colours: must be an (F, 3) array in [0, 1] or a dict; got shape "
                         f"{arr.shape}")

    def fn_idx(xp, normal, face):
        f = np.asarray(face, dtype=np.intp)
        if f.size and (f.min() < 0 or f.max() >= len(arr)):
            raise ValueError(f"colours: has {len(arr)} rows; the mesh has more faces")
        return arr[f]

    return _Texture(f"face_colours({len(arr)} faces)", fn_idx)


def _srgb_decode(c):
    c = np.asarray(c, dtype=float)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


class ImageTexture(_Texture):
    """An image painted on a body: equirectangular about a centre, or by the mesh's UVs.

    Use :func:`image_texture` to make one.
    """

    def __init__(self, pixels, centre, axis, meridian, name):
        self.pixels = pixels
        self.centre, self.axis, self.meridian = centre, axis, meridian
        self.uv = None     # (V, 2) per-vertex UVs and the mesh, set by for_mesh
        super().__init__(name, self._equirect)

    def _sample(self, u, v):
        h, w = self.pixels.shape[:2]
        x = np.clip((np.mod(u, 1.0) * w).astype(np.intp), 0, w - 1)
        y = np.clip(((1.0 - np.clip(v, 0.0, 1.0)) * h).astype(np.intp), 0, h - 1)
        return self.pixels[y, x]

    def _equirect(self, xp, normal, face):
        lat, lon = _sphere_angles(xp, self.centre, self.axis, self.meridian)
        return self._sample((lon + np.pi) / (2 * np.pi), (lat + np.pi / 2) / np.pi)

    def for_mesh(self, vertices, faces, uv):
        """A copy that reads the image at the mesh's per-vertex UVs (barycentric)."""
        tex = ImageTexture(self.pixels, self.centre, self.axis, self.meridian,
                           self.name + " (mesh UVs)")
        V = np.asarray(vertices, dtype=float)
        F = np.asarray(faces, dtype=np.intp)
        UV = np.asarray(uv, dtype=float)

        def fn(xp, normal, face):
            f = F[np.asarray(face, dtype=np.intp)]
            a, b, c = V[f[..., 0]], V[f[..., 1]], V[f[..., 2]]
            v0, v1, v2 = b - a, c - a, xp - a
            d00 = np.einsum("...i,...i->...", v0, v0)
            d01 = np.einsum("...i,...i->...", v0, v1)
            d11 = np.einsum("...i,...i->...", v1, v1)
            d20 = np.einsum("...i,...i->...", v2, v0)
            d21 = np.einsum("...i,...i->...", v2, v1)
            den = d00 * d11 - d01 * d01
            with np.errstate(invalid="ignore", divide="ignore"):
                wb = (d11 * d20 - d01 * d21) / den
                wc = (d00 * d21 - d01 * d20) / den
            wa = 1.0 - wb - wc
            uvp = (wa[..., None] * UV[f[..., 0]] + wb[..., None] * UV[f[..., 1]]
                   + wc[..., None] * UV[f[..., 2]])
            return tex._sample(uvp[..., 0], uvp[..., 1])

        tex._fn = fn
        return tex


def image_texture(path_or_array, centre=(0, 0, 0), axis=(0, 0, 1), meridian=(1, 0, 0)):
    """An image (file path or array) painted on a body.

    An equirectangular (longitude-latitude) map about ``centre`` with pole ``axis`` and
    longitude 0 towards ``meridian`` (for spheres), unless the body's mesh has UVs
    (a ``trimesh`` mesh with texture coordinates), which :class:`relcourse.render.Body`
    then uses. Image files are sRGB: they are decoded to linear RGB.

    Parameters
    ----------
    path_or_array : str, pathlib.Path or array_like
        A file Pillow can read, or an (h, w, 3) array: floats in [0, 1] (linear RGB) or
        uint8 (sRGB-encoded).

    Examples
    --------
    >>> import numpy as np
    >>> from relcourse import render as rr
    >>> img = np.zeros((2, 4, 3)); img[0] = 1.0          # northern half white
    >>> tex = rr.image_texture(img)
    >>> tex([[0, 0, 1.0], [0, 0, -1.0]], [[0, 0, 1]] * 2, [0, 0])[:, 0]
    array([1., 0.])
    """
    if isinstance(path_or_array, np.ndarray | list | tuple):
        arr = np.asarray(path_or_array)
        name = f"image_texture(array {arr.shape})"
    else:
        from PIL import Image

        with Image.open(path_or_array) as im:
            arr = np.asarray(im.convert("RGB"))
        name = f"image_texture({str(path_or_array)!r})"
    if arr.ndim != 3 or arr.shape[2] < 3 or arr.shape[0] < 1 or arr.shape[1] < 1:
        raise ValueError(f"path_or_array: must be an (h, w, 3) image; got shape {arr.shape}")
    arr = arr[..., :3]
    if arr.dtype == np.uint8:
        pix = _srgb_decode(arr / 255.0)
    else:
        pix = np.asarray(arr, dtype=float)
        if not np.all((pix >= 0) & (pix <= 1)):
            raise ValueError("path_or_array: float images must have values in [0, 1]")
    return ImageTexture(pix, _vec("centre", centre), _vec("axis", axis),
                        _vec("meridian", meridian), name)
