"""The six steps of mt.design against independent numpy formulas (ERRATA's one-page
method) and against python-control, and the properties listed at the end of ERRATA."""

import re
import warnings

import control
import numpy as np
import pytest
import scipy.linalg as sla

import minimax_track as mt
from conftest import default_weights, random_plant

# Gains are recomputed below in numpy from the same P: agreement to 1e-8 relative allows
# for the conditioning of the inverses involved (cond(I - phi), cond(Z) < 1e3 on these
# plants) while any formula error would show at O(1).
RTOL = 1e-8


def rel(x, y):
    return np.linalg.norm(x - y) / max(np.linalg.norm(y), 1e-300)


def augmented(plant, Ax=None):
    n, nd = plant.n, plant.nd
    Ax = plant.A if Ax is None else Ax
    Aa = np.block([[Ax, plant.G], [np.zeros((nd, n)), np.eye(nd)]])
    Ca = np.hstack([plant.C, plant.H])
    return Aa, Ca


@pytest.fixture(params=range(6))
def case(request):
    plant = random_plant(request.param, n=5 + request.param % 3, m=2 + request.param % 2, nd=2, r=2)
    w = default_weights(plant)
    return plant, w, mt.design(plant, w)


def test_step1_is_control_dlqr(case):
    plant, w, D = case
    K, _, _ = control.dlqr(plant.A, plant.B, np.eye(plant.n), np.eye(plant.m))
    assert rel(D.K1, K) < RTOL
    assert rel(D.phi, plant.A - plant.B @ K) < RTOL


def test_step2_filter_matches_control_dlqe(case):
    plant, w, D = case
    Aa, Ca = augmented(plant)
    Gn = np.vstack([np.zeros((plant.n, plant.nd)), np.eye(plant.nd)])
    Lp, P, _ = control.dlqe(Aa, Gn, Ca, w.Qw, plant.V @ w.Qv @ plant.V.T)
    assert rel(D.Lp, Lp) < RTOL
    # current-estimate form: the predictor gain is Aa L
    assert rel(Aa @ D.L, Lp) < RTOL
    real = max(abs(np.linalg.eigvals(Aa @ (np.eye(len(Aa)) - D.L @ Ca))))
    assert D.report["estimator_radius"]["value"] == pytest.approx(real, rel=1e-9)
    assert real < 1


def test_steps_3_to_6_match_errata_formulas(case):
    plant, w, D = case
    A, B, G, Cr = plant.A, plant.B, plant.G, plant.Cr
    n = plant.n
    In = np.eye(n)
    phi = D.phi
    Bp = np.linalg.pinv(B)
    M3 = In - B @ Bp
    F = Cr @ np.linalg.solve(In - phi, B)
    Fp = np.linalg.pinv(F)
    Bd = np.hstack([G, -B @ Bp @ G])
    Q = Cr.T @ w.Q2 @ Cr
    Hr = Cr.T @ np.linalg.inv(Cr @ Cr.T)
    g = D.gamma
    M = B @ np.linalg.solve(w.Ru, B.T) - Bd @ np.linalg.solve(w.Rd, Bd.T) / g**2
    P = D.P
    # P solves the MDARE P = Q + phi' P (I + M P)^-1 phi
    assert rel(Q + phi.T @ P @ np.linalg.solve(In + M @ P, phi), P) < 1e-10
    M2 = np.linalg.inv(In + P @ M)
    T = phi.T @ M2
    Z = np.block([[In, -T], [T, In - 2 * T]])
    S = np.linalg.solve(Z, np.vstack([Q @ Hr, np.zeros_like(Q @ Hr)]))
    S1, S2 = S[:n], S[n:]
    Kx2 = np.linalg.solve(w.Ru, B.T @ P @ np.linalg.solve(In + M @ P, phi))
    KS2 = np.linalg.solve(w.Ru, B.T @ M2 @ S2)
    iphi = np.linalg.inv(In - phi)
    Kr = (Kx2 @ iphi @ B + np.eye(plant.m)) @ Fp
    Kd = (Kx2 @ iphi @ M3 - Kx2 @ iphi @ B @ Fp @ Cr @ iphi @ M3 - Fp @ Cr @ iphi @ M3 - Bp) @ G
    for name, ref in [("Bplus", Bp), ("M3", M3), ("F", F), ("Fplus", Fp), ("Bd", Bd), ("Q", Q),
                      ("Hr", Hr), ("M", M), ("M2", M2), ("T", T), ("S1", S1), ("S2", S2),
                      ("Kx2", Kx2), ("KS2", KS2), ("Kr", Kr), ("Kd", Kd)]:
        assert rel(getattr(D, name), ref) < RTOL, name
    assert rel(D.Kx, D.K1 + Kx2) < RTOL


