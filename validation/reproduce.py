"""Reproductions of the paper's section 5: Table 1, Table 2, Figure 14 and the sensor-range
claims, each as a Monte Carlo over seeds (one vectorised batch per cell) next to the paper.

Parameters the paper leaves unstated are those of the presets
(:mod:`swarmstab.stability.scenario`): gain k = 2, groups of 4 (chosen by the readings audit,
:mod:`swarmstab.validation.readings`), initial spread 150 m, collision radius 10 m, the
cohesion-enhancement boundary 200 m / 100 m; the structure radius of the C/CA/GCA criterion is
300 m. The
``sensitivity`` task reruns Table 1 cells over k, group size, structure radius and the
boundary read from H_min / V_min (600 m / 300 m).
"""

from __future__ import annotations

import itertools
from dataclasses import replace
from typing import Any

import numpy as np

from swarmstab.stability.scenario import GROUP_SIZE, PRESETS, Scenario, Weights
from swarmstab.stability.simulate import SimulationResult, simulate
from swarmstab.validation import paper_data
from swarmstab.validation.census import majority, wilson
from swarmstab.validation.outcomes import (
    D_SAFE,
    STRUCTURE_RADIUS,
    min_within_groups,
    table1_outcomes,
    table2_success,
)
from swarmstab.validation.readings_factors import configure
from swarmstab.validation.readings_factors import structure_radius as configured_radius
from swarmstab.validation.runner import Row, Task

#: A configuration of the readings audit (:mod:`swarmstab.validation.readings_factors`):
#: factor name -> level; ``None`` is today's readings.
Levels = dict[str, int] | None

SCHEMES = {1: "basic", 2: "cohesion-enhancement", 3: "conflict-free"}
#: w_c of the flock-size curve against w_h that judges the claim of Figure 14(b).
HOMING_W_C = 0.3
CLASSES = ("C", "CA", "GCA")


def _fractions(labels: list[str], classes: tuple[str, ...]) -> dict[str, float]:
    return {c: labels.count(c) / len(labels) for c in classes}


def table1_cell(z_offset: float, scheme: int, seeds: int, horizon: float, k: float = 2.0,
                size: int = GROUP_SIZE, structure_radius: float = STRUCTURE_RADIUS,
                boundary: tuple[float, float] | None = None, readings: Levels = None,
                backend: str = "auto") -> list[Row]:
    """One cell of Table 1: ``seeds`` runs of ``gca-3d`` at Z_D = ``z_offset`` (on
    ``backend``, :func:`~swarmstab.stability.simulate.simulate`'s).

    ``ours`` is the most frequent class over the seeds; a tie goes to the worse outcome
    (C before CA before GCA). ``agree`` is judged on the interval of the paper's class: ``True``
    when its 95 % interval lies above one half (most runs end as the paper says), ``False``
    when it lies below, ``None`` (inconclusive) when it straddles one half. Every class carries
    its fraction and interval (``fraction_C``, ``ci_low_C``, ``ci_high_C``, ...).
    ``boundary`` overrides the cohesion-enhancement boundary ``(horizontal, vertical)``;
    ``readings`` applies a configuration of the readings audit (its structure radius, if it
    sets one, replaces ``structure_radius``).
    """
    base = PRESETS["gca-3d"]
    bh, bv = boundary if boundary is not None else (base.boundary_h, base.boundary_v)
    sc = replace(base, z_offset=z_offset, scheme=SCHEMES[scheme], horizon=horizon, k=k,
                 groups=tuple(replace(g, size=size) for g in base.groups), boundary_h=bh,
                 boundary_v=bv)
    sc = configure(sc, readings)
    if readings and readings.get("structure_radius"):
        structure_radius = configured_radius(readings)
    result = simulate(sc, seeds=list(range(seeds)), backend=backend)
    labels = table1_outcomes(result, structure_radius)
    frac = _fractions(labels, CLASSES)
    ours = max(CLASSES, key=lambda c: (frac[c], -CLASSES.index(c)))
    paper = paper_data.table1()[(float(z_offset), scheme)]
    lo, hi = wilson(labels.count(paper), seeds)
    intervals = {f"ci_{side}_{c}": bound for c in CLASSES
                 for side, bound in zip(("low", "high"), wilson(labels.count(c), seeds),
                                        strict=True)}
    return [{"z_offset": z_offset, "scheme": scheme, "scheme_name": SCHEMES[scheme],
             "ours": ours, "paper": paper, "agree": majority(lo, hi),
             "fraction_C": frac["C"], "fraction_CA": frac["CA"], "fraction_GCA": frac["GCA"],
             **intervals,
             "fraction_paper_outcome": labels.count(paper) / seeds,
             "ci_low_paper_outcome": lo, "ci_high_paper_outcome": hi,
             "seeds": seeds, "first_seed": 0, "horizon": horizon, "gain": sc.k,
             "group_size": sc.groups[0].size, "structure_radius": structure_radius,
             "boundary_h": sc.boundary_h, "boundary_v": sc.boundary_v}]


