"""Conversion of user input to the float64 arrays the C++ core takes."""

import numpy as np

from .errors import InputError


def as_matrix(value, name, *, allow_none=False):
    """A 2-D float64 array; scalars become 1 x 1, 1-D arrays become columns."""
    if value is None:
        if allow_none:
            return np.zeros((0, 0))
        raise InputError(f"{name} is required")
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name} must be a numeric matrix: {exc}") from None
    if arr.ndim == 0:
        arr = arr.reshape(1, 1)
    elif arr.ndim == 1:
        arr = arr.reshape(-1, 1)
    elif arr.ndim != 2:
        raise InputError(f"{name} must be 2-D, got {arr.ndim}-D with shape {arr.shape}")
    return np.ascontiguousarray(arr)


def as_vector(value, name, size=None):
    """A 1-D float64 array, of the given size when size is not None."""
    try:
        arr = np.array(value, dtype=float).reshape(-1)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name} must be a numeric vector: {exc}") from None
    if size is not None and arr.size != size:
        raise InputError(f"{name} must have {size} entries, got {arr.size}")
    return arr


def as_series(value, name, rows, cols, check_finite=True):
    """A (rows, cols) float64 array of a signal over time; a constant vector is repeated.

    A float64 C-contiguous input is not copied. ``check_finite=False`` leaves the NaN/Inf
    check to the caller (the simulator's C++ core names the offending row and column).
    """
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name} must be numeric: {exc}") from None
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
    """Set the given non-None values on a C++ options struct; ints stay ints, the rest
    become floats. Returns the struct."""
    for name, value in values.items():
        if value is not None:
            current = getattr(options, name)
            setattr(options, name, int(value) if isinstance(current, int) else float(value))
    return options
