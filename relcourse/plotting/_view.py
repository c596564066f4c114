"""Choosing how to look at a scene: the view plane from the motion, 2D outlines of a mesh.

Presentation only: which coordinate plane to draw and which projected edges outline a
body. The positions themselves come from the core (``motion.position``,
:func:`relcourse.apparent`).
"""

__all__ = ["PLANES", "chain_segments", "outline_segments", "projected_lines", "view_plane"]

import numpy as np

from ._common import edge_list

#: Coordinate planes, as the indices of their (across, up) axes.
PLANES = {"xy": (0, 1), "xz": (0, 2), "yz": (1, 2)}
_NAMES = {frozenset((0, 1)): "xy", frozenset((0, 2)): "xz", frozenset((1, 2)): "yz"}


def view_plane(motion, points, times):
    """The coordinate plane that best contains the velocity and the line of sight.

    The normal of the plane through the observer that contains the body's velocity and
    the direction to the body is :math:`\\mathbf n = \\sum_k \\mathbf x_k \\times \\mathbf v_k`
    (positions and velocities of the body's centre at the sample ``times``); the chosen
    coordinate plane is the one whose normal axis is closest to :math:`\\mathbf n`. A body
    moving along a line through the observer (:math:`\\mathbf n = 0`) is drawn in the plane
    of its velocity and its largest extent across it (z first on ties: side views show
    the height of graph surfaces).

    Examples
    --------
    >>> import relcourse as rc
    >>> from relcourse.plotting._view import view_plane
    >>> view_plane(rc.Inertial([0.9, 0, 0], a=[0, 10, 0]), [[0, 0, 0]], [-1.0, 1.0])
    'xy'
    >>> view_plane(rc.Inertial([0, 0, -0.95]), [[-1, 0, 0], [1.8, 0.5, 0]], [0.0])
    'xz'
    """
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    pts = pts[np.isfinite(pts).all(axis=1)]
    centre = 0.5 * (pts.min(axis=0) + pts.max(axis=0)) if len(pts) else np.zeros(3)
    ts = np.atleast_1d(np.asarray(times, dtype=float)).ravel()
    if ts.size > 9:
        ts = ts[np.linspace(0, ts.size - 1, 9).round().astype(int)]
    x = np.asarray(motion.position(centre, ts), dtype=float).reshape(-1, 3)
    v = np.asarray(motion.velocity(centre, ts), dtype=float).reshape(-1, 3)
    ok = np.isfinite(x).all(axis=1) & np.isfinite(v).all(axis=1)
    x, v = x[ok], v[ok]
    speed = float(np.max(np.linalg.norm(v, axis=1))) if len(v) else 0.0
    n = np.cross(x, v).sum(axis=0) if len(v) else np.zeros(3)
    scale = (float(np.max(np.linalg.norm(x, axis=1))) if len(x) else 1.0) * max(speed, 1e-300)
    if speed > 0 and np.linalg.norm(n) > 1e-6 * max(scale, 1e-300):
        k = int(np.argmax(np.abs(n)))
        return _NAMES[frozenset({0, 1, 2} - {k})]
    along = int(np.argmax(np.abs(v).sum(axis=0))) if speed > 0 else 0
    ext = np.ptp(pts, axis=0) if len(pts) else np.zeros(3)
    rank = {2: 2, 0: 1, 1: 0}                            # ties: z, then x, then y
    others = [k for k in (0, 1, 2) if k != along]
    best = max(others, key=lambda k: (round(float(ext[k]), 9), rank[k]))
    return _NAMES[frozenset((along, best))]


def projected_lines(points, mesh, dims):
    """``(x, y, mode)`` of a point set in the plane ``dims``: the mesh's edges (NaN gaps),
    or the outline of its triangles' projection, or markers for bare points."""
    p = np.asarray(points, dtype=float)
    faces = getattr(mesh, "faces", None) if mesh is not None else None
    edges = getattr(mesh, "edges", None) if mesh is not None else None
    if edges is not None and len(edges):
        seg = p[np.asarray(edges, dtype=int)][:, :, list(dims)]
    elif faces is not None and len(faces):
        seg = outline_segments(p, faces, dims)
    else:
        e = edge_list(mesh)
        if e is None:
            return p[:, dims[0]], p[:, dims[1]], "markers"
        seg = p[e][:, :, list(dims)]
    seg = seg[np.isfinite(seg).all(axis=(1, 2))]
    out = chain_segments(seg)
    return out[:, 0], out[:, 1], "lines"


