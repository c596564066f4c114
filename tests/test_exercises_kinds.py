"""The exercise kinds of issue 13 (choice, symbolic, predict): right, wrong, blank, invalid.

Each check is exercised with a sealed rc2 token, as in a notebook, and its verdict is
compared with an independent statement of the rule (set equality of letters; sympy
equivalence decided by an independent substitution; the tolerance criterion).
"""

import math

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

import relcourse as rc
from relcourse.exercises import (
    WrongAnswer,
    check,
    check_choice,
    check_prediction,
    check_symbolic,
    seal,
)

NB = "99_tests"


def token(value, label="nb99-ex1", **kw):
    return seal(value, notebook=NB, label=label, **kw)


beta, t_obs = sp.symbols("beta t_obs", positive=True)


# --- exported through rc.exercises --------------------------------------------------------

def test_names_are_exported():
    for name in ("check", "check_choice", "check_symbolic", "check_prediction", "seal",
                 "token_info", "WrongAnswer"):
        assert name in rc.exercises.__all__
        assert callable(getattr(rc.exercises, name))
    assert not hasattr(rc.exercises, "_unseal")


# --- choice ---------------------------------------------------------------------------------

def test_choice_right_any_case_and_spaces(capsys):
    tok = token("B")
    for answer in ("B", "b", " B ", {"B"}, ["b"]):
        check_choice(answer, tok, name="q1")
    assert capsys.readouterr().out.count("✓ q1: correct.") == 5


@pytest.mark.parametrize("answer", ["A", "C", "e", {"A"}])
def test_choice_wrong(answer):
    with pytest.raises(WrongAnswer, match=r"^q1: not correct yet\. That is not the right "
                                           r"choice") as info:
        check_choice(answer, token("B"), name="q1")
    assert "B" not in str(info.value).replace("q1", "")


def test_choice_several_letters_for_one_answer():
    with pytest.raises(WrongAnswer, match="single letter"):
        check_choice({"A", "B"}, token("B"))


@settings(max_examples=60, deadline=None)
@given(expected=st.sets(st.sampled_from("ABCDE"), min_size=1, max_size=5),
       given_=st.sets(st.sampled_from("ABCDE"), min_size=1, max_size=5))
def test_multi_select_is_set_equality(expected, given_):
    tok = token(frozenset(expected))
    if given_ == expected:
        check_choice(set(given_), tok)
        check_choice(sorted(c.lower() for c in given_), tok)      # a list, lower case
    else:
        with pytest.raises(WrongAnswer, match="not the right set of choices"):
            check_choice(set(given_), tok)


def test_choice_blank_prints_and_does_not_raise(capsys):
    check_choice(..., token({"A", "C"}), name="q2")
    out = capsys.readouterr().out
    assert out.startswith("… q2: not answered yet.")
    assert "A" not in out.split("(")[0].replace("answered", "")  # no letter given away


@pytest.mark.parametrize(("answer", "pattern"), [
    ("AB", "one letter"),
    ("A, C", r"give a set"),
    ("", "one letter"),
    ("1", "one letter"),
    (2, "a letter such as"),
    (None, "a letter such as"),
    (set(), "no choice selected"),
    ({"A", 3}, "every choice must be a letter"),
    ({"A", "CD"}, "one letter"),
])
def test_choice_invalid_answers_are_wrong_with_a_message(answer, pattern):
    with pytest.raises(WrongAnswer, match=pattern):
        check_choice(answer, token("B"), name="q")


def test_choice_outside_the_offered_letters():
    with pytest.raises(WrongAnswer, match="F is not one of the choices A, B, C, D"):
        check_choice("F", token("B"), choices="ABCD")
    with pytest.raises(ValueError, match=r"^choices: "):
        check_choice("B", token("B"), choices="abc")


