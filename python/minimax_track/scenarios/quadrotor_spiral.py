"""The paper's Section V: the quadrotor's ascending spiral, reproduced and taken further.

Model and every choice the paper leaves open: ``shared/quadrotor.md``. In short:

* Plant: :func:`minimax_track.models.quadrotor` (14 states, sampled at Ts = 0.0125 s);
  the same controller also flies the nonlinear quadrotor
  (:func:`minimax_track.models.quadrotor_nonlinear`, RK4, rotor-speed saturation).
* Weights (the paper's): ``Ru = 10 I4``, ``Rd = 1e3 I6``, ``Q2 = diag(1e5, 1e4, 1e4, 1e6)``
  for ``(u, v, psi, Z)``; ``Qw = (0.02/3)^2 I3`` (3 sigma = the wind's extreme value) and
  ``Qv = I`` (``V`` holds the sensor standard deviations) [ours].
* References [ours, the paper gives no values]: ``u = 0.5 m/s``, ``v = 0``, ``psi`` ramp at
  0.2 rad/s, ``Z`` ramp at -0.1 m/s (climbing 10 cm/s), 60 s: a spiral of radius 2.5 m.
* Wind: the deterministic earth-frame ``d_E = [0.15, 0.05, -0.05]`` m/s^2 (always present),
  rotated into the body frame by the current yaw (linear model, whose attitude is small) or
  the full attitude (nonlinear model); the stochastic part ``w`` uniform on
  ``+-0.02 * wind_scale`` per component (``wind=True``). Sensor noise ``V v`` with
  ``v ~ N(0, I)`` unless ``sensor_noise=False``.

Our extension, an explicit choice: **state process noise on the body rates** for the filter,
``Qx = diag(0, .., 0, s^2, s^2, s^2 (P, Q, R), 0, ..)`` with ``s = QX_RATE_STD = 1e-3`` rad/s
per sample. Without it (the paper's weights, ``paper_weights(qx_rate_std=0)``) the filter's
limiting gain on the body rates is zero (they are "unexcited" modes at 1, ERRATA E11):
the filter then integrates its own linear model open loop for the rates and angles and
ignores the gyros, which is harmless on the linear plant (exact model, zero initial error)
but on the nonlinear plant lets the model mismatch accumulate in the attitude estimate (the
pitch estimate drifts by tens of radians in 60 s and the velocity tracking fails).
``run_all`` shows both.

Public API used by the parameter studies (issue 5): :func:`paper_weights`,
:func:`spiral_reference`, :func:`design_quadrotor`, :func:`run`, :func:`scenario_metrics`;
the whole comparison: :func:`run_all` and :func:`comparison_table`.
"""

import functools
import time
import warnings

import numpy as np

from ..design import Weights, design
from ..errors import DesignError, InputError
from ..models.quadrotor import PARAM_NAMES, quadrotor, quadrotor_nonlinear
from ..signals import EarthFrame, GaussianNoise, UniformNoise
from ..simulate import simulate

#: Sample time of the paper (s).
TS = 0.0125
#: Deterministic wind in the earth frame (NED), m/s^2 (the paper's d).
D_EARTH = (0.15, 0.05, -0.05)
#: Extreme value of the stochastic wind w per component (uniform on +-WIND_BOUND), m/s^2.
WIND_BOUND = 0.02
#: Reference of the spiral [ours]: forward speed (m/s), yaw rate (rad/s), vertical rate (m/s, NED).
SPIRAL = dict(u=0.5, psi_rate=0.2, z_rate=-0.1)
#: Filter process-noise standard deviation on the body rates P, Q, R (rad/s per sample) [ours].
QX_RATE_STD = 1e-3
#: State indices (models/quadrotor.py STATE_NAMES).
IDX = dict(u=4, v=5, w=6, P=7, Q=8, R=9, phi=10, theta=11, psi=12, Z=13)

#: The paper's reported values (Section V); ``None``: reported only qualitatively.
PAPER = dict(
    gamma=3.2825,
    azimuth_ss_deg=-0.11,
    altitude_band_cm=(-1.0, 1.0),
    velocity="u, v tracking degrades with w (not quantified)",
)

