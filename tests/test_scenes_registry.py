"""relcourse.scenes: scenes are immutable values; the registry names close matches.

A scene never aliases what its caller passed (times, extras as lists or arrays), cannot be
changed after construction, and checks its fields. Presets build their meshes without
changing a mesh after its construction (meshes are values too).
"""

import dataclasses
import pickle

import numpy as np
import pytest

import relcourse as rc
from relcourse import scenes, shapes
from relcourse.scenes import FrozenMapping, Scene


def _scene(**kw):
    base = {"name": "demo", "figure": "test", "title": "A demo", "body": shapes.sphere,
            "motion": rc.Inertial([0.5, 0, 0]), "t_obs": (0.0, 1.0)}
    base.update(kw)
    return Scene(**base)


def test_scenes_do_not_alias_the_callers_arrays():
    times = np.array([0.0, 1.0, 2.0])
    up = np.array([0.0, 0.0, 1.0])
    dirs = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
    s = _scene(t_obs=times, extra={"camera_up": up, "camera_direction": dirs,
                                   "nested": {"betas": [0.1, 0.2]}})
    times[0], up[2], dirs[0][0] = 99.0, -1.0, 5.0
    assert s.t_obs == (0.0, 1.0, 2.0)
    assert all(type(t) is float for t in s.t_obs)
    assert s.extra["camera_up"] == (0.0, 0.0, 1.0)
    assert s.extra["camera_direction"] == ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
    assert s.extra["nested"]["betas"] == (0.1, 0.2)


def test_scenes_cannot_be_changed():
    s = scenes.get("fig08_camera")
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.t_obs = (1.0,)
    with pytest.raises(TypeError):
        s.extra["fov_deg"] = 10.0
    with pytest.raises(AttributeError):
        s.extra.update({"fov_deg": 10.0})
    with pytest.raises(AttributeError):
        s.extra._data = {}
    assert isinstance(s.extra, FrozenMapping) and s.extra["fov_deg"] == 120.0
    # a changed copy is a new scene (dataclasses.replace re-checks and re-freezes)
    t = dataclasses.replace(s, t_obs=np.array([3.0]))
    assert t.t_obs == (3.0,) and s.t_obs == (-5.0, 5.0)


@pytest.mark.parametrize("name", scenes.names())
def test_every_preset_is_a_frozen_picklable_value(name):
    s = scenes.get(name)
    assert isinstance(s.extra, FrozenMapping) and isinstance(s.t_obs, tuple)

    def frozen(v):
        if isinstance(v, FrozenMapping):
            return all(frozen(x) for x in v.values())
        if isinstance(v, tuple):
            return all(frozen(x) for x in v)
        return isinstance(v, str | int | float | bool | type(None))

    assert frozen(s.extra), s.extra
    t = pickle.loads(pickle.dumps(s))
    assert (t.name, t.t_obs, t.extra, t.note) == (s.name, s.t_obs, s.extra, s.note)
    assert np.array_equal(t.mesh().vertices, s.mesh().vertices)


@pytest.mark.parametrize("kw, match", [
    ({"view": "xray"}, r"view: must be one of"),
    ({"t_obs": ()}, r"t_obs: a scene needs at least one observation time"),
    ({"t_obs": (0.0, float("nan"))}, r"t_obs: must be finite"),
    ({"t_obs": ("1.0",)}, r"t_obs: must be real numbers; got '1.0'"),
    ({"t_obs": (True,)}, r"t_obs: must be real numbers"),
    ({"t_obs": (1 + 1j,)}, r"t_obs: must be real numbers"),
    ({"name": "two words"}, r"name: must be a non-empty name without spaces"),
    ({"name": ""}, r"name: must be a non-empty name"),
    ({"title": None}, r"title: must be a str"),
    ({"body": "sphere"}, r"body: must be a callable"),
    ({"motion": "Inertial(0.5)"}, r"motion: must be a relcourse Motion"),
    ({"extra": [("a", 1)]}, r"extra: must be a mapping"),
])
def test_bad_fields_are_rejected(kw, match):
    with pytest.raises(ValueError, match=match):
        _scene(**kw)


def test_one_time_is_a_one_tuple():
    assert _scene(t_obs=2).t_obs == (2.0,)
    assert _scene(t_obs=np.float32(0.5)).t_obs == (0.5,)


def test_register_checks_its_argument(monkeypatch):
    monkeypatch.setattr(scenes, "_REGISTRY", dict(scenes._REGISTRY))
    with pytest.raises(ValueError, match="must be a Scene"):
        scenes.register({"name": "x"})
    with pytest.raises(ValueError, match="already registered"):
        scenes.register(_scene(name="fig05_sphere"))
    new = scenes.register(_scene(name="my_scene"))
    assert scenes.get("my_scene") is new


def test_unknown_names_get_close_matches():
    with pytest.raises(ValueError, match=r"unknown name 'fig5_sphere'; close matches: "
                                         r"fig05_sphere, .* \(scenes.names\(\) lists all "
                                         rf"{len(scenes.names())}\)"):
        scenes.get("fig5_sphere")
    with pytest.raises(ValueError, match=r"unknown name 'qqq' \(scenes"):
        scenes.get("qqq")
    with pytest.raises(ValueError, match=r"unknown name \['x'\]"):
        scenes.get(["x"])
    assert scenes.close_matches("FIG10_ROD")[0] == "fig10_rod"
    assert scenes.close_matches("fig5_sphere")[0] == "fig05_sphere"
    assert scenes.close_matches("exotic", n=5) == ["fig_exotic_cone", "fig_exotic_cow",
                                                   "fig_exotic_torus"]
    assert all(len(scenes.close_matches(n)) <= 3 for n in ("fig", "sphere", "rod"))


def test_presets_never_change_a_mesh_after_construction(monkeypatch):
    # Meshes are values: setting an attribute that is already set must not happen.
    def guarded(self, name, value):
        if name in getattr(self, "__dict__", {}):
            raise AttributeError(f"Mesh.{name} is read-only (a preset changed a mesh)")
        object.__setattr__(self, name, value)

    monkeypatch.setattr(shapes.Mesh, "__setattr__", guarded)
    for name in scenes.names():
        mesh = scenes.get(name).mesh()
        assert mesh.n_vertices >= 1
