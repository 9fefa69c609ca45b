"""The worst case, computed and simulated: per-channel norms of the real loop and worst
disturbances (sinusoidal and of finite length) for the certificate's game channel and for
the real closed loop.

Two loops are meant by "the loop" here:

* ``"state_feedback"``: the game channel behind gamma (ERRATA N4), ``phi - B Kx2`` from the
  weighted disturbance deviation ``Rd^(1/2) dd`` to ``z = [Q2^(1/2) Cr dx; Ru^(1/2) du]``,
  built by the C++ ``game_channel`` (the same code as ``report["l2_gain"]``). Its norm is
  at most gamma.
* ``"closed_loop"``: plant (1) + augmented Kalman filter + law (17), the loop that
  :func:`minimax_track.simulate` runs (:func:`loop_statespace.loop_channels`). Its norms are
  *not* bounded by gamma: gamma bounds the state-feedback game, not the loop that estimates
  ``x`` and ``d`` from noisy measurements.
"""

import re

import numpy as np

from . import _core
from ._convert import as_float, as_int, core_options
from .errors import InputError, NumericalError
from .loop_statespace import LOOP_INPUTS, loop_channels, loop_state_names
from .norms import hinf_norm_result

LOOPS = ("state_feedback", "closed_loop")
KINDS = ("sinusoid", "finite")
#: Rounding allowed when the finite-N gain is checked against the H-infinity upper bound:
#: the gain is a norm of a computed response (relative error ~ N * 1e-16).
_GAIN_ROUNDING = 1e-10


def _plant_of(design):
    plant = getattr(design, "plant", None)
    if plant is None:
        raise InputError(f"design must be a minimax_track Design (with .plant), got "
                         f"{type(design).__name__}")
    return plant


class LoopNorms:
    """Table of :func:`loop_norms`: one row (a dict) per channel.

    Row keys: ``input`` (group), ``output`` (``"e"`` or ``"e[i]"``), ``status``
    (``"finite"``, ``"unbounded"`` or ``"failed"``), ``norm`` (inf when unbounded, nan when
    failed), ``peak_frequency`` (rad/sample, nan unless finite), ``detail`` (for unbounded:
    the modes on the unit circle the channel sees, with the loop states they live on; for
    failed: the error message).
    """

    def __init__(self, rows, gamma=None, dt=None):
        self.rows, self.gamma, self.dt = rows, gamma, dt

    def __iter__(self):
        return iter(self.rows)

    def __len__(self):
        return len(self.rows)

    def __getitem__(self, key):
        """The row of ``(input, output)``."""
        for row in self.rows:
            if (row["input"], row["output"]) == tuple(key):
                return row
        raise KeyError(key)

    def channels(self, status):
        """``(input, output)`` of the rows with this status."""
        return [(r["input"], r["output"]) for r in self.rows if r["status"] == status]

    def __str__(self):
        head = "H-infinity norms of the closed loop (plant + filter + law (17)) to e"
        if self.gamma is not None:
            head += (f"; not bounded by gamma = {self.gamma:.6g}, which bounds the "
                     "state-feedback game channel")
        lines = [head, f"{'input':<6} {'output':<7} {'norm':>12} {'peak rad/sample':>16}"
                 + (f" {'peak Hz':>10}" if self.dt else "")]
        for r in self.rows:
            cells = f"{r['input']:<6} {r['output']:<7} "
            if r["status"] == "finite":
                cells += f"{r['norm']:12.6g} {r['peak_frequency']:16.6g}"
                if self.dt:
                    cells += f" {r['peak_frequency'] / (2 * np.pi * self.dt):10.4g}"
            else:
                cells += f"{r['status']}: {r['detail']}"
            lines.append(cells)
        return "\n".join(lines)

    __repr__ = __str__


def _unbounded_detail(exc):
    """The modes named in hinf_norm's refusal ("lambda = 1 along x:u zp:u; ..."), else the
    whole message."""
    found = re.search(r"stable system: (.*) is on or outside the unit circle", str(exc))
    return "sees the mode " + found.group(1) if found else str(exc)


