"""Riccati equations, LQR and steady-state Kalman filters (python-control's conventions).

All solvers are the C++ structure-preserving doubling algorithm: every result is verified
(relative residual, closed-loop stability) before it is returned; a failure raises
:class:`minimax_track.NumericalError` naming the measured value.
"""

import numpy as np

from . import _core
from ._convert import as_matrix, core_options


def _options(max_iter=None, tol=None, residual_tol=None):
    return core_options(_core.DareOptions(), max_iter=max_iter, tol=tol, residual_tol=residual_tol)


def solve_dare(A, B, Q, R, S=None, *, max_iter=None, tol=None, residual_tol=None):
    """Solve the DARE and return the solver's figures.

    ``X = A'XA - (A'XB + S)(R + B'XB)^-1 (B'XA + S') + Q``; R may be indefinite.

    Parameters
    ----------
    A : (n, n) array_like
    B : (n, m) array_like
    Q : (n, n) array_like, symmetric
    R : (m, m) array_like, symmetric and invertible (indefinite allowed)
    S : (n, m) array_like, optional cross weight
    max_iter : int, optional
        Cap on doublings (default 60).
    tol : float, optional
        Relative change that stops the doubling (default 1e-13).
    residual_tol : float, optional
        Largest relative residual accepted (default 1e-8).

    Returns
    -------
    DareResult
        ``X`` (n, n), ``iterations``, ``residual`` (relative), ``condition`` (largest
        condition estimate of the matrices inverted: the breakdown figure) and
        ``closed_loop_radius``.
    """
    return _core.solve_dare(as_matrix(A, "A"), as_matrix(B, "B"), as_matrix(Q, "Q"),
                            as_matrix(R, "R"), as_matrix(S, "S", allow_none=True),
                            _options(max_iter, tol, residual_tol))


def dare(A, B, Q, R, S=None):
    """Stabilising solution X (n, n) of the discrete algebraic Riccati equation.

    Same equation and arguments as :func:`solve_dare`; this returns only ``X``, like
    ``scipy.linalg.solve_discrete_are``.
    """
    return solve_dare(A, B, Q, R, S).X


def dlqr(A, B, Q, R, N=None):
    """Discrete-time linear quadratic regulator, ``u = -K x``.

    Parameters
    ----------
    A : (n, n) array_like
    B : (n, m) array_like
    Q : (n, n) array_like, symmetric positive semidefinite
    R : (m, m) array_like, symmetric positive definite
    N : (n, m) array_like, optional cross weight

    Returns
    -------
    K : (m, n) ndarray
        State feedback gain.
    S : (n, n) ndarray
        Solution of the Riccati equation.
    E : (n,) ndarray, complex
        Closed-loop eigenvalues ``eig(A - B K)``.
    """
    res = _core.dlqr(as_matrix(A, "A"), as_matrix(B, "B"), as_matrix(Q, "Q"), as_matrix(R, "R"),
                     as_matrix(N, "N", allow_none=True), _options())
    return res.K, res.S, res.E


def dlqe(A, G, C, QN, RN):
    """Steady-state Kalman predictor gain, like ``control.dlqe``.

    For ``x+ = A x + B u + G w``, ``y = C x + v``, ``E{ww'} = QN``, ``E{vv'} = RN``, the
    estimator ``xe+ = A xe + B u + L (y - C xe)``.

    Parameters
    ----------
    A : (n, n) array_like
    G : (n, q) array_like
    C : (p, n) array_like
    QN : (q, q) array_like, symmetric positive semidefinite
    RN : (p, p) array_like, symmetric positive definite

    Returns
    -------
    L : (n, p) ndarray
        Predictor gain ``A P C' (C P C' + RN)^-1``.
    P : (n, n) ndarray
        Prior error covariance (stabilising DARE solution).
    E : (n,) ndarray, complex
        Estimator eigenvalues ``eig(A - L C)``.
    """
    res = _core.dlqe(as_matrix(A, "A"), as_matrix(G, "G"), as_matrix(C, "C"),
                     as_matrix(QN, "QN"), as_matrix(RN, "RN"), _options())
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
    res = _core.dlqe(as_matrix(A, "A"), as_matrix(G, "G"), as_matrix(C, "C"),
                     as_matrix(QN, "QN"), as_matrix(RN, "RN"), _options())
    return res.Lf, res.P, res.E
