"""Pole placement: eig(A - B K) equals the requested poles and scipy.signal.place_poles'
closed-loop eigenvalues; K is real; the freedom is spent as well as scipy's YT method does;
bad input raises InputError naming the problem; an unverifiable result is never returned.

The random systems have A = randn(n, n) / sqrt(n) (spectral radius ~1) and poles in the
disc of radius 0.9, so that the exact problems are reasonably conditioned: placing all
poles of a randn(30, 30) with one input is hopeless in double precision for any method.
"""

import warnings

import numpy as np
import pytest
import scipy.signal

from minimax_track.errors import InputError, NumericalError
from minimax_track.pole_placement import place, solve_place

EPS = np.finfo(float).eps


def rand_poles(n, rng, frac=0.5):
    """n poles in the disc of radius 0.9, a fraction of them conjugate pairs."""
    out = []
    while len(out) < n:
        if n - len(out) >= 2 and rng.random() < frac:
            z = rng.uniform(0.1, 0.9) * np.exp(1j * rng.uniform(0.1, 3.0))
            out += [z, np.conj(z)]
        else:
            out.append(rng.uniform(-0.9, 0.9))
    return np.array(out, dtype=complex)


def system(n, m, seed):
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((n, n)) / np.sqrt(n)
    B = rng.standard_normal((n, m))
    return A, B, rand_poles(n, rng)


def mismatch(values, poles):
    """Largest distance after greedy nearest matching of two sets of n complex numbers."""
    values, poles = list(np.asarray(values)), list(np.asarray(poles))
    assert len(values) == len(poles)
    d = np.abs(np.subtract.outer(np.array(values), np.array(poles)))
    worst = 0.0
    for _ in range(len(values)):
        i, j = np.unravel_index(np.argmin(d), d.shape)
        worst = max(worst, d[i, j])
        d[i, :] = np.inf
        d[:, j] = np.inf
    return worst


def scipy_place(A, B, poles):
    with warnings.catch_warnings():  # YT's "convergence not reached" is about conditioning
        warnings.simplefilter("ignore", UserWarning)
        return scipy.signal.place_poles(A, B, poles)


def unit_cond(X):
    X = np.asarray(X)
    return np.linalg.cond(X / np.linalg.norm(X, axis=0))


# (n, m, seeds): m = 1 (K unique), m = 2, m = 3, 5 and m = n, n up to 30. scipy's YT is
# slow at n = 30 (seconds per case), hence fewer seeds there.
CASES = ([(n, 1, s) for n in (2, 3, 5, 8, 12) for s in range(4)]
         + [(n, 2, s) for n in (3, 5, 10) for s in range(4)]
         + [(20, 2, s) for s in range(2)] + [(30, 2, 0)]
         + [(6, 3, s) for s in range(4)] + [(30, 5, 0)]
         + [(n, n, s) for n in (1, 2, 5, 30) for s in range(2)])


@pytest.mark.parametrize("n,m,seed", CASES)
def test_agrees_with_requested_poles_and_scipy(n, m, seed):
    A, B, poles = system(n, m, 1000 * n + 10 * m + seed)
    if n == 1:
        poles = poles.real
    res = solve_place(A, B, poles)
    K = res.K
    assert K.shape == (m, n)
    assert K.dtype == np.float64  # real gain, also for the conjugate pairs in `poles`
    eig = np.linalg.eigvals(A - B @ K)
    err = mismatch(eig, poles)
    # First-order bound: cond(X) * rounding of A - B K, with a factor 1e3 n for the
    # eigensolver's backward error; and in any case 1e-8 (poles and ||A|| are O(1); the
    # largest measured error on these cases is ~1e-9, at cond(X) ~ 1e7 with m = 1).
    bound = 1e3 * n * EPS * res.condition * np.linalg.norm(A - B @ K, 2)
    assert err <= min(bound, 1e-8), (err, bound, res.condition)
    assert res.max_error <= res.tolerance
    assert mismatch(res.eigenvalues, res.poles) == pytest.approx(res.max_error, abs=1e-15)

    fsf = scipy_place(A, B, poles)
    eig_scipy = np.linalg.eigvals(A - B @ fsf.gain_matrix)
    # Both sets equal the poles: scipy's own error reaches ~1e-7 on these cases (its YT
    # solve is less accurate than its conditioning suggests), hence 1e-6.
    assert mismatch(eig, eig_scipy) <= 1e-6
    assert mismatch(eig, fsf.computed_poles) <= 1e-6
    if m == 1:
        # Single input: K is unique, so it is scipy's K up to the conditioning.
        assert np.linalg.norm(K - fsf.gain_matrix) <= 1e3 * EPS * res.condition * np.linalg.norm(K)
    elif m < n:
        # The freedom buys conditioning: KNV0 does as well as scipy's YT (measured ratio
        # <= 1.25 on these cases; 3 leaves room for a different local optimum).
        assert res.condition <= 3.0 * unit_cond(fsf.X)
    else:
        assert res.condition == pytest.approx(1.0, abs=1e-12)  # m = n: X = I


