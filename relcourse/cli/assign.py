r"""``relcourse assign``: student versions of the course notebooks (solutions removed).

Student versions follow the notebooks' exercise format: an ``{exercise}`` directive, then
an *answer cell* (a code cell tagged ``answer``), then the worked solution between a
``{solution-start} LABEL`` and a ``{solution-end}`` directive (sphinx-exercise's gated
syntax), which may span several cells. See :func:`student_notebook`.

Every notebook is read, checked and transformed before anything is written; the student
versions are then written to temporary files in the target folder and moved into place
together, so a malformed notebook, a full disk or a missing permission never leaves
half-written output.
"""

__all__ = ["add_parser", "run", "student_notebook"]

import ast
import copy
import re

from ._args import CLIError, OutputDir, atomic_outputs, course_notebooks, find_dir


def add_parser(sub):
    """Register ``relcourse assign`` on the subparsers ``sub``."""
    assign = sub.add_parser(
        "assign", help="write student versions of the notebooks (solutions removed)",
        description="Write a student version of every course notebook to DIR: every solution "
        "removed (from {solution-start} to {solution-end}), answer cells left blank (`name = "
        "...`) except their comments and auto-checks, outputs cleared. The originals are not "
        "touched; nothing is written unless every notebook could be converted.",
    )
    assign.add_argument("--out", metavar="DIR", type=OutputDir(),
                        help="folder to write to (created if missing; not an existing file)")
    assign.add_argument("--nbgrader", metavar="DIR", type=OutputDir(), default=None,
                        help="also (or instead) write an nbgrader course directory to DIR: "
                        "nbgrader_config.py and source/<notebook stem>/<notebook>.ipynb")
    assign.add_argument("--notebooks", metavar="DIR", default=None,
                        help="the notebooks folder (default: ./notebooks or the repository's)")
    assign.add_argument("--force", action="store_true",
                        help="overwrite student notebooks already in DIR")
    assign.set_defaults(func=run)
    return assign


_FENCE_RX = re.compile(r"^\s*(?P<fence>`{3,}|:{3,})\{(?P<name>[A-Za-z0-9_-]+)\}(?P<arg>.*)$")
_ANSWER_PLACEHOLDER = "# Your answer here."


def _closing(line, fence):
    stripped = line.strip()
    return (
        len(stripped) >= len(fence)
        and set(stripped) == {fence[0]}
    )


def _directive_end(lines, i, fence):
    """Index just past the closing fence of the directive opened at ``lines[i]``."""
    for j in range(i + 1, len(lines)):
        if _closing(lines[j], fence):
            return j + 1
    return len(lines)


def _answer_source(source, label):
    """The student form of an answer cell: comments, ``name = ...`` and the checks."""
    lines = source.splitlines()
    try:
        tree = ast.parse(source)
    except SyntaxError:
        tree = None
    keep = []
    if tree is not None:
        covered = set()
        out = {}
        for stmt in tree.body:
            first, last = stmt.lineno - 1, stmt.end_lineno - 1
            covered.update(range(first, last + 1))
            if (
                isinstance(stmt, ast.Expr)
                and isinstance(stmt.value, ast.Call)
                and getattr(stmt.value.func, "attr", getattr(stmt.value.func, "id", ""))
                == "check"
            ):
                out[first] = lines[first:last + 1]          # an auto-check: kept
            elif isinstance(stmt, ast.Assign | ast.AnnAssign):
                targets = stmt.targets if isinstance(stmt, ast.Assign) else [stmt.target]
                names = ", ".join(ast.get_source_segment(source, t) or "_" for t in targets)
                indent = lines[first][: len(lines[first]) - len(lines[first].lstrip())]
                out[first] = [f"{indent}{names} = ..."]
        for k, line in enumerate(lines):
            if k in out:
                keep.extend(out[k])
            elif k not in covered and line.lstrip().startswith("#"):
                keep.append(line)
    else:
        keep = [line for line in lines if line.lstrip().startswith("#")]
    if not any(line.lstrip().startswith("#") for line in keep):
        hint = f" (exercise {label})" if label else ""
        keep.insert(0, _ANSWER_PLACEHOLDER[:-1] + hint + ".")
    return "\n".join(keep)


