"""Optics: sky directions, cameras, colour, aberration, intensity, apparent speeds.

Every formula is checked against an independent computation: colour-science (imported
here only, never by the core), a 4-vector boost with ``lorentz_matrix`` or 40-digit
mpmath, the engine's emission events, the Planck spectrum, numerical quadrature and
brute-force maximisation.
"""

import mpmath as mp
import numpy as np
import pytest
from hypothesis import assume, example, given
from hypothesis import strategies as st
from scipy.integrate import quad
from scipy.optimize import minimize_scalar

import relcourse as rc
from relcourse import optics, scenes

# colour-science switches numpy to legacy="1.13" printing when imported, which would break
# every doctest collected after this file: import it with numpy's print options restored.
with np.printoptions():
    import colour

CMFS = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"]
SRGB = colour.models.RGB_COLOURSPACE_sRGB

unit = st.tuples(st.floats(-1, 1), st.floats(0, 2 * np.pi)).map(
    lambda cz: np.array(
        [np.sqrt(1 - cz[0] ** 2) * np.cos(cz[1]), np.sqrt(1 - cz[0] ** 2) * np.sin(cz[1]), cz[0]]
    )
)
speed = st.one_of(st.floats(0, 0.999), st.floats(1e-6, 1e-3).map(lambda e: 1 - e), st.just(0.0))
vec10 = st.tuples(*[st.floats(-10, 10)] * 3).map(np.array)


# ----------------------------------------------------------------------------- colour
def test_shipped_cie_table_is_colour_sciences():
    wl, values = optics._cmf_table()
    np.testing.assert_array_equal(wl, np.arange(380, 781))
    keep = (CMFS.wavelengths >= 380) & (CMFS.wavelengths <= 780)
    np.testing.assert_array_equal(CMFS.wavelengths[keep], wl)
    np.testing.assert_allclose(values, CMFS.values[keep], rtol=1e-15, atol=0)


def test_cmfs_between_table_points_match_colour_interpolation():
    lam = np.linspace(380.2, 779.7, 997)
    ours = optics.cie1931_cmfs(lam)
    ref = CMFS[lam]  # colour-science's Sprague interpolation
    # linear vs Sprague interpolation of a 1 nm table: differences ~ 1e-4 of the peak
    assert np.max(np.abs(ours - ref)) < 2e-3
    np.testing.assert_allclose(optics.cie1931_cmfs([555.0])[0], CMFS[555.0], rtol=1e-15)
    np.testing.assert_array_equal(optics.cie1931_cmfs([379.9, 780.1, 1e4]), 0.0)


def test_xyz_to_linear_srgb_and_encoding_match_colour():
    rng = np.random.default_rng(0)
    xyz = rng.uniform(0, 1, (200, 3))
    ref = colour.XYZ_to_RGB(xyz, SRGB, apply_cctf_encoding=False)
    np.testing.assert_allclose(optics.xyz_to_linear_srgb(xyz), ref, rtol=1e-12, atol=1e-14)
    lin = rng.uniform(0, 1, 500)
    lin[:3] = [0.0, 0.0031308, 1.0]
    np.testing.assert_allclose(
        optics.srgb_encode(lin), colour.cctf_encoding(lin, function="sRGB"), atol=1e-12
    )


@pytest.mark.parametrize(
    "nm, hue",
    [(580.0, "yellow"), (450.0, "blue"), (650.0, "red"), (300.0, "black"), (900.0, "black")],
)
@pytest.mark.parametrize("brightness", ["full", "relative"])
def test_named_colours(nm, hue, brightness):
    r, g, b = rc.wavelength_to_srgb(nm, brightness=brightness)
    if hue == "black":
        assert r == g == b == 0.0
    elif hue == "yellow":
        assert min(r, g) > 2 * b and b < 0.1 and r > 0.5 and g > 0.5
    elif hue == "blue":
        assert b > 2 * max(r, g) and b > 0.3
    else:
        assert r > 2 * max(g, b) and r > 0.5


def test_black_outside_380_780_and_nan_passes():
    out = rc.wavelength_to_srgb([[379.99, 380.0], [780.0, 780.01]])
    assert out.shape == (2, 2, 3)
    assert np.all(out[0, 0] == 0) and np.all(out[1, 1] == 0)
    assert out[0, 1].max() > 0 and out[1, 0].max() > 0  # the range is inclusive
    assert np.isnan(rc.wavelength_to_srgb(np.nan)).all()
    vis = rc.wavelength_to_srgb(np.linspace(380, 780, 801))
    assert vis.min() >= 0 and vis.max() <= 1


