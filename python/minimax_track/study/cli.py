"""``minimax-track study STUDY.toml [options]``: run (or resume) a study from a TOML file.

Exit status: 0 when every point has a row (points whose design failed are rows too),
1 when some points were lost (could not be run; a rerun retries them), 2 on a bad
configuration, 130 when interrupted (what finished is stored; rerun to resume).
"""

import argparse
import sys

from ..errors import InputError
from .toml_format import TEXT as TOML_FORMAT


def _parser():
    p = argparse.ArgumentParser(prog="minimax-track study",
                                description="Run or resume a parameter study described in TOML.",
                                epilog=TOML_FORMAT,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("config", help="study file (TOML; its format is below)")
    p.add_argument("--out", help="result directory (overrides [study] out)")
    p.add_argument("--workers", type=int, help="local workers (default: all cores)")
    p.add_argument("--executor", choices=("threads", "processes", "serial"))
    p.add_argument("--scheduler", help="Dask scheduler address, e.g. tcp://host:8786")
    p.add_argument("--no-resume", action="store_true", help="rerun points already stored")
    p.add_argument("--retry-errors", action="store_true",
                   help="also rerun points stored with an error")
    p.add_argument("--flush-interval", type=float,
                   help="most seconds a result waits in memory before it is written "
                        "(default 2)")
    bar = p.add_mutually_exclusive_group()
    bar.add_argument("--progress", dest="progress", action="store_true", default=None,
                     help="progress bar even when not on a terminal")
    bar.add_argument("--no-progress", dest="progress", action="store_false")
    p.add_argument("--list", action="store_true",
                   help="print the points still to run and exit")
    p.add_argument("--csv", help="also write the result table to this CSV file")
    return p


def _stored_before(study):
    """``(points, points with a stored row that this run keeps)``: what a resume reuses."""
    from .space import unique_points
    total = len(unique_points(study.points()))
    if "out" not in study.options or study.options.get("resume") is False:
        return total, 0
    return total, total - len(study.pending())


def main(argv=None):
    """Entry point of ``minimax-track study``; ``argv`` are the arguments after ``study``."""
    args = _parser().parse_args(sys.argv[1:] if argv is None else argv)
    from . import config
    from .space import unique_points

    try:
        cfg = config.load(args.config)
        study = cfg.study(out=args.out, workers=args.workers, executor=args.executor,
                          client=args.scheduler, flush_interval=args.flush_interval,
                          progress=args.progress,
                          resume=False if args.no_resume else None,
                          retry_errors=True if args.retry_errors else None)
        if args.list:
            pending = study.pending() if not args.no_resume else unique_points(study.points())
            print(f"{len(pending)} of {len(study.space)} points to run")
            for pid, point in pending:
                print(pid, point)
            return 0
        if "out" not in study.options:
            print("note: no [study] out / --out: results are not saved", file=sys.stderr)
        total, stored = _stored_before(study)
        if stored:
            print(f"resuming {study.options['out']}: {stored} of {total} points stored "
                  f"already, running {total - stored}", file=sys.stderr, flush=True)
        df = study.run()
    except InputError as exc:
        print(f"minimax-track study: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted; finished points are stored, rerun to resume", file=sys.stderr)
        return 130
    counts = df["status"].value_counts().to_dict() if len(df) else {}
    if args.csv:
        df.to_csv(args.csv, index=False)
    where = study.options.get("out")
    print(f"{len(df)} points: {counts.get('ok', 0)} ok, {counts.get('error', 0)} error, "
          f"{counts.get('lost', 0)} lost ({stored} stored already, {total - stored} run now)"
          + (f"; results in {where}" if where else ""))
    return 1 if counts.get("lost", 0) else 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
