"""Every assumption of the paper is checked; bad input gives a DesignError naming the
condition and the measured value, never a crash."""

import re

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


# --- Input of the wrong kind: never cut, parsed or truncated into an answer -----------------

import warnings  # noqa: E402

from minimax_track import _convert  # noqa: E402
from minimax_track.pole_placement import solve_place  # noqa: E402
from support.designs import stand_in  # noqa: E402
from support.plants import small_plant  # noqa: E402


@pytest.fixture(scope="module")
def loop():
    plant = small_plant()
    return plant, stand_in(plant)


def raises_input_error(fn, match):
    """InputError matching ``match``, and no warning on the way (numpy's ComplexWarning
    was the only sign that complex input had been cut to its real part)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(mt.InputError, match=match) as info:
            fn()
    return info.value


WRONG_KIND = [
    (np.eye(2) + 1j, r"got complex values \(dtype complex128\); pass .real"),
    (np.eye(2, dtype=np.complex64), r"got complex values \(dtype complex64\)"),
    (np.array([["1", "0"], ["0", "1"]]), r"got strings \(dtype <U1\)"),
    (np.array([[1, "0"], [0, 1]], dtype=object), r"entry '0' \(str\) is not a real number"),
    ([[1.0, None], [0.0, 1.0]], r"entry None \(NoneType\) is not a real number"),
    ([[1.0, 0.0], [1.0]], "inhomogeneous"),
    (np.array([np.datetime64("2024-01-01")] * 4).reshape(2, 2), "got datetimes"),
]


@pytest.mark.parametrize("value, match", WRONG_KIND)
def test_matrix_of_the_wrong_kind(value, match):
    mats, _ = parts()
    mats["A"] = value
    raises_input_error(lambda: mt.Plant(**mats), "A must be a numeric matrix.*" + match)


@pytest.mark.parametrize("value, match", WRONG_KIND)
def test_signal_and_vector_of_the_wrong_kind(loop, value, match):
    """as_series (r, d) and as_vector (x0) refuse the same inputs as as_matrix."""
    plant, des = loop
    r = np.zeros((3, plant.r))
    flat = np.asarray(value, dtype=object).ravel() if isinstance(value, np.ndarray) else value
    raises_input_error(lambda: mt.simulate(plant, des, value, N=1),
                       "r must be a numeric signal.*" + match)
    raises_input_error(lambda: mt.simulate(plant, des, r, d=value),
                       "d must be a numeric signal.*" + match)
    if not isinstance(value, list):  # a ragged list stays ragged in x0; flattened here
        raises_input_error(lambda: mt.simulate(plant, des, r, x0=flat.astype(value.dtype)),
                           "x0 must be a numeric vector.*" + match)


def test_ragged_or_string_reference(loop):
    """A ragged or string r was a plain ValueError from numpy."""
    plant, des = loop
    raises_input_error(lambda: mt.simulate(plant, des, [[0.0, 0.0], [1.0]]),
                       "r must be a numeric signal: .*inhomogeneous")
    raises_input_error(lambda: mt.simulate(plant, des, [["a", "b"]] * 3),
                       r"r must be a numeric signal, got strings")
    raises_input_error(lambda: mt.monte_carlo(plant, des, [["a", "b"]] * 3, realisations=2),
                       r"r must be a numeric signal, got strings")


def test_real_inputs_of_every_dtype_still_work(loop):
    """The refusal is by kind: bool, integer, float32 and object arrays of real numbers
    are converted exactly as before."""
    plant, des = loop
    N = 4
    base = mt.simulate(plant, des, np.ones((N + 1, plant.r)))
    for r in (np.ones((N + 1, plant.r), dtype=bool), np.ones((N + 1, plant.r), dtype=np.int8),
              np.ones((N + 1, plant.r), dtype=np.float32), [[1, 1.0]] * (N + 1),
              np.ones((N + 1, plant.r), dtype=object)):
        np.testing.assert_array_equal(mt.simulate(plant, des, r).x, base.x)


@pytest.mark.parametrize("dt, match", [
    ("abc", r"dt must be a real number, got 'abc' \(str\)"),
    ("0.1", r"dt must be a real number, got '0.1' \(str\)"),
    (True, r"dt must be a real number, got True \(bool\)"),
    (0.1 + 0j, r"dt must be a real number"),
    ([0.1], r"dt must be a real number"),
    (np.inf, "dt must be finite, got inf"),
    (np.nan, "dt must be finite, got nan"),
    (0.0, "dt must be positive, got 0.0"),
    (-0.01, "dt must be positive, got -0.01"),
])
def test_plant_dt(dt, match):
    mats, _ = parts()
    raises_input_error(lambda: mt.Plant(**mats, dt=dt), match)


def test_plant_dt_accepted():
    mats, _ = parts()
    assert mt.Plant(**mats).dt is None
    assert mt.Plant(**mats, dt=np.float64(0.01)).dt == 0.01
    assert mt.Plant(**mats, dt=1).dt == 1.0 and isinstance(mt.Plant(**mats, dt=1).dt, float)
    assert mt.Plant(**mats, dt=np.array(0.5)).dt == 0.5


# Every integer option of the public API, with its name and allowed range: checked by one
# helper (_convert.as_int), so they refuse the same things with the same message.
def _integer_options(loop):
    plant, des = loop
    r = np.zeros((6, plant.r))
    A, B = plant.A, plant.B
    return {
        "N": (lambda v: mt.simulate(plant, des, np.zeros(plant.r), N=v), "[0, 2**63 - 2]"),
        "seed": (lambda v: mt.simulate(plant, des, r, seed=v), "[0, 2**64 - 1]"),
        "realisations": (lambda v: mt.monte_carlo(plant, des, r, realisations=v), "[1, 2**63 - 1]"),
        "threads": (lambda v: mt.monte_carlo(plant, des, r, realisations=2, threads=v), "[1, 1024]"),
        "mc seed": (lambda v: mt.monte_carlo(plant, des, r, realisations=2, seed=v), "[0, 2**64 - 1]"),
        "mc N": (lambda v: mt.monte_carlo(plant, des, np.zeros(plant.r), N=v, realisations=2),
                 "[0, 2**63 - 2]"),
        "max_iter": (lambda v: mt.solve_dare(A, B, np.eye(4), np.eye(2), max_iter=v),
                     "[-2**31, 2**31 - 1]"),
        "max_sweeps": (lambda v: solve_place(A, B, [0.1, 0.2, 0.3, 0.4], max_sweeps=v),
                       "[-2**31, 2**31 - 1]"),
    }


OPTION_NAMES = ["N", "seed", "realisations", "threads", "mc seed", "mc N", "max_iter",
                "max_sweeps"]


@pytest.mark.parametrize("option", OPTION_NAMES)
@pytest.mark.parametrize("value, match", [
    (2.0, r"must be an integer, got 2.0 \(float\)"),
    (1e3, r"must be an integer, got 1000.0 \(float\)"),
    (True, "must be an integer, got the bool True"),
    (np.bool_(False), "must be an integer, got the bool False"),
    ("3", r"must be an integer, got '3' \(str\)"),
    (np.array([3]), r"must be an integer, got array\(\[3\]\) \(ndarray\)"),
    (2**64, "must be an integer in "),
    (-2**64, "must be an integer in "),
])
def test_integer_options(loop, option, value, match):
    fn, allowed = _integer_options(loop)[option]
    name = option.split()[-1]
    err = raises_input_error(lambda: fn(value), f"^{name} {match}")
    if "in " in match:
        assert f"in {allowed}, got {value}" in str(err)


@pytest.mark.parametrize("option, value", [
    ("threads", 2**40), ("threads", 0), ("threads", -1), ("threads", 1025),
    ("realisations", 0), ("realisations", -5), ("realisations", 2**63),
    ("seed", -1), ("N", -1), ("mc N", -1), ("max_iter", 2**40),
])
def test_integer_option_out_of_range(loop, option, value):
    """threads=2**40 was a TypeError from pybind11; max_iter=2**40 too."""
    fn, allowed = _integer_options(loop)[option]
    name = option.split()[-1]
    raises_input_error(lambda: fn(value),
                       rf"^{name} must be an integer in {re.escape(allowed)}, got {value}$")


def test_integer_options_accept_numpy_integers(loop):
    plant, des = loop
    r = np.zeros((6, plant.r))
    mc = mt.monte_carlo(plant, des, r, realisations=np.uint8(3), threads=np.int64(2),
                        seed=np.uint64(2**64 - 1))
    assert mc.rms.shape == (3, plant.r) and mc.seeds[0] == mt.realisation_seed(2**64 - 1, 0)
    res = mt.simulate(plant, des, np.zeros(plant.r), N=np.int32(5), seed=np.int16(4))
    assert res.N == 5
    assert mt.solve_dare(plant.A, plant.B, np.eye(4), np.eye(2), max_iter=np.int8(60)).X.shape == (4, 4)


def test_as_int_and_as_float():
    assert _convert.as_int(np.int64(7), "k", 0, 7) == 7 and type(_convert.as_int(np.int64(7), "k")) is int
    assert _convert.as_int(np.array(3), "k") == 3  # a 0-d integer array has __index__
    with pytest.raises(mt.InputError, match=r"^k must be an integer >= 1, got 0$"):
        _convert.as_int(0, "k", 1)
    with pytest.raises(mt.InputError, match=r"^k must be an integer <= 5, got 6$"):
        _convert.as_int(6, "k", maximum=5)
    assert _convert.as_float(np.float32(0.5), "x") == 0.5
    assert _convert.as_float(-2, "x") == -2.0
    with pytest.raises(mt.InputError, match="x must be positive"):
        _convert.as_float(-2, "x", positive=True)


@pytest.mark.parametrize("kw, match", [
    (dict(tol="1e-12"), r"tol must be a real number, got '1e-12' \(str\)"),
    (dict(tol=np.nan), "tol must be finite, got nan"),
    (dict(residual_tol=np.inf), "residual_tol must be finite, got inf"),
    (dict(residual_tol=1j), "residual_tol must be a real number"),
])
def test_float_options_of_the_core(kw, match):
    """Float options set through _convert.core_options: a string was parsed, NaN passed."""
    p = small_plant()
    raises_input_error(lambda: mt.solve_dare(p.A, p.B, np.eye(4), np.eye(2), **kw), match)
