"""Monte Carlo runs of the closed loop: many seeded noise realisations, optionally for
several designs, on C++ threads with the GIL released.

Realisation i uses the noise seed ``realisation_seed(seed, i)`` for every design (common
random numbers), so designs are compared on the same noise, ``simulate(...,
seed=realisation_seed(seed, i))`` reproduces a realisation, and the results are identical
for any number of threads.
"""

import os

import numpy as np

from . import _core
from ._convert import INT64_MAX, as_int, as_seed
from .controller import shared_gains
from .errors import InputError
from .metrics import Metrics, resolve_window
from .preview import as_preview
from .results_table import monte_carlo_frame
from .signal_labels import plant_labels
from .signals import realisation_seed
from .sim_inputs import prepare_inputs


class MonteCarloResult:
    """Stacked results. Shapes carry a leading ``(D,)`` axis only when a list of designs
    was given; R is the number of realisations.

    Attributes
    ----------
    rms, max, steady_state : ([D,] R, r) ndarray
        Tracking-error metrics per run and tracking output (see :mod:`minimax_track.metrics`).
    metrics : Metrics
        The three above with their windows.
    seeds : (R,) list of int
        Noise seed of each realisation.
    t : (N+1,) ndarray
    x : ([D,] R, N+1, n) ndarray, only with ``trajectories=True`` (else None)
    xhat : ([D,] R, N, n) ndarray
    dhat : ([D,] R, N, nd) ndarray
    u : ([D,] R, N, m) ndarray
    yr, e : ([D,] R, N+1, r) ndarray
    dt : float or None
        Sample time of the plant in s (None: none; ``t`` is then the step k).
    labels : dict
        Names and units of the plant's signal groups, for :meth:`to_pandas`.
    """

    def __init__(self, raw, lead, R, N, n, r_arr, dt, windows, seeds, labels=None):
        shape = lead + (R,)
        nr = r_arr.shape[1]
        self.rms = raw["rms"].reshape(shape + (nr,))
        self.max = raw["max"].reshape(shape + (nr,))
        self.steady_state = raw["steady_state"].reshape(shape + (nr,))
        self.metrics = Metrics(self.rms, self.max, self.steady_state, *windows)
        self.seeds = seeds
        self.N = N
        self.dt = dt if dt else None
        self.labels = labels
        self.t = np.arange(N + 1) * (dt if dt else 1.0)
        self.x = self.xhat = self.dhat = self.u = self.yr = self.e = None
        if "x" in raw:
            # Explicit widths: with N = 0 the z and u blocks are empty and -1 is ambiguous.
            self.x = raw["x"].reshape(shape + (N + 1, raw["x"].shape[1]))
            z = raw["z"].reshape(shape + (N, raw["z"].shape[1]))
            self.xhat = z[..., :n]
            self.dhat = z[..., n:]
            self.u = raw["u"].reshape(shape + (N, raw["u"].shape[1]))
            self.yr = raw["yr"].reshape(shape + (N + 1, nr))
            self.e = raw["e"].reshape(shape + (N + 1, nr))

    def to_pandas(self, signals=None):
        """The trajectories as one DataFrame (needs pandas and ``trajectories=True``).

        Parameters
        ----------
        signals : None, str or sequence of str
            Of ``x, xhat, dhat, u, yr, e`` (default all).

        Returns
        -------
        pandas.DataFrame
            Index levels ``design`` (only for a list of designs), ``realisation`` (0..R-1,
            seeds in ``self.seeds``) and ``t`` in s (``k`` without ``dt``); columns and
            NaN padding as :meth:`SimulationResult.to_pandas`.

        Raises
        ------
        InputError
            An unknown signal, or a run without ``trajectories=True``.
        ImportError
            One line naming the extra when pandas is not installed.
        """
        return monte_carlo_frame(self, signals)

    def __repr__(self):
        return f"MonteCarloResult(shape={self.rms.shape}, N={self.N}, trajectories={self.x is not None})"


#: Most worker threads: more cannot help (the work is CPU-bound) and cost a stack each;
#: past what the system grants, creating them fails, and the C++ core does not survive
#: that (std::terminate).
MAX_THREADS = 1024


