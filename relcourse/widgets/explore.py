"""Explorers: labelled ipywidgets controls driving ONE plotly ``FigureWidget``.

Every explorer is a :class:`Explorer` (an ``ipywidgets.VBox``): controls, a status line
and a ``FigureWidget`` that is created once and then updated in place with
``batch_update`` whenever a control moves. The numbers come from the pure functions of
:mod:`relcourse.widgets.updates`. Controls carry units and ranges that exclude invalid
input (|beta| < 1; a Born-rigid body shorter than its rigid limit).

The figure is built whole (every trace it will ever update) before its widget exists, and
the widget reaches the browser whole and keeps hearing the kernel on a busy machine
(:mod:`relcourse.widgets._figure`).

In the static book (``RELCOURSE_BOOK=1``) each ``explore_*`` returns a
:class:`~relcourse.widgets.StaticView` of its default state instead.
"""

__all__ = [
    "Explorer",
    "explore_born_rigid",
    "explore_camera",
    "explore_doppler",
    "explore_lightcone",
    "explore_shape",
]

import html

import ipywidgets as W
import numpy as np
import plotly.graph_objects as go
from ipywidgets.widgets.widget_bool import CheckboxStyle
from ipywidgets.widgets.widget_description import DescriptionStyle

from ..plotting._style import COLORS, axis_label
from ..plotting.renderers import book_mode
from . import updates as U
from ._figure import explorer_figure
from ._static import LIVE_KERNEL_NOTE, StaticView

_STYLE = {"description_width": "11em"}


def _wide():
    return W.Layout(width="30em")     # one Layout per control (display is toggled per control)


_TIPS = {
    "direction (deg)": "direction of motion in the x-y plane, degrees from +x",
    "elevation (deg)": "direction of motion above the x-y plane, degrees",
    "offset x (light-s)": "the body's reference point at lab time t = 0",
    "offset y (light-s)": "the body's reference point at lab time t = 0",
    "offset z (light-s)": "the body's reference point at lab time t = 0",
    "distance (light-s)": "the body's reference point is at (0, distance, 0) at lab time 0",
    "α (1/s)": "proper acceleration of the reference point (c = 1)",
    "v0 (c)": "velocity of the reference point along x at lab time t = 0",
    "length (light-s)": "proper length of the rod; at most 2/α (rigid limit)",
    "speed |β| (c)": "speed in units of c; always below 1",
    "t_obs (s)": "the observer's clock: when the light arrives at the origin",
}


class _Controls:
    """Makes one explorer's controls; they share one style model per kind of control.

    Every widget model is a message to the browser and a model and a view to build there:
    the sliders of an explorer share one ``SliderStyle``, its menus one ``DescriptionStyle``
    and its toggles one ``CheckboxStyle`` and one ``Layout``. Sliders and menus keep a
    ``Layout`` each (their ``display`` is toggled one by one).
    """

    def __init__(self):
        self._shared = {}

    def _one(self, kind, make):
        if kind not in self._shared:           # made on first use: none left unused
            self._shared[kind] = make()
        return self._shared[kind]

    def slider(self, desc, value, lo, hi, step, fmt=".2f", continuous=True):
        return W.FloatSlider(value=value, min=lo, max=hi, step=step, description=desc,
                             readout_format=fmt, continuous_update=continuous,
                             style=self._one("slider", lambda: W.SliderStyle(**_STYLE)),
                             layout=_wide(), tooltip=_TIPS.get(desc, desc))

    def check(self, desc, value):
        return W.Checkbox(value=bool(value), description=desc, indent=False,
                          style=self._one("check", CheckboxStyle),
                          layout=self._one("check layout", lambda: W.Layout(width="auto")))

    def dropdown(self, desc, options, value):
        return W.Dropdown(options=list(options), value=value, description=desc,
                          style=self._one("menu", lambda: DescriptionStyle(**_STYLE)),
                          layout=_wide())


