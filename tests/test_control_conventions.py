"""python-control's own calling conventions for dare, dlqr and dlqe give python-control's
results; what python-control cannot do is refused by name; python-control stays optional."""

import subprocess
import sys
import warnings

import numpy as np
import pytest

import minimax_track as mt
from minimax_track.errors import IndefiniteCostWarning
from support.riccati import dare_residual

control = pytest.importorskip("control")

# Both solvers are backward stable and these equations are well conditioned (spectral
# radius <= 1.1, weights near the identity, E within 0.2 of I): agreement is measured at
# ~1e-15 relative; 1e-10 leaves five digits of margin and still catches any wrong formula
# (a transposed gain or a missing S term is an O(1) error).
RTOL = 1e-10


def rel(x, y):
    return np.linalg.norm(np.asarray(x) - np.asarray(y)) / max(np.linalg.norm(y), 1e-300)


def same_spectrum(a, b, tol=1e-10):
    """Equal multisets of eigenvalues to ``tol`` (matched greedily: sorting would pair a
    conjugate pair crosswise when the real parts differ by rounding). Simple, well
    separated eigenvalues here, so 1e-10 is far above their ~1e-15 rounding."""
    rest = list(np.asarray(b).ravel())
    for z in np.asarray(a).ravel():
        if not rest:
            return False
        k = int(np.argmin([abs(z - w) for w in rest]))
        if abs(z - rest.pop(k)) > tol:
            return False
    return not rest


def problem(seed=0, n=4, m=2, p=2):
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((n, n))
    A *= 1.1 / max(abs(np.linalg.eigvals(A)))
    B = rng.standard_normal((n, m))
    C = rng.standard_normal((p, n))
    Q = np.eye(n) + 0.1 * np.diag(rng.random(n))
    R = np.eye(m) + 0.1 * np.diag(rng.random(m))
    S = 0.1 * rng.standard_normal((n, m))
    E = np.eye(n) + 0.2 * rng.standard_normal((n, n))
    return A, B, C, Q, R, S, E


# ---- dare --------------------------------------------------------------------------------

@pytest.mark.parametrize("form", ["A,B,Q,R", "A,B,Q", "A,B,Q,R,S", "A,B,Q,R,S,E", "S=,E= keywords",
                                  "method='scipy'", "method=None"])
def test_dare_forms_match_control(form):
    A, B, _, Q, R, S, E = problem(1)
    args, kwargs = {
        "A,B,Q,R": ((A, B, Q, R), {}),
        "A,B,Q": ((A, B, Q, None), {}),  # R = None is the identity in both
        "A,B,Q,R,S": ((A, B, Q, R, S), {}),
        "A,B,Q,R,S,E": ((A, B, Q, R, S, E), {}),
        "S=,E= keywords": ((A, B, Q, R), dict(S=S, E=E, stabilizing=True)),
        "method='scipy'": ((A, B, Q, R), dict(method="scipy")),
        "method=None": ((A, B, Q, R), dict(method=None)),
    }[form]
    X, L, G = mt.dare(*args, **kwargs)
    Xc, Lc, Gc = control.dare(*args, **kwargs)
    assert X.shape == Xc.shape and G.shape == Gc.shape and L.shape == Lc.shape
    assert rel(X, Xc) < RTOL and rel(G, Gc) < RTOL
    assert same_spectrum(L, Lc)
    assert max(abs(L)) < 1


def test_dare_generalized_solves_the_generalized_equation():
    # Independent of python-control: the returned X satisfies the E-equation itself.
    A, B, _, Q, R, S, E = problem(2)
    X, L, G = mt.dare(A, B, Q, R, S, E)
    AXA, EXE, cross = A.T @ X @ A, E.T @ X @ E, A.T @ X @ B + S
    F = AXA - EXE - cross @ np.linalg.solve(B.T @ X @ B + R, cross.T) + Q
    assert np.linalg.norm(F) / (np.linalg.norm(AXA) + np.linalg.norm(EXE)) < 1e-13
    assert np.allclose(G, np.linalg.solve(B.T @ X @ B + R, cross.T), rtol=1e-12, atol=0)
    # L: generalized eigenvalues of (A - B G, E).
    assert same_spectrum(L, np.linalg.eigvals(np.linalg.solve(E, A - B @ G)))


