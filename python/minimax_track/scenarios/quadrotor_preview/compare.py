"""What preview buys on the figure-eight: the quadrotor flown with ``Np`` steps of preview
(:data:`PREVIEW_LENGTHS`) by two designs (:data:`DESIGNS`) in three cases (:data:`CASES`),
collected in a :class:`PreviewComparison`."""

import time

import numpy as np

from ...errors import DesignError
from ..quadrotor_spiral import (TS, design_quadrotor, reference_trajectory, run,
                                spatial_trajectory)
from ..quadrotor_spiral.metrics import TRACKED
from .reference import CLIMB_RATES, FIGURE_EIGHT, figure_eight_reference

#: Preview lengths of the comparison (steps of Ts = 12.5 ms); "reach" is the design's
#: ``preview_reach``, beyond which more preview cannot help.
PREVIEW_LENGTHS = (0, 10, 40, 160, "reach")

#: Designs: key -> (label, gamma_margin). The smallest gamma is the minimax optimum, the
#: one of the spiral; twice that gamma weighs tracking more against the worst disturbance.
DESIGNS = {
    "minimax": ("the spiral's design (smallest gamma)", 1.0),
    "2 gamma": ("gamma twice the smallest", 2.0),
}

#: Cases: name -> (nonlinear plant, stochastic wind w, sensor noise). The earth-frame wind
#: D_EARTH is always there.
CASES = {
    "linear, no noise": (False, False, False),
    "linear+w": (False, True, True),
    "nonlinear+w": (True, True, True),
}

#: Keys of :func:`error_metrics`, in its order.
METRIC_KEYS = tuple(f"{s}_{name}" for name, _, _ in TRACKED for s in ("rms", "max")) + (
    "cost", "path_dev_max_m")


def error_metrics(result, weights):
    """Whole-flight tracking errors of one run (the path starts at hover, so there is no
    start-up transient to leave out).

    Returns
    -------
    dict
        ``rms_<name>``, ``max_<name>`` per tracked output in the units of :data:`TRACKED`
        (cm/s, cm/s, deg, cm); ``cost``: the cost the law minimises (ERRATA E4: the
        tracker works on increments) on the flown trajectory,
        ``sum_k de_k' Q2 de_k + du_k' Ru du_k`` with ``de_k = e_{k+1} - e_k``,
        ``du_k = u_{k+1} - u_k`` and the design's weights (SI units), without the game's
        disturbance term; ``path_dev_max_m``: largest horizontal distance from the planned
        path (m).
    """
    e = np.asarray(result.e, dtype=float)
    out = {}
    for j, (name, _, scale) in enumerate(TRACKED):
        ej = e[:, j] * scale
        out[f"rms_{name}"] = float(np.sqrt(np.mean(ej ** 2)))
        out[f"max_{name}"] = float(np.max(np.abs(ej)))
    de, du = np.diff(e, axis=0), np.diff(np.asarray(result.u, dtype=float), axis=0)
    out["cost"] = float(np.einsum("ki,ij,kj->", de, np.asarray(weights.Q2, float), de)
                        + np.einsum("ki,ij,kj->", du, np.asarray(weights.Ru, float), du))
    dt = float(result.t[1] - result.t[0])
    flown = spatial_trajectory(result.x, dt)[:, :2]
    planned = reference_trajectory(result.r, dt)[:, :2]
    out["path_dev_max_m"] = float(np.max(np.linalg.norm(flown - planned, axis=1)))
    return out


