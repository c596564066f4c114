"""Strip notebook outputs before committing, keeping only the outputs that nbval checks.

A course notebook is committed *without* outputs, except the code cells tagged
``nbval-check-output`` (or, before ``tools/format_notebooks.py`` has moved the marker into
the tags, marked with a ``# NBVAL_CHECK_OUTPUT`` comment): ``pytest --nbval-lax`` compares
their stored output with a fresh run, so those outputs (key numbers printed with fixed
rounding) and their execution counts (nbval rejects stored outputs of a cell without one)
must be kept. Everything else goes: other cells' outputs and execution counts, widget views
(even in checked cells), saved widget state (``metadata.widgets``), per-cell execution timing
and the legacy ``collapsed``/``scrolled`` keys. Cell tags and the folding metadata of the
exercise format (``metadata.jupyter.source_hidden``/``outputs_hidden``) are kept.

Usage::

    python tools/strip_outputs.py notebooks/*.ipynb          # strip in place
    python tools/strip_outputs.py --check notebooks/*.ipynb  # exit 1 if any would change

Only the standard library and nbformat are needed.
"""

__all__ = ["is_checked", "main", "strip_notebook"]

import argparse
import sys
from pathlib import Path

import nbformat

MARKER = "NBVAL_CHECK_OUTPUT"
TAG = "nbval-check-output"
WIDGET_MIME = "application/vnd.jupyter.widget-view+json"
_CELL_META_DROP = ("execution", "ExecuteTime", "collapsed", "scrolled")
_NB_META_DROP = ("widgets",)


def is_checked(cell):
    """True for a code cell whose output nbval checks: tagged ``nbval-check-output``, or
    with a ``# NBVAL_CHECK_OUTPUT`` comment line (the marker before formatting)."""
    if cell.get("cell_type") != "code":
        return False
    if TAG in cell.get("metadata", {}).get("tags", []):
        return True
    lines = "".join(cell.get("source", "")).splitlines()
    return any(ln.strip().startswith("#") and ln.strip().lstrip("#").strip() == MARKER
               for ln in lines)


def _clean_output(out):
    """A kept output without widget views; None when nothing is left of it."""
    if "data" in out:
        data = {k: v for k, v in out["data"].items() if k != WIDGET_MIME}
        if not data:
            return None
        out["data"] = data
    out.get("metadata", {}).pop("transient", None)
    return out


def strip_notebook(nb):
    """Strip ``nb`` (an nbformat NotebookNode) in place and return it."""
    for key in _NB_META_DROP:
        nb.metadata.pop(key, None)
    for cell in nb.cells:
        for key in _CELL_META_DROP:
            cell.metadata.pop(key, None)
        if cell.cell_type != "code":
            cell.pop("outputs", None)
            cell.pop("execution_count", None)
            continue
        if is_checked(cell):
            cell.outputs = [o for o in (_clean_output(o) for o in cell.outputs) if o is not None]
            # nbval refuses stored outputs of a cell without an execution count ("unrun")
            if not cell.outputs:
                cell.execution_count = None
            elif cell.execution_count is None:
                cell.execution_count = 1
        else:
            cell.execution_count = None
            cell.outputs = []
    return nb


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("notebooks", nargs="+", type=Path)
    parser.add_argument("--check", action="store_true",
                        help="do not write; exit 1 if a notebook is not stripped")
    args = parser.parse_args(argv)
    dirty = []
    for path in args.notebooks:
        before = path.read_text(encoding="utf-8")
        nb = nbformat.reads(before, as_version=4)
        strip_notebook(nb)
        nbformat.validate(nb)
        after = nbformat.writes(nb) + "\n"
        if after != before:
            dirty.append(path)
            if not args.check:
                path.write_text(after, encoding="utf-8")
    if args.check and dirty:
        for path in dirty:
            print(f"{path}: has outputs or metadata to strip (run tools/strip_outputs.py)")
        return 1
    if not args.check:
        for path in dirty:
            print(f"stripped {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