def test_normalisation_full_and_relative():
    lam = np.linspace(381, 779, 399)
    full = rc.wavelength_to_srgb(lam)
    np.testing.assert_allclose(full.max(axis=1), 1.0, rtol=1e-12)
    rel = rc.wavelength_to_srgb(lam, brightness="relative")
    assert rel.max() == pytest.approx(1.0, abs=1e-3)
    assert np.all(rel <= full + 1e-12)
    # the eye's sensitivity: the ends fade, the middle does not
    assert rel[0].max() < 0.2 and rel[-1].max() < 0.2


@pytest.mark.parametrize("brightness", ["full", "relative"])
def test_gamut_mapping_keeps_the_dominant_wavelength(brightness):
    # Adding white moves a colour straight towards the white point: its dominant
    # wavelength (computed by colour-science from the decoded output) must be the input.
    lam = np.arange(420.0, 641.0, 10.0)
    rgb = rc.wavelength_to_srgb(lam, brightness=brightness)
    xy = colour.XYZ_to_xy(colour.sRGB_to_XYZ(rgb))
    for w, c in zip(lam, xy, strict=True):
        dw = colour.dominant_wavelength(c, SRGB.whitepoint, CMFS)[0]
        assert abs(float(dw) - w) <= 1.0, (w, dw)


def test_colour_input_errors():
    with pytest.raises(rc.RelativityError, match="nm"):
        rc.wavelength_to_srgb(-1.0)
    with pytest.raises(rc.RelativityError, match="nm"):
        rc.wavelength_to_srgb(np.inf)
    with pytest.raises(ValueError, match="brightness"):
        rc.wavelength_to_srgb(500.0, brightness="max")
    with pytest.raises(ValueError, match="nm"):
        rc.wavelength_to_srgb("red")


def test_received_wavelength_and_errors():
    np.testing.assert_allclose(rc.received_wavelength(580.0, [0.5, 1.0, 2.0]), [1160, 580, 290])
    assert np.isnan(rc.received_wavelength(580.0, np.nan))
    with pytest.raises(rc.RelativityError, match="D"):
        rc.received_wavelength(580.0, 0.0)
    with pytest.raises(rc.RelativityError, match="lambda_source"):
        rc.received_wavelength(-580.0, 1.0)


def doppler10(lam_s, beta, t):
    """The paper's eq. (doppler10), north pole of the unit sphere (erratum 35)."""
    return lam_s * np.sqrt(1 - beta**2) / (1 - t * beta**2 / np.sqrt(1 - beta**2 + t**2 * beta**2))


def test_observed_wavelength_is_the_papers_doppler10():
    s = scenes.get("doppler_fig_3_north_pole")
    t = np.asarray(s.t_obs)
    xp = s.body().vertices[0]
    beta = s.motion.beta[0]
    lam = rc.observed_wavelength(s.motion, xp, t, s.extra["wavelength_nm"])
    np.testing.assert_allclose(lam, doppler10(580.0, beta, t), rtol=1e-13)
    # the limits sqrt((1 -+ beta)/(1 +- beta)) lambda_s
    far = rc.observed_wavelength(s.motion, xp, [-1e12, 1e12])
    limits = np.sqrt([(1 - beta) / (1 + beta), (1 + beta) / (1 - beta)])
    np.testing.assert_allclose(far, 580 * limits)


def test_doppler_fig_2_caption_all_blue_then_all_red():
    s = scenes.get("doppler_fig_2_sphere")
    v = s.body().vertices
    lam_early = rc.observed_wavelength(s.motion, v, -10.0)
    lam_late = rc.observed_wavelength(s.motion, v, 10.0)
    assert np.all(lam_early < 580) and np.all(lam_late > 580)


# ----------------------------------------------------------------------------- aberration
def boost_mp(n_prime, beta, dps=40):
    """Photon (1, n') in S' boosted to S (S' moves with beta): exact rationals -> mpmath."""
    with mp.workdps(dps):
        b = [mp.mpf(float(x)) for x in beta]
        n = [mp.mpf(float(x)) for x in n_prime]
        norm = mp.sqrt(sum(x * x for x in n))
        n = [x / norm for x in n]
        b2 = sum(x * x for x in b)
        g = 1 / mp.sqrt(1 - b2)
        bn = sum(x * y for x, y in zip(b, n, strict=True))
        k0 = g * (1 + bn)
        k = [n[i] + g * b[i] + (g * g / (1 + g)) * b[i] * bn for i in range(3)]
        return np.array([float(x / k0) for x in k]), float(k0)


