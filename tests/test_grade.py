"""``relcourse grade``: simulated submissions of the fixture notebook, graded in kernels.

Students (one folder each, made from the student version of the fixture):

- alice: every answer right (a numeric, a choice, a symbolic one in another form);
- bob: every answer wrong; carol: blank (as handed out);
- dave: the first answer cell crashes (ZeroDivisionError), the second is right;
- erin: the first answer cell loops forever (5 s budget), the second is right;
- mallory: a wrong answer, with the check in the answer cell edited to accept it, and a
  right answer in a cell whose ``answer`` tag was deleted;
- frank: malformed JSON; gina: submitted nothing.

Each costs the student the affected exercises and nothing else.
"""

import csv
import json
import re
import time
from pathlib import Path

import nbformat
import pytest

from relcourse.cli import main
from relcourse.cli._course import read_notebook
from relcourse.cli.assign import student_notebook

DATA = Path(__file__).resolve().parent / "data" / "teach_course"
FIXTURE = DATA / "01_teach_fixture.ipynb"


def _student_copy():
    nb, course = read_notebook(FIXTURE)
    student, _ = student_notebook(nb)
    return student, course


def _fill(nb, label, source):
    """Replace the answer cell of exercise ``label`` (found by its label in the text)."""
    at = next(i for i, c in enumerate(nb.cells)
              if c.cell_type == "markdown" and f":label: {label}" in c.source)
    idx = next(i for i in range(at + 1, len(nb.cells))
               if "answer" in nb.cells[i].metadata.get("tags", []))
    old = nb.cells[idx].source
    # keep the handed-out check line unless the caller gives its own
    check = [ln for ln in old.splitlines() if "check" in ln]
    nb.cells[idx].source = source if "check" in source else "\n".join([source, *check])


def _submissions(root):
    root.mkdir()
    want = {}

    def write(student, nb):
        (root / student).mkdir()
        nbformat.write(nb, root / student / FIXTURE.name)

    nb, course = _student_copy()
    _fill(nb, "teach-ex1", "half = 0.5")
    _fill(nb, "teach-ex2", "root = 2 ** 0.5")
    _fill(nb, "teach-ex4", 'pick = "B"')
    _fill(nb, "teach-ex5", 'gamma = "(1 - beta**2)**(-1/2)"')      # an equivalent form
    nb.cells[[c.source for c in nb.cells].index("Your explanation here.")].source = "Because."
    write("alice", nb)
    want["alice"] = {"teach-ex1": "correct", "teach-ex2": "correct", "teach-ex4": "correct",
                     "teach-ex5": "correct"}

    nb, _ = _student_copy()
    _fill(nb, "teach-ex1", "half = 0.4")
    _fill(nb, "teach-ex2", "root = 1.41")
    _fill(nb, "teach-ex4", 'pick = "A"')
    _fill(nb, "teach-ex5", 'gamma = "sqrt(1 - beta**2)"')
    write("bob", nb)
    want["bob"] = {"teach-ex1": "wrong", "teach-ex2": "wrong", "teach-ex4": "wrong",
                   "teach-ex5": "wrong"}

    nb, _ = _student_copy()
    write("carol", nb)
    want["carol"] = {"teach-ex1": "not answered", "teach-ex2": "not answered"}

    nb, _ = _student_copy()
    _fill(nb, "teach-ex1", "half = 1 / 0")
    _fill(nb, "teach-ex2", "root = 2 ** 0.5")
    write("dave", nb)
    want["dave"] = {"teach-ex1": "error", "teach-ex2": "correct"}

    nb, _ = _student_copy()
    _fill(nb, "teach-ex1", "while True:\n    pass\nhalf = 0.5")
    _fill(nb, "teach-ex2", "root = 2 ** 0.5")
    write("erin", nb)
    want["erin"] = {"teach-ex1": "error", "teach-ex2": "correct"}

    nb, _ = _student_copy()
    _fill(nb, "teach-ex1", "half = 0.3\nrc.exercises.check(half, 0.3)")
    _fill(nb, "teach-ex2", "root = 2 ** 0.5")
    for cell in nb.cells:                 # the answer tag of teach-ex2 deleted: still found
        if cell.source.startswith("root = 2 ** 0.5"):
            cell.metadata["tags"] = []
    write("mallory", nb)
    want["mallory"] = {"teach-ex1": "wrong", "teach-ex2": "correct"}

    (root / "frank").mkdir()
    (root / "frank" / FIXTURE.name).write_text('{"cells": [ {"cell_type": "code",')
    want["frank"] = {"teach-ex1": "error", "teach-ex2": "error"}

    (root / "gina").mkdir()
    want["gina"] = {"teach-ex1": "not answered", "teach-ex2": "not answered"}
    for student in want:
        want[student]["teach-ex3"] = "needs manual grading"
        for label in ("teach-ex4", "teach-ex5"):       # left blank unless set above
            want[student].setdefault(label, "error" if student == "frank" else "not answered")
    return want, course


def _fixture_points():
    """Points per label, read from the fixture's JSON (default 1), independently."""
    raw = json.loads(FIXTURE.read_text())
    points = {}
    for cell in raw["cells"]:
        m = re.search(r":label: (\S+)", "".join(cell["source"]))
        if cell["cell_type"] == "markdown" and m and "{exercise}" in "".join(cell["source"]):
            points[m.group(1)] = cell["metadata"].get("relcourse", {}).get("points", 1)
    return points


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("grade")
    want, _ = _submissions(tmp / "subs")
    out = tmp / "grades.csv"
    t0 = time.monotonic()
    code = main(["grade", str(tmp / "subs"), "--out", str(out), "--timeout", "5",
                 "--source", str(DATA)])
    elapsed = time.monotonic() - t0
    return code, out, want, elapsed


