"""``SimulationResult.plot``: the signals of a run against time, named and with units.

The figure is a :class:`matplotlib.figure.Figure` on an Agg canvas, not a pyplot figure:
nothing opens a window or changes the global backend, and it works headless (save it with
``fig.savefig``; a notebook displays a returned figure).
"""

import numpy as np

from ._extras import require
from .errors import InputError
from .signal_labels import SIGNALS, axis_label, channel_labels, check_signals

_WHAT = "SimulationResult.plot"
#: Inches: figure width, height per subplot, and the time axis' margin.
_WIDTH, _ROW, _MARGIN = 7.0, 1.7, 0.6


def _panels(result, signals):
    """Subplots as ``[(title, unit, [(signal, series)])]``: one per channel of a plant
    group, in order of appearance, the chosen signals of that group overlaid."""
    panels = {}
    for s in signals:
        arr = np.asarray(getattr(result, s), float)
        names, units = channel_labels(result.labels, s, arr.shape[1])
        for j, (name, unit) in enumerate(zip(names, units)):
            key = (SIGNALS[s][0], name)
            panels.setdefault(key, (name, unit, []))[2].append((s, arr[:, j]))
    return list(panels.values())


def _axes(ax, count):
    """(figure, list of count Axes, shared): a new figure, or the Axes given."""
    if ax is None:
        canvas = require("matplotlib.backends.backend_agg", "plot", _WHAT).FigureCanvasAgg
        fig = require("matplotlib.figure", "plot", _WHAT).Figure(
            figsize=(_WIDTH, _MARGIN + _ROW * count), layout="constrained")
        canvas(fig)
        return fig, list(fig.subplots(count, 1, sharex=True, squeeze=False)[:, 0]), False
    if hasattr(ax, "plot"):
        return ax.figure, [ax] * count, count > 1
    axes = list(np.ravel(np.asarray(ax, dtype=object)))
    if len(axes) != count or not all(hasattr(a, "plot") for a in axes):
        raise InputError(f"{_WHAT}: ax must be one Axes or {count} Axes (one per channel), "
                         f"got {len(axes)} objects")
    return axes[0].figure, axes, False


def plot_result(result, signals=("e",), ax=None):
    """Plot ``signals`` of ``result`` against time; see ``SimulationResult.plot``.

    Parameters
    ----------
    result : SimulationResult
    signals : str or sequence of str
    ax : None, Axes or sequence of Axes

    Returns
    -------
    matplotlib.figure.Figure
    """
    arrays = {s: getattr(result, s) for s in SIGNALS}
    chosen = check_signals(("e",) if signals is None else signals, arrays, (), "plot")
    panels = _panels(result, chosen)
    fig, axes, shared = _axes(ax, len(panels))
    t = result.t
    for a, (name, unit, lines) in zip(axes, panels):
        for s, series in lines:
            if shared:  # everything in one Axes: each line says what it is
                label = axis_label(f"{s}:{name}", unit)
            else:
                label = f"{s} ({SIGNALS[s][1]})"
            # An N-sample signal (u, xhat, ...) is drawn at k = 0..N-1.
            a.plot(t[:series.shape[0]], series, lw=1.2, label=label)
        if not shared:
            # Overlaid signals are told apart by the legend: the label names the channel.
            a.set_ylabel(axis_label(name if len(lines) > 1 else f"{lines[0][0]}:{name}", unit))
            if len(lines) > 1:
                a.legend(loc="best", fontsize="small")
        a.grid(True, alpha=0.3)
    if shared:
        units = {u for _, u, _ in panels}
        axes[0].set_ylabel(axis_label("value", units.pop()) if len(units) == 1 else "value")
        axes[0].legend(loc="best", fontsize="small")
    axes[-1].set_xlabel(axis_label("t", "s") if result.dt else "step k")
    return fig
