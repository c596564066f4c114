r"""The outline of an apparent body on the observer's sky, and circles on the sky.

The *silhouette* (outline) of a body seen from the origin at time ``t_obs`` is the boundary
of the set of sky directions of its apparent surface: the points where the line of sight
is tangent to the apparent surface (the paper's constraint
:math:`\epsilon_{ijk}x^i\,\partial_\theta x^j\,\partial_\phi x^k = 0`, section 2.2).
Penrose (1959) showed that a moving sphere's outline is always a circle on the sky; this
module finds outlines numerically, without assuming that, so the claim can be tested:

- :func:`sphere_silhouette` and the generic :func:`silhouette` (any parametrised surface
  :math:`(u, v)\mapsto` proper offsets, any motion) find outline points as *support
  points*: for each of ``n`` azimuths :math:`\chi` around a centre direction
  :math:`\hat{\mathbf c}`, the surface point whose sky direction reaches farthest along
  :math:`\chi` in the stereographic chart about :math:`\hat{\mathbf c}`. They are
  refined by a safeguarded Newton iteration from the best point of a coarse grid, so the
  outline is exact to rounding (a grid maximum is only good to about 4e-5 of the radius,
  docs/numerics.md).
- :func:`mesh_silhouette`: the contour edges of any triangle mesh (e.g. an apparent cube):
  edges whose two faces face opposite ways as seen from the origin.
- :func:`fit_circle_on_sky`: the best cone through unit vectors (axis, angular radius,
  largest angular deviation).

Why support points lie on the outline: a smooth function of the sky direction that is
maximal over the surface at a point where the surface is not seen edge-on could be
increased by moving on the surface, so the maximum lies where the map from the surface to
the sky is degenerate, i.e. where the line of sight is tangent. Every point of a convex
outline (such as a circle) is the support point of some azimuth. For a non-convex outline
the support points trace its convex hull; use :func:`mesh_silhouette` there.
"""

__all__ = [
    "MeshOutline",
    "fit_circle_on_sky",
    "mesh_silhouette",
    "silhouette",
    "sphere_silhouette",
]

from dataclasses import dataclass

import numpy as np

from . import errors
from .appearance import apparent_position
from .errors import (
    MAX_COORDINATE,
    as_real_array,
    as_real_scalar,
    as_vector3,
    check_count,
    check_positive,
    frozen,
    returned_real_array,
)
from .motion import Inertial, Motion
from .optics import aberrate

_EPS = np.finfo(float).eps

# 9-point stencil for the gradient and Hessian by central differences
_STENCIL = np.array(
    [[0, 0], [1, 0], [-1, 0], [0, 1], [0, -1], [1, 1], [1, -1], [-1, 1], [-1, -1]], dtype=float
)


# ----------------------------------------------------------------------------- circle fit
def _unit_rows(name, directions):
    d = as_real_array(name, directions)
    if d.ndim != 2 or d.shape[1] != 3:
        raise ValueError(f"{name}: must have shape (N, 3); got shape {d.shape}")
    if not np.isfinite(d).all():
        raise ValueError(f"{name}: must be finite (drop NaN rows of invisible points first)")
    big = np.max(np.abs(d), axis=1)
    if np.any(big == 0):
        raise ValueError(f"{name}: zero vectors have no direction")
    d = d / big[:, None]  # scale first: any length from 1e-300 to 1e300 works
    return d / np.linalg.norm(d, axis=1)[:, None]


def _tangent_basis(axis):
    """Two unit vectors completing ``axis`` (..., 3) to an orthonormal basis."""
    axis = np.asarray(axis, dtype=float)
    helper = np.where(
        (np.abs(axis[..., 0]) < 0.6)[..., None], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]
    )
    e1 = np.cross(axis, helper)
    e1 /= np.linalg.norm(e1, axis=-1, keepdims=True)
    return e1, np.cross(axis, e1)


def _angles_from(d, axis):
    """atan2 angle of each row of d from axis."""
    return np.arctan2(np.linalg.norm(np.cross(d, axis), axis=-1), d @ axis)


