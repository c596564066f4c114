"""Write tests/data/teach_course/01_teach_fixture.ipynb (run from the worktree)."""
import sys

import nbformat
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

import relcourse as rc

RC2 = "rc1" if "--rc1" in sys.argv else "rc2"
STEM = "01_teach_fixture"


def tok(value, label, kind=None):
    if RC2 == "rc1":
        return rc.exercises.seal(value)
    return rc.exercises.seal(value, notebook=STEM, label=label, kind=kind)


def ex(label, title, body, meta=None):
    return new_markdown_cell(f"```{{exercise}} {title}\n:label: {label}\n\n{body}\n```",
                             metadata={"relcourse": meta} if meta else {})


def answer(src, md=False):
    return (new_markdown_cell if md else new_code_cell)(src, metadata={"tags": ["answer"]})


def start(label):
    return new_markdown_cell(f"```{{solution-start}} {label}\n```")


def end():
    return new_markdown_cell("```{solution-end}\n```")


def sol(src, first=True, md=False):
    meta = {"jupyter": {"source_hidden": True}} if md else {
        "jupyter": {"source_hidden": True, "outputs_hidden": True}}
    mark = ("%" if md else "#") + " Worked solution" + ("" if first else " (continued)")
    return (new_markdown_cell if md else new_code_cell)(mark + "\n" + src, metadata=meta)


GAMMA = "1/sqrt(1 - beta**2)"
half, root = tok(0.5, "teach-ex1"), tok(2 ** 0.5, "teach-ex2")
cells = [
    new_markdown_cell("# A small course notebook for the teaching tools' tests\n\n"
                      "Speeds are fractions of $c$: $\\beta = v / c$, and\n"
                      "$$\\gamma = \\frac{1}{\\sqrt{1 - \\beta^2}}.$$"),
    new_code_cell("import relcourse as rc\nimport relcourse.plotting as rcp\n\n"
                  "rcp.notebook_setup()"),
    new_markdown_cell("## Exercises"),
    ex("teach-ex1", "Half of one", "What is $1/2$?", {"kind": "numeric", "points": 2}),
    answer(f'# Replace ... with half of one.\nhalf = ...\nrc.exercises.check(half, "{half}", '
           'name="half")'),
    start("teach-ex1"),
    sol(f'half = 1 / 2\nrc.exercises.check(half, "{half}", name="half")\nprint("half =", half)'),
    end(),
    ex("teach-ex2", "Root two", "What is $\\sqrt{2}$? Plot $y = x^2$ too."),
    answer(f'# Replace ... with the square root of two.\nroot = ...\n'
           f'rc.exercises.check(root, "{root}", rtol=1e-9, name="root")'),
    start("teach-ex2"),
    sol(f'import math\n\nroot = math.sqrt(2)\nrc.exercises.check(root, "{root}", rtol=1e-9, '
        'name="root")\nprint("root =", root)'),
    sol("import plotly.graph_objects as go\n\n"
        "go.Figure(go.Scatter(x=[0, 1, 2], y=[0, 1, 4]), layout_title_text='y = x^2')",
        first=False),
    end(),
    ex("teach-ex3", "Why", "Explain in two sentences why $\\gamma \\ge 1$.",
       {"kind": "open", "points": 3}),
    answer("Your explanation here.", md=True),
    start("teach-ex3"),
    sol("A model answer: $1 - \\beta^2 \\le 1$, so its root is at most one. "
        "SECRET-MODEL-ANSWER", md=True),
    new_markdown_cell("**Rubric** (3 points): SECRET-RUBRIC one point for the inequality, "
                      "one for the root, one for the conclusion.",
                      metadata={"tags": ["rubric"]}),
    end(),
    ex("teach-ex4", "Pick one", "Which is seen first? (A) the near end (B) the far end.",
       {"kind": "choice"}),
    answer(f'# Replace ... with "A" or "B".\npick = ...\n'
           f'rc.exercises.check_choice(pick, "{tok("B", "teach-ex4", "choice")}", name="pick")'),
    start("teach-ex4"),
    sol(f'pick = "B"\nrc.exercises.check_choice(pick, "{tok("B", "teach-ex4", "choice")}", '
        'name="pick")\nprint("pick =", pick)'),
    end(),
    ex("teach-ex5", "The Lorentz factor", "Write $\\gamma$ as a function of `beta`.",
       {"kind": "symbolic", "points": 2}),
    answer('# Replace ... with an expression in beta (a string or a sympy expression).\n'
           'gamma = ...\n'
           f'rc.exercises.check_symbolic(gamma, "{tok(GAMMA, "teach-ex5", "symbolic")}", '
           'symbols="beta", name="gamma")'),
    start("teach-ex5"),
    sol('gamma = "1 / sqrt(1 - beta**2)"\n'
        f'rc.exercises.check_symbolic(gamma, "{tok(GAMMA, "teach-ex5", "symbolic")}", '
        'symbols="beta", name="gamma")\nprint("gamma =", gamma)'),
    end(),
    new_markdown_cell("## Summary\n\nThe end."),
]
for cell in cells:                       # rc2 tokens are long; ruff checks notebooks
    if cell.cell_type == "code":
        cell.source = "\n".join(ln + "  # noqa: E501" if len(ln) > 100 else ln
                                 for ln in cell.source.split("\n"))
nb = new_notebook(cells=cells, metadata={
    "kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"},
    "language_info": {"name": "python"}})
nbformat.validate(nb)
nbformat.write(nb, f"tests/data/teach_course/{STEM}.ipynb")
print("wrote", STEM)
