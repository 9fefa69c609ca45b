"""A bounded fuzz of the public API (issue 9): degenerate sizes, NaN/Inf, complex arrays,
huge and tiny scales, radius-1 systems and bad options.

Every call must either return a result that passes an independent check in numpy
(residual, closed-loop radius, P >= 0) or raise an ``mt.DesignError``; anything else (a
crash, another exception, a hang) fails. Each example runs under an alarm: a hang raises
TimeoutError inside the C++ work through its cancellation hook.

The number of examples per function is ``MT_FUZZ_EXAMPLES`` (default 60, so that CI stays
quick); run ``MT_FUZZ_EXAMPLES=1500 python -m pytest tests/test_fuzz.py`` for ~10^4 cases.
"""

import os
import signal
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

import minimax_track as mt
from support.frequency import dense_sigma
from support.riccati import dare_residual

EXAMPLES = int(os.environ.get("MT_FUZZ_EXAMPLES", "60"))
TIMEOUT_S = 20  # a single call of these sizes takes milliseconds; 20 s means a hang
FUZZ = settings(max_examples=EXAMPLES, deadline=None, derandomize=True,
                suppress_health_check=list(HealthCheck))


class _Alarm:
    def __enter__(self):
        def boom(signum, frame):
            raise TimeoutError(f"no answer within {TIMEOUT_S} s")
        self.old = signal.signal(signal.SIGALRM, boom)
        signal.alarm(TIMEOUT_S)

    def __exit__(self, *exc):
        signal.alarm(0)
        signal.signal(signal.SIGALRM, self.old)


def call(fn, *args, **kwargs):
    """fn(...) or None when it raised a DesignError; other exceptions propagate."""
    with _Alarm(), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            return fn(*args, **kwargs)
        except mt.DesignError as exc:
            assert str(exc), "an error must say what went wrong"
            return None


# ---- strategies ------------------------------------------------------------------------

SPECIAL = st.sampled_from([0.0, 1.0, -1.0, np.nan, np.inf, -np.inf, 1e-300, 1e300])


@st.composite
def matrix(draw, rows, cols, allow_bad=True):
    """A rows x cols matrix: Gaussian at a random scale, sometimes with special entries,
    sometimes complex or of a wrong shape."""
    kind = draw(st.sampled_from(["normal"] * 8 + (["special", "complex", "shape"] if allow_bad else [])))
    if kind == "shape":
        rows, cols = draw(st.integers(0, 4)), draw(st.integers(0, 4))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    scale = 10.0 ** draw(st.sampled_from([-100, -8, -1, 0, 0, 0, 1, 8, 100]))
    M = scale * rng.standard_normal((rows, cols))
    if kind == "special" and M.size:
        M.flat[draw(st.integers(0, M.size - 1))] = draw(SPECIAL)
    if kind == "complex":
        M = M + 1j * rng.standard_normal(M.shape)
    return M


@st.composite
def system(draw):
    """(A, B) with a structured A: random, radius exactly 1 (identity, rotation, Jordan
    block at 1), unstable, nilpotent or zero."""
    n = draw(st.integers(0, 5))
    m = draw(st.integers(0, 3))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    kind = draw(st.sampled_from(["random", "identity", "rotation", "jordan", "nilpotent", "zero"]))
    A = rng.standard_normal((n, n))
    if kind == "random" and n:
        A *= draw(st.sampled_from([0.5, 0.99, 1.0, 1.5])) / max(abs(np.linalg.eigvals(A)))
    elif kind == "identity":
        A = np.eye(n)
    elif kind == "rotation" and n >= 2:
        c, s = np.cos(0.3), np.sin(0.3)
        A = np.eye(n)
        A[:2, :2] = [[c, -s], [s, c]]
    elif kind == "jordan":
        A = np.eye(n) + np.eye(n, k=1)
    elif kind == "nilpotent":
        A = np.eye(n, k=1)
    elif kind == "zero":
        A = np.zeros((n, n))
    B = draw(matrix(n, m))
    return A, B


def psd(rng, n, rank, scale=1.0):
    F = rng.standard_normal((n, rank))
    return scale * F @ F.T


# ---- independent checks ----------------------------------------------------------------

