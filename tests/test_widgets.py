"""relcourse.widgets: the pure update functions (physics of every slider position) and the
explorers (one FigureWidget, updated in place), without a browser.

Expected values are independent: the paper's corrected closed forms, 50-digit bisection,
or geometry written out here.
"""

import numpy as np
import plotly.graph_objects as go
import pytest
from reference import inertial_emission_mp

import relcourse as rc
from relcourse import shapes, widgets
from relcourse.plotting._colour import parse_rgb


@pytest.fixture(autouse=True)
def _live_kernel_mode(monkeypatch):
    monkeypatch.delenv("RELCOURSE_BOOK", raising=False)


# --------------------------------------------------------------------------- update_shape
def test_update_shape_seen_equals_rc_apparent_and_bisection():
    p = {"shape": "sphere", "resolution": 8, "speed": 0.8, "azimuth": 30.0,
         "offset_y": 2.0, "t_obs": -1.5}
    d = widgets.update_shape(p)
    beta = 0.8 * np.array([np.cos(np.pi / 6), np.sin(np.pi / 6), 0.0])
    np.testing.assert_allclose(d["motion"].beta, beta, atol=1e-15)
    mesh = shapes.sphere(radius=1.0, n_theta=8, n_phi=8)
    am = rc.apparent(mesh, rc.Inertial(beta, a=[0, 2, 0]), -1.5)
    np.testing.assert_allclose(d["seen"]["vertices"], am.vertices, atol=1e-14)
    np.testing.assert_array_equal(d["seen"]["faces"], mesh.faces)
    np.testing.assert_allclose(d["measured"]["vertices"],
                               rc.Inertial(beta, a=[0, 2, 0]).position(mesh.vertices, -1.5))
    for k in (0, 17, 50):
        _, x_ref = inertial_emission_mp(beta, [0, 2, 0], mesh.vertices[k], -1.5)
        np.testing.assert_allclose(d["seen"]["vertices"][k], x_ref, atol=1e-12)


def test_update_shape_born_rigid_point_is_eq38():
    alpha = 0.5
    for t in (-1.0, 0.5, 3.0):
        d = widgets.update_shape({"shape": "point", "motion": "born rigid", "alpha": alpha,
                                  "offset_y": 0.0, "t_obs": t})
        # eq. (38), erratum 46: x_app = t^2 alpha / (2 + 2 t alpha)
        assert d["seen"]["vertices"][0, 0] == pytest.approx(t**2 * alpha / (2 + 2 * t * alpha),
                                                            abs=1e-12)
    before = widgets.update_shape({"shape": "point", "motion": "born rigid", "alpha": alpha,
                                   "offset_y": 0.0, "t_obs": -2.5})
    assert before["n_visible"] == 0 and "t_obs > -2" in before["status"]


def test_update_shape_refuses_invalid_input():
    with pytest.raises(rc.RelativityError, match="speed"):
        widgets.update_shape({"speed": 1.0})
    with pytest.raises(ValueError, match="unknown key"):
        widgets.update_shape({"sped": 0.5})
    with pytest.raises(ValueError, match="shape"):
        widgets.update_shape({"shape": "blob"})
    # a rigid body longer than 1/alpha behind its reference point
    with pytest.raises(rc.RelativityError, match="1 \\+ alpha"):
        widgets.update_shape({"shape": "rod", "size": 3.0, "motion": "born rigid",
                              "alpha": 0.5})


def test_update_shape_doppler_colours():
    d = widgets.update_shape({"speed": 0.0, "doppler": True, "resolution": 6})
    cols = parse_rgb(d["colors"])
    ref = rc.wavelength_to_srgb([580.0])[0]          # at rest: the source colour
    np.testing.assert_allclose(cols, np.tile(ref, (len(cols), 1)), atol=0.5 / 255)


