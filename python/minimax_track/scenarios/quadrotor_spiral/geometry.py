"""Earth-frame geometry of a flight: the flown and reference horizontal paths (the
body-to-earth rotation is the model's, :func:`minimax_track.models.rotation_body_to_earth`)."""

import numpy as np

from ...models.quadrotor_model import rotation_body_to_earth
from .problem import IDX


def _integrate(rate, dt):
    """Cumulative trapezoid from 0, same length as ``rate`` (rows)."""
    out = np.zeros_like(rate)
    out[1:] = np.cumsum(0.5 * (rate[1:] + rate[:-1]) * dt, axis=0)
    return out

def spatial_trajectory(x, dt):
    """Earth-frame position ``[X north, Y east, h altitude]`` (N+1, 3) from the states.

    Horizontal position: trapezoidal integral of the first two rows of ``R_EB [u v w]'``
    from 0 (it is not a state); altitude ``h = -Z`` (a state).

    Parameters
    ----------
    x : (N+1, 14) array_like
        Quadrotor states (deviation coordinates of models/quadrotor_model.py).
    dt : float
    """
    x = np.asarray(x, dtype=float)
    R = rotation_body_to_earth(x[:, IDX["phi"]], x[:, IDX["theta"]], x[:, IDX["psi"]])
    vel_E = np.einsum("kij,kj->ki", R, x[:, IDX["u"]:IDX["w"] + 1])
    out = np.empty((x.shape[0], 3))
    out[:, :2] = _integrate(vel_E[:, :2], dt)
    out[:, 2] = -x[:, IDX["Z"]]
    return out

def reference_trajectory(r, dt):
    """The reference spiral ``[X, Y, h]`` (N+1, 3) from the references ``[u, v, psi, Z]``
    (level flight, ``w = 0``)."""
    r = np.asarray(r, dtype=float)
    c, s = np.cos(r[:, 2]), np.sin(r[:, 2])
    vel = np.column_stack([c * r[:, 0] - s * r[:, 1], s * r[:, 0] + c * r[:, 1]])
    return np.column_stack([_integrate(vel, dt), -r[:, 3]])
