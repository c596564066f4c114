"""Triangle meshes from files (OBJ, STL) and the example mesh shipped with relcourse.

This module is in the "data & files" layer: it reads and writes files with
`trimesh <https://trimesh.org>`_ (imported when a function needs it, so that
``import relcourse`` stays light) and returns :class:`relcourse.shapes.Mesh` objects,
whose vertices are proper (rest-frame) offsets like those of every other body.

The package ships one mesh, ``"cow"`` (``relcourse/data/cow.obj``), for the paper's
"exotic shapes" figure (figExotic: a cone, a torus and a cow). It is a low-poly cow
built from ellipsoids, frusta and cones by :func:`_build_cow` in this module and
written with trimesh; it is part of relcourse and under the project's license.

>>> from relcourse import mesh_files
>>> cow = mesh_files.read_mesh(mesh_files.example_mesh_path("cow"))
>>> cow.name, cow.n_faces > 1000
('cow', True)
"""

__all__ = [
    "example_mesh",
    "example_mesh_names",
    "example_mesh_path",
    "read_mesh",
    "write_mesh",
]

import pathlib
from importlib import resources

import numpy as np

from . import shapes
from .errors import MAX_COORDINATE, check_count
from .shapes import Mesh

_EXAMPLES = {"cow": "cow.obj"}
_FORMATS = (".obj", ".stl")


def _suffix(name, path):
    p = pathlib.Path(path)
    ext = p.suffix.lower()
    if ext not in _FORMATS:
        raise ValueError(
            f"{name}: file type must be one of {', '.join(_FORMATS)} (by extension); "
            f"got {p.name!r}"
        )
    return p, ext


def read_mesh(path, name=None):
    """Read a triangle mesh from an OBJ or STL file.

    Parameters
    ----------
    path : str or os.PathLike
        ``.obj`` or ``.stl`` file (ASCII or binary STL). The coordinates are taken as
        proper offsets in the body's rest frame, in the file's units.
    name : str, optional
        Name of the mesh; default: the file name without its extension.

    Returns
    -------
    Mesh
        Vertices and triangles. STL files store every triangle separately; their
        coincident corners are merged so that the mesh is connected. OBJ vertex order
        is kept. Triangles that collapse to a line or a point (a repeated corner, or
        three corners on a line to rounding) are dropped.

    Raises
    ------
    FileNotFoundError
        If ``path`` does not exist.
    ValueError
        Unsupported extension, a file with no triangles (or only degenerate ones), or
        vertex coordinates that are NaN, infinite or beyond 1e300.

    Notes
    -----
    The paper's section 1.3: shapes that are not parametrisable are handled by mapping
    the vertices and keeping the original mesh. Reading uses ``trimesh.load_mesh``
    with ``process=False``.

    Examples
    --------
    >>> from relcourse import mesh_files
    >>> m = mesh_files.read_mesh(mesh_files.example_mesh_path("cow"))
    >>> m.vertices.shape[1], m.faces.shape[1]
    (3, 3)
    """
    import trimesh

    p, ext = _suffix("path", path)
    if not p.is_file():
        raise FileNotFoundError(f"path: no such file: {str(p)!r}")
    try:
        tm = trimesh.load_mesh(str(p), file_type=ext[1:], process=False)
    except Exception as exc:  # trimesh raises many types for malformed files
        raise ValueError(f"path: could not read {p.name!r} as {ext[1:].upper()}: {exc}") from exc
    if isinstance(tm, trimesh.Scene):  # pragma: no cover - load_mesh concatenates
        tm = tm.to_mesh()
    faces = np.asarray(getattr(tm, "faces", np.zeros((0, 3))), dtype=np.intp)
    vertices = np.asarray(getattr(tm, "vertices", np.zeros((0, 3))), dtype=float)
    if faces.size == 0 or vertices.size == 0:
        raise ValueError(f"path: {p.name!r} contains no triangles")
    if ext == ".stl":
        tm = trimesh.Trimesh(vertices, faces, process=False)
        tm.merge_vertices(merge_tex=True, merge_norm=True)
        vertices = np.asarray(tm.vertices, dtype=float)
        faces = np.asarray(tm.faces, dtype=np.intp)
    if name is not None and not isinstance(name, str):
        raise ValueError(f"name: must be a str; got {type(name).__name__}")
    if not np.all(np.isfinite(vertices)) or np.max(np.abs(vertices)) > MAX_COORDINATE:
        raise ValueError(
            f"path: {p.name!r} has vertex coordinates that are NaN, infinite or beyond "
            f"{MAX_COORDINATE:g}"
        )
    n_file = faces.shape[0]
    s = np.sort(faces, axis=1)
    faces = faces[np.all(s[:, 1:] != s[:, :-1], axis=1)]
    faces = faces[~_zero_area(vertices, faces)]
    if faces.shape[0] == 0:
        raise ValueError(
            f"path: {p.name!r} contains no triangles: all {n_file} of the file are "
            f"degenerate (zero area: a repeated or collinear corner)"
        )
    return Mesh(vertices, faces=faces, name=p.stem if name is None else name)


