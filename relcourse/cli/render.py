r"""``relcourse render``: a preset scene as an image (one panel per t_obs) or an animation.

Images (``.png``, ``.svg``) have one panel per observation time; animations (``.gif``,
``.mp4``) have one frame per time (``--t-obs START STOP --frames N`` or a list of times) and
are streamed to the file frame by frame. The output is written to a temporary file in the
target folder and moved into place when it is complete.

Supported ranges (see :data:`relcourse.cli._args.LIMITS`): ``|t_obs| <= 1e6`` s, at most 12
panels, 2 to 10000 frames, 10 to 600 dpi, 0.1 to 60 frames per second (at most 50 for a
GIF).
"""

__all__ = ["add_parser", "render_times", "run"]

import time

from ._args import LIMITS, CLIError, Integer, Number, OutputFile, Size, atomic_outputs

VIEWS = ("shape", "camera", "doppler")
PLANES = ("xy", "xz", "yz")
IMAGE_SUFFIXES = (".png", ".svg")
ANIMATION_SUFFIXES = (".gif", ".mp4")
DEFAULT_FRAMES = 48
T_OBS = Number(-LIMITS["t_obs"], LIMITS["t_obs"], unit="s")
FRAMES = Integer(2, LIMITS["frames"])
DPI = Integer(*LIMITS["dpi"])
FPS = Number(*LIMITS["fps"])
SIZE = Size(*LIMITS["size"])
EFFECTS = ("geometry", "doppler", "all")
TEXTURES = ("checker", "latlong", "solid")
CAMERA_SIZE = (640, 480)
_GIF_MAX_FPS = 50.0
_FFMPEG_FIX = (
    "writing .mp4 needs ffmpeg: pip install imageio-ffmpeg (or pip install -e '.[video]'), "
    "or write a .gif instead"
)


def add_parser(sub):
    """Register ``relcourse render`` on the subparsers ``sub``."""
    render = sub.add_parser(
        "render", help="render a preset scene to PNG, SVG, GIF or MP4",
        description="Render a scene of relcourse.scenes (see `relcourse scenes`) for slides: "
        "an image with one panel per --t-obs (.png, .svg) or an animation over t_obs (.gif, "
        ".mp4, streamed frame by frame with a progress bar). Views: shape (the apparent "
        "shape, with the measured one faint), camera (what the observer's camera records), "
        "doppler (the camera image in Doppler-shifted colour). Exit codes: 0 written, 1 the "
        "file could not be written (or ffmpeg is missing), 2 bad command line.",
    )
    render.add_argument("scene", help="a preset name, e.g. fig05_sphere")
    render.add_argument(
        "--t-obs", type=T_OBS, nargs="+", metavar="T", default=None,
        help=f"observation times, each {T_OBS.describe()}: one panel each (at most "
        f"{LIMITS['panels']}); for .gif/.mp4 START STOP (with --frames) or a list of frame "
        "times (default: the scene's)")
    render.add_argument("--view", choices=VIEWS, default=None,
                        help="what to draw (default: the scene's view, else shape)")
    render.add_argument("--out", required=True, metavar="FILE",
                        type=OutputFile(IMAGE_SUFFIXES + ANIMATION_SUFFIXES),
                        help="output file: .png, .svg, .gif or .mp4 (in an existing folder)")
    render.add_argument("--plane", choices=PLANES, default="xy",
                        help="coordinate plane of the shape view (default xy)")
    render.add_argument("--no-measured", action="store_true",
                        help="shape view: leave out the faint measured (contracted) shape")
    render.add_argument("--frames", type=FRAMES, default=None, metavar="N",
                        help=f"animations only: frames from START to STOP, {FRAMES.describe()} "
                        f"(default {DEFAULT_FRAMES})")
    render.add_argument("--fps", type=FPS, default=12.0,
                        help=f"animation frames per second, {FPS.describe()}, at most "
                        f"{_GIF_MAX_FPS:g} for a GIF (default 12)")
    render.add_argument("--dpi", type=DPI, default=100,
                        help=f"resolution, {DPI.describe()} (default 100)")
    render.add_argument("--size", type=SIZE, default=None, metavar="WxH",
                        help=f"camera view: image (or frame) size, {SIZE.describe()} "
                        f"(default {CAMERA_SIZE[0]}x{CAMERA_SIZE[1]})")
    render.add_argument("--effects", choices=EFFECTS, default=None,
                        help="camera view: geometry (light delay + aberration), doppler (+ "
                        "colour shift) or all (+ searchlight); default: the scene's, else all")
    render.add_argument("--texture", choices=TEXTURES, default=None,
                        help="camera view: the surface pattern (default: the scene's, else "
                        "latlong for spheres and checker for other bodies)")
    render.add_argument("--quiet", action="store_true", help="no progress bar")
    render.set_defaults(func=run)
    return render


