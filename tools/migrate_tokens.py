"""Re-seal the old rc1 answer tokens of the course notebooks as rc2 tokens (idempotent).

rc1 tokens were the answer's float64 bytes XOR one fixed keystream: one known answer
decoded every other token (issue 14). This one-off tool finds every ``"rc1:..."`` string
in the code cells of every notebook under DIR, decodes it with its own copy of the old
decoder (which exists only here; the library no longer reads rc1), and replaces it in
place by ``rc.exercises.seal(value, notebook=<stem>, label=<label>)``, where the label is
that of the exercise the cell belongs to:

- a code cell after an exercise directive (```` ```{exercise} ```` with ``:label: L``)
  and before the next solution-end belongs to exercise L (the answer cell);
- a cell between ```` ```{solution-start} L ```` and ```` ```{solution-end} ```` belongs
  to L (the worked solution).

Within one notebook, the same rc1 token of the same exercise becomes the same rc2 token,
so an answer cell and its worked solution keep checking against one token. A token in a
cell that belongs to no exercise is reported and left alone (exit status 1). Nothing else
in the notebook changes (it is written back in nbformat's standard layout, which is the
layout of the course notebooks). A second run finds no rc1 token and changes nothing.

Usage::

    python tools/migrate_tokens.py notebooks/            # in place; prints each change
    python tools/migrate_tokens.py notebooks/ --dry-run  # only print what would change

Only the standard library, numpy and nbformat are needed (and relcourse for ``seal``).
"""

__all__ = ["main", "migrate_notebook"]

import argparse
import base64
import hashlib
import re
import struct
import sys
from pathlib import Path

import nbformat
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from relcourse import exercises  # this checkout's library (see sys.path above)

RC1 = re.compile(r"rc1:[A-Za-z0-9_-]+")
_EXERCISE = re.compile(r"^\s*(`{3,}|:{3,})\{exercise(-start)?\}")
_LABEL = re.compile(r"^\s*:label:\s*(\S+)", re.MULTILINE)
_SOLUTION_START = re.compile(r"^\s*(`{3,}|:{3,})\{solution(-start)?\}\s*(\S+)")
_SOLUTION_END = re.compile(r"^\s*(`{3,}|:{3,})\{solution-end\}")


class MigrationError(ValueError):
    """An rc1 token that cannot be migrated (undecodable, or in no exercise)."""


def _rc1_decode(token):
    """The value of an rc1 token: the old, broken scheme (kept only in this tool)."""
    key = hashlib.sha256(b"relcourse.exercises sealed answer v1").digest()
    body = token[len("rc1:"):]
    try:
        mixed = base64.urlsafe_b64decode(body + "=" * (-len(body) % 4))
        raw = bytes(b ^ k for b, k in zip(mixed, (key * (len(mixed) // 32 + 1)), strict=False))
        ndim = raw[0]
        shape = struct.unpack_from(f"<{ndim}I", raw, 1)
        data = raw[1 + 4 * ndim:]
        arr = np.frombuffer(data, dtype="<f8").astype(float).reshape(shape)
    except (ValueError, IndexError, struct.error) as exc:
        raise MigrationError(f"{token!r} is not a valid rc1 token") from exc
    return float(arr) if arr.ndim == 0 else arr


def _labels(nb):
    """The exercise label each cell belongs to (None outside exercises)."""
    current, out = None, []
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            src = cell.source
            if _EXERCISE.match(src):
                found = _LABEL.search(src)
                current = found.group(1) if found else None
            elif (start := _SOLUTION_START.match(src)) is not None:
                current = start.group(3)
            elif _SOLUTION_END.match(src):
                out.append(current)
                current = None
                continue
        out.append(current)
    return out


def migrate_notebook(path, *, write=True):
    """Migrate the rc1 tokens of one notebook.

    Returns
    -------
    changes : list of (cell index, label, old token, new token)
    problems : list of str
        One line per token that could not be migrated (left unchanged).
    """
    path = Path(path)
    text = path.read_text(encoding="utf-8")
    if "rc1:" not in text:
        return [], []
    nb = nbformat.reads(text, as_version=4)
    stem = path.stem
    changes, problems, made = [], [], {}
    for index, (cell, label) in enumerate(zip(nb.cells, _labels(nb), strict=True)):
        if cell.cell_type != "code" or "rc1:" not in cell.source:
            continue

        def reseal(match, index=index, label=label):
            old = match.group(0)
            if label is None:
                problems.append(f"{path}: cell {index}: {old} is in no exercise; left as is")
                return old
            try:
                if (label, old) not in made:
                    made[label, old] = exercises.seal(
                        _rc1_decode(old), notebook=stem, label=label, kind="number")
            except (MigrationError, ValueError) as exc:
                problems.append(f"{path}: cell {index}: {exc}; left as is")
                return old
            changes.append((index, label, old, made[label, old]))
            return made[label, old]

        cell.source = RC1.sub(reseal, cell.source)
    if changes and write:
        nbformat.validate(nb)
        path.write_text(nbformat.writes(nb) + "\n", encoding="utf-8")
    return changes, problems


def main(argv=None):
    """Command line entry point; returns the exit status."""
    parser = argparse.ArgumentParser(
        prog="migrate_tokens.py",
        description="Re-seal rc1 answer tokens as rc2 in every notebook under DIR.")
    parser.add_argument("directory", metavar="DIR", type=Path)
    parser.add_argument("--dry-run", action="store_true", help="change nothing, only print")
    args = parser.parse_args(argv)
    if not args.directory.is_dir():
        print(f"migrate_tokens.py: error: DIR: {args.directory} is not a directory",
              file=sys.stderr)
        return 1
    paths = sorted(p for p in args.directory.rglob("*.ipynb")
                   if ".ipynb_checkpoints" not in p.parts)
    total, touched, all_problems = 0, 0, []
    for path in paths:
        try:
            changes, problems = migrate_notebook(path, write=not args.dry_run)
        except (OSError, ValueError, nbformat.ValidationError) as exc:
            all_problems.append(f"{path}: cannot read or write: {exc}")
            continue
        for index, label, old, new in changes:
            print(f"{path}: cell {index} ({label}): {old} -> {new}")
        total += len(changes)
        touched += bool(changes)
        all_problems += problems
    verb = "would re-seal" if args.dry_run else "re-sealed"
    print(f"{verb} {total} rc1 token(s) in {touched} of {len(paths)} notebook(s)")
    for line in all_problems:
        print(f"migrate_tokens.py: error: {line}", file=sys.stderr)
    return 1 if all_problems else 0


if __name__ == "__main__":
    sys.exit(main())
