"""Tests of relcourse.exercises: the answer checker used by every course notebook."""

import ast
import math
import pathlib
import re

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import relcourse as rc
from relcourse.exercises import WrongAnswer, check

finite = st.floats(allow_nan=False, allow_infinity=False, width=64)


def seal(value, **kw):
    """Seal for a test exercise (the notebook and label of a made-up notebook)."""
    from relcourse.exercises import seal as real_seal

    return real_seal(value, notebook=kw.pop("notebook", "99_tests"),
                     label=kw.pop("label", "nb99-ex1"), **kw)


def _passes(capsys, answer, expected, **kw):
    check(answer, expected, **kw)
    out = capsys.readouterr().out
    return out


# --- pass / placeholder -------------------------------------------------------------------

def test_pass_prints_and_returns_none(capsys):
    assert check(0.5, 0.5, name="t_em") is None
    assert capsys.readouterr().out == "✓ t_em: correct.\n"


def test_placeholder_does_not_raise(capsys):
    assert check(..., 1.0, name="x_app") is None
    out = capsys.readouterr().out
    assert "not answered yet" in out and "x_app" in out
    assert "1.0" not in out


def test_paper_fig2_value_from_the_engine(capsys):
    # The paper's fig. 2 caption: t_em = 2/3 for beta = 0.5, t_obs = 1 (ERRATA row 4).
    m = rc.Inertial([0.5, 0, 0])
    check(rc.emission_time(m, [0, 0, 0], 1.0), seal(2 / 3), name="t_em")
    assert "correct" in capsys.readouterr().out


def test_sympy_numbers_and_column_matrix(capsys):
    check(sp.Rational(2, 3), 2 / 3)
    check(sp.sqrt(3) / 2, math.sqrt(3) / 2)
    check(sp.Matrix([1, 2, 3]), [1.0, 2.0, 3.0])     # column (3, 1) accepted for (3,)
    assert capsys.readouterr().out.count("correct") == 3


def test_nan_positions_must_match(capsys):
    check([1.0, np.nan], [1.0, np.nan])
    assert "correct" in capsys.readouterr().out
    with pytest.raises(WrongAnswer, match="NaN"):
        check([np.nan, 2.0], [1.0, 2.0])
    with pytest.raises(WrongAnswer):
        check([1.0, 2.0], [1.0, np.nan])


# --- tolerance semantics against an independent statement ---------------------------------

@settings(max_examples=200, deadline=None)
@given(e=st.floats(-1e6, 1e6, allow_nan=False), rel=st.floats(-5.0, 5.0),
       rtol=st.sampled_from([1e-9, 1e-6, 1e-3]), atol=st.sampled_from([0.0, 1e-12, 1e-3]))
def test_tolerance_matches_definition(e, rel, rtol, atol):
    a = e + rel * (atol + rtol * abs(e))          # rel in units of the allowed error
    ok = abs(a - e) <= atol + rtol * abs(e)       # the documented criterion
    if abs(abs(rel) - 1.0) < 1e-6:                # on the boundary rounding decides
        return
    if ok:
        check(a, e, rtol=rtol, atol=atol)
    else:
        with pytest.raises(WrongAnswer):
            check(a, e, rtol=rtol, atol=atol)


def test_default_tolerance_boundary(capsys):
    check(1 + 0.9e-6, 1.0)
    with pytest.raises(WrongAnswer):
        check(1 + 1.1e-6, 1.0)
    with pytest.raises(WrongAnswer):                # atol = 0: zero must be exact
        check(1e-300, 0.0)
    check(1e-13, 0.0, atol=1e-12)


# --- hints ---------------------------------------------------------------------------------

@pytest.mark.parametrize(
    ("answer", "expected", "pattern"),
    [
        (-0.75, 0.75, "sign is wrong"),
        (math.radians(30.0), 30.0, "radians where degrees"),
        (30.0, math.radians(30.0), "degrees where radians"),
        (4.0, 0.25, "reciprocal"),
        (1.0, 2.0, "factor of 2"),
        (0.3334, 1 / 3, "close but outside"),
        (17.0, 2 / 3, "not close"),
        (None, 1.0, "forget to `return`"),
        ("0.5", 0.5, "text"),
        (1 + 2j, 1.0, "real"),
        (sp.Symbol("beta") / 2, 0.25, r"free symbols \(beta\)"),
        ([1.0, 2.0], [1.0, 2.0, 3.0], r"shape \(3,\)"),
        ([1.0, 2.0], 1.0, "single number"),
        (np.inf, 1.0, "infinity"),
        ([[1, 2], [3]], [1.0, 2.0], "rectangular"),
    ],
)
def test_wrong_answers_get_hints(answer, expected, pattern):
    with pytest.raises(WrongAnswer, match=pattern) as info:
        check(answer, expected, name="v_app")
    assert str(info.value).startswith("v_app: not correct yet.")
    assert isinstance(info.value, AssertionError)


