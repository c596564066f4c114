"""Time the nbgrader route on the whole course: generate_assignment + autograde.

Run: ``python benchmarks/bench_nbgrader.py`` (needs the ``teach`` extra; several minutes:
autograde runs every course notebook in a fresh kernel). It writes the nbgrader course
with ``relcourse assign --nbgrader`` into a temporary folder, releases every assignment
(``nbgrader generate_assignment``), submits each released notebook with the *correct*
answers (the worked solutions' code put into the answer cells, as a student who solved
everything would), autogrades it (``nbgrader autograde``), and prints the wall times, the
scores (each should be full marks) and the machine (cores, load average). The numbers are
measured here and now; nothing is asserted.

Options: ``--only 04,05`` (a subset of notebooks, by number), ``--notebooks DIR`` (another
copy of the course), ``--keep DIR`` (keep the course directory there), ``--json FILE`` (also
write the results as JSON).
"""

import argparse
import json
import os
import platform
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def nbgrader(course, *args):
    """Run the nbgrader CLI in ``course``; its wall time (s)."""
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "nbgrader", *args], cwd=course,
                          capture_output=True, text=True, check=False,
                          env={**os.environ, "PYTHONWARNINGS": "ignore"})
    if proc.returncode:
        sys.exit(f"nbgrader {' '.join(args)} failed:\n{proc.stderr[-3000:]}")
    return time.perf_counter() - t0


def correct_submission(source, released):
    """The released notebook with every autograded answer cell as in the source (the
    worked solution's code, the solution markers dropped): a student who solved it all."""
    by_id = {c["metadata"].get("nbgrader", {}).get("grade_id"): c for c in source["cells"]}
    sub = json.loads(json.dumps(released))
    for cell in sub["cells"]:
        meta = cell["metadata"].get("nbgrader", {})
        if meta.get("solution") and not meta.get("grade"):
            src = "".join(by_id[meta["grade_id"]]["source"])
            cell["source"] = re.sub(r"^\s*### (BEGIN|END) SOLUTION\s*$\n?", "", src, flags=re.M)
    return sub


def scores(course, assignments):
    code = """
import json, sys
from nbgrader.api import Gradebook
out = {}
with Gradebook("sqlite:///" + sys.argv[1], course_id="relcourse") as gb:
    for a in sys.argv[2:]:
        s = gb.find_submission(a, "solver")
        out[a] = [s.score, s.max_score]
print(json.dumps(out))
"""
    proc = subprocess.run([sys.executable, "-c", code, str(course / "gradebook.db"),
                           *assignments], capture_output=True, text=True, check=True,
                          env={**os.environ, "PYTHONWARNINGS": "ignore"})
    return json.loads(proc.stdout)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--only", default=None, help="comma-separated notebook numbers, e.g. 04,05")
    p.add_argument("--notebooks", default=str(ROOT / "notebooks"), metavar="DIR",
                   help="the course notebooks (default: the repository's)")
    p.add_argument("--keep", default=None, metavar="DIR", help="write the course here")
    p.add_argument("--json", default=None, metavar="FILE")
    args = p.parse_args(argv)

    from relcourse.cli import main as relcourse

    work = Path(args.keep) if args.keep else Path(tempfile.mkdtemp(prefix="bench-nbg-"))
    notebooks = Path(args.notebooks)
    if args.only:
        keep = {f"{int(n):02d}" for n in args.only.split(",")}
        sub = work / "notebooks"
        sub.mkdir(parents=True, exist_ok=True)
        for nb in sorted(notebooks.glob("[0-9][0-9]_*.ipynb")):
            if nb.name[:2] in keep:
                (sub / nb.name).write_bytes(nb.read_bytes())
        notebooks = sub
    course = work / "course"
    t0 = time.perf_counter()
    relcourse(["assign", "--nbgrader", str(course), "--notebooks", str(notebooks), "--force"])
    t_assign = time.perf_counter() - t0
    assignments = sorted(p.name for p in (course / "source").iterdir())

    gen = {a: nbgrader(course, "generate_assignment", a, "--force") for a in assignments}
    t_generate = sum(gen.values())
    for a in assignments:
        source = json.loads((course / "source" / a / f"{a}.ipynb").read_text("utf-8"))
        released = json.loads((course / "release" / a / f"{a}.ipynb").read_text("utf-8"))
        folder = course / "submitted" / "solver" / a
        folder.mkdir(parents=True, exist_ok=True)
        (folder / f"{a}.ipynb").write_text(json.dumps(correct_submission(source, released)),
                                           encoding="utf-8")
    per = {}
    for a in assignments:                 # one autograde per assignment: per-notebook times
        per[a] = nbgrader(course, "autograde", a, "--force")
    got = scores(course, assignments)

    load = os.getloadavg()
    res = {
        "machine": {"nproc": os.cpu_count(), "loadavg_at_end": [round(x, 2) for x in load],
                    "python": platform.python_version(), "platform": platform.platform()},
        "notebooks": len(assignments),
        "assign_s": round(t_assign, 2),
        "generate_assignment_s": {a: round(t, 2) for a, t in gen.items()},
        "generate_assignment_total_s": round(t_generate, 2),
        "autograde_s": {a: round(t, 2) for a, t in per.items()},
        "autograde_total_s": round(sum(per.values()), 2),
        "scores": got,
    }
    print(f"machine: {res['machine']['nproc']} cores, load average {load[0]:.2f} "
          f"{load[1]:.2f} {load[2]:.2f} (at the end), Python {res['machine']['python']}")
    print(f"relcourse assign --nbgrader ({len(assignments)} notebooks): {t_assign:.1f} s")
    for a, t in per.items():
        score, max_score = got[a]
        print(f"  {a}: generate_assignment {gen[a]:5.1f} s, autograde {t:6.1f} s, "
              f"score {score:g} / {max_score:g}")
    print(f"nbgrader generate_assignment, all: {t_generate:.1f} s")
    print(f"nbgrader autograde, all ({len(assignments)} submissions): "
          f"{res['autograde_total_s']:.1f} s; generate + autograde: "
          f"{t_generate + res['autograde_total_s']:.1f} s")
    if args.json:
        Path(args.json).write_text(json.dumps(res, indent=2), encoding="utf-8")
    return res


if __name__ == "__main__":
    main()
