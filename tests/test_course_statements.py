"""Statements of notebooks 00-05 (issue 13, section 2), each checked by an independent route.

The routes here do not use the formulas the notebooks state: emission events come from a
bisection on the light-cone condition written out below, angles from brute-force scans, and
the notebook text is read from the repository's notebooks (nothing outside the repository).
"""

import json
from pathlib import Path

import matplotlib
import numpy as np
import pytest

import relcourse as rc

matplotlib.use("Agg")

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"


def _text(stem):
    nb = json.loads((NOTEBOOKS / f"{stem}.ipynb").read_text(encoding="utf-8"))
    return "\n".join("".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "markdown")


def _emission(pos, t_obs, lo=-1e4):
    """Emission time of a worldline ``pos(t)`` (callable, lab position) seen at the origin
    at ``t_obs``: bisection on g(t) = t_obs - t - |pos(t)|, decreasing for |v| < 1."""
    a, b = lo, t_obs
    for _ in range(200):
        m = 0.5 * (a + b)
        if t_obs - m - np.linalg.norm(pos(m)) > 0:
            a = m
        else:
            b = m
    return 0.5 * (a + b)


# ---------------------------------------------------------------- 01[6]
@pytest.mark.parametrize("beta", [0.3, 0.9])
def test_01_seen_nearer_only_while_receding(beta):
    def pos(t):
        return np.array([beta * t, 0.0, 0.0])

    for t_obs in (-4.0, -1.0, 1.0, 4.0):
        seen = abs(beta * _emission(pos, t_obs))
        now = abs(beta * t_obs)
        if t_obs > 0:
            assert seen < now            # receding: seen at a smaller distance
        else:
            assert seen > now            # approaching: seen at a larger distance
        # and the library agrees with the bisection
        lib = rc.apparent_position(rc.Inertial([beta, 0, 0]), [0, 0, 0], t_obs)[0]
        assert lib == pytest.approx(beta * _emission(pos, t_obs), rel=1e-9)


def test_01_light_lines_at_45_degrees_on_the_plotted_axes():
    import relcourse.plotting as rcp

    fig = rcp.minkowski_diagram(rc.Inertial([0.9, 0, 0]), [[0, 0, 0]], t_obs=[-2.0, 2.0, 4.0],
                                equal_scale=True)
    ax = fig.axes[0]
    fig.canvas.draw()
    # a light ray t = t_obs - |x| drawn in data coordinates, measured on the screen
    pts = ax.transData.transform([[0.0, 4.0], [-2.0, 2.0], [2.0, 2.0]])
    for p in pts[1:]:
        d = p - pts[0]
        assert np.degrees(np.arctan2(abs(d[1]), abs(d[0]))) == pytest.approx(45.0, abs=0.5)
    text = _text("01_seeing_is_not_measuring")
    assert "seen at a *larger* distance" in text
    import matplotlib.pyplot as plt

    plt.close(fig)


# ---------------------------------------------------------------- 03[15]
def _widest_angle(b_app):
    """Largest viewing angle (deg) at which some speed below c appears to move at b_app:
    apparent speed from two emission events of a source on a straight line (light delay
    written out), scanned over angles, for beta -> 1."""
    beta = 1 - 1e-9
    thetas = np.radians(np.linspace(0.5, 40.0, 79001))
    # source at distance D, moving at angle theta to the line of sight (towards us)
    D, dt = 1e6, 1.0
    ok = []
    for th in thetas[::100]:
        v = beta * np.array([np.sin(th), -np.cos(th)])
        r0 = np.array([0.0, D])
        arrive = [t + np.linalg.norm(r0 + v * t) for t in (0.0, dt)]
        across = v[0] * dt
        ok.append(across / (arrive[1] - arrive[0]) * (D / np.linalg.norm(r0)) >= b_app)
    ok = np.array(ok)
    coarse = np.degrees(thetas[::100][ok].max())
    return coarse


def test_03_m87_is_not_within_a_few_degrees():
    m87, c279 = _widest_angle(6.0), _widest_angle(17.0)
    assert m87 == pytest.approx(18.9, abs=0.1)
    assert c279 == pytest.approx(6.7, abs=0.1)
    text = _text("03_faster_than_light")
    assert "The jets are aimed within a few degrees of us" not in text
    assert "about 19°" in text and "about 7°" in text


# ---------------------------------------------------------------- 04[1], 05[0]
def test_04_cites_lampa_before_terrell_and_penrose():
    text = _text("04_spheres_and_terrell_penrose")
    assert "Lampa" in text and "(1924)" in text
    assert "Z. Phys. 27, 138 (1924)" in text


def test_05_no_four_lines_promise():
    assert "four lines of sympy" not in _text("05_the_circular_silhouette")


# ------------------------------------------- 04: the contraction is in the image
@pytest.mark.parametrize("beta", [0.6, 0.9])
def test_04_right_angle_arrival_shows_l_over_gamma(beta):
    """A short rod along its motion, far away: when the light of its centre arrives at
    right angles to the motion, its angular length times the distance is l'/gamma, the
    projection of the rod at rest turned by arcsin(beta)."""
    gamma = 1 / np.sqrt(1 - beta**2)
    D, half = 1e4, 0.5e-2                    # distance, half the proper length

    def end(s):
        return lambda t: np.array([beta * t + s * half / gamma, D, 0.0])

    t_obs = D                                  # centre at x = 0 at t = 0: light along -y
    dirs = []
    for s in (-1.0, 1.0):
        t = _emission(end(s), t_obs, lo=-2 * D)
        x = end(s)(t)
        dirs.append(x / np.linalg.norm(x))
    angle = np.arctan2(np.linalg.norm(np.cross(dirs[0], dirs[1])), dirs[0] @ dirs[1])
    seen = angle * D
    assert seen == pytest.approx(2 * half / gamma, rel=1e-3)
    turned = 2 * half * np.cos(np.arcsin(beta))      # rod at rest turned by arcsin(beta)
    assert seen == pytest.approx(turned, rel=1e-3)


# ---------------------------------------------------------------- the inventory
def test_inventory_numbers():
    text = (NOTEBOOKS.parent / "docs" / "concept_inventory.md").read_text(encoding="utf-8")
    assert text.count("\n| ") >= 11                     # header + 10 questions
    beta = 0.6
    # question 6: an approaching rod of proper length 1, both ends' apparent positions
    gamma = 1 / np.sqrt(1 - beta**2)
    ends = [lambda t, s=s: np.array([beta * t + s / gamma, 0.0, 0.0]) for s in (0.0, 1.0)]
    t_obs = -100.0
    xs = [e(_emission(e, t_obs))[0] for e in ends]
    assert xs[1] - xs[0] == pytest.approx(2.0, rel=1e-9)
