"""The yardstick designed with python-control alone: an LQG servo for the quadrotor.

State feedback by ``control.dlqr`` on the integrator-augmented plant, with the minimax
design's own Kalman filter (gain ``L`` on ``[x; d]``) for the state estimate::

    q_{k+1} = q_k + (Cr xhat_k - r_k)                 (sum of estimated tracking errors)
    [x; q]_{k+1} = [[A, 0], [Cr, I]] [x; q]_k + [B; 0] u_k      (the dlqr design model)
    K = [Kx, Kq] = dlqr(., ., blkdiag(Cr' Q2 Cr, Qi), Ru)
    u_k = -Kx (xhat_k - Hr r_k) - Kq q_k,    Hr = Cr' (Cr Cr')^-1  (the paper's Hr)

The filter is the controller's of :mod:`minimax_track.controller` (``z_k = zp_k + L (y_k -
Ca zp_k)``, ``zp_{k+1} = Aa z_k + Ba u_k``, ``Aa = [[A, G], [0, I]]``, ``Ba = [B; 0]``,
``Ca = [C, H]``); the servo uses ``xhat = z[:n]`` only (no disturbance cancellation: the
integrators reject constant disturbances).

The reference enters through the integrators and as the state ``Hr r_k`` fed back against
[our choice]: the cost weights ``e = Cr x - r = Cr (x - Hr r)``, and on the quadrotor
``Hr r`` is an equilibrium of the plant (``(A - I) Hr = 0``: u, v, psi, Z are integrators),
so in the coordinates ``x - Hr r`` a constant reference leaves the dlqr model unchanged,
and with the plant's integrators in psi and Z the loop tracks their ramps without a
steady-state error. (The plain law ``u = -Kx xhat - Kq q`` fights the ramps with the
feedback on psi and Z itself: measured on the spiral, a constant yaw lag of 24 deg and an
altitude lag of 15 cm.)

Integrator weight [our choice]: ``Qi = Q2 (Ts / Ti)^2`` with ``Ti = INTEGRATOR_TIME = 1 s``:
an error held for ``Ti`` seconds sums to ``(Ti / Ts) e`` and then costs in ``q`` what the
error itself costs per sample.

Simulated here with a numpy recursion on the LINEAR plant only (the earth-frame wind rotated
by the yaw, as :func:`.flight.run` with ``nonlinear=False``).
"""

import math

import numpy as np

from ..._convert import as_float, as_matrix
from ..._extras import require
from ...errors import InputError, NumericalError
from ...loop_statespace import LOOP_INPUTS
from ...signals import GaussianNoise, UniformNoise
from .problem import D_EARTH, IDX, TS, WIND_BOUND, spiral_reference

#: Integrator time constant Ti (s) of the weight ``Qi = Q2 (Ts / Ti)^2`` [our choice].
INTEGRATOR_TIME = 1.0

#: Output groups of :func:`servo_loop`: tracking error ``e = Cr x - r``, input ``u`` and
#: state estimate ``xhat``.
SERVO_OUTPUTS = ("e", "u", "xhat")

# Relative residual accepted for dlqr's Riccati solution (rounding of an 18-state DARE
# with ||S|| ~ 1e7 is ~1e-12 relative; 1e-8 flags a failed solve, not rounding).
_DARE_RTOL = 1e-8


class LqgServo:
    """Result of :func:`design_lqg_servo`.

    Attributes
    ----------
    plant : Plant
    Kx : (m, n) ndarray
        State gain on ``xhat - Hr r``.
    Hr : (n, r) ndarray
        ``Cr' (Cr Cr')^-1``.
    Kq : (m, r) ndarray
        Integrator gain.
    L : (n + nd, p) ndarray
        The filter gain (current-estimate form), as given.
    Qi : (r, r) ndarray
        Integrator weight used.
    integrator_time : float
        ``Ti`` in s.
    poles : (n + r,) ndarray
        Closed-loop poles of the state-feedback design model (from dlqr).
    riccati_residual : float
        ``||DARE(S) - S|| / ||S||`` of dlqr's solution (verified below 1e-8).
    """

    def __init__(self, plant, Kx, Kq, L, Qi, integrator_time, poles, riccati_residual):
        self.plant, self.Kx, self.Kq, self.L, self.Qi = plant, Kx, Kq, L, Qi
        self.integrator_time, self.poles = integrator_time, poles
        self.riccati_residual = riccati_residual
        n, nd = plant.n, plant.nd
        self.Aa = np.block([[plant.A, plant.G], [np.zeros((nd, n)), np.eye(nd)]])
        self.Ba = np.vstack([plant.B, np.zeros((nd, plant.m))])
        self.Ca = np.hstack([plant.C, plant.H])
        self.Hr = plant.Cr.T @ np.linalg.inv(plant.Cr @ plant.Cr.T)

    def __repr__(self):
        return (f"<LqgServo Ti={self.integrator_time:g} s, "
                f"radius {np.max(np.abs(self.poles)):.6f}>")


