"""Closed-loop simulation of the plant of equation (1) (or another plant model) with the
runtime controller, in C++.

Time convention, for k = 0..N-1::

    y_k     = C x_k + H (d_k + w_k) + V v_k
    ut_k    = controller(y_k, r_k, r_{k+1})      (filter update, law (17), time update)
    x_{k+1} = A x_k + B ut_k + G (d_k + w_k)

``r`` has N+1 rows r_0..r_N, ``d``, ``w`` and ``v`` have N rows. With a nonlinear ``model``
the same loop runs ``y_k = h(x_k, d_k + w_k) + V v_k``, ``x_{k+1} = f(x_k, ut_k, d_k + w_k)``.

With ``preview=Np`` the controller reads ``r_{k+1} .. r_{k+1+Np}`` (:mod:`.preview`): ``r``
then runs Np rows past r_N, or ``extend`` says how to continue it.
"""

import numpy as np

from . import _core
from ._convert import as_seed
from .controller import shared_gains
from .errors import InputError
from .metrics import tracking_metrics
from .preview import as_preview
from .results_plot import plot_result
from .results_table import simulation_frame
from .signal_labels import plant_labels
from .sim_inputs import prepare_inputs


class SimulationResult:
    """Trajectories of one closed-loop run (numpy arrays).

    Attributes
    ----------
    t : (N+1,) ndarray
        Sample times ``k dt`` (``dt`` of the plant; 1 when the plant has none).
    x : (N+1, n) ndarray
        Plant state x_0..x_N (the model's state when a model was simulated).
    xhat : (N, n) ndarray
        Updated state estimate used at step k (after the measurement update).
    dhat : (N, nd) ndarray
        Updated disturbance estimate used at step k.
    u : (N, m) ndarray
        Control input ut_k.
    yr : (N+1, r) ndarray
        Tracking output yr_k, k = 0..N.
    e : (N+1, r) ndarray
        Tracking error ``yr - r``.
    r : (N+1, r) ndarray
        The reference used.
    y : (N, p) ndarray or None
        Measurement y_k, noise included (only with ``record_signals=True``).
    d : (N, nd) ndarray or None
        Deterministic disturbance d_k in the plant's frame, after an earth-frame rotation
        (only with ``record_signals=True``).
    w : (N, nd) ndarray or None
        Stochastic disturbance w_k applied, given samples plus generated noise (only with
        ``record_signals=True``).
    v : (N, nv) ndarray or None
        Measurement noise v_k applied (only with ``record_signals=True``).
    N : int
        Number of steps.
    dt : float or None
        Sample time of the plant in s; None when it has none (``t`` is then the step k).
    labels : dict
        Names and units of the plant's signal groups (:func:`.signal_labels.plant_labels`),
        naming the channels in :meth:`to_pandas` and :meth:`plot`.
    """

    def __init__(self, raw, r, n, dt, labels=None):
        z = raw["z"]
        self._z = z
        self.N = r.shape[0] - 1
        self.dt = dt if dt else None
        self.labels = labels
        self._dt = dt if dt else 1.0
        self._t = None
        self.x = raw["x"]
        self.xhat = z[:, :n]
        self.dhat = z[:, n:]
        self.u = raw["u"]
        self.yr = raw["yr"]
        self.r = r
        self.e = raw["e"]
        self.y = raw.get("y")
        self.d = raw.get("d")
        self.w = raw.get("w")
        self.v = raw.get("v")

    @property
    def t(self):
        """(N+1,) sample times (computed on first use)."""
        if self._t is None:
            self._t = np.arange(self.N + 1) * self._dt
        return self._t

    def metrics(self, window=None, steady_window=None):
        """:func:`minimax_track.metrics.tracking_metrics` of ``e``."""
        return tracking_metrics(self.e, window, steady_window)

    def to_pandas(self, signals=None):
        """The run as a DataFrame indexed by time, a column per channel (needs pandas).

        Parameters
        ----------
        signals : None, str or sequence of str
            Of ``x, xhat, dhat, u, yr, r, e, y, d, w, v`` (default: all the run holds).

        Returns
        -------
        pandas.DataFrame
            (N+1, channels): index ``t`` in s (``k`` without ``dt``), columns
            ``"<signal>:<channel>"`` named by the plant (``"e:Z"``); the N-sample signals
            (``xhat, dhat, u, y, d, w, v``) are NaN in the last row; ``df.attrs["units"]``
            maps columns to units. See :mod:`minimax_track.results_table`.

        Raises
        ------
        InputError
            An unknown signal or one not recorded.
        ImportError
            One line naming the extra when pandas is not installed.
        """
        return simulation_frame(self, signals)

    def plot(self, signals=("e",), ax=None):
        """A matplotlib figure of the chosen signals against time (needs matplotlib).

        One subplot per channel; signals of the same channels share it (``("yr", "r")``:
        each tracked output with its reference). Axes are labelled with the plant's names
        and units. Not drawn on screen (no pyplot): save it, or display it in a notebook.

        Parameters
        ----------
        signals : str or sequence of str
            Of ``x, xhat, dhat, u, yr, r, e, y, d, w, v`` (default the tracking error).
        ax : matplotlib Axes or sequence of Axes, optional
            One Axes for everything, or one per subplot; default a new figure.

        Returns
        -------
        matplotlib.figure.Figure

        Raises
        ------
        InputError
            An unknown or unrecorded signal, or a wrong number of Axes.
        ImportError
            One line naming the extra when matplotlib is not installed.
        """
        return plot_result(self, signals, ax)

    def __repr__(self):
        return (f"SimulationResult(N={self.N}, n={self.x.shape[1]}, m={self.u.shape[1]}, "
                f"r={self.yr.shape[1]})")