def _norm_row(system, names, rtol, **key):
    try:
        res, _ = hinf_norm_result(system, rtol=rtol, state_names=names)
    except InputError as exc:
        if getattr(exc, "code", None) != "assumption":
            raise  # bad data: the whole table is wrong, not this channel
        return dict(key, status="unbounded", norm=np.inf, peak_frequency=np.nan,
                    detail=_unbounded_detail(exc))
    except NumericalError as exc:
        return dict(key, status="failed", norm=np.nan, peak_frequency=np.nan, detail=str(exc))
    return dict(key, status="finite", norm=res.norm, peak_frequency=res.peak_frequency,
                detail="")


def loop_norms(design, inputs=("d", "w", "v"), *, per_output=False, rtol=1e-8):
    """H-infinity norms of the real closed loop from each input group to the tracking error.

    The loop is plant (1) + augmented Kalman filter + law (17)
    (:func:`loop_statespace.loop_channels`), the one :func:`minimax_track.simulate` runs.
    These norms are **not** bounded by gamma: gamma bounds the state-feedback game channel
    (ERRATA N4, ``design.report["l2_gain"]``), not the loop with estimated state and
    disturbance.

    A channel that sees a mode on the unit circle has no finite norm: on the quadrotor the
    filter has modes at exactly 1 (ERRATA E11); :func:`norms.hinf_norm_result` removes the
    modes a channel does not reach or see and names the others. Such a channel gets the row
    "unbounded: sees the mode lambda = ... along <loop states>", a norm computation that
    fails numerically gets "failed: <message>"; the table itself never fails for one channel.

    Parameters
    ----------
    design : Design
        With ``.plant``; the loop uses the design's gains.
    inputs : sequence of str
        Groups of :data:`loop_statespace.LOOP_INPUTS` (``"r"``, ``"dr"``, ``"d"``, ``"w"``,
        ``"v"``), one channel each.
    per_output : bool
        Also one row per component ``e[i]`` of the tracking error (r rows per input).
    rtol : float
        Relative accuracy of each norm (as :func:`norms.hinf_norm`).

    Returns
    -------
    LoopNorms
        Rows ``input, output, status, norm, peak_frequency (rad/sample), detail``;
        ``str()`` is a table.

    Raises
    ------
    InputError
        Not a Design, unknown input group, bad rtol.

    Examples
    --------
    >>> import numpy as np
    >>> import minimax_track as mt
    >>> dt = 0.1; A = np.array([[1, dt], [0, 1]]); B = np.array([[dt**2 / 2], [dt]])
    >>> plant = mt.Plant(A, B, G=B, Cr=[[1, 0]], C=np.eye(2), H=np.zeros((2, 1)), V=np.eye(2))
    >>> weights = mt.Weights(Ru=[[1]], Rd=np.eye(2), Q2=[[10]], Qw=[[1e-2]], Qv=1e-3 * np.eye(2))
    >>> design = mt.design(plant, weights, gamma_margin=1.05)
    >>> norms = mt.loop_norms(design)  # the real loop: plant, filter and law (17)
    >>> row = norms[("d", "e")]  # 4 digits: gamma is found to gamma_tol = 1e-6 only
    >>> row["status"], round(row["norm"], 4), round(row["peak_frequency"], 3)
    ('finite', 0.0813, 0.262)
    >>> print(norms)  # doctest: +ELLIPSIS
    H-infinity norms of the closed loop (plant + filter + law (17)) to e; ...
    input  output          norm  peak rad/sample
    d      e          0.08131...
    """
    plant = _plant_of(design)
    if isinstance(inputs, str) or not inputs or any(g not in LOOP_INPUTS for g in inputs):
        raise InputError(f"inputs must be a non-empty sequence of {LOOP_INPUTS}, got {inputs!r}")
    names = loop_state_names(plant)
    rows = []
    for group in inputs:
        A, B, C, D = loop_channels(plant, design, inputs=(group,), outputs=("e",))
        rows.append(_norm_row((A, B, C, D), names, rtol, input=group, output="e"))
        for i in range(C.shape[0] if per_output else 0):
            rows.append(_norm_row((A, B, C[i:i + 1], D[i:i + 1]), names, rtol,
                                  input=group, output=f"e[{i}]"))
    return LoopNorms(rows, getattr(design, "gamma", None), getattr(plant, "dt", None))


