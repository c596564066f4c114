"""Tests of relcourse.symbolic: the derived closed forms against the paper (corrected by
the errata checklist), against the numeric engine, against 50-digit evaluation, and the geometry
functions against textbook surfaces and curves.

Where a formula of the paper is typed in below, it is the *reference* (the corrected form
of the errata checklist), never a copy of the module's output.
"""

import ast
import pathlib
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp

import relcourse as rc
from relcourse import symbolic as S
from relcourse.symbolic import sym

b, T, r, th, ph, lam, ell = sym.beta, sym.t_obs, sym.r, sym.theta, sym.phi, sym.lam, sym.ell
W = sp.sqrt(1 - b**2)
RNG_SEED = 20261204


def rng():
    return np.random.default_rng(RNG_SEED)


def is_zero(expr):
    return sp.simplify(expr) == 0


# --------------------------------------------------------------------------- the general map
@pytest.fixture(scope="module")
def general_map():
    """The general derived map and its numpy version (args beta, t_obs, xp, a)."""
    X = S.apparent_map_inertial(a=sym.a)
    args = [b, T, *sym.xp, *sym.a]
    t_em = S.emission_time_inertial(a=sym.a)
    return X, S.lambdify_map(X, args), S.lambdify_map(t_em, args), t_em


def random_cases(n, gen, bmax=0.9):
    beta = gen.uniform(-bmax, bmax, n)
    t_obs = gen.uniform(-10, 10, n)
    xp = gen.uniform(-3, 3, (n, 3))
    a = gen.uniform(-3, 3, (n, 3))
    return beta, t_obs, xp, a


def test_map_matches_numeric_engine(general_map):
    _, f, f_t, _ = general_map
    beta, t_obs, xp, a = random_cases(300, rng())
    got = f(beta, t_obs, *xp.T, *a.T)
    got_t = f_t(beta, t_obs, *xp.T, *a.T)
    for i in range(len(beta)):
        m = rc.Inertial([beta[i], 0, 0], a=a[i])
        ev = rc.emission_event(m, xp[i], t_obs[i])
        scale = 1 + np.abs(ev.x_em).max()
        np.testing.assert_allclose(got[i], ev.x_em, rtol=1e-12, atol=1e-12 * scale)
        assert abs(got_t[i] - ev.t_em) <= 1e-12 * (1 + abs(t_obs[i]) + scale)


def test_map_matches_independent_50_digit_reference(general_map):
    from reference import inertial_emission_mp

    _, f, f_t, _ = general_map
    beta, t_obs, xp, a = random_cases(12, np.random.default_rng(7), bmax=0.95)
    for i in range(len(beta)):
        t_ref, x_ref = inertial_emission_mp([beta[i], 0, 0], a[i], xp[i], t_obs[i])
        got = f(beta[i], t_obs[i], *xp[i], *a[i])
        np.testing.assert_allclose(got, x_ref, rtol=1e-12, atol=1e-12 * (1 + abs(x_ref).max()))
        assert abs(f_t(beta[i], t_obs[i], *xp[i], *a[i]) - t_ref) < 1e-11 * (1 + abs(t_ref))


def test_map_solves_the_light_cone_condition_to_50_digits(general_map):
    """(t_obs - t_em)^2 = |x_app|^2 with t_em < t_obs, and x_app = worldline(t_em)."""
    X, _, _, t_em = general_map
    gen = np.random.default_rng(3)
    w = sp.sqrt(1 - b**2)
    world = sp.Matrix([sym.a[0] + b * t_em + w * sym.xp[0], sym.a[1] + sym.xp[1],
                       sym.a[2] + sym.xp[2]])
    for _ in range(8):
        vals = {b: sp.Rational(int(gen.integers(-95, 96)), 100),
                T: sp.Rational(int(gen.integers(-900, 900)), 100)}
        for s_ in (*sym.xp, *sym.a):
            vals[s_] = sp.Rational(int(gen.integers(-300, 300)), 100)
        delay = (T - t_em).evalf(60, subs=vals)
        assert delay > 0
        cone = ((T - t_em) ** 2 - X.dot(X)).evalf(60, subs=vals)
        assert abs(cone) < 1e-45
        for i in range(3):
            assert abs((X[i] - world[i]).evalf(60, subs=vals)) < 1e-45


