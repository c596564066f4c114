"""No figure is displayed twice in an executed notebook (issue 12, item 2).

The notebooks are executed once per session by ``tests/_nbexec.py`` (other tests may
reuse the executions); here notebook 04, which used to show two camera figures twice (a
pyplot ``plt.subplots`` figure shown by the inline backend and again as the cell's value).
"""

import nbformat
import pytest
from _nbexec import duplicate_images, executed, image_outputs


@pytest.mark.slow
def test_notebook_04_shows_no_image_twice():
    nb = executed("04_spheres_and_terrell_penrose.ipynb")
    shown = {i for i, *_ in image_outputs(nb)}
    drawing = {i for i, c in enumerate(nb.cells) if c.cell_type == "code"
               and any(f"rcp.{f}(" in c.source for f in ("snapshots", "camera_view"))}
    assert drawing and drawing <= shown           # every figure cell shows its figure ...
    assert duplicate_images(nb) == []             # ... and no image appears twice


def test_the_duplicate_check_catches_a_pyplot_figure_shown_twice(tmp_path, monkeypatch):
    """The check can fail: a pyplot figure returned as a cell's value shows twice."""
    import _nbexec
    from nbclient import NotebookClient

    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    nb.cells = [nbformat.v4.new_code_cell(src) for src in (
        "import matplotlib.pyplot as plt\nfig, ax = plt.subplots()\nax.plot([0, 1])\nfig",
        "import relcourse.plotting as rcp\nrcp.notebook_setup()\n"
        "f, axes = rcp.panel_grid(2)\naxes[0].plot([1, 0])\nf",
    )]
    monkeypatch.delenv("RELCOURSE_BOOK", raising=False)
    monkeypatch.delenv("MPLBACKEND", raising=False)      # the inline backend, as in JupyterLab
    NotebookClient(nb, timeout=120, kernel_name="python3",
                   resources={"metadata": {"path": str(tmp_path)}}).execute()
    dups = _nbexec.duplicate_images(nb)
    assert [(a[0], b[0]) for a, b in dups] == [(0, 0)]      # cell 0 twice, cell 1 once
    assert sum(1 for i, *_ in _nbexec.image_outputs(nb) if i == 1) == 1


@pytest.mark.slow
def test_notebook_02_pairs_every_snapshot_with_a_camera_image():
    """Issue 13: every apparent-shape snapshot of 02 is followed by the camera image from
    the origin (a matplotlib PNG from rcp.line_images), and no image is shown twice."""
    nb = executed("02_lines_on_the_light_cone.ipynb")
    shown = {i for i, *_ in image_outputs(nb)}
    code = [(i, c.source) for i, c in enumerate(nb.cells) if c.cell_type == "code"]
    snaps = [i for i, s in code if "rcp.snapshots(" in s]
    images = [i for i, s in code if "rcp.line_images(" in s]
    assert len(snaps) >= 3 and set(images) <= shown
    unpaired = [i for i in snaps if not any(0 < k - i <= 3 for k in images)]
    assert unpaired == [], f"snapshot cells without a camera image after them: {unpaired}"
    assert duplicate_images(nb) == []
