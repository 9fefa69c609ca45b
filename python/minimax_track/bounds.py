"""l-infinity bounds of the closed loop: the paper's Theorems 1 and 2 as numbers.

The closed loop (plant (1), augmented Kalman filter, law (17):
:func:`~minimax_track.loop_statespace.loop_channels`) is linear. For inputs bounded
componentwise, ``|u_j(k)| <= b_j`` for all k, every output obeys
``|y_i(k)| <= sum_j g_ij b_j`` with ``g_ij = |D_ij| + sum_k |C_i A^k B_j|`` the l1 norm of
the channel's impulse response ``h_ij``, and ``u_j(k) = b_j sign(h_ij(N - k))`` attains it
at step N as N grows: the exact worst case (:func:`peak_gain`, :func:`loop_peak_gains`,
:func:`error_bound`).

The paper proves finiteness with norm inequalities instead: the state bound (21) and the
ramp tracking-error bound (23), built from ``||phi2^k|| <= K R_sigma^k``
(:func:`decay_bound`); :func:`paper_bounds` evaluates both beside the exact bounds.
Theorem 2's steady error for a ramp reference has a closed form (:func:`ramp_error`).

A channel that sees a mode on or outside the unit circle has an infinite gain. The
quadrotor's loop has estimator modes at exactly 1 that its noise model does not excite
(ERRATA E11); channels that do not see them are summed on the loop's stable part (the
C++ ``split_at_circle``) and stay finite, the others are reported (``unbounded``), not
refused.
"""

import dataclasses
import warnings

import numpy as np

from . import _core
from ._convert import as_finite_vector, as_float, as_matrix, as_vector, core_options
from .errors import InputError, NumericalError, UnboundedWarning
from .loop_statespace import LOOP_INPUTS, loop_channels, loop_state_names
from .norms import _discrete_statespace
from .plant import core_plant


def decay_bound(A, R_sigma=None):
    """A verified ``||A^k||_2 <= K R_sigma^k`` for every ``k >= 0`` (the paper's K, R_sigma).

    Parameters
    ----------
    A : (n, n) array_like
        Stable (spectral radius below 1).
    R_sigma : float, optional
        In ``(rho(A), 1)``. Default: the point of the grid ``rho + (1 - rho) t``,
        ``t = 0.05 .. 0.95``, that minimises ``K / (1 - R_sigma)``, the factor of every term
        of the paper's state bound (21).

    Returns
    -------
    DecayBound
        ``K``, ``R``, ``radius`` (rho(A)) and ``W`` (n, n): ``(A/R)' W (A/R) - W = -I``,
        verified, and ``K = sqrt(lambda_max(W) / lambda_min(W))``.

    Raises
    ------
    InputError
        A not square or not finite, unstable, or R_sigma outside ``(rho(A), 1)``.

    Examples
    --------
    A Jordan block at 0.5: ``||A^k|| <= K R^k`` with ``R`` between 0.5 and 1.

    >>> import numpy as np
    >>> import minimax_track as mt
    >>> b = mt.decay_bound(np.array([[0.5, 1.0], [0.0, 0.5]]))
    >>> float(b.radius), float(b.R), round(float(b.K), 3)
    (0.5, 0.75, 3.699)
    >>> k = 10; A = np.array([[0.5, 1.0], [0.0, 0.5]])
    >>> bool(np.linalg.norm(np.linalg.matrix_power(A, k), 2) <= b.K * b.R**k)
    True
    """
    A = as_matrix(A, "A")
    return _core.decay_bound(A, None if R_sigma is None else as_float(R_sigma, "R_sigma"))


