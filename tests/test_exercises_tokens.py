"""Issue 14, item 3: answer tokens that do not give each other away.

rc1 tokens were the value's bytes XOR one fixed keystream: equal answers gave equal
tokens and one known (answer, token) pair decoded every other token. These tests state
the rc2 properties independently of the implementation: tokens of equal answers share no
body bytes beyond chance, their bytes look uniform and independent, the XOR attack with a
known pair decodes nothing, any edit is detected, and no function of the module hands out
the value.
"""

import base64
import hashlib
import inspect
import struct

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

import relcourse as rc
from relcourse.exercises import WrongAnswer, check, check_choice, check_symbolic, seal


def body(token):
    """The base64-decoded body (salt | ciphertext | tag) of an rc2 token."""
    b64 = token.rsplit(":", 1)[1]
    return base64.urlsafe_b64decode(b64 + "=" * (-len(b64) % 4))


def rc1_payload(value):
    """The plain bytes rc1 encoded for a float (ndim byte + float64), known to an attacker."""
    return struct.pack("<B", 0) + struct.pack("<d", value)


def test_token_format_binds_notebook_and_label():
    tok = seal(2.0, notebook="04_spheres_and_terrell_penrose", label="nb04-ex2")
    assert tok.startswith("rc2:04_spheres_and_terrell_penrose:nb04-ex2:")
    assert rc.exercises.token_info(tok) == {
        "notebook": "04_spheres_and_terrell_penrose", "label": "nb04-ex2", "kind": "number"}


@pytest.mark.parametrize(("notebook", "label"), [
    ("", "nb01-ex1"), ("01 intro", "nb01-ex1"), ("01", "nb01:ex1"), ("01", None),
    (3, "nb01-ex1"), ("a" * 101, "x"),
])
def test_seal_rejects_bad_names(notebook, label):
    with pytest.raises(ValueError, match=r"^(notebook|label): "):
        seal(1.0, notebook=notebook, label=label)


def test_equal_answers_give_unrelated_tokens():
    """2.0 in four notebooks (the issue's example): no shared body bytes beyond chance."""
    tokens = [seal(2.0, notebook=f"0{i}_x", label=f"nb0{i}-ex1") for i in range(4)]
    tokens += [seal(2.0, notebook="01_x", label="nb01-ex1") for _ in range(4)]  # same exercise
    bodies = [body(t) for t in tokens]
    assert len(set(tokens)) == len(tokens)
    n = len(bodies[0])
    assert all(len(b) == n for b in bodies)
    for i in range(len(bodies)):
        for j in range(i):
            same = sum(x == y for x, y in zip(bodies[i], bodies[j], strict=True))
            # independent uniform bytes: about n/256 equal by chance (n = 64: 0.25)
            assert same <= 4, (i, j, same)
            assert bodies[i][:4] != bodies[j][:4]        # no shared prefix of the body


def test_byte_statistics_look_uniform_and_independent():
    """1000 seals of one value: each body byte position is uniform (chi-square) and two
    positions are uncorrelated, as for random bytes; rc1 had a constant body."""
    n_tokens = 1000
    bodies = np.array([list(body(seal(0.5, notebook="01_x", label="nb01-ex1")))
                       for _ in range(n_tokens)], dtype=float)
    n_pos = bodies.shape[1]
    # chi-square over 16 bins of the high nibble per position; 15 dof: 99.9% quantile 37.7
    chi2 = []
    for k in range(n_pos):
        counts = np.bincount((bodies[:, k].astype(int) >> 4), minlength=16)
        expected = n_tokens / 16
        chi2.append(((counts - expected) ** 2 / expected).sum())
    chi2 = np.array(chi2)
    assert np.median(chi2) < 25 and np.sum(chi2 > 37.7) <= 2, chi2.round(1)
    # correlations between positions and between consecutive tokens: |r| ~ 1/sqrt(1000)
    corr = np.corrcoef(bodies.T)
    off = corr[~np.eye(n_pos, dtype=bool)]
    assert np.max(np.abs(off)) < 0.16
    lag = [np.corrcoef(bodies[:-1, k], bodies[1:, k])[0, 1] for k in range(n_pos)]
    assert np.max(np.abs(lag)) < 0.16
    # and the mean byte is that of uniform bytes (127.5, sd of the mean 2.3)
    assert abs(bodies.mean() - 127.5) < 3.0


def _xor(a, b):
    return bytes(x ^ y for x, y in zip(a, b, strict=False))


def test_known_pair_does_not_decode_another_token():
    """The XOR attack that broke rc1 recovers nothing from rc2.

    The attacker knows one (answer, token) pair and the payload layout (kind byte, length,
    ndim, float64): keystream = ciphertext XOR known payload. Applied to another token
    (another exercise with the same answer, or the same exercise sealed again), it yields
    a float that is not the answer, for every alignment of salt and ciphertext.
    """
    known_value = 2.0
    known = seal(known_value, notebook="01_x", label="nb01-ex3")
    layout = b"N" + struct.pack("<I", 9) + struct.pack("<B", 0) + struct.pack("<d", known_value)
    layout += bytes(-len(layout) % 16)
    kb = body(known)
    stream = _xor(kb[16:16 + len(layout)], layout)          # what the attacker recovers
    for other_value, nb, lab in ((2.0, "02_y", "nb02-ex1"), (2.0, "01_x", "nb01-ex3"),
                                 (0.75, "01_x", "nb01-ex4")):
        other = body(seal(other_value, notebook=nb, label=lab))
        guessed = _xor(other[16:16 + len(layout)], stream)
        assert guessed[:1] != b"N" or guessed[1:5] != layout[1:5]
        value = struct.unpack("<d", guessed[6:14])[0]
        assert value != other_value
    # rc1, for contrast: the same attack decodes every other rc1 token (the bug of issue 14)
    key = hashlib.sha256(b"relcourse.exercises sealed answer v1").digest()
    rc1 = [_xor(rc1_payload(v), key) for v in (known_value, 0.75)]
    stream1 = _xor(rc1[0], rc1_payload(known_value))
    assert struct.unpack("<d", _xor(rc1[1], stream1)[1:9])[0] == 0.75


