"""The quadrotor model of Section V (shared/quadrotor.md): linearisation, sampling,
structural properties, and agreement of the nonlinear sampled plant with the linear one."""

import math

import numpy as np
import pytest
import scipy.linalg

import minimax_track as mt
from minimax_track import _core
from minimax_track.models import (
    body_from_earth, check_jacobian, params_dict, quadrotor, quadrotor_continuous,
    quadrotor_derivative, quadrotor_jacobian_fd, quadrotor_nonlinear, quadrotor_params,
    rotation_body_to_earth,
)

TS = 0.0125
U, V, W, P, Q, R, PHI, THETA, PSI, Z = range(4, 14)


@pytest.fixture(scope="module")
def plant():
    return quadrotor(TS)


def test_default_parameters_match_quadrotor_md():
    p = params_dict()
    # quadrotor.md rounds to 4 digits.
    assert p["n0"] == pytest.approx(492.2, abs=0.05)
    assert p["b"] == pytest.approx(5.061e-6, rel=1e-3)
    assert p["k"] == pytest.approx(7.015e-8, rel=1e-3)
    assert p["n_min"] == pytest.approx(1500 * 2 * math.pi / 60)
    assert p["n_max"] == pytest.approx(7500 * 2 * math.pi / 60)
    assert p["n0"] == pytest.approx(math.sqrt(p["mass"] * p["g"] / (4 * p["b"])), rel=1e-15)


def test_continuous_eigenvalues_four_at_minus_20_ten_at_zero():
    Ac, _, _ = quadrotor_continuous()
    ev = np.linalg.eigvals(Ac)
    # The zeros form Jordan blocks up to size 3 (u <- theta <- Q), whose computed
    # eigenvalues may move by ~(eps ||Ac||)^(1/3) ~ 1e-5: 1e-4 allows that and no more.
    assert np.sum(np.abs(ev + 20.0) < 1e-4) == 4
    assert np.sum(np.abs(ev) < 1e-4) == 10


def test_jacobian_matches_finite_differences():
    # Central differences: truncation ~h^2 f'''/6 with h ~ 5e-4 on rotor speeds, rounding
    # ~eps |f| / h; both far below 1e-7 of the largest entry.
    err = check_jacobian()
    assert all(e < 1e-7 for e in err.values()), err
    # Same check with a different step, so an error in one FD step size cannot hide.
    Ac, Bc, Gc = quadrotor_continuous()
    Af, Bf, Gf = quadrotor_jacobian_fd(h_rel=1e-5)
    assert np.max(np.abs(Af - Ac)) <= 1e-7 * np.max(np.abs(Ac))
    assert np.max(np.abs(Bf - Bc)) <= 1e-7 * np.max(np.abs(Bc))
    np.testing.assert_allclose(Gf, Gc, atol=1e-9)


def test_jacobian_sign_conventions():
    Ac, Bc, _ = quadrotor_continuous()
    d_pitch, d_roll, d_yaw, d_asc = np.eye(4)
    # Ascend: more thrust, body z points down, so w' < 0. Pitch: front motor faster, Q' > 0.
    assert (Ac @ Bc @ d_asc)[W] < 0
    assert (Ac @ Bc @ d_pitch)[Q] > 0
    assert (Ac @ Bc @ d_roll)[P] > 0
    assert (Ac @ Bc @ d_yaw)[R] > 0  # motors 1 and 3 give positive yaw torque


@pytest.mark.parametrize("Zpos,psi", [(0.0, 0.0), (-5.0, 1.2)])
def test_hover_is_an_equilibrium(Zpos, psi):
    x = np.zeros(14)
    x[Z], x[PSI] = Zpos, psi  # any height and heading
    f = quadrotor_derivative(x)
    assert np.max(np.abs(f)) < 1e-12  # rounding of m g - T with g ~ 10
    nl = quadrotor_nonlinear(TS)
    x1 = nl.step(x, np.zeros(4), np.zeros(3))
    assert np.max(np.abs(x1 - x)) < 1e-12
    np.testing.assert_allclose(nl.measure(x, np.zeros(3))[4:7], 0, atol=1e-12)


