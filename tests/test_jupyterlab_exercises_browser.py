"""The course notebooks' exercises in a real JupyterLab (headless chromium, playwright).

One JupyterLab server for the module, on a copy of ``notebooks/`` in a temporary root
(free port, token, ``--allow-root``, no browser, throwaway config, data, runtime, settings
and workspace directories), and one chromium page. Every course notebook (00-11 and the
template) is opened in turn, without running anything, and checked against its own
source (``.ipynb``), with jupyterlab-myst doing the rendering:

- every exercise is jupyterlab-myst's exercise box (``aside.myst-exercise`` with the
  exercise's label as id), titled "Exercise N (title)" with N its rank in the notebook;
- every ``solution-start`` cell shows the header "Solution to Exercise N" (a plain
  header: no dropdown chevron that would open an empty box);
- every cell of every solution is folded: a collapsed bar (JupyterLab's input
  placeholder) whose only text is the label line ``# Worked solution`` (or
  ``% Worked solution``), the cell's content not on the page; the first solution cell
  unfolds on a click and then shows its content;
- no raw MyST is visible anywhere in the notebook: no ``:label:``, ``{exercise}``,
  ``{solution-start}``, ``{solution-end}``, ``:class: dropdown``, ``NBVAL_``;
- maths is typeset: each visible markdown cell has exactly as many KaTeX elements as its
  source has ``$...$`` and ``$$...$$`` spans, no KaTeX error, and no ``$`` or TeX command
  (``\\beta``) left in its rendered text outside code;
- nothing is fetched from outside the machine (every other URL is blocked and reported:
  MathJax/KaTeX fonts and all come from the installed extensions) and no page error.

Screenshots: ``tests/artifacts/jupyterlab_exercise_folded.png`` and ``..._unfolded.png``.
The kernels that JupyterLab starts for the opened notebooks are shut down after each
notebook; the server (and any kernel left) is killed at the end, also on failure. Every
wait is on a condition, with generous bounds (the test must pass on a busy machine).
Without chromium or playwright the test skips, except under ``CI=true``.
"""

import re
import time
from pathlib import Path

import nbformat
import pytest
from _lab import lab_context, launch_chromium, run_lab
from conftest import require_chromium

pytestmark = pytest.mark.browser

ROOT = Path(__file__).resolve().parents[1]
NB_DIR = ROOT / "notebooks"
NOTEBOOKS = sorted(NB_DIR.glob("*.ipynb"))
ARTIFACTS = ROOT / "tests" / "artifacts"
SLOW = 180_000           # ms: the first load of JupyterLab on a loaded 2-core machine
RENDER = 120_000         # ms: a notebook opened, scrolled, a cell unfolded
STEP = 30_000            # ms: the cells in view rendered by jupyterlab-myst (about 1 s idle)
RAW = [":label:", "{exercise}", "{exercise-start}", "{solution-start}", "{solution-end}",
       "{solution}", ":class: dropdown", "NBVAL_"]
DIRECTIVE = re.compile(r"^\s*(`{3,}|:{3,})\{(?P<name>[a-z-]+)\}(?P<arg>.*)$")
LABEL_LINE = re.compile(r"^(#|%) Worked solution( \(continued\))?$")


# ------------------------------------------------------------------ the source side
def _math_spans(text):
    """Number of dollar-math spans ($...$ and $$...$$) in markdown ``text``, outside code.

    Fenced code blocks are dropped; a directive's fences (```{name} ... ```) and its
    ``:option:`` lines are dropped but its body kept (it is rendered); then code spans.
    """
    kept, stack = [], []            # stack: (fence, is_directive)
    for line in text.split("\n"):
        m = re.match(r"^\s*(`{3,}|~{3,}|:{3,})(.*)$", line)
        if m and stack and m.group(1)[0] == stack[-1][0][0] and \
                len(m.group(1)) >= len(stack[-1][0]) and not m.group(2).strip():
            stack.pop()
            continue
        if m and (not stack or stack[-1][1]):
            stack.append((m.group(1), m.group(2).strip().startswith("{")))
            continue
        if stack and not stack[-1][1]:
            continue                # inside a code block
        if stack and re.match(r"^\s*:[\w-]+:", line):
            continue                # a directive option
        kept.append(line)
    text = "\n".join(kept)
    text = re.sub(r"(`+)(?!`).+?(?<!`)\1(?!`)", "", text, flags=re.S)      # code spans
    text = text.replace("\\$", "")
    n_display = len(re.findall(r"\$\$.+?\$\$", text, flags=re.S))
    text = re.sub(r"\$\$.+?\$\$", "", text, flags=re.S)
    inline = r"(?<!\$)\$(?!\s)(?:[^$\n]|\n(?!\s*\n))+?(?<!\s)\$(?!\$)"  # not across a blank line
    return n_display + len(re.findall(inline, text))


