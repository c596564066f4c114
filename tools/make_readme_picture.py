"""Make the README's picture: a course page in JupyterLab, as a student sees it.

Starts a throwaway JupyterLab (tests/_lab.py: free port, token, throwaway settings and
workspaces, killed at the end) on a copy of ``notebooks/``, opens notebook 04 (spheres and
the Terrell-Penrose effect) in headless chromium at 1280 x 800, runs all its cells, waits
until every figure has drawn, closes the side panel and every pop-up, scrolls to the
section named by ``--heading`` and saves the screenshot.

Usage::

    python tools/make_readme_picture.py [--out book/images/jupyterlab_course.png]
"""

import argparse
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from _lab import KERNEL_IDLE, WAIT_MS, lab_context, launch_chromium, open_notebook, run_lab  # noqa: E402

NOTEBOOK = "notebooks/04_spheres_and_terrell_penrose.ipynb"
SIZE = {"width": 1280, "height": 800}

_RUN_ALL = """() => new Promise((resolve) => {
    window.jupyterapp.commands.execute('notebook:clear-all-cell-outputs');
    window.jupyterapp.commands.execute('notebook:run-all-cells').then(resolve, resolve);
})"""

_DRAWN = """() => {
    const figs = Array.from(document.querySelectorAll('.jp-OutputArea .js-plotly-plot'));
    const imgs = Array.from(document.querySelectorAll('.jp-OutputArea img'));
    return figs.every(gd => gd._fullLayout && gd.querySelector('.main-svg'))
        && imgs.every(i => i.complete && i.naturalWidth > 0);
}"""

_TIDY = """() => {
    window.jupyterapp.shell.collapseLeft();
    window.jupyterapp.shell.collapseRight();
    document.querySelectorAll('.jp-toast-button, .Toastify__close-button, '
        + '.jp-Dialog-close-button').forEach(b => b.click());
}"""

_POPUPS = """() => document.querySelectorAll(
    '.Toastify__toast, .jp-Dialog, .jp-Notification-Toast').length === 0"""

_SCROLL = """(heading) => {
    const cell = Array.from(document.querySelectorAll('.jp-MarkdownCell')).find(
        c => (c.querySelector('h1, h2, h3') || {}).textContent?.includes(heading));
    if (!cell) return false;
    const scroller = cell.closest('.jp-WindowedPanel-outer')
        || cell.closest('.jp-Notebook');
    scroller.scrollTop += cell.getBoundingClientRect().top
        - scroller.getBoundingClientRect().top - 8;
    return true;
}"""


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "book" / "images" / "jupyterlab_course.png"))
    ap.add_argument("--heading", default="The Terrell-Penrose",
                    help="the section of notebook 04 at the top of the picture")
    args = ap.parse_args(argv)
    t0 = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="readme_picture_") as tmp, \
            run_lab(tmp, dirs=[ROOT / "notebooks"]) as lab, launch_chromium() as browser:
        ctx = lab_context(lab, browser, viewport=SIZE)
        try:
            page = open_notebook(lab, ctx, NOTEBOOK, wait=False)
            page.wait_for_function(KERNEL_IDLE, timeout=WAIT_MS)
            page.evaluate(_RUN_ALL)
            page.wait_for_function(KERNEL_IDLE, timeout=WAIT_MS)
            try:
                page.wait_for_function(_DRAWN, timeout=60_000)
            except Exception:
                print("warning: not every figure reported drawn within 60 s", file=sys.stderr)
            page.evaluate(_TIDY)
            page.wait_for_function(_POPUPS, timeout=30_000)
            if not page.evaluate(_SCROLL, args.heading):
                raise SystemExit(f"--heading {args.heading!r}: no such heading in {NOTEBOOK}")
            # the scroll has taken effect and the page has painted
            page.wait_for_function("() => new Promise(r => requestAnimationFrame("
                                   "() => requestAnimationFrame(() => r(true))))")
            out = Path(args.out)
            out.parent.mkdir(parents=True, exist_ok=True)
            page.screenshot(path=str(out))
            if page.errors:
                raise SystemExit(f"page errors: {page.errors}")
        finally:
            ctx.close()
            lab.shutdown_kernels()
    print(f"wrote {out} ({SIZE['width']} x {SIZE['height']}) in {time.monotonic() - t0:.0f} s")


if __name__ == "__main__":
    main()
