"""Riccati equations, LQR and steady-state Kalman filters (python-control's conventions).

The C++ core solves by the structure-preserving doubling algorithm and, when doubling
breaks down or R is singular or badly conditioned, by the Schur method on the extended
symplectic pencil; a Newton step refines the result. When neither solves the equation as
given (or only with a condition estimate above 1e12) and its states are in units far
apart, both are tried again on the balanced equation (a state scaling by powers of 2,
exact, as scipy's ``balanced=True``), verified there and on the equation as given;
``fallback_reason`` then says so. Modes named in failures are found on the balanced system
too. Every result is verified (relative residual; closed-loop stability with a margin that
rounding cannot fake) before it is returned. A failure raises
:class:`minimax_track.DesignError`: an :class:`~minimax_track.InputError` naming the modes
when (A, B) is not stabilisable or a unit-circle mode is missed by the weight, a
:class:`~minimax_track.NumericalError` otherwise. An ill-conditioned equation (relative condition number above
``CONDITION_WARNING``) warns with :class:`~minimax_track.IllConditionedWarning`.

The calling conventions are python-control's: ``dare(A, B, Q, R, S, E, stabilizing,
method) -> (X, L, G)``, ``dlqr(A, B, Q, R[, N])`` or ``dlqr(sys, Q, R[, N]) -> (K, S, E)``,
``dlqe(A, G, C, QN, RN)`` or ``dlqe(sys, QN, RN) -> (L, P, E)``, a system being any object
with ``A``, ``B``, ``C``, ``D``, ``dt`` (a discrete-time ``control.StateSpace``). Scalars
are 1 x 1; a 1-D array is a row for C (one output), as in python-control, and a column for
B, G, N and S (one input). :func:`solve_dare` gives the solver's figures.
"""

import math
import warnings

import numpy as np

from . import _core
from ._convert import as_matrix, core_options
from .errors import IllConditionedWarning, IndefiniteCostWarning, InputError, NumericalError
from .statespace_io import is_continuous, is_statespace, system_matrices

#: Relative condition numbers above this warn: about cond * 1e-16 of the solution's relative
#: accuracy is lost, so more than half of the 16 digits are then in doubt.
CONDITION_WARNING = 1e8

_METHODS = {"auto": _core.DareMethod.auto, "doubling": _core.DareMethod.doubling,
            "schur": _core.DareMethod.schur}


def _options(max_iter=None, tol=None, residual_tol=None, method="auto"):
    opt = core_options(_core.DareOptions(), max_iter=max_iter, tol=tol, residual_tol=residual_tol)
    if method not in _METHODS:
        raise InputError(f"method must be one of {sorted(_METHODS)}, got {method!r}")
    opt.method = _METHODS[method]
    return opt


def _warn_if_ill_conditioned(res, what):
    if res.condition > CONDITION_WARNING:
        warnings.warn(f"{what} is ill conditioned: relative condition number {res.condition:.3g}, "
                      f"so about {max(0.0, 16 - math.log10(res.condition)):.0f} digits of the "
                      "solution are reliable", IllConditionedWarning, stacklevel=3)


