"""Atomic output files: written to a temporary sibling and renamed, so that a failure leaves
no partly written file behind."""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path

from swarmstab.stability.errors import InputError


def check_writable(path: str | os.PathLike[str], field: str) -> Path:
    """Validate an output path before any work starts."""
    p = Path(path)
    if p.is_dir():
        raise InputError(f"{field} must be a file path, got the directory {str(p)!r}")
    if not p.parent.exists():
        raise InputError(f"{field}: directory {str(p.parent)!r} does not exist")
    return p


@contextlib.contextmanager
def atomic_path(path: Path) -> Iterator[Path]:
    """Yield a temporary path in ``path``'s directory; rename it to ``path`` on success."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=path.suffix)
    os.close(fd)
    try:
        yield Path(tmp)
        os.chmod(tmp, 0o644)  # mkstemp's 0600 is too private for output files
        os.replace(tmp, path)
    finally:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)


def write_atomic(path: Path, writer: Callable[[Path], None]) -> None:
    """Call ``writer(tmp)`` and move the result to ``path``."""
    with atomic_path(path) as tmp:
        writer(tmp)
