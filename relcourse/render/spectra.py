r"""Spectra: what colour and brightness a pixel records from a moving surface.

A surface element emits, in its rest frame, the spectral radiance :math:`L'_\lambda(\lambda')`.
The camera receives light of Doppler factor :math:`D = \nu_{received}/\nu_{emitted}`; since
:math:`L_\nu/\nu^3` is Lorentz invariant (Rybicki & Lightman 1979, sec. 4.9), the received
spectral radiance per unit wavelength is

.. math:: L_\lambda(\lambda) = D^5\, L'_\lambda(\lambda D) .

Integrating over wavelength, the bolometric radiance (what a pixel of a bolometer records)
is :math:`L = D^4 L'`: the *searchlight* factor :math:`D^4`. The renderer shows the CIE 1931
tristimulus values of the received spectrum,

.. math:: (X, Y, Z) = \int (\bar x, \bar y, \bar z)(\lambda)\; D^{k}\,L'_\lambda(\lambda D)
          \,d\lambda ,

with, by ``effects``: "geometry": D = 1 (the rest-frame colours); "doppler": k = 1 (the
spectrum shifted with its bolometric radiance kept: the colour changes, and light shifted
out of the visible band grows dark); with "searchlight" (in "all"): k = 5, the full
received radiance (its bolometric value is :math:`D^4` times the rest value, which
``img.intensity`` reports). "searchlight" alone multiplies the rest-frame colour by
:math:`D^4`.

Emissions (the rest-frame spectra):

- :class:`Reflectance`: the texture's linear sRGB colour (r, g, b) turned into a
  reflectance spectrum :math:`\rho = r B_r + g B_g + b B_b` with the spectral primary
  basis of Mallett & Yuksel (2019; linear in RGB, so a white texture is a perfect white
  reflector), lit by CIE D65. Outside the tabulated 380-780 nm the basis is continued
  by its end values and D65 by the Planck spectrum of 6504 K matched at the ends (the
  received visible band comes from rest wavelengths :math:`\lambda D`, far outside
  380-780 nm at large or small D).
- :class:`Blackbody`: Planck's law at temperature T, its brightness modulated by the
  texture's luminance. Since :math:`D^5 B_\lambda(\lambda D; T) = B_\lambda(\lambda; TD)`,
  the body is seen as a blackbody at :math:`TD`.
- :class:`Monochromatic`: a line at :math:`\lambda_0`, seen at :math:`\lambda_0/D`
  (:math:`X, Y, Z \propto D^{k-1}(\bar x, \bar y, \bar z)(\lambda_0/D)`).

Every rest-frame spectrum is normalised so that a white-textured surface has luminance
Y = 1 at rest. Colour costs O(pixels): the integrals are tabulated once per emission as
functions of :math:`\ln D` (4097 points, :math:`D\in[e^{-7}, e^{7}]`, linear interpolation,
relative error below 1e-4) for each basis spectrum, so a pixel costs one table lookup and a
3 x 3 product.

**Display.** Linear sRGB is :math:`M(X, Y, Z)^T` times the exposure (IEC 61966-2-1 matrix,
:func:`relcourse.optics.xyz_to_linear_srgb`). A colour outside the displayable cube
:math:`[0, 1]^3` is moved along the straight line towards the grey of the same luminance
(the D65 white, which keeps its hue: the dominant wavelength), just far enough to fit:
a negative channel (out of gamut, e.g. every spectral colour) is lifted to 0, a channel
above 1 (over-exposed) is brought down to 1; a colour brighter than white (Y > 1) becomes
white. Then the sRGB transfer function. Nothing is clipped per channel.

``exposure=None`` uses one exposure for a whole scene, computed from the rest-frame
emission alone (never from the Doppler-shifted pixels), so a sequence of frames does not
flicker: the largest scale at which every body's rest-frame colour with a white texture
fits the display, i.e. a white reflector at rest is shown white.
"""