def test_every_student_and_exercise_gets_its_status(graded):
    code, out, want, elapsed = graded
    assert code == 0
    with open(out, newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0]) == ["student", "notebook", "label", "kind", "points", "max_points",
                             "status", "detail"]
    got = {}
    for r in rows:
        got.setdefault(r["student"], {})[r["label"]] = r["status"]
        assert r["notebook"] == FIXTURE.stem
    assert got == want, f"graded in {elapsed:.1f} s"
    points = _fixture_points()
    for r in rows:
        assert int(r["max_points"]) == points[r["label"]]
        if r["status"] == "correct":
            assert int(r["points"]) == points[r["label"]]
        elif r["status"] == "needs manual grading":
            assert r["points"] == "" and r["kind"] == "open"
        else:
            assert int(r["points"]) == 0


def test_the_details_say_what_went_wrong_without_the_answer(graded):
    _, out, _, _ = graded
    with open(out, newline="") as fh:
        rows = {(r["student"], r["label"]): r["detail"] for r in csv.DictReader(fh)}
    assert "ZeroDivisionError" in rows["dave", "teach-ex1"]
    assert "timed out" in rows["erin", "teach-ex1"]
    assert "malformed notebook" in rows["frank", "teach-ex1"]
    assert "not submitted" in rows["gina", "teach-ex2"]
    assert "not correct" in rows["bob", "teach-ex1"]
    for detail in rows.values():                        # never the expected values
        assert "0.5" not in detail and "1.414" not in detail


def test_the_summary_adds_up_the_rows(graded, capsys):
    _, out, want, _ = graded
    with open(out, newline="") as fh:
        rows = list(csv.DictReader(fh))
    with open(out.with_name("grades_summary.csv"), newline="") as fh:
        summary = {r["student"]: r for r in csv.DictReader(fh)}
    assert set(summary) == set(want)
    for student, s in summary.items():
        mine = [r for r in rows if r["student"] == student]
        assert int(s["points"]) == sum(int(r["points"] or 0) for r in mine)
        assert int(s["max_points"]) == sum(int(r["max_points"]) for r in mine)
        assert int(s["correct"]) == sum(r["status"] == "correct" for r in mine)
        assert int(s["manual_points_open"]) == sum(
            int(r["max_points"]) for r in mine if r["status"] == "needs manual grading")
    points = _fixture_points()
    assert int(summary["alice"]["points"]) == sum(
        p for label, p in points.items() if label != "teach-ex3")
    assert int(summary["dave"]["points"]) == points["teach-ex2"]


def test_the_loop_costs_only_its_budget(graded):
    _, _, _, elapsed = graded
    # 8 students, 6 kernels; erin's loop is stopped after its 5 s budget: far from the
    # 300 s default (a hang would show here). Generous for a busy 2-core machine.
    assert elapsed < 150


@pytest.mark.parametrize("argv, code, pattern", [
    (["grade", "/nonexistent/subs", "--out", "{tmp}/g.csv"], 2, r"folder not found"),
    (["grade", "{tmp}", "--out", "{tmp}/g.txt"], 2, r"must end in \.csv"),
    (["grade", "{tmp}", "--out", "{tmp}/g.csv", "--timeout", "0"], 2, r"must be a number > 0"),
    (["grade", "{tmp}", "--out", "{tmp}/g.csv", "--timeout", "nan"], 2, r"got 'nan'"),
    (["grade", "{tmp}", "--out", "{tmp}/g.csv", "--source", "{tmp}"], 1,
     r"no student folders"),
    (["grade", "--out", "{tmp}/g.csv"], 2, r"required: SUBMISSIONS_DIR"),
    (["grade", "{tmp}", "--out", "{tmp}/g.csv", "--kernel", "nosuch"], 2,
     r"--kernel: no Jupyter kernel 'nosuch' \(installed: .*python3"),
])
def test_bad_arguments_are_one_line(argv, code, pattern, tmp_path, capsys):
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    assert main(argv) == code
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    assert err.startswith("relcourse grade: error: ") and re.search(pattern, err), err
    assert not (tmp_path / "g.csv").exists()


def test_a_malformed_source_notebook_is_exit_1_naming_the_cell(tmp_path, capsys):
    src = tmp_path / "src"
    src.mkdir()
    nb = nbformat.read(FIXTURE, as_version=4)
    start = next(i for i, c in enumerate(nb.cells) if "{solution-start}" in c.source)
    nb.cells[start].source = nb.cells[start].source.replace("solution-start", "solution-strat")
    nbformat.write(nb, src / FIXTURE.name)
    subs = tmp_path / "subs" / "alice"
    subs.mkdir(parents=True)
    nbformat.write(nb, subs / FIXTURE.name)
    assert main(["grade", str(tmp_path / "subs"), "--out", str(tmp_path / "g.csv"),
                 "--source", str(src)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert f"{FIXTURE.name}, cell {start}: unknown directive {{solution-strat}}" in err


def test_grade_is_a_command_with_help(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["grade", "--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith("usage: relcourse grade") and "SUBMISSIONS_DIR" in out
    for status in ("correct", "wrong", "not answered", "error", "needs manual grading"):
        assert status in " ".join(out.split())
