"""What minimax buys (issue 11): the minimax design beside the LQ tracker and an LQG servo
designed with python-control alone, on the same plant, filter and weights.

* **minimax**: :func:`.problem.design_quadrotor` (the smallest feasible gamma).
* **LQ tracker**: the same six steps in the limit gamma -> inf (``M = B Ru^-1 B'``). The
  design refuses gamma = inf (``gamma must be positive and finite``), so it is designed at
  :data:`LQ_GAMMA` = 1e6: the gains move as ``gamma^-2`` (measured on the quadrotor: a
  relative change of 1.8e-9 from gamma = 1e5 to 1e6, 1.8e-11 from 1e6 to 1e7), so at 1e6
  they equal the limit's to about 2e-11; :func:`compare_guarantees` verifies the change to
  ``10 LQ_GAMMA`` below :data:`LQ_GAIN_RTOL` every time, and the design's own
  ``feedforward_amplification`` check compares its ramp feedforward with the exact
  gamma = inf one (ERRATA E9's closed form in C++).
* **LQG servo**: :mod:`.lqg_servo` (``control.dlqr`` on the integrator-augmented plant,
  the minimax design's filter gain ``L``), simulated on the linear plant only.

Per design (a :class:`GuaranteeRow`): the state-feedback channel of the game (ERRATA N4)
and its l2 gain, the real closed loop (plant, filter, law) from ``(r, dr, d, w, v)`` to the
tracking error ``e``, its H-infinity norm from ``d`` to ``e``, and flights of the spiral on
the linear plant without and with stochastic wind. :func:`guarantees_table` prints them;
its columns are the list :data:`GUARANTEE_COLUMNS` (append a :class:`Column` to add one).
"""

import time
import warnings

import numpy as np

from ... import _core
from ...errors import InputError, NumericalError
from ...loop_statespace import LOOP_INPUTS, loop_channels
from ...bounds import peak_gain
from ...norms import hinf_norm, hinf_norm_result
from ...worst_case import sinusoid
from .flight import run
from .lqg_servo import (INTEGRATOR_TIME, design_lqg_servo, fly_servo, integrator_augmented,
                        servo_loop)
from .metrics import TRACKED, scenario_metrics
from .problem import D_EARTH, WIND_BOUND, design_quadrotor

#: Gamma at which the LQ tracker (gamma -> inf) is designed.
LQ_GAMMA = 1e6

#: Largest relative change of the LQ tracker's gains from LQ_GAMMA to 10 LQ_GAMMA (measured
#: 1.8e-11 on the quadrotor: 1e-6 accepts any plant whose gains are 5 orders less settled).
LQ_GAIN_RTOL = 1e-6

#: Flights of the comparison: name -> stochastic wind on (all on the linear plant).
FLIGHTS = {"linear": False, "linear+w": True}



def _certificate_channel(phi, B, Bd, K, Cr, weights):
    """``(A, B, C, D)`` of the certificate's channel built by the C++ ``game_channel``
    (cpp/src/design/certificate.cpp, the code behind ``report["l2_gain"]``): ``A = phi - B K``,
    input ``Bd Rd^(-1/2)``, output ``[Q2^(1/2) Cr; -Ru^(1/2) K]``, ``D = 0``."""
    g = _core.game_channel(phi, B, Bd, K, Cr, weights._to_core())
    A, Bw, C = np.array(g.A), np.array(g.B), np.array(g.C)
    return A, Bw, C, np.zeros((C.shape[0], Bw.shape[1]))


