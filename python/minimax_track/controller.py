"""The runtime controller: augmented filter (current-estimate form) and the final law (17).

Per sample ``k``, with measurement ``y_k`` and references ``r_k``, ``r_{k+1}``::

    z_k    = zp_k + L (y_k - Ca zp_k)          xhat_k = z_k[:n], dhat_k = z_k[n:]
    ut_k   = -Kx xhat_k - KS2 (r_{k+1} - r_k) + Kr r_{k+1} + Kd dhat_k
    zp_k+1 = Aa z_k + Ba ut_k

with ``Aa = [[A, G], [0, I]]``, ``Ba = [B; 0]``, ``Ca = [C, H]`` built from the plant's ``A``
(ERRATA E8), whatever model the filter gain was designed on. The work is done in C++;
a step allocates nothing.

With ``preview=Np`` (Np >= 1; a :class:`~minimax_track.Design` only) the ramp term is
replaced by the previewed feedforward of :mod:`minimax_track.preview`, and a step reads the
window ``r_{k+1} .. r_{k+1+Np}``: whole (:meth:`Controller.step_window`) or, after
:meth:`Controller.prime`, one new reference per step (:meth:`Controller.step_ahead`, the
window held in a ring buffer).

``design.controller()`` gives the controller of a :class:`~minimax_track.Design`;
``Controller(plant, obj)`` that of any object with the gains (a stand-in).
:func:`gains_for` and :func:`shared_gains` build the C++ gains that the simulator takes.
"""

import threading
import weakref

import numpy as np

from . import _core
from ._convert import as_finite_vector, as_matrix, as_series
from .errors import InputError
from .plant import core_plant
from .preview import as_preview, preview_gains

_GAIN_NAMES = ("Kx", "KS2", "Kr", "Kd", "L")


def gains_for(plant, design, preview=0):
    """The C++ controller gains of ``design`` for ``plant``.

    Parameters
    ----------
    plant : Plant
        Plant of equation (1) with sizes n, m, nd, r, p.
    design : object
        Anything with attributes ``Kx`` (m, n), ``KS2`` (m, r), ``Kr`` (m, r), ``Kd`` (m, nd)
        and ``L`` (n+nd, p) (a :class:`Design`, or a stand-in), or a ``_core.ControllerGains``.
    preview : int
        Steps of preview Np >= 0; Np >= 1 needs a :class:`Design` (the gains of
        :func:`minimax_track.preview.preview_gains`), or gains that already preview Np.

    Returns
    -------
    _core.ControllerGains

    Raises
    ------
    InputError
        On a missing attribute, a wrong shape or a non-finite entry, or a bad ``preview``.
    """
    Np = as_preview(preview)
    if isinstance(design, Controller):
        design = design._core.gains
    if isinstance(design, _core.ControllerGains):
        design.validate()
        if Np not in (0, design.preview):
            raise InputError(f"the gains preview Np = {design.preview} steps, preview={Np} was asked")
        return design
    mats = []
    for name in _GAIN_NAMES:
        if not hasattr(design, name):
            raise InputError(f"design has no attribute {name!r} (needs {', '.join(_GAIN_NAMES)})")
        mats.append(as_matrix(getattr(design, name), name))
    if Np == 0:
        return _core.make_controller_gains(core_plant(plant), *mats)
    pg = preview_gains(design, Np)
    m = pg.Ka.shape[0]
    Kp = np.ascontiguousarray(pg.Kp.transpose(1, 0, 2).reshape(m, -1))  # [Kp_1, .., Kp_Np]
    return _core.make_controller_gains(core_plant(plant), *mats, Kp=Kp, Ka=pg.Ka, Kb=pg.Kb)


# design -> (C++ plant, its gain arrays, gains) of its last shared_gains call. Only this
# module reads or writes it; weak keys, so an object's gains go with it.
_GAINS_CACHE = weakref.WeakKeyDictionary()
_GAINS_LOCK = threading.Lock()


def _frozen_arrays(design):
    """The design's gain arrays when every one is a read-only numpy array (as a Design's
    are), else None: only then can gains built once stay true."""
    arrays = tuple(getattr(design, name, None) for name in _GAIN_NAMES)
    if all(isinstance(a, np.ndarray) and not a.flags.writeable for a in arrays):
        return arrays
    return None


def shared_gains(plant, design, preview=0):
    """:func:`gains_for`, built once per (design, plant, preview) for the simulator's
    repeated calls.

    The C++ core only reads the gains, so one object can serve every run of a design whose
    gain arrays cannot change: read-only arrays (a :class:`~minimax_track.Design`'s are),
    the same objects as at the last call (an attribute rebound to another array builds new
    gains). It is never handed to users (who could change it). Other designs, and objects
    that take no weak reference, get fresh gains on every call.

    Parameters
    ----------
    plant : Plant
    design : Design or object
    preview : int
        See :func:`gains_for`.

    Returns
    -------
    _core.ControllerGains
    """
    Np = as_preview(preview)
    arrays = _frozen_arrays(design)
    if arrays is None:
        return gains_for(plant, design, Np)
    plant_core = core_plant(plant)
    try:
        with _GAINS_LOCK:
            cached = _GAINS_CACHE.get(design)
    except TypeError:  # no weak reference to it
        return gains_for(plant, design, Np)
    # One entry per design: its plant, gain arrays and the gains per preview length.
    if not (cached is not None and cached[0] is plant_core
            and all(a is b for a, b in zip(cached[1], arrays))):
        cached = (plant_core, arrays, {})
    gains = cached[2].get(Np)
    if gains is None:
        gains = gains_for(plant, design, Np)
        with _GAINS_LOCK:
            cached[2][Np] = gains
            _GAINS_CACHE[design] = cached
    return gains