def _plan(path):
    """What the page must show for notebook ``path``, from its .ipynb source."""
    nb = nbformat.read(path, as_version=4)
    cells, exercises, solutions = [], [], []
    open_label = None
    for i, cell in enumerate(nb.cells):
        src = cell.source
        m = DIRECTIVE.match(src.split("\n", 1)[0]) if cell.cell_type == "markdown" else None
        name = m.group("name") if m else None
        folded = bool(cell.metadata.get("jupyter", {}).get("source_hidden"))
        entry = {"i": i, "type": cell.cell_type, "folded": folded, "directive": name}
        if name == "exercise":
            label = re.search(r"^\s*:label:\s*(\S+)", src, re.M).group(1)
            exercises.append({"cell": i, "label": label, "title": m.group("arg").strip(),
                              "n": len(exercises) + 1})
        elif name == "solution-start":
            open_label = m.group("arg").strip()
            n = next(e["n"] for e in exercises if e["label"] == open_label)
            solutions.append({"cell": i, "label": open_label, "n": n, "cells": []})
        elif name == "solution-end":
            open_label = None
        elif open_label is not None:
            lines = src.split("\n")
            solutions[-1]["cells"].append({"cell": i, "type": cell.cell_type,
                                           "label": lines[0], "body": lines[1:]})
        if cell.cell_type == "markdown" and not folded:
            entry["math"] = _math_spans(src)
        cells.append(entry)
    return {"name": path.name, "n_cells": len(nb.cells), "cells": cells,
            "exercises": exercises, "solutions": solutions}


def test_math_span_counter():
    """The source-side counter the math check relies on."""
    assert _math_spans("$a$ and $$b$$, `$c$` and a price of \\$5") == 2
    assert _math_spans("$$\nx = 1\n$$\n\n```python\ny = '$z$'\n```\n$w_{em}$.") == 2
    assert _math_spans("No math: 5 $ and 6 $.") == 0
    assert _math_spans("$a =\nb$ but not $c\n\nd$") == 1
    directive = "````{exercise} T\n:label: x\n$a$ and `b`\n```python\n$c$\n```\n$$d$$\n````"
    assert _math_spans(directive) == 2


# ------------------------------------------------------------------ the server and browser
@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    """A JupyterLab on copies of the notebooks, with JupyterLab's default windowing."""
    require_chromium()
    with run_lab(tmp_path_factory.mktemp("jlab"), files=NOTEBOOKS, windowing=True) as lab:
        yield lab


@pytest.fixture(scope="module")
def page(lab):
    """One page of JupyterLab's file browser; requests leaving the machine are blocked
    and recorded (``page.relcourse["blocked"]``), page errors too (``["errors"]``)."""
    blocked, errors = [], []
    with launch_chromium() as browser:
        ctx = lab_context(lab, browser, viewport={"width": 1300, "height": 1000},
                          blocked=blocked)
        pg = ctx.new_page()
        pg.set_default_timeout(RENDER)
        pg.on("pageerror", lambda exc: errors.append(f"{exc} [{getattr(exc, 'stack', '')}"[:600]
                                                      + "]"))
        pg.goto(lab.url("/lab") + "&reset", timeout=SLOW)
        pg.wait_for_function("() => window.jupyterapp && window.jupyterapp.commands"
                             " && document.querySelector('.jp-DirListing-item')",
                             timeout=SLOW)
        pg.relcourse = {"lab": lab, "blocked": blocked, "errors": errors}
        yield pg


_OPEN = """async (path) => {
    const app = window.jupyterapp;
    const w = await app.commands.execute('docmanager:open', {path, factory: 'Notebook'});
    await w.context.ready;
    app.shell.activateById(w.id);
    return w.id;
}"""

_CLOSE = """async (id) => {
    const app = window.jupyterapp;
    for (const w of Array.from(app.shell.widgets('main'))) {
        if (w.id !== id) { continue; }
        w.context.model.dirty = false;      // unfolding a cell changed its metadata
        try { await w.sessionContext.shutdown(); } catch (e) { /* not started yet */ }
        w.dispose();
    }
}"""

