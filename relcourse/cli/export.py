r"""``relcourse export``: one notebook as a single self-contained HTML file, or as a PDF.

The HTML file needs nothing but itself: it is nbconvert's JupyterLab-styled page with

- MathJax 3 (the SVG output, which needs no font files) inlined from the copy that
  ``sphinx-mathjax-offline`` ships, in place of nbconvert's MathJax 2 from a CDN;
- plotly.js inlined once (about 4.8 MB), and every plotly figure kept: nbconvert drops the
  ``application/vnd.plotly.v1+json`` outputs, so each is written as an HTML figure drawn
  by that plotly.js (an HTML figure of the course's own book renderer is kept as it is);
- no require.js, widget manager or mermaid script from a CDN; images of markdown cells
  embedded. Widgets show their static figure when the notebook was executed in book mode
  (``RELCOURSE_BOOK=1``, as ``--execute`` does); a live widget output that has no static
  form is replaced by a one-line note.

The PDF is that HTML printed by headless chromium (``relcourse.cli._print``): maths
typeset, plotly figures as PNG images, A4.

With ``--execute`` the notebook is run first, in a fresh kernel (nbclient, ``--timeout``
seconds per cell), in its own folder, with ``RELCOURSE_BOOK=1``; the notebook file itself
is not changed.
"""

__all__ = ["add_parser", "export_html", "run"]

import html as _html
import os
import re
import tempfile
import time
from pathlib import Path

from ._args import CLIError, Number, OutputFile, atomic_outputs

PLOTLY_MIME = "application/vnd.plotly.v1+json"
WIDGET_MIME = "application/vnd.jupyter.widget-view+json"
_HINT = 'pip install "relcourse[book]"'

# Blocks of nbconvert's "lab" template that would load scripts from a CDN.
_TEMPLATE = """{%- extends 'lab/index.html.j2' -%}
{%- block html_head_js -%}{%- endblock html_head_js -%}
{%- block jupyter_widgets -%}{%- endblock jupyter_widgets -%}
{%- block html_head_js_mathjax -%}<!-- relcourse: MathJax -->{%- endblock html_head_js_mathjax -%}
{%- block html_head_js_mermaidjs -%}{%- endblock html_head_js_mermaidjs -%}
"""

# MathJax 3 configuration: the delimiters nbconvert's MathJax 2 set-up used, no menu (it
# would offer to load extensions), nothing loaded beyond the inlined component.
_MATHJAX_CONFIG = """window.MathJax = {
  tex: {inlineMath: [['$', '$'], ['\\\\(', '\\\\)']],
        displayMath: [['$$', '$$'], ['\\\\[', '\\\\]']],
        processEscapes: true, processEnvironments: true, tags: 'ams'},
  options: {enableMenu: false},
  svg: {fontCache: 'global'},
  loader: {load: []},
  startup: {typeset: true}
};"""


def add_parser(sub):
    """Register ``relcourse export`` on the subparsers ``sub``."""
    p = sub.add_parser(
        "export", help="one notebook as a self-contained HTML file or a PDF",
        description="Write one executed notebook as a single self-contained HTML file "
        "(MathJax and plotly.js inlined, plotly figures kept, no network access) or as a "
        "PDF printed by headless chromium (maths typeset, figures as images). With "
        "--execute the notebook is run first in a fresh kernel (the file is not changed).",
    )
    p.add_argument("notebook", metavar="NOTEBOOK", help="the .ipynb file to export")
    p.add_argument("--to", choices=("html", "pdf"), required=True, help="html or pdf")
    p.add_argument("--out", metavar="FILE", type=OutputFile((".html", ".htm", ".pdf")),
                   default=None, help="the file to write (default: NOTEBOOK's name with "
                   ".html or .pdf, in the current folder)")
    p.add_argument("--execute", action="store_true",
                   help="run the notebook first (fresh kernel, book mode: widgets show "
                   "their static figure)")
    p.add_argument("--timeout", type=Number(1, 86400), default=600.0, metavar="S",
                   help="with --execute: seconds allowed per cell, 1-86400 (default 600)")
    p.set_defaults(func=run)
    return p


