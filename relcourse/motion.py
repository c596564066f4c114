"""Motions: how each point of a body moves through the lab frame S.

A *motion* maps a body point, given by its proper (rest-frame) offset ``xp``, and a lab
time ``t`` to a lab position. Every motion has :meth:`Motion.position` and
:meth:`Motion.velocity`; the appearance functions (:mod:`relcourse.appearance`) need
nothing else when called with ``method="solve"``. A motion with a closed-form
emission time (such as :class:`Inertial`) also provides it, and ``method="exact"``
uses it.

Motions are immutable values: their parameters are copied on construction, stored as
read-only arrays and cannot be reassigned (use :meth:`Inertial.replace` for a changed
copy); two motions with the same parameters are equal and hash alike.

Writing your own worldline
--------------------------
Subclass :class:`Motion` and implement ``position(xp, t)`` and ``velocity(xp, t)``
(vectorised: ``xp`` of shape (..., 3), ``t`` broadcasting with ``xp[..., 0]``,
returning (..., 3) arrays, with every speed < 1); or wrap two functions in
:class:`Worldline`. Then call ``rc.apparent_position(m, xp, t_obs, method="solve")``.
What your functions return is checked: a wrong shape, ``None``, NaN, complex values
or a speed >= 1 raise an error that names the function and the point.

>>> import numpy as np, relcourse as rc
>>> circling = rc.Worldline(
...     position=lambda xp, t: xp + np.stack(
...         [5 + np.cos(0.5 * t), np.sin(0.5 * t), 0 * t], axis=-1),
...     velocity=lambda xp, t: np.stack(
...         [-0.5 * np.sin(0.5 * t), 0.5 * np.cos(0.5 * t), 0 * t], axis=-1))
>>> x = rc.apparent_position(circling, [0, 0, 0], 0.0, method="solve")
>>> t = rc.emission_time(circling, [0, 0, 0], 0.0, method="solve")
>>> bool(abs(-t - np.linalg.norm(x)) < 1e-12)
True
"""

__all__ = [
    "EmissionEvent",
    "Inertial",
    "Motion",
    "Worldline",
]

from dataclasses import dataclass, fields
from fractions import Fraction

import numpy as np

from .errors import (
    MAX_COORDINATE,
    RelativityError,
    _Immutable,
    as_points,
    as_real_array,
    as_times,
    as_vector3,
    frozen,
    returned_real_array,
)
from .kinematics import _one_minus_sumsq

_EPS = np.finfo(float).eps

#: ``method="solve"`` raises when its error bound exceeds this fraction of the problem's
#: scale max(1, |t_obs|, |t_obs - t_em|): the answer would not have 8 correct digits.
SOLVE_RTOL = 1e-8


# ----------------------------------------------------------------------------- event
@dataclass(frozen=True, eq=False)
class EmissionEvent:
    """Where and when the light an observer receives at ``t_obs`` left each point.

    All arrays share the broadcast shape ``S`` of ``xp[..., 0]`` and ``t_obs``
    (``S + (3,)`` for vectors). Points that are not yet visible have ``visible`` False
    and NaN in every other field. The arrays are read-only copies; two events are equal
    when all their arrays are (NaN equal to NaN).

    Attributes
    ----------
    t_obs : numpy.ndarray
        Observation times.
    t_em : numpy.ndarray
        Emission times, ``t_em < t_obs``, ``t_obs - t_em = |x_em|``.
    x_em : numpy.ndarray
        Lab position at emission: the apparent position.
    v_em : numpy.ndarray
        Lab velocity at emission.
    one_minus_nv : numpy.ndarray
        ``1 - n . v_em``, n the unit vector from the emission point to the observer,
        computed without cancellation. ``dt_obs/dt_em`` equals this.
    gamma_em : numpy.ndarray
        Lorentz factor of the point at emission.
    visible : numpy.ndarray of bool
    """

    t_obs: np.ndarray
    t_em: np.ndarray
    x_em: np.ndarray
    v_em: np.ndarray
    one_minus_nv: np.ndarray
    gamma_em: np.ndarray
    visible: np.ndarray

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name == "visible":
                arr = np.array(value, dtype=bool)
            else:
                arr = np.array(as_real_array(f.name, value), dtype=float)
            object.__setattr__(self, f.name, frozen(arr))

    @classmethod
    def _raw(cls, t_obs, t_em, x_em, v_em, one_minus_nv, gamma_em, visible):
        """Internal: wrap arrays the library just made, without copying or freezing."""
        ev = object.__new__(cls)
        for name, value in (("t_obs", t_obs), ("t_em", t_em), ("x_em", x_em),
                            ("v_em", v_em), ("one_minus_nv", one_minus_nv),
                            ("gamma_em", gamma_em), ("visible", visible)):
            object.__setattr__(ev, name, value)
        return ev

    def _freeze(self):
        """Internal: make every array read-only in place (the arrays are the library's)."""
        for f in fields(self):
            object.__setattr__(self, f.name, frozen(np.asarray(getattr(self, f.name))))
        return self

    @property
    def delay(self):
        """Light-travel time ``t_obs - t_em`` (equal to ``|x_em|``)."""
        return self.t_obs - self.t_em

    def __reduce__(self):
        return (EmissionEvent, tuple(np.array(getattr(self, f.name)) for f in fields(self)))

    def __eq__(self, other):
        if type(other) is not type(self):
            return NotImplemented
        return all(
            np.array_equal(getattr(self, f.name), getattr(other, f.name),
                           equal_nan=f.name != "visible")
            for f in fields(self)
        )

    def __hash__(self):
        return hash(tuple(
            (np.shape(getattr(self, f.name)), np.ascontiguousarray(getattr(self, f.name)).tobytes())
            for f in fields(self)
        ))