def peak_gain(sys, *, tol=1e-9, max_steps=None):
    """The l1 norms of the impulse responses of every scalar channel of ``sys``.

    Parameters
    ----------
    sys : control.StateSpace, control.TransferFunction or tuple (A, B, C, D)
        Discrete time; ``A`` (n, n), ``B`` (n, m), ``C`` (p, n), ``D`` (p, m).
    tol : float
        Relative accuracy of each entry, in [1e-14, 1e-2]: ``upper - lower <= tol lower``.
    max_steps : int, optional
        Cap on the number of impulse-response terms (default 1e6).

    Returns
    -------
    PeakGain
        ``lower``, ``upper`` (p, m): ``lower <= g_ij <= upper``, ``g_ij = |D_ij| +
        sum_k |C_i A^k B_j|``, the peak-to-peak gain of input j to output i (Inf where the
        channel sees a mode on or outside the unit circle, listed in ``unbounded``:
        ``output``, ``input``, ``modes``); ``row_lower``, ``row_upper`` (p,): their row sums,
        the gain of output i when every input component is bounded by 1; ``steps``: the
        terms summed; ``radius``: the largest spectral radius summed.

    Raises
    ------
    InputError
        Bad shapes, NaN/Inf, a continuous-time system, bad options.
    NumericalError
        The sums did not converge within ``max_steps`` (too close to the unit circle).

    Examples
    --------
    ``x+ = 0.5 x + u``, ``y = x``: the l1 norm of the impulse response is
    ``sum_k 0.5^k = 2``.

    >>> import numpy as np
    >>> import minimax_track as mt
    >>> sys = (np.array([[0.5]]), np.array([[1.0]]), np.array([[1.0]]), np.array([[0.0]]))
    >>> g = mt.peak_gain(sys)
    >>> bool(g.lower[0, 0] <= 2.0 <= g.upper[0, 0]), round(float(g.upper[0, 0]), 6)
    (True, 2.0)
    """
    A, B, C, D, _, names = _discrete_statespace(sys, None)
    return _peak_gain(A, B, C, D, tol, max_steps, names)


def _peak_gain(A, B, C, D, tol, max_steps, names):
    opt = core_options(_core.PeakGainOptions(), rtol=tol, max_steps=max_steps)
    opt.state_names = [str(s) for s in names]
    return _core.peak_gain(A, B, C, D, opt)


def _sizes(plant):
    """Sizes of the loop's input groups and output groups."""
    pc = core_plant(plant)
    n, m, nd, r, nv = (pc.A.shape[0], pc.B.shape[1], pc.G.shape[1], pc.Cr.shape[0],
                       pc.V.shape[1])
    return dict(r=r, dr=r, d=nd, w=nd, v=nv), dict(e=r, xe=n, de=nd, u=m, x=n, dhat=nd)


@dataclasses.dataclass(frozen=True)
class LoopPeakGains:
    """Peak-to-peak gains of the closed loop, per input group (:func:`loop_peak_gains`).

    Attributes
    ----------
    inputs, outputs : tuple of str
        The groups, in the order of the columns and rows.
    lower, upper : dict of str -> (l, k) ndarray
        Per input group: the l1 gains from its k components to the l output rows (the
        output groups stacked), ``lower <= g <= upper``; Inf where unbounded.
    unbounded : dict of str -> list of str
        Per input group: ``"e[2] <- w[0]: lambda = 1 along ..."`` for each infinite entry
        (empty: every entry of the group is finite).
    steps : int
        Impulse-response terms summed.
    channels : dict of str -> list of (int, int)
        The (row, column) of each entry of ``unbounded`` (the same order).
    """

    inputs: tuple
    outputs: tuple
    lower: dict
    upper: dict
    unbounded: dict
    steps: int
    channels: dict = dataclasses.field(repr=False, default_factory=dict)

    def bound(self, bounds):
        """``(l,)`` ``sum_g upper[g] @ bounds[g]`` for the groups in ``bounds`` (dict of (k,)
        arrays >= 0). An infinite gain times a zero bound counts as zero; an infinite
        result warns (UnboundedWarning) naming the channels and modes."""
        if not isinstance(bounds, dict):
            raise InputError(f"bounds must be a dict of input group -> bound, got "
                             f"{type(bounds).__name__}")
        total = np.zeros(next(iter(self.upper.values())).shape[0])
        for g, value in bounds.items():
            if g not in self.upper:
                raise InputError(f"bounds names input group {g!r}; these gains have "
                                 f"{sorted(self.upper)}")
            b = _checked_bound(value, f"bounds[{g!r}]", self.upper[g].shape[1])
            total += np.where(b > 0, self.upper[g], 0.0) @ b  # Inf x 0 -> 0
            hit = [text for text, (_, j) in zip(self.unbounded[g], self.channels[g]) if b[j] > 0]
            if hit:
                warnings.warn(f"the bound is infinite through input group {g!r}: "
                              + "; ".join(hit), UnboundedWarning, stacklevel=3)
        return total


