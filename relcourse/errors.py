"""The exception type of relcourse and the input checks shared by every module.

Every public function validates its input here, so a bad value produces one clear
message that names the parameter and its allowed range, instead of a silent NaN, a
silently dropped imaginary part or a traceback from deep inside numpy.

What counts as a number
-----------------------
A *real number* is an int, a float, a numpy integer or floating-point scalar or array,
or another real-number type (``fractions.Fraction``, a sympy ``Float``/``Rational``).
Rejected, with a message naming the parameter: text (``"0.5"``, ``b"0.5"``), ``None``,
``bool`` (``True`` is not 1 here), complex numbers (also with a zero imaginary part),
object arrays holding anything else, and ints beyond the float64 range.

Supported ranges and sizes
--------------------------
Coordinates and times (``a``, ``xp``, ``x0``, ``t_obs``, mesh vertices, ...) must have
magnitude at most :data:`MAX_COORDINATE` (1e300); see ``docs/numerics.md`` for why and
for the engines' own limits. Arrays that a call builds (broadcast results, meshes) hold
at most :data:`MAX_POINTS` points; raise it (``relcourse.errors.MAX_POINTS = 10**8``) if
your machine has the memory for more.
"""

__all__ = [
    "MAX_COORDINATE",
    "MAX_POINTS",
    "RelativityError",
    "as_points",
    "as_real_array",
    "as_real_scalar",
    "as_times",
    "as_vector3",
    "broadcast_checked",
    "check_count",
    "check_finite",
    "check_positive",
    "check_size",
    "frozen",
    "returned_real_array",
]

import math
import numbers

import numpy as np

#: Largest magnitude accepted for a coordinate or a time (c = 1). Beyond it, squares and
#: sums of the engines' intermediate quantities would leave the float64 range.
MAX_COORDINATE = 1e300

#: Largest number of points (or mesh vertices, or triangles) one call may build. About
#: 24 bytes per point per (..., 3) array; the engine keeps a handful of such arrays.
#: Module-level and read at call time, so it can be raised (or lowered) by assignment.
MAX_POINTS = 10_000_000


class RelativityError(ValueError):
    """A physically impossible request: a speed |beta| >= 1, a rigid body longer than
    1/alpha behind its reference point, a NaN or an infinity where a number is needed.

    It subclasses :class:`ValueError`, so ``except ValueError`` also catches it.

    Examples
    --------
    >>> import relcourse as rc
    >>> try:
    ...     rc.gamma([1.0, 0.0, 0.0])
    ... except rc.RelativityError as err:
    ...     print(err)
    beta: |beta| must be < 1 (c = 1); got |beta| = 1 (1 of 1 values out of range)
    """


# ----------------------------------------------------------------------------- conversion
def _describe(value):
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _element_float(name, el, error):
    """One element of an object array as a Python float, or ``error`` raised."""
    if el is None:
        raise error(f"{name}: must be real numbers; got None among the values")
    if isinstance(el, str | bytes):
        raise error(
            f"{name}: must be real numbers, not text; got {_describe(el)} among the values "
            f"(convert with float(...) if you mean the number)"
        )
    if isinstance(el, bool | np.bool_):
        raise error(f"{name}: must be real numbers, not bool; got {el!r} among the values")
    if isinstance(el, numbers.Complex) and not isinstance(el, numbers.Real):
        raise error(f"{name}: must be real; got the complex value {_describe(el)}")
    if not isinstance(el, numbers.Real):
        raise error(
            f"{name}: must be real numbers; got a {type(el).__name__} ({_describe(el)}) "
            f"among the values"
        )
    try:
        return float(el)
    except OverflowError:
        raise RelativityError(
            f"{name}: {_describe(el)} is beyond the float64 range (|x| < 1.8e308)"
        ) from None
    except (TypeError, ValueError) as exc:  # pragma: no cover - exotic Real types
        raise error(f"{name}: cannot convert {_describe(el)} to a float") from exc


def _has_bool(seq):
    """Whether a (nested) list or tuple holds a bool, which numpy would turn into 0 or 1."""
    for el in seq:
        if isinstance(el, bool | np.bool_):
            return True
        if isinstance(el, list | tuple) and _has_bool(el):
            return True
        if isinstance(el, np.ndarray) and el.dtype.kind == "b":
            return True
    return False


