r"""Bodies: meshes of proper (rest-frame) offsets, and what the observer sees of them.

A :class:`Mesh` holds the vertices of a body as proper offsets ``xp`` (shape (N, 3)) from
the body's reference point, with triangles (``faces``, (F, 3)) and/or polylines
(``edges``, (E, 2)). :func:`apparent` maps every vertex to its apparent position with
one call to :func:`relcourse.emission_event` and keeps the connectivity, as the paper
asks ("evaluate the apparent positions of n points and join them together while
maintaining the original mesh", its section 1.3).

Parametric surfaces (sphere, torus, cone, graph surfaces) keep their parameter grid:
``mesh.grid_shape == (n_u, n_v)`` means the vertices are stored row-major on an
(n_u, n_v) grid, so ``mesh.as_grid()`` has shape (n_u, n_v, 3) (what a plotly
``Surface`` wants), and ``mesh.uv`` holds the parameters (e.g. (theta, phi)) of each
vertex. Closed directions repeat their seam (first and last column coincide).

>>> import numpy as np, relcourse as rc
>>> from relcourse import shapes
>>> s = shapes.sphere(radius=2.0, n_theta=8, n_phi=16)
>>> s.grid_shape, s.n_vertices
((9, 17), 153)
>>> seen = rc.apparent(s, rc.Inertial([0.5, 0, 0]), t_obs=5.0)
>>> seen.faces is s.faces                                # same connectivity
True
>>> bool(np.allclose(seen.vertices,
...                  rc.apparent_position(rc.Inertial([0.5, 0, 0]), s.vertices, 5.0)))
True
"""

__all__ = [
    "ApparentMesh",
    "Mesh",
    "apparent",
    "circle",
    "concatenate",
    "cone",
    "cube",
    "graph_surface",
    "icosahedron",
    "line_segment",
    "sphere",
    "torus",
]

import numpy as np

from . import errors
from .appearance import _check_motion, emission_event
from .errors import (
    MAX_COORDINATE,
    RelativityError,
    as_real_array,
    as_vector3,
    check_count,
    check_finite,
    check_positive,
    check_size,
    frozen,
    returned_real_array,
)

_GOLDEN = (1.0 + np.sqrt(5.0)) / 2.0
#: Caps of the subdivision parameters (about 1e7 triangles each; errors.MAX_POINTS also
#: applies, so lowering it lowers these).
_MAX_CUBE_SUBDIVISIONS = 900
_MAX_ICOSAHEDRON_SUBDIVISIONS = 700


# --------------------------------------------------------------------------- helpers
def _index_array(name, value, width):
    """Integer connectivity of shape (K, width), read-only; None or empty -> (0, width)."""
    if value is None:
        return frozen(np.zeros((0, width), dtype=np.intp))
    if isinstance(value, str | bytes):
        raise ValueError(f"{name}: must be an integer array of shape (K, {width}); got text")
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError) as exc:  # ragged input
        raise ValueError(f"{name}: must be an integer array of shape (K, {width})") from exc
    if arr.size == 0:
        return frozen(np.zeros((0, width), dtype=np.intp))
    if arr.ndim != 2 or arr.shape[1] != width:
        raise ValueError(f"{name}: must have shape (K, {width}); got shape {arr.shape}")
    if arr.dtype.kind == "b" or arr.dtype.kind not in "iuf":
        raise ValueError(f"{name}: must hold integer vertex indices; got dtype {arr.dtype}")
    if arr.dtype.kind == "f":
        if not (np.all(np.isfinite(arr)) and np.all(arr == np.round(arr))):
            raise ValueError(f"{name}: must hold integer vertex indices; got non-integers")
    return frozen(arr.astype(np.intp))


def _check_indices(name, idx, n_vertices):
    if idx.size == 0:
        return
    lo, hi = int(idx.min()), int(idx.max())
    if lo < 0 or hi >= n_vertices:
        bad = lo if lo < 0 else hi
        raise ValueError(
            f"{name}: vertex indices must be in [0, {n_vertices - 1}] (the mesh has "
            f"{n_vertices} vertices); got index {bad}"
        )
    srt = np.sort(idx, axis=1)
    if np.any(srt[:, 1:] == srt[:, :-1]):
        k = int(np.flatnonzero(np.any(srt[:, 1:] == srt[:, :-1], axis=1))[0])
        raise ValueError(f"{name}: row {k} repeats a vertex index: {idx[k].tolist()}")


def _check_count(name, value, minimum, maximum=None):
    return check_count(name, value, minimum, maximum)


#: Largest size or coordinate magnitude a shape constructor accepts for lengths.
MAX_LENGTH = 1e300
#: Smallest length, relative to the largest centre coordinate, that float64 can still
#: resolve into distinct vertices (below it the mesh would collapse).
MIN_RELATIVE_LENGTH = 1e-9


def _check_length(name, value):
    v = check_positive(name, value, error=ValueError, limit=MAX_LENGTH)
    if v < 1e-300:
        raise ValueError(f"{name}: must be >= 1e-300 (the supported range); got {v!r}")
    return v


def _check_sizes(what, n_vertices, n_faces=0, n_edges=0):
    """The sizes a constructor is about to build, against errors.MAX_POINTS."""
    for n, kind in ((n_vertices, "vertices"), (n_faces, "triangles"), (n_edges, "edges")):
        check_size(what, n, what=kind)


def _grid_faces(n_u, n_v):
    """Two triangles per grid cell of a row-major (n_u, n_v) vertex grid."""
    i, j = np.meshgrid(np.arange(n_u - 1), np.arange(n_v - 1), indexing="ij")
    a = (i * n_v + j).ravel()
    b = a + n_v
    c = b + 1
    d = a + 1
    return np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])


def _coincident(vertices, faces):
    """Triangles (or segments) two of whose corners are exactly the same point."""
    p = [vertices[faces[:, k]] for k in range(faces.shape[1])]
    out = (p[0] == p[1]).all(axis=1)
    for k in range(2, len(p)):
        out |= (p[k - 1] == p[k]).all(axis=1) | (p[k] == p[0]).all(axis=1)
    return out


def _drop_degenerate(vertices, faces):
    """Remove triangles that collapse to a line or a point because two corners coincide
    exactly (the fans at a sphere's poles). An exact test, so it works at any size."""
    return faces[~_coincident(vertices, faces)]


def _axis_normalised(vertices):
    """Vertices divided by the extent along each axis: a positive diagonal scaling, so
    every orientation (sign of a determinant) is kept, without under- or overflow."""
    ext = np.max(np.abs(vertices), axis=0)
    return vertices / np.where(ext > 0, ext, 1.0)


def _signed_volume(vertices, faces):
    p = _axis_normalised(vertices)[faces]
    return float(np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2])).sum() / 6.0)


def _orient_outward(vertices, faces):
    """Flip every triangle of a closed surface if its signed volume is negative."""
    if _signed_volume(vertices, faces) < 0:
        return faces[:, ::-1].copy()
    return faces


