r"""Checking numeric answers in the course notebooks.

Every exercise of the course notebooks ends with an *answer cell* (tagged ``answer``) that
the student fills in, and the worked solution checks itself the same way::

    t_em = ...                                   # the student replaces ... with an answer
    rc.exercises.check(t_em, "rc1:...", name="t_em")

:func:`check` compares an answer with the expected value to a relative tolerance

.. math:: |a - e| \le \mathrm{atol} + \mathrm{rtol}\,|e|

(element by element) and prints a short pass message. Its behaviour is chosen for a course
that is also tested in CI:

- **A wrong answer raises** :class:`WrongAnswer` (a subclass of :class:`AssertionError`),
  whose message names the answer and gives a hint (wrong sign, degrees instead of radians,
  wrong shape, a sympy expression with free symbols, ...) but never the expected value. A
  worked solution that stops agreeing with the library therefore fails the notebook run in
  CI (``pytest --nbval-lax``) instead of printing a message nobody reads.
- **An unanswered placeholder does not raise**: while the answer is still ``...``
  (Ellipsis), :func:`check` only prints "not answered yet", so a student notebook, whose
  answer cells hold ``...``, runs from top to bottom.
- **No solution leak**: the expected value can be given as a *sealed token* made by
  :func:`seal` (a string such as ``"rc1:..."``), so the number is not readable in the
  answer cell, and no message prints it. The token is obfuscation, not cryptography: it
  keeps the answer out of sight, it does not make it secret.

This module belongs to the physics core layer (numpy and the standard library only).

Notes
-----
Not a formula of the source paper (Bajaj, *Visual Appearance of Extended Objects in
Special Relativity*): a course helper. The comparison is that of :func:`numpy.isclose`
(asymmetric: the tolerance scales with the expected value).

Examples
--------
>>> import relcourse as rc
>>> rc.exercises.check(2 / 3, rc.exercises.seal(2 / 3), name="t_em")
✓ t_em: correct.
>>> rc.exercises.check(..., 2 / 3, name="t_em")
… t_em: not answered yet. Replace ... with your answer and run the cell again.
"""

__all__ = ["WrongAnswer", "check", "seal"]

import base64
import hashlib
import math
import struct

import numpy as np

_PREFIX = "rc1:"
_KEY = hashlib.sha256(b"relcourse.exercises sealed answer v1").digest()
_CLOSE = 1e-2  # "close but not within the tolerance" threshold (relative)


