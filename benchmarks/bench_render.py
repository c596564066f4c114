"""relcourse.render benchmark: measured times of the ray-traced camera, and the goals.

Run: ``python benchmarks/bench_render.py`` (about a minute; ``--quick`` for a smoke run).
Every figure is measured here and now, on this machine (named in the output with its load
average): the minimum and the spread (max - min) over ``--repeats`` runs, wall-clock and
process CPU time. The goals of issue 11 are printed beside them; the exit code is 0 either
way (speed goals live in benchmarks, not in timed tests).

Scenes:

- a 20k-triangle sphere with a latitude-longitude texture moving at 0.9c, Doppler colour
  and searchlight (``effects="all"``), 512 x 512 and 256 x 256;
- the same sphere Born-rigid (alpha = 0.3, v0 = 0.9), timed alternately with the inertial
  one so that both see the same background load;
- memory at 1024 x 1024 (tracemalloc peak of one render, including the image result);
- the peer: the per-pixel Python ray tracer of ``benchmarks/peer_raytracer.py`` (checkered
  cube at 0.9c) against relcourse.render on the same image;
- one ``t_obs`` slider step of ``relcourse.widgets.explore_camera`` at 256 x 256 (ray trace,
  PNG, FigureWidget update and its message serialised as to a browser, the median of
  :func:`relcourse.widgets.measure_camera_latency`).
"""

import argparse
import json
import os
import pathlib
import platform
import sys
import time
import tracemalloc

import numpy as np

import relcourse as rc
from relcourse import render as rr
from relcourse import shapes

HERE = pathlib.Path(__file__).resolve().parent


def machine():
    name = platform.processor() or platform.machine()
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                name = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{name}, {os.cpu_count()} cores, Python {platform.python_version()}"


def load():
    try:
        return os.getloadavg()[0]
    except OSError:
        return float("nan")


def timings(fn, repeats):
    """(min wall, spread wall, min cpu) over ``repeats`` calls."""
    wall, cpu = [], []
    for _ in range(repeats):
        w, c = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - w)
        cpu.append(time.process_time() - c)
    return min(wall), max(wall) - min(wall), min(cpu)


def alternate(fa, fb, repeats):
    """Minimum wall times of two functions timed alternately."""
    ta, tb = np.inf, np.inf
    for _ in range(repeats):
        t = time.perf_counter()
        fa()
        ta = min(ta, time.perf_counter() - t)
        t = time.perf_counter()
        fb()
        tb = min(tb, time.perf_counter() - t)
    return ta, tb