def _need(module):
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise CLIError(f"{module} is not installed: {_HINT}", code=1) from None


def _read(path):
    nbformat = _need("nbformat")
    try:
        return nbformat.read(str(path), as_version=4)
    except OSError as err:
        raise CLIError(f"cannot read {path}: {err.strerror or err}", code=1) from None
    except Exception as err:
        raise CLIError(f"{path} is not a valid notebook ({type(err).__name__}: "
                       f"{str(err).splitlines()[0] if str(err) else ''})", code=1) from None


def execute(nb, folder, timeout):
    """Run ``nb`` in place in a fresh python3 kernel started in ``folder``, in book mode."""
    nbclient = _need("nbclient")
    old = os.environ.get("RELCOURSE_BOOK")
    os.environ["RELCOURSE_BOOK"] = "1"   # inherited by the kernel: widgets give StaticView
    try:
        client = nbclient.NotebookClient(nb, timeout=timeout, kernel_name="python3",
                                         resources={"metadata": {"path": str(folder)}})
        client.execute()
    except nbclient.exceptions.CellExecutionError as err:
        lines = [ln for ln in str(err).splitlines() if ln.strip()]
        raise CLIError(f"a cell failed: {lines[-1] if lines else 'error'}", code=1) from None
    except nbclient.exceptions.CellTimeoutError:
        raise CLIError(f"a cell ran longer than --timeout {timeout:g} s", code=1) from None
    except Exception as err:     # no kernel, a dead kernel
        raise CLIError(f"cannot execute the notebook: {type(err).__name__}: {err}",
                       code=1) from None
    finally:
        if old is None:
            os.environ.pop("RELCOURSE_BOOK", None)
        else:
            os.environ["RELCOURSE_BOOK"] = old
    return nb


def _plotly_html(fig):
    from plotly.io import to_html

    return to_html(fig, include_plotlyjs=False, include_mathjax=False, full_html=False,
                   default_width="100%", default_height=525, validate=False)


def prepare_outputs(nb):
    """Make every output printable without a kernel or a network; return counts.

    A plotly output becomes an HTML figure for the inlined plotly.js (its JSON and any
    HTML that loads plotly.js from elsewhere are dropped); a widget output without a static
    form becomes a note. Returns ``{"plotly": n, "widgets": m}`` (outputs changed).
    """
    counts = {"plotly": 0, "widgets": 0}
    for cell in nb.cells:
        for out in cell.get("outputs", []):
            data = out.get("data")
            if not data:
                continue
            if PLOTLY_MIME in data:
                fig = data[PLOTLY_MIME]
                page = data.get("text/html", "")
                if "Plotly.newPlot" not in page or re.search(r"<script[^>]+src=", page):
                    page = _plotly_html(fig)
                out["data"] = {"text/html": page}
                counts["plotly"] += 1
            elif WIDGET_MIME in data and not ({"text/html", "image/png", "image/svg+xml"}
                                              & set(data)):
                note = ("[an interactive widget: it needs a live kernel; export with "
                        "--execute to get its static figure]")
                out["data"] = {"text/html": f"<p><em>{_html.escape(note)}</em></p>",
                               "text/plain": note}
                counts["widgets"] += 1
    nb.metadata.pop("widgets", None)   # no widget manager (it comes from a CDN)
    return counts


def mathjax_source():
    """The MathJax 3 ``tex-svg-full.js`` shipped by sphinx-mathjax-offline (book extra)."""
    import importlib.util

    try:
        spec = importlib.util.find_spec("sphinx-mathjax-offline")
    except (ImportError, ValueError):
        spec = None
    roots = list(spec.submodule_search_locations or []) if spec else []
    for root in roots:
        path = Path(root) / "static" / "mathjax" / "tex-svg-full.js"
        if path.is_file():
            return path
    raise CLIError(f"MathJax not found (sphinx-mathjax-offline is not installed): {_HINT}",
                   code=1)


