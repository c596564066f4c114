r"""Curves against observation time: apparent length, apparent speed, received wavelength.

Matplotlib line plots with :math:`t_{obs}` (s) across. The numbers come from the core:
:func:`relcourse.apparent_separation`, :func:`relcourse.apparent_velocity`,
:func:`relcourse.optics.observed_wavelength`.
Each function accepts ``ax`` so that several calls overlay (e.g. several speeds).
"""

__all__ = ["apparent_length_curve", "apparent_speed_curve", "wavelength_curve"]

import numpy as np

from ..appearance import apparent_separation, apparent_velocity
from ..errors import as_vector3, check_finite
from ._common import new_axes
from ._style import (
    COLORS,
    CYCLE,
    DPI,
    axis_label,
    fit_to_content,
    legend_outside,
    wrap_title,
)

_YSCALES = ("auto", "linear", "symlog", "log")
#: Single-panel curve figures: a 460 px wide plot with the legend at its right.
_FIGSIZE = (760 / DPI, 400 / DPI)


def _axes(ax):
    """``(fig, ax)``: the caller's axes, or a new figure sized for the book."""
    created = ax is None
    fig, ax = new_axes(ax, figsize=_FIGSIZE)
    if created:
        fig._relcourse_fit = True          # grown to its legend on every call
    return fig, ax


def _finish(fig, ax, title):
    ax.set_title(wrap_title(title, 470, font_px=14, sep="\n"), fontsize="medium")
    legend_outside(ax, "right")
    if getattr(fig, "_relcourse_fit", False):
        fit_to_content(fig)
    return fig


def _choose_yscale(ax, y, yscale, linthresh=1.0):
    """Apply ``yscale``; ``"auto"`` picks a symmetric log axis (linear within
    ``linthresh``) when a divergence would flatten the rest of the curve into a line.

    Returns the scale used, and says it in the axis title (see the callers).
    """
    if yscale not in _YSCALES:
        raise ValueError(f"yscale: must be one of {_YSCALES}; got {yscale!r}")
    if yscale == "auto":
        fin = np.abs(np.asarray(y, dtype=float))
        fin = fin[np.isfinite(fin)]
        typical = max(float(np.median(fin)) if fin.size else 1.0, linthresh)
        yscale = "symlog" if fin.size and fin.max() > 50.0 * typical else "linear"
    if yscale == "symlog":
        from matplotlib.ticker import FuncFormatter, NullLocator

        from ._style import fmt_num

        ax.set_yscale("symlog", linthresh=linthresh, linscale=2.5)
        fin = np.asarray(y, dtype=float)
        fin = fin[np.isfinite(fin)]
        lo, hi = (float(fin.min()), float(fin.max())) if fin.size else (-1.0, 1.0)
        ticks = [0.0, 0.5 * linthresh, -0.5 * linthresh]
        k = linthresh
        while k <= max(abs(lo), abs(hi)) * 1.001:
            ticks += [k, -k]
            k *= 10.0
        ax.set_yticks(sorted(v for v in ticks if lo - 1e-9 <= v <= hi + 1e-9 or
                             abs(v) <= linthresh))
        ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: fmt_num(v)))
        ax.yaxis.set_minor_locator(NullLocator())
    elif yscale == "log":
        ax.set_yscale("log")
    return yscale


def _times(t_obs):
    t = np.asarray(check_finite("t_obs", t_obs), dtype=float).ravel()
    if t.size < 2:
        raise ValueError(f"t_obs: need at least 2 observation times for a curve; got {t.size}")
    return t


def _next_color(ax):
    return CYCLE[len(ax.lines) % len(CYCLE)]


