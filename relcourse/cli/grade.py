r"""``relcourse grade``: grade submitted student notebooks without nbgrader.

.. code-block:: text

    relcourse grade SUBMISSIONS_DIR --out grades.csv [--timeout S] [--source DIR]

``SUBMISSIONS_DIR`` holds one folder per student, each with that student's notebooks under
the course's names: ``SUBMISSIONS_DIR/<student>/<notebook>.ipynb``. Every submitted notebook
is run from the top in a fresh Jupyter kernel of its own (nbclient; never in this process),
with the exercises' checks taken from the teacher's *source* notebook (``--source``, default
the course's ``notebooks/``), not from the submission: after each exercise's answer cell a
hidden cell is inserted that evaluates the student's answer and calls the source notebook's
check on it (the same token, tolerance and options), and prints one JSON status line. So a
student who edits or deletes the check in the answer cell changes nothing.

Statuses (:data:`STATUSES`): ``correct`` (full points), ``wrong`` (the check rejected the
answer; the detail is its hint, never the expected value), ``not answered`` (the answer is
still ``...``, or the notebook is missing), ``error`` (the answer could not be evaluated: a
crash or a timeout in the answer cell, an undefined name, a malformed notebook, a dead
kernel; the detail says which) and ``needs manual grading`` (an open task: its points are
left blank for the teacher, with the rubric in the answer key, ``relcourse assign --key``).

A notebook that crashes, loops or is not valid JSON costs that student only the affected
exercises: execution continues after an error (the failing cell's exercise is an error, the
next ones are graded), and ``--timeout`` is the budget of each notebook: the cell running
when it is spent is interrupted (its exercise: error), each later cell gets a grace of
:data:`GRACE` s, and the notebook is abandoned at twice the budget plus a minute (its
remaining exercises: error). A kernel that dies ends that notebook (remaining exercises:
error); the other notebooks and students are graded as usual.

Writes ``--out`` (one row per student and exercise: student, notebook, label, kind, points,
max_points, status, detail) and, next to it, ``<out stem>_summary.csv`` (one row per
student: points, max_points, manual_points_open, and the count of each status); prints the
summary. Both files are written atomically, only when every notebook was graded.

Limits: the student's code runs in the kernel, so it can do anything the kernel's user can,
including replacing the library's check functions before the hidden cell runs; run grading
in a container or as an unprivileged user for untrusted submissions (or use nbgrader, which
has the same property). Student notebooks run in an empty temporary folder.
"""

__all__ = ["GRACE", "STATUSES", "add_parser", "grade_notebook", "hidden_check", "run"]

import csv
import json
import time
from pathlib import Path

from ._args import CLIError, Number, OutputFile, atomic_outputs, course_notebooks, find_dir
from ._course import CHECK_KINDS, CourseError, directives, read_notebook

#: Every status a graded exercise can have.
STATUSES = ("correct", "wrong", "not answered", "error", "needs manual grading")
#: Seconds each cell gets once a notebook's time budget is spent.
GRACE = 5.0
_HIDDEN_TIMEOUT = 20.0           # seconds for one hidden check cell
_PREAMBLE_TIMEOUT = 300.0        # seconds for importing relcourse before the clock starts
_PREAMBLE = "import relcourse\nimport relcourse.exercises\nimport relcourse.plotting"
_MARK = "RELCOURSE-GRADE "
_META = "relcourse_grade"


def add_parser(sub):
    """Register ``relcourse grade`` on the subparsers ``sub``."""
    grade = sub.add_parser(
        "grade", help="grade student notebooks (one folder per student) into a CSV file",
        description="Run every submitted notebook SUBMISSIONS_DIR/<student>/<notebook>.ipynb "
        "in a fresh kernel, check each exercise with the check of the teacher's source "
        "notebook, and write one CSV row per student and exercise (status correct, wrong, "
        "not answered, error or needs manual grading) plus <out>_summary.csv.",
    )
    grade.add_argument("submissions", metavar="SUBMISSIONS_DIR",
                       help="a folder with one folder of notebooks per student")
    grade.add_argument("--out", required=True, metavar="FILE", type=OutputFile((".csv",)),
                       help="the grades (.csv); the summary goes next to it")
    grade.add_argument("--timeout", metavar="S", default=300.0,
                       type=Number(0.0, 86400.0, lo_open=True, unit="s"),
                       help="time budget of each notebook in seconds (default 300)")
    grade.add_argument("--source", metavar="DIR", default=None,
                       help="the teacher's notebooks with the checks (default: ./notebooks "
                       "or the repository's)")
    grade.add_argument("--kernel", metavar="NAME", default="python3",
                       help="the Jupyter kernel to run the notebooks with (default python3)")
    grade.set_defaults(func=run)
    return grade


