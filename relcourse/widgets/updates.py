r"""Pure update functions behind the explorers: slider positions in, plot data out.

Each ``update_*(params)`` takes a dict of control values (missing keys take the defaults
in ``*_DEFAULTS``), checks them, calls the core, and returns plain data (numpy arrays,
strings) ready for plotly. No widget, no figure, no browser: the physics of every slider
position is testable directly.

>>> from relcourse.widgets import update_shape
>>> d = update_shape({"shape": "rod", "speed": 0.6, "t_obs": 2.0, "offset_y": 0.0})
>>> d["seen"]["kind"], d["apparent"].vertices.shape      # a polyline of 101 points
('lines', (101, 3))
"""

__all__ = [
    "BORN_RIGID_DEFAULTS",
    "CAMERA_DEFAULTS",
    "CAMERA_EFFECTS",
    "CAMERA_TEXTURES",
    "DOPPLER_DEFAULTS",
    "LIGHTCONE_DEFAULTS",
    "SHAPES",
    "SHAPE_DEFAULTS",
    "body_mesh",
    "camera_emission",
    "camera_fov",
    "inertial_motion",
    "merge_params",
    "update_born_rigid",
    "update_camera",
    "update_doppler",
    "update_lightcone",
    "update_shape",
]

import numpy as np

from .. import shapes
from ..born_rigid import BornRigid
from ..errors import RelativityError
from ..motion import Inertial

#: Bodies offered by the shape menus (proper sizes scale with ``size``).
SHAPES = ("sphere", "cube", "icosahedron", "torus", "cone", "rod", "vertical line", "circle",
          "point")

SHAPE_DEFAULTS = {
    "shape": "sphere", "size": 1.0, "resolution": 24, "motion": "inertial",
    "speed": 0.9, "azimuth": 0.0, "elevation": 0.0,
    "offset_x": 0.0, "offset_y": 3.0, "offset_z": 0.0,
    "alpha": 0.5, "v0": 0.0,
    "t_obs": 0.0, "seen": True, "measured": True, "doppler": False, "lambda_source": 580.0,
}

LIGHTCONE_DEFAULTS = {
    "shape": "vertical line", "size": 1.0, "motion": "inertial", "speed": 0.5,
    "azimuth": 0.0, "alpha": 0.5, "v0": 0.0, "offset_x": 0.0, "offset_y": 0.0, "t_obs": 1.0,
    "cone": True, "rays": True, "projection": True, "horizon": True,
}

DOPPLER_DEFAULTS = {
    "shape": "sphere", "size": 1.0, "resolution": 32, "speed": 0.5, "azimuth": 0.0,
    "elevation": 0.0, "offset_x": 0.0, "offset_y": 2.0, "offset_z": 0.0, "t_obs": -3.0,
    "lambda_source": 580.0, "searchlight": False,
}

CAMERA_DEFAULTS = {
    "shape": "sphere", "size": 1.0, "resolution": 24, "speed": 0.8, "azimuth": 0.0,
    "elevation": 0.0, "offset_x": 0.0, "offset_y": 5.0, "offset_z": 0.0, "t_obs": 0.0,
    "projection": "angular", "texture": "auto", "effects": "geometry", "silhouette": True,
    "image_size": 256, "exposure": None,
}
#: Surface patterns of the camera explorer ("auto": a globe for a sphere, else a checker).
CAMERA_TEXTURES = ("auto", "checker", "latlong", "solid")
#: Effects of the camera explorer (:func:`relcourse.render.render`).
CAMERA_EFFECTS = ("geometry", "doppler", "all")
# The camera explorer's bodies are lit by D65 in their rest frame from the observer's side
# (-y) and above, so that their faces read at a glance.
_CAMERA_LIGHT = {"light": (-0.35, -1.0, 0.55), "ambient": 0.45}


def camera_emission():
    """The camera explorer's emission: a D65-lit surface (:class:`relcourse.render.Reflectance`)."""
    from .. import render as rr

    return rr.Reflectance(**_CAMERA_LIGHT)

BORN_RIGID_DEFAULTS = {
    "alpha": 0.5, "v0": 0.0, "length": 2.0, "offset_y": 0.0, "t_obs": 1.0,
    "seen": True, "measured": True, "horizon": True,
}


