"""Worst-case disturbances and the real loop's per-channel norms (issue 11): the simulated
steady-state gain of the worst sinusoid is the H-infinity norm, the finite-length worst
input rises to it from below, and the quadrotor's channels that see its estimator modes at
1 are named as unbounded."""

import numpy as np
import pytest

import minimax_track as mt
from minimax_track.errors import InputError
from minimax_track.loop_statespace import loop_channels
from minimax_track.scenarios.quadrotor_spiral import design_quadrotor
from minimax_track.simulation import simulate
from minimax_track.worst_case import loop_norms, worst_case_disturbance
from support.designs import real_design, stand_in
from support.plants import small_plant


@pytest.fixture(scope="module")
def small():
    plant = small_plant()
    return plant, real_design(plant)


@pytest.fixture(scope="module")
def weighted():
    """A design with full Rd and diagonal Ru != I, so that Rd^(1/2) and Ru^(1/2) matter (with
    Rd = I a wrong unweighting of dd would go unnoticed; with this one it is 12% off)."""
    plant = small_plant()
    M = np.random.default_rng(7).standard_normal((2 * plant.nd, 2 * plant.nd))
    return plant, real_design(plant, Rd=M @ M.T + 0.5 * np.eye(2 * plant.nd),
                              Ru=np.diag([1.0, 3.0]))


def transient_steps(A, level=1e-13):
    """Steps after which rho(A)^k < level: the response to the start has died out."""
    rho = max(abs(np.linalg.eigvals(A)))
    return int(np.ceil(np.log(level) / np.log(rho)))


def window_tolerance(w, K):
    """Relative error of an rms ratio over K samples of a sinusoid at w rad/sample: the
    squared signals carry a term cos(2 w k + c) whose sum over K samples is at most
    1 / |sin w| (of a total ~K/2), so each energy is off by at most 2 / (K |sin w|) relative
    and the ratio of their square roots by about as much. At w = 0 or pi the sinusoid is
    (-1)^k u with u real: exact but for rounding."""
    s = abs(np.sin(w))
    return 1e-9 + (0.0 if s < 1e-9 else 2.0 / (K * s))


def game_energies(plant, des, dd):
    """||z||^2 per step and dd' Rd dd per step of the game loop x+ = (phi - B Kx2) x + Bd dd,
    z = [Q2^(1/2) Cr x; Ru^(1/2) du], du = -Kx2 x, from x_0 = 0, built here from the design's
    matrices (independent of the C++ game_channel)."""
    W = des.weights
    A = des.phi - plant.B @ des.Kx2
    x, ez = np.zeros(plant.n), np.empty(len(dd))
    for k, ddk in enumerate(dd):
        ycr, du = plant.Cr @ x, -des.Kx2 @ x
        ez[k] = ycr @ W.Q2 @ ycr + du @ W.Ru @ du
        x = A @ x + des.Bd @ ddk
    ew = np.einsum("ki,ij,kj->k", dd, W.Rd, dd)
    return ez, ew, A


def test_sinusoid_state_feedback_gain_is_simulated(weighted):
    plant, des = weighted
    N = 20000
    wc = worst_case_disturbance(des, N, loop="state_feedback", kind="sinusoid", amplitude=2.0)
    assert wc.signal.shape == (N, 2 * plant.nd)
    assert wc.gain == pytest.approx(des.report["l2_gain"]["value"], rel=1e-7)
    ez, ew, A = game_energies(plant, des, wc.signal)
    # The channel input is Rd^(1/2) dd: the same energy per step (rounding).
    np.testing.assert_allclose(ew, np.sum(wc.channel_input**2, axis=1), rtol=1e-10, atol=1e-12)
    skip = transient_steps(A)
    ratio = np.sqrt(ez[skip:].sum() / ew[skip:].sum())
    assert ratio == pytest.approx(wc.gain, rel=window_tolerance(wc.frequency, N - skip))
    assert ratio <= wc.norm_upper * (1 + window_tolerance(wc.frequency, N - skip))


def test_sinusoid_closed_loop_gain_is_simulated(small):
    plant, des = small
    N = 20000
    wc = worst_case_disturbance(des, N, loop="closed_loop", kind="sinusoid")
    assert wc.signal.shape == (N, plant.nd)
    assert 0 < wc.frequency < np.pi  # a real test of the window bound, not the exact case
    sim = simulate(plant, des, r=np.zeros((N + 1, plant.r)), d=wc.signal)
    skip = transient_steps(wc.channel[0])
    e, d = sim.e[skip:N], wc.signal[skip:]
    ratio = np.linalg.norm(e) / np.linalg.norm(d)
    assert ratio == pytest.approx(wc.norm, rel=window_tolerance(wc.frequency, N - skip))
    # amplitude 1 and a unit direction: rms of d is 1 / sqrt(2) (to the same window error).
    assert np.sqrt(np.mean(np.sum(d**2, axis=1))) == pytest.approx(
        np.sqrt(0.5), rel=window_tolerance(wc.frequency, N - skip))


