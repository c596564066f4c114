"""Every course notebook, Run All in a real JupyterLab (headless chromium, playwright).

One JupyterLab server for the module, on a copy of ``notebooks/`` (the course notebooks
are found by the glob ``notebooks/[0-9]*.ipynb``, so renamed or split notebooks are picked
up); one chromium, at most two notebook pages at a time (the second opens once the first
has started). Each notebook is opened in a page
of its own (a new kernel, notebook windowing off so that every output renders), its
outputs cleared, all its cells run; then, once every plotly figure has drawn (or a
generous bound has passed), the page is checked:

1. every plotly figure (``.js-plotly-plot`` in an output) has drawn: a 3D figure has a
   WebGL canvas of nonzero size whose context is alive, a 2D one an SVG main layer of
   nonzero size; no "WebGL is not supported" text; every plotly output holds its figure
   and no widget is stuck at "Loading widget";
2. no "Too many active WebGL contexts" or "WebGL context lost" console message, no
   ``webglcontextlost`` event;
3. no page error, no error or stderr output, Run All ran to the end;
4. at most :data:`MAX_WEBGL` live WebGL contexts in the page at any time (issue 12 item
   5's budget; Chromium drops the oldest beyond about 16). Every ``getContext('webgl*')``
   of the page is recorded by an init script (the count is of canvases holding a WebGL
   context, also those plotly creates only to probe for WebGL support, while they live in
   the document).

The kernel of each notebook is shut down as soon as its page is checked; the server (and
any kernel left) is killed at the end, also on failure. The test prints, per notebook, its
figures, drawn figures, peak live WebGL contexts and seconds, then fails listing every
notebook with a problem. Without chromium or playwright it skips, except under ``CI=true``.
"""

import os
import time
from pathlib import Path

import pytest
from _lab import (
    ARTIFACTS,
    ERRORS,
    KERNEL_IDLE,
    PANEL,
    lab_context,
    launch_chromium,
    open_notebook,
    run_all,
    run_lab,
)
from conftest import require_chromium

RUN_ALL = os.environ.get("CI") == "true" or os.environ.get("RELCOURSE_NOTEBOOK_BROWSER") == "1"

pytestmark = [
    pytest.mark.browser,
    # Run All of the 13 notebooks takes 4 minutes alone on a 2-core machine, up to 14 in
    # the full suite: CI runs it (CI=true); a local `pytest` skips it unless
    # RELCOURSE_NOTEBOOK_BROWSER=1.
    pytest.mark.skipif(not RUN_ALL, reason="Run All of every notebook in JupyterLab (4-14 "
                       "min): runs under CI=true or with RELCOURSE_NOTEBOOK_BROWSER=1"),
]

ROOT = Path(__file__).resolve().parents[1]
NB_DIR = ROOT / "notebooks"
NOTEBOOKS = sorted(NB_DIR.glob("[0-9]*.ipynb"))
MAX_WEBGL = 8                 # live WebGL contexts per notebook page (issue 12, item 5)
PARALLEL = 2                  # notebook pages at a time (2-core machine)
RUN_S = 600                   # bound for one notebook's Run All (a hang guard: 275 s seen
                              # for notebook 08 in CI, with every other test running)
DRAW_S = 300                  # bound for its figures to draw once the cells have run
WEBGL_WARNINGS = ("Too many active WebGL contexts", "WebGL context lost",
                  "CONTEXT_LOST_WEBGL")

# Records every WebGL context the page creates, and every context loss.
_INIT = """(() => {
    const made = [];
    const rc = window.__rcGL = {made, lost: 0, peak: 0};
    const live = () => made.filter(m => m.canvas.isConnected && !m.ctx.isContextLost()).length;
    rc.live = live;
    const orig = HTMLCanvasElement.prototype.getContext;
    HTMLCanvasElement.prototype.getContext = function (type, ...rest) {
        const ctx = orig.call(this, type, ...rest);
        if (ctx && /webgl/i.test(String(type)) && !made.some(m => m.ctx === ctx)) {
            made.push({canvas: this, ctx});
            queueMicrotask(() => { rc.peak = Math.max(rc.peak, live()); });
        }
        return ctx;
    };
    document.addEventListener('webglcontextlost', () => { rc.lost += 1; }, true);
})();"""

