r"""Symbolic geometry of apparent shapes (sympy): the paper's closed forms, derived.

Everything here is *derived* by sympy from the light-cone condition, not typed in from the
paper, so a notebook can show where each formula comes from:

- :func:`apparent_map_inertial`: the apparent position of a point of an inertial body moving
  with speed ``beta`` along x, at any observation time, with an optional offset ``a``.
- Its specialisations: the paper's sphere (:func:`apparent_sphere`, eqs. 15-16), the shift
  of eq. 17 (:func:`sphere_offset_shift`, corrected sign), the horizontal rod
  (:func:`apparent_rod`, eq. 22 on its corrected domain) and the vertical line
  (:func:`apparent_vertical_line` and :func:`vertical_line_asymptotes`, eq. 23 with the
  centre offset of the asymptotes restored).
- Differential geometry: :func:`induced_metric` (eq. 26), :func:`gaussian_curvature`
  (second fundamental form), :func:`gaussian_curvature_from_metric` (Brioschi, intrinsic),
  :func:`scalar_curvature` (eq. 27, R = 2K), :func:`curve_curvature` and
  :func:`curve_torsion` (eq. 28).
- The cone-tangency argument of eqs. 18-21 for the circular silhouette (Penrose 1959):
  :func:`tangent_cone_rest`, :func:`boost_null_direction`, :func:`cone_eq21`,
  :func:`boost_cone` and :func:`circular_silhouette_proof`.
- :func:`lambdify_map`: any of these expressions as a vectorised numpy function.

Conventions are the package's (c = 1, observer at rest at the origin): a point with proper
offset ``xp`` of a body moving with velocity ``beta`` along x, reference point at ``a`` at
lab time 0, is at ``a + (beta t + xp_x sqrt(1 - beta^2), xp_y, xp_z)`` at lab time t, and
its apparent position at ``t_obs`` is its position at the emission time ``t_em < t_obs``
with ``t_obs - t_em = |x(t_em)|``. The standard symbols (with the assumptions the
simplifications need: ``beta``, ``t_obs`` real, ``r`` positive, ...) live in :data:`sym`.

>>> from relcourse.symbolic import apparent_sphere, sym
>>> apparent_sphere(t_obs=0)[0]                       # the paper's eq. (16)
-r*(beta - sin(phi)*sin(theta))/sqrt(1 - beta**2)
"""

__all__ = [
    "Cone",
    "SilhouetteProof",
    "apparent_map_inertial",
    "apparent_rod",
    "apparent_sphere",
    "apparent_vertical_line",
    "boost_cone",
    "boost_null_direction",
    "circular_silhouette_proof",
    "cone_eq21",
    "curve_curvature",
    "curve_torsion",
    "emission_time_inertial",
    "gaussian_curvature",
    "gaussian_curvature_from_metric",
    "induced_metric",
    "lambdify_map",
    "lorentz_boost",
    "paper_sphere",
    "scalar_curvature",
    "sphere_offset_shift",
    "sym",
    "tangent_cone_rest",
    "vertical_line_asymptotes",
]

from dataclasses import dataclass, field
from functools import lru_cache
from types import MappingProxyType, SimpleNamespace

import numpy as np
import sympy as sp

from .errors import RelativityError, as_real_array

#: The standard symbols, with the assumptions the simplifications rely on.
#:
#: ``beta, t_obs, t, lam, ell, psi`` and the components of ``a`` and ``xp`` are real; ``r``
#: and ``omega_p`` (a rest-frame cone half-angle) are positive; ``theta, phi`` are the
#: paper's sphere angles, ``chi, xi`` the polar and azimuth angles of a cone axis;
#: ``offset`` is the scalar ``a`` of eq. (17) and ``z`` the height along a vertical line.
sym = SimpleNamespace(
    beta=sp.Symbol("beta", real=True),
    t_obs=sp.Symbol("t_obs", real=True),
    t=sp.Symbol("t", real=True),
    r=sp.Symbol("r", positive=True),
    theta=sp.Symbol("theta", real=True),
    phi=sp.Symbol("phi", real=True),
    lam=sp.Symbol("lambda", real=True),
    ell=sp.Symbol("ell", real=True),
    a=sp.symbols("a_x a_y a_z", real=True),
    xp=sp.symbols("x' y' z'", real=True),
    psi=sp.Symbol("psi", real=True),
    omega_p=sp.Symbol("omega'", positive=True),
    chi=sp.Symbol("chi", real=True),
    xi=sp.Symbol("xi", real=True),
    offset=sp.Symbol("a", real=True),
    z=sp.Symbol("z", real=True),
)

# Internal generic symbols of the derivation: the point's lab position P at t = t_obs, and
# W = sqrt(1 - beta^2) > 0 (declared positive so that sqrt(W^2 r^2) = W r).
_P = sp.symbols("P_x P_y P_z", real=True)
_W = sp.Symbol("W", positive=True)
_B = sp.Symbol("b", real=True)
_T = sp.Symbol("T", real=True)
_TT = sp.Symbol("tt", real=True)


# ----------------------------------------------------------------------------- validation
def _sympify(name, value):
    """A sympy expression from a real number or a sympy object, never from text.

    Text (sympify would parse and evaluate it), None, bool and complex numbers (whose
    imaginary part sympify may silently drop) raise ValueError; numeric values must be
    finite and real (RelativityError otherwise).
    """
    if value is None or isinstance(value, str | bytes | bool | np.bool_):
        raise ValueError(
            f"{name}: must be a real number or a sympy expression; got {type(value).__name__} "
            f"{value!r}"
        )
    if isinstance(value, complex | np.complexfloating):
        raise ValueError(f"{name}: must be real; got the complex value {value!r}")
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]
        if isinstance(value, np.complexfloating | np.bool_):
            raise ValueError(f"{name}: must be a real number; got {value!r}")
    try:
        e = sp.sympify(value, strict=True)
    except (sp.SympifyError, TypeError, ValueError) as exc:
        raise ValueError(f"{name}: must be a number or a sympy expression; got {value!r}") from exc
    if isinstance(e, sp.logic.boolalg.Boolean) and not isinstance(e, sp.Expr):
        raise ValueError(f"{name}: must be a number or a sympy expression; got {value!r}")
    if e.is_number and not (e.is_finite and e.is_extended_real):
        raise RelativityError(f"{name}: must be a finite real number; got {value!r}")
    return e


def _check_speed(name, beta):
    """sympify ``beta`` (scalar); numeric values must be finite with |beta| < 1."""
    b = _sympify(name, beta)
    if b.is_number:
        v = complex(b.evalf())
        if not (np.isfinite(v.real) and v.imag == 0):
            raise RelativityError(f"{name}: must be a finite real number; got {beta!r}")
        if not abs(v.real) < 1:
            raise RelativityError(f"{name}: |beta| must be < 1 (c = 1); got {v.real!r}")
    return b