def solve_dare(A, B, Q, R, S=None, *, method="auto", max_iter=None, tol=None, residual_tol=None):
    """Solve the DARE and return the solver's figures.

    ``X = A'XA - (A'XB + S)(R + B'XB)^-1 (B'XA + S') + Q``; R may be indefinite or singular.

    Parameters
    ----------
    A : (n, n) array_like
    B : (n, m) array_like
    Q : (n, n) array_like, symmetric
    R : (m, m) array_like, symmetric (indefinite or singular allowed)
    S : (n, m) array_like, optional cross weight
    method : {"auto", "doubling", "schur"}
        ``"auto"`` (default) uses doubling when R is well conditioned and the Schur method
        on the extended pencil when it is not or when doubling fails; the result says which.
    max_iter : int, optional
        Cap on doublings (default 60, at most 200).
    tol : float, optional
        Relative change that stops the doubling (default 1e-13).
    residual_tol : float, optional
        Largest relative residual accepted (default 1e-8).

    Returns
    -------
    DareResult
        ``X`` (n, n), ``method`` (``"doubling"`` or ``"schur"``), ``fallback_reason`` (why
        the first method was not used, or ``""``; "solved with the states rescaled by 2^a ..
        2^b" when the balanced equation was, whose condition ``condition`` then is),
        ``iterations``, ``refinement_steps``
        (Newton steps), ``residual`` (relative), ``condition`` (relative condition number
        of the equation, as SLICOT's SB02SD estimates it), ``breakdown_condition`` (largest
        condition estimate of ``I + G_k H_k`` in the doubling), ``closed_loop_radius`` and
        ``stabilizing``.

    Raises
    ------
    InputError
        Bad shapes or values, or no stabilising solution because of modes it names.
    NumericalError
        No verified stabilising solution (code ``"no_solution"`` when none exists).

    Examples
    --------
    >>> import numpy as np
    >>> import minimax_track as mt
    >>> dt = 0.1; A = np.array([[1, dt], [0, 1]]); B = np.array([[dt**2 / 2], [dt]])
    >>> res = mt.solve_dare(A, B, np.eye(2), [[1]])
    >>> res.method, bool(res.stabilizing), bool(res.residual < 1e-12)
    ('doubling', True, True)
    """
    res = _solve(A, B, Q, R, S, _options(max_iter, tol, residual_tol, method))
    _warn_if_ill_conditioned(res, "the Riccati equation")
    return res


def _solve(A, B, Q, R, S, opt):
    """The core's DARE solve, without the condition warning (its callers warn, so that the
    warning points at the user's line)."""
    return _core.solve_dare(as_matrix(A, "A"), as_matrix(B, "B"), as_matrix(Q, "Q"),
                            as_matrix(R, "R"), as_matrix(S, "S", allow_none=True), opt)


#: python-control's back-end names for ``method=`` (and its default None), accepted so that
#: its calls run unchanged: each selects the core's automatic choice.
_CONTROL_METHODS = {None: "auto", "scipy": "auto", "slycot": "auto"}


def _method(method):
    """The core's method name for ``method`` (python-control's names mapped to "auto")."""
    return _CONTROL_METHODS[method] if method is None or method in ("scipy", "slycot") else method


def _split(fname, args, names, weights, optional):
    """python-control's calling forms: ``fname(sys, *weights[, *optional])``, the matrices
    ``names`` then being the system's ``A``, ``B``, ``C`` in that order, or
    ``fname(*names, *weights[, *optional])``. Returns (matrices, weights, optional or [])."""
    forms = (f"{fname}({', '.join(names + weights)}[, {', '.join(optional)}]) or "
             f"{fname}(sys, {', '.join(weights)}[, {', '.join(optional)}])")
    if args and (is_statespace(args[0]) or hasattr(args[0], "dt")):  # a system, or an LTI one
        A, B, C, _, dt = system_matrices(args[0])
        if is_continuous(dt):
            raise InputError(f"{fname} needs a discrete-time system, got a continuous-time one "
                             "(dt = 0); discretise it first, e.g. with control.c2d")
        mats, rest = (A, B, C)[:len(names)], args[1:]
    else:
        mats, rest = args[:len(names)], args[len(names):]
    if len(mats) < len(names) or len(rest) not in (len(weights), len(weights) + len(optional)):
        raise InputError(f"{fname} takes {forms}, got {len(args)} positional arguments")
    return mats, rest[:len(weights)], list(rest[len(weights):])


def _generalized_residual(A, B, Q, R, S, E, X, G):
    """Relative residual of ``A'XA - E'XE - (A'XB + S) G + Q`` (G the gain), as the core
    measures the standard equation's: the residual over the sum of its terms' norms."""
    AXA, EXE = A.T @ X @ A, E.T @ X @ E
    cross = (A.T @ X @ B + (S if S.size else 0.0)) @ G
    terms = np.linalg.norm(AXA) + np.linalg.norm(EXE) + np.linalg.norm(cross) + np.linalg.norm(Q)
    return np.linalg.norm(AXA - EXE - cross + Q) / (terms if terms > 0 else 1.0)


