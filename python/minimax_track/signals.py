"""Signals for simulations: references and disturbances (constant, step, ramp, sinusoid),
seeded noise sources, and the earth-frame disturbance rotated into the body frame.

Deterministic generators return ``(rows, k)`` float arrays sampled at ``t_j = j dt``,
``j = 0..rows-1``. For :func:`minimax_track.simulation.simulate` a reference has ``N+1``
rows and a disturbance ``N`` rows.

Noise sources (:class:`GaussianNoise`, :class:`UniformNoise`) are drawn inside the C++
loop from a seeded portable generator; :meth:`GaussianNoise.samples` gives the same numbers
as an array (w uses stream 0, v stream 1).
"""

import numpy as np

from . import _core
from ._convert import INT64_MAX, as_finite_vector, as_float, as_int, as_matrix, as_seed, as_vector
from .errors import InputError


def _rows(rows):
    return as_int(rows, "rows", 0, INT64_MAX)


def _vec(value, name):
    # One value per column of the signal; complex values and strings are refused, not cut
    # to their real part or parsed.
    return as_finite_vector(value, name)


def _time(rows, dt):
    return np.arange(_rows(rows)) * as_float(dt, "dt", positive=True)


def constant(value, rows):
    """``value`` (k,) repeated: (rows, k).

    Examples
    --------
    >>> from minimax_track import signals
    >>> signals.constant([1.0, 2.0], 2)
    array([[1., 2.],
           [1., 2.]])
    """
    v = _vec(value, "value")
    return np.tile(v, (_rows(rows), 1))


def step(value, rows, at=0.0, before=0.0, dt=1.0):
    """``before`` for ``t < at``, ``value`` from ``t >= at``: (rows, k).

    Examples
    --------
    >>> from minimax_track import signals
    >>> signals.step([1.0], 4, at=1.0, dt=0.5)[:, 0]
    array([0., 0., 1., 1.])
    """
    v, b = np.broadcast_arrays(_vec(value, "value"), _vec(before, "before"))
    t = _time(rows, dt)[:, None]
    return np.where(t >= float(at), v, b).astype(float)


def ramp(slope, rows, offset=0.0, start=0.0, dt=1.0):
    """``offset + slope * max(t - start, 0)``: (rows, k).

    Examples
    --------
    >>> from minimax_track import signals
    >>> signals.ramp([1.0], 3, dt=0.5)[:, 0]  # slope per second
    array([0. , 0.5, 1. ])
    """
    s, o = np.broadcast_arrays(_vec(slope, "slope"), _vec(offset, "offset"))
    t = _time(rows, dt)[:, None]
    return o + s * np.maximum(t - float(start), 0.0)


def sinusoid(amplitude, rows, period, phase=0.0, offset=0.0, dt=1.0):
    """``offset + amplitude * sin(2 pi t / period + phase)``: (rows, k).

    Examples
    --------
    >>> from minimax_track import signals
    >>> signals.sinusoid([1.0], 3, period=4.0)[:, 0].round(12)
    array([0., 1., 0.])
    """
    a, p, ph, o = np.broadcast_arrays(_vec(amplitude, "amplitude"), _vec(period, "period"),
                                      _vec(phase, "phase"), _vec(offset, "offset"))
    if np.any(p <= 0):
        raise InputError(f"period must be positive, got {p}")
    t = _time(rows, dt)[:, None]
    return o + a * np.sin(2 * np.pi * t / p + ph)


class NoiseSource:
    """Base of the noise sources: wraps a ``_core.Noise``."""

    _core = None

    @property
    def dim(self):
        """Dimension of a sample."""
        return int(self._core.dim)

    def samples(self, rows, seed=0, stream=0):
        """``rows`` samples, (rows, dim), from the generator seeded with (seed, stream): the
        numbers the simulator adds to w (stream 0) or v (stream 1) with that seed."""
        return _core.noise_samples(self._core, _rows(rows), as_seed(seed),
                                   as_int(stream, "stream", 0, 2**64 - 1))


