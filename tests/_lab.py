"""Shared helpers of the JupyterLab browser tests: a throwaway JupyterLab, chromium, pages.

- :func:`run_lab` starts one JupyterLab (127.0.0.1, free port, token, ``--allow-root``,
  throwaway config, data, runtime, settings and workspace directories; no news;
  notebook windowing off unless asked for, so that every output renders unscrolled) on
  a root holding the given files, records its process tree and kills it (process
  groups, kernels included) at the end.
- :func:`launch_chromium` starts Debian's headless chromium through playwright (software
  WebGL), and :func:`lab_context` a browser context that reaches only the lab server.
- :func:`open_and_run` opens a notebook in a new page, clears it and runs all cells.

Every wait is on an explicit condition with a generous bound (CI is a loaded 2-core
machine); no fixed sleep synchronises anything.
"""

import contextlib
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.parse
import urllib.request
import uuid
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
ARTIFACTS = ROOT / "tests" / "artifacts"
CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
    "--no-first-run", "--disable-component-update", "--disable-sync",
    "--enable-unsafe-swiftshader",        # software WebGL for plotly's 3D scenes
]
WAIT_MS = 240_000                         # bound of one wait on a loaded 2-core machine


# --------------------------------------------------------------------------- processes
def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def descendants(pid):
    import psutil

    try:
        return psutil.Process(pid).children(recursive=True)
    except psutil.NoSuchProcess:
        return []


def kill_tree(proc, extra=()):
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


def wait_http(url, proc, timeout):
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
    """A running JupyterLab: base URL, token, root directory, REST helpers for its kernels."""

    def __init__(self, base, token, root=None):
        self.base, self.token, self.root = base, token, root
        self.track = lambda: None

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

    def shutdown_session(self, path, timeout=60):
        """Delete the sessions of the notebook at ``path`` (relative to the root), and so
        their kernels; wait until those kernels are gone. Other notebooks' kernels live on."""
        kernels = set()
        for s in self.api("/api/sessions"):
            if s.get("path") == path:
                kernels.add(s["kernel"]["id"])
                self.api(f"/api/sessions/{s['id']}", method="DELETE")
        t_end = time.monotonic() + timeout
        while kernels & {k["id"] for k in self.api("/api/kernels")}:
            if time.monotonic() > t_end:
                raise TimeoutError(f"the kernel of {path} still runs after shutdown")
            time.sleep(0.2)


LAB_SETTINGS = {
    "notebook-extension/tracker": {"windowingMode": "none"},
    "apputils-extension/notification": {"fetchNews": "false", "checkForUpdates": False},
}


