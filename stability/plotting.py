"""Figures (the only module that imports matplotlib): trajectories and D_min / C_max curves,
in the layout of the paper's Figures 5-13."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from swarmstab.stability.simulate import SimulationResult


def _pyplot():
    """pyplot on the Agg backend with a fixed SVG hash salt (deterministic files)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams["svg.hashsalt"] = "swarmstab"
    return plt


def _save(fig, path: Path) -> None:
    """Save by the suffix of ``path``, without timestamps (same bytes on every build)."""
    fmt = Path(path).suffix.lstrip(".") or "png"
    metadata = {"Date": None} if fmt == "svg" else {}
    fig.savefig(path, format=fmt, dpi=110, metadata=metadata)
    _pyplot().close(fig)


#: Axis labels with units of the swept parameters of :func:`plot_loci`.
PARAMETER_LABELS = {"V": "V (m/s)", "V2": "V2, speed of UAV 2 (m/s)",
                    "k": "k (m/s^2 per rad)", "w_c": "w_c (cohesion weight, -)",
                    "eta_max": "eta_H_max (m/s^2)"}


def _trajectory_panel(ax, result: SimulationResult, run: int, vertical: bool, colours) -> None:
    """Paths of every UAV with start (circle) and end (arrow-head along the heading) markers."""
    sc = result.scenario
    S = result.states[run]
    c2 = 2 if vertical else 1
    for g_index, g in enumerate(sc.groups):
        members = np.nonzero(result.group == g_index)[0]
        c = colours[g_index % len(colours)]
        for n_i, i in enumerate(members):
            ax.plot(S[:, i, 0], S[:, i, c2], color=c, lw=0.8,
                    label=f"group {g.name}" if n_i == 0 else None)
        ax.plot(S[0, members, 0], S[0, members, c2], "o", ms=4, mfc="white", mec=c,
                label="start" if g_index == 0 else None)
        psi, theta = S[-1, members, 3], S[-1, members, 4]
        u = np.cos(theta) * np.cos(psi)
        v = np.sin(theta) if vertical else np.cos(theta) * np.sin(psi)
        ax.quiver(S[-1, members, 0], S[-1, members, c2], u, v, color=c, angles="xy",
                  scale=25, width=0.006, headwidth=4, label="end, heading" if g_index == 0
                  else None)


def plot_simulation(result: SimulationResult, path: Path, run: int = 0) -> None:
    """Trajectories (x-y, and x-z in 3D) with start and end markers, C_max and the
    between-group D_min against time, and the within-group D_min on an axis of its own
    (logarithmic: it is metres where the others are hundreds of metres)."""
    plt = _pyplot()
    sc = result.scenario
    panels = 4 if sc.dims == 3 else 3
    fig, axes = plt.subplots(1, panels, figsize=(5.0 * panels, 4.6))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    _trajectory_panel(axes[0], result, run, False, colours)
    axes[0].set(xlabel="x (m)", ylabel="y (m)", title=f"{sc.name}: trajectories (seed "
                f"{result.seeds[run]})")
    axes[0].set_aspect("equal", adjustable="datalim")
    axes[0].legend(loc="best", fontsize=7)
    if sc.dims == 3:
        _trajectory_panel(axes[1], result, run, True, colours)
        axes[1].set(xlabel="x (m)", ylabel="z (m)", title="altitude")
    t = result.times
    ax = axes[-2]
    for g_index, g in enumerate(sc.groups):
        c = colours[g_index % len(colours)]
        ax.plot(t, result.series["c_max"][run, :, g_index], color=c, ls="--",
                label=f"C_max {g.name}")
    if len(sc.groups) > 1:
        ax.plot(t, result.series["d_min_between"][run], color="k", label="D_min between groups")
    ax.axhline(sc.collision_radius, color="r", lw=0.7, ls=":", label="collision radius")
    ax.set(xlabel="t (s)", ylabel="distance (m)", title="C_max and D_min between groups")
    ax.legend(loc="best", fontsize=7)
    ax = axes[-1]
    for g_index, g in enumerate(sc.groups):
        c = colours[g_index % len(colours)]
        d = result.series["d_min_within"][run, :, g_index]
        if np.all(np.isfinite(d)):
            ax.plot(t, np.maximum(d, 1e-3), color=c, label=f"D_min within {g.name}")
    ax.axhline(sc.collision_radius, color="r", lw=0.7, ls=":", label="collision radius")
    ax.set(xlabel="t (s)", ylabel="distance (m)", yscale="log", title="D_min within groups")
    ax.legend(loc="best", fontsize=7)
    fig.tight_layout()
    _save(fig, path)


