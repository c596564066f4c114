"""Body factories of the presets: zero-argument callables that build a named mesh anew.

Meshes are never changed after construction: a preset that names its mesh builds it
with that name (:func:`renamed` makes a new :class:`~relcourse.shapes.Mesh`).

>>> from relcourse.scenes._bodies import body
>>> rod = body("line_segment", {"start": (0, 0, 0), "end": (4, 0, 0), "n": 3}, "rod")
>>> m = rod()
>>> m.name, m.n_vertices, rod() is m
('rod', 3, False)
"""

__all__ = ["KINDS", "body", "renamed"]

from functools import partial

import numpy as np


def renamed(mesh, name):
    """A new :class:`~relcourse.shapes.Mesh` like ``mesh`` (same arrays), called ``name``."""
    from ..shapes import Mesh

    return Mesh(mesh.vertices, mesh.faces, mesh.edges, name=name,
                grid_shape=mesh.grid_shape, uv=mesh.uv)


def _point(xp=(0.0, 0.0, 0.0), name="point"):
    from ..shapes import Mesh

    return Mesh(np.array([xp], dtype=float), name=name)


def _sin_x(x, y):
    return np.sin(x)


def _paraboloid(x, y):
    return x**2 + y**2


#: The height functions of the graph surfaces, by the name their mesh carries.
SURFACES = {"z = sin x": _sin_x, "z = x^2 + y^2": _paraboloid}


def _graph_surface(surface, **kwargs):
    from ..shapes import graph_surface

    return graph_surface(SURFACES[surface], **kwargs)


def _example(name):
    from ..mesh_files import example_mesh

    return example_mesh(name)


def _shape(kind):
    def make(**kwargs):
        from .. import shapes

        return getattr(shapes, kind)(**kwargs)

    make.__name__ = kind
    return make


#: Body kinds of the presets (the keyword arguments are those of the factory).
KINDS = {
    "point": _point,
    "line_segment": _shape("line_segment"),
    "circle": _shape("circle"),
    "sphere": _shape("sphere"),
    "cone": _shape("cone"),
    "torus": _shape("torus"),
    "cube": _shape("cube"),
    "icosahedron": _shape("icosahedron"),
    "graph_surface": _graph_surface,
    "example_mesh": _example,
}


def _build(kind, kwargs, name):
    mesh = KINDS[kind](**dict(kwargs))
    return mesh if name is None or mesh.name == name else renamed(mesh, name)


def body(kind, kwargs=None, name=None):
    """A zero-argument factory of a ``kind`` body (see :data:`KINDS`), named ``name``.

    Raises
    ------
    ValueError
        An unknown ``kind``.
    """
    if kind not in KINDS:
        raise ValueError(f"kind: must be one of {sorted(KINDS)}; got {kind!r}")
    return partial(_build, kind, tuple(sorted((kwargs or {}).items())), name)
