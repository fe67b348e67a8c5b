"""A persistent store of derived objects: each ``derive_*`` result is pickled once on disk.

The SymPy derivation takes seconds; the closed-form commands (``swarmstab eigen``, ``locus``,
``errata``, ``derive``) need only its results. :func:`persistent` wraps a derivation in a
per-process memo and an on-disk pickle in the user cache directory (``platformdirs``), keyed by
:func:`derivation_version`: a hash of every source file of :mod:`swarmstab.derivations`, the
SymPy version and the Python version. Any change of the derivation code therefore starts a new
store; stale entries are never read.

Environment:

``SWARMSTAB_CACHE_DIR``
    Root directory of the store (default: the user cache directory of ``swarmstab``).
``SWARMSTAB_NO_CACHE``
    Set to ``1`` to derive everything afresh and neither read nor write the store (the tests
    use it to hold the stored objects against a fresh derivation).

A store entry that cannot be read (truncated, or written by an incompatible library) is
derived again and rewritten; a store that cannot be written is skipped.

Examples
--------
>>> from swarmstab.derivations.store import derivation_version
>>> len(derivation_version())
16
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import inspect
import os
import pickle
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

import sympy as sp

F = TypeVar("F", bound=Callable[..., Any])
_PACKAGE = Path(__file__).resolve().parent
#: Every persistent derivation by its store name (the tests hold each entry against a fresh
#: derivation).
REGISTRY: dict[str, Callable[..., Any]] = {}


@functools.lru_cache(maxsize=1)
def derivation_version() -> str:
    """SHA-256 (16 hex digits) of the derivation sources, the SymPy and the Python version."""
    h = hashlib.sha256()
    for path in sorted(_PACKAGE.glob("*.py")):
        h.update(path.name.encode())
        h.update(path.read_bytes())
    h.update(f"sympy {sp.__version__}; python {sys.version_info[:3]}".encode())
    return h.hexdigest()[:16]


def store_dir() -> Path:
    """Directory of the store for the current derivation version."""
    root = os.environ.get("SWARMSTAB_CACHE_DIR")
    if not root:
        import platformdirs

        root = platformdirs.user_cache_dir("swarmstab", appauthor=False)
    return Path(root) / "derivations" / derivation_version()


def enabled() -> bool:
    """Whether the on-disk store is used (``SWARMSTAB_NO_CACHE`` unset or ``0``)."""
    return os.environ.get("SWARMSTAB_NO_CACHE", "0") in ("", "0")


def entry_path(name: str, args: tuple[Any, ...]) -> Path:
    """File of one entry: the function's name and a hash of its arguments' ``repr``."""
    digest = hashlib.sha256(repr(args).encode()).hexdigest()[:12]
    return store_dir() / f"{name}-{digest}.pickle"


def _load(path: Path) -> tuple[bool, Any]:
    try:
        with path.open("rb") as fh:
            return True, pickle.load(fh)
    except FileNotFoundError:
        return False, None
    except Exception:  # a damaged or incompatible entry is derived again
        return False, None


def _save(path: Path, value: Any) -> None:
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
        try:
            with os.fdopen(fd, "wb") as fh:
                pickle.dump(value, fh, protocol=pickle.HIGHEST_PROTOCOL)
            os.replace(tmp, path)
        finally:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)
    except (OSError, pickle.PicklingError, RecursionError):
        return  # an unwritable store only costs time


def persistent(fn: F) -> F:
    """Memoise ``fn`` in the process and on disk (see the module docstring).

    ``fn`` must be a pure function of hashable arguments whose ``repr`` identifies them.
    """
    name = f"{fn.__module__.rsplit('.', 1)[-1]}.{fn.__qualname__}"
    signature = inspect.signature(fn)

    @functools.cache
    def cached(args: tuple[Any, ...]) -> Any:
        if not enabled():
            return fn(*args)
        path = entry_path(name, args)
        found, value = _load(path)
        if found:
            return value
        value = fn(*args)
        _save(path, value)
        return value

    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        bound = signature.bind(*args, **kwargs)
        bound.apply_defaults()
        return cached(tuple(bound.arguments.values()))

    wrapper.fresh = fn  # type: ignore[attr-defined]
    wrapper.store_name = name  # type: ignore[attr-defined]
    wrapper.cache_clear = cached.cache_clear  # type: ignore[attr-defined]
    REGISTRY[name] = wrapper
    return wrapper  # type: ignore[return-value]


__all__ = ["REGISTRY", "derivation_version", "enabled", "entry_path", "persistent", "store_dir"]
