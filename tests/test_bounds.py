"""l-infinity bounds (bounds.py): the exact l1 gains are attained by the sign-of-impulse-
response input and never exceeded by bounded inputs, the paper's (21) and (23) lie above
them, Theorem 2's ramp error equals simulation, bad input is refused."""

import warnings

import numpy as np
import pytest

import minimax_track as mt
from minimax_track import bounds
from minimax_track.errors import InputError, UnboundedWarning
from minimax_track.loop_statespace import loop_channels
from minimax_track.scenarios import quadrotor_spiral as quad
from support.designs import real_design, stand_in
from support.plants import small_plant

GROUPS = ("r", "dr", "d", "w", "v")


@pytest.fixture(scope="module")
def small():
    plant = small_plant()
    return plant, real_design(plant)


@pytest.fixture(scope="module")
def quadrotor():
    return quad.design_quadrotor()


def impulse_response(A, B, C, D, N):
    """h(0) = D, h(t) = C A^(t-1) B for t = 1..N: (N+1, p, m)."""
    h, X = [D], B
    for _ in range(N):
        h.append(C @ X)
        X = A @ X
    return np.array(h)


def run_loop(A, B, C, D, q):
    """Outputs (N, p) of the loop recursion for inputs q (N, m), from rest."""
    s, out = np.zeros(A.shape[0]), []
    for qk in q:
        out.append(C @ s + D @ qk)
        s = A @ s + B @ qk
    return np.array(out)


def group_sizes(plant):
    return dict(r=plant.r, dr=plant.r, d=plant.nd, w=plant.nd, v=plant.nv)


# --- peak_gain and decay_bound on small systems -------------------------------------------

@pytest.mark.parametrize("a", [0.8, -0.8, 0.95])
def test_first_order_closed_form(a):
    # 1 / (1 - a z^-1): D = 1, C A^k B = a^(k+1), l1 = 1 / (1 - |a|).
    g = bounds.peak_gain((a, 1.0, a, 1.0), tol=1e-10)
    exact = 1 / (1 - abs(a))
    assert g.lower[0, 0] <= exact * (1 + 1e-14) and g.upper[0, 0] >= exact * (1 - 1e-14)
    assert g.upper[0, 0] - g.lower[0, 0] <= 1e-10 * exact


def test_statespace_and_tuple_agree():
    control = pytest.importorskip("control")
    rng = np.random.default_rng(0)
    A = rng.standard_normal((4, 4))
    A *= 0.9 / max(abs(np.linalg.eigvals(A)))
    B, C, D = rng.standard_normal((4, 2)), rng.standard_normal((3, 4)), rng.standard_normal((3, 2))
    g1 = bounds.peak_gain((A, B, C, D))
    g2 = bounds.peak_gain(control.ss(A, B, C, D, 0.1))
    np.testing.assert_array_equal(g1.upper, g2.upper)
    # Against the direct sum (0.9-stable: 2000 terms leave < 1e-80).
    ref = np.abs(impulse_response(A, B, C, D, 2000)).sum(axis=0)
    assert np.all(g1.lower <= ref * (1 + 1e-12)) and np.all(ref <= g1.upper * (1 + 1e-12))
    np.testing.assert_allclose(g1.row_upper, g1.upper.sum(axis=1), rtol=1e-14)
    with pytest.raises(InputError, match="discrete-time"):
        bounds.peak_gain(control.ss(A, B, C, D))


def test_decay_bound_holds_on_powers():
    rng = np.random.default_rng(2)
    A = rng.standard_normal((6, 6))
    A *= 0.9 / max(abs(np.linalg.eigvals(A)))
    for R in (None, 0.92, 0.99):
        b = bounds.decay_bound(A, R)
        assert b.radius < b.R < 1
        P, worst = np.eye(6), 0.0
        for k in range(201):
            worst = max(worst, np.linalg.norm(P, 2) / (b.K * b.R ** k))
            P = A @ P
        assert worst <= 1 + 1e-12  # rounding of the powers only


