"""Animations stream frame by frame (relcourse.plotting.animation, ``relcourse render``).

- The GIF writer streams: the file decodes to the frames drawn, with the requested delay
  and looping; the frames are drawn lazily, one at a time.
- Memory does not grow with the number of frames: at most two frames are alive at once.
- The axes are fixed over an animation and contain every frame: the snapshot bounds are
  the exact bounding box of all frames (checked against apparent positions computed here
  frame by frame) whatever the chunk size; the camera's angular axes contain every frame.
"""

import weakref

import numpy as np
import pytest
from matplotlib.figure import Figure
from PIL import Image, ImageSequence

import relcourse as rc
import relcourse.plotting as rcp
from relcourse import scenes, shapes
from relcourse.plotting import animation

ROD = shapes.line_segment([-1.0, 0, 0], [1.0, 0, 0], n=11)
FAST = rc.Inertial([0.9, 0, 0])


def test_the_gif_is_streamed_and_decodes_to_the_frames(tmp_path):
    times = np.linspace(-3.0, 3.0, 5)
    kw = {"figsize": (3, 2), "dpi": 60, "progress": False}
    out = rcp.animate(ROD, FAST, times, tmp_path / "rod.gif", fps=8, **kw)
    frames = list(rcp.iter_frames(ROD, FAST, times, **kw))
    with Image.open(out) as im:
        assert im.format == "GIF" and im.n_frames == 5 and im.info["loop"] == 0
        decoded = []
        for frame in ImageSequence.Iterator(im):
            assert frame.info["duration"] == 120            # round(100 / 8) hundredths
            decoded.append(np.asarray(frame.convert("RGB"), dtype=float))
    for got, want in zip(decoded, frames, strict=True):
        assert got.shape == want.shape
        assert np.mean(np.abs(got - want)) < 2.0              # 256-colour palette per frame
    # the frames differ (the rod moves): the file is not one frame repeated
    assert np.mean(np.abs(decoded[0] - decoded[-1])) > 1.0


def test_frames_are_drawn_lazily():
    calls = []

    def draw(ax, k):
        calls.append(k)
        ax.plot([0, k], [0, 1])

    frames = rcp.iter_frames(ROD, FAST, np.arange(1000.0), kind=draw, figsize=(2, 2), dpi=20,
                             progress=False)
    first = next(frames)
    assert calls == [0] and first.shape == (40, 40, 3)
    next(frames)
    assert calls == [0, 1]
    frames.close()


@pytest.mark.parametrize("fps, ok", [(50, True), (0.5, True), (51, False), (0.001, False)])
def test_gif_frame_rates(fps, ok, tmp_path):
    args = (ROD, FAST, [0.0, 1.0], tmp_path / "a.gif")
    kw = {"fps": fps, "figsize": (2, 2), "dpi": 20, "progress": False}
    if ok:
        rcp.animate(*args, **kw)
        with Image.open(tmp_path / "a.gif") as im:
            assert im.info["duration"] == 10 * round(100 / fps)
    else:
        with pytest.raises(ValueError, match=r"fps: a GIF frame lasts .* from 0\.0016 to 50"):
            rcp.animate(*args, **kw)
        assert not (tmp_path / "a.gif").exists()


@pytest.mark.parametrize("suffix", [".gif", ".mp4"])
def test_only_the_frame_being_written_is_in_memory(suffix, tmp_path, monkeypatch):
    # Every frame is a new array; a weak reference sees how many are alive at once.
    if suffix == ".mp4":
        imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")
    refs, most = [], [0]
    real = animation.iter_frames

    def spy(*args, **kwargs):
        for frame in real(*args, **kwargs):
            refs.append(weakref.ref(frame))
            most[0] = max(most[0], sum(r() is not None for r in refs))
            yield frame

    monkeypatch.setattr(animation, "iter_frames", spy)
    out = rcp.animate(ROD, FAST, np.linspace(-2.0, 2.0, 30), tmp_path / f"a{suffix}",
                      figsize=(2, 2), dpi=20, progress=False)
    assert most[0] <= 2                      # the frame being written and the next one
    if suffix == ".gif":
        with Image.open(out) as im:
            assert im.n_frames == 30
    else:
        assert imageio_ffmpeg.count_frames_and_secs(str(out))[0] == 30


