"""Issue 10, class 7: the exercise checker accepts only real numbers.

``check(nan, None)`` and ``check([0.5, nan], [0.5, None])`` said "correct", and text and
bools passed as numbers. Now an invalid expected value is the author's error
(ValueError) and text, bools, None and complex values are wrong answers.
"""

import numpy as np
import pytest
import sympy as sp

from relcourse.exercises import WrongAnswer, check
from relcourse.exercises import seal as _seal


def seal(value):
    return _seal(value, notebook="99_tests", label="nb99-ex1")

BAD_EXPECTED = [None, [0.5, None], "0.5", b"0.5", True, np.array(["0.5"]), [True, 1.0],
                np.array([0.5, "x"], dtype=object), 1 + 0j, [sp.Symbol("x")]]
BAD_ANSWERS = [
    (["0.5"], 0.5, "text"),
    (b"0.5", 0.5, "text"),
    (np.array(["0.5"]), 0.5, "text"),
    ("0.5", 0.5, "text"),
    (True, 1.0, "bool"),
    (np.bool_(True), 1.0, "bool"),
    ([True, 0.5], [1.0, 0.5], "bool"),
    (np.array([True, False]), [1.0, 0.0], "bool"),
    (None, 1.0, "None"),
    ([0.5, None], [0.5, 0.5], "None"),
    (1 + 0j, 1.0, "real"),
    (np.array([0.5 + 0j]), [0.5], "real"),
    (np.nan, 0.5, "NaN"),
    ([0.5, np.nan], [0.5, 0.5], "NaN"),
    (sp.Symbol("t") + 1, 1.0, "free symbols"),
    (sp.I, 1.0, "real"),
]


@pytest.mark.parametrize("expected", BAD_EXPECTED, ids=repr)
def test_invalid_expected_values_raise_value_error(expected):
    with pytest.raises(ValueError, match=r"^token: ") as info:
        check(0.5, expected)
    assert not isinstance(info.value, WrongAnswer)
    with pytest.raises(ValueError, match=r"^token: "):
        check(..., expected)        # also while the cell is unanswered


def test_the_issue_reproductions(capsys):
    for answer, expected in ((np.nan, None), ([0.5, np.nan], [0.5, None])):
        with pytest.raises(ValueError, match="None"):
            check(answer, expected)
    assert "correct" not in capsys.readouterr().out


@pytest.mark.parametrize("answer,expected,word", BAD_ANSWERS, ids=lambda x: repr(x)[:20])
def test_text_bools_none_and_complex_are_never_correct(answer, expected, word, capsys):
    with pytest.raises(WrongAnswer, match=word):
        check(answer, expected, name="x")
    with pytest.raises(WrongAnswer, match=word):
        check(answer, seal(expected), name="x")
    assert "correct" not in capsys.readouterr().out


@pytest.mark.parametrize("answer,expected", [
    (0.5, 0.5), (np.float32(0.5), 0.5), (1, 1.0), ([1, 2], [1.0, 2.0]),
    (sp.Rational(1, 2), 0.5), (sp.sqrt(3) / 2, np.sqrt(3) / 2), (sp.Matrix([1, 2]), [1, 2]),
    (np.array([0.5, np.nan]), [0.5, np.nan]),      # NaN where not visible, matched
])
def test_real_answers_still_pass(answer, expected, capsys):
    check(answer, expected, name="x")
    assert "✓ x: correct." in capsys.readouterr().out
