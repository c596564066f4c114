"""Shared test configuration: hypothesis profiles and the browser-test policy."""

import os
import shutil

import pytest
from hypothesis import HealthCheck, settings

settings.register_profile(
    "default", max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile(
    "ci", max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.load_profile("ci" if os.environ.get("CI") == "true" else "default")

CHROMIUM = "/usr/bin/chromium"


def require_chromium():
    """Skip (locally) or fail (under CI=true) when headless chromium is missing."""
    if os.path.exists(CHROMIUM) and shutil.which("chromium"):
        return CHROMIUM
    if os.environ.get("CI") == "true":
        pytest.fail("chromium is required under CI=true (apt-get install chromium)")
    pytest.skip("headless chromium not installed (apt-get install chromium)")


# Seconds a file took on the 2-core machine (pytest --durations, December 2026), for the
# order below only: a wrong or missing value costs time, never a test.
MEASURED_S = {
    "test_notebooks_browser.py": 540, "test_widget_browser.py": 275,
    "test_jupyterlab_exercises_browser.py": 240, "test_book_browser.py": 110,
    "test_print_book.py": 65, "test_nbgrader_roundtrip.py": 45, "test_grade.py": 35,
    "test_print_export.py": 35, "test_cli_lab.py": 30, "test_assign.py": 30,
    "test_notebook_figures.py": 30, "test_cli.py": 30, "test_assign_key.py": 25,
}


def pytest_xdist_auto_num_workers(config):
    """``-n auto``: one worker per core, plus one.

    About half of the suite's time is spent waiting (for chromium to draw, a kernel to
    start, JupyterLab to answer): with one worker per core the 2-core machine was busy on
    average only about one core's worth (CPU time / wall time = 1.0 in CI).
    """
    return (os.cpu_count() or 1) + 1


def _cost(item):
    """A test's cost class: its file's measured seconds; else 20 for a browser test, a
    slow one or a notebook (nbval), 0 for the rest."""
    if item.path.name in MEASURED_S:
        return MEASURED_S[item.path.name]
    if (item.get_closest_marker("browser") or item.get_closest_marker("slow")
            or item.path.suffix == ".ipynb"):
        return 20
    return 0


def pytest_collection_modifyitems(config, items):
    """Longest files first, for pytest-xdist (``--dist loadfile --no-loadscope-reorder``).

    A file runs on one worker; a worker that takes a long file last keeps the whole run
    waiting for it (xdist's own reordering, by number of tests per file, put the browser
    files, which have few tests but take minutes, at the very end). A file's cost is that
    of its costliest test; the sort is stable, so the tests of a file stay together and in
    their order, and files of one cost keep theirs.
    """
    cost = {}
    for item in items:
        cost[item.path] = max(cost.get(item.path, 0), _cost(item))
    items.sort(key=lambda item: -cost[item.path])
