"""``relcourse lab``: JupyterLab in a process group of its own, stopped as a whole.

Real servers are started in a subprocess (``relcourse lab --no-browser``) with private
Jupyter folders; a kernel is started through the REST API; then relcourse gets SIGTERM, or
SIGINT sent to its process group as a terminal's Ctrl-C does. Afterwards no process of the
server, its kernels or anything else started for the test may be left, and no
confirmation question may have been asked. The process-group logic itself is also tested
without Jupyter (:class:`relcourse.cli._process.ChildGroup`), including a child that
ignores SIGTERM and a grandchild in a session of its own (as Jupyter kernels are).
"""

import json
import os
import queue
import re
import shutil
import signal
import socket
import subprocess
import sys
import textwrap
import threading
import time
import urllib.request
from pathlib import Path

import psutil
import pytest

from relcourse.cli import lab as lab_cmd
from relcourse.cli._process import ChildGroup, StopRequested

ROOT = Path(__file__).resolve().parents[1]
EXE = Path(sys.executable).with_name("relcourse")
START = 180          # seconds for JupyterLab to answer (a busy 2-core machine)
PROMPT = "Shut down this Jupyter server"
_OPENER = urllib.request.build_opener(urllib.request.ProxyHandler({}))


def _ours(marker):
    """Running processes whose command line mentions ``marker`` (our temporary folder)."""
    found = []
    for p in psutil.process_iter(["cmdline"]):
        try:
            if any(marker in part for part in (p.info["cmdline"] or [])):
                found.append(p)
        except psutil.Error:  # pragma: no cover - raced with its exit
            pass
    return found


def _cmdline(p):
    try:
        return p.cmdline()
    except psutil.Error:
        return []


def _kill_all(procs):
    for p in procs:
        try:
            p.kill()
        except psutil.Error:
            pass
    psutil.wait_procs(procs, timeout=10)


class _Lab:
    """``relcourse lab --no-browser`` in a subprocess, with its output collected."""

    def __init__(self, tmp_path, *extra):
        self.marker = str(tmp_path)
        nbdir = tmp_path / "notebooks"
        nbdir.mkdir()
        for name in ("01_second.ipynb", "00_first.ipynb", "TEMPLATE.ipynb"):
            shutil.copy(ROOT / "notebooks" / "TEMPLATE.ipynb", nbdir / name)
        env = dict(os.environ, JUPYTER_CONFIG_DIR=str(tmp_path / "cfg"),
                   JUPYTER_RUNTIME_DIR=str(tmp_path / "rt"),
                   JUPYTER_DATA_DIR=str(tmp_path / "data"),
                   JUPYTERLAB_SETTINGS_DIR=str(tmp_path / "settings"),
                   JUPYTERLAB_WORKSPACES_DIR=str(tmp_path / "ws"))
        env.pop("RELCOURSE_DEBUG", None)
        self.proc = subprocess.Popen(
            [str(EXE), "lab", "--no-browser", "--notebooks", str(nbdir), *extra],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
            stdin=subprocess.DEVNULL, env=env, start_new_session=True)
        self.out, self.err, self.lines = [], [], queue.Queue()
        self.threads = [threading.Thread(target=self._pump, args=(s, acc), daemon=True)
                        for s, acc in ((self.proc.stdout, self.out),
                                       (self.proc.stderr, self.err))]
        for t in self.threads:
            t.start()
        self.known = {}

    def _pump(self, stream, acc):
        for line in stream:
            acc.append(line)
            if acc is self.out:
                self.lines.put(line)

    def url(self):
        deadline = time.monotonic() + START
        while time.monotonic() < deadline:
            try:
                line = self.lines.get(timeout=1)
            except queue.Empty:
                assert self.proc.poll() is None, "".join(self.out + self.err)
                continue
            m = re.search(r"relcourse lab: (http://127\.0\.0\.1:\d+/lab/tree/\S+)", line)
            if m:
                return m.group(1)
        pytest.fail(f"no URL within {START} s: {''.join(self.out + self.err)[-2000:]}")

    def remember(self):
        for p in psutil.Process(self.proc.pid).children(recursive=True):
            self.known[p.pid] = p
        return list(self.known.values())

    def wait(self, timeout=90):
        code = self.proc.wait(timeout=timeout)
        for t in self.threads:
            t.join(timeout=10)
        return code

    def close(self):
        """Leave nothing behind, also when the test failed."""
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait()
        _kill_all([p for p in self.known.values() if p.is_running()] + _ours(self.marker))
        for s in (self.proc.stdout, self.proc.stderr):
            s.close()


