r"""The source paper's errors, shown by numbers: printed formulas next to the engine.

The source paper (Bajaj, *Visual Appearance of Extended Objects in Special Relativity*)
has twenty statements that ``shared/paper/ERRATA.md`` marks FAIL: fourteen formulas or
domains and six sentences of text or figure parameters. This module holds each printed
formula as a ``printed_*`` function, exactly as typeset (misprints included), next to its
corrected form (``corrected_*``), and :func:`compare` evaluates, for one ERRATA row, the
printed formula, the corrected formula and the relcourse engine at the row's example
parameters. Every number is computed here; none is typed in.

>>> from relcourse import errata
>>> c = errata.compare(43)                      # eq. (36), the Born-rigid worldline
>>> round(c.printed, 4), round(c.engine, 4), round(c.corrected, 4)
(4.9809, 4.6036, 4.6036)
>>> c.printed_ok, c.corrected_ok
(False, True)

Conventions are relcourse's (c = 1, observer at rest at the origin, the paper's
``x_obs^0`` is ``t_obs``); see :mod:`relcourse`. The rows and their example parameters
follow ERRATA.md; where that file gives no single example (rows 25, 55 and 63), the
parameters chosen here are recorded in :attr:`Comparison.params`.
"""

__all__ = [
    "FAIL_ROWS",
    "Comparison",
    "compare",
    "corrected_doppler_factor",
    "corrected_eq11",
    "corrected_eq17",
    "corrected_eq22",
    "corrected_eq23_asymptote",
    "corrected_eq36",
    "corrected_eq42",
    "corrected_eq43",
    "corrected_eq45",
    "corrected_eq47",
    "corrected_kappa0",
    "corrected_translated_axis",
    "corrected_visibility_threshold",
    "format_table",
    "printed_doppler_factor",
    "printed_eq11",
    "printed_eq12",
    "printed_eq17",
    "printed_eq22",
    "printed_eq23_asymptote",
    "printed_eq36",
    "printed_eq42",
    "printed_eq43",
    "printed_eq43second",
    "printed_eq45",
    "printed_eq47",
    "printed_kappa0",
    "printed_translated_axis",
    "printed_visibility_threshold",
    "sphere_image_curvature",
    "table",
]

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .appearance import apparent_position, apparent_velocity, doppler_factor, emission_time
from .appearance import visible as _visible
from .born_rigid import BornRigid
from .errors import RelativityError
from .motion import Inertial

# --------------------------------------------------------------------------------------
# Printed formulas (as typeset) and their corrections
# --------------------------------------------------------------------------------------


def printed_eq11(beta, t_obs):
    r"""The paper's eq. (11): apparent position of a point crossing the origin.

    .. math:: x_{app} = \frac{\beta\, t_{obs}}{1 + \beta}

    Notes
    -----
    Eq. (11), ERRATA row 5: true only for :math:`t_{obs} \ge 0`; see
    :func:`corrected_eq11`.

    Examples
    --------
    >>> from relcourse import errata
    >>> errata.printed_eq11(0.6, -2.0)
    -0.75
    """
    return beta * t_obs / (1.0 + beta)


def corrected_eq11(beta, t_obs):
    r"""Eq. (11) for every sign of ``t_obs`` (it is eq. 24).

    .. math:: x_{app} = \frac{\beta\, t_{obs}}{1 + \beta\,\operatorname{sgn} t_{obs}}

    Notes
    -----
    ERRATA row 5; eq. (10) contains :math:`\sqrt{\beta^2 t_{obs}^2} = \beta|t_{obs}|`.

    Examples
    --------
    >>> from relcourse import errata
    >>> errata.corrected_eq11(0.6, -2.0)
    -3.0...
    """
    return beta * t_obs / (1.0 + beta * math.copysign(1.0, t_obs))


def printed_eq12(beta, t_obs):
    r"""The paper's eq. (12) as printed: :math:`\mathbf x = x^0_{em}\,\hat\imath`.

    From :math:`t_{obs} - t_{em} = \beta t_{em}`:

    .. math:: x_{app} = t_{em} = \frac{t_{obs}}{1 + \beta}

    Notes
    -----
    Eq. (12), ERRATA row 6 (a typo: the position is :math:`\beta t_{em}`, which is
    :func:`corrected_eq11` for ``t_obs > 0``).

    Examples
    --------
    >>> from relcourse import errata
    >>> errata.printed_eq12(0.6, 2.0)
    1.25
    """
    return t_obs / (1.0 + beta)


def _eq17(beta, a, r, theta, phi, sign):
    s = math.sqrt(1.0 - beta * beta)
    q = r * math.sin(theta) * math.sin(phi)
    root = math.sqrt(a * a + 2.0 * a * s * q + (1.0 - beta * beta) * r * r)
    return (a - beta * (root + sign * s * r)) / (1.0 - beta * beta)


def printed_eq17(beta, a, r, theta, phi):
    r"""The paper's eq. (17): shift of the apparent sphere at ``t_obs = 0`` when ``a = (a,0,0)``.

    .. math:: \Delta x = \frac{a - \beta\left(\sqrt{a^2 + 2a\sqrt{1-\beta^2}\,r\sin\theta
              \sin\phi + (1-\beta^2) r^2} + \sqrt{1-\beta^2}\,r\right)}{1-\beta^2}

    Notes
    -----
    Eq. (17), ERRATA row 10: the last sign must be minus (:func:`corrected_eq17`); as
    printed, ``a = 0`` gives :math:`-2\beta\gamma r` instead of 0.

    Examples
    --------
    >>> from relcourse import errata
    >>> round(errata.printed_eq17(0.6, 0.0, 1.0, 1.0, 0.7), 12)      # should be 0
    -1.5
    """
    return _eq17(beta, a, r, theta, phi, +1.0)


def corrected_eq17(beta, a, r, theta, phi):
    r"""Eq. (17) with the sign fixed.

    .. math:: \Delta x = \frac{a - \beta\left(\sqrt{a^2 + 2a\sqrt{1-\beta^2}\,r\sin\theta
              \sin\phi + (1-\beta^2) r^2} - \sqrt{1-\beta^2}\,r\right)}{1-\beta^2}

    Notes
    -----
    ERRATA row 10.

    Examples
    --------
    >>> from relcourse import errata
    >>> round(errata.corrected_eq17(0.6, 0.0, 1.0, 1.0, 0.7), 12)
    0.0
    """
    return _eq17(beta, a, r, theta, phi, -1.0)


