"""tools/seal_answers.py: the authors' command line for making rc2 tokens."""

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest
import sympy as sp

import relcourse as rc
from relcourse.exercises import WrongAnswer

ROOT = Path(__file__).resolve().parents[1]
TOOL = ROOT / "tools" / "seal_answers.py"


def run(*args):
    return subprocess.run([sys.executable, str(TOOL), *args], capture_output=True, text=True,
                          timeout=120, check=False)


def test_number_from_an_exact_expression():
    result = run("sqrt(3)/2", "--notebook", "05_the_circular_silhouette", "--label", "nb05-ex2")
    assert result.returncode == 0, result.stderr
    token = result.stdout.strip()
    assert token.startswith("rc2:05_the_circular_silhouette:nb05-ex2:")
    rc.exercises.check(float(sp.sqrt(3) / 2), token, rtol=0.0)
    with pytest.raises(WrongAnswer):
        rc.exercises.check(0.866, token)


def test_array_choice_and_symbolic_in_process(capsys):
    spec = importlib.util.spec_from_file_location("seal_answers", TOOL)
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)

    def seal_cli(*args):
        capsys.readouterr()
        assert tool.main(list(args)) == 0
        return capsys.readouterr().out.strip()

    rc.exercises.check([0.75, 0.0, 0.0], seal_cli("[0.75, 0, 0]", "--notebook", "02_x",
                                                  "--label", "nb02-ex1"))
    several = seal_cli("a, C", "--kind", "choice", "--notebook", "04_x", "--label", "nb04-ex3")
    rc.exercises.check_choice({"A", "C"}, several)
    with pytest.raises(WrongAnswer):
        rc.exercises.check_choice("A", several)
    one_of_many = seal_cli("{A}", "--kind", "choice", "--notebook", "04_x", "--label", "nb04-ex4")
    rc.exercises.check_choice({"A"}, one_of_many)
    assert rc.exercises.token_info(one_of_many)["kind"] == "choice"
    expr = seal_cli("beta*t_obs/(1 + beta)", "--kind", "symbolic", "--notebook", "01_x",
                    "--label", "nb01-ex5")
    rc.exercises.check_symbolic("t_obs - t_obs/(1 + beta)", expr)
    rc.exercises.check(float("nan"), seal_cli("nan", "--notebook", "01_x", "--label", "x1"))
    assert capsys.readouterr().out == "✓ answer: correct.\n"


@pytest.mark.parametrize(("args", "pattern"), [
    (["beta/2", "--notebook", "01_x", "--label", "nb01-ex1"], "use --kind symbolic"),
    (["1/3", "--kind", "choice", "--notebook", "01_x", "--label", "nb01-ex1"], "a choice is"),
    (["beta +", "--kind", "symbolic", "--notebook", "01_x", "--label", "nb01-ex1"],
     "cannot read"),
    (["0.5", "--notebook", "01 x", "--label", "nb01-ex1"], "notebook: "),
    (["__import__('os')", "--notebook", "01_x", "--label", "nb01-ex1"], "not a function"),
])
def test_errors_are_one_line_exit_1(args, pattern):
    result = run(*args)
    assert result.returncode == 1
    assert result.stdout == ""
    assert result.stderr.count("\n") == 1 and pattern in result.stderr
    assert result.stderr.startswith("seal_answers.py: error: ")


def test_usage_error_exit_2():
    result = run("0.5", "--notebook", "01_x")
    assert result.returncode == 2 and "--label" in result.stderr
