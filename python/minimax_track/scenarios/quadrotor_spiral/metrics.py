"""The numbers of the paper's table for one flight (:func:`scenario_metrics`), and their
names (:data:`METRIC_NAMES`)."""

import numpy as np

from .geometry import reference_trajectory, spatial_trajectory
from .problem import IDX, TS

#: Tracked outputs (the order of r): name, unit, scale from SI to the unit.
TRACKED = (("u", "cm/s", 100.0), ("v", "cm/s", 100.0), ("psi", "deg", 180.0 / np.pi),
          ("Z", "cm", 100.0))
_TAGS = tuple(f"{name}_{unit.replace('/', '_')}" for name, unit, _ in TRACKED)

#: Keys of :func:`scenario_metrics`, in its order (the columns of the tables and files).
METRIC_NAMES = (
    tuple(f"{stat}_{tag}" for tag in _TAGS for stat in ("rms", "max", "mean"))
    + ("azimuth_ss_deg", "altitude_err_min_cm", "altitude_err_max_cm",
       "all_rms_u_cm_s", "all_rms_v_cm_s", "est_rms_u_cm_s", "est_rms_v_cm_s",
       "horizontal_dev_max_m", "horizontal_dev_final_m", "finite"))


def steady_window(result, fraction=0.5):
    """Rows ``[start, N+1)`` of the steady state: the last ``fraction`` of the run (default
    the second half; the transients of the spiral's start die out within about 15 s)."""
    rows = result.e.shape[0]
    return slice(min(rows - 1, int(np.floor(rows * (1.0 - fraction)))), rows)


def scenario_metrics(result, fraction=0.5):
    """The numbers of the paper's table, as a flat dict of floats.

    Steady-state quantities use the last ``fraction`` of the run (:func:`steady_window`).
    Tracking errors ``e = yr - r`` are of the TRUE plant outputs.

    Returns
    -------
    dict of str to float
        The keys:

        ``azimuth_ss_deg``
            Mean yaw error (deg) over the steady window (the paper's "about -0.11 deg").
        ``altitude_err_min_cm``, ``altitude_err_max_cm``
            Band of the altitude error ``h - h_ref = -(Z - Z_ref)`` (cm) over the steady window
            (the paper's "within +-1 cm").
        ``rms_u_cm_s``, ``rms_v_cm_s``, ``rms_psi_deg``, ``rms_Z_cm``
            RMS tracking errors over the steady window; ``max_*`` their maximum moduli;
            ``mean_*`` their means.
        ``all_rms_u_cm_s``, ``all_rms_v_cm_s``
            RMS velocity errors over the whole run (the start's 0.5 m/s step included).
        ``est_rms_u_cm_s``, ``est_rms_v_cm_s``
            RMS of the velocity ESTIMATION errors ``uhat - u`` over the steady window (u and v
            are not measured, ERRATA E11).
        ``horizontal_dev_max_m``, ``horizontal_dev_final_m``
            Distance between the flown and the reference horizontal position (m): maximum over
            the run and at the end.
        ``finite``
            1.0 when every trajectory value is finite, else 0.0.
    """
    e = np.asarray(result.e, dtype=float)
    out = {}
    sw = steady_window(result, fraction)
    for j, (tag, (_, _, scale)) in enumerate(zip(_TAGS, TRACKED)):
        ej = e[sw, j] * scale
        out[f"rms_{tag}"] = float(np.sqrt(np.mean(ej ** 2)))
        out[f"max_{tag}"] = float(np.max(np.abs(ej)))
        out[f"mean_{tag}"] = float(np.mean(ej))
    out["azimuth_ss_deg"] = out["mean_psi_deg"]
    alt = -e[sw, 3] * 100.0
    out["altitude_err_min_cm"] = float(np.min(alt))
    out["altitude_err_max_cm"] = float(np.max(alt))
    for j, name in ((0, "u"), (1, "v")):
        out[f"all_rms_{name}_cm_s"] = float(np.sqrt(np.mean((e[:, j] * 100.0) ** 2)))
    x = np.asarray(result.x, dtype=float)
    xh = np.asarray(result.xhat, dtype=float)
    N = xh.shape[0]
    swx = slice(min(sw.start, max(N - 1, 0)), N)  # xhat_k estimates x_k, k < N
    for name in ("u", "v"):
        i = IDX[name]
        de = (xh[swx, i] - x[:N][swx, i]) * 100.0
        out[f"est_rms_{name}_cm_s"] = float(np.sqrt(np.mean(de ** 2))) if de.size else float("nan")
    finite = bool(np.all(np.isfinite(x)) and np.all(np.isfinite(e)))
    dt = float(result.t[1] - result.t[0]) if len(result.t) > 1 else TS
    if finite:
        dev = np.linalg.norm(spatial_trajectory(x, dt)[:, :2]
                             - reference_trajectory(result.r, dt)[:, :2], axis=1)
        out["horizontal_dev_max_m"] = float(np.max(dev))
        out["horizontal_dev_final_m"] = float(dev[-1])
    else:
        out["horizontal_dev_max_m"] = out["horizontal_dev_final_m"] = float("nan")
    out["finite"] = 1.0 if finite else 0.0
    return {key: out[key] for key in METRIC_NAMES}  # the documented order


def nan_metrics():
    """:func:`scenario_metrics` of a run that failed: every value NaN."""
    return {key: float("nan") for key in METRIC_NAMES}
