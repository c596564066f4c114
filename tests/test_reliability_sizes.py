"""Issue 10, class 10: every size parameter has a documented cap and a clear error.

Before, sphere(n_theta=n_phi=10**5) tried to allocate 74 GiB, cube(subdivisions=10**4)
7 TiB, icosahedron(subdivisions=1000) ran for minutes and broadcasting xp (10^4, 3)
against t_obs (10^4, 1) built 10^8 points. Each is refused before any large allocation
(checked with tracemalloc); the limit relcourse.errors.MAX_POINTS can be raised.
"""

import tracemalloc

import numpy as np
import pytest

import relcourse as rc
from relcourse import errors, shapes

M = rc.Inertial([0.5, 0, 0])

CAPPED = [
    (lambda: shapes.sphere(n_theta=10**5, n_phi=10**5), r"n_theta, n_phi: would build"),
    (lambda: shapes.cube(subdivisions=10**4), r"subdivisions: must be an integer <= 900"),
    (lambda: shapes.icosahedron(subdivisions=1000), r"subdivisions: must be an integer <= 700"),
    (lambda: shapes.torus(n_u=10**4, n_v=10**4), r"n_u, n_v: would build"),
    (lambda: shapes.cone(n_u=10**8), r"n_u: must be an integer <= 10000000"),
    (lambda: shapes.cone(n_u=10**4, n_v=10**4), r"n_u, n_v: would build"),
    (lambda: shapes.graph_surface(lambda x, y: x, nx=10**4, ny=10**4), r"nx, ny: would build"),
    (lambda: shapes.line_segment([0, 0, 0], [1, 0, 0], n=10**9), r"n: must be an integer <="),
    (lambda: shapes.circle(n=10**9), r"n: must be an integer <="),
    (lambda: rc.apparent_position(M, np.zeros((10**4, 3)), np.zeros((10**4, 1))),
     r"xp\[\.\.\., 0\] \(shape \(10000,\)\) and t_obs \(shape \(10000, 1\)\) broadcast to"),
    (lambda: rc.apparent_separation(M, np.zeros((10**4, 1, 3)), np.zeros((10**4, 3)), 0.0),
     r"xp_a .* and xp_b .* broadcast"),
    (lambda: rc.proper_length(rc.BornRigid(1.0), np.zeros((10**4, 1)), 1.0,
                              np.zeros(10**4)), r"l_rear .* broadcast"),
    (lambda: rc.sphere_silhouette(M, [0, 0, 5], 1.0, 0.0, n=10**6), r"n: must be an integer <="),
]


@pytest.mark.parametrize("call,match", CAPPED)
def test_oversized_requests_are_refused_before_allocating(call, match):
    tracemalloc.start()
    try:
        with pytest.raises(ValueError, match=match):
            call()
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak < 50e6, f"allocated {peak / 1e6:.0f} MB before refusing"


def test_the_limit_is_documented_and_can_be_changed(monkeypatch):
    assert errors.MAX_POINTS == 10_000_000
    assert "MAX_POINTS" in shapes.sphere.__doc__ and "MAX_POINTS" in rc.emission_event.__doc__
    xp, t = np.zeros((100, 3)), np.zeros((100, 1))
    assert rc.apparent_position(M, xp, t).shape == (100, 100, 3)
    monkeypatch.setattr(errors, "MAX_POINTS", 5000)
    with pytest.raises(ValueError, match="limit 5000"):
        rc.apparent_position(M, xp, t)
    with pytest.raises(ValueError, match="limit 5000"):
        shapes.sphere(n_theta=100, n_phi=100)
    monkeypatch.setattr(errors, "MAX_POINTS", 10**9)
    assert shapes.graph_surface(lambda x, y: x * y, nx=4000, ny=3000).n_vertices == 12_000_000


def test_inputs_that_already_exist_are_not_capped():
    # the cap is on what a call builds; an array the caller already holds is fine
    xp = np.zeros((errors.MAX_POINTS // 4 + 1, 3))
    assert rc.emission_time(rc.Inertial([0, 0, 0], [1, 0, 0]), xp, 0.0).shape == xp.shape[:1]


def test_the_largest_allowed_meshes_are_right():
    # at (or near) the caps the meshes are complete: Euler's formula and closed surfaces
    for m in (shapes.cube(subdivisions=150), shapes.icosahedron(subdivisions=120)):
        e = np.sort(np.concatenate([m.faces[:, [0, 1]], m.faces[:, [1, 2]],
                                    m.faces[:, [2, 0]]]), axis=1)
        edges, counts = np.unique(e, axis=0, return_counts=True)
        assert np.all(counts == 2)
        assert m.n_vertices - len(edges) + m.n_faces == 2
