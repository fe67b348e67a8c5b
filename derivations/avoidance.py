"""The GCA turn-direction rule (28) and pitch rule (30), read from the paper's prose.

The printed case table (28) is garbled (see the errata). Its prose and Figure 3 describe the
rule implemented here: the lines ``X + Y = 0`` and ``X - Y = 0`` cut the heading circle into
four sectors; in the sectors around the x axis (the first and third regions, east and west)
the UAV compares its ``y`` with the alien centroid's ``Y_ca``, in the other two its ``x``
with ``X_ca``, and turns (``psi_AV = psi + f_1 pi/2``, (27)) to the side on which the
compared separation grows.

Sectors are half-open, ``[lo, hi)``, as most printed rows are. This table is the single source
of the rule: the numeric simulator builds its vectorised lookup from it.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from swarmstab.derivations.errors import CheckFailedError


@dataclass(frozen=True)
class TurnSector:
    """One heading sector of the turn rule.

    ``f_1 = value_if_ge`` when ``coordinate >= reference`` and ``-value_if_ge`` otherwise.
    """

    name: str
    lo: sp.Expr
    hi: sp.Expr
    coordinate: str  # "x" or "y"
    value_if_ge: int


_p = sp.pi
#: The turn rule as its prose describes it (headings in [-pi/4, 7 pi/4)).
TURN_SECTORS: tuple[TurnSector, ...] = (
    TurnSector("east (region 1)", -_p / 4, _p / 4, "y", 1),
    TurnSector("north (region 2)", _p / 4, 3 * _p / 4, "x", -1),
    TurnSector("west (region 3)", 3 * _p / 4, 5 * _p / 4, "y", -1),
    TurnSector("south (region 4)", 5 * _p / 4, 7 * _p / 4, "x", 1),
)


def sector_of(heading: sp.Expr) -> TurnSector:
    """The sector that contains ``heading`` (any real angle, reduced mod 2 pi)."""
    h = sp.Mod(heading + _p / 4, 2 * _p) - _p / 4
    for sector in TURN_SECTORS:
        if bool(sector.lo <= h) and bool(h < sector.hi):
            return sector
    raise CheckFailedError(f"heading {heading} in no sector")  # unreachable: sectors tile


def turn_direction(heading: sp.Expr, dx: sp.Expr, dy: sp.Expr) -> int:
    """``f_1`` for a UAV at offset ``(dx, dy) = (x - X_ca, y - Y_ca)`` from the alien centroid."""
    sector = sector_of(heading)
    offset = dx if sector.coordinate == "x" else dy
    return sector.value_if_ge if bool(offset >= 0) else -sector.value_if_ge


def pitch_direction(dz: sp.Expr) -> int:
    """``f_2`` of (30): climb (``+1``) when at or above the alien centroid, ``dz = z - Z_ca``."""
    return 1 if bool(dz >= 0) else -1


def separation_rate_sign(heading: sp.Expr, f1: int, coordinate: str, offset_sign: int) -> int:
    """Sign of the compared separation's rate after the turn ``psi_AV = heading + f1 pi/2``.

    ``+1`` means the separation in ``coordinate`` (whose current sign is ``offset_sign``)
    grows, ``-1`` that it shrinks, ``0`` that it is momentarily unchanged.
    """
    new = heading + f1 * _p / 2
    rate = sp.cos(new) if coordinate == "x" else sp.sin(new)
    return int(sp.sign(sp.nsimplify(rate) * offset_sign))