class Explorer(W.VBox):
    """Controls + status line + one plotly ``FigureWidget``, updated in place.

    Attributes
    ----------
    figure : plotly.graph_objects.FigureWidget
        Created once; every control change updates it with ``batch_update``.
    controls : dict of str -> ipywidgets.Widget
        By parameter name (the keys of the matching ``*_DEFAULTS``).
    status : ipywidgets.HTML
        One line: what is visible, or why an input was refused.
    data : dict
        The last result of the update function.
    n_updates : int
        How many control changes have updated the figure.

    Notes
    -----
    In the page the explorer carries the CSS classes ``relcourse-explorer`` and
    ``relcourse-explorer-<kind>`` (shape, lightcone, doppler, camera, born-rigid).

    Examples
    --------
    >>> from relcourse import widgets
    >>> ex = widgets.explore_born_rigid()
    >>> sorted(ex.controls)[:3], ex.params()["t_obs"]
    (['alpha', 'horizon', 'length'], 1.0)
    """

    def __init__(self, title, controls, figure, update, apply, fixed=None, on_change=None):
        self.figure = figure
        self.controls = dict(controls)
        self.status = W.HTML(value="")
        self._update = update
        self._apply = apply
        self._fixed = dict(fixed or {})
        self._on_change = on_change
        self.data = None
        self.n_updates = 0
        boxes = [w for w in self.controls.values()]
        sliders = [w for w in boxes if not isinstance(w, W.Checkbox)]
        checks = [w for w in boxes if isinstance(w, W.Checkbox)]
        half = (len(sliders) + 1) // 2
        grid = W.HBox([W.VBox(sliders[:half]), W.VBox(sliders[half:])])
        head = W.HTML(value=f"<b>{html.escape(title)}</b>")
        super().__init__([head, grid, W.HBox(checks), self.status, figure])
        for w in self.controls.values():
            w.observe(self._changed, names="value")

    def params(self):
        """The current control values (plus fixed parameters) as a dict."""
        p = dict(self._fixed)
        p.update({k: w.value for k, w in self.controls.items()})
        return p

    def _changed(self, change):
        old, new = change["old"], change["new"]
        if (isinstance(new, float) and isinstance(old, float) and new != old
                and abs(new - old) <= 1e-9 * max(1.0, abs(old))):
            # The browser's slider puts its value on its step grid in floating point
            # (1.0 -> 1.0000000000000002 with min 0.1, step 0.05) and sends it back when it
            # is first drawn: the same state, no need to recompute and resend the figure.
            return
        if self._on_change is not None:
            self._on_change(self, change)
        self.refresh()

    def refresh(self):
        """Recompute with the current values and update the figure in place."""
        try:
            data = self._update(self.params())
        except ValueError as err:   # RelativityError included: show it, keep the figure
            self.status.value = (f'<span style="color:{COLORS["observer"]}">'
                                 f"{html.escape(str(err))}</span>")
            return None
        with self.figure.batch_update():
            self._apply(self.figure, data)
        self.data = data
        self.n_updates += 1
        self.status.value = html.escape(data.get("status", "") or "")
        return data


def _finish(kind, title, controls, base_fig, update, apply, fixed=None, on_change=None):
    """An :class:`Explorer`, or in the static book a :class:`StaticView` of ``base_fig``."""
    if book_mode():
        # No kernel will ever drive these controls: close them so that no widget state
        # (and no widget-manager script) ends up in the static page.
        for widget in controls.values():
            for part in (getattr(widget, "layout", None), getattr(widget, "style", None)):
                if part is not None:
                    part.close()
            widget.close()
        return StaticView(base_fig, LIVE_KERNEL_NOTE)
    # The figure is complete here (every trace the explorer updates), and the widget sends
    # it whole in its first message: the browser never draws an empty figure to fill later.
    fw = explorer_figure(base_fig)
    ex = Explorer(title, controls, fw, update, apply, fixed=fixed, on_change=on_change)
    ex.add_class("relcourse-explorer")
    ex.add_class(f"relcourse-explorer-{kind}")
    return ex


def _sync_traces(fw, fig):
    """Copy every trace of ``fig`` onto the same-position trace of ``fw`` (same types)."""
    for old, new in zip(fw.data, fig.data, strict=True):
        d = new.to_plotly_json()
        d.pop("type", None)
        d.pop("uid", None)
        old.update(d, overwrite=True)
    fw.layout.title.text = fig.layout.title.text


# --------------------------------------------------------------------------- shape
def _set_geometry(mesh_tr, line_tr, geo, show, colors=None, base_color=None):
    """Put one geometry dict on a (Mesh3d, Scatter3d) pair; hide the unused one."""
    v = geo["vertices"]
    if geo["kind"] == "mesh":
        f = geo["faces"]
        mesh_tr.x, mesh_tr.y, mesh_tr.z = v[:, 0], v[:, 1], v[:, 2]
        mesh_tr.i, mesh_tr.j, mesh_tr.k = f[:, 0], f[:, 1], f[:, 2]
        if colors is not None:
            mesh_tr.vertexcolor = colors
        elif mesh_tr.vertexcolor is not None:
            mesh_tr.vertexcolor = None
            mesh_tr.color = base_color
        mesh_tr.visible = bool(show)
        line_tr.visible = False
    else:
        line_tr.x, line_tr.y, line_tr.z = v[:, 0], v[:, 1], v[:, 2]
        line_tr.mode = "lines" if geo["kind"] == "lines" else "markers"
        line_tr.visible = bool(show)
        mesh_tr.visible = False