def toeplitz_gain(A, B, C, D, N):
    """||L_N||_2 from the Markov parameters, by a dense SVD (independent of the C++ passes)."""
    m, p = B.shape[1], C.shape[0]
    L, X = np.zeros((N * p, N * m)), B.copy()
    blocks = [D]
    for _ in range(1, N):
        blocks.append(C @ X)
        X = A @ X
    for i in range(N):
        for j in range(i + 1):
            L[i * p:(i + 1) * p, j * m:(j + 1) * m] = blocks[i - j]
    return np.linalg.svd(L, compute_uv=False)[0]


def test_finite_closed_loop_rises_to_the_norm(small):
    plant, des = small
    gains = []
    for N in (10, 40, 160, 640):
        wc = worst_case_disturbance(des, N, loop="closed_loop", kind="finite")
        # Attained: mt.simulate with this d gives this gain over the N outputs e_0..e_{N-1}.
        sim = simulate(plant, des, r=np.zeros((N + 1, plant.r)), d=wc.signal)
        assert np.linalg.norm(sim.e[:N]) / np.linalg.norm(wc.signal) == pytest.approx(
            wc.gain, rel=1e-9)
        # Same rms as the sinusoid of amplitude 1.
        assert np.linalg.norm(wc.signal) == pytest.approx(np.sqrt(N / 2), rel=1e-12)
        assert wc.gain <= wc.norm_upper
        if N == 40:  # the true N-step gain (dense SVD, 80 unknowns); Lanczos settled to 1e-8
            assert wc.gain == pytest.approx(toeplitz_gain(*wc.channel, N), rel=1e-7)
        gains.append(wc.gain)
    # Increments here are >= 1e-4 relative, far above the Lanczos error (~1e-7).
    assert all(b > a for a, b in zip(gains, gains[1:]))
    assert gains[-1] >= 0.99 * wc.norm  # measured 0.99993
    assert gains[0] < 0.9 * wc.norm     # and not trivially there from the start


def test_finite_state_feedback_attained_and_bounded(weighted):
    plant, des = weighted
    N = 640
    wc = worst_case_disturbance(des, N, loop="state_feedback", kind="finite")
    ez, ew, _ = game_energies(plant, des, wc.signal)
    assert np.sqrt(ez.sum() / ew.sum()) == pytest.approx(wc.gain, rel=1e-9)
    assert wc.gain <= wc.norm_upper <= des.gamma * (1 + 1e-6)
    assert wc.gain >= 0.99 * wc.norm


def test_quadrotor_loop_norms_name_the_unit_modes():
    des = design_quadrotor()
    table = loop_norms(des, per_output=True)
    assert len(table) == 3 * (1 + des.plant.r)
    # d and w enter where d does, and the filter's unit modes do not reach e from there.
    for group in ("d", "w"):
        assert table[group, "e"]["status"] == "finite"
        A, B, C, D = loop_channels(des.plant, des, inputs=(group,), outputs=("e",))
        assert table[group, "e"]["norm"] == pytest.approx(mt.hinf_norm((A, B, C, D))[0], rel=1e-8)
    # Sensor noise drives the unobservable velocity estimates (ERRATA E11) into e[0], e[1].
    assert table.channels("unbounded") == [("v", "e"), ("v", "e[0]"), ("v", "e[1]")]
    assert "lambda = 1 along" in table["v", "e"]["detail"]
    assert table["v", "e"]["norm"] == np.inf
    assert table["v", "e[2]"]["status"] == table["v", "e[3]"]["status"] == "finite"
    text = str(table)
    assert "unbounded: sees the mode lambda = 1" in text and "not bounded by gamma" in text
    # Unbounded indeed: a constant noise grows e without bound (linearly at a mode at 1).
    A, B, C, D = loop_channels(des.plant, des, inputs=("v",), outputs=("e",))
    e = mt._core.lti_response(A, B, C, D, np.ones((4001, B.shape[1])))
    growth = np.linalg.norm(e[4000]) / np.linalg.norm(e[2000])
    assert growth > 1.8  # 2 for a pure ramp, measured 2.0


def test_bad_input():
    plant = small_plant()
    des = real_design(plant)
    for kwargs in (dict(n_steps=0), dict(n_steps=-3), dict(n_steps=2.5),
                   dict(n_steps=10, amplitude=np.nan), dict(n_steps=10, amplitude=0.0),
                   dict(n_steps=10, loop="open_loop"), dict(n_steps=10, kind="step"),
                   dict(n_steps=10, kind="finite", tol=0.0),
                   dict(n_steps=10, kind="finite", max_iter=0)):
        with pytest.raises(InputError):
            worst_case_disturbance(des, **kwargs)
    with pytest.raises(InputError, match="state_feedback"):
        worst_case_disturbance(type("D", (), {"plant": plant})(), 10)
    with pytest.raises(InputError, match="Design"):
        loop_norms(stand_in(plant))
    with pytest.raises(InputError, match="inputs"):
        loop_norms(des, inputs=("x",))


def test_unbounded_channel_is_refused(monkeypatch):
    # A channel that sees a unit mode has no worst case: InputError naming the mode. The
    # quadrotor's d -> e does not see one, so its v -> e stands in for it.
    import minimax_track.worst_case as wcm
    original = wcm.loop_channels
    monkeypatch.setattr(wcm, "loop_channels",
                        lambda plant, des, inputs, outputs: original(plant, des, ("v",), outputs))
    with pytest.raises(InputError, match="lambda = 1"):
        worst_case_disturbance(design_quadrotor(), 10, loop="closed_loop")