def integrator_augmented(plant):
    """The dlqr design model ``([[A, 0], [Cr, I]], [B; 0])``: (n + r, n + r), (n + r, m)."""
    n, r, m = plant.n, plant.r, plant.m
    Aq = np.block([[plant.A, np.zeros((n, r))], [plant.Cr, np.eye(r)]])
    return Aq, np.vstack([plant.B, np.zeros((r, m))])


def design_lqg_servo(plant, weights, L, integrator_time=INTEGRATOR_TIME):
    """Design the LQG servo by ``control.dlqr`` (see the module docstring).

    Parameters
    ----------
    plant : Plant
    weights : Weights
        ``Q2`` (r, r) and ``Ru`` (m, m) are used.
    L : (n + nd, p) array_like
        Filter gain on ``[x; d]`` (e.g. the minimax design's ``L``).
    integrator_time : float
        ``Ti`` (s, > 0) of ``Qi = Q2 (Ts / Ti)^2``.

    Returns
    -------
    LqgServo

    Raises
    ------
    InputError
        Bad ``integrator_time`` or a wrong shape of ``L``.
    NumericalError
        dlqr's solution fails its residual check or does not stabilise the design model.
    """
    control = require("control", "control", "lqg_servo")

    Ti = as_float(integrator_time, "integrator_time", positive=True)
    L = as_matrix(L, "L")
    if L.shape != (plant.n + plant.nd, plant.p):
        raise InputError(f"L must be ({plant.n + plant.nd}, {plant.p}), got {L.shape}")
    dt = plant.dt or TS
    Qi = weights.Q2 * (dt / Ti) ** 2
    Aq, Bq = integrator_augmented(plant)
    Q = np.zeros((plant.n + plant.r,) * 2)
    Q[:plant.n, :plant.n] = plant.Cr.T @ weights.Q2 @ plant.Cr
    Q[plant.n:, plant.n:] = Qi
    K, S, E = control.dlqr(Aq, Bq, Q, weights.Ru)
    K, S, E = np.asarray(K), np.asarray(S), np.asarray(E)
    # Verify what dlqr returned: its Riccati equation and the stability of the loop.
    G = weights.Ru + Bq.T @ S @ Bq
    res = np.linalg.norm(Aq.T @ S @ Aq - Aq.T @ S @ Bq @ np.linalg.solve(G, Bq.T @ S @ Aq) + Q - S)
    res /= max(np.linalg.norm(S), 1.0)
    radius = float(np.max(np.abs(np.linalg.eigvals(Aq - Bq @ K))))
    if not (res <= _DARE_RTOL and radius < 1.0):
        raise NumericalError(f"control.dlqr for the LQG servo: Riccati residual {res:.3g} "
                             f"(limit {_DARE_RTOL:g}), closed-loop spectral radius {radius:.10g}")
    K.setflags(write=False)
    return LqgServo(plant, K[:, :plant.n], K[:, plant.n:], L, Qi, Ti, E, float(res))