# Metric columns and their units (also the order of the tables).
_TRACK = (("u", "cm/s", 100.0), ("v", "cm/s", 100.0), ("psi", "deg", 180.0 / np.pi),
          ("Z", "cm", 100.0))


def paper_weights(rd_scale=1.0, qw_scale=1.0, qx_rate_std=QX_RATE_STD):
    """The weights of Section V (``Ru``, ``Rd``, ``Q2`` the paper's; ``Qw``, ``Qv``, ``Qx`` ours).

    Parameters
    ----------
    rd_scale : float
        Multiplies ``Rd = 1e3 I6``.
    qw_scale : float
        Multiplies ``Qw = (0.02 / 3)^2 I3`` (the filter's wind random-walk covariance).
    qx_rate_std : float
        Standard deviation (rad/s per sample) of the filter's process noise on the body
        rates P, Q, R (our extension, see the module docstring); 0 gives the paper's filter
        (``Qx`` unset).

    Returns
    -------
    Weights
    """
    for name, value in (("rd_scale", rd_scale), ("qw_scale", qw_scale)):
        if not (np.isfinite(value) and value > 0):
            raise InputError(f"{name} must be positive and finite, got {value!r}")
    if not (np.isfinite(qx_rate_std) and qx_rate_std >= 0):
        raise InputError(f"qx_rate_std must be >= 0 and finite, got {qx_rate_std!r}")
    Qx = None
    if qx_rate_std > 0:
        q = np.zeros(14)
        q[[IDX["P"], IDX["Q"], IDX["R"]]] = float(qx_rate_std) ** 2
        Qx = np.diag(q)
    return Weights(Ru=10.0 * np.eye(4), Rd=1e3 * float(rd_scale) * np.eye(6),
                   Q2=np.diag([1e5, 1e4, 1e4, 1e6]),
                   Qw=float(qw_scale) * (WIND_BOUND / 3.0) ** 2 * np.eye(3), Qv=np.eye(14), Qx=Qx)


def _steps(duration, dt):
    if not (np.isfinite(duration) and duration > 0):
        raise InputError(f"duration must be positive and finite, got {duration!r}")
    if not (np.isfinite(dt) and dt > 0):
        raise InputError(f"dt must be positive and finite, got {dt!r}")
    return int(round(duration / dt))


def spiral_reference(duration=60.0, dt=TS, u=SPIRAL["u"], psi_rate=SPIRAL["psi_rate"],
                     z_rate=SPIRAL["z_rate"]):
    """The four references ``[u, v, psi, Z]`` of the ascending spiral.

    Parameters
    ----------
    duration : float
        Length in s; ``N = round(duration / dt)`` steps.
    dt : float
        Sample time in s.
    u : float
        Constant forward speed (m/s); ``v = 0``.
    psi_rate : float
        Yaw ramp (rad/s), from 0.
    z_rate : float
        Vertical ramp (m/s, NED: negative climbs), from 0.

    Returns
    -------
    (N+1, 4) ndarray
        Rows ``r_0 .. r_N`` at ``t_k = k dt``.
    """
    N = _steps(duration, dt)
    t = np.arange(N + 1) * dt
    return np.column_stack([np.full(N + 1, float(u)), np.zeros(N + 1), psi_rate * t, z_rate * t])


@functools.lru_cache(maxsize=4)
def _plant(Ts=TS):
    return quadrotor(Ts)


def design_quadrotor(weights=None, estimator="plant", **design_kwargs):
    """The minimax tracking design for the sampled quadrotor.

    Parameters
    ----------
    weights : Weights, optional
        Default :func:`paper_weights` ``()``.
    estimator : {"plant", "stabilized"}
        Filter designed on ``[[A, G], [0, I]]`` (default, ERRATA E8) or on the paper's
        literal ``[[phi, G], [0, I]]``.
    **design_kwargs
        Passed to :func:`minimax_track.design` (``marginal`` defaults to ``"allow"``: u and
        v are not detectable, ERRATA E11). ``plant=`` may replace the default plant.

    Returns
    -------
    Design
    """
    plant = design_kwargs.pop("plant", None) or _plant()
    design_kwargs.setdefault("marginal", "allow")
    return design(plant, paper_weights() if weights is None else weights,
                  estimator=estimator, **design_kwargs)