def table2_cell(method: str, sigma: float, seeds: int, horizon: float,
                readings: Levels = None, backend: str = "auto") -> list[Row]:
    """One cell of Table 2: GCA (``gca-3d``) or ICA (``ica-3d``) at noise ``sigma``, judged by
    both readings of its D_min (:func:`~swarmstab.validation.outcomes.table2_success`): the
    paper's, the smallest distance between two UAVs of one group (``*_within``), and the
    smallest distance between UAVs of different groups (the columns without a suffix).

    ``ours`` is ``Yes`` when the 95 % interval of the success fraction lies above one half,
    ``No`` when it lies below, ``inconclusive`` when it straddles one half; ``agree`` is then
    ``None``."""
    sc = configure(replace(PRESETS["gca-3d" if method == "GCA" else "ica-3d"], sigma=sigma,
                           horizon=horizon), readings)
    result = simulate(sc, seeds=list(range(seeds)), backend=backend)
    within = min_within_groups(result)
    paper = paper_data.table2()[(method, float(sigma))]
    row: Row = {"method": method, "sigma": sigma}
    for suffix, d_min in (("", result.min_separation_between), ("_within", within)):
        ok = [table2_success(float(d_min[b]), result.series["c_max"][b], sc.rho)
              for b in range(seeds)]
        lo, hi = wilson(sum(ok), seeds)
        ours = majority(lo, hi)
        row.update({f"success_fraction{suffix}": sum(ok) / seeds, f"ci_low{suffix}": lo,
                    f"ci_high{suffix}": hi,
                    f"ours{suffix}": {True: "Yes", False: "No", None: "inconclusive"}[ours],
                    f"agree{suffix}": None if ours is None else ours == paper})
    fin = within[np.isfinite(within)]
    row.update({"paper": "Yes" if paper else "No", "collision_free_fraction":
                float(np.mean(result.collisions_between == 0)),
                "median_min_between": float(np.median(result.min_separation_between)),
                "median_d_min_within": float(np.median(fin)) if fin.size else None,
                "seeds": seeds, "first_seed": 0, "horizon": horizon})
    return [row]


def fig14_point(w_c: float, w_d: float, w_h: float, seeds: int, horizon: float,
                readings: Levels = None) -> list[Row]:
    """Flock size (mean distance to the centroid, averaged over the second half of the run)
    of one group of the section 5.2 setting without aliens: its mean and standard deviation
    over the seeds, and every seed's value (``flock_sizes``, in seed order), since the
    distribution can be bimodal (a flock that holds together, or one that splits)."""
    base = configure(PRESETS["gca-3d"], readings)
    sc = replace(base, avoidance="none", groups=(base.groups[0],), horizon=horizon,
                 weights=Weights(w_c=w_c, w_d=w_d, w_h=w_h, w_f=base.weights.w_f, w_a=0.0))
    result = simulate(sc, seeds=list(range(seeds)))
    half = result.times >= horizon / 2
    size = result.series["flock_size"][:, half, 0].mean(axis=1)
    return [{"w_c": w_c, "w_d": w_d, "w_h": w_h, "flock_size": float(size.mean()),
             "flock_size_std": float(size.std()),
             "flock_sizes": [float(v) for v in size], "c_max": float(
                 result.series["c_max"][:, half, 0].max(axis=1).mean()),
             "seeds": seeds, "first_seed": 0, "horizon": horizon}]


