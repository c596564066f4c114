"""Tests of relcourse.errata: each printed formula of a FAIL row of the checklist disagrees
with the engine at the row's example, the corrected form agrees, and the engine numbers agree
with independent brute-force solutions (scipy brentq on the literal worldlines).
"""

import math

import numpy as np
import pytest
from reference import inertial_emission_mp
from scipy.optimize import brentq

import relcourse as rc
from relcourse import errata

# ---------------------------------------------------------------------------------------
# Independent references (literal formulas, no relcourse code)
# ---------------------------------------------------------------------------------------


def rigid_x(t, l, alpha, v0=0.0, x0=0.0):
    """Literal Born-rigid worldline x_P + sqrt((1/alpha + l)^2 + (t - t_P)^2)."""
    g0 = 1 / math.sqrt(1 - v0 * v0)
    t_p, x_p = -g0 * v0 / alpha, x0 - g0 / alpha
    return x_p + math.sqrt((1 / alpha + l) ** 2 + (t - t_p) ** 2)


def rigid_emission(t_obs, l, y, z, alpha, v0=0.0, x0=(0.0, 0.0, 0.0)):
    """(t_em, x_em) by brentq on t_obs - t - |x(t)| = 0."""

    def pos(t):
        return np.array([rigid_x(t, l, alpha, v0, x0[0]), x0[1] + y, x0[2] + z])

    def g(t):
        return t_obs - t - float(np.linalg.norm(pos(t)))

    lo = t_obs - 1.0
    while g(lo) <= 0:
        lo = t_obs - 2 * (t_obs - lo)
    t = brentq(g, lo, t_obs, xtol=1e-15, rtol=1e-15, maxiter=500)
    return t, pos(t)


def inertial_xapp(beta, a, xp, t_obs):
    return inertial_emission_mp(beta, a, xp, t_obs)[1]


# ---------------------------------------------------------------------------------------
# The table itself
# ---------------------------------------------------------------------------------------


def test_checklist_rows_and_fail_rows():
    rows = errata.checklist()
    assert [r.row for r in rows] == list(range(1, 67))
    assert all(r.verdict in ("PASS", "FAIL") for r in rows)
    fail = [r.row for r in rows if r.verdict == "FAIL"]
    assert fail == list(errata.FAIL_ROWS)
    assert len(fail) == 20
    # every FAIL row says what kind of error it is; a PASS row at most carries a note
    assert all(r.kind for r in rows if r.verdict == "FAIL")
    assert {r.kind for r in rows if r.verdict == "PASS"} <= {"", "note"}
    assert all(r.topic and r.finding for r in rows)


def test_checklist_labels_match_the_comparisons(table):
    rows = errata.checklist()
    for row, c in table.items():
        assert rows[row - 1].label == c.label


def test_format_checklist_lists_every_row():
    lines = errata.format_checklist().splitlines()
    assert len(lines) == 2 + 66
    assert lines[2 + 13].startswith("| 14 | (22) |") and "FAIL (domain)" in lines[2 + 13]


@pytest.fixture(scope="module")
def table():
    return {c.row: c for c in errata.table()}


@pytest.mark.parametrize("row", errata.FAIL_ROWS)
def test_printed_disagrees_and_corrected_agrees(table, row):
    c = table[row]
    assert c.printed_ok is False, f"row {row}: the printed form should disagree"
    if c.corrected is not None:
        assert c.corrected_ok is True, f"row {row}: the corrected form should agree"
    # The flags are consistent with the numbers they summarise.
    if c.printed is not None and np.all(np.isfinite(np.asarray(c.printed, dtype=float))):
        assert not np.allclose(c.printed, c.engine, rtol=c.rtol, atol=1e-12)
    if c.corrected is not None:
        assert np.allclose(c.corrected, c.engine, rtol=c.rtol, atol=1e-9)


def test_compare_rejects_other_rows():
    for bad in (1, 44, "5", 5.0, True):
        with pytest.raises(ValueError, match="row"):
            errata.compare(bad)


def test_format_table_lists_every_row(table):
    text = errata.format_table()
    lines = text.splitlines()
    assert len(lines) == 2 + len(errata.FAIL_ROWS)
    for row, line in zip(errata.FAIL_ROWS, lines[2:], strict=True):
        assert line.startswith(f"| {row} |")
        assert "| no |" in line           # no printed form agrees