@pytest.mark.parametrize("R_sigma, match", [(0.5, "must exceed the spectral radius"),
                                            (1.0, r"in \(0, 1\)"), (np.nan, "finite")])
def test_decay_bound_refuses_R_sigma(R_sigma, match):
    with pytest.raises(InputError, match=match):
        bounds.decay_bound(np.diag([0.9, 0.2]), R_sigma)


def test_unstable_system_refused_or_infinite():
    with pytest.raises(InputError, match="spectral radius is 1.1"):
        bounds.decay_bound(np.diag([1.1, 0.2]))
    # A seen unstable mode: infinite gain, named; an unseen one is removed.
    g = bounds.peak_gain((np.diag([1.1, 0.5]), np.eye(2), np.eye(2), np.zeros((2, 2))))
    assert np.isinf(g.upper[0, 0]) and abs(g.lower[1, 1] - 2) < 1e-8 and g.upper[0, 1] == 0
    assert [(u.output, u.input) for u in g.unbounded] == [(0, 0)]
    assert "lambda = 1.1" in g.unbounded[0].modes
    with pytest.raises(InputError, match="NaN|finite"):
        bounds.peak_gain((np.nan, 1.0, 1.0, 0.0))
    with pytest.raises(InputError, match="rtol"):
        bounds.peak_gain((0.5, 1.0, 1.0, 0.0), tol=0.0)


# --- the loop's exact bound: attained, never exceeded --------------------------------------

def test_sign_input_attains_the_bound(small):
    # u_j(k) = b_j sign(h_ij(N - k)) for every input of every group gives
    # e_i(N) = sum_j b_j sum_{t<=N} |h_ij(t)|, the bound up to the tail after N terms.
    plant, des = small
    A, B, C, D = loop_channels(plant, des, GROUPS, ("e",))
    sizes = group_sizes(plant)
    b = {"r": 0.5, "dr": 0.1, "d": 0.3, "w": 0.05, "v": 0.02}
    bound = bounds.error_bound(des, **{f"{g}_max": v for g, v in b.items()})
    bvec = np.concatenate([np.full(sizes[g], b[g]) for g in GROUPS])
    N = 1500
    h = impulse_response(A, B, C, D, N)
    assert np.abs(h[-1]).max() < 1e-12 * np.abs(h).max()  # the truncation is negligible
    for i in range(plant.r):
        q = bvec * np.sign(h[::-1, i, :])  # q_k = b sign(h_i(N - k)), k = 0..N
        e = run_loop(A, B, C, D, q)[N, i]
        # tol 1e-9 of the gains, plus rounding of 1500 steps.
        assert abs(e - bound[i]) <= 1e-8 * bound[i]


def test_sign_input_through_simulate(small):
    # The same through mt.simulate for the disturbance (d) and the sensor noise (v), the
    # groups it takes as free signals: |e_i(N)| reaches the bound of those two groups.
    plant, des = small
    A, B, C, D = loop_channels(plant, des, ("d", "v"), ("e",))
    bound = bounds.error_bound(des, d_max=0.3, v_max=0.02)
    N = 1200
    h = impulse_response(A, B, C, D, N)
    bvec = np.concatenate([np.full(plant.nd, 0.3), np.full(plant.nv, 0.02)])
    for i in range(plant.r):
        q = bvec * np.sign(h[:0:-1, i, :])  # k = 0..N-1 drives yr_N (h(0) = D = 0 here)
        sim = mt.simulate(plant, des, np.zeros((N + 1, plant.r)), d=q[:, :plant.nd],
                          v=q[:, plant.nd:])
        assert abs(abs(sim.yr[N, i]) - bound[i]) <= 1e-8 * bound[i]


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_random_bounded_inputs_stay_below(small, seed):
    plant, des = small
    A, B, C, D = loop_channels(plant, des, GROUPS, ("e",))
    rng = np.random.default_rng(seed)
    b = dict(r=rng.uniform(0, 1, plant.r), dr=rng.uniform(0, 0.2, plant.r),
             d=rng.uniform(0, 0.5, plant.nd), w=0.05, v=0.01)
    bound = bounds.error_bound(des, **{f"{g}_max": v for g, v in b.items()})
    sizes = group_sizes(plant)
    bvec = np.concatenate([np.broadcast_to(b[g], (sizes[g],)) for g in GROUPS])
    N = 2000
    for q in (bvec * rng.uniform(-1, 1, (N, bvec.size)),   # uniform inside the box
              bvec * rng.choice([-1.0, 1.0], (N, bvec.size))):  # random corners
        e = run_loop(A, B, C, D, q)
        assert np.all(np.abs(e).max(axis=0) <= bound)
        assert np.abs(e).max(axis=0).min() > 0.05 * bound.min()  # not a vacuous test