def _scene(name):
    from relcourse import scenes

    try:
        return scenes.get(name)
    except ValueError:
        pass
    known = scenes.names()
    close = scenes.close_matches(name)
    hint = f"; did you mean {', '.join(close)}?" if close else ""
    raise CLIError(
        f"unknown scene {name!r}{hint} (`relcourse scenes` lists all {len(known)})", code=2)


def render_times(args, scene, animated):
    """The observation times to draw: the panels of an image or the frames of an animation.

    Examples
    --------
    >>> from relcourse import scenes
    >>> from relcourse.cli import build_parser
    >>> args = build_parser().parse_args(
    ...     ["render", "fig05_sphere", "--t-obs", "-1e1", "10", "--frames", "5", "--out", "a.gif"])
    >>> render_times(args, scenes.get("fig05_sphere"), animated=True)
    array([-10.,  -5.,   0.,   5.,  10.])
    """
    import numpy as np

    given = args.t_obs
    if animated:
        if given is None:
            lo, hi = min(scene.t_obs), max(scene.t_obs)
            if lo == hi:
                raise CLIError(
                    f"scene {scene.name!r} has one observation time; give --t-obs START STOP",
                    code=2,
                )
            given = [lo, hi]
        if len(given) == 1:
            raise CLIError("an animation needs --t-obs START STOP (or several times)", code=2)
        if len(given) == 2:
            times = np.linspace(given[0], given[1], args.frames or DEFAULT_FRAMES)
        elif args.frames:
            raise CLIError("--frames goes with --t-obs START STOP, not a list of times", code=2)
        elif len(given) > LIMITS["frames"]:
            raise CLIError(f"--t-obs: at most {LIMITS['frames']} frame times; got {len(given)}",
                           code=2)
        else:
            times = np.asarray(given, dtype=float)
    else:
        if args.frames is not None:
            raise CLIError(
                "--frames is for animations (.gif, .mp4); an image has one panel per --t-obs",
                code=2,
            )
        if given is None:
            given = list(scene.t_obs)
            if len(given) > 8:
                raise CLIError(
                    f"scene {scene.name!r} has {len(given)} observation times (a curve); pick "
                    "up to 8 with --t-obs",
                    code=2,
                )
        if len(given) > LIMITS["panels"]:
            raise CLIError(f"--t-obs: at most {LIMITS['panels']} panels in one image; got "
                           f"{len(given)}", code=2)
        times = np.asarray(given, dtype=float)
    bad = np.abs(times) > LIMITS["t_obs"]
    if bad.any():                                   # a scene's own times (the flags are checked)
        raise CLIError(f"scene {scene.name!r}: t_obs = {times[bad][0]:g} s is outside the "
                       f"supported range |t_obs| <= {LIMITS['t_obs']:g} s", code=1)
    return times


def _camera_kwargs(scene, view, times):
    extra = scene.extra
    kw = {
        "projection": extra.get("projection", "angular"),
        "up": extra.get("camera_up"),
        "fov_deg": extra.get("fov_deg"),
    }
    if view == "doppler":
        kw["doppler"] = True
        kw["lambda_source"] = float(extra.get("wavelength_nm", 580.0))
    directions = extra.get("camera_direction")
    per_time = None
    if directions is not None and len(directions) == len(scene.t_obs):
        lookup = dict(zip((float(t) for t in scene.t_obs), directions, strict=True))
        if all(float(t) in lookup for t in times):
            per_time = [lookup[float(t)] for t in times]
    return kw, per_time


