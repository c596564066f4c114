r"""Intersections: where each pixel's past light ray first meets a moving body.

The ray of a pixel is :math:`t(s) = t_{obs} - s`,
:math:`\mathbf x(s) = \mathbf c + s\hat{\mathbf d}` (:mod:`relcourse.render.camera_rays`).
The first body point it meets (smallest :math:`s`, i.e. the latest emission time) is what
the pixel shows; with several bodies the latest emission time over all of them wins.

**Inertial bodies** (:class:`relcourse.Inertial`). In the body's rest frame the body is
static and the ray is the straight line
:math:`\mathbf x'(\sigma) = \mathbf o' + \sigma\hat{\mathbf e}'`
(:func:`~relcourse.render.camera_rays.rest_frame_rays`), :math:`\sigma = s\,|\mathbf e'|`.
An embree BVH (through ``embreex``, the ray engine of ``trimesh.ray.ray_pyembree``) finds
the first triangle hit in float32; each hit is then recomputed in float64 against that
triangle (Moller-Trumbore), so :math:`\mathbf x'` is exact to rounding; should the
float64 test put the point outside the triangle (a ray through an edge), the triangles
sharing a vertex with it are tested too. Rays start at the body's bounding sphere (so
embree's float32 sees coordinates of the body's size, not of the distance), both faces
of a triangle count, and a camera inside a body sees its inner side.

**Born-rigid bodies** (:class:`relcourse.BornRigid`). The body is static in its Rindler
coordinates: a point of proper offset (l, y, z) has :math:`\rho = 1/\alpha + l`
(distance from the horizon), with :math:`\rho^2 = (x - x_P)^2 - (t - t_P)^2` about the
pivot :math:`(t_P, x_P)`. Along the ray, with :math:`\Delta x = x - x_{0,x}`,

.. math:: (\alpha\rho)^2 = u(s)\,v(s), \qquad
          u = \alpha(\Delta x - t) + \gamma_0(1 - v_0), \qquad
          v = \alpha(\Delta x + t) + \gamma_0(1 + v_0),

both affine in s; the ray is in the body's wedge where u > 0 and v > 0. v decreases
along the past ray: if :math:`v(0) \le 0` the ray is behind the visibility horizon and
meets nothing. In the coordinates :math:`(l, y, z)` the ray is a curve: an arc of a
circle centred on the horizon :math:`\rho = 0`. It becomes a straight line under the
*lifting*

.. math:: \Lambda(l, y, z) = \Big(y - y_c,\; z - z_c,\; \tilde h\Big), \qquad
          \tilde h = g + \alpha' g^2 + \alpha'|\mathbf q|^2, \quad g = l - l_{ref},\quad
          \alpha' = \frac{\alpha}{2(1 + \alpha l_{ref})}

(:math:`\tilde h = (\rho^2 - \rho_{ref}^2 + |\mathbf q|^2)/(2\rho_{ref})`, an affine
function of :math:`|\mathbf p|^2` with :math:`\mathbf p = (\rho, \mathbf q)`;
:math:`\mathbf q = (y - y_c, z - z_c)`, :math:`(l_{ref}, y_c, z_c)` the body's centre):
along the ray :math:`\mathbf q(s) = \mathbf q_0 + s\,\mathbf d_{yz}` and, because
:math:`d_x^2 - 1 + |\mathbf d_{yz}|^2 = 0`,

.. math:: \tilde h(s) = \frac{2\gamma_0(\Delta x - v_0 t) - 2 l_{ref}
          + \alpha(\Delta x^2 - t^2 - l_{ref}^2 + |\mathbf q|^2)}{2(1 + \alpha l_{ref})}
          = \tilde h_0 + \tilde h_1 s

is affine in s. A flat triangle T lifts to a curved patch; by convexity of
:math:`|\mathbf p|^2` the patch lies below the flat triangle through the lifted vertices by
:math:`\alpha'\sum_i\lambda_i|\mathbf p_i - \mathbf p|^2 \le \alpha' D_T^2/3` (barycentric
:math:`\lambda_i`, :math:`D_T` the longest edge; Jung's bound). So each patch lies in a
thin *prism* :math:`P_T` (the flat lifted triangle swept down by that bound, plus a float32
margin), and the embree BVH over the prisms' faces finds every candidate:

1. Cast the straight lifted ray from where it enters the prisms' bounding box; the first
   face hit belongs to a prism :math:`P_T`. Candidates: every triangle whose prism's
   bounding box (inflated by a margin :math:`\mu`) overlaps that of :math:`P_T`
   (precomputed per body).
2. Solve each candidate exactly (below); keep the smallest valid root :math:`s_*`.
3. If :math:`s_*` is before the ray leaves :math:`P_T`'s inflated box, it is the first
   hit; otherwise cast again from that exit point and repeat.

No hit is missed: the true first hit lies on some patch, inside its prism; the ray
reaches it only after entering that prism, and every prism entered between the first
face hit and the exit from :math:`P_T`'s box overlaps that box, so it was a candidate.
Rays starting inside the prisms' box get the prisms whose boxes contain the start as
candidates too. The remaining assumption is embree's own: no face crossing is missed in
float32 farther than about 1e-7 of the body's size from an edge, the same as for an
inertial body (the margins :math:`\mu` are 64 times that).

**The exact root on a triangle.** On the triangle's plane
:math:`n_g g + \mathbf n_q\cdot\mathbf q = \mathbf n\cdot\mathbf P_0` the ray's points
satisfy :math:`n_g g + \beta_1 s = \beta_0` (:math:`\beta_1 = \mathbf n_q\cdot\mathbf d_{yz}`)
and the lifting :math:`g + \alpha' g^2 + \alpha'|\mathbf q(s)|^2 = \tilde h_0 + \tilde h_1 s`.
On the line :math:`(s, g) = (s_c, g_c) + \tau(n_g, -\beta_1)` the second condition is a
quadratic :math:`a\tau^2 + b\tau + c = 0`, solved without cancellation; a root counts if
:math:`s \ge \max(0, s_u)` (in the wedge, u > 0), :math:`v(s) > 0`,
:math:`1 + \alpha(l_{ref} + g) > 0` (not the mirror root :math:`\rho < 0` that squaring
brings in) and the point lies inside the triangle. As :math:`\alpha\to 0` the quadratic
becomes linear and the prisms flat: the inertial ray cast.
"""

