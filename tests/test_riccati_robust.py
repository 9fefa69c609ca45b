"""Riccati solvers on the cases that break plain doubling: every solvable equation solved,
every non-stabilising answer refused with the modes named, nothing crashes (issue 9)."""

import _thread
import signal
import threading
import time
import warnings

import numpy as np
import pytest
import scipy.linalg as sla

import minimax_track as mt
from support.riccati import dare_residual

EPS = np.finfo(float).eps


def rel(x, y):
    return np.linalg.norm(x - y) / np.linalg.norm(y)


# ---- doubling breaks down at the start: I + G H singular ------------------------------

def test_breakdown_at_start_is_solved_by_the_schur_fallback():
    # A = 3, B = 1, Q = -1, R = 1: I + G H = 1 - 1 = 0 at the start; X^2 - 7X + 1 = 0.
    res = mt.solve_dare(3.0, 1.0, -1.0, 1.0)
    exact = (7 + np.sqrt(45)) / 2
    # The equation is well conditioned (condition ~1), so the solution is exact to a few eps.
    assert abs(res.X[0, 0] - exact) <= 8 * EPS * exact
    assert res.method == "schur" and "broke down" in res.fallback_reason
    assert res.stabilizing and res.closed_loop_radius < 1


def test_indefinite_R_breakdown_matches_scipy():
    A, B, Q, R = np.array([[3.0]]), np.array([[1.0, 1.0]]), np.array([[1.0]]), np.diag([1.0, -0.5])
    X = mt.dare(A, B, Q, R)[0]
    Xs = sla.solve_discrete_are(A, B, Q, R)
    # scipy's QZ and our Schur method + Newton step are both backward stable on a
    # condition-~1 equation: agreement to 1e-13 leaves room for their different rounding.
    assert rel(X, Xs) < 1e-13
    assert dare_residual(A, B, Q, R, X)[0] < 1e-14


@pytest.mark.parametrize("delta", [1e-4, 1e-7, 1e-10])
def test_near_breakdown_loses_no_digits(delta):
    # Q = -1 + delta: I + G H = delta at the start, so doubling's first solve has condition
    # 1/delta. Exact: X^2 - (7 + delta') X + ... solved in closed form below.
    q = -1.0 + delta
    # 9X - 9X^2/(1+X) + q = X  ->  X^2 + (1 - 9 + 1 - q)X... solve X(1+X) = 9X + q(1+X)
    # X^2 + X - 9X - q - qX = 0  ->  X^2 - (8 + q) X - q = 0
    b = 8 + q
    exact = (b + np.sqrt(b * b + 4 * q)) / 2
    X = mt.dare(3.0, 1.0, q, 1.0)[0][0, 0]
    # The equation's own condition is ~1 (independent of delta), so 1e-14 relative is a
    # strict test: a solver that loses log10(1/delta) digits fails it.
    assert abs(X - exact) <= 1e-14 * exact


# ---- singular and badly scaled R (DAREX-style) -----------------------------------------

def test_singular_R_solved_by_the_extended_pencil():
    rng = np.random.default_rng(4)
    n, m = 5, 2
    A = rng.standard_normal((n, n)) * 0.6
    B = rng.standard_normal((n, m))
    Cq = rng.standard_normal((n, n))
    Q = Cq @ Cq.T + np.eye(n)
    R = np.diag([1.0, 0.0])  # singular: R + B'XB is still positive definite
    res = mt.solve_dare(A, B, Q, R)
    assert res.method == "schur" and "condition number" in res.fallback_reason
    r, Ac = dare_residual(A, B, Q, R, res.X)
    assert r < 1e-13
    assert max(abs(np.linalg.eigvals(Ac))) < 1
    assert rel(res.X, sla.solve_discrete_are(A, B, Q, R)) < 1e-10


def test_stein_equation_without_inputs():
    # m = 0: the DARE is the Stein equation X = A'XA + Q.
    rng = np.random.default_rng(5)
    A = rng.standard_normal((4, 4))
    A *= 0.8 / max(abs(np.linalg.eigvals(A)))
    X = mt.dare(A, np.zeros((4, 0)), np.eye(4), np.zeros((0, 0)))[0]
    assert rel(X, sla.solve_discrete_lyapunov(A.T, np.eye(4))) < 1e-12


# ---- non-stabilising answers refused ---------------------------------------------------

