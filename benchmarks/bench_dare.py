"""Benchmark of issue 2: mt.dare (doubling, C++) against scipy.linalg.solve_discrete_are
and control.dare, side by side in one run.

Cases:
- the quadrotor's MDARE: n = 14, 10 inputs ``[B, Bd]``, indefinite weight
  ``blkdiag(Ru, -gamma^2 Rd)`` at gamma = 1.2 x the smallest feasible gamma of the
  paper's design (``mt.design(quadrotor(), weights, marginal="allow")``);
- random stabilisable systems, n = 50, 100, 200, m = n / 5, Q = I, R = I: A is
  Gaussian scaled to spectral radius 1.05 (a few unstable modes), B Gaussian (generic,
  hence controllable).

Every solution is checked: relative difference to scipy's and the relative residual of
each solver's X, computed here in numpy, so that a fast wrong answer is visible.

Targets (issue 2): the MDARE at least 5x faster than scipy; no size slower than scipy.
Targets (issue 14): mt.dare within 1.3x of the limit probe (a bare Eigen doubling loop,
``limit_probe/dare_probe.cpp``, built with the core's flags: ``limit_probe/build.sh DIR``)
at every size; at least 10x scipy on the MDARE and 8x at n >= 100. ``--probe DIR`` adds
the probe as a contender (one per run: CPython loads one extension per name; time a build
with ``EXTRA_FLAGS="-mavx2 -mfma"`` in a second run).

    python benchmarks/bench_dare.py [--quick] [--sizes 50 100 200 400] [--probe DIR]
    MINIMAX_TRACK_CORE_DIR=build/<dir> PYTHONPATH=python python benchmarks/bench_dare.py
"""

import argparse
import sys

import _timing

TARGET_MDARE = 5.0   # scipy / mt on the quadrotor's MDARE
TARGET_ANY = 1.0     # scipy / mt at every size
TARGET_PROBE = 1.3   # mt / limit probe at every size (issue 14)
TARGET_MDARE_14 = 10.0  # scipy / mt on the MDARE (issue 14)
TARGET_LARGE_14 = 8.0   # scipy / mt at n >= 100 (issue 14)
LARGE = 100
CONTROL_MAX_N = 200  # control.dare is scipy's solver again: skipped above this (time)


def load_probes(dirs):
    """name -> module of each limit-probe build (benchmarks/limit_probe/build.sh DIR)."""
    import importlib.util
    import pathlib
    probes = {}
    for d in dirs:
        files = sorted(pathlib.Path(d).glob("_dare_probe*.so"))
        if not files:
            raise SystemExit(f"--probe {d}: no _dare_probe*.so there (build it with "
                             "benchmarks/limit_probe/build.sh DIR)")
        spec = importlib.util.spec_from_file_location("_dare_probe", files[0])
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        flags = mod.flags().replace("-O3 -DNDEBUG", "").strip() or "baseline"
        if f"probe[{flags}]" in probes or mod.__file__ != str(files[0]):
            # CPython keeps one extension module per init name and process.
            raise SystemExit(f"--probe {d}: a second limit probe cannot be loaded into the same "
                             "process; time each build in its own run")
        probes[f"probe[{flags}]"] = mod
    return probes


def quadrotor_mdare(np, sl, mt):
    """(A, B, Q, R) of the quadrotor's MDARE at 1.2 x the design's gamma, and gamma."""
    from minimax_track.models import quadrotor
    plant = quadrotor()
    w = paper_weights(np, mt)
    D = mt.design(plant, w, marginal="allow")
    gamma = 1.2 * D.gamma
    B = np.hstack([plant.B, D.Bd])
    R = sl.block_diag(w.Ru, -gamma ** 2 * w.Rd)
    return (np.array(D.phi), B, np.array(D.Q), R), gamma


