"""What minimax buys (scenarios.quadrotor_spiral.guarantees, issue 11): the LQG servo's loop
assembly against a step-by-step simulation, the certificate (minimax's l2 gain <= gamma and
below the LQ tracker's, ERRATA N4), the LQ tracker's limit gamma -> inf, the table and the
figure."""

import os

import numpy as np
import pytest

pytest.importorskip("control")

import minimax_track as mt  # noqa: E402
from minimax_track.loop_statespace import loop_channels  # noqa: E402
from minimax_track.scenarios import quadrotor_spiral as qs  # noqa: E402
from minimax_track.scenarios.quadrotor_spiral import guarantees as gq  # noqa: E402
from minimax_track.scenarios.quadrotor_spiral import lqg_servo as ls  # noqa: E402


@pytest.fixture(scope="module")
def design():
    return qs.design_quadrotor()


@pytest.fixture(scope="module")
def servo(design):
    return ls.design_lqg_servo(design.plant, design.weights, design.L)


@pytest.fixture(scope="module")
def result(design):
    return gq.compare_guarantees(design, duration=2.0, seed=1)


def _signals(plant, N, seed):
    rng = np.random.default_rng(seed)
    return dict(r=np.cumsum(rng.standard_normal((N + 1, plant.r)), axis=0),
                d=rng.standard_normal((N, plant.nd)), w=0.1 * rng.standard_normal((N, plant.nd)),
                v=rng.standard_normal((N, plant.nv)))


def test_servo_loop_equals_step_by_step(servo):
    plant = servo.plant
    N = 300
    s = _signals(plant, N, 0)
    ref = ls.simulate_servo(servo, **s)
    A, B, C, D = ls.servo_loop(servo, outputs=("e", "u", "xhat"))
    state, out = np.zeros(A.shape[0]), []
    for k in range(N):
        q = np.concatenate([s["r"][k], s["r"][k + 1] - s["r"][k], s["d"][k], s["w"][k], s["v"][k]])
        out.append(C @ state + D @ q)
        state = A @ state + B @ q
    out = np.array(out)
    r, m = plant.r, plant.m
    # The same loop summed in another order: rounding only (measured ~1e-14 of the scale;
    # the loop's marginal modes are not excited enough in 300 steps to grow it).
    for got, want, name in ((out[:, :r], ref.e[:N], "e"), (out[:, r:r + m], ref.u, "u"),
                            (out[:, r + m:], ref.xhat, "xhat")):
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-10 * (1 + np.abs(want).max()),
                                   err_msg=name)


def test_servo_loop_spectrum_separates(servo):
    # eig = eig of the dlqr loop U eig of the real estimation error dynamics (the filter
    # runs on A): the assembly puts every block where it belongs.
    plant = servo.plant
    A = ls.servo_loop(servo)[0]
    Aq, Bq = ls.integrator_augmented(plant)
    K = np.hstack([servo.Kx, servo.Kq])
    est = servo.Aa @ (np.eye(plant.n + plant.nd) - servo.L @ servo.Ca)
    want = np.sort_complex(np.concatenate([np.linalg.eigvals(Aq - Bq @ K), np.linalg.eigvals(est)]))
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(A)), want, atol=1e-7)


def test_fly_servo_is_the_spiral_of_run(design, servo):
    # fly_servo (state-space recursion, inline yaw rotation) equals simulate_servo with the
    # EarthFrame of run(nonlinear=False) and the simulator's own noise samples.
    f = ls.fly_servo(servo, duration=2.0, wind=True, seed=5)
    res = qs.run(design, duration=2.0, wind=True, nonlinear=False, seed=5, record_signals=True)
    ref = ls.simulate_servo(servo, f.r, d=np.asarray(qs.D_EARTH), w=res.w, v=res.v,
                            d_frame=mt.EarthFrame(psi=qs.IDX["psi"]))
    for key in ("x", "xhat", "u", "e"):
        want = getattr(ref, key)
        np.testing.assert_allclose(getattr(f, key), want, rtol=0,
                                   atol=1e-10 * (1 + np.abs(want).max()), err_msg=key)


def test_servo_design_checks(design, servo):
    # The law's reference injection assumes Hr r is an equilibrium ((A - I) Hr = 0).
    assert np.abs((design.plant.A - np.eye(design.plant.n)) @ servo.Hr).max() == 0.0
    assert np.max(np.abs(servo.poles)) < 1 and servo.riccati_residual < 1e-10
    np.testing.assert_allclose(servo.Qi, design.weights.Q2 * (qs.TS / ls.INTEGRATOR_TIME) ** 2)
    for bad in (0.0, -1.0, float("inf"), float("nan")):
        with pytest.raises(mt.InputError, match="integrator_time"):
            ls.design_lqg_servo(design.plant, design.weights, design.L, integrator_time=bad)
    with pytest.raises(mt.InputError, match="L must be"):
        ls.design_lqg_servo(design.plant, design.weights, design.L[:, :3])