def _check_vector3(name, value):
    """A 3-component column Matrix of sympy expressions (numbers must be finite)."""
    if isinstance(value, sp.MatrixBase):
        if len(value) != 3:
            raise ValueError(f"{name}: must have 3 components; got shape {value.shape}")
        items = list(value)
    else:
        try:
            items = list(value)
        except TypeError as exc:
            raise ValueError(f"{name}: must be a 3-vector; got {value!r}") from exc
        if len(items) != 3:
            raise ValueError(f"{name}: must have 3 components; got {len(items)}")
    out = [_sympify(f"{name}[{k}]", item) for k, item in enumerate(items)]
    return sp.Matrix(out)


def _check_velocity(name, beta):
    """A scalar speed along x becomes (beta, 0, 0); a 3-vector is checked for |beta| < 1."""
    if isinstance(beta, sp.MatrixBase) or np.ndim(beta) == 1:
        b = _check_vector3(name, beta)
    else:
        b = sp.Matrix([_check_speed(name, beta), 0, 0])
    b2 = b.dot(b)
    if b2.is_number and not float(b2) < 1:
        raise RelativityError(f"{name}: |beta| must be < 1 (c = 1); got |beta| = "
                              f"{float(sp.sqrt(b2)):.15g}")
    return b


def _check_symbol(name, s):
    if not isinstance(s, sp.Symbol):
        raise ValueError(f"{name}: must be a sympy Symbol (the parameter); got {s!r}")
    return s


# ----------------------------------------------------------------------------- derivation
@lru_cache(maxsize=1)
def _light_cone_solution():
    """Solve the light-cone condition once, for a generic present position P.

    The point is at ``x(t) = P + b (t - T) e_x`` (P: its lab position at t = T = t_obs).
    The condition ``(T - t)^2 = |x(t)|^2`` is a quadratic in t; of its two roots the
    emission time is the one with ``t < T``. Its square root ``sqrt(R)`` is returned
    separately, with R reduced by ``b^2 = 1 - W^2``.

    Returns ``(tau, S, R)``: the delay ``T - t_em`` as a rational function of
    ``(P, b, W, S)``, the dummy S standing for ``sqrt(R)`` in it, and the radicand R.
    """
    world = sp.Matrix(_P) + sp.Matrix([_B * (_TT - _T), 0, 0])
    condition = sp.expand((_T - _TT) ** 2 - world.dot(world))
    roots = sp.solve(condition, _TT)
    # Pick the past root at a generic sample point. Exactly one root has t < T for every
    # |b| < 1 (the product of the two delays is -|P|^2/(1 - b^2) < 0), and each root is one
    # fixed branch of the square root, so one sample decides.
    sample = {_B: sp.Rational(3, 5), _T: sp.Rational(7, 3), _P[0]: sp.Rational(1, 2),
              _P[1]: -1, _P[2]: sp.Rational(1, 3)}
    past = [q for q in roots if (q.subs(sample) - sample[_T]).evalf() < 0]
    if len(past) != 1:  # pragma: no cover - a change in sympy's solve output
        raise RuntimeError(f"light-cone condition: expected one past root; got {roots}")
    t_em = past[0]
    (root,) = [q for q in t_em.atoms(sp.Pow) if q.exp == sp.S.Half]
    S = sp.Dummy("S")
    # T - t_em as a rational function of (P, b, S); its denominator 1 - b^2 becomes W^2.
    tau = sp.cancel(sp.cancel(_T - t_em.subs(root, S)).subs(_B**2, 1 - _W**2))
    R = sp.Poly(sp.expand(root.base), _B).rem(sp.Poly(_B**2 - 1 + _W**2, _B)).as_expr()
    return tau, S, sp.collect(sp.expand(R), _W)


def _simplest(*candidates):
    return min(candidates, key=sp.count_ops)


def _tidy_radicand(R):
    """A simpler equal form of a radicand: trig-simplified and factored (W > 0)."""
    expanded = sp.expand(R)
    if expanded.has(sp.sin, sp.cos):
        expanded = sp.trigsimp(expanded)
    return _simplest(R, expanded, sp.factor(expanded))


def _apparent_from_present(P_sub, beta):
    """Apparent position, and delay, of the point whose lab position at t_obs is P_sub.

    For a Symbol ``beta``, ``P_sub`` contains the positive symbol ``_W`` standing for
    sqrt(1 - beta^2), and the result keeps it (see :func:`_finish`); otherwise ``_W`` is
    replaced at once.
    """
    tau_S, S, R = _light_cone_solution()
    subs = dict(zip(_P, P_sub, strict=True))
    tau, R = tau_S.subs(subs).subs(_B, beta), R.subs(subs).subs(_B, beta)
    if not isinstance(beta, sp.Symbol):
        tau, R = _finish(tau, beta), _finish(R, beta)
    root = sp.sqrt(_tidy_radicand(R))
    x = sp.Matrix(P_sub) - sp.Matrix([beta * tau, 0, 0])
    if isinstance(beta, sp.Symbol):
        # Reduce the numerators by beta^2 = 1 - W^2 (S, the square root, kept opaque).
        reduced = []
        for e in (x[0], tau):
            num, den = sp.fraction(sp.together(e))
            try:
                num = sp.Poly(sp.expand(num), beta).rem(sp.Poly(beta**2 - 1 + _W**2, beta))
            except sp.PolynomialError:      # beta enters non-polynomially: leave it
                reduced.append(sp.cancel(e))
                continue
            reduced.append(_simplest(sp.factor(num.as_expr() / den), sp.cancel(e)))
        x[0], tau = reduced
    x, tau = x.subs(S, root), tau.subs(S, root)
    x = x.applyfunc(lambda e: _simplest(e, sp.factor(sp.cancel(e))))
    return x, _simplest(tau, sp.factor(sp.cancel(tau)))


def _finish(expr, beta):
    """Replace the internal W by sqrt(1 - beta^2) (numeric for a numeric beta)."""
    return expr.subs(_W, sp.sqrt(1 - beta**2))


def _present_position(xp, beta, t_obs, a):
    """Lab position at t_obs of the point with proper offset xp (W for sqrt(1 - beta^2))."""
    W = _W if isinstance(beta, sp.Symbol) else sp.sqrt(1 - beta**2)
    return [a[0] + beta * t_obs + W * xp[0], a[1] + xp[1], a[2] + xp[2]]


def _map_inputs(xp, beta, t_obs, a):
    beta = _check_speed("beta", beta)
    t_obs = _sympify("t_obs", t_obs)
    xp = _check_vector3("xp", sym.xp if xp is None else xp)
    a = _check_vector3("a", (0, 0, 0) if a is None else a)
    return xp, beta, t_obs, a