def sensor_range_cell(method: str, rho: float, seeds: int, horizon: float,
                      readings: Levels = None) -> list[Row]:
    """Success (Table 1 class GCA for GCA with Scheme 3; no between-group collision for ICA)
    against the decision sensor range rho."""
    if method == "GCA":
        sc: Scenario = replace(PRESETS["gca-3d"], scheme="conflict-free", rho=rho,
                               z_offset=20.0, horizon=horizon)
    else:
        sc = replace(PRESETS["ica-3d"], rho=rho, horizon=horizon)
    sc = configure(sc, readings)
    result = simulate(sc, seeds=list(range(seeds)))
    if method == "GCA":
        ok = [o == "GCA" for o in table1_outcomes(result, configured_radius(readings))]
    else:
        ok = [bool(c == 0) for c in result.collisions_between]
    lo, hi = wilson(sum(ok), seeds)
    s: list[dict[str, Any]] = [result.summary(b) for b in range(seeds)]
    return [{"method": method, "rho": rho, "success_fraction": sum(ok) / seeds, "ci_low": lo,
             "ci_high": hi, "mean_heading_deviation_deg": float(np.mean(
                 [max(x["heading_deviation_max_deg"]) for x in s])),
             "mean_pitch_deviation_deg": float(np.mean(
                 [max(x["pitch_deviation_max_deg"]) for x in s])),
             "seeds": seeds, "first_seed": 0, "horizon": horizon}]


def tasks(name: str, quick: bool = False, seeds: int | None = None) -> list[Task]:
    """The tasks of one reproduction (``table1``, ``table2``, ``fig14``, ``sensor-range``,
    ``sensitivity``)."""
    n = seeds or (3 if quick else 20)
    horizon = 110.0 if quick else 160.0
    if name == "table1":
        zs = [0.0, 25.0, 50.0] if quick else [5.0 * i for i in range(11)]
        return [Task(f"z={z:g},scheme={s},seeds={n}", table1_cell,
                     dict(z_offset=z, scheme=s, seeds=n, horizon=horizon))
                for z in zs for s in (1, 2, 3)]
    if name == "table2":
        sig = [0.0, 40.0] if quick else [0.0, 10.0, 20.0, 30.0, 40.0]
        return [Task(f"{m},sigma={g:g},seeds={n}", table2_cell,
                     dict(method=m, sigma=g, seeds=n, horizon=horizon))
                for m in ("GCA", "ICA") for g in sig]
    if name == "fig14":
        wcs = [0.2, 0.6] if quick else [0.1, 0.2, 0.3, 0.4, 0.6, 0.8, 1.0]
        grid = [(c, d, 0.5) for d in ((0.5,) if quick else (0.3, 0.5, 0.7)) for c in wcs]
        grid += [] if quick else [(c, 0.5, h) for h in (0.3, 0.7) for c in wcs]
        return [Task(f"w_c={c:g},w_d={d:g},w_h={h:g},seeds={n}", fig14_point,
                     dict(w_c=c, w_d=d, w_h=h, seeds=n, horizon=2 * horizon))
                for c, d, h in grid]
    if name == "sensor-range":
        rhos = [150.0, 600.0] if quick else [150.0, 200.0, 300.0, 400.0, 500.0, 600.0]
        return [Task(f"{m},rho={r:g},seeds={n}", sensor_range_cell,
                     dict(method=m, rho=r, seeds=n, horizon=horizon))
                for m in ("GCA", "ICA") for r in rhos]
    if name == "sensitivity":
        zs = [25.0] if quick else [0.0, 25.0, 50.0]
        variants: list[dict[str, Any]] = [dict(k=1.0), dict(k=4.0), dict(size=6), dict(size=8),
                    dict(structure_radius=200.0), dict(structure_radius=450.0),
                    dict(boundary=(600.0, 300.0))]  # H_min, V_min read as the boundary
        if quick:
            variants = variants[:1]
        return [Task(f"z={z:g},scheme={s},{'-'.join(f'{a}={b}' for a, b in v.items())}",
                     table1_cell, dict(z_offset=z, scheme=s, seeds=n, horizon=horizon, **v))
                for v in variants for z in zs for s in (1, 2, 3)]
    if name == "encounters":
        cases = list(trajectory_cases())
        return [Task(case, encounter_case, {"case": case}) for case in
                (cases[:3] if quick else cases)]
    raise ValueError(name)


