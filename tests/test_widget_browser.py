"""The explorers in a real JupyterLab, driven in headless Debian chromium by playwright.

One JupyterLab server per module (127.0.0.1, free port, token, ``--allow-root``,
throwaway config, data, runtime, settings and workspace directories; notebook windowing
off, so that every output renders without scrolling) and one chromium. Every wait is on an
explicit condition with a generous bound (CI is a loaded 2-core machine); no fixed sleep
synchronises anything.

``tests/data/explorers_test.ipynb`` creates all five explorers and moves one of them in its
last cell. Each repetition opens it in a new page (a fresh JavaScript realm), runs all
cells and checks

1. every explorer's plotly graph in the page holds all its traces: their names and point
   counts and the title equal those of the same explorer built in this process (whose
   point counts tests/test_widgets.py checks against the pure update functions);
2. the kernel -> browser updates arrive: the test moves every explorer's ``t_obs`` from the
   kernel and every figure in the page follows;
3. the browser -> kernel -> browser path: ten ArrowRight presses on ``explore_shape``'s
   ``t_obs`` slider, and its figure follows;
4. no error output, no page error.

Once at idle (a new kernel), and 5 times while two spinning processes load both cores
(started by a fixture and always killed): the first on a new kernel, the next ones on the
same kernel with every widget closed in between.

No JupyterLab, kernel, chromium or load process survives the module: the server's process
tree is recorded and killed (process groups) at teardown (tests/_lab.py holds the lab,
chromium and page helpers shared with tests/test_notebooks_browser.py). Without chromium (or
playwright) the tests skip, except under ``CI=true`` where they fail.
"""

import os
import subprocess
import sys
from pathlib import Path

import pytest
from _lab import (
    ARTIFACTS,
    ERRORS,
    WAIT_MS,
    execute,
    fail_with_page,
    lab_context,
    launch_chromium,
    mark,
    open_and_run,
    run_lab,
)
from conftest import require_chromium

pytestmark = pytest.mark.browser

EXPLORERS_NOTEBOOK = Path(__file__).resolve().parent / "data" / "explorers_test.ipynb"
BUSY_REPEATS = 5

# kind (DOM class relcourse-explorer-<kind>) -> the call in explorers_test.ipynb
EXPLORERS = {"shape": "explore_shape", "lightcone": "explore_lightcone",
             "doppler": "explore_doppler", "camera": "explore_camera",
             "born-rigid": "explore_born_rigid"}
# t_obs the notebook's last cell sets (before the figure can have reached the browser)
NOTEBOOK_T_OBS = {"lightcone": 1.5}
# t_obs the test sets from the kernel (each differs from the one before)
NEW_T_OBS = {"shape": 1.0, "lightcone": 2.0, "doppler": -2.0, "camera": 2.0,
             "born-rigid": 2.0}
KEY_STEPS = 10                            # ArrowRight presses on explore_shape's t_obs


# --------------------------------------------------------------------------- fixtures
@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    """One JupyterLab server for the module, serving a copy of the test notebook."""
    require_chromium()
    with run_lab(tmp_path_factory.mktemp("lab"), files=[EXPLORERS_NOTEBOOK]) as lab:
        yield lab


@pytest.fixture(scope="module")
def browser(lab):
    """One headless chromium for the module (closed, and so killed, at the end)."""
    with launch_chromium() as b:
        yield b


@pytest.fixture(scope="module")
def context(lab, browser):
    """One browser context: pages reach only the lab server (and data:/blob: URLs)."""
    ctx = lab_context(lab, browser)
    try:
        yield ctx
    finally:
        ctx.close()


@pytest.fixture
def cpu_load(request):
    """``"busy"``: two processes spinning on the CPU for the test's duration; ``"idle"``."""
    procs = []
    if request.param == "busy":
        procs = [subprocess.Popen([sys.executable, "-c", "while True: pass"],
                                  start_new_session=True) for _ in range(2)]
    try:
        yield request.param
    finally:
        for p in procs:
            p.kill()
        for p in procs:
            p.wait(timeout=10)


# --------------------------------------------------------------------------- page helpers
# Per explorer: its plotly graph as drawn (trace names, x lengths, title), or null.
_EXPLORERS_STATE = """() => {
    const out = {};
    for (const box of document.querySelectorAll('.jp-OutputArea .relcourse-explorer')) {
        const kind = Array.from(box.classList).find(c => c.startsWith('relcourse-explorer-'));
        const gd = box.querySelector('.js-plotly-plot');
        if (!kind || !gd || !gd.data || !gd._fullLayout || !gd.querySelector('.main-svg')) {
            continue;
        }
        out[kind.slice('relcourse-explorer-'.length)] = {
            traces: gd.data.map(t => [t.name || '', t.x == null ? -1 : t.x.length]),
            title: (gd.layout && gd.layout.title && gd.layout.title.text) || '',
            nowebgl: (gd.textContent || '').includes('WebGL'),
        };
    }
    return out;
}"""


# --------------------------------------------------------------------------- tests
def _press_slider(page, kind, name, steps):
    """Focus the handle of an explorer's slider and press ArrowRight ``steps`` times."""
    slider = page.locator(f".relcourse-explorer-{kind} .widget-slider", has_text=name).first
    handle = slider.locator(".noUi-handle").first
    handle.focus()
    for _ in range(steps):
        handle.press("ArrowRight")


