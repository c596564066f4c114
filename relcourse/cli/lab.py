r"""``relcourse lab``: JupyterLab on the course notebooks, opened at the first one.

The server runs in a process group of its own. ``relcourse lab`` checks the port before it
starts anything, prints the URL (with a fresh token) only once the server answers, and
on Ctrl-C, SIGTERM or SIGHUP stops the server *and its kernels* (they run in sessions of
their own) without Jupyter's "Shut down this Jupyter server (y/[n])?" question: SIGTERM
to the server's group, SIGKILL after a grace period, then any kernel left behind.

JupyterLab is started offline-friendly: no news feed, no update check, and no "Would you
like to get notified about official Jupyter news?" notification (the default of the
``@jupyterlab/apputils-extension:notification`` setting ``fetchNews`` is set to
``"false"`` through a ``labconfig/default_setting_overrides.json`` on
``JUPYTER_CONFIG_PATH``; a user's own setting still wins).
"""

__all__ = ["add_parser", "lab_command", "run"]

import collections
import contextlib
import json
import os
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

from ._args import CLIError, Integer, course_notebooks, find_dir
from ._process import ChildGroup, StopRequested, check_port, free_port

#: Seconds to wait for JupyterLab to answer (a cold start on a busy 2-core laptop takes ~20).
START_TIMEOUT = 180.0
#: Seconds between SIGTERM and SIGKILL when stopping (kernels get 5 s to shut down).
STOP_GRACE = 20.0
#: The JupyterLab settings relcourse changes (as defaults a user's settings override).
LAB_DEFAULTS = {
    "@jupyterlab/apputils-extension:notification": {
        "fetchNews": "false",
        "checkForUpdates": False,
    },
}


def add_parser(sub):
    """Register ``relcourse lab`` on the subparsers ``sub``."""
    lab = sub.add_parser(
        "lab", help="open the course in JupyterLab (at the first notebook)",
        description="Start JupyterLab on the course notebooks, opened at the first one, and "
        "print its URL (with a fresh token) once it answers. Ctrl-C (or SIGTERM) stops the "
        "server and its kernels, without a confirmation question. Passes --allow-root when "
        "run as root. Exit codes: 0 stopped (Ctrl-C, SIGTERM, or File > Shut Down in "
        "JupyterLab), 1 the server could not start (e.g. the port is in use) or failed, 2 "
        "bad command line.",
    )
    lab.add_argument("--port", type=Integer(1, 65535), default=None,
                     help="port to listen on, 1-65535 (default: 8888, or the next free one)")
    lab.add_argument("--no-browser", action="store_true",
                     help="do not open a web browser (just print the URL)")
    lab.add_argument("--ip", default="127.0.0.1",
                     help="address to listen on (default 127.0.0.1; 0.0.0.0 in a container)")
    lab.add_argument("--notebooks", metavar="DIR", default=None,
                     help="the notebooks folder (default: ./notebooks or the repository's)")
    lab.set_defaults(func=run)
    return lab


def _is_root():
    return hasattr(os, "geteuid") and os.geteuid() == 0


def lab_command(notebooks, first, port, ip, open_browser, token):
    """The JupyterLab command line of ``relcourse lab``.

    Examples
    --------
    >>> cmd = lab_command("/x/notebooks", "00_a.ipynb", 8899, "127.0.0.1", False, "t")
    >>> cmd[1:3], "--ServerApp.answer_yes=True" in cmd, "--no-browser" in cmd
    (['-m', 'jupyterlab'], True, True)
    >>> "--ServerApp.websocket_ping_timeout=0" in cmd
    True
    """
    cmd = [
        sys.executable, "-m", "jupyterlab",
        f"--ServerApp.root_dir={notebooks}",
        f"--ServerApp.ip={ip}",
        f"--ServerApp.port={port}",
        "--ServerApp.port_retries=0",
        f"--IdentityProvider.token={token}",
        f"--LabApp.default_url=/lab/tree/{first}",
        # never ask "Shut down this Jupyter server (y/[n])?"
        "--ServerApp.answer_yes=True",
        # offline: no news feed, no update check (the notification setting is in LAB_DEFAULTS)
        "--LabApp.news_url=None",
        "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
        # keep a kernel's connection open while a busy browser (a loaded laptop, Binder)
        # does not answer the server's pings: after the default 90 s the server drops it,
        # and a cell sent meanwhile is lost (Run All stuck at [*] with the kernel idle)
        "--ServerApp.websocket_ping_timeout=0",
    ]
    if not open_browser:
        cmd.append("--no-browser")
    if _is_root():
        cmd.append("--allow-root")
    return cmd