# ---------------------------------------------------------------------------------------
# Engine values against independent brute force
# ---------------------------------------------------------------------------------------


def test_inertial_rows_against_brute_force(table):
    assert table[5].engine == pytest.approx(inertial_xapp([0.6, 0, 0], [0, 0, 0], [0, 0, 0],
                                                          -2.0)[0], rel=1e-13)
    assert table[5].engine == pytest.approx(-3.0)
    assert table[5].printed == pytest.approx(-0.75)
    assert table[6].engine == pytest.approx(0.75) and table[6].printed == pytest.approx(1.25)
    th, ph = 1.0, 0.7
    xp = [math.sin(th) * math.sin(ph), math.sin(th) * math.cos(ph), math.cos(th)]
    dx = (inertial_xapp([0.6, 0, 0], [2, 0, 0], xp, 0.0)[0]
          - inertial_xapp([0.6, 0, 0], [0, 0, 0], xp, 0.0)[0])
    assert table[10].engine == pytest.approx(dx, rel=1e-12)
    assert round(table[10].engine, 6) == 1.507986 and round(table[10].printed, 6) == 0.007986
    assert table[10].extra["printed_at_a0"] == pytest.approx(-1.5)
    assert table[14].engine == pytest.approx(
        inertial_xapp([0.7, 0, 0], [0, 0, 0], [4, 0, 0], -10.0)[0], rel=1e-13)
    assert round(table[14].engine, 3) == -13.811 and round(table[14].printed, 3) == -2.437
    assert table[17].engine == pytest.approx(4.6875, rel=1e-6)
    assert table[17].extra["slope"] == pytest.approx(0.75)


