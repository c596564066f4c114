r"""Doppler maps: a body coloured by the colour of the light the observer receives from it.

Every vertex of the apparent mesh (:func:`relcourse.apparent`) carries its Doppler factor
:math:`D`; the received wavelength is :math:`\lambda_r = \lambda_s/D`
(:func:`relcourse.received_wavelength`) and its display colour
:func:`relcourse.wavelength_to_srgb`, black outside the visible range (the paper's
doppler figs. 2, 4 and "doplol"). Optionally the brightness follows the searchlight
factor :func:`relcourse.searchlight` (:math:`D^3`), normalised to the brightest vertex.
"""

__all__ = ["doppler_colors", "doppler_map"]

from dataclasses import dataclass

import numpy as np

from ..errors import check_finite
from ._colour import rgb_strings, wavelength_colorscale
from ._common import as_body, mesh_traces, new_figure
from ._style import COLORS, VISIBLE_NOTE, axis_label, fmt_num, fmt_time, wrap_title

#: Range of the wavelength colour bar (nm): the visible band and some UV / IR (black).
COLORBAR_NM = (300.0, 860.0)


@dataclass(frozen=True)
class DopplerColors:
    """Per-vertex colour data of a Doppler map (NaN / black where not visible).

    Attributes
    ----------
    wavelength : numpy.ndarray, shape (N,)
        Received wavelength (nm).
    rgb : numpy.ndarray, shape (N, 3)
        Display colour (sRGB in [0, 1]), brightness-scaled when ``searchlight`` was on.
    brightness : numpy.ndarray, shape (N,)
        Searchlight factor normalised to the brightest visible vertex (1 if off).
    """

    wavelength: np.ndarray
    rgb: np.ndarray
    brightness: np.ndarray


def doppler_colors(doppler, lambda_source=580.0, searchlight=False, kind="specific"):
    r"""Colours of vertices with Doppler factors ``doppler`` emitting ``lambda_source`` nm.

    .. math:: \lambda_r = \lambda_s / D, \qquad
              \mathrm{rgb} = \mathrm{sRGB}(\lambda_r)\cdot \mathrm{enc}(b),\quad
              b = \frac{S(D)}{\max S(D)}

    with :math:`S` = :func:`relcourse.searchlight` (when ``searchlight``; else b = 1) and
    enc the sRGB encoding :func:`relcourse.optics.srgb_encode` (the brightness is scaled
    in linear light for the pure channels, an approximation for mixed ones).

    Parameters
    ----------
    doppler : array_like, shape (N,)
        Doppler factors (NaN for points not yet visible).
    lambda_source : float
        Rest-frame wavelength (nm).
    searchlight : bool
    kind : {"specific", "bolometric"}
        Passed to :func:`relcourse.searchlight`.

    Returns
    -------
    DopplerColors

    Notes
    -----
    The paper's eqs. (doppler8)-(doppler10) (errata 31-32, 35).

    Examples
    --------
    >>> import numpy as np, relcourse as rc
    >>> from relcourse.plotting import doppler_colors
    >>> c = doppler_colors([1.0, 2.0], lambda_source=580.0)   # 580 nm and 290 nm
    >>> c.wavelength
    array([580., 290.])
    >>> bool(np.allclose(c.rgb, rc.wavelength_to_srgb([580.0, 290.0])))  # 290 nm: black
    True
    """
    from .. import optics

    d = np.asarray(doppler, dtype=float)
    lam = np.asarray(optics.received_wavelength(lambda_source, d), dtype=float)
    rgb = np.asarray(optics.wavelength_to_srgb(lam), dtype=float)
    bright = np.ones(d.shape)
    if searchlight:
        s = np.asarray(optics.searchlight(d, kind=kind), dtype=float)
        fin = s[np.isfinite(s)]
        top = float(fin.max()) if fin.size else 1.0
        bright = s / top
        rgb = rgb * np.asarray(optics.srgb_encode(np.clip(bright, 0.0, 1.0)))[..., None]
    return DopplerColors(wavelength=lam, rgb=rgb, brightness=bright)


