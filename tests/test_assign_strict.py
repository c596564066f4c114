"""``relcourse assign`` is strict (issue 14 item 5): every malformed exercise structure is a
one-line error naming the notebook and the cell, exit 1, and nothing is written; student
versions drop solutions and rubric cells."""

import hashlib
from pathlib import Path

import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

from relcourse.cli import main, student_notebook

FIXTURE = Path(__file__).resolve().parent / "data" / "teach_course" / "01_teach_fixture.ipynb"


def _good():
    return new_notebook(cells=[
        new_markdown_cell("# T"),
        new_markdown_cell("```{exercise} One\n:label: s-ex1\nSay one.\n```"),
        new_code_cell("one = ...\nrc.exercises.check(one, 'rc2:AAAA', name='one')",
                      metadata={"tags": ["answer"]}),
        new_markdown_cell("```{solution-start} s-ex1\n```"),
        new_code_cell("# Worked solution\none = 1  # SECRET"),
        new_markdown_cell("```{solution-end}\n```"),
        new_markdown_cell("```{exercise} Say why\n:label: s-ex2\nWhy?\n```",
                          metadata={"relcourse": {"kind": "open", "points": 2}}),
        new_markdown_cell("Your answer.", metadata={"tags": ["answer"]}),
        new_markdown_cell("```{solution-start} s-ex2\n```"),
        new_markdown_cell("% Worked solution\nBecause SECRET."),
        new_markdown_cell("Rubric: SECRET-RUBRIC", metadata={"tags": ["rubric"]}),
        new_markdown_cell("```{solution-end}\n```"),
    ])


def _tree(folder):
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def _misspelt(nb):
    nb.cells[3].source = "```{solution-strat} s-ex1\n```"


def _unclosed(nb):
    del nb.cells[11]


def _no_label(nb):
    nb.cells[1].source = "```{exercise} One\nSay one.\n```"


def _bad_points(nb):
    nb.cells[6].metadata["relcourse"]["points"] = 0


def _unopened(nb):
    del nb.cells[3]


@pytest.mark.parametrize("mutate, cell, words", [
    (_misspelt, 3, "unknown directive {solution-strat} (did you mean {solution-start}?)"),
    (_unclosed, 8, "{solution-start} 's-ex2' has no {solution-end}"),
    (_no_label, 1, "the exercise 'One' has no :label:"),
    (_bad_points, 6, "metadata.relcourse points must be a positive integer; got 0"),
    (_unopened, 4, "{solution-end} without a {solution-start}"),
])
def test_a_malformed_notebook_stops_assign_before_anything_is_written(
        mutate, cell, words, tmp_path, capsys):
    src = tmp_path / "notebooks"
    src.mkdir()
    nbformat.write(_good(), src / "01_fine.ipynb")
    bad = _good()
    mutate(bad)
    nbformat.write(bad, src / "02_bad.ipynb")
    out, key = tmp_path / "student", tmp_path / "key"
    out.mkdir()
    (out / "keep.txt").write_text("the teacher's file")
    before = _tree(out)
    for flags in (["--out", str(out), "--force"], ["--key", str(key)]):
        assert main(["assign", *flags, "--notebooks", str(src)]) == 1
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "Traceback" not in err, err
        assert err.startswith(f"relcourse assign: error: 02_bad.ipynb, cell {cell}: {words}")
        assert err.rstrip().endswith("nothing was written"), err
    assert _tree(out) == before                    # 01_fine.ipynb was not written either
    assert not key.exists()


def test_the_student_version_drops_solutions_and_rubrics(tmp_path):
    src = tmp_path / "notebooks"
    src.mkdir()
    nbformat.write(_good(), src / "01_fine.ipynb")
    assert main(["assign", "--out", str(tmp_path / "s"), "--notebooks", str(src)]) == 0
    student = nbformat.read(tmp_path / "s" / "01_fine.ipynb", as_version=4)
    text = "\n".join(c.source for c in student.cells)
    assert "SECRET" not in text and "solution" not in text
    assert not any("rubric" in c.metadata.get("tags", []) for c in student.cells)
    # the exercises and the answer cells stay, in order
    assert [c.source.split("\n")[0] for c in student.cells] == [
        "# T", "```{exercise} One", "# Your answer here (exercise s-ex1).",
        "```{exercise} Say why", "Your answer."]


def test_every_check_kind_survives_in_the_answer_cell():
    nb = _good()
    nb.cells[2].source = ("# Pick one.\npick = 'B'\n"
                          "rc.exercises.check_choice(pick, 'rc2:BBBB', name='pick')\n"
                          "e = x + 1\nrc.exercises.check_symbolic(e, 'rc2:CCCC')\n"
                          "g = 3\nrc.exercises.check_prediction(g, 'rc2:DDDD', rtol=0.1)")
    src = student_notebook(nb)[0].cells[2].source
    assert src.splitlines() == [
        "# Pick one.", "pick = ...", "rc.exercises.check_choice(pick, 'rc2:BBBB', name='pick')",
        "e = ...", "rc.exercises.check_symbolic(e, 'rc2:CCCC')",
        "g = ...", "rc.exercises.check_prediction(g, 'rc2:DDDD', rtol=0.1)"]


def test_the_fixture_has_no_solution_or_rubric_text_in_its_student_version():
    student, counts = student_notebook(nbformat.read(FIXTURE, as_version=4))
    text = "\n".join(c.source for c in student.cells)
    assert "SECRET" not in text and "Worked solution" not in text
    assert counts["solutions"] == FIXTURE.read_text().count("{solution-start}")