def merge_params(defaults, params):
    """``defaults`` updated by ``params``; unknown keys raise ValueError.

    Examples
    --------
    >>> from relcourse.widgets.updates import merge_params
    >>> merge_params({"a": 1, "b": 2}, {"b": 3})
    {'a': 1, 'b': 3}
    """
    p = dict(defaults)
    if params:
        unknown = sorted(set(params) - set(defaults))
        if unknown:
            raise ValueError(
                f"params: unknown key(s) {unknown}; allowed: {sorted(defaults)}"
            )
        p.update(params)
    return p


def _finite(name, value):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be a number; got {value!r}") from None
    if not np.isfinite(v):
        raise RelativityError(f"{name}: must be finite; got {v!r}")
    return v


def _positive(name, value):
    v = _finite(name, value)
    if not v > 0:
        raise ValueError(f"{name}: must be > 0; got {v!r}")
    return v


def inertial_motion(p):
    r"""The :class:`~relcourse.Inertial` motion of the slider values.

    ``speed`` in [0, 1) along the direction (azimuth from +x in the x-y plane, elevation
    above it, in degrees); reference point at ``(offset_x, offset_y, offset_z)`` at t = 0.

    .. math:: \boldsymbol\beta = \beta(\cos e\cos a, \cos e\sin a, \sin e)

    Examples
    --------
    >>> from relcourse.widgets import inertial_motion
    >>> inertial_motion({"speed": 0.5, "azimuth": 90.0, "offset_x": 1.0}).beta.round(12)
    array([0. , 0.5, 0. ])
    """
    b = _finite("speed", p.get("speed", 0.0))
    if not 0 <= b < 1:
        raise RelativityError(f"speed: must be in [0, 1) (c = 1); got {b!r}")
    az = np.radians(_finite("azimuth", p.get("azimuth", 0.0)))
    el = np.radians(_finite("elevation", p.get("elevation", 0.0)))
    beta = b * np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
    a = [_finite(k, p.get(k, 0.0)) for k in ("offset_x", "offset_y", "offset_z")]
    return Inertial(beta, a=a)