def paper_weights(np, mt):
    """The paper's weights for the quadrotor (Section V)."""
    return mt.Weights(Ru=10.0 * np.eye(4), Rd=1e3 * np.eye(6),
                      Q2=np.diag([1e5, 1e4, 1e4, 1e6]), Qw=(0.02 / 3) ** 2 * np.eye(3),
                      Qv=np.eye(14))


def random_system(np, n, seed):
    rng = np.random.default_rng(seed)
    m = max(1, n // 5)
    A = rng.standard_normal((n, n))
    A *= 1.05 / max(abs(np.linalg.eigvals(A)))
    B = rng.standard_normal((n, m))
    return A, B, np.eye(n), np.eye(m)


def residual(np, A, B, Q, R, X):
    """||A'XA - X - A'XB (R + B'XB)^-1 B'XA + Q||_F / ||X||_F."""
    AXB = A.T @ X @ B
    res = A.T @ X @ A - X - AXB @ np.linalg.solve(R + B.T @ X @ B, AXB.T) + Q
    return np.linalg.norm(res) / max(np.linalg.norm(X), 1e-300)


def main(argv=None):
    parser = _timing.add_common_args(argparse.ArgumentParser(description=__doc__.split("\n")[0]))
    parser.add_argument("--sizes", type=int, nargs="+", default=[50, 100, 200],
                        help="sizes of the random systems (default 50 100 200)")
    parser.add_argument("--probe", action="append", default=[],
                        help="directory of a limit-probe build")
    args = parser.parse_args(argv)
    blas = _timing.pin_blas_threads(args.blas_threads)
    repeats = _timing.repeats_of(args)

    import numpy as np
    import scipy
    import scipy.linalg as sl
    import control
    import minimax_track as mt

    print(f"bench_dare: {repeats} repeats (interleaved), median per call; "
          f"numpy {np.__version__}, scipy {scipy.__version__}, control {control.__version__}")
    print(f"BLAS threads: {blas}; {_timing.machine_line()}")

    (Aq, Bq, Qq, Rq), gamma = quadrotor_mdare(np, sl, mt)
    cases = [(f"quadrotor MDARE n=14 m=10 indefinite (gamma={gamma:.4g})", (Aq, Bq, Qq, Rq), True)]
    probes = load_probes(args.probe)
    for n in args.sizes:
        cases.append((f"random n={n} m={n // 5} Q=I R=I", random_system(np, n, seed=n), False))

    solvers = {
        "mt.dare": lambda A, B, Q, R: mt.dare(A, B, Q, R)[0],
        "scipy": lambda A, B, Q, R: sl.solve_discrete_are(A, B, Q, R),
        "control": lambda A, B, Q, R: control.dare(A, B, Q, R)[0],
    }
    for name, mod in probes.items():
        solvers[name] = lambda A, B, Q, R, mod=mod: mod.doubling(A, B, Q, R)
    probe_names = list(probes)
    rows, ok_all, failures = [], True, []
    for label, (A, B, Q, R), is_mdare in cases:
        X = {}
        for name, solve in solvers.items():
            if name == "control" and A.shape[0] > CONTROL_MAX_N:
                continue
            try:
                X[name] = solve(A, B, Q, R)
            except Exception as e:  # a failing solver is reported, not fatal
                failures.append(f"{label}: {name} failed: {type(e).__name__}: {e}")
        if "scipy" not in X or "mt.dare" not in X:
            ok_all = False
            rows.append((label, None, is_mdare))
            continue
        info = mt.solve_dare(A, B, Q, R)
        agree = {name: np.linalg.norm(X[name] - X["scipy"]) / np.linalg.norm(X["scipy"])
                 for name in X if name != "scipy"}
        resid = {name: residual(np, A, B, Q, R, Xn) for name, Xn in X.items()}
        fns = {name: (lambda s=solve: s(A, B, Q, R)) for name, solve in solvers.items() if name in X}
        t = _timing.measure(fns, repeats, min_sample=0.01 if args.quick else 0.03)
        rows.append((label, dict(t=t, agree=agree, resid=resid, iters=info.iterations, n=A.shape[0],
                                 cond=info.condition), is_mdare))

    print()
    print(f"{'case':<48} {'mt.dare':>11} {'scipy':>11} {'control':>11} "
          f"{'scipy/mt':>9} {'control/mt':>10}" + "".join(f" {p:>22} {'mt/probe':>9}" for p in probe_names))
    for label, r, _ in rows:
        if r is None:
            print(f"{label:<48} (a solver failed, see below)")
            continue
        t = r["t"]
        tm = t["mt.dare"]["median"]
        cells = [_timing.fmt_time(t[k]["median"]) if k in t else
                 ("  skipped  " if k == "control" and r["n"] > CONTROL_MAX_N else "   failed  ")
                 for k in ("mt.dare", "scipy", "control")]
        ratio_s = t["scipy"]["median"] / tm
        ratio_c = f"{t['control']['median'] / tm:10.1f}" if "control" in t else "       n/a"
        pcells = "".join(f" {_timing.fmt_time(t[p]['median']):>22} {tm / t[p]['median']:9.2f}"
                         if p in t else f" {'failed':>22} {'n/a':>9}" for p in probe_names)
        print(f"{label:<48} {cells[0]:>11} {cells[1]:>11} {cells[2]:>11} {ratio_s:9.1f} {ratio_c}{pcells}")

    print()
    print("agreement (||X - X_scipy||_F / ||X_scipy||_F) and relative residuals "
          "||DARE(X)||_F / ||X||_F, computed in numpy:")
    for label, r, _ in rows:
        if r is None:
            continue
        a = ", ".join(f"{k} {v:.1e}" for k, v in r["agree"].items())
        s = ", ".join(f"{k} {v:.1e}" for k, v in r["resid"].items())
        print(f"  {label}: diff {a}; residual {s}; mt doublings {r['iters']}, "
              f"equation condition {r['cond']:.1e}")
    for f in failures:
        print("  FAILURE:", f)

    print()
    verdicts = []
    for label, r, is_mdare in rows:
        if r is None:
            continue
        ratio = r["t"]["scipy"]["median"] / r["t"]["mt.dare"]["median"]
        bad = not (r["agree"]["mt.dare"] <= 1e-6)  # NaN counts as disagreement
        if is_mdare:
            verdicts.append((f"MDARE >= {TARGET_MDARE:g}x faster than scipy", ratio >= TARGET_MDARE,
                             f"{ratio:.1f}x"))
        verdicts.append((f"{label.split(' (')[0]}: not slower than scipy", ratio >= TARGET_ANY,
                         f"{ratio:.1f}x"))
        n = r["n"]
        if is_mdare:
            verdicts.append((f"MDARE >= {TARGET_MDARE_14:g}x faster than scipy (issue 14)",
                             ratio >= TARGET_MDARE_14, f"{ratio:.1f}x"))
        elif n >= LARGE:
            verdicts.append((f"{label.split(' (')[0]}: >= {TARGET_LARGE_14:g}x faster than scipy "
                             "(issue 14)", ratio >= TARGET_LARGE_14, f"{ratio:.1f}x"))
        if probe_names and probe_names[0] in r["t"]:
            slow = r["t"]["mt.dare"]["median"] / r["t"][probe_names[0]]["median"]
            verdicts.append((f"{label.split(' (')[0]}: within {TARGET_PROBE:g}x of {probe_names[0]} "
                             "(issue 14)", slow <= TARGET_PROBE, f"{slow:.2f}x"))
        verdicts.append((f"{label.split(' (')[0]}: mt agrees with scipy to 1e-6", not bad,
                         f"{r['agree']['mt.dare']:.1e}"))
    for text, ok, value in verdicts:
        if "agrees" in text:
            ok_all &= ok  # a wrong answer fails the run; a missed speed target is only printed
        print(f"target {'MET    ' if ok else 'NOT MET'} {text} ({value})")
    return 0 if ok_all else 1


if __name__ == "__main__":
    sys.exit(main())
