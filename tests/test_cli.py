"""The ``relcourse`` command: help, scenes, render and book.

``relcourse assign`` has its own file (tests/test_assign.py), ``relcourse lab`` too
(tests/test_cli_lab.py); the table of bad command lines is tests/test_cli_errors.py and
streamed animations are tests/test_cli_animation.py. The book command is checked
on small books built here (strict build passes; a broken reference or a page that would
load a script from a CDN fails it), not on the whole course book, which the browser test
and ``.ci/run`` build.
"""

import re
import shutil
import subprocess
import sys
import textwrap
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from relcourse import scenes
from relcourse.cli import build_parser, main
from relcourse.cli.render import render_times

ROOT = Path(__file__).resolve().parents[1]
EXE = Path(sys.executable).with_name("relcourse")
COMMANDS = ["lab", "book", "render", "scenes", "assign"]


def _run(*args, timeout=120, **kw):
    return subprocess.run([str(EXE), *args], capture_output=True, text=True, timeout=timeout,
                          **kw)


# ------------------------------------------------------------------ help and errors
def test_console_entry_point_help():
    out = _run("--help")
    assert out.returncode == 0
    for cmd in COMMANDS:
        assert re.search(rf"^\s+{cmd}\s+\S", out.stdout, re.M), cmd


@pytest.mark.parametrize("cmd", COMMANDS)
def test_every_command_has_help(cmd, capsys):
    with pytest.raises(SystemExit) as exc:
        main([cmd, "--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith(f"usage: relcourse {cmd}")


def test_no_command_is_a_usage_error(capsys):
    assert main([]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "a command is required" in err


def test_bad_physics_of_a_scene_is_exit_2(monkeypatch, capsys, tmp_path):
    import relcourse as rc
    from relcourse import shapes

    # A rod reaching 3 behind a reference point with alpha = 0.5: beyond 1/alpha = 2.
    bad = scenes.Scene(name="bad_rod", figure="test", title="too long", motion=rc.BornRigid(0.5),
                       body=lambda: shapes.line_segment([-3.0, 0, 0], [0.0, 0, 0]),
                       t_obs=(0.0,))
    monkeypatch.setattr(scenes, "get", lambda name: bad)
    out = tmp_path / "x.png"
    assert main(["render", "bad_rod", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("relcourse render: error: scene 'bad_rod'")
    assert not out.exists()


# ------------------------------------------------------------------ scenes
def test_scenes_lists_every_preset_once(capsys):
    assert main(["scenes"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert [ln.split()[0] for ln in lines] == scenes.names()
    for line, (name, figure, title) in zip(lines, scenes.summary(), strict=True):
        assert line.startswith(name) and figure in line and title in line


# ------------------------------------------------------------------ render
def testrender_times():
    p = build_parser()
    scene = scenes.get("fig05_sphere")
    args = p.parse_args(["render", "fig05_sphere", "--out", "a.gif", "--t-obs", "-2", "4",
                         "--frames", "7"])
    np.testing.assert_allclose(render_times(args, scene, True), np.linspace(-2, 4, 7))
    args = p.parse_args(["render", "fig05_sphere", "--out", "a.png"])
    np.testing.assert_allclose(render_times(args, scene, False), scene.t_obs)
    args = p.parse_args(["render", "fig05_sphere", "--out", "a.gif"])
    t = render_times(args, scene, True)
    assert t[0] == min(scene.t_obs) and t[-1] == max(scene.t_obs) and len(t) == 48


def test_render_png_panels(tmp_path, capsys):
    from PIL import Image

    one, three = tmp_path / "one.png", tmp_path / "three.png"
    assert main(["render", "fig10_rod", "--t-obs", "-5", "--out", str(one)]) == 0
    assert main(["render", "fig10_rod", "--t-obs", "-5", "0", "5", "--out", str(three)]) == 0
    out = capsys.readouterr().out
    assert "wrote" in out and "3 panel(s)" in out
    with Image.open(one) as a, Image.open(three) as b:
        w1, w3 = a.size[0], b.size[0]
        assert a.format == "PNG" and b.format == "PNG"
    assert 2.5 < w3 / w1 < 3.5, (w1, w3)            # one panel per observation time


@pytest.mark.parametrize("view", ["camera", "doppler"])
def test_render_svg_views(view, tmp_path):
    out = tmp_path / f"{view}.svg"
    assert main(["render", "fig08_camera", "--view", view, "--out", str(out)]) == 0
    root = ET.parse(out).getroot()
    assert root.tag.endswith("svg")
    assert len(root.findall(".//{http://www.w3.org/2000/svg}path")) > 10


def test_render_gif_with_progress_bar(tmp_path):
    from PIL import Image

    out = tmp_path / "rod.gif"
    res = _run("render", "fig10_rod", "--t-obs", "-10", "10", "--frames", "6", "--dpi", "40",
               "--out", str(out))
    assert res.returncode == 0, res.stderr
    assert "rendering frames" in res.stderr and "6/6" in res.stderr   # tqdm progress bar
    with Image.open(out) as im:
        assert im.n_frames == 6


def test_render_mp4(tmp_path):
    imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")
    out = tmp_path / "sphere.mp4"
    assert main(["render", "doppler_fig_2_sphere", "--view", "doppler", "--t-obs", "-12",
                 "12", "--frames", "5", "--dpi", "40", "--quiet", "--out", str(out)]) == 0
    frames, _ = imageio_ffmpeg.count_frames_and_secs(str(out))
    assert frames == 5


def test_render_mp4_without_ffmpeg_names_the_fix(tmp_path, monkeypatch, capsys):
    import imageio_ffmpeg

    def missing():
        raise RuntimeError("No ffmpeg exe could be found")

    monkeypatch.setattr(imageio_ffmpeg, "get_ffmpeg_exe", missing)
    assert main(["render", "fig10_rod", "--out", str(tmp_path / "a.mp4")]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "pip install imageio-ffmpeg" in err and ".gif" in err
    assert not (tmp_path / "a.mp4").exists()


# ------------------------------------------------------------------ book
def _tiny_book(folder, page):
    folder.mkdir()
    shutil.copytree(ROOT / "book" / "_ext", folder / "_ext")
    (folder / "_config.yml").write_text(textwrap.dedent("""\
        title: tiny
        only_build_toc_files: true
        execute:
          execute_notebooks: force
        sphinx:
          local_extensions:
            relcourse_book: _ext
          extra_extensions: [sphinx-mathjax-offline]
          config:
            suppress_warnings: [mystnb.unknown_mime_type]
            html_context: {default_mode: light}
        """))
    (folder / "_toc.yml").write_text("format: jb-book\nroot: index\nchapters:\n  - file: two\n")
    (folder / "index.md").write_text("# Tiny\n\nSee [the other page](two.md). $x^2$\n")
    (folder / "two.md").write_text(page)


_PLOTLY_PAGE = """\
---
file_format: mystnb
kernelspec: {name: python3, display_name: Python 3}
---
# Two

```{code-cell} python3
import os
import plotly.graph_objects as go
import plotly.io as pio
import relcourse.plotting as rcp

rcp.notebook_setup()
print("book mode:", os.environ.get("RELCOURSE_BOOK"), pio.renderers.default)
go.Figure(go.Scatter(x=[0, 1], y=[1, 0])).show()
```
"""


def test_book_builds_strictly_and_serves_plotly_once(tmp_path):
    book = tmp_path / "book"
    _tiny_book(book, _PLOTLY_PAGE)
    res = _run("book", "--book", str(book), timeout=300)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    html = book / "_build" / "html"
    two = (html / "two.html").read_text()
    index = (html / "index.html").read_text()
    # RELCOURSE_BOOK=1 reached the kernel, and notebook_setup() chose the book renderer
    assert "book mode: 1 plotly_mimetype+relcourse_book" in two
    assert 'class="plotly-graph-div' in two
    assert two.count("_static/plotly.min.js") == 1      # loaded once, from _static
    assert "plotly.min.js" not in index                 # only on pages with a figure
    shipped = Path(__import__("plotly").__file__).parent / "package_data" / "plotly.min.js"
    assert (html / "_static" / "plotly.min.js").read_bytes() == shipped.read_bytes()
    assert two.count("const THEBE_JS_URL") == 1         # de-duplicated
    assert "_static/mathjax/tex-chtml.js" in index      # MathJax served locally


def test_book_build_fails_on_a_broken_reference(tmp_path, capsys):
    book = tmp_path / "book"
    _tiny_book(book, "# Two\n\nA link to [nowhere](missing.md).\n")
    assert main(["book", "--book", str(book)]) == 1
    assert "the book build failed" in capsys.readouterr().err


def test_book_build_fails_on_a_cdn_script(tmp_path):
    book = tmp_path / "book"
    _tiny_book(book, '# Two\n\n<script src="https://cdn.example.invalid/x.js"></script>\n')
    res = _run("book", "--book", str(book), timeout=300)
    assert res.returncode == 1
    assert "loads https://cdn.example.invalid/x.js from outside the machine" in (
        res.stdout + res.stderr)


def _book_ext():
    import importlib

    sys.path.insert(0, str(ROOT / "book" / "_ext"))
    try:
        return importlib.import_module("relcourse_book")
    finally:
        sys.path.pop(0)


def test_book_extension_helpers():
    ext = _book_ext()
    html = ('<script src="https://cdn.x/a.js"></script><img src="//img.x/b.png">'
            '<a href="https://example.org/">a link is not a load</a>'
            '<script src="../_static/plotly.min.js"></script>')
    assert ext.external_urls(html) == ["//img.x/b.png", "https://cdn.x/a.js"]
    doc = ["Needs |beta| < 1 and :math:`|x|`, ``a|b``.", "", ".. math:: |x|^2", "",
           "    |y|", "", ">>> 1 | 2", "3", "", "Then |v0| again::", "", "    |raw|"]
    ext.escape_bars(doc)
    assert doc[0] == r"Needs \|beta\| < 1 and :math:`|x|`, ``a|b``."
    assert doc[2:5] == [".. math:: |x|^2", "", "    |y|"]
    assert doc[6:8] == [">>> 1 | 2", "3"]
    assert doc[9] == r"Then \|v0\| again::" and doc[11] == "    |raw|"
    assert ext.plotly_js_source().name == "plotly.min.js"


def test_python_dash_m_is_the_same_command():
    res = subprocess.run([sys.executable, "-m", "relcourse.cli", "scenes"], capture_output=True,
                         text=True, timeout=120)
    assert res.returncode == 0 and res.stdout.split()[0] == "camera_concluding"


def test_help_imports_no_heavy_module():
    code = ("import sys, json; from relcourse.cli import build_parser; build_parser(); "
            "print(json.dumps(sorted(sys.modules)))")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120, check=True)
    loaded = {m.split(".")[0] for m in __import__("json").loads(res.stdout)}
    assert not loaded & {"matplotlib", "plotly", "nbformat", "jupyterlab", "psutil", "PIL",
                         "sympy", "trimesh"}
