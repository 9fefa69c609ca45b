"""The plant of equation (1) of the paper."""

import numpy as np

from . import _core
from ._convert import as_float, as_matrix
from .errors import InputError
from .statespace_io import plant_arguments, plant_to_statespace


#: Signal groups of the plant: size attribute and default name prefix. The state's prefix
#: is the C++ core's (Plant::state_name: "x<i>"), which its messages use for unnamed states.
SIGNAL_GROUPS = {
    "state": ("n", "x"),
    "input": ("m", "u"),
    "output": ("r", "yr"),
    "measurement": ("p", "y"),
    "disturbance": ("nd", "d"),
}


def _strings(values, arg, size):
    """``values`` as a list of ``size`` str, or InputError naming ``arg`` and both lengths."""
    if isinstance(values, (str, bytes)):
        raise InputError(f"{arg} must be a sequence of {size} strings, got the single "
                         f"string {values!r}")
    try:
        out = [str(v) for v in values]
    except TypeError:
        raise InputError(f"{arg} must be a sequence of {size} strings, got "
                         f"{type(values).__name__}") from None
    if len(out) != size:
        raise InputError(f"{arg} must have {size} entries, got {len(out)}")
    return out


def _names(values, arg, size, prefix):
    """Checked names (distinct, non-empty), or the defaults ``prefix0, prefix1, ...``."""
    if values is None:
        return [f"{prefix}{i}" for i in range(size)]
    out = _strings(values, arg, size)
    # Names become table columns and legend entries: each must say which channel it is.
    for i, name in enumerate(out):
        if not name:
            raise InputError(f"{arg}[{i}] is empty")
        if name in out[:i]:
            raise InputError(f"{arg} has {name!r} twice (entries {out.index(name)} and {i})")
    return out


def _units(values, arg, size):
    """Checked units, or ``size`` empty strings."""
    return [""] * size if values is None else _strings(values, arg, size)