def test_dare_refuses_what_it_cannot_do():
    A, B, _, Q, R, _, _ = problem(3)
    with pytest.raises(mt.InputError, match="stabilizing=False .* not supported"):
        mt.dare(A, B, Q, R, stabilizing=False)
    with pytest.raises(mt.InputError, match="stabilizing must be a bool"):
        mt.dare(A, B, Q, R, stabilizing="yes")
    with pytest.raises(mt.InputError, match=r"E must be well conditioned .* got 1e\+12"):
        mt.dare(A, B, Q, R, E=np.diag([1.0, 1.0, 1.0, 1e-12]))
    with pytest.raises(mt.InputError, match="E must be 4 x 4"):
        mt.dare(A, B, Q, R, E=np.eye(3))
    with pytest.raises(mt.InputError, match="E has 1 NaN"):
        mt.dare(A, B, Q, R, E=np.diag([1.0, 1.0, 1.0, np.nan]))
    with pytest.raises(mt.InputError, match="method must be one of"):
        mt.dare(A, B, Q, R, method="qz")


def test_solve_dare_keeps_the_result_object():
    A, B, _, Q, R, S, _ = problem(4)
    res = mt.solve_dare(A, B, Q, R, S)
    assert rel(res.X, mt.dare(A, B, Q, R, S)[0]) == 0  # the same solve
    assert res.residual < 1e-12 and res.stabilizing


# ---- dlqr --------------------------------------------------------------------------------

@pytest.mark.parametrize("form", ["A,B,Q,R", "A,B,Q,R,N", "sys,Q,R", "sys,Q,R,N", "N= keyword",
                                  "method='scipy'"])
def test_dlqr_forms_match_control(form):
    A, B, C, Q, R, N, _ = problem(5)
    sys_ = control.ss(A, B, C, 0, dt=0.1)
    args, kwargs = {
        "A,B,Q,R": ((A, B, Q, R), {}),
        "A,B,Q,R,N": ((A, B, Q, R, N), {}),
        "sys,Q,R": ((sys_, Q, R), {}),
        "sys,Q,R,N": ((sys_, Q, R, N), {}),
        "N= keyword": ((A, B, Q, R), dict(N=N)),
        "method='scipy'": ((sys_, Q, R), dict(method="scipy")),
    }[form]
    K, S, E = mt.dlqr(*args, **kwargs)
    if "N" in kwargs:  # control.dlqr takes N positionally only
        args, kwargs = args + (kwargs.pop("N"),), kwargs
    Kc, Sc, Ec = control.dlqr(*args, **kwargs)
    assert rel(K, Kc) < RTOL and rel(S, Sc) < RTOL
    assert same_spectrum(E, Ec)


def test_dlqr_scalar_arguments_match_control():
    K, S, E = mt.dlqr(0.9, 1.0, 2.0, 0.5)
    Kc, Sc, Ec = control.dlqr(0.9, 1.0, 2.0, 0.5)
    assert K.shape == Kc.shape == (1, 1) and rel(K, Kc) < RTOL and rel(S, Sc) < RTOL


def test_dlqr_indefinite_cost_warns_and_matches_control():
    # [Q N; N' R] = [[1, 1.05], [1.05, 1]] is indefinite; python-control solves it without a
    # word, mt warns and gives the same verified stabilising solution (here X < 0).
    with pytest.warns(IndefiniteCostWarning, match=r"Q - N R\^-1 N' must be positive semidefinite"):
        K, S, E = mt.dlqr(0.5, 1.0, 1.0, 1.0, 1.05)
    Kc, Sc, Ec = control.dlqr(0.5, 1.0, 1.0, 1.0, 1.05)
    assert rel(K, Kc) < RTOL and rel(S, Sc) < RTOL
    assert dare_residual(*(np.atleast_2d(v) for v in (0.5, 1.0, 1.0, 1.0)), S,
                         S=np.atleast_2d(1.05))[0] < 1e-14
    assert S[0, 0] < 0 and abs(E[0]) < 1


def test_dlqr_indefinite_cost_without_a_solution_is_refused():
    # N = 1.5: the equation X = X/4 - (X/2 + 1.5)^2 / (X + 1) + 1 has no stabilising
    # solution. python-control (scipy) returns an X that does not solve it; mt refuses.
    args = (0.5, 1.0, 1.0, 1.0, 1.5)
    Kc, Sc, Ec = control.dlqr(*args)
    assert dare_residual(*(np.atleast_2d(v) for v in args[:4]), Sc, S=np.atleast_2d(1.5))[0] > 0.1
    with pytest.warns(IndefiniteCostWarning):
        with pytest.raises(mt.NumericalError, match="no stabilising solution"):
            mt.dlqr(*args)


