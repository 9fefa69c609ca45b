"""The closed loop (plant (1), filter, law (17)) as one LTI system, for python-control.

State ``s_k = [x_k; zp_k]`` (n + n + nd: plant state and the filter's prior estimate),
input ``q_k = [r_{k+1}; r_k; d_k; w_k; v_k]`` (2 r + 2 nd + nv), outputs
``[x_k; xhat_k; dhat_k; ut_k; yr_k; y_k]``. With ``z = (I - L Ca) zp + L y``::

    y_k     = C x_k + H (d_k + w_k) + V v_k
    ut_k    = -Kx xhat_k + Kd dhat_k + (Kr - KS2) r_{k+1} + KS2 r_k
    x_{k+1} = A x_k + B ut_k + G (d_k + w_k)
    zp_k+1  = Aa z_k + Ba ut_k

With ``preview=Np`` (:mod:`minimax_track.preview`) the window's further references
``r_{k+2} .. r_{k+1+Np}`` are appended to the input (``q_k = [r_{k+1}; r_k; d_k; w_k; v_k;
r_{k+2}; ..; r_{k+1+Np}]``, the ``r_k`` columns then zero) and the law is the preview law.

This is the same loop as :func:`minimax_track.simulation.simulate` (without an earth-frame
rotation or a nonlinear model) as a matrix quadruple, for analysis (poles, frequency
responses) and to check the simulator against ``control.forced_response``; the
simulator's own loop is in C++ (``cpp/``), not here. The loop is built as the plant closed
by the controller alone (:func:`controller_matrices`), which
:func:`controller_statespace` gives as a ``control.StateSpace`` for python-control's
``interconnect`` and ``feedback``.
"""

import numpy as np

from . import _core
from ._extras import require
from .controller import gains_for
from .errors import InputError
from .plant import core_plant

#: Input groups of :func:`loop_channels`: the reference level ``r_k``, its increment
#: ``dr_k = r_{k+1} - r_k``, the disturbance ``d``, its random walk ``w`` and the sensor
#: noise ``v``.
LOOP_INPUTS = ("r", "dr", "d", "w", "v")
#: Output groups of :func:`loop_channels`: the tracking error ``e_k = yr_k - r_k``, the
#: state estimation error ``xe_k = xhat_k - x_k``, the disturbance estimation error
#: ``de_k = dhat_k - (d_k + w_k)`` and the input ``u``.
LOOP_OUTPUTS = ("e", "xe", "de", "u")


def controller_matrices(plant, design, preview=0):
    """``(A, B, C, D)`` of the controller alone (filter and law (17)), numpy arrays.

    State ``zp_k`` (n + nd, the filter's prior estimate), input ``c_k = [y_k; r_{k+1};
    r_k]`` (p + 2 r; with ``preview=Np`` the window's further references ``r_{k+2} ..
    r_{k+1+Np}`` appended, the ``r_k`` columns then zero), output ``[ut_k; z_k]`` (m + n +
    nd, ``z = [xhat; dhat]`` the updated estimate)::

        z_k    = (I - L Ca) zp_k + L y_k
        ut_k   = [-Kx, Kd] z_k + (Kr - KS2) r_{k+1} + KS2 r_k
        zp_k+1 = Aa z_k + Ba ut_k

    Parameters
    ----------
    plant, design : Plant, Design (or a stand-in without preview)
    preview : int
        Steps of preview Np (default 0: the paper's law).

    Returns
    -------
    A : (n+nd, n+nd)
    B : (n+nd, p + 2r + Np r)
    C : (m + n + nd, n+nd)
    D : (m + n + nd, p + 2r + Np r)
    """
    g = gains_for(plant, design, preview)
    Np = int(g.preview)
    Aa, Ba, Ca, L = np.array(g.Aa), np.array(g.Ba), np.array(g.Ca), np.array(g.L)
    Kx, KS2, Kr, Kd = np.array(g.Kx), np.array(g.KS2), np.array(g.Kr), np.array(g.Kd)
    na, p, r = Aa.shape[0], Ca.shape[0], Kr.shape[1]
    nc = p + 2 * r + Np * r
    # z = Zz zp + Zc c
    Zz = np.eye(na) - L @ Ca
    Zc = np.zeros((na, nc))
    Zc[:, :p] = L
    # ut = Kz z + the reference gains
    Kz = np.hstack([-Kx, Kd])
    Uz, Uc = Kz @ Zz, Kz @ Zc
    if Np == 0:
        Uc[:, p:p + r] += Kr - KS2
        Uc[:, p + r:p + 2 * r] += KS2
    else:  # the window gains on r_{k+1} .. r_{k+1+Np}, Kr folded in (as the controller's)
        Kw = np.array(_core.preview_window_gains(g))
        Uc[:, p:p + r] += Kw[:, :r]
        Uc[:, p + 2 * r:] += Kw[:, r:]
    return Aa @ Zz + Ba @ Uz, Aa @ Zc + Ba @ Uc, np.vstack([Uz, Zz]), np.vstack([Uc, Zc])


