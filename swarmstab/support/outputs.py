"""Output files and machine-readable output.

* Output paths are checked before any work starts (:func:`check_output_file`,
  :func:`check_output_dir`): the parent must be a writable directory, the name must carry a
  supported extension, and nothing already there may be a directory.
* Files are written atomically (a temporary sibling renamed into place), and a set of files is
  written as a transaction (:class:`OutputSet`): if any writer fails, none of the files is
  left behind.
* :func:`json_ready` turns results into strict JSON: a non-finite number becomes ``null`` and
  its path is recorded with the reason, so that ``--json`` output never fails and never hides
  a missing value.
"""

from __future__ import annotations

import contextlib
import glob
import math
import os
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from swarmstab.derivations.errors import InputError

#: Figure formats the plots can be written in (matplotlib's Agg and vector backends).
PLOT_FORMATS = ("png", "svg", "pdf", "eps", "ps", "jpg", "jpeg", "tif", "tiff", "webp")


def _probe_directory(directory: Path, field: str) -> None:
    """Create and remove a temporary file in ``directory``: the only sure test of writing."""
    try:
        fd, tmp = tempfile.mkstemp(dir=directory, prefix=".swarmstab-probe-")
    except OSError as exc:
        raise InputError(f"{field}: cannot write in {str(directory)!r} "
                         f"({exc.strerror or exc})") from None
    os.close(fd)
    with contextlib.suppress(OSError):
        os.unlink(tmp)


#: Characters a temporary sibling adds to a file name (``.NAME.XXXXXXXX.SUFFIX``).
TEMP_EXTRA = 10


def _name_max(directory: Path) -> int:
    """The longest file name ``directory``'s file system takes (255 where it cannot say)."""
    existing = directory
    while not existing.exists() and existing.parent != existing:
        existing = existing.parent
    try:
        return int(os.pathconf(existing, "PC_NAME_MAX"))
    except (OSError, ValueError):
        return 255


def _check_names(p: Path, field: str, text: str, extra: int) -> None:
    """Every component of ``p`` fits the file system's name limit (the last one with the
    ``extra`` characters its temporary sibling adds)."""
    limit = _name_max(p.parent)
    parts = p.parts
    for i, part in enumerate(parts):
        room = limit - (extra if i == len(parts) - 1 else 0)
        if len(os.fsencode(part)) > room:
            raise InputError(f"{field}: the name {part[:40]!r}... is {len(os.fsencode(part))} "
                             f"bytes; the file system takes at most {room} here, got {text!r}")


def check_output_targets(directory: Path, names: list[str], field: str = "--out") -> None:
    """Before any work: each file a command will write in ``directory`` is not a directory,
    and each directory it will fill (a name ending in ``/``) is not a file."""
    for name in names:
        target = directory / name.rstrip("/")
        if name.endswith("/"):
            if target.exists() and not target.is_dir():
                raise InputError(f"{field}: {str(target)!r} must be a directory, it is a file")
        elif target.is_dir():
            raise InputError(f"{field}: {str(target)!r} must be a file, it is a directory")
        elif target.is_symlink() and not target.exists():
            raise InputError(f"{field}: {str(target)!r} is a dangling symbolic link")


def check_output_file(path: str | os.PathLike[str], field: str,
                      suffixes: tuple[str, ...] | None = None) -> Path:
    """Validate an output file path before any work starts.

    ``suffixes`` (without the dot, lower case) restricts the extension.
    """
    text = os.fspath(path)
    if not text.strip():
        raise InputError(f"{field} needs a file name, got {text!r}")
    p = Path(text)
    if suffixes is not None:
        ext = p.suffix.lower().lstrip(".")
        if ext not in suffixes:
            raise InputError(f"{field} must end in one of {', '.join('.' + s for s in suffixes)}"
                             f", got {text!r}")
    _check_names(p, field, text, TEMP_EXTRA + len(p.suffix))  # first: see check_output_dir
    if p.is_dir():
        raise InputError(f"{field} must be a file path, got the directory {text!r}")
    if p.is_symlink() and not p.exists():
        raise InputError(f"{field} is a dangling symbolic link, got {text!r}")
    parent = p.parent
    if not parent.exists():
        raise InputError(f"{field}: directory {str(parent)!r} does not exist")
    if not parent.is_dir():
        raise InputError(f"{field}: {str(parent)!r} is not a directory")
    _probe_directory(parent, field)
    return p


