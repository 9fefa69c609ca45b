"""Plant models of the paper's examples.

* :func:`quadrotor` — the sampled linear quadrotor of Section V (a :class:`~minimax_track.Plant`);
  :func:`quadrotor_nonlinear` — the nonlinear one sampled by RK4, for closed-loop simulation.
"""

from .quadrotor_model import (  # noqa: F401
    DISTURBANCE_NAMES, DISTURBANCE_UNITS, INPUT_NAMES, INPUT_UNITS, MEASUREMENT_NAMES,
    MEASUREMENT_UNITS, OUTPUT_NAMES, PARAM_NAMES, RPM, STATE_NAMES, STATE_UNITS, TRACK_NAMES,
    TRACK_UNITS,
    body_from_earth, check_jacobian, params_dict, quadrotor, quadrotor_continuous,
    quadrotor_derivative, quadrotor_jacobian_fd, quadrotor_nonlinear, quadrotor_params,
    rotation_body_to_earth,
)

__all__ = [
    "quadrotor", "quadrotor_nonlinear", "quadrotor_params", "params_dict",
    "quadrotor_continuous", "quadrotor_derivative", "quadrotor_jacobian_fd", "check_jacobian",
    "rotation_body_to_earth", "body_from_earth",
    "STATE_NAMES", "INPUT_NAMES", "DISTURBANCE_NAMES", "OUTPUT_NAMES", "TRACK_NAMES",
    "MEASUREMENT_NAMES", "STATE_UNITS", "INPUT_UNITS", "DISTURBANCE_UNITS", "MEASUREMENT_UNITS",
    "TRACK_UNITS", "PARAM_NAMES", "RPM",
]
