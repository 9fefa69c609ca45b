"""
A first design: the double integrator
=====================================

Design the minimax tracker for a sampled double integrator whose position follows a ramp
while a constant disturbance acts on the input, simulate the closed loop with measurement
noise, and plot the tracking error and the disturbance estimate.
"""

import matplotlib.pyplot as plt
import numpy as np

import minimax_track as mt
from minimax_track.signals import GaussianNoise, ramp

dt = 0.1
A = np.array([[1, dt], [0, 1]])
B = np.array([[dt**2 / 2], [dt]])
plant = mt.Plant(A, B, G=B, Cr=[[1, 0]], C=np.eye(2), H=np.zeros((2, 1)), V=np.eye(2), dt=dt)
weights = mt.Weights(Ru=[[1]], Rd=np.eye(2), Q2=[[10]], Qw=[[1e-2]], Qv=1e-3 * np.eye(2))

# %%
# The six steps run in C++; 5 % above the smallest feasible gamma keeps the ramp
# feedforward KS2 moderate (see the ``gamma_margin`` argument of :func:`minimax_track.design`).
design = mt.design(plant, weights, gamma_margin=1.05)
print(design.summary())

# %%
# A ramp of 0.05 per second, a disturbance of 0.2 and noisy measurements of both states.
N = 600
r = ramp([0.05], N + 1, dt=dt)
res = mt.simulate(plant, design, r, d=[0.2], v=GaussianNoise(1e-4 * np.eye(2)), seed=1)
print(res.metrics(steady_window=(N // 2, N + 1)))

fig, (ax_e, ax_d) = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
ax_e.plot(res.t, res.e[:, 0])
ax_e.set_ylabel("tracking error e = yr - r")
ax_e.set_title("Bounded error on a ramp (Theorem 2), settled")
ax_d.plot(res.t[:-1], res.dhat[:, 0], label="estimate dhat")
ax_d.axhline(0.2, color="k", ls="--", lw=1, label="disturbance d")
ax_d.set_xlabel("t (s)")
ax_d.set_ylabel("disturbance")
ax_d.legend()
fig.tight_layout()