# --------------------------------------------------------------------------- one notebook
def hidden_check(label, check):
    """The source of the hidden cell that grades one check call (a `Check` of the model).

    It evaluates the answer expression in the student's namespace, calls the source
    notebook's check with the source's own arguments, and prints one line
    ``RELCOURSE-GRADE {"label": ..., "status": ..., "detail": ...}``.
    """
    func = check.func
    if func not in CHECK_KINDS:                  # the model only knows these
        raise ValueError(f"not a check function: {func!r}")
    answer, rest = check.answer, check.rest
    return f'''\
def __relcourse_grade():
    import contextlib as _cl
    import io as _io
    import json as _json

    import relcourse as rc
    import relcourse.exercises as _ex
    out = {{"label": {label!r}, "status": "error", "detail": ""}}
    try:
        _answer = ({answer})
    except BaseException as _err:
        out["detail"] = f"{{type(_err).__name__}}: {{_err}}"
    else:
        if _answer is Ellipsis:
            out["status"] = "not answered"
        else:
            try:
                with _cl.redirect_stdout(_io.StringIO()):
                    _ex.{func}(_answer, {rest})
                out["status"] = "correct"
            except _ex.WrongAnswer as _err:
                out.update(status="wrong", detail=" ".join(str(_err).split()))
            except BaseException as _err:
                out["detail"] = f"{{type(_err).__name__}}: {{_err}}"
    print({_MARK!r} + _json.dumps(out), flush=True)


__relcourse_grade()
del __relcourse_grade'''


def _labels(nb):
    """``{label: (last cell of its section, answer cells)}`` of a (possibly edited)
    submission; a section ends before the next exercise (or at the notebook's end)."""
    found, current = {}, None
    for idx, cell in enumerate(nb.cells):
        if cell.get("cell_type") == "markdown":
            try:
                ds = directives(cell.source)
            except CourseError:
                ds = []
            for name, _arg, options, _body in ds:
                if name == "exercise" and options.get("label"):
                    current = options["label"].strip()
                    found.setdefault(current, [idx, []])
        if current is not None:
            found[current][0] = idx
            if "answer" in cell.get("metadata", {}).get("tags", []):
                found[current][1].append(idx)
    return found


def _errors(cell):
    for out in cell.get("outputs", []):
        if out.get("output_type") == "error":
            return f"{out.get('ename', 'Error')}: {out.get('evalue', '')}".strip()
    return None


def _rows(course, status, detail):
    return {ex.label: {"status": "needs manual grading" if not ex.graded else status,
                       "detail": detail} for ex in course.exercises}


