"""Memory estimate of a simulation, checked before it starts.

A run holds its recorded frames (``runs x frames x N x 5`` doubles) and, at every rule
evaluation, arrays over the directed neighbour pairs (about :data:`BYTES_PER_PAIR` bytes a pair
with the temporaries of one evaluation). :func:`check_memory` refuses a run whose estimate
exceeds the limit, with the estimate, its parts and the limit in the message, before any
frame is allocated.

The limit is half the machine's physical memory, or ``SWARMSTAB_MEMORY_LIMIT`` (in GiB).
"""

from __future__ import annotations

import os
from dataclasses import dataclass

from swarmstab.derivations.errors import InputError

#: Bytes per directed pair during one rule evaluation (indices, offsets, distances, masks and
#: the copies of the perceived subsets), measured on the NumPy path with a margin.
BYTES_PER_PAIR = 240
GIB = 1024**3


def memory_limit() -> float:
    """Bytes a simulation may use: ``SWARMSTAB_MEMORY_LIMIT`` GiB, else half the RAM."""
    text = os.environ.get("SWARMSTAB_MEMORY_LIMIT")
    if text:
        try:
            value = float(text)
        except ValueError:
            raise InputError(f"SWARMSTAB_MEMORY_LIMIT must be a number of GiB, got "
                             f"{text!r}") from None
        if not value > 0:
            raise InputError(f"SWARMSTAB_MEMORY_LIMIT must be positive, got {text!r}")
        return value * GIB
    try:
        return 0.5 * os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):  # pragma: no cover - non-POSIX
        return 8.0 * GIB


@dataclass(frozen=True)
class MemoryEstimate:
    """Bytes of the recorded frames and of the pair arrays of one evaluation."""

    frames: float
    pairs: float

    @property
    def total(self) -> float:
        return self.frames + self.pairs

    def describe(self) -> str:
        return (f"about {self.total / GIB:.3g} GiB (frames {self.frames / GIB:.3g} GiB, "
                f"neighbour pairs {self.pairs / GIB:.3g} GiB)")


def estimate_memory(runs: int, n_uavs: int, n_frames: int, n_pairs: float) -> MemoryEstimate:
    """Estimate for ``runs`` runs of ``n_uavs`` UAVs, ``n_frames`` recorded frames and
    ``n_pairs`` directed pairs per evaluation (all runs together)."""
    return MemoryEstimate(frames=8.0 * 5 * runs * n_frames * n_uavs,
                          pairs=float(BYTES_PER_PAIR) * n_pairs)


def check_memory(estimate: MemoryEstimate, what: str) -> None:
    """Raise :class:`InputError` if ``estimate`` exceeds :func:`memory_limit`."""
    limit = memory_limit()
    if estimate.total > limit:
        raise InputError(f"{what} needs {estimate.describe()}, more than the limit of "
                         f"{limit / GIB:.3g} GiB (SWARMSTAB_MEMORY_LIMIT); use fewer runs or "
                         f"UAVs, a larger record_every, or a shorter horizon")


__all__ = ["MemoryEstimate", "check_memory", "estimate_memory", "memory_limit"]