def _colorbar_trace(lo, hi, received=None):
    """An invisible trace that carries the wavelength colour bar (nm); ``received`` (nm,
    lo-hi) is the range the body's light arrives in, written under the bar's title."""
    import plotly.graph_objects as go

    title = "received<br>wavelength (nm)"
    if received is not None:
        title += f"<br><i>this body: {fmt_num(received[0])}-{fmt_num(received[1])}</i>"
    return go.Scatter3d(
        x=[None], y=[None], z=[None], mode="markers", name="wavelength scale",
        showlegend=False, hoverinfo="skip",
        marker={
            "color": [lo], "cmin": lo, "cmax": hi, "size": 0.1,
            "colorscale": wavelength_colorscale(lo, hi),
            "colorbar": {"title": {"text": title},
                         "tickvals": [300, 380, 450, 500, 550, 600, 650, 700, 780, 850],
                         "len": 0.8},
            "showscale": True,
        },
    )


def _doppler_colorbar_trace(lim):
    """An invisible trace that carries the false-colour bar of D (log scale)."""
    import plotly.graph_objects as go

    from ._colour import doppler_plotly_colorscale, doppler_ticks

    lo, hi = lim
    ticks = doppler_ticks(lo, hi)
    return go.Scatter3d(
        x=[None], y=[None], z=[None], mode="markers", name="Doppler factor scale",
        showlegend=False, hoverinfo="skip",
        marker={
            "color": [0.0], "cmin": float(np.log10(lo)), "cmax": float(np.log10(hi)),
            "size": 0.1, "colorscale": doppler_plotly_colorscale(), "showscale": True,
            "colorbar": {"title": {"text": "Doppler factor D<br>(false colour, log)"},
                         "tickvals": np.log10(ticks).tolist(),
                         "ticktext": [fmt_num(t) for t in ticks], "len": 0.8},
        },
    )


