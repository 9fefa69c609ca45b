"""Pole placement by state feedback (python-control's ``place`` convention, ``u = -K x``).

The C++ core implements the Kautsky-Nichols-Van Dooren method 0 (KNV0, as
``scipy.signal.place_poles(method="KNV0")``), extended to complex conjugate pairs with the
pair update of Tits and Yang: the freedom left when B has several columns is spent on a
well-conditioned closed-loop eigenvector matrix. The gain is verified before it is
returned: the eigenvalues of ``A - B K`` must match the requested poles.
"""

import numpy as np

from . import _core
from ._convert import as_matrix, core_options
from .errors import InputError


def _poles(value):
    try:
        arr = np.array(value, dtype=complex)
    except (TypeError, ValueError) as exc:
        raise InputError(f"poles must be a numeric (real or complex) vector: {exc}") from None
    if arr.ndim > 1:
        raise InputError(f"poles must be 1-D, got shape {arr.shape}")
    return np.ascontiguousarray(arr.reshape(-1))


def _options(max_sweeps=None, tol=None, verify_cap=None):
    return core_options(_core.PlaceOptions(), max_sweeps=max_sweeps, tol=tol, verify_cap=verify_cap)


def solve_place(A, B, poles, *, max_sweeps=None, tol=None, verify_cap=None):
    """Place the poles and return the figures of the computation.

    Parameters
    ----------
    A : (n, n) array_like
    B : (n, m) array_like, full column rank
    poles : (n,) array_like, real or complex
        Requested eigenvalues of ``A - B K``, closed under complex conjugation, none
        repeated more than ``m`` times.
    max_sweeps : int, optional
        Cap on KNV0 sweeps (default 30).
    tol : float, optional
        Relative change of ``|det X|`` that stops the sweeps (default 1e-3).
    verify_cap : float, optional
        Largest accepted mismatch ``|eig - pole| / max(max|pole|, ||A||_2)`` (default 1e-6).

    Returns
    -------
    PlaceResult
        ``K`` (m, n); ``poles`` (n,) as placed (real ascending, then conjugate pairs);
        ``eigenvalues`` (n,) computed ``eig(A - B K)`` in the same order; ``max_error``,
        ``tolerance`` (the accepted mismatch), ``condition`` (of the eigenvector matrix,
        the sensitivity of the poles), ``sweeps`` and ``det_change``.

    Raises
    ------
    InputError
        Wrong shapes or number of poles, NaN/Inf, B rank deficient, poles not closed under
        conjugation or repeated more than ``m`` times, an uncontrollable eigenvalue of A
        that is not among the poles, an invalid option.
    NumericalError
        The placed eigenvalues do not match the poles to within the tolerance (the problem
        is too ill-conditioned), or the eigenvector matrix is singular.
    """
    return _core.solve_place(as_matrix(A, "A"), as_matrix(B, "B"), _poles(poles),
                             _options(max_sweeps, tol, verify_cap))


def place(A, B, poles):
    """State feedback gain K such that ``eig(A - B K)`` are the requested poles.

    Same argument order as ``control.place``; agrees with ``scipy.signal.place_poles``
    on the closed-loop eigenvalues.

    Parameters
    ----------
    A : (n, n) array_like
        State matrix.
    B : (n, m) array_like
        Input matrix, of full column rank (1 <= m <= n).
    poles : (n,) array_like, real or complex
        Desired closed-loop eigenvalues: closed under complex conjugation (K is real), none
        repeated more than ``m`` times.

    Returns
    -------
    K : (m, n) ndarray
        Real gain, ``u = -K x``.

    Raises
    ------
    InputError
        Invalid input (see :func:`solve_place`).
    NumericalError
        The result failed its verification.

    Examples
    --------
    >>> import numpy as np
    >>> import minimax_track as mt
    >>> A = np.array([[1.0, 0.1], [0.0, 1.0]]); B = np.array([[0.005], [0.1]])
    >>> K = mt.place(A, B, [0.5, 0.6])
    >>> K.round(6)
    array([[20.,  8.]])
    >>> np.sort(np.linalg.eigvals(A - B @ K)).round(6)
    array([0.5, 0.6])
    """
    return solve_place(A, B, poles).K
