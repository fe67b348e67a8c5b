"""Build the derivation report: ``report/derivation.md``, ``report/derivation.html`` and
``report/figures/``, from the derivations, the validation experiments and the reproduction.

Every equation is ``sympy.latex`` of a derived object and every number comes from a result
row (cached with provenance in the results store, ``validation/results``); nothing in the
report is typed by hand.
The build is deterministic: fixed seeds, a fixed SVG hash salt, no timestamps.
"""

from __future__ import annotations

import filecmp
import functools
import re
import shutil
import sys
import tempfile
from pathlib import Path

import numpy as np

from swarmstab.derivations.errata import ErratumResult
from swarmstab.derivations.errors import InputError
from swarmstab.report.backends_section import backends_section
from swarmstab.report.figure_dir import KEY_SENTENCE, FigureDir, figures_key, stated_key
from swarmstab.report.findings import (
    VERDICT,
    encounter_counts,
    erratum_anchor,
    findings_section,
    three_way,
)
from swarmstab.report.render import (
    Block,
    Code,
    Contents,
    Figure,
    Heading,
    Item,
    Math,
    Para,
    Table,
    to_html,
    to_markdown,
)
from swarmstab.report.safety_section import safety_section
from swarmstab.support.outputs import write_atomic
from swarmstab.validation import derived, registry, store
from swarmstab.validation.evidence import audit_erratum, settle_erratum

TITLE = "swarmstab: derivation report"
REPORT_DIR = Path(__file__).resolve().parent
#: The experiments whose rows the report reads (the registry's ``in_report`` entries).
EXPERIMENTS = tuple(e.name for e in registry.experiments() if e.in_report)


def _g(x: float | None, digits: int = 4) -> str:
    """A number as text, rounded for byte-stable output."""
    if x is None:
        return "-"
    return f"{float(x):.{digits}g}"


def model_section(tex: dict[str, str]) -> list[Block]:
    names = (r"\dot x", r"\dot y", r"\dot z", r"\dot\psi", r"\dot\theta")
    return [
        Heading(2, "1. The model as implemented, (1)-(11)"),
        Para("One UAV's inertial kinematics (1)-(5) (`swarmstab.derivations.agent.kinematics`):"),
        *[Math(f"{n} = {tex[f'model.rate.{i}']}") for i, n in enumerate(names)],
        Para("Pursuit law (6)-(9), with the heading error wrapped to $(-\\pi, \\pi]$:"),
        Math(f"\\eta_H = {tex['model.eta_H']},\\quad \\eta_V = {tex['model.eta_V']}"),
        Para("Superposition (10)-(11) of rule outputs (three rules shown):"),
        Math(f"\\Delta\\psi_{{req}} = {tex['model.superposed']}"),
        Code("swarmstab derive"),
    ]


def relative_section(tex: dict[str, str]) -> list[Block]:
    return [
        Heading(2, "2. Relative equations (32)-(38), derived"),
        Para("Two inertial UAVs; the LOS from UAV 1 to UAV 2 has range $R$, azimuth $\\psi$ "
             "and elevation $\\theta$. The geometry, differentiated by the chain rule, with "
             "(1)-(3) substituted and the positions written through $(R, \\psi, \\theta)$ "
             "(chart $R > 0$, $|\\theta| < \\pi/2$):"),
        Math(f"\\dot R = {tex['relative.R_dot']}"),
        Math(f"\\dot\\psi = {tex['relative.psi_dot']}"),
        Math(f"\\dot\\theta = {tex['relative.theta_dot']}"),
        Para("UAV 1 pursues UAV 2 (required angles $(\\psi, \\theta)$); UAV 2 pursues UAV 1 "
             "(required angles $(\\psi + \\pi, -\\theta)$, an exact identity). In the states "
             f"${tex['relative.state']}$ of (39) the closed loop is:"),
        Math(tex["relative.rhs"]),
        Para("The absolute azimuth $\\psi$ drops out (rotation invariance). The planar case "
             "is the restriction to $\\theta = \\theta_1 = \\theta_2 = 0$; the out-of-plane "
             f"rates there are ${tex['relative.planar_residual']}$, so the plane is invariant."),
        Code("swarmstab derive --latex"),
    ]


#: The verdicts of the errata and their colours.
VERDICT_CLASS = {"error": "bad", "typo": "bad", "agrees": "good", "ambiguous": ""}


def _field_blocks(name: str, text: str) -> list[Block]:
    """One field of an errata item: a whole formula as display math, full width; prose with
    inline formulas as a paragraph."""
    whole = re.fullmatch(r"\$([^$]+)\$", text.strip())
    if whole:
        return [Para(f"**{name}**"), Math(whole.group(1))]
    return [Para(f"**{name}** {text}")]


def errata_section(items: list[ErratumResult]) -> list[Block]:
    """Each item of the paper's printed equations against the derivation, a block each: the
    verdict and what it rests on, what is printed, what is derived, the consequence and the
    evidence."""
    counts = {v: sum(1 for e in items if e.verdict == v)
              for v in ("agrees", "typo", "error", "ambiguous")}
    out: list[Block] = [
        Heading(2, "3. The paper's printed equations against the derivation"),
        Para("Each item gives the verdict, what it rests on (a computation, or a computation "
             "and a reading of the paper's prose), what is printed, what is derived, the "
             "consequence and the evidence, all computed in `derivations/errata.py` (item "
             "numbers are the paper's equations). Counts: "
             + ", ".join(f"{v} {c}" for v, c in counts.items()) + "."),
    ]
    for e in items:
        label = f"({e.equation})" if e.equation[0].isdigit() else e.equation
        blocks: list[Block] = [
            Heading(4, f"{label}: {e.verdict}", anchor=erratum_anchor(e.equation)),
            Para(f"Verdict: **{e.verdict}**, by {e.basis}."),
            *_field_blocks("Printed:", e.printed), *_field_blocks("Derived:", e.derived),
            Para(f"**Consequence:** {e.consequence}"), Para(f"**Evidence:** {e.evidence}"),
        ]
        out.append(Item(tuple(blocks), VERDICT_CLASS.get(e.verdict, "")))  # type: ignore[arg-type]
    out.append(Code("swarmstab errata --json"))
    return out