@pytest.fixture
def lab(tmp_path):
    running = []

    def start(*extra):
        running.append(_Lab(tmp_path, *extra))
        return running[-1]

    yield start
    for lab_ in running:
        lab_.close()


def _get(url, data=None):
    req = urllib.request.Request(url, data=data, method="POST" if data is not None else "GET")
    with _OPENER.open(req, timeout=10) as resp:
        return json.load(resp)


def _start_kernel(lab_, url):
    """Start a kernel through the REST API and wait until it answers (as a student's does)."""
    from jupyter_client import BlockingKernelClient

    base, token = url.split("/lab/")[0], url.split("token=")[1]
    kid = _get(f"{base}/api/kernels?token={token}", data=b'{"name": "python3"}')["id"]
    connection = Path(lab_.marker) / "rt" / f"kernel-{kid}.json"
    deadline = time.monotonic() + 90
    while not connection.exists():
        assert time.monotonic() < deadline, "no connection file"
        time.sleep(0.2)
    client = BlockingKernelClient(connection_file=str(connection))
    client.load_connection_file()
    # No heartbeat channel: under load a kernel may miss its 1 s heartbeat deadline, and
    # the client would call it dead; wait for its kernel_info reply instead.
    client.start_channels(hb=False)
    try:
        client.wait_for_ready(timeout=150)
    finally:
        client.stop_channels()
    kernels = [p for p in lab_.remember() if any(kid in part for part in _cmdline(p))]
    assert len(kernels) == 1
    return kernels[0]


def _assert_all_gone(lab_, procs):
    alive = [p for p in procs if p.is_running() and p.status() != psutil.STATUS_ZOMBIE]
    assert not alive, [" ".join(_cmdline(p))[:120] for p in alive]
    left = _ours(lab_.marker)
    assert not left, [" ".join(_cmdline(p))[:120] for p in left]


# ------------------------------------------------------------------ real servers
@pytest.mark.slow
def test_sigterm_stops_jupyterlab_and_its_kernels(lab):
    lab_ = lab()
    url = lab_.url()
    assert "/lab/tree/00_first.ipynb?token=" in url, url
    base, token = url.split("/lab/")[0], url.split("token=")[1]
    with _OPENER.open(url, timeout=10) as resp:
        assert "JupyterLab" in resp.read().decode()
    names = {c["name"] for c in _get(f"{base}/api/contents?token={token}")["content"]}
    assert names == {"00_first.ipynb", "01_second.ipynb", "TEMPLATE.ipynb"}
    # no news pop-up: the frontend asks only when the setting's value is "none"
    notif = _get(f"{base}/lab/api/settings/@jupyterlab/apputils-extension:notification"
                 f"?token={token}")
    props = notif["schema"]["properties"]
    assert props["fetchNews"]["default"] == "false" and "fetchNews" not in notif["settings"]
    assert props["checkForUpdates"]["default"] is False
    kernel = _start_kernel(lab_, url)
    server = psutil.Process(lab_.proc.pid).children()[0]
    # the kernel runs in a session of its own: signalling the server's group alone
    # would not reach it
    assert os.getsid(kernel.pid) != os.getsid(server.pid) != os.getsid(lab_.proc.pid)
    procs = lab_.remember()
    assert len(procs) >= 2
    os.kill(lab_.proc.pid, signal.SIGTERM)
    assert lab_.wait() == 0, "".join(lab_.err)[-2000:]
    out = "".join(lab_.out)
    assert "SIGTERM received, stopping JupyterLab and its kernels" in out
    assert out.rstrip().endswith("relcourse lab: stopped")
    _assert_all_gone(lab_, procs)
    assert "Traceback" not in "".join(lab_.err)


@pytest.mark.slow
def test_ctrl_c_stops_everything_without_a_question(lab):
    lab_ = lab()
    url = lab_.url()
    _start_kernel(lab_, url)
    procs = lab_.remember()
    os.killpg(lab_.proc.pid, signal.SIGINT)          # what the terminal does on Ctrl-C
    assert lab_.wait() == 0, "".join(lab_.err)[-2000:]
    text = "".join(lab_.out + lab_.err)
    assert PROMPT not in text and "y/[n]" not in text
    assert "SIGINT received" in text and "Traceback" not in text
    _assert_all_gone(lab_, procs)


