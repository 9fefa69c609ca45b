"""Shared builders for the simulation tests (imported by the other test_simulate* /
test_monte_carlo / test_closed_loop files), plus checks of the builders themselves.

``stand_in(plant)`` is a design-like object with the attributes the simulator reads
(Kx, KS2, Kr, Kd, L), built without minimax_track.design: Kx from dlqr, L from
dlqe_filter on the augmented model [[A, G], [0, I]], [C, H], and the steady-state gains
Kr = F^-1, Kd = -F^-1 Cr (I - phi)^-1 G (square F), which give zero steady-state error
for constant r and d. ``real_design(plant)`` is minimax_track.design with simple weights.
"""

import types

import numpy as np

from conftest import random_dynamics
from minimax_track import Plant, dlqe_filter, dlqr
from minimax_track.design import Weights, design


def random_plant(seed=0, n=4, m=2, nd=2, r=2, p=4, nv=None, radius=0.9, dt=None):
    """A random plant of equation (1) with spectral radius ``radius`` and V = I (p x p)."""
    rng = np.random.default_rng(seed)
    A, B, G, Cr = random_dynamics(rng, n, m, nd, r, radius)
    C = rng.standard_normal((p, n))
    H = rng.standard_normal((p, nd))
    V = np.eye(p) if nv is None else rng.standard_normal((p, nv))
    return Plant(A, B, G, Cr, C, H, V, dt=dt)


def augmented(plant):
    n, nd = plant.n, plant.nd
    Aa = np.block([[plant.A, plant.G], [np.zeros((nd, n)), np.eye(nd)]])
    Ca = np.hstack([plant.C, plant.H])
    return Aa, Ca


def stand_in(plant, seed=1, qw=0.1, ks2_scale=0.3):
    """Design-like object (see the module docstring). KS2 is random: it only acts when the
    reference changes."""
    rng = np.random.default_rng(seed)
    n, nd, m, r = plant.n, plant.nd, plant.m, plant.r
    Kx, _, _ = dlqr(plant.A, plant.B, np.eye(n), np.eye(m))
    Aa, Ca = augmented(plant)
    Gw = np.vstack([np.zeros((n, nd)), np.eye(nd)])
    L, _, _ = dlqe_filter(Aa, Gw, Ca, qw * np.eye(nd), plant.V @ plant.V.T)
    phi = plant.A - plant.B @ Kx
    Iphi = np.linalg.inv(np.eye(n) - phi)
    F = plant.Cr @ Iphi @ plant.B
    Finv = np.linalg.inv(F) if m == r else np.linalg.pinv(F)
    Kr = Finv
    Kd = -Finv @ plant.Cr @ Iphi @ plant.G
    KS2 = ks2_scale * rng.standard_normal((m, r))
    return types.SimpleNamespace(Kx=Kx, KS2=KS2, Kr=Kr, Kd=Kd, L=L)


def real_design(plant, **weights):
    """minimax_track.design of ``plant`` with simple weights."""
    n, nd, m, r, nv = plant.n, plant.nd, plant.m, plant.r, plant.nv
    w = Weights(Ru=weights.get("Ru", np.eye(m)), Rd=weights.get("Rd", np.eye(2 * nd)),
                Q2=weights.get("Q2", 10 * np.eye(r)), Qw=weights.get("Qw", 0.1 * np.eye(nd)),
                Qv=weights.get("Qv", np.eye(nv)))
    return design(plant, w)


def test_stand_in_loop_is_stable():
    # The stand-in must give a stable closed loop, or the other tests prove nothing:
    # separation, so eig(A - B Kx) and eig(Aa (I - L Ca)) must be inside the circle.
    plant = random_plant()
    des = stand_in(plant)
    Aa, Ca = augmented(plant)
    assert max(abs(np.linalg.eigvals(plant.A - plant.B @ des.Kx))) < 1
    assert max(abs(np.linalg.eigvals(Aa @ (np.eye(plant.n + plant.nd) - des.L @ Ca)))) < 1


def test_stand_in_steady_state_gain():
    # Kr, Kd solve the steady-state equations: Cr x_ss = r for constant r and d.
    plant = random_plant()
    des = stand_in(plant)
    n = plant.n
    rng = np.random.default_rng(5)
    r, d = rng.standard_normal(plant.r), rng.standard_normal(plant.nd)
    phi = plant.A - plant.B @ des.Kx
    x = np.linalg.solve(np.eye(n) - phi, plant.B @ (des.Kr @ r + des.Kd @ d) + plant.G @ d)
    np.testing.assert_allclose(plant.Cr @ x, r, atol=1e-12)
