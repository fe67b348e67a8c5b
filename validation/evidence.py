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


__all__ = ["settle_erratum"]