def trajectory_cases() -> dict[str, Scenario]:
    """The trajectory figures and the scenario each one shows."""
    g3, i3 = PRESETS["gca-3d"], PRESETS["ica-3d"]
    return {
        "fig05_gca_2d_head_on": PRESETS["gca-2d-head-on"],
        "fig07_gca_2d_crossing": PRESETS["gca-2d-crossing"],
        "fig09a_ica_2d_case1": PRESETS["ica-2d-case1"],
        "fig09b_ica_2d_case2": PRESETS["ica-2d-case2"],
        "fig12_cohesion_3d_circle": PRESETS["cohesion-3d-circle"],
        "fig15a_scheme1_zd50": replace(g3, z_offset=50.0),
        "fig15b_scheme1_zd25": replace(g3, z_offset=25.0),
        "fig16a_scheme2_zd25": replace(g3, z_offset=25.0, scheme="cohesion-enhancement"),
        "fig16b_scheme2_zd20": replace(g3, z_offset=20.0, scheme="cohesion-enhancement"),
        "fig17a_scheme3_rho600": replace(g3, z_offset=20.0, scheme="conflict-free"),
        "fig17b_scheme3_rho300": replace(g3, z_offset=20.0, scheme="conflict-free", rho=300.0,
                                         d_min=50.0),
        "fig18a_scheme3_rho150": replace(g3, z_offset=20.0, scheme="conflict-free", rho=150.0,
                                         d_min=50.0),
        "fig18b_scheme3_yd-80": replace(g3, z_offset=10.0, scheme="conflict-free",
                                        y_offset=-80.0),
        "fig20a_ica_zd15": replace(i3, z_offset=15.0),
        "fig20b_ica_zd0": replace(i3, z_offset=0.0),
        "fig21a_ica_rho400": replace(i3, rho=400.0),
        "fig21b_ica_rho300": replace(i3, rho=300.0),
    }


def encounter_case(case: str, readings: Levels = None) -> list[Row]:
    """One of the paper's trajectory figures, simulated with the scenario's own seed, and our
    outcome against the one its prose states (:func:`paper_data.figures`).

    Outcomes: the Table 1 classes C / CA / GCA for the GCA figures; ``avoided`` (no pair of
    different groups within the collision radius) or ``not avoided`` for the ICA figures; the
    settled-state class of the radius validation for the cohesion figure. ``agree_outcome``
    compares the outcome alone; ``agree`` also asks for no collision within a group (pairs of
    one group within the collision radius), which the paper claims for every figure ("a non-zero
    D_min ensures no collision within the group").
    """
    from swarmstab.validation.radius import classify

    sc = configure(trajectory_cases()[case], readings)
    paper = paper_data.figures()[case]
    result = simulate(sc)
    s = result.summary(0)
    if sc.avoidance == "none":
        window = result.states[0][result.times >= 0.8 * sc.horizon]
        ours = classify(window)[0]
    elif paper["expected"] in ("avoided", "not avoided"):
        ours = "avoided" if result.collisions_between[0] == 0 else "not avoided"
    else:
        ours = table1_outcomes(result, configured_radius(readings))[0]
    within = [v for v in s["d_min_within"] if v is not None]
    return [{"case": case, "figure": paper["figure"], "expected": paper["expected"],
             "ours": ours, "agree_outcome": ours == paper["expected"],
             "agree": ours == paper["expected"] and s["collisions_within"] == 0,
             "d_min_within": min(within) if within else None,
             "d_min_between": s["d_min_between"],
             "closest_between": s["min_separation_between"], "c_max": max(s["c_max"]),
             "collisions_within": s["collisions_within"],
             "collisions_between": s["collisions_between"], "seed": sc.seed,
             "horizon": sc.horizon, "scenario": sc.name, "track": track(result)}]


def _finite_or_none(a: np.ndarray) -> list:
    """``a`` as nested lists, with ``None`` where it is not finite (no pair within a group of
    one, or no second group)."""
    if a.ndim == 0:
        return None if not np.isfinite(a) else float(a)  # type: ignore[return-value]
    return [_finite_or_none(v) for v in a]


def track(result: SimulationResult, run: int = 0) -> dict[str, Any]:
    """What a trajectory figure draws of one run, as plain lists (the report draws from the
    stored row and simulates nothing): ``times`` (s); ``positions`` (m, frame x UAV x
    coordinate, to the centimetre); the final ``heading`` and ``pitch`` (rad) of each UAV; its
    ``group`` indices; the per-group ``c_max`` and ``d_min_within`` and the ``d_min_between``
    series (m, frame-major)."""
    S = result.states[run]
    series = {name: _finite_or_none(np.round(result.series[name][run], 3))
              for name in ("c_max", "d_min_within", "d_min_between")}
    return {"times": result.times.tolist(),
            "positions": np.round(S[:, :, :result.scenario.dims], 2).tolist(),
            "heading": np.round(S[-1, :, 3], 5).tolist(),
            "pitch": np.round(S[-1, :, 4], 5).tolist(),
            "group": result.group.tolist(), **series}


