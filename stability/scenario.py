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
import tomllib
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any

from swarmstab.stability.errors import InputError

AVOIDANCE = ("none", "gca", "ica")
COHESION_ZONES = ("beyond-d_min", "all")
SCHEMES = ("basic", "cohesion-enhancement", "conflict-free")
REFERENCES = ("current", "original")
INTEGRATORS = ("rk4", "sampled")
SEARCHES = ("auto", "all-pairs", "kdtree")


def _finite(name: str, value: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(f"{name} must be a number, got {value!r}")
    if not math.isfinite(value):
        raise InputError(f"{name} must be finite, got {value!r}")
    return float(value)


def _positive(name: str, value: float) -> None:
    if _finite(name, value) <= 0:
        raise InputError(f"{name} must be positive, got {value!r}")


def _non_negative(name: str, value: float) -> None:
    if _finite(name, value) < 0:
        raise InputError(f"{name} must be non-negative, got {value!r}")


def _choice(name: str, value: str, options: tuple[str, ...]) -> None:
    if value not in options:
        raise InputError(f"{name} must be one of {', '.join(options)}, got {value!r}")


@dataclass(frozen=True, kw_only=True)
class Weights:
    """Rule weights of the superposition (10)-(11).

    ``w_c`` cohesion, ``w_f`` following, ``w_h`` homing, ``w_d`` dispersion, ``w_a``
    alignment, ``w_av`` avoidance. Section 5 gives no alignment weight; it defaults to 0.
    """

    w_c: float = 0.5
    w_f: float = 0.12
    w_h: float = 0.7
    w_d: float = 0.5
    w_a: float = 0.0
    w_av: float = 0.0

    def __post_init__(self) -> None:
        for f in fields(self):
            _non_negative(f.name, getattr(self, f.name))


@dataclass(frozen=True, kw_only=True)
class Group:
    """One cluster and the recipe of its initial state.

    UAVs start uniformly in a disc (2D) or ball (3D) of radius ``spread`` about
    ``(x, y, z)``, headed ``heading_deg`` (+- ``heading_spread_deg``, uniform) at
    ``pitch_deg``, with a minimum initial spacing of ``min_spacing``. Homing pursues a
    signal source ``home_distance`` ahead of the centre along the initial heading, which keeps
    the group on its original line of motion.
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
        if isinstance(self.size, bool) or not isinstance(self.size, int):
            raise InputError(f"group {self.name!r}: size must be an integer, got {self.size!r}")
        if self.size < 1:
            raise InputError(f"group {self.name!r}: size must be at least 1 (empty group), "
                             f"got {self.size!r}")
        for name in ("x", "y", "z", "heading_deg", "pitch_deg"):
            _finite(f"group {self.name!r}: {name}", getattr(self, name))
        for name in ("spread", "heading_spread_deg", "min_spacing"):
            _non_negative(f"group {self.name!r}: {name}", getattr(self, name))
        _positive(f"group {self.name!r}: home_distance", self.home_distance)
        if abs(self.pitch_deg) >= 90:
            raise InputError(f"group {self.name!r}: pitch_deg must be inside (-90, 90), "
                             f"got {self.pitch_deg!r}")


@dataclass(frozen=True, kw_only=True)
class Scenario:
    """A complete simulation case; see the module docstring.

    Attributes (unstated in the paper unless a section is cited)
    ----------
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
    neighbour_search
        ``auto`` (all pairs up to ``dense_limit`` UAVs per run, k-d tree beyond),
        ``all-pairs`` or ``kdtree``.
    record_every
        Steps between recorded frames.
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

    def __post_init__(self) -> None:
        if self.dims not in (2, 3):
            raise InputError(f"dims must be 2 or 3, got {self.dims!r}")
        if not self.groups:
            raise InputError("groups must hold at least one group, got none")
        names = [g.name for g in self.groups]
        if len(set(names)) != len(names):
            raise InputError(f"group names must be unique, got {names!r}")
        for name in ("V", "k", "rho", "d_min", "d1", "d2", "dt", "horizon", "redraw_interval",
                     "collision_radius", "eta_H_max", "eta_V_max", "boundary_h", "boundary_v"):
            _positive(name, getattr(self, name))
        for name in ("rho_col", "rho_exp"):
            if getattr(self, name) is not None:
                _positive(name, getattr(self, name))
        for name in ("sigma", "ica_w_c", "w_c_boost"):
            _non_negative(name, getattr(self, name))
        for name in ("z_offset", "y_offset"):
            _finite(name, getattr(self, name))
        if not 0 < _finite("theta_max_deg", self.theta_max_deg) < 90:
            raise InputError(f"theta_max_deg must be inside (0, 90), got {self.theta_max_deg!r}")
        _choice("avoidance", self.avoidance, AVOIDANCE)
        _choice("cohesion_zone", self.cohesion_zone, COHESION_ZONES)
        _choice("scheme", self.scheme, SCHEMES)
        _choice("avoid_reference", self.avoid_reference, REFERENCES)
        _choice("integrator", self.integrator, INTEGRATORS)
        _choice("neighbour_search", self.neighbour_search, SEARCHES)
        for name in ("seed", "record_every", "dense_limit"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int):
                raise InputError(f"{name} must be an integer, got {value!r}")
        if self.seed < 0:
            raise InputError(f"seed must be non-negative, got {self.seed!r}")
        if self.record_every < 1 or self.dense_limit < 2:
            raise InputError(f"record_every must be >= 1 and dense_limit >= 2, got "
                             f"{self.record_every!r}, {self.dense_limit!r}")
        if self.avoidance == "ica" and not self.d1 > self.d2:
            raise InputError(f"ICA needs d1 > d2 (31), got d1={self.d1!r}, d2={self.d2!r}")
        if self.avoidance == "ica" and self.rho_col is not None and self.rho_exp is not None \
                and self.rho_col > self.rho_exp:
            raise InputError(f"ICA needs rho_col <= rho_exp, got rho_col={self.rho_col!r}, "
                             f"rho_exp={self.rho_exp!r}")
        if self.avoidance != "none" and len(self.groups) < 2:
            raise InputError(f"avoidance={self.avoidance!r} needs at least two groups, "
                             f"got {len(self.groups)}")

    # --- derived values -----------------------------------------------------------------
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
GROUP_SIZE = 6  # unstated in the paper; its figures show a handful of UAVs per group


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
    base2 = dict(dims=2, V=20.0, rho=600.0, d_min=125.0, weights=W51, alien_weights=W51_ALIEN,
                 horizon=250.0)
    base3 = dict(dims=3, V=20.0, rho=600.0, d_min=100.0, weights=W52, alien_weights=W52_ALIEN,
                 horizon=250.0)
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


# --- loading and overriding ------------------------------------------------------------------
def _coerce(name: str, text: str, current: Any) -> Any:
    """Parse the text of ``--set name=text`` to the type of the field's current value."""
    if isinstance(current, bool):
        if text.lower() in ("true", "1", "yes"):
            return True
        if text.lower() in ("false", "0", "no"):
            return False
        raise InputError(f"{name} must be true or false, got {text!r}")
    if isinstance(current, int):
        try:
            return int(text)
        except ValueError:
            raise InputError(f"{name} must be an integer, got {text!r}") from None
    if isinstance(current, float) or current is None:
        if current is None and text.lower() == "none":
            return None
        try:
            return float(text)
        except ValueError:
            raise InputError(f"{name} must be a number, got {text!r}") from None
    return text


_SCENARIO_FIELDS = {f.name: f for f in fields(Scenario)}
_WEIGHT_FIELDS = {f.name for f in fields(Weights)}
_GROUP_FIELDS = {f.name for f in fields(Group)}


def _build(cls: type, data: dict[str, Any], where: str) -> Any:
    known = {f.name for f in fields(cls)}
    unknown = sorted(set(data) - known)
    if unknown:
        raise InputError(f"unknown key {unknown[0]!r} in {where}")
    try:
        return cls(**data)
    except TypeError as exc:  # a missing required field
        raise InputError(f"{where}: {exc}") from None


def apply_overrides(scenario: Scenario, assignments: list[str]) -> Scenario:
    """Apply ``key=value`` overrides: scenario fields, ``weights.w_c``, ``alien_weights.w_av``,
    ``groupN.field`` (N counted from 1), or ``groups.field`` (every group)."""
    for item in assignments:
        if "=" not in item:
            raise InputError(f"--set expects key=value, got {item!r}")
        key, text = (s.strip() for s in item.split("=", 1))
        head, _, tail = key.partition(".")
        if head in ("weights", "alien_weights") and tail:
            if tail not in _WEIGHT_FIELDS:
                raise InputError(f"unknown key {key!r}")
            current = getattr(scenario, head)
            value = _coerce(key, text, getattr(current, tail))
            scenario = replace(scenario, **{head: replace(current, **{tail: value})})
        elif (head.startswith("group") and tail) and (head == "groups" or head[5:].isdigit()):
            if tail not in _GROUP_FIELDS:
                raise InputError(f"unknown key {key!r}")
            if head == "groups":
                targets = range(len(scenario.groups))
            else:
                index = int(head[5:]) - 1
                if not 0 <= index < len(scenario.groups):
                    raise InputError(f"{key!r}: there are {len(scenario.groups)} groups")
                targets = [index]
            groups = list(scenario.groups)
            for i in targets:
                value = _coerce(key, text, getattr(groups[i], tail))
                groups[i] = replace(groups[i], **{tail: value})
            scenario = replace(scenario, groups=tuple(groups))
        elif key in _SCENARIO_FIELDS and key not in ("groups", "weights", "alien_weights"):
            value = _coerce(key, text, getattr(scenario, key))
            scenario = replace(scenario, **{key: value})
        else:
            raise InputError(f"unknown key {key!r}")
    return scenario


def scenario_from_mapping(data: dict[str, Any], where: str = "scenario") -> Scenario:
    """Build a scenario from a TOML-shaped mapping; ``base = "preset"`` starts from a preset."""
    data = dict(data)
    base_name = data.pop("base", None)
    if base_name is not None:
        if base_name not in PRESETS:
            raise InputError(f"unknown preset {base_name!r} in {where}; known: "
                             f"{', '.join(PRESETS)}")
        merged = dataclasses.asdict(PRESETS[base_name])
        merged["groups"] = [dict(g) for g in merged["groups"]]
        for key, value in data.items():
            if key in ("weights", "alien_weights") and isinstance(value, dict):
                merged[key] = {**merged[key], **value}
            else:
                merged[key] = value
        data = merged
    for key in ("weights", "alien_weights"):
        if key in data:
            if not isinstance(data[key], dict):
                raise InputError(f"{key} must be a table in {where}")
            data[key] = _build(Weights, data[key], f"{where} [{key}]")
    if "groups" in data:
        if not isinstance(data["groups"], list):
            raise InputError(f"groups must be an array of tables in {where}")
        data["groups"] = tuple(_build(Group, dict(g), f"{where} [[groups]]")
                               for g in data["groups"])
    return _build(Scenario, data, where)


def load_scenario(spec: str) -> Scenario:
    """A preset name or the path of a TOML file."""
    if spec in PRESETS:
        return PRESETS[spec]
    path = Path(spec)
    if path.suffix != ".toml" or not path.exists():
        raise InputError(f"unknown preset or missing TOML file {spec!r}; presets: "
                         f"{', '.join(PRESETS)}")
    try:
        data = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"malformed TOML file {spec!r}: {exc}") from None
    return scenario_from_mapping(data, where=path.name)
