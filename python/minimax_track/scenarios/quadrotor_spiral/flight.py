"""Flying the spiral: one closed-loop run of a design on the linear or the nonlinear
quadrotor, with the earth-frame wind, the stochastic wind and the sensor noise."""

import functools

import numpy as np

from ..._convert import as_float
from ...models.quadrotor_model import PARAM_NAMES, quadrotor_nonlinear
from ...signals import EarthFrame, GaussianNoise, UniformNoise
from ...simulation import simulate
from .problem import D_EARTH, IDX, TS, WIND_BOUND, spiral_reference


@functools.lru_cache(maxsize=4)
def _nonlinear_model(params_items, Ts):
    return quadrotor_nonlinear(Ts, **dict(params_items))

def run(design, *, duration=60.0, wind=True, wind_scale=1.0, nonlinear=False, seed=0,
        sensor_noise=True, reference=None, record_signals=False, preview=0):
    """Fly the spiral with ``design`` (closed loop, 4800 steps for 60 s, about 10 ms).

    Parameters
    ----------
    design : Design
        From :func:`design_quadrotor` (its ``plant`` is the linear model used).
    duration : float
        Seconds (ignored when ``reference`` is given).
    wind : bool
        Add the stochastic wind ``w``, uniform on ``+-0.02 * wind_scale`` (m/s^2) per
        component. The deterministic earth-frame wind :data:`D_EARTH` is always present.
    wind_scale : float
        Scales the extreme value of ``w`` (``>= 0``).
    nonlinear : bool
        Simulate the nonlinear quadrotor (same parameters and Ts as the design's plant),
        the wind rotated by the full attitude; else the linear plant, wind rotated by yaw.
    seed : int
        Noise seed (w and v use separate streams, so the sensor noise is the same with and
        without wind).
    sensor_noise : bool
        Add the measurement noise ``V v``, ``v ~ N(0, I14)``.
    reference : (N+1, 4) array_like, optional
        Default :func:`spiral_reference` ``(duration, plant.dt)``. With ``preview=Np``,
        ``N+1+Np`` rows (the planned path runs ``Np`` steps past the flight's end).
    preview : int
        Steps of preview (:mod:`minimax_track.preview`; default 0, the paper's law). The
        default spiral is continued as the ramp it is.
    record_signals : bool
        Passed to :func:`minimax_track.simulation.simulate`.

    Returns
    -------
    SimulationResult
        With an extra attribute ``scenario`` (dict: nonlinear, wind, wind_scale, seed,
        sensor_noise, duration, dt, d_earth).
    """
    plant = design.plant
    dt = float(plant.dt or TS)
    r = spiral_reference(duration, dt) if reference is None else np.asarray(reference, float)
    wind_scale = as_float(wind_scale, "wind_scale", nonnegative=True)
    w = UniformNoise(np.full(3, WIND_BOUND * float(wind_scale))) if wind and wind_scale > 0 else None
    v = GaussianNoise(np.eye(plant.nv)) if sensor_noise else None
    if nonlinear:
        params = tuple((k, plant.params[k]) for k in PARAM_NAMES) if hasattr(plant, "params") else ()
        model = _nonlinear_model(params, dt)
        frame = EarthFrame(psi=IDX["psi"], theta=IDX["theta"], phi=IDX["phi"])
    else:
        model = None
        frame = EarthFrame(psi=IDX["psi"])
    extend = "ramp" if reference is None and preview else None
    res = simulate(plant, design, r, d=np.asarray(D_EARTH), w=w, v=v, model=model,
                   d_frame=frame, seed=seed, record_signals=record_signals, preview=preview,
                   extend=extend)
    res.scenario = dict(nonlinear=bool(nonlinear), wind=bool(wind), wind_scale=float(wind_scale),
                        seed=int(seed), sensor_noise=bool(sensor_noise),
                        duration=float((res.r.shape[0] - 1) * dt), dt=dt, d_earth=list(D_EARTH),
                        preview=int(preview))
    return res
