"""Section 7.6 of the report: which backend computed the numbers, and the two backends against
each other over the same seeds of every Table 1 and 2 cell (the rows of ``swarmstab validate
backends``)."""

from __future__ import annotations

from swarmstab.report.render import Block, Heading, Para, Table


def _f(x: float) -> str:
    return f"{float(x):.3g}"


def backends_section(cells_rows: list[dict], backend: str) -> tuple[list[Block], Table]:
    """The blocks of section 7.6 from the task rows of the ``backends`` experiment, and its
    long table (for the appendix); ``backend``: the one that computed every other result of
    this report."""
    from swarmstab.validation.backends import summarise

    rows = summarise(cells_rows)
    cells = {(r["table"], r["cell"]) for r in rows}
    agree = sum(1 for r in rows if r["agree"])
    seeds = sorted({int(r["seeds"]) for r in rows})
    off = [r for r in rows if not r["agree"]]
    same = sum(1 for r in rows if r["numpy"] == r["compiled"])
    by_cell: dict[tuple[str, str], list[dict]] = {}
    for r in rows:
        by_cell.setdefault((r["table"], r["cell"]), []).append(r)

    def fractions(group: list[dict], backend: str) -> str:
        return ", ".join(f"{r['outcome']} {_f(r[backend])} [{_f(r[backend + '_ci_low'])}, "
                         f"{_f(r[backend + '_ci_high'])}]" for r in group)

    table = Table(
        ("table", "cell", "NumPy (fraction [95% CI])", "compiled (fraction [95% CI])",
         "agree"),
        tuple((t, c, fractions(g, "numpy"), fractions(g, "compiled"),
               f"{sum(r['agree'] for r in g)}/{len(g)}") for (t, c), g in by_cell.items()),
        caption="Table RA.3. Each outcome's fraction over the same seeds on both backends, with "
                "its 95 % Wilson interval; 'agree': outcomes whose fraction lies within the "
                "other backend's interval (Table 2: success by the between-group D_min and, "
                "'success_within', by the paper's within-group D_min).",
        classes=tuple("" if all(r["agree"] for r in g) else "bad" for g in by_cell.values()))
    return [
        Heading(3, "7.6 Which backend computed the numbers"),
        Para(f"Every simulation of this report ran on the {backend} backend"
             + (" (the numba kernel)" if backend == "compiled" else " (the NumPy reference)")
             + ". The two backends agree to rounding over short runs; over the presets' full "
             "horizon the rules' thresholds (a UAV entering a sensor range, the nearest "
             "neighbour changing) let a difference in the last bit grow, and single chaotic runs "
             "end at different numbers. What must agree is the statistics: over the same "
             f"{'/'.join(map(str, seeds))} seeds of each of the {len(cells)} cells of Tables 1 "
             f"and 2, {agree} of {len(rows)} outcome fractions agree within their intervals "
             f"({same} are equal)"
             + (": " + "; ".join(f"{r['cell']} {r['outcome']}" for r in off) + " do not."
                if off else ".") + " Every cell: [Table RA.3](#table-ra-3)."),
    ], table
