"""Parameter study of the quadrotor of Section V: gamma and the tracking errors against the
scaling of the disturbance weight Rd and of the stochastic wind, over several noise seeds.

    python examples/quadrotor_study.py                 # 9 x 5 x 5 = 225 points, ~10 s on 2 cores
    python examples/quadrotor_study.py --full          # 17 x 9 x 20 = 3060 points, ~1-2 min
    python examples/quadrotor_study.py --scheduler tcp://host:8786   # on a Dask cluster
    minimax-track study examples/quadrotor_study.toml  # the default study, from TOML

Results go to ``results/quadrotor_study.parquet/`` at the repository root (git-ignored; the
same directory as ``quadrotor_study.toml``'s; resumable: run again after an interruption and
only the missing points run); the plot to ``results/quadrotor_study.png``.

Each point designs the controller with ``Rd`` scaled by ``rd_scale`` (the paper's weights
otherwise) and simulates the 60 s ascending spiral with the stochastic wind scaled by
``wind_scale`` (the paper's +-0.02 m/s^2 times the scale; the filter keeps the paper's
``Qw``: a mismatched wind).

What it shows: gamma falls as 1/sqrt(Rd scale) while the controller does not change at all
(the design depends on gamma^2 Rd only, so the tracking errors are flat in Rd); the
stochastic wind of the paper is small beside the sensor noise and starts to matter from
about 16 times its size.
"""

import argparse
import functools
import os

import numpy as np

from minimax_track.study import Fixed, FunctionRef, Grid, design_row, run_study

HERE = os.path.dirname(os.path.abspath(__file__))
# results/ at the repository root (git-ignored); quadrotor_study.toml's out is the same folder
RESULTS = os.path.join(os.path.dirname(HERE), "results")


@functools.lru_cache(maxsize=64)
def _design(rd_scale):
    # the design depends on rd_scale only: computed once per worker process and rd_scale,
    # not once per (wind, seed) point (deterministic, so caching keeps points idempotent)
    from minimax_track.scenarios.quadrotor_spiral import design_quadrotor, paper_weights
    return design_quadrotor(paper_weights(rd_scale=rd_scale))


def point(rd_scale, wind_scale, seed=0, duration=60.0, nonlinear=False):
    """One point: design with Rd scaled, spiral with the wind scaled, the scenario's metrics."""
    from minimax_track.scenarios.quadrotor_spiral import run, scenario_metrics
    design = _design(float(rd_scale))
    result = run(design, duration=duration, wind=True, wind_scale=wind_scale,
                 nonlinear=nonlinear, seed=seed)
    return {**design_row(design), **scenario_metrics(result)}


def space(full=False):
    """The default study equals examples/quadrotor_study.toml (same points, same ids), so
    the script and the command line share one result directory."""
    if full:
        grid = Grid(rd_scale=np.geomspace(0.1, 10, 17),
                    wind_scale=[0.0, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0, 128.0], seed=range(20))
    else:
        grid = Grid(rd_scale=np.geomspace(0.1, 10, 9), wind_scale=[0.0, 4.0, 16.0, 32.0, 64.0],
                    seed=range(5))
    return Fixed(duration=60.0) * grid


def plot(df, path):
    """Top: gamma, and each steady-state RMS tracking error against the Rd scale (a line per
    wind scale). Bottom: gamma^2 x Rd scale (constant: the design depends on gamma^2 Rd
    only), and each RMS error against the wind scale. Lines are means over the seeds,
    bands +-1 standard error of that mean (the seeds are common random numbers: every
    (Rd, wind) pair sees the same sensor-noise realisations)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = df[df["status"] == "ok"]
    # the steady-state RMS tracking errors of the scenario (u, v in cm/s, psi in deg, Z in cm)
    errs = [c for c in ok.columns if c.startswith("rms_") and not c.startswith("rms_all")]
    ncol = 1 + len(errs)
    fig, axes = plt.subplots(2, ncol, figsize=(3.4 * ncol, 6.4), squeeze=False)
    g = ok.groupby("rd_scale")["gamma"].first()
    axes[0, 0].loglog(g.index, g.values, "o-k")
    axes[0, 0].set(xlabel="Rd scale", ylabel="gamma", title="attenuation level")
    axes[1, 0].semilogx(g.index, g.values ** 2 * g.index, "o-k")
    axes[1, 0].set(xlabel="Rd scale", title="gamma^2 x Rd scale",
                   ylim=(0, 1.2 * float(np.max(g.values ** 2 * g.index))))
    cmap = plt.get_cmap("viridis")

    def band(ax, sub, color, label):
        mean, se = sub.mean(), sub.std(ddof=1).fillna(0) / np.sqrt(sub.count())
        ax.plot(mean.index, mean.values, "o-", color=color, ms=3, label=label)
        ax.fill_between(mean.index, (mean - se).values, (mean + se).values, color=color,
                        alpha=0.2)

    winds = sorted(ok["wind_scale"].unique())
    rds = sorted(ok["rd_scale"].unique())
    for j, col in enumerate(errs, start=1):
        top, bottom = axes[0, j], axes[1, j]
        for i, wsc in enumerate(winds):
            band(top, ok[ok["wind_scale"] == wsc].groupby("rd_scale")[col],
                 cmap(i / max(1, len(winds) - 1)), f"wind x{wsc:g}")
        top.set_xscale("log")
        top.set(xlabel="Rd scale", title=col)
        for i, rd in enumerate(rds[:: max(1, len(rds) // 3)]):
            band(bottom, ok[ok["rd_scale"] == rd].groupby("wind_scale")[col],
                 plt.get_cmap("plasma")(i / 3), f"Rd x{rd:.3g}")
        bottom.set(xlabel="wind scale", title=col)
    axes[0, -1].legend(fontsize=7)
    axes[1, -1].legend(fontsize=7)
    failed = (df["status"] != "ok").sum()
    fig.suptitle(f"quadrotor spiral, {len(ok)} points ({ok['seed'].nunique()} seeds)"
                 + (f", {failed} failed" if failed else ""))
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--full", action="store_true", help="the large study (about 3000 points)")
    ap.add_argument("--out", default=os.path.join(RESULTS, "quadrotor_study.parquet"),
                    help="result directory (default results/quadrotor_study.parquet at the "
                         "repository root, shared with quadrotor_study.toml)")
    ap.add_argument("--plot", default=os.path.join(RESULTS, "quadrotor_study.png"))
    ap.add_argument("--workers", type=int, help="local workers (default all cores)")
    ap.add_argument("--scheduler", help="Dask scheduler address (default: local)")
    ap.add_argument("--nonlinear", action="store_true", help="simulate the nonlinear quadrotor")
    args = ap.parse_args(argv)

    sp = space(args.full)
    if args.nonlinear:
        sp = sp * Grid(nonlinear=[True])
    # by file name, so that worker processes and remote Dask workers get the code
    fn = FunctionRef(os.path.join(HERE, "quadrotor_study.py") + ":point")
    df = run_study(fn, sp, out=args.out, workers=args.workers, client=args.scheduler,
                   desc="quadrotor study")
    counts = df["status"].value_counts().to_dict()
    print(f"{len(df)} points {counts}; results in {args.out}")
    bad = df[df["status"] != "ok"]
    if len(bad):
        print(bad[["rd_scale", "wind_scale", "seed", "error_type", "error_message"]].head())
    plot(df, args.plot)
    print(f"plot: {args.plot}")
    return df


if __name__ == "__main__":
    main()
