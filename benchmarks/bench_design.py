"""Benchmark of issue 2: the whole mt.design (six steps, gamma bisection to 1e-6 relative)
against the same six steps written plainly with numpy/scipy (benchmarks/scipy_design_peer.py),
side by side in one run, on the paper's quadrotor (marginal="allow") with the paper's weights.

The peer's gamma and its gains Kx, Kr, Kd are checked against mt.design's (relative
differences printed; the run fails when they disagree), and both gamma logs are compared
trial by trial.

Besides the totals, a breakdown: the peer's step 2 (the filter Riccati recursion; scipy's
solver fails on this filter, ERRATA N2) and its gamma search alone, and mt.design with the
gamma given (no search), so that one sees where each spends its time. The second ratio,
"peer without step 2", charges the peer nothing for its filter: a stricter comparison.

Target (issue 2): the whole design at least 10x faster than the scipy peer.

    python benchmarks/bench_design.py [--quick]           # after pip install .
    MINIMAX_TRACK_CORE_DIR=build/<dir> PYTHONPATH=python python benchmarks/bench_design.py
"""

import argparse
import sys

import _timing

TARGET = 10.0  # peer / mt for the whole design
AGREE = 1e-6   # relative agreement required of gamma and the gains


def main(argv=None):
    parser = _timing.add_common_args(argparse.ArgumentParser(description=__doc__.split("\n")[0]))
    args = parser.parse_args(argv)
    blas = _timing.pin_blas_threads(args.blas_threads)
    repeats = _timing.repeats_of(args)

    import numpy as np
    import scipy
    import minimax_track as mt
    from minimax_track.models import quadrotor

    import scipy_design_peer as peer
    from bench_dare import paper_weights

    print(f"bench_design: {repeats} repeats (interleaved), median per call; "
          f"numpy {np.__version__}, scipy {scipy.__version__}")
    print(f"BLAS threads: {blas}; {_timing.machine_line()}")

    plant = quadrotor()
    w = paper_weights(np, mt)
    D = mt.design(plant, w, marginal="allow")
    P = peer.design_plant(plant, w)

    rel = {k: float(np.linalg.norm(getattr(P, k) - getattr(D, k)) / np.linalg.norm(getattr(D, k)))
           for k in ("K1", "L", "P", "Kx", "Kr", "Kd", "KS2")}
    rel_gamma = abs(P.gamma - D.gamma) / D.gamma
    same_log = (len(P.gamma_log) == len(D.gamma_log) and all(
        ok == t["feasible"] and failed == t["failed"]
        for (_, ok, failed), t in zip(P.gamma_log, D.gamma_log)))

    # Inputs of the peer's parts, for the breakdown.
    n, nd = plant.n, plant.nd
    Aa = np.block([[plant.A, plant.G], [np.zeros((nd, n)), np.eye(nd)]])
    Ca = np.hstack([plant.C, plant.H])
    Qp = np.zeros((n + nd, n + nd))
    Qp[n:, n:] = w.Qw
    RN = plant.V @ w.Qv @ plant.V.T
    phi, Bd, Q = np.array(D.phi), np.array(D.Bd), np.array(D.Q)

    fns = {
        "mt.design": lambda: mt.design(plant, w, marginal="allow"),
        "peer": lambda: peer.design_plant(plant, w),
        "mt.design gamma given": lambda: mt.design(plant, w, marginal="allow", gamma=D.gamma),
        "peer step 2 (filter recursion)": lambda: peer.filter_gain(Aa, Ca, Qp, RN),
        "peer gamma search": lambda: peer.search_gamma(phi, plant.B, Bd, Q, w.Ru, w.Rd),
    }
    t = _timing.measure(fns, repeats, min_sample=0.05 if args.quick else 0.2)
    tm = t["mt.design"]["median"]
    tp = t["peer"]["median"]
    tp_no_filter = tp - t["peer step 2 (filter recursion)"]["median"]

    print()
    print(f"quadrotor: n = {n}, m = {plant.m}, nd = {nd}, p = {plant.p}; "
          f"{len(D.gamma_log)} gamma trials (peer {len(P.gamma_log)}); "
          f"peer's filter recursion: {P.filter_steps} Riccati steps")
    print(f"{'':<34} {'median':>11} {'min':>11} {'max':>11} {'calls/sample':>12}")
    for name, s in t.items():
        print(f"{name:<34} {_timing.fmt_time(s['median']):>11} {_timing.fmt_time(s['min']):>11} "
              f"{_timing.fmt_time(s['max']):>11} {s['number']:>12}")
    ratio = tp / tm
    ratio_strict = tp_no_filter / tm
    print()
    print(f"ratio peer / mt.design (whole design)      {ratio:7.1f}")
    print(f"ratio peer without step 2 / mt.design      {ratio_strict:7.1f}")
    print(f"ratio peer gamma search / mt.design        "
          f"{t['peer gamma search']['median'] / tm:7.1f}")

    print()
    print(f"agreement peer vs mt: gamma {rel_gamma:.1e} (peer {P.gamma:.9g}, mt {D.gamma:.9g}); "
          + ", ".join(f"{k} {v:.1e}" for k, v in rel.items()))
    print(f"gamma logs identical trial by trial (feasible, failed condition): {same_log}")
    agree = rel_gamma <= AGREE and all(rel[k] <= AGREE for k in ("Kx", "Kr", "Kd"))

    print()
    print(f"target {'MET    ' if ratio >= TARGET else 'NOT MET'} whole design >= {TARGET:g}x "
          f"faster than the scipy peer ({ratio:.1f}x; {ratio_strict:.1f}x without the peer's "
          f"filter recursion)")
    print(f"check  {'OK     ' if agree else 'FAILED '} gamma, Kx, Kr, Kd agree to {AGREE:g}")
    return 0 if agree else 1


if __name__ == "__main__":
    sys.exit(main())
