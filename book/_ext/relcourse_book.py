"""Local Sphinx extension of the relcourse book.

- Puts the course in *book mode* before any notebook runs: ``RELCOURSE_BOOK=1`` in the
  environment of the build process, which the notebook kernels inherit. In that mode
  ``relcourse.plotting.notebook_setup()`` selects the book's plotly renderer (HTML without
  its own copy of plotly.js) and every widget shows its static figure instead of sliders.
- Serves plotly.js once, from the build's ``_static`` folder: plotly's own
  ``package_data/plotly.min.js`` is copied there and added to the script files of each page
  that holds a plotly figure (of every page with ``relcourse_plotly_js_everywhere = True``,
  i.e. ``html_js_files``), so the interactive figures work offline, with no CDN and no
  4.8 MB copy inlined in each figure; pages without figures do not load it.
- Draws each figure only while it is near the screen: ``relcourse_lazy_plotly.js`` (next
  to this file, copied to ``_static`` and loaded right after plotly.js) wraps
  ``Plotly.newPlot`` so that a figure is drawn when it comes near the viewport and purged
  when it is far away. Chromium keeps at most 16 WebGL contexts per page and drops the
  oldest, so a page with more 3D figures than that would otherwise show its first ones blank.
- Keeps every page self-contained: a page that would fetch a script, stylesheet or image
  from another machine is a build warning (an error under the strict ``-W`` build).
- Folds every exercise solution: each sphinx-exercise solution (gated or not) gets the
  ``dropdown`` class, so sphinx-togglebutton shows it collapsed until clicked. The notebooks
  leave ``:class: dropdown`` out of ``solution-start`` (in JupyterLab, jupyterlab-myst would
  draw a chevron that opens nothing; there the solution cells are folded by their
  ``jupyter.source_hidden`` metadata, see ``tools/format_notebooks.py``). Set
  ``relcourse_fold_solutions = False`` to show them open.
- Removes the duplicated inline scripts of sphinx-thebe and sphinx-togglebutton (the second
  ``const THEBE_JS_URL`` is a JavaScript error in the browser).
- API pages: the directive ``relcourse-exports`` lists the names of ``relcourse.__all__``
  (an autosummary table linking to where each is defined), and docstrings are read as the
  plain-text numpydoc they are: ``|x|`` outside math and literals is an absolute value, not
  an RST substitution; a section underline shorter than its title is extended; a line
  ending in a backslash continues on the next one.
"""

__all__ = [
    "LAZY_JS",
    "PLOTLY_JS",
    "escape_bars",
    "external_urls",
    "fold_solutions",
    "plotly_js_source",
    "setup",
]

import importlib
import os
import re
import shutil
import textwrap
import types
from pathlib import Path

from docutils import nodes
from docutils.statemachine import StringList
from sphinx.util import logging
from sphinx.util.docutils import SphinxDirective

logger = logging.getLogger(__name__)

PLOTLY_JS = "plotly.min.js"
PLOTLY_PRIORITY = 600  # after the theme's scripts, in <head>, before any figure's own script
LAZY_JS = "relcourse_lazy_plotly.js"  # wraps Plotly.newPlot: must come right after plotly.js
LAZY_PRIORITY = PLOTLY_PRIORITY + 1
_PLOTLY_FIGURE = 'class="plotly-graph-div'


def plotly_js_source():
    """Path of the plotly.min.js that ships inside the installed plotly package."""
    import plotly

    path = Path(plotly.__file__).resolve().parent / "package_data" / PLOTLY_JS
    if not path.is_file():
        raise FileNotFoundError(f"relcourse book: plotly.js not found at {path}")
    return path


def _book_mode(app, config):
    os.environ["RELCOURSE_BOOK"] = "1"
    if config.relcourse_plotly_js_everywhere:
        js = [f if isinstance(f, str) else f[0] for f in config.html_js_files]
        if PLOTLY_JS not in js:
            config.html_js_files.append(PLOTLY_JS)
        if LAZY_JS not in js:
            config.html_js_files.append(LAZY_JS)  # same priority: keeps the order


def _copy_plotly_js(app, exc):
    if exc is not None or getattr(app.builder, "format", "") != "html":
        return
    static = Path(app.outdir) / "_static"
    static.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(plotly_js_source(), static / PLOTLY_JS)
    shutil.copyfile(Path(__file__).with_name(LAZY_JS), static / LAZY_JS)