def linear_section(tex: dict[str, str]) -> list[Block]:
    modes = tuple((tex[f"linear.mode.{i}.plane"], f"${tex[f'linear.mode.{i}.factor']}$",
                   tex[f"linear.mode.{i}.eigenvalues"],
                   f"${tex[f'linear.mode.{i}.damping']}$",
                   f"${tex[f'linear.mode.{i}.natural_frequency']}$")
                  for i in range(int(tex["linear.modes"])))
    routh = ", ".join(f"${tex[f'linear.routh.{i}']}$" for i in range(int(tex["linear.routh"])))
    return [
        Heading(2, "4. Equilibrium, linearisation and stability"),
        Para(f"Circular equilibrium (residual of all six rates: ${tex['linear.residual']}$), "
             "for $V_1/k_1 = V_2/k_2$:"),
        Math(tex["linear.point"]),
        Para(f"Identical UAVs: $R_0 = {tex['linear.separation']}$, circle radius "
             f"${tex['linear.circle_radius']}$, turn rate ${tex['linear.turn_rate']}$. Mirror "
             f"equilibrium: $\\delta\\psi = ({tex['linear.mirror_dpsi1']}, "
             f"{tex['linear.mirror_dpsi2']})$. A rule weight scales the gain: "
             f"$k_{{eff}} = {tex['linear.effective_gain']}$."),
        Para("Load-factor limit: unchanged while "
             f"$\\eta_{{H,\\max}} \\ge {tex['linear.load_threshold']}$; below, a family with "
             f"circle radius ${tex['linear.load_circle_radius']}$ and "
             f"$R = {tex['linear.load_separation']}$, horizontal characteristic polynomial "
             f"${tex['linear.load_char_poly']}$ (a zero and an undamped pair)."),
        Para("Jacobian (39) at the equilibrium:"),
        Math(tex["linear.jacobian"], anchor="jacobian-39"),
        Para("Characteristic polynomial (40), factored:"),
        Math(tex["linear.char_poly"], anchor="char-poly-40"),
        Table(("plane", "factor", "eigenvalues", "damping", "natural frequency"), modes,
              caption="Table R4.1. The modes of the linearisation."),
        Para(f"Routh first column (divided by the leading coefficient, $b = k/V$): {routh}. "
             "Every entry is a positive number times a power of $b > 0$: stable for all "
             "$V, k > 0$."),
        Code("swarmstab derive\nswarmstab eigen --speed 20 --gain 1 --json"),
    ]


def nuav_section(tex: dict[str, str]) -> list[Block]:
    from swarmstab.validation.derived import REDUCTION_SIZES

    rows = tuple((str(n), *(f"${tex[f'nuav.{n}.{f}']}$" for f in (
        "leader_speed", "mean_distance", "centroid_distance", "sum_57_exact",
        "sum_57_printed"))) for n in REDUCTION_SIZES)
    return [
        Heading(2, "5. n UAVs pursuing the centroid of the others"),
        Para(f"On a circle about the swarm centroid the heading error is "
             f"${tex['nuav.heading_error']}$, the turn rate ${tex['nuav.turn_rate']}$ and "
             f"the radius ${tex['nuav.circle_radius']}$ for every $n$; the distance to the "
             f"centroid of the others is ${tex['nuav.to_centroid_of_others']}$. The "
             f"paper's section 4.3 prints ${tex['nuav.printed_43']}$ "
             f"([item](#{erratum_anchor('section 4.3')}))."),
        Para("The paper's virtual-leader reduction against exact values on the steady polygon:"),
        Table(("n", "leader speed", "mean distance (44)", "distance to centroid",
               "exact (57)", "printed (57)"), rows,
              caption="Table R5.1. The virtual-leader reduction (42)-(62) on regular n-gons."),
        Code("swarmstab derive\nswarmstab validate nuav --json"),
    ]


def validation_section(res: dict, fig_dir: FigureDir) -> list[Block]:
    from swarmstab.validation.eigen_fit import observed_orders

    eig, rad, cen, nu = res["eigen"], res["radius"], res["census"], res["nuav"]
    orders = observed_orders(eig)
    from swarmstab.validation.radius import ON_ONE_CIRCLE, OUTCOMES

    circle = [r for r in rad if r["outcome"] in ON_ONE_CIRCLE]
    other = [r for r in rad if r["outcome"] not in ON_ONE_CIRCLE]
    worst = max((r["rel_error"] for r in circle), default=None)
    worst_other = max((r["rel_error"] for r in other), default=None)
    by_class = {c: sum(1 for r in rad if r["outcome"] == c) for c in OUTCOMES}
    out: list[Block] = [
        Heading(2, "6. Validation: derivation against the nonlinear simulator"),
        Para("The simulator integrates inertial UAV states; it never integrates the relative "
             "equations, so agreement below is not circular."),
        Heading(3, "6.1 Eigenvalues fitted from the inertial simulation"),
        Para("Two UAVs are started near the circular equilibrium, perturbed by epsilon along a "
             "fixed direction; the eigenvalues fitted from the simulated relative coordinates "
             "(dynamic mode decomposition) are compared with the derived ones. The error falls "
             f"with order {_g(orders['order_in_epsilon'], 3)} in epsilon (the nonlinear terms) "
             f"and {_g(orders['order_in_dt'], 3)} in dt (RK4)."),
        Table(("epsilon", "dt (s)", "max relative eigenvalue error"),
              tuple((_g(r["epsilon"]), _g(r["dt"]), _g(r["rel_error"], 3)) for r in eig),
              caption="Table R6.1. Fitted against derived eigenvalues (V = 20 m/s, k = 1)."),
        Heading(3, "6.2 Steady-circle radius"),
        Para(f"Of {len(rad)} runs, " + ", ".join(f"{c} end as '{k}'" for k, c in
                                                  by_class.items() if c)
             + f". On the {len(circle)} that settle on one circle ('single circle' or 'merged "
             "circle') the measured radius matches the derived radius (61), 2V^2/(k pi w_c), "
             "or V^2/eta_max below the load-factor limit, to a relative error of at most "
             f"{_g(worst, 2)}: these agree. The other {len(other)} do not settle on a circle, "
             "so (61), a property of the circle, does not apply; their mean radius differs from "
             f"it by up to {_g(worst_other, 2)} (not a match: the runs show a different "
             "motion). The paper's section 4.3 value is n/(n-1) times the derived distance to "
             "the centroid of the others ([item](#eq-section-4-3)). Classes: "
             + "; ".join(f"'{k}': {v}" for k, v in OUTCOMES.items()) + "."),
        Table(("n", "dims", "V (m/s)", "k", "w_c", "eta_max (m/s^2)", "measured (m)",
               "derived (61) (m)", "rel. error", "paper (4.3) (m)", "outcome", "agrees"),
              tuple((str(r["n"]), str(r["dims"]), _g(r["speed"]), _g(r["gain"]),
                     _g(r["weight"]), "none" if r["eta_max"] is None else _g(r["eta_max"]),
                     _g(r["measured_radius"], 7), _g(r["predicted_radius"], 7),
                     _g(r["rel_error"], 2), _g(r["paper_value"], 5), r["outcome"],
                     "yes" if r["outcome"] in ON_ONE_CIRCLE else "not comparable")
                    for r in rad),
              caption="Table R6.2. Radius of the steady circle of n UAVs under cohesion, with "
              "every parameter that varies (the cohesion weight w_c scales the gain; eta_max "
              "limits the turn).",
              classes=tuple("good" if r["outcome"] in ON_ONE_CIRCLE else "" for r in rad)),
        Heading(3, "6.3 Outcome census (cohesion alone)"),
        Para("Random starts of n UAVs under cohesion alone, classified after the horizon by the "
             "classes of section 6.2. The paper says all settle on one circle; the fractions "
             "with 95 % Wilson intervals say how often."),
        Table(("n", "outcome", "runs", "fraction [95% CI]"),
              tuple((str(r["n"]), r["outcome"], f"{r['count']} of {r['seeds']}",
                     f"{_g(r['fraction'], 3)} [{_g(r['ci_low'], 3)}, {_g(r['ci_high'], 3)}]")
                    for r in cen),
              caption="Table R6.3. Where n UAVs under cohesion end up."),
        Heading(3, "6.4 n-UAV spectrum in the rotating frame"),
        Table(("n", "zero modes", "translation modes", "max Re, other (1/s)",
               "contains the two-UAV spectrum", "extra eigenvalues"),
              tuple((str(r["n"]), str(r["zero_modes"]), str(r["translation_modes"]),
                     _g(r["max_real_nonneutral"]), str(r["contains_two_uav_spectrum"]),
                     "; ".join(f"{_g(a)} ± {_g(b)}i" for a, b in r["extra_eigenvalues"]))
                    for r in nu),
              caption="Table R6.4. Linearisation of n UAVs on the steady polygon."),
        Code("swarmstab validate all --out DIR --jobs 2"),
    ]
    figs = _validation_figures(res, fig_dir)
    out += [Figure(f"figures/{p.name}", cap) for p, cap in figs]
    return out