def game_channel(design, total_input=False):
    """The certificate's channel of a design (ERRATA N4), as ``(A, B, C, D)``.

    ``A = phi - B Kx2`` (n, n), ``B = Bd Rd^(-1/2)`` (n, 2 nd), ``C = [Q2^(1/2) Cr;
    -Ru^(1/2) Kx2]`` (r + m, n), ``D = 0``: from ``Rd^(1/2) dd`` to ``[Q2^(1/2) Cr dx;
    Ru^(1/2) du]`` under the game's input ``du = -Kx2 dx`` (on top of step 1's ``-K1 x``,
    which the game's cost does not weigh); its H-infinity norm is ``report["l2_gain"]``.
    With ``total_input`` the output weighs the whole input ``-Kx dx = -(K1 + Kx2) dx``
    (the same loop: ``A - B Kx = phi - B Kx2``).
    """
    p = design.plant
    if total_input:
        return _certificate_channel(p.A, p.B, design.Bd, design.Kx, p.Cr, design.weights)
    return _certificate_channel(design.phi, p.B, design.Bd, design.Kx2, p.Cr, design.weights)


def servo_game_channel(servo, weights, K1, total_input=False):
    """The LQG servo's analogue of :func:`game_channel`, ``(A, B, C, D)``.

    State ``[dx; dq]`` (n + r) of the dlqr design model under ``u = -Kx dx - Kq dq``; the
    input ``Rd^(1/2) [dd; ddhat]`` enters through ``[[G, 0], [0, 0]] Rd^(-1/2)``: the
    disturbance as in the minimax channel, the cancellation error ``ddhat`` not at all (the
    servo cancels nothing; on the quadrotor ``B B+ G = 0``, so the minimax channel's
    ``ddhat`` column is zero too); output ``[Q2^(1/2) Cr dx; Ru^(1/2) du]`` with, as in the
    game, ``du = u + K1 dx`` the input beyond the minimax design's step-1 gain ``K1``
    (m, n): the same open-loop channel ``(phi, Bd)`` and the same output, the servo a
    dynamic state feedback on it. With ``total_input``: ``du = u``.
    """
    p = servo.plant
    Aq, Bq = integrator_augmented(p)
    K = np.hstack([servo.Kx, servo.Kq])
    K1q = np.zeros_like(K) if total_input else np.hstack([np.asarray(K1), np.zeros((p.m, p.r))])
    Bdist = np.zeros((p.n + p.r, 2 * p.nd))
    Bdist[:p.n, :p.nd] = p.G
    Crq = np.hstack([p.Cr, np.zeros((p.r, p.r))])
    # phi - B (K - K1q) = Aq - Bq K, weighing du = -(K - K1q) [dx; dq].
    return _certificate_channel(Aq - Bq @ K1q, Bq, Bdist, K - K1q, Crq, weights)


def input_group(loop, plant, group):
    """The columns of one input group of a loop from :data:`LOOP_INPUTS` (all of them, in
    that order): ``(A, B_group, C, D_group)``."""
    width = dict(r=plant.r, dr=plant.r, d=plant.nd, w=plant.nd, v=plant.nv)
    start = 0
    for g in LOOP_INPUTS:
        if g == group:
            cols = slice(start, start + width[g])
            A, B, C, D = loop
            return A, B[:, cols], C, D[:, cols]
        start += width[g]
    raise InputError(f"group must be one of {LOOP_INPUTS}, got {group!r}")


def hinf_or_unbounded(sys, dt):
    """``(norm, peak in Hz, "")`` of :func:`~minimax_track.hinf_norm`, or ``(inf, nan,
    "unbounded (sees ...)")`` when the system sees a mode on or outside the unit circle
    (ERRATA E11's marginal filter modes): the named modes instead of an error."""
    try:
        g, f = hinf_norm(sys, dt=dt)
    except InputError as exc:
        msg = str(exc)
        if "unit circle" not in msg:
            raise
        seen = msg.split("stable system: ", 1)[-1].split(" is on or outside", 1)[0]
        return float("inf"), float("nan"), f"unbounded (sees {seen})"
    return float(g), float(f) / (2 * np.pi), ""