def test_array_message_counts_wrong_elements():
    with pytest.raises(WrongAnswer, match="1 of 3 elements disagree"):
        check([1.0, 2.0, 5.0], [1.0, 2.0, 3.0])


def test_custom_hint_is_appended():
    with pytest.raises(WrongAnswer, match=r"Hint: use eq\. 24"):
        check(3.0, 1.0, hint="use eq. 24")


@settings(max_examples=200, deadline=None)
@given(e=finite.filter(lambda v: abs(v) > 1e-3), factor=st.floats(-3, 3).filter(
    lambda f: abs(f - 1) > 1e-3))
def test_no_solution_leak(e, factor):
    """The message of a wrong answer never shows the expected value (in any common format)."""
    a = e * factor
    with pytest.raises(WrongAnswer) as info:
        check(a, seal(e), name="q")
    msg = str(info.value)
    formats = {repr(e), str(e), f"{e:.2f}", f"{e:.3g}", f"{e:.4g}", f"{e:.6g}", f"{e:g}"}
    numbers = set(re.findall(r"-?\d+(?:\.\d+)?(?:e[-+]?\d+)?", msg))
    for f in formats:
        if re.search(r"\d\.\d", f) or abs(e) >= 10:   # skip trivial strings like "3"
            assert f not in msg
    assert numbers <= {"2", "1", "0"}                # only "c = 1", "factor of 2", "0/0"


# --- seal ----------------------------------------------------------------------------------

@settings(max_examples=100, deadline=None)
@given(hnp.arrays(np.float64, hnp.array_shapes(min_dims=0, max_dims=3, max_side=4),
                  elements=st.floats(width=64)))
def test_seal_round_trips_exactly(arr):
    """The check accepts exactly the sealed array (atol = rtol = 0), nothing else."""
    token = seal(arr)
    check(arr, token, rtol=0.0)                    # NaN matches NaN, infinities themselves
    finite_elements = np.isfinite(arr) & (arr != 0)
    if np.any(finite_elements):
        moved = arr.copy()
        i = np.flatnonzero(finite_elements)[0]
        with np.errstate(over="ignore"):
            moved.flat[i] = np.nextafter(moved.flat[i], np.inf)   # one ulp off: wrong
        with pytest.raises(WrongAnswer):
            check(moved, token, rtol=0.0)


def test_seal_hides_digits():
    for value in (2 / 3, 0.75, 6.08276253, 9.59406822):
        token = seal(value)
        assert token.startswith("rc2:99_tests:nb99-ex1:")
        assert str(value)[:5] not in token


def test_seal_rejects_non_numbers():
    with pytest.raises(ValueError, match="value"):
        seal("one third")
    with pytest.raises(ValueError, match="value"):
        seal(object())


# --- author errors are ValueError -----------------------------------------------------------

@pytest.mark.parametrize(
    ("kwargs", "pattern"),
    [
        ({"rtol": -1e-6}, "rtol"),
        ({"rtol": float("nan")}, "rtol"),
        ({"atol": "small"}, "atol"),
        ({"rtol": True}, "rtol"),
        ({"name": ""}, "name"),
        ({"hint": 3}, "hint"),
    ],
)
def test_bad_arguments(kwargs, pattern):
    with pytest.raises(ValueError, match=pattern):
        check(1.0, 1.0, **kwargs)


def test_bad_expected():
    with pytest.raises(ValueError, match=r"^token: "):
        check(1.0, "2/3")
    with pytest.raises(ValueError, match=r"^token: "):
        check(1.0, "rc2:@@@")
    with pytest.raises(ValueError, match=r"^token: "):
        check(1.0, [1.0, "x"])
    # a bad expected is reported even while the answer is still the placeholder
    with pytest.raises(ValueError, match=r"^token: "):
        check(..., "nope")


def test_wrong_answer_is_not_a_value_error():
    """Author errors (ValueError) and student errors (WrongAnswer) are told apart."""
    assert not issubclass(WrongAnswer, ValueError)
    assert rc.exercises.WrongAnswer is WrongAnswer


def test_core_layer_imports_only_numpy_and_stdlib():
    src = pathlib.Path(rc.exercises.__file__).read_text()
    tree = ast.parse(src)
    top = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            top |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0:
            top.add(node.module.split(".")[0])
    assert top <= {"ast", "base64", "functools", "hashlib", "hmac", "math", "re", "secrets",
                   "struct", "zlib", "numpy", "sympy"}
    assert tree.body[1].targets[0].id == "__all__"   # right after the docstring


def test_complex_expected_is_an_author_error():
    with pytest.raises(ValueError, match="token: must be real"):
        check(1.0, 1 + 1j)
