"""The six-step minimax tracking design: ``design(plant, weights, ...) -> Design``."""

import functools
import warnings

import numpy as np

from . import _core
from ._convert import as_matrix
from . import bounds, preview, worst_case
from .controller import Controller
from .errors import InputError

_MATRICES = ("K1", "phi", "L", "Lp", "Bplus", "M3", "F", "Fplus", "Bd", "Q", "Hr", "M", "P",
             "M2", "T", "S1", "S2", "Kx2", "KS1", "KS2", "Kx", "Kr", "Kd")


class Weights:
    """Design weights of the paper.

    Parameters
    ----------
    Ru : (m, m) array_like, symmetric positive definite
        Input weight of the minimax tracker.
    Rd : (2 nd, 2 nd) array_like, symmetric positive definite
        Weight of the centred disturbance ``[dd; ddhat]`` (the paper's 6 x 6 ``Rd``).
    Q2 : (r, r) array_like, symmetric positive semidefinite
        Tracking-error weight, ``Q = Cr' Q2 Cr``.
    Qw : (nd, nd) array_like, symmetric positive semidefinite
        Covariance of ``w``, which drives the disturbance random walk of the filter.
    Qv : (nv, nv) array_like, symmetric positive semidefinite
        Covariance of ``v``; ``V Qv V'`` must be positive definite.
    Qx : (n, n) array_like, optional
        Extra state process noise for the filter (not in the paper; default zero).

    Examples
    --------
    >>> import numpy as np
    >>> import minimax_track as mt
    >>> w = mt.Weights(Ru=[[1]], Rd=np.eye(2), Q2=[[10]], Qw=[[1e-2]], Qv=1e-3 * np.eye(2))
    >>> w.Rd.shape
    (2, 2)
    """

    def __init__(self, Ru, Rd, Q2, Qw, Qv, Qx=None):
        self.Ru, self.Rd, self.Q2 = (as_matrix(Ru, "Ru"), as_matrix(Rd, "Rd"), as_matrix(Q2, "Q2"))
        self.Qw, self.Qv = as_matrix(Qw, "Qw"), as_matrix(Qv, "Qv")
        self.Qx = None if Qx is None else as_matrix(Qx, "Qx")

    def _to_core(self):
        w = _core.Weights()
        for name in ("Ru", "Rd", "Q2", "Qw", "Qv"):
            setattr(w, name, getattr(self, name))
        if self.Qx is not None:
            w.Qx = self.Qx
        return w

    def scaled(self, **factors):
        """A copy with some weights multiplied by scalars, e.g. ``w.scaled(Rd=10)``."""
        out = Weights(self.Ru, self.Rd, self.Q2, self.Qw, self.Qv, self.Qx)
        for name, factor in factors.items():
            if getattr(out, name, None) is None:
                raise InputError(f"unknown or unset weight {name!r}")
            setattr(out, name, getattr(out, name) * float(factor))
        return out

    def __repr__(self):
        return "Weights(" + ", ".join(
            f"{k}={getattr(self, k).shape}" for k in ("Ru", "Rd", "Q2", "Qw", "Qv")) + ")"