class GuaranteeRow:
    """One design of the comparison.

    Attributes
    ----------
    name, label : str
    controller : Design or LqgServo
    gamma : float or None
        The attenuation level designed for (None for the servo).
    channel : tuple (A, B, C, D)
        State-feedback channel of the game (:func:`game_channel` /
        :func:`servo_game_channel`): ``du`` is the input beyond step 1's ``K1 x``.
    channel_total : tuple (A, B, C, D)
        The same with the whole input ``u`` weighed.
    l2_gain, l2_gain_total : float
        Their H-infinity norms (minimax and LQ: ``l2_gain`` is ``report["l2_gain"]``).
    loop : tuple (A, B, C, D)
        Real closed loop from :data:`LOOP_INPUTS` to ``e``.
    hinf_d_e, hinf_d_e_hz : float
        H-infinity norm of the loop from ``d`` to ``e`` (SI units) and its peak (Hz); inf
        and nan when unbounded.
    hinf_d_e_note : str
        "" or "unbounded (sees ...)".
    results, metrics : dict
        Flight name (:data:`FLIGHTS`) -> result and :func:`.metrics.scenario_metrics`.
    """

    def __init__(self, name, label, controller, gamma, channel, l2_gain, channel_total, loop, dt):
        self.name, self.label, self.controller, self.gamma = name, label, controller, gamma
        self.channel, self.l2_gain, self.channel_total = channel, l2_gain, channel_total
        self.l2_gain_total = float(hinf_norm(channel_total)[0])
        self.loop = loop
        plant = controller.plant
        self.hinf_d_e, self.hinf_d_e_hz, self.hinf_d_e_note = hinf_or_unbounded(
            input_group(loop, plant, "d"), dt)
        self.results, self.metrics = {}, {}

    def __repr__(self):
        return f"<GuaranteeRow {self.name}: l2 gain {self.l2_gain:.6g}, d->e {self.hinf_d_e:.6g}>"


class Guarantees:
    """Result of :func:`compare_guarantees`: ``rows`` (name -> :class:`GuaranteeRow`, in the order
    minimax, lq, lqg), ``lq_gain_change`` (relative change of the LQ gains from LQ_GAMMA to
    10 LQ_GAMMA), ``lq_feedforward_ratio`` and ``minimax_feedforward_ratio`` (``||KS2|| /
    ||KS2 at gamma = inf||`` of the two designs), ``settings`` and ``timing`` (s per phase)."""

    def __init__(self):
        self.rows, self.settings, self.timing = {}, {}, {}
        self.lq_gain_change = self.lq_feedforward_ratio = float("nan")
        self.minimax_feedforward_ratio = float("nan")


def _gains(design):
    return np.hstack([design.Kx, design.Kr, design.Kd, design.KS2])


def lq_tracker(weights=None, gamma=LQ_GAMMA, **design_kwargs):
    """The LQ tracker: :func:`.problem.design_quadrotor` at a gamma standing for infinity."""
    with warnings.catch_warnings():
        # Far from the edge of feasibility no check warns; a warning would be a finding.
        warnings.simplefilter("error")
        return design_quadrotor(weights, gamma=gamma, **design_kwargs)


def lq_gain_change(lq, factor=10.0, **design_kwargs):
    """``||K(factor gamma) - K(gamma)|| / ||K(factor gamma)||`` over the gains ``[Kx, Kr,
    Kd, KS2]`` of the LQ tracker ``lq`` (designed at ``gamma``; ``design_kwargs`` as for
    :func:`lq_tracker`): how far from its limit the LQ tracker is."""
    far = lq_tracker(lq.weights, factor * lq.gamma, plant=lq.plant, **design_kwargs)
    a, b = _gains(lq), _gains(far)
    return float(np.linalg.norm(a - b) / np.linalg.norm(b))


