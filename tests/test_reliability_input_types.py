"""Issue 10, class 4: only real numbers are numbers, at every public entry point.

Complex values (also with a zero imaginary part: no silent cut to the real part), text
("0.5" must not become 0.5), None, bools, object arrays holding any of those, and ints
beyond float64 are rejected with a message that names the parameter.
"""

import numpy as np
import pytest
import sympy as sp

import relcourse as rc
from relcourse import optics, shapes, symbolic
from relcourse.silhouette import silhouette

M = rc.Inertial([0.5, 0, 0])
B = rc.BornRigid(0.5)
SPHERE = shapes.sphere(n_theta=4, n_phi=6)

SCALAR_BAD = [
    ("text", "0.5"),
    ("bytes", b"0.5"),
    ("None", None),
    ("bool", True),
    ("complex", 1 + 1j),
    ("complex0", np.complex128(1 + 0j)),
    ("str array", np.array(["0.5"])),
    ("object None", np.array([0.5, None], dtype=object)),
    ("object text", np.array(["0.5"], dtype=object)),
]
VECTOR_BAD = [
    ("text", ["0.5", 0, 0]),
    ("None", [0.1, None, 0]),
    ("bool", [True, 0, 0]),
    ("complex", [0.1 + 1j, 0, 0]),
    ("complex0", np.array([0.1, 0, 0], dtype=complex)),
    ("str array", np.array(["0.1", "0", "0"])),
    ("object", np.array([0.1, "0", 0], dtype=object)),
    ("None alone", None),
    ("text alone", "0.1, 0, 0"),
]

