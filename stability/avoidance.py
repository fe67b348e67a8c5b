"""Group-wise (GCA, section 3.1) and individual (ICA, section 3.2) collision avoidance.

The turn direction f_1 of (28) comes from the sector table of
:data:`swarmstab.derivations.avoidance.TURN_SECTORS` (the prose reading of the garbled printed
table), turned into a vectorised lookup here; f_2 is (30). The three GCA schemes differ in the
reference point of the turn decision (own position, or the group centroid for the
conflict-free scheme) and in the cohesion-enhancement boundary.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from swarmstab.derivations.avoidance import TURN_SECTORS
from swarmstab.stability.angles import wrap


@lru_cache(maxsize=1)
def sector_table() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Lower bounds, compared axis (0 = x, 1 = y) and f_1-if-at-or-above, per sector."""
    lo = np.array([float(s.lo) for s in TURN_SECTORS])
    axis = np.array([0 if s.coordinate == "x" else 1 for s in TURN_SECTORS])
    value = np.array([s.value_if_ge for s in TURN_SECTORS], dtype=float)
    order = np.argsort(lo)
    return lo[order], axis[order], value[order]


def turn_direction(heading: np.ndarray, reference: np.ndarray, alien_centroid: np.ndarray
                   ) -> np.ndarray:
    """f_1 of (28) for headings (rad) and reference positions against the alien centroid.

    Positions are component-first, shape ``(3, M)``.
    """
    lo, axis, value = sector_table()
    h = np.mod(heading - lo[0], 2 * np.pi) + lo[0]  # into [lo_0, lo_0 + 2 pi)
    sector = np.searchsorted(lo, h, side="right") - 1
    offset = np.where(axis[sector] == 0, reference[0] - alien_centroid[0],
                      reference[1] - alien_centroid[1])
    return np.where(offset >= 0, value[sector], -value[sector])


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
    f1 = turn_direction(psi_ref, reference, centroid)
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
