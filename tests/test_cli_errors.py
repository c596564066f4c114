"""Bad command lines for every ``relcourse`` subcommand: one line on stderr, exit 1 (the work
failed) or 2 (bad command line), never a traceback, never half-written output.

The table runs in-process through ``main([...])`` (fast); a few cases run the installed
``relcourse`` executable as a real subprocess.
"""

import os
import re
import socket
import subprocess
import sys
from pathlib import Path

import pytest

from relcourse.cli import main
from relcourse.cli import render as render_cmd
from relcourse.cli._args import LIMITS

EXE = Path(sys.executable).with_name("relcourse")
LONG = "a" * 300 + ".png"


def _unwritable_dir():
    """A folder no file can be created in, even as root (sysfs), or None."""
    for cand in ("/sys", "/proc"):
        try:
            with open(os.path.join(cand, "relcourse-probe.png"), "w"):
                pass
        except OSError:
            return cand
        os.unlink(os.path.join(cand, "relcourse-probe.png"))  # pragma: no cover
    return None  # pragma: no cover


UNWRITABLE = _unwritable_dir()


@pytest.fixture
def busy_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    s.listen()
    try:
        yield s.getsockname()[1]
    finally:
        s.close()


@pytest.fixture
def places(tmp_path):
    """Paths for the table: {tmp} a folder, {file} an existing file, {nb} a notebooks folder
    with one course notebook, {empty} a folder without notebooks."""
    (tmp_path / "file.txt").write_text("x")
    (tmp_path / "empty").mkdir()
    nb = tmp_path / "nbs"
    nb.mkdir()
    (nb / "01_ok.ipynb").write_text(
        '{"cells": [], "metadata": {}, "nbformat": 4, "nbformat_minor": 5}')
    return {"tmp": str(tmp_path), "file": str(tmp_path / "file.txt"),
            "nb": str(nb), "empty": str(tmp_path / "empty")}


