"""Issue 10, class 3: every documented input range gives a correct result or an error.

Supported (README, "Supported input ranges"): |t_obs|, |a|, |xp|, |x0| <= 1e300;
0 < alpha <= 1e300 with alpha*|t_obs|, alpha*|x0|, alpha*|xp| <= 1e150. Beyond them, or
when a result would leave float64, a RelativityError names the parameter. Within them
each result is on the observer's past light cone and on the worldline (to rounding at
the problem's scale), agrees with the solver (a different algorithm) and, on a sample,
with a high-precision reference.
"""

import math

import mpmath as mp
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from reference import inertial_emission_mp
from test_born_rigid import mp_emission

import relcourse as rc

EPS = np.finfo(float).eps


def _norm(x):
    """|x| over the last axis without overflow (values up to 1e308)."""
    return np.hypot(np.hypot(x[..., 0], x[..., 1]), x[..., 2])


# --------------------------------------------------------------------------- reproductions
@pytest.mark.parametrize("big", [1.3e154, 1e200, 1e300])
def test_large_times_and_positions_are_computed(big):
    m = rc.Inertial([0.6, 0, 0])
    # receding: x_app = beta t / (1 + beta); approaching: beta t / (1 - beta) (eq. 24)
    np.testing.assert_allclose(rc.apparent_position(m, [0, 0, 0], big), [0.375 * big, 0, 0],
                               rtol=4 * EPS)
    ev = rc.emission_event(rc.Inertial([0.6, 0, 0], a=[big, 0, 0]), [0, 0, 0], 0.0)
    # receding from x = big: light left when big + 0.6 t = -t
    assert bool(ev.visible) and float(ev.t_em) == pytest.approx(-big / 1.6, rel=4 * EPS)
    np.testing.assert_allclose(rc.apparent_position(m, [big, 0, 0], 0.0)[0],
                               big * 0.8 / 1.6, rtol=4 * EPS)  # contracted, then seen earlier
    assert float(rc.doppler_factor(m, [0, 0, 0], -big)) == pytest.approx(2.0, rel=8 * EPS)


@pytest.mark.parametrize("t", [1e155, 1e200, 1e300])
def test_apparent_separation_at_large_times(t):
    # the issue: at |t| >= 1e155 it returned the measured length 0.8 (beta = 0.6)
    m = rc.Inertial([0.6, 0, 0])
    d = rc.apparent_separation(m, [0, 0, 0], [1, 0, 0], [-t, t])
    np.testing.assert_allclose(d[:, 0], [0.8 / 0.4, 0.8 / 1.6], rtol=8 * EPS)
    np.testing.assert_array_equal(d[:, 1:], 0.0)


def test_beyond_the_range_raises_naming_the_parameter():
    m = rc.Inertial([0.6, 0, 0])
    with pytest.raises(rc.RelativityError, match=r"t_obs: magnitude must be <= 1e\+300"):
        rc.emission_time(m, [0, 0, 0], 1e308)
    with pytest.raises(rc.RelativityError, match=r"^a: magnitude"):
        rc.Inertial([0.6, 0, 0], a=[0, -2e300, 0])
    with pytest.raises(rc.RelativityError, match=r"^xp: magnitude"):
        rc.apparent_position(m, [[0, 0, 0], [5e300, 0, 0]], 0.0)
    # inside the range, but the emission time itself leaves float64
    with pytest.raises(rc.RelativityError, match="float64 range"):
        rc.emission_time(rc.Inertial([1 - 1e-9, 0, 0]), [0, 0, 0], -1e300)


def test_born_rigid_large_alpha_t():
    m = rc.BornRigid(1.0)
    # from rest at the origin, x = sqrt(1 + t^2) - 1; the light cone T - t = x(t) gives
    # t_em = T (T + 2) / (2 (T + 1)) exactly; the issue: inf for alpha*t >= 1e77
    for T in (1e9, 1e77, 1e100, 1e150):
        ev = rc.emission_event(m, [0, 0, 0], T)
        t_em = T * ((T + 2) / (2 * (T + 1)))
        assert float(ev.t_em) == pytest.approx(t_em, rel=4 * EPS)
        assert float(ev.x_em[0]) == pytest.approx(T - t_em, rel=4 * EPS)
        assert float(ev.gamma_em) == pytest.approx(math.hypot(1.0, t_em), rel=4 * EPS)
        assert float(ev.one_minus_nv) == pytest.approx(2.0, rel=4 * EPS)     # receding at c
        assert float(rc.doppler_factor(m, [0, 0, 0], T)) == pytest.approx(
            1 / (2 * math.hypot(1.0, t_em)), rel=8 * EPS)
    with pytest.raises(rc.RelativityError, match=r"t_obs: alpha\*\|t_obs\| = 1e\+151"):
        rc.emission_time(m, [0, 0, 0], 1e151)
    with pytest.raises(rc.RelativityError, match=r"^x0: alpha\*\|x0\|"):
        rc.BornRigid(1e-10, x0=[0, 0, 1e161])
    with pytest.raises(rc.RelativityError, match=r"^xp: alpha\*\|xp\|"):
        rc.BornRigid(2.0).position([0, 1e150, 0], 0.0)


