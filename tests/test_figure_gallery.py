"""The figure gallery: every public plotting function's output at its default size.

Each figure is saved as a PNG into ``tests/artifacts/gallery/`` (matplotlib directly,
plotly through kaleido and the system chromium) and checked for what issue 12 asks of a
figure a student reads at a glance, measured in pixels of the saved image:

- every data panel is at least 350 px wide (the book's minimum);
- legends do not overlap the data area (matplotlib: legend box vs axes box; plotly:
  the legend sits outside every subplot domain);
- spacetime diagrams are at equal scale (data units per pixel equal in t and x within 1%);
- Doppler figures carry a colour bar (in nm or in D);
- animation frames keep fixed axes.

The expected pixel sizes are the house minimums (``relcourse.plotting._style``), not
values read off the figures.
"""

import pathlib

import numpy as np
import pytest
from conftest import require_chromium

import relcourse as rc
import relcourse.plotting as rcp
from relcourse import scenes
from relcourse.plotting._style import MIN_PANEL_PX

OUT = pathlib.Path(__file__).resolve().parent / "artifacts" / "gallery"
MIN_PX = MIN_PANEL_PX["book"]


# --------------------------------------------------------------------------- the figures
def _scene(name):
    return scenes.get(name)


def mpl_minkowski_point():
    return rcp.minkowski_diagram(rc.Inertial([0.9, 0, 0]), [[0, 0, 0]], t_obs=[2.0, 4.0],
                                 title="A point at 0.9c: measured (solid) and seen (dashed)")


def mpl_minkowski_fig24():
    s = _scene("fig24_point")
    return rcp.minkowski_diagram(s.motion, [[0.0, 0.0, 0.0]], t_obs=s.t_obs,
                                 t_range=(-4.0, 6.0), x_range=(-1.0, 12.0),
                                 title="fig. 24: actual and apparent trajectory")


def mpl_minkowski_fig25():
    s = _scene("fig25_point_trajectories")
    pts = [[l, 0.0, 0.0] for l in s.extra["points_l"]]
    return rcp.minkowski_diagram(s.motion, pts, t_range=(-4.0, 6.0), x_range=(-1.0, 15.0),
                                 cones=False, labels=[f"l' = {l:g}" for l in s.extra["points_l"]],
                                 title="fig. 25: points of a Born-rigid rod")


def mpl_minkowski_bell():
    s = _scene("sec31_bell_spaceships")
    ends = [[l, 0.0, 0.0] for l in s.extra["points_l"]]
    return rcp.minkowski_diagram(s.motion, ends, t_range=s.extra["t_range"], apparent=False,
                                 cones=False, labels=["rear ship", "front ship"],
                                 title="Bell's ships: the same hyperbola, shifted")


def mpl_minkowski_born_rigid():
    s = _scene("sec31_bell_spaceships")
    ends = [[l, 0.0, 0.0] for l in s.extra["points_l"]]
    return rcp.minkowski_diagram(rc.BornRigid(s.motion.alpha), ends, t_range=(-3.0, 6.0),
                                 apparent=False, cones=False, labels=["rear", "front"],
                                 title="A Born-rigid rod: the front accelerates less")


def mpl_length_fig11():
    s = _scene("fig11_rod_length")
    ax = None
    for b in s.extra["betas"]:
        fig = rcp.apparent_length_curve(rc.Inertial([b, 0, 0]), [0, 0, 0], [1, 0, 0], s.t_obs,
                                        measured=False, label=f"beta = {b:g}", ax=ax,
                                        title="fig. 11: apparent length of a unit rod")
        ax = fig.axes[0]
    return fig


def mpl_speed_fig20():
    s = _scene("fig20_apparent_speed")
    ax = None
    for b in s.extra["betas"]:
        fig = rcp.apparent_speed_curve(rc.Inertial([b, 0, 0]), [0, 0, 0], s.t_obs,
                                       component="x", actual=False, label=f"beta = {b:g}",
                                       ax=ax, title="fig. 20: apparent velocity")
        ax = fig.axes[0]
    return fig


def mpl_speed_fig24():
    s = _scene("fig24_point")
    return rcp.apparent_speed_curve(s.motion, [0, 0, 0], np.linspace(*s.extra["t_obs_range"],
                                                                     200),
                                    component="x", title="fig. 24: apparent and actual velocity")


def mpl_wavelength():
    s = _scene("doppler_fig_3_north_pole")
    return rcp.wavelength_curve(s.motion, s.mesh().vertices[0], s.t_obs, lambda_source=580.0,
                                title="doppler fig. 3: the north pole's received wavelength")


