r"""Child processes of ``relcourse lab`` and ``relcourse book``: started in their own
process group, stopped as a whole, never left behind.

:class:`ChildGroup` starts a command in a new session (so its process group is its own,
and a Ctrl-C in the terminal reaches only ``relcourse``), forwards SIGINT, SIGTERM and
SIGHUP to it as SIGTERM while the block runs, waits for it to stop, and escalates to
SIGKILL after a grace period. Processes the child started in sessions of their own
(Jupyter kernels do that) are found with psutil and stopped too.

Examples
--------
>>> import subprocess, sys
>>> with ChildGroup([sys.executable, "-c", "print('hello')"], stdout=subprocess.PIPE,
...                 text=True) as child:
...     code = child.wait()
...     text = child.proc.stdout.read()
>>> child.proc.stdout.close()
>>> code, text
(0, 'hello\n')
"""

__all__ = ["ChildGroup", "StopRequested", "check_port", "free_port"]

import contextlib
import errno
import os
import signal
import socket
import subprocess
import threading
import time

from ._args import CLIError

_FORWARDED = tuple(getattr(signal, n) for n in ("SIGINT", "SIGTERM", "SIGHUP")
                   if hasattr(signal, n))


class StopRequested(Exception):
    """Raised in the main thread when relcourse receives SIGINT, SIGTERM or SIGHUP."""

    def __init__(self, signum):
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


def _descendants(pid):
    """Every process below ``pid`` (psutil objects), whatever its session or group."""
    import psutil

    try:
        return psutil.Process(pid).children(recursive=True)
    except psutil.Error:
        return []


def _stop_processes(procs, grace):
    """SIGTERM ``procs`` (psutil), wait ``grace`` seconds, SIGKILL the survivors."""
    import psutil

    alive = [p for p in procs if p.is_running()]
    for p in alive:
        with contextlib.suppress(psutil.Error):
            p.terminate()
    _, alive = psutil.wait_procs(alive, timeout=grace)
    for p in alive:
        with contextlib.suppress(psutil.Error):
            p.kill()
    psutil.wait_procs(alive, timeout=grace)