# A script, stylesheet, image or frame the browser would fetch from another machine.
_EXTERNAL = re.compile(
    r"""<(?:script|img|iframe|link|source|video|audio)\b[^>]*?\b(?:src|href)\s*=\s*["']"""
    r"""((?:https?:)?//[^"']+)""",
    re.IGNORECASE,
)


def external_urls(html):
    """URLs of resources that ``html`` would load from outside the machine (sorted, unique)."""
    return sorted(set(_EXTERNAL.findall(html)))


def _page_checks(app, pagename, templatename, context, doctree):
    body = context.get("body", "")
    if not app.config.relcourse_plotly_js_everywhere and _PLOTLY_FIGURE in body:
        app.builder.add_js_file(PLOTLY_JS, priority=PLOTLY_PRIORITY)
        app.builder.add_js_file(LAZY_JS, priority=LAZY_PRIORITY)
    # sphinx-thebe and sphinx-togglebutton register their inline scripts twice under
    # Jupyter Book 1, and the second ``const THEBE_JS_URL`` is a page error in the
    # browser: keep one of each (registered with filename None and "": compare normalised).
    files = context.get("script_files")
    if files:
        seen, kept = set(), []
        for js in files:
            attrs = getattr(js, "attributes", {})
            key = (str(getattr(js, "filename", js) or ""), tuple(sorted(attrs.items())))
            if key not in seen:
                seen.add(key)
                kept.append(js)
        context["script_files"] = kept
    # The book must work offline: a page that would fetch anything from another machine
    # (e.g. a figure's output pulling MathJax or plotly.js from a CDN) is a build warning,
    # hence an error under the strict build.
    assets = [getattr(f, "filename", f) for f in context.get("script_files", [])]
    assets += [getattr(f, "filename", f) for f in context.get("css_files", [])]
    remote = [str(a) for a in assets if str(a or "").startswith(("http:", "https:", "//"))]
    for url in sorted(set(remote)) + external_urls(body):
        logger.warning(
            f"relcourse book: page {pagename!r} loads {url} from outside the machine; "
            "the book must be self-contained (serve the file from _static)",
            location=pagename,
        )


def fold_solutions(doctree):
    """Add the ``dropdown`` class to every solution of ``doctree``; return how many changed.

    Runs on ``doctree-read``, after sphinx-exercise has merged each gated
    ``solution-start`` ... ``solution-end`` into one solution node.
    """
    from sphinx_exercise.nodes import solution_node, solution_start_node

    changed = 0
    for node in doctree.findall(lambda n: isinstance(n, solution_node | solution_start_node)):
        if "dropdown" not in node["classes"]:
            node["classes"].append("dropdown")
            changed += 1
    return changed


def _fold_solutions(app, doctree):
    if app.config.relcourse_fold_solutions:
        fold_solutions(doctree)


# ------------------------------------------------------------------ API pages
class ExportsDirective(SphinxDirective):
    """``.. relcourse-exports:: PACKAGE``: autosummary of ``PACKAGE.__all__``, by origin."""

    required_arguments = 1

    def run(self):
        package = importlib.import_module(self.arguments[0])
        items = []
        for name in package.__all__:
            obj = getattr(package, name)
            if isinstance(obj, types.ModuleType):
                items.append(f"~{obj.__name__}")
            else:
                items.append(f"~{obj.__module__}.{getattr(obj, '__qualname__', name)}")
        lines = [".. autosummary::", "   :nosignatures:", ""] + [f"   {i}" for i in items]
        node = nodes.Element()
        self.state.nested_parse(
            StringList(lines, source=self.get_source_info()[0]), self.content_offset, node
        )
        return node.children


_LITERAL_START = re.compile(r"^\s*\.\.\s+[\w:-]+::|::\s*$")
_INLINE_RAW = re.compile(r"(``.+?``|:[\w:+.-]+:`[^`]*`|`[^`]*`_{0,2})")
_UNDERLINE = re.compile(r"^\s*([-=~^\"'`#*+])\1{2,}\s*$")


def _escape_text(line):
    parts = _INLINE_RAW.split(line)
    for k in range(0, len(parts), 2):
        parts[k] = re.sub(r"(?<!\\)\|", r"\\|", parts[k])
    return "".join(parts)