R = ["render", "fig05_sphere"]
PNG = ["--out", "{tmp}/x.png"]
GIF = ["--out", "{tmp}/x.gif"]
# (argv, exit code, a pattern the one stderr line must match)
CASES = [
    # ------------------------------------------------------------------ no command
    ([], 2, r"^relcourse: error: a command is required: lab, book, render, scenes, assign, "
             r"grade or export"),
    (["frobnicate"], 2, r"invalid choice: 'frobnicate'"),
    (["--frobnicate"], 2, r"unrecognized arguments"),
    # ------------------------------------------------------------------ render: the scene
    (["render", "no_such_scene", *PNG], 2, r"unknown scene 'no_such_scene' \(`relcourse "
                                            r"scenes` lists all \d+\)$"),
    (["render", "fig5_sphere", *PNG], 2, r"did you mean fig05_sphere, "),
    (["render", "cow", *PNG], 2, r"did you mean fig_exotic_cow\?"),
    (["render", "--out", "{tmp}/x.png"], 2, r"required: scene"),
    (R, 2, r"required: --out"),
    # ------------------------------------------------------------------ render: --out
    ([*R, "--out", "{tmp}/x.jpg"], 2, r"must end in \.png, \.svg, \.gif or \.mp4; got 'x\.jpg'"),
    ([*R, "--out", "{tmp}"], 2, r"argument --out: '.*' is a folder; give a file name"),
    ([*R, "--out", "{file}/x.png"], 2, r"argument --out: '.*file\.txt' is a file, not a folder"),
    ([*R, "--out", "{tmp}/no/such/x.png"], 2, r"folder '.*/no/such' does not exist"),
    ([*R, "--out", "{tmp}/" + LONG], 2, r"304 bytes long; this file system allows at most 255"),
    ([*R, "--out", ""], 2, r"argument --out: must not be empty"),
    ([*R, "--out", "{tmp}/a\x00b.png"], 2, r"argument --out: cannot use .*embedded null"),
    (["assign", "--out", "{tmp}/s\x00t"], 2, r"argument --out: cannot use .*embedded null"),
    ([*R, "--out", "{tmp}/" + "d" * 300 + "/x.png"], 2, r"bytes long; this file system"),
    # ------------------------------------------------------------------ render: numbers
    ([*R, *PNG, "--t-obs", "soon"], 2, r"--t-obs: must be a number from -1e6 to 1e6 \(s\); "
                                       r"got 'soon'"),
    ([*R, *PNG, "--t-obs", "nan"], 2, r"--t-obs: must be a number from -1e6 to 1e6"),
    ([*R, *PNG, "--t-obs", "-inf"], 2, r"--t-obs: must be a number .*got '-inf'"),
    ([*R, *PNG, "--t-obs", "1e308"], 2, r"--t-obs: must be a number from -1e6 to 1e6 .*1e308"),
    ([*R, *PNG, "--t-obs", "-1e7"], 2, r"--t-obs: .*got '-1e7'"),
    (["render", "fig02_point", *PNG, "--t-obs", "1e300"], 2, r"--t-obs: .*got '1e300'"),
    ([*R, *PNG, "--t-obs", *[str(k) for k in range(13)]], 2, r"at most 12 panels.*got 13"),
    ([*R, *PNG, "--t-obs"], 2, r"--t-obs: expected at least one argument"),
    ([*R, *PNG, "--dpi", "100000"], 2, r"--dpi: must be an integer from 10 to 600; got"),
    ([*R, *PNG, "--dpi", "0"], 2, r"--dpi: must be an integer from 10 to 600"),
    ([*R, *PNG, "--dpi", "high"], 2, r"--dpi: must be an integer"),
    ([*R, *GIF, "--fps", "1e-300"], 2, r"--fps: must be a number from 0\.1 to 60; got"),
    ([*R, *GIF, "--fps", "0"], 2, r"--fps: must be a number from 0\.1 to 60"),
    ([*R, *GIF, "--fps", "inf"], 2, r"--fps: must be a number"),
    ([*R, *GIF, "--fps", "55"], 2, r"--fps: a GIF shows at most 50 frames per second"),
    ([*R, *GIF, "--frames", "10000000"], 2, r"--frames: must be an integer from 2 to 10000"),
    ([*R, *GIF, "--frames", "0"], 2, r"--frames: must be an integer from 2 to 10000"),
    ([*R, *GIF, "--frames", "2.5"], 2, r"--frames: must be an integer"),
    ([*R, *GIF, "--frames", "-3"], 2, r"--frames: must be an integer from 2 to 10000; got '-3'"),
    # ------------------------------------------------------------------ render: combinations
    ([*R, *PNG, "--frames", "5"], 2, r"--frames is for animations \(\.gif, \.mp4\)"),
    ([*R, *GIF, "--t-obs", "1"], 2, r"an animation needs --t-obs START STOP"),
    ([*R, *GIF, "--t-obs", "1", "2", "3", "--frames", "4"], 2, r"--frames goes with --t-obs "
                                                               r"START STOP"),
    (["render", "fig02_point", *GIF], 2, r"scene 'fig02_point' has one observation time"),
    (["render", "fig11_rod_length", *PNG], 2, r"has 81 observation times \(a curve\); pick up "
                                              r"to 8"),
    ([*R, *PNG, "--view", "xray"], 2, r"--view: invalid choice: 'xray'"),
    ([*R, *PNG, "--plane", "xw"], 2, r"--plane: invalid choice: 'xw'"),
    # ------------------------------------------------------------------ lab
    (["lab", "--port", "99999"], 2, r"--port: must be an integer from 1 to 65535"),
    (["lab", "--port", "0"], 2, r"--port: must be an integer from 1 to 65535"),
    (["lab", "--port", "http"], 2, r"--port: must be an integer"),
    (["lab", "--notebooks", "{tmp}/no/such"], 2, r"--notebooks: folder not found"),
    (["lab", "--notebooks", "{empty}"], 1, r"no course notebooks \(NN_\*\.ipynb\) in"),
    (["lab", "--notebooks", "{nb}", "--port", "{busy}"], 1, r"port \d+ on 127\.0\.0\.1 is in "
                                                           r"use: stop the server"),
    (["lab", "--notebooks", "{nb}", "--ip", "999.1.1.1"], 2, r"--ip: cannot listen on "
                                                             r"'999\.1\.1\.1'"),
    (["lab", "--notebooks", "{nb}", "--ip", "203.0.113.7"], 2, r"--ip: 203\.0\.113\.7 is not an "
                                                               r"address of this machine"),
    (["lab", "--browser"], 2, r"unrecognized arguments: --browser"),
    # ------------------------------------------------------------------ book
    (["book", "--book", "{tmp}/no/such"], 2, r"--book: folder not found"),
    (["book", "--port", "70000"], 2, r"--port: must be an integer from 1 to 65535"),
    (["book", "--book", "{empty}", "--open", "--port", "{busy}"], 1, r"port \d+ on 127\.0\.0\.1 "
                                                                     r"is in use"),
    # ------------------------------------------------------------------ scenes
    (["scenes", "fig05_sphere"], 2, r"unrecognized arguments: fig05_sphere"),
    # ------------------------------------------------------------------ assign
    (["assign"], 2, r"required: --out"),
    (["assign", "--out", "{file}"], 2, r"argument --out: '.*file\.txt' is a file, not a folder"),
    (["assign", "--out", "{file}/sub"], 2, r"argument --out: '.*file\.txt' is a file, not a "
                                           r"folder"),
    (["assign", "--out", "{tmp}/" + "s" * 300], 2, r"bytes long; this file system allows"),
    (["assign", "--out", "{tmp}/s", "--notebooks", "{tmp}/no/such"], 2, r"--notebooks: folder "
                                                                        r"not found"),
    (["assign", "--out", "{nb}", "--notebooks", "{nb}"], 2, r"must not be the notebooks folder"),
    (["assign", "--out", "{tmp}/s", "--notebooks", "{empty}"], 1, r"no course notebooks"),
]


