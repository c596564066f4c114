"""The nbgrader round trip of ``relcourse assign --nbgrader``, with the real nbgrader.

``relcourse assign --nbgrader`` writes a course directory from a small fixture notebook,
``nbgrader generate_assignment`` releases it, simulated students submit correct, wrong,
mixed and blank answers, ``nbgrader autograde`` grades them, and the scores are read back
from nbgrader's gradebook. The expected answers are computed here from the physics (not
read from the notebook), the points from the fixture's exercise metadata.
"""

import json
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

DATA = Path(__file__).parent / "data"
FIXTURE = DATA / "nbg_course.ipynb"
STEM = "01_nbg_course"                     # course notebooks are NN_*.ipynb


def _nbgrader_or_skip():
    try:
        import nbgrader  # noqa: F401
    except ImportError:
        if os.environ.get("CI"):
            raise
        pytest.skip("nbgrader is not installed (pip install -e '.[teach]')")


def _nbgrader(course, *args, timeout=300):
    """Run the nbgrader CLI of this environment in ``course``; the completed process."""
    proc = subprocess.run(
        [sys.executable, "-m", "nbgrader", *args], cwd=course, capture_output=True,
        text=True, timeout=timeout, env={**os.environ, "PYTHONWARNINGS": "ignore"},
        check=False,
    )
    assert proc.returncode == 0, f"nbgrader {' '.join(args)} failed:\n{proc.stderr[-3000:]}"
    return proc


def _points(nb):
    """{exercise label: points} from the fixture's exercise metadata (default 1)."""
    out = {}
    for cell in nb["cells"]:
        src = "".join(cell["source"])
        if cell["cell_type"] == "markdown" and src.startswith("```{exercise}"):
            label = src.split(":label:", 1)[1].split()[0]
            out[label] = cell["metadata"].get("relcourse", {}).get("points", 1)
    return out


def _answer(nb, label, value):
    """Fill in the answer cell of exercise ``label`` (``name = ...`` -> ``name = value``;
    a markdown answer: ``value`` appended)."""
    for cell in nb["cells"]:
        meta = cell["metadata"].get("nbgrader", {})
        if meta.get("grade_id") == f"{label}-answer":
            src = "".join(cell["source"])
            if cell["cell_type"] == "markdown":
                cell["source"] = src.rstrip() + "\n\n" + value
                return
            assert src.count(" = ...") == 1, src
            cell["source"] = src.replace(" = ...", f" = {value!r}")
            return
    raise AssertionError(f"no answer cell for {label}")


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    """The course directory after generate_assignment and autograde of four students."""
    _nbgrader_or_skip()
    from relcourse.cli import main

    tmp = tmp_path_factory.mktemp("nbg")
    notebooks = tmp / "notebooks"
    notebooks.mkdir()
    shutil.copy(FIXTURE, notebooks / f"{STEM}.ipynb")
    course = tmp / "course"
    assert main(["assign", "--nbgrader", str(course), "--notebooks", str(notebooks)]) == 0
    assert (course / "nbgrader_config.py").is_file()
    assert (course / "source" / STEM / f"{STEM}.ipynb").is_file()
    _nbgrader(course, "generate_assignment", STEM, "--force")
    release = course / "release" / STEM / f"{STEM}.ipynb"
    released = json.loads(release.read_text(encoding="utf-8"))

    gamma = 1 / math.sqrt(1 - 0.6**2)              # beta = 0.6
    doppler = math.sqrt((1 + 0.6) / (1 - 0.6))
    essay = "Light from the far end left earlier, so the photo mixes emission times."
    students = {       # nbg-ex3: a rod photographed side-on shows L/gamma (choice B)
        "correct": {"nbg-ex1": gamma, "nbg-ex2": doppler, "nbg-ex3": "B", "nbg-ex4": essay},
        "wrong": {"nbg-ex1": gamma * 1.1, "nbg-ex2": 1 / doppler, "nbg-ex3": "A",
                  "nbg-ex4": "It does."},
        "mixed": {"nbg-ex1": gamma},                 # the others left blank
        "blank": {},
    }
    for student, answers in students.items():
        nb = json.loads(json.dumps(released))
        for label, value in answers.items():
            _answer(nb, label, value)
        folder = course / "submitted" / student / STEM
        folder.mkdir(parents=True)
        (folder / f"{STEM}.ipynb").write_text(json.dumps(nb), encoding="utf-8")
    _nbgrader(course, "autograde", STEM, "--force")

    scores = subprocess.run(          # the gradebook, read in a child (sqlalchemy warnings)
        [sys.executable, "-c", _READ_GRADEBOOK, str(course / "gradebook.db"), STEM],
        capture_output=True, text=True, check=True, timeout=120,
        env={**os.environ, "PYTHONWARNINGS": "ignore"},
    )
    return {
        "course": course, "released": released, "release_text": release.read_text("utf-8"),
        "scores": json.loads(scores.stdout), "points": _points(json.loads(
            FIXTURE.read_text(encoding="utf-8"))),
        "students": students,
    }


