"""swarmstab: analytical stability and control of UAV swarms.

Subpackages: :mod:`swarmstab.derivations` (the exact SymPy analysis),
:mod:`swarmstab.stability` (numeric model, swarm simulator, linear analysis),
:mod:`swarmstab.validation` (experiments against the derivation and the paper) and
:mod:`swarmstab.report` (the derivation report). The command-line interface is
:mod:`swarmstab.cli`.
"""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("swarmstab")
except PackageNotFoundError:  # pragma: no cover - running from an uninstalled checkout
    __version__ = "0+unknown"