# ----------------------------------------------------------------------------- helpers
def _unit_and_norm(x):
    """Unit vectors along ``x`` (..., 3) and their norms, without under- or overflow.

    A zero vector gets the unit vector 0 and the norm 0.
    """
    m = np.max(np.abs(x), axis=-1)
    safe = np.where(m > 0, m, 1.0)
    xs = x / safe[..., None]
    rs = np.sqrt(np.einsum("...i,...i->...", xs, xs))
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.where((m > 0)[..., None], xs / np.where(rs > 0, rs, 1.0)[..., None], 0.0)
    return u, rs * m


def one_minus_n_dot_v(x_em, v, inv_g2=None):
    r"""``1 - n . v`` with n = -x/|x| (towards the observer), without cancellation.

    For :math:`\mathbf v\cdot\mathbf n > 0` it uses
    :math:`(1/\gamma^2 + |\mathbf v\times\mathbf n|^2)/(1 + \mathbf v\cdot\mathbf n)`
    (docs/numerics.md). A point exactly at the observer has no direction; it gets 1.
    ``inv_g2`` is :math:`1/\gamma^2 = 1 - |\mathbf v|^2` if known (else computed
    compensated from ``v``).
    """
    u, r = _unit_and_norm(x_em)
    n = -u
    vn = np.einsum("...i,...i->...", v, n)
    cross = np.cross(v, n)
    cross2 = np.einsum("...i,...i->...", cross, cross)
    if inv_g2 is None:
        inv_g2 = _one_minus_sumsq(v)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = np.where(vn > 0, (inv_g2 + cross2) / (1.0 + vn), 1.0 - vn)
    return np.where(r > 0, out, 1.0)


def _first_bad(mask):
    return int(np.flatnonzero(mask.reshape(-1))[0])


def _checked_output(label, out, xp, t, speed=False):
    """What a user function returned, as a fresh float64 array of shape ``xp.shape``.

    ``label`` names the function in the messages (e.g. "Worldline position function").
    With ``speed`` the rows are velocities and must have |v| < 1.
    """
    shape = xp.shape
    arr = returned_real_array(label, out, f"an array of shape {shape} for xp of that shape")
    if arr.shape != shape:
        try:
            arr = np.broadcast_to(arr, shape)
        except ValueError:
            raise ValueError(
                f"{label} returned shape {arr.shape} for xp of shape {xp.shape} and t of "
                f"shape {np.shape(t)}; it must return shape {shape} (one 3-vector per point)"
            ) from None
    arr = np.array(arr, dtype=float)  # our own copy: the function may return its input
    flat = arr.reshape(-1, 3)
    pts, ts = xp.reshape(-1, 3), np.broadcast_to(t, shape[:-1]).reshape(-1)
    bad = ~np.isfinite(flat).all(axis=-1)
    if bad.any():
        i = _first_bad(bad)
        raise RelativityError(
            f"{label} returned NaN or infinite values for {int(bad.sum())} of {bad.size} "
            f"point(s), e.g. {flat[i].tolist()} at t = {ts[i]:.6g} for xp = {pts[i].tolist()}"
        )
    if speed:
        bad = ~(_one_minus_sumsq(flat) > 0)
        if bad.any():
            i = _first_bad(bad)
            raise RelativityError(
                f"{label} returned a speed |v| >= 1 for {int(bad.sum())} of {bad.size} "
                f"point(s), e.g. |v| = {float(np.linalg.norm(flat[i])):.17g} at "
                f"t = {ts[i]:.6g} for xp = {pts[i].tolist()}; every speed must be < 1 (c = 1)"
            )
    return arr


