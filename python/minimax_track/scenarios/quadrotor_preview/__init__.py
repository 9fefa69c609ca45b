"""Preview tracking shown on the quadrotor (issue 12, ERRATA E9/N5): a planned path that is
not a ramp, flown with the reference known ``Np`` steps ahead.

* :mod:`.reference`: the figure-eight with climb-rate steps (:func:`figure_eight_reference`,
  :data:`FIGURE_EIGHT`, :data:`CLIMB_RATES`);
* :mod:`.compare`: :func:`compare_preview` (preview lengths x designs x cases), :func:`fly`
  (one flight), :func:`error_metrics`;
* :mod:`.table`: :func:`preview_table`.

The quadrotor, its weights, the wind and the noise are those of
:mod:`minimax_track.scenarios.quadrotor_spiral`. The figure is
:func:`minimax_track.scenarios.plots.plot_preview`.
"""

from .compare import (CASES, DESIGNS, METRIC_KEYS, PREVIEW_LENGTHS, PreviewComparison,
                      compare_preview, error_metrics, fly)
from .reference import CLIMB_RATES, FIGURE_EIGHT, figure_eight_reference
from .table import preview_table

__all__ = ["figure_eight_reference", "FIGURE_EIGHT", "CLIMB_RATES", "compare_preview", "fly",
           "error_metrics", "METRIC_KEYS", "PreviewComparison", "PREVIEW_LENGTHS", "DESIGNS", "CASES",
           "preview_table"]