def _render_image(scene, view, times, out, plane, measured, dpi):
    from matplotlib.figure import Figure

    import relcourse.plotting as rcp

    mesh, motion = scene.mesh(), scene.motion
    n = len(times)
    cols = n if n <= 6 else 4
    rows = -(-n // cols)
    size = 3.2
    fig = Figure(figsize=(size * cols, size * rows), dpi=dpi, layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False).ravel()
    if view == "shape":
        # One drawing routine with the animation, so every panel shares its limits.
        draw = rcp.snapshot_drawer(mesh, motion, times, plane, measured, "auto")
        for k in range(n):
            draw(axes[k], k)
        # Equal-aspect panels: size the figure to the (common) data box.
        (x0, x1), (y0, y1) = axes[0].get_xlim(), axes[0].get_ylim()
        ratio = min(max(abs(y1 - y0) / max(abs(x1 - x0), 1e-12), 0.3), 2.5)
        fig.set_size_inches(size * cols, (size * ratio + 1.0) * rows)
    else:
        kw, per_time = _camera_kwargs(scene, view, times)
        for k, t in enumerate(times):
            d = per_time[k] if per_time is not None else None
            rcp.camera_view(mesh, motion, float(t), direction=d, ax=axes[k],
                            title=f"t_obs = {float(t):g} s", **kw)
    for ax in axes[n:]:
        ax.set_visible(False)
    what = {"shape": "seen (solid) and measured (faint)", "camera": "camera view",
            "doppler": "camera view in Doppler colour"}[view]
    fig.suptitle(f"{scene.name} ({scene.figure}): {what}", fontsize="medium")
    fig.savefig(out, bbox_inches="tight", format=out.suffix[1:].lower())


def _render_animation(scene, view, times, out, plane, measured, dpi, fps, progress):
    import relcourse.plotting as rcp

    if view == "shape":
        rcp.animate(scene.mesh(), scene.motion, times, out, kind="snapshot", fps=fps,
                    plane=plane, measured=measured, dpi=dpi, progress=progress)
    else:
        kw, _ = _camera_kwargs(scene, view, times)
        rcp.animate(scene.mesh(), scene.motion, times, out, kind="camera", fps=fps, dpi=dpi,
                    progress=progress, figsize=(5.0, 5.0), **kw)


def _render_camera(scene, times, out, args, animated):
    """The ray-traced camera view (relcourse.plotting.camera.camera_frames): one picture of
    --size pixels per time (PNG: panels side by side; SVG: a figure with angle axes), or a
    film streamed frame by frame with one exposure for all frames."""
    from tqdm.auto import tqdm

    from relcourse.plotting import camera as rcam

    frames = rcam.camera_frames(scene, times, size=args.size or CAMERA_SIZE,
                                effects=args.effects, texture=args.texture)
    labels = [f"t_obs = {float(t):.4g} s" for t in times]
    if animated:
        with tqdm(total=len(times), desc="rendering frames", unit="frame",
                  disable=args.quiet) as bar:
            def pictures():
                for im, label in zip(frames, labels, strict=True):
                    yield rcam.label_frame(im.to_pil(), label)
                    bar.update(1)
            rcam.write_frames(pictures(), out, fps=args.fps)
    elif out.suffix.lower() == ".svg":
        rcam.camera_figure(frames, labels).savefig(out, format="svg", bbox_inches="tight")
    else:
        images = list(frames)
        pic = images[0].to_pil() if len(images) == 1 else rcam.camera_panels(images, labels)
        pic.save(out, format="PNG")


def _check_ffmpeg():
    try:
        import imageio_ffmpeg

        imageio_ffmpeg.get_ffmpeg_exe()
    except Exception:  # ImportError, or RuntimeError "No ffmpeg exe could be found"
        raise CLIError(_FFMPEG_FIX, code=1) from None


def run(args):
    """Run ``relcourse render`` (see ``relcourse render --help``)."""
    from relcourse.errors import RelativityError

    scene = _scene(args.scene)
    out = args.out
    suffix = out.suffix.lower()
    view = args.view or (scene.view if scene.view in VIEWS else "shape")
    animated = suffix in ANIMATION_SUFFIXES
    times = render_times(args, scene, animated)
    if animated and suffix == ".gif" and args.fps > _GIF_MAX_FPS:
        raise CLIError(f"argument --fps: a GIF shows at most {_GIF_MAX_FPS:g} frames per "
                       f"second (its delays are whole hundredths of a second); got "
                       f"{args.fps:g}: lower --fps or write an .mp4", code=2)
    if suffix == ".mp4":
        _check_ffmpeg()
    given = [f"--{k}" for k in ("size", "effects", "texture") if getattr(args, k) is not None]
    if given and view != "camera":
        raise CLIError(f"{', '.join(given)}: only for --view camera (the {view} view is "
                       "drawn by matplotlib; see --dpi)", code=2)
    start = time.perf_counter()
    with atomic_outputs([out]) as (tmp,):
        try:
            if view == "camera":
                _render_camera(scene, times, tmp, args, animated)
            elif animated:
                _render_animation(scene, view, times, tmp, args.plane, not args.no_measured,
                                  args.dpi, args.fps, progress=not args.quiet)
            else:
                _render_image(scene, view, times, tmp, args.plane, not args.no_measured,
                              args.dpi)
        except RelativityError as err:
            raise CLIError(f"scene {scene.name!r}: {err}", code=2) from None
        except MemoryError:
            raise CLIError(f"out of memory rendering {scene.name!r}: lower --dpi (or "
                           "--frames)", code=1) from None
        except RuntimeError as err:
            if "ffmpeg" in str(err).lower():
                raise CLIError(_FFMPEG_FIX, code=1) from None
            raise CLIError(f"could not render {scene.name!r}: {err}", code=1) from None
        except (ValueError, TypeError) as err:
            msg = str(err)
            raise CLIError(msg if msg.startswith("scene ") else f"scene {scene.name!r}: {msg}",
                           code=2) from None
    seconds = time.perf_counter() - start
    what = f"{len(times)} frames" if animated else f"{len(times)} panel(s)"
    print(f"relcourse render: wrote {out} ({view} view, {what}, {seconds:.1f} s)")
    return 0
