"""The five rules (12)-(25) evaluated for every UAV of a batch at once, on a pair list.

Every function works on flat arrays over the ``M = B * N`` UAVs of a batch and on the
perceived directed pairs of :class:`Perception`; sums over neighbours are ``np.bincount``
segment sums, so the cost is linear in the number of pairs.

:data:`RULES` is the one table of the rules: name, weight field, equations and the function
that turns a :class:`Neighbourhood` into required angles. The simulator, the weight vectors of
both backends and the baseline read it; adding a rule touches this table, its function, its
oracle in :mod:`swarmstab.stability.baseline`, the compiled kernel and its test.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from swarmstab.stability.angles import azimuth, circular_mean, direction_angles
from swarmstab.stability.streams import GOLDEN, splitmix64

#: Offsets shorter than this have no direction: a rule aimed at them is inactive
#: (coincident UAVs, R = 0).
COINCIDENT = 1e-9



@dataclass(frozen=True)
class Perception:
    """What each UAV senses at one evaluation.

    Attributes
    ----------
    I, J
        Directed pairs ``I -> J`` whose perceived distance is within the sensing range.
    D
        Perceived offsets ``P_J + noise_J - P_I``, component-first: shape ``(3, pairs)``.
    dist
        ``|D|``.
    size
        Number of UAVs ``M``.
    """

    I: np.ndarray
    J: np.ndarray
    D: np.ndarray
    dist: np.ndarray
    size: int


def segment_sum(index: np.ndarray, values: np.ndarray, size: int) -> np.ndarray:
    """Sum ``values`` into ``size`` bins by ``index`` (in input order: deterministic)."""
    return np.bincount(index, weights=values, minlength=size).astype(float, copy=False)


def offset_sums(p: Perception, mask: np.ndarray | None = None
                ) -> tuple[np.ndarray, np.ndarray]:
    """Sum of the offsets (shape ``(3, M)``) of each UAV's pairs (all, or those selected by
    ``mask``), and their count."""
    idx = p.I if mask is None else p.I[mask]
    D = p.D if mask is None else np.compress(mask, p.D, axis=1)
    count = np.bincount(idx, minlength=p.size).astype(float)
    return np.vstack([segment_sum(idx, D[c], p.size) for c in range(3)]), count


def as_mean(total: np.ndarray, count: np.ndarray) -> np.ndarray:
    """``total / count`` where ``count > 0``, else zero."""
    return np.divide(total, count, out=np.zeros_like(total), where=count > 0)


def mean_offset(p: Perception, mask: np.ndarray | None = None
                ) -> tuple[np.ndarray, np.ndarray]:
    """Offset (shape ``(3, M)``) from each UAV to the centroid of its pairs (all, or those
    selected by ``mask``), and their count. UAVs with no pair get a zero offset, count 0.
    """
    total, count = offset_sums(p, mask)
    return as_mean(total, count), count


def _select_min(p: Perception, score: np.ndarray) -> np.ndarray:
    """Per UAV, the pair of smallest ``score`` (ties: smallest ``J``); -1 if none."""
    best = np.full(p.size, np.inf)
    np.minimum.at(best, p.I, score)
    hit = np.nonzero(score == best[p.I])[0]
    if len(hit) and np.bincount(p.I[hit], minlength=p.size).max() > 1:  # ties: smallest J
        first_j = np.full(p.size, np.iinfo(np.int64).max)
        np.minimum.at(first_j, p.I[hit], p.J[hit])
        hit = hit[p.J[hit] == first_j[p.I[hit]]]
    chosen = np.full(p.size, -1, dtype=np.int64)
    chosen[p.I[hit]] = hit
    return chosen


def nearest_pair(p: Perception) -> np.ndarray:
    """Index of the pair to the nearest neighbour of each UAV (-1 if none)."""
    return _select_min(p, p.dist)


def hashed_scores(keys: np.ndarray, targets: np.ndarray) -> np.ndarray:
    """SplitMix64 of ``key xor golden * target``: a per-(key, target) pseudo-random score.

    Used to pick the random neighbour: the pick depends only on the UAV's drawn key and the
    neighbour's label, not on the order in which pairs are evaluated.
    """
    with np.errstate(over="ignore"):
        z = splitmix64(keys ^ (targets.astype(np.uint64) * GOLDEN))
    return (z >> np.uint64(11)).astype(float)


def random_pair(p: Perception, keys: np.ndarray, labels: np.ndarray) -> np.ndarray:
    """Index of the pair to a random neighbour (-1 if none).

    ``keys`` (uint64 per UAV) are drawn from the seeded stream at each redraw; ``labels``
    (per UAV) name the neighbours independently of the batch layout.
    """
    return _select_min(p, hashed_scores(keys[p.I], labels[p.J]))


@dataclass(frozen=True)
class RuleTargets:
    """Required angles and activity of one rule for every UAV."""

    psi: np.ndarray
    theta: np.ndarray
    active: np.ndarray


@dataclass(frozen=True)
class Readings:
    """How the rules read the paper where it is ambiguous (the scenario's fields of the same
    names; :class:`~swarmstab.stability.scenario.Scenario` documents each level)."""

    azimuth: str = "atan2"
    angle_mean: str = "circular"
    eq22: str = "corrected"
    dispersion: str = "centroid"

    @classmethod
    def of(cls, scenario: object) -> Readings:
        """The readings of a scenario."""
        return cls(**{name: getattr(scenario, name) for name in
                      ("azimuth", "angle_mean", "eq22", "dispersion")})


def toward(offset: np.ndarray, active: np.ndarray, reading: str = "atan2") -> RuleTargets:
    """Pursue the point at ``offset`` (shape ``(3, M)``): (12)-(13), (20)-(21); ``reading``
    is the azimuth reading (:func:`~swarmstab.stability.angles.azimuth`).

    A point at zero distance has no direction: the rule is then inactive.
    """
    psi, theta = direction_angles(offset[0], offset[1], offset[2], reading)
    length = np.sqrt(offset[0] ** 2 + offset[1] ** 2 + offset[2] ** 2)
    return RuleTargets(psi, theta, active & (length > COINCIDENT))


def away(offset: np.ndarray, active: np.ndarray, readings: Readings = Readings()
         ) -> RuleTargets:
    """Move away from the point at ``offset``: dispersion (22)-(23). With ``eq22 =
    'printed'`` the azimuth is that of ``(dx, -dy)`` (the printed ratio), the elevation away."""
    if readings.eq22 == "printed":
        return toward(offset * np.array([[1.0], [-1.0], [-1.0]]), active, readings.azimuth)
    return toward(-offset, active, readings.azimuth)


def following(p: Perception, nearest: np.ndarray, random: np.ndarray, own_psi: np.ndarray,
              readings: Readings = Readings()) -> RuleTargets:
    """(14)-(19): mean of the directions to the nearest and a random neighbour (the
    circular mean, or with ``readings`` the arithmetic mean and/or arctan azimuths).

    Inactive with no neighbour, or when the nearest one coincides with the UAV.
    """
    if p.D.shape[1] == 0:  # nobody in range: the rule is inactive
        return RuleTargets(own_psi.copy(), np.zeros_like(own_psi), nearest >= 0)
    n_idx = np.where(nearest >= 0, nearest, 0)
    active = (nearest >= 0) & (p.dist[n_idx] > COINCIDENT)
    r_idx = np.where(random >= 0, random, n_idx)
    dn, dr = np.take(p.D, n_idx, axis=1), np.take(p.D, r_idx, axis=1)
    hn, hr = np.hypot(dn[0], dn[1]), np.hypot(dr[0], dr[1])
    theta = 0.5 * (np.arctan2(dn[2], hn) + np.arctan2(dr[2], hr))
    if readings.azimuth != "atan2" or readings.angle_mean != "circular":
        pn, pr = azimuth(dn[0], dn[1], readings.azimuth), azimuth(dr[0], dr[1], readings.azimuth)
        if readings.angle_mean == "arithmetic":
            return RuleTargets(0.5 * (pn + pr), theta, active)
        return RuleTargets(circular_mean(np.sin(pn) + np.sin(pr), np.cos(pn) + np.cos(pr), pn),
                           theta, active)
    # circular mean of the two azimuths = direction of the sum of their unit vectors
    sx = np.divide(dn[0], hn, out=np.ones_like(hn), where=hn > 0)
    sy = np.divide(dn[1], hn, out=np.zeros_like(hn), where=hn > 0)
    sx += np.divide(dr[0], hr, out=np.ones_like(hr), where=hr > 0)
    sy += np.divide(dr[1], hr, out=np.zeros_like(hr), where=hr > 0)
    psi_n = np.arctan2(dn[1], dn[0])
    psi = circular_mean(sy, sx, psi_n)
    return RuleTargets(psi, theta, active)


def alignment(p: Perception, psi: np.ndarray, theta: np.ndarray, mean: str = "circular"
              ) -> RuleTargets:
    """(24)-(25): mean heading (circular, or ``arithmetic`` as printed) and mean pitch of the
    neighbours (all pairs of ``p``)."""
    idx, j = p.I, p.J
    count = np.bincount(idx, minlength=p.size).astype(float)
    s = segment_sum(idx, np.sin(psi)[j], p.size)
    c = segment_sum(idx, np.cos(psi)[j], p.size)
    t = segment_sum(idx, theta[j], p.size)
    active = count > 0
    mean_theta = np.divide(t, count, out=np.zeros(p.size), where=active)
    if mean == "arithmetic":
        total = segment_sum(idx, psi[j], p.size)
        return RuleTargets(np.divide(total, count, out=psi.copy(), where=active), mean_theta,
                           active)
    return RuleTargets(circular_mean(s, c, psi), mean_theta, active)


@dataclass(frozen=True)
class Neighbourhood:
    """What the rules of one evaluation see, shared by all of them.

    ``own`` holds the own-group pairs within rho; ``own_sum``/``own_n`` their offset sums and
    counts, ``close_sum``/``close_n`` those closer than the dispersion distance (``close``:
    which pairs of ``own`` they are), ``to_home`` the offset to the homing source (all
    component-first ``(3, M)``); ``psi``/``theta`` the UAVs' angles; ``keys``/``labels`` the
    following rule's draw; ``cohesion_zone`` and ``readings`` the scenario's.
    """

    own: Perception
    own_sum: np.ndarray
    own_n: np.ndarray
    close_sum: np.ndarray
    close_n: np.ndarray
    to_home: np.ndarray
    psi: np.ndarray
    theta: np.ndarray
    keys: np.ndarray
    labels: np.ndarray
    cohesion_zone: str
    close: np.ndarray
    readings: Readings


def cohesion_targets(n: Neighbourhood) -> RuleTargets:
    """(12)-(13): pursue the centroid of the neighbours (beyond d_min, or all of them)."""
    if n.cohesion_zone == "all":
        return toward(as_mean(n.own_sum, n.own_n), n.own_n > 0, n.readings.azimuth)
    count = n.own_n - n.close_n
    return toward(as_mean(n.own_sum - n.close_sum, count), count > 0, n.readings.azimuth)


def following_targets(n: Neighbourhood) -> RuleTargets:
    """(14)-(19): the nearest and a random neighbour."""
    return following(n.own, nearest_pair(n.own), random_pair(n.own, n.keys, n.labels), n.psi,
                     n.readings)


def homing_targets(n: Neighbourhood) -> RuleTargets:
    """(20)-(21): pursue the homing source."""
    return toward(n.to_home, np.ones(n.psi.shape, dtype=bool), n.readings.azimuth)


def dispersion_point(n: Neighbourhood) -> tuple[np.ndarray, np.ndarray]:
    """Offset to the point dispersion flees (``readings.dispersion``: the centroid of the
    neighbours inside d_min (22), the nearest of them, or their inverse-square weighted
    centroid) and whether there is one."""
    kind = n.readings.dispersion
    if kind == "centroid":
        return as_mean(n.close_sum, n.close_n), n.close_n > 0
    p = n.own
    if kind == "nearest":
        pick = nearest_pair(p)
        has = pick >= 0
        if p.D.shape[1] == 0:
            return np.zeros((3, p.size)), has
        idx = np.where(has, pick, 0)
        has &= n.close[idx]
        return np.where(has, np.take(p.D, idx, axis=1), 0.0), has
    keep = n.close & (p.dist > COINCIDENT)
    w = np.divide(1.0, p.dist * p.dist, out=np.zeros_like(p.dist), where=keep)
    total = np.vstack([segment_sum(p.I, w * p.D[c], p.size) for c in range(3)])
    weight = segment_sum(p.I, w, p.size)
    return as_mean(total, weight), weight > 0


def dispersion_targets(n: Neighbourhood) -> RuleTargets:
    """(22)-(23): away from the point of :func:`dispersion_point` (as printed: the centroid
    of the neighbours inside d_min)."""
    offset, has = dispersion_point(n)
    return away(offset, has, n.readings)


def alignment_targets(n: Neighbourhood) -> RuleTargets:
    """(24)-(25): the neighbours' mean heading and pitch."""
    return alignment(n.own, n.psi, n.theta, n.readings.angle_mean)


