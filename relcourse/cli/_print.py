r"""Print HTML pages to PDF with headless chromium (playwright), for ``book --pdf`` and ``export``.

- :func:`chromium` starts headless chromium (Debian's ``/usr/bin/chromium``, or
  ``RELCOURSE_CHROMIUM``) through playwright and stops it, also on an error;
- :func:`serve` serves a folder on 127.0.0.1 (a free port) in a thread, for the pages of
  the built book;
- :func:`print_page` loads one page, blocks every request that would leave the machine,
  waits until MathJax has typeset the maths, turns every plotly figure into a PNG image
  and prints the page to PDF (A4) with the navigation hidden by print CSS. The figures
  are caught as the page hands them to ``Plotly.newPlot`` (the book's lazy drawer is
  bypassed) and drawn once each, off-screen, by ``Plotly.toImage``: 3D scenes print as
  pictures, one WebGL context at a time, so Chromium's limit of 16 is never reached.
  Figures that are not displayed (inside a folded solution) are not printed;
- :func:`merge` concatenates the pages' PDFs (pypdf) with one bookmark per page, grouped
  under the book's parts, and stamps page numbers on every page.

Playwright and pypdf come with the ``book`` extra; without them the command stops with a
one-line hint (``pip install "relcourse[book]"``).
"""

__all__ = ["CHROMIUM_ARGS", "PRINT_CSS", "book_pages", "chromium", "merge", "print_book",
           "print_page", "serve"]

import contextlib
import functools
import html
import html.parser
import http.server
import os
import re
import shutil
import threading
from pathlib import Path
from urllib.parse import urljoin, urlsplit

from ._args import CLIError

INSTALL_HINT = 'pip install "relcourse[book]"'
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-background-networking",
    "--disable-component-update",
    "--no-first-run",
    "--enable-unsafe-swiftshader",
]
A4 = {"width": 794, "height": 1123}  # CSS pixels at 96 dpi
MARGIN = {"top": "14mm", "bottom": "16mm", "left": "14mm", "right": "14mm"}

#: Print style sheet added to every page: no navigation chrome, figures fit the page.
PRINT_CSS = """
@media print {
  .bd-header, .bd-header-announcement, .bd-sidebar-primary, .bd-sidebar-secondary,
  .bd-header-article, .header-article, .prev-next-area, .prev-next-footer, .bd-footer,
  .bd-footer-article, .bd-footer-content, footer, .headerlink, #pst-back-to-top,
  .search-button, .theme-switch-button, .copybtn, .skip-link,
  .sidebar-toggle, .primary-toggle, .secondary-toggle, .article-header-buttons,
  .relcourse-static-note { display: none !important; }
  html, body { background: white !important; }
  /* Exercise solutions print folded: their title only (sphinx-togglebutton would open
     them for print). The answer keys for teachers come from `relcourse assign`. */
  .solution.dropdown > .admonition-title ~ * { display: none !important; }
  .solution.dropdown { padding-bottom: 0.4em !important; }
  button.toggle-button { display: none !important; }
  .bd-main, .bd-content, .bd-article-container, .bd-article, .bd-container,
  .bd-container__inner, .bd-page-width {
    max-width: 100% !important; width: 100% !important; padding: 0 !important;
    margin: 0 !important;
  }
  img.relcourse-print-figure { display: block; width: auto; height: auto;
                               max-height: 240mm; object-fit: contain;
                               break-inside: avoid; margin: 0.5em auto; }
  .cell_output img, figure img { max-width: 100% !important; break-inside: avoid; }
  h1, h2, h3, h4 { break-after: avoid; }
  pre { white-space: pre-wrap !important; word-break: break-word; }
}
"""