_READ_GRADEBOOK = """
import json, sys
from nbgrader.api import Gradebook
db, assignment = sys.argv[1:]
out = {}
with Gradebook("sqlite:///" + db, course_id="relcourse") as gb:
    for student in gb.students:
        sub = gb.find_submission(assignment, student.id)
        nb = sub.notebooks[0]
        out[student.id] = {"total": sub.score, "max": sub.max_score,
                           "grades": {g.name: [g.score, g.max_score, g.needs_manual_grade]
                                      for g in nb.grades}}
print(json.dumps(out))
"""


def test_scores_correct_full_wrong_and_blank_zero(graded):
    points, scores = graded["points"], graded["scores"]
    assert set(scores) == set(graded["students"])
    assert points == {"nbg-ex1": 1, "nbg-ex2": 2, "nbg-ex3": 1, "nbg-ex4": 2}  # metadata
    checked = ("nbg-ex1", "nbg-ex2", "nbg-ex3")
    for student, answers in graded["students"].items():
        got = scores[student]
        assert got["max"] == sum(points.values()), student
        for label in checked:
            score, max_score, manual = got["grades"][f"{label}-test"]
            assert max_score == points[label] and not manual
            right = label in answers and student != "wrong"
            assert score == (points[label] if right else 0), (student, label, got)
        # the open task: graded by hand when answered; a blank one scores 0 automatically
        score, max_score, manual = got["grades"]["nbg-ex4-answer"]
        assert max_score == points["nbg-ex4"]
        assert manual == ("nbg-ex4" in answers), (student, got)
        assert not score
    assert scores["correct"]["total"] == sum(points[k] for k in checked)
    assert scores["wrong"]["total"] == 0
    assert scores["blank"]["total"] == 0
    assert scores["mixed"]["total"] == points["nbg-ex1"]


def test_released_notebook_has_no_solution_token_or_hidden_test(graded):
    text = graded["release_text"]
    for secret in ("SOLUTION-CODE-ONE", "SOLUTION-CODE-TWO", "SOLUTION-TEXT-ONE",
                   "SOLUTION-CODE-THREE", "RUBRIC-TEXT-FOUR", "SOLUTION-TEXT-FOUR", "Rubric",
                   "check_choice",
                   "rc1:", "rc2:", "BEGIN HIDDEN TESTS", "BEGIN SOLUTION", "exercises.check",
                   "np.sqrt", "Worked solution", "solution-start"):
        assert secret not in text, secret
    source = json.loads(FIXTURE.read_text(encoding="utf-8"))
    tokens = [w.strip('"') for c in source["cells"] for w in "".join(c["source"]).split()
              if "rc1:" in w or "rc2:" in w]
    assert tokens                                  # the fixture has tokens to hide
    answers = [c for c in graded["released"]["cells"]
               if c["metadata"].get("nbgrader", {}).get("solution")]
    assert ["".join(c["source"]).strip().splitlines()[-1] for c in answers] == [
        "gamma = ...", "doppler = ...", "choice = ...", "Write your answer here."]
    for cell in graded["released"]["cells"]:       # everything else is read-only
        meta = cell["metadata"].get("nbgrader", {})
        assert meta.get("solution") or meta.get("locked"), cell["source"]