def _fill(argv, places, busy):
    return [a.format(busy=busy, **places) for a in argv]


@pytest.mark.parametrize("argv, code, pattern", CASES,
                         ids=[" ".join(c[0])[:60] or "(none)" for c in CASES])
def test_bad_command_line(argv, code, pattern, places, busy_port, capsys):
    before = sorted(os.listdir(places["tmp"]))
    assert main(_fill(argv, places, busy_port)) == code
    cap = capsys.readouterr()
    lines = cap.err.splitlines()
    assert len(lines) == 1 and cap.err.endswith("\n"), cap.err
    assert "Traceback" not in cap.err and "Traceback" not in cap.out
    prog = "relcourse" if not argv or argv[0].startswith("-") or argv[0] == "frobnicate" else (
        f"relcourse {argv[0]}")
    assert lines[0].startswith(f"{prog}: error: "), lines[0]
    assert re.search(pattern, lines[0]), lines[0]
    assert sorted(os.listdir(places["tmp"])) == before          # nothing written


# ------------------------------------------------------------------ the work fails: exit 1
@pytest.mark.skipif(UNWRITABLE is None, reason="no unwritable folder on this machine")
@pytest.mark.parametrize("argv, pattern", [
    (["render", "fig10_rod", "--out", f"{UNWRITABLE}/x.png"], r"cannot write to /\w+: "),
    (["render", "fig10_rod", "--out", f"{UNWRITABLE}/x.gif", "--frames", "2"],
     r"cannot write to /\w+: "),
    (["assign", "--out", f"{UNWRITABLE}/student"], r"cannot create /\w+/student: "),
])
def test_unwritable_output_is_exit_1(argv, pattern, capsys):
    assert main(argv) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    assert re.search(pattern, err), err


def test_negative_exponent_notation_is_a_number(tmp_path, capsys):
    out = tmp_path / "x.png"
    assert main(["render", "fig10_rod", "--t-obs", "-1e1", "-5E0", "-.5e1", "--out",
                 str(out)]) == 0
    assert "3 panel(s)" in capsys.readouterr().out and out.stat().st_size > 0
    from relcourse.cli import build_parser

    args = build_parser().parse_args(["render", "x", "--t-obs", "-1e3", "-2.5E-1", "7",
                                      "--out", str(out)])
    assert args.t_obs == [-1000.0, -0.25, 7.0]


def test_the_ends_of_the_t_obs_range_draw_the_point(tmp_path, monkeypatch, capsys):
    # fig02_point at |t_obs| = the limit: the point is drawn (finite) in every panel
    import relcourse.plotting as rcp

    drawn = []
    real = rcp.snapshot_drawer

    def spy(mesh, motion, times, *a, **kw):
        draw = real(mesh, motion, times, *a, **kw)

        def wrapped(ax, k):
            draw(ax, k)
            seen = [ln for ln in ax.lines if ln.get_label() == "seen"]
            drawn.append(all(np.isfinite(ln.get_xydata()).all() for ln in seen) and seen)

        return wrapped

    import numpy as np

    monkeypatch.setattr(rcp, "snapshot_drawer", spy)
    lim = LIMITS["t_obs"]
    out = tmp_path / "far.png"
    assert main(["render", "fig02_point", "--t-obs", f"{-lim:g}", f"{lim:g}",
                 "--out", str(out)]) == 0
    assert len(drawn) == 2 and all(drawn)
    assert capsys.readouterr().err == ""