def test_port_in_use_fails_before_printing_a_url(lab):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        lab_ = lab("--port", str(port))
        code = lab_.wait(timeout=60)
    assert code == 1
    assert "".join(lab_.out) == ""                                # no URL, no "Ctrl-C"
    err = "".join(lab_.err)
    assert err.count("\n") == 1, err
    assert err.startswith(f"relcourse lab: error: port {port} on 127.0.0.1 is in use")


def test_a_server_that_cannot_start_is_one_line(lab, tmp_path):
    (tmp_path / "cfg").mkdir()
    (tmp_path / "cfg" / "jupyter_server_config.json").write_text(
        '{"ServerApp": {"certfile": "/no/such/cert.pem"}}')
    lab_ = lab()
    assert lab_.wait(timeout=START) == 1
    assert "".join(lab_.out) == ""
    err = "".join(lab_.err)
    assert err.count("\n") == 1, err
    assert err.startswith("relcourse lab: error: JupyterLab did not start (exit 1): ")
    assert "/no/such/cert.pem" in err


def test_lab_command_line():
    cmd = lab_cmd.lab_command(Path("/x/notebooks"), "00_welcome.ipynb", 8899, "127.0.0.1",
                              False, "t")
    assert cmd[:3] == [sys.executable, "-m", "jupyterlab"]
    assert "--ServerApp.root_dir=/x/notebooks" in cmd and "--no-browser" in cmd
    assert "--LabApp.default_url=/lab/tree/00_welcome.ipynb" in cmd
    assert "--ServerApp.port_retries=0" in cmd and "--ServerApp.answer_yes=True" in cmd
    assert "--LabApp.news_url=None" in cmd
    assert ("--allow-root" in cmd) == (os.geteuid() == 0)


def test_lab_without_notebooks_is_an_error(tmp_path, capsys):
    from relcourse.cli import main

    assert main(["lab", "--notebooks", str(tmp_path)]) == 1
    assert "no course notebooks" in capsys.readouterr().err


# ------------------------------------------------------------------ the process group
_FAMILY = textwrap.dedent("""\
    import os, signal, subprocess, sys, time
    if sys.argv[1] == "ignore":
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
    # a grandchild in a session of its own, like a Jupyter kernel
    subprocess.Popen([sys.executable, "-c", "import time; time.sleep(300)", "{marker}"],
                     start_new_session=True)
    # and one in the child's own group
    subprocess.Popen([sys.executable, "-c", "import time; time.sleep(300)", "{marker}"])
    print("ready", flush=True)
    time.sleep(300)
    """)


def _family(tmp_path, mode, grace=15.0):
    script = tmp_path / "family.py"
    script.write_text(_FAMILY.format(marker=str(tmp_path)))
    return ChildGroup([sys.executable, str(script), mode, str(tmp_path)],
                      stdout=subprocess.PIPE, text=True, grace=grace)


def _ready(child):
    assert child.proc.stdout.readline() == "ready\n"
    deadline = time.monotonic() + 30
    while True:
        assert child.poll() is None                  # remembers the descendants
        if len(child._known) >= 2:
            return
        assert time.monotonic() < deadline
        time.sleep(0.05)


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT, signal.SIGHUP])
def test_a_signal_stops_the_child_and_its_descendants(tmp_path, sig):
    child = _family(tmp_path, "normal")
    try:
        with pytest.raises(StopRequested) as stop, child:
            _ready(child)
            os.kill(os.getpid(), sig)
            time.sleep(10)                               # interrupted by the handler
        assert stop.value.signum == sig
        assert child.proc.returncode is not None
        assert _ours(str(tmp_path)) == []
        assert signal.getsignal(sig) is not child._on_signal    # handlers restored
    finally:
        _kill_all(_ours(str(tmp_path)))
        child.proc.stdout.close()


def test_a_child_ignoring_sigterm_is_killed_after_the_grace_period(tmp_path):
    child = _family(tmp_path, "ignore", grace=1.0)
    try:
        start = time.monotonic()
        with child:
            _ready(child)
        assert time.monotonic() - start < 15
        assert child.proc.returncode == -signal.SIGKILL
        assert _ours(str(tmp_path)) == []
    finally:
        _kill_all(_ours(str(tmp_path)))
        child.proc.stdout.close()
