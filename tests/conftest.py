"""Shared helpers for the tests: random plants that satisfy the paper's assumptions."""

import numpy as np
import pytest

import minimax_track as mt


def random_dynamics(rng, n, m, nd, r, radius):
    """Gaussian A (scaled to spectral radius ``radius``), B, G, Cr, drawn in that order."""
    A = rng.standard_normal((n, n))
    A *= radius / max(abs(np.linalg.eigvals(A)))
    return A, rng.standard_normal((n, m)), rng.standard_normal((n, nd)), rng.standard_normal((r, n))


def random_plant(seed, n=6, m=3, nd=2, r=2, p=None, rho=1.05, measure_all=True):
    """A random plant of equation (1) meeting the paper's assumptions.

    A is scaled to spectral radius ``rho`` (slightly unstable by default, so step 1
    matters); C measures every state when ``measure_all`` (so [x; d] is detectable).
    """
    rng = np.random.default_rng(seed)
    A, B, G, Cr = random_dynamics(rng, n, m, nd, r, rho)
    if measure_all:
        p = n if p is None else p
        C = np.vstack([np.eye(n), rng.standard_normal((p - n, n))]) if p > n else np.eye(n)
    else:
        C = rng.standard_normal((p, n))
    H = 0.1 * rng.standard_normal((C.shape[0], nd))
    V = np.eye(C.shape[0])
    return mt.Plant(A, B, G, Cr, C, H, V, dt=0.01)


def default_weights(plant, q2=10.0, rd=1.0):
    """Moderate weights for a random plant."""
    return mt.Weights(np.eye(plant.m), rd * np.eye(2 * plant.nd), q2 * np.eye(plant.r),
                      1e-2 * np.eye(plant.nd), 1e-3 * np.eye(plant.nv))


@pytest.fixture
def plant():
    return random_plant(1)


@pytest.fixture
def weights(plant):
    return default_weights(plant)