# (parameter, call taking the bad value); the message must start with "<parameter>:"
SCALAR_CALLS = [
    ("t_obs", lambda v: rc.emission_time(M, [0, 0, 0], v)),
    ("t_obs", lambda v: rc.apparent_position(B, [0, 0, 0], v)),
    ("t_obs", lambda v: rc.doppler_factor(M, [0, 0, 0], v)),
    ("t_obs", lambda v: rc.apparent_velocity(M, [0, 0, 0], v, method="solve")),
    ("t_obs", lambda v: rc.visible(B, [0, 0, 0], v)),
    ("t_obs", lambda v: rc.apparent_separation(M, [0, 0, 0], [1, 0, 0], v)),
    ("t_obs", lambda v: rc.apparent(SPHERE, M, v)),
    ("t", lambda v: M.position([0, 0, 0], v)),
    ("t", lambda v: B.velocity([0, 0, 0], v)),
    ("t", lambda v: rc.proper_length(B, 0.0, 1.0, v)),
    ("l_front", lambda v: rc.proper_length(B, 0.0, v, 1.0)),
    ("alpha", lambda v: rc.BornRigid(v)),
    ("alpha", lambda v: rc.EqualAcceleration(v)),
    ("v0", lambda v: rc.BornRigid(0.5, v0=v)),
    ("radius", lambda v: shapes.sphere(radius=v)),
    ("minor", lambda v: shapes.torus(minor=v)),
    ("height", lambda v: shapes.cone(height=v)),
    ("side", lambda v: shapes.cube(side=v)),
    ("edge_length", lambda v: shapes.icosahedron(edge_length=v)),
    ("factor", lambda v: SPHERE.scaled(v)),
    ("fov_deg", lambda v: rc.PinholeCamera([1, 0, 0], fov_deg=v)),
    ("lambda_source", lambda v: rc.received_wavelength(v, 2.0)),
    ("D", lambda v: rc.received_wavelength(580.0, v)),
    ("lambda_source", lambda v: rc.observed_wavelength(M, [0, 0, 0], 1.0, lambda_source=v)),
    ("nm", lambda v: rc.wavelength_to_srgb(v)),
    ("nm", lambda v: optics.cie1931_cmfs(v)),
    ("D", lambda v: rc.searchlight(v)),
    ("spectral_index", lambda v: rc.searchlight(2.0, spectral_index=v)),
    ("cos_theta_s", lambda v: rc.aberration_cos(v, 0.5)),
    ("beta", lambda v: rc.aberration_cos(0.5, v)),
    ("beta", lambda v: rc.apparent_transverse_speed(v, 0.3)),
    ("theta", lambda v: rc.apparent_transverse_speed(0.5, v)),
    ("beta", lambda v: rc.max_apparent_transverse_speed(v)),
    ("linear", lambda v: optics.srgb_encode(v)),
    ("radius", lambda v: rc.sphere_silhouette(M, [0, 0, 5], v, 0.0)),
    ("t_obs", lambda v: rc.sphere_silhouette(M, [0, 0, 5], 1.0, v)),
    ("weld", lambda v: rc.mesh_silhouette(rc.apparent(SPHERE, rc.Inertial([0, 0, 0], [0, 0, 5]),
                                                       0.0), weld=v)),
    ("beta", lambda v: symbolic.apparent_map_inertial(beta=v)),
    ("t_obs", lambda v: symbolic.apparent_map_inertial(t_obs=v)),
    ("radius", lambda v: symbolic.tangent_cone_rest((2, 0, 2), v)),
]
VECTOR_CALLS = [
    ("beta", lambda v: rc.Inertial(v)),
    ("a", lambda v: rc.Inertial([0.5, 0, 0], a=v)),
    ("beta", lambda v: rc.gamma(v)),
    ("beta", lambda v: rc.rapidity(v)),
    ("beta", lambda v: rc.lorentz_matrix(v)),
    ("beta", lambda v: rc.one_minus_beta_squared(v)),
    ("x0", lambda v: rc.BornRigid(0.5, x0=v)),
    ("x0", lambda v: rc.EqualAcceleration(0.5, x0=v)),
    ("xp", lambda v: rc.emission_time(M, v, 1.0)),
    ("xp", lambda v: rc.emission_event(B, v, 1.0)),
    ("xp", lambda v: M.position(v, 0.0)),
    ("xp_b", lambda v: rc.apparent_separation(M, [0, 0, 0], v, 1.0)),
    ("vertices", lambda v: shapes.Mesh([v])),
    ("vertices", lambda v: SPHERE.with_vertices(np.broadcast_to(np.array(v, dtype=object),
                                                                 SPHERE.vertices.shape))),
    ("center", lambda v: shapes.sphere(center=v)),
    ("start", lambda v: shapes.line_segment(v, [1, 0, 0])),
    ("normal", lambda v: shapes.circle(normal=v)),
    ("offset", lambda v: SPHERE.translated(v)),
    ("direction", lambda v: rc.PinholeCamera(v)),
    ("up", lambda v: rc.PinholeCamera([1, 0, 0], up=v)),
    ("points", lambda v: rc.PinholeCamera([1, 0, 0]).project(v)),
    ("points", lambda v: rc.sky_direction(v)),
    ("points", lambda v: rc.sky_angles(v)),
    ("b", lambda v: rc.angular_separation([1, 0, 0], v)),
    ("points", lambda v: rc.angular_projection(v, [1, 0, 0])),
    ("direction", lambda v: rc.aberrate(v, [0.5, 0, 0])),
    ("beta", lambda v: rc.aberrate([1, 0, 0], v)),
    ("xyz", lambda v: optics.xyz_to_linear_srgb(v)),
    ("directions", lambda v: rc.fit_circle_on_sky([v, [0, 1, 1], [1, 1, 1]])),
    ("inside", lambda v: rc.fit_circle_on_sky([[1, 0, 1], [0, 1, 1], [-1, 0, 1]], inside=v)),
    ("centre", lambda v: rc.sphere_silhouette(M, v, 1.0, 0.0)),
    ("xp[0]", lambda v: symbolic.apparent_map_inertial(xp=list(v) if isinstance(
        v, list) else v)),
]


# optional parameters whose documented default is None ("not given")
_NONE_MEANS_DEFAULT = {"edge_length", "spectral_index", "inside", "xp[0]"}


def _vector_ok_for(param, v):
    # symbolic vectors take their items one by one (a whole-vector None is "xp[0]"-less)
    return not (param == "xp[0]" and not isinstance(v, list | np.ndarray))


@pytest.mark.parametrize("param,call", SCALAR_CALLS, ids=lambda x: x if isinstance(x, str)
                         else "")
