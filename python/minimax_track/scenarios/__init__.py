"""Scenarios of the paper: :mod:`.quadrotor_spiral` (Section V, the quadrotor's ascending
spiral) and its figures (:mod:`.plots`, needs matplotlib)."""

from .quadrotor_spiral import (  # noqa: F401
    D_EARTH, PAPER, QX_RATE_STD, TS, WIND_BOUND, Comparison, comparison_table, design_info,
    design_quadrotor, estimator_dynamics, paper_weights, reference_trajectory, run, run_all,
    scenario_metrics, spatial_trajectory, spiral_reference,
)

__all__ = [
    "paper_weights", "spiral_reference", "design_quadrotor", "run", "scenario_metrics",
    "run_all", "comparison_table", "Comparison", "design_info", "estimator_dynamics",
    "spatial_trajectory", "reference_trajectory",
    "D_EARTH", "PAPER", "QX_RATE_STD", "TS", "WIND_BOUND",
]