@functools.lru_cache(maxsize=4)
def _nonlinear_model(params_items, Ts):
    return quadrotor_nonlinear(Ts, **dict(params_items))


def run(design, *, duration=60.0, wind=True, wind_scale=1.0, nonlinear=False, seed=0,
        sensor_noise=True, reference=None, record_signals=False):
    """Fly the spiral with ``design`` (closed loop, 4800 steps for 60 s, about 10 ms).

    Parameters
    ----------
    design : Design
        From :func:`design_quadrotor` (its ``plant`` is the linear model used).
    duration : float
        Seconds (ignored when ``reference`` is given).
    wind : bool
        Add the stochastic wind ``w``, uniform on ``+-0.02 * wind_scale`` (m/s^2) per
        component. The deterministic earth-frame wind :data:`D_EARTH` is always present.
    wind_scale : float
        Scales the extreme value of ``w`` (``>= 0``).
    nonlinear : bool
        Simulate the nonlinear quadrotor (same parameters and Ts as the design's plant),
        the wind rotated by the full attitude; else the linear plant, wind rotated by yaw.
    seed : int
        Noise seed (w and v use separate streams, so the sensor noise is the same with and
        without wind).
    sensor_noise : bool
        Add the measurement noise ``V v``, ``v ~ N(0, I14)``.
    reference : (N+1, 4) array_like, optional
        Default :func:`spiral_reference` ``(duration, plant.dt)``.
    record_signals : bool
        Passed to :func:`minimax_track.simulate.simulate`.

    Returns
    -------
    SimulationResult
        With an extra attribute ``scenario`` (dict: nonlinear, wind, wind_scale, seed,
        sensor_noise, duration, dt, d_earth).
    """
    plant = design.plant
    dt = float(plant.dt or TS)
    r = spiral_reference(duration, dt) if reference is None else np.asarray(reference, float)
    if not (np.isfinite(wind_scale) and wind_scale >= 0):
        raise InputError(f"wind_scale must be >= 0 and finite, got {wind_scale!r}")
    w = UniformNoise(np.full(3, WIND_BOUND * float(wind_scale))) if wind and wind_scale > 0 else None
    v = GaussianNoise(np.eye(plant.nv)) if sensor_noise else None
    if nonlinear:
        params = tuple((k, plant.params[k]) for k in PARAM_NAMES) if hasattr(plant, "params") else ()
        model = _nonlinear_model(params, dt)
        frame = EarthFrame(psi=IDX["psi"], theta=IDX["theta"], phi=IDX["phi"])
    else:
        model = None
        frame = EarthFrame(psi=IDX["psi"])
    res = simulate(plant, design, r, d=np.asarray(D_EARTH), w=w, v=v, model=model,
                   d_frame=frame, seed=seed, record_signals=record_signals)
    res.scenario = dict(nonlinear=bool(nonlinear), wind=bool(wind), wind_scale=float(wind_scale),
                        seed=int(seed), sensor_noise=bool(sensor_noise),
                        duration=float((r.shape[0] - 1) * dt), dt=dt, d_earth=list(D_EARTH))
    return res


# ----------------------------------------------------------------------------- geometry

def rotation_body_to_earth_array(phi, theta, psi):
    """``R_EB`` (ZYX Euler, body to earth) for arrays of angles: (..., 3, 3)."""
    sf, cf = np.sin(phi), np.cos(phi)
    st, ct = np.sin(theta), np.cos(theta)
    sp, cp = np.sin(psi), np.cos(psi)
    R = np.empty(np.shape(phi) + (3, 3))
    R[..., 0, 0] = ct * cp
    R[..., 0, 1] = sf * st * cp - cf * sp
    R[..., 0, 2] = cf * st * cp + sf * sp
    R[..., 1, 0] = ct * sp
    R[..., 1, 1] = sf * st * sp + cf * cp
    R[..., 1, 2] = cf * st * sp - sf * cp
    R[..., 2, 0] = -st
    R[..., 2, 1] = sf * ct
    R[..., 2, 2] = cf * ct
    return R


def _integrate(rate, dt):
    """Cumulative trapezoid from 0, same length as ``rate`` (rows)."""
    out = np.zeros_like(rate)
    out[1:] = np.cumsum(0.5 * (rate[1:] + rate[:-1]) * dt, axis=0)
    return out


