"""Figures (the only module that imports matplotlib): trajectories and D_min / C_max curves,
in the layout of the paper's Figures 5-13."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from stability.simulate import SimulationResult


def plot_simulation(result: SimulationResult, path: Path, run: int = 0) -> None:
    """Write trajectories (x-y, and x-z in 3D) and D_min / C_max against time to ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sc = result.scenario
    S = result.states[run]
    panels = 3 if sc.dims == 3 else 2
    fig, axes = plt.subplots(1, panels, figsize=(5.2 * panels, 4.6))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for g_index, g in enumerate(sc.groups):
        members = np.nonzero(result.group == g_index)[0]
        c = colours[g_index % len(colours)]
        for n_i, i in enumerate(members):
            axes[0].plot(S[:, i, 0], S[:, i, 1], color=c, lw=0.8,
                         label=g.name if n_i == 0 else None)
            if sc.dims == 3:
                axes[1].plot(S[:, i, 0], S[:, i, 2], color=c, lw=0.8)
    axes[0].set(xlabel="x (m)", ylabel="y (m)", title=f"{sc.name}: trajectories")
    axes[0].set_aspect("equal", adjustable="datalim")
    axes[0].legend(loc="best", fontsize=8)
    if sc.dims == 3:
        axes[1].set(xlabel="x (m)", ylabel="z (m)", title="altitude")
    ax = axes[-1]
    t = result.times
    for g_index, g in enumerate(sc.groups):
        c = colours[g_index % len(colours)]
        ax.plot(t, result.series["d_min_within"][run, :, g_index], color=c,
                label=f"D_min {g.name}")
        ax.plot(t, result.series["c_max"][run, :, g_index], color=c, ls="--",
                label=f"C_max {g.name}")
    if len(sc.groups) > 1:
        ax.plot(t, result.series["d_min_between"][run], color="k", label="D_min between")
    ax.set(xlabel="t (s)", ylabel="distance (m)", title="D_min and C_max")
    ax.legend(loc="best", fontsize=7)
    fig.tight_layout()
    fig.savefig(path, format=Path(path).suffix.lstrip(".") or "png", dpi=110)
    plt.close(fig)
