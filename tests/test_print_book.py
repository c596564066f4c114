"""``relcourse book --pdf``: the built book printed to one PDF by headless chromium.

Needs the built book (``relcourse book``; CI builds it before pytest) and chromium; without
them the browser test skips, except under ``CI=true``, where that is a failure. The whole
book takes several minutes to print on a 2-core machine (software WebGL draws each 3D
figure), so the test prints the first ``PAGES`` pages of the table of contents
(``--pages``; the root page and the first course chapters, with 2D and 3D figures) and
checks the PDF with pypdf against the HTML pages, read independently:

- one bookmark per HTML page, pointing at the PDF page that holds that page's title;
- at least one PDF page per HTML page, and no blank page (each has text besides its page
  number, or an image); every page carries its number;
- as many images on each chapter's pages as the chapter has figures outside folded
  solutions (plotly figures and ``<img>`` images of the HTML);
- every font embedded; maths typeset (no raw ``\\(``, ``$$``); no solution text (the
  solutions print folded) although the HTML has it.
"""

import html
import os
import re
import subprocess
import sys
import unicodedata
from html.parser import HTMLParser
from pathlib import Path

import pytest
from conftest import require_chromium

ROOT = Path(__file__).resolve().parents[1]
BOOK_HTML = ROOT / "book" / "_build" / "html"
PAGES = int(os.environ.get("RELCOURSE_PDF_PAGES", "4"))
IN_CI = os.environ.get("CI") == "true"


def _require_book():
    if (BOOK_HTML / "index.html").is_file():
        return
    if IN_CI:
        pytest.fail("the built book is required under CI=true (run `relcourse book` first)")
    pytest.skip("no built book (run `relcourse book` first)")


