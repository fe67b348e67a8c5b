"""The readings audit as text for people (no number is computed here)."""

from __future__ import annotations

from typing import Any


def summary_lines(doc: dict[str, Any]) -> list[str]:
    """The audit for people: the design, the factor effects, nominal against best, and the
    verdicts."""
    d = doc["design"]
    lines = [f"== readings audit: {d['screen']} (resolution {d['resolution']}), "
             f"{d['screen_runs']} screen runs over {len(d['factors'])} factors; "
             f"{d['configurations']} configurations scored, {d['seeds']} seeds a cell",
             "factor effects (second level minus first; 95 % Lenth margin):",
             f"  {'factor':<18} {'levels':<34} {'all items':>22} {'Table 1':>22}"]
    for f in doc["factors"]:
        cells = []
        for key in ("agreement", "table1_agree"):
            e = f[key]
            cells.append("-" if e is None else f"{e['effect']:+.3f} [{e['ci_low']:+.2f}, "
                         f"{e['ci_high']:+.2f}]" + ("*" if e["active"] else " "))
        levels = " -> ".join(f["screened_levels"])
        lines.append(f"  {f['factor']:<18} {levels:<34} {cells[0]:>22} {cells[1]:>22}")
    lines.append("  (* the effect exceeds the margin)")
    for name in ("nominal", "best"):
        r = doc[name]
        what = ", ".join(r["changes"]) or "today's readings"
        lines.append(f"{name}: {what}")
        lines.append(f"  Table 1 {r['table1_agree']:.2f}, Table 2 {r['table2_agree']:.2f} "
                     f"(between groups {r['table2_agree_between']:.2f}), claims "
                     f"{r['claims_hold']:.2f}, showcase {r['showcase_agree']:.2f}, all "
                     f"{r['agree_count']}/{r['items_count']}; D_min within "
                     + ("-" if r["d_min_within"] is None else f"{r['d_min_within']:.3g} m"))
    lines.append("verdicts:")
    for v in doc["verdicts"]:
        lines.append(f"  {v['item']}: {v['verdict']} ({v['reproduced_by']} of "
                     f"{v['configurations']} configurations)")
    return lines