def _shape_figure(data):
    fig = go.Figure()
    for kind, col, op in [("seen", COLORS["apparent"], 1.0),
                          ("measured", COLORS["measured"], 0.2)]:
        fig.add_trace(go.Mesh3d(x=[], y=[], z=[], i=[], j=[], k=[], color=col, opacity=op,
                                name=kind, showlegend=True, flatshading=False,
                                lighting={"ambient": 0.6, "diffuse": 0.6, "specular": 0.1}))
        fig.add_trace(go.Scatter3d(x=[], y=[], z=[], mode="lines", name=kind + " ", opacity=op,
                                   line={"color": col, "width": 5},
                                   marker={"color": col, "size": 5}))
    fig.add_trace(go.Scatter3d(x=[0.0], y=[0.0], z=[0.0], mode="markers", name="observer",
                               marker={"size": 6, "color": COLORS["observer"],
                                       "symbol": "diamond"}))
    fig.update_layout(
        height=560, margin={"l": 0, "r": 0, "t": 40, "b": 0}, uirevision="keep",
        scene={"xaxis_title": axis_label("x"), "yaxis_title": axis_label("y"),
               "zaxis_title": axis_label("z"), "aspectmode": "data"},
        legend={"orientation": "h", "y": 0.0},
    )
    _apply_shape(fig, data)
    return fig


def _apply_shape(fig, data):
    t = fig.data
    p = data.get("params", {})
    _set_geometry(t[0], t[1], data["seen"], p.get("seen", True), data["colors"],
                  COLORS["apparent"])
    _set_geometry(t[2], t[3], data["measured"], p.get("measured", True), None,
                  COLORS["measured"])
    fig.layout.title.text = data["title"]


def _shape_update(mesh):
    def update(params):
        d = U.update_shape(params, mesh=mesh)
        d["params"] = params
        return d
    return update


def _params_from_scene(scene):
    """Slider values that reproduce a scene's motion and first observation time."""
    from ..born_rigid import BornRigid
    from ..motion import Inertial

    m = scene.motion
    p = {}
    if isinstance(m, Inertial):
        b = float(np.linalg.norm(m.beta))
        p.update(motion="inertial", speed=b,
                 azimuth=float(np.degrees(np.arctan2(m.beta[1], m.beta[0]))) if b else 0.0,
                 elevation=float(np.degrees(np.arcsin(m.beta[2] / b))) if b else 0.0,
                 offset_x=float(m.a[0]), offset_y=float(m.a[1]), offset_z=float(m.a[2]))
    elif isinstance(m, BornRigid):
        p.update(motion="born rigid", alpha=m.alpha, v0=m.v0, offset_x=float(m.x0[0]),
                 offset_y=float(m.x0[1]), offset_z=float(m.x0[2]))
    else:
        raise ValueError(
            f"scene_or_mesh: explore_shape drives Inertial and BornRigid motions; scene "
            f"{scene.name!r} has a {type(m).__name__}"
        )
    if scene.t_obs:
        p["t_obs"] = float(scene.t_obs[0])
    return p


def _rear_extent(mesh):
    return max(0.0, -float(np.min(mesh.vertices[:, 0])))