def test_paper_bounds_above_exact(small):
    plant, des = small
    pb = bounds.paper_bounds(des, r_max=1.0, dr=[0.01, -0.02], d_max=0.1, w_max=0.01,
                             v_max=0.01)
    assert pb.state_paper >= pb.state_exact.max() and pb.error_paper >= pb.error_exact.max()
    assert pb.state_ratio > 1 and pb.error_ratio > 1
    assert "state (21)" in str(pb) and "ratio" in str(pb)
    # The exact state bound is the l1 gain of the reference sequence (increments included):
    # the sum of |x_i| over the response to a unit impulse r_t = e_j, from mt.simulate.
    T, N = 5, 1500
    r = np.zeros((N + 1, plant.r))
    r[T, 0] = 1.0
    x = mt.simulate(plant, des, r).x
    one = bounds.paper_bounds(des, r_max=[1.0, 0.0])
    np.testing.assert_allclose(np.abs(x).sum(axis=0), one.state_exact, rtol=1e-8)
    with pytest.raises(InputError, match="R_sigma"):
        bounds.paper_bounds(des, r_max=1.0, R_sigma=1.5)


# --- Theorem 2: the ramp's steady error ---------------------------------------------------

def test_ramp_error_equals_simulation(small):
    plant, des = small
    dr, d, N = np.array([0.01, -0.02]), np.array([0.3, -0.1]), 3000
    r = np.array([1.0, 2.0]) + np.arange(N + 1)[:, None] * dr
    sim = mt.simulate(plant, des, r, d=d)
    e = bounds.ramp_error(des, dr, d)
    assert np.abs(e).min() > 1e-3  # a real offset, not zero
    np.testing.assert_allclose(sim.yr[N] - r[N], e, rtol=1e-9, atol=1e-13)


def test_ramp_error_refuses_a_growing_error():
    # Half the reference gain: a constant reference leaves an error, so a ramp's grows.
    plant = small_plant()
    des = stand_in(plant)
    des.Kr, des.plant = 0.5 * des.Kr, plant
    with pytest.raises(InputError, match="grows"):
        bounds.ramp_error(des, [0.01, 0.0])
    with pytest.raises(InputError, match="dr"):
        bounds.ramp_error(real_design(plant), [np.nan, 0.0])


@pytest.mark.parametrize("kw, match", [(dict(d_max=np.nan), "d_max must be finite and >= 0"),
                                       (dict(v_max=-1.0), "v_max must be finite and >= 0"),
                                       (dict(r_max=np.inf), "r_max must be finite"),
                                       (dict(w_max=[1.0, 2.0, 3.0]), "w_max must be a scalar")])
def test_bad_bounds_refused(small, kw, match):
    with pytest.raises(InputError, match=match):
        bounds.error_bound(small[1], **kw)


# --- the quadrotor ------------------------------------------------------------------------