__all__ = [
    "Blackbody",
    "Emission",
    "Monochromatic",
    "Reflectance",
    "display_colour",
    "exposure_for",
    "planck",
]

import functools
import importlib.resources

import numpy as np

from ..errors import RelativityError
from ..optics import cie1931_cmfs, srgb_encode, xyz_to_linear_srgb

#: Table of ln D: the spectra are tabulated for D in [exp(U_MIN), exp(U_MAX)].
U_MIN, U_MAX, N_U = -7.0, 7.0, 4097
_DU = (U_MAX - U_MIN) / (N_U - 1)
_WL = np.arange(380.0, 781.0)          # observed wavelengths of the integration (nm)
_H, _C, _K = 6.62607015e-34, 299792458.0, 1.380649e-23   # SI 2019 exact constants
_LUMA = np.array([0.2126, 0.7152, 0.0722])   # Y of linear sRGB (D65)


def planck(nm, T):
    r"""Planck's spectral radiance :math:`B_\lambda(\lambda; T)` in W sr^-1 m^-2 nm^-1.

    .. math:: B_\lambda = \frac{2hc^2}{\lambda^5}\,\frac{1}{e^{hc/\lambda k T} - 1}

    Examples
    --------
    >>> from relcourse.render import spectra
    >>> float(spectra.planck(500.0, 5800.0))          # 2.69e13 W sr^-1 m^-3
    26882.19...
    """
    lam = np.asarray(nm, dtype=float) * 1e-9
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        x = _H * _C / (lam * _K * T)
        out = 2.0 * _H * _C**2 / lam**5 / np.expm1(x) * 1e-9
    return np.where(np.isfinite(out), out, 0.0)


@functools.cache
def _basis_table():
    """(wavelengths (81,), basis (81, 3), d65 (81,)) from the shipped CSV."""
    text = importlib.resources.files("relcourse.render").joinpath(
        "data", "mallett2019_d65.csv").read_text(encoding="utf-8")
    rows = [ln for ln in text.splitlines() if ln and not ln.startswith(("#", "wavelength"))]
    data = np.array([[float(x) for x in ln.split(",")] for ln in rows])
    return data[:, 0], data[:, 1:4], data[:, 4]


def _d65(nm):
    """D65 at any wavelength: the table in 380-780 nm, Planck(6504 K) matched outside."""
    wl, _, d65 = _basis_table()
    lam = np.asarray(nm, dtype=float)
    inside = np.interp(lam, wl, d65)
    lo = d65[0] * planck(lam, 6504.0) / planck(wl[0], 6504.0)
    hi = d65[-1] * planck(lam, 6504.0) / planck(wl[-1], 6504.0)
    return np.where(lam < wl[0], lo, np.where(lam > wl[-1], hi, inside))


def _basis(nm):
    """The three basis reflectances at any wavelength (end values continued), (..., 3)."""
    wl, b, _ = _basis_table()
    lam = np.asarray(nm, dtype=float)
    return np.stack([np.interp(lam, wl, b[:, k]) for k in range(3)], axis=-1)


def _cmf():
    return cie1931_cmfs(_WL)


def _tabulate(spectrum):
    """G[u, basis, xyz] = integral of cmf(lambda) * D * L'(lambda D) d lambda, D = e^u.

    ``spectrum(nm) -> (..., n_basis)`` is the rest-frame spectral radiance of each basis.
    """
    cmf = _cmf()
    u = np.linspace(U_MIN, U_MAX, N_U)
    out = []
    for chunk in np.array_split(u, 16):
        D = np.exp(chunk)
        L = spectrum(_WL[None, :] * D[:, None]) * D[:, None, None]   # (nu, nwl, nb)
        out.append(np.einsum("uwb,wx->ubx", L, cmf))
    table = np.concatenate(out)
    table.setflags(write=False)
    return table


