"""Normalise the course notebooks to the exercise format (idempotent).

One source renders as exercises in two places: JupyterLab with the ``jupyterlab-myst``
extension, and the Jupyter Book (sphinx-exercise). The format, cell by cell::

    markdown  ```{exercise} Title                 the statement: a box with a title and
              :label: nbNN-exK                    typeset maths (the directive alone in
              ...                                 its cell)
              ```
    code      tags: [answer]                      the student's cell (visible)
    markdown  ```{solution-start} nbNN-exK        alone in its cell, no options needed:
              ```                                 the book folds every solution itself
    code      # Worked solution                   the solution cells, code or markdown:
    markdown  % Worked solution (continued)       metadata.jupyter.source_hidden = true
    ...                                           (+ outputs_hidden for code), so JupyterLab
                                                  shows each as one collapsed bar that
                                                  shows only this first line
    markdown  ```{solution-end}                   alone in its cell
              ```

What this tool does to a notebook:

- splits markdown cells so that every exercise and solution directive (``exercise``,
  ``exercise-start``/``-end``, ``solution``, ``solution-start``/``-end``) stands alone in
  its cell; the text around it goes to cells of its own (the first piece keeps the cell id,
  the others get ``<id>-<k>``);
- drops ``dropdown`` from the ``:class:`` of ``solution-start`` (in JupyterLab it would draw
  a chevron that opens nothing; the book's extension makes every solution a dropdown);
- folds every cell between ``solution-start`` and ``solution-end`` (the metadata above) and
  makes its first line the label ``# Worked solution`` (a comment in code; ``%`` is a MyST
  comment in markdown, shown by neither renderer), ``(continued)`` after the first cell, so
  that the collapsed bar does not give the solution away; unfolds every other cell;
- moves nbval's comment markers (``# NBVAL_CHECK_OUTPUT``, ``# NBVAL_IGNORE_OUTPUT``,
  ``# NBVAL_SKIP``, ``# NBVAL_RAISES_EXCEPTION``) into the cell tags nbval reads instead
  (``nbval-check-output``, ``nbval-ignore-output``, ``nbval-skip``,
  ``nbval-raises-exception``), so students do not read them.

A malformed exercise structure (a solution-start inside a solution, a solution-end
without a start, an unclosed solution, an unclosed directive fence), an unknown or misspelt
exercise directive (``{solution-strat}``) or bad exercise metadata (``metadata.relcourse``
of an exercise cell: an unknown key or kind, points that are not a positive integer) is an
error naming the notebook and the cell; nothing is written then. The directive names and
the metadata are checked by the course model, ``relcourse/cli/_course.py`` (the module that
``relcourse assign`` and ``relcourse grade`` use), loaded from this repository by its path.
``--strict`` also runs the model's full validation on the result (every exercise has a
label, an answer cell and, unless its kind is ``open``, a check; labels are unique;
every solution matches an exercise).

Usage::

    python tools/format_notebooks.py                      # every notebooks/*.ipynb, in place
    python tools/format_notebooks.py --check              # exit 1 if any would change
    python tools/format_notebooks.py --check --strict     # and validate the exercises
    python tools/format_notebooks.py notebooks/04_*.ipynb

Only the standard library and nbformat are needed (the course model is stdlib + nbformat).
"""

__all__ = [
    "FORMAT_VERSION",
    "NBVAL_TAGS",
    "FormatError",
    "format_notebook",
    "main",
    "solution_label",
    "split_directives",
]

import argparse
import copy
import importlib.util
import re
import sys
from pathlib import Path

import nbformat

FORMAT_VERSION = 1
ROOT = Path(__file__).resolve().parents[1]

# nbval's comment markers and the cell tags that mean the same (nbval 0.11, plugin.py).
NBVAL_TAGS = {
    "NBVAL_CHECK_OUTPUT": "nbval-check-output",
    "NBVAL_IGNORE_OUTPUT": "nbval-ignore-output",
    "PYTEST_VALIDATE_IGNORE_OUTPUT": "nbval-ignore-output",
    "NBVAL_SKIP": "nbval-skip",
    "NBVAL_RAISES_EXCEPTION": "nbval-raises-exception",
}
_CHECK_TAGS = ("nbval-check-output", "nbval-ignore-output")  # nbval: the same option

