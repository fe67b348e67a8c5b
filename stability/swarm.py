"""The nonlinear N-UAV swarm simulator (sections 2, 3 and 5 of the paper).

It integrates the inertial per-UAV state ``(x, y, z, psi, theta)`` with the kinematics
(1)-(5), the pursuit law (6)-(9) and the superposition (10)-(11) of the five rules and the
avoidance rule; it never integrates the relative equations of section 4. Everything is
vectorised over the UAVs and over a leading batch axis of independent runs.

Integration is fixed-step RK4 with the rules evaluated at every stage (the faithful ODE), or
``sampled`` (commands computed at the step start and held). Perceived-position noise, the
following rule's random draw and the avoidance memory are held over a step.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from swarmstab.derivations.errors import InputError
from swarmstab.stability import compiled
from swarmstab.stability.angles import wrap
from swarmstab.stability.avoidance import avoidance_command
from swarmstab.stability.integrate import rk4_step
from swarmstab.stability.neighbours import (
    PairList,
    SplitPairs,
    all_pairs,
    kdtree_pairs,
    split_by_group,
    uses_kdtree,
)
from swarmstab.stability.rules import (
    RULES,
    WEIGHT_INDEX,
    Neighbourhood,
    Perception,
    Readings,
    as_mean,
    mean_offset,
    offset_sums,
    weight_vector,
)
from swarmstab.stability.scenario import Scenario, Weights


@dataclass(frozen=True)
class Layout:
    """Static per-UAV arrays of a scenario (the same for every run of a batch)."""

    n: int
    group: np.ndarray  # (N,) group index
    n_groups: int
    home: np.ndarray  # (N, 3) homing signal source
    course: np.ndarray  # (N, 2) original heading and pitch of the UAV's group (rad)


def group_centre(sc: Scenario, g_index: int) -> np.ndarray:
    """Centre of group ``g_index``: groups after the first are shifted by ``(-Y_D, -Z_D)``;
    in 2D the altitude is zero."""
    g = sc.groups[g_index]
    dy, dz = (-sc.y_offset, -sc.z_offset) if g_index > 0 else (0.0, 0.0)
    return np.array([g.x, g.y + dy, (g.z + dz) if sc.dims == 3 else 0.0])


def layout_of(sc: Scenario) -> Layout:
    """Group membership, homing sources and original courses of ``sc``."""
    group, home, course = [], [], []
    for g_index, g in enumerate(sc.groups):
        h, p = np.radians(g.heading_deg), np.radians(g.pitch_deg if sc.dims == 3 else 0.0)
        centre = group_centre(sc, g_index)
        direction = np.array([np.cos(p) * np.cos(h), np.cos(p) * np.sin(h), np.sin(p)])
        for _ in range(g.size):
            group.append(g_index)
            home.append(centre + g.home_distance * direction)
            course.append((h, p))
    return Layout(len(group), np.array(group), len(sc.groups), np.array(home), np.array(course))


def _place_group(sc: Scenario, g_index: int, rng: np.random.Generator) -> list[np.ndarray]:
    """Rejection-sample one group's positions: uniform in the disc/ball, ``min_spacing`` apart.

    Each try draws one uniform 3-vector; a try is kept when it lies in the unit ball and no
    placed UAV is closer than ``min_spacing``. Placed UAVs are hashed into cells of side
    at least ``min_spacing``, so only the neighbouring cells are compared (the same decisions as
    comparing with every placed UAV, in time linear in the group size).
    """
    g = sc.groups[g_index]
    centre = group_centre(sc, g_index)
    placed: list[np.ndarray] = []
    cells: dict[tuple[int, ...], list[int]] = {}
    side = g.min_spacing
    cell_side = max(side, (g.spread + 1.0) * 1e-3)  # any cell >= side is exact; bounded count
    around = [np.array(o) for o in np.ndindex(3, 3, 3)]
    tries = 0
    while len(placed) < g.size:
        tries += 1
        if tries > (2000 * g.size if g.size <= 1000 else 200 * g.size):
            raise InputError(f"group {g.name!r}: cannot place {g.size} UAVs "
                             f"{g.min_spacing} m apart within spread {g.spread} m")
        u = rng.uniform(-1.0, 1.0, 3)
        if sc.dims == 2:
            u[2] = 0.0
        if u @ u > 1.0:
            continue
        p = centre + g.spread * u
        if side > 0:
            cell = np.floor(p / cell_side).astype(np.int64)
            near = (q for o in around for q in cells.get(tuple(cell + o - 1), ()))
            if any(np.linalg.norm(p - placed[q]) < side for q in near):
                continue
            cells.setdefault(tuple(cell), []).append(len(placed))
        placed.append(p)
    return placed


def initial_state(sc: Scenario, rng: np.random.Generator) -> np.ndarray:
    """Draw one run's initial states, shape ``(N, 5)``, from the groups' recipes.

    Positions are uniform in a disc (2D) or ball (3D) of radius ``spread`` with at least
    ``min_spacing`` between UAVs of a group (rejection sampling, :func:`_place_group`);
    headings uniform within ``heading_spread_deg`` of the group's heading.
    """
    rows = []
    for g_index, g in enumerate(sc.groups):
        placed = _place_group(sc, g_index, rng)
        spread = np.radians(g.heading_spread_deg)
        for p in placed:
            psi = np.radians(g.heading_deg) + rng.uniform(-spread, spread)
            theta = np.radians(g.pitch_deg) if sc.dims == 3 else 0.0
            rows.append([p[0], p[1], p[2], psi, theta])
    out = np.array(rows, dtype=float)
    out[:, 3] = wrap(out[:, 3])
    return out


@dataclass
class StepContext:
    """Inputs held over one step: pairs, perceived-position noise, following keys, memory.

    Build it with :meth:`SwarmModel.context` (the one place that does).
    """

    pairs: SplitPairs
    noise: np.ndarray  # (M, 3)
    keys: np.ndarray  # (M,) uint64
    psi_ref: np.ndarray  # (M,) avoidance reference heading ('original')
    theta_ref: np.ndarray
    diagnostics: dict[str, np.ndarray] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.noise_t = np.ascontiguousarray(self.noise.T)  # (3, M), for the pair gathers


class SwarmModel:
    """Closed-loop rates of a batch of ``B`` runs of one scenario (the NumPy reference).

    ``PAIR_REUSE`` is the number of steps a k-d tree pair list is reused without noise.

    Parameters
    ----------
    scenario
        The case.
    runs
        Batch size ``B``.
    """

    PAIR_REUSE = 5

    def __init__(self, scenario: Scenario, runs: int) -> None:
        self.sc = scenario
        self.layout = layout_of(scenario)
        self.B, self.N = runs, self.layout.n
        self.M = self.B * self.N
        self.group = np.tile(self.layout.group, runs)
        self.run = np.repeat(np.arange(runs), self.N)
        self.label = np.tile(np.arange(self.N, dtype=np.uint64), runs)
        self.home = np.ascontiguousarray(np.tile(self.layout.home, (runs, 1)).T)  # (3, M)
        self.vertical = scenario.dims == 3
        self.theta_max = np.radians(scenario.theta_max_deg)
        self.w_nominal, self.w_alien = weight_vectors(scenario)
        #: rules with a non-zero weight in either set (the others are not evaluated)
        self.rule_used = rules_in_use(scenario, self.w_nominal, self.w_alien)
        self._pairs_cache: tuple[int, SplitPairs | None] = (-1, None)
        self._dense_pairs: SplitPairs | None = None
        self._kinematics = compiled.agent_kinematics()
        self.readings = Readings.of(scenario)
        self.kdtree = uses_kdtree(self.N, scenario.neighbour_search, scenario.dense_limit)
        #: the safety filter's table (:mod:`swarmstab.stability.safety`), or None without it
        self.safety = None
        if scenario.safety == "hj":
            from swarmstab.stability.safety import filter_table

            self.safety = filter_table(scenario)

    # --- neighbour pairs -----------------------------------------------------------------
    def pairs_for_step(self, X: np.ndarray, noise: np.ndarray, step: int = 0) -> SplitPairs:
        """Pairs that can come within sensing range during the coming step, sorted by
        ``(I, J)`` (so sums over neighbours run in the same order whatever the search).

        With a k-d tree the list is a Verlet list: built with a skin that covers
        :attr:`PAIR_REUSE` steps (a pair's distance changes by at most ``2 V dt`` a step) and
        reused for them while there is no position noise; with noise it is rebuilt every step
        and the skin also covers the largest perceived offset ``|noise_J|`` of the run.
        """
        if not self.kdtree:
            if self._dense_pairs is None:
                self._dense_pairs = split_by_group(all_pairs(self.B, self.N), self.group)
            return self._dense_pairs
        reuse = self.PAIR_REUSE if self.sc.sigma == 0 else 1
        built, cached = self._pairs_cache
        if cached is not None and 0 <= step - built < reuse:
            return cached
        skin = np.full(self.B, 2.0 * self.sc.V * self.sc.dt * reuse)
        if self.sc.sigma > 0:
            skin += np.linalg.norm(noise, axis=1).reshape(self.B, self.N).max(axis=1)
        found = kdtree_pairs(X[:, :3].reshape(self.B, self.N, 3), self.sc.rho + skin + 1e-9)
        pairs = split_by_group(found, self.group)
        self._pairs_cache = (step, pairs)
        return pairs

    def context(self, X: np.ndarray, step: int, noise: np.ndarray, keys: np.ndarray,
                psi_ref: np.ndarray, theta_ref: np.ndarray) -> StepContext:
        """The inputs held over step ``step`` (the one place a :class:`StepContext` is made)."""
        return StepContext(self.pairs_for_step(X, noise, step), noise, keys, psi_ref, theta_ref)

    # --- the rates ------------------------------------------------------------------------
    def _perceive(self, P: np.ndarray, seen: np.ndarray, pairs: PairList) -> Perception:
        """Perceived offsets of ``pairs`` kept within rho (every rule and (26)-(31) use only
        UAVs sensed within rho)."""
        D = np.take(seen, pairs.J, axis=1) - np.take(P, pairs.I, axis=1)
        dist = np.sqrt(D[0] * D[0] + D[1] * D[1] + D[2] * D[2])
        keep = np.nonzero(dist <= self.sc.rho)[0]
        return Perception(pairs.I[keep], pairs.J[keep], np.take(D, keep, axis=1), dist[keep],
                          self.M)

    def commands(self, X: np.ndarray, ctx: StepContext) -> tuple[np.ndarray, np.ndarray]:
        """Horizontal and vertical accelerations ``(eta_H, eta_V)`` of every UAV."""
        sc = self.sc
        S = np.ascontiguousarray(X.T)  # component-first: contiguous rows
        P, psi, theta = S[:3], S[3], S[4]
        seen = P + ctx.noise_t
        own = self._perceive(P, seen, ctx.pairs.own)  # own-group neighbours within rho
        aliens = self._perceive(P, seen, ctx.pairs.alien)  # aliens within rho
        alien_off, alien_n = mean_offset(aliens)
        if sc.avoid_reference == "original":
            psi_ref, theta_ref = ctx.psi_ref, ctx.theta_ref
        else:
            psi_ref, theta_ref = psi, theta
        own_sum, own_n = offset_sums(own)
        own_off = as_mean(own_sum, own_n)  # the group as sensed: scheme decisions
        av = avoidance_command(
            mode=sc.avoidance, scheme=sc.scheme, positions=P, psi_ref=psi_ref,
            theta_ref=theta_ref, alien_offset=alien_off, alien_count=alien_n,
            own_offset=own_off, own_count=own_n, rho_col=sc.collision_range,
            rho_exp=sc.expansion_range, d_min=sc.d_min, d1=sc.d1, d2=sc.d2,
            boundary_h=sc.boundary_h, boundary_v=sc.boundary_v, theta_max=self.theta_max,
            vertical=self.vertical, turn_table=sc.turn_table,
        )
        # neighbours inside d_min (dispersion) and beyond it (cohesion's default zone)
        close = own.dist < av.d_min[own.I]
        close_sum, close_n = offset_sums(own, close)
        hood = Neighbourhood(own, own_sum, own_n, close_sum, close_n, self.home - P, psi,
                             theta, ctx.keys, self.label, sc.cohesion_zone, close,
                             self.readings)
        W = np.where(av.alien, self.w_alien[:, None], self.w_nominal[:, None])  # (6, M)
        W[WEIGHT_INDEX["w_c"]] = np.where(av.boost, sc.w_c_boost, W[WEIGHT_INDEX["w_c"]])
        w_av = W[WEIGHT_INDEX["w_av"]]
        dpsi = w_av * av.w_av * wrap(av.psi - psi)
        dtheta = w_av * av.w_av * (av.theta - theta)
        for r, rule in enumerate(RULES):
            if not self.rule_used[r]:
                continue
            tg = rule.targets(hood)
            on = W[r] * tg.active
            dpsi += on * wrap(tg.psi - psi)
            dtheta += on * (np.clip(tg.theta, -self.theta_max, self.theta_max) - theta)
        if not self.vertical:
            dtheta = np.zeros(self.M)
        eta_H = np.clip(sc.k * dpsi, -sc.eta_H_max, sc.eta_H_max)
        eta_V = np.clip(sc.k * dtheta, -sc.eta_V_max, sc.eta_V_max)
        ctx.diagnostics = {"alien": av.alien, "w_av": av.w_av}
        if self.safety is not None:
            eta_H, ctx.diagnostics["override"] = self._filter(eta_H, own, aliens, psi)
        return eta_H, eta_V

    def _filter(self, eta_H: np.ndarray, own: Perception, aliens: Perception,
                psi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The safety filter over the rules' ``eta_H``, on every UAV sensed within rho (own
        group and aliens, in ascending ``(I, J)`` as the compiled kernel reads them)."""
        from swarmstab.stability.safety import filter_commands

        I = np.concatenate([own.I, aliens.I])
        J = np.concatenate([own.J, aliens.J])
        order = np.lexsort((J, I))
        D = np.concatenate([own.D, aliens.D], axis=1)[:, order]
        assert self.safety is not None
        return filter_commands(self.safety, eta_H, I[order], J[order], D, psi)

    def kinematics(self, X: np.ndarray, eta_H: np.ndarray, eta_V: np.ndarray) -> np.ndarray:
        """Equations (1)-(5) for all UAVs: the derived agent model, lambdified."""
        out = np.empty_like(X)
        rates = self._kinematics(X[:, 3], X[:, 4], self.sc.V, eta_H, eta_V)
        for c in range(5):
            out[:, c] = rates[c]
        return out

    def rates(self, X: np.ndarray, ctx: StepContext) -> np.ndarray:
        """Closed-loop rates of the flat state ``X`` (shape ``(M, 5)``)."""
        return self.kinematics(X, *self.commands(X, ctx))

    def step(self, X: np.ndarray, ctx: StepContext) -> np.ndarray:
        """One RK4 step of length ``dt`` (rules at every stage, or held in ``sampled``);
        ``ctx.diagnostics`` keeps the step-start evaluation."""
        if self.sc.integrator == "sampled":
            eta = self.commands(X, ctx)
            f: Callable[[np.ndarray], np.ndarray] = lambda Y: self.kinematics(Y, *eta)  # noqa: E731
            Y = rk4_step(f, X, self.sc.dt)
        else:
            start: dict[str, np.ndarray] = {}

            def f(Y: np.ndarray) -> np.ndarray:
                out = self.rates(Y, ctx)
                if not start:
                    start.update(ctx.diagnostics)
                return out

            Y = rk4_step(f, X, self.sc.dt)
            ctx.diagnostics = start
        Y[:, 3] = wrap(Y[:, 3])
        Y[:, 4] = np.clip(Y[:, 4], -self.theta_max, self.theta_max)
        return Y


def weight_vectors(sc: Scenario) -> tuple[np.ndarray, np.ndarray]:
    """Nominal and "alien detected" weight vectors (:data:`WEIGHT_ORDER`); ICA replaces the
    alien cohesion weight by ``ica_w_c`` (section 3.2)."""
    alien = sc.alien_weights
    if sc.avoidance == "ica":
        alien = Weights(**{**alien.__dict__, "w_c": sc.ica_w_c})
    return weight_vector(sc.weights), weight_vector(alien)


def rules_in_use(sc: Scenario, w_nominal: np.ndarray, w_alien: np.ndarray) -> np.ndarray:
    """Per rule of :data:`RULES`: whether any weight set gives it a non-zero weight."""
    used = (w_nominal[:len(RULES)] > 0) | (w_alien[:len(RULES)] > 0)
    if sc.avoidance == "gca" and sc.scheme == "cohesion-enhancement":
        used[WEIGHT_INDEX["w_c"]] |= sc.w_c_boost > 0
    return used
