r"""Light-cone diagrams: where worldlines cross the observer's past light cone (plotly 3D).

The axes are the lab coordinates x, y (light-seconds) and the time t (seconds, vertical).
The observer sits at the origin; at observation time :math:`t_{obs}` its past light cone
is :math:`t_{obs} - t = \sqrt{x^2 + y^2}`. Each body point's worldline meets that cone at
its emission event; the light ray from there runs along the cone to the observer, and the
events projected onto the x-y plane form the apparent shape (the paper's figs. 1-4, 27, 34).

The events come from :func:`relcourse.emission_event` and the worldlines from
``motion.position``: this module only draws them.
"""

__all__ = ["HORIZON_NAME", "lightcone_diagram"]

import numpy as np

from ..appearance import emission_event
from ..errors import check_finite
from ._common import as_body, has_connectivity, mesh_traces, new_figure, segments
from ._style import COLORS, axis_label, fmt_time, wrap_title

#: Name of the trace of a Born-rigid body's past horizon, the null plane t + x = t*.
HORIZON_NAME = "past horizon t + x = t* (sets visibility)"


def _subsample(n, k):
    """At most ``k`` indices spread evenly over ``range(n)``."""
    if n <= k:
        return np.arange(n)
    return np.unique(np.linspace(0, n - 1, k).round().astype(int))


def _default_t_range(t_obs, t_em):
    finite = t_em[np.isfinite(t_em)]
    lowest = float(finite.min()) if finite.size else t_obs - 4.0
    span = max(t_obs - lowest, 1.0)
    return lowest - 0.25 * span, t_obs + 0.25 * span


def _horizon_threshold(motion, xp):
    """Visibility threshold of a Born-rigid motion (None for motions without a horizon)."""
    if not hasattr(motion, "pivot"):
        return None
    fv = np.asarray(motion.first_visible(xp), dtype=float)
    if fv.size == 0 or not np.isfinite(fv).all():
        return None
    return float(np.min(fv))


