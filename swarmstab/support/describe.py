"""Simulation results as text for people: metric definitions, a table with units, verdicts.

:data:`METRICS` is the one place where the metrics are defined in words; ``swarmstab simulate
--help`` prints it and the README carries the same definitions (a test keeps them equal).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

#: Each metric of ``swarmstab simulate``: (key in the JSON summary, unit, definition).
METRICS: tuple[tuple[str, str, str], ...] = (
    ("d_min_within", "m", "D_min within a group: the smallest distance between two UAVs of "
     "the same group, over the recorded frames (the paper's D_min, section 5)"),
    ("d_min_between", "m", "D_min between groups: the smallest distance between UAVs of "
     "different groups, over the recorded frames"),
    ("min_separation_between", "m", "closest approach between groups: as D_min between "
     "groups, but over every integrator step"),
    ("c_max", "m", "C_max: the largest distance of a UAV from its group's centroid (the "
     "paper's cohesion measure)"),
    ("flock_size_final", "m", "flock size: the mean distance of a group's UAVs from its "
     "centroid, at the end"),
    ("collisions_within", "", "collisions within groups: events of a pair of the same group "
     "entering the collision radius"),
    ("collisions_between", "", "collisions between groups: events of a pair of different "
     "groups entering the collision radius"),
    ("safety", "", "safety: the fraction of all UAV pairs never within the collision radius "
     "(1 = no pair ever collided)"),
    ("order_mean", "", "order: |mean unit velocity| of a group, averaged over the run "
     "(1 = all UAVs fly parallel, 0 = no common direction)"),
    ("heading_deviation_max_deg", "deg", "heading deviation: the largest mean |heading - "
     "original course| of a group"),
    ("pitch_deviation_max_deg", "deg", "pitch deviation: the largest mean |pitch - original "
     "pitch| of a group (3D)"),
    ("override_fraction", "", "the fraction of UAV-steps at which the safety filter changed "
     "the rules' turn command (0 without the filter)"),
)


def metric_help() -> str:
    """The metric definitions as one paragraph per metric (for ``--help``)."""
    return "\n".join(f"  {key}: {text}" + (f" [{unit}]" if unit else "")
                     for key, unit, text in METRICS)


def _num(value: Any, digits: int = 4) -> str:
    """A number rounded to ``digits`` significant digits; ``-`` for a missing value."""
    if value is None:
        return "-"
    if isinstance(value, bool):
        return str(value)
    if isinstance(value, int):
        return str(value)
    x = float(value)
    if not math.isfinite(x):
        return "-"
    if x != 0 and (abs(x) >= 1e6 or abs(x) < 1e-3):
        return f"{x:.{digits - 1}e}"
    text = f"{x:.{digits}g}"
    if "e" in text:
        text = f"{x:.1f}"
    return text


def verdicts(s: dict[str, Any]) -> list[str]:
    """One sentence per failure (or its absence) of a run's summary."""
    radius = _num(s["collision_radius"])
    out = []
    for name, count in zip(s["groups"], s["collided_within"], strict=True):
        if count:
            out.append(f"FAILURE: {count} UAVs of group {name} came within the collision "
                       f"radius ({radius} m) of each other")
    if not any(s["collided_within"]):
        out.append(f"no two UAVs of the same group came within the collision radius "
                   f"({radius} m)")
    if len(s["groups"]) > 1:
        involved = [f"{n}: {c}" for n, c in zip(s["groups"], s["collided_between"], strict=True)
                    if c]
        if involved:
            out.append(f"FAILURE: {sum(s['collided_between'])} UAVs ({', '.join(involved)}) "
                       f"came within the collision radius ({radius} m) of a UAV of another "
                       f"group")
        else:
            out.append(f"no UAV came within the collision radius ({radius} m) of a UAV of "
                       f"another group")
    return out


def describe_run(s: dict[str, Any]) -> list[str]:
    """Lines of a table (metric x group) with units, then the between-group values and the
    verdicts."""
    names = s["groups"]
    width = max(10, *(len(n) + 2 for n in names))
    lines = [f"  {'per group':34s}" + "".join(f"{n:>{width}s}" for n in names),
             f"  {'UAVs':34s}" + "".join(f"{n:>{width}d}" for n in s["group_sizes"])]
    rows = (("D_min within the group (m)", "d_min_within"), ("C_max (m)", "c_max"),
            ("C_max at the end (m)", "c_max_final"),
            ("flock size at the end (m)", "flock_size_final"), ("order (mean)", "order_mean"),
            ("max heading deviation (deg)", "heading_deviation_max_deg"),
            ("max pitch deviation (deg)", "pitch_deviation_max_deg"))
    for label, key in rows:
        lines.append(f"  {label:34s}" + "".join(f"{_num(v):>{width}s}" for v in s[key]))
    if len(names) > 1:
        lines.append(f"  D_min between groups: {_num(s['d_min_between'])} m (over every step: "
                     f"{_num(s['min_separation_between'])} m)")
    lines.append(f"  collisions: {s['collisions_within']} within groups, "
                 f"{s['collisions_between']} between groups; safety {_num(s['safety'])} "
                 f"(fraction of pairs never in collision)")
    if s.get("override_fraction"):
        lines.append(f"  safety filter: changed the rules' turn command at "
                     f"{_num(s['override_fraction'])} of the UAV-steps")
    for reason in s["missing"].values():
        lines.append(f"  note: {reason}")
    lines += [f"  {v}" for v in verdicts(s)]
    return lines


def describe_batch(summaries: Sequence[dict[str, Any]]) -> list[str]:
    """One line per run of a batch: seed, smallest D_min within, D_min between, collisions."""
    lines = [f"  {'seed':>6s} {'D_min within (m)':>17s} {'D_min between (m)':>18s} "
             f"{'C_max (m)':>10s} {'collisions within':>18s} {'between':>8s}"]
    for s in summaries:
        within = [v for v in s["d_min_within"] if v is not None]
        lines.append(f"  {s['seed']:>6d} {_num(min(within) if within else None):>17s} "
                     f"{_num(s['d_min_between']):>18s} {_num(max(s['c_max'])):>10s} "
                     f"{s['collisions_within']:>18d} {s['collisions_between']:>8d}")
    failed = sum(1 for s in summaries if s["collisions_between"])
    lines.append(f"  {failed} of {len(summaries)} runs had a collision between groups")
    return lines


def format_table(rows: Sequence[dict[str, Any]], columns: Sequence[tuple[str, str]]) -> list[str]:
    """Rows as an aligned text table; ``columns`` are ``(header with unit, key)``; numbers
    are rounded to four significant digits, missing values shown as ``-``."""
    cells = [[h for h, _ in columns]]
    for r in rows:
        cells.append([_num(r.get(key)) if not isinstance(r.get(key), str) else r[key]
                      for _, key in columns])
    widths = [max(len(row[c]) for row in cells) for c in range(len(columns))]
    return ["  " + "  ".join(text.rjust(w) for text, w in zip(row, widths, strict=True))
            for row in cells]


__all__ = ["METRICS", "describe_batch", "describe_run", "format_table", "metric_help",
           "verdicts"]