# --------------------------------------------------------------------------- inertial
_sign = st.sampled_from([-1.0, 1.0])


def _mag(lo, hi):
    """A float of magnitude 10**U(lo, hi), either sign, or exactly 0."""
    return st.one_of(
        st.just(0.0),
        st.tuples(_sign, st.floats(lo, hi)).map(lambda sx: sx[0] * 10.0 ** sx[1]),
    )


_vec = st.one_of(st.tuples(*[_mag(-300, 300)] * 3), st.tuples(*[_mag(-3, 3)] * 3))
_unit = st.tuples(st.floats(-1, 1), st.floats(0, 2 * np.pi)).map(
    lambda cz: np.array([math.sqrt(1 - cz[0] ** 2) * math.cos(cz[1]),
                         math.sqrt(1 - cz[0] ** 2) * math.sin(cz[1]), cz[0]]))
_speed = st.one_of(st.floats(0, 0.999), st.floats(-16, -1).map(lambda e: 1 - 10.0**e))


def _scale(*vals):
    return max([1.0] + [float(np.max(np.abs(np.asarray(v)))) for v in vals])


@settings(max_examples=300, deadline=None)
@given(n=_unit, s=_speed, a=_vec, xp=_vec, t=st.one_of(_mag(-300, 300), _mag(-3, 3)))
def test_inertial_correct_or_error_across_the_range(n, s, a, xp, t):
    try:
        m = rc.Inertial(s * n, a)
    except rc.RelativityError:
        assume(False)      # |s n| rounded up to 1
    try:
        ev = rc.emission_event(m, xp, t)
    except rc.RelativityError as err:
        # allowed only where a result leaves float64: t_em ~ t - |p|/(1 - |beta|)
        assert "float64 range" in str(err)
        # the delay is about |p| / (1 - |beta|) >= |p| / (1 - beta^2)
        assert math.log10(_scale(a, xp, t)) - math.log10(m.one_minus_beta_sq) > 307
        return
    te, xe = float(ev.t_em), ev.x_em
    r = float(_norm(xe))
    S = _scale(a, xp, t, te, r)
    assert bool(ev.visible) and te <= t
    assert abs((t - te) - r) <= 8 * EPS * S                      # on the light cone
    np.testing.assert_allclose(xe, m.position(xp, te), rtol=0, atol=8 * EPS * S)
    assert 0 < float(ev.one_minus_nv) <= 2 * (1 + 4 * EPS)
    # the solver, on its own residual, agrees (or says it cannot be accurate)
    try:
        ts = float(rc.emission_time(m, xp, t, method="solve"))
    except rc.RelativityError as err:
        assert "ill-conditioned" in str(err)
        return
    assert abs(ts - te) <= 16 * EPS * S


@settings(max_examples=40, deadline=None)
@given(n=_unit, s=_speed, a=_vec, xp=_vec, t=st.one_of(_mag(-300, 300), _mag(-3, 3)))
def test_inertial_against_80_digits_across_the_range(n, s, a, xp, t):
    try:
        m = rc.Inertial(s * n, a)
        ev = rc.emission_event(m, xp, t)
    except rc.RelativityError:
        assume(False)
    t_ref, x_ref = inertial_emission_mp(m.beta, a, xp, t, dps=80)
    # backward stable: the exact answer for inputs perturbed by a few ulp, so the error
    # is a few eps of the scale times the condition number 1/(1 - n.v)
    S = _scale(a, xp, t, t_ref, x_ref)
    cond = 1.0 / float(ev.one_minus_nv)
    # relative to the scale: the bound 8 eps S cond itself overflows for S ~ 1e300 near c
    assert abs(float(ev.t_em) - t_ref) / S <= 8 * EPS * cond
    assert np.max(np.abs(ev.x_em - x_ref)) / S <= 8 * EPS * cond