class Design:
    """Result of :func:`design`: the gains of the final law (17) and every check.

    Attributes
    ----------
    gamma : float
        Attenuation level used: the smallest feasible one found by the search, times
        ``gamma_margin``, or the given one.
    smallest_gamma : float or None
        Smallest feasible gamma the search found (None when gamma was given).
    K1 : (m, n) ndarray
        Step-1 stabilising gain; ``phi = A - B K1`` (n, n).
    L : (n + nd, p) ndarray
        Filter gain on ``z = [x; d]``, current-estimate form ``z = zp + L (y - [C H] zp)``.
    Lp : (n + nd, p) ndarray
        The same filter's predictor gain ``[[A, G], [0, I]] L``.
    Bplus, M3 : (m, n), (n, n) ndarray
        Step 3: ``B+`` and ``I - B B+``.
    F, Fplus : (r, m), (m, r) ndarray
        Step 4: ``F = Cr (I - phi)^-1 B`` and its pseudo-inverse.
    Bd, Q, Hr, M, P, M2, T, S1, S2 : ndarray
        Step 5 (ERRATA's one-page method); ``P`` (n, n) is the MDARE solution.
    Kx2 : (m, n), KS1, KS2 : (m, r) ndarray
        Step 5 gains of (16).
    Kx : (m, n), Kr : (m, r), Kd : (m, nd) ndarray
        The final law (17):
        ``ut_k = -Kx xhat_k - KS2 (r_{k+1} - r_k) + Kr r_{k+1} + Kd dhat_k``.
    gamma_log : list of dict
        Every gamma tried: ``gamma``, ``feasible``, ``failed`` (the condition that failed:
        ``"mdare"``, ``"P_psd"``, ``"hessian"`` or ``"phi2_stable"``), ``value``, ``detail``.
    report : dict
        Every check, name -> dict(``value``, ``limit``, ``ok``, ``description``).
    marginal_modes : list of dict
        Filter modes on the unit circle (ERRATA E11): ``eigenvalue``, ``kind``, ``states``.
    """

    def __init__(self, core, plant, weights):
        self._core = core
        self.plant = plant
        self.weights = weights
        self.gamma = float(core.gamma)
        self.smallest_gamma = float(core.smallest_gamma) if core.smallest_gamma > 0 else None
        self.filter_limiting = bool(core.filter_limiting)

    # The matrices, the log and the report are read from the core on first use (all of them
    # cost ~70 us, 3 % of the quadrotor's design; a parameter study reads a few).
    def __getattr__(self, name):
        if name in _MATRICES:
            arr = np.array(getattr(self._core, name))
            arr.setflags(write=False)
            self.__dict__[name] = arr
            return arr
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(_MATRICES))

    @functools.cached_property
    def gamma_log(self):
        """Every gamma tried (list of dict, see the class)."""
        return [dict(gamma=t.gamma, feasible=t.feasible, failed=t.failed, value=t.value,
                     detail=t.detail) for t in self._core.gamma_log]

    @functools.cached_property
    def report(self):
        """Every check: name -> dict(value, limit, ok, description)."""
        return {c.name: dict(value=c.value, limit=c.limit, ok=c.ok, description=c.description)
                for c in self._core.report}

    @functools.cached_property
    def marginal_modes(self):
        """Filter modes on the unit circle (list of dict, see the class)."""
        names = list(self._core.augmented_names)
        return [dict(eigenvalue=md.eigenvalue, kind=md.kind,
                     states=[names[i] for i in np.flatnonzero(np.asarray(md.direction) > 0.1)])
                for md in self._core.marginal_modes]

    @property
    def estimator_radius(self):
        """Spectral radius of the real estimation-error dynamics (ERRATA E8)."""
        return self.report["estimator_radius"]["value"]

    def controller(self, preview=0):
        """The runtime controller (C++) of this design, holding the estimator state: the
        one way to get a controller for a Design (``Controller(plant, stand_in)`` takes any
        object with the gains). With ``preview=Np`` its step takes the window
        ``r_{k+1..k+1+Np}`` (ERRATA E9; :func:`minimax_track.preview.preview_gains`)."""
        return Controller(self.plant, self, preview=preview)

    def controller_statespace(self, preview=0, estimates=False, dt=None):
        """The controller itself (the filter and law (17)) as a discrete
        ``control.StateSpace``: inputs ``y`` (p), ``r_next`` (r), ``r`` (r) (and, with
        ``preview=Np``, the window ``r_ahead1 .. r_aheadNp``), output ``u`` (m; with
        ``estimates=True`` also ``xhat``, ``dhat``), for python-control's ``feedback``,
        ``interconnect`` and responses. Needs python-control. See
        :func:`minimax_track.loop_statespace.controller_statespace`."""
        from .loop_statespace import controller_statespace
        return controller_statespace(self, preview=preview, estimates=estimates, dt=dt)

    def preview_gains(self, Np):
        """The preview law's gains for a window of ``Np`` future references: ``Kp`` (Np, m, r),
        the ramp tail's ``Ka``, ``Kb`` and the reach. See
        :func:`minimax_track.preview.preview_gains`."""
        return preview.preview_gains(self, Np)

    @property
    def preview_reach(self):
        """The preview length beyond which more preview cannot help: the j at which
        ``||T^j||`` falls below 1e-6 of its largest power (``T = phi' M2``, ERRATA E9)."""
        return preview.preview_reach(self)

    def finite_horizon(self, r, r_inf=None):
        """Finite-horizon minimax tracker for a reference known over N steps (ERRATA E4).

        Parameters
        ----------
        r : (N + 1, r) array_like
            Reference ``r_0 .. r_N``.
        r_inf : (r,) array_like, optional
            Steady-state reference the problem is centred on (default ``r[-1]``).

        Returns
        -------
        FiniteHorizon
            ``P`` list of N + 1 (n, n) arrays, ``s`` (N + 1, n), ``Kx2`` list of N (m, n)
            gains and ``feedforward`` (N, m): ``du_k = -Kx2[k] dx_k + feedforward[k]``.
        """
        r = np.atleast_2d(np.asarray(r, dtype=float))
        if r.shape[1] != self.plant.r and r.shape[0] == self.plant.r:
            r = r.T
        r_inf = r[-1] if r_inf is None else np.asarray(r_inf, dtype=float).reshape(-1)
        return _core.finite_horizon(self._core, self.plant.B, self.weights.Ru,
                                    np.ascontiguousarray(r - r_inf))

    def loop_norms(self, inputs=("d", "w", "v"), *, per_output=False, rtol=1e-8):
        """H-infinity norms of the real closed loop (plant, filter, law (17)) from each input
        group to the tracking error, naming the channels that see the estimator's unit modes
        (ERRATA E11). Not bounded by gamma. See :func:`minimax_track.worst_case.loop_norms`."""
        return worst_case.loop_norms(self, inputs, per_output=per_output, rtol=rtol)

    def worst_case_disturbance(self, n_steps, *, loop="state_feedback", kind="sinusoid",
                               amplitude=1.0, tol=None, max_iter=None, rtol=1e-8):
        """The worst sinusoidal or finite-length disturbance of ``n_steps`` samples for the
        game channel (``loop="state_feedback"``, gain <= gamma) or the real loop's ``d -> e``
        (``loop="closed_loop"``, a ``d`` that :func:`minimax_track.simulate` takes). See
        :func:`minimax_track.worst_case.worst_case_disturbance`."""
        return worst_case.worst_case_disturbance(self, n_steps, loop=loop, kind=kind,
                                                 amplitude=amplitude, tol=tol,
                                                 max_iter=max_iter, rtol=rtol)

    def peak_gains(self, inputs=("r", "dr", "d", "w", "v"), outputs=("e",), *, tol=1e-9):
        """Exact peak-to-peak (l_inf -> l_inf) gains of the real loop per channel: the l1 norms
        of its impulse responses. See :func:`minimax_track.bounds.loop_peak_gains`."""
        return bounds.loop_peak_gains(self, inputs, outputs, tol=tol)

    def error_bound(self, *, r_max=0.0, dr_max=0.0, d_max=0.0, w_max=0.0, v_max=0.0, tol=1e-9):
        """Guaranteed maximum ``|e_i|`` (r,) for inputs bounded per component (attained by the
        sign of the impulse response). See :func:`minimax_track.bounds.error_bound`."""
        return bounds.error_bound(self, r_max=r_max, dr_max=dr_max, d_max=d_max, w_max=w_max,
                                  v_max=v_max, tol=tol)

    def ramp_error(self, dr, d=None):
        """Theorem 2 exactly: the steady tracking error (r,) for the ramp ``r_k = r_0 + k dr``
        (and a constant disturbance d). See :func:`minimax_track.bounds.ramp_error`."""
        return bounds.ramp_error(self, dr, d)

    def paper_bounds(self, **kwargs):
        """The paper's bounds (21) and (23), with K and R_sigma computed, beside the exact ones.
        See :func:`minimax_track.bounds.paper_bounds`."""
        return bounds.paper_bounds(self, **kwargs)

    def summary(self):
        """A few lines: gamma, the spectral radii and any failed check."""
        rows = [f"gamma = {self.gamma:.6g} ({len(self.gamma_log)} trials)"]
        if self.smallest_gamma is not None and self.smallest_gamma != self.gamma:
            ratio = self.gamma / self.smallest_gamma
            rows[0] += f", {ratio:.4g} x the smallest {self.smallest_gamma:.6g}"
        for key in ("phi_radius", "phi2_radius", "game_radius", "feedforward_amplification",
                    "estimator_radius", "mdare_residual", "filter_marginal_modes"):
            if key in self.report:
                c = self.report[key]
                rows.append(f"{key:<26} {c['value']:.6g}  {'ok' if c['ok'] else 'NOT OK'}")
        return "\n".join(rows)

    def __repr__(self):
        return f"<Design gamma={self.gamma:.6g} n={self.plant.n} m={self.plant.m}>"