def _gains_by_group(res, groups, sizes, out_names):
    """Split a PeakGain over the column groups into a LoopPeakGains' dicts."""
    lower, upper, unbounded, channels, start = {}, {}, {}, {}, 0
    for g in groups:
        k = sizes[g]
        lower[g] = np.array(res.lower[:, start:start + k])
        upper[g] = np.array(res.upper[:, start:start + k])
        mine = [u for u in res.unbounded if start <= u.input < start + k]
        channels[g] = [(u.output, u.input - start) for u in mine]
        unbounded[g] = [f"{out_names[u.output]} <- {g}[{u.input - start}]: {u.modes}" for u in mine]
        start += k
    return lower, upper, unbounded, channels


def loop_peak_gains(design, inputs=LOOP_INPUTS, outputs=("e",), *, tol=1e-9):
    """The exact l-infinity-induced gains of the closed loop, per bounded input group.

    Parameters
    ----------
    design : Design
        Its ``plant`` and gains define the loop of
        :func:`~minimax_track.loop_statespace.loop_channels`.
    inputs : sequence of str
        Groups of ``("r", "dr", "d", "w", "v")``: the reference level, its increment
        ``r_{k+1} - r_k``, the disturbance, its random walk, the sensor noise, each treated
        as an independent bounded signal.
    outputs : sequence of str
        Groups of ``("e", "xe", "de", "u")`` (default the tracking error ``e``, r rows).
    tol : float
        Relative accuracy of each gain (:func:`peak_gain`).

    Returns
    -------
    LoopPeakGains
        ``upper[g]`` (l, k): ``|e_i| <= sum_j upper[g][i, j] max_k |g_j(k)|`` summed over
        the groups; ``unbounded[g]`` names the channels with an infinite gain and the modes.

    Examples
    --------
    The exact peak gain from the disturbance to the tracking error of a design:

    >>> import numpy as np
    >>> import minimax_track as mt
    >>> dt = 0.1; A = np.array([[1, dt], [0, 1]]); B = np.array([[dt**2 / 2], [dt]])
    >>> plant = mt.Plant(A, B, G=B, Cr=[[1, 0]], C=np.eye(2), H=np.zeros((2, 1)), V=np.eye(2))
    >>> weights = mt.Weights(Ru=[[1]], Rd=np.eye(2), Q2=[[10]], Qw=[[1e-2]], Qv=1e-3 * np.eye(2))
    >>> design = mt.design(plant, weights, gamma_margin=1.05)
    >>> gains = mt.loop_peak_gains(design, inputs=("d",))
    >>> gains.upper["d"].round(4)
    array([[0.1152]])
    >>> gains.bound({"d": np.array([0.2])}).round(4)  # |d_k| <= 0.2 for all k: max |e|
    array([0.023])
    """
    plant = design.plant
    A, B, C, D = loop_channels(plant, design, inputs, outputs)
    in_sizes, out_sizes = _sizes(plant)
    res = _peak_gain(A, B, C, D, tol, None, loop_state_names(plant))
    out_names = [f"{o}[{i}]" for o in outputs for i in range(out_sizes[o])]
    lower, upper, unbounded, channels = _gains_by_group(res, inputs, in_sizes, out_names)
    return LoopPeakGains(tuple(inputs), tuple(outputs), lower, upper, unbounded,
                         int(res.steps), channels)


def _sized(b, name, size):
    """A scalar (one entry) broadcast to ``size`` entries, or a vector of that size."""
    if b.size == 1:
        return np.full(size, b[0])
    if b.size != size:
        raise InputError(f"{name} must be a scalar or have {size} entries, got {b.size}")
    return b


def _input_bounds(plant, **given):
    """``{group: (k,) ndarray}`` of the nonzero bounds ``<group>_max`` (scalars broadcast),
    checked finite and >= 0."""
    sizes, _ = _sizes(plant)
    out = {}
    for g, value in given.items():
        b = _checked_bound(value, f"{g}_max", sizes[g])
        if np.any(b > 0):
            out[g] = b
    return out


