"""Doppler views say what they show: colour bars in nm or D, and a false-colour mode.

The expected colours and ranges are computed here from the rendered image's per-pixel
Doppler factor (``img.image.doppler``) and the received-wavelength formula
lambda_r = lambda_s / D, not from the plotting code.
"""

import numpy as np
import pytest
from matplotlib import colormaps
from matplotlib.colors import LogNorm

import relcourse as rc
import relcourse.plotting as rcp
from relcourse import shapes

SPHERE = shapes.sphere(radius=1.0, n_theta=16, n_phi=24)
# approaching fast, seen almost head-on: D ~ 3, 580 nm arrives at ~190-230 nm (ultraviolet)
HEAD_ON = rc.Inertial([0.8, 0.0, 0.0], a=[-8.0, 1.5, 0.0])


def _image(**kw):
    kw.setdefault("size", (48, 48))
    return rcp.camera_image(SPHERE, HEAD_ON, 0.0, doppler=True, **kw)


def test_false_colour_maps_D_on_a_log_scale_centred_on_one():
    img = _image()
    f = rcp.camera_view(SPHERE, HEAD_ON, 0.0, doppler=True, size=(48, 48), colour="false")
    ax = f.axes[0]
    cax = ax.child_axes[0]
    shown = np.asarray(ax.images[0].get_array(), dtype=float)
    hit = img.image.hit
    d = img.image.doppler[hit]
    assert d.min() > 1.5                                      # blue-shifted everywhere
    # the colour bar: log scale symmetric about D = 1 that covers every pixel's D
    assert cax.get_yscale() == "log"
    vmin, vmax = cax.get_ylim()
    assert vmin * vmax == pytest.approx(1.0)
    assert vmin <= d.min() and vmax >= d.max()
    assert cax.get_ylabel().startswith("Doppler factor D")
    # each hit pixel shows the diverging map at log D (independently evaluated here)
    ref = colormaps["RdBu"](LogNorm(vmin, vmax)(d))[:, :3]
    np.testing.assert_allclose(shown[hit], ref, atol=1e-12)
    assert np.all(shown[hit][:, 2] > shown[hit][:, 0])        # blue, not red
    # the sky stays the camera's background
    np.testing.assert_array_equal(shown[~hit], img.rgb[~hit])


def test_physical_doppler_view_has_a_wavelength_bar_and_outlines_a_dark_body():
    img = _image()
    hit = img.image.hit
    lam = 580.0 / img.image.doppler[hit]
    assert lam.max() < 380.0                                  # all ultraviolet: a black disc
    assert np.all(img.rgb[hit] == 0.0)
    f = rcp.camera_view(SPHERE, HEAD_ON, 0.0, doppler=True, size=(48, 48))
    ax = f.axes[0]
    cax = ax.child_axes[0]
    label = cax.get_ylabel()
    assert "wavelength (nm)" in label and "380-780 nm" in label
    # the bar's title gives the image's wavelength range, lambda_s / D
    lo, hi = (float(v) for v in cax.get_title().split("\n")[1].split()[0].split("-"))
    assert lo == pytest.approx(lam.min(), rel=5e-3) and hi == pytest.approx(lam.max(), rel=5e-3)
    # and the body's outline is drawn, so the dark disc is not mistaken for the sky
    assert any(type(c).__name__ in ("QuadContourSet", "ContourSet") for c in ax.collections)


def test_visible_doppler_view_draws_no_outline_and_geometry_has_no_bar():
    slow = rc.Inertial([0.1, 0.0, 0.0], a=[0.0, 6.0, 0.0])
    f = rcp.camera_view(SPHERE, slow, 0.0, doppler=True, size=(32, 32))
    assert len(f.axes[0].child_axes) == 1
    assert not any(type(c).__name__.endswith("ContourSet") for c in f.axes[0].collections)
    g = rcp.camera_view(SPHERE, slow, 0.0, size=(32, 32))
    assert g.axes[0].child_axes == []                          # nothing to explain
    h = rcp.camera_view(SPHERE, slow, 0.0, doppler=True, size=(32, 32), colorbar=False)
    assert h.axes[0].child_axes == []


def test_plotly_camera_view_carries_the_colour_bar():
    f = rcp.camera_view(SPHERE, HEAD_ON, 0.0, doppler=True, size=(32, 32), colour="false",
                        backend="plotly")
    bar = next(t for t in f.data if t.name == "Doppler factor scale")
    assert bar.marker.showscale and bar.marker.cmin == pytest.approx(-bar.marker.cmax)
    ticks = 10 ** np.asarray(bar.marker.colorbar.tickvals)
    assert 1.0 in np.round(ticks, 9)
    p = rcp.camera_view(SPHERE, HEAD_ON, 0.0, doppler=True, size=(32, 32), backend="plotly")
    assert "nm" in next(t for t in p.data if t.name == "wavelength scale").marker.colorbar \
        .title.text


def test_colour_option_is_checked():
    with pytest.raises(ValueError, match="colour"):
        rcp.camera_view(SPHERE, HEAD_ON, 0.0, size=(16, 16), colour="rainbow")


def test_doppler_map_false_colour_and_the_dark_note():
    from relcourse.plotting._colour import parse_rgb

    s = shapes.sphere(n_theta=8, n_phi=16)
    m = rc.Inertial([0.6, 0.0, 0.0])
    fig = rcp.doppler_map(s, m, -1.0, colour="false")
    body = next(t for t in fig.data if t.name == "seen (false colour: D)")
    am = rc.apparent(s, m, -1.0)
    d = am.doppler[am.visible]
    bar = next(t for t in fig.data if t.name == "Doppler factor scale")
    lo, hi = 10 ** bar.marker.cmin, 10 ** bar.marker.cmax
    assert lo * hi == pytest.approx(1.0) and lo <= d.min() and hi >= d.max()
    ref = colormaps["RdBu"](LogNorm(lo, hi)(d))[:, :3]
    np.testing.assert_allclose(parse_rgb(body.vertexcolor), ref, atol=1 / 255)
    # physical colour: 580 nm / D leaves the visible band on part of the body: said so
    phys = rcp.doppler_map(s, m, -1.0)
    lam = 580.0 / d
    assert lam.min() < 380 or lam.max() > 780
    assert any(t.name.startswith("black: light outside the visible band") for t in phys.data)
    wl = next(t for t in phys.data if t.name == "wavelength scale")
    assert f"{lam.min():.0f}" in wl.marker.colorbar.title.text
    slow = rcp.doppler_map(s, rc.Inertial([0.05, 0, 0]), -1.0)
    assert not any(t.name.startswith("black:") for t in slow.data)
    with pytest.raises(ValueError, match="colour"):
        rcp.doppler_map(s, m, 0.0, colour="neon")