def compare_guarantees(minimax=None, *, estimator="plant", duration=60.0, seed=0,
                       wind_scale=1.0, lq_gamma=LQ_GAMMA, integrator_time=INTEGRATOR_TIME,
                       flights=True):
    """The three designs, their channels, loops, norms and flights.

    Parameters
    ----------
    minimax : Design, optional
        The minimax design (default :func:`.problem.design_quadrotor` ``()``); the LQ tracker
        and the servo use its plant, weights and filter gain.
    estimator : {"plant", "stabilized"}
        The estimator option ``minimax`` was designed with (the LQ tracker's must give the
        same filter gain: checked).
    duration : float
        Seconds per flight.
    seed : int
        Noise seed of every flight (the same sensor noise and wind for all designs).
    wind_scale : float
        Scale of the stochastic wind in the ``+w`` flight.
    lq_gamma : float
        Gamma standing for infinity (default :data:`LQ_GAMMA`).
    integrator_time : float
        ``Ti`` of the servo's integrator weight (s).
    flights : bool
        Fly the spiral (else only the norms).

    Returns
    -------
    Guarantees

    Raises
    ------
    InputError
        The LQ tracker's step-1 or filter gain differs from the minimax design's (another
        ``estimator`` or step-1 option).
    NumericalError
        The LQ gains moved by more than :data:`LQ_GAIN_RTOL` between ``lq_gamma`` and
        ``10 lq_gamma``.
    """
    out = Guarantees()
    t0 = time.perf_counter()
    mm = design_quadrotor() if minimax is None else minimax
    plant, weights, dt = mm.plant, mm.weights, mm.plant.dt
    lq = lq_tracker(weights, lq_gamma, plant=plant, estimator=estimator)
    # Steps 1 and 2 do not depend on gamma: the LQ tracker must share the minimax design's.
    for name in ("K1", "L"):
        if not np.array_equal(getattr(lq, name), getattr(mm, name)):
            raise InputError(f"the minimax design's {name} differs from the one the LQ tracker "
                             f"gets with estimator={estimator!r} and default step-1 weights; "
                             "pass the estimator it was designed with")
    out.lq_gain_change = lq_gain_change(lq, estimator=estimator)
    if not out.lq_gain_change <= LQ_GAIN_RTOL:
        raise NumericalError(f"the LQ tracker's gains changed by {out.lq_gain_change:.3g} "
                             f"(relative) from gamma = {lq_gamma:g} to {10 * lq_gamma:g}: "
                             f"not yet at the gamma -> inf limit (limit {LQ_GAIN_RTOL:g})")
    out.lq_feedforward_ratio = float(lq.report["feedforward_amplification"]["value"])
    out.minimax_feedforward_ratio = float(mm.report["feedforward_amplification"]["value"])
    servo = design_lqg_servo(plant, weights, mm.L, integrator_time)
    out.timing["designs"] = time.perf_counter() - t0

    t1 = time.perf_counter()
    for name, label, d in (("minimax", "minimax", mm),
                           ("lq", f"LQ tracker (gamma = {lq_gamma:g} for inf)", lq)):
        out.rows[name] = GuaranteeRow(
            name, label, d, d.gamma, game_channel(d), float(d.report["l2_gain"]["value"]),
            game_channel(d, total_input=True),
            loop_channels(plant, d, inputs=LOOP_INPUTS, outputs=("e",)), dt)
    ch = servo_game_channel(servo, weights, mm.K1)
    out.rows["lqg"] = GuaranteeRow(
        "lqg", f"LQG servo (control.dlqr, Ti = {servo.integrator_time:g} s)", servo, None, ch,
        float(hinf_norm(ch)[0]), servo_game_channel(servo, weights, mm.K1, total_input=True),
        servo_loop(servo, inputs=LOOP_INPUTS, outputs=("e",)), dt)
    out.timing["norms"] = time.perf_counter() - t1

    t2 = time.perf_counter()
    if flights:
        for fname, wind in FLIGHTS.items():
            for row in out.rows.values():
                if row.name == "lqg":
                    res = fly_servo(servo, duration=duration, wind=wind, wind_scale=wind_scale,
                                    seed=seed)
                else:
                    res = run(row.controller, duration=duration, wind=wind, wind_scale=wind_scale,
                              nonlinear=False, seed=seed)
                row.results[fname], row.metrics[fname] = res, scenario_metrics(res)
    out.timing["flights"] = time.perf_counter() - t2
    out.settings = dict(duration=float(duration), seed=int(seed), wind_scale=float(wind_scale),
                        lq_gamma=float(lq_gamma), integrator_time=float(integrator_time),
                        estimator=estimator, gamma=float(mm.gamma))
    return out


