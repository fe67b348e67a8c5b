"""Figures of experiment rows: the eigenvalue fit's convergence, the radius, the census, Table 1
as a grid and the readings audit's effects, in the pattern of
:mod:`swarmstab.stability.plotting`: each ``*_plot(rows, ax=None)`` (``fig=None`` for several
panels) returns the :class:`matplotlib.figure.Figure` and saves nothing."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from swarmstab.stability.plotting import colours, figure_axes, new_figure

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure


def convergence_plot(rows: list[dict], fig: Figure | None = None) -> Figure:
    """Eigenvalue error against epsilon and against dt (log-log), one labelled tick per
    sampled value."""
    fig = new_figure((10, 4), fig)
    axes = fig.subplots(1, 2)
    e = sorted((r["epsilon"], r["rel_error"]) for r in rows if r["dt"] == 0.05)
    d = sorted((r["dt"], r["rel_error"]) for r in rows if r["epsilon"] == 1e-5)
    for ax, pts, label in ((axes[0], e, "perturbation epsilon"), (axes[1], d, "dt (s)")):
        if pts:
            xs, ys = zip(*pts, strict=True)
            ax.loglog(xs, ys, "o-")
            ax.set_xticks(xs, labels=[f"{x:g}" for x in xs])
            ax.minorticks_off()
        ax.set(xlabel=label, ylabel="max relative eigenvalue error")
    fig.tight_layout()
    return fig


def radius_plot(rows: list[dict], ax: Axes | None = None) -> Figure:
    """Measured circle radius against the derived prediction and the paper's value."""
    own = ax is None
    fig, ax = figure_axes(ax, (6, 4.5))
    for dims, marker in ((2, "o"), (3, "s")):
        sel = [r for r in rows if r["dims"] == dims]
        ax.plot([r["n"] for r in sel], [r["measured_radius"] / r["predicted_radius"]
                                        for r in sel], marker, label=f"measured / derived {dims}D")
        ax.plot([r["n"] for r in sel], [r["paper_value"] / r["predicted_radius"] for r in sel],
                marker, mfc="none", label=f"paper (4.3) / derived {dims}D")
    ax.set(xscale="log", yscale="log", xlabel="n", ylabel="ratio to 2V^2/(k pi)")
    ax.legend(fontsize=8)
    if own:
        fig.tight_layout()
    return fig


def census_plot(rows: list[dict], ax: Axes | None = None) -> Figure:
    """Outcome fractions per n with 95 % Wilson intervals; an outcome never seen is drawn as
    an empty bar up to its interval's upper end, labelled 0."""
    own = ax is None
    fig, ax = figure_axes(ax, (7.5, 4.5))
    outcomes = sorted({r["outcome"] for r in rows})
    ns = sorted({r["n"] for r in rows})
    width = 0.8 / max(1, len(outcomes))
    palette = colours()
    for j, outcome in enumerate(outcomes):
        sel = {r["n"]: r for r in rows if r["outcome"] == outcome}
        x = np.arange(len(ns)) + j * width
        f = np.array([sel[m]["fraction"] if m in sel else 0.0 for m in ns])
        lo = np.array([sel[m]["ci_low"] if m in sel else 0.0 for m in ns])
        hi = np.array([sel[m]["ci_high"] if m in sel else 0.0 for m in ns])
        c = palette[j % len(palette)]
        seen = f > 0
        ax.bar(x[seen], f[seen], width, yerr=[f[seen] - lo[seen], hi[seen] - f[seen]],
               capsize=3, color=c)
        ax.bar(x[~seen], hi[~seen], width, fill=False, edgecolor=c, hatch="//", lw=0.8)
        for xi, h in zip(x[~seen], hi[~seen], strict=True):
            ax.text(xi, h + 0.01, "0", ha="center", va="bottom", fontsize=7, color=c)
    ax.set_xticks(np.arange(len(ns)) + 0.4 - width / 2, [str(m) for m in ns])
    ax.set(xlabel="number of UAVs n", ylabel="fraction of runs", ylim=(0, 1.08),
           title="hatched: never seen (bar up to the 95 % upper bound)")
    from matplotlib.patches import Patch

    ax.legend(handles=[Patch(color=palette[j % len(palette)], label=o)
                       for j, o in enumerate(outcomes)], fontsize=8)
    if own:
        fig.tight_layout()
    return fig


