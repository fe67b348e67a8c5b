"""The factors of the readings audit: every ambiguous or erroneous item of the paper that
changes behaviour, the parameters the paper leaves unstated, and two dispersion variants, each
as a simulator option with its levels.

Level 0 of every factor is today's reading (the presets of
:mod:`swarmstab.stability.scenario` and the criteria of :mod:`swarmstab.validation.outcomes`);
a configuration is a mapping ``factor name -> level``, and factors it leaves out are at level
0. :func:`configure` applies a configuration to one of section 5's scenarios.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from typing import Any

from swarmstab.derivations.errors import InputError
from swarmstab.stability.scenario import GROUP_SIZE, Scenario
from swarmstab.validation.outcomes import STRUCTURE_RADIUS

G = 9.80665  # m/s^2

Setter = Callable[[Scenario, Any], Scenario]


def _field(name: str) -> Setter:
    return lambda sc, value: replace(sc, **{name: value})


def _groups(name: str) -> Setter:
    return lambda sc, value: replace(sc, groups=tuple(replace(g, **{name: value})
                                                       for g in sc.groups))


def _eq31(sc: Scenario, value: str) -> Scenario:
    """``swapped``: d1 = 200 m near, d2 = 100 m far (d1 > d2 as (31) needs); ``printed``:
    section 5's d1 = 100 m, d2 = 200 m used as printed."""
    if value == "printed":
        return replace(sc, eq31="printed", d1=100.0, d2=200.0)
    return sc


def _gca_w_c(sc: Scenario, value: str) -> Scenario:
    """The "alien detected" cohesion weight of GCA: ``halved`` (section 5's weights) or
    ``raised`` (section 3.1: w_c is increased; we double the nominal w_c, which for section
    5.2 is the 0.8 of the cohesion-enhancement scheme)."""
    if value == "raised":
        return replace(sc, alien_weights=replace(sc.alien_weights, w_c=2.0 * sc.weights.w_c))
    return sc


def _boundary(sc: Scenario, value: str) -> Scenario:
    h, v = (float(x) for x in value.split("/"))
    return replace(sc, boundary_h=h, boundary_v=v)


def _eta(sc: Scenario, value: float) -> Scenario:
    return replace(sc, eta_H_max=value * G, eta_V_max=value * G)


@dataclass(frozen=True)
class Factor:
    """One factor of the audit.

    ``kind`` is ``reading`` (an ambiguous or erroneous printed item), ``unstated`` (a value
    the paper does not give) or ``variant`` (a documented extension the paper does not print);
    ``levels`` start with today's; ``unit`` is the unit of numeric levels; ``setter`` applies a
    level to a scenario (``None``: the factor acts on the outcome criteria only).
    """

    name: str
    kind: str
    levels: tuple[Any, ...]
    text: str
    setter: Setter | None
    unit: str = ""

    def label(self, level: int) -> str:
        """``name = level`` as people read it."""
        v = self.levels[level]
        return f"{self.name} = {v:g}{' ' + self.unit if self.unit else ''}" \
            if isinstance(v, float) else f"{self.name} = {v}"


#: The factors, readings first. Level 0 is today's.
FACTORS: tuple[Factor, ...] = (
    Factor("eq22", "reading", ("corrected", "printed"),
           "dispersion (22): away from the centroid, or the printed ratio", _field("eq22")),
    Factor("eq28", "reading", ("prose", "printed-first", "printed-last"),
           "turn direction f_1 (28): the prose's four sectors, or the printed rows (first or "
           "last matching row)", _field("turn_table")),
    Factor("eq31", "reading", ("swapped", "printed"),
           "ICA d_min (31): d1 = 200 m near / d2 = 100 m far, or as printed (100 / 200)", _eq31),
    Factor("gca_w_c", "reading", ("halved", "raised"),
           "GCA cohesion weight with an alien: halved (section 5) or raised (section 3.1)",
           _gca_w_c),
    Factor("cohesion_zone", "reading", ("beyond-d_min", "all"),
           "cohesion (12) pursues the neighbours beyond d_min, or all of them",
           _field("cohesion_zone")),
    Factor("avoid_reference", "reading", ("current", "original"),
           "(27), (29) turn from the current heading, or the course held at first detection",
           _field("avoid_reference")),
    Factor("boundary", "reading", ("200/100", "600/300"),
           "cohesion-enhancement boundary (m, horizontal/vertical): 200/100, or H_min/V_min of "
           "section 5.2", _boundary),
    Factor("angle_mean", "reading", ("circular", "arithmetic"),
           "means of headings (18), (24): circular, or arithmetic as printed",
           _field("angle_mean")),
    Factor("azimuth", "reading", ("atan2", "arctan"),
           "azimuths (12), (14), (16), (20), (22): atan2, or arctan of the ratio as printed",
           _field("azimuth")),
    Factor("k", "unstated", (2.0, 1.0, 4.0), "pursuit gain k", _field("k"), "m/s^2/rad"),
    Factor("group_size", "unstated", (GROUP_SIZE, 6, 8), "UAVs per group", _groups("size")),
    Factor("spread", "unstated", (150.0, 300.0), "initial spread of a group",
           _groups("spread"), "m"),
    Factor("min_spacing", "unstated", (40.0, 20.0), "initial minimum spacing",
           _groups("min_spacing"), "m"),
    Factor("heading_spread", "unstated", (10.0, 30.0), "initial heading spread",
           _groups("heading_spread_deg"), "deg"),
    Factor("collision_radius", "unstated", (10.0, 5.0), "collision radius",
           _field("collision_radius"), "m"),
    Factor("structure_radius", "unstated", (STRUCTURE_RADIUS, 450.0, 200.0),
           "structure radius of the Table 1 criterion CA", None, "m"),
    Factor("eta_limit", "unstated", (0.5, 1.0), "load-factor limits eta_H, eta_V", _eta, "g"),
    Factor("dispersion", "variant", ("centroid", "inverse-square", "nearest"),
           "dispersion flees the centroid (22), the inverse-square weighted centroid, or the "
           "nearest neighbour", _field("dispersion")),
)
BY_NAME: dict[str, Factor] = {f.name: f for f in FACTORS}


def check_levels(levels: Mapping[str, int]) -> dict[str, int]:
    """A configuration with every factor named and every level in range."""
    out = {}
    for name, level in levels.items():
        if name not in BY_NAME:
            raise InputError(f"unknown factor {name!r}; factors: {', '.join(BY_NAME)}")
        if not isinstance(level, int) or not 0 <= level < len(BY_NAME[name].levels):
            raise InputError(f"factor {name}: level must be 0..{len(BY_NAME[name].levels) - 1}, "
                             f"got {level!r}")
        out[name] = level
    return out


def configure(sc: Scenario, levels: Mapping[str, int] | None) -> Scenario:
    """``sc`` under the configuration ``levels`` (factors left out stay at level 0)."""
    for name, level in check_levels(levels or {}).items():
        f = BY_NAME[name]
        if level and f.setter is not None:
            sc = f.setter(sc, f.levels[level])
    return sc


def structure_radius(levels: Mapping[str, int] | None) -> float:
    """The Table 1 structure radius of a configuration."""
    return float(BY_NAME["structure_radius"].levels[(levels or {}).get("structure_radius", 0)])


def describe(levels: Mapping[str, int]) -> list[str]:
    """The configuration's changes from today's readings, as ``name = level`` labels."""
    return [BY_NAME[n].label(v) for n, v in levels.items() if v]
