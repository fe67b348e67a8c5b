"""The readings audit: under which readings, if any, does the simulator reproduce section 5?

Every factor of :mod:`swarmstab.validation.readings_factors` (the paper's ambiguous items, its
unstated parameters, two dispersion variants) is screened in a two-level Plackett-Burman design
folded over to resolution IV (main effects clear of two-factor interactions); the factors with
the largest effects are refined in a full factorial around today's readings, and the levels
beyond the second are tried one at a time. Each configuration is scored on the whole of
section 5 (:func:`score_configuration`): Table 1 (33 cells), Table 2 by both readings of its
D_min, the prose claims, the within-group D_min and the paper's showcase encounters, with the
same Monte Carlo (20 seeds a cell) as ``swarmstab reproduce``.

Scores are fractions of items that agree with the paper (the within-group D_min in m). A
factor's effect is the mean score at its second level minus at its first over the screen;
its 95 % margin is Lenth's (:func:`swarmstab.validation.designs.lenth_margin`). Every fraction
also carries a Wilson interval over its items.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from swarmstab.derivations.errors import InputError
from swarmstab.validation import designs, reproduce
from swarmstab.validation.census import wilson
from swarmstab.validation.readings_factors import BY_NAME, FACTORS, Factor, check_levels, describe
from swarmstab.validation.runner import Row, Task, run_tasks

#: Scores of a configuration: (key, what it is, unit).
SCORES = (
    ("table1_agree", "Table 1 cells agreeing", "fraction"),
    ("table2_agree", "Table 2 cells agreeing, D_min within a group (the paper's)", "fraction"),
    ("table2_agree_between", "Table 2 cells agreeing, D_min between groups", "fraction"),
    ("claims_hold", "prose claims that hold", "fraction"),
    ("showcase_agree", "showcase encounters as the paper describes them", "fraction"),
    ("d_min_within", "median D_min within a group (GCA, no noise)", "m"),
    ("agreement", "all items agreeing (Table 1, Table 2 by the paper's D_min, claims, "
                  "showcase)", "fraction"),
)
SCORE_KEYS = tuple(k for k, _, _ in SCORES)
#: Most factors refined in the full factorial of the second stage.
MAX_REFINED = 4
#: Default budgets (configurations evaluated, the nominal one included).
BUDGET, QUICK_BUDGET = 64, 24
#: The encounters scored as the paper's showcases (the cohesion circle is section 4's).
SHOWCASE = tuple(c for c in reproduce.trajectory_cases() if "cohesion" not in c)


@dataclass(frozen=True)
class AuditSize:
    """How much of section 5 one configuration is scored on."""

    seeds: int
    horizon: float
    z_offsets: tuple[float, ...]
    sigmas: tuple[float, ...]
    fig14_w_c: tuple[float, ...]
    fig14_w_h: tuple[float, ...]
    showcase: tuple[str, ...]


FULL = AuditSize(seeds=20, horizon=160.0, z_offsets=tuple(5.0 * i for i in range(11)),
                 sigmas=(0.0, 10.0, 20.0, 30.0, 40.0),
                 fig14_w_c=(0.1, 0.2, 0.3, 0.4, 0.6, 0.8, 1.0), fig14_w_h=(0.3, 0.7),
                 showcase=SHOWCASE)
QUICK = AuditSize(seeds=3, horizon=110.0, z_offsets=(0.0, 25.0, 50.0), sigmas=(0.0, 40.0),
                  fig14_w_c=(0.2, 0.6), fig14_w_h=(), showcase=SHOWCASE[:3])


def config_key(levels: dict[str, int]) -> str:
    """A configuration's name: its changes from today's readings, or ``nominal``."""
    changes = [f"{n}={BY_NAME[n].levels[v]}" for n, v in sorted(levels.items()) if v]
    return ",".join(changes) if changes else "nominal"


def score_configuration(levels: dict[str, int], quick: bool = False) -> list[Row]:
    """Score one configuration on section 5; one row with every score and every item."""
    levels = {n: v for n, v in check_levels(levels).items() if v}
    size = QUICK if quick else FULL
    n, T = size.seeds, size.horizon
    t1 = [r for z in size.z_offsets for s in (1, 2, 3)
          for r in reproduce.table1_cell(z, s, n, T, readings=levels)]
    t2 = [r for m in ("GCA", "ICA") for g in size.sigmas
          for r in reproduce.table2_cell(m, g, n, T, readings=levels)]
    sr = [r for m, rho in (("ICA", 300.0), ("GCA", 150.0))
          for r in reproduce.sensor_range_cell(m, rho, n, T, readings=levels)]
    f14 = [r for c in size.fig14_w_c
           for r in reproduce.fig14_point(c, 0.5, 0.5, n, 2 * T, readings=levels)]
    f14 += [r for h in size.fig14_w_h
            for r in reproduce.fig14_point(reproduce.HOMING_W_C, 0.5, h, n, 2 * T,
                                           readings=levels)]
    claims = reproduce.claims_summary({"table2": t2, "sensor-range": sr, "fig14": f14})
    shows = [r for case in size.showcase for r in reproduce.encounter_case(case, levels)]
    # each item True (agrees), False (differs) or None (inconclusive: an interval straddles
    # its threshold); only True counts as agreement
    items: dict[str, bool | None] = {}
    items.update({f"table1 Z_D={r['z_offset']:g} scheme {r['scheme']}": r["agree"]
                  for r in t1})
    items.update({f"table2 {r['method']} sigma={r['sigma']:g}": r["agree_within"]
                  for r in t2})
    items.update({f"claim {c['claim']}": c["holds"] for c in claims})
    items.update({f"figure {r['case']}": r["agree"] for r in shows})
    gca0 = [r for r in t2 if r["method"] == "GCA" and r["sigma"] == 0.0]

    def frac(flags: Sequence[bool | None]) -> float:
        return sum(f is True for f in flags) / len(flags) if flags else math.nan

    row: Row = {
        "config": config_key(levels), "levels": {f.name: levels.get(f.name, 0) for f in FACTORS},
        "changes": describe(levels),
        "table1_agree": frac([r["agree"] for r in t1]),
        "table2_agree": frac([r["agree_within"] for r in t2]),
        "table2_agree_between": frac([r["agree"] for r in t2]),
        "claims_hold": frac([c["holds"] for c in claims]),
        "showcase_agree": frac([r["agree"] for r in shows]),
        "d_min_within": gca0[0]["median_d_min_within"] if gca0 else None,
        "agreement": frac(list(items.values())),
        "agree_count": sum(v is True for v in items.values()),
        "inconclusive_count": sum(v is None for v in items.values()),
        "items_count": len(items), "items": items,
        "table1": [{k: r[k] for k in ("z_offset", "scheme", "ours", "paper", "agree",
                                       "fraction_paper_outcome", "ci_low_paper_outcome",
                                       "ci_high_paper_outcome")} for r in t1],
        "table2": [{k: r[k] for k in ("method", "sigma", "paper", "ours_within", "agree_within",
                                       "success_fraction_within", "ci_low_within",
                                       "ci_high_within", "ours", "agree", "success_fraction",
                                       "ci_low", "ci_high", "median_d_min_within")}
                   for r in t2],
        "claims": [{k: c[k] for k in ("claim", "measured", "holds")} for c in claims],
        "showcase": [{k: r[k] for k in ("case", "expected", "ours", "agree", "agree_outcome",
                                         "collisions_within", "d_min_within")}
                     for r in shows],
        "seeds": n, "horizon": T,
    }
    return [row]


# --- the design -----------------------------------------------------------------------------
def screen_design(k: int, budget: int) -> tuple[np.ndarray, str]:
    """The screen for ``k`` factors within ``budget`` configurations (one kept for the
    nominal): the folded Plackett-Burman design (resolution IV) if it fits, else the design
    itself (resolution III)."""
    pb = designs.plackett_burman(k)
    if 2 * len(pb) + 1 <= budget:
        return designs.fold_over(pb), "IV"
    if len(pb) + 1 <= budget:
        return pb, "III"
    raise InputError(f"--budget {budget} is too small to screen {k} factors: at least "
                     f"{len(pb) + 1} configurations (a {len(pb)}-run Plackett-Burman design and "
                     f"the nominal one); {2 * len(pb) + 1} for resolution IV")


def _levels_of(signs: Sequence[int], factors: Sequence[Factor]) -> dict[str, int]:
    return {f.name: 1 for f, s in zip(factors, signs, strict=True) if s > 0}


def _effects(design: np.ndarray, rows: list[Row], factors: Sequence[Factor]) -> list[Row]:
    """One row per factor: its effect on every score with Lenth's 95 % interval."""
    out: list[Row] = [{"factor": f.name, "kind": f.kind, "text": f.text,
                       "levels": [str(v) for v in f.levels], "screened_levels":
                       [str(f.levels[0]), str(f.levels[1])]} for f in factors]
    for key in SCORE_KEYS:
        y = np.array([np.nan if r[key] is None else float(r[key]) for r in rows])
        if not np.all(np.isfinite(y)):
            for o in out:
                o[key] = None
            continue
        eff = designs.contrasts(design, y)
        pse, margin = designs.lenth_margin(eff)
        for o, e in zip(out, eff, strict=True):
            o[key] = {"effect": float(e), "ci_low": float(e - margin),
                      "ci_high": float(e + margin), "pse": pse,
                      "active": bool(abs(e) > margin)}
    out.sort(key=lambda o: -abs(o["agreement"]["effect"]) if o["agreement"] else 0.0)
    return out