def test_zoh_matches_scipy_expm(plant):
    Ac, Bc, Gc = quadrotor_continuous()
    M = np.zeros((21, 21))
    M[:14, :14], M[:14, 14:18], M[:14, 18:] = Ac, Bc, Gc
    E = scipy.linalg.expm(M * TS)
    for mine, ref in ((plant.A, E[:14, :14]), (plant.B, E[:14, 14:18]), (plant.G, E[:14, 18:])):
        assert np.max(np.abs(mine - ref)) <= 1e-12 * np.max(np.abs(ref))


def test_output_equation_structure(plant):
    Ac, _, Gc = quadrotor_continuous()
    np.testing.assert_array_equal(plant.C[4:7], Ac[4:7])
    np.testing.assert_array_equal(plant.H[4:7], Gc[4:7])
    assert np.count_nonzero(plant.H) == 3
    assert plant.C[13, Z] == -1.0
    np.testing.assert_allclose(np.diag(plant.V), plant.sensor_std)
    np.testing.assert_allclose(plant.sensor_std[:4], 0.01 * plant.params["n0"])
    assert plant.sensor_std[10] == pytest.approx(math.radians(0.5))
    assert plant.state_names[U] == "u" and plant.dt == TS


def test_CrB_rank_4_with_entries_near_1e7(plant):
    CrB = plant.Cr @ plant.B
    s = np.linalg.svd(CrB, compute_uv=False)
    # Relative rank tolerance: the entries are ~1e-7, an absolute 1e-10 would be meaningless.
    assert np.sum(s > 1e-10 * s[0]) == 4
    assert 1e-8 < s[-1] and s[0] < 1e-6
    # Leading term of the ZOH series sum_j Ac^j Bc Ts^(j+1)/(j+1)! for each chain of
    # integrators, from the parameters by hand; the next term is -20 Ts/(rd+1) relative
    # (the motor lag, <= 6.25 %), so 10 % tolerance.
    p = params_dict()
    lbn = 2 * p["arm"] * p["b"] * p["n0"]
    expected = np.diag([
        -p["g"] * lbn * 2 / (p["Iy"] * p["tau"]) * TS**4 / 24,   # u from pitch, rd 4
        p["g"] * lbn * 2 / (p["Ix"] * p["tau"]) * TS**4 / 24,    # v from roll, rd 4
        8 * p["k"] * p["n0"] / (p["Iz"] * p["tau"]) * TS**3 / 6,  # psi from yaw, rd 3
        -8 * p["b"] * p["n0"] / (p["mass"] * p["tau"]) * TS**3 / 6,  # Z from ascend, rd 3
    ])
    np.testing.assert_allclose(np.diag(CrB), np.diag(expected), rtol=0.1)
    assert np.max(np.abs(CrB - np.diag(np.diag(CrB)))) < 1e-12 * s[0]  # decoupled


def test_observability_rank_12_unobservable_u_v(plant):
    A, C = plant.A, plant.C
    # Kalman test: the singular values drop from ~5e-3 to ~1e-17 (relative).
    s = np.linalg.svd(np.vstack([C @ np.linalg.matrix_power(A, k) for k in range(14)]),
                      compute_uv=False)
    assert np.sum(s > 1e-10 * s[0]) == 12
    # PBH at the eigenvalue 1: the unobservable subspace is exactly span(e_u, e_v).
    _, s1, Vt = np.linalg.svd(np.vstack([A - np.eye(14), C]))
    assert np.sum(s1 > 1e-10 * s1[0]) == 12
    null = Vt[-2:]
    assert np.linalg.norm(null[:, [U, V]], 2) == pytest.approx(1.0, abs=1e-10)
    assert np.max(np.abs(np.delete(null, [U, V], axis=1))) < 1e-10
    # The motor eigenvalue exp(-20 Ts) is observable (the rotor speeds are measured).
    lam = math.exp(-20 * TS)
    assert np.linalg.matrix_rank(np.vstack([A - lam * np.eye(14), C])) == 14