def assert_verified_dare(A, B, Q, R, X):
    assert np.all(np.isfinite(X))
    assert np.allclose(X, X.T, rtol=0, atol=1e-10 * max(np.abs(X).max(), 1e-300))
    res, Ac = dare_residual(A, B, Q, R, X)
    if np.isfinite(res):  # numpy's own products may overflow at extreme scales
        assert res < 1e-6
        # The core certified this closed loop stable by Lyapunov; numpy's eigenvalues of a
        # defective matrix may sit eps^(1/k) off, so 1e-6 of slack.
        assert max(abs(np.linalg.eigvals(Ac)), default=0.0) < 1 + 1e-6


# ---- the fuzz --------------------------------------------------------------------------

@FUZZ
@given(system(), st.data())
def test_fuzz_dare(sysm, data):
    A, B = sysm
    n, m = A.shape[0], B.shape[1] if B.ndim == 2 else 0
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    Q = data.draw(st.one_of(st.just(psd(rng, n, data.draw(st.integers(0, n)))), matrix(n, n)))
    R = data.draw(st.one_of(st.just(np.eye(m)), st.just(np.diag(rng.uniform(-1, 1, m))),
                            st.just(np.zeros((m, m))), matrix(m, m)))
    out = call(mt.dare, A, B, Q, R)
    event("solved" if out is not None else "refused")
    if out is not None:
        X = out[0]
        Q, R = np.asarray(Q), np.asarray(R)
        assert_verified_dare(A, np.asarray(B).real, 0.5 * (Q + Q.T).real, 0.5 * (R + R.T).real, X)


@FUZZ
@given(system(), st.data())
def test_fuzz_dlqr_dlqe(sysm, data):
    A, B = sysm
    n = A.shape[0]
    m = B.shape[1] if np.ndim(B) == 2 else 0
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    Q = psd(rng, n, data.draw(st.integers(0, n)))
    R = data.draw(st.one_of(st.just(np.eye(m)), matrix(m, m)))
    out = call(mt.dlqr, A, B, Q, R)
    if out is not None:
        K, S, E = out
        assert max(abs(E), default=0.0) < 1
        R = np.asarray(R).real
        # S >= 0 only for a definite cost; an indefinite R is solved anyway (with an
        # IndefiniteCostWarning, as python-control does) and its S need not be.
        if np.linalg.eigvalsh(0.5 * (R + R.T)).min(initial=1.0) > 0:
            scale = max(np.abs(S).max(initial=0.0), 1e-300)
            assert np.linalg.eigvalsh(S).min(initial=0.0) >= -1e-8 * scale
        assert_verified_dare(A, np.asarray(B).real, Q, R, S)
    p = data.draw(st.integers(0, 3))
    C = data.draw(matrix(p, n))
    G = data.draw(matrix(n, data.draw(st.integers(0, 3))))
    q = np.shape(G)[1] if np.ndim(G) == 2 else 0
    out = call(mt.dlqe, A, G, C, np.eye(q), np.eye(p))
    if out is not None:
        L, P, E = out
        assert max(abs(E), default=0.0) < 1
        assert np.linalg.eigvalsh(P).min(initial=0.0) >= -1e-8 * max(np.abs(P).max(initial=0.0), 1e-300)
        C, G = np.asarray(C).real, np.asarray(G).real
        assert_verified_dare(A.T, C.T, G @ G.T, np.eye(p), P)


@FUZZ
@given(system(), st.data())
def test_fuzz_hinf_norm_and_sigma_max_response(sysm, data):
    A, B = sysm
    n = A.shape[0]
    m = B.shape[1] if np.ndim(B) == 2 else 0
    p = data.draw(st.integers(0, 3))
    C, D = data.draw(matrix(p, n)), data.draw(matrix(p, m))
    out = call(mt.hinf_norm, (A, B, C, D))
    event("norm" if out is not None else "refused")
    if out is not None:
        gpeak, fpeak = out
        assert np.isfinite(gpeak) and gpeak >= 0 and 0 <= fpeak <= np.pi
        Ar, Br, Cr, Dr = (np.asarray(M).real for M in (A, B, C, D))
        with np.errstate(all="ignore"):
            sweep = dense_sigma(Ar, Br, Cr, Dr, np.linspace(0, np.pi, 33))
        # Seen modes are stable, so the sweep is finite wherever numpy's LU is (unseen
        # unit-circle modes can make e^{jw} I - A singular at their own angle).
        finite = sweep[np.isfinite(sweep)]
        scale = max(gpeak, 1e-300)
        if finite.size and np.isfinite(np.abs(Ar).max(initial=0) * np.abs(Br).max(initial=0)
                                       * np.abs(Cr).max(initial=0)):
            # rtol 1e-8 plus rounding of numpy's own LU near resonant poles: 1e-6.
            assert finite.max() <= scale * (1 + 1e-6) + 1e-12 * np.abs(Dr).max(initial=0)
    omega = data.draw(st.one_of(st.just(np.linspace(0, np.pi, 5)), matrix(1, 3).map(np.ravel)))
    got = call(mt.sigma_max_response, (A, B, C, D), omega)
    if got is not None:
        assert got.shape == np.shape(omega) and np.all(got >= 0)