def _validation_figures(res: dict, fig_dir: FigureDir) -> list[tuple[Path, str]]:
    from swarmstab.stability.plotting import loci_plot, root_locus_plot
    from swarmstab.validation.loci import loci as loci_of
    from swarmstab.validation.plots import census_plot, convergence_plot

    made = []
    p = fig_dir / "eigen_convergence.svg"
    fig_dir.draw(p, lambda: convergence_plot(res["eigen"]))
    made.append((p, "Figure R6.1. Eigenvalue error against the perturbation epsilon and the "
                 "step dt."))
    loci = loci_of(res["loci"])
    p = fig_dir / "eigen_loci.svg"
    fig_dir.draw(p, lambda: loci_plot(loci, "held fixed: V = 20 m/s, k = 1 m/s^2 per rad, "
                                      "w_c = 1"))
    made.append((p, "Figure R6.2. Real parts of the two-UAV eigenvalues along k, the speed V2 "
                 "of UAV 2 and the load-factor limit eta_max (V = 20 m/s, k = 1)."))
    p = fig_dir / "root_locus.svg"
    fig_dir.draw(p, lambda: root_locus_plot(loci))
    made.append((p, "Figure R6.3. The root locus: the same eigenvalues in the complex plane, "
                 "coloured by the swept parameter; the arrows run from its first to its last "
                 "value."))
    p = fig_dir / "census.svg"
    fig_dir.draw(p, lambda: census_plot(res["census"]))
    made.append((p, "Figure R6.4. Outcome census with 95 % intervals."))
    return made


def _claim_measured(c: dict) -> str:
    if c["measured"] is None:
        return "none"
    if isinstance(c["measured"], list):
        return ", ".join(_g(v, 3) for v in c["measured"])
    text = _g(c["measured"], 3)
    if c.get("interval"):
        lo, hi = c["interval"]
        text += f" [95% CI {_g(lo, 2)}, {_g(hi, 2)}]"
    return text


#: A three-valued agreement as a table cell, and as a row colour.
AGREE_TEXT = {True: "yes", False: "no", None: "inconclusive"}
AGREE_CLASS = {True: "good", False: "bad", None: ""}


def _fraction(r: dict, value: str, low: str, high: str) -> str:
    return f"{_g(r[value], 2)} [{_g(r[low], 2)}, {_g(r[high], 2)}]"


def table1_appendix(t1: list[dict]) -> Table:
    """Table RA.1: Table 1 cell by cell, every class with its 95 % interval."""
    return Table(("Z_D (m)", "scheme", "ours (majority)", "paper", "agree",
                  "C [95% CI]", "CA [95% CI]", "GCA [95% CI]", "runs"),
                 tuple((_g(r["z_offset"]), str(r["scheme"]), r["ours"], r["paper"],
                        AGREE_TEXT[r["agree"]],
                        *(_fraction(r, f"fraction_{c}", f"ci_low_{c}", f"ci_high_{c}")
                          for c in ("C", "CA", "GCA")), str(r["seeds"])) for r in t1),
                 caption="Table RA.1. Table 1, cell by cell: the fraction of runs ending in "
                 "each class with its 95 % Wilson interval; a cell agrees when the interval "
                 "of the paper's class lies above one half.",
                 classes=tuple(AGREE_CLASS[r["agree"]] for r in t1))


def fig14_appendix(f14: list[dict]) -> Table:
    """Table RA.2: the flock sizes of Figure 14 as distributions (median and quartiles)."""
    rows = []
    for r in f14:
        q1, med, q3 = np.percentile(r["flock_sizes"], [25, 50, 75])
        rows.append((_g(r["w_c"]), _g(r["w_d"]), _g(r["w_h"]), _g(med, 4),
                     f"{_g(q1, 4)} - {_g(q3, 4)}", f"{_g(min(r['flock_sizes']), 4)} - "
                     f"{_g(max(r['flock_sizes']), 4)}", str(r["seeds"])))
    return Table(("w_c", "w_d", "w_h", "median flock size (m)", "quartiles (m)", "range (m)",
                  "runs"), tuple(rows),
                 caption="Table RA.2. Figure 14's flock sizes over the seeds: median, "
                 "quartiles and range (Figure R7.3 shows every run).")


