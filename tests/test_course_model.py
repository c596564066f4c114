"""The notebook-exercise model (relcourse.cli._course): parsing and strict validation.

Small synthetic notebooks built with nbformat; every malformed variant must be rejected
with a message naming the notebook and the offending cell. All course notebooks parse.
"""

import json
import re
from pathlib import Path

import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

from relcourse.cli._course import (
    CHECK_KINDS,
    KINDS,
    CourseError,
    directives,
    parse_notebook,
    read_notebook,
)

ROOT = Path(__file__).resolve().parents[1]
REAL = sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"))


def _ex(label, title="T", meta=None, fence="```"):
    text = f"{fence}{{exercise}} {title}\n:label: {label}\nDo it.\n{fence}"
    return new_markdown_cell(text, metadata={"relcourse": meta} if meta is not None else {})


def _answer(src, cell=new_code_cell):
    return cell(src, metadata={"tags": ["answer"]})


def _start(label):
    return new_markdown_cell(f"```{{solution-start}} {label}\n```")


def _end():
    return new_markdown_cell("```{solution-end}\n```")


def _good():
    """Four exercises, one of each structure: numeric, choice (2 points), open, predict."""
    return new_notebook(cells=[
        new_markdown_cell("# Title\n\nIntro with a ```{math}``` example in prose."),   # 0
        _ex("t-ex1", "Half"),                                                          # 1
        _answer('# Replace ...\nhalf = ...\nrc.exercises.check(half, "rc2:AAA", '
                'rtol=1e-3, name="half")'),                                             # 2
        _start("t-ex1"),                                                               # 3
        new_code_cell("# Worked solution\nhalf = 1.0"),                                # 4
        new_markdown_cell("% Worked solution (continued)\nDivide."),                   # 5
        _end(),                                                                        # 6
        _ex("t-ex2", "Pick", {"kind": "choice", "points": 2}),                         # 7
        _answer('pick = ...\nrc.exercises.check_choice(pick, "rc2:BBB", name="pick")'),  # 8
        _start("t-ex2"),                                                               # 9
        new_code_cell("# Worked solution\npick = 'B'"),                                # 10
        _end(),                                                                        # 11
        _ex("t-ex3", "Explain", {"kind": "open", "points": 3}),                        # 12
        _answer("Your explanation here.", new_markdown_cell),                          # 13
        _start("t-ex3"),                                                               # 14
        new_markdown_cell("% Worked solution\nBecause."),                              # 15
        new_markdown_cell("Rubric: 1 point each.", metadata={"tags": ["rubric"]}),     # 16
        _end(),                                                                        # 17
        _ex("t-ex4", "Guess"),                                                         # 18
        _answer("guess = ...\nrc.exercises.check_prediction(guess, 'rc2:CCC')"),       # 19
        _start("t-ex4"),                                                               # 20
        new_code_cell("# Worked solution\nguess = 3"),                                 # 21
        _end(),                                                                        # 22
    ])


def test_a_good_notebook_parses_into_its_exercises():
    course = parse_notebook(_good(), "01_demo.ipynb")
    assert course.name == "01_demo"
    got = [(e.label, e.title, e.kind, e.points, e.cell, e.answer_cells, e.solution_cells,
            e.solution_start, e.solution_end, e.rubric_cells) for e in course.exercises]
    assert got == [
        ("t-ex1", "Half", "numeric", 1, 1, (2,), (4, 5), 3, 6, ()),
        ("t-ex2", "Pick", "choice", 2, 7, (8,), (10,), 9, 11, ()),
        ("t-ex3", "Explain", "open", 3, 12, (13,), (15, 16), 14, 17, (16,)),
        ("t-ex4", "Guess", "predict", 1, 18, (19,), (21,), 20, 22, ()),   # kind from check
    ]
    assert course.max_points == 7
    c1, = course.exercise("t-ex1").checks
    assert (c1.func, c1.name, c1.token, c1.cell, c1.answer) == ("check", "half", "rc2:AAA",
                                                                2, "half")
    assert c1.rest == '"rc2:AAA", rtol=1e-3, name="half"'
    assert c1.source == 'rc.exercises.check(half, "rc2:AAA", rtol=1e-3, name="half")'
    c4, = course.exercise("t-ex4").checks
    assert (c4.func, c4.name, c4.token) == ("check_prediction", None, "rc2:CCC")
    assert course.exercise("t-ex3").checks == () and not course.exercise("t-ex3").graded
    with pytest.raises(KeyError):
        course.exercise("t-ex9")


def test_the_notebook_is_not_changed():
    nb = _good()
    before = json.dumps(nb, sort_keys=True)
    parse_notebook(nb, "x")
    assert json.dumps(nb, sort_keys=True) == before


