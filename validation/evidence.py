"""Errata items whose evidence is numerical: built from result rows, in the errata's form.

The derivation's errata (:mod:`swarmstab.derivations.errata`) are exact and need no
simulation; a claim that only a simulation can test gets its item here, from the rows of the
experiments that test it, and the report lists it with the others.
"""

from __future__ import annotations

from swarmstab.derivations import paper
from swarmstab.derivations.errata import ErratumResult
from swarmstab.validation.runner import Row


def settle_erratum(census: list[Row], orbits: list[Row]) -> ErratumResult:
    """The paper's "all UAVs settle on one circle at one altitude" against the census and the
    periodic orbits found from it."""
    def frac(n: int, outcome: str) -> str:
        rows = [r for r in census if r["n"] == n and r["outcome"] == outcome]
        if not rows:
            return "-"
        r = rows[0]
        return f"{r['fraction']:.2f} [{r['ci_low']:.2f}, {r['ci_high']:.2f}]"

    found = [r for r in orbits if r.get("orbit")]
    described = "; ".join(
        f"n = {r['n']} ({r['dims']}D, seed {r['seed']}): period {r['period']:.4g} s, distances "
        f"{r['min_distance']:.3g}-{r['max_distance']:.3g} m, "
        f"{'stable' if r['stable'] else 'unstable'} (largest non-trivial |multiplier| "
        f"{max(abs(complex(*m)) for m in r['multipliers']):.3g})" for r in found)
    ns = sorted({r["n"] for r in census})
    census_text = "; ".join(f"n = {n}: single circle {frac(n, 'single circle')}, limit cycle "
                            f"{frac(n, 'limit cycle')}" for n in ns)
    return ErratumResult(
        equation="section 5.2 circle claim",
        verdict="error" if any(r["stable"] for r in found) else "ambiguous",
        printed=paper.SETTLE_CLAIM.latex,
        derived="the circle is one attractor; stable relative periodic orbits coexist with it",
        consequence="the circle is asymptotically stable (section 4), but not globally "
        "attracting: from random starts a share of swarms settles on a relative periodic orbit "
        "whose shape repeats up to a rotation, a translation and a relabelling, with two UAVs "
        "passing close to each other; all reach one altitude",
        evidence=f"census (fractions with 95 % intervals): {census_text}. Orbits refined by "
        f"Newton shooting: {described}",
    )


def audit_erratum(doc: dict) -> ErratumResult:
    """Section 5's tables and claims against the readings audit
    (:func:`swarmstab.validation.readings.run_audit`): reproduced under today's readings,
    only under other readings or unstated parameters, or under none tried."""
    verdicts = doc["verdicts"]

    def count(prefix: str) -> str:
        mine = [v for v in verdicts if v["item"].startswith(prefix)]
        never = [v for v in mine if v["verdict"].startswith("not reproducible")]
        today = [v for v in mine if v["verdict"].startswith("reproduced under today")]
        return f"{len(today)} of {len(mine)} today, {len(never)} under no configuration"

    never = [v["item"] for v in verdicts if v["verdict"].startswith("not reproducible")]
    active = [f"{f['factor']} ({f['screened_levels'][0]} -> {f['screened_levels'][1]}: "
              f"{f['agreement']['effect']:+.3f})" for f in doc["factors"]
              if f["agreement"] and f["agreement"]["active"]]
    nominal, best = doc["nominal"], doc["best"]
    d = doc["design"]
    size = next((f for f in doc["factors"] if f["factor"] == "group_size" and f["agreement"]),
                None)
    default = "" if size is None else (
        f". The group size is unstated; the default of {size['screened_levels'][0]} UAVs a "
        f"group was chosen by this audit: {size['screened_levels'][1]} a group change the "
        f"agreement by {size['agreement']['effect']:+.3f} and the median within-group D_min by "
        + ("-" if size["d_min_within"] is None else
           f"{size['d_min_within']['effect']:+.3g} m") + " (the paper: above 20 m)")
    return ErratumResult(
        equation="section 5 tables and claims",
        verdict="error" if never else "ambiguous",
        printed="Tables 1 and 2 and the quantitative claims of section 5 (validation/data)",
        derived=f"under today's readings {nominal['agree_count']} of {nominal['items_count']} "
        f"items agree; the best of {d['configurations']} configurations tried "
        f"({', '.join(best['changes']) or 'today'}) {best['agree_count']} of "
        f"{best['items_count']}",
        consequence=f"{len(never)} items are reproduced under no reading and no unstated "
        f"parameter tried: {', '.join(never) or 'none'}. Factors whose effect on the "
        f"agreement exceeds Lenth's margin: {', '.join(active) or 'none'}{default}",
        evidence=f"readings audit, {d['screen']} (resolution {d['resolution']}) over "
        f"{len(d['factors'])} factors, {d['seeds']} seeds a cell; Table 1: {count('table1')}; "
        f"Table 2 (the paper's D_min): {count('table2')}; claims: {count('claim')}; showcase "
        f"encounters: {count('figure')}",
    )


__all__ = ["audit_erratum", "settle_erratum"]