# --------------------------------------------------------------------------- light cone
def test_update_lightcone_fig2_and_events_on_cone():
    d = widgets.update_lightcone({"shape": "point", "speed": 0.5, "t_obs": 1.0})
    ev = d["event"]
    assert float(ev.t_em[0]) == pytest.approx(2 / 3) and ev.x_em[0, 0] == pytest.approx(1 / 3)
    d = widgets.update_lightcone({"shape": "vertical line", "speed": 0.5, "t_obs": 1.0,
                                  "rays": False})
    pts = next(t for t in d["figure"].data if t.name == "emission events (points)")
    np.testing.assert_allclose(1.0 - np.asarray(pts.z), np.hypot(pts.x, pts.y), atol=1e-12)
    rays = next(t for t in d["figure"].data if t.name == "light rays")
    assert rays.visible is False


# --------------------------------------------------------------------------- Doppler
def test_update_doppler_matches_lambda_over_D():
    beta = 0.6
    d = widgets.update_doppler({"speed": beta, "offset_y": 3.0, "t_obs": -2.0,
                                "resolution": 6})
    am = d["apparent"]
    # independent D = 1 / (gamma (1 - n . beta)), n from the emission point to the observer
    n = -am.vertices / np.linalg.norm(am.vertices, axis=1, keepdims=True)
    D = np.sqrt(1 - beta**2) / (1 - n[:, 0] * beta)
    np.testing.assert_allclose(d["wavelength"], 580.0 / D, rtol=1e-12)
    uv = widgets.update_doppler({"speed": 0.0, "lambda_source": 300.0 + 1e-9,
                                 "resolution": 6})
    assert set(uv["colors"]) == {"#000000"}                  # ultraviolet: black


# --------------------------------------------------------------------------- camera
def test_update_camera_circle_penrose():
    d = widgets.update_camera({"speed": 0.0, "offset_y": 5.0, "resolution": 8})
    _, radius, _ = d["image"].circle_fit
    assert radius == pytest.approx(np.arcsin(1 / 5), abs=1e-9)
    moving = widgets.update_camera({"speed": 0.9, "offset_y": 4.0, "resolution": 8})
    assert moving["image"].circle_fit[2] < 1e-9
    assert "fitted circle" in moving["status"]


def _png(source):
    import base64
    import io

    from PIL import Image

    head, data = source.split(",", 1)
    assert head == "data:image/png;base64"
    with Image.open(io.BytesIO(base64.b64decode(data))) as im:
        return np.asarray(im.convert("RGB"))[::-1]          # stored bottom row first


