"""What a result row depends on: the code version and a task's full parameters, as hashes.

:func:`code_version` hashes the source and data files the numbers depend on: with no module,
every numeric module of ``derivations``, ``stability`` and ``validation`` and the paper's
tables (the report's version); for a module, only the numeric modules it imports, directly or
through others, at the top or inside a function (:func:`module_sources`), and the tables.
:func:`task_hash` hashes one task's experiment, function and keyword arguments together with
the version of the function's module. The journal of the runner and the results store both
key on them, so a row computed under other parameters or other code is never taken for a
current one, and a change recomputes only the experiments whose code it touches. A module
counts by its code (:func:`code_text`): its docstrings, its ``__all__``, comments and blank
lines are left out, so documenting a module or naming its public names recomputes nothing.
"""

from __future__ import annotations

import ast
import functools
import hashlib
import io
import json
import re
import tokenize
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
#: Modules that cannot change a number (interface, drawing, benchmarking, caching, text, the
#: guards that refuse a run).
NOT_NUMERIC = {"cli.py", "plotting.py", "progress.py", "bench.py", "bench_cases.py",
               "baseline.py", "figures.py", "reproduce_figures.py", "summary.py", "store.py",
               "describe.py", "outputs.py", "plaintext.py", "__init__.py", "runner.py",
               "provenance.py", "cluster.py", "journal.py", "readings_text.py",
               "plots.py", "registry.py", "budget.py"}
#: The packages whose modules can change a number.
PACKAGES = ("derivations", "stability", "validation")
#: A module named as a string (``importlib.import_module("swarmstab.stability.backend_numba")``).
_NAMED = re.compile(r"swarmstab\.(?:derivations|stability|validation)(?:\.[a-z_0-9]+)+")


def _path_of(module: str) -> Path | None:
    """The source file of ``swarmstab.<package>...`` (a package: its ``__init__.py``)."""
    parts = module.split(".")
    if len(parts) < 2 or parts[0] != "swarmstab" or parts[1] not in PACKAGES:
        return None
    base = ROOT.joinpath(*parts[1:])
    if base.with_suffix(".py").is_file():
        return base.with_suffix(".py")
    if (base / "__init__.py").is_file():
        return base / "__init__.py"
    return None


@functools.cache
def _imports(path: Path) -> set[str]:
    """Every ``swarmstab`` module that ``path`` imports anywhere in its body, or names as a
    string."""
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found.add(node.module)
            found.update(f"{node.module}.{a.name}" for a in node.names)
        elif isinstance(node, ast.Constant) and isinstance(node.value, str) and \
                _NAMED.fullmatch(node.value):
            found.add(node.value)
    return {m for m in found if m.startswith("swarmstab.")}


@functools.cache
def module_sources(module: str) -> tuple[Path, ...]:
    """The source files of ``module`` and of every module of :data:`PACKAGES` it imports,
    transitively (a package's ``__init__`` with its modules)."""
    seen: set[Path] = set()
    todo = [module]
    while todo:
        name = todo.pop()
        parts = name.split(".")
        for k in range(2, len(parts) + 1):  # a module's packages are imported with it
            path = _path_of(".".join(parts[:k]))
            if path is not None and path not in seen:
                seen.add(path)
                todo.extend(_imports(path))
    return tuple(sorted(seen))


def _is_export_list(stmt: ast.stmt) -> bool:
    """``__all__ = [...]`` (or ``+=``, or annotated): which names are public, not a number."""
    targets = (stmt.targets if isinstance(stmt, ast.Assign) else
               [stmt.target] if isinstance(stmt, (ast.AugAssign, ast.AnnAssign)) else [])
    return any(isinstance(t, ast.Name) and t.id == "__all__" for t in targets)