def explore_shape(scene_or_mesh=None, **params):
    r"""Explore the apparent (seen) vs the measured shape of a moving body.

    Parameters
    ----------
    scene_or_mesh : None, str, relcourse.scenes.Scene or relcourse.shapes.Mesh
        None: a sphere. A string: a scene name (``relcourse.scenes.names()``) or a shape
        of :data:`relcourse.widgets.SHAPES`. A Scene: its body, motion and first
        ``t_obs``. A Mesh: a custom body.
    **params
        Initial values (keys of :data:`relcourse.widgets.SHAPE_DEFAULTS`).

    Returns
    -------
    Explorer
        Controls: shape, size (light-s), motion (inertial / born rigid), speed |β| (c),
        direction and elevation (deg), offsets at t = 0 (light-s), α (1/s), v0 (c),
        t_obs (s); toggles "seen (light delay)", "measured (same lab time)",
        "Doppler colour". In the static book, a :class:`~relcourse.widgets.StaticView`.

    Notes
    -----
    Seen positions: the paper's eq. (10) and section 3 via :func:`relcourse.apparent`;
    the ``α`` slider's maximum keeps the body inside the rigid limit
    :math:`1 + \alpha l > 0` (eq. 48).

    Examples
    --------
    >>> from relcourse import widgets
    >>> ex = widgets.explore_shape("cube", speed=0.8)
    >>> fw = ex.figure
    >>> ex.controls["t_obs"].value = 1.0            # the same FigureWidget, updated in place
    >>> ex.figure is fw, ex.n_updates, ex.figure.layout.title.text
    (True, 1, 'cube seen at t_obs = 1 s (|β| = 0.8)')
    """
    mesh = None
    init = {}
    if isinstance(scene_or_mesh, str):
        if scene_or_mesh in U.SHAPES:
            init["shape"] = scene_or_mesh
        else:
            from .. import scenes

            scene_or_mesh = scenes.get(scene_or_mesh)
    if hasattr(scene_or_mesh, "motion") and hasattr(scene_or_mesh, "mesh"):
        init.update(_params_from_scene(scene_or_mesh))
        mesh = scene_or_mesh.mesh()
    elif scene_or_mesh is not None and not isinstance(scene_or_mesh, str):
        from ..shapes import Mesh

        if not isinstance(scene_or_mesh, Mesh):
            raise ValueError(
                "scene_or_mesh: must be None, a scene or shape name, a Scene or a Mesh; "
                f"got {type(scene_or_mesh).__name__}"
            )
        mesh = scene_or_mesh
    init.update(params)
    p = U.merge_params(U.SHAPE_DEFAULTS, init)
    if mesh is not None:
        p["shape"] = "custom"
    update = _shape_update(mesh)
    data = update(p)
    base = _shape_figure(data)
    shape_opts = U.SHAPES if mesh is None else ("custom",)
    body0 = data["mesh"]
    ui = _Controls()
    c = {
        "shape": ui.dropdown("shape", shape_opts, p["shape"]),
        "size": ui.slider("size (light-s)", p["size"], 0.1, 5.0, 0.05),
        "motion": ui.dropdown("motion", ("inertial", "born rigid"), p["motion"]),
        "speed": ui.slider("speed |β| (c)", p["speed"], 0.0, 0.99, 0.01),
        "azimuth": ui.slider("direction (deg)", p["azimuth"], -180, 180, 1, ".0f"),
        "elevation": ui.slider("elevation (deg)", p["elevation"], -90, 90, 1, ".0f"),
        "offset_y": ui.slider("offset y (light-s)", p["offset_y"], -10, 10, 0.1, ".1f"),
        "offset_z": ui.slider("offset z (light-s)", p["offset_z"], -10, 10, 0.1, ".1f"),
        "alpha": ui.slider("α (1/s)", p["alpha"], 0.01,
                         _alpha_max(_rear_extent(body0)), 0.01),
        "v0": ui.slider("v0 (c)", p["v0"], -0.95, 0.95, 0.01),
        "t_obs": ui.slider("t_obs (s)", p["t_obs"], -20, 20, 0.1, ".1f"),
        "seen": ui.check("seen (light-travel delay)", p["seen"]),
        "measured": ui.check("measured (same lab time)", p["measured"]),
        "doppler": ui.check("Doppler colour", p["doppler"]),
    }
    fixed = {k: p[k] for k in ("resolution", "offset_x", "lambda_source")}

    def on_change(ex, change):
        ctl = ex.controls
        if change["owner"] in (ctl["shape"], ctl["size"]):
            body = (U.body_mesh(ctl["shape"].value, ctl["size"].value, p["resolution"])
                    if mesh is None else mesh.scaled(ctl["size"].value))
            ctl["alpha"].max = _alpha_max(_rear_extent(body))
        _show_motion_controls(ctl)

    ex = _finish("shape", "Seen vs measured shape of a moving body", c, base, update,
                 _apply_shape, fixed=fixed, on_change=on_change)
    if isinstance(ex, Explorer):
        _show_motion_controls(ex.controls)
        ex.data = data
    return ex


def _alpha_max(rear):
    """Largest α slider value keeping 1 + α l > 0 at the rear (l = -rear), capped at 3."""
    return 3.0 if rear <= 0 else float(min(3.0, 0.99 / rear))


def _show_motion_controls(ctl, inertial_keys=("speed", "azimuth", "elevation")):
    inertial = ctl["motion"].value == "inertial"
    for k in inertial_keys:
        ctl[k].layout.display = None if inertial else "none"
    for k in ("alpha", "v0"):
        ctl[k].layout.display = "none" if inertial else None


