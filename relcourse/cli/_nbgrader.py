r"""``relcourse assign --nbgrader DIR``: the course as an nbgrader course directory.

nbgrader (https://nbgrader.readthedocs.io) is the Jupyter ecosystem's grader: a teacher
keeps *source* notebooks with the solutions and the tests, ``nbgrader generate_assignment``
writes the *release* version for the students (solutions and hidden tests removed),
``nbgrader autograde`` runs each submission in a fresh kernel with the tests put back, and
the scores go to a gradebook (an SQLite file). This module writes the source side::

    DIR/nbgrader_config.py                  course id "relcourse", gradebook DIR/gradebook.db
    DIR/source/<stem>/<stem>.ipynb          one assignment per course notebook, named after
                                            the notebook's stem (04_spheres_and_terrell_penrose)

One assignment per notebook, named after its stem, because a notebook is one lesson (about
an hour of work): the teacher releases, collects and grades lessons one at a time, and the
names sort in course order.

Each exercise of a course notebook (the format of ``tools/format_notebooks.py``) becomes
nbgrader cells; every other cell is read-only (nbgrader "locked": autograde restores it):

- a **checked** exercise (``numeric``, ``choice``, ``symbolic``, ``predict``): the answer
  cell becomes an *autograded answer*. Its source is the student placeholder
  (``length = ...``, with the cell's comments) followed by the worked solution's code between
  ``### BEGIN SOLUTION`` and ``### END SOLUTION`` (the solution's markdown as comments), so
  the teacher's notebook runs and the released cell is the placeholder alone. The answer
  cell's check calls move to a new *autograder test* cell after it, worth the exercise's
  ``metadata.relcourse.points`` (default 1), entirely between ``### BEGIN HIDDEN TESTS`` and
  ``### END HIDDEN TESTS``: the released notebook holds neither the tokens nor the tests.
  The test first asserts that each answer is not ``...`` (the checks only print "not
  answered yet" for a blank answer), then runs the checks (a wrong answer raises
  ``WrongAnswer``): correct = full points, wrong or blank = 0.
- an **open** task: each answer cell becomes a *manually graded answer* with the
  exercise's points (split over several answer cells); the rubric and the worked solution go
  between ``### BEGIN SOLUTION`` and ``### END SOLUTION`` in it, so the teacher's notebook
  shows them and the student sees the answer cell's own prompt.
- the ``{solution-start}`` ... ``{solution-end}`` cells themselves are dropped (their content
  is in the answer cell's solution region).

The released answer cell ends where the solution region was: nbgrader's code and text
stubs are set to an empty line in ``nbgrader_config.py`` (instead of its default ``raise
NotImplementedError()`` and "YOUR ANSWER HERE"), because the placeholder ``name = ...`` or
the open task's prompt is already there.
"""

__all__ = [
    "CONFIG",
    "assignment_name",
    "nbgrader_notebook",
    "write_course",
]

import ast
import copy
import re

BEGIN_SOLUTION = "### BEGIN SOLUTION"
END_SOLUTION = "### END SOLUTION"
BEGIN_HIDDEN = "### BEGIN HIDDEN TESTS"
END_HIDDEN = "### END HIDDEN TESTS"
_CHECK_FUNCS = ("check", "check_choice", "check_symbolic", "check_prediction")

#: The ``nbgrader_config.py`` written into the course directory.
CONFIG = '''\
"""nbgrader configuration of the relcourse course (written by `relcourse assign --nbgrader`).

Run nbgrader from this folder: nbgrader generate_assignment ASSIGNMENT, then
nbgrader autograde ASSIGNMENT (submissions in submitted/<student>/<assignment>/).
"""
import os

c = get_config()  # noqa: F821 (nbgrader's config loader defines it)
_here = os.path.dirname(os.path.abspath(__file__))

c.CourseDirectory.course_id = "relcourse"
c.CourseDirectory.root = _here
c.CourseDirectory.db_url = "sqlite:///" + os.path.join(_here, "gradebook.db")
# The answer cells keep their placeholder (`name = ...`) before the solution region, so the
# released cell needs no stub (nbgrader's default is `raise NotImplementedError()`).
c.ClearSolutions.code_stub = {"python": ""}
c.ClearSolutions.text_stub = ""     # an open task's answer cell keeps its own prompt
# Course notebooks render figures: give a cell more than nbgrader's default 30 s.
c.Execute.timeout = 300
# Feedback for students (nbgrader generate_feedback) without the hidden tests' source (a
# failing test's traceback still quotes its line).
c.GenerateFeedback.preprocessors = [
    "nbgrader.preprocessors.GetGrades",
    "nbgrader.preprocessors.ClearHiddenTests",
    "nbconvert.preprocessors.CSSHTMLHeaderPreprocessor",
]
'''