class _Figures(HTMLParser):
    """Counts an HTML page's figures outside folded solutions, and finds its title."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.stack = []           # for each open div: is it a solution?
        self.in_article = 0
        self.plotly = self.images = self.in_solution = 0
        self.title, self._h1 = None, None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        cls = (a.get("class") or "").split()
        if tag == "article" and "bd-article" in cls:
            self.in_article += 1
        if tag == "div":
            sol = "solution" in cls and "dropdown" in cls
            self.stack.append(sol)
            self.in_solution += sol
            if "plotly-graph-div" in cls and self.in_article and not self.in_solution:
                self.plotly += 1
        if tag == "img" and self.in_article and not self.in_solution:
            self.images += 1
        if tag == "h1" and self.title is None and self.in_article:
            self._h1 = []

    def handle_endtag(self, tag):
        if tag == "div" and self.stack:
            self.in_solution -= self.stack.pop()
        if tag == "article":
            self.in_article = max(0, self.in_article - 1)
        if tag == "h1" and self._h1 is not None:
            self.title = " ".join("".join(self._h1).replace("#", "").split())
            self._h1 = None

    def handle_data(self, data):
        if self._h1 is not None:
            self._h1.append(data)


def _toc_pages():
    """The root page and the toc pages of the sidebar, in order (read with a regex)."""
    index = (BOOK_HTML / "index.html").read_text()
    root = re.search(r"url=([^\"'>\s]+)", index).group(1)
    text = (BOOK_HTML / root).read_text()
    nav = text[text.index("bd-docs-nav"):]
    nav = nav[:nav.index("</nav>")]
    hrefs = re.findall(r'<a class="reference internal" href="([^"#]+)"', nav)
    pages = [root]
    for h in hrefs:
        if h not in pages:
            pages.append(h)
    return pages


def _norm(text):
    return " ".join(unicodedata.normalize("NFKC", text).split())


@pytest.fixture(scope="module")
def printed(tmp_path_factory):
    require_chromium()
    _require_book()
    out = tmp_path_factory.mktemp("bookpdf") / "book.pdf"
    r = subprocess.run([sys.executable, "-m", "relcourse.cli", "book", "--pdf", "--no-build",
                        "--pages", str(PAGES), "--out", str(out)],
                       capture_output=True, text=True, timeout=3600, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    return out, r.stdout


@pytest.mark.browser
def test_book_pdf(printed):
    from pypdf import PdfReader

    out, log = printed
    pages = _toc_pages()[:PAGES]
    expected = []
    for path in pages:
        parser = _Figures()
        parser.feed((BOOK_HTML / path).read_text())
        expected.append((path, parser.title, parser.plotly + parser.images))
    reader = PdfReader(str(out))
    n = len(reader.pages)
    texts = [_norm(p.extract_text() or "") for p in reader.pages]
    images = [len(p.images) for p in reader.pages]

    # Bookmarks: one per HTML page (the parts are groups above them), in order.
    def flat(items, depth=0):
        for it in items:
            if isinstance(it, list):
                yield from flat(it, depth + 1)
            else:
                yield it, depth

    marks = [(it.title, reader.get_destination_page_number(it))
             for it, _ in flat(reader.outline)]
    chapter_marks = [(t, p) for t, p in marks if t not in {"The course",
                                                           "For teachers and authors",
                                                           "Reference"}]
    assert len(chapter_marks) == len(pages)
    starts = [p for _, p in chapter_marks]
    assert starts == sorted(starts) and starts[0] == 0
    assert n >= len(pages)
    for (path, title, _), (_, start) in zip(expected, chapter_marks, strict=True):
        assert title and _norm(title) in texts[start], (path, title, texts[start][:200])

    # Figures: each chapter's PDF pages hold at least its printed figures.
    ends = [*starts[1:], n]
    for (path, _, figures), a, b in zip(expected, starts, ends, strict=True):
        assert sum(images[a:b]) >= figures, (path, figures, images[a:b])
    total_figures = sum(f for _, _, f in expected)
    assert total_figures >= 5                      # the sample really has figures
    assert sum(images) >= total_figures

    # Page numbers, no blank page, fonts embedded.
    for k, (text, imgs) in enumerate(zip(texts, images, strict=True), 1):
        assert text.endswith(str(k)), (k, text[-60:])
        body = text[: -len(str(k))].strip()
        assert body or imgs, f"PDF page {k} is blank"
    for k, page in enumerate(reader.pages, 1):
        fonts = (page.get("/Resources") or {}).get("/Font") or {}
        assert fonts, f"page {k} has no font"
        for ref in fonts.values():
            font = ref.get_object()
            if font.get("/Subtype") == "/Type3":
                continue
            desc = font.get("/FontDescriptor")
            if desc is None and "/DescendantFonts" in font:
                desc = font["/DescendantFonts"][0].get_object().get("/FontDescriptor")
            desc = desc.get_object()
            assert any(key in desc for key in ("/FontFile", "/FontFile2", "/FontFile3")), (
                k, font.get("/BaseFont"))

    # Maths typeset; solutions folded (the HTML has them, the PDF not).
    everything = "\n".join(texts)
    assert "\\(" not in everything and "$$" not in everything
    html_text = "".join(html.unescape((BOOK_HTML / p).read_text()) for p in pages)
    assert "# Worked solution" in html_text
    assert "# Worked solution" not in everything
    assert f"[{len(pages)}/{len(pages)}]" in log and f"wrote {out}: {n} pages" in log


def _cli(*args, env=None):
    return subprocess.run([sys.executable, "-m", "relcourse.cli", *args], capture_output=True,
                          text=True, timeout=120, cwd=ROOT, env={**os.environ, **(env or {})})


def test_pdf_errors_are_one_line(tmp_path):
    (tmp_path / "book").mkdir()
    r = _cli("book", "--pdf", "--no-build", "--book", str(tmp_path / "book"),
             "--out", str(tmp_path / "b.pdf"))
    if r.returncode == 1 and "chromium not found" in r.stderr:
        pass                                                  # no chromium here: also fine
    else:
        assert r.returncode == 1 and "no built book" in r.stderr, r.stderr
    r2 = _cli("book", "--pdf", "--no-build", "--book", str(tmp_path / "book"),
              env={"RELCOURSE_CHROMIUM": str(tmp_path / "nothing")})
    assert r2.returncode == 1 and "chromium not found" in r2.stderr, r2.stderr
    r3 = _cli("book", "--pages", "3")
    assert r3.returncode == 2 and "--pages needs --pdf" in r3.stderr
    r4 = _cli("book", "--pdf", "--out", str(tmp_path / "b.html"))
    assert r4.returncode == 2 and ".pdf" in r4.stderr
    for res in (r, r2, r3, r4):
        assert len(res.stderr.strip().splitlines()) == 1 and "Traceback" not in res.stderr
    assert not (tmp_path / "b.pdf").exists()