def test_fig2_and_eq24_values():
    # fig. 2: beta = 1/2, t_obs = 1 -> emission (2/3, 1/3)
    x = S.apparent_map_inertial(xp=(0, 0, 0), beta=sp.Rational(1, 2), t_obs=1)
    assert list(x) == [sp.Rational(1, 3), 0, 0]
    assert S.emission_time_inertial(xp=(0, 0, 0), beta=sp.Rational(1, 2), t_obs=1) == \
        sp.Rational(2, 3)
    # eq. 24 (errata 5, 18): beta t/(1 + beta sgn t), for beta > 0
    bp = sp.Symbol("b", positive=True)
    tp = sp.Symbol("t", positive=True)
    assert is_zero(S.apparent_map_inertial((0, 0, 0), bp, tp)[0] - bp * tp / (1 + bp))
    assert is_zero(S.apparent_map_inertial((0, 0, 0), bp, -tp)[0] + bp * tp / (1 - bp))
    # eq. 13: beta = 0 -> a + xp
    assert list(S.apparent_map_inertial(beta=0, a=sym.a)) == [
        sym.a[i] + sym.xp[i] for i in range(3)]


# --------------------------------------------------------------------------- the sphere
def test_eq15_sphere_general_time():
    X = S.apparent_sphere()
    s = sp.sin(th) * sp.sin(ph)
    eq15 = (T * b + W * r * s - b * sp.sqrt((1 - b**2) * r**2 + b * T * (2 * r * s * W + b * T))
            ) / (1 - b**2)
    assert is_zero(X[0] - eq15)
    assert X[1] == r * sp.sin(th) * sp.cos(ph)
    assert X[2] == r * sp.cos(th)


def test_eq16_sphere_at_t0():
    X = S.apparent_sphere(t_obs=0)
    eq16 = sp.Matrix([-r * b / W + r * sp.sin(th) * sp.sin(ph) / W,
                      r * sp.cos(ph) * sp.sin(th), r * sp.cos(th)])
    assert all(is_zero(X[i] - eq16[i]) for i in range(3))
    # and it is the t_obs -> 0 case of eq. 15 (erratum 9)
    assert is_zero(S.apparent_sphere()[0].subs(T, 0) - eq16[0])


def test_sphere_lambdified_matches_engine():
    args = [b, T, r, th, ph, *sym.a]
    f = S.lambdify_map(S.apparent_sphere(a=sym.a), args)
    gen = rng()
    for _ in range(40):
        beta, t, rad = gen.uniform(-0.9, 0.9), gen.uniform(-8, 8), gen.uniform(0.2, 3)
        a = gen.uniform(-3, 3, 3)
        theta, phi = gen.uniform(0, np.pi, 5), gen.uniform(0, 2 * np.pi, 5)
        xp = rad * np.stack([np.sin(theta) * np.sin(phi), np.sin(theta) * np.cos(phi),
                             np.cos(theta)], axis=-1)
        want = rc.apparent_position(rc.Inertial([beta, 0, 0], a=a), xp, t)
        got = f(beta, t, rad, theta, phi, *a)
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * (1 + abs(want).max()))


def test_eq17_corrected_sign():
    a = sp.Symbol("a", real=True)
    s = sp.sin(th) * sp.sin(ph)
    corrected = (a - b * (sp.sqrt(a**2 + 2 * a * W * r * s + (1 - b**2) * r**2) - W * r)
                 ) / (1 - b**2)
    printed = (a - b * (sp.sqrt(a**2 + 2 * a * W * r * s - b**2 * r**2 + r**2) + W * r)
               ) / (1 - b**2)
    shift = S.sphere_offset_shift(a=a)
    assert is_zero(shift - corrected)
    vals = {b: 0.6, a: 2, r: 1, th: 1, ph: 0.7}          # erratum 10
    xp = [np.sin(1) * np.sin(0.7), np.sin(1) * np.cos(0.7), np.cos(1)]
    brute = (rc.apparent_position(rc.Inertial([0.6, 0, 0], a=[2, 0, 0]), xp, 0.0)[0]
             - rc.apparent_position(rc.Inertial([0.6, 0, 0]), xp, 0.0)[0])
    assert float(shift.subs(vals)) == pytest.approx(brute, abs=1e-13)
    assert float(shift.subs(vals)) == pytest.approx(1.507986, abs=1e-6)
    assert float(printed.subs(vals)) == pytest.approx(0.007986, abs=1e-6)    # the misprint
    assert S.sphere_offset_shift(a=0) == 0