def table1_grid_plot(rows: list[dict], fig: Figure | None = None) -> Figure:
    """Table 1 as a grid, Z_D by scheme: ours (each cell split into the fractions of runs
    that end C, CA and GCA) beside the paper's class; cells where the majority differs from
    the paper are outlined in black and marked with a cross, inconclusive ones (the interval of
    the paper's class across one half) with a question mark."""
    from matplotlib.patches import Rectangle

    colour = {"C": "#d9534f", "CA": "#f0ad4e", "GCA": "#5cb85c"}
    zs = sorted({r["z_offset"] for r in rows})
    schemes = sorted({r["scheme"] for r in rows})
    fig = new_figure((8.5, 0.42 * len(zs) + 1.8), fig)
    axes = fig.subplots(1, 2, sharey=True)
    for ax, whose in zip(axes, ("ours", "paper"), strict=True):
        for r in rows:
            x, y = schemes.index(r["scheme"]), zs.index(r["z_offset"])
            if whose == "paper":
                ax.add_patch(Rectangle((x, y), 1, 1, color=colour[r["paper"]], lw=0))
                ax.text(x + 0.5, y + 0.5, r["paper"], ha="center", va="center", fontsize=8)
                continue
            left = x
            for cls in ("C", "CA", "GCA"):
                w = r[f"fraction_{cls}"]
                if w > 0:
                    ax.add_patch(Rectangle((left, y), w, 1, color=colour[cls], lw=0))
                left += w
            mark = {True: "", False: "  x", None: "  ?"}[r["agree"]]
            ax.text(x + 0.5, y + 0.5, r["ours"] + mark, ha="center", va="center", fontsize=8,
                    fontweight="normal" if r["agree"] is not False else "bold")
            if r["agree"] is False:
                ax.add_patch(Rectangle((x + 0.02, y + 0.04), 0.96, 0.92, fill=False,
                                           edgecolor="black", lw=1.6))
        ax.set(xlim=(0, len(schemes)), ylim=(0, len(zs)), xlabel="scheme",
               title="ours (fractions of the runs)" if whose == "ours" else "the paper")
        ax.set_xticks(np.arange(len(schemes)) + 0.5, [str(s) for s in schemes])
        ax.set_yticks(np.arange(len(zs)) + 0.5, [f"{z:g}" for z in zs])
    axes[0].set_ylabel("Z_D (m)")
    handles = [Rectangle((0, 0), 1, 1, color=colour[c]) for c in ("C", "CA", "GCA")]
    fig.legend(handles, ["C: collision", "CA: avoided, group broken", "GCA: group-wise"],
               loc="lower center", ncol=3, fontsize=8)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    return fig


def factor_effects_plot(factors: list[dict], fig: Figure | None = None) -> Figure:
    """The readings audit's screen: each factor's effect (second level minus first) on the
    overall agreement and on Table 1 agreement, with Lenth's 95 % margin as whiskers."""
    from matplotlib.patches import Rectangle

    rows = [f for f in factors if f.get("agreement")]
    fig = new_figure((9.5, 0.32 * len(rows) + 1.6), fig)
    axes = fig.subplots(1, 2, sharey=True)
    y = np.arange(len(rows))[::-1]
    labels = [f"{f['factor']}: {f['screened_levels'][0]} -> {f['screened_levels'][1]}"
              for f in rows]
    colour = {"reading": "#337ab7", "unstated": "#f0ad4e", "variant": "#5cb85c"}
    for ax, key, title in zip(axes, ("agreement", "table1_agree"),
                              ("all items", "Table 1 cells"), strict=True):
        eff = np.array([f[key]["effect"] for f in rows])
        half = np.array([f[key]["ci_high"] - f[key]["effect"] for f in rows])
        ax.barh(y, eff, xerr=half, color=[colour[f["kind"]] for f in rows], capsize=2,
                error_kw={"lw": 0.8})
        ax.axvline(0.0, color="black", lw=0.8)
        ax.set(title=f"effect on the fraction of {title} agreeing",
               xlabel="change in agreement (fraction)")
        ax.grid(axis="x", lw=0.3)
    axes[0].set_yticks(y, labels, fontsize=7)
    handles = [Rectangle((0, 0), 1, 1, color=c) for c in colour.values()]
    fig.legend(handles, ["reading of a printed item", "unstated parameter",
                         "documented variant"], loc="lower center", ncol=3, fontsize=8)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    return fig


__all__ = ["census_plot", "convergence_plot", "factor_effects_plot", "radius_plot",
           "table1_grid_plot"]
