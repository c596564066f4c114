"""Render the book's ray-traced figures: the Terrell-rotated cube and globe at 0.9c.

Run from the repository root (about 20 s)::

    python tools/make_render_images.py                  # writes /tmp/render/*.png
    python tools/make_render_images.py --out book/images

Writes ``terrell_cube_triptych.png`` (a checkered unit cube passing the observer at 0.9c,
rendered with light delay + aberration only, + Doppler colour, + searchlight) and
``terrell_globe.png`` (a globe at 0.9c at three moments, with its rest-frame look for
comparison). Every pixel is exact (relcourse.render); nothing here computes physics.
"""

import argparse
import pathlib

import numpy as np
from matplotlib.figure import Figure

import relcourse as rc
from relcourse import render as rr
from relcourse import shapes

BG = (0.06, 0.06, 0.08)
LIGHT = (-0.35, -1.0, 0.55)          # rest-frame light: from the camera's side, above


def _panel(ax, img, title, half):
    w, h = img.size
    ax.imshow(img.rgb, extent=(-half, half, -half * h / w, half * h / w),
              interpolation="antialiased")
    ax.set_title(title, fontsize=10)
    ax.set_xlabel("angle right (deg)", fontsize=8)
    ax.tick_params(labelsize=7)


def _seen_at(beta, d, angle_deg):
    """t_obs at which the centre of a body moving along x at distance d is seen at
    ``angle_deg`` from the perpendicular (negative: ahead, where it comes from)."""
    x = d * np.tan(np.radians(angle_deg))
    t_em = x / beta - d                    # the centre, at x = beta (d + t), is at x then
    return t_em + np.hypot(x, d)


def cube_triptych(out, size=(300, 270)):
    beta, d = 0.9, 3.0
    m = rc.Inertial([beta, 0, 0], a=[beta * d, d, 0])     # at x = 0 at t = -d
    mesh = shapes.cube(1.0, subdivisions=4)
    tex = rr.checker(0.25, colours=((0.95, 0.80, 0.30), (0.15, 0.30, 0.75)))
    emission = rr.Reflectance(light=LIGHT, ambient=0.45)
    body = rr.Body(mesh, m, texture=tex, emission=emission)
    fov = 40.0
    fig = Figure(figsize=(13.2, 7.0), layout="constrained", facecolor="white")
    axes = fig.subplots(2, 4)
    for row, angle in enumerate((0.0, -30.0)):
        t_obs = _seen_at(beta, d, angle)
        x_app = rc.apparent_position(m, [0, 0, 0], t_obs)
        cam = rr.AngularCamera(x_app, fov_deg=fov)
        imgs = rr.triptych(body, cam, t_obs, size=size, supersample=3, background=BG)
        still = rr.Body(mesh, rc.Inertial([0, 0, 0], a=x_app), texture=tex, emission=emission)
        rest = rr.render(still, cam, t_obs, size=size, supersample=3, background=BG,
                         effects="geometry")
        where = "at right angles" if angle == 0 else f"{abs(angle):g} deg ahead"
        _panel(axes[row, 0], rest, f"seen {where}: the cube at rest", fov / 2)
        D = imgs[0].doppler[imgs[0].hit]
        titles = ["at 0.9c: light delay + aberration",
                  f"+ Doppler colour (D = {D.min():.2f} to {D.max():.2f})",
                  "+ searchlight (brightness x D^4)"]
        for ax, im, t in zip(axes[row, 1:], imgs, titles, strict=True):
            _panel(ax, im, t, fov / 2)
        axes[row, 0].set_ylabel("angle up (deg)", fontsize=8)
    fig.suptitle("A checkered unit cube moving to the right at 0.9c, 3 light-seconds from "
                 "the camera: it looks rotated (its trailing face turns into view), not "
                 "contracted", fontsize=11)
    fig.savefig(out, dpi=80)


def globe(out, size=(240, 240)):
    beta, d = 0.9, 4.0
    m = rc.Inertial([beta, 0, 0], a=[beta * d, d, 0])
    mesh = shapes.sphere(1.0, n_theta=90, n_phi=180)
    tex = rr.latlong(9, 18, colours=((0.12, 0.35, 0.72), (0.35, 0.62, 0.28)),
                     axis=(0, 0, 1), meridian=(0, -1, 0), prime=(0.9, 0.15, 0.1))
    emission = rr.Reflectance(light=LIGHT, ambient=0.5)
    body = rr.Body(mesh, m, texture=tex, emission=emission)
    fig = Figure(figsize=(13.2, 6.8), layout="constrained", facecolor="white")
    axes = fig.subplots(2, 4)
    fov = 40.0
    for col, angle in enumerate((-40.0, 0.0, 35.0)):
        t = _seen_at(beta, d, angle)
        cam = rr.AngularCamera(rc.apparent_position(m, [0, 0, 0], t), fov_deg=fov)
        for row, eff in enumerate(("geometry", "doppler")):
            img = rr.render(body, cam, t, size=size, effects=eff, supersample=3,
                            background=BG)
            where = "at right angles" if angle == 0 else (
                f"{abs(angle):g} deg ahead" if angle < 0 else f"{angle:g} deg behind")
            what = "delay + aberration" if eff == "geometry" else "+ Doppler colour"
            _panel(axes[row, col + 1], img, f"{where}: {what}", fov / 2)
    still = rr.Body(mesh, rc.Inertial([0, 0, 0], a=[0, d, 0]), texture=tex, emission=emission)
    cam0 = rr.AngularCamera([0, 1, 0], fov_deg=fov)
    _panel(axes[0, 0], rr.render(still, cam0, 0.0, size=size, supersample=3, background=BG,
                                 effects="geometry"), "the globe at rest", fov / 2)
    axes[0, 0].set_ylabel("angle up (deg)", fontsize=8)
    axes[1, 0].axis("off")
    axes[1, 0].text(0.02, 0.5, "Every pixel ray traced exactly\n(relcourse.render).\n\n"
                    "Surfaces lit by D65 in their\nrest frame; one exposure for\nall panels "
                    "(white at rest\nis shown white).\n\nRedshifted daylight (D < 1)\n"
                    "leaves the visible band:\nthe receding globe goes dark.",
                    fontsize=9, va="center", transform=axes[1, 0].transAxes)
    fig.suptitle("A globe moving to the right at 0.9c, 4 light-seconds from the camera (red: "
                 "the meridian facing the camera at rest): it turns, and stays round",
                 fontsize=11)
    fig.savefig(out, dpi=80)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="/tmp/render", help="output folder")
    args = ap.parse_args(argv)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    cube_triptych(out / "terrell_cube_triptych.png")
    globe(out / "terrell_globe.png")
    from PIL import Image

    for name in ("terrell_cube_triptych.png", "terrell_globe.png"):
        p = out / name
        with Image.open(p) as im:                    # smaller files, same pixels
            im = im.convert("RGB")
        im.save(p, optimize=True)
        print(f"wrote {p} ({p.stat().st_size / 1024:.0f} KB)")


if __name__ == "__main__":
    main()
