"""``relcourse assign``: student versions of the notebooks.

- No solution text survives: no solution directive, no line of any solution cell (unless the
  same line also appears outside the solutions of the original), no stored output.
- Answer cells keep their instructions and auto-checks, with every assignment blanked.
- The originals are untouched (byte for byte).
- The student notebooks still run: from the top to the end, since a blank answer (``...``)
  only makes its auto-check print "not answered yet" (executed with a kernel: a synthetic
  course notebook, and the first real one; every real one under CI=true or
  RELCOURSE_STUDENT_RUN=all).
"""

import hashlib
import os
import re
from pathlib import Path

import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

from relcourse.cli import main, student_notebook

ROOT = Path(__file__).resolve().parents[1]
NB_DIR = ROOT / "notebooks"
REAL = sorted(p for p in NB_DIR.glob("[0-9][0-9]_*.ipynb"))
SOLUTION_DIRECTIVE = re.compile(r"\{solution(-start|-end)?\}")


def _answer(src):
    return new_code_cell(src, metadata={"tags": ["answer"]})


def _synthetic():
    """A small course notebook in the exercise format, with traps for a sloppy stripper."""
    return new_notebook(
        metadata={"kernelspec": {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}},
        cells=[
            new_markdown_cell("# A test notebook\n\n## Imports"),
            new_code_cell("import math\n\nimport relcourse as rc"),
            new_markdown_cell("## Exercises\n\n```{exercise} Half of two\n:label: t-ex1\n"
                              "What is half of two?\n```"),
            _answer("# Replace ... with your number.\nhalf = ...\n"
                    "rc.exercises.check(half, 1.0, name='half')"),
            new_markdown_cell("Text before the solution stays.\n\n"
                              "```{solution-start} t-ex1\n:class: dropdown\n```"),
            new_markdown_cell("SECRET-PROSE: halve it with a division."),
            new_code_cell("half = 2 / 2  # SECRET-CODE-1\n"
                          "rc.exercises.check(half, 1.0, name='half')",
                          outputs=[nbformat.v4.new_output("stream", text="SECRET-OUTPUT\n")]),
            new_markdown_cell("````{solution-end}\n````\n\n"
                              "```{exercise} Root two\n:label: t-ex2\nWhat is sqrt(2)?\n```"),
            _answer("root = ...\nrc.exercises.check(root, math.sqrt(2),\n"
                    "                   name='root')"),
            new_markdown_cell("```{solution-start} t-ex2\n:class: dropdown\n```\n"
                              "SECRET-PROSE-2 in the start cell."),
            new_code_cell("root = math.sqrt(2)  # SECRET-CODE-2\nprint(root)"),
            new_markdown_cell("```{solution-end}\n```"),
            new_markdown_cell("```{solution} t-ex2\n:class: dropdown\nSECRET-PROSE-3, an "
                              "ungated solution.\n```\n\n## Summary\n\nThe end."),
            new_code_cell("print('after the exercises')"),
        ],
    )


def _solution_lines(nb):
    """Lines that only solutions hold (code cells inside the gated regions)."""
    inside, sol, other = False, [], []
    for cell in nb.cells:
        src = cell.source
        if cell.cell_type == "markdown":
            if "{solution-start}" in src:
                inside = True
            if "{solution-end}" in src:
                inside = False
            continue
        (sol if inside else other).append(src)
    outside = {ln.strip() for s in other for ln in s.splitlines()}
    return {
        ln.strip() for s in sol for ln in s.splitlines()
        if len(ln.strip()) > 6 and not ln.strip().startswith("#") and ln.strip() not in outside
    }


def _all_text(nb):
    parts = []
    for cell in nb.cells:
        parts.append(cell.source)
        for out in cell.get("outputs", []):
            parts.append(str(out))
    return "\n".join(parts)


def _first_answer_index(nb):
    return next(i for i, c in enumerate(nb.cells) if "answer" in c.metadata.get("tags", []))


def _run_until(nb, stop, tmp_path, timeout=120):
    """Execute cells [0, stop] in a fresh kernel; return (index, error) of the first error."""
    from nbclient import NotebookClient
    from nbclient.exceptions import CellExecutionError

    sub = nbformat.from_dict(nb)
    sub.cells = sub.cells[: stop + 1]
    client = NotebookClient(sub, timeout=timeout, kernel_name="python3",
                            resources={"metadata": {"path": str(tmp_path)}})
    with client.setup_kernel():
        for i, cell in enumerate(sub.cells):
            if cell.cell_type != "code":
                continue
            try:
                client.execute_cell(cell, i)
            except CellExecutionError as err:
                return i, err
    return None, None


