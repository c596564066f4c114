"""Every notebook in notebooks/ follows the course template (notebooks/TEMPLATE.ipynb).

Checked for each notebook, statically (no kernel is started; ``pytest --nbval-lax notebooks/``
runs them):

- a ``# Title``, then level-2 headings in this order: Overview (with a list of learning
  objectives), Prerequisites, Time to complete (with a number of minutes), Imports, at least
  one content section, Summary, What next, References (citing the source paper, Bajaj);
- the first code cell sits under "Imports", holds the imports and calls
  ``notebook_setup()``; no other code cell imports anything;
- at least three exercises, each a MyST ``{exercise}`` with a ``:label:``, followed by a code
  cell tagged ``answer``, then ``{solution-start} <label>``, at least one solution code cell
  and ``{solution-end}``; at least one exercise auto-checked with ``rc.exercises.check``; a
  sealed token used in an answer cell is also checked by the exercise's solution (so CI
  proves the token right);
- the exercise format of ``tools/format_notebooks.py`` (what makes the exercises render in
  JupyterLab with jupyterlab-myst and in the book): every exercise/solution directive alone
  in its markdown cell; ``solution-start`` without the ``dropdown`` class; every solution
  cell folded (``jupyter.source_hidden``, and ``outputs_hidden`` for code) and starting
  with the ``Worked solution`` label line, no other cell folded; no nbval comment marker in
  any cell (they are tags); the tool leaves every notebook unchanged (``--check``);
- no cell outside a solution uses a name that only a solution defines (the student version,
  with the solutions removed, still runs);
- outputs stored only for cells tagged ``nbval-check-output`` (and such cells do have
  them), no widget state, widget cells tagged ``nbval-ignore-output``, file under 1 MB;
- across notebooks: exercise labels unique, and no function or class defined in two notebooks.

The tools themselves are tested at the end: the format tool on the old format (comment
markers, ``:class: dropdown``, directives sharing cells), with nbval's own marker parser as
the judge that the same cells are checked; ``strip_outputs`` on the new metadata.

The template itself is a complete, passing notebook, so it is checked like the others.
"""

import ast
import builtins
import copy
import doctest
import re
import sys
from collections import Counter, defaultdict
from pathlib import Path

import nbformat
import pytest
from nbval.plugin import find_comment_markers, find_metadata_tags

ROOT = Path(__file__).resolve().parents[1]
NB_DIR = ROOT / "notebooks"
NOTEBOOKS = sorted(NB_DIR.glob("*.ipynb"))
IDS = [p.name for p in NOTEBOOKS]

sys.path.insert(0, str(ROOT / "tools"))
import format_notebooks  # noqa: E402
from format_notebooks import FormatError, format_notebook, solution_label  # noqa: E402
from strip_outputs import is_checked, strip_notebook  # noqa: E402

REQUIRED = [  # (name, regex on the level-2 heading), in order
    ("Overview", r"overview"),
    ("Prerequisites", r"prerequisites?"),
    ("Time to complete", r"time to (complete|learn)"),
    ("Imports", r"imports?"),
    ("Summary", r"summary"),
    ("What next", r"what('?s)? next\??"),
    ("References", r"(resources and )?references"),
]
DROPDOWN = re.compile(r"^\s*:class:\s*.*\bdropdown\b")
FOLDED_CODE = {"source_hidden": True, "outputs_hidden": True}
FOLDED_MARKDOWN = {"source_hidden": True}
TOKEN = re.compile(r"""["'](rc[12]:[A-Za-z0-9_.:-]+)["']""")
MAX_BYTES = 1_000_000


def _src(cell):
    return "".join(cell.source)


def _read(path):
    return nbformat.read(path, as_version=4)


def _python(cell):
    """Parse a code cell, ignoring IPython magics and shell escapes."""
    lines = [ln for ln in _src(cell).splitlines() if not ln.lstrip().startswith(("%", "!"))]
    return ast.parse("\n".join(lines))


