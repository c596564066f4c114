"""relcourse.render colour: checked against colour-science and the closed forms.

colour-science switches numpy's print options when imported: it is imported here with
them restored (as in tests/test_optics.py).
"""

import numpy as np
import pytest

import relcourse as rc
from relcourse import render as rr
from relcourse import shapes
from relcourse.render import spectra

with np.printoptions():
    import colour
    from colour.recovery import MSDS_BASIS_FUNCTIONS_sRGB_MALLETT2019 as BASIS

CMFS = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"]
SHAPE = colour.SpectralShape(360, 830, 1)


def quiet(fn, *args, **kw):
    """Call colour-science without its runtime warnings (shape alignment notes)."""
    with colour.utilities.suppress_warnings(colour_runtime_warnings=True):
        return fn(*args, **kw)
D65_XY = colour.CCS_ILLUMINANTS["CIE 1931 2 Degree Standard Observer"]["D65"]
M_INV = np.linalg.inv(rc.optics.XYZ_TO_LINEAR_SRGB)


def pixel_xy(img, mask):
    """Chromaticity of rendered pixels, from their linear sRGB (no gamut mapping active)."""
    xyz = img.linear[mask] @ M_INV.T
    return xyz[:, :2] / xyz.sum(axis=1, keepdims=True)


def moving_sphere(emission, beta=0.6, t_obs=2.0, size=40, texture=None):
    m = rc.Inertial([beta, 0, 0], a=[0, 4, 0])
    body = rr.Body(shapes.sphere(1.0, n_theta=16, n_phi=32), m, emission=emission,
                   texture=texture or rr.solid((1, 1, 1)))
    cam = rr.AngularCamera(rc.apparent_position(m, [0, 0, 0], t_obs), fov_deg=45)
    return body, cam, t_obs, size


def test_shipped_tables_are_colour_sciences():
    wl, basis, d65 = spectra._basis_table()
    np.testing.assert_array_equal(wl, BASIS.wavelengths)
    np.testing.assert_array_equal(basis, BASIS.values)
    np.testing.assert_array_equal(d65, colour.SDS_ILLUMINANTS["D65"][wl])


@pytest.mark.parametrize("rgb", [(1, 1, 1), (0.8, 0.2, 0.1), (0.1, 0.5, 0.9), (0.3, 0.3, 0.3)])
def test_reflectance_at_rest_is_colour_sciences_d65_integral(rgb):
    sd = colour.recovery.RGB_to_sd_Mallett2019(np.asarray(rgb, dtype=float))
    ref = quiet(colour.sd_to_XYZ, sd, CMFS, colour.SDS_ILLUMINANTS["D65"]) / 100.0
    mine = rr.Reflectance().xyz([rgb], [1.0], doppler=False, searchlight=False)[0]
    np.testing.assert_allclose(mine, ref, rtol=5e-3, atol=1e-3)
    # and the Mallett basis gives the texture colour back (linear sRGB)
    np.testing.assert_allclose(rc.optics.xyz_to_linear_srgb(mine), rgb, atol=0.01)


def test_blackbody_pixels_have_the_chromaticity_of_T_times_D():
    T = 5000.0
    body, cam, t, n = moving_sphere(rr.Blackbody(T), beta=0.6, t_obs=-1.0)
    img = rr.render(body, cam, t, size=(n, n), effects="all", exposure=1e-3)
    h = img.hit
    D = img.doppler[h]
    assert D.min() < 1.3 and D.max() > 1.5                      # a range of temperatures
    xy = pixel_xy(img, h)
    for k in np.linspace(0, h.sum() - 1, 25).astype(int):
        sd = colour.sd_blackbody(T * D[k], SHAPE)
        ref = colour.XYZ_to_xy(quiet(colour.sd_to_XYZ, sd, CMFS, method="Integration"))
        np.testing.assert_allclose(xy[k], ref, rtol=0.01)
    # the searchlight: the received luminance of a blackbody is that of T*D exactly, i.e.
    # Y(T D)/Y(T) times the rest value: compare two pixels through colour-science
    Y = img.xyz[h][:, 1]
    i, j = np.argmin(D), np.argmax(D)
    ys = [quiet(colour.sd_to_XYZ, colour.sd_blackbody(T * D[q], SHAPE), CMFS,
                method="Integration", k=1)[1] for q in (i, j)]
    assert Y[j] / Y[i] == pytest.approx(ys[1] / ys[0], rel=0.01)


