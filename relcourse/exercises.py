r"""Checking the answers of the course exercises.

Every auto-checked exercise of the course notebooks ends with an *answer cell* (tagged
``answer``) that the student fills in, and the worked solution checks itself the same way::

    t_em = ...                                   # the student replaces ... with an answer
    rc.exercises.check(t_em, "rc2:01_seeing_is_not_measuring:nb01-ex2:...", name="t_em")

One check per kind of exercise (``metadata.relcourse.kind`` of the exercise cell; see
``docs/exercises.md``):

================  ==========================  ============================================
kind              check                       the answer
================  ==========================  ============================================
``numeric``       :func:`check`               a number or an array, within a tolerance
``choice``        :func:`check_choice`        a letter ``"B"``, or a set ``{"A", "C"}``
``symbolic``      :func:`check_symbolic`      a sympy expression (or a string), compared by
                                              sympy equivalence, not at one number
``predict``       :func:`check_prediction`    a number predicted *before* moving a slider
``open``          (none)                      graded by the teacher with a rubric
================  ==========================  ============================================

Their behaviour is chosen for a course that is also tested in CI:

- **A wrong answer raises** :class:`WrongAnswer` (a subclass of :class:`AssertionError`),
  whose message names the answer and gives a hint (wrong sign, degrees instead of radians,
  wrong shape, a symbol the exercise does not use, ...) but never the expected value. A
  worked solution that stops agreeing with the library therefore fails the notebook run in
  CI instead of printing a message nobody reads.
- **An unanswered placeholder does not raise**: while the answer is still ``...``
  (Ellipsis), every check only prints "not answered yet", so a student notebook, whose
  answer cells hold ``...``, runs from top to bottom.
- **No solution leak**: the expected value is given as a *sealed token* made by
  :func:`seal` (``"rc2:<notebook>:<label>:<body>"``), so the answer is not readable in the
  answer cell, and no message prints it. No function of this module returns or prints the
  value of a token: the checks decode it internally and only say right or wrong.

The rc2 token of one exercise is encrypted with a key derived from a library secret, the
notebook stem, the exercise label and a random salt (HMAC-SHA256), and carries an
integrity tag: equal answers give unrelated tokens, one known (answer, token) pair reveals
nothing about another token, and an edited or truncated token is a clear error. This keeps
answers from *casual reading*; it is not secrecy against a student who reads this module
(the secret is in it). For graded work, nbgrader keeps the answers out of the students'
files altogether (``relcourse assign --nbgrader``).

This module belongs to the physics core layer (numpy, sympy and the standard library).

Notes
-----
Not a formula of the source paper (Bajaj, *Visual Appearance of Extended Objects in
Special Relativity*): a course helper. The numeric comparison is that of
:func:`numpy.isclose` (asymmetric: the tolerance scales with the expected value).

Examples
--------
>>> import relcourse as rc
>>> token = rc.exercises.seal(2 / 3, notebook="01_seeing_is_not_measuring", label="nb01-ex9")
>>> rc.exercises.check(2 / 3, token, name="t_em")
✓ t_em: correct.
>>> rc.exercises.check(..., token, name="t_em")
… t_em: not answered yet. Replace ... with your answer and run the cell again.
"""

__all__ = [
    "WrongAnswer",
    "check",
    "check_choice",
    "check_prediction",
    "check_symbolic",
    "seal",
    "token_info",
]

import ast
import base64
import functools
import hashlib
import hmac
import math
import re
import secrets
import struct
import zlib

import numpy as np


class _Sympy:
    """sympy, imported on first use (``import relcourse`` stays light)."""

    def __getattr__(self, name):
        import sympy

        return getattr(sympy, name)


sp = _Sympy()

_CLOSE = 1e-2  # "close but not within the tolerance" threshold (relative)

# --- rc2 tokens -----------------------------------------------------------------------------
#
# token = "rc2:" notebook ":" label ":" base64url(salt | ciphertext | tag)
# master = HMAC-SHA256(_SECRET, "rc2" 0 notebook 0 label 0 salt)
# ciphertext = payload XOR HMAC-SHA256(HMAC(master, "encrypt"), counter) blocks
# tag = HMAC-SHA256(HMAC(master, "authenticate"), prefix | salt | ciphertext)[:16]
# payload = kind byte (N number, C choice, S symbolic) | uint32 length | data | zero padding
# to a multiple of 16 bytes.

_PREFIX = "rc2:"
_OLD_PREFIX = "rc1:"
_SECRET = hashlib.sha256(b"relcourse.exercises rc2 library secret").digest()
_SALT_BYTES = 16
_TAG_BYTES = 16
_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,99}")
_TOKEN = re.compile(r"rc2:(?P<nb>[^:]*):(?P<label>[^:]*):(?P<body>[A-Za-z0-9_-]*)")
_KINDS = {"number": b"N", "choice": b"C", "symbolic": b"S"}
_KIND_OF = {v: k for k, v in _KINDS.items()}
_USE = {"number": "check or check_prediction", "choice": "check_choice",
        "symbolic": "check_symbolic"}
_BLANK = object()  # the verdict "not answered yet"
# Raw-deflate dictionary for the srepr of sealed expressions (keeps symbolic tokens short).
_ZDICT = (b"Float('', precision=53)sqrtexplogsincostanAbsRational(1, 2)Integer(-1)Integer(1)"
          b"Integer(2)Pow(Add(Mul(Symbol('t_obs')Symbol('beta'), ")


class WrongAnswer(AssertionError):
    """An answer that does not agree with the expected value (raised by the checks).

    The message names the answer and gives a hint; it never contains the expected value.
    It subclasses :class:`AssertionError`, so a failing worked solution fails a test run.

    Examples
    --------
    >>> import relcourse as rc
    >>> try:
    ...     rc.exercises.check(-0.5, 0.5, name="x_app")
    ... except rc.exercises.WrongAnswer as err:
    ...     print(err)
    x_app: not correct yet. The size is right but the sign is wrong: which way does the
    point move, and where is the observer (at the origin)?
    """


def _keys(notebook, label, salt):
    info = b"rc2\0" + notebook.encode() + b"\0" + label.encode() + b"\0" + salt
    master = hmac.new(_SECRET, info, hashlib.sha256).digest()
    return (hmac.new(master, b"encrypt", hashlib.sha256).digest(),
            hmac.new(master, b"authenticate", hashlib.sha256).digest())