def test_e9_identities(case):
    plant, w, D = case
    In = np.eye(plant.n)
    QH = D.Q @ D.Hr
    ImT = In - D.T
    assert rel(D.S1 - D.S2, np.linalg.solve(ImT, QH)) < RTOL
    assert rel(-D.S2, D.T @ np.linalg.solve(ImT @ ImT, QH)) < RTOL


def test_feasibility_conditions_hold_at_gamma(case):
    plant, w, D = case
    H = D.gamma**2 * w.Rd - D.Bd.T @ D.P @ D.Bd
    assert np.linalg.eigvalsh(H).min() > 0
    assert np.linalg.eigvalsh(D.P).min() > -1e-9 * np.linalg.norm(D.P)
    assert max(abs(np.linalg.eigvals(D.phi - plant.B @ D.Kx2))) < 1
    assert all(c["ok"] for k, c in D.report.items())


def test_gamma_is_smallest_feasible(case):
    """Bisection: gamma (1 - 2 tol) must be infeasible and the log must show why."""
    plant, w, D = case
    log = D.gamma_log
    assert min(t["gamma"] for t in log if t["feasible"]) == D.gamma
    infeasible = [t for t in log if not t["feasible"]]
    assert infeasible and all(t["failed"] in ("mdare", "P_psd", "hessian", "phi2_stable")
                              for t in infeasible)
    # A trial whose doubling was stopped early is undecided: only a decided one may bound
    # the result from below (the search re-checks a stopped one when it would).
    decided = [t for t in infeasible if "stopped early" not in t["detail"]]
    below = max(t["gamma"] for t in decided if t["gamma"] < D.gamma)
    assert (D.gamma - below) <= 1e-6 * D.gamma
    with pytest.raises(mt.InfeasibleError, match="not feasible: condition"):
        mt.design(plant, w, gamma=D.gamma * (1 - 1e-4))
    D2 = mt.design(plant, w, gamma=2 * D.gamma)
    assert D2.gamma == 2 * D.gamma and len(D2.gamma_log) == 1


def test_gamma_search_stays_above_the_lq_bound(case):
    """P grows as gamma falls, so gamma^2 Rd > Bd' P_lq Bd is necessary (P_lq: gamma = inf):
    no trial is spent below that bound, and when the first trial is feasible the next one
    tries the bound itself (issue 14). The bound here comes from scipy's DARE."""
    plant, w, D = case
    P_lq = sla.solve_discrete_are(D.phi, plant.B, D.Q, w.Ru)
    L = np.linalg.cholesky(w.Rd)
    Hb = np.linalg.solve(L, np.linalg.solve(L, D.Bd.T @ P_lq @ D.Bd).T)
    bound = np.sqrt(np.linalg.eigvalsh(0.5 * (Hb + Hb.T)).max())
    gammas = [t["gamma"] for t in D.gamma_log]
    # 1e-9: the two Riccati solutions (doubling, and scipy's Schur method) agree to ~1e-12
    assert min(gammas) >= bound * (1 - 1e-9)
    assert D.gamma > bound
    if D.gamma_log[0]["feasible"]:
        assert gammas[1] == pytest.approx(bound, rel=1e-9)


def closed_loop_numpy(plant, D, r, d, steps):
    """Reference loop of the final law (17) with the current-estimate filter (no noise)."""
    n, nd = plant.n, plant.nd
    Aa, Ca = augmented(plant)
    Ba = np.vstack([plant.B, np.zeros((nd, plant.m))])
    x = np.zeros(n)
    zp = np.zeros(n + nd)
    e = []
    for k in range(steps):
        y = plant.C @ x + plant.H @ d(k)
        z = zp + D.L @ (y - Ca @ zp)
        xh, dh = z[:n], z[n:]
        u = -D.Kx @ xh - D.KS2 @ (r(k + 1) - r(k)) + D.Kr @ r(k + 1) + D.Kd @ dh
        e.append(plant.Cr @ x - r(k))
        x = plant.A @ x + plant.B @ u + plant.G @ d(k)
        zp = Aa @ z + Ba @ u
    return np.array(e), z[n:]