def _perturbation(seed=0):
    rng = np.random.default_rng(seed)
    x = rng.standard_normal(14) * np.r_[[10.0] * 4, [0.5] * 3, [0.5] * 3, [0.1] * 3, 1.0]
    return x, rng.standard_normal(4) * 10, rng.standard_normal(3) * 0.1


def test_nonlinear_step_agrees_with_linear_to_first_order(plant):
    nl = quadrotor_nonlinear(TS)
    x0, u0, d0 = _perturbation()

    def mismatch(eps):
        x, u, d = eps * x0, eps * u0, eps * d0
        lin = plant.A @ x + plant.B @ u + plant.G @ d
        return np.max(np.abs(nl.step(x, u, d) - lin)), np.max(np.abs(lin - x))

    # The difference is the second-order Taylor remainder (products such as R v, Q w,
    # n_i^2, sin/cos): it must scale like eps^2, i.e. by 4 when eps halves. RK4 adds
    # ~1e-7 of the state change (~1e-11 here), far below the 1e-7-level remainder at
    # these eps, so it does not spoil the ratio.
    e1, dx1 = mismatch(1e-2)
    e2, _ = mismatch(5e-3)
    assert 3.6 < e1 / e2 < 4.4, (e1, e2)
    assert e1 < 1e-4 * dx1  # measured 7e-6: small against the step itself


def test_nonlinear_measurement_agrees_with_linear_to_first_order(plant):
    nl = quadrotor_nonlinear(TS)
    x0, _, d0 = _perturbation(1)

    def mismatch(eps):
        x, d = eps * x0, eps * d0
        lin = plant.C @ x + plant.H @ d
        return np.max(np.abs(nl.measure(x, d) - lin)), np.max(np.abs(lin))

    e1, y1 = mismatch(1e-3)
    e2, _ = mismatch(5e-4)
    assert 3.6 < e1 / e2 < 4.4, (e1, e2)  # second-order remainder again
    assert e1 < 1e-4 * y1  # measured 1.1e-5
    y = nl.measure(x0, d0)
    np.testing.assert_array_equal(nl.track(x0), x0[[U, V, PSI, Z]])
    assert y[13] == -x0[Z]
    np.testing.assert_array_equal(y[:4], x0[:4])


def test_rk4_substeps_converged():
    x0, u0, d0 = _perturbation(2)
    x0 = 3 * x0  # a large manoeuvre, where the nonlinearity matters
    coarse = quadrotor_nonlinear(TS, substeps=4).step(x0, u0, d0)
    fine = quadrotor_nonlinear(TS, substeps=64).step(x0, u0, d0)
    one = quadrotor_nonlinear(TS, substeps=1).step(x0, u0, d0)
    change = np.max(np.abs(fine - x0))
    # RK4 error ~ (20 h)^4: 4 substeps give ~1e-7 of the step change, 1 substep ~256 times
    # more. The second assertion shows the first one can fail.
    assert np.max(np.abs(coarse - fine)) < 1e-6 * change
    assert np.max(np.abs(one - fine)) > 10 * np.max(np.abs(coarse - fine))


