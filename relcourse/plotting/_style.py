"""The one place for the look of every relcourse figure: sizes, fonts, palette, legends, titles.

- **Sizes.** Every panel is at least :data:`MIN_PANEL_PX` wide: 350 px in the book (whose
  content column is about :data:`BOOK_WIDTH_PX` = 760 px wide, so at most two panels side
  by side) and 600 px in ``relcourse render`` (slides). :func:`panel_grid` lays out
  ``n`` panels that way (at most :data:`MAX_COLS` columns, stacked otherwise).
- **Legends** go outside the data (:func:`legend_outside`, :func:`plotly_legend`), or the
  curves are labelled directly.
- **Axes** are shared and fixed across a strip of panels and across the frames of an
  animation; :func:`equal_limits` pads a data box to a panel's shape at equal scale.
- **Titles** are short; times are rounded (:func:`fmt_time`: ``"t_obs = 4.6 s"``).
- **Colours** that are not physical use the Okabe-Ito palette, distinguishable under the
  common forms of colour blindness. Physical colours (a Doppler-shifted wavelength) come
  from :func:`relcourse.optics.wavelength_to_srgb`, never from here; the false-colour
  Doppler map (:data:`DOPPLER_CMAP`) shows the Doppler factor D on a diverging,
  perceptually ordered map centred on D = 1, logarithmic in D.

Nothing here changes matplotlib's or plotly's global state: the helpers act on the
figures they are given.
"""

__all__ = [
    "BOOK_WIDTH_PX",
    "COLORS",
    "CYCLE",
    "DOPPLER_CMAP",
    "DPI",
    "LENGTH_UNIT",
    "MAX_COLS",
    "MIN_PANEL_PX",
    "PANEL_PX",
    "TARGETS",
    "TIME_UNIT",
    "VISIBLE_NOTE",
    "axis_label",
    "doppler_norm_limits",
    "equal_limits",
    "fit_to_content",
    "fmt_num",
    "fmt_time",
    "grid_shape",
    "legend_outside",
    "panel_grid",
    "plotly_legend",
    "style_axes",
    "time_colors",
    "wrap_title",
]

import math

import numpy as np

#: Okabe-Ito colours, by role.
COLORS = {
    "worldline": "#0072B2",   # blue
    "cone": "#56B4E9",        # sky blue
    "emission": "#E69F00",    # orange
    "ray": "#CC79A7",         # reddish purple
    "apparent": "#009E73",    # bluish green
    "measured": "#7F7F7F",    # grey (the "measured" shape, drawn dashed)
    "observer": "#D55E00",    # vermillion
    "horizon": "#000000",     # black
    "actual": "#000000",      # black (actual trajectory, as in the paper's figs. 24, 25)
    "circle": "#F0E442",      # yellow (fitted circle over a camera image)
    "silhouette": "#56B4E9",  # sky blue
    "simultaneity": "#999999",  # light grey (lines of simultaneity)
}

#: A cycle for several curves of the same kind.
CYCLE = ("#0072B2", "#E69F00", "#009E73", "#CC79A7", "#D55E00", "#56B4E9", "#F0E442", "#000000")

LENGTH_UNIT = "light-seconds"
TIME_UNIT = "s"

#: Resolution of relcourse's matplotlib figures (pixels per inch): sizes below are in pixels.
DPI = 100
#: Width of the book's content column (px): figures wider than this are scaled down.
BOOK_WIDTH_PX = 760
#: Where a figure is shown: the book / a notebook, or a slide from ``relcourse render``.
TARGETS = ("book", "cli")
#: The smallest panel width (px) allowed, per target.
MIN_PANEL_PX = {"book": 350, "cli": 600}
#: The default panel width (px), per target.
PANEL_PX = {"book": 356, "cli": 640}
#: At most this many panels side by side, per target (more are stacked in rows).
MAX_COLS = {"book": 2, "cli": 3}
#: Font size (points) per target; at :data:`DPI` 10 pt is 14 px.
_FONT_PT = {"book": 10.0, "cli": 12.0}

