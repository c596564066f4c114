r"""What the observer at the origin sees: emission events on the past light cone.

The light that reaches the observer (at rest at the origin) at time ``t_obs`` left a body
point at the emission time :math:`t_{em} < t_{obs}` with

.. math:: t_{obs} - t_{em} = |\mathbf x(t_{em})| ,

i.e. where the point's worldline crosses the observer's past light cone. The point is
*seen* at its lab position at that moment, the *apparent position*. Every function here
takes a motion (:class:`~relcourse.Inertial`, :class:`~relcourse.BornRigid`, or your own
:class:`~relcourse.Motion`), proper offsets ``xp`` of shape (..., 3) and observation times
``t_obs`` that broadcast with ``xp[..., 0]``.

``method`` selects the route: ``"auto"`` (the default) uses the motion's exact closed form
when it has one and the root finder otherwise; ``"exact"`` insists on the closed form;
``"solve"`` always uses a vectorised safeguarded Newton iteration on the light-cone
residual in the delay :math:`\tau = t_{obs} - t_{em}`,
:math:`h(\tau) = \tau - |\mathbf x(t_{obs} - \tau)|` (strictly increasing). For your own
motion it needs only ``position`` and ``velocity``, and its accuracy is then limited by the
condition number :math:`1/(1 - \mathbf n\cdot\mathbf v)` of the problem: when its error
bound would exceed ``1e-8`` of the scale (a point approaching at nearly c) it raises
:class:`~relcourse.RelativityError` instead of returning a number without 8 correct
digits. The library's motions give it a residual without that cancellation
(docs/numerics.md), so for them ``"solve"`` is as accurate as the closed form.

Points that are not yet visible (behind a visibility horizon, see
:class:`~relcourse.BornRigid`) give NaN in the results and False in :func:`visible`.
"""

__all__ = [
    "apparent_position",
    "apparent_separation",
    "apparent_velocity",
    "doppler_factor",
    "emission_event",
    "emission_time",
    "visible",
]

import numpy as np

from .errors import as_points, as_real_array, as_times, broadcast_checked
from .motion import (
    EmissionEvent,
    Motion,
    _check_conditioning,
    _check_resolved,
    _solve_delay,
    one_minus_n_dot_v,  # noqa: F401  (re-exported for compatibility)
)

_METHODS = ("auto", "exact", "solve")


def _check_motion(motion):
    if not isinstance(motion, Motion):
        raise TypeError(
            f"motion: must be a relcourse Motion (Inertial, BornRigid, Worldline, ...); "
            f"got {type(motion).__name__}"
        )


def _prepare(motion, xp, t_obs):
    _check_motion(motion)
    xp = motion.check_points(xp)
    t_b, xp_b = as_times("t_obs", t_obs, xp)
    # Materialise broadcast views only when broadcasting happened (no copy otherwise).
    xp = xp_b if xp_b.shape == xp.shape else np.array(xp_b)
    t_obs = np.array(t_b)
    return xp, t_obs


def _visible_mask(motion, xp, t_obs):
    fv = motion.first_visible(xp)
    label = f"{type(motion).__name__}.first_visible"
    arr = as_real_array(label, fv)
    try:
        arr = np.broadcast_to(arr, t_obs.shape)
    except ValueError:
        raise ValueError(
            f"{label} returned shape {arr.shape}; it must return shape {xp.shape[:-1]}"
        ) from None
    if np.isnan(arr).any():
        raise ValueError(f"{label} returned NaN; use -inf for 'always visible'")
    return t_obs > arr


def _solve_event(motion, xp, t_obs):
    """emission data by the solver, for the visible points (NaN for the others)."""
    vis = _visible_mask(motion, xp, t_obs)
    shape = t_obs.shape
    t_em = np.full(shape, np.nan)
    x_em = np.full((*shape, 3), np.nan)
    v_em = np.full((*shape, 3), np.nan)
    omnv = np.full(shape, np.nan)
    gam = np.full(shape, np.nan)
    idx = np.flatnonzero(vis.reshape(-1))
    if idx.size:
        P = xp.reshape(-1, 3)[idx]
        T = t_obs.reshape(-1)[idx]
        problem = motion._delay_problem(P, T)
        tau, bound = _solve_delay(problem)
        _check_conditioning(motion, bound, tau, T, P)
        te, x, v, om, g = problem.event(tau)
        _check_resolved(motion, om, T, P)
        t_em.reshape(-1)[idx] = te
        x_em.reshape(-1, 3)[idx] = x
        v_em.reshape(-1, 3)[idx] = v
        omnv.reshape(-1)[idx] = om
        gam.reshape(-1)[idx] = g
    return EmissionEvent._raw(t_obs, t_em, x_em, v_em, omnv, gam, vis)


