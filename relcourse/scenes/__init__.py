"""The paper's scenarios, defined once: for tests, notebooks, the book and ``relcourse render``.

Each :class:`Scene` names a motion, a body (a :class:`~relcourse.shapes.Mesh` factory) and
the observation times of one figure of the source paper (Bajaj, *Visual Appearance of
Extended Objects in Special Relativity*). Presets are looked up by name:

>>> from relcourse import scenes
>>> s = scenes.get("fig02_point")
>>> s.figure
'fig. 2'
>>> s.t_obs
(1.0,)

Scenes are immutable values: their fields cannot be reassigned, ``t_obs`` is a tuple of
floats and ``extra`` a read-only mapping of tuples, copied from what the caller passed
(changing the caller's list or array later does not change the scene).

Where the paper's parameters contradict its own text or the physics, the scene's
``note`` says what is used and why (the book's errata page lists the paper's errors).

Besides the paper's figures, the ray-traced camera scenes (``terrell_cube``,
``terrell_globe``, ``street_flight``, ``rocket_horizon``) carry what a camera image needs:
a surface pattern (``extra["texture"]``), a lighting (``extra["emission"]``) and, for a
scene of several bodies, the others in :attr:`Scene.bodies`. These are plain data
(a ``kind`` and the keyword arguments of the matching :mod:`relcourse.render` function),
so the scenes do not depend on the renderer:

>>> s = scenes.get("terrell_cube")
>>> s.extra["texture"]["kind"], s.extra["texture"]["period"]
('checker', 0.25)
>>> len(scenes.get("street_flight").all_bodies()) > 1
True
"""

__all__ = ["EMISSION_KINDS", "TEXTURE_KINDS", "FrozenMapping", "Scene", "SceneBody",
           "close_matches", "get", "names", "register", "summary"]

import difflib
import math
import numbers
import re
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from ..motion import Motion

_REGISTRY: dict[str, "Scene"] = {}
VIEWS = ("shape", "camera", "doppler", "lightcone", "minkowski", "curve")
#: ``kind`` of a texture description: the name of the :mod:`relcourse.render` function
#: that makes it (the other keys are its keyword arguments).
TEXTURE_KINDS = ("checker", "latlong", "solid")
#: ``kind`` of an emission description: :class:`relcourse.render.Reflectance`,
#: ``Blackbody`` or ``Monochromatic`` (the other keys are its keyword arguments).
EMISSION_KINDS = ("reflectance", "blackbody", "monochromatic")


class FrozenMapping(Mapping):
    """A read-only mapping (the ``extra`` of a scene); values are frozen copies.

    Examples
    --------
    >>> m = FrozenMapping({"betas": [0.1, 0.5]})
    >>> m["betas"]
    (0.1, 0.5)
    >>> try:
    ...     m["betas"] = (0.2,)
    ... except TypeError as err:
    ...     print("read-only")
    read-only
    """

    __slots__ = ("_data",)

    def __init__(self, data=()):
        object.__setattr__(self, "_data", {str(k): _freeze(v) for k, v in dict(data).items()})

    def __getitem__(self, key):
        return self._data[key]

    def __iter__(self):
        return iter(self._data)

    def __len__(self):
        return len(self._data)

    def __setattr__(self, name, value):
        raise AttributeError("FrozenMapping is read-only")

    def __hash__(self):
        return hash(tuple(sorted(self._data.items())))

    def __repr__(self):
        return f"FrozenMapping({self._data!r})"

    def __reduce__(self):
        return (FrozenMapping, (self._data,))


def _freeze(value):
    """A read-only copy: mappings -> FrozenMapping, sequences and arrays -> tuples."""
    if isinstance(value, FrozenMapping):
        return value
    if isinstance(value, Mapping):
        return FrozenMapping(value)
    if isinstance(value, np.ndarray):
        return _freeze(value.tolist()) if value.ndim else value.item()
    if isinstance(value, list | tuple):
        return tuple(_freeze(v) for v in value)
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, set | frozenset):
        return frozenset(_freeze(v) for v in value)
    return value


def _times(t_obs):
    try:
        values = tuple(t_obs)
    except TypeError:
        values = (t_obs,)
    out = []
    for t in values:
        if isinstance(t, bool | np.bool_) or not isinstance(t, numbers.Real):
            raise ValueError(f"t_obs: must be real numbers; got {t!r}")
        if not math.isfinite(float(t)):
            raise ValueError(f"t_obs: must be finite; got {t!r}")
        out.append(float(t))
    if not out:
        raise ValueError("t_obs: a scene needs at least one observation time")
    return tuple(out)