def _positions_and_velocities(motion, xp, t):
    """Validated position and velocity of any motion (user motions included)."""
    if isinstance(motion, Worldline):
        return motion.position(xp, t), motion.velocity(xp, t)
    name = type(motion).__name__
    x = _checked_output(f"{name}.position", motion.position(xp, t), xp, t)
    v = _checked_output(f"{name}.velocity", motion.velocity(xp, t), xp, t, speed=True)
    return x, v


# ----------------------------------------------------------------------------- the solver
class _BlackBoxDelay:
    """The light-cone residual in the delay tau = t_obs - t_em, from position/velocity.

    ``h(tau) = tau - |x(t_obs - tau)|`` is strictly increasing (``dh/dtau = 1 - n.v``),
    ``h(0) = -|x(t_obs)| <= 0``. A position-only motion is known to eps*|x| at best, so
    the root carries the condition number 1/(1 - n.v); ``err`` estimates the rounding
    of ``h``.
    """

    def __init__(self, motion, xp, t_obs):
        self.motion, self.xp, self.t_obs = motion, xp, t_obs
        x, _ = _positions_and_velocities(motion, xp, t_obs)
        self.p_norm = _unit_and_norm(x)[1]

    def __call__(self, tau, sel):
        t = self.t_obs[sel] - tau
        x, v = _positions_and_velocities(self.motion, self.xp[sel], t)
        _, r = _unit_and_norm(x)
        speed = np.sqrt(np.einsum("...i,...i->...", v, v))
        err = 2.0 * _EPS * (tau + 2.0 * r + speed * np.abs(t))
        return tau - r, one_minus_n_dot_v(x, v), err, 0.0

    def event(self, tau):
        t_em = self.t_obs - tau
        x, v = _positions_and_velocities(self.motion, self.xp, t_em)
        inv_g2 = _one_minus_sumsq(v)
        return t_em, x, v, one_minus_n_dot_v(x, v, inv_g2), 1.0 / np.sqrt(inv_g2)


def _midpoint(lo, hi):
    """Bisection point; geometric where the bracket spans more than a factor 4."""
    with np.errstate(invalid="ignore"):
        geo = np.sqrt(lo) * np.sqrt(hi)
    return np.where((lo > 0) & (0.25 * hi > lo), geo, 0.5 * lo + 0.5 * hi)  # no overflow


