"""Latency of one slider step of :func:`relcourse.widgets.explore_shape` and
:func:`relcourse.widgets.explore_camera`, without a browser.

A step is what happens in the kernel when the ``t_obs`` slider moves: the pure update
(:func:`relcourse.widgets.update_shape`, i.e. :func:`relcourse.apparent` of every vertex)
plus the in-place ``FigureWidget`` update (``batch_update``: plotly validation, the
restyle message, its widget-state serialisation). Outside a kernel the widget's comm is a
dummy that drops messages unserialised; :func:`measure_step_latency` installs one that
JSON-encodes each message as jupyter_client's session would, so the figure includes the
cost of building the bytes sent to the browser (not the network or the browser's drawing).
"""

__all__ = ["measure_camera_latency", "measure_step_latency"]

import json
import time

import numpy as np


def _recording_comm():
    from comm.base_comm import BaseComm
    from jupyter_client.jsonutil import json_default

    class RecordingComm(BaseComm):
        """A comm that serialises every message (JSON + binary buffers) and counts bytes."""

        def __init__(self, **kw):
            self.bytes_sent = 0
            self.messages = 0
            super().__init__(**kw)

        def publish_msg(self, msg_type, data=None, metadata=None, buffers=None, **keys):
            text = json.dumps(data, default=json_default)
            self.bytes_sent += len(text) + sum(memoryview(b).nbytes for b in (buffers or []))
            self.messages += 1

        def close(self, *args, **kwargs):   # not registered with a kernel
            self._closed = True

    return RecordingComm(target_name="jupyter.widget", primary=False, comm_id="relcourse-bench")


def measure_step_latency(n=64, repeats=20, details=False):
    r"""Seconds per slider step of ``explore_shape`` for an n x n sphere.

    Builds the explorer for a sphere with ``n`` segments in theta and in phi
    ((n + 1)^2 vertices, 2 n (n - 1) triangles; speed 0.9, seen and measured shapes drawn)
    and moves its ``t_obs`` slider ``repeats`` times; each step runs the core
    (:func:`relcourse.apparent`) and updates the one ``FigureWidget`` in place.

    Parameters
    ----------
    n : int
        Sphere resolution (the benchmark uses 64).
    repeats : int
        Number of slider steps (the median is reported).
    details : bool
        Return a dict with the median step, the compute-only median, the widget-update
        median, bytes per step and the number of vertices, instead of one number.

    Returns
    -------
    float or dict
        Median seconds per step (goal: <= 0.020 for n = 64).

    Examples
    --------
    >>> from relcourse.widgets import measure_step_latency
    >>> measure_step_latency(n=8, repeats=3) < 1.0
    True
    """
    from . import updates as U
    from ._figure import record_messages
    from .explore import Explorer, explore_shape

    n = int(n)
    repeats = int(repeats)
    if n < 4 or repeats < 1:
        raise ValueError(f"n: must be >= 4 and repeats >= 1; got n={n}, repeats={repeats}")
    from ..plotting.renderers import book_mode

    if book_mode():
        raise RuntimeError("measure_step_latency: unset RELCOURSE_BOOK (static book mode)")
    ex = explore_shape(resolution=n, speed=0.9, t_obs=-3.0)
    assert isinstance(ex, Explorer)
    comm = _recording_comm()
    record_messages(ex.figure, comm)         # as to a browser whose figure listens
    slider = ex.controls["t_obs"]
    values = np.linspace(-3.0, 3.0, repeats + 1)[1:]
    steps, compute, update = [], [], []
    params = ex.params()
    mesh = ex.data["mesh"]
    for v in values:
        t0 = time.perf_counter()
        slider.value = float(v)          # observer -> update_shape -> batch_update
        steps.append(time.perf_counter() - t0)
    sent, n_msg = comm.bytes_sent, comm.messages
    for v in values:
        params["t_obs"] = float(v)
        t0 = time.perf_counter()
        data = U.update_shape(params)
        compute.append(time.perf_counter() - t0)
        data["params"] = params
        t0 = time.perf_counter()
        with ex.figure.batch_update():
            ex._apply(ex.figure, data)
        update.append(time.perf_counter() - t0)
    if ex.n_updates < repeats:
        raise RuntimeError("measure_step_latency: the slider did not trigger the updates")
    med = float(np.median(steps))
    if not details:
        return med
    return {
        "step_s": med, "compute_s": float(np.median(compute)),
        "widget_update_s": float(np.median(update)),
        "bytes_per_step": sent / repeats, "messages_per_step": n_msg / repeats,
        "n_vertices": int(mesh.n_vertices),
        "n_faces": int(mesh.n_faces),
    }


def measure_camera_latency(size=256, repeats=10, details=False):
    r"""Seconds per ``t_obs`` slider step of ``explore_camera`` at ``size`` x ``size`` pixels.

    A step ray-traces the default body (a 24 x 24 sphere with a globe's texture moving at
    0.8c, its silhouette and fitted circle; :func:`relcourse.widgets.update_camera`), puts
    the new picture on the ``FigureWidget`` as a PNG and serialises the message as to a
    listening browser.

    Parameters
    ----------
    size : int
        Image side in pixels (the goal is for 256).
    repeats : int
        Number of slider steps (the median is reported).
    details : bool
        Return a dict with the median step, its compute part (``update_camera``), its
        widget part (PNG, plotly, the message) and the bytes per step.

    Returns
    -------
    float or dict
        Median seconds per step (goal: <= 0.150 for 256 x 256).

    Examples
    --------
    >>> from relcourse.widgets import measure_camera_latency
    >>> measure_camera_latency(size=32, repeats=2) < 5.0
    True
    """
    from ..plotting.renderers import book_mode
    from . import updates as U
    from ._figure import record_messages
    from .explore import Explorer, explore_camera

    size, repeats = int(size), int(repeats)
    if not 16 <= size <= 1024 or repeats < 1:
        raise ValueError(f"size: must be from 16 to 1024 and repeats >= 1; got size={size}, "
                         f"repeats={repeats}")
    if book_mode():
        raise RuntimeError("measure_camera_latency: unset RELCOURSE_BOOK (static book mode)")
    ex = explore_camera(image_size=size, t_obs=-2.0)
    assert isinstance(ex, Explorer)
    comm = _recording_comm()
    record_messages(ex.figure, comm)
    values = np.linspace(-2.0, 2.0, repeats + 1)[1:]
    steps, compute, update = [], [], []
    for v in values:
        t0 = time.perf_counter()
        ex.controls["t_obs"].value = float(v)          # observer -> update_camera -> figure
        steps.append(time.perf_counter() - t0)
    sent = comm.bytes_sent
    if ex.n_updates < repeats:
        raise RuntimeError("measure_camera_latency: the slider did not trigger the updates")
    params = ex.params()
    for v in values:
        params["t_obs"] = float(v)
        t0 = time.perf_counter()
        data = U.update_camera(params)
        compute.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        with ex.figure.batch_update():
            ex._apply(ex.figure, data)
        update.append(time.perf_counter() - t0)
    med = float(np.median(steps))
    if not details:
        return med
    return {"step_s": med, "compute_s": float(np.median(compute)),
            "widget_update_s": float(np.median(update)), "bytes_per_step": sent / repeats,
            "size": size}