def _checked_bound(value, name, k):
    """A per-component bound: (k,) finite and >= 0 (a scalar applies to every component)."""
    b = _sized(as_vector(value, name), name, k)
    if not np.all(np.isfinite(b) & (b >= 0)):
        raise InputError(f"{name} must be finite and >= 0, got {b}")
    return b


def error_bound(design, *, r_max=0.0, dr_max=0.0, d_max=0.0, w_max=0.0, v_max=0.0, tol=1e-9):
    """Guaranteed ``max_k |e_i(k)|`` over every input bounded componentwise (x0 = 0).

    Parameters
    ----------
    design : Design
    r_max, dr_max, d_max, w_max, v_max : float or array_like
        Bounds of ``|r_k|`` (r,), ``|r_{k+1} - r_k|`` (r,), ``|d_k|`` (nd,), ``|w_k|`` (nd,),
        ``|v_k|`` (nv,), per component (a scalar applies to every one); finite, >= 0.
    tol : float
        Relative accuracy of the gains.

    Returns
    -------
    (r,) ndarray
        The bound of each tracking-error component: tight (the sign-of-impulse-response
        input attains it as time grows). Inf (with an UnboundedWarning naming the modes)
        where a bounded group reaches a unit-circle mode the error sees.

    Examples
    --------
    >>> import numpy as np
    >>> import minimax_track as mt
    >>> dt = 0.1; A = np.array([[1, dt], [0, 1]]); B = np.array([[dt**2 / 2], [dt]])
    >>> plant = mt.Plant(A, B, G=B, Cr=[[1, 0]], C=np.eye(2), H=np.zeros((2, 1)), V=np.eye(2))
    >>> weights = mt.Weights(Ru=[[1]], Rd=np.eye(2), Q2=[[10]], Qw=[[1e-2]], Qv=1e-3 * np.eye(2))
    >>> design = mt.design(plant, weights, gamma_margin=1.05)
    >>> mt.error_bound(design, d_max=0.2).round(4)  # max |e_k| for every |d_k| <= 0.2
    array([0.023])
    """
    b = _input_bounds(design.plant, r=r_max, dr=dr_max, d=d_max, w=w_max, v=v_max)
    if not b:
        return np.zeros(_sizes(design.plant)[1]["e"])
    return loop_peak_gains(design, tuple(b), ("e",), tol=tol).bound(b)


def _solve_checked(M, b, what):
    """``M^-1 b`` with its backward error checked (``Tolerances.backward``, 1e-12)."""
    x = np.linalg.solve(M, b)
    scale = np.linalg.norm(b) + np.linalg.norm(M, 2) * np.linalg.norm(x) + 1e-300
    err = np.linalg.norm(M @ x - b) / scale
    if not err <= _core.Tolerances().backward:
        raise NumericalError(f"{what}: the steady-state solve has backward error {err:.3g}")
    return x


