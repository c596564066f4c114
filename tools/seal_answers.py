"""Make an rc2 answer token for an exercise (for notebook authors).

Usage::

    python tools/seal_answers.py 0.6666666666666666 --notebook 01_seeing_is_not_measuring \\
        --label nb01-ex2
    python tools/seal_answers.py "2/3" --notebook 01_seeing_is_not_measuring --label nb01-ex2
    python tools/seal_answers.py "[0.75, 0, 0]" --notebook 02_lines_on_the_light_cone \\
        --label nb02-ex1
    python tools/seal_answers.py "A, C" --kind choice --notebook 04_spheres_and_terrell_penrose \\
        --label nb04-ex3
    python tools/seal_answers.py "beta*t_obs/(1 + beta)" --kind symbolic \\
        --notebook 01_seeing_is_not_measuring --label nb01-ex5

It prints the token, ``rc2:<notebook>:<label>:<body>``, for the exercise's check call
(``rc.exercises.check(x, "<token>", name="x")``). Every run gives a different token for
the same answer (a random salt); any of them is valid.

VALUE by kind:

- ``number`` (default; also for ``predict`` exercises): a number, ``nan``, a nested list
  such as ``[0.75, 0, 0]``, or an exact expression without symbols such as ``2/3`` or
  ``sqrt(3)/2`` (read by sympy's parser with a restricted namespace, then rounded to
  float64 once);
- ``choice``: a letter ``B``, or several letters ``A, C`` (a multi-select question;
  ``{A}`` for a multi-select question whose only right choice is A);
- ``symbolic``: an expression in the exercise's symbols, in Python/sympy syntax.

Prefer computing the value in the worked solution and sealing it from Python
(``rc.exercises.seal(value, notebook=..., label=...)``) when it is not a simple
number: the token then holds exactly what the solution computes.

A bad VALUE or option prints one line on stderr and exits 1 (2 for a usage error).
"""

__all__ = ["main", "parse_value"]

import argparse
import ast
import math
import re
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from relcourse import exercises  # this checkout's library (see sys.path above)


def _number(text):
    """VALUE of a number token: a literal, a nested list, or an exact expression."""
    stripped = text.strip()
    if stripped.lower() in ("nan", "+nan", "-nan"):
        return math.nan
    try:
        value = ast.literal_eval(stripped)
    except (ValueError, SyntaxError, MemoryError, RecursionError):
        value = None
    if isinstance(value, int | float | list | tuple) and not isinstance(value, bool):
        return value
    expr = exercises._parse_text("VALUE", stripped, None, ValueError)  # restricted parser
    if expr.free_symbols:
        names = ", ".join(sorted(str(s) for s in expr.free_symbols))
        raise ValueError(f"VALUE: {text!r} has symbols ({names}); use --kind symbolic for an "
                         f"expression")
    try:
        return float(expr)
    except TypeError:
        raise ValueError(f"VALUE: {text!r} is not a real number") from None


def parse_value(text, kind):
    """The value VALUE stands for, as :func:`relcourse.exercises.seal` takes it.

    Examples
    --------
    >>> parse_value("2/3", "number")
    0.6666666666666666
    >>> sorted(parse_value("a, C", "choice"))
    ['A', 'C']
    >>> parse_value("beta/(1 + beta)", "symbolic")
    'beta/(1 + beta)'
    """
    if kind == "number":
        return _number(text)
    if kind == "choice":
        stripped = text.strip()
        braces = stripped.startswith("{") and stripped.endswith("}")
        inner = stripped[1:-1] if braces else stripped
        letters = [p.strip().upper() for p in re.split(r"[,;\s]+", inner) if p.strip()]
        if not letters or not all(re.fullmatch(r"[A-Z]", p) for p in letters):
            raise ValueError(f"VALUE: a choice is a letter or letters such as 'B', 'A, C' or "
                             f"'{{A}}' (a multi-select with one right choice); got {text!r}")
        return letters[0] if len(letters) == 1 and not braces else set(letters)
    return text


def main(argv=None):
    """Command line entry point; returns the exit status."""
    parser = argparse.ArgumentParser(
        prog="seal_answers.py", description="Print an rc2 answer token for one exercise.")
    parser.add_argument("value", metavar="VALUE", help="the expected answer")
    parser.add_argument("--notebook", required=True, metavar="STEM",
                        help="the notebook's file name without .ipynb")
    parser.add_argument("--label", required=True, help="the exercise label, e.g. nb04-ex2")
    parser.add_argument("--kind", choices=("number", "choice", "symbolic"), default="number",
                        help="what VALUE is (default: number)")
    args = parser.parse_args(argv)
    try:
        value = parse_value(args.value, args.kind)
        token = exercises.seal(value, notebook=args.notebook, label=args.label, kind=args.kind)
    except ValueError as exc:
        print(f"seal_answers.py: error: {exc}", file=sys.stderr)
        return 1
    print(token)
    return 0


if __name__ == "__main__":
    sys.exit(main())