# --------------------------------------------------------------------------- light cone
def explore_lightcone(**params):
    """Explore the past light cone: worldlines, emission events, rays, the apparent shape.

    Parameters
    ----------
    **params
        Initial values (keys of :data:`relcourse.widgets.LIGHTCONE_DEFAULTS`).

    Returns
    -------
    Explorer
        Controls: body (point, vertical line, rod, circle), size (light-s), motion
        (inertial / born rigid), speed |β| (c), direction (deg), α (1/s), v0 (c),
        offsets (light-s), t_obs (s); toggles cone, rays, projection, horizon.

    Notes
    -----
    The paper's figs. 1-4, 27 and 34 (:func:`relcourse.plotting.lightcone_diagram`).

    Examples
    --------
    >>> from relcourse import widgets
    >>> ex = widgets.explore_lightcone(shape="point")
    >>> ex.controls["motion"].value = "born rigid"      # alpha = 0.5: horizon at -2 s
    >>> ex.controls["t_obs"].value = -3.0
    >>> ex.status.value
    'nothing visible yet: the body first appears for t_obs &gt; -2 s'
    """
    p = U.merge_params(U.LIGHTCONE_DEFAULTS, params)

    def update(q):
        d = U.update_lightcone(q)
        n = int(np.count_nonzero(d["event"].visible))
        d["status"] = f"{n} emission events on the cone at t_obs = {float(q['t_obs']):.3g} s"
        if n == 0:
            fv = float(np.min(d["motion"].first_visible(d["mesh"].vertices)))
            d["status"] = f"nothing visible yet: the body first appears for t_obs > {fv:.4g} s"
        return d

    data = update(p)
    base = go.Figure(data["figure"])
    base.update_layout(height=600, uirevision="keep")
    rear = _rear_extent(U.body_mesh(p["shape"], p["size"], 16))
    ui = _Controls()
    c = {
        "shape": ui.dropdown("body", ("point", "vertical line", "rod", "circle"), p["shape"]),
        "size": ui.slider("size (light-s)", p["size"], 0.1, 3.0, 0.05),
        "motion": ui.dropdown("motion", ("inertial", "born rigid"), p["motion"]),
        "speed": ui.slider("speed |β| (c)", p["speed"], 0.0, 0.99, 0.01),
        "azimuth": ui.slider("direction (deg)", p["azimuth"], -180, 180, 1, ".0f"),
        "alpha": ui.slider("α (1/s)", p["alpha"], 0.01, _alpha_max(rear), 0.01),
        "v0": ui.slider("v0 (c)", p["v0"], -0.95, 0.95, 0.01),
        "offset_x": ui.slider("offset x (light-s)", p["offset_x"], -5, 5, 0.1, ".1f"),
        "offset_y": ui.slider("offset y (light-s)", p["offset_y"], -5, 5, 0.1, ".1f"),
        "t_obs": ui.slider("t_obs (s)", p["t_obs"], -5, 5, 0.05),
        "cone": ui.check("light cone", p["cone"]),
        "rays": ui.check("light rays", p["rays"]),
        "projection": ui.check("apparent shape (projection)", p["projection"]),
        "horizon": ui.check("Rindler horizon", p["horizon"]),
    }

    def apply(fw, d):
        _sync_traces(fw, d["figure"])
        fw.layout.scene.zaxis.range = d["figure"].layout.scene.zaxis.range

    def on_change(ex, change):
        ctl = ex.controls
        if change["owner"] in (ctl["shape"], ctl["size"]):
            body = U.body_mesh(ctl["shape"].value, ctl["size"].value, 16)
            ctl["alpha"].max = _alpha_max(_rear_extent(body))
        _show_motion_controls(ctl, ("speed", "azimuth"))

    ex = _finish("lightcone", "Past light cone of the observer", c, base, update, apply,
                 on_change=on_change)
    if isinstance(ex, Explorer):
        _show_motion_controls(ex.controls, ("speed", "azimuth"))
    return ex


# --------------------------------------------------------------------------- Doppler
def _doppler_figure(data):
    from ..plotting.doppler_map import COLORBAR_NM, _colorbar_trace

    g = data["geometry"]
    v, f = g["vertices"], g["faces"]
    fig = go.Figure()
    fig.add_trace(go.Mesh3d(x=v[:, 0], y=v[:, 1], z=v[:, 2], i=f[:, 0], j=f[:, 1], k=f[:, 2],
                            vertexcolor=data["colors"], customdata=data["wavelength"],
                            hovertemplate="λ = %{customdata:.0f} nm<extra></extra>",
                            name="seen (Doppler colour)",
                            lighting={"ambient": 0.9, "diffuse": 0.2, "specular": 0.0}))
    fig.add_trace(_colorbar_trace(*COLORBAR_NM))
    fig.add_trace(go.Scatter3d(x=[0.0], y=[0.0], z=[0.0], mode="markers", name="observer",
                               marker={"size": 6, "color": COLORS["observer"],
                                       "symbol": "diamond"}))
    fig.update_layout(
        title=data["title"], height=560, uirevision="keep",
        margin={"l": 0, "r": 0, "t": 40, "b": 0},
        scene={"xaxis_title": axis_label("x"), "yaxis_title": axis_label("y"),
               "zaxis_title": axis_label("z"), "aspectmode": "data", "bgcolor": "#d9d9d9"},
        legend={"orientation": "h", "y": 0.0},
    )
    return fig


def _apply_doppler(fw, data):
    g = data["geometry"]
    v, f = g["vertices"], g["faces"]
    tr = fw.data[0]
    tr.x, tr.y, tr.z = v[:, 0], v[:, 1], v[:, 2]
    tr.i, tr.j, tr.k = f[:, 0], f[:, 1], f[:, 2]
    tr.vertexcolor = data["colors"]
    tr.customdata = data["wavelength"]
    fw.layout.title.text = data["title"]