class WorstCase:
    """Result of :func:`worst_case_disturbance`.

    Attributes
    ----------
    signal : (n_steps, k) ndarray
        The disturbance: for ``loop="state_feedback"`` the deviation ``dd`` (k = 2 nd,
        unweighted), for ``"closed_loop"`` the ``d`` of :func:`minimax_track.simulate`
        (k = nd).
    channel_input : (n_steps, k) ndarray
        The channel's own input: ``Rd^(1/2) dd`` (``w = L' dd`` with ``Rd = L L'``) for the
        game channel, ``signal`` itself for the closed loop.
    gain : float
        Predicted ``||z|| / ||channel_input||``: for a sinusoid the steady-state rms ratio (the
        H-infinity norm), for a finite input the l2 gain over n_steps from zero state
        (attained by ``channel_input``; at most ``norm``).
    norm : float
        H-infinity norm of the channel.
    frequency : float
        Peak frequency of the channel, rad/sample (the sinusoid's frequency).
    channel : tuple of ndarray
        ``(A, B, C, D)`` of the channel.
    loop, kind : str
    norm_upper : float
        Upper bound of the H-infinity norm (``norm (1 + 2 rtol)``): ``gain <= norm_upper``.
    matvecs : int
        Applications of ``L'L`` = Lanczos steps (finite kind; 0 for a sinusoid).
    """

    def __init__(self, **fields):
        self.__dict__.update(fields)

    def __repr__(self):
        return (f"<WorstCase {self.loop} {self.kind} n_steps={self.signal.shape[0]} "
                f"gain={self.gain:.6g} norm={self.norm:.6g} frequency={self.frequency:.4g}>")


def _channel(design, loop):
    """``(A, B, C, D)`` of the chosen loop's channel and the unweighting ``w -> dd``."""
    plant = _plant_of(design)
    if loop == "closed_loop":
        return loop_channels(plant, design, inputs=("d",), outputs=("e",)), None
    needed = ("phi", "Bd", "Kx2", "weights")
    if any(getattr(design, k, None) is None for k in needed):
        raise InputError(f"loop='state_feedback' needs a Design with {needed}, got "
                         f"{type(design).__name__}")
    weights = design.weights
    g = _core.game_channel(design.phi, plant.B, design.Bd, design.Kx2, plant.Cr,
                           weights._to_core())
    A, B, C = np.array(g.A), np.array(g.B), np.array(g.C)
    # w = L' dd with Rd = L L' (the Cholesky factor of certificate.cpp), so dd = L'^-1 w.
    Lrd = np.linalg.cholesky(weights.Rd)
    def unweight(w):
        return np.linalg.solve(Lrd.T, w.T).T  # numpy only: scipy is an optional extra
    return (A, B, C, np.zeros((C.shape[0], B.shape[1]))), unweight


def sinusoid(direction, frequency, n_steps):
    """``Re(u e^{j w k})``, k < n_steps, (n_steps, m), with the phase of u chosen so that
    ``u' u`` is real and positive (then ``||Re u|| = 1`` at w = 0 or pi, where u is real)."""
    u = np.asarray(direction, dtype=complex)
    u = u * np.exp(-0.5j * np.angle(u @ u))
    k = np.arange(n_steps)
    return np.real(np.exp(1j * frequency * k)[:, None] * u[None, :])