def test_monochromatic_580_nm_pixels_have_the_hue_of_580_over_D():
    body, cam, t, n = moving_sphere(rr.Monochromatic(580.0), beta=0.3)
    img = rr.render(body, cam, t, size=(n, n), effects="doppler", exposure=0.2)
    h = img.hit
    D = img.doppler[h]
    lam = 580.0 / D
    ok = (lam > 420) & (lam < 680)
    assert ok.sum() > 100 and np.ptp(lam[ok]) > 60
    xyz = img.linear[h][ok] @ M_INV.T
    xy = xyz[:, :2] / xyz.sum(axis=1, keepdims=True)
    for k in np.linspace(0, ok.sum() - 1, 20).astype(int):
        wl = quiet(colour.dominant_wavelength, xy[k], D65_XY)[0]
        assert wl == pytest.approx(lam[ok][k], abs=1.0)


def test_geometry_leaves_rest_colours_and_doppler_changes_them():
    tex = rr.latlong(5, 10)
    body, cam, t, n = moving_sphere(rr.Reflectance(), beta=0.9, texture=tex)
    geo = rr.render(body, cam, t, size=(n, n), effects="geometry")
    h = geo.hit
    want = tex(geo.xp[h], geo.normal[h], geo.face[h])
    np.testing.assert_allclose(geo.linear[h], want, atol=0.012)
    assert np.all(geo.intensity[h] == 1.0)
    dop = rr.render(body, cam, t, size=(n, n), effects="doppler")
    assert np.max(np.abs(dop.linear[h] - geo.linear[h])) > 0.2
    # searchlight alone is D^4 times the rest colour; "all" reports D^4 as intensity
    sl = rr.render(body, cam, t, size=(n, n), effects=("geometry", "searchlight"))
    np.testing.assert_allclose(sl.xyz[h], geo.xyz[h] * sl.doppler[h][:, None] ** 4,
                               rtol=1e-12)
    al = rr.render(body, cam, t, size=(n, n), effects="all")
    np.testing.assert_allclose(al.intensity[h], al.doppler[h] ** 4, rtol=1e-12)
    np.testing.assert_allclose(al.xyz[h], dop.xyz[h] * al.doppler[h][:, None] ** 4,
                               rtol=1e-12)


def test_received_reflectance_spectrum_is_D5_L_of_lambda_D():
    # direct quadrature of D^5 L'(lambda D) against colour-science's CMFs, at D = 1.7
    D = 1.7
    rgb = np.array([0.7, 0.4, 0.2])
    wl = np.arange(380.0, 781.0)
    lam_rest = wl * D
    L = (spectra._basis(lam_rest) @ rgb) * spectra._d65(lam_rest)
    norm = np.sum(CMFS[wl][:, 1] * spectra._d65(wl))
    ref = D**5 * (CMFS[wl] * L[:, None]).sum(axis=0) / norm
    mine = rr.Reflectance().xyz([rgb], [D])[0]
    np.testing.assert_allclose(mine, ref, rtol=2e-4)


def test_exposure_is_one_per_scene_and_the_display_rule_keeps_hue_and_luminance():
    body, cam, t, _ = moving_sphere(rr.Reflectance(), beta=0.9)
    frames = [rr.render(body, cam, tt, size=(8, 8)) for tt in (t, t + 3.0)]
    assert frames[0].exposure == frames[1].exposure == pytest.approx(1.0, abs=2e-3)
    assert rr.spectra.exposure_for([rr.Monochromatic(580.0)]) < 1.0    # yellow just fits
    rng = np.random.default_rng(3)
    lin = rng.normal(0.5, 0.8, size=(2000, 3))
    out = spectra._fit_to_display(lin)
    assert out.min() >= 0 and out.max() <= 1
    Y = lin @ [0.2126, 0.7152, 0.0722]
    Yo = out @ [0.2126, 0.7152, 0.0722]
    ok = (Y > 0) & (Y < 1)
    np.testing.assert_allclose(Yo[ok], Y[ok], atol=1e-12)             # luminance kept
    # the new colour lies on the segment from the grey of equal luminance to the old one
    g = Y[ok, None] * np.ones(3)
    cr = np.cross(out[ok] - g, lin[ok] - g)
    assert np.max(np.abs(cr)) < 1e-9
    assert np.all(out[Y >= 1] == 1) and np.all(out[Y <= 0] == 0)
    inside = np.all((lin >= 0) & (lin <= 1), axis=1)
    np.testing.assert_array_equal(out[inside], lin[inside])          # nothing else moves


def test_emission_input_checks():
    with pytest.raises(rc.RelativityError, match="T"):
        rr.Blackbody(-5)
    with pytest.raises(ValueError, match="wavelength_nm"):
        rr.Monochromatic(100.0)
    with pytest.raises(TypeError, match="emission"):
        rr.Body(shapes.cube(1.0), rc.Inertial([0, 0, 0]), emission="glow")
    with pytest.raises(ValueError, match="light"):
        rr.Reflectance(light=(0, 0, 0))
