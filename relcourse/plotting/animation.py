r"""Animations over observation time: GIF (pillow) or MP4 (ffmpeg from imageio-ffmpeg).

:func:`animate` renders one matplotlib frame per :math:`t_{obs}` off-screen (Agg canvas on
a plain ``Figure``: no pyplot, no backend switch) and writes it to the file at once, with
a tqdm progress bar: frames are computed, drawn and written one after the other, so the
memory an animation needs does not grow with its number of frames. Frames are snapshots
of the apparent shape (``kind="snapshot"``), camera images (``kind="camera"``,
:func:`relcourse.plotting.camera_view`) or anything a callable draws.

The axes stay fixed over an animation (``frame="fixed"``), or follow the body at one fixed
scale (``frame="follow"``). For snapshots the fixed axes are the exact bounding box of every
frame, found by a first pass that computes the apparent positions of all frames in chunks
and keeps only their running minimum and maximum; for the camera the view direction and
the field of view (and a false-colour Doppler scale) come from a coarse pass over at most
:data:`COARSE_FRAMES` frames of the apparent body.
"""

__all__ = [
    "COARSE_FRAMES",
    "FRAMES",
    "animate",
    "iter_frames",
    "render_frames",
    "snapshot_drawer",
]

import gc
import pathlib

import numpy as np

from ..errors import check_finite
from ._common import as_body
from ._style import COLORS, axis_label, fmt_time, legend_outside

_PLANES = {"xy": (0, 1), "xz": (0, 2), "yz": (1, 2)}
_KINDS = ("snapshot", "camera")
#: How an animation frames the body: fixed axes / view, or following the body.
FRAMES = ("fixed", "follow")
#: Frames sampled to fix the axes of a camera animation (angular projection).
COARSE_FRAMES = 33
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


def snapshot_drawer(mesh, motion, times, plane="xy", measured=True, method="auto",
                    frame="fixed"):
    """A function ``draw(ax, k)`` that draws frame ``k`` (time ``times[k]``), shared limits.

    ``frame="fixed"``: the limits are the bounding box of every frame and the observer
    (computed once, in chunks), the same for every frame. ``frame="follow"``: every frame
    is centred on the body, with one common size (the largest frame's), so the body stays
    in view and sizes still compare. Each frame's geometry is computed when it is drawn.
    The animation and ``relcourse render`` use it, so panels and frames share limits.

    Parameters
    ----------
    mesh : relcourse.shapes.Mesh or array_like (N, 3)
    motion : relcourse.Motion
    times : sequence of float
    plane : {"xy", "xz", "yz", "auto"}
        ``"auto"``: the coordinate plane of the motion and the line of sight.
    measured : bool
        Also draw the measured (same lab time) shape, dashed.
    method : {"auto", "exact", "solve"}
    frame : {"fixed", "follow"}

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
    >>> sorted(ln.get_label() for ln in ax.lines)      # seen, measured, observer
    ['measured', 'observer', 'seen']
    """
    from ..shapes import Mesh, apparent
    from ._view import projected_lines, view_plane

    if plane not in (*_PLANES, "auto"):
        raise ValueError(f"plane: must be 'xy', 'xz', 'yz' or 'auto'; got {plane!r}")
    if frame not in FRAMES:
        raise ValueError(f"frame: must be one of {FRAMES}; got {frame!r}")
    xp, body = as_body(mesh, "mesh")
    if body is None:
        body = Mesh(xp)
    times = np.atleast_1d(np.asarray(times, dtype=float)).ravel()
    if plane == "auto":
        plane = view_plane(motion, body.vertices, times)
    i, j = _PLANES[plane]
    lo, hi = _bounds(body, motion, times, measured, method)
    pad = 0.05 * max(float(max(hi[i] - lo[i], hi[j] - lo[j])), 1e-9)
    xlim, ylim = (lo[i] - pad, hi[i] + pad), (lo[j] - pad, hi[j] + pad)
    half = None
    if frame == "follow":
        half = _follow_half(body, motion, times, measured, method, (i, j))

    def draw(ax, k):
        t = float(times[k])
        seen = np.asarray(apparent(body, motion, t, method=method).vertices)
        meas = np.asarray(motion.position(body.vertices, t)) if measured else None
        for pts, col, lw, ls, label in [(meas, COLORS["measured"], 1.4, "--", "measured"),
                                        (seen, COLORS["apparent"], 2.2, "-", "seen")]:
            if pts is None:
                continue
            x, y, mode = projected_lines(pts, body, (i, j))
            if mode == "markers":
                ax.plot(x, y, "o", color=col, label=label, ms=5)
            else:
                ax.plot(x, y, ls, color=col, lw=lw, label=label)
        ax.plot([0], [0], "D", color=COLORS["observer"], label="observer", ls="none")
        if half is None:
            ax.set_xlim(*xlim)
            ax.set_ylim(*ylim)
        else:
            c = _centre(seen, meas, (i, j))
            ax.set_xlim(c[0] - half[0], c[0] + half[0])
            ax.set_ylim(c[1] - half[1], c[1] + half[1])
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlabel(axis_label("xyz"[i]))
        ax.set_ylabel(axis_label("xyz"[j]))
        ax.set_title(fmt_time(t))
        legend_outside(ax, "right")

    draw.plane = plane
    return draw


