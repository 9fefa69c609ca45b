"""Design-like objects for the simulation tests, built without minimax_track.design.

``stand_in(plant)`` has the attributes the simulator reads (Kx, KS2, Kr, Kd, L): Kx from
dlqr, L from dlqe_filter on the augmented model [[A, G], [0, I]], [C, H], and the
steady-state gains Kr = F^-1, Kd = -F^-1 Cr (I - phi)^-1 G (square F), which give zero
steady-state error for constant r and d. ``real_design(plant)`` is minimax_track.design
with simple weights.
"""

import types

import numpy as np

from minimax_track import dlqe_filter, dlqr
from minimax_track.synthesis import Weights, design


def augmented(plant):
    """``(Aa, Ca)``: ``[[A, G], [0, I]]`` (n+nd, n+nd) and ``[C, H]`` (p, n+nd)."""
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
