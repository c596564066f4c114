"""``relcourse assign --nbgrader`` on the real course notebooks (no nbgrader needed here).

The nbgrader metadata of every converted notebook is checked against the notebook's own
exercise cells, read here directly from the JSON (not through the course model): one
hidden test per checked exercise with the exercise's points, the open tasks manually
graded, every other cell read-only, the worked solutions inside the solution regions. The
real nbgrader runs in tests/test_nbgrader_roundtrip.py.
"""

import json
import re
from pathlib import Path

import pytest

from relcourse.cli import main

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"
COURSE = sorted(NOTEBOOKS.glob("[0-9][0-9]_*.ipynb"))


def _exercises(nb):
    """{label: (kind or None, points)} from the exercise directive cells."""
    out = {}
    for cell in nb["cells"]:
        src = "".join(cell["source"])
        if cell["cell_type"] == "markdown" and re.match(r"\s*(`{3,}|:{3,})\{exercise\}", src):
            label = re.search(r":label:\s*(\S+)", src).group(1)
            meta = cell["metadata"].get("relcourse", {})
            out[label] = (meta.get("kind"), meta.get("points", 1))
    return out


@pytest.fixture(scope="module")
def course(tmp_path_factory):
    target = tmp_path_factory.mktemp("nbgcourse") / "course"
    assert main(["assign", "--nbgrader", str(target), "--notebooks", str(NOTEBOOKS)]) == 0
    return target


def test_config_and_one_assignment_per_notebook(course):
    config = (course / "nbgrader_config.py").read_text(encoding="utf-8")
    assert 'course_id = "relcourse"' in config and "gradebook.db" in config
    compile(config, "nbgrader_config.py", "exec")
    made = sorted(p.name for p in (course / "source").iterdir())
    with_exercises = [p.stem for p in COURSE if _exercises(json.loads(p.read_text("utf-8")))]
    assert made == with_exercises and made
    for stem in made:
        assert [p.name for p in (course / "source" / stem).iterdir()] == [f"{stem}.ipynb"]


@pytest.mark.parametrize("path", COURSE, ids=[p.stem for p in COURSE])
def test_cells_points_and_solutions(course, path):
    original = json.loads(path.read_text(encoding="utf-8"))
    exercises = _exercises(original)
    if not exercises:
        pytest.skip("no exercises")
    nb = json.loads((course / "source" / path.stem / path.name).read_text(encoding="utf-8"))
    tests, manual, ids = {}, {}, []
    for cell in nb["cells"]:
        meta = cell["metadata"]["nbgrader"]            # every cell has nbgrader metadata
        ids.append(meta["grade_id"])
        src = "".join(cell["source"])
        assert "{solution-start}" not in src and "{solution-end}" not in src
        if meta["grade"] and not meta["solution"]:
            tests[meta["grade_id"].removesuffix("-test")] = meta["points"]
            assert meta["locked"]
            assert src.count("### BEGIN HIDDEN TESTS") == 1 and "is not ..." in src
        elif meta["solution"]:
            assert not meta["locked"]
            assert src.count("### BEGIN SOLUTION") == 1 and src.count("### END SOLUTION") == 1
            if meta["grade"]:
                label = meta["grade_id"].split("-answer")[0]
                manual[label] = manual.get(label, 0) + meta["points"]
        else:
            assert meta["locked"], src[:80]
    assert len(ids) == len(set(ids))                  # nbgrader needs unique grade ids
    want_tests = {k: p for k, (kind, p) in exercises.items() if kind != "open"}
    want_manual = {k: p for k, (kind, p) in exercises.items() if kind == "open"}
    assert tests == want_tests
    assert manual == want_manual
    # every line of every worked-solution code cell is inside a solution region
    solution_code = set()
    inside, label = False, None
    for cell in original["cells"]:
        src = "".join(cell["source"])
        if re.match(r"\s*`{3,}\{solution-start\}", src):
            inside = True
        elif re.match(r"\s*`{3,}\{solution-end\}", src):
            inside = False
        elif inside and cell["cell_type"] == "code":
            solution_code.update(line for line in src.splitlines()
                                 if line.strip() and not line.lstrip().startswith("#"))
    regions = "\n".join(
        "".join(c["source"]).split("### BEGIN SOLUTION", 1)[1]
        for c in nb["cells"] if c["metadata"]["nbgrader"]["solution"])
    assert solution_code and all(line in regions for line in solution_code)


def test_refuses_to_overwrite_without_force(course, capsys):
    assert main(["assign", "--nbgrader", str(course), "--notebooks", str(NOTEBOOKS)]) == 2
    assert "--force" in capsys.readouterr().err
    assert main(["assign", "--nbgrader", str(course), "--notebooks", str(NOTEBOOKS),
                 "--force"]) == 0