@given(unit, unit, speed)
def test_aberrate_matches_an_exact_boost_of_the_wave_vector(n_prime, direction, s):
    beta = s * direction
    n, D = rc.aberrate(n_prime, beta, return_doppler=True)
    n_ref, D_ref = boost_mp(n_prime, beta)
    g = float(rc.gamma(beta))
    # inherent conditioning: the map magnifies angles by up to 2 gamma
    np.testing.assert_allclose(n, n_ref, rtol=0, atol=8e-16 * 2 * g + 1e-15)
    assert D == pytest.approx(D_ref, rel=1e-13)
    assert np.linalg.norm(n) == pytest.approx(1.0, abs=1e-15)


def test_aberrate_agrees_with_lorentz_matrix_and_round_trips():
    rng = np.random.default_rng(3)
    n_prime = rng.normal(size=(500, 3))
    n_prime /= np.linalg.norm(n_prime, axis=1, keepdims=True)
    beta = rng.normal(size=(500, 3))
    beta *= (rng.uniform(0, 0.95, 500) / np.linalg.norm(beta, axis=1))[:, None]
    k_prime = np.concatenate([np.ones((500, 1)), n_prime], axis=1)
    k = np.einsum("nij,nj->ni", rc.lorentz_matrix(-beta), k_prime)  # S' -> S
    n, D = rc.aberrate(n_prime, beta, return_doppler=True)
    np.testing.assert_allclose(n, k[:, 1:] / k[:, :1], atol=1e-13)
    np.testing.assert_allclose(D, k[:, 0], rtol=1e-13)
    np.testing.assert_allclose(rc.aberrate(n, -beta), n_prime, atol=1e-13)


def rest_frame_photon(m, ev):
    """Rest-frame direction of the photon from its emission event to the observer."""
    delta = np.concatenate([[ev.t_obs - ev.t_em], -ev.x_em])  # emission -> reception
    d = rc.lorentz_matrix(m.beta) @ delta
    return d[1:] / np.linalg.norm(d[1:]), d


@given(unit, speed, vec10, vec10, st.floats(-50, 50))
# found by hypothesis: |beta|^2 subnormal made aberrate's direction wrong by 1e-8
@example(np.array([np.sqrt(3) / 2, 0.0, 0.5]), 1.1881116556258015e-158, np.zeros(3),
         np.array([0.0, 0.0, 1.0]), 0.0)
def test_aberrated_rest_frame_direction_is_minus_x_app(direction, s, a, xp, t_obs):
    # the paper's claim after eq. (doppler13) (erratum 36)
    m = rc.Inertial(s * direction, a)
    ev = rc.emission_event(m, xp, t_obs)
    assume(np.linalg.norm(ev.x_em) > 1e-6)
    r_hat, d = rest_frame_photon(m, ev)
    assert d[0] == pytest.approx(np.linalg.norm(d[1:]), rel=1e-9)  # a null vector
    n, D = rc.aberrate(r_hat, m.beta, return_doppler=True)
    sc = 1e-12 * m.gamma**2 * (1 + abs(t_obs) + np.linalg.norm(a) + np.linalg.norm(xp))
    sc /= np.linalg.norm(ev.x_em)
    np.testing.assert_allclose(n, -ev.x_em / np.linalg.norm(ev.x_em), atol=sc + 1e-13)
    assert D == pytest.approx(float(rc.doppler_factor(m, xp, t_obs)), rel=sc + 1e-13)


def test_papers_doppler6_with_corrected_doppler7_gives_the_same_r_hat():
    # r'(x'0) = -beta x'0 + beta (beta.d) gamma/(1+gamma) - d with d the point's lab
    # position at t = 0 and x'0 = gamma (t_obs + beta.d) (erratum 32, second form)
    rng = np.random.default_rng(5)
    for _ in range(100):
        beta = rng.normal(size=3)
        beta *= rng.uniform(0, 0.95) / np.linalg.norm(beta)
        a, xp, t_obs = rng.uniform(-5, 5, 3), rng.uniform(-2, 2, 3), rng.uniform(-10, 10)
        m = rc.Inertial(beta, a)
        d = m.position(xp, 0.0)
        x0 = m.gamma * (t_obs + beta @ d)
        r = -beta * x0 + beta * (beta @ d) * m.gamma / (1 + m.gamma) - d
        r_hat, _ = rest_frame_photon(m, rc.emission_event(m, xp, t_obs))
        np.testing.assert_allclose(r / np.linalg.norm(r), r_hat, atol=1e-12)