def _centre(seen, meas, dims):
    pts = [p[:, list(dims)] for p in (seen, meas) if p is not None]
    pts = np.concatenate(pts)
    pts = pts[np.isfinite(pts).all(axis=1)]
    if len(pts) == 0:
        return np.zeros(2)
    return 0.5 * (pts.min(axis=0) + pts.max(axis=0))


def _follow_half(body, motion, times, measured, method, dims):
    """Half-widths of a view that follows the body: the largest frame's, padded."""
    from ..appearance import apparent_position

    xp = np.asarray(body.vertices, dtype=float)
    big = np.zeros(2)
    for k in _coarse(times, 4 * COARSE_FRAMES):
        t = float(times[k])
        parts = [np.asarray(apparent_position(motion, xp, t, method=method))]
        if measured:
            parts.append(np.asarray(motion.position(xp, t)))
        pts = np.concatenate(parts)[:, list(dims)]
        pts = pts[np.isfinite(pts).all(axis=1)]
        if len(pts):
            big = np.maximum(big, pts.max(axis=0) - pts.min(axis=0))
    size = max(float(big.max()), 1e-9)
    return 0.55 * np.maximum(big, 0.25 * size) + 0.05 * size



def _film_target(path, fps):
    """``(path, suffix, fps)`` of a film to write, checked: .gif or .mp4, fps > 0."""
    path = pathlib.Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise ValueError(f"path: must end in .gif or .mp4; got {path.name!r}")
    fps = float(fps)
    if not (np.isfinite(fps) and fps > 0):
        raise ValueError(f"fps: must be > 0; got {fps!r}")
    return path, suffix, fps

def _coarse(times, at_most=COARSE_FRAMES):
    """At most ``at_most`` indices of ``times``, evenly spread, first and last included."""
    n = len(times)
    return np.unique(np.linspace(0, n - 1, min(n, at_most)).round().astype(int))


def _sky_extent(mesh, motion, t, direction, method):
    """Angular radius (deg) of the apparent body about ``direction`` (None: nothing seen)
    and the direction of its apparent centre."""
    from ..optics import angular_separation, sky_direction
    from ..shapes import apparent

    v = np.asarray(apparent(mesh, motion, float(t), method=method).vertices, dtype=float)
    v = v[np.isfinite(v).all(axis=1)]
    if len(v) == 0:
        return None, None
    centre = sky_direction(v).mean(axis=0)
    axis = centre if direction is None else np.asarray(direction, dtype=float)
    return float(np.degrees(np.max(angular_separation(v, axis)))), centre