def apparent_map_inertial(xp=None, beta=sym.beta, t_obs=sym.t_obs, a=None):
    r"""Apparent position of a point of an inertial body moving along x, as a sympy Matrix.

    With :math:`\mathbf p = \mathbf a + (\beta t_{obs} + x'\sqrt{1-\beta^2}, y', z')` the
    point's lab position at :math:`t_{obs}`, the light-cone condition
    :math:`(t_{obs} - t)^2 = |\mathbf p + \beta(t - t_{obs})\hat x|^2`, solved by sympy for
    its past root, gives

    .. math::
        x_{app} = \frac{p_x - \beta\sqrt{p_x^2 + (1-\beta^2)(p_y^2 + p_z^2)}}{1-\beta^2},
        \qquad y_{app} = p_y,\quad z_{app} = p_z .

    Parameters
    ----------
    xp : sequence of 3 sympy expressions, optional
        Proper offset (x', y', z') of the point (default: the symbols ``sym.xp``).
    beta : sympy expression or number, optional
        Speed along +x (default ``sym.beta``); a number must satisfy |beta| < 1.
    t_obs : sympy expression or number, optional
        Observation time (default ``sym.t_obs``).
    a : sequence of 3, optional
        Lab position of the body's reference point at lab time 0 (default 0).

    Returns
    -------
    sympy.Matrix, shape (3, 1)

    Raises
    ------
    RelativityError
        For a numeric |beta| >= 1 or a non-finite number.
    ValueError
        If ``xp`` or ``a`` does not have 3 components.

    Notes
    -----
    The paper's eq. (10) with :math:`\boldsymbol\beta = \beta\hat x` (errata 1-3): the
    paper's :math:`\boldsymbol\sigma + \boldsymbol\beta\gamma^2(\Omega +
    \boldsymbol\beta\cdot\boldsymbol\sigma - \sqrt D)`. Nothing is copied from it: the root
    is selected by requiring :math:`t_{em} < t_{obs}`.

    Examples
    --------
    >>> import sympy as sp
    >>> from relcourse.symbolic import apparent_map_inertial
    >>> apparent_map_inertial(xp=(0, 0, 0), beta=0.5, t_obs=1)[0]      # fig. 2: 1/3
    0.333333333333333
    >>> apparent_map_inertial(xp=(0, 0, 0), beta=sp.Rational(4, 5), t_obs=-1)[0]   # eq. 24
    -4
    """
    xp, beta, t_obs, a = _map_inputs(xp, beta, t_obs, a)
    x_app, _ = _apparent_from_present(_present_position(xp, beta, t_obs, a), beta)
    return x_app.applyfunc(lambda e: _finish(e, beta))


def emission_time_inertial(xp=None, beta=sym.beta, t_obs=sym.t_obs, a=None):
    r"""Emission time :math:`t_{em}` of the light seen at :math:`t_{obs}` (sympy).

    .. math::
        t_{em} = t_{obs} - \frac{\sqrt{p_x^2 + (1-\beta^2)(p_y^2+p_z^2)} - \beta p_x}
                 {1-\beta^2}

    with :math:`\mathbf p` the point's lab position at :math:`t_{obs}` (see
    :func:`apparent_map_inertial`, same parameters).

    Notes
    -----
    The paper's eq. (extra1), minus root, converted from the body's clock to the lab's.

    Examples
    --------
    >>> from relcourse.symbolic import emission_time_inertial
    >>> emission_time_inertial(xp=(0, 0, 0), beta=0.5, t_obs=1)        # fig. 2: 2/3
    0.666666666666667
    """
    xp, beta, t_obs, a = _map_inputs(xp, beta, t_obs, a)
    _, tau = _apparent_from_present(_present_position(xp, beta, t_obs, a), beta)
    return _finish(t_obs - tau, beta)


# ----------------------------------------------------------------------------- the shapes
def paper_sphere(r=sym.r, theta=sym.theta, phi=sym.phi):
    r"""The paper's sphere parametrisation (proper offsets), as a sympy Matrix.

    .. math:: \mathbf x' = (r\sin\theta\sin\phi,\ r\sin\theta\cos\phi,\ r\cos\theta)

    Notes
    -----
    The paper's eq. (3); with it the point (pi/2, pi/2) lies on the x-axis (erratum 23).

    Examples
    --------
    >>> from relcourse.symbolic import paper_sphere
    >>> list(paper_sphere())
    [r*sin(phi)*sin(theta), r*sin(theta)*cos(phi), r*cos(theta)]
    """
    return sp.Matrix([r * sp.sin(theta) * sp.sin(phi), r * sp.sin(theta) * sp.cos(phi),
                      r * sp.cos(theta)])


def apparent_sphere(beta=sym.beta, t_obs=sym.t_obs, r=sym.r, a=None, theta=sym.theta,
                    phi=sym.phi):
    r"""Apparent shape :math:`\mathbf x_s(\theta, \phi)` of a sphere moving along x (sympy).

    For :math:`\mathbf a = 0` the x-component is the paper's eq. (15),

    .. math::
        x_s = \frac{\beta t_{obs} + \sqrt{1-\beta^2}\,r\sin\theta\sin\phi - \beta\sqrt{
        (1-\beta^2)r^2 + \beta t_{obs}(2r\sin\theta\sin\phi\sqrt{1-\beta^2}+\beta t_{obs})}}
        {1-\beta^2},

    y and z unchanged; at :math:`t_{obs} = 0` it is eq. (16),
    :math:`x_s = (r\sin\theta\sin\phi - r\beta)/\sqrt{1-\beta^2}`.

    Parameters
    ----------
    beta, t_obs : sympy expression or number
    r : sympy expression or number
        Proper radius.
    a : sequence of 3, optional
        Lab position of the centre at lab time 0 (default 0).
    theta, phi : sympy Symbol
        The paper's angles (:func:`paper_sphere`).

    Returns
    -------
    sympy.Matrix, shape (3, 1)

    Notes
    -----
    The paper's eqs. (14)-(16) (errata 8-9), derived from
    :func:`apparent_map_inertial` by substitution and simplification of the radicand.

    Examples
    --------
    >>> from relcourse.symbolic import apparent_sphere
    >>> apparent_sphere(beta=0)[0]                 # at rest: the sphere itself
    r*sin(phi)*sin(theta)
    """
    xp = paper_sphere(r, theta, phi)
    return apparent_map_inertial(xp=xp, beta=beta, t_obs=t_obs, a=a)


def sphere_offset_shift(beta=sym.beta, r=sym.r, a=sym.offset, theta=sym.theta,
                        phi=sym.phi):
    r"""Eq. (17), corrected: the x-shift of the apparent sphere at :math:`t_{obs}=0` when
    its centre starts at (a, 0, 0) instead of the origin.

    .. math::
        \Delta x = \frac{a - \beta\left(\sqrt{a^2 + 2a\sqrt{1-\beta^2}\,r\sin\theta\sin\phi
        + (1-\beta^2)r^2} - \sqrt{1-\beta^2}\,r\right)}{1-\beta^2}

    Returns
    -------
    sympy expression

    Notes
    -----
    The paper's eq. (17) prints ``+`` before the last :math:`\sqrt{1-\beta^2}\,r`; the
    correct sign is ``-`` (erratum 10): with it :math:`\Delta x = 0` at a = 0.

    Examples
    --------
    >>> from relcourse.symbolic import sphere_offset_shift
    >>> sphere_offset_shift(a=0)
    0
    """
    beta = _check_speed("beta", beta)
    xp = paper_sphere(r, theta, phi)
    shifted, _ = _apparent_from_present(_present_position(xp, beta, 0, (a, 0, 0)), beta)
    centred, _ = _apparent_from_present(_present_position(xp, beta, 0, (0, 0, 0)), beta)
    return _finish(sp.cancel(shifted[0] - centred[0]), beta)