def as_real_array(name, value, error=ValueError):
    """``value`` as a float64 array, accepting real numbers only.

    Parameters
    ----------
    name : str
        The parameter's name, used in every message.
    value : real number or array_like of real numbers
    error : type, optional
        Exception raised for a value that is not real-numeric (default ValueError);
        an int beyond the float64 range raises :class:`RelativityError`.

    Returns
    -------
    numpy.ndarray of float64
        ``value`` itself when it already is a float64 array (no copy).

    Examples
    --------
    >>> from relcourse.errors import as_real_array
    >>> as_real_array("t_obs", [1, 2.5])
    array([1. , 2.5])
    >>> for bad in ("0.5", 1 + 0j, None, True, [0.5, None]):
    ...     try:
    ...         as_real_array("t_obs", bad)
    ...     except ValueError as err:
    ...         print(err)
    t_obs: must be a real number or an array of them, not text; got '0.5'
    t_obs: must be real; got a complex value ((1+0j))
    t_obs: must be a real number or an array of them; got None
    t_obs: must be a real number or an array of them, not bool; got True
    t_obs: must be real numbers; got None among the values
    """
    if type(value) is np.ndarray and value.dtype == np.float64:
        return value
    if value is None:
        raise error(f"{name}: must be a real number or an array of them; got None")
    if isinstance(value, str | bytes | np.str_ | np.bytes_):
        raise error(
            f"{name}: must be a real number or an array of them, not text; got "
            f"{_describe(value)}"
        )
    if isinstance(value, bool | np.bool_):
        raise error(f"{name}: must be a real number or an array of them, not bool; got {value!r}")
    if isinstance(value, float | int) and not isinstance(value, bool):
        try:
            return np.asarray(float(value))
        except OverflowError:
            raise RelativityError(
                f"{name}: {_describe(value)} is beyond the float64 range (|x| < 1.8e308)"
            ) from None
    try:
        arr = np.asarray(value)
    except (ValueError, TypeError) as exc:
        raise error(
            f"{name}: must be a real number or a rectangular array of real numbers; "
            f"got {_describe(value)}"
        ) from exc
    kind = arr.dtype.kind
    if kind in "iuf" and isinstance(value, list | tuple) and _has_bool(value):
        raise error(f"{name}: must be real numbers, not bool; got {_describe(value)}")
    if kind == "f":
        return arr.astype(np.float64, copy=False)
    if kind in "iu":
        return arr.astype(np.float64)
    if kind == "c":
        raise error(f"{name}: must be real; got a complex value ({_describe(value)})")
    if kind == "b":
        raise error(f"{name}: must be real numbers, not bool; got {_describe(value)}")
    if kind in "US":
        raise error(
            f"{name}: must be real numbers, not text; got {_describe(value)} "
            f"(convert with float(...) if you mean the number)"
        )
    if kind == "O":
        flat = [_element_float(name, el, error) for el in arr.ravel().tolist()]
        return np.array(flat, dtype=np.float64).reshape(arr.shape)
    raise error(f"{name}: must be real numbers; got an array of dtype {arr.dtype}")


def returned_real_array(label, value, wanted):
    """What a user's function returned, as a float64 array; the errors name the function.

    Parameters
    ----------
    label : str
        The function, as the messages name it: a parameter's name (``"f"``: the messages
        start ``"f: returned"``) or a description (``"Worldline position function"``).
    value : object
        What it returned.
    wanted : str
        What it must return, for the message about None (e.g. ``"z values"``).

    Returns
    -------
    numpy.ndarray of float64

    Raises
    ------
    ValueError
        ``value`` is None (a function that forgot to ``return``) or not real-numeric; an
        int beyond the float64 range raises :class:`RelativityError`.

    Examples
    --------
    >>> from relcourse.errors import returned_real_array
    >>> returned_real_array("f", [1, 2], "z values")
    array([1., 2.])
    >>> for bad in (None, "0.5"):
    ...     try:
    ...         returned_real_array("f", bad, "z values")
    ...     except ValueError as err:
    ...         print(err)
    f: returned None; it must return z values (did it forget to `return`?)
    f: returned an invalid value: must be a real number or an array of them, not text; got '0.5'
    """
    who = f"{label}:" if label.isidentifier() else label      # a parameter: "f: returned"
    if value is None:
        raise ValueError(f"{who} returned None; it must return {wanted} "
                         f"(did it forget to `return`?)")
    try:
        return as_real_array(label, value)
    except ValueError as exc:
        raise type(exc)(f"{who} returned an invalid value: {str(exc).split(': ', 1)[1]}"
                        ) from None