def test_zero_steady_state_error_constant_reference_and_disturbance(case):
    plant, w, D = case
    rc = np.array([1.0, -0.5])
    dc = np.array([0.3, -0.2])
    e, dhat = closed_loop_numpy(plant, D, lambda k: rc, lambda k: dc, 3000)
    # The loop is stable with radius < 0.9 on these plants: 3000 steps bring the
    # transient below rounding; 1e-9 is rounding in the loop's arithmetic, scaled by |r|.
    assert np.abs(e[-1]).max() < 1e-9
    assert np.abs(dhat - dc).max() < 1e-9


def test_ramp_error_bounded_and_settles(case):
    plant, w, D = case
    slope = np.array([0.01, -0.02])
    e, _ = closed_loop_numpy(plant, D, lambda k: k * slope, lambda k: np.array([0.1, 0.1]), 4000)
    # Theorem 2: bounded; and for a ramp the error converges to a constant.
    assert np.all(np.isfinite(e))
    assert np.abs(e[-200:] - e[-1]).max() < 1e-9 * max(1.0, np.abs(e[-1]).max())


def test_finite_horizon_converges_to_mdare(case):
    plant, w, D = case
    gaps = []
    for N in (5, 20, 80, 320):
        fh = D.finite_horizon(np.zeros((N + 1, plant.r)))
        gaps.append(rel(fh.P[0], D.P))
    assert gaps[-1] < 1e-8
    # Decreasing until both gaps reach the rounding of D.P itself (~1e-13 relative; which of
    # two gaps at that floor is smaller is noise: case 2 gives 5.7e-14 then 6.9e-14).
    assert all(b <= a + 1e-13 for a, b in zip(gaps, gaps[1:]))
    fh = D.finite_horizon(np.zeros((321, plant.r)))
    assert rel(fh.Kx2[0], D.Kx2) < 1e-8
    assert np.abs(fh.feedforward).max() == 0.0
    # P_N = Q (E3): the terminal weight
    assert rel(fh.P[-1], D.Q) == 0.0


def test_finite_horizon_costate_is_preview_sum(case):
    """E9: far from the horizon end s_k = sum_j T^j Q Hr dr_{k+j}."""
    plant, w, D = case
    rng = np.random.default_rng(0)
    N = 400
    dr = np.zeros((N + 1, plant.r))
    dr[:60] = rng.standard_normal((60, plant.r))
    fh = D.finite_horizon(dr, r_inf=np.zeros(plant.r))
    QH = D.Q @ D.Hr
    s0 = sum(np.linalg.matrix_power(D.T, j) @ QH @ dr[j] for j in range(60))
    assert rel(fh.s[0], s0) < 1e-8


def test_stabilized_estimator_reports_real_error_dynamics():
    """ERRATA E8: a gain designed on [[phi, G], [0, I]] can leave the real error unstable;
    the design must say so (and warn), and the default design must not."""
    plant = random_plant(0, n=6, m=2, nd=2, r=2, p=3, measure_all=False, rho=1.2)
    w = default_weights(plant)
    with pytest.warns(RuntimeWarning, match="estimation error is unstable"):
        Ds = mt.design(plant, w, estimator="stabilized")
    assert Ds.report["estimator_radius_designed"]["value"] < 1
    assert Ds.report["estimator_radius"]["value"] > 1
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        Dp = mt.design(plant, w)
    assert Dp.report["estimator_radius"]["value"] < 1
    assert rel(Ds.Kx, Dp.Kx) < 1e-12  # the tracker does not depend on the estimator


def test_given_K1_and_custom_lqr_weights():
    plant = random_plant(3)
    w = default_weights(plant)
    D = mt.design(plant, w, Q1=5 * np.eye(plant.n), R1=np.eye(plant.m))
    K, _, _ = control.dlqr(plant.A, plant.B, 5 * np.eye(plant.n), np.eye(plant.m))
    assert rel(D.K1, K) < RTOL
    D2 = mt.design(plant, w, K1=K)
    assert rel(D2.Kx, D.Kx) < 1e-10
    bad = np.zeros((plant.m, plant.n))
    with pytest.raises(mt.InputError, match="K1 does not stabilise .* spectral radius"):
        mt.design(plant, w, K1=bad)