def _reduce_descriptor(A, B, E):
    """``(E^-1 A, E^-1 B, E^-1)`` for a well-conditioned E; refused otherwise."""
    n = A.shape[0]
    E = as_matrix(E, "E")
    if E.shape != (n, n) or B.shape[0] != n:
        raise InputError(f"E must be {n} x {n} and B must have {n} rows (A is {A.shape[0]} x "
                         f"{A.shape[1]}), got E {E.shape[0]} x {E.shape[1]} and B "
                         f"{B.shape[0]} x {B.shape[1]}")
    for name, M in (("A", A), ("B", B), ("E", E)):
        if not np.all(np.isfinite(M)):
            raise InputError(f"{name} has {int(np.sum(~np.isfinite(M)))} NaN or Inf entries")
    cond = np.linalg.cond(E) if n else 1.0
    # The reduction multiplies by E^-1: above CONDITION_WARNING more than half of the
    # digits would be lost in it, whatever the solver does afterwards.
    if not cond <= CONDITION_WARNING:
        raise InputError("E must be well conditioned (condition number <= "
                         f"{CONDITION_WARNING:.0e}) to be reduced to the standard equation, "
                         f"got {cond:.3g}; singular E (descriptor systems) are not supported")
    Einv = np.linalg.inv(E)
    return Einv @ A, Einv @ B, Einv, E


def dare(A, B, Q, R=None, S=None, E=None, stabilizing=True, method=None):
    """Solve the discrete algebraic Riccati equation, like ``control.dare``.

    ``A'XA - E'XE - (A'XB + S)(B'XB + R)^-1 (B'XA + S') + Q = 0`` (E = I unless given);
    R may be indefinite or singular. :func:`solve_dare` gives the solver's figures instead.

    Parameters
    ----------
    A : (n, n) array_like
    B : (n, m) array_like
    Q : (n, n) array_like, symmetric
    R : (m, m) array_like, symmetric, optional
        Default the identity, as in python-control.
    S : (n, m) array_like, optional
        Cross weight.
    E : (n, n) array_like, optional
        Well-conditioned (condition number at most :data:`CONDITION_WARNING`): the equation
        is reduced to the standard one in ``E'XE`` with ``E^-1 A``, ``E^-1 B``, and the
        result is verified on the generalized equation itself.
    stabilizing : bool
        Only True (the stabilising solution) is supported; False raises InputError (the
        core has no anti-stabilising solver; python-control needs slycot for it).
    method : {None, "auto", "doubling", "schur", "scipy", "slycot"}
        The core's solver (see :func:`solve_dare`); python-control's back-end names
        ``"scipy"``, ``"slycot"`` and None mean ``"auto"``.

    Returns
    -------
    X : (n, n) ndarray
        Stabilising solution.
    L : (n,) ndarray, complex
        Closed-loop eigenvalues ``eig(A - B G)`` (generalized, with respect to E).
    G : (m, n) ndarray
        Gain ``(B'XB + R)^-1 (B'XA + S')``.

    Raises
    ------
    InputError
        Bad input, an unsupported option, or no stabilising solution because of modes it
        names.
    NumericalError
        No verified stabilising solution.

    Examples
    --------
    >>> import numpy as np
    >>> import minimax_track as mt
    >>> dt = 0.1; A = np.array([[1, dt], [0, 1]]); B = np.array([[dt**2 / 2], [dt]])
    >>> X, L, G = mt.dare(A, B, np.eye(2), [[1]])  # control.dare's convention
    >>> bool(np.all(np.abs(L) < 1)), G.shape
    (True, (1, 2))
    """
    if not isinstance(stabilizing, (bool, np.bool_)):
        raise InputError(f"stabilizing must be a bool, got {stabilizing!r}")
    if not stabilizing:
        raise InputError("stabilizing=False (the anti-stabilising solution) is not supported: "
                         "the core computes the stabilising solution only")
    A, B, Q = as_matrix(A, "A"), as_matrix(B, "B"), as_matrix(Q, "Q")
    R = np.eye(B.shape[1]) if R is None else as_matrix(R, "R")
    S = as_matrix(S, "S", allow_none=True)
    opt = _options(method=_method(method))
    if E is None:
        res = _core.dare_and_gain(A, B, Q, R, S, opt)  # the gain and eig(A - B G), checked
        _warn_if_ill_conditioned(res.dare, "the Riccati equation")
        return res.S, res.E, res.K
    Ar, Br, Einv, E = _reduce_descriptor(A, B, E)
    res = _core.dare_and_gain(Ar, Br, Q, R, S, opt)
    _warn_if_ill_conditioned(res.dare, "the Riccati equation")
    # Y = E'XE: B'XB = Br'Y Br and B'XA = Br'Y Ar, so Y's gain is X's
    Y, G, L = res.S, res.K, res.E
    X = Einv.T @ Y @ Einv
    X = 0.5 * (X + X.T)
    residual = _generalized_residual(A, B, Q, R, S, E, X, G)
    tol = _core.DareOptions().residual_tol  # the core's own acceptance threshold
    if not residual <= tol:
        raise NumericalError(f"the generalized Riccati solution failed verification: relative "
                             f"residual {residual:.3g} > {tol:.3g} (E has condition number "
                             f"{np.linalg.cond(E):.3g})")
    return X, L, G