def plot_pole_map(path: Path, spectra: dict[str, np.ndarray], title: str = "poles") -> None:
    """Eigenvalues in the complex plane, one marker set per label."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    for label, ev in spectra.items():
        ev = np.asarray(ev, complex)
        ax.plot(ev.real, ev.imag, "x", ms=7, label=label)
    ax.axvline(0, color="k", lw=0.6)
    ax.axhline(0, color="k", lw=0.6)
    ax.set(xlabel="Re (1/s)", ylabel="Im (1/s)", title=title)
    ax.legend(fontsize=8)
    fig.tight_layout()
    _save(fig, path)


def plot_loci(path: Path, loci: dict[str, list], fixed: str = "") -> None:
    """Eigenvalue loci (real parts against the parameter) for each swept parameter.

    Real eigenvalues and complex pairs are drawn with their own markers (the legend names
    them); values where the equilibrium does not exist are marked by a dotted red line.
    ``fixed`` names the parameters held fixed (shown as the figure title).
    """
    plt = _pyplot()
    fig, axes = plt.subplots(1, len(loci), figsize=(4.8 * len(loci), 4.2), squeeze=False)
    for ax, (name, rows) in zip(axes[0], loci.items(), strict=True):
        seen: set[str] = set()
        for r in rows:
            if not r.exists:
                label = "no equilibrium" if "none" not in seen else None
                seen.add("none")
                ax.axvline(r.value, color="r", lw=0.8, ls=":", label=label)
                continue
            ev = np.array([complex(*e) for e in r.eigenvalues])
            for kind, sel, style in (("real eigenvalue", np.abs(ev.imag) <= 1e-12, "ks"),
                                     ("complex pair (Re)", np.abs(ev.imag) > 1e-12, "b.")):
                if np.any(sel):
                    ax.plot([r.value] * int(sel.sum()), ev.real[sel], style, ms=4,
                            mfc="none" if style == "ks" else None,
                            label=kind if kind not in seen else None)
                    seen.add(kind)
        ax.set(xlabel=PARAMETER_LABELS.get(name, name), ylabel="Re(lambda) (1/s)",
               title=f"locus over {name}")
        ax.axhline(0, color="k", lw=0.6)
        ax.legend(fontsize=7, loc="best")
    if fixed:
        fig.suptitle(fixed, fontsize=9)
    fig.tight_layout()
    _save(fig, path)


def plot_overlay(path: Path, t: np.ndarray, nonlinear: np.ndarray, linear: np.ndarray,
                 names: list[str]) -> None:
    """Deviation from equilibrium: nonlinear simulation against the linear model."""
    plt = _pyplot()
    fig, axes = plt.subplots(2, 3, figsize=(12, 6), sharex=True)
    for i, ax in enumerate(axes.ravel()):
        ax.plot(t, nonlinear[:, i], label="nonlinear simulation")
        ax.plot(t, linear[:, i], "--", label="linearisation")
        ax.set(title=names[i], xlabel="t (s)")
    axes[0, 0].legend(fontsize=8)
    fig.tight_layout()
    _save(fig, path)


def plot_convergence(path: Path, rows: list[dict]) -> None:
    """Eigenvalue error against epsilon and against dt (log-log), one labelled tick per
    sampled value."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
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
    _save(fig, path)