def reproduction_section(res: dict, fig_dir: FigureDir) -> list[Block]:
    from swarmstab.stability.plotting import distributions_plot, lines_plot
    from swarmstab.validation.plots import table1_grid_plot
    from swarmstab.validation.reproduce import claims_summary

    t1, t2, f14, sr = res["table1"], res["table2"], res["fig14"], res["sensor-range"]
    claims = claims_summary(res)
    a1 = three_way([r["agree"] for r in t1])
    a2 = three_way([r["agree"] for r in t2])
    a2w = three_way([r["agree_within"] for r in t2])
    grid = fig_dir / "table1_grid.svg"
    fig_dir.draw(grid, lambda: table1_grid_plot(t1))
    series = {}
    for method in ("GCA", "ICA"):
        sel = sorted((r for r in sr if r["method"] == method), key=lambda r: r["rho"])
        for key, what in (("mean_heading_deviation_deg", "heading"),
                          ("mean_pitch_deviation_deg", "pitch")):
            series[f"{method} {what}"] = (np.array([r["rho"] for r in sel]),
                                          np.array([r[key] for r in sel]))
    fig_dir.draw(fig_dir / "sensor_range_deviation.svg", lambda: lines_plot(
        series, xlabel="sensor range rho (m)", ylabel="mean largest deviation (deg)",
        title="deviation from the original course"))
    f14_sorted = sorted(f14, key=lambda r: (r["w_d"], r["w_h"], r["w_c"]))
    fig_dir.draw(fig_dir / "fig14_flock_sizes.svg", lambda: distributions_plot(
        {f"w_c {r['w_c']:g}, w_d {r['w_d']:g}, w_h {r['w_h']:g}": np.array(r["flock_sizes"])
         for r in f14_sorted}, xlabel="weights", ylabel="flock size (m)",
        title="Figure 14: flock size of every run (red: median and quartiles)"))
    spread = [r for r in f14 if np.percentile(r["flock_sizes"], 75)
              > 2 * np.percentile(r["flock_sizes"], 25)]
    return [
        Heading(2, "7. Reproduction of section 5, ours against the paper"),
        Para("Each cell is a Monte Carlo batch of seeded runs of the paper's 3D setting; the "
             "parameters the paper does not state are those of the presets "
             "(`swarmstab.stability.scenario`). Sizes of this build: Table 1 "
             f"{store.describe_sizes('table1', t1)}, Table 2 {store.describe_sizes('table2', t2)}"
             f", Figure 14 {store.describe_sizes('fig14', f14)}, sensor range "
             f"{store.describe_sizes('sensor-range', sr)}. A verdict judged on a fraction is "
             "inconclusive when the fraction's 95 % Wilson interval contains its threshold."),
        Heading(3, "7.1 Table 1: group-wise collision avoidance against Z_D"),
        Para(f"A cell agrees when most of its runs end in the paper's class (the 95 % interval "
             f"of that class's fraction above one half), differs when the interval lies below "
             f"one half, and is inconclusive otherwise: agrees in {a1[0]}, differs in "
             f"{a1[1]}, inconclusive in {a1[2]} of {len(t1)} cells. C: "
             "a collision between groups; CA: avoided, but a UAV left its group (farther than "
             "the structure radius from its centroid); GCA: group-wise avoidance. Every cell "
             "with its intervals: [Table RA.1](#table-ra-1)."),
        Figure("figures/table1_grid.svg", "Figure R7.1. Table 1 as a grid: ours (each cell "
               "split into the fractions of runs ending C, CA and GCA) beside the paper's; "
               "disagreeing cells are outlined and crossed, inconclusive ones marked '?'."),
        Heading(3, "7.2 Table 2: position noise"),
        Para("Success: D_min stays above 20 m and every group's C_max below the sensor range; "
             "ours is Yes when the 95 % interval of the success fraction lies above one half, "
             "No when it lies below, inconclusive otherwise. D_min is read both ways: by the "
             "paper's definition (the smallest distance between two UAVs of one group, at the "
             f"recorded frames) ours agrees in {a2w[0]}, differs in "
             f"{a2w[1]} and is inconclusive in {a2w[2]} of {len(t2)} "
             f"cells; by the closest approach between groups (every step), "
             f"{a2[0]} / {a2[1]} / {a2[2]}."),
        Table(("method", "sigma (m)", "paper", "within a group: success [95% CI]", "ours",
               "median D_min within (m)", "between groups: success [95% CI]", "ours",
               "collision-free runs", "runs"),
              tuple((r["method"], _g(r["sigma"]), r["paper"],
                     _fraction(r, "success_fraction_within", "ci_low_within", "ci_high_within"),
                     r["ours_within"], _g(r["median_d_min_within"], 3),
                     _fraction(r, "success_fraction", "ci_low", "ci_high"), r["ours"],
                     _g(r["collision_free_fraction"], 2), str(r["seeds"])) for r in t2),
              caption="Table R7.2. Table 2, cell by cell, with both readings of D_min (the "
              "row is coloured by the paper's reading; uncoloured: inconclusive).",
              classes=tuple(AGREE_CLASS[r["agree_within"]] for r in t2)),
        Heading(3, "7.3 Figure 14: flock size against the weights"),
        Para("One group without aliens; the flock size is the mean distance of its UAVs from "
             "its centroid over the second half of the run. The runs of one weight setting "
             "need not agree: in "
             f"{len(spread)} of {len(f14)} settings the upper quartile is more than twice the "
             "lower (a flock that holds together in some runs and splits in others), so each "
             "setting is shown as its distribution, not as a mean and a standard deviation "
             "(medians and quartiles: [Table RA.2](#table-ra-2))."),
        Figure("figures/fig14_flock_sizes.svg", "Figure R7.3 (the paper's Figure 14). The flock "
               "size of every run at each weight setting (points), with the median and the "
               "quartiles (red)."),
        Heading(3, "7.4 Sensor range"),
        Para("GCA: success is the Table 1 class GCA (Scheme 3, Z_D = 20 m); ICA: success is no "
             "collision between groups."),
        Table(("method", "rho (m)", "success [95% CI]", "mean max heading deviation (deg)"),
              tuple((r["method"], _g(r["rho"]),
                     _fraction(r, "success_fraction", "ci_low", "ci_high"),
                     _g(r["mean_heading_deviation_deg"], 3)) for r in sr),
              caption="Table R7.4. Success against the decision sensor range."),
        Figure("figures/sensor_range_deviation.svg", "Figure R7.2 (the paper's Figures 19 and "
               "22). Mean largest heading and pitch deviation from the original course against "
               "the sensor range rho, GCA (Scheme 3) and ICA."),
        Heading(3, "7.5 The paper's quantitative claims"),
        Para(f"Of {len(claims)} claims, {sum(1 for c in claims if c['holds'] is True)} hold, "
             f"{sum(1 for c in claims if c['holds'] is False)} fail and "
             f"{sum(1 for c in claims if c['holds'] is None)} are inconclusive."),
        Table(("claim (as printed)", "measured", "criterion", "verdict"),
              tuple((c["source"], _claim_measured(c), c["criterion"], VERDICT[c["holds"]])
                    for c in claims),
              caption="Table R7.5. Each quantitative claim of the prose, measured.",
              widths=(40, 18, 27, 15),
              classes=tuple(AGREE_CLASS[c["holds"]] for c in claims)),
        Code("swarmstab reproduce all --out DIR --jobs 2"),
    ]


def _panel_letters(titles: list[str]) -> str:
    return "; ".join(f"({chr(97 + k)}) {t}" for k, t in enumerate(titles))


def _paper_panels(caption: str, titles: list[str]) -> str:
    """How the paper's panel letters map onto ours (:func:`track_panels`)."""
    ours_traj = [chr(97 + k) for k, t in enumerate(titles) if t.startswith(("traj", "alt"))]
    ours_rest = [chr(97 + k) for k, t in enumerate(titles) if not t.startswith(("traj", "alt"))]
    span = lambda ls: f"({ls[0]})" if len(ls) == 1 else f"({ls[0]})-({ls[-1]})"  # noqa: E731
    if "pitch" in caption.lower():
        return (f"its (a) is our {span(ours_traj)}; its (b), the pitch angle, has no panel of "
                f"ours: a pitch that settles to zero shows in our altitude panel as a constant "
                f"altitude")
    return f"its (a) is our {span(ours_traj)}, its (b) our {span(ours_rest)}"