def dlqr(*args, N=None, method=None):
    """dlqr(A, B, Q, R[, N]) or dlqr(sys, Q, R[, N]): discrete-time LQR, ``u = -K x``.

    Minimises ``sum x'Qx + u'Ru + 2 x'Nu``, like ``control.dlqr``. Where the cost is not
    positive semidefinite (``Q`` or ``Q - N R^-1 N'`` indefinite, ``R`` not definite),
    python-control solves anyway; so does this, after an
    :class:`~minimax_track.IndefiniteCostWarning`: the result is then the stabilising
    solution of the Riccati equation, which need not minimise the cost.

    Parameters
    ----------
    A : (n, n) array_like
    B : (n, m) array_like
    sys : control.StateSpace, discrete time
        Or any object with ``A``, ``B``, ``C``, ``D``, ``dt`` (``dt != 0``): stands for A, B.
    Q : (n, n) array_like, symmetric positive semidefinite
    R : (m, m) array_like, symmetric positive definite
    N : (n, m) array_like, optional
        Cross weight (positional or keyword).
    method : {None, "auto", "doubling", "schur", "scipy", "slycot"}
        See :func:`dare`.

    Returns
    -------
    K : (m, n) ndarray
        State feedback gain.
    S : (n, n) ndarray
        Solution of the Riccati equation.
    E : (n,) ndarray, complex
        Closed-loop eigenvalues ``eig(A - B K)``.

    Raises
    ------
    InputError
        Bad input, a continuous-time system, or (A, B) not stabilisable / a unit-circle
        mode unseen by Q (named).

    Examples
    --------
    >>> import numpy as np
    >>> import minimax_track as mt
    >>> dt = 0.1; A = np.array([[1, dt], [0, 1]]); B = np.array([[dt**2 / 2], [dt]])
    >>> K, S, E = mt.dlqr(A, B, np.eye(2), [[1]])
    >>> K.shape, bool(np.all(np.abs(E) < 1))
    ((1, 2), True)
    """
    (A, B), (Q, R), extra = _split("dlqr", args, ["A", "B"], ["Q", "R"], ["N"])
    if extra:
        if N is not None:
            raise InputError("dlqr got N both as a positional and as a keyword argument")
        N = extra[0]
    A, B, Q, R = as_matrix(A, "A"), as_matrix(B, "B"), as_matrix(Q, "Q"), as_matrix(R, "R")
    N = as_matrix(N, "N", allow_none=True)
    opt = _options(method=_method(method))
    try:
        res = _core.dlqr(A, B, Q, R, N, opt)
    except InputError as exc:
        if getattr(exc, "code", None) != "not_definite":
            raise
        indefinite = str(exc)
    else:
        _warn_if_ill_conditioned(res.dare, "the LQR Riccati equation")
        return res.K, res.S, res.E
    # The core's definiteness test (one tolerance, in C++) decided; python-control would
    # solve without a word, so warn and solve the equation as it stands.
    warnings.warn(f"{indefinite}, as the LQR cost [Q N; N' R] needs; solving the Riccati "
                  "equation anyway (as python-control does): its stabilising solution need not "
                  "minimise the cost", IndefiniteCostWarning, stacklevel=2)
    res = _core.dare_and_gain(A, B, Q, R, N, opt)
    _warn_if_ill_conditioned(res.dare, "the LQR Riccati equation")
    return res.K, res.S, res.E


