"""The peer: the plain per-pixel ray tracer a student would write for a moving cube.

A checkered unit cube moves at 0.9c past a pinhole camera at the origin. For every pixel
the student builds the null ray, Lorentz-transforms it into the cube's rest frame, tests
the ray against each of the cube's 12 triangles (Moller-Trumbore), keeps the nearest hit
and paints the checkerboard there; the Doppler factor follows from the ray direction.
Pure Python floats and loops, no numpy: what "a ray tracer in an afternoon" looks like.

``relcourse.render`` must produce the same pixels (tests/test_render_peer.py compares them on
a tiny image) and be much faster (benchmarks/bench_render.py times both on the same image).

Run ``python benchmarks/peer_raytracer.py 64 48`` to time it at 64 x 48 pixels.
"""

import math
import sys
import time

BETA = (0.9, 0.0, 0.0)
A = (0.0, 4.0, 0.0)           # the cube's centre at lab time 0
T_OBS = 4.0                   # its light arrives at right angles around then
FOV_DEG = 60.0
PERIOD = 0.25
COLOURS = ((0.92, 0.92, 0.92), (0.12, 0.12, 0.16))

# a unit cube centred on its reference point: 8 corners, 12 outward triangles
VERTICES = [(x, y, z) for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)]
FACES = [
    (0, 1, 3), (0, 3, 2),      # x = -0.5
    (4, 6, 7), (4, 7, 5),      # x = +0.5
    (0, 4, 5), (0, 5, 1),      # y = -0.5
    (2, 3, 7), (2, 7, 6),      # y = +0.5
    (0, 2, 6), (0, 6, 4),      # z = -0.5
    (1, 5, 7), (1, 7, 3),      # z = +0.5
]


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def boost(t, x, beta):
    """Lorentz boost of the event (t, x) into the frame moving with velocity beta."""
    b2 = dot(beta, beta)
    g = 1.0 / math.sqrt(1.0 - b2)
    bx = dot(beta, x)
    k = (g - 1.0) / b2 * bx if b2 > 0 else 0.0
    tp = g * (t - bx)
    xp = tuple(x[i] + k * beta[i] - g * beta[i] * t for i in range(3))
    return tp, xp


def intersect(o, d, v0, v1, v2):
    """Moller-Trumbore: distance along o + s d to triangle (v0, v1, v2), or None."""
    e1, e2 = sub(v1, v0), sub(v2, v0)
    p = cross(d, e2)
    det = dot(e1, p)
    if det == 0.0:
        return None
    inv = 1.0 / det
    tv = sub(o, v0)
    u = dot(tv, p) * inv
    if u < 0.0 or u > 1.0:
        return None
    q = cross(tv, e1)
    v = dot(d, q) * inv
    if v < 0.0 or u + v > 1.0:
        return None
    s = dot(e2, q) * inv
    return s if s >= 0.0 else None


def checker(p, n):
    k = max(range(3), key=lambda i: abs(n[i]))
    s = sum(math.floor(p[i] / PERIOD) for i in range(3) if i != k)
    return COLOURS[s % 2]


def srgb(c):
    return 12.92 * c if c <= 0.0031308 else 1.055 * c ** (1 / 2.4) - 0.055


def render(width, height):
    """Per pixel: (hit, face, xp, D, srgb colour of the checkerboard); rows top to bottom."""
    g = 1.0 / math.sqrt(1.0 - dot(BETA, BETA))
    tan_half = math.tan(math.radians(FOV_DEG) / 2)
    forward, right, up = (0.0, 1.0, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, 1.0)
    # the observation event and the ray's direction in the cube's rest frame
    _, origin = boost(T_OBS, sub((0.0, 0.0, 0.0), A), BETA)
    normals = []
    for f in FACES:
        v0, v1, v2 = (VERTICES[i] for i in f)
        n = cross(sub(v1, v0), sub(v2, v0))
        ln = math.sqrt(dot(n, n))
        normals.append((n[0] / ln, n[1] / ln, n[2] / ln))
    image = []
    for i in range(height):
        row = []
        v = (1.0 - 2.0 * (i + 0.5) / height) * height / width
        for j in range(width):
            u = 2.0 * (j + 0.5) / width - 1.0
            d = tuple(forward[k] + tan_half * (u * right[k] + v * up[k]) for k in range(3))
            ln = math.sqrt(dot(d, d))
            d = (d[0] / ln, d[1] / ln, d[2] / ln)
            # the ray's 4-velocity (-1, d) per unit light-travel time s, boosted
            _, e = boost(-1.0, d, BETA)
            best, face = None, -1
            for fi, f in enumerate(FACES):
                s = intersect(origin, e, *(VERTICES[k] for k in f))
                if s is not None and (best is None or s < best):
                    best, face = s, fi
            if best is None:
                row.append((False, -1, None, None, (0.0, 0.0, 0.0)))
                continue
            xp = tuple(origin[k] + best * e[k] for k in range(3))
            D = 1.0 / (g * (1.0 + dot(BETA, d)))
            c = checker(xp, normals[face])
            row.append((True, face, xp, D, tuple(srgb(x) for x in c)))
        image.append(row)
    return image


if __name__ == "__main__":
    w, h = (int(a) for a in sys.argv[1:3]) if len(sys.argv) > 2 else (64, 48)
    t0 = time.perf_counter()
    img = render(w, h)
    dt = time.perf_counter() - t0
    hits = sum(p[0] for row in img for p in row)
    print(f"peer ray tracer: {w} x {h} in {dt:.3f} s ({hits} hit pixels, "
          f"{dt / (w * h) * 1e6:.1f} us per pixel)")