@given(unit, unit, speed)
def test_aberration_cos_is_einsteins_formula_for_aberrate(n_prime, direction, s):
    beta = s * direction
    cos_s = -direction @ n_prime  # rest frame: beta vs observer -> source
    cos_r = -direction @ rc.aberrate(n_prime, beta)  # lab: the same angle
    g = 1.0 / np.sqrt((1 - s) * (1 + s))
    assert float(rc.aberration_cos(cos_s, s)) == pytest.approx(cos_r, abs=1e-15 * 4 * g**2 + 1e-15)


def test_aberration_cos_printed_form_and_doppler9():
    c = np.linspace(-1, 1, 201)
    for b in (0.0, 0.3, 0.9, -0.6):
        np.testing.assert_allclose(rc.aberration_cos(c, b), (b - c) / (b * c - 1), atol=1e-14)
    # eq. (doppler9) geometry: x' = 0, a = (a, 0, 0), x_obs = a, beta at theta_r to +x
    for theta_r in np.linspace(0.1, 3.0, 9):
        b, A = 0.7, 3.0
        m = rc.Inertial([b * np.cos(theta_r), 0, b * np.sin(theta_r)], [A, 0, 0])
        ev = rc.emission_event(m, [0, 0, 0], A)
        np.testing.assert_allclose(ev.x_em, [A, 0, 0], atol=1e-14)  # emitted at t = 0
        D = float(rc.doppler_factor(m, [0, 0, 0], A))
        assert D == pytest.approx(np.sqrt(1 - b * b) / (1 + b * np.cos(theta_r)), rel=1e-14)
        r_hat, _ = rest_frame_photon(m, ev)
        cos_s = -(m.beta / b) @ r_hat
        assert float(rc.aberration_cos(cos_s, b)) == pytest.approx(np.cos(theta_r), abs=1e-14)


def test_aberration_errors():
    with pytest.raises(rc.RelativityError, match="beta"):
        rc.aberrate([1, 0, 0], [1.0, 0, 0])
    with pytest.raises(ValueError, match="direction"):
        rc.aberrate([0, 0, 0], [0.5, 0, 0])
    with pytest.raises(ValueError, match="cos_theta_s"):
        rc.aberration_cos(1.5, 0.5)
    with pytest.raises(rc.RelativityError, match="beta"):
        rc.aberration_cos(0.5, -1.0)


# ----------------------------------------------------------------------------- intensity
def planck(nu, T):
    return nu**3 / np.expm1(nu / T)


@pytest.mark.parametrize("D", [0.3, 1.0, 2.5])
def test_searchlight_turns_a_blackbody_into_a_hotter_one(D):
    # I_nu(nu) = D^3 I'_nu(nu/D); a Planck spectrum at T is then a Planck spectrum at D T
    nu = np.linspace(0.05, 20, 400)
    T = 1.3
    np.testing.assert_allclose(rc.searchlight(D) * planck(nu / D, T), planck(nu, D * T), rtol=1e-12)


@pytest.mark.parametrize("D", [0.4, 1.7])
def test_searchlight_bolometric_is_the_integral_of_the_specific(D):
    def rest(nu):
        return np.exp(-0.5 * ((nu - 3.0) / 0.7) ** 2)

    observed = quad(lambda nu: float(rc.searchlight(D)) * rest(nu / D), 0, 60, limit=200)[0]
    emitted = quad(rest, 0, 60, limit=200)[0]
    bolometric = float(rc.searchlight(D, kind="bolometric"))
    assert observed / emitted == pytest.approx(bolometric, rel=1e-10)
    assert float(rc.searchlight(D, kind="bolometric")) == pytest.approx(D**4, rel=1e-14)


def test_searchlight_spectral_index_at_fixed_frequency():
    alpha, D, nu = 0.7, 1.9, np.linspace(0.5, 9, 30)
    observed = rc.searchlight(D) * (nu / D) ** -alpha  # D^3 I'(nu/D), I' = nu^-alpha
    np.testing.assert_allclose(observed / nu**-alpha, rc.searchlight(D, spectral_index=alpha))


