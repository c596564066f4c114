"""tools/migrate_tokens.py: rc1 tokens re-sealed as rc2, on copies (never notebooks/)."""

import base64
import hashlib
import importlib.util
import re
import shutil
import struct
from pathlib import Path

import nbformat
import numpy as np
import pytest
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

import relcourse as rc
from relcourse.exercises import WrongAnswer

ROOT = Path(__file__).resolve().parents[1]
RC1 = re.compile(r"rc1:[A-Za-z0-9_-]+")
RC2 = re.compile(r"rc2:[A-Za-z0-9_.-]+:[A-Za-z0-9_.-]+:[A-Za-z0-9_-]+")


def _load_tool():
    spec = importlib.util.spec_from_file_location("migrate_tokens",
                                                  ROOT / "tools" / "migrate_tokens.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


tool = _load_tool()


def rc1_seal(value):
    """An rc1 token as the old library made it (an encoder, to make test data)."""
    arr = np.asarray(value, dtype=float)
    payload = struct.pack(f"<B{arr.ndim}I", arr.ndim, *arr.shape) + arr.astype("<f8").tobytes()
    key = hashlib.sha256(b"relcourse.exercises sealed answer v1").digest()
    mixed = bytes(b ^ k for b, k in zip(payload, key * 4, strict=False))
    return "rc1:" + base64.urlsafe_b64encode(mixed).decode().rstrip("=")


def exercise_of_each_cell(nb):
    """Independent reading of the format: the label of the nearest exercise or solution
    directive above the cell, or None after a solution-end."""
    labels, current = [], None
    for cell in nb.cells:
        src = cell.source.strip()
        if cell.cell_type == "markdown" and src.startswith("```{exercise}"):
            current = re.search(r":label:\s*(\S+)", src).group(1)
        elif cell.cell_type == "markdown" and src.startswith("```{solution-start}"):
            current = src.split()[1]
        labels.append(current)
        if cell.cell_type == "markdown" and src.startswith("```{solution-end}"):
            current = None
    return labels


def pairs(before, after):
    """(old, new) token pairs, asserting that nothing but the tokens changed."""
    old, new = RC1.findall(before), RC2.findall(after)
    assert RC1.split(before) == RC2.split(after)            # everything else is identical
    assert len(old) == len(new)
    return list(zip(old, new, strict=True))


def check_migrated(path, before):
    """Every re-sealed token is bound to its exercise and holds the old value exactly."""
    after = path.read_text(encoding="utf-8")
    assert "rc1:" not in after
    nb = nbformat.reads(after, as_version=4)
    labels = exercise_of_each_cell(nb)
    cell_of = {}
    for i, cell in enumerate(nb.cells):
        for token in RC2.findall(cell.source):
            cell_of.setdefault(token, set()).add(labels[i])
    for old, new in pairs(before, after):
        info = rc.exercises.token_info(new)
        assert info["notebook"] == path.stem and info["kind"] == "number"
        assert cell_of[new] == {info["label"]}
        value = tool._rc1_decode(old)
        rc.exercises.check(value, new, rtol=0.0, name="migrated")      # the same value
        v = np.asarray(value, dtype=float)
        bumped = np.where(v != 0, v * (1 + 1e-4), 1e-4)                # 100 x rtol off
        bumped = np.where(np.isfinite(v), bumped, 0.0)                  # NaN/inf -> 0
        with pytest.raises(WrongAnswer):
            rc.exercises.check(bumped, new, name="migrated")
    return after


def test_old_decoder_reads_the_issue_example():
    # issue 14: "rc1:caENFziE_E-O is 2.0 in four notebooks"
    assert tool._rc1_decode("rc1:caENFziE_E-O") == 2.0
    assert tool._rc1_decode(rc1_seal([0.75, 0.0, -1.5])).tolist() == [0.75, 0.0, -1.5]
    with pytest.raises(tool.MigrationError):
        tool._rc1_decode("rc1:@@")
    assert not hasattr(rc.exercises, "_unseal")     # the decoder lives only in the tool


def _synthetic(path):
    t_half, t_vec = rc1_seal(0.5), rc1_seal([1.0, 2.0])
    nb = new_notebook(cells=[
        new_markdown_cell("# A notebook"),
        new_code_cell("import relcourse as rc"),
        new_markdown_cell("```{exercise} One\n:label: nb98-ex1\n\nGive one half.\n```"),
        new_code_cell(f'half = ...\nrc.exercises.check(half, "{t_half}", name="half")'),
        new_markdown_cell("```{solution-start} nb98-ex1\n```"),
        new_code_cell(f'# Worked solution\nhalf = 1 / 2\nrc.exercises.check(half, "{t_half}")'),
        new_markdown_cell("```{solution-end}\n```"),
        new_markdown_cell("```{exercise} Two\n:label: nb98-ex2\n\nThe same half again.\n```"),
        new_code_cell(f'h = ...\nrc.exercises.check(h, "{t_half}")\n'
                      f'v = ...\nrc.exercises.check(v, "{t_vec}")'),
        new_markdown_cell("```{solution-start} nb98-ex2\n```"),
        new_code_cell(f'# Worked solution\nrc.exercises.check(0.5, "{t_half}")'),
        new_markdown_cell("```{solution-end}\n```"),
    ])
    path.write_text(nbformat.writes(nb) + "\n", encoding="utf-8")
    return t_half


def test_synthetic_notebook(tmp_path, capsys):
    path = tmp_path / "98_synthetic.ipynb"
    t_half = _synthetic(path)
    before = path.read_text(encoding="utf-8")
    assert tool.main([str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "re-sealed 5 rc1 token(s) in 1 of 1 notebook(s)" in out
    after = check_migrated(path, before)
    new = dict(pairs(before, after))
    tokens = RC2.findall(after)
    # one rc2 token per exercise and old token: the answer cell and its solution agree,
    # and the same old token in another exercise got another, unrelated token
    assert tokens[0] == tokens[1] and tokens[2] == tokens[4]
    assert tokens[0] != tokens[2]
    assert rc.exercises.token_info(tokens[2])["label"] == "nb98-ex2"
    assert new[t_half] in tokens
    # idempotent: nothing left to do, the file is unchanged byte for byte
    assert tool.main([str(tmp_path)]) == 0
    assert "re-sealed 0 rc1 token(s) in 0 of 1" in capsys.readouterr().out
    assert path.read_text(encoding="utf-8") == after


def test_dry_run_and_token_outside_exercises(tmp_path, capsys):
    path = tmp_path / "97_stray.ipynb"
    stray = rc1_seal(3.0)
    nb = new_notebook(cells=[new_code_cell(f'rc.exercises.check(3.0, "{stray}")')])
    path.write_text(nbformat.writes(nb) + "\n", encoding="utf-8")
    (tmp_path / "sub").mkdir()
    _synthetic(tmp_path / "sub" / "98_synthetic.ipynb")
    before = {p: p.read_bytes() for p in tmp_path.rglob("*.ipynb")}
    assert tool.main([str(tmp_path), "--dry-run"]) == 1            # the stray token
    captured = capsys.readouterr()
    assert "would re-seal 5 rc1 token(s) in 1 of 2 notebook(s)" in captured.out
    assert "97_stray.ipynb: cell 0: " in captured.err and "in no exercise" in captured.err
    assert {p: p.read_bytes() for p in tmp_path.rglob("*.ipynb")} == before
    assert tool.main([str(tmp_path)]) == 1
    assert stray in path.read_text(encoding="utf-8")               # left alone, reported
    assert "rc1:" not in (tmp_path / "sub" / "98_synthetic.ipynb").read_text(encoding="utf-8")


def test_bad_directory(tmp_path, capsys):
    assert tool.main([str(tmp_path / "missing")]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "is not a directory" in err


def test_course_notebooks_copy(tmp_path, capsys):
    """The real course on a temporary copy: every rc1 token re-sealed for its exercise."""
    copy = tmp_path / "notebooks"
    shutil.copytree(ROOT / "notebooks", copy,
                    ignore=shutil.ignore_patterns(".ipynb_checkpoints", "*.png", "*.html"))
    originals = {p: p.read_text(encoding="utf-8") for p in sorted(copy.glob("*.ipynb"))}
    n_old = sum(len(RC1.findall(t)) for t in originals.values())
    if n_old == 0:
        pytest.skip("notebooks/ holds no rc1 token any more (already migrated)")
    assert tool.main([str(copy)]) == 0
    assert f"re-sealed {n_old} rc1 token(s)" in capsys.readouterr().out
    for path, before in originals.items():
        if "rc1:" in before:
            check_migrated(path, before)
        else:
            assert path.read_text(encoding="utf-8") == before
    assert tool.main([str(copy)]) == 0
    assert "re-sealed 0 rc1 token(s)" in capsys.readouterr().out


@pytest.mark.slow
def test_migrated_template_runs_its_worked_solutions(tmp_path, capsys):
    """End to end on a copy of notebooks/TEMPLATE.ipynb: after the migration, the notebook
    runs in a fresh kernel, every worked solution's check passes against the re-sealed
    token, and every answer cell says "not answered yet" (nothing raises)."""
    from nbclient import NotebookClient

    path = tmp_path / "TEMPLATE.ipynb"
    shutil.copy(ROOT / "notebooks" / "TEMPLATE.ipynb", path)
    assert tool.main([str(tmp_path)]) == 0
    capsys.readouterr()
    nb = nbformat.read(path, as_version=4)
    assert "rc1:" not in path.read_text(encoding="utf-8")
    n_checks = sum(cell.source.count("rc.exercises.check") for cell in nb.cells
                   if cell.cell_type == "code" and "rc2:" in cell.source)
    assert n_checks >= 2
    NotebookClient(nb, timeout=300, kernel_name="python3",
                   resources={"metadata": {"path": str(ROOT / "notebooks")}}).execute()
    text = "".join(out.get("text", "") for cell in nb.cells if cell.cell_type == "code"
                   and "rc2:" in cell.source for out in cell.outputs)
    assert text.count("correct.") + text.count("not answered yet") == n_checks
    assert text.count("not answered yet") >= 1 and text.count("correct.") >= 1
