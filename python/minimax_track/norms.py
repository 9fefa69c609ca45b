"""System norms of discrete-time systems: the H-infinity norm and the singular-value response.

``hinf_norm(sys) -> gpeak, fpeak`` follows ``control.linfnorm``: the largest singular value
of ``G(e^{jw}) = C (e^{jw} I - A)^-1 B + D`` over frequency and the frequency where it
peaks. The C++ core computes it by the level-set method on the symplectic pencil; the final
level is proven by a verified solution of its bounded-real Riccati equation or, where that
test does not apply, by the pencil and an independent frequency sweep.
"""

import numpy as np

from . import _core
from ._convert import as_float, as_matrix, as_vector, core_options
from ._extras import require
from .errors import InputError
from .statespace_io import resolve_dt


def _discrete_statespace(sys, dt):
    """(A, B, C, D, dt, state names) of a control.StateSpace / TransferFunction or of a
    tuple ``(A, B, C, D)``; ``dt`` True means frequencies in rad/sample."""
    if isinstance(sys, (tuple, list)):
        if len(sys) != 4:
            raise InputError(f"a system given as a tuple must be (A, B, C, D), got {len(sys)} items")
        A, B, C, D = (as_matrix(M, name) for M, name in zip(sys, "ABCD"))
        return A, B, C, D, resolve_dt(dt, True), []
    if not all(hasattr(sys, k) for k in ("dt", "ninputs", "noutputs")):
        raise InputError("sys must be a control.StateSpace, a control.TransferFunction or a "
                         f"tuple (A, B, C, D), got {type(sys).__name__}")
    control = require("control", "control", "hinf_norm of a python-control system")
    ss = control.ss(sys)
    if ss.dt == 0:
        raise InputError("a discrete-time system is needed, got a continuous-time one "
                         "(dt = 0); discretise it first, e.g. with control.c2d")
    A, B, C, D = (as_matrix(getattr(ss, k), k) for k in "ABCD")
    names = list(getattr(ss, "state_labels", []) or [])
    return A, B, C, D, resolve_dt(dt, True if ss.dt in (None, True) else ss.dt), names


def hinf_norm(sys, *, dt=None, rtol=1e-8, max_iter=None):
    """H-infinity norm of a stable discrete-time system and its peak frequency.

    Parameters
    ----------
    sys : control.StateSpace, control.TransferFunction or tuple (A, B, C, D)
        ``A`` (n, n), ``B`` (n, m), ``C`` (p, n), ``D`` (p, m). Modes on or outside the unit
        circle are allowed only where the input does not reach or the output does not see
        them (they are removed first).
    dt : float or True, optional
        Sampling time of a tuple system (frequencies then in rad/s); default True
        (rad/sample). For a python-control system its own ``dt`` is used.
    rtol : float
        Relative accuracy of the norm, in [1e-14, 1e-2] (default 1e-8): the true norm lies
        in ``[gpeak, gpeak (1 + 2 rtol)]``.
    max_iter : int, optional
        Cap on level-set iterations (default 60).

    Returns
    -------
    gpeak : float
        ``max_w sigma_max(G(e^{jw}))``, attained at ``fpeak``.
    fpeak : float
        The peak frequency in [0, pi / dt] rad/s (rad/sample when dt is True).

    Raises
    ------
    InputError
        Not a discrete-time system, wrong shapes, NaN/Inf, bad options, or a mode on or
        outside the unit circle that the transfer function sees (named, with its states).
    NumericalError
        The iteration did not converge or the result failed its sweep verification.

    Examples
    --------
    ``x+ = 0.5 x + u``, ``y = x``: the peak is at frequency 0, ``1 / (1 - 0.5)``.

    >>> import numpy as np
    >>> import minimax_track as mt
    >>> sys = (np.array([[0.5]]), np.array([[1.0]]), np.array([[1.0]]), np.array([[0.0]]))
    >>> mt.hinf_norm(sys, dt=True)
    (2.0, 0.0)
    """
    result, sys_dt = hinf_norm_result(sys, dt=dt, rtol=rtol, max_iter=max_iter)
    return result.norm, result.peak_frequency / (1.0 if sys_dt is True else sys_dt)


def hinf_norm_result(sys, *, dt=None, rtol=1e-8, max_iter=None, state_names=None):
    """The core's full result of :func:`hinf_norm` and the system's dt (True: none).

    The result has ``norm``, ``upper``, ``peak_frequency`` in rad/sample,
    ``input_direction``, ``output_direction``, ``iterations``, ``pencil_solves``,
    ``verified_by`` (``"riccati"``: the level ``upper`` has a verified stabilising
    bounded-real Riccati solution; ``"sweep"``: the pencil found no crossing there and a
    frequency sweep confirmed it), ``sweep_max`` and ``removed_modes``. ``state_names`` (n
    strings) name the states in the error about a mode the system sees (default: the
    system's own labels, else x<i>)."""
    A, B, C, D, sys_dt, names = _discrete_statespace(sys, dt)
    if state_names is not None:
        names = list(state_names)
    opt = core_options(_core.HinfOptions(), rtol=rtol, max_iter=max_iter)
    opt.state_names = [str(n) for n in names]
    return _core.hinf_norm(A, B, C, D, opt), sys_dt


def sigma_max_response(sys, omega, *, dt=None):
    """Largest singular value of the frequency response at each frequency.

    Parameters
    ----------
    sys : control.StateSpace, control.TransferFunction or tuple (A, B, C, D)
    omega : (k,) array_like
        Frequencies in rad/s (rad/sample when the system has no dt).
    dt : float or True, optional
        As in :func:`hinf_norm`.

    Returns
    -------
    (k,) ndarray
        ``sigma_max(G(e^{j omega dt}))``; ``inf`` at a pole on the unit circle.

    Examples
    --------
    >>> import numpy as np
    >>> import minimax_track as mt
    >>> sys = (np.array([[0.5]]), np.array([[1.0]]), np.array([[1.0]]), np.array([[0.0]]))
    >>> mt.sigma_max_response(sys, [0.0, np.pi], dt=True).round(4)  # 1/|z - 0.5| at z = 1, -1
    array([2.    , 0.6667])
    """
    A, B, C, D, sys_dt, _ = _discrete_statespace(sys, dt)
    w = as_vector(omega, "omega") * (1.0 if sys_dt is True else sys_dt)
    if not np.all(np.isfinite(w)):
        raise InputError("omega has NaN or Inf entries")
    return _core.sigma_max_response(A, B, C, D, w)