def _orient_per_face(v, faces):
    """Orient each triangle of a convex body (centred at the origin) outward."""
    p = _axis_normalised(v)[faces]
    normal = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    inward = np.einsum("ij,ij->i", normal, p.sum(axis=1)) < 0
    faces = faces.copy()
    faces[inward] = faces[inward][:, ::-1]
    return faces


def _placed(local, center, what, size):
    """``local + center``, refusing a ``size`` too small to be resolved next to ``center``.

    Adding the centre rounds each vertex by up to eps |center|; below
    MIN_RELATIVE_LENGTH |center| that would distort the shape by more than 2e-7 of its
    size (and eventually merge vertices), so it raises instead.
    """
    cmax = float(np.max(np.abs(center)))
    if size < MIN_RELATIVE_LENGTH * cmax:
        raise ValueError(
            f"{what}: {size:.6g} is too small to be resolved next to center = "
            f"{center.tolist()} in float64 (it must be >= {MIN_RELATIVE_LENGTH:g} * "
            f"|center| = {MIN_RELATIVE_LENGTH * cmax:.3g}); build the body about the origin "
            f"and put the offset into the motion instead"
        )
    v = local + center
    check_finite(f"center and {what} (the vertices)", v, limit=MAX_COORDINATE)
    return v


def _dedupe(points, scale):
    """Merge coincident points: (unique points, inverse index)."""
    key = np.round(points / scale * 1e9).astype(np.int64)
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    order = np.argsort(first)  # keep first-seen order
    rank = np.empty_like(order)
    rank[order] = np.arange(order.size)
    return points[first[order]], rank[inverse.ravel()]