def test_unexcited_unit_mode_is_refused_and_named():
    # The example: A = I, the noise misses the direction (1, 1), so that mode stays
    # at exactly 1 in A - L C; its computed modulus is 1 +- 1e-16.
    with pytest.raises(mt.InputError, match=r"unexcited.*lambda = 1"):
        mt.dlqe(np.eye(2), [[0.1], [-0.1]], [[0.1, -0.5]], [[1.0]], [[1.0]])


def test_random_identity_plants_never_return_a_non_stabilising_filter():
    # A = I and noise missing one direction: no stabilising solution in every draw. Each
    # draw must raise; none may return (a third of them did before).
    rng = np.random.default_rng(0)
    for _ in range(60):
        n = int(rng.integers(2, 5))
        G = rng.standard_normal((n, n - 1))
        C = rng.standard_normal((int(rng.integers(1, n + 1)), n))
        with pytest.raises(mt.DesignError):
            mt.dlqe(np.eye(n), G, C, np.eye(n - 1), np.eye(C.shape[0]))


def test_random_returned_solutions_are_verified_independently():
    # Marginal draws (spectral radius 1, rank-deficient weights): whatever is returned must
    # pass an independent residual and stability check; the rest must be a DesignError.
    rng = np.random.default_rng(1)
    returned = 0
    for _ in range(150):
        n, m = int(rng.integers(1, 6)), int(rng.integers(1, 3))
        A = rng.standard_normal((n, n))
        A /= max(abs(np.linalg.eigvals(A)))
        B = rng.standard_normal((n, m)) * (rng.random() < 0.7)
        Cq = rng.standard_normal((int(rng.integers(0, n + 1)), n))
        Q = Cq.T @ Cq
        try:
            K, X, E = mt.dlqr(A, B, Q, np.eye(m))
        except mt.DesignError:
            continue
        returned += 1
        r, Ac = dare_residual(A, B, Q, np.eye(m), X)
        assert r < 1e-8
        # Stable with a margin far above rounding (1e-9), from numpy's own eigenvalues.
        assert max(abs(np.linalg.eigvals(Ac))) < 1 - 1e-9
        assert np.linalg.eigvalsh(X).min() >= -1e-9 * max(1.0, np.abs(X).max())
    assert returned > 20  # the draws are not all refused


# ---- condition estimate ----------------------------------------------------------------

def kron_condition(A, B, Q, R, X):
    """The first-order bound of dare_condition.hpp with ||Omega^-1|| computed exactly (2-norm
    of the n^2 x n^2 Kronecker matrix)."""
    n = A.shape[0]
    K = np.linalg.solve(R + B.T @ X @ B, B.T @ X @ A)
    Ac = A - B @ K
    Om = np.eye(n * n) - np.kron(Ac.T, Ac.T)
    inv = 1.0 / np.linalg.svd(Om, compute_uv=False).min()
    nk = np.linalg.norm(K)
    data = (np.linalg.norm(Q) + nk**2 * np.linalg.norm(R)
            + 2 * np.linalg.norm(X @ Ac) * (np.linalg.norm(A) + nk * np.linalg.norm(B)))
    return inv * data / np.linalg.norm(X)


@pytest.mark.parametrize("seed", range(8))
def test_condition_estimate_matches_the_kronecker_value(seed):
    rng = np.random.default_rng(seed)
    n, m = int(rng.integers(2, 7)), int(rng.integers(1, 3))
    A = rng.standard_normal((n, n))
    A *= rng.uniform(0.5, 1.2) / max(abs(np.linalg.eigvals(A)))
    B = rng.standard_normal((n, m))
    Q, R = np.eye(n), np.eye(m)
    res = mt.solve_dare(A, B, Q, R)
    exact = kron_condition(A, B, Q, R, res.X)
    # The power estimate of ||Omega^-1|| is a lower bound that is usually within 2x.
    assert exact / 3 <= res.condition <= exact * (1 + 1e-8)


def test_well_conditioned_equation_does_not_warn():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        res = mt.solve_dare(0.5 * np.eye(3), np.eye(3), np.eye(3), np.eye(3))
    assert 1 <= res.condition < 10