def test_dlqr_definite_cost_does_not_warn():
    A, B, _, Q, R, _, _ = problem(6)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        mt.dlqr(A, B, Q, R)


def test_dlqr_refuses_bad_systems_and_forms():
    A, B, C, Q, R, N, _ = problem(7)
    with pytest.raises(mt.InputError,
                       match=r"discrete-time system, got a continuous-time one \(dt = 0\)"):
        mt.dlqr(control.ss(A, B, C, 0), Q, R)
    with pytest.raises(mt.InputError, match="state-space system .* got TransferFunction"):
        mt.dlqr(control.tf([1.0], [1.0, 0.5], True), 1.0, 1.0)
    with pytest.raises(mt.InputError, match=r"dlqr takes dlqr\(A, B, Q, R\[, N\]\) or "
                                            r"dlqr\(sys, Q, R\[, N\]\), got 3 positional"):
        mt.dlqr(A, B, Q)
    with pytest.raises(mt.InputError, match="got 5 positional"):
        mt.dlqr(control.ss(A, B, C, 0, True), Q, R, N, N)
    with pytest.raises(mt.InputError, match="N both as a positional and as a keyword"):
        mt.dlqr(A, B, Q, R, N, N=N)
    with pytest.raises(mt.InputError, match="R must be symmetric"):  # refused, as by python-control
        mt.dlqr(A, B, Q, [[1.0, 1.0], [0.0, 1.0]])


# ---- dlqe --------------------------------------------------------------------------------

def test_dlqe_forms_match_control():
    A, B, C, _, _, _, _ = problem(8)
    rng = np.random.default_rng(8)
    G = rng.standard_normal((4, 3))
    QN, RN = np.diag([1.0, 0.5, 2.0]), np.diag([0.1, 0.2])
    for args in [(A, G, C, QN, RN), (control.ss(A, G, C, 0, dt=0.1), QN, RN)]:
        L, P, E = mt.dlqe(*args)
        Lc, Pc, Ec = control.dlqe(*args)
        assert rel(L, Lc) < RTOL and rel(P, Pc) < RTOL and same_spectrum(E, Ec)


def test_dlqe_of_a_system_takes_its_B_as_G():
    # python-control's reading of dlqe(sys, QN, RN): G = sys.B.
    A, B, C, _, _, _, _ = problem(9)
    L, P, _ = mt.dlqe(control.ss(A, B, C, 0, True), np.eye(2), np.eye(2))
    L2, P2, _ = mt.dlqe(A, B, C, np.eye(2), np.eye(2))
    assert np.array_equal(L, L2) and np.array_equal(P, P2)


def test_dlqe_one_dimensional_C_is_a_row():
    A, B, _, _, _, _, _ = problem(10)
    c = [1.0, 0.0, 0.5, 0.0]
    L, P, E = mt.dlqe(A, B, c, np.eye(2), 0.1)
    Lc, Pc, Ec = control.dlqe(A, B, c, np.eye(2), 0.1)
    assert L.shape == (4, 1) and rel(L, Lc) < RTOL and rel(P, Pc) < RTOL


def test_dlqe_refuses_cross_covariance_and_continuous_systems():
    A, B, C, _, _, _, _ = problem(11)
    with pytest.raises(mt.InputError, match="cross covariance NN of dlqe is not supported"):
        mt.dlqe(A, B, C, np.eye(2), np.eye(2), np.zeros((2, 2)))
    with pytest.raises(mt.InputError, match="dlqe needs a discrete-time system"):
        mt.dlqe(control.ss(A, B, C, 0), np.eye(2), np.eye(2))


# ---- python-control is optional --------------------------------------------------------

def test_import_and_riccati_work_without_control(tmp_path):
    # A fresh interpreter in which `import control` fails: the package imports, the
    # solvers work, and building a StateSpace says how to install python-control.
    code = (
        "import sys; sys.modules['control'] = None\n"
        "import numpy as np, minimax_track as mt\n"
        "from minimax_track.statespace_io import plant_to_statespace\n"
        "X, L, G = mt.dare(0.5, 1.0, 1.0, 1.0)\n"
        "p = mt.Plant(0.5, 1.0, 1.0, 1.0, 1.0, 0.0, 1.0)\n"
        "try:\n"
        "    plant_to_statespace(p)\n"
        "except ImportError as e:\n"
        "    print(e)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == 'Plant.to_statespace needs control: pip install "minimax_track[control]"'