class Plant:
    """Discrete-time LTI plant with deterministic and stochastic disturbance.

    Equation (1) of the paper::

        x[k+1] = A x[k] + B ut[k] + G (d[k] + w[k])
        yr[k]  = Cr x[k]
        y[k]   = C x[k] + H (d[k] + w[k]) + V v[k]

    Parameters
    ----------
    A : (n, n) array_like
    B : (n, m) array_like
    G : (n, nd) array_like, disturbance input (full column rank)
    Cr : (r, n) array_like, tracking outputs
    C : (p, n) array_like, measured outputs
    H : (p, nd) array_like, disturbance feed-through to the measurement
    V : (p, nv) array_like, measurement-noise input
    dt : float, optional
        Sample time in seconds, finite and positive (only used for time axes); None when
        unknown.
    state_names : sequence of n str, optional
        Names of the states x, used in error messages, reports, tables and plots (default
        ``x0, x1, ...``, the C++ core's names in its messages).
    input_names : sequence of m str, optional
        Names of the inputs ut (default ``u0, u1, ...``).
    output_names : sequence of r str, optional
        Names of the tracked outputs yr (default ``yr0, yr1, ...``); the reference r and the
        tracking error e share them.
    measurement_names : sequence of p str, optional
        Names of the measurements y (default ``y0, y1, ...``).
    disturbance_names : sequence of nd str, optional
        Names of the disturbances d and w (default ``d0, d1, ...``); the estimate dhat
        shares them.
    state_units, input_units, output_units, measurement_units, disturbance_units : sequence of str, optional
        Units of the same signals, as axis labels show them (``"m/s"``, ``"rad"``; default
        ``""``: none).

    Attributes
    ----------
    state_names, input_names, output_names, measurement_names, disturbance_names : list of str
        The names (defaults filled in); names within a list are distinct.
    state_units, input_units, output_units, measurement_units, disturbance_units : list of str

    Raises
    ------
    InputError
        On wrong shapes, complex, non-numeric or non-finite entries, a ``dt`` that is not a
        positive finite number, or a list of names or units of the wrong length (naming
        the argument, the expected and the given length), with repeated or empty names.

    Examples
    --------
    >>> import numpy as np
    >>> import minimax_track as mt
    >>> dt = 0.1; A = np.array([[1, dt], [0, 1]]); B = np.array([[dt**2 / 2], [dt]])
    >>> plant = mt.Plant(A, B, G=B, Cr=[[1, 0]], C=np.eye(2), H=np.zeros((2, 1)), V=np.eye(2),
    ...                  dt=dt, state_names=["position", "velocity"])
    >>> plant.n, plant.m, plant.nd, plant.r, plant.p, plant.nv
    (2, 1, 1, 1, 2, 2)
    """

    def __init__(self, A, B, G, Cr, C, H, V, dt=None, state_names=None, *, input_names=None,
                 output_names=None, measurement_names=None, disturbance_names=None,
                 state_units=None, input_units=None, output_units=None,
                 measurement_units=None, disturbance_units=None):
        core = _core.Plant()
        for name, value in zip("A B G Cr C H V".split(), (A, B, G, Cr, C, H, V)):
            setattr(core, name, as_matrix(value, name))
        dt = None if dt is None else as_float(dt, "dt", positive=True)
        core.dt = 0.0 if dt is None else dt  # 0: unspecified, for the C++ core
        core.validate()
        self._core = core
        self.dt = dt
        given = {"state": (state_names, state_units), "input": (input_names, input_units),
                 "output": (output_names, output_units),
                 "measurement": (measurement_names, measurement_units),
                 "disturbance": (disturbance_names, disturbance_units)}
        for group, (names, units) in given.items():
            size_attr, prefix = SIGNAL_GROUPS[group]
            size = getattr(self, size_attr)
            setattr(self, f"{group}_names", _names(names, f"{group}_names", size, prefix))
            setattr(self, f"{group}_units", _units(units, f"{group}_units", size))
        if state_names is not None:  # the core names the states in its messages
            core.state_names = list(self.state_names)

    def __getattr__(self, name):
        # Only reached for attributes not set in __init__ (the matrices live in the core).
        if name in ("A", "B", "G", "Cr", "C", "H", "V"):
            arr = np.array(getattr(self._core, name))
            arr.setflags(write=False)
            return arr
        raise AttributeError(name)

    @property
    def n(self):
        """Number of states."""
        return self._core.A.shape[0]

    @property
    def m(self):
        """Number of inputs."""
        return self._core.B.shape[1]

    @property
    def nd(self):
        """Number of disturbances."""
        return self._core.G.shape[1]

    @property
    def r(self):
        """Number of tracking outputs."""
        return self._core.Cr.shape[0]

    @property
    def p(self):
        """Number of measured outputs."""
        return self._core.C.shape[0]

    @property
    def nv(self):
        """Number of measurement-noise inputs."""
        return self._core.V.shape[1]

    @classmethod
    def from_statespace(cls, sys, G=None, Cr=None, H=None, V=None, dt=None, state_names=None):
        """The plant of (1) from a discrete (or, with ``dt=``, continuous: zero-order hold)
        system ``x' = A x + B u, y = C x`` such as a ``control.StateSpace``; ``G`` is
        required, ``Cr`` defaults to ``C``, ``H`` to zero, ``V`` to the identity. See
        :func:`minimax_track.statespace_io.plant_arguments`.

        Examples
        --------
        >>> import numpy as np
        >>> import minimax_track as mt
        >>> from types import SimpleNamespace
        >>> sys = SimpleNamespace(A=np.array([[1.0, 0.1], [0, 1]]), B=np.array([[0.005], [0.1]]),
        ...                       C=np.eye(2), D=np.zeros((2, 1)), dt=0.1)
        >>> mt.Plant.from_statespace(sys, G=sys.B, Cr=[[1, 0]])
        Plant(n=2, m=1, nd=1, r=1, p=2, nv=2, dt=0.1)
        """
        return cls(**plant_arguments(sys, G=G, Cr=Cr, H=H, V=V, dt=dt, state_names=state_names))

    def to_statespace(self, inputs=("u",), outputs=("y",)):
        """This plant as a discrete ``control.StateSpace`` from the input groups ``inputs``
        (of ``"u", "d", "w", "v"``) to the output groups ``outputs`` (``"y"``, ``"yr"``),
        with labelled signals. Needs python-control. See
        :func:`minimax_track.statespace_io.plant_to_statespace`."""
        return plant_to_statespace(self, inputs=inputs, outputs=outputs)

    def __repr__(self):
        return (f"Plant(n={self.n}, m={self.m}, nd={self.nd}, r={self.r}, p={self.p}, "
                f"nv={self.nv}, dt={self.dt})")


def core_plant(plant):
    """The C++ plant inside ``plant``.

    Parameters
    ----------
    plant : Plant or _core.Plant
        A :class:`Plant`, or an already bound C++ plant (passed through).

    Returns
    -------
    _core.Plant

    Raises
    ------
    InputError
        When ``plant`` is neither.
    """
    core = getattr(plant, "_core", plant)
    if not isinstance(core, _core.Plant):
        raise InputError(f"plant must be a minimax_track.Plant, got {type(plant).__name__}")
    return core