# --------------------------------------------------------------------------- rod and line
def test_eq22_rod_corrected_domain():
    x = S.apparent_rod()[0]
    assert isinstance(x, sp.Piecewise)
    q = b * T + ell * lam * W
    f = S.lambdify_map(x, [b, T, ell, lam])
    gen = rng()
    for _ in range(200):
        beta, t, L, la = gen.uniform(-0.95, 0.95), gen.uniform(-10, 10), gen.uniform(-5, 5), \
            gen.uniform(0, 1)
        qv = beta * t + L * la * np.sqrt(1 - beta**2)
        ref = qv / (1 + beta * np.sign(qv))                     # erratum 14
        engine = rc.apparent_position(rc.Inertial([beta, 0, 0]), [L * la, 0, 0], t)[0]
        assert f(beta, t, L, la) == pytest.approx(ref, rel=1e-12, abs=1e-13)
        assert engine == pytest.approx(ref, rel=1e-12, abs=1e-13)
    # symbolic: each branch is q/(1 +- beta)
    assert is_zero(x.args[0][0] - q / (1 + b))
    assert is_zero(x.args[1][0] - q / (1 - b))
    # fig. 10 example: the paper's eq. (22) (1 + beta branch only) is wrong for t_obs < 0
    v = {b: 0.7, T: -10, ell: 4, lam: 1}
    assert float(x.subs(v)) == pytest.approx(-13.811, abs=1e-3)
    assert float((q / (1 + b)).subs(v)) == pytest.approx(-2.437, abs=1e-3)


def test_eq23_vertical_line_and_corrected_asymptotes():
    X = S.apparent_vertical_line()
    eq23 = (b * T - b * sp.sqrt(T**2 * b**2 + ell**2 * lam**2 * (1 - b**2))) / (1 - b**2)
    assert is_zero(X[0] - eq23)
    assert X[1] == 0 and X[2] == ell * lam
    z = sp.Symbol("z", real=True)
    up, down = S.vertical_line_asymptotes(z=z)
    # erratum 17: x = beta t/(1 - beta^2) -+ beta z/sqrt(1 - beta^2)
    assert is_zero(up - (b * T / (1 - b**2) - b * z / W))
    assert is_zero(down - (b * T / (1 - b**2) + b * z / W))
    # numeric: far along the line the engine's image approaches these lines
    beta, t = 0.6, 5.0
    for zz in (1e4, -1e4):
        x_far = rc.apparent_position(rc.Inertial([beta, 0, 0]), [0, 0, zz], t)[0]
        line = float((up if zz > 0 else down).subs({b: beta, T: t, z: zz}))
        assert abs(x_far - line) < 1e-3          # the gap decays like 1/|z|
    x_slope = (rc.apparent_position(rc.Inertial([beta, 0, 0]), [0, 0, 2e6], t)[0]
               - rc.apparent_position(rc.Inertial([beta, 0, 0]), [0, 0, 1e6], t)[0]) / 1e6
    assert x_slope == pytest.approx(-0.75, rel=1e-6)             # erratum 16
    up_num, _ = S.vertical_line_asymptotes(beta=sp.Rational(3, 5), t_obs=5, z=z)
    assert up_num.subs(z, 0) == sp.Rational(75, 16)              # 4.6875, erratum 17
    # the printed asymptotes (through the origin) hold only at t_obs = 0
    assert is_zero(up.subs(T, 0) + b * z / W)


def test_vertical_line_lambdified_matches_engine():
    f = S.lambdify_map(S.apparent_vertical_line(), [b, T, ell, lam])
    gen = rng()
    beta, t = gen.uniform(-0.9, 0.9, 100), gen.uniform(-10, 10, 100)
    L, la = gen.uniform(-10, 10, 100), gen.uniform(-1, 1, 100)
    got = f(beta, t, L, la)
    assert got.shape == (100, 3)
    for i in range(100):
        want = rc.apparent_position(rc.Inertial([beta[i], 0, 0]), [0, 0, L[i] * la[i]], t[i])
        np.testing.assert_allclose(got[i], want, rtol=1e-12, atol=1e-12 * (1 + abs(want).max()))


