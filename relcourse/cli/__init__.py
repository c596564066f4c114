r"""The ``relcourse`` command: run the course, build the book, render figures, hand out work.

.. code-block:: text

    relcourse lab      [--port N] [--no-browser] [--ip ADDR] [--notebooks DIR]
    relcourse book     [--open] [--port N] [--book DIR]
    relcourse render   SCENE [--t-obs T ...] [--view shape|camera|doppler] --out FILE
    relcourse scenes
    relcourse assign   --out DIR [--notebooks DIR] [--force]
    relcourse grade    SUBMISSIONS_DIR --out grades.csv [--timeout S] [--source DIR]
    relcourse export   NOTEBOOK --to html|pdf [--out FILE] [--execute]

``relcourse COMMAND --help`` explains each command. Every failure is one line on stderr,
``relcourse COMMAND: error: ...``, never a traceback; the exit code is 0 on success, 1 when
the work failed (the book build had warnings, a file could not be written, ffmpeg is
missing, the port is in use) and 2 for a bad command line (unknown scene, a value out of
its range, a missing argument). An unexpected internal error is reported the same way
(exit 1, with a request to report it); ``RELCOURSE_DEBUG=1`` shows its traceback instead.

One module per command (``relcourse.cli.lab``, ``.book``, ``.render``, ``.scenes``,
``.assign``), all checking their arguments with the types of ``relcourse.cli._args``
(ranges, output paths, atomic writes); ``relcourse.cli._process`` runs JupyterLab and the
book build in process groups of their own and stops them as a whole.

This package is the top layer (it may import every other one); it imports the heavy ones
(plotting, nbformat, JupyterLab) only inside the command that needs them, so
``relcourse --help`` is fast.

Examples
--------
>>> from relcourse.cli import main
>>> main(["render", "fig5_sphere", "--out", "x.png"])   # one line on stderr, exit 2
2
"""

__all__ = ["CLIError", "build_parser", "main", "student_notebook"]

import os
import sys
import warnings

from . import assign, book, export, grade, lab, render, scenes
from ._args import CLIError, Parser
from ._process import StopRequested
from .assign import student_notebook

_COMMANDS = (lab, book, render, scenes, assign, grade, export)


def build_parser():
    """The argument parser of ``relcourse`` (subcommands lab, book, render, scenes, assign).

    Examples
    --------
    >>> args = build_parser().parse_args(["render", "fig05_sphere", "--out", "s.png"])
    >>> args.command, args.scene, args.view, args.t_obs
    ('render', 'fig05_sphere', None, None)
    """
    from relcourse import __version__

    p = Parser(
        prog="relcourse",
        description="What fast-moving objects look like in special relativity: the course's "
        "command line.",
        epilog="Run `relcourse COMMAND --help` for the options of a command. Exit codes: "
        "0 success, 1 the work failed, 2 bad command line.",
    )
    p.add_argument("--version", action="version", version=f"relcourse {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    for command in _COMMANDS:
        command.add_parser(sub)
    return p


def _one_line(text):
    return " ".join(str(text).split())


def _show_warning(prog):
    def show(message, category, filename, lineno, file=None, line=None):
        print(f"{prog}: warning: {_one_line(message)}", file=sys.stderr)

    return show


def _run(parser, argv, state):
    args, extra = parser.parse_known_args(argv)
    if extra:                   # named by the subcommand they were given to
        prog = f"relcourse {args.command}" if args.command else "relcourse"
        raise CLIError(f"unrecognized arguments: {' '.join(extra)} (see `{prog} --help`)",
                       code=2, prog=prog)
    if args.command is None:
        names = [c.__name__.rsplit(".", 1)[-1] for c in _COMMANDS]
        raise CLIError(f"a command is required: {', '.join(names[:-1])} or {names[-1]} "
                       "(see `relcourse --help`)", code=2)
    state["prog"] = f"relcourse {args.command}"
    with warnings.catch_warnings():
        # Warnings are one line each (whatever the caller's filters); numpy's floating-point
        # warnings (overflow, invalid value) mean a number is wrong: they stop the command.
        warnings.showwarning = _show_warning(state["prog"])
        warnings.simplefilter("default")
        warnings.simplefilter("error", RuntimeWarning)
        return int(args.func(args) or 0)


def main(argv=None):
    """Run ``relcourse`` with ``argv`` (default ``sys.argv[1:]``); return the exit code.

    Examples
    --------
    >>> main(["render", "fig05_sphere", "--t-obs", "1e300", "--out", "x.png"])   # exit 2
    2
    """
    argv = sys.argv[1:] if argv is None else list(argv)
    state = {"prog": "relcourse"}

    def fail(message, code):
        print(f"{state['prog']}: error: {_one_line(message)}", file=sys.stderr)
        return code

    try:
        return _run(build_parser(), argv, state)
    except CLIError as err:
        if err.prog:
            state["prog"] = err.prog
        return fail(err, err.code)
    except (KeyboardInterrupt, StopRequested):
        return fail("interrupted", 1)
    except BrokenPipeError:  # e.g. `relcourse scenes | head`
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    except RuntimeWarning as err:
        return fail(f"numerical problem ({err}): an input is outside the range this "
                    "command supports", 1)
    except MemoryError:
        return fail("out of memory: use smaller sizes (see --help for the ranges)", 1)
    except Exception as err:
        if os.environ.get("RELCOURSE_DEBUG", "") not in ("", "0"):
            raise
        return fail(f"internal error {type(err).__name__}: {err} (this is a bug in "
                    "relcourse: please report it with the command line; RELCOURSE_DEBUG=1 "
                    "shows the traceback)", 1)