def _emission(motion, xp, t_obs, method):
    """The emission data as an event whose arrays are fresh and writable (internal)."""
    if method not in _METHODS:
        raise ValueError(f"method: must be one of {_METHODS}; got {method!r}")
    xp, t_obs = _prepare(motion, xp, t_obs)
    if method == "exact" and not motion.has_closed_form:
        raise ValueError(
            f"method: {type(motion).__name__} has no closed form; use method='solve'"
        )
    if method != "solve" and motion.has_closed_form:
        return motion._emission_exact(xp, t_obs)
    return _solve_event(motion, xp, t_obs)


def emission_event(motion, xp, t_obs, method="auto"):
    """All emission data at once: time, apparent position, velocity, ``1 - n.v``.

    Parameters
    ----------
    motion : Motion
    xp : array_like, shape (..., 3)
        Proper offsets of the body points.
    t_obs : float or array_like
        Observation times, broadcasting with ``xp[..., 0]`` (the broadcast result may
        hold at most ``relcourse.errors.MAX_POINTS`` points).
    method : {"auto", "exact", "solve"}

    Returns
    -------
    EmissionEvent
        With read-only arrays.

    Raises
    ------
    RelativityError
        Inputs outside the supported ranges (docs/numerics.md), or ``method="solve"`` on
        an ill-conditioned problem (see the module docstring).

    Examples
    --------
    >>> import relcourse as rc
    >>> ev = rc.emission_event(rc.Inertial([0.5, 0, 0]), [0, 0, 0], 1.0)
    >>> float(ev.t_em), ev.x_em.tolist(), bool(ev.visible)
    (0.666666..., [0.333333..., 0.0, 0.0], True)
    """
    return _emission(motion, xp, t_obs, method)._freeze()


def emission_time(motion, xp, t_obs, method="auto"):
    r"""Emission time :math:`t_{em}`: when the light seen at ``t_obs`` left each point.

    It is the unique :math:`t_{em} < t_{obs}` with
    :math:`t_{obs} - t_{em} = |\mathbf x(t_{em})|`.

    Parameters
    ----------
    motion : Motion
    xp : array_like, shape (..., 3)
    t_obs : float or array_like
    method : {"auto", "exact", "solve"}

    Returns
    -------
    numpy.ndarray, shape (...)
        NaN where the point is not yet visible.

    Notes
    -----
    For an inertial body this is the paper's eq. (extra1) (the minus root), solved in the
    cancellation-free form of docs/numerics.md.

    Examples
    --------
    >>> import relcourse as rc
    >>> m = rc.Inertial([0.5, 0, 0])          # the paper's fig. 2
    >>> float(rc.emission_time(m, [0, 0, 0], 1.0))
    0.666666...
    """
    return _emission(motion, xp, t_obs, method).t_em


def apparent_position(motion, xp, t_obs, method="auto"):
    r"""Apparent position: the lab position :math:`\mathbf x(t_{em})` the observer sees.

    Parameters
    ----------
    motion : Motion
    xp : array_like, shape (..., 3)
    t_obs : float or array_like
    method : {"auto", "exact", "solve"}

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        NaN rows where the point is not yet visible.

    Notes
    -----
    The paper's eq. (10) for inertial motion; for ``beta`` along x and ``a = 0`` it
    reduces to :math:`\beta t_{obs}/(1 + \beta\,\mathrm{sgn}\,t_{obs})` (eq. 24 and
    erratum 5).

    Examples
    --------
    >>> import relcourse as rc
    >>> m = rc.Inertial([0.6, 0, 0])
    >>> rc.apparent_position(m, [0, 0, 0], 2.0)      # 0.6 * 2 / 1.6
    array([0.75, 0.  , 0.  ])
    >>> rc.apparent_position(m, [0, 0, 0], -2.0)     # 0.6 * -2 / 0.4
    array([-3.,  0.,  0.])
    """
    return _emission(motion, xp, t_obs, method).x_em


def apparent_velocity(motion, xp, t_obs, method="auto"):
    r"""Apparent velocity :math:`d\mathbf x_{app}/dt_{obs}`, analytic.

    .. math:: \frac{d\mathbf x_{app}}{dt_{obs}} = \frac{\mathbf v(t_{em})}
              {1 - \mathbf n\cdot\mathbf v(t_{em})}

    with n the unit vector from the emission point to the observer. Its magnitude can
    exceed 1: superluminal apparent motion of an approaching source.

    Notes
    -----
    The paper's eq. (25): :math:`\beta/(1-\beta)` approaching, :math:`\beta/(1+\beta)`
    receding.

    Examples
    --------
    >>> import relcourse as rc
    >>> m = rc.Inertial([0.8, 0, 0])
    >>> float(rc.apparent_velocity(m, [0, 0, 0], -1.0)[0])   # 0.8 / 0.2
    4.0...
    """
    ev = _emission(motion, xp, t_obs, method)
    return ev.v_em / ev.one_minus_nv[..., None]