# The state of cell ``i`` of notebook panel ``id`` and whether it is final: on the page,
# and a folded cell shows its collapsed bar, a markdown cell has jupyterlab-myst's
# rendering with all its formulas typeset (an exercise box its number).
_CELL_JS = r"""
const visible = (e) => !!e && e.getClientRects().length > 0;
const plain = (root) => {        // rendered text outside code and typeset maths
    const walker = document.createTreeWalker(root, NodeFilter.SHOW_TEXT, {acceptNode:
        (n) => n.parentElement.closest('code, pre, .katex, .katex-display')
            ? NodeFilter.FILTER_REJECT : NodeFilter.FILTER_ACCEPT});
    let s = '';
    while (walker.nextNode()) { s += walker.currentNode.nodeValue; }
    return s;
};
const cellState = (nb, i) => {
    const cell = nb.widgets[i], c = cell.node;
    const myst = c.querySelector('.jp-InputArea .myst');
    const ph = c.querySelector('.jp-InputPlaceholder');
    const ex = c.querySelector('aside.myst-exercise, details.myst-exercise');
    return {
        attached: cell.isAttached && document.body.contains(c),
        myst: visible(myst),
        katex: c.querySelectorAll('.katex').length,
        katexErrors: c.querySelectorAll('.katex-error').length,
        plain: visible(myst) ? plain(myst) : '',
        placeholder: visible(ph) ? ph.textContent.trim() : null,
        editorVisible: visible(c.querySelector('.jp-InputArea-editor')),
        outputVisible: visible(c.querySelector('.jp-OutputArea-output')),
        text: c.innerText,
        box: ex ? {tag: ex.tagName.toLowerCase(), id: ex.id,
                   title: (ex.querySelector('.myst-exercise-title') || {}).textContent || '',
                   body: (ex.querySelector('.myst-exercise-body') || {}).textContent || ''}
                : null,
    };
};
const isFinal = (p, nb, i) => {       // cheap: no layout-forcing text reads
    const cell = nb.widgets[i], c = cell.node;
    if (!cell.isAttached || !document.body.contains(c)) { return false; }
    if (p.folded) { return visible(c.querySelector('.jp-InputPlaceholder')); }
    if (p.type !== 'markdown') { return true; }
    const myst = c.querySelector('.jp-InputArea .myst');
    if (!visible(myst) || c.querySelectorAll('.katex').length < p.math) { return false; }
    if (p.directive !== 'exercise') { return true; }
    const t = c.querySelector('aside.myst-exercise .myst-exercise-title');
    return !!t && /^Exercise\s+\d/.test(t.textContent.trim());
};
const panelOf = (id) => Array.from(window.jupyterapp.shell.widgets('main'))
    .find((x) => x.id === id);
const scrollerOf = (nb) => nb.node.querySelector('.jp-WindowedPanel-outer') || nb.node;
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
// two frames: the browser has laid out what just came into view (content-visibility)
const frames = () => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
"""

# Is the notebook scrolled to its end?
_AT_END = "(id) => {" + _CELL_JS + """
    const o = scrollerOf(panelOf(id).content);
    return o.scrollTop + o.clientHeight >= o.scrollHeight - 2;
}"""

# Then reads the notebook from the top, cell by cell: brings cell i into view (at the top)
# unless it is already fully in view, waits (polling every 250 ms, never on every frame:
# jupyterlab-myst finishes a render in an idle callback, which constant polling would
# starve) until it is final, at most ``stepMs``, and records its state; the cells below it
# that are fully in view and final are recorded on the way. Returns the states, which were
# final, and the longest wait for a cell in view.
_READ = "async ([id, plan, stepMs]) => {" + _CELL_JS + """
    const nb = panelOf(id).content, outer = scrollerOf(nb);
    const n = nb.widgets.length, t0 = performance.now();
    const out = new Array(n).fill(null), final = new Array(n).fill(false);
    if (n !== plan.cells.length) {
        return {error: `${n} cells on the page, ${plan.cells.length} in the file`};
    }
    const fullyInView = (i) => {
        const c = nb.widgets[i];
        if (!c.isAttached) { return false; }
        const r = c.node.getBoundingClientRect(), box = outer.getBoundingClientRect();
        return r.height > 0 && r.top >= box.top - 1 && r.bottom <= box.bottom + 1;
    };
    let worst = {seconds: 0, cell: null}, scrolls = 0;
    for (let i = 0; i < n; i++) {
        if (out[i] !== null) { continue; }
        if (!fullyInView(i)) { await nb.scrollToItem(i, 'start'); scrolls += 1; }
        const t1 = performance.now();
        while (!isFinal(plan.cells[i], nb, i) && performance.now() - t1 < stepMs) {
            await sleep(250);
        }
        const waited = (performance.now() - t1) / 1000;
        if (waited > worst.seconds) { worst = {seconds: waited, cell: i}; }
        await frames();
        final[i] = isFinal(plan.cells[i], nb, i);
        out[i] = cellState(nb, i);
        for (let j = i + 1; j < n && fullyInView(j) && isFinal(plan.cells[j], nb, j); j++) {
            out[j] = cellState(nb, j);
            final[j] = true;
        }
    }
    return {cells: out, final, worst, scrolls, error: null,
            seconds: (performance.now() - t0) / 1000};
}"""