class WrongAnswer(AssertionError):
    """An answer that does not agree with the expected value (raised by :func:`check`).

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


def _keystream(n):
    reps = -(-n // len(_KEY))
    return (_KEY * reps)[:n]


def seal(value):
    """Hide an expected value in a short token for an answer cell.

    Parameters
    ----------
    value : float or array_like of float
        The expected answer (a number, or an array of up to 32 dimensions).

    Returns
    -------
    str
        A token ``"rc1:..."`` that :func:`check` accepts as ``expected``.

    Raises
    ------
    ValueError
        If ``value`` is not real-numeric.

    Notes
    -----
    The value is stored as float64 bytes mixed with a fixed key and base64-encoded. It
    round-trips exactly; anyone who reads this module can decode it (it hides the number
    from a glance, nothing more).

    Examples
    --------
    >>> import relcourse as rc
    >>> token = rc.exercises.seal(1 / 3)
    >>> token.startswith("rc1:"), "0.333" in token
    (True, False)
    >>> rc.exercises.check(1 / 3, token, name="x_app")
    ✓ x_app: correct.
    """
    arr = _as_real_array("value", value, ValueError)
    if arr.ndim > 32:
        raise ValueError(f"value: at most 32 dimensions; got {arr.ndim}")
    header = struct.pack(f"<B{arr.ndim}I", arr.ndim, *arr.shape)
    payload = header + np.ascontiguousarray(arr, dtype="<f8").tobytes()
    mixed = bytes(b ^ k for b, k in zip(payload, _keystream(len(payload)), strict=True))
    return _PREFIX + base64.urlsafe_b64encode(mixed).decode("ascii").rstrip("=")


def _unseal(token):
    body = token[len(_PREFIX):]
    try:
        mixed = base64.urlsafe_b64decode(body + "=" * (-len(body) % 4))
        raw = bytes(b ^ k for b, k in zip(mixed, _keystream(len(mixed)), strict=True))
        ndim = raw[0]
        shape = struct.unpack_from(f"<{ndim}I", raw, 1)
        data = raw[1 + 4 * ndim:]
        arr = np.frombuffer(data, dtype="<f8").astype(float)
        return arr.reshape(shape)
    except (ValueError, IndexError, struct.error) as exc:
        raise ValueError(
            f"expected: {token[:16]!r}... is not a valid token made by relcourse.exercises.seal"
        ) from exc


def _as_real_array(name, value, error):
    """``value`` as a float64 array; otherwise ``error(message)``, raised."""
    if isinstance(value, str):
        raise error(f"{name}: must be a number or an array of numbers; got the text {value!r}")
    try:
        is_complex = np.iscomplexobj(value)
    except (TypeError, ValueError):
        is_complex = False  # ragged or exotic input: reported by the conversion below
    if is_complex:
        raise error(f"{name}: must be real; got a complex value")
    try:
        return np.asarray(value, dtype=float)
    except TypeError as exc:
        if hasattr(value, "free_symbols") and getattr(value, "free_symbols", None):
            names = ", ".join(sorted(str(s) for s in value.free_symbols))
            raise error(
                f"{name}: is a symbolic expression with free symbols ({names}); "
                f"substitute numbers first, e.g. expr.subs({{...}}), then float(...)"
            ) from exc
        raise error(
            f"{name}: must be a number or an array of numbers; got {type(value).__name__}"
        ) from exc
    except ValueError as exc:
        raise error(f"{name}: must be a number or a rectangular array of numbers") from exc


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


def check(answer, expected, *, rtol=1e-6, atol=0.0, name="answer", hint=None):
    r"""Check a numeric answer; print a pass message, or raise :class:`WrongAnswer`.

    .. math:: |a_i - e_i| \le \mathrm{atol} + \mathrm{rtol}\,|e_i| \quad\text{for every } i

    Parameters
    ----------
    answer : float, array_like, sympy number, or ``...``
        The student's answer. ``...`` (the placeholder of an answer cell) means "not
        answered yet": a message is printed and nothing is raised.
    expected : float, array_like, or str
        The expected value, or a token made by :func:`seal` (keeps the number out of the
        answer cell).
    rtol, atol : float, optional
        Relative and absolute tolerance, both >= 0 (defaults 1e-6 and 0).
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
        If ``expected``, ``rtol``, ``atol`` or ``name`` is invalid (an error of the exercise's
        author, not of the student): ``expected`` must be real numbers (NaN allowed, for a
        point that is not visible) or a token.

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
    >>> rc.exercises.check([0.75, 0, 0], rc.exercises.seal([0.75, 0.0, 0.0]), name="x")
    ✓ x: correct.
    >>> rc.exercises.check(0.3334, 1 / 3, name="x_app")
    Traceback (most recent call last):
      ...
    relcourse.exercises.WrongAnswer: x_app: not correct yet. It is close but outside the
    tolerance: keep full precision (do not round intermediate results) and check small terms.
    """
    __tracebackhide__ = True  # pytest and IPython hide this frame: the student sees the message
    if not isinstance(name, str) or not name:
        raise ValueError(f"name: must be a non-empty string; got {name!r}")
    rtol = _check_tolerance("rtol", rtol)
    atol = _check_tolerance("atol", atol)
    if hint is not None and not isinstance(hint, str):
        raise ValueError(f"hint: must be a string or None; got {type(hint).__name__}")
    if isinstance(expected, str):
        if not expected.startswith(_PREFIX):
            raise ValueError(
                f"expected: a string must be a token made by relcourse.exercises.seal "
                f"(starting with {_PREFIX!r}); got {expected[:16]!r}"
            )
        e = _unseal(expected)
    else:
        e = _strict_real_array("expected", expected, ValueError)

    if answer is ...:
        print(f"… {name}: not answered yet. Replace ... with your answer and run the cell again.")
        return None

    def wrong(text):
        extra = f" Hint: {hint}" if hint else ""
        return WrongAnswer(f"{name}: not correct yet. {text}{extra}")

    if answer is None:
        raise wrong("The answer is None: did a function forget to `return` its result?")
    def not_numeric(message):
        # "<name>: must be ..." -> "<name>: not correct yet. It must be ..."
        return wrong("It " + message.split(": ", 1)[1] + ".")

    a = _strict_real_array(name, answer, not_numeric)
    if a.shape != e.shape:
        if np.squeeze(a).shape == np.squeeze(e).shape:
            a = a.reshape(e.shape)
        else:
            want = "a single number" if e.ndim == 0 else f"an array of shape {e.shape}"
            raise wrong(f"Expected {want}; got shape {a.shape}.")
    if np.all(_close(a, e, rtol, atol)):
        print(f"✓ {name}: correct.")
        return None
    text = _hint(a, e, rtol, atol)
    if e.size > 1:
        bad = int(np.count_nonzero(~_close(a, e, rtol, atol)))
        text = f"{bad} of {e.size} elements disagree. {text}"
    raise wrong(text)
