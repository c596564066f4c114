"""Statements made in the prose of notebooks 06-11, each checked by an independent route.

Issue 13, section 2, lists sentences of the course that were wrong; the notebooks now say
something else, and these tests check the new sentences against computations that do not
use the code under test: literal worldlines, a root finder (scipy's brentq) on the light-cone
condition t_obs - t = |x(t)|, and closed forms derived by hand. Each test names the
notebook cell it backs.
"""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

import relcourse as rc
from relcourse import scenes

# ---------------------------------------------------------------------------------------
# Independent references (literal worldlines, no relcourse code)
# ---------------------------------------------------------------------------------------


def emission_time(position, t_obs):
    """Root of t_obs - t - |position(t)| on (-inf, t_obs) by brentq (bracket widened)."""

    def g(t):
        return t_obs - t - float(np.linalg.norm(position(t)))

    step = 1.0
    while g(t_obs - step) <= 0:
        step *= 2.0
    return brentq(g, t_obs - step, t_obs, xtol=1e-15, rtol=1e-15, maxiter=500)


def rigid_worldline(l, alpha, v0=0.0, x0=0.0):
    """x(t) of the point at proper distance l: a hyperbola about the pivot (t_P, x_P)."""
    g0 = 1 / math.sqrt(1 - v0 * v0)
    t_p, x_p = -g0 * v0 / alpha, x0 - g0 / alpha
    return lambda t: x_p + math.sqrt((1 / alpha + l) ** 2 + (t - t_p) ** 2)


# ---------------------------------------------------------------------------------------
# 08, section 2: the north pole of doppler fig. 3
# ---------------------------------------------------------------------------------------


def test_08_pole_is_overhead_at_t0_but_seen_11_5_degrees_behind():
    scene = scenes.get("doppler_fig_3_north_pole")
    beta = float(scene.motion.beta[0])
    pole = scene.mesh().vertices[0]
    assert np.allclose(pole, [0, 0, 1])
    # where the pole *is* at lab time 0: directly overhead
    assert np.allclose(scene.motion.position(pole, 0.0), [0.0, 0.0, 1.0], atol=1e-15)

    def pos(t):
        return np.array([beta * t, 0.0, 1.0])

    t_em = emission_time(pos, 0.0)
    g = 1 / math.sqrt(1 - beta**2)
    assert t_em == pytest.approx(-g, rel=1e-12)          # by hand: t^2 (1 - b^2) = 1
    seen = pos(t_em)
    assert seen == pytest.approx([-0.204, 0.0, 1.0], abs=5e-4)
    behind = math.degrees(math.atan2(-seen[0], seen[2]))
    assert round(behind, 1) == 11.5
    engine = rc.apparent_position(scene.motion, pole, 0.0)
    assert np.allclose(engine, seen, rtol=0, atol=1e-12)
    # seen overhead one second later: the light left at t = 0 from (0, 0, 1)
    t_em1 = emission_time(pos, 1.0)
    assert t_em1 == pytest.approx(0.0, abs=1e-12)
    assert np.allclose(rc.apparent_position(scene.motion, pole, 1.0), [0, 0, 1], atol=1e-12)


def test_08_doppler_factor_is_proper_time_rate_along_the_worldline():
    """D = d(tau)/d(t_obs) by finite differences of a literal worldline (no engine D)."""
    beta = np.array([0.3, -0.2, 0.4])
    a, xp = np.array([2.0, 1.0, -1.0]), np.zeros(3)
    g = 1 / math.sqrt(1 - beta @ beta)

    def pos(t):
        return a + beta * t

    m = rc.Inertial(beta, a=a)
    for t_obs in (-3.0, 0.5, 4.0):
        h = 1e-5
        t1, t2 = emission_time(pos, t_obs - h), emission_time(pos, t_obs + h)
        rate = (t2 - t1) / g / (2 * h)        # proper time over observer time = f_r / f_s
        assert float(rc.doppler_factor(m, xp, t_obs)) == pytest.approx(rate, rel=1e-7)


# ---------------------------------------------------------------------------------------
# 10: the accelerated point and rod
# ---------------------------------------------------------------------------------------


