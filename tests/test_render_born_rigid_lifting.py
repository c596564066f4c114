"""Why no Born-rigid hit is missed, checked number by number.

In a Born-rigid body's Rindler coordinates a past light ray is a curve (an arc of a circle
centred on the horizon). ``relcourse.render.intersections`` lifts the coordinates,
(l, y, z) -> (y, z, h), with h = g + a' (g^2 + |q|^2), g = l - l_ref; then

1. the lifted ray is a straight line: one chord is not an approximation but exact, so the
   number of chords needed is one (tested here with the Rindler coordinates computed
   independently from the pivot, rho^2 = (x - x_P)^2 - (t - t_P)^2);
2. a flat triangle lifts to a patch that lies between the flat lifted triangle and the same
   triangle lowered by a' D^2 / 3 (D its longest edge): the prism the BVH is built on
   contains the patch, so the straight lifted ray cannot meet the patch without entering
   the prism first (tested on random triangles and points);
3. the per-triangle core thresholds are upper bounds: no point of another listed prism's
   footprint is deeper inside a triangle's footprint than its threshold.
"""

import numpy as np

import relcourse as rc
from relcourse import render as rr
from relcourse import shapes


def rindler(m, t, x):
    """(l, y', z') of lab events from the pivot, written out independently."""
    tP, xP = m.pivot
    rho = np.sqrt((x[..., 0] - xP) ** 2 - (t - tP) ** 2)
    return np.stack([rho - 1 / m.alpha, x[..., 1] - m.x0[1], x[..., 2] - m.x0[2]], axis=-1)


def test_the_lifted_ray_is_a_straight_line_one_chord_is_exact():
    rng = np.random.default_rng(1)
    m = rc.BornRigid(0.7, v0=0.4, x0=[0.5, 3.0, -0.4])
    body = rr.Body(shapes.sphere(0.8, n_theta=6, n_phi=8), m)
    tr = body.tracer
    d = rng.normal(size=(50, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    t_obs, c = 2.0, np.zeros(3)
    R = tr._ray(c, t_obs, d)
    worst = 0.0
    for k in range(len(d)):
        lo, hi = R["s_start"][k], min(R["s_end"][k], 40.0)
        if not lo < hi:
            continue
        s = np.linspace(lo, hi, 9)[1:-1]                # inside the wedge
        p = rindler(m, t_obs - s, c + s[:, None] * d[k])
        P = np.column_stack([p[:, 0] - tr.l_ref, p[:, 1:] - tr.qc])
        L = np.column_stack([P[:, 1], P[:, 2], tr._lift(P)])
        # the renderer's affine form, and collinearity of the independent points
        np.testing.assert_allclose(L[:, 2], R["h0"] + R["h1"][k] * s, rtol=1e-9, atol=1e-9)
        w = (L[-1] - L[0]) / (s[-1] - s[0])
        dev = L - (L[0] + (s - s[0])[:, None] * w)
        worst = max(worst, np.abs(dev).max() / (np.abs(L).max() + 1))
    assert worst < 1e-9


def test_lifted_patches_lie_inside_their_prisms():
    rng = np.random.default_rng(2)
    m = rc.BornRigid(0.9, v0=0.0)
    V = rng.uniform(-0.5, 0.5, size=(3 * 200, 3))
    F = np.arange(len(V)).reshape(-1, 3)
    body = rr.Body((V, F), m)
    tr = body.tracer
    P = tr.P
    lam = rng.dirichlet([1, 1, 1], size=(len(F), 40))             # points on each triangle
    pts = np.einsum("fkv,fvi->fki", lam, P[F])
    h_true = tr._lift(pts.reshape(-1, 3)).reshape(len(F), 40)
    h_flat = np.einsum("fkv,fv->fk", lam, tr._lift(P)[F])
    D = np.max([np.linalg.norm(P[F[:, i]] - P[F[:, (i + 1) % 3]], axis=1) for i in range(3)],
               axis=0)
    eps = tr.alp * D**2 / 3
    below = h_flat - h_true
    assert below.min() >= -1e-12                                  # under the flat triangle
    assert np.all(below <= eps[:, None] * (1 + 1e-9) + 1e-12)      # within Jung's bound
    assert below.max() > 0.3 * eps.max()                          # and the bound is not slack
    # every lifted patch point is inside its prism's box, the box the candidate lists use
    q = np.concatenate([pts[..., 1:], h_true[..., None]], axis=-1)
    lo, hi = tr.box_lo[:, None, :], tr.box_hi[:, None, :]
    assert np.all((q >= lo) & (q <= hi))


def test_core_thresholds_bound_every_other_listed_footprint():
    m = rc.BornRigid(0.3, v0=0.9, x0=[0, 5, 0])
    body = rr.Body(shapes.sphere(1.0, n_theta=14, n_phi=20), m)
    tr = body.tracer
    rng = np.random.default_rng(3)
    Fk = np.asarray(body.faces)[tr.face_ids]
    Q = tr.P[:, 1:][Fk]                                           # footprints (F, 3, 2)
    rows = np.repeat(np.arange(len(Fk)), np.diff(tr.ov_ptr))
    other = tr.ov_idx != rows
    t, n = rows[other], tr.ov_idx[other]
    lam = rng.dirichlet([1, 1, 1], size=len(t))
    q = np.einsum("pv,pvk->pk", lam, Q[n])                        # points of N's footprint
    bary = np.einsum("pik,pk->pi", tr.core_A[t], q) + tr.core_c[t]
    assert np.all(bary.min(axis=1) <= tr.core_b[t])
    # the thresholds are small for most triangles (most rays skip the neighbours)
    assert np.median(tr.core_b) < 0.05