def test_explore_camera_step_shows_the_ray_traced_image(comms):
    from relcourse import render as rr
    from relcourse.widgets._figure import record_messages
    from relcourse.widgets.latency import _recording_comm

    ex = widgets.explore_camera(resolution=12, image_size=64, speed=0.9, t_obs=-2.0)
    fw = ex.figure
    rec = _recording_comm()
    record_messages(fw, rec)
    assert [t.type for t in fw.data] == ["image", "scatter", "scatter", "scatter"]
    first = _png(fw.data[0].source)
    ex.controls["t_obs"].value = 1.5
    assert ex.n_updates == 1
    # the picture on the figure is the renderer's image of this slider position, made here
    # from the motion and the camera the step used (a globe's grid on the sphere)
    img = ex.data["image"]
    mesh = widgets.body_mesh("sphere", 1.0, 12)
    motion = rc.Inertial([0.9, 0, 0], a=[0, 5, 0])
    body = rr.Body(mesh, motion, texture=rr.latlong(9, 18),
                   emission=rr.Reflectance(light=(-0.35, -1.0, 0.55), ambient=0.45))
    want = rr.render(body, img.camera, 1.5, size=(64, 64), effects="geometry",
                     exposure=img.image.exposure, background=(16 / 255, 16 / 255, 20 / 255))
    shown = _png(fw.data[0].source)
    np.testing.assert_array_equal(shown, np.round(want.rgb * 255).astype(np.uint8))
    assert not np.array_equal(shown, first)                  # the step changed the picture
    # placed on the image's extent, the outline and the fitted circle drawn over it
    tr = fw.data[0]
    e = img.extent
    np.testing.assert_allclose([tr.x0 - tr.dx / 2, tr.x0 + 63.5 * tr.dx], e[:2])
    np.testing.assert_allclose([tr.y0 - tr.dy / 2, tr.y0 + 63.5 * tr.dy], e[2:])
    np.testing.assert_allclose(fw.data[1].x, img.silhouette[:, 0])
    np.testing.assert_allclose(fw.data[2].y, img.circle[:, 1])
    assert list(fw.layout.xaxis.range) == list(e[:2])
    # one small message per step (the PNG, not a JSON array of every pixel)
    assert 0 < rec.bytes_sent < 40_000, rec.bytes_sent
    # the field of view does not follow t_obs: the apparent size does (Terrell, Penrose)
    r0 = ex.data["image"].circle_fit[1]
    ex.controls["t_obs"].value = 20.0
    assert ex.data["image"].fov_deg == img.fov_deg
    far = [np.linalg.norm(rc.apparent_position(motion, [0, 0, 0], t)) for t in (1.5, 20.0)]
    assert far[1] > 1.3 * far[0]                             # seen farther away ...
    assert ex.data["image"].circle_fit[1] < 0.85 * r0        # ... and smaller on the sky


def test_explore_camera_effects_texture_and_one_exposure():
    from relcourse import render as rr

    ex = widgets.explore_camera(resolution=10, image_size=48, speed=0.9, t_obs=5.0)
    expo = rr.spectra.exposure_for([widgets.updates.camera_emission()])
    seen = {}
    for eff in ("geometry", "doppler", "all"):
        ex.controls["effects"].value = eff
        im = ex.data["image"].image
        assert im.effects == eff and im.exposure == expo
        seen[eff] = im.linear[im.hit].sum()
        D = im.doppler[im.hit]
    assert D.max() < 1                                        # receding: redshifted
    assert seen["all"] < seen["geometry"]                     # dimmed by D^4 < 1
    ex.controls["texture"].value = "solid"
    solid = ex.data["image"].rgb[ex.data["image"].image.hit]
    ex.controls["texture"].value = "checker"
    checker = ex.data["image"].rgb[ex.data["image"].image.hit]
    assert len(np.unique(solid.round(3), axis=0)) < len(np.unique(checker.round(3), axis=0))
    with pytest.raises(ValueError, match="texture: must be one of"):
        widgets.update_camera({"texture": "marble"})
    with pytest.raises(ValueError, match="effects: must be one of"):
        widgets.update_camera({"effects": "sparkle"})
    with pytest.raises(ValueError, match="image_size"):
        widgets.update_camera({"image_size": 8})


def test_measure_camera_latency():
    d = widgets.measure_camera_latency(size=32, repeats=2, details=True)
    assert d["size"] == 32 and 0 < d["bytes_per_step"] < 20_000
    assert d["step_s"] > 0 and d["compute_s"] > 0