def grade_notebook(path, course, *, timeout=300.0, kernel_name="python3"):
    """Grade one submitted notebook: ``{label: {"status": ..., "detail": ...}}``.

    ``course`` is the `CourseNotebook` of the teacher's source notebook (its checks are
    the ones run). Never raises for a bad submission: a malformed notebook, a crash, a
    timeout or a dead kernel become statuses (see the module's notes).
    """
    import subprocess
    import tempfile
    import warnings

    import nbformat
    from nbclient import NotebookClient
    from nbclient.exceptions import CellExecutionError, CellTimeoutError, DeadKernelError

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            nb = nbformat.read(path, as_version=4)
            nbformat.validate(nb)
    except Exception as err:
        first = (str(err).strip().splitlines() or [""])[0][:200]
        return _rows(course, "error", f"malformed notebook ({type(err).__name__}: {first})")
    result = {}
    where = _labels(nb)
    inserts = {}                                   # cell index -> hidden cells after it
    for ex in course.exercises:
        if not ex.graded:
            result[ex.label] = {"status": "needs manual grading",
                                "detail": "open task: grade it with the rubric of the key"}
            continue
        if ex.label not in where:
            result[ex.label] = {"status": "error",
                                "detail": "the exercise is missing from the submission"}
            continue
        end, answers = where[ex.label]
        after = answers[-1] if answers else end     # tags removed: at the section's end
        for k, check in enumerate(ex.checks):
            cell = nbformat.v4.new_code_cell(hidden_check(ex.label, check))
            cell.metadata[_META] = {"label": ex.label, "check": k}
            cell.pop("id", None)
            inserts.setdefault(after, []).append(cell)
    cells = []
    for idx, cell in enumerate(nb.cells):
        if cell.get("cell_type") == "code":
            cell.outputs, cell.execution_count = [], None
        cells.append(cell)
        cells.extend(inserts.get(idx, []))
    nb.cells = cells

    budget = float(timeout)
    state = {"deadline": None, "given": None}

    def cell_timeout(cell):
        if _META in cell.get("metadata", {}):
            return _HIDDEN_TIMEOUT
        if state["deadline"] is None:                    # the preamble
            return _PREAMBLE_TIMEOUT
        left = state["deadline"] - time.monotonic()
        state["given"] = max(left, GRACE)
        return state["given"]

    died = None
    with tempfile.TemporaryDirectory(prefix="relcourse-grade-") as tmp:
        client = NotebookClient(nb, timeout_func=cell_timeout, kernel_name=kernel_name,
                                allow_errors=True, interrupt_on_timeout=True,
                                error_on_timeout={"ename": "TimeoutError", "evalue": (
                                    "interrupted: the notebook's time budget is spent"),
                                    "traceback": []},
                                resources={"metadata": {"path": tmp}})
        try:
            with client.setup_kernel(stderr=subprocess.DEVNULL):   # ipykernel's noise
                # the library's import is the grader's overhead, not the student's time
                client.execute_cell(nbformat.v4.new_code_cell(_PREAMBLE), 0)
                state["deadline"] = time.monotonic() + budget
                hard = state["deadline"] + budget + 60.0
                for idx, cell in enumerate(nb.cells):
                    if cell.cell_type != "code":
                        continue
                    if time.monotonic() > hard:
                        died = f"abandoned after {2 * budget + 60:g} s (--timeout {budget:g})"
                        break
                    t0, state["given"] = time.monotonic(), None
                    try:
                        client.execute_cell(cell, idx)
                        if (state["given"] is not None
                                and time.monotonic() - t0 >= state["given"]):
                            cell.setdefault("outputs", []).append(nbformat.v4.new_output(
                                "error", ename="TimeoutError", traceback=[],
                                evalue="interrupted: the notebook's time budget is spent"))
                    except (CellExecutionError, CellTimeoutError) as err:
                        cell.setdefault("outputs", []).append(nbformat.v4.new_output(
                            "error", ename=type(err).__name__, evalue=str(err)[:200],
                            traceback=[]))
                    except DeadKernelError:
                        died = f"the kernel died in cell {idx}"
                        break
        except DeadKernelError:
            died = died or "the kernel died"
        except RuntimeError as err:               # e.g. the kernel would not start
            if state["deadline"] is None:
                return _rows(course, "error", f"could not start kernel {kernel_name!r}: "
                             f"{(str(err).splitlines() or [''])[0][:200]}")
            died = died or f"{type(err).__name__}: {err}"
    # collect the hidden cells' verdicts
    order = {"correct": 0, "not answered": 1, "wrong": 2, "error": 3}
    for idx, cell in enumerate(nb.cells):
        meta = cell.get("metadata", {}).get(_META)
        if meta is None:
            continue
        label = meta["label"]
        verdict = None
        for out in cell.get("outputs", []):
            if out.get("output_type") == "stream" and out.get("name") == "stdout":
                for line in out.get("text", "").splitlines():
                    if line.startswith(_MARK):
                        try:
                            verdict = json.loads(line[len(_MARK):])
                        except ValueError:
                            verdict = None
        if verdict is None or verdict.get("label") != label:
            verdict = {"status": "error", "detail": died or _errors(cell)
                       or "the check did not run"}
        elif verdict["status"] == "error":
            verdict["detail"] = _cause(nb, idx) or verdict["detail"]
        prev = result.get(label)
        if prev is None or order[verdict["status"]] > order[prev["status"]]:
            result[label] = {"status": verdict["status"], "detail": verdict.get("detail", "")}
    for ex in course.exercises:
        result.setdefault(ex.label, {"status": "error",
                                     "detail": died or "the check did not run"})
    return result


def _cause(nb, idx):
    """The error (or interruption) in the exercise's answer cells, if any."""
    # the hidden cells shifted the indices: find the answer cells by their tag before idx
    for j in range(idx - 1, -1, -1):
        cell = nb.cells[j]
        if _META in cell.get("metadata", {}):
            continue
        if "answer" not in cell.get("metadata", {}).get("tags", []):
            break
        err = _errors(cell)
        if err:
            if err.startswith(("KeyboardInterrupt", "TimeoutError")):
                n = j - sum(_META in c.get("metadata", {}) for c in nb.cells[:j])
                return f"timed out in cell {n} (interrupted; --timeout budget spent)"
            return f"{err} (in the answer cell)"
    return None


