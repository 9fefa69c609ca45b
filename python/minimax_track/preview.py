"""Preview tracking (ERRATA E9, N5): the final law (17) when the reference is known ``Np``
steps ahead.

With ``T = phi' M2``, ``M2 = (I + P M)^-1`` and ``W = Ru^-1 B' M2``, the infinite-horizon
costate ``s_k = sum_j T^j Q Hr dr_k+j`` (E9) centred on ``r_{k+1}`` as in (17) gives::

    ut_k = -Kx xhat_k + Kr r_{k+1} + Kd dhat_k
           + sum_{j=1..Np} Kp_j (r_{k+1+j} - r_{k+1}) + Ka a + Kb b

    Kp_j = W T^j Q Hr,   Ka = W (I - T)^-1 T^(Np+1) Q Hr,   Kb = W (I - T)^-2 T^(Np+1) Q Hr
    a = r_{k+1+Np} - r_{k+1},   b = r_{k+1+Np} - r_{k+Np}

where the tail beyond the window continues the ramp through the last two previewed
references. ``Np = 0`` is the paper's ``-KS2 (r_{k+1} - r_k)`` (``Kb = -KS2``); on a ramp the
law equals the paper's for every ``Np`` (``sum_j j T^j = T (I - T)^-2``). The derivation is
in ``cpp/include/minimax_track/design/preview.hpp``.
"""

import numpy as np

from . import _core
from ._convert import as_int, as_matrix
from .errors import InputError

#: ``||T^j||`` below this relative to the largest power: the preview's reach.
REACH_TOL = float(_core.PREVIEW_REACH_TOL)

#: Longest preview accepted: the gains take m r Np doubles (128 MB for the quadrotor at
#: this length), and no useful preview comes near it (the quadrotor's reach is 1237 steps).
MAX_PREVIEW = 10**6


def as_preview(value, name="preview"):
    """The preview length ``Np``: an integer in [0, MAX_PREVIEW] (floats refused)."""
    return as_int(value, name, 0, MAX_PREVIEW)


class PreviewGains:
    """The gains of the preview law of one design (see the module docstring).

    Attributes
    ----------
    Np : int
        Steps of preview.
    Kp : (Np, m, r) ndarray
        ``Kp[j-1]`` acts on ``r_{k+1+j} - r_{k+1}``, j = 1..Np.
    Ka : (m, r) ndarray
        Tail gain on ``a = r_{k+1+Np} - r_{k+1}`` (zero input at Np = 0).
    Kb : (m, r) ndarray
        Tail gain on ``b = r_{k+1+Np} - r_{k+Np}``; at ``Np = 0`` exactly ``-KS2``.
    reach : int
        Smallest ``j`` with ``||T^j||_F <= REACH_TOL`` times the largest power: preview
        longer than this cannot help (the gains beyond it are that small).
    ramp_residual : float
        Relative residual of the ramp identity ``sum_j j Kp_j + Np Ka + Kb = -KS2``, checked
        (<= 1e-8) before the gains were returned.
    """

    def __init__(self, core, m, r):
        self.Np = int(core.Np)
        kp = np.array(core.Kp).reshape(m, self.Np, r)
        self.Kp = np.ascontiguousarray(kp.transpose(1, 0, 2))
        self.Ka = np.array(core.Ka)
        self.Kb = np.array(core.Kb)
        self.reach = int(core.reach)
        self.ramp_residual = float(core.ramp_residual)
        for arr in (self.Kp, self.Ka, self.Kb):
            arr.setflags(write=False)

    def __repr__(self):
        return f"PreviewGains(Np={self.Np}, reach={self.reach})"


def _core_design(design):
    core = getattr(design, "_core", None)
    if not isinstance(core, _core.Design):
        raise InputError("preview needs a Design from minimax_track.design (its T, M2, Q, Hr), "
                         f"got {type(design).__name__}")
    return core


