"""Section 11 of the report, "Certified separation": the unsafe sets, the sensor ranges beside
the guaranteed ranges, the filter against the rules alone and what it costs the paper's
objectives. Every number comes from the rows of ``swarmstab validate safety``."""

from __future__ import annotations

import functools
from typing import TYPE_CHECKING

import numpy as np

from swarmstab.report.figure_dir import FigureDir
from swarmstab.report.render import Block, Code, Figure, Heading, Math, Para, Table

if TYPE_CHECKING:
    import matplotlib.figure

KINDS = (("table1", "Table 1 cells"), ("table2", "Table 2 cells"), ("preset", "presets"),
         ("stress", "stress scenarios"))


def _g(x: float | None, digits: int = 4) -> str:
    return "-" if x is None else f"{float(x):.{digits}g}"


def _draw(row: dict) -> matplotlib.figure.Figure:
    from swarmstab.stability.plotting import unsafe_set_plot

    title = (f"{row['mode']} unsafe set (red): V = {row['V']:g} m/s, eta_max = "
             f"{row['eta_max']:g} m/s^2, R_c = {row['radius']:g} m")
    return unsafe_set_plot(row["slices"], title, row["radius"])


def _sum(rows: list[dict], key: str) -> int:
    return int(sum(r[key] for r in rows))


def _min(rows: list[dict], key: str) -> float | None:
    vals = [r[key] for r in rows if r.get(key) is not None]
    return min(vals) if vals else None


def _mean(rows: list[dict], key: str) -> float | None:
    vals = [r[key] for r in rows if r.get(key) is not None]
    return float(np.mean(vals)) if vals else None