def printed_translated_axis(center, shift):
    r"""The paper's unlabelled formula in sec. 2.2 for the silhouette axis after a translation.

    For :math:`\mathbf x' = k\mathbf x + \mathbf a` the paper gives

    .. math:: \boldsymbol\varphi' = \frac{\hat{\boldsymbol\varphi} + \hat{\mathbf a}}{\cos\alpha},
              \qquad \cos\alpha = \hat{\boldsymbol\varphi}\cdot\hat{\mathbf a},

    with :math:`\hat{\boldsymbol\varphi}` the axis before the shift (the direction of
    ``center``). Returned normalised.

    Notes
    -----
    ERRATA row 13: it ignores :math:`|\mathbf a|` and :math:`k|\mathbf c|`, and divides
    by zero for :math:`\mathbf a \perp \hat{\boldsymbol\varphi}`; see
    :func:`corrected_translated_axis`.

    Examples
    --------
    >>> from relcourse import errata
    >>> errata.printed_translated_axis([0, 3, 4], [0, 0, 1]).round(3)
    array([0.   , 0.316, 0.949])
    """
    c = np.asarray(center, dtype=float)
    a = np.asarray(shift, dtype=float)
    phi = c / np.linalg.norm(c)
    ahat = a / np.linalg.norm(a)
    cos_alpha = phi @ ahat
    if cos_alpha == 0:
        raise ZeroDivisionError("printed_translated_axis: cos(alpha) = 0 (a is perpendicular)")
    v = (phi + ahat) / cos_alpha
    return v / np.linalg.norm(v)


def corrected_translated_axis(center, shift, k=1.0):
    r"""Axis of the silhouette cone of a sphere centred at :math:`k\mathbf c + \mathbf a`.

    .. math:: \hat{\boldsymbol\varphi}' = \frac{k\mathbf c + \mathbf a}{|k\mathbf c + \mathbf a|}

    (the cone of sight lines tangent to a sphere is symmetric about the line to its
    centre).

    Notes
    -----
    ERRATA row 13.

    Examples
    --------
    >>> from relcourse import errata
    >>> errata.corrected_translated_axis([0, 3, 4], [0, 0, 1]).round(3)
    array([0.   , 0.514, 0.857])
    """
    v = k * np.asarray(center, dtype=float) + np.asarray(shift, dtype=float)
    return v / np.linalg.norm(v)


def printed_eq22(beta, x_rest, lam, t_obs):
    r"""The paper's eq. (22): apparent x of the point :math:`\lambda x'` of a horizontal rod.

    .. math:: x = \frac{\beta t_{obs} + x'\sqrt{1-\beta^2}\,\lambda}{1+\beta}

    Notes
    -----
    Eq. (22), ERRATA row 14: valid only where the image lies at x > 0; see
    :func:`corrected_eq22`.

    Examples
    --------
    >>> from relcourse import errata
    >>> round(errata.printed_eq22(0.7, 4.0, 1.0, -10.0), 4)
    -2.4373
    """
    return (beta * t_obs + x_rest * math.sqrt(1.0 - beta * beta) * lam) / (1.0 + beta)


def corrected_eq22(beta, x_rest, lam, t_obs):
    r"""Eq. (22) on both sides of the observer.

    .. math:: x = \frac{q}{1 + \beta\,\operatorname{sgn} q},\qquad
              q = \beta t_{obs} + x'\lambda\sqrt{1-\beta^2}

    Notes
    -----
    ERRATA row 14.

    Examples
    --------
    >>> from relcourse import errata
    >>> round(errata.corrected_eq22(0.7, 4.0, 1.0, -10.0), 3)
    -13.811
    """
    q = beta * t_obs + x_rest * lam * math.sqrt(1.0 - beta * beta)
    return q / (1.0 + beta * math.copysign(1.0, q))


def printed_eq23_asymptote(beta, t_obs, y):
    r"""The paper's asymptotes of the apparent vertical line (text after eq. 23).

    .. math:: x(y) = \pm\frac{\beta}{\sqrt{1-\beta^2}}\,y

    The branch returned is the one the image follows, :math:`-\beta\gamma|y|`.

    Notes
    -----
    ERRATA row 17: the centre offset :math:`\beta\gamma^2 t_{obs}` is missing
    (:func:`corrected_eq23_asymptote`); ``t_obs`` is accepted and ignored, as in print.

    Examples
    --------
    >>> from relcourse import errata
    >>> errata.printed_eq23_asymptote(0.6, 5.0, 0.0)
    0.0
    """
    return 0.0 - beta * abs(y) / math.sqrt(1.0 - beta * beta)


def corrected_eq23_asymptote(beta, t_obs, y):
    r"""Asymptote of the apparent vertical line, with its intercept.

    .. math:: x(y) = \frac{\beta t_{obs}}{1-\beta^2} - \frac{\beta |y|}{\sqrt{1-\beta^2}}

    Notes
    -----
    ERRATA row 17.

    Examples
    --------
    >>> from relcourse import errata
    >>> errata.corrected_eq23_asymptote(0.6, 5.0, 0.0)
    4.6875...
    """
    return beta * t_obs / (1.0 - beta * beta) - beta * abs(y) / math.sqrt(1.0 - beta * beta)


def printed_kappa0(t_obs):
    r"""The paper's curvature of the apparent vertical line at its centre (text after eq. 28).

    .. math:: \kappa(0) = \frac{1}{t_{obs}}

    Notes
    -----
    ERRATA row 27: a curvature is not negative; :func:`corrected_kappa0`.

    Examples
    --------
    >>> from relcourse import errata
    >>> errata.printed_kappa0(-4.0)
    -0.25
    """
    return 1.0 / t_obs


def corrected_kappa0(t_obs):
    r"""Curvature of the apparent vertical line at its centre: eq. (28) at :math:`\lambda = 0`.

    .. math:: \kappa(0) = \frac{1}{|t_{obs}|}

    Notes
    -----
    ERRATA row 27.

    Examples
    --------
    >>> from relcourse import errata
    >>> errata.corrected_kappa0(-4.0)
    0.25
    """
    return 1.0 / abs(t_obs)


def _gamma(beta_vec):
    b = np.asarray(beta_vec, dtype=float)
    return 1.0 / math.sqrt(1.0 - float(b @ b))


def _doppler_chain(beta, d, t_obs):
    # (doppler6)-(doppler8): the observer's worldline in the source frame, its unit
    # vector at the source's time of reception, then f_r/f_s.
    g = _gamma(beta)
    x0p = g * t_obs + g * (beta @ d)                                  # (doppler7)
    r = -beta * x0p + beta * (beta @ d) * g / (1.0 + g) - d           # (doppler6)
    return g * (1.0 + beta @ (r / np.linalg.norm(r)))                 # (doppler8)


