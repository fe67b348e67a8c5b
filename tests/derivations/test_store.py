"""The on-disk store of derived objects holds exactly what a fresh derivation gives."""

from __future__ import annotations

import dataclasses
import importlib
import pickle
from pathlib import Path

import pytest

from swarmstab.derivations import store

MODULES = ("relative", "equilibrium", "linearize", "nuav", "errata")


def _registry() -> dict:
    for m in MODULES:
        importlib.import_module(f"swarmstab.derivations.{m}")
    return dict(store.REGISTRY)


def _equal(a: object, b: object) -> bool:
    if dataclasses.is_dataclass(a) and dataclasses.is_dataclass(b):
        return type(a) is type(b) and all(
            _equal(getattr(a, f.name), getattr(b, f.name)) for f in dataclasses.fields(a))
    if isinstance(a, (tuple, list)) and isinstance(b, (tuple, list)):
        return type(a) is type(b) and len(a) == len(b) and all(
            _equal(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_equal(a[k], b[k]) for k in a)
    return bool(a == b)


def test_every_derivation_is_registered():
    names = set(_registry())
    for expected in ("relative.derive_relative_model", "linearize.derive_linearization",
                     "equilibrium.derive_circular_equilibrium", "errata.derive_errata",
                     "nuav.derive_steady_circle"):
        assert expected in names


@pytest.mark.parametrize("name", sorted(_registry()))
def test_stored_entry_equals_the_fresh_derivation(name, store_dir):
    # The entry on disk (written by this session or an earlier one, in any process) must
    # equal a derivation made afresh here, by the undecorated function: never the store
    # compared with itself.
    assert str(store.store_dir()).startswith(store_dir)
    fn = store.REGISTRY[name]
    fn()  # the entry exists after this
    fresh = fn.fresh()
    path = store.entry_path(name, tuple(
        p.default for p in __import__("inspect").signature(fn.fresh).parameters.values()))
    assert path.exists(), path
    with path.open("rb") as fh:
        stored = pickle.load(fh)
    assert stored is not fresh
    assert _equal(stored, fresh)


def test_damaged_entry_is_derived_again(tmp_path, monkeypatch):
    monkeypatch.setenv("SWARMSTAB_CACHE_DIR", str(tmp_path))
    calls = []

    @store.persistent
    def square(x: int) -> int:
        calls.append(x)
        return x * x

    store.REGISTRY.pop(square.store_name)
    assert square(3) == 9
    path = store.entry_path(square.store_name, (3,))
    path.write_bytes(b"\x80\x04truncated")
    square.cache_clear()
    assert square(3) == 9 and calls == [3, 3]
    square.cache_clear()
    assert square(3) == 9 and calls == [3, 3]  # read back from the rewritten entry
    assert square(x=3) == 9 and calls == [3, 3]  # keyword and positional share the entry


def test_no_cache_bypasses_the_store(tmp_path, monkeypatch):
    monkeypatch.setenv("SWARMSTAB_CACHE_DIR", str(tmp_path))
    monkeypatch.setenv("SWARMSTAB_NO_CACHE", "1")

    @store.persistent
    def one() -> int:
        return 1

    store.REGISTRY.pop(one.store_name)
    assert one() == 1
    assert not any(Path(tmp_path).rglob("*.pickle"))


def test_version_covers_every_derivation_source():
    sources = sorted(p.name for p in Path(store.__file__).parent.glob("*.py"))
    assert "relative.py" in sources and "store.py" in sources
    assert store.store_dir().name == store.derivation_version()