def _zero_area(vertices, faces):
    """Triangles whose corners coincide or lie on a line (to rounding): the sine of the
    angle at the first corner is below 8 eps, or an edge has zero length."""
    big = float(np.max(np.abs(vertices)))
    v = vertices / big if big > 0 else vertices  # one positive factor keeps every angle
    a, b, c = (v[faces[:, k]] for k in range(3))
    e1, e2 = b - a, c - a
    cr = np.cross(e1, e2)
    cross2 = np.einsum("ij,ij->i", cr, cr)
    l1 = np.einsum("ij,ij->i", e1, e1)
    l2 = np.einsum("ij,ij->i", e2, e2)
    return ~(cross2 > (8.0 * np.finfo(float).eps) ** 2 * l1 * l2) | (l1 == 0) | (l2 == 0)


def write_mesh(mesh, path, digits=6):
    """Write the triangles of a Mesh to an OBJ or STL file (with trimesh).

    Parameters
    ----------
    mesh : Mesh
        Must have faces; polyline ``edges``, ``uv`` and ``grid_shape`` are not written.
    path : str or os.PathLike
        ``.obj`` or ``.stl`` (binary STL).
    digits : int, optional
        Decimal digits of the OBJ coordinates, 1 to 17.

    Returns
    -------
    pathlib.Path

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from relcourse import mesh_files, shapes
    >>> ico = shapes.icosahedron()
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     back = mesh_files.read_mesh(mesh_files.write_mesh(ico, pathlib.Path(tmp, "i.stl")))
    >>> back.n_vertices, back.n_faces
    (12, 20)
    """
    import trimesh

    if not isinstance(mesh, Mesh):
        raise ValueError(f"mesh: must be a relcourse Mesh; got {type(mesh).__name__}")
    digits = check_count("digits", digits, 1, 17)
    if mesh.n_faces == 0:
        raise ValueError(f"mesh: {mesh.name!r} has no faces to write")
    if not np.all(np.isfinite(mesh.vertices)):
        raise ValueError("mesh: vertices must be finite to be written")
    p, ext = _suffix("path", path)
    tm = trimesh.Trimesh(np.asarray(mesh.vertices), np.asarray(mesh.faces), process=False)
    if ext == ".obj":
        from trimesh.exchange.obj import export_obj

        header = (
            f"relcourse mesh {mesh.name!r}; part of relcourse (MIT license)"
        )
        text = export_obj(tm, include_normals=False, include_color=False,
                          include_texture=False, digits=digits, header=header)
        p.write_text(text, encoding="ascii")
    else:
        tm.export(str(p), file_type="stl")
    return p


def example_mesh_names():
    """Names of the meshes shipped in ``relcourse/data/``.

    Examples
    --------
    >>> from relcourse import mesh_files
    >>> mesh_files.example_mesh_names()
    ['cow']
    """
    return sorted(_EXAMPLES)


