"""Scenarios of the nonlinear swarm simulator: frozen, validated, loadable from TOML.

A :class:`Scenario` holds everything a run needs: the groups and their initial recipe, speed,
gain, sensor ranges, rule weights (nominal and "alien detected"), the avoidance mode and GCA
scheme, load-factor limits, noise, integrator step, horizon and seed. The paper's section 5
cases ship as named presets (:data:`PRESETS`); values the paper leaves unstated are chosen here
and documented on each field.

Field names follow the paper's symbols (``V``, ``k``, ``rho``, ``d_min``, ``w_c`` ...).
Angles are given in degrees at input and held in radians inside the simulator.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field, fields
from typing import Any, ClassVar

from swarmstab.derivations.errors import InputError
from swarmstab.support.checks import check_choice, check_integer, check_number, check_text

AVOIDANCE = ("none", "gca", "ica")
COHESION_ZONES = ("beyond-d_min", "all")
SCHEMES = ("basic", "cohesion-enhancement", "conflict-free")
REFERENCES = ("current", "original")
INTEGRATORS = ("rk4", "sampled")
SEARCHES = ("auto", "all-pairs", "kdtree")
AZIMUTHS = ("atan2", "arctan")
ANGLE_MEANS = ("circular", "arithmetic")
EQ22_READINGS = ("corrected", "printed")
DISPERSIONS = ("centroid", "nearest", "inverse-square")
TURN_TABLES = ("prose", "printed-first", "printed-last")
EQ31_READINGS = ("swapped", "printed")
SAFETY = ("none", "hj")
#: The encounter modes of the safety filter's value table
#: (:data:`swarmstab.stability.reachability.MODES`).
SAFETY_MODES = ("cooperative", "non-cooperative", "adversarial")

#: Most integrator steps one run may take (a horizon/dt beyond it is refused before any work).
MAX_STEPS = 10**7
#: Largest heading (or pitch) change a step may make at the load-factor limit, rad.
MAX_TURN_PER_STEP = 0.5
#: Largest ``dt k W / V`` (W: the sum of the rule weights): the pursuit's linear rate per step.
#: RK4 is stable up to 2.78 on the negative real axis; 1 keeps its error small.
MAX_STIFFNESS = 1.0


@dataclass(frozen=True, kw_only=True)
class Weights:
    """Rule weights of the superposition (10)-(11); section 5.1's values by default.

    Parameters
    ----------
    w_c
        Cohesion (12)-(13).
    w_f
        Following (14)-(19).
    w_h
        Homing (20)-(21).
    w_d
        Dispersion (22)-(23).
    w_a
        Alignment (24)-(25); section 5 gives none, so 0.
    w_av
        Avoidance (26)-(31).

    Examples
    --------
    >>> from swarmstab.stability.scenario import Weights
    >>> round(Weights().total, 2)
    1.82
    """

    w_c: float = 0.5
    w_f: float = 0.12
    w_h: float = 0.7
    w_d: float = 0.5
    w_a: float = 0.0
    w_av: float = 0.0

    def __post_init__(self) -> None:
        for f in fields(self):
            object.__setattr__(self, f.name, check_number(f.name, getattr(self, f.name),
                                                          "weight"))

    @property
    def total(self) -> float:
        """Sum of all weights (the gain multiplier when every rule pulls the same way)."""
        return sum(getattr(self, f.name) for f in fields(self))


@dataclass(frozen=True, kw_only=True)
class Group:
    """One cluster and the recipe of its initial state.

    Parameters
    ----------
    name
        The group's name (up to 40 characters).
    size
        Number of UAVs.
    x, y, z
        Centre of the start (m).
    heading_deg, pitch_deg
        Initial heading and pitch (deg); every UAV's heading is drawn uniformly within
        ``heading_spread_deg`` of it.
    spread
        UAVs start uniformly in a disc (2D) or ball (3D) of this radius about the centre (m).
    heading_spread_deg
        Half-width of the initial headings' spread (deg).
    min_spacing
        Smallest initial distance between two UAVs of the group (m).
    home_distance
        Homing pursues a signal source this far ahead of the centre along the initial
        heading, which keeps the group on its original line of motion (m).

    Examples
    --------
    >>> from swarmstab.stability.scenario import Group
    >>> Group(name="A", size=4).spread
    150.0
    """

    name: str
    size: int
    x: float = 0.0
    y: float = 0.0
    z: float = 0.0
    heading_deg: float = 0.0
    pitch_deg: float = 0.0
    spread: float = 150.0
    heading_spread_deg: float = 10.0
    min_spacing: float = 40.0
    home_distance: float = 1.0e5

    def __post_init__(self) -> None:
        check_text("group name", self.name, 40)
        where = f"group {self.name!r}"
        check_integer(f"{where}: size", self.size)
        kinds = {"x": "coordinate", "y": "coordinate", "z": "coordinate",
                 "heading_deg": "angle", "pitch_deg": "angle", "spread": "length",
                 "heading_spread_deg": "angle_spread", "min_spacing": "length",
                 "home_distance": "range"}
        for name, kind in kinds.items():
            object.__setattr__(self, name, check_number(f"{where}: {name}", getattr(self, name),
                                                        kind))
        if abs(self.pitch_deg) >= 90:
            raise InputError(f"{where}: pitch_deg must be inside (-90, 90), "
                             f"got {self.pitch_deg!r}")

    def check_packing(self, dims: int) -> None:
        """Refuse a spacing that cannot fit: ``size`` discs (balls) of radius
        ``min_spacing/2`` may cover at most 0.85 (3D: 0.65) of the disc (ball) of radius
        ``spread + min_spacing/2``, below the densest packings (0.91, 0.74); the rejection
        sampler of the initial state says so if a feasible spacing still jams.

        Parameters
        ----------
        dims
            2 (discs) or 3 (balls).

        Raises
        ------
        InputError
            When the group cannot be packed, naming the group and its spacing.
        """
        if self.size < 2 or self.min_spacing == 0:
            return
        limit = 0.85 if dims == 2 else 0.65
        ratio = 0.5 * self.min_spacing / (self.spread + 0.5 * self.min_spacing)
        fill = self.size * ratio**dims
        if fill > limit:
            space = "disc" if dims == 2 else "ball"
            raise InputError(f"group {self.name!r}: {self.size} UAVs cannot be placed "
                             f"{self.min_spacing:g} m apart within spread {self.spread:g} m "
                             f"(they would fill {fill:.3g} of the {space}; at most "
                             f"{limit:g} can be placed at random)")


@dataclass(frozen=True, kw_only=True)
class Scenario:
    """A complete simulation case; see the module docstring. The fields are keyword-only and
    validated on construction; each value is unstated in the paper unless a section is cited.

    Parameters
    ----------
    name
        The case's name (a preset's, or ``custom``).
    groups
        The clusters (:class:`Group`: name, size, initial spread, spacing, heading).
    dims
        2 (z and pitch held at zero: the vertical law is switched off) or 3.
    V, k
        Speed (section 5: 20 m/s) and pursuit gain (m/s^2 per rad; unstated, 2.0).
    rho
        Decision sensor range (section 5: 600 m); neighbours and aliens are sensed within it.
    rho_col
        GCA/ICA avoidance range of (26); ``None`` means ``rho`` for GCA and ``rho/2`` for ICA.
    rho_exp
        ICA expansion range of (31); ``None`` means ``rho``.
    d_min
        Dispersion distance (section 5.1: 125 m; 5.2: 100 m).
    d1, d2
        ICA d_min with an alien inside / outside ``rho_exp`` (31). We read section 5's
        ``d_1 = 100, d_2 = 200`` as swapped (errata item 31): ``d1 = 200 > d2 = 100``.
    weights, alien_weights
        Nominal and "alien detected" rule weights (section 5.1 by default).
    ica_w_c
        Reduced cohesion weight of ICA when an alien is detected (section 3.2; 0.1).
    cohesion_zone
        Which neighbours cohesion (12)-(13) pursues: ``beyond-d_min`` (those farther than the
        dispersion distance, so that dispersion alone acts at short range, as the prose "it
        ensures that they do not come closer than d_min" needs) or ``all`` (every neighbour
        in rho, the literal superposition). With ``all`` and section 5's weights
        (``w_d = w_c``) cohesion cancels dispersion for a close pair and following pulls them
        together: the groups collapse.
    avoidance, scheme
        ``none|gca|ica`` and the GCA scheme ``basic|cohesion-enhancement|conflict-free``.
    avoid_reference
        Heading/pitch that (27) and (29) turn from: ``current`` (as printed) or ``original``
        (the course held when the alien was first detected).
    azimuth
        How the pursuit rules (12), (14), (16), (20), (22) take an azimuth from an offset:
        ``atan2`` (the quadrant kept; our reading) or ``arctan`` (the printed arctan of the
        ratio, in (-pi/2, pi/2): a point behind the UAV reads as one ahead).
    angle_mean
        Mean of azimuths in following (18) and alignment (24): ``circular`` (our reading) or
        ``arithmetic`` (as printed: wrong across +-pi).
    eq22
        Dispersion's direction: ``corrected`` (away from the point) or ``printed`` ((22) as
        printed: the azimuth of ``(X_C - X_i, Y_i - Y_C)``, the direction to the point
        mirrored about the x axis; the elevation (23) is away in both).
    dispersion
        The point dispersion moves away from (an extension beyond the paper's (22) for the
        readings audit): ``centroid`` of the neighbours closer than d_min (22), the
        ``nearest`` such neighbour, or their ``inverse-square`` weighted centroid (weights
        ``1/r^2``: the classic separation sum; coincident pairs give no direction and are
        left out).
    turn_table
        f_1 of (28): ``prose`` (the four-sector rule the prose describes; our reading) or
        the printed rows evaluated in order with the first (``printed-first``) or the last
        (``printed-last``) matching row winning; where no printed row matches, f_1 = 0 (no
        avoidance turn).
    eq31
        ``swapped``: (31)'s d1 > d2 is required (section 5's d1 = 100, d2 = 200 read as
        200 / 100); ``printed``: d1 and d2 are used as given (section 5's values allowed).
    boundary_h, boundary_v, w_c_boost
        Cohesion-enhancement scheme: beyond these horizontal / vertical distances from the
        centroid of its neighbours a UAV gets ``w_av = 0`` and ``w_c = w_c_boost``.
    eta_H_max, eta_V_max, theta_max_deg
        Load-factor limits (m/s^2; 0.5 g each) and pitch limit (60 deg).
    sigma
        Standard deviation of the perceived-position noise (section 5.3), m.
    z_offset, y_offset
        The paper's Z_D and Y_D: groups after the first are shifted by ``-z_offset`` and
        ``-y_offset``.
    dt, horizon, seed
        Integrator step (s), run length (s) and seed.
    redraw_interval
        Interval (s) at which the following rule redraws its random neighbour.
    collision_radius
        Pairs closer than this are a collision (10 m).
    integrator
        ``rk4`` (rules at every stage) or ``sampled`` (commands held over a step).
    neighbour_search, dense_limit
        ``auto`` (all pairs up to ``dense_limit`` UAVs per run, k-d tree beyond),
        ``all-pairs`` or ``kdtree``.
    record_every
        Steps between recorded frames.
    safety, safety_mode, safety_margin, safety_noise_factor, safety_gamma, safety_grid
        The safety filter over the rules' turn command (:mod:`swarmstab.stability.safety`):
        ``none`` or ``hj`` (the Hamilton-Jacobi value table of the pairwise encounter in mode
        ``safety_mode``, on a ``safety_grid``-node grid). The table's collision radius is
        ``collision_radius + safety_margin + safety_noise_factor * sigma`` (m: the perceived
        positions are off by the noise); the filter keeps every sensed pair out of its tube,
        with the grid's error bound to spare, by the constraint ``dh/dt >= -safety_gamma h``
        on the UAV's turn (``safety_gamma`` in units of ``eta_H_max / V``). The default mode
        is ``non-cooperative``: in swarms each UAV then keeps clear of every other one as if
        it held its course, which held up better than sharing the avoidance
        (``cooperative``) in dense encounters (the release note has the counts).
    """

    name: str = "custom"
    dims: int = 2
    groups: tuple[Group, ...] = ()
    V: float = 20.0
    k: float = 2.0
    rho: float = 600.0
    rho_col: float | None = None
    rho_exp: float | None = None
    d_min: float = 125.0
    d1: float = 200.0
    d2: float = 100.0
    weights: Weights = field(default_factory=Weights)
    alien_weights: Weights = field(
        default_factory=lambda: Weights(w_c=0.25, w_f=0.2, w_h=0.35, w_d=0.5, w_a=0.0, w_av=0.5)
    )
    ica_w_c: float = 0.1
    cohesion_zone: str = "beyond-d_min"
    avoidance: str = "none"
    scheme: str = "basic"
    avoid_reference: str = "current"
    azimuth: str = "atan2"
    angle_mean: str = "circular"
    eq22: str = "corrected"
    dispersion: str = "centroid"
    turn_table: str = "prose"
    eq31: str = "swapped"
    boundary_h: float = 200.0
    boundary_v: float = 100.0
    w_c_boost: float = 0.8
    eta_H_max: float = 4.905
    eta_V_max: float = 4.905
    theta_max_deg: float = 60.0
    sigma: float = 0.0
    z_offset: float = 0.0
    y_offset: float = 0.0
    dt: float = 0.1
    horizon: float = 200.0
    seed: int = 0
    redraw_interval: float = 5.0
    collision_radius: float = 10.0
    integrator: str = "rk4"
    neighbour_search: str = "auto"
    dense_limit: int = 256
    record_every: int = 10
    safety: str = "none"
    safety_mode: str = "non-cooperative"
    safety_margin: float = 5.0
    safety_noise_factor: float = 1.0
    safety_gamma: float = 1.0
    safety_grid: int = 48

    #: kind of range (:data:`swarmstab.support.checks.RANGES`) of each numeric field
    NUMBER_KINDS: ClassVar[dict[str, str]] = {
        "V": "speed", "k": "gain", "rho": "range", "rho_col": "range", "rho_exp": "range",
        "d_min": "range", "d1": "range", "d2": "range", "ica_w_c": "weight",
        "boundary_h": "range", "boundary_v": "range", "w_c_boost": "weight",
        "eta_H_max": "acceleration", "eta_V_max": "acceleration", "theta_max_deg": "pitch_limit",
        "sigma": "noise", "z_offset": "coordinate", "y_offset": "coordinate", "dt": "time_step",
        "horizon": "duration", "redraw_interval": "duration", "collision_radius": "range",
        "safety_margin": "length", "safety_noise_factor": "weight",
        "safety_gamma": "positive_weight",
    }
    #: options of each choice field
    CHOICES: ClassVar[dict[str, tuple[str, ...]]] = {
        "avoidance": AVOIDANCE, "cohesion_zone": COHESION_ZONES, "scheme": SCHEMES,
        "avoid_reference": REFERENCES, "integrator": INTEGRATORS,
        "neighbour_search": SEARCHES, "azimuth": AZIMUTHS, "angle_mean": ANGLE_MEANS,
        "eq22": EQ22_READINGS, "dispersion": DISPERSIONS, "turn_table": TURN_TABLES,
        "eq31": EQ31_READINGS, "safety": SAFETY, "safety_mode": SAFETY_MODES,
    }

    def __post_init__(self) -> None:
        check_text("name", self.name, 80)
        check_integer("dims", self.dims)
        if self.dims not in (2, 3):
            raise InputError(f"dims must be 2 or 3, got {self.dims!r}")
        if not isinstance(self.groups, tuple) or not all(isinstance(g, Group)
                                                         for g in self.groups):
            raise InputError(f"groups must be a tuple of Group, got {self.groups!r:.60}")
        if not self.groups:
            raise InputError("groups must hold at least one group, got none")
        names = [g.name for g in self.groups]
        if len(set(names)) != len(names):
            raise InputError(f"group names must be unique, got {names!r}")
        for name in ("weights", "alien_weights"):
            if not isinstance(getattr(self, name), Weights):
                raise InputError(f"{name} must be Weights, got {getattr(self, name)!r:.60}")
        for name, kind in self.NUMBER_KINDS.items():
            value = getattr(self, name)
            if value is None and name in ("rho_col", "rho_exp"):
                continue
            object.__setattr__(self, name, check_number(name, value, kind))
        for name, options in self.CHOICES.items():
            check_choice(name, getattr(self, name), options)
        check_integer("seed", self.seed, "seed")
        check_integer("record_every", self.record_every)
        check_integer("dense_limit", self.dense_limit)
        if self.dense_limit < 2:
            raise InputError(f"dense_limit must be at least 2, got {self.dense_limit!r}")
        check_integer("safety_grid", self.safety_grid)
        if self.safety == "hj":
            self._check_safety()
        if self.n_uavs > 10**6:
            raise InputError(f"the groups hold {self.n_uavs} UAVs; at most 1e6 per run")
        self._check_geometry()
        self._check_time_grid()
        self._check_avoidance()

    def _check_geometry(self) -> None:
        for g in self.groups:
            g.check_packing(self.dims)
            if self.dims == 2:
                for name in ("z", "pitch_deg"):
                    if getattr(g, name) != 0:
                        raise InputError(f"group {g.name!r}: {name} = {getattr(g, name):g} has "
                                         f"no effect in 2D (dims = 2); set dims = 3 or 0")
            elif abs(g.pitch_deg) > self.theta_max_deg:
                raise InputError(f"group {g.name!r}: pitch_deg = {g.pitch_deg:g} exceeds the "
                                 f"pitch limit theta_max_deg = {self.theta_max_deg:g}")
        if self.dims == 2 and self.z_offset != 0:
            raise InputError(f"z_offset = {self.z_offset:g} has no effect in 2D (dims = 2); "
                             f"set dims = 3 or 0")

    def _check_time_grid(self) -> None:
        """The step fits the horizon and the dynamics (:data:`MAX_TURN_PER_STEP`,
        :data:`MAX_STIFFNESS`)."""
        dt, T = self.dt, self.horizon
        if dt > T:
            raise InputError(f"dt = {dt:g} s is longer than the horizon = {T:g} s")
        steps = T / dt
        if steps > MAX_STEPS:
            raise InputError(f"horizon / dt = {steps:.3g} steps exceeds the limit of "
                             f"{MAX_STEPS:.0e} steps per run; raise dt or shorten the horizon")
        if abs(steps - round(steps)) > 1e-6 * max(1.0, steps):
            raise InputError(f"horizon = {T:g} s is not a whole number of steps of dt = {dt:g} s")
        if self.redraw_interval < dt:
            raise InputError(f"redraw_interval = {self.redraw_interval:g} s is shorter than one "
                             f"step dt = {dt:g} s")
        weight = self.rule_weight_total
        turn = dt * min(self.eta_H_max, self.k * math.pi * weight) / self.V
        if turn > MAX_TURN_PER_STEP:
            raise InputError(f"dt = {dt:g} s allows {turn:.3g} rad of turn per step at the "
                             f"load-factor limit (eta_H_max / V = {self.eta_H_max / self.V:.3g} "
                             f"rad/s); at most {MAX_TURN_PER_STEP} rad: reduce dt")
        if self.dims == 3:
            climb = dt * min(self.eta_V_max, self.k * math.pi * weight) / self.V
            if climb > MAX_TURN_PER_STEP:
                raise InputError(f"dt = {dt:g} s allows {climb:.3g} rad of pitch change per "
                                 f"step (eta_V_max / V = {self.eta_V_max / self.V:.3g} rad/s); "
                                 f"at most {MAX_TURN_PER_STEP} rad: reduce dt")
        stiffness = dt * self.k * weight / self.V
        if stiffness > MAX_STIFFNESS:
            raise InputError(f"dt k W / V = {stiffness:.3g} (dt = {dt:g} s, k = {self.k:g}, "
                             f"summed weights W = {weight:g}, V = {self.V:g} m/s) exceeds "
                             f"{MAX_STIFFNESS}: the step is too long for the pursuit law")

    def _check_avoidance(self) -> None:
        if self.avoidance == "ica" and self.eq31 == "swapped" and not self.d1 > self.d2:
            raise InputError(f"ICA needs d1 > d2 (31), got d1={self.d1!r}, d2={self.d2!r} "
                             f"(eq31 = 'printed' uses them as given)")
        if self.avoidance == "ica" and self.rho_col is not None and self.rho_exp is not None \
                and self.rho_col > self.rho_exp:
            raise InputError(f"ICA needs rho_col <= rho_exp, got rho_col={self.rho_col!r}, "
                             f"rho_exp={self.rho_exp!r}")
        if self.avoidance != "none" and len(self.groups) < 2:
            raise InputError(f"avoidance={self.avoidance!r} needs at least two groups, "
                             f"got {len(self.groups)}")

    def _check_safety(self) -> None:
        """The filter's encounter must be one the solver takes (its ranges, its grid)."""
        from swarmstab.stability.reachability import EncounterParams, check_grid

        try:
            params = EncounterParams(V=self.V, eta_H_max=self.eta_H_max,
                                     R_c=self.collision_radius + self.safety_margin
                                     + self.safety_noise_factor * self.sigma)
        except InputError as err:
            raise InputError(f"safety = 'hj': {err}") from None
        check_grid(self.safety_grid, params.r_c, params.s, self.safety_mode)

    def replace(self, **changes: Any) -> Scenario:
        """A copy with some fields replaced, validated as any scenario is.

        Parameters
        ----------
        **changes
            Field names and their new values.

        Returns
        -------
        Scenario
            The copy.

        Raises
        ------
        InputError
            For a bad value or a field that does not exist, naming it.

        Examples
        --------
        >>> from swarmstab.stability.scenario import PRESETS
        >>> PRESETS["gca-3d"].replace(sigma=10.0).sigma
        10.0
        """
        known = {f.name for f in fields(self)}
        unknown = sorted(set(changes) - known)
        if unknown:
            raise InputError(f"Scenario has no field {unknown[0]!r} (fields: "
                             f"{', '.join(sorted(known))})")
        return dataclasses.replace(self, **changes)

    # --- derived values -----------------------------------------------------------------
    @property
    def rule_weight_total(self) -> float:
        """Largest sum of the rule weights in use (nominal; with avoidance also the "alien
        detected" set, with ICA's cohesion weight or the boosted cohesion of the
        cohesion-enhancement scheme): the factor of ``k`` in the heading rate."""
        totals = [self.weights.total]
        if self.avoidance != "none":
            alien = self.alien_weights.total
            if self.avoidance == "ica":
                alien += self.ica_w_c - self.alien_weights.w_c
            totals.append(alien)
            if self.avoidance == "gca" and self.scheme == "cohesion-enhancement":
                totals.append(alien - self.alien_weights.w_c + self.w_c_boost)
        return max(totals)

    @property
    def n_uavs(self) -> int:
        """Total number of UAVs."""
        return sum(g.size for g in self.groups)

    @property
    def steps(self) -> int:
        """Number of integrator steps."""
        return max(1, round(self.horizon / self.dt))

    @property
    def collision_range(self) -> float:
        """Avoidance range of (26)."""
        if self.rho_col is not None:
            return self.rho_col
        return self.rho if self.avoidance != "ica" else self.rho / 2

    @property
    def expansion_range(self) -> float:
        """ICA expansion range of (31)."""
        return self.rho_exp if self.rho_exp is not None else self.rho


# --- the paper's cases -----------------------------------------------------------------------
W51 = Weights(w_c=0.5, w_h=0.7, w_d=0.5, w_av=0.0, w_f=0.12)
W51_ALIEN = Weights(w_c=0.25, w_h=0.35, w_d=0.5, w_av=0.5, w_f=0.2)
W52 = Weights(w_c=0.4, w_h=0.7, w_d=0.5, w_f=0.1, w_av=0.0)
W52_ALIEN = Weights(w_c=0.2, w_h=0.35, w_d=0.5, w_f=0.2, w_av=0.5)
#: UAVs per group: unstated in the paper (its figures show a handful). Four, chosen by the
#: readings audit (report section 9, ``swarmstab reproduce readings``): with six a group's
#: closest pair comes within a few metres, with four it stays above the 20 m that section 5.3
#: reports for D_min, and more of section 5 agrees; Table 1 is unchanged.
GROUP_SIZE = 4


def _pair(dims: int, separation: float, heading_deg: float, lateral: float = 0.0,
          z: float = 0.0) -> tuple[Group, Group]:
    """Two groups a ``separation`` apart flying head-on along ``heading_deg``."""
    h = math.radians(heading_deg)
    ux, uy = math.cos(h), math.sin(h)
    a = Group(name="A", size=GROUP_SIZE, x=-ux * separation / 2, y=-uy * separation / 2, z=z,
              heading_deg=heading_deg)
    b = Group(name="B", size=GROUP_SIZE, x=ux * separation / 2 - uy * lateral,
              y=uy * separation / 2 + ux * lateral, z=z, heading_deg=heading_deg + 180)
    return a, b


def _presets() -> dict[str, Scenario]:
    base2: dict[str, Any] = dict(dims=2, V=20.0, rho=600.0, d_min=125.0, weights=W51,
                                 alien_weights=W51_ALIEN, horizon=250.0)
    base3: dict[str, Any] = dict(dims=3, V=20.0, rho=600.0, d_min=100.0, weights=W52,
                                 alien_weights=W52_ALIEN, horizon=250.0)
    return {
        "gca-2d-head-on": Scenario(name="gca-2d-head-on", groups=_pair(2, 3000, 0.0),
                                   avoidance="gca", **base2),
        "gca-2d-crossing": Scenario(name="gca-2d-crossing", groups=_pair(2, 3000, 90.0),
                                    avoidance="gca", **base2),
        "ica-2d-case1": Scenario(name="ica-2d-case1", groups=_pair(2, 3000, 0.0),
                                 avoidance="ica", **base2),
        "ica-2d-case2": Scenario(name="ica-2d-case2", groups=_pair(2, 3000, 0.0, lateral=250.0),
                                 avoidance="ica", **base2),
        "cohesion-3d-circle": Scenario(
            name="cohesion-3d-circle", dims=3, V=20.0, k=2.0, rho=5000.0, d_min=1.0,
            groups=(Group(name="A", size=6, spread=400.0, heading_spread_deg=180.0,
                          min_spacing=60.0, pitch_deg=0.0, z=0.0),),
            weights=Weights(w_c=1.0, w_f=0.0, w_h=0.0, w_d=0.0, w_a=0.0, w_av=0.0),
            horizon=600.0, record_every=20,
        ),
        "gca-3d": Scenario(name="gca-3d", groups=_pair(3, 1800, 0.0), avoidance="gca",
                           z_offset=25.0, **base3),
        "ica-3d": Scenario(name="ica-3d", groups=_pair(3, 1800, 0.0), avoidance="ica",
                           z_offset=15.0, **base3),
    }


PRESETS: dict[str, Scenario] = _presets()