def explore_doppler(**params):
    """Explore the Doppler colour (and searchlight brightness) of a moving sphere.

    Parameters
    ----------
    **params
        Initial values (keys of :data:`relcourse.widgets.DOPPLER_DEFAULTS`).

    Returns
    -------
    Explorer
        Controls: speed |β| (c), direction (deg), elevation (deg), offset y (light-s),
        t_obs (s), source wavelength (nm); toggle searchlight.

    Notes
    -----
    The paper's doppler figs. 2 and 4 (:func:`relcourse.plotting.doppler_map`).

    Examples
    --------
    >>> from relcourse import widgets
    >>> ex = widgets.explore_doppler(speed=0.2, t_obs=-10.0)
    >>> ex.controls["lambda_source"].value = 600.0
    >>> bool(ex.data["wavelength"].max() < 600.0)          # approaching: all blueshifted
    True
    """
    p = U.merge_params(U.DOPPLER_DEFAULTS, params)

    def update(q):
        d = U.update_doppler(q)
        lam = d["wavelength"]
        fin = lam[np.isfinite(lam)]
        d["status"] = (f"received wavelengths {fin.min():.0f}-{fin.max():.0f} nm "
                       "(black: outside 380-780 nm)" if fin.size else "nothing visible")
        return d

    data = update(p)
    ui = _Controls()
    c = {
        "speed": ui.slider("speed |β| (c)", p["speed"], 0.0, 0.99, 0.01),
        "azimuth": ui.slider("direction (deg)", p["azimuth"], -180, 180, 1, ".0f"),
        "elevation": ui.slider("elevation (deg)", p["elevation"], -90, 90, 1, ".0f"),
        "offset_y": ui.slider("offset y (light-s)", p["offset_y"], -10, 10, 0.1, ".1f"),
        "t_obs": ui.slider("t_obs (s)", p["t_obs"], -20, 20, 0.1, ".1f"),
        "lambda_source": ui.slider("source λ (nm)", p["lambda_source"], 380, 780, 5, ".0f"),
        "searchlight": ui.check("searchlight brightness (D³)", p["searchlight"]),
    }
    fixed = {k: p[k] for k in ("shape", "size", "resolution", "offset_x", "offset_z")}
    return _finish("doppler", "Doppler colour of a moving sphere", c, _doppler_figure(data),
                   update, _apply_doppler, fixed=fixed)


# --------------------------------------------------------------------------- camera
_TEXTURE_LABELS = (("globe (sphere) / checker", "auto"), ("checkerboard", "checker"),
                   ("latitude-longitude grid", "latlong"), ("plain grey", "solid"))
_EFFECT_LABELS = (("light delay + aberration", "geometry"), ("+ Doppler colour", "doppler"),
                  ("+ Doppler colour + searchlight", "all"))


def _camera_figure(data):
    from ..plotting.camera import camera_layout, camera_traces

    img = data["image"]
    fig = go.Figure(camera_traces(img))
    fig.update_layout(camera_layout(img, data["title"]))
    fig.update_layout(height=600, uirevision="keep", showlegend=True)
    return fig


def _apply_camera(fw, data):
    """One slider step: the new picture (a PNG), the outline lines, the axes, the title."""
    from ..plotting.camera import _lines, image_placement, image_source

    img = data["image"]
    x0, dx, y0, dy = image_placement(img)
    pic, sil, circ = fw.data[0], fw.data[1], fw.data[2]
    pic.source = image_source(img.rgb)
    pic.x0, pic.dx, pic.y0, pic.dy = x0, dx, y0, dy
    sil.x, sil.y = _lines(img.silhouette)
    circ.x, circ.y = _lines(img.circle)
    e = img.extent
    fw.layout.xaxis.range = [e[0], e[1]]
    fw.layout.yaxis.range = [e[2], e[3]]
    fw.layout.xaxis.title.text = img.xlabel
    fw.layout.yaxis.title.text = img.ylabel
    fw.layout.title.text = data["title"]


