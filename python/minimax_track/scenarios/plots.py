"""Figures of the quadrotor scenario (PNG, matplotlib's Agg canvas; pyplot is not used, so
importing this module changes no global backend).

* :func:`plot_references` — the paper's Fig. 1: the four references and their tracking.
* :func:`plot_errors` — Fig. 2: the tracking errors.
* :func:`plot_trajectory` — Fig. 3: the spatial trajectory against the reference spiral
  (3-D, and the top view where the deviations are visible).
* :func:`plot_estimators` — beyond the paper: the velocity errors of the estimator variants.
* :func:`plot_guarantees` — what minimax buys (issue 11): sigma_max of the disturbance
  responses of the minimax design, the LQ tracker and the LQG servo, with gamma.
* :func:`plot_preview` — what preview buys (issue 12): the figure-eight's tracking errors
  and input increments for several preview lengths.

Every function takes a :class:`~minimax_track.scenarios.quadrotor_spiral.Comparison` (or,
:func:`plot_guarantees`, a :class:`~.quadrotor_spiral.guarantees.Guarantees`) and a path,
and returns the path. Styles: colour = stochastic wind (red without w, magenta with w,
as in the paper), line style = plant (solid linear model, dashed nonlinear), reference blue.
"""

import numpy as np

from .._extras import require
from .quadrotor_spiral import reference_trajectory, spatial_trajectory

_STYLE = {
    "linear": dict(color="tab:red", ls="-", label="linear model, without w"),
    "linear+w": dict(color="m", ls="-", label="linear model, with w"),
    "nonlinear": dict(color="darkred", ls="--", label="nonlinear model, without w"),
    "nonlinear+w": dict(color="orchid", ls="--", label="nonlinear model, with w"),
}
_REF = dict(color="tab:blue", lw=2.4, alpha=0.55, label="reference")
_MAIN = tuple(_STYLE)