@settings(max_examples=60, deadline=None)
@given(s=st.floats(0.0, 0.999), sign=_sign, e=st.floats(155, 300))
def test_separation_against_80_digits_at_huge_times(s, sign, e):
    t = sign * 10.0**e
    m = rc.Inertial([s, 0, 0])
    d = rc.apparent_separation(m, [0, 0, 0], [1, 0, 0], t)
    with mp.workdps(80):
        b = mp.mpf(s)
        ref = mp.sqrt(1 - b * b) / (1 + b * mp.sign(t))  # rod of proper length 1 along x
    assert float(d[0]) == pytest.approx(float(ref), rel=16 * EPS)


# --------------------------------------------------------------------------- Born-rigid
def _scaled(log_lo, log_hi):
    """A dimensionless product alpha*|x| = 10**U(lo, hi), either sign, or 0."""
    return st.one_of(st.just(0.0), st.tuples(_sign, st.floats(log_lo, log_hi)).map(
        lambda sx: sx[0] * 10.0 ** sx[1]))


@settings(max_examples=300, deadline=None)
@given(log_alpha=st.floats(-320, 300), v0=st.one_of(st.floats(-0.999, 0.999),
                                                     st.floats(-12, -1).map(lambda e: 1 - 10**e)),
       ux0=st.tuples(*[_scaled(-300, 160)] * 3), uxp=st.tuples(*[_scaled(-300, 160)] * 3),
       ut=_scaled(-300, 160), equal=st.booleans())
def test_born_rigid_correct_or_error_across_the_range(log_alpha, v0, ux0, uxp, ut, equal):
    alpha = max(10.0**log_alpha, 5e-324)
    with np.errstate(over="ignore"):
        x0, xp, t = (np.array(u) / alpha for u in (ux0, uxp, ut))
    x0, xp = x0.astype(float), xp.astype(float)
    t = float(t)
    cls = rc.EqualAcceleration if equal else rc.BornRigid
    big = max(float(np.max(np.abs(x0))), float(np.max(np.abs(xp))), abs(t))
    prod = alpha * big
    try:
        m = cls(alpha, v0, x0)
        ev = rc.emission_event(m, xp, t)
    except rc.RelativityError as err:
        msg = str(err)
        justified = (not big <= 1e300 or prod > 1e150
                     or (not equal and not 1 + alpha * xp[0] > 0)
                     or "ill-conditioned" in msg or "could not bracket" in msg
                     or "closer to c than float64 resolves" in msg)
        assert justified, msg
        return
    assert big <= 1e300 and prod <= 1e150 * (1 + 1e-15)
    fv = float(m.first_visible(xp))
    assert bool(ev.visible) == (t > fv)
    if not ev.visible:
        assert np.isnan(ev.t_em) and np.isnan(ev.x_em).all()
        return
    te, xe = float(ev.t_em), ev.x_em
    r = float(_norm(xe))
    S = _scale(x0, xp, t, te, r)
    assert te <= t and abs((t - te) - r) <= 16 * EPS * S         # on the light cone
    try:
        on = m.position(xp, te)
    except rc.RelativityError:                                     # alpha*|t_em| > 1e150
        assert alpha * abs(te) > 1e150
    else:
        assert np.max(np.abs(on - xe)) <= 16 * EPS * S             # on the worldline
    assert 0 < float(ev.one_minus_nv) <= 2 * (1 + 4 * EPS) and float(ev.gamma_em) >= 1


@settings(max_examples=40, deadline=None)
@given(log_alpha=st.floats(-300, 3), v0=st.floats(-0.99, 0.99),
       x0=st.tuples(*[st.floats(-1e3, 1e3)] * 3), xp=st.tuples(*[st.floats(-10, 10)] * 3),
       log_dt=st.floats(-6, 8), equal=st.booleans())
def test_born_rigid_against_high_precision(log_alpha, v0, x0, xp, log_dt, equal):
    alpha = 10.0**log_alpha
    xp = np.array(xp)
    if not equal:
        xp[0] = max(xp[0], -0.5 / alpha)
    m = (rc.EqualAcceleration if equal else rc.BornRigid)(alpha, v0, x0)
    fv = float(m.first_visible(xp))
    t_obs = (fv if fv > -1e12 else -1e3) + 10.0**log_dt
    assume(t_obs > fv)
    ev = rc.emission_event(m, xp, t_obs)
    dps = 60 + max(0, int(-log_alpha))
    te, xe = mp_emission(alpha, v0, x0, xp, t_obs, equal=equal, dps=dps)
    cond = 1.0 / float(ev.one_minus_nv)
    S = _scale(x0, xp, t_obs, te, xe, fv if np.isfinite(fv) else 0.0)
    assert abs(float(ev.t_em) - te) <= 16 * EPS * S * cond
    assert np.max(np.abs(ev.x_em - xe)) <= 16 * EPS * S * cond