def explore_camera(**params):
    r"""Explore what a camera at the origin records, ray traced exactly: the Terrell-Penrose
    rotation of a textured body, its circular outline, its Doppler colours.

    Parameters
    ----------
    **params
        Initial values (keys of :data:`relcourse.widgets.CAMERA_DEFAULTS`).

    Returns
    -------
    Explorer
        Controls: body, size (light-s), speed |β| (c), direction of motion (deg),
        distance (light-s), t_obs (s), surface (texture), effects (light delay +
        aberration / + Doppler colour / + searchlight), projection (angular / pinhole);
        toggle: silhouette + fitted circle. The figure is the image (a plotly ``Image``
        trace), the outline and its fitted circle, axes in degrees.

    Notes
    -----
    The paper's figs. 8, 8_new and its camera figure, and Terrell's rotation
    (:func:`relcourse.widgets.update_camera`, :func:`relcourse.render.render`). One slider
    step renders a 256 x 256 image and sends it as a PNG of a few kB; the exposure is
    fixed when the explorer is made (white at rest is shown white), so the brightness of
    the searchlight effect can be compared between steps.

    Examples
    --------
    >>> from relcourse import widgets
    >>> ex = widgets.explore_camera(resolution=8, image_size=32)
    >>> ex.controls["speed"].value = 0.95
    >>> bool(ex.data["image"].circle_fit[2] < 1e-9)        # still a circle (Penrose)
    True
    >>> ex.figure.data[0].type, ex.figure.data[0].source[:22]
    ('image', 'data:image/png;base64,')
    """
    from .. import render as rr

    p = U.merge_params(U.CAMERA_DEFAULTS, params)
    if p["exposure"] is None:               # one exposure for every slider position
        p["exposure"] = rr.spectra.exposure_for([U.camera_emission()])

    def update(q):
        return U.update_camera(q)

    data = update(p)                          # also builds (and caches) the body's BVH
    ui = _Controls()
    c = {
        "shape": ui.dropdown("body", ("sphere", "cube", "icosahedron", "torus", "cone"),
                             p["shape"]),
        "size": ui.slider("size (light-s)", p["size"], 0.1, 3.0, 0.05),
        # (each step ray-traces a new image: sliders update on release or a key press)
        "speed": ui.slider("speed |β| (c)", p["speed"], 0.0, 0.99, 0.01, continuous=False),
        "azimuth": ui.slider("direction (deg)", p["azimuth"], -180, 180, 1, ".0f",
                             continuous=False),
        "offset_y": ui.slider("distance (light-s)", p["offset_y"], 1.5, 20, 0.1, ".1f",
                              continuous=False),
        "t_obs": ui.slider("t_obs (s)", p["t_obs"], -20, 20, 0.1, ".1f", continuous=False),
        "texture": ui.dropdown("surface", _TEXTURE_LABELS, p["texture"]),
        "effects": ui.dropdown("effects", _EFFECT_LABELS, p["effects"]),
        "projection": ui.dropdown("projection", ("angular", "pinhole"), p["projection"]),
        "silhouette": ui.check("silhouette + fitted circle", p["silhouette"]),
    }
    fixed = {k: p[k] for k in ("resolution", "elevation", "offset_x", "offset_z",
                               "image_size", "exposure")}
    ex = _finish("camera", "What the camera sees", c, _camera_figure(data), update,
                 _apply_camera, fixed=fixed)
    if isinstance(ex, Explorer):
        ex.data = data
    return ex


# --------------------------------------------------------------------------- Born-rigid
def _born_rigid_figure(data):
    from plotly.subplots import make_subplots

    fig = make_subplots(rows=1, cols=2, column_widths=[0.55, 0.45],
                        subplot_titles=("Minkowski diagram (t-x)", "rod: seen vs measured"))
    names = ("rear", "middle", "front")
    for k in range(3):
        fig.add_trace(go.Scatter(x=[], y=[], mode="lines", name=f"worldline, {names[k]}",
                                 line={"color": ("#0072B2", "#000000", "#E69F00")[k],
                                       "width": 1.8}), row=1, col=1)
    fig.add_trace(go.Scatter(x=[], y=[], mode="lines", name="past light cone",
                             line={"color": COLORS["cone"], "width": 1.2}), row=1, col=1)
    fig.add_trace(go.Scatter(x=[], y=[], mode="markers", name="emission events",
                             marker={"color": COLORS["emission"], "size": 8}), row=1, col=1)
    fig.add_trace(go.Scatter(x=[], y=[], mode="lines", name="Rindler horizon",
                             line={"color": COLORS["horizon"], "dash": "dashdot", "width": 1}),
                  row=1, col=1)
    fig.add_trace(go.Scatter(x=[], y=[], mode="lines", name="visibility threshold",
                             line={"color": COLORS["horizon"], "dash": "dot", "width": 1}),
                  row=1, col=1)
    fig.add_trace(go.Scatter(x=[0.0], y=[0.0], mode="markers", name="observer at t_obs",
                             marker={"color": COLORS["observer"], "size": 10,
                                     "symbol": "diamond"}), row=1, col=1)
    fig.add_trace(go.Scatter(x=[], y=[], mode="lines+markers", name="seen rod",
                             line={"color": COLORS["apparent"], "width": 5}), row=1, col=2)
    fig.add_trace(go.Scatter(x=[], y=[], mode="lines+markers", name="measured rod",
                             line={"color": COLORS["measured"], "width": 3}, opacity=0.6),
                  row=1, col=2)
    fig.add_trace(go.Scatter(x=[0.0], y=[0.0], mode="markers", name="observer",
                             marker={"color": COLORS["observer"], "size": 10,
                                     "symbol": "diamond"}, showlegend=False), row=1, col=2)
    fig.update_xaxes(title_text=axis_label("x"), row=1, col=1)
    fig.update_yaxes(title_text=axis_label("t"), row=1, col=1)
    fig.update_xaxes(title_text=axis_label("x"), row=1, col=2)
    fig.update_yaxes(title_text=axis_label("y"), row=1, col=2)
    fig.update_layout(height=520, uirevision="keep", legend={"orientation": "h", "y": -0.15})
    _apply_born_rigid(fig, data)
    return fig


