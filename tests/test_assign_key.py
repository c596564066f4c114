"""``relcourse assign --key DIR``: the answer key of the fixture notebook.

The key is the teacher's version executed in a fresh kernel, so each worked solution shows
its computed result (the tokens cannot be decoded by design); as .ipynb and as HTML that
loads nothing from the network (MathJax and plotly.js from the key's ``_static`` folder),
checked in a real browser (headless chromium): the maths is typeset, the plotly figure
drawn, and every request is a local file.
"""

import json
import re
import shutil
from html.parser import HTMLParser
from pathlib import Path

import nbformat
import pytest

from relcourse.cli import main

DATA = Path(__file__).resolve().parent / "data" / "teach_course"
FIXTURE = DATA / "01_teach_fixture.ipynb"
CHROMIUM = "/usr/bin/chromium"


@pytest.fixture(scope="module")
def key(tmp_path_factory):
    out = tmp_path_factory.mktemp("key") / "key"
    assert main(["assign", "--key", str(out), "--notebooks", str(DATA), "--timeout",
                 "120"]) == 0
    return out


def _raw_exercises():
    """(label, points, kind) from the fixture's JSON, independently of the model."""
    raw = json.loads(FIXTURE.read_text())
    found = []
    for cell in raw["cells"]:
        text = "".join(cell["source"])
        m = re.search(r":label: (\S+)", text)
        if cell["cell_type"] == "markdown" and "{exercise}" in text and m:
            meta = cell["metadata"].get("relcourse", {})
            found.append((m.group(1), meta.get("points", 1), meta.get("kind", "numeric")))
    return found


def test_the_key_notebook_has_solutions_rubrics_and_their_results(key):
    nb = nbformat.read(key / FIXTURE.name, as_version=4)
    text = "\n".join(c.source for c in nb.cells)
    assert "SECRET-MODEL-ANSWER" in text and "SECRET-RUBRIC" in text
    assert not any(c.metadata.get("jupyter", {}).get("source_hidden") for c in nb.cells)
    outputs = "\n".join(o.get("text", "") for c in nb.cells if c.cell_type == "code"
                        for o in c.outputs)
    # the worked solutions ran: their computed values (independent: 1/2 and sqrt(2))
    assert f"half = {1 / 2}" in outputs and f"root = {2 ** 0.5}" in outputs
    assert "✓ half: correct." in outputs and "✓ root: correct." in outputs
    notes = [c.source for c in nb.cells if "answer-key" in c.metadata.get("tags", [])]
    assert len(notes) == len(_raw_exercises())
    for note, (label, points, kind) in zip(notes, _raw_exercises(), strict=True):
        assert note.startswith(f"**Answer key, {label}**: {kind}, {points} point")
    nbformat.validate(nb)
    # the original is unchanged (no outputs stored in the fixture)
    assert all(not c.get("outputs") for c in nbformat.read(FIXTURE, as_version=4).cells
               if c.cell_type == "code")


class _Links(HTMLParser):
    def __init__(self):
        super().__init__()
        self.urls = []

    def handle_starttag(self, tag, attrs):     # what loads: src, and <link href>
        self.urls += [v for k, v in attrs
                      if v and (k == "src" or (k == "href" and tag == "link"))]


def test_hyperlinks_are_allowed_but_loaded_resources_are_not():
    from relcourse.cli.assign import REMOTE

    assert not REMOTE.search('<a href="https://trimesh.org">trimesh</a>')
    for bad in ('<script src="https://cdn.x/a.js">', "<img src='//x/y.png'>",
                '<link rel="stylesheet" href="https://x/s.css">',
                "<style>@import 'https://x/s.css';</style>", "url( https://x/f.woff)"):
        assert REMOTE.search(bad), bad


def test_the_key_html_loads_only_local_files(key):
    html = (key / (FIXTURE.stem + ".html")).read_text()
    parser = _Links()
    parser.feed(html)
    assert parser.urls, "no src at all"
    for url in parser.urls:
        assert not re.match(r"^(https?:)?//", url), url
        if not url.startswith(("#", "data:")):
            assert (key / url).is_file(), url
    assert "_static/mathjax/tex-svg-full.js" in parser.urls
    assert "_static/plotly.min.js" in parser.urls
    assert not re.search(r"url\(\s*['\"]?(https?:)?//", html)
    assert "SECRET-RUBRIC" in html and "{solution-start}" not in html
    assert html.count("Plotly.newPlot") == 1         # the figure, no copy of plotly.js inline
    assert "require.min.js" not in html


def test_the_key_html_in_a_browser(key, tmp_path):
    sync_api = pytest.importorskip("playwright.sync_api")
    if not Path(CHROMIUM).exists():
        pytest.skip("chromium not found at /usr/bin/chromium")
    shutil.copytree(key, tmp_path / "copy")          # the folder works wherever it goes
    page_url = (tmp_path / "copy" / (FIXTURE.stem + ".html")).as_uri()
    with sync_api.sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, headless=True,
                                     args=["--no-sandbox", "--enable-unsafe-swiftshader"])
        try:
            page = browser.new_page()
            requests, failed = [], []
            page.on("request", lambda r: requests.append(r.url))
            page.on("requestfailed", lambda r: failed.append(r.url))
            page.goto(page_url)
            page.wait_for_function("document.querySelectorAll('mjx-container').length >= 4",
                                   timeout=60_000)
            page.wait_for_selector(".js-plotly-plot .main-svg", timeout=60_000)
            n_points = page.eval_on_selector_all(".js-plotly-plot .scatterlayer .point",
                                                 "els => els.length")
            page.screenshot(path=str(tmp_path / "key.png"), full_page=True)
        finally:
            browser.close()
    assert n_points == 3                             # the fixture's figure has 3 points
    assert not failed, failed
    assert requests and all(u.startswith("file://") for u in requests), requests


def test_key_refuses_to_overwrite_and_to_share_a_folder(key, tmp_path, capsys):
    assert main(["assign", "--key", str(key), "--notebooks", str(DATA)]) == 2
    assert "--force" in capsys.readouterr().err
    assert main(["assign", "--key", str(tmp_path / "a"), "--out", str(tmp_path / "a"),
                 "--notebooks", str(DATA)]) == 2
    assert "different folders" in capsys.readouterr().err
    assert main(["assign", "--notebooks", str(DATA)]) == 2
    assert "required: --out DIR" in capsys.readouterr().err
    assert not (tmp_path / "a").exists()


def test_a_failing_solution_stops_the_key_naming_the_cell(tmp_path, capsys):
    src = tmp_path / "nbs"
    src.mkdir()
    nb = nbformat.read(FIXTURE, as_version=4)
    idx = next(i for i, c in enumerate(nb.cells) if "half = 1 / 2" in c.source)
    nb.cells[idx].source = nb.cells[idx].source.replace("half = 1 / 2", "half = 0.25")
    nbformat.write(nb, src / FIXTURE.name)
    out = tmp_path / "key"
    assert main(["assign", "--key", str(out), "--notebooks", str(src)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "WrongAnswer" in err, err
    assert f"{FIXTURE.name}, cell {idx}: the teacher's version fails" in err
    assert not out.exists()