def apparent_length_curve(motion, xp_a, xp_b, t_obs, *, measured=True, label=None,
                          method="auto", ax=None, title=None, yscale="linear"):
    r"""Apparent length :math:`|\mathbf x_{app}(b) - \mathbf x_{app}(a)|` against ``t_obs``.

    .. math:: l_{app}(t_{obs}) = \left|\mathbf x_{app}(\mathbf x'_b, t_{obs})
              - \mathbf x_{app}(\mathbf x'_a, t_{obs})\right|

    Parameters
    ----------
    motion : relcourse.Motion
    xp_a, xp_b : array_like, shape (3,)
        Proper offsets of the two ends of the rod.
    t_obs : array_like
        Observation times (s), at least two.
    measured : bool
        Also draw the *measured* length, the distance between the two ends at the same
        lab time (``motion.position`` at ``t = t_obs``): the Lorentz-contracted length.
    label : str, optional
    method : {"auto", "exact", "solve"}
    ax : matplotlib.axes.Axes, optional
    title : str, optional
    yscale : {"linear", "auto", "symlog", "log"}
        ``"auto"``: a symmetric log axis when the length diverges (near a visibility
        horizon), stated in the axis title.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    Inertial rod along the motion: the paper's eq. (22) with erratum 14 (fig. 11,
    stretched by :math:`1/(1-\beta)` while approaching, contracted by :math:`1/(1+\beta)`
    receding). Born-rigid rod: eq. (42) with erratum 54 (figs. 26 and "funky").

    Examples
    --------
    >>> import numpy as np, relcourse as rc, relcourse.plotting as rcp
    >>> m = rc.Inertial([0.6, 0, 0])
    >>> fig = rcp.apparent_length_curve(m, [0, 0, 0], [1, 0, 0], [-1e6, 1e6])
    >>> np.round(fig.axes[0].lines[0].get_ydata(), 6)   # 0.8/0.4 and 0.8/1.6
    array([2. , 0.5])
    """
    xa = as_vector3("xp_a", xp_a)
    xb = as_vector3("xp_b", xp_b)
    t = _times(t_obs)
    fig, ax = _axes(ax)
    d = apparent_separation(motion, xa, xb, t, method=method)
    l_app = np.linalg.norm(d, axis=-1)
    col = _next_color(ax)
    ax.plot(t, l_app, color=col, lw=1.8, label=label or "apparent length")
    if measured:
        l_meas = np.linalg.norm(motion.position(xb, t) - motion.position(xa, t), axis=-1)
        ax.plot(t, l_meas, color=COLORS["measured"], lw=1.2, ls="--",
                label="measured length (same lab time)")
    used = _choose_yscale(ax, l_app, yscale)
    ax.set_xlabel(axis_label("t_obs"))
    ax.set_ylabel(axis_label("length") + (" (log scale above 1)" if used == "symlog" else ""))
    return _finish(fig, ax, title if title is not None else "Apparent length")


def apparent_speed_curve(motion, xp, t_obs, *, component=None, actual=True, label=None,
                         method="auto", ax=None, title=None, yscale="auto"):
    r"""Apparent speed :math:`|d\mathbf x_{app}/dt_{obs}|` (or one component) against ``t_obs``.

    .. math:: \frac{d\mathbf x_{app}}{dt_{obs}} = \frac{\mathbf v(t_{em})}
              {1 - \mathbf n\cdot\mathbf v(t_{em})}

    Parameters
    ----------
    motion : relcourse.Motion
    xp : array_like, shape (3,)
        Proper offset of the point.
    t_obs : array_like
        Observation times (s), at least two.
    component : {None, 0, 1, 2, "x", "y", "z"}
        None: the speed (magnitude); otherwise the signed velocity component.
    actual : bool
        Also draw the actual velocity (at lab time ``t_obs``) and the speed of light.
    label : str, optional
    method : {"auto", "exact", "solve"}
    ax : matplotlib.axes.Axes, optional
    title : str, optional
    yscale : {"auto", "linear", "symlog", "log"}
        ``"auto"`` (default): linear, unless the speed diverges (a body seen coming out
        of its visibility horizon, fig. 24: the image arrives from infinity), then a
        symmetric log axis that is linear for :math:`|v| \le 1` and logarithmic beyond,
        so that the part near the speed of light stays readable; the axis title says so.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    The paper's eq. (25) (inertial: :math:`\beta/(1-\beta)` approaching, superluminal
    for :math:`\beta > 1/2`; fig. 20) and eq. (39) (uniform acceleration, fig. 24).

    Examples
    --------
    >>> import numpy as np, relcourse as rc, relcourse.plotting as rcp
    >>> fig = rcp.apparent_speed_curve(rc.Inertial([0.8, 0, 0]), [0, 0, 0], [-1.0, 1.0])
    >>> np.round(fig.axes[0].lines[0].get_ydata(), 12)    # 0.8/0.2 and 0.8/1.8
    array([4.      , 0.444444])
    """
    p = as_vector3("xp", xp)
    t = _times(t_obs)
    axes = {"x": 0, "y": 1, "z": 2}
    if component is not None:
        comp = axes.get(component, component)
        if comp not in (0, 1, 2):
            raise ValueError(
                f"component: must be None, 0, 1, 2, 'x', 'y' or 'z'; got {component!r}"
            )
    fig, ax = _axes(ax)
    v_app = apparent_velocity(motion, p, t, method=method)
    col = _next_color(ax)
    if component is None:
        y = np.linalg.norm(v_app, axis=-1)
        what = "speed"
    else:
        y = v_app[:, comp]
        what = f"velocity v_{'xyz'[comp]}"
    ax.plot(t, y, color=col, lw=1.8, label=label or f"apparent {what}")
    if actual:
        v = motion.velocity(p, t)
        ya = np.linalg.norm(v, axis=-1) if component is None else v[:, comp]
        ax.plot(t, ya, color=COLORS["actual"], lw=1.2, ls="--",
                label=f"actual {what} (lab time t_obs)")
        ax.axhline(1.0, color=COLORS["observer"], lw=0.8, ls=":", label="speed of light c = 1")
    ys = np.concatenate([np.asarray(line.get_ydata(), dtype=float) for line in ax.lines
                         if len(line.get_ydata()) > 2] or [y])
    used = _choose_yscale(ax, ys, yscale if ax.get_yscale() == "linear" else "linear")
    if used == "linear" and ax.get_yscale() == "symlog":
        used = "symlog"
    ax.set_xlabel(axis_label("t_obs"))
    ax.set_ylabel(f"{what} (c = 1)" + ("\nlinear for |v| < 1, log beyond" if used == "symlog"
                                       else ""))
    return _finish(fig, ax, title if title is not None else f"Apparent {what}")


