"""
The quadrotor's ascending spiral (Section V)
============================================

The paper's example: the 14-state quadrotor linearised at hover and sampled at 12.5 ms
tracks the body velocities ``u = 0.5 m/s``, ``v = 0``, a yaw ramp and a climbing altitude
ramp, in a constant earth-frame wind. The same controller flies the linear model and the
nonlinear quadrotor, here with the stochastic wind. ``minimax-track quadrotor`` runs the
whole comparison (estimator variants, table, figures).
"""

import matplotlib.pyplot as plt
import numpy as np

from minimax_track.scenarios import quadrotor_spiral as qs

design = qs.design_quadrotor(qs.paper_weights())
info = qs.design_info(design)
print(f"gamma = {design.gamma:.5g} (the paper's: {qs.PAPER['gamma']}), binding condition: "
      f"{info['binding_condition']}")
for mode in design.marginal_modes:  # ERRATA E11: the filter's modes on the unit circle
    print(f"filter mode at |z| = {abs(mode['eigenvalue']):.6f}: {mode['kind']} along "
          f"{', '.join(mode['states'])}")

# %%
# Fly 60 s on the linear and on the nonlinear model, with the stochastic wind.
runs = {name: qs.run(design, duration=60.0, wind=True, nonlinear=nonlinear, seed=0)
        for name, nonlinear in (("linear", False), ("nonlinear", True))}
for name, res in runs.items():
    m = qs.scenario_metrics(res)
    print(f"{name:9s}: azimuth error {m['azimuth_ss_deg']:+.4f} deg, altitude error "
          f"{m['altitude_err_min_cm']:+.2f} .. {m['altitude_err_max_cm']:+.2f} cm, "
          f"rms u {m['rms_u_cm_s']:.2f} cm/s, rms v {m['rms_v_cm_s']:.2f} cm/s")

# %%
# The tracking errors of the four references (u, v in cm/s, yaw in degrees, Z in cm).
labels = ("u error (cm/s)", "v error (cm/s)", "yaw error (deg)", "Z error (cm)")
scales = (100.0, 100.0, 180.0 / np.pi, 100.0)
fig, axes = plt.subplots(4, 1, sharex=True, figsize=(7, 8))
for name, res in runs.items():
    for j, ax in enumerate(axes):
        ax.plot(res.t, res.e[:, j] * scales[j], lw=0.8, label=name)
for ax, label in zip(axes, labels):
    ax.set_ylabel(label)
axes[0].legend(loc="upper right")
axes[-1].set_xlabel("t (s)")
fig.tight_layout()
