"""
What gamma guarantees, and what the real loop does
==================================================

gamma bounds the H-infinity norm of the game channel behind the design (ERRATA N4: the
state feedback ``phi - B Kx2`` from the weighted disturbance to the weighted error and
input). The real loop, which estimates the state and the disturbance from noisy
measurements, has its own norms. This example plots the largest singular value of both over
frequency, with the peaks that :func:`minimax_track.loop_norms` and the design's report
compute, then simulates the game's worst-case sinusoid.
"""

import matplotlib.pyplot as plt
import numpy as np

import minimax_track as mt
from minimax_track.loop_statespace import loop_channels

dt = 0.1
A = np.array([[1, dt], [0, 1]])
B = np.array([[dt**2 / 2], [dt]])
plant = mt.Plant(A, B, G=B, Cr=[[1, 0]], C=np.eye(2), H=np.zeros((2, 1)), V=np.eye(2), dt=dt)
weights = mt.Weights(Ru=[[1]], Rd=np.eye(2), Q2=[[10]], Qw=[[1e-2]], Qv=1e-3 * np.eye(2))
design = mt.design(plant, weights, gamma_margin=1.05)

# %%
# The certificate (the game channel's norm, at most gamma) and the real loop's norms.
print(f"gamma = {design.gamma:.5g}, game channel norm = {design.report['l2_gain']['value']:.5g}")
print(mt.loop_norms(design))

# %%
# sigma_max over frequency: the real loop from d to e (a channel of
# :func:`~minimax_track.loop_statespace.loop_channels`) and the game channel.
omega = np.linspace(1e-3, np.pi, 400)  # rad/sample
loop = loop_channels(plant, design, inputs=("d",), outputs=("e",))
sigma_loop = mt.sigma_max_response(loop, omega, dt=True)
wc = mt.worst_case_disturbance(design, 400, loop="state_feedback", kind="sinusoid")
sigma_game = mt.sigma_max_response(wc.channel, omega, dt=True)

fig, ax = plt.subplots(figsize=(7, 4))
ax.semilogx(omega, sigma_game, label="game channel (bounded by gamma)")
ax.semilogx(omega, sigma_loop, label="real loop, d -> e")
ax.axhline(design.gamma, color="k", ls="--", lw=1, label="gamma")
ax.set_xlabel("frequency (rad/sample)")
ax.set_ylabel("largest singular value")
ax.legend()
fig.tight_layout()

# %%
# The worst sinusoid of the game channel, simulated on it: its gain over 400 steps meets
# the norm (up to the transient).
print(f"worst sinusoid at {wc.frequency:.4g} rad/sample: gain {wc.gain:.5g}, "
      f"norm {wc.norm:.5g}")