def spatial_trajectory(x, dt):
    """Earth-frame position ``[X north, Y east, h altitude]`` (N+1, 3) from the states.

    Horizontal position: trapezoidal integral of the first two rows of ``R_EB [u v w]'``
    from 0 (it is not a state); altitude ``h = -Z`` (a state).

    Parameters
    ----------
    x : (N+1, 14) array_like
        Quadrotor states (deviation coordinates of models/quadrotor.py).
    dt : float
    """
    x = np.asarray(x, dtype=float)
    R = rotation_body_to_earth_array(x[:, IDX["phi"]], x[:, IDX["theta"]], x[:, IDX["psi"]])
    vel_E = np.einsum("kij,kj->ki", R, x[:, IDX["u"]:IDX["w"] + 1])
    out = np.empty((x.shape[0], 3))
    out[:, :2] = _integrate(vel_E[:, :2], dt)
    out[:, 2] = -x[:, IDX["Z"]]
    return out


def reference_trajectory(r, dt):
    """The reference spiral ``[X, Y, h]`` (N+1, 3) from the references ``[u, v, psi, Z]``
    (level flight, ``w = 0``)."""
    r = np.asarray(r, dtype=float)
    c, s = np.cos(r[:, 2]), np.sin(r[:, 2])
    vel = np.column_stack([c * r[:, 0] - s * r[:, 1], s * r[:, 0] + c * r[:, 1]])
    return np.column_stack([_integrate(vel, dt), -r[:, 3]])


# ------------------------------------------------------------------------------ metrics

def steady_window(result, fraction=0.5):
    """Rows ``[start, N+1)`` of the steady state: the last ``fraction`` of the run (default
    the second half; the transients of the spiral's start die out within about 15 s)."""
    rows = result.e.shape[0]
    return slice(min(rows - 1, int(np.floor(rows * (1.0 - fraction)))), rows)


def scenario_metrics(result, fraction=0.5):
    """The numbers of the paper's table, as a flat dict of floats.

    Steady-state quantities use the last ``fraction`` of the run (:func:`steady_window`).
    Tracking errors ``e = yr - r`` are of the TRUE plant outputs.

    Keys
    ----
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
    for j, (name, unit, scale) in enumerate(_TRACK):
        tag = f"{name}_{unit.replace('/', '_')}"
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
    return out


def estimator_dynamics(design, tol=1e-6):
    """The REAL estimation-error dynamics ``[[A, G], [0, I]] (I - L [C H])`` (ERRATA E8).

    Returns
    -------
    dict
        ``radius`` (spectral radius, from the design's report), ``radius_designed`` (of the
        model the gain was designed on), ``on_unit_circle`` (number of eigenvalues with
        ``| |lambda| - 1 | < tol``), ``outside`` (number with ``|lambda| > 1 + tol``),
        ``radius_off_circle`` (largest modulus among the others).
    """
    p = design.plant
    n, nd = p.n, p.nd
    Aa = np.block([[p.A, p.G], [np.zeros((nd, n)), np.eye(nd)]])
    Ca = np.hstack([p.C, p.H])
    mod = np.abs(np.linalg.eigvals(Aa @ (np.eye(n + nd) - design.L @ Ca)))
    on = np.abs(mod - 1.0) < tol
    rest = mod[~on & (mod <= 1.0 + tol)]
    rep = design.report
    return dict(radius=float(rep["estimator_radius"]["value"]),
                radius_designed=float(rep.get("estimator_radius_designed", rep["estimator_radius"])["value"]),
                on_unit_circle=int(on.sum()), outside=int((mod > 1.0 + tol).sum()),
                radius_off_circle=float(rest.max()) if rest.size else float("nan"))


def binding_condition(design):
    """The feasibility condition that failed just below the design's gamma (or "")."""
    below = [g for g in design.gamma_log if not g["feasible"] and g["gamma"] < design.gamma]
    return max(below, key=lambda g: g["gamma"])["failed"] if below else ""


