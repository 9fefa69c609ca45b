"""The quadrotor of the paper's Section V (model and parameters: ``shared/quadrotor.md``).

Parameters are those of KumarRobotics' kr_quadrotor_simulator (mass 0.5 kg, arm 0.17 m,
rotor speeds 1500..7500 rpm, motor time constant 0.05 s, ...); the frames, motor numbering,
input and disturbance units are our choices (the paper gives none).

Coordinates. Every function here works in DEVIATION coordinates around hover unless it
says otherwise::

    x     = [n1-n0, n2-n0, n3-n0, n4-n0, u, v, w, P, Q, R, phi, theta, psi, Z]   (14)
    delta = [d_pitch, d_roll, d_yaw, d_asc]   motor-command deviations, rad/s     (4)
    d     = body-frame specific force added to u', v', w', m/s^2                 (3)
    y     = [n1-n0 .. n4-n0, u' v' w', P Q R, phi theta psi, h = -Z]             (14)
    yr    = [u, v, psi, Z]                                                        (4)

with n0 = sqrt(m g / (4 b)) the hover rotor speed (492.2 rad/s with the defaults).
Wind constant in the earth frame enters as ``d = body_from_earth(phi, theta, psi, d_E)``.
"""

import math

import numpy as np

from .. import _core
from .._convert import INT32_MAX, as_float, as_int, as_vector
from ..errors import InputError
from ..plant import Plant

STATE_NAMES = ("n1", "n2", "n3", "n4", "u", "v", "w", "P", "Q", "R", "phi", "theta", "psi", "Z")
INPUT_NAMES = ("d_pitch", "d_roll", "d_yaw", "d_asc")
DISTURBANCE_NAMES = ("d_u", "d_v", "d_w")
OUTPUT_NAMES = ("n1", "n2", "n3", "n4", "u_dot", "v_dot", "w_dot", "P", "Q", "R",
                "phi", "theta", "psi", "h")
TRACK_NAMES = ("u", "v", "psi", "Z")
#: The measurements y (the Plant's ``measurement_names``; ``OUTPUT_NAMES`` is the older name).
MEASUREMENT_NAMES = OUTPUT_NAMES
#: SI units (quadrotor.md): rotor speeds and motor commands in rad/s, body velocities m/s,
#: body rates rad/s, Euler angles rad, Z m; the disturbance is a specific force, m/s^2.
STATE_UNITS = ("rad/s",) * 4 + ("m/s",) * 3 + ("rad/s",) * 3 + ("rad",) * 3 + ("m",)
INPUT_UNITS = ("rad/s",) * 4
DISTURBANCE_UNITS = ("m/s^2",) * 3
MEASUREMENT_UNITS = ("rad/s",) * 4 + ("m/s^2",) * 3 + ("rad/s",) * 3 + ("rad",) * 3 + ("m",)
TRACK_UNITS = ("m/s", "m/s", "rad", "m")
PARAM_NAMES = ("mass", "g", "Ix", "Iy", "Iz", "arm", "b", "k", "tau", "n_min", "n_max")

#: rad/s per rpm, for overriding the rotor range in rpm: ``n_max=8000 * RPM``.
RPM = 2.0 * math.pi / 60.0


def quadrotor_params(params=None, **overrides):
    """Quadrotor parameters, defaults of quadrotor.md with optional overrides.

    Parameters
    ----------
    params : QuadrotorParams, optional
        Start from these instead of the defaults (not modified).
    **overrides : float
        Any of ``mass`` (kg), ``g`` (m/s^2), ``Ix``, ``Iy``, ``Iz`` (kg m^2), ``arm`` (m),
        ``b`` (thrust, N/(rad/s)^2), ``k`` (drag torque, N m/(rad/s)^2), ``tau`` (s),
        ``n_min``, ``n_max`` (rotor speed range, rad/s). The hover speed ``n0`` is
        computed from them and cannot be set.

    Returns
    -------
    QuadrotorParams
        The bound C++ struct (attributes as above, plus read-only ``n0``); see
        :func:`params_dict` for a plain dict.

    Raises
    ------
    InputError
        On an unknown name, a non-numeric value, or parameters that fail validation
        (non-positive values, hover speed outside ``[n_min, n_max]``).
    """
    p = _core.QuadrotorParams()
    if params is not None:
        if not isinstance(params, _core.QuadrotorParams):
            raise InputError(f"params must be a QuadrotorParams, got {type(params).__name__}")
        for name in PARAM_NAMES:
            setattr(p, name, getattr(params, name))
    for name, value in overrides.items():
        if name not in PARAM_NAMES:
            raise InputError(f"unknown quadrotor parameter {name!r}; valid names: "
                             f"{', '.join(PARAM_NAMES)} (n0 is computed)")
        try:
            setattr(p, name, float(value))
        except (TypeError, ValueError):
            raise InputError(f"quadrotor parameter {name} must be a number, got {value!r}") from None
    p.validate()
    return p


