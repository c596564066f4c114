r"""Print HTML pages to PDF with headless chromium (playwright), for ``book --pdf`` and ``export``.

- :func:`chromium` starts headless chromium (Debian's ``/usr/bin/chromium``, or
  ``RELCOURSE_CHROMIUM``) through playwright and stops it, also on an error;
- :func:`serve` serves a folder on 127.0.0.1 (a free port) in a thread, for the pages of
  the built book;
- :func:`print_page` loads one page, blocks every request that would leave the machine,
  waits until MathJax has typeset the maths, turns every plotly figure into a PNG image
  (``Plotly.toImage`` in the page: 3D scenes print as pictures, and each WebGL context is
  released before the next figure is drawn, so Chromium's limit of 16 live contexts is never
  reached), hides the navigation with print CSS and prints the page to PDF (A4);
- :func:`merge` concatenates the pages' PDFs (pypdf) with one bookmark per page, grouped
  under the book's parts, and stamps page numbers on every page.

Playwright and pypdf come with the ``book`` extra; without them the command stops with a
one-line hint (``pip install "relcourse[book]"``).
"""

__all__ = ["CHROMIUM_ARGS", "PRINT_CSS", "chromium", "merge", "print_page", "serve"]

import contextlib
import functools
import http.server
import os
import shutil
import threading
from pathlib import Path
from urllib.parse import urlsplit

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
  .search-button, .theme-switch-button, .copybtn, .skip-link, .toggle-hidden,
  .sidebar-toggle, .primary-toggle, .secondary-toggle, .article-header-buttons,
  .relcourse-static-note { display: none !important; }
  html, body { background: white !important; }
  .bd-main, .bd-content, .bd-article-container, .bd-article, .bd-container,
  .bd-container__inner, .bd-page-width {
    max-width: 100% !important; width: 100% !important; padding: 0 !important;
    margin: 0 !important;
  }
  img.relcourse-print-figure { display: block; max-width: 100%; height: auto;
                               break-inside: avoid; margin: 0.5em auto; }
  .cell_output img, figure img { max-width: 100% !important; break-inside: avoid; }
  h1, h2, h3, h4 { break-after: avoid; }
  pre { white-space: pre-wrap !important; word-break: break-word; }
}
"""

# In the page: wait for MathJax, then replace each plotly figure by a PNG of itself, one
# at a time, from top to bottom. A figure drawn lazily (the book's drawer draws only near
# the viewport) is scrolled into view and waited for. The figure's div is then hidden,
# which makes the book's drawer purge it and release its WebGL contexts.
_PREPARE_JS = r"""
async (timeout) => {
  const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
  const until = async (ok, what) => {
    const t0 = Date.now();
    while (!ok()) {
      if (Date.now() - t0 > timeout) throw new Error(what + " within " + timeout / 1000 + " s");
      await sleep(50);
    }
  };
  if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
    await MathJax.startup.promise;
    if (MathJax.typesetPromise) await MathJax.typesetPromise();
  }
  const divs = Array.from(document.querySelectorAll("div.plotly-graph-div"));
  if (divs.length && !window.Plotly) throw new Error("the page has figures but no plotly.js");
  let images = 0;
  for (const div of divs) {
    div.scrollIntoView({block: "center"});
    await until(() => div._fullLayout && div.data && div.querySelector(".main-svg"),
                "plotly figure " + (div.id || "") + " was not drawn");
    const w = Math.max(div.offsetWidth, 300), h = Math.max(div.offsetHeight, 200);
    const url = await Plotly.toImage(div, {format: "png", width: w, height: h, scale: 2});
    const img = document.createElement("img");
    img.className = "relcourse-print-figure";
    img.alt = "figure";
    img.style.width = w + "px";
    img.src = url;
    await img.decode();
    div.parentNode.insertBefore(img, div);
    div.style.display = "none";
    for (const c of div.querySelectorAll("canvas")) {  // free the WebGL slots now
      const gl = c.getContext("webgl2") || c.getContext("webgl");
      const lose = gl && gl.getExtension("WEBGL_lose_context");
      if (lose) lose.loseContext();
    }
    try { Plotly.purge(div); } catch (e) { /* already purged by the book's drawer */ }
    images++;
  }
  window.scrollTo(0, 0);
  await sleep(50);
  const raw = document.body.innerText.match(/\\\(|\\\[|\$\$/g);
  return {figures: divs.length, images: images,
          maths: document.querySelectorAll("mjx-container").length,
          raw: raw ? raw.length : 0};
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

    Returns a dict: ``figures`` (plotly figures), ``images`` (figures printed as PNG),
    ``maths`` (typeset MathJax elements), ``raw`` (untypeset ``\\(``, ``\\[``, ``$$`` left
    in the text), ``blocked`` (requests that would have left the machine), ``errors``
    (page errors and failed local requests). Raises ``RuntimeError`` when the page fails.
    With ``page_numbers``, chromium prints "page / pages" at the foot of each page.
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

    ``parts`` is a list of ``(pdf_path, title, group)``; ``group`` (e.g. the book's part,
    "The course") becomes a top-level bookmark holding the titles of its pages, ``None``
    puts the title at the top level. With ``numbers`` (and a ``browser`` to draw them),
    every page gets its number at the bottom.
    """
    pypdf = _need("pypdf")
    writer = pypdf.PdfWriter()
    starts = []
    for path, title, group in parts:
        starts.append((len(writer.pages), title, group))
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
    groups = {}
    for start, title, group in starts:
        parent = None
        if group:
            if group not in groups:
                groups[group] = writer.add_outline_item(group, start)
            parent = groups[group]
        writer.add_outline_item(title, start, parent=parent)
    writer.page_mode = "/UseOutlines"
    with open(out_path, "wb") as f:
        writer.write(f)
    return total
