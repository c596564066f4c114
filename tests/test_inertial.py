"""The appearance engine for inertial bodies: accuracy, the paper's checks, bad input."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from reference import inertial_emission_mp

import relcourse as rc

EPS = np.finfo(float).eps

unit = st.tuples(st.floats(-1, 1), st.floats(0, 2 * np.pi)).map(
    lambda cz: np.array(
        [np.sqrt(1 - cz[0] ** 2) * np.cos(cz[1]), np.sqrt(1 - cz[0] ** 2) * np.sin(cz[1]), cz[0]]
    )
)
speed = st.one_of(
    st.floats(0, 0.999999),
    st.floats(1e-7, 1e-6).map(lambda e: 1 - e),  # the hard end: |beta| -> 1
    st.just(0.0),
)
vec1e3 = st.tuples(*[st.floats(-1e3, 1e3)] * 3).map(np.array)
times = st.one_of(st.floats(-1e6, 1e6), st.floats(-10, 10))


def scale(t_obs, x):
    return np.maximum.reduce([np.ones_like(t_obs), np.abs(t_obs), np.linalg.norm(x, axis=-1)])


@given(unit, speed, vec1e3, vec1e3, times)
def test_residual_on_the_past_light_cone(n, s, a, xp, t_obs):
    m = rc.Inertial(s * n, a)
    t_em = rc.emission_time(m, xp, t_obs)
    x = rc.apparent_position(m, xp, t_obs)
    assert t_em <= t_obs
    residual = abs(t_obs - t_em - np.linalg.norm(x))
    assert residual <= 1e-12 * scale(t_obs, x)
    # x_app really is the worldline's position at t_em (to rounding at the scale)
    np.testing.assert_allclose(x, m.position(xp, t_em), rtol=0, atol=1e-12 * scale(t_obs, x))


@given(unit, speed, vec1e3, vec1e3, times)
def test_closed_form_matches_50_digit_reference(n, s, a, xp, t_obs):
    m = rc.Inertial(s * n, a)
    t_ref, x_ref = inertial_emission_mp(m.beta, a, xp, t_obs)
    sc = scale(t_obs, x_ref)
    assert abs(rc.emission_time(m, xp, t_obs) - t_ref) <= 1e-12 * sc
    np.testing.assert_allclose(rc.apparent_position(m, xp, t_obs), x_ref, rtol=0, atol=1e-12 * sc)


@given(unit, speed, vec1e3, vec1e3, times)
def test_closed_form_and_solver_agree(n, s, a, xp, t_obs):
    m = rc.Inertial(s * n, a)
    ev = rc.emission_event(m, xp, t_obs)
    t_s = rc.emission_time(m, xp, t_obs, method="solve")
    x_s = rc.apparent_position(m, xp, t_obs, method="solve")
    sc = scale(t_obs, ev.x_em)
    # The solver only sees positions, rounded at eps*|x|; its emission time is therefore
    # determined to eps*|x| / (dg/dt) with |dg/dt| = 1 - n.v. That condition number is the
    # honest bound; for it below 4000 this is the 1e-12 * scale.
    cond = 1.0 / ev.one_minus_nv
    tol = max(1e-12, 16 * EPS * cond) * sc
    assert abs(t_s - ev.t_em) <= tol
    np.testing.assert_allclose(x_s, ev.x_em, rtol=0, atol=tol)
    # and its own residual meets the 1e-12 target unconditionally
    assert abs(t_obs - t_s - np.linalg.norm(x_s)) <= 1e-12 * sc


@given(vec1e3, vec1e3, times)
def test_beta_zero_is_the_identity(a, xp, t_obs):
    m = rc.Inertial([0, 0, 0], a)
    np.testing.assert_array_equal(rc.apparent_position(m, xp, t_obs), a + xp)
    assert rc.emission_time(m, xp, t_obs) == pytest.approx(
        t_obs - np.linalg.norm(a + xp), rel=0, abs=4 * EPS * scale(t_obs, a + xp)
    )
    assert rc.doppler_factor(m, xp, t_obs) == pytest.approx(1.0, rel=4 * EPS)


@given(unit, st.floats(0, 0.99), vec1e3, vec1e3, st.floats(-1e3, 1e3))
def test_apparent_velocity_matches_finite_difference(n, s, a, xp, t_obs):
    m = rc.Inertial(s * n, a)
    x0 = rc.apparent_position(m, xp, t_obs)
    if np.linalg.norm(x0) < 1e-3:  # the image passes through the observer: a kink
        return
    v = rc.apparent_velocity(m, xp, t_obs)
    # the image's path bends on the scale of its distance from the observer: a step of
    # 1e-4 of that distance (not of max(1, distance), whose truncation error was 1e-4
    # for an image 7e-4 from the observer)
    h = 1e-4 * np.linalg.norm(x0) * (1 - s)
    fd = (rc.apparent_position(m, xp, t_obs + h) - rc.apparent_position(m, xp, t_obs - h)) / (2 * h)
    np.testing.assert_allclose(v, fd, rtol=1e-5, atol=1e-5 * np.linalg.norm(v) + 1e-9)


@given(unit, st.floats(0, 0.99), vec1e3, vec1e3, st.floats(-1e3, 1e3))
def test_doppler_is_proper_time_per_reception_time(n, s, a, xp, t_obs):
    # f_r / f_s = d(tau_source)/d(t_obs) = (dt_em/dt_obs) / gamma, by finite differences.
    m = rc.Inertial(s * n, a)
    x0 = rc.apparent_position(m, xp, t_obs)
    if np.linalg.norm(x0) < 1e-3:
        return
    h = 1e-4 * max(1.0, np.linalg.norm(x0)) * (1 - s)
    dtem = (rc.emission_time(m, xp, t_obs + h) - rc.emission_time(m, xp, t_obs - h)) / (2 * h)
    assert rc.doppler_factor(m, xp, t_obs) == pytest.approx(dtem / m.gamma, rel=1e-5)


def test_precision_near_c_where_the_textbook_form_fails():
    # beta oblique, |beta| = 1 - 1e-9, receding side far away: the textbook quadratic root
    # (-b.p + sqrt(...)) / (1 - b^2) with plain 1 - b.b loses most digits.
    n = np.array([1.0, 2.0, 2.0]) / 3
    m = rc.Inertial((1 - 1e-9) * n, a=[3.0, -1.0, 2.0])
    xp = np.array([0.5, 0.25, -0.75])
    for t_obs in (-1e5, -1.0, 1.0, 1e5):
        t_ref, x_ref = inertial_emission_mp(m.beta, m.a, xp, t_obs)
        sc = scale(t_obs, x_ref)
        assert abs(rc.emission_time(m, xp, t_obs) - t_ref) <= 1e-13 * sc
        b = m.beta
        p = m.position(xp, t_obs)
        naive = (-(b @ p) + np.sqrt((b @ p) ** 2 + (1 - b @ b) * (p @ p))) / (1 - b @ b)
        if t_obs > 0:
            assert abs((t_obs - naive) - t_ref) > 1e-9 * sc  # the naive form really fails


def test_apparent_separation_stable_at_large_times():
    m = rc.Inertial([0.6, 0.0, 0.0])
    # Rod of proper length 1 along x: eq. 22 corrected, lengths 0.8/(1 -+ 0.6).
    for t_obs, want in ((-1e12, 2.0), (1e12, 0.5), (-1e3, 2.0), (1e3, 0.5)):
        d = rc.apparent_separation(m, [0, 0, 0], [1, 0, 0], t_obs)
        assert d[0] == pytest.approx(want, rel=1e-13)
    # a plain difference at 1e12 loses digits; the stable form agrees with mpmath
    _, xa = inertial_emission_mp(m.beta, m.a, [0, 0, 0], 1e12)
    _, xb = inertial_emission_mp(m.beta, m.a, [1, 0, 0], 1e12)
    assert rc.apparent_separation(m, [0, 0, 0], [1, 0, 0], 1e12)[0] == pytest.approx(
        xb[0] - xa[0], rel=1e-12
    )
    rng = np.random.default_rng(5)
    for _ in range(50):
        b = rng.normal(size=3)
        b *= rng.uniform(0, 0.99) / np.linalg.norm(b)
        mm = rc.Inertial(b, rng.normal(size=3) * 5)
        pa, pb, t = rng.normal(size=3), rng.normal(size=3), rng.normal() * 10
        np.testing.assert_allclose(
            rc.apparent_separation(mm, pa, pb, t),
            rc.apparent_position(mm, pb, t) - rc.apparent_position(mm, pa, t),
            atol=1e-12,
        )


# ---- the paper's examples (corrected per the errata checklist, book/errata.md) ----------


def test_paper_fig2_example():
    m = rc.Inertial([0.5, 0, 0])
    assert rc.emission_time(m, [0, 0, 0], 1.0) == pytest.approx(2 / 3, rel=1e-15)
    np.testing.assert_allclose(rc.apparent_position(m, [0, 0, 0], 1.0), [1 / 3, 0, 0], rtol=1e-15)


@pytest.mark.parametrize("beta", [0.1, 0.3, 0.5, 0.6, 0.9, 0.99])
@pytest.mark.parametrize("t_obs", [-7.0, -2.0, 2.0, 7.0])
def test_paper_eqs_11_12_24(beta, t_obs):
    # eq. 24 / errata 5, 6, 18: x_app = beta t_obs / (1 + beta sgn t_obs), x = beta t_em
    m = rc.Inertial([beta, 0, 0])
    x = rc.apparent_position(m, [0, 0, 0], t_obs)
    t_em = rc.emission_time(m, [0, 0, 0], t_obs)
    assert x[0] == pytest.approx(beta * t_obs / (1 + beta * np.sign(t_obs)), rel=1e-14)
    assert x[0] == pytest.approx(beta * t_em, rel=1e-14)


def test_paper_errata_row_6_numbers():
    m = rc.Inertial([0.6, 0, 0])
    assert rc.emission_time(m, [0, 0, 0], 2.0) == pytest.approx(1.25)
    assert rc.apparent_position(m, [0, 0, 0], 2.0)[0] == pytest.approx(0.75)
    assert rc.apparent_position(m, [0, 0, 0], -2.0)[0] == pytest.approx(-3.0)


@pytest.mark.parametrize("beta", [0.1, 0.3, 0.5, 0.7, 0.9])
def test_paper_eq_25_apparent_speeds(beta):
    m = rc.Inertial([beta, 0, 0])
    t = np.array([-5.0, -1.0, 1.0, 5.0])
    v = rc.apparent_velocity(m, np.zeros(3), t)[:, 0]
    np.testing.assert_allclose(v[:2], beta / (1 - beta), rtol=1e-14)
    np.testing.assert_allclose(v[2:], beta / (1 + beta), rtol=1e-14)
    if beta > 0.5:
        assert v[0] > 1  # superluminal while approaching (fig. 20)


@pytest.mark.parametrize("beta", [0.2, 0.6, 0.9])
def test_paper_doppler1(beta):
    # eq. doppler1: the point's own clock reads sqrt((1 -+ beta)/(1 +- beta)) t_obs ...
    m = rc.Inertial([beta, 0, 0])
    for t_obs in (-3.0, 3.0):
        t_em = rc.emission_time(m, [0, 0, 0], t_obs)
        proper = t_em / m.gamma
        sgn = np.sign(t_obs)
        assert proper == pytest.approx(np.sqrt((1 - sgn * beta) / (1 + sgn * beta)) * t_obs)
    # ... so its frequency is received multiplied by sqrt((1+beta)/(1-beta)) when approaching
    assert rc.doppler_factor(m, [0, 0, 0], -3.0) == pytest.approx(np.sqrt((1 + beta) / (1 - beta)))
    assert rc.doppler_factor(m, [0, 0, 0], 3.0) == pytest.approx(np.sqrt((1 - beta) / (1 + beta)))


@pytest.mark.parametrize("theta_r", np.linspace(0, np.pi, 7))
@pytest.mark.parametrize("beta", [0.3, 0.8])
def test_paper_doppler9(theta_r, beta):
    a = 4.0
    m = rc.Inertial([beta * np.cos(theta_r), 0, beta * np.sin(theta_r)], a=[a, 0, 0])
    D = rc.doppler_factor(m, [0, 0, 0], a)
    assert D == pytest.approx(np.sqrt(1 - beta**2) / (1 + beta * np.cos(theta_r)), rel=1e-13)
    if abs(np.cos(theta_r)) < 1e-12:  # transverse Doppler effect: 1/gamma (erratum 34)
        assert D == pytest.approx(np.sqrt(1 - beta**2))


# ---- shapes and broadcasting ----------------------------------------------------------


def test_shapes_and_broadcasting():
    m = rc.Inertial([0.3, 0.1, 0])
    assert rc.emission_time(m, [0, 0, 0], 1.0).shape == ()
    assert rc.apparent_position(m, [0, 0, 0], 1.0).shape == (3,)
    xp = np.zeros((4, 5, 3))
    assert rc.apparent_position(m, xp, 1.0).shape == (4, 5, 3)
    assert rc.emission_time(m, xp, np.arange(5.0)).shape == (4, 5)
    assert rc.doppler_factor(m, np.zeros(3), np.arange(6.0)).shape == (6,)
    out = rc.apparent_position(m, np.zeros(3), np.arange(6.0))
    for i, t in enumerate(np.arange(6.0)):
        np.testing.assert_allclose(out[i], rc.apparent_position(m, np.zeros(3), t), rtol=1e-15)
    for f in (rc.emission_time, rc.apparent_position, rc.doppler_factor):
        assert f(m, xp, 1.0).dtype == np.float64


def test_point_on_the_observer():
    m = rc.Inertial([0.5, 0, 0])
    np.testing.assert_array_equal(rc.apparent_position(m, [0, 0, 0], 0.0), [0, 0, 0])
    assert rc.emission_time(m, [0, 0, 0], 0.0) == 0.0
    assert np.isfinite(rc.doppler_factor(m, [0, 0, 0], 0.0))


# ---- bad input ------------------------------------------------------------------------


@pytest.mark.parametrize("beta", [[1.0, 0, 0], [0.6, 0.8, 0], [0, 0, -1.2], [np.nan, 0, 0]])
def test_bad_beta(beta):
    with pytest.raises(rc.RelativityError, match="beta"):
        rc.Inertial(beta)


def test_bad_beta_message_names_the_range():
    with pytest.raises(rc.RelativityError, match=r"\|beta\| must be < 1"):
        rc.Inertial([0.8, 0.6, 0.0])


def test_bad_inputs():
    m = rc.Inertial([0.5, 0, 0])
    with pytest.raises(ValueError, match=r"xp: must have shape \(\.\.\., 3\)"):
        rc.apparent_position(m, [0, 0], 1.0)
    with pytest.raises(rc.RelativityError, match="xp: must be finite"):
        rc.apparent_position(m, [np.nan, 0, 0], 1.0)
    with pytest.raises(rc.RelativityError, match="t_obs: must be finite"):
        rc.emission_time(m, [0, 0, 0], np.inf)
    with pytest.raises(ValueError, match="t_obs: shape"):
        rc.emission_time(m, np.zeros((4, 3)), np.zeros(5))
    with pytest.raises(rc.RelativityError, match="a: must be finite"):
        rc.Inertial([0.5, 0, 0], a=[0, np.nan, 0])
    with pytest.raises(ValueError, match="method"):
        rc.emission_time(m, [0, 0, 0], 1.0, method="guess")
    with pytest.raises(TypeError, match="motion"):
        rc.emission_time("not a motion", [0, 0, 0], 1.0)
    with pytest.raises(ValueError, match="real number"):
        rc.apparent_position(m, "abc", 1.0)


def test_relativity_error_is_a_value_error():
    assert issubclass(rc.RelativityError, ValueError)


# ---- user-defined worldlines ------------------------------------------------------------


def test_worldline_solver_matches_inertial():
    rng = np.random.default_rng(3)
    b = np.array([0.3, -0.4, 0.5])
    a = np.array([1.0, 2.0, -3.0])
    m = rc.Inertial(b, a)
    w = rc.Worldline(m.position, m.velocity)
    xp = rng.normal(size=(200, 3)) * 3
    t = rng.normal(size=200) * 20
    np.testing.assert_allclose(
        rc.apparent_position(w, xp, t, method="solve"), rc.apparent_position(m, xp, t), atol=1e-11
    )
    with pytest.raises(ValueError, match="no closed form"):
        rc.emission_time(w, xp, t, method="exact")


def test_worldline_faster_than_light_is_rejected():
    w = rc.Worldline(
        lambda xp, t: xp + np.multiply.outer(t, [-2.0, 0, 0]) + [5.0, 0, 0],
        lambda xp, t: np.zeros_like(xp) + np.array([-2.0, 0, 0]),
    )
    with pytest.raises(rc.RelativityError, match=r"velocity function returned a speed \|v\| >= 1"):
        rc.emission_time(w, [0, 0, 0], 0.0, method="solve")