@dataclass(frozen=True)
class Rule:
    """One rule of the superposition (10)-(11)."""

    name: str
    weight: str
    equations: str
    targets: Callable[[Neighbourhood], RuleTargets]


#: The rules in the order of the superposition (and of every weight vector).
RULES: tuple[Rule, ...] = (
    Rule("cohesion", "w_c", "(12)-(13)", cohesion_targets),
    Rule("following", "w_f", "(14)-(19)", following_targets),
    Rule("homing", "w_h", "(20)-(21)", homing_targets),
    Rule("dispersion", "w_d", "(22)-(23)", dispersion_targets),
    Rule("alignment", "w_a", "(24)-(25)", alignment_targets),
)
#: Weight fields in the order of a weight vector: the rules, then avoidance.
WEIGHT_ORDER: tuple[str, ...] = (*(r.weight for r in RULES), "w_av")
#: Index of each weight in a weight vector.
WEIGHT_INDEX: dict[str, int] = {name: i for i, name in enumerate(WEIGHT_ORDER)}


def weight_vector(weights: object) -> np.ndarray:
    """The weights of a :class:`~swarmstab.stability.scenario.Weights` in
    :data:`WEIGHT_ORDER`."""
    return np.array([float(getattr(weights, name)) for name in WEIGHT_ORDER])
