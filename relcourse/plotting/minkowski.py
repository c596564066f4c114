r"""Minkowski (t-x) diagrams: actual and apparent trajectories, light cones, horizons.

Matplotlib, position x (light-seconds) across and time t (seconds) up, as in the
paper's figs. 22-25 and 33. For each chosen body point the diagram shows its *actual*
worldline :math:`x(t)` (``motion.position``) and its *apparent* trajectory
:math:`x_{app}(t_{obs})` (:func:`relcourse.apparent_position`), the observer's past light
cone :math:`t = t_{obs} - |x|` at chosen observation times with the emission events on
it, and, for a Born-rigid body, its future and past horizons and the visibility threshold.
The diagram is drawn at equal scale: light rays run at 45 degrees.
"""

__all__ = ["minkowski_diagram"]

import numpy as np

from ..appearance import apparent_position, emission_event
from ..errors import check_finite
from ._common import as_body, new_axes
from ._style import (
    COLORS,
    CYCLE,
    DPI,
    axis_label,
    fit_to_content,
    fmt_num,
    legend_outside,
    wrap_title,
)


def _pivot(motion):
    """``(t_P, x_P)`` of a Born-rigid motion, or None."""
    piv = getattr(motion, "pivot", None)
    if piv is None:
        return None
    if callable(piv):
        piv = piv()
    if hasattr(piv, "t") and hasattr(piv, "x"):
        t_p, x_p = piv.t, piv.x
    else:
        t_p, x_p = piv[0], piv[1]
    x_p = np.asarray(x_p, dtype=float)
    if x_p.ndim:          # a 3-vector pivot: its x component
        x_p = x_p[0]
    return float(t_p), float(x_p)


def _simultaneity_lines(motion, xp, times, x_hi):
    """Segments ``[(x0, t0), (x1, t1)]`` of lines of simultaneity of the body.

    Born-rigid: the line of constant rapidity through the pivot, from the pivot to the
    frontmost point, at the reference point's lab times ``times`` (every point of the
    body is at rest in the same frame along it). Otherwise (Bell's ships): the rest-frame
    simultaneity line of the first (rear) point at each time, to the right edge.
    """
    piv = _pivot(motion)
    out = []
    for t in times:
        if piv is not None:
            t_p, x_p = piv
            ref = np.asarray(motion.position(np.zeros(3), t), dtype=float)[0]
            eta = np.arctanh(np.clip((t - t_p) / max(ref - x_p, 1e-300), -1 + 1e-15,
                                     1 - 1e-15))
            front = float(np.max(xp[:, 0]))
            r = 1.0 / motion.alpha + front
            out.append(((x_p, t_p), (x_p + r * np.cosh(eta), t_p + r * np.sinh(eta)),
                        float(np.tanh(eta))))
        else:
            p0 = xp[int(np.argmin(xp[:, 0]))]
            p1 = xp[int(np.argmax(xp[:, 0]))]
            x0 = float(np.asarray(motion.position(p0, t), dtype=float)[0])
            v = float(np.asarray(motion.velocity(p0, t), dtype=float)[0])
            # where the line meets the front point's worldline (sign change, interpolated)
            tt = np.linspace(t, t + 4 * (x_hi - x0) + 10.0, 4001)
            xf = np.asarray(motion.position(p1, tt), dtype=float)[:, 0]
            g = tt - t - v * (xf - x0)
            k = np.nonzero(np.diff(np.sign(g)) != 0)[0]
            if len(k):
                k = int(k[0])
                w = g[k] / (g[k] - g[k + 1])
                x1 = float(xf[k] + w * (xf[k + 1] - xf[k]))
            else:
                x1 = x_hi
            out.append(((x0, t), (x1, t + v * (x1 - x0)), v))
    return out


def _equal_scale_limits(x_lo, x_hi, t_lo, t_hi, x_given, t_given, lo_aspect=0.6,
                        hi_aspect=1.5):
    """Widen the ranges that were not given so that the t/x box is no sliver."""
    wx, wt = x_hi - x_lo, t_hi - t_lo
    aspect = wt / wx
    if aspect > hi_aspect and not x_given:
        grow = wt / hi_aspect - wx
        x_lo, x_hi = x_lo - grow / 2, x_hi + grow / 2
    elif aspect < lo_aspect and not t_given:
        grow = wx * lo_aspect - wt
        t_lo, t_hi = t_lo - grow / 2, t_hi + grow / 2
    return x_lo, x_hi, t_lo, t_hi