# ------------------------------------------------------------------- metric and curvature
def test_eq26_induced_metric():
    g = S.induced_metric(S.apparent_sphere(t_obs=0), th, ph)
    eq26 = sp.Matrix([
        [(r**2 - r**2 * b**2 * sp.cos(th) ** 2 * sp.cos(ph) ** 2 - r**2 * b**2 * sp.sin(th) ** 2)
         / (1 - b**2), r**2 * b**2 * sp.sin(2 * th) * sp.sin(2 * ph) / (4 * (1 - b**2))],
        [r**2 * b**2 * sp.sin(2 * th) * sp.sin(2 * ph) / (4 * (1 - b**2)),
         r**2 * sp.sin(th) ** 2 * (1 - b**2 * sp.sin(ph) ** 2) / (1 - b**2)]])
    assert all(is_zero(sp.expand_trig(g[i] - eq26[i])) for i in range(4))


K27 = (1 - b**2) / (r**2 * (1 - b**2 * sp.sin(th) ** 2 * sp.sin(ph) ** 2) ** 2)


def test_eq27_gaussian_and_scalar_curvature():
    X = S.apparent_sphere(t_obs=0)
    K = S.gaussian_curvature(X, th, ph, simplify=True)
    assert is_zero(K - K27)
    R = S.scalar_curvature(X, th, ph, simplify=True)
    assert is_zero(R - 2 * K27)                                       # R = 2K
    # intrinsic route (Brioschi from the metric alone) agrees, numerically to 1e-12
    g = S.induced_metric(X, th, ph, simplify=False)
    K_b = S.lambdify_map(S.gaussian_curvature_from_metric(g, th, ph), [b, r, th, ph])
    K_ref = S.lambdify_map(K27, [b, r, th, ph])
    gen = rng()
    beta, rad = gen.uniform(-0.95, 0.95, 300), gen.uniform(0.3, 3, 300)
    theta, phi = gen.uniform(0.05, np.pi - 0.05, 300), gen.uniform(0, 2 * np.pi, 300)
    np.testing.assert_allclose(K_b(beta, rad, theta, phi), K_ref(beta, rad, theta, phi),
                               rtol=1e-11)


def test_curvature_special_points():
    K = sp.simplify(S.gaussian_curvature(S.apparent_sphere(t_obs=0), th, ph))
    # (pi/2, pi/2): the end along the motion (erratum 23)
    assert is_zero(K.subs({th: sp.pi / 2, ph: sp.pi / 2}) - 1 / (r**2 * (1 - b**2)))
    # the poles, where the parametrisation is singular: as limits (erratum 24)
    for pole in (0, sp.pi):
        for p0 in (sp.Rational(1, 3), 2):
            assert is_zero(sp.limit(K.subs(ph, p0), th, pole) - (1 - b**2) / r**2)
    assert is_zero(K.subs({th: sp.pi, ph: sp.pi, r: 1}) - (1 - b**2))
    # and numerically next to the pole with the raw (unsimplified) expression
    K_raw = S.gaussian_curvature(S.apparent_sphere(t_obs=0), th, ph)
    val = K_raw.evalf(40, subs={b: sp.Rational(3, 5), r: 2, th: sp.Float("1e-12", 40), ph: 1})
    assert abs(val - sp.Rational(16, 25) / 4) < 1e-12
    # erratum 25: as beta -> 1 the poles flatten (K -> 0); the ends blow up
    assert sp.limit(K.subs({th: 0, r: 1}), b, 1, "-") == 0
    assert sp.limit(K.subs({th: sp.pi / 2, ph: sp.pi / 2, r: 1}), b, 1, "-") == sp.oo


def test_eq28_curvature_and_torsion_of_the_apparent_line():
    X = S.apparent_vertical_line()
    kappa = S.curve_curvature(X, lam)
    assert S.curve_torsion(X, lam, simplify=True) == 0
    bp = sp.Symbol("bp", positive=True)
    eq28 = T**2 * bp**3 / (T**2 * bp**2 + ell**2 * lam**2) ** sp.Rational(3, 2)
    f = S.lambdify_map(kappa.subs(b, bp), [bp, T, ell, lam])
    f28 = S.lambdify_map(eq28, [bp, T, ell, lam])
    gen = rng()
    args = (gen.uniform(0.05, 0.95, 300), gen.uniform(-10, 10, 300), gen.uniform(0.5, 10, 300),
            gen.uniform(-1, 1, 300))
    np.testing.assert_allclose(f(*args), f28(*args), rtol=1e-12, atol=1e-16)
    # and symbolically: both are >= 0, so compare their squares (rational functions)
    assert is_zero((kappa**2).subs(b, bp) - eq28**2)
    # kappa(0) = 1/|t_obs|, independent of beta (erratum 27: not 1/t_obs)
    for beta in (0.2, 0.9):
        assert f(beta, -4.0, 3.0, 0.0) == pytest.approx(0.25, rel=1e-14)