def printed_doppler_factor(beta, a, xp, t_obs):
    r"""The paper's received/emitted frequency ratio, eqs. (doppler2), (doppler6)-(doppler8).

    .. math::
        d^i = x'^i + \frac{\gamma^2}{1+\gamma}\beta^i(\beta_j x'^j) + a^i,\quad
        x'^0 = \gamma t_{obs} + \gamma\beta_i d^i,\quad
        \frac{f_r}{f_s} = \gamma\,(1 + \boldsymbol\beta\cdot\hat{\mathbf r}'(x'^0))

    with :math:`\mathbf r'(x'^0) = -\boldsymbol\beta x'^0 + \boldsymbol\beta
    (\boldsymbol\beta\cdot\mathbf d)\gamma/(1+\gamma) - \mathbf d`.

    Notes
    -----
    ERRATA row 32: (doppler7) sets :math:`d^0 = 0`, but the event ``d`` of (doppler2) is
    at lab time :math:`\gamma\boldsymbol\beta\cdot\mathbf x'`; wrong whenever
    :math:`\boldsymbol\beta\cdot\mathbf x' \ne 0`. See :func:`corrected_doppler_factor`.

    Examples
    --------
    >>> from relcourse import errata
    >>> round(errata.printed_doppler_factor([0.6, 0, 0], [0, 1, 0], [0.5, 0, 0], 2.0), 6)
    0.563098
    """
    beta = np.asarray(beta, dtype=float)
    xp = np.asarray(xp, dtype=float)
    g = _gamma(beta)
    d = xp + g * g / (1.0 + g) * beta * (beta @ xp) + np.asarray(a, dtype=float)
    return float(_doppler_chain(beta, d, t_obs))


def corrected_doppler_factor(beta, a, xp, t_obs):
    r"""The same chain with ``d`` the point's lab position at lab time 0.

    .. math:: \mathbf d = \mathbf a + \mathbf x' - \frac{\gamma}{1+\gamma}
              \boldsymbol\beta(\boldsymbol\beta\cdot\mathbf x')

    so that (doppler7) reads :math:`x'^0 = \gamma(t_{obs} + \boldsymbol\beta\cdot\mathbf a)`,
    the emitting point's own clock.

    Notes
    -----
    ERRATA rows 31-32.

    Examples
    --------
    >>> from relcourse import errata
    >>> round(errata.corrected_doppler_factor([0.6, 0, 0], [0, 1, 0], [0.5, 0, 0], 2.0), 6)
    0.57918
    """
    beta = np.asarray(beta, dtype=float)
    xp = np.asarray(xp, dtype=float)
    g = _gamma(beta)
    d = np.asarray(a, dtype=float) + xp - g / (1.0 + g) * beta * (beta @ xp)
    return float(_doppler_chain(beta, d, t_obs))


def printed_eq36(t, l, alpha, v0, x0):
    r"""The paper's eq. (36): Born-rigid worldline x(t, l'), as typeset (positive sign).

    .. math:: x(t,l') = \frac{\sqrt{(1+l'\alpha)^2 + (v_i + t\alpha\sqrt{1-v_i})^2} - 1}
              {\alpha\sqrt{1-v_i^2}} + x_0

    Notes
    -----
    ERRATA row 43: two typos (a missing factor :math:`1-v_i^2` and
    :math:`\sqrt{1-v_i}` for :math:`\sqrt{1-v_i^2}`); :func:`corrected_eq36`.

    Examples
    --------
    >>> from relcourse import errata
    >>> round(errata.printed_eq36(0.0, 0.0, 1.0, 0.5, 0.0), 3)     # must be x0 = 0
    0.136
    """
    root = math.sqrt((1.0 + l * alpha) ** 2 + (v0 + t * alpha * math.sqrt(1.0 - v0)) ** 2)
    return (root - 1.0) / (alpha * math.sqrt(1.0 - v0 * v0)) + x0


def corrected_eq36(t, l, alpha, v0, x0):
    r"""Eq. (36) corrected: the Born-rigid worldline of the point at proper distance ``l``.

    .. math:: x(t,l') = \frac{\sqrt{(1-v_i^2)(1+l'\alpha)^2 + (v_i + t\alpha
              \sqrt{1-v_i^2})^2} - 1}{\alpha\sqrt{1-v_i^2}} + x_0
              = x_0 - \frac{\gamma_i}{\alpha} + \sqrt{\left(\tfrac1\alpha + l'\right)^2
              + \left(t + \tfrac{\gamma_i v_i}{\alpha}\right)^2}

    Notes
    -----
    ERRATA row 43 (and eqs. 33-35).

    Examples
    --------
    >>> from relcourse import errata
    >>> errata.corrected_eq36(0.0, 0.0, 1.0, 0.5, 0.0)
    0.0
    """
    s = math.sqrt(1.0 - v0 * v0)
    root = math.sqrt(s * s * (1.0 + l * alpha) ** 2 + (v0 + t * alpha * s) ** 2)
    return (root - 1.0) / (alpha * s) + x0


def printed_eq42(l_rest, alpha, t_obs):
    r"""The paper's eq. (42): apparent length of a rigid rod, midpoint accelerating at alpha.

    .. math:: l_{app} = \frac{l'}{1 + t_{obs}\alpha}

    Notes
    -----
    ERRATA row 54: valid only while the rear end is imaged in front of the observer
    (:math:`t_{obs}^2 \ge l'/\alpha - l'^2/4`) and :math:`l' < 2/\alpha`; see
    :func:`corrected_eq42`.

    Examples
    --------
    >>> from relcourse import errata
    >>> round(errata.printed_eq42(2.0, 0.5, 1.0), 4)
    1.3333
    """
    return l_rest / (1.0 + t_obs * alpha)


def _xapp1(l, alpha, t_obs):
    return (2 * l + l * l * alpha + t_obs * t_obs * alpha) / (2 + 2 * t_obs * alpha)


def _xapp2(l, alpha, t_obs):
    return (2 * l + l * l * alpha + t_obs * t_obs * alpha) / (2 - 2 * t_obs * alpha)


def _xapp_branch(l, alpha, t_obs):
    # (xapp2) applies when alpha < -2l/(l^2 + t_obs^2), i.e. the image is behind (x < 0).
    if alpha * (l * l + t_obs * t_obs) < -2 * l:
        return _xapp2(l, alpha, t_obs)
    return _xapp1(l, alpha, t_obs)


def corrected_eq42(l_rest, alpha, t_obs):
    r"""Apparent length of the rod from the two branches (xapp1), (xapp2).

    .. math:: l_{app} = x_{app}(l'/2) - x_{app}(-l'/2)

    with each end on its branch: (xapp2) where
    :math:`\alpha < -2l/(l^2 + t_{obs}^2)`, (xapp1) otherwise.

    Raises
    ------
    RelativityError
        If the rear end breaks the rigidity limit, :math:`1 - \alpha l'/2 \le 0`.

    Notes
    -----
    ERRATA rows 49, 50 and 54.

    Examples
    --------
    >>> from relcourse import errata
    >>> errata.corrected_eq42(2.0, 0.5, 1.0)
    2.0
    """
    if not 1.0 - alpha * l_rest / 2.0 > 0:
        raise RelativityError(
            f"l_rest: the rear end needs 1 - alpha*l_rest/2 > 0 (l_rest < 2/alpha = "
            f"{2.0 / alpha:g}); got 1 - alpha*l_rest/2 = {1.0 - alpha * l_rest / 2.0:g}"
        )
    h = l_rest / 2.0
    return _xapp_branch(h, alpha, t_obs) - _xapp_branch(-h, alpha, t_obs)