def fit_circle_on_sky(directions, inside=None):
    r"""Best cone (circle on the sky) through a set of directions.

    Finds the unit axis :math:`\hat{\mathbf a}` and half-angle :math:`\omega` minimising
    :math:`\sum_i(\psi_i - \omega)^2`, with :math:`\psi_i` the angle of direction i from the
    axis. It starts from the least-squares plane :math:`\hat{\mathbf a}\cdot\hat{\mathbf u}_i
    = \cos\omega` through the unit vectors (exact for points on a cone) and refines with
    Gauss-Newton on the angles.

    Parameters
    ----------
    directions : array_like, shape (N, 3)
        N >= 3 nonzero vectors (normalised here), not all equal.
    inside : array_like, shape (3,), optional
        A direction known to lie inside the circle (e.g. towards the body). A circle is
        the same as the circle of radius :math:`\pi-\omega` about :math:`-\hat{\mathbf a}`;
        by default the axis with :math:`\omega \le \pi/2` is returned.

    Returns
    -------
    axis : numpy.ndarray, shape (3,)
        Unit axis.
    angular_radius : float
        Half-angle :math:`\omega` in radians.
    max_deviation : float
        :math:`\max_i|\psi_i - \omega|` in radians (0 for points exactly on a circle).

    Notes
    -----
    The paper's eq. (cone), :math:`\mathbf x\cdot\hat\varphi/|\mathbf x| = \cos\omega`,
    with the half-angle of the paper's eq. (21) cone being
    :math:`\arccos(\cos\omega/|\varphi|)` (erratum 12). Angles are computed with
    ``atan2``, good to about 1e-16 rad even for tiny circles.

    Examples
    --------
    >>> import numpy as np, relcourse as rc
    >>> chi = np.linspace(0, 2 * np.pi, 7)[:-1]
    >>> w = 0.3                                        # a cone of half-angle 0.3 about z
    >>> d = np.stack([np.sin(w) * np.cos(chi), np.sin(w) * np.sin(chi),
    ...               np.full(6, np.cos(w))], axis=1)
    >>> axis, radius, dev = rc.fit_circle_on_sky(d)
    >>> axis.round(12) + 0.0, round(radius, 12), dev < 1e-15
    (array([0., 0., 1.]), 0.3, True)
    """
    d = _unit_rows("directions", directions)
    if d.shape[0] < 3:
        raise ValueError(f"directions: need at least 3 directions; got {d.shape[0]}")
    centroid = d.mean(axis=0)
    spread = d - centroid
    _, sv, vt = np.linalg.svd(spread, full_matrices=False)
    if sv[1] <= 1e-14 * max(1.0, sv[0]):
        raise ValueError(
            "directions: need at least 3 distinct, non-coincident directions to define a circle"
        )
    axis = vt[-1]
    c = centroid @ axis  # the plane u . axis = c holds the points
    if inside is not None:
        ref = as_vector3("inside", inside)
        flip = ref @ axis < c * np.linalg.norm(ref)  # inside: the side beyond the plane
    else:
        flip = c < 0
    if flip:
        axis = -axis
    psi = _angles_from(d, axis)
    omega = psi.mean()
    # Gauss-Newton on (axis tilt a, b; omega): r_i = psi_i - omega
    for _ in range(50):
        e1, e2 = _tangent_basis(axis)
        psi = _angles_from(d, axis)
        s = np.sin(psi)
        s = np.where(s > 1e-300, s, 1e-300)
        J = np.stack([-(d @ e1) / s, -(d @ e2) / s, -np.ones_like(psi)], axis=1)
        r = psi - omega
        step, *_ = np.linalg.lstsq(J, -r, rcond=None)
        new = axis + step[0] * e1 + step[1] * e2
        axis = new / np.linalg.norm(new)
        omega = omega + step[2]
        if np.max(np.abs(step)) <= 4 * _EPS:
            break
    psi = _angles_from(d, axis)
    omega = float(psi.mean())  # the least-squares radius for the final axis
    return axis, omega, float(np.max(np.abs(psi - omega)))


# ----------------------------------------------------------------------------- support points
def _stereo(x, c0, e1, e2):
    """Stereographic chart about c0 of the directions of points x (..., 3): (..., 2)."""
    r = np.linalg.norm(x, axis=-1)
    d = x / r[..., None]
    den = 0.5 * np.sum((d + c0) ** 2, axis=-1)  # = 1 + d.c0 without cancellation
    return np.stack([d @ e1, d @ e2], axis=-1) / den[..., None], den


class _Chart:
    """Local coordinates on a surface: base points + 2D displacements -> proper offsets."""

    def points(self, base, st):  # pragma: no cover - interface
        raise NotImplementedError

    def rebase(self, base, st):  # pragma: no cover - interface
        raise NotImplementedError


class _SphereChart(_Chart):
    """Sphere of proper radius r about c: base = unit normals, st = tangent displacement."""

    h = 1e-4
    max_step = 0.5
    scale = 1.0

    def __init__(self, centre, radius):
        self.centre, self.radius = centre, radius

    def _normals(self, base, st):
        e1, e2 = _tangent_basis(base)
        nrm = base[..., None, :] + st[..., 0:1] * e1[..., None, :] + st[..., 1:2] * e2[..., None, :]
        return nrm / np.linalg.norm(nrm, axis=-1, keepdims=True)

    def points(self, base, st):
        return self.centre + self.radius * self._normals(base, st)

    def rebase(self, base, st):
        return self._normals(base, st[:, None, :])[:, 0, :]


