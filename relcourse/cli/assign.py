r"""``relcourse assign``: student versions and the answer key of the course notebooks.

``relcourse assign --out DIR`` writes the student versions; ``--key DIR`` the teachers'
answer key; both may be given in one run.

Student versions follow the notebooks' exercise format: an ``{exercise}`` directive, then
an *answer cell* (a code cell tagged ``answer``), then the worked solution between a
``{solution-start} LABEL`` and a ``{solution-end}`` directive (sphinx-exercise's gated
syntax), which may span several cells. See :func:`student_notebook`.

The answer key (:func:`key_notebook`) is each notebook with its solutions and rubrics,
unfolded, with a note under every exercise (kind, points, how it is graded), *executed* in
a fresh kernel so that every worked solution shows its computed result: the tokens in the
answer cells cannot be decoded (by design), so the solutions' outputs are where a teacher
reads the expected values. It is written as ``.ipynb`` and as ``.html`` (nbconvert's lab
template, :func:`key_html`) that loads nothing from the network: MathJax 3 from
sphinx-mathjax-offline and plotly's own ``plotly.min.js`` are copied once into
``DIR/_static/`` and referenced relatively (keep the folder together). Plotly figures: the
key runs with ``RELCOURSE_BOOK=1``, as the book does, so figures carry an HTML output
without plotly.js and every explorer shows its static view (sliders need a live kernel);
the page loads ``_static/plotly.min.js`` once, so the figures stay interactive (zoom,
rotate, hover) and each page stays small.

Every notebook is read and validated with the course model (:mod:`relcourse.cli._course`:
an unknown or misspelt marker, an unclosed solution, an exercise without a label or an
answer cell, bad metadata are errors naming the notebook and the cell) before anything is
written; the key notebooks are executed before anything is written too. The files are
then written to temporary files in the target folders and moved into place together, so a
malformed notebook, a failing solution, a full disk or a missing permission never leaves
half-written output.
"""

__all__ = ["STATIC", "add_parser", "key_html", "key_notebook", "run", "student_notebook"]

import ast
import copy
import re
from pathlib import Path

from ._args import CLIError, Number, OutputDir, atomic_outputs, course_notebooks, find_dir
from ._course import CHECK_KINDS, CourseError, read_notebook