class ChildGroup:
    """Run ``cmd`` in its own process group; stop all of it on a signal or on exit.

    Parameters
    ----------
    cmd : list of str
    grace : float
        Seconds to wait after SIGTERM before SIGKILL.
    **popen
        Passed to :class:`subprocess.Popen` (``stdin`` defaults to ``DEVNULL``: the child
        never waits for a keyboard answer).

    Notes
    -----
    Use it as a context manager: inside the block a SIGINT, SIGTERM or SIGHUP sent to
    relcourse raises :class:`StopRequested` in the main thread (after forwarding SIGTERM
    to the child's group), and leaving the block, normally or not, stops whatever of the
    child is still running (its group and every descendant).
    """

    def __init__(self, cmd, *, grace=15.0, **popen):
        popen.setdefault("stdin", subprocess.DEVNULL)
        self.cmd = list(cmd)
        self.grace = float(grace)
        self.popen = popen
        self.proc = None
        self.signal = None
        self._known = {}
        self._old = {}
        self._stopping = False

    # ------------------------------------------------------------------ lifecycle
    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            for sig in _FORWARDED:
                self._old[sig] = signal.signal(sig, self._on_signal)
        try:
            self.proc = subprocess.Popen(self.cmd, start_new_session=True, **self.popen)
        except OSError as err:
            self._restore()
            raise CLIError(f"cannot start {self.cmd[0]}: {err.strerror or err}", code=1) from None
        if self.signal is not None:     # a signal arrived while the child was being started
            try:
                self.stop()
            finally:
                self._restore()
            raise StopRequested(self.signal)
        return self

    def __exit__(self, *exc):
        try:
            self.stop()
        finally:
            self._restore()
        return False

    def _restore(self):
        for sig, old in self._old.items():
            signal.signal(sig, old)
        self._old = {}

    def _on_signal(self, signum, frame):
        if self.proc is None:   # still in Popen: never raise there; __enter__ acts on it
            self.signal = self.signal or signum
            return
        first = self.signal is None and not self._stopping
        self.signal = self.signal or signum
        if self.proc is not None and self.proc.poll() is None:
            self._remember()
            self._kill_group(signal.SIGTERM if first else signal.SIGKILL)
        if first:               # a second signal (or one while stopping) only escalates
            raise StopRequested(signum)

    # ------------------------------------------------------------------ helpers
    @property
    def stopping(self):
        """True once a signal arrived or :meth:`stop` began."""
        return self._stopping or self.signal is not None

    def _remember(self):
        """Record the child's descendants now (kernels live in sessions of their own)."""
        if self.proc is not None:
            for p in _descendants(self.proc.pid):
                self._known.setdefault(p.pid, p)

    def _kill_group(self, sig):
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.killpg(self.proc.pid, sig)

    def poll(self):
        """The child's exit code, or None while it runs (also remembers its descendants)."""
        code = self.proc.poll()
        if code is None:
            self._remember()
        return code

    def wait(self, timeout=None):
        """Wait for the child; returns its exit code (None on timeout)."""
        try:
            return self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            return None

    def stop(self):
        """Stop the child, its process group and every descendant; returns its exit code."""
        if self.proc is None:
            return None
        self._stopping = True
        if self.proc.poll() is None:
            self._remember()
            self._kill_group(signal.SIGTERM)
            deadline = time.monotonic() + self.grace
            while self.proc.poll() is None and time.monotonic() < deadline:
                self._remember()
                with contextlib.suppress(subprocess.TimeoutExpired, StopRequested):
                    self.proc.wait(timeout=0.2)
            if self.proc.poll() is None:
                self._remember()
                self._kill_group(signal.SIGKILL)
                self.proc.wait()
        # The group is gone; stop what it left behind in other groups (orphaned kernels).
        self._kill_group(signal.SIGKILL)
        _stop_processes(list(self._known.values()), grace=min(self.grace, 5.0))
        return self.proc.returncode


# ---------------------------------------------------------------------------- ports
def check_port(host, port):
    """Raise a :class:`CLIError` unless a server could listen on ``host:port`` now.

    Examples
    --------
    >>> import socket
    >>> s = socket.socket(); s.bind(("127.0.0.1", 0)); s.listen()
    >>> busy = s.getsockname()[1]
    >>> try:
    ...     check_port("127.0.0.1", busy)
    ... except CLIError as err:
    ...     print(err.code, "in use" in str(err))
    1 True
    >>> s.close()
    """
    try:
        infos = socket.getaddrinfo(host or None, port, type=socket.SOCK_STREAM,
                                   flags=socket.AI_PASSIVE)
    except (socket.gaierror, UnicodeError) as err:
        raise CLIError(f"--ip: cannot listen on {host!r}: {err}", code=2) from None
    for family, kind, proto, _, addr in infos:
        with socket.socket(family, kind, proto) as s:
            # as tornado does: a port in TIME_WAIT is free
            s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            try:
                s.bind(addr)
            except OSError as err:
                if err.errno == errno.EADDRINUSE:
                    raise CLIError(
                        f"port {port} on {host} is in use: stop the server that holds it, "
                        "pass another --port, or leave --port out to pick a free one",
                        code=1,
                    ) from None
                if err.errno == errno.EADDRNOTAVAIL:
                    raise CLIError(f"--ip: {host} is not an address of this machine",
                                   code=2) from None
                raise CLIError(f"cannot listen on {host}:{port}: {err.strerror}",
                               code=1) from None


def free_port(preferred, host="127.0.0.1"):
    """``preferred`` if it is free on ``host``, else the next free one of 19, else any."""
    for port in [preferred, *range(preferred + 1, preferred + 20)]:
        try:
            check_port(host, port)
        except CLIError as err:
            if err.code == 2:
                raise
            continue
        return port
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind((host if ":" not in host else "127.0.0.1", 0))
        return s.getsockname()[1]