def _eq43_parts(t_obs, y, alpha):
    num = 2 * t_obs - t_obs**3 * alpha**2 + t_obs * y * y * alpha**2
    root = math.sqrt(4 * y * y + (t_obs * t_obs - y * y) ** 2 * alpha**2)
    return num, root


def printed_eq43(t_obs, y, alpha, t):
    r"""The paper's eq. (43), '+' root, as printed (with ``t`` in its own denominator).

    .. math:: t = \frac{2t_{obs} - t_{obs}^3\alpha^2 + t_{obs}y^2\alpha^2
              + \sqrt{4y^2 + (t_{obs}^2 - y^2)^2\alpha^2}}{2(1 - t^2\alpha^2)}

    The right-hand side needs a value of ``t``; pass one.

    Notes
    -----
    ERRATA rows 55-56: the denominator should be :math:`2(1 - t_{obs}^2\alpha^2)`, and
    then the '+' root is never the emission time; see :func:`corrected_eq43`.

    Examples
    --------
    >>> from relcourse import errata
    >>> round(errata.printed_eq43(3.0, 1.0, 0.5, 0.0), 4)       # fed t = 0
    2.2361
    """
    num, root = _eq43_parts(t_obs, y, alpha)
    return (num + root) / (2 * (1 - t * t * alpha * alpha))


def printed_eq43second(t_obs, y, alpha, t):
    r"""The paper's eq. (43second), '-' root, as printed (``t`` in its own denominator).

    .. math:: t = \frac{2t_{obs} - t_{obs}^3\alpha^2 + t_{obs}y^2\alpha^2
              - \sqrt{4y^2 + (t_{obs}^2 - y^2)^2\alpha^2}}{2(1 - t^2\alpha^2)}

    Notes
    -----
    ERRATA row 55; :func:`corrected_eq43`.

    Examples
    --------
    >>> from relcourse import errata
    >>> round(errata.printed_eq43second(1.5, 1.0, 0.5, 0.0), 4)
    0.2179
    """
    num, root = _eq43_parts(t_obs, y, alpha)
    return (num - root) / (2 * (1 - t * t * alpha * alpha))


def corrected_eq43(t_obs, y, alpha, root="-"):
    r"""Emission time of the point (0, y) of a rigidly accelerating vertical line (v0 = x0 = 0).

    .. math:: t_{em} = \frac{2t_{obs} - t_{obs}^3\alpha^2 + t_{obs}y^2\alpha^2
              - \sqrt{4y^2 + (t_{obs}^2 - y^2)^2\alpha^2}}{2(1 - t_{obs}^2\alpha^2)}

    for every :math:`t_{obs} > -1/\alpha` (at :math:`t_{obs}\alpha = 1` take the limit).
    ``root="+"`` returns the other root of the squared equation, which is spurious.

    Notes
    -----
    ERRATA rows 55-56 (eqs. 43, 43second).

    Examples
    --------
    >>> from relcourse import errata
    >>> round(errata.corrected_eq43(3.0, 1.0, 0.5), 4)
    1.7889
    """
    if root not in ("-", "+"):
        raise ValueError(f"root: must be '-' or '+'; got {root!r}")
    num, rt = _eq43_parts(t_obs, y, alpha)
    den = 2 * (1 - t_obs * t_obs * alpha * alpha)
    if root == "+":
        return (num + rt) / den
    if den == 0:
        c = 1 / (2 * alpha) + alpha * y * y / 2
        return (1 / alpha**2 - c * c) / (2 * c)
    # (num - rt)/den rewritten as 2*(...)/(num + rt) would be the cancellation-free form;
    # the printed shape is kept so the correction is visibly a one-symbol change.
    return (num - rt) / den


def printed_eq45(y, alpha, v0):
    r"""The paper's eq. (45): emission time at ``t_obs = 0`` of the point y of a vertical line.

    .. math:: t_{em} = \frac{y\sqrt{4+y^2\alpha^2} - v_i y^2\alpha}
              {2\sqrt{1-v_i}\sqrt{1+v_i}}

    Notes
    -----
    ERRATA row 60: this is minus the emission time (the light-travel time) for y > 0;
    see :func:`corrected_eq45`.

    Examples
    --------
    >>> from relcourse import errata
    >>> round(errata.printed_eq45(1.0, 1.0, 0.5), 4)
    1.0023
    """
    return (y * math.sqrt(4 + y * y * alpha * alpha) - v0 * y * y * alpha) / (
        2 * math.sqrt(1 - v0) * math.sqrt(1 + v0)
    )


def corrected_eq45(y, alpha, v0):
    r"""Eq. (45) corrected: a negative emission time for the observation at t_obs = 0.

    .. math:: t_{em} = \frac{v_i\alpha y^2 - |y|\sqrt{4+\alpha^2y^2}}{2\sqrt{1-v_i^2}}

    Notes
    -----
    ERRATA row 60.

    Examples
    --------
    >>> from relcourse import errata
    >>> round(errata.corrected_eq45(1.0, 1.0, 0.5), 4)
    -1.0023
    """
    return (v0 * alpha * y * y - abs(y) * math.sqrt(4 + alpha * alpha * y * y)) / (
        2 * math.sqrt(1 - v0 * v0)
    )


def printed_eq47(r, theta, phi, alpha):
    r"""The paper's eq. (47): emission time at ``t_obs = 0`` of a point of an accelerating sphere.

    .. math:: t_{em} = \frac r2\sqrt{4 + r^2\alpha^2 + 4r\alpha\sin\theta\sin\phi}

    Notes
    -----
    ERRATA row 63: the sign is wrong (light seen at 0 left before 0);
    :func:`corrected_eq47`. Eq. (49) survives because x(t) is even in t when v0 = 0.

    Examples
    --------
    >>> from relcourse import errata
    >>> errata.printed_eq47(1.0, 0.0, 0.0, 0.5) > 0
    True
    """
    return r / 2 * math.sqrt(4 + r * r * alpha * alpha + 4 * r * alpha * math.sin(theta)
                             * math.sin(phi))


def corrected_eq47(r, theta, phi, alpha):
    r"""Eq. (47) with the sign of a past emission.

    .. math:: t_{em} = -\frac r2\sqrt{4 + r^2\alpha^2 + 4r\alpha\sin\theta\sin\phi}

    Notes
    -----
    ERRATA row 63.

    Examples
    --------
    >>> from relcourse import errata
    >>> errata.corrected_eq47(1.0, 0.0, 0.0, 0.5)
    -1.0307...
    """
    return -printed_eq47(r, theta, phi, alpha)


def printed_visibility_threshold(alpha, v0=0.0, x0=0.0):
    r"""The paper's visibility threshold for a rigid body (text after fig. 30).

    .. math:: t_{obs} > -\frac{1}{\alpha}

    Notes
    -----
    ERRATA row 66: true only for ``v0 = x0 = 0``; ``v0`` and ``x0`` are accepted and
    ignored, as in the text. See :func:`corrected_visibility_threshold`.

    Examples
    --------
    >>> from relcourse import errata
    >>> errata.printed_visibility_threshold(10.0, 0.2, 1.0)
    -0.1
    """
    return -1.0 / alpha


