"""Figures of the model and the simulator: trajectories and D_min / C_max curves in the layout
of the paper's Figures 5-13, poles and loci, basin images, labelled curves, unsafe sets.

Every figure takes arrays and results of this layer, never experiment rows (those are drawn
by :mod:`swarmstab.validation.plots`). :func:`pyplot` and :func:`save_figure` are the one place
where matplotlib's backend and the files' deterministic bytes are set."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from swarmstab.stability.simulate import SimulationResult


def pyplot():
    """pyplot on the Agg backend with a fixed SVG hash salt (deterministic files)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams["svg.hashsalt"] = "swarmstab"
    return plt


def save_figure(fig, path: Path) -> None:
    """Save by the suffix of ``path``, without timestamps (same bytes on every build)."""
    fmt = Path(path).suffix.lstrip(".").lower() or "png"
    # the formats whose writers take metadata: without their dates (JPEG, TIFF and WebP take
    # none, and refuse the argument)
    stamp = {"svg": {"Date": None}, "pdf": {"CreationDate": None}, "png": {},
             "eps": {}, "ps": {}}.get(fmt)
    fig.savefig(path, format=fmt, dpi=110, **({} if stamp is None else {"metadata": stamp}))
    pyplot().close(fig)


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
    plt = pyplot()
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
    save_figure(fig, path)


def plot_pole_map(path: Path, spectra: dict[str, np.ndarray], title: str = "poles") -> None:
    """Eigenvalues in the complex plane, one marker set per label."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    for label, ev in spectra.items():
        ev = np.asarray(ev, complex)
        ax.plot(ev.real, ev.imag, "x", ms=7, label=label)
    ax.axvline(0, color="k", lw=0.6)
    ax.axhline(0, color="k", lw=0.6)
    ax.set(xlabel="Re (1/s)", ylabel="Im (1/s)", title=title)
    ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)


def plot_loci(path: Path, loci: dict[str, list], fixed: str = "") -> None:
    """Eigenvalue loci (real parts against the parameter) for each swept parameter.

    Real eigenvalues and complex pairs are drawn with their own markers (the legend names
    them); values where the equilibrium does not exist are marked by a dotted red line.
    ``fixed`` names the parameters held fixed (shown as the figure title).
    """
    plt = pyplot()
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
    save_figure(fig, path)


def plot_overlay(path: Path, t: np.ndarray, nonlinear: np.ndarray, linear: np.ndarray,
                 names: list[str]) -> None:
    """Deviation from equilibrium: nonlinear simulation against the linear model."""
    plt = pyplot()
    fig, axes = plt.subplots(2, 3, figsize=(12, 6), sharex=True)
    for i, ax in enumerate(axes.ravel()):
        ax.plot(t, nonlinear[:, i], label="nonlinear simulation")
        ax.plot(t, linear[:, i], "--", label="linearisation")
        ax.set(title=names[i], xlabel="t (s)")
    axes[0, 0].legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)


def plot_basin(path: Path, image: np.ndarray, extent: tuple[float, float, float, float],
               outcomes: tuple[str, ...], xlabel: str, ylabel: str, title: str) -> None:
    """A basin image: each grid point coloured by the index of its outcome in ``outcomes``."""
    plt = pyplot()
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
    save_figure(fig, path)


def plot_lines(path: Path, series: dict[str, tuple[np.ndarray, np.ndarray]], xlabel: str,
               ylabel: str, title: str, bands: dict[str, tuple[np.ndarray, np.ndarray]]
               | None = None) -> None:
    """Labelled curves ``label -> (x, y)``, optionally with shaded bands ``(low, high)``."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for label, (x, y) in series.items():
        line, = ax.plot(x, y, "o-", label=label)
        if bands and label in bands:
            lo, hi = bands[label]
            ax.fill_between(x, lo, hi, color=line.get_color(), alpha=0.2)
    ax.set(xlabel=xlabel, ylabel=ylabel, title=title)
    ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)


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
