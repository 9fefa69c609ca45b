"""The paper's Section V: the quadrotor's ascending spiral, reproduced and taken further.

Model and every choice the paper leaves open: ``shared/quadrotor.md``. In short:

* Plant: :func:`minimax_track.models.quadrotor` (14 states, sampled at Ts = 0.0125 s);
  the same controller also flies the nonlinear quadrotor
  (:func:`minimax_track.models.quadrotor_nonlinear`, RK4, rotor-speed saturation).
* Weights (the paper's): ``Ru = 10 I4``, ``Rd = 1e3 I6``, ``Q2 = diag(1e5, 1e4, 1e4, 1e6)``
  for ``(u, v, psi, Z)``; ``Qw = (0.02/3)^2 I3`` (3 sigma = the wind's extreme value) and
  ``Qv = I`` (``V`` holds the sensor standard deviations) [ours].
* References [ours, the paper gives no values]: ``u = 0.5 m/s``, ``v = 0``, ``psi`` ramp at
  0.2 rad/s, ``Z`` ramp at -0.1 m/s (climbing 10 cm/s), 60 s: a spiral of radius 2.5 m.
* Wind: the deterministic earth-frame ``d_E = [0.15, 0.05, -0.05]`` m/s^2 (always present),
  rotated into the body frame by the current yaw (linear model, whose attitude is small) or
  the full attitude (nonlinear model); the stochastic part ``w`` uniform on
  ``+-0.02 * wind_scale`` per component (``wind=True``). Sensor noise ``V v`` with
  ``v ~ N(0, I)`` unless ``sensor_noise=False``.

Our extension, an explicit choice: **state process noise on the body rates** for the filter,
``Qx = diag(0, .., 0, s^2, s^2, s^2 (P, Q, R), 0, ..)`` with ``s = QX_RATE_STD = 1e-3`` rad/s
per sample. Without it (the paper's weights, ``paper_weights(qx_rate_std=0)``) the filter's
limiting gain on the body rates is zero (they are "unexcited" modes at 1, ERRATA E11):
the filter then integrates its own linear model open loop for the rates and angles and
ignores the gyros, which is harmless on the linear plant (exact model, zero initial error)
but on the nonlinear plant lets the model mismatch accumulate in the attitude estimate (the
pitch estimate drifts by tens of radians in 60 s and the velocity tracking fails).
``run_all`` shows both.

Where things are, one job per module:

* :mod:`.problem`: constants, :func:`paper_weights`, :func:`spiral_reference`,
  :func:`design_quadrotor`;
* :mod:`.flight`: :func:`run`, one flight;
* :mod:`.geometry`: the body-to-earth rotation, flown and reference paths;
* :mod:`.metrics`: :func:`scenario_metrics` and :data:`METRIC_NAMES`;
* :mod:`.analysis`: :func:`design_info`, :func:`estimator_dynamics`;
* :mod:`.comparison`: :data:`DESIGNS`, :data:`RUNS`, :func:`run_all`, :class:`Comparison`;
* :mod:`.table`: :func:`comparison_table`;
* :mod:`.lqg_servo`: the yardstick designed with python-control alone (:func:`design_lqg_servo`,
  :func:`servo_loop`, :func:`fly_servo`; imports python-control when called);
* :mod:`.guarantees`: what minimax buys (issue 11): the minimax design, the LQ tracker
  (gamma -> inf) and the LQG servo (:func:`compare_guarantees`, :func:`guarantees_table`).

The parameter studies (issue 5) use :func:`paper_weights`, :func:`spiral_reference`,
:func:`design_quadrotor`, :func:`run` and :func:`scenario_metrics`.
"""

from .analysis import binding_condition, design_info, estimator_dynamics
from .comparison import DESIGNS, RUNS, Comparison, run_all
from .flight import run
from .geometry import reference_trajectory, spatial_trajectory
from .guarantees import (GUARANTEE_COLUMNS, LQ_GAMMA, Column, Guarantees, compare_guarantees,
                         guarantees_table)
from .lqg_servo import INTEGRATOR_TIME, LqgServo, design_lqg_servo, fly_servo, servo_loop
from .metrics import METRIC_NAMES, nan_metrics, scenario_metrics, steady_window
from .problem import (D_EARTH, IDX, PAPER, QX_RATE_STD, SPIRAL, TS, WIND_BOUND, design_quadrotor,
                      linear_plant, paper_weights, spiral_reference)
from .table import comparison_table

__all__ = [
    # the problem
    "TS", "D_EARTH", "WIND_BOUND", "SPIRAL", "QX_RATE_STD", "IDX", "PAPER",
    "paper_weights", "spiral_reference", "linear_plant", "design_quadrotor",
    # one flight and its numbers
    "run", "scenario_metrics", "steady_window", "METRIC_NAMES", "nan_metrics",
    "spatial_trajectory", "reference_trajectory",
    # a design's summary
    "design_info", "estimator_dynamics", "binding_condition",
    # the comparison
    "DESIGNS", "RUNS", "Comparison", "run_all", "comparison_table",
    # what minimax buys: the LQ tracker and the LQG servo beside it
    "compare_guarantees", "guarantees_table", "Guarantees", "GUARANTEE_COLUMNS", "Column",
    "LQ_GAMMA",
    "design_lqg_servo", "LqgServo", "servo_loop", "fly_servo", "INTEGRATOR_TIME",
]