def test_quadrotor_marginal_modes():
    """ERRATA E11: the quadrotor's augmented filter has undetectable modes at 1 (u, v)."""
    from minimax_track.models import quadrotor
    plant = quadrotor()
    w = mt.Weights(10 * np.eye(4), 1e3 * np.eye(6), np.diag([1e5, 1e4, 1e4, 1e6]),
                   (0.02 / 3) ** 2 * np.eye(3), np.eye(14))
    with pytest.raises(mt.InputError, match=r"undetectable \(lambda = 1 along u; lambda = 1 along v\)"):
        mt.design(plant, w)
    D = mt.design(plant, w, marginal="allow")
    und = [m["states"] for m in D.marginal_modes if m["kind"] == "undetectable"]
    assert sorted(und) == [["u"], ["v"]]
    assert D.filter_limiting
    assert D.report["estimator_radius"]["value"] == pytest.approx(1.0, abs=1e-6)
    # ERRATA N3: near the smallest gamma the binding condition is the Hessian.
    below = max((t for t in D.gamma_log if not t["feasible"] and t["gamma"] < D.gamma),
                key=lambda t: t["gamma"])
    assert below["failed"] == "hessian"
    assert all(c["ok"] for c in D.report.values())
    # Issue 14: trials without a stabilising solution stop their doubling early (at 12 to 16
    # doublings, by how fast this search's converged solves were) instead of running to the
    # cap of 32, and say so.
    stopped = [t for t in D.gamma_log if "stopped early" in t["detail"]]
    assert stopped and all(t["failed"] == "mdare" and t["gamma"] < D.gamma for t in stopped)
    after = [int(re.search(r"stopped early after (\d+) doublings", t["detail"]).group(1))
             for t in stopped]
    assert all(12 <= k < 32 for k in after), after


def test_step1_by_pole_placement():
    plant = random_plant(4)
    w = default_weights(plant)
    poles = np.array([0.5, 0.6, 0.7, 0.3 + 0.2j, 0.3 - 0.2j, 0.1])
    D = mt.design(plant, w, poles=poles)
    assert np.allclose(np.sort_complex(np.linalg.eigvals(D.phi)), np.sort_complex(poles), atol=1e-8)
    assert D.report["steady_state_reference_gain"]["ok"]
    with pytest.raises(mt.InputError, match="at most one of poles= and K1="):
        mt.design(plant, w, poles=poles, K1=D.K1)


def _double_integrator(dt=0.1, slow_mode=False):
    """The README's example: a sampled double integrator whose gamma search ends where the
    MDARE stops having a stabilising solution (not at the Hessian). ``slow_mode`` adds a
    third state x3+ = 0.9999 x3 that nothing drives and nothing tracks."""
    A = np.array([[1, dt], [0, 1]])
    B = np.array([[dt ** 2 / 2], [dt]])
    Cr = [[1, 0]]
    if slow_mode:
        A, B, Cr = sla.block_diag(A, [[0.9999]]), np.vstack([B, [[0]]]), [[1, 0, 0]]
    n = A.shape[0]
    plant = mt.Plant(A, B, G=B, Cr=Cr, C=np.eye(n), H=np.zeros((n, 1)), V=np.eye(n), dt=dt)
    weights = mt.Weights(Ru=[[1]], Rd=np.eye(2), Q2=[[10]], Qw=[[1e-2]], Qv=1e-3 * np.eye(n))
    return plant, weights


def test_edge_of_feasibility_design_is_verified():
    """Near the smallest gamma I - T is nearly singular (cond ~ 1e7 here) and S2 ~ (I - T)^-2
    is large: E9's identities hold there to a backward residual of rounding size, which the
    design's check measures (relative to the terms' norms). Residuals relative to the
    right-hand sides alone reached 1.1e-8 at this plant's smallest gamma and failed a correct
    design. Computed here in numpy, at the search's gamma and at eleven just above it."""
    plant, weights = _double_integrator(dt=0.03)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # the edge-of-feasibility warning
        edge = mt.design(plant, weights)
        designs = [edge] + [mt.design(plant, weights, gamma=edge.gamma * (1 + k * 1e-7))
                            for k in range(1, 12)]
    n = plant.n
    for D in designs:
        assert D.report["e9_residual"]["ok"]
        ImT, QH = np.eye(n) - D.T, D.Q @ D.Hr
        S12 = D.S1 - D.S2
        a = np.linalg.norm(ImT @ S12 - QH) / (np.linalg.norm(ImT) * np.linalg.norm(S12) + np.linalg.norm(QH))
        b = np.linalg.norm(ImT @ (ImT @ D.S2) + D.T @ QH) / (
            np.linalg.norm(ImT) ** 2 * np.linalg.norm(D.S2) + np.linalg.norm(D.T) * np.linalg.norm(QH))
        # 1e-10: a backward residual of these 2 x 2 products is a few eps; measured <= 1.5e-12
        assert max(a, b) < 1e-10