def _solve_delay(problem, tau0=None, max_iter=400):
    """Safeguarded vectorised Newton for the delay of every point of ``problem``.

    ``problem(tau, sel) -> (h, dh, err, err_in)`` for the points ``sel`` (an index array):
    the residual, its slope, the rounding of the residual's evaluation and the part of h's
    uncertainty that comes from rounding the inputs (inherited by any algorithm, the
    closed forms too); ``problem.p_norm`` is |x(t_obs)|. Returns ``(tau, bound)``: the
    delays and a bound on the solver's own error (err over the slope, or the bracket's
    width where it did not converge).
    """
    pn = problem.p_norm
    n = pn.shape[0]
    tau = np.zeros(n)
    bound = np.zeros(n)
    todo = np.flatnonzero(pn > 0)  # a point at the observer has delay 0
    if todo.size == 0:
        return tau, bound
    # Lower bracket: |x(t_obs)| <= |x_em| + |displacement| < 2 tau for speeds below 1.
    lo = 0.5 * pn[todo]
    h_lo = problem(lo, todo)[0]
    lo = np.where(h_lo > 0, 0.0, lo)
    # Upper bracket: the closed form's guess if it is above, else double from 2|p|.
    hi = 2.0 * pn[todo]
    if tau0 is not None:
        g = np.asarray(tau0, dtype=float)[todo]
        hi = np.where(np.isfinite(g) & (g > lo), np.maximum(g, lo * (1 + 4 * _EPS)), hi)
    h_hi = problem(hi, todo)[0]
    need = ~(h_hi > 0)
    top = 2.0**1023  # the largest power of two in float64
    for _ in range(2100):
        if not need.any():
            break
        sel = np.flatnonzero(need)
        if np.any(hi[sel] >= top):
            break
        lo[sel] = hi[sel]
        with np.errstate(over="ignore"):
            hi[sel] = np.minimum(2.0 * hi[sel], top)
        h_new = problem(hi[sel], todo[sel])[0]
        need[sel] = ~(h_new > 0)
    if need.any():
        raise RelativityError(
            f"emission_time(method='solve'): could not bracket the emission time of "
            f"{int(need.sum())} point(s): the worldline stays outside the past light cone "
            f"as far back as float64 reaches. Near a visibility horizon use method='exact'."
        )
    t = _midpoint(lo, hi)
    if tau0 is not None:
        g = np.asarray(tau0, dtype=float)[todo]
        t = np.where(np.isfinite(g) & (g > lo) & (g < hi), g, t)
    err_t = hi - lo
    active = np.ones(todo.size, dtype=bool)
    for _ in range(max_iter):
        act = np.flatnonzero(active)
        if act.size == 0:
            break
        ta = t[act]
        h, dh, err, err_in = problem(ta, todo[act])
        la = np.where(h < 0, ta, lo[act])
        ha = np.where(h > 0, ta, hi[act])
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            tn = ta - h / dh
            err_t[act] = np.where(dh > 0, err / dh, ha - la)
        inside = (tn > la) & (tn < ha)
        tn = np.where(inside, tn, _midpoint(la, ha))
        noise = np.abs(h) <= 0.5 * (err + err_in)
        conv = (h == 0) | noise | (np.abs(tn - ta) <= 2 * _EPS * ta) | (ha - la <= 4 * _EPS * ha)
        # at the noise level a last Newton step (kept inside the bracket) costs nothing
        t[act] = np.where(h == 0, ta, np.where(conv & ~inside, ta, tn))
        lo[act], hi[act] = la, ha
        active[act[conv]] = False
    rest = np.flatnonzero(active)
    err_t[rest] = np.maximum(err_t[rest], hi[rest] - lo[rest])
    tau[todo] = t
    bound[todo] = err_t
    return tau, bound


#: Below this, 1 - n.v (and with it the Doppler factor) is no longer resolved in float64.
MIN_ONE_MINUS_NV = 1e-300


def _check_resolved(motion, omnv, t_obs, xp):
    """Raise if a visible point is seen so close to c that 1 - n.v underflows."""
    if omnv.size and not float(np.min(omnv)) >= MIN_ONE_MINUS_NV:
        bad = ~(omnv >= MIN_ONE_MINUS_NV)
        i = _first_bad(bad)
        raise RelativityError(
            f"t_obs: {int(bad.sum())} point(s) of {type(motion).__name__} are seen "
            f"approaching closer to c than float64 resolves (1 - n.v < "
            f"{MIN_ONE_MINUS_NV:g}, e.g. at t_obs = {t_obs.reshape(-1)[i]:.6g}, xp = "
            f"{xp.reshape(-1, 3)[i].tolist()}): so close to a visibility horizon the "
            f"Doppler factor leaves float64; observe a little later"
        )


def _check_conditioning(motion, bound, tau, t_obs, xp):
    """Raise if the solver's error bound leaves fewer than 8 digits at the scale."""
    scale = np.maximum(np.maximum(1.0, np.abs(t_obs)), tau)
    bad = ~(bound <= SOLVE_RTOL * scale)
    if bad.any():
        i = _first_bad(bad)
        raise RelativityError(
            f"emission_time(method='solve'): the emission time of {int(bad.sum())} "
            f"point(s) of {type(motion).__name__} is ill-conditioned: float64 positions "
            f"determine it only to +-{bound[i]:.3g} (relative {bound[i] / scale[i]:.2g}) "
            f"at t_obs = {t_obs[i]:.6g}, xp = {xp[i].tolist()} (a point approaching the "
            f"observer at nearly c: the error grows like 1/(1 - n.v)). Use a motion "
            f"with a closed form (method='exact'), or observe less close to c."
        )