class Controller:
    """Runtime controller for one design (state: the prior estimate ``zp`` of ``[x; d]``,
    and with preview the window of future references).

    Parameters
    ----------
    plant : Plant
    design : object
        With ``Kx``, ``KS2``, ``Kr``, ``Kd``, ``L`` (see :func:`gains_for`).
    preview : int
        Steps of preview Np (default 0, the paper's law); Np >= 1 needs a :class:`Design`.

    Attributes
    ----------
    state : (n+nd,) ndarray
        Prior estimate used by the next step (settable).
    estimate : (n+nd,) ndarray
        Updated estimate ``z = [xhat; dhat]`` of the last step (zero before the first).
    xhat : (n,) ndarray
    dhat : (nd,) ndarray
    preview : int
        Np.
    window : (Np+1, r) ndarray
        With preview: the window ``r_{k+1} .. r_{k+1+Np}`` of the last step.

    Examples
    --------
    Step the runtime controller by hand (what :func:`minimax_track.simulate` does in C++):

    >>> import numpy as np
    >>> import minimax_track as mt
    >>> dt = 0.1; A = np.array([[1, dt], [0, 1]]); B = np.array([[dt**2 / 2], [dt]])
    >>> plant = mt.Plant(A, B, G=B, Cr=[[1, 0]], C=np.eye(2), H=np.zeros((2, 1)), V=np.eye(2))
    >>> weights = mt.Weights(Ru=[[1]], Rd=np.eye(2), Q2=[[10]], Qw=[[1e-2]], Qv=1e-3 * np.eye(2))
    >>> design = mt.design(plant, weights, gamma_margin=1.05)
    >>> c = design.controller()
    >>> c
    Controller(n=2, nd=1, m=1, p=2, r=1)
    >>> u = c.step(y=np.zeros(2), r=[0.0], r_next=[0.1])  # measurement y_k, r_k, r_{k+1}
    >>> u.shape
    (1,)
    """

    def __init__(self, plant, design, preview=0):
        gains = gains_for(plant, design, preview)
        self._core = _core.Controller(gains)
        self.n = int(gains.n)
        self.nd = int(gains.nd)
        self.m = int(gains.Ba.shape[1])
        self.p = int(gains.Ca.shape[0])
        self.r = int(gains.Kr.shape[1])
        self.preview = int(gains.preview)

    @property
    def gains(self):
        """The C++ gains (Aa, Ba, Ca, L, Kx, KS2, Kr, Kd; Kp, Ka, Kb with preview)."""
        return self._core.gains

    def reset(self, zp=None):
        """Set the prior estimate to ``zp`` ((n+nd,), default zero); the preview window
        becomes zero (unknown) until :meth:`prime`."""
        if zp is None:
            self._core.reset()
        else:
            self._core.reset(self._vec(zp, "zp", self.n + self.nd))

    @property
    def state(self):
        return np.array(self._core.state)

    @state.setter
    def state(self, zp):
        self.reset(zp)

    @property
    def estimate(self):
        return np.array(self._core.estimate)

    @property
    def xhat(self):
        return self.estimate[: self.n]

    @property
    def dhat(self):
        return self.estimate[self.n:]

    @property
    def window(self):
        return np.array(self._core.window)

    def step(self, y, r, r_next):
        """One sample without preview: measurement ``y`` (p,), references ``r`` = r_k and
        ``r_next`` = r_{k+1} (r,) each. Returns the input ``ut`` (m,) and advances the state."""
        self._need(False, "step(y, r, r_next)")
        return self._core.step(self._vec(y, "y", self.p), self._vec(r, "r", self.r),
                               self._vec(r_next, "r_next", self.r))

    def step_window(self, y, window):
        """One sample with preview: measurement ``y`` (p,) and the window ``r_{k+1} ..
        r_{k+1+Np}`` (Np+1, r). Returns ``ut`` (m,); the window is held for :meth:`step_ahead`."""
        self._need(True, "step_window")
        win = as_series(window, "window", self.preview + 1, self.r)
        return self._core.step_window(self._vec(y, "y", self.p), win)

    def prime(self, refs):
        """With preview: the references ``r_{k+1} .. r_{k+Np}`` (Np, r) known before the next
        :meth:`step_ahead` (at the start, r_1 .. r_Np)."""
        self._need(True, "prime")
        self._core.prime(as_series(refs, "refs", self.preview, self.r))

    def step_ahead(self, y, r_newest):
        """One sample with preview given only the newest reference ``r_{k+1+Np}`` (r,); the
        rest of the window is held from the earlier steps (or :meth:`prime`). Returns ``ut``."""
        self._need(True, "step_ahead")
        return self._core.step_ahead(self._vec(y, "y", self.p),
                                     self._vec(r_newest, "r_newest", self.r))

    def _need(self, preview, what):
        if preview and not self.preview:
            raise InputError(f"{what} needs a controller with preview (Controller(..., preview=Np), "
                             "Np >= 1); without preview use step(y, r, r_next)")
        if not preview and self.preview:
            raise InputError(f"this controller previews Np = {self.preview} steps: use "
                             "step_window(y, window) or prime() and step_ahead(y, r_newest)")

    @staticmethod
    def _vec(value, name, size):
        return as_finite_vector(value, name, size)

    def __repr__(self):
        extra = f", preview={self.preview}" if self.preview else ""
        return f"Controller(n={self.n}, nd={self.nd}, m={self.m}, p={self.p}, r={self.r}{extra})"