def ramp_error(design, dr, d=None):
    """Theorem 2 exactly: the steady tracking error for a ramp reference ``r_k = r0 + k dr``.

    Parameters
    ----------
    design : Design
    dr : (r,) array_like
        The ramp's increment per sample (``r_{k+1} - r_k``).
    d : (nd,) array_like, optional
        A constant disturbance (default zero); no noise.

    Returns
    -------
    (r,) ndarray
        ``e_inf = lim_k (yr_k - r_k)`` from x0 = 0, a zero estimate and any r0. Inputs
        ``q_k = [r_k; dr; d]`` with ``r_k = k dr`` give the loop's affine steady state
        ``s_k = s_a + k s_b``: ``s_b = (I - A)^-1 B_r dr`` and
        ``s_a = (I - A)^-1 (B_dr dr + B_d d - s_b)``, ``e_k = e_a + k e_b`` with
        ``e_b = C s_b + D_r dr = Cr x_b - dr``, checked zero, and ``e_inf = e_a``. (A
        level r0 adds nothing: the design's zero steady-state error, checked by design().)
        Only the loop's stable part is solved (``split_at_circle``): the quadrotor's loop
        has estimator modes at 1 that these inputs do not reach (ERRATA E11).

    Raises
    ------
    InputError
        Bad shapes or NaN/Inf; the error grows (``|Cr x_b - dr|`` above
        ``Tolerances.steady_state`` times ``max |dr|``: rank F < r); or the loop has a mode
        on or outside the unit circle that the ramp reaches and e sees.
    NumericalError
        A steady-state solve failed its backward-error check.

    Examples
    --------
    >>> import numpy as np
    >>> import minimax_track as mt
    >>> dt = 0.1; A = np.array([[1, dt], [0, 1]]); B = np.array([[dt**2 / 2], [dt]])
    >>> plant = mt.Plant(A, B, G=B, Cr=[[1, 0]], C=np.eye(2), H=np.zeros((2, 1)), V=np.eye(2))
    >>> weights = mt.Weights(Ru=[[1]], Rd=np.eye(2), Q2=[[10]], Qw=[[1e-2]], Qv=1e-3 * np.eye(2))
    >>> design = mt.design(plant, weights, gamma_margin=1.05)
    >>> mt.ramp_error(design, [0.005]).round(4)  # the settled error on a ramp of 0.005/step
    array([0.0984])
    """
    plant = design.plant
    sizes, _ = _sizes(plant)
    r = sizes["r"]
    dr = as_finite_vector(dr, "dr", r)
    d = np.zeros(sizes["d"]) if d is None else as_finite_vector(d, "d", sizes["d"])
    A, B, C, D = loop_channels(plant, design, ("r", "dr", "d"), ("e",))
    q_a = np.concatenate([np.zeros(r), dr, d])  # q_k = q_a + k q_b
    q_b = np.concatenate([dr, np.zeros(r + sizes["d"])])
    tol, rtol = _core.Tolerances(), _core.PeakGainOptions().rank_tol
    split = _core.split_at_circle(A, np.column_stack([B @ q_a, B @ q_b]), C, tol.circle, rtol)
    seen = np.argwhere(np.array(split.seen))
    if seen.size:
        i, j = seen[0]
        modes = _core.describe_seen_modes(split, int(i), int(j), rtol, loop_state_names(plant))
        raise InputError(f"ramp_error: the ramp reaches modes on or outside the unit circle "
                         f"that the error e[{i}] sees ({modes}): there is no steady state")
    Ar, Bp, Cp = np.array(split.Ts), np.array(split.Bs), np.array(split.Cs)
    I = np.eye(Ar.shape[0])
    s_b = _solve_checked(I - Ar, Bp[:, 1], "ramp_error")
    s_a = _solve_checked(I - Ar, Bp[:, 0] - s_b, "ramp_error")
    e_b = Cp @ s_b + D @ q_b
    limit = tol.steady_state * np.abs(dr).max()
    if np.abs(e_b).max() > limit:
        raise InputError(f"ramp_error: the tracking error grows by {e_b} per sample "
                         f"(Cr x_b - dr, limit {limit:.3g}): the loop does not follow this ramp")
    return Cp @ s_a + D @ q_a


def _sequence_loop(plant, design):
    """The loop driven by the reference *sequence* (any bounded r, increments included),
    d, w and v, to ``[x; xe; dhat]``: ``(A, B, C, D, D1)``.

    ``loop_channels`` writes ``B1 r_{k+1} + B0 r_k`` as level and increment
    (``B_r = B1 + B0``, ``B_dr = B1``). A unit r_t reaches the output at step t - 1 by
    ``D1`` and at steps t + k by the impulse response of ``(A, A B1 + B0, C, C B1 + D0)``,
    so the sequence's l1 gain is ``|D1|`` plus that system's. ``x`` is the first n loop
    states (closed_loop_matrices); ``dhat = de + d + w``.
    """
    sizes, out = _sizes(plant)
    r, n, nd = sizes["r"], out["x"], sizes["d"]
    A, B, C, D = loop_channels(plant, design, LOOP_INPUTS, ("xe", "de"))
    C = np.vstack([np.eye(n, A.shape[0]), C])
    D = np.vstack([np.zeros((n, D.shape[1])), D])
    D[2 * n:, 2 * r:2 * r + nd] += np.eye(nd)  # dhat = de + d + w
    D[2 * n:, 2 * r + nd:2 * r + 2 * nd] += np.eye(nd)
    B1, B0 = B[:, r:2 * r], B[:, :r] - B[:, r:2 * r]
    D1, D0 = D[:, r:2 * r], D[:, :r] - D[:, r:2 * r]
    return (A, np.hstack([A @ B1 + B0, B[:, 2 * r:]]), C,
            np.hstack([C @ B1 + D0, D[:, 2 * r:]]), np.abs(D1))


