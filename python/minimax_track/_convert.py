"""Conversion of user input to the float64 arrays the C++ core takes."""

import numbers
import operator

import numpy as np

from .errors import InputError

#: Largest value of the C++ core's ``int`` and ``long`` (64-bit) options.
INT32_MAX = 2**31 - 1
INT64_MAX = 2**63 - 1


def _show(value):
    """A short repr for an error message."""
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _bound(b):
    """Bounds at the C++ limits shown as powers of two (2**63 - 1, -2**31), others as
    numbers."""
    for k in range(31, 65):
        if b == -2**k:
            return f"-2**{k}"
        if 0 < 2**k - b <= 2:
            return f"2**{k} - {2**k - b}"
    return str(b)


def is_integer(value):
    """True for an integer (anything with ``__index__``: int, numpy integers, 0-d integer
    arrays) that is not a bool; floats are not integers here, even when whole."""
    if isinstance(value, (bool, np.bool_)):
        return False
    try:
        operator.index(value)
    except TypeError:
        return False
    return True


def as_int(value, name, minimum=None, maximum=None):
    """An integer option of the public API, checked in one place.

    Parameters
    ----------
    value : int or numpy integer
        Anything with ``__index__`` except a bool; floats are refused even when whole, so
        that ``2.5`` or ``1e3`` is not truncated or taken for a count silently.
    name : str
        The argument's name, for the message.
    minimum, maximum : int, optional
        Inclusive bounds; the maximum is usually the C++ type's (``INT32_MAX``,
        ``INT64_MAX``), so that the value reaches the core unchanged.

    Returns
    -------
    int

    Raises
    ------
    InputError
        Naming the argument, the allowed range and the value.
    """
    if isinstance(value, (bool, np.bool_)):
        raise InputError(f"{name} must be an integer, got the bool {bool(value)}")
    try:
        number = operator.index(value)
    except TypeError:
        raise InputError(f"{name} must be an integer, got {_show(value)} "
                         f"({type(value).__name__})") from None
    if (minimum is not None and number < minimum) or (maximum is not None and number > maximum):
        if maximum is None:
            allowed = f">= {_bound(minimum)}"
        elif minimum is None:
            allowed = f"<= {_bound(maximum)}"
        else:
            allowed = f"in [{_bound(minimum)}, {_bound(maximum)}]"
        raise InputError(f"{name} must be an integer {allowed}, got {number}")
    return number


def as_seed(value, name="seed"):
    """A noise seed: an integer in [0, 2**64) (the C++ core's ``uint64_t``)."""
    return as_int(value, name, 0, 2**64 - 1)


def as_float(value, name, *, positive=False, nonnegative=False):
    """A finite real scalar option (``positive``: also > 0; ``nonnegative``: also >= 0).

    Strings, bools, complex numbers and sequences are refused (a 0-d array is a scalar),
    as are NaN and Inf.
    """
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise InputError(f"{name} must be a real number, got {_show(value)} "
                         f"({type(value).__name__})")
    number = float(value)
    if not np.isfinite(number):
        raise InputError(f"{name} must be finite, got {number}")
    if positive and not number > 0:
        raise InputError(f"{name} must be positive, got {number}")
    if nonnegative and not number >= 0:
        raise InputError(f"{name} must be >= 0, got {number}")
    return number


_REFUSED_KINDS = {"c": "complex values", "U": "strings", "S": "bytes", "M": "datetimes",
                  "m": "timedeltas", "V": "structured records"}