def _camera_drawer(mesh, motion, times, method, kwargs, frame="fixed"):
    """``draw(ax, k)`` for camera frames, the view fixed over the animation (or following
    the body), with one field of view, and for false colour one Doppler scale.

    ``kwargs["direction"]`` may be one direction or one per frame (N, 3).
    """
    from ..shapes import Mesh
    from .camera import camera_view

    if frame not in FRAMES:
        raise ValueError(f"frame: must be one of {FRAMES}; got {frame!r}")
    xp, body = as_body(mesh, "mesh")
    if body is None:
        body = Mesh(xp)
    kw = dict(kwargs)
    given = kw.pop("direction", None)
    per_frame = None
    if given is not None:
        d = np.asarray(given, dtype=float)
        if d.ndim == 2:
            if d.shape != (len(times), 3):
                raise ValueError(f"direction: one per frame must have shape ({len(times)}, 3); "
                                 f"got {d.shape}")
            per_frame = d
        else:
            per_frame = np.broadcast_to(d, (len(times), 3))
    sample = _coarse(times)
    fixed_dir = None
    if per_frame is None and frame == "fixed":
        cents = [c for c in (_sky_extent(body, motion, times[k], None, method)[1]
                             for k in sample) if c is not None]
        if cents:
            fixed_dir = np.mean(cents, axis=0)
            if np.linalg.norm(fixed_dir) < 1e-9:
                fixed_dir = cents[len(cents) // 2]
    if kw.get("fov_deg") is None:
        ext = []
        for k in sample:
            axis = (per_frame[k] if per_frame is not None else fixed_dir)
            r, _ = _sky_extent(body, motion, times[k], axis, method)
            if r is not None:
                ext.append(r)
        kw["fov_deg"] = float(np.clip(2.3 * max(ext), 1.0, 150.0)) if ext else 60.0
    if kw.get("colour") == "false" and kw.get("doppler_range") is None:
        from ..shapes import apparent
        from ._style import doppler_norm_limits

        ds = [np.asarray(apparent(body, motion, float(times[k]), method=method).doppler)
              for k in sample]
        kw["doppler_range"] = doppler_norm_limits(np.concatenate(ds))

    def draw(ax, k):
        t = float(times[k])
        d = per_frame[k] if per_frame is not None else fixed_dir
        try:
            camera_view(body, motion, t, method=method, ax=ax, direction=d, **kw)
        except ValueError as err:
            if "visible" not in str(err):
                raise
            _empty_sky(ax, t, kw, err)

    return draw


def _empty_sky(ax, t, kw, err):
    """A frame before any light of the body arrives: the dark sky and a note."""
    from .camera import _SKY

    half = float(kw.get("fov_deg") or 60.0) / 2
    ax.set_facecolor(_SKY)
    ax.set_xlim(-half, half)
    ax.set_ylim(-half, half)
    ax.set_aspect("equal")
    msg = str(err).split("(", 1)[-1].rstrip(")") if "(" in str(err) else ""
    ax.text(0.5, 0.5, "nothing visible yet" + (f"\n({msg})" if msg else ""),
            transform=ax.transAxes, ha="center", va="center", color="white")
    ax.set_title(f"Camera, {fmt_time(t)}")


def _times(t_obs):
    times = np.atleast_1d(check_finite("t_obs", t_obs)).astype(float).ravel()
    if times.size == 0:
        raise ValueError("t_obs: need at least one observation time")
    return times


def _drawer(mesh, motion, times, kind, plane, measured, method, kwargs, frame="fixed"):
    if callable(kind):
        return kind
    if kind == "snapshot":
        return snapshot_drawer(mesh, motion, times, plane, measured, method, frame)
    if kind == "camera":
        return _camera_drawer(mesh, motion, times, method, kwargs, frame)
    raise ValueError(f"kind: must be one of {_KINDS} or a callable draw(ax, k); got {kind!r}")


def iter_frames(mesh, motion, t_obs, *, kind="snapshot", plane="xy", measured=True,
                figsize=(6.0, 4.5), dpi=100, progress=True, method="auto", frame="fixed",
                **kwargs):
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
    draw = _drawer(mesh, motion, times, kind, plane, measured, method, kwargs, frame)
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
                  figsize=(6.0, 4.5), dpi=100, progress=True, method="auto", frame="fixed",
                  **kwargs):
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
                            frame=frame, **kwargs))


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
            figsize=(6.0, 4.5), dpi=100, progress=True, method="auto", frame="fixed",
            **kwargs):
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
    plane : {"xy", "xz", "yz", "auto"}
    measured : bool
    figsize, dpi
        Frame size: ``figsize * dpi`` pixels exactly.
    frame : {"fixed", "follow"}
        ``"fixed"``: the axes (or the camera's view direction and field of view) stay
        fixed over the whole animation; ``"follow"``: every frame is centred on the body
        (the camera turns to it), at one fixed scale.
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
    path, suffix, fps = _film_target(path, fps)
    if plane not in (*_PLANES, "auto"):
        raise ValueError(f"plane: must be 'xy', 'xz', 'yz' or 'auto'; got {plane!r}")
    if frame not in FRAMES:
        raise ValueError(f"frame: must be one of {FRAMES}; got {frame!r}")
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
                         figsize=figsize, dpi=dpi, progress=progress, method=method,
                         frame=frame, **kwargs)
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
