r"""Argument checking shared by every ``relcourse`` command: one-line errors, ranges, paths.

Every value that reaches a command has passed one of the argparse types of this module, so
a bad command line ends in one line on stderr and exit code 2 before any work starts:

- :class:`Number` and :class:`Integer`: finite numbers and integers within a documented
  range (negative numbers in exponent notation such as ``-1e3`` included, see
  :class:`Parser`);
- :class:`OutputFile` and :class:`OutputDir`: where a command may write (a file name with
  an allowed suffix in an existing folder, not a folder itself, not too long for the file
  system);
- :func:`atomic_outputs`: write to temporary files next to the targets and move them into
  place only when everything succeeded, so a failure never leaves half-written output.

The supported ranges are the constants of :data:`LIMITS`; the README's command section
lists them.

Examples
--------
>>> T = Number(-10.0, 10.0, unit="s")
>>> T("-1e0")
-1.0
>>> try:
...     T("1e308")
... except Exception as err:
...     print(err)
must be a number from -10 to 10 (s); got '1e308'
>>> Integer(1, 5)("2e0")
2
"""

__all__ = [
    "LIMITS",
    "CLIError",
    "Integer",
    "Number",
    "OutputDir",
    "OutputFile",
    "Parser",
    "Size",
    "atomic_outputs",
    "course_notebooks",
    "find_dir",
]

import argparse
import contextlib
import errno
import math
import os
import re
import tempfile
from pathlib import Path

_PKG_ROOT = Path(__file__).resolve().parents[2]
_NOTEBOOK_RX = re.compile(r"^\d\d_.*\.ipynb$")

#: The supported ranges of the command line (documented in ``--help`` and the README).
LIMITS = {
    # |t_obs| (s): the figures place a body of size ~1 at distances up to ~1e6 with float64
    # accuracy to spare; beyond that every panel shows a dot (and far beyond, near 1e154,
    # the core's float64 products overflow).
    "t_obs": 1e6,
    # panels in one image (a 4-column grid of 3 rows)
    "panels": 12,
    # animation frames (at 12 fps, 14 minutes of film; each frame takes ~0.1 s to draw)
    "frames": 10_000,
    # image resolution (dots per inch); 600 dpi makes a 12-panel PNG of ~7700 x 5800 pixels
    "dpi": (10, 600),
    # frames per second (GIF delays are whole hundredths of a second: at most 50 fps)
    "fps": (0.1, 60.0),
    # image width and height in pixels (--size WxH): 4096 x 4096 ray-traces in ~30 s and
    # needs ~6 GB of per-pixel fields
    "size": (16, 4096),
}


class CLIError(Exception):
    """A failure to report on one line: ``code`` 1 (the work failed) or 2 (bad usage).

    Examples
    --------
    >>> err = CLIError("unknown scene 'x'", code=2)
    >>> str(err), err.code
    ("unknown scene 'x'", 2)
    """

    def __init__(self, message, code=1, prog=None):
        super().__init__(message)
        self.code = int(code)
        self.prog = prog