def _refine_plan(effects: list[Row], room: int, factors: Sequence[Factor]
                 ) -> tuple[list[str], list[dict[str, int]], list[dict[str, int]]]:
    """Second stage within ``room`` configurations: the full factorial (around today's
    readings) of the factors with the largest effects on the agreement, and each level beyond
    the second one at a time."""
    extras = [{f.name: lv} for f in factors for lv in range(2, len(f.levels))]
    extras = extras[:max(room - 1, 0)]
    room -= len(extras)
    m = 0
    while m < min(MAX_REFINED, len(factors)) and 2 ** (m + 1) - 1 <= room:
        m += 1
    top = [e["factor"] for e in effects[:m]]
    grid = [{name: 1 for name, s in zip(top, signs, strict=True) if s > 0}
            for signs in designs.full_factorial(m)] if m else []
    return top, grid, extras


def _refinement(top: list[str], by_key: dict[str, Row]) -> list[Row]:
    """Main effects and two-factor interactions of the full factorial on ``top``."""
    if not top:
        return []
    X = designs.full_factorial(len(top))
    rows = [by_key[config_key(_levels_of(s, [BY_NAME[n] for n in top]))] for s in X]
    out = []
    cols: dict[tuple[str, ...], np.ndarray] = {(n,): X[:, i] for i, n in enumerate(top)}
    cols.update({(top[i], top[j]): c for (i, j), c in designs.interaction_columns(X).items()})
    for names, c in cols.items():
        entry: Row = {"term": " x ".join(names)}
        for key in ("table1_agree", "table2_agree", "claims_hold", "agreement"):
            y = np.array([float(r[key]) for r in rows])
            entry[key] = float(designs.contrasts(c[:, None], y)[0])
        out.append(entry)
    return out