def simulate(plant, design, r, d=None, w=None, v=None, x0=None, xhat0=None, model=None, *,
             N=None, d_frame=None, seed=0, record_signals=False, out=None, preview=0,
             extend=None):
    """Run the closed loop of ``plant`` and ``design`` for N steps.

    Parameters
    ----------
    plant : Plant
        Plant of equation (1) (sizes n, m, nd, r, p, nv).
    design : object
        With ``Kx`` (m, n), ``KS2`` (m, r), ``Kr`` (m, r), ``Kd`` (m, nd), ``L`` (n+nd, p):
        a :class:`Design` or a stand-in.
    r : (N+1, r) array_like, or (r,) constant with ``N`` given
        Reference r_0..r_N; with ``preview=Np`` and no ``extend``, (N+1+Np, r): r_0..r_{N+Np}.
    d : (N, nd) array_like, or (nd,) constant, optional
        Deterministic disturbance (default zero); in the earth frame when ``d_frame`` is set.
    w : (N, nd) array_like, (nd,) constant, GaussianNoise or UniformNoise, optional
        Stochastic disturbance, entering state and measurement with d.
    v : (N, nv) array_like, (nv,) constant, GaussianNoise or UniformNoise, optional
        Measurement noise (enters through V).
    x0 : (n,) array_like, optional
        Initial plant state (default zero; the model's n when ``model`` is given).
    xhat0 : (n+nd,) array_like, optional
        Prior estimate of ``[x_0; d_0]`` (default zero).
    model : PlantModel, optional
        A C++ plant model (e.g. the nonlinear quadrotor) simulated instead of the linear
        plant; its m, nd, p, r must match; ``V`` of ``plant`` adds the measurement noise.
    N : int, optional
        Number of steps, needed only when ``r`` is a constant.
    d_frame : signals.EarthFrame, optional
        ``d`` is fixed in the earth frame and rotated into the body frame by the current
        state (d_k = R(x_k)' d_earth_k).
    seed : int
        Seed of the generated noise (w: stream 0, v: stream 1).
    record_signals : bool
        Also return the applied signals ``y``, ``d``, ``w``, ``v`` (more memory and time).
    out : SimulationResult, optional
        A result of an earlier run of the same sizes and N: its arrays are overwritten and
        it is returned. Repeated runs (studies, sweeps) then reuse their memory instead of
        paying for fresh pages (about a quarter of the time of a long run). Not with
        ``record_signals``. Arrays taken from ``out`` before the call change with it.
    preview : int
        Steps of preview Np >= 0 (default 0: the paper's law (17)); Np >= 1 needs a
        :class:`Design` (see :mod:`minimax_track.preview`).
    extend : None, "hold" or "ramp"
        With preview, how ``r`` (then N+1 rows) continues past r_N: ``"hold"`` repeats r_N,
        ``"ramp"`` continues its last slope. None: ``r`` already runs Np rows past r_N.

    Returns
    -------
    SimulationResult
        ``t`` (N+1,), ``x`` (N+1, n), ``xhat`` (N, n), ``dhat`` (N, nd), ``u`` (N, m),
        ``yr`` (N+1, r), ``e`` (N+1, r); ``y``, ``d``, ``w``, ``v`` with ``record_signals``;
        ``r`` (N+1, r) is r_0 .. r_N (with preview, the rows past r_N are not kept).

    Raises
    ------
    InputError
        On wrong shapes, NaN/Inf, negative N, bad indices, a bad ``preview`` or ``extend``,
        or a reference too short for the preview window (naming both lengths).

    Examples
    --------
    >>> import numpy as np
    >>> import minimax_track as mt
    >>> dt = 0.1; A = np.array([[1, dt], [0, 1]]); B = np.array([[dt**2 / 2], [dt]])
    >>> plant = mt.Plant(A, B, G=B, Cr=[[1, 0]], C=np.eye(2), H=np.zeros((2, 1)), V=np.eye(2),
    ...                  dt=dt)
    >>> weights = mt.Weights(Ru=[[1]], Rd=np.eye(2), Q2=[[10]], Qw=[[1e-2]], Qv=1e-3 * np.eye(2))
    >>> design = mt.design(plant, weights, gamma_margin=1.05)
    >>> from minimax_track.signals import ramp
    >>> res = mt.simulate(plant, design, ramp([0.05], 101, dt=dt), d=[0.2])
    >>> res.x.shape, res.u.shape, res.e.shape
    ((101, 2), (100, 1), (101, 1))
    """
    Np = as_preview(preview)
    # The inputs are checked before the preview gains are built (O(Np) work).
    gains = shared_gains(plant, design)
    kwargs, r_arr = prepare_inputs(plant, gains, r, d, w, v, x0, xhat0, model, N, d_frame, Np,
                                   extend)
    if Np:
        gains = shared_gains(plant, design, Np)
    if out is not None:
        if not isinstance(out, SimulationResult):
            raise InputError(f"out must be a SimulationResult, got {type(out).__name__}")
        if record_signals:
            raise InputError("out= cannot be combined with record_signals=True")
        for name, arr in (("x", out.x), ("xhat/dhat", out._z), ("u", out.u), ("yr", out.yr),
                          ("e", out.e)):
            if not (isinstance(arr, np.ndarray) and arr.dtype == np.float64
                    and arr.flags.c_contiguous and arr.flags.writeable):
                raise InputError(f"out.{name} must be the result's own C-contiguous writable "
                                 f"float64 array (it was replaced or is a view)")
        # The C++ core checks every buffer's shape against this run (out.yr, out.e: r's).
        _core.simulate_into(gains=gains, seed=as_seed(seed), x=out.x, z=out._z, u=out.u,
                            yr=out.yr, e=out.e, **kwargs)
        out.r = r_arr
        out.labels = plant_labels(plant)
        return out
    raw = _core.simulate(gains=gains, seed=as_seed(seed), record_signals=bool(record_signals),
                         **kwargs)
    return SimulationResult(raw, r_arr, int(gains.n), getattr(plant, "dt", None),
                            plant_labels(plant))


def buffer_pool_bytes():
    """Bytes that the result buffer pool holds for reuse.

    The arrays of a :func:`simulate` result live in buffers that come back to a
    process-wide pool when numpy frees them, so that the next run of a similar length
    writes into memory that is already mapped. The pool caches at most 512 MiB (its true
    buffer sizes); it frees the least recently returned buffers to stay below that.

    Returns
    -------
    int
        Bytes in cached buffers (arrays still alive are not counted).
    """
    return int(_core.buffer_pool_bytes())


def release_buffers():
    """Free the buffers that the result buffer pool caches (see :func:`buffer_pool_bytes`),
    e.g. after a sweep of long simulations. Arrays still alive are unaffected; later runs
    allocate afresh.

    Returns
    -------
    int
        Bytes freed.
    """
    return int(_core.release_buffers())