class PreviewComparison:
    """Result of :func:`compare_preview`.

    Attributes
    ----------
    designs : dict
        key of :data:`DESIGNS` -> Design.
    reach : dict
        key -> the design's ``preview_reach`` (steps).
    rows : list of dict
        One per flight: ``design``, ``case``, ``Np``, ``gamma``, ``nonlinear``, ``wind``,
        ``sensor_noise``, ``error`` (message or "") and the :func:`error_metrics` (NaN when
        the flight failed).
    results : dict
        ``(design, case, Np)`` -> SimulationResult (None when the flight failed).
    settings : dict
        ``duration``, ``seed``, ``wind_scale``, ``lengths``, the path (``figure_eight``,
        ``climb_rates``), ``Ts``, ``timing``.
    """

    def __init__(self):
        self.designs, self.reach, self.results, self.rows, self.settings = {}, {}, {}, [], {}

    def lengths(self, key):
        """The preview lengths flown by design ``key`` ("reach" resolved)."""
        return [self.reach[key] if n == "reach" else int(n) for n in self.settings["lengths"]]

    def to_dict(self):
        """JSON-ready: settings and the rows."""
        return dict(settings=self.settings, reach=self.reach, rows=self.rows)


def fly(design, case, Np, *, duration=60.0, seed=0, wind_scale=1.0):
    """One flight of the figure-eight by ``design`` with ``Np`` steps of preview in ``case``
    (a key of :data:`CASES`). Returns the SimulationResult."""
    nonlinear, wind, sensor = CASES[case]
    dt = float(design.plant.dt or TS)
    reference = figure_eight_reference(duration, dt, extra_steps=Np)
    return run(design, reference=reference, preview=Np, nonlinear=nonlinear, wind=wind,
               wind_scale=wind_scale, sensor_noise=sensor, seed=seed)


def compare_preview(*, duration=60.0, seed=0, wind_scale=1.0, lengths=PREVIEW_LENGTHS,
                    designs=tuple(DESIGNS), cases=tuple(CASES), progress=None):
    """Fly the figure-eight with every preview length, design and case.

    Parameters
    ----------
    duration : float
        Seconds per flight.
    seed : int
        Noise seed, the same for every flight (common random numbers: the preview lengths
        are compared on the same noise).
    wind_scale : float
        Scale of the stochastic wind in the ``+w`` cases.
    lengths : sequence of int or "reach"
        Preview lengths (default :data:`PREVIEW_LENGTHS`).
    designs, cases : sequence of str
        Keys of :data:`DESIGNS` and :data:`CASES`.
    progress : callable, optional
        Called with one line of text per design and per case.

    Returns
    -------
    PreviewComparison
    """
    say = progress or (lambda s: None)
    comp = PreviewComparison()
    comp.settings = dict(duration=float(duration), seed=int(seed), wind_scale=float(wind_scale),
                         lengths=list(lengths), figure_eight=dict(FIGURE_EIGHT),
                         climb_rates=[list(c) for c in CLIMB_RATES[:-1]], Ts=TS)
    timing = dict(design=0.0, simulate=0.0)
    for key in designs:
        t0 = time.perf_counter()
        d = design_quadrotor(gamma_margin=DESIGNS[key][1])
        comp.designs[key], comp.reach[key] = d, int(d.preview_reach)
        timing["design"] += time.perf_counter() - t0
        say(f"preview: design {key!r}: gamma = {d.gamma:.6g}, reach {d.preview_reach} steps")
    for key in designs:
        d = comp.designs[key]
        for case in cases:
            t0 = time.perf_counter()
            for Np in comp.lengths(key):
                err, res = "", None
                try:
                    res = fly(d, case, Np, duration=duration, seed=seed, wind_scale=wind_scale)
                    m = error_metrics(res, d.weights)
                except DesignError as exc:  # e.g. the nonlinear model leaving its domain
                    err = f"{type(exc).__name__}: {exc}"
                    m = {k: float("nan") for k in METRIC_KEYS}
                nonlinear, wind, sensor = CASES[case]
                comp.results[(key, case, Np)] = res
                comp.rows.append(dict(design=key, case=case, Np=Np, gamma=float(d.gamma),
                                      nonlinear=nonlinear, wind=wind, sensor_noise=sensor,
                                      error=err, **m))
            timing["simulate"] += time.perf_counter() - t0
            say(f"preview: {key!r}, {case}: {len(comp.lengths(key))} flights "
                f"({time.perf_counter() - t0:.2f} s)")
    comp.settings["timing"] = timing
    return comp

