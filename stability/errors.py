"""The one exception type for bad user input."""

from __future__ import annotations


class InputError(ValueError):
    """Bad input: the message names the field and the offending value.

    The CLI turns it into one error line and exit status 2.
    """


def require_positive_finite(name: str, value: float) -> float:
    """Return ``float(value)`` or raise :class:`InputError` naming ``name`` and ``value``."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number, got {value!r}") from None
    if x != x or x in (float("inf"), float("-inf")):
        raise InputError(f"{name} must be finite, got {value!r}")
    if x <= 0:
        raise InputError(f"{name} must be positive, got {value!r}")
    return x