__all__ = ["Body", "Hits", "doppler_at", "trace"]

import copy
import hashlib
from dataclasses import dataclass

import numpy as np

from ..born_rigid import BornRigid
from ..kinematics import one_minus_beta_squared
from ..motion import Inertial
from .camera_rays import rest_frame_rays
from .spectra import Reflectance, _check_emission
from .textures import ImageTexture, solid

_TOL = 1e-12          # barycentric tolerance of the float64 inside-triangle tests
_CHUNK = 1 << 18      # rays per batch (memory stays bounded at any image size)
_TRACERS = {}         # BVHs by mesh (and alpha), least recently used first


def _embree():
    from embreex import rtcore_scene
    from embreex.mesh_construction import TriangleMesh

    return rtcore_scene, TriangleMesh


def _mesh_arrays(mesh):
    """(vertices (N, 3) float64, faces (F, 3) int, uv or None) of a mesh-like object."""
    uv = None
    if isinstance(mesh, tuple) and len(mesh) == 2:
        V, F = mesh
    else:
        V = getattr(mesh, "vertices", None)
        F = getattr(mesh, "faces", None)
        vis = getattr(mesh, "visual", None)
        uv = getattr(vis, "uv", None) if vis is not None else None
        if V is None or F is None:
            raise TypeError(
                "mesh: must be a relcourse Mesh, a trimesh.Trimesh or (vertices, faces); "
                f"got {type(mesh).__name__}")
    V = np.asarray(V, dtype=float)
    F = np.asarray(F)
    if V.ndim != 2 or V.shape[1] != 3 or not len(V):
        raise ValueError(f"mesh: vertices must have shape (N, 3), N >= 1; got {V.shape}")
    if not np.isfinite(V).all():
        raise ValueError("mesh: vertices must be finite")
    if F.ndim != 2 or F.shape[1] != 3 or not len(F):
        raise ValueError(
            f"mesh: a body needs triangles (faces of shape (F, 3), F >= 1); got {F.shape}")
    if not np.issubdtype(F.dtype, np.integer) or F.min() < 0 or F.max() >= len(V):
        raise ValueError(f"mesh: face indices must be integers in [0, {len(V) - 1}]")
    if uv is not None:
        uv = np.asarray(uv, dtype=float)
        if uv.shape != (len(V), 2):
            uv = None
    return V, F.astype(np.intp), uv


def _face_normals(V, F):
    n = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    norm = np.linalg.norm(n, axis=1)
    ok = norm > 0
    n[ok] /= norm[ok, None]
    return n, ok


def _csr(rows, cols, n):
    """Sorted unique (rows, cols) pairs as a CSR (indptr (n+1,), indices)."""
    # sort + adjacent difference, not np.unique: numpy 2.x's hash-based unique of a plain
    # integer array takes seconds for the ~1e6 keys of a fine mesh (the sort, milliseconds)
    key = np.sort(rows.astype(np.int64) * n + cols)
    key = key[np.concatenate([[True], key[1:] != key[:-1]])] if len(key) else key
    r, c = key // n, key % n
    indptr = np.concatenate([[0], np.cumsum(np.bincount(r, minlength=n))])
    return indptr, c.astype(np.intp)


def _vertex_neighbours(F, n_vertices):
    """Faces sharing a vertex with each face (itself included), as CSR."""
    nf = len(F)
    vf_v = F.ravel()
    vf_f = np.repeat(np.arange(nf), 3)
    order = np.argsort(vf_v, kind="stable")
    vf_v, vf_f = vf_v[order], vf_f[order]
    start = np.searchsorted(vf_v, np.arange(n_vertices))
    deg = np.bincount(vf_v, minlength=n_vertices)
    # for each (face, vertex) pair, all faces at that vertex
    own_f = np.repeat(np.arange(nf), 3)
    own_v = F.ravel()
    cnt = deg[own_v]
    rows = np.repeat(own_f, cnt)
    offs = np.arange(cnt.sum()) - np.repeat(np.cumsum(cnt) - cnt, cnt)
    cols = vf_f[np.repeat(start[own_v], cnt) + offs]
    return _csr(rows, cols, nf)


def _expand(indptr, indices, keys):
    """For each entry of ``keys``, all CSR neighbours: (entry index, neighbour)."""
    cnt = indptr[keys + 1] - indptr[keys]
    ent = np.repeat(np.arange(len(keys)), cnt)
    offs = np.arange(cnt.sum()) - np.repeat(np.cumsum(cnt) - cnt, cnt)
    return ent, indices[np.repeat(indptr[keys], cnt) + offs]


def _dot(a, b):
    return a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1] + a[..., 2] * b[..., 2]


def _cross(a, b):
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


def _moller_trumbore(O, E, A, B, C):
    """float64 ray-triangle: (sigma, u, v) for rays O + sigma E (rows broadcast)."""
    e1, e2 = B - A, C - A
    p = _cross(E, e2)
    det = _dot(e1, p)
    tv = O - A
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / det
        u = _dot(tv, p) * inv
        q = _cross(tv, e1)
        v = _dot(E, q) * inv
        t = _dot(e2, q) * inv
    return t, u, v


def _inside(u, v, tol=_TOL):
    return (u >= -tol) & (v >= -tol) & (u + v <= 1.0 + tol)


