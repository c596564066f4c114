"""``relcourse export NOTEBOOK --to html|pdf``: one self-contained file per notebook.

The fixture ``tests/data/print_small.ipynb`` (no outputs) has inline and display maths, two
plotly figures (one 2D, one 3D) and one matplotlib figure. It is executed by the command
(``--execute``: fresh kernel, book mode) and

- the HTML is opened in headless chromium with every request other than the file itself
  blocked and recorded: none is made, MathJax has typeset both formulas (``mjx-container``
  elements, no raw TeX left in the text) and both plotly figures are drawn;
- the PDF (same print path as ``relcourse book --pdf``) is opened with pypdf: its page
  count, one image per figure, embedded fonts, no blank page.

A notebook saved by JupyterLab (plotly's JSON output only, a live widget output) keeps its
figure and gets a note in place of the widget. Bad input is one line on stderr.
"""

import json
import re
import subprocess
import sys
import unicodedata
from pathlib import Path

import nbformat
import pytest
from conftest import require_chromium

from relcourse.cli import main

ROOT = Path(__file__).resolve().parents[1]
SMALL = ROOT / "tests" / "data" / "print_small.ipynb"
N_MATHS = 2           # the fixture's inline and display formulas
N_PLOTLY = 2          # its plotly figures (2D, 3D)
N_MATPLOTLIB = 1


def _fixture_counts():
    """Formulas and figures of the fixture, counted from its source (not from the export)."""
    nb = nbformat.read(SMALL, as_version=4)
    md = "\n".join(c.source for c in nb.cells if c.cell_type == "markdown")
    code = "\n".join(c.source for c in nb.cells if c.cell_type == "code")
    display = len(re.findall(r"\$\$.+?\$\$", md, flags=re.S))
    inline = len(re.findall(r"(?<!\$)\$[^$]+\$(?!\$)", re.sub(r"\$\$.+?\$\$", "", md, flags=re.S)))
    return inline + display, code.count("go.Figure("), code.count("Figure(figsize")


def test_fixture_is_what_the_tests_assume():
    assert _fixture_counts() == (N_MATHS, N_PLOTLY, N_MATPLOTLIB)
    nb = nbformat.read(SMALL, as_version=4)
    assert not any(c.get("outputs") for c in nb.cells if c.cell_type == "code")


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    out = tmp_path_factory.mktemp("export") / "small.html"
    assert main(["export", str(SMALL), "--to", "html", "--execute", "--out", str(out)]) == 0
    return out


def test_html_has_no_remote_reference(exported):
    page = exported.read_text(encoding="utf-8")
    tags = re.findall(r"<(?:script|link|img|iframe)\b[^>]*>", page, flags=re.I)
    remote = [t for t in tags if re.search(r"""(?:src|href)\s*=\s*["']?(?:https?:)?//""", t)]
    assert remote == []
    assert page.count("Plotly.newPlot(") == N_PLOTLY          # each figure, drawn once
    assert len(re.findall(r"<script>\s*/\*!? *For license information", page)) <= 1
    assert "application/vnd.plotly.v1+json" not in page
    assert page.count("data:image/png;base64,") >= N_MATPLOTLIB
    assert "cdnjs" not in page and "require.min.js" not in page


def _launch(pw):
    return pw.chromium.launch(
        executable_path=require_chromium(),
        args=["--no-sandbox", "--disable-background-networking", "--disable-component-update",
              "--no-first-run", "--enable-unsafe-swiftshader"])


@pytest.mark.browser
def test_html_is_self_contained_in_chromium(exported):
    require_chromium()
    from playwright.sync_api import sync_playwright

    url = exported.resolve().as_uri()
    requests, errors = [], []
    with sync_playwright() as pw:
        browser = _launch(pw)
        try:
            context = browser.new_context()

            def route(r):
                requests.append(r.request.url)
                if r.request.url == url or r.request.url.startswith("data:"):
                    r.continue_()
                else:
                    r.abort()

            context.route("**/*", route)
            page = context.new_page()
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.set_default_timeout(180_000)        # 7 MB of inline scripts on a slow machine
            page.goto(url, wait_until="load")
            page.wait_for_function(
                "window.MathJax && MathJax.startup && MathJax.startup.promise"
                " && MathJax.startup.promise.then(() => true)", timeout=180_000)
            page.evaluate("MathJax.startup.promise")
            page.wait_for_function(
                f"document.querySelectorAll('.js-plotly-plot .main-svg').length >= {N_PLOTLY}",
                timeout=180_000)
            got = page.evaluate("""() => ({
                maths: document.querySelectorAll('mjx-container').length,
                display: document.querySelectorAll('mjx-container[display="true"]').length,
                svgMaths: document.querySelectorAll('mjx-container svg').length,
                text: document.body.innerText,
                plots: Array.from(document.querySelectorAll('.js-plotly-plot')).map((d) => ({
                    traces: d.data.length,
                    points: d._fullData[0]._length,
                    lines: Array.from(d.querySelectorAll('path.js-line'))
                                .map((p) => (p.getAttribute('d') || '').length),
                    canvases: d.querySelectorAll('canvas').length})),
            })""")
            # The 3D scene really drew: some canvas pixel is not the background.
            page.locator(".js-plotly-plot").nth(1).scroll_into_view_if_needed()
            shot = page.locator(".js-plotly-plot").nth(1).screenshot()
        finally:
            browser.close()
    assert requests == [url]
    assert errors == []
    assert got["maths"] == N_MATHS and got["display"] == 1 and got["svgMaths"] == N_MATHS
    assert "\\sqrt" not in got["text"] and "t_{\\rm" not in got["text"]
    plots = got["plots"]
    assert len(plots) == N_PLOTLY
    assert plots[0]["points"] == 50 and max(plots[0]["lines"]) > 100   # the 2D curve is drawn
    assert plots[1]["points"] == 30 and plots[1]["canvases"] >= 1       # the 3D scene
    from io import BytesIO

    from PIL import Image

    img = Image.open(BytesIO(shot)).convert("RGB")
    colours = img.getcolors(maxcolors=1 << 20)
    assert colours is not None and len(colours) > 20                   # not a blank box