def safety_section(rows: list[dict], sensor_rows: list[dict], fig_dir: FigureDir,
                   tex: dict[str, str]) -> list[Block]:
    """The section's blocks; its figures are written into ``fig_dir``; ``tex`` holds the
    derived encounter (:mod:`swarmstab.validation.derived`)."""
    sets = [r for r in rows if r["kind"] == "unsafe-set"]
    pairs = [r for r in rows if r["kind"] == "pairs"]
    swarm = [r for r in rows if r["kind"] in dict(KINDS)]
    from swarmstab.stability.scenario import PRESETS
    from swarmstab.validation.census import wilson

    # the paper's sensor ranges: section 5's rho sweep and the presets' rho and rho_col
    rhos = sorted({float(r["rho"]) for r in sensor_rows}
                  | {v for sc in PRESETS.values() if sc.avoidance != "none"
                     for v in (sc.rho, sc.collision_range)})
    names = ("r'", r"\delta\psi_1'", r"\delta\psi_2'")
    out: list[Block] = [
        Heading(2, "11. Certified separation"),
        Para("The paper's rules let UAVs of one flock come within a metre of each other "
             "(section 8). This section asks what would keep them apart. The encounter of two "
             "constant-speed UAVs whose turn rates are bounded by the load-factor limit is "
             "derived from (1)-(4) in the paper's relative coordinates (range and the headings "
             "relative to the line of sight, the planar case of (32)-(33), which it matches "
             "exactly), in turn radii V^2/eta_max and time units V/eta_max, with UAV 2 at "
             "speed ratio s and controls u_1, u_2 in [-1, 1]:"),
        *[Math(f"{n} = {tex[f'encounter.{i}']}") for i, n in enumerate(names)],
        Para("The backward reachable tube of the collision set r <= r_c is computed by "
             "Hamilton-Jacobi reachability (hj_reachability, WENO5 and TVD-RK3) in three "
             "modes: cooperative (both UAVs steer to avoid), non-cooperative (UAV 2 holds its "
             "course) and adversarial (UAV 2 steers to collide). Each is solved on three grids "
             "until the tube stops growing; the head-on distance is held against its exact "
             "value (both UAVs, or UAV 1 alone, turning at the limit at once) and every "
             "figure carries its observed order and a Richardson bound of its grid error."),
    ]
    table_rows = []
    for r in sets:
        conv = r["convergence"]["head_on_distance"]
        order = conv["observed_order"]
        table_rows.append((
            r["mode"], _g(r["head_on_distance"]), _g(r["head_on_exact"]),
            _g(r["guaranteed_range"]), _g(r["error_bound"], 3),
            "none" if order is None else _g(order, 3),
            " / ".join(_g(v) for v in conv["values_m"]), _g(r["tube_time"], 3),
            " / ".join("x".join(str(n) for n in g) for g in r["grid"])))
    out.append(Table(("mode", "head-on distance (m)", "exact (m)", "guaranteed range (m)",
                      "grid error bound (m)", "observed order", "head-on on the three grids "
                      "(m)", "tube stops growing after (s)", "grids"), tuple(table_rows),
                     caption="Table R11.1. The unsafe sets at V = 20 m/s, eta_max = 0.5 g, "
                     "R_c = 10 m."))
    for r in sets:
        path = fig_dir / f"safety_{r['mode']}.svg"
        fig_dir.draw(path, functools.partial(_draw, r))
        out.append(Figure(f"figures/{path.name}",
                          f"The {r['mode']} unsafe set: where UAV 2 may be, in UAV 1's body "
                          "frame, for the pair to be unable to avoid collision, at four "
                          "relative headings; the black circle is the collision radius."))
    if sets and rhos:
        parts = []
        for r in sets:
            reach = r["guaranteed_range"] + r["error_bound"]
            beyond = [x for x in rhos if x > reach]
            verdict = ("below every one of them" if len(beyond) == len(rhos) else
                       "beyond every one of them" if not beyond else
                       f"below those from {_g(beyond[0])} m on, beyond "
                       f"{', '.join(_g(x) for x in rhos if x <= reach)} m")
            parts.append(f"{r['mode']} {_g(r['guaranteed_range'])} m (with its error bound "
                         f"{_g(reach)} m): {verdict}")
        out.append(Para(
            f"The paper's sensor ranges run from {_g(rhos[0])} m to {_g(rhos[-1])} m (section "
            f"5's rho, its sweep of rho, and rho_col, which is rho/2 for ICA: "
            f"{', '.join(_g(x) for x in rhos)} m). Beside them, the guaranteed ranges: "
            + "; ".join(parts) + ". A UAV that reacts from a sensor range beyond a mode's "
            "guaranteed range can always keep clear of one other UAV that behaves as that "
            "mode assumes: the physics has room; the collisions of sections 7-8 come from the "
            "rules."))
    out.append(Para(
        "The safety filter (`safety = \"hj\"`): each UAV takes its rules' turn, and every "
        "UAV it senses within rho gives the affine constraint dh/dt >= -gamma h on its own "
        "turn rate, h being the non-cooperative value of the collision radius plus a 5 m "
        "margin and the noise sigma, less the grid's error bound; the command is the one "
        "closest to the rules' within the load-factor limit, or the one that maximises the "
        "smallest constraint where they conflict. Pairs: random states outside each mode's "
        "set, UAV 1 pursuing UAV 2 at the limit through the filter and UAV 2 in that mode's "
        "worst behaviour; and states inside the adversarial set, "
        "both playing the value's gradient."))
    out.append(Table(
        ("case", "runs", "collided", "fraction [95% CI]", "closest approach (m)"),
        tuple((r["case"], str(r["runs"]), str(r["collisions_within"]),
               f"{_g(r['collision_fraction'], 3)} [{_g(r['ci_low'], 3)}, {_g(r['ci_high'], 3)}]",
               _g(r["d_min_within"], 4)) for r in pairs),
        caption="Table R11.2. Pairs: the filter against each mode's worst other UAV, and the "
        "adversarial set from inside (a high fraction: the set is tight)."))
    agg = []
    for kind, label in KINDS:
        for safety in ("none", "hj"):
            sel = [r for r in swarm if r["kind"] == kind and r["safety"] == safety]
            if not sel:
                continue
            runs = _sum(sel, "runs")
            counts = []
            for name in ("within", "between"):
                k = _sum(sel, f"runs_with_collision_{name}")
                lo, hi = wilson(k, runs)
                counts.append(f"{k} ({_g(k / runs, 2)} [{_g(lo, 2)}, {_g(hi, 2)}])")
            agg.append((label, "rules alone" if safety == "none" else "rules + filter",
                        str(len(sel)), str(runs), *counts,
                        _g(_min(sel, "d_min_within"), 3), _g(_min(sel, "d_min_between"), 3),
                        _g(_mean(sel, "override_fraction"), 3), _g(_mean(sel, "c_max"), 4),
                        _g(_mean(sel, "heading_deviation_deg"), 3)))
    out.append(Table(("kind", "commands", "cases", "runs",
                      "runs with collisions within (fraction [95% CI])",
                      "runs with collisions between (fraction [95% CI])",
                      "smallest D_min within (m)",
                      "smallest D_min between (m)", "override fraction", "mean C_max (m)",
                      "mean heading deviation (deg)"), tuple(agg),
                     caption="Table R11.3. Swarms: every Table 1 and Table 2 cell and every "
                     "preset, and the stress scenarios, with the filter off and on."))
    on = [r for r in swarm if r["safety"] == "hj"]
    left = [r for r in on if r["runs_with_collision_within"] or r["runs_with_collision_between"]]
    if left:
        def where(r: dict) -> str:
            return ", ".join(f"seed {c['seed']} UAVs " + " and ".join(f"{i}-{j}" for i, j
                                                                      in c["pairs"])
                             for c in r["collided"])

        out.append(Para("Collisions that the filter did not prevent, each with its run and the "
                        "UAV pairs (indices in the scenario's order; `swarmstab simulate` with "
                        "the case's scenario and seed shows the encounter): " + "; ".join(
                            f"{r['case']}: {where(r)}" for r in left) + "."))
    else:
        out.append(Para(f"With the filter on, none of the {len(on)} swarm cases "
                        f"({_sum(on, 'runs')} runs) has a collision within or between groups."))
    t1 = {s: [r for r in swarm if r["kind"] == "table1" and r["safety"] == s]
          for s in ("none", "hj")}
    if t1["none"] and t1["hj"]:
        frac = {s: {c: _mean(t1[s], f"fraction_{c}") for c in ("C", "CA", "GCA")}
                for s in t1}
        out.append(Para(
            "What the filter costs the paper's objectives: on Table 1's cells the mean "
            "fractions of the classes C / CA / GCA go from "
            + " / ".join(_g(frac["none"][c], 3) for c in ("C", "CA", "GCA")) + " (rules alone) "
            "to " + " / ".join(_g(frac["hj"][c], 3) for c in ("C", "CA", "GCA"))
            + " (with the filter); C_max and the heading deviation are in Table R11.3."))
    out.append(Code("swarmstab safety --mode cooperative --json\n"
                    "swarmstab validate safety --out DIR --jobs 2"))
    return out


__all__ = ["safety_section"]
