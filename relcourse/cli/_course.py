r"""The course notebooks' exercises as data: one parser and validator for every teaching tool.

``relcourse assign`` (student versions, answer keys, the nbgrader course), ``relcourse
grade``, the teachers' page of the book and ``tools/format_notebooks.py`` all read a
notebook's exercises through :func:`parse_notebook`, so they agree on what an exercise is
and all reject the same mistakes.

The exercise format (see ``tools/format_notebooks.py``), cell by cell::

    markdown  ```{exercise} Title                 metadata.relcourse = {"kind": ...,
              :label: nbNN-exK                                          "points": 1}
              ```                                 (both optional; see below)
    code      tags: [answer]                      the student's cell(s): code, or markdown
                                                  for an open task; its check call, e.g.
                                                  rc.exercises.check(x, "rc2:...", name="x")
    markdown  ```{solution-start} nbNN-exK
              ```
    ...       the worked solution; for an open task a markdown cell tagged ``rubric``
    markdown  ```{solution-end}
              ```

``metadata.relcourse.kind`` is one of :data:`KINDS`; without it the kind is that of the
answer cell's check call (``check`` numeric, ``check_choice`` choice, ``check_symbolic``
symbolic, ``check_prediction`` predict), and ``numeric`` when there is none (which is then an
error: a numeric exercise needs its check; mark tasks without one ``"kind": "open"``).
``points`` is a positive integer, default 1. An ungated ``{solution} LABEL`` directive (one
cell) is accepted as a solution too.

:func:`parse_notebook` is strict: every problem below is a :class:`CourseError` whose
message names the notebook and the cell (cells are counted from 0, as nbformat and
``tools/format_notebooks.py`` count them):

- an unknown or misspelt directive (``{solution-strat}``, ``{exercise-begin}``, any
  ``{solution...}``/``{exercise...}`` or near miss of ours such as ``{soluton-end}``);
- a ``{solution-start}`` inside a solution, or never closed; a ``{solution-end}`` without
  a start; a solution without a label or whose label matches no exercise;
- an exercise without a ``:label:``, two exercises with the same label, an exercise
  without an ``answer`` cell;
- unknown ``metadata.relcourse`` keys, an unknown kind, points that are not a positive
  integer; a check call that does not fit the kind (or none where the kind needs one);
- a ``rubric`` cell outside a solution.

This module is part of the CLI layer: the standard library and nbformat only.

Examples
--------
>>> from nbformat.v4 import new_notebook, new_markdown_cell, new_code_cell
>>> nb = new_notebook(cells=[
...     new_markdown_cell("```{exercise} Half of two\n:label: t-ex1\nWhat is 2/2?\n```",
...                       metadata={"relcourse": {"points": 2}}),
...     new_code_cell('half = ...\nrc.exercises.check(half, "rc2:abc", name="half")',
...                   metadata={"tags": ["answer"]}),
...     new_markdown_cell("```{solution-start} t-ex1\n```"),
...     new_code_cell("# Worked solution\nhalf = 2 / 2"),
...     new_markdown_cell("```{solution-end}\n```")])
>>> course = parse_notebook(nb, "01_demo")
>>> ex = course.exercises[0]
>>> ex.label, ex.title, ex.kind, ex.points, ex.answer_cells, ex.solution_cells
('t-ex1', 'Half of two', 'numeric', 2, (1,), (3,))
>>> ex.checks[0].func, ex.checks[0].name, ex.checks[0].token
('check', 'half', 'rc2:abc')
>>> nb.cells[2].source = "```{solution-strat} t-ex1\n```"
>>> try:
...     parse_notebook(nb, "01_demo")
... except CourseError as err:
...     print(err)
01_demo, cell 2: unknown directive {solution-strat} (did you mean {solution-start}?)
"""

__all__ = [
    "CHECK_KINDS",
    "DIRECTIVES",
    "KINDS",
    "Check",
    "CourseError",
    "CourseNotebook",
    "Exercise",
    "directive_problem",
    "directives",
    "exercise_metadata",
    "parse_notebook",
    "read_notebook",
]

import ast
import difflib
import re
from dataclasses import dataclass
from pathlib import Path

#: The exercise kinds of ``metadata.relcourse.kind``.
KINDS = ("numeric", "choice", "symbolic", "predict", "open")
#: The check function of ``relcourse.exercises`` each kind is graded with.
CHECK_KINDS = {"check": "numeric", "check_choice": "choice",
               "check_symbolic": "symbolic", "check_prediction": "predict"}
#: The directives of the exercise format.
DIRECTIVES = ("exercise", "solution-start", "solution-end", "solution")
_META_KEYS = ("kind", "points")
_OPEN = re.compile(r"^(?P<indent>\s{0,3})(?P<fence>`{3,}|:{3,})\{(?P<name>[^}\s]*)\}"
                   r"(?P<arg>.*)$")