def plot_radius(path: Path, rows: list[dict]) -> None:
    """Measured circle radius against the derived prediction and the paper's value."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for dims, marker in ((2, "o"), (3, "s")):
        sel = [r for r in rows if r["dims"] == dims]
        ax.plot([r["n"] for r in sel], [r["measured_radius"] / r["predicted_radius"]
                                        for r in sel], marker, label=f"measured / derived {dims}D")
        ax.plot([r["n"] for r in sel], [r["paper_value"] / r["predicted_radius"] for r in sel],
                marker, mfc="none", label=f"paper (4.3) / derived {dims}D")
    ax.set(xscale="log", yscale="log", xlabel="n", ylabel="ratio to 2V^2/(k pi)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    _save(fig, path)


def plot_census(path: Path, rows: list[dict]) -> None:
    """Outcome fractions per n with 95 % Wilson intervals; an outcome never seen is drawn as
    an empty bar up to its interval's upper end, labelled 0."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    outcomes = sorted({r["outcome"] for r in rows})
    ns = sorted({r["n"] for r in rows})
    width = 0.8 / max(1, len(outcomes))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for j, outcome in enumerate(outcomes):
        sel = {r["n"]: r for r in rows if r["outcome"] == outcome}
        x = np.arange(len(ns)) + j * width
        f = np.array([sel[m]["fraction"] if m in sel else 0.0 for m in ns])
        lo = np.array([sel[m]["ci_low"] if m in sel else 0.0 for m in ns])
        hi = np.array([sel[m]["ci_high"] if m in sel else 0.0 for m in ns])
        c = colours[j % len(colours)]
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

    ax.legend(handles=[Patch(color=colours[j % len(colours)], label=o)
                       for j, o in enumerate(outcomes)], fontsize=8)
    fig.tight_layout()
    _save(fig, path)


def plot_table1_grid(path: Path, rows: list[dict]) -> None:
    """Table 1 as a grid, Z_D by scheme: ours (each cell split into the fractions of runs
    that end C, CA and GCA) beside the paper's class; cells where the majority differs from
    the paper are outlined in black and marked with a cross."""
    plt = _pyplot()
    colour = {"C": "#d9534f", "CA": "#f0ad4e", "GCA": "#5cb85c"}
    zs = sorted({r["z_offset"] for r in rows})
    schemes = sorted({r["scheme"] for r in rows})
    fig, axes = plt.subplots(1, 2, figsize=(8.5, 0.42 * len(zs) + 1.8), sharey=True)
    for ax, whose in zip(axes, ("ours", "paper"), strict=True):
        for r in rows:
            x, y = schemes.index(r["scheme"]), zs.index(r["z_offset"])
            if whose == "paper":
                ax.add_patch(plt.Rectangle((x, y), 1, 1, color=colour[r["paper"]], lw=0))
                ax.text(x + 0.5, y + 0.5, r["paper"], ha="center", va="center", fontsize=8)
                continue
            left = x
            for cls in ("C", "CA", "GCA"):
                w = r[f"fraction_{cls}"]
                if w > 0:
                    ax.add_patch(plt.Rectangle((left, y), w, 1, color=colour[cls], lw=0))
                left += w
            label = r["ours"] + ("" if r["agree"] else "  x")
            ax.text(x + 0.5, y + 0.5, label, ha="center", va="center", fontsize=8,
                    fontweight="normal" if r["agree"] else "bold")
            if not r["agree"]:
                ax.add_patch(plt.Rectangle((x + 0.02, y + 0.04), 0.96, 0.92, fill=False,
                                           edgecolor="black", lw=1.6))
        ax.set(xlim=(0, len(schemes)), ylim=(0, len(zs)), xlabel="scheme",
               title="ours (fractions of the runs)" if whose == "ours" else "the paper")
        ax.set_xticks(np.arange(len(schemes)) + 0.5, [str(s) for s in schemes])
        ax.set_yticks(np.arange(len(zs)) + 0.5, [f"{z:g}" for z in zs])
    axes[0].set_ylabel("Z_D (m)")
    handles = [plt.Rectangle((0, 0), 1, 1, color=colour[c]) for c in ("C", "CA", "GCA")]
    fig.legend(handles, ["C: collision", "CA: avoided, group broken", "GCA: group-wise"],
               loc="lower center", ncol=3, fontsize=8)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    _save(fig, path)


