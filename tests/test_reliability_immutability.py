"""Issue 10, class 1: public core objects are immutable values that never alias inputs.

For every public class of the physics core: the caller's arrays are copied, the stored
arrays are read-only (and cannot be made writeable again), attributes cannot be
reassigned, cached derived values agree with the stored inputs, equality and hashing go
by value, and pickling / copying / replace() give equal, equally frozen objects.
"""

import copy
import pickle

import numpy as np
import pytest
import sympy as sp

import relcourse as rc
from relcourse import shapes, symbolic


def _assert_frozen(arr):
    """``arr`` is read-only and cannot be made writeable (not even via setflags)."""
    assert isinstance(arr, np.ndarray)
    assert not arr.flags.writeable
    with pytest.raises(ValueError):
        arr[(0,) * arr.ndim] = 0
    with pytest.raises(ValueError):
        arr.setflags(write=True)


# --------------------------------------------------------------------------- motions
def test_inertial_copies_its_inputs_and_keeps_gamma_consistent():
    b = np.array([0.5, 0.0, 0.0])
    a = np.array([1.0, 2.0, 3.0])
    m = rc.Inertial(b, a)
    b[0] = 0.9        # the reproduction
    a[:] = 0.0
    assert m.beta.tolist() == [0.5, 0.0, 0.0] and m.a.tolist() == [1.0, 2.0, 3.0]
    # the cached gamma agrees with the stored beta, and so does the physics
    assert m.gamma == 1 / np.sqrt(1 - 0.25)
    assert float(rc.doppler_factor(rc.Inertial([0.5, 0, 0]), [0, 0, 0], -1.0)) == \
        pytest.approx(np.sqrt(1.5 / 0.5), rel=1e-15)
    assert float(rc.doppler_factor(m, [0, 0, 0], -1e9)) == pytest.approx(np.sqrt(3), rel=1e-9)


@pytest.mark.parametrize("make", [
    lambda: rc.Inertial([0.5, 0.1, 0.0], a=[1.0, 2.0, 3.0]),
    lambda: rc.BornRigid(0.5, v0=0.2, x0=[1.0, 2.0, 3.0]),
    lambda: rc.EqualAcceleration(0.5, v0=-0.3, x0=[0.0, 1.0, 0.0]),
])
def test_closed_form_motions_are_frozen(make):
    m = make()
    for name in ("beta", "a", "x0"):
        if hasattr(m, name):
            _assert_frozen(getattr(m, name))
    for name in ("beta", "a", "x0", "alpha", "v0", "gamma", "gamma0", "has_closed_form"):
        if hasattr(m, name):
            with pytest.raises(AttributeError, match="immutable"):
                setattr(m, name, getattr(m, name))
    with pytest.raises(AttributeError, match="immutable"):
        m.new_attribute = 1
    with pytest.raises(AttributeError):
        del m.__dict__  # deleting any attribute is refused too


def test_superluminal_motion_cannot_be_made_by_mutation():
    m = rc.Inertial([0.5, 0, 0])
    with pytest.raises(ValueError):
        m.beta[0] = 1.5
    with pytest.raises(AttributeError):
        m.beta = np.array([1.5, 0, 0])
    assert rc.gamma(m.beta) == m.gamma


def test_born_rigid_copies_x0():
    x0 = np.array([1.0, 0.0, 0.0])
    m = rc.BornRigid(0.5, x0=x0)
    x0[0] = 5.0
    assert m.x0.tolist() == [1.0, 0.0, 0.0]
    assert float(m.first_visible([0, 0, 0])) == 1.0 - 2.0


@pytest.mark.parametrize("a,b,c", [
    (rc.Inertial([0.5, 0, 0]), rc.Inertial(np.array([0.5, 0.0, 0.0])),
     rc.Inertial([0.5, 0, 1e-300])),
    (rc.BornRigid(0.5, 0.1, (0, 0, 0)), rc.BornRigid(0.5, 0.1), rc.BornRigid(0.5, 0.1, (0, 0, 1))),
    (rc.EqualAcceleration(1.0), rc.EqualAcceleration(1), rc.BornRigid(1.0)),
])
def test_motions_compare_and_hash_by_value(a, b, c):
    assert a == b and hash(a) == hash(b)
    assert a != c
    assert len({a, b, c}) == 2