# --------------------------------------------------------------------------- Born-rigid
def test_update_born_rigid_threshold_limit_and_eq42():
    alpha, v0, L = 0.5, 0.3, 1.0
    d = widgets.update_born_rigid({"alpha": alpha, "v0": v0, "length": L, "t_obs": 5.0})
    assert d["threshold"] == pytest.approx(-np.sqrt((1 + v0) / (1 - v0)) / alpha)  # row 53
    g = 1 / np.sqrt(1 - v0**2)
    assert d["pivot"] == pytest.approx((-g * v0 / alpha, -g / alpha))
    with pytest.raises(rc.RelativityError, match="2/alpha"):
        widgets.update_born_rigid({"alpha": alpha, "length": 4.0})
    early = widgets.update_born_rigid({"alpha": alpha, "t_obs": -2.5})
    assert early["visible"] is False and np.isnan(early["seen"]).all()
    # eq. (42), erratum 54 (valid for x_obs^2 >= l'/alpha - l'^2/4): l' / (1 + x_obs alpha)
    x_obs = 3.0
    d = widgets.update_born_rigid({"alpha": alpha, "v0": 0.0, "length": L, "t_obs": x_obs})
    l_app = d["seen"][2, 0] - d["seen"][0, 0]
    assert l_app == pytest.approx(L / (1 + x_obs * alpha), rel=1e-10)
    # measured: the lab-simultaneous rod is not contracted at rest... it moves at t_obs > 0
    assert d["measured"][2, 0] - d["measured"][0, 0] < L


# --------------------------------------------------------------------------- explorers
@pytest.mark.parametrize("factory", [
    widgets.explore_shape, widgets.explore_lightcone, widgets.explore_doppler,
    widgets.explore_camera, widgets.explore_born_rigid,
])
def test_explorer_updates_one_figurewidget_in_place(factory):
    ex = factory()
    assert isinstance(ex, widgets.Explorer)
    figs = [c for c in ex.children if isinstance(c, go.FigureWidget)]
    assert len(figs) == 1 and figs[0] is ex.figure
    fw = ex.figure
    n_traces = len(fw.data)
    def xs(t):      # (an Image trace has no x: its picture is checked on its own)
        x = getattr(t, "x", None)
        return np.asarray(x if x is not None else [], dtype=float)

    before = [xs(t).copy() for t in fw.data]
    s = ex.controls["t_obs"]
    s.value = min(s.max, s.value + 1.0)
    assert ex.figure is fw and len(fw.data) == n_traces
    assert ex.n_updates == 1
    after = [xs(t) for t in fw.data]
    changed = any(a.shape != b.shape or not np.array_equal(a, b, equal_nan=True)
                  for a, b in zip(before, after, strict=True))
    assert changed, "moving t_obs did not change the figure data"
    # every slider has a unit or a dimensionless marker in its label, and a finite range
    for name, w in ex.controls.items():
        if hasattr(w, "max") and hasattr(w, "min"):
            assert "(" in w.description, (name, w.description)
    if "speed" in ex.controls:
        assert ex.controls["speed"].max < 1


def test_explore_shape_figure_data_equals_update_shape():
    ex = widgets.explore_shape(resolution=8)
    ex.controls["speed"].value = 0.7
    ex.controls["t_obs"].value = 2.0
    d = widgets.update_shape({**ex.params()})
    seen = ex.figure.data[0]
    np.testing.assert_allclose(np.column_stack([seen.x, seen.y, seen.z]),
                               d["seen"]["vertices"])
    ex.controls["measured"].value = False
    assert ex.figure.data[2].visible is False
    ex.controls["shape"].value = "rod"                  # faces -> lines: the other trace
    assert ex.figure.data[0].visible is False and ex.figure.data[1].visible is True


def test_explore_shape_rigid_limit_and_errors_shown_not_raised():
    ex = widgets.explore_shape("rod", motion="born rigid", alpha=0.5)
    ex.controls["size"].value = 2.0                     # rod reaches l = -2: alpha < 0.5
    assert ex.controls["alpha"].max <= 0.5
    assert 1 + ex.controls["alpha"].value * -2.0 > 0
    assert ex.controls["speed"].layout.display == "none"     # inertial sliders hidden
    ex.controls["motion"].value = "inertial"
    assert ex.controls["alpha"].layout.display == "none"
    # a refused input is shown in the status line; the figure keeps its last state
    n, x_before = ex.n_updates, np.asarray(ex.figure.data[1].x, dtype=float).copy()

    def refuse(params):
        raise rc.RelativityError("speed: must be < 1 (test)")

    ex._update = refuse
    assert ex.refresh() is None
    assert "speed: must be &lt; 1 (test)" in ex.status.value
    assert ex.n_updates == n
    np.testing.assert_array_equal(ex.figure.data[1].x, x_before)


