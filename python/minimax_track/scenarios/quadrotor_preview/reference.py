"""A planned path that is not a ramp: a figure-eight in the horizontal plane, flown nose
first, with steps of climb rate (issue 12).

The horizontal path is Gerono's lemniscate ``X = a sin(w t)``, ``Y = (a / 2) sin(2 w t)``
(earth frame, ``w = 2 pi / period``), flown with the body's x axis along the path: the
references are the speed ``u = |(X', Y')|``, ``v = 0`` and the heading
``psi = atan2(Y', X')`` (continuous: the speed never vanishes on this curve), less its
start value so that the flight starts at ``psi = 0``. Neither is piecewise linear: the
heading swings by 270 degrees per loop at up to 0.66 rad/s. The vertical reference ``Z``
(NED: negative is up) has piecewise-constant rates (:data:`CLIMB_RATES`), so its corners are
steps of the climb rate. The quadrotor hovers for :data:`FIGURE_EIGHT` ``["start"]`` seconds,
then eases into the path: the path parameter ``tau`` runs at the rate
``(1 - cos(pi t' / ease)) / 2`` for the first ``ease`` seconds ``t'`` and at 1 after, so the
speed rises smoothly from 0 (no reference step: a planned path, not a set-point change).
"""

import numpy as np

from ..._convert import as_float, as_int
from ..quadrotor_spiral import TS

#: The figure-eight [ours]: half-width a (m), period of one figure (s), hover before it (s),
#: time to ease into the full speed (s).
FIGURE_EIGHT = dict(a=2.5, period=30.0, start=1.0, ease=4.0)

#: Climb-rate schedule [ours]: (end time in s, vertical rate dZ/dt in m/s, NED) segments from
#: t = 0; the last one holds to the end. Up 1 m, back down, up again at half the rate, down.
CLIMB_RATES = ((7.0, 0.0), (12.0, -0.2), (17.0, 0.0), (27.0, 0.1), (32.0, 0.0),
               (42.0, -0.1), (47.0, 0.0), (52.0, 0.2), (np.inf, 0.0))


def _path_rates(t, a, period):
    """Earth-frame velocity ``(X', Y')`` of the lemniscate at times ``t`` (from its start)."""
    w = 2.0 * np.pi / period
    return a * w * np.cos(w * t), a * w * np.cos(2.0 * w * t)


def _path_parameter(t, ease):
    """``tau(t)`` and its rate for the ease-in (module docstring), ``t`` from the start."""
    if ease == 0:
        return t, np.ones_like(t)
    inside = t < ease
    rate = np.where(inside, 0.5 * (1.0 - np.cos(np.pi * t / ease)), 1.0)
    tau = np.where(inside, 0.5 * t - ease / (2.0 * np.pi) * np.sin(np.pi * t / ease),
                   0.5 * ease + (t - ease))
    return tau, rate


def _altitude(t):
    """``Z(t)`` of :data:`CLIMB_RATES`, integrated exactly (piecewise linear in t)."""
    z = np.zeros_like(t)
    start, level = 0.0, 0.0
    for end, rate in CLIMB_RATES:
        inside = (t > start) & (t <= end)
        z[inside] = level + rate * (t[inside] - start)
        if np.isfinite(end):
            level += rate * (end - start)
        start = end
    return z


def figure_eight_reference(duration=60.0, dt=TS, extra_steps=0, a=None, period=None,
                           start=None, ease=None):
    """The four references ``[u, v, psi, Z]`` of the figure-eight with climb-rate steps.

    Parameters
    ----------
    duration : float
        Length of the flight in s; ``N = round(duration / dt)`` steps.
    dt : float
        Sample time in s.
    extra_steps : int
        Rows past ``r_N`` (the planned path continues; give ``Np`` for a preview of ``Np``).
    a, period, start, ease : float, optional
        Default :data:`FIGURE_EIGHT`: half-width (m), period (s), hover time first (s), time
        to ease into the full speed (s; 0: the speed steps up at ``start``).

    Returns
    -------
    (N+1+extra_steps, 4) ndarray
        Rows ``r_0 .. r_{N+extra_steps}`` at ``t_k = k dt`` (u, v in m/s, psi in rad, Z in m).
    """
    dt = as_float(dt, "dt", positive=True)
    steps = int(round(as_float(duration, "duration", positive=True) / dt))
    steps += as_int(extra_steps, "extra_steps", 0)
    a = as_float(FIGURE_EIGHT["a"] if a is None else a, "a", positive=True)
    period = as_float(FIGURE_EIGHT["period"] if period is None else period, "period",
                      positive=True)
    start = as_float(FIGURE_EIGHT["start"] if start is None else start, "start",
                     nonnegative=True)
    ease = as_float(FIGURE_EIGHT["ease"] if ease is None else ease, "ease", nonnegative=True)
    t = np.arange(steps + 1) * dt
    flying = t >= start
    tau, tau_rate = _path_parameter(np.maximum(t - start, 0.0), ease)
    xd, yd = _path_rates(tau, a, period)  # d/dtau; the heading does not depend on the rate
    heading = np.unwrap(np.arctan2(yd, xd))
    r = np.zeros((steps + 1, 4))
    r[flying, 0] = (np.hypot(xd, yd) * tau_rate)[flying]
    r[flying, 2] = heading[flying] - heading[0]
    r[:, 3] = _altitude(t)
    return r