def plot_basin(path: Path, image: np.ndarray, extent: tuple[float, float, float, float],
               outcomes: tuple[str, ...], xlabel: str, ylabel: str, title: str) -> None:
    """A basin image: each grid point coloured by the index of its outcome in ``outcomes``."""
    plt = _pyplot()
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    palette = ["#1f77b4", "#9ecae1", "#d62728", "#ff7f0e", "#2ca02c", "#bbbbbb"]
    cmap = ListedColormap(palette[:len(outcomes)])
    fig, ax = plt.subplots(figsize=(6.4, 5.0))
    ax.imshow(image, origin="lower", extent=extent, cmap=cmap, vmin=-0.5,
              vmax=len(outcomes) - 0.5, interpolation="nearest", aspect="auto")
    ax.set(xlabel=xlabel, ylabel=ylabel, title=title)
    ax.legend(handles=[Patch(color=palette[i], label=o) for i, o in enumerate(outcomes)],
              fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    _save(fig, path)


def plot_lines(path: Path, series: dict[str, tuple[np.ndarray, np.ndarray]], xlabel: str,
               ylabel: str, title: str, bands: dict[str, tuple[np.ndarray, np.ndarray]]
               | None = None) -> None:
    """Labelled curves ``label -> (x, y)``, optionally with shaded bands ``(low, high)``."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for label, (x, y) in series.items():
        line, = ax.plot(x, y, "o-", label=label)
        if bands and label in bands:
            lo, hi = bands[label]
            ax.fill_between(x, lo, hi, color=line.get_color(), alpha=0.2)
    ax.set(xlabel=xlabel, ylabel=ylabel, title=title)
    ax.legend(fontsize=8)
    fig.tight_layout()
    _save(fig, path)


def plot_factor_effects(path: Path, factors: list[dict]) -> None:
    """The readings audit's screen: each factor's effect (second level minus first) on the
    overall agreement and on Table 1 agreement, with Lenth's 95 % margin as whiskers."""
    plt = _pyplot()
    rows = [f for f in factors if f.get("agreement")]
    fig, axes = plt.subplots(1, 2, figsize=(9.5, 0.32 * len(rows) + 1.6), sharey=True)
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
    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in colour.values()]
    fig.legend(handles, ["reading of a printed item", "unstated parameter",
                         "documented variant"], loc="lower center", ncol=3, fontsize=8)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    _save(fig, path)



def unsafe_set_plot(slices: list[dict], title: str, radius: float, fig=None):
    """Slices of an unsafe set (:func:`swarmstab.stability.reachability.unsafe_slices`) in UAV
    1's body frame, in metres, one panel per relative heading, with the collision circle and
    UAV 1's heading. Returns the :class:`matplotlib.figure.Figure` (no backend is chosen; the
    caller saves or shows it)."""
    from matplotlib.figure import Figure

    if fig is None:
        fig = Figure(figsize=(3.1 * len(slices), 3.5), layout="constrained")
    axes = fig.subplots(1, len(slices), squeeze=False)[0]
    circle = np.linspace(0.0, 2.0 * np.pi, 181)
    reach = max((abs(v) for sl in slices for seg in sl["lines"] for pt in seg for v in pt),
                default=radius)
    for ax, sl in zip(axes, slices, strict=True):
        for seg in sl["lines"]:
            pts = np.asarray(seg)
            ax.fill(pts[:, 0], pts[:, 1], color="#d62728", alpha=0.35, lw=0)
            ax.plot(pts[:, 0], pts[:, 1], color="#d62728", lw=1.0)
        ax.plot(radius * np.cos(circle), radius * np.sin(circle), "k-", lw=0.8)
        ax.annotate("", xy=(0.3 * reach, 0.0), xytext=(0.0, 0.0),
                    arrowprops={"arrowstyle": "->", "color": "k"})
        ax.set_xlim(-1.1 * reach, 1.1 * reach)
        ax.set_ylim(-1.1 * reach, 1.1 * reach)
        ax.set_title(f"psi_2 - psi_1 = {sl['heading_deg']:g} deg", fontsize=9)
        ax.set_xlabel("x along UAV 1's heading (m)", fontsize=8)
        ax.set_aspect("equal")
    axes[0].set_ylabel("y to UAV 1's left (m)", fontsize=8)
    fig.suptitle(title, fontsize=10)
    return fig