def _unfenced_lines(text):
    """Lines of markdown ``text`` outside fenced code/directive blocks."""
    stack = []
    for line in text.splitlines():
        m = re.match(r"^\s*(`{3,}|:{3,})(.*)$", line)
        if m:
            fence, rest = m.group(1), m.group(2).strip()
            if stack and not rest and fence[0] == stack[-1][0] and len(fence) >= len(stack[-1]):
                stack.pop()
            else:
                stack.append(fence)
            continue
        if not stack:
            yield line


def _headings(nb):
    """[(cell index, level, text)] of the markdown headings, outside fenced blocks."""
    out = []
    for i, cell in enumerate(nb.cells):
        if cell.cell_type == "markdown":
            for line in _unfenced_lines(_src(cell)):
                m = re.match(r"^(#{1,6})\s+(.*?)\s*#*\s*$", line)
                if m:
                    out.append((i, len(m.group(1)), m.group(2)))
    return out


def _section_text(nb, name_regex):
    """Markdown text under the level-2 heading matching ``name_regex``, up to the next one."""
    lines = []
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            lines.extend(_src(cell).splitlines())
    body, inside = [], False
    for line in lines:
        m = re.match(r"^##\s+(.*?)\s*$", line)
        if m:
            if inside:
                break
            inside = bool(re.fullmatch(name_regex, m.group(1).strip().lower()))
            continue
        if inside:
            body.append(line)
    return "\n".join(body) if inside else ""


DIRECTIVE = re.compile(r"^\s*(?P<fence>`{3,}|:{3,})\{(?P<name>exercise(?:-start|-end)?|"
                       r"solution-start|solution-end)\}(?P<arg>.*)$")


def _events(nb):
    """The notebook as a stream: ("code", i, tags), ("markdown", i) for a markdown cell
    without a directive, and (directive, i, arg, block lines)."""
    out = []
    for i, cell in enumerate(nb.cells):
        if cell.cell_type == "code":
            out.append(("code", i, set(cell.metadata.get("tags", [])), None))
            continue
        if cell.cell_type != "markdown":
            continue
        lines = _src(cell).splitlines()
        if not any(DIRECTIVE.match(line) for line in lines):
            out.append(("markdown", i, None, None))
            continue
        for k, line in enumerate(lines):
            m = DIRECTIVE.match(line)
            if not m:
                continue
            block = []
            for rest in lines[k + 1:]:           # the directive's options and body
                if rest.strip() == m.group("fence"):
                    break
                block.append(rest)
            out.append((m.group("name"), i, m.group("arg").strip(), block))
    return out


def _exercises(nb):
    """Parse the exercise blocks: a list of dicts, or raise AssertionError with the reason.

    Grammar, over the stream of cells and directives: exercise (or exercise-start ...
    exercise-end), a code cell tagged ``answer``, ``solution-start <label>``, code and
    markdown cells with at least one code cell, ``solution-end``. (This parser also reads
    text sharing a cell with a directive, as ``relcourse assign`` does; the format test
    then rejects it.)
    """
    ev = [e for e in _events(nb)]
    found = []
    k = 0
    while k < len(ev):
        kind, i, _, block = ev[k]
        if kind == "markdown":
            k += 1
            continue
        assert kind not in ("solution-start", "solution-end", "exercise-end"), (
            f"cell {i}: {kind} without an exercise before it"
        )
        if kind not in ("exercise", "exercise-start"):
            k += 1
            continue
        labels = [ln.split(":label:", 1)[1].strip() for ln in block
                  if ln.strip().startswith(":label:")]
        assert labels and labels[0], f"cell {i}: exercise without a :label:"
        label = labels[0]
        k += 1
        if kind == "exercise-start":
            while k < len(ev) and ev[k][0] != "exercise-end":
                k += 1
            assert k < len(ev), f"{label}: exercise-start without exercise-end"
            k += 1
        # a code cell tagged ``answer``; for an open task (docs/exercises.md) a markdown one
        open_task = (k < len(ev) and ev[k][0] == "markdown"
                     and "answer" in nb.cells[ev[k][1]].metadata.get("tags", ()))
        ok = open_task or (k < len(ev) and ev[k][0] == "code" and "answer" in (ev[k][2] or ()))
        assert ok, f"{label}: the next cell after the exercise must be a cell tagged 'answer'"
        answer = ev[k][1]
        k += 1
        ok = k < len(ev) and ev[k][0] == "solution-start" and ev[k][2] == label
        assert ok, f"{label}: expected {{solution-start}} {label} right after the answer cell"
        start, options = ev[k][1], ev[k][3]
        k += 1
        n_code = 0
        while k < len(ev) and ev[k][0] != "solution-end":
            assert ev[k][0] in ("code", "markdown"), f"{label}: {ev[k][0]} inside the solution"
            n_code += ev[k][0] == "code"
            k += 1
        assert k < len(ev), f"{label}: solution-start without solution-end"
        assert n_code >= 1 or open_task, f"{label}: no solution code cell"
        found.append({"label": label, "exercise": i, "answer": answer, "start": start,
                      "end": ev[k][1], "options": options})
        k += 1
    return found