def check_output_dir(path: str | os.PathLike[str], field: str) -> Path:
    """Validate an output directory (created later, with its parents) before any work."""
    text = os.fspath(path)
    if not text.strip():
        raise InputError(f"{field} needs a directory name, got {text!r}")
    p = Path(text)
    _check_names(p, field, text, 0)  # first: stat calls on a name too long raise
    if p.is_symlink() and not p.exists():
        raise InputError(f"{field} is a dangling symbolic link, got {text!r}")
    if p.exists() and not p.is_dir():
        raise InputError(f"{field} must be a directory, got the file {text!r}")
    existing = p
    while not existing.exists():
        if existing.parent == existing:
            break
        existing = existing.parent
    if not existing.is_dir():
        raise InputError(f"{field}: {str(existing)!r} is not a directory")
    _probe_directory(existing, field)
    return p


def _temporary(path: Path) -> Path:
    """A new temporary sibling ``.NAME.XXXX.SUFFIX`` of ``path``, after removing the ones a
    killed run left behind (SIGKILL skips every ``finally``): only this module writes such
    names, and one file is written by one command at a time."""
    for stale in path.parent.glob(f".{glob.escape(path.name)}.*{glob.escape(path.suffix)}"):
        with contextlib.suppress(OSError):
            if stale.is_file():
                stale.unlink()
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=path.suffix)
    os.close(fd)
    return Path(tmp)


@contextlib.contextmanager
def atomic_path(path: Path) -> Iterator[Path]:
    """Yield a temporary path in ``path``'s directory; rename it to ``path`` on success."""
    tmp = _temporary(path)
    try:
        yield tmp
        os.chmod(tmp, 0o644)  # mkstemp's 0600 is too private for output files
        os.replace(tmp, path)
    finally:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)


def write_atomic(path: Path, writer: Callable[[Path], object]) -> None:
    """Call ``writer(tmp)`` and move the result to ``path``."""
    with atomic_path(path) as tmp:
        writer(tmp)


def write_text_atomic(path: Path, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")


class OutputSet:
    """Files written all together or not at all.

    ``add(path, writer)`` queues a file; :meth:`commit` runs every writer into a temporary
    sibling and renames them into place only when all have succeeded.
    """

    def __init__(self) -> None:
        self._items: list[tuple[Path, Callable[[Path], object]]] = []

    def add(self, path: Path, writer: Callable[[Path], object]) -> None:
        self._items.append((path, writer))

    def commit(self) -> list[Path]:
        temps: list[tuple[Path, Path]] = []
        try:
            for path, writer in self._items:
                temp = _temporary(path)
                temps.append((temp, path))
                writer(temp)
            for temp, path in temps:
                os.chmod(temp, 0o644)
                os.replace(temp, path)
            return [path for _, path in temps]
        finally:
            for temp, _ in temps:
                with contextlib.suppress(FileNotFoundError):
                    os.unlink(temp)


def json_ready(value: Any, missing: dict[str, str] | None = None, where: str = "") -> Any:
    """``value`` with NumPy scalars/arrays made plain and non-finite floats made ``None``.

    Each replaced value's path (``key.sub[2]``) is recorded in ``missing`` with a reason,
    unless a reason is already there (the producer's own, more specific one).
    """
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):
        value = value.tolist()
    if isinstance(value, dict):
        return {k: json_ready(v, missing, f"{where}.{k}" if where else str(k))
                for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_ready(v, missing, f"{where}[{i}]") for i, v in enumerate(value)]
    if isinstance(value, float) and not math.isfinite(value):
        if missing is not None:
            missing.setdefault(where, f"not a finite number ({value!r})")
        return None
    return value


__all__ = ["PLOT_FORMATS", "TEMP_EXTRA", "OutputSet", "atomic_path", "check_output_dir",
           "check_output_file", "check_output_targets",
           "json_ready", "write_atomic", "write_text_atomic"]
