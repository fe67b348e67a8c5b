"""Shared fixtures. The derivation store points at an empty directory for the session, so the
first call of each derivation derives it afresh (and the store tests compare the entries
written with those fresh objects); subprocesses of the CLI tests inherit it."""

from __future__ import annotations

import os
import tempfile

import numpy as np
import pytest

_STORE = tempfile.mkdtemp(prefix="swarmstab-test-store-")
os.environ["SWARMSTAB_CACHE_DIR"] = _STORE
os.environ.pop("SWARMSTAB_NO_CACHE", None)


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20261214)


@pytest.fixture(scope="session")
def store_dir() -> str:
    """Root of the session's derivation store."""
    return _STORE