def _description(name, value, kinds):
    """A texture or emission description: a mapping with a known ``kind`` (frozen)."""
    if not isinstance(value, Mapping):
        raise ValueError(f"{name}: must be a mapping with a 'kind'; got {type(value).__name__}")
    value = FrozenMapping(value)
    if value.get("kind") not in kinds:
        raise ValueError(f"{name}: 'kind' must be one of {kinds}; got {value.get('kind')!r}")
    return value


@dataclass(frozen=True)
class SceneBody:
    """One body of a scene with several (an immutable value): see :attr:`Scene.bodies`.

    Attributes
    ----------
    body : callable
        ``body() -> Mesh``: the body's rest-frame mesh (proper offsets).
    motion : relcourse.Motion
    texture : FrozenMapping or None
        Its surface pattern: ``{"kind": k, **kwargs}`` with ``k`` in
        :data:`TEXTURE_KINDS`, drawn as ``relcourse.render.<k>(**kwargs)``; None: the
        scene's ``extra["texture"]``.
    name : str

    Examples
    --------
    >>> import relcourse as rc
    >>> from relcourse import shapes
    >>> b = SceneBody(shapes.cube, rc.Inertial([0, 0, 0], a=[2, 1, 0]),
    ...               texture={"kind": "checker", "period": 0.5})
    >>> b.texture
    FrozenMapping({'kind': 'checker', 'period': 0.5})
    >>> b.mesh().n_faces > 0
    True
    """

    body: Any
    motion: Any
    texture: Any = None
    name: str = ""

    def __post_init__(self):
        if not callable(self.body):
            raise ValueError("body: must be a callable returning the body's Mesh")
        if not isinstance(self.motion, Motion):
            raise ValueError(f"motion: must be a relcourse Motion; got "
                             f"{type(self.motion).__name__}")
        if self.texture is not None:
            object.__setattr__(self, "texture",
                               _description("texture", self.texture, TEXTURE_KINDS))
        if not isinstance(self.name, str):
            raise ValueError(f"name: must be a str; got {type(self.name).__name__}")

    def mesh(self):
        """The body's rest-frame mesh (a new object on every call)."""
        return self.body()


@dataclass(frozen=True)
class Scene:
    """One scenario of the paper (an immutable value).

    Attributes
    ----------
    name : str
        Registry key, e.g. ``"fig05_sphere"`` (no spaces).
    figure : str
        The paper's figure (or equation) it reproduces, e.g. ``"fig. 5"``.
    title : str
        One line for listings.
    motion : relcourse.Motion
    body : callable
        ``body() -> Mesh`` builds the body's mesh in its rest frame (proper offsets).
    t_obs : tuple of float
        The observation times the figure shows (finite; any sequence is copied).
    view : str
        Suggested view: ``"shape"``, ``"camera"``, ``"doppler"``, ``"lightcone"``,
        ``"minkowski"`` or ``"curve"``.
    note : str
        What differs from the paper's printed text, and why.
    extra : FrozenMapping
        Anything else the figure needs (source wavelength, camera direction, ...), as a
        read-only copy (lists and arrays become tuples). ``extra["texture"]`` and
        ``extra["emission"]``, when given, describe the main body's surface for the
        camera (``{"kind": ..., **kwargs}``, see :data:`TEXTURE_KINDS` and
        :data:`EMISSION_KINDS`).
    bodies : tuple of SceneBody
        The other bodies of a scene with several (default none): the camera sees
        :meth:`all_bodies`, the main one (``body``, ``motion``) first. The views that
        draw one body (shape, light cone, ...) draw the main one.

    Raises
    ------
    ValueError
        A field of the wrong type, an empty or non-finite ``t_obs``, an unknown ``view``.

    Examples
    --------
    >>> import numpy as np, relcourse as rc
    >>> from relcourse import shapes
    >>> times = np.array([0.0, 1.0])
    >>> s = Scene(name="demo", figure="-", title="A demo", motion=rc.Inertial([0.5, 0, 0]),
    ...           body=shapes.sphere, t_obs=times, extra={"up": np.array([0.0, 0, 1])})
    >>> times[0] = 99.0                        # the scene keeps its own copy
    >>> s.t_obs, s.extra["up"]
    ((0.0, 1.0), (0.0, 0.0, 1.0))
    """

    name: str
    figure: str
    title: str
    motion: Any
    body: Any
    t_obs: tuple = (0.0,)
    view: str = "shape"
    note: str = ""
    extra: Mapping = field(default_factory=FrozenMapping)
    bodies: tuple = ()

    def __post_init__(self):
        for key in ("name", "figure", "title", "note"):
            if not isinstance(getattr(self, key), str):
                raise ValueError(f"{key}: must be a str; got {type(getattr(self, key)).__name__}")
        if not self.name or any(c.isspace() for c in self.name):
            raise ValueError(f"name: must be a non-empty name without spaces; got {self.name!r}")
        if not isinstance(self.motion, Motion):
            raise ValueError(f"motion: must be a relcourse Motion; got "
                             f"{type(self.motion).__name__}")
        if not callable(self.body):
            raise ValueError("body: must be a callable returning the body's Mesh")
        if self.view not in VIEWS:
            raise ValueError(f"view: must be one of {VIEWS}; got {self.view!r}")
        if not isinstance(self.extra, Mapping):
            raise ValueError(f"extra: must be a mapping; got {type(self.extra).__name__}")
        object.__setattr__(self, "t_obs", _times(self.t_obs))
        object.__setattr__(self, "extra", FrozenMapping(self.extra))
        for key, kinds in (("texture", TEXTURE_KINDS), ("emission", EMISSION_KINDS)):
            if key in self.extra:
                _description(f"extra[{key!r}]", self.extra[key], kinds)
        if isinstance(self.bodies, SceneBody) or not isinstance(self.bodies, tuple | list):
            raise ValueError("bodies: must be a tuple of SceneBody")
        bodies = tuple(self.bodies)
        bad = [type(b).__name__ for b in bodies if not isinstance(b, SceneBody)]
        if bad:
            raise ValueError(f"bodies: must be a tuple of SceneBody; got a {bad[0]}")
        object.__setattr__(self, "bodies", bodies)

    def mesh(self):
        """The body's rest-frame mesh (a new object on every call)."""
        return self.body()

    def all_bodies(self):
        """Every body the camera sees: the main one (with ``extra["texture"]``), then
        :attr:`bodies`.

        Returns
        -------
        tuple of SceneBody
        """
        tex = self.extra.get("texture")
        main = SceneBody(self.body, self.motion, texture=tex, name=self.name)
        return (main, *(b if b.texture is not None or tex is None else replace(b, texture=tex)
                        for b in self.bodies))