NAMES = ("table1", "table2", "fig14", "sensor-range", "sensitivity", "encounters")

#: Columns of the curve experiments as text: (header with unit, row key).
TEXT_COLUMNS = {
    "fig14": (("w_c", "w_c"), ("w_d", "w_d"), ("w_h", "w_h"), ("flock size (m)", "flock_size"),
              ("std (m)", "flock_size_std"), ("C_max (m)", "c_max"), ("seeds", "seeds")),
    "sensor-range": (("method", "method"), ("rho (m)", "rho"),
                     ("success fraction", "success_fraction"), ("95% CI low", "ci_low"),
                     ("95% CI high", "ci_high"),
                     ("mean max heading dev. (deg)", "mean_heading_deviation_deg"),
                     ("seeds", "seeds")),
    "encounters": (("figure", "figure"), ("paper", "expected"), ("ours", "ours"),
                   ("D_min within (m)", "d_min_within"), ("D_min between (m)", "d_min_between"),
                   ("C_max (m)", "c_max"), ("collisions between", "collisions_between")),
    "sensitivity": (("Z_D (m)", "z_offset"), ("scheme", "scheme"), ("k", "gain"),
                    ("group size", "group_size"), ("structure radius (m)", "structure_radius"),
                    ("boundary_h (m)", "boundary_h"), ("ours", "ours"), ("paper", "paper"),
                    ("fraction C", "fraction_C"), ("fraction CA", "fraction_CA"),
                    ("fraction GCA", "fraction_GCA")),
}


def side_by_side(name: str, rows: list[Row]) -> str:
    """A Markdown table of ours against the paper for ``table1`` / ``table2``."""
    if name == "table1":
        lines = ["| Z_D (m) | scheme | ours | paper | agree | fractions C / CA / GCA |",
                 "|---|---|---|---|---|---|"]
        for r in rows:
            lines.append(f"| {r['z_offset']:g} | {r['scheme']} | {r['ours']} | {r['paper']} | "
                         f"{'yes' if r['agree'] else 'no'} | {r['fraction_C']:.2f} / "
                         f"{r['fraction_CA']:.2f} / {r['fraction_GCA']:.2f} |")
    else:
        lines = ["| method | sigma (m) | paper | D_min within a group: success [95% CI] | ours "
                 "| agree | D_min between groups: success [95% CI] | ours | agree |",
                 "|---|---|---|---|---|---|---|---|---|"]
        for r in rows:
            lines.append(f"| {r['method']} | {r['sigma']:g} | {r['paper']} | "
                         f"{r['success_fraction_within']:.2f} [{r['ci_low_within']:.2f}, "
                         f"{r['ci_high_within']:.2f}] | {r['ours_within']} | "
                         f"{'yes' if r['agree_within'] else 'no'} | "
                         f"{r['success_fraction']:.2f} [{r['ci_low']:.2f}, {r['ci_high']:.2f}] "
                         f"| {r['ours']} | {'yes' if r['agree'] else 'no'} |")
    return "\n".join(lines) + "\n"


def _works_up_to(rows: list[Row], claimed: float) -> bool | None:
    """Whether the within-group success of Table 2 rows (sorted by sigma) holds up to
    ``claimed`` and fails beyond it: ``False`` when one row contradicts, ``None`` when no row
    contradicts but some row is inconclusive."""
    wanted = ["Yes" if r["sigma"] <= claimed else "No" for r in rows]
    found = [r["ours_within"] for r in rows]
    if any(f != w and f != "inconclusive" for f, w in zip(found, wanted, strict=True)):
        return False
    return None if "inconclusive" in found else True


