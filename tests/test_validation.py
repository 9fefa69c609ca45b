"""Every assumption of the paper is checked; bad input gives a DesignError naming the
condition and the measured value, never a crash."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import minimax_track as mt
from conftest import default_weights, random_plant


def parts(seed=1):
    p = random_plant(seed)
    return dict(A=p.A, B=p.B, G=p.G, Cr=p.Cr, C=p.C, H=p.H, V=p.V), default_weights(p)


def make(**over):
    mats, w = parts()
    mats.update(over)
    return mt.Plant(**mats), w


@pytest.mark.parametrize("over, match", [
    (dict(A=np.ones((6, 5))), "A must be square, got 6 x 5"),
    (dict(B=np.ones((5, 3))), "B must have 6 rows, got 5 x 3"),
    (dict(Cr=np.ones((2, 4))), "Cr must have 6 columns"),
    (dict(H=np.ones((6, 3))), "H must be 6 x 2"),
    (dict(A=np.full((6, 6), np.nan)), "A has 36 NaN or Inf entries"),
])
def test_plant_shape_and_finiteness(over, match):
    with pytest.raises(mt.InputError, match=match) as info:
        make(**over)
    assert isinstance(info.value, ValueError) and isinstance(info.value, mt.DesignError)


def test_non_numeric_input():
    mats, _ = parts()
    mats["A"] = [["a", "b"], ["c", "d"]]
    with pytest.raises(mt.InputError, match="A must be a numeric matrix"):
        mt.Plant(**mats)


@pytest.mark.parametrize("name, value, match", [
    ("Ru", np.diag([1.0, -1.0, 1.0]), r"Ru must be positive definite: lambda_min/\|lambda\|_max = -1"),
    ("Ru", np.array([[1, 2, 0], [0, 1, 0], [0, 0, 1.0]]), "Ru must be symmetric"),
    ("Rd", np.eye(3), "Rd must be 4 x 4"),
    ("Q2", -np.eye(2), "Q2 must be positive semidefinite"),
    ("Qw", np.array([[1.0, np.inf], [np.inf, 1.0]]), "Qw has 2 NaN or Inf"),
    ("Qv", np.zeros((6, 6)), "V Qv V' .* must be positive definite"),
])
def test_weight_checks(name, value, match):
    p, w = make()
    setattr(w, name, value)
    with pytest.raises(mt.InputError, match=match):
        mt.design(p, w)


def test_rank_G():
    mats, w = parts()
    mats["G"] = np.column_stack([mats["G"][:, 0], 2 * mats["G"][:, 0]])
    with pytest.raises(mt.InputError, match=r"G of full column rank is violated: rank 1 < 2 \(smallest/largest singular value"):
        mt.design(mt.Plant(**mats), w)


def test_rank_Cr():
    mats, w = parts()
    mats["Cr"] = np.vstack([mats["Cr"][0], mats["Cr"][0]])
    with pytest.raises(mt.InputError, match=r"rank Cr = r is violated: rank 1 < 2"):
        mt.design(mt.Plant(**mats), w)


def test_rank_F():
    # r = m = 2 but B has rank 1 in the tracked directions: F = Cr (I - phi)^-1 B is rank 1.
    mats, w = parts()
    B = mats["B"].copy()
    B[:, 1] = B[:, 0]
    mats["B"] = B[:, :2]
    w.Ru = np.eye(2)
    with pytest.raises(mt.InputError, match=r"rank F = r .* is violated: rank 1 < 2"):
        mt.design(mt.Plant(**mats), w)


def test_not_stabilisable():
    n = 4
    A = np.diag([1.5, 0.5, 0.2, 0.1])
    B = np.array([[0.0], [1.0], [1.0], [0.0]])
    G = np.array([[0.0], [1.0], [0.0], [1.0]])
    p = mt.Plant(A, B, G, np.array([[0, 1.0, 0, 0]]), np.eye(n), np.zeros((n, 1)), np.eye(n),
                 state_names=["a", "b", "c", "e"])
    w = mt.Weights(np.eye(1), np.eye(2), np.eye(1), np.eye(1), np.eye(n))
    with pytest.raises(mt.InputError, match=r"\(A, B\) is not stabilisable: 1 unreachable mode.*lambda = 1.5 along a"):
        mt.design(p, w)


def test_invalid_options():
    p, w = make()
    with pytest.raises(mt.InputError, match="estimator must be"):
        mt.design(p, w, estimator="phi")
    with pytest.raises(mt.InputError, match="marginal must be"):
        mt.design(p, w, marginal="ignore")
    with pytest.raises(mt.InputError, match="gamma must be positive"):
        mt.design(p, w, gamma=-1)
    with pytest.raises(mt.InputError, match="gamma_tol must be in"):
        mt.design(p, w, gamma_tol=0)
    with pytest.raises(mt.InputError, match="weights must be a minimax_track.Weights"):
        mt.design(p, {"Ru": 1})


def test_infeasible_gamma_range():
    p, w = make()
    with pytest.raises(mt.InfeasibleError, match=r"no feasible gamma up to gamma_max = 0.001") as info:
        mt.design(p, w, gamma_max=1e-3)
    assert isinstance(info.value, np.linalg.LinAlgError)


finite = st.floats(-1e3, 1e3, allow_nan=False, width=64)
anyfloat = st.one_of(finite, st.sampled_from([0.0, 1e300, -1e300, np.nan, np.inf, 1e-300]))


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(1, 5), st.integers(1, 3), st.integers(1, 2), st.integers(1, 2),
       st.integers(1, 6), st.data())
def test_random_inputs_give_design_or_design_error(n, m, nd, r, p, data):
    """Random (also degenerate) inputs: either a verified design or a DesignError."""
    def mat(rows, cols):
        vals = data.draw(st.lists(anyfloat, min_size=rows * cols, max_size=rows * cols))
        return np.array(vals, dtype=float).reshape(rows, cols)

    try:
        plant = mt.Plant(mat(n, n), mat(n, m), mat(n, nd), mat(r, n), mat(p, n), mat(p, nd), np.eye(p))
        w = mt.Weights(np.eye(m), np.eye(2 * nd), np.eye(r), np.eye(nd), np.eye(p))
        marginal = data.draw(st.sampled_from(["raise", "allow"]))
        D = mt.design(plant, w, marginal=marginal)
    except mt.DesignError as exc:
        assert str(exc)
        return
    # A design that is returned is verified.
    assert np.isfinite(D.gamma) and D.gamma > 0
    for name in ("Kx", "Kr", "Kd", "KS2", "L"):
        assert np.all(np.isfinite(getattr(D, name)))
    assert max(abs(np.linalg.eigvals(D.phi - plant.B @ D.Kx2))) < 1
    assert D.report["mdare_residual"]["value"] <= 1e-8