def student_notebook(nb):
    """The student version of a course notebook (a new object; ``nb`` is not changed).

    - Every solution is removed: everything from a ``{solution-start}`` directive to the
      end of its ``{solution-end}`` directive, across cells (text before the start and
      after the end, in the same cells, stays), every ``{solution}`` directive, and every
      cell tagged ``solution``.
    - Answer cells (tagged ``answer``) keep their comments and their auto-checks
      (``...check(...)`` calls); every assignment becomes ``name = ...``, anything else
      is dropped; a placeholder comment is added when no comment is left.
    - All outputs and execution counts are cleared.

    Parameters
    ----------
    nb : nbformat.NotebookNode
        A version-4 notebook.

    Returns
    -------
    (nbformat.NotebookNode, dict)
        The student notebook and counts ``{"solutions": ..., "answers": ...,
        "cells_removed": ...}``.

    Raises
    ------
    ValueError
        A ``{solution-start}`` without a matching ``{solution-end}`` (before the next
        ``{solution-start}`` or the end of the notebook).

    Examples
    --------
    >>> import nbformat
    >>> from nbformat.v4 import new_notebook, new_markdown_cell, new_code_cell
    >>> nb = new_notebook(cells=[
    ...     new_markdown_cell("```{exercise}\\n:label: ex1\\nWhat is 1 + 1?\\n```"),
    ...     new_code_cell("# Replace ... with the sum.\\ns = 2\\nrc.exercises.check(s, 2)",
    ...                   metadata={"tags": ["answer"]}),
    ...     new_markdown_cell("```{solution-start} ex1\\n:class: dropdown\\n```"),
    ...     new_code_cell("s = 1 + 1"),
    ...     new_markdown_cell("```{solution-end}\\n```\\nNext section."),
    ... ])
    >>> student, counts = student_notebook(nb)
    >>> print(student.cells[1].source)
    # Replace ... with the sum.
    s = ...
    rc.exercises.check(s, 2)
    >>> [c.source for c in student.cells[2:]]
    ['Next section.']
    >>> counts
    {'solutions': 1, 'answers': 1, 'cells_removed': 2}
    """
    out = copy.deepcopy(nb)
    cells = []
    counts = {"solutions": 0, "answers": 0, "cells_removed": 0}
    in_solution = None          # the label of the open gated solution
    last_label = ""
    for cell in out.cells:
        tags = set(cell.get("metadata", {}).get("tags", []))
        if cell.cell_type != "markdown":
            if in_solution is not None or "solution" in tags:
                counts["cells_removed"] += 1
                if in_solution is None:
                    counts["solutions"] += 1
                continue
            if cell.cell_type == "code":
                cell.outputs = []
                cell.execution_count = None
                if "answer" in tags:
                    cell.source = _answer_source(cell.source, last_label)
                    counts["answers"] += 1
            cells.append(cell)
            continue
        if "solution" in tags:
            counts["solutions"] += 1
            counts["cells_removed"] += 1
            continue
        lines = cell.source.splitlines()
        kept = []
        i = 0
        while i < len(lines):
            m = _FENCE_RX.match(lines[i])
            name = m.group("name") if m else None
            if in_solution is not None:
                if name == "solution-start":
                    raise ValueError(
                        f"solution-start {m.group('arg').strip()!r} inside solution "
                        f"{in_solution!r}: a solution-end is missing"
                    )
                if name == "solution-end":
                    i = _directive_end(lines, i, m.group("fence"))
                    in_solution = None
                    continue
                i += 1
                continue
            if name == "solution-start":
                in_solution = m.group("arg").strip() or "?"
                counts["solutions"] += 1
                i = _directive_end(lines, i, m.group("fence"))
                continue
            if name == "solution":
                counts["solutions"] += 1
                i = _directive_end(lines, i, m.group("fence"))
                continue
            if name == "exercise":
                label = m.group("arg").strip()
                end = _directive_end(lines, i, m.group("fence"))
                for line in lines[i + 1:end]:
                    if line.strip().startswith(":label:"):
                        label = line.split(":label:", 1)[1].strip()
                last_label = label
            kept.append(lines[i])
            i += 1
        text = "\n".join(kept).strip("\n")
        if text.strip():
            cell.source = text
            cells.append(cell)
        else:
            counts["cells_removed"] += 1
    if in_solution is not None:
        raise ValueError(
            f"solution-start {in_solution!r} has no matching solution-end: the student "
            "version would lose everything after it"
        )
    out.cells = cells
    out.metadata.setdefault("relcourse", {})["student_version"] = True
    return out, counts