# ----------------------------------------------------------------------------- Motion
class Motion:
    """Base class of every motion (inertial, Born-rigid, user-defined).

    Subclasses implement :meth:`position` and :meth:`velocity`. They may override
    :meth:`check_points` (domain of the proper offsets), :meth:`first_visible` (a
    visibility horizon) and ``_emission_exact`` (a closed form). The library's own
    motions also provide ``_delay_problem``, a light-cone residual without cancellation
    for ``method="solve"``; yours get the generic one, whose accuracy is limited by the
    condition number 1/(1 - n.v) (docs/numerics.md).
    """

    #: True when ``_emission_exact`` gives a closed form.
    has_closed_form = False

    def position(self, xp, t):  # pragma: no cover - abstract
        """Lab position at lab time ``t`` of the point with proper offset ``xp``."""
        raise NotImplementedError

    def velocity(self, xp, t):  # pragma: no cover - abstract
        """Lab velocity at lab time ``t`` of the point with proper offset ``xp``."""
        raise NotImplementedError

    def check_points(self, xp):
        """Validate proper offsets; return them as a float64 array (..., 3)."""
        return as_points("xp", xp)

    def first_visible(self, xp):
        """Earliest ``t_obs`` at which each point can be seen (-inf: always visible)."""
        xp = self.check_points(xp)
        return np.full(xp.shape[:-1], -np.inf)

    def _emission_exact(self, xp, t_obs):
        raise NotImplementedError(f"{type(self).__name__} has no closed form; use method='solve'")

    def _delay_problem(self, xp, t_obs):
        """The light-cone residual for the solver; ``xp`` (N, 3), ``t_obs`` (N,)."""
        return _BlackBoxDelay(self, xp, t_obs)


def _exact_one_minus_beta_sq(beta):
    """1 - |beta|^2 for one 3-vector, correctly rounded (exact rational arithmetic)."""
    return float(1 - sum(Fraction(float(b)) ** 2 for b in beta))


# p.p is safe (no overflow in its square terms, no loss to subnormals) inside this range
_P2_HI = 2.0**950
_P2_LO = 2.0**-900


def _pow2_scale(m):
    """A power of two close to ``m`` (> 0; 1 where m == 0): dividing by it is exact."""
    _, e = np.frexp(m)
    return np.where(m > 0, np.ldexp(1.0, e), 1.0)