def test_choice_token_kind_mismatch_is_an_author_error():
    with pytest.raises(ValueError, match="check_choice"):
        check(0.5, token("B"))
    with pytest.raises(ValueError, match=r"rc\.exercises\.check or check_prediction"):
        check_choice("B", token(0.5))


# --- symbolic -------------------------------------------------------------------------------

X_APP = beta * t_obs / (1 + beta)


@pytest.mark.parametrize("answer", [
    X_APP,
    t_obs - t_obs / (1 + beta),                       # equal after simplification
    sp.sqrt(beta**2) * t_obs / (1 + beta),            # needs beta > 0 (the domain)
    "beta*t_obs/(1 + beta)",                          # text
    "t_obs*beta^1/(beta + 1)",                        # ^ as a power
    sp.Symbol("beta") * sp.Symbol("t_obs") / (1 + sp.Symbol("beta")),   # no assumptions
    0.5 * 2 * X_APP,                                  # floats in the expression
])
def test_symbolic_equivalent_answers_pass(answer, capsys):
    check_symbolic(answer, token(X_APP), name="x_app")
    assert capsys.readouterr().out == "✓ x_app: correct.\n"


def test_symbolic_identity_simplify_may_not_prove_is_accepted(capsys):
    # (1 + beta)/sqrt(1 - beta^2) = sqrt((1 + beta)/(1 - beta)): the Doppler factor
    d = sp.sqrt((1 + beta) / (1 - beta))
    check_symbolic((1 + beta) / sp.sqrt(1 - beta**2), token(d), symbols="beta", name="D")
    assert "correct" in capsys.readouterr().out


@pytest.mark.parametrize(("answer", "pattern"), [
    (-X_APP, "wrong sign"),
    (2 * X_APP, "constant factor"),
    (X_APP + 1, "constant term"),
    ((1 + beta) / (beta * t_obs), "reciprocal"),
    (beta * t_obs / (1 - beta), "not equivalent"),
    ("beta*t_obs/(1 - beta)", "not equivalent"),
])
def test_symbolic_wrong_answers(answer, pattern):
    with pytest.raises(WrongAnswer, match=pattern) as info:
        check_symbolic(answer, token(X_APP), name="x_app")
    msg = str(info.value)
    assert msg.startswith("x_app: not correct yet.")
    assert "1 + beta" not in msg and "beta + 1" not in msg


def test_symbolic_verdict_agrees_with_independent_substitution():
    """Random rational functions: the check says correct exactly when the two agree."""
    rng = np.random.default_rng(3)
    for _ in range(15):
        c = [int(v) for v in rng.integers(1, 4, size=3)]
        expected = (c[0] * beta + c[1]) / (beta + c[2])
        for answer in (expected * (beta + 1) / (beta + 1), expected + beta**2 / 1000):
            # independent: exact rational substitution at beta = 1/3 and 2/7
            same = all(sp.Rational(0) == sp.nsimplify(answer - expected).subs(beta, q)
                       for q in (sp.Rational(1, 3), sp.Rational(2, 7)))
            if same:
                check_symbolic(answer, token(expected, kind="symbolic"), symbols="beta")
            else:
                with pytest.raises(WrongAnswer):
                    check_symbolic(answer, token(expected, kind="symbolic"), symbols="beta")


def test_symbolic_number_instead_of_expression():
    with pytest.raises(WrongAnswer, match="It is a number, but an expression in beta, t_obs"):
        check_symbolic(X_APP.subs({beta: 0.5, t_obs: 1}), token(X_APP))
    with pytest.raises(WrongAnswer, match="It is a number"):
        check_symbolic(0.333, token(X_APP))