def _camera(s, k, **kw):
    ex = s.extra
    return dict(projection=ex["projection"], direction=ex["camera_direction"][k],
                up=ex["camera_up"], fov_deg=ex["fov_deg"], **kw)


def mpl_camera_silhouette():
    s = _scene("fig08_new_offset_sphere")
    return rcp.camera_view(s.mesh(), s.motion, s.t_obs[0], silhouette=True,
                           title="fig. 8_new: the camera image", **_camera(s, 0))


def mpl_camera_doppler_physical():
    s = _scene("doppler_fig_4_sphere")
    return rcp.camera_view(s.mesh(), s.motion, -1.0, doppler=True,
                           title="doppler fig. 4 sphere, t_obs = -1 s: received colour")


def mpl_camera_doppler_false():
    s = _scene("fig08_camera")
    return rcp.camera_view(s.mesh(), s.motion, s.t_obs[0], doppler=True, colour="false",
                           title="fig. 8 at t_obs = -5 s: Doppler factor", **_camera(s, 0))


def mpl_camera_strip():
    s = _scene("camera_concluding")
    fig, axes = rcp.panel_grid(len(s.t_obs), sharex=True, sharey=True)
    for k, (ax, t) in enumerate(zip(axes, s.t_obs, strict=True)):
        rcp.camera_view(s.mesh(), s.motion, t, silhouette=True, ax=ax,
                        title=f"t_obs = {t:g} s", **_camera(s, k))
    return fig


def mpl_line_images():
    s = _scene("fig12_vertical_line")
    return rcp.line_images(s.mesh(), s.motion, s.t_obs, direction=[0, 1, 0],
                           title="fig. 12 line: camera images")


def plotly_lightcone_fig02():
    s = _scene("fig02_point")
    return rcp.lightcone_diagram(s.motion, s.mesh(), s.t_obs[0], title="fig. 2: t_obs = 1 s")


def plotly_lightcone_fig27():
    s = _scene("fig27_disk_horizon")
    return rcp.lightcone_diagram(s.motion, s.mesh(), s.t_obs[0], t_range=s.extra["t_range"],
                                 title="fig. 27: a disk against the cone at t_obs = -2 s")


def plotly_snapshots_sphere():
    s = _scene("fig05_sphere")
    return rcp.snapshots(s.mesh(), s.motion, s.t_obs, title="fig. 5: a sphere at 0.5c")


def plotly_snapshots_rod():
    s = _scene("fig10_rod")
    return rcp.snapshots(s.mesh(), s.motion, s.t_obs, plane="xy", title="fig. 10: a rod at 0.7c")


def plotly_snapshots_born_rigid_line():
    s = _scene("fig29_vertical_line")
    return rcp.snapshots(s.mesh(), s.motion, s.t_obs, plane="xy",
                         title="fig. 29: a Born-rigid vertical line")


def plotly_snapshots_cow():
    s = _scene("fig_exotic_cow")
    return rcp.snapshots(s.mesh(), s.motion, s.t_obs, title="A cow moving along -z at 0.95c")


def plotly_snapshots_3d_overlay():
    s = _scene("fig06_sphere")
    return rcp.snapshots(s.mesh(), s.motion, s.t_obs, plane=None,
                         title="fig. 6: one 3D scene, the sphere at every time")


def plotly_doppler_map_physical():
    s = _scene("doppler_fig_4_sphere")
    return rcp.doppler_map(s.mesh(), s.motion, -1.0)


def plotly_doppler_map_false():
    s = _scene("doppler_fig_4_sphere")
    return rcp.doppler_map(s.mesh(), s.motion, -1.0, colour="false")


MPL = [mpl_minkowski_point, mpl_minkowski_fig24, mpl_minkowski_fig25, mpl_minkowski_bell,
       mpl_minkowski_born_rigid, mpl_length_fig11, mpl_speed_fig20, mpl_speed_fig24,
       mpl_wavelength, mpl_camera_silhouette, mpl_camera_doppler_physical,
       mpl_camera_doppler_false, mpl_camera_strip, mpl_line_images]
PLOTLY = [plotly_lightcone_fig02, plotly_lightcone_fig27, plotly_snapshots_sphere,
          plotly_snapshots_rod, plotly_snapshots_born_rigid_line, plotly_snapshots_cow,
          plotly_snapshots_3d_overlay, plotly_doppler_map_physical, plotly_doppler_map_false]
SPACETIME = {mpl_minkowski_point, mpl_minkowski_fig24, mpl_minkowski_fig25,
             mpl_minkowski_bell, mpl_minkowski_born_rigid}