def test_explore_shape_from_scene_and_mesh():
    ex = widgets.explore_shape("fig08_new_offset_sphere")
    from relcourse import scenes

    sc = scenes.get("fig08_new_offset_sphere")
    assert ex.controls["speed"].value == pytest.approx(np.linalg.norm(sc.motion.beta))
    assert ex.controls["shape"].value == "custom"
    am = rc.apparent(sc.mesh(), sc.motion, ex.controls["t_obs"].value)
    seen = ex.figure.data[0]
    np.testing.assert_allclose(np.column_stack([seen.x, seen.y, seen.z]),
                               am.vertices[am.visible], atol=1e-12)
    ex2 = widgets.explore_shape(shapes.torus(n_u=8, n_v=6))
    assert ex2.controls["shape"].options == ("custom",)
    with pytest.raises(ValueError, match="scene_or_mesh"):
        widgets.explore_shape(42)


def test_explore_born_rigid_length_slider_follows_alpha():
    ex = widgets.explore_born_rigid()
    ex.controls["alpha"].value = 2.0
    assert ex.controls["length"].max < 2 / 2.0
    assert ex.controls["length"].value <= ex.controls["length"].max
    ex.controls["t_obs"].value = -5.0                      # before the threshold -1/alpha
    assert "not visible" in ex.status.value


def test_book_mode_returns_static_view(monkeypatch):
    from ipywidgets.widgets.widget import _instances

    monkeypatch.setenv("RELCOURSE_BOOK", "1")
    for f in (widgets.explore_shape, widgets.explore_lightcone, widgets.explore_doppler,
              widgets.explore_camera, widgets.explore_born_rigid):
        before = set(_instances)
        v = f()
        assert set(_instances) <= before, "book mode left live widgets (saved widget state)"
        assert isinstance(v, widgets.StaticView)
        b = v._repr_mimebundle_()
        assert "live Jupyter kernel" in b["text/html"] and "Plotly.newPlot" in b["text/html"]
        assert "application/vnd.jupyter.widget-view+json" not in b
        assert len(b["text/html"]) < 2_000_000              # no inlined plotly.js


def test_measure_step_latency():
    d = widgets.measure_step_latency(n=16, repeats=3, details=True)
    assert d["n_vertices"] == 17 * 17
    assert 0 < d["compute_s"] <= d["step_s"] < 1.0
    assert d["bytes_per_step"] > 17 * 17 * 8          # the new x coordinates went out
    # the benchmark size (goal 20 ms); a loose bound so a slow CI machine passes
    assert widgets.measure_step_latency(n=64, repeats=5) < 0.2


# --------------------------------------------------------------------------- the figure's messages
class _RecordingComms:
    """Stands in for the kernel's comms: records every message each widget sends."""

    def __init__(self):
        self.log = []                     # (comm_id, msg_type, data, buffers) in order

    def create(self, **kwargs):
        from comm.base_comm import BaseComm

        log = self.log

        class Recording(BaseComm):
            def publish_msg(self, msg_type, data=None, metadata=None, buffers=None, **keys):
                log.append((self.comm_id, msg_type, data or {}, list(buffers or [])))

        return Recording(**kwargs)

    def of(self, widget):
        return [m for m in self.log if m[0] == widget.comm.comm_id]


@pytest.fixture
def comms(monkeypatch):
    import comm

    rec = _RecordingComms()
    monkeypatch.setattr(comm, "create_comm", rec.create)
    return rec


def _n(value):
    """Length of a serialised array: a binary one ({dtype, shape}) or a list."""
    return value["shape"][0] if isinstance(value, dict) else len(value)