class Inertial(_Immutable, Motion):
    r"""A body moving with constant velocity ``beta``; its reference point at ``a`` at t = 0.

    A point with proper offset ``xp`` is at lab time t at

    .. math::
        \mathbf x(t) = \mathbf a + \boldsymbol\beta t + \mathbf x'_\perp
        + \mathbf x'_\parallel/\gamma
        = \mathbf a + \mathbf x' - \frac{\gamma}{1+\gamma}\boldsymbol\beta
          (\boldsymbol\beta\cdot\mathbf x') + \boldsymbol\beta t .

    Parameters
    ----------
    beta : array_like, shape (3,)
        Velocity in units of c, |beta| < 1.
    a : array_like, shape (3,), optional
        Lab position of the reference point at lab time 0, |components| <= 1e300.

    Raises
    ------
    RelativityError
        If |beta| >= 1 or any component of ``beta`` or ``a`` is not finite or out of
        the supported range.
    ValueError
        If ``beta`` or ``a`` is not a real 3-vector.

    Notes
    -----
    The paper's Poincare map, eqs. (6) and (extra2), written in lab time (erratum 1).
    The second form has no 1/|beta|^2 and is exact for tiny beta. The emission time is
    the paper's eq. (extra1)/(10), solved in the cancellation-free form of
    docs/numerics.md, rescaled where the squares would leave the float64 range. The
    object is immutable: ``beta`` and ``a`` are read-only copies, ``gamma`` always
    agrees with them; equal parameters give equal (and equally hashed) motions.

    Examples
    --------
    >>> import relcourse as rc
    >>> m = rc.Inertial([0.6, 0, 0], a=[0, 1, 0])
    >>> m.position([1.0, 0, 0], 0.0)          # contracted by 1/gamma = 0.8
    array([0.8, 1. , 0. ])
    >>> m.gamma
    1.25
    >>> m == rc.Inertial([0.6, 0.0, 0.0], a=(0, 1, 0))
    True
    """

    has_closed_form = True

    def __init__(self, beta, a=(0.0, 0.0, 0.0)):
        beta = frozen(np.array(as_vector3("beta", beta), dtype=float))
        a = frozen(np.array(as_vector3("a", a), dtype=float))
        omb2 = _exact_one_minus_beta_sq(beta)
        if not omb2 > 0:
            raise RelativityError(
                f"beta: |beta| must be < 1 (c = 1); got |beta| = "
                f"{float(np.linalg.norm(beta)):.15g}"
            )
        gamma = float(1.0 / np.sqrt(omb2))
        self._init(beta=beta, a=a, one_minus_beta_sq=omb2, gamma=gamma,
                   _k=gamma / (1.0 + gamma), _p2_lo=_P2_LO / min(omb2, 1.0))

    def _key(self):
        return (tuple(self.beta.tolist()), tuple(self.a.tolist()))

    def _args(self):
        return {"beta": self.beta, "a": self.a}

    def __repr__(self):
        return f"Inertial(beta={self.beta.tolist()}, a={self.a.tolist()})"

    def position(self, xp, t):
        """Lab position, shape (..., 3), at any finite lab time ``t``. See the class
        docstring."""
        xp = self.check_points(xp)
        t, xp = as_times("t", t, xp, limit=None)
        if t.size and max(-float(t.min()), float(t.max())) <= MAX_COORDINATE:
            return self._actual_at(xp, t)   # |p| <= ~4e300: cannot overflow
        with np.errstate(over="ignore", invalid="ignore"):
            p = self._actual_at(xp, t)
        if not np.isfinite(p).all():
            raise RelativityError("t: the position is beyond the float64 range at this time")
        return p

    def velocity(self, xp, t):
        """Lab velocity: ``beta`` for every point, shape (..., 3)."""
        xp = self.check_points(xp)
        t, xp = as_times("t", t, xp, limit=None)
        return np.broadcast_to(self.beta, xp.shape).copy()

    def _actual_at(self, xp, t_obs):
        """Actual lab positions p at t_obs, formed with few temporaries."""
        c = t_obs - self._k * (xp @ self.beta)
        p = np.multiply(c[..., None], self.beta)
        p += xp
        p += self.a
        return p

    def _delays(self, p):
        """Delay tau and 1 - n.beta of actual positions p (p is overwritten with
        x_em = p - tau beta). Rescaled where p.p leaves the safe range."""
        beta, omb2 = self.beta, self.one_minus_beta_sq
        bp = p @ beta
        p2 = np.einsum("...i,...i->...", p, p)
        safe = p2.size == 0 or (p2.max() <= _P2_HI and p2.min() >= self._p2_lo)
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            sq = np.sqrt(bp * bp + omb2 * p2)
            tau = np.where(bp >= 0, p2 / (bp + sq), (sq - bp) / omb2)
        if not safe:
            shape = p2.shape
            pf, tau, sq = p.reshape(-1, 3), np.array(tau).reshape(-1), np.array(sq).reshape(-1)
            bad = ~((p2 <= _P2_HI) & (p2 >= self._p2_lo)).reshape(-1)
            pb = pf[bad]
            s = _pow2_scale(np.max(np.abs(pb), axis=-1))
            ph = pb / s[:, None]
            bph = ph @ beta
            p2h = np.einsum("...i,...i->...", ph, ph)
            sqh = np.sqrt(bph * bph + omb2 * p2h)
            with np.errstate(invalid="ignore", divide="ignore"):
                th = np.where(bph >= 0, p2h / (bph + sqh), (sqh - bph) / omb2)
                th = np.where(sqh == 0, 0.0, th)  # the point sits on the observer
                omnv = sq / tau
                omnv[bad] = np.where(th > 0, sqh / th, 1.0)  # 1 at the observer
            with np.errstate(over="ignore", invalid="ignore"):
                tau[bad] = th * s
                pf[bad] = (ph - th[:, None] * beta) * s[:, None]
            if not np.isfinite(tau[bad]).all() or not np.isfinite(pf[bad]).all():
                raise RelativityError(
                    "t_obs, a, xp: the emission time or apparent position is beyond the "
                    "float64 range (|x| < 1.8e308) for these inputs; reduce |t_obs|, |a| "
                    "or |xp| (see docs/numerics.md, supported input ranges)"
                )
            pf[~bad] -= tau[~bad][:, None] * beta
            return tau.reshape(shape), omnv.reshape(shape), bad.reshape(shape)
        p -= tau[..., None] * beta
        with np.errstate(invalid="ignore", divide="ignore"):
            return tau, sq / tau, None

    def _emission_exact(self, xp, t_obs):
        # docs/numerics.md: p = actual position at t_obs; tau solves
        # (1 - b^2) tau^2 + 2 (b.p) tau - p^2 = 0, root taken without cancellation.
        p = self._actual_at(xp, t_obs)
        tau, omnv, bad = self._delays(p)
        t_em = t_obs - tau
        if bad is not None and not np.isfinite(t_em).all():
            raise RelativityError(
                "t_obs: the emission time is beyond the float64 range (|t| < 1.8e308) for "
                "these inputs; reduce |t_obs|, |a| or |xp|"
            )
        shape = t_obs.shape
        return EmissionEvent._raw(
            t_obs, t_em, p, np.broadcast_to(self.beta, (*shape, 3)), omnv,
            np.full(shape, self.gamma), np.ones(shape, dtype=bool),
        )

    def _separation_exact(self, xp_a, xp_b, t_obs):
        # docs/numerics.md: difference the delays directly (no cancellation at large
        # t_obs), in variables scaled per point so that no product leaves float64.
        beta = self.beta
        ea = self._emission_exact(xp_a, t_obs)
        dxp = xp_b - xp_a
        dp = dxp - (self._k * (dxp @ beta))[..., None] * beta
        tau_b, omnv_b, _ = self._delays(self._actual_at(xp_b, t_obs))
        sq_b = omnv_b * tau_b
        sq_a = ea.one_minus_nv * ea.delay
        s = _pow2_scale(np.maximum.reduce([
            np.max(np.abs(ea.x_em), axis=-1), np.max(np.abs(dp), axis=-1), sq_a, sq_b]))
        dph = dp / s[..., None]
        xah = ea.x_em / s[..., None]
        num = np.einsum("...i,...i->...", dph, 2.0 * xah + dph)
        den = sq_a / s + sq_b / s + dph @ beta
        with np.errstate(invalid="ignore", divide="ignore"):
            dtau = np.where(den > 0, num / den, 0.0) * s
        out = dp - dtau[..., None] * beta
        if not np.isfinite(out).all():  # pragma: no cover - guarded by the range checks
            raise RelativityError("t_obs: the apparent separation is beyond the float64 range")
        return out

    def _delay_problem(self, xp, t_obs):
        return _InertialDelay(self, xp, t_obs)