def test_complex_pairs_only_give_real_gain():
    A, B, _ = system(6, 2, 5)
    poles = np.array([0.5 + 0.5j, 0.5 - 0.5j, -0.3 + 0.2j, -0.3 - 0.2j, 0.1j, -0.1j])
    K = place(A, B, poles)
    assert np.isrealobj(K)
    assert mismatch(np.linalg.eigvals(A - B @ K), poles) < 1e-12


def test_continuous_time_poles_and_argument_order():
    # Double integrator, u = -K x: the classical K = [w^2, 2 zeta w] for s^2 + 2 zeta w s + w^2.
    A = [[0.0, 1.0], [0.0, 0.0]]
    B = [[0.0], [1.0]]
    w, zeta = 2.0, 0.5
    poles = np.roots([1.0, 2 * zeta * w, w**2])
    K = place(A, B, poles)
    np.testing.assert_allclose(K, [[w**2, 2 * zeta * w]], rtol=1e-12)


def test_matches_python_control():
    control = pytest.importorskip("control")
    A, B, poles = system(5, 1, 3)  # m = 1: the gain is unique
    np.testing.assert_allclose(place(A, B, poles), control.place(A, B, poles), rtol=1e-9,
                               atol=1e-12)


@pytest.mark.parametrize("n,m,mult", [(4, 2, 2), (6, 3, 3), (5, 5, 5)])
def test_repeated_poles_up_to_rank_b(n, m, mult):
    A, B, _ = system(n, m, 17)
    poles = np.r_[np.full(mult, 0.5), np.linspace(-0.6, 0.2, n - mult)]
    K = place(A, B, poles)
    Acl = A - B @ K
    assert mismatch(np.linalg.eigvals(Acl), poles) < 1e-10
    # Semisimple: the repeated pole has `mult` independent eigenvectors.
    s = np.linalg.svd(Acl - 0.5 * np.eye(n), compute_uv=False)
    assert np.all(s[n - mult:] < 1e-10) and (mult == n or s[n - mult - 1] > 1e-3)
    fsf = scipy_place(A, B, poles)
    assert mismatch(np.linalg.eigvals(Acl), fsf.computed_poles) < 1e-6


def test_deadbeat_with_enough_inputs():
    A, B, _ = system(4, 2, 23)
    poles = [0.0, 0.0, 0.3, -0.3]  # zero twice: rank(B) = 2 eigenvectors
    K = place(A, B, poles)
    assert mismatch(np.linalg.eigvals(A - B @ K), poles) < 1e-12


def test_scale_invariance():
    A, B, poles = system(6, 2, 31)
    K = place(A, B, poles)
    c = 1e6  # A -> cA, poles -> c poles: K -> cK (the scaled problem has the same X)
    K6 = place(c * A, B, c * poles)
    np.testing.assert_allclose(K6, c * K, rtol=1e-8, atol=0)


def test_uncontrollable_mode_must_be_requested():
    rng = np.random.default_rng(2)
    Q, _ = np.linalg.qr(rng.standard_normal((3, 3)))  # hide the structure
    A = Q @ np.array([[1.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.9]]) @ Q.T
    B = Q @ np.array([[0.0], [1.0], [0.0]])
    with pytest.raises(InputError, match=r"not controllable.*uncontrollable eigenvalue 0\.9"):
        place(A, B, [0.1, 0.2, 0.3])
    K = place(A, B, [0.1, 0.2, 0.9])
    assert mismatch(np.linalg.eigvals(A - B @ K), [0.1, 0.2, 0.9]) < 1e-10