def closed_loop_matrices(plant, design, preview=0):
    """``(A, B, C, D)`` of the closed loop (see the module docstring), numpy arrays: the
    plant (1) closed by :func:`controller_matrices`.

    Parameters
    ----------
    plant, design : Plant, Design (or a stand-in without preview)
    preview : int
        Steps of preview Np (default 0: the paper's law, today's matrices exactly).

    Returns
    -------
    A : (2n+nd, 2n+nd)
    B : (2n+nd, 2r+2nd+nv + Np r)
    C : (n + n + nd + m + r + p, 2n+nd)
    D : (n + n + nd + m + r + p, 2r+2nd+nv + Np r)
    """
    pc = core_plant(plant)
    A, Bp, G, Cr, Cm, H, V = (np.array(getattr(pc, k)) for k in "A B G Cr C H V".split())
    Ak, Bk, Ck, Dk = controller_matrices(plant, design, preview)
    n, nd, m, r, p, nv = A.shape[0], G.shape[1], Bp.shape[1], Cr.shape[0], Cm.shape[0], V.shape[1]
    na = n + nd
    nq0 = 2 * r + 2 * nd + nv
    Np = (Bk.shape[1] - p - 2 * r) // r
    nq = nq0 + Np * r
    # Input blocks: columns of q.
    i_r1, i_r0 = slice(0, r), slice(r, 2 * r)
    i_d, i_w = slice(2 * r, 2 * r + nd), slice(2 * r + nd, 2 * r + 2 * nd)
    i_v, i_ahead = slice(2 * r + 2 * nd, nq0), slice(nq0, nq)
    # y = Ys s + Yq q
    Ys = np.hstack([Cm, np.zeros((p, na))])
    Yq = np.zeros((p, nq))
    Yq[:, i_d] = H
    Yq[:, i_w] = H
    Yq[:, i_v] = V
    # The controller's input c = [y; r1; r0; ahead] = Ms s + Mq q, its state zp = Pz s.
    Ms = np.vstack([Ys, np.zeros((Bk.shape[1] - p, 2 * n + nd))])
    Mq = np.zeros((Bk.shape[1], nq))
    Mq[:p] = Yq
    Mq[p:p + r, i_r1] = np.eye(r)
    Mq[p + r:p + 2 * r, i_r0] = np.eye(r)
    Mq[p + 2 * r:, i_ahead] = np.eye(Np * r)
    Pz = np.hstack([np.zeros((na, n)), np.eye(na)])
    # Its outputs ut (first m rows) and z: O = Os s + Oq q.
    Os, Oq = Ck @ Pz + Dk @ Ms, Dk @ Mq
    Us, Uq, Zs, Zq = Os[:m], Oq[:m], Os[m:], Oq[m:]
    # Next state.
    Acl = np.vstack([np.hstack([A, np.zeros((n, na))]) + Bp @ Us, Ak @ Pz + Bk @ Ms])
    Bx = Bp @ Uq
    Bx[:, i_d] += G
    Bx[:, i_w] += G
    Bcl = np.vstack([Bx, Bk @ Mq])
    Xs = np.hstack([np.eye(n), np.zeros((n, na))])
    Ccl = np.vstack([Xs, Zs, Us, Cr @ Xs, Ys])
    Dcl = np.vstack([np.zeros((n, nq)), Zq, Uq, np.zeros((r, nq)), Yq])
    return Acl, Bcl, Ccl, Dcl


def _names(prefix, k):
    return [f"{prefix}[{i}]" for i in range(k)]