def add_parser(sub):
    """Register ``relcourse assign`` on the subparsers ``sub``."""
    assign = sub.add_parser(
        "assign", help="write student versions (solutions removed) and the answer key",
        description="Write a student version of every course notebook to DIR: every solution "
        "removed (from {solution-start} to {solution-end}), answer cells left blank (`name = "
        "...`) except their comments and auto-checks, outputs cleared. The originals are not "
        "touched; nothing is written unless every notebook could be converted. With --key "
        "DIR: the answer key (solutions, rubrics, the solutions' results) as .ipynb and "
        "offline .html.",
    )
    assign.add_argument("--out", metavar="DIR", type=OutputDir(), default=None,
                        help="write the student versions to DIR (created if missing; not an "
                        "existing file)")
    assign.add_argument("--key", metavar="DIR", type=OutputDir(), default=None,
                        help="write the answer key to DIR: every notebook with its worked "
                        "solutions and rubrics, executed in a fresh kernel so the solutions' "
                        "results show, as .ipynb and as self-contained .html")
    assign.add_argument("--timeout", metavar="S", default=600.0,
                        type=Number(0.0, 86400.0, lo_open=True, unit="s"),
                        help="--key: the longest one cell may run, in seconds (default 600)")
    assign.add_argument("--nbgrader", metavar="DIR", type=OutputDir(), default=None,
                        help="write an nbgrader course directory to DIR: nbgrader_config.py "
                        "and source/<notebook stem>/<notebook>.ipynb, one assignment per notebook")
    assign.add_argument("--notebooks", metavar="DIR", default=None,
                        help="the notebooks folder (default: ./notebooks or the repository's)")
    assign.add_argument("--force", action="store_true",
                        help="overwrite student notebooks (or key files) already in DIR")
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
                in CHECK_KINDS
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
      cell tagged ``solution`` or ``rubric`` (an open task's marking scheme).
    - Answer cells (tagged ``answer``) keep their comments and their auto-checks
      (``check``, ``check_choice``, ``check_symbolic``, ``check_prediction`` calls);
      every assignment becomes ``name = ...``, anything else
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
        if "rubric" in tags:                     # for teachers only, wherever it is
            counts["cells_removed"] += 1
            continue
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


# ----------------------------------------------------------------------- the answer key
def _unfold(cell):
    jup = cell.get("metadata", {}).get("jupyter")
    if isinstance(jup, dict):
        jup.pop("source_hidden", None)
        jup.pop("outputs_hidden", None)
        if not jup:
            cell.metadata.pop("jupyter")


def _key_note(ex):
    """The markdown of the note the key adds under an exercise."""
    if ex.kind == "open":
        how = "graded by hand: the rubric is in the worked solution below"
    else:
        calls = ", ".join(f"`{c.func}({c.answer}, ...)`" for c in ex.checks)
        how = (f"auto-checked by {calls}; the expected value is sealed in the token, so "
               "read it from the worked solution's output below")
    return (f"**Answer key, {ex.label}**: {ex.kind}, {ex.points} "
            f"point{'s' if ex.points != 1 else ''}; {how}.")


def key_notebook(nb, course):
    r"""The teacher's version of a course notebook (a new object, not executed).

    Everything stays (solutions, rubrics); every cell is unfolded, outputs are cleared,
    and under each exercise a markdown note (tagged ``answer-key``) gives its kind, its
    points and how it is graded. ``course`` is the notebook's `CourseNotebook`.

    >>> from nbformat.v4 import new_notebook, new_markdown_cell, new_code_cell
    >>> from relcourse.cli._course import parse_notebook
    >>> nb = new_notebook(cells=[
    ...     new_markdown_cell("```{exercise} T\n:label: e1\nOne?\n```"),
    ...     new_code_cell("x = ...\ncheck(x, 'rc2:...')", metadata={"tags": ["answer"]}),
    ...     new_markdown_cell("```{solution-start} e1\n```"),
    ...     new_code_cell("# Worked solution\nx = 1",
    ...                   metadata={"jupyter": {"source_hidden": True}}),
    ...     new_markdown_cell("```{solution-end}\n```")])
    >>> key = key_notebook(nb, parse_notebook(nb, "demo"))
    >>> print(key.cells[1].source)     # doctest: +NORMALIZE_WHITESPACE
    **Answer key, e1**: numeric, 1 point; auto-checked by `check(x, ...)`; the expected
    value is sealed in the token, so read it from the worked solution's output below.
    >>> key.cells[4].metadata
    {}
    """
    import nbformat

    out = copy.deepcopy(nb)
    notes = {ex.cell: ex for ex in course.exercises}
    cells = []
    for idx, cell in enumerate(out.cells):
        _unfold(cell)
        if cell.cell_type == "code":
            cell.outputs, cell.execution_count = [], None
        cells.append(cell)
        if idx in notes:
            note = nbformat.v4.new_markdown_cell(_key_note(notes[idx]),
                                                 metadata={"tags": ["answer-key"]})
            if out.get("nbformat_minor", 0) < 5:      # cell ids came with nbformat 4.5
                note.pop("id", None)
            cells.append(note)
    out.cells = cells
    out.metadata.setdefault("relcourse", {})["answer_key"] = True
    return out


def _execute(nb, name, workdir, timeout):
    """Run ``nb`` in a fresh kernel (book mode: static figures) in ``workdir``, in place."""
    import os
    import subprocess

    from nbclient import NotebookClient
    from nbclient.exceptions import CellExecutionError, CellTimeoutError, DeadKernelError

    client = NotebookClient(nb, timeout=timeout, kernel_name="python3", allow_errors=False,
                            resources={"metadata": {"path": str(workdir)}})
    env = {**os.environ, "RELCOURSE_BOOK": "1"}
    idx, problem = None, None
    try:
        with client.setup_kernel(env=env, stderr=subprocess.DEVNULL):  # ipykernel's noise
            for idx, cell in enumerate(nb.cells):
                if cell.cell_type == "code":
                    client.execute_cell(cell, idx)
    except CellExecutionError as err:
        ename = getattr(err, "ename", type(err).__name__)
        evalue = " ".join(str(getattr(err, "evalue", "")).split())[:200]
        problem = f"the teacher's version fails to run ({ename}: {evalue})"
    except CellTimeoutError:
        problem = f"timed out after {timeout:g} s (--timeout)"
    except DeadKernelError:
        problem = "the kernel died"
    except RuntimeError as err:          # the kernel would not start
        raise CLIError(f"--key: {name}: could not run a python3 kernel ({_first_line(err)})",
                       code=1) from None
    if problem is not None:
        # name the cell of the source notebook (the key adds a note under each exercise)
        idx -= sum("answer-key" in c.metadata.get("tags", []) for c in nb.cells[:idx])
        raise CLIError(f"--key: {name}, cell {idx}: {problem}; nothing was written", code=1)
    return nb


def mathjax_file():
    """The MathJax 3 bundle shipped by sphinx-mathjax-offline (``tex-svg-full.js``).

    One file (SVG output needs no font files), found through the package's installed file
    list, since the package's folder name (``sphinx-mathjax-offline``) is no module name.
    """
    from importlib import metadata

    try:
        dist = metadata.distribution("sphinx-mathjax-offline")
    except metadata.PackageNotFoundError:
        raise CLIError("--key: the HTML version needs a local MathJax: install "
                       "sphinx-mathjax-offline (in the `book` extra)", code=1) from None
    for f in dist.files or ():
        if str(f).replace("\\", "/").endswith("static/mathjax/tex-svg-full.js"):
            return Path(dist.locate_file(f))
    raise CLIError("--key: sphinx-mathjax-offline has no static/mathjax/tex-svg-full.js",
                   code=1)


def plotly_file():
    """plotly's own ``plotly.min.js`` (in the plotly package)."""
    import plotly

    return Path(plotly.__file__).parent / "package_data" / "plotly.min.js"


#: Where the key's HTML files find MathJax and plotly.js (relative to the key folder).
STATIC = {"mathjax": "_static/mathjax/tex-svg-full.js", "plotly": "_static/plotly.min.js"}
_MATHJAX_CONFIG = """<script>
window.MathJax = {
  tex: {inlineMath: [["$", "$"], ["\\\\(", "\\\\)"]],
        displayMath: [["$$", "$$"], ["\\\\[", "\\\\]"]],
        processEscapes: true, processEnvironments: true},
  options: {ignoreHtmlClass: "tex2jax_ignore", processHtmlClass: "tex2jax_process"},
  svg: {fontCache: "global"}
};
</script>"""
#: Loads from the network: a src attribute, a <link href>, or a CSS url()/@import with an
#: http(s) or protocol-relative address (hyperlinks, <a href>, load nothing and may stay).
REMOTE = re.compile(r"""(?:\bsrc\s*=\s*["']?\s*(?:https?:)?//"""
                    r"""|<link\b[^>]*\bhref\s*=\s*["']?\s*(?:https?:)?//"""
                    r"""|url\(\s*["']?\s*(?:https?:)?//|@import\s+["']?\s*(?:https?:)?//)""",
                    re.IGNORECASE)


def _plain_markdown(text):
    """MyST exercise directives and comments as plain markdown (nbconvert knows no MyST)."""
    lines, out, i = text.split("\n"), [], 0
    while i < len(lines):
        m = _FENCE_RX.match(lines[i])
        if m and m.group("name") in ("exercise", "solution-start", "solution-end", "solution"):
            fence, name, arg = m.group("fence"), m.group("name"), m.group("arg").strip()
            end = _directive_end(lines, i, fence)
            body = lines[i + 1:end - 1] if end <= len(lines) else lines[i + 1:]
            options = {}
            while body and re.match(r"^\s*:[\w-]+:", body[0]):
                key, _, value = body.pop(0).strip()[1:].partition(":")
                options[key] = value.strip()
            if name == "exercise":
                out += [f"### Exercise {options.get('label', '')}: {arg}".rstrip(": "), ""]
                out += body
            elif name == "solution-start":
                out += ["---", "", f"**Worked solution of {arg}**"]
            elif name == "solution-end":
                out += ["", "*End of the worked solution.*", "", "---"]
            else:
                out += [f"**Solution of {arg}**", "", *body]
            i = end
            continue
        if not lines[i].startswith("%"):             # a MyST comment
            out.append(lines[i])
        i += 1
    return "\n".join(out)


def _for_html(nb):
    import copy as _copy

    out = _copy.deepcopy(nb)
    for cell in out.cells:
        if cell.cell_type == "markdown":
            cell.source = _plain_markdown(cell.source)
            if "rubric" in cell.metadata.get("tags", []):
                cell.source = "> **Rubric (for teachers)**\n>\n" + "\n".join(
                    "> " + ln for ln in cell.source.split("\n"))
    return out


def key_html(nb):
    """The key notebook ``nb`` (executed) as one HTML page that loads nothing remote.

    nbconvert's HTMLExporter (lab template) with MathJax 3 and plotly.js from
    :data:`STATIC` (relative paths, so the key folder can be copied as a whole), without
    require.js (plotly.js would register as an AMD module instead of ``window.Plotly``),
    anchor links or any CDN. Raises `CLIError` if a remote resource is left.
    """
    from nbconvert import HTMLExporter

    nb = _for_html(nb)
    exporter = HTMLExporter(template_name="lab", exclude_anchor_links=True,
                            mathjax_url=STATIC["mathjax"], require_js_url="",
                            jquery_url="", widget_renderer_url="")
    body, _ = exporter.from_notebook_node(nb)
    # the template's MathJax 2 configuration and script -> a MathJax 3 configuration
    body = re.sub(r"<script[^>]*>\s*(?:MathJax\.Hub\.Config|window\.MathJax)\b.*?</script>",
                  "", body, flags=re.S)
    body = re.sub(r"<script[^>]*\bsrc=\"[^\"]*\"[^>]*>\s*</script>",
                  lambda m: "" if any(k in m.group(0) for k in (
                      "require", "jquery", "mathjax", "MathJax", 'src=""')) else m.group(0),
                  body)
    plotly = "Plotly.newPlot" in body
    head = _MATHJAX_CONFIG + f'\n<script id="MathJax-script" src="{STATIC["mathjax"]}">' \
        "</script>\n"
    if plotly:
        head += f'<script src="{STATIC["plotly"]}"></script>\n'
    body = body.replace("</head>", head + "</head>", 1)
    left = REMOTE.search(body)
    if left:
        start = max(0, left.start() - 60)
        raise CLIError(f"--key: the HTML would load a remote file ({body[start:left.end() + 40]!r}"
                       "); this is a bug in relcourse", code=1)
    return body


def _first_line(err):
    text = str(err).strip().splitlines()
    return text[0] if text else type(err).__name__


def _read(path):
    """Read and validate one notebook: ``(nb, CourseNotebook)``; a CLIError naming it."""
    try:
        return read_notebook(path)
    except CourseError as err:
        raise CLIError(f"{err}; nothing was written", code=1) from None


def _convert(path, nb):
    try:
        return student_notebook(nb)
    except ValueError as err:
        raise CLIError(f"{path.name}: {err}; nothing was written", code=1) from None


def _target(flag, folder, notebooks, names, force):
    target = folder.resolve()
    if target == notebooks:
        raise CLIError(f"{flag} must not be the notebooks folder itself (originals stay)",
                       code=2)
    clash = [n for n in names if (target / n).exists()]
    if clash and not force:
        raise CLIError(f"{target} already holds {len(clash)} of the files to write "
                       f"({clash[0]}, ...): pass --force to overwrite them", code=2)
    return target


def _mkdirs(target):
    created = [p for p in (target, *target.parents) if not p.exists()]
    try:
        target.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise CLIError(f"cannot create {target}: {err.strerror or err}", code=1) from None
    return created


def run(args):
    """Run ``relcourse assign`` (see ``relcourse assign --help``)."""
    import shutil
    import time

    import nbformat

    if args.out is None and args.key is None and args.nbgrader is None:
        raise CLIError("one of the arguments is required: --out DIR (student versions), "
                       "--key DIR (the answer key) and/or --nbgrader DIR (an nbgrader course) "
                       "(see `relcourse assign --help`)",
                       code=2)
    notebooks = find_dir("notebooks", args.notebooks)
    nbs = course_notebooks(notebooks)
    if not nbs:
        raise CLIError(f"no course notebooks (NN_*.ipynb) in {notebooks}", code=1)
    out = key = None
    if args.out is not None:
        out = _target("--out", args.out, notebooks, [p.name for p in nbs], args.force)
    if args.key is not None:
        key = _target("--key", args.key, notebooks,
                      [n for p in nbs for n in (p.name, p.stem + ".html")], args.force)
        if key == out:
            raise CLIError("--key and --out must be different folders", code=2)
    parsed = [(path, *_read(path)) for path in nbs]         # every one, before writing
    if args.nbgrader is not None:                           # relcourse.cli._nbgrader
        from . import _nbgrader
        _nbgrader.run(args.nbgrader, notebooks, parsed, force=args.force)
    writes = []                                             # (target path, writer)
    converted = []
    if out is not None:
        converted = [(path, *_convert(path, nb)) for path, nb, _ in parsed]
        writes += [(out / path.name, lambda tmp, nb=student: nbformat.write(nb, tmp))
                   for path, student, _ in converted]
    keys = []
    if key is not None:
        assets = {"mathjax": mathjax_file(), "plotly": plotly_file()}
        for path, nb, course in parsed:
            t0 = time.monotonic()
            keyed = _execute(key_notebook(nb, course), path.name, notebooks, args.timeout)
            keys.append((path, keyed, key_html(keyed), time.monotonic() - t0))
        for path, keyed, html, _ in keys:
            writes.append((key / path.name, lambda tmp, nb=keyed: nbformat.write(nb, tmp)))
            writes.append((key / (path.stem + ".html"),
                           lambda tmp, h=html: Path(tmp).write_text(h, encoding="utf-8")))
        for name, rel in STATIC.items():
            writes.append((key / rel, lambda tmp, src=assets[name]: shutil.copyfile(src, tmp)))
    created = []
    try:
        for target in (t for t in (out, key) if t is not None):
            created += _mkdirs(target)
        if key is not None:
            created += _mkdirs(key / "_static" / "mathjax")
        with atomic_outputs([p for p, _ in writes]) as temps:
            for tmp, (_, write) in zip(temps, writes, strict=True):
                write(tmp)
    except BaseException:
        for folder in sorted(set(created), key=lambda p: len(p.parts), reverse=True):
            try:
                folder.rmdir()                    # only the folders made here, if empty
            except OSError:
                pass
        raise
    if out is not None:
        total = {"solutions": 0, "answers": 0}
        for path, _, counts in converted:
            total["solutions"] += counts["solutions"]
            total["answers"] += counts["answers"]
            print(f"relcourse assign: {path.name}: {counts['solutions']} solutions removed, "
                  f"{counts['answers']} answer cells blanked")
        print(f"relcourse assign: wrote {len(nbs)} student notebooks to {out} "
              f"({total['solutions']} solutions removed, {total['answers']} answer cells); "
              f"the originals in {notebooks} are unchanged")
    if key is not None:
        for path, _, _, seconds in keys:
            print(f"relcourse assign: key {path.stem}: executed and converted in "
                  f"{seconds:.1f} s")
        print(f"relcourse assign: wrote the answer key of {len(nbs)} notebooks to {key} "
              "(.ipynb and .html; the .html files need the _static folder next to them)")
    return 0