_OTHER_FENCE = re.compile(r"^\s{0,3}(`{3,}|~{3,})")


class CourseError(ValueError):
    """A notebook's exercise structure or metadata is wrong (the message names the cell)."""


@dataclass(frozen=True)
class Check:
    """One check call in an answer cell: ``rc.exercises.check(x, "rc2:...", name="x")``.

    ``func`` is the function's name (a key of :data:`CHECK_KINDS`), ``name`` the value of
    its ``name=`` argument (None when not given as a string), ``token`` the token string
    (None when the expected value is not a string literal, e.g. ``seal(1.0)``), ``cell``
    the cell index, ``source`` the call's source text, ``answer`` the source of its first
    argument (the student's answer) and ``rest`` the source of the remaining arguments.
    """

    func: str
    name: str | None
    token: str | None
    cell: int
    source: str
    answer: str
    rest: str


@dataclass(frozen=True)
class Exercise:
    """One exercise of a notebook (cell indices count from 0)."""

    label: str
    title: str
    kind: str
    points: int
    cell: int                       # the {exercise} directive's cell
    answer_cells: tuple = ()
    solution_cells: tuple = ()      # cells strictly inside the solution (or the {solution})
    solution_start: int | None = None
    solution_end: int | None = None
    rubric_cells: tuple = ()
    checks: tuple = ()              # Check objects, in cell order

    @property
    def graded(self):
        """True when a check grades it (every kind but ``open``)."""
        return self.kind != "open"


@dataclass(frozen=True)
class CourseNotebook:
    """The exercises of one notebook, in order."""

    name: str
    exercises: tuple

    def exercise(self, label):
        """The exercise labelled ``label`` (KeyError if none)."""
        for ex in self.exercises:
            if ex.label == label:
                return ex
        raise KeyError(label)

    @property
    def max_points(self):
        """The sum of the exercises' points."""
        return sum(ex.points for ex in self.exercises)


def _is_close(line, fence):
    s = line.strip()
    return len(s) >= len(fence) and set(s) == {fence[0]}


def directives(text):
    r"""The fenced directives of markdown ``text``: a list of ``(name, arg, options, body)``.

    ``options`` maps ``:key: value`` lines at the top of the body. Only directives at the
    top level are returned (not those inside another fenced block, e.g. an example).

    >>> directives("Intro\n```{exercise} T\n:label: a-1\nDo.\n```\n````{solution-end}\n````")
    [('exercise', 'T', {'label': 'a-1'}, 'Do.'), ('solution-end', '', {}, '')]
    """
    lines = text.split("\n")
    found, i = [], 0
    while i < len(lines):
        m = _OPEN.match(lines[i])
        other = None if m else _OTHER_FENCE.match(lines[i])
        if m is None and other is None:
            i += 1
            continue
        fence = m.group("fence") if m else other.group(1)
        j = i + 1
        while j < len(lines) and not _is_close(lines[j], fence):
            j += 1
        if m:
            if j == len(lines) and (m.group("name") in DIRECTIVES
                                    or directive_problem(m.group("name"))):
                raise CourseError(f"the {{{m.group('name')}}} directive opened by "
                                  f"{fence!r} is never closed")
            body = lines[i + 1:j]
            options = {}
            while body and re.match(r"^\s*:[\w-]+:", body[0]):
                key, _, value = body.pop(0).strip()[1:].partition(":")
                options[key] = value.strip()
            found.append((m.group("name"), m.group("arg").strip(), options,
                          "\n".join(body).strip("\n")))
        i = j + 1
    return found


def directive_problem(name):
    """Why directive ``name`` is wrong (unknown or misspelt), or None if it is fine.

    None for the format's directives and for directives that are clearly something else.

    >>> directive_problem("solution-start") is None, directive_problem("note") is None
    (True, True)
    >>> directive_problem("exercize")
    'unknown directive {exercize} (did you mean {exercise}?)'
    """
    if name in DIRECTIVES:
        return None
    low = name.lower()
    close = difflib.get_close_matches(low, DIRECTIVES, n=1, cutoff=0.75)
    if low.startswith(("solution", "exercise")) or close:
        hint = f" (did you mean {{{close[0]}}}?)" if close else (
            " (the course format uses {exercise}, {solution-start} and {solution-end})")
        return f"unknown directive {{{name}}}{hint}"
    return None


def _calls(source):
    """The check calls of a code cell's source: ``(func, node)``."""
    try:
        tree = ast.parse(source)
    except SyntaxError:
        return None
    calls = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            f = node.func
            fname = f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", None)
            if fname in CHECK_KINDS:
                calls.append((fname, node))
    return sorted(calls, key=lambda c: (c[1].lineno, c[1].col_offset))


