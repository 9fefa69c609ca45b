"""mt.hinf_norm against python-control, a dense numpy sweep and closed forms; its refusals."""

import numpy as np
import pytest

import minimax_track as mt

control = pytest.importorskip("control")

from support.frequency import dense_sigma  # noqa: E402


def random_stable(rng, n, m, p, radius):
    A = rng.standard_normal((n, n))
    A *= radius / max(abs(np.linalg.eigvals(A)))
    return A, rng.standard_normal((n, m)), rng.standard_normal((p, n)), 0.1 * rng.standard_normal((p, m))


@pytest.mark.parametrize("seed", range(8))
def test_agrees_with_a_dense_sweep_and_python_control(seed):
    rng = np.random.default_rng(seed)
    n, m, p = 3 + seed, 1 + seed % 3, 1 + seed % 2
    A, B, C, D = random_stable(rng, n, m, p, 0.5 + 0.06 * seed)
    gpeak, fpeak = mt.hinf_norm((A, B, C, D))
    w = np.linspace(0, np.pi, 4001)
    dense = dense_sigma(A, B, C, D, w)
    # The result is attained (a singular value at fpeak) and bounds every grid point: the
    # grid is no finer than the level set, so the result may exceed it but never fall
    # below it by more than the 2 rtol = 2e-8 that the level set guarantees.
    assert dense_sigma(A, B, C, D, [fpeak])[0] == pytest.approx(gpeak, rel=1e-12)
    assert dense.max() <= gpeak * (1 + 2e-8)
    # python-control's DT L-infinity norm (scipy method; square systems only in 0.10): it
    # agrees to its tol of 1e-6 where it finds the peak, but its bisection can miss a peak
    # (seed 2: 7.6089 against the attained 7.7897), so it may lie below, never above.
    if m == p:
        ref = control.norm(control.ss(A, B, C, D, True), "inf", method="scipy")
        assert gpeak >= ref * (1 - 2e-6)


def test_peak_frequency_in_rad_per_second_with_dt():
    sys = control.ss([[-0.5]], [[1.0]], [[1.0]], [[0.0]], 0.01)
    gpeak, fpeak = mt.hinf_norm(sys)
    assert gpeak == pytest.approx(1 / 1.5, rel=1e-12) or gpeak == pytest.approx(2.0, rel=1e-12)
    # 1 / (z + 0.5) peaks at z = -1: w = pi rad/sample = pi / dt rad/s.
    assert gpeak == pytest.approx(2.0, rel=1e-12)
    assert fpeak == pytest.approx(np.pi / 0.01, rel=1e-12)
    assert mt.hinf_norm(([[-0.5]], [[1.0]], [[1.0]], [[0.0]]), dt=0.01)[1] == pytest.approx(fpeak)


def test_transfer_function_input():
    tf = control.tf([1.0], [1.0, -0.9], 0.1)
    gpeak, fpeak = mt.hinf_norm(tf)
    assert gpeak == pytest.approx(10.0, rel=1e-12) and fpeak == pytest.approx(0.0, abs=1e-12)


def test_unit_circle_modes_the_transfer_function_does_not_see_are_removed():
    # An integrator the input does not reach, next to a stable mode.
    A = np.diag([0.5, 1.0])
    gpeak, _ = mt.hinf_norm((A, [[1.0], [0.0]], [[1.0, 1.0]], [[0.0]]))
    assert gpeak == pytest.approx(2.0, rel=1e-12)


def test_a_seen_unit_circle_mode_is_named():
    sys = control.ss(np.diag([0.5, 1.0]), [[1.0], [1.0]], [[1.0, 1.0]], [[0.0]], True,
                     states=["fast", "integrator"])
    with pytest.raises(mt.InputError, match=r"lambda = 1 along integrator.*infinite"):
        mt.hinf_norm(sys)


def test_unstable_system_is_refused():
    with pytest.raises(mt.InputError, match="lambda = 1.2"):
        mt.hinf_norm(([[1.2]], [[1.0]], [[1.0]], [[0.0]]))


@pytest.mark.parametrize("sys, match", [
    (control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]]), "continuous-time"),
    (([[np.nan]], [[1.0]], [[1.0]], [[0.0]]), "NaN"),
    (([[0.5]], [[1.0], [1.0]], [[1.0]], [[0.0]]), "B must have 1 rows"),
    (([[0.5]], [[1.0]], [[1.0]]), r"\(A, B, C, D\)"),
    (([[0.5j]], [[1.0]], [[1.0]], [[0.0]]), "complex"),
    ("not a system", "control.StateSpace"),
])
def test_bad_systems(sys, match):
    with pytest.raises(mt.InputError, match=match):
        mt.hinf_norm(sys)