def lightcone_diagram(motion, body, t_obs, *, t_range=None, n_samples=120, max_worldlines=40,
                      cone=True, rays=True, projection=True, horizon=True, method="auto",
                      fig=None, title=None):
    r"""Plotly 3D light-cone diagram (axes x, y, t) of a body seen at ``t_obs``.

    Draws the worldlines of (up to ``max_worldlines``) body points, the observer's past
    light cone at ``t_obs``, the emission events where the worldlines meet it, the light
    rays from those events to the observer, the projection of the events onto the x-y
    plane (the apparent shape, drawn at the bottom of the diagram), the observer, and,
    for a Born-rigid motion, its Rindler horizon.

    The cone drawn is

    .. math:: t = t_{obs} - \sqrt{x^2 + y^2},

    and each event :math:`(t_{em}, \mathbf x_{em})` satisfies
    :math:`t_{obs} - t_{em} = |\mathbf x_{em}|` (from :func:`relcourse.emission_event`).

    Parameters
    ----------
    motion : relcourse.Motion
        :class:`~relcourse.Inertial`, :class:`~relcourse.BornRigid` or any Motion.
    body : Mesh or array_like, shape (N, 3)
        A mesh (its edges or faces connect the events) or proper offsets of points. The
        diagram shows x and y; z components are not drawn (use a planar body).
    t_obs : float
        Observation time (s).
    t_range : (float, float), optional
        Time range of the worldlines; by default it covers every emission event.
    n_samples : int
        Samples per worldline.
    max_worldlines : int
        At most this many worldlines and rays are drawn (evenly spread over the points);
        the events and the apparent shape use every point.
    cone, rays, projection, horizon : bool
        Draw the light cone, the rays, the apparent shape and (Born-rigid only) the
        horizon.
    method : {"auto", "exact", "solve"}
        Passed to :func:`relcourse.emission_event`.
    fig : plotly.graph_objects.Figure, optional
        Figure to draw into (a new one by default).
    title : str, optional

    Returns
    -------
    plotly.graph_objects.Figure
        Trace names: ``"worldlines"``, ``"past light cone"``, ``"emission events"``,
        ``"emission events (points)"``, ``"light rays"``, ``"apparent shape"``,
        ``"observer worldline"``, ``"observer"``, and :data:`HORIZON_NAME` (the past
        horizon of a Born-rigid body). The axes are at equal scale (45-degree light cone).

    Notes
    -----
    The emission condition is the paper's eq. (extra1) (inertial) and its section 3
    (Born-rigid); the figures are its figs. 1-4 (inertial), 27 and 34 (accelerated).
    The horizon drawn is the body's **past horizon**, the null plane
    :math:`t + x = t^* = t_P + x_P` through the pivot and the observer's visibility
    threshold :math:`t^*` = ``motion.first_visible`` (erratum 53): every event of the
    body has :math:`t + x > t^*`, so before :math:`t^*` no light from it has reached the
    observer. (The future horizon :math:`t - t_P = x - x_P` is not drawn.)

    Examples
    --------
    >>> import relcourse as rc, relcourse.plotting as rcp
    >>> fig = rcp.lightcone_diagram(rc.Inertial([0.5, 0, 0]), [[0, 0, 0]], t_obs=1.0)
    >>> ev = next(t for t in fig.data if t.name == "emission events")
    >>> round(float(ev.z[0]), 12), round(float(ev.x[0]), 12)    # fig. 2: (2/3, 1/3)
    (0.666666666667, 0.333333333333)
    """
    import plotly.graph_objects as go

    t_obs = float(check_finite("t_obs", t_obs))
    xp, mesh = as_body(body)
    if xp.shape[0] == 0:
        raise ValueError("body: needs at least one point")
    ev = emission_event(motion, xp, t_obs, method=method)
    t_em = np.asarray(ev.t_em, dtype=float)
    x_em = np.asarray(ev.x_em, dtype=float)
    if t_range is None:
        t_lo, t_hi = _default_t_range(t_obs, t_em)
    else:
        t_lo, t_hi = (float(v) for v in check_finite("t_range", t_range))
        if not t_lo < t_hi:
            raise ValueError(f"t_range: must be (t_lo, t_hi) with t_lo < t_hi; got {t_range}")
    fig = new_figure(fig)

    # Worldlines, as one trace with NaN gaps.
    idx = _subsample(xp.shape[0], int(max_worldlines))
    ts = np.linspace(t_lo, t_hi, int(n_samples))
    pos = motion.position(xp[idx, None, :], ts[None, :])          # (k, T, 3)
    wl = np.concatenate(
        [np.concatenate([pos[..., :2], ts[None, :, None].repeat(len(idx), 0)], axis=-1),
         np.full((len(idx), 1, 3), np.nan)], axis=1).reshape(-1, 3)
    fig.add_trace(go.Scatter3d(
        x=wl[:, 0], y=wl[:, 1], z=wl[:, 2], mode="lines", name="worldlines",
        line={"color": COLORS["worldline"], "width": 3},
    ))

    ok = np.asarray(ev.visible, dtype=bool)
    reach = max(t_obs - t_lo, 1e-9)
    ev_pts = np.column_stack([x_em[:, 0], x_em[:, 1], t_em])
    # equal scale in x, y and t (the cone at 45 degrees), with no sliver
    pts = np.concatenate([wl[np.isfinite(wl).all(axis=1)],
                          ev_pts[np.isfinite(ev_pts).all(axis=1)],
                          [[0.0, 0.0, t_lo], [0.0, 0.0, t_hi]]])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    lo[:2] = np.minimum(lo[:2], -0.35 * reach)
    hi[:2] = np.maximum(hi[:2], 0.35 * reach)
    span = hi - lo
    need = (t_hi - t_lo) / 2.2                       # x, y at least t span / 2.2
    for k in (0, 1):
        if span[k] < need:
            c = 0.5 * (lo[k] + hi[k])
            lo[k], hi[k] = c - need / 2, c + need / 2
    lo[:2] -= 0.04 * (hi[:2] - lo[:2])
    hi[:2] += 0.04 * (hi[:2] - lo[:2])
    ranges = [[float(lo[0]), float(hi[0])], [float(lo[1]), float(hi[1])], [t_lo, t_hi]]
    if cone:
        # the cone over the whole x-y box (NaN below the time range): clean box edges
        gx = np.union1d(np.linspace(lo[0], hi[0], 41), [0.0])
        gy = np.union1d(np.linspace(lo[1], hi[1], 41), [0.0])
        X, Y = np.meshgrid(gx, gy)
        Z = t_obs - np.hypot(X, Y)
        Z[Z < t_lo] = np.nan
        fig.add_trace(go.Surface(
            x=X, y=Y, z=Z, name="past light cone",
            showscale=False, opacity=0.25, hoverinfo="skip", showlegend=True,
            colorscale=[[0, COLORS["cone"]], [1, COLORS["cone"]]],
        ))

    events = np.column_stack([x_em[:, 0], x_em[:, 1], t_em])
    fig.add_traces(mesh_traces(
        events, mesh, color=COLORS["emission"], name="emission events", opacity=0.9,
    ))
    # the individual events as markers too (always present: a fixed list of traces)
    fig.add_trace(go.Scatter3d(
        x=events[ok, 0], y=events[ok, 1], z=events[ok, 2], mode="markers",
        name="emission events (points)", showlegend=False,
        marker={"size": 2.5 if has_connectivity(mesh) else 5, "color": COLORS["emission"]},
    ))
    if rays:
        sel = idx[ok[idx]]
        seg = segments(events[sel], np.tile([0.0, 0.0, t_obs], (len(sel), 1)))
        fig.add_trace(go.Scatter3d(
            x=seg[:, 0], y=seg[:, 1], z=seg[:, 2], mode="lines", name="light rays",
            line={"color": COLORS["ray"], "width": 2},
        ))
    if projection:
        flat = np.column_stack([x_em[:, 0], x_em[:, 1], np.full(len(t_em), t_lo)])
        fig.add_traces(mesh_traces(
            flat, mesh, color=COLORS["apparent"], name="apparent shape", opacity=0.9,
        ))

    fig.add_trace(go.Scatter3d(
        x=[0.0, 0.0], y=[0.0, 0.0], z=[t_lo, t_hi], mode="lines",
        name="observer worldline", line={"color": COLORS["observer"], "width": 3, "dash": "dash"},
    ))
    fig.add_trace(go.Scatter3d(
        x=[0.0], y=[0.0], z=[t_obs], mode="markers", name="observer",
        marker={"size": 6, "color": COLORS["observer"], "symbol": "diamond"},
    ))

    if horizon:
        t_star = _horizon_threshold(motion, xp)
        if t_star is not None:
            xs = np.linspace(ranges[0][0], ranges[0][1], 2)
            ys = np.linspace(ranges[1][0], ranges[1][1], 2)
            X, Y = np.meshgrid(xs, ys)
            fig.add_trace(go.Surface(
                x=X, y=Y, z=t_star - X, name=HORIZON_NAME, showscale=False,
                opacity=0.2, showlegend=True, hoverinfo="skip",
                colorscale=[[0, COLORS["horizon"]], [1, COLORS["horizon"]]],
            ))

    if title is None:
        title = f"Past light cone at {fmt_time(t_obs)}"
    sizes = np.array([r[1] - r[0] for r in ranges])
    ratio = sizes / sizes.max()
    fig.update_layout(
        title={"text": wrap_title(title, 700), "x": 0.02, "xanchor": "left"},
        scene={
            "xaxis": {"title": axis_label("x"), "range": ranges[0]},
            "yaxis": {"title": axis_label("y"), "range": ranges[1]},
            "zaxis": {"title": axis_label("t"), "range": ranges[2]},
            "aspectmode": "manual",
            "aspectratio": {"x": float(ratio[0]), "y": float(ratio[1]), "z": float(ratio[2])},
            "domain": {"x": [0.0, 0.72], "y": [0.0, 1.0]},
        },
        legend={"x": 0.74, "xanchor": "left", "y": 0.95, "yanchor": "top",
                "itemsizing": "constant"},
        width=760, height=560,
        margin={"l": 0, "r": 0, "t": 50, "b": 0},
    )
    return fig