@pytest.fixture(scope="module", params=NOTEBOOKS, ids=IDS)
def nb_path(request):
    return request.param


def test_notebooks_exist():
    names = {p.name for p in NOTEBOOKS}
    assert "TEMPLATE.ipynb" in names
    assert any(re.match(r"\d\d_", n) for n in names)


def test_title_and_required_headings(nb_path):
    nb = _read(nb_path)
    heads = _headings(nb)
    assert heads and heads[0][1] == 1 and heads[0][0] == 0, "the first cell must hold a # Title"
    level2 = [(i, t.strip().lower()) for i, lvl, t in heads if lvl == 2]
    positions = []
    for name, rx in REQUIRED:
        hits = [k for k, (_, t) in enumerate(level2) if re.fullmatch(rx, t)]
        assert hits, f"{nb_path.name}: missing '## {name}' heading"
        positions.append(hits[0])
    assert positions == sorted(positions), f"{nb_path.name}: template headings out of order"
    imports, summary = positions[3], positions[4]
    assert summary - imports >= 2, f"{nb_path.name}: no content section between Imports and Summary"


def test_overview_prerequisites_time(nb_path):
    nb = _read(nb_path)
    overview = _section_text(nb, REQUIRED[0][1])
    items = re.findall(r"^\s*(?:[-*]|\d+\.)\s+\S", overview, re.M)
    assert len(items) >= 2, f"{nb_path.name}: Overview needs a list of learning objectives"
    assert re.search(r"objective|you will|learn", overview, re.I), (
        f"{nb_path.name}: Overview should state learning objectives"
    )
    assert _section_text(nb, REQUIRED[1][1]).strip(), f"{nb_path.name}: empty Prerequisites"
    assert re.search(r"\d+\s*(min|minutes)", _section_text(nb, REQUIRED[2][1])), (
        f"{nb_path.name}: Time to complete should give minutes"
    )
    refs = _section_text(nb, REQUIRED[6][1])
    assert "Bajaj" in refs, f"{nb_path.name}: References must cite the source paper (Bajaj)"


def test_imports_only_in_first_code_cell(nb_path):
    nb = _read(nb_path)
    code = [(i, c) for i, c in enumerate(nb.cells) if c.cell_type == "code"]
    assert code, "no code cells"
    first_i, first = code[0]
    imports_head = next(i for i, lvl, t in _headings(nb) if lvl == 2 and re.fullmatch(
        REQUIRED[3][1], t.strip().lower()))
    later_heads = [i for i, lvl, _ in _headings(nb) if lvl == 2 and i > imports_head]
    assert imports_head <= first_i < (later_heads[0] if later_heads else 10**9), (
        f"{nb_path.name}: the first code cell must be under the Imports heading"
    )
    tree = _python(first)
    assert any(isinstance(n, ast.Import | ast.ImportFrom) for n in ast.walk(tree))
    assert "notebook_setup(" in _src(first), (
        f"{nb_path.name}: the imports cell must call relcourse.plotting.notebook_setup()"
    )
    for i, cell in code[1:]:
        for node in ast.walk(_python(cell)):
            assert not isinstance(node, ast.Import | ast.ImportFrom), (
                f"{nb_path.name}, cell {i}: imports belong in the first code cell"
            )
            if isinstance(node, ast.Call) and getattr(node.func, "id", "") == "__import__":
                pytest.fail(f"{nb_path.name}, cell {i}: __import__ outside the first cell")