class GaussianNoise(NoiseSource):
    """Zero-mean Gaussian noise with covariance ``cov`` (dim, dim), symmetric positive
    semidefinite (a singular covariance is allowed). A sample is ``F n`` with
    ``F F' = cov`` from the eigendecomposition and ``n`` standard normal.

    Examples
    --------
    >>> import numpy as np
    >>> from minimax_track import GaussianNoise
    >>> GaussianNoise(np.eye(2)).samples(3, seed=1).shape  # reproducible from the seed
    (3, 2)
    """

    def __init__(self, cov):
        self.cov = as_matrix(cov, "cov")
        self._core = _core.Noise.gaussian(self.cov)

    def __repr__(self):
        return f"GaussianNoise(dim={self.dim})"


class UniformNoise(NoiseSource):
    """Independent uniform components on ``[-bound_i, bound_i]``; ``bound`` (dim,) >= 0.

    Examples
    --------
    >>> from minimax_track import UniformNoise
    >>> x = UniformNoise([0.1, 0.2]).samples(1000, seed=0)
    >>> bool((abs(x) <= [0.1, 0.2]).all())
    True
    """

    def __init__(self, bound):
        self.bound = as_vector(bound, "bound")
        self._core = _core.Noise.uniform(self.bound)

    def __repr__(self):
        return f"UniformNoise(dim={self.dim})"


def realisation_seed(seed, i):
    """The noise seed of Monte Carlo realisation ``i`` for base ``seed``: ``simulate(...,
    seed=realisation_seed(seed, i))`` reproduces that realisation.

    Examples
    --------
    >>> import minimax_track as mt
    >>> mt.realisation_seed(0, 1) == mt.realisation_seed(0, 1) != mt.realisation_seed(0, 2)
    True
    """
    return int(_core.realisation_seed(as_seed(seed), as_int(i, "i", 0, 2**64 - 1)))


class EarthFrame:
    """A disturbance given in the earth frame, rotated into the body frame by the plant's
    current attitude inside the simulation loop: ``d_body = R' d_earth`` with
    ``R = Rz(psi) Ry(theta) Rx(phi)`` (ZYX, body to earth).

    Parameters
    ----------
    psi : int
        State index of the yaw angle.
    theta, phi : int, optional
        State indices of pitch and roll; None means zero (yaw-only rotation).
    offset : int
        The rotated vector is ``d[offset:offset+3]``; other entries pass unchanged.
    """

    def __init__(self, psi, theta=None, phi=None, offset=0):
        core = _core.EarthFrame()
        core.enabled = True
        core.psi = self._index(psi, "psi")
        core.theta = -1 if theta is None else self._index(theta, "theta")
        core.phi = -1 if phi is None else self._index(phi, "phi")
        core.offset = self._index(offset, "offset")
        self._core = core
        self.psi, self.theta, self.phi, self.offset = psi, theta, phi, offset

    @staticmethod
    def _index(value, name):
        return as_int(value, name, 0, INT64_MAX)  # a state index, the core's long

    def rotate(self, x, d_earth):
        """``d_body`` (nd,) for state ``x`` (n,) and ``d_earth`` (nd,)."""
        return self._core.rotate(as_vector(x, "x"), as_vector(d_earth, "d_earth"))

    def __repr__(self):
        return f"EarthFrame(psi={self.psi}, theta={self.theta}, phi={self.phi}, offset={self.offset})"


def core_noise(source):
    """The C++ noise of ``source`` (a :class:`NoiseSource`), or the core's "no noise" for
    None."""
    return _core.Noise() if source is None else source._core


def core_frame(frame):
    """The C++ earth frame of ``frame`` (an :class:`EarthFrame`), or the core's disabled
    frame for None.

    Raises
    ------
    InputError
        When ``frame`` is neither.
    """
    if frame is None:
        return _core.EarthFrame()
    if not isinstance(frame, EarthFrame):
        raise InputError(f"d_frame must be a signals.EarthFrame, got {type(frame).__name__}")
    return frame._core
