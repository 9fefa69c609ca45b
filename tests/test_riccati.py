"""mt.dare / dlqr / dlqe against scipy and python-control on many random systems."""

import control
import numpy as np
import pytest
import scipy.linalg as sla

import minimax_track as mt
from minimax_track.errors import IndefiniteCostWarning

# Agreement tolerance: both solvers are backward stable; the forward error of a DARE
# solution is about cond * eps. The systems below are well conditioned (spectral radius
# <= 1.3, identity-scaled weights), so 1e-8 relative leaves a wide margin over ~1e-13
# observed while still catching any wrong formula.
RTOL = 1e-8


def random_system(seed, n, m):
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((n, n))
    A *= rng.uniform(0.5, 1.3) / max(abs(np.linalg.eigvals(A)))
    B = rng.standard_normal((n, m))
    Qh = rng.standard_normal((n, n))
    Q = Qh @ Qh.T / n + 0.1 * np.eye(n)
    Rh = rng.standard_normal((m, m))
    R = Rh @ Rh.T / m + 0.5 * np.eye(m)
    return A, B, Q, R


def rel(x, y):
    return np.linalg.norm(x - y) / np.linalg.norm(y)


@pytest.mark.parametrize("seed", range(40))
def test_dare_matches_scipy_and_control_definite(seed):
    rng = np.random.default_rng(1000 + seed)
    n, m = int(rng.integers(1, 25)), int(rng.integers(1, 6))
    A, B, Q, R = random_system(seed, n, m)
    X = mt.dare(A, B, Q, R)[0]
    assert rel(X, sla.solve_discrete_are(A, B, Q, R)) < RTOL
    Xc, _, _ = control.dare(A, B, Q, R)
    assert rel(X, Xc) < RTOL


@pytest.mark.parametrize("seed", range(30))
def test_dare_indefinite_weight_matches_scipy(seed):
    """The minimax MDARE: R = blkdiag(Ru, -gamma^2 Rd) with gamma large enough that the
    stabilising solution exists (scipy's Schur method is the reference)."""
    rng = np.random.default_rng(seed)
    n, m, q = int(rng.integers(2, 16)), int(rng.integers(1, 4)), int(rng.integers(1, 4))
    A, B, Q, Ru = random_system(seed, n, m)
    Bw = 0.3 * rng.standard_normal((n, q))
    X0 = sla.solve_discrete_are(A, B, Q, Ru)
    # gamma^2 above the worst-case bound at the LQR solution, with margin.
    gamma = 3.0 * np.sqrt(max(np.linalg.eigvalsh(Bw.T @ X0 @ Bw).max(), 1e-3))
    Bb = np.hstack([B, Bw])
    R = sla.block_diag(Ru, -gamma**2 * np.eye(q))
    try:
        Xs = sla.solve_discrete_are(A, Bb, Q, R)
    except (ValueError, np.linalg.LinAlgError):
        pytest.skip("scipy finds no stabilising solution for this draw")
    res = mt.solve_dare(A, Bb, Q, R)
    assert rel(res.X, Xs) < RTOL
    assert res.residual < 1e-10
    assert res.closed_loop_radius < 1


def test_dare_cross_term_matches_scipy():
    A, B, Q, R = random_system(7, 8, 3)
    S = 0.05 * np.random.default_rng(3).standard_normal((8, 3))
    assert rel(mt.dare(A, B, Q, R, S)[0], sla.solve_discrete_are(A, B, Q, R, s=S)) < RTOL


@pytest.mark.parametrize("seed", range(20))
def test_dlqr_matches_control(seed):
    A, B, Q, R = random_system(seed, 2 + seed % 12, 1 + seed % 4)
    K, S, E = mt.dlqr(A, B, Q, R)
    Kc, Sc, Ec = control.dlqr(A, B, Q, R)
    assert rel(K, Kc) < RTOL and rel(S, Sc) < RTOL
    np.testing.assert_allclose(np.sort_complex(E), np.sort_complex(Ec), atol=1e-8)
    assert max(abs(E)) < 1


