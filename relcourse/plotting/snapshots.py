r"""Snapshots: the apparent shape of a body at several observation times (plotly).

Each panel shows the mesh returned by :func:`relcourse.apparent` at one :math:`t_{obs}`
(solid) with the *measured* shape, the body's lab-frame position at the same lab time
(``motion.position(vertices, t_obs)``, Lorentz-contracted), dashed. This is the paper's
figs. 5-7, 10, 12-19, 28-31, 35 and 36.

By default the panels are 2D views in the coordinate plane that contains the motion and
the line of sight (:func:`relcourse.plotting._view.view_plane`): a 2D figure reads at a
glance and costs the browser no WebGL context. Every panel of a strip has the same fixed
axes at equal scale, so positions and sizes compare across panels; strips of wide panels
are stacked, square ones go two side by side. ``plane=None`` draws one 3D scene with the
body at every time instead (one WebGL context for the whole strip).
"""

__all__ = ["snapshots"]

import numpy as np

from ..errors import check_finite
from ._common import as_body, edge_list, mesh_traces
from ._style import (
    COLORS,
    MIN_PANEL_PX,
    axis_label,
    equal_limits,
    fmt_time,
    time_colors,
    wrap_title,
)
from ._view import PLANES, projected_lines, view_plane

_PLANES = PLANES
_LAYOUT_CHOICES = ("auto", "xy", "xz", "yz")
#: Width of a stacked panel and of a side-by-side panel in the book (px).
_WIDE_PX, _SQUARE_PX = 660, 356


def _bounds(arrays):
    pts = [a[np.isfinite(a).all(axis=1)] for a in arrays if a is not None]
    pts = np.concatenate(pts) if pts else np.zeros((0, 3))
    if pts.size == 0:
        pts = np.zeros((1, 3))
    return pts.min(axis=0), pts.max(axis=0)


def _apparent_mesh(mesh, motion, t, method):
    from ..shapes import apparent

    return apparent(mesh, motion, t, method=method)


def lines_2d(points, mesh, dims):
    """x, y of a point set, as edge polylines (NaN gaps) when the mesh has connectivity."""
    e = edge_list(mesh)
    p = np.asarray(points, dtype=float)[:, dims]
    if e is None:
        return p[:, 0], p[:, 1], "markers"
    seg = np.full((len(e), 3, 2), np.nan)
    seg[:, 0] = p[e[:, 0]]
    seg[:, 1] = p[e[:, 1]]
    seg = seg.reshape(-1, 2)
    return seg[:, 0], seg[:, 1], "lines"