def design_info(design):
    """A flat summary of a design: gamma, the binding condition, the filter's marginal modes
    (ERRATA E11) and the real estimator dynamics (E8)."""
    est = estimator_dynamics(design)
    return dict(
        gamma=float(design.gamma), gamma_trials=len(design.gamma_log),
        binding_condition=binding_condition(design),
        phi2_radius=float(design.report["phi2_radius"]["value"]),
        marginal_modes=[dict(eigenvalue=abs(complex(m["eigenvalue"])), kind=m["kind"],
                             states=list(m["states"])) for m in design.marginal_modes],
        estimator_radius=est["radius"], estimator_radius_designed=est["radius_designed"],
        estimator_modes_on_unit_circle=est["on_unit_circle"],
        estimator_modes_outside=est["outside"],
        estimator_radius_off_circle=est["radius_off_circle"],
        qx_rate_std=(float(np.sqrt(design.weights.Qx[IDX["P"], IDX["P"]]))
                     if design.weights.Qx is not None else 0.0),
    )


# ------------------------------------------------------------------------ the comparison

#: Designs of the comparison: key -> (label, estimator, qx_rate_std).
DESIGNS = {
    "A": ("filter on A (E8), Qx on rates [ours]", "plant", QX_RATE_STD),
    "phi": ("filter on phi (paper literal, E8), Qx on rates", "stabilized", QX_RATE_STD),
    "A_noqx": ("filter on A, Qx = 0 (paper's weights)", "plant", 0.0),
}

#: Runs of the comparison: (name, design key, nonlinear, wind, sensor noise).
RUNS = (
    ("linear", "A", False, False, True),
    ("linear+w", "A", False, True, True),
    ("nonlinear", "A", True, False, True),
    ("nonlinear+w", "A", True, True, True),
    ("phi: linear", "phi", False, False, True),
    ("phi: linear+w", "phi", False, True, True),
    ("phi: nonlinear", "phi", True, False, True),
    ("phi: nonlinear+w", "phi", True, True, True),
    ("Qx=0: linear+w", "A_noqx", False, True, True),
    ("Qx=0: nonlinear", "A_noqx", True, False, True),
    ("Qx=0: nonlinear+w", "A_noqx", True, True, True),
    ("linear, no v", "A", False, False, False),
    ("linear+w, no v", "A", False, True, False),
)


class Comparison:
    """Result of :func:`run_all`.

    Attributes
    ----------
    designs : dict
        key -> Design (keys of :data:`DESIGNS` that were used).
    design_info : dict
        key -> :func:`design_info` dict (plus ``label``, ``estimator``, ``warnings``).
    results : dict
        run name -> SimulationResult (or None when the run raised).
    metrics : dict
        run name -> :func:`scenario_metrics` dict (NaN when the run raised).
    runs : list of dict
        Run specifications: ``name``, ``design``, ``nonlinear``, ``wind``, ``sensor_noise``,
        ``error`` (message or "").
    settings : dict
        ``duration``, ``seed``, ``wind_scale``; ``timing`` (s per phase).
    """

    def __init__(self):
        self.designs, self.design_info, self.results, self.metrics = {}, {}, {}, {}
        self.runs, self.settings = [], {}

    def rows(self):
        """One flat dict per run (spec, design summary, metrics): for tables and DataFrames."""
        out = []
        for spec in self.runs:
            info = self.design_info[spec["design"]]
            out.append({"run": spec["name"], "design": spec["design"],
                        "estimator": info["estimator"], "qx_rate_std": info["qx_rate_std"],
                        "nonlinear": spec["nonlinear"], "wind": spec["wind"],
                        "sensor_noise": spec["sensor_noise"], "gamma": info["gamma"],
                        "estimator_radius": info["estimator_radius"],
                        "error": spec["error"], **self.metrics[spec["name"]]})
        return out

    def to_dict(self):
        """JSON-ready: settings, the paper's values, designs and per-run metrics."""
        paper = dict(PAPER, altitude_band_cm=list(PAPER["altitude_band_cm"]))
        return dict(settings=self.settings, paper=paper, designs=self.design_info,
                    runs=self.rows())


def _nan_metrics():
    keys = scenario_metrics(_Synthetic(np.zeros((3, 4)), np.zeros((3, 14))))
    return {k: float("nan") for k in keys}


