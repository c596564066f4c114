"""Plotly renderer set-up for the static book, switched on explicitly, never at import.

In a live kernel plotly's default (mimetype) renderer is right: JupyterLab draws the
figure. The static book (Jupyter Book 1 / myst-nb) skips that mimetype, and the
``notebook_connected`` renderer fetches plotly.js from a CDN (blank offline). The recipe
: keep the mimetype output for JupyterLab and add an HTML
output that does *not* embed plotly.js; the book build copies plotly's own
``plotly.min.js`` into ``_static/`` and loads it on every page.

Every notebook calls :func:`notebook_setup` once in its import cell; it turns the book
renderer on only when the book build sets ``RELCOURSE_BOOK=1``.
"""

__all__ = [
    "BOOK_RENDERER",
    "book_mode",
    "notebook_setup",
    "use_book_renderer",
]

import os

#: Name under which :func:`use_book_renderer` registers its HTML renderer.
BOOK_RENDERER = "relcourse_book"


def book_mode():
    """True when the book build is running (environment variable ``RELCOURSE_BOOK=1``).

    Examples
    --------
    >>> import os, relcourse.plotting as rcp
    >>> rcp.book_mode() == (os.environ.get("RELCOURSE_BOOK") == "1")
    True
    """
    return os.environ.get("RELCOURSE_BOOK") == "1"


def _book_html_renderer():
    from plotly.io import to_html
    from plotly.io._base_renderers import HtmlRenderer

    class BookHtmlRenderer(HtmlRenderer):
        """HTML output without plotly.js and without a MathJax CDN script."""

        def to_mimebundle(self, fig_dict):
            html = to_html(
                fig_dict, config=self.config, auto_play=self.auto_play,
                include_plotlyjs=False, include_mathjax=False, full_html=False,
                default_width="100%", default_height=525, validate=False,
            )
            return {"text/html": html}

    return BookHtmlRenderer(connected=False, full_html=False, include_plotlyjs=False)


def use_book_renderer():
    """Render plotly figures as mimetype (for JupyterLab) plus HTML without plotly.js.

    Registers the renderer ``"relcourse_book"`` and sets
    ``plotly.io.renderers.default = "plotly_mimetype+relcourse_book"``. The page must load
    plotly.js itself (the book lists ``_static/plotly.min.js`` in ``html_js_files``).

    Returns
    -------
    str
        The new default renderer string.

    Notes
    -----
    ``plotly.io._base_renderers.HtmlRenderer(include_plotlyjs=False)`` is the route
    that works offline (checked by the book build); MathJax is not requested from a CDN either.

    Examples
    --------
    >>> import plotly.io as pio, relcourse.plotting as rcp
    >>> old = pio.renderers.default
    >>> rcp.use_book_renderer()
    'plotly_mimetype+relcourse_book'
    >>> pio.renderers.default = old
    """
    import plotly.io as pio

    pio.renderers[BOOK_RENDERER] = _book_html_renderer()
    default = f"plotly_mimetype+{BOOK_RENDERER}"
    pio.renderers.default = default
    return default


def _register_figure_png(shell):
    """Show plain matplotlib ``Figure`` objects as PNG in IPython (if not already set)."""
    from IPython.core.pylabtools import print_figure
    from matplotlib.figure import Figure

    png = shell.display_formatter.formatters["image/png"]
    if Figure in png.type_printers:
        return
    png.for_type(Figure, lambda fig: print_figure(fig, fmt="png", bbox_inches="tight",
                                                  base64=True))


def notebook_setup():
    """Call once in every notebook's import cell.

    - Inside IPython it registers a PNG display formatter for matplotlib ``Figure``
      objects (relcourse returns plain figures, not registered with pyplot, so that no
      backend is selected and nothing accumulates in pyplot); a formatter already set up
      (``%matplotlib inline``) is kept.
    - When ``RELCOURSE_BOOK=1`` (the book build) it calls :func:`use_book_renderer`.

    Returns
    -------
    None
        (so that the call prints nothing as the last line of a cell)

    Examples
    --------
    >>> import plotly.io as pio, relcourse.plotting as rcp
    >>> rcp.notebook_setup()
    >>> (pio.renderers.default == "plotly_mimetype+relcourse_book") == rcp.book_mode()
    True
    """
    try:
        from IPython import get_ipython
    except ImportError:  # pragma: no cover - IPython ships with jupyterlab
        get_ipython = None
    shell = get_ipython() if get_ipython is not None else None
    if shell is not None and hasattr(shell, "display_formatter"):
        _register_figure_png(shell)
    if book_mode():
        use_book_renderer()