@pytest.mark.parametrize("kw, match", [
    (dict(rtol=0.0), "rtol must be in"), (dict(rtol=float("nan")), "rtol must be finite"),
    (dict(max_iter=0), "max_iter must be in"), (dict(dt=-1.0), "dt must be positive"),
    (dict(dt="abc"), "dt must be a real number"),
])
def test_bad_options(kw, match):
    with pytest.raises(mt.InputError, match=match):
        mt.hinf_norm(([[0.5]], [[1.0]], [[1.0]], [[0.0]]), **kw)


def test_sigma_max_response_matches_numpy():
    rng = np.random.default_rng(3)
    A, B, C, D = random_stable(rng, 5, 2, 3, 0.8)
    w = np.linspace(0, np.pi, 17)
    assert np.allclose(mt.sigma_max_response((A, B, C, D), w), dense_sigma(A, B, C, D, w),
                       rtol=1e-12)


def test_quadrotor_closed_loop_disturbance_to_error():
    """The real closed loop of the paper's design has estimator modes at 1 (ERRATA E11);
    the disturbance-to-tracking-output channel must not see them, and its norm agrees
    with a dense sweep."""
    from minimax_track.models import quadrotor
    from minimax_track.scenarios import design_quadrotor
    loop = mt.closed_loop_statespace(quadrotor(), design_quadrotor())
    outs = [i for i, name in enumerate(loop.output_labels) if name.startswith("yr[")]
    ins = [i for i, name in enumerate(loop.input_labels) if name.startswith("d[")]
    A, B, C, D = loop.A, loop.B[:, ins], loop.C[outs, :], loop.D[np.ix_(outs, ins)]
    gpeak, fpeak = mt.hinf_norm((A, B, C, D), dt=loop.dt)
    # numpy evaluates the full loop, whose unseen modes at z = 1 make w = 0 singular: the
    # grid starts at 1e-3 rad/sample (the peak is at 0.056).
    w = np.linspace(1e-3, np.pi, 2001)
    assert dense_sigma(A, B, C, D, w).max() <= gpeak * (1 + 2e-8)
    assert dense_sigma(A, B, C, D, [fpeak * loop.dt])[0] == pytest.approx(gpeak, rel=1e-10)


def test_sigma_max_response_is_inf_on_a_pole_of_the_circle():
    # 1 / (z - 1) at w = 0: unbounded, reported as inf (not NaN); finite elsewhere.
    s = mt.sigma_max_response(([[1.0]], [[1.0]], [[1.0]], [[0.0]]), [0.0, np.pi])
    assert s[0] == np.inf and s[1] == pytest.approx(0.5, rel=1e-15)


def test_extreme_scales_do_not_overflow_the_level_set():
    # B = 1e300, C = 1e-101: the norm 1e199 / (1 - a) is representable, gamma^2 is not.
    a = 0.125
    g, w = mt.hinf_norm(([[a]], [[1e300]], [[1e-101]], [[0.0]]))
    assert g == pytest.approx(1e199 / (1 - a), rel=1e-12) and w == 0.0


def test_a_huge_input_still_reaches_a_unit_mode():
    # |B| = 1e300: its norm must not overflow, or the mode at 1 looks unreachable and is
    # silently removed (the fuzz found the norm of D returned instead of a refusal).
    with pytest.raises(mt.InputError, match="lambda = 1"):
        mt.hinf_norm(([[1.0]], [[1e300]], [[1e-101]], [[1e-101]]))


def test_norm_just_above_sigma_max_of_d():
    # e = yr - r of the quadrotor loop has D = -1 from the reference: the start frequencies
    # see less than |D| = 1, where the level set is undefined (it used to raise "gamma^2 I -
    # D'D is not positive definite"). The norm is >= |D| (maximum modulus) and attained.
    from minimax_track.loop_statespace import loop_channels
    from minimax_track.scenarios.quadrotor_spiral import design_quadrotor
    des = design_quadrotor()
    A, B, C, D = loop_channels(des.plant, des, inputs=("r",), outputs=("e",))
    sys = (A, B[:, 3:4], C[3:4], D[3:4, 3:4])
    g, w = mt.hinf_norm(sys)
    assert g >= 1.0
    assert dense_sigma(*sys, [w])[0] == pytest.approx(g, rel=1e-9)