def encounters_section(rows: list[dict], fig_dir: FigureDir) -> list[Block]:
    """The paper's trajectory figures, ours, drawn from the stored tracks: each with our
    panels, the paper's caption mapped onto them, and a verdict that counts collisions within
    groups (the paper: "a non-zero D_min ensures no collision within the group")."""
    from swarmstab.stability.plotting import Track, track_panels, track_plot
    from swarmstab.validation import paper_data
    from swarmstab.validation.reproduce import trajectory_cases

    cases = trajectory_cases()
    figures = paper_data.figures()
    agree, outcome, colliding = encounter_counts(rows)
    out: list[Block] = [
        Heading(2, "8. Encounters: the paper's trajectory figures, ours"),
        Para("Each figure is one run of our simulator with the seed of its scenario, drawn "
             "from its stored track: the paths from the start (circles) to the end (arrows "
             "along the heading), each group's C_max, the closest approach between groups "
             "(with two groups), and the within-group D_min on a logarithmic axis of its own. "
             "Under each: our panels, the paper's caption and how its panels map onto ours, "
             "what its prose says happens, and what happens in ours. A figure agrees when its "
             "outcome is the paper's and no two UAVs of one group come within the collision "
             f"radius. The outcome is the paper's in {outcome} of {len(rows)} figures; UAVs of "
             f"one group collide in {colliding} of them; both hold in {agree} of {len(rows)}."),
    ]
    for number, r in enumerate(rows, start=1):
        name = r["case"]
        sc = cases[name]
        track = Track.from_row(r["track"], sc.name, tuple(g.name for g in sc.groups),
                               sc.collision_radius, int(r["seed"]))
        path = fig_dir / f"encounter_{name}.svg"
        fig_dir.draw(path, functools.partial(track_plot, track))
        titles = track_panels(track.positions.shape[2], len(track.names))
        verdict = "agrees" if r["agree"] else "differs"
        measures = (f"{r['collisions_within']} collisions within groups (D_min within "
                    f"{_g(r['d_min_within'], 3)} m)"
                    + (f", {r['collisions_between']} between groups (closest approach "
                       f"{_g(r['closest_between'], 3)} m)"
                       if r["closest_between"] is not None else "")
                    + f", largest C_max {_g(r['c_max'], 3)} m")
        caption = figures[name]["caption"]
        mapping = _paper_panels(caption, titles)
        out += [
            Heading(3, f"8.{number} The paper's {r['figure']} ({name})"),
            Figure(f"figures/{path.name}",
                   f"Figure R8.{number}. Ours, seed {r['seed']}, {_g(r['horizon'])} s: "
                   f"{_panel_letters(titles)}. The paper's caption ({mapping}): "
                   f"'{caption}' Paper: {r['expected']} "
                   f"({figures[name]['source']}). Ours: {r['ours']}; {measures}. "
                   f"Verdict: {verdict}"
                   + ("" if r["agree"] or not r["agree_outcome"] else
                      " (the outcome agrees, but UAVs of one group collide)") + "."),
        ]
    out.append(Code("swarmstab reproduce encounters --out DIR"))
    return out


def attractors_section(res: dict, fig_dir: FigureDir) -> list[Block]:
    """Section 10: the periodic orbits, their multipliers, the basins, the load-limited
    family, and the verdict on the paper's claim."""
    found = [r for r in res["orbits"] if r.get("orbit")]
    orbits = _orbit_blocks(res["orbits"], found, fig_dir)
    drawn = sum(1 for b in orbits if isinstance(b, Figure))
    return [*orbits, *_basin_blocks(res["basins"], fig_dir, drawn + 1),
            *_neutral_blocks(res["neutral"]), *_attractor_verdict(res["orbits"], found)]


def _orbit_figures(found: list[dict], fig_dir: FigureDir) -> list[Block]:
    """Figures R10.1-: each orbit's paths over one period of its pair distances, and the pair
    distances (from the path stored in its row)."""
    from swarmstab.stability.plotting import orbit_plot

    out: list[Block] = []
    for r in found:
        o = r["orbit"]
        path = fig_dir / f"orbit_n{r['n']}_{r['dims']}d.svg"
        x, y = np.array(o["path"]["x"]), np.array(o["path"]["y"])
        fig_dir.draw(path, functools.partial(
            orbit_plot, np.array(o["path"]["t"]), x, y,
            title=f"n = {r['n']}, {r['dims']}D start (seed {r['seed']}): period "
                  f"{_g(o['period'])} s, shape period {_g(o['distance_period'])} s"))
        out.append(Figure(f"figures/{path.name}", f"Figure R10.{len(out) + 1}. The periodic "
                          f"orbit of n = {r['n']} UAVs ({r['dims']}D start, seed {r['seed']}) "
                          f"over one period of its pair distances "
                          f"({_g(o['distance_period'])} s): (a) the paths (start: circles), (b) "
                          "every pair distance."))
    return out


def _orbit_blocks(orbits: list[dict], found: list[dict], fig_dir: FigureDir) -> list[Block]:
    """Tables R10.1-R10.2 (the orbits and their multipliers), their figures and the census ends
    not refined."""
    orbit_rows = []
    for r in found:
        o = r["orbit"]
        mu = [complex(*m) for m in o["multipliers"]]
        orbit_rows.append((
            str(r["n"]), str(r["dims"]), str(r["seed"]), "".join(str(s) for s in o["sigma"]),
            f"{_g(o['period'])} ({_g(o['scaled']['period'], 4)} V/k)",
            _g(o["shot_period"]), _g(o["distance_period"]),
            f"{_g(o['min_distance'], 3)} ({_g(o['scaled']['min_distance'], 3)} V^2/k)",
            f"{_g(o['max_distance'], 4)} ({_g(o['scaled']['max_distance'], 3)} V^2/k)",
            "yes" if o["stable"] else "no", _g(max(abs(m) for m in mu), 3),
            _g(o["shooting_residual"], 2), _g(o["simulator_deviation_m"], 2),
            _g(max(o["scaling_mismatch"].values()), 2),
            "yes" if o["within_collision_radius"] else "no"))
    mult_rows = tuple((f"n = {r['n']}, {r['dims']}D", "; ".join(
        f"{_g(a, 3)}{'+' if b >= 0 else '-'}{_g(abs(b), 3)}i" for a, b in r["multipliers"]),
        "; ".join(f"{_g(a, 3)}{'+' if b >= 0 else '-'}{_g(abs(b), 3)}i"
                  for a, b in r["orbit"].get("vertical_multipliers", [])) or "-")
        for r in found)
    out: list[Block] = [
        Heading(2, "10. Attractors of the n-UAV pursuit"),
        Para("The paper says that under cohesion all UAVs settle on one circle at one altitude. "
             "The census (section 6.3) finds other ends; here the persistent non-circular ones "
             "(for n = 3 the census's limit cycles, for n = 4 and 5 also its 'several radii', "
             "which are periodic orbits, not rigid configurations) are refined into relative "
             "periodic orbits (the shape repeats after a period up "
             "to a rotation, a translation and a relabelling sigma of the UAVs) by Newton "
             "shooting on the derived closed loop with DOP853 at 1e-11. Each period is the "
             "minimal one: the recurrence the run offered (column 'shot at') can be a multiple "
             "of it, so the first time at which the shape returns up to the symmetry (any "
             "relabelling) is found on the orbit, refined by shooting again and kept when it "
             "divides the first; the multipliers are those of the minimal period. Their Floquet "
             "multipliers come from the variational equations with the derived Jacobian, "
             "reduced by the symmetry (shape coordinates relative to UAV 0: the rotation and "
             "translations are removed, the time shift is the one multiplier at 1). Every "
             "time scales with V/k and every length with V^2/k: the orbit found again at "
             "twice the gain matches the scaling to the mismatch shown."),
        Table(("n", "dims", "seed", "sigma", "period (s)", "shot at (s)", "distance period (s)",
               "min distance (m)", "max distance (m)", "stable", "largest |multiplier|",
               "shooting residual", "simulator deviation over 10 periods (m)",
               "scaling mismatch", "within 10 m"), tuple(orbit_rows),
              caption="Table R10.1. The relative periodic orbits found from census starts."),
        Table(("orbit", "planar multipliers (time shift removed)",
               "vertical multipliers (3D; one is the vertical translation)"), mult_rows,
              caption="Table R10.2. Floquet multipliers."),
        *_orbit_figures(found, fig_dir),
    ]
    settled = [r for r in orbits if not r.get("orbit")]
    if settled:
        def why(r: dict) -> str:
            if r.get("shooting"):
                return "shooting " + r["shooting"].split(": T = ")[0]  # without the tries
            if r.get("relative_equilibrium"):
                near = " (within the 10 m collision radius)" if r.get(
                    "within_collision_radius") else ""
                return (f"a relative equilibrium, radii {', '.join(_g(x, 4) for x in r['radii'])}"
                        f" m, closest pair {_g(r['closest_pair'], 3)} m{near}")
            return "not settled"

        out.append(Para("Census ends not refined into a periodic orbit: " + "; ".join(
            f"n = {r['n']} ({r['dims']}D, seed {r['seed']}, {r['outcome']}): {why(r)}"
            for r in settled) + "."))
    return out


