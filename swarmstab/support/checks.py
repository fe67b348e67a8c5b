"""The one family of input validators, and the documented range of every physical quantity.

Every number a user can give (a CLI option, a ``--set`` override, a TOML key) is checked here
against its :class:`Range`. The ranges are wide enough for any physical UAV swarm and narrow
enough that every derived quantity (radii ``4 V^2/(k pi)``, eigenvalues ``k/V``, step counts)
stays finite in double precision; a value outside its range is refused with an
:class:`~swarmstab.derivations.errors.InputError` that names the field, the value, the range
and the unit.

Examples
--------
>>> check_number("V", 20.0, "speed")
20.0
>>> check_number("V", 1e308, "speed")
Traceback (most recent call last):
...
swarmstab.derivations.errors.InputError: V must be within [0.001, 10000] m/s, got 1e+308
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from swarmstab.derivations.errors import InputError


@dataclass(frozen=True)
class Range:
    """Closed interval ``[lo, hi]`` of a quantity, its unit, and whether ``lo`` is excluded."""

    lo: float
    hi: float
    unit: str = ""
    open_low: bool = False

    def describe(self) -> str:
        left = "(" if self.open_low else "["
        unit = f" {self.unit}" if self.unit else ""
        return f"{left}{self.lo:g}, {self.hi:g}]{unit}"

    def contains(self, x: float) -> bool:
        low_ok = x > self.lo if self.open_low else x >= self.lo
        return low_ok and x <= self.hi


#: The documented ranges (README, "Input ranges"), by kind of quantity.
RANGES: dict[str, Range] = {
    "speed": Range(1e-3, 1e4, "m/s"),
    "gain": Range(1e-12, 1e4, "m/s^2 per rad"),
    "weight": Range(0.0, 1e3),
    "positive_weight": Range(1e-6, 1e3),
    "acceleration": Range(1e-6, 1e6, "m/s^2"),
    "range": Range(1e-3, 1e7, "m"),
    "length": Range(0.0, 1e7, "m"),
    "coordinate": Range(-1e7, 1e7, "m"),
    "noise": Range(0.0, 1e4, "m"),
    "angle": Range(-3600.0, 3600.0, "deg"),
    "angle_spread": Range(0.0, 180.0, "deg"),
    "pitch_limit": Range(0.0, 89.0, "deg", open_low=True),
    "time_step": Range(1e-4, 1e2, "s"),
    "duration": Range(1e-3, 1e6, "s"),
    "count": Range(1, 10**6),
    "seed": Range(0, 2**63 - 1),
}


def check_number(name: str, value: Any, kind: str) -> float:
    """Return ``float(value)`` if it is a finite number inside ``RANGES[kind]``.

    Booleans and strings are refused (a TOML ``true`` is not a speed); ``name`` is the field
    as the user wrote it.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        if isinstance(value, str):
            try:
                value = float(value)
            except ValueError:
                raise InputError(f"{name} must be a number, got {value!r}") from None
        else:
            raise InputError(f"{name} must be a number, got {value!r}")
    x = float(value)
    if not math.isfinite(x):
        raise InputError(f"{name} must be finite, got {value!r}")
    r = RANGES[kind]
    if not r.contains(x):
        raise InputError(f"{name} must be within {r.describe()}, got {x:g}")
    return x


def check_integer(name: str, value: Any, kind: str = "count") -> int:
    """Return ``value`` if it is an integer (not a bool, not ``2.0``) inside ``RANGES[kind]``."""
    if isinstance(value, bool) or not isinstance(value, int):
        raise InputError(f"{name} must be an integer, got {value!r}")
    r = RANGES[kind]
    if not r.contains(value):
        raise InputError(f"{name} must be within {r.describe()}, got {value!r}")
    return value


def check_choice(name: str, value: Any, options: tuple[str, ...]) -> str:
    """Return ``value`` if it is one of ``options``."""
    if not isinstance(value, str) or value not in options:
        raise InputError(f"{name} must be one of {', '.join(options)}, got {value!r}")
    return value


def check_text(name: str, value: Any, max_length: int = 200) -> str:
    """Return ``value`` if it is a non-empty single-line string of at most ``max_length``."""
    if not isinstance(value, str):
        raise InputError(f"{name} must be a string, got {value!r}")
    if not value.strip() or len(value) > max_length or "\n" in value:
        raise InputError(f"{name} must be a non-empty line of at most {max_length} characters, "
                         f"got {value[:40]!r}")
    return value


__all__ = ["RANGES", "Range", "check_choice", "check_integer", "check_number", "check_text"]
