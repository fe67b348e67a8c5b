"""Group-wise (GCA, section 3.1) and individual (ICA, section 3.2) collision avoidance.

The turn direction f_1 of (28) comes from a table of rows (:func:`turn_rows`): by default the
sectors of :data:`swarmstab.derivations.avoidance.TURN_SECTORS` (the prose reading of the
garbled printed table), or the printed rows themselves under two implementable readings; f_2
is (30). The three GCA schemes differ in the
reference point of the turn decision (own position, or the group centroid for the
conflict-free scheme) and in the cohesion-enhancement boundary.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from swarmstab.derivations.avoidance import TURN_SECTORS
from swarmstab.derivations.paper import TURN_TABLE_28
from swarmstab.stability.angles import wrap

#: Columns of a row of :func:`turn_rows`.
TURN_COLUMNS = ("lo", "hi", "lo_inclusive", "hi_inclusive", "coordinate", "at_or_above",
                "reference", "value")


def _row(lo: float, hi: float, lo_inc: bool, hi_inc: bool, coordinate: str, at_or_above: bool,
         reference: str, value: int) -> list[float]:
    two_pi = 2 * np.pi
    return [float(np.remainder(lo, two_pi)), float(np.remainder(hi, two_pi)), float(lo_inc),
            float(hi_inc), 0.0 if coordinate == "x" else 1.0, float(at_or_above),
            0.0 if reference.startswith("X") else 1.0, float(value)]


@lru_cache(maxsize=4)
def turn_rows(reading: str = "prose") -> np.ndarray:
    """The rows of f_1 (28) under a reading, shape ``(rows, 8)`` (:data:`TURN_COLUMNS`).

    A row reads: ``f_1 = value`` if the heading lies in ``[lo, hi]`` (ends in ``[0, 2 pi)``,
    the interval wrapping through 0 when ``hi < lo``; each end open or closed) and the
    compared coordinate of the UAV (x or y) is at or above (or below) the alien centroid's
    reference coordinate (X_ca or Y_ca). ``prose``: two rows per sector of
    :data:`~swarmstab.derivations.avoidance.TURN_SECTORS` (the prose rule); ``printed-first``
    and ``printed-last``: the rows of :data:`~swarmstab.derivations.paper.TURN_TABLE_28` as
    printed.
    """
    rows = []
    if reading == "prose":
        for sec in TURN_SECTORS:
            for above in (True, False):
                rows.append(_row(float(sec.lo), float(sec.hi), True, False, sec.coordinate,
                                 above, sec.coordinate.upper(),
                                 sec.value_if_ge if above else -sec.value_if_ge))
    elif reading in ("printed-first", "printed-last"):
        for r in TURN_TABLE_28:
            rows.append(_row(float(r.lo), float(r.hi), r.lo_inclusive, r.hi_inclusive,
                             r.coordinate, r.comparison == ">=", r.reference, r.value))
    else:
        raise ValueError(f"unknown turn_table reading {reading!r}")
    return np.array(rows)


def turn_direction(heading: np.ndarray, reference: np.ndarray, alien_centroid: np.ndarray,
                   reading: str = "prose") -> np.ndarray:
    """f_1 of (28) for headings (rad) and reference positions against the alien centroid.

    Positions are component-first, shape ``(3, M)``. The rows of :func:`turn_rows` are
    evaluated in order; the first matching row wins (``prose``, ``printed-first``) or the
    last (``printed-last``); f_1 = 0 where no row matches (the prose rows tile the circle).
    """
    rows = turn_rows(reading)
    h = np.remainder(heading, 2 * np.pi)
    f1 = np.zeros(np.shape(heading))
    matched = np.zeros(np.shape(heading), dtype=bool)
    last = reading == "printed-last"
    for lo, hi, lo_inc, hi_inc, coord, above, ref, value in rows:
        after = (h > lo) | ((lo_inc == 1.0) & (h == lo))
        before = (h < hi) | ((hi_inc == 1.0) & (h == hi))
        inside = (after & before) if lo < hi else (after | before)
        own = reference[int(coord)]
        other = alien_centroid[int(ref)]
        side = (own >= other) if above == 1.0 else (own < other)
        hit = inside & side
        if not last:
            hit &= ~matched
        f1 = np.where(hit, value, f1)
        matched |= hit
    return f1


def pitch_direction(reference_z: np.ndarray, alien_z: np.ndarray) -> np.ndarray:
    """f_2 of (30)."""
    return np.where(reference_z >= alien_z, 1.0, -1.0)


@dataclass(frozen=True)
class AvoidanceCommand:
    """Per-UAV avoidance output.

    ``w_av`` is the weight (26) (0 or 1) times the scheme's gating; ``psi``/``theta`` the
    avoidance angles (27), (29); ``alien`` whether any alien is sensed (weights switch);
    ``boost`` where the cohesion-enhancement scheme raises w_c; ``d_min`` the dispersion
    distance (31) for ICA.
    """

    w_av: np.ndarray
    psi: np.ndarray
    theta: np.ndarray
    alien: np.ndarray
    boost: np.ndarray
    d_min: np.ndarray


def avoidance_command(
    *,
    mode: str,
    scheme: str,
    positions: np.ndarray,
    psi_ref: np.ndarray,
    theta_ref: np.ndarray,
    alien_offset: np.ndarray,
    alien_count: np.ndarray,
    own_offset: np.ndarray,
    own_count: np.ndarray,
    rho_col: float,
    rho_exp: float,
    d_min: float,
    d1: float,
    d2: float,
    boundary_h: float,
    boundary_v: float,
    theta_max: float,
    vertical: bool,
    turn_table: str = "prose",
) -> AvoidanceCommand:
    """Compute (26)-(31) for every UAV.

    ``alien_offset`` is the offset to the centroid of the aliens sensed within ``rho``
    (``alien_count`` of them); ``own_offset`` the offset to the centroid of the own-group
    neighbours (``own_count``). Positions and offsets are component-first, ``(3, M)``.
    """
    size = positions.shape[1]
    alien = alien_count > 0
    dist = np.sqrt(alien_offset[0] ** 2 + alien_offset[1] ** 2 + alien_offset[2] ** 2)
    w_av = (alien & (dist <= rho_col)).astype(float)  # (26), the norm reading
    centroid = positions + alien_offset
    if scheme == "conflict-free":  # decide on the group centroid (self included)
        reference = positions + own_offset * (own_count / (own_count + 1.0))
    else:
        reference = positions
    f1 = turn_direction(psi_ref, reference, centroid, turn_table)
    f2 = pitch_direction(reference[2], centroid[2])
    psi = wrap(psi_ref + f1 * np.pi / 2)  # (27)
    theta = np.clip(theta_ref + f2 * np.pi / 2, -theta_max, theta_max)  # (29), pitch limit
    if not vertical:
        theta = np.zeros(size)
    boost = np.zeros(size, dtype=bool)
    if mode == "gca" and scheme == "cohesion-enhancement":
        out_h = np.hypot(own_offset[0], own_offset[1]) > boundary_h
        out_v = np.abs(own_offset[2]) > boundary_v
        boost = alien & (own_count > 0) & (out_h | out_v)
        w_av = np.where(boost, 0.0, w_av)
    if mode == "ica":
        dmin = np.where(alien & (dist <= rho_exp), d1, d2)  # (31), d1 > d2
    else:
        dmin = np.full(size, d_min)
    if mode == "none":
        w_av = np.zeros(size)
        alien = np.zeros(size, dtype=bool)
    return AvoidanceCommand(w_av, psi, theta, alien, boost, dmin)