class _ParamChart(_Chart):
    """A user surface (u, v) -> proper offsets; base = (u, v), st = (du, dv)."""

    def __init__(self, surface, u_range, v_range, clip):
        self.surface = surface
        self.clip = clip
        self.lo = np.array([u_range[0], v_range[0]], dtype=float)
        self.hi = np.array([u_range[1], v_range[1]], dtype=float)
        span = self.hi - self.lo
        self.h = 1e-4 * span
        self.max_step = 0.25 * span
        self.scale = span

    def points(self, base, st):
        uv = base[..., None, :] + st
        raw = self.surface(uv[..., 0].copy(), uv[..., 1].copy())
        out = returned_real_array("surface", raw, "proper offsets of shape (..., 3)")
        if out.shape != (*uv.shape[:-1], 3):
            raise ValueError(
                f"surface: must return proper offsets of shape (..., 3) for u, v of shape "
                f"{uv.shape[:-1]}; got shape {out.shape}"
            )
        if not np.isfinite(out).all():
            raise ValueError("surface: returned NaN or infinite proper offsets")
        return out

    def rebase(self, base, st):
        return np.clip(base + st, self.lo, self.hi) if self.clip else base + st


def _objective(motion, t_obs, method, chart, base, st, frame, chi):
    """f = e_chi . stereo(direction(x_app)) at base + st; NaN (invisible) -> -inf."""
    c0, e1, e2 = frame
    x = apparent_position(motion, chart.points(base, st), t_obs, method=method)
    s, den = _stereo(x, c0, e1, e2)
    f = np.cos(chi)[:, None] * s[..., 0] + np.sin(chi)[:, None] * s[..., 1]
    return np.where(np.isfinite(f), f, -np.inf), x, den


def _refine(motion, t_obs, method, chart, base, frame, chi, max_iter=100, tol=1e-10):
    """Safeguarded Newton ascent of f_chi on the surface, vectorised over azimuths."""
    k = base.shape[0]
    h = np.broadcast_to(np.asarray(chart.h, dtype=float), (2,))
    max_step = np.broadcast_to(np.asarray(chart.max_step, dtype=float), (2,))
    done = np.zeros(k, dtype=bool)
    for _ in range(max_iter):
        act = np.flatnonzero(~done)
        if act.size == 0:
            break
        b = base[act]
        F, _, _ = _objective(motion, t_obs, method, chart, b, _STENCIL * h, frame, chi[act])
        f0 = F[:, 0]
        g = np.stack([(F[:, 1] - F[:, 2]) / (2 * h[0]), (F[:, 3] - F[:, 4]) / (2 * h[1])], 1)
        H11 = (F[:, 1] - 2 * f0 + F[:, 2]) / h[0] ** 2
        H22 = (F[:, 3] - 2 * f0 + F[:, 4]) / h[1] ** 2
        H12 = (F[:, 5] - F[:, 6] - F[:, 7] + F[:, 8]) / (4 * h[0] * h[1])
        good = np.isfinite(F).all(axis=1)
        det = H11 * H22 - H12**2
        negdef = good & (H11 < 0) & (det > 0)
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            newton = -np.stack([H22 * g[:, 0] - H12 * g[:, 1], H11 * g[:, 1] - H12 * g[:, 0]], 1)
            newton = newton / det[:, None]
        # outside the concave region (or with invisible neighbours): a gradient step
        gstep = np.where(np.isfinite(g), g, 0.0) * (0.1 * max_step / np.maximum(
            np.abs(np.where(np.isfinite(g), g, 0.0)).max(axis=1, keepdims=True), 1e-300))
        step = np.where(negdef[:, None] & np.isfinite(newton), newton, gstep)
        over = np.max(np.abs(step) / max_step, axis=1)
        step = step / np.maximum(over, 1.0)[:, None]
        # backtracking: accept the first halving that does not decrease f (to rounding)
        accepted = np.zeros(act.size, dtype=bool)
        gain = np.zeros(act.size)
        for _ in range(40):
            todo = np.flatnonzero(~accepted)
            if todo.size == 0:
                break
            fn, _, _ = _objective(
                motion, t_obs, method, chart, b[todo], step[todo][:, None, :], frame,
                chi[act][todo],
            )
            ok = fn[:, 0] >= f0[todo] - 8 * _EPS * np.abs(f0[todo])
            accepted[todo[ok]] = True
            gain[todo[ok]] = fn[ok, 0] - f0[todo[ok]]
            step[todo[~ok]] *= 0.5
        step[~accepted] = 0.0
        base[act] = chart.rebase(b, step)
        size = np.max(np.abs(step) / chart.scale, axis=1)
        # converged: a tiny step, or a small one that no longer changes f beyond rounding
        # (gradient noise ~ eps f / h moves a flat maximum by more than tol)
        stalled = (size <= 1e-6) & (gain <= 8 * _EPS * np.abs(f0))
        done[act[(size <= tol) | stalled | ~accepted]] = True
    if not done.all():
        raise RuntimeError(
            f"silhouette: the support-point refinement did not converge for "
            f"{int((~done).sum())} of {k} azimuths in {max_iter} iterations"
        )
    return base


