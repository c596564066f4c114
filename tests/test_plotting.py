"""relcourse.plotting: figures are checked as data (traces, arrays), never as pixels.

Expected values come from independent computations: the paper's (corrected) closed forms,
50-digit bisection (tests/reference.py), or plain geometry written out here.
"""

import colorsys
import json
import os
import subprocess
import sys

import numpy as np
import plotly.graph_objects as go
import pytest
from reference import inertial_emission_mp

import relcourse as rc
import relcourse.plotting as rcp
from relcourse import shapes
from relcourse.plotting._colour import parse_rgb, rgb_strings


def _trace(fig, name):
    found = [t for t in fig.data if t.name == name]
    assert found, f"no trace {name!r} in {[t.name for t in fig.data]}"
    return found[0]


def _hue_deg(rgb):
    h, _, _ = colorsys.rgb_to_hsv(*rgb)
    return 360.0 * h


# --------------------------------------------------------------------------- import hygiene
def test_import_relcourse_does_not_import_plotting_or_widgets():
    code = ("import sys, json, relcourse; print(json.dumps([m for m in sys.modules if "
            "m.startswith(('relcourse.plotting', 'relcourse.widgets', 'matplotlib', "
            "'plotly', 'ipywidgets'))]))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert json.loads(out.stdout) == []


def test_plotting_import_has_no_side_effects():
    code = r"""
import json, os
os.environ.pop("RELCOURSE_BOOK", None)
import matplotlib, plotly.io as pio
b0, r0 = matplotlib.rcParams._get_backend_or_none(), pio.renderers.default
import relcourse.plotting, relcourse.widgets, sys
print(json.dumps({"backend": matplotlib.rcParams._get_backend_or_none() == b0,
                  "renderer": pio.renderers.default == r0,
                  "pyplot": "matplotlib.pyplot" in sys.modules,
                  "rc": matplotlib.rcParams == matplotlib.rcParamsDefault or
                        all(str(matplotlib.rcParams[k]) == str(matplotlib.rcParamsOrig[k])
                            for k in matplotlib.rcParams if k != "backend")}))
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr[-2000:]
    res = json.loads(out.stdout)
    assert res == {"backend": True, "renderer": True, "pyplot": False, "rc": True}


# --------------------------------------------------------------------------- light cone
def test_lightcone_fig2_point_event_is_the_papers():
    fig = rcp.lightcone_diagram(rc.Inertial([0.5, 0, 0]), [[0, 0, 0]], t_obs=1.0)
    ev = _trace(fig, "emission events")
    # fig. 2 caption (erratum 4): emission at (t, x, y) = (2/3, 1/3, 0)
    assert ev.z[0] == pytest.approx(2 / 3, abs=1e-14)
    assert ev.x[0] == pytest.approx(1 / 3, abs=1e-14)
    assert ev.y[0] == pytest.approx(0.0, abs=1e-14)
    obs = _trace(fig, "observer")
    assert (obs.x[0], obs.y[0], obs.z[0]) == (0.0, 0.0, 1.0)


@pytest.mark.parametrize("motion", [
    rc.Inertial([0.7, 0.2, 0.0], a=[1.0, -0.5, 0.0]),
    rc.BornRigid(0.5, v0=0.3, x0=[0.5, 0.0, 0.0]),
])
def test_lightcone_events_lie_on_the_drawn_cone(motion):
    body = shapes.circle(radius=0.8, n=24)
    t_obs = 2.0
    fig = rcp.lightcone_diagram(motion, body, t_obs)
    pts = _trace(fig, "emission events (points)")
    x, y, t = (np.asarray(a, dtype=float) for a in (pts.x, pts.y, pts.z))
    assert len(x) == body.n_vertices
    # on the cone t = t_obs - sqrt(x^2 + y^2)
    np.testing.assert_allclose(t_obs - t, np.hypot(x, y), rtol=0, atol=1e-12)
    # and the drawn cone surface is that cone, apex at the observation event
    cone = _trace(fig, "past light cone")
    X, Y, Z = (np.asarray(a, dtype=float) for a in (cone.x, cone.y, cone.z))
    if X.ndim == 1:
        X, Y = np.meshgrid(X, Y)
    drawn = np.isfinite(Z)
    np.testing.assert_allclose(Z[drawn], t_obs - np.hypot(X, Y)[drawn], atol=1e-12)
    assert np.nanmax(Z) == pytest.approx(t_obs)
    # left out only below the diagram's time range
    assert np.all(t_obs - np.hypot(X, Y)[~drawn] < fig.layout.scene.zaxis.range[0])
    # and at equal scale: the aspect ratio is proportional to the axis ranges
    sc = fig.layout.scene
    spans = [np.diff(a.range)[0] for a in (sc.xaxis, sc.yaxis, sc.zaxis)]
    ratios = [sc.aspectratio.x, sc.aspectratio.y, sc.aspectratio.z]
    np.testing.assert_allclose(np.array(ratios) / np.array(spans),
                               ratios[0] / spans[0], rtol=1e-9)
    # the events are on the worldlines: x(t_em) of the motion
    np.testing.assert_allclose(
        np.column_stack([x, y]), motion.position(body.vertices, t)[:, :2], atol=1e-12)
    # the apparent shape is their projection (same x, y)
    proj = _trace(fig, "apparent shape")
    px = np.asarray(proj.x, dtype=float)
    assert np.nanmin(px) == pytest.approx(x.min()) and np.nanmax(px) == pytest.approx(x.max())


def test_lightcone_events_match_an_independent_bisection():
    beta, a = [0.6, 0.3, 0.0], [2.0, -1.0, 0.0]
    m = rc.Inertial(beta, a=a)
    xp = np.array([[0.0, 0.0, 0.0], [0.5, -0.5, 0.0], [-1.0, 1.0, 0.0]])
    fig = rcp.lightcone_diagram(m, xp, -1.5)
    pts = _trace(fig, "emission events (points)")
    for k, p in enumerate(xp):
        t_ref, x_ref = inertial_emission_mp(beta, a, p, -1.5)
        assert pts.z[k] == pytest.approx(t_ref, abs=1e-12)
        assert pts.x[k] == pytest.approx(x_ref[0], abs=1e-12)
        assert pts.y[k] == pytest.approx(x_ref[1], abs=1e-12)


def test_lightcone_trace_sets_and_born_rigid_horizon():
    inertial = rcp.lightcone_diagram(rc.Inertial([0.5, 0, 0]), shapes.line_segment(
        [0, -1, 0], [0, 1, 0], n=11), 1.0)
    names = [t.name for t in inertial.data]
    assert names == ["worldlines", "past light cone", "emission events",
                     "emission events (points)", "light rays", "apparent shape",
                     "observer worldline", "observer"]
    alpha, v0, x0 = 0.5, 0.2, 1.0
    m = rc.BornRigid(alpha, v0=v0, x0=[x0, 0, 0])
    fig = rcp.lightcone_diagram(m, shapes.circle(n=12), 0.0)
    hz = _trace(fig, "past horizon t + x = t* (sets visibility)")
    X, Z = np.asarray(hz.x, dtype=float), np.asarray(hz.z, dtype=float)
    t_star = x0 - np.sqrt((1 + v0) / (1 - v0)) / alpha      # erratum 53
    np.testing.assert_allclose(Z + X, t_star, atol=1e-12)    # null plane t + x = t*
    # the pivot (t_P, x_P) = (-gamma v / alpha, x0 - gamma / alpha) lies on it
    g = 1 / np.sqrt(1 - v0**2)
    assert (-g * v0 / alpha) + (x0 - g / alpha) == pytest.approx(t_star)
    # rays end at the observation event
    rays = _trace(fig, "light rays")
    z = np.asarray(rays.z, dtype=float)
    assert np.all(z[1::3] == 0.0)
    # with toggles off, fewer traces
    off = rcp.lightcone_diagram(m, shapes.circle(n=12), 0.0, cone=False, rays=False,
                                projection=False, horizon=False)
    assert len(off.data) == len(fig.data) - 4


def test_lightcone_bad_input():
    m = rc.Inertial([0.5, 0, 0])
    with pytest.raises(rc.RelativityError, match="t_obs"):
        rcp.lightcone_diagram(m, [[0, 0, 0]], float("nan"))
    with pytest.raises(ValueError, match="t_range"):
        rcp.lightcone_diagram(m, [[0, 0, 0]], 1.0, t_range=(2.0, 1.0))
    with pytest.raises(ValueError, match="body"):
        rcp.lightcone_diagram(m, [[0, 0]], 1.0)


# --------------------------------------------------------------------------- Minkowski
def test_minkowski_inertial_apparent_trajectory_is_eq24():
    beta = 0.6
    fig = rcp.minkowski_diagram(rc.Inertial([beta, 0, 0]), [[0, 0, 0]], t_obs=[-2.0, 2.0])
    ax = fig.axes[0]
    line = next(ln for ln in ax.lines if ln.get_label().startswith("apparent"))
    x_app, t = line.get_xdata(), line.get_ydata()
    # eq. (24) with erratum 5: beta t / (1 + beta sgn t)
    np.testing.assert_allclose(x_app, beta * t / (1 + beta * np.sign(t)), atol=1e-12)
    ev = next(ln for ln in ax.lines if ln.get_label() == "emission events")
    # emission events: t_obs = 2 -> t_em = 2/(1.6) = 1.25 (erratum 6)
    np.testing.assert_allclose(sorted(ev.get_ydata()), [-5.0, 1.25], atol=1e-12)
    assert ax.get_xlabel() == "x (light-seconds)" and ax.get_ylabel() == "t (s)"


def test_minkowski_born_rigid_horizon_threshold_and_eq38():
    alpha = 0.5
    m = rc.BornRigid(alpha)
    fig = rcp.minkowski_diagram(m, [[0, 0, 0]], t_obs=[1.0], t_range=(-1.9, 5))
    ax = fig.axes[0]
    app = next(ln for ln in ax.lines if ln.get_label().startswith("apparent"))
    t = app.get_ydata()
    x = app.get_xdata()
    # eq. (38): x_app = t^2 alpha / (2 + 2 t alpha) for t > -1/alpha (erratum 46)
    np.testing.assert_allclose(x, t**2 * alpha / (2 + 2 * t * alpha), rtol=1e-9, atol=1e-12)
    thr = next(ln for ln in ax.lines if ln.get_label().startswith("visibility threshold"))
    assert thr.get_ydata()[0] == pytest.approx(-1 / alpha)
    hz = [ln for ln in ax.lines if ln.get_linestyle() == "-."]
    assert len(hz) == 2
    for ln in hz:          # through the pivot (0, -1/alpha), slope +-1
        xs, ts = ln.get_xdata(), ln.get_ydata()
        assert (xs[0], ts[0]) == pytest.approx((-1 / alpha, 0.0))
        assert abs((ts[1] - ts[0]) / (xs[1] - xs[0])) == pytest.approx(1.0)


def test_minkowski_accepts_an_axes():
    from matplotlib.figure import Figure

    f = Figure()
    ax = f.add_subplot()
    out = rcp.minkowski_diagram(rc.Inertial([0.3, 0, 0]), [[0, 0, 0]], ax=ax)
    assert out is f


# --------------------------------------------------------------------------- snapshots
def test_snapshot_vertices_equal_rc_apparent():
    mesh = shapes.sphere(radius=1.0, n_theta=8, n_phi=12)
    m = rc.Inertial([0.9, 0.0, 0.0], a=[0.0, 3.0, 0.0])
    times = [-5.0, 0.0, 5.0]
    fig = rcp.snapshots(mesh, m, times, plane=None)         # one 3D scene, every time
    seen = [t for t in fig.data if t.meta["kind"] == "seen"]
    meas = [t for t in fig.data if t.meta["kind"] == "measured"]
    assert len(seen) == len(meas) == 3
    for tr, mt, t in zip(seen, meas, times, strict=True):
        am = rc.apparent(mesh, m, t)
        assert tr.meta["t_obs"] == t
        np.testing.assert_array_equal(np.column_stack([tr.x, tr.y, tr.z]), am.vertices)
        np.testing.assert_array_equal(np.column_stack([tr.i, tr.j, tr.k]), mesh.faces)
        np.testing.assert_array_equal(np.column_stack([mt.x, mt.y, mt.z]),
                                      m.position(mesh.vertices, t))
    # independent check of two vertices by 50-digit bisection
    for k in (0, 40):
        _, x_ref = inertial_emission_mp([0.9, 0, 0], [0, 3, 0], mesh.vertices[k], 5.0)
        np.testing.assert_allclose([seen[2].x[k], seen[2].y[k], seen[2].z[k]], x_ref,
                                   atol=1e-12)
    # one scene whose ranges hold every body, and a label per time
    assert sum(1 for k in fig.layout if k.startswith("scene")) == 1
    labels = [t.text[0] for t in fig.data if t.meta["kind"] == "label"]
    assert labels == ["t_obs = -5 s", "t_obs = 0 s", "t_obs = 5 s"]
    for ax, col in ((fig.layout.scene.xaxis, 0), (fig.layout.scene.yaxis, 1)):
        for tr in seen:
            v = np.asarray(tr.x if col == 0 else tr.y, dtype=float)
            assert ax.range[0] <= v.min() and v.max() <= ax.range[1]


def test_snapshots_2d_strip_has_fixed_equal_axes_and_the_outline_of_the_projection():
    mesh = shapes.sphere(radius=1.0, n_theta=16, n_phi=32)
    m = rc.Inertial([0.8, 0.0, 0.0], a=[0.0, 3.0, 0.0])
    times = [-4.0, 0.0, 4.0]
    fig = rcp.snapshots(mesh, m, times)
    assert fig.layout.meta["plane"] == "xy"         # the plane of the motion and the sight line
    axes = [fig.layout[f"xaxis{'' if k == 0 else k + 1}"] for k in range(3)]
    yaxes = [fig.layout[f"yaxis{'' if k == 0 else k + 1}"] for k in range(3)]
    assert all(a.range == axes[0].range for a in axes)           # fixed across the strip
    assert all(a.range == yaxes[0].range for a in yaxes)
    # equal scale: data units per pixel equal in x and y (the domains are in pixels)
    w = fig.layout.width - fig.layout.margin.l - fig.layout.margin.r
    h = fig.layout.height - fig.layout.margin.t - fig.layout.margin.b
    for xa, ya in zip(axes, yaxes, strict=True):
        px_x = (xa.domain[1] - xa.domain[0]) * w
        px_y = (ya.domain[1] - ya.domain[0]) * h
        assert px_x >= 350
        ux = (xa.range[1] - xa.range[0]) / px_x
        uy = (ya.range[1] - ya.range[0]) / px_y
        assert ux == pytest.approx(uy, rel=0.01)
    seen = [t for t in fig.data if t.meta["kind"] == "seen"]
    for tr, t in zip(seen, times, strict=True):
        v = rc.apparent(mesh, m, t).vertices[:, :2]
        x, y = np.asarray(tr.x, dtype=float), np.asarray(tr.y, dtype=float)
        ok = np.isfinite(x)
        # the outline reaches the extremes of the projected apparent vertices ...
        np.testing.assert_allclose([x[ok].min(), x[ok].max(), y[ok].min(), y[ok].max()],
                                   [v[:, 0].min(), v[:, 0].max(), v[:, 1].min(),
                                    v[:, 1].max()], atol=1e-12)
        # ... and every outline point is a projected apparent vertex
        d = np.min(np.hypot(x[ok, None] - v[None, :, 0], y[ok, None] - v[None, :, 1]), axis=1)
        assert d.max() < 1e-12


def test_snapshots_view_plane_follows_the_motion():
    cow_like = shapes.Mesh(shapes.cube(1.0).vertices * [2.0, 0.6, 1.0], shapes.cube(1.0).faces)
    down = rc.Inertial([0.0, 0.0, -0.95])
    assert rcp.snapshots(cow_like, down, [0.0]).layout.meta["plane"] == "xz"
    side = rc.Inertial([0.0, 0.9, 0.0], a=[0.0, 0.0, 5.0])
    assert rcp.snapshots(cow_like, side, [0.0]).layout.meta["plane"] == "yz"


def test_snapshots_plane_view_of_a_line_fig12():
    beta, x_obs = 0.6, 5.0
    line = shapes.line_segment([0, 0, -10], [0, 0, 10], n=41)
    fig = rcp.snapshots(line, rc.Inertial([beta, 0, 0]), [x_obs], plane="xz")
    seen = next(t for t in fig.data if t.meta["kind"] == "seen")
    x, z = np.asarray(seen.x, dtype=float), np.asarray(seen.y, dtype=float)
    ok = np.isfinite(x)
    # eq. (23) (erratum 15): x = beta (x_obs - sqrt(x_obs^2 b^2 + z^2 (1 - b^2))) / (1 - b^2)
    b2 = beta**2
    ref = beta * (x_obs - np.sqrt(x_obs**2 * b2 + z[ok] ** 2 * (1 - b2))) / (1 - b2)
    np.testing.assert_allclose(x[ok], ref, atol=1e-12)
    assert fig.layout.xaxis.title.text == "x (light-seconds)"
    assert fig.layout.yaxis.title.text == "z (light-seconds)"


def test_snapshots_invisible_vertices_are_dropped():
    m = rc.BornRigid(0.5)
    mesh = shapes.sphere(radius=1.0, n_theta=6, n_phi=8)
    fig = rcp.snapshots(mesh, m, [-3.0, 1.0], measured=False, plane=None)
    seen = [t for t in fig.data if t.meta["kind"] == "seen"]
    assert len(seen[0].x) == 0                    # before the horizon: nothing
    am = rc.apparent(mesh, m, 1.0)
    np.testing.assert_array_equal(seen[1].x, am.vertices[:, 0])


def test_snapshots_bad_input():
    with pytest.raises(ValueError, match="plane"):
        rcp.snapshots(shapes.circle(), rc.Inertial([0.5, 0, 0]), [0.0], plane="xw")
    with pytest.raises(ValueError, match="t_obs"):
        rcp.snapshots(shapes.circle(), rc.Inertial([0.5, 0, 0]), [])


# --------------------------------------------------------------------------- Doppler map
def test_doppler_map_580nm_yellow_and_300nm_black():
    s = shapes.sphere(n_theta=6, n_phi=8)
    rest = rc.Inertial([0.0, 0.0, 0.0], a=[0, 5, 0])
    fig = rcp.doppler_map(s, rest, 0.0, lambda_source=580.0)
    cols = parse_rgb(_trace(fig, "seen (Doppler colour)").vertexcolor)
    r, g, b = cols.mean(axis=0)
    assert np.ptp(cols, axis=0).max() == 0          # one colour
    assert r > 0.9 and g > 0.55 and b < 0.1         # yellow ...
    assert 40 <= _hue_deg((r, g, b)) <= 65          # ... hue between orange and yellow
    black = rcp.doppler_map(s, rest, 0.0, lambda_source=300.0)
    assert set(_trace(black, "seen (Doppler colour)").vertexcolor) == {"#000000"}
    # colour bar: nm, from 300 nm (black) into the infrared
    bar = _trace(fig, "wavelength scale")
    assert bar.marker.cmin == 300.0 and bar.marker.cmax > 780.0
    assert bar.marker.colorscale[0][1] == "#000000"
    assert "nm" in bar.marker.colorbar.title.text


def test_doppler_map_wavelengths_are_lambda_over_D():
    beta, a = 0.6, 0.0
    s = shapes.sphere(radius=1e-3, n_theta=4, n_phi=6)      # a tiny sphere on the x-axis
    m = rc.Inertial([beta, 0, 0], a=[a, 0, 0])
    lam_s = 580.0
    for t_obs, d_ref in [(-1e4, np.sqrt((1 + beta) / (1 - beta))),     # (doppler1)
                         (1e4, np.sqrt((1 - beta) / (1 + beta)))]:
        fig = rcp.doppler_map(s, m, t_obs, lambda_source=lam_s)
        tr = _trace(fig, "seen (Doppler colour)")
        np.testing.assert_allclose(tr.customdata, lam_s / d_ref, rtol=1e-6)
        np.testing.assert_array_equal(parse_rgb(tr.vertexcolor),
                                      parse_rgb(rgb_strings(rc.wavelength_to_srgb(
                                          np.asarray(tr.customdata)))))


def test_doppler_searchlight_brightness_is_D_cubed_normalised():
    d = np.array([0.5, 1.0, 2.0, np.nan])
    c = rcp.doppler_colors(d, lambda_source=580.0, searchlight=True)
    np.testing.assert_allclose(c.brightness[:3], (d[:3] / 2.0) ** 3)
    assert np.isnan(c.brightness[3])
    plain = rcp.doppler_colors(d, lambda_source=580.0)
    np.testing.assert_array_equal(plain.brightness, 1.0)


# --------------------------------------------------------------------------- camera
def _sphere_camera(**kw):
    s = shapes.sphere(radius=1.0, center=(0, 0, 0), n_theta=16, n_phi=24)
    m = rc.Inertial([0.8, 0, 0], a=[0, 5, 0])
    kw.setdefault("size", (48, 40))
    return s, m, rcp.camera_image(s, m, 0.0, **kw)


@pytest.mark.parametrize("projection", ["angular", "pinhole"])
def test_camera_image_is_the_ray_traced_image_on_a_degree_axis(projection):
    from relcourse import render as rr

    s, m, img = _sphere_camera(projection=projection)
    ref = rr.render(rr.Body(s, m, texture=rr.latlong(9, 18)), img.camera, 0.0, size=(48, 40),
                    effects="geometry", background=(16 / 255, 16 / 255, 20 / 255))
    np.testing.assert_array_equal(img.rgb, ref.rgb)
    assert img.image.hit.sum() > 30
    # every hit pixel's direction lands in its own pixel cell of the drawn extent
    x0, x1, y0, y1 = img.extent
    assert x0 == -x1 and y0 == -y1 and (y1 - y0) / (x1 - x0) == pytest.approx(40 / 48)
    ii, jj = np.nonzero(img.image.hit)
    xy = img.to_axis(img.image.direction[ii, jj])
    np.testing.assert_allclose(xy[:, 0], x0 + (jj + 0.5) * (x1 - x0) / 48, atol=1e-9)
    np.testing.assert_allclose(xy[:, 1], y1 - (ii + 0.5) * (y1 - y0) / 40, atol=1e-9)
    # the axis is in degrees: angular = the true angle from the view axis
    if projection == "angular":
        ang = np.degrees(rc.angular_separation(img.image.direction[ii, jj], img.direction))
        np.testing.assert_allclose(np.hypot(xy[:, 0], xy[:, 1]), ang, atol=1e-9)


def test_camera_silhouette_is_a_circle_of_the_right_size_at_rest():
    d, r = 5.0, 1.0
    s = shapes.sphere(radius=r, n_theta=24, n_phi=48)
    img = rcp.camera_image(s, rc.Inertial([0, 0, 0], a=[0, d, 0]), 0.0, silhouette=True,
                           size=(96, 96))
    axis, radius, _ = img.circle_fit
    assert radius == pytest.approx(np.arcsin(r / d), abs=1e-9)
    np.testing.assert_allclose(axis, [0, 1, 0], atol=1e-9)
    # the drawn circle has that angular radius about the view axis (angular projection)
    ring = np.hypot(img.circle[:, 0], img.circle[:, 1])
    np.testing.assert_allclose(ring, np.degrees(np.arcsin(r / d)), atol=1e-6)
    # and the ray-traced outline sits on it, to a pixel
    pix = (img.extent[1] - img.extent[0]) / 96
    h = img.image.hit
    ii, jj = np.nonzero(h & ~(np.roll(h, 1, 0) & np.roll(h, -1, 0) & np.roll(h, 1, 1)
                              & np.roll(h, -1, 1)))
    rr_ = np.hypot(*img.to_axis(img.image.direction[ii, jj]).T)
    assert np.all(np.abs(rr_ - np.degrees(radius)) < 1.2 * pix)
    # moving: still a circle (Penrose; erratum 11)
    _, _, moving = _sphere_camera(silhouette=True)
    assert moving.circle_fit[2] < 1e-9


def test_camera_doppler_and_searchlight_flags_choose_the_effects():
    from relcourse import render as rr

    s, m, img = _sphere_camera(doppler=True, lambda_source=500.0)
    assert img.effects == "doppler"
    ref = rr.render(rr.Body(s, m, texture=rr.latlong(9, 18), emission=rr.Monochromatic(500.0)),
                    img.camera, 0.0, size=(48, 40), effects="doppler",
                    background=(16 / 255, 16 / 255, 20 / 255))
    np.testing.assert_array_equal(img.rgb, ref.rgb)
    _, _, both = _sphere_camera(doppler=True, searchlight=True)
    assert both.effects == "all"
    _, _, chk = _sphere_camera(effects="all", texture="checker")
    h = chk.image.hit
    np.testing.assert_allclose(chk.image.intensity[h], chk.image.doppler[h] ** 4)


def test_camera_view_backends_and_errors():
    s, m, img = _sphere_camera(projection="pinhole")
    f = rcp.camera_view(s, m, 0.0, projection="pinhole", size=(48, 40))
    ax = f.axes[0]
    assert len(ax.images) == 1
    np.testing.assert_allclose(ax.images[0].get_extent(), img.extent)
    np.testing.assert_array_equal(ax.images[0].get_array(), img.rgb)
    pf = rcp.camera_view(s, m, 0.0, backend="plotly", silhouette=True, size=(48, 40))
    assert isinstance(pf, go.Figure)
    assert [t.name for t in pf.data] == ["image", "silhouette", "fitted circle", "view axis"]
    pimg = rcp.camera_image(s, m, 0.0, silhouette=True, size=(48, 40))
    # the image trace is the rendered picture (a PNG, bottom row first) on the image extent
    import base64
    import io

    from PIL import Image

    tr = pf.data[0]
    head, data = tr.source.split(",", 1)
    assert head == "data:image/png;base64"
    with Image.open(io.BytesIO(base64.b64decode(data))) as png:
        shown = np.asarray(png.convert("RGB"))
    np.testing.assert_array_equal(shown[::-1], np.round(pimg.rgb * 255).astype(np.uint8))
    x0, x1, y0, y1 = pimg.extent
    np.testing.assert_allclose([tr.x0 - tr.dx / 2, tr.x0 + 47.5 * tr.dx], [x0, x1])
    np.testing.assert_allclose([tr.y0 - tr.dy / 2, tr.y0 + 39.5 * tr.dy], [y0, y1])
    assert list(pf.layout.xaxis.range) == [x0, x1] and pf.layout.yaxis.scaleanchor == "x"
    np.testing.assert_allclose(pf.data[1].x, pimg.silhouette[:, 0])
    with pytest.raises(ValueError, match="backend"):
        rcp.camera_view(s, m, 0.0, backend="svg")
    with pytest.raises(ValueError, match="projection"):
        rcp.camera_image(s, m, 0.0, projection="fisheye")
    with pytest.raises(ValueError, match="faces"):
        rcp.camera_image(shapes.line_segment([0, 4, 0], [1, 4, 0]), m, 0.0)
    with pytest.raises(ValueError, match="texture"):
        rcp.camera_image(s, m, 0.0, texture="marble")


def test_camera_nothing_visible_is_a_clear_error():
    with pytest.raises(ValueError, match=r"not visible|no point"):
        rcp.camera_image(shapes.sphere(n_theta=4, n_phi=6), rc.BornRigid(0.5), -5.0)


# --------------------------------------------------------------------------- curves
def test_apparent_length_curve_rod_fig11():
    beta = 0.6
    g = 1 / np.sqrt(1 - beta**2)
    fig = rcp.apparent_length_curve(rc.Inertial([beta, 0, 0]), [0, 0, 0], [1, 0, 0],
                                    [-1e7, -1e6, 1e6, 1e7])
    l_app, l_meas = fig.axes[0].lines[0].get_ydata(), fig.axes[0].lines[1].get_ydata()
    # eq. (22) / erratum 14: (1/gamma)/(1 -+ beta) far before / after
    np.testing.assert_allclose(l_app, [1 / g / (1 - beta)] * 2 + [1 / g / (1 + beta)] * 2,
                               rtol=1e-9)
    # measured = difference of two lab positions ~1e7: float64 keeps ~1e-9 of it
    np.testing.assert_allclose(l_meas, 1 / g, rtol=1e-8)


def test_apparent_speed_curve_eq25():
    beta = 0.8
    t = np.array([-3.0, -1.0, 1.0, 3.0])
    fig = rcp.apparent_speed_curve(rc.Inertial([beta, 0, 0]), [0, 0, 0], t, component="x")
    v = fig.axes[0].lines[0].get_ydata()
    np.testing.assert_allclose(v, np.where(t < 0, beta / (1 - beta), beta / (1 + beta)))
    assert any(ln.get_label().startswith("speed of light") for ln in fig.axes[0].lines)
    with pytest.raises(ValueError, match="component"):
        rcp.apparent_speed_curve(rc.Inertial([beta, 0, 0]), [0, 0, 0], t, component="w")


def test_wavelength_curve_limits_doppler1():
    beta, lam = 0.6, 580.0
    fig = rcp.wavelength_curve(rc.Inertial([beta, 0, 0]), [0, 0, 1.0], [-1e9, 1e9],
                               lambda_source=lam)
    y = next(ln for ln in fig.axes[0].lines if ln.get_label().startswith("received"))
    np.testing.assert_allclose(y.get_ydata(), [lam * np.sqrt((1 - beta) / (1 + beta)),
                                               lam * np.sqrt((1 + beta) / (1 - beta))],
                               rtol=1e-9)
    with pytest.raises(ValueError, match="t_obs"):
        rcp.wavelength_curve(rc.Inertial([beta, 0, 0]), [0, 0, 0], [1.0])


# --------------------------------------------------------------------------- animation
def test_animate_gif_and_mp4(tmp_path):
    from PIL import Image

    mesh = shapes.circle(n=24)
    m = rc.Inertial([0.9, 0, 0], a=[0, 2, 0])
    times = np.linspace(-3, 3, 4)
    gif = rcp.animate(mesh, m, times, tmp_path / "c.gif", figsize=(2, 2), dpi=40,
                      progress=False)
    with Image.open(gif) as im:
        assert im.n_frames == 4 and im.size == (80, 80)
    mp4 = rcp.animate(shapes.sphere(n_theta=6, n_phi=8, center=(0, 4, 0)), m, times,
                      tmp_path / "c.mp4", kind="camera", figsize=(2, 2), dpi=40,
                      progress=False)
    assert mp4.stat().st_size > 0
    with pytest.raises(ValueError, match="path"):
        rcp.animate(mesh, m, times, tmp_path / "c.avi", progress=False)


def test_animate_mp4_without_ffmpeg_names_the_fix(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)
    with pytest.raises(RuntimeError, match="imageio-ffmpeg"):
        rcp.animate(shapes.circle(n=8), rc.Inertial([0.5, 0, 0]), [0.0], tmp_path / "x.mp4",
                    progress=False)


def test_render_frames_frames_follow_the_core():
    calls = []

    def draw(ax, k):
        calls.append(k)
        ax.plot([0, 1], [0, k])

    fr = rcp.render_frames(None, None, [0.0, 1.0, 2.0], kind=draw, figsize=(1, 1), dpi=20,
                           progress=False)
    assert calls == [0, 1, 2] and len(fr) == 3 and fr[0].shape == (20, 20, 3)


# --------------------------------------------------------------------------- renderers
def test_use_book_renderer_html_without_plotlyjs_or_cdn():
    import plotly.io as pio

    old = pio.renderers.default
    try:
        assert rcp.use_book_renderer() == "plotly_mimetype+relcourse_book"
        assert pio.renderers.default == "plotly_mimetype+relcourse_book"
        bundle = pio.renderers["relcourse_book"].to_mimebundle(
            go.Figure(go.Scatter(x=[0, 1], y=[1, 0])).to_dict())
        html = bundle["text/html"]
        assert "Plotly.newPlot" in html
        assert len(html) < 50_000                      # plotly.js (4.8 MB) not inlined
        assert "cdn" not in html.lower() and "mathjax" not in html.lower()
    finally:
        pio.renderers.default = old


def test_notebook_setup_follows_RELCOURSE_BOOK(monkeypatch):
    import plotly.io as pio

    old = pio.renderers.default
    try:
        monkeypatch.delenv("RELCOURSE_BOOK", raising=False)
        pio.renderers.default = "plotly_mimetype"
        assert rcp.notebook_setup() is None
        assert pio.renderers.default == "plotly_mimetype"
        monkeypatch.setenv("RELCOURSE_BOOK", "1")
        rcp.notebook_setup()
        assert pio.renderers.default == "plotly_mimetype+relcourse_book"
    finally:
        pio.renderers.default = old


def test_matplotlib_figures_are_not_registered_with_pyplot():
    code = ("import relcourse as rc, relcourse.plotting as rcp, sys; "
            "rcp.minkowski_diagram(rc.Inertial([0.5, 0, 0]), [[0, 0, 0]]); "
            "print('matplotlib.pyplot' in sys.modules)")
    env = dict(os.environ)
    env.pop("RELCOURSE_BOOK", None)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env=env)
    assert out.stdout.strip() == "False"


def test_notebook_setup_shows_plain_figures_as_png_in_a_kernel(tmp_path, monkeypatch):
    import nbformat
    from nbclient import NotebookClient

    monkeypatch.delenv("RELCOURSE_BOOK", raising=False)
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    nb.cells = [nbformat.v4.new_code_cell(src) for src in (
        "import relcourse as rc, relcourse.plotting as rcp\nrcp.notebook_setup()",
        "rcp.minkowski_diagram(rc.Inertial([0.6, 0, 0]), [[0, 0, 0]], t_obs=[2.0])",
        "import sys; print('matplotlib.pyplot' in sys.modules)",
    )]
    out = NotebookClient(nb, timeout=60, kernel_name="python3",
                         resources={"metadata": {"path": str(tmp_path)}}).execute()
    assert out.cells[0].outputs == []                       # setup prints nothing
    fig_out = out.cells[1].outputs
    assert len(fig_out) == 1 and "image/png" in fig_out[0]["data"]   # shown once, as PNG
    assert out.cells[2].outputs[0]["text"].strip() == "False"        # pyplot never loaded


# --------------------------------------------------------------------------- equal scale
def _units_per_px(ax):
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(ax.figure).draw()
    bb = ax.get_window_extent()
    (x0, x1), (t0, t1) = ax.get_xlim(), ax.get_ylim()
    return (x1 - x0) / bb.width, (t1 - t0) / bb.height


@pytest.mark.parametrize("kw", [
    {"t_obs": [2.0, 4.0]},                                         # notebook 01
    {"t_obs": [1.0], "t_range": (-4.0, 6.0), "x_range": (-1.0, 12.0)},
])
def test_minkowski_is_at_equal_scale_and_no_sliver(kw):
    fig = rcp.minkowski_diagram(rc.Inertial([0.9, 0, 0]), [[0, 0, 0]], **kw)
    ax = fig.axes[0]
    ux, ut = _units_per_px(ax)
    assert ux == pytest.approx(ut, rel=0.01)          # light lines at 45 degrees
    bb = ax.get_window_extent()
    assert bb.width >= 350 and bb.height >= 230
    # the legend lies outside the data area
    lb = ax.get_legend().get_window_extent()
    assert lb.x0 >= bb.x1 or lb.y1 <= bb.y0


def test_minkowski_horizons_are_named_and_placed_correctly():
    alpha, v0, x0 = 0.8, 0.4, 1.5
    m = rc.BornRigid(alpha, v0=v0, x0=[x0, 0, 0])
    g = 1 / np.sqrt(1 - v0**2)
    t_p, x_p = -g * v0 / alpha, x0 - g / alpha                     # the pivot, by hand
    fig = rcp.minkowski_diagram(m, [[0, 0, 0], [1.0, 0, 0]], t_obs=[1.0], t_range=(-4, 4))
    ax = fig.axes[0]
    fut = next(ln for ln in ax.lines if ln.get_label().startswith("future horizon"))
    past = next(ln for ln in ax.lines if ln.get_label().startswith("past horizon"))
    xf, tf = fut.get_xdata(), fut.get_ydata()
    np.testing.assert_allclose(tf - t_p, xf - x_p, atol=1e-12)      # t - t_P = x - x_P
    xq, tq = past.get_xdata(), past.get_ydata()
    np.testing.assert_allclose(tq + xq, t_p + x_p, atol=1e-12)      # t + x = t*
    assert np.all(xq >= x_p)                 # the asymptote of the worldlines (x > x_P)
    # the body's worldlines approach the future horizon as t grows and the past one as
    # t falls: the gap shrinks (here for the reference point, sampled by hand)
    for t_far, horizon_x in ((30.0, x_p + (30.0 - t_p)), (-30.0, x_p - (-30.0 - t_p))):
        x_far = float(m.position([0, 0, 0], t_far)[0])
        assert 0 < x_far - horizon_x < 0.1
    # the past horizon sets visibility: nothing is seen before t* = t_P + x_P
    star = next(ln for ln in ax.lines if ln.get_label().startswith("visibility threshold"))
    assert star.get_ydata()[0] == pytest.approx(t_p + x_p)
    assert float(m.first_visible([0, 0, 0])) == pytest.approx(t_p + x_p)
    assert f"{t_p + x_p:.3g}" in past.get_label()


def _crossing(motion, p, x0, t0, slope):
    """The lab time where the line t = t0 + slope (x - x0) meets point p's worldline."""
    tt = np.linspace(t0 - 20, t0 + 20, 400001)
    g = tt - t0 - slope * (motion.position(p, tt)[:, 0] - x0)
    k = int(np.nonzero(np.diff(np.sign(g)))[0][0])
    return tt[k] - g[k] * (tt[k + 1] - tt[k]) / (g[k + 1] - g[k])


def test_born_rigid_simultaneity_lines_are_rest_frames_of_every_point():
    m = rc.BornRigid(0.5)
    pts = [[0, 0, 0], [1.0, 0, 0], [2.0, 0, 0]]
    fig = rcp.minkowski_diagram(m, pts, t_range=(0.0, 6.0), apparent=False, cones=False)
    lines = [ln for ln in fig.axes[0].lines
             if ln.get_color() == "#999999" and len(ln.get_xdata()) == 2]
    assert len(lines) == 3
    for ln in lines:
        (xa, xb), (ta, tb) = ln.get_xdata(), ln.get_ydata()
        assert (xa, ta) == pytest.approx(m.pivot[::-1])             # through the pivot
        slope = (tb - ta) / (xb - xa)
        for p in pts:                 # every point crossed has dx/dt = slope: one frame
            t = _crossing(m, p, xa, ta, slope)
            assert float(m.velocity(p, t)[0]) == pytest.approx(slope, abs=1e-6)


def test_bell_simultaneity_shows_the_ships_not_at_rest_together():
    ships = rc.EqualAcceleration(0.5)
    ends = [[0, 0, 0], [1.0, 0, 0]]
    fig = rcp.minkowski_diagram(ships, ends, t_range=(0.0, 6.0), apparent=False,
                                cones=False)
    lines = [ln for ln in fig.axes[0].lines
             if ln.get_label() == "simultaneous for the rear ship"
             or (ln.get_color() == "#999999" and len(ln.get_xdata()) == 2)]
    assert len(lines) == 3
    for ln in lines:
        (xa, xb), (ta, tb) = ln.get_xdata(), ln.get_ydata()
        v_rear = float(ships.velocity(ends[0], ta)[0])
        assert (tb - ta) / (xb - xa) == pytest.approx(v_rear)      # the rear's frame
        assert float(ships.position(ends[1], tb)[0]) == pytest.approx(xb, abs=1e-3)
        assert float(ships.velocity(ends[1], tb)[0]) > v_rear + 1e-3   # front moves faster


def test_apparent_speed_divergence_uses_a_stated_symlog_axis_fig24():
    m = rc.BornRigid(0.5)                       # fig. 24: seen coming out of its horizon
    t = np.linspace(-1.9, 6.0, 200)
    fig = rcp.apparent_speed_curve(m, [0, 0, 0], t, component="x")
    ax = fig.axes[0]
    assert ax.get_yscale() == "symlog" and "log beyond" in ax.get_ylabel()
    v = ax.lines[0].get_ydata()
    # eq. (39) by hand: d/dt [t^2 a / (2 + 2 t a)] = a t (2 + a t) / (2 (1 + a t)^2)
    a = 0.5
    np.testing.assert_allclose(v, a * t * (2 + a * t) / (2 * (1 + a * t) ** 2), rtol=1e-7,
                               atol=1e-9)
    assert v.min() < -100                      # the divergence at the horizon ...
    lo, hi = ax.get_ylim()
    assert lo <= v.min() and hi >= 1.0         # ... and the part near c both on the axis
    # a bounded curve (fig. 20) stays linear
    lin = rcp.apparent_speed_curve(rc.Inertial([0.9, 0, 0]), [0, 0, 0],
                                   np.linspace(-5, 5, 81), component="x")
    assert lin.axes[0].get_yscale() == "linear"


def test_snapshot_drawer_follow_keeps_the_body_centred_at_one_scale():
    from matplotlib.figure import Figure

    mesh = shapes.sphere(radius=1.0, n_theta=8, n_phi=12)
    m = rc.Inertial([0.9, 0.0, 0.0], a=[0.0, 4.0, 0.0])
    times = np.linspace(-20.0, 20.0, 7)
    draw = rcp.snapshot_drawer(mesh, m, times, plane="xy", frame="follow")
    widths = set()
    for k, t in enumerate(times):
        ax = Figure().subplots()
        draw(ax, k)
        (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
        widths.add((round(x1 - x0, 9), round(y1 - y0, 9)))
        v = rc.apparent(mesh, m, t).vertices
        assert x0 < v[:, 0].min() and v[:, 0].max() < x1      # in view
        c = 0.5 * (min(v[:, 0].min(), m.position(mesh.vertices, t)[:, 0].min())
                   + max(v[:, 0].max(), m.position(mesh.vertices, t)[:, 0].max()))
        assert 0.5 * (x0 + x1) == pytest.approx(c)             # centred on the body
    assert len(widths) == 1                                    # one scale for the film
    with pytest.raises(ValueError, match="frame"):
        rcp.snapshot_drawer(mesh, m, times, frame="zoom")


def test_camera_animation_before_the_horizon_draws_an_explained_empty_sky():
    from matplotlib.figure import Figure

    from relcourse.plotting import animation

    sphere = shapes.sphere(radius=0.5, n_theta=8, n_phi=12)
    m = rc.BornRigid(0.5, x0=[0.0, 3.0, 0.0])
    times = np.array([-3.0, 1.0])
    draw = animation._camera_drawer(sphere, m, times, "auto", {"size": (32, 32)})
    ax = Figure().subplots()
    draw(ax, 0)
    assert not ax.images and "nothing visible yet" in ax.texts[0].get_text()
    ax = Figure().subplots()
    draw(ax, 1)
    assert len(ax.images) == 1
