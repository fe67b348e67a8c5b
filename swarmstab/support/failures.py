"""Failures of the machine rather than of the input or the code, each with its own exit status
in the CLI (:mod:`swarmstab.cli`)."""

from __future__ import annotations


class WorkersLostError(RuntimeError):
    """The worker processes of a sweep kept dying (killed by the system, most often the
    out-of-memory killer): not a bug of the task, and not bad input."""


class SchedulerUnavailableError(RuntimeError):
    """The Dask scheduler named by ``--scheduler`` (or ``$SWARMSTAB_SCHEDULER``) did not
    answer: the address is well formed, the service is not there."""


__all__ = ["SchedulerUnavailableError", "WorkersLostError"]