def test_symbolic_unexpected_free_symbols():
    x = sp.Symbol("x")
    with pytest.raises(WrongAnswer, match=r"It contains x, which this exercise does not use "
                                          r"\(its symbols: beta, t_obs\)"):
        check_symbolic(X_APP + x, token(X_APP))
    with pytest.raises(WrongAnswer, match="uses gamma, which this exercise does not use"):
        check_symbolic("beta*gamma*t_obs", token(X_APP))
    # a symbol named like a sympy function is an ordinary symbol when the exercise uses it
    g = sp.Symbol("gamma", positive=True)
    check_symbolic("gamma*beta", token(g * beta),
                   symbols="beta gamma", domain={"gamma": (1.0, 5.0)})


@pytest.mark.parametrize(("text", "pattern"), [
    ("beta t_obs", "cannot read"),                       # implicit product
    ("beta*(t_obs", "cannot read"),
    ("__import__('os').system('true')", "not a function an answer may use|may only use"),
    ("beta.__class__", "may only use"),
    ("[beta]", "may only use"),
    ("lambda: 1", "may only use"),
    ("9**9**9", "nested numeric powers"),
    ("beta**100000", "exponent larger"),
    ("open('x')", "not a function an answer may use"),
    ("", "empty"),
    ("'beta'", "may only use"),
])
def test_symbolic_text_is_never_run_as_code(text, pattern):
    with pytest.raises(WrongAnswer, match=pattern):
        check_symbolic(text, token(X_APP), name="x_app")


def test_symbolic_other_invalid_answers():
    with pytest.raises(WrongAnswer, match="equation"):
        check_symbolic(sp.Eq(sp.Symbol("x_app"), X_APP), token(X_APP))
    with pytest.raises(WrongAnswer, match="single sympy expression"):
        check_symbolic(sp.Matrix([X_APP]), token(X_APP))
    with pytest.raises(WrongAnswer, match="must be a sympy expression"):
        check_symbolic(None, token(X_APP))
    with pytest.raises(WrongAnswer, match="undefined function"):
        check_symbolic(sp.Function("f")(beta) * t_obs, token(X_APP))


def test_symbolic_blank(capsys):
    check_symbolic(..., token(X_APP), name="x_app")
    out = capsys.readouterr().out
    assert out.startswith("… x_app: not answered yet.") and "beta" not in out


def test_symbolic_author_errors():
    with pytest.raises(ValueError, match=r"^symbols: "):
        check_symbolic(X_APP, token(X_APP), symbols="")
    with pytest.raises(ValueError, match=r"^domain: "):
        check_symbolic(X_APP, token(X_APP), domain={"beta": (1, 0)})
    with pytest.raises(ValueError, match=r"^domain: "):
        check_symbolic(X_APP, token(X_APP), domain={"zeta": (0, 1)})
    # the expected expression is not real anywhere in the domain
    with pytest.raises(ValueError, match=r"^domain: .*not real"):
        check_symbolic(beta, token(sp.sqrt(beta - 2)), symbols="beta")
    with pytest.raises(ValueError, match="check_symbolic"):
        check(1.0, token(X_APP))


def test_symbolic_removable_singularity_decided_by_simplify(capsys):
    b = sp.Symbol("b")
    # at b = 1 the answer is 0/0; simplify decides, the sampled points avoid b = 1 anyway
    check_symbolic((b**2 - 1) / (b - 1), token(b + 1), symbols="b",
                   domain={"b": (0.5, 1.5)})
    assert "correct" in capsys.readouterr().out


def test_seal_symbolic_from_text_and_kind():
    tok = token("beta/(1 + beta)")
    assert rc.exercises.token_info(tok)["kind"] == "symbolic"
    check_symbolic(beta / (beta + 1), tok, symbols="beta")
    assert rc.exercises.token_info(token("B"))["kind"] == "choice"
    assert rc.exercises.token_info(token("B", kind="symbolic"))["kind"] == "symbolic"
    assert rc.exercises.token_info(token(sp.sqrt(2)))["kind"] == "number"
    with pytest.raises(ValueError, match=r"^value: "):
        token(sp.Function("f")(beta))
    with pytest.raises(ValueError, match=r"^value: "):
        token("beta +", kind="symbolic")
    with pytest.raises(ValueError, match=r"^kind: "):
        token(1.0, kind="numeric")


