"""Interactive explorers (ipywidgets + one plotly FigureWidget each) and their pure updates.

>>> from relcourse import widgets
>>> d = widgets.update_shape({"shape": "point", "speed": 0.5, "t_obs": 1.0, "offset_y": 0.0})
>>> d["seen"]["vertices"].round(12).tolist()                  # fig. 2: x_app = 1/3
[[0.333333333333, 0.0, 0.0]]

``explore_*()`` return an :class:`Explorer` in a live kernel, and a :class:`StaticView` of
the default state in the static book (``RELCOURSE_BOOK=1``).
"""

__all__ = [
    "BORN_RIGID_DEFAULTS",
    "CAMERA_DEFAULTS",
    "DOPPLER_DEFAULTS",
    "LIGHTCONE_DEFAULTS",
    "SHAPES",
    "SHAPE_DEFAULTS",
    "Explorer",
    "StaticView",
    "body_mesh",
    "explore_born_rigid",
    "explore_camera",
    "explore_doppler",
    "explore_lightcone",
    "explore_shape",
    "inertial_motion",
    "measure_camera_latency",
    "measure_step_latency",
    "update_born_rigid",
    "update_camera",
    "update_doppler",
    "update_lightcone",
    "update_shape",
]

from ._static import StaticView
from .explore import (
    Explorer,
    explore_born_rigid,
    explore_camera,
    explore_doppler,
    explore_lightcone,
    explore_shape,
)
from .latency import measure_camera_latency, measure_step_latency
from .updates import (
    BORN_RIGID_DEFAULTS,
    CAMERA_DEFAULTS,
    DOPPLER_DEFAULTS,
    LIGHTCONE_DEFAULTS,
    SHAPE_DEFAULTS,
    SHAPES,
    body_mesh,
    inertial_motion,
    update_born_rigid,
    update_camera,
    update_doppler,
    update_lightcone,
    update_shape,
)