def _literal_str(node):
    return node.value if isinstance(node, ast.Constant) and isinstance(node.value, str) else None


def _check(source, idx, where):
    calls = _calls(source)
    if calls is None:
        return None
    out = []
    for fname, node in calls:
        seg = ast.get_source_segment(source, node)
        if not node.args:
            raise CourseError(f"{where}: {fname}(...) needs the answer as its first argument")
        kw = {k.arg: k.value for k in node.keywords if k.arg}
        token_node = node.args[1] if len(node.args) > 1 else kw.get(
            "token", kw.get("expected"))
        if token_node is None:
            raise CourseError(f"{where}: {fname}(...) has no token (its second argument)")
        rest = [ast.get_source_segment(source, a) for a in node.args[1:]]
        rest += [f"{k.arg}={ast.get_source_segment(source, k.value)}" if k.arg else
                 f"**{ast.get_source_segment(source, k.value)}" for k in node.keywords]
        out.append(Check(func=fname, name=_literal_str(kw["name"]) if "name" in kw else None,
                         token=_literal_str(token_node), cell=idx, source=seg,
                         answer=ast.get_source_segment(source, node.args[0]),
                         rest=", ".join(rest)))
    return out


def exercise_metadata(cell, where="notebook"):
    """``(kind or None, points)`` of an exercise directive's cell, validated.

    ``metadata.relcourse`` may hold ``kind`` (one of :data:`KINDS`) and ``points`` (a
    positive integer, default 1), nothing else; anything wrong is a `CourseError` starting
    with ``where``.

    >>> exercise_metadata({"metadata": {"relcourse": {"kind": "choice", "points": 2}}})
    ('choice', 2)
    >>> try:
    ...     exercise_metadata({"metadata": {"relcourse": {"points": 0}}}, "a.ipynb, cell 3")
    ... except CourseError as err:
    ...     print(err)
    a.ipynb, cell 3: metadata.relcourse points must be a positive integer; got 0
    """
    meta = cell.get("metadata", {}).get("relcourse", {})
    if not isinstance(meta, dict):
        raise CourseError(f"{where}: metadata.relcourse must be a mapping; got {meta!r}")
    unknown = sorted(set(meta) - set(_META_KEYS))
    if unknown:
        raise CourseError(f"{where}: unknown metadata.relcourse key {unknown[0]!r} (allowed: "
                          f"{', '.join(_META_KEYS)})")
    kind = meta.get("kind")
    if kind is not None and kind not in KINDS:
        raise CourseError(f"{where}: unknown exercise kind {kind!r} in metadata.relcourse "
                          f"(allowed: {', '.join(KINDS)})")
    points = meta.get("points", 1)
    if isinstance(points, bool) or not isinstance(points, int) or points < 1:
        raise CourseError(f"{where}: metadata.relcourse points must be a positive integer; "
                          f"got {points!r}")
    return kind, points


def _tags(cell):
    return set(cell.get("metadata", {}).get("tags", []))