class Column:
    """A column of :func:`guarantees_table`: ``header``, ``width`` and ``value(row, g) -> str``
    (``row`` a :class:`GuaranteeRow`, ``g`` the :class:`Guarantees`)."""

    def __init__(self, header, width, value):
        self.header, self.width, self.value = header, int(width), value


def _num(x, fmt="{:.4f}"):
    return "-" if x is None else ("inf" if np.isinf(x) else fmt.format(x))


def _hinf_cell(row, g):
    if row.hinf_d_e_note:
        return row.hinf_d_e_note
    return f"{row.hinf_d_e:.4f} @ {row.hinf_d_e_hz:.3g} Hz"


#: Tracked outputs in the units of the flight table: e (SI) times these (cm/s, cm/s, deg, cm).
_TO_TABLE_UNITS = np.array([scale for _, _, scale in TRACKED])

#: Steps of the worst-sinusoid simulation (60 s) and the steady window (its second half).
WORST_STEPS = 4800


def _cached(row, key, compute):
    if key not in row.__dict__:
        row.__dict__[key] = compute()
    return row.__dict__[key]


def peak_error_bound(row, wind_scale=1.0):
    """Guaranteed max ``|e_i|`` (table units) over every wind with the scenario's bounds: the
    deterministic part ``|d_i| <= ||D_EARTH||`` and the stochastic part
    ``|w_i| <= sqrt(3) WIND_BOUND wind_scale`` per body component (any rotation of the
    earth-frame vectors), from the exact l1 gains of the real loop (:func:`bounds.peak_gain`);
    inf where a channel is unbounded."""
    plant = row.controller.plant
    (A, Bd, C, Dd), (_, Bw, _, Dw) = (input_group(row.loop, plant, g) for g in ("d", "w"))
    gains = peak_gain((A, np.hstack([Bd, Bw]), C, np.hstack([Dd, Dw]))).upper
    size = np.r_[np.full(plant.nd, np.linalg.norm(D_EARTH)),
                 np.full(plant.nd, np.sqrt(3.0) * WIND_BOUND * wind_scale)]
    with np.errstate(invalid="ignore"):
        return (gains @ size) * _TO_TABLE_UNITS