# Before any script of the page: catch each figure's ``Plotly.newPlot`` call (also when the
# book's lazy drawer wraps it) and keep its figure instead of drawing it; the figures are
# drawn once, as images, by _PREPARE_JS. window.Plotly becomes a proxy of plotly.js whose
# newPlot records figures of the page and draws anything else.
_CAPTURE_JS = r"""
(() => {
  const figures = new Map();
  window.__relcoursePrintFigures = figures;
  let proxy;
  Object.defineProperty(window, "Plotly", {
    configurable: true,
    get: () => proxy,
    set: (plotly) => {
      if (!plotly || typeof plotly.newPlot !== "function") { proxy = plotly; return; }
      const draw = plotly.newPlot;
      const record = function (gd, data, layout, config) {
        const div = typeof gd === "string" ? document.getElementById(gd) : gd;
        if (div && div.classList && div.classList.contains("plotly-graph-div")
            && data !== undefined) {
          figures.set(div, {data: data, layout: layout || {}, config: config || {}});
          return Promise.resolve(div);
        }
        return draw.apply(plotly, arguments);
      };
      proxy = new Proxy(plotly, {
        get: (target, key) => (key === "newPlot" ? record : target[key]),
        set: () => true,  // the lazy drawer's wrapper is not needed for print
      });
    },
  });
})();
"""

# In the page: wait for MathJax, then replace each figure that is displayed by a PNG of
# itself (Plotly.toImage draws it off-screen, one at a time, and releases its WebGL
# context). Figures that are not displayed (inside a folded solution) are left out.
_PREPARE_JS = r"""
async (timeout) => {
  // Each step (MathJax, one figure) gets the whole timeout: a page with many 3D figures
  // on a busy machine takes long in all, but no single step may hang.
  const within = (promise, what) => Promise.race([promise, new Promise((_, fail) =>
      setTimeout(() => fail(new Error(what + " within " + timeout / 1000 + " s")), timeout))]);
  if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
    await within(MathJax.startup.promise, "MathJax did not start");
    if (MathJax.typesetPromise) await within(MathJax.typesetPromise(), "MathJax did not typeset");
  }
  const divs = Array.from(document.querySelectorAll("div.plotly-graph-div"));
  const figures = window.__relcoursePrintFigures || new Map();
  if (divs.length && !window.Plotly) throw new Error("the page has figures but no plotly.js");
  let images = 0, hidden = 0;
  for (const div of divs) {
    if (!div.getClientRects().length) { hidden++; continue; }  // e.g. in a folded solution
    const fig = figures.get(div);
    if (!fig) throw new Error("plotly figure " + (div.id || "") + " was never drawn");
    const w = Math.max(div.offsetWidth, 300);
    const h = Math.max((fig.layout && fig.layout.height) || div.offsetHeight, 200);
    const url = await within(Plotly.toImage(
        {data: fig.data, layout: fig.layout, config: fig.config},
        {format: "png", width: w, height: h, scale: 2}),
      "plotly figure " + (div.id || "") + " was not drawn");
    const img = document.createElement("img");
    img.className = "relcourse-print-figure";
    img.alt = "figure";
    img.style.maxWidth = "min(100%, " + w + "px)";  // never wider than on screen
    img.src = url;
    await img.decode();
    div.parentNode.insertBefore(img, div);
    div.style.display = "none";
    // plotly's HTML wraps a fixed-size figure in a div of that size: let it shrink to the
    // image, which fits one page (print CSS).
    const outer = div.parentNode;
    if (outer && outer !== document.body && outer.children.length === 2) {
      outer.style.height = "auto";
      outer.style.width = "auto";
    }
    images++;
  }
  return {figures: divs.length - hidden, hidden: hidden, images: images,
          maths: document.querySelectorAll("mjx-container").length};
}
"""


_FOOTER = ('<div style="width: 100%; text-align: center; font-size: 9pt; color: #444; '
           'font-family: sans-serif;"><span class="pageNumber"></span> / '
           '<span class="totalPages"></span></div>')


def _need(module):
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise CLIError(f"{module} is not installed: {INSTALL_HINT}", code=1) from None