def _skim_to_end(page, panel, timeout=RENDER / 1000):
    """Scroll down the way a reader skims: mouse-wheel steps 0.1 s apart, to the end (twice
    at the bottom in a row: the height estimate grows as cells are measured)."""
    page.locator(f"#{panel} .jp-WindowedPanel-outer").first.hover()
    t_end = time.monotonic() + timeout
    at_end = 0
    while time.monotonic() < t_end:
        for _ in range(6):
            page.mouse.wheel(0, 900)
            page.wait_for_timeout(100)
        at_end = at_end + 1 if page.evaluate(_AT_END, panel) else 0
        if at_end >= 2:
            return
    raise AssertionError(f"could not scroll to the end of the notebook in {timeout:.0f} s")


def _shot(page, name, panel_id, cell_index):
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    page.evaluate("async ([id, i]) => { const w = Array.from(window.jupyterapp.shell"
                  ".widgets('main')).find((x) => x.id === id); "
                  "await w.content.scrollToItem(i, 'start'); }", [panel_id, cell_index])
    page.wait_for_function("() => new Promise((r) => requestAnimationFrame(() => "
                           "requestAnimationFrame(() => r(true))))")
    page.screenshot(path=str(ARTIFACTS / name))


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_exercises_render_in_jupyterlab(page, path):
    """Open, skim to the end, read back up: every cell as it must be, once in view."""
    plan = _plan(path)
    assert plan["exercises"] and plan["solutions"], f"{path.name}: no exercises to check"
    started = time.monotonic()
    panel = page.evaluate(_OPEN, path.name)
    try:
        page.wait_for_function("(id) => document.querySelector(`#${id} .jp-Notebook-cell`)",
                               arg=panel, timeout=RENDER, polling=250)
        t_skim = time.monotonic()
        _skim_to_end(page, panel)
        t_skim = time.monotonic() - t_skim
        scan = page.evaluate(_READ, [panel, plan, STEP])
        assert not scan["error"], f"{path.name}: {scan['error']}"
        missing = [i for i, c in enumerate(scan["cells"]) if not c or not c["attached"]]
        assert not missing, f"{path.name}: cells never on the page: {missing}"
        late = [i for i, ok in enumerate(scan["final"]) if not ok]
        if late:
            ARTIFACTS.mkdir(parents=True, exist_ok=True)
            page.screenshot(path=str(ARTIFACTS / f"jupyterlab_failed_{path.stem}.png"))
        _check(plan, scan["cells"])
        assert not late, (f"{path.name}: cells in view still not rendered after "
                          f"{STEP / 1000:.0f} s: {late}")
        _check_unfold(page, plan, panel)
    finally:
        page.evaluate(_CLOSE, panel)
        _shutdown_kernels(page.relcourse)
    assert page.relcourse["blocked"] == [], (
        f"requests leaving the machine: {page.relcourse['blocked'][:5]}")
    assert page.relcourse["errors"] == [], page.relcourse["errors"]
    print(f"{path.name}: {len(plan['cells'])} cells checked in "
          f"{time.monotonic() - started:.1f} s (skim {t_skim:.1f} s, read {scan['seconds']:.1f}"
          f" s in {scan['scrolls']} scrolls; longest wait for a cell in view "
          f"{scan['worst']['seconds']:.1f} s, cell {scan['worst']['cell']})")


def _shutdown_kernels(info):
    """Shut down every session left (JupyterLab starts a kernel per opened notebook)."""
    info["lab"].shutdown_kernels()


def _norm(text):
    """Whitespace collapsed and MyST's typographic quotes made plain."""
    for a, b in (("\xa0", " "), ("\u2019", "'"), ("\u2018", "'"), ("\u201c", '"'),
                 ("\u201d", '"')):
        text = text.replace(a, b)
    return re.sub(r"\s+", " ", text).strip()