def _summary(row: Row) -> Row:
    keep = ("config", "changes", "levels", *SCORE_KEYS, "agree_count", "items_count")
    out = {k: row[k] for k in keep}
    lo, hi = wilson(int(row["agree_count"]), int(row["items_count"]))
    out["agreement_ci"] = [lo, hi]
    for key, items in (("table1_agree", "table1"), ("table2_agree", "table2"),
                       ("table2_agree_between", "table2"), ("claims_hold", "claims"),
                       ("showcase_agree", "showcase")):
        n = len(row[items])
        hits = round(float(row[key]) * n) if n else 0
        out[f"{key}_ci"] = list(wilson(hits, n))
    return out


def _verdicts(rows: list[Row]) -> list[Row]:
    """Per item: reproduced under today's readings; under readings X (the configuration that
    reproduces it with the fewest changes, then the highest agreement); depends on unstated
    parameter(s) Y (that configuration changes only unstated ones); or not reproducible under
    any reading tried."""
    nominal = next(r for r in rows if r["config"] == "nominal")
    out = []
    for item in nominal["items"]:
        hits = [r for r in rows if r["items"].get(item)]
        entry: Row = {"item": item, "nominal": bool(nominal["items"][item]),
                      "reproduced_by": len(hits), "configurations": len(rows)}
        if nominal["items"][item]:
            entry.update(verdict="reproduced under today's readings", under=[])
        elif not hits:
            entry.update(verdict="not reproducible under any reading tried", under=None)
        else:
            simplest = min(hits, key=lambda r: (len(r["changes"]), -r["agreement"]))
            kinds = {BY_NAME[n].kind for n, v in simplest["levels"].items() if v}
            what = ", ".join(simplest["changes"])
            verdict = (f"depends on unstated parameter(s): {what}" if kinds == {"unstated"}
                       else f"reproduced under readings: {what}")
            entry.update(verdict=verdict, under=simplest["changes"])
        out.append(entry)
    return out