def apparent_rod(beta=sym.beta, t_obs=sym.t_obs, ell=sym.ell, lam=sym.lam):
    r"""The horizontal rod, eq. (22) on its corrected domain (sympy Piecewise).

    The rod :math:`\lambda\,(\ell, 0, 0)` (proper length :math:`|\ell|`), reference end at
    the origin at t = 0, moving along its length. With
    :math:`q = \beta t_{obs} + \ell\lambda\sqrt{1-\beta^2}` (its actual position at
    :math:`t_{obs}`),

    .. math:: x = \frac{q}{1 + \beta\,\mathrm{sgn}\,q},\qquad y = z = 0 .

    Returns
    -------
    sympy.Matrix, shape (3, 1)
        The x-component is a ``Piecewise`` in the sign of q.

    Notes
    -----
    The paper's eq. (22) gives only the ``1 + beta`` branch, valid where the image is at
    x > 0 (erratum 14): fig. 10 (t_obs < 0) needs the ``1 - beta`` branch. Derived from
    :func:`apparent_map_inertial`, where the square root is :math:`|q|`.

    Examples
    --------
    >>> from relcourse.symbolic import apparent_rod
    >>> apparent_rod(beta=0.7, t_obs=-10, ell=4, lam=1)[0]    # erratum 14
    -13.8114...
    """
    beta = _check_speed("beta", beta)
    t_obs = _sympify("t_obs", t_obs)
    ell = _sympify("ell", ell)
    lam = _sympify("lam", lam)
    q = beta * t_obs + ell * lam * sp.sqrt(1 - beta**2)
    # The derived map for a point whose lab position at t_obs is (Q, 0, 0): the square root
    # of the light-cone solution is |Q|; on each sign of Q it is +-Q.
    Q = sp.Dummy("Q", real=True)
    x, _ = _apparent_from_present([Q, 0, 0], beta)
    x = _finish(x[0], beta)
    if q.is_number:
        return sp.Matrix([x.subs(Q, q), 0, 0])
    branches = [sp.factor(sp.simplify(x.subs(sp.Abs(Q), s * Q))).subs(Q, q) for s in (1, -1)]
    piece = sp.Piecewise((branches[0], q >= 0), (branches[1], True))
    return sp.Matrix([piece, 0, 0])


def apparent_vertical_line(beta=sym.beta, t_obs=sym.t_obs, ell=sym.ell, lam=sym.lam):
    r"""The vertical line :math:`\lambda(0, 0, \ell)`, eq. (23) (sympy Matrix).

    .. math::
        \mathbf x(\lambda) = \left(\frac{\beta t_{obs} - \beta\sqrt{t_{obs}^2\beta^2
        + \ell^2\lambda^2(1-\beta^2)}}{1-\beta^2},\ 0,\ \ell\lambda\right)

    The line lies along z; the paper's text calls that coordinate y (erratum 15).

    Notes
    -----
    The paper's eq. (23), derived from :func:`apparent_map_inertial`.

    Examples
    --------
    >>> from relcourse.symbolic import apparent_vertical_line
    >>> apparent_vertical_line(t_obs=0)[0]          # two half-lines through the origin
    -beta*Abs(ell)*Abs(lambda)/sqrt(1 - beta**2)
    """
    return apparent_map_inertial(xp=(0, 0, lam * ell), beta=beta, t_obs=t_obs)


def vertical_line_asymptotes(beta=sym.beta, t_obs=sym.t_obs, z=sym.z):
    r"""The asymptotes of the apparent vertical line (a hyperbola), corrected.

    .. math:: x(z) = \frac{\beta t_{obs}}{1-\beta^2} \mp \frac{\beta z}{\sqrt{1-\beta^2}}
              \quad (z \to \pm\infty)

    Returns
    -------
    (sympy expression, sympy expression)
        x(z) of the asymptote for z -> +infinity and for z -> -infinity.

    Notes
    -----
    Computed as limits of :func:`apparent_vertical_line` (slope :math:`\lim x/z`, then the
    intercept). The paper's asymptotes :math:`\pm\beta z/\sqrt{1-\beta^2}` omit the centre
    offset :math:`\beta\gamma^2 t_{obs}` (errata 16-17); they pass through the origin
    only at :math:`t_{obs} = 0`.

    Examples
    --------
    >>> from relcourse.symbolic import vertical_line_asymptotes
    >>> import sympy as sp
    >>> vertical_line_asymptotes(beta=sp.Rational(3, 5), t_obs=5)   # erratum 17: 4.6875
    (75/16 - 3*z/4, 3*z/4 + 75/16)
    """
    beta = _check_speed("beta", beta)
    s = sp.Symbol("s", positive=True)
    out = []
    for sign in (1, -1):
        x = apparent_map_inertial(xp=(0, 0, sign * s), beta=beta, t_obs=t_obs)[0]
        x = x.subs(sp.sqrt(1 - beta**2), _W) if isinstance(beta, sp.Symbol) else x
        slope = sp.limit(x / s, s, sp.oo)
        intercept = sp.limit(sp.simplify(x - slope * s), s, sp.oo)
        line = _finish(sp.factor(intercept) + sign * slope * z, beta)
        out.append(line if isinstance(beta, sp.Symbol) else sp.expand(line))
    return tuple(out)


# --------------------------------------------------------------------- differential geometry
def _surface_inputs(X, u, v):
    X = _check_vector3("X", X)
    return X, _check_symbol("u", u), _check_symbol("v", v)


def induced_metric(X, u, v, simplify=True):
    r"""Induced (first fundamental form) metric of a parametrised surface X(u, v).

    .. math:: g_{ij} = \frac{\partial\mathbf X}{\partial u^i}\cdot
              \frac{\partial\mathbf X}{\partial u^j},\qquad (u^1, u^2) = (u, v)

    Parameters
    ----------
    X : sequence of 3 sympy expressions
    u, v : sympy Symbol
    simplify : bool
        Simplify the entries (``sympy.simplify``).

    Returns
    -------
    sympy.Matrix, shape (2, 2)

    Notes
    -----
    The paper's eqs. (newMetric) and (26) (erratum 21).

    Examples
    --------
    >>> from relcourse.symbolic import induced_metric, paper_sphere, sym
    >>> induced_metric(paper_sphere(), sym.theta, sym.phi)
    Matrix([
    [r**2,                 0],
    [   0, r**2*sin(theta)**2]])
    """
    X, u, v = _surface_inputs(X, u, v)
    J = X.jacobian([u, v])
    g = J.T * J
    return g.applyfunc(sp.simplify) if simplify else g


