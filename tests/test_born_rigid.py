"""Tests of relcourse.born_rigid: Born-rigid and equally accelerated bodies.

Every expected value comes from an independent computation: a 60-digit mpmath bisection
on the *literal* hyperbola (x - x_P)^2 - (t - t_P)^2 = (1/alpha + l)^2 (no closed form),
the paper's equations as corrected in the errata checklist (book/errata.md), derivations written
out here, finite differences, or the generic root finder (method="solve").
"""

import math

import mpmath as mp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import relcourse as rc

EPS = np.finfo(float).eps


# ----------------------------------------------------------------------- references
def _mp_setup(alpha, v0, x0, xp, equal=False):
    al = mp.mpf(float(alpha))
    v = mp.mpf(float(v0))
    X0 = [mp.mpf(float(c)) for c in x0]
    P = [mp.mpf(float(c)) for c in xp]
    g0 = 1 / mp.sqrt(1 - v * v)
    tP = -g0 * v / al
    if equal:  # Bell: the reference worldline shifted by l/gamma0
        R = 1 / al
        xP = X0[0] + P[0] / g0 - g0 / al
    else:
        R = 1 / al + P[0]
        xP = X0[0] - g0 / al
    y, z = X0[1] + P[1], X0[2] + P[2]

    def pos(t):
        return [xP + mp.sqrt(R * R + (t - tP) ** 2), y, z]

    return pos, tP, xP


def mp_position(alpha, v0, x0, xp, t, equal=False, dps=60):
    with mp.workdps(dps):
        pos, _, _ = _mp_setup(alpha, v0, x0, xp, equal)
        return np.array([float(c) for c in pos(mp.mpf(float(t)))])


def mp_emission(alpha, v0, x0, xp, t_obs, equal=False, dps=60):
    """(t_em, x_em) by bisection on g(t) = t_obs - t - |x(t)| at ``dps`` digits."""
    with mp.workdps(dps):
        pos, _, _ = _mp_setup(alpha, v0, x0, xp, equal)
        T = mp.mpf(float(t_obs))

        def g(t):
            return T - t - mp.sqrt(sum(c * c for c in pos(t)))

        hi = T
        step = 1 + abs(pos(T)[0])
        lo = T - step
        k = 0
        while g(lo) <= 0:
            step *= 2
            lo = T - step
            k += 1
            assert k < 4000, "not visible"
        for _ in range(int(3.5 * dps) + 40 + k):
            mid = (lo + hi) / 2
            if g(mid) > 0:
                lo = mid
            else:
                hi = mid
        t = (lo + hi) / 2
        return float(t), np.array([float(c) for c in pos(t)])


def mp_one_minus_nv_and_doppler(alpha, v0, x0, xp, t_em, dps=60):
    """1 - n.v and D = 1/(gamma (1 - n.v)) at emission time t_em, at ``dps`` digits."""
    with mp.workdps(dps):
        pos, tP, _ = _mp_setup(alpha, v0, x0, xp)
        t = mp.mpf(t_em)
        R = 1 / mp.mpf(float(alpha)) + mp.mpf(float(xp[0]))
        X = pos(t)
        r = mp.sqrt(sum(c * c for c in X))
        T = t - tP
        vx = T / mp.sqrt(R * R + T * T)
        om = 1 + X[0] * vx / r
        return float(om), float(1 / (mp.sqrt(R * R + T * T) / R * om))


def mp_g_far_past(alpha, v0, x0, xp, t_obs, equal=False):
    """g(t) = t_obs - t - |x(t)| at t = -1e40: its sign says whether the point is visible."""
    with mp.workdps(120):
        pos, _, _ = _mp_setup(alpha, v0, x0, xp, equal)
        t = mp.mpf("-1e40")
        return float(mp.mpf(float(t_obs)) - t - mp.sqrt(sum(c * c for c in pos(t))))


def _points(rng, alpha, size, scale):
    """Normal offsets times ``scale``, with l kept inside the rigid limit 1 + alpha*l > 0."""
    xp = rng.normal(size=size) * scale
    xp[..., 0] = np.maximum(xp[..., 0], -0.9 / alpha)
    return xp


def _rel(a, b, floor=0.0):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return np.max(np.abs(a - b) / np.maximum(np.abs(b), floor))