@dataclasses.dataclass(frozen=True)
class PaperBounds:
    """The paper's bounds (21) and (23) beside the exact ones (:func:`paper_bounds`).

    Attributes
    ----------
    K, R_sigma : float
        ``||phi2^k|| <= K R_sigma^k``, ``phi2 = phi - B Kx2 = A - B Kx`` (verified).
    R_m, D, E, D_hat : float
        Euclidean bounds of r, d + w, the state estimation error xe and dhat (E and D_hat
        from the exact l1 gains of the loop to xe and dhat = de + d + w; (23) takes them
        without r, which does not reach them: plant and filter get the same u).
    state_paper : float
        Right-hand side of (21), x0 = 0: bounds ``|x_k|`` (Euclidean).
    state_exact : (n,) ndarray
        The exact sup of each ``|x_i(k)|`` over the same inputs.
    error_paper : float
        Right-hand side of (23), steady part (x0 = 0, the ``n R^n`` term dropped): bounds
        ``|e_k|`` for the ramp ``r0 + k dr`` and the bounded d, w, v.
    error_exact : (r,) ndarray
        The exact steady sup of each ``|e_i|``: ``|ramp_error| + error_bound``.
    state_ratio, error_ratio : float
        Paper over exact (``max_i``): how conservative the paper's bound is (it bounds the
        Euclidean norm, which accounts for at most a factor sqrt(n) resp. sqrt(r)); NaN when
        the exact bound is zero (e.g. only ``r_max`` given: a constant reference leaves no
        error) or infinite.
    """

    K: float
    R_sigma: float
    R_m: float
    D: float
    E: float
    D_hat: float
    state_paper: float
    state_exact: np.ndarray
    error_paper: float
    error_exact: np.ndarray

    @property
    def state_ratio(self):
        return _ratio(self.state_paper, self.state_exact)

    @property
    def error_ratio(self):
        return _ratio(self.error_paper, self.error_exact)

    def __str__(self):
        return (f"K = {self.K:.4g}, R_sigma = {self.R_sigma:.6g}; R_m = {self.R_m:.4g}, "
                f"D = {self.D:.4g}, E = {self.E:.4g}, D_hat = {self.D_hat:.4g}\n"
                f"state (21): paper {self.state_paper:.4g}, "
                f"exact max_i {np.max(self.state_exact):.4g}"
                f"{_ratio_text(self.state_ratio)}\n"
                f"error (23): paper {self.error_paper:.4g}, "
                f"exact max_i {np.max(self.error_exact):.4g}"
                f"{_ratio_text(self.error_ratio)}")


def _ratio_text(ratio):
    return (f" (ratio {ratio:.3g})" if np.isfinite(ratio)
            else " (no ratio: the exact bound is zero or infinite)")


def _ratio(paper, exact):
    top = float(np.max(exact)) if np.size(exact) else 0.0
    return float("nan") if top == 0.0 or not np.isfinite(top) else paper / top