def chromium_path():
    """The chromium executable: ``RELCOURSE_CHROMIUM``, /usr/bin/chromium or one on PATH."""
    given = os.environ.get("RELCOURSE_CHROMIUM")
    for cand in ([given] if given else ["/usr/bin/chromium"]):
        if cand and Path(cand).is_file() and os.access(cand, os.X_OK):
            return cand
    if not given:
        for name in ("chromium", "chromium-browser", "google-chrome"):
            found = shutil.which(name)
            if found:
                return found
    raise CLIError("headless chromium not found (apt-get install chromium, or set "
                   "RELCOURSE_CHROMIUM to its path)", code=1)


@contextlib.contextmanager
def chromium():
    """Headless chromium (a playwright ``Browser``), closed when the block ends."""
    exe = chromium_path()
    sync_api = _need("playwright.sync_api")
    with sync_api.sync_playwright() as pw:
        try:
            browser = pw.chromium.launch(executable_path=exe, args=CHROMIUM_ARGS)
        except Exception as err:
            first = str(err).strip().splitlines()[0] if str(err).strip() else type(err).__name__
            raise CLIError(f"cannot start chromium ({exe}): {first}", code=1) from None
        try:
            yield browser
        finally:
            browser.close()


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format, *args):
        pass


@contextlib.contextmanager
def serve(directory):
    """Serve ``directory`` on 127.0.0.1 (a free port) in a thread; yield the base URL."""
    handler = functools.partial(_QuietHandler, directory=str(directory))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{httpd.server_address[1]}/"
    finally:
        httpd.shutdown()
        httpd.server_close()
        thread.join()


def _is_local(url):
    parts = urlsplit(url)
    if parts.scheme in ("file", "data", "blob", "about"):
        return True
    return parts.scheme in ("http", "https") and parts.hostname in ("127.0.0.1", "localhost")


def print_page(browser, url, pdf_path, *, timeout=120.0, page_numbers=False):
    """Print the page at ``url`` to ``pdf_path``; return what was found on it.

    Returns a dict: ``figures`` (plotly figures displayed), ``hidden`` (figures not
    displayed, e.g. in a folded solution: not printed), ``images`` (figures printed as
    PNG), ``maths`` (typeset MathJax elements), ``blocked`` (requests that would have left
    the machine), ``errors`` (page errors and failed local requests). Raises
    ``RuntimeError`` when the page fails. With ``page_numbers``, chromium prints
    "page / pages" at the foot of each page.
    """
    context = browser.new_context(viewport=A4, device_scale_factor=1)
    blocked, errors = [], []
    try:
        def route(r):
            if _is_local(r.request.url):
                r.continue_()
            else:
                blocked.append(r.request.url)
                r.abort()

        context.route("**/*", route)
        page = context.new_page()
        page.on("pageerror", lambda e: errors.append(f"page error: {e}"))
        page.on("requestfailed", lambda r: None if not _is_local(r.url)
                else errors.append(f"failed request: {r.url}"))
        page.add_init_script(_CAPTURE_JS)
        page.emulate_media(media="print")
        page.set_default_timeout(timeout * 1000)
        response = page.goto(url, wait_until="load")
        if response is not None and not response.ok:
            raise RuntimeError(f"{url}: HTTP {response.status}")
        page.add_style_tag(content=PRINT_CSS)
        info = page.evaluate(_PREPARE_JS, timeout * 1000)
        footer = {}
        if page_numbers:
            footer = {"display_header_footer": True, "header_template": "<span></span>",
                      "footer_template": _FOOTER}
        page.pdf(path=str(pdf_path), format="A4", margin=MARGIN, print_background=True,
                 prefer_css_page_size=False, **footer)
    finally:
        context.close()
    info["blocked"] = blocked
    info["errors"] = errors
    return info


