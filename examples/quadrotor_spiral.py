"""The paper's Section V with the public API: design the minimax tracker for the quadrotor,
fly the ascending spiral, and compare (the same as ``minimax-track quadrotor``).

    python examples/quadrotor_spiral.py [--out results/quadrotor_spiral] [--duration 60]

Step by step below: the design and what it reports (gamma, the filter's marginal modes,
the real estimator dynamics), one run and its metrics, then the whole comparison with its
table and figures.
"""

import argparse
import os
import sys

from minimax_track.scenarios import quadrotor_spiral as qs

HERE = os.path.dirname(os.path.abspath(__file__))
RESULTS = os.path.join(os.path.dirname(HERE), "results")  # at the repository root, git-ignored


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(RESULTS, "quadrotor_spiral"),
                    help="figure directory (default: results/quadrotor_spiral at the "
                         "repository root)")
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)

    # 1. The design: the paper's Ru, Rd, Q2; Qw, Qv and the Qx on the body rates are ours.
    design = qs.design_quadrotor(qs.paper_weights())
    info = qs.design_info(design)
    print(f"gamma = {design.gamma:.6g} (paper: {qs.PAPER['gamma']}); binding condition: "
          f"{info['binding_condition']}")
    for mode in design.marginal_modes:
        print(f"  filter mode at |z| = {abs(mode['eigenvalue']):.6f}: {mode['kind']} along "
              f"{', '.join(mode['states'])}")
    print(f"  real estimator error dynamics: spectral radius {info['estimator_radius']:.10f}, "
          f"largest modulus off the unit circle {info['estimator_radius_off_circle']:.4f}")

    # 2. One run: the nonlinear quadrotor with the stochastic wind.
    result = qs.run(design, duration=args.duration, wind=True, nonlinear=True, seed=args.seed)
    m = qs.scenario_metrics(result)
    print(f"nonlinear, with w: azimuth error {m['azimuth_ss_deg']:+.4f} deg, altitude error "
          f"{m['altitude_err_min_cm']:+.2f} .. {m['altitude_err_max_cm']:+.2f} cm, rms u "
          f"{m['rms_u_cm_s']:.3f} cm/s, rms v {m['rms_v_cm_s']:.3f} cm/s")

    # 3. The whole comparison: table and figures.
    comp = qs.run_all(duration=args.duration, seed=args.seed,
                      progress=lambda line: print(line, file=sys.stderr))
    print()
    print(qs.comparison_table(comp))
    from minimax_track.scenarios.plots import save_figures
    for path in save_figures(comp, args.out):
        print("wrote", path)


if __name__ == "__main__":
    main()