# ------------------------------------------------------------------ the transformation
def test_synthetic_student_version_has_no_solution_text():
    nb = _synthetic()
    student, counts = student_notebook(nb)
    text = _all_text(student)
    assert "SECRET" not in text, text
    assert not SOLUTION_DIRECTIVE.search(text)
    assert counts == {"solutions": 3, "answers": 2, "cells_removed": 5}
    # text around the gated regions survives, in the same cells
    assert "Text before the solution stays." in text
    assert "{exercise} Root two" in text and "## Summary" in text and "The end." in text
    assert "print('after the exercises')" in text
    # the original object is not modified
    assert "SECRET-CODE-1" in _all_text(nb)


def test_answer_cells_blank_but_keep_instructions_and_checks():
    student, _ = student_notebook(_synthetic())
    answers = [c.source for c in student.cells if "answer" in c.metadata.get("tags", [])]
    assert answers[0] == ("# Replace ... with your number.\nhalf = ...\n"
                          "rc.exercises.check(half, 1.0, name='half')")
    assert answers[1].splitlines()[0] == "# Your answer here (exercise t-ex2)."
    assert "root = ..." in answers[1] and "name='root')" in answers[1]
    # an answer cell filled in by the teacher is blanked too
    nb = _synthetic()
    nb.cells[3].source = "half = 1.0  # TEACHER\nrc.exercises.check(half, 1.0)"
    blanked = student_notebook(nb)[0].cells[3].source
    assert "TEACHER" not in blanked and "half = ..." in blanked
    assert "rc.exercises.check(half, 1.0)" in blanked


def test_outputs_and_counts_cleared():
    nb = _synthetic()
    nb.cells[1].outputs = [nbformat.v4.new_output("stream", text="imported\n")]
    nb.cells[1].execution_count = 3
    student, _ = student_notebook(nb)
    for cell in student.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [] and cell.execution_count is None


def test_unterminated_solution_is_an_error():
    nb = _synthetic()
    del nb.cells[11]  # the solution-end of t-ex2, the last one
    with pytest.raises(ValueError, match="solution-start 't-ex2' has no matching solution-end"):
        student_notebook(nb)
    nb = _synthetic()
    del nb.cells[7]  # the solution-end of t-ex1: t-ex2 starts inside it
    with pytest.raises(ValueError, match="solution-start 't-ex2' inside solution 't-ex1'"):
        student_notebook(nb)


def test_synthetic_student_notebook_runs_to_the_end(tmp_path):
    student, _ = student_notebook(_synthetic())
    idx, err = _run_until(student, len(student.cells) - 1, tmp_path)
    assert err is None, f"cell {idx} failed: {err}"


# ------------------------------------------------------------------ the command
def _digest(folder):
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(folder.iterdir())
            if p.is_file()}


def test_assign_command_on_a_folder(tmp_path, capsys):
    src = tmp_path / "notebooks"
    src.mkdir()
    nbformat.write(_synthetic(), src / "01_test.ipynb")
    nbformat.write(_synthetic(), src / "TEMPLATE.ipynb")           # not a course notebook
    before = _digest(src)
    out = tmp_path / "student"
    assert main(["assign", "--out", str(out), "--notebooks", str(src)]) == 0
    assert _digest(src) == before                                   # originals untouched
    assert sorted(p.name for p in out.iterdir()) == ["01_test.ipynb"]
    assert "SECRET" not in (out / "01_test.ipynb").read_text()
    assert "3 solutions removed" in capsys.readouterr().out
    # a second run refuses to overwrite without --force (usage error, exit 2)
    assert main(["assign", "--out", str(out), "--notebooks", str(src)]) == 2
    assert "--force" in capsys.readouterr().err
    assert main(["assign", "--out", str(out), "--notebooks", str(src), "--force"]) == 0
    # writing into the notebooks folder itself is refused
    assert main(["assign", "--out", str(src), "--notebooks", str(src)]) == 2


# ------------------------------------------------------------------ the real notebooks
@pytest.mark.skipif(not REAL, reason="no course notebooks in notebooks/ yet")
def test_real_student_versions_have_no_solution_text(tmp_path):
    before = _digest(NB_DIR)
    out = tmp_path / "student"
    assert main(["assign", "--out", str(out)]) == 0
    assert _digest(NB_DIR) == before
    for path in REAL:
        original = nbformat.read(path, as_version=4)
        student = nbformat.read(out / path.name, as_version=4)
        text = _all_text(student)
        assert not SOLUTION_DIRECTIVE.search(text), path.name
        # whole lines: a solution's `beta = 0.8` must not leak, but `beta = 0.85` elsewhere
        # or the prompt's example `choice = "B"` inside a sentence are not leaks
        lines = {ln.strip() for ln in text.splitlines()}
        leaked = sorted(ln for ln in _solution_lines(original) if ln.strip() in lines)
        assert not leaked, f"{path.name}: solution lines survive: {leaked[:3]}"
        n_answers = sum("answer" in c.metadata.get("tags", []) for c in original.cells)
        assert sum("answer" in c.metadata.get("tags", []) for c in student.cells) == n_answers
        assert all(not c.get("outputs") for c in student.cells if c.cell_type == "code")


