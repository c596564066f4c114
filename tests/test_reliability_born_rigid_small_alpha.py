"""Issue 10, class 2: the Born-rigid closed form never returns garbage as visible.

For tiny alpha the closed form's rounding is eps/alpha; every visible result must pass
the light-cone check or be recomputed, and the answer tends to the inertial one. The
reference is a bisection at 60 to 400 digits (mpmath) on the literal hyperbola, and the
inertial engine for alpha -> 0.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from test_born_rigid import mp_emission

import relcourse as rc

EPS = np.finfo(float).eps


def test_issue_reproductions():
    # BornRigid(1e-300) at t_obs = 1 gave t_em = -1.7e284 (true: 1); alpha <= 1e-308 NaN
    for alpha in (1e-300, 1e-308, 1e-310, 5e-324):
        for cls in (rc.BornRigid, rc.EqualAcceleration):
            m = cls(alpha)
            ev = rc.emission_event(m, [0, 0, 0], 1.0)
            assert bool(ev.visible)
            # the point sits at the observer's place at t = 0 and barely moves: t_em -> 1
            assert float(ev.t_em) == pytest.approx(1.0, abs=4 * EPS)
            assert np.all(np.isfinite(ev.x_em)) and float(ev.gamma_em) == pytest.approx(1.0)


def test_no_wrong_results_over_the_whole_small_alpha_range():
    # the issue: about 14 % of alpha in [1e-308, 1e-186] failed; compare with the inertial
    # engine (the physical difference, alpha t^2, is far below rounding here)
    alphas = np.logspace(-308, -186, 400)
    xp = np.array([[0.0, 0, 0], [0.5, -0.3, 0.2], [-2.0, 1.0, 1.0]])
    t_obs = np.array([[1.0], [-3.0], [7.5]])
    for v0 in (0.0, 0.6, -0.9):
        ref = rc.emission_event(rc.Inertial([v0, 0, 0], (1.0, 0.5, 0)), xp, t_obs)
        for alpha in alphas[:: 7 if v0 else 1]:
            for cls in (rc.BornRigid, rc.EqualAcceleration):
                ev = rc.emission_event(cls(alpha, v0, (1.0, 0.5, 0)), xp, t_obs)
                assert ev.visible.all()
                np.testing.assert_allclose(ev.t_em, ref.t_em, rtol=0, atol=16 * EPS * 10)
                np.testing.assert_allclose(ev.x_em, ref.x_em, rtol=0, atol=16 * EPS * 10)
                np.testing.assert_allclose(ev.one_minus_nv, ref.one_minus_nv, rtol=1e-13)


def _mp_case(alpha, v0, x0, xp, t_obs, equal):
    dps = 60 if alpha > 1e-20 else 40 + int(-np.log10(alpha)) + 20
    return mp_emission(alpha, v0, x0, xp, t_obs, equal=equal, dps=dps)


@settings(max_examples=60, deadline=None)
@given(
    log_alpha=st.floats(-320, 2),
    v0=st.floats(-0.99, 0.99),
    x0=st.tuples(*[st.floats(-30, 30)] * 3),
    xp=st.tuples(*[st.floats(-5, 5)] * 3),
    dt=st.floats(1e-3, 100.0),
    equal=st.booleans(),
)
def test_small_and_moderate_alpha_against_high_precision(log_alpha, v0, x0, xp, dt, equal):
    alpha = 10.0**log_alpha
    if alpha == 0:
        alpha = 5e-324
    xp = np.array(xp)
    if not equal:
        xp[0] = max(xp[0], -0.9 / alpha)
    m = (rc.EqualAcceleration if equal else rc.BornRigid)(alpha, v0, x0)
    fv = float(m.first_visible(xp))
    t_obs = (fv if np.isfinite(fv) and fv > -1e3 else -1e3) + dt
    if not t_obs > fv:
        return
    ev = rc.emission_event(m, xp, t_obs)
    assert bool(ev.visible)
    te, xe = _mp_case(alpha, v0, x0, xp, t_obs, equal)
    cond = max(1.0, 1.0 / float(ev.one_minus_nv))
    scale = abs(te) + abs(t_obs) + np.max(np.abs(x0)) + np.max(np.abs(xp)) + 1.0
    assert abs(float(ev.t_em) - te) <= 16 * EPS * scale * cond
    assert np.max(np.abs(ev.x_em - xe)) <= 16 * EPS * scale * cond


def test_every_visible_closed_form_result_is_on_the_light_cone():
    # a dense grid over alpha from 1e-320 to 1e3 and both signs of t_obs: the event must
    # satisfy t_obs - t_em = |x_em| and lie on the worldline, to rounding at its scale
    rng = np.random.default_rng(10)
    xp = rng.uniform(-1, 1, size=(50, 3))
    xp[:, 0] = np.abs(xp[:, 0])
    for alpha in np.logspace(-320, 3, 120):
        m = rc.BornRigid(alpha, 0.3, (0.5, 0.2, -0.1))
        t = float(m.first_visible(xp[0])) if alpha > 1e-3 else -10.0
        t_obs = np.linspace(max(t, -10.0) + 0.01, 10.0, 50)
        ev = rc.emission_event(m, xp, t_obs)
        vis = ev.visible
        assert np.all(np.isfinite(ev.t_em[vis])) and np.all(np.isnan(ev.t_em[~vis]))
        r = np.linalg.norm(ev.x_em[vis], axis=-1)
        scale = 1 + np.abs(t_obs[vis]) + np.abs(ev.t_em[vis]) + r
        assert np.max(np.abs(t_obs[vis] - ev.t_em[vis] - r) / scale) <= 16 * EPS
        on = m.position(xp[vis], ev.t_em[vis])
        assert np.max(np.linalg.norm(on - ev.x_em[vis], axis=-1) / scale) <= 16 * EPS
