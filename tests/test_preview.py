"""Preview tracking (ERRATA E9, N5): the preview law equals the paper's on ramps for every
window, agrees with the finite-horizon optimum (reference known over the whole horizon) in
the interior of a long horizon, helps on a sinusoid, and its runtime controller, simulator,
Monte Carlo and state space agree; bad windows are InputErrors naming the lengths."""

import numpy as np
import pytest

import minimax_track as mt
from minimax_track.controller import Controller
from minimax_track.loop_statespace import closed_loop_matrices, closed_loop_statespace
from minimax_track.montecarlo import monte_carlo
from minimax_track.preview import REACH_TOL, extend_reference, preview_gains, preview_reach
from minimax_track.signals import GaussianNoise, realisation_seed
from minimax_track.simulation import simulate
from support.designs import real_design, stand_in
from support.plants import small_plant


@pytest.fixture(scope="module")
def loop():
    plant = small_plant(seed=3)
    return plant, real_design(plant)


def sinusoid(N, nr, period=80.0, seed=0):
    """(N+1, nr) sinusoids of one period, random phases and amplitudes."""
    rng = np.random.default_rng(seed)
    k = np.arange(N + 1)[:, None]
    return rng.uniform(0.5, 1.5, nr) * np.sin(2 * np.pi * k / period + rng.uniform(0, 2 * np.pi, nr))


def window_feedforward(pg, r, k):
    """sum_j Kp_j (r_{k+1+j} - r_{k+1}) + Ka a + Kb b written out (Np >= 1)."""
    Np = pg.Np
    w0 = r[k + 1]
    ff = sum(pg.Kp[j - 1] @ (r[k + 1 + j] - w0) for j in range(1, Np + 1))
    return ff + pg.Ka @ (r[k + 1 + Np] - w0) + pg.Kb @ (r[k + 1 + Np] - r[k + Np])


@pytest.mark.parametrize("Np", [0, 1, 10, 160])
def test_ramp_identity(loop, Np):
    plant, D = loop
    pg = preview_gains(D, Np)
    assert pg.Kp.shape == (Np, plant.m, plant.r)
    assert pg.ramp_residual <= 1e-8  # the core's tol.identity, checked before returning
    # Summed again here: sum_j j Kp_j + Np Ka + Kb = -KS2 (N5).
    total = np.tensordot(np.arange(1, Np + 1), pg.Kp, axes=1) + Np * pg.Ka + pg.Kb
    np.testing.assert_allclose(total, -D.KS2, rtol=0, atol=1e-10 * np.abs(D.KS2).max())
    if Np == 0:
        assert np.array_equal(pg.Kb, -D.KS2)  # the paper's term, bit for bit
    # In the closed loop: on a ramp the preview law is the paper's, to rounding.
    N = 300
    slope = np.array([0.02, -0.01])
    r = np.array([0.3, -0.2]) + np.arange(N + 1 + Np)[:, None] * slope
    base = simulate(plant, D, r[:N + 1])
    prev = simulate(plant, D, r, preview=Np)
    # Different sums (a (Np+1)-tap FIR on r against KS2 on one increment): rounding of the
    # terms' sizes, which grow with the reference level (|r| ~ 6 at the end).
    scale = 1 + np.abs(base.u).max()
    np.testing.assert_allclose(prev.u, base.u, rtol=0, atol=1e-11 * scale)
    np.testing.assert_allclose(prev.e, base.e, rtol=0, atol=1e-11 * scale)


def test_np0_is_todays_path_bit_for_bit(loop):
    plant, D = loop
    r = sinusoid(200, plant.r)
    a = simulate(plant, D, r, w=GaussianNoise(0.01 * np.eye(plant.nd)), seed=5)
    b = simulate(plant, D, r, w=GaussianNoise(0.01 * np.eye(plant.nd)), seed=5, preview=0,
                 extend="hold")
    for key in ("x", "u", "xhat", "e"):
        assert np.array_equal(getattr(a, key), getattr(b, key)), key
    A0, B0, C0, D0 = closed_loop_matrices(plant, D)
    A1, B1, C1, D1 = closed_loop_matrices(plant, D, preview=0)
    assert all(np.array_equal(x, y) for x, y in ((A0, A1), (B0, B1), (C0, C1), (D0, D1)))