def test_a_failed_render_leaves_no_partial_file(tmp_path, monkeypatch, capsys):
    from matplotlib.figure import Figure

    out = tmp_path / "x.png"
    out.write_bytes(b"the previous figure")

    def half_then_fail(self, fname, *a, **kw):
        Path(fname).write_bytes(b"half a PNG")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(Figure, "savefig", half_then_fail)
    assert main(["render", "fig10_rod", "--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"could not write {out}: No space left on device" in err
    assert out.read_bytes() == b"the previous figure"         # untouched
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.png"]   # no temporary file


def test_a_failed_animation_leaves_no_file(tmp_path, monkeypatch, capsys):
    import relcourse.plotting.animation as anim

    calls = []

    def draw_then_fail(*a, **kw):
        calls.append(1)
        if len(calls) > 2:
            raise ValueError("t_obs: no point of the body is visible yet")

    real = anim.snapshot_drawer

    def drawer(*a, **kw):
        draw = real(*a, **kw)

        def wrapped(ax, k):
            draw_then_fail()
            draw(ax, k)

        return wrapped

    monkeypatch.setattr(anim, "snapshot_drawer", drawer)
    out = tmp_path / "x.gif"
    assert main(["render", "fig10_rod", "--frames", "5", "--quiet", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "no point of the body is visible yet" in err
    assert list(tmp_path.iterdir()) == []


def test_output_gets_the_usual_permissions(tmp_path):
    out = tmp_path / "x.svg"
    old = os.umask(0o022)
    try:
        assert main(["render", "fig10_rod", "--t-obs", "0", "--out", str(out)]) == 0
    finally:
        os.umask(old)
    assert out.stat().st_mode & 0o777 == 0o644


# ------------------------------------------------------------------ last resort
def test_an_unexpected_error_is_one_line_asking_for_a_report(monkeypatch, capsys):
    def boom(args):
        raise ZeroDivisionError("division by zero")

    monkeypatch.setattr(render_cmd, "run", boom)       # the parser is built at each main()
    monkeypatch.delenv("RELCOURSE_DEBUG", raising=False)
    assert main(["render", "fig10_rod", "--out", "x.png"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith("relcourse render: error: internal error ZeroDivisionError: "
                          "division by zero (this is a bug in relcourse: please report it")
    assert "RELCOURSE_DEBUG=1" in err
    monkeypatch.setenv("RELCOURSE_DEBUG", "1")
    with pytest.raises(ZeroDivisionError):
        main(["render", "fig10_rod", "--out", "x.png"])


def test_a_floating_point_warning_stops_the_command(monkeypatch, capsys):
    import numpy as np

    def overflow(args):
        return int(np.float64(1e308) * np.float64(10.0) > 0)

    monkeypatch.setattr(render_cmd, "run", overflow)
    assert main(["render", "fig10_rod", "--out", "x.png"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "numerical problem (overflow encountered" in err and "outside the range" in err


def test_other_warnings_are_one_line_each(monkeypatch, capsys):
    import warnings

    def warn(args):
        warnings.warn("something odd\nover two lines", UserWarning, stacklevel=1)
        return 0

    monkeypatch.setattr(render_cmd, "run", warn)
    assert main(["render", "fig10_rod", "--out", "x.png"]) == 0
    assert capsys.readouterr().err == "relcourse render: warning: something odd over two lines\n"


# ------------------------------------------------------------------ real subprocesses
def _run(*args, env=None, timeout=120):
    return subprocess.run([str(EXE), *args], capture_output=True, text=True, timeout=timeout,
                          env=env, stdin=subprocess.DEVNULL)


@pytest.mark.parametrize("argv, code", [
    (["render", "fig05_sphere", "--t-obs", "1e308", "--out", "{tmp}/x.png"], 2),
    (["render", "fig05_sphere", "--out", "{tmp}"], 2),
    (["render", "fig05_sphere", "--dpi", "100000", "--out", "{tmp}/x.png"], 2),
    (["assign", "--out", "{file}"], 2),
    ([], 2),
])
def test_subprocess_errors_are_one_line(argv, code, places):
    res = _run(*_fill(argv, places, 0))
    assert res.returncode == code
    assert len(res.stderr.splitlines()) == 1 and "Traceback" not in res.stderr, res.stderr
    assert res.stdout == ""


def test_subprocess_negative_exponent_renders(tmp_path):
    out = tmp_path / "x.png"
    res = _run("render", "fig10_rod", "--t-obs", "-1e3", "--out", str(out))
    assert res.returncode == 0 and res.stderr == "", res.stderr
    assert out.stat().st_size > 0


def test_subprocess_internal_error_and_debug_traceback(tmp_path):
    code = ("import sys, relcourse.cli as c, relcourse.cli.scenes as s\n"
            "def boom(args): raise KeyError('oops')\n"
            "s.run = boom\n"
            "sys.exit(c.main(['scenes']))\n")
    env = {k: v for k, v in os.environ.items() if k != "RELCOURSE_DEBUG"}
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=env, timeout=60)
    assert res.returncode == 1 and len(res.stderr.splitlines()) == 1, res.stderr
    assert "internal error KeyError: 'oops'" in res.stderr and "Traceback" not in res.stderr
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env={**env, "RELCOURSE_DEBUG": "1"}, timeout=60)
    assert res.returncode == 1 and "Traceback" in res.stderr and "KeyError" in res.stderr


def test_subprocess_broken_pipe_is_silent():
    res = subprocess.run(f"'{EXE}' scenes | head -n 1", shell=True, capture_output=True,
                         text=True, timeout=60)
    assert res.stdout.startswith("camera_concluding") and res.stderr == ""