def _support(motion, t_obs, method, chart, grid_base, c0, n):
    """Support points for n azimuths about c0, from the best of ``grid_base``."""
    e1, e2 = _tangent_basis(c0)
    frame = (c0, e1, e2)
    chi = 2 * np.pi * np.arange(n) / n
    x = apparent_position(motion, _grid_points(chart, grid_base), t_obs, method=method)
    vis = np.isfinite(x).all(axis=-1)
    if not vis.any():
        raise ValueError("t_obs: no point of the surface is visible at this observation time")
    s, den = _stereo(x[vis], c0, e1, e2)
    if np.min(den) < 1e-6:
        raise ValueError(
            "centre_direction: the surface's image on the sky reaches the direction opposite "
            "the centre direction (observer too close to the surface, or a bad centre)"
        )
    F = np.cos(chi)[:, None] * s[None, :, 0] + np.sin(chi)[:, None] * s[None, :, 1]
    start = grid_base[vis][np.argmax(F, axis=1)].copy()
    base = _refine(motion, t_obs, method, chart, start, frame, chi)
    xp = chart.points(base, np.zeros((n, 1, 2)))[:, 0, :]
    x_app = apparent_position(motion, xp, t_obs, method=method)
    return x_app, xp


def _grid_points(chart, grid_base):
    return chart.points(grid_base, np.zeros((grid_base.shape[0], 1, 2)))[:, 0, :]


def _check_motion(motion):
    if not isinstance(motion, Motion):
        raise TypeError(f"motion: must be a relcourse Motion; got {type(motion).__name__}")


def _time(t_obs):
    return as_real_scalar("t_obs", t_obs, limit=MAX_COORDINATE)


#: Caps of the outline's sizes: outline points and starting-grid points.
MAX_OUTLINE_POINTS = 100_000
MAX_GRID_POINTS = 1_000_000


def _outline(motion, t, method, chart, grid_base, c0, n, return_points):
    n = check_count("n", n, 8, MAX_OUTLINE_POINTS)
    # pass 1: a rough outline in the chart about c0 (-c0 must be outside the image);
    # pass 2: about the axis of the cone through it, for evenly spaced azimuths
    x1, _ = _support(motion, t, method, chart, grid_base, c0, 16)
    axis, w, _ = fit_circle_on_sky(x1)
    if _angles_from(-c0[None], axis)[0] <= w:  # the cone's inside must not hold -c0
        axis = -axis
    x_app, xp = _support(motion, t, method, chart, grid_base, axis, int(n))
    d = x_app / np.linalg.norm(x_app, axis=-1, keepdims=True)
    if return_points:
        return d, x_app, xp
    return d


def _fibonacci_sphere(k):
    i = np.arange(k) + 0.5
    z = 1 - 2 * i / k
    phi = np.pi * (1 + 5**0.5) * i
    rho = np.sqrt(1 - z * z)
    return np.stack([rho * np.cos(phi), rho * np.sin(phi), z], axis=1)