def test_searchlight_errors():
    with pytest.raises(rc.RelativityError, match="D"):
        rc.searchlight(-1.0)
    with pytest.raises(ValueError, match="kind"):
        rc.searchlight(1.0, kind="flux")
    with pytest.raises(ValueError, match="spectral_index"):
        rc.searchlight(1.0, kind="bolometric", spectral_index=1.0)
    assert np.isnan(rc.searchlight(np.nan))


# ----------------------------------------------------------------------------- apparent speed
@given(unit, speed, vec10, vec10, st.floats(-50, 50))
def test_transverse_speed_is_the_engines_perpendicular_apparent_velocity(d, s, a, xp, t_obs):
    m = rc.Inertial(s * d, a)
    x = rc.apparent_position(m, xp, t_obs)
    r = np.linalg.norm(x)
    assume(r > 1e-6)
    n = -x / r  # line of sight, from the point to the observer
    v_app = rc.apparent_velocity(m, xp, t_obs)
    perp = np.linalg.norm(v_app - (v_app @ n) * n)
    theta = rc.angular_separation(m.beta, n) if s > 0 else 0.0
    expected = float(rc.apparent_transverse_speed(s, theta))
    assert perp == pytest.approx(expected, rel=1e-9, abs=1e-12 * m.gamma**2)


def test_transverse_speed_of_a_distant_source_is_distance_times_angular_rate():
    b, theta, L = 0.95, 0.4, 1e6
    # moving at angle theta to the line of sight towards the observer, distance ~ L
    beta = -b * np.array([np.cos(theta), np.sin(theta), 0.0])
    m = rc.Inertial(beta, [L, 0, 0])
    t0, dt = L, 1.0  # light seen at t_obs = L left (L, 0, 0) at t = 0
    d1, d2 = rc.sky_direction(rc.apparent_position(m, [0, 0, 0], [t0 - dt, t0 + dt]))
    rate = float(rc.angular_separation(d1, d2)) / (2 * dt)
    dist = np.linalg.norm(rc.apparent_position(m, [0, 0, 0], t0))
    assert rate * dist == pytest.approx(float(rc.apparent_transverse_speed(b, theta)), rel=1e-5)


@pytest.mark.parametrize("b", [0.1, 0.5, 0.7071, 0.9, 0.99])
def test_max_transverse_speed_by_brute_force(b):
    res = minimize_scalar(
        lambda th: -float(rc.apparent_transverse_speed(b, th)), bounds=(0, np.pi),
        method="bounded", options={"xatol": 1e-12},
    )
    speed, angle = rc.max_apparent_transverse_speed(b, return_angle=True)
    assert -res.fun == pytest.approx(float(speed), rel=1e-12)
    assert res.x == pytest.approx(float(angle), abs=1e-5)
    assert float(speed) == pytest.approx(b / np.sqrt(1 - b * b), rel=1e-14)
    assert (float(speed) > 1) == (b > 1 / np.sqrt(2))


def test_transverse_speed_errors():
    with pytest.raises(rc.RelativityError, match="beta"):
        rc.apparent_transverse_speed(1.0, 0.3)
    with pytest.raises(rc.RelativityError, match="beta"):
        rc.max_apparent_transverse_speed(-0.1)
    with pytest.raises(ValueError, match="theta"):
        rc.apparent_transverse_speed(0.5, np.nan)


# ----------------------------------------------------------------------------- directions
def test_sky_direction_and_angles():
    rng = np.random.default_rng(7)
    p = rng.normal(size=(300, 3)) * rng.uniform(0.1, 100, (300, 1))
    d = rc.sky_direction(p)
    np.testing.assert_allclose(np.linalg.norm(d, axis=1), 1.0, rtol=1e-15)
    pol, az = rc.sky_angles(p)
    rebuilt = np.stack(
        [np.sin(pol) * np.cos(az), np.sin(pol) * np.sin(az), np.cos(pol)], axis=1
    )
    np.testing.assert_allclose(rebuilt, d, atol=1e-15)
    assert np.all((pol >= 0) & (pol <= np.pi)) and np.all((az > -np.pi) & (az <= np.pi))
    nan_row = rc.sky_direction([[np.nan] * 3, [1.0, 0, 0]])
    assert np.isnan(nan_row[0]).all() and np.array_equal(nan_row[1], [1, 0, 0])
    with pytest.raises(ValueError, match="origin"):
        rc.sky_direction([0.0, 0.0, 0.0])
    with pytest.raises(rc.RelativityError, match="points"):
        rc.sky_angles([np.inf, 0, 0])