def test_exercises_with_solutions(nb_path):
    nb = _read(nb_path)
    ex = _exercises(nb)
    assert len(ex) >= 3, f"{nb_path.name}: needs at least three exercises, has {len(ex)}"
    checked = 0
    for e in ex:
        answer = _src(nb.cells[e["answer"]])
        solution = "\n".join(_src(c) for c in nb.cells[e["start"] + 1 : e["end"]])
        if nb.cells[e["answer"]].cell_type == "code":      # (an open task's is markdown)
            assert re.search(r"^\s*#", answer, re.M), f"{e['label']}: answer cell needs a comment"
        if "exercises.check(" in solution:
            checked += 1
        for token in TOKEN.findall(answer):
            assert token in solution, (
                f"{e['label']}: the token in the answer cell is not checked by the solution"
            )
    assert checked >= 1, f"{nb_path.name}: at least one exercise must use rc.exercises.check"


def _folding(cell):
    return {k: v for k, v in cell.metadata.get("jupyter", {}).items()
            if k in ("source_hidden", "outputs_hidden")}


def test_exercise_format(nb_path):
    """What jupyterlab-myst and the book need: see tools/format_notebooks.py."""
    nb = _read(nb_path)
    ex = _exercises(nb)
    in_solution = {}
    for e in ex:
        assert not any(DROPDOWN.match(ln) for ln in e["options"]), (
            f"{e['label']}: solution-start with :class: dropdown (a dead chevron in "
            "JupyterLab; the book folds every solution itself)"
        )
        for rank, j in enumerate(range(e["start"] + 1, e["end"])):
            in_solution[j] = (e["label"], rank == 0)
    for i, cell in enumerate(nb.cells):
        where = f"{nb_path.name}, cell {i}"
        if cell.cell_type == "markdown" and DIRECTIVE.search(_src(cell)):
            lines = _src(cell).strip("\n").splitlines()
            m = DIRECTIVE.match(lines[0])
            assert m, f"{where}: text before the {{exercise}}/{{solution-*}} directive"
            assert lines[-1].strip() == m.group("fence") and sum(
                bool(DIRECTIVE.match(ln)) for ln in lines) == 1, (
                f"{where}: the directive must stand alone in its cell"
            )
        if i in in_solution:
            label, first = in_solution[i]
            want = FOLDED_CODE if cell.cell_type == "code" else FOLDED_MARKDOWN
            assert _folding(cell) == want, f"{where} ({label}): solution cell not folded"
            head = _src(cell).split("\n", 1)[0]
            assert head == solution_label(cell.cell_type, first), (
                f"{where} ({label}): the folded bar would show {head!r}, not the label"
            )
        else:
            assert not _folding(cell), f"{where}: folded, but not part of a solution"


def test_no_nbval_comment_markers(nb_path):
    """nbval's markers are cell tags; nbval's own parser finds no comment marker."""
    nb = _read(nb_path)
    for i, cell in enumerate(nb.cells):
        if cell.cell_type == "code":
            assert not list(find_comment_markers(_src(cell))), (
                f"{nb_path.name}, cell {i}: an NBVAL comment (run tools/format_notebooks.py)"
            )


def test_format_tool_leaves_notebook_unchanged(nb_path):
    nb = _read(nb_path)
    again = format_notebook(copy.deepcopy(nb), name=nb_path.name)
    assert nbformat.writes(again) == nbformat.writes(nb), (
        f"{nb_path.name}: not in the exercise format; run tools/format_notebooks.py"
    )
    assert format_notebooks.main(["--check", str(nb_path)]) == 0