def monte_carlo(plant, design, r, d=None, w=None, v=None, x0=None, xhat0=None, model=None, *,
                realisations=100, N=None, d_frame=None, seed=0, threads=None, lanes=None,
                trajectories=False, window=None, steady_window=None, preview=0, extend=None):
    """Run ``realisations`` seeded noise realisations of the closed loop (per design).

    Parameters
    ----------
    plant, r, d, w, v, x0, xhat0, model, N, d_frame
        As in :func:`minimax_track.simulation.simulate`. ``w`` and ``v`` are normally noise
        sources (GaussianNoise / UniformNoise), drawn anew for each realisation; arrays are
        shared by all realisations.
    design : object or list of objects
        A design (``Kx``, ``KS2``, ``Kr``, ``Kd``, ``L``) or a list of designs for the same
        plant; a list adds a leading axis to every result.
    realisations : int
        Number R of noise realisations (>= 1).
    seed : int
        Base seed; realisation i uses ``realisation_seed(seed, i)``.
    threads : int, optional
        Worker threads, 1 to ``MAX_THREADS`` (1024; default ``os.cpu_count()``). Results do
        not depend on it.
    lanes : int, optional
        Realisations of a design stepped in lockstep, 1 to 8, sharing the loads of the loop's
        matrices (default 4 when that leaves each thread at least 4 blocks, else 1). Results do not depend on it:
        realisation i is the same run bit for bit.
    trajectories : bool
        Keep the stacked trajectories (memory D R N (n + ...) doubles), else metrics only.
    window, steady_window : None, (start, stop) or slice
        Rows of e for RMS/max and for the steady-state error (see
        :func:`minimax_track.metrics.tracking_metrics`).
    preview : int
        Steps of preview Np of every design (see :func:`minimax_track.simulation.simulate`).
    extend : None, "hold" or "ramp"
        How ``r`` continues past r_N for the window (see :func:`~minimax_track.simulation.simulate`).

    Returns
    -------
    MonteCarloResult

    Examples
    --------
    >>> import numpy as np
    >>> import minimax_track as mt
    >>> dt = 0.1; A = np.array([[1, dt], [0, 1]]); B = np.array([[dt**2 / 2], [dt]])
    >>> plant = mt.Plant(A, B, G=B, Cr=[[1, 0]], C=np.eye(2), H=np.zeros((2, 1)), V=np.eye(2))
    >>> weights = mt.Weights(Ru=[[1]], Rd=np.eye(2), Q2=[[10]], Qw=[[1e-2]], Qv=1e-3 * np.eye(2))
    >>> design = mt.design(plant, weights, gamma_margin=1.05)
    >>> from minimax_track.signals import GaussianNoise, ramp
    >>> r = ramp([0.05], 201, dt=dt)
    >>> mc = mt.monte_carlo(plant, design, r, d=[0.2], v=GaussianNoise(1e-4 * np.eye(2)),
    ...                     realisations=8, seed=0)
    >>> mc.rms.shape  # (realisations, r)
    (8, 1)
    """
    many = isinstance(design, (list, tuple))
    designs = list(design) if many else [design]
    if not designs:
        raise InputError("design list is empty")
    Np = as_preview(preview)
    gains = [shared_gains(plant, g) for g in designs]
    # The inputs are checked before the preview gains are built (O(Np) work).
    kwargs, r_arr = prepare_inputs(plant, gains[0], r, d, w, v, x0, xhat0, model, N, d_frame,
                                   Np, extend)
    if Np:
        gains = [shared_gains(plant, g, Np) for g in designs]
    # D R tasks are counted in the core's long.
    R = as_int(realisations, "realisations", 1, INT64_MAX // len(gains))
    if threads is None:
        nthreads = min(os.cpu_count() or 1, MAX_THREADS)
    else:
        nthreads = as_int(threads, "threads", 1, MAX_THREADS)
    nlanes = 0 if lanes is None else as_int(lanes, "lanes", 1, 8)
    steps = r_arr.shape[0] - 1
    win = resolve_window(window, steps + 1)
    steady = resolve_window(steady_window, steps + 1, default="tail")
    base = as_seed(seed)
    raw = _core.monte_carlo(designs=gains, realisations=R, seed=base, threads=nthreads,
                            lanes=nlanes, trajectories=bool(trajectories), window=win, steady=steady, **kwargs)
    seeds = [realisation_seed(base, i) for i in range(R)]
    lead = (len(gains),) if many else ()
    return MonteCarloResult(raw, lead, R, steps, int(gains[0].n), r_arr,
                            getattr(plant, "dt", None), (win, steady), seeds, plant_labels(plant))