_FEEDBACK = {"lqr": _core.FeedbackMethod.lqr, "poles": _core.FeedbackMethod.poles,
             "given": _core.FeedbackMethod.given}


def design_options(*, Q1=None, R1=None, poles=None, K1=None, estimator="plant",
                   marginal="raise", gamma=None, gamma_tol=1e-6, gamma_max=1e8,
                   gamma_margin=1.0):
    """The C++ options struct for :func:`design` (arguments as there)."""
    opt = _core.DesignOptions()
    chosen = [k for k, v in (("poles", poles), ("K1", K1)) if v is not None]
    if len(chosen) > 1:
        raise InputError("give at most one of poles= and K1=")
    if poles is not None:
        if Q1 is not None or R1 is not None:
            raise InputError("Q1/R1 are LQR weights; they cannot be combined with poles=")
        opt.feedback = _FEEDBACK["poles"]
        opt.poles = np.asarray(poles, dtype=complex).reshape(-1)
    elif K1 is not None:
        opt.feedback = _FEEDBACK["given"]
        opt.K1 = as_matrix(K1, "K1")
    else:
        if Q1 is not None:
            opt.Q1 = as_matrix(Q1, "Q1")
        if R1 is not None:
            opt.R1 = as_matrix(R1, "R1")
    if estimator not in ("plant", "stabilized"):
        raise InputError(f"estimator must be 'plant' or 'stabilized', got {estimator!r}")
    opt.estimator = getattr(_core.EstimatorModel, estimator)
    if marginal not in ("raise", "allow"):
        raise InputError(f"marginal must be 'raise' or 'allow', got {marginal!r}")
    opt.marginal = _core.MarginalPolicy.raise_ if marginal == "raise" else _core.MarginalPolicy.allow
    if gamma is not None:
        g = float(gamma)
        if not (np.isfinite(g) and g > 0):
            raise InputError(f"gamma must be positive and finite, got {gamma!r}")
        opt.gamma = g
    opt.gamma_tol = float(gamma_tol)
    opt.gamma_max = float(gamma_max)
    opt.gamma_margin = float(gamma_margin)
    return opt