def gaussian_curvature(X, u, v, simplify=False):
    r"""Gaussian curvature of a parametrised surface X(u, v), via the second fundamental form.

    With :math:`\mathbf N = \mathbf X_u\times\mathbf X_v` (so :math:`|\mathbf N|^2 =
    EG - F^2`),

    .. math::
        K = \frac{(\mathbf X_{uu}\cdot\mathbf N)(\mathbf X_{vv}\cdot\mathbf N)
            - (\mathbf X_{uv}\cdot\mathbf N)^2}{|\mathbf N|^4}

    (no square roots). See :func:`gaussian_curvature_from_metric` for the intrinsic form.

    Parameters
    ----------
    X : sequence of 3 sympy expressions
    u, v : sympy Symbol
    simplify : bool
        Apply ``sympy.simplify`` (can be slow; evaluate numerically instead if it is).

    Returns
    -------
    sympy expression

    Notes
    -----
    The paper's eq. (27) gives :math:`R = 2K` for the apparent sphere (errata 22-25).

    Examples
    --------
    >>> from relcourse.symbolic import gaussian_curvature, paper_sphere, sym
    >>> gaussian_curvature(paper_sphere(), sym.theta, sym.phi, simplify=True)
    r**(-2)
    """
    X, u, v = _surface_inputs(X, u, v)
    Xu, Xv = X.diff(u), X.diff(v)
    N = Xu.cross(Xv)
    L, M, Nn = X.diff(u, 2).dot(N), X.diff(u, v).dot(N), X.diff(v, 2).dot(N)
    K = (L * Nn - M**2) / N.dot(N) ** 2
    return sp.simplify(K) if simplify else K


def gaussian_curvature_from_metric(g, u, v, simplify=False):
    r"""Gaussian curvature from a 2x2 metric alone (Brioschi's formula, intrinsic).

    .. math::
        K = \frac{1}{(EG - F^2)^2}\left(
        \begin{vmatrix} -\tfrac12 E_{vv} + F_{uv} - \tfrac12 G_{uu} & \tfrac12 E_u &
        F_u - \tfrac12 E_v \\ F_v - \tfrac12 G_u & E & F \\ \tfrac12 G_v & F & G
        \end{vmatrix} -
        \begin{vmatrix} 0 & \tfrac12 E_v & \tfrac12 G_u \\ \tfrac12 E_v & E & F \\
        \tfrac12 G_u & F & G \end{vmatrix}\right)

    Parameters
    ----------
    g : 2x2 sympy Matrix (or nested sequence)
        ``[[E, F], [F, G]]`` in the coordinates (u, v).
    u, v : sympy Symbol
    simplify : bool

    Notes
    -----
    Used to get the paper's eq. (27) from its metric (26) (erratum 22).

    Examples
    --------
    >>> import sympy as sp
    >>> from relcourse.symbolic import gaussian_curvature_from_metric
    >>> u, v = sp.symbols("u v", real=True)
    >>> gaussian_curvature_from_metric([[1, 0], [0, sp.cos(u)**2]], u, v, simplify=True)
    1
    """
    g = sp.Matrix(g)
    if g.shape != (2, 2):
        raise ValueError(f"g: must be a 2x2 metric; got shape {g.shape}")
    if sp.simplify(g[0, 1] - g[1, 0]) != 0:
        raise ValueError("g: must be symmetric (g[0, 1] == g[1, 0])")
    u, v = _check_symbol("u", u), _check_symbol("v", v)
    E, F, G = g[0, 0], g[0, 1], g[1, 1]
    half = sp.Rational(1, 2)
    A = sp.Matrix([
        [-half * E.diff(v, 2) + F.diff(u, v) - half * G.diff(u, 2), half * E.diff(u),
         F.diff(u) - half * E.diff(v)],
        [F.diff(v) - half * G.diff(u), E, F],
        [half * G.diff(v), F, G]])
    B = sp.Matrix([
        [0, half * E.diff(v), half * G.diff(u)],
        [half * E.diff(v), E, F],
        [half * G.diff(u), F, G]])
    K = (A.det() - B.det()) / (E * G - F**2) ** 2
    return sp.simplify(K) if simplify else K


def scalar_curvature(X, u, v, simplify=False):
    r"""Scalar (Ricci) curvature of a surface: :math:`R = 2K`.

    Notes
    -----
    The paper's eq. (27); in two dimensions the Riemann tensor has one independent
    component and :math:`R = 2K` (erratum 22).

    Examples
    --------
    >>> from relcourse.symbolic import scalar_curvature, paper_sphere, sym
    >>> scalar_curvature(paper_sphere(r=2), sym.theta, sym.phi, simplify=True)
    1/2
    """
    return 2 * gaussian_curvature(X, u, v, simplify=simplify)


def _curve_inputs(r, s):
    return _check_vector3("r", r), _check_symbol("s", s)


def curve_curvature(r, s, simplify=False):
    r"""Curvature of a parametrised space curve r(s) (any parameter, not only arc length).

    .. math:: \kappa = \frac{|\mathbf r'\times\mathbf r''|}{|\mathbf r'|^3}

    Notes
    -----
    The paper's eq. (28) for the apparent vertical line (errata 26-27).

    Examples
    --------
    >>> import sympy as sp
    >>> from relcourse.symbolic import curve_curvature
    >>> s = sp.Symbol("s", real=True)
    >>> curve_curvature([2 * sp.cos(s), 2 * sp.sin(s), 0], s, simplify=True)
    1/2
    """
    r, s = _curve_inputs(r, s)
    d1, d2 = r.diff(s), r.diff(s, 2)
    c = d1.cross(d2)
    k = sp.sqrt(c.dot(c)) / d1.dot(d1) ** sp.Rational(3, 2)
    return sp.simplify(k) if simplify else k


def curve_torsion(r, s, simplify=False):
    r"""Torsion of a parametrised space curve r(s) (any regular parameter).

    .. math:: \tau = \frac{(\mathbf r'\times\mathbf r'')\cdot\mathbf r'''}
              {|\mathbf r'\times\mathbf r''|^2}

    Notes
    -----
    The paper's eq. (28) (:math:`\tau = 0` for the apparent line, errata 26, 28) and
    erratum 29: the image of a plane curve whose plane does not contain the velocity is
    in general *not* planar.

    Examples
    --------
    >>> import sympy as sp
    >>> from relcourse.symbolic import curve_torsion
    >>> s = sp.Symbol("s", real=True)
    >>> curve_torsion([sp.cos(s), sp.sin(s), s], s, simplify=True)    # helix: b/(a^2+b^2)
    1/2
    """
    r, s = _curve_inputs(r, s)
    d1, d2, d3 = r.diff(s), r.diff(s, 2), r.diff(s, 3)
    c = d1.cross(d2)
    t = c.dot(d3) / c.dot(c)
    return sp.simplify(t) if simplify else t


