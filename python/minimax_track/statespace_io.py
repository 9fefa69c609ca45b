"""python-control state-space objects in and out: the plant of equation (1) from a system,
and the plant as a system.

A system is taken by duck typing: any object with ``A``, ``B``, ``C``, ``D`` and ``dt``
(a ``control.StateSpace``, or a stand-in), so that python-control is imported only to
build systems, never to recognise them. ``dt`` follows python-control: 0 is continuous
time, True is discrete time with an unspecified sample time, a positive number is the
sample time.

python-control stays optional: the functions that build a ``control.StateSpace`` import
it when called and raise ImportError (one line, how to install it) when it is missing.
"""

import numpy as np

from ._convert import as_float, as_matrix
from ._extras import require
from .errors import InputError

#: The attributes that make an object a state-space system here.
_SYSTEM_ATTRIBUTES = ("A", "B", "C", "D", "dt")

#: Input groups of :func:`plant_to_statespace`: the control input ``u``, the deterministic
#: disturbance ``d``, its random walk ``w`` (both enter through G and H) and the sensor
#: noise ``v``.
PLANT_INPUTS = ("u", "d", "w", "v")
#: Output groups of :func:`plant_to_statespace`: the measurement ``y`` and the tracking
#: output ``yr``.
PLANT_OUTPUTS = ("y", "yr")


def resolve_dt(dt, sys_dt):
    """The sampling time to use for a system, from the caller's ``dt`` and the system's own.

    Parameters
    ----------
    dt : float, True or None
        The caller's: a positive sampling time, or None / True for none given.
    sys_dt : float or True
        The system's (python-control's convention: True for an unspecified sampling time).

    Returns
    -------
    float or True
        A positive finite sampling time, or True (frequencies in rad/sample).

    Raises
    ------
    InputError
        When either is not a positive finite number, or the two contradict each other.

    Examples
    --------
    >>> from minimax_track.statespace_io import resolve_dt
    >>> resolve_dt(None, 0.01), resolve_dt(0.01, True), resolve_dt(None, True)
    (0.01, 0.01, True)
    """
    given = None if dt is None or dt is True else as_float(dt, "dt", positive=True)
    own = None if sys_dt is True else as_float(sys_dt, "the system's dt", positive=True)
    if given is not None and own is not None and given != own:
        raise InputError(f"dt = {given!r} contradicts the system's dt = {own!r}")
    out = own if own is not None else given
    return True if out is None else out


def is_statespace(obj):
    """True when ``obj`` has ``A``, ``B``, ``C``, ``D`` and ``dt`` (a ``control.StateSpace``
    or a stand-in). numpy arrays and matrices are not systems."""
    return not isinstance(obj, np.ndarray) and all(hasattr(obj, k) for k in _SYSTEM_ATTRIBUTES)


def is_continuous(dt):
    """python-control's convention: ``dt == 0`` (and only that) is continuous time; True
    and None are discrete time without a sample time."""
    return dt is not None and dt is not True and not isinstance(dt, np.ndarray) and dt == 0


def system_matrices(sys, name="sys"):
    """``(A, B, C, D, dt)`` of a state-space system, as float64 arrays and its own ``dt``.

    Raises
    ------
    InputError
        When ``sys`` is not a state-space system (e.g. a transfer function: convert it with
        ``control.ss``) or a matrix is not numeric.
    """
    if not is_statespace(sys):
        missing = [k for k in _SYSTEM_ATTRIBUTES if not hasattr(sys, k)]
        raise InputError(f"{name} must be a state-space system (attributes A, B, C, D, dt), got "
                         f"{type(sys).__name__} without {', '.join(missing)}; convert a transfer "
                         "function with control.ss")
    A, B, C, D = (as_matrix(getattr(sys, k), f"{name}.{k}") for k in "ABCD")
    return A, B, C, D, sys.dt


def _labels(sys, attr):
    """A system's labels (python-control's ``state_labels`` etc.) or None."""
    labels = getattr(sys, attr, None)
    return [str(s) for s in labels] if labels else None


def _zoh(A, B, dt):
    """Zero-order-hold discretisation ``(expm(A dt), int_0^dt expm(A s) ds B)`` by the block
    exponential of ``[[A, B], [0, 0]] dt`` (Van Loan), as scipy.signal.cont2discrete does."""
    linalg = require("scipy.linalg", extra="control",
                     what="Plant.from_statespace of a continuous system")
    n, k = B.shape
    M = np.zeros((n + k, n + k))
    M[:n, :n], M[:n, n:] = A * dt, B * dt
    E = linalg.expm(M)
    return E[:n, :n], E[:n, n:]