def assignment_name(path):
    """The nbgrader assignment of a course notebook: its stem.

    >>> assignment_name("notebooks/04_spheres_and_terrell_penrose.ipynb")
    '04_spheres_and_terrell_penrose'
    """
    name = str(path).replace("\\", "/").rsplit("/", 1)[-1]
    return name[:-6] if name.endswith(".ipynb") else name


def _meta(grade_id, *, solution=False, grade=False, locked=False, points=None):
    meta = {"grade": grade, "grade_id": grade_id, "locked": locked, "schema_version": 3,
            "solution": solution, "task": False}
    if grade:
        meta["points"] = points
    return meta


def _is_check(stmt):
    if not (isinstance(stmt, ast.Expr) and isinstance(stmt.value, ast.Call)):
        return False
    f = stmt.value.func
    return (f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", None)) in _CHECK_FUNCS


def placeholder(source):
    """The student form of a checked answer cell: its comments and ``name = ...``.

    Check calls and any other code are dropped (the checks go to the hidden test).

    >>> print(placeholder('# Replace ... with x.\\nx = 2.0\\nrc.exercises.check(x, "rc2:a")'))
    # Replace ... with x.
    x = ...
    """
    lines = source.splitlines()
    try:
        tree = ast.parse(source)
    except SyntaxError:
        return "\n".join(line for line in lines if line.lstrip().startswith("#"))
    covered, out = set(), {}
    for stmt in tree.body:
        first, last = stmt.lineno - 1, stmt.end_lineno - 1
        covered.update(range(first, last + 1))
        if isinstance(stmt, ast.Assign | ast.AnnAssign) and not _is_check(stmt):
            targets = stmt.targets if isinstance(stmt, ast.Assign) else [stmt.target]
            names = " = ".join(ast.get_source_segment(source, t) or "_" for t in targets)
            out[first] = f"{names} = ..."
    keep = []
    for k, line in enumerate(lines):
        if k in out:
            keep.append(out[k])
        elif k not in covered and line.lstrip().startswith("#"):
            keep.append(line)
    return "\n".join(keep)


def _as_comments(text):
    return "\n".join(f"# {line}".rstrip() for line in text.strip("\n").splitlines())


def _solution_text(nb, cells, *, code):
    """The worked solution's cells as one block: code as is, markdown as comments (code)
    or as text (markdown)."""
    parts = []
    for i in cells:
        cell = nb.cells[i]
        src = cell.source.strip("\n")
        src = re.sub(r"^(%|#) Worked solution( \(continued\))?\n?", "", src)
        if not src.strip():
            continue
        if code and cell.cell_type != "code":
            src = _as_comments(src)
        elif not code and cell.cell_type == "code":
            src = "```python\n" + src + "\n```"
        parts.append(src)
    return "\n".join(parts) if code else "\n\n".join(parts)


def _hidden_test(ex):
    lines = [f"# Autograder test of exercise {ex.label} ({ex.points} "
             f"point{'s' if ex.points != 1 else ''}): hidden from students, run by "
             "nbgrader autograde.", BEGIN_HIDDEN]
    for chk in ex.checks:
        name = chk.name or chk.answer
        lines.append(f"assert ({chk.answer}) is not ..., {name + ': not answered'!r}")
    lines.extend(chk.source for chk in ex.checks)
    lines.append(END_HIDDEN)
    return "\n".join(lines)


def _split(points, n):
    return [points // n + (1 if k < points % n else 0) for k in range(n)]


def nbgrader_notebook(nb, course):
    """The nbgrader source version of a course notebook (a new object).

    Parameters
    ----------
    nb : nbformat.NotebookNode
        A course notebook (version 4), not changed.
    course : relcourse.cli._course.CourseNotebook
        Its parsed exercises (``parse_notebook(nb, name)``).

    Returns
    -------
    (nbformat.NotebookNode, dict)
        The notebook and counts ``{"autograded": ..., "manual": ..., "points": ...}``.
    """
    from nbformat.v4 import new_code_cell

    out = copy.deepcopy(nb)
    role = {}                           # cell index -> (kind of cell, exercise)
    for ex in course.exercises:
        for i in ex.answer_cells:
            role[i] = ("answer", ex)
        dropped = set(ex.solution_cells) | set(ex.rubric_cells)
        for i in (ex.solution_start, ex.solution_end):
            if i is not None:
                dropped.add(i)
        for i in dropped:
            role[i] = ("drop", ex)
    cells = []
    counts = {"autograded": 0, "manual": 0, "points": 0}
    ids = set()

    def unique(base):
        gid, k = re.sub(r"[^A-Za-z0-9_-]", "-", base), 2
        while gid in ids:
            gid, k = f"{base}-{k}", k + 1
        ids.add(gid)
        return gid

    for i, cell in enumerate(out.cells):
        what, ex = role.get(i, ("locked", None))
        if what == "drop":
            continue
        cell.metadata.pop("jupyter", None)
        if cell.cell_type == "code":
            cell.outputs, cell.execution_count = [], None
        if what == "locked":
            cell.metadata["nbgrader"] = _meta(unique(f"cell-{cell.get('id', i)}"),
                                              locked=True)
            cells.append(cell)
            continue
        answers = list(ex.answer_cells)
        k = answers.index(i)
        gid = unique(f"{ex.label}-answer" + (f"-{k + 1}" if k else ""))
        if ex.kind == "open":
            code = cell.cell_type == "code"
            sol_cells = list(ex.solution_cells)
            parts = [cell.source.rstrip("\n"), BEGIN_SOLUTION]
            if k == 0:
                rubric = _solution_text(nb, ex.rubric_cells, code=code)
                model = _solution_text(nb, [j for j in sol_cells if j not in ex.rubric_cells],
                                       code=code)
                if rubric:
                    parts.append("# Rubric (for the grader):\n" + rubric if code
                                 else "**Rubric (for the grader):**\n\n" + rubric)
                if model:
                    parts.append("# Model answer:\n" + model if code
                                 else "**Model answer:**\n\n" + model)
            parts.append(END_SOLUTION)
            cell.source = "\n".join(p for p in parts if p)
            pts = _split(ex.points, len(answers))[k]
            cell.metadata["nbgrader"] = _meta(gid, solution=True, grade=True, points=pts)
            counts["manual"] += 1
            counts["points"] += pts
            cells.append(cell)
            continue
        if cell.cell_type != "code":
            raise ValueError(f"{course.name}: exercise {ex.label}: the answer cell of a "
                             f"{ex.kind} exercise must be a code cell")
        head = placeholder(cell.source)
        body = _solution_text(nb, ex.solution_cells, code=True) if k == len(answers) - 1 \
            else ""
        cell.source = "\n".join(p for p in (head, BEGIN_SOLUTION, body, END_SOLUTION) if p)
        cell.metadata["nbgrader"] = _meta(gid, solution=True)
        cells.append(cell)
        if k == len(answers) - 1:
            test = new_code_cell(_hidden_test(ex))
            test.id = unique(f"{ex.label}-test")
            test.metadata["nbgrader"] = _meta(test.id, grade=True, locked=True,
                                              points=ex.points)
            cells.append(test)
            counts["autograded"] += 1
            counts["points"] += ex.points
    out.cells = cells
    return out, counts


def write_course(target, converted):
    """Write the nbgrader course directory ``target``.

    ``converted`` is a list of ``(stem, nbgrader notebook)``; every file is written to a
    temporary name first and moved into place together (see ``_args.atomic_outputs``).
    """
    import nbformat

    from ._args import atomic_outputs

    paths = [target / "nbgrader_config.py"]
    for stem, _ in converted:
        (target / "source" / stem).mkdir(parents=True, exist_ok=True)
        paths.append(target / "source" / stem / f"{stem}.ipynb")
    with atomic_outputs(paths) as temps:
        temps[0].write_text(CONFIG, encoding="utf-8")
        for tmp, (_, nbg) in zip(temps[1:], converted, strict=True):
            nbformat.write(nbg, tmp)
    return paths


# -- the command ----------------------------------------------------------------------------
def run(target, notebooks, parsed, *, force=False):
    """``relcourse assign --nbgrader DIR``: convert every notebook, then write them all.

    ``parsed`` is a list of ``(path, nb, CourseNotebook)`` (``_course.read_notebook``),
    already validated. Notebooks without exercises get no assignment.
    """
    from ._args import CLIError

    target = target.resolve()
    if target == notebooks:
        raise CLIError("--nbgrader must not be the notebooks folder itself", code=2)
    converted, totals = [], []
    for path, nb, course in parsed:
        if not course.exercises:
            continue
        try:
            nbg, counts = nbgrader_notebook(nb, course)
        except ValueError as err:
            raise CLIError(f"{path.name}: {err}; nothing was written", code=1) from None
        converted.append((assignment_name(path), nbg))
        totals.append(counts)
    existing = [stem for stem, _ in converted if (target / "source" / stem).exists()]
    if existing and not force:
        raise CLIError(f"{target} already holds the assignment {existing[0]} (and "
                       f"{len(existing) - 1} more): pass --force to overwrite", code=2)
    try:
        target.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise CLIError(f"cannot create {target}: {err.strerror or err}", code=1) from None
    write_course(target, converted)
    for (stem, _), counts in zip(converted, totals, strict=True):
        print(f"relcourse assign: nbgrader assignment {stem}: {counts['autograded']} "
              f"autograded, {counts['manual']} manually graded, {counts['points']} points")
    plural = "s" if len(converted) != 1 else ""
    print(f"relcourse assign: wrote an nbgrader course of {len(converted)} assignment{plural} to "
          f"{target} (nbgrader_config.py, source/<assignment>/); run `nbgrader "
          f"generate_assignment ASSIGNMENT` there")
    return 0
