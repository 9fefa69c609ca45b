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

Then random plants of n = 4, 14, 30, 60, 100 states (``random_case``: m = max(2, n // 5),
nd = 2, r = 2, every state measured, so that scipy's filter solver works and the peer needs no
recursion), each designed by both, with the same checks of gamma and the gains.

Targets (issue 14): the whole design at least 25x faster than the scipy peer on the quadrotor,
at least 10x at n = 30 and n = 60, and not slower at any size.

    python benchmarks/bench_design.py [--quick]           # after pip install .
    MINIMAX_TRACK_CORE_DIR=build/<dir> PYTHONPATH=python python benchmarks/bench_design.py
"""

import argparse
import sys

import _timing

TARGET = 25.0        # peer / mt for the whole design, quadrotor
TARGET_SIZED = 10.0  # the same at n = 30 and n = 60
SIZES = (4, 14, 30, 60, 100)
AGREE = 1e-6   # relative agreement required of the gains (at the same gamma)
GAMMA_TOL = 1e-6  # both searches' relative tolerance (mt.design's default gamma_tol)


def random_case(np, mt, n, seed=0):
    """A random plant of n states meeting the paper's assumptions, and its weights.

    A Gaussian scaled to spectral radius 1.05 (step 1 matters), B (n, max(2, n // 5)),
    G (n, 2), Cr (2, n) Gaussian, C = I (every state measured: the augmented pair is
    detectable), H = 0.1 x Gaussian, V = I; Ru = I, Rd = I, Q2 = 10 I, Qw = 1e-2 I,
    Qv = 1e-3 I.
    """
    rng = np.random.default_rng(seed)
    m, nd, r = max(2, n // 5), 2, 2
    A = rng.standard_normal((n, n))
    A *= 1.05 / max(abs(np.linalg.eigvals(A)))
    B, G = rng.standard_normal((n, m)), rng.standard_normal((n, nd))
    Cr = rng.standard_normal((r, n))
    plant = mt.Plant(A, B, G, Cr, np.eye(n), 0.1 * rng.standard_normal((n, nd)), np.eye(n))
    w = mt.Weights(Ru=np.eye(m), Rd=np.eye(2 * nd), Q2=10.0 * np.eye(r), Qw=1e-2 * np.eye(nd),
                   Qv=1e-3 * np.eye(n))
    return plant, w


def agreement(np, peer, plant, w, P, D):
    """Relative differences peer vs mt of gamma and the gains, and whether they agree.

    Each search returns its own point within gamma_tol above the smallest gamma (mt's interpolation
    steps and the peer's bisection stop at different points), and near the edge of
    feasibility the gains move much more than gamma (quadrotor: P by 60x the relative change
    of gamma). So the gammas must agree to 2 gamma_tol, and the gains are compared with the
    peer's design at mt's gamma."""
    at = peer.design_plant(plant, w, gamma=D.gamma)
    rel = {k: float(np.linalg.norm(getattr(at, k) - getattr(D, k)) / np.linalg.norm(getattr(D, k)))
           for k in ("K1", "L", "P", "Kx", "Kr", "Kd", "KS2")}
    rel_gamma = abs(P.gamma - D.gamma) / D.gamma
    ok = rel_gamma <= 2 * GAMMA_TOL and all(rel[k] <= AGREE for k in ("Kx", "Kr", "Kd"))
    return rel_gamma, rel, ok


def sized_cases(np, mt, peer, repeats, quick):
    """Random plants of SIZES states: mt.design against the peer; returns whether all agree."""
    print()
    print("random plants (random_case): trials of mt and of the peer, medians, ratio peer / mt,")
    print("and 'fixed' = (peer - peer's search) / mt.design with gamma given")
    print(f"{'n':>4} {'trials':>7} {'peer':>7} {'mt.design':>11} {'gamma given':>11} "
          f"{'peer':>11} {'ratio':>6} {'fixed':>6}   agreement (gamma, Kx, Kr, Kd)")
    ratios, all_ok = {}, True
    for n in SIZES:
        plant, w = random_case(np, mt, n)
        D = mt.design(plant, w)
        P = peer.design_plant(plant, w)
        rel_gamma, rel, ok = agreement(np, peer, plant, w, P, D)
        all_ok &= ok
        phi, Bd, Q = np.array(D.phi), np.array(D.Bd), np.array(D.Q)
        t = _timing.measure({
            "mt": lambda: mt.design(plant, w),
            "mt given": lambda: mt.design(plant, w, gamma=D.gamma),
            "peer": lambda: peer.design_plant(plant, w),
            "peer search": lambda: peer.search_gamma(phi, plant.B, Bd, Q, w.Ru, w.Rd),
        }, repeats, min_sample=0.05 if quick else 0.2)
        tm, tg, tp, ts = (t[k]["median"] for k in ("mt", "mt given", "peer", "peer search"))
        ratios[n] = tp / tm
        # "fixed": the peer's design without its search against mt's design with gamma given
        print(f"{n:>4} {len(D.gamma_log):>7} {len(P.gamma_log):>7} {_timing.fmt_time(tm):>11} "
              f"{_timing.fmt_time(tg):>11} {_timing.fmt_time(tp):>11} {tp / tm:6.1f} "
              f"{(tp - ts) / tg:6.1f}   {rel_gamma:.1e}, {rel['Kx']:.1e}, {rel['Kr']:.1e}, "
              f"{rel['Kd']:.1e}{'' if ok else '  DISAGREE'}")
    return ratios, all_ok


def main(argv=None):
    parser = _timing.add_common_args(argparse.ArgumentParser(description=__doc__.split("\n")[0]))
    parser.add_argument("--no-sizes", dest="sizes", action="store_false",
                        help="the quadrotor only (skip the random plants of n = 4 ... 100)")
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

    rel_gamma, rel, agree = agreement(np, peer, plant, w, P, D)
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
    print(f"agreement peer vs mt: gamma {rel_gamma:.1e} (peer {P.gamma:.9g}, mt {D.gamma:.9g}); at mt's gamma: "
          + ", ".join(f"{k} {v:.1e}" for k, v in rel.items()))
    print(f"gamma logs identical trial by trial (feasible, failed condition): {same_log} "
          f"(the peer bisects; mt's interpolation steps take other trials)")

    ratios, sized_agree = sized_cases(np, mt, peer, repeats, args.quick) if args.sizes else ({}, True)
    agree = agree and sized_agree

    print()
    print(f"target {'MET    ' if ratio >= TARGET else 'NOT MET'} whole design >= {TARGET:g}x "
          f"faster than the scipy peer ({ratio:.1f}x; {ratio_strict:.1f}x without the peer's "
          f"filter recursion)")
    for n in (30, 60):
        if n in ratios:
            print(f"target {'MET    ' if ratios[n] >= TARGET_SIZED else 'NOT MET'} n = {n}: "
                  f">= {TARGET_SIZED:g}x ({ratios[n]:.1f}x)")
    if ratios:
        slowest = min(ratios, key=ratios.get)
        print(f"target {'MET    ' if ratios[slowest] >= 1.0 else 'NOT MET'} no size slower than "
              f"the peer (smallest ratio {ratios[slowest]:.1f}x at n = {slowest})")
    print(f"check  {'OK     ' if agree else 'FAILED '} gamma to {2 * GAMMA_TOL:g}, Kx, Kr, Kd (at mt's "
          f"gamma) to {AGREE:g}")
    return 0 if agree else 1


if __name__ == "__main__":
    sys.exit(main())