def register(scene):
    """Add a scene to the registry (names must be unique); returns it."""
    if not isinstance(scene, Scene):
        raise ValueError(f"scene: must be a Scene; got {type(scene).__name__}")
    if scene.name in _REGISTRY:
        raise ValueError(f"scene name {scene.name!r} is already registered")
    _REGISTRY[scene.name] = scene
    return scene


def _load():
    # The preset modules register themselves on import; import lazily so that
    # ``relcourse.scenes`` stays cheap and free of import-order effects.
    from . import accelerated, camera, inertial  # noqa: F401


def names():
    """Sorted names of all presets."""
    _load()
    return sorted(_REGISTRY)


def close_matches(name, n=3):
    """Up to ``n`` preset names close to ``name`` (for "did you mean ...?").

    Numbers in ``name`` are read as two digits (``fig5`` as ``fig05``); a name equal to
    that comes first, then names that contain ``name``, then those difflib finds similar.

    Examples
    --------
    >>> from relcourse import scenes
    >>> scenes.close_matches("fig5_sphere")
    ['fig05_sphere', 'fig35_sphere', 'fig07_sphere']
    >>> scenes.close_matches("cow")
    ['fig_exotic_cow']
    >>> scenes.close_matches("zzz")
    []
    """
    _load()
    known = sorted(_REGISTRY)
    key = str(name).lower()
    padded = re.sub(r"\d+", lambda m: m.group().zfill(2), key)
    hits = [k for k in known if k == padded]
    hits += [k for k in known if key and (key in k.lower() or padded in k.lower())]
    for q in (padded, key):
        hits += difflib.get_close_matches(q, known, n=n, cutoff=0.6)
    return list(dict.fromkeys(hits))[:n]


def get(name):
    """The preset called ``name``; a ValueError names close matches otherwise."""
    _load()
    try:
        return _REGISTRY[name]
    except (KeyError, TypeError):
        close = close_matches(name)
        hint = f"; close matches: {', '.join(close)}" if close else ""
        raise ValueError(
            f"scene: unknown name {name!r}{hint} (scenes.names() lists all {len(_REGISTRY)})"
        ) from None


def summary():
    """``[(name, figure, title), ...]`` for every preset, sorted by name."""
    _load()
    return [(s.name, s.figure, s.title) for _, s in sorted(_REGISTRY.items())]
