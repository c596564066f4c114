r"""Accelerated bodies: Born-rigid (Rindler) motion and Bell's equally accelerated ships.

A **Born-rigid** body accelerating along +x keeps its shape in its own (accelerated) rest
frame. Its reference point has proper acceleration :math:`\alpha > 0` and, at lab time 0,
is at ``x0`` with x-velocity ``v0``. With :math:`\gamma_0 = 1/\sqrt{1 - v_0^2}` every
point of the body turns about one *pivot* event

.. math:: t_P = -\frac{\gamma_0 v_0}{\alpha}, \qquad x_P = x_{0,x} - \frac{\gamma_0}{\alpha},

and the point with proper offset (l, y, z) moves on the hyperbola

.. math:: (x - x_P)^2 - (t - t_P)^2 = \left(\frac{1}{\alpha} + l\right)^2, \qquad
          y = x_{0,y} + y', \quad z = x_{0,z} + z',

with proper acceleration :math:`\alpha/(1 + \alpha l)`. It exists only where
:math:`1 + \alpha l > 0`: a rigid body can reach at most :math:`1/\alpha` behind its
reference point. Nothing of it is visible before the observer's time
:math:`x_{0,x} - \sqrt{(1 + v_0)/(1 - v_0)}/\alpha` (the *visibility horizon*, -1/alpha for
a body starting at rest at the origin), whatever the offsets.

**Bell's spaceships** (:class:`EqualAcceleration`) give every point the *same* proper
acceleration. Such a body is not rigid: its proper length grows (:func:`proper_length`),
and each point has its own horizon.

>>> import relcourse as rc
>>> m = rc.BornRigid(0.5)                    # at rest at the origin at t = 0
>>> m.pivot
(-0.0, -2.0)
>>> float(m.first_visible([0.0, 0.0, 0.0]))  # the paper's invisibility criterion
-2.0
>>> float(rc.apparent_position(m, [0, 0, 0], 2.0)[0])   # eq. (38): 4 * 0.5 / (2 + 2)
0.5
"""

__all__ = ["BornRigid", "EqualAcceleration", "proper_length"]

import numpy as np

from .errors import (
    MAX_COORDINATE,
    RelativityError,
    _Immutable,
    as_points,
    as_real_scalar,
    as_times,
    as_vector3,
    broadcast_checked,
    check_finite,
    check_positive,
    frozen,
)
from .kinematics import _one_minus_sumsq
from .motion import (
    EmissionEvent,
    Motion,
    _check_conditioning,
    _check_resolved,
    _solve_delay,
)

_EPS = np.finfo(float).eps

#: Supported range of the dimensionless products alpha*|t|, alpha*|x0|, alpha*|xp|:
#: within it no square of the engine's alpha-scaled quantities leaves float64.
MAX_ALPHA_SCALE = 1e150


def _check_v0(v0):
    v = as_real_scalar("v0", v0)
    if not abs(v) < 1.0:
        raise RelativityError(f"v0: |v0| must be < 1 (c = 1); got v0 = {v!r}")
    return v


def _hyp(a, b, fast):
    """sqrt(a^2 + b^2): plain (3x faster than hypot) where no square can under/overflow."""
    return np.sqrt(a * a + b * b) if fast else np.hypot(a, b)


def _hyp_checked(a, b):
    """hypot(a, b) for b >= 0, by the plain formula when every square stays in range."""
    if a.size == 0:
        return np.hypot(a, b)
    m = np.maximum(np.abs(a), b)
    if float(m.min()) >= 1e-150 and float(m.max()) <= 1e150:
        return np.sqrt(a * a + b * b)
    return np.hypot(a, b)


def _ratio(a, r):
    """a / r for 0 <= a <= r, and 1 where r = 0."""
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(r > 0, a / r, 1.0)


