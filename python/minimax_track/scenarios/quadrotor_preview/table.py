"""The text table of a :class:`~.compare.PreviewComparison`: one block per case, a row per
design and preview length."""

import numpy as np

from ..quadrotor_spiral.metrics import TRACKED

_NOTES = """\
  Np: steps of preview (Ts = 12.5 ms; 160 steps = 2 s); Np = 0 is the paper's law (17), which
  extrapolates the reference as a ramp; "reach" is the design's preview_reach (||T^j|| below
  1e-6 of its largest power: longer preview cannot change the law). Errors over the whole
  flight, rms / max of |e|. Cost: the cost the law minimises, on the flown trajectory: the sum
  of de' Q2 de + du' Ru du over the increments de, du of the error and the input (ERRATA E4:
  the tracker works on increments; SI units, the paper's weights; no disturbance term).
  Path: largest horizontal distance (m) from the planned figure-eight. Every row of a case
  sees the same noise realisation."""


def _pair(row, name):
    rms, mx = row[f"rms_{name}"], row[f"max_{name}"]
    if not (np.isfinite(rms) and np.isfinite(mx)):
        return "failed"
    return f"{rms:.3g} / {mx:.3g}"


def preview_table(comp):
    """The table of :func:`~.compare.compare_preview`'s flights, with notes."""
    s = comp.settings
    lines = [f"Preview on the figure-eight with climb-rate steps ({s['duration']:g} s, "
             f"seed {s['seed']}): tracking errors, rms / max"]
    heads = [f"{name} ({unit})" for name, unit, _ in TRACKED] + ["cost", "path (m)"]
    width = 15
    head = f"  {'design':<10}{'gamma':>8}{'Np':>13}" + "".join(f"{h:>{width}}" for h in heads)
    for case in dict.fromkeys(r["case"] for r in comp.rows):
        lines += ["", f"{case}:", head, "  " + "-" * (len(head) - 2)]
        for row in (r for r in comp.rows if r["case"] == case):
            label = f"{row['Np']}" + (" (reach)" if row["Np"] == comp.reach[row["design"]]
                                      and "reach" in s["lengths"] else "")
            cells = [_pair(row, name) for name, _, _ in TRACKED]
            cells += [f"{row['cost']:.4g}", f"{row['path_dev_max_m']:.3g}"]
            lines.append(f"  {row['design']:<10}{row['gamma']:>8.4f}{label:>13}"
                         + "".join(f"{c:>{width}}" for c in cells)
                         + (f"  {row['error']}" if row["error"] else ""))
    lines += ["", _NOTES]
    return "\n".join(lines)