@pytest.mark.parametrize("seed", range(20))
def test_dlqe_matches_control_and_filter_form(seed):
    rng = np.random.default_rng(seed)
    n, p, q = 2 + seed % 10, 1 + seed % 4, 1 + seed % 3
    A, _, _, _ = random_system(seed, n, 1)
    G = rng.standard_normal((n, q))
    C = rng.standard_normal((p, n))
    QN, RN = np.eye(q) * 0.5, np.eye(p) * 0.2
    try:
        Lc, Pc, Ec = control.dlqe(A, G, C, QN, RN)
    except Exception:
        pytest.skip("python-control finds no stabilising solution for this draw")
    L, P, E = mt.dlqe(A, G, C, QN, RN)
    assert rel(L, Lc) < RTOL and rel(P, Pc) < RTOL
    Lf, Pf, Ef = mt.dlqe_filter(A, G, C, QN, RN)
    # Current-estimate gain: L = A Lf, and Lf = P C' (C P C' + RN)^-1.
    np.testing.assert_allclose(A @ Lf, L, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(Lf, P @ C.T @ np.linalg.inv(C @ P @ C.T + RN), rtol=1e-9, atol=1e-12)


def test_solve_dare_reports_figures():
    A, B, Q, R = random_system(11, 10, 2)
    res = mt.solve_dare(A, B, Q, R)
    assert 1 <= res.iterations < 30
    assert res.residual < 1e-12
    assert res.condition >= 1
    assert res.closed_loop_radius < 1


def test_no_stabilising_solution_names_the_mode():
    # An unstable mode that B cannot reach: no stabilising solution exists, and the error
    # says which mode (an assumption of the problem, so an InputError).
    A = np.diag([2.0, 0.5])
    B = np.array([[0.0], [1.0]])
    for solve in (lambda: mt.dare(A, B, np.eye(2), np.eye(1)),
                  lambda: mt.dlqr(A, B, np.eye(2), np.eye(1))):
        with pytest.raises(mt.InputError, match=r"not stabilisable.*lambda = 2 along x0"):
            solve()


def test_iteration_cap_is_reported():
    # A stable but slow mode (0.9999999) that B cannot reach: doubling needs about 28
    # doublings, so a cap of 20 stops it, and method="doubling" forbids the fallback.
    A = np.diag([1 - 1e-7, 0.5])
    B = np.array([[0.0], [1.0]])
    with pytest.raises(mt.NumericalError, match=r"did not converge in 20 doublings"):
        mt.solve_dare(A, B, np.eye(2), np.eye(1), max_iter=20, method="doubling")
    # The automatic choice falls back to the Schur method and solves it.
    res = mt.solve_dare(A, B, np.eye(2), np.eye(1), max_iter=20)
    assert res.method == "schur" and "did not converge" in res.fallback_reason
    assert res.residual < 1e-12


@pytest.mark.parametrize("bad, match", [
    (dict(R=np.array([[1.0, 2.0], [0.0, 1.0]])), "R must be symmetric"),
    (dict(R=np.zeros((2, 2))), r"\[B; -S; R\] has rank 1 < m = 2: R \+ B'XB is singular for every X"),
    (dict(Q=np.full((3, 3), np.nan)), "NaN"),
    (dict(B=np.ones((4, 2))), "B must have 3 rows"),
])
def test_dare_bad_input(bad, match):
    args = dict(A=0.5 * np.eye(3), B=np.ones((3, 2)), Q=np.eye(3), R=np.eye(2))
    args.update(bad)
    with pytest.raises(mt.InputError, match=match):
        mt.dare(**args)


def test_dlqr_indefinite_R_warns_then_refuses_a_missing_solution():
    # python-control solves an indefinite cost without a word; mt warns and solves. Here the
    # second channel's equation X = X - X^2 / (X - 1) + 1 has no real root (X^2 - X + 1 = 0),
    # so after the warning there is nothing to return.
    with pytest.warns(IndefiniteCostWarning, match="R must be positive definite: lambda_min"):
        with pytest.raises(mt.NumericalError, match="no stabilising solution"):
            mt.dlqr(np.eye(2), np.eye(2), np.eye(2), np.diag([1.0, -1.0]))
