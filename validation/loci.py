"""The two-UAV eigenvalue loci as rows: the spectrum of the circular equilibrium along the gain
``k``, the speed ``V2`` of UAV 2 and the load-factor limit ``eta_max``, for the report's locus
figures (real parts against the parameter, and the root locus in the complex plane)."""

from __future__ import annotations

import numpy as np

from swarmstab.stability.linear import LocusRow, eigen_locus
from swarmstab.validation.runner import Row, Task

#: Each swept parameter's grid: (first value, last value, points).
LOCUS_GRIDS = {"k": (0.2, 3.0, 15), "V2": (5.0, 60.0, 23), "eta_max": (0.2, 3.0, 15)}


def locus_rows(parameter: str, V: float = 20.0, k: float = 1.0) -> list[Row]:
    """The locus along ``parameter`` (:data:`LOCUS_GRIDS`) at ``(V, k)``, one row per value."""
    lo, hi, count = LOCUS_GRIDS[parameter]
    return [r.as_dict() for r in eigen_locus(parameter, np.linspace(lo, hi, count), V=V,
                                             **({} if parameter == "k" else {"k": k}))]


def tasks() -> list[Task]:
    """One task per swept parameter, at V = 20 m/s and k = 1 (the same at every size)."""
    return [Task(name, locus_rows, {"parameter": name}) for name in LOCUS_GRIDS]


def loci(rows: list[Row]) -> dict[str, list[LocusRow]]:
    """Stored rows back as :class:`~swarmstab.stability.linear.LocusRow` lists, by parameter,
    in the order of :data:`LOCUS_GRIDS`."""
    fields = LocusRow.__dataclass_fields__
    out: dict[str, list[LocusRow]] = {name: [] for name in LOCUS_GRIDS}
    for r in rows:
        out[r["parameter"]].append(LocusRow(**{f: r[f] for f in fields}))
    return out


__all__ = ["LOCUS_GRIDS", "loci", "locus_rows", "tasks"]