def servo_loop(servo, inputs=LOOP_INPUTS, outputs=("e",)):
    """The real closed loop of the servo (plant, filter, integrators, law) as ``(A, B, C, D)``.

    State ``[x; zp; q]`` (n + n + nd + r). Inputs and their order as
    :func:`minimax_track.loop_statespace.loop_channels` (``r`` level, ``dr`` increment --
    unused by the servo, a zero column block --, ``d``, ``w``, ``v``).

    Parameters
    ----------
    servo : LqgServo
    inputs : sequence of str
        Groups of :data:`~minimax_track.loop_statespace.LOOP_INPUTS`.
    outputs : sequence of str
        Groups of :data:`SERVO_OUTPUTS` (``e``: r rows, ``u``: m rows, ``xhat``: n rows).

    Returns
    -------
    A : (2n+nd+r, 2n+nd+r), B : (2n+nd+r, k), C : (l, 2n+nd+r), D : (l, k) ndarray
    """
    for name, given, known in (("inputs", inputs, LOOP_INPUTS),
                               ("outputs", outputs, SERVO_OUTPUTS)):
        bad = [g for g in given if g not in known]
        if bad or not given or isinstance(given, str):
            raise InputError(f"{name} must be a non-empty sequence of {known}, got {given!r}")
    p = servo.plant
    n, nd, r, nv, na = p.n, p.nd, p.r, p.nv, p.n + p.nd
    ns = n + na + r
    width = dict(r=r, dr=r, d=nd, w=nd, v=nv)

    def blocks(rows, **given):
        return {g: given.get(g, np.zeros((rows, width[g]))) for g in LOOP_INPUTS}

    Sx, Sz, Sq = (np.eye(ns)[sl] for sl in (slice(0, n), slice(n, n + na), slice(n + na, ns)))
    # y = C x + H (d + w) + V v
    Ys = p.C @ Sx
    Yq = blocks(p.p, d=p.H, w=p.H, v=p.V)
    # z = zp + L (y - Ca zp); xhat = z[:n]
    Zs = Sz + servo.L @ (Ys - servo.Ca @ Sz)
    Zq = {g: servo.L @ M for g, M in Yq.items()}
    Xh_s, Xh_q = Zs[:n], {g: M[:n] for g, M in Zq.items()}
    # u = -Kx (xhat - Hr r) - Kq q
    Us = -servo.Kx @ Xh_s - servo.Kq @ Sq
    Uq = {g: -servo.Kx @ M for g, M in Xh_q.items()}
    Uq["r"] = Uq["r"] + servo.Kx @ servo.Hr
    # Next state: x+ = A x + B u + G (d + w); zp+ = Aa z + Ba u; q+ = q + Cr xhat - r.
    As = np.vstack([p.A @ Sx + p.B @ Us, servo.Aa @ Zs + servo.Ba @ Us,
                    Sq + p.Cr @ Xh_s])
    Bq = {g: np.vstack([p.B @ Uq[g], servo.Aa @ Zq[g] + servo.Ba @ Uq[g], p.Cr @ Xh_q[g]])
          for g in LOOP_INPUTS}
    Bq["d"][:n] += p.G
    Bq["w"][:n] += p.G
    Bq["r"][n + na:] -= np.eye(r)
    # Outputs: e = Cr x - r, u.
    Cg = {"e": p.Cr @ Sx, "u": Us, "xhat": Xh_s}
    Dg = {"e": blocks(r, r=-np.eye(r)), "u": Uq, "xhat": Xh_q}
    B = np.hstack([Bq[g] for g in inputs])
    C = np.vstack([Cg[o] for o in outputs])
    D = np.vstack([np.hstack([Dg[o][g] for g in inputs]) for o in outputs])
    return As, B, C, D


class ServoResult:
    """A run of :func:`simulate_servo`: the arrays of a
    :class:`~minimax_track.simulation.SimulationResult` that the scenario's metrics use.

    Attributes
    ----------
    t : (N+1,), x : (N+1, n), xhat : (N, n), dhat : (N, nd) or None, u : (N, m), q : (N+1, r),
    yr : (N+1, r), r : (N+1, r), e : (N+1, r) ndarray
    """

    def __init__(self, **arrays):
        self.__dict__.update(arrays)
        self.N = self.u.shape[0]

    def __repr__(self):
        return f"ServoResult(N={self.N})"


def _signal(value, N, k, name):
    """(N, k) array from None (zeros), a constant (k,) or an (N, k) array."""
    if value is None:
        return np.zeros((N, k))
    a = np.asarray(value, dtype=float)
    if a.shape == (k,):
        return np.tile(a, (N, 1))
    if a.shape != (N, k) or not np.all(np.isfinite(a)):
        raise InputError(f"{name} must be ({k},) or ({N}, {k}) and finite, got shape {a.shape}")
    return a