# --- prediction ------------------------------------------------------------------------------

def test_prediction_right_invites_exploring(capsys):
    tok = token(0.75, label="nb99-ex7")
    check_prediction(0.72, tok, name="x_seen", explorer="explore_lightcone")
    out = capsys.readouterr().out
    assert out.startswith("✓ x_seen: your prediction 0.72 is within 10% of the true value.")
    assert "explore_lightcone" in out and "0.75" not in out


def test_prediction_wrong_raises_without_the_value():
    tok = token(0.75, label="nb99-ex8")
    with pytest.raises(WrongAnswer) as info:
        check_prediction(0.5, tok, name="x_seen", explorer="explore_lightcone")
    msg = str(info.value)
    assert msg.startswith("x_seen: not correct yet. Your prediction 0.5 is not within 10%")
    assert "explore_lightcone" in msg and "0.75" not in msg


def test_prediction_records_the_first_prediction(capsys):
    tok = token(2.0, label="nb99-ex9")
    with pytest.raises(WrongAnswer):
        check_prediction(1.0, tok)
    check_prediction(2.1, tok)                      # revised after moving the slider
    out = capsys.readouterr().out
    assert "revised: your first prediction was 1.0" in out


def test_prediction_blank_shows_nothing(capsys):
    tok = token(0.75, label="nb99-ex10")
    check_prediction(..., tok, name="x_seen", explorer="explore_lightcone")
    out = capsys.readouterr().out
    assert out.startswith("… x_seen: not answered yet.")
    assert "0.75" not in out and "explore_lightcone" in out


@settings(max_examples=100, deadline=None)
@given(e=st.floats(0.01, 100), rel=st.floats(-0.5, 0.5), rtol=st.sampled_from([0.05, 0.1]))
def test_prediction_tolerance_matches_definition(e, rel, rtol):
    p = e * (1 + rel)
    if abs(abs(p - e) - rtol * e) < 1e-9 * e:
        return                                       # on the boundary rounding decides
    tok = token(e, label="nb99-ex11")
    if abs(p - e) <= rtol * abs(e):
        check_prediction(p, tok, rtol=rtol)
    else:
        with pytest.raises(WrongAnswer):
            check_prediction(p, tok, rtol=rtol)


@pytest.mark.parametrize(("prediction", "pattern"), [
    ("0.7", "text"), (None, "None"), (True, "bool"), (1j, "real"), ([0.7, 0.1], "shape"),
])
def test_prediction_invalid(prediction, pattern):
    with pytest.raises(WrongAnswer, match=pattern):
        check_prediction(prediction, token(0.75, label="nb99-ex12"))


def test_prediction_author_errors():
    tok = token(0.75, label="nb99-ex13")
    with pytest.raises(ValueError, match=r"^rtol: "):
        check_prediction(0.7, tok, rtol=0.0)
    with pytest.raises(ValueError, match=r"^explorer: "):
        check_prediction(0.7, tok, explorer=3)
    with pytest.raises(ValueError, match="check_choice"):
        check_prediction(0.7, token("A"))


def test_numeric_kind_with_hand_tolerance(capsys):
    # rtol 1e-3, the course's tolerance for a hand computation: gamma at beta = 0.6 is 1.25
    tok = token(1 / math.sqrt(1 - 0.36), label="nb99-ex14")
    check(1.2504, tok, rtol=1e-3, name="gamma")
    with pytest.raises(WrongAnswer):
        check(1.252, tok, rtol=1e-3, name="gamma")
    check(..., tok, rtol=1e-3, name="gamma")
    with pytest.raises(WrongAnswer, match="text"):
        check("1.25", tok, rtol=1e-3, name="gamma")
    out = capsys.readouterr().out
    assert "✓ gamma: correct." in out and "not answered yet" in out