def _first_line(err):
    text = str(err).strip().splitlines()
    return text[0] if text else type(err).__name__


def _read_student(path):
    """Read, validate and convert one notebook; any problem is a CLIError naming it."""
    import warnings

    import nbformat

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")      # e.g. nbformat's MissingIDFieldWarning
            nb = nbformat.read(path, as_version=4)
            nbformat.validate(nb)
    except OSError as err:
        raise CLIError(f"cannot read {path}: {err.strerror or err}", code=1) from None
    except Exception as err:  # nbformat raises ValueError, KeyError, TypeError, jsonschema...
        raise CLIError(f"{path.name}: not a valid notebook ({type(err).__name__}: "
                       f"{_first_line(err)}); nothing was written", code=1) from None
    try:
        return student_notebook(nb)
    except ValueError as err:
        raise CLIError(f"{path.name}: {err}; nothing was written", code=1) from None


def run(args):
    """Run ``relcourse assign`` (see ``relcourse assign --help``)."""
    import nbformat

    notebooks = find_dir("notebooks", args.notebooks)
    nbs = course_notebooks(notebooks)
    if not nbs:
        raise CLIError(f"no course notebooks (NN_*.ipynb) in {notebooks}", code=1)
    if args.nbgrader is not None or args.out is None:
        from . import _nbgrader
        if args.nbgrader is None:
            raise CLIError("give --out DIR (student notebooks) or --nbgrader DIR", code=2)
        _nbgrader.run(args, notebooks, nbs)
        if args.out is None:
            return 0
    target = args.out.resolve()
    if target == notebooks:
        raise CLIError("--out must not be the notebooks folder itself (originals stay)", code=2)
    clash = [p.name for p in nbs if (target / p.name).exists()]
    if clash and not args.force:
        raise CLIError(
            f"{target} already holds {len(clash)} of the notebooks ({clash[0]}, ...): "
            "pass --force to overwrite them",
            code=2,
        )
    converted = [(path, *_read_student(path)) for path in nbs]    # before writing anything
    created = [p for p in (target, *target.parents) if not p.exists()]
    try:
        target.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise CLIError(f"cannot create {target}: {err.strerror or err}", code=1) from None
    try:
        with atomic_outputs([target / path.name for path in nbs]) as temps:
            for tmp, (_, student, _) in zip(temps, converted, strict=True):
                nbformat.write(student, tmp)
    except BaseException:
        for folder in created:                    # the folders made here, deepest first
            try:
                folder.rmdir()                    # only if (still) empty
            except OSError:
                break
        raise
    total = {"solutions": 0, "answers": 0}
    for path, _, counts in converted:
        total["solutions"] += counts["solutions"]
        total["answers"] += counts["answers"]
        print(f"relcourse assign: {path.name}: {counts['solutions']} solutions removed, "
              f"{counts['answers']} answer cells blanked")
    print(f"relcourse assign: wrote {len(nbs)} student notebooks to {target} "
          f"({total['solutions']} solutions removed, {total['answers']} answer cells); "
          f"the originals in {notebooks} are unchanged")
    return 0