def test_row13_axis_is_the_tangent_cone_axis(table):
    # Independent: tangent points from the origin to the sphere |x - C| = R lie on one
    # cone about C/|C| (half-angle asin(R/|C|)); the printed axis is off that cone.
    C = np.array([0.0, 3.0, 5.0])
    R = 1.5
    d = np.linalg.norm(C)
    u = C / d
    e1 = np.cross(u, [1.0, 0, 0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(u, e1)
    psi = np.linspace(0, 2 * np.pi, 50)
    # tangent point: distance sqrt(d^2 - R^2) from the origin at angle asin(R/d) from u
    s = math.sqrt(d * d - R * R)
    ang = math.asin(R / d)
    pts = s * (math.cos(ang) * u + math.sin(ang) * (np.cos(psi)[:, None] * e1
                                                     + np.sin(psi)[:, None] * e2))
    assert np.allclose(np.linalg.norm(pts - C, axis=1), R)          # on the sphere
    assert np.allclose(np.einsum("ij,ij->i", pts, pts - C), 0, atol=1e-12)  # tangent
    dirs = pts / np.linalg.norm(pts, axis=1, keepdims=True)
    eng = np.array(table[13].engine)
    assert np.ptp(dirs @ eng) < 1e-12                                 # one cone
    assert np.ptp(dirs @ np.array(table[13].printed)) > 1e-2          # not about printed
    assert np.allclose(table[13].engine, (0, 0.515, 0.857), atol=1e-3)
    assert np.allclose(table[13].printed, (0, 0.316, 0.949), atol=1e-3)
    big = table[13].extra
    assert np.allclose(big["corrected_for_shift_20"], (0, 0.124, 0.992), atol=1e-3)
    assert np.allclose(big["printed_for_shift_20"], table[13].printed)


def test_row25_curvature_at_the_poles_goes_to_zero(table):
    c = table[25]
    assert c.engine == pytest.approx(1 - 0.99**2, rel=1e-6)
    assert c.extra["K_front_engine"] == pytest.approx(1 / (1 - 0.99**2), rel=1e-6)
    # the trend the text gets backwards: K(pole) falls as beta grows
    m9 = rc.Inertial([0.9, 0, 0])
    k9 = errata._gaussian_curvature(errata._sphere_chart(m9, 1.0, [0, 0, 1], 0.0))
    assert k9 == pytest.approx(0.19, rel=1e-6) and c.engine < k9


def test_row27_and_row29_shapes(table):
    # curvature of the image of the vertical line at its centre, by a 3-point circle fit
    # through brute-force images (independent of errata's stencil)
    pts = [inertial_xapp([0.6, 0, 0], [0, 0, 0], [0, 0, z], -4.0) for z in (-1e-3, 0, 1e-3)]
    a, b, c = (np.array(p) for p in pts)
    k_circle = 4 * np.linalg.norm(np.cross(b - a, c - a)) / (
        2 * np.linalg.norm(b - a) * np.linalg.norm(c - b) * np.linalg.norm(c - a))
    assert table[27].engine == pytest.approx(k_circle, rel=1e-5)
    assert table[27].engine == pytest.approx(0.25, rel=1e-6)
    assert table[27].printed == -0.25
    # row 29: the apparent circle is not planar; the check found 0.042 and the torsions
    # -0.12, -0.18, 0.05 in do Carmo's sign convention (opposite to relcourse's)
    assert round(table[29].engine, 3) == 0.042
    tau = table[29].extra["torsion"]
    assert [round(-tau[p], 2) for p in (0.5, 1.0, 2.0)] == [-0.12, -0.18, 0.05]


def test_row32_doppler_against_reception_times(table):
    # Independent: D = d(tau_source)/d(t_obs) from two brute-force emission events.
    beta, a, xp, t_obs = [0.6, 0, 0], [0, 1, 0], [0.5, 0, 0], 2.0
    g = 1.25
    h = 1e-5
    t1 = inertial_emission_mp(beta, a, xp, t_obs - h)[0]
    t2 = inertial_emission_mp(beta, a, xp, t_obs + h)[0]
    D = (t2 - t1) / (g * 2 * h)            # f_r / f_s = dtau_source / dt_received
    assert table[32].engine == pytest.approx(D, rel=1e-7)
    assert round(table[32].engine, 6) == 0.579180 and round(table[32].printed, 6) == 0.563098


def test_born_rigid_rows_against_brute_force(table):
    assert table[43].engine == pytest.approx(rigid_x(2.0, 3.0, 0.9, 0.5, 1.0), rel=1e-13)
    assert round(table[43].engine, 4) == 4.6036 and round(table[43].printed, 4) == 4.9809
    assert round(table[43].extra["printed_at_origin"], 3) == 0.136
    # row 48: apparent velocity by differencing brute-force apparent positions
    for t_obs, want in ((0.0, 0.0), (-1.99, -2.0e4)):
        h = 1e-6

        def xapp(t):
            return rigid_emission(t, 0, 0, 0, 0.5)[1][0]

        v = (xapp(t_obs + h) - xapp(t_obs - h)) / (2 * h)
        assert v == pytest.approx(want, rel=1e-3, abs=1e-6)
    assert table[48].engine == pytest.approx(0.0, abs=1e-12)
    assert table[48].extra["engine_near_horizon"] == pytest.approx(-2.0e4, rel=1e-3)
    # row 51
    x = rigid_emission(0.0, -1.0, 0, 0, 0.5)[1][0]
    assert table[51].extra["x_app_engine"] == pytest.approx(x, rel=1e-12)
    assert x == pytest.approx(-0.75) and table[51].extra["numerator_formula"] == -1.5
    assert table[51].engine == -1.0 and table[51].printed == 1.0
    # row 52: continuity and slopes, from brute-force images of the ends


def test_row52_length_is_continuous_with_a_kink(table):
    def length(t):
        return rigid_emission(t, 1, 0, 0, 0.5)[1][0] - rigid_emission(t, -1, 0, 0, 0.5)[1][0]

    s3 = math.sqrt(3)
    assert length(s3) == pytest.approx(table[52].extra["l_app"], rel=1e-12)
    assert round(table[52].extra["l_app"], 4) == 1.0718
    assert abs(length(s3 + 1e-9) - length(s3 - 1e-9)) < 1e-7
    assert table[52].engine == 0.0 and abs(table[52].extra["jump_raw"]) < 1e-9
    assert round(table[52].extra["slope_left"], 2) == -6.29     # the check: -6.29 -> -0.29
    assert round(table[52].extra["slope_right"], 2) == -0.29


def test_rows_54_to_66_against_brute_force(table):
    def length(t, l_rest, alpha):
        return (rigid_emission(t, l_rest / 2, 0, 0, alpha)[1][0]
                - rigid_emission(t, -l_rest / 2, 0, 0, alpha)[1][0])

    assert table[54].engine == pytest.approx(length(1.0, 2.0, 0.5), rel=1e-12)
    assert table[54].engine == pytest.approx(2.0) and table[54].printed == pytest.approx(4 / 3)
    assert table[54].extra["fig26_rear_one_plus_alpha_l"] == pytest.approx(-0.5)
    t55 = rigid_emission(1.5, 0, 1, 0, 0.5)[0]
    assert table[55].engine == pytest.approx(t55, rel=1e-12)
    t56 = rigid_emission(3.0, 0, 1, 0, 0.5)[0]
    assert table[56].engine == pytest.approx(t56, rel=1e-12)
    assert round(t56, 3) == 1.789 and round(table[56].printed, 3) == -1.789
    assert round(table[56].extra["engine_at_t_obs_2"], 3) == 0.975
    assert table[56].extra["corrected_at_t_obs_2"] == pytest.approx(
        rigid_emission(2.0, 0, 1, 0, 0.5)[0], rel=1e-12)
    t60 = rigid_emission(0.0, 0, 1, 0, 1.0, v0=0.5)[0]
    assert table[60].engine == pytest.approx(t60, rel=1e-12)
    assert round(t60, 4) == -1.0023 and round(table[60].printed, 4) == 1.0023
    assert round(table[60].extra["x_at_printed_t"], 3) == 0.715
    assert round(table[60].extra["x_app_engine"], 3) == -0.068
    th, ph = 1.0, 0.7
    t63, x63 = rigid_emission(0.0, math.sin(th) * math.sin(ph), math.sin(th) * math.cos(ph),
                              math.cos(th), 0.5)
    assert table[63].engine == pytest.approx(t63, rel=1e-12)
    assert table[63].printed == pytest.approx(-t63, rel=1e-12)
    assert table[63].extra["x_app_engine"] == pytest.approx(x63[0], rel=1e-12)
    assert table[63].extra["x_app_eq49"] == pytest.approx(x63[0], rel=1e-12)
    assert round(table[66].engine, 3) == 0.878
    assert table[66].extra["visible"] == (False, False, False, True, True)


def test_row66_threshold_by_bracketing():
    # Independent: just above the threshold the emission event exists, just below it
    # g(t) = t_obs - t - |x(t)| stays negative for all t (no past-cone crossing).
    thr = errata.corrected_visibility_threshold(10.0, 0.2, 1.0)

    def g_sup(t_obs):
        ts = t_obs - np.logspace(-3, 8, 4000)
        return max(t_obs - t - math.hypot(rigid_x(t, 0, 10.0, 0.2, 1.0), math.hypot(3, 3))
                   for t in ts)

    assert g_sup(thr + 1e-3) > 0
    assert g_sup(thr - 1e-3) < 0


# ---------------------------------------------------------------------------------------
# Corrected forms at random parameters, against brute force
# ---------------------------------------------------------------------------------------


def test_corrected_forms_at_random_parameters():
    rng = np.random.default_rng(6)
    for _ in range(6):
        b = rng.uniform(0.05, 0.95)
        t_obs = rng.uniform(-8, 8)
        assert errata.corrected_eq11(b, t_obs) == pytest.approx(
            inertial_xapp([b, 0, 0], [0, 0, 0], [0, 0, 0], t_obs)[0], rel=1e-12, abs=1e-14)
        xr, lam = rng.uniform(-5, 5), rng.uniform(0, 1)
        assert errata.corrected_eq22(b, xr, lam, t_obs) == pytest.approx(
            inertial_xapp([b, 0, 0], [0, 0, 0], [xr * lam, 0, 0], t_obs)[0], rel=1e-11,
            abs=1e-13)
        a, r, th, ph = rng.uniform(-3, 3), rng.uniform(0.1, 2), rng.uniform(0, np.pi), \
            rng.uniform(0, 2 * np.pi)
        xp = r * np.array([np.sin(th) * np.sin(ph), np.sin(th) * np.cos(ph), np.cos(th)])
        dx = (inertial_xapp([b, 0, 0], [a, 0, 0], xp, 0.0)[0]
              - inertial_xapp([b, 0, 0], [0, 0, 0], xp, 0.0)[0])
        assert errata.corrected_eq17(b, a, r, th, ph) == pytest.approx(dx, rel=1e-10,
                                                                       abs=1e-12)
        alpha, v0, x0 = rng.uniform(0.1, 2), rng.uniform(-0.9, 0.9), rng.uniform(-2, 2)
        t, l = rng.uniform(-5, 5), rng.uniform(-0.9, 3) / alpha
        assert errata.corrected_eq36(t, l, alpha, v0, x0) == pytest.approx(
            rigid_x(t, l, alpha, v0, x0), rel=1e-12, abs=1e-12)
        y = rng.uniform(-3, 3)
        assert errata.corrected_eq45(y, alpha, v0) == pytest.approx(
            rigid_emission(0.0, 0, y, 0, alpha, v0)[0], rel=1e-10, abs=1e-12)
        t_obs = rng.uniform(-0.9, 5) / alpha
        assert errata.corrected_eq43(t_obs, y, alpha) == pytest.approx(
            rigid_emission(t_obs, 0, y, 0, alpha)[0], rel=1e-9, abs=1e-11)
        r = rng.uniform(0.05, 0.95) / alpha
        assert errata.corrected_eq47(r, th, ph, alpha) == pytest.approx(
            rigid_emission(0.0, *(r * np.array([np.sin(th) * np.sin(ph),
                                                np.sin(th) * np.cos(ph), np.cos(th)])),
                           alpha)[0], rel=1e-10)
        l_rest = rng.uniform(0.1, 1.9) / alpha
        t_obs = rng.uniform(-0.9, 5) / alpha
        want = (rigid_emission(t_obs, l_rest / 2, 0, 0, alpha)[1][0]
                - rigid_emission(t_obs, -l_rest / 2, 0, 0, alpha)[1][0])
        assert errata.corrected_eq42(l_rest, alpha, t_obs) == pytest.approx(want, rel=1e-9)


def test_corrected_doppler_matches_reception_rate():
    rng = np.random.default_rng(32)
    for _ in range(4):
        beta = rng.uniform(-0.5, 0.5, 3)
        a, xp = rng.uniform(-3, 3, 3), rng.uniform(-1, 1, 3)
        t_obs = rng.uniform(-4, 4)
        g = 1 / math.sqrt(1 - beta @ beta)
        h = 1e-5
        t1 = inertial_emission_mp(beta, a, xp, t_obs - h)[0]
        t2 = inertial_emission_mp(beta, a, xp, t_obs + h)[0]
        D = (t2 - t1) / (g * 2 * h)
        assert errata.corrected_doppler_factor(beta, a, xp, t_obs) == pytest.approx(D, rel=1e-6)


def test_domain_errors():
    with pytest.raises(rc.RelativityError, match="l_rest"):
        errata.corrected_eq42(6.0, 0.5, 1.0)                 # fig. 26's rod
    with pytest.raises(ValueError, match="root"):
        errata.corrected_eq43(1.0, 1.0, 0.5, root="x")
    with pytest.raises(ZeroDivisionError):
        errata.printed_translated_axis([0, 3, 0], [0, 0, 1])  # a perpendicular to the axis


def test_sphere_image_curvature_against_eq27_and_eq49():
    # eq. (27) (PASS, checklist row 22): K = (1 - b^2) / (r^2 (1 - b^2 sin^2 th sin^2 ph)^2)
    rng = np.random.default_rng(27)
    for _ in range(5):
        b, r = rng.uniform(0.0, 0.95), rng.uniform(0.5, 3.0)
        th, ph = rng.uniform(0.2, 2.9), rng.uniform(0, 2 * np.pi)
        d = [np.sin(th) * np.sin(ph), np.sin(th) * np.cos(ph), np.cos(th)]
        k27 = (1 - b * b) / (r * r * (1 - b * b * np.sin(th) ** 2 * np.sin(ph) ** 2) ** 2)
        k = errata.sphere_image_curvature(rc.Inertial([b, 0, 0]), r, d)
        assert k == pytest.approx(k27, rel=1e-6)
    # eq. (49): an accelerating sphere from rest, seen at t_obs = 0, is round (K = 1/r^2)
    assert errata.sphere_image_curvature(rc.BornRigid(0.5), 1.5, [0.3, -0.5, 0.8]) == \
        pytest.approx(1 / 1.5**2, rel=1e-6)


def test_sphere_image_curvature_errors():
    m = rc.BornRigid(0.5)
    with pytest.raises(rc.RelativityError, match="not visible"):
        errata.sphere_image_curvature(m, 1.0, [0, 0, 1], t_obs=-3.0)
    with pytest.raises(ValueError, match="radius"):
        errata.sphere_image_curvature(m, -1.0, [0, 0, 1])
    with pytest.raises(ValueError, match="direction"):
        errata.sphere_image_curvature(m, 1.0, [0, 0, 0])
