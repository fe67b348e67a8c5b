"""swarmstab: analytical stability and control of UAV swarms.

``import swarmstab as ss`` gives the documented, stable API (:data:`__all__`): scenarios and
the simulator (:func:`preset`, :func:`simulate`), the derivation (:func:`relative_system`,
:func:`eigen`, :func:`locus`, :func:`errata`), the results of the experiments
(:func:`results`, :func:`to_frame`), certified separation (:mod:`swarmstab.safety`) and the
figures (:mod:`swarmstab.plotting`). The names load on first use, so that the command line
starts without SymPy or numba.

The layers below are :mod:`swarmstab.derivations` (the exact SymPy analysis),
:mod:`swarmstab.stability` (numeric model, swarm simulator, linear analysis),
:mod:`swarmstab.validation` (experiments against the derivation and the paper) and
:mod:`swarmstab.report` (the derivation report); the command line is :mod:`swarmstab.cli`.

Examples
--------
>>> import swarmstab as ss
>>> ss.preset("gca-3d").name
'gca-3d'
>>> "simulate" in ss.__all__
True
"""

from __future__ import annotations

import importlib
from importlib.metadata import PackageNotFoundError, version
from typing import Any

try:
    __version__ = version("swarmstab")
except PackageNotFoundError:  # pragma: no cover - running from an uninstalled checkout
    __version__ = "0+unknown"

#: Each public name and the module it comes from.
_PUBLIC = {
    **{name: "swarmstab.api" for name in (
        "eigen", "errata", "locus", "preset", "presets", "relative_system", "results",
        "simulate", "to_frame")},
    "Scenario": "swarmstab.stability.scenario", "Group": "swarmstab.stability.scenario",
    "Weights": "swarmstab.stability.scenario",
    "SimulationResult": "swarmstab.stability.simulate",
    "InputError": "swarmstab.derivations.errors",
}
#: Public submodules: ``ss.safety``, ``ss.plotting``.
_SUBMODULES = {"safety": "swarmstab.safety", "plotting": "swarmstab.stability.plotting"}


def __getattr__(name: str) -> Any:
    if name in _PUBLIC:
        value = getattr(importlib.import_module(_PUBLIC[name]), name)
    elif name in _SUBMODULES:
        value = importlib.import_module(_SUBMODULES[name])
    else:
        raise AttributeError(f"module 'swarmstab' has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *_PUBLIC, *_SUBMODULES])


__all__ = ["Group", "InputError", "Scenario", "SimulationResult", "Weights", "__version__",
           "eigen", "errata", "locus", "plotting", "preset", "presets", "relative_system",
           "results", "safety", "simulate", "to_frame"]