def _one_minus_nv(x, vx, r, rho, a1, hyp):
    """1 - n.v for v = (vx, 0, 0), n = -x_vec/r, without cancellation or under/overflow.

    With xh = x/r, rh = rho/r: approaching (x vx < 0) it is
    (xh^2 (1 - vx^2) + rh^2) / (1 - xh vx), 1 - vx^2 = (a1/hyp)^2 exactly; receding
    1 + xh vx. A point at the observer (r = 0) gets 1.
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        xh = x / r
        rh = rho / r
        xv = xh * vx
        q = xh * (a1 / hyp)
        out = np.where(xv < 0, (q * q + rh * rh) / (1.0 - xv), 1.0 + xv)
    if r.size and not float(np.min(r)) > 0:
        out = np.where(r > 0, out, 1.0)
    return out


class _HyperbolicDelay:
    """The light-cone residual h(tau) = tau - |x_em| of points on Rindler hyperbolae.

    With s = alpha t + u0 and X = sqrt(a1^2 + s^2) (alpha-scaled hyperbola coordinates),
    indices 1 at t_obs and 0 at t_em = t_obs - tau, the displacement over the delay is
    D = tau (s1 + s0)/(X1 + X0) and the interval tau^2 - D^2 = tau^2 * 2 (a1^2 + K) /
    (X1 + X0)^2 with K = X1 X0 - s1 s0 (formed without cancellation). Then
    h = (tau^2 - D^2 + 2 p_x D - |p|^2) / (tau + |x_em|), p the position at t_obs, so
    no term of size tau cancels (docs/numerics.md). Arrays are flat (N,).
    """

    def __init__(self, m, a1, l_eff, sx, y, z, t_obs, rho, fast):
        self.m, self.fast = m, fast
        self.a1, self.sx, self.t_obs, self.y, self.z, self.rho = a1, sx, t_obs, y, z, rho
        s1 = m.alpha * t_obs + m._u0
        X1 = _hyp(a1, s1, fast)
        inv = 1.0 / (m.gamma0 + X1)
        tt = t_obs * ((s1 + m._u0) * inv)
        # rounding of p_x: its terms may cancel (a point passing the observer), and so
        # may alpha t + 2 u0 (the return to x0 after turning round); since |s1| <= X1,
        # |t| (|s1| + 3|u0|) / (gamma0 + X1) <= (1 + 3|v0|) |t| bounds the latter
        k = 1.0 + 3.0 * abs(m.v0)
        perr = k * np.abs(t_obs)
        perr += np.abs(sx) if np.ndim(sx) else abs(float(sx))
        if l_eff is None:
            self.px = sx + tt
        else:
            lt = l_eff * ((1.0 + a1) * inv)
            self.px = (sx + lt) + tt
            perr += np.abs(lt)
        perr *= 6.0 * _EPS
        self.perr = perr
        self.s1, self.X1 = s1, X1
        self._p_norm = None

    @property
    def p_norm(self):
        """|x(t_obs)| of each point (computed on first use)."""
        if self._p_norm is None:
            self._p_norm = _hyp_checked(self.px, self.rho)
        return self._p_norm

    def evaluate(self, tau, sel=None, s0=None, X0=None):
        """h, dh = 1 - n.v, the rounding of h's evaluation and of its input p_x, and
        x_em, v_x, X at emission."""
        def tk(a):
            return a if sel is None else a[sel]

        a1, s1, X1, px, rho, perr = (tk(v) for v in (
            self.a1, self.s1, self.X1, self.px, self.rho, self.perr))
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            if s0 is None:
                s0 = s1 - self.m.alpha * tau
                X0 = _hyp(a1, s0, self.fast)
            Xs = X1 + X0
            f = (s1 + s0) / Xs
            D = tau * f
            ss = s1 * s0
            a1sq = a1 * a1
            pos = ss > 0
            if pos.all():
                K = a1sq * ((s1 * s1 + s0 * s0 + a1sq) / (X1 * X0 + ss))
            elif not pos.any():
                K = X1 * X0 - ss
            else:
                K = np.where(pos, a1sq * ((s1 * s1 + s0 * s0 + a1sq) / (X1 * X0 + ss)),
                             X1 * X0 - ss)
            cI = 2.0 * ((a1sq + K) / Xs) / Xs
            xe = px - D
            r = _hyp_checked(xe, rho)
            den = tau + r
            q = tau / den
            hI = (tau * q) * cI
            px2 = 2.0 * px
            pn = tk(self.p_norm)
            hP = pn * (pn / den)
            h = (hI - hP) + px2 * (f * q)
            # 2 |p_x| q bounds the term 2 p_x D / den with its rounding (s1 + s0 may cancel)
            err = (4.0 * _EPS) * ((hI + np.abs(px2) * q) + hP)
            # p_x's rounding moves h by perr |x_em| / r (dh/dp_x = -x_em/r)
            err_in = perr * _ratio(np.abs(xe), r)
            vx = s0 / X0
        dh = _one_minus_nv(xe, vx, r, rho, a1, X0)
        return h, dh, err, err_in, xe, vx, X0

    def __call__(self, tau, sel):
        return self.evaluate(tau, sel)[:4]

    def event(self, tau):
        _, dh, _, _, xe, vx, X0 = self.evaluate(tau)
        n = tau.shape[0]
        x = np.stack([xe, self.y, self.z], axis=-1)
        v = np.zeros((n, 3))
        v[:, 0] = vx
        return self.t_obs - tau, x, v, dh, X0 / self.a1

    def subset(self, idx):
        out = object.__new__(_HyperbolicDelay)
        out.m, out.fast = self.m, self.fast
        for k in ("a1", "sx", "t_obs", "rho", "y", "z", "px", "perr", "s1", "X1"):
            setattr(out, k, getattr(self, k)[idx])
        out._p_norm = None
        return out


class _Hyperbolic(_Immutable, Motion):
    """Shared machinery: points on hyperbolae of the Rindler family along +x.

    Subclasses say, per point, ``a1 = 1 + alpha*l`` (the hyperbola's radius times alpha),
    ``l_eff`` (l for a rigid body, 0 for Bell's ships) and the x-shift ``sx`` of the
    worldline's t = 0 reference. A point then moves on (cancellation-free,
    docs/numerics.md)
    ``x(t) = sx + (l_eff (1 + a1) + t (s + u0)) / (gamma0 + hypot(a1, s))``,
    ``s = alpha t + u0``.
    """

    has_closed_form = True

    def __init__(self, alpha, v0=0.0, x0=(0.0, 0.0, 0.0)):
        alpha = check_positive("alpha", alpha, limit=MAX_COORDINATE)
        v = _check_v0(v0)
        x0 = frozen(np.array(as_vector3("x0", x0), dtype=float))
        gamma0 = 1.0 / np.sqrt((1.0 - v) * (1.0 + v))
        # e^{+eta} = sqrt((1+v0)/(1-v0)) and e^{-eta}, without cancellation
        self._init(alpha=alpha, v0=v, x0=x0, gamma0=float(gamma0), _u0=float(gamma0 * v),
                   _ep=float(gamma0 * (1.0 + v)), _em=float(gamma0 * (1.0 - v)))
        self._check_scale("x0", x0)

    def _key(self):
        return (self.alpha, self.v0, tuple(self.x0.tolist()))

    def _args(self):
        return {"alpha": self.alpha, "v0": self.v0, "x0": self.x0}

    def __repr__(self):
        return (
            f"{type(self).__name__}(alpha={self.alpha!r}, v0={self.v0!r}, "
            f"x0={self.x0.tolist()})"
        )

    def _check_scale(self, name, arr):
        """alpha * |arr| <= MAX_ALPHA_SCALE (arr finite); returns max |arr|."""
        if arr.size == 0:
            return 0.0
        m = max(-float(arr.min()), float(arr.max()))
        if self.alpha * m > MAX_ALPHA_SCALE:
            raise RelativityError(
                f"{name}: alpha*|{name}| = {self.alpha * m:.3g} exceeds the supported range "
                f"{MAX_ALPHA_SCALE:.0e} of {type(self).__name__} (alpha = {self.alpha:.6g}): "
                f"|{name}| must be <= {MAX_ALPHA_SCALE / self.alpha:.3g} (docs/numerics.md)"
            )
        return m

    def check_points(self, xp):
        """Validate proper offsets: shape (..., 3), finite, alpha*|xp| <= 1e150."""
        xp = as_points("xp", xp)
        self._check_scale("xp", xp)
        return xp

    # --- per-point parameters (subclasses) --------------------------------------------
    def _params(self, xp):  # pragma: no cover - abstract
        raise NotImplementedError

    # --- worldline ----------------------------------------------------------------------
    def _x_and_vx(self, t, a1, l_eff, sx, fast=False):
        s = self.alpha * t + self._u0
        hyp = _hyp(a1, s, fast)
        inv = 1.0 / (self.gamma0 + hyp)
        x = sx + l_eff * ((1.0 + a1) * inv) + t * ((s + self._u0) * inv)
        return x, s / hyp, hyp

    def position(self, xp, t):
        """Lab position at lab time ``t`` of the points with proper offsets ``xp``.

        Parameters
        ----------
        xp : array_like, shape (..., 3)
        t : float or array_like, broadcasting with ``xp[..., 0]``

        Returns
        -------
        numpy.ndarray, shape (..., 3)
        """
        xp = self.check_points(xp)
        t, xp = as_times("t", t, xp, limit=None)
        self._check_scale("t", t)
        a1, l_eff, sx = self._params(xp)
        with np.errstate(over="ignore", invalid="ignore"):
            x, _, _ = self._x_and_vx(t, a1, l_eff, sx)
        if not np.isfinite(x).all():
            raise RelativityError("t: the position is beyond the float64 range at this time")
        return np.stack(np.broadcast_arrays(x, self.x0[1] + xp[..., 1],
                                            self.x0[2] + xp[..., 2]), axis=-1)

    def velocity(self, xp, t):
        r"""Lab velocity ``(v_x, 0, 0)`` at lab time ``t``, shape (..., 3).

        .. math:: v_x = \frac{\alpha t + \gamma_0 v_0}{\sqrt{(1 + \alpha l)^2
                  + (\alpha t + \gamma_0 v_0)^2}}

        (l = 0 for every point of :class:`EqualAcceleration`).
        """
        xp = self.check_points(xp)
        t, xp = as_times("t", t, xp, limit=None)
        self._check_scale("t", t)
        a1, l_eff, sx = self._params(xp)
        _, vx, _ = self._x_and_vx(t, a1, l_eff, sx)
        out = np.zeros(xp.shape)
        out[..., 0] = vx
        return out

    def rapidity(self, xp, t):
        r"""Rapidity :math:`\eta = \operatorname{asinh}((\alpha t + \gamma_0 v_0)/(1 + \alpha l))`
        of each point at lab time ``t``, shape (...): exact where ``v_x`` rounds to 1.

        Examples
        --------
        >>> import relcourse as rc
        >>> float(rc.BornRigid(1.0).rapidity([0, 0, 0], 1e10))     # v rounds to 1
        23.7189981...
        """
        xp = self.check_points(xp)
        t, xp = as_times("t", t, xp, limit=None)
        self._check_scale("t", t)
        a1, _, _ = self._params(xp)
        return np.arcsinh((self.alpha * t + self._u0) / a1)

    def _horizon(self, sx):
        """t_P + x_P of each worldline: the observer sees it only for t_obs > this."""
        with np.errstate(over="ignore"):
            return sx - self._ep / self.alpha

    def _delay_problem(self, xp, t_obs):
        self._check_scale("t_obs", t_obs)
        a1, l_eff, sx = self._params(xp)
        a1, l_eff, sx = (np.broadcast_to(v, t_obs.shape) for v in (a1, l_eff, sx))
        y, z = self.x0[1] + xp[..., 1], self.x0[2] + xp[..., 2]
        fast = self._fast_hyp(a1, y, z)
        rho = np.sqrt(y * y + z * z) if fast else np.hypot(y, z)
        return _HyperbolicDelay(self, a1, self._l_or_none(l_eff), sx, y, z, t_obs, rho, fast)

    def _l_or_none(self, l_eff):
        return l_eff if isinstance(self, BornRigid) else None

    @staticmethod
    def _fast_hyp(a1, y, z):
        """Whether sqrt(a^2 + b^2) is safe for the hyperbola radius and rho = |(y, z)|."""
        if np.size(a1) == 0:
            return True
        a1min = float(np.min(a1))
        ym = max(-float(np.min(y)), float(np.max(y)), -float(np.min(z)), float(np.max(z)))
        return a1min > 1e-140 and ym < 1e150

    # --- closed-form emission ---------------------------------------------------------
    @staticmethod
    def _params_sx_is_scalar(sx):
        """``sx`` itself if it is one value broadcast to every point, else the array."""
        if isinstance(sx, np.ndarray) and sx.ndim and sx.strides and not any(sx.strides):
            return sx.reshape(-1)[0]
        return sx

    def _check_closed_form(self, tau, s0, X0, a1, sx, rho, t_obs):
        """The light-cone check of closed-form roots (flat arrays); returns x_em, 1 - n.v,
        v_x and the mask of roots to recompute.

        A root is accepted when (1) the closed form's own rounding, about
        eps (|s0| + X0 + |u0| + gamma0) / alpha in time (it works in alpha-scaled
        variables), is within a few ulp of the problem's scale |t_obs| + tau + |x_em|, so
        the root is as accurate as the data; then x_em = x_P + X0/alpha is accurate too;
        and (2) its light-cone residual tau - |x_em| vanishes to its rounding. Anything
        else (tiny alpha, overflow, NaN, a negative delay) is recomputed.
        """
        al = self.alpha
        sxs = self._params_sx_is_scalar(sx)
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            xe = (X0 - self.gamma0) / al
            xe += sxs
            r = _hyp_checked(xe, rho)
            err_cf = ((np.abs(s0) + X0) + (abs(self._u0) + self.gamma0)) / al
            res = np.abs(tau - r)
            tr = tau + r
            sx_abs = abs(float(sxs)) if np.ndim(sxs) == 0 else np.abs(sxs)
            tol = (16.0 * _EPS) * (tr + sx_abs) + (4.0 * _EPS) * err_cf
            good = (err_cf <= 8.0 * (tr + np.abs(t_obs))) & (res <= tol) & (tau >= 0)
            vx = s0 / X0
        dh = _one_minus_nv(xe, vx, r, rho, a1, X0)
        return xe, dh, vx, ~good

    def _emission_exact(self, xp, t_obs):
        # docs/numerics.md, in variables scaled by alpha: G = alpha*(t_obs - t_P - x_P),
        # H = alpha*(t_obs - t_P + x_P), a1 = alpha*R, w = alpha*((x - x_P) + (t - t_P))
        # solves H w^2 - Q w - G a1^2 = 0; its physical root is the one continuous
        # through H = 0. The result is then checked with the cancellation-free residual
        # (_HyperbolicDelay) and, where it fails (tiny alpha: the closed form's rounding
        # is eps/alpha), recomputed by the safeguarded solver on that residual.
        al = self.alpha
        t_max = self._check_scale("t_obs", t_obs)
        shape = t_obs.shape
        a1, l_eff, sx = (np.broadcast_to(v, shape) for v in self._params(xp))
        l_eff = self._l_or_none(l_eff)
        y = self.x0[1] + xp[..., 1]
        z = self.x0[2] + xp[..., 2]
        fast_hyp = self._fast_hyp(a1, y, z)
        rho = np.sqrt(y * y + z * z) if fast_hyp else np.hypot(y, z)
        fv = self._horizon(sx)
        vis = t_obs > fv
        all_vis = bool(vis.all())
        with np.errstate(over="ignore", invalid="ignore"):
            # invisible points are evaluated (then discarded) one 1/alpha after the horizon
            t_eff = t_obs if all_vis else np.where(vis, t_obs, fv + 1.0 / al)
        a1min = float(np.min(a1, initial=1.0))
        xmax = max(-float(xp.min()), float(xp.max())) if xp.size else 0.0
        big = al * max(t_max, xmax, float(np.max(np.abs(self.x0))))
        fast = big < 1e70 and a1min > 1e-70
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            G = al * (t_eff - fv)
            H = al * (t_eff + sx) - self._em
            a1sq = a1 * a1
            ar = al * rho                   # alpha * rho <= ~1.7e150: its square is safe
            c = G * H - ar * ar
            Q = c - a1sq
            b = 2.0 * ar * a1
            cp = c + a1sq
            sqd = _hyp(cp, b, fast)
            neg = Q <= 0
            n_w = sqd + np.abs(Q)          # no cancellation: |Q| <= sqd
            if neg.all():
                w = 2.0 * G * a1sq / n_w
            elif not neg.any():
                w = n_w / (2.0 * H)
            else:
                w = np.where(neg, 2.0 * G * a1sq / n_w, n_w / (2.0 * H))
            r_w = a1sq / w
            s0 = 0.5 * (w - r_w)            # alpha (t - t_P) = alpha t + u0
            X0 = 0.5 * (w + r_w)            # alpha (x - x_P) = hypot(a1, alpha t + u0)
            tau = t_eff - (s0 - self._u0) / al
        xf = xp.reshape(-1, 3)
        fl = np.reshape
        tau = np.array(tau, dtype=float).reshape(-1)
        s0, X0 = fl(s0, -1), fl(X0, -1)
        rho_f = fl(rho, -1)
        xe, dh, vx, bad = self._check_closed_form(tau, s0, X0, fl(a1, -1), fl(sx, -1), rho_f,
                                                  fl(t_eff, -1))
        if not all_vis:
            bad &= vis.reshape(-1)
        if bad.any():
            idx = np.flatnonzero(bad)
            sub = _HyperbolicDelay(
                self, fl(a1, -1)[idx], None if l_eff is None else fl(l_eff, -1)[idx],
                fl(sx, -1)[idx], fl(y, -1)[idx], fl(z, -1)[idx], fl(t_eff, -1)[idx],
                rho_f[idx], fast_hyp)
            t_new, bound = _solve_delay(sub, tau0=tau[idx])
            _check_conditioning(self, bound, t_new, sub.t_obs, xf[idx])
            _, dh_n, _, _, xe_n, vx_n, X0_n = sub.evaluate(t_new)
            tau[idx], dh[idx], xe[idx], vx[idx], X0[idx] = t_new, dh_n, xe_n, vx_n, X0_n
        _check_resolved(self, dh if all_vis else dh[vis.reshape(-1)],
                        t_obs if all_vis else t_obs[vis], xp if all_vis else xp[vis])
        t_em = (fl(t_eff, -1) - tau).reshape(shape)
        gam = (X0 / fl(a1, -1)).reshape(shape)
        om = dh.reshape(shape)
        x_em = np.empty((*shape, 3))
        x_em[..., 0] = xe.reshape(shape)
        x_em[..., 1] = y
        x_em[..., 2] = z
        v_em = np.zeros((*shape, 3))
        v_em[..., 0] = vx.reshape(shape)
        if not all_vis:
            nan = ~vis
            t_em = np.where(nan, np.nan, t_em)
            x_em[nan] = np.nan
            v_em[nan] = np.nan
            om = np.where(nan, np.nan, om)
            gam = np.where(nan, np.nan, gam)
        return EmissionEvent._raw(t_obs, t_em, x_em, v_em, om, gam, np.asarray(vis))


class BornRigid(_Hyperbolic):
    r"""A Born-rigid body accelerating along +x (a Rindler congruence).

    Its reference point (proper offset 0) has proper acceleration ``alpha`` and, at lab
    time 0, is at ``x0`` with x-velocity ``v0``. The point with proper offset (l, y, z)
    moves on

    .. math::
        x(t) = x_P + \sqrt{\left(\tfrac{1}{\alpha} + l\right)^2 + (t - t_P)^2}
             = x_{0,x} + \frac{l(2 + \alpha l) + t(\alpha t + 2 u_0)}
               {\gamma_0 + \sqrt{(1 + \alpha l)^2 + (\alpha t + u_0)^2}},

    :math:`u_0 = \gamma_0 v_0`, with y, z fixed at ``x0[1] + y``, ``x0[2] + z``. The second
    form has no 1/alpha cancellation and tends to the inertial worldline
    ``x0 + l/gamma0 + v0 t`` as alpha -> 0.

    Parameters
    ----------
    alpha : float
        Proper acceleration of the reference point, 0 < alpha <= 1e300 (c = 1).
    v0 : float, optional
        x-velocity of the reference point at lab time 0, |v0| < 1.
    x0 : array_like, shape (3,), optional
        Lab position of the reference point at lab time 0.

    Raises
    ------
    RelativityError
        alpha <= 0 or not finite, |v0| >= 1, v0 or x0 not finite; and later, from any
        method, a point with 1 + alpha*l <= 0 (it would lie beyond the pivot), or a
        product alpha*|t|, alpha*|x0|, alpha*|xp| above 1e150 (the supported range).
    ValueError
        x0 is not a 3-vector, v0 is not a scalar, a value is not a real number.

    Notes
    -----
    The paper's eqs. (29)-(36), with eq. (36) as corrected in erratum 43; the length
    limit is its eq. (48) (erratum 44). The emission time is the closed form of
    docs/numerics.md (the emission condition squared twice is a quadratic in the
    light-cone coordinate :math:`w = (x - x_P) + (t - t_P)`; its physical root is the one
    continuous through H = 0), solved in variables scaled by alpha. Every visible result
    is then checked against a cancellation-free light-cone residual; where the check
    fails (the closed form's rounding is eps/alpha, so tiny alpha), the point is
    recomputed by the safeguarded solver on that residual, which tends to the inertial
    result as alpha -> 0. It reduces to the paper's eqs. (37), (40) and (43second)
    (errata 45-56) in their special cases. Not-yet-visible points
    (t_obs <= :meth:`first_visible`) get NaN and ``visible`` False. The object is
    immutable (``x0`` is a read-only copy); equal parameters give equal motions.

    Attributes
    ----------
    alpha, v0 : float
    x0 : numpy.ndarray, shape (3,)
    gamma0 : float
        Lorentz factor of the reference point at lab time 0.

    Examples
    --------
    >>> import relcourse as rc
    >>> m = rc.BornRigid(0.5)
    >>> m.position([[0.0, 0, 0], [1.0, 0, 0]], 0.0)       # at rest at t = 0: no contraction
    array([[0., 0., 0.],
           [1., 0., 0.]])
    >>> m.proper_acceleration([[0.0, 0, 0], [1.0, 0, 0], [-1.0, 0, 0]])
    array([0.5       , 0.33333333, 1.        ])
    >>> float(rc.emission_time(m, [0, 0, 0], 2.0))       # eq. (37): 2 (1/2 + 1/4)
    1.5
    >>> try:
    ...     m.check_points([[-3.0, 0, 0], [1.0, 0, 0]])   # 1 + 0.5 * (-3) < 0
    ... except rc.RelativityError as err:
    ...     print(err)
    xp: a Born-rigid body exists only where 1 + alpha*l > 0, i.e. l = xp[..., 0] >
    -1/alpha = -2; 1 of 2 point(s) violate it (most negative l = -3)
    """

    def check_points(self, xp):
        """Validate proper offsets: shape (..., 3), finite, alpha*|xp| <= 1e150 and
        1 + alpha*l > 0."""
        xp = as_points("xp", xp)
        self._check_scale("xp", xp)
        # 1 + alpha*l is monotone in l (also in floating point): test the minimum only.
        if xp.size and not 1.0 + self.alpha * np.min(xp[..., 0]) > 0:
            bad = ~(1.0 + self.alpha * xp[..., 0] > 0)
            lmin = float(np.min(xp[..., 0]))
            raise RelativityError(
                f"xp: a Born-rigid body exists only where 1 + alpha*l > 0, i.e. "
                f"l = xp[..., 0] > -1/alpha = {-1.0 / self.alpha:.6g}; "
                f"{int(np.count_nonzero(bad))} of {bad.size} point(s) violate it "
                f"(most negative l = {lmin:.6g})"
            )
        return xp

    def _params(self, xp):
        l = xp[..., 0]
        return 1.0 + self.alpha * l, l, self.x0[0]

    @property
    def pivot(self):
        r"""The pivot event :math:`(t_P, x_P) = (-\gamma_0 v_0/\alpha,\ x_{0,x} - \gamma_0/\alpha)`.

        Every worldline of the body is a hyperbola centred on it; its light-like
        asymptotes are the body's horizons.
        """
        return (float(-self._u0 / self.alpha) + 0.0, float(self.x0[0] - self.gamma0 / self.alpha))

    def proper_acceleration(self, xp):
        r"""Proper acceleration :math:`\alpha/(1 + \alpha l)` of each point, shape (...).

        Notes
        -----
        The paper's eq. (30) (its 2 alpha/(2 + alpha l') for l = l'/2).

        Examples
        --------
        >>> import relcourse as rc
        >>> float(rc.BornRigid(0.15).proper_acceleration([5.0, 0, 0]))   # eq. (30), l' = 10
        0.08571428...
        """
        xp = self.check_points(xp)
        return self.alpha / (1.0 + self.alpha * xp[..., 0])

    def first_visible(self, xp):
        r"""Earliest observation time at which each point can be seen.

        .. math:: t_{obs} > t_P + x_P = x_{0,x} - \frac{1}{\alpha}\sqrt{\frac{1+v_0}{1-v_0}}

        the same for every point (independent of l, y, z); exactly at it the point is not
        yet visible (its image is at infinity).

        Notes
        -----
        The paper's "invisibility criterion" -1/alpha after eqs. (40) and (43) for
        v0 = x0 = 0; errata 53 and 66 for the general threshold.

        Examples
        --------
        >>> import relcourse as rc
        >>> m = rc.BornRigid(10.0, v0=0.2, x0=[1, 3, 3])    # the paper's fig. 30
        >>> round(float(m.first_visible([0, 0, 0])), 6)
        0.877526
        """
        xp = self.check_points(xp)
        return np.full(xp.shape[:-1], self._horizon(self.x0[0]))


class EqualAcceleration(_Hyperbolic):
    r"""Bell's spaceships: every point has the same proper acceleration ``alpha``.

    At lab time 0 all points move with the x-velocity ``v0``; the point with proper
    offset (l, y, z) then sits at ``x0 + (l/gamma0, y, z)`` (the offsets are distances in
    the common rest frame at that moment), and each point moves on the reference point's
    worldline shifted by ``l/gamma0`` along x:

    .. math::
        x(t) = x_{0,x} + \frac{l}{\gamma_0} + \frac{t(\alpha t + 2u_0)}
               {\gamma_0 + \sqrt{1 + (\alpha t + u_0)^2}} .

    The lab distance of two points stays l/gamma0, so in their common rest frame the
    body stretches (:func:`proper_length`): it is **not** rigid, and any offsets are
    allowed. Each point has its own pivot and visibility horizon.

    Parameters
    ----------
    alpha : float
        Proper acceleration of every point, > 0.
    v0 : float, optional
        Common x-velocity at lab time 0, |v0| < 1.
    x0 : array_like, shape (3,), optional
        Lab position of the reference point at lab time 0.

    Notes
    -----
    Section 3.1 of the paper (Bell's spaceship paradox, no equation number). The closed
    form emission time is that of :class:`BornRigid` for l = 0, applied point by point.

    Examples
    --------
    >>> import relcourse as rc
    >>> ships = rc.EqualAcceleration(0.5)
    >>> ships.position([[0.0, 0, 0], [1.0, 0, 0]], 4.0)[:, 0]   # lab distance stays 1
    array([2.47213595, 3.47213595])
    >>> ships.first_visible([[0.0, 0, 0], [1.0, 0, 0]])         # each its own horizon
    array([-2., -1.])
    >>> float(rc.proper_length(ships, 0.0, 1.0, 4.0, frame="common"))   # gamma(4) * 1
    2.2360679...
    """

    def _params(self, xp):
        l = xp[..., 0]
        return np.ones(l.shape), np.zeros(l.shape), self.x0[0] + l / self.gamma0

    def proper_acceleration(self, xp):
        """Proper acceleration of each point: ``alpha`` everywhere, shape (...)."""
        xp = self.check_points(xp)
        return np.full(xp.shape[:-1], self.alpha)

    def first_visible(self, xp):
        r"""Earliest visible observation time of each point.

        .. math:: x_{0,x} + \frac{l}{\gamma_0} - \frac{1}{\alpha}\sqrt{\frac{1+v_0}{1-v_0}}

        Examples
        --------
        >>> import relcourse as rc
        >>> float(rc.EqualAcceleration(0.5).first_visible([3.0, 0, 0]))
        1.0
        """
        xp = self.check_points(xp)
        return self._horizon(self.x0[0] + xp[..., 0] / self.gamma0)


# --- proper length ----------------------------------------------------------------------

_FRAMES = ("rear", "common")


def proper_length(motion, l_rear, l_front, t, frame="rear"):
    r"""Proper length between two points on the x-axis of a body, at the rear's lab time t.

    The two points have proper offsets ``(l_rear, 0, 0)`` and ``(l_front, 0, 0)``.

    ``frame="rear"`` (default): the length the rear point measures in its momentary rest
    frame at lab time ``t``: the interval from the rear event :math:`E_r` to the event
    :math:`E_f` of the front worldline simultaneous with it in that frame,

    .. math:: L = \sqrt{|\Delta\mathbf x|^2 - \Delta t^2}, \qquad
              \Delta t = \mathbf v_r\cdot\Delta\mathbf x ,

    found by a safeguarded Newton iteration. It works for every motion and is constant,
    ``l_front - l_rear``, for a :class:`BornRigid` body. For Bell's ships starting from rest
    with proper distance :math:`L_0` it is
    :math:`L_0\cosh\varphi + \sqrt{L_0^2\sinh^2\varphi + \alpha^{-2}} - \alpha^{-1}`
    (:math:`\varphi` the rear's rapidity): about :math:`\gamma(t) L_0` while
    :math:`\alpha L_0 \sinh\varphi \ll 1`, later :math:`L_0 e^{\varphi} \approx 2\gamma L_0`
    (the front ship, seen at the rear's simultaneous moment, is then faster than the rear).

    ``frame="common"``: the textbook Bell's-spaceship length. When both points move with
    the same velocity v at lab time t (:class:`EqualAcceleration`, :class:`~relcourse.Inertial`),
    their separation :math:`\Delta\mathbf x` at lab time t measured in the frame moving with
    v, where both are momentarily at rest:

    .. math:: L = \sqrt{|\Delta\mathbf x|^2 + \gamma^2(\mathbf v\cdot\Delta\mathbf x)^2}
              \;(= \gamma(t)\,\Delta x \text{ along x}).

    For Bell's ships it is exactly :math:`\gamma(t) L_0/\gamma_0`, with
    :math:`L_0` = ``l_front - l_rear`` their proper distance at lab time 0.

    Parameters
    ----------
    motion : Motion
    l_rear, l_front : float or array_like
        Proper x-offsets of the two points; ``l_front > l_rear``.
    t : float or array_like
        Lab time(s) of the rear event; all three broadcast together.
    frame : {"rear", "common"}

    Returns
    -------
    numpy.ndarray, shape of the broadcast inputs

    Raises
    ------
    ValueError
        ``l_front <= l_rear``, an unknown ``frame``, or ``frame="common"`` for two points
        whose velocities differ at t (a Born-rigid body: use ``frame="rear"``).

    Notes
    -----
    Not an equation of the paper: its section 3.1 states the result in words (the
    string between Bell's ships stretches; a Born-rigid rod keeps its proper length).

    Examples
    --------
    >>> import relcourse as rc
    >>> float(rc.proper_length(rc.BornRigid(0.5), -1.0, 1.0, 7.0))   # rigid: constant
    2.0...
    >>> ships = rc.EqualAcceleration(0.5)
    >>> rc.proper_length(ships, 0.0, 1.0, [0.0, 2.0, 4.0], frame="common")   # gamma(t)
    array([1.        , 1.41421356, 2.23606798])
    >>> rc.proper_length(ships, 0.0, 1.0, [0.0, 2.0, 4.0])     # the rear ship's measure
    array([1.        , 1.65028154, 3.0644951 ])
    """
    if not isinstance(motion, Motion):
        raise TypeError(f"motion: must be a relcourse Motion; got {type(motion).__name__}")
    if frame not in _FRAMES:
        raise ValueError(f"frame: must be one of {_FRAMES}; got {frame!r}")
    vals = [check_finite(name, v, limit=MAX_COORDINATE)
            for name, v in (("l_rear", l_rear), ("l_front", l_front), ("t", t))]
    shape = broadcast_checked(*zip(("l_rear", "l_front", "t"), (v.shape for v in vals),
                                   strict=True))
    lr, lf, tt = (np.broadcast_to(v, shape) for v in vals)
    if not np.all(lf > lr):
        raise ValueError("l_front: must be > l_rear (the rear point is the one behind)")
    shape = tt.shape
    zeros = np.zeros(shape)
    pr = np.stack([lr, zeros, zeros], axis=-1)
    pf = np.stack([lf, zeros, zeros], axis=-1)
    xr = np.asarray(motion.position(pr, tt), dtype=float)
    vr = np.asarray(motion.velocity(pr, tt), dtype=float)
    if frame == "common":
        xf = np.asarray(motion.position(pf, tt), dtype=float)
        vf = np.asarray(motion.velocity(pf, tt), dtype=float)
        dv = np.max(np.abs(vf - vr), initial=0.0)
        if dv > 1e-12:
            raise ValueError(
                f"frame: 'common' needs the two points to share a velocity at lab time t "
                f"(true for EqualAcceleration and Inertial); here they differ by up to "
                f"{dv:.3g}. Use frame='rear' (e.g. for a BornRigid body)."
            )
        d = xf - xr
        vd = np.einsum("...i,...i->...", vr, d)
        g2 = 1.0 / _one_minus_sumsq(vr)
        return np.sqrt(np.einsum("...i,...i->...", d, d) + g2 * vd * vd)
    # frame == "rear": solve f(s) = (s - t) - v_r . (x_f(s) - x_r) = 0; f' = 1 - v_r.v_f > 0
    omb2 = _one_minus_sumsq(vr)
    speed = np.sqrt(np.einsum("...i,...i->...", vr, vr))
    slope_min = omb2 / (1.0 + speed)  # 1 - |v_r| <= f'

    def f_and_df(s):
        xf = np.asarray(motion.position(pf, s), dtype=float)
        vf = np.asarray(motion.velocity(pf, s), dtype=float)
        d = xf - xr
        return (s - tt) - np.einsum("...i,...i->...", vr, d), (
            1.0 - np.einsum("...i,...i->...", vr, vf)
        ), d

    f0, _, _ = f_and_df(tt)
    reach = np.abs(f0) / slope_min * (1.0 + 1e-9) + 1e-300
    lo = np.where(f0 > 0, tt - reach, tt)
    hi = np.where(f0 > 0, tt, tt + reach)
    s = tt.copy()
    scale = np.abs(tt) + reach + 1.0
    for _ in range(200):
        f, df, d = f_and_df(s)
        lo = np.where(f < 0, s, lo)
        hi = np.where(f > 0, s, hi)
        with np.errstate(divide="ignore", invalid="ignore"):
            sn = s - f / df
        bad = ~((sn >= lo) & (sn <= hi))
        sn = np.where(bad, 0.5 * (lo + hi), sn)
        step = np.abs(sn - s)
        s = np.where(f == 0, s, sn)
        if np.all((step <= 4 * np.finfo(float).eps * scale) | (f == 0)):
            break
    _, _, d = f_and_df(s)
    # At the root dt = v_r . d, so |d|^2 - dt^2 = |d|^2 (1 - |v_r|^2) + |v_r x d|^2:
    # no cancellation even when the rear moves near c.
    cr = np.cross(vr, d)
    L2 = np.einsum("...i,...i->...", d, d) * omb2 + np.einsum("...i,...i->...", cr, cr)
    return np.sqrt(L2)
