"""The simulator's backends, by name: one table that the driver, the CLI and the benchmark read.

``numpy`` is the readable reference (:mod:`swarmstab.stability.backend_numpy`); ``compiled``
is the numba kernel (:mod:`swarmstab.stability.backend_numba`); ``auto`` picks ``compiled``
when numba imports, so a machine without it still runs everything.
"""

from __future__ import annotations

import importlib
import importlib.util
import os
from typing import Any

import numpy as np

from swarmstab.derivations.errors import InputError
from swarmstab.stability.metrics import CollisionTracker
from swarmstab.stability.scenario import Scenario

#: backend name -> (module, class)
BACKENDS: dict[str, tuple[str, str]] = {
    "numpy": ("swarmstab.stability.backend_numpy", "NumpyBackend"),
    "compiled": ("swarmstab.stability.backend_numba", "CompiledBackend"),
}
CHOICES = ("auto", *BACKENDS)


def numba_available() -> bool:
    """Whether numba can be imported here."""
    return importlib.util.find_spec("numba") is not None


#: Environment variable that sets what ``auto`` means (``--backend`` of validate/reproduce
#: sets it, so that worker processes inherit it).
ENV = "SWARMSTAB_BACKEND"


def resolve_backend(name: str) -> str:
    """The backend ``name`` stands for: ``auto`` is ``$SWARMSTAB_BACKEND`` if set, else
    ``compiled`` when numba imports, else ``numpy``."""
    if name == "auto":
        chosen = os.environ.get(ENV, "auto") or "auto"
        if chosen != "auto":
            return resolve_backend(chosen)
        return "compiled" if numba_available() else "numpy"
    if name not in BACKENDS:
        raise InputError(f"backend must be one of {', '.join(CHOICES)}, got {name!r}")
    if name == "compiled" and not numba_available():
        raise InputError("backend 'compiled' needs numba, which does not import here; use "
                         "--backend numpy")
    return name


def make_backend(name: str, scenario: Scenario, X0: np.ndarray, runs: int,
                 tracker: CollisionTracker) -> Any:
    """An instance of backend ``name`` holding the batch at ``X0``."""
    module, cls = BACKENDS[resolve_backend(name)]
    return getattr(importlib.import_module(module), cls)(scenario, X0, runs, tracker)


__all__ = ["BACKENDS", "CHOICES", "ENV", "make_backend", "numba_available", "resolve_backend"]
