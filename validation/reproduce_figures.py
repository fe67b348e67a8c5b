"""Our versions of the paper's figures: trajectories (Figures 5, 7, 9, 12, 15-18, 20, 21) and
the curves of Figures 14, 19/22 and 23 from the reproduction rows.

Not regenerated: the snapshot panels (Figures 6, 8, 10, 11), which show the same trajectories
at a few instants, and Figure 13 (accelerations), whose content the radius validation reports
as numbers (|eta_H| and the vertical acceleration at the steady circle).
"""

from __future__ import annotations

import functools
from dataclasses import replace
from pathlib import Path

import numpy as np

from swarmstab.stability.plotting import lines_plot, save_figure, simulation_plot
from swarmstab.stability.simulate import simulate
from swarmstab.support.outputs import write_atomic
from swarmstab.validation.reproduce import trajectory_cases


def trajectory_figures(out: Path, quick: bool = False) -> list[Path]:
    """Simulate and draw every trajectory figure (quick: the first three, shorter)."""
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    cases = list(trajectory_cases().items())
    for name, sc in cases[:3] if quick else cases:
        if quick:
            sc = replace(sc, horizon=min(sc.horizon, 60.0))
        result = simulate(sc)
        p = out / f"{name}.png"
        write_atomic(p, functools.partial(save_figure, simulation_plot(result)))
        paths.append(p)
    return paths


def curve_figures(results: dict[str, list[dict]], out: Path) -> list[Path]:
    """Figures 14, 19/22 and 23 from reproduction rows that are present."""
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    f14 = results.get("fig14", [])
    for label, key, fixed in (("a", "w_d", ("w_h", 0.5)), ("b", "w_h", ("w_d", 0.5))):
        rows = [r for r in f14 if r[fixed[0]] == fixed[1]]
        levels = sorted({r[key] for r in rows})
        series = {}
        for lev in levels:
            sel = sorted((r for r in rows if r[key] == lev), key=lambda r: r["w_c"])
            series[f"{key} = {lev:g}"] = (np.array([r["w_c"] for r in sel]),
                                         np.array([r["flock_size"] for r in sel]))
        if series:
            p = out / f"fig14{label}_flock_size.png"
            write_atomic(p, functools.partial(save_figure, lines_plot(
                series, xlabel="w_c", ylabel="flock size (m)", title="flock size against w_c")))
            paths.append(p)
    t2 = results.get("table2", [])
    if t2:
        series, bands = {}, {}
        for method in ("GCA", "ICA"):
            sel = sorted((r for r in t2 if r["method"] == method), key=lambda r: r["sigma"])
            if sel:
                x = np.array([r["sigma"] for r in sel])
                series[method] = (x, np.array([r["success_fraction"] for r in sel]))
                bands[method] = (np.array([r["ci_low"] for r in sel]),
                                 np.array([r["ci_high"] for r in sel]))
        p = out / "fig23_table2_success.png"
        write_atomic(p, functools.partial(save_figure, lines_plot(
            series, "sigma (m)", "success fraction", "success against position noise", bands)))
        paths.append(p)
    sr = results.get("sensor-range", [])
    if sr:
        for key, fig in (("success_fraction", "sensor_range_success"),
                         ("mean_heading_deviation_deg", "fig19_22_heading"),
                         ("mean_pitch_deviation_deg", "fig19_22_pitch")):
            series = {}
            for method in ("GCA", "ICA"):
                sel = sorted((r for r in sr if r["method"] == method), key=lambda r: r["rho"])
                if sel:
                    series[method] = (np.array([r["rho"] for r in sel]),
                                      np.array([r[key] for r in sel]))
            p = out / f"{fig}.png"
            label = key.replace("_", " ")
            write_atomic(p, functools.partial(save_figure, lines_plot(
                series, xlabel="rho (m)", ylabel=label, title=f"{label} against rho")))
            paths.append(p)
    return paths