@contextlib.contextmanager
def run_lab(tmp, files=(), dirs=(), settings=None, windowing=False):
    """Context manager: a JupyterLab serving a root under ``tmp`` with copies of ``files``
    (and of the directories ``dirs``, by name); yields a :class:`Lab`.

    ``settings`` adds JupyterLab settings ({"@scope ext/plugin" or "ext/plugin": dict})
    to :data:`LAB_SETTINGS`. With ``windowing`` the notebook keeps JupyterLab's default
    windowing (cells render as they come into view, as a student has it). At the end the
    server's process tree is killed, also on failure.
    """
    tmp = Path(tmp)
    root = tmp / "root"
    root.mkdir()
    for f in files:
        shutil.copy(f, root / Path(f).name)
    for d in dirs:
        shutil.copytree(d, root / Path(d).name)
    env = dict(os.environ)
    env.pop("RELCOURSE_BOOK", None)            # live-kernel mode: real widgets
    for var, sub in [("JUPYTER_CONFIG_DIR", "config"), ("JUPYTER_RUNTIME_DIR", "runtime"),
                     ("JUPYTER_DATA_DIR", "data"), ("JUPYTERLAB_SETTINGS_DIR", "settings"),
                     ("JUPYTERLAB_WORKSPACES_DIR", "workspaces"), ("IPYTHONDIR", "ipython")]:
        (tmp / sub).mkdir()
        env[var] = str(tmp / sub)
    defaults = {k: v for k, v in LAB_SETTINGS.items()
                if not (windowing and k == "notebook-extension/tracker")}
    for name, value in {**defaults, **(settings or {})}.items():
        ext, plugin = name.split("/")
        scope = ext.split(" ")[0] if " " in ext else "@jupyterlab"
        ext = ext.split(" ")[-1]
        d = tmp / "settings" / scope / ext
        d.mkdir(parents=True, exist_ok=True)
        (d / f"{plugin}.jupyterlab-settings").write_text(json.dumps(value))
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    port, token = free_port(), uuid.uuid4().hex
    log_path = tmp / "lab.log"
    log = open(log_path, "wb")
    proc = subprocess.Popen(
        [sys.executable, "-m", "jupyter", "lab", "--no-browser", "--allow-root",
         "--ServerApp.ip=127.0.0.1", f"--ServerApp.port={port}", "--ServerApp.port_retries=0",
         f"--IdentityProvider.token={token}", f"--ServerApp.root_dir={root}",
         "--LabApp.news_url=", "--LabApp.expose_app_in_browser=True",
         # as `relcourse lab`: a browser too busy to answer pings keeps its kernel
         # connection (CI: a 90 s ping timeout lost a cell of a Run All, stuck at [*])
         "--ServerApp.websocket_ping_timeout=0",
         "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate"],
        env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True,
    )
    seen = []
    try:
        wait_http(f"http://127.0.0.1:{port}/api/status?token={token}", proc, timeout=120)
        lab = Lab(f"http://127.0.0.1:{port}", token, root)
        lab.track = lambda: seen.extend(p for p in descendants(proc.pid) if p not in seen)
        yield lab
    except Exception:
        log.flush()
        print(log_path.read_text(errors="replace")[-3000:])
        raise
    finally:
        seen.extend(p for p in descendants(proc.pid) if p not in seen)
        kill_tree(proc, extra=seen)
        log.close()


@contextlib.contextmanager
def launch_chromium():
    """Context manager: headless Debian chromium driven by playwright (closed at the end).

    Without playwright: skip, or fail under ``CI=true``.
    """
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        if os.environ.get("CI") == "true":
            pytest.fail("playwright is required under CI=true (pip install -e '.[test]')")
        pytest.skip("playwright is not installed (pip install -e '.[test]')")
    with sync_playwright() as pw:
        b = pw.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS, headless=True)
        try:
            yield b
        finally:
            b.close()


def lab_context(lab, browser, viewport=None, blocked=None):
    """A browser context whose pages reach only the lab server (and data:/blob: URLs).

    Blocked URLs are appended to the list ``blocked`` when given.
    """
    ctx = browser.new_context(viewport=viewport or {"width": 1100, "height": 900})

    def route(r):
        if r.request.url.startswith((lab.base, "data:", "blob:")):
            return r.continue_()
        if blocked is not None:
            blocked.append(r.request.url)
        return r.abort()

    ctx.route("**/*", route)
    return ctx


# --------------------------------------------------------------------------- page helpers
# The notebook panel of ``path`` (relative to the lab's root) in the page's main area,
# found by its path. Not ``shell.currentWidget``: that stays null until the panel has had
# the focus, which a notebook opened in a busy background page may never get (CI: a Run
# All waited 600 s on 'no current widget' while its notebook was open on screen).
PANEL = """(path) => (window.jupyterapp ? Array.from(window.jupyterapp.shell.widgets('main'))
    : []).find((w) => w.context && w.context.path === path && w.sessionContext) || null"""

KERNEL_IDLE = f"""(path) => {{
    const w = ({PANEL})(path);
    const k = w && w.sessionContext.session && w.sessionContext.session.kernel;
    return !!k && k.connectionStatus === 'connected' && k.status === 'idle';
}}"""

ALL_EXECUTED = """() => {
    const cells = Array.from(document.querySelectorAll('.jp-Notebook .jp-CodeCell'));
    return cells.length > 0 && cells.every(c => /\\[\\d+\\]/.test(
        (c.querySelector('.jp-InputPrompt') || {}).textContent || ''));
}"""