def test_servo_tracks_the_spiral(servo):
    # Ramps in psi and Z tracked without a growing error: the last quarter's errors are small
    # (the plain law u = -Kx xhat - Kq q lags by 24 deg and 15 cm; bounds 1 deg and 2 cm).
    f = ls.fly_servo(servo, duration=20.0, wind=False, sensor_noise=False)
    tail = f.e[3 * f.N // 4:]
    assert np.abs(tail[:, 2]).max() < np.radians(1.0)
    assert np.abs(tail[:, 3]).max() < 0.02


def test_certificate_minimax_below_gamma_and_below_lq(design, result):
    mm, lq = result.rows["minimax"], result.rows["lq"]
    # report's own tolerance: l2 <= gamma (1 + tol.l2_gain); 1e-6 is far above its 1e-9-ish
    # rounding and far below the measured 36 % gap to the LQ tracker.
    assert mm.l2_gain <= design.gamma * (1 + 1e-6)
    assert mm.l2_gain < lq.l2_gain  # ERRATA N4: what minimax buys (4.975 vs 7.786 measured)
    # The python mirror of the C++ channel gives the report's number (hinf_norm's rtol 1e-8).
    for row in (mm, lq):
        assert mt.hinf_norm(row.channel)[0] == pytest.approx(row.l2_gain, rel=1e-7)
    # The servo on the same open-loop channel: a dynamic state feedback does not beat gamma.
    assert result.rows["lqg"].l2_gain >= design.gamma * (1 - 1e-6)


def test_lq_gains_approach_a_limit(design):
    gains = [gq._gains(gq.lq_tracker(design.weights, g)) for g in (1e3, 1e4, 1e5, 1e6)]
    steps = [np.linalg.norm(a - b) / np.linalg.norm(b) for a, b in zip(gains, gains[1:])]
    # M = B Ru^-1 B' - gamma^-2 Bd Rd^-1 Bd': the gains move like gamma^-2, so each decade
    # shrinks the change by about 100 (measured 100.2 and 100.0; 50..200 allows curvature).
    for a, b in zip(steps, steps[1:]):
        assert 50 < a / b < 200
    assert steps[-1] < gq.LQ_GAIN_RTOL
    lq = gq.lq_tracker(design.weights, gq.LQ_GAMMA)
    assert gq.lq_gain_change(lq) < gq.LQ_GAIN_RTOL
    # The C++ check compares KS2 with the exact gamma = inf closed form (E9).
    assert lq.report["feedforward_amplification"]["value"] == pytest.approx(1.0, abs=1e-8)
    with pytest.raises(mt.InputError, match="finite"):
        qs.design_quadrotor(gamma=float("inf"))


def test_unit_modes_reported_not_raised(design):
    loop = loop_channels(design.plant, design, inputs=("v",), outputs=("e",))
    norm, hz, note = gq.hinf_or_unbounded(loop, design.plant.dt)
    assert np.isinf(norm) and np.isnan(hz) and note.startswith("unbounded (sees lambda = 1")
    with pytest.raises(mt.InputError, match="tuple"):  # other input errors still raise
        gq.hinf_or_unbounded((np.eye(2),), 0.1)


def test_table_rows_and_extension(result):
    text = gq.guarantees_table(result)
    lines = text.splitlines()
    first = lines[:lines.index("")]  # the guarantees table, before the flights'
    for row in result.rows.values():
        assert sum(line.startswith(row.label) for line in first) == 1
        assert f"{row.l2_gain:.4f}" in text
    flights = [line for line in lines if line.split()[:1] in (["minimax"], ["lq"], ["lqg"])
               and len(line.split()) == 10]
    assert len(flights) == 6  # 3 designs x (linear, linear+w)
    extra = gq.Column("extra col", 12, lambda row, g: f"<{row.name}>")
    gq.GUARANTEE_COLUMNS.append(extra)
    try:
        text = gq.guarantees_table(result)
    finally:
        gq.GUARANTEE_COLUMNS.remove(extra)
    assert "extra col" in text and "<lqg>" in text


def test_figure_written(result, tmp_path):
    from minimax_track.scenarios.plots import plot_guarantees
    path = plot_guarantees(result, str(tmp_path / "g.png"), points=60)
    with open(path, "rb") as fh:
        data = fh.read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20_000


def test_each_design_meets_its_own_worst_sinusoid(result):
    # The simulated steady rms gain under the design's own worst sinusoid is its Hinf norm:
    # 4800 steps, whole periods of the second half; measured within 6e-6, 1e-4 allows for
    # the transient of a lightly damped loop.
    for row in result.rows.values():
        assert gq.own_worst_sinusoid(row) == pytest.approx(row.hinf_d_e, rel=1e-4)


def test_peak_error_bound_holds_for_winds_within_the_bounds(result):
    # Random winds in the box of peak_error_bound (|d_i| <= ||d_E||, |w_i| <= sqrt(3) 0.02),
    # constant and switching, on the real loop from (d, w) to e: never above the bound.
    rng = np.random.default_rng(0)
    for row in result.rows.values():
        plant = row.controller.plant
        bound = gq.peak_error_bound(row) / gq._TO_TABLE_UNITS
        assert np.all(np.isfinite(bound))
        (A, Bd, C, Dd), (_, Bw, _, Dw) = (gq.input_group(row.loop, plant, g) for g in "dw")
        B, D = np.hstack([Bd, Bw]), np.hstack([Dd, Dw])
        size = np.r_[np.full(plant.nd, np.linalg.norm(qs.D_EARTH)),
                     np.full(plant.nd, np.sqrt(3) * qs.WIND_BOUND)]
        for hold in (1, 50, 4000):
            q = size * np.sign(rng.uniform(-1, 1, (4000 // hold + 1, B.shape[1])))
            q = np.repeat(q, hold, axis=0)[:4000]
            e = np.asarray(mt._core.lti_response(A, B, C, D, q))
            assert np.all(np.abs(e).max(axis=0) <= bound * (1 + 1e-9))