def _number_overlay(browser, count, path):
    """A PDF of ``count`` A4 pages, each with only its number at the bottom centre."""
    pages = "".join(f'<div class="p"><span>{k}</span></div>' for k in range(1, count + 1))
    html = ("<!doctype html><html><head><style>@page { size: A4; margin: 0 }"
            "html, body { margin: 0; padding: 0 }"
            ".p { position: relative; width: 210mm; height: 296.5mm; overflow: hidden;"
            " break-after: page; }"
            ".p span { position: absolute; bottom: 7mm; left: 0; right: 0; text-align: center;"
            " font: 10pt 'DejaVu Sans', sans-serif; color: #444; }"
            f"</style></head><body>{pages}</body></html>")
    context = browser.new_context()
    try:
        page = context.new_page()
        page.set_content(html)
        page.pdf(path=str(path), format="A4", margin={"top": "0", "bottom": "0",
                                                      "left": "0", "right": "0"})
    finally:
        context.close()


def merge(parts, out_path, *, browser=None, numbers=True, tmp=None):
    """Concatenate PDFs into ``out_path`` with bookmarks; return the page count.

    ``parts`` is a list of ``(pdf_path, title, group, level)``; ``group`` (e.g. the book's
    part, "The course") becomes a top-level bookmark holding the titles of its pages,
    ``None`` puts the title at the top level; a page of ``level`` 2 goes under the level-1
    page before it. With ``numbers`` (and a ``browser`` to draw them),
    every page gets its number at the bottom.
    """
    pypdf = _need("pypdf")
    writer = pypdf.PdfWriter()
    starts = []
    for path, title, group, level in parts:
        starts.append((len(writer.pages), title, group, level))
        writer.append(str(path), import_outline=False)
    total = len(writer.pages)
    if numbers and browser is not None and total:
        overlay_path = Path(tmp or Path(out_path).parent) / ".relcourse-page-numbers.pdf"
        _number_overlay(browser, total, overlay_path)
        overlay = pypdf.PdfReader(str(overlay_path))
        if len(overlay.pages) != total:
            raise RuntimeError(f"page numbers: {len(overlay.pages)} pages drawn for {total}")
        for page, stamp in zip(writer.pages, overlay.pages, strict=True):
            page.merge_page(stamp)
        overlay_path.unlink()
    groups, chapter = {}, None
    for start, title, group, level in starts:
        parent = None
        if group:
            if group not in groups:
                groups[group] = writer.add_outline_item(title=group, page_number=start)
            parent = groups[group]
        if level > 1 and chapter is not None:
            writer.add_outline_item(title=title, page_number=start, parent=chapter)
        else:
            chapter = writer.add_outline_item(title=title, page_number=start, parent=parent)
    writer.page_mode = "/UseOutlines"
    with open(out_path, "wb") as f:
        writer.write(f)
    return total


