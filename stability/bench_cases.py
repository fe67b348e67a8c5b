"""Names of the benchmark's simulator cases (a light module: the CLI's choices read it)."""

from __future__ import annotations

#: Single-swarm sizes of ``swarmstab bench``.
SWARM_SIZES = (10, 100, 1000, 10_000, 100_000)
#: Every simulator case by name.
CASES = (*(f"swarm N={n}" for n in SWARM_SIZES), "batch 1000 x N=20",
         "batch 1000 x N=20 sampled", "batch 1000 x N=20 filter", "swarm N=1000 filter")

__all__ = ["CASES", "SWARM_SIZES"]