def _keystream(key, n):
    blocks = (hmac.new(key, struct.pack("<I", i), hashlib.sha256).digest()
              for i in range(-(-n // 32)))
    return b"".join(blocks)[:n]


def _xor(data, stream):
    return bytes(b ^ k for b, k in zip(data, stream, strict=True))


def _tag(mac_key, head, salt, ciphertext):
    return hmac.new(mac_key, head.encode() + salt + ciphertext, hashlib.sha256).digest()[
        :_TAG_BYTES]


def _check_name(param, value):
    if not isinstance(value, str) or not _NAME.fullmatch(value):
        raise ValueError(
            f"{param}: must be a notebook stem or exercise label made of letters, digits, "
            f"'_', '.' and '-' (at most 100 characters, no ':'); got {value!r}"
        )
    return value


def _encode_number(value):
    arr = _strict_real_array("value", value, ValueError)
    if arr.ndim > 32:
        raise ValueError(f"value: at most 32 dimensions; got {arr.ndim}")
    header = struct.pack(f"<B{arr.ndim}I", arr.ndim, *arr.shape)
    return header + np.ascontiguousarray(arr, dtype="<f8").tobytes()


def _letters(param, value, error):
    """A choice as (multi, sorted letters); ``error(message)`` raised if invalid."""
    if isinstance(value, str | np.str_):
        text = str(value).strip().upper()
        if len(text) == 1 and "A" <= text <= "Z":
            return False, text
        if re.fullmatch(r"[A-Za-z](\s*[,;\s]\s*[A-Za-z])+", str(value).strip()):
            raise error(f"{param}: must be one letter; for several choices give a set, "
                        f'e.g. {{"A", "C"}} (got {_describe(value)})')
        raise error(f'{param}: must be one letter such as "B" (got {_describe(value)})')
    if isinstance(value, set | frozenset | list | tuple):
        letters = set()
        for el in value:
            if not isinstance(el, str | np.str_):
                raise error(f'{param}: every choice must be a letter such as "B" '
                            f"(got {_describe(el)})")
            letters.add(_letters(param, el, error)[1])
        if not letters:
            raise error(f"{param}: no choice selected (an empty set)")
        return True, "".join(sorted(letters))
    raise error(f'{param}: must be a letter such as "B", or a set of letters such as '
                f'{{"A", "C"}}; got {type(value).__name__}')


def _encode_choice(value):
    multi, letters = _letters("value", value, ValueError)
    return bytes([int(multi)]) + letters.encode("ascii")


def _plain(expr):
    """``expr`` with every symbol replaced by an assumption-free symbol of the same name."""
    return expr.xreplace({s: sp.Symbol(s.name) for s in expr.free_symbols})


def _encode_symbolic(value):
    if isinstance(value, str):
        expr = _parse_text("value", value, None, ValueError)
    elif isinstance(value, sp.Expr) and not isinstance(value, sp.MatrixBase):
        expr = value
        _check_functions("value", expr, ValueError)
    else:
        raise ValueError(f"value: a symbolic answer must be a sympy expression or a string; "
                         f"got {type(value).__name__}")
    text = sp.srepr(_plain(expr))
    try:
        back = _from_srepr(text)
    except ValueError as exc:
        raise ValueError(f"value: cannot be sealed: {exc}") from None
    if back != _plain(expr):  # pragma: no cover - srepr round trip is exact for our nodes
        raise ValueError("value: cannot be sealed: the expression does not round-trip")
    packer = zlib.compressobj(9, zlib.DEFLATED, -15, zdict=_ZDICT)
    return packer.compress(text.encode("utf-8")) + packer.flush()


def _inflate(data):
    unpacker = zlib.decompressobj(-15, zdict=_ZDICT)
    return unpacker.decompress(data, 1_000_000).decode("utf-8")


def _infer_kind(value):
    if isinstance(value, sp.Basic) and not isinstance(value, sp.Number) and (
            value.free_symbols or not value.is_number):
        return "symbolic"
    if isinstance(value, set | frozenset):
        return "choice"
    if isinstance(value, str):
        try:
            float(value)
            return "number"          # text of a number: rejected by the number encoder
        except ValueError:
            pass
        return "choice" if re.fullmatch(r"\s*[A-Z]\s*", value) else "symbolic"
    if isinstance(value, list | tuple) and value and all(isinstance(v, str) for v in value):
        return "choice"
    return "number"


def seal(value, *, notebook, label, kind=None):
    """Seal an expected answer in a token bound to one exercise.

    Parameters
    ----------
    value : float, array_like, str, set of str, or sympy expression
        The expected answer: a real number or array (``numeric`` and ``predict``
        exercises; NaN allowed for a point that is not visible), a choice letter ``"B"``
        or a set of letters ``{"A", "C"}`` (``choice``), or a sympy expression or its
        text ``"beta/(1 + beta)"`` (``symbolic``).
    notebook : str
        The notebook's stem, e.g. ``"04_spheres_and_terrell_penrose"``.
    label : str
        The exercise label, e.g. ``"nb04-ex2"``.
    kind : {"number", "choice", "symbolic"}, optional
        What ``value`` is; inferred when omitted: numbers and arrays are ``"number"``, a
        single capital letter or a set of letters ``"choice"``, a sympy expression with
        symbols or any other text ``"symbolic"``.

    Returns
    -------
    str
        A token ``"rc2:<notebook>:<label>:<body>"`` for the exercise's check.

    Raises
    ------
    ValueError
        If ``value`` is not of the given kind, or ``notebook`` or ``label`` is not a
        plain name (letters, digits, ``_ . -``).

    Notes
    -----
    The body is ``salt | ciphertext | tag`` in URL-safe base64. A 16-byte random salt, the
    notebook and the label select the key (HMAC-SHA256 of a library secret), so sealing
    the same answer twice, or for two exercises, gives unrelated tokens. The ciphertext is
    the value's canonical encoding (float64 bytes; sorted letters; sympy ``srepr``) XOR an
    HMAC-SHA256 keystream; the 16-byte tag (HMAC-SHA256) makes any edit of the token,
    including of its notebook or label, a clear error in the checks. Anyone who reads
    this module can still decode a token: it hides answers from a glance, nothing more.

    Examples
    --------
    >>> import relcourse as rc
    >>> token = rc.exercises.seal(1 / 3, notebook="01_seeing_is_not_measuring",
    ...                           label="nb01-ex1")
    >>> token.startswith("rc2:01_seeing_is_not_measuring:nb01-ex1:"), "0.333" in token
    (True, False)
    >>> token == rc.exercises.seal(1 / 3, notebook="01_seeing_is_not_measuring",
    ...                            label="nb01-ex1")
    False
    >>> rc.exercises.check(1 / 3, token, name="x_app")
    ✓ x_app: correct.
    """
    notebook = _check_name("notebook", notebook)
    label = _check_name("label", label)
    if kind is None:
        kind = _infer_kind(value)
    if kind not in _KINDS:
        raise ValueError(f"kind: must be one of 'number', 'choice', 'symbolic' or None; "
                         f"got {kind!r}")
    data = {"number": _encode_number, "choice": _encode_choice,
            "symbolic": _encode_symbolic}[kind](value)
    payload = _KINDS[kind] + struct.pack("<I", len(data)) + data
    payload += bytes(-len(payload) % 16)
    salt = secrets.token_bytes(_SALT_BYTES)
    enc_key, mac_key = _keys(notebook, label, salt)
    ciphertext = _xor(payload, _keystream(enc_key, len(payload)))
    head = f"{_PREFIX}{notebook}:{label}:"
    tag = _tag(mac_key, head, salt, ciphertext)
    return head + base64.urlsafe_b64encode(salt + ciphertext + tag).decode().rstrip("=")


def _split_token(param, token):
    """(head, notebook, label, salt, ciphertext, tag) of a token; ValueError if malformed."""
    short = f"{token[:40]!r}" + ("..." if len(token) > 40 else "")
    if token.startswith(_OLD_PREFIX):
        raise ValueError(
            f"{param}: {short} is an old rc1 token, which is no longer accepted (it gave "
            f"answers away); re-seal it with `python tools/migrate_tokens.py notebooks/` "
            f"or tools/seal_answers.py"
        )
    match = _TOKEN.fullmatch(token)
    if not match:
        raise ValueError(f"{param}: {short} is not a token made by relcourse.exercises.seal "
                         f"(expected 'rc2:<notebook>:<label>:<body>')")
    for part in ("nb", "label"):
        if not _NAME.fullmatch(match[part]):
            raise ValueError(f"{param}: {short} has an invalid notebook or label part")
    body = match["body"]
    try:
        raw = base64.urlsafe_b64decode(body + "=" * (-len(body) % 4))
    except ValueError:
        raw = b""
    if len(raw) < _SALT_BYTES + 16 + _TAG_BYTES or (len(raw) - _SALT_BYTES - _TAG_BYTES) % 16:
        raise ValueError(f"{param}: {short} is truncated or corrupted (its body has the "
                         f"wrong length); copy the whole token, or make it again with "
                         f"tools/seal_answers.py")
    head = token[: len(token) - len(body)]
    return (head, match["nb"], match["label"], raw[:_SALT_BYTES],
            raw[_SALT_BYTES:-_TAG_BYTES], raw[-_TAG_BYTES:])


def token_info(token):
    """The exercise a token belongs to, and the kind of its answer (never the answer).

    Parameters
    ----------
    token : str
        A token made by :func:`seal`.

    Returns
    -------
    dict
        ``{"notebook": ..., "label": ..., "kind": "number" | "choice" | "symbolic"}``.

    Raises
    ------
    ValueError
        If ``token`` is not a valid rc2 token (malformed, edited or an old rc1 token).

    Examples
    --------
    >>> import relcourse as rc
    >>> token = rc.exercises.seal({"A", "C"}, notebook="04_spheres", label="nb04-ex3")
    >>> rc.exercises.token_info(token)
    {'notebook': '04_spheres', 'label': 'nb04-ex3', 'kind': 'choice'}
    """
    if not isinstance(token, str):
        raise ValueError(f"token: must be a string made by seal; got {type(token).__name__}")
    head, notebook, label, salt, ciphertext, tag = _split_token("token", token)
    enc_key, mac_key = _keys(notebook, label, salt)
    if not hmac.compare_digest(tag, _tag(mac_key, head, salt, ciphertext)):
        raise ValueError("token: failed its integrity check (edited or corrupted)")
    first = _xor(ciphertext[:1], _keystream(enc_key, 1))
    return {"notebook": notebook, "label": label, "kind": _KIND_OF.get(first, "unknown")}


def _verdict(param, token, kind, answer, compare, options):
    """Open ``token`` and compare ``answer`` with its value; return a verdict, not a value.

    The verdict is ``None`` (correct), a hint string without the value (wrong), or
    ``_BLANK`` (``answer`` is ``...``, once the token is known to be valid).
    ``compare`` is one of this module's comparison functions (``_compare_*``); the
    decoded value never leaves this function other than into it.
    """
    if compare not in (_compare_numbers, _compare_choices, _compare_symbolic):
        raise ValueError("compare: must be one of relcourse.exercises' comparisons")
    head, notebook, label, salt, ciphertext, tag = _split_token(param, token)
    enc_key, mac_key = _keys(notebook, label, salt)
    if not hmac.compare_digest(tag, _tag(mac_key, head, salt, ciphertext)):
        raise ValueError(
            f"{param}: {token[:40]!r}... failed its integrity check: the token was edited or "
            f"corrupted (or its notebook/label part changed); copy it again or make a new "
            f"one with tools/seal_answers.py"
        )
    payload = _xor(ciphertext, _keystream(enc_key, len(ciphertext)))
    found = _KIND_OF.get(payload[:1], "unknown")
    if found != kind:
        raise ValueError(f"{param}: this token holds a {found} answer; check it with "
                         f"rc.exercises.{_USE.get(found, 'check')}")
    (size,) = struct.unpack_from("<I", payload, 1)
    data = payload[5:5 + size]
    if kind == "number":
        ndim = data[0]
        shape = struct.unpack_from(f"<{ndim}I", data, 1)
        expected = np.frombuffer(data[1 + 4 * ndim:], dtype="<f8").astype(float).reshape(shape)
    elif kind == "choice":
        expected = (bool(data[0]), data[1:].decode("ascii"))
    else:
        expected = _from_srepr(_inflate(data))
    if answer is ...:
        return _BLANK
    return compare(answer, expected, **options)


# --- numbers ----------------------------------------------------------------------------------

def _describe(value):
    text = repr(value)
    return text if len(text) <= 30 else text[:27] + "..."


def _number_element(name, el, error):
    """One element of an answer or expected value as a float; ``error`` otherwise.

    Text, bools, None and complex numbers are never numbers here (``True`` is not 1 and
    ``"0.5"`` is not 0.5); a sympy expression must have no free symbols.
    """
    if el is None:
        raise error(f"{name}: must be a number, not None")
    if isinstance(el, list | tuple | np.ndarray):
        raise error(f"{name}: must be a number or a rectangular array of numbers")
    if isinstance(el, str | bytes | np.str_ | np.bytes_):
        raise error(f"{name}: must be a number, not text ({_describe(el)})")
    if isinstance(el, bool | np.bool_):
        raise error(f"{name}: must be a number, not a bool ({el!r})")
    if isinstance(el, complex | np.complexfloating):
        raise error(f"{name}: must be real; got a complex value")
    if isinstance(el, float | int | np.floating | np.integer):
        try:
            return float(el)
        except OverflowError:
            raise error(f"{name}: must be a number within the float64 range") from None
    free = getattr(el, "free_symbols", None)
    if free:
        names = ", ".join(sorted(str(sym) for sym in free))
        raise error(
            f"{name}: is a symbolic expression with free symbols ({names}); "
            f"substitute numbers first, e.g. expr.subs({{...}}), then float(...)"
        )
    try:
        return float(el)
    except OverflowError:
        raise error(f"{name}: must be a number within the float64 range") from None
    except (TypeError, ValueError):
        raise error(
            f"{name}: must be a real number; got {type(el).__name__} {_describe(el)}"
        ) from None


def _strict_real_array(name, value, error):
    """``value`` as a float64 array of real numbers (no text, bools, None, complex)."""
    if value is None:
        raise error(f"{name}: must be a number or an array of numbers, not None")
    if isinstance(value, str | bytes | np.str_ | np.bytes_):
        raise error(f"{name}: must be a number or an array of numbers, not text "
                    f"({_describe(value)})")
    if isinstance(value, bool | np.bool_):
        raise error(f"{name}: must be a number, not a bool ({value!r})")
    if isinstance(value, np.ndarray):
        arr = value
    else:
        try:
            arr = np.asarray(value, dtype=object)
        except ValueError:
            raise error(f"{name}: must be a number or a rectangular array of numbers") from None
        if arr.dtype != object:  # pragma: no cover - numpy always honours dtype=object
            arr = arr.astype(object)
    kind = arr.dtype.kind
    if kind in "US":
        raise error(f"{name}: must be numbers, not text ({_describe(value)})")
    if kind == "b":
        raise error(f"{name}: must be numbers, not bools ({_describe(value)})")
    if kind == "c":
        raise error(f"{name}: must be real; got a complex value")
    if kind in "iuf":
        return arr.astype(float)
    if kind != "O":
        raise error(f"{name}: must be numbers; got an array of dtype {arr.dtype}")
    flat = [_number_element(name, el, error) for el in arr.ravel().tolist()]
    return np.array(flat, dtype=float).reshape(arr.shape)


def _check_tolerance(name, value):
    if isinstance(value, bool) or not isinstance(value, int | float | np.floating | np.integer):
        raise ValueError(f"{name}: must be a real number >= 0; got {value!r}")
    if not (math.isfinite(value) and value >= 0):
        raise ValueError(f"{name}: must be a finite number >= 0; got {value!r}")
    return float(value)


def _close(a, e, rtol, atol):
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        return np.isclose(a, e, rtol=rtol, atol=atol, equal_nan=True)


def _hint(a, e, rtol, atol):
    """One sentence about what may be wrong; it must not reveal ``e``."""
    finite = np.isfinite(e)
    if np.any(np.isnan(a) & ~np.isnan(e)):
        return "It contains NaN where a number is expected (a 0/0, or a point not yet visible?)."
    if np.any(np.isinf(a) & finite):
        return "It contains an infinity where a finite number is expected (a division by 0?)."
    nonzero = finite & (e != 0)
    if np.any(nonzero):
        if np.all(_close(-a, e, rtol, atol)):
            return ("The size is right but the sign is wrong: which way does the point move, "
                    "and where is the observer (at the origin)?")
        with np.errstate(over="ignore", under="ignore"):
            deg, rad = np.degrees(a), np.radians(a)
        if np.all(_close(deg, e, rtol, atol)):
            return "It looks like radians where degrees are expected (np.degrees converts)."
        if np.all(_close(rad, e, rtol, atol)):
            return "It looks like degrees where radians are expected (np.radians converts)."
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            if np.all(_close(np.where(a != 0, 1.0 / a, np.inf), e, rtol, atol)):
                return "It looks like the reciprocal of the expected quantity."
        for factor in (2.0, 0.5):
            with np.errstate(over="ignore"):
                scaled = factor * a
            if np.all(_close(scaled, e, rtol, atol)):
                return "It is off by a factor of 2: check for a missing or extra factor of 2."
        if np.all(_close(a, e, _CLOSE, atol)):
            return ("It is close but outside the tolerance: keep full precision (do not round "
                    "intermediate results) and check small terms.")
    return "It is not close: check the formula, the units (c = 1) and the sign conventions."


class _Wrong(Exception):
    """Internal: an invalid answer (turned into WrongAnswer with the right prefix)."""


def _not_numeric(message):
    # "<name>: must be ..." -> "It must be ..."
    return _Wrong("It " + message.split(": ", 1)[1] + ".")


def _compare_numbers(answer, expected, *, rtol, atol, name):
    """None if ``answer`` agrees with the array ``expected``; else a hint (no value)."""
    if answer is None:
        return "The answer is None: did a function forget to `return` its result?"
    try:
        a = _strict_real_array(name, answer, _not_numeric)
    except _Wrong as exc:
        return str(exc)
    e = expected
    if a.shape != e.shape:
        if np.squeeze(a).shape == np.squeeze(e).shape:
            a = a.reshape(e.shape)
        else:
            want = "a single number" if e.ndim == 0 else f"an array of shape {e.shape}"
            return f"Expected {want}; got shape {a.shape}."
    if np.all(_close(a, e, rtol, atol)):
        return None
    text = _hint(a, e, rtol, atol)
    if e.size > 1:
        bad = int(np.count_nonzero(~_close(a, e, rtol, atol)))
        text = f"{bad} of {e.size} elements disagree. {text}"
    return text


def _check_common(name, hint):
    if not isinstance(name, str) or not name:
        raise ValueError(f"name: must be a non-empty string; got {name!r}")
    if hint is not None and not isinstance(hint, str):
        raise ValueError(f"hint: must be a string or None; got {type(hint).__name__}")


def _is_token(value):
    return isinstance(value, str) and re.match(r"rc\d+:", value) is not None


def _raise_wrong(name, text, hint=None):
    extra = f" Hint: {hint}" if hint else ""
    raise WrongAnswer(f"{name}: not correct yet. {text}{extra}")


def _blank(name, what="your answer"):
    print(f"… {name}: not answered yet. Replace ... with {what} and run the cell again.")


def check(answer, token, *, rtol=1e-6, atol=0.0, name="answer", hint=None):
    r"""Check a numeric answer; print a pass message, or raise :class:`WrongAnswer`.

    .. math:: |a_i - e_i| \le \mathrm{atol} + \mathrm{rtol}\,|e_i| \quad\text{for every } i

    Parameters
    ----------
    answer : float, array_like, sympy number, or ``...``
        The student's answer. ``...`` (the placeholder of an answer cell) means "not
        answered yet": a message is printed and nothing is raised.
    token : str, float or array_like
        A token made by :func:`seal` (keeps the number out of the answer cell), or the
        expected value itself (for checks whose value is no secret, e.g. in a worked
        solution).
    rtol, atol : float, optional
        Relative and absolute tolerance, both >= 0 (defaults 1e-6 and 0; 1e-3 is the
        course's choice where a hand computation is expected).
    name : str, optional
        What the answer is called in the messages, e.g. ``"t_em"``.
    hint : str, optional
        An extra, exercise-specific hint appended to the message of a wrong answer.

    Returns
    -------
    None
        On success it prints ``✓ <name>: correct.``

    Raises
    ------
    WrongAnswer
        If the answer is not within the tolerance, has the wrong shape, is not numeric, or
        contains NaN where a number is expected. The message never contains the expected
        value.
    ValueError
        If ``token``, ``rtol``, ``atol`` or ``name`` is invalid (an error of the exercise's
        author, not of the student): an edited, truncated or old ``rc1:`` token, a token of
        another kind, or an expected value that is not real numbers (NaN is allowed, for a
        point that is not visible).

    Notes
    -----
    Only real numbers count as answers: text (``"0.5"``, ``b"0.5"``, ``["0.5"]``), bools
    (``True`` is not 1), ``None`` and complex values are wrong answers with a message
    saying so. A NaN in the expected value (a point that is not visible) must be matched
    by a NaN; elsewhere NaN never matches. sympy numbers and expressions without free
    symbols are accepted. A course helper, not a formula of the paper. Shapes must agree,
    except for length-1 axes (a sympy column ``Matrix`` is accepted for a flat vector).

    Examples
    --------
    >>> import relcourse as rc
    >>> beta = 0.5
    >>> rc.exercises.check(beta / (1 + beta), 1 / 3, name="x_app")
    ✓ x_app: correct.
    >>> token = rc.exercises.seal([0.75, 0.0, 0.0], notebook="02_lines", label="nb02-ex1")
    >>> rc.exercises.check([0.75, 0, 0], token, name="x")
    ✓ x: correct.
    >>> rc.exercises.check(0.3334, 1 / 3, name="x_app")
    Traceback (most recent call last):
      ...
    relcourse.exercises.WrongAnswer: x_app: not correct yet. It is close but outside the
    tolerance: keep full precision (do not round intermediate results) and check small terms.
    """
    __tracebackhide__ = True  # pytest and IPython hide this frame: the student sees the message
    _check_common(name, hint)
    options = {"rtol": _check_tolerance("rtol", rtol), "atol": _check_tolerance("atol", atol),
               "name": name}
    if isinstance(token, str):
        if not _is_token(token):
            raise ValueError(
                f"token: a string must be a token made by relcourse.exercises.seal "
                f"(starting with {_PREFIX!r}); got {token[:16]!r}"
            )
        verdict = _verdict("token", token, "number", answer, _compare_numbers, options)
    else:
        expected = _strict_real_array("token", token, ValueError)
        verdict = _BLANK if answer is ... else _compare_numbers(answer, expected, **options)
    if verdict is _BLANK:
        _blank(name)
    elif verdict is None:
        print(f"✓ {name}: correct.")
    else:
        _raise_wrong(name, verdict, hint)


# --- choices ------------------------------------------------------------------------------------

def _compare_choices(answer, expected, *, choices, name):
    multi, letters = expected
    try:
        _, given = _letters(name, answer, _not_numeric)
    except _Wrong as exc:
        return str(exc)
    if choices is not None:
        outside = sorted(set(given) - set(choices))
        if outside:
            return (f"{', '.join(outside)} is not one of the choices "
                    f"{', '.join(choices)}.")
    if not multi and len(given) > 1:
        return "This question has one answer: choose a single letter."
    if given == letters:
        return None
    if multi:
        return ("That is not the right set of choices: judge each statement on its own "
                "(select every one that is true, and only those).")
    return "That is not the right choice: reread the question and each of the choices."


def check_choice(choice, token, *, name="choice", choices=None):
    """Check the answer to a multiple-choice question.

    Parameters
    ----------
    choice : str, set of str, or ``...``
        The letter of the chosen answer, e.g. ``"B"`` (case and surrounding spaces do not
        matter), or, where several choices are right, the set of letters, e.g.
        ``{"A", "C"}`` (a list or tuple is read as a set). ``...`` means "not answered
        yet".
    token : str
        A token made by :func:`seal` from the right letter or set of letters (the
        letter itself is accepted too, for examples whose answer is no secret).
    name : str, optional
        What the answer is called in the messages.
    choices : str, optional
        The letters offered, e.g. ``"ABCD"``; a letter outside them is then a wrong answer
        that says so. By default any letter A-Z is a valid (maybe wrong) choice.

    Returns
    -------
    None
        On success it prints ``✓ <name>: correct.``

    Raises
    ------
    WrongAnswer
        A wrong letter or set, several letters for a one-answer question, or an answer
        that is not a letter (a number, ``"AB"``, an empty set). The message does not say
        which letter is right.
    ValueError
        If ``token`` is invalid, holds an answer that is not a choice, or ``name`` or
        ``choices`` is invalid.

    Examples
    --------
    >>> import relcourse as rc
    >>> token = rc.exercises.seal("B", notebook="04_spheres", label="nb04-ex1")
    >>> rc.exercises.check_choice("b", token, name="choice")
    ✓ choice: correct.
    >>> several = rc.exercises.seal({"A", "C"}, notebook="04_spheres", label="nb04-ex2")
    >>> rc.exercises.check_choice({"C", "A"}, several)
    ✓ choice: correct.
    >>> rc.exercises.check_choice({"A"}, several)
    Traceback (most recent call last):
      ...
    relcourse.exercises.WrongAnswer: choice: not correct yet. That is not the right set of
    choices: judge each statement on its own (select every one that is true, and only those).
    """
    __tracebackhide__ = True
    _check_common(name, None)
    if choices is not None:
        if not isinstance(choices, str) or not re.fullmatch(r"[A-Z]+", choices):
            raise ValueError(f'choices: must be the capital letters offered, e.g. "ABCD"; '
                             f"got {choices!r}")
    options = {"choices": choices, "name": name}
    if _is_token(token):
        verdict = _verdict("token", token, "choice", choice, _compare_choices, options)
    else:
        expected = _letters("token", token, ValueError)
        verdict = _BLANK if choice is ... else _compare_choices(choice, expected, **options)
    if verdict is _BLANK:
        _blank(name, 'your choice (a letter such as "B")')
    elif verdict is None:
        print(f"✓ {name}: correct.")
    else:
        _raise_wrong(name, verdict)


# --- symbolic answers -----------------------------------------------------------------------------

@functools.cache
def _functions():
    """Functions and constants a typed answer may use (the names sympy prints)."""
    out = {name: getattr(sp, name)
           for name in ("sqrt", "exp", "log", "sin", "cos", "tan", "asin", "acos", "atan",
                        "atan2", "sinh", "cosh", "tanh", "asinh", "acosh", "atanh", "Abs",
                        "sign", "Min", "Max", "cbrt", "Rational", "pi", "E")}
    out |= {"abs": sp.Abs, "ln": sp.log, "arcsin": sp.asin, "arccos": sp.acos,
            "arctan": sp.atan, "arctan2": sp.atan2}
    return out


@functools.cache
def _srepr_names():
    """The sympy classes an srepr of a sealed expression may use (no other names)."""
    return {name: getattr(sp, name) for name in (
        "Add", "Mul", "Pow", "Symbol", "Integer", "Rational", "Float", "exp", "log", "sin",
        "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "asinh", "acosh",
        "atanh", "Abs", "sign", "Min", "Max")}


_MAX_TEXT = 2000


def _check_functions(param, expr, error):
    undefined = sorted({str(f.func) for f in expr.atoms(sp.core.function.AppliedUndef)})
    if undefined:
        raise error(f"{param}: uses the undefined function(s) {', '.join(undefined)}; write "
                    f"the expression itself")


def _from_srepr(text):
    """Rebuild a sealed expression from its srepr, evaluating no code.

    Only calls of the sympy classes in ``_srepr_names()`` with literal arguments are accepted;
    the expression is built by walking the syntax tree (no ``eval``).
    """
    try:
        tree = ast.parse(text, mode="eval")
    except SyntaxError:
        raise ValueError("not a sympy srepr") from None

    names = {"pi": sp.pi, "E": sp.E, "oo": sp.oo}

    def build(node):
        if isinstance(node, ast.Name) and node.id in names:
            return names[node.id]
        if isinstance(node, ast.Constant) and isinstance(node.value, int | str | float):
            return node.value
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
            value = build(node.operand)
            if isinstance(value, int | float):
                return -value
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
            func = _srepr_names().get(node.func.id)
            if func is None:
                raise ValueError(f"{node.func.id} is not supported in sealed expressions")
            args = [build(a) for a in node.args]
            kwargs = {}
            for kw in node.keywords:
                if kw.arg != "precision" or node.func.id != "Float":
                    raise ValueError(f"keyword {kw.arg!r} is not supported")
                kwargs[kw.arg] = build(kw.value)
            if node.func.id == "Symbol" and not (len(args) == 1 and isinstance(args[0], str)
                                                 and args[0].isidentifier()):
                raise ValueError("a symbol must have a plain name")
            return func(*args, **kwargs)
        raise ValueError("unsupported syntax in a sealed expression")

    return build(tree.body)


def _validate_text(param, text, allowed, error):
    """Check the syntax tree of a typed expression: arithmetic, names and calls only."""
    try:
        tree = ast.parse(text.replace("^", "**"), mode="eval")
    except SyntaxError:
        raise error(f"{param}: cannot read {_describe(text)} as an expression; write * for "
                    f"products and ** for powers, e.g. 'beta*t_obs/(1 + beta)'") from None
    ops = (ast.Add, ast.Sub, ast.Mult, ast.Div, ast.Pow)
    unknown = set()

    def numeric(node):
        return not any(isinstance(n, ast.Name) for n in ast.walk(node))

    for node in ast.walk(tree):
        if isinstance(node, ast.Expression | ast.Load):
            continue
        if isinstance(node, ast.BinOp) and isinstance(node.op, ops):
            if isinstance(node.op, ast.Pow) and numeric(node.right) and any(
                    isinstance(n, ast.BinOp) and isinstance(n.op, ast.Pow)
                    for n in ast.walk(node.right)):
                raise error(f"{param}: nested numeric powers such as 9**9**9 are not allowed")
            if isinstance(node.op, ast.Pow) and isinstance(node.right, ast.Constant) and abs(
                    node.right.value) > 1000:
                raise error(f"{param}: an exponent larger than 1000 is not allowed")
            continue
        if isinstance(node, ast.operator | ast.unaryop):
            if isinstance(node, (*ops, ast.UAdd, ast.USub)):
                continue
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.UAdd | ast.USub):
            continue
        if isinstance(node, ast.Constant) and isinstance(node.value, int | float) and not \
                isinstance(node.value, bool):
            continue
        if isinstance(node, ast.Name):
            if allowed is not None and node.id not in allowed and node.id not in _functions():
                unknown.add(node.id)
            continue
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and \
                not node.keywords and node.func.id in _functions() and \
                (allowed is None or node.func.id not in allowed):
            continue
        if isinstance(node, ast.Call):
            what = node.func.id if isinstance(node.func, ast.Name) else "this call"
            raise error(f"{param}: {what}(...) is not a function an answer may use (allowed: "
                        f"sqrt, exp, log, sin, cos, tan, their inverses, sinh, cosh, tanh, "
                        f"Abs, ...)")
        raise error(f"{param}: {_describe(text)} may only use numbers, symbols, + - * / ** "
                    f"and functions such as sqrt(...)")
    if unknown:
        raise error(f"{param}: uses {', '.join(sorted(unknown))}, which this exercise does not "
                    f"use (its symbols: {', '.join(sorted(allowed))})")


def _parse_text(param, text, symbols, error):
    """A typed expression as sympy, via ``sympy.parse_expr`` in a restricted namespace.

    ``symbols`` maps names to the exercise's symbols (None: every free name is a plain
    symbol, for sealing). The syntax tree is validated first, so the text that
    ``parse_expr`` evaluates holds only arithmetic, numbers, these names and calls of
    ``_functions()``, with no builtins in scope.
    """
    if len(text) > _MAX_TEXT:
        raise error(f"{param}: the expression is too long (more than {_MAX_TEXT} characters)")
    if not text.strip():
        raise error(f"{param}: is empty text; write an expression such as 'beta/(1 + beta)'")
    _validate_text(param, text, None if symbols is None else set(symbols), error)
    from sympy.parsing.sympy_parser import convert_xor, parse_expr, standard_transformations

    local = dict(symbols or {})
    glob = {"__builtins__": {}, "Symbol": sp.Symbol, "Integer": sp.Integer,
            "Float": sp.Float, "Rational": sp.Rational, **_functions()}
    for name in local:
        glob.pop(name, None)        # a symbol named like a function (gamma, E) wins
    try:
        expr = parse_expr(text, local_dict=local, global_dict=glob,
                          transformations=(*standard_transformations, convert_xor))
    except (SyntaxError, TypeError, ValueError, ZeroDivisionError) as exc:
        raise error(f"{param}: cannot read {_describe(text)} as an expression "
                    f"({type(exc).__name__})") from None
    if not isinstance(expr, sp.Expr):
        raise error(f"{param}: {_describe(text)} is not an expression")
    return expr


def _symbols(symbols, domain):
    """The exercise's symbols (real; positive where the domain is) and their ranges."""
    if isinstance(symbols, str):
        names = [n for n in re.split(r"[\s,]+", symbols.strip()) if n]
    elif isinstance(symbols, list | tuple) and all(
            isinstance(s, str | sp.Symbol) for s in symbols):
        names = [str(s) for s in symbols]
    else:
        raise ValueError(f"symbols: must be names separated by spaces, e.g. 'beta t_obs'; "
                         f"got {symbols!r}")
    if not names or not all(n.isidentifier() for n in names):
        raise ValueError(f"symbols: must be names separated by spaces, e.g. 'beta t_obs'; "
                         f"got {symbols!r}")
    if domain is None:
        domain = {}
    if not isinstance(domain, dict):
        raise ValueError(f"domain: must be a dict of name -> (low, high); got {domain!r}")
    extra = sorted(set(domain) - set(names))
    if extra:
        raise ValueError(f"domain: {', '.join(extra)} is not one of the symbols {names}")
    ranges = {}
    for n in names:
        lo_hi = domain.get(n, (0.05, 0.95))
        ok = (isinstance(lo_hi, tuple | list) and len(lo_hi) == 2 and all(
            isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)
            for v in lo_hi) and lo_hi[0] < lo_hi[1])
        if not ok:
            raise ValueError(f"domain: {n} must map to finite (low, high) with low < high; "
                             f"got {lo_hi!r}")
        ranges[n] = (float(lo_hi[0]), float(lo_hi[1]))
    made = {}
    for n in names:
        lo, _ = ranges[n]
        made[n] = (sp.Symbol(n, positive=True) if lo > 0 else
                   sp.Symbol(n, nonnegative=True) if lo == 0 else sp.Symbol(n, real=True))
    return made, ranges


def _value_at(expr, point):
    try:
        v = complex(expr.evalf(30, subs=point))
    except (TypeError, ValueError, OverflowError, ZeroDivisionError):
        return complex("nan")
    return v


_POINTS = 12


def _compare_symbolic(answer, expected, *, symbols, ranges, name):
    """None if ``answer`` is equivalent to ``expected`` on the domain; else a hint."""
    names = ", ".join(symbols)
    if isinstance(answer, bool) or answer is None:
        return (f"It must be a sympy expression in {names} (or its text, e.g. "
                f"'beta/(1 + beta)'); got {answer!r}.")
    if isinstance(answer, str):
        try:
            a = _parse_text(name, answer, symbols, _not_numeric)
        except _Wrong as exc:
            return str(exc)
    elif isinstance(answer, int | float | np.integer | np.floating):
        a = sp.sympify(float(answer) if isinstance(answer, float | np.floating) else
                       int(answer))
    elif isinstance(answer, sp.Equality):
        return "It is an equation: give the expression (the right-hand side) instead."
    elif isinstance(answer, sp.MatrixBase) or not isinstance(answer, sp.Expr):
        return (f"It must be a single sympy expression in {names}; got "
                f"{type(answer).__name__}.")
    else:
        a = answer
        try:
            _check_functions(name, a, _not_numeric)
        except _Wrong as exc:
            return str(exc)
        unknown = sorted(s.name for s in a.free_symbols if s.name not in symbols)
        if unknown:
            return (f"It contains {', '.join(unknown)}, which this exercise does not use (its "
                    f"symbols: {names}); substitute or eliminate it.")
        a = a.xreplace({s: symbols[s.name] for s in a.free_symbols})
    e = expected.xreplace({s: symbols[s.name] for s in expected.free_symbols
                           if s.name in symbols})
    if sp.expand(a - e) == 0:
        return None
    if a.free_symbols == set() and e.free_symbols:
        return (f"It is a number, but an expression in {names} is expected: keep the symbols "
                f"(do not substitute numbers).")
    # numeric comparison at random points of the domain (fixed seed: reproducible verdicts)
    rng = np.random.default_rng(20261217)
    pairs = []
    for _ in range(4 * _POINTS):
        point = {symbols[n]: sp.Float(rng.uniform(*ranges[n]), 30) for n in symbols}
        ev = _value_at(e, point)
        if not (math.isfinite(ev.real) and math.isfinite(ev.imag)) or abs(ev.imag) > 1e-12 * (
                1 + abs(ev.real)):
            continue
        pairs.append((_value_at(a, point), ev.real))
        if len(pairs) == _POINTS:
            break
    if len(pairs) < 3:
        if _simplifies_to_zero(a - e):
            return None
        raise ValueError(f"domain: the expected expression is not real and finite at the "
                         f"sampled points of {ranges}; give the exercise's domain")
    av = np.array([p[0] for p in pairs])
    ev = np.array([p[1] for p in pairs])
    with np.errstate(all="ignore"):
        agree = np.abs(av - ev) <= 1e-9 * np.maximum(1.0, np.abs(ev))
    if np.all(agree):
        return None
    if not np.all(np.isfinite(av)):
        if _simplifies_to_zero(a - e):                 # e.g. a removable singularity
            return None
        return ("It is not finite (or not real) at some points of the domain where the "
                "expected expression is: check square roots and divisions.")
    return _symbolic_hint(av, ev, names)


def _simplifies_to_zero(diff):
    try:
        return sp.simplify(diff) == 0
    except (TypeError, ValueError, RecursionError):  # pragma: no cover - sympy internals
        return False


def _symbolic_hint(av, ev, names):
    """A hint from the values of a wrong answer at the sample points (never the values)."""
    def same(x, y):
        return bool(np.all(np.abs(x - y) <= 1e-9 * np.maximum(1.0, np.abs(y))))

    with np.errstate(all="ignore"):
        if same(-av, ev):
            return "It has the wrong sign."
        if np.all(ev != 0) and np.all(av != 0):
            ratio = (av / ev).real
            if np.ptp(ratio) <= 1e-9 * max(1.0, abs(ratio[0])):
                return "It differs from the expected expression by a constant factor."
            if same(1 / av, ev):
                return "It looks like the reciprocal of the expected expression."
        diff = (av - ev).real
        if np.ptp(diff) <= 1e-9 * max(1.0, float(np.max(np.abs(ev)))):
            return "It differs from the expected expression by a constant term."
    return (f"It is not equivalent to the expected expression (they differ at points of the "
            f"domain of {names}): check the algebra, the signs and the factors.")


def check_symbolic(expr, token, *, symbols="beta t_obs", name="expr", domain=None):
    r"""Check a derived expression by sympy equivalence with the expected one.

    The answer is correct when it agrees with the expected expression (to
    :math:`10^{-9}` relative) at 12 random points of the domain, evaluated with 30
    significant digits, or when ``sympy.simplify(answer - expected) == 0`` (the arbiter
    where the numbers cannot decide: points where the answer is not finite, or a domain
    where too few points are real). An identity simplify cannot prove is still
    recognised by the numbers; a wrong answer is recognised without waiting for simplify.

    Parameters
    ----------
    expr : sympy expression, str, or ``...``
        The student's expression in the exercise's symbols, e.g.
        ``beta*t_obs/(1 + beta)``, or its text, ``"beta*t_obs/(1 + beta)"`` (``^`` is read
        as a power; only numbers, the symbols, ``+ - * / **`` and functions such as
        ``sqrt``, ``exp``, ``log``, ``sin``, ``atan``, ``Abs`` are allowed; nothing is
        evaluated as Python code). Symbols are matched by name, whatever their
        assumptions. ``...`` means "not answered yet".
    token : str
        A token made by :func:`seal` from the expected expression (an expression or its
        text is accepted too, for examples whose answer is no secret).
    symbols : str or list of str, optional
        The names the answer may use, separated by spaces (default ``"beta t_obs"``).
    name : str, optional
        What the answer is called in the messages.
    domain : dict, optional
        ``{name: (low, high)}``: where the symbols are sampled, and their sympy
        assumptions (positive if ``low > 0``, nonnegative if ``low == 0``, else real).
        Default ``(0.05, 0.95)`` for every symbol (inside :math:`0 < \beta < 1`).

    Returns
    -------
    None
        On success it prints ``✓ <name>: correct.``

    Raises
    ------
    WrongAnswer
        If the expression is not equivalent, is a number where an expression is
        expected, contains a symbol the exercise does not use, or is text that cannot be
        read as an expression. The message never shows the expected expression.
    ValueError
        If ``token``, ``symbols``, ``domain`` or ``name`` is invalid (the author's error),
        e.g. a sealed expression that uses symbols not in ``symbols``.

    Examples
    --------
    >>> import relcourse as rc
    >>> import sympy as sp
    >>> beta, t_obs = sp.symbols("beta t_obs", positive=True)
    >>> token = rc.exercises.seal(beta * t_obs / (1 + beta), notebook="01_seeing",
    ...                           label="nb01-ex5")
    >>> rc.exercises.check_symbolic(t_obs - t_obs / (1 + beta), token, name="x_app")
    ✓ x_app: correct.
    >>> rc.exercises.check_symbolic("beta*t_obs/(1 - beta)", token, name="x_app")
    Traceback (most recent call last):
      ...
    relcourse.exercises.WrongAnswer: x_app: not correct yet. It is not equivalent to the
    expected expression (they differ at points of the domain of beta, t_obs): check the
    algebra, the signs and the factors.
    """
    __tracebackhide__ = True
    _check_common(name, None)
    made, ranges = _symbols(symbols, domain)
    options = {"symbols": made, "ranges": ranges, "name": name}
    if _is_token(token):
        verdict = _verdict("token", token, "symbolic", expr, _compare_symbolic, options)
    else:
        if isinstance(token, str):
            expected = _parse_text("token", token, None, ValueError)
        elif isinstance(token, sp.Expr):
            expected = token
        else:
            raise ValueError(f"token: must be a token made by seal, or a sympy expression; "
                             f"got {type(token).__name__}")
        verdict = _BLANK if expr is ... else _compare_symbolic(expr, _plain(expected),
                                                               **options)
    if verdict is _BLANK:
        _blank(name, "your expression")
    elif verdict is None:
        print(f"✓ {name}: correct.")
    else:
        _raise_wrong(name, verdict)


# --- predictions ----------------------------------------------------------------------------------

_PREDICTIONS = {}  # exercise -> the first prediction checked (the student's own numbers)


def check_prediction(prediction, token, *, rtol=0.1, atol=0.0, name="prediction",
                     explorer=None):
    """Check a prediction made before exploring, then invite the student to explore.

    The order matters: the student writes ``prediction = <number>``, runs the check (which
    records the prediction and says whether it is within ``rtol`` of the true value,
    never what the value is), and only then moves the slider of the named explorer to see
    the answer. While the prediction is ``...`` nothing is revealed and nothing raises.

    Parameters
    ----------
    prediction : float, array_like, or ``...``
        The student's predicted number (or array).
    token : str, float or array_like
        A token made by :func:`seal` from the true value (or the value itself).
    rtol, atol : float, optional
        The tolerance of a good prediction (default 10 %, no absolute part).
    name : str, optional
        What the prediction is called in the messages.
    explorer : str, optional
        The explorer (widget) whose slider the student moves next, e.g.
        ``"explore_lightcone"``; it is named in the invitation.

    Returns
    -------
    None
        Prints whether the prediction is good, the student's own prediction, and the
        invitation to explore.

    Raises
    ------
    WrongAnswer
        If the prediction is not within the tolerance (the message still invites the
        student to explore, and says if the prediction was revised), or is not a number.
    ValueError
        If ``token``, ``rtol``, ``atol``, ``name`` or ``explorer`` is invalid.

    Examples
    --------
    >>> import relcourse as rc
    >>> token = rc.exercises.seal(0.75, notebook="02_lines", label="nb02-ex4")
    >>> rc.exercises.check_prediction(..., token, name="x_seen", explorer="explore_lightcone")
    … x_seen: not answered yet. Write your prediction in place of ... and run the cell; then move the slider of explore_lightcone.
    >>> rc.exercises.check_prediction(0.7, token, name="x_seen", explorer="explore_lightcone")
    ✓ x_seen: your prediction 0.7 is within 10% of the true value. Now move the slider of explore_lightcone and see it for yourself.
    """  # noqa: E501
    __tracebackhide__ = True
    _check_common(name, None)
    if explorer is not None and (not isinstance(explorer, str) or not explorer):
        raise ValueError(f"explorer: must be the explorer's name or None; got {explorer!r}")
    where = f"the slider of {explorer}" if explorer else "the explorer's slider"
    options = {"rtol": _check_tolerance("rtol", rtol), "atol": _check_tolerance("atol", atol),
               "name": name}
    if options["rtol"] == 0 and options["atol"] == 0:
        raise ValueError("rtol: a prediction needs a tolerance > 0 (rtol or atol)")
    if _is_token(token):
        verdict = _verdict("token", token, "number", prediction, _compare_numbers, options)
        key = tuple(token_info(token).values())[:2]          # (notebook, label)
    else:
        key = (name,)
        expected = _strict_real_array("token", token, ValueError)
        verdict = _BLANK if prediction is ... else _compare_numbers(prediction, expected,
                                                                     **options)
    if verdict is _BLANK:
        print(f"… {name}: not answered yet. Write your prediction in place of ... and run the "
              f"cell; then move {where}.")
        return
    try:
        _strict_real_array(name, prediction, _not_numeric)
    except _Wrong as exc:
        _raise_wrong(name, f"{exc} A prediction is a number.")
    own = _describe(prediction if not isinstance(prediction, np.ndarray)
                    else prediction.tolist())
    first = _PREDICTIONS.setdefault(key, own)
    revised = f" (revised: your first prediction was {first})" if first != own else ""
    tol = f"{100 * options['rtol']:g}% of" if options["atol"] == 0 else "the tolerance of"
    if verdict is None:
        print(f"✓ {name}: your prediction {own} is within {tol} the true value{revised}. Now "
              f"move {where} and see it for yourself.")
        return
    if verdict.startswith("Expected"):                  # wrong shape
        _raise_wrong(name, verdict)
    _raise_wrong(name, f"Your prediction {own} is not within {tol} the true value{revised}. "
                 f"Now move {where}, find out why, and explain the difference.")