def test_edge_of_feasibility_is_warned_and_gamma_margin_cures_it():
    """At the smallest gamma the game loop has an eigenvalue near 1, so I - T is nearly
    singular and KS2 ~ T (I - T)^-2 explodes: a ramp is then tracked with an error of
    thousands. The design warns, names gamma_margin, and a 5 % margin gives a usable law."""
    from minimax_track.signals import ramp
    plant, weights = _double_integrator()
    with pytest.warns(RuntimeWarning, match="smallest feasible gamma.*edge of feasibility.*"
                                             "gamma_margin=1.05"):
        edge = mt.design(plant, weights)
    amp = edge.report["feedforward_amplification"]
    assert not amp["ok"] and amp["value"] > 1e4
    assert edge.smallest_gamma == edge.gamma
    N = 600
    r = ramp([0.05], N + 1, dt=plant.dt)
    assert np.abs(mt.simulate(plant, edge, r).e[-1]).max() > 100  # the symptom, measured

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no warning with the margin
        good = mt.design(plant, weights, gamma_margin=1.05)
    assert good.smallest_gamma == pytest.approx(edge.smallest_gamma, rel=1e-12)
    assert good.gamma == pytest.approx(1.05 * good.smallest_gamma, rel=1e-15)
    assert good.report["feedforward_amplification"]["value"] < 20
    assert good.gamma_log[-1]["gamma"] == good.gamma and good.gamma_log[-1]["feasible"]
    # The same law as asking for that gamma directly (same P, same gains).
    direct = mt.design(plant, weights, gamma=good.gamma)
    for name in ("P", "Kx", "KS2", "Kr", "Kd"):
        np.testing.assert_allclose(getattr(good, name), getattr(direct, name), rtol=1e-12)
    assert direct.smallest_gamma is None
    # A ramp of slope 0.05 is now tracked with a bounded error of about 0.1 (Theorem 2).
    e = mt.simulate(plant, good, r).e[:, 0]
    assert abs(e[-1]) < 0.2 and np.ptp(e[-100:]) < 1e-6


def test_feedforward_amplification_is_not_fooled():
    """The check compares KS2 with the LQ tracker's (gamma = inf), not an eigenvalue with 1:
    a coarse bisection (gamma_tol 1e-3: ramp error about 7) is still flagged, while fast
    sampling (every eigenvalue near 1) and a slow mode that gamma does not move are not."""
    plant, weights = _double_integrator()
    with pytest.warns(RuntimeWarning, match="edge of feasibility"):
        coarse = mt.design(plant, weights, gamma_tol=1e-3)
    assert coarse.report["feedforward_amplification"]["value"] > 100
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fast = mt.design(*_double_integrator(dt=5e-4), gamma_margin=3.0)
        slow = mt.design(*_double_integrator(slow_mode=True), gamma_margin=1.05)
    assert fast.report["feedforward_amplification"]["value"] < 10
    assert slow.report["feedforward_amplification"]["value"] < 20
    # The slow mode changes nothing that is tracked: the same smallest gamma (each search
    # finds it to gamma_tol = 1e-6, by its own trials), and the same law on the first two
    # states at the same gamma (KS2 moves ~3x as much as gamma there, so it is compared at one).
    base = mt.design(plant, weights, gamma_margin=1.05)
    assert abs(slow.smallest_gamma - base.smallest_gamma) <= 2e-6 * base.smallest_gamma
    same = mt.design(plant, weights, gamma=slow.gamma)
    np.testing.assert_allclose(slow.KS2, same.KS2, rtol=1e-6)


@pytest.mark.parametrize("bad, match", [(0.9, "gamma_margin must be finite and >= 1"),
                                        (np.inf, "gamma_margin must be finite"),
                                        (np.nan, "gamma_margin must be finite")])