def corrected_visibility_threshold(alpha, v0=0.0, x0=0.0):
    r"""Earliest observation time of a Born-rigid body (any offsets l, y, z).

    .. math:: t_{obs} > x_0 - \frac{1}{\alpha}\sqrt{\frac{1+v_0}{1-v_0}}

    Notes
    -----
    ERRATA rows 53 and 66; docs/numerics.md.

    Examples
    --------
    >>> from relcourse import errata
    >>> round(errata.corrected_visibility_threshold(10.0, 0.2, 1.0), 4)
    0.8775
    """
    return x0 - math.sqrt((1 + v0) / (1 - v0)) / alpha


# --------------------------------------------------------------------------------------
# Engine-side numerics (finite differences of the engine's apparent maps)
# --------------------------------------------------------------------------------------


def _gaussian_curvature(surface, h=1e-4):
    """K of the surface (u, v) -> R^3 at (0, 0) by central differences (about 1e-8 rel)."""
    k = np.array([-h, 0.0, h])
    U, V = np.meshgrid(k, k, indexing="ij")
    P = surface(U, V)
    Xu = (P[2, 1] - P[0, 1]) / (2 * h)
    Xv = (P[1, 2] - P[1, 0]) / (2 * h)
    Xuu = (P[2, 1] - 2 * P[1, 1] + P[0, 1]) / h**2
    Xvv = (P[1, 2] - 2 * P[1, 1] + P[1, 0]) / h**2
    Xuv = (P[2, 2] - P[2, 0] - P[0, 2] + P[0, 0]) / (4 * h * h)
    n = np.cross(Xu, Xv)
    n = n / np.linalg.norm(n)
    E, F, G = Xu @ Xu, Xu @ Xv, Xv @ Xv
    L, M, N = Xuu @ n, Xuv @ n, Xvv @ n
    return float((L * N - M * M) / (E * G - F * F))


def _sphere_chart(motion, r, p0, t_obs):
    """Apparent image of a proper sphere near its point r*p0, in a local chart (u, v)."""
    p0 = np.asarray(p0, dtype=float) / np.linalg.norm(p0)
    e1 = np.cross(p0, [1.0, 0.0, 0.0])
    if np.linalg.norm(e1) < 0.5:
        e1 = np.cross(p0, [0.0, 1.0, 0.0])
    e1 = e1 / np.linalg.norm(e1)
    e2 = np.cross(p0, e1)

    def surface(u, v):
        q = p0 + u[..., None] * e1 + v[..., None] * e2
        q = r * q / np.linalg.norm(q, axis=-1, keepdims=True)
        return apparent_position(motion, q, t_obs)

    return surface


def sphere_image_curvature(motion, radius, direction, t_obs=0.0, h=1e-4):
    r"""Gaussian curvature of the apparent image of a moving sphere, at one of its points.

    The proper sphere of radius ``radius`` about the body's reference point is mapped by
    the engine (:func:`relcourse.apparent_position`) near its point
    ``radius * direction``, in a local chart (u, v) about that point, and

    .. math:: K = \frac{LN - M^2}{EG - F^2}

    is formed from central differences (step ``h``) of the image: E, F, G the first and
    L, M, N the second fundamental form. No formula of the paper is used, so the result
    checks eq. (27) (inertial) and the :math:`\alpha\to 0` claims of its section 3.5.

    Parameters
    ----------
    motion : relcourse.Motion
    radius : float
        Proper radius, > 0.
    direction : array_like, shape (3,)
        Direction of the point from the centre, in the body's rest frame (normalised
        here). The paper's angles give :math:`(\sin\theta\sin\phi, \sin\theta\cos\phi,
        \cos\theta)`.
    t_obs : float, optional
    h : float, optional
        Finite-difference step of the chart (default 1e-4: about 1e-8 relative error
        for curvatures of order 1 / radius^2).

    Returns
    -------
    float

    Raises
    ------
    RelativityError
        If the point is not visible at ``t_obs`` (no image) or lies outside the motion's
        domain.
    ValueError
        If ``radius`` is not > 0 or ``direction`` is zero.

    Notes
    -----
    ERRATA rows 22-25 (eq. 27) and the paper's remarks on fig. 36 (sec. 3.5): for an
    accelerating sphere with initial velocity :math:`v_0` the curvature at
    :math:`(\theta, \phi) = (\pi, \pi)` tends to :math:`1 - v_0^2` as
    :math:`\alpha \to 0`.

    Examples
    --------
    >>> import relcourse as rc
    >>> from relcourse import errata
    >>> m = rc.Inertial([0.9, 0, 0])
    >>> round(errata.sphere_image_curvature(m, 2.0, [0, 0, 1]), 6)   # eq. 27: 0.19/4
    0.0475
    >>> round(errata.sphere_image_curvature(m, 2.0, [1, 0, 0]), 5)   # 1/(4 * 0.19)
    1.31579
    """
    r = float(radius)
    if not (np.isfinite(r) and r > 0):
        raise ValueError(f"radius: must be a finite number > 0; got {radius!r}")
    d = np.asarray(direction, dtype=float)
    if d.shape != (3,) or not np.all(np.isfinite(d)) or not np.linalg.norm(d) > 0:
        raise ValueError(f"direction: must be a nonzero finite 3-vector; got {direction!r}")
    k = _gaussian_curvature(_sphere_chart(motion, r, d, float(t_obs)), h=h)
    if not np.isfinite(k):
        raise RelativityError(
            f"t_obs: the point {tuple(d / np.linalg.norm(d))} of the sphere is not visible "
            f"at t_obs = {float(t_obs)!r} (no image to measure)"
        )
    return k


def _curve_derivatives(curve, s, h=2e-3):
    """First three derivatives of curve(s) -> R^3 (5-point central stencils)."""
    pts = curve(s + h * np.arange(-2, 3))
    d1 = (pts[3] - pts[1]) / (2 * h)
    d2 = (pts[3] - 2 * pts[2] + pts[1]) / h**2
    d3 = (pts[4] - 2 * pts[3] + 2 * pts[1] - pts[0]) / (2 * h**3)
    return d1, d2, d3


def _curvature(curve, s):
    d1, d2, _ = _curve_derivatives(curve, s)
    c = np.cross(d1, d2)
    return float(np.linalg.norm(c) / np.linalg.norm(d1) ** 3)


def _torsion(curve, s):
    # tau = (r' x r'') . r''' / |r' x r''|^2, the sign of relcourse.symbolic.curve_torsion.
    # (do Carmo's book, the paper's reference for curves, and ERRATA.md use the opposite.)
    d1, d2, d3 = _curve_derivatives(curve, s)
    c = np.cross(d1, d2)
    return float((c @ d3) / (c @ c))