def preview_gains(design, Np):
    """The preview gains of ``design`` for ``Np`` steps of preview.

    Parameters
    ----------
    design : Design
        From :func:`minimax_track.design`.
    Np : int
        Steps of preview, >= 0.

    Returns
    -------
    PreviewGains
        ``Kp`` (Np, m, r), ``Ka``, ``Kb`` (m, r), ``reach``, ``ramp_residual``.

    Raises
    ------
    InputError
        On a negative or non-integer ``Np``, or an object that is not a Design.
    NumericalError
        When the computed gains fail the ramp identity.

    Examples
    --------
    >>> import numpy as np
    >>> import minimax_track as mt
    >>> dt = 0.1; A = np.array([[1, dt], [0, 1]]); B = np.array([[dt**2 / 2], [dt]])
    >>> plant = mt.Plant(A, B, G=B, Cr=[[1, 0]], C=np.eye(2), H=np.zeros((2, 1)), V=np.eye(2))
    >>> weights = mt.Weights(Ru=[[1]], Rd=np.eye(2), Q2=[[10]], Qw=[[1e-2]], Qv=1e-3 * np.eye(2))
    >>> design = mt.design(plant, weights, gamma_margin=1.05)
    >>> gains = mt.preview_gains(design, 20)
    >>> gains
    PreviewGains(Np=20, reach=161)
    >>> c = design.controller(preview=20)  # the runtime controller reads r ahead
    """
    Np = as_preview(Np, "Np")
    core = _core_design(design)
    B = as_matrix(design.plant.B, "B")
    Ru = as_matrix(design.weights.Ru, "Ru")
    res = _core.preview_gains(core, B, Ru, Np)
    return PreviewGains(res, B.shape[1], np.asarray(core.Hr).shape[1])


def preview_reach(design):
    """The reach of preview of ``design`` (see :attr:`PreviewGains.reach`), an int.

    Examples
    --------
    >>> import numpy as np
    >>> import minimax_track as mt
    >>> dt = 0.1; A = np.array([[1, dt], [0, 1]]); B = np.array([[dt**2 / 2], [dt]])
    >>> plant = mt.Plant(A, B, G=B, Cr=[[1, 0]], C=np.eye(2), H=np.zeros((2, 1)), V=np.eye(2))
    >>> weights = mt.Weights(Ru=[[1]], Rd=np.eye(2), Q2=[[10]], Qw=[[1e-2]], Qv=1e-3 * np.eye(2))
    >>> design = mt.design(plant, weights, gamma_margin=1.05)
    >>> mt.preview_reach(design)  # previewing further than this changes nothing
    161
    """
    return int(_core.preview_reach(np.asarray(_core_design(design).T)))


def extend_reference(r, Np, extend):
    """``r`` (N+1, r) with ``Np`` rows appended for the preview window.

    Parameters
    ----------
    r : (N+1, r) ndarray
    Np : int
    extend : {"hold", "ramp"}
        ``"hold"``: repeat ``r_N``; ``"ramp"``: continue ``r_N + j (r_N - r_{N-1})`` (needs
        N >= 1).

    Returns
    -------
    (N+1+Np, r) ndarray
    """
    if extend not in ("hold", "ramp"):
        raise InputError(f"extend must be None, 'hold' or 'ramp', got {extend!r}")
    if Np == 0:
        return r
    last = r[-1]
    if extend == "hold":
        tail = np.broadcast_to(last, (Np, r.shape[1]))
    else:
        if r.shape[0] < 2:
            raise InputError(f"extend='ramp' needs at least 2 rows of r, got {r.shape[0]}")
        tail = last + np.arange(1, Np + 1)[:, None] * (last - r[-2])
    return np.ascontiguousarray(np.vstack([r, tail]))


__all__ = ["PreviewGains", "preview_gains", "preview_reach", "extend_reference", "REACH_TOL",
           "MAX_PREVIEW", "as_preview"]