def test_angular_separation_small_and_large_angles():
    for psi in (1e-12, 1e-6, 0.5, np.pi - 1e-9):
        b = [np.cos(psi), np.sin(psi), 0.0]
        assert float(rc.angular_separation([2.0, 0, 0], b)) == pytest.approx(psi, rel=1e-14)


def test_pinhole_camera_geometry():
    cam = rc.PinholeCamera([0, 2.0, 0], up=[0, 0, 5.0], fov_deg=70)
    basis = np.stack([cam.right, cam.up, cam.forward])
    np.testing.assert_allclose(basis @ basis.T, np.eye(3), atol=1e-15)
    # right = forward x up: looking along +y with z up, +x is on the right
    np.testing.assert_allclose(cam.right, [1, 0, 0], atol=1e-15)
    np.testing.assert_allclose(np.cross(cam.forward, cam.up), cam.right, atol=1e-15)
    # a point at angle alpha to the right of the axis: u = tan(alpha)/tan(fov/2)
    for alpha in (0.0, 0.3, np.radians(35)):
        u, v = cam.project([np.sin(alpha), np.cos(alpha), 0.0])
        assert float(u) == pytest.approx(np.tan(alpha) / np.tan(np.radians(35)), abs=1e-15)
        assert float(v) == 0.0
    u, v = cam.project([[0, -1.0, 0], [1.0, 0, 0]])  # behind; exactly sideways
    assert np.isnan(u).all() and np.isnan(v).all()
    with pytest.raises(ValueError, match="up"):
        rc.PinholeCamera([0, 0, 1], up=[0, 0, 2])
    with pytest.raises(ValueError, match="fov_deg"):
        rc.PinholeCamera([1, 0, 0], fov_deg=180)


def circle_points(axis, w, n=72):
    e1, e2 = np.linalg.svd(np.atleast_2d(axis))[2][1:]
    chi = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return (np.cos(w) * axis + np.sin(w) * (np.cos(chi)[:, None] * e1 + np.sin(chi)[:, None] * e2))


def test_pinhole_turns_an_off_axis_circle_into_an_ellipse_angular_keeps_it():
    axis = np.array([1.0, 0.7, 0.2])
    axis /= np.linalg.norm(axis)
    w = 0.25
    pts = circle_points(axis, w)
    cam = rc.PinholeCamera([1, 0, 0], fov_deg=100)
    u, v = cam.project(pts)
    # the image is a conic (exactly), an ellipse, and not a circle
    A = np.stack([u * u, u * v, v * v, u, v, np.ones_like(u)], axis=1)
    sv, vt = np.linalg.svd(A)[1:]
    a, b, c = vt[-1][:3]
    assert sv[-1] < 1e-12 * sv[0]
    assert b * b - 4 * a * c < 0
    r = np.hypot(u - u.mean(), v - v.mean())
    assert r.max() / r.min() > 1.05
    # aimed at the axis, both projections are circles: radius tan(w) f and w
    cam = rc.PinholeCamera(axis, fov_deg=100)
    u, v = cam.project(pts)
    np.testing.assert_allclose(np.hypot(u, v), np.tan(w) * cam.focal_length, rtol=1e-13)
    x, y = rc.angular_projection(pts, axis)
    np.testing.assert_allclose(np.hypot(x, y), w, rtol=1e-13)


def test_angular_projection_radius_is_the_angle_and_azimuth_matches_pinhole():
    rng = np.random.default_rng(11)
    p = rng.normal(size=(400, 3))
    axis, up = np.array([0.3, -1.0, 0.4]), np.array([0.0, 0.0, 1.0])
    x, y = rc.angular_projection(p, axis, up)
    np.testing.assert_allclose(np.hypot(x, y), rc.angular_separation(p, axis), atol=1e-14)
    u, v = rc.PinholeCamera(axis, up).project(p)
    front = np.isfinite(u)
    np.testing.assert_allclose(np.arctan2(y, x)[front], np.arctan2(v, u)[front], atol=1e-12)
    x, y = rc.angular_projection([[-0.3, 1.0, -0.4]], axis, up)  # straight behind
    assert float(np.hypot(x, y)[0]) == pytest.approx(np.pi)
