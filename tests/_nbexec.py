"""Execute course notebooks once per test session and inspect their outputs.

``executed(name)`` runs ``notebooks/<name>`` with nbclient (a python3 kernel, the
notebooks folder as working directory, the book renderer off) the first time it is asked
for, and returns the same executed notebook to every later caller in the session, so
several tests can check one execution. ``image_outputs(nb)`` lists every displayed
image (PNG, JPEG, SVG, plotly figure) with the cell it came from.
"""

import base64
import hashlib
import json
import os
import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[1]
NOTEBOOKS = ROOT / "notebooks"
_CACHE = {}
IMAGE_MIMES = ("image/png", "image/jpeg", "image/svg+xml", "application/vnd.plotly.v1+json")


def executed(name, timeout=900):
    """The executed notebook ``notebooks/<name>`` (nbformat node), run once per session."""
    import nbformat
    from nbclient import NotebookClient

    path = NOTEBOOKS / name
    key = str(path)
    if key not in _CACHE:
        nb = nbformat.read(path, as_version=4)
        # as in JupyterLab: live widgets, matplotlib's inline backend (CI sets MPLBACKEND=Agg)
        old = {k: os.environ.pop(k, None) for k in ("RELCOURSE_BOOK", "MPLBACKEND")}
        try:
            NotebookClient(nb, timeout=timeout, kernel_name="python3",
                           resources={"metadata": {"path": str(NOTEBOOKS)}}).execute()
        finally:
            os.environ.update({k: v for k, v in old.items() if v is not None})
        _CACHE[key] = nb
    return _CACHE[key]


def _digest(mime, data):
    if mime == "application/vnd.plotly.v1+json":
        raw = json.dumps(data, sort_keys=True).encode()
    elif mime == "image/svg+xml":
        raw = ("".join(data) if isinstance(data, list) else data).encode()
    else:
        raw = base64.b64decode("".join(data) if isinstance(data, list) else data)
    return hashlib.sha256(raw).hexdigest()


def image_outputs(nb):
    """``[(cell index, output index, mime, sha256 of the data)]`` of every image shown."""
    out = []
    for i, cell in enumerate(nb.cells):
        for j, o in enumerate(cell.get("outputs", [])):
            data = o.get("data", {})
            for mime in IMAGE_MIMES:
                if mime in data:
                    out.append((i, j, mime, _digest(mime, data[mime])))
                    break
    return out


def duplicate_images(nb):
    """Pairs of outputs showing the same image: ``[((cell, output), (cell, output))]``."""
    seen, dups = {}, []
    for i, j, _mime, h in image_outputs(nb):
        if h in seen:
            dups.append((seen[h], (i, j)))
        else:
            seen[h] = (i, j)
    return dups