# What the page knows of the notebook's kernel (for a failure message).
_KERNEL_STATE = f"""(path) => {{ const app = window.jupyterapp; if (!app) return 'no app';
    const w = ({PANEL})(path);
    if (!w) return 'no notebook panel for ' + path + ' (main area: ' + Array.from(
        app.shell.widgets('main')).map((x) => x.id).join(', ') + ')';
    const sc = w.sessionContext, k = sc.session && sc.session.kernel;
    if (!k) return `no kernel; display status ${{sc.kernelDisplayStatus}}`;
    return `kernel ${{k.connectionStatus}}, ${{k.status}}`; }}"""

_RUN_DONE = f"""(path) => !!(window.__rcRun && window.__rcRun.done) && ({KERNEL_IDLE})(path)"""

# The page's plotly figures and WebGL contexts.
_STATE = """() => {
    const rc = window.__rcGL;
    const glOf = (c) => rc.made.find(m => m.canvas === c);
    const figs = Array.from(document.querySelectorAll('.jp-OutputArea .js-plotly-plot'));
    const why = (gd) => {
        if (!gd._fullLayout) return 'no layout';
        const svg = gd.querySelector('.main-svg');
        if (!svg) return 'no main-svg';
        if ((gd.textContent || '').includes('WebGL is not supported')) return 'no WebGL';
        const scenes = Object.keys(gd._fullLayout).filter(k => /^scene\\d*$/.test(k));
        if (scenes.length) {
            const gl = Array.from(gd.querySelectorAll('canvas')).filter(glOf);
            if (gl.length < 1) return 'no WebGL canvas';
            for (const c of gl) {
                if (glOf(c).ctx.isContextLost()) return 'WebGL context lost';
                if (!(c.width > 0 && c.height > 0)) return 'WebGL canvas of zero size';
            }
            return '';
        }
        const r = svg.getBoundingClientRect();
        return r.width > 0 && r.height > 0 ? '' : 'main-svg of zero size';
    };
    const undrawn = [];
    figs.forEach((gd, i) => { const w = why(gd); if (w) undrawn.push([i, w]); });
    const outs = Array.from(document.querySelectorAll(
        '.jp-OutputArea-output[data-mime-type="application/vnd.plotly.v1+json"]'));
    const empty = outs.filter(o => !o.querySelector('.js-plotly-plot')).length;
    const loading = Array.from(document.querySelectorAll('.jp-OutputArea-output'))
        .filter(o => /Loading widget|Error displaying widget/.test(o.textContent || '')).length;
    return {figures: figs.length, drawn: figs.length - undrawn.length, undrawn,
            empty_plotly_outputs: empty, loading_widgets: loading,
            live: rc.live(), peak: Math.max(rc.peak, rc.live()), created: rc.made.length,
            lost: rc.lost, run: window.__rcRun};
}"""

_ALL_DRAWN = f"""() => {{ const s = ({_STATE})();
    return s.undrawn.length === 0 && s.empty_plotly_outputs === 0 && s.loading_widgets === 0;
}}"""


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    """One JupyterLab server for the module, on a copy of notebooks/."""
    require_chromium()
    with run_lab(tmp_path_factory.mktemp("lab"), dirs=[NB_DIR]) as lab:
        yield lab


@pytest.fixture(scope="module")
def context(lab):
    """One chromium and one browser context (pages reach only the lab server)."""
    with launch_chromium() as browser:
        ctx = lab_context(lab, browser, viewport={"width": 1280, "height": 900})
        ctx.add_init_script(_INIT)
        try:
            yield ctx
        finally:
            ctx.close()


def _poll(page, js, arg=None):
    """``page.evaluate(js, arg)``, or None while the page is between two documents (JupyterLab
    rewrites its URL once after ``?reset``, which destroys the first execution context)."""
    try:
        return page.evaluate(js, arg)
    except Exception as exc:
        if "Execution context was destroyed" in str(exc):
            return None
        raise