@dataclass
class Hits:
    """The first hit of the rays that meet a body: ray indices ``idx`` (ascending), the
    light-travel time ``s``, the body index, the face and the proper hit point ``xp``."""

    idx: np.ndarray
    s: np.ndarray
    body: np.ndarray
    face: np.ndarray
    xp: np.ndarray


class _InertialTracer:
    def __init__(self, body):
        V, F = body.vertices, body.faces
        self.centre = 0.5 * (V.min(axis=0) + V.max(axis=0))
        r = float(np.max(np.linalg.norm(V - self.centre, axis=1)))
        self.radius = r * (1 + 1e-6) + 1e-12
        rs, TriangleMesh = _embree()
        self.scene = rs.EmbreeScene()
        keep = body._ok_faces
        self.face_ids = np.flatnonzero(keep)
        TriangleMesh(scene=self.scene, vertices=(V - self.centre).astype(np.float32),
                     indices=F[keep].astype(np.int32))
        self.A, self.B, self.C = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
        self.nbr = _vertex_neighbours(F, len(V))
        self._set_motion(body.motion)

    def _set_motion(self, motion):
        self.motion = motion

    def _lab_cone(self, o):
        """A cap of lab directions that contains every ray able to meet the bounding sphere.

        In the rest frame those rays form the cone about ``centre - o`` of half-angle
        arcsin(R/|centre - o|). Aberration maps circles on the sky to circles, so the cone
        becomes a cap in the lab: the one through three of the mapped boundary directions
        that contains the mapped axis. Returns (axis, cos_radius) or None (no culling).
        """
        m = self.motion
        c = self.centre - o
        dist = float(np.linalg.norm(c))
        R = 1.05 * self.radius
        if not dist > 2.0 * R:
            return None
        ax = c / dist
        sin_t = R / dist
        cos_t = np.sqrt(1.0 - sin_t * sin_t)
        h = np.array([1.0, 0, 0]) if abs(ax[0]) < 0.8 else np.array([0, 1.0, 0])
        e1 = np.cross(ax, h)
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(ax, e1)
        ang = np.array([0.0, 2.0 * np.pi / 3, 4.0 * np.pi / 3])
        rest = np.vstack([ax, cos_t * ax + sin_t * (np.cos(ang)[:, None] * e1
                                                    + np.sin(ang)[:, None] * e2)])
        # rest-frame directions towards the source -> lab: the inverse boost (-beta)
        _, lab, _ = rest_frame_rays(np.zeros(3), 0.0, rest, -m.beta, np.zeros(3))
        p1, p2, p3 = lab[1:]
        nrm = np.cross(p2 - p1, p3 - p1)
        ln = np.linalg.norm(nrm)
        if not ln > 1e-9:
            return None
        nrm /= ln
        cr = float(nrm @ p1)
        if nrm @ lab[0] < cr:
            nrm, cr = -nrm, -cr
        return nrm, cr - 1e-6

    def trace(self, origin, t_obs, d):
        """Compact first hits ``(idx, s, face, xp)`` of the lab rays ``d``."""
        m = self.motion
        o = rest_frame_rays(origin, t_obs, d[:0], m.beta, m.a)[0]
        cone = self._lab_cone(o)
        if cone is None:
            return self._trace(origin, t_obs, d, o)
        keep = np.flatnonzero(np.einsum("ij,j->i", d, cone[0]) >= cone[1])
        idx, s_k, f_k, x_k = self._trace(origin, t_obs, d[keep], o)
        return keep[idx], s_k, f_k, x_k

    def _trace(self, origin, t_obs, d, o):
        m = self.motion
        none = (np.zeros(0, dtype=np.intp), np.zeros(0), np.zeros(0, dtype=np.intp),
                np.zeros((0, 3)))
        if not len(d):
            return none
        _, e, e_len = rest_frame_rays(origin, t_obs, d, m.beta, m.a)
        oc = o - self.centre
        b = np.einsum("ij,j->i", e, oc)
        disc = b * b - (oc @ oc - self.radius**2)
        sq = np.sqrt(np.maximum(disc, 0.0))
        far = -b + sq
        cand = np.flatnonzero((disc > 0) & (far > 0))
        if not cand.size:
            return none
        near = np.maximum(-b[cand] - sq[cand], 0.0)
        ec = e[cand]
        org = (oc + near[:, None] * ec).astype(np.float32)
        dist = ((far[cand] - near) * (1 + 1e-6) + 1e-9 * self.radius).astype(np.float32)
        prim = self.scene.run(org, ec.astype(np.float32), dists=dist)
        hit = prim >= 0
        rays = cand[hit]
        if not rays.size:
            return none
        faces = self.face_ids[prim[hit]]
        E = e[rays]
        sig, u, v = _moller_trumbore(o, E, self.A[faces], self.B[faces], self.C[faces])
        good = _inside(u, v) & (sig >= 0)
        if not good.all():
            # a ray through an edge or a vertex: embree's float32 face may be a
            # neighbour of the float64 one; test every face sharing a vertex with it
            bad = np.flatnonzero(~good)
            ent, nb = _expand(*self.nbr, faces[bad])
            sg, uu, vv = _moller_trumbore(o, E[bad][ent], self.A[nb], self.B[nb], self.C[nb])
            ok = _inside(uu, vv) & (sg >= 0)
            sg = np.where(ok, sg, np.inf)
            best = np.full(len(bad), np.inf)
            np.minimum.at(best, ent, sg)
            pick = np.full(len(bad), -1, dtype=np.intp)
            win = ok & (sg == best[ent])
            pick[ent[win]] = nb[win]
            found = pick >= 0
            faces[bad[found]] = pick[found]
            sig[bad[found]] = best[found]
            good[bad[found]] = True
        rays, faces, sig = rays[good], faces[good], sig[good]
        return rays, sig / e_len[rays], faces, o + sig[:, None] * e[rays]


