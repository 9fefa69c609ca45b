"""Benchmark of issue 11: mt.hinf_norm (C++ level set) against python-control's
``control.norm(sys, "inf")``, side by side in one run.

Cases:
- a random stable system with n = 14, 4 inputs, 4 outputs (the quadrotor's size);
- the real closed loop of the paper's quadrotor design (plant, filter, law (17); about 30
  states), from the disturbance d to the tracking output yr: it has estimator modes at 1
  that this channel does not see, which mt removes first;
- a random stable system with n = 100, 5 inputs, 5 outputs.

Agreement is checked against a dense numpy sweep refined around its peak (a lower bound)
and against python-control run with tol = 1e-10; python-control is timed at its default
tol = 1e-6 (in its favour: mt always solves to rtol = 1e-8).

Targets (issue 11): agreement to 1e-7 relative; mt at least 5x faster than python-control.

    python benchmarks/bench_hinf.py [--quick]
"""

import argparse
import os
import sys

import _timing

TARGET_SPEEDUP = 5.0
TARGET_AGREE = 1e-7


def random_stable(np, n, m, p, seed, radius=0.95):
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((n, n))
    A *= radius / max(abs(np.linalg.eigvals(A)))
    return A, rng.standard_normal((n, m)), rng.standard_normal((p, n)), 0.1 * rng.standard_normal((p, m))


def quadrotor_loop(np, mt):
    from minimax_track.models import quadrotor
    from minimax_track.scenarios import design_quadrotor
    loop = mt.closed_loop_statespace(quadrotor(), design_quadrotor())
    outs = [i for i, s in enumerate(loop.output_labels) if s.startswith("yr[")]
    ins = [i for i, s in enumerate(loop.input_labels) if s.startswith("d[")]
    return loop.A, loop.B[:, ins], loop.C[outs, :], loop.D[np.ix_(outs, ins)]


def main(argv=None):
    parser = _timing.add_common_args(argparse.ArgumentParser(description=__doc__.split("\n")[0]))
    args = parser.parse_args(argv)
    blas = _timing.pin_blas_threads(args.blas_threads)
    repeats = _timing.repeats_of(args)

    import numpy as np
    import control
    import minimax_track as mt
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests"))
    from support.frequency import dense_peak  # the tests' numpy reference sweep

    print(f"bench_hinf: {repeats} repeats (interleaved), median per call; "
          f"numpy {np.__version__}, control {control.__version__}")
    print(f"BLAS threads: {blas}; {_timing.machine_line()}")

    cases = [("random n=14 m=4 p=4", random_stable(np, 14, 4, 4, seed=14)),
             ("quadrotor closed loop d -> yr", quadrotor_loop(np, mt)),
             ("random n=100 m=5 p=5", random_stable(np, 100, 5, 5, seed=100))]
    ok_all = True
    rows = []
    for label, (A, B, C, D) in cases:
        sys_ = control.ss(A, B, C, D, True)
        g_mt = mt.hinf_norm((A, B, C, D))[0]
        try:
            g_pc = control.norm(sys_, "inf", tol=1e-10)  # for agreement: tight
            if not np.isfinite(g_pc):
                raise ValueError(f"returned {g_pc} (it does not remove unseen unit-circle modes)")
        except Exception as e:  # a failing peer is reported, not fatal
            g_pc = None
            print(f"  {label}: control.norm failed: {type(e).__name__}: {e}")
        ref = dense_peak(A, B, C, D)
        fns = {"mt.hinf_norm": lambda: mt.hinf_norm((A, B, C, D))}
        if g_pc is not None:
            fns["control.norm"] = lambda: control.norm(sys_, "inf")  # timed at its default tol
        t = _timing.measure(fns, repeats, min_sample=0.01 if args.quick else 0.05)
        rows.append((label, A.shape[0], g_mt, g_pc, ref, t))

    print()
    print(f"{'case':<32} {'n':>4} {'mt':>11} {'control':>11} {'control/mt':>10}  "
          f"{'norm':>12} {'vs sweep':>9} {'vs control':>10}")
    for label, n, g_mt, g_pc, ref, t in rows:
        tm = t["mt.hinf_norm"]["median"]
        tc = t.get("control.norm", {}).get("median")
        ratio = f"{tc / tm:10.1f}" if tc else "       n/a"
        vs_pc = f"{abs(g_mt - g_pc) / g_pc:10.1e}" if g_pc else "       n/a"
        # mt's result must not be below the sweep's lower bound (beyond 2 rtol = 2e-8).
        vs_ref = (ref - g_mt) / ref
        print(f"{label:<32} {n:>4} {_timing.fmt_time(tm):>11} "
              f"{_timing.fmt_time(tc) if tc else '   failed  ':>11} {ratio}  {g_mt:12.6g} "
              f"{vs_ref:9.1e} {vs_pc}")
        ok_all &= vs_ref <= 2e-8
    print()
    for label, n, g_mt, g_pc, ref, t in rows:
        if "control.norm" not in t:
            continue
        ratio = t["control.norm"]["median"] / t["mt.hinf_norm"]["median"]
        agree = abs(g_mt - g_pc) / g_pc
        print(f"target {'MET    ' if ratio >= TARGET_SPEEDUP else 'NOT MET'} {label}: >= "
              f"{TARGET_SPEEDUP:g}x faster than control.norm ({ratio:.1f}x)")
        print(f"target {'MET    ' if agree <= TARGET_AGREE else 'NOT MET'} {label}: agrees with "
              f"control.norm(tol=1e-10) to {TARGET_AGREE:g} ({agree:.1e})")
    return 0 if ok_all else 1


if __name__ == "__main__":
    sys.exit(main())
