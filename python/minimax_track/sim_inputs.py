"""The checked inputs of one closed-loop run, shared by :func:`~minimax_track.simulate` and
:func:`~minimax_track.monte_carlo`: the reference, disturbance and noise arrays, noise
sources, earth frame, initial states and model, as the C++ loop takes them.

Only sizes and kinds are checked here; the C++ core checks every entry (for a series it
names the offending row and column) and the shapes of the buffers it writes.
"""

import numpy as np

from . import _core
from ._convert import INT64_MAX, as_int, as_real_array, as_series, as_vector
from .errors import InputError
from .plant import core_plant
from .preview import extend_reference
from .signals import NoiseSource, core_frame, core_noise


def _model_core(model):
    """The C++ plant model of ``model`` (a bound PlantModel or a wrapper of one), or None."""
    if model is None:
        return None
    if isinstance(model, _core.PlantModel):
        return model
    inner = getattr(model, "_core", None)
    if isinstance(inner, _core.PlantModel):
        return inner
    raise InputError(f"model must be a bound PlantModel (C++), got {type(model).__name__}")


def _steps(arr, nr, N):
    """N from the reference ``arr`` (N+1 rows) or from the argument when r is a constant."""
    if N is not None:
        return as_int(N, "N", 0, INT64_MAX - 1)  # N + 1 rows must fit the core's long
    if arr.ndim == 2:
        if arr.shape[0] < 1:
            raise InputError(f"r must have N+1 >= 1 rows, got shape {arr.shape}")
        return arr.shape[0] - 1
    if arr.ndim == 1 and nr == 1 and arr.size != 1:
        if arr.size < 1:
            raise InputError("r must have N+1 >= 1 samples, got 0")
        return arr.size - 1
    raise InputError("r is a constant: give the number of steps N")


def _series(value, name, rows, cols):
    # NaN/Inf are left to the C++ core, whose message names the row and column.
    return as_series(value, name, rows, cols, check_finite=False)


def _signal(value, name, rows, cols, allow_noise):
    """``(array, C++ noise)`` of a disturbance or noise argument: a (rows, cols) series and
    no noise, or an empty (0, cols) series and the source's noise."""
    if isinstance(value, NoiseSource):
        if not allow_noise:
            raise InputError(f"{name} cannot be a noise source")
        if value.dim != cols:
            raise InputError(f"{name} noise must have dimension {cols}, got {value.dim}")
        return np.zeros((0, cols)), core_noise(value)
    if value is None:
        return np.zeros((0, cols)), core_noise(None)
    return _series(value, name, rows, cols), core_noise(None)


def _rows(arr, nr):
    """Rows of a reference series (None for a constant)."""
    if arr.ndim == 2:
        return arr.shape[0]
    if arr.ndim == 1 and nr == 1 and arr.size != 1:
        return arr.size
    return None


def _preview_reference(r, nr, N, preview, extend):
    """``(steps, r_full)``: the horizon N and the reference r_0 .. r_{N+preview}."""
    rows = _rows(r, nr)
    if preview == 0 or rows is None:  # a constant extends itself
        steps = _steps(r, nr, N)
        return steps, _series(r, "r", steps + 1 + preview, nr)
    how = ("give N + 1 + preview rows (the reference runs preview steps past the horizon), "
           "or extend='hold' / 'ramp'")
    if extend is None:
        steps = rows - 1 - preview if N is None else as_int(N, "N", 0, INT64_MAX - 1 - preview)
        if steps < 0 or rows != steps + 1 + preview:
            need = f"N + 1 + preview = {steps + 1 + preview}" if N is not None else \
                f"at least preview + 1 = {preview + 1}"
            raise InputError(f"r has {rows} rows, too {'short' if rows < steps + 1 + preview else 'long'} "
                             f"for the preview window of {preview} steps: it needs {need}; {how}")
        return steps, _series(r, "r", rows, nr)
    steps = _steps(r, nr, N)
    return steps, extend_reference(_series(r, "r", steps + 1, nr), preview, extend)


def prepare_inputs(plant, gains, r, d, w, v, x0, xhat0, model, N, d_frame, preview=0,
                   extend=None):
    """The keyword arguments of ``_core.simulate`` / ``_core.monte_carlo``, and the reference.

    Parameters
    ----------
    plant : Plant
    gains : _core.ControllerGains
        Of the (first) design; gives the size n + nd of ``xhat0``.
    r, d, w, v, x0, xhat0, model, N, d_frame
        As in :func:`minimax_track.simulate`.
    preview : int
        Rows of ``r`` past r_N for the controllers' preview windows (checked >= 0 by the
        caller).
    extend : None, "hold" or "ramp"
        None: ``r`` has N + 1 + preview rows; else it has N + 1 and is extended (see
        :func:`minimax_track.preview.extend_reference`).

    Returns
    -------
    kwargs : dict
        ``plant``, ``r`` (N+1+preview, r), ``preview``, ``d`` (N, nd) or (0, nd), ``w`` (N,
        nd) or (0, nd), ``v`` (N, nv) or (0, nv), ``w_noise``, ``v_noise``, ``d_frame``,
        ``x0`` (n,) or (0,), ``z0`` (n+nd,) or (0,), ``model`` (a C++ PlantModel or None).
    r_arr : (N+1, r) ndarray
        The reference over the horizon, r_0 .. r_N.

    Raises
    ------
    InputError
        On a wrong shape or kind, or a model of other sizes.
    """
    pc = core_plant(plant)
    pm = _model_core(model)
    n_model = pm.n if pm is not None else pc.A.shape[0]
    nr, nd, nv = pc.Cr.shape[0], pc.G.shape[1], pc.V.shape[1]
    if pm is not None and (pm.r, pm.nd) != (nr, nd):
        raise InputError(f"model has r={pm.r}, nd={pm.nd}; the plant r={nr}, nd={nd}")
    r = as_real_array(r, "r", "a numeric signal")
    if extend is not None and extend not in ("hold", "ramp"):
        raise InputError(f"extend must be None, 'hold' or 'ramp', got {extend!r}")
    steps, r_full = _preview_reference(r, nr, N, preview, extend)
    r_arr = r_full[:steps + 1] if preview else r_full
    d_arr, _ = _signal(d, "d", steps, nd, allow_noise=False)
    w_arr, w_noise = _signal(w, "w", steps, nd, allow_noise=True)
    v_arr, v_noise = _signal(v, "v", steps, nv, allow_noise=True)
    frame = core_frame(d_frame)
    na = int(gains.n + gains.nd)
    # NaN/Inf in x0 and xhat0: the C++ core refuses them ("x0 has NaN or Inf entries").
    x0v = np.zeros(0) if x0 is None else as_vector(x0, "x0", n_model)
    z0v = np.zeros(0) if xhat0 is None else as_vector(xhat0, "xhat0", na)
    kwargs = dict(plant=pc, r=r_full, preview=preview, d=d_arr, w=w_arr, v=v_arr, w_noise=w_noise,
                  v_noise=v_noise, d_frame=frame, x0=x0v, z0=z0v, model=pm)
    return kwargs, r_arr