def test_rotor_saturation_clamps():
    p = params_dict()
    lo, hi = p["n_min"] - p["n0"], p["n_max"] - p["n0"]
    nl = quadrotor_nonlinear(TS)
    x = np.zeros(14)
    delta = np.array([1e5, 0, 0, 0])  # pitch: motor 1 up, motor 3 down, far beyond range
    for _ in range(160):  # 2 s = 40 tau
        x = nl.step(x, delta, np.zeros(3))
        assert lo - 1e-9 <= x[:4].min() and x[:4].max() <= hi + 1e-9
    assert x[0] == pytest.approx(hi, abs=1e-6)
    assert x[2] == pytest.approx(lo, abs=1e-6)
    f = quadrotor_derivative(np.zeros(14), delta)
    assert f[0] == pytest.approx(hi / p["tau"]) and f[2] == pytest.approx(lo / p["tau"])


def test_parameter_override():
    base, heavy = quadrotor(TS), quadrotor(TS, mass=1.0)
    n0 = math.sqrt(1.0 * 9.81 / (4 * params_dict()["b"]))
    assert heavy.params["n0"] == pytest.approx(n0)
    Ac_base, _, _ = quadrotor_continuous()
    Ac_heavy, _, _ = quadrotor_continuous(mass=1.0)
    # w' = -T/m: dT/dn = 2 b n0 grows by sqrt(2), 1/m halves.
    assert Ac_heavy[W, 0] == pytest.approx(Ac_base[W, 0] * math.sqrt(2) / 2)
    assert not np.allclose(heavy.B, base.B)
    Ac_slow, _, _ = quadrotor_continuous(tau=0.1)
    assert np.sum(np.abs(np.linalg.eigvals(Ac_slow) + 10.0) < 1e-6) == 4
    p = quadrotor_params(arm=0.2)
    assert p.arm == 0.2 and quadrotor_params(p, Ix=3e-3).arm == 0.2
    assert quadrotor_nonlinear(TS, mass=1.0).n0 == pytest.approx(n0)


def test_invalid_parameters_raise_input_error():
    with pytest.raises(mt.InputError, match="unknown quadrotor parameter"):
        quadrotor(TS, mas=1.0)
    with pytest.raises(mt.InputError, match="n_max"):
        quadrotor(TS, n_max=400.0)  # below hover speed 492
    with pytest.raises(mt.InputError, match="mass"):
        quadrotor_params(mass=-1)
    with pytest.raises(mt.InputError, match="Ts"):
        quadrotor(0.0)
    with pytest.raises(mt.InputError, match="substeps"):
        quadrotor_nonlinear(TS, substeps=0)
    with pytest.raises(mt.InputError):
        quadrotor_nonlinear(TS).step(np.zeros(13), np.zeros(4), np.zeros(3))


def test_euler_singularity_is_reported():
    x = np.zeros(14)
    x[THETA] = math.pi / 2
    with pytest.raises(mt.NumericalError, match="cos theta"):
        quadrotor_derivative(x)


def test_rotation_body_from_earth():
    Rm = rotation_body_to_earth(0.3, -0.2, 1.1)
    np.testing.assert_allclose(Rm.T @ Rm, np.eye(3), atol=1e-15)
    assert np.linalg.det(Rm) == pytest.approx(1.0)
    # Nose pointing east (psi = 90 deg): north wind comes from the body's left (-y).
    np.testing.assert_allclose(body_from_earth(0, 0, math.pi / 2, [1, 0, 0]), [0, -1, 0],
                               atol=1e-15)
    d_E = np.array([0.15, 0.05, -0.05])
    np.testing.assert_allclose(body_from_earth(0.3, -0.2, 1.1, d_E), Rm.T @ d_E, atol=1e-15)


def test_nonlinear_plant_is_a_bound_plant_model():
    nl = quadrotor_nonlinear(TS)
    assert isinstance(nl, _core.PlantModel)
    assert (nl.n, nl.m, nl.nd, nl.p, nl.r) == (14, 4, 3, 14, 4)
    twin = nl.clone()
    assert twin is not nl and isinstance(twin, _core.QuadrotorPlant)
    x0, u0, d0 = _perturbation(3)
    np.testing.assert_array_equal(twin.step(x0, u0, d0), nl.step(x0, u0, d0))