def paper_bounds(design, *, r_max=0.0, r0=0.0, dr=0.0, d_max=0.0, w_max=0.0, v_max=0.0,
                 R_sigma=None, tol=1e-9):
    """The paper's l-infinity bounds (21) and (23) evaluated, beside the exact bounds.

    Parameters
    ----------
    design : Design
    r_max : float or (r,) array_like
        For (21): any reference with ``|r_k,i| <= r_max_i`` (``R_m = |r_max|``).
    r0, dr : float or (r,) array_like
        For (23): the ramp ``r_k = r0 + k dr``.
    d_max, w_max, v_max : float or array_like
        Componentwise bounds of d (nd,), w (nd,), v (nv,), both bounds
        (``D = |d_max + w_max|``).
    R_sigma : float, optional
        The decay rate of ``phi2`` (default: :func:`decay_bound`'s, which minimises
        ``K / (1 - R_sigma)``, hence (21), over its grid).
    tol : float
        Relative accuracy of the exact gains.

    Returns
    -------
    PaperBounds
        Printable; ``state_ratio`` and ``error_ratio`` say how conservative (21) and (23)
        are. Inf where an input group reaches a unit-circle mode (with an UnboundedWarning).

    Examples
    --------
    >>> import numpy as np
    >>> import minimax_track as mt
    >>> dt = 0.1; A = np.array([[1, dt], [0, 1]]); B = np.array([[dt**2 / 2], [dt]])
    >>> plant = mt.Plant(A, B, G=B, Cr=[[1, 0]], C=np.eye(2), H=np.zeros((2, 1)), V=np.eye(2))
    >>> weights = mt.Weights(Ru=[[1]], Rd=np.eye(2), Q2=[[10]], Qw=[[1e-2]], Qv=1e-3 * np.eye(2))
    >>> design = mt.design(plant, weights, gamma_margin=1.05)
    >>> b = mt.paper_bounds(design, r0=1.0, dr=0.005, d_max=0.2)
    >>> bool(b.state_ratio >= 1.0), bool(b.error_ratio >= 1.0)  # (21), (23) hold, loosely
    (True, True)
    """
    plant = design.plant
    pc = core_plant(plant)
    sizes, _ = _sizes(plant)
    Bp, G, Cr = (np.array(getattr(pc, k)) for k in ("B", "G", "Cr"))
    Kx, KS2, Kr, Kd = (np.asarray(getattr(design, k)) for k in ("Kx", "KS2", "Kr", "Kd"))
    b = _input_bounds(plant, r=r_max, d=d_max, w=w_max, v=v_max)
    full = {g: b.get(g, np.zeros(sizes[g])) for g in ("r", "d", "w", "v")}
    r0v, drv = (_sized(as_finite_vector(v, name), name, sizes["r"])
                for name, v in (("r0", r0), ("dr", dr)))
    decay = decay_bound(np.array(pc.A) - Bp @ Kx, R_sigma)
    K, R = decay.K, decay.R
    # Exact sups of |x_i|, |xe_i|, |dhat_i| over the sequence loop: with r for (21), without
    # it for (23) (r does not reach xe and dhat: plant and filter get the same u).
    n = pc.A.shape[0]
    *loop, D1 = _sequence_loop(plant, design)
    res = _peak_gain(*loop, tol, None, loop_state_names(plant))
    names = [f"{o}[{i}]" for o, k in (("x", n), ("xe", n), ("dhat", sizes["d"])) for i in range(k)]
    groups = ("r", "d", "w", "v")
    _, upper, unbounded, channels = _gains_by_group(res, groups, sizes, names)
    upper["r"] = upper["r"] + D1
    gains = LoopPeakGains(groups, ("x", "xe", "dhat"), {}, upper, unbounded, int(res.steps),
                          channels)
    with_r = gains.bound(full)
    without_r = gains.bound({g: full[g] for g in groups[1:]})
    x_exact, E, D_hat = with_r[:n], np.linalg.norm(with_r[n:2 * n]), np.linalg.norm(with_r[2 * n:])
    E_ramp, D_hat_ramp = np.linalg.norm(without_r[n:2 * n]), np.linalg.norm(without_r[2 * n:])
    nrm = lambda M: np.linalg.norm(M, 2)  # noqa: E731  (the paper's induced l2 norms)
    R_m, D = np.linalg.norm(full["r"]), np.linalg.norm(full["d"] + full["w"])
    f = K / (1 - R)
    state = f * (nrm(Bp @ Kx) * E + nrm(Bp @ KS2) * R_m + nrm(Bp @ (Kr - KS2)) * R_m
                 + nrm(Bp @ Kd) * D_hat + nrm(G) * D)
    error = (nrm(Cr) * f * (nrm(Bp @ Kx) * E_ramp + np.linalg.norm(Bp @ KS2 @ drv)
                            + nrm(Bp @ Kd) * D_hat_ramp + np.linalg.norm(Bp @ Kr @ r0v)
                            + nrm(G) * D)
             + np.linalg.norm(r0v) + nrm(Cr) * K * R / (1 - R) ** 2 * np.linalg.norm(Bp @ Kr @ drv))
    e_exact = error_bound(design, d_max=full["d"], w_max=full["w"], v_max=full["v"], tol=tol)
    if np.any(drv != 0):
        e_exact = e_exact + np.abs(ramp_error(design, drv))
    return PaperBounds(K, R, R_m, D, E, D_hat, float(state), x_exact, float(error), e_exact)