def _basin_blocks(blocks: list[dict], fig_dir: FigureDir, first: int) -> list[Block]:
    """The basin figures (numbered from ``first``) and Table R10.3 (area fractions)."""
    from swarmstab.stability.plotting import basin_plot
    from swarmstab.validation import basins

    out: list[Block] = []
    summary = basins.summarise(blocks)
    for s in dict.fromkeys(b["slice"] for b in blocks):
        img = basins.image(blocks, s)
        V, k = blocks[0]["speed"], blocks[0]["gain"]
        ua, va = basins.grid_axes(s, img.shape[0], V, k)
        hu, hv = (ua[1] - ua[0]) / 2, (va[1] - va[0]) / 2
        labels = ("heading of UAV 0 (rad)", "heading of UAV 1 (rad)") if s == "headings" \
            else ("x of UAV 2 (m)", "y of UAV 2 (m)")
        path = fig_dir / f"basin_{s}.svg"
        fig_dir.draw(path, functools.partial(
            basin_plot, img, extent=(ua[0] - hu, ua[-1] + hu, va[0] - hv, va[-1] + hv),
            outcomes=basins.OUTCOMES, xlabel=labels[0], ylabel=labels[1],
            title=f"n = 3, slice '{s}', {img.shape[0]} x {img.shape[1]} starts"))
        out.append(Figure(f"figures/{path.name}", f"Figure R10.{first + len(out)}. Basin of each "
                          f"outcome on the '{s}' slice (`swarmstab.validation.basins`)."))
    out.append(Table(("slice", "outcome", "area fraction [95% CI]", "starts"),
                     tuple((r["slice"], r["outcome"], f"{_g(r['fraction'], 3)} "
                            f"[{_g(r['ci_low'], 3)}, {_g(r['ci_high'], 3)}]", str(r["count"]))
                           for r in summary if r["count"] or r["outcome"] in ("circle",
                                                                             "periodic orbit")),
                     caption="Table R10.3. Area fractions of the outcomes on each slice."))
    return out


def _neutral_blocks(neutral: list[dict]) -> list[Block]:
    """Table R10.4: the load-limited circle's neutral family."""
    return [
        Para("Below k pi/2 the load-factor limit makes the circle marginal (a zero and an "
             "undamped pair, section 4). Perturbing the separation of two UAVs on the "
             "load-limited circle: the oscillation keeps the amplitude it starts with."),
        Table(("perturbation (m)", "amplitude, first 500 s (m)", "amplitude, last 500 s (m)",
               "last / first", "amplitude / perturbation"),
              tuple((_g(r["epsilon"]), _g(r["amplitude_first"], 6), _g(r["amplitude_last"], 6),
                     _g(r["amplitude_ratio"], 6), _g(r["amplitude_over_epsilon"], 6))
                    for r in neutral),
              caption=f"Table R10.4. The load-limited circle (eta_max = "
              f"{_g(neutral[0]['eta_max'])} m/s^2, {_g(neutral[0]['horizon'])} s): a neutral "
              "family."),
    ]


def _attractor_verdict(orbits: list[dict], found: list[dict]) -> list[Block]:
    """The verdict on the paper's claim that all UAVs settle on one circle."""
    out: list[Block] = []
    stable = [r for r in found if r["stable"]]
    close = [r for r in found if r["orbit"]["within_collision_radius"]]
    three_d = [r for r in orbits if r["dims"] == 3 and "altitude_spread" in r]
    altitude = (f" The altitude part holds in the 3D cases: their altitudes end within "
                f"{_g(max(r['altitude_spread'] for r in three_d), 2)} m of each other." if
                three_d else "")
    out.append(Para(
        "Verdict on the paper's claim: " + (
            f"not reproduced. {len(stable)} of {len(found)} periodic orbit(s) found are "
            "stable attractors that coexist with the circle, so the circle is not reached from "
            "every start; " if stable else "no stable periodic orbit was found; ")
        + (f"on {len(close)} of them two UAVs come within the 10 m collision radius." if close
           else "on none of them do two UAVs come within the 10 m collision radius.")
        + altitude))
    out.append(Code("swarmstab validate orbits --n 3 --speed 20 --gain 1 --json\n"
                    "swarmstab validate basins --n 3 --grid 200 --out DIR --jobs 2"))
    return out


def _effect_text(e: dict | None, unit: str) -> str:
    """An effect with its interval, ``*`` when it exceeds the margin."""
    if e is None:
        return "-"
    mark = " *" if e["active"] else ""
    return (f"{e['effect']:+.3f} [{e['ci_low']:+.2f}, {e['ci_high']:+.2f}]"
            f"{' m' if unit == 'm' else ''}{mark}")


