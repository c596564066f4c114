"""The peer check: relcourse.render draws the same pixels as a plain per-pixel ray tracer.

``benchmarks/peer_raytracer.py`` is the loop-over-pixels, loop-over-triangles Python ray
tracer a student would write for a checkered cube at 0.9c; here both draw a tiny image
and every pixel is compared (the timing comparison is the benchmark's).
"""

import importlib.util
import pathlib

import numpy as np

import relcourse as rc
from relcourse import render as rr

ROOT = pathlib.Path(__file__).resolve().parents[1]


def load_peer():
    spec = importlib.util.spec_from_file_location(
        "peer_raytracer", ROOT / "benchmarks" / "peer_raytracer.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_same_pixels_as_the_peer_ray_tracer():
    peer = load_peer()
    W, H = 36, 24
    ref = peer.render(W, H)
    body = rr.Body((np.array(peer.VERTICES, dtype=float), np.array(peer.FACES)),
                   rc.Inertial(peer.BETA, a=peer.A),
                   texture=rr.checker(peer.PERIOD, colours=peer.COLOURS))
    cam = rc.PinholeCamera([0, 1, 0], up=[0, 0, 1], fov_deg=peer.FOV_DEG)
    img = rr.render(body, cam, peer.T_OBS, size=(W, H), effects="geometry")
    hit = np.array([[p[0] for p in row] for row in ref])
    assert 50 < hit.sum() < W * H
    np.testing.assert_array_equal(img.hit, hit)
    xp = np.array([p[2] for row in ref for p in row if p[0]])
    D = np.array([p[3] for row in ref for p in row if p[0]])
    np.testing.assert_allclose(img.xp[img.hit], xp, atol=1e-12)
    np.testing.assert_allclose(img.doppler[img.hit], D, rtol=1e-12)
    # the checkerboard: the peer paints the texture's sRGB directly, the renderer goes
    # through the rest-frame spectrum and back (effects="geometry"): equal to 1 %
    rgb = np.array([[p[4] for p in row] for row in ref])
    np.testing.assert_allclose(img.rgb, rgb, atol=0.01)