def _names(tree):
    stored, loaded = set(), set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Name):
            (stored if isinstance(node.ctx, ast.Store | ast.Del) else loaded).add(node.id)
        elif isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
            stored.add(node.name)
        elif isinstance(node, ast.alias):
            stored.add((node.asname or node.name).split(".")[0])
        elif isinstance(node, ast.arg):
            stored.add(node.arg)
    return stored, loaded


def test_student_version_does_not_need_solutions(nb_path):
    """No cell outside a solution uses a name defined only inside solutions."""
    nb = _read(nb_path)
    in_solution = set()
    for e in _exercises(nb):
        in_solution.update(range(e["start"] + 1, e["end"]))
    sol_defs, other_defs, uses = set(), set(), []
    for i, cell in enumerate(nb.cells):
        if cell.cell_type != "code":
            continue
        stored, loaded = _names(_python(cell))
        if i in in_solution:
            sol_defs |= stored
        else:
            other_defs |= stored
            uses.append((i, loaded))
    only_solution = sol_defs - other_defs - set(dir(builtins))
    for i, loaded in uses:
        bad = loaded & only_solution
        assert not bad, (
            f"{nb_path.name}, cell {i} uses {sorted(bad)}, defined only in solutions: "
            f"the student version (solutions removed) would fail"
        )


def test_outputs_widgets_and_size(nb_path):
    raw = nb_path.read_bytes()
    assert len(raw) < MAX_BYTES, f"{nb_path.name}: {len(raw)} bytes (limit 1 MB)"
    nb = nbformat.reads(raw.decode("utf-8"), as_version=4)
    nbformat.validate(nb)
    assert "widgets" not in nb.metadata, f"{nb_path.name}: saved widget state in metadata"
    for i, cell in enumerate(nb.cells):
        if cell.cell_type != "code":
            continue
        src = _src(cell)
        for out in cell.outputs:
            assert "application/vnd.jupyter.widget-view+json" not in out.get("data", {}), (
                f"{nb_path.name}, cell {i}: saved widget view"
            )
        if is_checked(cell):
            assert cell.outputs, f"{nb_path.name}, cell {i}: nbval-check-output without output"
            for out in cell.outputs:
                assert out.output_type in ("stream", "execute_result"), (
                    f"{nb_path.name}, cell {i}: checked outputs should be text"
                )
        if re.search(r"\brc\.widgets\.|\bexplore_\w+\(", src):
            assert "nbval-ignore-output" in cell.metadata.get("tags", []), (
                f"{nb_path.name}, cell {i}: widget cells need the tag nbval-ignore-output"
            )
    stripped = strip_notebook(nbformat.reads(raw.decode("utf-8"), as_version=4))
    assert nbformat.writes(stripped) == nbformat.writes(nb), (
        f"{nb_path.name}: outputs outside nbval-check-output cells; run tools/strip_outputs.py"
    )


def test_exercise_labels_unique_across_notebooks():
    labels = Counter()
    for path in NOTEBOOKS:
        labels.update(e["label"] for e in _exercises(_read(path)))
    dup = [k for k, n in labels.items() if n > 1]
    assert not dup, f"exercise labels used twice: {dup}"


def test_no_function_defined_in_two_notebooks():
    where = {}
    for path in NOTEBOOKS:
        for cell in _read(path).cells:
            if cell.cell_type != "code":
                continue
            for node in ast.walk(_python(cell)):
                if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
                    where.setdefault(node.name, set()).add(path.name)
    # ``my_*``: the functions students write themselves (notebook 01 builds the engine and
    # notebook 02 uses the student's own version again), not library material
    dup = {k: sorted(v) for k, v in where.items() if len(v) > 1 and not k.startswith("my_")}
    assert not dup, f"defined in more than one notebook (move it to the library): {dup}"


# --- the checker of this file catches what it should ------------------------------------

def _tiny(cells):
    nb = nbformat.v4.new_notebook()
    nb.cells = cells
    return nb