def _lookup(table, D):
    """Linear interpolation of a table in ln D; D clamped to the table's range."""
    u = np.clip(np.log(D), U_MIN, U_MAX)
    pos = (u - U_MIN) / _DU
    i = np.minimum(pos.astype(np.intp), N_U - 2)
    f = (pos - i)[..., None, None]
    return table[i] * (1.0 - f) + table[i + 1] * f


@functools.cache
def _reflectance_table():
    norm = float(np.sum(_cmf()[:, 1] * _d65(_WL)))     # Y of the white reflector

    def spectrum(nm):
        return _basis(nm) * (_d65(nm) / norm)[..., None]

    return _tabulate(spectrum)


@functools.lru_cache(maxsize=32)
def _blackbody_table(T):
    norm = float(np.sum(_cmf()[:, 1] * planck(_WL, T)))

    def spectrum(nm):
        return (planck(nm, T) / norm)[..., None]

    return _tabulate(spectrum)


class Emission:
    """Base class of the rest-frame emissions (see the module docstring).

    Subclasses define ``_weights(rgb) -> (n, n_basis)`` and either a table (``_table``)
    or ``_xyz_shifted(weights, D)`` (the "doppler" XYZ).
    """

    def _weights(self, rgb):  # pragma: no cover - abstract
        raise NotImplementedError

    @property
    def _table(self):  # pragma: no cover - abstract
        raise NotImplementedError

    def _xyz_shifted(self, weights, D):
        """XYZ of D * L'(lambda D) for basis weights (n, n_basis) and D (n,)."""
        G = _lookup(self._table, D)                       # (n, nb, 3)
        return np.einsum("nb,nbx->nx", weights, G)

    def _xyz_rest(self, weights):
        return self._xyz_shifted(weights, np.ones(len(weights)))

    def xyz(self, rgb, D, doppler=True, searchlight=True):
        r"""CIE XYZ received from surface points of texture colour ``rgb`` at Doppler ``D``.

        Parameters
        ----------
        rgb : array_like, shape (n, 3)
            Linear sRGB texture colours in [0, 1].
        D : array_like, shape (n,)
            Doppler factors (> 0).
        doppler, searchlight : bool
            Apply the colour shift / the searchlight brightening (module docstring).

        Returns
        -------
        numpy.ndarray, shape (n, 3)
        """
        rgb = np.clip(np.asarray(rgb, dtype=float).reshape(-1, 3), 0.0, 1.0)
        D = np.asarray(D, dtype=float).reshape(-1)
        w = self._weights(rgb)
        out = self._xyz_shifted(w, D) if doppler else self._xyz_rest(w)
        if searchlight:
            out = out * (D * D * D * D)[:, None]
        return out

    def rest_white_xyz(self):
        """XYZ of a white-textured surface at rest (Y = 1 by the normalisation)."""
        return self.xyz(np.ones((1, 3)), np.ones(1), doppler=False, searchlight=False)[0]