def _figure(w, h):
    FigureCanvasAgg = require("matplotlib.backends.backend_agg", "plot",
                              "plotting the quadrotor figures").FigureCanvasAgg
    Figure = require("matplotlib.figure", "plot", "plotting the quadrotor figures").Figure
    fig = Figure(figsize=(w, h), dpi=110, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _runs(comp, names=_MAIN):
    return [(n, comp.results[n]) for n in names if comp.results.get(n) is not None]


def _settled_ylim(ax, series, skip=12):
    """Scale the y axis to the settled part of the series (after the first 1/skip of the
    run) so the start-up step does not squash the rest; returns the most extreme value left
    off scale, or None."""
    settled = np.concatenate([s[len(s) // skip:] for s in series])
    full = np.concatenate(series)
    settled, full = settled[np.isfinite(settled)], full[np.isfinite(full)]
    if not settled.size:
        return None
    lo, hi = np.min(settled), np.max(settled)
    pad = 0.15 * max(hi - lo, 1e-9)
    ylo, yhi = min(lo - pad, -pad), max(hi + pad, pad)
    ax.set_ylim(ylo, yhi)
    out = full[(full < ylo) | (full > yhi)]
    return float(out[np.argmax(np.abs(out))]) if out.size else None


def _legend(fig, axes, ncol=4):
    """One legend for the figure, below the axes (labels de-duplicated)."""
    seen = {}
    for ax in np.ravel(axes):
        for h, lab in zip(*ax.get_legend_handles_labels()):
            seen.setdefault(lab, h)
    fig.legend(list(seen.values()), list(seen), loc="outside lower center", ncol=ncol,
               fontsize=8, frameon=False)


def _save(fig, path):
    fig.savefig(path)
    return path


def _subtitle(comp):
    s = comp.settings
    g = comp.design_info["A"]["gamma"]
    return (f"gamma = {g:.4f} (ours), filter designed on A with Qx on the body rates; "
            f"sensor noise on; seed {s['seed']}")


def plot_references(comp, path):
    """Fig. 1: u, v, psi and altitude against their references (time in s)."""
    fig = _figure(10, 7.5)
    axes = fig.subplots(2, 2, sharex=True).ravel()
    runs = _runs(comp)
    t, r = runs[0][1].t, runs[0][1].r
    spec = [(0, "forward velocity u", "m/s", 1.0), (1, "lateral velocity v", "m/s", 1.0),
            (2, "azimuth (yaw) psi", "deg", 180 / np.pi), (3, "altitude h = -Z", "m", -1.0)]
    for ax, (j, title, unit, scale) in zip(axes, spec):
        ax.plot(t, scale * r[:, j], **_REF)
        for name, res in runs:
            ax.plot(res.t, scale * res.yr[:, j], lw=1.0, **_STYLE[name])
        ax.set_title(title)
        ax.set_ylabel(unit)
        ax.grid(alpha=0.3)
    # v: scale to the settled part (its start-up swing would squash it); u keeps its step.
    lo_v = min(np.min(res.yr[len(t) // 10:, 1]) for _, res in runs)
    hi_v = max(np.max(res.yr[len(t) // 10:, 1]) for _, res in runs)
    pad = max(0.02, 0.3 * (hi_v - lo_v))
    axes[1].set_ylim(lo_v - pad, hi_v + pad)
    for ax in axes[2:]:
        ax.set_xlabel("time (s)")
    _legend(fig, axes)
    fig.suptitle("Ascending spiral: references and their tracking (the paper's Fig. 1)\n"
                 + _subtitle(comp), fontsize=10)
    return _save(fig, path)


def plot_errors(comp, path):
    """Fig. 2: the tracking errors (true outputs minus references)."""
    fig = _figure(10, 7.5)
    axes = fig.subplots(2, 2, sharex=True).ravel()
    runs = _runs(comp)
    spec = [(0, "u error", "cm/s", 100.0), (1, "v error", "cm/s", 100.0),
            (2, "azimuth error", "deg", 180 / np.pi), (3, "altitude error h - h_ref", "cm", -100.0)]
    for ax, (j, title, unit, scale) in zip(axes, spec):
        series = []
        for name, res in runs:
            ej = scale * res.e[:, j]
            ax.plot(res.t, ej, lw=0.9, **_STYLE[name])
            series.append(ej)
        ax.axhline(0.0, color="k", lw=0.6)
        out = _settled_ylim(ax, series)
        if out is not None:
            title += f" (start-up off scale, to {out:+.3g} {unit})"
        if j == 3:
            ax.axhspan(-1, 1, color="0.85", zorder=0, label="paper: within +-1 cm")
        if j == 2:
            ax.axhline(-0.11, color="0.4", lw=1, ls=":", label="paper: about -0.11 deg")
        ax.set_title(title, fontsize=10)
        ax.set_ylabel(unit)
        ax.grid(alpha=0.3)
    for ax in axes[2:]:
        ax.set_xlabel("time (s)")
    _legend(fig, axes)
    fig.suptitle("Reference tracking errors (the paper's Fig. 2); without and with w nearly coincide "
                 "(the sensor noise dominates, see the table)\n" + _subtitle(comp), fontsize=10)
    return _save(fig, path)


def plot_trajectory(comp, path):
    """Fig. 3: the flown path against the reference spiral, in 3-D and from above."""
    fig = _figure(12, 5.8)
    ax3 = fig.add_subplot(1, 2, 1, projection="3d")
    ax2 = fig.add_subplot(1, 2, 2)
    runs = _runs(comp)
    res0 = runs[0][1]
    dt = float(res0.t[1] - res0.t[0])
    ref = reference_trajectory(res0.r, dt)
    # 3-D axes: east (Y) to the right, north (X) into the page, altitude up.
    ax3.plot(ref[:, 1], ref[:, 0], ref[:, 2], **_REF)
    ax2.plot(ref[:, 1], ref[:, 0], **_REF)
    for name, res in runs:
        p = spatial_trajectory(res.x, dt)
        st = dict(_STYLE[name])
        ax3.plot(p[:, 1], p[:, 0], p[:, 2], lw=1.0, **st)
        ax2.plot(p[:, 1], p[:, 0], lw=1.0, **st)
    ax3.scatter([0], [0], [0], color="k", s=15)
    ax3.set_xlabel("east Y (m)")
    ax3.set_ylabel("north X (m)")
    ax3.set_zlabel("altitude h (m)")
    ax3.set_title("3-D trajectory", fontsize=10)
    ax3.view_init(elev=22, azim=-60)
    ax2.plot([0], [0], "ko", ms=4, label="start")
    ax2.set_aspect("equal", adjustable="datalim")
    ax2.set_xlabel("east Y (m)")
    ax2.set_ylabel("north X (m)")
    ax2.set_title("top view (horizontal position = integral of R_EB [u v w]')", fontsize=10)
    ax2.grid(alpha=0.3)
    _legend(fig, [ax2], ncol=6)
    fig.suptitle("Spatial trajectories of the quadrotor (the paper's Fig. 3)\n" + _subtitle(comp),
                 fontsize=10)
    return _save(fig, path)


_EST = (("", "filter on A, Qx on rates (ours)", "tab:green", "-"),
        ("phi: ", "filter on phi (paper literal, E8)", "tab:orange", "-"),
        ("Qx=0: ", "filter on A, Qx = 0 (paper's weights)", "0.35", ":"))


def plot_estimators(comp, path):
    """Beyond the paper: u and v tracking errors of the estimator variants, with w."""
    fig = _figure(11, 6.5)
    axes = fig.subplots(2, 2, sharex=True)
    for col, plant in enumerate(("linear+w", "nonlinear+w")):
        for row, (j, name) in enumerate(((0, "u"), (1, "v"))):
            ax = axes[row, col]
            series = []
            for prefix, label, color, ls in _EST:
                res = comp.results.get(prefix + plant)
                if res is None:
                    continue
                ax.plot(res.t, 100 * res.e[:, j], color=color, ls=ls, lw=0.9, label=label)
                series.append(100 * res.e[:, j])
            ax.axhline(0.0, color="k", lw=0.6)
            title = f"{name} error, {plant.replace('+w', '')} model, with w"
            out = _settled_ylim(ax, series) if series else None
            if out is not None:
                title += f" (start-up off scale, to {out:+.3g} cm/s)"
            ax.set_title(title, fontsize=10)
            ax.set_ylabel("cm/s")
            ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("time (s)")
    _legend(fig, axes, ncol=3)
    fig.suptitle("Estimator variants (ERRATA E8) and the filter's process noise Qx on the body rates",
                 fontsize=10)
    return _save(fig, path)


_GUAR = {"minimax": dict(color="tab:red", ls="-"), "lq": dict(color="tab:blue", ls="--"),
         "lqg": dict(color="tab:green", ls="-.")}


def plot_guarantees(g, path, points=400):
    """sigma_max against frequency (Hz, log axes) of each design's real loop from d to e
    (left) and of its state-feedback channel, the game's (right, with gamma)."""
    from ..norms import sigma_max_response
    from .quadrotor_spiral.guarantees import input_group

    rows = list(g.rows.values())
    plant = rows[0].controller.plant
    dt = float(plant.dt)
    f = np.logspace(-3, np.log10(0.5 / dt), int(points))
    w = 2 * np.pi * f
    fig = _figure(12, 5.2)
    ax_loop, ax_game = fig.subplots(1, 2)
    for row in rows:
        st = _GUAR[row.name]
        s = sigma_max_response(input_group(row.loop, plant, "d"), w, dt=dt)
        lab = f"{row.label}: " + (row.hinf_d_e_note or f"{row.hinf_d_e:.4f}")
        ax_loop.loglog(f, s, lw=1.2, label=lab, **st)
        s = sigma_max_response(row.channel, w, dt=dt)
        ax_game.loglog(f, s, lw=1.2, label=f"{row.label}: l2 gain {row.l2_gain:.4f}", **st)
    gamma = g.rows["minimax"].gamma
    ax_game.axhline(gamma, color="k", lw=0.8, ls=":", label=f"gamma = {gamma:.4f} (minimax)")
    for ax in (ax_loop, ax_game):
        ax.set_xlabel("frequency (Hz)")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7, loc="lower left")
    ax_loop.set_title("real loop (plant, filter, law):\nd (m/s^2) -> e = Cr x - r (SI units)",
                      fontsize=9)
    ax_loop.set_ylabel("sigma_max")
    ax_game.set_title("game channel, state feedback on phi = A - B K1:\n"
                      "Rd^(1/2) dd -> [Q2^(1/2) Cr dx; Ru^(1/2) du]", fontsize=9)
    fig.suptitle("What minimax buys: the minimax design, the LQ tracker (gamma -> inf) and an LQG "
                 "servo (python-control), same plant, filter and weights", fontsize=10)
    return _save(fig, path)


def plot_preview(pc, path, design="minimax", cases=("linear, no noise", "nonlinear+w"),
                 lengths=(0, 40, 160, "reach")):
    """The figure-eight flown by ``design`` of a
    :class:`~.quadrotor_preview.PreviewComparison` with the given preview lengths: a column
    per case, rows the four tracking errors and the input increment ``|u_{k+1} - u_k|``."""
    from .quadrotor_spiral.metrics import TRACKED

    reach = pc.reach[design]
    lengths = [reach if n == "reach" else int(n) for n in lengths]
    cases = [c for c in cases if (design, c, lengths[0]) in pc.results]
    fig = _figure(5.6 * len(cases), 11)
    axes = fig.subplots(len(TRACKED) + 1, len(cases), sharex=True, squeeze=False)
    colours = dict(zip(lengths, ("tab:red", "tab:orange", "tab:green", "tab:blue")))
    for c, case in enumerate(cases):
        for Np in lengths:
            res = pc.results.get((design, case, Np))
            if res is None:
                continue
            lab = f"Np = {Np}" + (" (reach)" if Np == reach else " (the paper's law)" if Np == 0
                                  else f" ({Np * pc.settings['Ts']:g} s)")
            style = dict(color=colours[Np], lw=0.9, label=lab)
            for j, (name, unit, scale) in enumerate(TRACKED):
                axes[j, c].plot(res.t, scale * res.e[:, j], **style)
                axes[j, c].set_ylabel(f"{name} error ({unit})")
            du = np.linalg.norm(np.diff(res.u, axis=0), axis=1)
            axes[-1, c].semilogy(res.t[1:-1], np.maximum(du, 1e-12), **style)
        axes[0, c].set_title(case, fontsize=10)
        axes[-1, c].set_ylabel("|u_k+1 - u_k|")
        axes[-1, c].set_xlabel("time (s)")
        for ax in axes[:, c]:
            ax.grid(alpha=0.3)
    _legend(fig, axes)
    gamma = pc.designs[design].gamma
    fig.suptitle("Preview on the figure-eight with climb-rate steps: the paper's law (Np = 0) "
                 f"against the reference known Np steps ahead\ndesign {design!r}, "
                 f"gamma = {gamma:.4f}; the climb rate steps at "
                 + ", ".join(f"{c[0]:g}" for c in pc.settings["climb_rates"]) + " s",
                 fontsize=10)
    return _save(fig, path)


def save_figures(comp, out_dir, prefix="quadrotor_", guarantees=None, preview=None):
    """All figures into ``out_dir`` (:func:`plot_guarantees` too when ``guarantees``, a
    :class:`~.quadrotor_spiral.guarantees.Guarantees`, is given, :func:`plot_preview` when
    ``preview``, a :class:`~.quadrotor_preview.PreviewComparison`, is); returns the paths
    written."""
    import os
    os.makedirs(out_dir, exist_ok=True)
    paths = [plot_references(comp, os.path.join(out_dir, prefix + "references.png")),
             plot_errors(comp, os.path.join(out_dir, prefix + "errors.png")),
             plot_trajectory(comp, os.path.join(out_dir, prefix + "trajectory.png"))]
    if any(k.startswith("phi: ") or k.startswith("Qx=0: ") for k in comp.results):
        paths.append(plot_estimators(comp, os.path.join(out_dir, prefix + "estimators.png")))
    if guarantees is not None:
        paths.append(plot_guarantees(guarantees, os.path.join(out_dir, prefix + "guarantees.png")))
    if preview is not None:
        paths.append(plot_preview(preview, os.path.join(out_dir, prefix + "preview.png")))
    return paths