def worst_case_disturbance(design, n_steps, *, loop="state_feedback", kind="sinusoid",
                           amplitude=1.0, tol=None, max_iter=None, rtol=1e-8):
    """The worst disturbance of ``n_steps`` samples for one loop's channel.

    Parameters
    ----------
    design : Design
    n_steps : int
        Length of the signal, >= 1.
    loop : {"state_feedback", "closed_loop"}
        The certificate's game channel (ERRATA N4: ``phi - B Kx2`` from ``Rd^(1/2) dd`` to
        ``[Q2^(1/2) Cr dx; Ru^(1/2) du]``, norm <= gamma) or the real loop's channel
        ``d -> e`` (plant + filter + law (17); not bounded by gamma).
    kind : {"sinusoid", "finite"}
        ``"sinusoid"``: ``amplitude * Re(u e^{j w k})`` per component of the channel input,
        at the peak frequency w with the worst input direction u (unit, complex) of
        :func:`norms.hinf_norm_result`; in steady state the output/input rms ratio is the
        H-infinity norm. ``"finite"``: the input maximising ``||z||_2 / ||input||_2`` over
        n_steps from zero state, the top eigenvector of ``L'L`` (L the n_steps convolution,
        applied by C++ forward and adjoint recursions, ``_core.lti_response`` and
        ``lti_adjoint_response``) by Lanczos started from the sinusoid
        (``_core.worst_finite_input``); scaled to the rms of the sinusoid,
        ``amplitude / sqrt(2)``. Its gain rises towards the H-infinity norm from below as
        n_steps grows.
    amplitude : float
        > 0, of the channel input (the weighted ``Rd^(1/2) dd`` for the game channel).
    tol : float, optional
        Finite kind: stop when ``gain**2`` (the top Ritz value of ``L'L``) changed by at most
        this (relative) over 3 Lanczos steps; in (0, 1e-2], default 1e-8 (the core's,
        ``_core.WorstInputOptions``). The Ritz value creeps up through the cluster of top
        singular values, so its error can exceed tol: measured 3e-7 relative at tol = 1e-8
        and 10240 steps (small test plant); 2e-8 on the quadrotor's d -> e at 4800 steps.
        The gain is always attained by the returned signal, so it is never too large.
    max_iter : int, optional
        Finite kind: cap on Lanczos steps (each one forward and one adjoint run), >= 1,
        default 300; NumericalError when reached. The basis holds
        ``min(max_iter, n_steps k) + 1`` vectors of ``n_steps k`` floats (InputError above
        2 GiB).
    rtol : float
        Relative accuracy of the H-infinity norm.

    Returns
    -------
    WorstCase
        ``signal`` (n_steps, 2 nd) ``dd`` or (n_steps, nd) ``d``, ``channel_input``, ``gain``,
        ``norm``, ``frequency`` (rad/sample), ``channel``, ``matvecs``.

    Raises
    ------
    InputError
        Bad n_steps, amplitude, loop, kind or options; a channel that sees a mode on or
        outside the unit circle (no finite worst case).
    NumericalError
        The Lanczos iteration did not settle in max_iter steps, or the finite gain exceeds
        the channel's H-infinity bound (a failed verification).

    Examples
    --------
    The game channel's worst sinusoid meets its H-infinity norm, the certificate of the
    design (at most gamma):

    >>> import numpy as np
    >>> import minimax_track as mt
    >>> dt = 0.1; A = np.array([[1, dt], [0, 1]]); B = np.array([[dt**2 / 2], [dt]])
    >>> plant = mt.Plant(A, B, G=B, Cr=[[1, 0]], C=np.eye(2), H=np.zeros((2, 1)), V=np.eye(2))
    >>> weights = mt.Weights(Ru=[[1]], Rd=np.eye(2), Q2=[[10]], Qw=[[1e-2]], Qv=1e-3 * np.eye(2))
    >>> design = mt.design(plant, weights, gamma_margin=1.05)
    >>> wc = mt.worst_case_disturbance(design, 200)
    >>> wc.signal.shape  # (n_steps, 2 nd): [dd; ddhat]
    (200, 2)
    >>> bool(abs(wc.gain - wc.norm) <= 1e-6 * wc.norm <= design.gamma)
    True
    """
    n_steps = as_int(n_steps, "n_steps", 1, 10**8)
    amplitude = as_float(amplitude, "amplitude", positive=True)
    for name, value, known in (("loop", loop, LOOPS), ("kind", kind, KINDS)):
        if not isinstance(value, str) or value not in known:
            raise InputError(f"{name} must be one of {known}, got {value!r}")
    system, unweight = _channel(design, loop)
    res, _ = hinf_norm_result(system, rtol=rtol)
    start = sinusoid(res.input_direction, res.peak_frequency, n_steps)
    if kind == "sinusoid":
        channel_input, gain, matvecs = amplitude * start, res.norm, 0
    else:
        found = _core.worst_finite_input(*system, start, core_options(
            _core.WorstInputOptions(), tol=tol, max_iter=max_iter))
        v, gain, matvecs = np.array(found.input), found.gain, found.steps  # gain attained by v
        if gain > res.upper * (1 + _GAIN_ROUNDING):
            raise NumericalError(f"the finite-N gain {gain!r} exceeds the H-infinity bound "
                                 f"{res.upper!r} of its channel: not verified")
        channel_input = amplitude * np.sqrt(n_steps / 2.0) * v
    signal = channel_input if unweight is None else unweight(channel_input)
    return WorstCase(signal=signal, channel_input=channel_input, gain=gain, norm=res.norm,
                     norm_upper=res.upper, frequency=res.peak_frequency, channel=system,
                     loop=loop, kind=kind, matvecs=matvecs)