def sphere_silhouette(
    motion, centre, radius, t_obs, n=360, method="auto", centre_direction=None,
    return_points=False,
):
    r"""Outline on the sky of a sphere carried by ``motion``, found numerically.

    The sphere is the set of proper offsets :math:`\mathbf c + r\hat{\mathbf m}`
    (:math:`\hat{\mathbf m}` any unit vector). For each azimuth
    :math:`\chi_j = 2\pi j/n` around a centre direction, the outline point maximises

    .. math:: f_\chi = \frac{(\hat{\mathbf d}\cdot\hat{\mathbf e}_1)\cos\chi
              + (\hat{\mathbf d}\cdot\hat{\mathbf e}_2)\sin\chi}{1 + \hat{\mathbf d}\cdot
              \hat{\mathbf c}},\qquad \hat{\mathbf d} = \frac{\mathbf x_{app}}{|\mathbf
              x_{app}|}

    over the sphere (the stereographic coordinate along :math:`\chi`), by Newton's
    method in a tangent chart of :math:`\hat{\mathbf m}` from the best of 600 starting
    points. The centre direction is refined once (the axis of a 16-point first pass), so
    the outline points are evenly spaced in azimuth about the circle's axis.

    Parameters
    ----------
    motion : relcourse.Motion
        E.g. ``rc.Inertial(beta, a)``.
    centre : array_like, shape (3,)
        Proper offset of the sphere's centre (in the body's rest frame).
    radius : float
        Proper radius, > 0.
    t_obs : float
        One observation time.
    n : int, optional
        Number of outline points, >= 8.
    method : {"auto", "exact", "solve"}
        Passed to :func:`relcourse.apparent_position`.
    centre_direction : array_like, shape (3,), optional
        Centre of the first pass's stereographic chart: its opposite direction must not
        be covered by the sphere's image. Default: for :class:`~relcourse.Inertial`, the
        antipode of where the rest-frame direction opposite the centre is seen (outside
        the image, since aberration maps the sky one-to-one), which works even when the
        image covers most of the sky; for other motions, the apparent centre.
    return_points : bool, optional
        Also return the apparent positions and proper offsets of the outline points.

    Returns
    -------
    numpy.ndarray, shape (n, 3)
        Unit sky directions of the outline, ordered by azimuth about the fitted axis. (The
        image of a fast sphere receding close by can cover more than a hemisphere: pass
        ``inside=`` to :func:`fit_circle_on_sky` to get its radius > pi/2.) With
        ``return_points``,
        ``(directions, x_app, xp)``.

    Raises
    ------
    ValueError
        If ``radius <= 0``, ``n < 8``, or the observer is inside the sphere at ``t_obs``
        (tested exactly for inertial motion, by the winding number of the apparent
        surface otherwise).

    Notes
    -----
    The outline is where the paper's constraint (its eq. constraint,
    :math:`\epsilon_{ijk}x^i\partial_\theta x^j\partial_\phi x^k = 0`) holds, on the convex
    hull of the image. Penrose (1959; the paper's section 2.2, eqs. 18-21) predicts a circle:
    check it with :func:`fit_circle_on_sky`. The result is exact to about 1e-15 rad, far
    better than the maximum over a grid (4e-5 of the radius on 120x240, docs/numerics.md).

    Examples
    --------
    >>> import numpy as np, relcourse as rc
    >>> m = rc.Inertial([0.0, 0, 0], a=[2.0, 0, 2.0])         # the paper's fig. 9, at rest
    >>> d = rc.sphere_silhouette(m, [0, 0, 0], 1.0, t_obs=0.0, n=32)
    >>> axis, w, dev = rc.fit_circle_on_sky(d)
    >>> float(np.cos(w)), float(np.sqrt(7) / (2 * np.sqrt(2))), dev < 1e-12
    (0.935414..., 0.935414..., True)
    """
    _check_motion(motion)
    t = _time(t_obs)
    c = as_vector3("centre", centre)
    try:
        r = check_positive("radius", radius)
    except ValueError as exc:  # a degenerate shape parameter: plain ValueError
        raise ValueError(str(exc)) from None
    chart = _SphereChart(c, r)
    grid = _fibonacci_sphere(600)
    c0 = None
    if centre_direction is not None:
        c0 = as_vector3("centre_direction", centre_direction)
    if isinstance(motion, Inertial):
        # The observer is inside the apparent ball iff a ball point is at the origin at
        # lab time t_obs (then its emission event is the observation event). Invert
        # xp -> a + xp_perp + xp_par/gamma + beta t at x = 0: xp0, the proper offset of the
        # observer in the body's rest frame.
        q = -(motion.a + motion.beta * t)
        b2 = motion.beta @ motion.beta
        q_par = motion.beta * ((q @ motion.beta) / b2) if b2 > 0 else 0.0 * q
        xp0 = q + (motion.gamma - 1.0) * q_par
        dist = np.linalg.norm(c - xp0)
        if not dist > r:
            raise ValueError(
                f"radius: the observer is inside (or on) the sphere at t_obs (its proper "
                f"distance from the centre is {dist:.6g} <= radius {r:.6g}); the outline "
                "is not defined"
            )
        if c0 is None:
            # A starting chart only (no result depends on it): photons from the rest-frame
            # direction opposite the centre travel along +(c - xp0); their lab direction,
            # aberrate(...), is seen at -aberrate(...), which is outside the image because
            # aberration maps the sky one-to-one. Use its antipode as the chart's centre.
            c0 = aberrate((c - xp0) / dist, motion.beta)
    else:
        # Any motion: the observer is inside iff the apparent surface winds around the
        # origin (its solid angle seen from the origin is 4 pi, not 0).
        th, ph = np.meshgrid(np.linspace(0, np.pi, 33), np.linspace(0, 2 * np.pi, 65),
                             indexing="ij")
        m_hat = np.stack([np.sin(th) * np.cos(ph), np.sin(th) * np.sin(ph), np.cos(th)], -1)
        xs = apparent_position(motion, c + r * m_hat, t, method=method)
        if np.isfinite(xs).all() and abs(_winding_number(xs)) > 0.5:
            raise ValueError(
                "radius: the observer is inside (or on) the apparent sphere at t_obs; the "
                "outline is not defined"
            )
    if c0 is None:
        c0 = apparent_position(motion, c, t, method=method)
        if not np.isfinite(c0).all():
            raise ValueError("centre: the sphere's centre is not visible at t_obs")
    nc = np.linalg.norm(c0)
    if nc == 0:
        raise ValueError("centre_direction: must be a nonzero direction")
    return _outline(motion, t, method, chart, grid, c0 / nc, n, return_points)