def test_finite_horizon_agrees_in_the_interior(loop):
    # The finite-horizon law (E4) with the reference known over the whole horizon, centred
    # on r_inf = r_{k+1} as (17) is, against the preview law at step k: in the interior the
    # Riccati and costate recursions have converged (P_k -> P, T_k -> T), and a window far
    # past the reach leaves a tail of ||T^Np|| ~ 0.
    plant, D = loop
    pg_reach = preview_reach(D)
    N = 6 * pg_reach + 200
    Np = 3 * pg_reach
    r = sinusoid(N, plant.r, period=37.0, seed=2) + 0.1 * sinusoid(N, plant.r, period=11.0, seed=3)
    pg = preview_gains(D, Np)
    ctrl = Controller(plant, D, preview=Np)
    checked = 0
    for k in (pg_reach, 2 * pg_reach, N - Np - 2 * pg_reach):
        assert k + 1 + Np <= N and N - k > 2 * pg_reach
        fh = D.finite_horizon(r, r_inf=r[k + 1])
        ff = window_feedforward(pg, r, k)
        scale = np.abs(fh.feedforward[k]).max()
        # Left out: ||T^j|| past 2 reaches (~1e-12) at both ends, and rounding (measured
        # 7e-15 relative).
        np.testing.assert_allclose(ff, fh.feedforward[k], rtol=0, atol=1e-10 * scale)
        # A window shorter than the reach is not the optimum (measured 5e-3 at Np = 3).
        short = window_feedforward(preview_gains(D, 3), r, k)
        assert np.abs(short - fh.feedforward[k]).max() > 1e-4 * scale
        np.testing.assert_allclose(fh.Kx2[k], D.Kx2, rtol=0, atol=1e-9 * np.abs(D.Kx2).max())
        # The runtime controller's law: at zero estimate its input is Kr r_{k+1} + ff.
        ctrl.reset()
        u = ctrl.step_window(np.zeros(plant.p), r[k + 1:k + 2 + Np])
        np.testing.assert_allclose(u, D.Kr @ r[k + 1] + ff, rtol=0, atol=1e-12 * (1 + np.abs(u).max()))
        checked += 1
    assert checked == 3


def rms_by_preview(plant, D, windows, N=2000, period=60.0, skip=300):
    r = sinusoid(N + max(windows), plant.r, period=period)
    out = []
    for Np in windows:
        res = simulate(plant, D, r[:N + 1 + Np], preview=Np)
        out.append(np.sqrt(np.mean(res.e[skip:] ** 2)))
    return np.array(out)


def test_sinusoid_rms_falls_with_preview(loop):
    plant, D = loop
    rms = rms_by_preview(plant, D, [0, 10, 40, 160])
    # Not growing, up to rounding (past the reach the laws agree to ~1e-15).
    assert np.all(np.diff(rms) <= 1e-9 * rms[0]), rms
    assert rms[-1] < 0.5 * rms[0], rms