DOPPLER = {mpl_camera_doppler_physical, mpl_camera_doppler_false, mpl_line_images,
           plotly_doppler_map_physical, plotly_doppler_map_false}


# --------------------------------------------------------------------------- helpers
def _png_size(path):
    from PIL import Image

    with Image.open(path) as im:
        return im.size


def _save_mpl(fig, name):
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    OUT.mkdir(parents=True, exist_ok=True)
    FigureCanvasAgg(fig).draw()
    path = OUT / f"{name}.png"
    fig.savefig(path)           # no bbox_inches: the saved pixels are the figure's pixels
    return path


def _overlap(a, b, tol=1.0):
    """Area (px^2) of the intersection of two matplotlib Bboxes (shrunk by ``tol``)."""
    w = min(a.x1, b.x1) - max(a.x0, b.x0) - tol
    h = min(a.y1, b.y1) - max(a.y0, b.y0) - tol
    return max(w, 0.0) * max(h, 0.0)


# --------------------------------------------------------------------------- matplotlib
@pytest.mark.parametrize("make", MPL, ids=[f.__name__ for f in MPL])
def test_matplotlib_gallery_figure(make):
    fig = make()
    path = _save_mpl(fig, make.__name__)
    w, h = _png_size(path)
    assert (w, h) == tuple(round(v) for v in fig.get_size_inches() * fig.dpi)
    assert w <= 900                                    # fits the book (scaled at most ~15%)
    bars = [ax for ax in fig.axes if getattr(ax, "_colorbar", None) is not None]
    data_axes = [ax for ax in fig.axes
                 if ax.get_visible() and ax.has_data() and ax not in bars]
    assert data_axes
    for ax in data_axes:
        bb = ax.get_window_extent()
        assert bb.width >= MIN_PX, f"{make.__name__}: panel {bb.width:.0f} px wide"
        assert bb.height >= 200
        leg = ax.get_legend()
        if leg is not None:
            area = _overlap(leg.get_window_extent(), bb)
            assert area == 0.0, f"{make.__name__}: the legend covers {area:.0f} px^2 of data"
        # titles are short and times rounded
        title = ax.get_title()
        assert len(max(title.split("\n"), key=len)) <= 75
        assert "e+" not in title and not any(len(tok) > 7 for tok in title.split()
                                              if tok.replace(".", "").lstrip("-").isdigit())
    if make in SPACETIME:
        ax = data_axes[0]
        bb = ax.get_window_extent()
        (x0, x1), (t0, t1) = ax.get_xlim(), ax.get_ylim()
        ux, ut = (x1 - x0) / bb.width, (t1 - t0) / bb.height
        assert ux == pytest.approx(ut, rel=0.01), "light lines are not at 45 degrees"
        assert 0.4 <= bb.height / bb.width <= 1.6     # no sliver
    if make in DOPPLER:
        bars = [c for c in [*bars, *(c for ax in data_axes for c in ax.child_axes)]
                if "nm" in c.get_ylabel() or "Doppler factor D" in c.get_ylabel()]
        assert bars, "a Doppler view without its colour bar"


# --------------------------------------------------------------------------- plotly
@pytest.fixture(scope="module")
def kaleido_server():
    require_chromium()
    import kaleido

    kaleido.start_sync_server(silence_warnings=True)
    yield
    kaleido.stop_sync_server(silence_warnings=True)


def _domains(fig):
    """Pixel boxes (x0, x1, y0, y1) of every 2D subplot and 3D scene of a plotly figure."""
    lay = fig.layout
    W, H = lay.width, lay.height
    m = lay.margin
    iw, ih = W - m.l - m.r, H - m.t - m.b
    boxes = []
    # the 2D axes some trace draws on (plotly lists an x axis in every layout)
    used = {"xaxis" + (t.xaxis or "x")[1:] for t in fig.data if "xaxis" in t}
    for key in lay:
        if key.startswith("xaxis") and key in used:
            ya = lay["yaxis" + key[5:]]
            dx, dy = lay[key].domain or (0, 1), ya.domain or (0, 1)
            boxes.append(("2d", m.l + dx[0] * iw, m.l + dx[1] * iw,
                          m.b + dy[0] * ih, m.b + dy[1] * ih))
        elif key.startswith("scene"):
            d = lay[key].domain
            dx, dy = d.x or (0, 1), d.y or (0, 1)
            boxes.append(("3d", m.l + dx[0] * iw, m.l + dx[1] * iw,
                          m.b + dy[0] * ih, m.b + dy[1] * ih))
    return boxes