def _winding_number(grid):
    """Solid angle / 4 pi of a closed surface given on a (u, v) grid (..., 3) about the
    origin: +-1 if the origin is inside, 0 if outside (Van Oosterom & Strackee 1983)."""
    a, b, c, d = grid[:-1, :-1], grid[1:, :-1], grid[1:, 1:], grid[:-1, 1:]
    total = 0.0
    for p, q, w in ((a, b, c), (a, c, d)):
        lp, lq, lw = (np.linalg.norm(x, axis=-1) for x in (p, q, w))
        num = np.einsum("...i,...i->...", p, np.cross(q, w))
        den = (lp * lq * lw + np.einsum("...i,...i->...", p, q) * lw
               + np.einsum("...i,...i->...", p, w) * lq + np.einsum("...i,...i->...", q, w) * lp)
        total += float(np.sum(2 * np.arctan2(num, den)))
    return total / (4 * np.pi)


def silhouette(
    surface, motion, t_obs, u_range=(0.0, np.pi), v_range=(0.0, 2 * np.pi), n=360,
    grid=(40, 80), clip=True, method="auto", centre_direction=None, return_points=False,
):
    r"""Outline on the sky of a parametrised surface carried by ``motion``.

    The generic form of :func:`sphere_silhouette`: ``surface(u, v)`` gives proper offsets,
    the starting points are a ``grid`` over ``u_range`` x ``v_range``, and the Newton
    refinement works in (u, v). Every returned point lies on the outline's convex hull
    (its support point for one azimuth).

    Parameters
    ----------
    surface : callable
        ``surface(u, v) -> (..., 3)`` proper offsets, vectorised over arrays ``u, v``; it is
        evaluated up to 1e-4 of the range beyond the ranges (finite differences).
    motion : relcourse.Motion
    t_obs : float
    u_range, v_range : (float, float), optional
        Parameter ranges (default: the polar and azimuthal angle of a sphere).
    n : int, optional
        Number of outline points, >= 8.
    grid : (int, int), optional
        Starting grid in (u, v).
    clip : bool, optional
        Keep (u, v) inside the ranges (right for an open surface, whose rim can bound its
        image). For a closed surface whose formula continues smoothly beyond the ranges
        (a sphere through its poles, a torus), pass ``clip=False``: clipping at a
        coordinate pole stops the refinement short of the true outline point there.
    method : {"auto", "exact", "solve"}
    centre_direction : array_like, shape (3,), optional
        A sky direction inside the outline; default the mean direction of the grid points.
    return_points : bool, optional
        Also return ``x_app`` and the proper offsets of the outline points.

    Returns
    -------
    numpy.ndarray, shape (n, 3)
        Unit sky directions, ordered by azimuth (or ``(directions, x_app, xp)``).

    Notes
    -----
    The paper's eq. (constraint) solved by maximisation; see the module docstring. With
    ``clip=True`` the support point is taken on the parameter boundary if the maximum
    lies outside the ranges. The default centre direction must not have the image on its
    far side; for a very large image (an observer close to a fast body) pass one.

    Examples
    --------
    >>> import numpy as np, relcourse as rc
    >>> def ellipsoid(u, v):             # semi-axes 2, 1, 1 in the rest frame
    ...     return np.stack([2 * np.sin(u) * np.cos(v), np.sin(u) * np.sin(v),
    ...                      np.cos(u)], axis=-1)
    >>> from relcourse.silhouette import silhouette
    >>> m = rc.Inertial([0.0, 0.6, 0.0], a=[0, 0, 5.0])
    >>> d = silhouette(ellipsoid, m, t_obs=0.0, n=64, clip=False)
    >>> bool(rc.fit_circle_on_sky(d)[2] > 1e-3)      # an ellipsoid: not a circle
    True
    """
    _check_motion(motion)
    t_obs = _time(t_obs)
    if not callable(surface):
        raise TypeError(f"surface: must be a callable (u, v) -> points; got {surface!r}")
    ranges = []
    for name, rng in (("u_range", u_range), ("v_range", v_range)):
        arr = as_real_array(name, rng)
        if arr.shape != (2,) or not (np.all(np.isfinite(arr)) and arr[1] > arr[0]):
            raise ValueError(f"{name}: must be (low, high) with finite low < high; got {rng!r}")
        ranges.append(tuple(float(x) for x in arr))
    u_range, v_range = ranges
    try:
        gu, gv = grid
    except (TypeError, ValueError):
        raise ValueError(f"grid: must be a pair (n_u, n_v); got {grid!r}") from None
    gu = check_count("grid", gu, 3)
    gv = check_count("grid", gv, 3)
    errors.check_size("grid", gu * gv, MAX_GRID_POINTS, what="starting points")
    chart = _ParamChart(surface, u_range, v_range, bool(clip))
    uu, vv = np.meshgrid(
        np.linspace(u_range[0], u_range[1], gu), np.linspace(v_range[0], v_range[1], gv),
        indexing="ij",
    )
    base = np.stack([uu.ravel(), vv.ravel()], axis=1)
    if centre_direction is None:
        xs = apparent_position(motion, _grid_points(chart, base), t_obs, method=method)
        xs = xs[np.isfinite(xs).all(axis=-1)]
        if xs.size == 0:
            raise ValueError("t_obs: no point of the surface is visible at this time")
        c0 = (xs / np.linalg.norm(xs, axis=-1, keepdims=True)).mean(axis=0)
    else:
        c0 = as_vector3("centre_direction", centre_direction)
    nc = np.linalg.norm(c0)
    if not nc > 0:
        raise ValueError("centre_direction: must be a nonzero direction")
    return _outline(motion, t_obs, method, chart, base, c0 / nc, n, return_points)


