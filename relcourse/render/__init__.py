r"""relcourse.render: exact ray-traced camera images of moving bodies.

A camera at the observation event records, in each pixel, the light that arrives along
that pixel's past null ray. For an inertial body the ray is transformed into the body's
rest frame, where an ordinary BVH ray cast (trimesh's embree engine) finds the proper hit
point; for a Born-rigid body the ray, a circle in the body's Rindler coordinates, is
straightened by a lifting and cast against thin prisms that contain the lifted triangles,
then solved exactly. The received colour is the Doppler-shifted, searchlight-brightened
rest-frame spectrum, integrated against the CIE 1931 functions.

Modules: :mod:`~relcourse.render.camera_rays` (pixel rays, aberration, the boost into a
rest frame), :mod:`~relcourse.render.intersections` (inertial and Born-rigid hits),
:mod:`~relcourse.render.spectra` (emission, colour, exposure), :mod:`~relcourse.render.textures`,
:mod:`~relcourse.render.image` (:func:`render`, the image result, :func:`triptych`),
:mod:`~relcourse.render.terrell` (:func:`terrell_views`: the Terrell rotation's four images).

Layer: render sits above the physics core (which never imports it) and below plotting,
widgets and the CLI.

>>> import relcourse as rc
>>> from relcourse import render as rr, shapes
>>> body = rr.Body(shapes.cube(1.0), rc.Inertial([0.9, 0, 0], a=[0, 5, 0]),
...                texture=rr.checker(0.25), emission=rr.Reflectance())
>>> img = rr.render([body], rc.PinholeCamera([0, 1, 0], fov_deg=50), 0.0, size=(24, 16))
>>> img.rgb.shape, img.effects
((16, 24, 3), 'all')
"""

__all__ = [
    "AngularCamera",
    "Blackbody",
    "Body",
    "Monochromatic",
    "Reflectance",
    "RenderedImage",
    "TerrellViews",
    "Triptych",
    "camera_rays",
    "checker",
    "face_colours",
    "image",
    "image_texture",
    "intersections",
    "latlong",
    "render",
    "solid",
    "spectra",
    "terrell",
    "terrell_views",
    "textures",
    "triptych",
]

from . import camera_rays, image, intersections, spectra, terrell, textures
from .camera_rays import AngularCamera
from .image import RenderedImage, Triptych, render, triptych
from .intersections import Body
from .spectra import Blackbody, Monochromatic, Reflectance
from .terrell import TerrellViews, terrell_views
from .textures import checker, face_colours, image_texture, latlong, solid
