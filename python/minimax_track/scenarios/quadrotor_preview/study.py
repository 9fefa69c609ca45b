"""Preview length as an axis of a parameter study (issue 12): the point function of
``examples/quadrotor_preview_study.toml``.

    minimax-track study examples/quadrotor_preview_study.toml
"""

import functools

from ...study.rows import design_row
from ..quadrotor_spiral import design_quadrotor
from .compare import CASES, error_metrics, fly


@functools.lru_cache(maxsize=16)
def _design(gamma_margin):
    # One design per worker and margin, not per (preview, seed) point (deterministic, so the
    # points stay idempotent).
    return design_quadrotor(gamma_margin=gamma_margin)


def point(preview, gamma_margin=1.0, seed=0, duration=60.0, case="linear+w", wind_scale=1.0):
    """One point: the figure-eight flown with ``preview`` steps of preview.

    Parameters
    ----------
    preview : int
        Steps of preview ``Np`` (longer than the design's ``preview_reach`` changes nothing).
    gamma_margin : float
        Passed to the design (1: the smallest gamma, the spiral's design).
    seed : int
        Noise seed.
    duration : float
        Seconds of flight.
    case : str
        A key of :data:`~.compare.CASES`.
    wind_scale : float
        Scale of the stochastic wind.

    Returns
    -------
    dict
        The design's columns (:func:`minimax_track.study.design_row`), ``preview_reach`` and
        the flight's :func:`~.compare.error_metrics`.
    """
    if case not in CASES:
        raise ValueError(f"case must be one of {sorted(CASES)}, got {case!r}")
    design = _design(float(gamma_margin))
    result = fly(design, case, int(preview), duration=duration, seed=seed, wind_scale=wind_scale)
    return {**design_row(design), "preview_reach": int(design.preview_reach),
            **error_metrics(result, design.weights)}