def sphere_scene(n_theta=100, n_phi=101):
    mesh = shapes.sphere(1.0, n_theta=n_theta, n_phi=n_phi)
    tex = rr.latlong(9, 18)
    inertial = rr.Body(mesh, rc.Inertial([0.9, 0, 0], a=[0, 5, 0]), texture=tex)
    born = rr.Body(mesh, rc.BornRigid(0.3, v0=0.9, x0=[0, 5, 0]), texture=tex)
    cam = rr.AngularCamera(rc.apparent_position(inertial.motion, [0, 0, 0], 5.0), fov_deg=35)
    return mesh, inertial, born, cam


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small sizes (a smoke run)")
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--json", help="also write the results to this JSON file")
    args = ap.parse_args(argv)
    q = args.quick
    reps = 2 if q else args.repeats
    big, small, mem = ((96, 96), (48, 48), (128, 128)) if q else (
        (512, 512), (256, 256), (1024, 1024))
    res = {}
    print(f"machine: {machine()}; load average {load():.2f} at start")
    mesh, inertial, born, cam = sphere_scene(20, 21) if q else sphere_scene()
    print(f"sphere: {len(mesh.faces)} triangles, latlong texture, beta = 0.9, effects='all'")

    t = time.perf_counter()
    rr.render(inertial, cam, 5.0, size=(8, 8))
    res["build_inertial_s"] = time.perf_counter() - t
    t = time.perf_counter()
    rr.render(born, cam, 5.0, size=(8, 8))
    res["build_born_rigid_s"] = time.perf_counter() - t
    print(f"  BVH build + spectral tables (once per body): inertial "
          f"{res['build_inertial_s']:.2f} s, Born-rigid {res['build_born_rigid_s']:.2f} s")

    for size, key, goal in ((big, "inertial_512", 1.0), (small, "inertial_256", 0.25)):
        w, spread, cpu = timings(lambda s=size: rr.render(inertial, cam, 5.0, size=s), reps)
        res[key + "_s"], res[key + "_spread_s"], res[key + "_cpu_s"] = w, spread, cpu
        print(f"  {size[0]} x {size[1]}: {w:.3f} s (spread {spread:.3f} s, CPU {cpu:.3f} s); "
              f"goal <= {goal} s" + (" (stretch 0.5 s)" if goal == 1.0 else ""))

    ti, tb = alternate(lambda: rr.render(inertial, cam, 5.0, size=big),
                       lambda: rr.render(born, cam, 5.0, size=big), reps)
    res["born_rigid_512_s"] = tb
    res["born_rigid_ratio_to_inertial"] = tb / ti
    print(f"  Born-rigid {big[0]} x {big[1]}: {tb:.3f} s = {tb / ti:.2f} x the inertial "
          f"{ti:.3f} s (timed alternately); goal <= 3 x")

    img = None
    tracemalloc.start()
    img = rr.render(inertial, cam, 5.0, size=mem)
    fields = [getattr(img, f) for f in ("rgb", "hit", "body", "face", "xp", "normal", "t_em",
                                        "x_em", "direction", "doppler", "intensity", "xyz",
                                        "linear")]
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    res["memory_1024_mb"] = peak / 2**20
    print(f"  memory at {mem[0]} x {mem[1]}: peak {peak / 2**20:.0f} MB allocated by one "
          f"render with every pixel field read (tracemalloc); goal <= 1024 MB")
    del fields
    del img

    sys.path.insert(0, str(HERE))
    import peer_raytracer as peer

    cube = rr.Body((np.array(peer.VERTICES, float), np.array(peer.FACES)),
                   rc.Inertial(peer.BETA, a=peer.A),
                   texture=rr.checker(peer.PERIOD, colours=peer.COLOURS))
    pcam = rc.PinholeCamera([0, 1, 0], up=[0, 0, 1], fov_deg=peer.FOV_DEG)
    psize = (48, 48) if q else (512, 512)
    rr.render(cube, pcam, peer.T_OBS, size=psize)
    t_rr, _, c_rr = timings(lambda: rr.render(cube, pcam, peer.T_OBS, size=psize,
                                              effects="geometry"), reps)
    t, c = time.perf_counter(), time.process_time()
    peer.render(*psize)
    t_peer, c_peer = time.perf_counter() - t, time.process_time() - c
    res["peer_s"], res["peer_rr_s"] = t_peer, t_rr
    res["speedup_over_peer"] = t_peer / t_rr
    res["speedup_over_peer_cpu"] = c_peer / c_rr
    print(f"peer (per-pixel Python ray tracer, checkered cube at 0.9c, {psize[0]} x "
          f"{psize[1]}): {t_peer:.2f} s (CPU {c_peer:.2f} s); relcourse.render "
          f"{t_rr * 1e3:.1f} ms (CPU {c_rr * 1e3:.1f} ms): {t_peer / t_rr:.0f} x faster by the "
          f"clock, {c_peer / c_rr:.0f} x by CPU time; goal >= 300 x")

    from relcourse import widgets

    side = 48 if q else 256
    lat = widgets.measure_camera_latency(size=side, repeats=reps if q else 10, details=True)
    res["explore_camera_step_s"] = lat["step_s"]
    res["explore_camera_bytes_per_step"] = lat["bytes_per_step"]
    print(f"explore_camera: one t_obs slider step at {side} x {side} (ray trace, PNG, "
          f"FigureWidget update, message): {lat['step_s'] * 1e3:.0f} ms (median; compute "
          f"{lat['compute_s'] * 1e3:.0f} ms), {lat['bytes_per_step'] / 1024:.0f} kB per step; "
          "goal <= 150 ms")
    print(f"load average {load():.2f} at the end")
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(res, indent=2))
    return res


if __name__ == "__main__":
    main()