# ----------------------------------------------------------------------------- meshes
def _weld(V, F, rel):
    """Map each face index to the lowest index of its group of coincident vertices."""
    used = np.unique(F)
    P = V[used]
    extent = float(np.max(np.ptp(P, axis=0))) or 1.0
    keys = np.round((P - P.min(axis=0)) / (rel * extent))
    _, first, inv = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    canon = np.arange(V.shape[0])
    canon[used] = used[first][inv.ravel()]
    return canon[F]


@dataclass(frozen=True, eq=False)
class MeshOutline:
    """Contour edges of a triangle mesh as seen from the origin.

    An immutable value: the arrays are read-only copies; outlines with equal arrays are
    equal.

    Attributes
    ----------
    edges : numpy.ndarray of int, shape (E, 2)
        Vertex index pairs (sorted within each pair) of the contour edges.
    vertices : numpy.ndarray of int, shape (K,)
        The distinct vertex indices on those edges.
    directions : numpy.ndarray, shape (K, 3)
        Unit sky directions of those vertices.
    boundary : numpy.ndarray of bool, shape (E,)
        True for edges that bound the mesh (one face only) rather than fold over.
    """

    edges: np.ndarray
    vertices: np.ndarray
    directions: np.ndarray
    boundary: np.ndarray

    def __post_init__(self):
        for name, dtype in (("edges", np.intp), ("vertices", np.intp),
                            ("directions", float), ("boundary", bool)):
            object.__setattr__(self, name, frozen(np.array(getattr(self, name), dtype=dtype)))

    def __eq__(self, other):
        if type(other) is not type(self):
            return NotImplemented
        return all(np.array_equal(getattr(self, k), getattr(other, k))
                   for k in ("edges", "vertices", "directions", "boundary"))

    def __hash__(self):
        return hash(tuple(getattr(self, k).tobytes()
                          for k in ("edges", "vertices", "directions", "boundary")))

    def __reduce__(self):
        return (MeshOutline, tuple(np.array(getattr(self, k))
                                   for k in ("edges", "vertices", "directions", "boundary")))