def simulate_servo(servo, r, d=None, w=None, v=None, d_frame=None):
    """Step-by-step simulation of the servo's loop on the linear plant (1).

    Parameters
    ----------
    servo : LqgServo
    r : (N+1, r) array_like
        Reference ``r_0 .. r_N``.
    d : (N, nd) or (nd,) array_like, optional
        Deterministic disturbance (zero); earth-frame when ``d_frame`` is given.
    w : (N, nd) or (nd,) array_like, optional
        Stochastic disturbance samples (zero).
    v : (N, nv) or (nv,) array_like, optional
        Measurement-noise samples (zero).
    d_frame : EarthFrame, optional
        ``d`` is rotated into the body frame by the current state each step.

    Returns
    -------
    ServoResult
    """
    p = servo.plant
    r = np.atleast_2d(np.asarray(r, dtype=float))
    if r.ndim != 2 or r.shape[1] != p.r or r.shape[0] < 2 or not np.all(np.isfinite(r)):
        raise InputError(f"r must be (N+1, {p.r}) with N >= 1 and finite, got shape {r.shape}")
    N = r.shape[0] - 1
    d, w, v = _signal(d, N, p.nd, "d"), _signal(w, N, p.nd, "w"), _signal(v, N, p.nv, "v")
    A, B, G, Cr, C, H, V = (np.asarray(getattr(p, k)) for k in "A B G Cr C H V".split())
    n = p.n
    x, zp, q = np.zeros(n), np.zeros(n + p.nd), np.zeros(p.r)
    X, Z = np.empty((N + 1, n)), np.empty((N, n + p.nd))
    U, Qs = np.empty((N, p.m)), np.empty((N + 1, p.r))
    for k in range(N):
        X[k], Qs[k] = x, q
        dk = d_frame.rotate(x, d[k]) if d_frame is not None else d[k]
        y = C @ x + H @ (dk + w[k]) + V @ v[k]
        z = zp + servo.L @ (y - servo.Ca @ zp)
        xhat = z[:n]
        u = -servo.Kx @ (xhat - servo.Hr @ r[k]) - servo.Kq @ q
        Z[k], U[k] = z, u
        x = A @ x + B @ u + G @ (dk + w[k])
        zp = servo.Aa @ z + servo.Ba @ u
        q = q + Cr @ xhat - r[k]
    X[N], Qs[N] = x, q
    yr = X @ Cr.T
    dt = p.dt or 1.0
    return ServoResult(t=np.arange(N + 1) * dt, x=X, xhat=Z[:, :n], dhat=Z[:, n:], u=U, q=Qs,
                       yr=yr, r=r, e=yr - r)


def fly_servo(servo, *, duration=60.0, wind=True, wind_scale=1.0, seed=0, sensor_noise=True):
    """The spiral of :func:`.flight.run` flown by the servo on the LINEAR plant.

    The same signals as ``run(design, nonlinear=False, ...)``: the earth-frame wind
    :data:`D_EARTH` rotated by the yaw, and (with the same ``seed``) the same samples of the
    stochastic wind and the sensor noise (the simulator's streams 0 and 1). The loop runs as
    the state space of :func:`servo_loop` (tested equal to :func:`simulate_servo`), about
    ten times faster than the step-by-step recursion.

    Returns
    -------
    ServoResult
    """
    p = servo.plant
    dt = float(p.dt or TS)
    r = spiral_reference(duration, dt)
    N = r.shape[0] - 1
    wind_scale = as_float(wind_scale, "wind_scale", nonnegative=True)
    w = (UniformNoise(np.full(3, WIND_BOUND * wind_scale)).samples(N, seed, stream=0)
         if wind and wind_scale > 0 else np.zeros((N, p.nd)))
    v = (GaussianNoise(np.eye(p.nv)).samples(N, seed, stream=1) if sensor_noise
         else np.zeros((N, p.nv)))
    A, B, C, D = servo_loop(servo, outputs=SERVO_OUTPUTS)
    nr, nd = p.r, p.nd
    d_cols = slice(2 * nr, 2 * nr + nd)
    q_in = np.hstack([r[:-1], np.diff(r, axis=0), np.zeros((N, nd)), w, v])  # d: below
    # d_body = Rz(psi)' d_earth (the yaw-only EarthFrame of run(nonlinear=False)) is
    # cos(psi) d_c + sin(psi) d_s + d_z, so its input is cos(psi) b_c + sin(psi) b_s + b_z.
    dE = np.asarray(D_EARTH, dtype=float)
    d_c, d_s, d_z = (np.array([dE[0], dE[1], 0.0]), np.array([dE[1], -dE[0], 0.0]),
                     np.array([0.0, 0.0, dE[2]]))
    Bd = B[:, d_cols]
    b_c, b_s = Bd @ d_c, Bd @ d_s
    drive = q_in @ B.T + Bd @ d_z  # every input but the rotated part of d, all steps at once
    S = np.empty((N + 1, A.shape[0]))
    S[0] = 0.0
    ipsi = IDX["psi"]
    for k in range(N):
        psi = float(S[k, ipsi])
        S[k + 1] = A @ S[k] + drive[k] + math.cos(psi) * b_c + math.sin(psi) * b_s
    psi = S[:N, ipsi:ipsi + 1]
    q_in[:, d_cols] = np.cos(psi) * d_c + np.sin(psi) * d_s + d_z
    out = S[:N] @ C.T + q_in @ D.T
    n, m = p.n, p.m
    e, u, xhat = out[:, :nr], out[:, nr:nr + m], out[:, nr + m:]
    x = S[:, :n]
    yr = x @ p.Cr.T
    return ServoResult(t=np.arange(N + 1) * dt, x=x, xhat=xhat, dhat=None, u=u,
                       q=S[:, n + n + nd:], yr=yr, r=r, e=np.vstack([e, yr[N] - r[N]]))
