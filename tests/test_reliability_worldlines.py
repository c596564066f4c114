"""Issue 10, class 8: user worldlines work, and what their functions return is checked.

A body at rest (``lambda xp, t: xp``), the simplest case, works; a function that returns
the wrong shape, None, NaN, complex values or a speed >= 1 gets an error that names the
function, the point and the time, never a numpy broadcast error.
"""

import numpy as np
import pytest

import relcourse as rc


def _zero(xp, t):
    return 0.0 * xp


def test_a_body_at_rest_returning_its_input():
    # issue: "assignment destination is read-only"
    w = rc.Worldline(lambda xp, t: xp, _zero)
    xp = np.array([[3.0, 0, 4.0], [0, 1.0, 0]])
    np.testing.assert_array_equal(rc.emission_time(w, xp, 0.0, method="solve"), [-5.0, -1.0])
    np.testing.assert_array_equal(rc.apparent_position(w, xp, 2.0, method="solve"), xp)
    np.testing.assert_allclose(rc.doppler_factor(w, xp, 2.0, method="solve"), 1.0)
    # also with a visibility horizon given as a function
    w2 = rc.Worldline(lambda xp, t: xp, _zero, first_visible=lambda xp: np.zeros(len(xp)))
    ev = rc.emission_event(w2, xp, [[-1.0], [6.0]], method="solve")
    assert ev.visible.tolist() == [[False, False], [True, True]]


def test_the_result_of_a_moving_worldline_is_on_the_light_cone():
    def pos(xp, t):
        return xp + np.multiply.outer(t, [0.6, 0.0, 0.0]) + [0.0, 2.0, 0.0]

    w = rc.Worldline(pos, lambda xp, t: np.broadcast_to([0.6, 0.0, 0.0], xp.shape))
    ref = rc.Inertial([0.6, 0, 0], a=[0, 2, 0])
    xp = np.random.default_rng(1).uniform(-1, 1, (20, 3))
    # Inertial's position is a + beta t + contracted offsets; the Worldline above moves
    # the offsets rigidly, so compare with Inertial at gamma-stretched offsets
    g = ref.gamma
    xr = xp * [g, 1, 1]
    np.testing.assert_allclose(rc.emission_time(w, xp, 1.5, method="solve"),
                               rc.emission_time(ref, xr, 1.5), rtol=0, atol=1e-14)


@pytest.mark.parametrize("bad,match", [
    (lambda xp, t: np.zeros(2), r"Worldline position function returned shape \(2,\)"),
    (lambda xp, t: None, r"Worldline position function returned None"),
    (lambda xp, t: xp * np.nan, r"Worldline position function returned NaN or infinite"),
    (lambda xp, t: xp + np.inf, r"Worldline position function returned NaN or infinite"),
    (lambda xp, t: xp.astype(complex), r"Worldline position function returned .*real"),
    (lambda xp, t: np.full(xp.shape, "0"), r"Worldline position function returned .*text"),
    (lambda xp, t: xp[..., :2], r"returned shape \(1, 2\) for xp of shape \(1, 3\)"),
])
def test_bad_positions_are_reported_with_the_function_named(bad, match):
    w = rc.Worldline(bad, _zero)
    with pytest.raises((ValueError, rc.RelativityError), match=match):
        rc.emission_time(w, [[1.0, 0, 0]], 0.0, method="solve")


@pytest.mark.parametrize("bad,match", [
    (lambda xp, t: np.zeros_like(xp) + np.array([2.0, 0, 0]), r"speed \|v\| >= 1 .*\|v\| = 2"),
    (lambda xp, t: np.zeros_like(xp) + np.array([1.0, 0, 0]), r"speed \|v\| >= 1"),
    (lambda xp, t: None, r"Worldline velocity function returned None"),
    (lambda xp, t: np.zeros((5, 3)), r"Worldline velocity function returned shape \(5, 3\)"),
])
def test_bad_velocities_are_reported_with_the_function_named(bad, match):
    w = rc.Worldline(lambda xp, t: xp, bad)
    with pytest.raises((ValueError, rc.RelativityError), match=match):
        rc.emission_time(w, [[1.0, 0, 0]], 0.0, method="solve")


def test_the_point_and_time_are_in_the_message():
    def pos(xp, t):
        out = np.array(xp, dtype=float)
        out[t > 5] = np.nan        # breaks down later in time
        return out

    w = rc.Worldline(pos, _zero)
    with pytest.raises(rc.RelativityError, match=r"at t = 10 for xp = \[1.0, 2.0, 3.0\]"):
        w.position([[0.0, 0, 0], [1.0, 2.0, 3.0]], [0.0, 10.0])


def test_bad_first_visible_and_non_callables():
    with pytest.raises(TypeError, match=r"^position: must be a callable"):
        rc.Worldline(1, _zero)
    with pytest.raises(TypeError, match=r"^first_visible: must be None or a callable"):
        rc.Worldline(_zero, _zero, first_visible=3.0)
    for bad, match in ((lambda xp: None, "returned None"),
                       (lambda xp: np.full(len(xp), np.nan), "returned NaN"),
                       (lambda xp: np.zeros(7), "returned shape")):
        w = rc.Worldline(lambda xp, t: xp, _zero, first_visible=bad)
        with pytest.raises((ValueError, rc.RelativityError), match=match):
            rc.visible(w, [[1.0, 0, 0], [0, 1.0, 0]], 0.0)


def test_user_motion_subclasses_are_validated_too():
    class Drifting(rc.Motion):
        def position(self, xp, t):
            return np.zeros(4)               # wrong

        def velocity(self, xp, t):
            return np.zeros_like(np.asarray(xp, dtype=float))

    with pytest.raises(ValueError, match=r"^Drifting.position returned shape \(4,\)"):
        rc.emission_time(Drifting(), [1.0, 0, 0], 0.0)

    class TooFast(rc.Motion):
        def position(self, xp, t):
            return np.asarray(xp, dtype=float) + 0.0

        def velocity(self, xp, t):
            return np.zeros_like(np.asarray(xp, dtype=float)) + np.array([0, 0, 1.5])

    with pytest.raises(rc.RelativityError, match=r"^TooFast.velocity returned a speed"):
        rc.emission_time(TooFast(), [1.0, 0, 0], 0.0)
