"""The explorers' figure widget: a plotly ``FigureWidget`` that survives a busy browser.

plotly's ``FigureWidget`` (plotly >= 6 is an anywidget) loses an explorer's figure when the
browser is busy, for three reasons that add up:

1. Its constructor opens the widget's comm (``comm_open``, which carries the initial state)
   *before* it sets the traces and the layout; those follow as separate ``update``
   messages (``_widget_data``, ``_widget_layout``).
2. anywidget holds back every message of a model until the model's ES module is imported
   and initialised, and gives up 2 s after the model was created: its ``ready`` promise is
   then rejected and every later message of that model is dropped, for good. Whatever
   keeps the page's main thread busy for about 2 s at that moment does it: plotly's module
   (5 MB, plotly.js included, sent as the ``_esm`` string and imported anew for *every*
   figure), or drawing the previous explorer's WebGL scene in software.
3. plotly's view draws ``_widget_data`` once, when it renders, and ignores later changes.

So the figure is drawn from the initial state, an empty 2D plot with zero traces, and it
never hears the sliders again. :func:`explorer_figure` removes each step:

- the ``comm_open`` message carries the complete figure (the comm is opened only once the
  traces and the layout are set): the first state the browser has is the whole figure;
- the figure's kernel -> browser messages (plotly's ``_py2js_*`` edits) travel on a
  companion plain widget model (:class:`FigureChannel`, no ES module, no deadline);
- the ES module is a small loader (``_figure_loader.js``) that initialises at once,
  imports plotly's module once per page (sent as the binary trait ``_bundle``) and hands
  the figure and the channel's messages to it, in order. When it listens it says so. Edits
  made before any page listens are not queued; a page that starts listening after the
  figure changed (the first one, or one opened later) gets the whole current figure once.

Every message is also made JSON-compliant: plotly sends nested lists (a surface's ``z``,
for one) as plain JSON, where a NaN, which plotly.js reads as a gap, is not allowed (the
kernel then warns "Out of range float values are not JSON compliant" into the notebook).
:func:`json_finite` sends each non-finite number as ``null``, the gap plotly.js draws for
NaN too.

With a plotly whose ``FigureWidget`` is not an anywidget (plotly 5), the plain
``FigureWidget`` is used.
"""

__all__ = ["FigureChannel", "explorer_figure", "json_finite", "plotly_bundle", "record_messages"]

import functools
import hashlib
import math
import threading
from pathlib import Path

import ipywidgets
import traitlets

_LOADER = Path(__file__).with_name("_figure_loader.js")


class FigureChannel(ipywidgets.Widget):
    """The kernel -> browser edits of one explorer figure (a plain widget model, no view).

    Examples
    --------
    >>> from relcourse.widgets._figure import FigureChannel
    >>> FigureChannel()._model_name
    'WidgetModel'
    """


def json_finite(obj):
    """``obj`` with every non-finite float inside its dicts, lists and tuples made None.

    Everything else (buffers, strings, numbers) is returned as it is; containers without a
    non-finite float are returned unchanged (the same object).

    Examples
    --------
    >>> from relcourse.widgets._figure import json_finite
    >>> json_finite({"z": [[1.0, float("nan")], (float("inf"), 2)], "name": "cone"})
    {'z': [[1.0, None], [None, 2]], 'name': 'cone'}
    """
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        new = {k: json_finite(v) for k, v in obj.items()}
        return obj if all(new[k] is v for k, v in obj.items()) else new
    if isinstance(obj, (list, tuple)):
        new = [json_finite(v) for v in obj]
        return obj if all(a is b for a, b in zip(new, obj, strict=True)) else new
    return obj


@functools.cache
def plotly_bundle():
    """plotly's FigureWidget front end (its anywidget ES module) as bytes, and a key for it.

    Returns
    -------
    (bytes, str)
        The module's UTF-8 source and ``"plotly-<version>-<sha256 prefix>"``, under which
        the browser keeps the imported module for every figure of the page.
    """
    import plotly
    import plotly.graph_objects as go

    source = str(go.FigureWidget._esm).encode("utf-8")
    digest = hashlib.sha256(source).hexdigest()[:16]
    return source, f"plotly-{plotly.__version__}-{digest}"