# A 7-state SISO system (radius 0.9, from a random sweep) whose level-set pencil Eigen's QZ
# failed to converge on at 4 % of the levels near the first one: hinf_norm raised
# "the QZ iteration of the level-set pencil did not converge" before 2026-12-25.
QZ_HARD = (
    [[2.0350980833657251e-01, -5.5221512987176069e-01, -1.8474971593144629e-01,
      4.3267817611220616e-01, 6.4615159364709718e-01, -1.5104830896779685e-02,
      -2.6757812257101476e-01],
     [-4.3897901532921058e-01, -5.8674633567120597e-02, 7.1979033764179556e-01,
      -4.3260767234438147e-01, 3.3445361142834862e-01, 1.0342896492548218e-01,
      4.1038686353428561e-01],
     [6.2660203370311096e-01, 1.3925461736803588e-01, 7.7019459719640959e-01,
      3.4954533663622400e-01, -8.3323543101107206e-02, -3.3629782740586250e-01,
      1.0862555984332247e+00],
     [-5.7412826944985118e-01, -4.0216804523055261e-01, -1.5060979655723367e-01,
      8.2598426093815502e-01, 4.0051736801988441e-01, 5.9256860557626923e-01,
      -2.8447608569086170e-02],
     [-4.5951501826875607e-01, -3.8857122064010437e-02, 5.0843059747432515e-02,
      -6.2515463573439178e-01, -1.2837125057096599e-01, -3.7568053491193054e-01,
      6.4239030687784338e-01],
     [8.0571606695777358e-04, -1.2678963677026711e-01, 3.0745595844166845e-01,
      -4.5379324395865994e-01, -5.8563188716145610e-02, -7.0125044946293991e-01,
      1.8772121871169484e-01],
     [-9.9571325991793680e-01, 3.8585070496524354e-01, -4.1513956722392825e-01,
      -2.7477967935836523e-01, -7.6540683655698294e-01, -7.3426206857319251e-02,
      -4.5932108285360734e-01]],
    [[-4.8242517744410951e-01], [-1.3731958438463721e+00], [5.7187755208206492e-01],
     [5.5086712118919726e-04], [9.1179260341479246e-02], [4.5046455972421023e-01],
     [-2.4559326234037973e+00]],
    [[-0.770150529884382, 1.059304852008936, -1.3683819723107895, -1.1644029091279922,
      -0.6032771652512481, -0.8633512764505465, 0.4232555474184895]],
    [[0.012984845401495316]],
)


@pytest.mark.parametrize("riccati_test", [True, False])
@pytest.mark.parametrize("library", ["auto", "eigen"])
def test_a_pencil_eigens_qz_gave_up_on(library, riccati_test, restore_blas):
    # (with the Riccati test the climb from the start's best proves the first level; without
    # it three levels go to the pencil, where Eigen's QZ gave up)
    from minimax_track import _core

    mt.use_blas(library)
    A, B, C, D = (np.array(x, dtype=float) for x in QZ_HARD)
    opt = _core.HinfOptions()
    opt.riccati_test = riccati_test
    r = _core.hinf_norm(A, B, C, D, opt)
    assert r.pencil_solves == (0 if riccati_test else 3)
    # attained, and no point of a fine grid above the proven level
    assert dense_sigma(A, B, C, D, [r.peak_frequency])[0] == pytest.approx(r.norm, rel=1e-12)
    assert dense_sigma(A, B, C, D, np.linspace(0, np.pi, 20001)).max() <= r.upper
    assert r.verified_by == ("riccati" if riccati_test else "sweep")


@pytest.mark.parametrize("seed", range(5))
def test_riccati_proof_and_pencil_agree(seed):
    """The level proven by the bounded-real Riccati equation and the one the pencil and the
    sweep decide bound the same norm: both within their 2 rtol of the attained peak."""
    from minimax_track import _core

    rng = np.random.default_rng(100 + seed)
    A, B, C, D = random_stable(rng, 4 + 3 * seed, 2, 2, 0.6 + 0.07 * seed)
    results = {}
    for riccati_test in (True, False):
        opt = _core.HinfOptions()
        opt.riccati_test = riccati_test
        results[riccati_test] = _core.hinf_norm(A, B, C, D, opt)
    # these five peak where the start frequencies look (0, pi, a pole's angle)
    assert results[True].verified_by == "riccati" and results[True].sweep_points == 0
    assert results[False].verified_by == "sweep" and results[False].sweep_points > 0
    for r in results.values():
        assert r.upper == pytest.approx(r.norm * (1 + 2e-8), rel=1e-15)
    # the two attained lower bounds lie within 2 rtol of each other
    assert results[True].norm == pytest.approx(results[False].norm, rel=2.5e-8)


def test_the_minimax_loops_l2_gain_is_proven_by_its_riccati_equation():
    """The quadrotor's game loop has a flat response (sigma_max within 4e-6 of gamma,
    relative, from w = 0 to pi), so the start frequencies find its peak: one level, no
    pencil, no sweep."""
    from minimax_track import _core
    from minimax_track.scenarios import design_quadrotor

    d = design_quadrotor()
    g = _core.game_channel(d.phi, d.plant.B, d.Bd, d.Kx2, d.plant.Cr, d.weights._to_core())
    r = _core.hinf_norm(g.A, g.B, g.C, np.zeros((g.C.shape[0], g.B.shape[1])), _core.HinfOptions())
    assert r.verified_by == "riccati" and r.iterations == 1 and r.pencil_solves == 0
    assert r.norm == pytest.approx(d.gamma, rel=1e-6)