class Reflectance(Emission):
    r"""A surface of the texture's colour lit by D65 in its rest frame.

    Parameters
    ----------
    light : array_like, shape (3,), optional
        Direction (rest frame) towards a distant D65 light: Lambertian shading
        :math:`a + (1 - a)\max(0, \hat{\mathbf n}\cdot\hat{\boldsymbol\ell})`, a = ``ambient``.
        None (default): uniform illumination (every surface element shows its colour).
    ambient : float, optional
        Share of uniform light with ``light`` set, in [0, 1].

    Notes
    -----
    The RGB-to-spectrum step is the spectral primary decomposition of Mallett & Yuksel,
    "Spectral Primary Decomposition for Rendering with sRGB Reflectance", EGSR 2019
    (colour-science's ``RGB_to_sd_Mallett2019`` basis).

    Examples
    --------
    >>> import numpy as np
    >>> from relcourse import render as rr
    >>> e = rr.Reflectance()
    >>> np.round(e.rest_white_xyz(), 3)                 # white at rest: the D65 white point
    array([0.95 , 1.   , 1.089])
    >>> D = [0.8, 1.0, 1.25]                   # luminance Y: colour shift only, then D^4 too
    >>> np.round(e.xyz([[1, 1, 1]] * 3, D, searchlight=False)[:, 1], 3)
    array([0.827, 1.   , 0.923])
    >>> np.round(e.xyz([[1, 1, 1]] * 3, D)[:, 1], 3)
    array([0.339, 1.   , 2.253])
    """

    def __init__(self, light=None, ambient=0.3):
        if light is not None:
            lv = np.asarray(light, dtype=float)
            if lv.shape != (3,) or not np.isfinite(lv).all() or not np.linalg.norm(lv) > 0:
                raise ValueError(f"light: must be a nonzero finite 3-vector or None; got {light!r}")
            light = lv / np.linalg.norm(lv)
        a = float(ambient)
        if not 0.0 <= a <= 1.0:
            raise ValueError(f"ambient: must be in [0, 1]; got {ambient!r}")
        self.light, self.ambient = light, a

    def __repr__(self):
        light = None if self.light is None else self.light.tolist()
        return f"Reflectance(light={light}, ambient={self.ambient})"

    def shading(self, normal):
        """Lambertian factor per surface point (1 without a light), shape (n,)."""
        normal = np.asarray(normal, dtype=float).reshape(-1, 3)
        if self.light is None:
            return np.ones(len(normal))
        c = np.maximum(np.einsum("ij,j->i", normal, self.light), 0.0)
        return self.ambient + (1.0 - self.ambient) * c

    def _weights(self, rgb):
        return rgb

    @property
    def _table(self):
        return _reflectance_table()


class Blackbody(Emission):
    r"""A glowing body at temperature ``T`` (kelvin); the texture's luminance scales it.

    .. math:: L'_\lambda = Y_{tex}\,B_\lambda(\lambda; T)/Y_B(T)

    (:math:`Y_B` the luminance of :math:`B_\lambda(T)`: the rest-frame luminance is that
    of the texture). Received: a blackbody at :math:`TD`.

    Examples
    --------
    >>> import numpy as np
    >>> from relcourse import render as rr
    >>> bb = rr.Blackbody(3000.0)
    >>> xyz = bb.xyz([[1, 1, 1]], [2.0])              # seen as a 6000 K blackbody
    >>> ref = rr.Blackbody(6000.0).rest_white_xyz()
    >>> bool(np.allclose(xyz[0] / xyz[0].sum(), ref / ref.sum(), rtol=1e-4))
    True
    """

    def __init__(self, T):
        t = float(T)
        if not (np.isfinite(t) and 100.0 <= t <= 1e6):
            raise RelativityError(f"T: temperature must be in [100, 1e6] K; got {T!r}")
        self.T = t

    def __repr__(self):
        return f"Blackbody(T={self.T!r})"

    def _weights(self, rgb):
        return np.einsum("ij,j->i", rgb, _LUMA)[:, None]

    @property
    def _table(self):
        return _blackbody_table(self.T)


class Monochromatic(Emission):
    r"""A surface emitting one wavelength ``wavelength_nm`` (rest frame), seen at
    :math:`\lambda_0/D`; the texture's luminance scales it.

    .. math:: (X, Y, Z) = Y_{tex}\,\frac{(\bar x, \bar y, \bar z)(\lambda_0/D)}
              {\bar y(\lambda_0)}\quad(\text{"doppler"})

    Examples
    --------
    >>> import numpy as np
    >>> from relcourse import render as rr
    >>> m = rr.Monochromatic(580.0)
    >>> from relcourse import optics
    >>> bool(np.allclose(m.xyz([[1, 1, 1]], [1.16], searchlight=False)[0],
    ...                  optics.cie1931_cmfs(500.0) / optics.cie1931_cmfs(580.0)[1]))
    True
    """

    def __init__(self, wavelength_nm=580.0):
        lam = float(wavelength_nm)
        if not (380.0 <= lam <= 780.0):
            raise ValueError(
                f"wavelength_nm: must be a visible wavelength in [380, 780] nm; got {lam!r}")
        self.wavelength_nm = lam

    def __repr__(self):
        return f"Monochromatic(wavelength_nm={self.wavelength_nm!r})"

    def _weights(self, rgb):
        return np.einsum("ij,j->i", rgb, _LUMA)[:, None]

    def _xyz_shifted(self, weights, D):
        peak = float(cie1931_cmfs(self.wavelength_nm)[1])
        return weights * cie1931_cmfs(self.wavelength_nm / D) / peak