def run_audit(budget: int | None = None, quick: bool = False, out: Path | None = None,
              jobs: int = 1, factors: Sequence[str] | None = None, progress: bool | None = None,
              client: Any = None, scheduler: str | None = None) -> dict[str, Any]:
    """Screen, refine and judge; returns the audit's JSON document.

    ``budget`` caps the configurations evaluated (nominal included; default
    :data:`BUDGET`, :data:`QUICK_BUDGET` with ``quick``); ``factors`` restricts the screen to
    some factors (the others stay at today's level). Each stage runs on the runner
    (``readings-screen``, ``readings-refine`` journals in ``out``): resumable, parallel, and on
    a Dask cluster with ``client`` or ``scheduler``.
    """
    budget = budget if budget is not None else (QUICK_BUDGET if quick else BUDGET)
    chosen = list(FACTORS) if not factors else [BY_NAME[n] if n in BY_NAME else _unknown(n)
                                                for n in factors]
    if len({f.name for f in chosen}) != len(chosen):
        raise InputError(f"--factors names a factor twice: {','.join(factors or [])}")
    design, resolution = screen_design(len(chosen), budget)
    screen = [_levels_of(s, chosen) for s in design]
    configs: list[dict[str, int]] = [{}] + [lv for lv in screen if lv]  # nominal may be one

    def tasks(levels_list: list[dict[str, int]]) -> list[Task]:
        return [Task(config_key(lv), score_configuration, {"levels": lv, "quick": quick})
                for lv in levels_list]

    rows = run_tasks("readings-screen", tasks(configs), out, jobs=jobs, progress=progress,
                     client=client, scheduler=scheduler)
    by_key = {r["config"]: r for r in rows}
    effects = _effects(design, [by_key[config_key(lv)] for lv in screen], chosen)
    top, grid, extras = _refine_plan(effects, budget - len(configs), chosen)
    second = []
    for lv in grid + extras:
        if config_key(lv) not in by_key and lv not in second:
            second.append(lv)
    if second:
        for r in run_tasks("readings-refine", tasks(second), out, jobs=jobs,
                           progress=progress, client=client, scheduler=scheduler):
            by_key[r["config"]] = r
    every = list(by_key.values())
    best = max(every, key=lambda r: (r["agreement"], r["table1_agree"], -len(r["changes"])))
    return {
        "design": {"screen": "Plackett-Burman" + (" folded over" if resolution == "IV" else ""),
                   "resolution": resolution, "screen_runs": len(screen),
                   "factors": [f.name for f in chosen], "refined": top,
                   "one_at_a_time": [config_key(lv) for lv in extras],
                   "configurations": len(every), "budget": budget,
                   "seeds": rows[0]["seeds"], "horizon": rows[0]["horizon"], "quick": quick},
        "scores": [{"score": k, "text": t, "unit": u} for k, t, u in SCORES],
        "factors": effects,
        "refinement": _refinement(top, by_key),
        "nominal": _summary(by_key["nominal"]),
        "best": _summary(best),
        "nominal_items": by_key["nominal"]["items"],
        "best_items": best["items"],
        "verdicts": _verdicts(every),
        "configurations": [_summary(r) for r in every],
        "nominal_detail": {k: by_key["nominal"][k] for k in ("table1", "table2", "claims",
                                                             "showcase")},
        "best_detail": {k: best[k] for k in ("table1", "table2", "claims", "showcase")},
    }


#: The factors of the quick report's audit (a smoke-sized screen).
QUICK_REPORT_FACTORS = ("eq22", "azimuth", "k")


def audit_rows(budget: int, quick: bool, factors: Sequence[str] | None = None, *,
               jobs: int = 1, scheduler: str | None = None, out: Path | None = None
               ) -> list[Row]:
    """:func:`run_audit` as the one row of a report experiment (the report's cache calls it
    with its own ``jobs``, ``scheduler`` and journal directory)."""
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
    return [run_audit(budget=budget, quick=quick, factors=factors, jobs=jobs,
                      scheduler=scheduler, out=out)]




def _unknown(name: str) -> Factor:
    raise InputError(f"--factors: unknown factor {name!r}; factors: {', '.join(BY_NAME)}")