def _tally(verdicts: list[dict], prefix: str) -> str:
    """A table's or group's items by verdict, as a sentence."""
    mine = [v for v in verdicts if v["item"].startswith(prefix)]
    today = sum(1 for v in mine if v["verdict"].startswith("reproduced under today"))
    other = sum(1 for v in mine if v["verdict"].startswith("reproduced under readings"))
    unstated = sum(1 for v in mine if v["verdict"].startswith("depends"))
    never = sum(1 for v in mine if v["verdict"].startswith("not reproducible"))
    return (f"{today} of {len(mine)} reproduced under today's readings, {other} only under "
            f"other readings, {unstated} only with other unstated parameters, {never} not "
            f"reproducible under any reading tried")


def audit_section(doc: dict, fig_dir: FigureDir) -> list[Block]:
    """Section 9: the readings audit (:mod:`swarmstab.validation.readings`)."""
    return [*_audit_design(doc, fig_dir), *_audit_comparison(doc), *_audit_verdicts(doc)]


#: The audit's scores as row keys and as table headers.
_AUDIT_KEYS = ("agreement", "table1_agree", "table2_agree", "table2_agree_between",
               "claims_hold", "showcase_agree", "d_min_within")
_AUDIT_HEADS = ("all items", "Table 1", "Table 2 (D_min within)", "Table 2 (D_min between)",
                "claims", "showcase", "D_min within (m)")


def _audit_design(doc: dict, fig_dir: FigureDir) -> list[Block]:
    """The audit's factors, its design and the effects (Tables R9.1-R9.3, Figure R9.1)."""
    from swarmstab.validation.plots import factor_effects_plot

    d = doc["design"]
    n_table1 = sum(1 for v in doc["verdicts"] if v["item"].startswith("table1"))
    extras = ", ".join(d["one_at_a_time"]) or "none"
    clear = "main effects are clear of two-factor interactions" if d["resolution"] == "IV" \
        else "main effects may be aliased with two-factor interactions"
    units = {s["score"]: s["unit"] for s in doc["scores"]}
    path = fig_dir / "readings_effects.svg"
    fig_dir.draw(path, functools.partial(factor_effects_plot, doc["factors"]))
    keys, heads = _AUDIT_KEYS, _AUDIT_HEADS

    out: list[Block] = [
        Heading(2, "9. What it takes to reproduce section 5"),
        Para(f"Each reading of an ambiguous or erroneous printed item, each parameter the paper "
             f"leaves unstated, and two dispersion variants the paper does not print are "
             f"factors (Table R9.1), screened in a {d['screen']} design of {d['screen_runs']} "
             f"configurations (resolution {d['resolution']}: {clear}). Every configuration "
             f"is scored on the whole of section 5 with {d['seeds']} seeds a cell: the "
             f"{n_table1} cells of Table 1, the cells of Table 2 by both readings of D_min, "
             f"the prose claims, the within-group D_min and the paper's showcase encounters. The "
             f"factors with the largest effects ({', '.join(d['refined']) or 'none'}) are "
             f"then refined in a full factorial around today's readings, and the levels "
             f"beyond the second are tried one at a time ({extras}); "
             f"{d['configurations']} configurations in all."),
        Table(("factor", "kind", "levels (first: today's)", "what it changes"),
              tuple((f["factor"], f["kind"], " / ".join(f["levels"]), f["text"])
                    for f in doc["factors"]),
              caption="Table R9.1. The factors of the audit."),
        Figure(f"figures/{path.name}", "Figure R9.1. Effect of each factor (mean score at its "
               "second level minus at its first, over the screen) on the fraction of all items "
               "and of Table 1 cells that agree with the paper; whiskers: Lenth's 95 % margin."),
        Table(("factor", *heads),
              tuple((f["factor"], *(_effect_text(f[k], units[k]) for k in keys))
                    for f in doc["factors"]),
              caption="Table R9.2. Effects on every score, with Lenth's 95 % interval; * marks "
              "an effect beyond the margin (fractions of items; D_min in m)."),
    ]
    if doc["refinement"]:
        out.append(Table(("term", "all items", "Table 1", "Table 2 (D_min within)", "claims"),
                         tuple((r["term"], *(f"{r[k]:+.3f}" for k in (
                             "agreement", "table1_agree", "table2_agree", "claims_hold")))
                               for r in doc["refinement"]),
                         caption="Table R9.3. The full factorial around today's readings: main "
                         "effects and two-factor interactions."))
    return out


def _audit_comparison(doc: dict) -> list[Block]:
    """Today's readings against the best configuration found (Tables R9.4-R9.5)."""
    nominal, best = doc["nominal"], doc["best"]
    keys, heads = _AUDIT_KEYS, _AUDIT_HEADS
    out: list[Block] = []
    out.append(Table(
        ("configuration", "changes from today's readings", *heads[:6], "D_min within (m)"),
        tuple((name, ", ".join(r["changes"]) or "none",
               f"{r['agree_count']}/{r['items_count']} [{_g(r['agreement_ci'][0], 2)}, "
               f"{_g(r['agreement_ci'][1], 2)}]",
               *(_g(r[k], 3) for k in keys[1:6]), _g(r["d_min_within"], 3))
              for name, r in (("today's readings", nominal), ("best found", best))),
        caption="Table R9.4. Today's readings against the configuration with the most items in "
        "agreement (fractions; all items with a 95 % Wilson interval)."))
    today, best_items = doc["nominal_items"], doc["best_items"]
    changed = [item for item in today if today[item] is not best_items.get(item)]
    out.append(Table(("item", "today's readings", "best found"),
                     tuple((item, AGREE_TEXT[today[item]], AGREE_TEXT[best_items.get(item)])
                           for item in changed),
                     caption="Table R9.5. The items whose agreement with the paper the best "
                     "configuration changes (every other item is the same under both; today's "
                     "are in sections 7 and 8).",
                     classes=tuple(AGREE_CLASS[best_items.get(item)] for item in changed)))
    return out


def _audit_verdicts(doc: dict) -> list[Block]:
    """The verdict on each item of section 5 (Table R9.6)."""
    out: list[Block] = []
    verdicts = doc["verdicts"]
    out.append(Para(
        f"Verdicts. Table 1: {_tally(verdicts, 'table1')}. Table 2 (the paper's D_min): "
        f"{_tally(verdicts, 'table2')}. Claims: {_tally(verdicts, 'claim')}. Showcase "
        f"encounters: {_tally(verdicts, 'figure')}. An item counts as reproduced under a "
        f"configuration when that configuration's majority outcome agrees with the paper; the "
        f"configuration named is the one with the fewest changes that does."))
    out.append(Table(("item", "verdict", "configurations reproducing it"),
                     tuple((v["item"], v["verdict"], f"{v['reproduced_by']} of "
                            f"{v['configurations']}") for v in verdicts),
                     caption="Table R9.6. The verdict on each item of section 5."))
    out.append(Code("swarmstab reproduce readings --out DIR --jobs 2 --json\n"
                    "swarmstab reproduce readings --quick --out DIR --jobs 2"))
    return out