def design(plant, weights, *, Q1=None, R1=None, poles=None, K1=None, estimator="plant",
           marginal="raise", gamma=None, gamma_tol=1e-6, gamma_max=1e8, gamma_margin=1.0):
    """Design the minimax tracking controller of the paper (six steps, ERRATA's method).

    Parameters
    ----------
    plant : Plant
        The plant of equation (1).
    weights : Weights
        ``Ru, Rd, Q2, Qw, Qv`` (and optionally ``Qx``).
    Q1, R1 : array_like, optional
        Step 1 by LQR on (A, B) with these weights (default identities).
    poles : (n,) array_like, optional
        Step 1 by pole placement instead.
    K1 : (m, n) array_like, optional
        Step 1 given.
    estimator : {"plant", "stabilized"}
        Model the filter gain is designed on: ``[[A, G], [0, I]]`` (default, ERRATA E8) or
        the paper's literal ``[[phi, G], [0, I]]``. The real error dynamics is reported
        either way (``report["estimator_radius"]``).
    marginal : {"raise", "allow"}
        What to do when the augmented filter has undetectable or unexcited modes on the
        unit circle (ERRATA E11): raise an error naming them, or compute the limiting gain.
    gamma : float, optional
        Use this gamma (must be feasible) instead of searching.
    gamma_tol : float
        Relative tolerance of the gamma search (default 1e-6): the returned gamma is verified
        feasible and an infeasible trial lies within ``gamma_tol * gamma`` below it.
    gamma_max : float
        Largest gamma tried before declaring the problem infeasible.
    gamma_margin : float
        Design at this multiple (>= 1) of the smallest feasible gamma found (default 1,
        the paper's choice). Just above the smallest gamma the game loop may have an
        eigenvalue near 1 and the ramp feedforward ``KS2 ~ T (I - T)^-2`` explodes, like
        ``1 / (gamma - gamma_min)``: ``report["feedforward_amplification"]`` compares it
        with the LQ tracker's (gamma = inf) and a warning names this option above 100; a
        margin such as 1.05 then gives a usable controller.

    Returns
    -------
    Design

    Raises
    ------
    InputError
        Bad shapes, non-finite or non-definite weights, a violated assumption (rank, stabilisability,
        filter modes with ``marginal="raise"``).
    NumericalError
        A solver failed or a result failed verification.
    InfeasibleError
        No feasible gamma (or the given gamma is infeasible); the message names the condition.

    Examples
    --------
    >>> import numpy as np
    >>> import minimax_track as mt
    >>> dt = 0.1; A = np.array([[1, dt], [0, 1]]); B = np.array([[dt**2 / 2], [dt]])
    >>> plant = mt.Plant(A, B, G=B, Cr=[[1, 0]], C=np.eye(2), H=np.zeros((2, 1)), V=np.eye(2),
    ...                  dt=dt)
    >>> weights = mt.Weights(Ru=[[1]], Rd=np.eye(2), Q2=[[10]], Qw=[[1e-2]], Qv=1e-3 * np.eye(2))
    >>> design = mt.design(plant, weights, gamma_margin=1.05)
    >>> round(design.gamma, 4), bool(design.report["l2_gain"]["ok"])
    (1.4262, True)
    >>> design.Kx.shape, design.Kr.shape, design.Kd.shape, design.KS2.shape
    ((1, 2), (1, 1), (1, 1), (1, 1))
    """
    if not hasattr(plant, "_core"):
        raise InputError(f"plant must be a minimax_track.Plant, got {type(plant).__name__}")
    if not isinstance(weights, Weights):
        raise InputError(f"weights must be a minimax_track.Weights, got {type(weights).__name__}")
    opt = design_options(Q1=Q1, R1=R1, poles=poles, K1=K1, estimator=estimator,
                         marginal=marginal, gamma=gamma, gamma_tol=gamma_tol, gamma_max=gamma_max,
                         gamma_margin=gamma_margin)
    core = _core.design(plant._core, weights._to_core(), opt)
    result = Design(core, plant, weights)
    # Which failed checks warn, and what the warning says, is decided in C++ (report.hpp).
    for check in core.report:
        if not check.ok and check.severity == _core.Severity.warning:
            warnings.warn(check.advice, RuntimeWarning, stacklevel=2)
    return result