EXERCISE_DIRECTIVES = ("exercise", "exercise-start", "exercise-end",
                       "solution", "solution-start", "solution-end")
_OPEN = re.compile(r"^(?P<indent>\s{0,3})(?P<fence>`{3,}|:{3,})\{(?P<name>[A-Za-z0-9_-]+)\}"
                   r"(?P<arg>.*)$")
_LABEL = re.compile(r"^(#|%) Worked solution( \(continued\))?\s*$")


class FormatError(ValueError):
    """The exercise structure of a notebook is malformed (names the cell)."""


def _course_model():
    """relcourse/cli/_course.py of this repository, loaded by path (no install needed)."""
    name = "relcourse_course_model"
    if name not in sys.modules:
        spec = importlib.util.spec_from_file_location(
            name, ROOT / "relcourse" / "cli" / "_course.py")
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module            # dataclasses look their module up here
        spec.loader.exec_module(module)
    return sys.modules[name]


def solution_label(cell_type, first):
    """The first line of a folded solution cell: what the collapsed bar shows.

    >>> solution_label("code", True)
    '# Worked solution'
    >>> solution_label("markdown", False)
    '% Worked solution (continued)'
    """
    mark = "#" if cell_type == "code" else "%"
    return f"{mark} Worked solution" + ("" if first else " (continued)")


def _is_close(line, fence):
    s = line.strip()
    return len(s) >= len(fence) and set(s) == {fence[0]}


def split_directives(text, where="markdown"):
    """Split markdown ``text`` into pieces: each exercise/solution directive block alone.

    Returns a list of ``(kind, piece)``: kind is the directive's name or ``None`` for plain
    text; empty text between blocks is dropped. Fences follow CommonMark: a block opened by
    N backticks (or colons) closes at a line of at least N of the same character.

    >>> t = "Intro.\\n\\n```{solution-end}\\n```\\n```{exercise} T\\n:label: a\\nDo.\\n```\\nAfter."
    >>> [k for k, _ in split_directives(t)]
    [None, 'solution-end', 'exercise', None]
    """
    lines = text.split("\n")
    pieces, buf, i = [], [], 0

    def flush():
        piece = "\n".join(buf).strip("\n")
        if piece.strip():
            pieces.append((None, piece))
        buf.clear()

    while i < len(lines):
        line = lines[i]
        m = _OPEN.match(line)
        if m and m.group("name") in EXERCISE_DIRECTIVES:
            fence = m.group("fence")
            j = i + 1
            while j < len(lines) and not _is_close(lines[j], fence):
                j += 1
            if j == len(lines):
                raise FormatError(f"{where}: the {{{m.group('name')}}} directive opened by "
                                  f"{fence!r} is never closed")
            flush()
            pieces.append((m.group("name"), "\n".join(lines[i:j + 1])))
            i = j + 1
            continue
        m_other = re.match(r"^\s{0,3}(`{3,}|~{3,}|:{3,})", line)
        if m_other:            # any other fenced block is copied whole (it may hold examples)
            fence = m_other.group(1)
            j = i + 1
            while j < len(lines) and not _is_close(lines[j], fence):
                j += 1
            buf.extend(lines[i:j + 1])
            i = j + 1
            continue
        buf.append(line)
        i += 1
    flush()
    return pieces


def _drop_dropdown(block):
    """A solution-start block without ``dropdown`` in its ``:class:`` option."""
    out = []
    for line in block.split("\n"):
        m = re.match(r"^(\s*):class:\s*(.*)$", line)
        if m:
            classes = [c for c in m.group(2).split() if c != "dropdown"]
            if not classes:
                continue
            line = f"{m.group(1)}:class: {' '.join(classes)}"
        out.append(line)
    return "\n".join(out)


def _new_id(base, k, taken):
    cand = f"{base}-{k}"[:64]
    n = k
    while cand in taken:
        n += 100
        cand = f"{base}-{n}"[:64]
    taken.add(cand)
    return cand