def doppler_map(mesh, motion, t_obs, *, lambda_source=580.0, searchlight=False,
                kind="specific", colorbar=True, observer=True, method="auto", fig=None,
                title=None, colour="physical"):
    r"""Plotly 3D apparent mesh coloured by the received wavelength of each vertex.

    Parameters
    ----------
    mesh : relcourse.shapes.Mesh
        The body (rest frame).
    motion : relcourse.Motion
    t_obs : float
        Observation time (s).
    lambda_source : float
        Wavelength every point emits in its rest frame (nm); the paper uses 580 nm.
    searchlight : bool
        Scale the brightness by the searchlight factor (:func:`relcourse.searchlight`),
        normalised to the brightest vertex.
    kind : {"specific", "bolometric"}
        Which searchlight exponent (:math:`D^3` or :math:`D^4`).
    colorbar : bool
        Show the colour bar: wavelength (nm) with the spectral colours and the body's
        received range (``colour="physical"``), or D (``colour="false"``).
    observer : bool
        Mark the observer at the origin.
    method : {"auto", "exact", "solve"}
    fig : plotly.graph_objects.Figure, optional
    title : str, optional
    colour : {"physical", "false"}
        ``"physical"``: each vertex in the colour of its received wavelength, black where
        the light has left the visible band (a legend entry says so when it happens);
        ``"false"``: the Doppler factor D on a diverging colour map, logarithmic in D and
        centred on D = 1 (blue: D > 1), readable at any shift.

    Returns
    -------
    plotly.graph_objects.Figure
        The body trace is named ``"seen (Doppler colour)"`` (or ``"seen (false colour:
        D)"``); its ``vertexcolor`` (faces),
        ``line.color`` (edges) or ``marker.color`` (points) hold ``"#rrggbb"`` colours of
        the visible vertices, and its ``customdata`` their received wavelengths (nm).

    Notes
    -----
    The paper's doppler figs. 2 and 4 (a sphere at several times and speeds, "the black
    areas represent wavelengths invisible to the human eye") and "doplol" (an oblique
    velocity), with the corrected Doppler factor of errata 31-32.

    Examples
    --------
    >>> import relcourse as rc, relcourse.plotting as rcp
    >>> from relcourse import shapes
    >>> fig = rcp.doppler_map(shapes.sphere(n_theta=8, n_phi=16), rc.Inertial([0, 0, 0]),
    ...                       0.0, lambda_source=580.0)
    >>> from relcourse.plotting._colour import rgb_strings
    >>> set(fig.data[0].vertexcolor) == set(rgb_strings(rc.wavelength_to_srgb([580.0])))
    True
    """
    import plotly.graph_objects as go

    from ..optics import VISIBLE_NM
    from ..shapes import Mesh, apparent
    from ._colour import doppler_false_rgb

    if colour not in ("physical", "false"):
        raise ValueError(f"colour: must be 'physical' or 'false'; got {colour!r}")
    t = float(check_finite("t_obs", t_obs))
    xp, body = as_body(mesh, "mesh")
    if body is None:
        body = Mesh(xp)
    am = apparent(body, motion, t, method=method)
    cols = doppler_colors(am.doppler, lambda_source, searchlight=searchlight, kind=kind)
    ok = np.asarray(am.visible, dtype=bool)
    lam_vis = cols.wavelength[ok & np.isfinite(cols.wavelength)]
    received = (float(lam_vis.min()), float(lam_vis.max())) if lam_vis.size else None
    dark = bool(received and (received[0] < VISIBLE_NM[0] or received[1] > VISIBLE_NM[1]))
    if colour == "false":
        rgb, lim = doppler_false_rgb(am.doppler)
        if searchlight:
            from .. import optics

            rgb = rgb * np.asarray(optics.srgb_encode(np.clip(cols.brightness, 0, 1)))[:, None]
        strings = rgb_strings(rgb)
        name = "seen (false colour: D)"
    else:
        strings = rgb_strings(cols.rgb)
        name = "seen (Doppler colour)"
    fig = new_figure(fig)
    pts = np.asarray(am.vertices, dtype=float)
    if body.n_faces:
        tr = mesh_traces(pts, body, color=None, name=name, vertexcolor=strings)[0]
        tr.update(customdata=cols.wavelength[ok],
                  hovertemplate="λ = %{customdata:.0f} nm<extra></extra>",
                  lighting={"ambient": 0.9, "diffuse": 0.2, "specular": 0.0})
    elif body.n_edges:
        e = body.edges
        keep = ok[e].all(axis=1)
        e = e[keep]
        seg = np.full((len(e), 3, 3), np.nan)
        seg[:, 0], seg[:, 1] = pts[e[:, 0]], pts[e[:, 1]]
        cseg = np.stack([strings[e[:, 0]], strings[e[:, 1]], strings[e[:, 1]]], 1).ravel()
        lseg = np.stack([cols.wavelength[e[:, 0]], cols.wavelength[e[:, 1]],
                         np.full(len(e), np.nan)], 1).ravel()
        seg = seg.reshape(-1, 3)
        tr = go.Scatter3d(x=seg[:, 0], y=seg[:, 1], z=seg[:, 2], mode="lines", name=name,
                          line={"color": cseg, "width": 6}, customdata=lseg)
    else:
        tr = go.Scatter3d(x=pts[ok, 0], y=pts[ok, 1], z=pts[ok, 2], mode="markers", name=name,
                          marker={"color": strings[ok], "size": 5},
                          customdata=cols.wavelength[ok])
    tr.meta = {"t_obs": t, "lambda_source": float(lambda_source), "searchlight": searchlight,
               "colour": colour, "received_nm": received}
    fig.add_trace(tr)
    if colorbar:
        fig.add_trace(_colorbar_trace(*COLORBAR_NM, received) if colour == "physical"
                      else _doppler_colorbar_trace(lim))
    if colour == "physical" and dark:
        # say what a black patch means, in the legend
        fig.add_trace(go.Scatter3d(x=[None], y=[None], z=[None], mode="markers",
                                   name="black: " + VISIBLE_NOTE.split(": ", 1)[1],
                                   marker={"color": "black", "size": 8, "symbol": "square"},
                                   hoverinfo="skip"))
    if observer:
        fig.add_trace(go.Scatter3d(
            x=[0.0], y=[0.0], z=[0.0], mode="markers", name="observer",
            marker={"size": 5, "color": COLORS["observer"], "symbol": "diamond"},
        ))
    if title is None:
        what = ("Doppler factor D (false colour)" if colour == "false" else
                f"Received colour of {fmt_num(lambda_source)} nm light")
        title = (f"{what}, {fmt_time(t)}"
                 + (" (brightness: searchlight factor)" if searchlight else ""))
    fig.update_layout(
        title={"text": wrap_title(title, 700), "x": 0.02, "xanchor": "left"},
        paper_bgcolor="white", width=760, height=560,
        legend={"orientation": "h", "x": 0.0, "xanchor": "left", "y": 0.0,
                "yanchor": "top"},
        scene={"xaxis_title": axis_label("x"), "yaxis_title": axis_label("y"),
               "zaxis_title": axis_label("z"), "aspectmode": "data",
               "bgcolor": "#d9d9d9", "domain": {"x": [0.0, 0.85], "y": [0.08, 1.0]}},
        margin={"l": 0, "r": 0, "t": 50, "b": 40},
    )
    return fig