def doppler_factor(motion, xp, t_obs, method="auto"):
    r"""Doppler factor :math:`D = f_{received}/f_{emitted}`.

    .. math:: D = \frac{1}{\gamma\,(1 - \mathbf n\cdot\mathbf v)}

    with v the point's velocity at emission and n the unit vector from the emission
    point to the observer. D > 1 is a blueshift.

    Notes
    -----
    The paper's eqs. (doppler4)-(doppler8), with the emitting point's own clock (errata
    31-32); eq. (doppler1) on the axis: :math:`D = \sqrt{(1+\beta)/(1-\beta)}`
    approaching.

    Examples
    --------
    >>> import relcourse as rc
    >>> m = rc.Inertial([0.6, 0, 0])
    >>> float(rc.doppler_factor(m, [0, 0, 0], -5.0))     # sqrt(1.6/0.4)
    2.0...
    >>> float(rc.doppler_factor(m, [0, 0, 0], 5.0))      # sqrt(0.4/1.6)
    0.5...
    """
    ev = _emission(motion, xp, t_obs, method)
    return 1.0 / (ev.gamma_em * ev.one_minus_nv)


def apparent_separation(motion, xp_a, xp_b, t_obs, method="auto"):
    r"""Vector from the apparent position of point ``xp_a`` to that of ``xp_b``.

    Its norm is the *apparent length* of a rod with ends ``xp_a`` and ``xp_b``. For an
    inertial body it is computed from the difference of the two delays directly,

    .. math::
        \Delta\tau = \frac{\Delta\mathbf p\cdot(2\mathbf x_a + \Delta\mathbf p)}
        {s_a + s_b + \boldsymbol\beta\cdot\Delta\mathbf p},\qquad
        \Delta\mathbf x = \Delta\mathbf p - \boldsymbol\beta\,\Delta\tau ,

    (:math:`\mathbf p` the actual positions at ``t_obs``, :math:`s` the square roots of the
    discriminants, docs/numerics.md), so no digits are lost at large :math:`|t_{obs}|`, where a
    plain difference of two large apparent positions would cancel.

    Parameters
    ----------
    motion : Motion
    xp_a, xp_b : array_like, shape (..., 3)
    t_obs : float or array_like
    method : {"auto", "exact", "solve"}

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        NaN rows where either point is not visible.

    Notes
    -----
    For a rod along the motion this gives the paper's fig. 11 (stretched while
    approaching, contracted while receding; eq. 22 with erratum 14).

    Examples
    --------
    >>> import numpy as np, relcourse as rc
    >>> m = rc.Inertial([0.6, 0, 0])
    >>> d = rc.apparent_separation(m, [0, 0, 0], [1, 0, 0], [-1e8, 1e8])
    >>> np.round(d[:, 0], 12)              # 0.8/(1 - 0.6) and 0.8/(1 + 0.6)
    array([2. , 0.5])
    """
    if method not in _METHODS:
        raise ValueError(f"method: must be one of {_METHODS}; got {method!r}")
    _check_motion(motion)
    xa = motion.check_points(as_points("xp_a", xp_a))
    xb = motion.check_points(as_points("xp_b", xp_b))
    broadcast_checked(("xp_a", xa.shape[:-1]), ("xp_b", xb.shape[:-1]))
    shape = np.broadcast_shapes(xa.shape, xb.shape)
    xa, xb = np.broadcast_to(xa, shape), np.broadcast_to(xb, shape)
    t_obs_arr, xa = as_times("t_obs", t_obs, xa)
    xb = np.broadcast_to(xb, xa.shape)
    exact_diff = getattr(motion, "_separation_exact", None)
    if method != "solve" and exact_diff is not None:
        return exact_diff(np.array(xa), np.array(xb), np.array(t_obs_arr))
    ea = _emission(motion, xa, t_obs_arr, method).x_em
    eb = _emission(motion, xb, t_obs_arr, method).x_em
    return eb - ea


def visible(motion, xp, t_obs):
    """Boolean mask: can the point be seen at ``t_obs``?

    A point is visible once some event of its worldline lies on the observer's past
    light cone. Inertial points are always visible; a Born-rigid body first appears at
    its visibility horizon (:meth:`~relcourse.BornRigid.first_visible`); exactly at the
    threshold it is not yet visible.

    Examples
    --------
    >>> import relcourse as rc
    >>> bool(rc.visible(rc.Inertial([0.9, 0, 0]), [0, 0, 0], -1e9))
    True
    """
    xp, t_obs = _prepare(motion, xp, t_obs)
    return _visible_mask(motion, xp, t_obs)