@pytest.mark.parametrize("m", [
    rc.Inertial([0.5, 0.1, 0.0], a=[1.0, 2.0, 3.0]),
    rc.BornRigid(0.5, v0=0.2, x0=[1.0, 2.0, 3.0]),
    rc.EqualAcceleration(0.5, v0=-0.3),
])
def test_pickle_copy_and_replace_give_equal_frozen_motions(m):
    for other in (pickle.loads(pickle.dumps(m)), copy.copy(m), copy.deepcopy(m), m.replace()):
        assert other == m and type(other) is type(m)
        for name in ("beta", "a", "x0"):
            if hasattr(other, name):
                _assert_frozen(getattr(other, name))
        # same physics, computed afresh
        np.testing.assert_array_equal(rc.emission_time(other, [0.3, 0.2, 0.1], 5.0),
                                      rc.emission_time(m, [0.3, 0.2, 0.1], 5.0))


def test_replace_changes_one_parameter_and_validates():
    m = rc.BornRigid(0.5, v0=0.2)
    m2 = m.replace(alpha=2.0)
    assert (m2.alpha, m2.v0) == (2.0, 0.2) and m.alpha == 0.5
    with pytest.raises(rc.RelativityError, match="v0"):
        m.replace(v0=1.0)
    with pytest.raises(TypeError, match="no parameter"):
        m.replace(beta=0.1)


def test_worldline_is_frozen_and_compares_by_its_functions():
    def pos(xp, t):
        return xp

    def vel(xp, t):
        return 0 * xp

    w = rc.Worldline(pos, vel)
    assert w == rc.Worldline(pos, vel) and hash(w) == hash(rc.Worldline(pos, vel))
    assert w != rc.Worldline(pos, lambda xp, t: 0 * xp)
    with pytest.raises(AttributeError, match="immutable"):
        w._position = None


def test_worldline_functions_cannot_corrupt_the_callers_arrays():
    def pos(xp, t):
        xp += 1.0          # writes into what it was given
        return xp

    w = rc.Worldline(pos, lambda xp, t: 0 * xp)
    xp = np.array([[1.0, 0.0, 0.0]])
    w.position(xp, 0.0)
    assert xp.tolist() == [[1.0, 0.0, 0.0]]


# --------------------------------------------------------------------------- events
def test_emission_event_arrays_are_frozen_and_results_stay_writable():
    m = rc.Inertial([0.5, 0, 0])
    ev = rc.emission_event(m, [[0, 0, 0], [1, 0, 0]], 1.0)
    for name in ("t_obs", "t_em", "x_em", "v_em", "one_minus_nv", "gamma_em", "visible"):
        _assert_frozen(getattr(ev, name))
    with pytest.raises(AttributeError):
        ev.t_em = np.zeros(2)
    # the plain functions hand out fresh arrays the caller owns
    x = rc.apparent_position(m, [[0, 0, 0], [1, 0, 0]], 1.0)
    x[0, 0] = 42.0
    assert rc.apparent_position(m, [0, 0, 0], 1.0)[0] == pytest.approx(1 / 3)


def test_emission_event_constructor_copies_and_compares_by_value():
    t = np.array([1.0])
    ev = rc.EmissionEvent(t, t - 1, np.zeros((1, 3)), np.zeros((1, 3)), np.ones(1),
                          np.ones(1), np.array([True]))
    t[0] = 7.0
    assert ev.t_obs.tolist() == [1.0]
    ev2 = pickle.loads(pickle.dumps(ev))
    assert ev2 == ev and hash(ev2) == hash(ev)
    _assert_frozen(ev2.t_em)
    nan_ev = rc.emission_event(rc.BornRigid(1.0), [0, 0, 0], [-5.0, 5.0])
    assert nan_ev == rc.emission_event(rc.BornRigid(1.0), [0, 0, 0], [-5.0, 5.0])  # NaN == NaN