#: Matplotlib colour map of the false-colour Doppler view: red for D < 1 (red-shifted),
#: blue for D > 1 (blue-shifted), white at D = 1; used with a logarithmic norm in D.
DOPPLER_CMAP = "RdBu"

#: What a dark pixel of a physical-colour Doppler view means.
VISIBLE_NOTE = "dark: light outside the visible band 380-780 nm (UV or IR)"


def axis_label(name):
    """Axis title with units (c = 1): ``"x"`` -> ``"x (light-seconds)"``, ``"t"`` -> ``"t (s)"``.

    Examples
    --------
    >>> axis_label("t_obs"), axis_label("z")
    ('t_obs (s)', 'z (light-seconds)')
    """
    if name.startswith("t"):
        return f"{name} ({TIME_UNIT})"
    return f"{name} ({LENGTH_UNIT})"


def fmt_num(x, digits=3):
    """A number as a short string: ``digits`` significant digits, no exponent below 1e4.

    Examples
    --------
    >>> [fmt_num(v) for v in (4.59574, -10.0, 0.0, 1.7320508, 1234.56, 0.000123, 2e5)]
    ['4.6', '-10', '0', '1.73', '1235', '0.000123', '2e+05']
    """
    x = float(x)
    if not math.isfinite(x):
        return str(x)
    if x == 0:
        return "0"
    if 100 <= abs(x) < 1e4:
        return f"{x:.0f}"
    return f"{x:.{digits}g}"


def fmt_time(t, name="t_obs", digits=2):
    """A short time label: ``"t_obs = 4.6 s"`` (``digits`` significant digits, at least
    the integer part).

    Examples
    --------
    >>> fmt_time(4.59574), fmt_time(-10), fmt_time(1.7320508, digits=3), fmt_time(0.5, "t")
    ('t_obs = 4.6 s', 't_obs = -10 s', 't_obs = 1.73 s', 't = 0.5 s')
    """
    t = float(t)
    if t != 0 and abs(t) >= 10 ** digits:
        digits = math.floor(math.log10(abs(t))) + 1
    return f"{name} = {fmt_num(t, digits)} {TIME_UNIT}"


def wrap_title(text, width_px, font_px=16, sep="<br>"):
    """Break a title into lines that fit ``width_px`` (about 0.55 em per character).

    Examples
    --------
    >>> wrap_title("fig. 5: a sphere at half the speed of light", 220)
    'fig. 5: a sphere at half<br>the speed of light'
    """
    per_line = max(int(width_px / (0.55 * font_px)), 12)
    lines, cur = [], ""
    for word in str(text).split(" "):
        if cur and len(cur) + 1 + len(word) > per_line:
            lines.append(cur)
            cur = word
        else:
            cur = f"{cur} {word}" if cur else word
    lines.append(cur)
    return sep.join(lines)