def _check_emission(emission):
    if not isinstance(emission, Emission):
        raise TypeError(
            "emission: must be rr.Reflectance(), rr.Blackbody(T) or rr.Monochromatic(nm); "
            f"got {type(emission).__name__}"
        )
    return emission


def _fit_to_display(lin):
    """The stated gamut / exposure rule on linear sRGB (n, 3): see the module docstring."""
    R, G, B = lin[:, 0], lin[:, 1], lin[:, 2]
    Y = _LUMA[0] * R + _LUMA[1] * G + _LUMA[2] * B
    Yc = np.clip(Y, 0.0, 1.0)
    lo = np.minimum(np.minimum(R, G), B)
    hi = np.maximum(np.maximum(R, G), B)
    with np.errstate(divide="ignore", invalid="ignore"):
        t_lo = np.where(lo < 0, Yc / (Yc - lo), 1.0)
        t_hi = np.where(hi > 1, (1.0 - Yc) / (hi - Yc), 1.0)
    t = np.clip(np.nan_to_num(np.minimum(t_lo, t_hi), nan=0.0), 0.0, 1.0)
    out = np.where((t < 1.0)[:, None], Yc[:, None] + t[:, None] * (lin - Yc[:, None]), lin)
    out = np.where((Y >= 1.0)[:, None], 1.0, out)
    out = np.where((Y <= 0.0)[:, None], 0.0, out)
    return np.clip(out, 0.0, 1.0)      # rounding only: every value is already in [0, 1]


def display_colour(xyz, exposure=1.0):
    r"""sRGB display colours in [0, 1] of CIE XYZ values, by the stated rule.

    Parameters
    ----------
    xyz : array_like, shape (n, 3)
    exposure : float

    Returns
    -------
    rgb : numpy.ndarray, shape (n, 3)
        Gamma-encoded sRGB.
    linear : numpy.ndarray, shape (n, 3)
        The linear sRGB after the gamut / exposure mapping (before encoding).

    Examples
    --------
    >>> import numpy as np
    >>> from relcourse.render import spectra
    >>> rgb, lin = spectra.display_colour([[0.9505, 1.0, 1.089], [3.0, 3.0, 3.0]])
    >>> np.round(rgb, 3)                         # D65 white; over-exposed -> white
    array([[1., 1., 1.],
           [1., 1., 1.]])
    """
    xyz = np.asarray(xyz, dtype=float).reshape(-1, 3)
    lin = _fit_to_display(xyz_to_linear_srgb(xyz * float(exposure)))
    return np.asarray(srgb_encode(lin)), lin


def exposure_for(emissions):
    """The scene exposure of ``exposure=None``: see the module docstring.

    Examples
    --------
    >>> from relcourse import render as rr
    >>> round(rr.spectra.exposure_for([rr.Reflectance()]), 3)
    1.0
    """
    best = 0.0
    for e in emissions:
        lin = xyz_to_linear_srgb(e.rest_white_xyz()[None, :])
        Y = float(lin[0] @ _LUMA)
        # desaturate a negative channel at constant luminance, then read the largest one
        lo = float(lin.min())
        if lo < 0:
            lin = Y + (Y / (Y - lo)) * (lin - Y)
        best = max(best, float(lin.max()))
    return 1.0 / best if best > 0 else 1.0