def example_mesh_path(name):
    """Path of a shipped example mesh.

    Parameters
    ----------
    name : str
        One of :func:`example_mesh_names` (``"cow"``).

    Returns
    -------
    pathlib.Path

    Examples
    --------
    >>> from relcourse import mesh_files
    >>> mesh_files.example_mesh_path("cow").name
    'cow.obj'
    """
    if name not in _EXAMPLES:
        raise ValueError(
            f"name: unknown example mesh {name!r}; known: {', '.join(sorted(_EXAMPLES))}"
        )
    path = pathlib.Path(str(resources.files("relcourse").joinpath("data", _EXAMPLES[name])))
    if not path.is_file():  # pragma: no cover - broken install
        raise FileNotFoundError(f"example mesh {name!r} is missing from the install: {path}")
    return path


def example_mesh(name):
    """Read a shipped example mesh: ``read_mesh(example_mesh_path(name))``.

    Examples
    --------
    >>> from relcourse import mesh_files
    >>> mesh_files.example_mesh("cow").name
    'cow'
    """
    return read_mesh(example_mesh_path(name), name=name)


# --------------------------------------------------------------------------- the cow
def _rotation(axis, angle):
    """Rotation matrix about a coordinate axis (0, 1, 2) by ``angle`` radians."""
    c, s = np.cos(angle), np.sin(angle)
    i, j = [k for k in range(3) if k != axis]
    r = np.eye(3)
    r[i, i], r[i, j], r[j, i], r[j, j] = c, -s, s, c
    return r


def _part(mesh, scale=(1.0, 1.0, 1.0), rotation=None, offset=(0.0, 0.0, 0.0)):
    v = mesh.vertices * np.asarray(scale)
    if rotation is not None:
        v = v @ rotation.T
    return mesh.with_vertices(v + np.asarray(offset))


def _frustum(r_bottom, r_top, height, n_u=12):
    rho = np.array([0.0, r_bottom, r_top, 0.0])
    z = np.array([-height / 2, -height / 2, height / 2, height / 2])
    return shapes._revolve(rho, z, n_u, np.zeros(3), name="frustum")


def _build_cow():
    """The shipped example mesh: a low-poly cow, about 2.8 long (x), 1.9 tall (z).

    Head towards +x, legs towards -z, centred on the middle of its bounding box.
    Regenerate ``relcourse/data/cow.obj`` with
    ``write_mesh(_build_cow(), "relcourse/data/cow.obj")``.
    """
    ball = shapes.sphere(1.0, n_theta=12, n_phi=20)
    small = shapes.sphere(1.0, n_theta=8, n_phi=12)
    parts = [
        _part(ball, (1.0, 0.5, 0.48), offset=(0.0, 0.0, 0.25)),             # body
        _part(small, (0.36, 0.27, 0.3), _rotation(1, 0.35), (1.08, 0.0, 0.55)),  # head
        _part(small, (0.2, 0.21, 0.17), offset=(1.38, 0.0, 0.43)),           # muzzle
        _part(small, (0.2, 0.06, 0.1), _rotation(0, 0.5), (1.02, 0.3, 0.72)),  # ear
        _part(small, (0.2, 0.06, 0.1), _rotation(0, -0.5), (1.02, -0.3, 0.72)),
        _part(small, (0.22, 0.2, 0.12), offset=(0.3, 0.0, -0.16)),           # udder
    ]
    horn = shapes.cone(0.06, 0.3, n_u=10, n_v=3)
    parts += [_part(horn, rotation=_rotation(0, -0.6), offset=(1.05, 0.2, 0.88)),
              _part(horn, rotation=_rotation(0, 0.6), offset=(1.05, -0.2, 0.88))]
    leg = _frustum(0.11, 0.15, 0.75)
    hoof = _frustum(0.12, 0.11, 0.1)
    for x in (0.62, -0.62):
        for y in (0.26, -0.26):
            parts.append(_part(leg, offset=(x, y, -0.4)))
            parts.append(_part(hoof, offset=(x, y, -0.82)))
    tail = _frustum(0.025, 0.04, 0.7, n_u=8)
    parts.append(_part(tail, rotation=_rotation(1, -0.25), offset=(-1.05, 0.0, 0.05)))
    parts.append(_part(small, (0.07, 0.07, 0.11), offset=(-1.14, 0.0, -0.32)))  # tuft
    cow = shapes.concatenate(parts, name="cow")
    lo, hi = cow.vertices.min(axis=0), cow.vertices.max(axis=0)
    return cow.translated(-(lo + hi) / 2)