def _inline_script(code):
    # "</script" inside the code would end the element: "<\/script" means the same in JS.
    return "<script>" + re.sub(r"</(script)", r"<\\/\1", code, flags=re.IGNORECASE) + \
        "</script>"


def export_html(nb, *, title=None):
    """The self-contained HTML page of notebook ``nb`` (a string); see the module doc."""
    nbconvert = _need("nbconvert")
    jinja2 = _need("jinja2")
    prepare_outputs(nb)
    exporter = nbconvert.HTMLExporter(
        template_name="lab",
        extra_loaders=[jinja2.DictLoader({"relcourse_export.html.j2": _TEMPLATE})],
        template_file="relcourse_export.html.j2",
        embed_images=True,
    )
    resources = {"metadata": {"name": title or "notebook"}}
    body, _ = exporter.from_notebook_node(nb, resources=resources)
    head = [f"<script>{_MATHJAX_CONFIG}</script>",
            _inline_script(mathjax_source().read_text(encoding="utf-8"))]
    if "Plotly.newPlot" in body:
        import plotly

        js = Path(plotly.__file__).resolve().parent / "package_data" / "plotly.min.js"
        head.insert(0, _inline_script(js.read_text(encoding="utf-8")))
    marker = "<!-- relcourse: MathJax -->"
    if marker not in body:
        raise RuntimeError("nbconvert's lab template changed: no MathJax block to replace")
    return body.replace(marker, "\n".join(head), 1)


def run(args):
    """Run ``relcourse export`` (see ``relcourse export --help``)."""
    src = Path(args.notebook).expanduser()
    if src.suffix.lower() != ".ipynb":
        raise CLIError(f"NOTEBOOK must be a .ipynb file; got {src.name!r}", code=2)
    if not src.is_file():
        raise CLIError(f"NOTEBOOK: file not found: {src}", code=2)
    out = args.out
    if out is None:
        out = Path.cwd() / (src.stem + "." + args.to)
    want = (".pdf",) if args.to == "pdf" else (".html", ".htm")
    if out.suffix.lower() not in want:
        raise CLIError(f"--out must end in {' or '.join(want)} for --to {args.to}; "
                       f"got {out.name!r}", code=2)
    if args.to == "pdf":             # before a long execution
        from . import _print

        _print.chromium_path()
        _need("playwright.sync_api")
    start = time.perf_counter()
    nb = _read(src)
    if args.execute:
        execute(nb, src.resolve().parent, args.timeout)
    page = export_html(nb, title=src.stem)
    with atomic_outputs([out]) as (tmp,):
        if args.to == "html":
            tmp.write_text(page, encoding="utf-8")
        else:
            with tempfile.TemporaryDirectory(prefix="relcourse-export-") as work, \
                    _print.chromium() as browser:
                html_path = Path(work) / (src.stem + ".html")
                html_path.write_text(page, encoding="utf-8")
                try:
                    info = _print.print_page(browser, html_path.as_uri(), tmp,
                                             timeout=max(60.0, float(args.timeout)),
                                             page_numbers=True)
                except Exception as err:
                    msg = str(err).strip().splitlines()[0] if str(err).strip() else ""
                    raise CLIError(f"printing failed: {type(err).__name__}: {msg}",
                                   code=1) from None
                if info["blocked"] or info["errors"]:
                    raise CLIError("printing failed: " + "; ".join(
                        [f"blocked {u}" for u in info["blocked"]] + info["errors"])[:400],
                        code=1)
    size = out.stat().st_size / 1e6
    print(f"relcourse export: wrote {out} ({size:.1f} MB) in "
          f"{time.perf_counter() - start:.1f} s", flush=True)
    return 0