def test_10_point_never_decelerates_and_image_speed_tends_to_half():
    alpha = 0.5
    x = rigid_worldline(0.0, alpha)
    t = np.linspace(-20.0, 20.0, 81)
    h = 1e-3
    accel = np.array([(x(s + h) - 2 * x(s) + x(s - h)) / h**2 for s in t])
    v = np.array([(x(s + h) - x(s - h)) / (2 * h) for s in t])
    gamma = 1 / np.sqrt(1 - v**2)
    assert np.all(accel > 0)                                  # dv/dt > 0, also for t < 0
    assert np.allclose(accel, alpha / gamma**3, rtol=1e-4)
    # apparent velocity from the independent emission times, far in the future
    motion = rc.BornRigid(alpha)
    for t_obs, tol in ((200.0, 1e-4), (2000.0, 1e-6)):
        hh = 1e-3 * t_obs
        xs = [x(emission_time(lambda s: np.array([x(s), 0, 0]), t_obs + d)) for d in (-hh, hh)]
        v_app = (xs[1] - xs[0]) / (2 * hh)
        assert v_app == pytest.approx(0.5, abs=10 * tol)
        assert float(rc.apparent_velocity(motion, [0, 0, 0], t_obs)[0]) == pytest.approx(
            v_app, abs=tol)
    assert float(rc.apparent_velocity(motion, [0, 0, 0], 1e6)[0]) < 0.5


def test_10_eq42_also_holds_just_after_the_horizon():
    alpha, half = 0.5, 1.5                                    # the l' = 3 rod of notebook 10
    boundary = math.sqrt(2 * half / alpha - half**2)          # t^2 = l'/alpha - l'^2/4
    assert boundary == pytest.approx(1.936, abs=5e-4)
    front, rear = rigid_worldline(half, alpha), rigid_worldline(-half, alpha)

    def l_app(t_obs):
        xf = front(emission_time(lambda s: np.array([front(s), 0, 0]), t_obs))
        xr = rear(emission_time(lambda s: np.array([rear(s), 0, 0]), t_obs))
        return xf - xr, xr

    for t_obs in (-1.999, -1.99, -1.95, -1.94, 1.94, 3.0):      # |t_obs| > 1.936
        length, x_rear = l_app(t_obs)
        assert x_rear > 0                                        # rear imaged in front
        assert length == pytest.approx(2 * half / (1 + alpha * t_obs), rel=1e-9)
    for t_obs in (-1.93, -1.5, -1.0, 1.0, 1.93):                 # the rear is imaged behind
        length, x_rear = l_app(t_obs)
        assert x_rear < 0
        assert abs(length / (2 * half / (1 + alpha * t_obs)) - 1) > 1e-4
    engine = rc.apparent_position(rc.BornRigid(alpha), [[half, 0, 0], [-half, 0, 0]], -1.95)
    assert engine[0, 0] - engine[1, 0] == pytest.approx(l_app(-1.95)[0], rel=1e-9)


# ---------------------------------------------------------------------------------------
# 09: future and past horizons; which one sets visibility
# ---------------------------------------------------------------------------------------


def test_09_future_and_past_horizons():
    alpha = 0.5
    x = rigid_worldline(0.0, alpha)
    t = np.linspace(-50.0, 50.0, 2001)
    xs = np.array([x(s) for s in t])
    assert np.all(t - xs < 1 / alpha)              # below the future horizon t - x = 1/alpha
    assert np.all(t + xs > -1 / alpha)             # above the past horizon t + x = -1/alpha
    # the observer at x = 0 receives light at t_obs only above the past horizon
    motion = rc.BornRigid(alpha)
    assert not bool(rc.visible(motion, [0, 0, 0], -1 / alpha - 1e-6))
    assert bool(rc.visible(motion, [0, 0, 0], -1 / alpha + 1e-6))
    # a light signal sent by the observer at t_s reaches the point iff t_s < 1/alpha:
    # along t - x = t_s it meets x(t) only below the future horizon
    for t_s, reaches in ((1.9, True), (2.1, False)):
        f = [s - x(s) - t_s for s in (t_s, 1e6)]
        assert (f[0] * f[1] < 0) == reaches


# ---------------------------------------------------------------------------------------
# 11: "slightly less" was 0.73
# ---------------------------------------------------------------------------------------


def test_11_fast_line_deviates_relatively_about_a_quarter_less():
    alpha = 0.01
    y = np.linspace(-10.0, 10.0, 41)
    relative = []
    for v0 in (0.7, 0.95):
        g0 = 1 / math.sqrt(1 - v0 * v0)
        x = rigid_worldline(0.0, alpha, v0)
        rigid = np.array([x(emission_time(lambda s, yy=yy, x=x: np.array([x(s), yy, 0]), 0.0))
                          for yy in y])
        flat = -v0 * g0 * np.abs(y)                            # inertial image at t_obs = 0
        relative.append(np.max(np.abs(rigid - flat)) / np.max(np.abs(flat)))
    ratio = relative[1] / relative[0]
    assert 0.70 < ratio < 0.76                                 # "slightly less" it is not