def test_copied_token_across_exercises_is_detected():
    """The notebook and label are in the key: editing them breaks the integrity tag."""
    tok = seal(0.5, notebook="01_x", label="nb01-ex1")
    moved = tok.replace(":nb01-ex1:", ":nb01-ex2:")
    with pytest.raises(ValueError, match="integrity"):
        check(0.5, moved)
    with pytest.raises(ValueError, match="integrity"):
        check(0.5, tok.replace("rc2:01_x:", "rc2:02_x:"))


@settings(max_examples=200, deadline=None)
@given(data=st.data())
def test_any_edit_of_the_body_is_detected(data):
    tok = seal(data.draw(st.floats(-1e3, 1e3)), notebook="05_x", label="nb05-ex2")
    head, b64 = tok.rsplit(":", 1)
    i = data.draw(st.integers(0, len(b64) - 2))    # the last char carries padding bits
    new = data.draw(st.sampled_from("AQgwBRhx_-9z").filter(lambda c: c != b64[i]))
    edited = f"{head}:{b64[:i]}{new}{b64[i + 1:]}"
    with pytest.raises(ValueError, match=r"^token: .*(integrity|truncated)"):
        check(0.0, edited)
    with pytest.raises(ValueError, match=r"^token: "):
        check(..., edited)                         # also while the cell is unanswered


@pytest.mark.parametrize("cut", [1, 4, 10, 40])
def test_truncated_tokens_are_a_clear_error(cut):
    tok = seal(0.5, notebook="01_x", label="nb01-ex1")
    with pytest.raises(ValueError, match=r"^token: .*(truncated|integrity|not a token)"):
        check(0.5, tok[:-cut])


def test_rc1_tokens_name_the_migration_tool():
    with pytest.raises(ValueError) as info:
        check(2.0, "rc1:caENFziE_E-O")
    msg = str(info.value)
    assert "tools/migrate_tokens.py" in msg and "\n" not in msg
    for fn, answer in ((check_choice, "A"), (check_symbolic, sp.Symbol("beta"))):
        with pytest.raises(ValueError, match="migrate_tokens"):
            fn(answer, "rc1:caENFziE_E-O")


def test_no_function_of_the_module_returns_the_value():
    """Call every function of relcourse.exercises with a token (and the usual keyword
    arguments); none may return the sealed value, its float64 bytes or its letters."""
    value = 0.123456789
    tok = seal(value, notebook="01_x", label="nb01-ex1")
    choice_tok = seal({"B", "D"}, notebook="01_x", label="nb01-ex2")
    sym_tok = seal(sp.Symbol("beta") / 7, notebook="01_x", label="nb01-ex3")
    secret_bytes = struct.pack("<d", value)
    module = rc.exercises
    functions = [obj for _, obj in inspect.getmembers(module, inspect.isfunction)
                 if obj.__module__ == module.__name__]
    assert len(functions) > 20
    leaks = []
    for fn in functions:
        for args in ((tok,), ("token", tok), (tok, "number"), ("token", tok, "number"),
                     ("token", tok, "number", 0.1, lambda a, e, **kw: e, {}),
                     (choice_tok,), ("token", choice_tok), (sym_tok,), ("token", sym_tok)):
            try:
                out = fn(*args)
            except Exception:  # only successful returns can leak
                continue
            items = out if isinstance(out, tuple | list) else (out,)
            for item in items:
                if isinstance(item, float | np.floating | np.ndarray) and np.any(
                        np.isclose(item, value)):
                    leaks.append(fn.__name__)
                if isinstance(item, bytes | bytearray) and (
                        secret_bytes in item or b"BD" in item or b"Symbol" in item):
                    leaks.append(fn.__name__)
                if isinstance(item, str) and ("0.1234" in item or "BD" in item
                                              or "beta" in item):
                    leaks.append(fn.__name__)
                if isinstance(item, sp.Basic):
                    leaks.append(fn.__name__)
    assert not leaks, sorted(set(leaks))


def test_the_checks_reject_a_perturbed_value_of_every_kind():
    tok = seal([0.25, -1.5], notebook="01_x", label="nb01-ex1")
    check([0.25, -1.5], tok)
    with pytest.raises(WrongAnswer):
        check([0.25, -1.5 * (1 + 1e-5)], tok)
    letters = seal("C", notebook="01_x", label="nb01-ex2")
    with pytest.raises(WrongAnswer):
        check_choice("D", letters)
    expr = seal("sqrt(1 - beta**2)", notebook="01_x", label="nb01-ex3")
    check_symbolic("(1 - beta**2)**(1/2)", expr, symbols="beta")
    with pytest.raises(WrongAnswer):
        check_symbolic("sqrt(1 - beta**3)", expr, symbols="beta")


def test_equal_choices_and_expressions_also_give_unrelated_tokens():
    for value in ("A", sp.Symbol("beta") + 1):
        a = body(seal(value, notebook="01_x", label="nb01-ex1"))
        b = body(seal(value, notebook="01_x", label="nb01-ex1"))
        assert sum(x == y for x, y in zip(a, b, strict=True)) <= 4
