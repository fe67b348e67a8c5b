"""Scenarios: TOML loading, overrides and validation messages."""

from __future__ import annotations

import re

import pytest

from swarmstab.derivations.errors import InputError
from swarmstab.stability.scenario import PRESETS, Group, Scenario
from swarmstab.stability.scenario_io import apply_overrides, load_scenario


def test_toml_round_trip(tmp_path):
    path = tmp_path / "case.toml"
    path.write_text(
        'base = "gca-3d"\nscheme = "conflict-free"\nz_offset = 10.0\n'
        "[weights]\nw_c = 0.3\n"
    )
    sc = load_scenario(str(path))
    assert sc.scheme == "conflict-free" and sc.z_offset == 10.0 and sc.weights.w_c == 0.3
    assert sc.weights.w_h == PRESETS["gca-3d"].weights.w_h


def test_toml_from_scratch(tmp_path):
    path = tmp_path / "own.toml"
    path.write_text('name = "mine"\ndims = 3\n[[groups]]\nname = "A"\nsize = 4\n'
                    '[[groups]]\nname = "B"\nsize = 3\nx = 2000.0\nheading_deg = 180.0\n')
    sc = load_scenario(str(path))
    assert sc.n_uavs == 7 and sc.groups[1].heading_deg == 180.0


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("dims = 3\n[[groups]\n", "malformed TOML"),
        ('base = "nope"\n', "unknown preset 'nope'"),
        ('base = "gca-3d"\nspeed = 3\n', "unknown key 'speed'"),
        ('base = "gca-3d"\nV = -20.0\n', "V must be within [0.001, 10000] m/s, got -20"),
        ('base = "gca-3d"\nscheme = "fast"\n', "scheme must be one of"),
        ('base = "ica-3d"\nd1 = 100.0\nd2 = 200.0\n', "ICA needs d1 > d2"),
        ('[[groups]]\nname = "A"\nsize = 0\n', "size must be within [1, 1e+06], got 0"),
        ('base = "gca-3d"\n[weights]\nw_c = -1.0\n', "w_c must be within [0, 1000], got -1"),
    ],
)
def test_bad_toml(tmp_path, text, needle):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(InputError, match=re.escape(needle)):
        load_scenario(str(path))


def test_overrides():
    sc = apply_overrides(PRESETS["gca-3d"], ["scheme=cohesion-enhancement", "sigma=20",
                                             "seed=4", "group2.size=3", "groups.spread=90",
                                             "alien_weights.w_av=0.7", "avoidance=ica"])
    assert (sc.scheme, sc.sigma, sc.seed, sc.avoidance) == ("cohesion-enhancement", 20.0, 4,
                                                           "ica")
    assert sc.groups[1].size == 3 and all(g.spread == 90 for g in sc.groups)
    assert sc.alien_weights.w_av == 0.7


@pytest.mark.parametrize(
    ("item", "needle"),
    [("k=0", "k must be within"), ("rho=-5", "rho must be within"),
     ("V=nan", "V must be finite"), ("scheme=x", "scheme must be one of"),
     ("avoidance=both", "avoidance must be one of"), ("nokey=1", "unknown key 'nokey'"),
     ("seed=1.5", "seed must be an integer"), ("group9.size=1", "there are 2 groups"),
     ("dt", "expects key=value"), ("group1.size=0", "size must be within [1, 1e+06], got 0")],
)
def test_bad_overrides(item, needle):
    with pytest.raises(InputError, match=re.escape(needle)):
        apply_overrides(PRESETS["gca-3d"], [item])


def test_direct_construction_validates():
    with pytest.raises(InputError, match="groups must hold at least one group"):
        Scenario(groups=())
    with pytest.raises(InputError, match="needs at least two groups"):
        Scenario(groups=(Group(name="A", size=2),), avoidance="gca")


def test_replace_returns_a_validated_copy_and_names_a_bad_field():
    base = PRESETS["gca-2d-head-on"]
    sc = base.replace(sigma=5.0)
    assert sc.sigma == 5.0 and base.sigma == 0.0 and sc.groups == base.groups
    with pytest.raises(InputError, match="sigma must be within"):
        base.replace(sigma=-1.0)
    with pytest.raises(InputError, match="no field 'sigmaa'"):
        base.replace(sigmaa=1.0)