def own_worst_sinusoid(row, n_steps=WORST_STEPS):
    """The design's own worst sinusoidal disturbance ``d`` (unit rms, at the peak of its
    ``d -> e`` norm, worst input direction) simulated on its real loop: the steady-state rms
    gain ``rms(e) / rms(d)`` over the whole periods of the second half, which must meet the
    norm (to the window's accuracy). NaN when the channel is unbounded."""
    if row.hinf_d_e_note:
        return float("nan")
    A, B, C, D = input_group(row.loop, row.controller.plant, "d")
    res = hinf_norm_result((A, B, C, D))[0]
    d = sinusoid(res.input_direction, res.peak_frequency, n_steps)
    e = np.asarray(_core.lti_response(A, B, C, D, d))
    # The last whole number of periods within the second half: a window of whole periods
    # keeps the rms ratio free of a partial period's bias.
    w = res.peak_frequency
    periods = np.floor((n_steps // 2) * w / (2 * np.pi)) if w > 0 else 0
    length = int(round(periods * 2 * np.pi / w)) if periods > 0 else n_steps // 2
    tail = slice(n_steps - length, n_steps)
    return float(np.sqrt(np.mean(np.sum(e[tail] ** 2, 1)) / np.mean(np.sum(d[tail] ** 2, 1))))


def _bound_cell(row, g):
    b = _cached(row, "_peak_bound", lambda: peak_error_bound(row, g.settings["wind_scale"]))
    return " ".join("inf" if not np.isfinite(x) else f"{x:.2f}" for x in b)


#: The columns of the guarantees table, in order (append a :class:`Column` to extend it).
GUARANTEE_COLUMNS = [
    Column("gamma", 8, lambda row, g: _num(row.gamma, "{:.4g}")),
    Column("l2 gain: game (du)", 20, lambda row, g: _num(row.l2_gain)),
    Column("l2 gain: all of u", 19, lambda row, g: _num(row.l2_gain_total)),
    Column("Hinf d -> e, real loop", 25, _hinf_cell),
    Column("own worst d: sim gain", 23,
           lambda row, g: _num(_cached(row, "_worst", lambda: own_worst_sinusoid(row)))),
    Column("max |e| bound, any wind (u v psi Z)", 38, _bound_cell),
]


def _tracking_columns():
    cols = []
    for name, unit, _ in TRACKED:
        tag = f"{name}_{unit.replace('/', '_')}"
        for stat in ("rms", "max"):
            cols.append((f"{name} {stat}", f"{stat}_{tag}"))
    return cols


# What the columns are (printed under the guarantees table).
_NOTES = """\
  l2 gain: game (du): the certificate's channel (ERRATA N4), the state feedback alone on the
    open-loop channel phi = A - B K1 (step 1): the l2 gain from Rd^(1/2) dd to
    [Q2^(1/2) Cr dx; Ru^(1/2) du], du = the input beyond -K1 x; minimax and LQ:
    report['l2_gain'] (du = -Kx2 dx); LQG servo: its state feedback on [dx; sum of errors]
    (the dlqr model), du = u + K1 dx, G dd only.
  l2 gain: all of u: the same channels with the whole input u weighed (the game does not
    weigh K1 x, so minimax is not optimal in this one).
  Hinf d -> e: the real closed loop (plant, Kalman filter on [x; d], law) from the
    disturbance d (m/s^2) to e = Cr x - r (SI units), at its peak frequency.
  own worst d: each design's own worst sinusoid d (peak frequency, worst direction of its
    d -> e norm) simulated on its real loop for 60 s: rms(e) / rms(d) over the whole periods
    of the second half (it meets the Hinf column to the window's accuracy: attained).
  max |e| bound: the guaranteed maximum tracking error (cm/s, cm/s, deg, cm) for every wind
    with |d_i| <= ||d_E|| and |w_i| <= sqrt(3) 0.02 wind_scale per body component: the exact
    l1 norms of the real loop's impulse responses (peak-to-peak gains, Theorem 1 as numbers)."""


def guarantees_table(g):
    """The text tables of a :class:`Guarantees`: the guarantees (:data:`GUARANTEE_COLUMNS`)
    per design, then the flights' tracking errors."""
    s = g.settings
    lines = [f"What minimax buys: three designs on the same plant, filter (estimator "
             f"{s['estimator']!r}) and weights"]
    head = f"{'design':<38}" + "".join(f"{c.header:>{c.width}}" for c in GUARANTEE_COLUMNS)
    lines += [head, "-" * len(head)]
    for row in g.rows.values():
        lines.append(f"{row.label:<38}" + "".join(f"{c.value(row, g):>{c.width}}"
                                                  for c in GUARANTEE_COLUMNS))
    lines += _NOTES.splitlines()
    lines.append(f"  LQ tracker: its gains differ by {g.lq_gain_change:.2g} (relative) from those "
                 "at 10 x gamma; its ramp")
    lines.append(f"    feedforward ||KS2|| is {g.lq_feedforward_ratio:.12g} x the exact "
                 f"gamma = inf one (E9). Minimax's is {g.minimax_feedforward_ratio:.4g} x.")
    any_row = next(iter(g.rows.values()))
    if any_row.metrics:
        cols = _tracking_columns()
        lines.append("")
        lines.append(f"Spiral on the LINEAR plant ({s['duration']:g} s, seed {s['seed']}, sensor "
                     "noise on; steady state = second half; cm/s, deg, cm):")
        head = f"{'design':<12}{'flight':<10}" + "".join(f"{h:>9}" for h, _ in cols)
        lines += [head, "-" * len(head)]
        for fname in FLIGHTS:
            for row in g.rows.values():
                m = row.metrics[fname]
                lines.append(f"{row.name:<12}{fname:<10}" + "".join(f"{_num(m[k], '{:.3f}'):>9}"
                                                                  for _, k in cols))
    return "\n".join(lines)