class _Run:
    """One notebook in flight: its page, start time, phase and messages."""

    def __init__(self, lab, context, nb):
        self.nb, self.rel = nb, f"{NB_DIR.name}/{nb.name}"
        self.console = []
        self.t0 = time.monotonic()
        self.page = open_notebook(lab, context, self.rel, wait=False)
        self.page.on("console", lambda m: self.console.append(m.text))
        self.phase, self.t_phase = "open", self.t0
        self.result = None

    def step(self, lab):
        """Advance if the current phase's condition holds; True once checked."""
        page, now = self.page, time.monotonic()
        if self.phase == "open":
            if _poll(page, KERNEL_IDLE, self.rel):
                lab.track()
                run_all(page)
                self.phase, self.t_phase = "run", now
            elif now - self.t_phase > RUN_S:
                return self._finish("the notebook's kernel never became idle: "
                                    f"{_poll(page, _KERNEL_STATE, self.rel)}")
        elif self.phase == "run":
            if _poll(page, _RUN_DONE, self.rel):
                lab.track()
                self.t_run = now - self.t0
                self.phase, self.t_phase = "draw", now
            elif now - self.t_phase > RUN_S:
                return self._finish(f"Run All did not finish within {RUN_S:.0f} s")
        elif self.phase == "draw":
            if _poll(page, _ALL_DRAWN):
                return self._finish()
            if now - self.t_phase > DRAW_S:
                return self._finish(f"not every figure drew within {DRAW_S} s")
        return False

    def _finish(self, timeout=None):
        page = self.page
        state = page.evaluate(_STATE)
        errors = page.evaluate(ERRORS)
        problems = [timeout] if timeout else []
        run = state.pop("run") or {}
        if run.get("done") and not run.get("ok"):
            problems.append(f"Run All stopped early {run.get('error', '')}".strip())
        if state["undrawn"]:
            problems.append(f"figures not drawn (index, reason): {state['undrawn']}")
        if state["empty_plotly_outputs"] or state["loading_widgets"]:
            problems.append(f"{state['empty_plotly_outputs']} plotly outputs without a "
                            f"figure, {state['loading_widgets']} widgets not displayed")
        warnings = [m for m in self.console if any(w in m for w in WEBGL_WARNINGS)]
        if warnings or state["lost"]:
            problems.append(f"{state['lost']} WebGL contexts lost; console: {warnings[:3]}")
        if state["peak"] > MAX_WEBGL:
            problems.append(f"{state['peak']} live WebGL contexts (at most {MAX_WEBGL})")
        if errors:
            problems.append(f"error outputs: {errors}")
        if page.errors:
            problems.append(f"page errors: {page.errors}")
        if problems:
            ARTIFACTS.mkdir(parents=True, exist_ok=True)
            page.screenshot(path=str(ARTIFACTS / f"runall_{self.nb.stem}_failed.png"))
        self.result = {"notebook": self.nb.stem, **state, "problems": problems,
                       "run_s": round(getattr(self, "t_run", float("nan")), 1),
                       "seconds": round(time.monotonic() - self.t0, 1)}
        return True

    def close(self, lab):
        try:
            self.page.close()
        finally:
            lab.shutdown_session(self.rel)


def test_every_notebook_runs_and_draws_in_jupyterlab(lab, context):
    assert len(NOTEBOOKS) >= 12, NOTEBOOKS
    t0 = time.monotonic()
    todo, running, results = list(NOTEBOOKS), [], []
    try:
        while todo or running:
            # A page opens once no other page is still starting: two JupyterLab pages that
            # start at the same moment in one browser context race for their window names
            # (JupyterLab's WindowResolver, through localStorage: the page error 'Window
            # name candidate "null" already exists').
            while (todo and len(running) < PARALLEL
                   and all(r.phase != "open" for r in running)):
                running.append(_Run(lab, context, todo.pop(0)))
            for r in list(running):
                if r.step(lab):
                    running.remove(r)
                    r.close(lab)
                    results.append(r.result)
            if running:
                time.sleep(0.25)              # poll interval of the conditions above
    finally:
        for r in running:
            r.close(lab)
    total = time.monotonic() - t0
    lines = [f"{'notebook':42} figures drawn webgl(peak/created) run_s seconds"]
    for r in sorted(results, key=lambda r: r["notebook"]):
        lines.append(f"{r['notebook']:42} {r['figures']:7} {r['drawn']:5} "
                     f"{r['peak']:5}/{r['created']:<8} {r['run_s']:5} {r['seconds']:7}")
    print("\n" + "\n".join(lines) + f"\ntotal {total:.0f} s for {len(results)} notebooks")
    failed = {r["notebook"]: r["problems"] for r in results if r["problems"]}
    assert len(results) == len(NOTEBOOKS)
    assert not failed, "\n".join(f"{k}: {v}" for k, v in failed.items())
