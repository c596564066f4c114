"""Figures of relcourse (matplotlib and plotly): they draw core results, never derive them."""

__all__ = [
    "animate",
    "apparent_length_curve",
    "apparent_speed_curve",
    "book_mode",
    "camera_frames",
    "camera_image",
    "camera_view",
    "doppler_colors",
    "doppler_map",
    "iter_frames",
    "lightcone_diagram",
    "line_images",
    "minkowski_diagram",
    "notebook_setup",
    "panel_grid",
    "render_frames",
    "snapshot_drawer",
    "snapshots",
    "use_book_renderer",
    "wavelength_curve",
]

from ._style import panel_grid
from .animation import animate, iter_frames, render_frames, snapshot_drawer
from .camera import camera_frames, camera_image, camera_view
from .curves import apparent_length_curve, apparent_speed_curve, wavelength_curve
from .doppler_map import doppler_colors, doppler_map
from .lightcone import lightcone_diagram
from .line_images import line_images
from .minkowski import minkowski_diagram
from .renderers import book_mode, notebook_setup, use_book_renderer
from .snapshots import snapshots