def _pdf_facts(path):
    from pypdf import PdfReader

    reader = PdfReader(str(path))
    facts = []
    for page in reader.pages:
        fonts, unembedded = 0, []
        res = page.get("/Resources") or {}
        for name, ref in (res.get("/Font") or {}).items():
            font = ref.get_object()
            fonts += 1
            if font.get("/Subtype") == "/Type3":
                continue                      # glyphs drawn in the file itself
            desc = font.get("/FontDescriptor")
            if desc is None and "/DescendantFonts" in font:
                desc = font["/DescendantFonts"][0].get_object().get("/FontDescriptor")
            desc = desc.get_object() if desc is not None else {}
            if not any(k in desc for k in ("/FontFile", "/FontFile2", "/FontFile3")):
                unembedded.append(str(font.get("/BaseFont", name)))
        text = unicodedata.normalize("NFKC", page.extract_text() or "")   # "ﬁ" -> "fi"
        facts.append({"text": text, "images": len(page.images),
                      "fonts": fonts, "unembedded": unembedded})
    return facts


@pytest.mark.browser
def test_pdf_export(tmp_path):
    require_chromium()
    out = tmp_path / "small.pdf"
    assert main(["export", str(SMALL), "--to", "pdf", "--execute", "--out", str(out)]) == 0
    pages = _pdf_facts(out)
    assert 1 <= len(pages) <= 4
    assert sum(p["images"] for p in pages) == N_PLOTLY + N_MATPLOTLIB
    assert all(p["unembedded"] == [] for p in pages)
    assert all(p["fonts"] > 0 for p in pages)
    text = "\n".join(p["text"] for p in pages)
    assert "A small notebook to export" in text and "A matplotlib figure" in text
    assert "\\sqrt" not in text                                   # maths typeset, not raw
    for k, p in enumerate(pages, 1):                              # page numbers "k / n"
        assert re.search(rf"\b{k} / {len(pages)}\b", p["text"]), p["text"][-80:]
        body = p["text"].replace(f"{k} / {len(pages)}", "").strip()
        assert body or p["images"], f"page {k} is blank"


def test_jupyterlab_outputs_keep_their_figure(tmp_path):
    """Outputs saved by JupyterLab: plotly JSON only (dropped by nbconvert), a live widget."""
    import plotly.graph_objects as go

    fig = go.Figure(go.Scatter(x=[0, 1, 2], y=[3.25, 1.5, 2.75]))
    nb = nbformat.v4.new_notebook()
    cell = nbformat.v4.new_code_cell("fig")
    cell.outputs = [
        nbformat.v4.new_output("display_data", data={
            "application/vnd.plotly.v1+json": json.loads(fig.to_json()),
            "text/html": '<script src="https://cdn.plot.ly/plotly-2.js"></script><div></div>'}),
        nbformat.v4.new_output("display_data", data={
            "application/vnd.jupyter.widget-view+json": {"model_id": "abc", "version_major": 2,
                                                          "version_minor": 0},
            "text/plain": "VBox()"}),
    ]
    nb.cells = [cell]
    nb.metadata["widgets"] = {"application/vnd.jupyter.widget-state+json": {"state": {}}}
    src = tmp_path / "saved.ipynb"
    nbformat.write(nb, src)
    out = tmp_path / "saved.html"
    assert main(["export", str(src), "--to", "html", "--out", str(out)]) == 0
    page = out.read_text(encoding="utf-8")
    assert page.count("Plotly.newPlot(") == 1 and "3.25" in page
    assert 'src="https://cdn.plot.ly' not in page                 # the saved HTML is dropped
    assert "@jupyter-widgets/html-manager" not in page            # no widget manager (CDN)
    assert "needs a live kernel" in page


def _cli(*args, env=None):
    import os

    return subprocess.run([sys.executable, "-m", "relcourse.cli", *args], capture_output=True,
                          text=True, timeout=120, env={**os.environ, **(env or {})})


@pytest.mark.parametrize("args, code, words", [
    (["export", "no/such.ipynb", "--to", "html"], 2, "file not found"),
    (["export", "README.md", "--to", "html"], 2, ".ipynb"),
    (["export", str(SMALL), "--to", "pdf", "--out", "x.html"], 2, "--out must end in .pdf"),
    (["export", str(SMALL), "--to", "svg"], 2, "invalid choice"),
])
def test_bad_command_lines(args, code, words):
    r = _cli(*args)
    assert r.returncode == code
    assert len(r.stderr.strip().splitlines()) == 1 and words in r.stderr, r.stderr
    assert "Traceback" not in r.stderr


def test_broken_notebook_and_missing_chromium(tmp_path):
    bad = tmp_path / "bad.ipynb"
    bad.write_text("{not json", encoding="utf-8")
    r = _cli("export", str(bad), "--to", "html", "--out", str(tmp_path / "b.html"))
    assert r.returncode == 1 and "not a valid notebook" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
    r = _cli("export", str(SMALL), "--to", "pdf", "--out", str(tmp_path / "s.pdf"),
             env={"RELCOURSE_CHROMIUM": str(tmp_path / "no-chromium")})
    assert r.returncode == 1 and "chromium not found" in r.stderr, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "s.pdf").exists() and not (tmp_path / "b.html").exists()
