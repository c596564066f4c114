r"""``relcourse book``: build the course book strictly; with ``--open``, serve and open it.

The build (``jupyter-book build book -W -n --keep-going``) runs in a process group of its
own: Ctrl-C or SIGTERM stops it and the notebook kernels it started.
"""

__all__ = ["add_parser", "run"]

import shutil
import sys
import time
from pathlib import Path

from ._args import CLIError, Integer, find_dir
from ._process import ChildGroup, check_port, free_port


def add_parser(sub):
    """Register ``relcourse book`` on the subparsers ``sub``."""
    book = sub.add_parser(
        "book", help="build the course book (strict), optionally serve and open it",
        description="Build the Jupyter Book with `jupyter-book build book -W -n --keep-going`:"
        " notebooks are executed, and any warning or broken reference fails the build "
        "(exit 1). With --open, serve book/_build/html on 127.0.0.1 and open it.",
    )
    book.add_argument("--open", action="store_true",
                      help="serve the built book on 127.0.0.1 and open it in a browser")
    book.add_argument("--port", type=Integer(1, 65535), default=None,
                      help="port for --open, 1-65535 (default: 8000, or the next free one)")
    book.add_argument("--book", metavar="DIR", default=None,
                      help="the book folder (default: ./book or the repository's)")
    book.set_defaults(func=run)
    return book


def _jupyter_book_exe():
    exe = Path(sys.executable).with_name("jupyter-book")
    if exe.exists():
        return [str(exe)]
    found = shutil.which("jupyter-book")
    if found:
        return [found]
    raise CLIError(
        "jupyter-book (version 1) is not installed: pip install -e '.[book]'", code=1
    )


def _serve(directory, port, open_browser):
    import functools
    import http.server
    import webbrowser

    handler = functools.partial(http.server.SimpleHTTPRequestHandler, directory=str(directory))
    try:
        httpd = http.server.ThreadingHTTPServer(("127.0.0.1", port), handler)
    except OSError as err:
        raise CLIError(f"cannot serve on 127.0.0.1:{port}: {err.strerror}", code=1) from None
    with httpd:
        url = f"http://127.0.0.1:{httpd.server_address[1]}/index.html"
        print(f"relcourse book: serving {directory} at {url} (Ctrl-C to stop)", flush=True)
        if open_browser:
            webbrowser.open(url)
        try:
            httpd.serve_forever()
        except KeyboardInterrupt:
            pass
    return 0


def run(args):
    """Run ``relcourse book`` (see ``relcourse book --help``)."""
    book = find_dir("book", args.book)
    if args.open and args.port:
        check_port("127.0.0.1", args.port)       # before a build of several minutes
    cmd = [*_jupyter_book_exe(), "build", str(book), "-W", "-n", "--keep-going"]
    print("relcourse book: " + " ".join(cmd), flush=True)
    start = time.perf_counter()
    with ChildGroup(cmd) as child:
        rc = child.wait()
    seconds = time.perf_counter() - start
    html = book / "_build" / "html"
    if rc != 0:
        raise CLIError(
            f"the book build failed after {seconds:.0f} s (exit {rc}): fix the warnings "
            "above (the build is strict: -W -n)",
            code=1,
        )
    print(f"relcourse book: built {html / 'index.html'} in {seconds:.0f} s", flush=True)
    if args.open:
        return _serve(html, args.port or free_port(8000), open_browser=True)
    return 0