def _frame_points(mesh, motion, times, measured=True):
    """Every frame's finite apparent (and measured) vertices, computed here one by one."""
    pts = [np.zeros((1, 3))]
    for t in times:
        pts.append(rc.apparent(mesh, motion, float(t)).vertices)
        if measured:
            pts.append(motion.position(mesh.vertices, float(t)))
    pts = np.concatenate(pts)
    return pts[np.isfinite(pts).all(axis=1)]


@pytest.mark.parametrize("name, plane", [("fig05_sphere", "xy"), ("fig29_vertical_line", "xy"),
                                         ("fig17_paraboloid", "xz")])
def test_snapshot_axes_are_fixed_and_hold_every_frame(name, plane):
    s = scenes.get(name)
    mesh = s.mesh()
    times = np.linspace(min(s.t_obs), max(s.t_obs), 23)
    draw = rcp.snapshot_drawer(mesh, s.motion, times, plane=plane)
    limits = set()
    for k in range(len(times)):
        ax = Figure().subplots()
        draw(ax, k)
        limits.add((ax.get_xlim(), ax.get_ylim()))
    assert len(limits) == 1                                   # fixed over the animation
    (x0, x1), (y0, y1) = limits.pop()
    i, j = {"xy": (0, 1), "xz": (0, 2)}[plane]
    pts = _frame_points(mesh, s.motion, times)
    assert pts[:, i].min() >= x0 and pts[:, i].max() <= x1
    assert pts[:, j].min() >= y0 and pts[:, j].max() <= y1
    # and tight: the box of the frames fills the axes but for a small margin
    span = max(x1 - x0, y1 - y0)
    for lo, hi, a, b in ((pts[:, i].min(), pts[:, i].max(), x0, x1),
                         (pts[:, j].min(), pts[:, j].max(), y0, y1)):
        assert lo - a < 0.1 * span and b - hi < 0.1 * span


def test_bounds_do_not_depend_on_the_chunk_size(monkeypatch):
    s = scenes.get("fig05_sphere")
    mesh = s.mesh()
    times = np.linspace(-10.0, 10.0, 37)
    whole = animation._bounds(mesh, s.motion, times, True, "auto")
    monkeypatch.setattr(animation, "_CHUNK_POINTS", 3 * mesh.n_vertices + 1)  # 3 times a chunk
    chunked = animation._bounds(mesh, s.motion, times, True, "auto")
    np.testing.assert_array_equal(whole, chunked)
    pts = _frame_points(mesh, s.motion, times)
    np.testing.assert_allclose(whole, (pts.min(axis=0), pts.max(axis=0)), rtol=0, atol=1e-12)


def test_camera_axes_are_fixed_and_hold_every_frame():
    # a sphere passing the observer at 6 light-seconds (doppler fig. 2 is on the x-axis)
    s = scenes.get("doppler_fig_2_sphere")
    passing = rc.Inertial([0.6, 0.0, 0.0], a=[0.0, 6.0, 0.0])
    times = np.linspace(-10.0, 10.0, 9)
    draw = animation._camera_drawer(s.mesh(), passing, times, "auto",
                                    {"projection": "angular", "size": (48, 48)})
    limits, hits = set(), []
    for k in range(len(times)):
        ax = Figure().subplots()
        draw(ax, k)
        limits.add((ax.get_xlim(), ax.get_ylim()))
        im = ax.images[0]
        hits.append(np.asarray(im.get_array())[..., :3].max(axis=-1) > 0.1)   # the body
    assert len(limits) == 1                              # one view for the whole film
    # and every frame's body lies inside it, clear of the image edges
    for h in hits:
        assert h.any() and not (h[0].any() or h[-1].any() or h[:, 0].any() or h[:, -1].any())


def test_render_frames_still_returns_a_list():
    fr = rcp.render_frames(ROD, FAST, [0.0, 1.0, 2.0], figsize=(2, 2), dpi=20, progress=False)
    assert isinstance(fr, list) and len(fr) == 3 and fr[0].dtype == np.uint8
