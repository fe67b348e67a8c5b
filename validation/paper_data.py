"""The paper's printed tables and quantitative claims, read from ``validation/data``."""

from __future__ import annotations

import csv
from functools import lru_cache
from pathlib import Path

DATA = Path(__file__).parent / "data"


@lru_cache(maxsize=8)
def read_csv(name: str) -> tuple[dict[str, str], ...]:
    """Rows of ``validation/data/<name>.csv`` as dictionaries of strings."""
    with (DATA / f"{name}.csv").open(newline="") as fh:
        return tuple(csv.DictReader(fh))


def table1() -> dict[tuple[float, int], str]:
    """Table 1 as reconstructed: ``(Z_D, scheme) -> C | CA | GCA``."""
    return {(float(r["z_offset"]), int(r["scheme"])): r["outcome"] for r in read_csv("table1")}


def table2() -> dict[tuple[str, float], bool]:
    """Table 2: ``(GCA | ICA, sigma) -> success``."""
    return {(r["method"], float(r["sigma"])): r["success"] == "Yes" for r in read_csv("table2")}


def claims() -> dict[str, dict[str, str]]:
    """The quantitative claims of the prose, keyed by claim id."""
    return {r["claim"]: r for r in read_csv("claims")}


def figures() -> dict[str, dict[str, str]]:
    """The paper's trajectory figures: caption as printed, the outcome its prose states, and
    the source, keyed by our case name (:func:`swarmstab.validation.reproduce_figures.
    trajectory_cases`)."""
    return {r["case"]: r for r in read_csv("figures")}