# Negative numbers, also in exponent notation ("-1e3", "-.5E-2") and "-inf"/"-nan" (so that
# they reach the type check and get its message), are values, not options.
_NEGATIVE_NUMBER = re.compile(
    r"^-(?:(?:\d[\d_]*\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|inf(?:inity)?|nan)$", re.IGNORECASE
)


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors (a :class:`CLIError` with code 2) and negative numbers
    in exponent notation.

    Examples
    --------
    >>> p = Parser(prog="demo")
    >>> _ = p.add_argument("--t", type=float, nargs="+")
    >>> p.parse_args(["--t", "-1e3", "2"]).t
    [-1000.0, 2.0]
    """

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        # argparse's own pattern (^-\d+$|^-\d*\.\d+$) misses "-1e3": it would be taken for
        # an option and "--t-obs -1e3" would fail with "expected at least one argument".
        self._negative_number_matcher = _NEGATIVE_NUMBER

    def error(self, message):
        raise CLIError(f"{message} (see `{self.prog} --help`)", code=2, prog=self.prog)


def _g(x):
    """``1e+06`` -> ``1e6``, ``0.1`` -> ``0.1``."""
    return re.sub(r"e([+-])0*(\d)", lambda m: "e" + ("-" if m[1] == "-" else "") + m[2],
                  f"{x:g}")


class Number:
    """argparse type: a finite float, optionally in ``[lo, hi]`` (``(lo, hi]`` if ``lo_open``).

    Examples
    --------
    >>> Number(0.0, lo_open=True)("0.5")
    0.5
    >>> Number(0.0, lo_open=True).describe()
    'a number > 0'
    """

    def __init__(self, lo=None, hi=None, *, lo_open=False, unit=""):
        self.lo, self.hi, self.lo_open, self.unit = lo, hi, lo_open, unit
        self.__name__ = "number"

    def describe(self):
        """The allowed values, in words."""
        unit = f" ({self.unit})" if self.unit else ""
        lo, hi = self.lo, self.hi
        if lo is not None and hi is not None and not self.lo_open:
            return f"a number from {_g(lo)} to {_g(hi)}{unit}"
        parts = []
        if lo is not None:
            parts.append(f"{'>' if self.lo_open else '>='} {_g(lo)}")
        if hi is not None:
            parts.append(f"<= {_g(hi)}")
        return "a finite number" + unit if not parts else (
            "a number " + " and ".join(parts) + unit)

    def __call__(self, text):
        try:
            value = float(text)
        except (TypeError, ValueError):
            raise argparse.ArgumentTypeError(
                f"must be {self.describe()}; got {text!r}") from None
        ok = math.isfinite(value)
        if ok and self.lo is not None:
            ok = value > self.lo if self.lo_open else value >= self.lo
        if ok and self.hi is not None:
            ok = value <= self.hi
        if not ok:
            raise argparse.ArgumentTypeError(f"must be {self.describe()}; got {text!r}")
        return value


class Integer:
    """argparse type: an integer in ``[lo, hi]`` (``"1e3"`` is accepted as 1000).

    Examples
    --------
    >>> Integer(1, 65535)("8888")
    8888
    >>> Integer(2, 10).describe()
    'an integer from 2 to 10'
    """

    def __init__(self, lo, hi):
        self.lo, self.hi = int(lo), int(hi)
        self.__name__ = "integer"

    def describe(self):
        """The allowed values, in words."""
        return f"an integer from {self.lo} to {self.hi}"

    def __call__(self, text):
        try:
            value = int(text)
        except (TypeError, ValueError):
            try:
                f = float(text)
            except (TypeError, ValueError):
                f = math.nan
            value = int(f) if math.isfinite(f) and f.is_integer() else None
        if value is None or not self.lo <= value <= self.hi:
            raise argparse.ArgumentTypeError(f"must be {self.describe()}; got {text!r}")
        return value


class Size:
    """argparse type: ``WxH``, an image size in pixels, each side in ``[lo, hi]``.

    Examples
    --------
    >>> Size(16, 4096)("1024x768")
    (1024, 768)
    >>> Size(16, 4096).describe()
    'WIDTHxHEIGHT in pixels, each from 16 to 4096'
    """

    _RX = re.compile(r"^\s*(\d+)\s*[xX]\s*(\d+)\s*$")

    def __init__(self, lo, hi):
        self.lo, self.hi = int(lo), int(hi)
        self.__name__ = "size"

    def describe(self):
        """The allowed values, in words."""
        return f"WIDTHxHEIGHT in pixels, each from {self.lo} to {self.hi}"

    def __call__(self, text):
        m = self._RX.match(str(text))
        if m is None or not all(self.lo <= int(g) <= self.hi for g in m.groups()):
            raise argparse.ArgumentTypeError(f"must be {self.describe()}; got {text!r}")
        return int(m[1]), int(m[2])


# ------------------------------------------------------------------------------- paths
def _name_max(folder):
    try:
        return os.pathconf(folder, "PC_NAME_MAX")
    except (OSError, ValueError, AttributeError):  # pragma: no cover - exotic systems
        return 255


def _nearest_existing(path):
    """The closest ancestor of ``path`` (or itself) that exists, and the missing parts."""
    missing = []
    p = path
    while True:
        try:
            os.stat(p)
            return p, missing[::-1]
        except OSError as err:
            if err.errno not in (errno.ENOENT, errno.ENOTDIR, errno.ENAMETOOLONG):
                raise
            missing.append(p.name)
            if p.parent == p:  # pragma: no cover - the root always exists
                return p, missing[::-1]
            p = p.parent


def _check_path(text, want_dir):
    """Common checks of a path to write: returns the expanded Path or raises a message."""
    if not str(text).strip():
        raise argparse.ArgumentTypeError("must not be empty")
    path = Path(text).expanduser()
    if len(os.fsencode(str(path.absolute()))) >= 4096:
        raise argparse.ArgumentTypeError(
            f"the path is {len(os.fsencode(str(path.absolute())))} bytes long; at most 4095")
    try:
        base, missing = _nearest_existing(path.absolute())
        limit = _name_max(base if base.is_dir() else base.parent)
        for part in missing or [path.name]:
            if len(os.fsencode(part)) > limit:
                raise argparse.ArgumentTypeError(
                    f"the name {part[:24]!r}... is {len(os.fsencode(part))} bytes long; "
                    f"this file system allows at most {limit}"
                )
        if not missing:                       # the path exists
            if path.is_dir() and not want_dir:
                raise argparse.ArgumentTypeError(
                    f"{str(path)!r} is a folder; give a file name, e.g. {str(path / 'x')!r}")
            if not path.is_dir() and want_dir:
                raise argparse.ArgumentTypeError(f"{str(path)!r} is a file, not a folder")
        elif not base.is_dir():
            raise argparse.ArgumentTypeError(f"{str(base)!r} is a file, not a folder")
        elif not want_dir and len(missing) > 1:
            raise argparse.ArgumentTypeError(f"folder {str(path.parent)!r} does not exist")
    except (OSError, ValueError) as err:       # ValueError: an embedded NUL character
        raise argparse.ArgumentTypeError(
            f"cannot use {str(text)!r}: {getattr(err, 'strerror', None) or err}") from None
    return path


class OutputFile:
    """argparse type: a file to write, with one of ``suffixes``, in an existing folder.

    Examples
    --------
    >>> import tempfile
    >>> out = OutputFile((".png", ".svg"))
    >>> d = tempfile.mkdtemp()
    >>> out(d + "/fig.PNG").name
    'fig.PNG'
    >>> for bad in (d, d + "/fig.jpg", d + "/no/such/fig.png"):
    ...     try:
    ...         out(bad)
    ...     except Exception as err:
    ...         print(str(err).replace(d, "D"))
    'D' is a folder; give a file name, e.g. 'D/x'
    the file must end in .png or .svg; got 'fig.jpg'
    folder 'D/no/such' does not exist
    """

    def __init__(self, suffixes):
        self.suffixes = tuple(s.lower() for s in suffixes)
        self.__name__ = "file name"

    def __call__(self, text):
        path = _check_path(text, want_dir=False)
        if path.suffix.lower() not in self.suffixes:
            allowed = (", ".join(self.suffixes[:-1]) + " or " if len(self.suffixes) > 1
                       else "") + self.suffixes[-1]
            raise argparse.ArgumentTypeError(
                f"the file must end in {allowed}; got {path.name!r}")
        return path


class OutputDir:
    """argparse type: a folder to write into (it may not exist yet; it must not be a file).

    Examples
    --------
    >>> import tempfile, os
    >>> d = tempfile.mkdtemp()
    >>> OutputDir()(d + "/new/student").name
    'student'
    >>> open(d + "/f", "w").close()
    >>> try:
    ...     OutputDir()(d + "/f")
    ... except Exception as err:
    ...     print(str(err).replace(d, "D"))
    'D/f' is a file, not a folder
    """

    def __init__(self):
        self.__name__ = "folder"

    def __call__(self, text):
        return _check_path(text, want_dir=True)


def find_dir(name, given=None):
    """``given``, else ``./name``, else ``name`` next to the installed package."""
    if given is not None:
        path = Path(given).expanduser()
        if not path.is_dir():
            raise CLIError(f"--{name}: folder not found: {path}", code=2)
        return path.resolve()
    for cand in (Path.cwd() / name, _PKG_ROOT / name):
        if cand.is_dir():
            return cand.resolve()
    raise CLIError(
        f"no {name}/ folder in {Path.cwd()} or {_PKG_ROOT}: run from the relcourse "
        f"repository, or pass --{name} DIR",
        code=1,
    )


def course_notebooks(folder):
    """The course notebooks of ``folder`` (``NN_*.ipynb``), sorted by name."""
    try:
        return sorted(p for p in Path(folder).iterdir()
                      if _NOTEBOOK_RX.match(p.name) and p.is_file())
    except OSError as err:
        raise CLIError(f"cannot read {folder}: {err.strerror or err}", code=1) from None


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_outputs(paths):
    """Temporary files next to ``paths``, moved onto them when the block succeeds.

    Yields one temporary path per target (same folder, same suffix, a short hidden name).
    When the block ends without an exception every temporary file is renamed onto its
    target (``os.replace``, atomic within a file system) with the usual permissions; when
    it raises, the temporary files are removed and the targets are left as they were. An
    ``OSError`` (no permission, read-only or full disk) becomes a :class:`CLIError` with
    code 1.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> with atomic_outputs([d / "a.txt"]) as (tmp,):
    ...     _ = tmp.write_text("done")
    >>> sorted(p.name for p in d.iterdir()), (d / "a.txt").read_text()
    (['a.txt'], 'done')
    >>> try:
    ...     with atomic_outputs([d / "b.txt"]) as (tmp,):
    ...         _ = tmp.write_text("half")
    ...         raise RuntimeError("failed half-way")
    ... except RuntimeError:
    ...     pass
    >>> sorted(p.name for p in d.iterdir())
    ['a.txt']
    """
    paths = [Path(p) for p in paths]
    temps = []
    try:
        try:
            for path in paths:
                fd, tmp = tempfile.mkstemp(prefix=".relcourse-", suffix=path.suffix,
                                           dir=path.parent)
                os.close(fd)
                temps.append(Path(tmp))
        except OSError as err:
            raise CLIError(
                f"cannot write to {path.parent}: {err.strerror or err}", code=1) from None
        try:
            yield list(temps)
            mode = 0o666 & ~_umask()
            for tmp, path in zip(temps, paths, strict=True):
                os.chmod(tmp, mode)
                os.replace(tmp, path)
        except OSError as err:
            where = dict(zip(map(str, temps), map(str, paths), strict=True)).get(
                str(err.filename), paths[0] if len(paths) == 1 else paths[0].parent)
            raise CLIError(f"could not write {where}: {err.strerror or err}", code=1) from None
    finally:
        for tmp in temps:
            with contextlib.suppress(OSError):
                tmp.unlink(missing_ok=True)