def _range_error(name, arr, limit, error):
    bad = ~np.isfinite(arr)
    if bad.any():
        return error(
            f"{name}: must be finite; got {int(bad.sum())} NaN or infinite "
            f"value(s) among {arr.size}"
        )
    worst = float(np.max(np.abs(arr)))
    return error(
        f"{name}: magnitude must be <= {limit:.3g} (the supported range, see "
        f"docs/numerics.md); got {worst:.6g}"
    )


def check_finite(name, value, limit=None, error=RelativityError):
    """``value`` as a float64 array; raise if it holds a NaN, an infinity or |x| > limit.

    Parameters
    ----------
    name : str
    value : real number or array_like
    limit : float, optional
        Largest allowed magnitude (e.g. :data:`MAX_COORDINATE`); default: any finite.
    error : type, optional
        Exception for a value out of range (default :class:`RelativityError`).
    """
    arr = as_real_array(name, value)
    if arr.size == 0:
        return arr
    # Two reductions and no temporaries: NaN propagates through min and max.
    lo, hi = arr.min(), arr.max()
    lim = np.inf if limit is None else limit
    if not (lo >= -lim and hi <= lim and np.isfinite(lo) and np.isfinite(hi)):
        raise _range_error(name, arr, lim, error)
    return arr


def as_real_scalar(name, value, limit=None, error=RelativityError):
    """One finite real number as a Python float (shape () required)."""
    arr = check_finite(name, value, limit=limit, error=error)
    if arr.ndim != 0:
        raise ValueError(f"{name}: must be a scalar; got shape {arr.shape}")
    return float(arr)


def check_positive(name, value, error=RelativityError, limit=None):
    """A finite scalar > 0, as a Python float.

    ``error`` is the exception raised for a value <= 0: :class:`RelativityError` for a
    physical parameter (an acceleration), ValueError for a geometric one (a radius).
    ``limit`` bounds the magnitude (default: any finite value).
    """
    v = as_real_scalar(name, value, limit=limit)
    if not v > 0:
        raise error(f"{name}: must be > 0; got {v!r}")
    return v


def as_vector3(name, value, limit=MAX_COORDINATE):
    """One finite 3-vector as a float64 array of shape (3,) (|components| <= limit)."""
    arr = as_real_array(name, value)
    if arr.shape != (3,):
        raise ValueError(f"{name}: must be a 3-vector (shape (3,)); got shape {arr.shape}")
    check_finite(name, arr, limit=limit)
    return arr


def as_points(name, value, limit=MAX_COORDINATE):
    """Finite points of shape (..., 3) as float64 (a single point has shape (3,))."""
    arr = as_real_array(name, value)
    if arr.ndim == 0 or arr.shape[-1] != 3:
        raise ValueError(f"{name}: must have shape (..., 3); got shape {arr.shape}")
    check_finite(name, arr, limit=limit)
    return arr


def check_size(name, n, limit=None, what="points"):
    """Raise ValueError if ``n`` exceeds ``limit`` (default :data:`MAX_POINTS`)."""
    lim = MAX_POINTS if limit is None else limit
    if n > lim:
        raise ValueError(
            f"{name}: would build {n} {what}, more than the limit {lim} "
            f"(relcourse.errors.MAX_POINTS); use smaller sizes, or raise the limit if the "
            f"machine has the memory"
        )
    return n


def broadcast_checked(*named_shapes):
    """``np.broadcast_shapes`` of ``(name, shape)`` pairs, with clear errors.

    Raises ValueError naming the shapes if they do not broadcast, or if broadcasting
    builds more than :data:`MAX_POINTS` elements (more than the largest input holds).
    """
    shapes = [tuple(s) for _, s in named_shapes]
    nonempty = [s for s in shapes if s]
    if not nonempty or all(s == nonempty[0] for s in nonempty[1:]):
        return nonempty[0] if nonempty else ()   # nothing grows: the common fast path
    desc = " and ".join(f"{n} (shape {s})" for n, s in named_shapes)
    try:
        shape = np.broadcast_shapes(*shapes)
    except ValueError:
        raise ValueError(f"{named_shapes[-1][0]}: shapes do not broadcast: {desc}") from None
    n = math.prod(shape)
    if n > MAX_POINTS and n > max(math.prod(s) for s in shapes):
        raise ValueError(
            f"{named_shapes[-1][0]}: {desc} broadcast to shape {shape} = {n} points, more "
            f"than the limit {MAX_POINTS} (relcourse.errors.MAX_POINTS); pass fewer "
            f"points, loop over the times, or raise the limit"
        )
    return shape


