"""Issue 10, classes 5 and 9: method="solve" is accurate where the closed form is, or it
says that it cannot be; it never blames the library's own motions.

The library's motions give the solver a residual without cancellation, so "solve" must
agree with the closed form (and with an 80-digit reference) even at |beta| = 1 - 1e-16.
A position-only motion (a Worldline) is limited by the condition number 1/(1 - n.v);
where that leaves fewer than 8 digits the solver raises instead of answering.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from reference import inertial_emission_mp
from test_born_rigid import mp_emission

import relcourse as rc
from relcourse.motion import SOLVE_RTOL

EPS = np.finfo(float).eps


def test_issue_reproduction_near_c():
    # beta = 1 - 1e-16, t_obs = -1: "solve" gave -4.50e15, the closed form -9.007e15
    m = rc.Inertial([1 - 1e-16, 0, 0])
    t_ref, x_ref = inertial_emission_mp(m.beta, (0, 0, 0), (0, 0, 0), -1.0, dps=60)
    assert x_ref[0] < 0
    for method in ("exact", "solve"):
        assert float(rc.emission_time(m, [0, 0, 0], -1.0, method=method)) == pytest.approx(
            t_ref, rel=4 * EPS)
        np.testing.assert_allclose(rc.apparent_position(m, [0, 0, 0], -1.0, method=method),
                                   x_ref, rtol=4 * EPS)


@settings(max_examples=150, deadline=None)
@given(
    e=st.floats(-16, -1), sign=st.sampled_from([-1.0, 1.0]),
    c=st.floats(-1, 1), phi=st.floats(0, 2 * np.pi),
    a=st.tuples(*[st.floats(-1e3, 1e3)] * 3), xp=st.tuples(*[st.floats(-1e3, 1e3)] * 3),
    t=st.floats(-1e6, 1e6),
)
def test_solve_matches_an_80_digit_reference_close_to_c(e, sign, c, phi, a, xp, t):
    s = np.sqrt(1 - c * c)
    beta = (1 - 10.0**e) * np.array([s * np.cos(phi), s * np.sin(phi), c]) * sign
    try:
        m = rc.Inertial(beta, a)
    except rc.RelativityError:
        return
    t_ref, x_ref = inertial_emission_mp(m.beta, a, xp, t, dps=80)
    ev = rc.emission_event(m, xp, t, method="solve")
    # the same (backward-stable) accuracy as the closed form: the rounding of the inputs
    # (a + xp' + beta t) times the condition number 1/(1 - n.v)
    scale = max(1.0, abs(t), abs(t_ref), *np.abs(a), *np.abs(xp))
    cond = 1.0 / float(ev.one_minus_nv)
    assert abs(float(ev.t_em) - t_ref) <= 8 * EPS * scale * cond
    assert np.max(np.abs(ev.x_em - x_ref)) <= 8 * EPS * scale * cond
    exact = rc.emission_event(m, xp, t)
    assert abs(float(ev.t_em) - float(exact.t_em)) <= 16 * EPS * scale
    np.testing.assert_allclose(ev.x_em, exact.x_em, rtol=0, atol=16 * EPS * scale)
    assert float(ev.one_minus_nv) == pytest.approx(float(exact.one_minus_nv), rel=1e-9)


def test_position_only_motion_raises_when_the_answer_would_be_meaningless():
    fast = rc.Inertial([1 - 1e-16, 0, 0])
    w = rc.Worldline(fast.position, fast.velocity)     # the same motion, as a black box
    with pytest.raises(rc.RelativityError, match="ill-conditioned"):
        rc.emission_time(w, [0, 0, 0], -1.0, method="solve")
    # well within the bound it answers, and to its bound
    for beta in (0.0, 0.5, 0.99, 0.9999, 0.99999):
        m = rc.Inertial([beta, 0, 0])
        w = rc.Worldline(m.position, m.velocity)
        for t_obs in (-10.0, -1.0, 3.0):
            t_exact = float(rc.emission_time(m, [0, 0, 0], t_obs))
            t_w = float(rc.emission_time(w, [0, 0, 0], t_obs, method="solve"))
            scale = max(1.0, abs(t_obs), abs(t_exact))
            assert abs(t_w - t_exact) <= SOLVE_RTOL * scale
            ev = rc.emission_event(m, [0, 0, 0], t_obs)
            assert abs(t_w - t_exact) <= 16 * EPS * scale / float(ev.one_minus_nv)


def test_the_bound_is_the_real_error_of_a_position_only_solve():
    # Over a range of speeds the error of the black-box solve stays within
    # 16 eps scale / (1 - n.v): the statement of the README.
    rng = np.random.default_rng(5)
    worst = 0.0
    for _ in range(300):
        b = 1 - 10 ** rng.uniform(-7, 0)
        n = rng.normal(size=3)
        m = rc.Inertial(b * n / np.linalg.norm(n), rng.uniform(-10, 10, 3))
        w = rc.Worldline(m.position, m.velocity)
        xp, t = rng.uniform(-5, 5, 3), rng.uniform(-100, 100)
        ev = rc.emission_event(m, xp, t)
        try:
            t_w = float(rc.emission_time(w, xp, t, method="solve"))
        except rc.RelativityError:
            assert 1 / float(ev.one_minus_nv) > SOLVE_RTOL / (16 * EPS)
            continue
        scale = max(1.0, abs(t), abs(float(ev.t_em)))
        worst = max(worst, abs(t_w - float(ev.t_em)) * float(ev.one_minus_nv) / (EPS * scale))
    assert worst <= 16


def test_born_rigid_solve_where_the_speed_rounds_to_one():
    # issue: "BornRigid returned a speed |v| >= 1" whenever alpha*t >~ 1e8
    m = rc.BornRigid(1.0)
    for T in (1e8, 1e9, 1e12, 1e20, 1e100):
        exact = rc.emission_event(m, [0.5, 0.2, 0], T)
        solved = rc.emission_event(m, [0.5, 0.2, 0], T, method="solve")
        assert float(solved.t_em) == pytest.approx(float(exact.t_em), rel=8 * EPS)
        assert float(solved.gamma_em) == pytest.approx(float(exact.gamma_em), rel=1e-12)
        assert float(solved.one_minus_nv) == pytest.approx(float(exact.one_minus_nv),
                                                           rel=1e-12)
    # approaching at nearly c (v0 < 0, far away) is also fine
    m = rc.BornRigid(1.0, v0=-(1 - 1e-15), x0=[1e6, 0, 0])
    t_obs = float(m.first_visible([0, 0, 0])) + 1e3
    te, _ = mp_emission(1.0, -(1 - 1e-15), (1e6, 0, 0), (0, 0, 0), t_obs, dps=80)
    for method in ("exact", "solve"):
        ev = rc.emission_event(m, [0, 0, 0], t_obs, method=method)
        scale = abs(te) + abs(t_obs) + 1e6
        assert abs(float(ev.t_em) - te) <= 16 * EPS * scale / float(ev.one_minus_nv)


@settings(max_examples=80, deadline=None)
@given(log_alpha=st.floats(-12, 3), v0=st.floats(-0.999, 0.999),
       x0=st.tuples(*[st.floats(-100, 100)] * 3), xp=st.tuples(*[st.floats(-3, 3)] * 3),
       log_dt=st.floats(-3, 12), equal=st.booleans())
def test_born_rigid_solve_agrees_with_the_closed_form(log_alpha, v0, x0, xp, log_dt, equal):
    alpha = 10.0**log_alpha
    xp = np.array(xp)
    if not equal:
        xp[0] = max(xp[0], -0.5 / alpha)
    m = (rc.EqualAcceleration if equal else rc.BornRigid)(alpha, v0, x0)
    t_obs = float(m.first_visible(xp)) + 10.0**log_dt
    if not np.isfinite(t_obs):
        return
    a = rc.emission_event(m, xp, t_obs)
    try:
        b = rc.emission_event(m, xp, t_obs, method="solve")
    except rc.RelativityError as err:   # allowed only when truly ill-conditioned
        assert "ill-conditioned" in str(err) or "bracket" in str(err)
        assert float(a.one_minus_nv) < 1e-6
        return
    scale = abs(t_obs) + abs(float(a.t_em)) + max(np.abs(x0)) + max(np.abs(xp)) + 1
    tol = 16 * EPS * scale / float(a.one_minus_nv)
    assert abs(float(a.t_em) - float(b.t_em)) <= tol
    assert np.max(np.abs(a.x_em - b.x_em)) <= tol