@pytest.fixture(scope="module")
def expected():
    """Each explorer built here: trace names and x lengths, and the title after a t_obs move.

    The explorers run the same code in the kernel, so the page must hold exactly these
    traces (the point counts are checked against the pure update functions in
    tests/test_widgets.py).
    """
    from relcourse import widgets

    old = os.environ.pop("RELCOURSE_BOOK", None)      # live-kernel mode, as in the lab
    out = {}
    for kind, fn in EXPLORERS.items():
        ex = getattr(widgets, fn)()
        if kind in NOTEBOOK_T_OBS:
            ex.controls["t_obs"].value = NOTEBOOK_T_OBS[kind]
        traces = [[t.name or "", -1 if getattr(t, "x", None) is None else len(t.x)]
                  for t in ex.figure.data]          # (an Image trace has no x)
        title0 = ex.figure.layout.title.text
        ex.controls["t_obs"].value = NEW_T_OBS[kind]
        out[kind] = {"traces": traces, "title": title0,
                     "moved_title": ex.figure.layout.title.text}
        assert out[kind]["moved_title"] != title0
        if kind == "shape":                 # then 10 steps of the slider's keyboard
            s = ex.controls["t_obs"]
            s.value = NEW_T_OBS[kind] + KEY_STEPS * s.step
            out[kind]["keyed_title"] = ex.figure.layout.title.text
        ex.close()
    if old is not None:
        os.environ["RELCOURSE_BOOK"] = old
    return out


@pytest.mark.parametrize("cpu_load", ["idle", "busy"], indirect=True)
def test_every_explorer_renders_all_traces(lab, context, expected, cpu_load):
    repeats = BUSY_REPEATS if cpu_load == "busy" else 1
    lab.shutdown_kernels()                     # the first repetition starts a new kernel
    results = []
    for rep in range(repeats):
        passed = False
        page = open_and_run(lab, context, EXPLORERS_NOTEBOOK)
        try:
            # every explorer drawn, or one drawn with fewer traces than it has
            try:
                page.wait_for_function(
                    f"(kinds) => {{ const s = ({_EXPLORERS_STATE})(); "
                    "return kinds.every(k => k in s); }",
                    arg=list(EXPLORERS), timeout=WAIT_MS)
            except Exception:
                fail_with_page(page, f"explorers_{cpu_load}_{rep}",
                                f"not every explorer rendered (repetition {rep + 1}, "
                                f"{cpu_load}): {page.evaluate(_EXPLORERS_STATE)}")
            mark(page, "drawn")
            drawn = page.evaluate(_EXPLORERS_STATE)
            for kind, exp in expected.items():
                assert drawn[kind]["traces"] == exp["traces"], (rep, cpu_load, kind, drawn[kind])
                assert drawn[kind]["title"] == exp["title"], (rep, cpu_load, kind, drawn[kind])
                assert not drawn[kind]["nowebgl"], (kind, "no WebGL")
            # the kernel -> browser updates arrive: every figure follows a t_obs change
            code = "\n".join(f"explorers[{k!r}].controls['t_obs'].value = {v!r}"
                             for k, v in NEW_T_OBS.items())
            assert execute(page, code) is None
            try:
                page.wait_for_function(
                    f"(exp) => {{ const s = ({_EXPLORERS_STATE})(); return Object.keys(exp)"
                    ".every(k => s[k] && s[k].title === exp[k]); }",
                    arg={k: v["moved_title"] for k, v in expected.items()}, timeout=WAIT_MS)
            except Exception:
                fail_with_page(page, f"explorers_{cpu_load}_{rep}",
                                f"not every figure followed its t_obs (repetition {rep + 1}, "
                                f"{cpu_load}): {page.evaluate(_EXPLORERS_STATE)}")
            mark(page, "followed")
            moved = page.evaluate(_EXPLORERS_STATE)
            for kind, exp in expected.items():
                assert len(moved[kind]["traces"]) == len(exp["traces"]), (kind, moved[kind])
            # as a student does it: the keyboard on a slider (browser -> kernel -> browser)
            _press_slider(page, "shape", "t_obs", KEY_STEPS)
            try:
                page.wait_for_function(
                    f"(t) => {{ const s = ({_EXPLORERS_STATE})(); "
                    "return s.shape && s.shape.title === t; }",
                    arg=expected["shape"]["keyed_title"], timeout=WAIT_MS)
            except Exception:
                fail_with_page(page, f"explorers_{cpu_load}_{rep}",
                                "explore_shape's figure did not follow its t_obs slider "
                                f"(repetition {rep + 1}, {cpu_load})")
            mark(page, "keyboard")
            errors = page.evaluate(ERRORS)
            assert errors == [], errors
            assert page.errors == [], page.errors
            if rep == 0:
                ARTIFACTS.mkdir(parents=True, exist_ok=True)
                page.screenshot(path=str(ARTIFACTS / f"explorers_{cpu_load}.png"))
            # the next repetition: a fresh page on the same kernel, no widget left in it
            close = "import ipywidgets\nipywidgets.Widget.close_all()"
            assert execute(page, close) is None
            passed = True
        finally:
            page.close()
            if rep == repeats - 1 or not passed:
                lab.shutdown_kernels()
        results.append(page.phases)
    print(f"\n{cpu_load}: {repeats} of {repeats} repetitions drew every explorer with all "
          f"its traces and followed t_obs; seconds from opening the page: {results}")