@pytest.mark.parametrize("scale", [1e100, 1e150, 1e-150])
def test_input_scaling_changes_neither_solution_nor_verdict(scale):
    # u -> u / s: (B, R) -> (s B, s^2 R) is the same equation. Eigen's norm() of R = 1e200
    # overflowed in the condition estimate (condition Inf, an IllConditionedWarning on an
    # exact solution), and the Schur method's rank test of [B; R] called it singular.
    rng = np.random.default_rng(3)
    A = rng.standard_normal((4, 4))
    A *= 1.1 / max(abs(np.linalg.eigvals(A)))
    B, Q, R = rng.standard_normal((4, 2)), np.eye(4), np.eye(2)
    ref = mt.solve_dare(A, B, Q, R)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        X, L, G = mt.dare(A, scale * B, Q, scale ** 2 * R)
        res = mt.solve_dare(A, scale * B, Q, scale ** 2 * R)
    # Solved to rounding: the difference is the equation's condition times eps.
    tol = 1e-12 * ref.condition * np.linalg.norm(ref.X)
    assert np.linalg.norm(X - ref.X) <= tol
    assert res.condition == pytest.approx(ref.condition, rel=1e-6)
    assert np.allclose(G * scale, np.linalg.solve(R + B.T @ ref.X @ B, B.T @ ref.X @ A), rtol=1e-9)
    if scale > 1:
        # The Schur method too. (Not at 1e-150: with R = 1e-300 beside Q = I its Cayley
        # transform is singular to working precision, a limit of the unbalanced pencil.)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            schur = mt.solve_dare(A, scale * B, Q, scale ** 2 * R, method="schur")
        assert np.linalg.norm(schur.X - ref.X) <= tol


@pytest.mark.parametrize("seed", [1, 5, 12, 29, 44, 98])
def test_graded_coordinates_never_blame_a_gaussian_B(seed):
    # A = D A0 D^-1 with D over 1e-50 .. 1e50 and extreme weights: solved or not, the verdict
    # must not be "not stabilisable" (an InputError about good input: a Gaussian B reaches
    # every mode). These seeds were so named before the diagnosis tested each mode in A's own
    # states too (46 of 400 of them).
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 11)); m = int(rng.integers(1, n + 1))
    A = rng.standard_normal((n, n)); A *= 1.2 / max(abs(np.linalg.eigvals(A)))
    D = np.diag(10.0 ** rng.integers(-50, 51, n).astype(float))
    A = D @ A @ np.linalg.inv(D)
    B = rng.standard_normal((n, m)) * 10.0 ** int(rng.integers(-150, 151))
    Q = np.eye(n) * 10.0 ** int(rng.integers(-200, 201)); R = np.eye(m) * 10.0 ** int(rng.integers(-200, 201))
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", mt.IllConditionedWarning)
            X, L, G = mt.dare(A, B, Q, R)
        assert np.all(np.abs(L) < 1)
    except mt.NumericalError:
        pass  # honest: these scales defeat both methods
    except mt.InputError as e:
        pytest.fail(f"good input called bad: {e}")


@pytest.mark.parametrize("seed", range(6))
def test_states_in_units_far_apart_are_solved(seed):
    # A Gaussian plant in states whose units are up to 1e12 apart (x = g x0), LQR weights
    # Q = I, R = I. As given, cond(I + G H) reached 1e20-1e34 and the Cayley transform was
    # singular; the balanced equation is solved. The check is made in the plant's own
    # coordinates with a measure no diagonal scaling changes: the componentwise relative
    # residual (1e-10: measured at 1e-16), and the loop's eigenvalues there.
    rng = np.random.default_rng(seed)
    n, m = 6, 2
    A0 = rng.standard_normal((n, n)); A0 *= 1.05 / max(abs(np.linalg.eigvals(A0)))
    B0 = rng.standard_normal((n, m))
    g = 10.0 ** rng.uniform(-6, 6, n)
    A, B = g[:, None] * A0 / g, g[:, None] * B0
    X, L, G = mt.dare(A, B, np.eye(n), np.eye(m))
    X0, K0, Q0 = g[:, None] * X * g, G * g, np.diag(g ** 2)
    W = np.linalg.inv(np.eye(m) + B0.T @ X0 @ B0); AXB = A0.T @ X0 @ B0
    res = A0.T @ X0 @ A0 - X0 - AXB @ W @ AXB.T + Q0
    size = abs(A0.T) @ abs(X0) @ abs(A0) + abs(X0) + abs(AXB) @ abs(W) @ abs(AXB.T) + abs(Q0)
    assert np.max(abs(res) / size) <= 1e-10
    assert max(abs(np.linalg.eigvals(A0 - B0 @ K0))) < 1
    assert np.allclose(np.sort_complex(np.linalg.eigvals(A0 - B0 @ K0)), np.sort_complex(L), atol=1e-8)


