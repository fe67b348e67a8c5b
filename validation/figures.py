"""Figures of the validation experiments (drawn by :mod:`swarmstab.stability.plotting`)."""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
from scipy.linalg import expm

from swarmstab.stability import compiled
from swarmstab.stability.linear import STATE_NAMES
from swarmstab.stability.plotting import loci_plot, overlay_plot, pole_map_plot, save_figure
from swarmstab.support.outputs import write_atomic
from swarmstab.validation import eigen_fit, loci
from swarmstab.validation.pair import pair_relative_trajectory
from swarmstab.validation.plots import census_plot, convergence_plot, radius_plot

#: The parameter grids of the eigenvalue loci (low, high, points): the one definition, read by
#: ``validate eigen``'s figures and the report's.


def eigen_loci(V: float = 20.0, k: float = 1.0) -> dict[str, list]:
    """The two-UAV eigenvalue loci along k, V2 and eta_max
    (:data:`~swarmstab.validation.loci.LOCUS_GRIDS`) at (V, k)."""
    return loci.loci([r for name in loci.LOCUS_GRIDS for r in loci.locus_rows(name, V, k)])


def _figure_dir(out: Path) -> Path:
    fig_dir = out / "figures"
    fig_dir.mkdir(parents=True, exist_ok=True)
    return fig_dir


def eigen_figures(rows: list[dict], out: Path, V: float = 20.0, k: float = 1.0) -> list[Path]:
    """Under ``out/figures``: convergence plot, linear/nonlinear overlay, pole map and loci."""
    fig_dir = _figure_dir(out)
    paths = []
    p = fig_dir / "eigen_convergence.png"
    write_atomic(p, lambda tmp: save_figure(convergence_plot(rows), tmp))
    paths.append(p)
    x_eq = compiled.equilibrium_point()(V, k)
    direction = np.random.default_rng(eigen_fit.DIRECTION_SEED).uniform(-1, 1, 6)
    scale = np.array([x_eq[0], 1, 1, 1, 1, 1])
    x0 = x_eq + 1e-2 * direction * scale
    t, rel = pair_relative_trajectory(x0, V, k, 0.05, 200.0, 1.0)
    J = compiled.relative_jacobian()(x_eq, (V, V, k, k))
    lin = np.array([expm(J * s) @ (x0 - x_eq) for s in t])
    p = fig_dir / "eigen_overlay.png"
    write_atomic(p, lambda tmp: save_figure(overlay_plot(t, rel - x_eq, lin, STATE_NAMES), tmp))
    paths.append(p)
    fitted = np.array([complex(*e) for e in rows[0]["fitted"]]) if rows else np.zeros(0)
    p = fig_dir / "eigen_poles.png"
    write_atomic(p, lambda tmp: save_figure(pole_map_plot({
        "derived": compiled.closed_form_eigenvalues()(V, k), "fitted (simulation)": fitted},
        title=f"two-UAV poles, V={V:g}, k={k:g}"), tmp))
    paths.append(p)
    loci = eigen_loci(V, k)
    p = fig_dir / "eigen_loci.png"
    write_atomic(p, lambda tmp: save_figure(loci_plot(loci), tmp))
    paths.append(p)
    return paths


def radius_figures(rows: list[dict], out: Path) -> list[Path]:
    """``out/figures/radius.png``: measured radius against the derived and the paper's."""
    p = _figure_dir(out) / "radius.png"
    write_atomic(p, lambda tmp: save_figure(radius_plot(rows), tmp))
    return [p]


def census_figures(rows: list[dict], out: Path) -> list[Path]:
    """``out/figures/census.png``: outcome fractions with their intervals."""
    p = _figure_dir(out) / "census.png"
    write_atomic(p, lambda tmp: save_figure(census_plot(rows), tmp))
    return [p]


def nuav_figures(rows: list[dict], out: Path) -> list[Path]:
    """``out/figures/nuav.png``: the n-UAV rotating-frame spectra."""
    p = _figure_dir(out) / "nuav.png"
    spectra = {f"n={r['n']}": np.array([complex(*e) for e in r["eigenvalues"]]) for r in rows}
    write_atomic(p, lambda tmp: save_figure(pole_map_plot(spectra, "n-UAV rotating-frame "
                                                          "spectrum"), tmp))
    return [p]


def basin_figures(blocks: list[dict], out: Path) -> list[Path]:
    """One image per basin slice under ``out/figures``."""
    from swarmstab.stability.plotting import basin_plot
    from swarmstab.validation import basins

    fig_dir = _figure_dir(out)
    paths = []
    for s in dict.fromkeys(b["slice"] for b in blocks):
        img = basins.image(blocks, s)
        V, k = blocks[0]["speed"], blocks[0]["gain"]
        ua, va = basins.grid_axes(s, img.shape[0], V, k)
        half_u, half_v = (ua[1] - ua[0]) / 2, (va[1] - va[0]) / 2
        extent = (ua[0] - half_u, ua[-1] + half_u, va[0] - half_v, va[-1] + half_v)
        labels = ("heading of UAV 0 (rad)", "heading of UAV 1 (rad)") if s == "headings" \
            else ("x of UAV 2 (m)", "y of UAV 2 (m)")
        p = fig_dir / f"basin_{s}.png"
        write_atomic(p, functools.partial(save_figure, basin_plot(
            img, extent=extent, outcomes=basins.OUTCOMES, xlabel=labels[0], ylabel=labels[1],
            title=f"n = 3, slice '{s}'")))
        paths.append(p)
    return paths