def test_parser_rejects_a_missing_answer_cell():
    md, code = nbformat.v4.new_markdown_cell, nbformat.v4.new_code_cell
    nb = _tiny([
        md("```{exercise} T\n:label: x-ex1\nDo it.\n```"),
        md("```{solution-start} x-ex1\n:class: dropdown\n```"),
        code("1 + 1"),
        md("```{solution-end}\n```"),
    ])
    with pytest.raises(AssertionError, match="tagged 'answer'"):
        _exercises(nb)


def test_parser_accepts_the_documented_block():
    md, code = nbformat.v4.new_markdown_cell, nbformat.v4.new_code_cell
    answer = code("# your answer\nx = ...")
    answer.metadata["tags"] = ["answer"]
    nb = _tiny([
        md("```{exercise} T\n:label: x-ex1\nDo it.\n```"),
        answer,
        md("```{solution-start} x-ex1\n:class: dropdown\n```"),
        code("x = 2"),
        md("```{solution-end}\n```"),
    ])
    assert [e["label"] for e in _exercises(nb)] == ["x-ex1"]


def test_strip_outputs_keeps_only_checked_cells():
    """tools/strip_outputs.py: outputs survive only in checked cells; tags and folding stay."""
    out = nbformat.v4.new_output
    keep = nbformat.v4.new_code_cell("print(1)", execution_count=4,
                                     metadata={"tags": ["nbval-check-output"]})
    keep.outputs = [out("stream", name="stdout", text="1\n"),
                    out("display_data", data={"application/vnd.jupyter.widget-view+json": {},
                                              "text/plain": "w"})]
    legacy = nbformat.v4.new_code_cell("# NBVAL_CHECK_OUTPUT\nprint(3)", execution_count=2)
    legacy.outputs = [out("stream", name="stdout", text="3\n")]
    drop = nbformat.v4.new_code_cell("x = 2\nx", execution_count=5)
    drop.outputs = [out("execute_result", data={"text/plain": "2"}, execution_count=5)]
    drop.metadata["execution"] = {"iopub.status.busy": "2026-01-01"}
    drop.metadata["collapsed"] = True
    folded = nbformat.v4.new_code_cell("# Worked solution\ny = 1", execution_count=7,
                                       metadata={"jupyter": dict(FOLDED_CODE),
                                                 "tags": ["answer-check"]})
    folded.outputs = [out("stream", name="stdout", text="y\n")]
    widget = nbformat.v4.new_code_cell("widget()", execution_count=6,
                                       metadata={"tags": ["nbval-check-output"]})
    widget.outputs = [out("display_data", data={"application/vnd.jupyter.widget-view+json": {}})]
    nb = _tiny([keep, legacy, drop, folded, widget])
    nb.metadata["widgets"] = {"application/vnd.jupyter.widget-state+json": {}}
    strip_notebook(nb)
    assert "widgets" not in nb.metadata
    assert [o.output_type for o in keep.outputs] == ["stream", "display_data"]
    assert "application/vnd.jupyter.widget-view+json" not in keep.outputs[1].data
    assert keep.execution_count == 4          # nbval needs it for a stored output
    assert [o.text for o in legacy.outputs] == ["3\n"]  # the marker before formatting
    assert drop.outputs == [] and drop.execution_count is None
    assert "execution" not in drop.metadata and "collapsed" not in drop.metadata
    assert folded.outputs == []
    assert folded.metadata == {"jupyter": FOLDED_CODE, "tags": ["answer-check"]}
    assert widget.outputs == [] and widget.execution_count is None
    nbformat.validate(nb)


def test_parser_accepts_text_sharing_a_cell_with_directives():
    md, code = nbformat.v4.new_markdown_cell, nbformat.v4.new_code_cell
    cells = []
    for k in (1, 2):
        answer = code(f"# your answer\nx{k} = ...")
        answer.metadata["tags"] = ["answer"]
        head = "```{solution-end}\n```\n\n" if k == 2 else ""
        cells += [md(f"{head}```{{exercise}} T\n:label: x-ex{k}\nDo it.\n```"), answer,
                  md(f"```{{solution-start}} x-ex{k}\n:class: dropdown\n```"),
                  code(f"x{k} = 2")]
    cells.append(md("```{solution-end}\n```\nMore text."))
    assert [e["label"] for e in _exercises(_tiny(cells))] == ["x-ex1", "x-ex2"]