def test_any_straight_line_appears_planar():
    """erratum 28: the image of any straight line (any direction, offset, time) has
    torsion 0; evaluated with 50 digits at random rational points."""
    gen = np.random.default_rng(11)
    for _ in range(4):
        d = [sp.Rational(int(v), 10) for v in gen.integers(-20, 21, 3)]
        a = [sp.Rational(int(v), 10) for v in gen.integers(-30, 31, 3)]
        beta = sp.Rational(int(gen.integers(-90, 91)), 100)
        t = sp.Rational(int(gen.integers(-50, 51)), 10)
        X = S.apparent_map_inertial(xp=[di * lam for di in d], beta=beta, t_obs=t, a=a)
        d1, d2, d3 = X.diff(lam), X.diff(lam, 2), X.diff(lam, 3)
        for lv in (sp.Rational(-7, 10), sp.Rational(3, 10), 2):
            cr = d1.cross(d2).evalf(50, subs={lam: lv})
            trip = cr.dot(d3.evalf(50, subs={lam: lv}))
            assert abs(trip) < 1e-40 * (1 + cr.norm() * d3.evalf(50, subs={lam: lv}).norm())


def _fd_torsion(points_fn, s, h=1e-2):
    """Torsion from 7-point central differences of an engine-computed curve."""
    offs = np.arange(-3, 4)
    P = np.array([points_fn(s + k * h) for k in offs])
    c1 = np.array([-1, 9, -45, 0, 45, -9, 1]) / (60 * h)
    c2 = np.array([2, -27, 270, -490, 270, -27, 2]) / (180 * h**2)
    c3 = np.array([1, -8, 13, 0, -13, 8, -1]) / (8 * h**3)
    d1, d2, d3 = c1 @ P, c2 @ P, c3 @ P
    cr = np.cross(d1, d2)
    return cr @ d3 / (cr @ cr)


def test_tilted_plane_circle_is_not_planar():
    """erratum 29: a circle in the y'z'-plane (not containing beta) has torsion != 0."""
    psi = sym.psi
    xp = (0, 2 + sp.cos(psi), -sp.sin(psi))
    X = S.apparent_map_inertial(xp=xp, beta=sp.Rational(4, 5), t_obs=1)
    tau = S.lambdify_map(S.curve_torsion(X, psi), [psi])
    m = rc.Inertial([0.8, 0, 0])

    def engine(s):
        return rc.apparent_position(m, [0, 2 + np.cos(s), -np.sin(s)], 1.0)

    for s, errata in ((0.5, -0.12), (1.0, -0.18), (2.0, 0.05)):
        got = float(tau(s))
        assert got == pytest.approx(errata, abs=0.01)
        assert got == pytest.approx(_fd_torsion(engine, s), abs=1e-5)
    # independent of any derivative: the engine's image points do not lie in a plane
    pts = rc.apparent_position(m, np.stack([0 * (g := np.linspace(0, 2 * np.pi, 400)),
                                            2 + np.cos(g), -np.sin(g)], axis=-1), 1.0)
    centred = pts - pts.mean(axis=0)
    rms_off_plane = np.linalg.svd(centred, compute_uv=False)[-1] / np.sqrt(len(pts))
    assert rms_off_plane == pytest.approx(0.042, abs=0.002)
    # control: the proper circle itself, and one in a plane containing beta, stay planar
    flat = S.apparent_map_inertial(xp=(sp.cos(psi), 2 + sp.sin(psi), 0),
                                   beta=sp.Rational(4, 5), t_obs=1)
    tf = S.lambdify_map(S.curve_torsion(flat, psi), [psi])
    assert np.all(np.abs(tf(np.array([0.5, 1.0, 2.0]))) < 1e-10)


