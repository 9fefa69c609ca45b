"""The problem of Section V: constants, the weights, the spiral reference and the design
(choices and sources: the package docstring and ``shared/quadrotor.md``)."""

import functools

import numpy as np

from ..._convert import as_float
from ...synthesis import Weights, design
from ...models.quadrotor_model import quadrotor

#: Sample time of the paper (s).
TS = 0.0125

#: Deterministic wind in the earth frame (NED), m/s^2 (the paper's d).
D_EARTH = (0.15, 0.05, -0.05)

#: Extreme value of the stochastic wind w per component (uniform on +-WIND_BOUND), m/s^2.
WIND_BOUND = 0.02

#: Reference of the spiral [ours]: forward speed (m/s), yaw rate (rad/s), vertical rate (m/s, NED).
SPIRAL = dict(u=0.5, psi_rate=0.2, z_rate=-0.1)

#: Filter process-noise standard deviation on the body rates P, Q, R (rad/s per sample) [ours].
QX_RATE_STD = 1e-3

#: State indices (models/quadrotor_model.py STATE_NAMES).
IDX = dict(u=4, v=5, w=6, P=7, Q=8, R=9, phi=10, theta=11, psi=12, Z=13)

#: The paper's reported values (Section V); ``None``: reported only qualitatively.
PAPER = dict(
    gamma=3.2825,
    azimuth_ss_deg=-0.11,
    altitude_band_cm=(-1.0, 1.0),
    velocity="u, v tracking degrades with w (not quantified)",
)


def paper_weights(rd_scale=1.0, qw_scale=1.0, qx_rate_std=QX_RATE_STD):
    """The weights of Section V (``Ru``, ``Rd``, ``Q2`` the paper's; ``Qw``, ``Qv``, ``Qx`` ours).

    Parameters
    ----------
    rd_scale : float
        Multiplies ``Rd = 1e3 I6``.
    qw_scale : float
        Multiplies ``Qw = (0.02 / 3)^2 I3`` (the filter's wind random-walk covariance).
    qx_rate_std : float
        Standard deviation (rad/s per sample) of the filter's process noise on the body
        rates P, Q, R (our extension, see the module docstring); 0 gives the paper's filter
        (``Qx`` unset).

    Returns
    -------
    Weights
    """
    rd_scale = as_float(rd_scale, "rd_scale", positive=True)
    qw_scale = as_float(qw_scale, "qw_scale", positive=True)
    qx_rate_std = as_float(qx_rate_std, "qx_rate_std", nonnegative=True)
    Qx = None
    if qx_rate_std > 0:
        q = np.zeros(14)
        q[[IDX["P"], IDX["Q"], IDX["R"]]] = float(qx_rate_std) ** 2
        Qx = np.diag(q)
    return Weights(Ru=10.0 * np.eye(4), Rd=1e3 * float(rd_scale) * np.eye(6),
                   Q2=np.diag([1e5, 1e4, 1e4, 1e6]),
                   Qw=float(qw_scale) * (WIND_BOUND / 3.0) ** 2 * np.eye(3), Qv=np.eye(14), Qx=Qx)


def _steps(duration, dt):
    """Steps ``round(duration / dt)`` of a run of ``duration`` seconds sampled every ``dt``."""
    return int(round(as_float(duration, "duration", positive=True)
                     / as_float(dt, "dt", positive=True)))


def spiral_reference(duration=60.0, dt=TS, u=SPIRAL["u"], psi_rate=SPIRAL["psi_rate"],
                     z_rate=SPIRAL["z_rate"]):
    """The four references ``[u, v, psi, Z]`` of the ascending spiral.

    Parameters
    ----------
    duration : float
        Length in s; ``N = round(duration / dt)`` steps.
    dt : float
        Sample time in s.
    u : float
        Constant forward speed (m/s); ``v = 0``.
    psi_rate : float
        Yaw ramp (rad/s), from 0.
    z_rate : float
        Vertical ramp (m/s, NED: negative climbs), from 0.

    Returns
    -------
    (N+1, 4) ndarray
        Rows ``r_0 .. r_N`` at ``t_k = k dt``.
    """
    N = _steps(duration, dt)
    t = np.arange(N + 1) * dt
    return np.column_stack([np.full(N + 1, float(u)), np.zeros(N + 1), psi_rate * t, z_rate * t])


@functools.lru_cache(maxsize=4)
def linear_plant(Ts=TS):
    """The sampled linear quadrotor (cached: designs of a study share it)."""
    return quadrotor(Ts)


def design_quadrotor(weights=None, estimator="plant", **design_kwargs):
    """The minimax tracking design for the sampled quadrotor.

    Parameters
    ----------
    weights : Weights, optional
        Default :func:`paper_weights` ``()``.
    estimator : {"plant", "stabilized"}
        Filter designed on ``[[A, G], [0, I]]`` (default, ERRATA E8) or on the paper's
        literal ``[[phi, G], [0, I]]``.
    **design_kwargs
        Passed to :func:`minimax_track.design` (``marginal`` defaults to ``"allow"``: u and
        v are not detectable, ERRATA E11). ``plant=`` may replace the default plant.

    Returns
    -------
    Design
    """
    plant = design_kwargs.pop("plant", None) or linear_plant()
    design_kwargs.setdefault("marginal", "allow")
    return design(plant, paper_weights() if weights is None else weights,
                  estimator=estimator, **design_kwargs)