class _Synthetic:
    """Minimal stand-in for a SimulationResult (used for the metric keys)."""

    def __init__(self, e, x, dt=TS):
        self.e = e
        self.r = np.zeros_like(e)
        self.x = x
        self.xhat = x[:-1]
        self.t = np.arange(e.shape[0]) * dt


def run_all(*, duration=60.0, seed=0, wind_scale=1.0, nonlinear=True, variants=True,
            progress=None):
    """The whole comparison of Section V and beyond (:data:`RUNS`).

    Parameters
    ----------
    duration : float
        Seconds per run.
    seed : int
        Noise seed, the same for every run (common random numbers).
    wind_scale : float
        Scale of the stochastic wind in the ``+w`` runs.
    nonlinear : bool
        Include the runs on the nonlinear quadrotor.
    variants : bool
        Include the estimator and Qx variants and the runs without sensor noise (else only
        the main four runs).
    progress : callable, optional
        Called with one line of text per step (e.g. ``lambda s: print(s, file=sys.stderr)``).

    Returns
    -------
    Comparison
    """
    say = progress or (lambda s: None)
    comp = Comparison()
    runs = [r for r in RUNS if (nonlinear or not r[2]) and (variants or r[1] == "A" and r[4])]
    timing = dict(design=0.0, simulate=0.0, metrics=0.0)
    total = len({r[1] for r in runs}) + len(runs)
    step = 0
    for key in dict.fromkeys(r[1] for r in runs):
        label, estimator, qx = DESIGNS[key]
        step += 1
        t0 = time.perf_counter()
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            d = design_quadrotor(paper_weights(qx_rate_std=qx), estimator=estimator)
        timing["design"] += time.perf_counter() - t0
        comp.designs[key] = d
        info = design_info(d)
        info.update(label=label, estimator=estimator, warnings=[str(c.message) for c in caught])
        comp.design_info[key] = info
        say(f"[{step}/{total}] design {key!r} ({label}): gamma = {d.gamma:.6g}, "
            f"estimator radius {info['estimator_radius']:.6g} ({time.perf_counter() - t0:.2f} s)")
    for name, key, nl, wind, sensor in runs:
        step += 1
        t0 = time.perf_counter()
        err = ""
        try:
            res = run(comp.designs[key], duration=duration, wind=wind, wind_scale=wind_scale,
                      nonlinear=nl, seed=seed, sensor_noise=sensor)
        except DesignError as exc:  # e.g. the nonlinear model leaving its domain
            res, err = None, f"{type(exc).__name__}: {exc}"
        t1 = time.perf_counter()
        timing["simulate"] += t1 - t0
        comp.results[name] = res
        comp.metrics[name] = scenario_metrics(res) if res is not None else _nan_metrics()
        timing["metrics"] += time.perf_counter() - t1
        comp.runs.append(dict(name=name, design=key, nonlinear=nl, wind=wind,
                              sensor_noise=sensor, error=err))
        m = comp.metrics[name]
        say(f"[{step}/{total}] run {name!r}: rms u {m['rms_u_cm_s']:.3g} cm/s, v "
            f"{m['rms_v_cm_s']:.3g} cm/s, psi {m['azimuth_ss_deg']:.3g} deg "
            f"({t1 - t0:.3f} s){' ' + err if err else ''}")
    comp.settings = dict(duration=float(duration), seed=int(seed), wind_scale=float(wind_scale),
                         nonlinear=bool(nonlinear), variants=bool(variants), timing=timing,
                         qx_rate_std=QX_RATE_STD, d_earth=list(D_EARTH), wind_bound=WIND_BOUND,
                         spiral=dict(SPIRAL), Ts=TS)
    return comp


# ------------------------------------------------------------------------------ tables

def _f(value, fmt="{:+.3f}"):
    return "diverged" if value is None or not np.isfinite(value) else fmt.format(value)