FULL_RUN = os.environ.get(
    "RELCOURSE_STUDENT_RUN", "all" if os.environ.get("CI", "").lower() == "true" else "first"
) == "all"


@pytest.mark.slow
@pytest.mark.parametrize("path", REAL, ids=[p.name for p in REAL])
def test_real_student_version_runs(path, tmp_path):
    """The student version runs from the top to the end: blank answers only print "not
    answered yet". Every notebook under CI=true or RELCOURSE_STUDENT_RUN=all (about 90 s);
    otherwise the first one only."""
    if path != REAL[0] and not FULL_RUN:
        pytest.skip("set RELCOURSE_STUDENT_RUN=all (or CI=true) to run every student notebook")
    student, _ = student_notebook(nbformat.read(path, as_version=4))
    first = _first_answer_index(student)
    idx, err = _run_until(student, len(student.cells) - 1, tmp_path)
    assert err is None or idx > first, (
        f"{path.name}: cell {idx}, before the first answer, failed: {err}")
    assert err is None, f"{path.name}: cell {idx} fails once the answers are blank: {err}"


# ------------------------------------------------------------------ failures write nothing
@pytest.mark.parametrize("bad, why", [
    ("not json {", r"NotJSONError: Notebook does not appear to be JSON"),
    ("[1, 2]", r"not a valid notebook \(AttributeError"),
    ('{"nbformat": 4, "nbformat_minor": 5, "metadata": {}}', r"missing an expected key: cells"),
    ('{"nbformat": 4, "nbformat_minor": 5, "metadata": {}, "cells": [{"cell_type": "markdown",'
     ' "metadata": {}, "source": 5}]}', r"ValidationError"),
    (b"\xff\xfe garbage", r"UnicodeDecodeError"),
])
def test_a_malformed_notebook_is_exit_1_and_nothing_is_written(bad, why, tmp_path, capsys):
    src = tmp_path / "notebooks"
    src.mkdir()
    nbformat.write(_synthetic(), src / "01_good.ipynb")
    (src / "02_bad.ipynb").write_bytes(bad if isinstance(bad, bytes) else bad.encode())
    out = tmp_path / "student"
    assert main(["assign", "--out", str(out), "--notebooks", str(src)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    assert err.startswith("relcourse assign: error: 02_bad.ipynb: not a valid notebook (")
    assert re.search(why, err) and err.rstrip().endswith("nothing was written"), err
    assert not out.exists()                      # not even the folder


def test_a_failure_leaves_earlier_student_versions_as_they_were(tmp_path, capsys):
    src = tmp_path / "notebooks"
    src.mkdir()
    nbformat.write(_synthetic(), src / "01_a.ipynb")
    nbformat.write(_synthetic(), src / "02_b.ipynb")
    out = tmp_path / "student"
    assert main(["assign", "--out", str(out), "--notebooks", str(src)]) == 0
    before = _digest(out)
    broken = _synthetic()
    del broken.cells[11]                         # t-ex2's solution-end: unterminated
    nbformat.write(broken, src / "02_b.ipynb")
    (src / "01_a.ipynb").write_text((src / "01_a.ipynb").read_text().replace("half", "HALF"))
    assert main(["assign", "--out", str(out), "--notebooks", str(src), "--force"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "02_b.ipynb, cell 9: {solution-start} 't-ex2' has no {solution-end}" in err
    assert _digest(out) == before                # 01_a.ipynb was not rewritten either


def test_a_write_error_half_way_leaves_no_partial_output(tmp_path, monkeypatch, capsys):
    src = tmp_path / "notebooks"
    src.mkdir()
    for name in ("01_a.ipynb", "02_b.ipynb", "03_c.ipynb"):
        nbformat.write(_synthetic(), src / name)
    calls = []
    real = nbformat.write

    def write_then_fail(nb, fp, *a, **kw):
        calls.append(fp)
        if len(calls) == 2:
            Path(fp).write_text('{"half": ')
            raise OSError(28, "No space left on device", str(fp))
        return real(nb, fp, *a, **kw)

    monkeypatch.setattr(nbformat, "write", write_then_fail)
    out = tmp_path / "new" / "student"
    assert main(["assign", "--out", str(out), "--notebooks", str(src)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "02_b.ipynb: No space left on device" in err, err
    assert not (tmp_path / "new").exists()       # the folders it created are gone again
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notebooks"]
