"""Tracking-error metrics per tracking output over a window of samples.

A window selects rows of ``e = yr - r`` (which has ``N+1`` rows, k = 0..N): ``None`` (all
rows, or for the steady state the last tenth, at least one sample), a ``(start, stop)``
pair or a ``slice`` with Python's meaning (negative values count from the end, ``stop``
None is the end, step must be 1).
"""

import numpy as np

from . import _core
from ._convert import as_int, as_matrix
from .errors import InputError


def resolve_window(window, rows, default="all"):
    """Concrete ``(start, stop)`` with ``0 <= start < stop <= rows`` for ``window``.

    ``default`` applies when window is None: ``"all"`` or ``"tail"`` (last tenth).
    Raises InputError when the window is empty or malformed.
    """
    if window is None:
        if default == "tail":
            return rows - max(1, rows // 10), rows
        return 0, rows
    if isinstance(window, slice):
        if window.step not in (None, 1):
            raise InputError(f"window step must be 1, got {window.step}")
        start, stop = window.start, window.stop
    else:
        try:
            start, stop = window
        except (TypeError, ValueError):
            raise InputError(f"window must be None, (start, stop) or a slice, got {window!r}") from None
    start = None if start is None else as_int(start, "window start")
    stop = None if stop is None else as_int(stop, "window stop")
    s, e, _ = slice(start, stop).indices(rows)
    if not s < e:
        raise InputError(f"window {window!r} is empty for {rows} samples")
    return s, e


class Metrics:
    """Per tracking output (shape (r,), or (..., r) for Monte Carlo):

    Attributes
    ----------
    rms : ndarray
        Root mean square of e over ``window``.
    max : ndarray
        Maximum of ``|e|`` over ``window``.
    steady_state : ndarray
        Mean (signed) of e over ``steady_window``.
    window, steady_window : (int, int)
        The rows used, ``[start, stop)``.
    """

    def __init__(self, rms, max, steady_state, window, steady_window):  # noqa: A002
        self.rms = rms
        self.max = max
        self.steady_state = steady_state
        self.window = window
        self.steady_window = steady_window

    def __repr__(self):
        return (f"Metrics(rms={self.rms}, max={self.max}, steady_state={self.steady_state}, "
                f"window={self.window}, steady_window={self.steady_window})")


def tracking_metrics(e, window=None, steady_window=None):
    """RMS, maximum and steady-state error of ``e`` ((N+1, r), or (N+1,) for r = 1).

    Parameters
    ----------
    e : (N+1, r) array_like
        Tracking error ``yr - r``.
    window : None, (start, stop) or slice
        Rows for RMS and maximum (default all).
    steady_window : None, (start, stop) or slice
        Rows for the steady-state error (default the last tenth, at least one row).

    Returns
    -------
    Metrics

    Examples
    --------
    >>> import numpy as np
    >>> import minimax_track as mt
    >>> m = mt.tracking_metrics(np.array([[0.1], [-0.2], [0.1]]))
    >>> m.rms.round(4), m.max, m.steady_state
    (array([0.1414]), array([0.2]), array([0.1]))
    """
    arr = as_matrix(e, "e")
    if arr.shape[0] < 1:
        raise InputError("e must have at least one row")
    rows = arr.shape[0]
    win = resolve_window(window, rows)
    steady = resolve_window(steady_window, rows, default="tail")
    rms, mx, ss = _core.tracking_metrics(arr, win, steady)
    return Metrics(np.asarray(rms), np.asarray(mx), np.asarray(ss), win, steady)