# ------------------------------------------------------------------ numeric evaluation
def lambdify_map(expr, args):
    r"""A sympy expression or Matrix as a vectorised numpy function.

    Parameters
    ----------
    expr : sympy expression or Matrix
    args : sequence of sympy Symbol
        The function's positional arguments, in order.

    Returns
    -------
    callable
        ``f(*values)``: numpy broadcasting over the values. For an n-component Matrix the
        result has shape ``(..., n)`` (components stacked on the last axis, constant
        components broadcast); for a scalar expression, the broadcast shape.

    Examples
    --------
    >>> import numpy as np
    >>> from relcourse.symbolic import apparent_sphere, lambdify_map, sym
    >>> f = lambdify_map(apparent_sphere(t_obs=0), [sym.beta, sym.r, sym.theta, sym.phi])
    >>> f(0.6, 1.0, np.pi / 2, np.array([np.pi / 2, 0.0]))    # x = (1 - 0.6)/0.8 = 0.5
    array([[ 5.0000000e-01,  6.1232340e-17,  0.0000000e+00],
           [-7.5000000e-01,  1.0000000e+00,  6.1232340e-17]])
    """
    args = [_check_symbol(f"args[{i}]", s) for i, s in enumerate(args)]
    if isinstance(expr, sp.MatrixBase):
        funcs = [sp.lambdify(args, e, modules="numpy") for e in expr]

        def f(*values):
            vals = _numeric_args(args, values)
            comps = np.broadcast_arrays(*[_real_result(g(*vals)) for g in funcs])
            return np.stack(comps, axis=-1)
    else:
        g = sp.lambdify(args, _sympify("expr", expr), modules="numpy")

        def f(*values):
            vals = _numeric_args(args, values)
            out = _real_result(g(*vals))
            shape = np.broadcast_shapes(*[np.shape(x) for x in vals])
            return np.broadcast_to(out, shape).copy()

    f.__doc__ = f"numpy evaluation of {expr} at ({', '.join(map(str, args))})"
    return f


def _numeric_args(args, values):
    if len(values) != len(args):
        raise ValueError(f"values: the function takes {len(args)} argument(s) "
                         f"({', '.join(map(str, args))}); got {len(values)}")
    return [as_real_array(str(a), v) for a, v in zip(args, values, strict=True)]


def _real_result(out):
    arr = np.asarray(out)
    if arr.dtype.kind == "c":
        if np.any(arr.imag != 0):
            raise RelativityError("the expression is complex (not real) at these values, "
                                  "e.g. a square root of a negative number (|beta| >= 1?)")
        arr = arr.real
    return np.asarray(arr, dtype=float)


# --------------------------------------------------------- the cone-tangency argument (18-21)
def lorentz_boost(beta):
    r"""4x4 sympy matrix of the boost *from* the frame S' moving with ``beta`` *to* S.

    .. math::
        x^\mu = \Lambda^\mu{}_\nu x'^\nu:\quad \Lambda^0{}_0 = \gamma,\ \Lambda^0{}_i =
        \Lambda^i{}_0 = \gamma\beta_i,\ \Lambda^i{}_j = \delta_{ij}
        + \frac{\gamma^2}{1+\gamma}\beta_i\beta_j

    Its inverse (S -> S', the paper's :math:`\bar\Lambda`) is ``lorentz_boost(-beta)``.

    Parameters
    ----------
    beta : scalar (speed along x) or 3-vector

    Notes
    -----
    The paper's eq. (6) (coordinates (t, x, y, z)).

    Examples
    --------
    >>> from relcourse.symbolic import lorentz_boost
    >>> from sympy import Rational
    >>> lorentz_boost(Rational(3, 5))[:2, :2]
    Matrix([
    [5/4, 3/4],
    [3/4, 5/4]])
    """
    b = _check_velocity("beta", beta)
    b2 = b.dot(b)
    g = 1 / sp.sqrt(1 - b2)
    if b[1] == 0 and b[2] == 0:       # along x: the familiar 2x2 block, no cancellation needed
        L = sp.eye(4)
        L[0, 0] = L[1, 1] = g
        L[0, 1] = L[1, 0] = g * b[0]
        return L
    L = sp.zeros(4, 4)
    L[0, 0] = g
    for i in range(3):
        L[0, i + 1] = L[i + 1, 0] = g * b[i]
        for j in range(3):
            L[i + 1, j + 1] = sp.KroneckerDelta(i, j) + g**2 / (1 + g) * b[i] * b[j]
    return L.applyfunc(sp.cancel) if not b2.free_symbols else L


@dataclass(frozen=True)
class Cone:
    r"""A right circular cone with its apex at the observer: :math:`\hat n\cdot\hat\varphi
    = \cos\omega`.

    Attributes
    ----------
    axis : sympy.Matrix, shape (3, 1)
        Unit axis :math:`\hat\varphi`.
    cos_half_angle, sin_half_angle : sympy expression
        :math:`\cos\omega`, :math:`\sin\omega` (the paper calls :math:`\omega` the apex
        angle; it is the half-opening angle).
    frame : tuple of two sympy.Matrix, optional
        Orthonormal vectors perpendicular to the axis, used by :meth:`generator`.
    """

    axis: sp.Matrix
    cos_half_angle: sp.Expr
    sin_half_angle: sp.Expr
    frame: tuple = field(default=None)

    def __post_init__(self):
        # immutable all the way down: sympy's default Matrix can be changed in place
        object.__setattr__(self, "axis", sp.ImmutableMatrix(self.axis))
        if self.frame is not None:
            object.__setattr__(self, "frame", tuple(sp.ImmutableMatrix(e) for e in self.frame))

    @classmethod
    def from_angles(cls, polar, azimuth, half_angle):
        """The cone whose axis has spherical angles (polar, azimuth)."""
        ct, st, cp, spp = sp.cos(polar), sp.sin(polar), sp.cos(azimuth), sp.sin(azimuth)
        axis = sp.Matrix([st * cp, st * spp, ct])
        e1 = sp.Matrix([ct * cp, ct * spp, -st])
        e2 = sp.Matrix([-spp, cp, 0])
        return cls(axis, sp.cos(half_angle), sp.sin(half_angle), (e1, e2))

    def _frame(self):
        if self.frame is not None:
            return self.frame
        a = self.axis
        helper = sp.Matrix([0, 0, 1])
        if all(sp.sympify(c).is_number for c in a) and abs(float(a[2])) > 0.9:
            helper = sp.Matrix([1, 0, 0])
        e2 = helper.cross(a)
        e2 = e2 / sp.sqrt(e2.dot(e2))
        return a.cross(e2), e2

    def generator(self, psi):
        r"""Unit direction of the generator at azimuth ``psi`` around the axis.

        .. math:: \hat n(\psi) = \cos\omega\,\hat\varphi + \sin\omega\,(\cos\psi\,
                  \mathbf e_1 + \sin\psi\,\mathbf e_2)
        """
        e1, e2 = self._frame()
        return (self.cos_half_angle * self.axis
                + self.sin_half_angle * (sp.cos(psi) * e1 + sp.sin(psi) * e2))


def tangent_cone_rest(center, radius):
    r"""Rest-frame tangent cone from the observer (at the origin) to a sphere.

    .. math::
        \hat\varphi' = \frac{\mathbf c}{|\mathbf c|},\qquad
        \cos\omega' = \frac{\sqrt{|\mathbf c|^2 - r^2}}{|\mathbf c|},\qquad
        \sin\omega' = \frac{r}{|\mathbf c|}

    Parameters
    ----------
    center : sequence of 3
        The sphere's centre in its rest frame S', whose origin is the observation event.
    radius : sympy expression or number
        Proper radius, > 0 and < |center| (the observer must be outside).

    Returns
    -------
    Cone

    Raises
    ------
    ValueError
        For a numeric radius <= 0 or |center| <= radius.

    Notes
    -----
    The paper's eq. (18) and fig. 9: centre (2, 0, 2), r = 1 gives
    :math:`\cos\omega' = \sqrt7/(2\sqrt2)`.

    Examples
    --------
    >>> from relcourse.symbolic import tangent_cone_rest
    >>> cone = tangent_cone_rest((2, 0, 2), 1)                 # fig. 9
    >>> cone.cos_half_angle, list(cone.axis)
    (sqrt(14)/4, [sqrt(2)/2, 0, sqrt(2)/2])
    """
    c = _check_vector3("center", center)
    radius = _sympify("radius", radius)
    d2 = c.dot(c)
    if radius.is_number and not radius > 0:
        raise ValueError(f"radius: must be > 0; got {radius}")
    if d2.is_number and radius.is_number and not d2 > radius**2:
        raise ValueError(f"center: the observer must be outside the sphere, |center| > radius "
                         f"= {radius}; got |center| = {sp.sqrt(d2)}")
    d = sp.sqrt(d2)
    return Cone(c / d, sp.sqrt(d2 - radius**2) / d, radius / d)