@pytest.mark.parametrize("a, b, q, r", [(0.5, 7e97, 1e-71, 1e-145), (-0.999, 2e140, 1e-56, 1e-103)])
def test_weights_far_from_the_input_map_are_solved(a, b, q, r):
    # One state: G = b^2 / r overflows (or underflows beside q), so the doubling breaks down
    # and the Cayley transform is singular; the balanced equation scales the state alike
    # (x = 2^k x_b) and brings G and Q together. Checked by the componentwise residual
    # (1e-10; measured at rounding) and the closed loop.
    A, B, Q, R = (np.array([[v]]) for v in (a, b, q, r))
    res = mt.solve_dare(A, B, Q, R)
    X = res.X[0, 0]
    k = b * X * a / (r + b * X * b)
    resid = a * X * a - X - a * X * b * k + q
    size = abs(a * X * a) + abs(X) + abs(a * X * b * k) + abs(q)
    assert abs(resid) <= 1e-10 * size
    assert abs(a - b * k) < 1 and res.stabilizing
    assert "rescaled" in res.fallback_reason


@pytest.mark.parametrize("seed", range(4))
def test_filter_in_states_far_apart_is_solved(seed):
    # The dual: a Gaussian (A0, C0) in states x = g x0, g over 1e-8 .. 1e8. Before, 96 of
    # 100 such filters were refused as "undetectable" (the PBH test on the unbalanced A).
    rng = np.random.default_rng(seed)
    n, p = 6, 2
    A0 = rng.standard_normal((n, n)); A0 *= 1.05 / max(abs(np.linalg.eigvals(A0)))
    C0, G0 = rng.standard_normal((p, n)), rng.standard_normal((n, 2))
    g = 10.0 ** rng.uniform(-8, 8, n)
    A, C, G = g[:, None] * A0 / g, C0 / g, g[:, None] * G0
    L, P, E = mt.dlqe(A, G, C, np.eye(2), np.eye(p))
    assert max(abs(E)) < 1
    # the predictor's loop in the plant's coordinates: A0 - L0 C0, L0 = g^-1 L
    L0 = L / g[:, None]
    assert max(abs(np.linalg.eigvals(A0 - L0 @ C0))) < 1


# ---- degenerate sizes and options ------------------------------------------------------

@pytest.mark.parametrize("call", [
    lambda: mt.dare(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((0, 0)), [[1.0]]),
    lambda: mt.dlqr(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((0, 0)), [[1.0]]),
    lambda: mt.dlqe(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), [[1.0]], [[1.0]]),
])
def test_empty_state_is_an_input_error(call):
    with pytest.raises(mt.InputError, match="0 x 0"):
        call()


@pytest.mark.parametrize("kw, match", [
    (dict(max_iter=0), "max_iter must be in"),
    (dict(max_iter=10**6), "max_iter must be in"),
    (dict(tol=float("nan")), "tol must be finite, got nan"),
    (dict(residual_tol=-1.0), "residual_tol must be in"),
    (dict(method="qz"), "method must be one of"),
])
def test_bad_solver_options(kw, match):
    with pytest.raises(mt.InputError, match=match):
        mt.solve_dare(0.5, 1.0, 1.0, 1.0, **kw)


# ---- interruption ----------------------------------------------------------------------

def test_ctrl_c_interrupts_a_long_solve():
    # n = 700: each doubling is several 700^3 products (~0.2 s); Ctrl-C (SIGINT to the main
    # thread) after 0.3 s must stop it within a doubling or two, not at the end.
    rng = np.random.default_rng(2)
    n = 700
    A = rng.standard_normal((n, n))
    A *= 0.999 / max(abs(np.linalg.eigvals(A)))
    B = rng.standard_normal((n, 3))
    # A shell without job control starts background commands with SIGINT ignored, and then
    # Python installs no handler and interrupt_main does nothing: install Python's own.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    t0 = time.perf_counter()
    try:
        with pytest.raises(KeyboardInterrupt):
            mt.solve_dare(A, B, np.eye(n), np.eye(3), method="doubling")
    finally:
        timer.cancel()
        if previous is not None:  # None: the old handler was not Python's; it cannot be put back
            signal.signal(signal.SIGINT, previous)
    # A full solve takes over 5 s on these machines; stopping within a few doublings of
    # the interrupt is well under 3 s even on a loaded machine.
    assert time.perf_counter() - t0 < 3