@functools.cache
def _figure_class():
    """The ``FigureWidget`` subclass (built on first use: importing plotly's costs seconds)."""
    import plotly.graph_objects as go

    if not hasattr(go.FigureWidget, "_esm"):        # plotly 5: not an anywidget
        return go.FigureWidget

    class ExplorerFigure(go.FigureWidget):
        """A ``FigureWidget`` whose first message holds the whole figure (see module doc)."""

        _esm = _LOADER.read_text(encoding="utf-8")
        _bundle = traitlets.Bytes(b"").tag(sync=True)
        _bundle_key = traitlets.Unicode("").tag(sync=True)
        _channel = traitlets.Instance(FigureChannel, allow_none=True).tag(
            sync=True, **ipywidgets.widget_serialization)
        _relcourse_complete = False      # True once the traces and the layout are set

        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)        # open() does nothing until ...
            self._relcourse_lock = threading.RLock()
            self._relcourse_listening = False        # a browser's loader has subscribed
            self._relcourse_edited = False           # edits since the initial state
            self._bundle, self._bundle_key = plotly_bundle()
            self._channel = FigureChannel()          # its comm opens before the figure's
            self._relcourse_complete = True          # ... the figure is complete
            self.open()
            self.on_msg(self._relcourse_on_msg)

        def get_state(self, key=None, drop_defaults=False):
            # every message (the comm_open state, each edit) passes here: no NaN in JSON
            return json_finite(super().get_state(key=key, drop_defaults=drop_defaults))

        def open(self):
            if self._relcourse_complete:
                super().open()

        def close(self):
            channel = self._channel
            super().close()
            if channel is not None:
                channel.close()

        def _send(self, msg, buffers=None):
            state = msg.get("state") if msg.get("method") == "update" else None
            if state and all(key.startswith("_py2js_") for key in state):
                with self._relcourse_lock:
                    if any(v is not None for v in state.values()):
                        self._relcourse_edited = True
                    if self._relcourse_listening:
                        self._channel._send(msg, buffers=buffers)
                return                   # nobody listens yet: a resync will carry it
            super()._send(msg, buffers=buffers)

        def _relcourse_on_msg(self, _widget, content, _buffers):
            if not (isinstance(content, dict) and content.get("relcourse") == "listening"):
                return
            # The page started from the initial state: if the figure changed since, it
            # gets (with any other page) the whole current figure once.
            with self._relcourse_lock:
                self._relcourse_listening = True
                if self._relcourse_edited:
                    self._relcourse_resync()

        def _relcourse_resync(self):
            """Send the whole current figure as one ``Plotly.update`` (every trace prop).

            A prop that a trace does not have is sent as None: plotly.js then removes it
            from that trace (an undefined value would leave the key behind, undefined).
            """
            data = self._data
            keys = sorted(set().union(*data) - {"type", "uid"}) if data else []
            style = {k: [d.get(k) for d in data] for k in keys}
            layout = {k: v for k, v in self._layout.items() if k != "template"}
            self._send_update_msg(style, layout, trace_indexes=list(range(len(data))))

    return ExplorerFigure


def explorer_figure(fig):
    """A figure widget of ``fig`` that reaches the browser whole and keeps hearing it.

    Parameters
    ----------
    fig : plotly.graph_objects.Figure
        The complete figure (every trace the explorer will ever update).

    Returns
    -------
    plotly.graph_objects.FigureWidget

    Examples
    --------
    >>> import plotly.graph_objects as go
    >>> from relcourse.widgets._figure import explorer_figure
    >>> fw = explorer_figure(go.Figure(go.Scatter(x=[0, 1], y=[1, 0], name="a")))
    >>> isinstance(fw, go.FigureWidget), [t.name for t in fw.data]
    (True, ['a'])
    """
    return _figure_class()(fig)


def record_messages(fw, comm):
    """Send ``fw``'s messages, its channel's included, to ``comm`` as to a listening browser.

    For measurements without a browser (:func:`relcourse.widgets.measure_step_latency`).
    """
    fw.comm = comm
    channel = getattr(fw, "_channel", None)
    if channel is not None:
        channel.comm = comm
        with fw._relcourse_lock:
            fw._relcourse_listening = True