def boost_null_direction(n_prime, beta):
    r"""Direction in S of a light ray seen in direction ``n_prime`` in S' (aberration).

    The ray reaches the observer at the origin event; it left the point at
    :math:`k' = (-1, \hat n')` (one unit back along the past light cone). Boosted to S,
    :math:`k = \Lambda(\boldsymbol\beta) k'` is again null, and the apparent direction is

    .. math::
        \hat n = \frac{\mathbf k}{-k^0} = \frac{\hat n' + \frac{\gamma^2}{1+\gamma}
        (\boldsymbol\beta\cdot\hat n')\boldsymbol\beta - \gamma\boldsymbol\beta}
        {\gamma(1 - \boldsymbol\beta\cdot\hat n')}

    Parameters
    ----------
    n_prime : sequence of 3
        Unit direction (from the observer towards the source) in the frame S' that moves
        with velocity ``beta`` relative to S.
    beta : scalar (along x) or 3-vector

    Returns
    -------
    sympy.Matrix, shape (3, 1)
        Unit direction in S.

    Notes
    -----
    The step from eq. (19) to eq. (20); the aberration formula (doppler14) in vector form.

    Examples
    --------
    >>> from sympy import Rational
    >>> from relcourse.symbolic import boost_null_direction
    >>> list(boost_null_direction((0, 1, 0), Rational(3, 5)))   # seen behind its rest position
    [-3/5, 4/5, 0]
    """
    n = _check_vector3("n_prime", n_prime)
    L = lorentz_boost(beta)
    k = L * sp.Matrix([-1, *n])
    return (k[1:, 0] / (-k[0])).applyfunc(sp.cancel)


def cone_eq21(cone, beta):
    r"""The paper's eq. (21): the boosted cone's covector (unnormalised).

    The rest cone is the set of null rays :math:`x'` with :math:`\ell'_\mu x'^\mu = 0`,
    :math:`\ell' = (\cos\omega', \hat\varphi')`. As :math:`x' = \bar\Lambda x`,

    .. math::
        \varphi_i = \bar\Lambda^j{}_i\varphi'_j - \gamma\beta_i\cos\omega',\qquad
        \cos\omega = \gamma\cos\omega' - \gamma\beta^j\varphi'_j ,

    and the images satisfy :math:`\mathbf x\cdot\boldsymbol\varphi = -x^0\cos\omega`.

    Returns
    -------
    (sympy.Matrix, sympy expression)
        :math:`\boldsymbol\varphi` and :math:`\cos\omega` as in the paper. Note
        :math:`|\boldsymbol\varphi|^2 = \cos^2\omega + \sin^2\omega' \ne 1` (erratum 12):
        :func:`boost_cone` normalises.

    Notes
    -----
    The paper's eqs. (20)-(21).

    Examples
    --------
    >>> from relcourse.symbolic import Cone, cone_eq21
    >>> import sympy as sp
    >>> phi, cw = cone_eq21(Cone(sp.Matrix([0, 1, 0]), sp.Rational(4, 5), sp.Rational(3, 5)),
    ...                     sp.Rational(3, 5))
    >>> list(phi), cw
    ([-3/5, 1, 0], 1)
    """
    Lbar = lorentz_boost(_neg(beta))
    ell_p = sp.Matrix([cone.cos_half_angle, *cone.axis])
    ell = Lbar.T * ell_p
    return ell[1:, 0], ell[0]


def _neg(beta):
    if isinstance(beta, sp.MatrixBase):
        return -beta
    if np.ndim(beta) == 1:
        return [-_sympify("beta", b) for b in beta]
    return -_sympify("beta", beta)


def boost_cone(cone, beta):
    r"""The cone in S that the rest-frame cone's generators map onto (normalised eq. 21).

    .. math::
        \hat\varphi = \frac{\boldsymbol\varphi}{|\boldsymbol\varphi|},\qquad
        \cos\omega_S = \frac{\cos\omega}{|\boldsymbol\varphi|}
        = \frac{\cos\omega}{\sqrt{\cos^2\omega + \sin^2\omega'}}

    with :math:`(\boldsymbol\varphi, \cos\omega)` from :func:`cone_eq21`.

    Returns
    -------
    Cone

    Notes
    -----
    The paper's eq. (21) with erratum 12's correction of the half-angle.

    Examples
    --------
    >>> import sympy as sp
    >>> from relcourse.symbolic import Cone, boost_cone
    >>> c = boost_cone(Cone(sp.Matrix([0, 1, 0]), sp.Rational(4, 5), sp.Rational(3, 5)),
    ...                sp.Rational(3, 5))
    >>> c.cos_half_angle, list(c.axis)
    (5*sqrt(34)/34, [-3*sqrt(34)/34, 5*sqrt(34)/34, 0])
    """
    phi, cos_w = cone_eq21(cone, beta)
    norm = sp.sqrt(phi.dot(phi))
    cos_s = cos_w / norm
    return Cone(phi / norm, cos_s, sp.sqrt(1 - cos_s**2))


@dataclass(frozen=True)
class SilhouetteProof:
    r"""The symbolic steps of the circular-silhouette proof (:func:`circular_silhouette_proof`).

    Every entry of :attr:`residuals` must simplify to 0; :meth:`holds` checks that.

    Attributes
    ----------
    symbols : dict
        The symbols used (``beta``, the axis angles ``chi, xi``, ``omega_p``, ``psi``).
    rest_generator : sympy.Matrix
        :math:`\hat n'(\psi)` on the rest-frame cone.
    image_direction : sympy.Matrix
        Its image :math:`\hat n(\psi)` in S (:func:`boost_null_direction`).
    phi, cos_omega : sympy
        Eq. (21) as printed (unnormalised).
    null_residual : sympy expression
        :math:`|\hat n|^2 - 1` (the boosted ray is still a light ray).
    cone_residual : sympy expression
        :math:`\hat n\cdot\boldsymbol\varphi - \cos\omega` (the images lie on one cone).
    psi_derivative : sympy expression
        :math:`\partial_\psi(\hat n\cdot\hat\varphi)` (the angle to the axis is constant).
    axis_norm_residual : sympy expression
        :math:`|\boldsymbol\varphi|^2 - (\cos^2\omega + \sin^2\omega')` (erratum 12).
    cos_half_angle : sympy expression
        :math:`\cos\omega/|\boldsymbol\varphi|`, the true half-angle in S.
    """

    symbols: dict
    rest_generator: sp.Matrix
    image_direction: sp.Matrix
    phi: sp.Matrix
    cos_omega: sp.Expr
    null_residual: sp.Expr
    cone_residual: sp.Expr
    psi_derivative: sp.Expr
    axis_norm_residual: sp.Expr
    cos_half_angle: sp.Expr

    def __post_init__(self):
        object.__setattr__(self, "symbols", MappingProxyType(dict(self.symbols)))
        for name in ("rest_generator", "image_direction", "phi"):
            object.__setattr__(self, name, sp.ImmutableMatrix(getattr(self, name)))

    @property
    def residuals(self):
        """The expressions that must vanish identically, by name."""
        return {"null": self.null_residual, "cone": self.cone_residual,
                "psi_derivative": self.psi_derivative, "axis_norm": self.axis_norm_residual}

    def holds(self):
        """True if every residual simplified to exactly 0."""
        return all(sp.sympify(e) == 0 for e in self.residuals.values())