def grid_shape(n, cols=None, target="book"):
    """``(rows, cols)`` for ``n`` panels: at most :data:`MAX_COLS` side by side.

    Examples
    --------
    >>> grid_shape(1), grid_shape(5), grid_shape(5, cols=1), grid_shape(5, target="cli")
    ((1, 1), (3, 2), (5, 1), (2, 3))
    """
    n = int(n)
    if n < 1:
        raise ValueError(f"n: need at least one panel; got {n}")
    top = MAX_COLS[_target(target)]
    if cols is None:
        cols = min(n, top)
    cols = int(cols)
    if cols < 1:
        raise ValueError(f"cols: must be >= 1; got {cols}")
    cols = min(cols, n, top)
    return -(-n // cols), cols


def _target(target):
    if target not in TARGETS:
        raise ValueError(f"target: must be one of {TARGETS}; got {target!r}")
    return target


def panel_grid(n, *, cols=None, aspect=1.0, target="book", panel_px=None, right_px=0,
               title_px=0, projection=None, dpi=DPI, sharex=False, sharey=False):
    """A plain matplotlib ``Figure`` with ``n`` panels of at least the minimum size.

    The figure is not registered with pyplot (nothing is shown twice in a notebook, no
    backend is chosen). Panels are ``panel_px`` wide (default :data:`PANEL_PX`) and
    ``aspect * panel_px`` high, at most :data:`MAX_COLS` side by side.

    Parameters
    ----------
    n : int
        Number of panels.
    cols : int, optional
        Panels per row (capped at :data:`MAX_COLS`).
    aspect : float
        Panel height / width.
    target : {"book", "cli"}
    panel_px : int, optional
        Panel width in pixels (at least :data:`MIN_PANEL_PX`).
    right_px, title_px : int
        Room for a legend at the right and a title on top (pixels).
    projection : str, optional
        Passed to ``add_subplot`` (e.g. ``"3d"``).
    dpi : float
    sharex, sharey : bool
        Share the x / y axis of every panel (fixed, common limits).

    Returns
    -------
    (matplotlib.figure.Figure, list of Axes)
        Exactly ``n`` axes, row by row.

    Examples
    --------
    >>> from relcourse.plotting import panel_grid
    >>> fig, axes = panel_grid(5)
    >>> len(axes), [round(v) for v in fig.get_size_inches() * fig.dpi]   # 3 rows of 2
    (5, [886, 1453])
    """
    from matplotlib.figure import Figure

    target = _target(target)
    rows, cols = grid_shape(n, cols, target)
    w = float(panel_px if panel_px is not None else PANEL_PX[target])
    if w < MIN_PANEL_PX[target]:
        raise ValueError(f"panel_px: must be >= {MIN_PANEL_PX[target]} px for {target!r}; "
                         f"got {panel_px}")
    h = w * float(aspect)
    scale = _FONT_PT[target] / 10.0 * dpi / DPI       # margins follow the font size in px
    gap_x = (14 if sharey else 80) * scale
    width = 78 * scale + cols * w + (cols - 1) * gap_x + 16 * scale + right_px
    # per row: room for tick labels / axis titles and a one-line legend below the panel
    height = (title_px + 40 * scale) + rows * (h + 45 * scale) \
        + (rows - 1) * (40 if sharex else 75) * scale + 60 * scale
    fig = Figure(figsize=(width / dpi, height / dpi), dpi=dpi, layout="constrained")
    fig.get_layout_engine().set(w_pad=4 / dpi, h_pad=4 / dpi, wspace=0.0, hspace=0.0)
    kw = {} if projection is None else {"projection": projection}
    axes = []
    for k in range(n):
        share = {}
        if axes and sharex:
            share["sharex"] = axes[0]
        if axes and sharey:
            share["sharey"] = axes[0]
        ax = fig.add_subplot(rows, cols, k + 1, **kw, **share)
        if projection is None:
            ax.set_box_aspect(aspect)
        r, c = divmod(k, cols)
        if sharey and c > 0:
            ax.tick_params(labelleft=False)
        if sharex and r < rows - 1 and k + cols < n:
            ax.tick_params(labelbottom=False)
        axes.append(ax)
    return fig, axes


def style_axes(ax, target="book"):
    """Font sizes of one matplotlib axes (tick labels, axis titles, title) for ``target``."""
    pt = _FONT_PT[_target(target)]
    ax.tick_params(labelsize=pt)
    ax.xaxis.label.set_fontsize(pt)
    ax.yaxis.label.set_fontsize(pt)
    ax.title.set_fontsize(pt * 1.1)
    return ax


def legend_outside(ax, where="right", ncols=1, **kw):
    """A legend outside the axes' data area: at the right (top-aligned) or below.

    The figure's constrained layout makes room for it. Called again on the same axes
    (curves added by a later call) it replaces the legend. Returns the Legend (or None
    when nothing is labelled).
    """
    handles, labels = ax.get_legend_handles_labels()
    old = ax.get_legend()
    if old is not None:
        old.remove()
    if not handles:
        return None
    opts = {"fontsize": "small", "frameon": False}
    if where == "right":
        opts.update(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    elif where == "below":
        # below the x axis title (an offset in axes units, grown for tall tick labels)
        opts.update(loc="upper center", bbox_to_anchor=(0.5, -0.16), borderaxespad=0.0,
                    ncols=max(ncols, 2))
    else:
        raise ValueError(f"where: must be 'right' or 'below'; got {where!r}")
    opts.update(kw)
    if where == "right" and ncols > 1:
        opts["ncols"] = ncols
    return ax.legend(handles, labels, **opts)


def fit_to_content(fig, pad_px=8, max_px=None):
    """Grow a matplotlib figure (that relcourse created) until nothing is cut off at its
    edges, e.g. a legend outside the axes; returns the figure.

    Draws the figure off-screen (Agg) up to three times.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(fig)
    for _ in range(3):
        canvas.draw()
        bb = fig.get_tightbbox(canvas.get_renderer())
        w, h = fig.get_size_inches()
        need_w = max(w, bb.x1 + pad_px / fig.dpi) + max(0.0, -bb.x0)
        need_h = max(h, bb.y1 + pad_px / fig.dpi) + max(0.0, -bb.y0)
        if max_px is not None:
            need_w = min(need_w, max_px / fig.dpi)
        if need_w <= w + 1e-3 and need_h <= h + 1e-3:
            break
        # whole pixels, so that the saved image is exactly the figure's size
        fig.set_size_inches(math.ceil(need_w * fig.dpi - 1e-6) / fig.dpi,
                            math.ceil(need_h * fig.dpi - 1e-6) / fig.dpi)
    return fig


def plotly_legend(where="right"):
    """A plotly ``layout.legend`` outside the plotting area (right or below)."""
    if where == "right":
        return {"x": 1.02, "xanchor": "left", "y": 1.0, "yanchor": "top",
                "itemsizing": "constant"}
    if where == "below":
        return {"orientation": "h", "x": 0.0, "xanchor": "left", "y": -0.02,
                "yanchor": "top", "itemsizing": "constant"}
    raise ValueError(f"where: must be 'right' or 'below'; got {where!r}")


def equal_limits(lo, hi, aspect=1.0, pad=0.06, min_span=1e-9):
    """Limits ``(xlim, ylim)`` that show the box ``lo``-``hi`` at equal scale in a panel of
    height/width ``aspect``: the shorter side grows symmetrically, both are padded.

    Examples
    --------
    >>> xlim, ylim = equal_limits((0, 0), (10, 2), aspect=0.5)
    >>> [round(v, 6) for v in xlim + ylim]      # 11.2 wide, 5.6 high around (5, 1)
    [-0.6, 10.6, -1.8, 3.8]
    """
    lo = np.asarray(lo, dtype=float)
    hi = np.asarray(hi, dtype=float)
    c = 0.5 * (lo + hi)
    wx = max(hi[0] - lo[0], min_span) * (1 + 2 * pad)
    wy = max(hi[1] - lo[1], min_span) * (1 + 2 * pad)
    aspect = float(aspect)
    if wy / wx > aspect:
        wx = wy / aspect
    else:
        wy = wx * aspect
    return ((float(c[0] - wx / 2), float(c[0] + wx / 2)),
            (float(c[1] - wy / 2), float(c[1] + wy / 2)))


def time_colors(n):
    """``n`` colours for the same body at ``n`` times, from the Okabe-Ito cycle (early to late
    in the order blue, orange, green, ...), repeating after eight."""
    return [CYCLE[k % len(CYCLE)] for k in range(int(n))]


def doppler_norm_limits(doppler, floor=1.25):
    """Symmetric limits ``(1/k, k)`` of a logarithmic Doppler colour scale centred on D = 1.

    ``k`` is the largest of ``D_max``, ``1/D_min`` and ``floor`` over the finite values, so
    D = 1 sits in the middle of the colour bar and equal ratios of blue- and red-shift get
    equal colour steps.

    Examples
    --------
    >>> doppler_norm_limits([0.5, 1.2, 2.0])
    (0.5, 2.0)
    >>> doppler_norm_limits([1.0])
    (0.8, 1.25)
    """
    d = np.asarray(doppler, dtype=float)
    d = d[np.isfinite(d) & (d > 0)]
    k = float(floor)
    if d.size:
        k = max(k, float(d.max()), 1.0 / float(d.min()))
    return 1.0 / k, k