def wavelength_curve(motion, xp, t_obs, *, lambda_source=580.0, band=True, label=None,
                     method="auto", ax=None, title=None):
    r"""Received wavelength (nm) of one body point against ``t_obs``.

    .. math:: \lambda_r = \lambda_s / D,\qquad D = \frac{1}{\gamma(1 - \mathbf n\cdot\mathbf v)}

    Parameters
    ----------
    motion : relcourse.Motion
    xp : array_like, shape (3,)
    t_obs : array_like
        Observation times (s), at least two.
    lambda_source : float
        Wavelength emitted in the source's rest frame (nm).
    band : bool
        Shade the wavelengths the eye sees, each in its own colour
        (:func:`relcourse.optics.wavelength_to_srgb`).
    label : str, optional
    method : {"auto", "exact", "solve"}
    ax : matplotlib.axes.Axes, optional
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    The paper's eqs. (doppler1)-(doppler8) with errata 31-32; its "Doppler
    wavelength" figure (doppler_fig_3) shows a 580 nm source going from blue to red.

    Examples
    --------
    >>> import numpy as np, relcourse as rc, relcourse.plotting as rcp
    >>> fig = rcp.wavelength_curve(rc.Inertial([0.6, 0, 0]), [0, 0, 0], [-50.0, 50.0],
    ...                            lambda_source=500.0, band=False)
    >>> np.round(fig.axes[0].lines[0].get_ydata(), 6)    # 500/2 and 500*2 (eq. doppler1)
    array([ 250., 1000.])
    """
    from .. import optics

    p = as_vector3("xp", xp)
    t = _times(t_obs)
    lam_s = float(check_finite("lambda_source", lambda_source))
    if not lam_s > 0:
        raise ValueError(f"lambda_source: must be > 0 nm; got {lam_s!r}")
    fig, ax = _axes(ax)
    lam_r = np.asarray(optics.observed_wavelength(motion, p, t, lam_s, method=method))
    if band:
        lo, hi = optics.VISIBLE_NM
        grid = np.linspace(lo, hi, 120)
        rgb = np.asarray(optics.wavelength_to_srgb(grid), dtype=float)
        img = np.clip(rgb[:, None, :], 0.0, 1.0)
        ax.imshow(img, extent=(t.min(), t.max(), lo, hi), origin="lower", aspect="auto",
                  alpha=0.35, zorder=0)
    ax.plot(t, lam_r, color=_next_color(ax) if not band else COLORS["actual"], lw=1.8,
            label=label or f"received wavelength, source {lam_s:g} nm", zorder=2)
    ax.axhline(lam_s, color=COLORS["measured"], lw=0.8, ls="--", label="source wavelength")
    if band:
        mid = np.clip(np.asarray(optics.wavelength_to_srgb(540.0), dtype=float), 0, 1)
        ax.fill_between([], [], color=mid, alpha=0.35,
                        label="visible band 380-780 nm, in its colours")
    ax.set_xlabel(axis_label("t_obs"))
    ax.set_ylabel("received wavelength (nm)")
    return _finish(fig, ax, title if title is not None else "Received wavelength")
