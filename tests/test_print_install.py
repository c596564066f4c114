"""The student install: ``pip install .`` brings what running the course needs, nothing more.

- The base requirements (``[project.dependencies]``) hold no test, book, teaching or lint
  tool: none of the names in the ``test``, ``book`` and ``dev`` extras (other than the
  ``video`` ones, which ``relcourse render`` uses) nor a known tool name.
- Every module the course notebooks import (read from the notebooks) is a base dependency
  or the standard library or relcourse itself.
- The README's student line installs the package without extras, the developer line and
  ``.ci/run`` install ``.[dev]``, and the "For teachers" section names the ``teach`` and
  ``book`` extras.
- ``relcourse`` imports what the extras provide only inside the command that needs it: the
  command line and ``relcourse --help`` load none of them, and a command run without its
  extra stops with one line naming it (``pip install "relcourse[book]"``).
"""

import ast
import json
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

ROOT = Path(__file__).resolve().parents[1]
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
SMALL = ROOT / "tests" / "data" / "print_small.ipynb"

# Tools a student never needs to run the course (tests, docs, packaging, linting, grading).
TOOLS = {"pytest", "hypothesis", "nbval", "ruff", "import-linter", "jupyter-book", "sphinx",
         "sphinx-exercise", "sphinx-togglebutton", "sphinx-mathjax-offline",
         "sphinxcontrib-bibtex", "playwright", "pypdf", "hatchling", "nbgrader", "scipy",
         "mypy", "black", "flake8", "coverage", "pytest-cov"}


def _names(reqs):
    return {canonicalize_name(Requirement(r).name) for r in reqs}


def _extra(name):
    return [r for r in PROJECT["optional-dependencies"].get(name, [])
            if not Requirement(r).name.startswith("relcourse")]


def test_base_install_has_no_test_book_or_lint_tools():
    base = _names(PROJECT["dependencies"])
    extras = set()
    for name in PROJECT["optional-dependencies"]:
        if name != "video":
            extras |= _names(_extra(name))
    assert not base & extras, sorted(base & extras)
    assert not base & {canonicalize_name(t) for t in TOOLS}, sorted(base & TOOLS)


def test_extras_hold_the_tools():
    test, book = _names(_extra("test")), _names(_extra("book"))
    assert {"pytest", "playwright", "pypdf"} <= test
    assert {"jupyter-book", "playwright", "pypdf", "sphinx-mathjax-offline"} <= book
    dev = PROJECT["optional-dependencies"]["dev"]
    selfref = [Requirement(r) for r in dev if Requirement(r).name == "relcourse"]
    assert selfref and {"test", "book", "video"} <= set(selfref[0].extras)
    assert {"ruff", "import-linter"} <= _names(_extra("dev"))


def _imports_of_course_notebooks():
    mods = set()
    for nb in sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb")):
        cells = json.loads(nb.read_text(encoding="utf-8"))["cells"]
        for cell in cells:
            if cell["cell_type"] != "code":
                continue
            src = "".join(cell["source"])
            src = "\n".join(ln for ln in src.splitlines() if not ln.lstrip().startswith(("%", "!")))
            try:
                tree = ast.parse(src)
            except SyntaxError:
                continue
            for node in ast.walk(tree):
                if isinstance(node, ast.Import):
                    mods |= {a.name.split(".")[0] for a in node.names}
                elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
                    mods.add(node.module.split(".")[0])
    return mods


# Import name -> distribution name, where they differ.
_DIST = {"PIL": "pillow", "colour": "colour-science", "IPython": "ipython",
         "mpl_toolkits": "matplotlib"}
# Installed with the base requirements (dependencies of jupyterlab / ipywidgets).
_TRANSITIVE = {"ipython", "ipykernel", "traitlets"}


def test_course_notebooks_need_only_the_base_install():
    mods = _imports_of_course_notebooks()
    assert "relcourse" in mods and "numpy" in mods          # the scan found the imports
    base = _names(PROJECT["dependencies"]) | _TRANSITIVE
    missing = sorted(m for m in mods - set(sys.stdlib_module_names) - {"relcourse"}
                     if canonicalize_name(_DIST.get(m, m)) not in base)
    assert missing == [], missing


def test_readme_and_ci_install_lines():
    readme = (ROOT / "README.md").read_text()
    top = readme.split("\n## ", 1)[0]
    block = re.search(r"```bash\n(.*?)```", top, re.S).group(1)
    commands = [ln for ln in block.splitlines() if ln.strip()]
    assert len(commands) == 3                                # set up, run, test
    assert 'pip install -e ".[dev]"' in commands[0]
    student = [ln for ln in top.splitlines() if "tudent" in ln] + \
        [ln for ln in top.split("tudent", 1)[-1].splitlines()[:3]]
    installs = re.findall(r"pip install ([^`&\s]+)", " ".join(student))
    assert installs and all("[" not in target for target in installs), installs
    ci = (ROOT / ".ci" / "run").read_text()
    assert re.search(r'pip install -q -e "\.\[dev\]"', ci)
    teachers = readme.split("## For teachers", 1)[1].split("\n## ", 1)[0]
    assert "`teach`" in teachers and "`book`" in teachers and "nbgrader" in teachers


_BLOCKING_RUNNER = r"""
import sys
blocked = set(sys.argv[1].split(","))

class Block:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in blocked:
            raise ModuleNotFoundError(f"No module named {name!r}", name=name)
        return None

sys.meta_path.insert(0, Block())
from relcourse.cli import main
sys.exit(main(sys.argv[2:]))
"""


def _run_without(blocked, *args, cwd=ROOT):
    return subprocess.run([sys.executable, "-c", _BLOCKING_RUNNER, ",".join(blocked), *args],
                          capture_output=True, text=True, timeout=120, cwd=cwd)


def test_command_line_loads_no_extra():
    code = ("import sys, relcourse.cli as c; c.build_parser().format_help(); "
            "print(','.join(sorted(m for m in sys.modules if m.split('.')[0] in "
            "{'jupyter_book', 'playwright', 'pypdf', 'nbconvert', 'nbclient', 'sphinx', "
            "'pytest', 'nbgrader', 'imageio_ffmpeg'})))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120, check=True).stdout.strip()
    assert out == ""


@pytest.mark.parametrize("blocked, args", [
    (["jupyter_book"], ["book"]),
    (["playwright"], ["book", "--pdf", "--no-build"]),
    (["pypdf"], ["book", "--pdf", "--no-build"]),
    (["sphinx-mathjax-offline"], ["export", str(SMALL), "--to", "html", "--out",
                                  "{tmp}/x.html"]),
    (["playwright"], ["export", str(SMALL), "--to", "pdf", "--out", "{tmp}/x.pdf"]),
])
def test_a_command_without_its_extra_names_it(blocked, args, tmp_path):
    import os
    import shutil

    if "--pdf" in args or "pdf" in args:       # chromium is checked first: keep it found
        if not (os.path.exists("/usr/bin/chromium") or shutil.which("chromium")):
            pytest.skip("needs chromium to get past the chromium check")
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    r = _run_without(blocked, *args)
    assert r.returncode == 1, (r.returncode, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and 'pip install "relcourse[book]"' in lines[0], r.stderr
    assert "Traceback" not in r.stderr
    assert not list(tmp_path.iterdir())                         # nothing written
