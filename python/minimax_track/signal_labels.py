"""Names and units of the channels of a simulation's signals, taken from the plant.

Each signal of a :class:`~minimax_track.simulation.SimulationResult` is a sampled vector of
one of the plant's signal groups (:data:`~minimax_track.plant.SIGNAL_GROUPS`): the state
estimate ``xhat`` has the state's channels, the reference ``r`` and the error ``e`` have
the tracked outputs', the estimate ``dhat`` the disturbance's. Tables and plots name a
channel ``<signal>:<channel name>`` (``"e:Z"``, ``"x:u"``), as the closed loop's state
names do (:func:`~minimax_track.loop_statespace.loop_state_names`).
"""

from .errors import InputError
from .plant import SIGNAL_GROUPS

#: Signal of a result -> (plant signal group, description), in table column order. The measurement noise v has
#: no group of the plant: its channels are V's columns, v0, v1, ... without unit
#: (normalised: V v has the measurement's units).
SIGNALS = {
    "x": ("state", "state"),
    "xhat": ("state", "state estimate"),
    "dhat": ("disturbance", "disturbance estimate"),
    "u": ("input", "control input"),
    "yr": ("output", "tracked output"),
    "r": ("output", "reference"),
    "e": ("output", "tracking error"),
    "y": ("measurement", "measurement"),
    "d": ("disturbance", "deterministic disturbance"),
    "w": ("disturbance", "stochastic disturbance"),
    "v": ("noise", "measurement noise"),
}

#: Default name prefix of each group (the plant's, and v's).
_PREFIX = {**{g: prefix for g, (_, prefix) in SIGNAL_GROUPS.items()}, "noise": "v"}


def plant_labels(plant):
    """``{group: (names, units)}`` of a plant, for :func:`channel_labels`.

    Parameters
    ----------
    plant : Plant or object
        A :class:`~minimax_track.Plant`; for other objects (a bare C++ plant, a stand-in)
        the groups it does not name get the defaults.

    Returns
    -------
    dict
        The plant's own lists (not copied), or None where it has none.
    """
    out = {}
    for group in _PREFIX:
        names = list(getattr(plant, f"{group}_names", None) or []) or None
        out[group] = (names, getattr(plant, f"{group}_units", None))
    return out


def channel_labels(labels, signal, width):
    """Channel names and units of ``signal`` with ``width`` channels.

    Parameters
    ----------
    labels : dict or None
        From :func:`plant_labels` (None: defaults only).
    signal : str
        A key of :data:`SIGNALS`.
    width : int
        Its number of channels. When the plant's names have another length (a model with
        its own state simulated in place of the linear plant), the defaults are used.

    Returns
    -------
    names, units : list of str, list of str
        ``width`` each; defaults ``<prefix><i>`` (``x0``, ``yr1``, ``v2``) and ``""``.
    """
    group = SIGNALS[signal][0]
    names, units = (labels or {}).get(group, (None, None))
    if names is None or len(names) != width:
        return [f"{_PREFIX[group]}{i}" for i in range(width)], [""] * width
    units = list(units) if units is not None and len(units) == width else [""] * width
    return list(names), units


def check_signals(signals, available, default, owner):
    """``signals`` as a list of signal names held by a result.

    Parameters
    ----------
    signals : None, str or sequence of str
        None: ``default``.
    available : dict
        Signal -> array or None (None: not recorded).
    default : sequence of str
    owner : str
        The method, for messages.

    Returns
    -------
    list of str

    Raises
    ------
    InputError
        An unknown signal (listing the valid ones) or one the run did not record.
    """
    if signals is None:
        return [s for s in default if available.get(s) is not None]
    chosen = [signals] if isinstance(signals, str) else list(signals)
    if not chosen:
        raise InputError(f"{owner}: signals is empty")
    for s in chosen:
        if not isinstance(s, str) or s not in available:
            raise InputError(f"{owner}: unknown signal {s!r}; valid: {', '.join(available)}")
        if available[s] is None:
            hint = (" (simulate(..., record_signals=True) records y, d, w, v)"
                    if s in ("y", "d", "w", "v") else " (monte_carlo(..., trajectories=True))")
            raise InputError(f"{owner}: signal {s!r} was not recorded by this run{hint}")
    if len(set(chosen)) != len(chosen):
        raise InputError(f"{owner}: a signal is repeated in {chosen}")
    return chosen


def axis_label(name, unit):
    """``name [unit]``, or ``name`` without a unit."""
    return f"{name} [{unit}]" if unit else name
