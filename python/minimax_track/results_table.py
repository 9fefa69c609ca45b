"""Simulation results as pandas DataFrames (``SimulationResult.to_pandas``,
``MonteCarloResult.to_pandas``).

Layout (wide, one row per sample): the index is the time ``t`` in seconds (the step ``k``
when the plant has no ``dt``); a column per channel, named ``<signal>:<channel>`` from the
plant's names (``"x:u"``, ``"e:Z"``, ``"u:d_asc"``; see :mod:`.signal_labels`). Flat string
names, as python-control's ``TimeResponseData.to_pandas`` has, survive CSV and Parquet and
read as legends; ``df.filter(regex="^e:")`` selects a signal. ``df.attrs["units"]`` maps
each column to its unit (``""``: none), ``df.attrs["time_unit"]`` is ``"s"`` or
``"step"``.

Alignment: row k holds every signal at step k. ``x``, ``yr``, ``r`` and ``e`` have N+1
samples (k = 0..N); ``xhat``, ``dhat``, ``u``, ``y``, ``d``, ``w``, ``v`` have N (k =
0..N-1: nothing is applied at step N), so their last row is NaN.
"""

import numpy as np

from ._extras import require
from .errors import InputError, NumericalError
from .signal_labels import SIGNALS, channel_labels, check_signals

#: Signals of a single run, in column order (the N-row ones NaN-padded at k = N).
SIMULATION_SIGNALS = tuple(SIGNALS)
#: Signals a Monte Carlo run keeps with ``trajectories=True``.
MONTE_CARLO_SIGNALS = ("x", "xhat", "dhat", "u", "yr", "e")


def _columns(labels, signals, arrays):
    """Column names and units of the chosen signals."""
    cols, units = [], []
    for s in signals:
        names, unit = channel_labels(labels, s, arrays[s].shape[-1])
        cols += [f"{s}:{c}" for c in names]
        units += unit
    return cols, units


def _padded(arr, steps):
    """``arr`` (..., N or N+1, w) with N+1 rows along axis -2 (NaN in row N)."""
    if arr.shape[-2] == steps + 1:
        return arr
    pad = np.full(arr.shape[:-2] + (1, arr.shape[-1]), np.nan)
    return np.concatenate([arr, pad], axis=-2)


def _frame(pd, data, index, cols, units, time_unit):
    # The frame's shape is built from the same counts as its data; a mismatch is a bug.
    if data.shape != (len(index), len(cols)):
        raise NumericalError(f"result table: data {data.shape} for {len(index)} rows and "
                             f"{len(cols)} columns")
    df = pd.DataFrame(data, index=index, columns=cols, copy=False)
    df.columns.name = "channel"
    df.attrs["units"] = dict(zip(cols, units))
    df.attrs["time_unit"] = time_unit
    return df


def _time_index(pd, steps, dt):
    """Time in s, or the integer step k when dt is unknown; and its unit."""
    if dt:
        return pd.Index(np.arange(steps + 1) * dt, name="t"), "s"
    return pd.RangeIndex(steps + 1, name="k"), "step"


def simulation_frame(result, signals=None):
    """A :class:`~minimax_track.simulation.SimulationResult` as a DataFrame.

    Parameters
    ----------
    result : SimulationResult
    signals : None, str or sequence of str
        Of ``x, xhat, dhat, u, yr, r, e, y, d, w, v`` (default: every signal the run
        holds; ``y, d, w, v`` only with ``record_signals=True``).

    Returns
    -------
    pandas.DataFrame
        (N+1, channels), layout in the module docstring.
    """
    pd = require("pandas", what="SimulationResult.to_pandas")
    arrays = {s: getattr(result, s) for s in SIMULATION_SIGNALS}
    chosen = check_signals(signals, arrays, SIMULATION_SIGNALS, "to_pandas")
    index, time_unit = _time_index(pd, result.N, result.dt)
    cols, units = _columns(result.labels, chosen, arrays)
    data = np.hstack([_padded(np.asarray(arrays[s], float), result.N) for s in chosen])
    return _frame(pd, data, index, cols, units, time_unit)


def monte_carlo_frame(result, signals=None):
    """The trajectories of a :class:`~minimax_track.montecarlo.MonteCarloResult` as one
    DataFrame.

    Parameters
    ----------
    result : MonteCarloResult
        Of a run with ``trajectories=True``.
    signals : None, str or sequence of str
        Of ``x, xhat, dhat, u, yr, e`` (default all).

    Returns
    -------
    pandas.DataFrame
        ([D] R (N+1), channels): the index levels ``design`` (only when a list of designs
        was run), ``realisation`` (0..R-1; the seeds are ``result.seeds``) and ``t`` (or
        ``k``); columns as for a single run.
    """
    pd = require("pandas", what="MonteCarloResult.to_pandas")
    if result.e is None:
        raise InputError("MonteCarloResult.to_pandas needs the trajectories: run "
                         "monte_carlo(..., trajectories=True) (the metrics are in .rms, "
                         ".max, .steady_state)")
    arrays = {s: getattr(result, s) for s in MONTE_CARLO_SIGNALS}
    chosen = check_signals(signals, arrays, MONTE_CARLO_SIGNALS, "to_pandas")
    lead = arrays["e"].shape[:-2]  # ([D,] R)
    time, time_unit = _time_index(pd, result.N, result.dt)
    levels = ([range(lead[0])] if len(lead) == 2 else []) + [range(lead[-1]), time]
    names = (["design"] if len(lead) == 2 else []) + ["realisation", time.name]
    index = pd.MultiIndex.from_product(levels, names=names)
    cols, units = _columns(result.labels, chosen, arrays)
    data = np.concatenate(
        [_padded(np.asarray(arrays[s], float), result.N).reshape(-1, arrays[s].shape[-1])
         for s in chosen], axis=1)
    return _frame(pd, data, index, cols, units, time_unit)


__all__ = ["simulation_frame", "monte_carlo_frame"]