def _split_cells(nb, name):
    taken = {c.get("id") for c in nb.cells if c.get("id")}
    cells = []
    for idx, cell in enumerate(nb.cells):
        if cell.cell_type != "markdown":
            cells.append(cell)
            continue
        pieces = split_directives(cell.source, where=f"{name}, cell {idx}")
        if len(pieces) <= 1:
            kind = pieces[0][0] if pieces else None
            if kind is not None:               # a directive alone: no blank lines around it
                piece = pieces[0][1]
                cell.source = _drop_dropdown(piece) if kind == "solution-start" else piece
            cells.append(cell)
            continue
        for k, (kind, piece) in enumerate(pieces):
            new = copy.deepcopy(cell) if k == 0 else nbformat.v4.new_markdown_cell(
                metadata=copy.deepcopy(cell.metadata))
            if k > 0:
                if "id" in cell:
                    new["id"] = _new_id(cell["id"], k, taken)
                else:
                    new.pop("id", None)
                new.pop("attachments", None)
            new.source = _drop_dropdown(piece) if kind == "solution-start" else piece
            cells.append(new)
    nb.cells = cells


def _directive(cell):
    """The exercise/solution directive a (split) markdown cell holds, or None."""
    if cell.cell_type != "markdown":
        return None
    m = _OPEN.match(cell.source.split("\n", 1)[0])
    return m.group("name") if m and m.group("name") in EXERCISE_DIRECTIVES else None


def _check_model(cell, where):
    """Misspelt directives and exercise metadata, through the course model."""
    model = _course_model()
    if cell.cell_type != "markdown":
        return
    try:
        found = model.directives(cell.source)
    except model.CourseError:
        return                     # an unclosed fence: split_directives names it
    for name, _arg, _options, _body in found:
        problem = model.directive_problem(name)
        if problem:
            raise FormatError(f"{where}: {problem}")
        if name == "exercise":
            try:
                model.exercise_metadata(cell, where)
            except model.CourseError as err:
                raise FormatError(str(err)) from None


def _set_fold(cell, folded):
    meta = cell.metadata
    jup = dict(meta.get("jupyter", {}))
    if folded:
        jup["source_hidden"] = True
        if cell.cell_type == "code":
            jup["outputs_hidden"] = True
        else:
            jup.pop("outputs_hidden", None)
    else:
        jup.pop("source_hidden", None)
        jup.pop("outputs_hidden", None)
    if jup:
        meta["jupyter"] = jup
    else:
        meta.pop("jupyter", None)


def _set_label(cell, first):
    lines = cell.source.split("\n")
    if lines and _LABEL.match(lines[0]):
        lines = lines[1:]
    cell.source = "\n".join([solution_label(cell.cell_type, first), *lines]).rstrip("\n")


def _strip_label(cell):
    lines = cell.source.split("\n")
    if lines and _LABEL.match(lines[0]) and cell.cell_type in ("code", "markdown"):
        cell.source = "\n".join(lines[1:])


def _nbval_tags(cell, where):
    """Move nbval comment markers of a code cell into its tags (nbval's own comment rule)."""
    kept, found = [], []
    for line in cell.source.split("\n"):
        s = line.strip()
        if s.startswith("#") and s.lstrip("#").strip() in NBVAL_TAGS:
            found.append(NBVAL_TAGS[s.lstrip("#").strip()])
            continue
        kept.append(line)
    if found:
        while kept and not kept[0].strip():
            kept.pop(0)
        cell.source = "\n".join(kept)
    tags = list(cell.metadata.get("tags", []))
    for tag in found:
        if tag not in tags:
            tags.append(tag)
    if sum(t in tags for t in _CHECK_TAGS) > 1:
        raise FormatError(f"{where}: tagged both nbval-check-output and nbval-ignore-output")
    if tags:
        cell.metadata["tags"] = tags