def _layout(n, lo, hi, cols):
    """``(rows, cols, panel width px, aspect)`` of a 2D strip with the common box lo-hi."""
    w, h = max(hi[0] - lo[0], 1e-9), max(hi[1] - lo[1], 1e-9)
    aspect = float(np.clip(h / w, 0.22, 1.5))
    wide = aspect < 0.7
    ncols = 1 if wide or n == 1 else min(2, n if cols is None else max(1, int(cols)))
    px = _WIDE_PX if ncols == 1 and wide else (_SQUARE_PX if ncols == 2 else 480)
    px = max(px, MIN_PANEL_PX["book"])
    return -(-n // ncols), ncols, px, aspect


def snapshots(mesh, motion, t_obs, *, measured=True, plane="auto", cols=None, observer=True,
              frame_observer=False, method="auto", fig=None, title=None):
    r"""Apparent shapes of ``mesh`` at the observation times ``t_obs``, at one fixed scale.

    Panel k shows ``rc.apparent(mesh, motion, t_obs[k]).vertices``: every vertex where
    the observer at the origin sees it at :math:`t_{obs}`, i.e. its lab position at the
    emission time :math:`t_{em}` with :math:`t_{obs} - t_{em} = |\mathbf x(t_{em})|`.

    Parameters
    ----------
    mesh : relcourse.shapes.Mesh or array_like (N, 3)
        The body in its rest frame (proper offsets). In 2D a surface is drawn as the
        outline of its projection, a mesh with edges as its edges, bare points as markers.
    motion : relcourse.Motion
    t_obs : float or sequence of float
        Observation times (s), one panel each.
    measured : bool
        Draw the measured (lab-simultaneous, Lorentz-contracted) shape, dashed.
    plane : {"auto", "xy", "xz", "yz", None}
        ``"auto"`` (default): 2D panels in the coordinate plane containing the velocity
        and the line of sight; a coordinate plane: 2D panels in that plane; None: one 3D
        scene with the body at every time (colour and label per time).
    cols : int, optional
        Panels side by side, at most 2 (so that each stays at least 350 px wide in the
        book); strips of wide panels are always stacked in one column.
    observer : bool
        Mark the observer at the origin.
    frame_observer : bool
        Widen the common range to include the observer.
    method : {"auto", "exact", "solve"}
    fig : plotly.graph_objects.Figure, optional
        A figure from ``plotly.subplots.make_subplots`` with a matching grid (2D).
    title : str, optional

    Returns
    -------
    plotly.graph_objects.Figure
        Per panel, traces named ``"seen"`` (the apparent shape), ``"measured"`` and
        ``"observer"``; each trace's ``meta`` holds ``{"t_obs": ..., "kind": "seen" |
        "measured" | "observer"}``. In 2D, ``fig.layout.meta`` holds the ``plane``.

    Notes
    -----
    The apparent positions are the paper's eq. (10) (inertial) and section 3 (Born-rigid);
    the measured shape is eq. (6) at lab time :math:`t_{obs}`.

    Examples
    --------
    >>> import numpy as np, relcourse as rc, relcourse.plotting as rcp
    >>> rod = np.array([[-1.0, 0, 0], [1.0, 0, 0]])
    >>> fig = rcp.snapshots(rod, rc.Inertial([0.6, 0, 0]), [-4.0, 4.0], plane="xy")
    >>> [(t.name, t.meta["t_obs"]) for t in fig.data][:3]
    [('measured', -4.0), ('seen', -4.0), ('observer', -4.0)]
    >>> fig.layout.xaxis.range == fig.layout.xaxis2.range     # one fixed frame
    True
    """
    times = np.atleast_1d(check_finite("t_obs", t_obs)).astype(float).ravel()
    if times.size == 0:
        raise ValueError("t_obs: need at least one observation time")
    if plane is not None and plane not in _LAYOUT_CHOICES:
        raise ValueError(f"plane: must be 'auto', 'xy', 'xz', 'yz' or None; got {plane!r}")
    if cols is not None and int(cols) < 1:
        raise ValueError(f"cols: must be >= 1; got {cols}")
    xp, body = as_body(mesh, "mesh")

    panels = []
    for t in times:
        if body is not None and hasattr(body, "faces"):
            seen = np.asarray(_apparent_mesh(body, motion, float(t), method).vertices,
                              dtype=float)
        else:
            from ..appearance import apparent_position

            seen = np.asarray(apparent_position(motion, xp, float(t), method=method))
        meas = np.asarray(motion.position(xp, float(t)), dtype=float) if measured else None
        panels.append((float(t), seen, meas))
    if plane is None:
        return _overlay3d(panels, body, observer, frame_observer, fig, title, measured)
    if plane == "auto":
        plane = view_plane(motion, xp, times)
    return _strip2d(panels, body, plane, cols, observer, frame_observer, fig, title, measured)


def _default_title(measured):
    return "Seen (solid)" + (" and measured (dashed)" if measured else "")


def _strip2d(panels, body, plane, cols, observer, frame_observer, fig, title, measured):
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    i, j = PLANES[plane]
    arrs = [a for _, s, m in panels for a in (s, m)]
    if frame_observer or observer:
        arrs.append(np.zeros((1, 3)))
    lo3, hi3 = _bounds(arrs)
    lo, hi = np.array([lo3[i], lo3[j]]), np.array([hi3[i], hi3[j]])
    n = len(panels)
    rows, ncols, px, aspect = _layout(n, lo, hi, cols)
    xlim, ylim = equal_limits(lo, hi, aspect=aspect, pad=0.05)
    if fig is None:
        fig = make_subplots(
            rows=rows, cols=ncols, shared_xaxes="all", shared_yaxes="all",
            subplot_titles=[fmt_time(t) for t, _, _ in panels],
            horizontal_spacing=0.02, vertical_spacing=0.02,
        )
    for k, (t, seen, meas) in enumerate(panels):
        r, c = divmod(k, ncols)
        first = k == 0
        for pts, kind, col, dash, width in [(meas, "measured", COLORS["measured"], "dash", 1.6),
                                            (seen, "seen", COLORS["apparent"], "solid", 2.6)]:
            if pts is None:
                continue
            x, y, mode = projected_lines(pts, body, (i, j))
            fig.add_trace(go.Scatter(
                x=x, y=y, mode=mode, name=kind, showlegend=first, legendgroup=kind,
                meta={"t_obs": t, "kind": kind}, hoverinfo="skip",
                line={"color": col, "width": width, "dash": dash},
                marker={"color": col, "size": 6},
            ), row=r + 1, col=c + 1)
        if observer:
            fig.add_trace(go.Scatter(
                x=[0.0], y=[0.0], mode="markers", name="observer", showlegend=first,
                legendgroup="observer", meta={"t_obs": t, "kind": "observer"},
                marker={"size": 10, "color": COLORS["observer"], "symbol": "diamond"},
            ), row=r + 1, col=c + 1)
    fig.update_xaxes(range=list(xlim), showgrid=True, zeroline=False)
    fig.update_yaxes(range=list(ylim), showgrid=True, zeroline=False)
    for k in range(n):
        sx = "" if k == 0 else str(k + 1)
        fig.layout[f"yaxis{sx}"].update(scaleanchor=f"x{sx}", scaleratio=1)
        r, c = divmod(k, ncols)
        if r == rows - 1 or k + ncols >= n:
            fig.layout[f"xaxis{sx}"].update(title=axis_label("xyz"[i]))
        if c == 0:
            fig.layout[f"yaxis{sx}"].update(title=axis_label("xyz"[j]))
    # fixed pixel sizes: every panel px wide (the book column is ~760 px)
    left, right, top, bottom, gap_y = 60, 12, 92, 58, 40   # 2 x 356 px panels: 798 px
    width = left + ncols * px + (ncols - 1) * 14 + right
    text = wrap_title(title if title is not None else _default_title(measured), width - 20)
    top += 20 * text.count("<br>")
    height = top + rows * px * aspect + (rows - 1) * gap_y + bottom
    inner = height - top - bottom
    fig.update_layout(
        title={"text": text,
               "x": 0.0, "xref": "paper", "xanchor": "left", "y": 1.0 - 8 / height,
               "yanchor": "top", "font": {"size": 16}},
        width=round(width), height=round(height),
        margin={"l": left, "r": right, "t": top, "b": bottom},
        legend={"orientation": "h", "x": 0.0, "xanchor": "left",
                "y": 1.0 + 24 / inner, "yanchor": "bottom"},
        meta={"plane": plane, "panel_px": px, "aspect": aspect},
        plot_bgcolor="white",
    )
    fig.update_xaxes(gridcolor="#e5e5e5", linecolor="#444", mirror=True, ticks="outside")
    fig.update_yaxes(gridcolor="#e5e5e5", linecolor="#444", mirror=True, ticks="outside")
    _space_panels(fig, rows, ncols, n, px, aspect, left, gap_y, width - left - right, inner)
    return fig


def _space_panels(fig, rows, ncols, n, px, aspect, left, gap_y, inner_w, inner_h):
    """Exact panel domains (px wide, px * aspect high), titles just above each panel."""
    row_h = px * aspect
    for k in range(n):
        r, c = divmod(k, ncols)
        y1 = 1.0 - r * (row_h + gap_y) / inner_h
        x0 = c * (px + 14) / inner_w
        s = "" if k == 0 else str(k + 1)
        fig.layout[f"yaxis{s}"].update(domain=[max(y1 - row_h / inner_h, 0.0), min(y1, 1.0)])
        fig.layout[f"xaxis{s}"].update(domain=[max(x0, 0.0), min(x0 + px / inner_w, 1.0)])
    for k, ann in enumerate(fig.layout.annotations[:n]):
        r, c = divmod(k, ncols)
        y1 = 1.0 - r * (row_h + gap_y) / inner_h
        x0 = c * (px + 14) / inner_w
        ann.update(y=min(y1, 1.0) + 2 / inner_h, yanchor="bottom", x=x0 + px / inner_w / 2,
                   font={"size": 13})


def _overlay3d(panels, body, observer, frame_observer, fig, title, measured):
    """One 3D scene with the body at every time: colour and a label per time."""
    import plotly.graph_objects as go

    from ._common import new_figure

    fig = new_figure(fig)
    cols = time_colors(len(panels))
    for k, (t, seen, meas) in enumerate(panels):
        label = fmt_time(t)
        for tr in mesh_traces(seen, body, color=cols[k], name=f"seen, {label}"):
            tr.meta = {"t_obs": t, "kind": "seen"}
            tr.legendgroup = f"t{k}"
            fig.add_trace(tr)
        if meas is not None:
            for tr in mesh_traces(meas, body, color=COLORS["measured"], opacity=0.25,
                                  name=f"measured, {label}", showlegend=False):
                tr.meta = {"t_obs": t, "kind": "measured"}
                tr.legendgroup = f"t{k}"
                fig.add_trace(tr)
        fin = seen[np.isfinite(seen).all(axis=1)]
        if len(fin):
            top = fin[np.argmax(fin[:, 2])]
            fig.add_trace(go.Scatter3d(
                x=[top[0]], y=[top[1]], z=[top[2]], mode="text", text=[label],
                textposition="top center", textfont={"color": cols[k], "size": 13},
                showlegend=False, legendgroup=f"t{k}", hoverinfo="skip",
                meta={"t_obs": t, "kind": "label"}, name=label,
            ))
    if observer:
        fig.add_trace(go.Scatter3d(
            x=[0.0], y=[0.0], z=[0.0], mode="markers", name="observer",
            meta={"t_obs": None, "kind": "observer"},
            marker={"size": 5, "color": COLORS["observer"], "symbol": "diamond"},
        ))
    arrs = [a for _, s, m in panels for a in (s, m)]
    if frame_observer or observer:
        arrs.append(np.zeros((1, 3)))
    lo, hi = _bounds(arrs)
    c, half = 0.5 * (lo + hi), 0.55 * float(np.max(hi - lo)) + 1e-9
    span = np.maximum(hi - lo, 0.15 * float(np.max(hi - lo)) + 1e-9) * 1.1
    rng = [[float(c[k] - span[k] / 2), float(c[k] + span[k] / 2)] for k in range(3)]
    ratio = span / float(np.max(span))
    fig.update_layout(
        title={"text": title if title is not None else _default_title(measured)
               .replace("(solid)", "").replace("measured (dashed)", "measured (grey)")
               + " at every time", "x": 0.0, "xanchor": "left"},
        scene={"xaxis": {"range": rng[0], "title": axis_label("x")},
               "yaxis": {"range": rng[1], "title": axis_label("y")},
               "zaxis": {"range": rng[2], "title": axis_label("z")},
               "aspectmode": "manual",
               "aspectratio": {"x": float(ratio[0]), "y": float(ratio[1]),
                               "z": float(ratio[2])}},
        width=760, height=560, margin={"l": 0, "r": 0, "t": 40, "b": 0},
        legend={"x": 1.0, "xanchor": "right", "y": 1.0, "itemsizing": "constant"},
        meta={"plane": None, "half_width": half},
    )
    return fig