# --------------------------------------------------------------------------------------
# The comparison table
# --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Comparison:
    """One ERRATA row evaluated three ways at its example parameters.

    Attributes
    ----------
    row : int
        Row number in ERRATA.md.
    label : str
        The paper's equation label or "text".
    kind : str
        ``"formula"`` (a printed formula or domain) or ``"text"`` (a sentence or figure).
    quantity : str
        What is evaluated.
    params : dict
        The parameters used.
    printed : float or tuple or None
        What the paper prints (the formula's value; for a sentence, the value it
        implies; None where the sentence implies no number).
    engine : float or tuple
        The relcourse engine's value (or a finite-difference measurement of it).
    corrected : float or tuple or None
        The corrected formula's value (None where no formula replaces a sentence).
    printed_ok, corrected_ok : bool or None
        Whether printed / corrected agree with the engine (to ``rtol``, or by the row's
        stated criterion).
    rtol : float
        Tolerance used (finite-difference rows use a looser one).
    note : str
    extra : dict
        Further computed numbers of the row.
    """

    row: int
    label: str
    kind: str
    quantity: str
    params: dict
    printed: Any
    engine: Any
    corrected: Any
    printed_ok: bool
    corrected_ok: Any
    rtol: float = 1e-9
    note: str = ""
    extra: dict = field(default_factory=dict)


def _close(a, b, rtol, atol=1e-12):
    if a is None or b is None:
        return False
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        return bool(np.all(a == b))
    return bool(np.allclose(a, b, rtol=rtol, atol=atol))


def _make(row, label, kind, quantity, params, printed, engine, corrected, rtol=1e-9,
          note="", extra=None, printed_ok=None, corrected_ok=None):
    if printed_ok is None:
        printed_ok = _close(printed, engine, rtol)
    if corrected_ok is None and corrected is not None:
        corrected_ok = _close(corrected, engine, rtol)
    return Comparison(row, label, kind, quantity, params, printed, engine, corrected,
                      bool(printed_ok), corrected_ok, rtol, note, dict(extra or {}))


def _row5():
    p = {"beta": 0.6, "t_obs": -2.0}
    eng = apparent_position(Inertial([p["beta"], 0, 0]), [0, 0, 0], p["t_obs"])[0]
    return _make(5, "(11)", "formula", "x_app of a point crossing the origin", p,
                 printed_eq11(**p), float(eng), corrected_eq11(**p),
                 note="(11) holds for t_obs >= 0 only")


def _row6():
    p = {"beta": 0.6, "t_obs": 2.0}
    m = Inertial([p["beta"], 0, 0])
    eng = apparent_position(m, [0, 0, 0], p["t_obs"])[0]
    t_em = float(emission_time(m, [0, 0, 0], p["t_obs"]))
    return _make(6, "(12)", "formula", "x_app (printed: x = x_em i)", p,
                 printed_eq12(**p), float(eng), p["beta"] * t_em,
                 note="the position is beta*t_em, not t_em", extra={"t_em": t_em})


def _row10():
    p = {"beta": 0.6, "a": 2.0, "r": 1.0, "theta": 1.0, "phi": 0.7}
    b, r, th, ph = p["beta"], p["r"], p["theta"], p["phi"]
    xp = r * np.array([math.sin(th) * math.sin(ph), math.sin(th) * math.cos(ph), math.cos(th)])
    x_a = apparent_position(Inertial([b, 0, 0], [p["a"], 0, 0]), xp, 0.0)[0]
    x_0 = apparent_position(Inertial([b, 0, 0]), xp, 0.0)[0]
    at_zero = printed_eq17(b, 0.0, r, th, ph)
    return _make(10, "(17)", "formula", "Delta x of the apparent sphere at t_obs = 0", p,
                 printed_eq17(**p), float(x_a - x_0), corrected_eq17(**p),
                 note="sign of the last term", extra={"printed_at_a0": at_zero})


def _row13():
    p = {"center": (0.0, 3.0, 4.0), "shift": (0.0, 0.0, 1.0)}
    c = np.array(p["center"])
    a = np.array(p["shift"])
    # The sphere at rest, shifted: the engine's apparent centre gives the cone axis.
    x = apparent_position(Inertial([0, 0, 0], a), c, 0.0)
    eng = tuple(float(v) for v in x / np.linalg.norm(x))
    big = printed_translated_axis(c, (0.0, 0.0, 20.0))
    return _make(13, "sec. 2.2 (unlabelled)", "formula",
                 "silhouette axis after translating a sphere by a", p,
                 tuple(float(v) for v in printed_translated_axis(c, a)), eng,
                 tuple(float(v) for v in corrected_translated_axis(c, a)),
                 note="the printed axis does not depend on |a| or |c|",
                 extra={"printed_for_shift_20": tuple(float(v) for v in big),
                        "corrected_for_shift_20": tuple(
                            float(v) for v in corrected_translated_axis(c, (0, 0, 20.0)))})


def _row14():
    p = {"beta": 0.7, "x_rest": 4.0, "lam": 1.0, "t_obs": -10.0}
    eng = apparent_position(Inertial([p["beta"], 0, 0]), [p["x_rest"] * p["lam"], 0, 0],
                            p["t_obs"])[0]
    return _make(14, "(22)", "formula", "x_app of the rod point lambda*x'", p,
                 printed_eq22(**p), float(eng), corrected_eq22(**p),
                 note="(22) holds only where the image is at x > 0")


def _row17():
    p = {"beta": 0.6, "t_obs": 5.0}
    b = p["beta"]
    g = 1.0 / math.sqrt(1 - b * b)
    z = 1e8   # far along the line: x(z) + beta*gamma*|z| -> intercept, error O(1/z)
    x = apparent_position(Inertial([b, 0, 0]), [0, 0, z], p["t_obs"])[0]
    eng = float(x + b * g * z)
    return _make(17, "text after (23)", "formula",
                 "intercept x(y = 0) of the asymptotes of the apparent vertical line", p,
                 printed_eq23_asymptote(b, p["t_obs"], 0.0), eng,
                 corrected_eq23_asymptote(b, p["t_obs"], 0.0), rtol=1e-6,
                 note="engine: x(z) + beta*gamma*|z| at z = 1e8",
                 extra={"slope": b * g})


def _row25():
    p = {"beta": 0.99, "r": 1.0, "t_obs": 0.0}
    m = Inertial([p["beta"], 0, 0])
    k_pole = sphere_image_curvature(m, p["r"], [0, 0, 1], 0.0)
    k_front = sphere_image_curvature(m, p["r"], [1, 0, 0], 0.0)
    b2 = p["beta"] ** 2
    return _make(25, "text after (27)", "text",
                 "Gaussian curvature K at the poles as beta -> 1", p,
                 math.inf, k_pole, (1 - b2) / p["r"] ** 2, rtol=1e-6,
                 note="K(poles) = (1 - beta^2)/r^2 -> 0; K diverges at the ends along x",
                 extra={"K_front_engine": k_front,
                        "K_front_formula": 1 / (p["r"] ** 2 * (1 - b2))})


