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
tree is recorded and killed (process groups) at teardown. Without chromium (or
playwright) the tests skip, except under ``CI=true`` where they fail.
"""

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.request
import uuid
from pathlib import Path

import pytest
from conftest import require_chromium

pytestmark = pytest.mark.browser

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data"
EXPLORERS_NOTEBOOK = DATA / "explorers_test.ipynb"
ARTIFACTS = ROOT / "tests" / "artifacts"
CHROMIUM_ARGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
    "--no-first-run", "--disable-component-update", "--disable-sync",
    "--enable-unsafe-swiftshader",        # software WebGL for plotly's 3D scenes
]
BUSY_REPEATS = 5
WAIT_MS = 240_000                         # bound of one wait on a loaded 2-core machine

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


# --------------------------------------------------------------------------- processes
def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _descendants(pid):
    import psutil

    try:
        return psutil.Process(pid).children(recursive=True)
    except psutil.NoSuchProcess:
        return []


def _kill_tree(proc, extra=()):
    """SIGTERM the process group of ``proc`` (then SIGKILL); kill ``extra`` survivors too."""
    import psutil

    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=10)
    alive = []
    for p in extra:                            # kernels run in sessions of their own
        try:
            if p.is_running() and p.status() != psutil.STATUS_ZOMBIE:
                os.killpg(os.getpgid(p.pid), signal.SIGKILL)
                alive.append(p)
        except (psutil.NoSuchProcess, ProcessLookupError):
            pass
    psutil.wait_procs(alive, timeout=10)


def _wait_http(url, proc, timeout):
    t_end = time.monotonic() + timeout
    last = None
    while time.monotonic() < t_end:
        if proc.poll() is not None:
            raise RuntimeError(f"jupyter lab exited with code {proc.returncode}")
        try:
            with urllib.request.urlopen(url, timeout=5) as r:
                if r.status == 200:
                    return
        except OSError as exc:
            last = exc
        time.sleep(0.3)
    raise TimeoutError(f"jupyter lab did not answer at {url} within {timeout} s ({last})")


class Lab:
    """A running JupyterLab: base URL, token, and REST helpers for its kernels."""

    def __init__(self, base, token):
        self.base, self.token = base, token

    def url(self, path):
        return f"{self.base}{path}?token={self.token}"

    def api(self, path, method="GET"):
        req = urllib.request.Request(self.url(path), method=method)
        with urllib.request.urlopen(req, timeout=30) as r:
            body = r.read()
        return json.loads(body) if body else None

    def shutdown_kernels(self, timeout=60):
        """Delete every session (and so its kernel); wait until no kernel is left."""
        for s in self.api("/api/sessions"):
            self.api(f"/api/sessions/{s['id']}", method="DELETE")
        for k in self.api("/api/kernels"):
            self.api(f"/api/kernels/{k['id']}", method="DELETE")
        t_end = time.monotonic() + timeout
        while self.api("/api/kernels"):
            if time.monotonic() > t_end:
                raise TimeoutError("kernels still running after shutdown")
            time.sleep(0.2)


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    """One JupyterLab server for the module, serving a copy of the test notebook."""
    require_chromium()
    tmp = tmp_path_factory.mktemp("lab")
    root = tmp / "root"
    root.mkdir()
    shutil.copy(EXPLORERS_NOTEBOOK, root / EXPLORERS_NOTEBOOK.name)
    env = dict(os.environ)
    env.pop("RELCOURSE_BOOK", None)            # live-kernel mode: real widgets
    for var, sub in [("JUPYTER_CONFIG_DIR", "config"), ("JUPYTER_RUNTIME_DIR", "runtime"),
                     ("JUPYTER_DATA_DIR", "data"), ("JUPYTERLAB_SETTINGS_DIR", "settings"),
                     ("JUPYTERLAB_WORKSPACES_DIR", "workspaces"), ("IPYTHONDIR", "ipython")]:
        (tmp / sub).mkdir()
        env[var] = str(tmp / sub)
    settings = {"notebook-extension/tracker": {"windowingMode": "none"},
                "apputils-extension/notification": {"fetchNews": "false",
                                                    "checkForUpdates": False}}
    for name, value in settings.items():
        ext, plugin = name.split("/")
        d = tmp / "settings" / "@jupyterlab" / ext
        d.mkdir(parents=True, exist_ok=True)
        (d / f"{plugin}.jupyterlab-settings").write_text(json.dumps(value))
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    port, token = _free_port(), uuid.uuid4().hex
    log_path = tmp / "lab.log"
    log = open(log_path, "wb")
    proc = subprocess.Popen(
        [sys.executable, "-m", "jupyter", "lab", "--no-browser", "--allow-root",
         "--ServerApp.ip=127.0.0.1", f"--ServerApp.port={port}", "--ServerApp.port_retries=0",
         f"--IdentityProvider.token={token}", f"--ServerApp.root_dir={root}",
         "--LabApp.news_url=", "--LabApp.expose_app_in_browser=True",
         "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate"],
        env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True,
    )
    seen = []
    try:
        _wait_http(f"http://127.0.0.1:{port}/api/status?token={token}", proc, timeout=120)
        lab = Lab(f"http://127.0.0.1:{port}", token)
        lab.track = lambda: seen.extend(p for p in _descendants(proc.pid) if p not in seen)
        yield lab
    except Exception:
        log.flush()
        print(log_path.read_text(errors="replace")[-3000:])
        raise
    finally:
        seen.extend(p for p in _descendants(proc.pid) if p not in seen)
        _kill_tree(proc, extra=seen)
        log.close()


@pytest.fixture(scope="module")
def browser(lab):
    """One headless chromium for the module (closed, and so killed, at the end)."""
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        if os.environ.get("CI") == "true":
            pytest.fail("playwright is required under CI=true (pip install -e '.[test]')")
        pytest.skip("playwright is not installed (pip install -e '.[test]')")
    with sync_playwright() as pw:
        b = pw.chromium.launch(executable_path="/usr/bin/chromium", args=CHROMIUM_ARGS,
                               headless=True)
        try:
            yield b
        finally:
            b.close()


@pytest.fixture(scope="module")
def context(lab, browser):
    """One browser context: pages reach only the lab server (and data:/blob: URLs)."""
    ctx = browser.new_context(viewport={"width": 1100, "height": 900})
    ctx.route("**/*", lambda route: route.continue_()
              if route.request.url.startswith((lab.base, "data:", "blob:"))
              else route.abort())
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
_KERNEL_IDLE = """() => {
    const w = window.jupyterapp && window.jupyterapp.shell.currentWidget;
    const k = w && w.sessionContext && w.sessionContext.session
              && w.sessionContext.session.kernel;
    return !!k && k.connectionStatus === 'connected' && k.status === 'idle';
}"""

_ALL_EXECUTED = """() => {
    const cells = Array.from(document.querySelectorAll('.jp-Notebook .jp-CodeCell'));
    return cells.length > 0 && cells.every(c => /\\[\\d+\\]/.test(
        (c.querySelector('.jp-InputPrompt') || {}).textContent || ''));
}"""

_EXECUTE = """async (code) => {
    const k = window.jupyterapp.shell.currentWidget.sessionContext.session.kernel;
    const future = k.requestExecute({code, store_history: false});
    let error = null;
    future.onIOPub = (msg) => {
        if (msg.header.msg_type === 'error') {
            error = msg.content.ename + ': ' + msg.content.evalue;
        }
    };
    await future.done;
    return error;
}"""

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

_ERRORS = """() => Array.from(document.querySelectorAll(
    '.jp-OutputArea-output[data-mime-type="application/vnd.jupyter.stderr"], ' +
    '.jp-OutputArea-output.jp-mod-error, .jp-RenderedText[data-mime-type*="error"]'))
    .map(e => e.textContent.slice(0, 500))"""


def _open_and_run(lab, context, notebook):
    """A new page with ``notebook`` open, its outputs cleared, all cells run.

    The kernel is the notebook's running one, else a new one. The page is a new JavaScript
    realm (nothing kept from an earlier page but the HTTP cache).
    """
    page = context.new_page()
    page.set_default_timeout(WAIT_MS)
    page.errors = []
    page.on("pageerror", lambda exc: page.errors.append(str(exc)))
    page.t0, page.phases = time.monotonic(), {}
    # a workspace of its own: nothing restored from an earlier page
    page.goto(f"{lab.base}/lab/workspaces/{uuid.uuid4().hex}/tree/{notebook.name}"
              f"?reset&token={lab.token}")
    try:
        page.wait_for_function(_KERNEL_IDLE, timeout=WAIT_MS)
        _mark(page, "open")
        lab.track()
        page.evaluate("() => window.jupyterapp.commands.execute('notebook:clear-all-cell-outputs')")
        page.evaluate("() => window.jupyterapp.commands.execute('notebook:run-all-cells')")
        page.wait_for_function(_ALL_EXECUTED, timeout=WAIT_MS)
        _mark(page, "run")
    except Exception:
        _fail_with_page(page, notebook.stem, "the notebook did not run")
    return page


def _mark(page, phase):
    """Seconds from the page's start to the end of ``phase`` (reported, never asserted)."""
    page.phases[phase] = round(time.monotonic() - page.t0, 1)