# ----------------------------------------------------------------------- validation
@pytest.mark.parametrize("alpha", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_alpha_raises(alpha):
    with pytest.raises(rc.RelativityError, match="alpha"):
        rc.BornRigid(alpha)
    with pytest.raises(rc.RelativityError, match="alpha"):
        rc.EqualAcceleration(alpha)


def test_alpha_must_be_scalar():
    with pytest.raises(ValueError, match="alpha"):
        rc.BornRigid([0.5, 0.5])


@pytest.mark.parametrize("v0", [1.0, -1.0, 1.5, float("nan"), float("-inf")])
def test_bad_v0_raises(v0):
    with pytest.raises(rc.RelativityError, match="v0"):
        rc.BornRigid(0.5, v0=v0)
    with pytest.raises(rc.RelativityError, match="v0"):
        rc.EqualAcceleration(0.5, v0=v0)


def test_v0_must_be_scalar():
    with pytest.raises(ValueError, match="v0") as info:
        rc.BornRigid(0.5, v0=[0.1, 0.0, 0.0])
    assert not isinstance(info.value, rc.RelativityError)


def test_x0_validation():
    with pytest.raises(ValueError, match="x0"):
        rc.BornRigid(0.5, x0=(1.0, 2.0))
    with pytest.raises(rc.RelativityError, match="x0"):
        rc.BornRigid(0.5, x0=(1.0, float("nan"), 0.0))


def test_points_beyond_the_pivot_raise_with_count_and_limit():
    m = rc.BornRigid(0.5)
    xp = np.zeros((10, 3))
    xp[:3, 0] = [-2.0, -2.5, -7.0]   # 1 + alpha*l = 0, -0.25, -2.5
    with pytest.raises(rc.RelativityError) as info:
        m.check_points(xp)
    msg = str(info.value)
    assert "3 of 10" in msg and "-1/alpha = -2" in msg and "1 + alpha*l > 0" in msg
    for call in (
        lambda: m.position(xp, 0.0),
        lambda: m.velocity(xp, 0.0),
        lambda: m.proper_acceleration(xp),
        lambda: m.first_visible(xp),
        lambda: rc.apparent_position(m, xp, 1.0),
        lambda: rc.emission_time(m, xp, 1.0, method="solve"),
    ):
        with pytest.raises(rc.RelativityError, match="3 of 10"):
            call()
    # just inside the limit is fine
    ok = np.array([[-2.0 + 1e-9, 0.0, 0.0]])
    assert np.all(np.isfinite(rc.apparent_position(m, ok, 1.0)))


def test_equal_acceleration_has_no_length_limit():
    ships = rc.EqualAcceleration(0.5)
    x = rc.apparent_position(ships, [[-10.0, 0, 0], [0.0, 0, 0]], 0.0)
    assert np.all(np.isfinite(x))


def test_bad_points_and_times():
    m = rc.BornRigid(0.5)
    with pytest.raises(ValueError, match="xp"):
        m.position([1.0, 2.0], 0.0)
    with pytest.raises(rc.RelativityError, match="xp"):
        m.position([float("nan"), 0, 0], 0.0)
    with pytest.raises(rc.RelativityError, match="t_obs"):
        rc.emission_time(m, [0, 0, 0], float("inf"))


# ------------------------------------------------------------------------ worldlines
MOTIONS = [
    (0.5, 0.0, (0.0, 0.0, 0.0)),
    (0.9, 0.5, (1.0, 0.0, 0.0)),
    (10.0, 0.2, (1.0, 3.0, 3.0)),
    (2.0, -0.99, (-3.0, 0.5, 0.2)),
    (1e-3, 0.9, (5.0, -2.0, 1.0)),
]


@pytest.mark.parametrize("alpha,v0,x0", MOTIONS)
def test_position_is_the_literal_hyperbola(alpha, v0, x0):
    rng = np.random.default_rng(1)
    m = rc.BornRigid(alpha, v0, x0)
    for _ in range(20):
        xp = _points(rng, alpha, 3, min(3.0, 0.4 / alpha))
        t = rng.uniform(-30.0, 30.0)
        ref = mp_position(alpha, v0, x0, xp, t)
        got = m.position(xp, t)
        assert np.all(np.abs(got - ref) <= 4 * EPS * (np.abs(ref) + abs(t) + 1.0))


def test_pivot_and_initial_conditions():
    alpha, v0, x0 = 0.9, 0.5, (1.0, 2.0, -1.0)
    m = rc.BornRigid(alpha, v0, x0)
    g0 = 1 / math.sqrt(1 - v0**2)
    t_p, x_p = m.pivot
    assert t_p == pytest.approx(-g0 * v0 / alpha, rel=1e-15)
    assert x_p == pytest.approx(x0[0] - g0 / alpha, rel=1e-15)
    assert np.allclose(m.position([0, 0, 0], 0.0), x0, rtol=0, atol=1e-15)
    assert m.velocity([0, 0, 0], 0.0) == pytest.approx([v0, 0, 0], abs=1e-15)
    # starting from rest: no contraction at t = 0
    r = rc.BornRigid(0.5)
    assert np.allclose(r.position([[1.5, 2.0, 3.0]], 0.0), [[1.5, 2.0, 3.0]], rtol=1e-15)
    assert rc.BornRigid(0.5).pivot == (0.0, -2.0)


def test_paper_eqs_34_35_parametric_worldline():
    # eqs. (34)-(35): x(tau), t(tau) of the point l', with tau its own proper time scaled.
    alpha, v0, x0 = 0.9, 0.5, 1.0
    m = rc.BornRigid(alpha, v0, (x0, 0, 0))
    g0 = 1 / math.sqrt(1 - v0**2)
    for lp in (-0.5, 0.0, 3.0):
        for tau in (-2.0, -0.3, 0.0, 1.1, 4.0):
            arg = alpha * tau / (1 + alpha * lp)
            x_tau = (x0 * alpha - g0 + math.cosh(arg) * (1 + alpha * lp)) / alpha
            t_tau = -v0 * g0 / alpha + (1 / alpha + lp) * math.sinh(arg)
            assert m.position([lp, 0, 0], t_tau)[0] == pytest.approx(x_tau, rel=1e-13, abs=1e-13)


def test_paper_eq_36_corrected_values():
    # erratum 43: the true value 4.6036 (the misprinted eq. 36 gives 4.9809), and
    # x(t = 0, l' = 0) = x0 (the printed form gives 0.136).
    assert rc.BornRigid(0.9, 0.5, (1, 0, 0)).position([3.0, 0, 0], 2.0)[0] == pytest.approx(
        4.6036, abs=5e-5)
    assert rc.BornRigid(1.0, 0.5).position([0, 0, 0], 0.0)[0] == pytest.approx(0.0, abs=1e-16)
    # the corrected eq. (36) itself, written out
    alpha, v, lp, t, x0 = 0.9, 0.5, 3.0, 2.0, 1.0
    s = math.sqrt(1 - v * v)
    x36 = (math.sqrt(s**2 * (1 + lp * alpha) ** 2 + (v + t * alpha * s) ** 2) - 1) / (
        alpha * s) + x0
    assert rc.BornRigid(alpha, v, (x0, 0, 0)).position([lp, 0, 0], t)[0] == pytest.approx(
        x36, rel=1e-14)


@pytest.mark.parametrize("alpha,v0,x0", MOTIONS[:4])
def test_velocity_and_proper_acceleration_from_finite_differences(alpha, v0, x0):
    m = rc.BornRigid(alpha, v0, x0)
    ls = np.array([-0.9 / alpha, -0.3 / alpha, 0.0, 1.0, 5.0])
    xp = np.stack([ls, np.ones_like(ls), np.zeros_like(ls)], axis=1)
    for t in np.array([-2.0, 0.0, 0.7, 2.0]) / alpha:   # gamma <= 20 for every point
        h = 1e-3 / alpha
        x = lambda s: m.position(xp, s)[:, 0]  # noqa: E731
        v = lambda s: m.velocity(xp, s)[:, 0]  # noqa: E731
        # Richardson-extrapolated central differences (error O(h^4))
        dx = (8 * (x(t + h / 2) - x(t - h / 2)) - (x(t + h) - x(t - h))) / (6 * h)
        dv = (8 * (v(t + h / 2) - v(t - h / 2)) - (v(t + h) - v(t - h))) / (6 * h)
        assert np.allclose(v(t), dx, rtol=1e-8, atol=1e-9)
        gamma = 1 / np.sqrt(1 - v(t) ** 2)
        a_proper = gamma**3 * dv  # 1-D proper acceleration
        assert np.allclose(a_proper, alpha / (1 + alpha * ls), rtol=1e-6)
        assert np.allclose(m.proper_acceleration(xp), alpha / (1 + alpha * ls), rtol=1e-15)
    assert np.all(m.velocity(xp, 3.0)[:, 1:] == 0)


def test_paper_eq_30_right_end_acceleration():
    lp, alpha = 10.0, 0.15
    m = rc.BornRigid(alpha)
    assert float(m.proper_acceleration([lp / 2, 0, 0])) == pytest.approx(
        2 * alpha / (2 + alpha * lp), rel=1e-15)


def test_tiny_alpha_worldline_has_no_cancellation():
    # the literal x_P + sqrt(...) would lose all digits here; compare with 60 digits
    for alpha in (1e-8, 1e-12, 1e-200):
        m = rc.BornRigid(alpha, 0.6, (3.0, 0, 0))
        for l, t in ((0.0, 1.0), (2.5, -4.0), (-1.0, 10.0)):
            if alpha > 1e-30:   # 60 digits cannot resolve 1/alpha = 1e200
                ref = mp_position(alpha, 0.6, (3.0, 0, 0), (l, 0, 0), t)
                assert m.position([l, 0, 0], t)[0] == pytest.approx(ref[0], rel=4 * EPS)
            # and the inertial limit x0 + l/gamma0 + v0 t (differs by O(alpha))
            assert m.position([l, 0, 0], t)[0] == pytest.approx(
                3.0 + l * 0.8 + 0.6 * t, rel=1e-6)


# -------------------------------------------------------------------- emission times
def _cond(ev):
    return max(1.0, 1.0 / float(ev.one_minus_nv))


@pytest.mark.parametrize("alpha,v0,x0", [*MOTIONS, (1e-8, 0.6, (3.0, -1.0, 2.0)),
                                         (3e-4, 0.999999, (1e3, 1.0, 1.0))])
def test_emission_against_60_digit_reference(alpha, v0, x0):
    """Generic, near-horizon and large-t_obs cases: backward stable (error <= a few ulp of
    the problem's scale times its condition number 1/(1 - n.v))."""
    rng = np.random.default_rng(7)
    m = rc.BornRigid(alpha, v0, x0)
    for k in range(24):
        xp = _points(rng, alpha, 3, min(1.0, 0.3 / alpha))
        fv = float(m.first_visible(xp))
        kind = k % 3
        if kind == 0:      # near the visibility horizon
            t_obs = fv + 10 ** rng.uniform(-12, -2) * max(1.0, abs(fv))
        elif kind == 1:    # large t_obs
            t_obs = 10 ** rng.uniform(3, 12)
        else:
            t_obs = fv + rng.uniform(0.0, 30.0)
        te, xe = mp_emission(alpha, v0, x0, xp, t_obs)
        ev = rc.emission_event(m, xp, t_obs)
        assert bool(ev.visible)
        scale = abs(te) + abs(t_obs) + abs(fv)
        tol = 8 * EPS * scale * _cond(ev)
        assert abs(float(ev.t_em) - te) <= tol, (xp, t_obs)
        assert np.linalg.norm(ev.x_em - xe) <= tol + 8 * EPS * np.linalg.norm(xe)


def test_accurate_near_the_horizon_when_it_is_exactly_representable():
    # alpha = 0.5, v0 = 0, x0 = 0: the horizon -2 is exact, so nothing limits the accuracy
    # but the algorithm: the emission time runs off to -infinity and must stay accurate.
    m = rc.BornRigid(0.5)
    for k in range(1, 16):
        t_obs = -2.0 + 10.0**-k
        for xp in ([0.0, 0, 0], [1.5, 2.0, -1.0], [-1.9, 0.3, 0.0]):
            te, xe = mp_emission(0.5, 0.0, (0, 0, 0), xp, t_obs)
            ev = rc.emission_event(m, xp, t_obs)
            assert float(ev.t_em) == pytest.approx(te, rel=8 * EPS)
            assert ev.x_em == pytest.approx(xe, rel=8 * EPS, abs=8 * EPS * abs(te))
            # 1 - n.v (down to 1e-27 here) and the Doppler factor without cancellation
            om, D = mp_one_minus_nv_and_doppler(0.5, 0.0, (0, 0, 0), xp, te)
            assert float(ev.one_minus_nv) == pytest.approx(om, rel=16 * EPS)
            assert float(rc.doppler_factor(m, xp, t_obs)) == pytest.approx(D, rel=16 * EPS)
    # method="solve" cannot follow it (|v| rounds to 1 that far back): it says so
    # instead of returning a wrong number
    with pytest.raises(rc.RelativityError):
        rc.emission_time(m, [0, 0, 0], -2.0 + 1e-15, method="solve")


def test_tiny_alpha_matches_inertial():
    # alpha = 1e-8 against the inertial engine; the physical difference is O(alpha t^2)
    # (<= 1e-7 here), so 1e-6 relative agreement tests the absence of 1/alpha cancellation.
    rng = np.random.default_rng(3)
    for v0 in (0.0, 0.6, -0.95, 0.99):
        x0 = (3.0, -1.0, 2.0)
        m = rc.BornRigid(1e-8, v0, x0)
        mi = rc.Inertial([v0, 0, 0], x0)
        xp = rng.uniform(-2, 2, size=(500, 3))
        t = rng.uniform(-3, 3, size=500)
        a, b = rc.emission_event(m, xp, t), rc.emission_event(mi, xp, t)
        assert _rel(a.delay, b.delay) < 1e-6
        assert np.max(np.linalg.norm(a.x_em - b.x_em, axis=1) / b.delay) < 1e-6
        assert _rel(a.one_minus_nv, b.one_minus_nv) < 1e-6
        assert _rel(a.gamma_em, b.gamma_em) < 1e-6
        assert _rel(rc.doppler_factor(m, xp, t), rc.doppler_factor(mi, xp, t)) < 1e-6
        va, vb = rc.apparent_velocity(m, xp, t), rc.apparent_velocity(mi, xp, t)
        dv = np.linalg.norm(va - vb, axis=1) / np.maximum(np.linalg.norm(vb, axis=1), 1.0)
        assert np.max(dv) < 1e-6


def test_solve_agrees_with_closed_form():
    rng = np.random.default_rng(11)
    for alpha, v0, x0 in MOTIONS:
        m = rc.BornRigid(alpha, v0, x0)
        xp = _points(rng, alpha, (400, 3), min(2.0, 0.3 / alpha))
        fv = m.first_visible(xp)
        t = fv + rng.uniform(0.5, 40.0, size=400) * max(1.0, 0.1 / alpha)
        a = rc.emission_event(m, xp, t, method="exact")
        b = rc.emission_event(m, xp, t, method="solve")
        ok = a.one_minus_nv > 1e-3  # well conditioned: both are meaningful to 1e-12
        assert ok.mean() > 0.5
        scale = np.abs(t) + np.abs(a.t_em)
        assert np.max((np.abs(a.t_em - b.t_em) / scale)[ok]) < 1e-12
        assert np.max((np.linalg.norm(a.x_em - b.x_em, axis=1) / scale)[ok]) < 1e-12
        # gamma and 1 - n.v inherit the emission time's rounding amplified by
        # d(ln gamma)/dt = gamma^2 v a: allow for that condition number
        a_eff = m.proper_acceleration(xp)
        k = 1.0 + a.gamma_em**2 * a_eff * np.abs(a.t_em) + 1.0 / a.one_minus_nv
        assert np.max((np.abs(a.one_minus_nv / b.one_minus_nv - 1) / k)[ok]) < 1e-12
        assert np.max((np.abs(a.gamma_em / b.gamma_em - 1) / k)[ok]) < 1e-12


def test_doppler_and_apparent_velocity_from_their_definitions():
    # D = d(tau_emitter)/d(t_obs) and v_app = d(x_app)/d(t_obs), by finite differences of
    # emission times; tau of a hyperbola point: R asinh((t - t_P)/R).
    alpha, v0, x0 = 0.5, 0.3, (2.0, 1.0, 0.0)
    m = rc.BornRigid(alpha, v0, x0)
    t_p, _ = m.pivot
    xp = np.array([[0.0, 0, 0], [1.0, 2.0, 0.5], [-1.5, -1.0, 0.0], [3.0, 0.0, 0.0]])
    R = 1 / alpha + xp[:, 0]
    tau = lambda t: R * np.arcsinh((t - t_p) / R)  # noqa: E731
    def d(f, t0, h=1e-3):
        return (8 * (f(t0 + h / 2) - f(t0 - h / 2)) - (f(t0 + h) - f(t0 - h))) / (6 * h)

    def tau_at_emission(s):
        return tau(rc.emission_time(m, xp, s))

    def x_app(s):
        return rc.apparent_position(m, xp, s)

    for t_obs in (-0.5, 0.5, 3.0, 12.0):      # the horizon is at -0.7255
        assert np.allclose(rc.doppler_factor(m, xp, t_obs), d(tau_at_emission, t_obs),
                           rtol=1e-8)
        assert np.allclose(rc.apparent_velocity(m, xp, t_obs), d(x_app, t_obs), rtol=1e-7,
                           atol=1e-9)
        # and the velocity at emission is the worldline's
        ev = rc.emission_event(m, xp, t_obs)
        assert np.allclose(ev.v_em, m.velocity(xp, ev.t_em), rtol=1e-15, atol=0)


def test_not_yet_visible_is_nan_not_an_error():
    m = rc.BornRigid(0.5, 0.3, (2.0, 1.0, 0.0))
    fv = float(m.first_visible([0, 0, 0]))
    xp = np.array([[0.0, 0, 0], [1.0, 1.0, 1.0]])
    t = np.array([[fv - 1.0], [fv], [np.nextafter(fv, np.inf)], [fv + 1.0]])
    ev = rc.emission_event(m, xp, t)
    assert ev.t_em.shape == (4, 2) and ev.x_em.shape == (4, 2, 3)
    expect = np.array([[False, False], [False, False], [True, True], [True, True]])
    assert np.array_equal(ev.visible, expect)
    assert np.array_equal(rc.visible(m, xp, t), expect)
    for field in (ev.t_em, ev.one_minus_nv, ev.gamma_em):
        assert np.all(np.isnan(field[~expect])) and np.all(np.isfinite(field[expect]))
    assert np.all(np.isnan(ev.x_em[~expect])) and np.all(np.isnan(ev.v_em[~expect]))
    assert np.all(np.isfinite(ev.x_em[expect]))
    assert np.all(np.isnan(rc.doppler_factor(m, xp, t)[:2]))
    # the generic solver agrees on the mask
    assert np.array_equal(rc.emission_event(m, xp, t[[0, 1, 3]], method="solve").visible,
                          expect[[0, 1, 3]])


def test_broadcasting_points_against_times():
    m = rc.BornRigid(0.5)
    xp = np.random.default_rng(0).normal(size=(7, 3)) * 0.5
    t = np.linspace(-1, 5, 4)[:, None]
    ev = rc.emission_event(m, xp, t)
    assert ev.t_em.shape == (4, 7)
    for i in range(4):
        assert np.array_equal(ev.t_em[i], rc.emission_time(m, xp, float(t[i, 0])))


# ------------------------------------------------------------------- visibility horizon
@pytest.mark.parametrize("alpha,v0,x0", MOTIONS)
def test_first_visible_is_the_same_for_every_point_and_matches_brute_force(alpha, v0, x0):
    # erratum 53: threshold x0 - sqrt((1+v)/(1-v))/alpha, independent of l and y
    m = rc.BornRigid(alpha, v0, x0)
    expected = x0[0] - math.sqrt((1 + v0) / (1 - v0)) / alpha
    rng = np.random.default_rng(5)
    xp = _points(rng, alpha, (6, 3), min(2.0, 0.4 / alpha))
    assert np.allclose(m.first_visible(xp), expected, rtol=1e-15, atol=0)
    d = 1e-6 * max(1.0, abs(expected))
    for p in xp:
        assert mp_g_far_past(alpha, v0, x0, p, expected + d) > 0   # some emission exists
        assert mp_g_far_past(alpha, v0, x0, p, expected - d) < 0   # none: never visible


def test_invisibility_criterion_minus_one_over_alpha():
    # v0 = x0 = 0: nothing is visible before t_obs = -1/alpha, whatever l, y, z
    for alpha in (0.1, 0.5, 2.0):
        m = rc.BornRigid(alpha)
        xp = np.array([[0, 0, 0], [-0.99 / alpha, 0, 0], [3.0, 5.0, -2.0], [0, 100.0, 0]])
        assert np.all(m.first_visible(xp) == -1 / alpha)
        assert not rc.visible(m, xp, -1 / alpha).any()
        assert rc.visible(m, xp, -1 / alpha + 1e-9).all()
        # the image is at infinity at the threshold: very far just after it
        assert np.all(rc.apparent_position(m, xp, -1 / alpha + 1e-9)[:, 0] > 1e3)


def test_errata_row_66_fig30_threshold():
    m = rc.BornRigid(10.0, v0=0.2, x0=(1.0, 3.0, 3.0))
    assert float(m.first_visible([0, 0, 0])) == pytest.approx(0.878, abs=5e-4)
    line = np.stack([np.zeros(31), np.linspace(-15, 15, 31), np.zeros(31)], axis=1)
    seen = [bool(rc.visible(m, line, t).any()) for t in (-10.0, -5.0, 0.0, 5.0)]
    assert seen == [False, False, False, True]
    assert rc.visible(m, line, 5.0).all()


# ------------------------------------------------------------ paper checks, section 3.4
ALPHAS = (0.1, 0.5, 0.9, 3.0)


@pytest.mark.parametrize("alpha", ALPHAS)
def test_paper_eqs_37_38_39_point_from_rest(alpha):
    m = rc.BornRigid(alpha)
    # (closer to the horizon both the formulas and the problem are ill-conditioned in
    # float64; test_accurate_near_the_horizon_* covers that against 60 digits)
    x = np.concatenate([-1 / alpha + np.geomspace(1e-2, 1, 20) / alpha,
                        np.linspace(-0.5, 20, 30) / alpha])
    p = np.zeros(3)
    t37 = x * (0.5 + 1 / (2 + 2 * x * alpha))
    x38 = x**2 * alpha / (2 + 2 * x * alpha)
    v39 = 0.5 - 1 / (2 * (1 + x * alpha) ** 2)
    assert np.allclose(rc.emission_time(m, p, x), t37, rtol=1e-13, atol=1e-14 / alpha)
    assert np.allclose(rc.apparent_position(m, p, x)[:, 0], x38, rtol=1e-12, atol=1e-14 / alpha)
    assert np.allclose(rc.apparent_velocity(m, p, x)[:, 0], v39, rtol=1e-11, atol=1e-14)
    # eq. 39 is the derivative of eq. 38 and is 0 at t_obs = 0 (erratum 48)
    assert float(rc.apparent_velocity(m, p, 0.0)[0]) == pytest.approx(0.0, abs=1e-15)


def _xapp_branches(alpha, lp, x):
    """Eqs. (40)/(xapp1) and (40lol)/(xapp2) with their domains (errata 49-51)."""
    if alpha > -2 * lp / (lp**2 + x**2):
        t = (-2 * lp - lp**2 * alpha + 2 * x + x**2 * alpha) / (2 + 2 * x * alpha)
        xa = (2 * lp + lp**2 * alpha + x**2 * alpha) / (2 + 2 * x * alpha)
        return "xapp1", t, xa
    t = (-2 * lp - lp**2 * alpha - 2 * x + x**2 * alpha) / (-2 + 2 * x * alpha)
    xa = (2 * lp + lp**2 * alpha + x**2 * alpha) / (2 - 2 * x * alpha)
    assert abs(x) < math.sqrt((-2 * lp - lp**2 * alpha) / alpha)
    return "xapp2", t, xa


def test_paper_eqs_40_xapp1_xapp2():
    rng = np.random.default_rng(2)
    seen = set()
    for _ in range(600):
        alpha = 10 ** rng.uniform(-1.5, 0.7)
        lp = rng.uniform(-0.999, 3.0) / alpha
        x = -1 / alpha + 10 ** rng.uniform(-3, 1.3) / alpha
        branch, t, xa = _xapp_branches(alpha, lp, x)
        seen.add(branch)
        m = rc.BornRigid(alpha)
        ev = rc.emission_event(m, [lp, 0, 0], x)
        scale = abs(x) + abs(t) + abs(lp) + 1 / alpha
        assert abs(float(ev.t_em) - t) < 1e-12 * scale
        assert abs(float(ev.x_em[0]) - xa) < 1e-12 * scale
        assert (branch == "xapp2") == (float(ev.x_em[0]) < 0)   # erratum 51
    assert seen == {"xapp1", "xapp2"}
    # the paper's sqrt(3) for l' = -1, alpha = 0.5 (erratum 50)
    assert math.sqrt((2 - 0.5) / 0.5) == pytest.approx(math.sqrt(3))


def test_paper_eq_42_rod_length_and_its_domain_failure():
    def l_app(alpha, lp, x):
        m = rc.BornRigid(alpha)
        e = rc.apparent_position(m, [[lp / 2, 0, 0], [-lp / 2, 0, 0]], x)[:, 0]
        return e[0] - e[1]

    rng = np.random.default_rng(4)
    n_in = 0
    for _ in range(300):
        alpha = 10 ** rng.uniform(-1, 0.5)
        lp = rng.uniform(0.01, 1.99) / alpha         # l' < 2/alpha: a valid rigid rod
        x = -1 / alpha + 10 ** rng.uniform(-2, 1.5) / alpha
        if x * x >= lp / alpha - lp * lp / 4:         # rear end in the (xapp1) branch
            n_in += 1
            assert l_app(alpha, lp, x) == pytest.approx(lp / (1 + x * alpha), rel=1e-10)
    assert n_in > 100
    # erratum 54: alpha = .5, l' = 2, x_obs = 1: the true length 2.000, eq. (42) 1.333
    assert l_app(0.5, 2.0, 1.0) == pytest.approx(2.0, abs=5e-4)
    assert 2.0 / (1 + 0.5) == pytest.approx(1.333, abs=5e-4)
    # outside the domain: xapp1(l'/2) - xapp2(-l'/2)
    _, _, front = _xapp_branches(0.5, 1.0, 1.0)
    b, _, rear = _xapp_branches(0.5, -1.0, 1.0)
    assert b == "xapp2" and l_app(0.5, 2.0, 1.0) == pytest.approx(front - rear, rel=1e-13)
    # funky: continuous at sqrt(3) (1.0718), only the slope jumps (erratum 52)
    s3 = math.sqrt(3)
    vals = [l_app(0.5, 2.0, s3 + d) for d in (-1e-7, 0.0, 1e-7)]
    assert vals[1] == pytest.approx(1.0718, abs=5e-5)
    assert abs(vals[0] - vals[2]) < 1e-5
    h = 1e-4
    left = (l_app(0.5, 2.0, s3) - l_app(0.5, 2.0, s3 - h)) / h
    right = (l_app(0.5, 2.0, s3 + h) - l_app(0.5, 2.0, s3)) / h
    assert left == pytest.approx(-6.29, abs=0.02) and right == pytest.approx(-0.29, abs=0.02)


def _t43(alpha, y, x, sign):
    """Eqs. (43) (sign +1) / (43second) (sign -1), denominators corrected (erratum 55)."""
    num = 2 * x - x**3 * alpha**2 + x * y**2 * alpha**2
    root = math.sqrt(4 * y**2 + (x**2 - y**2) ** 2 * alpha**2)
    return (num + sign * root) / (2 * (1 - x**2 * alpha**2))


def test_paper_eq_43second_vertical_line():
    rng = np.random.default_rng(6)
    for _ in range(400):
        alpha = 10 ** rng.uniform(-1, 0.5)
        y = rng.uniform(-10, 10)
        x = -1 / alpha + 10 ** rng.uniform(-2, 1.5) / alpha
        if abs(abs(x * alpha) - 1) < 1e-3:
            continue
        m = rc.BornRigid(alpha)
        t = float(rc.emission_time(m, [0, y, 0], x))
        scale = abs(t) + abs(x) + abs(y) + 1
        assert abs(t - _t43(alpha, y, x, -1)) < 1e-10 * scale          # erratum 56
        if x > 1 / alpha:
            assert abs(t - _t43(alpha, y, x, +1)) > 1e-3                # '+' root spurious
    m = rc.BornRigid(0.5)
    assert float(rc.emission_time(m, [0, 1, 0], 3.0)) == pytest.approx(1.789, abs=5e-4)
    assert _t43(0.5, 1.0, 3.0, +1) == pytest.approx(-1.789, abs=5e-4)
    # at x_obs = 1/alpha the limit (1/alpha^2 - c^2)/(2c), c = 1/(2 alpha) + alpha y^2/2
    for alpha, y in ((0.5, 1.0), (2.0, 3.0), (0.3, 0.2)):
        c = 1 / (2 * alpha) + alpha * y**2 / 2
        assert float(rc.emission_time(rc.BornRigid(alpha), [0, y, 0], 1 / alpha)) == (
            pytest.approx((1 / alpha**2 - c**2) / (2 * c), rel=1e-13, abs=1e-14))
    assert float(rc.emission_time(m, [0, 1, 0], 2.0)) == pytest.approx(0.975, abs=1e-12)


def test_errata_rows_57_58_vertical_line():
    alpha = 0.5
    m = rc.BornRigid(alpha)
    ys = np.linspace(-8, 8, 33)
    line = np.stack([np.zeros_like(ys), ys, np.zeros_like(ys)], axis=1)
    ev = rc.emission_event(m, line, 0.0)
    assert np.allclose(ev.t_em, -np.sqrt(ys**2 + alpha**2 * ys**4 / 4), rtol=1e-14, atol=1e-15)
    assert np.allclose(ev.x_em[:, 0], alpha * ys**2 / 2, rtol=1e-13, atol=1e-15)
    assert np.array_equal(ev.x_em[:, 1], ys)
    for t_obs in (0.5, 2.0, 7.0):      # y-intercepts at +-t_obs
        x = rc.apparent_position(m, [[0, t_obs, 0], [0, -t_obs, 0]], t_obs)
        assert np.allclose(x[:, 0], 0.0, atol=1e-14)


def test_paper_eq_44_curvature_of_the_apparent_line_numerically():
    # curvature kappa = |x''| / (1 + x'^2)^(3/2) of the apparent curve x(y) at t_obs = 0,
    # from apparent points by Richardson-extrapolated differences (docs/numerics.md: ~1e-7)
    for alpha in (0.2, 0.5, 1.5):
        m = rc.BornRigid(alpha)
        for y in (-3.0, -0.7, 0.0, 0.4, 2.0):
            def xa(h, y=y, m=m):
                return float(rc.apparent_position(m, [0.0, y + h, 0.0], 0.0)[0])

            def d1(h):
                return (xa(h) - xa(-h)) / (2 * h)

            def d2(h):
                return (xa(h) - 2 * xa(0.0) + xa(-h)) / h**2

            h = 1e-3
            x1 = (4 * d1(h / 2) - d1(h)) / 3
            x2 = (4 * d2(h / 2) - d2(h)) / 3
            kappa = abs(x2) / (1 + x1**2) ** 1.5
            assert kappa == pytest.approx(alpha / (1 + y**2 * alpha**2) ** 1.5, rel=1e-6)


def _t45_corrected(alpha, v, y):
    return (v * alpha * y**2 - abs(y) * math.sqrt(4 + alpha**2 * y**2)) / (2 * math.sqrt(1 - v**2))


def test_paper_eq_45_corrected_sign():
    # erratum 60: t_em = (v alpha y^2 - |y| sqrt(4 + alpha^2 y^2)) / (2 sqrt(1 - v^2))
    rng = np.random.default_rng(8)
    for _ in range(200):
        alpha, v, y = 10 ** rng.uniform(-1, 0.5), rng.uniform(-0.95, 0.95), rng.uniform(-5, 5)
        t = float(rc.emission_time(rc.BornRigid(alpha, v), [0, y, 0], 0.0))
        assert t == pytest.approx(_t45_corrected(alpha, v, y), rel=1e-11, abs=1e-14)
        assert t <= 0.0
    m = rc.BornRigid(1.0, 0.5)
    ev = rc.emission_event(m, [0, 1.0, 0], 0.0)
    assert float(ev.t_em) == pytest.approx(-1.0023, abs=5e-5)
    printed = (1.0 * math.sqrt(4 + 1.0) - 0.5 * 1.0) / (2 * math.sqrt(0.5) * math.sqrt(1.5))
    assert printed == pytest.approx(-float(ev.t_em), rel=1e-12)   # the printed value is -t_em
    assert float(ev.x_em[0]) == pytest.approx(-0.068, abs=5e-4)
    assert float(m.position([0, 1.0, 0], printed)[0]) == pytest.approx(0.715, abs=5e-4)


def test_errata_row_61_corner_at_y0_when_v0_nonzero():
    alpha, v = 0.5, 0.9
    m = rc.BornRigid(alpha, v)
    g = 1 / math.sqrt(1 - v * v)
    h = 1e-6
    x = rc.apparent_position(m, [[0, -h, 0], [0, 0, 0], [0, h, 0]], 0.0)[:, 0]
    assert (x[2] - x[1]) / h == pytest.approx(-v * g, rel=1e-5)
    assert (x[1] - x[0]) / h == pytest.approx(v * g, rel=1e-5)


def _paper_sphere_points(r, n=9):
    th, ph = np.meshgrid(np.linspace(0, np.pi, n), np.linspace(0, 2 * np.pi, 2 * n))
    th, ph = th.ravel(), ph.ravel()
    pts = np.stack([r * np.sin(th) * np.sin(ph), r * np.sin(th) * np.cos(ph), r * np.cos(th)], 1)
    return th, ph, pts


def test_paper_eqs_47_49_sphere_at_t_obs_0():
    for alpha, r in ((0.5, 1.0), (0.9, 1.0), (0.2, 4.9), (3.0, 0.3)):
        m = rc.BornRigid(alpha)
        th, ph, pts = _paper_sphere_points(r)
        ev = rc.emission_event(m, pts, 0.0)
        s = np.sin(th) * np.sin(ph)
        t47 = -(r / 2) * np.sqrt(4 + r**2 * alpha**2 + 4 * r * alpha * s)   # erratum 63
        assert np.allclose(ev.t_em, t47, rtol=1e-13)
        x49 = r * s + r**2 * alpha / 2
        assert np.allclose(ev.x_em[:, 0], x49, rtol=1e-13, atol=1e-14)
        assert np.array_equal(ev.x_em[:, 1:], pts[:, 1:])
        # shape unchanged: a sphere of radius r about (r^2 alpha/2, 0, 0)
        centre = np.array([r**2 * alpha / 2, 0, 0])
        assert np.allclose(np.linalg.norm(ev.x_em - centre, axis=1), r, rtol=1e-13)


def test_paper_eq_50_circle():
    m = rc.BornRigid(0.5)
    th = np.linspace(0, 2 * np.pi, 25)
    pts = np.stack([np.cos(th), np.sin(th), np.zeros_like(th)], 1)
    x = rc.apparent_position(m, pts, 0.0)
    assert np.allclose(x[:, 0], 0.25 + np.cos(th), rtol=1e-14, atol=1e-15)
    assert np.array_equal(x[:, 1], pts[:, 1])


def test_paper_eq_51_alpha_to_zero_limit():
    # erratum 62: the limit of the apparent line at x_obs = 0 is x = -v gamma |y|
    for v in (0.3, 0.7, -0.5):
        g = 1 / math.sqrt(1 - v * v)
        ys = np.linspace(-5, 5, 21)
        line = np.stack([np.zeros_like(ys), ys, np.zeros_like(ys)], 1)
        x = rc.apparent_position(rc.BornRigid(1e-7, v), line, 0.0)[:, 0]
        assert np.allclose(x, -v * g * np.abs(ys), rtol=1e-5, atol=1e-12)
        # the same as the inertial eq. (23) at x_obs = 0
        xi = rc.apparent_position(rc.Inertial([v, 0, 0]), line, 0.0)[:, 0]
        assert np.allclose(x, xi, rtol=1e-5, atol=1e-12)


# -------------------------------------------------------------------- property tests
@st.composite
def scenarios(draw):
    alpha = 10 ** draw(st.floats(-3, 1))
    v0 = draw(st.floats(-0.99, 0.99))
    x0 = tuple(draw(st.floats(-10, 10)) for _ in range(3))
    n = draw(st.integers(1, 6))
    ls = [draw(st.floats(-0.95, 3.0)) / alpha for _ in range(n)]
    ys = [draw(st.floats(-10, 10)) for _ in range(n)]
    zs = [draw(st.floats(-10, 10)) for _ in range(n)]
    xp = np.stack([ls, ys, zs], axis=1)
    return alpha, v0, x0, xp


@settings(max_examples=60)
@given(scenarios(), st.lists(st.floats(-12, 4), min_size=1, max_size=8))
def test_property_residual_on_the_past_light_cone(sc, log_offsets):
    alpha, v0, x0, xp = sc
    m = rc.BornRigid(alpha, v0, x0)
    fv = float(m.first_visible(xp[0]))
    t_obs = fv + (10.0 ** np.array(log_offsets)) * max(1.0, abs(fv))
    t = t_obs[:, None]
    ev = rc.emission_event(m, xp, t)
    assert ev.visible.all()
    r = np.linalg.norm(ev.x_em, axis=-1)
    # relative to the problem's lengths; 1e-9/alpha only matters when all of them vanish
    # (a point passing through the observer at t_obs = 0, where the residual is ~1e-60)
    lengths = max(np.max(np.abs(x0)), np.max(np.abs(xp)), 1e-9 / alpha)
    scale = np.maximum.reduce([np.abs(t + 0 * r), np.abs(ev.t_em), r, lengths + 0 * r])
    assert np.all(np.abs(t - ev.t_em - r) <= 1e-12 * scale)
    # the apparent position is on the worldline at t_em
    assert np.all(np.abs(ev.x_em - m.position(xp, ev.t_em)) <= 1e-12 * scale[..., None])
    # emission before observation
    r_em = np.linalg.norm(ev.x_em, axis=-1)
    assert np.all((ev.t_em < t) | ((ev.t_em == t) & (r_em == 0)))   # == only at the observer


@settings(max_examples=60)
@given(scenarios(), st.lists(st.floats(-6, 3), min_size=2, max_size=10, unique=True))
def test_property_t_em_strictly_increasing(sc, log_offsets):
    alpha, v0, x0, xp = sc
    m = rc.BornRigid(alpha, v0, x0)
    fv = float(m.first_visible(xp[0]))
    offs = np.sort(10.0 ** np.array(log_offsets))
    offs = offs[np.concatenate([[True], np.diff(offs) > 1e-6 * offs[1:]])]
    t_obs = fv + offs * max(1.0, abs(fv))
    te = rc.emission_time(m, xp, t_obs[:, None])
    assert np.all(np.diff(te, axis=0) > 0)


@settings(max_examples=60)
@given(scenarios(), st.lists(st.floats(-50, 50), min_size=2, max_size=20))
def test_property_visibility_never_turns_off(sc, times):
    alpha, v0, x0, xp = sc
    m = rc.BornRigid(alpha, v0, x0)
    fv = float(m.first_visible(xp[0]))
    t = np.sort(np.concatenate([np.array(times) * max(1.0, abs(fv)) / 10 + fv, [fv]]))
    vis = rc.visible(m, xp, t[:, None])
    assert not np.any(vis[:-1] & ~vis[1:])     # once True, True for every later t_obs
    ev = rc.emission_event(m, xp, t[:, None])
    assert np.array_equal(ev.visible, vis)
    assert np.array_equal(vis, t[:, None] > fv + 0 * xp[:, 0])


# -------------------------------------------------------------- Bell's spaceships
def test_equal_acceleration_worldlines_are_shifted_copies():
    alpha, v0, x0 = 0.5, 0.4, (1.0, -1.0, 2.0)
    ships = rc.EqualAcceleration(alpha, v0, x0)
    g0 = 1 / math.sqrt(1 - v0 * v0)
    ls = np.array([-8.0, -1.0, 0.0, 2.5])
    xp = np.stack([ls, np.ones(4), np.zeros(4)], 1)
    for t in (-3.0, 0.0, 4.0):
        ref = np.array([mp_position(alpha, v0, x0, p, t, equal=True) for p in xp])
        assert np.allclose(ships.position(xp, t), ref, rtol=1e-14, atol=1e-14)
        # every point: the reference worldline shifted by l/gamma0 (lab distance constant)
        x_ref = ships.position([0, 0, 0], t)[0]
        assert np.allclose(ships.position(xp, t)[:, 0] - x_ref, ls / g0, rtol=1e-13,
                           atol=1e-13)
        assert np.allclose(ships.velocity(xp, t), ships.velocity([0, 0, 0], t))
    assert np.all(ships.proper_acceleration(xp) == alpha)
    assert np.allclose(ships.first_visible(xp),
                       x0[0] + ls / g0 - math.sqrt((1 + v0) / (1 - v0)) / alpha, rtol=1e-15)


def test_equal_acceleration_emission_and_horizons():
    alpha, v0, x0 = 0.5, 0.4, (1.0, -1.0, 2.0)
    ships = rc.EqualAcceleration(alpha, v0, x0)
    rng = np.random.default_rng(9)
    xp = rng.normal(size=(50, 3)) * 3
    fv = ships.first_visible(xp)
    for p, f in zip(xp[:5], fv[:5], strict=True):
        assert mp_g_far_past(alpha, v0, x0, p, f + 1e-6, equal=True) > 0
        assert mp_g_far_past(alpha, v0, x0, p, f - 1e-6, equal=True) < 0
        te, xe = mp_emission(alpha, v0, x0, p, f + 3.0, equal=True)
        ev = rc.emission_event(ships, p, f + 3.0)
        assert float(ev.t_em) == pytest.approx(te, rel=1e-14, abs=1e-14)
        assert ev.x_em == pytest.approx(xe, rel=1e-13, abs=1e-13)
    t = np.median(fv)               # some points visible, some not: each its own horizon
    vis = rc.visible(ships, xp, t)
    assert 0 < vis.sum() < len(xp)
    assert np.array_equal(vis, t > fv)
    a = rc.emission_event(ships, xp, t, method="exact")
    b = rc.emission_event(ships, xp, fv + 5.0, method="solve")
    c = rc.emission_event(ships, xp, fv + 5.0, method="exact")
    assert np.array_equal(a.visible, vis) and np.all(np.isnan(a.t_em[~vis]))
    assert np.allclose(b.t_em, c.t_em, rtol=1e-12, atol=1e-12)


def test_proper_length_bell_common_frame_is_gamma_L0():
    # textbook: lab distance L0/gamma0 constant, so in the ships' common rest frame
    # L = gamma(t) L0 / gamma0
    for alpha, v0 in ((0.5, 0.0), (0.2, 0.6), (2.0, -0.3)):
        ships = rc.EqualAcceleration(alpha, v0)
        g0 = 1 / math.sqrt(1 - v0 * v0)
        t = np.linspace(-5, 20, 11)
        u = alpha * t + g0 * v0
        gamma_t = np.sqrt(1 + u * u)
        L = rc.proper_length(ships, 1.0, 3.5, t, frame="common")
        assert np.allclose(L, gamma_t * 2.5 / g0, rtol=1e-13)
        assert rc.proper_length(ships, 1.0, 3.5, 0.0, frame="common") == pytest.approx(2.5)


def test_proper_length_bell_rear_frame():
    # Hand derivation (v0 = 0): the rear at rapidity phi is at (sinh phi, cosh phi)/alpha
    # from its pivot (0, -1/alpha); its line of simultaneity runs through that pivot and
    # meets the front hyperbola (x + 1/alpha - L0)^2 - t^2 = 1/alpha^2 at distance
    # lam = L0 cosh phi + sqrt(L0^2 sinh^2 phi + 1/alpha^2) from it.
    for alpha, L0 in ((0.5, 1.0), (0.1, 3.0), (3.0, 0.2)):
        ships = rc.EqualAcceleration(alpha)
        t = np.linspace(0, 30, 13)
        phi = np.arcsinh(alpha * t)
        expected = L0 * np.cosh(phi) + np.sqrt(L0**2 * np.sinh(phi) ** 2 + 1 / alpha**2) - 1 / alpha
        L = rc.proper_length(ships, 0.0, L0, t)
        assert np.allclose(L, expected, rtol=1e-12)
        assert np.all(np.diff(L) > 0)             # the string stretches
        assert np.all(L >= rc.proper_length(ships, 0.0, L0, t, frame="common") * (1 - 1e-14))


@pytest.mark.parametrize("alpha,v0,x0", MOTIONS)
def test_proper_length_born_rigid_is_constant(alpha, v0, x0):
    m = rc.BornRigid(alpha, v0, x0)
    l_r = np.array([-0.9 / alpha, -0.2 / alpha, 0.0, 1.0])
    l_f = l_r + np.array([0.5, 2.0, 0.3, 7.0]) / max(alpha, 0.1)
    for t in (-20.0, -1.0, 0.0, 3.0, 50.0):
        L = rc.proper_length(m, l_r, l_f, t)
        assert np.allclose(L, l_f - l_r, rtol=1e-11)
    with pytest.raises(ValueError, match="common"):
        rc.proper_length(m, 0.0, 1.0, 3.0, frame="common")


def test_proper_length_inertial_and_validation():
    m = rc.Inertial([0.6, 0.0, 0.0])
    assert np.allclose(rc.proper_length(m, -1.0, 2.0, [-5.0, 0.0, 9.0]), 3.0, rtol=1e-14)
    assert np.allclose(rc.proper_length(m, -1.0, 2.0, 1.0, frame="common"), 3.0, rtol=1e-14)
    with pytest.raises(ValueError, match="l_front"):
        rc.proper_length(m, 1.0, 1.0, 0.0)
    with pytest.raises(ValueError, match="frame"):
        rc.proper_length(m, 0.0, 1.0, 0.0, frame="lab")
    with pytest.raises(rc.RelativityError, match="t"):
        rc.proper_length(m, 0.0, 1.0, float("nan"))
    with pytest.raises(TypeError, match="motion"):
        rc.proper_length("not a motion", 0.0, 1.0, 0.0)