def _kalman(A, G, C, QN, RN, method=None):
    res = _core.dlqe(as_matrix(A, "A"), as_matrix(G, "G"), as_matrix(C, "C", row=True),
                     as_matrix(QN, "QN"), as_matrix(RN, "RN"), _options(method=_method(method)))
    _warn_if_ill_conditioned(res.dare, "the filter Riccati equation")
    return res


def dlqe(*args, method=None):
    """dlqe(A, G, C, QN, RN) or dlqe(sys, QN, RN): steady-state Kalman predictor gain, like
    ``control.dlqe``.

    For ``x+ = A x + B u + G w``, ``y = C x + v``, ``E{ww'} = QN``, ``E{vv'} = RN``, the
    estimator ``xe+ = A xe + B u + L (y - C xe)``.

    Parameters
    ----------
    A : (n, n) array_like
    G : (n, q) array_like
    C : (p, n) array_like
        A 1-D array is one row (one output), as in python-control.
    sys : control.StateSpace, discrete time
        Or any object with ``A``, ``B``, ``C``, ``D``, ``dt`` (``dt != 0``): stands for A,
        G, C with **G = sys.B**, python-control's reading.
    QN : (q, q) array_like, symmetric positive semidefinite
    RN : (p, p) array_like, symmetric positive definite
    method : {None, "auto", "doubling", "schur", "scipy", "slycot"}
        See :func:`dare`.

    Returns
    -------
    L : (n, p) ndarray
        Predictor gain ``A P C' (C P C' + RN)^-1``.
    P : (n, n) ndarray
        Prior error covariance (stabilising DARE solution).
    E : (n,) ndarray, complex
        Estimator eigenvalues ``eig(A - L C)``.

    Raises
    ------
    InputError
        Bad input, a continuous-time system, a cross covariance NN (not supported, nor by
        python-control), or no stabilising filter because of undetectable or unexcited
        modes (named).

    Examples
    --------
    >>> import numpy as np
    >>> import minimax_track as mt
    >>> dt = 0.1; A = np.array([[1, dt], [0, 1]]); B = np.array([[dt**2 / 2], [dt]])
    >>> L, P, E = mt.dlqe(A, B, np.eye(2), [[1]], np.eye(2))
    >>> L.shape, bool(np.all(np.abs(E) < 1))
    ((2, 2), True)
    """
    (A, G, C), (QN, RN), extra = _split("dlqe", args, ["A", "G", "C"], ["QN", "RN"], ["NN"])
    if extra:
        raise InputError("the cross covariance NN of dlqe is not supported (nor by python-control)")
    res = _kalman(A, G, C, QN, RN, method)
    return res.L, res.P, res.E


def dlqe_filter(A, G, C, QN, RN):
    """Steady-state Kalman filter gain in current-estimate form.

    The same filter as :func:`dlqe`, written as a measurement update
    ``x = xp + Lf (y - C xp)`` followed by the time update ``xp+ = A x + B u``.

    Returns
    -------
    Lf : (n, p) ndarray
        Filter gain ``P C' (C P C' + RN)^-1`` (so that ``L = A Lf``).
    P : (n, n) ndarray
        Prior error covariance.
    E : (n,) ndarray, complex
        Estimator eigenvalues ``eig(A (I - Lf C))``.
    """
    res = _kalman(A, G, C, QN, RN)
    return res.Lf, res.P, res.E