def claims_summary(results: dict[str, list[Row]]) -> list[Row]:
    """Which of the prose claims (``validation/data/claims.csv``) hold in our runs.

    Each row: ``claim`` (id), ``source`` (the claim's text and where it is printed),
    ``measured`` and its 95 % interval ``interval`` where one exists, ``criterion`` and
    ``holds``: ``True``, ``False``, or ``None`` (inconclusive) when the claim is judged on a
    fraction whose 95 % interval straddles its threshold.
    """
    claims = paper_data.claims()
    out: list[Row] = []
    sr = results.get("sensor-range", [])

    def success(method: str, rho: float) -> Row | None:
        hit = [r for r in sr if r["method"] == method and r["rho"] == rho]
        return hit[0] if hit else None

    for cid, method, rho, want in (("ica-sensor-range", "ICA", 300.0, False),
                                   ("gca-sensor-range", "GCA", 150.0, True)):
        r = success(method, rho)
        if r is not None:
            f = float(r["success_fraction"])
            decided = majority(r["ci_low"], r["ci_high"])
            out.append({"claim": cid, "source": claims[cid]["source"], "measured": f,
                        "interval": [r["ci_low"], r["ci_high"]], "seeds": r["seeds"],
                        "holds": None if decided is None else decided == want,
                        "criterion": f"success fraction at rho = {rho:g} m "
                        f"{'above' if want else 'below'} 0.5 (its 95 % interval)"})
    t2 = results.get("table2", [])
    for cid, method in (("gca-noise", "GCA"), ("ica-noise", "ICA")):
        rows = sorted((r for r in t2 if r["method"] == method), key=lambda r: r["sigma"])
        if rows:
            limit = max([r["sigma"] for r in rows if r["ours_within"] == "Yes"], default=None)
            between = max([r["sigma"] for r in rows if r["ours"] == "Yes"], default=None)
            out.append({"claim": cid, "source": claims[cid]["source"], "measured": limit,
                        "interval": None, "seeds": rows[0]["seeds"],
                        "holds": _works_up_to(rows, float(claims[cid]["value"])),
                        "criterion": "success (95 % interval above 0.5) up to the claimed sigma "
                        "and failure (below 0.5) beyond it, D_min within a group (the paper's "
                        "definition); inconclusive where an interval straddles 0.5 and none "
                        "contradicts. Largest sigma (m) with success by the between-group "
                        f"D_min: {between}"})
    gca = sorted((r for r in t2 if r["method"] == "GCA"), key=lambda r: r["sigma"])
    if gca:
        above = [r["sigma"] for r in gca if (r["median_d_min_within"] or 0.0) > D_SAFE]
        limit = max(above, default=None)
        out.append({"claim": "gca-noise-dmin", "source": claims["gca-noise-dmin"]["source"],
                    "measured": limit, "interval": None, "seeds": gca[0]["seeds"],
                    "holds": limit is not None and limit >= float(
                        claims["gca-noise-dmin"]["value"]),
                    "criterion": f"largest sigma (m) with the median D_min within a group above "
                    f"{D_SAFE:g} m"})
    f14 = sorted((r for r in results.get("fig14", []) if r["w_d"] == 0.5 and r["w_h"] == 0.5),
                 key=lambda r: r["w_c"])
    if f14:
        best = min(f14, key=lambda r: r["flock_size"])
        out.append({"claim": "fig14-w_c", "source": claims["fig14-w_c"]["source"],
                    "measured": best["w_c"], "interval": None, "seeds": best["seeds"],
                    "holds": 0.2 <= best["w_c"] <= 0.4,
                    "criterion": "w_c of the smallest flock at w_d = w_h = 0.5"})
    if len(f14) >= 3:
        i = f14.index(min(f14, key=lambda r: r["flock_size"]))
        out.append({"claim": "fig14-trend", "source": claims["fig14-trend"]["source"],
                    "measured": f14[i]["w_c"], "interval": None, "seeds": f14[0]["seeds"],
                    "holds": 0 < i < len(f14) - 1,
                    "criterion": "the smallest flock at an interior w_c of the curve at "
                    "w_d = w_h = 0.5 (the size falls, then rises)"})
    homing = {}
    for r in results.get("fig14", []):
        if r["w_d"] == 0.5 and r["w_c"] == HOMING_W_C:
            homing[r["w_h"]] = r["flock_size"]
    if len(homing) >= 3:
        sizes = [homing[h] for h in sorted(homing)]
        out.append({"claim": "fig14-homing", "source": claims["fig14-homing"]["source"],
                    "measured": sizes, "interval": None, "seeds": f14[0]["seeds"] if f14 else None,
                    "holds": all(a < b for a, b in itertools.pairwise(sizes)),
                    "criterion": f"flock size (m) at w_h = {sorted(homing)} (w_c = "
                    f"{HOMING_W_C:g}, w_d = 0.5) increasing"})
    return out
