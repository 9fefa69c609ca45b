"""The simulator's trajectories computed another way: ``control.forced_response`` of the
loop's state space (:func:`minimax_track.closed_loop_statespace`)."""

import numpy as np

from minimax_track._convert import as_series, as_vector
from minimax_track.loop_statespace import closed_loop_statespace
from minimax_track.plant import core_plant


def forced_response_trajectories(plant, design, r, d=None, w=None, v=None, x0=None, xhat0=None):
    """The trajectories of :func:`minimax_track.simulation.simulate` computed by
    ``control.forced_response`` of :func:`closed_loop_statespace` (arrays only, no noise
    sources). Returns a dict with ``x`` (N+1, n), ``xhat`` (N, n), ``dhat`` (N, nd),
    ``u`` (N, m), ``yr`` (N+1, r), ``y`` (N, p)."""
    import control

    pc = core_plant(plant)
    n, nd, m, nr, p, nv = (pc.A.shape[0], pc.G.shape[1], pc.B.shape[1], pc.Cr.shape[0],
                           pc.C.shape[0], pc.V.shape[1])
    r_arr = as_series(r, "r", np.asarray(r).shape[0], nr)
    N = r_arr.shape[0] - 1
    sig = [np.zeros((N + 1, k)) for k in (nd, nd, nv)]
    for arr, val, name, k in zip(sig, (d, w, v), "dwv", (nd, nd, nv)):
        if val is not None:
            arr[:N] = as_series(val, name, N, k)
    r_next = np.vstack([r_arr[1:], r_arr[-1:]])  # the last row only feeds outputs we drop
    U = np.hstack([r_next, r_arr] + sig).T
    sys = closed_loop_statespace(plant, design, dt=1)
    X0 = np.concatenate([np.zeros(n) if x0 is None else as_vector(x0, "x0", n),
                         np.zeros(n + nd) if xhat0 is None else as_vector(xhat0, "xhat0", n + nd)])
    resp = control.forced_response(sys, T=np.arange(N + 1), U=U, X0=X0)
    Y = np.asarray(resp.outputs).reshape(-1, N + 1).T
    cuts = np.cumsum([0, n, n, nd, m, nr, p])
    parts = [Y[:, cuts[i]:cuts[i + 1]] for i in range(6)]
    return {"x": parts[0], "xhat": parts[1][:N], "dhat": parts[2][:N], "u": parts[3][:N],
            "yr": parts[4], "y": parts[5][:N]}