def test_gamma_margin_is_checked(bad, match):
    plant, weights = _double_integrator()
    with pytest.raises(mt.InputError, match=match):
        mt.design(plant, weights, gamma_margin=bad)
    with pytest.raises(mt.InputError, match="gamma_margin applies to the gamma search"):
        mt.design(plant, weights, gamma=5.0, gamma_margin=1.1)


def game_channel_numpy(plant, w, D):
    """The certificate's channel built independently: Rd^(1/2), Q2^(1/2), Ru^(1/2) by sqrtm."""
    A2 = np.asarray(D.phi) - plant.B @ np.asarray(D.Kx2)
    Bw = np.asarray(D.Bd) @ np.linalg.inv(np.real(sla.sqrtm(w.Rd)))
    Cz = np.vstack([np.real(sla.sqrtm(w.Q2)) @ plant.Cr, -np.real(sla.sqrtm(w.Ru)) @ np.asarray(D.Kx2)])
    return A2, Bw, Cz, np.zeros((Cz.shape[0], Bw.shape[1]))


def test_l2_gain_certificate_is_at_most_gamma(case):
    plant, w, D = case
    check = D.report["l2_gain"]
    assert check["ok"] and check["value"] <= D.gamma * (1 + 1e-6)
    # The same gain from a channel built here (another square root of each weight: the gain
    # does not depend on which), to the norm's accuracy (rtol 1e-8, twice).
    gain, _ = mt.hinf_norm(game_channel_numpy(plant, w, D))
    assert check["value"] == pytest.approx(gain, rel=4e-8)


def test_l2_gain_meets_gamma_where_the_hessian_binds():
    """The quadrotor's search ends at the disturbance player's Hessian: there the guarantee is
    tight, the gain equals gamma (measured 1.5e-9 below it). A design at 2 x gamma keeps its
    own bound, and no state feedback does better than the smallest feasible gamma, so its
    gain lies between the two."""
    from minimax_track.scenarios import design_quadrotor
    D = design_quadrotor()
    assert D.report["l2_gain"]["value"] == pytest.approx(D.gamma, rel=1e-6)
    D2 = design_quadrotor(gamma=2 * D.gamma)
    assert D.gamma * (1 - 1e-6) <= D2.report["l2_gain"]["value"] <= D2.gamma * (1 + 1e-6)


@pytest.mark.parametrize("seed", [1, 3, 5, 15, 0, 4, 7, 13])
def test_plant_in_states_far_apart_is_designed(seed):
    # A random plant (as benchmarks/bench_design.py's random_case, n = 8) in states up to 1e8
    # apart (x = g x0, g over 1e-4 .. 1e4). Seeds 1, 3, 5, 15: the step 4 and 6 checks refused
    # it, I - phi, I + P M and I - T having 1-norm condition estimates of 1e12-1e14 as given,
    # of 6-1200 balanced (an exact similarity, so the same singularity; phi's eigenvalues 0.07
    # and more from 1); they now take the smaller. Seeds 0, 4, 7, 13: every gamma trial's MDARE
    # broke down (cond(I + G_k H_k) = 2e16), "no feasible gamma"; a breakdown is now retried in
    # balanced states (solve_dare_sda_rescaled). The design is verified as always.
    rng = np.random.default_rng(seed)
    n, m, nd, r = 8, 2, 2, 2
    A = rng.standard_normal((n, n)); A *= 1.05 / max(abs(np.linalg.eigvals(A)))
    B, G = rng.standard_normal((n, m)), rng.standard_normal((n, nd))
    Cr = rng.standard_normal((r, n))
    H = 0.1 * rng.standard_normal((n, nd))
    w = mt.Weights(Ru=np.eye(m), Rd=np.eye(2 * nd), Q2=10.0 * np.eye(r), Qw=1e-2 * np.eye(nd),
                   Qv=1e-3 * np.eye(n))
    g = 10.0 ** np.random.default_rng(seed).uniform(-4, 4, n)
    plant = mt.Plant(g[:, None] * A / g, g[:, None] * B, g[:, None] * G, Cr / g, np.eye(n) / g, H,
                     np.eye(n))
    D = mt.design(plant, w)
    assert np.isfinite(D.gamma)
    assert D.report["cond_I_minus_phi"]["value"] < 1e12