def _url_host(ip):
    if ip in ("", "0.0.0.0", "*"):
        return "127.0.0.1"
    if ip == "::":
        return "[::1]"
    return f"[{ip}]" if ":" in ip else ip


class _Log:
    """Collect the server's output until it serves, then pass it on to stderr until a stop
    begins (the shutdown chatter of the server and its kernels is not shown)."""

    def __init__(self, child):
        self.child = child
        self.lines = collections.deque(maxlen=200)
        self.forward = False
        self.thread = threading.Thread(target=self._pump, args=(child.proc.stdout,),
                                       daemon=True)
        self.thread.start()

    def _pump(self, stream):
        with contextlib.suppress(ValueError, OSError):
            for line in stream:
                if self.forward and not self.child.stopping:
                    sys.stderr.write(line)
                    sys.stderr.flush()
                else:
                    self.lines.append(line.rstrip("\n"))

    def reason(self):
        """The most telling line of a failed start."""
        lines = [ln.strip() for ln in self.lines if ln.strip()]
        for key in ("ERROR", "Error", "error", "[C "):
            hits = [ln for ln in lines if key in ln]
            if hits:
                return hits[-1]
        return lines[-1] if lines else "no output"


def _serving(api_url):
    import urllib.request

    opener = urllib.request.build_opener(urllib.request.ProxyHandler({}))
    try:
        with opener.open(api_url, timeout=2) as resp:
            return resp.status == 200 and "version" in json.load(resp)
    except (OSError, ValueError):
        return False


def _wait_until_serving(child, api_url, log, timeout):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        code = child.poll()
        if code is not None:
            if os.environ.get("RELCOURSE_DEBUG"):
                sys.stderr.write("\n".join(log.lines) + "\n")
            raise CLIError(f"JupyterLab did not start (exit {code}): {log.reason()}", code=1)
        if _serving(api_url):
            return
        time.sleep(0.25)
    raise CLIError(f"JupyterLab did not answer at {api_url} within {timeout:.0f} s "
                   f"(last log line: {log.reason()})", code=1)


def run(args):
    """Run ``relcourse lab`` (see ``relcourse lab --help``)."""
    import secrets

    notebooks = find_dir("notebooks", args.notebooks)
    nbs = course_notebooks(notebooks)
    if not nbs:
        raise CLIError(f"no course notebooks (NN_*.ipynb) in {notebooks}", code=1)
    if args.port:
        check_port(args.ip, args.port)          # before anything starts or is printed
        port = args.port
    else:
        port = free_port(8888, args.ip)
    token = secrets.token_hex(24)
    first = nbs[0].name
    cmd = lab_command(notebooks, first, port, args.ip, not args.no_browser, token)
    host = _url_host(args.ip)
    url = f"http://{host}:{port}/lab/tree/{first}?token={token}"
    with tempfile.TemporaryDirectory(prefix="relcourse-lab-") as cfg:
        labconfig = Path(cfg) / "labconfig"
        labconfig.mkdir()
        (labconfig / "default_setting_overrides.json").write_text(json.dumps(LAB_DEFAULTS))
        env = dict(os.environ)
        env["JUPYTER_CONFIG_PATH"] = os.pathsep.join(
            [p for p in [os.environ.get("JUPYTER_CONFIG_PATH", ""), cfg] if p])
        log = None
        try:
            with ChildGroup(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True, errors="replace", grace=STOP_GRACE) as child:
                log = _Log(child)
                try:
                    _wait_until_serving(child, f"http://{host}:{port}/api", log, START_TIMEOUT)
                    print(f"relcourse lab: JupyterLab on {notebooks}, opening {first}",
                          flush=True)
                    print(f"relcourse lab: {url}", flush=True)
                    print("relcourse lab: press Ctrl-C to stop", flush=True)
                    log.forward = True
                    code = child.wait()
                except StopRequested as stop:
                    print(f"relcourse lab: {stop} received, stopping JupyterLab and its "
                          "kernels", flush=True)
                    child.stop()
                    print("relcourse lab: stopped", flush=True)
                    return 0
        finally:
            if log is not None:
                log.thread.join(timeout=5)      # the last lines of the server's log
                log.forward = False
                child.proc.stdout.close()
    if code == 0:                                   # e.g. File > Shut Down in JupyterLab
        print("relcourse lab: JupyterLab was shut down", flush=True)
        return 0
    raise CLIError(f"JupyterLab stopped by itself (exit {code}); see its log above", code=1)