def _independent_key_trace(kind):
    """(trace index, x length) of one trace per explorer, from the pure update function."""
    if kind == "shape":
        d = widgets.update_shape({})
        return 0, len(d["seen"]["vertices"])
    if kind == "lightcone":
        d = widgets.update_lightcone({})
        names = [t.name for t in d["figure"].data]
        i = names.index("emission events (points)")
        return i, int(np.count_nonzero(d["event"].visible))
    if kind == "doppler":
        return 0, len(widgets.update_doppler({})["geometry"]["vertices"])
    if kind == "camera":                 # (trace 0 is the picture; 1 its outline)
        return 1, len(widgets.update_camera({})["image"].silhouette)
    d = widgets.update_born_rigid({})
    return 0, len(d["t"])


EXPLORER_KINDS = {"shape": widgets.explore_shape, "lightcone": widgets.explore_lightcone,
                  "doppler": widgets.explore_doppler, "camera": widgets.explore_camera,
                  "born-rigid": widgets.explore_born_rigid}


@pytest.mark.parametrize("kind", list(EXPLORER_KINDS))
def test_explorer_figure_first_message_holds_every_trace(kind, comms):
    """The browser's first state of the figure is the whole figure (issue 10, item 13)."""
    ex = EXPLORER_KINDS[kind]()
    fw = ex.figure
    assert f"relcourse-explorer-{kind}" in ex._dom_classes
    sent = comms.of(fw)
    assert [m[1] for m in sent] == ["comm_open"], [m[1:3] for m in sent]
    state = sent[0][2]["state"]
    data = state["_widget_data"]
    assert [t.get("name") for t in data] == [t.name for t in fw.data]
    i, n = _independent_key_trace(kind)
    assert _n(data[i]["x"]) == n
    assert state["_widget_layout"]["title"]["text"] == fw.layout.title.text
    # the front end: a small loader, plotly's module as one binary buffer
    from relcourse.widgets._figure import plotly_bundle

    bundle, key = plotly_bundle()
    assert len(state["_esm"]) < 20_000 and "export default" in state["_esm"]
    assert "plotly" in key
    assert state["_bundle_key"] == key
    assert any(bytes(b) == bundle for b in sent[0][3])
    assert len(bundle) > 1_000_000                  # plotly.js is inside
    # the channel is a plain widget model whose comm opened before the figure's
    ch = comms.of(fw._channel)
    assert state["_channel"] == f"IPY_MODEL_{fw._channel.model_id}"
    assert ch[0][1] == "comm_open" and comms.log.index(ch[0]) < comms.log.index(sent[0])
    assert ch[0][2]["state"]["_model_module"] == "@jupyter-widgets/base"
    assert ch[0][2]["state"]["_view_name"] is None


def _py2js(messages):
    return [(m[2]["state"], m[3]) for m in messages
            if m[1] == "comm_msg" and any(k.startswith("_py2js_") and v is not None
                                          for k, v in m[2].get("state", {}).items())]


