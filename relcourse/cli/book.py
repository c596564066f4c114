r"""``relcourse book``: build the course book strictly; serve and open it, or print it to PDF.

The build (``jupyter-book build book -W -n --keep-going``) runs in a process group of its
own: Ctrl-C or SIGTERM stops it and the notebook kernels it started.

``--pdf`` prints the built book (``book/_build/html``, built first unless ``--no-build``)
to one PDF with headless chromium (``relcourse.cli._print``): every page in the order of
the table of contents, maths typeset by the local MathJax, every plotly figure (3D too) as
a PNG image, no navigation, A4, one bookmark per part, chapter and API page, page
numbers. Exercise solutions print folded (their title only): the printed course is the
students' version; teachers' answer keys are written by ``relcourse assign``.
"""

__all__ = ["add_parser", "run"]

import shutil
import sys
import time
from pathlib import Path

from ._args import CLIError, Integer, Number, OutputFile, atomic_outputs, find_dir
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
    book.add_argument("--pdf", action="store_true",
                      help="print the built book to one PDF with headless chromium (maths "
                      "typeset, figures as images, solutions folded, bookmarks, page numbers)")
    book.add_argument("--out", metavar="FILE", type=OutputFile((".pdf",)), default=None,
                      help="with --pdf: the PDF to write (default: BOOK/_build/relcourse.pdf)")
    book.add_argument("--no-build", action="store_true",
                      help="with --pdf: print the existing build (BOOK/_build/html)")
    book.add_argument("--pages", type=Integer(1, 10000), default=None, metavar="N",
                      help="with --pdf: print only the first N pages of the table of "
                      "contents (a quick proof)")
    book.add_argument("--page-timeout", type=Number(1, 3600), default=300.0, metavar="S",
                      help="with --pdf: seconds allowed per step of a page (MathJax, each "
                      "figure), 1-3600 (default 300)")
    book.set_defaults(func=run)
    return book


def _jupyter_book_exe():
    try:
        import jupyter_book  # noqa: F401  (the book extra)
    except ImportError:
        raise CLIError('jupyter-book (version 1) is not installed: pip install '
                       '"relcourse[book]"', code=1) from None
    exe = Path(sys.executable).with_name("jupyter-book")
    if exe.exists():
        return [str(exe)]
    found = shutil.which("jupyter-book")
    if found:
        return [found]
    raise CLIError(
        'jupyter-book (version 1) is not installed: pip install "relcourse[book]"', code=1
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


def _print_pdf(book, args):
    from . import _print

    html = book / "_build" / "html"
    if not (html / "index.html").is_file():
        raise CLIError(f"no built book in {html}: run `relcourse book` first (or drop "
                       "--no-build)", code=1)
    out = args.out or book / "_build" / "relcourse.pdf"
    print(f"relcourse book: printing {html} to {out}", flush=True)
    with atomic_outputs([out]) as (tmp,):
        summary = _print.print_book(
            html, tmp, limit=args.pages, timeout=float(args.page_timeout),
            log=lambda line: print(f"relcourse book: {line}", flush=True))
    print(f"relcourse book: wrote {out}: {summary['pdf_pages']} pages from "
          f"{summary['html_pages']} HTML pages, {summary['images']} figures as images, in "
          f"{summary['seconds']:.0f} s", flush=True)
    return 0


def run(args):
    """Run ``relcourse book`` (see ``relcourse book --help``)."""
    book = find_dir("book", args.book)
    if not args.pdf:
        for flag, given in (("--out", args.out), ("--no-build", args.no_build),
                            ("--pages", args.pages)):
            if given:
                raise CLIError(f"{flag} needs --pdf", code=2)
    if args.pdf and args.open:
        raise CLIError("--pdf and --open cannot be combined", code=2)
    if args.pdf:
        from . import _print

        _print.chromium_path()                   # before a build of several minutes
        _print._need("playwright.sync_api")
        _print._need("pypdf")
        if args.no_build:
            return _print_pdf(book, args)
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
    if args.pdf:
        return _print_pdf(book, args)
    return 0