def readings_section(items: list[ErratumResult]) -> list[Block]:
    rows = tuple((f"[{e.equation}](#{erratum_anchor(e.equation)})", e.derived)
                 for e in items if e.verdict == "ambiguous")
    return [
        Heading(2, "12. Readings chosen for each ambiguity"),
        Table(("item", "our reading"), rows,
              caption="Table R12.1. The reading chosen for each ambiguous item."),
        Para("Simulator choices where the paper is silent are documented on the fields of "
             "`swarmstab.stability.scenario.Scenario` (gain, group sizes, spread, collision "
             "radius, limits, cohesion zone, avoidance reference)."),
        Code("swarmstab errata --json"),
    ]


#: The sentence of a quick build; :func:`build_kind` reads it back.
QUICK_MARK = " (quick build)."


def default_out_dir() -> Path:
    """``report/`` of the source checkout; ``./swarmstab-report`` for an installed package."""
    return REPORT_DIR if store.in_checkout() else Path.cwd() / "swarmstab-report"


def build_kind(directory: Path) -> str | None:
    """``quick`` or ``full`` as the report in ``directory`` says of itself, ``unknown`` when its
    Markdown carries no build sentence, ``None`` when there is no report."""
    md = directory / "derivation.md"
    if not md.is_file():
        return None
    head = md.read_text(encoding="utf-8", errors="replace")[:4000]
    found = re.search(r"Code version [0-9a-f]+( \(quick build\))?\.", head)
    if found is None:
        return "unknown"
    return "quick" if found.group(1) else "full"


def _render(out_dir: Path, quick: bool, jobs: int, scheduler: str | None = None,
            replacing: Path | None = None) -> list[Path]:
    """Write every file of the report into the (new, empty) ``out_dir``; the figures of the
    report in ``replacing`` are copied instead of drawn when it states this build's figures
    key (:mod:`swarmstab.report.figure_dir`)."""
    results = {name: store.load_or_compute(name, quick, jobs, scheduler)[0]
               for name in EXPERIMENTS}
    key = figures_key(results, quick)
    reuse = (replacing / "figures" if replacing is not None and stated_key(replacing) == key
             else None)
    fig_dir = FigureDir(out_dir / "figures", reuse)
    version = store.code_version()
    sizes = "; ".join(f"{name} {store.describe_sizes(name, rows)}"
                      for name, rows in results.items())
    tex = derived.latex(results["derivation"])
    fields = ErratumResult.__dataclass_fields__
    items = [*(ErratumResult(**{f: r[f] for f in fields})
               for r in derived.errata(results["derivation"])),
             settle_erratum(results["census"], results["orbits"]),
             audit_erratum(results["readings"][0])]
    backends, backends_table = backends_section(results["backends"], store.backend())
    sections: list[Block] = [
        *model_section(tex), *relative_section(tex),
        *errata_section(items),
        *linear_section(tex),
        *nuav_section(tex), *validation_section(results, fig_dir),
        *reproduction_section(results, fig_dir),
        *backends,
        *encounters_section(results["encounters"], fig_dir),
        *audit_section(results["readings"][0], fig_dir),
        *attractors_section(results, fig_dir),
        *safety_section(results["safety"], results["sensor-range"], fig_dir, tex),
        *readings_section(items),
    ]
    from swarmstab.validation.reproduce import claims_summary

    findings = findings_section(results, tuple(items), claims_summary(results), sections)
    blocks: list[Block] = [
        Heading(1, TITLE),
        Para("Built from the code by `swarmstab report`; every equation is `sympy.latex` of a "
             "derived object and every number comes from a result row. Code version "
             f"{version}" + (QUICK_MARK if quick else ".")),
        *([Para("This is a quick build: every experiment runs at reduced size, so its numbers "
                "say little; `swarmstab report` builds the full one.")] if quick else []),
        *findings,
        Contents(),
        *sections,
        Heading(2, "Appendix: long tables"),
        table1_appendix(results["table1"]), fig14_appendix(results["fig14"]), backends_table,
        Heading(2, "Build"),
        Para(f"Result sizes: {sizes}. Simulations: the {store.backend()} backend. Every result "
             "comes from the results store (`validation/results/`), keyed by the code of the "
             "modules each experiment imports; the figures are drawn from those rows by the "
             "report's code, both hashed in the figures key. " + KEY_SENTENCE.format(key=key)),
    ]
    (out_dir / "derivation.md").write_text(to_markdown(blocks), encoding="utf-8")
    (out_dir / "derivation.html").write_text(to_html(blocks, out_dir, TITLE), encoding="utf-8")
    return [out_dir / "derivation.md", out_dir / "derivation.html",
            *sorted(fig_dir.path.glob("*.svg"))]


def build(out_dir: Path | None = None, quick: bool = False, jobs: int = 1,
          scheduler: str | None = None) -> list[Path]:
    """Write the report into ``out_dir`` (its ``figures/`` too); returns the files written.

    Everything is built in a temporary directory first; ``out_dir`` is created and its files
    replaced (each atomically) only when the whole build has succeeded. Results come from the
    cache when fresh, else they are computed and cached.
    """
    out_dir = default_out_dir() if out_dir is None else out_dir
    with tempfile.TemporaryDirectory(prefix="swarmstab-report-") as tmp:
        built = _render(Path(tmp), quick, jobs, scheduler, replacing=out_dir)
        (out_dir / "figures").mkdir(parents=True, exist_ok=True)
        written = []
        for path in built:
            target = out_dir / path.relative_to(tmp)
            write_atomic(target, functools.partial(shutil.copyfile, path))
            written.append(target)
    stray = sorted(set((out_dir / "figures").iterdir()) - set(written))
    for p in stray:
        print(f"note: {p} is not part of this build", file=sys.stderr)
    return written


def check(quick: bool = False, committed_dir: Path | None = None, jobs: int = 1,
          scheduler: str | None = None) -> list[str]:
    """Rebuild into a temporary directory; return the files of ``committed_dir`` that differ
    from the rebuild, are missing, or are not part of it (stray files in ``figures/``)."""
    committed_dir = default_out_dir() if committed_dir is None else committed_dir
    kind = build_kind(committed_dir)
    if kind is None:
        raise InputError(f"no report in {str(committed_dir)!r} (derivation.md is missing)")
    wanted = "quick" if quick else "full"
    if kind not in (wanted, "unknown"):
        raise InputError(f"{str(committed_dir)!r} holds a {kind} build; --check "
                         f"{'--quick ' if quick else ''}compares a {wanted} build (build one "
                         f"with 'swarmstab report {'--quick ' if quick else ''}--out DIR')")
    with tempfile.TemporaryDirectory() as tmp:
        written = _render(Path(tmp), quick, jobs, scheduler)
        rel = {p.relative_to(tmp) for p in written}
        diffs = []
        for r in sorted(rel):
            committed = committed_dir / r
            if not committed.exists() or not filecmp.cmp(Path(tmp) / r, committed,
                                                         shallow=False):
                diffs.append(str(r))
        fig_dir = committed_dir / "figures"
        if fig_dir.is_dir():
            diffs += [f"{p.relative_to(committed_dir)} (not part of the build)"
                      for p in sorted(fig_dir.iterdir()) if p.relative_to(committed_dir)
                      not in rel]
        return diffs


__all__ = ["build", "build_kind", "check", "default_out_dir"]