# --------------------------------------------------------------------------- meshes
def test_mesh_copies_inputs_and_is_frozen():
    v = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    f = np.array([[0, 1, 2]])
    uv = np.zeros((3, 2))
    m = shapes.Mesh(v, faces=f, uv=uv, name="tri")
    v[0, 0], f[0, 0], uv[0, 0] = 9.0, 2, 5.0
    assert m.vertices[0, 0] == 0.0 and m.faces[0, 0] == 0 and m.uv[0, 0] == 0.0
    for arr in (m.vertices, m.faces, m.edges, m.uv):
        _assert_frozen(arr)
    for name in ("name", "vertices", "faces", "grid_shape"):
        with pytest.raises(AttributeError, match="immutable"):
            setattr(m, name, getattr(m, name))


def test_mesh_renamed_and_with_vertices_make_changed_copies():
    s = shapes.sphere(n_theta=4, n_phi=6)
    r = s.renamed("ball")
    assert (r.name, s.name) == ("ball", "sphere")
    assert r.vertices is s.vertices and r.faces is s.faces     # shared, safely
    w = s.with_vertices(2 * s.vertices, name="big ball")
    assert w.name == "big ball" and w.faces is s.faces
    np.testing.assert_array_equal(w.vertices, 2 * s.vertices)
    with pytest.raises(ValueError, match="name"):
        s.renamed(3)


def test_mesh_equality_hash_and_pickle_by_value():
    a = shapes.cube(subdivisions=2)
    b = shapes.cube(subdivisions=2)
    assert a == b and hash(a) == hash(b)
    assert a != a.renamed("other") and a != a.translated([0, 0, 1e-9])
    c = pickle.loads(pickle.dumps(a))
    assert c == a
    _assert_frozen(c.vertices)


def test_apparent_mesh_is_frozen_and_shares_the_source_connectivity():
    src = shapes.sphere(n_theta=6, n_phi=8)
    m = rc.Inertial([0.6, 0, 0], a=[0, 3, 0])
    seen = rc.apparent(src, m, 2.0)
    assert seen.faces is src.faces
    for arr in (seen.vertices, seen.t_em, seen.doppler, seen.visible):
        _assert_frozen(arr)
    with pytest.raises(AttributeError, match="immutable"):
        seen.t_obs = 3.0
    again = pickle.loads(pickle.dumps(seen))
    assert again == seen and hash(again) == hash(seen)
    assert seen.renamed("x").t_obs == 2.0


def test_mesh_outline_is_frozen():
    seen = rc.apparent(shapes.sphere(n_theta=12, n_phi=24), rc.Inertial([0.5, 0, 0],
                                                                        a=[0, 4, 0]), 1.0)
    out = rc.mesh_silhouette(seen)
    for arr in (out.edges, out.vertices, out.directions, out.boundary):
        _assert_frozen(arr)
    with pytest.raises(AttributeError):
        out.edges = None
    edges = np.array(out.edges)
    assert rc.MeshOutline(edges, out.vertices, out.directions, out.boundary) == out
    edges[0, 0] = -1   # the copy inside is unaffected
    assert out.edges[0, 0] != -1
    assert pickle.loads(pickle.dumps(out)) == out


# --------------------------------------------------------------------------- optics
def test_pinhole_camera_is_frozen_and_consistent():
    d = np.array([1.0, 0.0, 0.0])
    cam = rc.PinholeCamera(d, fov_deg=90)
    d[0] = -1.0
    assert cam.forward.tolist() == [1.0, 0.0, 0.0]
    for arr in (cam.forward, cam.up, cam.right):
        _assert_frozen(arr)
    with pytest.raises(AttributeError, match="immutable"):
        cam.fov_deg = 170
    assert cam.focal_length == pytest.approx(1.0)   # 1/tan(45 deg)
    wide = cam.replace(fov_deg=120)
    assert wide.focal_length == pytest.approx(1 / np.tan(np.radians(60)))
    assert pickle.loads(pickle.dumps(cam)) == cam and hash(cam) == hash(rc.PinholeCamera(
        [2.0, 0, 0], fov_deg=90))


# --------------------------------------------------------------------------- symbolic
def test_symbolic_results_hold_immutable_matrices():
    cone = symbolic.tangent_cone_rest((2, 0, 2), 1)
    with pytest.raises(TypeError):
        cone.axis[0] = 5
    with pytest.raises(AttributeError):
        cone.axis = sp.Matrix([1, 0, 0])
    proof = symbolic.circular_silhouette_proof()
    with pytest.raises(TypeError):
        proof.symbols["beta"] = 0
    with pytest.raises(TypeError):
        proof.phi[0] = 0