class _NavParser(html.parser.HTMLParser):
    """Collects the book's table of contents from a page's left sidebar (pydata theme)."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.pages = []          # [href, title, part, level]
        self._part = None
        self._in_caption = False
        self._caption = []
        self._link = None
        self._level = 0
        self._nav_depth = 0      # inside <nav class="bd-docs-nav">

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        classes = (a.get("class") or "").split()
        if tag == "nav" and ("bd-docs-nav" in classes or self._nav_depth):
            self._nav_depth += 1
        if not self._nav_depth:
            return
        if tag == "p" and "caption" in classes:
            self._in_caption, self._caption = True, []
        elif tag == "li":
            for c in classes:
                if c.startswith("toctree-l") and c[9:].isdigit():
                    self._level = int(c[9:])
        elif tag == "a" and "reference" in classes and "internal" in classes:
            self._link = [a.get("href", ""), [], self._part, self._level]

    def handle_endtag(self, tag):
        if not self._nav_depth:
            return
        if tag == "nav":
            self._nav_depth -= 1
        elif tag == "p" and self._in_caption:
            self._in_caption = False
            self._part = " ".join("".join(self._caption).split()) or None
        elif tag == "a" and self._link is not None:
            href, words, part, level = self._link
            self.pages.append([href, " ".join("".join(words).split()), part, level])
            self._link = None

    def handle_data(self, data):
        if self._in_caption:
            self._caption.append(data)
        elif self._link is not None:
            self._link[1].append(data)


def book_pages(html_dir):
    """The pages of the built book in table-of-contents order.

    Returns ``[(path, title, part, level)]``: ``path`` relative to ``html_dir``, ``part``
    the caption of the book's part (``None`` for the root page), ``level`` 1 for a chapter
    and 2 for a section of it (e.g. an API module page). The root page comes first
    (``index.html`` is a redirect to it). Read from the root page's navigation sidebar.
    """
    html_dir = Path(html_dir)
    index = html_dir / "index.html"
    text = index.read_text(encoding="utf-8", errors="replace")
    root = "index.html"
    redirect = re.search(r"""http-equiv=["']Refresh["'][^>]*url=([^"'>\s]+)""", text, re.I)
    if redirect:
        root = redirect.group(1)
        text = (html_dir / root).read_text(encoding="utf-8", errors="replace")
    parser = _NavParser()
    parser.feed(text)
    title = re.search(r"<title>(.*?)</title>", text, re.S)
    root_title = html.unescape(" ".join(title.group(1).split())) if title else root
    root_title = root_title.split(" — ")[0]
    seen, pages = {root}, [(root, root_title, None, 1)]
    base = "http://book/" + root
    for href, name, part, level in parser.pages:
        target = urlsplit(urljoin(base, href))
        if target.netloc != "book" or not target.path.endswith(".html"):
            continue
        path = target.path.lstrip("/")
        if path in seen or not (html_dir / path).is_file():
            continue
        seen.add(path)
        if not name:      # an API page titled by a <code> element only
            name = Path(path).stem
        pages.append((path, name, part, max(1, level)))
    return pages


def print_book(html_dir, out_path, *, limit=None, timeout=180.0, log=None):
    """Print the built book in ``html_dir`` to one PDF ``out_path``; return a summary.

    Every page of the table of contents (the first ``limit`` with ``limit``) is served on
    127.0.0.1, printed by :func:`print_page` and merged by :func:`merge` (bookmarks per
    part, chapter and section; page numbers). ``log(line)`` reports each page. Raises
    :class:`CLIError` (code 1) naming the page that failed.
    """
    import tempfile
    import time

    pages = book_pages(html_dir)
    if limit is not None:
        pages = pages[:limit]
    _need("pypdf")
    summary = {"html_pages": len(pages), "figures": 0, "hidden": 0, "images": 0, "maths": 0,
               "per_page": []}
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="relcourse-pdf-") as work, \
            serve(html_dir) as base, chromium() as browser:
        parts = []
        for k, (path, title, part, level) in enumerate(pages):
            pdf = Path(work) / f"{k:03d}.pdf"
            t0 = time.perf_counter()
            try:
                info = print_page(browser, base + path, pdf, timeout=timeout)
            except CLIError:
                raise
            except Exception as err:
                msg = str(err).strip().splitlines()[0] if str(err).strip() else ""
                raise CLIError(f"page {path} failed to print: {type(err).__name__}: "
                               f"{msg}", code=1) from None
            problems = [f"blocked {u}" for u in info["blocked"]] + info["errors"]
            if problems:
                raise CLIError(f"page {path} failed to print: {'; '.join(problems)[:300]}",
                               code=1)
            if info["images"] != info["figures"]:
                raise CLIError(f"page {path}: {info['figures'] - info['images']} plotly "
                               "figures were not printed", code=1)
            summary["figures"] += info["figures"]
            summary["hidden"] += info["hidden"]
            summary["images"] += info["images"]
            summary["maths"] += info["maths"]
            summary["per_page"].append({"path": path, "title": title,
                                        "figures": info["figures"],
                                        "hidden": info["hidden"],
                                        "seconds": round(time.perf_counter() - t0, 2)})
            if log:
                log(f"[{k + 1}/{len(pages)}] {path}: {info['figures']} figures "
                    f"({info['hidden']} in folded solutions, not printed), "
                    f"{info['maths']} formulas, {time.perf_counter() - t0:.1f} s")
            parts.append((pdf, title, part, level))
        summary["pdf_pages"] = merge(parts, out_path, browser=browser, tmp=work)
    summary["seconds"] = round(time.perf_counter() - start, 1)
    return summary