def _reduce_identity(expr):
    """Remainder of the numerator of ``expr`` modulo sin^2 + cos^2 = 1 and sqrt(B)^2 = B.

    Each sin(x), cos(x) of a symbol becomes a pair of polynomial variables (s, c) with
    s^2 + c^2 - 1 = 0, and each half-integer power B**(k/2) becomes w**k with w^2 - B = 0.
    The relations have pairwise coprime leading terms, so they form a Groebner basis and
    the remainder is 0 exactly when ``expr`` vanishes identically. It is returned with the
    sines, cosines and square roots restored (0 when the identity holds).
    """
    num = sp.numer(sp.together(sp.expand_trig(expr)))
    rep, back, relations, gens = {}, {}, [], []
    for f in sorted(num.atoms(sp.sin, sp.cos), key=sp.default_sort_key):
        x = f.args[0]
        if sp.sin(x) in rep:
            continue
        s_, c_ = sp.Dummy("s"), sp.Dummy("c")
        rep[sp.sin(x)], rep[sp.cos(x)] = s_, c_
        back[s_], back[c_] = sp.sin(x), sp.cos(x)
        relations.append(s_**2 + c_**2 - 1)
        gens += [s_, c_]
    num = num.xreplace(rep)
    roots = {}
    for q in sorted(num.atoms(sp.Pow), key=sp.default_sort_key):
        if q.exp.is_Rational and q.exp.q == 2 and q.base not in roots:
            w = sp.Dummy("w")
            roots[q.base] = w
            back[w] = sp.sqrt(q.base)
            relations.append(w**2 - q.base)
            gens.insert(0, w)
    num = num.replace(
        lambda q: q.is_Pow and q.exp.is_Rational and q.exp.q == 2 and q.base in roots,
        lambda q: roots[q.base] ** q.exp.p)
    num = sp.expand(num)
    if num == 0:
        return sp.S.Zero
    gens += sorted(num.free_symbols - set(gens), key=sp.default_sort_key)
    try:
        _, rem = sp.reduced(num, relations, *gens) if relations else (None, num)
    except sp.PolynomialError:     # a root of a non-polynomial radicand: plain simplify
        return sp.simplify(expr)
    return sp.expand(rem).xreplace(back)


def circular_silhouette_proof(beta=sym.beta):
    r"""The cone-tangency argument of the paper's eqs. (18)-(21), carried out by sympy.

    A sphere at rest in S' is seen from the observation event inside a right circular cone
    tangent to it (eq. 18, :func:`tangent_cone_rest`). Its silhouette is made of the light
    rays along that cone's generators :math:`\hat n'(\psi)`, and tangency of a light ray to
    the sphere's world-tube is a frame-independent statement. So the silhouette in S is made
    of the boosted generators :math:`\hat n(\psi)` (:func:`boost_null_direction`). The proof
    shows, for a general cone axis (polar angle ``chi``, azimuth ``xi``) and half-angle
    ``omega'`` and a speed ``beta`` along x (any direction by a rotation):

    1. the boosted rays are light rays: :math:`|\hat n|^2 - 1 = 0`;
    2. they lie on one cone: :math:`\hat n(\psi)\cdot\boldsymbol\varphi - \cos\omega = 0`
       for every :math:`\psi`, with :math:`(\boldsymbol\varphi, \cos\omega)` of eq. (21);
    3. hence the angle to the axis is constant: :math:`\partial_\psi(\hat n\cdot\hat\varphi)
       = 0`, i.e. the silhouette is a circle on the sky;
    4. :math:`|\boldsymbol\varphi|^2 = \cos^2\omega + \sin^2\omega'` (erratum 12), so
       the half-angle in S is :math:`\arccos(\cos\omega/|\boldsymbol\varphi|)`, not
       :math:`\omega`.

    Parameters
    ----------
    beta : sympy expression, number, or 3-vector, optional
        The velocity of S' (the sphere) relative to S. A scalar is a speed along x.

    Returns
    -------
    SilhouetteProof
        With every residual reduced modulo :math:`\sin^2+\cos^2 = 1` and
        :math:`(\sqrt B)^2 = B` (a Groebner-basis remainder: exactly 0 when the identity
        holds).

    Notes
    -----
    The paper's eqs. (18)-(21) and section 2.2 (Penrose 1959); errata 11-12. Runs in a
    few seconds.

    Examples
    --------
    >>> from relcourse.symbolic import circular_silhouette_proof
    >>> proof = circular_silhouette_proof()
    >>> proof.residuals
    {'null': 0, 'cone': 0, 'psi_derivative': 0, 'axis_norm': 0}
    >>> proof.holds()
    True
    """
    b = _check_velocity("beta", beta)
    chi, xi, om, psi = sym.chi, sym.xi, sym.omega_p, sym.psi
    cone = Cone.from_angles(chi, xi, om)
    n_rest = cone.generator(psi)
    n = boost_null_direction(n_rest, b)
    phi, cos_w = cone_eq21(cone, b)
    null = _reduce_identity(n.dot(n) - 1)
    cone_res = _reduce_identity(n.dot(phi) - cos_w)
    axis_norm = _reduce_identity(phi.dot(phi) - cos_w**2 - sp.sin(om) ** 2)
    # d/dpsi of n.phi_hat = (d/dpsi n.phi)/|phi|, as |phi| does not depend on psi.
    dpsi = _reduce_identity(sp.diff(n.dot(phi), psi))
    # cos(omega)/|phi| with |phi|^2 = cos^2(omega) + sin^2(omega'), written with k = 1/gamma.
    k = sp.sqrt(1 - b.dot(b))
    c0 = sp.cancel(cos_w * k)
    cos_half = c0 / sp.sqrt(c0**2 + k**2 * sp.sin(om) ** 2)
    return SilhouetteProof(
        symbols={"beta": b, "chi": chi, "xi": xi, "omega_p": om, "psi": psi},
        rest_generator=n_rest, image_direction=n, phi=phi, cos_omega=cos_w,
        null_residual=null, cone_residual=cone_res, psi_derivative=dpsi,
        axis_norm_residual=axis_norm, cos_half_angle=cos_half)