def as_real_array(value, name, what):
    """``value`` as an ndarray of a real dtype (bool, integer or float), not copied when it
    is one already. numpy would cut complex values to their real part (with only a
    warning) and parse strings; both are refused here, as are ragged nested sequences and
    objects that are not real numbers (None, arrays inside an object array)."""
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError) as exc:  # ragged nested sequences, among others
        raise InputError(f"{name} must be {what}: {exc}") from None
    kind = arr.dtype.kind
    if kind in "biuf":
        return arr
    if kind == "O":
        for item in arr.flat:
            if isinstance(item, np.ndarray) or not isinstance(item, numbers.Real):
                raise InputError(f"{name} must be {what}: entry {_show(item)} "
                                 f"({type(item).__name__}) is not a real number")
        return arr.astype(float)
    got = _REFUSED_KINDS.get(kind, "values of another kind")
    hint = "; pass .real to drop the imaginary part" if kind == "c" else ""
    raise InputError(f"{name} must be {what}, got {got} (dtype {arr.dtype}){hint}")


def as_matrix(value, name, *, allow_none=False, row=False):
    """A 2-D float64 array (a copy); scalars become 1 x 1, 1-D arrays become columns, or
    rows with ``row=True`` (python-control's reading of a 1-D C-like argument: one output)."""
    if type(value) is np.ndarray and value.ndim == 2 and value.dtype == np.float64:
        return np.array(value, order="C")  # the common case: what the steps below give
    if value is None:
        if allow_none:
            return np.zeros((0, 0))
        raise InputError(f"{name} is required")
    arr = np.array(as_real_array(value, name, "a numeric matrix"), dtype=float)
    if arr.ndim == 0:
        arr = arr.reshape(1, 1)
    elif arr.ndim == 1:
        arr = arr.reshape(1, -1) if row else arr.reshape(-1, 1)
    elif arr.ndim != 2:
        raise InputError(f"{name} must be 2-D, got {arr.ndim}-D with shape {arr.shape}")
    return np.ascontiguousarray(arr)


def as_vector(value, name, size=None):
    """A 1-D float64 array (a copy), of the given size when size is not None."""
    arr = np.array(as_real_array(value, name, "a numeric vector"), dtype=float).reshape(-1)
    if size is not None and arr.size != size:
        raise InputError(f"{name} must have {size} entries, got {arr.size}")
    return arr


def as_finite_vector(value, name, size=None):
    """:func:`as_vector` without NaN or Inf entries (for initial states and one-sample
    inputs, which the C++ core takes unchecked)."""
    arr = as_vector(value, name, size)
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{name} has NaN or Inf entries")
    return arr


def as_series(value, name, rows, cols, check_finite=True):
    """A (rows, cols) float64 array of a signal over time; a constant vector is repeated.

    A float64 C-contiguous input is not copied. ``check_finite=False`` leaves the NaN/Inf
    check to the caller (the simulator's C++ core names the offending row and column).
    """
    arr = np.asarray(as_real_array(value, name, "a numeric signal"), dtype=float)
    if arr.ndim <= 1 and arr.size == cols:
        arr = np.broadcast_to(arr.reshape(1, cols), (rows, cols))
    elif arr.ndim == 1 and cols == 1 and arr.size == rows:
        arr = arr.reshape(rows, 1)
    if arr.shape != (rows, cols):
        raise InputError(f"{name} must have shape ({rows}, {cols}), got {arr.shape}")
    if check_finite and not np.all(np.isfinite(arr)):
        raise InputError(f"{name} has {int(np.sum(~np.isfinite(arr)))} NaN or Inf entries")
    return np.ascontiguousarray(arr, dtype=float)


def core_options(options, **values):
    """Set the given non-None values on a C++ options struct, checked by the field's type:
    a bool field takes a bool, an ``int`` field an integer (:func:`as_int`, within the C++
    ``int``), a ``double`` field a finite real (:func:`as_float`). The meaning of a value
    (e.g. ``max_iter >= 1``) is the core's to check. Returns the struct."""
    for name, value in values.items():
        if value is None:
            continue
        current = getattr(options, name)
        if isinstance(current, bool):
            if not isinstance(value, (bool, np.bool_)):
                raise InputError(f"{name} must be a bool, got {_show(value)}")
            value = bool(value)
        elif isinstance(current, int):
            value = as_int(value, name, -INT32_MAX - 1, INT32_MAX)
        else:
            value = as_float(value, name)
        setattr(options, name, value)
    return options