@pytest.mark.parametrize("make", PLOTLY, ids=[f.__name__ for f in PLOTLY])
# plotly passes its default kaleido options even to the running server, which says so
@pytest.mark.filterwarnings("ignore:The kopts argument is ignored:UserWarning")
def test_plotly_gallery_figure(make, kaleido_server):
    fig = make()
    assert fig.layout.width and fig.layout.height, "a fixed size, so that panels are sized"
    OUT.mkdir(parents=True, exist_ok=True)
    path = OUT / f"{make.__name__}.png"
    fig.write_image(path)
    assert _png_size(path) == (fig.layout.width, fig.layout.height)
    assert fig.layout.width <= 800
    boxes = _domains(fig)
    assert boxes
    for kind, x0, x1, _y0, _y1 in boxes:
        assert x1 - x0 >= MIN_PX, f"{make.__name__}: a {kind} panel {x1 - x0:.0f} px wide"
    leg = fig.layout.legend
    twod = [b for b in boxes if b[0] == "2d"]
    if twod:
        # the legend sits above every subplot (or right of them), never on the data
        above = leg.y is not None and leg.y >= 1.0 and leg.yanchor == "bottom"
        right = leg.x is not None and leg.x >= 1.0
        assert above or right
        # equal scale in every panel: units per pixel equal across and up
        W, H = fig.layout.width, fig.layout.height
        m = fig.layout.margin
        for k, (_, x0, x1, y0, y1) in enumerate(twod):
            s = "" if k == 0 else str(k + 1)
            xr, yr = fig.layout[f"xaxis{s}"].range, fig.layout[f"yaxis{s}"].range
            ux = (xr[1] - xr[0]) / (x1 - x0)
            uy = (yr[1] - yr[0]) / (y1 - y0)
            assert ux == pytest.approx(uy, rel=0.01)
            assert xr == fig.layout.xaxis.range and yr == fig.layout.yaxis.range   # fixed
        del W, H, m
    else:
        (_, x0, x1, _, _), = boxes
        assert leg.x is None or leg.x * fig.layout.width >= x1 - 1 or leg.y <= 0.0
    if make in DOPPLER:
        bars = [t for t in fig.data if getattr(t, "marker", None) is not None
                and t.marker.showscale]
        assert bars and any(("nm" in b.marker.colorbar.title.text or
                             "Doppler factor D" in b.marker.colorbar.title.text) for b in bars)


# --------------------------------------------------------------------------- animation
def test_animation_frames_have_fixed_axes_and_are_saved():
    from matplotlib.figure import Figure

    s = _scene("fig06_sphere")
    times = np.linspace(-10.0, 10.0, 5)
    draw = rcp.snapshot_drawer(s.mesh(), s.motion, times, plane="auto")
    limits = set()
    OUT.mkdir(parents=True, exist_ok=True)
    for k in range(len(times)):
        fig = Figure(figsize=(6.4, 4.0), dpi=100, layout="constrained")
        ax = fig.add_subplot()
        draw(ax, k)
        _save_mpl(fig, f"animation_frame_{k}")
        limits.add((ax.get_xlim(), ax.get_ylim()))
        bb = ax.get_window_extent()
        assert bb.width >= MIN_PX
        assert _overlap(ax.get_legend().get_window_extent(), bb) == 0.0
    assert len(limits) == 1
    gif = rcp.animate(s.mesh(), s.motion, times, OUT / "animation.gif", plane="auto",
                      figsize=(6.4, 4.0), dpi=100, progress=False)
    from PIL import Image

    with Image.open(gif) as im:
        assert im.size == (640, 400) and im.n_frames == len(times)


def test_a_doppler_swatch_of_doppler_colors():
    """doppler_colors (data, not a figure): its colours in a labelled strip, with the bar."""
    from matplotlib.figure import Figure

    d = np.geomspace(0.5, 2.0, 61)
    c = rcp.doppler_colors(d, lambda_source=580.0)
    fig = Figure(figsize=(6.4, 2.2), dpi=100, layout="constrained")
    ax = fig.add_subplot()
    ax.imshow(np.clip(c.rgb, 0, 1)[None], extent=(d[0], d[-1], 0, 1), aspect="auto")
    ax.set_xscale("log")
    ax.set_yticks([])
    ax.set_xlabel("Doppler factor D (580 nm source): received colour")
    _save_mpl(fig, "doppler_colors_swatch")
    lam = 580.0 / d
    dark = (lam < 380) | (lam > 780)
    assert np.all(c.rgb[dark] == 0) and np.all(c.rgb[~dark].max(axis=1) > 0.5)