def _row27():
    p = {"beta": 0.6, "t_obs": -4.0}
    m = Inertial([p["beta"], 0, 0])

    def curve(z):
        z = np.asarray(z, dtype=float)
        return apparent_position(m, np.stack([0 * z, 0 * z, z], axis=-1), p["t_obs"])

    eng = _curvature(curve, 0.0)
    return _make(27, "text after (28)", "formula", "curvature kappa(0) of the apparent vertical "
                 "line", p, printed_kappa0(p["t_obs"]), eng, corrected_kappa0(p["t_obs"]),
                 rtol=1e-5, note="a curvature is >= 0: 1/|t_obs|")


def _row29():
    p = {"beta": 0.8, "t_obs": 1.0, "circle": "xp = (0, 2 + cos psi, sin psi)"}
    m = Inertial([p["beta"], 0, 0])

    def curve(psi):
        psi = np.asarray(psi, dtype=float)
        xp = np.stack([0 * psi, 2 + np.cos(psi), np.sin(psi)], axis=-1)
        return apparent_position(m, xp, p["t_obs"])

    pts = curve(np.linspace(0, 2 * np.pi, 360, endpoint=False))
    c = pts - pts.mean(axis=0)
    normal = np.linalg.svd(c)[2][2]
    rms = float(np.sqrt(np.mean((c @ normal) ** 2)))
    taus = {psi: _torsion(curve, psi) for psi in (0.5, 1.0, 2.0)}
    return _make(29, "text after (28)", "text",
                 "RMS distance of the apparent circle from its best plane", p,
                 0.0, rms, None, printed_ok=rms < 1e-9,
                 note="planar proper curves stay planar only if the plane contains beta",
                 extra={"torsion": taus, "torsion_sign": "(r1 x r2).r3/|r1 x r2|^2 as "
                        "relcourse.symbolic; ERRATA.md uses do Carmo's opposite sign"})


def _row32():
    p = {"beta": (0.6, 0.0, 0.0), "a": (0.0, 1.0, 0.0), "xp": (0.5, 0.0, 0.0), "t_obs": 2.0}
    eng = float(doppler_factor(Inertial(p["beta"], p["a"]), p["xp"], p["t_obs"]))
    return _make(32, "(doppler7)", "formula", "Doppler factor f_r/f_s", p,
                 printed_doppler_factor(**p), eng, corrected_doppler_factor(**p),
                 note="(doppler7) silently sets d^0 = 0")


def _row43():
    p = {"t": 2.0, "l": 3.0, "alpha": 0.9, "v0": 0.5, "x0": 1.0}
    m = BornRigid(p["alpha"], v0=p["v0"], x0=(p["x0"], 0, 0))
    eng = float(m.position([p["l"], 0, 0], p["t"])[0])
    return _make(43, "(36)", "formula", "Born-rigid worldline x(t, l')", p,
                 printed_eq36(**p), eng, corrected_eq36(**p),
                 extra={"printed_at_origin": printed_eq36(0.0, 0.0, 1.0, 0.5, 0.0)})


def _row48():
    p = {"alpha": 0.5, "t_obs": 0.0}
    m = BornRigid(p["alpha"])
    eng = float(apparent_velocity(m, [0, 0, 0], p["t_obs"])[0])
    near = -1 / p["alpha"] + 0.01
    near_v = float(apparent_velocity(m, [0, 0, 0], near)[0])
    eq39 = 0.5 - 1 / (2 * (1 + p["t_obs"] * p["alpha"]) ** 2)
    return _make(48, "text after (39)", "text", "apparent velocity at t_obs = 0", p,
                 -math.inf, eng, eq39,
                 note="-> -inf as t_obs -> -1/alpha from above; 0 at t_obs = 0",
                 extra={"t_obs_near_horizon": near, "engine_near_horizon": near_v,
                        "eq39_near_horizon": 0.5 - 1 / (2 * (1 + near * p["alpha"]) ** 2)})


def _row51():
    p = {"alpha": 0.5, "l": -1.0, "t_obs": 0.0}
    m = BornRigid(p["alpha"])
    x = float(apparent_position(m, [p["l"], 0, 0], p["t_obs"])[0])
    numerator = x * (2 - 2 * p["t_obs"] * p["alpha"])   # engine x_app times (xapp2)'s denominator
    formula = 2 * p["l"] + p["l"] ** 2 * p["alpha"] + p["t_obs"] ** 2 * p["alpha"]
    return _make(51, "text after (xapp1)", "text",
                 "sign of the numerator of (xapp2)", p, 1.0, math.copysign(1.0, numerator),
                 math.copysign(1.0, formula),
                 note="that branch is the image behind the observer (x < 0)",
                 extra={"numerator_engine": numerator, "numerator_formula": formula,
                        "x_app_engine": x, "x_app_xapp2": _xapp2(p["l"], p["alpha"],
                                                                  p["t_obs"])})


def _rod_length(m, t_obs):
    xa = apparent_position(m, [[1.0, 0, 0], [-1.0, 0, 0]], t_obs)
    return float(xa[0, 0] - xa[1, 0])


def _row52():
    p = {"alpha": 0.5, "l_front": 1.0, "l_rear": -1.0, "t_obs": math.sqrt(3.0)}
    m = BornRigid(p["alpha"])
    s3 = p["t_obs"]
    eps, h = 1e-12, 1e-5
    jump_raw = _rod_length(m, s3 + eps) - _rod_length(m, s3 - eps)
    jump = round(abs(jump_raw), 9) + 0.0      # below 1e-9 it is rounding noise
    slope_left = (_rod_length(m, s3 - eps) - _rod_length(m, s3 - eps - h)) / h
    slope_right = (_rod_length(m, s3 + eps + h) - _rod_length(m, s3 + eps)) / h
    return _make(52, "text (fig. funky)", "text",
                 "jump |l_app(sqrt 3 + 1e-12) - l_app(sqrt 3 - 1e-12)|, to 1e-9", p, None,
                 jump, 0.0, printed_ok=jump > 1e-6, corrected_ok=jump < 1e-6,
                 note="l_app is continuous; only its slope jumps",
                 extra={"l_app": _rod_length(m, s3), "slope_left": slope_left,
                        "slope_right": slope_right, "jump_raw": jump_raw})


def _row54():
    p = {"l_rest": 2.0, "alpha": 0.5, "t_obs": 1.0}
    m = BornRigid(p["alpha"])
    eng = _rod_length(m, p["t_obs"])
    fig26 = 1 - 0.5 * 6.0 / 2
    return _make(54, "(42)", "formula", "apparent length of a rod, midpoint accelerating", p,
                 printed_eq42(**p), eng, corrected_eq42(**p),
                 note="(42) needs the rear end in front of the observer; fig. 26 "
                 "(alpha = 0.5, l' = 6) breaks the rigidity limit l'/2 < 1/alpha",
                 extra={"fig26_rear_one_plus_alpha_l": fig26})


