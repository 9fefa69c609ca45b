"""Integer and float options of signals, metrics and the quadrotor model go through the
shared checks of _convert (as_int, as_seed, as_float): the wrong kind is an InputError
naming the argument, never truncated or a pybind11 TypeError."""

import numpy as np
import pytest

import minimax_track as mt
from minimax_track import signals
from minimax_track.models.quadrotor_model import quadrotor_nonlinear


@pytest.mark.parametrize("fn, match", [
    (lambda: signals.ramp([1.0], 2.5), r"^rows must be an integer, got 2.5 \(float\)$"),
    (lambda: signals.constant([1.0], True), "^rows must be an integer, got the bool True$"),
    (lambda: signals.step([1.0], 3, dt="0.1"), r"^dt must be a real number, got '0.1' \(str\)$"),
    (lambda: signals.ramp([1.0], 3, dt=np.inf), "^dt must be finite, got inf$"),
    (lambda: mt.GaussianNoise(np.eye(1)).samples(3, stream=1.5),
     r"^stream must be an integer, got 1.5 \(float\)$"),
    (lambda: mt.GaussianNoise(np.eye(1)).samples(3, stream=-1),
     r"^stream must be an integer in \[0, 2\*\*64 - 1\], got -1$"),
    (lambda: mt.GaussianNoise(np.eye(1)).samples(3, seed=2**64),
     r"^seed must be an integer in \[0, 2\*\*64 - 1\], got 18446744073709551616$"),
    (lambda: mt.realisation_seed(0, 2**64), r"^i must be an integer in \[0, 2\*\*64 - 1\]"),
    (lambda: mt.realisation_seed(0.5, 1), r"^seed must be an integer, got 0.5 \(float\)$"),
    (lambda: mt.EarthFrame(psi=1.0), r"^psi must be an integer, got 1.0 \(float\)$"),
    (lambda: mt.EarthFrame(psi=0, offset=-1), r"^offset must be an integer in \[0, 2\*\*63 - 1\]"),
    (lambda: mt.tracking_metrics(np.zeros((5, 1)), window=(0.5, 3)),
     r"^window start must be an integer, got 0.5 \(float\)$"),
    (lambda: mt.tracking_metrics(np.zeros((5, 1)), window=slice(0, 2.0)),
     r"^window stop must be an integer, got 2.0 \(float\)$"),
    (lambda: quadrotor_nonlinear(substeps=2.7), r"^substeps must be an integer, got 2.7 \(float\)$"),
    (lambda: quadrotor_nonlinear(substeps=2**40), r"^substeps must be an integer <= 2\*\*31 - 1"),
])
def test_options_of_signals_metrics_and_models(fn, match):
    with pytest.raises(mt.InputError, match=match):
        fn()


def test_numpy_integers_still_accepted():
    assert signals.constant([1.0], np.int64(3)).shape == (3, 1)
    assert mt.realisation_seed(np.uint64(5), np.int8(2)) == mt.realisation_seed(5, 2)
    assert quadrotor_nonlinear(substeps=np.int32(4)).substeps == 4
    assert mt.tracking_metrics(np.ones((5, 1)), window=(np.int64(1), None)).rms.shape == (1,)