def _inert_lines(tree: ast.Module) -> dict[int, str | None]:
    """The lines that cannot change a number: every statement that is a bare string (a
    docstring, or an attribute's documentation string) in any body of the module, and the
    module's ``__all__``. ``None``: left out; ``"pass"``: the first line of a string that is
    its body's only statement (so that the rest still parses)."""
    lines: dict[int, str | None] = {}
    for stmt in tree.body:
        if _is_export_list(stmt):
            for line in range(stmt.lineno, (stmt.end_lineno or stmt.lineno) + 1):
                lines[line] = None
    for node in ast.walk(tree):
        for name in ("body", "orelse", "finalbody"):
            body = getattr(node, name, None)
            if not isinstance(body, list):
                continue
            for stmt in body:
                if isinstance(stmt, ast.Expr) and isinstance(stmt.value, ast.Constant) and \
                        isinstance(stmt.value.value, str):
                    for line in range(stmt.lineno, (stmt.end_lineno or stmt.lineno) + 1):
                        lines[line] = None
                    if len(body) == 1:
                        lines[stmt.lineno] = " " * stmt.col_offset + "pass"
    return lines


def code_text(source: str) -> str:
    """A module's source without what cannot change a number: docstrings (statements that are
    a bare string), the ``__all__`` list, comments, trailing spaces and blank lines. The same
    on every Python version: it keeps the source's own text, only dropping lines and the ends
    of lines, and what is left is a module that still compiles."""
    docstrings = _inert_lines(ast.parse(source))
    comment_at: dict[int, int] = {}
    for token in tokenize.generate_tokens(io.StringIO(source).readline):
        if token.type == tokenize.COMMENT:
            comment_at[token.start[0]] = token.start[1]
    kept = []
    for number, line in enumerate(source.splitlines(), start=1):
        if number in docstrings:
            replacement = docstrings[number]
            if replacement is None:
                continue
            line = replacement
        line = line[:comment_at[number]] if number in comment_at else line
        if line.strip():
            kept.append(line.rstrip())
    return "\n".join(kept) + "\n"


@functools.cache
def _file_code(path: Path) -> bytes:
    """:func:`code_text` of one source file (read once per process)."""
    return code_text(path.read_text(encoding="utf-8")).encode()


def _data_files() -> list[Path]:
    return sorted(p for package in PACKAGES for p in (ROOT / package).rglob("*.csv")
                  if "__pycache__" not in p.parts)


def _numeric(path: Path) -> bool:
    return path.name not in NOT_NUMERIC and "__pycache__" not in path.parts


@functools.cache
def code_version(module: str | None = None) -> str:
    """SHA-256 (16 hex digits) over the sources the numbers depend on and the paper's data:
    every numeric module (``module`` ``None``), or those that ``module`` imports
    (:func:`module_sources`)."""
    if module is None:
        sources = sorted(p for package in PACKAGES for p in (ROOT / package).rglob("*.py"))
    else:
        sources = list(module_sources(module))
    h = hashlib.sha256()
    for path in (p for p in sources if _numeric(p)):
        h.update(str(path.relative_to(ROOT)).encode())
        h.update(_file_code(path))
    for path in _data_files():
        h.update(str(path.relative_to(ROOT)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:16]


def canonical(value: Any) -> Any:
    """``value`` as plain JSON data with a deterministic form (tuples as lists, floats as
    their ``repr``, dict keys sorted by ``json.dumps``)."""
    if isinstance(value, dict):
        return {str(k): canonical(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [canonical(v) for v in value]
    if isinstance(value, float):
        return repr(value)
    if value is None or isinstance(value, (bool, int, str)):
        return value
    return repr(value)


def task_hash(experiment: str, fn_name: str, kwargs: dict[str, Any]) -> str:
    """Hash of everything that determines a task's rows: the experiment, the function, every
    keyword argument and the code version."""
    module = fn_name.rsplit(".", 1)[0] if fn_name.startswith("swarmstab.") else None
    text = json.dumps({"experiment": experiment, "fn": fn_name, "kwargs": canonical(kwargs),
                       "code": code_version(module)}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:24]


__all__ = ["NOT_NUMERIC", "PACKAGES", "ROOT", "canonical", "code_text", "code_version",
           "module_sources", "task_hash"]
