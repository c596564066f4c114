"""Colour plumbing for plotly: sRGB arrays to strings, a wavelength colour scale.

The colours themselves come from :func:`relcourse.optics.wavelength_to_srgb`.
"""

__all__ = [
    "doppler_false_rgb",
    "doppler_plotly_colorscale",
    "doppler_ticks",
    "parse_rgb",
    "rgb_strings",
    "wavelength_cmap",
    "wavelength_colorscale",
]

import numpy as np

_HEX = np.array([f"{i:02x}" for i in range(256)])


def rgb_strings(rgb):
    """``"#rrggbb"`` strings from sRGB components in [0, 1], shape (N, 3).

    Examples
    --------
    >>> from relcourse.plotting._colour import rgb_strings
    >>> rgb_strings([[1.0, 0.5, 0.0]]).tolist()
    ['#ff8000']
    """
    c = np.clip(np.nan_to_num(np.asarray(rgb, dtype=float), nan=0.0), 0.0, 1.0)
    q = np.rint(c * 255).astype(int).reshape(-1, 3)
    out = np.char.add(np.char.add(np.char.add("#", _HEX[q[:, 0]]), _HEX[q[:, 1]]), _HEX[q[:, 2]])
    return out.astype(object)


def parse_rgb(strings):
    """Inverse of :func:`rgb_strings`: (N, 3) components in [0, 1]."""
    s = [str(x).lstrip("#") for x in np.ravel(strings)]
    return np.array([[int(x[k:k + 2], 16) / 255 for k in (0, 2, 4)] for x in s])


def wavelength_colorscale(lo, hi, step=5.0):
    """A plotly colour scale over ``[lo, hi]`` nm whose colours are the spectral sRGB."""
    from ..optics import wavelength_to_srgb

    nm = np.arange(lo, hi + 0.5 * step, step)
    cols = rgb_strings(wavelength_to_srgb(nm))
    pos = (nm - nm[0]) / (nm[-1] - nm[0])
    return [[float(p), str(c)] for p, c in zip(pos, cols, strict=True)]


def doppler_ticks(lo, hi):
    """Readable Doppler-factor ticks between ``lo`` and ``hi`` (a log scale around D = 1).

    Examples
    --------
    >>> from relcourse.plotting._colour import doppler_ticks
    >>> doppler_ticks(0.25, 4.0)
    [0.25, 0.5, 1.0, 2.0, 4.0]
    >>> doppler_ticks(0.8, 1.25)
    [0.8, 0.9, 1.0, 1.1, 1.25]
    """
    lo, hi = float(lo), float(hi)
    cands = sorted({m * 10.0**e for e in range(-3, 4)
                    for m in (1.0, 1.1, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0)}
                   | {1 / (m * 10.0**e) for e in range(-3, 4)
                      for m in (1.1, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0)})
    inside = [c for c in cands if lo * (1 - 1e-9) <= c <= hi * (1 + 1e-9)]
    # at most ~7 ticks, evenly spread in log D, always with D = 1 and both ends
    if len(inside) > 7:
        logs = np.log(inside)
        want = np.linspace(np.log(lo), np.log(hi), 5)
        pick = {int(np.argmin(np.abs(logs - w))) for w in want}
        inside = [inside[k] for k in sorted(pick)]
        if 1.0 not in inside and lo <= 1.0 <= hi:
            inside = sorted([*inside, 1.0])
    return [float(f"{c:.3g}") for c in inside]


def doppler_false_rgb(doppler, limits=None, cmap=None):
    """False colours (sRGB in [0, 1], shape (..., 3)) of Doppler factors on a log scale.

    ``limits`` ``(lo, hi)`` default to :func:`relcourse.plotting._style.doppler_norm_limits`
    (symmetric about D = 1); NaN stays NaN. Returns ``(rgb, (lo, hi))``.

    Examples
    --------
    >>> import numpy as np
    >>> from relcourse.plotting._colour import doppler_false_rgb
    >>> rgb, lim = doppler_false_rgb([0.5, 1.0, 2.0, np.nan])
    >>> lim, bool(rgb[0, 0] > rgb[0, 2]), bool(rgb[2, 2] > rgb[2, 0]), bool(np.isnan(rgb[3, 0]))
    ((0.5, 2.0), True, True, True)
    """
    from matplotlib import colormaps
    from matplotlib.colors import LogNorm

    from ._style import DOPPLER_CMAP, doppler_norm_limits

    d = np.asarray(doppler, dtype=float)
    lo, hi = limits if limits is not None else doppler_norm_limits(d)
    cm = colormaps[cmap or DOPPLER_CMAP]
    ok = np.isfinite(d) & (d > 0)
    out = np.full((*d.shape, 3), np.nan)
    norm = LogNorm(vmin=lo, vmax=hi, clip=True)
    out[ok] = cm(norm(d[ok]))[..., :3]
    return out, (float(lo), float(hi))


def doppler_plotly_colorscale(n=11, cmap=None):
    """The false-colour Doppler map as a plotly colour scale over ``[0, 1]`` (of log D)."""
    from matplotlib import colormaps

    from ._style import DOPPLER_CMAP

    cm = colormaps[cmap or DOPPLER_CMAP]
    pos = np.linspace(0.0, 1.0, n)
    cols = rgb_strings(cm(pos)[:, :3])
    return [[float(p), str(c)] for p, c in zip(pos, cols, strict=True)]


def wavelength_cmap(lo, hi, n=256):
    """A matplotlib colour map of the spectral display colours over ``[lo, hi]`` nm (black
    outside the visible band)."""
    from matplotlib.colors import ListedColormap

    from ..optics import wavelength_to_srgb

    nm = np.linspace(lo, hi, n)
    return ListedColormap(np.clip(wavelength_to_srgb(nm), 0.0, 1.0), name="received_wavelength")