def params_dict(params=None, **overrides):
    """The parameters as a dict (including the computed hover speed ``n0``)."""
    p = quadrotor_params(params, **overrides)
    out = {name: getattr(p, name) for name in PARAM_NAMES}
    out["n0"] = p.n0
    return out


def quadrotor(Ts=0.0125, params=None, **overrides):
    """The sampled linear quadrotor at hover, as a :class:`minimax_track.Plant`.

    ``A, B, G`` are the zero-order-hold sampling of the continuous Jacobian at ``Ts``
    (delta and d held over the sample). ``Cr`` picks ``[u, v, psi, Z]``. The accelerometer
    rows of ``C`` and ``H`` are rows of the continuous state equation (``C[acc] = Ac[u,v,w]``,
    ``H[acc] = I``), no feed-through from delta; the other rows read the states (``h = -Z``).

    ``V = diag(sigma)`` with the sensor standard deviations of quadrotor.md (rotor speed
    1 % of n0, accelerometers 0.05 m/s^2, gyros 0.01 rad/s, angles 0.5 deg, altitude
    0.01 m), so the measurement noise ``V v`` has covariance ``V V'`` when ``Qv = I``.

    Parameters
    ----------
    Ts : float
        Sample time in s (the paper's 0.0125 s = 1 / (4 * 20 rad/s)).
    params : QuadrotorParams, optional
    **overrides : float
        Parameter overrides, see :func:`quadrotor_params`.

    Returns
    -------
    Plant
        n = 14, m = 4, nd = 3, r = 4, p = 14, nv = 14, ``dt = Ts``, with the names and SI
        units of every signal (``state_names``, ``input_names``, ``output_names`` = the
        tracked ``[u, v, psi, Z]``, ``measurement_names``, ``disturbance_names`` and their
        ``*_units``). Extra attributes: ``params`` (dict), ``track_names`` (= output_names),
        ``sensor_std`` (14,).

    Raises
    ------
    InputError
        Invalid parameters or ``Ts <= 0``.
    """
    p = quadrotor_params(params, **overrides)
    core = _core.quadrotor_linear_plant(p, float(Ts))
    plant = Plant(core.A, core.B, core.G, core.Cr, core.C, core.H, core.V, dt=float(Ts),
                  state_names=STATE_NAMES, input_names=INPUT_NAMES, output_names=TRACK_NAMES,
                  measurement_names=MEASUREMENT_NAMES, disturbance_names=DISTURBANCE_NAMES,
                  state_units=STATE_UNITS, input_units=INPUT_UNITS, output_units=TRACK_UNITS,
                  measurement_units=MEASUREMENT_UNITS, disturbance_units=DISTURBANCE_UNITS)
    plant.params = params_dict(p)
    plant.track_names = list(TRACK_NAMES)
    plant.sensor_std = np.array(_core.quadrotor_sensor_std(p))
    return plant


def quadrotor_continuous(params=None, **overrides):
    """Continuous-time linearisation at hover (analytic Jacobian), deviation coordinates.

    Returns
    -------
    Ac : (14, 14) ndarray
        Eigenvalues: four at ``-1/tau`` (motors), ten at 0.
    Bc : (14, 4) ndarray
    Gc : (14, 3) ndarray
        Identity on the u, v, w rows.
    """
    J = _core.quadrotor_linearize_hover(quadrotor_params(params, **overrides))
    return np.array(J.Ac), np.array(J.Bc), np.array(J.Gc)


def _point(x, delta, d, n0, absolute):
    x = np.zeros(14) if x is None else as_vector(x, "x", 14).copy()
    if not absolute:
        x[:4] += n0
    delta = np.zeros(4) if delta is None else as_vector(delta, "delta", 4)
    d = np.zeros(3) if d is None else as_vector(d, "d", 3)
    return x, delta, d


