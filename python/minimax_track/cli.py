"""The ``minimax-track`` command.

    minimax-track quadrotor --out results/     # Section V: tables, figures, results JSON/CSV
    minimax-track study CONFIG.toml ...        # parameter studies (minimax_track.study.cli)
    minimax-track --version

``python -m minimax_track ...`` is the same command.
"""

import argparse
import csv
import json
import os
import sys
import time

from . import __version__  # the package that runs (not an installed distribution's metadata)


def _progress(quiet):
    if quiet:
        return lambda line: None
    t0 = time.perf_counter()
    return lambda line: print(f"[{time.perf_counter() - t0:6.2f} s] {line}", file=sys.stderr,
                              flush=True)


def _json_default(obj):
    import numpy as np
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, complex):
        return [obj.real, obj.imag]
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


def _clean(obj):
    """NaN/Inf are not JSON: write them as null."""
    import math
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {k: _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    return obj


def _write_csv(rows, path):
    keys = list(dict.fromkeys(k for row in rows for k in row))
    with open(path, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=keys)
        writer.writeheader()
        writer.writerows(rows)


def cmd_quadrotor(args):
    """Run the Section V comparison, print the table, write figures and results."""
    say = _progress(args.quiet)
    t0 = time.perf_counter()
    say("importing the package")
    from .scenarios.quadrotor_spiral import comparison_table, run_all

    os.makedirs(args.out, exist_ok=True)
    comp = run_all(duration=args.duration, seed=args.seed, wind_scale=args.wind_scale,
                   nonlinear=args.nonlinear, variants=not args.no_variants, progress=say)
    table = comparison_table(comp)
    print(table, flush=True)
    guar = None
    if not args.no_guarantees:
        say("what minimax buys: the LQ tracker and the LQG servo (python-control)")
        tg = time.perf_counter()
        from .scenarios.quadrotor_spiral.guarantees import compare_guarantees, guarantees_table
        guar = compare_guarantees(comp.designs["A"], duration=args.duration, seed=args.seed,
                          wind_scale=args.wind_scale)
        guar_table = guarantees_table(guar)
        print("\n" + guar_table, flush=True)
        comp.settings["timing"]["guarantees"] = time.perf_counter() - tg
    prev = None
    if not args.no_preview:
        say("what preview buys: the figure-eight with climb-rate steps")
        tv = time.perf_counter()
        from .scenarios.quadrotor_preview import CASES, compare_preview, preview_table
        cases = tuple(c for c, (nonlinear, _, _) in CASES.items() if args.nonlinear or not nonlinear)
        prev = compare_preview(duration=args.duration, seed=args.seed,
                               wind_scale=args.wind_scale, cases=cases, progress=say)
        prev_table = preview_table(prev)
        print("\n" + prev_table, flush=True)
        comp.settings["timing"]["preview"] = time.perf_counter() - tv
    written = []
    txt = os.path.join(args.out, "quadrotor_table.txt")
    with open(txt, "w") as fh:
        fh.write(table + "\n")
    written.append(txt)
    if guar is not None:
        gtxt = os.path.join(args.out, "quadrotor_guarantees.txt")
        with open(gtxt, "w") as fh:
            fh.write(guar_table + "\n")
        written.append(gtxt)
    if prev is not None:
        ptxt = os.path.join(args.out, "quadrotor_preview.txt")
        with open(ptxt, "w") as fh:
            fh.write(prev_table + "\n")
        pcsv = os.path.join(args.out, "quadrotor_preview.csv")
        _write_csv(prev.rows, pcsv)
        written += [ptxt, pcsv]
    rows = comp.rows()
    csv_path = os.path.join(args.out, "quadrotor_runs.csv")
    _write_csv(rows, csv_path)
    written.append(csv_path)
    if not args.no_plots:
        say("plotting")
        from .scenarios.plots import save_figures
        tp = time.perf_counter()
        written += save_figures(comp, args.out, guarantees=guar, preview=prev)
        comp.settings["timing"]["plots"] = time.perf_counter() - tp
    comp.settings["timing"]["total"] = time.perf_counter() - t0
    json_path = os.path.join(args.out, "quadrotor_results.json")
    results = comp.to_dict()
    if prev is not None:
        results["preview"] = prev.to_dict()
    with open(json_path, "w") as fh:
        json.dump(_clean(results), fh, indent=2, default=_json_default)
    written.append(json_path)
    for path in written:
        say(f"wrote {path}")
    say(f"done in {time.perf_counter() - t0:.2f} s")
    return 0


def cmd_study(argv):
    """Forward to ``minimax_track.study.cli.main(argv)`` (imported only now)."""
    try:
        from .study import cli as study_cli
    except ImportError as exc:
        from ._extras import friendly_missing
        print("minimax-track study: " + (friendly_missing(exc) or
              f"the parameter-study module is not available (minimax_track.study.cli: {exc}). "
              "Install the extras with pip install 'minimax_track[study]'."), file=sys.stderr)
        return 2
    rc = study_cli.main(list(argv))
    return 0 if rc is None else int(rc)


def build_parser():
    """The argparse parser of ``minimax-track``."""
    parser = argparse.ArgumentParser(
        prog="minimax-track",
        description="Discrete-time minimax tracking control with state and disturbance "
                    "estimation: the paper's examples and parameter studies.")
    parser.add_argument("--version", action="version", version=f"minimax-track {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    q = sub.add_parser(
        "quadrotor", help="the paper's Section V: the quadrotor's ascending spiral",
        description="Design the minimax tracker for the quadrotor (the paper's weights), fly the "
                    "ascending spiral on the linear and the nonlinear model without and with "
                    "stochastic wind, compare the estimator variants, print the table beside the "
                    "paper's numbers, compare with the LQ tracker and an LQG servo (what minimax "
                    "buys), fly a figure-eight with preview (what preview buys) and write "
                    "figures (PNG), the tables, CSVs and a JSON to --out.")
    q.add_argument("--out", default="results", metavar="DIR",
                   help="output directory (default: results)")
    q.add_argument("--duration", type=float, default=60.0, metavar="S",
                   help="seconds per run (default: 60, as in the paper)")
    q.add_argument("--seed", type=int, default=0, help="noise seed (default: 0)")
    q.add_argument("--wind-scale", type=float, default=1.0, metavar="X",
                   help="scale of the stochastic wind's extreme value 0.02 m/s^2 (default: 1)")
    q.add_argument("--nonlinear", action=argparse.BooleanOptionalAction, default=True,
                   help="also fly the nonlinear quadrotor (default: yes)")
    q.add_argument("--no-variants", action="store_true",
                   help="only the four main runs (no estimator / Qx / sensor-noise variants)")
    q.add_argument("--no-plots", action="store_true", help="do not write the figures")
    q.add_argument("--no-guarantees", action="store_true",
                   help="skip the comparison with the LQ tracker and the LQG servo (issue 11; "
                        "it imports python-control, about 1 s)")
    q.add_argument("--no-preview", action="store_true",
                   help="skip the figure-eight flown with preview (issue 12; about 1 s)")
    q.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    q.set_defaults(func=cmd_quadrotor)

    # Listed for --help; the arguments are parsed by minimax_track.study.cli.
    sub.add_parser("study", add_help=False,
                   help="parameter studies (arguments: see 'minimax-track study --help')")
    return parser


def main(argv=None):
    """Entry point of ``minimax-track``; returns the exit status."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] == "study":
        return cmd_study(argv[1:])
    args = build_parser().parse_args(argv)
    if args.duration <= 0 or not args.duration < float("inf"):
        print(f"minimax-track quadrotor: --duration must be positive, got {args.duration}",
              file=sys.stderr)
        return 2
    if args.wind_scale < 0:
        print(f"minimax-track quadrotor: --wind-scale must be >= 0, got {args.wind_scale}",
              file=sys.stderr)
        return 2
    if args.seed < 0:
        print(f"minimax-track quadrotor: --seed must be >= 0, got {args.seed}", file=sys.stderr)
        return 2
    try:
        return args.func(args)
    except ImportError as exc:  # a missing optional extra: one line, not a traceback
        from ._extras import friendly_missing
        line = friendly_missing(exc)
        if line is None:
            raise
        print(f"minimax-track: {line}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