class _InertialDelay:
    """h(tau) for an inertial point from the quadratic (1-b^2) tau^2 + 2 b.p tau - p^2,
    divided by tau + |x_em|: a residual whose rounding is eps * tau, not eps*tau/(1-n.v).
    Positions are scaled per point (by a power of two) so no square leaves float64."""

    def __init__(self, m, xp, t_obs):
        p = m._actual_at(xp, t_obs)
        s = _pow2_scale(np.max(np.abs(p), axis=-1))
        self.m, self.t_obs, self.s = m, t_obs, s
        # rounding of each component of p = a + xp' + beta t_obs (its terms may cancel);
        # it moves h by perr . |x_em|/|x_em|, since dh/dp = -x_em/|x_em|
        bx = np.abs(xp) @ np.abs(m.beta)
        self.perr = (3.0 * _EPS) * ((np.abs(m.a) + np.abs(xp))
                                    + np.abs(m.beta) * (np.abs(t_obs) + bx)[:, None]) / s[:, None]
        self.ph = p / s[:, None]
        self.bp = self.ph @ m.beta
        self.p2 = np.einsum("...i,...i->...", self.ph, self.ph)
        self.p_norm = np.sqrt(self.p2) * s

    def _x(self, th, sel):
        return self.ph[sel] - th[:, None] * self.m.beta

    def __call__(self, tau, sel):
        m = self.m
        s = self.s[sel]
        th = tau / s
        x = self._x(th, sel)
        _, r = _unit_and_norm(x)
        t1 = m.one_minus_beta_sq * th * th
        t2 = 2.0 * self.bp[sel] * th
        p2 = self.p2[sel]
        den = th + r
        with np.errstate(invalid="ignore", divide="ignore"):
            h = ((t1 - p2) + t2) / den * s
            pe = np.einsum("...i,...i->...", np.abs(x), self.perr[sel]) / np.where(r > 0, r, 1)
            err = (4.0 * _EPS * (t1 + np.abs(t2) + p2) / den) * s
        dh = one_minus_n_dot_v(x, m.beta, m.one_minus_beta_sq)
        return h, dh, err, pe * s

    def event(self, tau):
        m = self.m
        sel = np.arange(tau.shape[0])
        th = tau / self.s
        x = self._x(th, sel)
        omnv = one_minus_n_dot_v(x, m.beta, m.one_minus_beta_sq)
        x *= self.s[:, None]
        n = tau.shape[0]
        return (self.t_obs - tau, x, np.broadcast_to(m.beta, (n, 3)).copy(), omnv,
                np.full(n, m.gamma))