def test_explorer_figure_edits_reach_a_listening_page_only_and_late_pages_resync(comms):
    ex = widgets.explore_lightcone()
    fw, ch = ex.figure, ex.figure._channel
    ex.controls["t_obs"].value = 2.0                 # no page listens yet: nothing sent
    assert _py2js(comms.of(fw)) == [] and _py2js(comms.of(ch)) == []
    n_before = len(comms.of(ch))
    fw._handle_custom_msg({"relcourse": "listening"}, [])      # the loader subscribed
    resync = _py2js(comms.of(ch)[n_before:])
    assert len(resync) == 1 and set(resync[0][0]) == {"_py2js_update"}
    msg = resync[0][0]["_py2js_update"]
    assert msg["style_traces"] == list(range(len(fw.data)))
    assert msg["layout_data"]["title"]["text"] == fw.layout.title.text
    assert "t_obs = 2 s" in fw.layout.title.text
    xs = msg["style_data"]["x"]
    assert [_n(x) for x in xs] == [len(t.x) for t in fw.data]
    # a prop that a trace does not have is None (plotly.js removes it), never undefined
    kinds = {k: [t.type for t, v in zip(fw.data, vals, strict=True) if v is None]
             for k, vals in msg["style_data"].items()}
    assert "surface" in kinds["mode"] and "scatter3d" not in kinds["mode"]
    assert "_undefined_" not in str(msg)
    # from now on every edit goes out on the channel, none on the figure's own comm
    n_fig, n_ch = len(comms.of(fw)), len(comms.of(ch))
    ex.controls["t_obs"].value = 3.0
    assert _py2js(comms.of(fw)[n_fig:]) == []
    edits = _py2js(comms.of(ch)[n_ch:])
    assert edits and all(set(s) <= {"_py2js_update", "_py2js_restyle", "_py2js_relayout"}
                         for s, _ in edits)
    # a page opened later starts from the initial state: it gets the whole figure again
    n_ch = len(comms.of(ch))
    fw._handle_custom_msg({"relcourse": "listening"}, [])
    assert len(_py2js(comms.of(ch)[n_ch:])) == 1
    fw._handle_custom_msg({"something": "else"}, [])          # other messages: ignored
    assert len(_py2js(comms.of(ch)[n_ch:])) == 1


def test_explorer_figure_never_edited_needs_no_resync(comms):
    ex = widgets.explore_born_rigid()
    ch = ex.figure._channel
    ex.figure._handle_custom_msg({"relcourse": "listening"}, [])
    assert _py2js(comms.of(ch)) == []
    ex.controls["t_obs"].value = 2.0
    assert len(_py2js(comms.of(ch))) >= 1
    ex.figure.close()
    assert ex.figure.comm is None and ch.comm is None


def test_slider_values_put_on_the_step_grid_by_the_browser_recompute_nothing(comms):
    """A drawn slider sends back its value on its step grid (1.0 -> 1.0000000000000002)."""
    ex = widgets.explore_camera()
    fw = ex.figure
    fw._handle_custom_msg({"relcourse": "listening"}, [])
    n = len(comms.of(fw._channel))
    ex.controls["size"].value = 1.0000000000000002
    ex.controls["speed"].value = 0.8000000000000002
    assert ex.n_updates == 0 and len(comms.of(fw._channel)) == n
    ex.controls["speed"].value = 0.81                      # a real move: recomputed, sent
    assert ex.n_updates == 1 and _py2js(comms.of(fw._channel)[n:])


@pytest.mark.parametrize("kind", list(EXPLORER_KINDS))
def test_explorer_messages_are_json_compliant(kind, comms):
    """No NaN or inf in any message of an explorer's figure: a surface's ``z`` (a nested
    list, not a binary buffer) with NaN gaps made the kernel warn "Out of range float values
    are not JSON compliant" into notebooks 02 and 10 (issue 12, item 5's Run-All test)."""
    import json

    kwargs = {"lightcone": {"shape": "rod", "speed": 0.7, "t_obs": -3.0}}.get(kind, {})
    ex = EXPLORER_KINDS[kind](**kwargs)
    fw = ex.figure
    # a page listens, then the student moves the time slider: edits and a resync
    fw._handle_custom_msg({"relcourse": "listening"}, [])
    t = ex.controls["t_obs"]
    t.value = t.min + 0.75 * (t.max - t.min)
    sent = comms.of(fw) + comms.of(fw._channel)
    assert len(sent) >= 2
    for _comm, _msg_type, data, _buffers in sent:
        json.dumps(data, allow_nan=False)          # raises ValueError on NaN or inf
    if kind == "lightcone":                       # the case that warned: a NaN-gapped surface
        z = sent[0][2]["state"]["_widget_data"][1]["z"]
        assert isinstance(z, list) and any(v is None for row in z for v in row)