def minkowski_diagram(motion, body, t_obs=(), *, t_range=None, x_range=None, n_samples=400,
                      actual=True, apparent=True, cones=True, horizon=True, labels=None,
                      method="auto", ax=None, title=None, equal_scale=True,
                      simultaneity="auto"):
    r"""Matplotlib t-x diagram of body points: actual vs apparent trajectory.

    Drawn at equal scale by default (one light-second across is one second up), so light
    rays run at 45 degrees, as in Taylor & Wheeler.

    Parameters
    ----------
    motion : relcourse.Motion
    body : array_like, shape (N, 3), or Mesh
        Proper offsets of the points to draw (only their x coordinates are shown).
    t_obs : float or sequence of float
        Observation times (s) at which to draw the observer's past light cone
        :math:`t = t_{obs} - |x|` and the emission events on it.
    t_range : (float, float), optional
        Time range (s); default ``(-5, 5)`` widened to include every ``t_obs`` and event.
    x_range : (float, float), optional
        Position range (light-seconds); default: the actual worldlines, the emission
        events, the observer (and the pivot of a Born-rigid motion), widened at equal
        scale so that the panel is no sliver. Apparent trajectories leave the panel where
        they run off it (superluminal branches, the approach to the visibility horizon).
    n_samples : int
        Samples along each curve.
    actual, apparent, cones, horizon : bool
        Draw the actual worldlines, the apparent trajectories, the light cones, and the
        future and past horizons with the visibility horizon (Born-rigid motions only).
    labels : sequence of str, optional
        Legend labels of the points.
    method : {"auto", "exact", "solve"}
    ax : matplotlib.axes.Axes, optional
    title : str, optional
    equal_scale : bool
        Equal scale in x and t (45-degree light lines).
    simultaneity : {"auto"} or bool or sequence of float
        Lines of simultaneity of the body at the reference point's lab times: for a
        Born-rigid body the lines of constant rapidity through the pivot (every point is
        at rest in one frame along each), for Bell's ships the rear ship's rest-frame
        simultaneity line. ``"auto"``: three lines for an accelerated body of two or more
        points drawn without light cones; a sequence gives the lab times.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    The apparent trajectory of an inertial point along x is the paper's eq. (24) with
    erratum 5, :math:`x_{app} = \beta t_{obs}/(1 + \beta\,\mathrm{sgn}\,t_{obs})`; of a
    uniformly accelerated point eq. (38), with the horizontal asymptote at the visibility
    threshold :math:`t_{obs} = -1/\alpha` (fig. 24, errata 48, 53).

    A Born-rigid body's worldlines are hyperbolae about the pivot :math:`(t_P, x_P)`,
    asymptotic to two null lines through it: the **future horizon**
    :math:`t - t_P = x - x_P` (approached as :math:`t \to \infty`) and the **past
    horizon** :math:`t - t_P = -(x - x_P)`, i.e. :math:`t + x = t^* = t_P + x_P`. Every
    event of the body has :math:`t + x > t^*`, and light running towards the observer
    keeps :math:`t + x`, so the observer at the origin sees the body only for
    :math:`t_{obs} > t^*` (``motion.first_visible``): the past horizon sets visibility.
    The diagram continues it from the pivot to the observer's worldline at :math:`t^*`.

    Examples
    --------
    >>> import relcourse as rc, relcourse.plotting as rcp
    >>> fig = rcp.minkowski_diagram(rc.Inertial([0.6, 0, 0]), [[0, 0, 0]], t_obs=[2.0])
    >>> ax = fig.axes[0]
    >>> labels = [line.get_label() for line in ax.lines]
    >>> "apparent x_app(t_obs), point 0" in labels, "past light cone" in labels
    (True, True)
    >>> ax.get_aspect()                       # equal scale: light at 45 degrees
    1.0
    """
    xp, _ = as_body(body)
    t_list = np.atleast_1d(check_finite("t_obs", t_obs)).astype(float).ravel()
    events = None
    if t_list.size:
        events = emission_event(motion, xp[:, None, :], t_list[None, :], method=method)
    t_given = t_range is not None
    if t_range is None:
        lo, hi = -5.0, 5.0
        if t_list.size:
            lo, hi = min(lo, t_list.min() - 1), max(hi, t_list.max() + 1)
            fin = events.t_em[np.isfinite(events.t_em)]
            if fin.size:
                lo = min(lo, fin.min() - 1)
    else:
        lo, hi = (float(v) for v in check_finite("t_range", t_range))
        if not lo < hi:
            raise ValueError(f"t_range: must be (t_lo, t_hi) with t_lo < t_hi; got {t_range}")
    piv = _pivot(motion) if horizon else None
    n_pts = len(xp)
    leg_w = 0 if n_pts == 0 else 250
    created = ax is None
    fig, ax = new_axes(ax, figsize=((430 + 75 + leg_w) / DPI, 480 / DPI))
    ts = np.linspace(lo, hi, int(n_samples))
    xs_seen = [0.0]
    handles = []
    for i, p in enumerate(xp):
        col = CYCLE[i % len(CYCLE)] if n_pts > 1 else COLORS["actual"]
        name = labels[i] if labels is not None else f"point {i}"
        if actual:
            x_act = motion.position(p, ts)[:, 0]
            ax.plot(x_act, ts, color=col, lw=1.8, label=f"actual x(t), {name}")
            xs_seen.extend(x_act[np.isfinite(x_act)].tolist())
        if apparent:
            x_app = apparent_position(motion, p, ts, method=method)[:, 0]
            ax.plot(x_app, ts, color=col if n_pts > 1 else CYCLE[0], lw=1.8, ls="--",
                    label=f"apparent x_app(t_obs), {name}")
        if n_pts > 1:
            from matplotlib.lines import Line2D

            handles.append(Line2D([], [], color=col, lw=3, label=name))
    if t_list.size:
        ok = events.visible
        xs_seen.extend(events.x_em[..., 0][ok].tolist())
    if piv is not None:
        xs_seen.append(piv[1])
    x_given = x_range is not None
    if x_range is None:
        x_lo, x_hi = min(xs_seen), max(xs_seen)
        pad = 0.06 * max(x_hi - x_lo, 1.0)
        x_lo, x_hi = x_lo - pad, x_hi + pad
    else:
        x_lo, x_hi = (float(v) for v in check_finite("x_range", x_range))
        if not x_lo < x_hi:
            raise ValueError(f"x_range: must be (x_lo, x_hi) with x_lo < x_hi; got {x_range}")
    if equal_scale:
        x_lo, x_hi, lo, hi = _equal_scale_limits(x_lo, x_hi, lo, hi, x_given, t_given)
    if cones and t_list.size:
        for k, t in enumerate(t_list):
            reach = t - lo
            ax.plot([-reach, 0.0, reach], [lo, t, lo], color=COLORS["cone"], lw=1.2,
                    label="past light cone" if k == 0 else None)
        ok = events.visible
        ax.plot(events.x_em[..., 0][ok], events.t_em[ok], "o", color=COLORS["emission"],
                ms=5, label="emission events", zorder=5)
        # the event at (x_em, t_em) is *seen* at (x_em, t_obs): join them
        tt = np.broadcast_to(t_list, ok.shape)
        for k, (xe, te, to) in enumerate(zip(events.x_em[..., 0][ok], events.t_em[ok], tt[ok],
                                             strict=True)):
            ax.plot([xe, xe], [te, to], color=COLORS["emission"], lw=0.9, ls=":",
                    label="seen there at t_obs" if k == 0 else None)
        ax.plot(np.zeros(t_list.size), t_list, "D", color=COLORS["observer"], ms=6,
                label="observer at t_obs", zorder=5)
    ax.axvline(0.0, color=COLORS["observer"], lw=1, ls=":", label="observer worldline")
    if piv is not None:
        t_p, x_p = piv
        big = 2 * (abs(hi - lo) + abs(x_hi - x_lo) + abs(x_p) + abs(t_p))
        ax.plot([x_p, x_p + big], [t_p, t_p + big], color=COLORS["horizon"], lw=1.2,
                ls="-.", label="future horizon t - t_P = x - x_P")
        t_star = t_p + x_p
        ax.plot([x_p, x_p + big], [t_p, t_p - big], color=COLORS["horizon"], lw=1.2, ls="-.",
                label=f"past horizon t + x = t* = {fmt_num(t_star)} s")
        # continued as a light ray to the observer: first light arrives at t_obs = t*
        ax.plot([x_p, 0.0], [t_p, t_p + x_p], color=COLORS["horizon"], lw=0.9, ls=(0, (1, 2)))
        t_vis = float(np.min(motion.first_visible(xp)))
        ax.plot([0.0], [t_vis], marker="*", ms=11, color=COLORS["horizon"], ls="none",
                label=f"visibility threshold t_obs = {fmt_num(t_vis)} s"
                + ("" if lo <= t_vis <= hi else
                   (" (below the panel)" if t_vis < lo else " (above the panel)")), zorder=6)
        ax.plot([x_p], [t_p], "o", ms=5, mfc="white", mec=COLORS["horizon"], ls="none",
                label="pivot (t_P, x_P)", zorder=6)
    sim_times = _sim_times(simultaneity, motion, n_pts, cones and t_list.size > 0, lo, hi, piv)
    if sim_times:
        for k, ((x0, t0), (x1, t1), _) in enumerate(
                _simultaneity_lines(motion, xp, sim_times, x_hi)):
            what = ("simultaneous in the body's frame" if piv is not None or
                    _pivot(motion) is not None else "simultaneous for the rear ship")
            ax.plot([x0, x1], [t0, t1], color=COLORS["simultaneity"], lw=1.0,
                    label=what if k == 0 else None, zorder=1)
    ax.set_xlim(x_lo, x_hi)
    ax.set_ylim(lo, hi)
    if equal_scale:
        ax.set_aspect("equal", adjustable="box")
        if created:      # a figure as tall as the equal-scale box needs (and the legend)
            box_h = float(np.clip(430 * (hi - lo) / (x_hi - x_lo), 230, 600))
            fig.set_size_inches(fig.get_size_inches()[0], (box_h + 95) / DPI)
    ax.set_xlabel(axis_label("x"))
    ax.set_ylabel(axis_label("t"))
    ax.set_title(wrap_title(title if title is not None else
                            "Worldlines (solid) and what is seen (dashed)", 440, 14, "\n"),
                 fontsize="medium")
    leg = legend_outside(ax, "right")
    if handles and leg is not None:
        # one entry per point (colour) above the line styles
        h, lab = ax.get_legend_handles_labels()
        keep = [(a, b) for a, b in zip(h, lab, strict=True)
                if not b.startswith(("actual x(t), ", "apparent x_app(t_obs), "))]
        from matplotlib.lines import Line2D

        styles = []
        if actual:
            styles.append(Line2D([], [], color="0.2", lw=1.8, label="actual x(t)"))
        if apparent:
            styles.append(Line2D([], [], color="0.2", lw=1.8, ls="--",
                                 label="apparent x_app(t_obs)"))
        hh = handles + styles + [a for a, _ in keep]
        leg.remove()
        ax.legend(hh, [x.get_label() for x in handles + styles] + [b for _, b in keep],
                  loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0,
                  fontsize="small", frameon=False)
    if created:
        fit_to_content(fig)
    return fig


def _sim_times(simultaneity, motion, n_pts, with_cones, lo, hi, piv):
    """Lab times of the simultaneity lines (an empty list when none)."""
    if simultaneity is False or simultaneity is None:
        return []
    accelerated = hasattr(motion, "alpha")
    if isinstance(simultaneity, str):
        if simultaneity != "auto":
            raise ValueError(f"simultaneity: must be 'auto', a bool or lab times; got "
                             f"{simultaneity!r}")
        if not (accelerated and n_pts > 1 and not with_cones):
            return []
        simultaneity = True
    if simultaneity is True:
        if not accelerated:
            return []
        start = lo if piv is None else max(lo, piv[0])
        return [float(v) for v in np.linspace(start, hi, 5)[1:-1]]
    return [float(v) for v in np.atleast_1d(check_finite("simultaneity", simultaneity))]