# --------------------------------------------------------------------------- the command
def _students(folder):
    try:
        entries = sorted(p for p in folder.iterdir()
                         if p.is_dir() and not p.name.startswith((".", "_")))
    except OSError as err:
        raise CLIError(f"cannot read {folder}: {err.strerror or err}", code=1) from None
    return entries


def _check_kernel(name):
    from jupyter_client.kernelspec import KernelSpecManager, NoSuchKernel

    try:
        KernelSpecManager().get_kernel_spec(name)
    except NoSuchKernel:
        names = sorted(KernelSpecManager().find_kernel_specs())
        raise CLIError(f"--kernel: no Jupyter kernel {name!r} (installed: "
                       f"{', '.join(names) or 'none'})", code=2) from None


def run(args):
    """Run ``relcourse grade`` (see ``relcourse grade --help``)."""
    import sys

    folder = Path(args.submissions).expanduser()
    if not folder.is_dir():
        raise CLIError(f"SUBMISSIONS_DIR: folder not found: {folder}", code=2)
    _check_kernel(args.kernel)
    source = find_dir("notebooks", args.source)
    students = _students(folder)
    if not students:
        raise CLIError(f"no student folders in {folder} (expected "
                       "SUBMISSIONS_DIR/<student>/<notebook>.ipynb)", code=1)
    known = {p.name: p for p in course_notebooks(source)}
    submitted = sorted({p.name for s in students for p in s.glob("*.ipynb")})
    graded = [n for n in submitted if n in known]
    for name in submitted:
        if name not in known:
            print(f"relcourse grade: warning: {name} is not a notebook of {source}; "
                  "not graded", file=sys.stderr)
    if not graded:
        raise CLIError(f"no submitted notebook matches a notebook of {source} (expected "
                       "e.g. " + (next(iter(known), "01_name.ipynb")) + ")", code=1)
    courses = {}
    for name in graded:
        try:
            courses[name] = read_notebook(known[name])[1]
        except CourseError as err:
            raise CLIError(f"--source: {err}", code=1) from None
    rows, t0 = [], time.monotonic()
    for student in students:
        for name in graded:
            course = courses[name]
            path = student / name
            if not path.is_file():
                result = _rows(course, "not answered", "notebook not submitted")
            else:
                t1 = time.monotonic()
                result = grade_notebook(path, course, timeout=args.timeout,
                                        kernel_name=args.kernel)
                print(f"relcourse grade: {student.name}/{name}: graded in "
                      f"{time.monotonic() - t1:.1f} s")
            for ex in course.exercises:
                r = result[ex.label]
                points = ("" if r["status"] == "needs manual grading" else
                          ex.points if r["status"] == "correct" else 0)
                rows.append({"student": student.name, "notebook": Path(name).stem,
                             "label": ex.label, "kind": ex.kind, "points": points,
                             "max_points": ex.points, "status": r["status"],
                             "detail": r["detail"]})
    summary = _summary(rows)
    out = Path(args.out)
    summary_path = out.with_name(out.stem + "_summary.csv")
    with atomic_outputs([out, summary_path]) as (tmp, tmp_summary):
        _write_csv(tmp, rows)
        _write_csv(tmp_summary, summary)
    width = max(len(s["student"]) for s in summary)
    for s in summary:
        manual = (f", {s['manual_points_open']} to grade by hand"
                  if s["manual_points_open"] else "")
        print(f"relcourse grade: {s['student']:<{width}}  {s['points']}/{s['max_points']}"
              f"  ({s['correct']} correct, {s['wrong']} wrong, {s['not_answered']} not "
              f"answered, {s['error']} errors{manual})")
    print(f"relcourse grade: wrote {out} ({len(rows)} rows) and {summary_path} "
          f"({len(summary)} students) in {time.monotonic() - t0:.1f} s")
    return 0


def _summary(rows):
    by = {}
    for r in rows:
        s = by.setdefault(r["student"], {
            "student": r["student"], "points": 0, "max_points": 0, "manual_points_open": 0,
            "correct": 0, "wrong": 0, "not_answered": 0, "error": 0,
            "needs_manual_grading": 0})
        s["max_points"] += r["max_points"]
        if r["status"] == "needs manual grading":
            s["manual_points_open"] += r["max_points"]
        else:
            s["points"] += r["points"]
        s[r["status"].replace(" ", "_")] += 1
    return list(by.values())


def _write_csv(path, rows):
    with open(path, "w", newline="", encoding="utf-8") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