def controller_statespace(design, plant=None, preview=0, estimates=False, dt=None):
    """The controller (filter and law (17)) as a discrete-time ``control.StateSpace``.

    The system of :func:`controller_matrices`: inputs ``y[i]`` (p), ``r_next[i]`` (r, the
    reference r_{k+1}), ``r[i]`` (r, r_k) and with ``preview=Np`` ``r_ahead{j}[i]``
    (r_{k+1+j}, j = 1..Np); output ``u[i]`` (m); states ``zp[i]`` (n + nd, the prior
    estimate of ``[x; d]``, the simulator's ``xhat0`` at k = 0). Closing it around the plant
    (``control.interconnect`` with :func:`minimax_track.statespace_io.plant_to_statespace`,
    whose signal names match, or ``control.feedback`` with the sign +1: ``u`` is the
    controller's output, not subtracted) gives the loop of :func:`minimax_track.simulate`.

    Parameters
    ----------
    design : Design, or a stand-in with Kx, KS2, Kr, Kd, L (then ``plant`` is needed)
    plant : Plant, optional
        Default ``design.plant``.
    preview : int
        Steps of preview Np (default 0: the paper's law).
    estimates : bool
        Also output the updated estimates ``xhat[i]`` (n) and ``dhat[i]`` (nd) after ``u``.
    dt : float or True, optional
        Default the plant's sample time (True, unspecified, when it has none).

    Returns
    -------
    control.StateSpace

    Raises
    ------
    InputError
        Without a plant, or on bad gains or ``preview``.
    ImportError
        When python-control is not installed.

    Examples
    --------
    >>> import numpy as np
    >>> import minimax_track as mt
    >>> dt = 0.1; A = np.array([[1, dt], [0, 1]]); B = np.array([[dt**2 / 2], [dt]])
    >>> plant = mt.Plant(A, B, G=B, Cr=[[1, 0]], C=np.eye(2), H=np.zeros((2, 1)), V=np.eye(2),
    ...                  dt=dt)
    >>> weights = mt.Weights(Ru=[[1]], Rd=np.eye(2), Q2=[[10]], Qw=[[1e-2]], Qv=1e-3 * np.eye(2))
    >>> design = mt.design(plant, weights, gamma_margin=1.05)
    >>> K = design.controller_statespace()
    >>> K.ninputs, K.noutputs  # y (2), r_next (1), r (1) -> u (1)
    (4, 1)
    """
    if plant is None:
        plant = getattr(design, "plant", None)
        if plant is None:
            raise InputError("controller_statespace needs the plant: design has no .plant, "
                             "pass plant=")
    control = require("control", what="controller_statespace")
    A, B, C, D = controller_matrices(plant, design, preview)
    n, nd, m, p, r = plant.n, plant.nd, plant.m, plant.p, plant.r
    if not estimates:
        C, D = C[:m], D[:m]
    Np = (B.shape[1] - p - 2 * r) // r
    if dt is None:
        dt = getattr(plant, "dt", None) or True
    return control.StateSpace(
        A, B, C, D, dt,
        inputs=_names("y", p) + _names("r_next", r) + _names("r", r)
        + [f"r_ahead{j}[{i}]" for j in range(1, Np + 1) for i in range(r)],
        outputs=_names("u", m) + (_names("xhat", n) + _names("dhat", nd) if estimates else []),
        states=_names("zp", n + nd))


def closed_loop_statespace(plant, design, dt=None, preview=0):
    """The closed loop as a discrete-time ``control.StateSpace`` with named signals.

    Inputs ``r_next[i]``, ``r[i]``, ``d[i]``, ``w[i]``, ``v[i]`` and with ``preview=Np``
    ``r_ahead{j}[i]`` (= r_{k+1+j}, j = 1..Np); outputs ``x[i]``, ``xhat[i]``, ``dhat[i]``,
    ``u[i]``, ``yr[i]``, ``y[i]``; states ``x[i]``, ``zp[i]``. ``dt`` defaults to the
    plant's sample time (True, "unspecified", when it has none).

    Examples
    --------
    >>> import numpy as np
    >>> import minimax_track as mt
    >>> dt = 0.1; A = np.array([[1, dt], [0, 1]]); B = np.array([[dt**2 / 2], [dt]])
    >>> plant = mt.Plant(A, B, G=B, Cr=[[1, 0]], C=np.eye(2), H=np.zeros((2, 1)), V=np.eye(2),
    ...                  dt=dt)
    >>> weights = mt.Weights(Ru=[[1]], Rd=np.eye(2), Q2=[[10]], Qw=[[1e-2]], Qv=1e-3 * np.eye(2))
    >>> design = mt.design(plant, weights, gamma_margin=1.05)
    >>> sys = mt.closed_loop_statespace(plant, design)
    >>> sys.ninputs == 2 * plant.r + 2 * plant.nd + plant.nv
    True
    """
    control = require("control", what="closed_loop_statespace")
    pc = core_plant(plant)
    n, nd, m, r, p, nv = (pc.A.shape[0], pc.G.shape[1], pc.B.shape[1], pc.Cr.shape[0],
                          pc.C.shape[0], pc.V.shape[1])
    A, B, C, D = closed_loop_matrices(plant, design, preview)
    Np = (B.shape[1] - (2 * r + 2 * nd + nv)) // r
    if dt is None:
        dt = getattr(plant, "dt", None) or True

    return control.StateSpace(
        A, B, C, D, dt,
        inputs=_names("r_next", r) + _names("r", r) + _names("d", nd) + _names("w", nd)
        + _names("v", nv)
        + [f"r_ahead{j}[{i}]" for j in range(1, Np + 1) for i in range(r)],
        outputs=_names("x", n) + _names("xhat", n) + _names("dhat", nd) + _names("u", m)
        + _names("yr", r) + _names("y", p),
        states=_names("x", n) + _names("zp", n + nd))