def test_ill_conditioned_never_returns_wrong_poles():
    # randn(15, 15) with one input: cond(X) ~ 1e10-1e15, near the limit of double
    # precision. Each case either raises NumericalError or has its poles within the
    # verification cap 1e-6 * max(max|p|, ||A||_2); these seeds give both outcomes.
    outcomes = set()
    for seed in range(8):
        rng = np.random.default_rng(seed)
        A = rng.standard_normal((15, 15))
        B = rng.standard_normal((15, 1))
        poles = rand_poles(15, rng)
        try:
            K = place(A, B, poles)
        except NumericalError as exc:
            assert "cond(X)" in str(exc)
            outcomes.add("raised")
            continue
        outcomes.add("returned")
        rho = max(np.abs(poles).max(), np.linalg.norm(A, 2))
        # 10x: numpy's eigensolver differs from the core's by rounding times cond(X)
        assert mismatch(np.linalg.eigvals(A - B @ K), poles) <= 10 * 1e-6 * rho
    assert outcomes == {"raised", "returned"}


def test_verification_failure_is_a_numerical_error():
    A, B, poles = system(8, 1, 4)
    with pytest.raises(NumericalError, match=r"does not match the poles.*mismatch"):
        solve_place(A, B, poles, verify_cap=1e-30)


def test_sweep_cap_and_figures():
    A, B, poles = system(10, 3, 8)
    capped = solve_place(A, B, poles, max_sweeps=1)
    assert capped.sweeps == 1
    full = solve_place(A, B, poles, tol=0.0, max_sweeps=40)
    assert full.sweeps == 40  # tol = 0 never stops early: the cap does
    # KNV0 steps never decrease |det X|, so more sweeps do not worsen the conditioning much
    assert full.condition <= 1.5 * capped.condition


# --- errors -----------------------------------------------------------------------------

A4 = np.diag([1.0, 2.0, 3.0, 4.0]) + np.diag([1.0, 1.0, 1.0], 1)
B4 = np.array([[0.0, 1.0], [0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
P4 = [0.1, 0.2, 0.3, 0.4]


@pytest.mark.parametrize("A,B,poles,pattern", [
    (A4, B4, P4[:3], r"poles must have n = 4 entries.*got 3"),
    (A4, B4, P4 + [0.5], r"poles must have n = 4 entries.*got 5"),
    (A4, B4, [0.1, 0.2, 0.3 + 1j, 0.3 + 1j], r"closed under complex conjugation.*0\.3\+1i"),
    (A4, B4, [0.1, 0.2, 0.3 + 1j, 0.2 - 1j], r"closed under complex conjugation"),
    (A4, B4, [0.5, 0.5, 0.5, 0.1], r"pole 0\.5 is requested 3 times, more than rank\(B\) = 2"),
    (A4, B4[:, :1], [0.5, 0.5, 0.2, 0.1], r"requested 2 times, more than rank\(B\) = 1"),
    (A4, B4, [0.1, np.nan, 0.3, 0.4], r"poles has 1 NaN or Inf"),
    (A4, B4, [0.1, 0.2, np.inf, 0.4], r"poles has 1 NaN or Inf"),
    (np.where(np.eye(4) == 1, np.nan, A4), B4, P4, r"A has 4 NaN or Inf"),
    (A4, np.where(B4 == 1, np.inf, B4), P4, r"B has 3 NaN or Inf"),
    (A4[:3], B4, P4, r"A must be square, got 3 x 4"),
    (A4, B4[:3], P4, r"B must have 4 rows, got 3 x 2"),
    (A4, np.c_[B4[:, 0], 2 * B4[:, 0]], P4, r"full column rank m = 2, got numerical rank 1"),
    (A4, np.c_[B4, B4, B4[:, :1]], P4, r"full column rank m = 5"),
    (A4, B4, [[0.1, 0.2], [0.3, 0.4]], r"poles must be 1-D"),
    (A4, B4, ["a", "b", "c", "d"], r"poles must be a numeric"),
])
def test_bad_input_raises_input_error(A, B, poles, pattern):
    with pytest.raises(InputError, match=pattern):
        place(A, B, poles)


def test_input_error_is_value_error_with_code():
    with pytest.raises(ValueError) as info:
        place(A4, B4, P4[:3])
    assert info.value.code == "shape"


def test_invalid_options():
    with pytest.raises(InputError, match="max_sweeps must be >= 0"):
        solve_place(A4, B4, P4, max_sweeps=-1)
    with pytest.raises(InputError, match="tol must be finite"):
        solve_place(A4, B4, P4, tol=np.nan)
    with pytest.raises(InputError, match="verify_cap must be > 0"):
        solve_place(A4, B4, P4, verify_cap=0.0)