class Worldline(_Immutable, Motion):
    """A user-defined motion from two vectorised functions.

    Parameters
    ----------
    position, velocity : callable
        ``f(xp, t) -> (..., 3)`` for ``xp`` of shape (..., 3) and ``t`` broadcasting with
        ``xp[..., 0]`` (both passed as fresh arrays the function may modify). Speeds must
        stay below 1. Use ``method="solve"`` with it.
    first_visible : callable, optional
        ``f(xp) -> (...)``: earliest visible observation time, if the motion has a
        visibility horizon.

    Raises
    ------
    TypeError
        If a function is not callable.

    Notes
    -----
    What the functions return is validated on every call: ``None``, a shape that does not
    broadcast to ``xp.shape``, complex or non-numeric values, NaN or infinities, and
    speeds >= 1 raise an error naming the function, the point and the time. Two
    Worldlines are equal when they wrap the same function objects.

    Examples
    --------
    >>> import numpy as np, relcourse as rc
    >>> m = rc.Worldline(lambda xp, t: xp + np.multiply.outer(t, [0.5, 0, 0]),
    ...                  lambda xp, t: np.zeros_like(xp) + [0.5, 0, 0])
    >>> float(rc.emission_time(m, [0, 0, 0], 1.0, method="solve"))   # fig. 2: 2/3
    0.666666...
    >>> at_rest = rc.Worldline(lambda xp, t: xp, lambda xp, t: 0 * xp)
    >>> float(rc.emission_time(at_rest, [3.0, 0, 4.0], 0.0, method="solve"))
    -5.0
    """

    def __init__(self, position, velocity, first_visible=None):
        for name, fn in (("position", position), ("velocity", velocity)):
            if not callable(fn):
                raise TypeError(
                    f"{name}: must be a callable f(xp, t) -> array of shape (..., 3); "
                    f"got {type(fn).__name__}"
                )
        if first_visible is not None and not callable(first_visible):
            raise TypeError(
                f"first_visible: must be None or a callable f(xp) -> times; got "
                f"{type(first_visible).__name__}"
            )
        self._init(_position=position, _velocity=velocity, _first_visible=first_visible)

    def _key(self):
        return (self._position, self._velocity, self._first_visible)

    def _args(self):
        return {"position": self._position, "velocity": self._velocity,
                "first_visible": self._first_visible}

    def __repr__(self):
        names = [getattr(f, "__name__", repr(f)) for f in (self._position, self._velocity)]
        return f"Worldline(position={names[0]}, velocity={names[1]})"

    def position(self, xp, t):
        """Lab position from the wrapped function, validated, shape (..., 3)."""
        xp = self.check_points(xp)
        t, xp = as_times("t", t, xp, limit=None)
        out = self._position(np.array(xp), np.array(t))
        return _checked_output("Worldline position function", out, xp, t)

    def velocity(self, xp, t):
        """Lab velocity from the wrapped function, validated (|v| < 1), shape (..., 3)."""
        xp = self.check_points(xp)
        t, xp = as_times("t", t, xp, limit=None)
        out = self._velocity(np.array(xp), np.array(t))
        return _checked_output("Worldline velocity function", out, xp, t, speed=True)

    def first_visible(self, xp):
        """Earliest visible observation time from the wrapped function (-inf if none)."""
        xp = self.check_points(xp)
        if self._first_visible is None:
            return np.full(xp.shape[:-1], -np.inf)
        out = self._first_visible(np.array(xp))
        label = "Worldline first_visible function"
        arr = returned_real_array(label, out, f"times of shape {xp.shape[:-1]}")
        try:
            arr = np.broadcast_to(arr, xp.shape[:-1]).copy()
        except ValueError:
            raise ValueError(
                f"{label} returned shape {arr.shape}; it must return shape {xp.shape[:-1]} "
                f"(one time per point)"
            ) from None
        if np.isnan(arr).any():
            raise RelativityError(f"{label} returned NaN; use -inf for 'always visible'")
        return arr