def escape_bars(lines):
    """Escape ``|`` in docstring text (not in math, literals, roles or doctests), in place.

    >>> doc = ["Needs |beta| < 1 and :math:`|x|`.", "", ".. math:: |x|", "", ">>> a | b"]
    >>> escape_bars(doc)
    >>> doc[0], doc[2], doc[4]
    ('Needs \\|beta\\| < 1 and :math:`|x|`.', '.. math:: |x|', '>>> a | b')
    """
    block_indent = None     # inside an indented literal/directive block
    doctest = False
    for i, line in enumerate(lines):
        stripped = line.strip()
        indent = len(line) - len(line.lstrip())
        if block_indent is not None:
            if not stripped or indent > block_indent:
                continue
            block_indent = None
        if doctest:
            if not stripped:
                doctest = False
            continue
        if stripped.startswith(">>>"):
            doctest = True
            continue
        if _LITERAL_START.search(line):
            block_indent = indent
            if stripped.startswith(".."):
                continue        # the directive line (e.g. ``.. math:: |x|``) is raw
        lines[i] = _escape_text(line)


def _fix_docstring(app, what, name, obj, options, lines):
    # Before napoleon: join backslash-continued lines (the unindented continuation line
    # also spoiled the docstring's common indentation, so dedent again).
    i, joined = 0, False
    while i < len(lines) - 1:
        if lines[i].endswith("\\") and not lines[i].endswith("\\\\"):
            lines[i] = lines[i][:-1].rstrip() + " " + lines.pop(i + 1).strip()
            joined = True
            continue
        i += 1
    if joined and len(lines) > 1:
        lines[1:] = textwrap.dedent("\n".join(lines[1:])).split("\n")


def _resolve_alias(app, env, node, contnode):
    """Resolve ``relcourse.X`` (a re-exported name) to where X is defined and documented.

    A reference to an object that exists in relcourse but has no page of its own (e.g. a
    class only returned by a public function) is kept as plain text, without a warning;
    a reference to a name that does not exist still warns.
    """
    target = node.get("reftarget", "")
    if node.get("refdomain") != "py" or not target.startswith("relcourse"):
        return None
    obj = _lookup(target)
    if obj is None:
        return None
    if isinstance(obj, types.ModuleType):
        canonical = obj.__name__
    else:
        module = getattr(obj, "__module__", None)
        qual = getattr(obj, "__qualname__", None)
        canonical = f"{module}.{qual}" if module and qual else None
    domain = env.get_domain("py")
    if canonical and canonical != target and canonical in domain.objects:
        entry = domain.objects[canonical]
        from sphinx.util.nodes import make_refnode

        return make_refnode(app.builder, node["refdoc"], entry.docname, entry.node_id,
                            contnode, canonical)
    return contnode


def _lookup(dotted):
    parts = dotted.split(".")
    for k in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:k]))
        except ImportError:
            continue
        try:
            for attr in parts[k:]:
                obj = getattr(obj, attr)
        except AttributeError:
            return None
        return obj
    return None


def _fix_docstring_after(app, what, name, obj, options, lines):
    # After napoleon: extend short section underlines, then escape absolute-value bars.
    for i in range(1, len(lines)):
        m = _UNDERLINE.match(lines[i])
        title = lines[i - 1].rstrip()
        if m and title.strip() and not _UNDERLINE.match(title):
            width = len(title) - (len(lines[i]) - len(lines[i].lstrip()))
            if len(lines[i].strip()) < width:
                lines[i] = lines[i][: len(lines[i]) - len(lines[i].lstrip())] + m.group(1) * width
    escape_bars(lines)


def setup(app):
    # Set at load time too: notebook execution starts while the sources are read.
    os.environ["RELCOURSE_BOOK"] = "1"
    app.add_config_value("relcourse_plotly_js_everywhere", False, "html", bool)
    app.add_config_value("relcourse_fold_solutions", True, "env", bool)
    app.connect("config-inited", _book_mode)
    app.connect("doctree-read", _fold_solutions)
    app.connect("html-page-context", _page_checks, priority=900)
    app.connect("build-finished", _copy_plotly_js)
    app.setup_extension("sphinx.ext.autodoc")  # for the docstring events below
    app.add_directive("relcourse-exports", ExportsDirective)
    app.connect("missing-reference", _resolve_alias)
    app.connect("autodoc-process-docstring", _fix_docstring, priority=100)
    app.connect("autodoc-process-docstring", _fix_docstring_after, priority=900)
    return {"version": "1.0", "parallel_read_safe": True, "parallel_write_safe": True}
