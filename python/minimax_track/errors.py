"""Exceptions raised by minimax_track.

Every failure of the C++ core arrives as a subclass of :class:`DesignError`:

* :class:`InputError` (also a ``ValueError``): wrong shapes, NaN/Inf, weights that are not
  symmetric or not definite, a violated assumption of the paper, an invalid option.
* :class:`NumericalError` (also a ``numpy.linalg.LinAlgError``): a solver that did not
  converge, broke down, or whose result failed verification.
* :class:`InfeasibleError` (a :class:`NumericalError`): no feasible gamma in the search range.

An interrupted computation (Ctrl-C during a long C++ solve) raises ``KeyboardInterrupt``.
A result that is verified but whose equation is ill conditioned comes with an
:class:`IllConditionedWarning`.

The message names the condition and the measured value; ``code`` is the core's error code.
"""

import numpy as np


class DesignError(Exception):
    """Base class of every error of minimax_track."""

    code = "error"


class InputError(DesignError, ValueError):
    """Bad input: shape, finiteness, symmetry, definiteness, a paper assumption, an option.

    Examples
    --------
    >>> import minimax_track as mt
    >>> try:
    ...     mt.place([[1.0]], [[1.0]], [float("nan")])
    ... except mt.InputError as e:
    ...     print(type(e).__name__, isinstance(e, ValueError))
    InputError True
    """


class NumericalError(DesignError, np.linalg.LinAlgError):
    """A numerical computation failed: no convergence, breakdown, failed verification."""


class InfeasibleError(NumericalError):
    """No feasible gamma was found."""


class IllConditionedWarning(UserWarning):
    """A verified result of an ill-conditioned problem: some of its digits are not reliable."""


class IndefiniteCostWarning(UserWarning):
    """A quadratic cost that is not positive semidefinite, solved anyway (as python-control
    does): the result solves its equation but need not minimise the cost."""


class UnboundedWarning(UserWarning):
    """An l-infinity bound is infinite: the channel sees a mode on or outside the unit circle."""


def _make(code, is_input_error, message):
    """Build the exception for a core error code (called by the bindings).

    ``is_input_error`` is the core's own decision (``mt::is_input_error``), so that which
    codes are input errors is decided in one place.
    """
    if code == "infeasible":
        cls = InfeasibleError
    elif is_input_error:
        cls = InputError
    else:
        cls = NumericalError
    exc = cls(message)
    exc.code = code
    return exc