def test_a_token_that_is_not_a_literal_is_none_but_the_call_is_kept():
    nb = _good()
    nb.cells[2].source = "half = ...\nrc.exercises.check(half, rc.exercises.seal(1.0))"
    (c,) = parse_notebook(nb, "x").exercises[0].checks
    assert c.token is None and c.rest == "rc.exercises.seal(1.0)" and c.name is None


def test_colon_fences_and_longer_fences_work():
    nb = _good()
    nb.cells[1] = _ex("t-ex1", "Half", fence=":::")
    nb.cells[6] = new_markdown_cell("````{solution-end}\n````")
    assert [e.label for e in parse_notebook(nb, "x").exercises] == [
        "t-ex1", "t-ex2", "t-ex3", "t-ex4"]


def test_directives_inside_another_fenced_block_are_examples_not_markers():
    text = "````markdown\n```{solution-strat} x\n```\n````\nText."
    assert directives(text) == []
    nb = _good()
    nb.cells[0].source = "# T\n\n" + text
    parse_notebook(nb, "x")          # no error: the misspelling is inside an example block


def _break(mutate):
    nb = _good()
    mutate(nb)
    with pytest.raises(CourseError) as info:
        parse_notebook(nb, "07_demo.ipynb")
    return str(info.value)


def _set(idx, cell):
    def mutate(nb):
        nb.cells[idx] = cell
    return mutate


@pytest.mark.parametrize("mutate, cell, pattern", [
    (_set(3, new_markdown_cell("```{solution-strat} t-ex1\n```")), 3,
     r"unknown directive \{solution-strat\} \(did you mean \{solution-start\}\?\)"),
    (_set(6, new_markdown_cell("```{soluton-end}\n```")), 6,
     r"unknown directive \{soluton-end\} \(did you mean \{solution-end\}\?\)"),
    (_set(1, new_markdown_cell("```{exercise-begin} T\n:label: t-ex1\n```")), 1,
     r"unknown directive \{exercise-begin\}"),
    (_set(1, new_markdown_cell("```{exercize} T\n:label: t-ex1\n```")), 1,
     r"unknown directive \{exercize\} \(did you mean \{exercise\}\?\)"),
    (_set(1, new_markdown_cell("```{exercise} T\nNo label.\n```")), 1,
     r"exercise 'T' has no :label:"),
    (_set(7, _ex("t-ex1")), 7, r"duplicate exercise label 't-ex1' \(first at cell 1\)"),
    (_set(9, _start("t-ex7")), 9, r"the solution of 't-ex7' matches no exercise"),
    (_set(9, new_markdown_cell("```{solution-start}\n```")), 9, r"needs the exercise's label"),
    (lambda nb: nb.cells.pop(6), 6, r"an \{exercise\} inside the solution of 't-ex1' \(opened "
     r"at cell 3\)"),
    (lambda nb: nb.cells.pop(22), 20, r"\{solution-start\} 't-ex4' has no \{solution-end\}"),
    (lambda nb: nb.cells.pop(3), 5, r"\{solution-end\} without a \{solution-start\}"),
    (_set(6, new_markdown_cell("```{solution-end}\nno closing fence")), 6,
     r"\{solution-end\} directive opened by '```' is never closed"),
    (lambda nb: nb.cells[2].metadata.update(tags=[]), 1,
     r"exercise 't-ex1' has no answer cell"),
    (_set(7, _ex("t-ex2", meta={"kind": "multiple"})), 7, r"unknown exercise kind 'multiple'"),
    (_set(7, _ex("t-ex2", meta={"points": 0})), 7, r"points must be a positive integer; got 0"),
    (_set(7, _ex("t-ex2", meta={"points": -2})), 7, r"got -2"),
    (_set(7, _ex("t-ex2", meta={"points": 1.5})), 7, r"got 1.5"),
    (_set(7, _ex("t-ex2", meta={"points": True})), 7, r"got True"),
    (_set(7, _ex("t-ex2", meta={"kind": "choice", "pionts": 2})), 7,
     r"unknown metadata.relcourse key 'pionts'"),
    (_set(7, _ex("t-ex2", meta={"kind": "symbolic"})), 7,
     r"is symbolic but its answer cell calls check_choice\(...\) \(expected check_symbolic\)"),
    (_set(12, _ex("t-ex3")), 12, r"\(numeric\) has no check\(...\) call"),
    (_set(1, _ex("t-ex1", meta={"kind": "open"})), 1, r"open task but its answer cell calls"),
    (lambda nb: nb.cells[0].metadata.update(tags=["rubric"]), 0,
     r"tagged 'rubric' outside a solution"),
    (lambda nb: nb.cells.insert(4, _ex("t-ex9")), 4, r"an \{exercise\} inside the solution"),
    (lambda nb: nb.cells.insert(4, _start("t-ex2")), 4,
     r"\{solution-start\} inside the solution of 't-ex1' \(opened at cell 3\)"),
    (lambda nb: nb.cells.insert(0, _answer("x = 1")), 0, r"an answer cell before any"),
    (_set(2, _answer("half = ...\nrc.exercises.check()")), 2, r"needs the answer"),
    (_set(2, _answer("half = ...\nrc.exercises.check(half)")), 2, r"has no token"),
])
def test_malformed_structures_name_the_notebook_and_the_cell(mutate, cell, pattern):
    message = _break(mutate)
    assert message.startswith(f"07_demo.ipynb, cell {cell}: "), message
    assert re.search(pattern, message), message
    assert "\n" not in message