def spoil(M, bad):
    """M with one bad ingredient: a NaN or Inf entry, complex, negated, empty or a string."""
    M = np.array(M, dtype=complex if bad == 1j else float)
    if isinstance(bad, str):
        return np.zeros((0, 0)) if bad == "empty" else bad
    if bad == 1j:
        return M + 1j
    if bad == -1.0:
        return -M
    M.flat[0] = bad
    return M


OPTIONS = st.fixed_dictionaries({}, optional={
    "gamma_max": st.sampled_from([np.nan, -5.0, 0.0, np.inf, 1e-9, 1e8]),
    "gamma": st.sampled_from([None, np.nan, -1.0, 0.5, 10.0, np.inf]),
    "gamma_tol": st.sampled_from([np.nan, 0.0, 2.0, 1e-6]),
    "gamma_margin": st.sampled_from([np.nan, 0.5, 1.0, 1.05]),
    "marginal": st.sampled_from(["raise", "allow", "maybe"]),
})


@FUZZ
@given(st.integers(0, 2**32 - 1), st.sampled_from(["random", "identity", "double_integrator"]),
       st.integers(1, 4), OPTIONS, st.booleans())
def test_fuzz_plant_weights_design_simulate(seed, kind, n, options, corrupt):
    rng = np.random.default_rng(seed)
    m, nd, r = 1 + seed % 2, 1, 1
    if kind == "random":
        A = rng.standard_normal((n, n))
        A *= rng.uniform(0.5, 1.2) / max(abs(np.linalg.eigvals(A)))
    elif kind == "identity":
        A = np.eye(n)
    else:
        A = np.eye(n) + 0.1 * np.eye(n, k=1)
    B, G = rng.standard_normal((n, m)), rng.standard_normal((n, nd))
    Cr, C = rng.standard_normal((r, n)), np.eye(n)
    H, V = 0.1 * rng.standard_normal((n, nd)), np.eye(n)
    args = [A, B, G, Cr, C, H, V]
    wargs = [np.eye(m), np.eye(2 * nd), 10 * np.eye(r), 1e-2 * np.eye(nd), 1e-3 * np.eye(n)]
    dt = 0.1
    if corrupt:  # one bad ingredient somewhere
        which = int(rng.integers(0, 9))
        bad = [np.nan, 1j, "abc", np.inf, -1.0, "empty"][int(rng.integers(0, 6))]
        if which < 7:
            args[which] = spoil(args[which], bad)
        elif which == 7:
            dt = bad if not isinstance(bad, str) or bad == "abc" else 0.0
        else:
            k = int(rng.integers(0, 5))
            wargs[k] = spoil(wargs[k], bad)
    plant = call(mt.Plant, *args, dt=dt)
    if plant is None:
        return
    weights = call(mt.Weights, *wargs)
    if weights is None:
        return
    d = call(mt.design, plant, weights, **options)
    event("designed" if d is not None else "design refused")
    if d is None:
        return
    # An independent look at what was returned: the stabilised phi and the game loop.
    assert max(abs(np.linalg.eigvals(d.phi))) < 1
    assert d.report["phi_radius"]["ok"] and d.report["mdare_residual"]["ok"]
    N = 50
    r_ref = np.linspace(0, 1, N + 1).reshape(-1, 1)
    res = call(mt.simulate, plant, d, r_ref, d=[0.1], seed=int(seed % 1000))
    if res is not None:
        assert np.all(np.isfinite(res.x)) and np.all(np.isfinite(res.u))