def chain_segments(seg):
    """Join segments (S, 2, 2) that share end points into polylines: an (M, 2) array with
    NaN rows between the pieces (so dashes run along a curve, not per segment).

    Examples
    --------
    >>> import numpy as np
    >>> from relcourse.plotting._view import chain_segments
    >>> seg = np.array([[[0, 0], [1, 0]], [[1, 1], [1, 0]], [[5, 5], [6, 5]]], float)
    >>> chain_segments(seg).tolist()
    [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [nan, nan], [5.0, 5.0], [6.0, 5.0], [nan, nan]]
    """
    seg = np.asarray(seg, dtype=float).reshape(-1, 2, 2)
    if len(seg) == 0:
        return np.zeros((0, 2))
    pts = seg.reshape(-1, 2)
    tol = 1e-9 * max(float(np.max(np.abs(pts))), 1e-300)
    _, node = np.unique(np.round(pts / tol), axis=0, return_inverse=True)
    node = node.ravel().reshape(-1, 2)
    adj = {}
    for k, (a, b) in enumerate(node):
        adj.setdefault(int(a), []).append(k)
        adj.setdefault(int(b), []).append(k)
    used = np.zeros(len(seg), dtype=bool)
    # start at dangling ends first, then close the loops
    order = sorted(adj, key=lambda v: len(adj[v]) != 1)
    pieces = []
    for start in order:
        while True:
            nxt = [k for k in adj[start] if not used[k]]
            if not nxt:
                break
            v, line = start, [start]
            while True:
                free = [k for k in adj[v] if not used[k]]
                if not free:
                    break
                k = free[0]
                used[k] = True
                a, b = node[k]
                v = int(b) if int(a) == v else int(a)
                line.append(v)
            pieces.append(line)
    first = {}
    for k, (a, b) in enumerate(node):
        first.setdefault(int(a), pts[2 * k])
        first.setdefault(int(b), pts[2 * k + 1])
    out = []
    for line in pieces:
        out.extend(first[v] for v in line)
        out.append((np.nan, np.nan))
    return np.asarray(out, dtype=float)


def outline_segments(points, faces, dims):
    """Segments (S, 2, 2) outlining the projection of a triangle mesh onto ``dims``.

    An edge is on the outline when it bounds the visible part of the mesh (one adjacent
    triangle with finite vertices) or when its two triangles face opposite ways in the
    projection (a fold: the projected contour generator).

    Examples
    --------
    >>> import numpy as np
    >>> from relcourse import shapes
    >>> from relcourse.plotting._view import outline_segments
    >>> s = shapes.sphere(radius=1.0, n_theta=24, n_phi=48)
    >>> seg = outline_segments(s.vertices, s.faces, (0, 1))
    >>> r = np.hypot(seg[..., 0], seg[..., 1])          # the equator: radius ~ 1
    >>> bool(r.min() > 0.99 and r.max() <= 1.0 + 1e-12)
    True
    """
    full = np.asarray(points, dtype=float)
    p = full[:, list(dims)]
    f = np.asarray(faces, dtype=int)
    ok = np.isfinite(full).all(axis=1)
    f = f[ok[f].all(axis=1)]
    if len(f) == 0:
        return np.zeros((0, 2, 2))
    # weld coincident vertices (the seam and poles of a UV grid), drop degenerate triangles
    tol = 1e-9 * max(float(np.max(np.abs(full[ok]))), 1e-300)
    _, weld = np.unique(np.round(np.where(ok[:, None], full, 0.0) / tol), axis=0,
                        return_inverse=True)
    weld = weld.ravel()
    f = weld[f]
    f = f[(f[:, 0] != f[:, 1]) & (f[:, 1] != f[:, 2]) & (f[:, 2] != f[:, 0])]
    rep = np.zeros(weld.max() + 1, dtype=int)
    rep[weld] = np.arange(len(weld))
    p = p[rep]
    a, b, c = p[f[:, 0]], p[f[:, 1]], p[f[:, 2]]
    area = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    # triangles seen edge-on (zero projected area) neither fold nor bound the outline
    big = np.abs(area) > 1e-12 * max(float(np.max(np.abs(area))), 1e-300)
    f, area = f[big], area[big]
    if len(f) == 0:
        return np.zeros((0, 2, 2))
    sign = np.sign(area)
    e = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    s = np.concatenate([sign, sign, sign])
    key = np.sort(e, axis=1)
    uniq, inv, count = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    inv = inv.ravel()
    smin = np.full(len(uniq), np.inf)
    smax = np.full(len(uniq), -np.inf)
    np.minimum.at(smin, inv, s)
    np.maximum.at(smax, inv, s)
    keep = (count == 1) | ((count == 2) & (smin < 0) & (smax > 0))
    edges = uniq[keep]
    return p[edges]
