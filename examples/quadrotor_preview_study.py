"""Preview length as a study axis: the quadrotor's figure-eight with climb-rate steps flown
with Np = 0 .. 1280 steps of preview, by designs at 1, 1.5, 2 and 4 times the smallest
gamma, over four noise seeds (160 points, about 10 s on 2 cores).

    python examples/quadrotor_preview_study.py          # runs examples/quadrotor_preview_study.toml
    minimax-track study examples/quadrotor_preview_study.toml   # the same points, no figure

Results go to ``results/quadrotor_preview_study.parquet/`` (shared with the TOML, resumable),
the figure to ``results/quadrotor_preview_study.png``.

What it shows: the cost the law minimises (ERRATA E4: increments of the error and the input)
falls as the preview grows, 30x at the smallest gamma (whose large KS2 kicks at every corner
of the climb schedule) and 5-7x at the others, and is flat within the noise from about 80
steps (1 s) on; past the design's preview_reach (1237-1408 steps) nothing changes. The error
levels need not fall: at the smallest gamma the altitude error doubles with preview (the law
trades it for a smooth input); at 2 and 4 times the smallest gamma the yaw and altitude
errors stay below the paper's law's for every Np, best near 20-80 steps (0.25-1 s).
"""

import argparse
import os

import numpy as np

from minimax_track.study import config

HERE = os.path.dirname(os.path.abspath(__file__))
TOML = os.path.join(HERE, "quadrotor_preview_study.toml")

#: Panels: column, label, log scale.
PANELS = (("cost", "cost the law minimises (E4)", True), ("rms_psi", "psi error rms (deg)", False),
          ("rms_Z", "Z error rms (cm)", False), ("path_dev_max_m", "largest path deviation (m)",
                                                 False))


def plot(df, path):
    """Each panel against Np (symlog axis: Np = 0 included), a line per gamma margin, the
    mean over the seeds."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = df[df["status"] == "ok"]
    fig, axes = plt.subplots(1, len(PANELS), figsize=(4.0 * len(PANELS), 3.8), squeeze=False)
    cmap = plt.get_cmap("viridis")
    margins = sorted(ok["gamma_margin"].unique())
    for ax, (col, label, log) in zip(axes[0], PANELS):
        for i, gm in enumerate(margins):
            mean = ok[ok["gamma_margin"] == gm].groupby("preview")[col].mean()
            ax.plot(mean.index, mean.values, "o-", ms=3, color=cmap(i / max(1, len(margins) - 1)),
                    label=f"gamma x {gm:g}")
        reach = ok.groupby("gamma_margin")["preview_reach"].first()
        ax.axvspan(reach.min(), reach.max(), color="0.85", zorder=0, label="preview_reach")
        ax.set_xscale("symlog", linthresh=5)
        if log:
            ax.set_yscale("log")
        ax.set(xlabel="Np (steps of 12.5 ms)", title=label)
        ax.grid(alpha=0.3, which="both")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(f"Preview on the figure-eight: {len(ok)} points, "
                 f"{ok['seed'].nunique()} seeds, case {ok['case'].iloc[0]!r}")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plot", default=os.path.join(HERE, "..", "results",
                                                   "quadrotor_preview_study.png"))
    ap.add_argument("--workers", type=int, help="local workers (default all cores)")
    args = ap.parse_args(argv)
    study = config.load(TOML).study(workers=args.workers)
    df = study.run()
    print(f"{len(df)} points {df['status'].value_counts().to_dict()}")
    ok = df[df["status"] == "ok"]
    table = ok.groupby(["gamma_margin", "preview"])[["cost", "rms_Z", "rms_psi"]].mean()
    print(table.unstack(0).round(3).to_string())
    os.makedirs(os.path.dirname(os.path.abspath(args.plot)), exist_ok=True)
    plot(df, args.plot)
    print(f"plot: {os.path.abspath(args.plot)}")
    return df


if __name__ == "__main__":
    main()