def _apply_born_rigid(fig, d):
    t = fig.data
    p = d.get("params", {})
    for k in range(3):
        t[k].x, t[k].y = d["worldlines"][k], d["t"]
    t[3].x, t[3].y = d["cone"]
    ev = d["event"]
    t[4].x, t[4].y = np.asarray(ev.x_em)[:, 0], np.asarray(ev.t_em)
    t[5].x, t[5].y = d["horizon"]
    t[5].visible = bool(p.get("horizon", True))
    lo, hi = float(d["t"][0]), float(d["t"][-1])
    x_all = np.concatenate([d["worldlines"].ravel(), [0.0]])
    x_lo, x_hi = float(np.nanmin(x_all)) - 0.5, float(np.nanmax(x_all)) + 0.5
    t[6].x, t[6].y = [x_lo, x_hi], [d["threshold"]] * 2
    t[6].visible = bool(p.get("horizon", True))
    t[7].y = [d["t_obs"]]
    seen, meas = d["seen"], d["measured"]
    t[8].x, t[8].y = seen[:, 0], seen[:, 1]
    t[8].visible = bool(p.get("seen", True))
    t[9].x, t[9].y = meas[:, 0], meas[:, 1]
    t[9].visible = bool(p.get("measured", True))
    fig.layout.xaxis.range = [x_lo, x_hi]
    fig.layout.yaxis.range = [lo, hi]
    pts = np.concatenate([seen[np.isfinite(seen).all(axis=1)], meas, [[0.0, 0.0, 0.0]]])
    c0, c1 = pts[:, 0].min(), pts[:, 0].max()
    pad = 0.1 * max(c1 - c0, 1.0)
    fig.layout.xaxis2.range = [c0 - pad, c1 + pad]
    ylo, yhi = pts[:, 1].min(), pts[:, 1].max()
    half = max(0.5 * (c1 - c0 + 2 * pad), 1.0) * 0.6
    yc = 0.5 * (ylo + yhi)
    fig.layout.yaxis2.range = [yc - half, yc + half]
    fig.layout.title.text = d["title"]


def explore_born_rigid(**params):
    r"""Explore a Born-rigid rod: horizon, visibility threshold, seen vs measured length.

    Parameters
    ----------
    **params
        Initial values (keys of :data:`relcourse.widgets.BORN_RIGID_DEFAULTS`).

    Returns
    -------
    Explorer
        Controls: α (1/s), v0 (c), rod length (light-s; its maximum follows the rigid
        limit 2/α), offset y (light-s), t_obs (s); toggles seen, measured, horizon.

    Notes
    -----
    The paper's figs. 22-26 and 33; visibility threshold errata 53 and 66; rigid
    limit eq. (48).

    Examples
    --------
    >>> from relcourse import widgets
    >>> ex = widgets.explore_born_rigid()
    >>> ex.controls["alpha"].value = 1.0
    >>> ex.controls["length"].max                          # 0.99 * 2 / alpha
    1.98
    """
    p = U.merge_params(U.BORN_RIGID_DEFAULTS, params)

    def update(q):
        d = U.update_born_rigid(q)
        d["params"] = q
        return d

    data = update(p)
    ui = _Controls()
    c = {
        "alpha": ui.slider("α (1/s)", p["alpha"], 0.05, 3.0, 0.01),
        "v0": ui.slider("v0 (c)", p["v0"], -0.95, 0.95, 0.01),
        "length": ui.slider("length (light-s)", p["length"], 0.0,
                          _length_max(p["alpha"]), 0.01),
        "offset_y": ui.slider("offset y (light-s)", p["offset_y"], -5, 5, 0.1, ".1f"),
        "t_obs": ui.slider("t_obs (s)", p["t_obs"], -10, 10, 0.05),
        "seen": ui.check("seen (light-travel delay)", p["seen"]),
        "measured": ui.check("measured (same lab time)", p["measured"]),
        "horizon": ui.check("horizon and threshold", p["horizon"]),
    }

    def on_change(ex, change):
        ctl = ex.controls
        if change["owner"] is ctl["alpha"]:
            ctl["length"].max = _length_max(ctl["alpha"].value)

    return _finish("born-rigid", "Born-rigid rod", c, _born_rigid_figure(data), update,
                   _apply_born_rigid, on_change=on_change)


def _length_max(alpha):
    """Largest rod length slider value: 0.99 of the rigid limit 2/α (midpoint reference)."""
    return float(0.99 * 2.0 / float(alpha))
