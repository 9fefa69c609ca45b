"""Frequency responses by numpy alone (an LU per frequency): the reference that the C++
frequency response and H-infinity norm are checked against (tests and bench_hinf)."""

import numpy as np


def dense_sigma(A, B, C, D, w):
    """sigma_max(G(e^{jw})) at each frequency of ``w`` (rad/sample), (k,) array: 0 for an
    empty G, NaN where e^{jw} I - A is exactly singular (a pole on the circle)."""
    n = A.shape[0]
    out = []
    for wk in w:
        if D.size == 0:
            out.append(0.0)
            continue
        try:
            G = C @ np.linalg.solve(np.exp(1j * wk) * np.eye(n) - A, B) + D
        except np.linalg.LinAlgError:
            out.append(np.nan)
            continue
        out.append(np.linalg.svd(G, compute_uv=False)[0])
    return np.array(out)


def dense_peak(A, B, C, D, points=4001):
    """max sigma over a grid, refined by local grids around the best point: a lower bound
    on the H-infinity norm."""
    # From 1e-4: the quadrotor loop's unseen modes at z = 1 make G(1) singular for numpy.
    w = np.linspace(1e-4, np.pi, points)
    s = dense_sigma(A, B, C, D, w)
    best = s.max()
    k = int(np.argmax(s))
    lo, hi = w[max(k - 1, 0)], w[min(k + 1, points - 1)]
    for _ in range(4):
        ww = np.linspace(lo, hi, 41)
        ss = dense_sigma(A, B, C, D, ww)
        best = max(best, ss.max())
        j = int(np.argmax(ss))
        lo, hi = ww[max(j - 1, 0)], ww[min(j + 1, 40)]
    return best