def quadrotor_derivative(x=None, delta=None, d=None, *, absolute=False, params=None,
                         **overrides):
    """Continuous-time nonlinear dynamics x' = f(x, delta, d) of quadrotor.md.

    Parameters
    ----------
    x : (14,) array_like, optional
        State, deviation coordinates (default hover); absolute rotor speeds when
        ``absolute=True``. ``|theta| < pi/2`` (ZYX Euler singularity: NumericalError).
    delta : (4,) array_like, optional
        Motor-command deviations (default 0); commands ``n0 + MIX delta`` are saturated to
        ``[n_min, n_max]``.
    d : (3,) array_like, optional
        Body-frame disturbance (default 0).

    Returns
    -------
    (14,) ndarray
        x' (the same in both coordinate systems).
    """
    p = quadrotor_params(params, **overrides)
    xa, delta, d = _point(x, delta, d, p.n0, absolute)
    return np.array(_core.quadrotor_derivative(p, xa, delta, d))


def quadrotor_jacobian_fd(x=None, delta=None, d=None, *, h_rel=1e-6, absolute=False,
                          params=None, **overrides):
    """Central finite-difference Jacobian of :func:`quadrotor_derivative` at a point.

    Steps are ``h_rel * max(1, |value|)``. Arguments as :func:`quadrotor_derivative`.

    Returns
    -------
    Ac : (14, 14) ndarray
    Bc : (14, 4) ndarray
    Gc : (14, 3) ndarray
    """
    p = quadrotor_params(params, **overrides)
    xa, delta, d = _point(x, delta, d, p.n0, absolute)
    J = _core.quadrotor_jacobian_fd(p, xa, delta, d, float(h_rel))
    return np.array(J.Ac), np.array(J.Bc), np.array(J.Gc)


def check_jacobian(h_rel=1e-6, params=None, **overrides):
    """Largest relative mismatch between the analytic hover Jacobian and finite differences.

    Returns
    -------
    dict
        ``{"Ac": e, "Bc": e, "Gc": e}``, each ``max|FD - analytic| / max|analytic|``
        (about 1e-10 .. 1e-8 when both are right).
    """
    exact = quadrotor_continuous(params, **overrides)
    fd = quadrotor_jacobian_fd(h_rel=h_rel, params=params, **overrides)
    return {name: float(np.max(np.abs(f - e)) / max(np.max(np.abs(e)), 1e-300))
            for name, e, f in zip(("Ac", "Bc", "Gc"), exact, fd)}


def quadrotor_nonlinear(Ts=0.0125, substeps=4, params=None, **overrides):
    """The nonlinear quadrotor sampled at ``Ts``, a C++ ``PlantModel`` for the simulator.

    delta and d are held over the sample (zero-order hold); the continuous model is
    integrated by fixed-step RK4 with ``substeps`` steps per sample (default 4: the motor
    pole -20 rad/s gives ``|lambda h| = 0.0625``, RK4's relative error per sample ~1e-7).
    Deviation coordinates as in the module docstring, so it is a drop-in replacement for
    the sampled linear plant of :func:`quadrotor`.

    Returns
    -------
    QuadrotorPlant
        Methods ``step(x, ut, dw) -> x_next`` (14,), ``measure(x, dw) -> y`` (14,) (no
        noise), ``track(x) -> yr`` (4,), ``clone()``; attributes ``n, m, nd, p, r, Ts,
        substeps, n0, params``.
    """
    p = quadrotor_params(params, **overrides)
    substeps = as_int(substeps, "substeps", maximum=INT32_MAX)  # >= 1: the core checks
    return _core.QuadrotorPlant(p, float(Ts), substeps)


def rotation_body_to_earth(phi, theta, psi):
    """R_EB(phi, theta, psi): body-frame vectors to the earth frame (ZYX Euler).

    Three scalars give a (3, 3) array; three equal-length 1-D arrays give (N, 3, 3). The
    rotation is the core's (one definition, also used by the model and the earth frame).
    """
    if np.ndim(phi) == np.ndim(theta) == np.ndim(psi) == 0:
        return np.array(_core.rotation_body_to_earth(
            as_float(phi, "phi"), as_float(theta, "theta"), as_float(psi, "psi")))
    return np.asarray(_core.rotation_body_to_earth(
        as_vector(phi, "phi"), as_vector(theta, "theta"), as_vector(psi, "psi")))


def body_from_earth(phi, theta, psi, d_E):
    """An earth-frame vector in the body frame, ``R_EB(phi, theta, psi)' d_E`` (3,)."""
    return np.array(_core.body_from_earth(float(phi), float(theta), float(psi),
                                          as_vector(d_E, "d_E", 3)))