def mesh_silhouette(mesh, faces=None, include_boundary=True, weld=1e-9):
    r"""Contour (silhouette) edges of a triangle mesh seen from the origin.

    An edge (i, j) shared by two triangles with third vertices k and l is on the contour
    when the two faces face opposite ways as seen from the origin, i.e. when k and l lie
    on the same side of the plane through the origin, :math:`\mathbf v_i` and
    :math:`\mathbf v_j`:

    .. math:: \operatorname{sign}\det[\mathbf v_i, \mathbf v_j, \mathbf v_k]
              = \operatorname{sign}\det[\mathbf v_i, \mathbf v_j, \mathbf v_l]

    This test does not depend on how the faces are oriented. Coincident vertices (the seam
    and poles of a (theta, phi) sphere grid) are welded first, so that a seam is not taken
    for a rim.

    Parameters
    ----------
    mesh : Mesh-like or array_like
        An object with ``.vertices`` (N, 3) and ``.faces`` (F, 3), such as the
        ``ApparentMesh`` of :func:`relcourse.apparent`; or the (N, 3) vertices themselves,
        with ``faces`` given. Vertices are apparent positions; faces with a NaN vertex (not
        yet visible) are ignored.
    faces : array_like of int, shape (F, 3), optional
    include_boundary : bool, optional
        Also return edges with only one (visible) face: the rim of an open surface.
    weld : float, optional
        Vertices closer than ``weld`` times the mesh's extent count as one (0: no welding).
        Returned indices are the lowest index of each welded group.

    Returns
    -------
    MeshOutline

    Notes
    -----
    The discrete form of the paper's constraint (section 2.2): along a contour edge the
    line of sight grazes the surface. For a moving cube the outline is not a circle
    (compare :func:`fit_circle_on_sky`), unlike a sphere's.

    Examples
    --------
    >>> import numpy as np, relcourse as rc
    >>> v = np.array([[5.0, -1, -1], [5, 1, -1], [5, 0, 1], [7, 0, 0]])  # a tetrahedron
    >>> f = np.array([[0, 1, 2], [0, 3, 1], [1, 3, 2], [2, 3, 0]])
    >>> rc.mesh_silhouette(v, f).edges.tolist()     # the near face's rim
    [[0, 1], [0, 2], [1, 2]]
    """
    if faces is None:
        if not (hasattr(mesh, "vertices") and hasattr(mesh, "faces")):
            raise ValueError("mesh: needs .vertices and .faces, or pass faces=...")
        verts, faces = mesh.vertices, mesh.faces
    else:
        verts = mesh
    V = as_real_array("vertices", verts)
    if V.ndim != 2 or V.shape[1] != 3:
        raise ValueError(f"vertices: must have shape (N, 3); got shape {V.shape}")
    if faces is None:
        raise ValueError("faces: the mesh has no triangle faces; a contour needs faces")
    F = np.asarray(faces)
    if F.ndim != 2 or F.shape[1] != 3 or not np.issubdtype(F.dtype, np.integer):
        raise ValueError(f"faces: must be an integer array of shape (F, 3); got {F.shape}")
    if F.size and (F.min() < 0 or F.max() >= V.shape[0]):
        raise ValueError(f"faces: indices must be in [0, {V.shape[0]}); got {F.min()}..{F.max()}")
    if np.isinf(V).any():
        raise ValueError("vertices: must be finite (NaN marks a vertex not yet visible)")
    F = F[np.isfinite(V[F]).all(axis=(1, 2))]
    if F.shape[0] == 0:
        raise ValueError("mesh: no visible faces")
    weld = as_real_scalar("weld", weld, error=ValueError)
    if not weld >= 0:
        raise ValueError(f"weld: must be >= 0; got {weld!r}")
    big = float(np.nanmax(np.abs(V)))
    if big > 0:
        V = V / big  # one positive factor: every orientation test below is unchanged
    if weld:
        F = _weld(V, F, float(weld))
        F = F[(F[:, 0] != F[:, 1]) & (F[:, 1] != F[:, 2]) & (F[:, 2] != F[:, 0])]
    # each face contributes its three edges with the opposite vertex
    e = np.concatenate([F[:, [0, 1, 2]], F[:, [1, 2, 0]], F[:, [2, 0, 1]]])
    i, j, k = np.minimum(e[:, 0], e[:, 1]), np.maximum(e[:, 0], e[:, 1]), e[:, 2]
    side = np.sign(np.einsum("ij,ij->i", np.cross(V[i], V[j]), V[k]))
    n_v = np.int64(V.shape[0])
    codes, inverse, counts = np.unique(
        i.astype(np.int64) * n_v + j, return_inverse=True, return_counts=True
    )
    keys = np.stack([codes // n_v, codes % n_v], axis=1)
    inverse = inverse.ravel()
    smin = np.full(keys.shape[0], 2.0)
    smax = np.full(keys.shape[0], -2.0)
    np.minimum.at(smin, inverse, side)
    np.maximum.at(smax, inverse, side)
    fold = (counts >= 2) & (smin * smax >= 0) & ((smin != 0) | (smax != 0))
    rim = counts == 1
    keep = fold | (rim & include_boundary)
    edges = keys[keep].astype(np.intp)
    verts_on = np.unique(edges)
    dirs = V[verts_on] / np.linalg.norm(V[verts_on], axis=-1, keepdims=True)
    return MeshOutline(edges=edges, vertices=verts_on, directions=dirs, boundary=rim[keep])