# Runs ``code`` in the kernel of the notebook ``path``; the error ('name: value') or null.
EXECUTE = f"""async ([path, code]) => {{
    const k = ({PANEL})(path).sessionContext.session.kernel;
    const future = k.requestExecute({{code, store_history: false}});
    let error = null;
    future.onIOPub = (msg) => {{
        if (msg.header.msg_type === 'error') {{
            error = msg.content.ename + ': ' + msg.content.evalue;
        }}
    }};
    await future.done;
    return error;
}}"""

ERRORS = """() => Array.from(document.querySelectorAll(
    '.jp-OutputArea-output[data-mime-type="application/vnd.jupyter.stderr"], ' +
    '.jp-OutputArea-output.jp-mod-error, .jp-RenderedText[data-mime-type*="error"]'))
    .map(e => e.textContent.slice(0, 500))"""


def open_notebook(lab, context, relpath, wait=True):
    """A new page with the notebook ``relpath`` (relative to the lab's root) open.

    The page has a workspace of its own (nothing restored from an earlier page), records
    its page errors in ``page.errors`` and its phases in ``page.phases``. With ``wait``
    it returns once the notebook's kernel is connected and idle.
    """
    page = context.new_page()
    page.set_default_timeout(WAIT_MS)
    page.errors = []
    page.on("pageerror", lambda exc: page.errors.append(str(exc)))
    page.t0, page.phases = time.monotonic(), {}
    page.nb_path = str(relpath)
    page.goto(f"{lab.base}/lab/workspaces/{uuid.uuid4().hex}/tree/"
              f"{urllib.parse.quote(str(relpath))}?reset&token={lab.token}")
    if wait:
        page.wait_for_function(KERNEL_IDLE, arg=page.nb_path, timeout=WAIT_MS)
        mark(page, "open")
        lab.track()
    return page


# Clears the outputs of the notebook ``path`` and runs all its cells; records in
# ``window.__rcRun`` when Run All has finished and how. The commands name the notebook's
# panel (``semanticWidget``), so they act on it even if it is not the current widget.
RUN_ALL = f"""(path) => {{
    window.__rcRun = {{done: false}};
    const app = window.jupyterapp, id = ({PANEL})(path).id;
    app.commands.execute('notebook:clear-all-cell-outputs', {{semanticWidget: id}});
    app.commands.execute('notebook:run-all-cells', {{semanticWidget: id}}).then(
        (ok) => {{ window.__rcRun = {{done: true, ok}}; }},
        (err) => {{ window.__rcRun = {{done: true, ok: false, error: String(err)}}; }});
}}"""


def run_all(page):
    """Clear every output of the page's notebook, then run all its cells (no wait)."""
    page.evaluate(RUN_ALL, page.nb_path)


def execute(page, code):
    """Run ``code`` in the kernel of the page's notebook; its error ('name: value') or None."""
    return page.evaluate(EXECUTE, [page.nb_path, code])


def open_and_run(lab, context, notebook):
    """A new page with ``notebook`` open, its outputs cleared, all cells run.

    The kernel is the notebook's running one, else a new one. The page is a new JavaScript
    realm (nothing kept from an earlier page but the HTTP cache).
    """
    page = open_notebook(lab, context, notebook.name, wait=False)
    try:
        page.wait_for_function(KERNEL_IDLE, arg=page.nb_path, timeout=WAIT_MS)
        mark(page, "open")
        lab.track()
        run_all(page)
        page.wait_for_function(ALL_EXECUTED, timeout=WAIT_MS)
        mark(page, "run")
    except Exception:
        fail_with_page(page, notebook.stem, "the notebook did not run")
    return page


def mark(page, phase):
    """Seconds from the page's start to the end of ``phase`` (reported, never asserted)."""
    page.phases[phase] = round(time.monotonic() - page.t0, 1)


def fail_with_page(page, name, message):
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / f"{name}_failed.png"))
    outputs = page.evaluate("() => Array.from(document.querySelectorAll("
                            "'.jp-OutputArea-output')).map(e => e.textContent.slice(0, 300))")
    pytest.fail(f"{message}; outputs: {outputs}; page errors: {page.errors}")