def plant_arguments(sys, G=None, Cr=None, H=None, V=None, dt=None, state_names=None):
    """The arguments of the plant of equation (1) from a state-space system
    ``x+ = A x + B u``, ``y = C x``: what :meth:`minimax_track.Plant.from_statespace` builds
    the plant from (this module does not import the Plant, which imports it).

    ``A``, ``B`` (the control input) and ``C`` (the measurement) come from ``sys``; the
    disturbance model, which no system can carry, from the arguments.

    Parameters
    ----------
    sys : control.StateSpace or object with A (n, n), B (n, m), C (p, n), D (p, m), dt
        Its ``D`` must be zero: the plant (1) has no feedthrough from ``u`` to ``y``.
    G : (n, nd) array_like
        Disturbance input, required (it cannot be inferred; ``G = sys.B`` models a
        disturbance at the plant input, the usual offset-free choice). For a continuous
        system it is the continuous-time input matrix, discretised with ``B``.
    Cr : (r, n) array_like, optional
        Tracking outputs; default ``C`` (track every measured output). A 1-D array is one
        row.
    H : (p, nd) array_like, optional
        Disturbance feedthrough to the measurement; default zero.
    V : (p, nv) array_like, optional
        Measurement-noise input; default the identity (p, p): one noise per sensor.
    dt : float, optional
        Sample time. A discrete system's own ``dt`` is used (giving another one is an
        error); a continuous system (``dt = 0``) needs it and is discretised with a
        zero-order hold on ``u`` and ``d`` (``C``, ``Cr``, ``H``, ``V`` unchanged).
    state_names : sequence of str, optional
        Default: the system's ``state_labels`` when it has them.

    Returns
    -------
    dict
        ``A, B, G, Cr, C, H, V, dt, state_names``: the keywords of
        :class:`~minimax_track.Plant`, which checks them.

    Raises
    ------
    InputError
        When ``sys`` is not a state-space system, ``D`` is not zero, ``G`` is missing, a
        continuous system comes without ``dt``, or ``dt`` contradicts the system's.
    """
    A, B, C, D, sys_dt = system_matrices(sys)
    if D.size and np.any(D != 0):
        raise InputError("the plant (1) has no feedthrough from u to y, but the system's D is "
                         f"not zero (max |D_ij| = {np.abs(D).max():.3g})")
    if G is None:
        raise InputError("G is required: the disturbance input (n, nd) cannot be inferred from "
                         "the system (G=sys.B models a disturbance at the plant input)")
    G = as_matrix(G, "G")
    if G.shape[0] != A.shape[0]:
        raise InputError(f"G must have {A.shape[0]} rows (the system's states), got {G.shape}")
    if is_continuous(sys_dt):
        if dt is None:
            raise InputError("a continuous-time system (dt = 0) needs dt= to be discretised "
                             "(zero-order hold)")
        dt = as_float(dt, "dt", positive=True)
        A, BG = _zoh(A, np.hstack([B, G]), dt)
        B, G = BG[:, :B.shape[1]], BG[:, B.shape[1]:]
    else:
        dt = resolve_dt(dt, True if sys_dt is None else sys_dt)
        dt = None if dt is True else dt
    p, nd = C.shape[0], G.shape[1]
    Cr = C if Cr is None else as_matrix(Cr, "Cr", row=True)
    H = np.zeros((p, nd)) if H is None else H
    V = np.eye(p) if V is None else V
    if state_names is None:
        state_names = _labels(sys, "state_labels")
    return dict(A=A, B=B, G=G, Cr=Cr, C=C, H=H, V=V, dt=dt, state_names=state_names)


def _names(prefix, k):
    return [f"{prefix}[{i}]" for i in range(k)]


def plant_to_statespace(plant, inputs=("u",), outputs=("y",)):
    """The plant (1) as a discrete-time ``control.StateSpace`` with named signals.

    By default the system from the control input to the measurement, ``x+ = A x + B u``,
    ``y = C x`` (what ``dlqr(sys, Q, R)`` and :meth:`~minimax_track.Plant.from_statespace`
    read); the disturbance and noise inputs and the tracking output on request::

        x+ = A x + B u + G (d + w)
        y  = C x       + H (d + w) + V v
        yr = Cr x

    Parameters
    ----------
    plant : Plant
    inputs : sequence of str
        Groups of :data:`PLANT_INPUTS`, in this order (``u``: m inputs ``u[i]``; ``d``,
        ``w``: nd each; ``v``: nv).
    outputs : sequence of str
        Groups of :data:`PLANT_OUTPUTS`, in this order (``y``: p outputs ``y[i]``; ``yr``: r).

    Returns
    -------
    control.StateSpace
        States labelled with the plant's ``state_names``; ``dt`` the plant's (True when it
        has none).

    Raises
    ------
    InputError
        On an unknown or empty group.
    ImportError
        When python-control is not installed.
    """
    for name, given, known in (("inputs", inputs, PLANT_INPUTS),
                               ("outputs", outputs, PLANT_OUTPUTS)):
        bad = [g for g in given if g not in known] if not isinstance(given, str) else [given]
        if bad or not given:
            raise InputError(f"{name} must be a non-empty sequence of {known}, got {given!r}")
    control = require("control", what="Plant.to_statespace")
    width = {"u": plant.m, "d": plant.nd, "w": plant.nd, "v": plant.nv}
    height = {"y": plant.p, "yr": plant.r}
    B_of = {"u": plant.B, "d": plant.G, "w": plant.G, "v": np.zeros((plant.n, plant.nv))}
    C_of = {"y": plant.C, "yr": plant.Cr}
    # Feedthrough: only the measurement sees d, w (through H) and v (through V), never u.
    D_of = {("y", "d"): plant.H, ("y", "w"): plant.H, ("y", "v"): plant.V}
    B = np.hstack([B_of[g] for g in inputs])
    C = np.vstack([C_of[o] for o in outputs])
    D = np.vstack([np.hstack([D_of.get((o, g), np.zeros((height[o], width[g]))) for g in inputs])
                   for o in outputs])
    return control.StateSpace(
        np.array(plant.A), B, C, D, plant.dt if plant.dt is not None else True,
        inputs=[s for g in inputs for s in _names(g, width[g])],
        outputs=[s for o in outputs for s in _names(o, height[o])],
        states=list(plant.state_names))