def parse_notebook(nb, name="notebook"):
    """The exercises of notebook ``nb`` (nbformat v4), validated (see the module's notes).

    Parameters
    ----------
    nb : nbformat.NotebookNode
        A version-4 notebook (not changed).
    name : str
        The notebook's name for the messages (its file name or stem).

    Returns
    -------
    CourseNotebook

    Raises
    ------
    CourseError
        The first problem found, naming ``name`` and the cell.
    """
    stem = Path(str(name)).stem
    drafts = []                           # dicts, one per exercise, in order
    by_label = {}
    solutions = []                        # (label, start, end, cells, where)
    rubric_at = []                        # cells tagged rubric, with the open solution
    open_sol = None                       # [label, start cell, cells]
    current = None
    for idx, cell in enumerate(nb.cells):
        where = f"{name}, cell {idx}"
        tags = _tags(cell)
        if cell.cell_type == "markdown":
            try:
                found = directives(cell.source)
            except CourseError as err:
                raise CourseError(f"{where}: {err}") from None
        else:
            found = []
        for dname, arg, options, _body in found:
            problem = directive_problem(dname)
            if problem:
                raise CourseError(f"{where}: {problem}")
            if dname not in DIRECTIVES:
                continue
            if dname == "exercise":
                if open_sol is not None:
                    raise CourseError(f"{where}: an {{exercise}} inside the solution of "
                                      f"{open_sol[0]!r} (opened at cell {open_sol[1]}): a "
                                      "{solution-end} is missing")
                label = options.get("label", "").strip()
                if not label:
                    raise CourseError(f"{where}: the exercise {arg or '(untitled)'!r} has "
                                      "no :label: (add `:label: nbNN-exK`)")
                if label in by_label:
                    raise CourseError(f"{where}: duplicate exercise label {label!r} (first "
                                      f"at cell {by_label[label]['cell']})")
                kind, points = exercise_metadata(cell, where)
                current = {"label": label, "title": arg, "kind": kind, "points": points,
                           "cell": idx, "answers": [], "checks": [], "where": where}
                drafts.append(current)
                by_label[label] = current
            elif dname == "solution-start":
                if open_sol is not None:
                    raise CourseError(f"{where}: {{solution-start}} inside the solution of "
                                      f"{open_sol[0]!r} (opened at cell {open_sol[1]}): a "
                                      "{solution-end} is missing")
                if not arg:
                    raise CourseError(f"{where}: {{solution-start}} needs the exercise's "
                                      "label as its argument")
                open_sol = [arg, idx, []]
            elif dname == "solution-end":
                if open_sol is None:
                    raise CourseError(f"{where}: {{solution-end}} without a "
                                      "{solution-start}")
                solutions.append((open_sol[0], open_sol[1], idx, tuple(open_sol[2]),
                                  f"{name}, cell {open_sol[1]}"))
                open_sol = None
            elif dname == "solution":
                if not arg:
                    raise CourseError(f"{where}: {{solution}} needs the exercise's label")
                solutions.append((arg, None, None, (idx,), where))
        if not found and open_sol is not None:
            open_sol[2].append(idx)
            if "rubric" in tags:
                rubric_at.append((idx, open_sol[0]))
            continue
        if "rubric" in tags:
            raise CourseError(f"{where}: a cell tagged 'rubric' outside a solution (put the "
                              "rubric inside the exercise's solution section)")
        if "answer" in tags and open_sol is None and not found:
            if current is None:
                raise CourseError(f"{where}: an answer cell before any exercise")
            current["answers"].append(idx)
            if cell.cell_type == "code":
                current["checks"].extend(_check(cell.source, idx, where) or [])
    if open_sol is not None:
        raise CourseError(f"{name}, cell {open_sol[1]}: {{solution-start}} {open_sol[0]!r} "
                          "has no {solution-end}")
    sol_of = {}
    for label, start, end, cells, where in solutions:
        if label not in by_label:
            raise CourseError(f"{where}: the solution of {label!r} matches no exercise "
                              f"(labels: {', '.join(by_label) or 'none'})")
        sol_of.setdefault(label, []).append((start, end, cells))
    exercises = []
    for d in drafts:
        where = d["where"]
        if not d["answers"]:
            raise CourseError(f"{where}: exercise {d['label']!r} has no answer cell (a cell "
                              "tagged 'answer' after the exercise)")
        funcs = [c.func for c in d["checks"]]
        kind = d["kind"] or (CHECK_KINDS[funcs[0]] if funcs else "numeric")
        if kind == "open" and funcs:
            raise CourseError(f"{where}: exercise {d['label']!r} is an open task but its "
                              f"answer cell calls {funcs[0]}(...)")
        if kind != "open":
            want = next(f for f, k in CHECK_KINDS.items() if k == kind)
            if not funcs:
                raise CourseError(f"{where}: exercise {d['label']!r} ({kind}) has no "
                                  f"{want}(...) call in its answer cell (mark a task "
                                  "without a check with metadata relcourse kind 'open')")
            bad = [f for f in funcs if f != want]
            if bad:
                raise CourseError(f"{where}: exercise {d['label']!r} is {kind} but its "
                                  f"answer cell calls {bad[0]}(...) (expected {want})")
        sols = sol_of.get(d["label"], [])
        gated = [s for s in sols if s[0] is not None]
        rubric = tuple(i for i, lab in rubric_at if lab == d["label"])
        exercises.append(Exercise(
            label=d["label"], title=d["title"], kind=kind, points=d["points"],
            cell=d["cell"], answer_cells=tuple(d["answers"]),
            solution_cells=tuple(i for s in sols for i in s[2]),
            solution_start=gated[0][0] if gated else None,
            solution_end=gated[0][1] if gated else None,
            rubric_cells=rubric, checks=tuple(d["checks"])))
    return CourseNotebook(name=stem, exercises=tuple(exercises))


def read_notebook(path):
    """Read and parse the notebook at ``path``: ``(nb, CourseNotebook)``.

    Raises `CourseError` (naming the file) for a file that is not a valid notebook too.
    """
    import warnings

    import nbformat

    path = Path(path)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")      # e.g. nbformat's MissingIDFieldWarning
            nb = nbformat.read(path, as_version=4)
            nbformat.validate(nb)
    except OSError as err:
        raise CourseError(f"cannot read {path}: {err.strerror or err}") from None
    except Exception as err:  # nbformat raises ValueError, KeyError, TypeError, jsonschema...
        first = (str(err).strip().splitlines() or [type(err).__name__])[0]
        raise CourseError(f"{path.name}: not a valid notebook ({type(err).__name__}: "
                          f"{first})") from None
    return nb, parse_notebook(nb, path.name)
