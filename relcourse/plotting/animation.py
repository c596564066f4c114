r"""Animations over observation time: GIF (pillow) or MP4 (ffmpeg from imageio-ffmpeg).

:func:`animate` renders one matplotlib frame per :math:`t_{obs}` off-screen (Agg canvas on
a plain ``Figure``: no pyplot, no backend switch) and writes it to the file at once, with
a tqdm progress bar: frames are computed, drawn and written one after the other, so the
memory an animation needs does not grow with its number of frames. Frames are snapshots
of the apparent shape (``kind="snapshot"``), camera images (``kind="camera"``,
:func:`relcourse.plotting.camera_view`) or anything a callable draws.

The axes stay fixed over an animation. For snapshots they are the exact bounding box of
every frame, found by a first pass that computes the apparent positions of all frames in
chunks and keeps only their running minimum and maximum; a camera image fills the
camera's field of view, fixed over the animation (one view direction, and the widest field
of view of a coarse pass over at most :data:`COARSE_FRAMES` frames).
"""

__all__ = ["COARSE_FRAMES", "animate", "iter_frames", "render_frames", "snapshot_drawer"]

import gc
import pathlib

import numpy as np

from ..errors import check_finite
from ._common import as_body, edge_list
from ._style import COLORS, axis_label

_PLANES = {"xy": (0, 1), "xz": (0, 2), "yz": (1, 2)}
_KINDS = ("snapshot", "camera")
# Points per chunk of the bounding-box pass (times x vertices): a few MB at a time.
_CHUNK_POINTS = 200_000
# Frames between two full garbage collections while streaming.
_GC_EVERY = 16