def _check(plan, cells):
    name = plan["name"]
    for dom in cells:
        if dom and dom["box"]:
            dom["box"]["title"] = _norm(dom["box"]["title"])
    # The prose may show a marker as code (the template documents the format); rendered
    # text outside code, the folded bars and the code cells must not.
    seen = " ".join(c["plain"] + " " + (c["placeholder"] or "") for c in cells)
    raw = [r for r in RAW if r in seen]
    assert not raw, f"{name}: raw MyST visible in JupyterLab: {raw}"
    code = " ".join(c["text"] for c, p in zip(cells, plan["cells"], strict=True)
                    if p["type"] == "code")
    assert "NBVAL_" not in code, f"{name}: an nbval comment is visible"
    for c in plan["cells"]:
        dom = cells[c["i"]]
        where = f"{name}, cell {c['i']}"
        assert dom["attached"], f"{where}: never came on the page"
        if c["type"] == "markdown" and not c["folded"]:
            assert dom["myst"], (f"{where}: not rendered by jupyterlab-myst (raw or blank): "
                                 f"{dom['text'][:120]!r}")
            assert dom["katex"] == c["math"], (
                f"{where}: {dom['katex']} typeset formulas, the source has {c['math']}")
            assert dom["katexErrors"] == 0, f"{where}: KaTeX could not typeset a formula"
            leftover = re.findall(r"\$|\\[A-Za-z]{2,}", dom["plain"])
            assert not leftover, f"{where}: raw TeX in the rendered text: {leftover[:3]}"
        if not c["folded"]:
            assert dom["placeholder"] is None, f"{where}: folded but not a solution cell"
    for e in plan["exercises"]:
        box = cells[e["cell"]]["box"]
        assert box and box["tag"] == "aside" and box["id"] == e["label"], (name, e, box)
        title = f"Exercise {e['n']}" + (f" ({_norm(e['title'])})" if e["title"] else "")
        assert box["title"] == title, (name, box["title"], title)
        assert len(box["body"].strip()) > 20, f"{name}, {e['label']}: empty exercise box"
    for sol in plan["solutions"]:
        head = cells[sol["cell"]]
        assert head["box"] and head["box"]["tag"] == "aside", (
            f"{name}, {sol['label']}: the solution header should be a plain box "
            f"(no dropdown that opens an empty body): {head['box']}")
        assert f"Solution to Exercise {sol['n']}" in head["box"]["title"], head["box"]
        for c in sol["cells"]:
            dom = cells[c["cell"]]
            where = f"{name}, cell {c['cell']} ({sol['label']})"
            assert LABEL_LINE.match(c["label"]), f"{where}: unexpected first line {c!r}"
            assert dom["placeholder"] == c["label"], (
                f"{where}: not folded to its label bar: placeholder {dom['placeholder']!r}")
            assert not dom["editorVisible"] and not dom["outputVisible"] and not dom["myst"], (
                f"{where}: content visible while folded")
            body = [ln.strip() for ln in c["body"] if len(ln.strip()) > 12]
            shown = [ln for ln in body if ln in dom["text"]]
            assert not shown, f"{where}: solution text on the page while folded: {shown[:2]}"


_CELL_TEXT = """([id, i]) => Array.from(window.jupyterapp.shell.widgets('main'))
    .find((x) => x.id === id).content.widgets[i].node.innerText"""


def _check_unfold(page, plan, panel):
    """The first solution cell opens on a click on its bar (screenshots for notebook 00)."""
    first = plan["solutions"][0]["cells"][0]
    body = next(ln.strip() for ln in first["body"] if ln.strip())
    is_00 = plan["name"].startswith("00_")
    if is_00:
        _shot(page, "jupyterlab_exercise_folded.png", panel, plan["exercises"][0]["cell"])
    page.evaluate("async ([id, i]) => { const w = Array.from(window.jupyterapp.shell"
                  ".widgets('main')).find((x) => x.id === id); "
                  "await w.content.scrollToItem(i, 'center'); }", [panel, first["cell"]])
    page.locator(f"#{panel} .jp-Notebook-cell .jp-InputPlaceholder",
                 has_text=first["label"]).first.click()
    page.wait_for_function(
        """([id, i, body, md]) => {
            const c = Array.from(window.jupyterapp.shell.widgets('main'))
                .find((x) => x.id === id).content.widgets[i].node;
            const ph = c.querySelector('.jp-InputPlaceholder');
            return (!ph || ph.getClientRects().length === 0)
                && (md ? !!c.querySelector('.jp-InputArea .myst') : c.innerText.includes(body));
        }""", arg=[panel, first["cell"], body, first["type"] == "markdown"],
        timeout=RENDER, polling=250)
    text = page.evaluate(_CELL_TEXT, [panel, first["cell"]])
    if first["type"] == "code":
        assert body in text
    else:
        assert "Worked solution" not in text     # the MyST comment is not rendered
    if is_00:
        _shot(page, "jupyterlab_exercise_unfolded.png", panel, plan["exercises"][0]["cell"])