def _fail_with_page(page, name, message):
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / f"{name}_failed.png"))
    outputs = page.evaluate("() => Array.from(document.querySelectorAll("
                            "'.jp-OutputArea-output')).map(e => e.textContent.slice(0, 300))")
    pytest.fail(f"{message}; outputs: {outputs}; page errors: {page.errors}")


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
        page = _open_and_run(lab, context, EXPLORERS_NOTEBOOK)
        try:
            # every explorer drawn, or one drawn with fewer traces than it has
            try:
                page.wait_for_function(
                    f"(kinds) => {{ const s = ({_EXPLORERS_STATE})(); "
                    "return kinds.every(k => k in s); }",
                    arg=list(EXPLORERS), timeout=WAIT_MS)
            except Exception:
                _fail_with_page(page, f"explorers_{cpu_load}_{rep}",
                                f"not every explorer rendered (repetition {rep + 1}, "
                                f"{cpu_load}): {page.evaluate(_EXPLORERS_STATE)}")
            _mark(page, "drawn")
            drawn = page.evaluate(_EXPLORERS_STATE)
            for kind, exp in expected.items():
                assert drawn[kind]["traces"] == exp["traces"], (rep, cpu_load, kind, drawn[kind])
                assert drawn[kind]["title"] == exp["title"], (rep, cpu_load, kind, drawn[kind])
                assert not drawn[kind]["nowebgl"], (kind, "no WebGL")
            # the kernel -> browser updates arrive: every figure follows a t_obs change
            code = "\n".join(f"explorers[{k!r}].controls['t_obs'].value = {v!r}"
                             for k, v in NEW_T_OBS.items())
            assert page.evaluate(_EXECUTE, code) is None
            try:
                page.wait_for_function(
                    f"(exp) => {{ const s = ({_EXPLORERS_STATE})(); return Object.keys(exp)"
                    ".every(k => s[k] && s[k].title === exp[k]); }",
                    arg={k: v["moved_title"] for k, v in expected.items()}, timeout=WAIT_MS)
            except Exception:
                _fail_with_page(page, f"explorers_{cpu_load}_{rep}",
                                f"not every figure followed its t_obs (repetition {rep + 1}, "
                                f"{cpu_load}): {page.evaluate(_EXPLORERS_STATE)}")
            _mark(page, "followed")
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
                _fail_with_page(page, f"explorers_{cpu_load}_{rep}",
                                "explore_shape's figure did not follow its t_obs slider "
                                f"(repetition {rep + 1}, {cpu_load})")
            _mark(page, "keyboard")
            errors = page.evaluate(_ERRORS)
            assert errors == [], errors
            assert page.errors == [], page.errors
            if rep == 0:
                ARTIFACTS.mkdir(parents=True, exist_ok=True)
                page.screenshot(path=str(ARTIFACTS / f"explorers_{cpu_load}.png"))
            # the next repetition: a fresh page on the same kernel, no widget left in it
            close = "import ipywidgets\nipywidgets.Widget.close_all()"
            assert page.evaluate(_EXECUTE, close) is None
            passed = True
        finally:
            page.close()
            if rep == repeats - 1 or not passed:
                lab.shutdown_kernels()
        results.append(page.phases)
    print(f"\n{cpu_load}: {repeats} of {repeats} repetitions drew every explorer with all "
          f"its traces and followed t_obs; seconds from opening the page: {results}")