# ---------------------------------------------------- geometry functions on known shapes
def test_geometry_functions_on_textbook_shapes():
    u, v = sp.symbols("u v", real=True)
    R0, a0 = sp.Rational(3), sp.Rational(1)
    torus = [(R0 + a0 * sp.cos(v)) * sp.cos(u), (R0 + a0 * sp.cos(v)) * sp.sin(u),
             a0 * sp.sin(v)]
    K_t = sp.cos(v) / (a0 * (R0 + a0 * sp.cos(v)))
    assert is_zero(S.gaussian_curvature(torus, u, v) - K_t)
    assert is_zero(S.gaussian_curvature_from_metric(S.induced_metric(torus, u, v), u, v) - K_t)
    # graph surface z = f(x, y): K = (f_xx f_yy - f_xy^2)/(1 + f_x^2 + f_y^2)^2
    f = sp.sin(u) * sp.cos(v) + u**2 * v / 3
    graph = [u, v, f]
    K_g = ((f.diff(u, 2) * f.diff(v, 2) - f.diff(u, v) ** 2)
           / (1 + f.diff(u) ** 2 + f.diff(v) ** 2) ** 2)
    pts = np.random.default_rng(5).uniform(-2, 2, (50, 2))
    for Kexpr in (S.gaussian_curvature(graph, u, v),
                  S.gaussian_curvature_from_metric(S.induced_metric(graph, u, v, False), u, v)):
        fk, fr = S.lambdify_map(Kexpr, [u, v]), S.lambdify_map(K_g, [u, v])
        np.testing.assert_allclose(fk(*pts.T), fr(*pts.T), rtol=1e-10, atol=1e-14)
    # helix (a cos s, a sin s, c s): kappa = a/(a^2 + c^2), tau = c/(a^2 + c^2)
    s = sp.Symbol("s", real=True)
    helix = [2 * sp.cos(s), 2 * sp.sin(s), 3 * s]
    assert S.curve_curvature(helix, s, simplify=True) == sp.Rational(2, 13)
    assert S.curve_torsion(helix, s, simplify=True) == sp.Rational(3, 13)


# --------------------------------------------------------------- silhouette: eqs. 18-21
def test_circular_silhouette_proof_holds():
    proof = S.circular_silhouette_proof()
    assert proof.holds()
    assert set(proof.residuals) == {"null", "cone", "psi_derivative", "axis_norm"}
    # a numeric oblique velocity too
    assert S.circular_silhouette_proof([sp.Rational(1, 3), sp.Rational(-1, 2),
                                        sp.Rational(1, 5)]).holds()
    # the true half-angle differs from the paper's omega (erratum 12) ...
    vals = {b: sp.Rational(3, 5), sym.chi: 1, sym.xi: sp.Rational(1, 2), sym.omega_p: 0.3}
    cos_true = float(proof.cos_half_angle.subs(vals))
    assert abs(cos_true - float(proof.cos_omega.subs(vals))) > 1e-2
    # ... and equals cos(omega)/|phi|, computed independently here
    phi = np.array([float(c.subs(vals)) for c in proof.phi])
    assert cos_true == pytest.approx(float(proof.cos_omega.subs(vals)) / np.linalg.norm(phi),
                                     rel=1e-14)


def test_proof_residuals_are_not_vacuous():
    """The residual reduction detects false identities: with the half-angle taken as the
    paper's unnormalised omega, or with a Galilean 'boost', the residuals do not vanish."""
    cone = S.Cone.from_angles(sym.chi, sym.xi, sym.omega_p)
    n_rest = cone.generator(sym.psi)
    n = S.boost_null_direction(n_rest, b)
    phi, cos_w = S.cone_eq21(cone, b)
    wrong = n.dot(phi / sp.sqrt(phi.dot(phi))) - cos_w
    vals = {b: 0.6, sym.chi: 1.0, sym.xi: 0.4, sym.omega_p: 0.3, sym.psi: 0.2}
    assert abs(float(wrong.subs(vals))) > 1e-2
    right = S._reduce_identity(n.dot(phi) - cos_w)
    assert right == 0
    assert S._reduce_identity((n.dot(phi) - cos_w).subs(b, 0) + sp.sin(sym.psi) / 100) != 0
    galilean = n_rest - sp.Matrix([b, 0, 0])
    g_dir = galilean / sp.sqrt(galilean.dot(galilean))
    # numerically: the angle of the Galilean image to any fixed axis varies with psi
    vals = {b: 0.6, sym.chi: 1.0, sym.xi: 0.4, sym.omega_p: 0.3}
    f = S.lambdify_map(g_dir.subs(vals), [sym.psi])
    dirs = f(np.linspace(0, 2 * np.pi, 64, endpoint=False))
    axis = np.linalg.lstsq(dirs, np.ones(len(dirs)), rcond=None)[0]
    assert np.ptp(dirs @ axis / np.linalg.norm(axis)) > 1e-3
    assert S._reduce_identity(sp.sin(sym.psi) ** 2 + sp.cos(sym.psi) ** 2 - 1) == 0
    assert S._reduce_identity(sp.sqrt(1 - b**2) ** 2 + b**2 - 1) == 0