# --------------------------------------------------------------------------- Mesh
class Mesh:
    r"""A body in its rest frame: vertices (proper offsets) with triangles and/or polylines.

    Parameters
    ----------
    vertices : array_like, shape (N, 3)
        Proper (rest-frame) offsets of the body points from its reference point, N >= 1,
        |components| <= 1e300.
    faces : array_like of int, shape (F, 3), optional
        Triangles (indices into ``vertices``).
    edges : array_like of int, shape (E, 2), optional
        Line segments (polylines, wireframes).
    name : str, optional
    grid_shape : (int, int), optional
        ``(n_u, n_v)`` with ``n_u * n_v == N``: the vertices form a row-major grid of a
        parametric surface (see :meth:`as_grid`).
    uv : array_like, shape (N, 2), optional
        Surface parameters of each vertex (e.g. (theta, phi) of a sphere).

    Raises
    ------
    ValueError
        Empty mesh, wrong shapes, values that are not real numbers, indices out of
        range, a triangle or edge that repeats a vertex, a ``grid_shape`` that does not
        match N.
    RelativityError
        (a ValueError) if a vertex is NaN, infinite or beyond 1e300.

    Notes
    -----
    A mesh is an immutable value: its arrays are read-only copies and its attributes
    cannot be reassigned (use :meth:`renamed`, :meth:`with_vertices`, :meth:`translated`
    or :meth:`scaled` for a changed copy). So meshes can share connectivity safely: the
    apparent mesh (:func:`apparent`) and :meth:`with_vertices` reuse the same ``faces``
    and ``edges`` objects. Two meshes are equal when all their data are. Empty
    connectivity is stored as arrays of shape (0, 3) / (0, 2). The paper's section 1.3:
    for shapes without a closed-form parametrisation, "evaluate the apparent positions of
    n points and join them together while maintaining the original mesh".

    Examples
    --------
    >>> from relcourse import shapes
    >>> tri = shapes.Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], faces=[[0, 1, 2]], name="tri")
    >>> tri
    Mesh(name='tri', n_vertices=3, n_faces=1, n_edges=0)
    >>> tri.translated([0, 0, 1]).vertices[:, 2]
    array([1., 1., 1.])
    >>> tri.renamed("triangle").name, tri.name
    ('triangle', 'tri')
    >>> try:
    ...     shapes.Mesh([[0, 0, 0]], faces=[[0, 1, 2]])
    ... except ValueError as err:
    ...     print(err)
    faces: vertex indices must be in [0, 0] (the mesh has 1 vertices); got index 2
    """

    def __init__(self, vertices, faces=None, edges=None, name="", grid_shape=None, uv=None):
        v = as_real_array("vertices", vertices)
        if v.ndim != 2 or v.shape[1:] != (3,):
            raise ValueError(f"vertices: must have shape (N, 3); got shape {v.shape}")
        if v.shape[0] == 0:
            raise ValueError("vertices: empty mesh (N = 0); a mesh needs at least one vertex")
        check_finite("vertices", v, limit=MAX_COORDINATE)
        self._set(
            frozen(np.array(v, dtype=float)),
            _index_array("faces", faces, 3),
            _index_array("edges", edges, 2),
            name,
            grid_shape,
            uv,
            check=True,
        )

    def __setattr__(self, name, value):
        hint = "mesh.renamed(...)" if name == "name" else "mesh.with_vertices(...)"
        raise AttributeError(
            f"{type(self).__name__} is immutable: cannot set {name!r}; make a changed copy "
            f"instead (e.g. {hint})"
        )

    def __delattr__(self, name):
        raise AttributeError(f"{type(self).__name__} is immutable: cannot delete {name!r}")

    def _put(self, **attrs):
        for k, v in attrs.items():
            object.__setattr__(self, k, v)

    def _set(self, vertices, faces, edges, name, grid_shape, uv, check):
        n = vertices.shape[0]
        if check:
            _check_indices("faces", faces, n)
            _check_indices("edges", edges, n)
            if not isinstance(name, str):
                raise ValueError(f"name: must be a str; got {type(name).__name__}")
            if grid_shape is not None:
                try:
                    nu, nv = (check_count("grid_shape", x, 1) for x in grid_shape)
                except TypeError:
                    raise ValueError(
                        f"grid_shape: must be a pair (n_u, n_v); got {grid_shape!r}"
                    ) from None
                if nu * nv != n:
                    raise ValueError(
                        f"grid_shape: n_u * n_v must equal the number of vertices {n}; "
                        f"got {(nu, nv)}"
                    )
                grid_shape = (nu, nv)
            if uv is not None:
                uv = np.array(check_finite("uv", uv), dtype=float)
                if uv.shape != (n, 2):
                    raise ValueError(f"uv: must have shape ({n}, 2); got shape {uv.shape}")
                uv = frozen(uv)
        self._put(vertices=vertices, faces=faces, edges=edges, name=name,
                  grid_shape=grid_shape, uv=uv)

    @classmethod
    def _trusted(cls, vertices, faces, edges, name="", grid_shape=None, uv=None):
        """Build without validation (internal: the inputs come from this module)."""
        def conn(a, width):
            a = np.asarray(a, dtype=np.intp)
            return a if a.shape[1:] == (width,) else a.reshape(-1, width)

        self = cls.__new__(cls)
        self._set(
            frozen(np.asarray(vertices, dtype=float)),
            frozen(conn(faces, 3)),
            frozen(conn(edges, 2)),
            name,
            grid_shape,
            None if uv is None else frozen(np.asarray(uv, dtype=float)),
            check=False,
        )
        return self

    def __repr__(self):
        return (
            f"{type(self).__name__}(name={self.name!r}, n_vertices={self.n_vertices}, "
            f"n_faces={self.n_faces}, n_edges={self.n_edges})"
        )

    def _value(self):
        return (self.name, self.grid_shape, self.vertices, self.faces, self.edges, self.uv)

    def __eq__(self, other):
        if type(other) is not type(self):
            return NotImplemented
        a, b = Mesh._value(self), Mesh._value(other)
        if a[:2] != b[:2]:
            return False
        for x, y in zip(a[2:], b[2:], strict=True):
            if (x is None) != (y is None):
                return False
            if x is not None and not np.array_equal(x, y, equal_nan=x.dtype.kind == "f"):
                return False
        return True

    def __hash__(self):
        parts = [self.name, self.grid_shape]
        for a in Mesh._value(self)[2:]:
            parts.append(None if a is None else (a.shape, np.ascontiguousarray(a).tobytes()))
        return hash(tuple(parts))

    def __reduce__(self):
        return (Mesh, (np.array(self.vertices), np.array(self.faces), np.array(self.edges),
                       self.name, self.grid_shape,
                       None if self.uv is None else np.array(self.uv)))

    @property
    def n_vertices(self):
        """Number of vertices N."""
        return self.vertices.shape[0]

    @property
    def n_faces(self):
        """Number of triangles F."""
        return self.faces.shape[0]

    @property
    def n_edges(self):
        """Number of polyline segments E."""
        return self.edges.shape[0]

    def renamed(self, name):
        """The same mesh (same arrays, shared) under another name.

        Examples
        --------
        >>> from relcourse import shapes
        >>> shapes.circle(n=8).renamed("ring")
        Mesh(name='ring', n_vertices=8, n_faces=0, n_edges=8)
        """
        if not isinstance(name, str):
            raise ValueError(f"name: must be a str; got {type(name).__name__}")
        new = object.__new__(type(self))
        new.__dict__.update(self.__dict__)
        new.__dict__["name"] = name
        return new

    def with_vertices(self, vertices, name=None):
        """A :class:`Mesh` with new vertex positions and the same connectivity.

        Parameters
        ----------
        vertices : array_like, shape (N, 3)
            Same N as this mesh. NaN rows are allowed (e.g. points that are not
            visible); infinities and magnitudes beyond 1e300 are not.
        name : str, optional
            Name of the new mesh; default this mesh's name.

        Returns
        -------
        Mesh
            Shares ``faces``, ``edges``, ``grid_shape`` and ``uv`` with this mesh.

        Examples
        --------
        >>> from relcourse import shapes
        >>> c = shapes.circle(n=4)
        >>> c2 = c.with_vertices(2 * c.vertices, name="big")
        >>> c2.edges is c.edges, float(abs(c2.vertices[0, 0])), c2.name
        (True, 2.0, 'big')
        """
        v = np.array(as_real_array("vertices", vertices), dtype=float)
        if v.shape != self.vertices.shape:
            raise ValueError(
                f"vertices: must have shape {self.vertices.shape} (same N as the mesh); "
                f"got shape {v.shape}"
            )
        finite = v[~np.isnan(v)]
        if finite.size and not np.max(np.abs(finite)) <= MAX_COORDINATE:
            raise RelativityError(
                f"vertices: must be finite (or NaN) with magnitude <= {MAX_COORDINATE:g}; "
                f"got {float(np.max(np.abs(finite))):.6g}"
            )
        if name is None:
            name = self.name
        elif not isinstance(name, str):
            raise ValueError(f"name: must be a str; got {type(name).__name__}")
        return Mesh._trusted(v, self.faces, self.edges, name, self.grid_shape, self.uv)

    def translated(self, offset):
        """The same mesh shifted by the 3-vector ``offset``.

        Examples
        --------
        >>> from relcourse import shapes
        >>> shapes.line_segment([0, 0, 0], [1, 0, 0], n=2).translated([0, 1, 0]).vertices
        array([[0., 1., 0.],
               [1., 1., 0.]])
        """
        return self.with_vertices(self.vertices + as_vector3("offset", offset))

    def scaled(self, factor):
        """The same mesh scaled about the reference point (origin) by ``factor`` > 0.

        Examples
        --------
        >>> from relcourse import shapes
        >>> float(shapes.circle(radius=1.0).scaled(3.0).vertices[0, 0])
        3.0
        """
        f = check_positive("factor", factor, error=ValueError)
        with np.errstate(over="ignore"):
            return self.with_vertices(self.vertices * f)

    def as_grid(self, values=None):
        """Reshape the vertices (or per-vertex ``values``) to the parameter grid.

        Parameters
        ----------
        values : array_like, shape (N, ...), optional
            Per-vertex data (e.g. Doppler factors); default: the vertices.

        Returns
        -------
        numpy.ndarray, shape (n_u, n_v, ...)

        Raises
        ------
        ValueError
            If the mesh has no ``grid_shape`` or ``values`` has the wrong length.

        Examples
        --------
        >>> from relcourse import shapes
        >>> shapes.torus(n_u=8, n_v=4).as_grid().shape
        (9, 5, 3)
        """
        if self.grid_shape is None:
            raise ValueError(f"mesh {self.name!r}: has no grid_shape (not a parametric grid)")
        vals = self.vertices if values is None else np.asarray(values)
        if vals.shape[:1] != (self.n_vertices,):
            raise ValueError(
                f"values: first axis must have length {self.n_vertices}; got shape {vals.shape}"
            )
        return vals.reshape(*self.grid_shape, *vals.shape[1:])

    def unique_edges(self):
        """All distinct segments: the polyline ``edges`` and the sides of the triangles.

        Returns
        -------
        numpy.ndarray of int, shape (K, 2)
            Each segment once, as (i, j) with i < j (for wireframe drawing).

        Examples
        --------
        >>> from relcourse import shapes
        >>> shapes.icosahedron().unique_edges().shape           # 30 edges
        (30, 2)
        """
        f = self.faces
        segs = np.concatenate([self.edges, f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
        return np.unique(np.sort(segs, axis=1), axis=0)


class ApparentMesh(Mesh):
    """A :class:`Mesh` of apparent positions at one observation time.

    Made by :func:`apparent`, not constructed directly. ``vertices`` are the apparent
    (lab) positions, NaN where a point is not yet visible; the connectivity is that of
    ``source`` (shared, not copied). Immutable like every mesh.

    Attributes
    ----------
    t_obs : float
        Observation time.
    t_em : numpy.ndarray, shape (N,)
        Emission time of each vertex (NaN where not visible).
    doppler : numpy.ndarray, shape (N,)
        Doppler factor D = f_received / f_emitted of each vertex (NaN where not visible).
    visible : numpy.ndarray of bool, shape (N,)
    source : Mesh
        The rest-frame mesh (proper offsets).
    motion : relcourse.Motion
    event : relcourse.EmissionEvent
        All emission data (``v_em``, ``one_minus_nv``, ``gamma_em``, ...).
    """

    def __init__(self, source, motion, t_obs, event):
        ev = event
        self._set(
            ev.x_em,
            source.faces,
            source.edges,
            source.name,
            source.grid_shape,
            source.uv,
            check=False,
        )
        self._put(t_obs=t_obs, source=source, motion=motion, event=ev, t_em=ev.t_em,
                  visible=ev.visible,
                  doppler=frozen(1.0 / (ev.gamma_em * ev.one_minus_nv)))

    def __eq__(self, other):
        if type(other) is not type(self):
            return NotImplemented
        return (Mesh.__eq__(self, other) and self.t_obs == other.t_obs
                and self.source == other.source and self.motion == other.motion)

    def __hash__(self):
        return hash((Mesh.__hash__(self), self.t_obs))

    def __reduce__(self):
        return (apparent, (self.source, self.motion, self.t_obs))

    @property
    def delay(self):
        """Light-travel time ``t_obs - t_em`` of each vertex (equal to its distance)."""
        return self.t_obs - self.t_em


def apparent(mesh, motion, t_obs, method="auto"):
    r"""The apparent mesh: every vertex where the observer sees it at ``t_obs``.

    Each vertex (proper offset :math:`\mathbf x'`) is mapped to the lab position
    :math:`\mathbf x(t_{em})` at its emission time,

    .. math:: t_{obs} - t_{em} = |\mathbf x(t_{em})|, \qquad
              D = \frac{1}{\gamma(t_{em})\,(1 - \mathbf n\cdot\mathbf v(t_{em}))},

    with one vectorised call to :func:`relcourse.emission_event`; the faces and edges
    are kept.

    Parameters
    ----------
    mesh : Mesh
        The body in its rest frame.
    motion : relcourse.Motion
        :class:`~relcourse.Inertial`, :class:`~relcourse.BornRigid`, or any Motion.
    t_obs : float
        One observation time (call once per snapshot).
    method : {"auto", "exact", "solve"}
        Passed to :func:`relcourse.emission_event`.

    Returns
    -------
    ApparentMesh

    Raises
    ------
    ValueError
        If ``mesh`` is not a Mesh or ``t_obs`` is not a scalar.
    RelativityError
        If ``t_obs`` is NaN or infinite, or a vertex is outside the motion's domain
        (a Born-rigid point with 1 + alpha l <= 0).

    Notes
    -----
    The paper's eq. (14) (a sphere) and section 2.4 (meshes) with the apparent map of
    eq. (10); Doppler factors of eqs. (doppler4)-(doppler8) in the corrected form of
    errata 31-32 (the emitting point's own clock).

    Examples
    --------
    >>> import relcourse as rc
    >>> from relcourse import shapes
    >>> rod = shapes.line_segment([0, 0, 0], [4, 0, 0], n=3)     # fig. 10
    >>> seen = rc.apparent(rod, rc.Inertial([0.7, 0, 0]), t_obs=10.0)
    >>> seen.vertices[:, 0]             # q / (1 + beta), q = 7 + x' sqrt(1 - 0.49)
    array([4.117647..., 4.957815..., 5.797983...])
    >>> seen.doppler                    # sqrt(0.3 / 1.7) for every point (receding)
    array([0.420084..., 0.420084..., 0.420084...])
    """
    if not isinstance(mesh, Mesh):
        raise ValueError(f"mesh: must be a relcourse.shapes.Mesh; got {type(mesh).__name__}")
    _check_motion(motion)
    t = check_finite("t_obs", t_obs, limit=MAX_COORDINATE)
    if t.ndim != 0:
        raise ValueError(
            f"t_obs: must be a scalar (one snapshot); got shape {t.shape}. "
            "Call apparent() once per observation time."
        )
    if isinstance(mesh, ApparentMesh):
        raise ValueError("mesh: is already an ApparentMesh; pass its .source (rest frame)")
    t = float(t)
    ev = emission_event(motion, mesh.vertices, t, method=method)
    return ApparentMesh(mesh, motion, t, ev)


# --------------------------------------------------------------------------- constructors
def line_segment(start, end, n=101):
    r"""A straight segment from ``start`` to ``end`` as a polyline of ``n`` points.

    .. math:: \mathbf x'(\lambda) = \mathbf s + \lambda(\mathbf e - \mathbf s),
              \quad \lambda \in [0, 1]

    Parameters
    ----------
    start, end : array_like, shape (3,)
        Distinct end points (proper offsets).
    n : int, optional
        Number of points, 2 <= n <= ``relcourse.errors.MAX_POINTS`` (``n - 1`` edges).
        ``uv[:, 0]`` holds lambda.

    Notes
    -----
    The paper's rods and lines, :math:`\lambda\mathbf x'` (section 2.4, eqs. 22-23).

    Examples
    --------
    >>> from relcourse import shapes
    >>> rod = shapes.line_segment([0, 0, -10], [0, 0, 10], n=5)     # fig. 12
    >>> rod.vertices[:, 2], rod.n_edges
    (array([-10.,  -5.,   0.,   5.,  10.]), 4)
    """
    s = as_vector3("start", start)
    e = as_vector3("end", end)
    n = _check_count("n", n, 2, errors.MAX_POINTS)
    if np.array_equal(e, s):
        raise ValueError("end: must differ from start (a segment of zero length)")
    length = float(np.max(np.abs(e - s)))
    far = max(float(np.max(np.abs(s))), float(np.max(np.abs(e))))
    if length < MIN_RELATIVE_LENGTH * far:
        raise ValueError(
            f"end: the segment ({length:.3g} long) is too short to be resolved so far from "
            f"the origin ({far:.3g}) in float64; it must be >= {MIN_RELATIVE_LENGTH:g} times that"
        )
    lam = np.linspace(0.0, 1.0, n)
    v = s + lam[:, None] * (e - s)   # |e - s| <= 2e300: no overflow
    v[-1] = e
    idx = np.arange(n - 1)
    uv = np.stack([lam, np.zeros(n)], axis=1)
    return Mesh._trusted(v, np.zeros((0, 3)), np.stack([idx, idx + 1], 1), "line segment",
                         uv=uv)


def _plane_basis(normal):
    """Right-handed (u, w, n) with u = y-hat x n (or z-hat x n for n along y)."""
    nh = normal / np.max(np.abs(normal))
    nh = nh / np.linalg.norm(nh)
    helper = np.array([0.0, 1.0, 0.0]) if abs(nh[1]) < 0.9 else np.array([0.0, 0.0, 1.0])
    u = np.cross(helper, nh)
    u /= np.linalg.norm(u)
    return u, np.cross(nh, u), nh


def circle(radius=1.0, center=(0.0, 0.0, 0.0), normal=(0.0, 0.0, 1.0), n=128):
    r"""A circle as a closed polyline of ``n`` points.

    .. math:: \mathbf x'(\psi) = \mathbf c + r(\cos\psi\,\hat{\mathbf u}
              + \sin\psi\,\hat{\mathbf w}),\quad \psi = 2\pi k/n

    with :math:`(\hat{\mathbf u}, \hat{\mathbf w}, \hat{\mathbf n})` right-handed; for
    the default normal (z) that is :math:`(r\cos\psi, r\sin\psi, 0)`.

    Parameters
    ----------
    radius : float, > 0
    center : array_like, shape (3,)
    normal : array_like, shape (3,), nonzero
    n : int
        Number of points and of edges (the last edge closes the loop), 3 <= n <=
        ``relcourse.errors.MAX_POINTS``.

    Notes
    -----
    The paper's fig. 4 circle :math:`(\cos\theta, \sin\theta)`.

    Examples
    --------
    >>> import numpy as np
    >>> from relcourse import shapes
    >>> c = shapes.circle(radius=2.0, n=4)
    >>> np.round(c.vertices, 12) + 0.0
    array([[ 2.,  0.,  0.],
           [ 0.,  2.,  0.],
           [-2.,  0.,  0.],
           [ 0., -2.,  0.]])
    >>> c.edges[-1].tolist()
    [3, 0]
    """
    r = _check_length("radius", radius)
    c = as_vector3("center", center)
    nv = as_vector3("normal", normal)
    if not np.any(nv != 0):
        raise ValueError("normal: must be a nonzero 3-vector")
    n = _check_count("n", n, 3, errors.MAX_POINTS)
    u, w, _ = _plane_basis(nv)
    psi = 2.0 * np.pi * np.arange(n) / n
    local = r * (np.cos(psi)[:, None] * u + np.sin(psi)[:, None] * w)
    idx = np.arange(n)
    edges = np.stack([idx, (idx + 1) % n], 1)
    v = _placed(local, c, "radius", r)
    uv = np.stack([psi, np.zeros(n)], axis=1)
    return Mesh._trusted(v, np.zeros((0, 3)), edges, "circle", uv=uv)


def _revolve(rho, z, n_around, center, swap_xy=False, name="", uv_first=None, what="radius",
             size=None):
    """Surface of revolution about z of the profile (rho_k, z_k); seam column repeated.

    Grid (len(rho), n_around + 1); vertex (k, j) = (rho_k cos u_j, rho_k sin u_j, z_k),
    u_j = 2 pi j / n_around (x and y swapped when ``swap_xy``).
    """
    u = 2.0 * np.pi * np.arange(n_around + 1) / n_around
    cu, su = np.cos(u), np.sin(u)
    cu[-1], su[-1] = 1.0, 0.0  # exact seam
    if swap_xy:
        cu, su = su, cu
    x = np.outer(rho, cu)
    y = np.outer(rho, su)
    zz = np.broadcast_to(np.asarray(z)[:, None], x.shape)
    local = np.stack([x, y, zz], axis=-1).reshape(-1, 3)
    shape = (len(rho), n_around + 1)
    first = np.arange(len(rho), dtype=float) if uv_first is None else uv_first
    uv = np.stack(np.meshgrid(first, u, indexing="ij"), axis=-1).reshape(-1, 2)
    faces = _drop_degenerate(local, _grid_faces(*shape))
    faces = _orient_outward(local, faces)
    if size is None:
        size = float(np.max(np.abs(local)))
    v = _placed(local, center, what, size)
    return Mesh._trusted(v, faces, np.zeros((0, 2)), name, grid_shape=shape, uv=uv)


def _grid_sizes(what, n_rows, n_cols):
    _check_sizes(what, n_rows * n_cols, 2 * (n_rows - 1) * (n_cols - 1))


def sphere(radius=1.0, center=(0.0, 0.0, 0.0), n_theta=32, n_phi=64,
           parametrisation="standard"):
    r"""A sphere as a (theta, phi) grid of triangles.

    ``"standard"``: :math:`(r\sin\theta\cos\phi, r\sin\theta\sin\phi, r\cos\theta)`;
    ``"paper"`` (the paper's eq. 3):
    :math:`(r\sin\theta\sin\phi, r\sin\theta\cos\phi, r\cos\theta)`, so that
    :math:`(\theta, \phi) = (\pi/2, \pi/2)` is the point on the +x axis, as in its
    eqs. (16) and (27).

    Parameters
    ----------
    radius : float
        In [1e-300, 1e300], and >= 1e-9 |center| (float64 must resolve the vertices).
    center : array_like, shape (3,)
    n_theta : int, >= 2
        Segments from pole to pole (``n_theta + 1`` rows, poles included).
    n_phi : int, >= 3
        Segments around (``n_phi + 1`` columns; phi = 0 and 2 pi coincide). The mesh may
        hold at most ``relcourse.errors.MAX_POINTS`` (1e7) vertices and as many triangles
        (ValueError otherwise).
    parametrisation : {"standard", "paper"}

    Returns
    -------
    Mesh
        ``grid_shape == (n_theta + 1, n_phi + 1)``, ``uv == (theta, phi)``, outward faces.

    Notes
    -----
    The paper's eqs. (3) and (14); the apparent sphere of eqs. (15)-(17), (26)-(27).

    Examples
    --------
    >>> import numpy as np
    >>> from relcourse import shapes
    >>> s = shapes.sphere(radius=2.0, n_theta=4, n_phi=4, parametrisation="paper")
    >>> theta, phi = s.uv[11]                    # row 2, column 1: (pi/2, pi/2)
    >>> float(theta / np.pi), float(phi / np.pi), np.round(s.vertices[11], 12) + 0.0
    (0.5, 0.5, array([2., 0., 0.]))
    """
    r = _check_length("radius", radius)
    c = as_vector3("center", center)
    n_theta = _check_count("n_theta", n_theta, 2, errors.MAX_POINTS)
    n_phi = _check_count("n_phi", n_phi, 3, errors.MAX_POINTS)
    _grid_sizes("n_theta, n_phi", n_theta + 1, n_phi + 1)
    if parametrisation not in ("standard", "paper"):
        raise ValueError(
            f"parametrisation: must be 'standard' or 'paper'; got {parametrisation!r}"
        )
    theta = np.pi * np.arange(n_theta + 1) / n_theta
    rho = r * np.sin(theta)
    rho[0] = rho[-1] = 0.0
    z = r * np.cos(theta)
    z[0], z[-1] = r, -r
    return _revolve(rho, z, n_phi, c, swap_xy=(parametrisation == "paper"), name="sphere",
                    uv_first=theta, size=r)


def torus(major=2.0, minor=0.5, center=(0.0, 0.0, 0.0), n_u=64, n_v=32):
    r"""A ring torus about the z axis.

    .. math:: \mathbf x'(u, v) = \mathbf c + ((R + r\cos v)\cos u,\;
              (R + r\cos v)\sin u,\; r\sin v)

    Parameters
    ----------
    major : float
        R, distance from the axis to the tube centre; must exceed ``minor``.
    minor : float, > 0
        r, the tube radius.
    center : array_like, shape (3,)
    n_u : int, >= 3
        Segments around the axis (``n_u + 1`` rows).
    n_v : int, >= 3
        Segments around the tube (``n_v + 1`` columns). At most
        ``relcourse.errors.MAX_POINTS`` vertices and triangles in all.

    Returns
    -------
    Mesh
        ``grid_shape == (n_u + 1, n_v + 1)``, ``uv == (u, v)``.

    Notes
    -----
    One of the paper's "exotic shapes" (figExotic).

    Examples
    --------
    >>> import numpy as np
    >>> from relcourse import shapes
    >>> t = shapes.torus(major=2.0, minor=0.5, n_u=16, n_v=8)
    >>> rho = np.hypot(t.vertices[:, 0], t.vertices[:, 1])
    >>> bool(np.allclose(np.hypot(rho - 2.0, t.vertices[:, 2]), 0.5))
    True
    """
    R = _check_length("major", major)
    r = _check_length("minor", minor)
    if not R > r:
        raise ValueError(f"major: must be > minor = {r} (a ring torus); got {R}")
    c = as_vector3("center", center)
    n_u = _check_count("n_u", n_u, 3, errors.MAX_POINTS)
    n_v = _check_count("n_v", n_v, 3, errors.MAX_POINTS)
    _grid_sizes("n_u, n_v", n_u + 1, n_v + 1)
    u = 2.0 * np.pi * np.arange(n_u + 1) / n_u
    v = 2.0 * np.pi * np.arange(n_v + 1) / n_v
    cu, su, cv, sv = np.cos(u), np.sin(u), np.cos(v), np.sin(v)
    cu[-1], su[-1], cv[-1], sv[-1] = 1.0, 0.0, 1.0, 0.0
    ring = R + r * cv
    pts = np.stack(
        [np.outer(cu, ring), np.outer(su, ring), np.broadcast_to(r * sv, (n_u + 1, n_v + 1))],
        axis=-1,
    ).reshape(-1, 3)
    uv = np.stack(np.meshgrid(u, v, indexing="ij"), axis=-1).reshape(-1, 2)
    faces = _orient_outward(pts, _drop_degenerate(pts, _grid_faces(n_u + 1, n_v + 1)))
    return Mesh._trusted(_placed(pts, c, "minor", r), faces, np.zeros((0, 2)), "torus",
                         grid_shape=(n_u + 1, n_v + 1), uv=uv)


def cone(radius=1.0, height=2.0, center=(0.0, 0.0, 0.0), n_u=64, n_v=16):
    r"""A closed right circular cone along +z: base disk and lateral surface.

    The axis runs from the base centre :math:`\mathbf c - (h/2)\hat z` to the apex
    :math:`\mathbf c + (h/2)\hat z`; the profile goes from the base centre out to the
    rim and up to the apex:

    .. math:: \mathbf x'(u, s) = \mathbf c + (\rho(s)\cos u, \rho(s)\sin u, z(s))

    Parameters
    ----------
    radius : float, > 0
        Base radius.
    height : float, > 0
    center : array_like, shape (3,)
        Midpoint of the axis.
    n_u : int, >= 3
        Segments around the axis.
    n_v : int, >= 1
        Segments from the rim to the apex (the base gets a proportional number). At
        most ``relcourse.errors.MAX_POINTS`` vertices and triangles in all.

    Returns
    -------
    Mesh
        ``grid_shape == (rows, n_u + 1)``, ``uv == (s, u)`` with s the arc length along
        the profile from the base centre.

    Notes
    -----
    One of the paper's "exotic shapes" (figExotic).

    Examples
    --------
    >>> from relcourse import shapes
    >>> k = shapes.cone(radius=1.0, height=2.0, n_u=8, n_v=4)
    >>> float(k.vertices[:, 2].min()), float(k.vertices[:, 2].max())
    (-1.0, 1.0)
    """
    R = _check_length("radius", radius)
    h = _check_length("height", height)
    c = as_vector3("center", center)
    n_u = _check_count("n_u", n_u, 3, errors.MAX_POINTS)
    n_v = _check_count("n_v", n_v, 1, errors.MAX_POINTS)
    slant = float(np.hypot(R, h))
    n_cap = max(1, round(n_v * (R / slant)))
    _grid_sizes("n_u, n_v", n_cap + 1 + n_v, n_u + 1)
    rho_cap = R * np.arange(n_cap + 1) / n_cap
    f = np.arange(1, n_v + 1) / n_v
    rho = np.concatenate([rho_cap, R * (1.0 - f)])
    z = np.concatenate([np.full(n_cap + 1, -h / 2), -h / 2 + h * f])
    rho[-1], z[-1] = 0.0, h / 2
    s = np.concatenate([rho_cap, R + slant * f])
    return _revolve(rho, z, n_u, c, name="cone", uv_first=s, what="radius, height",
                    size=min(R, h))


def graph_surface(f, x_range=(-1.0, 1.0), y_range=(-1.0, 1.0), nx=41, ny=41):
    r"""The graph :math:`z = f(x, y)` over a rectangle, as a grid of triangles.

    .. math:: \mathbf x'(x, y) = (x, y, f(x, y))

    Parameters
    ----------
    f : callable
        Vectorised ``f(x, y) -> z`` (called once with two (nx, ny) arrays); the result
        must be finite.
    x_range, y_range : (float, float)
        ``(lo, hi)`` with lo < hi.
    nx, ny : int, >= 2
        Number of samples along x and y; nx * ny <= ``relcourse.errors.MAX_POINTS``.

    Returns
    -------
    Mesh
        ``grid_shape == (nx, ny)`` (x varies along the first axis), ``uv == (x, y)``.

    Notes
    -----
    The paper's section 2.4, "arbitrary functions" (figs. 14, 16, 17).

    Examples
    --------
    >>> import numpy as np
    >>> from relcourse import shapes
    >>> g = shapes.graph_surface(lambda x, y: x**2 + y**2, nx=3, ny=3)     # fig. 17
    >>> g.as_grid()[:, :, 2]
    array([[2., 1., 2.],
           [1., 0., 1.],
           [2., 1., 2.]])
    """
    if not callable(f):
        raise ValueError(f"f: must be a callable f(x, y) -> z; got {type(f).__name__}")
    ranges = []
    for name, rng in (("x_range", x_range), ("y_range", y_range)):
        arr = check_finite(name, rng, limit=MAX_LENGTH)
        if arr.shape != (2,) or not arr[0] < arr[1]:
            raise ValueError(f"{name}: must be (lo, hi) with lo < hi; got {rng!r}")
        ranges.append(arr)
    nx = _check_count("nx", nx, 2, errors.MAX_POINTS)
    ny = _check_count("ny", ny, 2, errors.MAX_POINTS)
    _grid_sizes("nx, ny", nx, ny)
    x, y = np.meshgrid(np.linspace(*ranges[0], nx), np.linspace(*ranges[1], ny),
                       indexing="ij")
    with np.errstate(all="ignore"):
        out = f(x.copy(), y.copy())
    zr = returned_real_array("f", out, "z values")
    try:
        z = np.broadcast_to(zr, x.shape)
    except ValueError:
        raise ValueError(
            f"f: returned shape {zr.shape} for x, y of shape {x.shape}; it must return "
            f"one z per grid point"
        ) from None
    if not (np.all(np.isfinite(z)) and np.max(np.abs(z)) <= MAX_COORDINATE):
        raise ValueError(
            f"f: returned NaN, infinite or out-of-range (|z| > {MAX_COORDINATE:g}) values on "
            f"the grid"
        )
    v = np.stack([x, y, z], axis=-1).reshape(-1, 3)
    uv = np.stack([x, y], axis=-1).reshape(-1, 2)
    return Mesh._trusted(v, _grid_faces(nx, ny), np.zeros((0, 2)), "graph surface",
                         grid_shape=(nx, ny), uv=uv)


def cube(side=1.0, center=(0.0, 0.0, 0.0), subdivisions=8):
    r"""An axis-aligned cube: its 12 edges as polylines and its 6 faces as triangles.

    Every edge is cut into ``subdivisions + 1`` equal segments and every face into the
    matching grid, so that the straight edges can visibly bend in the apparent shape.

    .. math:: \mathbf x' \in \mathbf c + [-l/2, l/2]^3 \text{ (surface)}

    Parameters
    ----------
    side : float, > 0
        Edge length l (proper).
    center : array_like, shape (3,)
    subdivisions : int
        0 <= subdivisions <= 900 (the cap: 12 m^2 <= 1e7 triangles; ValueError beyond).

    Returns
    -------
    Mesh
        ``(m+1)^3 - (m-1)^3`` vertices with m = subdivisions + 1, ``12 m`` edges and
        ``12 m^2`` outward triangles.

    Notes
    -----
    The paper's fig. 18 ("the apparent shapes of the 12 edges ... form the outline of a
    cube", origin of S' at the centre).

    Examples
    --------
    >>> from relcourse import shapes
    >>> c = shapes.cube(side=1.0, subdivisions=0)
    >>> c.n_vertices, c.n_edges, c.n_faces
    (8, 12, 12)
    >>> shapes.cube(subdivisions=3).n_edges
    48
    """
    l = _check_length("side", side)
    c = as_vector3("center", center)
    m = _check_count("subdivisions", subdivisions, 0, _MAX_CUBE_SUBDIVISIONS) + 1
    _check_sizes("subdivisions", 6 * m * m + 2, 12 * m * m, 12 * m)
    g = np.arange(m + 1)
    ii, jj = (a.ravel() for a in np.meshgrid(g, g, indexing="ij"))
    # the six face grids in integer lattice coordinates, merged exactly by their key
    grids = []
    for axis in range(3):
        a1, a2 = [ax for ax in range(3) if ax != axis]
        for level in (0, m):
            pts = np.empty((ii.size, 3), dtype=np.int64)
            pts[:, axis] = level
            pts[:, a1] = ii
            pts[:, a2] = jj
            grids.append(pts)
    lattice = np.concatenate(grids)
    base = m + 1

    def key(p):
        return (p[:, 0] * base + p[:, 1]) * base + p[:, 2]

    ukeys, first, inverse = np.unique(key(lattice), return_index=True, return_inverse=True)
    pts = lattice[first]
    inverse = inverse.ravel()
    n_grid = ii.size
    cell = np.arange(m)
    ci, cj = (a.ravel() for a in np.meshgrid(cell, cell, indexing="ij"))
    p00 = ci * base + cj
    quad = [p00, p00 + base, p00 + base + 1, p00 + 1]  # (i, j) (i+1, j) (i+1, j+1) (i, j+1)
    unit = pts / m - 0.5
    faces = []
    for k in range(6):
        q = [inverse[k * n_grid + idx] for idx in quad]
        block = np.concatenate([np.stack([q[0], q[1], q[2]], 1),
                                np.stack([q[0], q[2], q[3]], 1)])
        # the cells of one face share its orientation: test one, flip the block if inward
        if _orient_per_face(unit, block[:1])[0, 0] != block[0, 0]:
            block = block[:, ::-1]
        faces.append(block)
    faces = np.concatenate(faces)
    edges = []
    for axis in range(3):
        others = [ax for ax in range(3) if ax != axis]
        for e1 in (0, m):
            for e2 in (0, m):
                line = np.empty((m + 1, 3), dtype=np.int64)
                line[:, axis] = g
                line[:, others[0]] = e1
                line[:, others[1]] = e2
                idx = np.searchsorted(ukeys, key(line))
                edges.append(np.stack([idx[:-1], idx[1:]], 1))
    v = _placed(unit * l, c, "side", l)
    return Mesh._trusted(v, faces, np.concatenate(edges), "cube")


def icosahedron(radius=1.0, center=(0.0, 0.0, 0.0), subdivisions=0, *, edge_length=None):
    r"""A regular icosahedron: 12 vertices, 30 edges, 20 triangles (before subdivision).

    The corners are the cyclic permutations of :math:`(0, \pm 1, \pm\varphi)`
    (:math:`\varphi` the golden ratio), scaled to circumradius R; the edge length is

    .. math:: l = \frac{4R}{\sqrt{10 + 2\sqrt5}} \approx 1.0515\,R .

    Parameters
    ----------
    radius : float, > 0
        Circumradius R (ignored when ``edge_length`` is given).
    center : array_like, shape (3,)
    subdivisions : int
        0 <= subdivisions <= 700 (the cap: 20 m^2 <= 1e7 triangles, m = subdivisions
        + 1). Every edge is cut into ``subdivisions + 1`` segments and every face into
        the matching flat triangular grid (the body stays an icosahedron, so straight
        edges can bend in the apparent shape).
    edge_length : float, optional
        Edge length l instead of R (the paper's fig. 19 uses l' = 1).

    Returns
    -------
    Mesh
        ``edges`` are the 30 polyhedron edges (subdivided), ``faces`` outward.

    Notes
    -----
    The paper's fig. 19.

    Examples
    --------
    >>> import numpy as np
    >>> from relcourse import shapes
    >>> ico = shapes.icosahedron(edge_length=1.0)
    >>> ico.n_vertices, ico.n_edges, ico.n_faces
    (12, 30, 20)
    >>> e = ico.vertices[ico.edges]
    >>> bool(np.allclose(np.linalg.norm(e[:, 1] - e[:, 0], axis=1), 1.0))
    True
    """
    k = 4.0 / np.sqrt(10.0 + 2.0 * np.sqrt(5.0))  # edge / circumradius
    if edge_length is not None:
        R = _check_length("edge_length", edge_length) / k
        what = "edge_length"
    else:
        R = _check_length("radius", radius)
        what = "radius"
    c = as_vector3("center", center)
    m = _check_count("subdivisions", subdivisions, 0, _MAX_ICOSAHEDRON_SUBDIVISIONS) + 1
    _check_sizes("subdivisions", 10 * m * m + 2, 20 * m * m, 30 * m)
    # Built on the unit circumradius (no under- or overflow at any R), scaled at the end.
    corners = []
    for s1 in (-1.0, 1.0):
        for s2 in (-1.0, 1.0):
            corners += [(0.0, s1, s2 * _GOLDEN), (s1, s2 * _GOLDEN, 0.0),
                        (s2 * _GOLDEN, 0.0, s1)]
    corners = np.array(corners) / np.sqrt(1.0 + _GOLDEN**2)
    d = np.linalg.norm(corners[:, None] - corners[None], axis=-1)
    adj = np.abs(d - k) < 1e-9
    tri = [(a, b, cc) for a in range(12) for b in range(a + 1, 12) for cc in range(b + 1, 12)
           if adj[a, b] and adj[b, cc] and adj[a, cc]]
    tri = _orient_per_face(corners, np.array(tri))
    pair = np.array([(a, b) for a in range(12) for b in range(a + 1, 12) if adj[a, b]])
    # Flat subdivision, indexed exactly (no merging by position): the 12 corners, then
    # the m - 1 inner points of every edge (a < b, from a), then the inner lattice points
    # A + (i/m)(B - A) + (j/m)(C - A), i, j >= 1, i + j < m, of every face (A, B, C).
    t = np.arange(1, m) / m
    e0, e1 = corners[pair[:, 0]], corners[pair[:, 1]]
    edge_pts = (e0[:, None] + t[None, :, None] * (e1 - e0)[:, None]).reshape(-1, 3)
    edge_id = np.full((12, 12), -1, dtype=np.intp)
    edge_id[pair[:, 0], pair[:, 1]] = np.arange(len(pair))
    edge_id[pair[:, 1], pair[:, 0]] = np.arange(len(pair))
    ii, jj = (a.ravel() for a in np.meshgrid(np.arange(m + 1), np.arange(m + 1),
                                             indexing="ij"))
    keep = ii + jj <= m
    ii, jj = ii[keep], jj[keep]
    inner = (ii >= 1) & (jj >= 1) & (ii + jj < m)
    n_inner = int(inner.sum())
    pa, pb, pc = (corners[tri[:, q]] for q in range(3))
    fi, fj = ii[inner] / m, jj[inner] / m
    face_pts = (pa[:, None] + fi[None, :, None] * (pb - pa)[:, None]
                + fj[None, :, None] * (pc - pa)[:, None]).reshape(-1, 3)
    n_edge0 = 12
    n_face0 = n_edge0 + len(pair) * (m - 1)
    lat = np.full((m + 1, m + 1), -1, dtype=np.intp)   # (i, j) -> position in the lattice
    lat[ii, jj] = np.arange(ii.size)

    def on_edge(x, y, step):
        """Global index of the point ``step``/m along the edge from corner x to y."""
        e = edge_id[x, y]
        kk = np.where(x < y, step, m - step)
        return n_edge0 + e * (m - 1) + (kk - 1)

    gid = np.empty((len(tri), ii.size), dtype=np.intp)   # lattice -> global, per face
    A, B, C = (tri[:, q][:, None] for q in range(3))
    I, J = ii[None, :], jj[None, :]
    gid[:] = -1
    for mask, val in (
        ((I == 0) & (J == 0), np.broadcast_to(A, gid.shape)),
        ((I == m) & (J == 0), np.broadcast_to(B, gid.shape)),
        ((I == 0) & (J == m), np.broadcast_to(C, gid.shape)),
    ):
        mask = np.broadcast_to(mask, gid.shape)
        gid[mask] = val[mask]
    if m > 1:
        for mask, x, y, step in (
            ((J == 0) & (I > 0) & (I < m), A, B, I),          # edge AB, from A
            ((I == 0) & (J > 0) & (J < m), A, C, J),          # edge AC, from A
            ((I + J == m) & (I > 0) & (J > 0), B, C, J),      # edge BC, from B
        ):
            mask = np.broadcast_to(mask, gid.shape)
            vals = on_edge(*np.broadcast_arrays(x, y, step))
            gid[mask] = vals[mask]
        gid[:, inner] = n_face0 + np.arange(len(tri))[:, None] * n_inner + np.arange(n_inner)
    v = np.concatenate([corners, edge_pts, face_pts])
    up = ii + jj < m                     # triangles (i,j) (i+1,j) (i,j+1)
    down = ii + jj + 2 <= m              # triangles (i+1,j) (i+1,j+1) (i,j+1)
    local = np.concatenate([
        np.stack([lat[ii[up], jj[up]], lat[ii[up] + 1, jj[up]], lat[ii[up], jj[up] + 1]], 1),
        np.stack([lat[ii[down] + 1, jj[down]], lat[ii[down] + 1, jj[down] + 1],
                  lat[ii[down], jj[down] + 1]], 1),
    ])
    faces = gid[:, local].reshape(-1, 3)
    chain = np.concatenate([pair[:, :1],
                            n_edge0 + np.arange(len(pair))[:, None] * (m - 1) + np.arange(m - 1),
                            pair[:, 1:]], axis=1)
    edges = np.stack([chain[:, :-1], chain[:, 1:]], axis=-1).reshape(-1, 2)
    # every small triangle has the orientation of its (outward) face (A, B, C)
    return Mesh._trusted(_placed(v * R, c, what, R), faces, edges, "icosahedron")


def concatenate(meshes, name=""):
    """Join several meshes into one (vertices stacked, indices offset).

    Parameters
    ----------
    meshes : sequence of Mesh
    name : str, optional

    Returns
    -------
    Mesh
        No ``grid_shape``; ``uv`` only if every part has one.

    Examples
    --------
    >>> from relcourse import shapes
    >>> both = shapes.concatenate([shapes.cube(subdivisions=0), shapes.icosahedron()])
    >>> both.n_vertices, both.n_faces, both.n_edges
    (20, 32, 42)
    """
    if isinstance(meshes, Mesh):
        raise ValueError("meshes: must be a sequence of Mesh objects, not one Mesh")
    meshes = list(meshes)
    if not meshes:
        raise ValueError("meshes: need at least one Mesh")
    for k, m in enumerate(meshes):
        if not isinstance(m, Mesh):
            raise ValueError(f"meshes[{k}]: must be a Mesh; got {type(m).__name__}")
    _check_sizes("meshes", sum(m.n_vertices for m in meshes), sum(m.n_faces for m in meshes),
                 sum(m.n_edges for m in meshes))
    offsets = np.cumsum([0] + [m.n_vertices for m in meshes[:-1]])
    v = np.concatenate([m.vertices for m in meshes])
    f = np.concatenate([m.faces + o for m, o in zip(meshes, offsets, strict=True)])
    e = np.concatenate([m.edges + o for m, o in zip(meshes, offsets, strict=True)])
    uv = None
    if all(m.uv is not None for m in meshes):
        uv = np.concatenate([m.uv for m in meshes])
    if not isinstance(name, str):
        raise ValueError(f"name: must be a str; got {type(name).__name__}")
    return Mesh._trusted(v, f, e, name, uv=uv)