def _row55():
    p = {"t_obs": 1.5, "y": 1.0, "alpha": 0.5}
    m = BornRigid(p["alpha"])
    eng = float(emission_time(m, [0, p["y"], 0], p["t_obs"]))
    return _make(55, "(43second)", "formula",
                 "emission time; printed denominator 2(1 - t^2 alpha^2) fed the true t", p,
                 printed_eq43second(p["t_obs"], p["y"], p["alpha"], eng), eng,
                 corrected_eq43(**p), note="denominator 2(1 - t_obs^2 alpha^2)")


def _row56():
    p = {"t_obs": 3.0, "y": 1.0, "alpha": 0.5}
    m = BornRigid(p["alpha"])
    eng = float(emission_time(m, [0, p["y"], 0], p["t_obs"]))
    return _make(56, "(43) vs (43second)", "formula",
                 "emission time for t_obs > 1/alpha, where the paper takes the '+' root", p,
                 corrected_eq43(root="+", **p), eng, corrected_eq43(**p),
                 note="the '-' root is the emission time for every t_obs > -1/alpha",
                 extra={"engine_at_t_obs_2": float(emission_time(m, [0, 1.0, 0], 2.0)),
                        "corrected_at_t_obs_2": corrected_eq43(2.0, 1.0, 0.5)})


def _row60():
    p = {"y": 1.0, "alpha": 1.0, "v0": 0.5}
    m = BornRigid(p["alpha"], v0=p["v0"])
    eng = float(emission_time(m, [0, p["y"], 0], 0.0))
    return _make(60, "(45)", "formula", "emission time at t_obs = 0", p,
                 printed_eq45(**p), eng, corrected_eq45(**p),
                 note="printed value is minus the emission time",
                 extra={"x_at_printed_t": corrected_eq36(printed_eq45(**p), 0.0, 1.0, 0.5, 0.0),
                        "x_app_engine": float(apparent_position(m, [0, p["y"], 0], 0.0)[0])})


def _row63():
    p = {"r": 1.0, "theta": 1.0, "phi": 0.7, "alpha": 0.5}
    m = BornRigid(p["alpha"])
    xp = p["r"] * np.array([math.sin(p["theta"]) * math.sin(p["phi"]),
                            math.sin(p["theta"]) * math.cos(p["phi"]), math.cos(p["theta"])])
    eng = float(emission_time(m, xp, 0.0))
    x_app = float(apparent_position(m, xp, 0.0)[0])
    return _make(63, "(47)", "formula", "emission time at t_obs = 0 (accelerating sphere)", p,
                 printed_eq47(**p), eng, corrected_eq47(**p),
                 note="parameters chosen here (ERRATA checks 300 random cases); eq. (49) "
                 "survives", extra={"x_app_engine": x_app,
                                    "x_app_eq49": float(xp[0] + p["r"] ** 2 * p["alpha"] / 2)})


def _row66():
    p = {"alpha": 10.0, "v0": 0.2, "x0": 1.0}
    m = BornRigid(p["alpha"], v0=p["v0"], x0=(p["x0"], 3.0, 3.0))
    eng = float(np.min(m.first_visible([[0, y, 0] for y in (-15.0, 0.0, 15.0)])))
    times = (-10.0, -5.0, 0.0, 5.0, 10.0)
    vis = tuple(bool(_visible(m, [0, 0, 0], t)) for t in times)
    return _make(66, "text (figs. 29, 30)", "text",
                 "visibility threshold of the fig. 30 line (x0 = (1, 3, 3))", p,
                 printed_visibility_threshold(**p), eng, corrected_visibility_threshold(**p),
                 note="the fig. 30 panels at t_obs = -10, -5, 0 cannot show the line",
                 extra={"t_obs": times, "visible": vis})


_ROWS = {
    5: _row5, 6: _row6, 10: _row10, 13: _row13, 14: _row14, 17: _row17, 25: _row25,
    27: _row27, 29: _row29, 32: _row32, 43: _row43, 48: _row48, 51: _row51, 52: _row52,
    54: _row54, 55: _row55, 56: _row56, 60: _row60, 63: _row63, 66: _row66,
}

#: The ERRATA.md rows marked FAIL, in order.
FAIL_ROWS = tuple(sorted(_ROWS))


def compare(row):
    """Evaluate one FAIL row of ERRATA.md: printed, engine and corrected values.

    Parameters
    ----------
    row : int
        One of :data:`FAIL_ROWS`.

    Returns
    -------
    Comparison

    Raises
    ------
    ValueError
        If ``row`` is not a FAIL row.

    Notes
    -----
    The engine values come from :func:`relcourse.apparent_position` and friends with the
    exact closed forms, or from finite differences of them (rows 17, 25, 27, 29: good
    to about 1e-6, so those rows use ``rtol = 1e-6`` or looser).

    Examples
    --------
    >>> from relcourse import errata
    >>> c = errata.compare(5)
    >>> c.printed, c.engine, c.corrected
    (-0.75, -3.0..., -3.0...)
    """
    if isinstance(row, bool) or not isinstance(row, int | np.integer) or int(row) not in _ROWS:
        raise ValueError(f"row: must be one of the FAIL rows {FAIL_ROWS}; got {row!r}")
    return _ROWS[int(row)]()


def table(rows=None):
    """:func:`compare` for every FAIL row (or the given ones), as a list.

    Examples
    --------
    >>> from relcourse import errata
    >>> t = errata.table()
    >>> len(t), sum(c.printed_ok for c in t)
    (20, 0)
    """
    return [compare(r) for r in (FAIL_ROWS if rows is None else rows)]


def _fmt(v, digits):
    if v is None:
        return "-"
    if isinstance(v, tuple):
        return "(" + ", ".join(_fmt(x, digits) for x in v) + ")"
    v = float(v)
    if math.isinf(v):
        return "+inf" if v > 0 else "-inf"
    return f"{v:.{digits}g}"


def format_table(comparisons=None, digits=6):
    """A Markdown table of comparisons (default: :func:`table`), numbers rounded.

    Examples
    --------
    >>> from relcourse import errata
    >>> print(errata.format_table([errata.compare(5)]))
    | row | label | quantity | printed | engine | corrected | printed ok | corrected ok |
    |---|---|---|---|---|---|---|---|
    | 5 | (11) | x_app of a point crossing the origin | -0.75 | -3 | -3 | no | yes |
    """
    comparisons = table() if comparisons is None else comparisons
    yn = {True: "yes", False: "no", None: "-"}
    lines = [
        "| row | label | quantity | printed | engine | corrected | printed ok | corrected ok |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for c in comparisons:
        lines.append(
            f"| {c.row} | {c.label} | {c.quantity} | {_fmt(c.printed, digits)} | "
            f"{_fmt(c.engine, digits)} | {_fmt(c.corrected, digits)} | "
            f"{yn[c.printed_ok]} | {yn[c.corrected_ok]} |"
        )
    return "\n".join(lines)