def test_every_kind_and_check_function_is_known():
    assert set(CHECK_KINDS.values()) | {"open"} == set(KINDS)


def test_read_notebook_names_a_malformed_file(tmp_path):
    bad = tmp_path / "03_bad.ipynb"
    bad.write_text('{"cells": [')
    with pytest.raises(CourseError, match=r"^03_bad.ipynb: not a valid notebook \("):
        read_notebook(bad)
    good = tmp_path / "01_good.ipynb"
    nbformat.write(_good(), good)
    nb, course = read_notebook(good)
    assert course.name == "01_good" and len(course.exercises) == 4 and len(nb.cells) == 23


@pytest.mark.parametrize("path", REAL, ids=[p.stem[:2] for p in REAL])
def test_every_course_notebook_parses(path):
    _nb, course = read_notebook(path)
    assert course.exercises, f"{path.name}: no exercises"
    # independent count: the {exercise} fences and answer-tagged cells in the raw JSON
    raw = json.loads(path.read_text(encoding="utf-8"))
    n_fences = sum(len(re.findall(r"^\s*(?:`{3,}|:{3,})\{exercise\}", "".join(c["source"]),
                                  re.M)) for c in raw["cells"] if c["cell_type"] == "markdown")
    n_answers = sum("answer" in c["metadata"].get("tags", []) for c in raw["cells"])
    assert len(course.exercises) == n_fences
    assert sum(len(e.answer_cells) for e in course.exercises) == n_answers
    for ex in course.exercises:
        assert ex.solution_start is not None, f"{ex.label}: no worked solution"
        assert re.fullmatch(r"nb\d\d-ex\d+", ex.label), ex.label
        assert ex.label.startswith(f"nb{path.stem[:2]}-")
        if ex.graded:            # a token string, or a plain expected value (0.0)
            assert ex.checks and all(c.rest for c in ex.checks), ex.label


# --- tools/format_notebooks.py validates through the model ----------------------------
def _format_tool():
    import importlib.util
    import sys

    if "format_notebooks" not in sys.modules:
        spec = importlib.util.spec_from_file_location(
            "format_notebooks", ROOT / "tools" / "format_notebooks.py")
        module = importlib.util.module_from_spec(spec)
        sys.modules["format_notebooks"] = module
        spec.loader.exec_module(module)
    return sys.modules["format_notebooks"]


@pytest.mark.parametrize("mutate, words", [
    (_set(3, new_markdown_cell("```{solution-strat} t-ex1\n```")),
     "cell 3: unknown directive {solution-strat} (did you mean {solution-start}?)"),
    (_set(7, _ex("t-ex2", meta={"kind": "choice", "points": 0})),
     "cell 7: metadata.relcourse points must be a positive integer; got 0"),
    (_set(7, _ex("t-ex2", meta={"kind": "multi"})), "cell 7: unknown exercise kind 'multi' in "
     "metadata.relcourse (allowed: numeric, choice, symbolic, predict, open)"),
])
def test_the_format_tool_rejects_what_the_model_rejects(mutate, words):
    tool = _format_tool()
    nb = _good()
    mutate(nb)
    with pytest.raises(tool.FormatError) as info:
        tool.format_notebook(nb, name="07_demo.ipynb")
    assert str(info.value) == f"07_demo.ipynb, {words}"


def test_the_format_tool_strict_runs_the_whole_model(tmp_path, capsys):
    tool = _format_tool()
    nb = _good()
    nb.cells[9] = _start("t-ex7")                    # a solution of no exercise
    path = tmp_path / "x.ipynb"
    nbformat.write(nb, path)
    assert tool.main(["--check", str(path)]) in (0, 1)     # the format alone: no error
    capsys.readouterr()
    assert tool.main(["--check", "--strict", str(path)]) == 2
    assert "x.ipynb, cell 9: the solution of 't-ex7' matches no exercise" in (
        capsys.readouterr().err)