def test_quadrotor_spiral_offset(quadrotor):
    # The spiral's constant altitude (and yaw) offset comes out of Theorem 2's formula:
    # mt.simulate with the wind fixed in the body frame gives it to rounding, and the
    # scenario's run (wind fixed in the earth frame, rotated with the yaw) gives the same
    # altitude offset: the vertical wind does not rotate with the yaw.
    Ts = quad.TS
    dr = np.array([0.0, 0.0, quad.SPIRAL["psi_rate"] * Ts, quad.SPIRAL["z_rate"] * Ts])
    e = bounds.ramp_error(quadrotor, dr, d=np.array(quad.D_EARTH))
    r = quad.spiral_reference(120.0)
    sim = mt.simulate(quadrotor.plant, quadrotor, r, d=np.array(quad.D_EARTH))
    np.testing.assert_allclose(sim.yr[-1] - r[-1], e, rtol=1e-7, atol=1e-10)
    assert -0.02 < e[3] < -0.005  # about -1.2 cm while climbing at 10 cm/s
    run = quad.run(quadrotor, duration=120.0, wind=False, sensor_noise=False)
    assert abs((run.yr[-1] - r[-1])[3] - e[3]) < 1e-9


def test_quadrotor_gains_name_the_unexcited_modes(quadrotor):
    # ERRATA E11: estimator modes at 1 that the filter's noise model does not excite are
    # reached by sensor noise on the accelerometers and seen by the error: those channels
    # are unbounded and named; every other group is finite.
    g = bounds.loop_peak_gains(quadrotor)
    for grp in ("r", "dr", "d", "w"):
        assert np.all(np.isfinite(g.upper[grp])) and not g.unbounded[grp]
    assert g.unbounded["v"] and all("lambda = 1" in u for u in g.unbounded["v"])
    assert np.isinf(g.upper["v"]).sum() == len(g.unbounded["v"])
    # Checked on the impulse response itself: an infinite channel's terms do not decay
    # (a random walk: measured 6.25e-4 per step), a finite channel's partial sums stay
    # below its bound (structurally zero channels sum rounding either way: 1e-10 of the
    # largest gain).
    A, B, C, D = loop_channels(quadrotor.plant, quadrotor, ("v",), ("e",))
    h = impulse_response(A, B, C, D, 20000)
    inf = np.isinf(g.upper["v"])
    assert np.all(np.abs(h[-1])[inf] > 1e-5)
    slack = 1e-10 * g.upper["v"][~inf].max()
    assert np.all(np.abs(h).sum(axis=0)[~inf] <= g.upper["v"][~inf] * (1 + 1e-12) + slack)
    finite = bounds.error_bound(quadrotor, d_max=0.15, w_max=0.02)
    assert np.all(np.isfinite(finite))
    with pytest.warns(UnboundedWarning, match="v"):
        assert np.isinf(bounds.error_bound(quadrotor, v_max=1.0)).any()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        pb = bounds.paper_bounds(quadrotor, r_max=0.1, dr=[0, 0, 0.2 * quad.TS, -0.1 * quad.TS],
                                 d_max=0.15, w_max=0.02)
    assert pb.state_paper >= pb.state_exact.max() and pb.error_paper >= pb.error_exact.max()


def test_loop_peak_gains_bound_refuses_bad_bounds():
    # A public method: bad bounds are InputErrors naming the group, not numpy errors.
    from support.designs import real_design
    from support.plants import small_plant
    design = real_design(small_plant(seed=3))
    gains = mt.loop_peak_gains(design, ("d",))
    nd = design.plant.nd
    np.testing.assert_allclose(gains.bound({"d": 0.2}), gains.bound({"d": np.full(nd, 0.2)}))
    np.testing.assert_allclose(gains.bound({"d": [0.2] * nd}), gains.bound({"d": 0.2}))
    for bad, match in (({"x": 1.0}, "input group 'x'"), ({"d": -1.0}, "finite and >= 0"),
                       ({"d": np.nan}, "finite and >= 0"), ({"d": [1.0] * (nd + 1)}, "bounds"),
                       ([("d", 1.0)], "dict")):
        with pytest.raises(mt.InputError, match=match):
            gains.bound(bad)


def test_paper_bounds_text_without_an_error():
    from support.designs import real_design
    from support.plants import small_plant
    b = mt.paper_bounds(real_design(small_plant(seed=3)), r_max=1.0)
    assert np.isnan(b.error_ratio) and "no ratio" in str(b) and "nan" not in str(b)