def body_mesh(shape, size=1.0, resolution=24):
    """The rest-frame mesh of a menu entry (:data:`SHAPES`), scaled by ``size``.

    Examples
    --------
    >>> from relcourse.widgets import body_mesh
    >>> float(body_mesh("cube", 2.0).vertices.max())
    1.0
    """
    s = _positive("size", size)
    n = int(resolution)
    if n < 4:
        raise ValueError(f"resolution: must be >= 4; got {resolution!r}")
    if shape == "sphere":
        return shapes.sphere(radius=s, n_theta=n, n_phi=n)
    if shape == "cube":
        return shapes.cube(side=s, subdivisions=max(1, n // 4))
    if shape == "icosahedron":
        return shapes.icosahedron(edge_length=s, subdivisions=max(0, n // 8))
    if shape == "torus":
        return shapes.torus(major=s, minor=0.35 * s, n_u=n, n_v=max(8, n // 2))
    if shape == "cone":
        return shapes.cone(radius=s, height=2 * s, n_u=n, n_v=max(4, n // 4))
    if shape == "rod":
        return shapes.line_segment([-s, 0, 0], [s, 0, 0])
    if shape == "vertical line":
        return shapes.line_segment([0, -s, 0], [0, s, 0])
    if shape == "circle":
        return shapes.circle(radius=s, n=4 * n)
    if shape == "point":
        return shapes.Mesh(np.zeros((1, 3)), name="point")
    raise ValueError(f"shape: must be one of {SHAPES}; got {shape!r}")


def _kind(mesh):
    if mesh.n_faces:
        return "mesh"
    if mesh.n_edges:
        return "lines"
    return "points"


def _geometry(points, mesh):
    """Drawable geometry: compacted visible mesh, NaN-gapped edge polyline, or points."""
    from ..plotting._common import compact_mesh, polylines

    pts = np.asarray(points, dtype=float)
    kind = _kind(mesh)
    if kind == "mesh":
        v, f, ok = compact_mesh(pts, mesh.faces)
        return {"kind": kind, "vertices": v, "faces": f, "kept": ok}
    if kind == "lines":
        return {"kind": kind, "vertices": polylines(pts, mesh.edges), "faces": None,
                "kept": None}
    return {"kind": kind, "vertices": pts, "faces": None, "kept": None}


def _shape_motion(p, mesh):
    if p["motion"] == "inertial":
        return inertial_motion(p)
    if p["motion"] == "born rigid":
        x0 = [_finite(k, p[k]) for k in ("offset_x", "offset_y", "offset_z")]
        m = BornRigid(_finite("alpha", p["alpha"]), v0=_finite("v0", p["v0"]), x0=x0)
        m.check_points(mesh.vertices)        # the rigid-length limit, with a clear message
        return m
    raise ValueError(f"motion: must be 'inertial' or 'born rigid'; got {p['motion']!r}")


def update_shape(params=None, mesh=None):
    r"""Apparent (seen) and measured shape of a body for one set of slider values.

    .. math:: \mathbf x_{seen} = \mathbf x(t_{em}),\quad t_{obs} - t_{em} = |\mathbf x(t_{em})|;
              \qquad \mathbf x_{measured} = \mathbf x(t_{obs})

    Parameters
    ----------
    params : dict, optional
        Keys of :data:`SHAPE_DEFAULTS`: ``shape``, ``size`` (light-seconds),
        ``resolution``, ``motion`` ("inertial" or "born rigid"), ``speed`` (c),
        ``azimuth``/``elevation`` (deg), ``offset_x/y/z`` (light-seconds; the reference
        point at t = 0), ``alpha`` (1/s), ``v0`` (c), ``t_obs`` (s), toggles ``seen``,
        ``measured``, ``doppler`` and ``lambda_source`` (nm).
    mesh : relcourse.shapes.Mesh, optional
        A custom body (then ``shape`` and ``resolution`` are ignored; ``size`` scales it).

    Returns
    -------
    dict
        ``seen`` and ``measured``: geometry dicts (``kind`` "mesh" | "lines" | "points",
        ``vertices``, ``faces``); ``colors`` (hex per seen vertex, or None);
        ``apparent`` (the :class:`~relcourse.ApparentMesh`), ``motion``, ``mesh``,
        ``n_visible``, ``title``, ``status``.

    Notes
    -----
    The paper's eq. (10) (inertial) and section 3 (Born-rigid), one call to
    :func:`relcourse.apparent`.

    Examples
    --------
    >>> import numpy as np, relcourse as rc
    >>> from relcourse.widgets import update_shape, body_mesh
    >>> d = update_shape({"speed": 0.9, "t_obs": 5.0, "resolution": 8})
    >>> m = rc.Inertial([0.9, 0, 0], a=[0, 3, 0])
    >>> bool(np.allclose(d["seen"]["vertices"],
    ...                  rc.apparent(body_mesh("sphere", 1.0, 8), m, 5.0).vertices))
    True
    """
    p = merge_params(SHAPE_DEFAULTS, params)
    if mesh is None:
        body = body_mesh(p["shape"], p["size"], p["resolution"])
    else:
        body = mesh.scaled(_positive("size", p["size"])) if p["size"] != 1 else mesh
    motion = _shape_motion(p, body)
    t = _finite("t_obs", p["t_obs"])
    from ..shapes import apparent

    am = apparent(body, motion, t)
    seen = _geometry(am.vertices, body)
    measured = _geometry(motion.position(body.vertices, t), body)
    colors = None
    if p["doppler"]:
        from ..plotting._colour import rgb_strings
        from ..plotting.doppler_map import doppler_colors

        c = rgb_strings(doppler_colors(am.doppler, _positive("lambda_source",
                                                             p["lambda_source"])).rgb)
        colors = c[seen["kept"]] if seen["kept"] is not None else c
    n_vis = int(np.count_nonzero(am.visible))
    status = f"{n_vis} of {body.n_vertices} points visible"
    if n_vis == 0:
        fv = float(np.min(motion.first_visible(body.vertices)))
        status = f"nothing visible yet: the body first appears for t_obs > {fv:.4g} s"
    if p["motion"] == "inertial":
        what = f"|β| = {np.linalg.norm(motion.beta):.3g}"
    else:
        what = f"α = {motion.alpha:.3g}, v0 = {motion.v0:.3g}"
    return {
        "seen": seen, "measured": measured, "colors": colors, "apparent": am,
        "motion": motion, "mesh": body, "n_visible": n_vis, "status": status,
        "title": f"{body.name or 'body'} seen at t_obs = {t:.3g} s ({what})",
    }


def update_lightcone(params=None):
    """Light-cone diagram data for one slider position (inertial or Born-rigid body).

    Parameters
    ----------
    params : dict, optional
        Keys of :data:`LIGHTCONE_DEFAULTS`: ``shape`` (point, vertical line, rod,
        circle), ``size`` (light-s), ``motion`` ("inertial" / "born rigid"), ``speed``
        (c), ``azimuth`` (deg), ``alpha`` (1/s), ``v0`` (c), ``offset_x``/``offset_y``
        (light-s), ``t_obs`` (s), toggles ``cone``, ``rays``, ``projection``,
        ``horizon``.

    Returns
    -------
    dict
        ``figure`` (a ``go.Figure`` from :func:`relcourse.plotting.lightcone_diagram`,
        always with a past-horizon trace, empty for inertial motion), ``event``
        (the :class:`~relcourse.EmissionEvent` of the body points), ``motion``, ``mesh``.

    Notes
    -----
    The paper's figs. 1-4 (inertial) and 27, 34 (Born-rigid).

    Examples
    --------
    >>> from relcourse.widgets import update_lightcone
    >>> d = update_lightcone({"shape": "point", "speed": 0.5, "t_obs": 1.0})
    >>> round(float(d["event"].t_em[0]), 12)                 # fig. 2: 2/3
    0.666666666667
    """
    import plotly.graph_objects as go

    from ..appearance import emission_event
    from ..plotting.lightcone import HORIZON_NAME, lightcone_diagram

    p = merge_params(LIGHTCONE_DEFAULTS, params)
    if p["shape"] not in ("point", "vertical line", "rod", "circle"):
        raise ValueError(
            f"shape: must be 'point', 'vertical line', 'rod' or 'circle'; got {p['shape']!r}"
        )
    body = body_mesh(p["shape"], p["size"], 16)
    q = dict(p, offset_z=0.0, elevation=0.0)
    motion = _shape_motion(q, body)
    t = _finite("t_obs", p["t_obs"])
    ev = emission_event(motion, body.vertices, t)
    t_lo = min(-1.0, t - 6.0)
    fin = ev.t_em[np.isfinite(ev.t_em)]
    if fin.size:
        t_lo = min(t_lo, float(fin.min()) - 0.5)
    fig = lightcone_diagram(motion, body, t, t_range=(t_lo, max(t, 0.0) + 1.0),
                            cone=True, rays=True, projection=True, horizon=True,
                            max_worldlines=9)
    if not any(tr.name == HORIZON_NAME for tr in fig.data):
        fig.add_trace(go.Surface(x=[[0.0, 0.0]], y=[[0.0, 0.0]], z=[[0.0, 0.0]],
                                 name=HORIZON_NAME, showscale=False, visible=False))
    vis = {"past light cone": p["cone"], "light rays": p["rays"],
           "apparent shape": p["projection"],
           HORIZON_NAME: p["horizon"] and p["motion"] == "born rigid"}
    for tr in fig.data:
        if tr.name in vis:
            tr.visible = bool(vis[tr.name])
    return {"figure": fig, "event": ev, "motion": motion, "mesh": body}


def update_doppler(params=None):
    r"""Doppler-colour data of a sphere (or any menu body) at one slider position.

    .. math:: \lambda_r = \lambda_s / D

    Returns
    -------
    dict
        ``geometry`` (compacted visible mesh), ``colors`` (hex per drawn vertex),
        ``wavelength`` (nm per drawn vertex), ``brightness``, ``apparent``, ``title``.

    Examples
    --------
    >>> import relcourse as rc
    >>> from relcourse.widgets import update_doppler
    >>> from relcourse.plotting._colour import rgb_strings
    >>> d = update_doppler({"speed": 0.0, "lambda_source": 580.0, "resolution": 8})
    >>> set(d["colors"]) == set(rgb_strings(rc.wavelength_to_srgb([580.0])))   # at rest
    True
    """
    from ..plotting._colour import rgb_strings
    from ..plotting.doppler_map import doppler_colors
    from ..shapes import apparent

    p = merge_params(DOPPLER_DEFAULTS, params)
    body = body_mesh(p["shape"], p["size"], p["resolution"])
    if not body.n_faces:
        raise ValueError(f"shape: the Doppler map needs a surface; got {p['shape']!r}")
    motion = inertial_motion(p)
    t = _finite("t_obs", p["t_obs"])
    lam = _positive("lambda_source", p["lambda_source"])
    am = apparent(body, motion, t)
    geo = _geometry(am.vertices, body)
    dc = doppler_colors(am.doppler, lam, searchlight=bool(p["searchlight"]))
    kept = geo["kept"]
    return {
        "geometry": geo, "colors": rgb_strings(dc.rgb)[kept], "wavelength": dc.wavelength[kept],
        "brightness": dc.brightness[kept], "apparent": am, "motion": motion,
        "title": f"Received colour of {lam:g} nm light at t_obs = {t:.3g} s "
                 f"(|β| = {np.linalg.norm(motion.beta):.3g})",
    }


def camera_fov(shape, size, distance):
    r"""The camera explorer's field of view (degrees): 1.5 times the angular diameter
    :math:`2\arcsin(r/d)` of a body of bounding radius :math:`r` at its distance :math:`d`
    at lab time 0, the largest it can look (at most 150 deg). It changes with the size and
    distance sliders only, so moving ``t_obs`` shows the body grow and shrink on a fixed
    scale.

    Examples
    --------
    >>> from relcourse.widgets.updates import camera_fov
    >>> round(camera_fov("sphere", 1.0, 5.0), 2)               # 3 arcsin(1/5)
    34.61
    """
    r = {"sphere": 1.0, "cube": np.sqrt(3) / 2, "icosahedron": 0.96, "torus": 1.35,
         "cone": np.sqrt(2)}.get(shape, 1.0) * float(size)
    d = float(distance)
    if not d > r:
        return 150.0
    return float(np.clip(3.0 * np.degrees(np.arcsin(r / d)), 1.0, 150.0))


def update_camera(params=None):
    r"""The ray-traced camera image (:func:`relcourse.plotting.camera_image`) at one slider
    position.

    Every pixel is exact (:func:`relcourse.render.render`): the light-travel delay, the
    aberration and, with ``effects``, the Doppler colour :math:`D^5 L'_\lambda(\lambda D)`
    and the searchlight brightness. The camera at the origin looks at the body (the fitted
    circle's axis with ``silhouette``, else the visible body's mean direction) with the
    field of view :func:`camera_fov`, on an ``image_size`` x ``image_size`` image.

    Parameters
    ----------
    params : dict, optional
        Keys of :data:`CAMERA_DEFAULTS`: ``texture`` one of :data:`CAMERA_TEXTURES`,
        ``effects`` one of :data:`CAMERA_EFFECTS`, ``exposure`` a float (one for every
        slider position) or None.

    Returns
    -------
    dict
        ``image`` (:class:`~relcourse.plotting.camera.CameraImage`), ``motion``, ``mesh``,
        ``title``, ``status`` (the Doppler range and the fitted circle).

    Examples
    --------
    >>> from relcourse.widgets import update_camera
    >>> d = update_camera({"resolution": 8, "image_size": 32})
    >>> d["image"].circle_fit[2] < 1e-9               # Penrose: the outline is a circle
    True
    >>> d["image"].rgb.shape
    (32, 32, 3)
    """
    from ..plotting.camera import camera_image

    p = merge_params(CAMERA_DEFAULTS, params)
    body = body_mesh(p["shape"], p["size"], p["resolution"])
    if not body.n_faces:
        raise ValueError(f"shape: the camera view needs a surface; got {p['shape']!r}")
    if p["texture"] not in CAMERA_TEXTURES:
        raise ValueError(f"texture: must be one of {CAMERA_TEXTURES}; got {p['texture']!r}")
    if p["effects"] not in CAMERA_EFFECTS:
        raise ValueError(f"effects: must be one of {CAMERA_EFFECTS}; got {p['effects']!r}")
    n = int(p["image_size"])
    if n != p["image_size"] or not 16 <= n <= 1024:
        raise ValueError(f"image_size: must be an integer from 16 to 1024; got "
                         f"{p['image_size']!r}")
    motion = inertial_motion(p)
    t = _finite("t_obs", p["t_obs"])
    distance = float(np.linalg.norm(motion.a)) or 1.0
    img = camera_image(body, motion, t, projection=p["projection"],
                       silhouette=bool(p["silhouette"]),
                       texture=None if p["texture"] == "auto" else p["texture"],
                       effects=p["effects"], size=(n, n), exposure=p["exposure"],
                       emission=camera_emission(),
                       fov_deg=camera_fov(p["shape"], p["size"], distance))
    parts = []
    h = img.image.hit
    if h.any():
        D = img.image.doppler[h]
        parts.append(f"Doppler factor D from {D.min():.3g} to {D.max():.3g}")
    if img.circle_fit is not None:
        parts.append(f"fitted circle: angular radius {np.degrees(img.circle_fit[1]):.4g} deg, "
                     f"largest deviation {np.degrees(img.circle_fit[2]):.2e} deg")
    what = {"geometry": "light delay + aberration", "doppler": "+ Doppler colour",
            "all": "+ Doppler colour + searchlight"}[p["effects"]]
    return {"image": img, "motion": motion, "mesh": body, "status": "; ".join(parts),
            "title": f"Camera at the origin, t_obs = {t:.3g} s ({what})"}


def update_born_rigid(params=None):
    r"""A Born-rigid rod along x: worldlines, light cone, seen and measured rod.

    The rod's reference point (proper acceleration ``alpha``, x-velocity ``v0`` at t = 0,
    at ``(0, offset_y, 0)``) is its midpoint; its proper ``length`` must stay below the
    rigid limit :math:`2/\alpha` (the rear end needs :math:`1 + \alpha l > 0`).

    Returns
    -------
    dict
        ``t``, ``worldlines`` (3, T) x of rear, middle, front; ``event`` (EmissionEvent
        of the three points at ``t_obs``); ``seen`` (3, 3) apparent positions (NaN if not
        visible); ``measured`` (3, 3) lab positions at ``t_obs``; ``pivot``;
        ``threshold`` (first visible t_obs); ``visible``; ``cone`` (x, t of the light
        cone); ``horizon`` (x, t of the two null lines through the pivot); ``title``,
        ``status``.

    Examples
    --------
    >>> from relcourse.widgets import update_born_rigid
    >>> d = update_born_rigid({"alpha": 0.5, "t_obs": 2.0, "length": 0.0})
    >>> round(float(d["seen"][1, 0]), 12)              # eq. (38): 4 * 0.5 / (2 + 2)
    0.5
    """
    from ..appearance import emission_event

    p = merge_params(BORN_RIGID_DEFAULTS, params)
    alpha = _finite("alpha", p["alpha"])
    L = _finite("length", p["length"])
    if L < 0:
        raise ValueError(f"length: must be >= 0; got {L!r}")
    motion = BornRigid(alpha, v0=_finite("v0", p["v0"]),
                       x0=(0.0, _finite("offset_y", p["offset_y"]), 0.0))
    xp = np.array([[-L / 2, 0.0, 0.0], [0.0, 0.0, 0.0], [L / 2, 0.0, 0.0]])
    try:
        motion.check_points(xp)               # the core's rigid limit 1 + alpha*l > 0
    except RelativityError as err:
        raise RelativityError(
            f"length: a Born-rigid rod whose midpoint accelerates at alpha = {alpha:g} must "
            f"be shorter than 2/alpha = {2 / alpha:.6g} light-seconds; got {L:g} ({err})"
        ) from None
    t_obs = _finite("t_obs", p["t_obs"])
    thr = float(np.min(motion.first_visible(xp)))
    ev = emission_event(motion, xp, t_obs)
    lo = min(t_obs, thr) - 4.0
    hi = max(t_obs, 0.0) + 3.0
    ts = np.linspace(lo, hi, 241)
    wl = motion.position(xp[:, None, :], ts[None, :])[..., 0]
    t_p, x_p = motion.pivot
    reach = t_obs - lo
    big = 2 * (abs(hi - lo) + abs(x_p) + abs(t_p) + 10)
    horizon = (np.array([x_p + big, x_p, x_p + big]), np.array([t_p + big, t_p, t_p - big]))
    vis = bool(ev.visible.all())
    status = (f"rod visible (t_obs > {thr:.4g} s)" if vis else
              f"not visible yet: the whole rod appears at once for t_obs > {thr:.4g} s")
    return {
        "t": ts, "worldlines": wl, "event": ev, "seen": np.asarray(ev.x_em),
        "measured": motion.position(xp, t_obs), "pivot": (t_p, x_p), "threshold": thr,
        "visible": vis, "cone": (np.array([-reach, 0.0, reach]), np.array([lo, t_obs, lo])),
        "horizon": horizon, "motion": motion, "t_obs": t_obs, "status": status,
        "title": (f"Born-rigid rod, α = {alpha:.3g} /s, v0 = {motion.v0:.3g}, "
                  f"length {L:.3g} light-s, t_obs = {t_obs:.3g} s"),
    }