def comparison_table(comp):
    """The text tables: the paper's numbers beside ours, every run, and the designs."""
    lines = []
    main = [r for r in ("linear", "linear+w", "nonlinear", "nonlinear+w") if r in comp.metrics]
    M = comp.metrics
    info = comp.design_info["A"]
    width = 13
    lines.append("Section V, ascending spiral: the paper's values beside ours "
                 f"({comp.settings['duration']:g} s, seed {comp.settings['seed']}, steady state = "
                 "second half of the run)")
    lines.append("  ours: filter on A (ERRATA E8), Qx on the body rates (our choice), sensor noise on")
    head = f"{'quantity':<34}{'paper':>{width}}" + "".join(f"{'ours: ' + r:>{width + 6}}" for r in main)
    lines.append(head)
    lines.append("-" * len(head))

    def row(label, paper, values):
        lines.append(f"{label:<34}{paper:>{width}}" + "".join(f"{v:>{width + 6}}" for v in values))

    row("gamma", f"{PAPER['gamma']:.4f}", [f"{info['gamma']:.4f}"] * len(main))
    row("binding condition at gamma", "phi2 (impl.)", [info["binding_condition"]] * len(main))
    row("azimuth error, steady (deg)", f"{PAPER['azimuth_ss_deg']:+.2f}",
        [_f(M[r]["azimuth_ss_deg"], "{:+.4f}") for r in main])
    row("altitude error band (cm)", "-1 .. +1",
        [_f(M[r]["altitude_err_min_cm"], "{:+.2f}") + ".." + _f(M[r]["altitude_err_max_cm"], "{:+.2f}")
         for r in main])
    def col(key, fmt="{:.3f}"):
        return [_f(M[r][key], fmt) for r in main]

    for name in ("u", "v"):
        row(f"{name} error rms, steady (cm/s)", "w: worse", col(f"rms_{name}_cm_s"))
        row(f"{name} error max, steady (cm/s)", "w: worse", col(f"max_{name}_cm_s"))
        row(f"{name} estimation error rms (cm/s)", "-", col(f"est_rms_{name}_cm_s"))
    row("horizontal deviation max (m)", "-", [_f(M[r]["horizontal_dev_max_m"], "{:.3f}") for r in main])
    lines.append("  paper: gamma 3.2825 from its (unknown) parameters; ours differs because the model "
                 "parameters differ (quadrotor.md).")
    lines.append("")

    lines.append("Designs (gamma: bisection on MDARE, P >= 0, Hessian, phi2 stable):")
    for key, d in comp.design_info.items():
        modes = ", ".join(f"{m['kind']}:{'/'.join(m['states'])}" for m in d["marginal_modes"]) or "none"
        lines.append(f"  {key:<7} {d['label']}")
        lines.append(f"          gamma {d['gamma']:.6g} (binding: {d['binding_condition'] or '-'}); "
                     f"filter marginal modes: {modes}")
        lines.append(f"          real estimator error dynamics: spectral radius "
                     f"{d['estimator_radius']:.10f}, "
                     f"{d['estimator_modes_on_unit_circle']} modes on |z| = 1, "
                     f"{d['estimator_modes_outside']} outside, largest other modulus "
                     f"{d['estimator_radius_off_circle']:.4f}; designed-on model: "
                     f"{d['estimator_radius_designed']:.6f}")
    lines.append("")

    cols = [("azimuth_ss_deg", "psi ss", "{:+.4f}"), ("altitude_err_min_cm", "h min", "{:+.2f}"),
            ("altitude_err_max_cm", "h max", "{:+.2f}"), ("rms_u_cm_s", "u rms", "{:.3f}"),
            ("max_u_cm_s", "u max", "{:.3f}"), ("rms_v_cm_s", "v rms", "{:.3f}"),
            ("max_v_cm_s", "v max", "{:.3f}"), ("est_rms_u_cm_s", "uhat err", "{:.3f}"),
            ("est_rms_v_cm_s", "vhat err", "{:.3f}"), ("horizontal_dev_max_m", "dev m", "{:.3f}")]
    lines.append("Every run (steady state: deg, cm, cm/s; 'dev m': max horizontal distance to the spiral):")
    head = f"{'run':<20}" + "".join(f"{c[1]:>10}" for c in cols)
    lines.append(head)
    lines.append("-" * len(head))
    for spec in comp.runs:
        m = comp.metrics[spec["name"]]
        lines.append(f"{spec['name']:<20}" + "".join(f"{_f(m[k], fmt):>10}" for k, _, fmt in cols))
    errs = [s for s in comp.runs if s["error"]]
    for s in errs:
        lines.append(f"  {s['name']}: {s['error']}")
    return "\n".join(lines)
