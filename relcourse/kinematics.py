"""Lorentz factors and boosts: the kinematics every other module uses.

The one numerically delicate quantity is ``1 - |beta|^2``: plain subtraction loses
about ``log10(gamma^2)`` digits when |beta| is near 1. :func:`one_minus_beta_squared`
computes it with error-free products and a compensated sum, accurate to a few ulp for
any direction of ``beta``.
"""

__all__ = [
    "gamma",
    "lorentz_matrix",
    "one_minus_beta_squared",
    "rapidity",
]

import numpy as np

from .errors import RelativityError, as_points

_SPLIT = 134217729.0  # 2**27 + 1, Dekker's splitter for float64


def _two_product(a, b):
    """Error-free product: a*b == p + e exactly (Dekker / Veltkamp)."""
    p = a * b
    ca = _SPLIT * a
    a_hi = ca - (ca - a)
    a_lo = a - a_hi
    cb = _SPLIT * b
    b_hi = cb - (cb - b)
    b_lo = b - b_hi
    e = ((a_hi * b_hi - p) + a_hi * b_lo + a_lo * b_hi) + a_lo * b_lo
    return p, e


def _two_sum(a, b):
    s = a + b
    bb = s - a
    e = (a - (s - bb)) + (b - bb)
    return s, e


def _one_minus_sumsq(beta):
    """Unchecked compensated 1 - sum(beta_i^2) over the last axis."""
    s = np.ones(beta.shape[:-1])
    comp = np.zeros(beta.shape[:-1])
    for i in range(3):
        p, e = _two_product(beta[..., i], beta[..., i])
        s, c1 = _two_sum(s, -p)
        comp = comp + c1 - e
    return s + comp


def one_minus_beta_squared(beta):
    r"""Compute :math:`1 - |\boldsymbol\beta|^2` without cancellation.

    Parameters
    ----------
    beta : array_like, shape (..., 3)
        Velocities in units of c.

    Returns
    -------
    numpy.ndarray, shape (...)
        ``1 - |beta|^2``, accurate to a few ulp even for |beta| = 1 - 1e-12.
        It is not checked for sign: use :func:`gamma` for a checked Lorentz factor.

    Examples
    --------
    >>> import relcourse as rc
    >>> b = 1 - 1e-12
    >>> float(rc.one_minus_beta_squared([b, 0, 0]))      # (1 - b)(1 + b)
    1.99995575...e-12
    """
    beta = as_points("beta", beta)
    return _one_minus_sumsq(beta)


def _checked_omb2(beta):
    beta = as_points("beta", beta)
    omb2 = _one_minus_sumsq(beta)
    bad = ~(omb2 > 0)
    if np.any(bad):
        speeds = np.linalg.norm(beta, axis=-1)
        worst = float(np.max(np.where(bad, speeds, -np.inf)))
        raise RelativityError(
            f"beta: |beta| must be < 1 (c = 1); got |beta| = {worst:.15g} "
            f"({int(np.count_nonzero(bad))} of {bad.size} values out of range)"
        )
    return beta, omb2


def gamma(beta):
    r"""Lorentz factor :math:`\gamma = 1/\sqrt{1 - |\boldsymbol\beta|^2}`.

    .. math:: \gamma = \frac{1}{\sqrt{1 - \beta_x^2 - \beta_y^2 - \beta_z^2}}

    Parameters
    ----------
    beta : array_like, shape (3,) or (..., 3)
        Velocity 3-vector(s) in units of c; each must have |beta| < 1.

    Returns
    -------
    numpy.ndarray, shape () or (...)

    Raises
    ------
    RelativityError
        If any |beta| >= 1 or any component is NaN or infinite.

    Notes
    -----
    The paper writes it under its eq. (6). ``1 - |beta|^2`` is formed by a compensated
    sum (see :func:`one_minus_beta_squared`).

    Examples
    --------
    >>> import relcourse as rc
    >>> float(rc.gamma([0.6, 0.0, 0.0]))
    1.25
    >>> rc.gamma([[0.6, 0, 0], [0, 0.8, 0]])
    array([1.25      , 1.66666667])
    """
    _, omb2 = _checked_omb2(beta)
    return 1.0 / np.sqrt(omb2)


def rapidity(beta):
    r"""Rapidity :math:`\eta = \operatorname{artanh}|\boldsymbol\beta|`.

    .. math:: \eta = \operatorname{asinh}(\gamma|\boldsymbol\beta|)

    computed from the compensated :math:`1 - |\boldsymbol\beta|^2`, so it keeps full
    accuracy for |beta| near 1 in any direction (artanh of a rounded norm would not).

    Examples
    --------
    >>> import relcourse as rc
    >>> round(float(rc.rapidity([0.6, 0, 0])), 12)
    0.69314718056
    >>> float(rc.rapidity([1 - 2**-53, 0, 0]))            # artanh(1 - 2^-53) = 18.7...
    18.714973875118524
    """
    beta, omb2 = _checked_omb2(beta)
    b = np.sqrt(np.einsum("...i,...i->...", beta, beta))
    return np.arcsinh(b / np.sqrt(omb2))


def lorentz_matrix(beta):
    r"""The 4x4 boost matrix :math:`\Lambda(\boldsymbol\beta)` (coordinates (t, x, y, z)).

    It maps lab-frame coordinates to the coordinates of the frame moving with velocity
    ``beta``:

    .. math::
        \Lambda^0{}_0 = \gamma,\quad \Lambda^0{}_i = \Lambda^i{}_0 = -\gamma\beta_i,\quad
        \Lambda^i{}_j = \delta_{ij} + \frac{\gamma^2}{1+\gamma}\beta_i\beta_j .

    Parameters
    ----------
    beta : array_like, shape (3,) or (..., 3)

    Returns
    -------
    numpy.ndarray, shape (4, 4) or (..., 4, 4)

    Notes
    -----
    The paper's eq. (6). Its inverse is ``lorentz_matrix(-beta)``.

    Examples
    --------
    >>> import numpy as np, relcourse as rc
    >>> L = rc.lorentz_matrix([0.6, 0, 0])
    >>> L[:2, :2]
    array([[ 1.25, -0.75],
           [-0.75,  1.25]])
    >>> bool(np.allclose(L @ rc.lorentz_matrix([-0.6, 0, 0]), np.eye(4)))
    True
    """
    beta, omb2 = _checked_omb2(beta)
    g = 1.0 / np.sqrt(omb2)
    shape = beta.shape[:-1]
    out = np.zeros((*shape, 4, 4))
    out[..., 0, 0] = g
    out[..., 0, 1:] = -g[..., None] * beta
    out[..., 1:, 0] = -g[..., None] * beta
    coef = (g * g / (1.0 + g))[..., None, None]
    out[..., 1:, 1:] = np.eye(3) + coef * beta[..., :, None] * beta[..., None, :]
    return out