def _bounds(body, motion, times, measured, method):
    """Exact (lo, hi) over every frame's apparent (and measured) vertices, and the observer.

    Computed chunk by chunk: memory is bounded by ``_CHUNK_POINTS``, not the frame count.
    """
    from ..appearance import apparent_position

    xp = np.asarray(body.vertices, dtype=float)
    lo = np.zeros(3)
    hi = np.zeros(3)                       # the observer at the origin is always in view
    step = max(1, _CHUNK_POINTS // max(1, len(xp)))
    for start in range(0, len(times), step):
        t = np.asarray(times[start:start + step], dtype=float)[:, None]
        parts = [np.asarray(apparent_position(motion, xp[None], t, method=method))]
        if measured:
            parts.append(np.asarray(motion.position(xp[None], t)))
        for pts in parts:
            pts = pts.reshape(-1, 3)
            pts = pts[np.isfinite(pts).all(axis=1)]
            if len(pts):
                lo = np.minimum(lo, pts.min(axis=0))
                hi = np.maximum(hi, pts.max(axis=0))
    return lo, hi


def snapshot_drawer(mesh, motion, times, plane="xy", measured=True, method="auto"):
    """A function ``draw(ax, k)`` that draws frame ``k`` (time ``times[k]``), shared limits.

    The limits are the bounding box of every frame and the observer (computed once, in
    chunks); each frame's geometry is computed when it is drawn. The animation and
    ``relcourse render`` use it, so panels and frames share limits.

    Parameters
    ----------
    mesh : relcourse.shapes.Mesh or array_like (N, 3)
    motion : relcourse.Motion
    times : sequence of float
    plane : {"xy", "xz", "yz"}
    measured : bool
        Also draw the measured (same lab time) shape, faintly.
    method : {"auto", "exact", "solve"}

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> import relcourse as rc
    >>> from relcourse import shapes
    >>> from relcourse.plotting import snapshot_drawer
    >>> draw = snapshot_drawer(shapes.line_segment([0, 0, 0], [1, 0, 0], n=5),
    ...                        rc.Inertial([0.6, 0, 0]), [-2.0, 2.0])
    >>> ax = Figure().subplots()
    >>> draw(ax, 0)
    >>> len(ax.collections)                 # measured and seen rods
    2
    """
    from matplotlib.collections import LineCollection

    from ..shapes import Mesh, apparent

    if plane not in _PLANES:
        raise ValueError(f"plane: must be 'xy', 'xz' or 'yz'; got {plane!r}")
    xp, body = as_body(mesh, "mesh")
    if body is None:
        body = Mesh(xp)
    times = np.atleast_1d(np.asarray(times, dtype=float)).ravel()
    i, j = _PLANES[plane]
    lo, hi = _bounds(body, motion, times, measured, method)
    pad = 0.05 * max(float(np.max(hi - lo)), 1.0)
    xlim, ylim = (lo[i] - pad, hi[i] + pad), (lo[j] - pad, hi[j] + pad)
    edges = edge_list(body)

    def draw(ax, k):
        t = float(times[k])
        seen = np.asarray(apparent(body, motion, t, method=method).vertices)
        meas = np.asarray(motion.position(body.vertices, t)) if measured else None
        for pts, col, lw, alpha, label in [(meas, COLORS["measured"], 1.0, 0.5, "measured"),
                                           (seen, COLORS["apparent"], 1.4, 1.0, "seen")]:
            if pts is None:
                continue
            if edges is not None:
                seg = pts[edges][:, :, [i, j]]
                seg = seg[np.isfinite(seg).all(axis=(1, 2))]
                ax.add_collection(LineCollection(seg, colors=col, linewidths=lw, alpha=alpha,
                                                 label=label))
            else:
                ax.plot(pts[:, i], pts[:, j], "o", color=col, alpha=alpha, label=label, ms=4)
        ax.plot([0], [0], "D", color=COLORS["observer"], label="observer")
        ax.set_xlim(*xlim)
        ax.set_ylim(*ylim)
        ax.set_aspect("equal")
        ax.set_xlabel(axis_label("xyz"[i]))
        ax.set_ylabel(axis_label("xyz"[j]))
        ax.set_title(f"Seen at t_obs = {t:.3g} s")
        ax.legend(loc="upper right", fontsize="small")

    return draw


#: Frames sampled to fix the field of view of a camera animation.
COARSE_FRAMES = 33


def _coarse(times):
    """At most COARSE_FRAMES indices of ``times``, evenly spread, first and last included."""
    n = len(times)
    return np.unique(np.linspace(0, n - 1, min(n, COARSE_FRAMES)).round().astype(int))


def _camera_drawer(mesh, motion, times, method, kwargs):
    from .camera import camera_image, camera_view

    kw = dict(kwargs)
    if kw.get("direction") is None:
        mid = camera_image(mesh, motion, float(times[len(times) // 2]), method=method,
                           **{k: v for k, v in kw.items() if k != "direction"})
        kw["direction"] = mid.direction
    if kw.get("fov_deg") is None:
        # One field of view for the whole animation (so the axes stay fixed): the widest
        # that camera_image picks for a coarse sample of the frames (tiny renders).
        geo = {k: v for k, v in kw.items() if k in ("projection", "direction", "up")}
        fovs = []
        for k in _coarse(times):
            try:
                img = camera_image(mesh, motion, float(times[k]), method=method,
                                   size=(8, 8), **geo)
            except ValueError:          # nothing visible yet at this time
                continue
            fovs.append(img.fov_deg)
        if fovs:
            kw["fov_deg"] = max(fovs)
    def draw(ax, k):
        camera_view(mesh, motion, float(times[k]), method=method, ax=ax, **kw)

    return draw


def _times(t_obs):
    times = np.atleast_1d(check_finite("t_obs", t_obs)).astype(float).ravel()
    if times.size == 0:
        raise ValueError("t_obs: need at least one observation time")
    return times


def _drawer(mesh, motion, times, kind, plane, measured, method, kwargs):
    if callable(kind):
        return kind
    if kind == "snapshot":
        return snapshot_drawer(mesh, motion, times, plane, measured, method)
    if kind == "camera":
        return _camera_drawer(mesh, motion, times, method, kwargs)
    raise ValueError(f"kind: must be one of {_KINDS} or a callable draw(ax, k); got {kind!r}")


def iter_frames(mesh, motion, t_obs, *, kind="snapshot", plane="xy", measured=True,
                figsize=(6.0, 4.5), dpi=100, progress=True, method="auto", **kwargs):
    """The frames of :func:`animate`, one RGB array at a time (a generator).

    Each frame is computed and drawn when it is requested, so only one frame is in memory
    at a time. The parameters are those of :func:`animate`.

    Yields
    ------
    numpy.ndarray, (height, width, 3) uint8

    Examples
    --------
    >>> import relcourse as rc
    >>> from relcourse import shapes
    >>> from relcourse.plotting import iter_frames
    >>> frames = iter_frames(shapes.circle(n=16), rc.Inertial([0.5, 0, 0]), [0.0, 1.0],
    ...                      figsize=(2, 2), dpi=50, progress=False)
    >>> next(frames).shape
    (100, 100, 3)
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from tqdm.auto import tqdm

    times = _times(t_obs)
    draw = _drawer(mesh, motion, times, kind, plane, measured, method, kwargs)
    fig = Figure(figsize=figsize, dpi=dpi, layout="constrained")
    canvas = FigureCanvasAgg(fig)
    with tqdm(total=times.size, desc="rendering frames", disable=not progress,
              unit="frame") as bar:
        for k in range(times.size):
            fig.clear()
            ax = fig.add_subplot()
            draw(ax, k)
            canvas.draw()
            yield np.asarray(canvas.buffer_rgba())[..., :3].copy()
            bar.update(1)
            if k % _GC_EVERY == _GC_EVERY - 1:
                # a cleared frame's artists form reference cycles, freed only by the cyclic
                # collector: collect now and then, so memory stays flat (about 40 ms)
                gc.collect()


def render_frames(mesh, motion, t_obs, *, kind="snapshot", plane="xy", measured=True,
                  figsize=(6.0, 4.5), dpi=100, progress=True, method="auto", **kwargs):
    """Render the frames of :func:`animate` as a list of RGB arrays (all in memory).

    For long animations use :func:`iter_frames` (one frame at a time) or :func:`animate`.

    Returns
    -------
    list of numpy.ndarray, each (height, width, 3) uint8

    Examples
    --------
    >>> import relcourse as rc
    >>> from relcourse import shapes
    >>> from relcourse.plotting import render_frames
    >>> fr = render_frames(shapes.circle(n=16), rc.Inertial([0.5, 0, 0]), [0.0, 1.0],
    ...                    figsize=(2, 2), dpi=50, progress=False)
    >>> len(fr), fr[0].shape
    (2, (100, 100, 3))
    """
    return list(iter_frames(mesh, motion, t_obs, kind=kind, plane=plane, measured=measured,
                            figsize=figsize, dpi=dpi, progress=progress, method=method,
                            **kwargs))


class _GifStream:
    """Write a looping GIF frame by frame (each frame with its own 256-colour palette)."""

    def __init__(self, path, delay_cs):
        self.path = path
        self.delay_ms = 10 * int(delay_cs)
        self.file = None

    def __enter__(self):
        self.file = open(self.path, "wb")     # closed in __exit__
        return self

    def write(self, rgb):
        from PIL import GifImagePlugin, Image

        im = Image.fromarray(rgb).convert("P", palette=Image.Palette.ADAPTIVE, colors=256)
        if self.file.tell() == 0:
            header, _ = GifImagePlugin.getheader(im, info={"loop": 0,
                                                           "duration": self.delay_ms})
            self.file.write(b"".join(header))
        for chunk in GifImagePlugin.getdata(im, duration=self.delay_ms,
                                            include_color_table=True):
            self.file.write(chunk)

    def __exit__(self, *exc):
        try:
            if exc[0] is None:
                self.file.write(b";")     # the GIF trailer
        finally:
            self.file.close()
        return False


def _gif_delay(fps):
    """The GIF frame delay in hundredths of a second for ``fps`` (2 to 65535)."""
    delay = round(100.0 / fps)
    if fps > 50.0 or delay > 65535:
        raise ValueError(
            "fps: a GIF frame lasts a whole number of hundredths of a second, from 0.02 s "
            f"to 655 s, so fps must be from 0.0016 to 50; got {fps:g} (use .mp4 for more)"
        )
    return delay


def animate(mesh, motion, t_obs, path, *, kind="snapshot", fps=10, plane="xy", measured=True,
            figsize=(6.0, 4.5), dpi=100, progress=True, method="auto", **kwargs):
    r"""Animate the apparent shape (or the camera image) over the observation times.

    Parameters
    ----------
    mesh : relcourse.shapes.Mesh
    motion : relcourse.Motion
    t_obs : array_like
        Observation times (s), one frame each.
    path : str or pathlib.Path
        Output file, ``.gif`` (pillow) or ``.mp4`` (needs ``imageio-ffmpeg``).
    kind : {"snapshot", "camera"} or callable
        ``"snapshot"``: the apparent shape (and the faint measured shape) in ``plane``;
        ``"camera"``: :func:`relcourse.plotting.camera_view` (extra keyword arguments go to
        it; the view direction and, for the angular projection, the axes are fixed over
        the animation); a callable ``draw(ax, k)`` draws frame k on a matplotlib axes.
    fps : float
        Frames per second, > 0; at most 50 for a GIF (its delays are whole hundredths of
        a second).
    plane : {"xy", "xz", "yz"}
    measured : bool
    figsize, dpi
        Frame size.
    progress : bool
        Show a tqdm progress bar.
    method : {"auto", "exact", "solve"}

    Returns
    -------
    pathlib.Path

    Raises
    ------
    ValueError
        A bad ``path`` suffix, ``fps``, ``kind`` or ``plane``.
    RuntimeError
        For ``.mp4`` when no ffmpeg is available (install ``imageio-ffmpeg``).

    Notes
    -----
    The paper's snapshot series (figs. 5-7, 12, 19, 28-31) as films. Frames are streamed
    to the file: memory does not grow with the number of frames. The file is written in
    place; if drawing fails part-way it is left incomplete (``relcourse render`` writes to
    a temporary file and moves it into place).

    Examples
    --------
    >>> import tempfile, pathlib, relcourse as rc, relcourse.plotting as rcp
    >>> from relcourse import shapes
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "rod.gif"
    >>> p = rcp.animate(shapes.line_segment([-1, 0, 0], [1, 0, 0]), rc.Inertial([0.9, 0, 0]),
    ...                 [-2.0, 0.0, 2.0], out, figsize=(2, 2), dpi=40, progress=False)
    >>> p.suffix, p.stat().st_size > 0
    ('.gif', True)
    """
    path = pathlib.Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise ValueError(f"path: must end in .gif or .mp4; got {path.name!r}")
    fps = float(fps)
    if not (np.isfinite(fps) and fps > 0):
        raise ValueError(f"fps: must be > 0; got {fps!r}")
    if plane not in _PLANES:
        raise ValueError(f"plane: must be 'xy', 'xz' or 'yz'; got {plane!r}")
    if suffix == ".gif":
        delay = _gif_delay(fps)
    else:
        try:
            import imageio_ffmpeg as ffmpeg
        except ImportError:  # pragma: no cover - depends on the environment
            raise RuntimeError(
                "MP4 output needs ffmpeg: pip install imageio-ffmpeg (the relcourse[video] "
                "extra), or save as .gif"
            ) from None
    frames = iter_frames(mesh, motion, t_obs, kind=kind, plane=plane, measured=measured,
                         figsize=figsize, dpi=dpi, progress=progress, method=method, **kwargs)
    first = next(frames)                 # check everything before creating the file
    path.parent.mkdir(parents=True, exist_ok=True)
    if suffix == ".gif":
        with _GifStream(path, delay) as gif:
            gif.write(first)
            del first                    # only the frame being written stays in memory
            for f in frames:
                gif.write(f)
        return path
    h, w = first.shape[:2]
    h2, w2 = h - h % 2, w - w % 2     # yuv420p needs even sizes
    writer = ffmpeg.write_frames(str(path), (w2, h2), fps=fps, codec="libx264",
                                 pix_fmt_out="yuv420p", macro_block_size=1)
    writer.send(None)
    try:
        writer.send(np.ascontiguousarray(first[:h2, :w2]))
        del first
        for f in frames:
            writer.send(np.ascontiguousarray(f[:h2, :w2]))
    finally:
        writer.close()
    return path