# --- tools/format_notebooks.py ----------------------------------------------------------

def _old_format():
    """A notebook in the format before the tool: markers in comments, directives sharing
    cells, ``:class: dropdown``, a solution cell whose first line gives the answer away."""
    md, code = nbformat.v4.new_markdown_cell, nbformat.v4.new_code_cell
    answer = code("# your answer\nx = ...\nrc.exercises.check(x, 2)",
                  metadata={"tags": ["answer"]})
    answer2 = code("y = ...", metadata={"tags": ["answer"]})
    return _tiny([
        md("# T\n\n## Imports"),
        code("# NBVAL_CHECK_OUTPUT\nprint(1)", execution_count=1,
             outputs=[nbformat.v4.new_output("stream", name="stdout", text="1\n")]),
        code("#NBVAL_IGNORE_OUTPUT\nrcw.explore_shape()"),
        code("x = 1  # NBVAL_CHECK_OUTPUT is only a marker alone on its line"),
        md("## Exercises\n\nIntro text.\n\n````{exercise} Two\n:label: t-ex1\n"
           "```python\nexample()\n```\nCompute $2$.\n````"),
        answer,
        md("```{solution-start} t-ex1\n:class: dropdown extra\n```"),
        md("The answer is $x = 2$."),
        code("x = 2\nrc.exercises.check(x, 2)"),
        md("```{solution-end}\n```\n```{exercise}\n:label: t-ex2\nMore.\n```"),
        answer2,
        md("```{solution-start} t-ex2\n:class: dropdown\n```"),
        code("# NBVAL_SKIP\ny = 3"),
        md("```{solution-end}\n```\n\n## Summary"),
    ])


def _nbval_options(nb):
    """nbval's options for each code cell (its own parsers: tags, then comments)."""
    out = []
    for cell in nb.cells:
        if cell.cell_type == "code":
            opts = defaultdict(bool, find_metadata_tags(cell.metadata))
            opts.update(dict(find_comment_markers(cell.source)))
            out.append(dict(opts))
    return out


def test_format_tool_on_the_old_format():
    old = _old_format()
    before = _nbval_options(old)
    nb = format_notebook(copy.deepcopy(old), name="t.ipynb")
    nbformat.validate(nb)
    kinds = [(c.cell_type, c.source.split("\n", 1)[0]) for c in nb.cells]
    assert kinds == [
        ("markdown", "# T"), ("code", "print(1)"), ("code", "rcw.explore_shape()"),
        ("code", "x = 1  # NBVAL_CHECK_OUTPUT is only a marker alone on its line"),
        ("markdown", "## Exercises"), ("markdown", "````{exercise} Two"),
        ("code", "# your answer"), ("markdown", "```{solution-start} t-ex1"),
        ("markdown", "% Worked solution"), ("code", "# Worked solution (continued)"),
        ("markdown", "```{solution-end}"), ("markdown", "```{exercise}"),
        ("code", "y = ..."), ("markdown", "```{solution-start} t-ex2"),
        ("code", "# Worked solution"), ("markdown", "```{solution-end}"),
        ("markdown", "## Summary"),
    ]
    assert "Intro text." in nb.cells[4].source and "example()" in nb.cells[5].source
    assert nb.cells[7].source == "```{solution-start} t-ex1\n:class: extra\n```"
    assert nb.cells[13].source == "```{solution-start} t-ex2\n```"
    assert [_folding(c) for c in nb.cells] == [
        {}, {}, {}, {}, {}, {}, {}, {}, FOLDED_MARKDOWN, FOLDED_CODE, {}, {}, {}, {},
        FOLDED_CODE, {}, {}]
    assert nb.cells[1].metadata["tags"] == ["nbval-check-output"]
    assert nb.cells[1].outputs[0].text == "1\n"         # outputs are the strip tool's
    assert nb.cells[2].metadata["tags"] == ["nbval-ignore-output"]
    assert nb.cells[14].metadata["tags"] == ["nbval-skip"]
    assert nb.cells[6].metadata["tags"] == ["answer"]
    ids = [c.id for c in nb.cells]
    assert len(set(ids)) == len(ids)
    # nbval (its own parser) sees the same options in every code cell as before
    assert _nbval_options(nb) == before
    assert [o.get("check") for o in before] == [True, False, None, None, None, None, None]
    # the template test's parser reads the result, and the format test's rules hold
    assert [e["label"] for e in _exercises(nb)] == ["t-ex1", "t-ex2"]
    # idempotent
    again = format_notebook(copy.deepcopy(nb))
    assert nbformat.writes(again) == nbformat.writes(nb)


