"""Test helper: compare two spectra without relying on a sort order."""

from __future__ import annotations

import numpy as np


def assert_same_spectrum(a, b, atol: float) -> None:
    """Every eigenvalue of ``a`` has a distinct partner in ``b`` within ``atol``."""
    a, remaining = np.asarray(a, complex), list(np.asarray(b, complex))
    assert len(a) == len(remaining), (a, remaining)
    for lam in a:
        j = int(np.argmin([abs(lam - m) for m in remaining]))
        assert abs(lam - remaining[j]) <= atol, (a, b)
        remaining.pop(j)