def as_times(name, value, points, limit=MAX_COORDINATE):
    """Finite times broadcast against ``points[..., 0]``.

    Returns the broadcast pair ``(times, points)`` with shapes ``S`` and ``S + (3,)``.
    The broadcast shape S may hold at most :data:`MAX_POINTS` points.
    """
    t = check_finite(name, value, limit=limit)
    shape = broadcast_checked(("xp[..., 0]", points.shape[:-1]), (name, t.shape))
    if t.shape != shape:
        t = np.broadcast_to(t, shape)
    if points.shape[:-1] != shape:
        points = np.broadcast_to(points, (*shape, 3))
    return t, points


def check_count(name, value, minimum, maximum=None):
    """An integer in [minimum, maximum] (a size parameter), as a Python int.

    ``bool`` and non-integral values are rejected; ``maximum`` is the documented cap.
    """
    if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{name}: must be an integer >= {minimum}; got {_describe(value)}")
    v = int(value)
    if v < minimum:
        raise ValueError(f"{name}: must be an integer >= {minimum}; got {v}")
    if maximum is not None and v > maximum:
        raise ValueError(f"{name}: must be an integer <= {maximum} (the cap); got {v}")
    return v


def frozen(arr):
    """A read-only view of ``arr`` that cannot be made writeable again.

    An array that owns its memory (pass one the library just made) is marked read-only
    in place; a view of other writeable memory is copied first. The result's memory
    owner is read-only, so ``result.setflags(write=True)`` raises.
    """
    arr = np.asarray(arr)
    owner = arr
    while isinstance(owner.base, np.ndarray):
        owner = owner.base
    if owner is not arr and owner.flags.writeable:
        arr = arr.copy()  # a view of writeable memory: freeze a copy, not the caller's data
        owner = arr
    owner.flags.writeable = False
    if arr is owner:
        return arr.view()
    if arr.flags.writeable:
        arr = arr.view()
        arr.flags.writeable = False
    return arr


class _Immutable:
    """Mixin for value objects: attributes are set once (in ``__init__``) and never again.

    Subclasses set their attributes with :meth:`_init`, define :meth:`_key` (the value
    that equality and hashing use) and :meth:`_args` (the constructor arguments, for
    pickling, copying and :meth:`replace`).
    """

    def __setattr__(self, name, value):
        raise AttributeError(
            f"{type(self).__name__} is immutable: cannot set {name!r}; make a new one "
            f"instead (e.g. with .replace({name}=...))"
        )

    def __delattr__(self, name):
        raise AttributeError(f"{type(self).__name__} is immutable: cannot delete {name!r}")

    def _init(self, **attrs):
        for k, v in attrs.items():
            object.__setattr__(self, k, v)

    def _key(self):  # pragma: no cover - abstract
        raise NotImplementedError

    def _args(self):  # pragma: no cover - abstract
        raise NotImplementedError

    def __eq__(self, other):
        if type(other) is not type(self):
            return NotImplemented
        return self._key() == other._key()

    def __hash__(self):
        return hash((type(self).__name__, self._key()))

    def __reduce__(self):
        return (type(self), tuple(self._args().values()))

    def replace(self, **changes):
        """A new object of the same type with some constructor arguments changed.

        Examples
        --------
        >>> import relcourse as rc
        >>> m = rc.Inertial([0.5, 0, 0])
        >>> m.replace(a=[0, 1, 0])
        Inertial(beta=[0.5, 0.0, 0.0], a=[0.0, 1.0, 0.0])
        """
        args = self._args()
        unknown = set(changes) - set(args)
        if unknown:
            raise TypeError(
                f"replace: {type(self).__name__} has no parameter(s) {sorted(unknown)}; "
                f"its parameters are {list(args)}"
            )
        args.update(changes)
        return type(self)(**args)