def test_format_tool_unfolds_cells_outside_solutions_and_relabels():
    md, code = nbformat.v4.new_markdown_cell, nbformat.v4.new_code_cell
    stray = code("# Worked solution\nz = 1", metadata={"jupyter": dict(FOLDED_CODE)})
    nb = _tiny([
        stray,
        md("```{exercise}\n:label: t-ex1\n```"),
        code("a = ...", metadata={"tags": ["answer"], "jupyter": {"source_hidden": True}}),
        md("```{solution-start} t-ex1\n```"),
        code("# Worked solution (continued)\na = 1"),      # moved up: now the first
        code("a += 1", metadata={"jupyter": {"source_hidden": True, "foo": 1}}),
        md("```{solution-end}\n```"),
    ])
    format_notebook(nb)
    assert nb.cells[0].source == "z = 1" and _folding(nb.cells[0]) == {}
    assert nb.cells[2].metadata == {"tags": ["answer"]}
    assert nb.cells[4].source == "# Worked solution\na = 1"
    assert nb.cells[5].source == "# Worked solution (continued)\na += 1"
    assert nb.cells[5].metadata["jupyter"] == {"foo": 1, **FOLDED_CODE}


@pytest.mark.parametrize("cells, message", [
    ([("md", "```{solution-start} a\n```"), ("code", "x = 1")], "has no solution-end"),
    ([("md", "```{solution-end}\n```")], "solution-end without a solution-start"),
    ([("md", "```{solution-start} a\n```"), ("md", "```{solution-start} b\n```")],
     "solution-start inside the solution"),
    ([("md", "```{solution-start}\n```"), ("md", "```{solution-end}\n```")],
     "needs the exercise's label"),
    ([("md", "```{exercise}\n:label: a\nno closing fence")], "never closed"),
])
def test_format_tool_rejects_malformed_solutions(cells, message):
    make = {"md": nbformat.v4.new_markdown_cell, "code": nbformat.v4.new_code_cell}
    nb = _tiny([make[k](src) for k, src in cells])
    with pytest.raises(FormatError, match=message) as err:
        format_notebook(nb, name="bad.ipynb")
    assert "bad.ipynb, cell" in str(err.value)


def test_format_tool_command_line(tmp_path, capsys):
    path = tmp_path / "old.ipynb"
    nbformat.write(_old_format(), path)
    original = path.read_bytes()
    assert format_notebooks.main(["--check", str(path)]) == 1
    assert path.read_bytes() == original                    # --check writes nothing
    assert "not in the exercise format" in capsys.readouterr().out
    assert format_notebooks.main([str(path)]) == 0
    assert format_notebooks.main(["--check", str(path)]) == 0
    bad = tmp_path / "bad.ipynb"
    nbformat.write(_tiny([nbformat.v4.new_markdown_cell("```{solution-end}\n```")]), bad)
    before = bad.read_bytes()
    assert format_notebooks.main([str(bad)]) == 2
    assert bad.read_bytes() == before
    assert "bad.ipynb, cell 0" in capsys.readouterr().err


def test_format_tool_doctests():
    result = doctest.testmod(format_notebooks, optionflags=doctest.ELLIPSIS)
    assert result.attempted >= 5 and result.failed == 0