def loop_state_names(plant):
    """Names of the closed-loop states ``[x; zp]`` (2n + nd) for messages: ``x:<state>``,
    ``zp:<state>`` (the filter's prior estimate) and ``zp:<disturbance>``."""
    dist = list(getattr(plant, "disturbance_names", None) or [f"d{i}" for i in range(plant.nd)])
    return ([f"x:{s}" for s in plant.state_names] + [f"zp:{s}" for s in plant.state_names]
            + [f"zp:{s}" for s in dist])


def loop_channels(plant, design, inputs=LOOP_INPUTS, outputs=("e",)):
    """The closed loop from chosen input groups to chosen output groups, ``(A, B, C, D)``.

    The loop of :func:`closed_loop_matrices` with the reference written as level and
    increment (``r_{k+1} = r_k + dr_k``), so that each group is a signal a user can bound.

    Parameters
    ----------
    plant, design : Plant, Design
    inputs : sequence of str
        Groups of :data:`LOOP_INPUTS`, stacked in this order (``r``, ``dr``: r columns each;
        ``d``, ``w``: nd; ``v``: nv).
    outputs : sequence of str
        Groups of :data:`LOOP_OUTPUTS`, stacked in this order (``e``: r rows; ``xe``: n;
        ``de``: nd; ``u``: m).

    Returns
    -------
    A : (2n+nd, 2n+nd)
    B : (2n+nd, k) ndarray
    C : (l, 2n+nd) ndarray
    D : (l, k) ndarray

    Examples
    --------
    >>> import numpy as np
    >>> import minimax_track as mt
    >>> dt = 0.1; A = np.array([[1, dt], [0, 1]]); B = np.array([[dt**2 / 2], [dt]])
    >>> plant = mt.Plant(A, B, G=B, Cr=[[1, 0]], C=np.eye(2), H=np.zeros((2, 1)), V=np.eye(2),
    ...                  dt=dt)
    >>> weights = mt.Weights(Ru=[[1]], Rd=np.eye(2), Q2=[[10]], Qw=[[1e-2]], Qv=1e-3 * np.eye(2))
    >>> design = mt.design(plant, weights, gamma_margin=1.05)
    >>> from minimax_track.loop_statespace import loop_channels
    >>> Acl, Bcl, Ccl, Dcl = loop_channels(plant, design, inputs=("d",), outputs=("e",))
    >>> Acl.shape, Bcl.shape, Ccl.shape
    ((5, 5), (5, 1), (1, 5))
    >>> bool(max(abs(np.linalg.eigvals(Acl))) < 1)
    True
    """
    for name, given, known in (("inputs", inputs, LOOP_INPUTS), ("outputs", outputs, LOOP_OUTPUTS)):
        bad = [g for g in given if g not in known]
        if bad or not given or isinstance(given, str):
            raise InputError(f"{name} must be a non-empty sequence of {known}, got {given!r}")
    A, B, C, D = closed_loop_matrices(plant, design)
    pc = core_plant(plant)
    n, nd, m, r, p = (pc.A.shape[0], pc.G.shape[1], pc.B.shape[1], pc.Cr.shape[0], pc.C.shape[0])
    nv = pc.V.shape[1]
    cols = dict(r1=slice(0, r), r0=slice(r, 2 * r), d=slice(2 * r, 2 * r + nd),
                w=slice(2 * r + nd, 2 * r + 2 * nd), v=slice(2 * r + 2 * nd, 2 * r + 2 * nd + nv))
    # r1 = r0 + dr: the level drives both reference columns, the increment only r1.
    in_map = {"r": lambda M: M[:, cols["r1"]] + M[:, cols["r0"]], "dr": lambda M: M[:, cols["r1"]],
              "d": lambda M: M[:, cols["d"]], "w": lambda M: M[:, cols["w"]],
              "v": lambda M: M[:, cols["v"]]}
    rows = np.cumsum([0, n, n, nd, m, r, p])
    x_, xh_, dh_, u_, yr_ = (slice(rows[i], rows[i + 1]) for i in range(5))
    Cg = {"e": C[yr_], "xe": C[xh_] - C[x_], "de": C[dh_], "u": C[u_]}
    Dg = {"e": D[yr_].copy(), "xe": D[xh_] - D[x_], "de": D[dh_].copy(), "u": D[u_]}
    Dg["e"][:, cols["r0"]] -= np.eye(r)  # e = yr - r
    Dg["de"][:, cols["d"]] -= np.eye(nd)  # the filter estimates d + w
    Dg["de"][:, cols["w"]] -= np.eye(nd)
    Bs = np.hstack([in_map[g](B) for g in inputs])
    Cs = np.vstack([Cg[g] for g in outputs])
    Ds = np.vstack([np.hstack([in_map[g](Dg[o]) for g in inputs]) for o in outputs])
    return A, Bs, Cs, Ds