def format_notebook(nb, name="notebook"):
    """Bring ``nb`` (an nbformat v4 NotebookNode) to the exercise format, in place.

    Returns ``nb``. Raises `FormatError` for a malformed exercise structure.

    >>> from nbformat.v4 import new_notebook, new_markdown_cell, new_code_cell
    >>> nb = new_notebook(cells=[
    ...     new_markdown_cell("Intro.\\n```{exercise} T\\n:label: x-ex1\\nDo it.\\n```"),
    ...     new_code_cell("x = ...", metadata={"tags": ["answer"]}),
    ...     new_markdown_cell("```{solution-start} x-ex1\\n:class: dropdown\\n```"),
    ...     new_code_cell("# NBVAL_CHECK_OUTPUT\\nx = 2\\nprint(x)"),
    ...     new_markdown_cell("```{solution-end}\\n```")])
    >>> nb = format_notebook(nb)
    >>> for c in nb.cells:
    ...     print(c.cell_type, c.source.split(chr(10))[0])
    markdown Intro.
    markdown ```{exercise} T
    code x = ...
    markdown ```{solution-start} x-ex1
    code # Worked solution
    markdown ```{solution-end}
    >>> nb.cells[4].metadata
    {'tags': ['nbval-check-output'], 'jupyter': {'source_hidden': True, 'outputs_hidden': True}}
    """
    for idx, cell in enumerate(nb.cells):
        _check_model(cell, f"{name}, cell {idx}")
    _split_cells(nb, name)
    open_label, open_at, first = None, None, True
    for i, cell in enumerate(nb.cells):
        where = f"{name}, cell {i}"
        if cell.cell_type == "code":
            _nbval_tags(cell, where)
        kind = _directive(cell)
        if kind == "solution-start":
            if open_label is not None:
                raise FormatError(f"{where}: solution-start inside the solution of "
                                  f"{open_label!r} (opened at cell {open_at}): a "
                                  "solution-end is missing")
            arg = _OPEN.match(cell.source.split("\n", 1)[0]).group("arg").strip()
            if not arg:
                raise FormatError(f"{where}: solution-start needs the exercise's label")
            open_label, open_at, first = arg, i, True
            _set_fold(cell, False)
            continue
        if kind == "solution-end":
            if open_label is None:
                raise FormatError(f"{where}: solution-end without a solution-start")
            open_label = None
            _set_fold(cell, False)
            continue
        if open_label is not None:
            if kind is not None:
                raise FormatError(f"{where}: a {{{kind}}} directive inside the solution of "
                                  f"{open_label!r}")
            if cell.cell_type in ("code", "markdown"):
                _set_label(cell, first)
                _set_fold(cell, True)
                first = False
            continue
        if cell.cell_type in ("code", "markdown"):
            _strip_label(cell)
        _set_fold(cell, False)
    if open_label is not None:
        raise FormatError(f"{name}, cell {open_at}: solution-start {open_label!r} has no "
                          "solution-end")
    return nb


def _course_notebooks():
    return sorted((ROOT / "notebooks").glob("*.ipynb"))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("notebooks", nargs="*", type=Path,
                        help="notebooks to format (default: notebooks/*.ipynb)")
    parser.add_argument("--check", action="store_true",
                        help="do not write; exit 1 if a notebook is not in the format")
    parser.add_argument("--strict", action="store_true",
                        help="also validate every exercise with the course model (label, "
                        "answer cell, check, unique labels); exit 2 on a problem")
    args = parser.parse_args(argv)
    paths = args.notebooks or _course_notebooks()
    results = []
    for path in paths:
        before = path.read_text(encoding="utf-8")
        nb = nbformat.reads(before, as_version=4)
        try:
            format_notebook(nb, name=path.name)
            if args.strict:
                model = _course_model()
                try:
                    model.parse_notebook(nb, path.name)
                except model.CourseError as err:
                    raise FormatError(str(err)) from None
        except FormatError as err:
            print(f"format_notebooks: {err}", file=sys.stderr)
            return 2
        nbformat.validate(nb)
        results.append((path, before, nbformat.writes(nb) + "\n"))
    dirty = [(p, after) for p, before, after in results if after != before]
    if args.check:
        for path, _ in dirty:
            print(f"{path}: not in the exercise format (run tools/format_notebooks.py)")
        return 1 if dirty else 0
    for path, after in dirty:
        path.write_text(after, encoding="utf-8")
        print(f"formatted {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