def test_eq21_as_printed_and_axis_norm():
    """cone_eq21 against the paper's eq. (21) typed in, and |phi|^2 = cos^2 w + sin^2 w'."""
    gen = rng()
    for _ in range(20):
        beta = gen.normal(size=3)
        beta *= gen.uniform(0.05, 0.95) / np.linalg.norm(beta)
        axis = gen.normal(size=3)
        axis /= np.linalg.norm(axis)
        w_p = gen.uniform(0.05, 1.4)
        cone = S.Cone(sp.Matrix(axis), sp.Float(np.cos(w_p)), sp.Float(np.sin(w_p)))
        phi, cos_w = S.cone_eq21(cone, beta)
        phi = np.array([float(c) for c in phi])
        g = 1 / np.sqrt(1 - beta @ beta)
        Lbar = np.eye(3) + g**2 / (1 + g) * np.outer(beta, beta)        # Lbar^j_i
        phi_paper = Lbar.T @ axis - g * beta * np.cos(w_p)
        cos_paper = g * np.cos(w_p) - g * beta @ axis
        np.testing.assert_allclose(phi, phi_paper, rtol=1e-13, atol=1e-14)
        assert float(cos_w) == pytest.approx(cos_paper, rel=1e-13, abs=1e-14)
        assert phi @ phi == pytest.approx(cos_paper**2 + np.sin(w_p) ** 2, rel=1e-13)


def _rest_centre(beta, a, t_obs):
    """Sphere centre in its rest frame, origin at the observation event (t_obs, 0)."""
    p = a + beta * t_obs
    bh = beta / np.linalg.norm(beta)
    g = 1 / np.sqrt(1 - beta @ beta)
    return p + (g - 1) * (bh @ p) * bh


def test_boosted_cone_is_the_engines_silhouette():
    """Rest-frame tangent points of a moving sphere, pushed through the numeric engine, are
    seen along boost_null_direction, all at one angle from boost_cone's axis: a circle."""
    gen = rng()
    n_done = 0
    psis = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    while n_done < 12:
        beta = gen.normal(size=3)
        beta *= gen.uniform(0.1, 0.95) / np.linalg.norm(beta)
        a, t_obs, rad = gen.uniform(-6, 6, 3), gen.uniform(-8, 8), gen.uniform(0.3, 2)
        c = _rest_centre(beta, a, t_obs)
        if np.linalg.norm(c) < 1.5 * rad:
            continue
        n_done += 1
        cone = S.tangent_cone_rest(c, rad)
        img = S.boost_cone(cone, beta)
        axis_s = np.array([float(v) for v in img.axis])
        cos_s = float(img.cos_half_angle)
        L = np.sqrt(c @ c - rad**2)
        m = rc.Inertial(beta, a=a)
        for psi in psis:
            n_p = np.array([float(v) for v in cone.generator(psi)])
            xp = L * n_p - c
            assert np.linalg.norm(xp) == pytest.approx(rad, rel=1e-12)
            x_app = rc.apparent_position(m, xp, t_obs)
            n_eng = x_app / np.linalg.norm(x_app)
            n_sym = np.array([float(v) for v in S.boost_null_direction(n_p, beta)])
            np.testing.assert_allclose(n_sym, n_eng, atol=1e-12)
            assert n_eng @ axis_s == pytest.approx(cos_s, abs=1e-12)