@pytest.mark.parametrize("kind,bad", SCALAR_BAD, ids=[k for k, _ in SCALAR_BAD])
def test_bad_scalar_inputs_are_rejected_naming_the_parameter(param, call, kind, bad):
    if bad is None and param in _NONE_MEANS_DEFAULT:
        return
    with pytest.raises((ValueError, TypeError)) as info:
        call(bad)
    msg = str(info.value)
    assert msg.startswith(f"{param}:") or msg.startswith(f"{param}["), msg
    assert "Traceback" not in msg


@pytest.mark.parametrize("param,call", VECTOR_CALLS, ids=lambda x: x if isinstance(x, str)
                         else "")
@pytest.mark.parametrize("kind,bad", VECTOR_BAD, ids=[k for k, _ in VECTOR_BAD])
def test_bad_vector_inputs_are_rejected_naming_the_parameter(param, call, kind, bad):
    if bad is None and param in _NONE_MEANS_DEFAULT:
        return
    if not _vector_ok_for(param, bad):
        param = "xp"
    with pytest.raises((ValueError, TypeError)) as info:
        call(bad)
    msg = str(info.value)
    name = param.split("[")[0]
    assert msg.startswith(f"{name}:") or msg.startswith(f"{name}["), msg


@pytest.mark.parametrize("big", [10**400, -(10**309), [1, 10**400, 0]])
def test_ints_beyond_float64_get_a_clear_error(big):
    with pytest.raises(rc.RelativityError, match=r"^t_obs: .*beyond the float64 range"):
        rc.emission_time(M, [0, 0, 0], big)
    with pytest.raises(rc.RelativityError, match=r"^alpha: .*beyond the float64 range"):
        rc.BornRigid(big if np.ndim(big) == 0 else 10**400)


def test_complex_is_never_cut_to_its_real_part():
    # the reproduction: emission_time(m, 0, complex128(1+1j)) gave 0.667
    with pytest.raises(ValueError, match="t_obs: must be real"):
        rc.emission_time(M, np.zeros(3), np.complex128(1 + 1j))
    for value in (np.complex128(1 + 0j), np.array([1.0 + 0j]), [1 + 0j]):
        with pytest.raises(ValueError, match="must be real"):
            rc.emission_time(M, [0, 0, 0], value)
    with pytest.raises(ValueError, match="must be real"):
        symbolic.lambdify_map(sp.Symbol("u") ** 2, [sp.Symbol("u")])(np.array([1j]))


def test_real_number_types_still_work():
    # ints, numpy scalars and arrays of any real dtype, Fractions and sympy numbers
    from fractions import Fraction

    ref = float(rc.emission_time(M, [0, 0, 0], 1.0))
    for t in (1, np.int32(1), np.float32(1.0), np.array(1, dtype=np.int8), Fraction(1),
              sp.Integer(1), sp.Float(1.0), [1], (1.0,), np.array([1.0], dtype=object)):
        assert float(np.ravel(rc.emission_time(M, [0, 0, 0], t))[0]) == ref
    assert rc.Inertial([Fraction(1, 2), 0, 0]) == M
    assert rc.BornRigid(sp.Rational(1, 2)) == B


def test_user_functions_that_return_complex_or_text_are_rejected():
    def surf(u, v):
        return np.stack([np.sin(u) * np.cos(v), np.sin(u) * np.sin(v), np.cos(u)],
                        axis=-1).astype(complex)

    with pytest.raises(ValueError, match=r"^surface: returned"):
        silhouette(surf, rc.Inertial([0, 0, 0], [0, 0, 5]), 0.0, n=8, grid=(4, 4))
    with pytest.raises(ValueError, match=r"^f: returned"):
        shapes.graph_surface(lambda x, y: np.full(x.shape, "1"))
    w = rc.Worldline(lambda xp, t: xp + 0j, lambda xp, t: 0 * xp)
    with pytest.raises(ValueError, match=r"^Worldline position function returned"):
        rc.emission_time(w, [1, 0, 0], 0.0, method="solve")


def test_symbolic_refuses_text_instead_of_parsing_it():
    # sympify("...") would parse (and evaluate) arbitrary text
    with pytest.raises(ValueError, match="beta"):
        symbolic.lorentz_boost("3/5")
    with pytest.raises(ValueError, match="t_obs"):
        symbolic.apparent_rod(beta=0.5, t_obs="__import__('os')")