def test_preview_beyond_the_reach_cannot_help(loop):
    plant, D = loop
    reach = preview_reach(D)
    assert reach == preview_gains(D, 3).reach
    rms = rms_by_preview(plant, D, [max(1, reach // 4), reach, 4 * reach])
    # At the reach the gains left out are below 1e-6 relative: the rms moves by less.
    assert abs(rms[2] - rms[1]) <= 1e-5 * rms[1], rms
    assert abs(rms[0] - rms[1]) > 1e-5 * rms[1], rms


def test_runtime_controller_and_simulate_agree_exactly(loop):
    plant, D = loop
    Np, N = 25, 150
    rng = np.random.default_rng(1)
    r = sinusoid(N + Np, plant.r)
    sim = simulate(plant, D, r, d=rng.standard_normal((N, plant.nd)),
                   v=0.1 * rng.standard_normal((N, plant.nv)), preview=Np, record_signals=True)
    ring, whole = D.controller(preview=Np), Controller(plant, D, preview=Np)  # both ways
    ring.prime(r[1:Np + 1])
    u_ring = np.array([ring.step_ahead(sim.y[k], r[k + 1 + Np]) for k in range(N)])
    u_whole = np.array([whole.step_window(sim.y[k], r[k + 1:k + 2 + Np]) for k in range(N)])
    assert np.array_equal(u_ring, sim.u)
    assert np.array_equal(u_whole, sim.u)
    np.testing.assert_array_equal(ring.window, r[N:N + 1 + Np])
    assert sim.r.shape == (N + 1, plant.r) and sim.x.shape == (N + 1, plant.n)


def test_monte_carlo_with_preview(loop):
    plant, D = loop
    Np, N = 12, 120
    r = sinusoid(N, plant.r)
    w = GaussianNoise(0.01 * np.eye(plant.nd))
    mc = monte_carlo(plant, [D, D], r, w=w, realisations=3, seed=4, trajectories=True,
                     threads=2, preview=Np, extend="hold")
    one = simulate(plant, D, r, w=w, seed=realisation_seed(4, 2), preview=Np, extend="hold")
    assert np.array_equal(mc.u[1, 2], one.u)
    assert mc.e.shape == (2, 3, N + 1, plant.r)


def test_extend(loop):
    plant, D = loop
    N, Np = 50, 7
    r = sinusoid(N, plant.r)
    held = extend_reference(r, Np, "hold")
    assert held.shape == (N + 1 + Np, plant.r) and np.array_equal(held[N + 1:], np.repeat(r[-1:], Np, 0))
    ramp = extend_reference(r, Np, "ramp")
    np.testing.assert_allclose(ramp[N + 1:], r[-1] + np.arange(1, Np + 1)[:, None] * (r[-1] - r[-2]))
    a = simulate(plant, D, r, preview=Np, extend="ramp")
    b = simulate(plant, D, ramp, preview=Np)
    assert np.array_equal(a.u, b.u)


def test_statespace_with_preview_matches_simulate(loop):
    control = pytest.importorskip("control")
    plant, D = loop
    Np, N = 15, 200
    rng = np.random.default_rng(2)
    r = sinusoid(N + Np, plant.r)
    d = rng.standard_normal((N, plant.nd))
    x0, xhat0 = rng.standard_normal(plant.n), rng.standard_normal(plant.n + plant.nd)
    sim = simulate(plant, D, r, d=d, x0=x0, xhat0=xhat0, preview=Np)
    sys = closed_loop_statespace(plant, D, dt=1, preview=Np)
    assert sys.ninputs == 2 * plant.r + 2 * plant.nd + plant.nv + Np * plant.r
    assert sys.input_labels[-1] == f"r_ahead{Np}[{plant.r - 1}]"
    # q_k = [r_{k+1}; r_k; d_k; w_k; v_k; r_{k+2} .. r_{k+1+Np}] for k = 0..N (the last
    # sample only feeds outputs at N, of which x and yr are compared).
    rp = np.vstack([r, np.repeat(r[-1:], 1, 0)])
    dd = np.vstack([d, np.zeros((1, plant.nd))])
    cols = [rp[1:N + 2], r[:N + 1], dd, np.zeros((N + 1, plant.nd)), np.zeros((N + 1, plant.nv))]
    cols += [rp[1 + j:N + 2 + j] for j in range(1, Np + 1)]
    U = np.hstack(cols).T
    resp = control.forced_response(sys, T=np.arange(N + 1), U=U, X0=np.concatenate([x0, xhat0]))
    Y = np.asarray(resp.outputs).reshape(-1, N + 1).T
    n, m = plant.n, plant.m
    x_ss = Y[:, :n]
    u_ss = Y[:N, 2 * n + plant.nd:2 * n + plant.nd + m]
    # Fused closed-loop matrices against the simulator's products: rounding only (stable loop).
    np.testing.assert_allclose(sim.x, x_ss, rtol=0, atol=1e-11 * (1 + np.abs(x_ss).max()))
    np.testing.assert_allclose(sim.u, u_ss, rtol=0, atol=1e-11 * (1 + np.abs(u_ss).max()))


@pytest.mark.parametrize("bad", [-1, 1.5, 2.0, "3", True, None])
def test_bad_preview_is_an_input_error(loop, bad):
    plant, D = loop
    r = sinusoid(30, plant.r)
    with pytest.raises(mt.InputError, match="preview|Np"):
        simulate(plant, D, r, preview=bad)
    with pytest.raises(mt.InputError, match="Np"):
        preview_gains(D, bad)


def test_short_reference_names_both_lengths(loop):
    plant, D = loop
    r = sinusoid(30, plant.r)  # 31 rows
    with pytest.raises(mt.InputError, match=r"31 rows.*40 steps.*41"):
        simulate(plant, D, r, preview=40)
    with pytest.raises(mt.InputError, match=r"31 rows.*10 steps.*N \+ 1 \+ preview = 36"):
        simulate(plant, D, r, N=25, preview=10)
    with pytest.raises(mt.InputError, match="31 rows"):
        monte_carlo(plant, D, r, realisations=1, preview=40)
    with pytest.raises(mt.InputError, match="extend"):
        simulate(plant, D, r, preview=3, extend="linear")
    with pytest.raises(mt.InputError, match="2 rows"):
        simulate(plant, D, r[:1], preview=3, extend="ramp")


def test_preview_needs_a_design_and_the_right_step(loop):
    plant, D = loop
    with pytest.raises(mt.InputError, match="Design"):
        simulate(plant, stand_in(plant), sinusoid(30, plant.r), preview=3)
    plain, ahead = Controller(plant, D), Controller(plant, D, preview=3)
    y, rr = np.zeros(plant.p), np.zeros(plant.r)
    with pytest.raises(mt.InputError, match="preview"):
        plain.step_ahead(y, rr)
    with pytest.raises(mt.InputError, match="previews Np = 3"):
        ahead.step(y, rr, rr)
    with pytest.raises(mt.InputError, match=r"\(4, 2\)"):
        ahead.step_window(y, np.zeros((3, plant.r)))
    with pytest.raises(mt.InputError, match="refs"):
        ahead.prime(np.zeros((4, plant.r)))
    assert REACH_TOL == 1e-6


def test_quadrotor_preview_lowers_its_cost_on_a_sinusoid():
    # The quadrotor (14 states) with gamma at 2x the smallest feasible one: at the edge of
    # feasibility the game's law anticipates a worst-case disturbance that is not there, and
    # preview then trades altitude error for input (measured: Z rms 0.005 -> 0.025 at
    # Np = 160), which is the minimax optimum, not a tracking one. Here the cost the law
    # minimises without its disturbance term, mean e' Q2 e + u' Ru u, on body-velocity, yaw
    # and altitude sinusoids of period 8 s.
    from minimax_track.scenarios.quadrotor_spiral import TS, design_quadrotor

    D = design_quadrotor(gamma_margin=2.0)
    plant, Q2, Ru = D.plant, np.asarray(D.weights.Q2), np.asarray(D.weights.Ru)
    N, period = 4000, 8.0
    t = np.arange(N + 1 + 160)[:, None] * TS
    wave = np.sin(2 * np.pi * t / period)
    r = np.hstack([0.5 * wave, 0.3 * np.cos(2 * np.pi * t / period), 0.2 * wave, 0.1 * wave])
    cost = []
    for Np in (0, 10, 40, 160):
        res = simulate(plant, D, r[:N + 1 + Np], preview=Np)
        e, u = res.e[800:N], res.u[800:]  # after the start-up transient
        cost.append(np.mean(np.einsum("ki,ij,kj->k", e, Q2, e) + np.einsum("ki,ij,kj->k", u, Ru, u)))
    cost = np.array(cost)
    assert np.all(np.diff(cost) < 0), cost  # measured 167, 108, 57, 49
    assert cost[-1] < 0.5 * cost[0], cost


def test_design_methods_are_the_module_functions(loop):
    plant, D = loop
    a, b = D.preview_gains(7), preview_gains(D, 7)
    assert np.array_equal(a.Kp, b.Kp) and a.reach == b.reach == D.preview_reach