@FUZZ
@given(system(), st.data())
def test_fuzz_peak_gain(sysm, data):
    A, B = sysm
    n = A.shape[0]
    m = B.shape[1] if np.ndim(B) == 2 else 0
    p = data.draw(st.integers(0, 3))
    C, D = data.draw(matrix(p, n)), data.draw(matrix(p, m))
    tol = data.draw(st.sampled_from([1e-9, 1e-6, 1e-3, 0.0, -1.0, np.nan, 1.0, "x"]))
    max_steps = data.draw(st.sampled_from([None, None, 5, 10**4, 0, -3, 2.5]))
    out = call(mt.peak_gain, (A, B, C, D), tol=tol, max_steps=max_steps)
    event("gain" if out is not None else "refused")
    if out is None:
        return
    lo, hi = np.asarray(out.lower), np.asarray(out.upper)
    assert lo.shape == hi.shape == (p, m)
    assert np.all(lo >= 0) and np.all(lo <= hi) and not np.any(np.isnan(hi))
    Ar, Br, Cr, Dr = (np.asarray(M).real for M in (A, B, C, D))
    finite = np.isfinite(hi)
    assert np.all(hi[finite] >= np.abs(Dr)[finite] * (1 - 1e-12))  # g_ij >= |D_ij|
    # A partial sum of |C A^k B| is a lower bound of every finite entry (20 terms; 1e-8:
    # the core's own rounding of the same sums at these scales).
    with np.errstate(all="ignore"):
        term, partial = Br.copy(), np.abs(Dr).copy()
        for _ in range(20):
            partial = partial + np.abs(Cr @ term)
            term = Ar @ term
    ok = finite & np.isfinite(partial)
    assert np.all(partial[ok] <= hi[ok] * (1 + 1e-8) + 1e-300)


@pytest.fixture(scope="module")
def small_design():
    from support.designs import real_design
    from support.plants import small_plant
    return real_design(small_plant(seed=3))


BOUND = st.sampled_from([0.0, 1.0, 1e-3, 1e6, -1.0, np.nan, np.inf, [1.0], "x", 1j])


@FUZZ
@given(st.data())
def test_fuzz_guarantees_of_a_design(small_design, data):
    # The guarantee methods of a Design on bad and odd arguments: a result that passes its
    # own sanity check or a DesignError, never a crash, a hang or another exception.
    d = small_design
    which = data.draw(st.sampled_from(["error_bound", "loop_norms", "worst", "preview"]))
    if which == "error_bound":
        kw = {k: data.draw(BOUND) for k in data.draw(
            st.sets(st.sampled_from(["r_max", "dr_max", "d_max", "w_max", "v_max"])))}
        out = call(d.error_bound, **kw)
        if out is not None:
            out = np.asarray(out)
            assert out.shape == (d.plant.r,) and np.all(out >= 0)
    elif which == "loop_norms":
        inputs = tuple(data.draw(st.lists(st.sampled_from(["r", "dr", "d", "w", "v", "x", ""]),
                                          max_size=3)))
        rtol = data.draw(st.sampled_from([1e-8, 1e-3, 0.0, -1.0, np.nan, 2.0]))
        out = call(d.loop_norms, inputs, per_output=data.draw(st.booleans()), rtol=rtol)
        if out is not None:
            assert len(out) == len(inputs) * (1 + (d.plant.r if out.rows and any(
                row["output"] != "e" for row in out) else 0))
            for row in out:
                # rtol was accepted, so no channel may have failed on it.
                assert row["status"] in ("finite", "unbounded"), row
                if row["status"] == "finite":
                    assert np.isfinite(row["norm"]) and row["norm"] >= 0
                else:
                    assert row["norm"] == np.inf and row["detail"]
    elif which == "worst":
        n_steps = data.draw(st.sampled_from([1, 7, 100, 0, -1, 2.5, np.nan, "x"]))
        loop = data.draw(st.sampled_from(["state_feedback", "closed_loop", "open"]))
        kind = data.draw(st.sampled_from(["sinusoid", "finite", "square"]))
        amplitude = data.draw(st.sampled_from([1.0, 1e-3, 0.0, -1.0, np.inf]))
        out = call(d.worst_case_disturbance, n_steps, loop=loop, kind=kind, amplitude=amplitude)
        if out is not None:
            assert out.signal.shape[0] == n_steps and np.all(np.isfinite(out.signal))
            assert np.isfinite(out.gain) and out.gain >= 0
    else:
        Np = data.draw(st.sampled_from([0, 1, 5, 60, -1, 1.5, np.nan, "x", 10**7]))
        out = call(d.preview_gains, Np)
        if out is not None:
            assert out.Kp.shape == (Np, d.plant.m, d.plant.r) and out.ramp_residual <= 1e-8