def _aabb_pairs(lo, hi):
    """All pairs (i, j) of boxes [lo, hi] (n, 3) that overlap, via a uniform grid."""
    n = len(lo)
    ext = hi - lo
    cell = max(float(np.median(ext.max(axis=1))) * 1.5, 1e-300)
    g0 = lo.min(axis=0)
    i_lo = np.floor((lo - g0) / cell).astype(np.int64)
    i_hi = np.floor((hi - g0) / cell).astype(np.int64)
    span = i_hi - i_lo + 1
    dims = i_hi.max(axis=0) + 1
    cnt = span.prod(axis=1)
    box = np.repeat(np.arange(n), cnt)
    k = np.arange(cnt.sum()) - np.repeat(np.cumsum(cnt) - cnt, cnt)
    sp = span[box]
    ix = i_lo[box, 0] + k % sp[:, 0]
    iy = i_lo[box, 1] + (k // sp[:, 0]) % sp[:, 1]
    iz = i_lo[box, 2] + k // (sp[:, 0] * sp[:, 1])
    key = (ix * dims[1] + iy) * dims[2] + iz
    order = np.argsort(key, kind="stable")
    key, box = key[order], box[order]
    uk, start, per = np.unique(key, return_index=True, return_counts=True)
    # pairs within each cell
    cell_of = np.repeat(np.arange(len(uk)), per)
    rep = per[cell_of]
    a = np.repeat(box, rep)
    offs = np.arange(rep.sum()) - np.repeat(np.cumsum(rep) - rep, rep)
    b = box[np.repeat(start[cell_of], rep) + offs]
    ov = np.all((lo[a] <= hi[b]) & (lo[b] <= hi[a]), axis=1)
    return _csr(a[ov], b[ov], n), (g0, cell, dims, uk, start, per, box)


class _BornRigidTracer:
    def __init__(self, body):
        m = body.motion
        V, F = body.vertices, body.faces
        self.al = al = m.alpha
        self._set_motion(m)
        c = 0.5 * (V.min(axis=0) + V.max(axis=0))
        self.l_ref, self.qc = float(c[0]), c[1:].copy()
        self.a_ref = 1.0 + al * self.l_ref
        self.alp = al / (2.0 * self.a_ref)
        P = np.column_stack([V[:, 0] - self.l_ref, V[:, 1:] - self.qc])
        self.P = P
        keep = body._ok_faces
        self.face_ids = np.flatnonzero(keep)
        Fk = F[keep]
        self.A, self.B, self.C = P[F[:, 0]], P[F[:, 1]], P[F[:, 2]]
        self.normal = N = body.face_normals   # (l, y, z) and (g, q) share the axes
        self.nG, self.nY, self.nZ = (np.ascontiguousarray(N[:, k]) for k in range(3))
        self.Ag, self.Ay, self.Az = (np.ascontiguousarray(self.A[:, k]) for k in range(3))
        E0, E1 = self.B - self.A, self.C - self.A
        self.E0g, self.E0y, self.E0z = (np.ascontiguousarray(E0[:, k]) for k in range(3))
        self.E1g, self.E1y, self.E1z = (np.ascontiguousarray(E1[:, k]) for k in range(3))
        self.d00, self.d01, self.d11 = _dot(E0, E0), _dot(E0, E1), _dot(E1, E1)
        with np.errstate(divide="ignore"):
            self.inv = 1.0 / (self.d00 * self.d11 - self.d01 * self.d01)
        self.nA = _dot(N, self.A)
        # one row per triangle, gathered once per candidate pair
        self.rec = np.ascontiguousarray(np.stack([
            self.nG, self.nY, self.nZ, self.nA, self.Ag, self.Ay, self.Az,
            self.E0g, self.E0y, self.E0z, self.E1g, self.E1y, self.E1z,
            self.d00, self.d01, self.d11, self.inv]))             # (17, F)
        L = np.column_stack([P[:, 1], P[:, 2], self._lift(P)])
        edges = np.stack([np.linalg.norm(P[Fk[:, i]] - P[Fk[:, (i + 1) % 3]], axis=1)
                          for i in range(3)], axis=1)
        scale = float(np.max(np.abs(L))) + float(np.max(edges))
        mu32 = 8.0 * 2.0**-24 * scale
        eps = self.alp * edges.max(axis=1) ** 2 / 3.0 * (1 + 1e-6) + mu32
        tri = L[Fk]                                   # (F, 3, 3)
        top = tri.copy()
        top[..., 2] += mu32
        bot = tri.copy()
        bot[..., 2] -= eps[:, None]
        verts = np.concatenate([top, bot], axis=1)    # (F, 6, 3): 0-2 top, 3-5 bottom
        idx = np.array([[0, 1, 2], [3, 5, 4], [0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4],
                        [2, 0, 3], [2, 3, 5]])
        base = (np.arange(len(Fk)) * 6)[:, None, None]
        faces8 = (base + idx[None]).reshape(-1, 3)
        rs, TriangleMesh = _embree()
        self.scene = rs.EmbreeScene()
        TriangleMesh(scene=self.scene, vertices=verts.reshape(-1, 3).astype(np.float32),
                     indices=faces8.astype(np.int32))
        self.mu = 64.0 * 2.0**-24 * scale
        lo = verts.min(axis=1) - self.mu
        hi = verts.max(axis=1) + self.mu
        self.box_lo, self.box_hi = lo, hi
        self.glo, self.ghi = lo.min(axis=0), hi.max(axis=0)
        (self.ov_ptr, self.ov_idx), self.grid = _aabb_pairs(lo, hi)
        # the listed prisms' boxes in list order, rounded outward to float32
        lo32 = np.nextafter(lo.astype(np.float32), np.float32(-np.inf))
        hi32 = np.nextafter(hi.astype(np.float32), np.float32(np.inf))
        self.ov_box6 = np.concatenate([lo32, -hi32], axis=1)[self.ov_idx]
        self._core_thresholds(tri[..., :2])

    def _core_thresholds(self, Q):
        """Per prism: barycentric coefficients of its (y, z) footprint and the threshold b_T.

        ``lam_i(q) = a_i . q + c_i`` are the barycentric coordinates of the footprint
        triangle. For every other listed prism N, lam_i^T at N's three (y, z) vertices
        bounds lam_i^T over N's footprint (linear over a triangle), so
        beta_TN = min_i max_v lam_i^T(v) bounds min_i lam_i^T over the overlap of the
        two footprints. b_T = max_N beta_TN, plus the margin mu times max_i |grad lam_i|:
        a ray point whose footprint has min_i lam_i^T > b_T lies in no other prism.
        Degenerate footprints (triangles containing the lift direction) get b_T = inf.
        """
        n = len(Q)
        A = np.empty((n, 3, 2))
        c = np.empty((n, 3))
        area2 = ((Q[:, 1, 0] - Q[:, 0, 0]) * (Q[:, 2, 1] - Q[:, 0, 1])
                 - (Q[:, 1, 1] - Q[:, 0, 1]) * (Q[:, 2, 0] - Q[:, 0, 0]))
        scale = float(np.max(np.abs(Q))) + 1e-300
        bad = np.abs(area2) <= 1e-9 * scale * scale
        safe = np.where(bad, 1.0, area2)
        for i in range(3):
            j, k = (i + 1) % 3, (i + 2) % 3
            e = Q[:, k] - Q[:, j]                   # lam_i = cross(e, q - Q_j) / area2
            A[:, i, 0] = -e[:, 1] / safe
            A[:, i, 1] = e[:, 0] / safe
            c[:, i] = -(A[:, i, 0] * Q[:, j, 0] + A[:, i, 1] * Q[:, j, 1])
        grad = np.sqrt((A**2).sum(axis=2)).max(axis=1)
        rows = np.repeat(np.arange(n), np.diff(self.ov_ptr))
        other = self.ov_idx != rows
        t, nb = rows[other], self.ov_idx[other]
        lam = np.einsum("pik,pvk->piv", A[t], Q[nb]) + c[t][:, :, None]   # (pairs, i, v)
        beta = lam.max(axis=2).min(axis=1)
        b = np.full(n, -np.inf)
        if len(t):                                   # rows of the CSR lists are sorted
            start = np.flatnonzero(np.concatenate([[True], t[1:] != t[:-1]]))
            b[t[start]] = np.maximum.reduceat(beta, start)
        b = b + self.mu * grad * 1.001
        b[bad] = np.inf
        self.core_A, self.core_c, self.core_b = A, c, b

    def _set_motion(self, m):
        """The motion's v0 and x0 (the geometry depends on alpha only)."""
        self.v0 = m.v0
        self.g0 = m.gamma0
        self.u0 = m.gamma0 * m.v0
        self.x0 = np.asarray(m.x0, dtype=float)

    def _lift(self, P):
        g = P[:, 0]
        return g + self.alp * (g * g + P[:, 1] ** 2 + P[:, 2] ** 2)

    # -- the ray in the wedge --------------------------------------------------------
    def _ray(self, origin, t_obs, d):
        al, g0, v0 = self.al, self.g0, self.v0
        dx0 = float(origin[0] - self.x0[0])
        q0 = np.asarray(origin[1:], dtype=float) - self.x0[1:] - self.qc
        t = float(t_obs)
        dxr, dq = d[:, 0], d[:, 1:]
        em = np.sqrt((1.0 - v0) / (1.0 + v0))       # gamma0 (1 - v0), no cancellation
        u0 = al * (dx0 - t) + em
        u1 = al * (1.0 + dxr)
        v0_ = al * (dx0 + t) + 1.0 / em
        v1 = al * (dxr - 1.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            s_end = np.where(v1 < 0, v0_ / -v1, np.inf)
            s_a = np.where(u0 > 0, 0.0, np.where(u1 > 0, -u0 / u1, np.inf))
        s_start = np.maximum(s_a, 0.0)
        if not v0_ > 0:                              # behind the visibility horizon
            s_end = np.full(len(d), -np.inf)
        h0 = (2 * g0 * (dx0 - v0 * t) - 2 * self.l_ref
              + al * ((dx0 - t) * (dx0 + t) - self.l_ref**2 + q0 @ q0)) / (2 * self.a_ref)
        dq_q0 = np.einsum("ij,j->i", dq, q0)
        h1 = (2 * g0 * (dxr + v0) + 2 * al * (dx0 * dxr + t + dq_q0)) / (2 * self.a_ref)
        dqy, dqz = dq[:, 0], dq[:, 1]
        rec = np.stack([dqy, dqz, h1, s_start, s_end, u1, dqy * dqy + dqz * dqz])
        return dict(q0=q0, dq=dq, h0=h0, h1=h1, s_start=s_start, s_end=s_end, u0=u0, u1=u1,
                    rec=rec)

    def _solve(self, R, rays, tris):
        """Exact roots for pairs (ray, triangle): (s, g) of the first valid root or inf."""
        al, alp = self.al, self.alp
        q0y, q0z = R["q0"]
        T = np.take(self.rec, tris, axis=1)            # rows contiguous
        Q = np.take(R["rec"], rays, axis=1)
        ng, ny, nz = T[0], T[1], T[2]
        dqy, dqz, h1, s_lo, s_hi, u1, dq2 = Q
        b1 = ny * dqy + nz * dqz
        b0 = T[3] - (ny * q0y + nz * q0z)
        den = b1 * b1 + ng * ng
        with np.errstate(divide="ignore", invalid="ignore"):
            f = b0 / den
        sc, gc = f * b1, f * ng
        Qy, Qz = q0y + sc * dqy, q0z + sc * dqz
        a = alp * (b1 * b1 + ng * ng * dq2)
        b = 2 * alp * (ng * (Qy * dqy + Qz * dqz) - b1 * gc) - b1 - h1 * ng
        c = gc + alp * (gc * gc + Qy * Qy + Qz * Qz) - (R["h0"] + h1 * sc)
        disc = b * b - 4 * a * c
        with np.errstate(divide="ignore", invalid="ignore"):
            qq = -0.5 * (b + np.copysign(np.sqrt(np.maximum(disc, 0.0)), b))
            taus = (qq / a, c / qq)
        ok0 = (disc >= 0) & (den > 0)
        g0, y0, z0 = T[4], T[5] - q0y, T[6] - q0z
        best_s = np.full(len(rays), np.inf)
        best_g = np.full(len(rays), np.nan)
        for tau in taus:
            s = sc + ng * tau
            g = gc - b1 * tau
            ok = ok0 & (s >= s_lo) & (s <= s_hi) & (self.a_ref + al * g > 0)
            ok &= (R["u0"] + u1 * s > 0) & (s < best_s)
            pg, py, pz = g - g0, s * dqy - y0, s * dqz - z0
            d20 = pg * T[7] + py * T[8] + pz * T[9]
            d21 = pg * T[10] + py * T[11] + pz * T[12]
            wb = (T[15] * d20 - T[14] * d21) * T[16]
            wc = (T[13] * d21 - T[14] * d20) * T[16]
            ok &= (wb >= -_TOL) & (wc >= -_TOL) & (wb + wc <= 1.0 + _TOL)
            best_s = np.where(ok, s, best_s)
            best_g = np.where(ok, g, best_g)
        return best_s, best_g

    def _box_clip(self, Lo, w, lo, hi):
        """Parameter interval of the lifted ray Lo + s w inside boxes [lo, hi]."""
        tmin = np.full(len(w), -np.inf)
        tmax = np.full(len(w), np.inf)
        for k in range(3):
            wk = w[:, k]
            with np.errstate(divide="ignore", invalid="ignore"):
                inv = 1.0 / wk
                t1 = (lo[..., k] - Lo[k]) * inv
                t2 = (hi[..., k] - Lo[k]) * inv
            flat = wk == 0
            if flat.any():
                inside = (Lo[k] >= lo[..., k]) & (Lo[k] <= hi[..., k])
                t1 = np.where(flat, np.where(inside, -np.inf, np.inf), t1)
                t2 = np.where(flat, np.where(inside, np.inf, -np.inf), t2)
            tmin = np.maximum(tmin, np.minimum(t1, t2))
            tmax = np.minimum(tmax, np.maximum(t1, t2))
        return tmin, tmax

    def _start_candidates(self, pts):
        """(point index, triangle) for prisms whose inflated box contains each point."""
        g0, cell, dims, uk, start, per, box = self.grid
        ii = np.floor((pts - g0) / cell).astype(np.int64)
        inside = np.all((ii >= 0) & (ii < dims), axis=1)
        key = (ii[:, 0] * dims[1] + ii[:, 1]) * dims[2] + ii[:, 2]
        pos = np.searchsorted(uk, key)
        pos = np.minimum(pos, len(uk) - 1)
        found = inside & (uk[pos] == key)
        idx = np.flatnonzero(found)
        cnt = per[pos[idx]]
        ent = np.repeat(idx, cnt)
        offs = np.arange(cnt.sum()) - np.repeat(np.cumsum(cnt) - cnt, cnt)
        tri = box[np.repeat(start[pos[idx]], cnt) + offs]
        p = pts[ent]
        ok = np.all((p >= self.box_lo[tri]) & (p <= self.box_hi[tri]), axis=1)
        return ent[ok], tri[ok]

    def trace(self, origin, t_obs, d, max_iter=48):
        """Compact first hits ``(idx, s, face, xp)`` of the lab rays ``d``."""
        n = len(d)
        none = (np.zeros(0, dtype=np.intp), np.zeros(0), np.zeros(0, dtype=np.intp),
                np.zeros((0, 3)))
        R = self._ray(np.asarray(origin, dtype=float), t_obs, d)
        Lo = np.concatenate([R["q0"], [R["h0"]]])
        W = np.column_stack([R["dq"], R["h1"]])
        b_in, b_out = self._box_clip(Lo, W, self.glo, self.ghi)
        s_lo = np.maximum(b_in, R["s_start"])
        s_hi = np.minimum(b_out, R["s_end"])
        act = np.flatnonzero(s_lo < s_hi)
        if not act.size:
            return none
        best = np.full(n, np.inf)
        best_g = np.full(n, np.nan)
        best_f = np.full(n, -1, dtype=np.intp)

        def consider(rays, tris):
            """Solve pairs (rays grouped: equal rays adjacent) and keep each ray's best."""
            if not len(rays):
                return
            s, g = self._solve(R, rays, tris)
            better = np.flatnonzero(s < best[rays])
            if not better.size:
                return
            r, s, g, t = rays[better], s[better], g[better], tris[better]
            start = np.flatnonzero(np.concatenate([[True], r[1:] != r[:-1]]))
            if len(start) < len(r):                   # several candidates of one ray
                m = np.minimum.reduceat(s, start)
                grp = np.repeat(np.arange(len(start)), np.diff(np.append(start, len(r))))
                win = np.flatnonzero(s == m[grp])
                keep = np.concatenate([[True], grp[win][1:] != grp[win][:-1]])
                win = win[keep]
                r, s, g, t = r[win], s[win], g[win], t[win]
            best[r], best_g[r], best_f[r] = s, g, t

        # rays that start inside the prisms' box: the prisms around their start points
        inner = act[R["s_start"][act] > b_in[act]]
        if inner.size:
            pts = Lo + R["s_start"][inner, None] * W[inner]
            ent, tri = self._start_candidates(pts)
            consider(inner[ent], self.face_ids[tri])
        cur = s_lo.copy()
        wn = np.linalg.norm(W, axis=1)
        for _ in range(max_iter):
            if not act.size:
                break
            lim = np.minimum(s_hi[act], best[act])
            go = cur[act] < lim
            act = act[go]
            if not act.size:
                break
            lim = lim[go]
            org = Lo + cur[act, None] * W[act]
            dirs = W[act] / wn[act, None]
            dist = ((lim - cur[act]) * wn[act]).astype(np.float32)
            res = self.scene.run(org.astype(np.float32), dirs.astype(np.float32),
                                 dists=dist, output=1)
            prim = res["primID"]
            hit = prim >= 0
            t_in = cur[act[hit]] + res["tfar"][hit] / wn[act[hit]]   # entry into P_T
            act = act[hit]
            if not act.size:
                break
            ptri = prim[hit] // 8
            consider(act, self.face_ids[ptri])           # the prism hit first, then
            # the prisms overlapping it (its list) that can hold an earlier root: where
            # P_T's own root s_T exists, the ray segment [t_in, s_T] lies inside P_T and
            # an earlier root of another prism lies on it, so only prisms whose box meets
            # the segment's box compete; elsewhere, those whose box the ray enters before
            # the best root so far (a root lies inside its prism)
            own = np.isfinite(best[act]) & (best_f[act] == self.face_ids[ptri])
            sa = np.maximum(t_in - self.mu / wn[act], cur[act])
            # a root of P_T whose ray segment [t_in, s_T] stays in the core of P_T's
            # footprint (min barycentric > b_T at both ends; it is concave) is first
            if own.any():
                o = np.flatnonzero(own)
                At, ct, bt = self.core_A[ptri[o]], self.core_c[ptri[o]], self.core_b[ptri[o]]
                deep = np.ones(len(o), dtype=bool)
                for sv in (sa[o], best[act[o]]):
                    q = Lo[:2] + sv[:, None] * W[act[o], :2]
                    lam = np.einsum("nik,nk->ni", At, q) + ct
                    deep &= lam.min(axis=1) > bt
                done_deep = np.zeros(len(act), dtype=bool)
                done_deep[o[deep]] = True
                keep_r = ~done_deep
                act, ptri, own, sa = act[keep_r], ptri[keep_r], own[keep_r], sa[keep_r]
                if not act.size:
                    break
            start = self.ov_ptr[ptri]
            cnt = self.ov_ptr[ptri + 1] - start
            csum = np.cumsum(cnt)
            pos = np.arange(csum[-1]) + np.repeat(start - (csum - cnt), cnt)
            nb = self.ov_idx[pos]
            ra = np.repeat(act, cnt)
            p1 = Lo + sa[:, None] * W[act]
            p2 = Lo + np.where(own, best[act], sa)[:, None] * W[act]
            # box overlap as one comparison, in float32 with the margin mu outward:
            # the prisms' (lo, -hi) (in list order) against the segments' (hi, -lo)
            seg = np.concatenate([np.maximum(p1, p2) + self.mu,
                                  -(np.minimum(p1, p2) - self.mu)], axis=1).astype(np.float32)
            meet = np.all(self.ov_box6[pos] <= np.repeat(seg, cnt, axis=0), axis=1)
            o_e = np.repeat(own, cnt)
            keep = (nb != np.repeat(ptri, cnt)) & (meet | ~o_e)
            if not o_e.all():
                other = np.flatnonzero(keep & ~o_e)
                ent_s, _ = self._box_clip(Lo, W[ra[other]], self.box_lo[nb[other]],
                                          self.box_hi[nb[other]])
                keep[other] = ent_s <= best[ra[other]]
            consider(ra[keep], self.face_ids[nb[keep]])
            _, s_x = self._box_clip(Lo, W[act], self.box_lo[ptri], self.box_hi[ptri])
            s_x = np.maximum(s_x, cur[act])
            done = best[act] <= s_x
            act = act[~done]
            cur[act] = s_x[~done] + 0.5 * self.mu / wn[act]
        if act.size:   # pragma: no cover - safety net: every face, exactly
            for k in range(0, len(act), 64):
                rr_ = act[k:k + 64]
                rays = np.repeat(rr_, len(self.face_ids))
                consider(rays, np.tile(self.face_ids, len(rr_)))
        r = np.flatnonzero(np.isfinite(best))
        q = R["q0"] + best[r, None] * R["dq"][r]
        return r, best[r], best_f[r], np.column_stack([self.l_ref + best_g[r], q + self.qc])


class Body:
    r"""A moving body to render: a triangle mesh (proper coordinates), a motion, a texture
    and an emission.

    Parameters
    ----------
    mesh : relcourse Mesh, trimesh.Trimesh or (vertices, faces)
        The body in its rest frame: vertices are proper offsets from the reference point
        (the ``xp`` of the core). It needs triangles; both sides of a triangle are seen.
    motion : relcourse.Inertial or relcourse.BornRigid
    texture : callable, optional
        ``texture(xp, normal, face) -> (..., 3)`` linear RGB (:mod:`relcourse.render.textures`);
        default light grey. An :func:`~relcourse.render.image_texture` uses the mesh's UVs
        where a trimesh mesh has them.
    emission : Reflectance, Blackbody or Monochromatic, optional
        Default :class:`~relcourse.render.Reflectance`.
    name : str, optional

    Raises
    ------
    TypeError
        An unsupported motion (only inertial and Born-rigid bodies are rendered exactly).
    RelativityError
        A Born-rigid mesh reaching beyond the pivot (1 + alpha*l <= 0).

    Examples
    --------
    >>> import relcourse as rc
    >>> from relcourse import render as rr, shapes
    >>> b = rr.Body(shapes.cube(1.0, subdivisions=1), rc.Inertial([0.9, 0, 0], a=[0, 4, 0]),
    ...             texture=rr.checker(0.25))
    >>> b.name, len(b.faces), b.texture, b.emission
    ('cube', 48, checker(0.25), Reflectance(light=None, ambient=0.3))
    """

    def __init__(self, mesh, motion, texture=None, emission=None, name=None):
        V, F, uv = _mesh_arrays(mesh)
        if isinstance(motion, Inertial) or isinstance(motion, BornRigid):
            motion.check_points(V)
        else:
            raise TypeError(
                "motion: relcourse.render draws rc.Inertial and rc.BornRigid bodies exactly; "
                f"got {type(motion).__name__}")
        self.motion = motion
        V.setflags(write=False)
        F.setflags(write=False)
        self.vertices, self.faces = V, F
        self.face_normals, self._ok_faces = _face_normals(V, F)
        self.face_normals.setflags(write=False)
        if texture is None:
            texture = solid()
        if not callable(texture):
            raise TypeError(f"texture: must be callable(xp, normal, face); got "
                            f"{type(texture).__name__}")
        if isinstance(texture, ImageTexture) and uv is not None:
            texture = texture.for_mesh(V, F, uv)
        self.texture = texture
        self.emission = _check_emission(Reflectance() if emission is None else emission)
        self.name = name if name is not None else (getattr(mesh, "name", "") or "body")
        self._tracer = None

    def __repr__(self):
        return (f"Body({self.name!r}, {self.motion!r}, {len(self.faces)} faces, "
                f"{self.texture!r}, {self.emission!r})")

    @property
    def tracer(self):
        """The body's BVH: built on first use, and shared by every body with the same mesh
        (inertial) or the same mesh and alpha (Born-rigid): a widget or an animation that
        makes a new Body per frame does not rebuild it."""
        if self._tracer is None:
            inertial = isinstance(self.motion, Inertial)
            h = hashlib.sha1(self.vertices.tobytes())
            h.update(self.faces.tobytes())
            key = (inertial, h.hexdigest(), None if inertial else self.motion.alpha)
            base = _TRACERS.pop(key, None)
            if base is None:
                base = _InertialTracer(self) if inertial else _BornRigidTracer(self)
            _TRACERS[key] = base                      # most recently used last
            while len(_TRACERS) > 8:
                _TRACERS.pop(next(iter(_TRACERS)))
            tracer = copy.copy(base)                  # shares the BVH and the lists
            tracer._set_motion(self.motion)
            self._tracer = tracer
        return self._tracer


def trace(bodies, t_obs, directions, camera_position=(0.0, 0.0, 0.0)):
    """First hits of the lab rays ``directions`` (N, 3) from the event (t_obs, camera).

    Returns
    -------
    Hits
        For the rays that meet a body: the latest emission (smallest ``s``) over all
        bodies.

    Examples
    --------
    >>> import numpy as np, relcourse as rc
    >>> from relcourse import render as rr, shapes
    >>> b = rr.Body(shapes.cube(1.0, subdivisions=1), rc.Inertial([0, 0, 0], a=[0, 5, 0]))
    >>> h = rr.intersections.trace([b], 0.0, np.array([[0.0, 1.0, 0.0], [1.0, 0, 0]]))
    >>> h.idx, h.s                           # ray 0 meets the near face at y = 4.5
    (array([0]), array([4.5]))
    """
    d = np.asarray(directions, dtype=float).reshape(-1, 3)
    origin = np.asarray(camera_position, dtype=float)
    n = len(d)
    parts = []
    for k, body in enumerate(bodies):
        for a in range(0, n, _CHUNK):
            i, sk, fk, xk = body.tracer.trace(origin, float(t_obs), d[a:a + _CHUNK])
            parts.append((i + a, sk, np.full(len(i), k, dtype=np.intp), fk, xk))
    if len(parts) == 1:
        return Hits(*parts[0])
    idx, s, bi, fi, xp = (np.concatenate(c) for c in zip(*parts, strict=True))
    # the latest emission (smallest s) per ray wins
    order = np.lexsort((s, idx))
    idx, s, bi, fi, xp = idx[order], s[order], bi[order], fi[order], xp[order]
    first = np.concatenate([[True], idx[1:] != idx[:-1]]) if len(idx) else np.zeros(0, bool)
    return Hits(idx[first], s[first], bi[first], fi[first], xp[first])


def doppler_at(body, xp, t_em, x_em, d):
    r"""Doppler factor :math:`D = 1/(\gamma(1 + \hat{\mathbf d}\cdot\mathbf v))` (lab frame,
    observer at rest) of the light from proper points ``xp`` emitted at (t_em, x_em) and
    seen in direction ``d`` (towards the source); :math:`1 + \hat{\mathbf d}\cdot\mathbf v`
    is formed without cancellation, as :math:`(1/\gamma^2 + |\hat{\mathbf d}\times\mathbf v|^2)
    /(1 - \hat{\mathbf d}\cdot\mathbf v)` when :math:`\hat{\mathbf d}\cdot\mathbf v < 0`.

    Born-rigid: :math:`v_x = (\alpha t + \gamma_0 v_0)/(\alpha\Delta x + \gamma_0)`,
    :math:`1/\gamma = (1 + \alpha l)/(\alpha\Delta x + \gamma_0)` (the hyperbola through
    the emission event).
    """
    m = body.motion
    if isinstance(m, Inertial):
        v = np.broadcast_to(m.beta, d.shape)
        inv_g2 = np.full(len(d), float(one_minus_beta_squared(m.beta)))
    else:
        X = m.alpha * (x_em[:, 0] - m.x0[0]) + m.gamma0
        vx = (m.alpha * t_em + m.gamma0 * m.v0) / X
        v = np.zeros(d.shape)
        v[:, 0] = vx
        inv_g2 = ((1.0 + m.alpha * xp[:, 0]) / X) ** 2
    c = _dot(d, v)
    cr = _cross(d, v)
    with np.errstate(divide="ignore", invalid="ignore"):
        one_plus = np.where(c < 0, (inv_g2 + _dot(cr, cr)) / (1.0 - c), 1.0 + c)
    return np.sqrt(inv_g2) / one_plus