def test_boosted_generators_are_tangent_to_the_apparent_sphere():
    """The paper's silhouette constraint eps_ijk x^i d_theta x^j d_phi x^k = 0 holds at the
    images of the rest-frame tangent points (and not at other points)."""
    half = sp.Rational(1, 2)
    X = S.apparent_sphere(beta=sp.Rational(4, 5), t_obs=3 * half, r=1, a=(half, 3, 1))
    J = (X, X.diff(th), X.diff(ph))
    f = S.lambdify_map(sp.Matrix.hstack(*J).det(), [th, ph])
    scale = S.lambdify_map(sp.sqrt(J[0].dot(J[0]) * J[1].dot(J[1]) * J[2].dot(J[2])), [th, ph])
    beta, t_obs, rad, a = 0.8, 1.5, 1.0, np.array([0.5, 3.0, 1.0])
    c = _rest_centre(np.array([beta, 0, 0]), a, t_obs)
    cone = S.tangent_cone_rest(c, rad)
    L = np.sqrt(c @ c - rad**2)
    for psi in np.linspace(0.1, 2 * np.pi, 7):
        xp = L * np.array([float(v) for v in cone.generator(psi)]) - c
        theta = np.arccos(xp[2] / rad)
        phi = np.arctan2(xp[0], xp[1])              # the paper's x = r sin(t) sin(p)
        assert abs(f(theta, phi)) < 1e-12 * scale(theta, phi)
        assert abs(f(theta + 0.3, phi)) > 1e-3 * scale(theta + 0.3, phi)


def test_tangent_cone_rest_fig9():
    cone = S.tangent_cone_rest((2, 0, 2), 1)
    assert sp.simplify(cone.cos_half_angle - sp.sqrt(7) / (2 * sp.sqrt(2))) == 0
    assert sp.simplify(cone.cos_half_angle**2 + cone.sin_half_angle**2) == 1
    n = cone.generator(sp.Rational(7, 10))
    assert sp.simplify(n.dot(n) - 1) == 0
    assert sp.simplify(n.dot(cone.axis) - cone.cos_half_angle) == 0
    # boost_null_direction: aberration of a transverse ray, cos(theta) = beta (doppler14)
    nn = S.boost_null_direction((0, 1, 0), sp.Rational(3, 5))
    assert list(nn) == [-sp.Rational(3, 5), sp.Rational(4, 5), 0]


# ----------------------------------------------------------------------- helpers and errors
def test_lambdify_map_shapes():
    f = S.lambdify_map(sp.Matrix([b * T, 2, T]), [b, T])
    out = f(np.array([0.1, 0.2]), 3.0)
    assert out.shape == (2, 3)
    np.testing.assert_allclose(out, [[0.3, 2, 3], [0.6, 2, 3]])
    g = S.lambdify_map(sp.Integer(5), [b])
    assert g(np.zeros(4)).shape == (4,)
    with pytest.raises(ValueError, match="args"):
        S.lambdify_map(b, ["beta"])


def test_bad_input():
    with pytest.raises(rc.RelativityError, match="beta"):
        S.apparent_map_inertial(beta=1)
    with pytest.raises(rc.RelativityError, match="beta"):
        S.apparent_sphere(beta=-1.5)
    with pytest.raises(rc.RelativityError, match="beta"):
        S.apparent_map_inertial(beta=float("nan"))
    with pytest.raises(rc.RelativityError, match="t_obs"):
        S.apparent_map_inertial(t_obs=sp.oo)
    with pytest.raises(rc.RelativityError, match="beta"):
        S.boost_null_direction((1, 0, 0), [0.8, 0.7, 0])
    with pytest.raises(ValueError, match="xp"):
        S.apparent_map_inertial(xp=(1, 2))
    with pytest.raises(ValueError, match="X"):
        S.induced_metric([th, ph], th, ph)
    with pytest.raises(ValueError, match="u"):
        S.gaussian_curvature(S.paper_sphere(), "theta", ph)
    with pytest.raises(ValueError, match="g"):
        S.gaussian_curvature_from_metric([[1, 0, 0], [0, 1, 0]], th, ph)
    with pytest.raises(ValueError, match="center"):
        S.tangent_cone_rest((0.5, 0, 0), 1)
    with pytest.raises(ValueError, match="radius"):
        S.tangent_cone_rest((3, 0, 0), 0)
    with pytest.raises(rc.RelativityError, match="xp"):
        S.apparent_map_inertial(xp=(1, sp.nan, 0))


def test_layering():
    """Core module: stdlib + numpy + sympy only; ``import relcourse`` does not load it."""
    tree = ast.parse(pathlib.Path(S.__file__).read_text())
    roots = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            roots |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0:
            roots.add(node.module.split(".")[0])
    assert roots <= {"dataclasses", "functools", "types", "numpy", "sympy"}
    code = "import sys, relcourse; print('relcourse.symbolic' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"
